//! A scene's protocol run to completion, with its outputs: what `janssen simulate` and
//! `janssen sweep` call. Writes `final.csv`, `summary.json`, `contacts.csv`, `snapshot.svg`,
//! `scene.toml` (the resolved scene) and per protocol `trajectory.lammpstrj`,
//! `deposit.csv` (+ `readings.csv`, settled records in the fit toolkit's format;
//! 2D: `deposit_wall_contacts.csv`; snapshots `wall_contacts_h{H}.csv`, `contacts_h{H}.csv`)
//! with `checkpoint.bin`, `displacement.csv`. On a blow-up the last good state is written
//! before the error. Disks and spheres run through the same generic code ([`run_dim`]).

use super::dim::{Three, Two};
use super::engine::EngineN;
use super::output::{self, Checkpoint, DumpWriter, RunTotals};
use super::protocols::RelaxReport;
use super::protocols::{self, add_one, deposit, fire, relax, run as runp, Guard, RelaxParams};
use super::run_files::summary::{RunSummary, StageSeconds};
use super::scene::{Dimension, ProtocolKind, Scene};
use super::snapshot_view::{DrawSnapshot, SnapshotView};
use super::snapshots;
use super::wall_stream;
use super::walls::{WallGeometry, BOTTOM};
use crate::error::{Error, Result};
use crate::io::write_atomic;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// How to run a scene.
#[derive(Debug, Clone)]
pub struct SimOptions {
    /// Output folder (created).
    pub out: PathBuf,
    /// Resume a killed deposition from `out/checkpoint.bin`; a finished run is left as it is.
    pub resume: bool,
    /// Replace a folder that holds a run (built beside it and swapped in; a checkpoint is
    /// discarded). Without it, such a folder is refused unless `resume`.
    pub force: bool,
    /// Threads for the engine (1 = serial; every count gives the same bits).
    pub threads: usize,
    /// Hide progress bars.
    pub quiet: bool,
    /// When a deposition writes its checkpoint.
    pub checkpoint: CheckpointPolicy,
    /// Draws `snapshot.svg` when the scene asks for it (`[output] snapshot`); `None` writes
    /// no picture. The command line passes `janssen::plot::dem::snapshot`.
    pub draw_snapshot: Option<DrawSnapshot>,
}

/// What a run produced.
#[derive(Debug, Clone)]
pub struct SimReport {
    /// The summary also written to `summary.json`.
    pub summary: RunSummary,
    /// Human-readable result lines.
    pub lines: Vec<String>,
    /// Notes (e.g. insertions that hit the step cap).
    pub notes: Vec<String>,
    /// The run was already complete (`--resume` on a finished run): nothing was changed.
    pub already_complete: bool,
}

/// Runs `scene` with its own dimension.
pub fn simulate(scene: &Scene, opts: &SimOptions) -> Result<SimReport> {
    match scene.dimension {
        Dimension::Two => run_dim::<Two>(scene, opts),
        Dimension::Three => run_dim::<Three>(scene, opts),
    }
}

fn bar(len: u64, quiet: bool, what: &str) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::new(len);
    pb.set_style(
        ProgressStyle::with_template(&format!(
            "{what} [{{elapsed_precise}}] {{bar:40}} {{pos}}/{{len}} (eta {{eta}})"
        ))
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    log_lines(&pb, what);
    pb
}

/// The progress of a deposition, counted towards what ends it: the pile top against
/// `target_height` (in hundredths of σ) when the run has one, else the insertions against
/// `n_insert`.
struct DepositBar {
    pb: ProgressBar,
    target: f64,
    /// A plain line at every update (stderr not a terminal and `JANSSEN_LOG_EVERY=0`).
    log_each: Option<Instant>,
}

impl DepositBar {
    fn new(quiet: bool, target: f64, n_insert: usize) -> DepositBar {
        if target <= 0.0 {
            return DepositBar {
                pb: bar(n_insert as u64, quiet, "deposit"),
                target,
                log_each: None,
            };
        }
        let pb = if quiet {
            ProgressBar::hidden()
        } else {
            let pb = ProgressBar::new((target * 100.0).round() as u64);
            pb.set_style(
                ProgressStyle::with_template(
                    "deposit [{elapsed_precise}] {bar:40} {msg} (eta {eta}, the cost per grain grows with the pile)",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            if log_every().is_some() {
                log_lines(&pb, "deposit");
            }
            pb
        };
        let log_each = (!quiet && log_every().is_none() && !std::io::stderr().is_terminal())
            .then(Instant::now);
        DepositBar {
            pb,
            target,
            log_each,
        }
    }

    fn set(&self, grains: usize, height: f64) {
        if self.target <= 0.0 {
            self.pb.set_position(grains as u64);
            return;
        }
        let len = self.pb.length().unwrap_or(0);
        self.pb
            .set_position(((height * 100.0).round().max(0.0) as u64).min(len));
        let msg = format!("pile top {height:.2}σ of {}σ, {grains} grains", self.target);
        if let Some(t0) = self.log_each {
            eprintln!("deposit: {msg} after {:.0} s", t0.elapsed().as_secs_f64());
        }
        self.pb.set_message(msg);
    }
}

/// Seconds between progress lines when stderr is a log file, not a terminal (environment
/// variable `JANSSEN_LOG_EVERY` overrides it; `0`: a deposition prints a line at every record).
pub const LOG_EVERY_SECONDS: u64 = 10;

/// `JANSSEN_LOG_EVERY` in seconds: `Some(seconds)`, or `None` for `0` (a line per update).
fn log_every() -> Option<u64> {
    match std::env::var("JANSSEN_LOG_EVERY")
        .ok()
        .and_then(|v| v.parse::<u64>().ok())
    {
        Some(0) => None,
        Some(v) => Some(v),
        None => Some(LOG_EVERY_SECONDS),
    }
}

/// When stderr is not a terminal (a log file, a batch job), the bar draws nothing: print a
/// plain line with position, length and elapsed time every [`LOG_EVERY_SECONDS`] instead,
/// until the bar is finished or dropped.
fn log_lines(pb: &ProgressBar, what: &str) {
    if std::io::stderr().is_terminal() {
        return;
    }
    // `0`: the deposition prints its own line per record ([`DepositBar`]); others every 10 s
    let every = log_every().unwrap_or(LOG_EVERY_SECONDS);
    let weak = pb.downgrade();
    let what = what.to_string();
    std::thread::spawn(move || {
        let t0 = Instant::now();
        let mut last = Instant::now();
        loop {
            std::thread::sleep(std::time::Duration::from_millis(200));
            let Some(pb) = weak.upgrade() else { break };
            if pb.is_finished() {
                break;
            }
            if last.elapsed().as_secs() >= every {
                last = Instant::now();
                let msg = pb.message();
                if msg.is_empty() {
                    eprintln!(
                        "{what}: {}/{} after {:.0} s",
                        pb.position(),
                        pb.length().unwrap_or(0),
                        t0.elapsed().as_secs_f64()
                    );
                } else {
                    eprintln!("{what}: {msg} after {:.0} s", t0.elapsed().as_secs_f64());
                }
            }
        }
    });
}

/// A spinner with elapsed time for protocols of unknown length (cleared on drop).
struct Spinner(ProgressBar);

impl Spinner {
    fn new(quiet: bool, what: &str) -> Spinner {
        if quiet {
            return Spinner(ProgressBar::hidden());
        }
        let pb = ProgressBar::new_spinner();
        pb.set_style(
            ProgressStyle::with_template("{spinner} {msg} [{elapsed_precise}]")
                .unwrap_or_else(|_| ProgressStyle::default_spinner()),
        );
        pb.set_message(what.to_string());
        pb.enable_steady_tick(std::time::Duration::from_millis(200));
        Spinner(pb)
    }
}

impl Drop for Spinner {
    fn drop(&mut self) {
        self.0.finish_and_clear();
    }
}

/// The resolved scene as written to `scene.toml` (the identity of a run).
pub fn scene_text(scene: &Scene) -> Result<String> {
    toml::to_string(scene).map_err(|e| Error::runtime(format!("cannot serialise the scene: {e}")))
}

/// The keys whose values differ between two resolved scenes (`section.key`).
pub fn scene_differences(a: &str, b: &str) -> Vec<String> {
    fn flat(prefix: &str, v: &toml::Value, out: &mut Vec<(String, String)>) {
        match v {
            toml::Value::Table(t) => {
                for (k, v) in t {
                    let key = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    flat(&key, v, out);
                }
            }
            other => out.push((prefix.to_string(), other.to_string())),
        }
    }
    let parse = |s: &str| s.parse::<toml::Table>().map(toml::Value::Table).ok();
    let (Some(va), Some(vb)) = (parse(a), parse(b)) else {
        return vec!["(unreadable scene.toml)".into()];
    };
    let (mut fa, mut fb) = (vec![], vec![]);
    flat("", &va, &mut fa);
    flat("", &vb, &mut fb);
    let mut keys: Vec<String> = fa.iter().chain(&fb).map(|(k, _)| k.clone()).collect();
    keys.sort();
    keys.dedup();
    keys.into_iter()
        .filter(|k| {
            let get =
                |f: &Vec<(String, String)>| f.iter().find(|(kk, _)| kk == k).map(|x| x.1.clone());
            get(&fa) != get(&fb)
        })
        .map(|k| {
            let get = |f: &Vec<(String, String)>| {
                f.iter()
                    .find(|(kk, _)| *kk == k)
                    .map(|x| x.1.clone())
                    .unwrap_or_else(|| "(absent)".into())
            };
            format!("{k}: {} → {}", get(&fa), get(&fb))
        })
        .collect()
}

/// Runs a scene in dimension `D`.
pub fn run_dim<D: WallGeometry>(scene: &Scene, opts: &SimOptions) -> Result<SimReport> {
    let out = opts.out.clone();
    let resolved = scene_text(scene)?;
    if opts.resume && opts.force {
        return Err(Error::input(
            "--resume/--force",
            "--resume continues the run in the folder, --force replaces it",
            "give one of them",
        ));
    }
    // the folder is held from here on: no second process reads or writes this run meanwhile
    let mut hold = match out.is_dir() {
        true => Some(crate::io::run_folder::lock(&out)?),
        false => None,
    };
    if opts.resume {
        if let Ok(old) = std::fs::read_to_string(out.join("scene.toml")) {
            if old != resolved {
                let diff = scene_differences(&old, &resolved);
                return Err(Error::input(
                    "--resume",
                    format!(
                        "{} was made from a different scene: {}",
                        out.display(),
                        diff.join("; ")
                    ),
                    "resume with the same scene file and --set flags, or use a new --out folder",
                ));
            }
            if out.join("summary.json").exists() {
                let v = RunSummary::read(&out)?;
                {
                    if v.is_complete() {
                        return Ok(SimReport {
                            summary: v,
                            lines: vec![format!(
                                "{} is already complete: nothing to do",
                                out.display()
                            )],
                            notes: vec![],
                            already_complete: true,
                        });
                    }
                }
            }
        }
    }
    if opts.resume && scene.protocol.kind() != ProtocolKind::Deposit {
        return Err(Error::input(
            "--resume",
            format!("protocol '{}' does not checkpoint", scene.protocol.kind()),
            "only kind = \"deposit\" runs can be resumed; drop --resume",
        ));
    }
    // a scene that cannot run is refused before its folder is touched
    let mut eng = EngineN::<D>::from_scene(scene)?;
    check_start(scene, &eng)?;
    if opts.force {
        // the new run's first file is written in a fresh folder that then takes the old one's place
        crate::io::run_folder::replace(&out, |d| {
            write_atomic(d.join("scene.toml"), resolved.as_bytes())
        })?;
        hold = Some(crate::io::run_folder::lock(&out)?);
    } else {
        if !opts.resume {
            if let Some(e) = crate::io::run_folder::refusal(&out, "janssen simulate", true) {
                return Err(e);
            }
        }
        std::fs::create_dir_all(&out).map_err(|e| Error::io(&out, e))?;
        if hold.is_none() {
            hold = Some(crate::io::run_folder::lock(&out)?);
        }
        write_atomic(out.join("scene.toml"), resolved.as_bytes())?;
    }
    let _hold = hold;
    eng.set_threads(opts.threads);
    let mut guard = Guard::from_scene(scene);
    let mut st = RunState::start(opts.threads);
    let result = run_protocol(scene, opts, &out, &mut eng, &mut guard, &mut st);
    if let Err(e) = result {
        if matches!(e, Error::Input { .. }) {
            return Err(e);
        }
        if let Some(s) = &guard.last_good {
            write_atomic(
                out.join("final.csv"),
                output::final_csv(s, eng.density).as_bytes(),
            )?;
            return Err(Error::runtime(format!(
                "{e}\n  the last good state (step {}) is in {}",
                s.step,
                out.join("final.csv").display()
            )));
        }
        return Err(e);
    }
    let (cpu, wall) = st.spent();
    output::write_final(&eng, &out.join("final.csv"))?;
    let t = Instant::now();
    if scene.output.contacts {
        output::write_contacts(&eng, &out.join("contacts.csv"))?;
    }
    if let (true, Some(draw)) = (scene.output.snapshot, opts.draw_snapshot) {
        let title = format!("{}: {} grains, step {}", scene.name, eng.n(), eng.step);
        draw(&SnapshotView::of(&eng), &title, &out.join("snapshot.svg"))?;
    }
    eng.timers.observe += t.elapsed().as_secs_f64();
    // the engine runs serially below MIN_GRAINS_PER_THREAD grains per thread
    let used = if opts.threads > 1 && eng.n() >= super::engine::MIN_GRAINS_PER_THREAD * opts.threads
    {
        opts.threads
    } else {
        1
    };
    let this_process = st.t0.elapsed().as_secs_f64();
    let resumed = st.prior.1 > 0.0;
    let mut summary = run_summary(scene, &eng, &st, wall, cpu, used);
    summary.threads_requested = Some(opts.threads);
    summary.resumed = Some(resumed);
    summary.wall_seconds_this_process = Some(this_process);
    write_atomic(out.join("summary.json"), summary.text()?.as_bytes())?;
    let _ = std::fs::remove_file(out.join("checkpoint.bin"));
    let wt = &eng.wall_totals;
    let lines = vec![
        format!(
            "{}: {}D, protocol {}, {} grains, {} steps in {} ({:.2} M particle-steps/s, {})",
            scene.name,
            D::N,
            scene.protocol.kind(),
            eng.n(),
            eng.step,
            if resumed {
                format!(
                    "{this_process:.2} s in this process after a resume, {wall:.2} s in total"
                )
            } else {
                format!("{wall:.2} s")
            },
            eng.particle_steps as f64 / wall.max(1e-9) / 1e6,
            match (used, opts.threads) {
                (1, 1) => "1 thread".to_string(),
                (1, r) => format!(
                    "1 thread: {r} requested, but piles under {} grains run serially",
                    super::engine::MIN_GRAINS_PER_THREAD * r
                ),
                (u, _) => format!("{u} threads"),
            }
        ),
        format!(
            "  kinetic energy {:.3e}, base force (vertical) {:.6}, weight {:.6}, wall friction (vertical) {:.6}",
            eng.kinetic_energy(),
            wt[BOTTOM].force[D::UP],
            eng.weight(),
            eng.wall_vertical_force()
        ),
        format!("  wrote {}", out.display()),
    ];
    let mut notes = vec![];
    // Deposition caps each insertion at protocol.max_steps (as the paper's LAMMPS runs do) and
    // records the steps taken; other protocols must reach equilibrium.
    let capped = st.reports.iter().filter(|r| !r.converged).count();
    if scene.protocol.kind() == ProtocolKind::Deposit {
        if capped > 0 {
            notes.push(format!(
                "note: {capped} of {} insertions stopped at protocol.max_steps = {} before the thresholds were met",
                st.reports.len(),
                RelaxParams::from_scene(scene).max_steps
            ));
        }
    } else if let Some(r) = st.reports.iter().find(|r| !r.converged) {
        return Err(protocols::not_converged(r, "relaxation"));
    }
    Ok(SimReport {
        summary,
        lines,
        notes,
        already_complete: false,
    })
}

/// Overlap, as a fraction of the smaller diameter, above which two initial grains are an
/// input error (the first steps would fling them apart: a "runaway kinetic energy" stop).
pub const MAX_START_OVERLAP: f64 = 0.1;

/// Checks the initial state a user wrote: some grain to simulate (or a protocol that adds
/// them), and no pair of grains overlapping by more than [`MAX_START_OVERLAP`] (the pair is
/// named). Deep overlaps are searched by brute force up to 20 000 grains.
fn check_start<D: WallGeometry>(scene: &Scene, eng: &EngineN<D>) -> Result<()> {
    let n = eng.n();
    if n == 0 && scene.protocol.kind() != ProtocolKind::Deposit {
        return Err(Error::input(
            "scene",
            format!(
                "{} has no grains and protocol '{}' adds none: the run would be empty",
                scene.name, scene.protocol.kind()
            ),
            "give [[particles]], particles_csv or a [generator], or use protocol.kind = \"deposit\"",
        ));
    }
    if n > 20_000 {
        return Ok(());
    }
    let mut worst: Option<(f64, usize, usize)> = None;
    for i in 0..n {
        let pi = eng.pos(i);
        for j in i + 1..n {
            let pj = eng.pos(j);
            let d2: f64 = (0..D::N).map(|k| (pi[k] - pj[k]).powi(2)).sum();
            let (ri, rj) = (eng.radius[i], eng.radius[j]);
            let overlap = (ri + rj - d2.sqrt()) / (2.0 * ri.min(rj));
            if overlap > MAX_START_OVERLAP && worst.is_none_or(|w| overlap > w.0) {
                worst = Some((overlap, i, j));
            }
        }
    }
    if let Some((o, i, j)) = worst {
        let at = |k: usize| {
            let p = eng.pos(k);
            (0..D::N)
                .map(|c| format!("{:.4}", p[c]))
                .collect::<Vec<_>>()
                .join(", ")
        };
        return Err(Error::input(
            "scene: initial particles",
            format!(
                "grains {i} at ({}) and {j} at ({}) overlap by {:.0} % of the smaller diameter",
                at(i),
                at(j),
                100.0 * o
            ),
            format!(
                "move them apart (overlaps above {:.0} % blow the pile up in the first steps); ids count from 0 in the order given",
                100.0 * MAX_START_OVERLAP
            ),
        ));
    }
    Ok(())
}

/// Protocol bookkeeping for the summary.
#[derive(Debug)]
struct RunState {
    reports: Vec<RelaxReport>,
    insertions: usize,
    threads: usize,
    t0: Instant,
    cpu0: f64,
    /// CPU and wall seconds of earlier processes (a resumed deposition).
    prior: (f64, f64),
    /// Snapshots written before the checkpoint that a resumed run did not find on disk.
    missing_snapshots: Vec<String>,
}

impl RunState {
    fn start(threads: usize) -> RunState {
        RunState {
            reports: vec![],
            insertions: 0,
            threads,
            t0: Instant::now(),
            cpu0: cpu_seconds(threads),
            prior: (0.0, 0.0),
            missing_snapshots: vec![],
        }
    }

    /// CPU and wall seconds of the whole run so far, earlier processes included.
    fn spent(&self) -> (f64, f64) {
        (
            self.prior.0 + cpu_seconds(self.threads) - self.cpu0,
            self.prior.1 + self.t0.elapsed().as_secs_f64(),
        )
    }

    fn totals(&self) -> RunTotals {
        let (cpu_seconds, wall_seconds) = self.spent();
        RunTotals {
            cpu_seconds,
            wall_seconds,
            reports: self.reports.clone(),
        }
    }
}

fn run_protocol<D: WallGeometry>(
    scene: &Scene,
    opts: &SimOptions,
    out: &Path,
    eng: &mut EngineN<D>,
    guard: &mut Guard<D>,
    st: &mut RunState,
) -> Result<()> {
    let p = &scene.protocol;
    let quiet = opts.quiet;
    let rp = RelaxParams::from_scene(scene);
    eng.setup();
    guard.check(eng)?;
    match p.kind() {
        ProtocolKind::Run => {
            let steps = p.run_steps();
            let every = scene.output.dump_every;
            let mut dump = if every > 0 {
                Some(DumpWriter::create(&out.join("trajectory.lammpstrj"))?)
            } else {
                None
            };
            let pb = bar(steps, quiet, "run");
            runp::run(
                eng,
                guard,
                steps,
                every,
                |e| match dump.as_mut() {
                    Some(d) => d.frame(e),
                    None => Ok(()),
                },
                |k| pb.set_position(k),
            )?;
            pb.finish_and_clear();
            if let Some(d) = dump {
                d.commit()?;
            }
        }
        ProtocolKind::Relax | ProtocolKind::Fire => {
            let _spin = Spinner::new(quiet, "relaxing");
            let r = if p.uses_fire() {
                fire::fire(eng, guard, &rp, &fire::FireParams::default())?
            } else {
                relax::relax(eng, guard, &rp)?
            };
            st.reports.push(r);
        }
        ProtocolKind::AddOne => {
            let a = add_one::AddOne::from_scene(scene);
            let spin = Spinner::new(quiet, "add-one: relax, add, relax");
            let r = add_one::add_one(eng, guard, &rp, &a)?;
            drop(spin);
            st.reports.push(r.before);
            st.reports.push(r.after);
            let axes = ["x", "y", "z"];
            let mut t = String::from("id");
            for a in &axes[..D::N] {
                t.push_str(&format!(",{a}"));
            }
            for a in &axes[..D::N] {
                t.push_str(&format!(",d{a}"));
            }
            t.push('\n');
            for (i, (d, x0)) in r.displacement.iter().zip(&r.x0).enumerate() {
                t.push_str(&i.to_string());
                for k in 0..D::N {
                    t.push_str(&format!(",{:.12}", x0[k]));
                }
                for k in 0..D::N {
                    t.push_str(&format!(",{:.9e}", d[k]));
                }
                t.push('\n');
            }
            write_atomic(out.join("displacement.csv"), t.as_bytes())?;
        }
        ProtocolKind::Deposit => deposit_protocol(scene, opts, out, eng, guard, st)?,
    }
    Ok(())
}

/// A per-insertion file that grows by appending: its header is written once (atomically) when
/// the run starts, each record's rows are appended and flushed, and a resumed run cuts it
/// back to the length its checkpoint recorded.
struct Appended {
    name: &'static str,
    path: PathBuf,
    file: std::fs::File,
    len: u64,
}

impl Appended {
    /// Starts the file with `head` (a fresh run), or cuts it back to `len` (a resume).
    fn open(out: &Path, name: &'static str, head: &str, resume_len: Option<u64>) -> Result<Self> {
        use std::io::Seek;
        let path = out.join(name);
        let len = match resume_len {
            None => {
                write_atomic(&path, head.as_bytes())?;
                head.len() as u64
            }
            Some(l) => l,
        };
        let mut file = std::fs::OpenOptions::new()
            .write(true)
            .open(&path)
            .map_err(|e| Error::io(&path, e))?;
        let on_disk = file.metadata().map_err(|e| Error::io(&path, e))?.len();
        if on_disk < len {
            return Err(Error::input(
                path.display().to_string(),
                format!(
                    "the file has {on_disk} bytes, fewer than the {len} its checkpoint recorded"
                ),
                "the run folder was changed after the checkpoint: start the run again with --force",
            ));
        }
        file.set_len(len).map_err(|e| Error::io(&path, e))?;
        file.seek(std::io::SeekFrom::End(0))
            .map_err(|e| Error::io(&path, e))?;
        Ok(Appended {
            name,
            path,
            file,
            len,
        })
    }

    fn append(&mut self, rows: &[String]) -> Result<()> {
        use std::io::Write;
        if rows.is_empty() {
            return Ok(());
        }
        let mut t = String::new();
        for r in rows {
            t.push_str(r);
            t.push('\n');
        }
        self.file
            .write_all(t.as_bytes())
            .and_then(|_| self.file.flush())
            .map_err(|e| Error::io(&self.path, e))?;
        self.len += t.len() as u64;
        Ok(())
    }
}

/// When a deposition writes its checkpoint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckpointPolicy {
    /// After every this many relaxations (0 = by time only).
    pub every_insertions: usize,
    /// At the first relaxation this many seconds after the last checkpoint.
    pub every_seconds: f64,
}

impl Default for CheckpointPolicy {
    fn default() -> Self {
        CheckpointPolicy {
            every_insertions: 0,
            every_seconds: 30.0,
        }
    }
}

fn deposit_protocol<D: WallGeometry>(
    scene: &Scene,
    opts: &SimOptions,
    out: &Path,
    eng: &mut EngineN<D>,
    guard: &mut Guard<D>,
    st: &mut RunState,
) -> Result<()> {
    let quiet = opts.quiet;
    let dp = deposit::DepositParams::from_scene(scene);
    let hash = output::scene_hash(scene)?;
    let ck_path = out.join("checkpoint.bin");
    let mut start = 0;
    // Old checkpoints carry their rows; new ones the appended files' lengths.
    let mut old_rows: Option<[Vec<String>; 3]> = None;
    let mut lengths: Vec<(String, u64)> = vec![];
    if opts.resume && ck_path.exists() {
        let ck = Checkpoint::<D>::read(&ck_path)?;
        if ck.scene_hash != hash {
            return Err(Error::input(
                "--resume",
                format!("{} was written for a different scene or --set values", ck_path.display()),
                "resume with the same scene file and --set flags, or remove the checkpoint to start over",
            ));
        }
        eng.restore(&ck.state)?;
        start = ck.done;
        if ck.lengths.is_empty() {
            old_rows = Some([ck.rows, ck.wall_rows, ck.readings]);
        }
        lengths = ck.lengths;
        st.prior = (ck.totals.cpu_seconds, ck.totals.wall_seconds);
        st.reports = ck.totals.reports;
        if !quiet {
            eprintln!("resuming after insertion {start} (step {})", eng.step);
        }
    } else if opts.resume && !quiet {
        eprintln!(
            "no checkpoint in {}: starting from the beginning",
            out.display()
        );
    }
    let geometry = if D::N == 2 { "slot" } else { "cylinder" };
    let header = format!(
        "# janssen deposit: scene={} seed={} (simulated, {}D DEM)\n# geometry={geometry} diameter_sigma={}\n",
        scene.name,
        scene.seed,
        D::N,
        scene.container.size()
    );
    let mu_wall = if scene.effects.wall_friction {
        scene.material.mu_wall()
    } else {
        0.0
    };
    let pb = DepositBar::new(quiet, dp.target_height, dp.n_insert);
    pb.set(start, if start > 0 { eng.top() } else { 0.0 });
    let mut heads: Vec<(&'static str, String)> = vec![
        ("deposit.csv", format!("{header}{}\n", deposit::CSV_COLUMNS)),
        ("readings.csv", snapshots::readings_csv(scene, &[])),
    ];
    if D::N == 2 {
        heads.push((
            "deposit_wall_contacts.csv",
            format!("{header}{}\n", deposit::WALL_CSV_COLUMNS),
        ));
    }
    if scene.output.anatomy {
        heads.push(("anatomy.csv", anatomy_head(&header)));
    }
    if scene.output.wall_stream {
        heads.push(("fw_bins.csv", wall_stream::bins_head(&header)));
    }
    let track = scene.output.wall_track_every;
    if track > 0 {
        heads.push(("wall_track.csv", wall_stream::track_head(&header, track)));
    }
    let mut files = vec![];
    for (k, (name, head)) in heads.iter().enumerate() {
        let resume_len = if opts.resume && start > 0 {
            match &old_rows {
                Some(rows) => {
                    // an old checkpoint: the files are rebuilt from its rows
                    let mut t = head.clone();
                    if let Some(rs) = [Some(&rows[0]), Some(&rows[2]), Some(&rows[1])]
                        .get(k)
                        .copied()
                        .flatten()
                    {
                        rs.iter().for_each(|r| {
                            t.push_str(r);
                            t.push('\n');
                        });
                    }
                    write_atomic(out.join(name), t.as_bytes())?;
                    Some(t.len() as u64)
                }
                None => Some(
                    lengths
                        .iter()
                        .find(|(n, _)| n == name)
                        .map(|l| l.1)
                        .ok_or_else(|| {
                            Error::input(
                                ck_path.display().to_string(),
                                format!("the checkpoint records no length for {name}"),
                                "the checkpoint is from another kind of run: start again with --force",
                            )
                        })?,
                ),
            }
        } else {
            None
        };
        files.push(Appended::open(out, name, head, resume_len)?);
    }
    let mut snaps = snapshots::Snapshots::new(scene, out);
    if start > 0 {
        snaps.restore(&lengths);
        st.missing_snapshots = snaps.missing();
        if !st.missing_snapshots.is_empty() {
            eprintln!(
                "warning: {}: the checkpoint says {} written before it, but {} not on disk \
                 (an unfinished run folder copied or committed without its new files?); the run \
                 goes on and its summary.json lists them under missing_snapshots (start again \
                 with --force for a complete folder)",
                out.display(),
                st.missing_snapshots.join(", "),
                if st.missing_snapshots.len() == 1 {
                    "it is"
                } else {
                    "they are"
                }
            );
        }
    }
    let policy = opts.checkpoint;
    let mut since = (0usize, Instant::now());
    let done = deposit::deposit(eng, guard, &dp, start, |e, rec| {
        for f in files.iter_mut() {
            match f.name {
                "deposit.csv" => f.append(&[rec.csv_row()])?,
                "readings.csv" => f.append(
                    &snapshots::readings_row(scene, rec)
                        .into_iter()
                        .collect::<Vec<_>>(),
                )?,
                "deposit_wall_contacts.csv" => f.append(&rec.wall_rows(mu_wall))?,
                "fw_bins.csv" => f.append(&wall_stream::bins_rows(rec))?,
                "wall_track.csv" => f.append(&wall_stream::track_rows(rec, track))?,
                _ => f.append(&anatomy_row(rec).into_iter().collect::<Vec<_>>())?,
            }
        }
        snaps.after_record(e, rec)?;
        st.reports.push(rec.relax);
        st.insertions = rec.n;
        since.0 += 1;
        let due = (policy.every_insertions > 0 && since.0 >= policy.every_insertions)
            || since.1.elapsed().as_secs_f64() >= policy.every_seconds;
        if due {
            Checkpoint {
                scene_hash: hash,
                done: rec.n,
                state: e.snapshot(),
                rows: vec![],
                wall_rows: vec![],
                readings: vec![],
                totals: st.totals(),
                lengths: files
                    .iter()
                    .map(|f| (f.name.to_string(), f.len))
                    .chain(snaps.state())
                    .collect(),
            }
            .write(&ck_path)?;
            since = (0, Instant::now());
        }
        pb.set(rec.n, rec.height);
        Ok(())
    })?;
    pb.pb.finish_and_clear();
    st.insertions = done;
    if scene.output.wall_stream {
        let w = wall_stream::Window::ALL;
        let bins = wall_stream::fw_stream_of_run(out, w)?;
        let what = format!(
            "janssen {}D DEM deposition, scene={} seed={}",
            D::N,
            scene.name,
            scene.seed
        );
        write_atomic(
            out.join("fw_stream.csv"),
            wall_stream::fw_stream_csv(&bins, &what, w).as_bytes(),
        )?;
    }
    Ok(())
}

/// Header of `anatomy.csv`.
fn anatomy_head(header: &str) -> String {
    use protocols::relax::{CLASSES, PROBES};
    let mut t = format!(
        "{header}# anatomy of each relaxation (observed every check_every/10 steps): fall = steps until a new grain feels a contact; bounces = steps until translational KE per grain < {:e}; met_<rule> = steps until <rule> first held (empty: not within this relaxation); at the end: KE per grain (translational, rotational), shares of the KE held by the new grains, rattlers (fewer contacts than the dimension), floor grains and the rest (bulk), the largest force and torque imbalance |F|/(m g), |T|/(m g R) and the class of the grain with the largest force imbalance\n",
        protocols::relax::BOUNCE_KE
    );
    t.push_str("n,steps,settled,fall,bounces");
    for (name, _) in PROBES {
        t.push_str(&format!(",met_{name}"));
    }
    t.push_str(",ke_trans,ke_rot");
    for c in CLASSES {
        t.push_str(&format!(",share_{c}_trans,share_{c}_rot"));
    }
    t.push_str(",max_force_ratio,max_torque_ratio,worst\n");
    t
}

/// One `anatomy.csv` row of a record (none without a trace).
fn anatomy_row<D: crate::dem::dim::Dim>(rec: &deposit::InsertionRecord<D>) -> Option<String> {
    use protocols::relax::CLASSES;
    let (t, r) = rec.anatomy.as_ref()?;
    let opt = |v: Option<u64>| v.map(|v| v.to_string()).unwrap_or_default();
    let mut s = format!(
        "{},{},{},{},{}",
        rec.n,
        rec.steps,
        rec.relax.converged as u8,
        opt(t.fall),
        opt(t.bounces)
    );
    for m in t.met {
        s.push_str(&format!(",{}", opt(m)));
    }
    s.push_str(&format!(",{:.4e},{:.4e}", r.ke_trans, r.ke_rot));
    for c in r.shares {
        s.push_str(&format!(",{:.4},{:.4}", c[0], c[1]));
    }
    s.push_str(&format!(
        ",{:.4e},{:.4e},{}",
        r.imbalance.0, r.imbalance.1, CLASSES[r.worst]
    ));
    Some(s)
}

fn run_summary<D: WallGeometry>(
    scene: &Scene,
    eng: &EngineN<D>,
    st: &RunState,
    wall: f64,
    cpu: f64,
    threads: usize,
) -> RunSummary {
    let wt = &eng.wall_totals;
    let t = eng.timers;
    let steps_total: u64 = eng.step;
    let settled = st.reports.iter().filter(|r| r.converged).count();
    let force = |k: usize| (0..D::N).map(|i| wt[k].force[i]).collect::<Vec<f64>>();
    let two = D::N == 2;
    RunSummary {
        name: scene.name.clone(),
        dimension: Some(D::N),
        protocol: scene.protocol.kind(),
        complete: Some(true),
        engine: Some(format!("janssen {}", env!("CARGO_PKG_VERSION"))),
        threads: Some(threads),
        threads_requested: None,
        resumed: None,
        grains: Some(eng.n()),
        // the walls as they are: two side walls of a slot (disks), one cylinder wall (spheres)
        disks: two.then(|| eng.n()),
        spheres: (!two).then(|| eng.n()),
        steps: steps_total,
        kinetic_energy: eng.kinetic_energy(),
        base_force: force(BOTTOM),
        left_wall_force: two.then(|| force(0)),
        right_wall_force: two.then(|| force(1)),
        cylinder_wall_force: (!two).then(|| force(0)),
        wall_friction_vertical: eng.wall_vertical_force(),
        weight: eng.weight(),
        max_net_force: eng.max_net_force(),
        insertions: st.insertions,
        steps_per_grain: Some(if st.insertions > 0 {
            steps_total as f64 / st.insertions as f64
        } else {
            0.0
        }),
        settled_fraction: Some(if st.reports.is_empty() {
            1.0
        } else {
            settled as f64 / st.reports.len() as f64
        }),
        relaxations: st.reports.len(),
        relax_converged: st.reports.iter().all(|r| r.converged),
        capped: Some(st.reports.iter().filter(|r| !r.converged).count()),
        missing_snapshots: st.missing_snapshots.clone(),
        // every kind states the rule and the chunk (the defaults where it has none)
        equilibrium: Some(RelaxParams::from_scene(scene).rule),
        chunk: Some(deposit::DepositParams::from_scene(scene).chunk),
        last_relax: st.reports.last().copied(),
        terms: eng.terms(),
        neighbour_builds: eng.list.builds,
        cpu_seconds: Some(cpu),
        wall_seconds: Some(wall),
        wall_seconds_this_process: None,
        timings_seconds: StageSeconds {
            neighbours: t.neighbours,
            forces: t.forces,
            integrate: t.integrate,
            sync: Some(t.sync),
            observe: t.observe,
            total: wall,
        },
        particle_steps_per_second: if wall > 0.0 {
            eng.particle_steps as f64 / wall
        } else {
            0.0
        },
    }
}

/// CPU seconds (user + system) of the calling thread when the engine runs serially (a sweep
/// job), else of the whole process, from /proc; 0 where unavailable.
pub fn cpu_seconds(threads: usize) -> f64 {
    let file = if threads <= 1 {
        "/proc/thread-self/stat"
    } else {
        "/proc/self/stat"
    };
    let Ok(s) = std::fs::read_to_string(file) else {
        return 0.0;
    };
    // fields after the command name in parentheses: utime is field 14, stime 15 (1-based)
    let rest = match s.rfind(')') {
        Some(k) => &s[k + 2..],
        None => return 0.0,
    };
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = 100.0; // USER_HZ on Linux
    let get = |k: usize| f.get(k).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (get(11) + get(12)) / tick
}
