//! Protocols: what a simulation does with an engine. Each runs through a [`Guard`] that checks
//! for NaN, escaped disks and runaway energy every few steps and keeps the last good state.
//!
//! - [`run`]: N steps (with an optional trajectory observer);
//! - [`relax`]: damped dynamics to mechanical equilibrium (kinetic energy per disk and max net
//!   force below thresholds);
//! - [`fire`]: FIRE energy minimisation (frictionless scenes);
//! - [`deposit`]: sequential insertion with a per-insertion record;
//! - [`add_one`]: relax, add one disk, relax, displacement of every disk.

pub mod add_one;
pub mod deposit;
pub mod fire;
pub mod relax;
pub mod run;

use super::engine::{EngineN, Snapshot};
use super::scene::{Equilibrium, Scene};
use super::walls::WallGeometry;
use crate::error::{Error, Result};

/// Blow-up detection with a last good state.
#[derive(Debug, Clone)]
pub struct Guard<D: WallGeometry> {
    /// Kinetic energy per disk limit.
    pub max_ke_per_disk: f64,
    /// |y| limit.
    pub escape_height: f64,
    /// Steps between checks.
    pub check_every: u64,
    /// The state at the last passed check.
    pub last_good: Option<Snapshot<D>>,
}

impl<D: WallGeometry> Guard<D> {
    /// From the scene's `[safety]` and `[container]`.
    pub fn from_scene(scene: &Scene) -> Guard<D> {
        Guard {
            max_ke_per_disk: scene.safety.max_ke_per_disk,
            escape_height: scene.container.escape_height,
            check_every: scene.safety.check_every,
            last_good: None,
        }
    }

    /// Checks the engine now; on success remembers its state.
    pub fn check(&mut self, eng: &EngineN<D>) -> Result<()> {
        match eng.check(self.max_ke_per_disk, self.escape_height) {
            Ok(()) => {
                self.last_good = Some(eng.snapshot());
                Ok(())
            }
            Err(e) => Err(e),
        }
    }

    /// Runs `n` steps, checking every `check_every` steps (and at the end).
    pub fn steps(&mut self, eng: &mut EngineN<D>, n: u64) -> Result<()> {
        let mut left = n;
        while left > 0 {
            let k = left.min(self.check_every);
            eng.run(k);
            left -= k;
            let t = std::time::Instant::now();
            let r = eng.check(self.max_ke_per_disk, self.escape_height);
            eng.timers.observe += t.elapsed().as_secs_f64();
            r?;
        }
        if self.last_good.as_ref().map(|s| s.step) != Some(eng.step) {
            self.last_good = Some(eng.snapshot());
        }
        Ok(())
    }
}

/// Thresholds of a relaxation.
#[derive(Debug, Clone, Copy)]
pub struct RelaxParams {
    /// Kinetic energy per disk \[Mgσ\].
    pub ke_per_disk: f64,
    /// Max |net force| \[Mg\] (0 = not checked).
    pub max_force: f64,
    /// Steps between checks.
    pub check_every: u64,
    /// Give up after this many steps.
    pub max_steps: u64,
    /// What counts as equilibrium.
    pub rule: Equilibrium,
    /// `force_balance`: largest allowed |F|/(m g) and |T|/(m g R).
    pub force_tol: f64,
    /// Grains `new_from..` are the ones just inserted (`backbone_and_new_at_rest` holds them
    /// to balance and rest whatever their contacts); `usize::MAX` when none is new.
    pub new_from: usize,
}

impl RelaxParams {
    /// From `[protocol]`.
    pub fn from_scene(scene: &Scene) -> RelaxParams {
        // a `run` scene has no thresholds: the defaults
        let p = scene.protocol.relaxation().cloned().unwrap_or_default();
        RelaxParams {
            ke_per_disk: p.ke_per_disk,
            max_force: p.max_force,
            check_every: p.check_every,
            max_steps: p.max_steps,
            rule: p.equilibrium,
            force_tol: p.force_tol(),
            new_from: usize::MAX,
        }
    }

    /// Whether the engine's current state meets the thresholds.
    pub fn met<D: WallGeometry>(&self, eng: &EngineN<D>) -> bool {
        let n = eng.n().max(1) as f64;
        let rule = match self.rule {
            Equilibrium::MeanKe => eng.kinetic_energy() / n < self.ke_per_disk,
            Equilibrium::TranslationalKe => eng.translational_ke() / n < self.ke_per_disk,
            Equilibrium::ForceBalance => {
                let (f, t) = eng.max_imbalance();
                f < self.force_tol && t < self.force_tol
            }
            Equilibrium::BackboneBalance => match relax::backbone_imbalance(eng) {
                Some((f, t)) => f < self.force_tol && t < self.force_tol,
                None => false,
            },
            Equilibrium::BackboneAndNew | Equilibrium::BackboneAndNewAtRest => {
                let at_rest = self.rule == Equilibrium::BackboneAndNewAtRest;
                match relax::backbone_and_new_imbalance(eng, self.new_from, at_rest) {
                    Some(m) => m < self.force_tol,
                    None => false,
                }
            }
        };
        rule && (self.max_force <= 0.0 || eng.max_net_force() < self.max_force)
    }
}

/// Outcome of a relaxation.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RelaxReport {
    /// Steps taken.
    pub steps: u64,
    /// Whether the thresholds were met (false: stopped at max_steps).
    pub converged: bool,
    /// Kinetic energy per disk at the end.
    pub ke_per_disk: f64,
    /// Max |net force| at the end.
    pub max_force: f64,
}

/// A relaxation that did not converge, as an error.
pub fn not_converged(r: &RelaxReport, what: &str) -> Error {
    Error::runtime(format!(
        "{what} did not reach equilibrium in {} steps (KE per disk {:.3e}, max force {:.3e}); raise protocol.max_steps or loosen protocol.ke_per_disk / protocol.max_force",
        r.steps, r.ke_per_disk, r.max_force
    ))
}
