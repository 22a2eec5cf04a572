//! Sequential-deposition decks, 2D (disks in a slot) and 3D (spheres in a cylinder), from a
//! plain description: the law, the container, the equilibrium rule and the *list of
//! insertions* (horizontal position, diameter, mass of every grain, in order). The DEM
//! deposit scenes fill that list from the engine's own insertion RNG
//! ([`crate::dem::protocols::deposit::insertion`]), so LAMMPS inserts the same grains at the
//! same horizontal positions as `janssen simulate` ([`DepositDeck::from_scene`], [`write()`]).
//!
//! Loop: insert the next grain at rest (or at the insertion speed, downwards) with its bottom
//! `drop_height` above the pile top (highest centre + largest radius; the engine uses
//! max(centre + r), the same for equal grains); run until the kinetic energy per grain
//! (translational + rotational) is below the threshold, checked every `check_every` steps by
//! `fix halt`, at most `max_steps`; print one record
//!
//! ```text
//! JANSSEN_RECORD i=<insertion> n=<grains> base_fz=<floor force, up> wall_fz=<side walls, up>
//!     top=<max centre + 1/2> steps=<steps> settled=<0|1> kepg=<KE per grain> x=<x> y=<y>
//!     mass=<total grain mass>
//! ```
//!
//! (one line; in 2D `y` is the insertion height, in 3D the second horizontal coordinate), and
//! stop after the last insertion or at the first settled record whose top reaches the target
//! height, as the engine does. The `JANSSEN_DECK` / `JANSSEN_RECORD` / `JANSSEN_DONE` lines are
//! those of [`super::deck3d`], so `janssen lammps ingest` reads slot and cylinder logs alike.
//! Wall forces come from `fix wall/gran ... contacts` (per-atom force of the wall on the grain),
//! summed by `compute reduce`: exact per-step totals. With `column_decomposition` (3D) the
//! deck cuts the domain along z only and keeps the cuts balanced as the pile grows
//! (`processors 1 1 *`, `fix balance ... shift z 20 1.0`, docs/physics.md §4b): harmless serially,
//! LAMMPS's best set-up under `mpirun`.

use super::rundeck::{Geometry, Law};
use crate::dem::dim::{Three, Two};
use crate::dem::engine::EngineN;
use crate::dem::protocols::deposit::{chunk_offsets, insertion, DepositParams};
use crate::dem::scene::Equilibrium;
use crate::dem::scene::ProtocolKind;
use crate::dem::walls::WallGeometry;
use crate::dem::{Dimension, Scene};
use crate::error::{Error, Result};
use crate::lammps::deck3d::fmt_num;
use std::path::{Path, PathBuf};

/// One inserted grain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Insertion {
    /// Horizontal position: x (2D: y is ignored), or (x, y) in 3D \[σ\].
    pub xy: [f64; 2],
    /// Diameter \[σ\].
    pub diameter: f64,
    /// Mass \[M\], as the engine computes it.
    pub mass: f64,
    /// Height of the centre above pile top + drop height \[σ\] (R for one grain at a time; in
    /// a chunk, stacked without overlap: [`chunk_offsets`]).
    pub offset: f64,
}

/// A deposition deck.
#[derive(Debug, Clone, PartialEq)]
pub struct DepositDeck {
    /// Scene name (header).
    pub name: String,
    /// Scene seed (header and `JANSSEN_DECK`).
    pub seed: u64,
    /// Command that made the deck (header).
    pub command: String,
    /// Container; must have side walls and a floor.
    pub geometry: Geometry,
    /// Contact law (absent terms zeroed).
    pub law: Law,
    /// Time step.
    pub dt: f64,
    /// Neighbour skin.
    pub skin: f64,
    /// Gravity (grains fall along −up).
    pub gravity: f64,
    /// The grains to insert, in order.
    pub insertions: Vec<Insertion>,
    /// Gap between the pile top and a new grain's bottom \[σ\].
    pub drop_height: f64,
    /// Downward speed of a new grain.
    pub speed: f64,
    /// Largest radius of an inserted grain (pile top = highest centre + this).
    pub r_max: f64,
    /// Equilibrium threshold on KE per grain (`mean_ke`: translational + rotational,
    /// `translational_ke`: translational) \[Mgσ\].
    pub ke_threshold: f64,
    /// The equilibrium rule.
    pub rule: Equilibrium,
    /// `force_balance`: bound on max |F|/(m g) and max |T|/(m g R).
    pub force_tol: f64,
    /// Grains inserted before each relaxation.
    pub chunk: usize,
    /// Steps between equilibrium checks.
    pub check_every: u64,
    /// Cap on steps per insertion.
    pub max_steps: u64,
    /// Stop at the first settled record whose top reaches this height (0 = insert all).
    pub target_height: f64,
    /// Height written into `JANSSEN_DECK` (the target, or an estimate of the final fill).
    pub height: f64,
    /// 3D: `processors 1 1 *` and `fix balance` along z.
    pub column_decomposition: bool,
}

impl DepositDeck {
    /// The deck of a `deposit` scene in dimension `D`: the engine's law (absent terms zeroed),
    /// container, time step and equilibrium rule, and the grains the engine would insert, in
    /// its order ([`insertion`]; masses as the engine computes them). `command` goes into the
    /// header. A scene the deck cannot reproduce is an input error naming the key.
    pub fn from_scene<D: WallGeometry>(
        scene: &Scene,
        command: &str,
        column_decomposition: bool,
    ) -> Result<DepositDeck> {
        let loc = |k: &str| format!("scene {}: {k}", scene.name);
        if scene.protocol.kind() != ProtocolKind::Deposit {
            return Err(Error::input(
                loc("protocol.kind"),
                format!("'{}' is not a deposit protocol", scene.protocol.kind().name()),
                "deposition decks need protocol.kind = \"deposit\"; other scenes get a plain run deck",
            ));
        }
        if !scene.container.side_walls || !scene.container.bottom {
            return Err(Error::input(
                loc("container"),
                "a deposition deck needs side walls and a bottom",
                "set container.side_walls = true and container.bottom = true",
            ));
        }
        if !scene.effects.rotation || !scene.effects.gravity {
            return Err(Error::input(
                loc("effects"),
                "LAMMPS' nve/sphere always integrates rotation, and deposition needs gravity",
                "set effects.rotation = true and effects.gravity = true for a deposition deck",
            ));
        }
        let e = EngineN::<D>::from_scene(scene)?;
        if e.n() > 0 {
            return Err(Error::input(
                loc("particles"),
                format!(
                    "the scene starts with {} grains; deposition decks start from an empty container",
                    e.n()
                ),
                "remove [[particles]] / particles_csv / the generator, or use `janssen lammps deck --scene` on a run scene",
            ));
        }
        let p = DepositParams::from_scene(scene);
        let size = scene.container.size();
        let r_max = 0.5 * p.diameter * (1.0 + p.polydispersity);
        let area = if D::N == 3 {
            std::f64::consts::PI * 0.25 * size * size
        } else {
            size
        };
        // A target height bounds the grains a deck can need: a column of height target + 2
        // at the densest packing (0.74 in 3D, 0.91 in 2D) of the smallest grains, plus 10.
        let mut n = p.n_insert;
        if p.target_height > 0.0 {
            let d_min = p.diameter * (1.0 - p.polydispersity);
            let (phi, v) = if D::N == 3 {
                (0.74, std::f64::consts::PI / 6.0 * d_min.powi(3))
            } else {
                (0.91, std::f64::consts::PI / 4.0 * d_min * d_min)
            };
            let cap = (phi * area * (p.target_height + 2.0) / v).ceil() as usize + 10;
            n = n.min(cap);
        }
        let chunk = p.chunk.max(1);
        let mut insertions = Vec::with_capacity(n);
        for c0 in (0..n).step_by(chunk) {
            let grains: Vec<(f64, [f64; 2])> = (c0..(c0 + chunk).min(n))
                .map(|k| insertion::<D>(&p, size, k))
                .collect();
            for (&(d, xy), offset) in grains.iter().zip(chunk_offsets::<D>(&grains)) {
                insertions.push(Insertion {
                    xy,
                    diameter: d,
                    mass: D::mass(d, e.density),
                    offset,
                });
            }
        }
        let height = if p.target_height > 0.0 {
            p.target_height
        } else {
            1.3 * n as f64 * p.diameter.powi(D::N as i32) / area + 4.0
        };
        let geometry = if D::N == 3 {
            Geometry::Cylinder {
                diameter: size,
                side_walls: true,
                bottom: true,
            }
        } else {
            Geometry::Slot {
                width: size,
                side_walls: true,
                bottom: true,
            }
        };
        Ok(DepositDeck {
            name: scene.name.clone(),
            seed: scene.seed,
            command: command.to_string(),
            geometry,
            law: Law::of(&e),
            dt: e.dt,
            skin: scene.integrator.skin,
            gravity: e.g,
            insertions,
            drop_height: p.drop_height,
            speed: p.speed,
            r_max,
            ke_threshold: p.relax.ke_per_disk,
            rule: p.relax.rule,
            force_tol: p.relax.force_tol,
            chunk,
            check_every: p.relax.check_every,
            max_steps: p.relax.max_steps,
            target_height: p.target_height,
            height,
            column_decomposition: column_decomposition && D::N == 3,
        })
    }

    /// The equilibrium rule in words (deck header).
    fn rule_text(&self) -> String {
        match self.rule {
            Equilibrium::MeanKe => format!("KE per grain (trans + rot) < {:e}", self.ke_threshold),
            Equilibrium::TranslationalKe => {
                format!("translational KE per grain < {:e}", self.ke_threshold)
            }
            Equilibrium::ForceBalance => format!(
                "every grain's |F|/(m g) and |T|/(m g R) < {:e}",
                self.force_tol
            ),
            Equilibrium::BackboneBalance => format!(
                "every grain touches something and every grain with >= {} contacts has |F|/(m g) and |T|/(m g R) < {:e}",
                if self.geometry.dimension() == 3 { 3 } else { 2 },
                self.force_tol
            ),
            Equilibrium::BackboneAndNew => format!(
                "every grain touches something, and every grain with >= {} contacts and every new grain has |F|/(m g) and |T|/(m g R) < {:e}",
                if self.geometry.dimension() == 3 { 3 } else { 2 },
                self.force_tol
            ),
            Equilibrium::BackboneAndNewAtRest => format!(
                "every grain touches something, every grain with >= {} contacts and every new grain has |F|/(m g) and |T|/(m g R) < {:e}, and every new grain |v|/sqrt(g d) < {:e}",
                if self.geometry.dimension() == 3 { 3 } else { 2 },
                self.force_tol,
                self.force_tol
            ),
        }
    }

    /// The deck text (deterministic: same description, same bytes).
    pub fn render(&self) -> String {
        let three = self.geometry.dimension() == 3;
        let (size, kind) = match self.geometry {
            Geometry::Slot { width, .. } => (width, "slot"),
            Geometry::Cylinder { diameter, .. } => (diameter, "cylinder"),
        };
        let up = if three { "z" } else { "y" };
        let grains = if three { "spheres" } else { "disks" };
        let n = self.insertions.len();
        let law_p = self.law.pair_args();
        let law_w = self.law.wall_args();
        let mut s = String::new();
        let mut l = |line: &str| {
            s.push_str(line);
            s.push('\n');
        };
        if three {
            l("# janssen LAMMPS deck: 3D sequential deposition in a cylinder, from a DEM scene (reverse Janssen effect).");
        } else {
            l("# janssen LAMMPS deck: 2D sequential deposition in a slot, from a DEM scene (reverse Janssen effect).");
        }
        l(&format!("# made by: {}", self.command));
        l(&format!(
            "# janssen version {}; scene '{}', seed {}",
            env!("CARGO_PKG_VERSION"),
            self.name,
            self.seed
        ));
        if three {
            l(&format!(
                "# cylinder: diameter D = {} (side wall zcylinder radius {}), floor zplane z = 0; {n} spheres",
                fmt_num(size),
                fmt_num(0.5 * size)
            ));
        } else {
            l(&format!(
                "# slot width W = {} (xplane walls at 0 and W), floor yplane y = 0; {n} disks",
                fmt_num(size)
            ));
        }
        if self.law.granular() {
            l(&format!(
                "# law: {} (grain-grain); walls: the same with mu_wall = {}; dt = {}",
                self.law.pair_lines().replace('\n', "; "),
                self.law.mu_wall,
                fmt_num(self.dt)
            ));
        } else {
            l(&format!(
                "# law: gran/hooke/history {law_p} (grain-grain), {law_w} (walls); dt = {}",
                fmt_num(self.dt)
            ));
        }
        l(&format!(
            "# protocol: insert {grains}{} at the engine's insertion positions, bottom {} above the pile top (max centre + {}), speed {} down; run until {} (checked every {} steps, at most {}){}",
            if self.chunk > 1 {
                format!(" {} at a time (stacked without overlap)", self.chunk)
            } else {
                String::new()
            },
            fmt_num(self.drop_height),
            fmt_num(self.r_max),
            fmt_num(self.speed),
            self.rule_text(),
            self.check_every,
            self.max_steps,
            if self.target_height > 0.0 {
                format!("; stop at the first record with top >= {}", fmt_num(self.target_height))
            } else {
                String::new()
            }
        ));
        l(&format!(
            "# record: JANSSEN_RECORD i n base_fz wall_fz top steps settled kepg x y mass (forces on the grains, + = up; top = max centre {up} + 0.5)"
        ));
        l("# run: lmp -in in.deposit   or   mpirun -np N lmp -in in.deposit");
        l("");
        l("units lj");
        l("atom_style sphere");
        if three {
            l("dimension 3");
            l("boundary f f f");
        } else {
            l("dimension 2");
            l("boundary f f p");
        }
        l("comm_modify vel yes");
        if three && self.column_decomposition {
            l("processors 1 1 *");
        }
        // Box: the container plus room for the column (1.3 σ² per grain of cross-section).
        let area = if three {
            std::f64::consts::PI * 0.25 * size * size
        } else {
            size
        };
        let d_mean = self
            .insertions
            .iter()
            .map(|g| g.diameter)
            .fold(0.0, f64::max)
            .max(1.0);
        let dim_f = if three { 3 } else { 2 };
        let mut fill = 1.3 * n as f64 * d_mean.powi(dim_f) / area;
        if self.target_height > 0.0 {
            // the pile stops near the target (it may overshoot while records stay unsettled)
            fill = fill.min(1.5 * self.target_height + 4.0);
        }
        let hi = fmt_num((fill.max(self.height) + self.drop_height + 4.0).ceil());
        if three {
            let h = fmt_num(0.5 * size + 1.0);
            l(&format!(
                "region box block -{h} {h} -{h} {h} -1 {hi} units box"
            ));
        } else {
            l(&format!(
                "region box block 0 {} -1 {hi} -0.5 0.5 units box",
                fmt_num(size)
            ));
        }
        l("create_box 1 box");
        l(&self.law.pair_lines());
        l(&format!("neighbor {} bin", fmt_num(self.skin)));
        l("neigh_modify delay 0 every 1 check yes");
        l(&format!("timestep {}", fmt_num(self.dt)));
        if three {
            l("fix integ all nve/sphere");
            l(&format!(
                "fix grav all gravity {} vector 0 0 -1",
                fmt_num(self.gravity)
            ));
            l(&self.law.wall_fix(
                "side",
                &format!("zcylinder {} contacts", fmt_num(0.5 * size)),
            ));
            l(&self.law.wall_fix("floor", "zplane 0.0 NULL contacts"));
            if self.column_decomposition {
                l(&format!(
                    "fix bal all balance {} 1.0 shift z 20 1.0",
                    self.check_every
                ));
            }
            l("compute base all reduce sum f_floor[4]");
            l("compute wallz all reduce sum f_side[4]");
        } else {
            l("fix integ all nve/sphere disc");
            l(&format!(
                "fix grav all gravity {} vector 0 -1 0",
                fmt_num(self.gravity)
            ));
            l(&self
                .law
                .wall_fix("side", &format!("xplane 0.0 {} contacts", fmt_num(size))));
            l(&self.law.wall_fix("floor", "yplane 0.0 NULL contacts"));
            l("fix 2d all enforce2d");
            l("compute base all reduce sum f_floor[3]");
            l("compute wallz all reduce sum f_side[3]");
        }
        l("compute ket all ke");
        l("compute ker all erotate/sphere");
        l("variable kepg equal (c_ket+c_ker)/(count(all)+(count(all)<1))");
        l("thermo_style custom step atoms v_kepg c_base c_wallz");
        l("thermo_modify norm no");
        l(&format!("thermo {}", self.check_every));
        let (eqv, eqt) = match self.rule {
            Equilibrium::MeanKe => ("v_kepg", self.ke_threshold),
            Equilibrium::TranslationalKe => {
                l("variable ketpg equal c_ket/(count(all)+(count(all)<1))");
                ("v_ketpg", self.ke_threshold)
            }
            Equilibrium::ForceBalance => {
                // every grain's |F|/(m g) and |T|/(m g R), F and T the totals at the end of
                // the step (pair, gravity, walls), as the engine's force_balance rule
                let g = fmt_num(self.gravity);
                l("compute tq all property/atom tqx tqy tqz radius");
                l(&format!(
                    "variable fr atom sqrt(fx*fx+fy*fy+fz*fz)/(mass*{g})"
                ));
                l(&format!(
                    "variable tr atom sqrt(c_tq[1]*c_tq[1]+c_tq[2]*c_tq[2]+c_tq[3]*c_tq[3])/(mass*{g}*c_tq[4])"
                ));
                l("compute frmax all reduce max v_fr");
                l("compute trmax all reduce max v_tr");
                l("variable imb equal (c_frmax>c_trmax)*c_frmax+(c_frmax<=c_trmax)*c_trmax");
                ("v_imb", self.force_tol)
            }
            Equilibrium::BackboneBalance => {
                // as force_balance over the grains with >= dimension contacts (grain-grain
                // from contact/atom, walls from the wall fixes' contact flags); any grain
                // touching nothing keeps the run going
                let g = fmt_num(self.gravity);
                let dim = if three { 3 } else { 2 };
                l("compute tq all property/atom tqx tqy tqz radius");
                l("compute cn all contact/atom");
                l("variable nc atom c_cn+f_side[1]+f_floor[1]");
                l(&format!(
                    "variable fr atom (v_nc>={dim})*sqrt(fx*fx+fy*fy+fz*fz)/(mass*{g})"
                ));
                l(&format!(
                    "variable tr atom (v_nc>={dim})*sqrt(c_tq[1]*c_tq[1]+c_tq[2]*c_tq[2]+c_tq[3]*c_tq[3])/(mass*{g}*c_tq[4])"
                ));
                l("variable free atom v_nc<1");
                l("compute frmax all reduce max v_fr");
                l("compute trmax all reduce max v_tr");
                l("compute nfree all reduce sum v_free");
                l("variable imb equal (c_frmax>c_trmax)*c_frmax+(c_frmax<=c_trmax)*c_trmax+1e30*(c_nfree>0)");
                ("v_imb", self.force_tol)
            }
            Equilibrium::BackboneAndNew | Equilibrium::BackboneAndNewAtRest => {
                // backbone_balance, with the grains of the present insertion (id > v_nb, the
                // count before it) held to balance whatever their contacts and, at rest, to
                // |v|/sqrt(g d) below the same tolerance
                let at_rest = self.rule == Equilibrium::BackboneAndNewAtRest;
                let g = fmt_num(self.gravity);
                let dim = if three { 3 } else { 2 };
                l("variable nb equal 0");
                l("compute tq all property/atom tqx tqy tqz radius");
                l("compute cn all contact/atom");
                l("variable nc atom c_cn+f_side[1]+f_floor[1]");
                l("variable new atom id>v_nb");
                l(&format!(
                    "variable fr atom ((v_nc>={dim})||v_new)*sqrt(fx*fx+fy*fy+fz*fz)/(mass*{g})"
                ));
                l(&format!(
                    "variable tr atom ((v_nc>={dim})||v_new)*sqrt(c_tq[1]*c_tq[1]+c_tq[2]*c_tq[2]+c_tq[3]*c_tq[3])/(mass*{g}*c_tq[4])"
                ));
                l("variable free atom v_nc<1");
                l("compute frmax all reduce max v_fr");
                l("compute trmax all reduce max v_tr");
                l("compute nfree all reduce sum v_free");
                l("variable imb1 equal (c_frmax>c_trmax)*c_frmax+(c_frmax<=c_trmax)*c_trmax");
                if at_rest {
                    l(&format!(
                        "variable vr atom v_new*sqrt(vx*vx+vy*vy+vz*vz)/sqrt({g}*2*c_tq[4])"
                    ));
                    l("compute vrmax all reduce max v_vr");
                    l("variable imb equal (v_imb1>c_vrmax)*v_imb1+(v_imb1<=c_vrmax)*c_vrmax+1e30*(c_nfree>0)");
                } else {
                    l("variable imb equal v_imb1+1e30*(c_nfree>0)");
                }
                ("v_imb", self.force_tol)
            }
        };
        l(&format!(
            "fix eq all halt {} {eqv} < {:e} error continue message no",
            self.check_every, eqt
        ));
        let rule = match self.rule {
            Equilibrium::MeanKe => String::new(),
            r => format!(" equilibrium={r} threshold={eqt:e}"),
        };
        l(&format!(
            "print \"JANSSEN_DECK geometry={kind} diameter={} height={} mu={} seed={} drop_height={} chunk={} ke_threshold={:e} check_every={} max_steps={}{rule}\"",
            fmt_num(size),
            fmt_num(self.height),
            fmt_num(self.law.mu),
            self.seed,
            fmt_num(self.drop_height),
            self.chunk,
            self.ke_threshold,
            self.check_every,
            self.max_steps
        ));
        let list = |f: &dyn Fn(&Insertion) -> f64| {
            self.insertions
                .iter()
                .map(|g| fmt_num(f(g)))
                .collect::<Vec<_>>()
                .join(" ")
        };
        // chunked decks: one unused value at the end of every list, so that no list runs out
        // inside a chunk (an exhausted `next` skips the command after it)
        let pad = if self.chunk > 1 { " 1" } else { "" };
        l(&format!("variable xs index {}{pad}", list(&|g| g.xy[0])));
        if three {
            l(&format!("variable ys index {}{pad}", list(&|g| g.xy[1])));
        }
        l(&format!("variable ds index {}{pad}", list(&|g| g.diameter)));
        l(&format!("variable ms index {}{pad}", list(&|g| g.mass)));
        let create = |l: &mut dyn FnMut(&str)| {
            if three {
                l("  create_atoms 1 single ${xs} ${ys} ${h} units box");
            } else {
                l("  create_atoms 1 single ${xs} ${h} 0.0 units box");
            }
            l("  variable nid equal $(count(all))");
            l("  set atom ${nid} diameter ${ds} mass ${ms}");
            if self.speed != 0.0 {
                l(&format!(
                    "  set atom ${{nid}} v{up} {}",
                    fmt_num(-self.speed)
                ));
            }
        };
        let chunks = n.div_ceil(self.chunk.max(1));
        let mark_new = |l: &mut dyn FnMut(&str)| {
            if matches!(
                self.rule,
                Equilibrium::BackboneAndNew | Equilibrium::BackboneAndNewAtRest
            ) {
                l("  variable nb equal $(count(all))");
            }
        };
        if self.chunk <= 1 {
            l("label loop");
            l(&format!("variable i loop {n}"));
            l(&format!(
                "  variable h equal $((count(all)>0)*(bound(all,{up}max)+{})+{}+0.5*v_ds:%.17g)",
                fmt_num(self.r_max),
                fmt_num(self.drop_height)
            ));
            mark_new(&mut l);
            create(&mut l);
        } else {
            // per chunk: the base (pile top + drop height) once, then each grain at its
            // offset above it (the engine's chunk_offsets), one `next` for all lists
            l(&format!("variable os index {}{pad}", list(&|g| g.offset)));
            let sizes: Vec<String> = (0..chunks)
                .map(|c| (self.chunk.min(n - c * self.chunk)).to_string())
                .collect();
            l(&format!("variable ks index {}{pad}", sizes.join(" ")));
            l("label loop");
            l(&format!("variable i loop {chunks}"));
            l(&format!(
                "  variable base equal $((count(all)>0)*(bound(all,{up}max)+{})+{}:%.17g)",
                fmt_num(self.r_max),
                fmt_num(self.drop_height)
            ));
            mark_new(&mut l);
            l("  variable j loop ${ks}");
            l("  label grain");
            l("  variable h equal $(v_base+v_os:%.17g)");
            create(&mut l);
            l(&format!(
                "  next xs{} ds ms os",
                if three { " ys" } else { "" }
            ));
            l("  next j");
            l("  jump SELF grain");
        }
        l("  variable t0 equal $(step)");
        l(&format!("  run {}", self.max_steps));
        l("  variable steps equal $(step-v_t0)");
        l(&format!(
            "  variable top equal $(bound(all,{up}max)+0.5:%.10f)"
        ));
        l(&format!("  variable settled equal $({eqv}<{eqt:e})"));
        let y = if three { "${ys}" } else { "${h}" };
        l(&format!("  print \"JANSSEN_RECORD i=${{i}} n=$(count(all)) base_fz=$(c_base:%.12g) wall_fz=$(c_wallz:%.12g) top=${{top}} steps=${{steps}} settled=${{settled}} kepg=$(v_kepg:%.4e) x=${{xs}} y={y} mass=$(mass(all):%.12g)\""));
        if self.target_height > 0.0 {
            l(&format!(
                "  if \"${{top}} >= {}\" then \"jump SELF done\"",
                fmt_num(self.target_height)
            ));
        }
        if self.chunk <= 1 {
            l("  next xs");
            if three {
                l("  next ys");
            }
            l("  next ds");
            l("  next ms");
        } else {
            l("  next ks");
        }
        l("next i");
        l("jump SELF loop");
        l("label done");
        l(&format!(
            "print \"JANSSEN_DONE n=$(count(all)) top=$(bound(all,{up}max)+0.5:%.10f) step=$(step)\""
        ));
        s
    }
}

/// Writes `dir/in.deposit` for a deposit scene of either dimension; returns its path and the
/// number of grains it lists.
pub fn write(
    scene: &Scene,
    dir: &Path,
    command: &str,
    column_decomposition: bool,
) -> Result<(PathBuf, usize)> {
    let deck = match scene.dimension {
        Dimension::Two => DepositDeck::from_scene::<Two>(scene, command, false)?,
        Dimension::Three => DepositDeck::from_scene::<Three>(scene, command, column_decomposition)?,
    };
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let path = dir.join("in.deposit");
    crate::io::write_atomic(&path, deck.render().as_bytes())?;
    Ok((path, deck.insertions.len()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small(three: bool) -> DepositDeck {
        let geometry = if three {
            Geometry::Cylinder {
                diameter: 4.0,
                side_walls: true,
                bottom: true,
            }
        } else {
            Geometry::Slot {
                width: 5.0,
                side_walls: true,
                bottom: true,
            }
        };
        let m = if three {
            super::super::rundeck::sphere_mass(0.5, 6.0 / std::f64::consts::PI)
        } else {
            1.0
        };
        DepositDeck {
            name: "t".into(),
            seed: 3,
            command: "test".into(),
            geometry,
            law: Law::silbert(0.2),
            dt: 1e-4,
            skin: 0.1,
            gravity: 1.0,
            insertions: [[0.3, -0.7], [-1.1, 0.2], [0.05, 1.2], [0.9, 0.9]]
                .iter()
                .map(|&xy| Insertion {
                    xy: if three { xy } else { [xy[0] + 2.5, 0.0] },
                    diameter: 1.0,
                    mass: m,
                    offset: 0.5,
                })
                .collect(),
            drop_height: 0.0,
            speed: 0.0,
            r_max: 0.5,
            ke_threshold: 1e-8,
            rule: Equilibrium::MeanKe,
            force_tol: 0.0,
            chunk: 1,
            check_every: 1000,
            max_steps: 30000,
            target_height: 0.0,
            height: 3.0,
            column_decomposition: three,
        }
    }

    #[test]
    fn three_dimensional_deck_inserts_the_given_grains_in_a_cylinder() {
        let t = small(true).render();
        assert_eq!(t, small(true).render());
        for must in [
            "dimension 3",
            "zcylinder 2 contacts",
            "zplane 0.0 NULL contacts",
            "fix integ all nve/sphere\n",
            "compute base all reduce sum f_floor[4]",
            "variable xs index 0.3 -1.1 0.05 0.9\n",
            "variable ys index -0.7 0.2 1.2 0.9\n",
            "create_atoms 1 single ${xs} ${ys} ${h} units box",
            "processors 1 1 *",
            "fix bal all balance 1000 1.0 shift z 20 1.0",
            "JANSSEN_DECK geometry=cylinder diameter=4 ",
        ] {
            assert!(t.contains(must), "3D deck lacks {must}:\n{t}");
        }
        assert!(!t.contains("enforce2d") && !t.contains("jump SELF done\""));
    }

    #[test]
    fn two_dimensional_deck_keeps_the_slot_fixes() {
        let t = small(false).render();
        for must in [
            "dimension 2",
            "xplane 0.0 5 contacts",
            "yplane 0.0 NULL contacts",
            "nve/sphere disc",
            "enforce2d",
            "variable ds index",
            "compute base all reduce sum f_floor[3]",
        ] {
            assert!(t.contains(must), "2D deck lacks {must}");
        }
        assert!(!t.contains("processors") && !t.contains("variable ys"));
    }
}
