//! `janssen figures`: rebuilds every figure of the project. Each figure is made by a `janssen`
//! command line (so `figures/README.md` can print the exact command), or, for the 2D study
//! panels, by the study code from the data in `data/dem2d/`. Without `--quick` the wedge and
//! rotation experiments are simulated afresh first (seconds); with it every panel comes from
//! shipped models and data. The deposition sweeps (tens of CPU-minutes) are always read from
//! `data/dem2d/`; their commands are in `data/dem2d/README.md`.

use crate::cli::{self, Cli};
use crate::error::{Error, Result};
use clap::Parser;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `janssen figures`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Output folder.
    #[arg(long, default_value = "figures")]
    pub out: PathBuf,
    /// Skip the figures that need fresh simulations.
    #[arg(long)]
    pub quick: bool,
}

/// One figure (or family of figures) and how it is made.
struct Job {
    /// Files it writes, relative to the output folder.
    files: Vec<String>,
    /// The paper panel it mirrors.
    panel: &'static str,
    /// What it shows.
    what: &'static str,
    /// The command line (after `janssen`), with `{out}` for the output folder.
    args: Vec<String>,
    /// Needs a fresh simulation (skipped by --quick).
    fresh: bool,
    /// A shipped input that must exist, else the job is skipped with a note.
    needs: Option<&'static str>,
}

fn job(
    files: &[&str],
    panel: &'static str,
    what: &'static str,
    args: &str,
    fresh: bool,
    needs: Option<&'static str>,
) -> Job {
    Job {
        files: files.iter().map(|s| s.to_string()).collect(),
        panel,
        what,
        args: args.split_whitespace().map(|s| s.to_string()).collect(),
        fresh,
        needs,
    }
}

fn jobs() -> Vec<Job> {
    vec![
        job(&["predict-paper-simulation-D8.svg"], "Fig. 2a (one D)", "m_a/m vs h from the simulation parameter set, D = 8σ, with h_a, h*, h_d",
            "predict --model models/paper-simulation.toml --diameter 8 --svg {out}/predict-paper-simulation-D8.svg", false, None),
        job(&["model-curves-simulation.svg"], "Fig. 2a", "m_a/m vs h for D = 4, 8, 16, 29σ (simulation set)",
            "__curves models/paper-simulation.toml 4,8,16,29 40 {out}/model-curves-simulation.svg", false, None),
        job(&["model-curves-experiment.svg"], "Fig. 1c", "m_a/m vs h for D = 8.27, 16, 28.96σ (experiment set, k per D)",
            "__curves models/paper-experiment.toml 8.27,16,28.96 60 {out}/model-curves-experiment.svg", false, None),
        job(&["model-heights-simulation.svg"], "Fig. 2b / 1d", "h_a, h*, h_d vs D from the model",
            "__heights models/paper-simulation.toml 2.01,3,4,6,8,12,16,24,32,48,64,128 {out}/model-heights-simulation.svg", false, None),
        job(&["scaling-paper-simulation.svg", "scaling-paper-simulation.csv"], "Fig. 4", "max(m_a/m) − 1 vs D with Eq. maxan and the 1/D law",
            "scaling --model models/paper-simulation.toml --diameters 2.5:100000:log=30 --svg {out}/scaling-paper-simulation.svg --out {out}/scaling-paper-simulation.csv", false, None),
        job(&["accuracy-continuum.svg", "accuracy-continuum.csv"], "—", "work–precision of the Σ(z) solvers (1000-point curve)",
            "accuracy continuum --svg {out}/accuracy-continuum.svg --out {out}/accuracy-continuum.csv", false, None),
        job(&["fit-example.svg"], "Fig. 1c (fit)", "the README fit: reverse law on synthetic readings, three diameters, with residuals",
            "fit data/synthetic-reverse.csv --compare --per-series k --predict-diameter 4,50 --svg {out}/fit-example.svg", false, Some("data/synthetic-reverse.csv")),
        job(&["accuracy-dem.svg", "accuracy-dem.csv"], "—", "DEM: restitution and static base-force errors vs dt, relax/FIRE thresholds vs time",
            "accuracy dem --svg {out}/accuracy-dem.svg --out {out}/accuracy-dem.csv", false, None),
        job(&["lammps3d-ratio.svg", "lammps3d-wall-force.svg"], "Fig. 2a / 3a (3D)", "shipped 3D LAMMPS runs: m_a/m vs h and ⟨F_w⟩ vs depth",
            "lammps plot data/lammps3d/D4/log.lammps data/lammps3d/D6/log.lammps --out {out}/lammps3d-ratio.svg --fw-out {out}/lammps3d-wall-force.svg", false, Some("data/lammps3d/D4/log.lammps")),
        job(&["fit-lammps3d.svg"], "Fig. 2a (3D, fitted)", "the reverse law fitted to the shipped 3D runs (D = 4σ, 6σ; settled records; k per D)",
            "fit data/lammps3d/D4/readings_settled.csv data/lammps3d/D6/readings_settled.csv --compare --per-series k --starts 8 --nm-iters 200 --predict-diameter 8,29 --svg {out}/fit-lammps3d.svg", false, Some("data/lammps3d/D4/readings_settled.csv")),
        job(&["dem-pile/snapshot.svg"], "—", "DEM: a relaxed frictional pile (a short simulation, under a second)",
            "simulate models/scenes/pile.toml --out {out}/dem-pile", false, Some("models/scenes/pile.toml")),
    ]
}

/// Runs one `janssen` command line given as words.
fn run_words(words: &[String], quiet: bool) -> Result<()> {
    match words.first().map(|s| s.as_str()) {
        Some("__curves") | Some("__heights") => {
            let model = Path::new(&words[1]);
            let ds = cli::util::parse_list(&words[2], "diameters", false)?;
            if words[0] == "__curves" {
                let h_max: f64 = words[3].parse().map_err(|_| Error::runtime("bad h_max"))?;
                crate::plot::continuum::ratio_curves(model, &ds, h_max, Path::new(&words[4]))
            } else {
                crate::plot::continuum::characteristic_heights(model, &ds, Path::new(&words[3]))
            }
        }
        _ => {
            let mut argv = vec!["janssen".to_string()];
            argv.extend(words.iter().cloned());
            if quiet {
                argv.push("--quiet".into());
            }
            let parsed = Cli::try_parse_from(&argv)
                .map_err(|e| Error::runtime(format!("internal figure command is invalid: {e}")))?;
            cli::run(parsed)
        }
    }
}

/// Copies a folder tree.
fn copy_dir(from: &Path, to: &Path) -> Result<()> {
    std::fs::create_dir_all(to).map_err(|e| Error::io(to, e))?;
    for e in std::fs::read_dir(from).map_err(|e| Error::io(from, e))? {
        let e = e.map_err(|e| Error::io(from, e))?;
        let (src, dst) = (e.path(), to.join(e.file_name()));
        if src.is_dir() {
            copy_dir(&src, &dst)?;
        } else {
            std::fs::copy(&src, &dst).map_err(|e| Error::io(&src, e))?;
        }
    }
    Ok(())
}

/// Shows an internal pseudo-command as the library call it is.
fn shown(words: &[String]) -> String {
    match words.first().map(|s| s.as_str()) {
        Some("__curves") => format!(
            "library: janssen::plot::continuum::ratio_curves({}, [{}], h_max = {}σ)",
            words[1], words[2], words[3]
        ),
        Some("__heights") => format!(
            "library: janssen::plot::continuum::characteristic_heights({}, [{}])",
            words[1], words[2]
        ),
        _ => format!("janssen {}", words.join(" ")),
    }
}

/// Runs `janssen figures`.
pub fn run(args: Args, quiet: bool) -> Result<()> {
    std::fs::create_dir_all(&args.out).map_err(|e| Error::io(&args.out, e))?;
    let out = args.out.display().to_string();
    let t0 = Instant::now();
    let mut rows: Vec<(String, String, String, String, String)> = Vec::new();
    let mut failures = Vec::new();
    let all = jobs();
    let bar = if quiet {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new(all.len() as u64 + 1)
    };
    for j in &all {
        let words: Vec<String> = j.args.iter().map(|w| w.replace("{out}", &out)).collect();
        let cmd = shown(&words);
        bar.set_message(j.files[0].clone());
        let status = if j.fresh && args.quick {
            "skipped (--quick: needs a fresh simulation)".to_string()
        } else if let Some(n) = j.needs.filter(|n| !Path::new(n).exists()) {
            format!("skipped ({n} is not in this checkout)")
        } else {
            let t = Instant::now();
            // Subcommands print their own reports; the figure command only keeps the files.
            match run_words(&words, true) {
                Ok(()) => format!("made in {:.1} s", t.elapsed().as_secs_f64()),
                Err(e) => {
                    failures.push(format!("{}: {e}", j.files[0]));
                    format!("FAILED: {e}")
                }
            }
        };
        bar.inc(1);
        rows.push((
            j.files
                .iter()
                .map(|f| format!("`{f}`"))
                .collect::<Vec<_>>()
                .join(", "),
            j.panel.to_string(),
            j.what.to_string(),
            format!("`{cmd}`"),
            status,
        ));
    }
    // The 2D study panels, from the shipped data in data/dem2d.
    bar.set_message("2D study panels");
    let shipped = Path::new("data/dem2d");
    // Without --quick the wedge and rotation experiments are simulated afresh (into a copy of
    // the shipped data, so the sweeps' panels still come from data/dem2d).
    let fresh = args.out.join(".fresh-dem2d");
    let data: PathBuf = if !args.quick && shipped.exists() {
        bar.set_message("fresh wedge and rotation simulations");
        let _ = std::fs::remove_dir_all(&fresh);
        copy_dir(shipped, &fresh)?;
        for scene in ["wedge", "rotation"] {
            let words: Vec<String> = format!(
                "study models/scenes/{scene}.toml --out {}",
                fresh.join(scene).display()
            )
            .split_whitespace()
            .map(|w| w.to_string())
            .collect();
            let t = Instant::now();
            let status = match run_words(&words, true) {
                Ok(()) => format!("simulated in {:.1} s", t.elapsed().as_secs_f64()),
                Err(e) => {
                    failures.push(format!("{scene} study: {e}"));
                    format!("FAILED: {e}")
                }
            };
            rows.push((
                format!("(data for `dem2d-*{scene}*.svg`)"),
                "Fig. 3b/4b, SM".into(),
                format!("fresh {scene} simulation for the study panels"),
                format!("`janssen {}`", words.join(" ")),
                status,
            ));
        }
        fresh.clone()
    } else {
        shipped.to_path_buf()
    };
    let study = if data.exists() {
        match crate::plot::studies::study_figures(&data, &args.out) {
            Ok(files) => files
                .iter()
                .map(|f| f.strip_prefix(&args.out).unwrap_or(f).display().to_string())
                .collect::<Vec<_>>(),
            Err(e) => {
                failures.push(format!("2D study figures: {e}"));
                Vec::new()
            }
        }
    } else {
        Vec::new()
    };
    bar.finish_and_clear();
    let _ = std::fs::remove_dir_all(&fresh);
    if !study.is_empty() {
        rows.push((
            study.iter().map(|f| format!("`{f}`")).collect::<Vec<_>>().join(", "),
            "Figs. 2c/d, 3a–d, 4, SM (2D)".into(),
            "2D DEM studies: wedge, rotation, deposition, sweeps, fitted model (see README \"2D studies\")".into(),
            "library: `janssen::plot::studies::study_figures(data/dem2d, figures)`".into(),
            "made".into(),
        ));
    }
    let mut md = String::from(
        "# Figures\n\nEvery figure here is rebuilt by `cargo run --release -- figures` (add `--quick` to skip the\n\
         panels that need fresh simulations). Each row gives the paper panel it mirrors (Mahajan et al.,\n\
         \"Reverse Janssen effect in narrow granular columns\") and the command that made it.\n\n\
         | file | paper panel | what it shows | command | last run |\n|---|---|---|---|---|\n",
    );
    for r in &rows {
        md.push_str(&format!(
            "| {} | {} | {} | {} | {} |\n",
            r.0, r.1, r.2, r.3, r.4
        ));
    }
    crate::io::write_atomic(args.out.join("README.md"), md.as_bytes())?;
    if !quiet {
        for r in &rows {
            println!("{:<60} {}", r.0, r.4);
        }
        println!(
            "figures: {} jobs in {:.1} s; index in {}/README.md",
            rows.len(),
            t0.elapsed().as_secs_f64(),
            out
        );
    }
    if failures.is_empty() {
        Ok(())
    } else {
        Err(Error::runtime(format!(
            "{} figure(s) failed:\n  {}",
            failures.len(),
            failures.join("\n  ")
        )))
    }
}
