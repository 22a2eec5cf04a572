//! Robust losses for least squares, as in scipy.optimize.least_squares: the cost is
//! ½ Σ C² ρ(r_i²/C²) with `f_scale` C and ρ one of linear, soft_l1, huber, cauchy.

use crate::error::{Error, Result};
use std::str::FromStr;

/// The shape ρ(z) of the loss (z = r²).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum LossKind {
    /// ρ(z) = z: ordinary least squares.
    Linear,
    /// ρ(z) = 2(√(1+z) − 1): smooth approximation of the l1 loss.
    #[value(name = "soft_l1")]
    SoftL1,
    /// ρ(z) = z for z ≤ 1, 2√z − 1 otherwise.
    Huber,
    /// ρ(z) = ln(1 + z): strongly down-weights outliers.
    Cauchy,
}

impl FromStr for LossKind {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Ok(match s.trim() {
            "linear" => LossKind::Linear,
            "soft_l1" => LossKind::SoftL1,
            "huber" => LossKind::Huber,
            "cauchy" => LossKind::Cauchy,
            other => {
                return Err(Error::input(
                    "--loss",
                    format!("unknown loss '{other}'"),
                    "allowed: linear, soft_l1, huber, cauchy",
                ))
            }
        })
    }
}

/// A loss with its scale: residuals much smaller than `f_scale` are treated as in plain least
/// squares, larger ones are down-weighted (scipy's `loss` and `f_scale`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Loss {
    /// The shape ρ.
    pub kind: LossKind,
    /// Soft margin C between inlier and outlier residuals (in units of the weighted residual).
    pub f_scale: f64,
}

impl Default for Loss {
    fn default() -> Self {
        Loss {
            kind: LossKind::Linear,
            f_scale: 1.0,
        }
    }
}

impl Loss {
    /// (ρ, ρ', ρ'') of the unscaled loss at z.
    fn rho(&self, z: f64) -> (f64, f64, f64) {
        match self.kind {
            LossKind::Linear => (z, 1.0, 0.0),
            LossKind::SoftL1 => {
                let t = 1.0 + z;
                (2.0 * (t.sqrt() - 1.0), 1.0 / t.sqrt(), -0.5 * t.powf(-1.5))
            }
            LossKind::Huber => {
                if z <= 1.0 {
                    (z, 1.0, 0.0)
                } else {
                    (2.0 * z.sqrt() - 1.0, 1.0 / z.sqrt(), -0.5 * z.powf(-1.5))
                }
            }
            LossKind::Cauchy => (z.ln_1p(), 1.0 / (1.0 + z), -1.0 / ((1.0 + z) * (1.0 + z))),
        }
    }

    /// The cost ½ Σ C² ρ(r²/C²).
    pub fn cost(&self, r: &[f64]) -> f64 {
        let c2 = self.f_scale * self.f_scale;
        0.5 * r.iter().map(|x| c2 * self.rho(x * x / c2).0).sum::<f64>()
    }

    /// Row scales (for residuals, for the Jacobian) that turn the robust problem into an
    /// ordinary least-squares step, as scipy's `scale_for_robust_loss_function`:
    /// J_scale = √max(ρ' + 2ρ''r², ε), r ← r ρ'/J_scale, J ← J_scale J (Triggs et al. 2000,
    /// "Bundle adjustment — a modern synthesis", §4.3).
    pub fn row_scales(&self, r: &[f64]) -> Vec<(f64, f64)> {
        let c2 = self.f_scale * self.f_scale;
        r.iter()
            .map(|&x| {
                let z = x * x / c2;
                let (_, d1, d2) = self.rho(z);
                let js = (d1 + 2.0 * d2 * z).max(f64::EPSILON).sqrt();
                (d1 / js, js)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn losses_agree_for_small_residuals_and_derivatives_match() {
        for kind in [
            LossKind::Linear,
            LossKind::SoftL1,
            LossKind::Huber,
            LossKind::Cauchy,
        ] {
            let l = Loss { kind, f_scale: 2.0 };
            // small residuals: ≈ ½ r²
            assert!((l.cost(&[1e-4]) - 0.5e-8).abs() < 1e-14, "{kind:?}");
            // ρ' by finite differences
            for z in [0.3, 2.5] {
                let dz = 1e-6;
                let fd = (l.rho(z + dz).0 - l.rho(z - dz).0) / (2.0 * dz);
                assert!((fd - l.rho(z).1).abs() < 1e-6, "{kind:?} {z}");
                let fd2 = (l.rho(z + dz).1 - l.rho(z - dz).1) / (2.0 * dz);
                assert!((fd2 - l.rho(z).2).abs() < 1e-5, "{kind:?} {z}");
            }
        }
        let c = Loss {
            kind: LossKind::Cauchy,
            f_scale: 1.0,
        };
        assert!(c.cost(&[100.0]) < 5.0);
        assert!("l2".parse::<LossKind>().is_err());
    }
}
