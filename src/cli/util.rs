//! Argument parsers shared by the subcommands (they live in the library: [`crate::ranges`]).

pub use crate::ranges::*;
