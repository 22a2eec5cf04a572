//! Model comparison by information criteria: χ², reduced χ², AIC, BIC and ΔAIC.
//!
//! With absolute weights (readings with std), −2 ln L = χ² + const, so AIC = χ² + 2p and
//! BIC = χ² + p ln n (Akaike 1974; Schwarz 1978). Without std, the noise level is estimated and
//! −2 ln L = n ln(RSS/n) + const, so AIC = n ln(RSS/n) + 2p, BIC = n ln(RSS/n) + p ln n
//! (Burnham & Anderson 2002, §2.2). Only differences between laws fitted to the same readings
//! are meaningful. ΔAIC > 10: essentially no support for the worse law.

use serde::Serialize;

/// One row of the comparison table.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// The law.
    pub law: crate::fit::models::LawKind,
    /// Readings n.
    pub n: usize,
    /// Free parameters p.
    pub p: usize,
    /// χ² (weighted) or residual sum of squares.
    pub chi2: f64,
    /// χ²/(n − p).
    pub reduced_chi2: f64,
    /// Akaike information criterion.
    pub aic: f64,
    /// Bayesian information criterion.
    pub bic: f64,
    /// AIC minus the smallest AIC of the table.
    pub delta_aic: f64,
}

/// (AIC, BIC) for χ² over n readings and p parameters.
pub fn information(chi2: f64, n: usize, p: usize, weighted: bool) -> (f64, f64) {
    let nf = n as f64;
    let pf = p as f64;
    let base = if weighted {
        chi2
    } else {
        nf * (chi2.max(f64::MIN_POSITIVE) / nf).ln()
    };
    (base + 2.0 * pf, base + pf * nf.ln())
}

/// The table for fits given as (law, χ², n, p); fills ΔAIC. Returns the rows (input order)
/// and the index of the preferred (smallest AIC) law.
pub fn table(
    fits: &[(crate::fit::models::LawKind, f64, usize, usize)],
    weighted: bool,
) -> (Vec<Row>, usize) {
    let mut rows: Vec<Row> = fits
        .iter()
        .map(|(law, chi2, n, p)| {
            let (aic, bic) = information(*chi2, *n, *p, weighted);
            Row {
                law: *law,
                n: *n,
                p: *p,
                chi2: *chi2,
                reduced_chi2: chi2 / (n.saturating_sub(*p)).max(1) as f64,
                aic,
                bic,
                delta_aic: 0.0,
            }
        })
        .collect();
    let best = rows
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.aic.total_cmp(&b.1.aic))
        .map(|(i, _)| i)
        .unwrap_or(0);
    let min = rows.get(best).map(|r| r.aic).unwrap_or(0.0);
    for r in &mut rows {
        r.delta_aic = r.aic - min;
    }
    (rows, best)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn aic_penalises_parameters_and_prefers_lower_chi2() {
        let (rows, best) = table(
            &[
                (crate::fit::models::LawKind::Janssen, 100.0, 50, 1),
                (crate::fit::models::LawKind::Reverse, 99.0, 50, 5),
            ],
            true,
        );
        assert_eq!(best, 0);
        assert!((rows[1].delta_aic - 7.0).abs() < 1e-12);
        let (rows, best) = table(
            &[
                (crate::fit::models::LawKind::Janssen, 100.0, 50, 1),
                (crate::fit::models::LawKind::Reverse, 50.0, 50, 5),
            ],
            true,
        );
        assert_eq!(best, 1);
        assert!((rows[0].delta_aic - 42.0).abs() < 1e-12);
        let (aic, _) = information(50.0, 50, 0, false);
        assert!(aic.abs() < 1e-12);
    }
}
