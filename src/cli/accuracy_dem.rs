//! `janssen accuracy dem` (placeholder until its issue lands).

use crate::error::{Error, Result};

/// Arguments of `janssen accuracy dem`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `janssen accuracy dem`.
pub fn run(_args: Args, _quiet: bool) -> Result<()> {
    Err(Error::runtime(
        "janssen accuracy dem is not implemented yet",
    ))
}
