//! The job table of `janssen figures` and its runner: rebuilds every figure of the project
//! from the shipped models and data, from any folder, writing only under the output folder.
//!
//! The inputs are found under a root folder: the given one, else the current folder when it
//! holds `models/` and `data/`, else the source tree this library was built from. Each figure
//! is made by a `janssen` command line run from the root (so `OUT/README.md` prints the exact
//! command), or by a library call for the few panels that have no command. With `quick` it
//! takes seconds: the accuracy studies (a minute of DEM runs, and solver timings) are redrawn
//! from their shipped tables (`figures/accuracy-*.csv` under the root) and the wedge and
//! rotation experiments are not simulated afresh. A failing job gives one line and its row in
//! the index says FAILED; the index stays a well-formed table.

use crate::error::{Error, Result};
use crate::io::output::check_dir_path;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What `janssen figures` was asked for.
#[derive(Debug, Clone)]
pub struct FiguresConfig {
    /// Output folder (created if missing); every file is written under it, with an index
    /// README.md.
    pub out: PathBuf,
    /// Folder holding the shipped models/ and data/ (see [`find_root`]).
    pub root: Option<PathBuf>,
    /// Redraw the accuracy studies from their shipped tables and skip the fresh wedge and
    /// rotation simulations.
    pub quick: bool,
    /// The `janssen` binary that runs the command jobs.
    pub exe: PathBuf,
}

/// One finished job as the runner reports it: the files, and `Ok(status)` or `Err(why)`.
#[derive(Debug, Clone)]
pub struct JobDone {
    /// The files (`` `a.svg`, `b.svg` ``).
    pub files: String,
    /// "made in 0.2 s", "skipped (…)", or the failure in one line.
    pub status: std::result::Result<String, String>,
}

/// What a run of every job made.
#[derive(Debug, Clone)]
pub struct FiguresReport {
    /// Rows written to the index.
    pub jobs: usize,
    /// The files of the failed jobs.
    pub failed: Vec<String>,
    /// Wall seconds of the whole run.
    pub seconds: f64,
}

/// How a figure is made.
enum Make {
    /// A `janssen` command line (words after `janssen`, `{out}` for the output folder), run
    /// from the root folder.
    Command(&'static str),
    /// m_a/m vs h for several D from a model file (library call).
    Curves {
        model: &'static str,
        diameters: &'static [f64],
        h_max: f64,
        file: &'static str,
    },
    /// h_a, h*, h_d vs D from a model file (library call).
    Heights {
        model: &'static str,
        diameters: &'static [f64],
        file: &'static str,
    },
}

/// One figure (or family of figures).
struct Job {
    files: &'static [&'static str],
    panel: &'static str,
    what: &'static str,
    make: Make,
    /// With --quick: this command instead (None: the same as without).
    quick: Option<&'static str>,
    /// A shipped input (relative to the root) without which the job is skipped with a note.
    needs: Option<&'static str>,
    /// The figure's numbers include timings: a re-run changes them.
    timing: bool,
}

const CURVE_D: [f64; 4] = [4.0, 8.0, 16.0, 29.0];
const CURVE_D_EXP: [f64; 3] = [8.27, 16.0, 28.96];
const HEIGHT_D: [f64; 12] = [
    2.01, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 24.0, 32.0, 48.0, 64.0, 128.0,
];

fn jobs() -> Vec<Job> {
    vec![
        Job {
            files: &["predict-paper-simulation-D8.svg"],
            panel: "Fig. 2a (one D)",
            what: "m_a/m vs h from the simulation parameter set, D = 8σ, with h_a, h*, h_d",
            make: Make::Command("predict --model models/paper-simulation.toml --diameter 8 --svg {out}/predict-paper-simulation-D8.svg"),
            quick: None,
            needs: Some("models/paper-simulation.toml"),
            timing: false,
        },
        Job {
            files: &["model-curves-simulation.svg"],
            panel: "Fig. 2a",
            what: "m_a/m vs h for D = 4, 8, 16, 29σ (simulation set)",
            make: Make::Curves {
                model: "models/paper-simulation.toml",
                diameters: &CURVE_D,
                h_max: 40.0,
                file: "model-curves-simulation.svg",
            },
            quick: None,
            needs: Some("models/paper-simulation.toml"),
            timing: false,
        },
        Job {
            files: &["model-curves-experiment.svg"],
            panel: "Fig. 1c",
            what: "m_a/m vs h for D = 8.27, 16, 28.96σ (experiment set, k per D)",
            make: Make::Curves {
                model: "models/paper-experiment.toml",
                diameters: &CURVE_D_EXP,
                h_max: 60.0,
                file: "model-curves-experiment.svg",
            },
            quick: None,
            needs: Some("models/paper-experiment.toml"),
            timing: false,
        },
        Job {
            files: &["model-heights-simulation.svg"],
            panel: "Fig. 2b / 1d",
            what: "h_a, h*, h_d vs D from the model",
            make: Make::Heights {
                model: "models/paper-simulation.toml",
                diameters: &HEIGHT_D,
                file: "model-heights-simulation.svg",
            },
            quick: None,
            needs: Some("models/paper-simulation.toml"),
            timing: false,
        },
        Job {
            files: &["scaling-paper-simulation.svg", "scaling-paper-simulation.csv"],
            panel: "Fig. 4",
            what: "max(m_a/m) − 1 vs D with Eq. maxan and the 1/D law",
            make: Make::Command("scaling --model models/paper-simulation.toml --diameters 2.5:100000:log=30 --svg {out}/scaling-paper-simulation.svg --out {out}/scaling-paper-simulation.csv"),
            quick: None,
            needs: Some("models/paper-simulation.toml"),
            timing: false,
        },
        Job {
            files: &["accuracy-continuum.svg", "accuracy-continuum.csv"],
            panel: "—",
            what: "work–precision of the Σ(z) solvers (1000-point curve)",
            make: Make::Command("accuracy continuum --svg {out}/accuracy-continuum.svg --out {out}/accuracy-continuum.csv"),
            quick: Some("accuracy continuum --from figures/accuracy-continuum.csv --svg {out}/accuracy-continuum.svg"),
            needs: Some("models/paper-simulation.toml"),
            timing: true,
        },
        Job {
            files: &["fit-example.svg"],
            panel: "Fig. 1c (fit)",
            what: "the README fit: reverse law on synthetic readings, three diameters, with residuals",
            make: Make::Command("fit data/synthetic-reverse.csv --compare --per-series k --predict-diameter 4,50 --svg {out}/fit-example.svg"),
            quick: None,
            needs: Some("data/synthetic-reverse.csv"),
            timing: false,
        },
        Job {
            files: &["accuracy-dem.svg", "accuracy-dem.csv"],
            panel: "—",
            what: "DEM: restitution and static base-force errors vs dt, relax/FIRE thresholds vs time",
            make: Make::Command("accuracy dem --svg {out}/accuracy-dem.svg --out {out}/accuracy-dem.csv"),
            quick: Some("accuracy dem --from figures/accuracy-dem.csv --svg {out}/accuracy-dem.svg"),
            needs: None,
            timing: true,
        },
        Job {
            files: &["lammps3d-ratio.svg", "lammps3d-wall-force.svg"],
            panel: "Fig. 2a / 3a (3D)",
            what: "shipped 3D LAMMPS runs: m_a/m vs h and ⟨F_w⟩ vs depth",
            make: Make::Command("lammps plot data/lammps3d/D4/log.lammps data/lammps3d/D6/log.lammps --out {out}/lammps3d-ratio.svg --fw-out {out}/lammps3d-wall-force.svg"),
            quick: None,
            needs: Some("data/lammps3d/D4/log.lammps"),
            timing: false,
        },
        Job {
            files: &["fit-lammps3d.svg"],
            panel: "Fig. 2a (3D, fitted)",
            what: "the reverse law fitted to the shipped 3D runs (D = 4σ, 6σ; settled records; k per D)",
            make: Make::Command("fit data/lammps3d/D4/readings_settled.csv data/lammps3d/D6/readings_settled.csv --compare --per-series k --starts 8 --nm-iters 200 --predict-diameter 8,29 --svg {out}/fit-lammps3d.svg"),
            quick: None,
            needs: Some("data/lammps3d/D4/readings_settled.csv"),
            timing: false,
        },
        Job {
            files: &[
                "dem3d/dem3d-fig2a-ratio-vs-height.svg",
                "dem3d/dem3d-fig2b-heights-vs-diameter.svg",
                "dem3d/dem3d-fig4-excess-vs-diameter.svg",
                "dem3d/dem3d-fig3a-fw-vs-depth-h10.svg",
                "dem3d/dem3d-fig3a-fw-vs-depth-h16.svg",
                "dem3d/dem3d-friction-ratio-vs-height.svg",
                "dem3d/dem3d-threshold.svg",
            ],
            panel: "Figs. 2a, 2b, 3a, 4, SM friction (3D)",
            what: "simulated 3D ensembles (native engine, seeds as error bars): m_a/m vs h per D with the joint fit, fitted heights vs D, binned excess vs D with the 1/D law and Eq. maxan, ⟨F_w⟩ by depth against the fitted piecewise profile, m_a/m per friction μ, the equilibrium-threshold cost",
            make: Make::Command("ensemble figures data/dem3d/sweep-diameter --lammps data/dem3d/lammps-D4 --fw data/dem3d/mechanism/fw_profile.csv --fits data/dem3d/sweep-diameter/joint_fit.json --friction data/dem3d/sweep-mu --threshold data/dem3d/threshold/threshold.csv --out {out}/dem3d"),
            quick: None,
            needs: Some("data/dem3d/sweep-diameter/joint_fit.json"),
            timing: false,
        },
        Job {
            files: &["dem3d-fc/fc-vs-diameter.svg", "dem3d-fc/fc-predicted-excess.svg", "dem3d-fc/fc_by_diameter.csv"],
            panel: "premise of Fig. 4 (3D)",
            what: "simulated: F_c(D) measured at the wall from every settled record of the runs (wall stream), the predicted max(m_a/m) − 1 of Eq. maxan against the binned maximum, χ² of F_c against a constant",
            make: Make::Command("ensemble fc data/dem3d/sweep-diameter-balanced --seeds-of 8=data/dem3d/tall-D8 --out {out}/dem3d-fc"),
            quick: None,
            needs: Some("data/dem3d/sweep-diameter-balanced/D3/seed1/fw_bins.csv"),
            timing: false,
        },
        Job {
            files: &["dem3d-fc-band0-9/fc-vs-diameter.svg", "dem3d-fc-band0-9/fc-predicted-excess.svg", "dem3d-fc-band0-9/fc_by_diameter.csv"],
            panel: "premise of Fig. 4 (3D), the test",
            what: "simulated: the same over the same depths at every D (0–9σ below the pile top, fills up to 16σ as at D ≤ 6σ): the test of a D-independent F_c that matches the model, with the fitted power laws of both excesses",
            make: Make::Command("ensemble fc data/dem3d/sweep-diameter-balanced --seeds-of 8=data/dem3d/tall-D8 --band 0:9 --window 0:16 --out {out}/dem3d-fc-band0-9"),
            quick: None,
            needs: Some("data/dem3d/sweep-diameter-balanced/D3/seed1/fw_bins.csv"),
            timing: false,
        },
        Job {
            files: &["dem3d-protocol/protocol-curves.svg", "dem3d-protocol/protocol-excess.svg", "dem3d-protocol/protocol-fc.svg", "dem3d-protocol/protocol.csv"],
            panel: "the open question (3D)",
            what: "simulated: m_a/m per deposition arm at D = 8σ to 25σ (one grain at a time, chunks, wall friction, rolling resistance), fitted h_a, h*, h_d, ξ, F_c, k and F_c at the wall, beside the paper's simulation and experimental sets",
            make: Make::Command("ensemble protocol data/dem3d/protocol-D8 --bins 2:24:2 --min-records 1 --fix phi=0.549 --nc data/dem3d/mechanism/nc.csv --out {out}/dem3d-protocol"),
            quick: None,
            needs: Some("data/dem3d/protocol-D8/chunk12/seed1/run.json"),
            timing: false,
        },
        Job {
            files: &["dem3d-tall/tall-fig3a-fw-depth.svg", "dem3d-tall/tall-fig3d-ratio-depth.svg", "dem3d-tall/tall-fig3c-burial.svg", "dem3d-tall/tall-figS1-wall.svg", "dem3d-tall/tall-figS1-fraction.svg"],
            panel: "Figs. 2d, 3a, 3c, 3d, S1 (3D)",
            what: "simulated tall columns, D = 8σ filled to 25σ: ⟨F_w⟩ by depth with its zones, f_t,z/(μ|f_n|) by depth with the decay length ξ, the wall force on tracked grains as they are buried, the wall unrolled at 11σ",
            make: Make::Command("ensemble tall data/dem3d/tall-D8 --out {out}/dem3d-tall"),
            quick: None,
            needs: Some("data/dem3d/tall-D8/seed1/run.json"),
            timing: false,
        },
        Job {
            files: &["dem3d-narrow/figS5-ratio-vs-height.svg", "dem3d-narrow/summary.csv"],
            panel: "Fig. S5 (3D)",
            what: "simulated: m_a/m vs h for D = 1.5σ, 1.8σ, 2σ to 20σ (10 seeds each, every relaxation settled: step cap 2·10⁷), ± s.e. over seeds: no anomaly below 2σ",
            make: Make::Command("ensemble summary data/dem3d/sweep-narrow-cap2e7 --bins 2:20:2 --no-fit --out {out}/dem3d-narrow/summary.csv --svg {out}/dem3d-narrow/figS5-ratio-vs-height.svg"),
            quick: None,
            needs: Some("data/dem3d/sweep-narrow-cap2e7/D2/seed1/run.json"),
            timing: false,
        },
        Job {
            files: &["dem3d-friction-D4/friction-curves.svg", "dem3d-friction-D4/friction-max.svg"],
            panel: "SM friction (3D, D = 4σ)",
            what: "simulated: m_a/m vs h per friction μ at D = 4σ (one grain at a time) and the binned maximum against μ, ± s.e. over seeds",
            make: Make::Command("ensemble friction data/dem3d/sweep-mu --figures --out {out}/dem3d-friction-D4"),
            quick: None,
            needs: Some("data/dem3d/sweep-mu/mu0.05/seed1/readings.csv"),
            timing: false,
        },
        Job {
            files: &["dem3d-friction-D8/friction-curves.svg", "dem3d-friction-D8/friction-max.svg"],
            panel: "SM friction (3D, D = 8σ, the paper's)",
            what: "simulated: m_a/m vs h per friction μ at D = 8σ to 16σ (chunks of 12 grains) and the binned maximum against μ, ± s.e. over seeds",
            make: Make::Command("ensemble friction data/dem3d/sweep-mu-D8 --figures --out {out}/dem3d-friction-D8"),
            quick: None,
            needs: Some("data/dem3d/sweep-mu-D8/mu0.05/seed1/run.json"),
            timing: false,
        },
        Job {
            files: &["dem3d-fig4b-wedge.svg"],
            panel: "Fig. 4b (3D)",
            what: "3D wedge test, drawn from the shipped data/dem3d/wedge (simulated): (ρ, z) view and unrolled wall of the packing with the largest elastic rise, displacement arrows, risen wall spheres and wedges",
            make: Make::Command("study data/dem3d/wedge --figures --out {out}"),
            quick: None,
            needs: Some("data/dem3d/wedge/packings.csv"),
            timing: false,
        },
        Job {
            files: &["dem-pile/snapshot.svg"],
            panel: "—",
            what: "DEM: a relaxed frictional pile (a short simulation, under a second)",
            // a rebuild replaces the previous run (a figure folder is a product, not a record)
            make: Make::Command("simulate models/scenes/pile.toml --out {out}/dem-pile --force"),
            quick: None,
            needs: Some("models/scenes/pile.toml"),
            timing: false,
        },
    ]
}

/// The root folder: `--root`, else the current folder when it holds models/ and data/, else
/// the source tree the binary was built from.
pub fn find_root(given: Option<&Path>) -> Result<PathBuf> {
    let holds = |p: &Path| p.join("models").is_dir() && p.join("data").is_dir();
    if let Some(r) = given {
        if !holds(r) {
            return Err(Error::input(
                "--root",
                format!("'{}' does not hold models/ and data/", r.display()),
                "give the janssen checkout (the folder with Cargo.toml, models/, data/)",
            ));
        }
        return Ok(r.to_path_buf());
    }
    let cwd = std::env::current_dir().map_err(|e| Error::io(".", e))?;
    if holds(&cwd) {
        return Ok(cwd);
    }
    let built = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    if holds(&built) {
        return Ok(built);
    }
    Err(Error::input(
        "--root",
        format!(
            "neither the current folder nor the source tree {} holds models/ and data/",
            built.display()
        ),
        "run from the janssen checkout, or pass --root DIR",
    ))
}

/// The first line of a failure, fit for one table cell: no newlines, no `|`.
fn one_line(text: &str) -> String {
    let line = text
        .lines()
        .map(str::trim)
        .find(|l| l.starts_with("error:"))
        .or_else(|| text.lines().map(str::trim).find(|l| !l.is_empty()))
        .unwrap_or("failed without a message");
    let mut l = line.trim_start_matches("error:").trim().replace('|', "/");
    if l.chars().count() > 200 {
        l = l.chars().take(200).collect::<String>() + "…";
    }
    l
}

/// Runs one `janssen` command line from `root`, its output captured; Err(one line) on failure.
fn run_command(exe: &Path, words: &[String], root: &Path) -> std::result::Result<(), String> {
    let out = std::process::Command::new(exe)
        .arg("--quiet")
        .args(words)
        .current_dir(root)
        .output()
        .map_err(|e| format!("cannot run janssen: {e}"))?;
    if out.status.success() {
        Ok(())
    } else {
        Err(one_line(&String::from_utf8_lossy(&out.stderr)))
    }
}

fn cell(s: &str) -> String {
    s.replace('|', "/").replace('\n', " ")
}

/// Runs every job and writes the index `OUT/README.md`; `progress` hears of each job as it
/// ends. A failed job does not stop the others: the report lists it.
pub fn make_figures(
    cfg: &FiguresConfig,
    progress: &mut dyn FnMut(&JobDone),
) -> Result<FiguresReport> {
    let args = cfg;
    check_dir_path("--out", &args.out)?;
    let root = find_root(args.root.as_deref())?;
    let root = std::fs::canonicalize(&root).map_err(|e| Error::io(&root, e))?;
    std::fs::create_dir_all(&args.out).map_err(|e| Error::io(&args.out, e))?;
    let out = std::fs::canonicalize(&args.out).map_err(|e| Error::io(&args.out, e))?;
    // Commands run from the root: show the output folder relative to it when it is inside.
    let out_shown = out
        .strip_prefix(&root)
        .map(|p| p.display().to_string())
        .unwrap_or_else(|_| out.display().to_string());
    let t0 = Instant::now();
    let mut rows: Vec<[String; 5]> = Vec::new();
    let mut failed: Vec<String> = Vec::new();
    let mut record = |files: String,
                      panel: &str,
                      what: String,
                      cmd: String,
                      status: std::result::Result<String, String>,
                      failed: &mut Vec<String>| {
        progress(&JobDone {
            files: files.clone(),
            status: status.clone(),
        });
        let status = match status {
            Ok(s) => s,
            Err(e) => {
                failed.push(files.clone());
                format!("FAILED: {e}")
            }
        };
        rows.push([
            cell(&files),
            cell(panel),
            cell(&what),
            cell(&cmd),
            cell(&status),
        ]);
    };
    for j in jobs() {
        let command = match (&j.make, args.quick, j.quick) {
            (Make::Command(_), true, Some(q)) => Some(q),
            (Make::Command(c), _, _) => Some(*c),
            _ => None,
        };
        // The files this run makes (a --quick redraw does not rewrite the shipped table).
        // (A command that names none of its files, e.g. one writing into a folder, makes all.)
        let named = |f: &&&str| command.map(|c| c.contains(**f)).unwrap_or(true);
        let any_named = j.files.iter().any(|f| named(&f));
        let files = j
            .files
            .iter()
            .filter(|f| !any_named || named(f))
            .map(|f| format!("`{f}`"))
            .collect::<Vec<_>>()
            .join(", ");
        let what = if j.timing {
            format!("{} (timings: a re-run changes these numbers)", j.what)
        } else {
            j.what.to_string()
        };
        if let Some(n) = j.needs.filter(|n| !root.join(n).exists()) {
            record(
                files,
                j.panel,
                what,
                "—".into(),
                Ok(format!("skipped ({n} is not under the root)")),
                &mut failed,
            );
            continue;
        }
        let t = Instant::now();
        let made = |r: std::result::Result<(), String>| {
            r.map(|()| format!("made in {:.1} s", t.elapsed().as_secs_f64()))
        };
        match &j.make {
            Make::Command(_) => {
                let c = command.expect("a command job has a command");
                if let Some(from) = c.split_whitespace().skip_while(|w| *w != "--from").nth(1) {
                    if !root.join(from).exists() {
                        record(
                            files,
                            j.panel,
                            what,
                            "—".into(),
                            Ok(format!(
                                "skipped (--quick draws from {from}, which is not under the root)"
                            )),
                            &mut failed,
                        );
                        continue;
                    }
                }
                let words: Vec<String> = c
                    .split_whitespace()
                    .map(|w| w.replace("{out}", &out.display().to_string()))
                    .collect();
                let shown = format!("`janssen {}`", c.replace("{out}", &out_shown));
                let status = made(run_command(&cfg.exe, &words, &root));
                let what = if args.quick && j.quick.is_some() {
                    format!("{what}; --quick: drawn from the shipped table")
                } else {
                    what
                };
                record(files, j.panel, what, shown, status, &mut failed);
            }
            Make::Curves {
                model,
                diameters,
                h_max,
                file,
            } => {
                let r = crate::figures::curves::ratio_curves(
                    &root.join(model),
                    diameters,
                    *h_max,
                    &out.join(file),
                )
                .map_err(|e| one_line(&e.to_string()));
                let shown = format!(
                    "library: `janssen::figures::curves::ratio_curves({model}, {diameters:?}, h_max = {h_max}σ)`"
                );
                record(files, j.panel, what, shown, made(r), &mut failed);
            }
            Make::Heights {
                model,
                diameters,
                file,
            } => {
                let r = crate::figures::curves::characteristic_heights(
                    &root.join(model),
                    diameters,
                    &out.join(file),
                )
                .map_err(|e| one_line(&e.to_string()));
                let shown = format!(
                    "library: `janssen::figures::curves::characteristic_heights({model}, {diameters:?})`"
                );
                record(files, j.panel, what, shown, made(r), &mut failed);
            }
        }
    }
    // The 2D study panels from data/dem2d; without --quick the wedge and rotation experiments
    // are simulated afresh into a copy of it under --out (removed afterwards).
    let shipped = root.join("data/dem2d");
    let fresh = out.join(".fresh-dem2d");
    let data = if !args.quick && shipped.exists() {
        let _ = std::fs::remove_dir_all(&fresh);
        copy_dir(&shipped, &fresh)?;
        for scene in ["wedge", "rotation"] {
            let c = format!("study models/scenes/{scene}.toml --out {{out}}/.fresh-dem2d/{scene}");
            let words: Vec<String> = c
                .split_whitespace()
                .map(|w| w.replace("{out}", &out.display().to_string()))
                .collect();
            let t = Instant::now();
            let status = run_command(&cfg.exe, &words, &root)
                .map(|()| format!("simulated in {:.1} s", t.elapsed().as_secs_f64()));
            record(
                format!("(data for `dem2d-*{scene}*.svg`)"),
                "Fig. 3b/4b, SM",
                format!("fresh {scene} simulation for the study panels"),
                format!("`janssen {}`", c.replace("{out}", &out_shown)),
                status,
                &mut failed,
            );
        }
        fresh.clone()
    } else {
        shipped.clone()
    };
    if data.exists() {
        let t = Instant::now();
        match crate::figures::studies::study_figures(&data, &out) {
            Ok(files) => {
                let list = files
                    .iter()
                    .map(|f| format!("`{}`", f.strip_prefix(&out).unwrap_or(f).display()))
                    .collect::<Vec<_>>()
                    .join(", ");
                record(
                    list,
                    "Figs. 2c/d, 3a–d, 4, SM (2D)",
                    "2D DEM studies: wedge, rotation, deposition, sweeps, fitted model (see README \"2D studies\")".into(),
                    "library: `janssen::figures::studies::study_figures(data/dem2d, OUT)`".into(),
                    Ok(format!("made in {:.1} s", t.elapsed().as_secs_f64())),
                    &mut failed,
                );
            }
            Err(e) => record(
                "`dem2d-*.svg`".into(),
                "Figs. 2c/d, 3a–d, 4, SM (2D)",
                "2D DEM studies".into(),
                "library: `janssen::figures::studies::study_figures(data/dem2d, OUT)`".into(),
                Err(one_line(&e.to_string())),
                &mut failed,
            ),
        }
    }
    let _ = std::fs::remove_dir_all(&fresh);
    // The 3D mechanism panels: drawn from the shipped snapshots and tables (never simulated);
    // a missing input is a skipped row.
    for m in crate::figures::mechanism3d::mechanism_figures(&root, &out) {
        record(
            format!("`{}`", m.file),
            m.panel,
            m.what,
            m.source,
            m.status,
            &mut failed,
        );
    }
    let mut md = format!(
        "# Figures\n\nEvery figure here is rebuilt by `janssen figures` (add `--quick` to redraw the accuracy\n\
         studies from their shipped tables and skip the fresh simulations: seconds instead of about a\n\
         minute). Commands run from the root folder (the checkout). Each row gives the paper panel it\n\
         mirrors (Mahajan et al., \"Reverse Janssen effect in narrow granular columns\") and the command\n\
         that made it. Rows marked \"timings\" show wall times: a re-run changes those numbers.\n\n\
         Last run: `janssen figures{}` in {:.1} s.\n\n\
         | file | paper panel | what it shows | command | last run |\n|---|---|---|---|---|\n",
        if args.quick { " --quick" } else { "" },
        t0.elapsed().as_secs_f64()
    );
    for r in &rows {
        md.push_str(&format!(
            "| {} | {} | {} | {} | {} |\n",
            r[0], r[1], r[2], r[3], r[4]
        ));
    }
    crate::io::write_atomic(out.join("README.md"), md.as_bytes())?;
    Ok(FiguresReport {
        jobs: rows.len(),
        failed,
        seconds: t0.elapsed().as_secs_f64(),
    })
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
