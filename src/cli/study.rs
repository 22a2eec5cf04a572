//! `janssen study SCENE --out DIR`: the studies, one command per scene (2D, and the 3D wedge
//! test with `--seeds`). What it does
//! follows from the scene:
//!
//! - `add-one` without friction: the wedge test (FIRE), `wedge.csv`, `summary.json` with the
//!   automatic finding, `wedge.svg` (displacements magnified by a power of ten);
//! - `add-one` with friction: the rotation study (dynamics with shear history),
//!   `protocol.n_insert` successive additions (the first at `add_x`, the others at random x),
//!   `rotation.csv`, `summary.json`, `rotation.svg`;
//! - `deposit`: `janssen simulate` into DIR, then the run's metrics (`metrics.json`);
//! - a width-sweep folder instead of a scene: closing the loop — per width the seed-averaged
//!   readings, φ and n_c; σ n_c = 2a/(1 + bσ/W) fitted; the continuum model (slot) fitted per
//!   width through the fit toolkit ([`FitJob`], φ, a, b fixed at the measured values);
//!   `fits.csv` + reports.

use janssen::analysis::{rotation, wedge};
use janssen::continuum::Geometry;
use janssen::dem::engine::Engine;
use janssen::dem::profiles;
use janssen::dem::protocols::add_one::AddOne;
use janssen::dem::protocols::deposit::insertion_rng;
use janssen::dem::protocols::{not_converged, Guard, RelaxParams};
use janssen::dem::scene::Scene;
use janssen::error::{Error, Result};
use janssen::fit::job::FitJob;
use janssen::fit::problem::Choices;
use janssen::io::write_atomic;
use rand::Rng;
use std::path::PathBuf;

/// Arguments of `janssen study`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scene file: models/scenes/wedge.toml or wedge3d.toml (3D wedge test), rotation.toml,
    /// deposit.toml (2D; 3D depositions run with `janssen simulate` or `sweep`); or a
    /// width-sweep folder (closing the loop).
    pub scene: PathBuf,
    /// Output folder (created if missing; checked before any work).
    #[arg(long)]
    pub out: PathBuf,
    /// With the data folder (data/dem2d) as SCENE: rebuild every study figure into --out.
    #[arg(long)]
    pub figures: bool,
    /// Override a scene value (as in `simulate --set`), repeatable.
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
    /// 3D wedge scenes: packings to test, seeds `seed`, `seed + 1`, … (one table each).
    #[arg(long, default_value_t = 1)]
    pub seeds: u64,
    /// Deposition studies: replace a finished or killed run in --out instead of refusing it
    /// (a killed run is otherwise resumed from its checkpoint).
    #[arg(long)]
    pub force: bool,
}

/// Smallest upward displacement that counts as a rise in the wedge finding [σ]; the FIRE
/// residual makes the displacement error ~1e-12σ (see wedge.toml).
pub const RISE_THRESHOLD: f64 = 1e-8;

/// Runs `janssen study`.
pub fn run(args: Args, quiet: bool) -> Result<()> {
    janssen::io::output::check_dir_path("--out", &args.out)?;
    if args.figures {
        let made = if args.scene.join("packings.csv").exists() {
            janssen::plot::wedge3d::wedge3d_figures(&args.scene, &args.out)?
        } else {
            janssen::plot::studies::study_figures(&args.scene, &args.out)?
        };
        if !quiet {
            for p in made {
                println!("wrote {}", p.display());
            }
        }
        return Ok(());
    }
    if args.scene.is_dir() {
        return run_closing(&args, quiet);
    }
    let scene = Scene::load(&args.scene, &args.set)?;
    use janssen::dem::scene::ProtocolKind;
    let wedge3d = scene.protocol.kind == ProtocolKind::AddOne
        && !scene.effects.friction
        && !scene.effects.wall_friction
        && scene.dimension == janssen::dem::Dimension::Three;
    if args.seeds != 1 && !wedge3d {
        return Err(Error::input(
            "--seeds",
            format!("--seeds {} applies to 3D wedge scenes only", args.seeds),
            "use janssen sweep for several seeds of other scenes, or models/scenes/wedge3d.toml",
        ));
    }
    std::fs::create_dir_all(&args.out).map_err(|e| Error::io(&args.out, e))?;
    match scene.protocol.kind {
        ProtocolKind::AddOne if wedge3d => run_wedge3d(&scene, &args, quiet),
        ProtocolKind::AddOne if !scene.effects.friction && !scene.effects.wall_friction => {
            run_wedge(&scene, &args)
        }
        ProtocolKind::AddOne => run_rotation(&scene, &args),
        ProtocolKind::Deposit => run_deposit(&scene, &args, quiet),
        k => Err(Error::input(
            "protocol.kind",
            format!("janssen study has no study for protocol '{k}'"),
            "use a scene with protocol.kind = \"add-one\" (wedge, rotation) or \"deposit\"",
        )),
    }
}

fn run_wedge(scene: &Scene, args: &Args) -> Result<()> {
    let mut eng = Engine::from_scene(scene)?;
    let mut guard = Guard::from_scene(scene);
    let p = RelaxParams::from_scene(scene);
    let a = AddOne::from_scene(scene);
    let (res, f) = wedge::wedge_test(&mut eng, &mut guard, &p, &a, RISE_THRESHOLD)?;
    for r in [&res.before, &res.after] {
        if !r.converged {
            return Err(not_converged(r, "FIRE"));
        }
    }
    let k = eng.n() - 1;
    let added = (eng.x[k], eng.y[k], eng.radius[k]);
    write_atomic(
        args.out.join("wedge.csv"),
        wedge::csv(&f, added, eng.walls.width).as_bytes(),
    )?;
    let summary = serde_json::json!({
        "study": "wedge",
        "simulated": "2D DEM, frictionless, FIRE",
        "scene": scene.name,
        "seed": scene.seed,
        "width_sigma": eng.walls.width,
        "disks": f.disks.len(),
        "added_disk": f.added,
        "added_at": [added.0, added.1],
        "wall_disks": f.wall_disks,
        "rise_threshold_sigma": f.threshold,
        "max_displacement_sigma": f.max_displacement,
        "fire_residual_before_Mg": f.residual_before,
        "fire_residual_after_Mg": f.residual_after,
        "displacement_error_sigma": f.residual_after.max(f.residual_before) / scene.material.kn,
        "risen": f.risen,
        "finding": finding_text(&f),
    });
    write_atomic(
        args.out.join("summary.json"),
        serde_json::to_string_pretty(&summary)
            .unwrap_or_default()
            .as_bytes(),
    )?;
    janssen::plot::studies::wedge_figure(&args.out.join("wedge.csv"), &args.out.join("wedge.svg"))?;
    println!("{}", finding_text(&f));
    println!(
        "  FIRE residual {:.1e} Mg → displacement error ≈ {:.0e} σ; wrote {}",
        f.residual_after.max(f.residual_before),
        f.residual_after.max(f.residual_before) / scene.material.kn,
        args.out.display()
    );
    Ok(())
}

/// The 3D wedge test over `--seeds` packings: `seedS.csv` per packing, `packings.csv`,
/// `summary.json` and `wedge3d.svg` (the packing with the largest elastic rise).
fn run_wedge3d(scene: &Scene, args: &Args, quiet: bool) -> Result<()> {
    use janssen::analysis::wedge3d;
    let mut runs = vec![];
    for s in scene.seed..scene.seed + args.seeds.max(1) {
        let r = wedge3d::run_packing(scene, s, wedge3d::RISE_THRESHOLD)?;
        if !quiet {
            let top = r.finding.risen.first();
            println!(
                "seed {s}: {} of {} wall spheres rose (largest {:.3} ×1e-5 σ at {:.2} σ depth), max displacement {:.2e} σ{}, noise {:.1e} σ, {:.1} s",
                r.finding.risen.len(),
                r.finding.wall_grains,
                top.map(|t| 1e5 * t.dy).unwrap_or(0.0),
                top.map(|t| t.depth).unwrap_or(f64::NAN),
                r.finding.max_displacement,
                if r.finding.rearranged() { " (rearranged)" } else { "" },
                r.finding.noise,
                r.seconds
            );
        }
        runs.push(r);
    }
    let sum = wedge3d::write_study(scene, &runs, &args.out)?;
    janssen::plot::wedge3d::wedge3d_figures(&args.out, &args.out)?;
    let g = |k: &str, q: &str| sum[k][q].as_f64().unwrap_or(f64::NAN);
    println!(
        "wedge3d: {} packings ({} rearranged): a wall sphere rose in {:.0} % ({:.0} % of the elastic ones), {:.1} risen per addition, largest rise {:.3} ×1e-5 σ; wedge found in {:.0} %; {:.1} s per packing; wrote {}",
        runs.len(),
        sum["rearranged_packings"],
        100.0 * g("all", "fraction_with_risen_wall_sphere"),
        100.0 * g("elastic", "fraction_with_risen_wall_sphere"),
        g("all", "mean_risen_per_addition"),
        g("all", "largest_rise_e5"),
        100.0 * g("all", "fraction_with_wedge"),
        sum["seconds_per_packing_mean"].as_f64().unwrap_or(0.0),
        args.out.display()
    );
    Ok(())
}

fn finding_text(f: &wedge::WedgeFinding) -> String {
    if f.risen.is_empty() {
        return format!(
            "wedge: none of the {} wall-touching disks rose after disk {} was added",
            f.wall_disks, f.added
        );
    }
    let parts: Vec<String> = f
        .risen
        .iter()
        .map(|r| {
            let w = match r.wedge {
                Some(c) => format!(
                    "wedge disk {c} (moved {:.2e} σ outward, pushes it up with {:.3} Mg)",
                    r.wedge_outward, r.wedge_push_up
                ),
                None => "no wedge found".into(),
            };
            format!(
                "disk {} ({} wall, {:.1} σ below the top) rose {:.2e} σ — {w}",
                r.disk, r.wall, r.depth, r.dy
            )
        })
        .collect();
    format!(
        "wedge: added disk {}; {} of {} wall-touching disks rose:\n  {}",
        f.added,
        f.risen.len(),
        f.wall_disks,
        parts.join("\n  ")
    )
}

fn run_rotation(scene: &Scene, args: &Args) -> Result<()> {
    let mut eng = Engine::from_scene(scene)?;
    let mut guard = Guard::from_scene(scene);
    let p = RelaxParams::from_scene(scene);
    let settle = rotation::settle(&mut eng, &mut guard, &p)?;
    let pr = &scene.protocol;
    let mut rows = vec![];
    let mut reports = vec![settle];
    let w = eng.walls.width;
    for k in 0..pr.n_insert.max(1) {
        let d = pr.add_diameter;
        let x = if k == 0 {
            pr.add_x
        } else {
            let mut rng = insertion_rng(scene.seed, k);
            0.5 * d + (w - d) * rng.gen::<f64>()
        };
        let (rep, r) =
            rotation::add_and_decompose(&mut eng, &mut guard, &p, x, d, pr.drop_height, k + 1)?;
        reports.push(rep);
        rows.extend(r);
    }
    let f = rotation::summarise(&rows);
    write_atomic(
        args.out.join("rotation.csv"),
        rotation::csv(&rows).as_bytes(),
    )?;
    let unconverged = reports.iter().filter(|r| !r.converged).count();
    let summary = serde_json::json!({
        "study": "rotation",
        "simulated": "2D DEM, frictional (shear history), damped dynamics",
        "scene": scene.name,
        "seed": scene.seed,
        "width_sigma": w,
        "mu": scene.material.mu,
        "mu_wall": scene.material.mu_wall(),
        "additions": pr.n_insert.max(1),
        "relaxations_not_converged": unconverged,
        "finding": f,
    });
    write_atomic(
        args.out.join("summary.json"),
        serde_json::to_string_pretty(&summary)
            .unwrap_or_default()
            .as_bytes(),
    )?;
    janssen::plot::studies::rotation_figure(
        &args.out.join("rotation.csv"),
        &args.out.join("rotation.svg"),
    )?;
    println!(
        "rotation: {} persisting wall contacts over {} additions; rotation dominates in {} ({:.0} %)",
        f.contacts,
        pr.n_insert.max(1),
        f.rotation_dominated,
        100.0 * f.rotation_fraction
    );
    println!(
        "  contacts that never opened during their relaxation: {}, rotation-dominated in {}",
        f.continuous, f.continuous_rotation_dominated
    );
    println!(
        "  friction turned compressive (down on the disk) in {}, turned supportive in {}; {} more compressive than before; {} compressive after",
        f.turned_compressive, f.turned_supportive, f.more_compressive, f.compressive_after
    );
    println!(
        "  within 5σ of the top: {} contacts, {} rotation-dominated, {} turned compressive; wrote {}",
        f.near_top_contacts,
        f.near_top_rotation_dominated,
        f.near_top_turned_compressive,
        args.out.display()
    );
    Ok(())
}

fn run_deposit(scene: &Scene, args: &Args, quiet: bool) -> Result<()> {
    let rep = janssen::dem::simulate::simulate(
        scene,
        &janssen::dem::simulate::SimOptions {
            out: args.out.clone(),
            resume: !args.force && args.out.join("checkpoint.bin").exists(),
            force: args.force,
            threads: 1,
            quiet,
            checkpoint: Default::default(),
        },
    )?;
    for l in &rep.lines {
        println!("{l}");
    }
    let m = janssen::dem::metrics::run_metrics(&args.out)?;
    write_atomic(args.out.join("metrics.json"), m.to_json().as_bytes())?;
    let wall = profiles::read_wall_contacts(&args.out.join("deposit_wall_contacts.csv"))?;
    let last = profiles::last_state(&wall);
    let fw = profiles::bin_profile(
        &last.iter().map(|r| (r.depth, r.f_t)).collect::<Vec<_>>(),
        2.0,
    );
    println!(
        "deposit: W = {} σ, {} disks to {:.1} σ, {:.0} steps per insertion ({:.0} % capped), max of binned m_a/m {:.4} at h = {:.1} σ, final m_a/m {:.4}, n_c = {:.3}/σ",
        m.width,
        m.n_insert,
        m.final_height,
        m.steps_per_insertion,
        100.0 * m.capped_fraction,
        m.max_ratio,
        m.h_at_max,
        m.final_ratio,
        m.n_c
    );
    let s: Vec<String> = fw
        .iter()
        .take(8)
        .map(|b| format!("{:.0}σ:{:+.3}", b.center, b.mean))
        .collect();
    println!(
        "  <F_w> [Mg] vs depth (2σ bins, final pile): {}",
        s.join(" ")
    );
    Ok(())
}

/// `x` to 6 decimals (the values the fits are fixed at, as the reports print them).
fn round6(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

fn run_closing(args: &Args, quiet: bool) -> Result<()> {
    use janssen::analysis::closing;
    use janssen::dem::metrics;
    let sweep = &args.scene;
    let out = &args.out;
    let ws = closing::widths(sweep)?;
    let mut nc_pts = vec![];
    let mut per_w = vec![];
    for &w in &ws {
        let runs = closing::runs_of_width(sweep, w)?;
        let ms: Vec<metrics::RunMetrics> = runs
            .iter()
            .map(|r| metrics::run_metrics(r))
            .collect::<Result<_>>()?;
        let (nc, nc_sd) = metrics::mean_std(&ms.iter().map(|m| m.n_c).collect::<Vec<_>>());
        let (rows, phi) = closing::averaged_readings(&runs)?;
        let file = out.join(format!("readings-W={w}.csv"));
        write_atomic(
            &file,
            closing::readings_csv(w, &rows, runs.len()).as_bytes(),
        )?;
        // n_c = wall contacts / pile height includes the sparser top layers, so only the
        // equally tall columns (≥ 25σ) enter the n_c(W) fit.
        let (hmean, _) = metrics::mean_std(&ms.iter().map(|m| m.final_height).collect::<Vec<_>>());
        if hmean >= 25.0 {
            nc_pts.push((w, nc));
        }
        per_w.push((w, runs.len(), phi, nc, nc_sd, file));
    }
    let (a, b, sa, sb) = closing::fit_nc(&nc_pts);
    let nc_json = serde_json::json!({
        "simulated": "2D DEM width sweep",
        "law": "sigma n_c = 2a/(1 + b sigma/W)",
        "fitted_widths": nc_pts.iter().map(|p| p.0).collect::<Vec<_>>(),
        "note": "n_c = side-wall contacts of the final pile / its height; only columns >= 25 sigma tall are fitted (shorter ones have a larger share of sparse top layers)",
        "a": a, "a_se": sa, "b": b, "b_se": sb,
        "points": per_w.iter().map(|p| serde_json::json!({"width": p.0, "seeds": p.1, "n_c": p.3, "n_c_std": p.4, "phi": p.2})).collect::<Vec<_>>(),
    });
    write_atomic(
        out.join("nc_fit.json"),
        serde_json::to_string_pretty(&nc_json)
            .unwrap_or_default()
            .as_bytes(),
    )?;
    println!("n_c(W): a = {a:.4} ± {sa:.4}, b = {b:.4} ± {sb:.4} (σ n_c = 2a/(1 + bσ/W))");
    let names = ["xi", "h_a", "h_star", "f_c", "k"];
    let mut csv = String::from("# continuum model (slot) fitted to the seed-averaged 2D DEM depositions (simulated); phi, a, b fixed at the measured values; weighted by the standard error across seeds per 1σ bin (absolute errors)\nwidth_sigma,seeds,phi,n_c,xi,xi_se,h_a,h_a_se,h_star,h_star_se,f_c,f_c_se,k,k_se,h_d,h_d_se,excess,excess_se,reduced_chi2\n");
    for (w, seeds, phi, nc, _, file) in &per_w {
        let job = FitJob {
            files: vec![file.clone()],
            geometry: Some(Geometry::Slot),
            choices: Choices {
                fix: vec![
                    ("phi".into(), Some(round6(*phi))),
                    ("a".into(), Some(round6(a))),
                    ("b".into(), Some(round6(b))),
                ],
                ..Choices::default()
            },
            ..FitJob::default()
        };
        let run = match job.run() {
            Ok(r) => r,
            Err(e) => {
                eprintln!("note: fit at W = {w} failed: {e}");
                continue;
            }
        };
        let rep = run.report(run.seconds);
        write_atomic(
            out.join(format!("fit-W={w}.json")),
            serde_json::to_string_pretty(&rep)
                .map_err(|e| Error::runtime(e.to_string()))?
                .as_bytes(),
        )?;
        write_atomic(
            out.join(format!("fit-curve-W={w}.csv")),
            run.curves_csv()?.as_bytes(),
        )?;
        // A quantity that does not exist (h_d when m_a/m never returns to 1) or an error that
        // cannot be propagated is an empty cell, not a number.
        let cell = |v: Option<f64>| v.map(|x| format!("{x:.6e}")).unwrap_or_default();
        let series = run.readings.series[0].name.clone();
        let mut row = format!("{w},{seeds},{phi:.5},{nc:.5}");
        for n in names {
            let e = run.estimate(n, Some(&series));
            row.push_str(&format!(
                ",{},{}",
                cell(e.map(|x| x.0)),
                cell(e.map(|x| x.1))
            ));
        }
        for n in ["h_d", "excess"] {
            let d = run.derived(n, &series);
            row.push_str(&format!(
                ",{},{}",
                cell(d.map(|x| x.0)),
                cell(d.and_then(|x| x.1))
            ));
        }
        row.push_str(&format!(",{:.4}", run.main_fit().reduced_chi2));
        println!("W = {w}: {row}");
        csv.push_str(&row);
        csv.push('\n');
    }
    write_atomic(out.join("fits.csv"), csv.as_bytes())?;
    if !quiet {
        println!("wrote {}", out.join("fits.csv").display());
    }
    Ok(())
}
