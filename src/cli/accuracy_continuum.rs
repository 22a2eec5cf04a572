//! `janssen accuracy continuum` (placeholder until its issue lands).

use crate::error::{Error, Result};

/// Arguments of `janssen accuracy continuum`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `janssen accuracy continuum`.
pub fn run(_args: Args, _quiet: bool) -> Result<()> {
    Err(Error::runtime(
        "janssen accuracy continuum is not implemented yet",
    ))
}
