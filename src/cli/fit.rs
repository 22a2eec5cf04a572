//! `janssen fit` (placeholder until its issue lands).

use crate::error::{Error, Result};

/// Arguments of `janssen fit`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `janssen fit`.
pub fn run(_args: Args, _quiet: bool) -> Result<()> {
    Err(Error::runtime("janssen fit is not implemented yet"))
}
