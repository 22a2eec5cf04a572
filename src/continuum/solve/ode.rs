//! The `dopri5` and `dop853` paths: adaptive Dormand–Prince integrators from ode_solvers applied
//! to the deviation form dΔ/dz of the Janssen equation. The profile has kinks at h_a and h*, which
//! would spoil an adaptive step controller, so each smooth piece is integrated separately and the
//! state is carried across. Outputs come from the integrators' own dense output on each uniformly
//! spaced run of heights (one integration per run), so a 1000-point curve costs one sweep.
//!
//! Two defects of ode_solvers 0.6.2 are worked around here (both found by the tests against the
//! exact path):
//! - `Dop853` keeps tiny steps and reports stiffness on non-autonomous right-hand sides (its
//!   stage abscissae are off), so the ODE is made autonomous: the state is (Δ, z) with z' = 1;
//! - dense output pushes a point at `x_end` as soon as the next output abscissa equals `x_end`,
//!   extrapolated from the *current* step; so a run's integration ends half a spacing beyond its
//!   last height (the piece's formula is smooth there), and single targets use sparse output.

use super::super::profile::Profile;
use super::{Raw, Work};
use crate::error::{Error, Result};
use ode_solvers::dop_shared::OutputType;
use ode_solvers::{Dop853, Dopri5, SVector, System};

type State = SVector<f64, 2>;

/// Which Dormand–Prince method.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// 5(4) with order-4 dense output.
    Dopri5,
    /// 8(5,3) with order-7 dense output.
    Dop853,
}

/// Smooth pieces of the right-hand side.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Branch {
    /// z < h_a: Δ' = 0.
    Flat,
    /// h_a ≤ z < h*: Δ' = C.
    Band,
    /// z ≥ h*: here the state is Σ itself, Σ' = ρ − c(1 − e^{−(z−h*)/ξ}) Σ (deep down Δ ≈ −ρz
    /// would cancel against ρz in Σ = ρz + Δ).
    Deep,
}

/// The right-hand side on one smooth piece.
#[derive(Clone, Copy)]
pub(crate) struct Piece {
    pub p: Profile,
    pub branch: Branch,
}

impl Piece {
    #[inline]
    pub fn rhs(&self, z: f64, d: f64) -> f64 {
        match self.branch {
            Branch::Flat => 0.0,
            Branch::Band => self.p.band,
            Branch::Deep => self.p.rho - self.p.rate(z - self.p.h_star) * d,
        }
    }
}

impl System<f64, State> for Piece {
    fn system(&self, _x: f64, y: &State, dy: &mut State) {
        dy[0] = self.rhs(y[1], y[0]);
        dy[1] = 1.0;
    }
}

/// The smooth pieces covering [0, h_max], as (start, end, branch).
pub(crate) fn pieces(p: &Profile, h_max: f64) -> Vec<(f64, f64, Branch)> {
    let mut v = Vec::new();
    let a = p.h_a.min(h_max);
    let s = p.h_star.min(h_max);
    if a > 0.0 {
        v.push((0.0, a, Branch::Flat));
    }
    if s > a {
        v.push((a, s, Branch::Band));
    }
    if h_max > s {
        v.push((s, h_max, Branch::Deep));
    }
    v
}

/// One integration from (x0, y0) to x1: with `dx = Some(step)` dense output every step (the
/// integration runs to x1 + step/2), else sparse output (every accepted step, ending at x1).
#[allow(clippy::too_many_arguments)]
fn integrate(
    method: Method,
    piece: Piece,
    x0: f64,
    y0: f64,
    x1: f64,
    dx: Option<f64>,
    rtol: f64,
    atol: f64,
    work: &mut Work,
) -> Result<Vec<(f64, f64)>> {
    if dx.is_none() && x1 - x0 <= 1e-9 * x1.abs().max(1.0) {
        // A sliver (a height a rounding error away from a kink): one Euler step is exact to
        // round-off, and an adaptive integrator would report step-size underflow.
        work.evaluations += 1;
        return Ok(vec![(x1, y0 + piece.rhs(x0, y0) * (x1 - x0))]);
    }
    let y = State::new(y0, x0);
    let fail = |e: ode_solvers::dop_shared::IntegrationError| {
        Error::runtime(format!(
            "{method:?} failed between z = {x0} and {x1}: {e} (try a looser --rtol or another --solver)"
        ))
    };
    let (x_end, step, out) = match dx {
        Some(d) => (x1 + 0.5 * d, d, OutputType::Dense),
        None => (x1, 0.0, OutputType::Sparse),
    };
    let (xs, ys, stats) = match method {
        Method::Dopri5 => {
            let mut s = Dopri5::new(piece, x0, x_end, step, y, rtol, atol);
            s.set_output(out);
            let st = s.integrate().map_err(fail)?;
            (s.x_out().clone(), s.y_out().clone(), st)
        }
        Method::Dop853 => {
            let mut s = Dop853::new(piece, x0, x_end, step, y, rtol, atol);
            s.set_output(out);
            let st = s.integrate().map_err(fail)?;
            (s.x_out().clone(), s.y_out().clone(), st)
        }
    };
    work.evaluations += stats.num_eval as u64;
    work.steps += stats.accepted_steps as u64;
    work.rejected += stats.rejected_steps as u64;
    Ok(xs.into_iter().zip(ys.into_iter().map(|v| v[0])).collect())
}

/// The value at `x` from outputs, or an error.
fn value_at(out: &[(f64, f64)], x: f64) -> Result<f64> {
    out.iter()
        .rev()
        .find(|(xo, _)| (xo - x).abs() <= 1e-9 * x.abs().max(1.0))
        .map(|(_, y)| *y)
        .ok_or_else(|| Error::runtime(format!("dense output has no point at z = {x}")))
}

/// Δ at sorted heights.
pub(crate) fn solve_sorted(
    p: &Profile,
    hs: &[f64],
    method: Method,
    rtol: f64,
    atol: f64,
) -> Result<Raw> {
    let mut work = Work::default();
    let h_max = hs.last().copied().unwrap_or(0.0);
    // Unique heights > 0 and their Δ.
    let mut uniq: Vec<f64> = hs.iter().copied().filter(|&h| h > 0.0).collect();
    uniq.dedup();
    let mut vals: Vec<f64> = Vec::with_capacity(uniq.len());
    let mut is_sigma: Vec<bool> = Vec::with_capacity(uniq.len());
    let mut x = 0.0;
    let mut y = 0.0;
    let mut next = 0; // index into uniq
    for (start, end, branch) in pieces(p, h_max) {
        debug_assert!((x - start).abs() <= 1e-12 * start.max(1.0));
        let piece = Piece { p: *p, branch };
        if branch == Branch::Deep {
            y += p.rho * x; // Δ → Σ
        }
        let mut pts: Vec<f64> = Vec::new();
        while next < uniq.len() && uniq[next] <= end {
            pts.push(uniq[next]);
            is_sigma.push(branch == Branch::Deep);
            next += 1;
        }
        let mut i = 0;
        while i < pts.len() {
            let q0 = pts[i];
            // Carry the state to q0.
            if q0 > x {
                let out = integrate(method, piece, x, y, q0, None, rtol, atol, &mut work)?;
                y = value_at(&out, q0)?;
                x = q0;
            }
            vals.push(y);
            // The longest uniformly spaced run q0, q0 + dq, … that follows.
            if i + 1 < pts.len() {
                let dq = pts[i + 1] - q0;
                let mut j = i + 1;
                while j + 1 < pts.len()
                    && ((pts[j + 1] - pts[j]) - dq).abs() <= 1e-9 * dq.max(f64::MIN_POSITIVE)
                {
                    j += 1;
                }
                let qm = pts[j];
                let out = integrate(method, piece, x, y, qm, Some(dq), rtol, atol, &mut work)?;
                // Dense output k sits at q0 + k dq (output 0 is q0 itself).
                for (k, &q) in pts[i + 1..=j].iter().enumerate() {
                    match out.get(k + 1) {
                        Some(&(xo, yo)) if (xo - q).abs() <= 1e-9 * q.abs().max(1.0) => {
                            vals.push(yo)
                        }
                        _ => vals.push(value_at(&out, q)?),
                    }
                }
                y = *vals.last().expect("run has points");
                x = qm;
                i = j + 1;
            } else {
                i += 1;
            }
        }
        if end > x {
            let out = integrate(method, piece, x, y, end, None, rtol, atol, &mut work)?;
            y = value_at(&out, end)?;
            x = end;
        }
    }
    // Map back to the (sorted, possibly repeated, possibly zero) heights.
    let mut deviation = Vec::with_capacity(hs.len());
    let mut sigma = Vec::with_capacity(hs.len());
    let mut k = 0;
    for &h in hs {
        if h <= 0.0 {
            deviation.push(0.0);
            sigma.push(0.0);
            continue;
        }
        while uniq[k] < h {
            k += 1;
        }
        if is_sigma[k] {
            sigma.push(vals[k]);
            deviation.push(vals[k] - p.rho * h);
        } else {
            deviation.push(vals[k]);
            sigma.push(p.rho * h + vals[k]);
        }
    }
    Ok(Raw {
        deviation,
        sigma,
        work,
        error_estimate: None,
    })
}
