//! `janssen lammps` (placeholder until its issue lands).

use crate::error::{Error, Result};

/// Arguments of `janssen lammps`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Runs `janssen lammps`.
pub fn run(_args: Args, _quiet: bool) -> Result<()> {
    Err(Error::runtime("janssen lammps is not implemented yet"))
}
