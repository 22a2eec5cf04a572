//! The engine assembled from a scene, for disks (`Engine<Two>`, alias [`Engine`]) or spheres
//! (`Engine<Three>`, alias [`Engine3`]): structure-of-arrays state, only the force terms the
//! scene asks for (a closed set, dispatched once per step to a monomorphised loop — no `dyn`
//! and no dimension test in the hot loop), and the LAMMPS Verlet stage order
//! `initial_integrate → neighbours → forces (pair, then gravity, side walls, floor) →
//! final_integrate`.
//!
//! Private submodules:
//! - `forces`: the pair and wall loops, and the contact visitor the observers use;
//! - `batch`: the 3D pair contacts in SIMD lanes, with the scalar kernel's bits;
//! - `parallel`: the same step on several threads, bit for bit;
//! - `snapshot`: copies of the full state and exact restore;
//! - `packing`: generated packings and particle files.

mod batch;
mod forces;
mod granular;
mod packing;
mod parallel;
mod snapshot;

pub use forces::ContactRecord;
pub use snapshot::Snapshot;

use super::contact::NormalParams;
use super::dim::{Dim, Three, Two};
use super::granular::{GranularParams, RollParams, TwistParams};
use super::integrator;
use super::neighbours::{Mode, NeighbourList};
use super::scene::Scene;
use super::tangential::TangentialParams;
use super::walls::{WallGeometry, WallTotal, Walls};
use crate::error::Result;
use std::time::Instant;

/// The 2D disk engine.
pub type Engine = EngineN<Two>;
/// The 3D sphere engine.
pub type Engine3 = EngineN<Three>;

/// How the contacts of 3D scenes with friction, rotation and damping are evaluated. All give
/// the same bits (the block kernel does the scalar kernel's operations in its order).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ContactKernel {
    /// Blocks of contacts in the widest lanes the CPU has, AVX-512 (eight doubles) or AVX2
    /// (four), else one at a time (the default: with two lanes only, the blocks are slower
    /// than the scalar loop, `benches/contact_kernel.rs`).
    #[default]
    Auto,
    /// Blocks of contacts in AVX2 lanes even when the CPU has AVX-512 (one at a time without
    /// AVX2).
    Avx2,
    /// Blocks of contacts with the instructions every x86-64 has (SSE2: two lanes).
    Baseline,
    /// One contact at a time through the scalar kernel.
    Scalar,
}

impl ContactKernel {
    /// The lanes of the block kernel, or `None` for one contact at a time.
    pub(crate) fn lanes(self) -> Option<batch::Lanes> {
        match self {
            ContactKernel::Auto => batch::Lanes::widest(),
            ContactKernel::Avx2 => batch::Lanes::widest().map(|_| batch::Lanes::Avx2),
            ContactKernel::Baseline => Some(batch::Lanes::Baseline),
            ContactKernel::Scalar => None,
        }
    }
}

/// One step in this many is timed per stage.
const TIMER_EVERY: u64 = 16;

/// Fewer grains per thread than this run serially: below it the barriers cost more than the
/// split saves (measured: 95 spheres on 2 threads of a loaded 2-core machine ran 16× slower).
pub const MIN_GRAINS_PER_THREAD: usize = 150;

/// The closed set of terms an engine may contain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Term {
    /// Hooke normal spring between grains.
    NormalSpring,
    /// Normal velocity dashpot (grains and walls).
    NormalDamping,
    /// Grain–grain tangential force with shear history.
    Friction,
    /// Grain–wall tangential force with shear history.
    WallFriction,
    /// Angular velocity, torques and their integration.
    Rotation,
    /// Gravity along −up (−y in 2D, −z in 3D).
    Gravity,
    /// Side walls (2D: x = 0, x = width; 3D: the cylinder).
    SideWalls,
    /// Floor at up = 0.
    Floor,
    /// Rolling resistance (`pair granular … rolling sds`), grains and walls.
    RollingResistance,
    /// Twisting resistance (`twisting marshall` or `sds`), grains and walls.
    TwistingResistance,
}

/// Which terms exist (from `[effects]` and `[container]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flags {
    /// Gravity.
    pub gravity: bool,
    /// Grain–grain friction.
    pub friction: bool,
    /// Grain–wall friction.
    pub wall_friction: bool,
    /// Rotation.
    pub rotation: bool,
    /// Damping.
    pub damping: bool,
    /// Rolling resistance (the `pair granular` law).
    pub rolling: bool,
    /// Twisting resistance (the `pair granular` law).
    pub twisting: bool,
}

impl Flags {
    /// Whether the contact law is LAMMPS's `pair granular` ([`crate::dem::granular`]).
    pub fn granular(&self) -> bool {
        self.rolling || self.twisting
    }
}

/// The `pair granular` law of an engine with rolling or twisting resistance: grain–grain and
/// grain–wall parameters (they differ in μ only).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GranularLaw {
    /// `pair_coeff * * …`.
    pub pair: GranularParams,
    /// `fix wall/gran granular …`.
    pub wall: GranularParams,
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
    /// Waiting at thread barriers (multi-threaded steps only).
    pub sync: f64,
}

/// The DEM engine in dimension `D`. Components that do not exist are empty vectors: `z`,
/// `vz`, `fz` in 2D; `omega`, `torque` without rotation.
#[derive(Debug, Clone)]
pub struct EngineN<D: WallGeometry> {
    /// Centre x \[σ\].
    pub x: Vec<f64>,
    /// Centre y \[σ\].
    pub y: Vec<f64>,
    /// Centre z \[σ\] (3D).
    pub z: Vec<f64>,
    /// Velocity x.
    pub vx: Vec<f64>,
    /// Velocity y.
    pub vy: Vec<f64>,
    /// Velocity z (3D).
    pub vz: Vec<f64>,
    /// Force x.
    pub fx: Vec<f64>,
    /// Force y.
    pub fy: Vec<f64>,
    /// Force z (3D).
    pub fz: Vec<f64>,
    /// Angular velocity (a scalar about z in 2D, a vector in 3D; empty without rotation).
    pub omega: Vec<D::W>,
    /// Torque (as ω).
    pub torque: Vec<D::W>,
    /// Radius.
    pub radius: Vec<f64>,
    /// Mass.
    pub mass: Vec<f64>,
    cfm: Vec<f64>,
    cirot: Vec<f64>,
    /// Normal law.
    pub normal: NormalParams,
    /// Grain–grain tangential law.
    pub tangential: TangentialParams,
    /// Grain–wall tangential law.
    pub tangential_wall: TangentialParams,
    /// Gravity magnitude (0 when off).
    pub g: f64,
    /// Time step.
    pub dt: f64,
    /// Density (areal in 2D) of added grains.
    pub density: f64,
    /// Terms.
    pub flags: Flags,
    /// Walls.
    pub walls: Walls,
    /// Neighbour list with pair history.
    pub list: NeighbourList<D>,
    /// How the contacts are evaluated where the block kernel applies.
    kernel: ContactKernel,
    pub(crate) side_hist: Vec<D::V>,
    pub(crate) floor_hist: Vec<D::V>,
    /// The `pair granular` law (only with rolling or twisting resistance).
    pub granular: Option<GranularLaw>,
    /// Side-wall and floor rolling history per grain (empty without rolling resistance).
    pub wall_roll: [Vec<D::V>; 2],
    /// Side-wall and floor twisting history per grain (empty without twisting resistance).
    pub wall_twist: [Vec<f64>; 2],
    /// Grains within R + skin of a wall at the last list build (the only ones that can touch
    /// one before the next build), in increasing order.
    wall_cand: Vec<u32>,
    /// Totals of the last force evaluation per wall (2D: left, right, bottom; 3D: side, —,
    /// bottom), summed over grains in increasing index.
    pub wall_totals: [WallTotal<D>; 3],
    /// Per-grain wall forces of the last evaluation (multi-threaded path), summed into
    /// `wall_totals` in grain order.
    wall_parts: Vec<[WallTotal<D>; 2]>,
    /// Steps done.
    pub step: u64,
    /// Particle-steps done: the sum over steps of the grain count of that step (a deposition's
    /// N grows, so this is not `step · n()`).
    pub particle_steps: u64,
    /// Stage timers.
    pub timers: Timers,
    threads: usize,
    forces_ready: bool,
}

/// Calls `$self.$f::<F, WF, R, D>(args)` with the engine's flags as const parameters.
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

impl<D: WallGeometry> EngineN<D> {
    /// Assembles an engine from a validated scene, with explicit and generated grains.
    pub fn from_scene(scene: &Scene) -> Result<Self> {
        Self::from_scene_with_mode(
            scene,
            Mode::Verlet {
                skin: scene.integrator.skin,
            },
        )
    }

    /// As [`EngineN::from_scene`] with a chosen neighbour mode (`Mode::Brute` for reference
    /// runs).
    pub fn from_scene_with_mode(scene: &Scene, mode: Mode) -> Result<Self> {
        scene.check_dimension(D::N)?;
        let e = &scene.effects;
        let m = &scene.material;
        let flags = Flags {
            gravity: e.gravity,
            friction: e.friction,
            wall_friction: e.wall_friction,
            rotation: e.rotation,
            damping: e.damping,
            rolling: e.rolling,
            twisting: e.twisting,
        };
        let damp = |g: f64| if e.damping { g } else { 0.0 };
        let dt = scene.integrator.dt;
        let granular = e.granular().then(|| {
            let (gn, gt) = (damp(m.gamma_n), damp(m.gamma_t()));
            let pair = GranularParams {
                kn: m.kn,
                gamma_n: gn,
                kt: m.kt(),
                xgt: if gn > 0.0 { gt / gn } else { 0.0 },
                mu: m.mu,
                dt,
                roll: RollParams {
                    k: m.kr(),
                    gamma: m.gamma_r(),
                    mu: m.mu_r.unwrap_or(0.0),
                },
                twist: match m.twist_model.unwrap_or_default() {
                    super::scene::TwistModel::Marshall => TwistParams::Marshall,
                    super::scene::TwistModel::Sds => TwistParams::Sds {
                        k: m.k_tw.unwrap_or(0.0),
                        gamma: m.gamma_tw.unwrap_or(0.0),
                        mu: m.mu_tw.unwrap_or(0.0),
                    },
                },
            };
            GranularLaw {
                pair,
                wall: GranularParams {
                    mu: m.mu_wall(),
                    ..pair
                },
            }
        });
        let mut eng = EngineN {
            x: vec![],
            y: vec![],
            z: vec![],
            vx: vec![],
            vy: vec![],
            vz: vec![],
            fx: vec![],
            fy: vec![],
            fz: vec![],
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
                width: scene.container.size(),
                bottom: scene.container.bottom,
            },
            list: {
                let mut l = NeighbourList::new(mode, e.friction);
                l.rolling = e.rolling;
                l.twisting = e.twisting;
                l
            },
            kernel: ContactKernel::Auto,
            side_hist: vec![],
            floor_hist: vec![],
            granular,
            wall_roll: [vec![], vec![]],
            wall_twist: [vec![], vec![]],
            wall_cand: vec![],
            wall_totals: Default::default(),
            wall_parts: vec![],
            step: 0,
            particle_steps: 0,
            timers: Timers::default(),
            threads: 1,
            forces_ready: false,
        };
        for p in &scene.particles {
            let pos = D::vec(|k| [p.x, p.y, p.z][k]);
            let vel = D::vec(|k| [p.vx, p.vy, p.vz][k]);
            let w = D::from_w3([p.omega_x, p.omega_y, p.omega_z]);
            eng.add_grain(pos, p.diameter, vel, w);
        }
        if let Some(path) = &scene.particles_csv {
            packing::load_csv(&mut eng, path)?;
        }
        if let Some(g) = &scene.generator {
            packing::generate(&mut eng, scene, g)?;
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
        if self.flags.rolling {
            t.push(Term::RollingResistance);
        }
        if self.flags.twisting {
            t.push(Term::TwistingResistance);
        }
        t
    }

    /// Whether rolling and twisting histories exist (pairs and walls).
    pub fn has_resistance_history(&self) -> (bool, bool) {
        (self.list.rolling, self.list.twisting)
    }

    /// Whether a pair shear-history store exists.
    pub fn has_shear_history(&self) -> bool {
        self.list.history
    }

    /// Whether angular state (ω, torque) exists.
    pub fn has_angular_state(&self) -> bool {
        self.flags.rotation
    }

    /// Number of grains.
    pub fn n(&self) -> usize {
        self.x.len()
    }

    /// Threads used by [`EngineN::run`] (1 = serial). Every thread count gives the same
    /// bits: the forces are summed per grain in one fixed order.
    pub fn set_threads(&mut self, threads: usize) {
        self.threads = threads.max(1);
        self.list.transpose = self.threads > 1;
        self.list.invalidate();
    }

    /// How contacts are evaluated in 3D scenes with friction, rotation and damping (every
    /// kind gives the same bits; the switch exists so that tests and benchmarks can show it).
    pub fn set_contact_kernel(&mut self, kernel: ContactKernel) {
        self.kernel = kernel;
    }

    /// Threads used by [`EngineN::run`].
    pub fn threads(&self) -> usize {
        self.threads
    }

    /// Position of grain i.
    #[inline(always)]
    pub fn pos(&self, i: usize) -> D::V {
        pos_of::<D>(&self.x, &self.y, &self.z, i)
    }

    /// Velocity of grain i.
    #[inline(always)]
    pub fn vel(&self, i: usize) -> D::V {
        pos_of::<D>(&self.vx, &self.vy, &self.vz, i)
    }

    /// Net force on grain i.
    #[inline(always)]
    pub fn force(&self, i: usize) -> D::V {
        pos_of::<D>(&self.fx, &self.fy, &self.fz, i)
    }

    /// Height (y in 2D, z in 3D) of grain i.
    #[inline(always)]
    pub fn up(&self, i: usize) -> f64 {
        if D::UP == 1 {
            self.y[i]
        } else {
            self.z[i]
        }
    }

    /// Velocity component k of every grain (mutable; FIRE and tests set velocities).
    pub fn vel_axis_mut(&mut self, k: usize) -> &mut Vec<f64> {
        match k {
            0 => &mut self.vx,
            1 => &mut self.vy,
            _ => &mut self.vz,
        }
    }

    /// Adds a disk (2D helper; mass from the areal density).
    pub fn add_disk(&mut self, x: f64, y: f64, diameter: f64, vx: f64, vy: f64, omega: f64) {
        let pos = D::vec(|k| [x, y, 0.0][k]);
        let vel = D::vec(|k| [vx, vy, 0.0][k]);
        self.add_grain(pos, diameter, vel, D::from_w3([0.0, 0.0, omega]));
    }

    /// Adds a grain (mass from the density, as LAMMPS `set density`).
    pub fn add_grain(&mut self, pos: D::V, diameter: f64, vel: D::V, omega: D::W) {
        let m = D::mass(diameter, self.density);
        self.add_grain_mass(pos, 0.5 * diameter, m, vel, omega);
    }

    /// Adds a grain of given radius and mass. Invalidates forces and the list.
    pub fn add_grain_mass(&mut self, pos: D::V, r: f64, m: f64, vel: D::V, omega: D::W) {
        self.x.push(pos[0]);
        self.y.push(pos[1]);
        self.vx.push(vel[0]);
        self.vy.push(vel[1]);
        self.fx.push(0.0);
        self.fy.push(0.0);
        if D::N == 3 {
            self.z.push(pos[2]);
            self.vz.push(vel[2]);
            self.fz.push(0.0);
        }
        self.radius.push(r);
        self.mass.push(m);
        self.cfm.push(integrator::dtfm(self.dt, m));
        if self.flags.rotation {
            self.omega.push(omega);
            self.torque.push(D::W::default());
            self.cirot
                .push(integrator::dtirotate(self.dt, m, r, D::INERTIA));
        }
        if self.flags.wall_friction {
            self.side_hist.push(D::V::default());
            self.floor_hist.push(D::V::default());
        }
        if self.flags.rolling {
            self.wall_roll
                .iter_mut()
                .for_each(|h| h.push(D::V::default()));
        }
        if self.flags.twisting {
            self.wall_twist.iter_mut().for_each(|h| h.push(0.0));
        }
        self.list.invalidate();
        self.forces_ready = false;
    }

    /// Changes the time step (recomputes the cached integration factors).
    pub fn set_dt(&mut self, dt: f64) {
        self.dt = dt;
        self.tangential.dt = dt;
        self.tangential_wall.dt = dt;
        if let Some(g) = &mut self.granular {
            g.pair.dt = dt;
            g.wall.dt = dt;
        }
        for i in 0..self.n() {
            self.cfm[i] = integrator::dtfm(dt, self.mass[i]);
            if self.flags.rotation {
                self.cirot[i] = integrator::dtirotate(dt, self.mass[i], self.radius[i], D::INERTIA);
            }
        }
    }

    fn needs_rebuild(&self) -> bool {
        let (x, y, z) = (&self.x, &self.y, &self.z);
        self.list
            .needs_rebuild(self.n(), |i| pos_of::<D>(x, y, z, i))
    }

    /// Rebuilds the neighbour list and the wall candidates.
    fn rebuild(&mut self) {
        let (x, y, z) = (&self.x, &self.y, &self.z);
        self.list.build(
            x.len(),
            |i| pos_of::<D>(x, y, z, i),
            &self.radius,
            &self.mass,
        );
        let skin = match self.list.mode {
            Mode::Verlet { skin } => skin,
            Mode::Brute => f64::INFINITY,
        };
        let w = self.walls;
        self.wall_cand.clear();
        for i in 0..self.n() {
            let near = D::near_wall(&self.pos(i), &w, self.radius[i] + skin);
            if near || skin.is_infinite() {
                self.wall_cand.push(i as u32);
            } else if self.flags.wall_friction {
                // cannot touch a wall before the next build; its history is already zero
                self.side_hist[i] = D::V::default();
                self.floor_hist[i] = D::V::default();
                if self.flags.rolling {
                    self.wall_roll
                        .iter_mut()
                        .for_each(|h| h[i] = D::V::default());
                }
                if self.flags.twisting {
                    self.wall_twist.iter_mut().for_each(|h| h[i] = 0.0);
                }
            }
        }
    }

    /// LAMMPS `setup`: forces at the current state without updating any history.
    pub fn setup(&mut self) {
        if self.needs_rebuild() {
            self.rebuild();
        }
        self.compute_forces(false);
        self.forces_ready = true;
    }

    /// One velocity-Verlet step in LAMMPS's stage order (serial).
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
        let n = self.n();
        self.initial_integrate(0..n);
        let t1 = TIMED.then(Instant::now);
        if self.needs_rebuild() {
            self.rebuild();
        }
        let t2 = TIMED.then(Instant::now);
        self.compute_forces(true);
        let t3 = TIMED.then(Instant::now);
        self.final_integrate(0..n);
        let t4 = TIMED.then(Instant::now);
        self.step += 1;
        self.particle_steps += n as u64;
        if let (Some(t0), Some(t1), Some(t2), Some(t3), Some(t4)) = (t0, t1, t2, t3, t4) {
            let k = TIMER_EVERY as f64;
            self.timers.integrate += k * ((t1 - t0).as_secs_f64() + (t4 - t3).as_secs_f64());
            self.timers.neighbours += k * (t2 - t1).as_secs_f64();
            self.timers.forces += k * (t3 - t2).as_secs_f64();
        }
    }

    /// First half kick and drift of grains `r` (LAMMPS `fix nve/sphere` initial_integrate).
    fn initial_integrate(&mut self, r: std::ops::Range<usize>) {
        let dt = self.dt;
        let cfm = &self.cfm[r.clone()];
        integrator::kick_drift(
            dt,
            &mut self.x[r.clone()],
            &mut self.vx[r.clone()],
            &self.fx[r.clone()],
            cfm,
        );
        integrator::kick_drift(
            dt,
            &mut self.y[r.clone()],
            &mut self.vy[r.clone()],
            &self.fy[r.clone()],
            cfm,
        );
        if D::N == 3 {
            integrator::kick_drift(
                dt,
                &mut self.z[r.clone()],
                &mut self.vz[r.clone()],
                &self.fz[r.clone()],
                cfm,
            );
        }
        if self.flags.rotation {
            integrator::kick_spin::<D>(
                &mut self.omega[r.clone()],
                &self.torque[r.clone()],
                &self.cirot[r],
            );
        }
    }

    /// Second half kick of grains `r`.
    fn final_integrate(&mut self, r: std::ops::Range<usize>) {
        let cfm = &self.cfm[r.clone()];
        integrator::kick(&mut self.vx[r.clone()], &self.fx[r.clone()], cfm);
        integrator::kick(&mut self.vy[r.clone()], &self.fy[r.clone()], cfm);
        if D::N == 3 {
            integrator::kick(&mut self.vz[r.clone()], &self.fz[r.clone()], cfm);
        }
        if self.flags.rotation {
            integrator::kick_spin::<D>(
                &mut self.omega[r.clone()],
                &self.torque[r.clone()],
                &self.cirot[r],
            );
        }
    }

    /// Runs `n` steps without checks (on [`EngineN::threads`] threads).
    pub fn run(&mut self, n: u64) {
        // the pair-granular law (rolling/twisting resistance) runs serially for now
        if self.threads > 1
            && n > 1
            && self.n() >= MIN_GRAINS_PER_THREAD * self.threads
            && !self.flags.granular()
        {
            if !self.forces_ready {
                self.setup();
            }
            dispatch!(self, run_par, n);
        } else {
            for _ in 0..n {
                self.step();
            }
        }
    }

    /// Evaluates all forces and torques (pair, gravity, walls) at the current state.
    /// `update` = false leaves every shear history unchanged (LAMMPS setup).
    pub fn compute_forces(&mut self, update: bool) {
        if self.flags.granular() {
            match (self.flags.rolling, self.flags.twisting) {
                (true, true) => self.forces_granular::<true, true>(update),
                (true, false) => self.forces_granular::<true, false>(update),
                _ => self.forces_granular::<false, true>(update),
            }
            return;
        }
        dispatch!(self, forces_impl, update)
    }

    /// Side- and floor-wall shear history of grain i (zeros without wall friction).
    pub fn wall_history(&self, i: usize) -> (D::V, D::V) {
        if self.flags.wall_friction {
            (self.side_hist[i], self.floor_hist[i])
        } else {
            (D::V::default(), D::V::default())
        }
    }

    /// Vertical force of the floor on the grains (+ = up) at the last evaluation \[Mg\].
    pub fn base_force(&self) -> f64 {
        self.wall_totals[super::walls::BOTTOM].force[D::UP]
    }

    /// Vertical force of the side walls on the grains (+ = up, supportive) \[Mg\].
    pub fn wall_vertical_force(&self) -> f64 {
        self.wall_totals[0].tangential[D::UP] + self.wall_totals[1].tangential[D::UP]
    }
}

/// Component vector of grain i from per-axis arrays.
#[inline(always)]
pub(crate) fn pos_of<D: Dim>(x: &[f64], y: &[f64], z: &[f64], i: usize) -> D::V {
    D::vec(|k| match k {
        0 => x[i],
        1 => y[i],
        _ => z[i],
    })
}
