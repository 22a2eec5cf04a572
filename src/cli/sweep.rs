//! `janssen sweep` (placeholder until its issue lands).

use crate::error::{Error, Result};

/// Arguments of `janssen sweep`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `janssen sweep`.
pub fn run(_args: Args, _quiet: bool) -> Result<()> {
    Err(Error::runtime("janssen sweep is not implemented yet"))
}
