//! `janssen synth` (placeholder until its issue lands).

use crate::error::{Error, Result};

/// Arguments of `janssen synth`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `janssen synth`.
pub fn run(_args: Args, _quiet: bool) -> Result<()> {
    Err(Error::runtime("janssen synth is not implemented yet"))
}
