//! LAMMPS run decks from a plain state, shared by 2D disks in a slot and 3D spheres in a
//! cylinder: the same law, walls, gravity, time step and fix order as the Rust engine
//! (`pair_style gran/hooke/history kn kt γn γt μ 1`, `fix nve/sphere [disc]` or `fix nve`
//! without rotation, `fix gravity`, then the side wall(s) and the floor as
//! `fix wall/gran hooke/history`). Positions, velocities, spins and radii go through a data
//! file and masses through `set atom ID mass`, all as shortest round-trip decimals, so both
//! codes start from bit-identical states. Dumps are read back and `lmp` run by [`super::lmp`].
//!
//! 2D (slot): `dimension 2`, `boundary m m p`, `xplane 0 W`, `yplane 0 NULL`,
//! `fix enforce2d`, dump `id x y vx vy omegaz`. 3D (cylinder, docs/physics.md §4b): `dimension 3`,
//! `boundary m m m`, `zcylinder R` (axis z through x = y = 0), `zplane 0 NULL`, dump
//! `id x y z vx vy vz omegax omegay omegaz`.

use crate::dem::engine::EngineN;
use crate::dem::granular::{RollParams, TwistParams};
use crate::dem::walls::WallGeometry;
use crate::dem::Scene;
use crate::error::{Error, Result};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The container of a run deck; it also fixes the dimension.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Geometry {
    /// 2D slot: side walls x = 0 and x = `width`, floor y = 0.
    Slot {
        /// Slot width W \[σ\].
        width: f64,
        /// Whether the side walls exist.
        side_walls: bool,
        /// Whether the floor exists.
        bottom: bool,
    },
    /// 3D cylinder: side wall of radius `diameter`/2 about the z axis, floor z = 0.
    Cylinder {
        /// Cylinder diameter D \[σ\].
        diameter: f64,
        /// Whether the side wall exists.
        side_walls: bool,
        /// Whether the floor exists.
        bottom: bool,
    },
}

impl Geometry {
    /// 2 or 3.
    pub fn dimension(&self) -> usize {
        match self {
            Geometry::Slot { .. } => 2,
            Geometry::Cylinder { .. } => 3,
        }
    }
}

/// The contact law as LAMMPS receives it: absent terms already zeroed (μ = 0 without friction,
/// γ = 0 without damping), so a reduced scene maps onto the same pair style.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Law {
    /// Normal stiffness k_n [Mg/σ].
    pub kn: f64,
    /// Tangential stiffness k_t [Mg/σ].
    pub kt: f64,
    /// Normal damping γ_n [√(g/σ)].
    pub gamma_n: f64,
    /// Tangential damping γ_t [√(g/σ)].
    pub gamma_t: f64,
    /// Grain–grain friction coefficient.
    pub mu: f64,
    /// Grain–wall tangential stiffness [Mg/σ].
    pub kt_wall: f64,
    /// Grain–wall tangential damping [√(g/σ)].
    pub gamma_t_wall: f64,
    /// Grain–wall friction coefficient.
    pub mu_wall: f64,
    /// Rolling resistance (`rolling sds k_r γ_r μ_r`); with it, or twisting, the law is
    /// written as `pair_style granular`.
    pub rolling: Option<RollParams>,
    /// Twisting resistance (`twisting marshall` or `twisting sds …`).
    pub twisting: Option<TwistParams>,
}

impl Law {
    /// The docs/physics.md §4 defaults (k_n = 2e5, k_t = 2/7 k_n, γ_n = 50, γ_t = γ_n/2) with
    /// friction μ on grains and walls.
    pub fn silbert(mu: f64) -> Law {
        let kn = 2.0e5;
        Law {
            kn,
            kt: kn * 2.0 / 7.0,
            gamma_n: 50.0,
            gamma_t: 25.0,
            mu,
            kt_wall: kn * 2.0 / 7.0,
            gamma_t_wall: 25.0,
            mu_wall: mu,
            rolling: None,
            twisting: None,
        }
    }

    /// The law of an engine: its parameters, with μ = 0 for an absent friction term (the
    /// engine already holds γ = 0 without damping).
    pub fn of<D: WallGeometry>(e: &EngineN<D>) -> Law {
        let fl = e.flags;
        let (np, tp, tw) = (e.normal, e.tangential, e.tangential_wall);
        Law {
            kn: np.kn,
            kt: tp.kt,
            gamma_n: np.gamma_n,
            gamma_t: tp.gamma_t,
            mu: if fl.friction { tp.mu } else { 0.0 },
            kt_wall: tw.kt,
            gamma_t_wall: tw.gamma_t,
            mu_wall: if fl.wall_friction { tw.mu } else { 0.0 },
            rolling: e.granular.filter(|_| fl.rolling).map(|g| g.pair.roll),
            twisting: e.granular.filter(|_| fl.twisting).map(|g| g.pair.twist),
        }
    }

    /// Whether the law is written as `pair_style granular` (rolling or twisting on).
    pub fn granular(&self) -> bool {
        self.rolling.is_some() || self.twisting.is_some()
    }

    /// The `pair granular` sub-models of one contact type: `hooke k_n γ_n damping
    /// mass_velocity tangential linear_history k_t x_γt μ [rolling sds …] [twisting …]`, with
    /// x_γt = γ_t/γ_n (the engine computes the same quotient).
    fn granular_args(&self, kt: f64, gamma_t: f64, mu: f64) -> String {
        let xgt = if self.gamma_n > 0.0 {
            gamma_t / self.gamma_n
        } else {
            0.0
        };
        let mut a = format!(
            "hooke {} {} damping mass_velocity tangential linear_history {} {} {}",
            self.kn, self.gamma_n, kt, xgt, mu
        );
        if let Some(r) = self.rolling {
            let _ = write!(a, " rolling sds {} {} {}", r.k, r.gamma, r.mu);
        }
        match self.twisting {
            Some(TwistParams::Marshall) => a.push_str(" twisting marshall"),
            Some(TwistParams::Sds { k, gamma, mu }) => {
                let _ = write!(a, " twisting sds {k} {gamma} {mu}");
            }
            None => {}
        }
        a
    }

    /// The `pair_style` and `pair_coeff` lines of this law (every deck writes them through
    /// here): `gran/hooke/history kn kt γn γt μ 1` + `pair_coeff * *`, or, with rolling or
    /// twisting resistance, `pair_style granular` + `pair_coeff * * hooke …`.
    pub fn pair_lines(&self) -> String {
        if self.granular() {
            format!(
                "pair_style granular\npair_coeff * * {}",
                self.granular_args(self.kt, self.gamma_t, self.mu)
            )
        } else {
            format!(
                "pair_style gran/hooke/history {}\npair_coeff * *",
                self.pair_args()
            )
        }
    }

    /// One wall fix of this law: `fix {id} all wall/gran hooke/history … {wall}` or `fix {id}
    /// all wall/gran granular … {wall}` (`wall` = `zcylinder R`, `zplane 0.0 NULL`, … with any
    /// trailing keywords such as `contacts`).
    pub fn wall_fix(&self, id: &str, wall: &str) -> String {
        if self.granular() {
            format!(
                "fix {id} all wall/gran granular {} {wall}",
                self.granular_args(self.kt_wall, self.gamma_t_wall, self.mu_wall)
            )
        } else {
            format!(
                "fix {id} all wall/gran hooke/history {} {wall}",
                self.wall_args()
            )
        }
    }

    /// `kn kt γn γt μ 1` of the pair style.
    pub fn pair_args(&self) -> String {
        format!(
            "{} {} {} {} {} 1",
            self.kn, self.kt, self.gamma_n, self.gamma_t, self.mu
        )
    }

    /// `kn kt γn γt μ 1` of the wall fixes.
    pub fn wall_args(&self) -> String {
        format!(
            "{} {} {} {} {} 1",
            self.kn, self.kt_wall, self.gamma_n, self.gamma_t_wall, self.mu_wall
        )
    }
}

/// Grains of a run deck (structure of arrays, index i = LAMMPS id i + 1). In 2D `z`, `vz` and
/// the x, y components of `omega` are ignored (written as 0).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Grains {
    /// Centres \[σ\].
    pub x: Vec<f64>,
    /// Centres y \[σ\].
    pub y: Vec<f64>,
    /// Centres z \[σ\] (3D).
    pub z: Vec<f64>,
    /// Velocities [√(gσ)].
    pub vx: Vec<f64>,
    /// Velocities y.
    pub vy: Vec<f64>,
    /// Velocities z (3D).
    pub vz: Vec<f64>,
    /// Angular velocities [√(g/σ)] (zeros when rotation is off).
    pub omega: Vec<[f64; 3]>,
    /// Radii \[σ\].
    pub radius: Vec<f64>,
    /// Masses \[M\].
    pub mass: Vec<f64>,
}

impl Grains {
    /// Number of grains.
    pub fn n(&self) -> usize {
        self.x.len()
    }

    /// Appends a grain.
    #[allow(clippy::too_many_arguments)]
    pub fn push(&mut self, pos: [f64; 3], vel: [f64; 3], omega: [f64; 3], radius: f64, mass: f64) {
        self.x.push(pos[0]);
        self.y.push(pos[1]);
        self.z.push(pos[2]);
        self.vx.push(vel[0]);
        self.vy.push(vel[1]);
        self.vz.push(vel[2]);
        self.omega.push(omega);
        self.radius.push(radius);
        self.mass.push(mass);
    }
}

/// Mass of a sphere of radius `r` and density `rho`, with LAMMPS's expression
/// (`4.0*MY_PI/3.0 * r*r*r * rho`, atom_vec_sphere.cpp), so the bits agree.
pub fn sphere_mass(r: f64, rho: f64) -> f64 {
    4.0 * std::f64::consts::PI / 3.0 * r * r * r * rho
}

/// Everything a run deck needs: the state, the law and the set-up.
#[derive(Debug, Clone, PartialEq)]
pub struct RunState {
    /// The grains.
    pub grains: Grains,
    /// The contact law (absent terms zeroed).
    pub law: Law,
    /// Container (and dimension).
    pub geometry: Geometry,
    /// Gravity g along −y (2D) or −z (3D); `None` = no gravity fix.
    pub gravity: Option<f64>,
    /// Whether ω is integrated (`nve/sphere`) or not (`nve`).
    pub rotation: bool,
    /// Time step [√(σ/g)].
    pub dt: f64,
}

/// The plain run state of an engine (2D disks in a slot or 3D spheres in a cylinder).
pub fn run_state<D: WallGeometry>(e: &EngineN<D>) -> RunState {
    let mut grains = Grains::default();
    for i in 0..e.n() {
        let z = |v: &[f64]| if D::N == 3 { v[i] } else { 0.0 };
        let om = if e.flags.rotation {
            D::w3(e.omega[i])
        } else {
            [0.0; 3]
        };
        grains.push(
            [e.x[i], e.y[i], z(&e.z)],
            [e.vx[i], e.vy[i], z(&e.vz)],
            om,
            e.radius[i],
            e.mass[i],
        );
    }
    let w = e.walls;
    let geometry = if D::N == 3 {
        Geometry::Cylinder {
            diameter: w.width,
            side_walls: w.side,
            bottom: w.bottom,
        }
    } else {
        Geometry::Slot {
            width: w.width,
            side_walls: w.side,
            bottom: w.bottom,
        }
    };
    RunState {
        grains,
        law: Law::of(e),
        geometry,
        gravity: e.flags.gravity.then_some(e.g),
        rotation: e.flags.rotation,
        dt: e.dt,
    }
}

/// Writes `dir/in.deck` and its data file for an engine's current state; returns the deck path.
pub fn write_engine_deck<D: WallGeometry>(
    e: &EngineN<D>,
    dir: &Path,
    opts: &DeckOptions,
) -> Result<PathBuf> {
    let header = if D::N == 3 {
        "3D DEM scene (spheres in a cylinder) written by janssen: same law, fixes and order as the Rust engine"
    } else {
        "2D DEM scene written by janssen: same law, fixes and order as the Rust engine"
    };
    write_run_deck(&run_state(e), dir, opts, header)
}

/// Writes the deck of a run scene's initial state (explicit, CSV and generated grains) in
/// dimension `D`, running `protocol.steps` steps with the scene's skin; returns the deck path.
pub fn write_scene_deck<D: WallGeometry>(
    scene: &Scene,
    dir: &Path,
    column_decomposition: bool,
) -> Result<PathBuf> {
    let e = EngineN::<D>::from_scene(scene)?;
    let opts = DeckOptions {
        steps: scene.protocol.run_steps(),
        dump_every: scene.protocol.run_steps().max(1),
        skin: scene.integrator.skin,
        column_decomposition,
        ..Default::default()
    };
    write_engine_deck(&e, dir, &opts)
}

/// What to write into a deck besides the state.
#[derive(Debug, Clone)]
pub struct DeckOptions {
    /// Steps to run.
    pub steps: u64,
    /// Dump every this many steps (the last frame is at `steps`).
    pub dump_every: u64,
    /// Dump file name (relative to the deck's folder).
    pub dump_file: String,
    /// Data file name (relative to the deck's folder).
    pub data_file: String,
    /// Neighbour skin.
    pub skin: f64,
    /// 3D columns under MPI: cut the domain along z only (`processors 1 1 *`) and balance the
    /// cuts by particle count (`balance 1.0 shift z 20 1.0`), LAMMPS's best decomposition of a
    /// narrow column (docs/physics.md §4b). Harmless on one rank.
    pub column_decomposition: bool,
}

impl Default for DeckOptions {
    fn default() -> Self {
        DeckOptions {
            steps: 1000,
            dump_every: 1000,
            dump_file: "dump.lammpstrj".into(),
            data_file: "scene.data".into(),
            skin: 0.1,
            column_decomposition: false,
        }
    }
}

/// Shortest round-trip decimal of `x`: plain (`0.25`, as Rust `{}`) when that is short,
/// else in exponent form (`6.2e-34`): LAMMPS reads data-file lines into a 256-character
/// buffer, and `{}` writes tiny numbers with all their leading zeros.
pub fn rt(x: f64) -> String {
    let s = format!("{x}");
    if s.len() <= 24 {
        s
    } else {
        format!("{x:e}")
    }
}

/// The data file text: box, `Atoms # sphere` (id type diameter density x y z) and
/// `Velocities` (id vx vy vz ωx ωy ωz). Density is a placeholder (masses are set in the deck).
pub fn data_text(s: &RunState) -> String {
    let g = &s.grains;
    let n = g.n();
    let three = s.geometry.dimension() == 3;
    let z = |i: usize| if three { g.z[i] } else { 0.0 };
    // Box: enclose the grains and the walls; LAMMPS shrink-wraps (m) beyond it as needed.
    let (mut lo, mut hi) = ([0.0f64; 3], [1.0f64; 3]);
    match s.geometry {
        Geometry::Slot { width, .. } => hi[0] = width,
        Geometry::Cylinder { diameter, .. } => {
            let r = 0.5 * diameter + 0.5;
            (lo[0], hi[0], lo[1], hi[1]) = (-r, r, -r, r);
        }
    }
    for i in 0..n {
        for (k, c) in [g.x[i], g.y[i], z(i)].into_iter().enumerate() {
            lo[k] = lo[k].min(c - 2.0);
            hi[k] = hi[k].max(c + 2.0);
        }
    }
    let up = if three { 2 } else { 1 };
    let bottom = match s.geometry {
        Geometry::Slot { bottom, .. } | Geometry::Cylinder { bottom, .. } => bottom,
    };
    if bottom {
        lo[up] = lo[up].min(-0.5);
    }
    hi[up] += 50.0;
    if !three {
        (lo[2], hi[2]) = (-0.5, 0.5);
    }
    let mut d = String::new();
    let _ = writeln!(
        d,
        "LAMMPS data file written by janssen ({}D DEM scene)\n",
        s.geometry.dimension()
    );
    let _ = writeln!(d, "{n} atoms\n1 atom types\n");
    let _ = writeln!(
        d,
        "{} {} xlo xhi\n{} {} ylo yhi\n{} {} zlo zhi\n",
        rt(lo[0]),
        rt(hi[0]),
        rt(lo[1]),
        rt(hi[1]),
        rt(lo[2]),
        rt(hi[2])
    );
    let _ = writeln!(d, "Atoms # sphere\n");
    for i in 0..n {
        let _ = writeln!(
            d,
            "{} 1 {} 1.0 {} {} {}",
            i + 1,
            rt(2.0 * g.radius[i]),
            rt(g.x[i]),
            rt(g.y[i]),
            if three { rt(z(i)) } else { "0.0".into() }
        );
    }
    let _ = writeln!(d, "\nVelocities\n");
    for i in 0..n {
        let om = if s.rotation { g.omega[i] } else { [0.0; 3] };
        if three {
            let _ = writeln!(
                d,
                "{} {} {} {} {} {} {}",
                i + 1,
                rt(g.vx[i]),
                rt(g.vy[i]),
                rt(g.vz[i]),
                rt(om[0]),
                rt(om[1]),
                rt(om[2])
            );
        } else {
            let _ = writeln!(
                d,
                "{} {} {} 0.0 0.0 0.0 {}",
                i + 1,
                rt(g.vx[i]),
                rt(g.vy[i]),
                rt(om[2])
            );
        }
    }
    d
}

/// The deck text (`header` is its first comment line).
pub fn deck_text(s: &RunState, opts: &DeckOptions, header: &str) -> String {
    let three = s.geometry.dimension() == 3;
    let mut d = String::new();
    let _ = writeln!(d, "# {header}");
    if three {
        let _ = writeln!(
            d,
            "units lj\ndimension 3\nboundary m m m\natom_style sphere\ncomm_modify vel yes"
        );
        if opts.column_decomposition {
            let _ = writeln!(d, "processors 1 1 *");
        }
    } else {
        let _ = writeln!(
            d,
            "units lj\ndimension 2\nboundary m m p\natom_style sphere\ncomm_modify vel yes"
        );
    }
    let _ = writeln!(d, "read_data {}", opts.data_file);
    for (i, m) in s.grains.mass.iter().enumerate() {
        let _ = writeln!(d, "set atom {} mass {}", i + 1, rt(*m));
    }
    let _ = writeln!(
        d,
        "neighbor {} bin\nneigh_modify delay 0 every 1 check yes",
        opts.skin
    );
    let _ = writeln!(d, "{}", s.law.pair_lines());
    if three && opts.column_decomposition {
        // after the pair style, so that the balancer knows the ghost cutoff
        let _ = writeln!(d, "balance 1.0 shift z 20 1.0");
    }
    let _ = writeln!(d, "timestep {}", s.dt);
    match (s.rotation, three) {
        (true, false) => d.push_str("fix integ all nve/sphere disc\n"),
        (true, true) => d.push_str("fix integ all nve/sphere\n"),
        (false, _) => d.push_str("fix integ all nve\n"),
    }
    if let Some(g) = s.gravity {
        let v = if three { "0 0 -1" } else { "0 -1 0" };
        let _ = writeln!(d, "fix grav all gravity {g} vector {v}");
    }
    let wall = |d: &mut String, id: &str, style: &str| {
        let _ = writeln!(d, "{}", s.law.wall_fix(id, style));
    };
    match s.geometry {
        Geometry::Slot {
            width,
            side_walls,
            bottom,
        } => {
            if side_walls {
                wall(&mut d, "sides", &format!("xplane 0.0 {width}"));
            }
            if bottom {
                wall(&mut d, "floor", "yplane 0.0 NULL");
            }
            let _ = writeln!(d, "fix twod all enforce2d");
        }
        Geometry::Cylinder {
            diameter,
            side_walls,
            bottom,
        } => {
            if side_walls {
                wall(&mut d, "side", &format!("zcylinder {}", 0.5 * diameter));
            }
            if bottom {
                wall(&mut d, "floor", "zplane 0.0 NULL");
            }
        }
    }
    let _ = writeln!(d, "thermo {}\nthermo_modify lost error", opts.steps.max(1));
    let cols = if three {
        "id x y z vx vy vz omegax omegay omegaz"
    } else {
        "id x y vx vy omegaz"
    };
    let _ = writeln!(
        d,
        "dump out all custom {} {} {cols}\ndump_modify out sort id format float %.17g",
        opts.dump_every.max(1),
        opts.dump_file
    );
    let _ = writeln!(d, "run {}", opts.steps);
    d
}

/// Writes `dir/in.deck` and the data file; returns the deck path.
pub fn write_run_deck(
    s: &RunState,
    dir: &Path,
    opts: &DeckOptions,
    header: &str,
) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    crate::io::write_atomic(dir.join(&opts.data_file), data_text(s).as_bytes())?;
    let path = dir.join("in.deck");
    crate::io::write_atomic(&path, deck_text(s, opts, header).as_bytes())?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_spheres() -> RunState {
        let mut g = Grains::default();
        g.push([0.0, 0.0, 5.0], [0.5, 0.0, 0.0], [0.0, 1.0, 0.0], 0.5, 1.0);
        g.push([1.0, 0.1, 5.0], [-0.5, 0.0, 0.0], [0.0; 3], 0.5, 1.0);
        RunState {
            grains: g,
            law: Law::silbert(0.2),
            geometry: Geometry::Cylinder {
                diameter: 4.0,
                side_walls: true,
                bottom: true,
            },
            gravity: Some(1.0),
            rotation: true,
            dt: 1e-4,
        }
    }

    #[test]
    fn cylinder_deck_has_the_3d_fixes_in_engine_order() {
        let s = two_spheres();
        let t = deck_text(&s, &DeckOptions::default(), "test");
        let pos = |k: &str| t.find(k).unwrap_or_else(|| panic!("no {k} in\n{t}"));
        assert!(pos("fix integ all nve/sphere\n") < pos("fix grav all gravity 1 vector 0 0 -1"));
        assert!(pos("fix grav") < pos("zcylinder 2\n"));
        assert!(pos("zcylinder 2") < pos("zplane 0.0 NULL"));
        assert!(t.contains("gran/hooke/history 200000 57142.857142857145 50 25 0.2 1"));
        assert!(t.contains("id x y z vx vy vz omegax omegay omegaz"));
        assert!(!t.contains("enforce2d") && !t.contains("processors"));
        let d = data_text(&s);
        assert!(d.contains("1 1 1 1.0 0 0 5\n"), "{d}");
        assert!(d.contains("1 0.5 0 0 0 1 0\n"), "{d}");
        let opts = DeckOptions {
            column_decomposition: true,
            ..Default::default()
        };
        let t = deck_text(&s, &opts, "test");
        assert!(t.find("processors 1 1 *").unwrap() < t.find("read_data").unwrap());
        assert!(t.contains("balance 1.0 shift z 20 1.0"));
    }

    #[test]
    fn data_lines_stay_short_and_round_trip() {
        for x in [
            0.25,
            -1.0217854179078716,
            6.212554820292564e-34,
            -3.0765002646440237e-12,
            1e300,
        ] {
            let s = rt(x);
            assert!(s.len() <= 24, "{s}");
            assert_eq!(s.parse::<f64>().unwrap(), x);
        }
        assert_eq!(rt(0.5), "0.5");
        let mut s = two_spheres();
        s.grains.omega[0] = [-6.2e-34, 4.1e-36, -9.1e-14];
        assert!(data_text(&s).lines().all(|l| l.len() < 200));
    }

    #[test]
    fn sphere_mass_of_unit_diameter_at_density_six_over_pi_is_one() {
        let m = sphere_mass(0.5, 6.0 / std::f64::consts::PI);
        assert!((m - 1.0).abs() < 1e-15, "{m}");
    }
}
