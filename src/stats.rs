//! Mean, standard deviation and standard error of a handful of values (seeds, replicates,
//! bootstrap draws): the one place these are computed, with one rule for small n.
//!
//! The rule: the mean of no values is NaN; the sample standard deviation (n − 1 divisor) and
//! the standard error of the mean (s.d./√n) are `None` for fewer than two values, since one
//! value says nothing about the spread. Callers that write a table decide there what an
//! undefined spread looks like ([`sd_or_zero_for_one`] is the convention of the seed tables
//! shipped before this rule was written down).

/// Arithmetic mean (NaN for no values).
pub fn mean(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.iter().sum::<f64>() / v.len() as f64
}

/// Sample standard deviation with the n − 1 divisor (None for fewer than 2 values).
pub fn sd(v: &[f64]) -> Option<f64> {
    if v.len() < 2 {
        return None;
    }
    let m = mean(v);
    let ss: f64 = v.iter().map(|x| (x - m).powi(2)).sum();
    Some((ss / (v.len() - 1) as f64).sqrt())
}

/// Standard error of the mean, s.d./√n (None for fewer than 2 values).
pub fn se(v: &[f64]) -> Option<f64> {
    sd(v).map(|s| s / (v.len() as f64).sqrt())
}

/// Mean and standard error, the undefined s.e. of fewer than two values written as NaN (how
/// the study tables write it).
pub fn mean_se_or_nan(v: &[f64]) -> (f64, f64) {
    (mean(v), se(v).unwrap_or(f64::NAN))
}

/// The s.d. column of the seed tables (`janssen sweep` summaries, the 2D studies' per-width
/// tables, the mechanism tables): [`sd`], with one value written as 0 and none as NaN, as those
/// tables have always had it (kept so that their bytes do not change).
pub fn sd_or_zero_for_one(v: &[f64]) -> f64 {
    match v.len() {
        0 => f64::NAN,
        1 => 0.0,
        _ => sd(v).unwrap_or(f64::NAN),
    }
}

/// One-pass sums for binned statistics (count, Σx, Σx²), under the same rule: the spread of
/// fewer than two values is `None`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Moments {
    /// Number of values.
    pub n: u64,
    /// Σx.
    pub sum: f64,
    /// Σx².
    pub sum_sq: f64,
}

impl Moments {
    /// Adds a value.
    pub fn push(&mut self, x: f64) {
        self.n += 1;
        self.sum += x;
        self.sum_sq += x * x;
    }

    /// Mean (NaN for no values).
    pub fn mean(&self) -> f64 {
        self.sum / self.n as f64
    }

    /// Sample variance (n − 1 divisor, clamped at 0 against round-off; None for n < 2).
    pub fn var(&self) -> Option<f64> {
        if self.n < 2 {
            return None;
        }
        let (n, m) = (self.n as f64, self.mean());
        Some(((self.sum_sq - n * m * m) / (n - 1.0)).max(0.0))
    }

    /// Sample standard deviation (None for n < 2).
    pub fn sd(&self) -> Option<f64> {
        self.var().map(f64::sqrt)
    }

    /// Standard error of the mean (None for n < 2).
    pub fn se(&self) -> Option<f64> {
        self.var().map(|v| (v / self.n as f64).sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_value_has_a_mean_and_no_spread() {
        assert_eq!(mean(&[3.0]), 3.0);
        assert_eq!(sd(&[3.0]), None);
        assert_eq!(se(&[3.0]), None);
        let (m, s) = mean_se_or_nan(&[3.0]);
        assert_eq!(m, 3.0);
        assert!(s.is_nan());
        assert_eq!(sd_or_zero_for_one(&[3.0]), 0.0);
        assert!(mean(&[]).is_nan() && sd_or_zero_for_one(&[]).is_nan());
    }

    #[test]
    fn two_or_more_values_use_the_n_minus_1_divisor() {
        let v = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(mean(&v), 2.5);
        assert!((sd(&v).unwrap() - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert!((se(&v).unwrap() - (5.0f64 / 3.0).sqrt() / 2.0).abs() < 1e-15);
        assert_eq!(sd_or_zero_for_one(&v), sd(&v).unwrap());
        let mut m = Moments::default();
        for x in v {
            m.push(x);
        }
        assert_eq!(m.mean(), 2.5);
        assert!((m.sd().unwrap() - sd(&v).unwrap()).abs() < 1e-15);
        assert!((m.se().unwrap() - se(&v).unwrap()).abs() < 1e-15);
        let mut one = Moments::default();
        one.push(3.0);
        assert_eq!((one.mean(), one.sd(), one.se()), (3.0, None, None));
    }
}
