//! Parameter sweeps of a DEM scene (library side of `janssen sweep`): the product of
//! parameter lists × seeds, every run an independent job written to a hidden temporary folder
//! and renamed into place when it finished (atomic on one file system); a finished run is
//! skipped on rerun, a killed deposition resumes from its checkpoint, shards split the runs
//! between machines. Run folders are `key=value,...,seed=S` or follow a layout template
//! (`D{container.diameter}/seed{seed}`), each with `run.json` (engine, threads, CPU and wall
//! seconds, steps per grain, settled fraction, command). Without a layout, `summary.csv`
//! holds mean and std across seeds per parameter value and `curves.csv` the seed-averaged
//! m_a/m vs height of deposition runs.

use crate::dem::metrics::{self, RunMetrics};
use crate::error::{Error, Result};
use crate::io::typed::{self, fmt};
use crate::io::write_atomic;
use crate::ranges::parse_list;
use indicatif::{ProgressBar, ProgressStyle};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// One run of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    /// (key, value) per swept parameter.
    pub values: Vec<(String, f64)>,
    /// Seed.
    pub seed: u64,
}

impl RunSpec {
    /// Folder name: `key=value,...,seed=S`.
    pub fn name(&self) -> String {
        let mut s: Vec<String> = self
            .values
            .iter()
            .map(|(k, v)| format!("{k}={}", fmt_value(*v)))
            .collect();
        s.push(format!("seed={}", self.seed));
        s.join(",")
    }

    /// The `--set` overrides of this run.
    pub fn overrides(&self) -> Vec<String> {
        let mut s: Vec<String> = self
            .values
            .iter()
            .map(|(k, v)| format!("{k}={}", toml_float(*v)))
            .collect();
        s.push(format!("seed={}", self.seed));
        s
    }
}

fn fmt_value(v: f64) -> String {
    // Small values (thresholds) as `1e-8` rather than `0.00000001`.
    if v != 0.0 && v.abs() < 1e-3 {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// A swept value as a TOML literal: whole numbers as integers (which an integer key such as
/// `protocol.chunk` needs, and a float key reads as the same float), the rest as floats.
fn toml_float(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 9.0e15 {
        return format!("{}", v as i64);
    }
    let s = format!("{v}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

/// Parses `section.key=LIST` flags into (key, values).
pub fn parse_params(params: &[String]) -> Result<Vec<(String, Vec<f64>)>> {
    params
        .iter()
        .map(|p| {
            let (k, l) = p.split_once('=').ok_or_else(|| {
                Error::input(
                    "--param",
                    format!("'{p}' is not section.key=LIST"),
                    "write e.g. --param container.width=2,4,8",
                )
            })?;
            Ok((k.trim().to_string(), parse_list(l, "--param", false)?))
        })
        .collect()
}

/// Parses `K/N` (1 ≤ K ≤ N).
pub fn parse_shard(text: &str) -> Result<(usize, usize)> {
    let bad = || {
        Error::input(
            "--shard",
            format!("'{text}' is not K/N with 1 <= K <= N"),
            "write e.g. --shard 2/4",
        )
    };
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let k: usize = k.trim().parse().map_err(|_| bad())?;
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    if k == 0 || n == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

/// Every run of the sweep in a fixed order (parameter product, then seeds).
pub fn plan(params: &[(String, Vec<f64>)], seeds: u64) -> Vec<RunSpec> {
    let mut combos: Vec<Vec<(String, f64)>> = vec![vec![]];
    for (k, vals) in params {
        let mut next = vec![];
        for c in &combos {
            for v in vals {
                let mut c2 = c.clone();
                c2.push((k.clone(), *v));
                next.push(c2);
            }
        }
        combos = next;
    }
    let mut runs = vec![];
    for c in combos {
        for s in 1..=seeds {
            runs.push(RunSpec {
                values: c.clone(),
                seed: s,
            });
        }
    }
    runs
}

/// What a sweep did.
#[derive(Debug, Clone, Default)]
pub struct Outcome {
    /// Runs made now.
    pub ran: usize,
    /// Runs found finished and skipped.
    pub skipped: usize,
    /// Runs of other shards.
    pub other_shards: usize,
}

/// The folder of a run: the layout template with `{key}` (a swept key, e.g.
/// `{container.diameter}`) and `{seed}` filled in, or `key=value,...,seed=S` without one.
pub fn run_dir(spec: &RunSpec, layout: Option<&str>) -> String {
    match layout {
        None => spec.name(),
        Some(t) => {
            let mut s = t.replace("{seed}", &spec.seed.to_string());
            for (k, v) in &spec.values {
                s = s.replace(&format!("{{{k}}}"), &fmt_value(*v));
            }
            s
        }
    }
}

/// Refuses a layout that names anything but `{seed}` and the swept keys: such a placeholder
/// would stay in the folder name as written (a `--set` value is the same for every run, so it
/// belongs in the template as text).
pub fn check_layout(layout: &str, params: &[(String, Vec<f64>)]) -> Result<()> {
    let allowed: Vec<String> = std::iter::once("seed".to_string())
        .chain(params.iter().map(|(k, _)| k.clone()))
        .collect();
    let list = allowed
        .iter()
        .map(|k| format!("{{{k}}}"))
        .collect::<Vec<_>>()
        .join(", ");
    let mut rest = layout;
    while let Some(open) = rest.find(['{', '}']) {
        let close = rest[open..].find('}').map(|c| open + c);
        let name = match (rest.as_bytes()[open], close) {
            (b'{', Some(c)) if !rest[open + 1..c].contains('{') => &rest[open + 1..c],
            _ => {
                return Err(Error::input(
                    "--layout",
                    format!("'{layout}' has an unmatched brace"),
                    format!("write placeholders as {list}"),
                ))
            }
        };
        if !allowed.iter().any(|k| k == name) {
            return Err(Error::input(
                "--layout",
                format!("'{layout}' names {{{name}}}, which is neither {{seed}} nor a --param key"),
                format!(
                    "the layout can name {list}; a value fixed with --set is the same for every \
                     run, so write it into the name itself (e.g. 'mur0.1/seed{{seed}}'), or sweep \
                     it with --param {name}=…"
                ),
            ));
        }
        rest = &rest[close.unwrap_or(open) + 1..];
    }
    Ok(())
}

/// A run's folder relative to `--out`, its final path, and the hidden folder `.tmp-NAME` beside
/// it that holds the run until it is finished.
fn run_paths(cfg: &SweepConfig, spec: &RunSpec) -> (String, PathBuf, PathBuf) {
    let rel = run_dir(spec, cfg.layout.as_deref());
    let fin = cfg.out.join(&rel);
    let leaf = fin
        .file_name()
        .map(|f| f.to_string_lossy().to_string())
        .unwrap_or_default();
    let tmp = fin
        .parent()
        .unwrap_or(&cfg.out)
        .join(format!(".tmp-{leaf}"));
    (rel, fin, tmp)
}

/// Runs one job: simulate into a hidden temporary folder next to the run's (resuming a killed
/// deposition), write `metrics.json` and `run.json`, then rename it into place.
fn run_one(cfg: &SweepConfig, spec: &RunSpec) -> Result<()> {
    let (rel, fin, tmp) = run_paths(cfg, spec);
    let parent = fin.parent().unwrap_or(&cfg.out).to_path_buf();
    let leaf = fin
        .file_name()
        .map(|f| f.to_string_lossy().to_string())
        .unwrap_or_default();
    std::fs::create_dir_all(&parent).map_err(|e| Error::io(&parent, e))?;
    if !cfg.force && fin.join("metrics.json").exists() {
        // finished meanwhile by another sweep over the same folder
        return Ok(());
    }
    let mut sets = cfg.set.clone();
    sets.extend(spec.overrides());
    let scene = crate::dem::Scene::load(&cfg.scene, &sets)?;
    if cfg.force {
        let _ = std::fs::remove_dir_all(&tmp);
    }
    let resume = tmp.join("checkpoint.bin").exists();
    let rep = crate::dem::simulate::simulate(
        &scene,
        &crate::dem::simulate::SimOptions {
            out: tmp.clone(),
            resume,
            force: false,
            threads: cfg.threads,
            quiet: true,
            checkpoint: Default::default(),
            draw_snapshot: cfg.draw_snapshot,
        },
    )?;
    // held again for the last files and the rename (the run itself held it while it ran)
    let _hold = crate::io::run_folder::lock(&tmp)?;
    let _ = std::fs::remove_file(tmp.join("checkpoint.bin"));
    let m = metrics::run_metrics(&tmp)?;
    write_atomic(tmp.join("metrics.json"), m.to_json().as_bytes())?;
    let s = &rep.summary;
    let run = crate::dem::run_files::RunRecord {
        engine: s.engine.clone().unwrap_or_default(),
        dimension: s.dimension.unwrap_or_default(),
        threads: s.threads.unwrap_or_default(),
        threads_requested: Some(cfg.threads),
        cpu_seconds: s.cpu_seconds.unwrap_or_default(),
        wall_seconds: s.wall_seconds.unwrap_or_default(),
        steps_per_grain: s.steps_per_grain.unwrap_or_default(),
        settled_fraction: s.settled_fraction.unwrap_or_default(),
        grains: s.grains.unwrap_or_default(),
        steps: s.steps,
        values: spec.values.iter().cloned().collect(),
        seed: spec.seed,
        command: format!("{} (run {rel})", cfg.command),
        simulated: true,
    };
    write_atomic(tmp.join("run.json"), run.text()?.as_bytes())?;
    if fin.exists() {
        // --force: the old run goes aside, the new one in, then the old one is removed
        let old = parent.join(format!(".old-{leaf}"));
        let _ = std::fs::remove_dir_all(&old);
        std::fs::rename(&fin, &old).map_err(|e| Error::io(&fin, e))?;
        std::fs::rename(&tmp, &fin).map_err(|e| Error::io(&fin, e))?;
        std::fs::remove_dir_all(&old).map_err(|e| Error::io(&old, e))?;
    } else {
        std::fs::rename(&tmp, &fin).map_err(|e| Error::io(&fin, e))?;
    }
    Ok(())
}

/// A sweep: a scene over the product of parameter lists × seeds.
#[derive(Debug, Clone)]
pub struct SweepConfig {
    /// Scene file.
    pub scene: PathBuf,
    /// Swept (key, values).
    pub params: Vec<(String, Vec<f64>)>,
    /// Seeds `first_seed..=seeds`.
    pub seeds: u64,
    /// First seed.
    pub first_seed: u64,
    /// Shard (K, N): runs i with i mod N = K − 1.
    pub shard: (usize, usize),
    /// Runs at the same time.
    pub jobs: usize,
    /// Engine threads per run.
    pub threads: usize,
    /// Fixed `--set` overrides.
    pub set: Vec<String>,
    /// Output folder.
    pub out: PathBuf,
    /// Run-folder template (e.g. `D{container.diameter}/seed{seed}`); `None` = `key=value,...,seed=S`.
    pub layout: Option<String>,
    /// Order runs seed by seed (all parameter values at seed 1 first), so that a partial
    /// sweep covers every value.
    pub seeds_first: bool,
    /// Hide progress.
    pub quiet: bool,
    /// Make every run of this share anew, replacing finished runs and discarding checkpoints
    /// (each replaced only when its new run is done). Without it a finished run is skipped, a
    /// killed one resumed, and a run folder made from a different scene is refused.
    pub force: bool,
    /// The command line, recorded in each run's `run.json`.
    pub command: String,
    /// Draws each run's `snapshot.svg` when its scene asks for it (see
    /// [`SimOptions::draw_snapshot`](crate::dem::simulate::SimOptions::draw_snapshot)).
    pub draw_snapshot: Option<crate::dem::snapshot_view::DrawSnapshot>,
}

impl SweepConfig {
    /// A plain configuration (one thread per run, default layout).
    pub fn new(scene: &Path, params: Vec<(String, Vec<f64>)>, seeds: u64, out: &Path) -> Self {
        SweepConfig {
            scene: scene.to_path_buf(),
            params,
            seeds,
            first_seed: 1,
            shard: (1, 1),
            jobs: 1,
            threads: 1,
            set: vec![],
            out: out.to_path_buf(),
            layout: None,
            seeds_first: false,
            quiet: true,
            force: false,
            command: "janssen sweep (library call)".into(),
            draw_snapshot: None,
        }
    }

    /// The runs in execution order.
    pub fn runs(&self) -> Vec<RunSpec> {
        let mut runs: Vec<RunSpec> = plan(&self.params, self.seeds)
            .into_iter()
            .filter(|r| r.seed >= self.first_seed)
            .collect();
        if self.seeds_first {
            runs.sort_by_key(|r| r.seed); // stable: parameter order kept within a seed
        }
        runs
    }
}

/// Runs the sweep's share of jobs and rewrites the summaries (positional form of
/// [`run_sweep`], one engine thread per run).
#[allow(clippy::too_many_arguments)]
pub fn sweep(
    scene: &Path,
    params: &[(String, Vec<f64>)],
    seeds: u64,
    shard: (usize, usize),
    jobs: usize,
    set: &[String],
    out: &Path,
    quiet: bool,
) -> Result<Outcome> {
    let mut cfg = SweepConfig::new(scene, params.to_vec(), seeds, out);
    cfg.shard = shard;
    cfg.jobs = jobs;
    cfg.set = set.to_vec();
    cfg.quiet = quiet;
    run_sweep(&cfg)
}

/// Runs the sweep's share of jobs, skipping finished runs, and rewrites the summaries.
pub fn run_sweep(cfg: &SweepConfig) -> Result<Outcome> {
    let (out, shard, jobs, quiet) = (&cfg.out, cfg.shard, cfg.jobs, cfg.quiet);
    if let Some(layout) = &cfg.layout {
        check_layout(layout, &cfg.params)?;
    }
    if crate::io::run_folder::holds(out) != crate::io::run_folder::Holds::Nothing {
        return Err(Error::input(
            "--out",
            format!(
                "{} holds a single run (janssen simulate), not a sweep",
                out.display()
            ),
            "give the sweep its own --out folder",
        ));
    }
    // Fail early, before any job starts: every run's scene is built (a bad key or value in any
    // of them is refused now), and a finished run folder made from another scene is refused.
    let runs = cfg.runs();
    let mut outcome = Outcome::default();
    let mut todo = vec![];
    for (i, r) in runs.iter().enumerate() {
        let mut sets = cfg.set.clone();
        sets.extend(r.overrides());
        let scene = crate::dem::Scene::load(&cfg.scene, &sets).map_err(|e| match e {
            Error::Input {
                location,
                message,
                hint,
            } => Error::input(
                location,
                format!("{message} (run {}; nothing was run)", r.name()),
                hint,
            ),
            e => e,
        })?;
        let dir = out.join(run_dir(r, cfg.layout.as_deref()));
        let finished = dir.join("metrics.json").exists();
        if i % shard.1 != shard.0 - 1 {
            outcome.other_shards += 1;
            continue;
        }
        if !cfg.force {
            if let Ok(old) = std::fs::read_to_string(dir.join("scene.toml")) {
                let now = crate::dem::simulate::scene_text(&scene)?;
                if old != now {
                    return Err(Error::input(
                        "--out",
                        format!(
                            "{} holds a run of a different scene: {}; nothing was run",
                            dir.display(),
                            crate::dem::simulate::scene_differences(&old, &now).join("; ")
                        ),
                        "rerun with the same scene and --set flags to continue the sweep, --force to replace its runs, or choose another --out folder",
                    ));
                }
            } else if !finished
                && crate::io::run_folder::holds(&dir) != crate::io::run_folder::Holds::Nothing
            {
                return Err(Error::input(
                    "--out",
                    format!(
                        "{} holds files of another run; nothing was run",
                        dir.display()
                    ),
                    "--force replaces it, or choose another --out folder",
                ));
            }
        }
        if finished && !cfg.force {
            outcome.skipped += 1;
        } else {
            todo.push(r.clone());
        }
    }
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let pb = if quiet {
        ProgressBar::hidden()
    } else {
        let pb = ProgressBar::new(todo.len() as u64);
        pb.set_style(
            ProgressStyle::with_template(
                "sweep [{elapsed_precise}] {bar:40} {pos}/{len} runs (eta {eta}) {msg}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        pb
    };
    let next = AtomicUsize::new(0);
    let errors: Mutex<Vec<String>> = Mutex::new(vec![]);
    std::thread::scope(|s| {
        for _ in 0..jobs.max(1).min(todo.len().max(1)) {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                if i >= todo.len() {
                    break;
                }
                let spec = &todo[i];
                pb.set_message(spec.name());
                if let Err(e) = run_one(cfg, spec) {
                    errors
                        .lock()
                        .map(|mut v| v.push(format!("{}: {e}", spec.name())))
                        .ok();
                }
                pb.inc(1);
            });
        }
    });
    pb.finish_and_clear();
    outcome.ran = todo.len();
    if cfg.layout.is_none() {
        // a laid-out ensemble (e.g. D{D}/seed{S}) is summarised by `janssen ensemble summary`
        write_summaries(out)?;
    }
    let errors = errors.into_inner().unwrap_or_default();
    if !errors.is_empty() {
        return Err(Error::runtime(format!(
            "{} of {} runs failed (rerun to retry them):\n  {}",
            errors.len(),
            todo.len(),
            errors.join("\n  ")
        )));
    }
    Ok(outcome)
}

/// Where one run of a sweep stands ([`sweep_status`]).
#[derive(Debug, Clone, PartialEq)]
pub enum RunState {
    /// Finished (`metrics.json` written): its grains and CPU seconds from `run.json`.
    Finished {
        /// Grains at the end.
        grains: usize,
        /// CPU seconds of the run (all its processes).
        cpu_seconds: f64,
    },
    /// Started, not finished: the last insertion of its `deposit.csv` (0 grains when it has
    /// none yet), whether a checkpoint lets it resume, and whether a process is writing it now.
    Unfinished {
        /// Grains inserted so far.
        grains: usize,
        /// Pile top at the last insertion \[σ\].
        height: f64,
        /// `checkpoint.bin` is there (the sweep resumes it; without one it starts over).
        checkpoint: bool,
        /// Another process holds the folder ([`crate::io::run_folder::lock`]).
        running: bool,
    },
    /// Nothing of it yet.
    NotStarted,
}

/// One run of a sweep and where it stands.
#[derive(Debug, Clone, PartialEq)]
pub struct RunStatus {
    /// The run's folder, relative to the sweep's `--out`.
    pub dir: String,
    /// Its state.
    pub state: RunState,
    /// The scene's target fill height \[σ\] (deposition; 0 = none).
    pub target_height: f64,
}

/// Where every run of the sweep's share stands, in execution order, without running anything
/// (`janssen sweep … --status`): finished, unfinished (how far, resumable, running now) or not
/// started. Reads only; a bad key or value in the sweep is refused as by [`run_sweep`].
pub fn sweep_status(cfg: &SweepConfig) -> Result<Vec<RunStatus>> {
    if let Some(layout) = &cfg.layout {
        check_layout(layout, &cfg.params)?;
    }
    let mut rows = vec![];
    for (i, r) in cfg.runs().iter().enumerate() {
        if i % cfg.shard.1 != cfg.shard.0 - 1 {
            continue;
        }
        let mut sets = cfg.set.clone();
        sets.extend(r.overrides());
        let scene = crate::dem::Scene::load(&cfg.scene, &sets)?;
        let target_height = match &scene.protocol {
            crate::dem::scene::Protocol::Deposit(d) => d.target_height,
            _ => 0.0,
        };
        let (rel, fin, tmp) = run_paths(cfg, r);
        let state = if fin.join("metrics.json").exists() {
            let rec = crate::dem::run_files::RunRecord::read(&fin)?;
            RunState::Finished {
                grains: rec.grains,
                cpu_seconds: rec.cpu_seconds,
            }
        } else if tmp.is_dir() {
            let dep = tmp.join("deposit.csv");
            let last = match dep.exists() {
                true => crate::dem::run_files::deposit::read_deposit(&dep)?
                    .1
                    .last()
                    .copied(),
                false => None,
            };
            RunState::Unfinished {
                grains: last.map_or(0, |l| l.n),
                height: last.map_or(0.0, |l| l.height),
                checkpoint: tmp.join("checkpoint.bin").exists(),
                running: matches!(crate::io::run_folder::lock(&tmp), Err(Error::Input { .. })),
            }
        } else {
            RunState::NotStarted
        };
        rows.push(RunStatus {
            dir: rel,
            state,
            target_height,
        });
    }
    Ok(rows)
}

/// Parses a run folder name `key=value,...,seed=S` back into its spec.
pub fn parse_name(name: &str) -> Option<RunSpec> {
    let mut values = vec![];
    let mut seed = None;
    for part in name.split(',') {
        let (k, v) = part.split_once('=')?;
        if k == "seed" {
            seed = v.parse().ok();
        } else {
            values.push((k.to_string(), v.parse().ok()?));
        }
    }
    Some(RunSpec {
        values,
        seed: seed?,
    })
}

/// What to do about a damaged sweep table.
pub const TABLE_HINT: &str =
    "regenerate it with janssen sweep (the summary is rewritten from the finished runs), or restore it from git";

/// `None` as `nan`, a value with `$f`: the sweep tables' way of writing a curve maximum that
/// does not exist.
macro_rules! nan_or {
    ($name:ident, $f:literal) => {
        fn $name<S: serde::Serializer>(
            v: &Option<f64>,
            s: S,
        ) -> std::result::Result<S::Ok, S::Error> {
            match v {
                Some(x) => s.collect_str(&format_args!($f, x)),
                None => s.serialize_str("nan"),
            }
        }
    };
}
nan_or!(nan_or_f6, "{:.6}");
nan_or!(nan_or_f2, "{:.2}");

/// A `nan` cell (or a NaN) as `None`.
fn none_if_nan<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> std::result::Result<Option<f64>, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.filter(|x| !x.is_nan()))
}

/// One row of a sweep's `summary.csv`, after its leading columns (the swept parameters'
/// values, one column per key, named by the key): mean and sample std across seeds of each
/// run metric ([`RunMetrics`]) and the maximum of the seed-averaged curve. Written and read
/// back through this struct ([`read_summary`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct SweepSummaryRow {
    /// Seeds (finished runs) of the parameter values.
    pub n_seeds: usize,
    /// Final pile height \[σ\]: mean over seeds.
    #[serde(serialize_with = "fmt::f6")]
    pub final_height_mean: f64,
    /// Its sample std.
    #[serde(serialize_with = "fmt::f6")]
    pub final_height_std: f64,
    /// Final m_a/m: mean.
    #[serde(serialize_with = "fmt::f6")]
    pub final_ratio_mean: f64,
    /// Its std.
    #[serde(serialize_with = "fmt::f6")]
    pub final_ratio_std: f64,
    /// Each run's max m_a/m: mean.
    #[serde(serialize_with = "fmt::f6")]
    pub max_ratio_mean: f64,
    /// Its std.
    #[serde(serialize_with = "fmt::f6")]
    pub max_ratio_std: f64,
    /// Height of each run's max \[σ\]: mean.
    #[serde(serialize_with = "fmt::f6")]
    pub h_at_max_mean: f64,
    /// Its std.
    #[serde(serialize_with = "fmt::f6")]
    pub h_at_max_std: f64,
    /// Wall contacts per unit height \[1/σ\]: mean.
    #[serde(serialize_with = "fmt::f6")]
    pub n_c_mean: f64,
    /// Its std.
    #[serde(serialize_with = "fmt::f6")]
    pub n_c_std: f64,
    /// Steps per insertion: mean.
    #[serde(serialize_with = "fmt::f6")]
    pub steps_per_insertion_mean: f64,
    /// Its std.
    #[serde(serialize_with = "fmt::f6")]
    pub steps_per_insertion_std: f64,
    /// Share of relaxations stopped at the step cap: mean.
    #[serde(serialize_with = "fmt::f6")]
    pub capped_fraction_mean: f64,
    /// Its std.
    #[serde(serialize_with = "fmt::f6")]
    pub capped_fraction_std: f64,
    /// Wall seconds of a run (a timing): mean.
    #[serde(serialize_with = "fmt::f6")]
    pub wall_seconds_mean: f64,
    /// Its std.
    #[serde(serialize_with = "fmt::f6")]
    pub wall_seconds_std: f64,
    /// Max of the seed-averaged curve over the bins every seed has (`nan` without one).
    #[serde(serialize_with = "nan_or_f6", deserialize_with = "none_if_nan")]
    pub curve_max_ratio: Option<f64>,
    /// Its standard error, std/√seeds.
    #[serde(serialize_with = "nan_or_f6", deserialize_with = "none_if_nan")]
    pub curve_max_ratio_sem: Option<f64>,
    /// Height of that bin \[σ\].
    #[serde(serialize_with = "nan_or_f2", deserialize_with = "none_if_nan")]
    pub curve_h_at_max: Option<f64>,
}

impl SweepSummaryRow {
    /// The row of the runs `ms` of one parameter value.
    pub fn of(ms: &[RunMetrics]) -> SweepSummaryRow {
        let stat =
            |f: fn(&RunMetrics) -> f64| metrics::mean_std(&ms.iter().map(f).collect::<Vec<_>>());
        let (final_height_mean, final_height_std) = stat(|m| m.final_height);
        let (final_ratio_mean, final_ratio_std) = stat(|m| m.final_ratio);
        let (max_ratio_mean, max_ratio_std) = stat(|m| m.max_ratio);
        let (h_at_max_mean, h_at_max_std) = stat(|m| m.h_at_max);
        let (n_c_mean, n_c_std) = stat(|m| m.n_c);
        let (steps_per_insertion_mean, steps_per_insertion_std) = stat(|m| m.steps_per_insertion);
        let (capped_fraction_mean, capped_fraction_std) = stat(|m| m.capped_fraction);
        let (wall_seconds_mean, wall_seconds_std) = stat(|m| m.wall_seconds);
        let best = metrics::average_curves(ms)
            .into_iter()
            .filter(|c| c.0 >= metrics::MIN_HEIGHT_FOR_MAX && c.3 == ms.len())
            .fold(None::<(f64, f64, f64, usize)>, |b, c| match b {
                Some(b) if b.1 >= c.1 => Some(b),
                _ => Some(c),
            });
        SweepSummaryRow {
            n_seeds: ms.len(),
            final_height_mean,
            final_height_std,
            final_ratio_mean,
            final_ratio_std,
            max_ratio_mean,
            max_ratio_std,
            h_at_max_mean,
            h_at_max_std,
            n_c_mean,
            n_c_std,
            steps_per_insertion_mean,
            steps_per_insertion_std,
            capped_fraction_mean,
            capped_fraction_std,
            wall_seconds_mean,
            wall_seconds_std,
            curve_max_ratio: best.map(|b| b.1),
            curve_max_ratio_sem: best.map(|b| b.2 / (b.3 as f64).sqrt()),
            curve_h_at_max: best.map(|b| b.0),
        }
    }
}

/// One row of a sweep's `curves.csv`, after its leading swept-parameter columns: one 1σ height
/// bin of the seed-averaged m_a/m.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct CurveRow {
    /// Bin centre \[σ\].
    #[serde(rename = "height_sigma", serialize_with = "fmt::f2")]
    pub height: f64,
    /// Mean m_a/m over the seeds with the bin.
    #[serde(rename = "ratio_mean", serialize_with = "fmt::f6")]
    pub mean: f64,
    /// Its sample std.
    #[serde(rename = "ratio_std", serialize_with = "fmt::f6")]
    pub std: f64,
    /// Seeds with the bin.
    pub n_seeds: usize,
}

/// Rows of a sweep's `summary.csv`: the swept (key, value) pairs and the row.
pub fn read_summary(path: &Path) -> Result<Vec<typed::Led<SweepSummaryRow>>> {
    typed::read_csv_led(path, "n_seeds", TABLE_HINT)
}

/// Rows of a sweep's `curves.csv`: the swept (key, value) pairs and the row.
pub fn read_curves(path: &Path) -> Result<Vec<typed::Led<CurveRow>>> {
    typed::read_csv_led(path, "height_sigma", TABLE_HINT)
}

/// `lead` (the swept parameters' cells) then `line` (a row's cells), comma-joined.
fn led(lead: &[String], line: String) -> String {
    let mut cells = lead.to_vec();
    cells.push(line);
    cells.join(",") + "\n"
}

/// Writes `summary.csv` (mean, std across seeds per parameter value, [`SweepSummaryRow`]) and
/// `curves.csv` ([`CurveRow`]) over every finished run in `out` (whichever invocation or shard
/// made it), sorted by value.
pub fn write_summaries(out: &Path) -> Result<()> {
    let mut found: Vec<RunSpec> = vec![];
    for e in std::fs::read_dir(out).map_err(|e| Error::io(out, e))? {
        let e = e.map_err(|e| Error::io(out, e))?;
        let name = e.file_name().to_string_lossy().to_string();
        if name.starts_with('.') || !e.path().join("metrics.json").exists() {
            continue;
        }
        if let Some(r) = parse_name(&name) {
            found.push(r);
        }
    }
    found.sort_by(|a, b| {
        let va: Vec<f64> = a.values.iter().map(|v| v.1).collect();
        let vb: Vec<f64> = b.values.iter().map(|v| v.1).collect();
        va.partial_cmp(&vb)
            .unwrap_or(std::cmp::Ordering::Equal)
            .then(a.seed.cmp(&b.seed))
    });
    let keys: Vec<String> = found
        .first()
        .map(|r| r.values.iter().map(|v| v.0.clone()).collect())
        .unwrap_or_default();
    type Group = (Vec<(String, f64)>, Vec<RunMetrics>);
    let mut groups: Vec<Group> = vec![];
    for r in &found {
        let dir = out.join(r.name());
        let m = metrics::run_metrics(&dir)?;
        // Keep each run's metrics.json in step with the current definitions.
        write_atomic(dir.join("metrics.json"), m.to_json().as_bytes())?;
        match groups.iter_mut().find(|g| g.0 == r.values) {
            Some(g) => g.1.push(m),
            None => groups.push((r.values.clone(), vec![m])),
        }
    }
    // the runs say what they are: 2D disks in a slot or 3D spheres in a cylinder
    let dimension = match found.first() {
        Some(r) => crate::dem::run_files::RunSummary::read(&out.join(r.name()))?
            .dimension
            .unwrap_or(2),
        None => 2,
    };
    let mut csv = format!(
        "# janssen sweep summary (simulated, {dimension}D DEM): mean and sample std across seeds\n"
    );
    csv.push_str(&led(&keys, typed::csv_header(&SweepSummaryRow::default())?));
    let mut curves =
        format!("# seed-averaged m_a/m in 1σ height bins (simulated, {dimension}D DEM)\n");
    curves.push_str(&led(&keys, typed::csv_header(&CurveRow::default())?));
    for (vals, ms) in &groups {
        let lead: Vec<String> = vals.iter().map(|v| format!("{}", v.1)).collect();
        csv.push_str(&led(&lead, typed::csv_line(&SweepSummaryRow::of(ms))?));
        for c in metrics::average_curves(ms) {
            let row = CurveRow {
                height: c.0,
                mean: c.1,
                std: c.2,
                n_seeds: c.3,
            };
            curves.push_str(&led(&lead, typed::csv_line(&row)?));
        }
    }
    write_atomic(out.join("summary.csv"), csv.as_bytes())?;
    write_atomic(out.join("curves.csv"), curves.as_bytes())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_layout_names_only_the_seed_and_swept_keys() {
        let params = vec![("container.diameter".to_string(), vec![3.0, 4.0])];
        assert!(check_layout("D{container.diameter}/seed{seed}", &params).is_ok());
        assert!(check_layout("mur0.1/seed{seed}", &params).is_ok());
        let e = check_layout("mur{material.mu_r}/seed{seed}", &params)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("--layout") && e.contains("{material.mu_r}"),
            "{e}"
        );
        assert!(
            e.contains("{container.diameter}"),
            "lists the allowed names: {e}"
        );
        for bad in ["D{container.diameter/seed{seed}", "seed}{seed", "D{seed"] {
            let e = check_layout(bad, &params).unwrap_err().to_string();
            assert!(e.contains("unmatched brace"), "{bad}: {e}");
        }
    }

    use super::*;
    use crate::dem::Scene;

    #[test]
    fn the_summary_row_has_a_mean_and_std_column_per_run_metric() {
        let mut want = vec!["n_seeds".to_string()];
        for n in RunMetrics::scalar_names() {
            want.push(format!("{n}_mean"));
            want.push(format!("{n}_std"));
        }
        want.extend(["curve_max_ratio", "curve_max_ratio_sem", "curve_h_at_max"].map(String::from));
        assert_eq!(
            typed::csv_header(&SweepSummaryRow::default()).unwrap(),
            want.join(",")
        );
    }

    #[test]
    fn every_shipped_sweep_table_reads_and_a_missing_column_is_named() {
        let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/dem2d");
        for d in ["sweep-width", "sweep-mu", "sweep-drop"] {
            let s = read_summary(&data.join(d).join("summary.csv")).unwrap();
            assert!(!s.is_empty() && s.iter().all(|r| r.0.len() == 1 && r.1.n_seeds > 0));
            let c = read_curves(&data.join(d).join("curves.csv")).unwrap();
            assert!(c.iter().all(|r| r.1.n_seeds > 0));
        }
        let e = typed::parse_csv_led::<CurveRow>(
            "container.width,height_sigma,ratio_mean,ratio_sd,n_seeds\n4,0.50,1.0,0.1,3\n",
            "curves.csv",
            "height_sigma",
            TABLE_HINT,
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("curves.csv") && e.to_string().contains("ratio_std"),
            "{e}"
        );
        assert_eq!(e.exit_code(), 2);
        let e = typed::parse_csv_led::<CurveRow>(
            "container.width,ratio_mean\n4,1.0\n",
            "curves.csv",
            "height_sigma",
            TABLE_HINT,
        )
        .unwrap_err();
        assert!(e.to_string().contains("no column 'height_sigma'"), "{e}");
    }

    #[test]
    fn swept_whole_numbers_set_integer_and_float_keys_alike() {
        let text = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/models/scenes/deposit3d.toml"
        ))
        .unwrap();
        let params = parse_params(&[
            "protocol.chunk=12".to_string(),
            "container.diameter=8".to_string(),
            "integrator.dt=2e-4".to_string(),
        ])
        .unwrap();
        let run = &plan(&params, 1)[0];
        let s = Scene::parse(&text, "deposit3d.toml", &run.overrides()).unwrap();
        assert_eq!(s.protocol.deposit().unwrap().chunk, 12);
        assert_eq!(s.container.size(), 8.0);
        assert_eq!(s.integrator.dt, 2e-4);
        // a fractional value for an integer key is still refused
        let bad = plan(
            &parse_params(&["protocol.chunk=1.5".to_string()]).unwrap(),
            1,
        );
        assert!(Scene::parse(&text, "deposit3d.toml", &bad[0].overrides()).is_err());
    }
}
