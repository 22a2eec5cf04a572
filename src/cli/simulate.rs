//! `janssen simulate` (placeholder until its issue lands).

use crate::error::{Error, Result};

/// Arguments of `janssen simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `janssen simulate`.
pub fn run(_args: Args, _quiet: bool) -> Result<()> {
    Err(Error::runtime("janssen simulate is not implemented yet"))
}
