//! `janssen predict` (placeholder until its issue lands).

use crate::error::{Error, Result};

/// Arguments of `janssen predict`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `janssen predict`.
pub fn run(_args: Args, _quiet: bool) -> Result<()> {
    Err(Error::runtime("janssen predict is not implemented yet"))
}
