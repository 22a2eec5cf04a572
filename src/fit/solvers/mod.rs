//! Solvers: a seeded multistart Nelder–Mead global stage ([`global`]) followed by a projected
//! Levenberg–Marquardt refinement ([`lm`]), both run by argmin's `Executor`.

pub mod global;
pub mod lm;

use crate::error::{Error, Result};
use crate::fit::problem::{from_argmin, FitProblem};
use argmin::core::{Executor, State, TerminationReason, TerminationStatus};
use lm::LevenbergMarquardt;
use nalgebra::DVector;
use serde::Serialize;
use std::time::Instant;

/// Settings of the two stages.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct SolverSettings {
    /// Number of Nelder–Mead starts (the first is the given start). 0 skips the global stage.
    pub starts: usize,
    /// Seed of the random starts.
    pub seed: u64,
    /// Nelder–Mead iterations per start.
    pub nm_iters: u64,
    /// How many of the best global results are refined by Levenberg–Marquardt.
    pub refine: usize,
    /// Levenberg–Marquardt tolerance (relative cost decrease, relative step, gradient).
    pub tol: f64,
    /// Levenberg–Marquardt iteration limit.
    pub lm_iters: u64,
}

impl Default for SolverSettings {
    fn default() -> Self {
        SolverSettings {
            starts: 4,
            seed: 1,
            nm_iters: 40,
            refine: 2,
            tol: 1e-10,
            lm_iters: 100,
        }
    }
}

/// The result of one fit.
#[derive(Debug, Clone, Serialize)]
pub struct Outcome {
    /// Best parameter vector θ.
    pub theta: Vec<f64>,
    /// Robust cost ½ Σ ρ at θ.
    pub cost: f64,
    /// χ² = Σ r² at θ.
    pub chi2: f64,
    /// Nelder–Mead iterations over all starts.
    pub nm_iterations: u64,
    /// Levenberg–Marquardt iterations over all refinements.
    pub lm_iterations: u64,
    /// Model evaluations (one = all residuals of all series), finite differences included.
    pub cost_evaluations: u64,
    /// Wall-clock seconds.
    pub seconds: f64,
    /// Levenberg–Marquardt met its tolerance (rather than the iteration limit).
    pub converged: bool,
}

/// Levenberg–Marquardt from `start`: (θ, cost, iterations, converged).
pub fn refine(
    problem: &FitProblem,
    start: &[f64],
    tol: f64,
    max_iters: u64,
) -> Result<(Vec<f64>, f64, u64, bool)> {
    let res = Executor::new(problem, LevenbergMarquardt::new(tol))
        .configure(|s| {
            s.param(DVector::from_vec(start.to_vec()))
                .max_iters(max_iters)
        })
        .run()
        .map_err(from_argmin)?;
    let st = res.state();
    let p = st
        .get_best_param()
        .or(st.get_param())
        .ok_or_else(|| Error::runtime("Levenberg–Marquardt returned no point"))?;
    let converged = matches!(
        st.get_termination_status(),
        TerminationStatus::Terminated(TerminationReason::SolverConverged)
    );
    Ok((
        p.as_slice().to_vec(),
        st.get_best_cost(),
        st.get_iter(),
        converged,
    ))
}

/// Global stage then refinement. A fit that ends with a non-finite cost is an error.
pub fn solve(problem: &FitProblem, s: &SolverSettings) -> Result<Outcome> {
    let t0 = Instant::now();
    let e0 = problem.evaluations();
    if problem.layout.n_free() == 0 {
        let chi2 = problem.chi2(&[])?;
        return Ok(Outcome {
            theta: vec![],
            cost: problem.cost_at(&[])?,
            chi2,
            nm_iterations: 0,
            lm_iterations: 0,
            cost_evaluations: problem.evaluations() - e0,
            seconds: t0.elapsed().as_secs_f64(),
            converged: true,
        });
    }
    let mut candidates: Vec<(Vec<f64>, f64)> = Vec::new();
    let mut nm_iterations = 0;
    if s.starts == 0 {
        candidates.push((
            problem.layout.start.clone(),
            problem.cost_at(&problem.layout.start)?,
        ));
    } else {
        for start in global::start_points(problem, s.starts, s.seed) {
            match global::nelder_mead(problem, &start, s.nm_iters) {
                Ok((t, c, it)) => {
                    nm_iterations += it;
                    if c.is_finite() {
                        candidates.push((t, c));
                    }
                }
                Err(e @ Error::Input { .. }) => return Err(e),
                Err(_) => continue, // a start where the model cannot be evaluated
            }
        }
    }
    if candidates.is_empty() {
        return Err(Error::runtime(
            "every global start failed to evaluate the model; check the start values (--set) and the data",
        ));
    }
    candidates.sort_by(|a, b| a.1.total_cmp(&b.1));
    let mut best: Option<(Vec<f64>, f64, bool)> = None;
    let mut lm_iterations = 0;
    for (start, _) in candidates.iter().take(s.refine.max(1)) {
        let (t, c, it, conv) = refine(problem, start, s.tol, s.lm_iters)?;
        lm_iterations += it;
        if best.as_ref().map(|b| c < b.1).unwrap_or(true) {
            best = Some((t, c, conv));
        }
    }
    let (theta, cost, converged) = best.expect("at least one refinement");
    if !cost.is_finite() {
        return Err(Error::runtime("the fit ended at a non-finite cost"));
    }
    let chi2 = problem.chi2(&theta)?;
    Ok(Outcome {
        theta,
        cost,
        chi2,
        nm_iterations,
        lm_iterations,
        cost_evaluations: problem.evaluations() - e0,
        seconds: t0.elapsed().as_secs_f64(),
        converged,
    })
}
