//! Fit of the wall-contact density n_c(D) (paper SM, Eq. S-ncd) to measured contacts per unit
//! height: σ n_c = a P/(1 + bσ/D), for the cylinder σ n_c = a π D/(1 + b/D) (P = πD; the slot and
//! square use their own perimeter, as [`Column::contacts_per_height`]).
//!
//! Weighted least squares over (D, n_c ± s.e.) points. For fixed b the model is linear in a, so
//! a(b) = Σ w y f / Σ w f² (f = P/(1 + b/D), w = 1/s.e.²) and χ²(b) is profiled over b ≥ 0 by
//! a log-spaced scan and golden-section refinement; the covariance of (a, b) is (JᵀWJ)⁻¹ at the
//! optimum (absolute weights: the points' errors are taken as given; the reduced χ² says whether
//! they are).

use super::stats;
use crate::continuum::{Column, Geometry};
use crate::error::{Error, Result};
use crate::io::typed::{self, fmt};
use serde::{Deserialize, Serialize};

/// One measured wall-contact density.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct NcPoint {
    /// Column size D (σ).
    pub diameter: f64,
    /// Wall contacts per unit height n_c (1/σ).
    pub n_c: f64,
    /// Its standard error (1/σ), > 0.
    pub se: f64,
}

/// The fitted a, b.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct NcFit {
    /// Amplitude a.
    pub a: f64,
    /// Standard error of a.
    pub a_se: f64,
    /// Finite-size suppression b (σ).
    pub b: f64,
    /// Standard error of b.
    pub b_se: f64,
    /// Correlation of a and b.
    pub corr_ab: f64,
    /// χ².
    pub chi2: f64,
    /// Degrees of freedom (points − 2).
    pub dof: usize,
    /// b ended at its bound 0.
    pub b_at_bound: bool,
}

fn model(geometry: Geometry, d: f64, a: f64, b: f64) -> f64 {
    let col = Column { geometry, size: d };
    col.contacts_per_height(a, b)
}

/// a(b) and χ²(b) for fixed b.
fn profile(geometry: Geometry, pts: &[NcPoint], b: f64) -> (f64, f64) {
    let (mut sfy, mut sff) = (0.0, 0.0);
    for p in pts {
        let f = model(geometry, p.diameter, 1.0, b);
        let w = 1.0 / (p.se * p.se);
        sfy += w * f * p.n_c;
        sff += w * f * f;
    }
    let a = sfy / sff;
    let chi2 = pts
        .iter()
        .map(|p| ((p.n_c - model(geometry, p.diameter, a, b)) / p.se).powi(2))
        .sum();
    (a, chi2)
}

/// Fits a, b of Eq. S-ncd to `pts` (at least 3 points with two different sizes).
pub fn fit_nc(geometry: Geometry, pts: &[NcPoint]) -> Result<NcFit> {
    if pts.len() < 3 {
        return Err(Error::input(
            "n_c points",
            format!(
                "{} points cannot determine a and b with an error",
                pts.len()
            ),
            "give n_c at three or more diameters",
        ));
    }
    for p in pts {
        if !(p.diameter > 0.0 && p.n_c.is_finite() && p.se > 0.0 && p.se.is_finite()) {
            return Err(Error::input(
                "n_c points",
                format!(
                    "bad point D = {}, n_c = {}, se = {}",
                    p.diameter, p.n_c, p.se
                ),
                "need D > 0, finite n_c and se > 0",
            ));
        }
    }
    let dmin = pts.iter().map(|p| p.diameter).fold(f64::INFINITY, f64::min);
    let dmax = pts.iter().map(|p| p.diameter).fold(0.0, f64::max);
    if dmax - dmin < 1e-9 * dmax {
        return Err(Error::input(
            "n_c points",
            "all points have the same diameter: b is not determined",
            "measure n_c at several diameters",
        ));
    }
    let chi = |b: f64| profile(geometry, pts, b).1;
    // Scan b = 0 and a log grid up to 100 D_max, then golden section around the best.
    let mut grid = vec![0.0];
    let n = 120;
    for i in 0..=n {
        grid.push(1e-4 * dmin * (1e6 * dmax / dmin).powf(i as f64 / n as f64));
    }
    let (mut ib, mut best) = (0, f64::INFINITY);
    for (i, &b) in grid.iter().enumerate() {
        let c = chi(b);
        if c < best {
            best = c;
            ib = i;
        }
    }
    let (mut lo, mut hi) = (
        grid[ib.saturating_sub(1)],
        grid[(ib + 1).min(grid.len() - 1)],
    );
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let mut x1 = hi - g * (hi - lo);
    let mut x2 = lo + g * (hi - lo);
    let (mut f1, mut f2) = (chi(x1), chi(x2));
    for _ in 0..200 {
        if f1 < f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - g * (hi - lo);
            f1 = chi(x1);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + g * (hi - lo);
            f2 = chi(x2);
        }
        if hi - lo <= 1e-12 * (1.0 + hi) {
            break;
        }
    }
    let mut b = 0.5 * (lo + hi);
    if chi(0.0) <= chi(b) {
        b = 0.0;
    }
    let (a, chi2) = profile(geometry, pts, b);
    // Covariance (JᵀWJ)⁻¹ with analytic derivatives of n = a f(b): ∂a = f, ∂b = −a P/(D(1 + b/D)²).
    let (mut saa, mut sab, mut sbb) = (0.0, 0.0, 0.0);
    for p in pts {
        let w = 1.0 / (p.se * p.se);
        let f = model(geometry, p.diameter, 1.0, b);
        let u = 1.0 + b / p.diameter;
        let db = -a * f / (u * p.diameter);
        saa += w * f * f;
        sab += w * f * db;
        sbb += w * db * db;
    }
    let det = saa * sbb - sab * sab;
    let (va, vb, cab) = if det > 0.0 {
        (sbb / det, saa / det, -sab / det)
    } else {
        (f64::INFINITY, f64::INFINITY, f64::NAN)
    };
    Ok(NcFit {
        a,
        a_se: va.sqrt(),
        b,
        b_se: vb.sqrt(),
        corr_ab: cab / (va * vb).sqrt(),
        chi2,
        dof: pts.len() - 2,
        b_at_bound: b == 0.0,
    })
}

/// One row of a measured wall-contact table (`nc.csv` of `janssen ensemble mechanism`, the
/// input of `janssen ensemble nc` and `--nc`): written and read back through this struct. A
/// table of one's own needs only the first three columns.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct NcRow {
    /// Column size D \[σ\].
    #[serde(rename = "diameter_sigma", serialize_with = "fmt::shortest")]
    pub diameter: f64,
    /// Wall contacts per unit height n_c \[1/σ\] (mean over seeds).
    #[serde(rename = "n_c_per_sigma", serialize_with = "fmt::f6")]
    pub n_c: f64,
    /// Its standard error \[1/σ\].
    #[serde(rename = "n_c_se", serialize_with = "fmt::f6")]
    pub se: f64,
    /// Seeds (written by `janssen ensemble mechanism`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seeds: Option<usize>,
    /// Packing fraction φ over the same span (NaN with one seed).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "fmt::opt_f5"
    )]
    pub phi: Option<f64>,
    /// Its standard error.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "fmt::opt_f5"
    )]
    pub phi_se: Option<f64>,
}

impl NcRow {
    /// The point the fit uses.
    pub fn point(&self) -> NcPoint {
        NcPoint {
            diameter: self.diameter,
            n_c: self.n_c,
            se: self.se,
        }
    }
}

/// What a wall-contact table needs.
pub const NC_HINT: &str =
    "header: diameter_sigma,n_c_per_sigma,n_c_se (e.g. 4,9.1,0.2), as janssen ensemble mechanism writes nc.csv";

/// Reads `diameter_sigma,n_c_per_sigma,n_c_se` CSV text (`#` comments, a header line, more
/// columns allowed) through [`NcRow`]: a missing column or a cell that is not a number is an
/// input error naming `origin`, the line and the column.
pub fn parse_points(text: &str, origin: &str) -> Result<Vec<NcPoint>> {
    Ok(typed::parse_csv::<NcRow>(text, origin, NC_HINT)?
        .iter()
        .map(NcRow::point)
        .collect())
}

/// The readable report.
pub fn report(f: &NcFit, pts: &[NcPoint], geometry: Geometry) -> String {
    let mut s = format!(
        "n_c(D) fit (paper SM Eq. S-ncd, σ n_c = a P/(1 + b/D)), {} points, {geometry}\n  a = {:.5} ± {:.5}, b = {:.5} ± {:.5} σ, corr(a, b) = {:+.3}{}\n  χ² = {:.3} for {} dof (reduced {:.3}{})\n",
        pts.len(),
        f.a,
        f.a_se,
        f.b,
        f.b_se,
        f.corr_ab,
        if f.b_at_bound { " (b at its bound 0)" } else { "" },
        f.chi2,
        f.dof,
        if f.dof > 0 { f.chi2 / f.dof as f64 } else { f64::NAN },
        if f.dof > 0 {
            format!(
                ", P(χ² larger) ≈ {:.3}",
                stats::chi2_sf(f.chi2, f.dof as f64)
            )
        } else {
            String::new()
        }
    );
    for p in pts {
        let m = model(geometry, p.diameter, f.a, f.b);
        s.push_str(&format!(
            "  D = {:>6.3}: n_c = {:.4} ± {:.4}, fit {:.4}, pull {:+.2}\n",
            p.diameter,
            p.n_c,
            p.se,
            m,
            (p.n_c - m) / p.se
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_a_and_b_from_exact_points() {
        let pts: Vec<NcPoint> = [3.0, 4.0, 5.0, 6.0, 8.0]
            .iter()
            .map(|&d| NcPoint {
                diameter: d,
                n_c: 0.8 * std::f64::consts::PI * d / (1.0 + 0.9 / d),
                se: 0.05,
            })
            .collect();
        let f = fit_nc(Geometry::Cylinder, &pts).unwrap();
        assert!((f.a - 0.8).abs() < 1e-8, "{f:?}");
        assert!((f.b - 0.9).abs() < 1e-6, "{f:?}");
        assert!(f.chi2 < 1e-12);
        assert!(f.a_se > 0.0 && f.b_se > 0.0 && f.b_se.is_finite());
        // χ² CDF: k = 2 is 1 − e^{−x/2}.
        assert!((stats::chi2_cdf(3.0, 2.0) - (1.0 - (-1.5f64).exp())).abs() < 1e-12);
        assert!((stats::chi2_cdf(30.0, 2.0) - (1.0 - (-15.0f64).exp())).abs() < 1e-12);
    }

    #[test]
    fn parses_points() {
        let p = parse_points(
            "# measured\ndiameter_sigma,n_c_per_sigma,n_c_se\n4,8.1,0.2\n6,12.5,0.3\n",
            "t",
        )
        .unwrap();
        assert_eq!(p.len(), 2);
        assert_eq!(p[1].se, 0.3);
        let e = parse_points("diameter_sigma,n_c\n4,8\n", "nc.csv").unwrap_err();
        assert!(
            e.to_string().contains("nc.csv") && e.to_string().contains("n_c_per_sigma"),
            "{e}"
        );
        assert_eq!(e.exit_code(), 2);
        let e =
            parse_points("diameter_sigma,n_c_per_sigma,n_c_se\n4,x,0.1\n", "nc.csv").unwrap_err();
        assert!(
            e.to_string().contains("nc.csv:2, column 'n_c_per_sigma'"),
            "{e}"
        );
        // the shipped table (with seeds and φ) reads, and its rows write back as they are
        let p =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/dem3d/mechanism/nc.csv");
        let text = std::fs::read_to_string(&p).unwrap();
        let rows: Vec<NcRow> = typed::parse_csv(&text, "nc.csv", NC_HINT).unwrap();
        assert!(rows.len() >= 3 && rows.iter().all(|r| r.seeds.is_some()));
        let lines: Vec<&str> = text
            .lines()
            .filter(|l| !l.starts_with('#'))
            .skip(1)
            .collect();
        for (r, l) in rows.iter().zip(lines) {
            assert_eq!(typed::csv_line(r).unwrap(), l);
        }
    }
}
