//! F_c(D), the premise of the 1/D law (paper Eq. maxan), from the wall stream of 3D runs
//! (`fw_bins.csv`, written with `[output] wall_stream = true`).
//!
//! The paper's argument for max(m_a/m) − 1 ∝ 1/D runs through the compressive band of the wall
//! friction: Eq. maxan gives max − 1 = |F_c| n_c(D) (1 − h_a/h*)/(ρ g A), and n_c ∝ D, A ∝ D², so
//! the law holds if the band's mean wall friction per contact, F_c, does not depend on D. This
//! module measures F_c per run directly at the wall, from every settled record of the run, and
//! tests that premise:
//!
//! - **the band** `[lo, hi)` (depth below the pile top, whole 1σ bins) is given, or measured per
//!   D ([`BandChoice::Measured`]): from the seeds' pooled profile, the deepest-reaching run of
//!   bins with ⟨F_w⟩ < 0 around the most negative bin (the measured profile is a smooth dip,
//!   not the model's step: its ends stand for h_a and h*). Chosen from the same data, so the
//!   seed errors below are slightly optimistic;
//! - **F_c of one run**: the contact-weighted mean of the vertical wall friction f_t,up over the
//!   band's bins, summed over the settled records whose fill height is in the window
//!   ([`Window`]);
//! - **n_c of one run**: wall contacts per σ of depth in the band (the mean over the band's bins
//!   of contacts per record that had a contact in the bin);
//! - **λ = ρ g A of one run**: weight per unit height, m/h at the settled reading nearest
//!   h = hi (the formula's ρ is taken at h*); measured, so no φ is assumed;
//! - **predicted excess of one run**: |F_c| n_c (1 − lo/hi)/λ, the band's ends standing for
//!   h_a and h*;
//! - per D: mean and standard error over seeds of each (the seeds are the independent samples;
//!   the records of one run are correlated);
//! - over D ≥ `min_diameter`: χ² of the per-D F_c against their weighted mean (is F_c constant?),
//!   and the weighted slope of ln|F_c| on ln D with its standard error (0 if F_c is constant).

use crate::analysis::ensemble3d::power_law;
use crate::analysis::mechanism::mean_se;
use crate::dem::wall_stream::{fw_stream_of_run, FwBin, Window};
use crate::error::{Error, Result};
use crate::fit::ensemble::{self, read_replicate, Bins};
use crate::fit::stats::chi2_sf;
use crate::io::atomic::write_atomic;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// How the band is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BandChoice {
    /// The same depth range for every D.
    Fixed(Band),
    /// Per D, from the pooled measured profile (module docs).
    Measured,
}

/// The compressive band as a depth range `[lo, hi)` below the pile top \[σ\], whole 1σ bins.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Band {
    /// Upper end (shallow): stands for h_a.
    pub lo: f64,
    /// Lower end (deep): stands for h*.
    pub hi: f64,
}

impl Band {
    /// Whether a depth bin lies inside the band.
    pub fn holds(&self, b: &FwBin) -> bool {
        b.depth_lo >= self.lo && b.depth_hi <= self.hi
    }
}

/// One run's band numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct FcSeed {
    /// Column diameter \[σ\].
    pub diameter: f64,
    /// Seed.
    pub seed: u64,
    /// Wall contacts in the band, summed over the records.
    pub contacts: u64,
    /// Band mean of f_t,up per contact \[Mg\] (negative = compressive).
    pub f_c: f64,
    /// Wall contacts per σ of depth in the band.
    pub n_c: f64,
    /// Weight per unit height λ = ρ g A \[Mg/σ\].
    pub lambda: f64,
    /// |F_c| n_c (1 − lo/hi)/λ (0 when F_c ≥ 0: no compressive band, no excess).
    pub predicted_excess: f64,
}

/// One diameter over its seeds (means and standard errors over seeds; s.e. NaN for one seed).
#[derive(Debug, Clone, PartialEq)]
pub struct FcRow {
    /// Column diameter \[σ\].
    pub diameter: f64,
    /// The band used at this D.
    pub band: Band,
    /// Seeds with contacts in the band.
    pub seeds: usize,
    /// Wall contacts in the band, summed over seeds and records.
    pub contacts: u64,
    /// F_c \[Mg\].
    pub f_c: f64,
    /// Its s.e. over seeds.
    pub f_c_se: f64,
    /// n_c \[1/σ\].
    pub n_c: f64,
    /// Its s.e.
    pub n_c_se: f64,
    /// λ \[Mg/σ\].
    pub lambda: f64,
    /// Predicted max(m_a/m) − 1 (Eq. maxan).
    pub predicted_excess: f64,
    /// Its s.e. over seeds (the per-seed predictions' scatter: errors of F_c, n_c and λ
    /// propagated together with their correlations).
    pub predicted_excess_se: f64,
    /// The measured binned maximum of m_a/m − 1 of the same runs and its s.e. (fit::ensemble's
    /// definition, 2σ bins from 4σ to 16σ), when known.
    pub binned_max: Option<(f64, Option<f64>)>,
}

/// Is F_c constant over D? (rows with D ≥ `min_diameter` and a finite s.e.)
#[derive(Debug, Clone, PartialEq)]
pub struct FcTest {
    /// Smallest diameter in the test \[σ\].
    pub min_diameter: f64,
    /// Diameters used.
    pub points: usize,
    /// Weighted mean F_c \[Mg\] and its s.e.
    pub f_c_mean: f64,
    /// Its s.e.
    pub f_c_mean_se: f64,
    /// χ² of the per-D values against the weighted mean.
    pub chi2: f64,
    /// Degrees of freedom (points − 1).
    pub dof: usize,
    /// P(χ² ≥ observed) for a constant F_c.
    pub p: f64,
    /// Slope of ln|F_c| on ln D (weighted; 0 for a constant F_c, −1 would cancel the 1/D law's
    /// premise into 1/D²).
    pub slope: Option<(f64, f64)>,
}

/// The F_c(D) study.
#[derive(Debug, Clone, PartialEq)]
pub struct FcStudy {
    /// How the band was chosen.
    pub band: BandChoice,
    /// The fill-height window of the records.
    pub window: Window,
    /// Per run.
    pub seeds: Vec<FcSeed>,
    /// Per diameter.
    pub rows: Vec<FcRow>,
    /// The test of the premise (None with fewer than two usable diameters).
    pub test: Option<FcTest>,
}

/// One run's band numbers from its depth bins, None when the band holds no wall contact (a
/// column filled to less than the band's depth).
pub fn fc_seed(
    bins: &[FwBin],
    run: &Path,
    diameter: f64,
    seed: u64,
    band: Band,
) -> Result<Option<FcSeed>> {
    let inside: Vec<&FwBin> = bins.iter().filter(|b| band.holds(b)).collect();
    let contacts: u64 = inside.iter().map(|b| b.contacts).sum();
    if contacts == 0 {
        return Ok(None);
    }
    let f_c = inside
        .iter()
        .map(|b| b.fw_mean * b.contacts as f64)
        .sum::<f64>()
        / contacts as f64;
    let n_c = inside
        .iter()
        .map(|b| b.contacts as f64 / b.records as f64 / (b.depth_hi - b.depth_lo))
        .sum::<f64>()
        / inside.len() as f64;
    let lambda = weight_per_height(run, band.hi)?;
    let predicted_excess = (-f_c).max(0.0) * n_c * (1.0 - band.lo / band.hi) / lambda;
    Ok(Some(FcSeed {
        diameter,
        seed,
        contacts,
        f_c,
        n_c,
        lambda,
        predicted_excess,
    }))
}

/// The measured band of pooled depth bins (contact-weighted over runs): around the most
/// negative bin, the bins with ⟨F_w⟩ < 0 next to it on both sides; None when no bin is negative.
pub fn measured_band(runs: &[Vec<FwBin>]) -> Option<Band> {
    let n = runs.iter().map(|r| r.len()).max()?;
    let mut sum = vec![(0.0f64, 0u64); n];
    for r in runs {
        for b in r {
            let k = b.depth_lo as usize;
            if k < n {
                sum[k].0 += b.fw_mean * b.contacts as f64;
                sum[k].1 += b.contacts;
            }
        }
    }
    let mean: Vec<f64> = sum
        .iter()
        .map(|&(f, c)| if c > 0 { f / c as f64 } else { f64::NAN })
        .collect();
    let (kmin, &vmin) = mean
        .iter()
        .enumerate()
        .filter(|(_, v)| v.is_finite())
        .min_by(|a, b| a.1.total_cmp(b.1))?;
    if vmin >= 0.0 {
        return None;
    }
    let neg = |k: usize| mean[k] < 0.0;
    let mut lo = kmin;
    while lo > 0 && neg(lo - 1) {
        lo -= 1;
    }
    let mut hi = kmin + 1;
    while hi < n && neg(hi) {
        hi += 1;
    }
    Some(Band {
        lo: lo as f64,
        hi: hi as f64,
    })
}

/// m/h at the settled reading of `run/readings.csv` nearest height `h` \[Mg/σ\] (g = 1).
pub fn weight_per_height(run: &Path, h: f64) -> Result<f64> {
    let path = run.join("readings.csv");
    let rep = read_replicate(&path, "run", None)?;
    rep.series
        .points
        .iter()
        .filter(|p| p.height > 0.0)
        .min_by(|a, b| (a.height - h).abs().total_cmp(&(b.height - h).abs()))
        .map(|p| p.added_mass / p.height)
        .ok_or_else(|| {
            Error::input(
                path.display().to_string(),
                "no settled reading with a positive height",
                "give a run folder whose deposition has settled records",
            )
        })
}

/// The study over runs `(D, seed, folder)`; the test uses the diameters ≥ `min_diameter`.
pub fn fc_study(
    runs: &[(f64, u64, PathBuf)],
    choice: BandChoice,
    window: Window,
    min_diameter: f64,
) -> Result<FcStudy> {
    if let BandChoice::Fixed(band) = choice {
        if !(band.lo >= 0.0 && band.hi > band.lo) {
            return Err(Error::input(
                "--band",
                format!("the band [{}, {}) is empty", band.lo, band.hi),
                "give LO:HI with 0 ≤ LO < HI in σ of depth, e.g. 6:11, or `measured`",
            ));
        }
    }
    let mut diameters: Vec<f64> = runs.iter().map(|r| r.0).collect();
    diameters.sort_by(f64::total_cmp);
    diameters.dedup();
    let (mut seeds, mut rows) = (vec![], vec![]);
    for &d in &diameters {
        let of: Vec<&(f64, u64, PathBuf)> = runs.iter().filter(|r| r.0 == d).collect();
        let bins = of
            .iter()
            .map(|r| fw_stream_of_run(&r.2, window))
            .collect::<Result<Vec<_>>>()?;
        let band = match choice {
            BandChoice::Fixed(b) => Some(b),
            BandChoice::Measured => measured_band(&bins),
        };
        let Some(band) = band else { continue };
        let mut per = vec![];
        for (r, b) in of.iter().zip(&bins) {
            per.extend(fc_seed(b, &r.2, d, r.1, band)?);
        }
        if per.is_empty() {
            continue;
        }
        let stat = |f: &dyn Fn(&FcSeed) -> f64| {
            let v: Vec<f64> = per.iter().map(f).collect();
            mean_se(&v)
        };
        let (f_c, f_c_se, n) = stat(&|s| s.f_c);
        let (n_c, n_c_se, _) = stat(&|s| s.n_c);
        let (lambda, _, _) = stat(&|s| s.lambda);
        let (pe, pe_se, _) = stat(&|s| s.predicted_excess);
        rows.push(FcRow {
            diameter: d,
            band,
            seeds: n,
            contacts: per.iter().map(|s| s.contacts).sum(),
            f_c,
            f_c_se,
            n_c,
            n_c_se,
            lambda,
            predicted_excess: pe,
            predicted_excess_se: pe_se,
            binned_max: None,
        });
        seeds.extend(per);
    }
    let test = constancy(&rows, min_diameter);
    Ok(FcStudy {
        band: choice,
        window,
        seeds,
        rows,
        test,
    })
}

/// χ² against a constant and the ln-ln slope over the rows with D ≥ `min_diameter`.
fn constancy(rows: &[FcRow], min_diameter: f64) -> Option<FcTest> {
    let use_: Vec<&FcRow> = rows
        .iter()
        .filter(|r| r.diameter >= min_diameter && r.f_c_se.is_finite() && r.f_c_se > 0.0)
        .collect();
    if use_.len() < 2 {
        return None;
    }
    let w: Vec<f64> = use_.iter().map(|r| 1.0 / (r.f_c_se * r.f_c_se)).collect();
    let sw: f64 = w.iter().sum();
    let mean = use_.iter().zip(&w).map(|(r, w)| w * r.f_c).sum::<f64>() / sw;
    let chi2: f64 = use_
        .iter()
        .zip(&w)
        .map(|(r, w)| w * (r.f_c - mean).powi(2))
        .sum();
    let dof = use_.len() - 1;
    let pts: Vec<(f64, f64, f64)> = use_
        .iter()
        .map(|r| (r.diameter, -r.f_c, r.f_c_se))
        .collect();
    Some(FcTest {
        min_diameter,
        points: use_.len(),
        f_c_mean: mean,
        f_c_mean_se: (1.0 / sw).sqrt(),
        chi2,
        dof,
        p: chi2_sf(chi2, dof as f64),
        slope: power_law(&pts).map(|(_, s, se, _)| (s, se)),
    })
}

/// A weighted power law excess = c·D^slope fitted over some diameters ([`power_law`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowerLaw {
    /// Amplitude c (the excess at D = 1σ).
    pub c: f64,
    /// Exponent: −1 for the 1/D law.
    pub slope: f64,
    /// Standard error of the exponent.
    pub se: f64,
    /// Diameters used.
    pub points: usize,
}

impl PowerLaw {
    /// The fitted excess at diameter `d`.
    pub fn at(&self, d: f64) -> f64 {
        self.c * d.powf(self.slope)
    }
}

/// A set of runs of one diameter in `seed{S}/` folders (for columns made outside a diameter
/// sweep, e.g. the tall D = 8σ columns).
#[derive(Debug, Clone, PartialEq)]
pub struct SeedSet {
    /// Column diameter \[σ\].
    pub diameter: f64,
    /// Folder holding `seed{S}/`.
    pub dir: PathBuf,
}

/// The finished runs (with a run.json) in `dir/seed{S}/` with the set's diameter, sorted by
/// seed ([`crate::analysis::mechanism::seed_runs`]).
pub fn seed_runs(set: &SeedSet) -> Result<Vec<(f64, u64, PathBuf)>> {
    Ok(crate::analysis::mechanism::seed_runs(&set.dir, false)?
        .into_iter()
        .map(|r| (set.diameter, r.seed, r.path))
        .collect())
}

/// `janssen ensemble fc`: the study over the diameter sweeps `sweeps` (`D{D}/seed{S}/`) and the
/// single-diameter sets `sets`, written to `out/fc_by_diameter.csv` and `out/fc_by_seed.csv`.
pub fn fc_job(
    sweeps: &[PathBuf],
    sets: &[SeedSet],
    band: BandChoice,
    window: Window,
    min_diameter: f64,
    out: &Path,
) -> Result<(FcStudy, Vec<PathBuf>)> {
    let mut runs = vec![];
    for d in sweeps {
        runs.extend(crate::analysis::mechanism::ensemble_runs(d)?);
    }
    for s in sets {
        runs.extend(seed_runs(s)?);
    }
    if runs.is_empty() {
        return Err(Error::input(
            "fc",
            "no finished runs (folders with run.json) in the given sweeps and sets",
            "give a sweep folder with D{D}/seed{S}/ runs made with [output] wall_stream = true",
        ));
    }
    let mut study = fc_study(&runs, band, window, min_diameter)?;
    let mut maxima = vec![];
    for d in sweeps.iter().chain(sets.iter().map(|s| &s.dir)) {
        if !runs.iter().any(|r| r.2.starts_with(d)) {
            continue; // a set with no finished run yet
        }
        for e in ensemble::load_dir(d)? {
            if let Some(m) = ensemble::binned_curve(&e, &Bins::default()).max() {
                maxima.push((e.diameter, (m.mean, m.se)));
            }
        }
    }
    for r in &mut study.rows {
        r.binned_max = maxima.iter().find(|m| m.0 == r.diameter).map(|m| m.1);
    }
    let files = vec![out.join("fc_by_diameter.csv"), out.join("fc_by_seed.csv")];
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    write_atomic(&files[0], study.csv().as_bytes())?;
    write_atomic(&files[1], study.seeds_csv().as_bytes())?;
    Ok((study, files))
}

/// A table cell: six decimals, empty for a value that is not finite (unknown or undefined).
pub fn fixed6(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.6}")
    } else {
        String::new()
    }
}

impl FcStudy {
    /// The band and the fill window in a few words, for a figure title.
    pub fn band_label(&self) -> String {
        let w = self.window;
        let fills = match (w.lo.is_finite(), w.hi.is_finite()) {
            (false, false) => String::new(),
            (_, true) => format!(", fills {}–{}σ", w.lo.max(0.0), w.hi),
            (true, false) => format!(", fills from {}σ", w.lo),
        };
        match self.band {
            BandChoice::Fixed(b) => format!("band {}–{}σ deep{fills}", b.lo, b.hi),
            BandChoice::Measured => format!("each D's own band{fills}"),
        }
    }

    fn band_text(&self) -> String {
        match self.band {
            BandChoice::Fixed(b) => format!("depth [{}, {}) sigma below the pile top", b.lo, b.hi),
            BandChoice::Measured => "measured per D: the bins with <F_w> < 0 around the most negative one of the pooled profile (band_lo, band_hi)".into(),
        }
    }

    fn head(&self, what: &str) -> String {
        format!(
            "# simulated (3D DEM): {what}; band = {}; records with fill height in [{}, {}) sigma, settled records only\n# f_c = contact-weighted mean of the vertical wall friction per contact in the band [Mg] (negative = compressive); n_c = wall contacts per sigma of depth in the band; lambda = weight per unit height m/h at the reading nearest h = band_hi [Mg/sigma]; predicted_excess = |f_c| n_c (1 - band_lo/band_hi)/lambda (paper Eq. maxan); errors are standard errors over seeds (empty for one seed)\n",
            self.band_text(), self.window.lo, self.window.hi
        )
    }

    /// `fc_by_diameter.csv`: one row per D.
    pub fn csv(&self) -> String {
        let mut t = self.head("F_c(D), the premise of the 1/D law, per diameter");
        t.push_str("diameter_sigma,band_lo,band_hi,seeds,contacts,f_c,f_c_se,n_c,n_c_se,lambda,predicted_excess,predicted_excess_se,binned_max,binned_max_se\n");
        for r in &self.rows {
            let _ = writeln!(
                t,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                r.diameter,
                r.band.lo,
                r.band.hi,
                r.seeds,
                r.contacts,
                fixed6(r.f_c),
                fixed6(r.f_c_se),
                fixed6(r.n_c),
                fixed6(r.n_c_se),
                fixed6(r.lambda),
                fixed6(r.predicted_excess),
                fixed6(r.predicted_excess_se),
                fixed6(r.binned_max.map(|m| m.0).unwrap_or(f64::NAN)),
                fixed6(r.binned_max.and_then(|m| m.1).unwrap_or(f64::NAN))
            );
        }
        t
    }

    /// `fc_by_seed.csv`: one row per run.
    pub fn seeds_csv(&self) -> String {
        let mut t = self.head("F_c per run");
        t.push_str("diameter_sigma,seed,contacts,f_c,n_c,lambda,predicted_excess\n");
        for s in &self.seeds {
            let _ = writeln!(
                t,
                "{},{},{},{},{},{},{}",
                s.diameter,
                s.seed,
                s.contacts,
                fixed6(s.f_c),
                fixed6(s.n_c),
                fixed6(s.lambda),
                fixed6(s.predicted_excess)
            );
        }
        t
    }

    /// The weighted ln-ln slopes of the predicted (Eq. maxan from the wall) and the binned
    /// maximum excess against D, over the rows with D ≥ `min_diameter`, a positive excess and
    /// a seed error ([`power_law`]): ("predicted", fit), ("binned", fit).
    pub fn excess_slopes(&self, min_diameter: f64) -> [(&'static str, Option<PowerLaw>); 2] {
        let rows = || self.rows.iter().filter(move |r| r.diameter >= min_diameter);
        let predicted: Vec<(f64, f64, f64)> = rows()
            .map(|r| (r.diameter, r.predicted_excess, r.predicted_excess_se))
            .collect();
        let binned: Vec<(f64, f64, f64)> = rows()
            .filter_map(|r| {
                let (m, se) = r.binned_max?;
                Some((r.diameter, m, se?))
            })
            .collect();
        let fit = |p: &[(f64, f64, f64)]| {
            power_law(p).map(|(c, slope, se, points)| PowerLaw {
                c,
                slope,
                se,
                points,
            })
        };
        [("predicted", fit(&predicted)), ("binned", fit(&binned))]
    }

    /// The table and the test, for the terminal.
    pub fn report(&self) -> String {
        let mut t = format!(
            "F_c(D) from the wall stream (simulated): band {}, fill heights [{}, {})σ\n",
            self.band_text(),
            self.window.lo,
            self.window.hi
        );
        t.push_str(
            "  D [σ]  band [σ]  seeds   F_c [Mg]            n_c [1/σ]        predicted max − 1   binned max − 1\n",
        );
        let pm = |v: f64, se: f64, p: usize| {
            if se.is_finite() {
                format!("{v:.p$} ± {se:.p$}")
            } else {
                format!("{v:.p$} (1 seed)")
            }
        };
        for r in &self.rows {
            let _ = writeln!(
                t,
                "  {:>5}  {:>8}  {:>5}   {:<18}  {:<15}  {:<18}  {}",
                r.diameter,
                format!("{}–{}", r.band.lo, r.band.hi),
                r.seeds,
                pm(r.f_c, r.f_c_se, 3),
                pm(r.n_c, r.n_c_se, 2),
                pm(r.predicted_excess, r.predicted_excess_se, 4),
                r.binned_max
                    .map(|m| pm(m.0, m.1.unwrap_or(f64::NAN), 4))
                    .unwrap_or("–".into())
            );
        }
        match &self.test {
            Some(x) => {
                let _ = writeln!(
                    t,
                    "  D ≥ {}σ ({} diameters): weighted mean F_c = {:.3} ± {:.3} Mg; χ² against a constant = {:.2} for {} dof, P(χ² larger) = {:.3}",
                    x.min_diameter, x.points, x.f_c_mean, x.f_c_mean_se, x.chi2, x.dof, x.p
                );
                if let Some((s, se)) = x.slope {
                    let _ = writeln!(
                        t,
                        "  slope of ln|F_c| on ln D = {s:.2} ± {se:.2} (0 for a D-independent F_c, the premise of 1/D)"
                    );
                }
                for (what, fit) in self.excess_slopes(x.min_diameter) {
                    if let Some(PowerLaw {
                        slope: s,
                        se,
                        points: n,
                        ..
                    }) = fit
                    {
                        let _ = writeln!(
                            t,
                            "  slope of ln({what} max − 1) on ln D = {s:.2} ± {se:.2} over {n} diameters ≥ {}σ with a positive excess (−1 for the 1/D law)",
                            x.min_diameter
                        );
                    }
                }
            }
            None => {
                t.push_str("  fewer than two diameters with a seed error: no test of constancy\n")
            }
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(d: f64, f_c: f64, se: f64) -> FcRow {
        FcRow {
            diameter: d,
            band: Band { lo: 6.0, hi: 11.0 },
            seeds: 4,
            contacts: 100,
            f_c,
            f_c_se: se,
            n_c: 1.0,
            n_c_se: 0.1,
            lambda: 1.0,
            predicted_excess: 0.0,
            predicted_excess_se: 0.0,
            binned_max: None,
        }
    }

    #[test]
    fn a_constant_f_c_has_chi2_zero_and_a_flat_slope() {
        let rows = [
            row(3.0, -0.2, 0.02),
            row(4.0, -0.2, 0.01),
            row(8.0, -0.2, 0.04),
        ];
        let t = constancy(&rows, 3.0).unwrap();
        assert_eq!((t.points, t.dof), (3, 2));
        assert!(t.chi2.abs() < 1e-20 && (t.p - 1.0).abs() < 1e-12);
        assert!((t.f_c_mean + 0.2).abs() < 1e-15);
        // weights 2500, 10000, 625: s.e. of the mean = 1/√13125
        assert!((t.f_c_mean_se - (1.0f64 / 13125.0).sqrt()).abs() < 1e-15);
        let (s, _) = t.slope.unwrap();
        assert!(s.abs() < 1e-12, "{s}");
    }

    #[test]
    fn f_c_falling_as_one_over_d_gives_slope_minus_one_and_a_large_chi2() {
        // F_c = −0.8/D with 2 % errors: χ² is large, the slope is −1
        let rows: Vec<FcRow> = [2.0, 4.0, 8.0]
            .iter()
            .map(|&d| row(d, -0.8 / d, 0.02 * 0.8 / d))
            .collect();
        let t = constancy(&rows, 2.0).unwrap();
        let (s, se) = t.slope.unwrap();
        assert!((s + 1.0).abs() < 1e-9, "{s} ± {se}");
        assert!(t.chi2 > 100.0 && t.p < 1e-6, "{} {}", t.chi2, t.p);
        // below min_diameter rows are left out
        let t = constancy(&rows, 3.0).unwrap();
        assert_eq!(t.points, 2);
    }

    #[test]
    fn excess_falling_as_one_over_d_gives_slope_minus_one() {
        // predicted 0.12/D (5 % errors) and binned 0.2/D (10 %) from D = 3σ; D = 2σ, whose
        // excess is negative and below the cut, and a row without a seed error are left out
        let mut rows: Vec<FcRow> = [2.0, 3.0, 4.0, 6.0, 12.0]
            .iter()
            .map(|&d| {
                let mut r = row(d, -0.1, 0.01);
                r.predicted_excess = 0.12 / d;
                r.predicted_excess_se = 0.05 * 0.12 / d;
                r.binned_max = Some((0.2 / d, Some(0.02 / d)));
                r
            })
            .collect();
        rows[0].binned_max = Some((-0.05, Some(0.01)));
        rows[4].binned_max = Some((0.2 / 12.0, None));
        let study = FcStudy {
            band: BandChoice::Measured,
            window: Window::ALL,
            seeds: vec![],
            rows,
            test: None,
        };
        let [(pw, p), (bw, b)] = study.excess_slopes(3.0);
        assert_eq!((pw, bw), ("predicted", "binned"));
        let p = p.unwrap();
        assert!((p.slope + 1.0).abs() < 1e-9 && p.points == 4, "{p:?}");
        assert!(
            (p.c - 0.12).abs() < 1e-9 && (p.at(6.0) - 0.02).abs() < 1e-9,
            "{p:?}"
        );
        let b = b.unwrap();
        assert!((b.slope + 1.0).abs() < 1e-9 && b.points == 3, "{b:?}");
        assert!((b.c - 0.2).abs() < 1e-9, "{b:?}");
        let [(_, p), _] = study.excess_slopes(12.0);
        assert!(p.is_none(), "one diameter has no slope");
    }

    fn bin(lo: f64, fw: f64, contacts: u64) -> FwBin {
        FwBin {
            depth_lo: lo,
            depth_hi: lo + 1.0,
            contacts,
            records: 10,
            fw_mean: fw,
            fw_sd: 0.1,
            fn_mean: 1.0,
        }
    }

    #[test]
    fn the_measured_band_is_the_negative_run_around_the_deepest_dip() {
        // run a: a shallow negative bin at 0, positive at 1, the dip 3..6, positive below;
        // run b weighs bin 2 negative enough (by contacts) to join the dip
        let a = vec![
            bin(0.0, -0.01, 10),
            bin(1.0, 0.02, 10),
            bin(2.0, 0.01, 10),
            bin(3.0, -0.05, 10),
            bin(4.0, -0.2, 10),
            bin(5.0, -0.1, 10),
            bin(6.0, 0.3, 10),
        ];
        let band = measured_band(std::slice::from_ref(&a)).unwrap();
        assert_eq!((band.lo, band.hi), (3.0, 6.0));
        let b = vec![bin(2.0, -0.05, 30)];
        let band = measured_band(&[a.clone(), b]).unwrap();
        assert_eq!((band.lo, band.hi), (2.0, 6.0));
        // nothing negative: no band
        let up = vec![bin(0.0, 0.1, 5), bin(1.0, 0.2, 5)];
        assert!(measured_band(&[up]).is_none());
    }
}
