//! FIRE energy minimisation (Bitzek et al., PRL 97, 170201 (2006)) on the engine's own
//! velocity-Verlet step, for frictionless scenes: after each step, with P = F·v,
//! P > 0: v ← (1 − α) v + α |v| F̂, and after N_min such steps dt ← min(1.1 dt, dt_max),
//! α ← 0.99 α; P ≤ 0: v ← 0, dt ← dt/2, α ← α_start. Stops when the relax thresholds are met.

use super::{Guard, RelaxParams, RelaxReport};
use crate::dem::dim::dot;
use crate::dem::engine::EngineN;
use crate::dem::walls::WallGeometry;
use crate::error::Result;

/// FIRE parameters (Bitzek's defaults).
#[derive(Debug, Clone, Copy)]
pub struct FireParams {
    /// Largest time step as a multiple of the scene's dt.
    pub dt_max_factor: f64,
    /// Steps with P > 0 before dt may grow.
    pub n_min: u32,
    /// Initial mixing α.
    pub alpha_start: f64,
}

impl Default for FireParams {
    fn default() -> Self {
        FireParams {
            dt_max_factor: 4.0,
            n_min: 5,
            alpha_start: 0.1,
        }
    }
}

/// Minimises; restores the scene's dt afterwards.
pub fn fire<D: WallGeometry>(
    eng: &mut EngineN<D>,
    guard: &mut Guard<D>,
    p: &RelaxParams,
    fp: &FireParams,
) -> Result<RelaxReport> {
    let dt0 = eng.dt;
    let dt_max = fp.dt_max_factor * dt0;
    let mut dt = dt0;
    let mut alpha = fp.alpha_start;
    let mut npos = 0u32;
    let mut steps = 0u64;
    let res = (|| -> Result<RelaxReport> {
        loop {
            eng.step();
            steps += 1;
            let n = eng.n();
            let (mut pw, mut vv, mut ff) = (0.0, 0.0, 0.0);
            for i in 0..n {
                let (f, v) = (eng.force(i), eng.vel(i));
                pw += dot::<D>(&f, &v);
                vv += dot::<D>(&v, &v);
                ff += dot::<D>(&f, &f);
            }
            if pw > 0.0 {
                let s = if ff > 0.0 { (vv / ff).sqrt() } else { 0.0 };
                for k in 0..D::N {
                    let f: Vec<f64> = (0..n).map(|i| eng.force(i)[k]).collect();
                    let v = eng.vel_axis_mut(k);
                    for i in 0..n {
                        v[i] = (1.0 - alpha) * v[i] + alpha * s * f[i];
                    }
                }
                npos += 1;
                if npos > fp.n_min {
                    dt = (dt * 1.1).min(dt_max);
                    alpha *= 0.99;
                    eng.set_dt(dt);
                }
            } else {
                for k in 0..D::N {
                    eng.vel_axis_mut(k).iter_mut().for_each(|v| *v = 0.0);
                }
                dt *= 0.5;
                alpha = fp.alpha_start;
                npos = 0;
                eng.set_dt(dt);
            }
            if steps.is_multiple_of(p.check_every) || steps >= p.max_steps {
                guard.check(eng)?;
                let met = p.met(eng);
                if met || steps >= p.max_steps {
                    return Ok(RelaxReport {
                        steps,
                        converged: met,
                        ke_per_disk: eng.kinetic_energy() / n.max(1) as f64,
                        max_force: eng.max_net_force(),
                    });
                }
            }
        }
    })();
    eng.set_dt(dt0);
    res
}
