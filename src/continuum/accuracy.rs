//! What accuracy costs in time for the Σ(z) solvers: for each solver path and tolerance (or RK4
//! step count), the max relative error of m_a/m over a curve against a reference solved with the
//! exact path with G7/K15 panels at rtol = 1e-15 (tests check it against dop853 and RK4), the work and
//! the wall time per curve.

use super::{Model, Solver};
use crate::error::Result;
use serde::Serialize;
use std::time::Instant;

/// One point of the work–precision table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Entry {
    /// exact, dopri5, dop853 or rk4.
    pub solver: super::SolverKind,
    /// rtol (exact, dopri5, dop853) or the step count (rk4).
    pub setting: f64,
    /// max over the curve of |m_a/m − reference| / reference.
    pub max_rel_error: f64,
    /// Evaluations (RHS or integrand) per curve.
    pub evaluations: u64,
    /// Steps (or quadrature panels) per curve.
    pub steps: u64,
    /// Mean wall time per curve (s).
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

/// Reads a table written by `janssen accuracy continuum --out`
/// (`solver,setting,max_rel_error,evaluations,steps,seconds_per_curve,repeats`).
pub fn read_table(path: &std::path::Path) -> Result<Vec<Entry>> {
    use crate::io::csv::{self, Layout};
    const LAYOUT: [Layout; 1] = [Layout {
        name: "janssen accuracy continuum table",
        required: &[
            "solver",
            "setting",
            "max_rel_error",
            "evaluations",
            "steps",
            "seconds_per_curve",
            "repeats",
        ],
        one_of: &[],
        optional: &[],
    }];
    let hint = "give a CSV written by janssen accuracy continuum --out";
    let t = csv::read(path)?;
    t.require_header(hint)?;
    let m = t.match_layout(&LAYOUT, hint)?;
    t.check_field_counts()?;
    let col = |n: &str| m.get(n).expect("layout matched");
    t.rows
        .iter()
        .map(|r| {
            let num = |n: &str| {
                csv::parse_number(
                    &r.fields[col(n)],
                    &format!("{}, column '{n}'", t.at(r.line)),
                )
            };
            Ok(Entry {
                solver: r.fields[col("solver")].parse().map_err(|e| match e {
                    crate::error::Error::Input { message, hint, .. } => crate::error::Error::input(
                        format!("{}, column 'solver'", t.at(r.line)),
                        message,
                        hint,
                    ),
                    e => e,
                })?,
                setting: num("setting")?,
                max_rel_error: num("max_rel_error")?,
                evaluations: num("evaluations")? as u64,
                steps: num("steps")? as u64,
                seconds_per_curve: num("seconds_per_curve")?,
                repeats: num("repeats")? as u32,
            })
        })
        .collect()
}
