//! `janssen predict`: m_a/m(h) and the characteristic heights of one column from a model file.

use crate::cli::util::{grain_from, parse_overrides, parse_range, sizes_sigma, Text, RANGE_FORMS};
use janssen::continuum::{build, Built, Geometry, ModelFile, ModelSpec, Solver, SolverKind};
use janssen::error::{Error, Result};
use janssen::fit::prediction;
use janssen::io::output::{check_distinct, write_all, Output};
use std::path::PathBuf;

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
    /// Column geometry (default: the model file's).
    #[arg(long, value_enum, ignore_case = true)]
    pub geometry: Option<Geometry>,
    /// Override a model parameter: NAME=VALUE (xi, h_a, h_star, f_c, k, phi, a, b,
    /// anomaly_min_diameter). Repeatable.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Solver of Σ(z).
    #[arg(long, value_enum, default_value_t = SolverKind::Exact)]
    pub solver: SolverKind,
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
        parse_solver(self.solver, self.rtol, self.atol, self.steps)
    }
    /// The geometry flag.
    pub fn geometry(&self) -> Result<Option<Geometry>> {
        Ok(self.geometry)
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
pub fn parse_solver(kind: SolverKind, rtol: f64, atol: f64, steps: usize) -> Result<Solver> {
    let s = kind.with(rtol, atol, steps);
    s.validate()?;
    Ok(s)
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
    let p = prediction::predict(&built.model, &heights, &solver)?;
    let (sol, seconds, summary, rows) = (&p.solution, p.seconds, &p.summary, &p.rows);
    let mut items = Vec::new();
    if let Some(o) = &out {
        items.push((o, Ok(prediction::curve_csv(rows, lab_grain).into_bytes())));
    }
    if let Some(o) = &svg {
        items.push((
            o,
            janssen::plot::continuum::prediction_figure(
                &built,
                summary,
                &solver,
                rows,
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
        let v = prediction::summary_json(
            &built,
            summary,
            &solver,
            sol,
            seconds,
            heights.len(),
            lab_grain,
        );
        crate::cli::util::print_out(&format!("{}\n", v.text()?));
    } else {
        text.result(&prediction::summary_text(
            &built,
            summary,
            &solver,
            sol,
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
