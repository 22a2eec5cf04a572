//! The paper's open question: why do experiments see a larger anomaly than its simulations?
//! (experimental fit: h_a ≈ 9σ, h* ≈ 17σ, F_c = −1.4 Mg; simulations: 5.6σ, 10.5σ, −0.36 Mg).
//!
//! Each suspect is an *arm*: an ensemble of runs in `{arm}/seed{S}/` made with one change to
//! the deposition (one grain at a time, chunks of k grains, wall friction different from grain
//! friction, rolling resistance). Per arm this study gives, side by side:
//! - the binned maximum of m_a/m − 1 and the bin it is in (`fit::ensemble`'s definition);
//! - h_a, h*, h_d, ξ, F_c and k from the replicate-aware fit of the reverse-Janssen model
//!   (cluster bootstrap over seeds: between-seed standard errors);
//! - F_c measured at the wall, from the runs' wall stream (the measured band of
//!   [`super::fc_diameter`]), independent of the fit;
//! - and the paper's two parameter sets (model files) with their predicted maximum at the
//!   arm's D, so that "which suspect moves the result toward the experiment" is a number.

use crate::analysis::fc_diameter::{fc_study, fixed6, seed_runs, BandChoice, SeedSet};
use crate::continuum::{Column, Geometry, Model, ModelFile, Solver};
use crate::dem::wall_stream::Window;
use crate::error::{Error, Result};
use crate::fit::ensemble::{self, Bins};
use crate::fit::ensemble_job::EnsembleFitSpec;
use crate::fit::models::LawKind;
use crate::fit::replicates::{self, ReplicateFit};
use crate::io::atomic::write_atomic;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A value with its between-seed standard error (None when unknown).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Est {
    /// Estimate.
    pub value: f64,
    /// Standard error over seeds.
    pub se: Option<f64>,
}

/// One arm of the open question.
#[derive(Debug, Clone)]
pub struct ArmRow {
    /// Arm name (its folder name: `single`, `chunk12`, `muwall0.4`, …).
    pub name: String,
    /// Column diameter \[σ\].
    pub diameter: f64,
    /// Seeds.
    pub seeds: usize,
    /// Binned maximum of m_a/m − 1.
    pub binned_max: Option<Est>,
    /// Centre of its bin \[σ\].
    pub h_at_max: Option<f64>,
    /// Fitted h_a, h*, h_d, ξ, F_c, k (None when the fit does not determine it).
    pub fit: [Option<Est>; 6],
    /// F_c measured at the wall (band mean per contact) \[Mg\].
    pub f_c_wall: Option<Est>,
    /// The measured band \[σ of depth\].
    pub band: Option<(f64, f64)>,
    /// The binned curve m_a/m against h.
    pub curve: ensemble::BinnedCurve,
}

/// Names of [`ArmRow::fit`], in order.
pub const FIT_NAMES: [&str; 6] = ["h_a", "h_star", "h_d", "xi", "f_c", "k"];

/// One of the paper's parameter sets at the arms' D.
#[derive(Debug, Clone)]
pub struct PaperRow {
    /// Model file name.
    pub name: String,
    /// h_a, h*, h_d (model), ξ, F_c, k at D.
    pub values: [Option<f64>; 6],
    /// The model's max(m_a/m) − 1 at D.
    pub excess: f64,
    /// The parameters at D.
    pub params: crate::continuum::Params,
}

/// The study.
#[derive(Debug, Clone)]
pub struct OpenQuestion {
    /// The arms, in the order given.
    pub arms: Vec<ArmRow>,
    /// The paper's sets.
    pub paper: Vec<PaperRow>,
}

fn est(fit: &ReplicateFit, name: &str, group: &str) -> Option<Est> {
    let q = fit.get(name, group)?;
    let undetermined = q
        .flags
        .iter()
        .any(|f| f.contains("at bound") || f.contains("not determined"));
    (!undetermined && q.value.is_finite()).then(|| Est {
        value: q.value,
        se: q.between.map(|b| b.se),
    })
}

/// One arm: `dir` holds `seed{S}/` runs of one column.
pub fn arm(
    name: &str,
    dir: &Path,
    bins: &Bins,
    spec: &EnsembleFitSpec,
    window: Window,
) -> Result<ArmRow> {
    let ens = ensemble::load_dir(dir)?;
    let [e] = ens.as_slice() else {
        return Err(Error::input(
            dir.display().to_string(),
            format!("{} columns found; an arm is one column", ens.len()),
            "give a folder with seed{S}/ runs of one diameter",
        ));
    };
    let curve = ensemble::binned_curve(e, bins);
    let series: Vec<_> = e.replicates.iter().map(|r| r.series.clone()).collect();
    let mut spec = spec.clone();
    spec.apply_nc(e.geometry)?;
    let cfg = spec.config(&[], series.len())?;
    let fit = replicates::fit_replicates(LawKind::Reverse, &series, &cfg, &spec.settings())?;
    let group = e.label();
    let m = curve.max();
    let runs = seed_runs(&SeedSet {
        diameter: e.diameter,
        dir: dir.to_path_buf(),
    })?;
    let wall = fc_study(&runs, BandChoice::Measured, window, 0.0)?;
    let row = wall.rows.first();
    Ok(ArmRow {
        name: name.to_string(),
        diameter: e.diameter,
        seeds: curve.seeds,
        binned_max: m.map(|m| Est {
            value: m.mean,
            se: m.se,
        }),
        h_at_max: m.map(|m| m.h_at_max),
        fit: FIT_NAMES.map(|n| est(&fit, n, &group)),
        f_c_wall: row.map(|r| Est {
            value: r.f_c,
            se: r.f_c_se.is_finite().then_some(r.f_c_se),
        }),
        band: row.map(|r| (r.band.lo, r.band.hi)),
        curve,
    })
}

/// The arms in `dir`: its subfolders holding at least one finished `seed{S}/` run (with a
/// run.json), sorted by name.
pub fn arm_folders(dir: &Path) -> Result<Vec<(String, PathBuf)>> {
    let rd = std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))?;
    let mut v = vec![];
    for e in rd.flatten() {
        let p = e.path();
        if !p.is_dir() {
            continue;
        }
        let set = SeedSet {
            diameter: 0.0,
            dir: p.clone(),
        };
        if !seed_runs(&set)?.is_empty() {
            v.push((e.file_name().to_string_lossy().to_string(), p));
        }
    }
    v.sort();
    Ok(v)
}

/// A paper set at diameter `d` (cylinder).
pub fn paper_row(path: &Path, d: f64) -> Result<PaperRow> {
    let m = ModelFile::load(path)?;
    let p = m.params_for(d)?;
    let model = Model::new(p, Column::new(Geometry::Cylinder, d)?)?;
    let s = model.summary(&Solver::default())?;
    Ok(PaperRow {
        name: m.name.clone(),
        values: [
            Some(p.h_a),
            Some(p.h_star),
            s.h_d,
            Some(p.xi),
            Some(p.f_c),
            Some(p.k),
        ],
        excess: s.excess,
        params: p,
    })
}

/// `janssen ensemble protocol`: the arms `(name, folder)` and the paper's model files, written
/// to `out/protocol.csv`.
pub fn open_question(
    arms: &[(String, PathBuf)],
    paper: &[PathBuf],
    bins: &Bins,
    spec: &EnsembleFitSpec,
    window: Window,
    out: &Path,
) -> Result<(OpenQuestion, PathBuf)> {
    let rows = arms
        .iter()
        .map(|(n, d)| arm(n, d, bins, spec, window))
        .collect::<Result<Vec<_>>>()?;
    let d = rows.first().map(|r| r.diameter).unwrap_or(8.0);
    let paper = paper
        .iter()
        .map(|p| paper_row(p, d))
        .collect::<Result<Vec<_>>>()?;
    let q = OpenQuestion { arms: rows, paper };
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let file = out.join("protocol.csv");
    write_atomic(&file, q.csv().as_bytes())?;
    Ok((q, file))
}

fn cell(v: Option<f64>) -> String {
    fixed6(v.unwrap_or(f64::NAN))
}

/// `value ± s.e.` to `p` decimals; an s.e. that would print as zero gets the decimals of its
/// first significant digit (and the value with it), so that "± 0.000" never hides an error.
fn pm(e: Option<Est>, p: usize) -> String {
    match e {
        Some(Est { value, se: Some(s) }) => {
            let p = if s > 0.0 && s < 0.5 * 10f64.powi(-(p as i32)) {
                (-s.log10()).ceil() as usize
            } else {
                p
            };
            format!("{value:.p$} ± {s:.p$}")
        }
        Some(Est { value, se: None }) => format!("{value:.p$}"),
        None => "–".into(),
    }
}

impl OpenQuestion {
    /// `protocol.csv`: one row per arm, then the paper's sets (`source` says which is which).
    pub fn csv(&self) -> String {
        let mut t = String::from("# simulated (3D DEM) arms of the open question, and the paper's parameter sets (model files) at the arms' D: binned maximum of m_a/m - 1 (mean and s.e. over seeds); h_a, h_star, h_d, xi, f_c, k from the replicate-aware fit (between-seed s.e. from the cluster bootstrap; empty when not determined); f_c_wall = band mean of the measured wall friction per contact [Mg], band = measured depth range [sigma]\n");
        t.push_str("source,name,diameter_sigma,seeds,binned_max,binned_max_se,h_at_max");
        for n in FIT_NAMES {
            let _ = write!(t, ",{n},{n}_se");
        }
        t.push_str(",f_c_wall,f_c_wall_se,band_lo,band_hi\n");
        for a in &self.arms {
            let _ = write!(
                t,
                "simulated,{},{},{},{},{},{}",
                a.name,
                a.diameter,
                a.seeds,
                cell(a.binned_max.map(|e| e.value)),
                cell(a.binned_max.and_then(|e| e.se)),
                cell(a.h_at_max)
            );
            for e in &a.fit {
                let _ = write!(
                    t,
                    ",{},{}",
                    cell(e.map(|e| e.value)),
                    cell(e.and_then(|e| e.se))
                );
            }
            let _ = writeln!(
                t,
                ",{},{},{},{}",
                cell(a.f_c_wall.map(|e| e.value)),
                cell(a.f_c_wall.and_then(|e| e.se)),
                cell(a.band.map(|b| b.0)),
                cell(a.band.map(|b| b.1))
            );
        }
        let d = self.arms.first().map(|a| a.diameter).unwrap_or(f64::NAN);
        for p in &self.paper {
            let _ = write!(t, "paper model,{},{d},,{},,", p.name, cell(Some(p.excess)));
            for v in &p.values {
                let _ = write!(t, ",{},", cell(*v));
            }
            t.push_str(",,,\n");
        }
        t
    }

    /// The table for the terminal and the docs (Markdown).
    pub fn report(&self) -> String {
        let mut t = String::from("| arm | seeds | binned max − 1 | at h [σ] | h_a [σ] | h* [σ] | h_d [σ] | ξ [σ] | F_c fit [Mg] | k | F_c at the wall [Mg] (band [σ]) |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
        for a in &self.arms {
            let _ = writeln!(
                t,
                "| {} (simulated) | {} | {} | {} | {} | {} | {} | {} | {} | {} | {}{} |",
                a.name,
                a.seeds,
                pm(a.binned_max, 3),
                a.h_at_max.map(|h| format!("{h}")).unwrap_or("–".into()),
                pm(a.fit[0], 1),
                pm(a.fit[1], 1),
                pm(a.fit[2], 1),
                pm(a.fit[3], 1),
                pm(a.fit[4], 2),
                pm(a.fit[5], 3),
                pm(a.f_c_wall, 3),
                a.band
                    .map(|b| format!(" ({}–{})", b.0, b.1))
                    .unwrap_or_default()
            );
        }
        for p in &self.paper {
            let v = |i: usize, d: usize| {
                p.values[i]
                    .map(|x| format!("{x:.d$}"))
                    .unwrap_or("–".into())
            };
            let _ = writeln!(
                t,
                "| {} (model at this D) | | {:.3} | | {} | {} | {} | {} | {} | {} | |",
                p.name,
                p.excess,
                v(0, 1),
                v(1, 1),
                v(2, 1),
                v(3, 1),
                v(4, 2),
                v(5, 3)
            );
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::{pm, Est};

    #[test]
    fn an_error_never_prints_as_zero() {
        let e = |value, se| Some(Est { value, se });
        assert_eq!(pm(e(0.059, Some(0.010)), 3), "0.059 ± 0.010");
        assert_eq!(pm(e(-0.009228, Some(0.000385)), 3), "-0.0092 ± 0.0004");
        assert_eq!(pm(e(5.2, Some(0.04)), 1), "5.20 ± 0.04");
        assert_eq!(pm(e(1.0, Some(0.0)), 3), "1.000 ± 0.000");
        assert_eq!(pm(e(0.029, None), 3), "0.029");
        assert_eq!(pm(None, 3), "–");
    }
}
