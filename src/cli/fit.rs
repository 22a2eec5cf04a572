//! `janssen fit`: fit a law (or, with `--compare`, all four) to readings files; print the
//! tables, and write the JSON report (`--out`), the figure (`--svg`) and the fitted curves
//! (`--curve`). The fit itself is [`janssen::fit::job::FitJob`]; the options and their
//! translation into one are in `fit_options`.

use crate::cli::fit_options::{job, Options};
use crate::cli::util::Text;
use janssen::error::{Error, Result};
use janssen::fit::problem::READINGS_EVALUATED;
use janssen::fit::report;
use janssen::io::output::{check_distinct, write_all, Output};
use std::time::Instant;

/// Arguments of `janssen fit` (boxed: the options are many, the command enum stays small).
#[derive(Debug, clap::Args)]
pub struct Args {
    /// All options.
    #[command(flatten)]
    pub options: Box<Options>,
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
        return crate::cli::ensemble_twin::run_fit_replicates(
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
        items.push((
            x,
            janssen::plot::fit::fit_run_svg(&run).map(String::into_bytes),
        ));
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
