//! The wall-stream files of a deposition (`[output] wall_stream`, `wall_track_every`):
//! `fw_bins.csv` (per record and depth bin), `wall_track.csv` (tracked grains) and
//! `fw_stream.csv` (the bins summed, see [`crate::dem::wall_stream`]).

use crate::io::typed::fmt;
use serde::{Deserialize, Serialize};

/// One row of `fw_bins.csv`: the side-wall contacts of one record in one 1σ depth bin.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FwBinsRow {
    /// Record (grains inserted so far).
    pub n: usize,
    /// Fill height of the record \[σ\].
    #[serde(rename = "height_sigma", serialize_with = "fmt::f6")]
    pub height: f64,
    /// 1 if the record's relaxation met the thresholds, else 0.
    pub settled: u8,
    /// Depth bin \[depth_lo, depth_hi) below the pile top \[σ\].
    pub depth_lo: usize,
    /// Upper end of the bin \[σ\].
    pub depth_hi: usize,
    /// Contacts in the bin.
    pub contacts: u64,
    /// Σ f_t,up \[Mg\].
    #[serde(serialize_with = "fmt::e9")]
    pub sum_ft_up: f64,
    /// Σ f_t,up² \[Mg²\].
    #[serde(serialize_with = "fmt::e9")]
    pub sum_ft_up_sq: f64,
    /// Σ f_n \[Mg\].
    #[serde(serialize_with = "fmt::e9")]
    pub sum_fn: f64,
}

/// One row of `wall_track.csv`: a tracked grain's side-wall contact after a relaxation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrackRow {
    /// Record (grains inserted so far).
    pub n: usize,
    /// Fill height of the record \[σ\].
    #[serde(rename = "height_sigma", serialize_with = "fmt::f6")]
    pub height: f64,
    /// 1 if the record's relaxation met the thresholds, else 0.
    pub settled: u8,
    /// Grain id.
    pub id: usize,
    /// Its height \[σ\].
    #[serde(serialize_with = "fmt::f6")]
    pub z: f64,
    /// Its depth below the pile top \[σ\].
    #[serde(serialize_with = "fmt::f6")]
    pub depth: f64,
    /// Normal force \[Mg\].
    #[serde(rename = "fn", serialize_with = "fmt::e6")]
    pub f_n: f64,
    /// Vertical friction of the wall on the grain \[Mg\] (+ = up).
    #[serde(serialize_with = "fmt::e6")]
    pub ft_up: f64,
}

/// One depth bin of `fw_stream.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FwBin {
    /// Depth range \[σ\].
    #[serde(serialize_with = "fmt::shortest")]
    pub depth_lo: f64,
    /// Upper end of the range \[σ\].
    #[serde(serialize_with = "fmt::shortest")]
    pub depth_hi: f64,
    /// Wall contacts summed over the records.
    pub contacts: u64,
    /// Records that had a contact in the bin.
    pub records: u64,
    /// ⟨f_t,up⟩ per contact \[Mg\].
    #[serde(serialize_with = "fmt::e6")]
    pub fw_mean: f64,
    /// Standard deviation of f_t,up over the contacts \[Mg\] (contacts of one run are
    /// correlated from record to record: seed-to-seed scatter is the honest error; NaN for one
    /// contact).
    #[serde(serialize_with = "fmt::e6")]
    pub fw_sd: f64,
    /// ⟨f_n⟩ per contact \[Mg\].
    #[serde(serialize_with = "fmt::e6")]
    pub fn_mean: f64,
}
