//! One complete fit: layout from the user's choices, global start and refinement, covariance
//! and flags, bootstrap, and derived quantities with propagated uncertainties.

use super::loss::Loss;
use super::models::{Law, LawKind};
use super::problem::{Choices, FitProblem, Layout, Weights};
use super::readings::Series;
use super::solvers::{self, Outcome, SolverSettings};
use super::uncertainty::{self, Interval};
use crate::continuum::{Column, Params};
use crate::error::{Error, Result};
use crate::units::{Dimension, Grain};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

/// Start (or fixed) values: the continuum parameters per series and z0 of janssen-offset.
#[derive(Debug, Clone)]
pub struct StartValues {
    /// One parameter set per series (from the model file at that series' size, then `--set`).
    pub per_series: Vec<Params>,
    /// Start value of z0 (σ).
    pub z0: f64,
}

impl StartValues {
    /// Value of `name` for series `s`.
    pub fn get(&self, name: &str, s: usize) -> Result<f64> {
        if name == "z0" {
            return Ok(self.z0);
        }
        self.per_series[s].get(name).ok_or_else(|| {
            Error::input(
                format!("parameter '{name}'"),
                "unknown parameter",
                format!("allowed: {}, z0", Params::NAMES.join(", ")),
            )
        })
    }
}

/// Everything a fit needs besides the readings.
#[derive(Debug, Clone)]
pub struct FitConfig {
    /// Free/fixed/per-series choices.
    pub choices: Choices,
    /// Start values.
    pub starts: StartValues,
    /// Robust loss.
    pub loss: Loss,
    /// Residual weights; None: the std column when every reading has one, else relative
    /// ([`Weights::default_for`]).
    pub weights: Option<Weights>,
    /// Global stage and refinement settings.
    pub solver: SolverSettings,
    /// Relative tolerance of the continuum solver (reverse law).
    pub rtol: f64,
    /// Bootstrap replicates (0: none).
    pub bootstrap: usize,
    /// Bootstrap seed.
    pub bootstrap_seed: u64,
    /// Sizes (σ) at which to predict max(m_a/m) − 1.
    pub predict_diameters: Vec<f64>,
}

/// A fitted parameter.
#[derive(Debug, Clone, Serialize)]
pub struct Estimate {
    /// θ label (`k[D=8.2]` for per-series entries).
    pub label: String,
    /// Parameter name.
    pub name: String,
    /// Series of a per-series entry.
    pub series: Option<String>,
    /// Best value.
    pub value: f64,
    /// Standard error from the covariance.
    pub se: f64,
    /// se/|value|.
    pub rel_error: f64,
    /// Identifiability flags.
    pub flags: Vec<String>,
    /// Bootstrap interval, with `--bootstrap`.
    pub bootstrap: Option<Interval>,
    /// Value in lab units (readings in mm and g only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub value_lab: Option<f64>,
    /// Standard error in lab units (readings in mm and g only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub se_lab: Option<f64>,
    /// Lab unit: "mm", "g" (F_c: gram-force) or "" (readings in mm and g only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unit_lab: Option<&'static str>,
}

/// A derived quantity with its propagated standard error.
#[derive(Debug, Clone, Serialize)]
pub struct Derived {
    /// Quantity (`h_d`, `max_ratio`, `excess`, `m_inf`, `predicted_excess`).
    pub name: String,
    /// Series (or `D=<size>` for predictions).
    pub series: String,
    /// Value (σ for heights, M for masses).
    pub value: f64,
    /// Propagated standard error (None when it cannot be computed).
    pub se: Option<f64>,
    /// Value in lab units (readings in mm and g only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub value_lab: Option<f64>,
    /// Standard error in lab units (readings in mm and g only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub se_lab: Option<f64>,
    /// Lab unit: "mm", "g" or "" (readings in mm and g only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unit_lab: Option<&'static str>,
}

/// A finished fit.
#[derive(Debug, Clone, Serialize)]
pub struct FitResult {
    /// The law.
    pub law: LawKind,
    /// Readings n.
    pub n: usize,
    /// Free parameters p.
    pub p: usize,
    /// Residuals were weighted by the readings' std (absolute errors).
    pub weighted: bool,
    /// How the residuals were weighted.
    pub weights: Weights,
    /// The grain of lab-unit readings (values are then also given in mm and g).
    pub grain: Option<Grain>,
    /// χ²/(n − p).
    pub reduced_chi2: f64,
    /// s² applied to (JᵀJ)⁻¹.
    pub covariance_scale: f64,
    /// Condition number of JᵀJ (columns scaled).
    pub condition: f64,
    /// Fitted parameters.
    pub params: Vec<Estimate>,
    /// Fixed parameters (name, value of the first series).
    pub fixed: Vec<(String, f64)>,
    /// Correlation matrix, in the order of `params`.
    pub correlation: Vec<Vec<f64>>,
    /// Derived quantities.
    pub derived: Vec<Derived>,
    /// Solver outcome (θ, cost, iterations, evaluations, seconds).
    pub outcome: Outcome,
    /// The layout (not serialized).
    #[serde(skip)]
    pub layout: Option<Layout>,
}

impl FitResult {
    /// The law's parameter values for series `s` at the optimum.
    pub fn values(&self, s: usize) -> Vec<f64> {
        self.layout
            .as_ref()
            .map(|l| l.values(&self.outcome.theta, s))
            .unwrap_or_default()
    }
}

/// Checks that every name in `choices` exists in some law; unknown names are input errors.
pub fn check_names(choices: &Choices) -> Result<()> {
    let known = |n: &str| n == "z0" || Params::NAMES.contains(&n);
    for (flag, n) in choices
        .free
        .iter()
        .map(|n| ("--free", n))
        .chain(choices.fix.iter().map(|(n, _)| ("--fix", n)))
        .chain(choices.per_series.iter().map(|n| ("--per-series", n)))
    {
        if !known(n) {
            return Err(Error::input(
                flag,
                format!("unknown parameter '{n}'"),
                format!("allowed: {}, z0", Params::NAMES.join(", ")),
            ));
        }
    }
    Ok(())
}

/// Fits `law` to `series`.
pub fn fit(kind: LawKind, series: &[Series], cfg: &FitConfig) -> Result<FitResult> {
    let law = kind.build(cfg.rtol);
    let names: Vec<String> = series.iter().map(|s| s.name.clone()).collect();
    let layout = Layout::new(law.as_ref(), &names, &cfg.choices, &|n, s| {
        cfg.starts.get(n, s)
    })?;
    let has_std = series
        .iter()
        .all(|s| s.points.iter().all(|p| p.std.is_some()));
    let weights = cfg.weights.unwrap_or(Weights::default_for(has_std));
    let problem = FitProblem::new(
        law.as_ref(),
        series.to_vec(),
        layout.clone(),
        cfg.loss,
        cfg.rtol,
    )
    .with_weights(weights)?;
    let n = problem.n_points();
    let p = layout.n_free();
    if n <= p {
        return Err(Error::input(
            "readings",
            format!(
                "{n} readings cannot determine {p} free parameters of '{}'",
                kind.name()
            ),
            "give more readings, or fix parameters with --fix NAME",
        ));
    }
    let outcome = solvers::solve(&problem, &cfg.solver)?;
    let theta = outcome.theta.clone();
    // Covariance from the (robust-scaled) Jacobian at the optimum.
    let r = problem.residuals(&theta)?;
    let mut j = problem.jacobian_at(&theta, &r)?;
    let mut rs = r.clone();
    if cfg.loss.kind != super::loss::LossKind::Linear {
        for (i, (fr, fj)) in cfg.loss.row_scales(r.as_slice()).iter().enumerate() {
            rs[i] *= fr;
            j.row_mut(i).scale_mut(*fj);
        }
    }
    let dof = (n - p) as f64;
    let reduced = rs.norm_squared() / dof;
    let scale = if weights.absolute_errors() {
        1.0
    } else {
        reduced
    };
    let cov = uncertainty::covariance(&j, scale);
    let se = cov.se();

    let boot = if cfg.bootstrap > 0 && p > 0 {
        Some(bootstrap(
            law.as_ref(),
            series,
            &layout,
            cfg,
            weights,
            &theta,
        )?)
    } else {
        None
    };
    let mut params = Vec::new();
    for (i, label) in layout.labels.iter().enumerate() {
        let (pi, s) = layout.origin[i];
        let v = theta[i];
        params.push(Estimate {
            label: label.clone(),
            name: layout.params[pi].name.to_string(),
            series: s.map(|s| names[s].clone()),
            value: v,
            se: se[i],
            rel_error: if v != 0.0 {
                se[i] / v.abs()
            } else {
                f64::INFINITY
            },
            flags: uncertainty::flags(v, se[i], cov.undetermined[i], layout.lo[i], layout.hi[i]),
            bootstrap: boot.as_ref().and_then(|b| uncertainty::interval(&b[i])),
            value_lab: None,
            se_lab: None,
            unit_lab: None,
        });
    }
    let fixed = layout
        .params
        .iter()
        .filter(|q| q.role == super::problem::Role::Fixed)
        .map(|q| (q.name.to_string(), q.values[0]))
        .collect();
    let correlation = (0..p)
        .map(|a| (0..p).map(|b| cov.corr[(a, b)]).collect())
        .collect();
    let mut result = FitResult {
        law: kind,
        n,
        p,
        weighted: weights.absolute_errors(),
        weights,
        grain: series.iter().find_map(|s| s.grain),
        reduced_chi2: outcome.chi2 / dof,
        covariance_scale: scale,
        condition: cov.condition,
        params,
        fixed,
        correlation,
        derived: vec![],
        outcome,
        layout: Some(layout.clone()),
    };
    result.derived = derived(kind, law.as_ref(), series, &layout, &theta, &cov.cov, cfg);
    if let Some(g) = result.grain {
        for e in &mut result.params {
            let d = Dimension::of(&e.name);
            e.value_lab = Some(g.to_lab(d, e.value));
            e.se_lab = Some(g.to_lab(d, e.se));
            e.unit_lab = Some(d.lab_unit());
        }
        for e in &mut result.derived {
            let d = Dimension::of(&e.name);
            e.value_lab = Some(g.to_lab(d, e.value));
            e.se_lab = e.se.map(|x| g.to_lab(d, x));
            e.unit_lab = Some(d.lab_unit());
        }
    }
    Ok(result)
}

/// Pairs bootstrap: each series' readings resampled with replacement, refitted by
/// Levenberg–Marquardt from the optimum. Returns the replicates per θ entry.
fn bootstrap(
    law: &dyn Law,
    series: &[Series],
    layout: &Layout,
    cfg: &FitConfig,
    weights: Weights,
    theta: &[f64],
) -> Result<Vec<Vec<f64>>> {
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.bootstrap_seed);
    let mut out = vec![Vec::with_capacity(cfg.bootstrap); theta.len()];
    for _ in 0..cfg.bootstrap {
        let resampled: Vec<Series> = series
            .iter()
            .map(|s| {
                let mut t = s.clone();
                t.points = (0..s.points.len())
                    .map(|_| s.points[rng.gen_range(0..s.points.len())])
                    .collect();
                t
            })
            .collect();
        let prob = FitProblem::new(law, resampled, layout.clone(), cfg.loss, cfg.rtol)
            .with_weights(weights)?;
        if let Ok((t, c, _, _)) = solvers::refine(&prob, theta, cfg.solver.tol, cfg.solver.lm_iters)
        {
            if c.is_finite() {
                for (i, v) in t.iter().enumerate() {
                    out[i].push(*v);
                }
            }
        }
    }
    Ok(out)
}

/// Derived quantities: for `reverse`, per series h* (where the maximum sits), max(m_a/m),
/// max − 1, h_d and m∞, and
/// max − 1 at each `--predict-diameter`; for the Janssen laws, m∞ = ρA²/(P k) per series.
fn derived(
    kind: LawKind,
    _law: &dyn Law,
    series: &[Series],
    layout: &Layout,
    theta: &[f64],
    cov: &nalgebra::DMatrix<f64>,
    cfg: &FitConfig,
) -> Vec<Derived> {
    let mut out = Vec::new();
    let feasible = |t: &[f64]| {
        let mut q = t.to_vec();
        layout.project(&mut q);
        q
    };
    let mut push = |name: &str, label: String, q: &dyn Fn(&[f64]) -> Option<f64>| {
        if let Some(v) = q(theta) {
            let se = uncertainty::propagate(q, theta, &layout.scale, cov);
            out.push(Derived {
                name: name.to_string(),
                series: label,
                value: v,
                se,
                value_lab: None,
                se_lab: None,
                unit_lab: None,
            });
        }
    };
    match kind {
        LawKind::Reverse => {
            for (s, ser) in series.iter().enumerate() {
                let col = ser.column;
                let summ = |t: &[f64]| {
                    super::reverse::summary(&layout.values(&feasible(t), s), &col, cfg.rtol)
                };
                let hs = layout.params.iter().position(|q| q.name == "h_star");
                push("h_star", ser.name.clone(), &|t| {
                    hs.map(|i| layout.values(&feasible(t), s)[i])
                });
                push("max_ratio", ser.name.clone(), &|t| {
                    summ(t).map(|x| x.max_ratio)
                });
                push("excess", ser.name.clone(), &|t| summ(t).map(|x| x.excess));
                push("h_d", ser.name.clone(), &|t| summ(t).and_then(|x| x.h_d));
                push("m_inf", ser.name.clone(), &|t| {
                    summ(t).and_then(|x| x.m_inf)
                });
            }
            if let Some(first) = series.first() {
                for &d in &cfg.predict_diameters {
                    let Ok(col) = Column::new(first.column.geometry, d) else {
                        continue;
                    };
                    let q = |t: &[f64]| {
                        super::reverse::summary(&layout.values(&feasible(t), 0), &col, cfg.rtol)
                            .map(|x| x.excess)
                    };
                    let label = match first.grain {
                        Some(g) => format!("D={}mm", super::readings::fmt_size(g.sigma_to_mm(d))),
                        None => format!("D={}", super::readings::fmt_size(d)),
                    };
                    push("predicted_excess", label, &q);
                }
            }
        }
        LawKind::Janssen | LawKind::JanssenOffset => {
            for (s, ser) in series.iter().enumerate() {
                let col = ser.column;
                let phi = cfg.starts.per_series[s].phi;
                let q = |t: &[f64]| {
                    let k = layout.values(&feasible(t), s)[0];
                    (k > 0.0).then(|| col.bulk_density(phi) * col.area() / (col.p_over_a() * k))
                };
                push("m_inf", ser.name.clone(), &q);
            }
        }
        LawKind::Hydrostatic => {}
    }
    out
}

/// Fits every law (the `--compare` table is built from the results).
pub fn fit_all(series: &[Series], cfg: &FitConfig) -> Result<Vec<FitResult>> {
    LawKind::ALL.iter().map(|k| fit(*k, series, cfg)).collect()
}
