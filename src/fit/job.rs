//! A fit from a configuration struct: [`FitJob`] holds what `janssen fit` takes on the command
//! line (files, law, model file, choices, weights, solver settings), [`FitJob::run`] reads the
//! files and fits, and [`FitRun`] gives the report, the fitted curves (CSV) and the figure's
//! data. The CLI and the 2D study (`janssen study` on a width sweep) both fit through here.

use super::compare;
use super::fitter::{self, FitConfig, FitResult, StartValues};
use super::loss::Loss;
use super::models::LawKind;
use super::problem::{Choices, Weights};
use super::readings::{self, fmt_size, ReadOptions, Readings};
pub use super::report::scatter_text;
use super::report::{Comparison, Report};
use super::solvers::SolverSettings;
use crate::continuum::{Geometry, ModelFile, Params};
use crate::error::{Error, Result};
use crate::io::typed::{self, fmt};
use crate::units::Grain;
use std::path::PathBuf;
use std::time::Instant;

/// One series of the fit figure (the data [`crate::plot::fit`] draws): readings, fitted curve
/// and residuals, heights in σ or mm.
#[derive(Debug, Clone)]
pub struct FitPanelSeries {
    /// Legend name.
    pub name: String,
    /// Readings (h, m_a/m, std of m_a/m or 0).
    pub data: Vec<(f64, f64, f64)>,
    /// Fitted curve (h, m_a/m).
    pub curve: Vec<(f64, f64)>,
    /// Residuals (h, weighted residual).
    pub residuals: Vec<(f64, f64)>,
}

/// Everything a fit needs, as plain data (the flags of `janssen fit`).
///
/// Fitting the shipped synthetic readings (made from the paper's experimental set, ξ = 5,
/// h_a = 9, h* = 17σ, F_c = −1.4 Mg) with k free per cylinder recovers the truth:
///
/// ```
/// use janssen::continuum::ModelFile;
/// use janssen::fit::job::FitJob;
/// use std::path::Path;
///
/// let mut job = FitJob {
///     files: vec!["data/synthetic-reverse.csv".into()],
///     model: Some(ModelFile::load(Path::new("models/paper-experiment.toml"))?),
///     ..FitJob::default()
/// };
/// job.choices.per_series = vec!["k".into()];
/// let run = job.run()?;
/// for (name, truth) in [("h_a", 9.0), ("h_star", 17.0), ("f_c", -1.4)] {
///     let (value, se) = run.estimate(name, None).unwrap();
///     assert!((value - truth).abs() < 3.0 * se, "{name} = {value} ± {se}");
/// }
/// # Ok::<(), janssen::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct FitJob {
    /// Readings files.
    pub files: Vec<PathBuf>,
    /// The law (ignored with `compare`).
    pub law: LawKind,
    /// Fit all four laws and compare them.
    pub compare: bool,
    /// Model file for start values, the fixed φ, a, b and the grain (None: the built-in paper
    /// simulation set).
    pub model: Option<ModelFile>,
    /// Geometry of files that do not say.
    pub geometry: Option<Geometry>,
    /// Column size (σ) of files that do not say.
    pub diameter: Option<f64>,
    /// The grain for lab units (None: the model file's `[grain]`).
    pub grain: Option<Grain>,
    /// Free / fixed / per-series parameters.
    pub choices: Choices,
    /// Start values `NAME = VALUE` (model parameters or `z0`).
    pub starts: Vec<(String, f64)>,
    /// Residual weights (None: the std column when every reading has one, else relative).
    pub weights: Option<Weights>,
    /// Robust loss.
    pub loss: Loss,
    /// Global stage and refinement.
    pub solver: SolverSettings,
    /// Continuum solver relative tolerance.
    pub rtol: f64,
    /// Bootstrap replicates.
    pub bootstrap: usize,
    /// Bootstrap seed.
    pub bootstrap_seed: u64,
    /// Sizes (σ) at which to predict max(m_a/m) − 1.
    pub predict_diameters: Vec<f64>,
    /// Bin or thin long series before fitting (None: every reading).
    pub reduce: Option<readings::Reduce>,
}

impl Default for FitJob {
    fn default() -> Self {
        FitJob {
            files: vec![],
            law: LawKind::Reverse,
            compare: false,
            model: None,
            geometry: None,
            diameter: None,
            grain: None,
            choices: Choices::default(),
            starts: vec![],
            weights: None,
            loss: Loss::default(),
            solver: SolverSettings {
                lm_iters: 200,
                ..SolverSettings::default()
            },
            rtol: 1e-10,
            bootstrap: 0,
            bootstrap_seed: 1,
            predict_diameters: vec![],
            reduce: None,
        }
    }
}

/// A finished [`FitJob`].
#[derive(Debug, Clone)]
pub struct FitRun {
    /// The readings.
    pub readings: Readings,
    /// The configuration the fitter ran with.
    pub config: FitConfig,
    /// The fits (one, or four with `compare`).
    pub fits: Vec<FitResult>,
    /// The comparison table, with `compare`.
    pub comparison: Option<Comparison>,
    /// Index in `fits` of the main fit (the preferred law with `compare`).
    pub main: usize,
    /// Files read.
    pub files: Vec<String>,
    /// Wall-clock seconds (reading and fitting).
    pub seconds: f64,
}

impl FitJob {
    /// Checks the numbers that are not checked elsewhere (tolerances, f_scale, sizes).
    pub fn validate(&self) -> Result<()> {
        if !(self.loss.f_scale.is_finite() && self.loss.f_scale > 0.0) {
            return Err(Error::input("--f-scale", "must be > 0", "e.g. --f-scale 2"));
        }
        let ok = |t: f64| t > 0.0 && t < 1e-2;
        if !(ok(self.rtol) && ok(self.solver.tol)) {
            return Err(Error::input(
                "--rtol/--tol",
                "tolerances must be in (0, 1e-2)",
                "e.g. --rtol 1e-10",
            ));
        }
        if let Some(d) = self.diameter {
            if !(d.is_finite() && d > 0.0) {
                return Err(Error::input(
                    "--diameter",
                    format!("{d} is not > 0"),
                    "column size in σ, e.g. --diameter 10",
                ));
            }
        }
        if self
            .predict_diameters
            .iter()
            .any(|d| d.is_nan() || *d <= 0.0)
        {
            return Err(Error::input(
                "--predict-diameter",
                "sizes must be > 0",
                "e.g. --predict-diameter 10,20,40",
            ));
        }
        if let Some(r) = &self.reduce {
            r.validate()?;
        }
        fitter::check_names(&self.choices)
    }

    /// The grain: the job's, else the model file's.
    pub fn grain(&self) -> Option<Grain> {
        self.grain
            .or_else(|| self.model.as_ref().and_then(|m| m.grain))
    }

    /// Start (and fixed) parameters at column size `size`: the model file's (or the built-in
    /// set), then the start values, then `--fix NAME=VALUE`.
    pub fn params_at(&self, size: f64) -> Result<Params> {
        let mut p = match &self.model {
            Some(m) => m.params_for(size)?,
            None => Params::default(),
        };
        for (n, v) in &self.starts {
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
        for (n, v) in &self.choices.fix {
            if let (Some(v), true) = (v, n != "z0") {
                p.set(n, *v)?;
            }
        }
        Ok(p)
    }

    /// Reads the files and fits.
    pub fn run(&self) -> Result<FitRun> {
        let readings = self.read()?;
        self.run_on(readings)
    }

    /// Reads the files (warnings are in the result's `warnings`).
    pub fn read(&self) -> Result<Readings> {
        self.validate()?;
        let opts = ReadOptions {
            geometry: self.geometry,
            diameter: self.diameter,
            grain: self.grain(),
            phi: self.params_at(10.0)?.phi,
        };
        let mut r = readings::read_files(&self.files, &opts)?;
        if let Some(how) = &self.reduce {
            how.apply(&mut r);
        }
        Ok(r)
    }

    /// Fits readings already read.
    pub fn run_on(&self, readings: Readings) -> Result<FitRun> {
        let t0 = Instant::now();
        let config = self.config_for(&readings)?;
        self.fit_with(readings, config, t0)
    }

    /// The fitter's configuration for these readings (start values per series from the model).
    pub fn config_for(&self, readings: &Readings) -> Result<FitConfig> {
        self.validate()?;
        let per_series = readings
            .series
            .iter()
            .map(|s| self.params_at(s.column.size))
            .collect::<Result<Vec<_>>>()?;
        let z0 = self
            .starts
            .iter()
            .rev()
            .find(|(n, _)| n == "z0")
            .map(|x| x.1)
            .or(per_series.first().map(|p| p.h_star))
            .unwrap_or(10.0);
        let config = FitConfig {
            choices: self.choices.clone(),
            starts: StartValues { per_series, z0 },
            loss: self.loss,
            weights: self.weights,
            solver: self.solver,
            rtol: self.rtol,
            bootstrap: self.bootstrap,
            bootstrap_seed: self.bootstrap_seed,
            predict_diameters: self.predict_diameters.clone(),
        };
        Ok(config)
    }

    fn fit_with(&self, readings: Readings, config: FitConfig, t0: Instant) -> Result<FitRun> {
        let fits: Vec<FitResult> = if self.compare {
            fitter::fit_all(&readings.series, &config)?
        } else {
            vec![fitter::fit(self.law, &readings.series, &config)?]
        };
        let comparison = self.compare.then(|| {
            let rows: Vec<_> = fits
                .iter()
                .map(|f| (f.law, f.outcome.chi2, f.n, f.p))
                .collect();
            let absolute = fits.first().map(|f| f.weighted).unwrap_or(false);
            let (rows, best) = compare::table(&rows, absolute);
            let next = rows
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != best)
                .map(|(_, r)| r.delta_aic)
                .fold(f64::INFINITY, f64::min);
            Comparison {
                preferred: rows[best].law,
                delta_aic_next: next,
                rows,
            }
        });
        let main = match &comparison {
            Some(c) => fits.iter().position(|f| f.law == c.preferred).unwrap_or(0),
            None => 0,
        };
        Ok(FitRun {
            readings,
            config,
            fits,
            comparison,
            main,
            files: self.files.iter().map(|p| p.display().to_string()).collect(),
            seconds: t0.elapsed().as_secs_f64(),
        })
    }
}

impl FitRun {
    /// Notes on derived quantities that lie beyond the data: m∞ (the deep-column plateau) of a
    /// series whose fullest reading is below 90 % of it is an extrapolation of the law.
    pub fn extrapolation_notes(&self) -> Vec<String> {
        let Some(f) = self.fits.get(self.main) else {
            return vec![];
        };
        let mut notes = vec![];
        for ser in &self.readings.series {
            let Some(d) = f
                .derived
                .iter()
                .find(|d| d.name == "m_inf" && d.series == ser.name)
            else {
                continue;
            };
            let Some(top) = ser
                .points
                .iter()
                .max_by(|a, b| a.apparent_mass.total_cmp(&b.apparent_mass))
            else {
                continue;
            };
            if d.value.is_finite() && top.apparent_mass < 0.9 * d.value {
                let (unit, scale) = match ser.grain {
                    Some(g) => ("g", g.m_to_g(1.0)),
                    None => ("M", 1.0),
                };
                notes.push(format!(
                    "m_inf of series {} ({:.4e} {unit}) is extrapolated by the law: the largest reading, m_a = {:.4e} {unit} at h = {}σ, is {:.0} % of it",
                    ser.name,
                    d.value * scale,
                    top.apparent_mass * scale,
                    fmt_size(top.height),
                    100.0 * top.apparent_mass / d.value
                ));
            }
        }
        notes
    }
}

/// A fitted curve of one series on a fine height grid.
#[derive(Debug, Clone)]
pub struct Curve {
    /// Heights (σ) and m_a/m.
    pub points: Vec<(f64, f64)>,
}

impl FitRun {
    /// The main fit.
    pub fn main_fit(&self) -> &FitResult {
        &self.fits[self.main]
    }

    /// The main fit's value of parameter `name` (per-series entries: for series `s`) with its
    /// standard error, if the parameter was fitted.
    pub fn estimate(&self, name: &str, series: Option<&str>) -> Option<(f64, f64)> {
        self.main_fit()
            .params
            .iter()
            .find(|e| e.name == name && (e.series.is_none() || e.series.as_deref() == series))
            .map(|e| (e.value, e.se))
    }

    /// The main fit's derived quantity `name` for `series`, with its standard error if known.
    pub fn derived(&self, name: &str, series: &str) -> Option<(f64, Option<f64>)> {
        self.main_fit()
            .derived
            .iter()
            .find(|d| d.name == name && d.series == series)
            .map(|d| (d.value, d.se))
    }

    /// The JSON report.
    pub fn report(&self, seconds: f64) -> Report {
        let r = &self.readings;
        let w = self.main_fit().weights;
        Report {
            program: format!("janssen {}", env!("CARGO_PKG_VERSION")),
            files: self.files.clone(),
            provenance: r.provenance.clone(),
            notes: r.notes.clone(),
            warnings: r.warnings.clone(),
            series: Report::series_info(r),
            n_readings: r.len(),
            weighted: r.weighted(),
            weights: w,
            weights_text: w.describe().to_string(),
            units: if r.grain().is_some() {
                "lab"
            } else {
                "reduced"
            },
            grain: r.grain(),
            loss: self.config.loss,
            solver: self.config.solver,
            model_rtol: self.config.rtol,
            fits: self.fits.clone(),
            comparison: self.comparison.clone(),
            seconds,
        }
    }

    /// Fitted m_a/m of the main fit on a fine height grid for series `s` (to 3 % above the
    /// highest reading).
    pub fn curve(&self, s: usize) -> Result<Curve> {
        let ser = &self.readings.series[s];
        let hmax = ser.points.iter().map(|p| p.height).fold(0.0, f64::max) * 1.03;
        let n = 300;
        let h: Vec<f64> = (1..=n).map(|i| hmax * i as f64 / n as f64).collect();
        let fit = self.main_fit();
        let law = fit.law.build(self.config.rtol);
        let r = law.ratio(&fit.values(s), &ser.column, &h)?;
        Ok(Curve {
            points: h.into_iter().zip(r).collect(),
        })
    }

    /// The fitted curves as CSV (rows [`FitCurveRow`]: σ and M; with lab readings also mm
    /// and g).
    pub fn curves_csv(&self) -> Result<String> {
        let fit = self.main_fit();
        let grain = self.readings.grain();
        let lab = grain.map(|_| 0.0);
        let template = FitCurveRow {
            diameter_mm: lab,
            height_mm: lab,
            added_mass_g: lab,
            apparent_mass_g: lab,
            ..FitCurveRow::default()
        };
        let mut s = format!(
            "# janssen fit: fitted {} curves ({}; m = ρAh with φ of the fit)\n{}\n",
            fit.law.name(),
            fit.weights.describe(),
            typed::csv_header(&template)?
        );
        for (i, ser) in self.readings.series.iter().enumerate() {
            let phi = self.config.starts.per_series[i].phi;
            let rho_a = ser.column.bulk_density(phi) * ser.column.area();
            for (h, r) in self.curve(i)?.points {
                let row = FitCurveRow {
                    series: ser.name.clone(),
                    geometry: ser.column.geometry,
                    diameter: ser.column.size,
                    height: h,
                    ratio: r,
                    added_mass: rho_a * h,
                    apparent_mass: rho_a * h * r,
                    diameter_mm: grain.map(|g| g.sigma_to_mm(ser.column.size)),
                    height_mm: grain.map(|g| g.sigma_to_mm(h)),
                    added_mass_g: grain.map(|g| g.m_to_g(rho_a * h)),
                    apparent_mass_g: grain.map(|g| g.m_to_g(rho_a * h * r)),
                };
                s.push_str(&typed::csv_line(&row)?);
                s.push('\n');
            }
        }
        Ok(s)
    }

    /// The figure's data: readings (m_a/m with error bars), fitted curve and residuals per
    /// series, heights in mm for lab readings. Residuals are in the fit's weighting: in units
    /// of the std (column), in % of the reading (relative), or in M / g (absolute).
    pub fn panels(&self) -> Result<Vec<FitPanelSeries>> {
        let fit = self.main_fit();
        let law = fit.law.build(self.config.rtol);
        let grain = self.readings.grain();
        let x = |h: f64| grain.map(|g| g.sigma_to_mm(h)).unwrap_or(h);
        let mut panels = Vec::new();
        for (s, ser) in self.readings.series.iter().enumerate() {
            let h: Vec<f64> = ser.points.iter().map(|p| p.height).collect();
            let r = law.ratio(&fit.values(s), &ser.column, &h)?;
            panels.push(FitPanelSeries {
                name: series_label(ser),
                data: ser
                    .points
                    .iter()
                    .map(|p| {
                        (
                            x(p.height),
                            p.apparent_mass / p.added_mass,
                            p.std.unwrap_or(0.0) / p.added_mass,
                        )
                    })
                    .collect(),
                curve: self
                    .curve(s)?
                    .points
                    .into_iter()
                    .map(|(h, r)| (x(h), r))
                    .collect(),
                residuals: ser
                    .points
                    .iter()
                    .zip(&r)
                    .map(|(p, ri)| {
                        let d = p.apparent_mass - p.added_mass * ri;
                        let v = match fit.weights {
                            Weights::Column => d / p.std.unwrap_or(1.0),
                            Weights::Relative => 100.0 * d / (p.added_mass * ri),
                            Weights::Absolute => grain.map(|g| g.m_to_g(d)).unwrap_or(d),
                        };
                        (x(p.height), v)
                    })
                    .collect(),
            });
        }
        Ok(panels)
    }

    /// Title, x label and residual label of the figure.
    pub fn figure_labels(&self) -> (String, String, String) {
        let fit = self.main_fit();
        let grain = self.readings.grain();
        let title = format!(
            "janssen fit: {} law, {} weights, {}",
            fit.law.name(),
            fit.weights.name(),
            scatter_text(fit, grain)
        );
        let xl = match grain {
            Some(g) => format!("filling height h (mm; σ = {} mm)", g.diameter_mm),
            None => "filling height h (σ)".into(),
        };
        let rl = match (fit.weights, grain) {
            (Weights::Column, _) => "(m_a − fit)/std".to_string(),
            (Weights::Relative, _) => "(m_a − fit)/fit (%)".to_string(),
            (Weights::Absolute, Some(_)) => "m_a − fit (g)".to_string(),
            (Weights::Absolute, None) => "m_a − fit (M)".to_string(),
        };
        (title, xl, rl)
    }
}

/// A series' legend label: its name, and for lab series its diameter in mm.
pub fn series_label(s: &readings::Series) -> String {
    match s.grain {
        Some(g) if !s.name.contains("mm") => format!(
            "{} (D = {} mm)",
            s.name,
            fmt_size(g.sigma_to_mm(s.column.size))
        ),
        _ => s.name.clone(),
    }
}

/// One row of the fitted curves' CSV (`janssen fit --curves`, `fit-curve-W=….csv` of the 2D
/// study): a point of one series' fitted m_a/m, written and read back through this struct.
/// The lab columns are written only for lab readings.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FitCurveRow {
    /// Series name.
    pub series: String,
    /// Geometry of its column.
    pub geometry: Geometry,
    /// Column size \[σ\].
    #[serde(rename = "diameter_sigma", serialize_with = "fmt::size")]
    pub diameter: f64,
    /// Fill height \[σ\].
    #[serde(rename = "height_sigma", serialize_with = "fmt::f6")]
    pub height: f64,
    /// Fitted m_a/m.
    #[serde(serialize_with = "fmt::f8")]
    pub ratio: f64,
    /// Added mass m = ρAh \[M\].
    #[serde(rename = "added_mass_M", serialize_with = "fmt::f6")]
    pub added_mass: f64,
    /// Apparent mass \[M\].
    #[serde(rename = "apparent_mass_M", serialize_with = "fmt::f6")]
    pub apparent_mass: f64,
    /// Column size \[mm\] (lab readings).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "size_opt"
    )]
    pub diameter_mm: Option<f64>,
    /// Fill height \[mm\].
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "fmt::opt_f4"
    )]
    pub height_mm: Option<f64>,
    /// Added mass \[g\].
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "fmt::opt_f6"
    )]
    pub added_mass_g: Option<f64>,
    /// Apparent mass \[g\].
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "fmt::opt_f6"
    )]
    pub apparent_mass_g: Option<f64>,
}

/// An optional size cell ([`fmt::size`]).
fn size_opt<S: serde::Serializer>(v: &Option<f64>, s: S) -> std::result::Result<S::Ok, S::Error> {
    match v {
        Some(x) => fmt::size(x, s),
        None => s.serialize_str(""),
    }
}

/// What to do about a damaged fitted-curves file.
pub const CURVES_HINT: &str =
    "regenerate it with janssen fit --curves (or janssen study for the 2D fits)";

/// Reads a fitted-curves CSV through [`FitCurveRow`].
pub fn read_curves(path: &std::path::Path) -> Result<Vec<FitCurveRow>> {
    typed::read_csv(path, CURVES_HINT)
}
