//! `janssen fit`: fit a law (or, with `--compare`, all four) to readings files; print the
//! tables, and write the JSON report (`--out`), the figure (`--svg`) and the fitted curves
//! (`--curve`). The fit itself is [`janssen::fit::job::FitJob`].

use crate::cli::util::{
    grain_from, need_grain, parse_assignment, parse_geometry, parse_range, Text,
};
use janssen::continuum::ModelFile;
use janssen::error::{Error, Result};
use janssen::fit::job::FitJob;
use janssen::fit::loss::{Loss, LossKind};
use janssen::fit::problem::{Choices, Weights, READINGS_EVALUATED};
use janssen::fit::readings::Reduce;
use janssen::fit::report;
use janssen::fit::solvers::SolverSettings;
use janssen::io::output::{check_distinct, write_all, Output};
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `janssen fit` (boxed: the options are many, the command enum stays small).
#[derive(Debug, clap::Args)]
pub struct Args {
    /// All options.
    #[command(flatten)]
    pub options: Box<Options>,
}

/// The options of `janssen fit`.
#[derive(Debug, clap::Args)]
pub struct Options {
    /// Readings files (CSV; see README "Fitting readings"). Several files: one series each
    /// unless their series/diameter columns say otherwise.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Law to fit: hydrostatic, janssen, janssen-offset, reverse.
    #[arg(long, default_value = "reverse")]
    pub law: String,
    /// Fit all four laws and compare them by χ², AIC, BIC and ΔAIC.
    #[arg(long)]
    pub compare: bool,
    /// Model file for start values, the fixed φ, a, b and the grain (default: the paper's
    /// simulation set, ξ = h_a = 5.6σ, h* = 10.5σ, F_c = −0.36 Mg, k = 0.14, φ = 0.6, no grain).
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Residual weights: relative (residual / the reading expected from the fit), absolute
    /// (equal weights) or column (the apparent_mass_std column). Default: column when every reading has a std, else
    /// relative.
    #[arg(long, value_name = "relative|absolute|column")]
    pub weights: Option<String>,
    /// Geometry of files that do not say (cylinder, slot, square).
    #[arg(long)]
    pub geometry: Option<String>,
    /// Column size in σ for files with no diameter column or comment.
    #[arg(long, conflicts_with = "diameter_mm", allow_negative_numbers = true)]
    pub diameter: Option<f64>,
    /// Column size in mm for files with no diameter column (needs the grain).
    #[arg(long, allow_negative_numbers = true)]
    pub diameter_mm: Option<f64>,
    /// Grain diameter in mm (lab units; overrides the model file's [grain]).
    #[arg(long)]
    pub grain_diameter_mm: Option<f64>,
    /// Grain mass in mg (lab units; overrides the model file's [grain]).
    #[arg(long)]
    pub grain_mass_mg: Option<f64>,
    /// Also fit these parameters (e.g. phi, a, b). Repeatable or comma-separated.
    #[arg(long, value_name = "NAME")]
    pub free: Vec<String>,
    /// Hold a parameter at its start value or at VALUE: NAME[=VALUE]. Repeatable.
    #[arg(long, value_name = "NAME[=VALUE]")]
    pub fix: Vec<String>,
    /// One value of this parameter per series (e.g. k). Repeatable or comma-separated.
    #[arg(long, value_name = "NAME")]
    pub per_series: Vec<String>,
    /// Start value: NAME=VALUE (any of xi, h_a, h_star, f_c, k, phi, a, b, z0; σ and Mg).
    /// Repeatable.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Robust loss: linear, soft_l1, huber, cauchy.
    #[arg(long, default_value = "linear")]
    pub loss: String,
    /// Residual scale of the robust loss (in units of the weighted residual).
    #[arg(long, default_value = "1")]
    pub f_scale: f64,
    /// Nelder–Mead starts of the global stage (0: refine the start only).
    #[arg(long, default_value_t = 4)]
    pub starts: usize,
    /// Nelder–Mead iterations per start.
    #[arg(long, default_value_t = 40)]
    pub nm_iters: u64,
    /// Levenberg–Marquardt tolerance (relative cost decrease, step, gradient).
    #[arg(long, default_value = "1e-10")]
    pub tol: f64,
    /// Relative tolerance of the continuum model's exact solver.
    #[arg(long, default_value = "1e-10")]
    pub rtol: f64,
    /// Seed for the random starts and the bootstrap.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Bootstrap replicates (pairs bootstrap within each series; with --replicates, cluster
    /// bootstrap over replicates, default 200).
    #[arg(long, default_value_t = 0)]
    pub bootstrap: usize,
    /// Replicate-aware mode: series with the same geometry and size are replicates (seeds);
    /// errors include the scatter between them (cluster bootstrap, as `janssen ensemble fit`).
    #[arg(long, conflicts_with_all = ["compare", "svg", "curve"])]
    pub replicates: bool,
    /// Predict max(m_a/m) − 1 at these sizes in σ: a list 10,20 or START:STOP:n=N.
    #[arg(long, conflicts_with = "predict_diameter_mm")]
    pub predict_diameter: Option<String>,
    /// Predict max(m_a/m) − 1 at these sizes in mm (needs the grain).
    #[arg(long)]
    pub predict_diameter_mm: Option<String>,
    /// The JSON report (every number, with iterations, cost evaluations, seconds); `-` for
    /// stdout.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The figure (readings, fitted curves, m_a = m, residuals) as SVG; `-` for stdout.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// The fitted curves as CSV; `-` for stdout.
    #[arg(long)]
    pub curve: Option<PathBuf>,
    /// Print the JSON report on stdout instead of the text tables.
    #[arg(long)]
    pub json: bool,
    /// Average each N consecutive readings of a series into one before fitting (long logger
    /// files: 36 000 readings at --bin 100 fit as 360); the report says so.
    #[arg(long, value_name = "N", conflicts_with = "thin")]
    pub bin: Option<usize>,
    /// Keep every N-th reading of a series before fitting; the report says so.
    #[arg(long, value_name = "N")]
    pub thin: Option<usize>,
}

fn split_names(v: &[String]) -> Vec<String> {
    v.iter()
        .flat_map(|s| s.split(','))
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .collect()
}

/// The fit these options describe (files not yet read).
pub fn job(o: &Options) -> Result<FitJob> {
    let model = o.model.as_ref().map(ModelFile::load).transpose()?;
    let grain = grain_from(o.grain_diameter_mm, o.grain_mass_mg, model.as_ref())?;
    let mut fix = Vec::new();
    for f in &o.fix {
        if f.contains('=') {
            let (n, v) = parse_assignment(f, "--fix")?;
            fix.push((n, Some(v)));
        } else {
            fix.push((f.trim().to_string(), None));
        }
    }
    let diameter = match (o.diameter, o.diameter_mm) {
        (Some(d), _) => Some(d),
        (None, Some(mm)) => Some(need_grain(grain, "--diameter-mm")?.mm_to_sigma(mm)),
        (None, None) => None,
    };
    let predict_diameters = match (&o.predict_diameter, &o.predict_diameter_mm) {
        (Some(t), _) => parse_range(t, "--predict-diameter")?,
        (None, Some(t)) => {
            let g = need_grain(grain, "--predict-diameter-mm")?;
            parse_range(t, "--predict-diameter-mm")?
                .into_iter()
                .map(|d| g.mm_to_sigma(d))
                .collect()
        }
        (None, None) => vec![],
    };
    Ok(FitJob {
        files: o.files.clone(),
        law: o.law.parse()?,
        compare: o.compare,
        model,
        geometry: parse_geometry(o.geometry.as_deref())?,
        diameter,
        grain,
        choices: Choices {
            free: split_names(&o.free),
            fix,
            per_series: split_names(&o.per_series),
        },
        starts: o
            .set
            .iter()
            .map(|s| parse_assignment(s, "--set"))
            .collect::<Result<_>>()?,
        weights: o
            .weights
            .as_deref()
            .map(str::parse::<Weights>)
            .transpose()?,
        loss: Loss {
            kind: o.loss.parse::<LossKind>()?,
            f_scale: o.f_scale,
        },
        solver: SolverSettings {
            starts: o.starts,
            seed: o.seed,
            nm_iters: o.nm_iters,
            refine: 2,
            tol: o.tol,
            lm_iters: 200,
        },
        rtol: o.rtol,
        bootstrap: o.bootstrap,
        bootstrap_seed: o.seed,
        predict_diameters,
        reduce: match (o.bin, o.thin) {
            (Some(n), _) => Some(Reduce::Bin(n)),
            (None, Some(n)) => Some(Reduce::Thin(n)),
            (None, None) => None,
        },
    })
}

/// Prints a line every few seconds while a long fit runs (readings evaluated so far), so that
/// a fit of 10⁶ readings does not look hung, on a terminal or in a log file alike.
struct FitProgress {
    stop: std::sync::Arc<std::sync::atomic::AtomicBool>,
    handle: Option<std::thread::JoinHandle<()>>,
}

impl FitProgress {
    fn start(n_readings: usize, quiet: bool) -> FitProgress {
        use std::sync::atomic::{AtomicBool, Ordering};
        let stop = std::sync::Arc::new(AtomicBool::new(false));
        if quiet || n_readings < 100_000 {
            return FitProgress { stop, handle: None };
        }
        let flag = stop.clone();
        let handle = std::thread::spawn(move || {
            let t0 = Instant::now();
            let base = READINGS_EVALUATED.load(Ordering::Relaxed);
            let mut last = Instant::now();
            while !flag.load(Ordering::Relaxed) {
                std::thread::sleep(std::time::Duration::from_millis(100));
                if last.elapsed().as_secs_f64() >= 5.0 {
                    last = Instant::now();
                    let evals = (READINGS_EVALUATED.load(Ordering::Relaxed) - base) as f64
                        / n_readings as f64;
                    eprintln!(
                        "fit: {:.0} s, {evals:.0} model evaluations of {n_readings} readings",
                        t0.elapsed().as_secs_f64()
                    );
                }
            }
        });
        FitProgress {
            stop,
            handle: Some(handle),
        }
    }
}

impl Drop for FitProgress {
    fn drop(&mut self) {
        self.stop.store(true, std::sync::atomic::Ordering::Relaxed);
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

/// Runs `janssen fit`.
pub fn run(args: Args, quiet: bool) -> Result<()> {
    let t0 = Instant::now();
    let o = *args.options;
    // Outputs are checked before any work: a folder or an unwritable place fails now.
    let out = Output::optional("--out", o.out.as_ref())?;
    let svg = Output::optional("--svg", o.svg.as_ref())?;
    let curve = Output::optional("--curve", o.curve.as_ref())?;
    let outs: Vec<&Output> = out.iter().chain(svg.iter()).chain(curve.iter()).collect();
    check_distinct(&outs)?;
    if o.json && outs.iter().any(|x| x.is_stdout()) {
        return Err(Error::input(
            "--json",
            "--json prints on stdout, and so does an output given as -",
            "send the other output to a file, or drop --json",
        ));
    }
    let job = job(&o)?;
    job.validate()?;
    let readings = job.read()?;
    for w in &readings.warnings {
        eprintln!("warning: {w}");
    }
    if o.replicates {
        let cfg = job.config_for(&readings)?;
        return crate::cli::ensemble::run_fit_replicates(
            job.law,
            &readings,
            &cfg,
            o.bootstrap,
            o.seed,
            o.out.as_deref(),
            quiet,
        );
    }
    let progress = FitProgress::start(readings.len(), quiet);
    let run = job.run_on(readings)?;
    drop(progress);
    let text = Text {
        to_stderr: outs.iter().any(|x| x.is_stdout()),
        quiet,
    };
    let mut rep = run.report(t0.elapsed().as_secs_f64());
    let extrapolated = run.extrapolation_notes();
    rep.notes.extend(extrapolated.iter().cloned());
    let json = serde_json::to_string_pretty(&rep)
        .map_err(|e| Error::runtime(format!("cannot serialize the report: {e}")));
    if o.json {
        let j = json.as_ref().map_err(|e| Error::runtime(e.to_string()))?;
        crate::cli::util::print_out(&format!("{j}\n"));
    } else {
        let mut s = report::data_header(&run.readings);
        for (i, f) in run.fits.iter().enumerate() {
            s.push('\n');
            s.push_str(&report::fit_table(f, i == run.main));
        }
        if let Some(c) = &run.comparison {
            s.push('\n');
            s.push_str(&report::comparison_table(c));
        }
        for n in &extrapolated {
            s.push_str(&format!("note: {n}\n"));
        }
        text.result(&s);
    }
    let mut items = Vec::new();
    if let Some(x) = &svg {
        items.push((x, run.figure_svg().map(String::into_bytes)));
    }
    if let Some(x) = &curve {
        items.push((x, run.curves_csv().map(String::into_bytes)));
    }
    if let Some(x) = &out {
        let bytes = match &json {
            Ok(j) => Ok(j.clone().into_bytes()),
            Err(e) => Err(Error::runtime(e.to_string())),
        };
        items.push((x, bytes));
    }
    for w in write_all(items)? {
        text.chatter(&format!("wrote {w}\n"));
    }
    Ok(())
}
