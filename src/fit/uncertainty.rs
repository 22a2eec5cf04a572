//! Uncertainties: the covariance of θ from the Jacobian at the optimum, correlations,
//! identifiability flags, bootstrap intervals and propagation to derived quantities.
//!
//! Covariance: C = s² (JᵀJ)⁻¹ (e.g. Press et al., Numerical Recipes, §15.5), with J the
//! Jacobian of the weighted residuals and s² = 1 when the readings carry std (absolute
//! weights), s² = χ²/(n − p) otherwise. The inverse goes through the SVD of J with its columns
//! scaled to unit norm, so that parameters of very different size do not spoil the numerics;
//! directions with a singular value below 1e-6 of the largest (JᵀJ condition > 1e12) are
//! flagged as not determined by the data.

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// Singular-value ratio below which a direction of θ counts as not determined.
pub const SINGULAR_RATIO: f64 = 1e-6;

/// The covariance of θ and what it says about identifiability.
#[derive(Debug, Clone)]
pub struct Covariance {
    /// C (p × p).
    pub cov: DMatrix<f64>,
    /// Correlation matrix C_ij/√(C_ii C_jj).
    pub corr: DMatrix<f64>,
    /// s² applied to (JᵀJ)⁻¹.
    pub scale: f64,
    /// Condition number of JᵀJ after column scaling.
    pub condition: f64,
    /// Per θ entry: involved in a near-singular direction.
    pub undetermined: Vec<bool>,
}

impl Covariance {
    /// Standard errors √C_ii.
    pub fn se(&self) -> Vec<f64> {
        (0..self.cov.nrows())
            .map(|i| self.cov[(i, i)].max(0.0).sqrt())
            .collect()
    }
}

/// Covariance from the weighted-residual Jacobian `j` at the optimum; `scale` = s². A
/// parameter the residuals do not depend on gets an infinite variance.
pub fn covariance(j: &DMatrix<f64>, scale: f64) -> Covariance {
    let p = j.ncols();
    if p == 0 {
        return Covariance {
            cov: DMatrix::zeros(0, 0),
            corr: DMatrix::zeros(0, 0),
            scale,
            condition: 1.0,
            undetermined: vec![],
        };
    }
    // Columns that are exactly zero (the residuals do not move with that parameter at all)
    // are left out of the inversion: their variance is infinite, their correlations undefined.
    let norms: Vec<f64> = (0..p).map(|c| j.column(c).norm()).collect();
    let live: Vec<usize> = (0..p)
        .filter(|&c| norms[c] > 0.0 && norms[c].is_finite())
        .collect();
    let mut undetermined: Vec<bool> = (0..p).map(|c| !live.contains(&c)).collect();
    let q = live.len();
    let mut js = DMatrix::zeros(j.nrows(), q);
    for (k, &c) in live.iter().enumerate() {
        js.set_column(k, &(j.column(c) / norms[c]));
    }
    let mut cov = DMatrix::from_element(p, p, f64::NAN);
    for c in 0..p {
        if undetermined[c] {
            cov[(c, c)] = f64::INFINITY;
        }
    }
    let mut condition = f64::INFINITY;
    if q > 0 {
        let svd = js.svd(false, true);
        let v_t = svd.v_t.expect("v_t requested");
        let s = &svd.singular_values;
        let smax = s.iter().cloned().fold(0.0, f64::max).max(f64::MIN_POSITIVE);
        let smin = s.iter().cloned().fold(f64::INFINITY, f64::min);
        let floor = 1e-10 * smax;
        let mut inv = DMatrix::zeros(q, q);
        for k in 0..s.len() {
            let sk = s[k].max(floor);
            let vk: DVector<f64> = v_t.row(k).transpose();
            inv += &vk * vk.transpose() / (sk * sk);
            if s[k] < SINGULAR_RATIO * smax {
                for i in 0..q {
                    if vk[i].abs() > 0.1 {
                        undetermined[live[i]] = true;
                    }
                }
            }
        }
        for (a, &ca) in live.iter().enumerate() {
            for (b, &cb) in live.iter().enumerate() {
                cov[(ca, cb)] = scale * inv[(a, b)] / (norms[ca] * norms[cb]);
            }
        }
        if q == p {
            condition = (smax / smin.max(f64::MIN_POSITIVE)).powi(2);
        }
    }
    let mut corr = DMatrix::from_element(p, p, f64::NAN);
    for a in 0..p {
        for b in 0..p {
            let d = (cov[(a, a)] * cov[(b, b)]).sqrt();
            if d > 0.0 && d.is_finite() {
                corr[(a, b)] = cov[(a, b)] / d;
            }
        }
    }
    Covariance {
        cov,
        corr,
        scale,
        condition,
        undetermined,
    }
}

/// Flags on one parameter: not determined, relative error > 100%, at a bound.
pub fn flags(value: f64, se: f64, undetermined: bool, lo: f64, hi: f64) -> Vec<String> {
    let mut f = Vec::new();
    if undetermined {
        f.push("not determined (near-singular JᵀJ)".to_string());
    }
    if !(se.is_finite()) || se > value.abs() {
        f.push("relative error > 100%".to_string());
    }
    let tol = 1e-9 * (1.0 + value.abs());
    if (value - lo).abs() <= tol || (value - hi).abs() <= tol {
        f.push("at bound".to_string());
    }
    f
}

/// Standard error of q(θ) by the delta method, σ_q² = ∇qᵀ C ∇q, with central differences of
/// step 1e-4 of each parameter's typical scale (steps that `q` cannot evaluate fall back to
/// one-sided).
pub fn propagate(
    q: &dyn Fn(&[f64]) -> Option<f64>,
    theta: &[f64],
    scale: &[f64],
    cov: &DMatrix<f64>,
) -> Option<f64> {
    let q0 = q(theta)?;
    let p = theta.len();
    let mut g = DVector::zeros(p);
    for i in 0..p {
        let h = 1e-4 * scale[i].max(theta[i].abs());
        let mut tp = theta.to_vec();
        tp[i] += h;
        let mut tm = theta.to_vec();
        tm[i] -= h;
        g[i] = match (q(&tp), q(&tm)) {
            (Some(a), Some(b)) => (a - b) / (2.0 * h),
            (Some(a), None) => (a - q0) / h,
            (None, Some(b)) => (q0 - b) / h,
            (None, None) => return None,
        };
    }
    // Parameters q does not depend on do not contribute, even when their variance is infinite.
    let mut v = 0.0;
    for a in 0..p {
        for b in 0..p {
            if g[a] != 0.0 && g[b] != 0.0 {
                v += g[a] * cov[(a, b)] * g[b];
            }
        }
    }
    v.is_finite().then(|| v.max(0.0).sqrt())
}

/// A bootstrap interval.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Interval {
    /// 15.87% percentile (lower end of the 1-σ interval).
    pub lo68: f64,
    /// 84.13% percentile.
    pub hi68: f64,
    /// 2.5% percentile.
    pub lo95: f64,
    /// 97.5% percentile.
    pub hi95: f64,
    /// Standard deviation of the replicates.
    pub std: f64,
}

/// Percentile interval of `samples` (at least 2).
pub fn interval(samples: &[f64]) -> Option<Interval> {
    if samples.len() < 2 {
        return None;
    }
    let mut v = samples.to_vec();
    v.sort_by(|a, b| a.total_cmp(b));
    let q = |f: f64| {
        let x = f * (v.len() - 1) as f64;
        let i = x.floor() as usize;
        let j = (i + 1).min(v.len() - 1);
        v[i] + (x - i as f64) * (v[j] - v[i])
    };
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (v.len() - 1) as f64;
    Some(Interval {
        lo68: q(0.158_655),
        hi68: q(0.841_345),
        lo95: q(0.025),
        hi95: q(0.975),
        std: var.sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn straight_line_covariance_matches_closed_form() {
        // y = a + b x with unit weights: Var(b) = 1/Σ(x − x̄)².
        let x = [0.0, 1.0, 2.0, 3.0, 4.0];
        let j = DMatrix::from_fn(5, 2, |i, c| if c == 0 { -1.0 } else { -x[i] });
        let c = covariance(&j, 1.0);
        let sxx: f64 = x.iter().map(|v| (v - 2.0) * (v - 2.0)).sum();
        assert!((c.cov[(1, 1)] - 1.0 / sxx).abs() < 1e-12);
        assert!(c.undetermined.iter().all(|u| !u));
        // Two identical columns: not determined.
        let j2 = DMatrix::from_fn(5, 2, |i, _| x[i] + 1.0);
        let c2 = covariance(&j2, 1.0);
        assert!(c2.undetermined.iter().all(|u| *u));
        assert!(flags(1.0, 2.0, false, 0.0, 10.0)
            .iter()
            .any(|f| f.contains("100%")));
        assert!(flags(0.0, 0.1, false, 0.0, 10.0)
            .iter()
            .any(|f| f.contains("bound")));
        let s = propagate(
            &|t: &[f64]| Some(2.0 * t[1]),
            &[0.0, 1.0],
            &[1.0, 1.0],
            &c.cov,
        )
        .unwrap();
        assert!((s - 2.0 / sxx.sqrt()).abs() < 1e-8);
        let iv = interval(&(0..101).map(|i| i as f64).collect::<Vec<_>>()).unwrap();
        assert!((iv.lo95 - 2.5).abs() < 1e-9);
    }
}
