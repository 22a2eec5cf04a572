//! A model = parameters + column: Σ(h), m_a/m(h), m_a(m), and the derived quantities
//! (max(m_a/m) at h*, h_d, m∞, the analytic maximum of paper Eq. maxan).

use super::geometry::Column;
use super::params::Params;
use super::profile::Profile;
use super::solve::{self, Solution, Solver};
use crate::error::{Error, Result};
use serde::Serialize;

/// The continuum model of one column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Model {
    /// Profile and packing parameters.
    pub params: Params,
    /// The column.
    pub column: Column,
}

/// Derived quantities of a model (reduced units).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// max over h of m_a/m (1 when there is no anomaly).
    pub max_ratio: f64,
    /// max(m_a/m) − 1 = Δ(h*)/(ρ g h*), computed from the deviation (no cancellation).
    pub excess: f64,
    /// Paper Eq. (maxan): |F_c| n_c/(ρ g A) (1 − h_a/h*) (= 4|F_c| n_c/(π ρ g D²)(1 − h_a/h*)).
    pub excess_analytic: f64,
    /// Where m_a/m starts to exceed 1 (σ).
    pub h_a: f64,
    /// Where the maximum is (σ): h* when there is an anomaly.
    pub h_star: f64,
    /// Height > h* where m_a/m = 1 again (σ); None when it never returns to 1 (k = 0) or never
    /// exceeded it.
    pub h_d: Option<f64>,
    /// Saturation apparent mass m∞ = A Σ∞/g (M); None when k = 0.
    pub m_inf: Option<f64>,
    /// Σ∞ = ρ g A/(P k); None when k = 0.
    pub sigma_inf: Option<f64>,
    /// Bulk density ρ.
    pub rho: f64,
    /// Wall contacts per unit height n_c (1/σ).
    pub n_c: f64,
    /// True when F_c was set to 0 because the column is narrower than `anomaly_min_diameter`.
    pub anomaly_suppressed: bool,
}

impl Model {
    /// A validated model.
    pub fn new(params: Params, column: Column) -> Result<Model> {
        params.validate()?;
        Column::new(column.geometry, column.size)?;
        Ok(Model { params, column })
    }

    /// The assembled wall-force profile.
    pub fn profile(&self) -> Profile {
        Profile::new(&self.params, &self.column)
    }

    /// Bulk density ρ.
    pub fn density(&self) -> f64 {
        self.column.bulk_density(self.params.phi)
    }

    /// Added mass m = ρ A h (M) of a column of height h (σ).
    pub fn added_mass(&self, h: f64) -> f64 {
        self.density() * self.column.area() * h
    }

    /// Height h = m/(ρ A) (σ) holding added mass m (M).
    pub fn height_for_mass(&self, m: f64) -> f64 {
        m / (self.density() * self.column.area())
    }

    /// Σ at `heights` (σ, any order).
    pub fn stress(&self, heights: &[f64], solver: &Solver) -> Result<Solution> {
        solve::solve(&self.profile(), heights, solver)
    }

    /// m_a/m = Σ(h)/(ρ g h) at `heights` (1 at h = 0, the hydrostatic limit).
    pub fn ratio(&self, heights: &[f64], solver: &Solver) -> Result<Vec<f64>> {
        let rho = self.density();
        let sol = self.stress(heights, solver)?;
        Ok(heights
            .iter()
            .zip(&sol.deviation)
            .map(|(&h, &d)| if h > 0.0 { 1.0 + d / (rho * h) } else { 1.0 })
            .collect())
    }

    /// Apparent mass m_a = A Σ(h)/g (M) at `heights`.
    pub fn apparent_mass(&self, heights: &[f64], solver: &Solver) -> Result<Vec<f64>> {
        let a = self.column.area();
        Ok(self
            .stress(heights, solver)?
            .sigma
            .into_iter()
            .map(|s| a * s)
            .collect())
    }

    /// Paper Eq. (maxan) written for any geometry: |F_c| n_c/(ρ g A) (1 − h_a/h*).
    pub fn excess_analytic(&self) -> f64 {
        let p = self.profile();
        if p.h_star <= 0.0 {
            return 0.0;
        }
        p.f_c.abs() * p.n_c / (p.rho * self.column.area()) * (1.0 - p.h_a / p.h_star)
    }

    /// Derived quantities, using `solver` for Σ.
    pub fn summary(&self, solver: &Solver) -> Result<Summary> {
        let p = self.profile();
        let anomaly = p.band > 0.0 && p.h_star > p.h_a;
        let excess = if anomaly {
            let sol = self.stress(&[p.h_star], solver)?;
            sol.deviation[0] / (p.rho * p.h_star)
        } else {
            0.0
        };
        let h_d = if anomaly && p.c > 0.0 {
            self.find_h_d(solver)?
        } else {
            None
        };
        Ok(Summary {
            max_ratio: 1.0 + excess,
            excess,
            excess_analytic: self.excess_analytic(),
            h_a: p.h_a,
            h_star: p.h_star,
            h_d,
            m_inf: p.sigma_inf().map(|s| s * self.column.area()),
            sigma_inf: p.sigma_inf(),
            rho: p.rho,
            n_c: p.n_c,
            anomaly_suppressed: p.suppressed,
        })
    }

    /// The root of Δ(h) = 0 above h* (Δ decreases strictly there), bracketed by doubling and
    /// refined by bisection to 1e-12 relative. None when no sign change is found below 10⁹σ.
    fn find_h_d(&self, solver: &Solver) -> Result<Option<f64>> {
        let p = self.profile();
        let dev = |h: f64| -> Result<f64> { Ok(self.stress(&[h], solver)?.deviation[0]) };
        let mut lo = p.h_star;
        let mut step = p.xi.max(1.0 / p.c.max(1e-300)).clamp(1e-6, 1e9);
        let mut hi = lo + step;
        let mut found = false;
        for _ in 0..80 {
            if dev(hi)? < 0.0 {
                found = true;
                break;
            }
            lo = hi;
            step *= 2.0;
            hi = lo + step;
            if hi > 1e9 {
                break;
            }
        }
        if !found {
            return Ok(None);
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if dev(mid)? > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo <= 1e-12 * hi {
                break;
            }
        }
        let r = 0.5 * (lo + hi);
        if !r.is_finite() {
            return Err(Error::runtime("h_d bisection produced a non-finite height"));
        }
        Ok(Some(r))
    }
}
