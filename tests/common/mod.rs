//! The helpers of `tests/it/common.rs` for a test file still at the top of `tests/` (its own
//! binary): `mod common;` there gets the same functions, the lmp gate included. New tests go
//! into `tests/it/` as modules.
#![allow(dead_code, unused_imports)]

#[path = "../it/common.rs"]
mod inner;
pub use inner::*;
