//! A prediction of one column from a built model (what `janssen predict` computes and
//! reports): the m_a/m(h) curve on a set of heights, the summary (h_a, h*, h_d, the maximum),
//! and its CSV, JSON and text forms, in lab units too when a grain is given.

use crate::continuum::{Built, Geometry, Model, Params, Solution, Solver, Summary};
use crate::error::Result;
use crate::units::Grain;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// The curve and summary of one column.
#[derive(Debug, Clone)]
pub struct Prediction {
    /// The solver's solution at the heights (deviation Δ(h), work, error estimate).
    pub solution: Solution,
    /// Wall seconds of the solve.
    pub seconds: f64,
    /// The characteristic heights and the maximum.
    pub summary: Summary,
    /// Per height: h \[σ\], m \[M\], m_a \[M\], m_a/m.
    pub rows: Vec<[f64; 4]>,
}

/// Solves `m` at `heights` with `solver` and summarises it.
pub fn predict(m: &Model, heights: &[f64], solver: &Solver) -> Result<Prediction> {
    let t0 = Instant::now();
    let sol = crate::continuum::solve_with_estimate(&m.profile(), heights, solver)?;
    let seconds = t0.elapsed().as_secs_f64();
    let summary = m.summary(solver)?;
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
    Ok(Prediction {
        solution: sol,
        seconds,
        summary,
        rows,
    })
}

fn fmt_opt(v: Option<f64>, digits: usize) -> String {
    v.map(|x| format!("{x:.digits$}"))
        .unwrap_or_else(|| "none".into())
}

/// The curve as CSV (`h_over_sigma,m_over_M,ma_over_M,ma_over_m`, and mm / g with a grain).
pub fn curve_csv(rows: &[[f64; 4]], grain: Option<Grain>) -> String {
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

/// The column's size as a label: `D = 8σ`, or `D = 12 mm (8σ)` with a grain.
pub fn size_label(m: &Model, grain: Option<Grain>) -> String {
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
    super::readings::fmt_size(v)
}

/// The summary `janssen predict --json` prints (keys sorted, as every JSON of the project).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PredictionJson {
    /// Model name.
    pub model: String,
    /// Geometry of the column.
    pub geometry: Geometry,
    /// Column size \[σ\].
    pub diameter: f64,
    /// The model's parameters.
    pub params: Params,
    /// Solver name.
    pub solver: String,
    /// Solver and its accuracy knob.
    pub solver_settings: Solver,
    /// max over h of m_a/m.
    pub max_ratio: f64,
    /// max(m_a/m) − 1.
    pub excess: f64,
    /// Eq. maxan.
    pub excess_analytic: f64,
    /// h_a \[σ\].
    pub h_a: f64,
    /// h* \[σ\].
    pub h_star: f64,
    /// h_d \[σ\] (None when m_a/m never returns to 1).
    pub h_d: Option<f64>,
    /// h_d as text (`none` without one).
    pub h_d_text: String,
    /// m∞ \[M\] (None when k = 0).
    pub m_inf: Option<f64>,
    /// Σ∞ (None when k = 0).
    pub sigma_inf: Option<f64>,
    /// Bulk density ρ.
    pub rho: f64,
    /// Wall contacts per unit height n_c \[1/σ\].
    pub n_c: f64,
    /// F_c set to 0 (column narrower than `anomaly_min_diameter`).
    pub anomaly_suppressed: bool,
    /// Heights solved.
    pub points: usize,
    /// Right-hand-side evaluations.
    pub evaluations: u64,
    /// Solver steps.
    pub steps: u64,
    /// Rejected steps.
    pub rejected: u64,
    /// The solver's error estimate.
    pub error_estimate: Option<f64>,
    /// Wall seconds of the solve (a timing).
    pub seconds: f64,
    /// Notes on how the model was built.
    pub notes: Vec<String>,
    /// The same in lab units (with a grain).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lab: Option<PredictionLab>,
}

/// Lab units of [`PredictionJson`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PredictionLab {
    /// The grain.
    pub grain: Grain,
    /// Column size \[mm\].
    pub diameter_mm: f64,
    /// h_a \[mm\].
    pub h_a_mm: f64,
    /// h* \[mm\].
    pub h_star_mm: f64,
    /// h_d \[mm\].
    pub h_d_mm: Option<f64>,
    /// m∞ \[g\].
    pub m_inf_g: Option<f64>,
}

impl PredictionJson {
    /// The JSON text (keys sorted).
    pub fn text(&self) -> Result<String> {
        crate::io::typed::json_text(self)
    }
}

/// The summary as JSON (`janssen predict --json`).
pub fn summary_json(
    b: &Built,
    s: &Summary,
    solver: &Solver,
    sol: &Solution,
    seconds: f64,
    n: usize,
    grain: Option<Grain>,
) -> PredictionJson {
    PredictionJson {
        model: b.file.name.clone(),
        geometry: b.model.column.geometry,
        diameter: b.model.column.size,
        params: b.model.params,
        solver: solver.name().into(),
        solver_settings: *solver,
        max_ratio: s.max_ratio,
        excess: s.excess,
        excess_analytic: s.excess_analytic,
        h_a: s.h_a,
        h_star: s.h_star,
        h_d: s.h_d,
        h_d_text: s
            .h_d
            .map(|h| format!("{h}"))
            .unwrap_or_else(|| "none".into()),
        m_inf: s.m_inf,
        sigma_inf: s.sigma_inf,
        rho: s.rho,
        n_c: s.n_c,
        anomaly_suppressed: s.anomaly_suppressed,
        points: n,
        evaluations: sol.work.evaluations,
        steps: sol.work.steps,
        rejected: sol.work.rejected,
        error_estimate: sol.error_estimate,
        seconds,
        notes: b.notes.clone(),
        lab: grain.map(|g| PredictionLab {
            grain: g,
            diameter_mm: g.sigma_to_mm(b.model.column.size),
            h_a_mm: g.sigma_to_mm(s.h_a),
            h_star_mm: g.sigma_to_mm(s.h_star),
            h_d_mm: s.h_d.map(|h| g.sigma_to_mm(h)),
            m_inf_g: s.m_inf.map(|m| g.m_to_g(m)),
        }),
    }
}

/// The summary as the text `janssen predict` prints.
pub fn summary_text(
    b: &Built,
    s: &Summary,
    solver: &Solver,
    sol: &Solution,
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
