//! The engine assembled from a scene: structure-of-arrays state, only the force terms the scene
//! asks for (a closed set, dispatched once per step to a monomorphised loop — no `dyn` in the hot
//! loop), and the LAMMPS Verlet stage order:
//! `initial_integrate → neighbours → forces (pair, then gravity, side walls, floor) → final_integrate`.

use super::contact::{contact, NormalParams};
use super::integrator;
use super::neighbours::{Mode, NeighbourList};
pub use super::observe::ContactRecord;
use super::scene::Scene;
use super::tangential::TangentialParams;
use super::walls::{self, WallTotal, Walls, BOTTOM};
use crate::error::{Error, Result};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

/// One step in this many is timed per stage.
const TIMER_EVERY: u64 = 16;

/// The closed set of terms an engine may contain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Term {
    /// Hooke normal spring between disks.
    NormalSpring,
    /// Normal velocity dashpot (disks and walls).
    NormalDamping,
    /// Disk–disk tangential force with shear history.
    Friction,
    /// Disk–wall tangential force with shear history.
    WallFriction,
    /// Angular velocity, torques and their integration.
    Rotation,
    /// Gravity along −y.
    Gravity,
    /// Side walls x = 0, x = width.
    SideWalls,
    /// Floor y = 0.
    Floor,
}

/// Which terms exist (from `[effects]` and `[container]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flags {
    /// Gravity.
    pub gravity: bool,
    /// Disk–disk friction.
    pub friction: bool,
    /// Disk–wall friction.
    pub wall_friction: bool,
    /// Rotation.
    pub rotation: bool,
    /// Damping.
    pub damping: bool,
}

/// Wall-clock seconds spent per stage.
#[derive(Debug, Clone, Copy, Default, serde::Serialize)]
pub struct Timers {
    /// Neighbour-list checks and rebuilds.
    pub neighbours: f64,
    /// Force evaluation.
    pub forces: f64,
    /// Both half kicks and the drift.
    pub integrate: f64,
    /// Observers, checks and outputs.
    pub observe: f64,
}

/// A copy of the dynamic state (for "last good state" and checkpoints).
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// Step counter.
    pub step: u64,
    /// Positions, velocities, ω.
    pub x: Vec<f64>,
    /// y.
    pub y: Vec<f64>,
    /// vx.
    pub vx: Vec<f64>,
    /// vy.
    pub vy: Vec<f64>,
    /// ω (zeros when rotation is off).
    pub omega: Vec<f64>,
    /// Forces and torques of the last evaluation (the next half kick uses them).
    pub fx: Vec<f64>,
    /// fy.
    pub fy: Vec<f64>,
    /// torque (zeros when rotation is off).
    pub torque: Vec<f64>,
    /// Diameters.
    pub diameter: Vec<f64>,
    /// Pair shear history (i, j, s).
    pub pair_history: Vec<(u32, u32, [f64; 2])>,
    /// Side-wall and floor shear history per disk.
    pub wall_history: Vec<[f64; 4]>,
}

/// The DEM engine.
#[derive(Debug, Clone)]
pub struct Engine {
    /// Centre x [σ].
    pub x: Vec<f64>,
    /// Centre y [σ].
    pub y: Vec<f64>,
    /// Velocity x.
    pub vx: Vec<f64>,
    /// Velocity y.
    pub vy: Vec<f64>,
    /// Force x.
    pub fx: Vec<f64>,
    /// Force y.
    pub fy: Vec<f64>,
    /// Angular velocity (empty when rotation is off).
    pub omega: Vec<f64>,
    /// Torque (empty when rotation is off).
    pub torque: Vec<f64>,
    /// Radius.
    pub radius: Vec<f64>,
    /// Mass.
    pub mass: Vec<f64>,
    cfm: Vec<f64>,
    cirot: Vec<f64>,
    /// Normal law.
    pub normal: NormalParams,
    /// Disk–disk tangential law.
    pub tangential: TangentialParams,
    /// Disk–wall tangential law.
    pub tangential_wall: TangentialParams,
    /// Gravity magnitude (0 when off).
    pub g: f64,
    /// Time step.
    pub dt: f64,
    /// Areal density (for added disks).
    pub density: f64,
    /// Terms.
    pub flags: Flags,
    /// Walls.
    pub walls: Walls,
    /// Neighbour list with pair history.
    pub list: NeighbourList,
    pub(crate) side_hist: Vec<[f64; 2]>,
    pub(crate) floor_hist: Vec<[f64; 2]>,
    /// Disks within R + skin of a wall at the last list build (the only ones that can touch one
    /// before the next build).
    wall_cand: Vec<u32>,
    /// Totals of the last force evaluation per wall (left, right, bottom).
    pub wall_totals: [WallTotal; 3],
    /// Steps done.
    pub step: u64,
    /// Stage timers.
    pub timers: Timers,
    forces_ready: bool,
}

macro_rules! dispatch {
    ($self:ident, $f:ident, $($arg:expr),*) => {{
        let fl = $self.flags;
        match (fl.friction, fl.wall_friction, fl.rotation, fl.damping) {
            (false, false, false, false) => $self.$f::<false, false, false, false>($($arg),*),
            (false, false, false, true) => $self.$f::<false, false, false, true>($($arg),*),
            (false, false, true, false) => $self.$f::<false, false, true, false>($($arg),*),
            (false, false, true, true) => $self.$f::<false, false, true, true>($($arg),*),
            (false, true, false, false) => $self.$f::<false, true, false, false>($($arg),*),
            (false, true, false, true) => $self.$f::<false, true, false, true>($($arg),*),
            (false, true, true, false) => $self.$f::<false, true, true, false>($($arg),*),
            (false, true, true, true) => $self.$f::<false, true, true, true>($($arg),*),
            (true, false, false, false) => $self.$f::<true, false, false, false>($($arg),*),
            (true, false, false, true) => $self.$f::<true, false, false, true>($($arg),*),
            (true, false, true, false) => $self.$f::<true, false, true, false>($($arg),*),
            (true, false, true, true) => $self.$f::<true, false, true, true>($($arg),*),
            (true, true, false, false) => $self.$f::<true, true, false, false>($($arg),*),
            (true, true, false, true) => $self.$f::<true, true, false, true>($($arg),*),
            (true, true, true, false) => $self.$f::<true, true, true, false>($($arg),*),
            (true, true, true, true) => $self.$f::<true, true, true, true>($($arg),*),
        }
    }};
}

impl Engine {
    /// Assembles an engine from a validated scene, with explicit and generated disks.
    pub fn from_scene(scene: &Scene) -> Result<Engine> {
        Self::from_scene_with_mode(
            scene,
            Mode::Verlet {
                skin: scene.integrator.skin,
            },
        )
    }

    /// As [`Engine::from_scene`] with a chosen neighbour mode (`Mode::Brute` for reference runs).
    pub fn from_scene_with_mode(scene: &Scene, mode: Mode) -> Result<Engine> {
        let e = &scene.effects;
        let m = &scene.material;
        let flags = Flags {
            gravity: e.gravity,
            friction: e.friction,
            wall_friction: e.wall_friction,
            rotation: e.rotation,
            damping: e.damping,
        };
        let damp = |g: f64| if e.damping { g } else { 0.0 };
        let dt = scene.integrator.dt;
        let mut eng = Engine {
            x: vec![],
            y: vec![],
            vx: vec![],
            vy: vec![],
            fx: vec![],
            fy: vec![],
            omega: vec![],
            torque: vec![],
            radius: vec![],
            mass: vec![],
            cfm: vec![],
            cirot: vec![],
            normal: NormalParams {
                kn: m.kn,
                gamma_n: damp(m.gamma_n),
            },
            tangential: TangentialParams {
                kt: m.kt(),
                gamma_t: damp(m.gamma_t()),
                mu: m.mu,
                dt,
            },
            tangential_wall: TangentialParams {
                kt: m.kt(),
                gamma_t: damp(m.gamma_t()),
                mu: m.mu_wall(),
                dt,
            },
            g: if e.gravity { 1.0 } else { 0.0 },
            dt,
            density: m.density,
            flags,
            walls: Walls {
                side: scene.container.side_walls,
                width: scene.container.width,
                bottom: scene.container.bottom,
            },
            list: NeighbourList::new(mode, e.friction),
            side_hist: vec![],
            floor_hist: vec![],
            wall_cand: vec![],
            wall_totals: Default::default(),
            step: 0,
            timers: Timers::default(),
            forces_ready: false,
        };
        for p in &scene.particles {
            eng.add_disk(p.x, p.y, p.diameter, p.vx, p.vy, p.omega);
        }
        if let Some(path) = &scene.particles_csv {
            load_csv(&mut eng, path)?;
        }
        if let Some(g) = &scene.generator {
            generate(&mut eng, scene, g)?;
        }
        Ok(eng)
    }

    /// The terms this engine computes.
    pub fn terms(&self) -> Vec<Term> {
        let mut t = vec![Term::NormalSpring];
        if self.flags.damping {
            t.push(Term::NormalDamping);
        }
        if self.flags.friction {
            t.push(Term::Friction);
        }
        if self.flags.wall_friction && (self.walls.side || self.walls.bottom) {
            t.push(Term::WallFriction);
        }
        if self.flags.rotation {
            t.push(Term::Rotation);
        }
        if self.flags.gravity {
            t.push(Term::Gravity);
        }
        if self.walls.side {
            t.push(Term::SideWalls);
        }
        if self.walls.bottom {
            t.push(Term::Floor);
        }
        t
    }

    /// Whether a pair shear-history store exists.
    pub fn has_shear_history(&self) -> bool {
        self.list.history
    }

    /// Whether angular state (ω, torque) exists.
    pub fn has_angular_state(&self) -> bool {
        self.flags.rotation
    }

    /// Number of disks.
    pub fn n(&self) -> usize {
        self.x.len()
    }

    /// Adds a disk (mass from the areal density). Invalidates forces and the list.
    pub fn add_disk(&mut self, x: f64, y: f64, diameter: f64, vx: f64, vy: f64, omega: f64) {
        let r = 0.5 * diameter;
        let m = std::f64::consts::PI * r * r * self.density;
        self.add_disk_mass(x, y, r, m, vx, vy, omega);
    }

    /// Adds a disk of given radius and mass.
    #[allow(clippy::too_many_arguments)]
    pub fn add_disk_mass(&mut self, x: f64, y: f64, r: f64, m: f64, vx: f64, vy: f64, omega: f64) {
        self.x.push(x);
        self.y.push(y);
        self.vx.push(vx);
        self.vy.push(vy);
        self.fx.push(0.0);
        self.fy.push(0.0);
        self.radius.push(r);
        self.mass.push(m);
        self.cfm.push(integrator::dtfm(self.dt, m));
        if self.flags.rotation {
            self.omega.push(omega);
            self.torque.push(0.0);
            self.cirot.push(integrator::dtirotate(self.dt, m, r));
        }
        if self.flags.wall_friction {
            self.side_hist.push([0.0; 2]);
            self.floor_hist.push([0.0; 2]);
        }
        self.list.invalidate();
        self.forces_ready = false;
    }

    /// Changes the time step (recomputes the cached integration factors).
    pub fn set_dt(&mut self, dt: f64) {
        self.dt = dt;
        self.tangential.dt = dt;
        self.tangential_wall.dt = dt;
        for i in 0..self.n() {
            self.cfm[i] = integrator::dtfm(dt, self.mass[i]);
            if self.flags.rotation {
                self.cirot[i] = integrator::dtirotate(dt, self.mass[i], self.radius[i]);
            }
        }
    }

    /// Rebuilds the neighbour list and the wall candidates.
    fn rebuild(&mut self) {
        self.list.build(&self.x, &self.y, &self.radius, &self.mass);
        let skin = match self.list.mode {
            Mode::Verlet { skin } => skin,
            Mode::Brute => f64::INFINITY,
        };
        let w = self.walls;
        self.wall_cand.clear();
        for i in 0..self.n() {
            let r = self.radius[i] + skin;
            let near = (w.side && (self.x[i] < r || self.x[i] > w.width - r))
                || (w.bottom && self.y[i] < r);
            if near || skin.is_infinite() {
                self.wall_cand.push(i as u32);
            } else if self.flags.wall_friction {
                // cannot touch a wall before the next build; its history is already zero
                self.side_hist[i] = [0.0; 2];
                self.floor_hist[i] = [0.0; 2];
            }
        }
    }

    /// LAMMPS `setup`: forces at the current state without updating any history.
    pub fn setup(&mut self) {
        if self.list.needs_rebuild(&self.x, &self.y) {
            self.rebuild();
        }
        self.compute_forces(false);
        self.forces_ready = true;
    }

    /// One velocity-Verlet step in LAMMPS's stage order.
    pub fn step(&mut self) {
        if !self.forces_ready {
            self.setup();
        }
        // Stage timers sample one step in TIMER_EVERY (clock reads cost ~100 ns per step,
        // a lot for small piles); the sampled times are scaled up.
        if self.step.is_multiple_of(TIMER_EVERY) {
            self.step_impl::<true>();
        } else {
            self.step_impl::<false>();
        }
    }

    fn step_impl<const TIMED: bool>(&mut self) {
        let t0 = TIMED.then(Instant::now);
        if self.flags.rotation {
            integrator::initial_integrate::<true>(
                self.dt,
                &mut self.x,
                &mut self.y,
                &mut self.vx,
                &mut self.vy,
                &self.fx,
                &self.fy,
                &self.cfm,
                &mut self.omega,
                &self.torque,
                &self.cirot,
            );
        } else {
            integrator::initial_integrate::<false>(
                self.dt,
                &mut self.x,
                &mut self.y,
                &mut self.vx,
                &mut self.vy,
                &self.fx,
                &self.fy,
                &self.cfm,
                &mut self.omega,
                &self.torque,
                &self.cirot,
            );
        }
        let t1 = TIMED.then(Instant::now);
        if self.list.needs_rebuild(&self.x, &self.y) {
            self.rebuild();
        }
        let t2 = TIMED.then(Instant::now);
        self.compute_forces(true);
        let t3 = TIMED.then(Instant::now);
        if self.flags.rotation {
            integrator::final_integrate::<true>(
                &mut self.vx,
                &mut self.vy,
                &self.fx,
                &self.fy,
                &self.cfm,
                &mut self.omega,
                &self.torque,
                &self.cirot,
            );
        } else {
            integrator::final_integrate::<false>(
                &mut self.vx,
                &mut self.vy,
                &self.fx,
                &self.fy,
                &self.cfm,
                &mut self.omega,
                &self.torque,
                &self.cirot,
            );
        }
        let t4 = TIMED.then(Instant::now);
        self.step += 1;
        if let (Some(t0), Some(t1), Some(t2), Some(t3), Some(t4)) = (t0, t1, t2, t3, t4) {
            let k = TIMER_EVERY as f64;
            self.timers.integrate += k * ((t1 - t0).as_secs_f64() + (t4 - t3).as_secs_f64());
            self.timers.neighbours += k * (t2 - t1).as_secs_f64();
            self.timers.forces += k * (t3 - t2).as_secs_f64();
        }
    }

    /// Runs `n` steps without checks.
    pub fn run(&mut self, n: u64) {
        for _ in 0..n {
            self.step();
        }
    }

    /// Evaluates all forces and torques (pair, gravity, walls) at the current state.
    /// `update` = false leaves every shear history unchanged (LAMMPS setup).
    pub fn compute_forces(&mut self, update: bool) {
        dispatch!(self, forces_impl, update)
    }

    fn forces_impl<const F: bool, const WF: bool, const R: bool, const D: bool>(
        &mut self,
        update: bool,
    ) {
        let n = self.n();
        self.fx.iter_mut().for_each(|v| *v = 0.0);
        self.fy.iter_mut().for_each(|v| *v = 0.0);
        if R {
            self.torque.iter_mut().for_each(|v| *v = 0.0);
        }
        let np = self.normal;
        let tp = self.tangential;
        let mut dummy = [0.0; 2];
        if self.list.start.len() != n + 1 {
            self.rebuild();
        }
        let list = &mut self.list;
        let (x, y, vx, vy, rad) = (
            &self.x[..n],
            &self.y[..n],
            &self.vx[..n],
            &self.vy[..n],
            &self.radius[..n],
        );
        let (fx, fy) = (&mut self.fx[..n], &mut self.fy[..n]);
        let (om, tq) = (&self.omega[..], &mut self.torque[..]);
        assert!(!R || (om.len() == n && tq.len() == n));
        for i in 0..n {
            let (xi, yi, vxi, vyi, radi) = (x[i], y[i], vx[i], vy[i], rad[i]);
            let omi = if R { om[i] } else { 0.0 };
            let (mut fxi, mut fyi) = (fx[i], fy[i]);
            let mut tqi = if R { tq[i] } else { 0.0 };
            let (a, b) = (list.start[i] as usize, list.start[i + 1] as usize);
            let nbr = &list.nbr[a..b];
            let meffs = &list.meff[a..b];
            for (kk, (&j, &meff)) in nbr.iter().zip(meffs).enumerate() {
                let j = j as usize;
                // SAFETY: the list is built for these n disks (checked above), so j < n.
                let (xj, yj, radj) = unsafe {
                    (
                        *x.get_unchecked(j),
                        *y.get_unchecked(j),
                        *rad.get_unchecked(j),
                    )
                };
                let delx = xi - xj;
                let dely = yi - yj;
                let rsq = delx * delx + dely * dely;
                let radsum = radi + radj;
                let k = a + kk;
                if rsq >= radsum * radsum {
                    if F && list.touch[k] {
                        list.touch[k] = false;
                        list.shear[k] = [0.0; 2];
                    }
                    continue;
                }
                let (vxj, vyj) = unsafe { (*vx.get_unchecked(j), *vy.get_unchecked(j)) };
                // SAFETY: with R, ω has one entry per disk.
                let wsum = if R {
                    radi * omi + radj * unsafe { *om.get_unchecked(j) }
                } else {
                    0.0
                };
                let shear = if F {
                    list.touch[k] = true;
                    &mut list.shear[k]
                } else {
                    &mut dummy
                };
                let c = contact::<F, R, D>(
                    &np,
                    &tp,
                    delx,
                    dely,
                    rsq,
                    radsum,
                    vxi - vxj,
                    vyi - vyj,
                    wsum,
                    meff,
                    shear,
                    update,
                );
                fxi += c.fx;
                fyi += c.fy;
                unsafe {
                    *fx.get_unchecked_mut(j) -= c.fx;
                    *fy.get_unchecked_mut(j) -= c.fy;
                }
                if R {
                    tqi -= radi * c.tor3;
                    // SAFETY: with R, the torque array has one entry per disk.
                    unsafe { *tq.get_unchecked_mut(j) -= radj * c.tor3 };
                }
            }
            fx[i] = fxi;
            fy[i] = fyi;
            if R {
                tq[i] = tqi;
            }
        }
        let mass = &self.mass;
        let (fy, n) = (&mut self.fy, self.x.len());
        if self.flags.gravity {
            let ga = -self.g;
            for i in 0..n {
                fy[i] += mass[i] * ga;
            }
        }
        self.wall_totals = Default::default();
        if self.walls.side || self.walls.bottom {
            self.walls_impl::<WF, R, D>(update);
        }
    }

    fn walls_impl<const WF: bool, const R: bool, const D: bool>(&mut self, update: bool) {
        let n = self.n();
        let np = self.normal;
        let tp = self.tangential_wall;
        let mut dummy = [0.0; 2];
        let w = self.walls;
        let _ = n;
        for &i in &self.wall_cand {
            let i = i as usize;
            let radi = self.radius[i];
            let omi = if R { self.omega[i] } else { 0.0 };
            for wall in 0..2 {
                let (dx, dy, which) = if wall == 0 {
                    if !w.side {
                        continue;
                    }
                    let (dx, which) = walls::side_gap(self.x[i], w.width);
                    (dx, 0.0, which)
                } else {
                    if !w.bottom {
                        continue;
                    }
                    (0.0, walls::floor_gap(self.y[i]), BOTTOM)
                };
                let rsq = dx * dx + dy * dy;
                let hist = if WF {
                    if wall == 0 {
                        &mut self.side_hist[i]
                    } else {
                        &mut self.floor_hist[i]
                    }
                } else {
                    &mut dummy
                };
                if rsq > radi * radi {
                    if WF && *hist != [0.0; 2] {
                        *hist = [0.0; 2];
                    }
                    continue;
                }
                let c = contact::<WF, R, D>(
                    &np,
                    &tp,
                    dx,
                    dy,
                    rsq,
                    radi,
                    self.vx[i],
                    self.vy[i],
                    radi * omi,
                    self.mass[i],
                    hist,
                    update,
                );
                self.fx[i] += c.fx;
                self.fy[i] += c.fy;
                if R {
                    self.torque[i] -= radi * c.tor3;
                }
                let t = &mut self.wall_totals[which];
                t.force[0] += c.fx;
                t.force[1] += c.fy;
                t.tangential[0] += c.fs1;
                t.tangential[1] += c.fs2;
                t.contacts += 1;
            }
        }
    }

    /// A copy of the full dynamic state (including contact history).
    pub fn snapshot(&self) -> Snapshot {
        let n = self.n();
        let wh = (0..n)
            .map(|i| {
                if self.flags.wall_friction {
                    let (s, f) = (self.side_hist[i], self.floor_hist[i]);
                    [s[0], s[1], f[0], f[1]]
                } else {
                    [0.0; 4]
                }
            })
            .collect();
        Snapshot {
            step: self.step,
            x: self.x.clone(),
            y: self.y.clone(),
            vx: self.vx.clone(),
            vy: self.vy.clone(),
            omega: if self.flags.rotation {
                self.omega.clone()
            } else {
                vec![0.0; n]
            },
            fx: self.fx.clone(),
            fy: self.fy.clone(),
            torque: if self.flags.rotation {
                self.torque.clone()
            } else {
                vec![0.0; n]
            },
            diameter: self.radius.iter().map(|r| 2.0 * r).collect(),
            pair_history: self.list.history_entries(),
            wall_history: wh,
        }
    }

    /// Replaces the state by `s` (disks, forces and history), exactly.
    pub fn restore(&mut self, s: &Snapshot) {
        let proto = self.clone();
        let mut e = proto;
        e.x.clear();
        e.y.clear();
        e.vx.clear();
        e.vy.clear();
        e.fx.clear();
        e.fy.clear();
        e.omega.clear();
        e.torque.clear();
        e.radius.clear();
        e.mass.clear();
        e.cfm.clear();
        e.cirot.clear();
        e.side_hist.clear();
        e.floor_hist.clear();
        e.list = NeighbourList::new(self.list.mode, self.list.history);
        for i in 0..s.x.len() {
            e.add_disk(s.x[i], s.y[i], s.diameter[i], s.vx[i], s.vy[i], s.omega[i]);
        }
        e.fx.clone_from(&s.fx);
        e.fy.clone_from(&s.fy);
        if e.flags.rotation {
            e.torque.clone_from(&s.torque);
        }
        if e.flags.wall_friction {
            for i in 0..s.x.len() {
                let h = s.wall_history[i];
                e.side_hist[i] = [h[0], h[1]];
                e.floor_hist[i] = [h[2], h[3]];
            }
        }
        e.rebuild();
        e.list.restore_history(&s.pair_history);
        e.step = s.step;
        e.forces_ready = true;
        e.timers = self.timers;
        *self = e;
    }

    /// Side- and floor-wall shear history of disk i (zeros without wall friction).
    pub fn wall_history(&self, i: usize) -> [f64; 4] {
        if self.flags.wall_friction {
            let (s, f) = (self.side_hist[i], self.floor_hist[i]);
            [s[0], s[1], f[0], f[1]]
        } else {
            [0.0; 4]
        }
    }
}

/// Places the generator's disks (RNG stream derived from the scene seed).
fn generate(eng: &mut Engine, scene: &Scene, g: &super::scene::Generator) -> Result<()> {
    let mut rng = ChaCha8Rng::seed_from_u64(scene.seed);
    rng.set_stream(0x9e37_79b9);
    let w = scene.container.width;
    let dmax = g.diameter * (1.0 + g.polydispersity);
    let mut diam = || {
        if g.polydispersity > 0.0 {
            g.diameter * (1.0 + g.polydispersity * (2.0 * rng.gen::<f64>() - 1.0))
        } else {
            g.diameter
        }
    };
    let ds: Vec<f64> = (0..g.n).map(|_| diam()).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(scene.seed);
    rng.set_stream(0x7f4a_7c15);
    match g.kind.as_str() {
        "lattice" => {
            let a = dmax + g.gap;
            let per_row = (((w - dmax) / a).floor() as usize + 1).max(1);
            let rowh = a * 3f64.sqrt() / 2.0;
            // Odd rows are shifted by a/2 and hold one disk fewer when the shift does not fit.
            let odd_fits = (per_row as f64 - 0.5) * a + dmax + 0.5 * g.gap <= w;
            let per_odd = if odd_fits || per_row == 1 {
                per_row
            } else {
                per_row - 1
            };
            let (mut row, mut col) = (0usize, 0usize);
            for &d in &ds {
                let count = if row % 2 == 1 { per_odd } else { per_row };
                let shift = if row % 2 == 1 && per_row > 1 {
                    0.5 * a
                } else {
                    0.0
                };
                let rh = if per_row > 1 { rowh } else { a };
                let x = 0.5 * dmax + g.gap * 0.5 + col as f64 * a + shift;
                let y = g.y_min + 0.5 * dmax + g.gap * 0.5 + row as f64 * rh;
                eng.add_disk(x.min(w - 0.5 * d), y, d, 0.0, 0.0, 0.0);
                col += 1;
                if col == count {
                    col = 0;
                    row += 1;
                }
            }
        }
        _ => {
            let area: f64 = ds.iter().map(|d| 0.25 * std::f64::consts::PI * d * d).sum();
            let h = g.height.unwrap_or(area / (0.3 * w) + dmax);
            let mut placed: Vec<(f64, f64, f64)> = vec![];
            for &d in &ds {
                let r = 0.5 * d;
                let mut ok = false;
                for _ in 0..10_000 {
                    let x = r + (w - d) * rng.gen::<f64>();
                    let y = g.y_min + r + (h - d).max(0.0) * rng.gen::<f64>();
                    if placed.iter().all(|&(px, py, pr)| {
                        (px - x).powi(2) + (py - y).powi(2) >= (pr + r + 0.01).powi(2)
                    }) {
                        placed.push((x, y, r));
                        ok = true;
                        break;
                    }
                }
                if !ok {
                    return Err(Error::input(
                        "generator.height",
                        format!("could not place {} non-overlapping disks in {w} × {h}", g.n),
                        "raise generator.height or lower generator.n",
                    ));
                }
            }
            for (x, y, r) in placed {
                eng.add_disk(x, y, 2.0 * r, 0.0, 0.0, 0.0);
            }
        }
    }
    Ok(())
}

/// Adds the disks of a `final.csv` (columns id,x,y,vx,vy,omega,diameter,mass).
fn load_csv(eng: &mut Engine, path: &str) -> Result<()> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        Error::input(
            "particles_csv",
            format!("cannot read '{path}': {e}"),
            "give the path of a final.csv written by janssen simulate",
        )
    })?;
    for (k, line) in text.lines().enumerate().skip(1) {
        if line.trim().is_empty() || line.starts_with('#') {
            continue;
        }
        let v: Vec<f64> = line
            .split(',')
            .map(|s| s.trim().parse::<f64>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| {
                Error::input(
                    format!("{path}:{}", k + 1),
                    "not a row of numbers",
                    "expected id,x,y,vx,vy,omega,diameter,mass",
                )
            })?;
        if v.len() < 7 {
            return Err(Error::input(
                format!("{path}:{}", k + 1),
                "too few columns",
                "expected id,x,y,vx,vy,omega,diameter,mass",
            ));
        }
        eng.add_disk(v[1], v[2], v[6], v[3], v[4], v[5]);
    }
    Ok(())
}
