//! Σ(z) solvers. Every path integrates the deviation Δ(z) = Σ(z) − ρ g z (docs/physics.md §3)
//! and reports the work it did. Heights may come in any order; they are sorted once here.
//!
//! - [`exact`]: closed form up to h*, then the integrating-factor solution of the linear ODE with
//!   adaptive Gauss–Kronrod quadrature, written with propagators e^{−(G(u)−G(s))} ≤ 1 so that it
//!   never overflows (h = 10⁴σ, k h/D ≫ 1);
//! - [`ode`]: `dopri5` / `dop853` from ode_solvers with user rtol/atol, restarted at the kinks
//!   h_a and h* of the profile;
//! - [`rk4`]: classical Runge–Kutta with a user step count, landing on the kinks.

pub mod exact;
pub mod ode;
pub mod rk4;

use super::profile::Profile;
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Which solver to use, with its accuracy knob.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "solver", rename_all = "lowercase")]
pub enum Solver {
    /// Closed form + integrating factor with adaptive quadrature to relative tolerance `rtol`.
    Exact {
        /// Relative tolerance of the quadrature, 1e-15 ≤ rtol < 1.
        rtol: f64,
    },
    /// Dormand–Prince 5(4) (ode_solvers) with tolerances on Δ.
    Dopri5 {
        /// Relative tolerance, 0 < rtol < 1.
        rtol: f64,
        /// Absolute tolerance on Δ (stress units), > 0.
        atol: f64,
    },
    /// Dormand–Prince 8(5,3) (ode_solvers) with tolerances on Δ.
    Dop853 {
        /// Relative tolerance, 0 < rtol < 1.
        rtol: f64,
        /// Absolute tolerance on Δ (stress units), > 0.
        atol: f64,
    },
    /// Classical RK4 with about `steps` steps over the deepest column.
    Rk4 {
        /// Number of steps over the deepest column, 1 ≤ steps ≤ 1e8.
        steps: usize,
    },
}

impl Default for Solver {
    fn default() -> Self {
        Solver::Exact { rtol: 1e-12 }
    }
}

/// Solver names for flags (`--solver`) and tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum SolverKind {
    /// [`Solver::Exact`].
    Exact,
    /// [`Solver::Dopri5`].
    Dopri5,
    /// [`Solver::Dop853`].
    Dop853,
    /// [`Solver::Rk4`].
    Rk4,
}

impl SolverKind {
    /// The solver of this kind with a tolerance (`rtol`, `atol`) or a step count.
    pub fn with(self, rtol: f64, atol: f64, steps: usize) -> Solver {
        match self {
            SolverKind::Exact => Solver::Exact { rtol },
            SolverKind::Dopri5 => Solver::Dopri5 { rtol, atol },
            SolverKind::Dop853 => Solver::Dop853 { rtol, atol },
            SolverKind::Rk4 => Solver::Rk4 { steps },
        }
    }
}

impl SolverKind {
    /// Every solver, in the order of the tables.
    pub const ALL: [SolverKind; 4] = [
        SolverKind::Exact,
        SolverKind::Dopri5,
        SolverKind::Dop853,
        SolverKind::Rk4,
    ];

    /// The name in flags and tables.
    pub fn name(self) -> &'static str {
        match self {
            SolverKind::Exact => "exact",
            SolverKind::Dopri5 => "dopri5",
            SolverKind::Dop853 => "dop853",
            SolverKind::Rk4 => "rk4",
        }
    }
}

impl std::fmt::Display for SolverKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for SolverKind {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "exact" => Ok(SolverKind::Exact),
            "dopri5" => Ok(SolverKind::Dopri5),
            "dop853" => Ok(SolverKind::Dop853),
            "rk4" => Ok(SolverKind::Rk4),
            _ => Err(Error::input(
                "--solver",
                format!("unknown solver '{s}'"),
                "allowed values: exact, dopri5, dop853, rk4",
            )),
        }
    }
}

impl Solver {
    /// The solver's kind.
    pub fn kind(&self) -> SolverKind {
        match self {
            Solver::Exact { .. } => SolverKind::Exact,
            Solver::Dopri5 { .. } => SolverKind::Dopri5,
            Solver::Dop853 { .. } => SolverKind::Dop853,
            Solver::Rk4 { .. } => SolverKind::Rk4,
        }
    }

    /// The solver's name.
    pub fn name(&self) -> &'static str {
        match self {
            Solver::Exact { .. } => "exact",
            Solver::Dopri5 { .. } => "dopri5",
            Solver::Dop853 { .. } => "dop853",
            Solver::Rk4 { .. } => "rk4",
        }
    }

    /// Checks the accuracy knobs.
    pub fn validate(&self) -> Result<()> {
        let tol_ok = |t: f64| t.is_finite() && t > 0.0 && t < 1.0;
        match *self {
            Solver::Exact { rtol } if !(tol_ok(rtol) && rtol >= 1e-15) => Err(Error::input(
                "--rtol",
                format!("rtol = {rtol} is out of range"),
                "allowed: 1e-15 <= rtol < 1",
            )),
            Solver::Dopri5 { rtol, atol } | Solver::Dop853 { rtol, atol }
                if !(tol_ok(rtol) && atol.is_finite() && atol > 0.0) =>
            {
                Err(Error::input(
                    "--rtol/--atol",
                    format!("rtol = {rtol}, atol = {atol} out of range"),
                    "allowed: 0 < rtol < 1 and atol > 0",
                ))
            }
            Solver::Rk4 { steps } if !(1..=100_000_000).contains(&steps) => Err(Error::input(
                "--steps",
                format!("steps = {steps} out of range"),
                "allowed: 1 <= steps <= 1e8",
            )),
            _ => Ok(()),
        }
    }
}

impl fmt::Display for Solver {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Solver::Exact { rtol } => write!(f, "exact(rtol={rtol:e})"),
            Solver::Dopri5 { rtol, atol } => write!(f, "dopri5(rtol={rtol:e}, atol={atol:e})"),
            Solver::Dop853 { rtol, atol } => write!(f, "dop853(rtol={rtol:e}, atol={atol:e})"),
            Solver::Rk4 { steps } => write!(f, "rk4(steps={steps})"),
        }
    }
}

/// The work a solve did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct Work {
    /// Right-hand-side (ODE paths) or integrand (exact path) evaluations.
    pub evaluations: u64,
    /// Accepted steps (ODE paths) or quadrature panels (exact path).
    pub steps: u64,
    /// Rejected steps (ODE paths) or panel bisections (exact path).
    pub rejected: u64,
}

impl Work {
    fn add(&mut self, o: Work) {
        self.evaluations += o.evaluations;
        self.steps += o.steps;
        self.rejected += o.rejected;
    }
}

/// Σ at the requested heights, in the order they were given.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Solution {
    /// Σ(h) (Mg/σ² in 3D, Mg/σ in the slot).
    pub sigma: Vec<f64>,
    /// Δ(h) = Σ(h) − ρ g h, computed without cancellation in the band.
    pub deviation: Vec<f64>,
    /// Work done by the main solve.
    pub work: Work,
    /// Estimated max relative error of Σ over the heights. The exact path gets it from its
    /// quadrature error bounds; the ODE paths only when asked (a second solve at a tenth of the
    /// tolerance, or with half the RK4 steps) via [`solve_with_estimate`].
    pub error_estimate: Option<f64>,
}

/// Raw result of a solver on sorted heights.
pub(crate) struct Raw {
    pub deviation: Vec<f64>,
    pub sigma: Vec<f64>,
    pub work: Work,
    pub error_estimate: Option<f64>,
}

fn check_heights(heights: &[f64]) -> Result<()> {
    if let Some((i, h)) = heights
        .iter()
        .enumerate()
        .find(|(_, h)| !(h.is_finite() && **h >= 0.0))
    {
        return Err(Error::input(
            "heights",
            format!("height #{i} = {h} is not a finite number >= 0"),
            "give column heights in σ, e.g. --heights 0.5:40:0.5",
        ));
    }
    Ok(())
}

/// Solves for Σ at `heights` (any order) with `solver`.
pub fn solve(profile: &Profile, heights: &[f64], solver: &Solver) -> Result<Solution> {
    solver.validate()?;
    check_heights(heights)?;
    let mut order: Vec<usize> = (0..heights.len()).collect();
    let sorted_in_place = heights.windows(2).all(|w| w[0] <= w[1]);
    if !sorted_in_place {
        order.sort_by(|&a, &b| heights[a].total_cmp(&heights[b]));
    }
    let sorted: Vec<f64> = if sorted_in_place {
        heights.to_vec()
    } else {
        order.iter().map(|&i| heights[i]).collect()
    };
    let raw = match *solver {
        Solver::Exact { rtol } => exact::solve_sorted(profile, &sorted, rtol)?,
        Solver::Dopri5 { rtol, atol } => {
            ode::solve_sorted(profile, &sorted, ode::Method::Dopri5, rtol, atol)?
        }
        Solver::Dop853 { rtol, atol } => {
            ode::solve_sorted(profile, &sorted, ode::Method::Dop853, rtol, atol)?
        }
        Solver::Rk4 { steps } => rk4::solve_sorted(profile, &sorted, steps)?,
    };
    let mut deviation = vec![0.0; heights.len()];
    let mut sigma = vec![0.0; heights.len()];
    for (k, &i) in order.iter().enumerate() {
        deviation[i] = raw.deviation[k];
        sigma[i] = raw.sigma[k];
    }
    if let Some(i) = sigma.iter().position(|s| !s.is_finite()) {
        return Err(Error::runtime(format!(
            "{} produced a non-finite stress at h = {} (solver failure)",
            solver.name(),
            heights[i]
        )));
    }
    Ok(Solution {
        sigma,
        deviation,
        work: raw.work,
        error_estimate: raw.error_estimate,
    })
}

/// A reference solution for accuracy studies: the exact path with G7/K15 panels at
/// rtol = 1e-15, a computation independent of the default G3/K7 path.
pub fn reference(profile: &Profile, heights: &[f64]) -> Result<Vec<f64>> {
    check_heights(heights)?;
    let mut order: Vec<usize> = (0..heights.len()).collect();
    order.sort_by(|&a, &b| heights[a].total_cmp(&heights[b]));
    let sorted: Vec<f64> = order.iter().map(|&i| heights[i]).collect();
    let raw = exact::solve_sorted_with(profile, &sorted, 1e-15, exact::Rule::K15)?;
    let mut dev = vec![0.0; heights.len()];
    for (k, &i) in order.iter().enumerate() {
        dev[i] = raw.deviation[k];
    }
    Ok(dev)
}

/// Like [`solve`], and fills `error_estimate` for the ODE paths by a second, more accurate solve
/// (rtol/10 and atol/10, or twice the RK4 steps); its work is added to `work`.
pub fn solve_with_estimate(
    profile: &Profile,
    heights: &[f64],
    solver: &Solver,
) -> Result<Solution> {
    let mut sol = solve(profile, heights, solver)?;
    if sol.error_estimate.is_some() {
        return Ok(sol);
    }
    let finer = match *solver {
        Solver::Dopri5 { rtol, atol } => Solver::Dopri5 {
            rtol: rtol / 10.0,
            atol: atol / 10.0,
        },
        Solver::Dop853 { rtol, atol } => Solver::Dop853 {
            rtol: rtol / 10.0,
            atol: atol / 10.0,
        },
        Solver::Rk4 { steps } => Solver::Rk4 { steps: steps * 2 },
        Solver::Exact { .. } => return Ok(sol),
    };
    let fine = solve(profile, heights, &finer)?;
    let est = sol
        .sigma
        .iter()
        .zip(&fine.sigma)
        .map(|(a, b)| {
            if *b != 0.0 {
                ((a - b) / b).abs()
            } else {
                (a - b).abs()
            }
        })
        .fold(0.0, f64::max);
    sol.work.add(fine.work);
    sol.error_estimate = Some(est);
    Ok(sol)
}
