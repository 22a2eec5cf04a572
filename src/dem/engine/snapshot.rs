//! Copies of the full dynamic state (for the guard's "last good state" and checkpoints) and
//! their exact restore.

use super::EngineN;
use crate::dem::neighbours::NeighbourList;
use crate::dem::walls::WallGeometry;
use crate::error::{Error, Result};

/// A copy of the dynamic state, contact history included. Per-axis arrays as in the engine
/// (`z`, `vz`, `fz` empty in 2D); ω and torque are zeros when rotation is off.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot<D: WallGeometry> {
    /// Step counter.
    pub step: u64,
    /// Particle-steps done ([`EngineN::particle_steps`]).
    pub particle_steps: u64,
    /// Positions.
    pub x: Vec<f64>,
    /// y.
    pub y: Vec<f64>,
    /// z (3D).
    pub z: Vec<f64>,
    /// Velocities.
    pub vx: Vec<f64>,
    /// vy.
    pub vy: Vec<f64>,
    /// vz (3D).
    pub vz: Vec<f64>,
    /// ω (zeros when rotation is off).
    pub omega: Vec<D::W>,
    /// Forces of the last evaluation (the next half kick uses them).
    pub fx: Vec<f64>,
    /// fy.
    pub fy: Vec<f64>,
    /// fz (3D).
    pub fz: Vec<f64>,
    /// Torques (zeros when rotation is off).
    pub torque: Vec<D::W>,
    /// Diameters.
    pub diameter: Vec<f64>,
    /// Pair shear history (i, j, s).
    pub pair_history: Vec<(u32, u32, D::V)>,
    /// Side-wall shear history per grain (zeros without wall friction).
    pub side_history: Vec<D::V>,
    /// Floor shear history per grain.
    pub floor_history: Vec<D::V>,
    /// Rolling history of the touching pairs, aligned with `pair_history` (empty without
    /// rolling resistance).
    pub pair_roll: Vec<D::V>,
    /// Twisting history of the touching pairs, aligned with `pair_history` (empty without
    /// twisting resistance).
    pub pair_twist: Vec<f64>,
    /// Side-wall and floor rolling history per grain (empty without rolling resistance).
    pub wall_roll: [Vec<D::V>; 2],
    /// Side-wall and floor twisting history per grain (empty without twisting resistance).
    pub wall_twist: [Vec<f64>; 2],
}

impl<D: WallGeometry> Snapshot<D> {
    /// Number of grains.
    pub fn n(&self) -> usize {
        self.x.len()
    }

    /// Checks that every per-grain array has one entry per grain (a checkpoint from another
    /// state, or a damaged one, must not be restored).
    pub fn validate(&self) -> Result<()> {
        let n = self.x.len();
        let nz = if D::N == 3 { n } else { 0 };
        let lens = [
            ("y", self.y.len(), n),
            ("z", self.z.len(), nz),
            ("vx", self.vx.len(), n),
            ("vy", self.vy.len(), n),
            ("vz", self.vz.len(), nz),
            ("omega", self.omega.len(), n),
            ("fx", self.fx.len(), n),
            ("fy", self.fy.len(), n),
            ("fz", self.fz.len(), nz),
            ("torque", self.torque.len(), n),
            ("diameter", self.diameter.len(), n),
            ("side_history", self.side_history.len(), n),
            ("floor_history", self.floor_history.len(), n),
        ];
        let np = self.pair_history.len();
        let optional = [
            ("pair_roll", self.pair_roll.len(), np),
            ("pair_twist", self.pair_twist.len(), np),
            ("side_roll", self.wall_roll[0].len(), n),
            ("floor_roll", self.wall_roll[1].len(), n),
            ("side_twist", self.wall_twist[0].len(), n),
            ("floor_twist", self.wall_twist[1].len(), n),
        ];
        let absent_ok =
            optional.map(|(name, len, want)| (name, len, if len == 0 { 0 } else { want }));
        for (name, len, want) in lens.into_iter().chain(absent_ok) {
            if len != want {
                return Err(Error::input(
                    "checkpoint",
                    format!("array '{name}' has {len} entries for {n} grains"),
                    "the checkpoint is damaged or from another run: delete it (and the run folder) and start again",
                ));
            }
        }
        if let Some(&(i, j, _)) = self
            .pair_history
            .iter()
            .find(|(i, j, _)| *i as usize >= n || *j as usize >= n || i >= j)
        {
            return Err(Error::input(
                "checkpoint",
                format!("pair history entry ({i}, {j}) is not a pair of {n} grains"),
                "the checkpoint is damaged: delete it and start the run again",
            ));
        }
        Ok(())
    }
}

impl<D: WallGeometry> EngineN<D> {
    /// A copy of the full dynamic state (including contact history).
    pub fn snapshot(&self) -> Snapshot<D> {
        let n = self.n();
        let (roll, twist) = self.list.resistance_entries();
        let (side, floor) = if self.flags.wall_friction {
            (self.side_hist.clone(), self.floor_hist.clone())
        } else {
            (vec![D::V::default(); n], vec![D::V::default(); n])
        };
        Snapshot {
            step: self.step,
            particle_steps: self.particle_steps,
            x: self.x.clone(),
            y: self.y.clone(),
            z: self.z.clone(),
            vx: self.vx.clone(),
            vy: self.vy.clone(),
            vz: self.vz.clone(),
            omega: if self.flags.rotation {
                self.omega.clone()
            } else {
                vec![D::W::default(); n]
            },
            fx: self.fx.clone(),
            fy: self.fy.clone(),
            fz: self.fz.clone(),
            torque: if self.flags.rotation {
                self.torque.clone()
            } else {
                vec![D::W::default(); n]
            },
            diameter: self.radius.iter().map(|r| 2.0 * r).collect(),
            pair_history: self.list.history_entries(),
            side_history: side,
            floor_history: floor,
            pair_roll: roll,
            pair_twist: twist,
            wall_roll: self.wall_roll.clone(),
            wall_twist: self.wall_twist.clone(),
        }
    }

    /// Whether a snapshot carries the rolling and twisting history this engine needs.
    fn resistance_matches(&self, s: &Snapshot<D>) -> Result<()> {
        let n = s.n();
        let want = |on: bool, len: usize, full: usize| !on || len == full;
        let (ro, tw) = (self.flags.rolling, self.flags.twisting);
        let np = s.pair_history.len();
        if want(ro, s.pair_roll.len(), np)
            && want(tw, s.pair_twist.len(), np)
            && s.wall_roll.iter().all(|h| want(ro, h.len(), n))
            && s.wall_twist.iter().all(|h| want(tw, h.len(), n))
            && (ro || s.pair_roll.is_empty() && s.wall_roll.iter().all(Vec::is_empty))
            && (tw || s.pair_twist.is_empty() && s.wall_twist.iter().all(Vec::is_empty))
        {
            Ok(())
        } else {
            Err(Error::input(
                "checkpoint",
                "its rolling/twisting history does not match the scene's effects.rolling and effects.twisting",
                "the checkpoint is from a scene with other effects: delete it and start again",
            ))
        }
    }

    /// Replaces the state by `s` (grains, forces and history), exactly. A snapshot whose
    /// arrays disagree in length, or whose history names pairs that do not touch, is an input
    /// error and leaves the engine unchanged.
    pub fn restore(&mut self, s: &Snapshot<D>) -> Result<()> {
        s.validate()?;
        self.resistance_matches(s)?;
        let mut e = self.clone();
        for v in [
            &mut e.x,
            &mut e.y,
            &mut e.z,
            &mut e.vx,
            &mut e.vy,
            &mut e.vz,
            &mut e.fx,
            &mut e.fy,
            &mut e.fz,
            &mut e.radius,
            &mut e.mass,
            &mut e.cfm,
            &mut e.cirot,
        ] {
            v.clear();
        }
        e.omega.clear();
        e.torque.clear();
        e.side_hist.clear();
        e.floor_hist.clear();
        e.wall_roll.iter_mut().for_each(Vec::clear);
        e.wall_twist.iter_mut().for_each(Vec::clear);
        e.list = NeighbourList::new(self.list.mode, self.list.history);
        e.list.transpose = self.list.transpose;
        e.list.rolling = self.list.rolling;
        e.list.twisting = self.list.twisting;
        for i in 0..s.n() {
            e.add_grain(
                super::pos_of::<D>(&s.x, &s.y, &s.z, i),
                s.diameter[i],
                super::pos_of::<D>(&s.vx, &s.vy, &s.vz, i),
                s.omega[i],
            );
        }
        e.fx.clone_from(&s.fx);
        e.fy.clone_from(&s.fy);
        e.fz.clone_from(&s.fz);
        if e.flags.rotation {
            e.torque.clone_from(&s.torque);
        }
        if e.flags.wall_friction {
            e.side_hist.clone_from(&s.side_history);
            e.floor_hist.clone_from(&s.floor_history);
        }
        if e.flags.rolling {
            e.wall_roll.clone_from(&s.wall_roll);
        }
        if e.flags.twisting {
            e.wall_twist.clone_from(&s.wall_twist);
        }
        e.rebuild();
        e.list
            .restore_history(&s.pair_history, &s.pair_roll, &s.pair_twist)
            .map_err(|m| {
                Error::input(
                    "checkpoint",
                    m,
                    "the checkpoint does not belong to this scene: delete it and start again",
                )
            })?;
        e.step = s.step;
        e.particle_steps = s.particle_steps;
        e.forces_ready = true;
        e.timers = self.timers;
        *self = e;
        Ok(())
    }
}
