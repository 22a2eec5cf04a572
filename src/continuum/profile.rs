//! The piecewise wall-force profile ⟨F_w(z)⟩ of the paper and the right-hand side of the
//! depth-dependent Janssen equation dΣ/dz = ρg − (P/A) τ(z), τ = n_c ⟨F_w⟩ / P
//! (docs/physics.md §3):
//!
//! ```text
//! ⟨F_w(z)⟩ = 0                                     z < h_a
//!          = F_c  (≤ 0, compressive)               h_a ≤ z < h*
//!          = k P Σ(z) (1 − e^{−(z−h*)/ξ}) / n_c     z ≥ h*
//! ```
//!
//! Every solver integrates the *deviation from hydrostatics* Δ(z) = Σ(z) − ρ g z, so that the
//! excess max(m_a/m) − 1 = Δ(h*)/(ρ g h*) never comes from a cancellation, even when it is 1e-7.

use super::geometry::Column;
use super::params::Params;

/// The profile assembled for one column: every constant a solver needs, in reduced units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Profile {
    /// Bulk density ρ (g = 1).
    pub rho: f64,
    /// h_a (σ).
    pub h_a: f64,
    /// h* (σ).
    pub h_star: f64,
    /// ξ (σ).
    pub xi: f64,
    /// Deep-column rate c = (P/A) k (1/σ): τ (P/A) → c Σ.
    pub c: f64,
    /// Band rate C = −n_c F_c / A ≥ 0 (stress gained per unit depth in the band).
    pub band: f64,
    /// n_c (1/σ).
    pub n_c: f64,
    /// F_c actually used (0 when the column is below `anomaly_min_diameter`).
    pub f_c: f64,
    /// True when F_c was set to 0 because the column is too narrow for a wedge.
    pub suppressed: bool,
}

impl Profile {
    /// Assembles the profile of `params` in `column`.
    pub fn new(params: &Params, column: &Column) -> Profile {
        let suppressed = column.size < params.anomaly_min_diameter && params.f_c != 0.0;
        let f_c = if column.size < params.anomaly_min_diameter {
            0.0
        } else {
            params.f_c
        };
        let n_c = column.contacts_per_height(params.a, params.b);
        Profile {
            rho: column.bulk_density(params.phi),
            h_a: params.h_a,
            h_star: params.h_star,
            xi: params.xi,
            c: column.p_over_a() * params.k,
            band: -n_c * f_c / column.area(),
            n_c,
            f_c,
            suppressed,
        }
    }

    /// Closed-form deviation Δ(z) = C · max(0, min(z, h*) − h_a), valid for z ≤ h*.
    #[inline]
    pub fn band_deviation(&self, z: f64) -> f64 {
        self.band * (z.min(self.h_star) - self.h_a).max(0.0)
    }

    /// Closed-form Σ(z) = ρ g z + C max(0, z − h_a), valid for z ≤ h*.
    #[inline]
    pub fn closed_form(&self, z: f64) -> f64 {
        self.rho * z + self.band_deviation(z)
    }

    /// Local deep-column rate c (1 − e^{−u/ξ}) at u = z − h* ≥ 0.
    #[inline]
    pub fn rate(&self, u: f64) -> f64 {
        self.c * one_minus_exp_neg(u / self.xi)
    }

    /// dΔ/dz (the deviation form of the Janssen equation) at depth z.
    #[inline]
    pub fn rhs_deviation(&self, z: f64, delta: f64) -> f64 {
        if z < self.h_a {
            0.0
        } else if z < self.h_star {
            self.band
        } else {
            -self.rate(z - self.h_star) * (self.rho * z + delta)
        }
    }

    /// dΣ/dz at depth z.
    #[inline]
    pub fn rhs(&self, z: f64, sigma: f64) -> f64 {
        self.rho + self.rhs_deviation(z, sigma - self.rho * z)
    }

    /// ⟨F_w(z)⟩ (Mg per wall-touching grain; positive = supportive) given Σ(z).
    pub fn wall_force(&self, z: f64, sigma: f64, column: &Column) -> f64 {
        if z < self.h_a {
            0.0
        } else if z < self.h_star {
            self.f_c
        } else {
            self.rate(z - self.h_star) * sigma * column.area() / self.n_c
        }
    }

    /// G(u) − G(s) for 0 ≤ s ≤ u, with G(u) = ∫₀ᵘ c(1 − e^{−t/ξ}) dt, written as
    /// c [ d (1 − e^{−s/ξ}) + e^{−s/ξ} ξ g(d/ξ) ], d = u − s, g(x) = x − 1 + e^{−x}:
    /// both terms are ≥ 0, so nothing cancels for any ξ (1e-9σ or 1e12σ) or depth.
    #[inline]
    pub fn delta_g(&self, s: f64, u: f64) -> f64 {
        let d = u - s;
        let es = (-s / self.xi).exp();
        self.c * (d * one_minus_exp_neg(s / self.xi) + es * self.xi * g_fn(d / self.xi))
    }

    /// Σ∞ = ρ g A/(P k), the deep-column saturation stress (None when k = 0).
    pub fn sigma_inf(&self) -> Option<f64> {
        (self.c > 0.0).then(|| self.rho / self.c)
    }
}

/// 1 − e^{−x} without cancellation.
#[inline]
pub fn one_minus_exp_neg(x: f64) -> f64 {
    -(-x).exp_m1()
}

/// g(x) = x − 1 + e^{−x} ≥ 0 for x ≥ 0, by its Taylor series where the direct form would cancel.
#[inline]
pub fn g_fn(x: f64) -> f64 {
    if x < 0.5 {
        // x²/2 − x³/6 + x⁴/24 − …, 14 terms: truncation < 1e-17 relative for x < 0.5.
        let mut term = x * x / 2.0;
        let mut sum = term;
        for n in 3..=16 {
            term *= -x / n as f64;
            sum += term;
        }
        sum
    } else {
        x + (-x).exp_m1()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn g_is_continuous_and_accurate() {
        // Around the switch point the series agrees with the direct form.
        let x = 0.5 - 1e-12;
        assert!((g_fn(x) - (x + (-x).exp_m1())).abs() < 1e-16);
        let x = 0.3;
        assert!((g_fn(x) / (x + (-x).exp_m1()) - 1.0).abs() < 1e-14);
        // Tiny x: x²/2.
        assert!((g_fn(1e-9) / 5e-19 - 1.0).abs() < 1e-8);
        // Large x: x − 1.
        assert!((g_fn(1e6) - (1e6 - 1.0)).abs() < 1e-9);
    }

    #[test]
    fn delta_g_equals_difference_of_g() {
        let col = Column::new(super::super::Geometry::Cylinder, 8.0).unwrap();
        let p = Profile::new(&Params::default(), &col);
        let big_g = |u: f64| p.c * (u - p.xi * one_minus_exp_neg(u / p.xi));
        for (s, u) in [(0.0, 1.0), (0.3, 7.0), (5.0, 5.5), (20.0, 90.0)] {
            let d = p.delta_g(s, u);
            assert!(
                (d - (big_g(u) - big_g(s))).abs() < 1e-13 * (1.0 + d),
                "{s} {u}"
            );
        }
    }
}
