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
//!   width through the fit toolkit (φ, a, b fixed at the measured values); `fits.csv` +
//!   reports.
//!
//! The studies are library calls ([`janssen::analysis::study2d`], [`janssen::analysis::wedge3d`]);
//! this file parses, calls, draws the figure and prints.

use janssen::analysis::study2d;
use janssen::analysis::wedge;
use janssen::dem::scene::Scene;
use janssen::error::{Error, Result};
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

/// Runs `janssen study`.
pub fn run(args: Args, quiet: bool) -> Result<()> {
    janssen::io::output::check_dir_path("--out", &args.out)?;
    if args.figures {
        let made = if args.scene.join("packings.csv").exists() {
            janssen::figures::wedge3d::wedge3d_figures(&args.scene, &args.out)?
        } else {
            janssen::figures::studies::study_figures(&args.scene, &args.out)?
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
    let wedge3d = scene.protocol.kind() == ProtocolKind::AddOne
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
    match scene.protocol.kind() {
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
    let s = study2d::wedge_study(scene, &args.out)?;
    janssen::figures::studies::wedge_figure(
        &args.out.join("wedge.csv"),
        &args.out.join("wedge.svg"),
    )?;
    println!("{}", wedge::finding_text(&s.finding));
    println!(
        "  FIRE residual {:.1e} Mg → displacement error ≈ {:.0e} σ; wrote {}",
        s.residual,
        s.displacement_error,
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
    janssen::figures::wedge3d::wedge3d_figures(&args.out, &args.out)?;
    println!(
        "wedge3d: {} packings ({} rearranged): a wall sphere rose in {:.0} % ({:.0} % of the elastic ones), {:.1} risen per addition, largest rise {:.3} ×1e-5 σ; wedge found in {:.0} %; {:.1} s per packing; wrote {}",
        runs.len(),
        sum.rearranged_packings,
        100.0 * sum.all.fraction_with_risen_wall_sphere,
        100.0 * sum.elastic.fraction_with_risen_wall_sphere,
        sum.all.mean_risen_per_addition,
        sum.all.largest_rise_e5.unwrap_or(f64::NAN),
        100.0 * sum.all.fraction_with_wedge,
        sum.seconds_per_packing_mean,
        args.out.display()
    );
    Ok(())
}

fn run_rotation(scene: &Scene, args: &Args) -> Result<()> {
    let s = study2d::rotation_study(scene, &args.out)?;
    janssen::figures::studies::rotation_figure(
        &args.out.join("rotation.csv"),
        &args.out.join("rotation.svg"),
    )?;
    let (f, n) = (&s.finding, s.additions);
    println!(
        "rotation: {} persisting wall contacts over {} additions; rotation dominates in {} ({:.0} %)",
        f.contacts,
        n,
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
    let s = study2d::deposit_study(
        scene,
        &args.out,
        args.force,
        quiet,
        Some(janssen::plot::dem::snapshot),
    )?;
    for l in &s.lines {
        println!("{l}");
    }
    let (m, fw) = (&s.metrics, &s.fw);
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
    let bins: Vec<String> = fw
        .iter()
        .take(8)
        .map(|b| format!("{:.0}σ:{:+.3}", b.center, b.mean))
        .collect();
    println!(
        "  <F_w> [Mg] vs depth (2σ bins, final pile): {}",
        bins.join(" ")
    );
    Ok(())
}

fn run_closing(args: &Args, quiet: bool) -> Result<()> {
    let s = study2d::closing_study(&args.scene, &args.out)?;
    let (a, b, sa, sb) = s.nc_fit;
    println!("n_c(W): a = {a:.4} ± {sa:.4}, b = {b:.4} ± {sb:.4} (σ n_c = 2a/(1 + bσ/W))");
    for n in &s.notes {
        eprintln!("note: {n}");
    }
    for (w, row) in &s.rows {
        println!("W = {w}: {row}");
    }
    if !quiet {
        println!("wrote {}", args.out.join("fits.csv").display());
    }
    Ok(())
}
