//! 2D sequential-deposition decks from a DEM `deposit` scene, so a 2D deposition can be rerun in
//! LAMMPS (and, with `mpirun`, at scale). Same law, walls, gravity and integrator as
//! [`crate::dem::Engine`] (`gran/hooke/history` dampflag 1, `fix wall/gran ... xplane 0 W` and
//! `yplane 0 NULL` with `contacts`, `fix nve/sphere disc`, `fix enforce2d`), and the *same
//! insertion sequence*: each disk's diameter and x come from the engine's own insertion RNG
//! ([`crate::dem::protocols::deposit::insertion_rng`]), written into the deck as index
//! variables. The relaxation criterion is the scene's KE per disk (checked every
//! `protocol.check_every` steps, at most `protocol.max_steps`); the pile top in LAMMPS is the
//! highest disk centre plus the largest radius (the engine uses max(y + r): the drop gap can be
//! up to the polydispersity larger). The log has the same `JANSSEN_DECK` / `JANSSEN_RECORD`
//! lines as the 3D decks (with `geometry=slot` and the total disk `mass=`), so
//! `janssen lammps ingest` reads it unchanged. Dynamics agree with `janssen simulate` only
//! statistically (chaotic piles amplify round-off; see `tests/dem_matches_lammps_binary.rs`).

use crate::dem::protocols::deposit::{insertion_rng, DepositParams};
use crate::dem::Scene;
use crate::error::{Error, Result};
use crate::lammps::deck3d::fmt_num;
use rand::Rng;
use std::path::{Path, PathBuf};

/// The deck text for a `deposit` scene; `command` is recorded in the header.
pub fn render(scene: &Scene, command: &str) -> Result<String> {
    let loc = |k: &str| format!("scene {}: {k}", scene.name);
    if scene.protocol.kind != crate::dem::scene::ProtocolKind::Deposit {
        return Err(Error::input(
            loc("protocol.kind"),
            format!("'{}' is not a deposit protocol", scene.protocol.kind),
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
    let n0 = crate::dem::Engine::from_scene(scene)?.n();
    if n0 > 0 {
        return Err(Error::input(
            loc("particles"),
            format!("the scene starts with {n0} disks; deposition decks start from an empty slot"),
            "remove [[particles]] / set generator.n = 0, or use `janssen lammps deck --scene` on a run scene",
        ));
    }
    let m = &scene.material;
    let kn = m.kn;
    let kt = m.kt.unwrap_or(2.0 / 7.0 * kn);
    let (gn, gt) = if scene.effects.damping {
        (m.gamma_n, m.gamma_t.unwrap_or(m.gamma_n / 2.0))
    } else {
        (0.0, 0.0)
    };
    let mu = if scene.effects.friction { m.mu } else { 0.0 };
    let mu_w = if scene.effects.wall_friction {
        m.mu_wall.unwrap_or(m.mu)
    } else {
        0.0
    };
    let law = |mu: f64| {
        format!(
            "{} {} {} {} {} 1",
            fmt_num(kn),
            fmt_num(kt),
            fmt_num(gn),
            fmt_num(gt),
            fmt_num(mu)
        )
    };
    let p = DepositParams::from_scene(scene);
    let w = scene.container.width;
    let (mut xs, mut ds) = (Vec::new(), Vec::new());
    for n in 0..p.n_insert {
        // Exactly the engine's `deposit::insert`.
        let mut rng = insertion_rng(p.seed, n);
        let u: f64 = rng.gen();
        let v: f64 = rng.gen();
        let d = p.diameter * (1.0 + p.polydispersity * (2.0 * u - 1.0));
        let x = if p.center {
            0.5 * w
        } else {
            0.5 * d + (w - d) * v
        };
        xs.push(format!("{x:.12}"));
        ds.push(format!("{d:.12}"));
    }
    let r_max = 0.5 * p.diameter * (1.0 + p.polydispersity);
    let height_est = 1.3 * p.n_insert as f64 * p.diameter * p.diameter / w + 4.0;
    let yhi = fmt_num((height_est + p.drop_height + 4.0).ceil());
    let mut s = String::new();
    let mut l = |line: &str| {
        s.push_str(line);
        s.push('\n');
    };
    l("# janssen LAMMPS deck: 2D sequential deposition in a slot, from a DEM scene (reverse Janssen effect).");
    l(&format!("# made by: {command}"));
    l(&format!(
        "# janssen version {}; scene '{}', seed {}",
        env!("CARGO_PKG_VERSION"),
        scene.name,
        scene.seed
    ));
    l(&format!(
        "# slot width W = {} (xplane walls at 0 and W), floor yplane y = 0; {} disks, diameters {}·[1 ± {}], areal density {}",
        fmt_num(w), p.n_insert, fmt_num(p.diameter), fmt_num(p.polydispersity), fmt_num(m.density)
    ));
    l(&format!(
        "# law: gran/hooke/history {} (disk-disk), {} (walls); dt = {}",
        law(mu),
        law(mu_w),
        fmt_num(scene.integrator.dt)
    ));
    l(&format!(
        "# protocol: insert at x from the engine's insertion RNG, bottom {} above the pile top (max centre + {}), speed {} down; run until KE per disk < {} (checked every {} steps, at most {})",
        fmt_num(p.drop_height), fmt_num(r_max), fmt_num(p.speed), scene.protocol.ke_per_disk, scene.protocol.check_every, scene.protocol.max_steps
    ));
    l("# record: JANSSEN_RECORD i n base_fz wall_fz top steps settled kepg x y mass (forces on the disks, + = up; top = max centre y + 0.5)");
    l("# run: lmp -in in.deposit   or   mpirun -np N lmp -in in.deposit");
    l("");
    l("units lj");
    l("atom_style sphere");
    l("dimension 2");
    l("boundary f f p");
    l("comm_modify vel yes");
    l(&format!(
        "region box block 0 {} -1 {yhi} -0.5 0.5 units box",
        fmt_num(w)
    ));
    l("create_box 1 box");
    l(&format!("pair_style gran/hooke/history {}", law(mu)));
    l("pair_coeff * *");
    l(&format!("neighbor {} bin", fmt_num(scene.integrator.skin)));
    l("neigh_modify delay 0 every 1 check yes");
    l(&format!("timestep {}", fmt_num(scene.integrator.dt)));
    l("fix integ all nve/sphere disc");
    l("fix grav all gravity 1.0 vector 0 -1 0");
    l(&format!(
        "fix side all wall/gran hooke/history {} xplane 0.0 {} contacts",
        law(mu_w),
        fmt_num(w)
    ));
    l(&format!(
        "fix floor all wall/gran hooke/history {} yplane 0.0 NULL contacts",
        law(mu_w)
    ));
    l("fix 2d all enforce2d");
    l("compute base all reduce sum f_floor[3]");
    l("compute wally all reduce sum f_side[3]");
    l("compute ket all ke");
    l("compute ker all erotate/sphere");
    l("variable kepg equal (c_ket+c_ker)/(count(all)+(count(all)<1))");
    l("thermo_style custom step atoms v_kepg c_base c_wally");
    l("thermo_modify norm no");
    l(&format!("thermo {}", scene.protocol.check_every));
    l(&format!(
        "fix eq all halt {} v_kepg < {:e} error continue message no",
        scene.protocol.check_every, scene.protocol.ke_per_disk
    ));
    l(&format!(
        "print \"JANSSEN_DECK geometry=slot diameter={} height={} mu={} seed={} drop_height={} chunk=1 ke_threshold={:e} check_every={} max_steps={}\"",
        fmt_num(w), fmt_num(height_est), fmt_num(mu), scene.seed, fmt_num(p.drop_height), scene.protocol.ke_per_disk, scene.protocol.check_every, scene.protocol.max_steps
    ));
    l(&format!("variable xs index {}", xs.join(" ")));
    l(&format!("variable ds index {}", ds.join(" ")));
    l("label loop");
    l(&format!("variable i loop {}", p.n_insert));
    l(&format!(
        "  variable yi equal $((count(all)>0)*(bound(all,ymax)+{})+{}+0.5*v_ds:%.12f)",
        fmt_num(r_max),
        fmt_num(p.drop_height)
    ));
    l("  create_atoms 1 single ${xs} ${yi} 0.0 units box");
    l("  variable nid equal $(count(all))");
    l(&format!(
        "  set atom ${{nid}} diameter ${{ds}} mass $({}*PI*v_ds*v_ds/4:%.15g)",
        fmt_num(m.density)
    ));
    if p.speed != 0.0 {
        l(&format!("  set atom ${{nid}} vy {}", fmt_num(-p.speed)));
    }
    l("  variable t0 equal $(step)");
    l(&format!("  run {}", scene.protocol.max_steps));
    l("  variable steps equal $(step-v_t0)");
    l("  variable top equal $(bound(all,ymax)+0.5:%.10f)");
    l(&format!(
        "  variable settled equal $(v_kepg<{:e})",
        scene.protocol.ke_per_disk
    ));
    l("  print \"JANSSEN_RECORD i=${i} n=$(count(all)) base_fz=$(c_base:%.12g) wall_fz=$(c_wally:%.12g) top=${top} steps=${steps} settled=${settled} kepg=$(v_kepg:%.4e) x=${xs} y=${yi} mass=$(mass(all):%.12g)\"");
    l("  next xs");
    l("  next ds");
    l("next i");
    l("jump SELF loop");
    l("print \"JANSSEN_DONE n=$(count(all)) top=$(bound(all,ymax)+0.5:%.10f) step=$(step)\"");
    Ok(s)
}

/// Writes `dir/in.deposit` for a deposit scene; returns its path.
pub fn write(scene: &Scene, dir: &Path, command: &str) -> Result<PathBuf> {
    let text = render(scene, command)?;
    let path = dir.join("in.deposit");
    crate::io::write_atomic(&path, text.as_bytes())?;
    Ok(path)
}
