//! Levenberg–Marquardt as an argmin `Solver`, with box bounds by projection and an active set,
//! and robust losses by the row scaling of scipy's least_squares.
//!
//! Each iteration solves (JᵀJ + λ diag(JᵀJ)) δ = −Jᵀr (Marquardt 1963, scaled damping), tries
//! θ' = P(θ + δ) with P the projection onto the feasible set, and updates λ with Nielsen's rule
//! (Madsen, Nielsen & Tingleff 2004, "Methods for non-linear least squares problems", §3.2).
//! Parameters sitting at a bound whose gradient points outward are frozen for the step.

use crate::fit::problem::BoundedLeastSquares;
use argmin::core::{
    Error, IterState, Jacobian, Operator, Problem, Solver, State, TerminationReason,
    TerminationStatus, KV,
};
use nalgebra::{DMatrix, DVector};

/// Levenberg–Marquardt settings. Converged when the relative cost decrease of an accepted step
/// is below `ftol`, the step is below `xtol` relative to θ, or the projected gradient is below
/// `gtol` (the scipy `least_squares` criteria).
#[derive(Debug, Clone, Copy)]
pub struct LevenbergMarquardt {
    /// Relative cost decrease tolerance.
    pub ftol: f64,
    /// Relative step tolerance.
    pub xtol: f64,
    /// Gradient tolerance (∞-norm of the projected gradient).
    pub gtol: f64,
    /// Initial damping relative to max diag(JᵀJ).
    pub lambda0: f64,
    lambda: f64,
    nu: f64,
    converged: bool,
}

impl Default for LevenbergMarquardt {
    fn default() -> Self {
        LevenbergMarquardt::new(1e-10)
    }
}

impl LevenbergMarquardt {
    /// A solver with all three tolerances set from `tol`.
    pub fn new(tol: f64) -> Self {
        LevenbergMarquardt {
            ftol: tol,
            xtol: tol,
            gtol: tol,
            lambda0: 1e-3,
            lambda: -1.0,
            nu: 2.0,
            converged: false,
        }
    }
}

type St = IterState<DVector<f64>, (), DMatrix<f64>, (), DVector<f64>, f64>;

/// Scaled residuals and Jacobian for a robust loss (rows scaled; linear loss leaves them).
fn robust<O: BoundedLeastSquares>(
    problem: &O,
    r: &DVector<f64>,
    j: &DMatrix<f64>,
) -> (DVector<f64>, DMatrix<f64>) {
    let loss = problem.loss();
    if loss.kind == crate::fit::loss::LossKind::Linear {
        return (r.clone(), j.clone());
    }
    let scales = loss.row_scales(r.as_slice());
    let mut rs = r.clone();
    let mut js = j.clone();
    for (i, (fr, fj)) in scales.iter().enumerate() {
        rs[i] *= fr;
        js.row_mut(i).scale_mut(*fj);
    }
    (rs, js)
}

impl<O> Solver<O, St> for LevenbergMarquardt
where
    O: Operator<Param = DVector<f64>, Output = DVector<f64>>
        + Jacobian<Param = DVector<f64>, Jacobian = DMatrix<f64>>
        + BoundedLeastSquares,
{
    fn name(&self) -> &str {
        "Levenberg-Marquardt (projected)"
    }

    fn init(&mut self, problem: &mut Problem<O>, mut state: St) -> Result<(St, Option<KV>), Error> {
        let mut p = state
            .take_param()
            .ok_or_else(|| Error::msg("Levenberg-Marquardt needs a start vector"))?;
        problem.problem("project", |o| {
            o.project(&mut p);
            Ok(())
        })?;
        let r = problem.apply(&p)?;
        let cost = problem.problem("loss", |o| Ok(o.loss().cost(r.as_slice())))?;
        self.lambda = -1.0;
        self.nu = 2.0;
        self.converged = false;
        Ok((state.param(p).residuals(r).cost(cost), None))
    }

    fn next_iter(
        &mut self,
        problem: &mut Problem<O>,
        state: St,
    ) -> Result<(St, Option<KV>), Error> {
        let p = state
            .get_param()
            .ok_or_else(|| Error::msg("no param"))?
            .clone();
        let r = state
            .get_residuals()
            .ok_or_else(|| Error::msg("no residuals"))?
            .clone();
        let cost = state.get_cost();
        let j = problem.jacobian(&p)?;
        let (lo, hi, rs, js) = problem.problem("scale", |o| {
            let (lo, hi) = o.bounds();
            let (rs, js) = robust(o, &r, &j);
            Ok((lo, hi, rs, js))
        })?;
        let g = js.transpose() * &rs;
        let a = js.transpose() * &js;
        let n = p.len();
        // Active set: at a bound with the descent direction −g pointing outward.
        let free: Vec<bool> = (0..n)
            .map(|i| {
                let at_lo = p[i] <= lo[i] + 1e-12 * (1.0 + lo[i].abs()) && g[i] > 0.0;
                let at_hi = p[i] >= hi[i] - 1e-12 * (1.0 + hi[i].abs()) && g[i] < 0.0;
                !(at_lo || at_hi)
            })
            .collect();
        let gmax = (0..n)
            .filter(|&i| free[i])
            .map(|i| g[i].abs())
            .fold(0.0, f64::max);
        if gmax <= self.gtol * (1.0 + cost) {
            self.converged = true;
            return Ok((state.param(p).residuals(r).cost(cost), None));
        }
        let dmax = (0..n).map(|i| a[(i, i)]).fold(0.0, f64::max).max(1e-300);
        if self.lambda < 0.0 {
            self.lambda = self.lambda0;
        }
        for _try in 0..30 {
            let mut m = a.clone();
            let mut rhs = -g.clone();
            for i in 0..n {
                if free[i] {
                    m[(i, i)] += self.lambda * a[(i, i)].max(1e-9 * dmax);
                } else {
                    for k in 0..n {
                        m[(i, k)] = 0.0;
                        m[(k, i)] = 0.0;
                    }
                    m[(i, i)] = 1.0;
                    rhs[i] = 0.0;
                }
            }
            let Some(delta) = m.clone().cholesky().map(|c| c.solve(&rhs)) else {
                self.lambda *= self.nu;
                self.nu *= 2.0;
                continue;
            };
            let mut trial = &p + &delta;
            problem.problem("project", |o| {
                o.project(&mut trial);
                Ok(())
            })?;
            let step = &trial - &p;
            let r_new = problem.apply(&trial)?;
            let c_new = problem.problem("loss", |o| Ok(o.loss().cost(r_new.as_slice())))?;
            let predicted = -(g.dot(&step) + 0.5 * step.dot(&(&a * &step)));
            if c_new.is_finite() && c_new < cost {
                let rho = if predicted > 0.0 {
                    (cost - c_new) / predicted
                } else {
                    1.0
                };
                self.lambda *= (1.0_f64 / 3.0).max(1.0 - (2.0 * rho - 1.0).powi(3));
                self.nu = 2.0;
                let rel = (cost - c_new) / cost.max(f64::MIN_POSITIVE);
                if rel < self.ftol || step.norm() < self.xtol * (self.xtol + p.norm()) {
                    self.converged = true;
                }
                let kv = argmin::kv!("lambda" => self.lambda;);
                return Ok((state.param(trial).residuals(r_new).cost(c_new), Some(kv)));
            }
            if step.norm() < self.xtol * (self.xtol + p.norm()) {
                break;
            }
            self.lambda *= self.nu;
            self.nu *= 2.0;
        }
        // No decrease possible along any damped step: at a minimum to the model's accuracy.
        self.converged = true;
        Ok((state.param(p).residuals(r).cost(cost), None))
    }

    fn terminate(&mut self, _state: &St) -> TerminationStatus {
        if self.converged {
            TerminationStatus::Terminated(TerminationReason::SolverConverged)
        } else {
            TerminationStatus::NotTerminated
        }
    }
}
