//! The helpers of `tests/it/common3d.rs` (and the one lmp gate, `lmp_or_skip`) for a test file
//! still at the top of `tests/` (its own binary). New tests go into `tests/it/` as modules.
#![allow(dead_code, unused_imports)]

#[path = "../it/common.rs"]
mod gate;
#[path = "../it/common3d.rs"]
mod inner;
pub use gate::lmp_or_skip;
pub use inner::*;
