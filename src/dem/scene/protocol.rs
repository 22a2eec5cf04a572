//! `[protocol]`: what a simulation does, one variant per `kind`, each carrying only its own keys
//! (a `run` takes `steps`; a `deposit` takes the relaxation thresholds and the insertion keys).
//!
//! Reading is strict: a key the kind does not take is an input error that names the allowed
//! keys. Writing keeps the layout every run folder's `scene.toml` has always had (every key of
//! every kind, the ones the kind does not take at their defaults), because a resume and a sweep
//! compare that text byte for byte with the scene they are given, and the checkpoint stores its
//! hash; [`Protocol::parse_resolved`] reads such a file back.

use super::{Check, Scene};
use crate::error::Result;
use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// What a simulation does (`protocol.kind`).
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
    /// Every kind, in the order of the documentation.
    pub const ALL: [ProtocolKind; 5] = [
        ProtocolKind::Run,
        ProtocolKind::Relax,
        ProtocolKind::Fire,
        ProtocolKind::Deposit,
        ProtocolKind::AddOne,
    ];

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

    /// The keys `[protocol]` takes for this kind besides `kind`, in file order.
    pub fn keys(self) -> Vec<&'static str> {
        let own: &[&str] = match self {
            ProtocolKind::Run => &RunProtocol::KEYS,
            ProtocolKind::Relax => &RelaxProtocol::KEYS,
            ProtocolKind::Fire => &[],
            ProtocolKind::Deposit => &DepositProtocol::KEYS,
            ProtocolKind::AddOne => &AddOneProtocol::KEYS,
        };
        let shared: &[&str] = match self {
            ProtocolKind::Run => &[],
            _ => &Relaxation::KEYS,
        };
        FLAT_KEYS
            .iter()
            .copied()
            .filter(|k| own.contains(k) || shared.contains(k))
            .collect()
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
    /// out, as jamming studies leave them out of force balance.
    BackboneBalance,
    /// `backbone_balance`, and the grains just inserted held to it whatever their contacts:
    /// each new grain's |F|/(m g) and |T|/(m g R) below force_tol. Under `backbone_balance` a
    /// new grain sliding down the wall or rolling over the surface on one or two contacts is
    /// left out (its weight not yet on the pile); under this rule it is not. A new grain
    /// rolling without slip on the flat floor is in balance and passes. The default.
    #[default]
    BackboneAndNew,
    /// `backbone_and_new`, and each new grain at rest: speed |v|/√(g d) below force_tol too.
    /// A grain rolling without slip on the floor is never damped by this law, so the rule is
    /// often out of reach in the floor layer (docs/equilibrium.md).
    BackboneAndNewAtRest,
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
            Equilibrium::ForceBalance
                | Equilibrium::BackboneBalance
                | Equilibrium::BackboneAndNew
                | Equilibrium::BackboneAndNewAtRest
        )
    }

    /// The name in scene files.
    pub fn name(self) -> &'static str {
        match self {
            Equilibrium::ForceBalance => "force_balance",
            Equilibrium::BackboneBalance => "backbone_balance",
            Equilibrium::BackboneAndNew => "backbone_and_new",
            Equilibrium::BackboneAndNewAtRest => "backbone_and_new_at_rest",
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

/// Default `protocol.force_tol` (see docs/equilibrium.md).
pub const DEFAULT_FORCE_TOL: f64 = 3e-2;

/// When a relaxation is done: the keys every kind but `run` takes.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Relaxation {
    /// Kinetic energy per grain threshold \[Mgσ\] (the energy rules).
    pub ke_per_disk: f64,
    /// Max |net force| on a grain threshold \[Mg\] (0 = not checked).
    pub max_force: f64,
    /// Check the thresholds every this many steps.
    pub check_every: u64,
    /// Give up a relaxation after this many steps (relax, add-one: an error; deposit: the
    /// insertion is recorded as capped).
    pub max_steps: u64,
    /// What "mechanical equilibrium" means (`backbone_and_new`, the default,
    /// `backbone_balance`, `force_balance`, `backbone_and_new_at_rest`, `translational_ke` or
    /// `mean_ke`, the rule of runs made before 2026-12-18).
    pub equilibrium: Equilibrium,
    /// The force rules: every grain's |net force| below force_tol · m g and |net torque| below
    /// force_tol · m g R (filled with the default under a force rule; absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub force_tol: Option<f64>,
}

impl Relaxation {
    /// The keys, in file order.
    pub const KEYS: [&'static str; 6] = [
        "ke_per_disk",
        "max_force",
        "check_every",
        "max_steps",
        "equilibrium",
        "force_tol",
    ];

    /// `force_tol` with its default.
    pub fn force_tol(&self) -> f64 {
        self.force_tol.unwrap_or(DEFAULT_FORCE_TOL)
    }

    /// States the default that depends on the rule: `force_tol` under a force rule, absent
    /// under the energy rules.
    pub fn resolve_defaults(&mut self) {
        self.force_tol = if self.equilibrium.uses_force_tol() {
            Some(self.force_tol())
        } else {
            None
        };
    }
}

impl Default for Relaxation {
    fn default() -> Self {
        Relaxation {
            ke_per_disk: 1.0e-8,
            max_force: 0.0,
            check_every: 1000,
            max_steps: 100_000,
            equilibrium: Equilibrium::default(),
            force_tol: None,
        }
    }
}

/// `kind = "run"`: a fixed number of steps.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct RunProtocol {
    /// Number of steps.
    pub steps: u64,
}

impl RunProtocol {
    /// The keys, in file order.
    pub const KEYS: [&'static str; 1] = ["steps"];
}

impl Default for RunProtocol {
    fn default() -> Self {
        RunProtocol { steps: 1000 }
    }
}

/// `kind = "relax"`: damped dynamics (or FIRE) to equilibrium.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct RelaxProtocol {
    /// The thresholds (the shared keys of `[protocol]`).
    #[serde(skip)]
    pub relaxation: Relaxation,
    /// Use FIRE instead of damped dynamics (frictionless scenes only).
    pub fire: bool,
}

impl RelaxProtocol {
    /// The keys besides [`Relaxation::KEYS`].
    pub const KEYS: [&'static str; 1] = ["fire"];
}

/// `kind = "deposit"`: sequential deposition, each insertion relaxed.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct DepositProtocol {
    /// The thresholds of each relaxation (the shared keys of `[protocol]`).
    #[serde(skip)]
    pub relaxation: Relaxation,
    /// Number of grains to insert.
    pub n_insert: usize,
    /// Gap between the pile top and the bottom of the new grain \[σ\].
    pub drop_height: f64,
    /// Diameter of inserted grains \[σ\].
    pub insert_diameter: f64,
    /// Diameters uniform in insert_diameter·[1 − p, 1 + p].
    pub insert_polydispersity: f64,
    /// Initial downward speed of an inserted grain [√(gσ)].
    pub insert_speed: f64,
    /// Where a grain is inserted (`uniform` or `center`).
    pub insert_rule: InsertRule,
    /// Stop at the first settled record whose pile top (max centre height + R) reaches this
    /// fill height \[σ\] (0 = insert all `n_insert` grains).
    pub target_height: f64,
    /// Grains inserted together before each relaxation (1 = one grain at a time).
    pub chunk: usize,
}

impl DepositProtocol {
    /// The keys besides [`Relaxation::KEYS`].
    pub const KEYS: [&'static str; 8] = [
        "n_insert",
        "drop_height",
        "insert_diameter",
        "insert_polydispersity",
        "insert_speed",
        "insert_rule",
        "target_height",
        "chunk",
    ];
}

impl Default for DepositProtocol {
    fn default() -> Self {
        let f = FlatProtocol::default();
        DepositProtocol {
            relaxation: Relaxation::default(),
            n_insert: f.n_insert,
            drop_height: f.drop_height,
            insert_diameter: f.insert_diameter,
            insert_polydispersity: f.insert_polydispersity,
            insert_speed: f.insert_speed,
            insert_rule: f.insert_rule,
            target_height: f.target_height,
            chunk: f.chunk,
        }
    }
}

/// `kind = "add_one"` (or `"add-one"`): relax, add one grain, relax (the wedge test); the 2D
/// frictional study adds `n_insert` grains in turn.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct AddOneProtocol {
    /// The thresholds of both relaxations (the shared keys of `[protocol]`).
    #[serde(skip)]
    pub relaxation: Relaxation,
    /// Relax with FIRE instead of damped dynamics (frictionless scenes only).
    pub fire: bool,
    /// Additions made by the 2D frictional study (`janssen study`; the first at `add_x`).
    pub n_insert: usize,
    /// Gap between the pile top and the bottom of the added grain \[σ\].
    pub drop_height: f64,
    /// x of the added grain \[σ\].
    pub add_x: f64,
    /// y of the added grain \[σ\] (2D: its height unless `add_on_top`; 3D: horizontal).
    pub add_y: f64,
    /// Diameter of the added grain \[σ\].
    pub add_diameter: f64,
    /// Drop it just above the pile top at add_x instead of at add_y.
    pub add_on_top: bool,
}

impl AddOneProtocol {
    /// The keys besides [`Relaxation::KEYS`].
    pub const KEYS: [&'static str; 7] = [
        "fire",
        "n_insert",
        "drop_height",
        "add_x",
        "add_y",
        "add_diameter",
        "add_on_top",
    ];
}

impl Default for AddOneProtocol {
    fn default() -> Self {
        let f = FlatProtocol::default();
        AddOneProtocol {
            relaxation: Relaxation::default(),
            fire: f.fire,
            n_insert: f.n_insert,
            drop_height: f.drop_height,
            add_x: f.add_x,
            add_y: f.add_y,
            add_diameter: f.add_diameter,
            add_on_top: f.add_on_top,
        }
    }
}

/// What the simulation does: `[protocol]`, tagged by `kind`.
#[derive(Debug, Clone, PartialEq)]
pub enum Protocol {
    /// A fixed number of steps.
    Run(RunProtocol),
    /// Damped dynamics (or FIRE) to equilibrium.
    Relax(RelaxProtocol),
    /// FIRE minimisation to equilibrium (frictionless).
    Fire(Relaxation),
    /// Sequential deposition.
    Deposit(DepositProtocol),
    /// Relax, add one grain, relax.
    AddOne(AddOneProtocol),
}

impl Default for Protocol {
    fn default() -> Self {
        Protocol::Run(RunProtocol::default())
    }
}

impl Protocol {
    /// The kind.
    pub fn kind(&self) -> ProtocolKind {
        match self {
            Protocol::Run(_) => ProtocolKind::Run,
            Protocol::Relax(_) => ProtocolKind::Relax,
            Protocol::Fire(_) => ProtocolKind::Fire,
            Protocol::Deposit(_) => ProtocolKind::Deposit,
            Protocol::AddOne(_) => ProtocolKind::AddOne,
        }
    }

    /// The relaxation thresholds (every kind but `run`).
    pub fn relaxation(&self) -> Option<&Relaxation> {
        match self {
            Protocol::Run(_) => None,
            Protocol::Relax(r) => Some(&r.relaxation),
            Protocol::Fire(r) => Some(r),
            Protocol::Deposit(d) => Some(&d.relaxation),
            Protocol::AddOne(a) => Some(&a.relaxation),
        }
    }

    /// [`Protocol::relaxation`], mutable.
    pub fn relaxation_mut(&mut self) -> Option<&mut Relaxation> {
        match self {
            Protocol::Run(_) => None,
            Protocol::Relax(r) => Some(&mut r.relaxation),
            Protocol::Fire(r) => Some(r),
            Protocol::Deposit(d) => Some(&mut d.relaxation),
            Protocol::AddOne(a) => Some(&mut a.relaxation),
        }
    }

    /// Whether relaxations use FIRE (`kind = "fire"`, or `fire = true` in relax / add-one).
    pub fn uses_fire(&self) -> bool {
        match self {
            Protocol::Fire(_) => true,
            Protocol::Relax(r) => r.fire,
            Protocol::AddOne(a) => a.fire,
            Protocol::Run(_) | Protocol::Deposit(_) => false,
        }
    }

    /// The deposition keys, for a `deposit` protocol.
    pub fn deposit(&self) -> Option<&DepositProtocol> {
        match self {
            Protocol::Deposit(d) => Some(d),
            _ => None,
        }
    }

    /// The addition keys, for an `add_one` protocol.
    pub fn add_one(&self) -> Option<&AddOneProtocol> {
        match self {
            Protocol::AddOne(a) => Some(a),
            _ => None,
        }
    }

    /// Steps of a `run` protocol; other kinds give the `run` default (1000), the length of the
    /// LAMMPS run deck written for their initial state.
    pub fn run_steps(&self) -> u64 {
        match self {
            Protocol::Run(r) => r.steps,
            _ => RunProtocol::default().steps,
        }
    }

    /// States the defaults that depend on other keys (`force_tol` under a force rule).
    pub fn resolve_defaults(&mut self) {
        if let Some(r) = self.relaxation_mut() {
            r.resolve_defaults();
        }
    }

    /// Reads `[protocol]` from its TOML table: `kind` (default `run`) picks the variant, and a
    /// key the kind does not take is an error naming the keys it does.
    pub fn from_table(mut t: toml::Table) -> std::result::Result<Protocol, String> {
        let kind = match t.remove("kind") {
            None => ProtocolKind::Run,
            Some(v) => ProtocolKind::deserialize(v)
                .map_err(|e| format!("protocol.kind: {}", e.message().trim()))?,
        };
        let allowed = kind.keys();
        if let Some(k) = t.keys().find(|k| !allowed.contains(&&k[..])) {
            return Err(format!(
                "protocol.{k} is not a key of kind = \"{kind}\"; allowed keys: kind, {}",
                allowed.join(", ")
            ));
        }
        let (shared, own): (toml::Table, toml::Table) = t
            .into_iter()
            .partition(|(k, _)| Relaxation::KEYS.contains(&k.as_str()));
        fn read<T: for<'a> Deserialize<'a>>(t: toml::Table) -> std::result::Result<T, String> {
            T::deserialize(toml::Value::Table(t))
                .map_err(|e| format!("[protocol]: {}", e.message().trim()))
        }
        Ok(match kind {
            ProtocolKind::Run => Protocol::Run(read(own)?),
            ProtocolKind::Fire => Protocol::Fire(read(shared)?),
            ProtocolKind::Relax => Protocol::Relax(RelaxProtocol {
                relaxation: read(shared)?,
                ..read(own)?
            }),
            ProtocolKind::Deposit => Protocol::Deposit(DepositProtocol {
                relaxation: read(shared)?,
                ..read(own)?
            }),
            ProtocolKind::AddOne => Protocol::AddOne(AddOneProtocol {
                relaxation: read(shared)?,
                ..read(own)?
            }),
        })
    }

    /// Reads `[protocol]` as a run folder's `scene.toml` writes it (every key of every kind):
    /// keys the kind does not take are dropped when they hold their written default, and
    /// refused otherwise.
    pub fn parse_resolved(mut t: toml::Table) -> std::result::Result<Protocol, String> {
        Protocol::drop_written_defaults(&mut t);
        Protocol::from_table(t)
    }

    /// Drops from a `[protocol]` table the keys its kind does not take that hold the default
    /// `scene.toml` writes for them.
    pub fn drop_written_defaults(t: &mut toml::Table) {
        let Ok(kind) = t.get("kind").map_or(Ok(ProtocolKind::Run), |v| {
            ProtocolKind::deserialize(v.clone())
        }) else {
            return;
        };
        let defaults = match toml::Value::try_from(Protocol::default_flat()) {
            Ok(toml::Value::Table(d)) => d,
            _ => toml::Table::new(),
        };
        let allowed = kind.keys();
        t.retain(|k, v| k == "kind" || allowed.contains(&k) || defaults.get(k) != Some(v));
    }

    /// The flat layout with every key at its default (what `scene.toml` holds for the keys a
    /// kind does not take).
    fn default_flat() -> FlatProtocol {
        FlatProtocol {
            force_tol: Some(DEFAULT_FORCE_TOL),
            ..FlatProtocol::default()
        }
    }

    /// The layout `scene.toml` has always had.
    fn flat(&self) -> FlatProtocol {
        let mut f = FlatProtocol {
            kind: self.kind(),
            ..FlatProtocol::default()
        };
        // a kind without thresholds writes those of a resolved default relaxation
        let relaxation = self.relaxation().cloned().unwrap_or_else(|| {
            let mut r = Relaxation::default();
            r.resolve_defaults();
            r
        });
        f.ke_per_disk = relaxation.ke_per_disk;
        f.max_force = relaxation.max_force;
        f.check_every = relaxation.check_every;
        f.max_steps = relaxation.max_steps;
        f.equilibrium = relaxation.equilibrium;
        f.force_tol = relaxation.force_tol;
        match self {
            Protocol::Run(r) => f.steps = r.steps,
            Protocol::Fire(_) => {}
            Protocol::Relax(r) => f.fire = r.fire,
            Protocol::Deposit(d) => {
                f.n_insert = d.n_insert;
                f.drop_height = d.drop_height;
                f.insert_diameter = d.insert_diameter;
                f.insert_polydispersity = d.insert_polydispersity;
                f.insert_speed = d.insert_speed;
                f.insert_rule = d.insert_rule;
                f.target_height = d.target_height;
                f.chunk = d.chunk;
            }
            Protocol::AddOne(a) => {
                f.fire = a.fire;
                f.n_insert = a.n_insert;
                f.drop_height = a.drop_height;
                f.add_x = a.add_x;
                f.add_y = a.add_y;
                f.add_diameter = a.add_diameter;
                f.add_on_top = a.add_on_top;
            }
        }
        f
    }
}

impl Relaxation {
    /// Checks the thresholds; `rule` also checks the force rule's tolerance and its gravity.
    fn validate(&self, scene: &Scene, ck: &Check, rule: bool) -> Result<()> {
        ck.nonneg("protocol.ke_per_disk", self.ke_per_disk, "e.g. 1e-8")?;
        ck.nonneg(
            "protocol.max_force",
            self.max_force,
            "e.g. 1e-4 (0 = not checked)",
        )?;
        if self.check_every == 0 {
            return Err(ck.fail(
                "protocol.check_every",
                "check_every must be >= 1",
                "e.g. 1000",
            ));
        }
        if rule && self.equilibrium.uses_force_tol() {
            let tol = self.force_tol();
            if !(tol.is_finite() && tol > 0.0) {
                return Err(ck.fail(
                    "protocol.force_tol",
                    format!("force_tol = {tol} must be a finite number > 0"),
                    format!("a fraction of each grain's weight, e.g. {DEFAULT_FORCE_TOL}"),
                ));
            }
            if !scene.effects.gravity {
                return Err(ck.fail(
                    "protocol.equilibrium",
                    format!("equilibrium = \"{}\" measures each grain's net force against its weight, and this scene has no gravity", self.equilibrium),
                    "use equilibrium = \"translational_ke\" or \"mean_ke\" with ke_per_disk, or turn gravity on",
                ));
            }
        }
        Ok(())
    }
}

impl DepositProtocol {
    fn validate(&self, scene: &Scene, ck: &Check) -> Result<()> {
        ck.nonneg(
            "protocol.drop_height",
            self.drop_height,
            "gap above the pile top in σ, e.g. 0.5",
        )?;
        ck.pos("protocol.insert_diameter", self.insert_diameter, "e.g. 1")?;
        if !(0.0..0.9).contains(&self.insert_polydispersity) {
            return Err(ck.fail(
                "protocol.insert_polydispersity",
                "insert_polydispersity must be in [0, 0.9)",
                "e.g. 0.1",
            ));
        }
        let c = &scene.container;
        if self.insert_diameter * (1.0 + self.insert_polydispersity) >= c.size() {
            return Err(ck.fail(
                "protocol.insert_diameter",
                "inserted grains do not fit in the container",
                format!("must be < {} = {}", c.size_key(), c.size()),
            ));
        }
        if self.chunk == 0 {
            return Err(ck.fail(
                "protocol.chunk",
                "chunk must be >= 1",
                "grains inserted together before each relaxation, e.g. 1 (one at a time) or 12",
            ));
        }
        ck.nonneg(
            "protocol.target_height",
            self.target_height,
            "fill height in σ at which deposition stops, e.g. 16 (0 = insert n_insert grains)",
        )
    }
}

impl AddOneProtocol {
    fn validate(&self, ck: &Check) -> Result<()> {
        ck.nonneg(
            "protocol.drop_height",
            self.drop_height,
            "gap above the pile top in σ, e.g. 0.5",
        )?;
        ck.pos("protocol.add_diameter", self.add_diameter, "e.g. 1")
    }
}

impl Protocol {
    /// Checks the keys of the kind against the scene.
    pub(crate) fn validate(&self, scene: &Scene, ck: &Check) -> Result<()> {
        match self {
            Protocol::Run(_) => {}
            Protocol::Fire(r) => r.validate(scene, ck, false)?,
            Protocol::Relax(r) => r.relaxation.validate(scene, ck, true)?,
            Protocol::Deposit(d) => {
                d.relaxation.validate(scene, ck, true)?;
                d.validate(scene, ck)?;
            }
            Protocol::AddOne(a) => {
                a.relaxation.validate(scene, ck, true)?;
                a.validate(ck)?;
            }
        }
        let e = &scene.effects;
        if self.uses_fire() && (e.friction || e.wall_friction) {
            return Err(ck.fail(
                "protocol.kind",
                "FIRE minimisation needs a frictionless scene (friction history is not an energy)",
                "set effects.friction = false and effects.wall_friction = false, or use kind = \"relax\"",
            ));
        }
        Ok(())
    }
}

impl Serialize for Protocol {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        self.flat().serialize(s)
    }
}

impl<'de> Deserialize<'de> for Protocol {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let t = toml::Table::deserialize(d)?;
        Protocol::from_table(t).map_err(D::Error::custom)
    }
}

/// Every key of `[protocol]`, in the order `scene.toml` writes them.
const FLAT_KEYS: [&str; 21] = [
    "kind",
    "steps",
    "ke_per_disk",
    "max_force",
    "check_every",
    "max_steps",
    "fire",
    "n_insert",
    "drop_height",
    "insert_diameter",
    "insert_polydispersity",
    "insert_speed",
    "insert_rule",
    "target_height",
    "add_x",
    "add_y",
    "add_diameter",
    "add_on_top",
    "equilibrium",
    "force_tol",
    "chunk",
];

/// `[protocol]` as `scene.toml` writes it: every key of every kind, in [`FLAT_KEYS`] order.
#[derive(Debug, Clone, Serialize)]
struct FlatProtocol {
    kind: ProtocolKind,
    steps: u64,
    ke_per_disk: f64,
    max_force: f64,
    check_every: u64,
    max_steps: u64,
    fire: bool,
    n_insert: usize,
    drop_height: f64,
    insert_diameter: f64,
    insert_polydispersity: f64,
    insert_speed: f64,
    insert_rule: InsertRule,
    target_height: f64,
    add_x: f64,
    add_y: f64,
    add_diameter: f64,
    add_on_top: bool,
    equilibrium: Equilibrium,
    #[serde(skip_serializing_if = "Option::is_none")]
    force_tol: Option<f64>,
    chunk: usize,
}

impl Default for FlatProtocol {
    fn default() -> Self {
        let r = Relaxation::default();
        FlatProtocol {
            kind: ProtocolKind::Run,
            steps: RunProtocol::default().steps,
            ke_per_disk: r.ke_per_disk,
            max_force: r.max_force,
            check_every: r.check_every,
            max_steps: r.max_steps,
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
            equilibrium: r.equilibrium,
            force_tol: r.force_tol,
            chunk: 1,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> toml::Table {
        text.parse().unwrap()
    }

    #[test]
    fn each_kind_lists_exactly_its_keys() {
        // KEYS and the structs cannot drift apart: every listed key is read by the struct
        for kind in ProtocolKind::ALL {
            let mut t = toml::Table::new();
            t.insert("kind".into(), toml::Value::String(kind.name().into()));
            let flat = toml::Value::try_from(Protocol::default_flat()).unwrap();
            for k in kind.keys() {
                t.insert(k.into(), flat[k].clone());
            }
            let p = Protocol::from_table(t).unwrap();
            assert_eq!(p.kind(), kind);
        }
        assert_eq!(ProtocolKind::Run.keys(), vec!["steps"]);
    }

    #[test]
    fn a_key_of_another_kind_names_the_allowed_keys() {
        let e = Protocol::from_table(table("kind = \"run\"\ntarget_height = 3.0\n")).unwrap_err();
        assert_eq!(
            e,
            "protocol.target_height is not a key of kind = \"run\"; allowed keys: kind, steps"
        );
        let e = Protocol::from_table(table("kind = \"relax\"\nadd_x = 1.0\n")).unwrap_err();
        assert!(
            e.contains("allowed keys: kind, ke_per_disk, max_force"),
            "{e}"
        );
        assert!(e.contains("fire") && !e.contains("target_height"), "{e}");
    }

    #[test]
    fn scene_toml_layout_reads_back() {
        for kind in ProtocolKind::ALL {
            let mut t = toml::Table::new();
            t.insert("kind".into(), toml::Value::String(kind.name().into()));
            let mut p = Protocol::from_table(t).unwrap();
            p.resolve_defaults();
            let text = toml::to_string(&p).unwrap();
            let keys: Vec<String> = table(&text).keys().cloned().collect();
            let mut want: Vec<&str> = FLAT_KEYS.to_vec();
            want.sort();
            assert_eq!(keys, want, "{kind}");
            assert_eq!(Protocol::parse_resolved(table(&text)).unwrap(), p, "{kind}");
        }
        // a foreign key away from its default is still refused
        let e = Protocol::parse_resolved(table("kind = \"run\"\ntarget_height = 3.0\n"));
        assert!(e.is_err());
    }
}
