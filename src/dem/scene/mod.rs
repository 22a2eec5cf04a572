//! A DEM scene: plain data loaded from TOML (`deny_unknown_fields`), with `--set section.key=value`
//! overrides and one `validate()` that names the offending key. Reduced units: σ = M = g = 1.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

mod protocol;
pub use protocol::*;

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
    /// Rolling stiffness k_r [Mg/σ] (`effects.rolling`); default k_t.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kr: Option<f64>,
    /// Rolling damping γ_r [M√(g/σ)], a force per rolling speed (not scaled by the mass);
    /// default γ_t/2, the tangential dashpot m_eff γ_t of two unit-mass grains.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gamma_r: Option<f64>,
    /// Rolling friction coefficient μ_r: the rolling force is at most μ_r |F_n| (torque
    /// R_eff μ_r |F_n|). Required with `effects.rolling`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mu_r: Option<f64>,
    /// Twisting model (`effects.twisting`): `marshall` (default; from k_t, γ_t, μ and the
    /// contact radius) or `sds` (k_tw, gamma_tw, mu_tw).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub twist_model: Option<TwistModel>,
    /// `sds` twisting stiffness \[Mgσ\].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub k_tw: Option<f64>,
    /// `sds` twisting damping [Mσ²√(g/σ)].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gamma_tw: Option<f64>,
    /// `sds` twisting friction coefficient \[σ\] (torque at most μ_tw |F_n|).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mu_tw: Option<f64>,
}

/// The twisting sub-model of LAMMPS `pair granular`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TwistModel {
    /// `twisting marshall` (Marshall 2009): k = k_t a²/2, γ = γ_t m_eff a²/2, μ = 2/3 a μ.
    #[default]
    Marshall,
    /// `twisting sds k_tw γ_tw μ_tw`.
    Sds,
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
            kr: None,
            gamma_r: None,
            mu_r: None,
            twist_model: None,
            k_tw: None,
            gamma_tw: None,
            mu_tw: None,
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
    /// k_r with its default (k_t).
    pub fn kr(&self) -> f64 {
        self.kr.unwrap_or(self.kt())
    }
    /// γ_r with its default (γ_t/2).
    pub fn gamma_r(&self) -> f64 {
        self.gamma_r.unwrap_or(0.5 * self.gamma_t())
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
    /// Rolling resistance (LAMMPS `pair granular … rolling sds k_r γ_r μ_r`, grains and
    /// walls; 3D). Off by default: the paper's law has none. Switches the whole contact law to
    /// LAMMPS's `pair_style granular` form (see [`crate::dem::granular`]).
    #[serde(skip_serializing_if = "is_false")]
    pub rolling: bool,
    /// Twisting resistance (`twisting marshall`, or `sds` with `material.twist_model`; 3D).
    /// Off by default; switches the law as `rolling` does.
    #[serde(skip_serializing_if = "is_false")]
    pub twisting: bool,
}

fn is_false(b: &bool) -> bool {
    !*b
}

impl Effects {
    /// Whether the contact law is LAMMPS's `pair_style granular` (rolling or twisting asked).
    pub fn granular(&self) -> bool {
        self.rolling || self.twisting
    }
}

impl Default for Effects {
    fn default() -> Self {
        Effects {
            gravity: true,
            friction: true,
            wall_friction: true,
            rotation: true,
            damping: true,
            rolling: false,
            twisting: false,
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
    /// deposit: append the side-wall contacts of every record, binned by depth, to
    /// `fw_bins.csv`, and sum the settled ones into `fw_stream.csv` at the end (⟨F_w⟩ by
    /// depth over all insertions and fill heights).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub wall_stream: bool,
    /// deposit: append every side-wall contact of the grains whose index is a multiple of
    /// this to `wall_track.csv` after every relaxation (0 = none): a grain's wall force as
    /// it is buried.
    #[serde(skip_serializing_if = "is_zero")]
    pub wall_track_every: usize,
}

fn is_zero(v: &usize) -> bool {
    *v == 0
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
            wall_stream: false,
            wall_track_every: 0,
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
        let mut scene = Scene::parse(&text, &origin, sets)?;
        scene.resolve_particles_csv(path);
        Ok(scene)
    }

    /// Reads back a run folder's `scene.toml` (the resolved scene, whose `[protocol]` holds
    /// every key of every kind, see [`Protocol`]).
    pub fn parse_resolved(text: &str, origin: &str) -> Result<Scene> {
        let mut t: toml::Table = crate::io::parse_toml(text, origin)?;
        if let Some(p) = t.get_mut("protocol").and_then(|p| p.as_table_mut()) {
            Protocol::drop_written_defaults(p);
        }
        Scene::parse(&toml::to_string(&t).unwrap_or_default(), origin, &[])
    }

    /// A relative `particles_csv` names a file next to the scene file (as a scene is read from
    /// anywhere); a path that only exists from the current folder is kept as it is.
    fn resolve_particles_csv(&mut self, scene_path: &Path) {
        let Some(p) = &self.particles_csv else { return };
        let rel = Path::new(p);
        if rel.is_absolute() {
            return;
        }
        let beside = scene_path.parent().unwrap_or(Path::new("")).join(rel);
        if beside.is_file() {
            self.particles_csv = Some(beside.display().to_string());
        }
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
        // The overrides apply to the file's own keys (the text parsed above, so it is TOML),
        // then the whole is read again.
        let mut value = toml::Value::Table(text.parse::<toml::Table>().unwrap_or_default());
        if scene.dimension == Dimension::Three {
            // the density default of the file's dimension, as without overrides
            let material = value.as_table_mut().and_then(|t| {
                t.entry("material")
                    .or_insert_with(|| toml::Value::Table(Default::default()))
                    .as_table_mut()
            });
            if let Some(m) = material {
                m.entry("density")
                    .or_insert(toml::Value::Float(scene.material.density));
            }
        }
        let mut keys = Vec::new();
        for s in sets {
            let key = apply_set(&mut value, s)?;
            keys.push(key);
        }
        if keys.iter().any(|k| k == "protocol.kind") {
            drop_keys_of_former_kind(&mut value, &keys);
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
    /// (`scene.toml` of a run) states them: `protocol.force_tol` under a force rule, absent
    /// under the energy rules.
    pub fn resolve_defaults(&mut self) {
        self.protocol.resolve_defaults();
    }

    /// Checks every value; the error location is `--set key` when the key was overridden.
    pub fn validate(&self, origin: &str, overridden: &[String]) -> Result<()> {
        let ck = Check { origin, overridden };
        self.validate_container(&ck)?;
        self.validate_material(&ck)?;
        self.validate_resistance(&ck)?;
        let it = &self.integrator;
        ck.pos("integrator.dt", it.dt, "default 1e-4")?;
        ck.nonneg("integrator.skin", it.skin, "default 0.1 σ")?;
        if !(it.max_dt_fraction > 0.0 && it.max_dt_fraction <= 0.5) {
            return Err(ck.fail(
                "integrator.max_dt_fraction",
                format!(
                    "max_dt_fraction = {} must be in (0, 0.5]",
                    it.max_dt_fraction
                ),
                "default 0.1 (dt ≤ t_c/10)",
            ));
        }
        self.validate_particles(&ck)?;
        self.validate_generator(&ck)?;
        self.protocol.validate(self, &ck)?;
        if self.safety.check_every == 0 {
            return Err(ck.fail(
                "safety.check_every",
                "check_every must be >= 1",
                "e.g. 1000",
            ));
        }
        ck.pos(
            "safety.max_ke_per_disk",
            self.safety.max_ke_per_disk,
            "e.g. 1e3",
        )?;
        for (key, hs) in [
            ("output.wall_contacts_at", &self.output.wall_contacts_at),
            ("output.contacts_at", &self.output.contacts_at),
        ] {
            if let Some(h) = hs.iter().find(|h| !(h.is_finite() && **h > 0.0)) {
                return Err(ck.fail(
                    key,
                    format!("fill height {h} must be a finite number > 0"),
                    "give fill heights in σ, e.g. [6, 8, 10, 12, 14, 16]",
                ));
            }
        }
        self.validate_time_step(&ck)
    }

    fn validate_container(&self, ck: &Check) -> Result<()> {
        let c = &self.container;
        match (self.dimension, c.kind) {
            (Dimension::Two, ContainerKind::Slot) => ck.pos(
                "container.width",
                c.width,
                "width of the slot in σ, e.g. 10",
            )?,
            (Dimension::Three, ContainerKind::Cylinder) => ck.pos(
                "container.diameter",
                c.diameter,
                "inner diameter of the cylinder in σ, e.g. 6",
            )?,
            (Dimension::Two, ContainerKind::Cylinder) => {
                return Err(ck.fail(
                    "container.kind",
                    "a cylinder needs a 3D scene",
                    "set dimension = 3 at the top of the scene, or container.kind = \"slot\"",
                ))
            }
            (Dimension::Three, ContainerKind::Slot) => {
                return Err(ck.fail(
                    "container.kind",
                    "3D scenes have a cylinder, not a slot",
                    "set container.kind = \"cylinder\" and container.diameter",
                ))
            }
        }
        ck.pos("container.escape_height", c.escape_height, "e.g. 1e4")
    }

    fn validate_material(&self, ck: &Check) -> Result<()> {
        let m = &self.material;
        ck.pos("material.kn", m.kn, "default 2e5 Mg/σ")?;
        if self.effects.friction || self.effects.wall_friction {
            ck.pos(
                "material.kt",
                m.kt(),
                "default 2/7 kn; must be > 0 with friction on",
            )?;
        }
        ck.nonneg("material.gamma_n", m.gamma_n, "default 50")?;
        ck.nonneg("material.gamma_t", m.gamma_t(), "default gamma_n/2")?;
        ck.nonneg("material.mu", m.mu, "default 0.2")?;
        ck.nonneg("material.mu_wall", m.mu_wall(), "default mu")?;
        ck.pos(
            "material.density",
            m.density,
            "default 4/π (2D, areal) or 6/π (3D): unit-diameter grains of mass 1",
        )
    }

    fn validate_particles(&self, ck: &Check) -> Result<()> {
        for (k, p) in self.particles.iter().enumerate() {
            let key = format!("particles[{k}]");
            let all = [
                p.x, p.y, p.z, p.vx, p.vy, p.vz, p.omega_x, p.omega_y, p.omega_z,
            ];
            if !all.iter().all(|v| v.is_finite()) {
                return Err(ck.fail(
                    &key,
                    "non-finite coordinate or velocity",
                    "use finite numbers",
                ));
            }
            ck.pos(
                &format!("{key}.diameter"),
                p.diameter,
                "diameter in σ, e.g. 1",
            )?;
            if self.dimension == Dimension::Two
                && [p.z, p.vz, p.omega_x, p.omega_y].iter().any(|v| *v != 0.0)
            {
                return Err(ck.fail(
                    &key,
                    "z, vz, omega_x and omega_y exist only in 3D scenes",
                    "set dimension = 3 (with a cylinder), or drop those keys",
                ));
            }
        }
        Ok(())
    }

    fn validate_generator(&self, ck: &Check) -> Result<()> {
        let Some(g) = &self.generator else {
            return Ok(());
        };
        let c = &self.container;
        ck.pos("generator.diameter", g.diameter, "mean diameter in σ")?;
        if !(0.0..0.9).contains(&g.polydispersity) {
            return Err(ck.fail(
                "generator.polydispersity",
                format!("polydispersity = {} must be in [0, 0.9)", g.polydispersity),
                "e.g. 0.1 for diameters in [0.9, 1.1]·diameter",
            ));
        }
        ck.nonneg("generator.gap", g.gap, "extra lattice spacing, e.g. 0.05")?;
        if g.diameter * (1.0 + g.polydispersity) >= c.size() {
            return Err(ck.fail(
                "generator.diameter",
                "generated grains do not fit in the container",
                format!("largest diameter must be < {} = {}", c.size_key(), c.size()),
            ));
        }
        Ok(())
    }

    /// The time step against the collision time of the lightest pair.
    fn validate_time_step(&self, ck: &Check) -> Result<()> {
        let it = &self.integrator;
        let dmin = self.min_diameter();
        let tc = self.collision_time(dmin);
        if tc.is_nan() {
            return Err(ck.fail(
                "material.gamma_n",
                "overdamped contact: kn/m_eff − γn²/4 ≤ 0, no collision time",
                "lower gamma_n or raise kn",
            ));
        }
        let limit = it.max_dt_fraction * tc;
        if it.dt > limit {
            return Err(ck.fail(
                "integrator.dt",
                format!(
                    "dt = {} exceeds {} t_c = {limit:.4e} (t_c = {tc:.4e} for two disks of diameter {dmin})",
                    it.dt, it.max_dt_fraction
                ),
                format!("use dt <= {limit:.4e}"),
            ));
        }
        Ok(())
    }

    /// Rolling and twisting resistance: 3D only, with friction and rotation, and their
    /// parameters.
    fn validate_resistance(&self, ck: &Check) -> Result<()> {
        let loc = |key: &str| ck.loc(key);
        let (e, m) = (&self.effects, &self.material);
        let stray = [
            ("material.kr", m.kr.is_some(), e.rolling),
            ("material.gamma_r", m.gamma_r.is_some(), e.rolling),
            ("material.mu_r", m.mu_r.is_some(), e.rolling),
            ("material.twist_model", m.twist_model.is_some(), e.twisting),
            ("material.k_tw", m.k_tw.is_some(), e.twisting),
            ("material.gamma_tw", m.gamma_tw.is_some(), e.twisting),
            ("material.mu_tw", m.mu_tw.is_some(), e.twisting),
        ];
        if let Some((key, _, _)) = stray.iter().find(|(_, set, on)| *set && !*on) {
            let eff = if key.contains("_tw") || key.contains("twist") {
                "effects.twisting"
            } else {
                "effects.rolling"
            };
            return Err(Error::input(
                loc(key),
                format!("{key} is set but {eff} is off"),
                format!("set {eff} = true, or drop {key}"),
            ));
        }
        if !e.granular() {
            return Ok(());
        }
        let which = if e.rolling {
            "effects.rolling"
        } else {
            "effects.twisting"
        };
        if self.dimension != Dimension::Three {
            return Err(Error::input(
                loc(which),
                "rolling and twisting resistance exist only in 3D scenes",
                "set dimension = 3 (spheres in a cylinder), or drop the key",
            ));
        }
        if !(e.rotation && e.friction && e.wall_friction) {
            return Err(Error::input(
                loc(which),
                "rolling and twisting resistance need effects.rotation, effects.friction and effects.wall_friction",
                "switch those on (use material.mu_wall = 0 for frictionless walls)",
            ));
        }
        let num = |key: &str, v: Option<f64>, strict: bool, hint: &str| -> Result<()> {
            match v {
                Some(x) if x.is_finite() && (x > 0.0 || (!strict && x == 0.0)) => Ok(()),
                Some(x) => Err(Error::input(
                    loc(key),
                    format!(
                        "{key} = {x} must be a finite number {}",
                        if strict { "> 0" } else { ">= 0" }
                    ),
                    hint,
                )),
                None => Err(Error::input(
                    loc(key),
                    format!("{key} is required with {which}"),
                    hint,
                )),
            }
        };
        if e.rolling {
            num(
                "material.mu_r",
                m.mu_r,
                false,
                "rolling friction coefficient, e.g. 0.1",
            )?;
            num("material.kr", Some(m.kr()), true, "default k_t")?;
            num(
                "material.gamma_r",
                Some(m.gamma_r()),
                false,
                "default gamma_t/2",
            )?;
        }
        if e.twisting && m.twist_model == Some(TwistModel::Sds) {
            num(
                "material.k_tw",
                m.k_tw,
                true,
                "twisting stiffness in Mgσ, e.g. 100",
            )?;
            num(
                "material.gamma_tw",
                m.gamma_tw,
                false,
                "twisting damping, e.g. 1",
            )?;
            num(
                "material.mu_tw",
                m.mu_tw,
                false,
                "twisting friction in σ, e.g. 0.05",
            )?;
        } else if e.twisting {
            for (key, v) in [
                ("material.k_tw", m.k_tw),
                ("material.gamma_tw", m.gamma_tw),
                ("material.mu_tw", m.mu_tw),
            ] {
                if v.is_some() {
                    return Err(Error::input(
                        loc(key),
                        format!("{key} is used only by twist_model = \"sds\""),
                        "set material.twist_model = \"sds\", or drop the key (marshall takes its values from the tangential law)",
                    ));
                }
            }
        }
        if e.damping && self.material.gamma_n == 0.0 && self.material.gamma_t() != 0.0 {
            return Err(Error::input(
                loc("material.gamma_t"),
                "pair granular scales the tangential dashpot by gamma_n: gamma_t > 0 needs gamma_n > 0",
                "set gamma_n > 0, or gamma_t = 0",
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
        match &self.protocol {
            Protocol::Deposit(p) => d = d.min(p.insert_diameter * (1.0 - p.insert_polydispersity)),
            Protocol::AddOne(p) => d = d.min(p.add_diameter),
            _ => {}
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

/// Names the offending key of a scene: `--set key` when it was overridden, else `origin: key`.
pub(crate) struct Check<'a> {
    origin: &'a str,
    overridden: &'a [String],
}

impl Check<'_> {
    fn loc(&self, key: &str) -> String {
        if self.overridden.iter().any(|k| k == key) {
            format!("--set {key}")
        } else {
            format!("{}: {key}", self.origin)
        }
    }

    /// An input error at `key`.
    pub(crate) fn fail(
        &self,
        key: &str,
        message: impl Into<String>,
        hint: impl Into<String>,
    ) -> Error {
        Error::input(self.loc(key), message, hint)
    }

    /// `v` must be finite and > 0.
    pub(crate) fn pos(&self, key: &str, v: f64, hint: &str) -> Result<()> {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(self.fail(
                key,
                format!("{key} = {v} must be a finite number > 0"),
                hint,
            ))
        }
    }

    /// `v` must be finite and >= 0.
    pub(crate) fn nonneg(&self, key: &str, v: f64, hint: &str) -> Result<()> {
        if v.is_finite() && v >= 0.0 {
            Ok(())
        } else {
            Err(self.fail(
                key,
                format!("{key} = {v} must be a finite number >= 0"),
                hint,
            ))
        }
    }
}

/// `--set protocol.kind=…` switches the protocol: the file's `[protocol]` keys that the new kind
/// does not take are dropped (keys given with `--set` are kept, and refused if foreign).
fn drop_keys_of_former_kind(root: &mut toml::Value, keys: &[String]) {
    let Some(p) = root.get_mut("protocol").and_then(|p| p.as_table_mut()) else {
        return;
    };
    let Some(kind) = p
        .get("kind")
        .and_then(|k| ProtocolKind::deserialize(k.clone()).ok())
    else {
        return;
    };
    let allowed = kind.keys();
    p.retain(|k, _| k == "kind" || allowed.contains(&k) || keys.contains(&format!("protocol.{k}")));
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

    #[test]
    fn a_protocol_key_of_another_kind_names_the_allowed_keys() {
        let text = "[protocol]\nkind = \"run\"\nsteps = 10\ntarget_height = 3.0\n";
        let e = Scene::parse(text, "t.toml", &[]).unwrap_err();
        let msg = e.to_string();
        assert!(msg.starts_with("t.toml:1:1"), "{msg}");
        assert!(
            msg.contains(
                "protocol.target_height is not a key of kind = \"run\"; allowed keys: kind, steps"
            ),
            "{msg}"
        );
        assert_eq!(e.exit_code(), 2);
        let e = Scene::parse(
            "[protocol]\nkind = \"run\"\n",
            "t.toml",
            &["protocol.chunk=2".into()],
        )
        .unwrap_err();
        assert!(e.to_string().contains("--set protocol.chunk"), "{e}");
        assert!(e.to_string().contains("allowed keys: kind, steps"), "{e}");
    }

    #[test]
    fn set_kind_drops_the_keys_of_the_former_kind() {
        let text = "[protocol]\nkind = \"relax\"\nke_per_disk = 1e-10\nmax_steps = 5\n";
        let s = Scene::parse(
            text,
            "t.toml",
            &["protocol.kind=\"run\"".into(), "protocol.steps=7".into()],
        )
        .unwrap();
        assert_eq!(s.protocol, Protocol::Run(RunProtocol { steps: 7 }));
    }

    #[test]
    fn a_run_folder_scene_toml_reads_back() {
        for scene in [
            "deposit3d-balanced",
            "wedge",
            "pile",
            "collision",
            "channel300",
        ] {
            let path = format!("{}/models/scenes/{scene}.toml", env!("CARGO_MANIFEST_DIR"));
            let s = Scene::load(&path, &[]).unwrap();
            let text = toml::to_string(&s).unwrap();
            let back = Scene::parse_resolved(&text, "scene.toml").unwrap();
            assert_eq!(back, s, "{scene}");
            assert_eq!(toml::to_string(&back).unwrap(), text, "{scene}");
        }
    }
}
