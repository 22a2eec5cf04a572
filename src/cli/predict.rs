//! `janssen predict`: m_a/m(h) and the characteristic heights of one column from a model file.

use crate::cli::util::{parse_assignment, parse_step_range};
use crate::continuum::{Column, Geometry, KSource, Model, ModelFile, Solver, SolverKind, Summary};
use crate::error::{Error, Result};
use crate::plot::xy::{Mark, Series, XyPlot};
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `janssen predict`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Model file (models/*.toml).
    #[arg(long)]
    pub model: PathBuf,
    /// Column size in grain diameters σ: D (cylinder), W (slot) or L (square).
    #[arg(long)]
    pub diameter: f64,
    /// Column heights START:STOP:STEP in σ.
    #[arg(long, default_value = "0.1:40:0.1")]
    pub heights: String,
    /// Geometry, parameter overrides and solver.
    #[command(flatten)]
    pub model_args: ModelArgs,
    /// Write the curve as CSV: h_over_sigma,m_over_M,ma_over_M,ma_over_m.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write an SVG of m_a/m vs h.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Print a JSON summary instead of text.
    #[arg(long)]
    pub json: bool,
}

/// The flags `predict` and `scaling` share: geometry, `--set` overrides and the solver.
#[derive(Debug, Clone, clap::Args)]
pub struct ModelArgs {
    /// Column geometry: cylinder, slot or square (default: the model file's).
    #[arg(long)]
    pub geometry: Option<String>,
    /// Override a model parameter: NAME=VALUE (xi, h_a, h_star, f_c, k, phi, a, b,
    /// anomaly_min_diameter). Repeatable.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Solver: exact, dopri5, dop853, rk4.
    #[arg(long, default_value = "exact")]
    pub solver: String,
    /// Relative tolerance (exact, dopri5, dop853).
    #[arg(long, default_value_t = 1e-12)]
    pub rtol: f64,
    /// Absolute tolerance on Δ = Σ − ρgz (dopri5, dop853).
    #[arg(long, default_value_t = 1e-14)]
    pub atol: f64,
    /// Number of steps (rk4).
    #[arg(long, default_value_t = 4000)]
    pub steps: usize,
}

impl ModelArgs {
    /// The solver these flags choose.
    pub fn solver(&self) -> Result<Solver> {
        parse_solver(&self.solver, self.rtol, self.atol, self.steps)
    }
}

/// A model built from a model file, a size, a geometry and `--set` overrides, with notes on how.
pub struct Built {
    /// The model.
    pub model: Model,
    /// The file it came from.
    pub file: ModelFile,
    /// How k was obtained.
    pub k_source: KSource,
    /// Human-readable notes (k interpolation, suppression, overrides).
    pub notes: Vec<String>,
}

/// Loads `path` and builds the model for `size` (σ) in `geometry` with `--set` overrides.
pub fn build_model(
    path: &std::path::Path,
    size: f64,
    geometry: Option<&str>,
    sets: &[String],
) -> Result<Built> {
    let file = ModelFile::load(path)?;
    let geometry: Geometry = match geometry {
        Some(g) => g.parse().map_err(|_| {
            Error::input(
                "--geometry",
                format!("unknown geometry '{g}'"),
                "allowed values: cylinder, slot, square",
            )
        })?,
        None => file.geometry(),
    };
    let column = Column::new(geometry, size).map_err(|_| {
        Error::input(
            "--diameter",
            format!("column size must be a finite number > 0 (got {size})"),
            "give D (or W, L) in grain diameters σ, e.g. --diameter 8",
        )
    })?;
    let mut params = file.params_for(size)?;
    let (_, mut k_source) = file.k_for(size)?;
    let mut notes = Vec::new();
    for s in sets {
        let (name, value) = parse_assignment(s, "--set")?;
        params.set(&name, value).map_err(|e| match e {
            Error::Input { message, hint, .. } => {
                Error::input(format!("--set {name}"), message, hint)
            }
            other => other,
        })?;
        if name == "k" {
            k_source = KSource::Single;
        }
        notes.push(format!("--set {name} = {value}"));
    }
    params.validate().map_err(|e| match e {
        Error::Input {
            location,
            message,
            hint,
        } => Error::input(format!("{} ({location})", path.display()), message, hint),
        other => other,
    })?;
    match k_source {
        KSource::Interpolated => notes.push(format!(
            "k = {:.4} interpolated in ln D from the model's [k_by_diameter] table",
            params.k
        )),
        KSource::Clamped => notes.push(format!(
            "k = {:.4}: D = {size} is outside the [k_by_diameter] table; held at the nearest entry",
            params.k
        )),
        _ => {}
    }
    let model = Model::new(params, column)?;
    if model.profile().suppressed {
        notes.push(format!(
            "D = {size}σ < anomaly_min_diameter = {}σ: no wedge can form, F_c taken as 0 (paper SM)",
            params.anomaly_min_diameter
        ));
    }
    Ok(Built {
        model,
        file,
        k_source,
        notes,
    })
}

/// Parses `--solver` with its knobs.
pub fn parse_solver(name: &str, rtol: f64, atol: f64, steps: usize) -> Result<Solver> {
    let s = name.parse::<SolverKind>()?.with(rtol, atol, steps);
    s.validate()?;
    Ok(s)
}

fn fmt_opt(v: Option<f64>, digits: usize) -> String {
    v.map(|x| format!("{x:.digits$}"))
        .unwrap_or_else(|| "none".into())
}

/// Runs `janssen predict`.
pub fn run(args: Args, _quiet: bool) -> Result<()> {
    let ma = &args.model_args;
    let built = build_model(&args.model, args.diameter, ma.geometry.as_deref(), &ma.set)?;
    let solver = ma.solver()?;
    let heights = parse_step_range(&args.heights, "--heights")?;
    if heights[0] <= 0.0 {
        return Err(Error::input(
            "--heights",
            format!("START = {} must be > 0 (m_a/m is 0/0 at h = 0)", heights[0]),
            "start the range above 0, e.g. 0.1:40:0.1",
        ));
    }
    let m = &built.model;
    let t0 = Instant::now();
    let sol = crate::continuum::solve_with_estimate(&m.profile(), &heights, &solver)?;
    let seconds = t0.elapsed().as_secs_f64();
    let summary = m.summary(&solver)?;
    let rho = m.density();
    let area = m.column.area();
    let rows: Vec<[f64; 4]> = heights
        .iter()
        .zip(&sol.deviation)
        .map(|(&h, &d)| {
            let mm = rho * area * h;
            let ma = area * (rho * h + d);
            [h, mm, ma, 1.0 + d / (rho * h)]
        })
        .collect();
    if let Some(out) = &args.out {
        let mut w = crate::io::AtomicWriter::create(out)?;
        let mut text = String::from("h_over_sigma,m_over_M,ma_over_M,ma_over_m\n");
        for r in &rows {
            text.push_str(&format!("{},{},{},{}\n", r[0], r[1], r[2], r[3]));
        }
        w.write_all(text.as_bytes())
            .map_err(|e| Error::io(out, e))?;
        w.commit()?;
    }
    if let Some(svg) = &args.svg {
        let mut p = XyPlot::new(
            &format!(
                "{}: m_a/m vs filling height, {} {} = {}σ",
                built.file.name,
                m.column.geometry,
                if m.column.geometry == Geometry::Slot {
                    "W"
                } else {
                    "D"
                },
                args.diameter
            ),
            "filling height h / σ",
            "m_a / m",
        );
        p.series.push(Series::new(
            format!("model ({})", solver.name()),
            rows.iter().map(|r| (r[0], r[3])).collect(),
            Mark::Line,
            0,
        ));
        p.h_lines.push((1.0, "m_a = m (hydrostatic)".into()));
        p.v_lines.push((summary.h_a, "h_a".into()));
        p.v_lines.push((summary.h_star, "h*".into()));
        if let Some(hd) = summary.h_d {
            if hd <= heights[heights.len() - 1] {
                p.v_lines.push((hd, "h_d".into()));
            }
        }
        p.save(svg)?;
    }
    if args.json {
        let v = summary_json(&built, &summary, &solver, &sol, seconds, heights.len());
        println!("{}", serde_json::to_string_pretty(&v).expect("json"));
    } else {
        print_summary(&built, &summary, &solver, &sol, seconds, heights.len());
    }
    Ok(())
}

fn summary_json(
    b: &Built,
    s: &Summary,
    solver: &Solver,
    sol: &crate::continuum::Solution,
    seconds: f64,
    n: usize,
) -> serde_json::Value {
    serde_json::json!({
        "model": b.file.name,
        "geometry": b.model.column.geometry.name(),
        "diameter": b.model.column.size,
        "params": b.model.params,
        "solver": solver.name(),
        "solver_settings": solver,
        "max_ratio": s.max_ratio,
        "excess": s.excess,
        "excess_analytic": s.excess_analytic,
        "h_a": s.h_a,
        "h_star": s.h_star,
        "h_d": s.h_d,
        "h_d_text": s.h_d.map(|h| format!("{h}")).unwrap_or_else(|| "none".into()),
        "m_inf": s.m_inf,
        "sigma_inf": s.sigma_inf,
        "rho": s.rho,
        "n_c": s.n_c,
        "anomaly_suppressed": s.anomaly_suppressed,
        "points": n,
        "evaluations": sol.work.evaluations,
        "steps": sol.work.steps,
        "rejected": sol.work.rejected,
        "error_estimate": sol.error_estimate,
        "seconds": seconds,
        "notes": b.notes,
    })
}

fn print_summary(
    b: &Built,
    s: &Summary,
    solver: &Solver,
    sol: &crate::continuum::Solution,
    seconds: f64,
    n: usize,
) {
    let m = &b.model;
    println!(
        "model {} | {} size {}σ | solver {}",
        b.file.name, m.column.geometry, m.column.size, solver
    );
    println!(
        "  rho = {:.6} | n_c = {:.4}/σ | k = {} | F_c = {} Mg",
        s.rho,
        s.n_c,
        m.params.k,
        m.profile().f_c
    );
    println!(
        "  max m_a/m = {:.10} at h* = {}σ   (excess {:.6e}; Eq. maxan {:.6e})",
        s.max_ratio, s.h_star, s.excess, s.excess_analytic
    );
    println!(
        "  h_a = {}σ | h_d = {} | m_inf = {} M",
        s.h_a,
        s.h_d
            .map(|h| format!("{h:.6}σ"))
            .unwrap_or_else(|| "none".into()),
        fmt_opt(s.m_inf, 4)
    );
    println!(
        "  {} heights in {:.3} ms | {} evaluations, {} steps | error estimate {}",
        n,
        seconds * 1e3,
        sol.work.evaluations,
        sol.work.steps,
        sol.error_estimate
            .map(|e| format!("{e:.1e}"))
            .unwrap_or_else(|| "n/a".into())
    );
    for note in &b.notes {
        println!("  note: {note}");
    }
}
