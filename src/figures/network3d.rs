//! The 3D force-network job of `janssen ensemble network`: the study of
//! [`crate::analysis::network3d`] written as tables, and its figure drawn by
//! [`crate::figures::mechanism3d`].

use crate::analysis::network3d::{figure_run, network_study, NetworkOutput};
use crate::error::{Error, Result};
use crate::io::write_atomic;
use std::path::Path;

/// `janssen ensemble network`: the study of D at the fill heights → `out/network.csv`,
/// `out/network_seeds.csv`, and the figure `out/network-D{D}.svg` (one panel per height, one
/// seed: see [`figure_run`]).
pub fn write_network(
    dir: &Path,
    diameter: f64,
    heights: &[f64],
    unfinished: bool,
    out: &Path,
) -> Result<NetworkOutput> {
    let study = network_study(dir, diameter, heights, unfinished)?;
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let mut files = vec![out.join("network.csv"), out.join("network_seeds.csv")];
    write_atomic(&files[0], study.csv().as_bytes())?;
    write_atomic(&files[1], study.seeds_csv().as_bytes())?;
    let run = figure_run(dir, diameter, heights, unfinished)?;
    if let Some((run, hs)) = &run {
        let svg = out.join(format!("network-D{diameter}.svg"));
        crate::figures::mechanism3d::network_figure_of(run, diameter, hs, &svg)?;
        files.push(svg);
    }
    Ok(NetworkOutput {
        study,
        files,
        figure: run.map(|(r, hs)| (r.seed, hs)),
    })
}
