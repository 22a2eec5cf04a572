//! `relax`: damped dynamics until the scene's equilibrium rule is met (checked every
//! `check_every` steps), or `max_steps`. [`relax_traced`] also records where the steps go (the
//! anatomy of a relaxation: fall, bounces, tail, and when each candidate rule would have been
//! met), without changing the trajectory.

use super::{Guard, RelaxParams, RelaxReport};
use crate::dem::engine::EngineN;
use crate::dem::walls::{WallGeometry, BOTTOM};
use crate::error::Result;

/// Relaxes by plain dynamics (the scene's damping and friction dissipate the energy).
pub fn relax<D: WallGeometry>(
    eng: &mut EngineN<D>,
    guard: &mut Guard<D>,
    p: &RelaxParams,
) -> Result<RelaxReport> {
    relax_traced(eng, guard, p, None)
}

/// Candidate equilibrium rules probed by a [`Trace`]: (column name, rule).
pub const PROBES: [(&str, Probe); 13] = [
    ("mean_ke_1e-8", Probe::MeanKe(1e-8)),
    ("translational_ke_1e-8", Probe::TranslationalKe(1e-8)),
    ("force_balance_1e-1", Probe::ForceBalance(1e-1)),
    ("force_balance_3e-2", Probe::ForceBalance(3e-2)),
    ("force_balance_1e-2", Probe::ForceBalance(1e-2)),
    ("force_balance_3e-3", Probe::ForceBalance(3e-3)),
    ("force_balance_1e-3", Probe::ForceBalance(1e-3)),
    ("force_balance_1e-4", Probe::ForceBalance(1e-4)),
    ("backbone_1e-1", Probe::Backbone(1e-1)),
    ("backbone_3e-2", Probe::Backbone(3e-2)),
    ("backbone_1e-2", Probe::Backbone(1e-2)),
    ("backbone_3e-3", Probe::Backbone(3e-3)),
    ("backbone_1e-3", Probe::Backbone(1e-3)),
];

/// A candidate rule and its threshold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Probe {
    /// KE per grain (translational + rotational) below the value.
    MeanKe(f64),
    /// Translational KE per grain below the value.
    TranslationalKe(f64),
    /// max |F|/(m g) and max |T|/(m g R) below the value.
    ForceBalance(f64),
    /// Every grain touches something, and the grains with at least `D::N` contacts (the
    /// load-bearing backbone; rattlers excluded, as in jamming studies) are in force and
    /// torque balance below the value.
    Backbone(f64),
}

/// Contacts of every grain (walls included).
pub fn contact_counts<D: WallGeometry>(eng: &EngineN<D>) -> Vec<usize> {
    let mut contacts = vec![0usize; eng.n()];
    for c in eng.contacts() {
        contacts[c.i] += 1;
        if let Some(j) = c.j {
            contacts[j] += 1;
        }
    }
    contacts
}

/// Largest force and torque imbalance over the grains with at least `D::N` contacts, or
/// `None` when some grain touches nothing (in flight).
pub fn backbone_imbalance<D: WallGeometry>(eng: &EngineN<D>) -> Option<(f64, f64)> {
    let c = contact_counts(eng);
    if c.contains(&0) {
        return None;
    }
    Some(
        (0..eng.n())
            .filter(|&i| c[i] >= D::N)
            .fold((0.0, 0.0), |(a, b), i| {
                let (f, t) = eng.imbalance(i);
                (f64::max(a, f), f64::max(b, t))
            }),
    )
}

/// Translational KE per grain below which the bounces of the new grains count as over.
pub const BOUNCE_KE: f64 = 1e-6;

/// Where the steps of one relaxation went, observed every `every` steps.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// Observation interval \[steps\].
    pub every: u64,
    /// Grains `new_from..` are the ones just inserted.
    pub new_from: usize,
    /// First observation at which a new grain feels any force but gravity (end of the fall).
    pub fall: Option<u64>,
    /// First observation, after the fall, with translational KE per grain < [`BOUNCE_KE`].
    pub bounces: Option<u64>,
    /// First observation at which each of [`PROBES`] was met.
    pub met: [Option<u64>; PROBES.len()],
}

impl Trace {
    /// A trace for a relaxation whose new grains start at index `new_from`.
    pub fn new(every: u64, new_from: usize) -> Trace {
        Trace {
            every: every.max(1),
            new_from,
            fall: None,
            bounces: None,
            met: [None; PROBES.len()],
        }
    }

    fn observe<D: WallGeometry>(&mut self, eng: &EngineN<D>, steps: u64) {
        let n = eng.n();
        if self.fall.is_none() {
            let touched = (self.new_from..n).any(|i| {
                let f = eng.force(i);
                let w = eng.mass[i] * eng.g;
                (0..D::N).any(|k| if k == D::UP { f[k] != -w } else { f[k] != 0.0 })
            });
            if touched {
                self.fall = Some(steps);
            }
        }
        let nn = n.max(1) as f64;
        let kt = eng.translational_ke() / nn;
        if self.fall.is_some() && self.bounces.is_none() && kt < BOUNCE_KE {
            self.bounces = Some(steps);
        }
        let mut imb = None;
        let mut bb = None;
        for (k, (_, probe)) in PROBES.iter().enumerate() {
            if self.met[k].is_some() {
                continue;
            }
            let ok = match *probe {
                Probe::MeanKe(t) => eng.kinetic_energy() / nn < t,
                Probe::TranslationalKe(t) => kt < t,
                Probe::ForceBalance(t) => {
                    let (f, tq) = *imb.get_or_insert_with(|| eng.max_imbalance());
                    f < t && tq < t
                }
                Probe::Backbone(t) => match *bb.get_or_insert_with(|| backbone_imbalance(eng)) {
                    Some((f, tq)) => f < t && tq < t,
                    None => false,
                },
            };
            if ok {
                self.met[k] = Some(steps);
            }
        }
    }
}

/// [`relax`], observing the state every `trace.every` steps when a trace is given (the
/// trajectory is the same with or without one).
pub fn relax_traced<D: WallGeometry>(
    eng: &mut EngineN<D>,
    guard: &mut Guard<D>,
    p: &RelaxParams,
    mut trace: Option<&mut Trace>,
) -> Result<RelaxReport> {
    let mut steps = 0;
    loop {
        let k = p.check_every.min(p.max_steps - steps).max(1);
        match trace.as_deref_mut() {
            None => guard.steps(eng, k)?,
            Some(t) => {
                let mut left = k;
                while left > 0 {
                    let s = left.min(t.every);
                    guard.steps(eng, s)?;
                    left -= s;
                    t.observe(eng, steps + k - left);
                }
            }
        }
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

/// Who holds the kinetic energy left at the end of a relaxation: shares of the total
/// (translational and rotational) held by the new grains, rattlers (fewer than `D::N`
/// contacts, walls included), grains on the floor, and the rest of the pile.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Residual {
    /// Translational KE per grain \[Mgσ\].
    pub ke_trans: f64,
    /// Rotational KE per grain \[Mgσ\].
    pub ke_rot: f64,
    /// Shares of the total KE: [new, rattler, floor, bulk] × [translational, rotational].
    pub shares: [[f64; 2]; 4],
    /// Largest |F|/(m g) and |T|/(m g R).
    pub imbalance: (f64, f64),
    /// Class (0 new, 1 rattler, 2 floor, 3 bulk) of the grain with the largest force
    /// imbalance.
    pub worst: usize,
}

/// Class names of [`Residual::shares`].
pub const CLASSES: [&str; 4] = ["new", "rattler", "floor", "bulk"];

/// The residual of the engine's present state; grains `new_from..` are the new ones.
pub fn residual<D: WallGeometry>(eng: &EngineN<D>, new_from: usize) -> Residual {
    let n = eng.n();
    let mut contacts = vec![0usize; n];
    let mut floor = vec![false; n];
    for c in eng.contacts() {
        contacts[c.i] += 1;
        match c.j {
            Some(j) => contacts[j] += 1,
            None => {
                if c.wall == BOTTOM {
                    floor[c.i] = true;
                }
            }
        }
    }
    let class = |i: usize| {
        if i >= new_from {
            0
        } else if contacts[i] < D::N {
            1
        } else if floor[i] {
            2
        } else {
            3
        }
    };
    let mut shares = [[0.0; 2]; 4];
    let (mut kt, mut kr) = (0.0, 0.0);
    let (mut worst, mut fmax) = (3, -1.0);
    for i in 0..n {
        let v = eng.vel(i);
        let t = 0.5 * eng.mass[i] * crate::dem::dim::dot::<D>(&v, &v);
        let r = if eng.flags.rotation {
            eng.grain_rotational_ke(i)
        } else {
            0.0
        };
        let c = class(i);
        shares[c][0] += t;
        shares[c][1] += r;
        kt += t;
        kr += r;
        let (f, _) = eng.imbalance(i);
        if f > fmax {
            fmax = f;
            worst = c;
        }
    }
    let total = (kt + kr).max(f64::MIN_POSITIVE);
    shares.iter_mut().flatten().for_each(|s| *s /= total);
    let nn = n.max(1) as f64;
    Residual {
        ke_trans: kt / nn,
        ke_rot: kr / nn,
        shares,
        imbalance: eng.max_imbalance(),
        worst,
    }
}
