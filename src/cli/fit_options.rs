//! The options of `janssen fit` and the [`FitJob`] they describe ([`job`]).

use crate::cli::util::{grain_from, need_grain, parse_assignment, parse_range};
use janssen::continuum::{Geometry, ModelFile};
use janssen::error::Result;
use janssen::fit::job::FitJob;
use janssen::fit::loss::{Loss, LossKind};
use janssen::fit::models::LawKind;
use janssen::fit::problem::{Choices, Weights};
use janssen::fit::readings::Reduce;
use janssen::fit::solvers::SolverSettings;
use std::path::PathBuf;

/// The options of `janssen fit`.
#[derive(Debug, clap::Args)]
pub struct Options {
    /// Readings files (CSV; see README "Fitting readings"). Several files: one series each
    /// unless their series/diameter columns say otherwise.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Law to fit.
    #[arg(long, value_enum, default_value_t = LawKind::Reverse)]
    pub law: LawKind,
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
    #[arg(long, value_enum)]
    pub weights: Option<Weights>,
    /// Geometry of files that do not say.
    #[arg(long, value_enum, ignore_case = true)]
    pub geometry: Option<Geometry>,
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
    /// Robust loss.
    #[arg(long, value_enum, default_value_t = LossKind::Linear)]
    pub loss: LossKind,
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
        law: o.law,
        compare: o.compare,
        model,
        geometry: o.geometry,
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
        weights: o.weights,
        loss: Loss {
            kind: o.loss,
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
