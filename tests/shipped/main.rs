//! Tests that only re-read the shipped data (`data/`): the tables there are what the code makes
//! of the shipped runs, and they hold what the README claims. They run no engine; the engine's
//! own agreement with LAMMPS is checked by the `it` binary
//! (`native_and_lammps_small_ensembles_agree`).

mod lammps_d4_ensemble_halves_agree;
mod lammps_shipped_data_reingests;
mod narrow_columns_settle_without_anomaly;
mod native_and_lammps_d4_ensembles_agree;

/// A path under the shipped `data/dem3d`.
pub fn data(p: &str) -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("data/dem3d")
        .join(p)
}
