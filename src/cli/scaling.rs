//! `janssen scaling` (placeholder until its issue lands).

use crate::error::{Error, Result};

/// Arguments of `janssen scaling`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `janssen scaling`.
pub fn run(_args: Args, _quiet: bool) -> Result<()> {
    Err(Error::runtime("janssen scaling is not implemented yet"))
}
