//! The `rk4` path: classical fourth-order Runge–Kutta on the deviation form, with a nominal step
//! H = h_max / steps, shortened so that every requested height and both kinks (h_a, h*) are hit
//! exactly (so the kinks cost no order of accuracy). When ξ is shorter than the step, the
//! boundary layer below h* (where c(1 − e^{−u/ξ}) rises from 0 to c) gets a node of its own at
//! h* + 40ξ, so a step-like profile does not cost a first-order error.

use super::super::profile::Profile;
use super::ode::{pieces, Branch, Piece};
use super::{Raw, Work};
use crate::error::Result;

/// Δ at sorted heights with about `steps` RK4 steps.
pub(crate) fn solve_sorted(p: &Profile, hs: &[f64], steps: usize) -> Result<Raw> {
    let mut work = Work::default();
    let h_max = hs.last().copied().unwrap_or(0.0);
    let mut deviation = Vec::with_capacity(hs.len());
    if h_max <= 0.0 {
        deviation.resize(hs.len(), 0.0);
        return Ok(Raw {
            sigma: deviation.clone(),
            deviation,
            work,
            error_estimate: None,
        });
    }
    let nominal = h_max / steps as f64;
    let mut x = 0.0;
    let mut y = 0.0;
    let mut k = 0;
    let mut sigma = Vec::with_capacity(hs.len());
    while k < hs.len() && hs[k] <= 0.0 {
        deviation.push(0.0);
        sigma.push(0.0);
        k += 1;
    }
    for (start, end, branch) in pieces(p, h_max) {
        let piece = Piece { p: *p, branch };
        let deep = branch == Branch::Deep;
        if deep {
            y += p.rho * x; // Δ → Σ
        }
        let layer = start + 40.0 * p.xi;
        loop {
            // Next stop: the next requested height inside this piece, the boundary-layer node,
            // or the piece's end.
            let mut target = if k < hs.len() && hs[k] <= end {
                hs[k]
            } else {
                end
            };
            if deep && layer > x && layer < target && 40.0 * p.xi < nominal {
                target = layer;
            }
            let span = target - x;
            if span > 0.0 {
                // Inside the boundary layer: 40 steps of about ξ.
                let n = if target == layer && deep {
                    40
                } else {
                    (span / nominal).ceil().max(1.0) as usize
                };
                let dz = span / n as f64;
                for i in 0..n {
                    let z = x + i as f64 * dz;
                    let k1 = piece.rhs(z, y);
                    let k2 = piece.rhs(z + 0.5 * dz, y + 0.5 * dz * k1);
                    let k3 = piece.rhs(z + 0.5 * dz, y + 0.5 * dz * k2);
                    let k4 = piece.rhs(z + dz, y + dz * k3);
                    y += dz / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
                }
                work.evaluations += 4 * n as u64;
                work.steps += n as u64;
                x = target;
            }
            while k < hs.len() && hs[k] <= x {
                if deep {
                    sigma.push(y);
                    deviation.push(y - p.rho * hs[k]);
                } else {
                    deviation.push(y);
                    sigma.push(p.rho * hs[k] + y);
                }
                k += 1;
            }
            if x >= end {
                break;
            }
        }
    }
    Ok(Raw {
        deviation,
        sigma,
        work,
        error_estimate: None,
    })
}
