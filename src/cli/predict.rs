//! `janssen predict`: m_a/m(h) and the characteristic heights of one column from a model file.

use crate::cli::util::{
    grain_from, parse_geometry, parse_overrides, parse_range, sizes_sigma, Text, RANGE_FORMS,
};
use janssen::continuum::{
    build, Built, Geometry, ModelFile, ModelSpec, Solver, SolverKind, Summary,
};
use janssen::error::{Error, Result};
use janssen::io::output::{check_distinct, write_all, Output};
use janssen::plot::xy::{Mark, Series, XyPlot};
use janssen::units::Grain;
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `janssen predict`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Model file (models/*.toml), or the JSON report of `janssen fit --out fit.json` (its
    /// reverse-law parameters, per-series k as a k-by-diameter table, grain for lab sizes).
    #[arg(long)]
    pub model: PathBuf,
    /// Column size in grain diameters σ: D (cylinder), W (slot) or L (square).
    #[arg(long, conflicts_with = "diameter_mm", allow_negative_numbers = true)]
    pub diameter: Option<f64>,
    /// Column size in millimetres (converted with the model's [grain] or --grain-diameter-mm).
    #[arg(long, allow_negative_numbers = true)]
    pub diameter_mm: Option<f64>,
    /// Grain diameter in mm for lab sizes (overrides the model's [grain]; with --grain-mass-mg).
    #[arg(long)]
    pub grain_diameter_mm: Option<f64>,
    /// Grain mass in mg for lab sizes (with --grain-diameter-mm).
    #[arg(long)]
    pub grain_mass_mg: Option<f64>,
    /// Column heights in σ: START:STOP:step=S, START:STOP:n=N or a list.
    #[arg(long, default_value = "0.1:40:step=0.1")]
    pub heights: String,
    /// Geometry, parameter overrides and solver.
    #[command(flatten)]
    pub model_args: ModelArgs,
    /// The curve as CSV (h_over_sigma,m_over_M,ma_over_M,ma_over_m; with lab sizes also
    /// h_mm,m_g,ma_g); `-` for stdout.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Figure of m_a/m vs h (SVG); `-` for stdout.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Print a JSON summary on stdout instead of the text summary.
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
    #[arg(long, default_value = "1e-12")]
    pub rtol: f64,
    /// Absolute tolerance on Δ = Σ − ρgz (dopri5, dop853).
    #[arg(long, default_value = "1e-14")]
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
    /// The geometry flag.
    pub fn geometry(&self) -> Result<Option<Geometry>> {
        parse_geometry(self.geometry.as_deref())
    }
    /// The `--set` overrides.
    pub fn overrides(&self) -> Result<Vec<(String, f64)>> {
        parse_overrides(&self.set)
    }
}

/// Builds the model of `file` for one size with the flags' geometry and overrides; library
/// errors are moved onto the flags (`--set NAME`, `--diameter`).
pub fn build_for(
    file: &ModelFile,
    origin: &str,
    size: f64,
    ma: &ModelArgs,
    size_flag: &str,
) -> Result<Built> {
    let overrides = ma.overrides()?;
    let spec = ModelSpec {
        size,
        geometry: ma.geometry()?,
        overrides: overrides.clone(),
    };
    build(file.clone(), origin, &spec).map_err(|e| match e {
        Error::Input {
            location,
            message,
            hint,
        } if location.starts_with("parameter '") => {
            let name = location
                .trim_start_matches("parameter '")
                .trim_end_matches('\'');
            Error::input(format!("--set {name}"), message, hint)
        }
        Error::Input { location, .. } if location == "diameter" => Error::input(
            size_flag,
            format!("column size must be a finite number > 0 (got {size})"),
            "give D (or W, L) in grain diameters σ, e.g. --diameter 8",
        ),
        other => other,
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
pub fn run(args: Args, quiet: bool) -> Result<()> {
    // Everything the user typed is checked before any work.
    let out = Output::optional("--out", args.out.as_ref())?;
    let svg = Output::optional("--svg", args.svg.as_ref())?;
    let outs: Vec<&Output> = out.iter().chain(svg.iter()).collect();
    check_distinct(&outs)?;
    if args.json && outs.iter().any(|o| o.is_stdout()) {
        return Err(Error::input(
            "--json",
            "--json prints on stdout, and so does an output given as -",
            "send the other output to a file, or drop --json",
        ));
    }
    let file = janssen::fit::model_file::load_model(&args.model)?;
    let grain = grain_from(args.grain_diameter_mm, args.grain_mass_mg, Some(&file))?;
    let ds = args.diameter.map(|d| d.to_string());
    let dm = args.diameter_mm.map(|d| d.to_string());
    let (sizes, lab) = sizes_sigma(
        ds.as_deref(),
        dm.as_deref(),
        ("--diameter", "--diameter-mm"),
        grain,
    )?;
    if sizes.len() != 1 {
        return Err(Error::input(
            "--diameter",
            "predict takes one column size",
            "use janssen scaling for several sizes",
        ));
    }
    let size_flag = if lab { "--diameter-mm" } else { "--diameter" };
    let lab_grain = if lab { grain } else { None };
    let ma = &args.model_args;
    let built = build_for(
        &file,
        &args.model.display().to_string(),
        sizes[0],
        ma,
        size_flag,
    )?;
    let solver = ma.solver()?;
    let heights = parse_range(&args.heights, "--heights")?;
    if let Some(h) = heights.iter().find(|h| **h <= 0.0) {
        return Err(Error::input(
            "--heights",
            format!("height {h} must be > 0 (m_a/m is 0/0 at h = 0)"),
            format!("start the range above 0, e.g. 0.1:40:step=0.1 ({RANGE_FORMS})"),
        ));
    }
    let m = &built.model;
    let t0 = Instant::now();
    let sol = janssen::continuum::solve_with_estimate(&m.profile(), &heights, &solver)?;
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
    let mut items = Vec::new();
    if let Some(o) = &out {
        items.push((o, Ok(curve_csv(&rows, lab_grain).into_bytes())));
    }
    if let Some(o) = &svg {
        items.push((
            o,
            figure(
                &built,
                &summary,
                &solver,
                &rows,
                heights[heights.len() - 1],
                lab_grain,
            )
            .and_then(|p| p.render())
            .map(String::into_bytes),
        ));
    }
    let text = Text {
        to_stderr: outs.iter().any(|o| o.is_stdout()),
        quiet,
    };
    if args.json {
        let v = summary_json(
            &built,
            &summary,
            &solver,
            &sol,
            seconds,
            heights.len(),
            lab_grain,
        );
        crate::cli::util::print_out(&format!(
            "{}\n",
            serde_json::to_string_pretty(&v).expect("json")
        ));
    } else {
        text.result(&summary_text(
            &built,
            &summary,
            &solver,
            &sol,
            seconds,
            heights.len(),
            lab_grain,
        ));
    }
    for w in write_all(items)? {
        text.chatter(&format!("wrote {w}\n"));
    }
    Ok(())
}

fn curve_csv(rows: &[[f64; 4]], grain: Option<Grain>) -> String {
    let mut text = String::from("h_over_sigma,m_over_M,ma_over_M,ma_over_m");
    text.push_str(if grain.is_some() {
        ",h_mm,m_g,ma_g\n"
    } else {
        "\n"
    });
    for r in rows {
        text.push_str(&format!("{},{},{},{}", r[0], r[1], r[2], r[3]));
        if let Some(g) = grain {
            text.push_str(&format!(
                ",{},{},{}",
                g.sigma_to_mm(r[0]),
                g.m_to_g(r[1]),
                g.m_to_g(r[2])
            ));
        }
        text.push('\n');
    }
    text
}

fn size_label(m: &janssen::continuum::Model, grain: Option<Grain>) -> String {
    let letter = if m.column.geometry == Geometry::Slot {
        "W"
    } else {
        "D"
    };
    match grain {
        Some(g) => format!(
            "{letter} = {} mm ({}σ)",
            fmt_g(g.sigma_to_mm(m.column.size)),
            fmt_g(m.column.size)
        ),
        None => format!("{letter} = {}σ", fmt_g(m.column.size)),
    }
}

fn fmt_g(v: f64) -> String {
    janssen::fit::readings::fmt_size(v)
}

fn figure(
    b: &Built,
    s: &Summary,
    solver: &Solver,
    rows: &[[f64; 4]],
    h_max: f64,
    grain: Option<Grain>,
) -> Result<XyPlot> {
    let m = &b.model;
    let x = |h: f64| grain.map(|g| g.sigma_to_mm(h)).unwrap_or(h);
    let mut p = XyPlot::new(
        &format!(
            "{}: m_a/m vs filling height, {} {}",
            b.file.name,
            m.column.geometry,
            size_label(m, grain)
        ),
        &match grain {
            Some(g) => format!("filling height h / mm (σ = {} mm)", g.diameter_mm),
            None => "filling height h / σ".into(),
        },
        "m_a / m",
    );
    p.series.push(Series::new(
        format!("model ({})", solver.name()),
        rows.iter().map(|r| (x(r[0]), r[3])).collect(),
        Mark::Line,
        0,
    ));
    p.h_lines.push((1.0, "m_a = m (hydrostatic)".into()));
    p.v_lines.push((x(s.h_a), "h_a".into()));
    p.v_lines.push((x(s.h_star), "h*".into()));
    if let Some(hd) = s.h_d {
        if hd <= h_max {
            p.v_lines.push((x(hd), "h_d".into()));
        }
    }
    Ok(p)
}

fn summary_json(
    b: &Built,
    s: &Summary,
    solver: &Solver,
    sol: &janssen::continuum::Solution,
    seconds: f64,
    n: usize,
    grain: Option<Grain>,
) -> serde_json::Value {
    let mut v = serde_json::json!({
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
    });
    if let Some(g) = grain {
        v["lab"] = serde_json::json!({
            "grain": g,
            "diameter_mm": g.sigma_to_mm(b.model.column.size),
            "h_a_mm": g.sigma_to_mm(s.h_a),
            "h_star_mm": g.sigma_to_mm(s.h_star),
            "h_d_mm": s.h_d.map(|h| g.sigma_to_mm(h)),
            "m_inf_g": s.m_inf.map(|m| g.m_to_g(m)),
        });
    }
    v
}

fn summary_text(
    b: &Built,
    s: &Summary,
    solver: &Solver,
    sol: &janssen::continuum::Solution,
    seconds: f64,
    n: usize,
    grain: Option<Grain>,
) -> String {
    let m = &b.model;
    let mm = |h: f64| match grain {
        Some(g) => format!(" ({} mm)", fmt_g(g.sigma_to_mm(h))),
        None => String::new(),
    };
    let mut t = format!(
        "model {} | {} {} | solver {}\n",
        b.file.name,
        m.column.geometry,
        size_label(m, grain),
        solver
    );
    t.push_str(&format!(
        "  rho = {:.6} | n_c = {:.4}/σ | k = {} | F_c = {} Mg\n",
        s.rho,
        s.n_c,
        m.params.k,
        m.profile().f_c
    ));
    t.push_str(&format!(
        "  max m_a/m = {:.10} at h* = {}σ{}   (excess {:.6e}; Eq. maxan {:.6e})\n",
        s.max_ratio,
        s.h_star,
        mm(s.h_star),
        s.excess,
        s.excess_analytic
    ));
    t.push_str(&format!(
        "  h_a = {}σ{} | h_d = {} | m_inf = {} M{}\n",
        s.h_a,
        mm(s.h_a),
        s.h_d
            .map(|h| format!("{h:.6}σ{}", mm(h)))
            .unwrap_or_else(|| "none".into()),
        fmt_opt(s.m_inf, 4),
        match (grain, s.m_inf) {
            (Some(g), Some(x)) => format!(" ({:.2} g)", g.m_to_g(x)),
            _ => String::new(),
        }
    ));
    t.push_str(&format!(
        "  {} heights in {:.3} ms | {} evaluations, {} steps | error estimate {}\n",
        n,
        seconds * 1e3,
        sol.work.evaluations,
        sol.work.steps,
        sol.error_estimate
            .map(|e| format!("{e:.1e}"))
            .unwrap_or_else(|| "n/a".into())
    ));
    for note in &b.notes {
        t.push_str(&format!("  note: {note}\n"));
    }
    t
}
