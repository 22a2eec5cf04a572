//! What accuracy costs in time for the Σ(z) solvers: for each solver path and tolerance (or RK4
//! step count), the max relative error of m_a/m over a curve against a reference solved with the
//! exact path with G7/K15 panels at rtol = 1e-15 (tests check it against dop853 and RK4), the work and
//! the wall time per curve.

use super::{Model, Solver};
use crate::error::Result;
use crate::io::typed::{self, fmt};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// One point of the work–precision table, and one row of the table `janssen accuracy
/// continuum --out` writes ([`table_csv`]) and `--from` reads back ([`read_table`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Entry {
    /// exact, dopri5, dop853 or rk4.
    pub solver: super::SolverKind,
    /// rtol (exact, dopri5, dop853) or the step count (rk4).
    #[serde(serialize_with = "fmt::e")]
    pub setting: f64,
    /// max over the curve of |m_a/m − reference| / reference.
    #[serde(serialize_with = "fmt::e")]
    pub max_rel_error: f64,
    /// Evaluations (RHS or integrand) per curve.
    pub evaluations: u64,
    /// Steps (or quadrature panels) per curve.
    pub steps: u64,
    /// Mean wall time per curve (s).
    #[serde(serialize_with = "fmt::e")]
    pub seconds_per_curve: f64,
    /// How many curves were timed.
    pub repeats: u32,
}

/// The solver settings of the report.
pub fn default_settings() -> Vec<Solver> {
    let mut v = Vec::new();
    for e in [4, 6, 8, 10, 12, 14] {
        v.push(Solver::Exact {
            rtol: 10f64.powi(-e),
        });
    }
    for e in [3, 5, 7, 9, 11, 13] {
        let rtol = 10f64.powi(-e);
        v.push(Solver::Dopri5 {
            rtol,
            atol: rtol * 1e-2,
        });
        v.push(Solver::Dop853 {
            rtol,
            atol: rtol * 1e-2,
        });
    }
    for steps in [1000, 2000, 4000, 8000, 16000, 32000] {
        v.push(Solver::Rk4 { steps });
    }
    v
}

/// The reference m_a/m curve (exact path with G7/K15 panels, rtol = 1e-15).
pub fn reference(model: &Model, heights: &[f64]) -> Result<Vec<f64>> {
    let rho = model.density();
    let dev = super::solve::reference(&model.profile(), heights)?;
    Ok(heights
        .iter()
        .zip(dev)
        .map(|(&h, d)| if h > 0.0 { 1.0 + d / (rho * h) } else { 1.0 })
        .collect())
}

/// Times `solver` on `heights` for at least `min_seconds` (at least 3 curves).
pub fn measure(
    model: &Model,
    heights: &[f64],
    reference: &[f64],
    solver: &Solver,
    min_seconds: f64,
) -> Result<Entry> {
    let profile = model.profile();
    let rho = model.density();
    let sol = super::solve(&profile, heights, solver)?;
    let max_rel_error = heights
        .iter()
        .zip(&sol.deviation)
        .zip(reference)
        .map(|((&h, &d), &r)| ((1.0 + d / (rho * h)) - r).abs() / r.abs())
        .fold(0.0, f64::max);
    let mut repeats = 0u32;
    let t0 = Instant::now();
    loop {
        let s = super::solve(&profile, heights, solver)?;
        std::hint::black_box(&s);
        repeats += 1;
        if repeats >= 3 && t0.elapsed().as_secs_f64() >= min_seconds {
            break;
        }
    }
    let seconds_per_curve = t0.elapsed().as_secs_f64() / repeats as f64;
    let setting = match *solver {
        Solver::Exact { rtol } | Solver::Dopri5 { rtol, .. } | Solver::Dop853 { rtol, .. } => rtol,
        Solver::Rk4 { steps } => steps as f64,
    };
    Ok(Entry {
        solver: solver.kind(),
        setting,
        max_rel_error,
        evaluations: sol.work.evaluations,
        steps: sol.work.steps,
        seconds_per_curve,
        repeats,
    })
}

/// The whole report.
pub fn report(
    model: &Model,
    heights: &[f64],
    settings: &[Solver],
    min_seconds: f64,
) -> Result<Vec<Entry>> {
    let r = reference(model, heights)?;
    settings
        .iter()
        .map(|s| measure(model, heights, &r, s, min_seconds))
        .collect()
}

/// The table `janssen accuracy continuum --out` writes, one [`Entry`] per row.
pub fn table_csv(entries: &[Entry]) -> Result<String> {
    let mut csv =
        String::from("solver,setting,max_rel_error,evaluations,steps,seconds_per_curve,repeats\n");
    for e in entries {
        csv.push_str(&typed::csv_line(e)?);
        csv.push('\n');
    }
    Ok(csv)
}

/// Reads a table written by `janssen accuracy continuum --out` ([`table_csv`]); a missing
/// column or an unreadable cell is an input error naming the file, line and column.
pub fn read_table(path: &std::path::Path) -> Result<Vec<Entry>> {
    typed::read_csv(
        path,
        "give a CSV written by janssen accuracy continuum --out",
    )
}
