//! 2D study figures (placeholder until the studies land): nothing to draw yet.

use crate::error::Result;
use std::path::{Path, PathBuf};

/// Rebuilds the 2D study figures from `data_dir` into `out_dir`.
pub fn study_figures(_data_dir: &Path, _out_dir: &Path) -> Result<Vec<PathBuf>> {
    Ok(Vec::new())
}
