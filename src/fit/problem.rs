//! The least-squares problem: readings, a law and a parameter layout in one struct that
//! implements argmin's `CostFunction`, `Operator` (weighted residuals) and `Jacobian`
//! (finite differences that respect the bounds).
//!
//! Residuals are r_i = (m_a,i − m_i R(h_i; θ))/s_i with s_i chosen by [`Weights`]: the
//! reading's std (`column`, absolute errors), the reading expected from the fit m_i R(h_i; θ)
//! (`relative`: scale noise grows with the load) or 1 (`absolute`). Parameters live in one vector θ: shared ones once,
//! `--per-series` ones once per series; fixed ones are not in θ.

use super::loss::Loss;
use super::models::{bounds, Law};
use super::readings::Series;
use crate::error::{Error, Result};
use argmin::core::{CostFunction, Jacobian, Operator};
use nalgebra::{DMatrix, DVector};
use serde::Serialize;
use std::str::FromStr;
use std::sync::atomic::{AtomicU64, Ordering};

/// How residuals are weighted (`--weights`).
///
/// Lab scale readings carry noise that grows with the load (a relative error, plus a small
/// absolute resolution); with equal (absolute) weights the widest, heaviest column dominates
/// the fit and its errors are wrong. The default is `column` when every reading has a std,
/// else `relative`: the twin experiments in `tests/fit_weights_cover_the_truth.rs` show that
/// these give intervals that cover the truth at the stated rate on realistic lab noise, and
/// `absolute` does not (docs/fitting.md, "Weights").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Weights {
    /// Residuals divided by the reading, relative errors. The divisor is the reading the fit
    /// expects, m R(h; θ), not the measured one: a measured reading in the divisor biases the
    /// fit low (by about twice the squared relative noise) and cannot be 0 (a grain still in
    /// flight, an empty scale); with the expected reading, as in GraphPad Prism's relative
    /// weighting, neither happens. The noise level is estimated, so standard errors are scaled
    /// by the reduced χ².
    Relative,
    /// Residuals in units of mass, all readings equal; errors scaled by the reduced χ².
    Absolute,
    /// Residuals divided by the file's std column; errors are absolute (not rescaled).
    Column,
}

impl Weights {
    /// All weightings, as on the command line.
    pub const NAMES: [&'static str; 3] = ["relative", "absolute", "column"];

    /// The default: `column` when every reading has a std, else `relative`.
    pub fn default_for(has_std: bool) -> Weights {
        if has_std {
            Weights::Column
        } else {
            Weights::Relative
        }
    }

    /// Name as on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            Weights::Relative => "relative",
            Weights::Absolute => "absolute",
            Weights::Column => "column",
        }
    }

    /// One line for reports and figures.
    pub fn describe(&self) -> &'static str {
        match self {
            Weights::Relative => {
                "relative weights (residual / expected reading), errors scaled by reduced χ²"
            }
            Weights::Absolute => {
                "absolute weights (equal, in mass units), errors scaled by reduced χ²"
            }
            Weights::Column => "weighted by the std column, absolute errors",
        }
    }

    /// Whether the standard errors are absolute (not rescaled by the reduced χ²).
    pub fn absolute_errors(&self) -> bool {
        *self == Weights::Column
    }
}

impl FromStr for Weights {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s.trim() {
            "relative" => Ok(Weights::Relative),
            "absolute" => Ok(Weights::Absolute),
            "column" => Ok(Weights::Column),
            other => Err(Error::input(
                "--weights",
                format!("unknown weighting '{other}'"),
                "allowed: relative (residual / expected reading), absolute (equal weights), column (the apparent_mass_std column)",
            )),
        }
    }
}

/// How one parameter of the law enters the fit.
#[derive(Debug, Clone, PartialEq)]
pub enum Role {
    /// Not fitted; the per-series values are used as they are.
    Fixed,
    /// One value for all series, at this index of θ.
    Shared(usize),
    /// One value per series, at these indices of θ.
    PerSeries(Vec<usize>),
}

/// One parameter of the law.
#[derive(Debug, Clone)]
pub struct ParamSpec {
    /// Parameter name (`xi`, `k`, ...).
    pub name: &'static str,
    /// Free (shared or per series) or fixed.
    pub role: Role,
    /// Start (free) or fixed value, per series.
    pub values: Vec<f64>,
}

/// What the user chose on the command line.
#[derive(Debug, Clone, Default)]
pub struct Choices {
    /// `--free NAME`: also fit these (normally fixed) parameters.
    pub free: Vec<String>,
    /// `--fix NAME[=VALUE]`: hold these at their start value or at VALUE.
    pub fix: Vec<(String, Option<f64>)>,
    /// `--per-series NAME`: one value per series.
    pub per_series: Vec<String>,
}

/// Parameter layout: which law parameters are in θ and where, with bounds and typical scales.
#[derive(Debug, Clone)]
pub struct Layout {
    /// One entry per law parameter, in the law's order.
    pub params: Vec<ParamSpec>,
    /// Label of each θ entry (`xi`, `k[D=8.2]`).
    pub labels: Vec<String>,
    /// Law parameter index and series (for per-series entries) of each θ entry.
    pub origin: Vec<(usize, Option<usize>)>,
    /// Lower bounds of θ.
    pub lo: Vec<f64>,
    /// Upper bounds of θ.
    pub hi: Vec<f64>,
    /// Start vector.
    pub start: Vec<f64>,
    /// Typical magnitude of each θ entry (finite-difference steps, simplex size).
    pub scale: Vec<f64>,
    /// Number of series.
    pub n_series: usize,
}

/// Typical magnitude of a parameter whose value is `v`: never below a floor that depends on
/// the parameter's meaning, so that a start at 0 still gets a sensible step.
fn typical(name: &str, v: f64) -> f64 {
    let floor = match name {
        "k" => 0.01,
        "f_c" | "a" | "b" => 0.1,
        "phi" => 0.05,
        _ => 1.0,
    };
    v.abs().max(floor)
}

impl Layout {
    /// Builds the layout for `law` over `series_names`; `start(name, s)` gives the start (or
    /// fixed) value of `name` for series `s`. Names in `choices` that the law does not have
    /// are ignored here (the caller checks that every name exists in some law).
    pub fn new(
        law: &dyn Law,
        series_names: &[String],
        choices: &Choices,
        start: &dyn Fn(&str, usize) -> Result<f64>,
    ) -> Result<Layout> {
        let ns = series_names.len();
        let mut lay = Layout {
            params: Vec::new(),
            labels: Vec::new(),
            origin: Vec::new(),
            lo: Vec::new(),
            hi: Vec::new(),
            start: Vec::new(),
            scale: Vec::new(),
            n_series: ns,
        };
        for (pi, &name) in law.names().iter().enumerate() {
            let mut values = (0..ns)
                .map(|s| start(name, s))
                .collect::<Result<Vec<f64>>>()?;
            let fixed_at = choices.fix.iter().rev().find(|(n, _)| n == name);
            let free = law.default_free().contains(&name) || choices.free.iter().any(|n| n == name);
            let role = if let Some((_, v)) = fixed_at {
                if let Some(v) = v {
                    values = vec![*v; ns];
                }
                Role::Fixed
            } else if !free {
                Role::Fixed
            } else if choices.per_series.iter().any(|n| n == name) && ns > 1 {
                let mut idx = Vec::new();
                for (s, sname) in series_names.iter().enumerate() {
                    idx.push(lay.labels.len());
                    lay.labels.push(format!("{name}[{sname}]"));
                    lay.origin.push((pi, Some(s)));
                    lay.start.push(values[s]);
                    lay.scale.push(typical(name, values[s]));
                    let (lo, hi) = bounds(name);
                    lay.lo.push(lo);
                    lay.hi.push(hi);
                }
                Role::PerSeries(idx)
            } else {
                let v = values.iter().sum::<f64>() / ns.max(1) as f64;
                let i = lay.labels.len();
                lay.labels.push(name.to_string());
                lay.origin.push((pi, None));
                lay.start.push(v);
                lay.scale.push(typical(name, v));
                let (lo, hi) = bounds(name);
                lay.lo.push(lo);
                lay.hi.push(hi);
                Role::Shared(i)
            };
            if role == Role::Fixed {
                let (lo, hi) = bounds(name);
                if let Some(v) = values.iter().find(|v| !(**v >= lo && **v <= hi)) {
                    return Err(Error::input(
                        format!("--fix {name}"),
                        format!("value {v} is outside the physical range [{lo}, {hi}]"),
                        "fix the parameter at an allowed value",
                    ));
                }
            }
            lay.params.push(ParamSpec { name, role, values });
        }
        let mut s = lay.start.clone();
        lay.project(&mut s);
        lay.start = s;
        Ok(lay)
    }

    /// Number of free parameters.
    pub fn n_free(&self) -> usize {
        self.labels.len()
    }

    /// The law's parameter values for series `s` at θ.
    pub fn values(&self, theta: &[f64], s: usize) -> Vec<f64> {
        self.params
            .iter()
            .map(|p| match &p.role {
                Role::Fixed => p.values[s],
                Role::Shared(i) => theta[*i],
                Role::PerSeries(idx) => theta[idx[s]],
            })
            .collect()
    }

    /// θ index of parameter `name` for series `s`, if it is free.
    pub fn index(&self, name: &str, s: usize) -> Option<usize> {
        let p = self.params.iter().find(|p| p.name == name)?;
        match &p.role {
            Role::Fixed => None,
            Role::Shared(i) => Some(*i),
            Role::PerSeries(idx) => Some(idx[s]),
        }
    }

    /// Projects θ onto the feasible set: the box bounds, then h_a ≤ h* per series (moving
    /// both to their midpoint when both are free). Projection (rather than a transform such as
    /// exp) keeps the gradient informative right at a bound.
    pub fn project(&self, theta: &mut [f64]) {
        for (i, t) in theta.iter_mut().enumerate() {
            *t = t.clamp(self.lo[i], self.hi[i]);
        }
        let (Some(pa), Some(ps)) = (
            self.params.iter().position(|p| p.name == "h_a"),
            self.params.iter().position(|p| p.name == "h_star"),
        ) else {
            return;
        };
        for s in 0..self.n_series {
            let ia = self.index("h_a", s);
            let is = self.index("h_star", s);
            let a = ia.map(|i| theta[i]).unwrap_or(self.params[pa].values[s]);
            let st = is.map(|i| theta[i]).unwrap_or(self.params[ps].values[s]);
            if a <= st {
                continue;
            }
            match (ia, is) {
                (Some(i), Some(j)) => {
                    let m = 0.5 * (a + st);
                    theta[i] = m;
                    theta[j] = m;
                }
                (Some(i), None) => theta[i] = st,
                (None, Some(j)) => theta[j] = a,
                (None, None) => {}
            }
        }
    }

    /// Squared distance of θ from its projection, in units of the typical scales.
    pub fn infeasibility(&self, theta: &[f64]) -> f64 {
        let mut p = theta.to_vec();
        self.project(&mut p);
        p.iter()
            .zip(theta)
            .zip(&self.scale)
            .map(|((a, b), s)| ((a - b) / s).powi(2))
            .sum()
    }
}

/// Readings evaluated by every fit problem of this process (one per reading per model
/// evaluation): what a progress line on a long fit reports.
pub static READINGS_EVALUATED: AtomicU64 = AtomicU64::new(0);

/// The fit problem: data, law, layout, loss; counts its model evaluations.
pub struct FitProblem<'a> {
    /// The law being fitted.
    pub law: &'a dyn Law,
    /// The readings, one entry per series.
    pub series: Vec<Series>,
    /// Where each parameter sits in θ.
    pub layout: Layout,
    /// Robust loss (linear = ordinary least squares).
    pub loss: Loss,
    /// How residuals are weighted.
    pub weights: Weights,
    /// Residuals are divided by the readings' std (`weights == Column`).
    pub weighted: bool,
    /// Relative finite-difference step (√ of the model's relative accuracy).
    pub fd_step: f64,
    heights: Vec<Vec<f64>>,
    evaluations: AtomicU64,
}

impl<'a> FitProblem<'a> {
    /// A problem over `series`, weighted by [`Weights::default_for`] (the std column when
    /// every reading has one, else relative).
    pub fn new(
        law: &'a dyn Law,
        series: Vec<Series>,
        layout: Layout,
        loss: Loss,
        model_rtol: f64,
    ) -> FitProblem<'a> {
        let has_std = series
            .iter()
            .all(|s| s.points.iter().all(|p| p.std.is_some()));
        let weights = Weights::default_for(has_std);
        let heights = series
            .iter()
            .map(|s| s.points.iter().map(|p| p.height).collect())
            .collect();
        FitProblem {
            law,
            series,
            layout,
            loss,
            weights,
            weighted: weights == Weights::Column,
            fd_step: model_rtol.max(f64::EPSILON).sqrt().max(1e-7),
            heights,
            evaluations: AtomicU64::new(0),
        }
    }

    /// The same problem with `weights`; an input error (naming `file:line`) when a reading
    /// cannot be weighted that way (no std for `column`).
    pub fn with_weights(mut self, weights: Weights) -> Result<Self> {
        for ser in &self.series {
            for p in &ser.points {
                if weights == Weights::Column && p.std.is_none() {
                    return Err(Error::input(
                        format!("{}:{}", ser.source, p.line),
                        "--weights column needs a std for every reading, and this one has none",
                        "add an apparent_mass_std_g (or _M) column, or use --weights relative",
                    ));
                }
            }
        }
        self.weights = weights;
        self.weighted = weights == Weights::Column;
        Ok(self)
    }

    /// The divisor s_i of a reading's residual under the problem's weights; `expected` is the
    /// reading the fit predicts, m R(h; θ).
    pub fn scale_of(&self, p: &super::readings::Point, expected: f64) -> f64 {
        match self.weights {
            Weights::Column => p.std.unwrap_or(1.0),
            Weights::Relative => expected,
            Weights::Absolute => 1.0,
        }
    }

    /// Number of readings.
    pub fn n_points(&self) -> usize {
        self.heights.iter().map(|h| h.len()).sum()
    }

    /// Model evaluations so far (one = the whole residual vector, all series).
    pub fn evaluations(&self) -> u64 {
        self.evaluations.load(Ordering::Relaxed)
    }

    /// Predicted apparent masses m R(h; θ) per series (θ assumed feasible).
    pub fn predict(&self, theta: &[f64]) -> Result<Vec<Vec<f64>>> {
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        READINGS_EVALUATED.fetch_add(self.n_points() as u64, Ordering::Relaxed);
        self.series
            .iter()
            .enumerate()
            .map(|(s, ser)| {
                let v = self.layout.values(theta, s);
                let r = self.law.ratio(&v, &ser.column, &self.heights[s])?;
                Ok(ser
                    .points
                    .iter()
                    .zip(r)
                    .map(|(p, ri)| p.added_mass * ri)
                    .collect())
            })
            .collect()
    }

    /// Weighted residuals (m_a − m R)/s at θ (projected first).
    pub fn residuals(&self, theta: &[f64]) -> Result<DVector<f64>> {
        let mut t = theta.to_vec();
        self.layout.project(&mut t);
        let pred = self.predict(&t)?;
        let mut r = Vec::with_capacity(self.n_points());
        for (ser, pr) in self.series.iter().zip(pred) {
            for (p, m) in ser.points.iter().zip(pr) {
                let v = (p.apparent_mass - m) / self.scale_of(p, m);
                if !v.is_finite() {
                    return Err(Error::runtime(format!(
                        "law {} gave a non-finite prediction for series {} at θ = {:?}",
                        self.law.name(),
                        ser.name,
                        t
                    )));
                }
                r.push(v);
            }
        }
        Ok(DVector::from_vec(r))
    }

    /// Forward-difference Jacobian of the residuals at feasible θ with residuals `r0`; a step
    /// that would leave the feasible set is taken backwards instead.
    pub fn jacobian_at(&self, theta: &[f64], r0: &DVector<f64>) -> Result<DMatrix<f64>> {
        let n = r0.len();
        let p = theta.len();
        let mut j = DMatrix::zeros(n, p);
        for c in 0..p {
            let h = self.fd_step * self.layout.scale[c].max(theta[c].abs());
            let mut t = theta.to_vec();
            t[c] += h;
            let mut tp = t.clone();
            self.layout.project(&mut tp);
            let mut step = h;
            if tp != t {
                t = theta.to_vec();
                t[c] -= h;
                step = -h;
            }
            let r = self.residuals(&t)?;
            for i in 0..n {
                j[(i, c)] = (r[i] - r0[i]) / step;
            }
        }
        Ok(j)
    }

    /// Robust cost ½ Σ C² ρ(r²/C²) at θ (projected).
    pub fn cost_at(&self, theta: &[f64]) -> Result<f64> {
        let r = self.residuals(theta)?;
        Ok(self.loss.cost(r.as_slice()))
    }

    /// χ² = Σ r² (weighted residuals, no robust loss).
    pub fn chi2(&self, theta: &[f64]) -> Result<f64> {
        Ok(self.residuals(theta)?.norm_squared())
    }
}

fn to_argmin(e: Error) -> argmin::core::Error {
    argmin::core::Error::new(e)
}

/// Recovers the crate error from an argmin error (input errors keep exit code 2).
pub fn from_argmin(e: argmin::core::Error) -> Error {
    match e.downcast::<Error>() {
        Ok(err) => err,
        Err(e) => Error::runtime(format!("optimizer failed: {e}")),
    }
}

impl Operator for &FitProblem<'_> {
    type Param = DVector<f64>;
    type Output = DVector<f64>;
    fn apply(&self, p: &Self::Param) -> std::result::Result<Self::Output, argmin::core::Error> {
        self.residuals(p.as_slice()).map_err(to_argmin)
    }
}

impl Jacobian for &FitProblem<'_> {
    type Param = DVector<f64>;
    type Jacobian = DMatrix<f64>;
    fn jacobian(
        &self,
        p: &Self::Param,
    ) -> std::result::Result<Self::Jacobian, argmin::core::Error> {
        let mut t = p.as_slice().to_vec();
        self.layout.project(&mut t);
        let r0 = self.residuals(&t).map_err(to_argmin)?;
        self.jacobian_at(&t, &r0).map_err(to_argmin)
    }
}

impl CostFunction for &FitProblem<'_> {
    type Param = DVector<f64>;
    type Output = f64;
    /// Robust cost at the projection of θ, plus a penalty growing with the distance outside
    /// the feasible set, so that a simplex that strays out is pulled back rather than stalled on
    /// a flat plateau.
    fn cost(&self, p: &Self::Param) -> std::result::Result<f64, argmin::core::Error> {
        let c = self.cost_at(p.as_slice()).map_err(to_argmin)?;
        let d = self.layout.infeasibility(p.as_slice());
        Ok(c + (1.0 + c) * d)
    }
}

/// Least-squares hooks the Levenberg–Marquardt solver needs beyond residuals and Jacobian.
pub trait BoundedLeastSquares {
    /// Projects a parameter vector onto the feasible set.
    fn project(&self, _p: &mut DVector<f64>) {}
    /// Lower and upper bounds (for the active set at a bound).
    fn bounds(&self) -> (Vec<f64>, Vec<f64>);
    /// The robust loss.
    fn loss(&self) -> Loss {
        Loss::default()
    }
}

impl BoundedLeastSquares for &FitProblem<'_> {
    fn project(&self, p: &mut DVector<f64>) {
        self.layout.project(p.as_mut_slice());
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (self.layout.lo.clone(), self.layout.hi.clone())
    }
    fn loss(&self) -> Loss {
        self.loss
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::continuum::{Column, Geometry};
    use crate::fit::models::{Janssen, LawKind};
    use crate::fit::readings::Point;

    fn series(d: f64) -> Series {
        let points = (1..=20)
            .map(|i| Point {
                height: i as f64,
                added_mass: 10.0 * i as f64,
                apparent_mass: 9.0 * i as f64,
                std: Some(0.5),
                line: i,
            })
            .collect();
        Series {
            name: format!("D={d}"),
            column: Column::new(Geometry::Cylinder, d).unwrap(),
            points,
            source: "test".into(),
            heights_derived: false,
            masses_derived: false,
            grain: None,
        }
    }

    #[test]
    fn finite_difference_jacobian_matches_the_janssen_derivative() {
        let s = vec![series(8.0)];
        let lay = Layout::new(&Janssen, &["a".into()], &Choices::default(), &|_, _| {
            Ok(0.1)
        })
        .unwrap();
        let prob = FitProblem::new(&Janssen, s.clone(), lay, Loss::default(), 1e-14);
        let k = 0.1;
        let r = prob.residuals(&[k]).unwrap();
        let j = prob.jacobian_at(&[k], &r).unwrap();
        for (i, p) in s[0].points.iter().enumerate() {
            // r = (m_a − m R)/s, R = (1 − e^{−x})/x, x = (4/D) k h.
            let c = 4.0 / 8.0 * p.height;
            let x = c * k;
            let dr_dx = (x * (-x).exp() - (1.0 - (-x).exp())) / (x * x);
            let analytic = -p.added_mass * dr_dx * c / 0.5;
            assert!((j[(i, 0)] - analytic).abs() < 1e-6 * analytic.abs(), "{i}");
        }
        // At the bound k = 0 the step goes inwards and the derivative is still informative.
        let r0 = prob.residuals(&[0.0]).unwrap();
        let j0 = prob.jacobian_at(&[0.0], &r0).unwrap();
        assert!(j0.column(0).iter().all(|v| v.is_finite() && *v > 0.0));
    }

    #[test]
    fn relative_weights_divide_by_the_expected_reading_so_a_zero_reading_is_fine() {
        let mut s = series(8.0);
        s.points[0].apparent_mass = 0.0;
        for p in &mut s.points {
            p.std = None;
        }
        let lay = Layout::new(&Janssen, &["a".into()], &Choices::default(), &|_, _| {
            Ok(0.1)
        })
        .unwrap();
        let prob = FitProblem::new(&Janssen, vec![s.clone()], lay, Loss::default(), 1e-14);
        assert_eq!(prob.weights, Weights::Relative);
        let r = prob.residuals(&[0.1]).unwrap();
        // r = (m_a − m R)/(m R): −1 for the zero reading.
        assert!((r[0] + 1.0).abs() < 1e-12);
        let p = s.points[3];
        let c = 4.0 / 8.0 * p.height * 0.1;
        let expected = p.added_mass * (1.0 - (-c).exp()) / c;
        assert!((r[3] - (p.apparent_mass - expected) / expected).abs() < 1e-12);
        assert!(prob.with_weights(Weights::Column).is_err());
    }

    #[test]
    fn projection_keeps_h_a_below_h_star_per_series() {
        let law = LawKind::Reverse.build(1e-8);
        let names = vec!["a".to_string(), "b".to_string()];
        let choices = Choices {
            per_series: vec!["h_star".into()],
            ..Choices::default()
        };
        let p = crate::continuum::Params::default();
        let lay = Layout::new(law.as_ref(), &names, &choices, &|n, _| {
            Ok(p.get(n).unwrap())
        })
        .unwrap();
        assert_eq!(
            lay.labels,
            ["xi", "h_a", "h_star[a]", "h_star[b]", "f_c", "k"]
        );
        let mut t = vec![5.0, 12.0, 10.0, 20.0, 0.3, -0.1];
        lay.project(&mut t);
        // h_a = 12 > h*[a] = 10: both move to 11; then h*[b] = 20 is fine. f_c ≤ 0, k ≥ 0.
        assert_eq!(t, vec![5.0, 11.0, 11.0, 20.0, 0.0, 0.0]);
        assert!(lay.infeasibility(&[5.0, 1.0, 10.0, 20.0, -1.0, 0.1]) == 0.0);
    }
}
