//! `janssen fit`: fit a law (or, with `--compare`, all four) to readings files; print a table,
//! and optionally write a JSON report, an SVG figure and the fitted curves.

use crate::cli::util::{parse_assignment, parse_list};
use crate::continuum::{Geometry, ModelFile, Params};
use crate::error::{Error, Result};
use crate::fit::compare;
use crate::fit::fitter::{self, FitConfig, FitResult, StartValues};
use crate::fit::loss::{Loss, LossKind};
use crate::fit::models::LawKind;
use crate::fit::problem::Choices;
use crate::fit::readings::{self, fmt_size, ReadOptions, Readings};
use crate::fit::report::{self, Comparison, Report};
use crate::fit::solvers::SolverSettings;
use crate::plot::fit::{fit_figure, FitPanelSeries};
use crate::units::Grain;
use std::fmt::Write as _;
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
    /// Model file for start values, fixed a, b, φ and the grain (default: built-in paper
    /// simulation set, Params::default()).
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Geometry of files that do not say (cylinder, slot, square).
    #[arg(long)]
    pub geometry: Option<String>,
    /// Column size in σ for files with no diameter column or comment.
    #[arg(long)]
    pub diameter: Option<f64>,
    /// Grain diameter in mm (lab units; overrides the model file's `[grain]`).
    #[arg(long)]
    pub grain_diameter_mm: Option<f64>,
    /// Grain mass in mg (lab units; overrides the model file's `[grain]`).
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
    /// Start value: NAME=VALUE (any of xi, h_a, h_star, f_c, k, phi, a, b, z0). Repeatable.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Robust loss: linear, soft_l1, huber, cauchy.
    #[arg(long, default_value = "linear")]
    pub loss: String,
    /// Residual scale of the robust loss (in units of the weighted residual).
    #[arg(long, default_value_t = 1.0)]
    pub f_scale: f64,
    /// Nelder–Mead starts of the global stage (0: refine the start only).
    #[arg(long, default_value_t = 4)]
    pub starts: usize,
    /// Nelder–Mead iterations per start.
    #[arg(long, default_value_t = 40)]
    pub nm_iters: u64,
    /// Levenberg–Marquardt tolerance (relative cost decrease, step, gradient).
    #[arg(long, default_value_t = 1e-10)]
    pub tol: f64,
    /// Relative tolerance of the continuum model's exact solver.
    #[arg(long, default_value_t = 1e-10)]
    pub rtol: f64,
    /// Seed for the random starts and the bootstrap.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Bootstrap replicates (pairs bootstrap within each series; with --replicates, cluster
    /// bootstrap over replicates, default 200).
    #[arg(long, default_value_t = 0)]
    pub bootstrap: usize,
    /// Replicate-aware mode: series with the same geometry and size are replicates (seeds);
    /// errors include the scatter between them (cluster bootstrap, `janssen ensemble`).
    #[arg(long, conflicts_with_all = ["compare", "svg", "curve"])]
    pub replicates: bool,
    /// Predict max(m_a/m) − 1 at these sizes (σ): list 10,20 or START:STOP:N.
    #[arg(long)]
    pub predict_diameter: Option<String>,
    /// Write the JSON report here.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write the figure (readings, fitted curves, m_a = m, residuals) here.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Write the fitted curves as CSV here.
    #[arg(long)]
    pub curve: Option<PathBuf>,
}

fn split_names(v: &[String]) -> Vec<String> {
    v.iter()
        .flat_map(|s| s.split(','))
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .collect()
}

/// Runs `janssen fit`.
pub fn run(args: Args, quiet: bool) -> Result<()> {
    let t0 = Instant::now();
    let args = *args.options;
    let law: LawKind = args.law.parse()?;
    let loss = Loss {
        kind: args.loss.parse::<LossKind>()?,
        f_scale: args.f_scale,
    };
    if !(loss.f_scale.is_finite() && loss.f_scale > 0.0) {
        return Err(Error::input("--f-scale", "must be > 0", "e.g. --f-scale 2"));
    }
    if !(args.rtol > 0.0 && args.rtol < 1e-2 && args.tol > 0.0 && args.tol < 1e-2) {
        return Err(Error::input(
            "--rtol/--tol",
            "tolerances must be in (0, 1e-2)",
            "e.g. --rtol 1e-10",
        ));
    }
    let model = args.model.as_ref().map(ModelFile::load).transpose()?;
    let geometry: Option<Geometry> = args
        .geometry
        .as_deref()
        .map(|g| {
            g.parse().map_err(|_| {
                Error::input(
                    "--geometry",
                    format!("unknown geometry '{g}'"),
                    "allowed: cylinder, slot, square",
                )
            })
        })
        .transpose()?;
    if let Some(d) = args.diameter {
        if !(d.is_finite() && d > 0.0) {
            return Err(Error::input(
                "--diameter",
                format!("{d} is not > 0"),
                "column size in σ, e.g. --diameter 10",
            ));
        }
    }
    let grain = match (args.grain_diameter_mm, args.grain_mass_mg) {
        (Some(d), Some(m)) => {
            if !(d > 0.0 && m > 0.0 && d.is_finite() && m.is_finite()) {
                return Err(Error::input(
                    "--grain-diameter-mm/--grain-mass-mg",
                    "must be > 0",
                    "e.g. --grain-diameter-mm 5.94 --grain-mass-mg 112.6",
                ));
            }
            Some(Grain {
                diameter_mm: d,
                mass_mg: m,
            })
        }
        (None, None) => model.as_ref().and_then(|m| m.grain),
        _ => {
            return Err(Error::input(
                "--grain-diameter-mm/--grain-mass-mg",
                "give both or neither",
                "e.g. --grain-diameter-mm 5.94 --grain-mass-mg 112.6",
            ))
        }
    };
    let sets: Vec<(String, f64)> = args
        .set
        .iter()
        .map(|s| parse_assignment(s, "--set"))
        .collect::<Result<_>>()?;
    let mut fix = Vec::new();
    for f in &args.fix {
        if f.contains('=') {
            let (n, v) = parse_assignment(f, "--fix")?;
            fix.push((n, Some(v)));
        } else {
            fix.push((f.trim().to_string(), None));
        }
    }
    let choices = Choices {
        free: split_names(&args.free),
        fix,
        per_series: split_names(&args.per_series),
    };
    fitter::check_names(&choices)?;
    let base = |size: f64| -> Result<Params> {
        let mut p = match &model {
            Some(m) => m.params_for(size)?,
            None => Params::default(),
        };
        for (n, v) in &sets {
            if n != "z0" {
                p.set(n, *v).map_err(|_| {
                    Error::input(
                        "--set",
                        format!("unknown parameter '{n}'"),
                        format!("allowed: {}, z0", Params::NAMES.join(", ")),
                    )
                })?;
            }
        }
        for (n, v) in &choices.fix {
            if let (Some(v), true) = (v, n != "z0") {
                p.set(n, *v)?;
            }
        }
        Ok(p)
    };
    let phi = base(10.0)?.phi;
    let opts = ReadOptions {
        geometry,
        diameter: args.diameter,
        grain,
        phi,
    };
    let readings = readings::read_files(&args.files, &opts)?;
    let per_series = readings
        .series
        .iter()
        .map(|s| base(s.column.size))
        .collect::<Result<Vec<_>>>()?;
    let z0 = sets
        .iter()
        .rev()
        .find(|(n, _)| n == "z0")
        .map(|x| x.1)
        .unwrap_or(per_series[0].h_star);
    let cfg = FitConfig {
        choices,
        starts: StartValues { per_series, z0 },
        loss,
        solver: SolverSettings {
            starts: args.starts,
            seed: args.seed,
            nm_iters: args.nm_iters,
            refine: 2,
            tol: args.tol,
            lm_iters: 200,
        },
        rtol: args.rtol,
        bootstrap: args.bootstrap,
        bootstrap_seed: args.seed,
        predict_diameters: match &args.predict_diameter {
            Some(t) => {
                let v = parse_list(t, "--predict-diameter", false)?;
                if v.iter().any(|d| *d <= 0.0) {
                    return Err(Error::input(
                        "--predict-diameter",
                        "sizes must be > 0",
                        "e.g. --predict-diameter 10,20,40",
                    ));
                }
                v
            }
            None => vec![],
        },
    };

    if args.replicates {
        return crate::cli::ensemble::run_fit_replicates(
            law,
            &readings,
            &cfg,
            args.bootstrap,
            args.seed,
            args.out.as_deref(),
            quiet,
        );
    }
    let fits: Vec<FitResult> = if args.compare {
        fitter::fit_all(&readings.series, &cfg)?
    } else {
        vec![fitter::fit(law, &readings.series, &cfg)?]
    };
    let comparison = args.compare.then(|| {
        let rows: Vec<(String, f64, usize, usize)> = fits
            .iter()
            .map(|f| (f.law.name().to_string(), f.outcome.chi2, f.n, f.p))
            .collect();
        let (rows, best) = compare::table(&rows, readings.weighted());
        let next = rows
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != best)
            .map(|(_, r)| r.delta_aic)
            .fold(f64::INFINITY, f64::min);
        Comparison {
            preferred: rows[best].law.clone(),
            delta_aic_next: next,
            rows,
        }
    });
    let main_fit = match &comparison {
        Some(c) => fits
            .iter()
            .find(|f| f.law.name() == c.preferred)
            .expect("preferred law fitted"),
        None => &fits[0],
    };

    if !quiet {
        let mut out = report::data_header(&readings);
        for f in &fits {
            out.push('\n');
            out.push_str(&report::fit_table(f, std::ptr::eq(f, main_fit)));
        }
        if let Some(c) = &comparison {
            out.push('\n');
            out.push_str(&report::comparison_table(c));
        }
        print!("{out}");
    }
    if let Some(path) = &args.svg {
        write_svg(path, &readings, main_fit, &cfg)?;
        if !quiet {
            println!("wrote {}", path.display());
        }
    }
    if let Some(path) = &args.curve {
        write_curves(path, &readings, main_fit, &cfg)?;
        if !quiet {
            println!("wrote {}", path.display());
        }
    }
    if let Some(path) = &args.out {
        let rep = Report {
            program: format!("janssen {}", env!("CARGO_PKG_VERSION")),
            files: args.files.iter().map(|p| p.display().to_string()).collect(),
            provenance: readings.provenance.clone(),
            notes: readings.notes.clone(),
            series: Report::series_info(&readings),
            n_readings: readings.len(),
            weighted: readings.weighted(),
            loss,
            solver: cfg.solver,
            model_rtol: cfg.rtol,
            fits: fits.clone(),
            comparison: comparison.clone(),
            seconds: t0.elapsed().as_secs_f64(),
        };
        let json = serde_json::to_string_pretty(&rep)
            .map_err(|e| Error::runtime(format!("cannot serialize the report: {e}")))?;
        crate::io::write_atomic(path, json.as_bytes())?;
        if !quiet {
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}

/// Fitted m_a/m on a fine height grid for series `s`.
fn curve(
    readings: &Readings,
    fit: &FitResult,
    cfg: &FitConfig,
    s: usize,
) -> Result<Vec<(f64, f64)>> {
    let ser = &readings.series[s];
    let hmax = ser.points.iter().map(|p| p.height).fold(0.0, f64::max) * 1.03;
    let n = 300;
    let h: Vec<f64> = (1..=n).map(|i| hmax * i as f64 / n as f64).collect();
    let law = fit.law.build(cfg.rtol);
    let r = law.ratio(&fit.values(s), &ser.column, &h)?;
    Ok(h.into_iter().zip(r).collect())
}

fn write_svg(path: &PathBuf, readings: &Readings, fit: &FitResult, cfg: &FitConfig) -> Result<()> {
    let law = fit.law.build(cfg.rtol);
    let weighted = readings.weighted();
    let mut panels = Vec::new();
    for (s, ser) in readings.series.iter().enumerate() {
        let h: Vec<f64> = ser.points.iter().map(|p| p.height).collect();
        let r = law.ratio(&fit.values(s), &ser.column, &h)?;
        panels.push(FitPanelSeries {
            name: ser.name.clone(),
            data: ser
                .points
                .iter()
                .map(|p| {
                    (
                        p.height,
                        p.apparent_mass / p.added_mass,
                        p.std.unwrap_or(0.0) / p.added_mass,
                    )
                })
                .collect(),
            curve: curve(readings, fit, cfg, s)?,
            residuals: ser
                .points
                .iter()
                .zip(&r)
                .map(|(p, ri)| {
                    let d = p.apparent_mass - p.added_mass * ri;
                    (
                        p.height,
                        if weighted {
                            d / p.std.unwrap_or(1.0)
                        } else {
                            d
                        },
                    )
                })
                .collect(),
        });
    }
    let title = format!(
        "janssen fit: {} law, reduced χ² = {:.3}",
        fit.law.name(),
        fit.reduced_chi2
    );
    let label = if weighted {
        "(m_a − fit)/std"
    } else {
        "m_a − fit (M)"
    };
    fit_figure(path, &title, &panels, label)
}

fn write_curves(
    path: &PathBuf,
    readings: &Readings,
    fit: &FitResult,
    cfg: &FitConfig,
) -> Result<()> {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# janssen fit: fitted {} curves (m = ρAh with φ of the fit)",
        fit.law.name()
    );
    s.push_str("series,geometry,diameter_sigma,height_sigma,ratio,added_mass_M,apparent_mass_M\n");
    for (i, ser) in readings.series.iter().enumerate() {
        let phi = cfg.starts.per_series[i].phi;
        let rho_a = ser.column.bulk_density(phi) * ser.column.area();
        for (h, r) in curve(readings, fit, cfg, i)? {
            let _ = writeln!(
                s,
                "{},{},{},{:.6},{:.8},{:.6},{:.6}",
                ser.name,
                ser.column.geometry,
                fmt_size(ser.column.size),
                h,
                r,
                rho_a * h,
                rho_a * h * r
            );
        }
    }
    crate::io::write_atomic(path, s.as_bytes())
}
