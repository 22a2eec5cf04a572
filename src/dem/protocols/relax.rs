//! `relax`: damped dynamics until the kinetic energy per disk and the max net force fall below
//! the scene's thresholds (checked every `check_every` steps), or `max_steps`.

use super::{Guard, RelaxParams, RelaxReport};
use crate::dem::engine::EngineN;
use crate::dem::walls::WallGeometry;
use crate::error::Result;

/// Relaxes by plain dynamics (the scene's damping and friction dissipate the energy).
pub fn relax<D: WallGeometry>(
    eng: &mut EngineN<D>,
    guard: &mut Guard<D>,
    p: &RelaxParams,
) -> Result<RelaxReport> {
    let mut steps = 0;
    loop {
        let k = p.check_every.min(p.max_steps - steps).max(1);
        guard.steps(eng, k)?;
        steps += k;
        let met = p.met(eng);
        if met || steps >= p.max_steps {
            return Ok(RelaxReport {
                steps,
                converged: met,
                ke_per_disk: eng.kinetic_energy() / eng.n().max(1) as f64,
                max_force: eng.max_net_force(),
            });
        }
    }
}
