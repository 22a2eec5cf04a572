//! Reports: the readable stdout table and the JSON report (`--out`) with every number the
//! table shows plus iterations, cost evaluations and seconds.

use super::compare::Row;
use super::fitter::FitResult;
use super::problem::Weights;
use super::readings::{fmt_size, Readings};
use crate::units::{Dimension, Grain};
use serde::Serialize;
use std::fmt::Write as _;

/// One series as described in the report.
#[derive(Debug, Clone, Serialize)]
pub struct SeriesInfo {
    /// Name.
    pub name: String,
    /// Geometry.
    pub geometry: crate::continuum::Geometry,
    /// Size (σ).
    pub size: f64,
    /// Size in mm (lab-unit readings only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub size_mm: Option<f64>,
    /// Readings.
    pub n: usize,
    /// Source file.
    pub source: String,
    /// Heights derived from masses with φ.
    pub heights_derived: bool,
}

/// The comparison part of the report.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// One row per law.
    pub rows: Vec<Row>,
    /// The preferred law (smallest AIC).
    pub preferred: crate::fit::models::LawKind,
    /// ΔAIC of the second-best law (how strongly the preferred one wins).
    pub delta_aic_next: f64,
}

/// The JSON report.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// Program and version.
    pub program: String,
    /// Readings files.
    pub files: Vec<String>,
    /// First comment line of each file (synthetic / simulated labels).
    pub provenance: Vec<String>,
    /// What the reader derived or ignored.
    pub notes: Vec<String>,
    /// Suspicious input (duplicate rows, implausible values), `file:line: ...`.
    pub warnings: Vec<String>,
    /// The series.
    pub series: Vec<SeriesInfo>,
    /// Total readings.
    pub n_readings: usize,
    /// Every reading has a std.
    pub weighted: bool,
    /// How the residuals were weighted: relative, absolute or column.
    pub weights: Weights,
    /// The weighting in words.
    pub weights_text: String,
    /// `lab` when readings came in mm and g (values are then also given in lab units, with
    /// `value_lab`, `se_lab`, `unit_lab`), else `reduced`.
    pub units: &'static str,
    /// The grain of lab-unit readings.
    pub grain: Option<Grain>,
    /// Loss name and f_scale.
    pub loss: super::loss::Loss,
    /// Solver settings.
    pub solver: super::solvers::SolverSettings,
    /// Continuum solver relative tolerance.
    pub model_rtol: f64,
    /// The fits (one, or four with --compare).
    pub fits: Vec<FitResult>,
    /// With --compare.
    pub comparison: Option<Comparison>,
    /// Wall-clock seconds of the whole command.
    pub seconds: f64,
}

impl Report {
    /// Describes the readings.
    pub fn series_info(r: &Readings) -> Vec<SeriesInfo> {
        r.series
            .iter()
            .map(|s| SeriesInfo {
                name: s.name.clone(),
                geometry: s.column.geometry,
                size: s.column.size,
                size_mm: s.grain.map(|g| g.sigma_to_mm(s.column.size)),
                n: s.points.len(),
                source: s.source.clone(),
                heights_derived: s.heights_derived,
            })
            .collect()
    }
}

fn num(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 1e4 || v.abs() < 1e-3 {
        format!("{v:.4e}")
    } else {
        format!("{v:.5}")
    }
}

/// The table for one fit; `full` adds the correlation matrix and the derived quantities.
pub fn fit_table(f: &FitResult, full: bool) -> String {
    let mut s = String::new();
    let o = &f.outcome;
    let _ = writeln!(
        s,
        "law {}: χ² = {}, reduced χ² = {} (n = {}, p = {}, {}), {}",
        f.law.name(),
        num(o.chi2),
        num(f.reduced_chi2),
        f.n,
        f.p,
        f.weights.describe(),
        if o.converged {
            "converged"
        } else {
            "NOT converged (iteration limit)"
        }
    );
    let _ = writeln!(
        s,
        "  solver: {} Nelder–Mead + {} Levenberg–Marquardt iterations, {} cost evaluations, {:.3} s",
        o.nm_iterations, o.lm_iterations, o.cost_evaluations, o.seconds
    );
    if f.weights != Weights::Column {
        let _ = writeln!(s, "  residual {}", scatter_text(f, f.grain));
    }
    let lab = |name: &str, v: f64, se: Option<f64>| -> String {
        match f.grain {
            Some(g) => {
                let d = Dimension::of(name);
                match d {
                    Dimension::None => String::new(),
                    _ => format!(
                        "{} ± {} {}",
                        num(g.to_lab(d, v)),
                        se.map(|e| num(g.to_lab(d, e)))
                            .unwrap_or_else(|| "—".into()),
                        d.lab_unit()
                    ),
                }
            }
            None => String::new(),
        }
    };
    if !f.params.is_empty() {
        let w = f
            .params
            .iter()
            .map(|p| p.label.len())
            .max()
            .unwrap_or(5)
            .max(9);
        let _ = writeln!(
            s,
            "  {:w$}  {:>12}  {:>11}  {:>8}  {}flags / bootstrap 68%",
            "parameter",
            "value",
            "std.error",
            "rel.err",
            if f.grain.is_some() {
                format!("{:<24}", "lab units")
            } else {
                String::new()
            }
        );
        for p in &f.params {
            let mut extra = p.flags.join("; ");
            if let Some(b) = &p.bootstrap {
                if !extra.is_empty() {
                    extra.push_str("; ");
                }
                let _ = write!(extra, "boot [{}, {}]", num(b.lo68), num(b.hi68));
            }
            let rel = if p.rel_error > 10.0 {
                ">1000%".into()
            } else if p.rel_error.is_finite() {
                format!("{:.1}%", 100.0 * p.rel_error)
            } else {
                "—".into()
            };
            let line = format!(
                "  {:w$}  {:>12}  {:>11}  {:>8}  {}{}",
                p.label,
                num(p.value),
                num(p.se),
                rel,
                if f.grain.is_some() {
                    format!("{:<24}", lab(&p.name, p.value, Some(p.se)))
                } else {
                    String::new()
                },
                extra
            );
            let _ = writeln!(s, "{}", line.trim_end());
        }
    }
    if !f.fixed.is_empty() {
        let fx: Vec<String> = f
            .fixed
            .iter()
            .map(|(n, v)| format!("{n} = {}", num(*v)))
            .collect();
        let _ = writeln!(s, "  fixed: {}", fx.join(", "));
    }
    if full && f.p > 1 {
        let _ = writeln!(
            s,
            "  correlation (condition number of JᵀJ {:.2e}):",
            f.condition
        );
        let w = f.params.iter().map(|p| p.label.len()).max().unwrap_or(5);
        for (i, row) in f.correlation.iter().enumerate() {
            let cells: Vec<String> = row
                .iter()
                .map(|c| {
                    if c.is_finite() {
                        format!("{c:+.2}")
                    } else {
                        "  —  ".into()
                    }
                })
                .collect();
            let _ = writeln!(s, "    {:w$}  {}", f.params[i].label, cells.join(" "));
        }
    }
    if full && !f.derived.is_empty() {
        let _ = writeln!(s, "  derived (propagated std.error):");
        for d in &f.derived {
            let se = d.se.map(num).unwrap_or_else(|| "—".into());
            let l = lab(&d.name, d.value, d.se);
            let line = format!(
                "    {:<18} {:<14} {:>12} ± {:<12}{}",
                d.name,
                d.series,
                num(d.value),
                se,
                if l.is_empty() {
                    String::new()
                } else {
                    format!(" = {l}")
                }
            );
            let _ = writeln!(s, "{}", line.trim_end());
        }
    }
    s
}

/// The comparison table.
pub fn comparison_table(c: &Comparison) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "model comparison:");
    let _ = writeln!(
        s,
        "  {:<15} {:>3} {:>12} {:>10} {:>12} {:>12} {:>10}",
        "law", "p", "χ²", "χ²/dof", "AIC", "BIC", "ΔAIC"
    );
    for r in &c.rows {
        let _ = writeln!(
            s,
            "  {:<15} {:>3} {:>12} {:>10} {:>12.2} {:>12.2} {:>10.2}",
            r.law,
            r.p,
            num(r.chi2),
            num(r.reduced_chi2),
            r.aic,
            r.bic,
            r.delta_aic
        );
    }
    let _ = writeln!(
        s,
        "preferred: {} (next best at ΔAIC = {:.2})",
        c.preferred, c.delta_aic_next
    );
    s
}

/// The data header.
pub fn data_header(r: &Readings) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "readings: {} series, {} readings, {}{}",
        r.series.len(),
        r.len(),
        if r.has_std() {
            "with a std column"
        } else {
            "no std column"
        },
        match r.grain() {
            Some(g) => format!(
                "; lab units (grain σ = {} mm, M = {} mg): results in σ, M and in mm, g",
                g.diameter_mm, g.mass_mg
            ),
            None => String::new(),
        }
    );
    for p in &r.provenance {
        let _ = writeln!(s, "  {p}");
    }
    for ser in &r.series {
        let mm = |v: f64| match ser.grain {
            Some(g) => format!(" ({} mm)", fmt_size(g.sigma_to_mm(v))),
            None => String::new(),
        };
        let hmax = ser.points.iter().map(|p| p.height).fold(0.0, f64::max);
        let _ = writeln!(
            s,
            "  {:<14} {} {}σ{}, {} readings, h = {}…{}σ{}",
            ser.name,
            ser.column.geometry,
            fmt_size(ser.column.size),
            mm(ser.column.size),
            ser.points.len(),
            fmt_size(
                ser.points
                    .iter()
                    .map(|p| p.height)
                    .fold(f64::INFINITY, f64::min)
            ),
            fmt_size(hmax),
            mm(hmax),
        );
    }
    for n in &r.notes {
        let _ = writeln!(s, "  note: {n}");
    }
    s
}

/// The scatter of the residuals in the fit's weighting, in words: `reduced χ² = 0.98`
/// (std column), `scatter 1.5 % of the reading` (relative), `scatter 3.1 M` (absolute).
pub fn scatter_text(f: &FitResult, grain: Option<Grain>) -> String {
    let s = f.reduced_chi2.max(0.0).sqrt();
    match f.weights {
        Weights::Column => format!("reduced χ² = {:.3}", f.reduced_chi2),
        Weights::Relative => format!("scatter {:.2} % of the expected reading", 100.0 * s),
        Weights::Absolute => match grain {
            Some(g) => format!("scatter {:.3} g", g.m_to_g(s)),
            None => format!("scatter {s:.4} M"),
        },
    }
}
