//! Files in and out: the one CSV reader, checked outputs (`-` = stdout, atomic replace for
//! regular files, in-place writes for FIFOs and devices), TOML loading with located errors, and
//! typed JSON / CSV files read and written through one serde struct ([`typed`]).

pub mod atomic;
pub mod csv;
pub mod output;
pub mod run_folder;
pub mod tomlfile;
pub mod typed;

pub use atomic::{write_atomic, AtomicWriter};
pub use output::{check_dir_path, write_all, Output};
pub use tomlfile::{load_toml, parse_toml};
