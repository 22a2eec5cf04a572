//! Files in and out: atomic writes, TOML loading with located errors, small CSV helpers.

pub mod atomic;
pub mod tomlfile;

pub use atomic::{write_atomic, AtomicWriter};
pub use tomlfile::{load_toml, parse_toml};
