//! A DEM scene: plain data loaded from TOML (`deny_unknown_fields`), with `--set section.key=value`
//! overrides and one `validate()` that names the offending key. Reduced units: σ = M = g = 1.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A whole scene file.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// 2 (disks in a slot, the default) or 3 (spheres in a cylinder).
    #[serde(default)]
    pub dimension: Dimension,
    /// Name written into outputs.
    #[serde(default = "default_name")]
    pub name: String,
    /// Seed of every random choice (generator, insertion positions).
    #[serde(default)]
    pub seed: u64,
    /// The box.
    #[serde(default)]
    pub container: Container,
    /// Contact-law parameters.
    #[serde(default)]
    pub material: Material,
    /// Which terms the engine assembles.
    #[serde(default)]
    pub effects: Effects,
    /// Time step and neighbour-list skin.
    #[serde(default)]
    pub integrator: Integrator,
    /// Explicit disks.
    #[serde(default)]
    pub particles: Vec<Particle>,
    /// Disks read from a `final.csv` of an earlier run (path relative to the working folder),
    /// added after `[[particles]]` and before the generator.
    #[serde(default)]
    pub particles_csv: Option<String>,
    /// Optional generated packing (added after the explicit disks).
    #[serde(default)]
    pub generator: Option<Generator>,
    /// What to do.
    #[serde(default)]
    pub protocol: Protocol,
    /// Optional outputs.
    #[serde(default)]
    pub output: Output,
    /// Blow-up detection.
    #[serde(default)]
    pub safety: Safety,
}

fn default_name() -> String {
    "scene".into()
}

/// The dimension of a scene: `dimension = 2` or `3` in the file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(try_from = "u8", into = "u8")]
pub enum Dimension {
    /// Disks in a 2D slot.
    #[default]
    Two,
    /// Spheres in a 3D cylinder.
    Three,
}

impl TryFrom<u8> for Dimension {
    type Error = String;
    fn try_from(v: u8) -> std::result::Result<Self, String> {
        match v {
            2 => Ok(Dimension::Two),
            3 => Ok(Dimension::Three),
            _ => Err(format!("dimension = {v}: allowed values are 2 and 3")),
        }
    }
}

impl From<Dimension> for u8 {
    fn from(d: Dimension) -> u8 {
        match d {
            Dimension::Two => 2,
            Dimension::Three => 3,
        }
    }
}

impl Dimension {
    /// 2 or 3.
    pub fn n(self) -> usize {
        u8::from(self) as usize
    }
}

/// The shape of the container.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContainerKind {
    /// 2D slot: side walls at x = 0 and x = width, floor at y = 0.
    #[default]
    Slot,
    /// 3D cylinder of `diameter` around the z axis (x = y = 0), floor at z = 0.
    Cylinder,
}

/// The container: a 2D slot (side walls at x = 0 and x = width, floor at y = 0) or a 3D
/// cylinder (LAMMPS `zcylinder diameter/2` and `zplane 0 NULL`).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Container {
    /// `slot` (2D, default) or `cylinder` (3D).
    pub kind: ContainerKind,
    /// Slot: distance between the side walls \[σ\].
    pub width: f64,
    /// Cylinder: inner diameter \[σ\].
    pub diameter: f64,
    /// Whether the floor (up = 0) exists.
    pub bottom: bool,
    /// Whether the side walls (slot) or the cylinder wall exist.
    pub side_walls: bool,
    /// Grains above this height \[σ\] count as escaped (a blow-up).
    pub escape_height: f64,
}

impl Default for Container {
    fn default() -> Self {
        Container {
            kind: ContainerKind::Slot,
            width: 10.0,
            diameter: 6.0,
            bottom: true,
            side_walls: true,
            escape_height: 1.0e4,
        }
    }
}

impl Container {
    /// The lateral size: slot width or cylinder diameter \[σ\].
    pub fn size(&self) -> f64 {
        match self.kind {
            ContainerKind::Slot => self.width,
            ContainerKind::Cylinder => self.diameter,
        }
    }

    /// Name of the size key (`container.width` or `container.diameter`).
    pub fn size_key(&self) -> &'static str {
        match self.kind {
            ContainerKind::Slot => "container.width",
            ContainerKind::Cylinder => "container.diameter",
        }
    }
}

/// Material: `pair_style gran/hooke/history kn kt gamma_n gamma_t mu 1`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Material {
    /// Normal stiffness k_n [Mg/σ].
    pub kn: f64,
    /// Tangential stiffness k_t [Mg/σ]; default 2/7 k_n.
    pub kt: Option<f64>,
    /// Normal damping γ_n [√(g/σ)].
    pub gamma_n: f64,
    /// Tangential damping γ_t [√(g/σ)]; default γ_n/2.
    pub gamma_t: Option<f64>,
    /// Disk–disk friction coefficient.
    pub mu: f64,
    /// Disk–wall friction coefficient; default μ.
    pub mu_wall: Option<f64>,
    /// Density [M/σ²] in 2D (areal), [M/σ³] in 3D; default 4/π in 2D and 6/π in 3D (a grain
    /// of diameter 1 has mass 1).
    pub density: f64,
}

impl Default for Material {
    fn default() -> Self {
        Material {
            kn: 2.0e5,
            kt: None,
            gamma_n: 50.0,
            gamma_t: None,
            mu: 0.2,
            mu_wall: None,
            density: 4.0 / std::f64::consts::PI,
        }
    }
}

impl Material {
    /// k_t with its default.
    pub fn kt(&self) -> f64 {
        self.kt.unwrap_or(self.kn * 2.0 / 7.0)
    }
    /// γ_t with its default.
    pub fn gamma_t(&self) -> f64 {
        self.gamma_t.unwrap_or(0.5 * self.gamma_n)
    }
    /// μ_wall with its default.
    pub fn mu_wall(&self) -> f64 {
        self.mu_wall.unwrap_or(self.mu)
    }
    /// Mass of a disk of diameter `d`.
    pub fn mass(&self, d: f64) -> f64 {
        let r = 0.5 * d;
        std::f64::consts::PI * r * r * self.density
    }

    /// Mass of a grain of diameter `d` in `dim` dimensions (as the engine computes it).
    pub fn grain_mass(&self, d: f64, dim: Dimension) -> f64 {
        use crate::dem::dim::{Dim, Three, Two};
        match dim {
            Dimension::Two => Two::mass(d, self.density),
            Dimension::Three => Three::mass(d, self.density),
        }
    }
}

/// Which terms exist.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Effects {
    /// Gravity g = 1 along −y.
    pub gravity: bool,
    /// Disk–disk friction (shear history, tangential force).
    pub friction: bool,
    /// Disk–wall friction.
    pub wall_friction: bool,
    /// Angular velocity and torques.
    pub rotation: bool,
    /// Velocity damping γ_n, γ_t (off: elastic contacts).
    pub damping: bool,
}

impl Default for Effects {
    fn default() -> Self {
        Effects {
            gravity: true,
            friction: true,
            wall_friction: true,
            rotation: true,
            damping: true,
        }
    }
}

/// Time integration.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Integrator {
    /// Time step [√(σ/g)].
    pub dt: f64,
    /// Verlet-list skin \[σ\]; the list is rebuilt when a disk moved more than skin/2.
    pub skin: f64,
    /// Largest allowed dt as a fraction of the collision time t_c.
    pub max_dt_fraction: f64,
}

impl Default for Integrator {
    fn default() -> Self {
        Integrator {
            dt: 1.0e-4,
            skin: 0.1,
            max_dt_fraction: 0.1,
        }
    }
}

/// One explicit grain (2D: x, y, vx, vy, omega; 3D: all components).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Particle {
    /// Centre x \[σ\].
    pub x: f64,
    /// Centre y \[σ\].
    pub y: f64,
    /// Centre z \[σ\] (3D).
    #[serde(default)]
    pub z: f64,
    /// Diameter \[σ\].
    #[serde(default = "one")]
    pub diameter: f64,
    /// Velocity x [√(gσ)].
    #[serde(default)]
    pub vx: f64,
    /// Velocity y [√(gσ)].
    #[serde(default)]
    pub vy: f64,
    /// Velocity z [√(gσ)] (3D).
    #[serde(default)]
    pub vz: f64,
    /// Angular velocity about x [√(g/σ)] (3D).
    #[serde(default)]
    pub omega_x: f64,
    /// Angular velocity about y [√(g/σ)] (3D).
    #[serde(default)]
    pub omega_y: f64,
    /// Angular velocity about z [√(g/σ)] (`omega` in 2D scenes).
    #[serde(default, alias = "omega")]
    pub omega_z: f64,
}

fn one() -> f64 {
    1.0
}

/// How a packing is generated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GeneratorKind {
    /// Regular lattice.
    Lattice,
    /// Non-overlapping random positions.
    Random,
}

/// What a simulation does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ProtocolKind {
    /// A fixed number of steps.
    #[default]
    Run,
    /// Damped dynamics to equilibrium.
    Relax,
    /// FIRE minimisation (frictionless).
    Fire,
    /// Sequential deposition.
    Deposit,
    /// Relax, add one grain, relax (the wedge test).
    #[serde(alias = "add-one")]
    AddOne,
}

impl ProtocolKind {
    /// The name in scene files.
    pub fn name(self) -> &'static str {
        match self {
            ProtocolKind::Run => "run",
            ProtocolKind::Relax => "relax",
            ProtocolKind::Fire => "fire",
            ProtocolKind::Deposit => "deposit",
            ProtocolKind::AddOne => "add_one",
        }
    }
}

impl std::fmt::Display for ProtocolKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Where a deposited grain is inserted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InsertRule {
    /// 2D: x uniform in [R, W − R]; 3D: centre uniform in the disc of radius D/2 − R.
    #[default]
    Uniform,
    /// On the axis (2D: x = W/2; 3D: x = y = 0).
    Center,
}

/// Generated initial packing.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Generator {
    /// `lattice` (hexagonal rows; 3D: stacked square layers, alternate layers shifted) or
    /// `random` (non-overlapping random positions).
    pub kind: GeneratorKind,
    /// Number of disks.
    pub n: usize,
    /// Mean diameter \[σ\].
    #[serde(default = "one")]
    pub diameter: f64,
    /// Diameters uniform in diameter·[1 − p, 1 + p].
    #[serde(default)]
    pub polydispersity: f64,
    /// Lowest y of the region \[σ\] (default: 0).
    #[serde(default)]
    pub y_min: f64,
    /// Height of the region for "random" \[σ\] (default: enough for packing fraction 0.3).
    #[serde(default)]
    pub height: Option<f64>,
    /// Extra spacing between lattice sites \[σ\].
    #[serde(default = "default_gap")]
    pub gap: f64,
}

fn default_gap() -> f64 {
    0.05
}

/// What the simulation does.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Protocol {
    /// `run`, `relax`, `fire`, `deposit` or `add_one`.
    pub kind: ProtocolKind,
    /// run: number of steps.
    pub steps: u64,
    /// relax/deposit/add-one: kinetic energy per disk threshold \[Mgσ\].
    pub ke_per_disk: f64,
    /// relax/deposit/add-one: max |net force| on a disk threshold \[Mg\] (0 = not checked).
    pub max_force: f64,
    /// Check the thresholds every this many steps.
    pub check_every: u64,
    /// Give up a relaxation after this many steps (error).
    pub max_steps: u64,
    /// Use FIRE instead of damped dynamics in relax / add-one (frictionless scenes only).
    pub fire: bool,
    /// deposit: number of disks to insert.
    pub n_insert: usize,
    /// deposit: gap between the pile top and the bottom of the new disk \[σ\].
    pub drop_height: f64,
    /// deposit: diameter of inserted disks \[σ\].
    pub insert_diameter: f64,
    /// deposit: diameters uniform in insert_diameter·[1 − p, 1 + p].
    pub insert_polydispersity: f64,
    /// deposit: initial downward speed of an inserted disk [√(gσ)].
    pub insert_speed: f64,
    /// deposit: where a grain is inserted (`uniform` or `center`).
    pub insert_rule: InsertRule,
    /// deposit: stop at the first settled record whose pile top (max centre height + R)
    /// reaches this fill height \[σ\] (0 = insert all `n_insert` grains).
    pub target_height: f64,
    /// add-one: the disk to add (x, y, diameter) — y is ignored when `add_on_top`.
    pub add_x: f64,
    /// add-one: y of the added disk \[σ\].
    pub add_y: f64,

    /// add-one: diameter of the added disk \[σ\].
    pub add_diameter: f64,
    /// add-one: drop it just above the pile top at add_x instead of at add_y.
    pub add_on_top: bool,
    /// relax/deposit/add-one: what "mechanical equilibrium" means (`backbone_balance`, the
    /// default, `force_balance`, `translational_ke` or `mean_ke`, the rule of runs made before
    /// 2026-12-18).
    pub equilibrium: Equilibrium,
    /// force_balance: every grain's |net force| below force_tol · m g and |net torque| below
    /// force_tol · m g R (filled with the default when the rule is `force_balance`; absent
    /// otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub force_tol: Option<f64>,
    /// deposit: grains inserted together before each relaxation (1 = one grain at a time).
    pub chunk: usize,
}

/// The equilibrium rule of a relaxation (see docs/equilibrium.md for how the default was
/// chosen).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Equilibrium {
    /// Every grain in force and torque balance against its own weight:
    /// max_i |F_i|/(m_i g) < force_tol and max_i |T_i|/(m_i g R_i) < force_tol, with F_i, T_i
    /// the total force and torque (contacts, walls, gravity). A grain spinning freely about a
    /// contact normal, which exerts no force, is in equilibrium; a falling or bouncing one
    /// is not.
    ForceBalance,
    /// The load-bearing grains in force and torque balance: every grain touches something,
    /// and every grain with at least as many contacts as the dimension (walls included) has
    /// |F|/(m g) and |T|/(m g R) below force_tol. Rattlers (fewer contacts: a grain rocking
    /// or rolling without slip on one or two others, which this law never damps) are left
    /// out, as jamming studies leave them out of force balance. The default.
    #[default]
    BackboneBalance,
    /// Translational kinetic energy per grain below `ke_per_disk` (LAMMPS `compute ke`).
    TranslationalKe,
    /// Kinetic energy per grain, translational + rotational, below `ke_per_disk`: the rule of
    /// every run made before 2026-12-18. A grain spinning without slip is never damped by
    /// this law, so the rule can be out of reach.
    MeanKe,
}

impl Equilibrium {
    /// Whether the rule is a force balance (threshold `force_tol`, not `ke_per_disk`).
    pub fn uses_force_tol(self) -> bool {
        matches!(
            self,
            Equilibrium::ForceBalance | Equilibrium::BackboneBalance
        )
    }

    /// The name in scene files.
    pub fn name(self) -> &'static str {
        match self {
            Equilibrium::ForceBalance => "force_balance",
            Equilibrium::BackboneBalance => "backbone_balance",
            Equilibrium::TranslationalKe => "translational_ke",
            Equilibrium::MeanKe => "mean_ke",
        }
    }
}

impl std::fmt::Display for Equilibrium {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl Default for Protocol {
    fn default() -> Self {
        Protocol {
            kind: ProtocolKind::Run,
            steps: 1000,
            ke_per_disk: 1.0e-8,
            max_force: 0.0,
            check_every: 1000,
            max_steps: 100_000,
            fire: false,
            n_insert: 10,
            drop_height: 0.5,
            insert_diameter: 1.0,
            insert_polydispersity: 0.0,
            insert_speed: 0.0,
            insert_rule: InsertRule::Uniform,
            target_height: 0.0,
            add_x: 0.0,
            add_y: 0.0,
            add_diameter: 1.0,
            add_on_top: true,
            equilibrium: Equilibrium::default(),
            force_tol: None,
            chunk: 1,
        }
    }
}

/// Default `protocol.force_tol` (see docs/equilibrium.md).
pub const DEFAULT_FORCE_TOL: f64 = 3e-2;

/// Optional outputs.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Output {
    /// Write a LAMMPS-dump trajectory every this many steps (0 = none).
    pub dump_every: u64,
    /// Write contacts.csv.
    pub contacts: bool,
    /// Write snapshot.svg.
    pub snapshot: bool,
    /// deposit: fill heights H \[σ\] at which `wall_contacts_h{H}.csv` is written (every
    /// grain–side-wall contact at the first settled record with pile top ≥ H).
    pub wall_contacts_at: Vec<f64>,
    /// deposit: fill heights H \[σ\] at which `contacts_h{H}.csv` (every grain–grain contact)
    /// is written.
    pub contacts_at: Vec<f64>,
    /// deposit: write `anatomy.csv`, where each relaxation's steps go (fall, bounces, tail,
    /// when each candidate equilibrium rule is met) and who holds the energy left at its end;
    /// the trajectory is unchanged.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub anatomy: bool,
}

impl Default for Output {
    fn default() -> Self {
        Output {
            dump_every: 0,
            contacts: true,
            snapshot: true,
            wall_contacts_at: vec![],
            contacts_at: vec![],
            anatomy: false,
        }
    }
}

/// Blow-up detection.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Safety {
    /// Stop when the kinetic energy per disk exceeds this \[Mgσ\].
    pub max_ke_per_disk: f64,
    /// Check for NaN, runaway energy and escaped disks every this many steps.
    pub check_every: u64,
}

impl Default for Safety {
    fn default() -> Self {
        Safety {
            max_ke_per_disk: 1.0e3,
            check_every: 1000,
        }
    }
}

impl Default for Scene {
    fn default() -> Self {
        Scene {
            dimension: Dimension::Two,
            name: default_name(),
            seed: 0,
            container: Container::default(),
            material: Material::default(),
            effects: Effects::default(),
            integrator: Integrator::default(),
            particles: vec![],
            particles_csv: None,
            generator: None,
            protocol: Protocol::default(),
            output: Output::default(),
            safety: Safety::default(),
        }
    }
}

impl Scene {
    /// An input error unless the scene has `n` dimensions (an engine of the other dimension
    /// was asked to run it).
    pub fn check_dimension(&self, n: usize) -> Result<()> {
        if self.dimension.n() == n {
            Ok(())
        } else {
            Err(Error::input(
                "dimension",
                format!("a {}D scene given to the {n}D engine", self.dimension.n()),
                "run it with the engine of its dimension (janssen simulate picks it from `dimension`)",
            ))
        }
    }

    /// Loads `path`, applies `--set` overrides (`section.key=value`, value in TOML syntax), validates.
    pub fn load(path: impl AsRef<Path>, sets: &[String]) -> Result<Scene> {
        let path = path.as_ref();
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| {
            Error::input(
                &origin,
                format!("cannot read scene: {e}"),
                "give the path of a scene TOML file, e.g. models/scenes/pile.toml",
            )
        })?;
        Scene::parse(&text, &origin, sets)
    }

    /// Parses scene text (named `origin`), applies overrides, validates.
    pub fn parse(text: &str, origin: &str, sets: &[String]) -> Result<Scene> {
        // Parse first as a typed scene so errors carry file:line:col.
        let mut scene: Scene = crate::io::parse_toml(text, origin)?;
        if scene.dimension == Dimension::Three {
            // the density default depends on the dimension: 6/π gives unit spheres mass 1
            let given = text
                .parse::<toml::Table>()
                .ok()
                .and_then(|t| t.get("material")?.get("density").cloned())
                .is_some();
            if !given {
                scene.material.density = 6.0 / std::f64::consts::PI;
            }
        }
        if sets.is_empty() {
            scene.resolve_defaults();
            scene.validate(origin, &[])?;
            return Ok(scene);
        }
        let mut value: toml::Value = toml::Value::try_from(&scene)
            .map_err(|e| Error::runtime(format!("scene serialisation: {e}")))?;
        let mut keys = Vec::new();
        for s in sets {
            let key = apply_set(&mut value, s)?;
            keys.push(key);
        }
        let mut scene: Scene = value.try_into().map_err(|e: toml::de::Error| {
            Error::input(
                format!("--set {}", keys.join(",")),
                e.message().trim().to_string(),
                "check the key and value type (numbers, true/false, \"strings\")",
            )
        })?;
        scene.resolve_defaults();
        scene.validate(origin, &keys)?;
        Ok(scene)
    }

    /// Writes defaults that depend on other keys into the scene, so that the resolved scene
    /// (`scene.toml` of a run) states them: `protocol.force_tol` under `force_balance`,
    /// absent under the energy rules.
    pub fn resolve_defaults(&mut self) {
        let p = &mut self.protocol;
        p.force_tol = match p.equilibrium {
            Equilibrium::ForceBalance | Equilibrium::BackboneBalance => {
                Some(p.force_tol.unwrap_or(DEFAULT_FORCE_TOL))
            }
            _ => None,
        };
    }

    /// Checks every value; the error location is `--set key` when the key was overridden.
    pub fn validate(&self, origin: &str, overridden: &[String]) -> Result<()> {
        let loc = |key: &str| {
            if overridden.iter().any(|k| k == key) {
                format!("--set {key}")
            } else {
                format!("{origin}: {key}")
            }
        };
        let pos = |key: &str, v: f64, hint: &str| -> Result<()> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::input(
                    loc(key),
                    format!("{key} = {v} must be a finite number > 0"),
                    hint,
                ))
            }
        };
        let nonneg = |key: &str, v: f64, hint: &str| -> Result<()> {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(Error::input(
                    loc(key),
                    format!("{key} = {v} must be a finite number >= 0"),
                    hint,
                ))
            }
        };
        let c = &self.container;
        match (self.dimension, c.kind) {
            (Dimension::Two, ContainerKind::Slot) => pos(
                "container.width",
                c.width,
                "width of the slot in σ, e.g. 10",
            )?,
            (Dimension::Three, ContainerKind::Cylinder) => pos(
                "container.diameter",
                c.diameter,
                "inner diameter of the cylinder in σ, e.g. 6",
            )?,
            (Dimension::Two, ContainerKind::Cylinder) => {
                return Err(Error::input(
                    loc("container.kind"),
                    "a cylinder needs a 3D scene",
                    "set dimension = 3 at the top of the scene, or container.kind = \"slot\"",
                ))
            }
            (Dimension::Three, ContainerKind::Slot) => {
                return Err(Error::input(
                    loc("container.kind"),
                    "3D scenes have a cylinder, not a slot",
                    "set container.kind = \"cylinder\" and container.diameter",
                ))
            }
        }
        pos("container.escape_height", c.escape_height, "e.g. 1e4")?;
        let m = &self.material;
        pos("material.kn", m.kn, "default 2e5 Mg/σ")?;
        if self.effects.friction || self.effects.wall_friction {
            pos(
                "material.kt",
                m.kt(),
                "default 2/7 kn; must be > 0 with friction on",
            )?;
        }
        nonneg("material.gamma_n", m.gamma_n, "default 50")?;
        nonneg("material.gamma_t", m.gamma_t(), "default gamma_n/2")?;
        nonneg("material.mu", m.mu, "default 0.2")?;
        nonneg("material.mu_wall", m.mu_wall(), "default mu")?;
        pos(
            "material.density",
            m.density,
            "default 4/π (2D, areal) or 6/π (3D): unit-diameter grains of mass 1",
        )?;
        let it = &self.integrator;
        pos("integrator.dt", it.dt, "default 1e-4")?;
        nonneg("integrator.skin", it.skin, "default 0.1 σ")?;
        if !(it.max_dt_fraction > 0.0 && it.max_dt_fraction <= 0.5) {
            return Err(Error::input(
                loc("integrator.max_dt_fraction"),
                format!(
                    "max_dt_fraction = {} must be in (0, 0.5]",
                    it.max_dt_fraction
                ),
                "default 0.1 (dt ≤ t_c/10)",
            ));
        }
        for (k, p) in self.particles.iter().enumerate() {
            let key = format!("particles[{k}]");
            let all = [
                p.x, p.y, p.z, p.vx, p.vy, p.vz, p.omega_x, p.omega_y, p.omega_z,
            ];
            if !all.iter().all(|v| v.is_finite()) {
                return Err(Error::input(
                    loc(&key),
                    "non-finite coordinate or velocity",
                    "use finite numbers",
                ));
            }
            pos(
                &format!("{key}.diameter"),
                p.diameter,
                "diameter in σ, e.g. 1",
            )?;
            if self.dimension == Dimension::Two
                && [p.z, p.vz, p.omega_x, p.omega_y].iter().any(|v| *v != 0.0)
            {
                return Err(Error::input(
                    loc(&key),
                    "z, vz, omega_x and omega_y exist only in 3D scenes",
                    "set dimension = 3 (with a cylinder), or drop those keys",
                ));
            }
        }
        if let Some(g) = &self.generator {
            pos("generator.diameter", g.diameter, "mean diameter in σ")?;
            if !(0.0..0.9).contains(&g.polydispersity) {
                return Err(Error::input(
                    loc("generator.polydispersity"),
                    format!("polydispersity = {} must be in [0, 0.9)", g.polydispersity),
                    "e.g. 0.1 for diameters in [0.9, 1.1]·diameter",
                ));
            }
            nonneg("generator.gap", g.gap, "extra lattice spacing, e.g. 0.05")?;
            if g.diameter * (1.0 + g.polydispersity) >= c.size() {
                return Err(Error::input(
                    loc("generator.diameter"),
                    "generated grains do not fit in the container",
                    format!("largest diameter must be < {} = {}", c.size_key(), c.size()),
                ));
            }
        }
        let p = &self.protocol;
        nonneg("protocol.ke_per_disk", p.ke_per_disk, "e.g. 1e-8")?;
        nonneg(
            "protocol.max_force",
            p.max_force,
            "e.g. 1e-4 (0 = not checked)",
        )?;
        if p.check_every == 0 {
            return Err(Error::input(
                loc("protocol.check_every"),
                "check_every must be >= 1",
                "e.g. 1000",
            ))?;
        }
        if self.safety.check_every == 0 {
            return Err(Error::input(
                loc("safety.check_every"),
                "check_every must be >= 1",
                "e.g. 1000",
            ))?;
        }
        pos(
            "safety.max_ke_per_disk",
            self.safety.max_ke_per_disk,
            "e.g. 1e3",
        )?;
        nonneg(
            "protocol.drop_height",
            p.drop_height,
            "gap above the pile top in σ, e.g. 0.5",
        )?;
        pos("protocol.insert_diameter", p.insert_diameter, "e.g. 1")?;
        pos("protocol.add_diameter", p.add_diameter, "e.g. 1")?;
        if !(0.0..0.9).contains(&p.insert_polydispersity) {
            return Err(Error::input(
                loc("protocol.insert_polydispersity"),
                "insert_polydispersity must be in [0, 0.9)",
                "e.g. 0.1",
            ));
        }
        if p.kind == ProtocolKind::Deposit
            && p.insert_diameter * (1.0 + p.insert_polydispersity) >= c.size()
        {
            return Err(Error::input(
                loc("protocol.insert_diameter"),
                "inserted grains do not fit in the container",
                format!("must be < {} = {}", c.size_key(), c.size()),
            ));
        }
        if p.equilibrium.uses_force_tol()
            && matches!(
                p.kind,
                ProtocolKind::Relax | ProtocolKind::Deposit | ProtocolKind::AddOne
            )
        {
            let tol = p.force_tol.unwrap_or(DEFAULT_FORCE_TOL);
            if !(tol.is_finite() && tol > 0.0) {
                return Err(Error::input(
                    loc("protocol.force_tol"),
                    format!("force_tol = {tol} must be a finite number > 0"),
                    format!("a fraction of each grain's weight, e.g. {DEFAULT_FORCE_TOL}"),
                ));
            }
            if !self.effects.gravity {
                return Err(Error::input(
                    loc("protocol.equilibrium"),
                    format!("equilibrium = \"{}\" measures each grain's net force against its weight, and this scene has no gravity", p.equilibrium),
                    "use equilibrium = \"translational_ke\" or \"mean_ke\" with ke_per_disk, or turn gravity on",
                ));
            }
        }
        if p.chunk == 0 {
            return Err(Error::input(
                loc("protocol.chunk"),
                "chunk must be >= 1",
                "grains inserted together before each relaxation, e.g. 1 (one at a time) or 12",
            ));
        }
        nonneg(
            "protocol.target_height",
            p.target_height,
            "fill height in σ at which deposition stops, e.g. 16 (0 = insert n_insert grains)",
        )?;
        for (key, hs) in [
            ("output.wall_contacts_at", &self.output.wall_contacts_at),
            ("output.contacts_at", &self.output.contacts_at),
        ] {
            if let Some(h) = hs.iter().find(|h| !(h.is_finite() && **h > 0.0)) {
                return Err(Error::input(
                    loc(key),
                    format!("fill height {h} must be a finite number > 0"),
                    "give fill heights in σ, e.g. [6, 8, 10, 12, 14, 16]",
                ));
            }
        }
        if (p.kind == ProtocolKind::Fire || p.fire)
            && (self.effects.friction || self.effects.wall_friction)
        {
            return Err(Error::input(
                loc("protocol.kind"),
                "FIRE minimisation needs a frictionless scene (friction history is not an energy)",
                "set effects.friction = false and effects.wall_friction = false, or use kind = \"relax\"",
            ));
        }
        // Time step against the collision time of the lightest pair.
        let dmin = self.min_diameter();
        let tc = self.collision_time(dmin);
        if tc.is_nan() {
            return Err(Error::input(
                loc("material.gamma_n"),
                "overdamped contact: kn/m_eff − γn²/4 ≤ 0, no collision time",
                "lower gamma_n or raise kn",
            ));
        }
        let limit = it.max_dt_fraction * tc;
        if it.dt > limit {
            return Err(Error::input(
                loc("integrator.dt"),
                format!(
                    "dt = {} exceeds {} t_c = {limit:.4e} (t_c = {tc:.4e} for two disks of diameter {dmin})",
                    it.dt, it.max_dt_fraction
                ),
                format!("use dt <= {limit:.4e}"),
            ));
        }
        Ok(())
    }

    /// Smallest diameter the scene will contain.
    pub fn min_diameter(&self) -> f64 {
        let mut d = f64::INFINITY;
        for p in &self.particles {
            d = d.min(p.diameter);
        }
        if let Some(g) = &self.generator {
            d = d.min(g.diameter * (1.0 - g.polydispersity));
        }
        let p = &self.protocol;
        if p.kind == ProtocolKind::Deposit {
            d = d.min(p.insert_diameter * (1.0 - p.insert_polydispersity));
        }
        if p.kind == ProtocolKind::AddOne {
            d = d.min(p.add_diameter);
        }
        if d.is_finite() {
            d
        } else {
            1.0
        }
    }

    /// Collision time t_c = π/√(kn/m_eff − γn²/4) of two disks of diameter `d`.
    pub fn collision_time(&self, d: f64) -> f64 {
        let m = self.material.grain_mass(d, self.dimension);
        let meff = 0.5 * m;
        let g = if self.effects.damping {
            self.material.gamma_n
        } else {
            0.0
        };
        std::f64::consts::PI / (self.material.kn / meff - 0.25 * g * g).sqrt()
    }
}

/// Applies one `section.key=value` to a TOML value tree; returns the key.
fn apply_set(root: &mut toml::Value, text: &str) -> Result<String> {
    let (key, raw) = text.split_once('=').ok_or_else(|| {
        Error::input(
            "--set",
            format!("'{text}' is not section.key=value"),
            "write e.g. --set material.kn=1e5 or --set effects.friction=false",
        )
    })?;
    let key = key.trim().to_string();
    let parsed: toml::Value = {
        let doc = format!("v = {}", raw.trim());
        match doc.parse::<toml::Table>() {
            Ok(mut t) => t
                .remove("v")
                .unwrap_or(toml::Value::String(raw.trim().into())),
            Err(_) => toml::Value::String(raw.trim().to_string()),
        }
    };
    let parts: Vec<&str> = key.split('.').collect();
    let allowed_sections = [
        "name",
        "seed",
        "particles_csv",
        "container",
        "material",
        "effects",
        "integrator",
        "generator",
        "protocol",
        "output",
        "safety",
    ];
    if !allowed_sections.contains(&parts[0]) {
        return Err(Error::input(
            format!("--set {key}"),
            format!("unknown section '{}'", parts[0]),
            format!("allowed: {}", allowed_sections.join(", ")),
        ));
    }
    let mut cur = root;
    for (k, part) in parts.iter().enumerate() {
        let table = cur.as_table_mut().ok_or_else(|| {
            Error::input(
                format!("--set {key}"),
                format!("'{part}' is not inside a table"),
                "write section.key=value",
            )
        })?;
        if k + 1 == parts.len() {
            // Integers given for float keys are fine: toml's deserializer accepts them.
            table.insert(part.to_string(), parsed.clone());
            break;
        }
        cur = table
            .entry(part.to_string())
            .or_insert_with(|| toml::Value::Table(Default::default()));
    }
    Ok(key)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_and_overrides() {
        let s = Scene::parse("name = \"t\"\n", "t.toml", &["material.kn=1e5".into()]).unwrap();
        assert_eq!(s.material.kn, 1e5);
        assert_eq!(s.material.kt(), 1e5 * 2.0 / 7.0);
        assert!((s.material.mass(1.0) - 1.0).abs() < 1e-15);
        let e = Scene::parse("", "t.toml", &["integrator.dt=1e-2".into()]).unwrap_err();
        assert!(e.to_string().contains("--set integrator.dt"), "{e}");
        assert!(e.to_string().contains("use dt <="), "{e}");
        let e = Scene::parse("[material]\nkn = 1\nzz = 2\n", "t.toml", &[]).unwrap_err();
        assert!(e.to_string().starts_with("t.toml:3"), "{e}");
        let e = Scene::parse("", "t.toml", &["material.zz=1".into()]).unwrap_err();
        assert!(e.to_string().contains("zz"), "{e}");
        let e = Scene::parse("", "t.toml", &["protocol.kind=\"dance\"".into()]).unwrap_err();
        assert!(e.to_string().contains("expected one of `run`"), "{e}");
        assert_eq!(e.exit_code(), 2);
        let e = Scene::parse("[generator]\nkind = \"grid\"\nn = 3\n", "t.toml", &[]).unwrap_err();
        assert!(
            e.to_string().contains("`lattice`") && e.to_string().contains("`random`"),
            "{e}"
        );
    }

    #[test]
    fn three_d_scenes_have_a_cylinder_and_unit_spheres() {
        let s = Scene::parse(
            "dimension = 3\n[container]\nkind = \"cylinder\"\ndiameter = 5.0\n[[particles]]\nx = 0.1\ny = 0.2\nz = 3.0\nomega_x = 1.0\n",
            "t.toml",
            &[],
        )
        .unwrap();
        assert_eq!(s.dimension, Dimension::Three);
        assert_eq!(s.container.size(), 5.0);
        assert!((s.material.grain_mass(1.0, s.dimension) - 1.0).abs() < 1e-15);
        // a slot in 3D, a cylinder in 2D, 3D keys in a 2D scene and dimension 4 are refused
        for bad in [
            "dimension = 3\n",
            "[container]\nkind = \"cylinder\"\n",
            "[[particles]]\nx = 1.0\ny = 1.0\nz = 2.0\n",
            "dimension = 4\n",
        ] {
            let e = Scene::parse(bad, "t.toml", &[]).unwrap_err();
            assert_eq!(e.exit_code(), 2, "{bad}: {e}");
        }
    }
}
