//! Observers of an engine's state: every contact with its forces and history (re-evaluated
//! without updating the history), kinetic energy, net forces, weight, pile top, and the safety
//! check (NaN, escaped disks, runaway energy).

use super::contact::{contact, ContactForce, NormalParams};
use super::engine::Engine;
use super::tangential::TangentialParams;
use super::walls::{self, BOTTOM};
use crate::error::{Error, Result};

/// One contact as reported by [`Engine::contacts`].
#[derive(Debug, Clone, Copy)]
pub struct ContactRecord {
    /// Disk i.
    pub i: usize,
    /// Disk j, or `None` for a wall.
    pub j: Option<usize>,
    /// Wall index (walls::LEFT/RIGHT/BOTTOM) when j is None.
    pub wall: usize,
    /// Normal force on i [x, y].
    pub fn_xy: [f64; 2],
    /// Tangential force on i [x, y].
    pub ft_xy: [f64; 2],
    /// Shear history.
    pub shear: [f64; 2],
    /// Overlap δ.
    pub overlap: f64,
}

impl Engine {
    /// Every contact at the current state (forces re-evaluated without updating history).
    pub fn contacts(&self) -> Vec<ContactRecord> {
        let mut out = vec![];
        let mut eng = self.clone();
        let fl = self.flags;
        let n = self.n();
        if eng.list.needs_rebuild(&eng.x, &eng.y) {
            eng.list.build(&eng.x, &eng.y, &eng.radius, &eng.mass);
        }
        for i in 0..n {
            let omi = if fl.rotation { self.omega[i] } else { 0.0 };
            for k in eng.list.start[i] as usize..eng.list.start[i + 1] as usize {
                let j = eng.list.nbr[k] as usize;
                let delx = self.x[i] - self.x[j];
                let dely = self.y[i] - self.y[j];
                let rsq = delx * delx + dely * dely;
                let radsum = self.radius[i] + self.radius[j];
                if rsq >= radsum * radsum {
                    continue;
                }
                let meff = self.mass[i] * self.mass[j] / (self.mass[i] + self.mass[j]);
                let wsum = if fl.rotation {
                    self.radius[i] * omi + self.radius[j] * self.omega[j]
                } else {
                    0.0
                };
                let mut s = if fl.friction {
                    eng.list.shear[k]
                } else {
                    [0.0; 2]
                };
                let c = eval(
                    fl.friction,
                    fl.rotation,
                    fl.damping,
                    &self.normal,
                    &self.tangential,
                    delx,
                    dely,
                    rsq,
                    radsum,
                    self.vx[i] - self.vx[j],
                    self.vy[i] - self.vy[j],
                    wsum,
                    meff,
                    &mut s,
                );
                out.push(ContactRecord {
                    i,
                    j: Some(j),
                    wall: 0,
                    fn_xy: [delx * c.ccel, dely * c.ccel],
                    ft_xy: [c.fs1, c.fs2],
                    shear: s,
                    overlap: radsum - rsq.sqrt(),
                });
            }
        }
        for i in 0..n {
            let radi = self.radius[i];
            let omi = if fl.rotation { self.omega[i] } else { 0.0 };
            for wall in 0..2 {
                let (dx, dy, which, mut s) = if wall == 0 {
                    if !self.walls.side {
                        continue;
                    }
                    let (dx, which) = walls::side_gap(self.x[i], self.walls.width);
                    let s = if fl.wall_friction {
                        self.side_hist[i]
                    } else {
                        [0.0; 2]
                    };
                    (dx, 0.0, which, s)
                } else {
                    if !self.walls.bottom {
                        continue;
                    }
                    let s = if fl.wall_friction {
                        self.floor_hist[i]
                    } else {
                        [0.0; 2]
                    };
                    (0.0, walls::floor_gap(self.y[i]), BOTTOM, s)
                };
                let rsq = dx * dx + dy * dy;
                if rsq > radi * radi {
                    continue;
                }
                let c = eval(
                    fl.wall_friction,
                    fl.rotation,
                    fl.damping,
                    &self.normal,
                    &self.tangential_wall,
                    dx,
                    dy,
                    rsq,
                    radi,
                    self.vx[i],
                    self.vy[i],
                    radi * omi,
                    self.mass[i],
                    &mut s,
                );
                out.push(ContactRecord {
                    i,
                    j: None,
                    wall: which,
                    fn_xy: [dx * c.ccel, dy * c.ccel],
                    ft_xy: [c.fs1, c.fs2],
                    shear: s,
                    overlap: radi - rsq.sqrt(),
                });
            }
        }
        out
    }

    /// Total kinetic energy ½mv² + ½Iω² with I = ½mR² [Mgσ].
    pub fn kinetic_energy(&self) -> f64 {
        let mut ke = 0.0;
        for i in 0..self.n() {
            ke += 0.5 * self.mass[i] * (self.vx[i] * self.vx[i] + self.vy[i] * self.vy[i]);
            if self.flags.rotation {
                let inertia = 0.5 * self.mass[i] * self.radius[i] * self.radius[i];
                ke += 0.5 * inertia * self.omega[i] * self.omega[i];
            }
        }
        ke
    }

    /// Largest |net force| on a disk at the last evaluation [Mg].
    pub fn max_net_force(&self) -> f64 {
        let mut m: f64 = 0.0;
        for i in 0..self.n() {
            m = m.max((self.fx[i] * self.fx[i] + self.fy[i] * self.fy[i]).sqrt());
        }
        m
    }

    /// Total weight Σ m g [Mg].
    pub fn weight(&self) -> f64 {
        self.mass.iter().sum::<f64>() * self.g
    }

    /// Height of the pile top max(y + R) (0 when empty) [σ].
    pub fn top(&self) -> f64 {
        self.y
            .iter()
            .zip(&self.radius)
            .map(|(y, r)| y + r)
            .fold(0.0, f64::max)
    }

    /// Checks for NaN, escaped disks and runaway kinetic energy.
    pub fn check(&self, max_ke_per_disk: f64, escape_height: f64) -> Result<()> {
        let w = self.walls;
        for i in 0..self.n() {
            let (x, y, r) = (self.x[i], self.y[i], self.radius[i]);
            if !(x.is_finite() && y.is_finite() && self.vx[i].is_finite() && self.vy[i].is_finite())
            {
                return Err(Error::runtime(format!(
                    "step {}: disk {i} has a non-finite position or velocity (NaN): the time step is too large or the scene is unstable",
                    self.step
                )));
            }
            let out_side = w.side && (x < -r || x > w.width + r);
            let out_floor = w.bottom && y < -r;
            if out_side || out_floor || y.abs() > escape_height || x.abs() > 1e6 {
                return Err(Error::runtime(format!(
                    "step {}: disk {i} escaped the container at ({x:.4}, {y:.4}); lower dt or check the initial overlaps",
                    self.step
                )));
            }
        }
        let n = self.n().max(1) as f64;
        let ke = self.kinetic_energy();
        if ke.is_nan() || ke / n > max_ke_per_disk {
            return Err(Error::runtime(format!(
                "step {}: runaway kinetic energy {ke:.4e} ({:.4e} per disk > safety.max_ke_per_disk = {max_ke_per_disk})",
                self.step,
                ke / n
            )));
        }
        Ok(())
    }
}

/// Runtime-dispatched evaluation of one contact (observers; not the hot loop).
#[allow(clippy::too_many_arguments)]
fn eval(
    fric: bool,
    rot: bool,
    damp: bool,
    np: &NormalParams,
    tp: &TangentialParams,
    delx: f64,
    dely: f64,
    rsq: f64,
    radsum: f64,
    vr1: f64,
    vr2: f64,
    wsum: f64,
    meff: f64,
    s: &mut [f64; 2],
) -> ContactForce {
    macro_rules! c {
        ($a:literal, $b:literal, $c:literal) => {
            contact::<$a, $b, $c>(
                np, tp, delx, dely, rsq, radsum, vr1, vr2, wsum, meff, s, false,
            )
        };
    }
    match (fric, rot, damp) {
        (false, false, false) => c!(false, false, false),
        (false, false, true) => c!(false, false, true),
        (false, true, false) => c!(false, true, false),
        (false, true, true) => c!(false, true, true),
        (true, false, false) => c!(true, false, false),
        (true, false, true) => c!(true, false, true),
        (true, true, false) => c!(true, true, false),
        (true, true, true) => c!(true, true, true),
    }
}
