//! Small-sample statistics for ensembles of replicate runs: mean, standard deviation and
//! standard error over seeds ([`crate::stats`], re-exported), medians and Student-t quantiles (for intervals from a handful of seeds).
//!
//! The t quantile inverts the t distribution's CDF, F(t) = 1 − ½ I_{ν/(ν+t²)}(ν/2, ½) for t ≥ 0,
//! with the regularized incomplete beta function from its continued fraction (Numerical
//! Recipes, 3rd ed., §6.4) and ln Γ from Lanczos' approximation (§6.1).

pub use crate::stats::{mean, sd, se};

/// Median (NaN for no values).
pub fn median(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mut w = v.to_vec();
    w.sort_by(|a, b| a.total_cmp(b));
    let n = w.len();
    if n % 2 == 1 {
        w[n / 2]
    } else {
        0.5 * (w[n / 2 - 1] + w[n / 2])
    }
}

/// ln Γ(x) for x > 0 (Lanczos, g = 7, 9 terms; relative error ≈ 1e-15).
pub fn ln_gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Γ(x)Γ(1 − x) = π / sin(πx).
        return (std::f64::consts::PI / (std::f64::consts::PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + G + 0.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// Continued fraction of the incomplete beta function (modified Lentz).
fn beta_cf(a: f64, b: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..=300 {
        let m = m as f64;
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 + aa * d;
        if d.abs() < TINY {
            d = TINY;
        }
        c = 1.0 + aa / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        h *= d * c;
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 + aa * d;
        if d.abs() < TINY {
            d = TINY;
        }
        c = 1.0 + aa / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

/// Regularized incomplete beta function I_x(a, b), 0 ≤ x ≤ 1.
pub fn inc_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln();
    let front = ln_front.exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_cf(a, b, x) / a
    } else {
        1.0 - front * beta_cf(b, a, 1.0 - x) / b
    }
}

/// CDF of Student's t distribution with `dof` degrees of freedom (dof > 0, may be fractional).
pub fn t_cdf(t: f64, dof: f64) -> f64 {
    let tail = 0.5 * inc_beta(0.5 * dof, 0.5, dof / (dof + t * t));
    if t >= 0.0 {
        1.0 - tail
    } else {
        tail
    }
}

/// Quantile of Student's t distribution: the t with P(T ≤ t) = p, for 0 < p < 1 and dof > 0.
/// dof = ∞ gives the normal quantile.
pub fn t_quantile(p: f64, dof: f64) -> f64 {
    assert!(p > 0.0 && p < 1.0, "t_quantile: p = {p} not in (0, 1)");
    if p < 0.5 {
        return -t_quantile(1.0 - p, dof);
    }
    if p == 0.5 {
        return 0.0;
    }
    let dof = dof.min(1e7);
    // Bracket, then bisect (the CDF is monotone; 200 halvings reach machine precision).
    let mut hi = 1.0;
    while t_cdf(hi, dof) < p {
        hi *= 2.0;
        if hi > 1e12 {
            return f64::INFINITY;
        }
    }
    let mut lo = 0.0;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if t_cdf(mid, dof) < p {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-14 * hi {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// Two-sided central probability of ±1 standard deviation of a normal distribution (68.27%).
pub const ONE_SIGMA: f64 = 0.682_689_492_137_085_9;

/// CDF of χ² with k dof: the regularized lower incomplete gamma P(k/2, x/2), by its series for
/// x/2 < k/2 + 1 and by the continued fraction of Q otherwise (Numerical Recipes §6.2).
pub fn chi2_cdf(x: f64, k: f64) -> f64 {
    let a = 0.5 * k;
    let x = 0.5 * x;
    if x <= 0.0 {
        return 0.0;
    }
    if x < a + 1.0 {
        let mut sum = 1.0 / a;
        let mut term = sum;
        for n in 1..500 {
            term *= x / (a + n as f64);
            sum += term;
            if term < sum * 1e-15 {
                break;
            }
        }
        (sum.ln() - x + a * x.ln() - ln_gamma(a)).exp()
    } else {
        // Continued fraction for Q(a, x) (Numerical Recipes §6.2).
        let mut b = x + 1.0 - a;
        let mut c = 1e300;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..500 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < 1e-300 {
                d = 1e-300;
            }
            c = b + an / c;
            if c.abs() < 1e-300 {
                c = 1e-300;
            }
            d = 1.0 / d;
            let del = d * c;
            h *= del;
            if (del - 1.0).abs() < 1e-15 {
                break;
            }
        }
        1.0 - (-x + a * x.ln() - ln_gamma(a)).exp() * h
    }
}

/// P(χ² ≥ x) for k degrees of freedom: 1 − [`chi2_cdf`].
pub fn chi2_sf(x: f64, k: f64) -> f64 {
    1.0 - chi2_cdf(x, k)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_quantiles_match_tables() {
        // Values from mpmath (30 digits; they agree with Abramowitz & Stegun Table 26.10). dof = 1e9
        // is evaluated at dof = 1e7, within 3e-7 of the normal quantile.
        let cases = [
            (0.975, 1.0, 12.7062047362),
            (0.975, 2.0, 4.30265272975),
            (0.975, 5.0, 2.57058183564),
            (0.975, 9.0, 2.26215716280),
            (0.975, 30.0, 2.04227245630),
            (0.95, 3.0, 2.35336343480),
            (0.841_344_746, 5.0, 1.110_506_578_01),
            (0.975, 1e9, 1.95996398454),
        ];
        for (p, dof, want) in cases {
            let got = t_quantile(p, dof);
            assert!(
                (got - want).abs() < if dof > 1e6 { 3e-7 } else { 1e-9 } * want,
                "t({p}, {dof}) = {got}, want {want}"
            );
            assert!((t_quantile(1.0 - p, dof) + got).abs() < 1e-12);
        }
        assert!((ln_gamma(5.0) - 24f64.ln()).abs() < 1e-13);
        assert!((ln_gamma(0.5) - std::f64::consts::PI.sqrt().ln()).abs() < 1e-13);
    }

    #[test]
    fn mean_sd_se_median() {
        let v = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(mean(&v), 2.5);
        assert!((sd(&v).unwrap() - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert!((se(&v).unwrap() - (5.0f64 / 3.0).sqrt() / 2.0).abs() < 1e-15);
        assert_eq!(sd(&[1.0]), None);
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&v), 2.5);
    }
}
