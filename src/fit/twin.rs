//! Twin experiment for replicate-aware fits: synthetic replicates from known reverse-model
//! parameters with realistic seed-to-seed scatter, fitted by the cluster bootstrap
//! ([`super::replicates`]) many times over, to count how often the stated intervals cover the
//! truth.
//!
//! Synthetic seed s (readings at h = h_min, h_min + Δh, …, h_max; m = ρAh):
//!
//! ```text
//! m_a/m = R(h; θ_true) + δ_s(h) + ε
//! ```
//!
//! with δ_s an Ornstein–Uhlenbeck process in h (stationary s.d. `correlated`, correlation length
//! `corr_length`): a deviation that persists along the column, different for every seed, as a
//! seed whose wedge forms early stays high over several σ; and ε white noise (s.d. `white`),
//! the record-to-record jitter. The ensemble mean curve is exactly R(h; θ_true), so the truth of
//! h_a, h*, h_d and max − 1 is well defined. Defaults give a binned maximum that varies by about
//! ±0.03 from seed to seed, as issue 10 reports at D = 4σ.
//!
//! For contrast the experiment also scores two intervals that ignore or mistreat the scatter:
//! the pooled fit's own standard error ("naive"), and a weighted fit of the binned seed means
//! with their standard errors as weights ("binned", 1σ bins, normal quantiles).

use super::ensemble::{binned_curve, Bins, Ensemble, Replicate};
use super::fitter::{self, FitConfig, StartValues};
use super::loss::Loss;
use super::models::LawKind;
use super::problem::Choices;
use super::readings::{Point, Series};
use super::replicates::{fit_replicates, ReplicateSettings};
use super::solvers::SolverSettings;
use super::stats;
use crate::continuum::{Column, Geometry, Model, Params, Solver};
use crate::error::{Error, Result};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::Serialize;
use std::fmt::Write as _;
use std::time::Instant;

/// What to simulate and how to fit it.
#[derive(Debug, Clone, Serialize)]
pub struct TwinSpec {
    /// True parameters.
    pub truth: Params,
    /// Column geometry.
    pub geometry: Geometry,
    /// Column size (σ).
    pub diameter: f64,
    /// Replicates (seeds) per synthetic ensemble.
    pub seeds: usize,
    /// Lowest reading height (σ).
    pub h_min: f64,
    /// Highest reading height (σ).
    pub h_max: f64,
    /// Spacing of the readings (σ).
    pub spacing: f64,
    /// White record-to-record noise on m_a/m (s.d.).
    pub white: f64,
    /// Stationary s.d. of the per-seed correlated deviation of m_a/m.
    pub correlated: f64,
    /// Correlation length of that deviation (σ).
    pub corr_length: f64,
    /// Synthetic ensembles.
    pub trials: usize,
    /// Cluster-bootstrap replicates per ensemble.
    pub bootstrap: usize,
    /// Random seed.
    pub seed: u64,
    /// Parameters held at their true value in the fit (the rest of ξ, h_a, h*, F_c, k are free).
    pub fix: Vec<String>,
    /// Nelder–Mead starts of each ensemble fit (start: the truth).
    pub starts: usize,
    /// Continuum solver tolerance.
    pub rtol: f64,
}

impl Default for TwinSpec {
    /// D = 4σ, 6 seeds to 16σ, the paper's simulation parameters, 2% white noise and a 3%
    /// deviation correlated over 3σ.
    fn default() -> Self {
        TwinSpec {
            truth: Params::default(),
            geometry: Geometry::Cylinder,
            diameter: 4.0,
            seeds: 6,
            h_min: 1.0,
            h_max: 16.5,
            spacing: 0.25,
            white: 0.02,
            correlated: 0.03,
            corr_length: 3.0,
            trials: 100,
            bootstrap: 50,
            seed: 1,
            fix: vec![],
            starts: 2,
            rtol: 1e-8,
        }
    }
}

impl TwinSpec {
    /// Checks the spec; errors name the flag.
    pub fn validate(&self) -> Result<()> {
        self.truth.validate()?;
        Column::new(self.geometry, self.diameter)?;
        let bad = |flag: &str, msg: &str, hint: &str| Err(Error::input(flag, msg, hint));
        if self.seeds < 2 {
            return bad("--seeds", "need at least 2 replicates", "e.g. --seeds 6");
        }
        if !(self.h_min > 0.0 && self.h_max > self.h_min && self.spacing > 0.0) {
            return bad(
                "--heights",
                "need 0 < h_min < h_max and spacing > 0",
                "e.g. --heights 1:16.5:0.25",
            );
        }
        if !(self.white >= 0.0 && self.correlated >= 0.0 && self.corr_length > 0.0) {
            return bad(
                "--white/--correlated/--corr-length",
                "noise levels must be ≥ 0 and the length > 0",
                "e.g. --white 0.02 --correlated 0.03 --corr-length 3",
            );
        }
        if self.trials == 0 || self.bootstrap < 10 {
            return bad(
                "--trials/--bootstrap",
                "need ≥ 1 trial and ≥ 10 bootstrap replicates",
                "e.g. --trials 100 --bootstrap 50",
            );
        }
        Ok(())
    }

    /// The reading heights.
    pub fn heights(&self) -> Vec<f64> {
        let n = ((self.h_max - self.h_min) / self.spacing + 1e-9).floor() as usize;
        (0..=n)
            .map(|i| self.h_min + i as f64 * self.spacing)
            .collect()
    }

    /// The true values of the scored quantities: (name, value).
    pub fn truth_values(&self) -> Result<Vec<(&'static str, f64)>> {
        let col = Column::new(self.geometry, self.diameter)?;
        let m = Model::new(self.truth, col)?;
        let s = m.summary(&Solver::Exact { rtol: 1e-12 })?;
        let mut v = vec![
            ("h_a", self.truth.h_a),
            ("h_star", self.truth.h_star),
            ("excess", s.excess),
        ];
        if let Some(hd) = s.h_d {
            v.push(("h_d", hd));
        }
        v.retain(|(n, _)| !self.fix.iter().any(|f| f == n));
        Ok(v)
    }
}

/// One synthetic ensemble of `spec.seeds` replicates (series `twin_seed1`, …).
pub fn synth_replicates(spec: &TwinSpec, rng: &mut ChaCha8Rng) -> Result<Vec<Series>> {
    let col = Column::new(spec.geometry, spec.diameter)?;
    let model = Model::new(spec.truth, col)?;
    let h = spec.heights();
    let r = model.ratio(&h, &Solver::Exact { rtol: 1e-12 })?;
    let rho_a = col.bulk_density(spec.truth.phi) * col.area();
    let mut out = Vec::with_capacity(spec.seeds);
    for s in 0..spec.seeds {
        let z0: f64 = StandardNormal.sample(rng);
        let mut delta = spec.correlated * z0;
        let mut prev = h[0];
        let points = h
            .iter()
            .zip(&r)
            .enumerate()
            .map(|(i, (&hi, &ri))| {
                let a = (-(hi - prev) / spec.corr_length).exp();
                let z: f64 = StandardNormal.sample(rng);
                delta = a * delta + spec.correlated * (1.0 - a * a).sqrt() * z;
                prev = hi;
                let e: f64 = StandardNormal.sample(rng);
                let m = rho_a * hi;
                Point {
                    height: hi,
                    added_mass: m,
                    apparent_mass: m * (ri + delta + spec.white * e),
                    std: None,
                    line: i + 1,
                }
            })
            .collect();
        out.push(Series {
            name: format!("twin_seed{}", s + 1),
            column: col,
            points,
            source: "twin experiment (synthetic)".into(),
            heights_derived: false,
            masses_derived: false,
            grain: None,
        });
    }
    Ok(out)
}

/// Coverage of one quantity over the trials.
#[derive(Debug, Clone, Serialize)]
pub struct CoverageRow {
    /// Quantity.
    pub name: String,
    /// True value.
    pub truth: f64,
    /// Trials scored (fits that gave the quantity and its interval).
    pub trials: usize,
    /// Mean of the estimates.
    pub mean_estimate: f64,
    /// Standard deviation of the estimates over trials (the actual error).
    pub sd_estimate: f64,
    /// Mean cluster-bootstrap standard error (the stated error).
    pub mean_between_se: f64,
    /// Median within-fit standard error of the pooled fit (median: a near-degenerate ξ–k
    /// direction makes a few of them huge).
    pub median_within_se: f64,
    /// Fraction of 68% cluster-bootstrap t-intervals that hold the truth.
    pub cover68: f64,
    /// Fraction of 95% cluster-bootstrap t-intervals that hold the truth.
    pub cover95: f64,
    /// Same for estimate ± 1 within-fit s.e.
    pub naive68: f64,
    /// Same for estimate ± 1.96 within-fit s.e.
    pub naive95: f64,
    /// 95% coverage of the weighted fit of binned seed means (trials where it was scored).
    pub binned95: Option<f64>,
}

/// The result of a twin experiment.
#[derive(Debug, Clone, Serialize)]
pub struct TwinResult {
    /// The spec.
    pub spec: TwinSpec,
    /// Per quantity.
    pub rows: Vec<CoverageRow>,
    /// Trials whose ensemble fit failed.
    pub failed: usize,
    /// s.d. over seeds of the binned maximum (2σ bins from 4σ), averaged over trials: the
    /// seed-to-seed scatter the noise model produces.
    pub binned_max_seed_sd: f64,
    /// Wall-clock seconds.
    pub seconds: f64,
}

fn fit_config(spec: &TwinSpec, n_series: usize) -> FitConfig {
    FitConfig {
        choices: Choices {
            free: vec![],
            fix: spec.fix.iter().map(|f| (f.clone(), None)).collect(),
            per_series: vec![],
        },
        starts: StartValues {
            per_series: vec![spec.truth; n_series],
            z0: spec.truth.h_star,
        },
        loss: Loss::default(),
        // the twin experiment validated these intervals with absolute weights
        weights: Some(crate::fit::problem::Weights::Absolute),
        solver: SolverSettings {
            starts: spec.starts,
            seed: 1,
            nm_iters: 40,
            refine: 2,
            tol: 1e-10,
            lm_iters: 200,
        },
        rtol: spec.rtol,
        bootstrap: 0,
        bootstrap_seed: 1,
        predict_diameters: vec![],
    }
}

/// Weighted fit of the binned seed means (1σ bins): estimates and their se per quantity name.
fn binned_fit(spec: &TwinSpec, series: &[Series]) -> Option<Vec<(String, f64, f64)>> {
    let ens = Ensemble {
        geometry: spec.geometry,
        diameter: spec.diameter,
        replicates: series
            .iter()
            .enumerate()
            .map(|(i, s)| Replicate {
                label: s.name.clone(),
                seed: Some(i as u64 + 1),
                series: s.clone(),
            })
            .collect(),
    };
    let bins = Bins {
        start: spec.h_min.floor(),
        width: 1.0,
        stop: spec.h_max.floor(),
        min_records: 2,
    };
    let curve = binned_curve(&ens, &bins);
    let col = series[0].column;
    let rho_a = col.bulk_density(spec.truth.phi) * col.area();
    let points: Vec<Point> = curve
        .stats
        .iter()
        .enumerate()
        .filter_map(|(i, b)| {
            let se = b.se?;
            let m = rho_a * b.centre;
            Some(Point {
                height: b.centre,
                added_mass: m,
                apparent_mass: m * b.mean,
                std: Some(m * se),
                line: i + 1,
            })
        })
        .collect();
    let s = Series {
        name: "binned".into(),
        column: col,
        points,
        source: "binned seed means".into(),
        heights_derived: false,
        masses_derived: false,
        grain: None,
    };
    let f = fitter::fit(LawKind::Reverse, &[s], &fit_config(spec, 1)).ok()?;
    let mut out: Vec<(String, f64, f64)> = f
        .params
        .iter()
        .map(|p| (p.name.clone(), p.value, p.se))
        .collect();
    for d in &f.derived {
        if let Some(se) = d.se {
            if d.name == "h_d" || d.name == "excess" {
                out.push((d.name.clone(), d.value, se));
            }
        }
    }
    Some(out)
}

/// Runs the twin experiment.
pub fn run_twin(spec: &TwinSpec) -> Result<TwinResult> {
    spec.validate()?;
    let t0 = Instant::now();
    let truth = spec.truth_values()?;
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let nq = truth.len();
    let mut est: Vec<Vec<f64>> = vec![vec![]; nq];
    let mut bse: Vec<Vec<f64>> = vec![vec![]; nq];
    let mut wse: Vec<Vec<f64>> = vec![vec![]; nq];
    let mut c68 = vec![0usize; nq];
    let mut c95 = vec![0usize; nq];
    let mut n68 = vec![0usize; nq];
    let mut n95 = vec![0usize; nq];
    let mut b95 = vec![(0usize, 0usize); nq];
    let mut failed = 0;
    let mut max_sd = Vec::new();
    let z95 = stats::t_quantile(0.975, f64::INFINITY);
    let cfg = fit_config(spec, spec.seeds);
    for trial in 0..spec.trials {
        let series = synth_replicates(spec, &mut rng)?;
        // Seed-to-seed scatter of the binned maximum bin (issue 10's definition).
        let ens = super::ensemble::group_series(&series);
        let curve = binned_curve(&ens[0], &Bins::default());
        if let Some(m) = curve.max() {
            max_sd.push(m.se.unwrap_or(f64::NAN) * (spec.seeds as f64).sqrt());
        }
        let rs = ReplicateSettings {
            bootstrap: spec.bootstrap,
            seed: spec.seed.wrapping_mul(1_000_003).wrapping_add(trial as u64),
            single_fits: false,
            ..ReplicateSettings::default()
        };
        let Ok(fit) = fit_replicates(LawKind::Reverse, &series, &cfg, &rs) else {
            failed += 1;
            continue;
        };
        let binned = binned_fit(spec, &series);
        for (k, (name, tv)) in truth.iter().enumerate() {
            let Some(q) = fit.quantities.iter().find(|q| q.name == *name) else {
                continue;
            };
            let Some(b) = &q.between else { continue };
            est[k].push(q.value);
            bse[k].push(b.se);
            c68[k] += usize::from(b.lo68 <= *tv && *tv <= b.hi68);
            c95[k] += usize::from(b.lo95 <= *tv && *tv <= b.hi95);
            let w = q.within_se.unwrap_or(f64::NAN);
            wse[k].push(w);
            n68[k] += usize::from((q.value - tv).abs() <= w);
            n95[k] += usize::from((q.value - tv).abs() <= z95 * w);
            if let Some((_, v, se)) = binned
                .as_ref()
                .and_then(|b| b.iter().find(|x| x.0 == *name))
            {
                b95[k].0 += 1;
                b95[k].1 += usize::from((v - tv).abs() <= z95 * se);
            }
        }
    }
    let rows = truth
        .iter()
        .enumerate()
        .map(|(k, (name, tv))| {
            let n = est[k].len();
            let frac = |c: usize| c as f64 / n.max(1) as f64;
            CoverageRow {
                name: name.to_string(),
                truth: *tv,
                trials: n,
                mean_estimate: stats::mean(&est[k]),
                sd_estimate: stats::sd(&est[k]).unwrap_or(f64::NAN),
                mean_between_se: stats::mean(&bse[k]),
                median_within_se: stats::median(&wse[k]),
                cover68: frac(c68[k]),
                cover95: frac(c95[k]),
                naive68: frac(n68[k]),
                naive95: frac(n95[k]),
                binned95: (b95[k].0 > 0).then(|| b95[k].1 as f64 / b95[k].0 as f64),
            }
        })
        .collect();
    Ok(TwinResult {
        spec: spec.clone(),
        rows,
        failed,
        binned_max_seed_sd: stats::mean(
            &max_sd
                .into_iter()
                .filter(|x| x.is_finite())
                .collect::<Vec<_>>(),
        ),
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// The readable coverage table.
pub fn report(r: &TwinResult) -> String {
    let s0 = &r.spec;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "twin experiment (synthetic replicates): {} ensembles of {} seeds, {} {}σ, h = {}…{}σ every {}σ",
        s0.trials, s0.seeds, s0.geometry, s0.diameter, s0.h_min, s0.h_max, s0.spacing
    );
    let _ = writeln!(
        s,
        "  truth: ξ = {}, h_a = {}, h* = {}, F_c = {}, k = {}; noise: white {} + per-seed OU {} over {}σ; fixed: {}",
        s0.truth.xi,
        s0.truth.h_a,
        s0.truth.h_star,
        s0.truth.f_c,
        s0.truth.k,
        s0.white,
        s0.correlated,
        s0.corr_length,
        if s0.fix.is_empty() { "none".into() } else { s0.fix.join(",") }
    );
    let _ = writeln!(
        s,
        "  cluster bootstrap B = {} per ensemble; {} ensemble fits failed; seed-to-seed s.d. of the binned maximum ≈ {:.4}; {:.1} s",
        s0.bootstrap, r.failed, r.binned_max_seed_sd, r.seconds
    );
    let _ = writeln!(
        s,
        "  {:<8} {:>9} {:>6} {:>10} {:>9} {:>10} {:>10} {:>8} {:>8} {:>8} {:>8} {:>8}",
        "quantity",
        "truth",
        "trials",
        "mean est",
        "sd est",
        "between se",
        "within se*",
        "cov68",
        "cov95",
        "naive68",
        "naive95",
        "binned95"
    );
    for row in &r.rows {
        let n = row.trials.max(1) as f64;
        let bin = |p: f64| (p * (1.0 - p) / n).sqrt();
        let _ = writeln!(
            s,
            "  {:<8} {:>9.4} {:>6} {:>10.4} {:>9.4} {:>10.4} {:>10.4} {:>8} {:>8} {:>8.2} {:>8.2} {:>8}",
            row.name,
            row.truth,
            row.trials,
            row.mean_estimate,
            row.sd_estimate,
            row.mean_between_se,
            row.median_within_se,
            format!("{:.2}±{:.2}", row.cover68, bin(0.6827)),
            format!("{:.2}±{:.2}", row.cover95, bin(0.95)),
            row.naive68,
            row.naive95,
            row.binned95
                .map(|b| format!("{b:.2}"))
                .unwrap_or_else(|| "—".into())
        );
    }
    let _ = writeln!(
        s,
        "  (cov68/cov95: cluster-bootstrap t-intervals, nominal 0.68/0.95, ± binomial s.e. of the count; naive: pooled fit's own s.e. (* median); binned: weighted fit of 1σ-binned seed means)"
    );
    s
}
