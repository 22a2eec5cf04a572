//! `janssen figures` (placeholder until its issue lands).

use crate::error::{Error, Result};

/// Arguments of `janssen figures`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `janssen figures`.
pub fn run(_args: Args, _quiet: bool) -> Result<()> {
    Err(Error::runtime("janssen figures is not implemented yet"))
}
