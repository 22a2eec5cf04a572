//! The `exact` path: closed form up to h*, then the integrating-factor solution of the linear
//! ODE Σ' = ρg − c(1 − e^{−u/ξ}) Σ, u = z − h*:
//!
//! ```text
//! Σ(u₁) = Σ(u₀) e^{−(G(u₁)−G(u₀))} + ρ g ∫_{u₀}^{u₁} e^{−(G(u₁)−G(s))} ds,
//! G(u) = ∫₀ᵘ c(1 − e^{−t/ξ}) dt,
//! ```
//!
//! stepping from one requested height to the next. Every exponent is −(G(u₁) − G(s)) ≤ 0, so
//! nothing overflows for tall columns or stiff walls, and G(u₁) − G(s) is evaluated without
//! cancellation ([`Profile::delta_g`]). The integrand rises monotonically towards s = u₁, so the
//! integral is cut into panels laid backwards from u₁ with doubling lengths, starting at the local
//! e-folding length 1/(c(1 − e^{−u₁/ξ})); each panel is integrated with adaptive Gauss–Kronrod
//! (G3/K7; G7/K15 for the reference solution) to relative tolerance rtol, and the remote tail is dropped once its bound is below
//! 1e-3 rtol of the integral. Since both terms are positive and the propagator is ≤ 1, relative
//! errors do not grow from one height to the next: the reported estimate is the accumulated
//! quadrature error bound.

use super::super::profile::Profile;
use super::{Raw, Work};
use crate::error::Result;

/// Kronrod K15 nodes on [-1, 1] (positive half, descending; the last is 0). QUADPACK qk15.
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
/// Kronrod K15 weights.
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
/// Gauss G7 weights for the K15 nodes with odd index (1, 3, 5, 7).
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// Kronrod K7 nodes (positive half, descending; the last is 0); G3 uses indices 1 and 3.
const XK7: [f64; 4] = [
    0.960_491_268_708_020_3,
    0.774_596_669_241_483_4,
    0.434_243_749_346_802_6,
    0.0,
];
/// Kronrod K7 weights.
const WK7: [f64; 4] = [
    0.104_656_226_026_467_3,
    0.268_488_089_868_333_4,
    0.401_397_414_775_962_2,
    0.450_916_538_658_474_1,
];
/// Gauss G3 weights (nodes ±√(3/5) and 0).
const WG3: [f64; 2] = [5.0 / 9.0, 8.0 / 9.0];

/// Which embedded pair a panel uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Rule {
    /// G3/K7: 7 evaluations, the default (panels are short next to the solution's scales).
    K7,
    /// G7/K15: 15 evaluations, used for the reference solution.
    K15,
}

/// One G3/K7 panel: (K7 value, |K7 − G3|).
#[inline]
fn gk7<F: FnMut(f64) -> f64>(f: &mut F, a: f64, b: f64) -> (f64, f64) {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let fc = f(c);
    let f0 = f(c - h * XK7[0]) + f(c + h * XK7[0]);
    let f1 = f(c - h * XK7[1]) + f(c + h * XK7[1]);
    let f2 = f(c - h * XK7[2]) + f(c + h * XK7[2]);
    let k = WK7[0] * f0 + WK7[1] * f1 + WK7[2] * f2 + WK7[3] * fc;
    let g = WG3[0] * f1 + WG3[1] * fc;
    (k * h, ((k - g) * h).abs())
}

/// One G7/K15 panel: (K15 value, |K15 − G7|).
#[inline]
fn gk15<F: FnMut(f64) -> f64>(f: &mut F, a: f64, b: f64) -> (f64, f64) {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let fc = f(c);
    let mut k = fc * WGK[7];
    let mut g = fc * WG[3];
    for j in 0..7 {
        let dx = h * XGK[j];
        let s = f(c - dx) + f(c + dx);
        k += WGK[j] * s;
        if j % 2 == 1 {
            g += WG[j / 2] * s;
        }
    }
    (k * h, ((k - g) * h).abs())
}

/// Adaptive bisection of one panel to relative tolerance `rtol`.
fn adapt<F: FnMut(f64) -> f64>(
    f: &mut F,
    a: f64,
    b: f64,
    rtol: f64,
    rule: Rule,
    depth: u32,
    work: &mut Work,
) -> (f64, f64) {
    let (v, e) = match rule {
        Rule::K7 => {
            work.evaluations += 7;
            gk7(f, a, b)
        }
        Rule::K15 => {
            work.evaluations += 15;
            gk15(f, a, b)
        }
    };
    work.steps += 1;
    if e <= rtol * v.abs() || e <= f64::MIN_POSITIVE || depth >= 40 || (b - a) <= 1e-14 * b.abs() {
        return (v, e);
    }
    work.rejected += 1;
    let m = 0.5 * (a + b);
    let (v1, e1) = adapt(f, a, m, rtol, rule, depth + 1, work);
    let (v2, e2) = adapt(f, m, b, rtol, rule, depth + 1, work);
    (v1 + v2, e1 + e2)
}

/// ∫_{u₀}^{u₁} e^{−(G(u₁)−G(s))} ds with its error bound.
fn propagator_integral(
    p: &Profile,
    u0: f64,
    u1: f64,
    rtol: f64,
    rule: Rule,
    work: &mut Work,
) -> (f64, f64) {
    let len = u1 - u0;
    if len <= 0.0 {
        return (0.0, 0.0);
    }
    if p.c == 0.0 {
        return (len, 0.0);
    }
    let mut f = |s: f64| (-p.delta_g(s, u1)).exp();
    let r_end = p.rate(u1);
    let mut width = if r_end > 0.0 {
        (1.0 / r_end).min(len)
    } else {
        len
    };
    let mut total = 0.0;
    let mut err = 0.0;
    let mut b = u1;
    loop {
        let a = (b - width).max(u0);
        let (v, e) = adapt(&mut f, a, b, rtol, rule, 0, work);
        total += v;
        err += e;
        if a <= u0 {
            break;
        }
        // The integrand increases with s: the rest is at most f(a) (a − u₀).
        let tail = f(a) * (a - u0);
        work.evaluations += 1;
        if tail <= 1e-3 * rtol * total {
            err += tail;
            break;
        }
        b = a;
        width *= 2.0;
    }
    (total, err)
}

/// Δ at sorted heights. Many heights past h* (a scale logged at 10 Hz, 10⁶ readings) are
/// served by [`solve_dense`], which costs a fixed number of quadratures instead of one per
/// height; a few heights take the height-by-height path.
pub(crate) fn solve_sorted(p: &Profile, hs: &[f64], rtol: f64) -> Result<Raw> {
    let above = hs.len() - hs.partition_point(|h| *h <= p.h_star);
    if above >= DENSE_MIN_HEIGHTS {
        if let Some(raw) = solve_dense(p, hs, rtol)? {
            return Ok(raw);
        }
    }
    solve_sorted_with(p, hs, rtol, Rule::K7)
}

/// Heights past h* from which the dense solve (`solve_dense`) is tried (below it, fits of
/// shipped data keep the height-by-height path and its bits).
pub const DENSE_MIN_HEIGHTS: usize = 4096;

/// Σ on a uniform grid of depths u = z − h* (the height-by-height path at the nodes), then
/// 4-point Lagrange interpolation at the requested heights; heights ≤ h* take the closed form.
/// The spacing starts at min(ξ, 1/c)/16 and is halved until the interpolation error estimate
/// is below rtol/2: the cubic through the nodes j ± 1, j ± 2 misses Σ_j by 1/6 Δ⁴ Σ⁗, the
/// interpolant between nodes by at most 0.04 Δ⁴ Σ⁗, so a quarter of the leave-one-out miss
/// bounds the latter. The estimate is added to the quadrature bound. `None` when the grid
/// would not be smaller than a quarter of the heights (then one quadrature per height is cheaper).
pub(crate) fn solve_dense(p: &Profile, hs: &[f64], rtol: f64) -> Result<Option<Raw>> {
    let first = hs.partition_point(|h| *h <= p.h_star);
    let above = hs.len() - first;
    let Some(&h_max) = hs.last() else {
        return Ok(None);
    };
    let u_max = h_max - p.h_star;
    let mut scale = p.xi;
    if p.c > 0.0 {
        scale = scale.min(1.0 / p.c);
    }
    if !(scale.is_finite() && scale > 0.0 && u_max > 0.0) {
        return Ok(None);
    }
    let mut du = scale / 16.0;
    let mut work = Work::default();
    loop {
        let n = (u_max / du).ceil() as usize + 1;
        if n.max(5) > above / 4 {
            return Ok(None);
        }
        let n = n.max(5);
        let du_n = u_max / (n - 1) as f64;
        let nodes: Vec<f64> = (0..n).map(|j| p.h_star + j as f64 * du_n).collect();
        let raw = solve_sorted_with(p, &nodes, rtol, Rule::K7)?;
        work.add(raw.work);
        let s = &raw.sigma;
        let mut est: f64 = 0.0;
        for j in 2..n - 2 {
            let loo = (-s[j - 2] + 4.0 * s[j - 1] + 4.0 * s[j + 1] - s[j + 2]) / 6.0;
            if s[j] > 0.0 {
                est = est.max(0.25 * (loo - s[j]).abs() / s[j]);
            }
        }
        if est > 0.5 * rtol && du_n > 1e-9 * scale {
            du = du_n / 2.0;
            continue;
        }
        let mut deviation = Vec::with_capacity(hs.len());
        let mut sigma = Vec::with_capacity(hs.len());
        for &h in &hs[..first] {
            deviation.push(p.band_deviation(h));
            sigma.push(p.closed_form(h));
        }
        for &h in &hs[first..] {
            let x = (h - p.h_star) / du_n;
            let j0 = (x.floor() as usize).saturating_sub(1).min(n - 4);
            let t = x - j0 as f64;
            let (t1, t2, t3) = (t - 1.0, t - 2.0, t - 3.0);
            let v = -s[j0] * t1 * t2 * t3 / 6.0 + s[j0 + 1] * t * t2 * t3 / 2.0
                - s[j0 + 2] * t * t1 * t3 / 2.0
                + s[j0 + 3] * t * t1 * t2 / 6.0;
            deviation.push(v - p.rho * h);
            sigma.push(v);
        }
        return Ok(Some(Raw {
            deviation,
            sigma,
            work,
            error_estimate: raw.error_estimate.map(|e| e + est),
        }));
    }
}

/// Δ at sorted heights with a chosen panel rule.
pub(crate) fn solve_sorted_with(p: &Profile, hs: &[f64], rtol: f64, rule: Rule) -> Result<Raw> {
    let mut deviation = Vec::with_capacity(hs.len());
    let mut sigma = Vec::with_capacity(hs.len());
    let mut work = Work::default();
    // State at depth h* + u0: Σ and its absolute error bound.
    let mut u0 = 0.0;
    let mut s0 = p.closed_form(p.h_star);
    let mut e0 = 0.0;
    let mut max_rel: f64 = 0.0;
    for &h in hs {
        if h <= p.h_star {
            deviation.push(p.band_deviation(h));
            sigma.push(p.closed_form(h));
            continue;
        }
        let u1 = h - p.h_star;
        if u1 > u0 {
            let prop = (-p.delta_g(u0, u1)).exp();
            let (i, ie) = propagator_integral(p, u0, u1, rtol, rule, &mut work);
            s0 = s0 * prop + p.rho * i;
            e0 = e0 * prop + p.rho * ie + 4.0 * f64::EPSILON * s0;
            work.evaluations += 1;
            u0 = u1;
        }
        if s0 > 0.0 {
            max_rel = max_rel.max(e0 / s0);
        }
        deviation.push(s0 - p.rho * h);
        sigma.push(s0);
    }
    Ok(Raw {
        deviation,
        sigma,
        work,
        error_estimate: Some(max_rel),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::continuum::{Column, Geometry, Params};

    /// The grid-and-interpolate path agrees with one quadrature per height to the tolerance,
    /// for a narrow and a wide column (the deep-column scale 1/c differs tenfold).
    #[test]
    fn dense_heights_match_height_by_height_to_rtol() {
        for size in [4.0, 40.0] {
            let col = Column::new(Geometry::Cylinder, size).unwrap();
            let p = Profile::new(&Params::default(), &col);
            let hs: Vec<f64> = (0..20_000).map(|i| 0.37 + i as f64 * 0.003).collect();
            let rtol = 1e-10;
            let dense = solve_dense(&p, &hs, rtol)
                .unwrap()
                .expect("grid is worth it");
            let each = solve_sorted_with(&p, &hs, rtol, Rule::K7).unwrap();
            let worst = dense
                .sigma
                .iter()
                .zip(&each.sigma)
                .map(|(a, b)| ((a - b) / b).abs())
                .fold(0.0, f64::max);
            assert!(
                worst < 10.0 * rtol,
                "D = {size}: max relative miss {worst:e}"
            );
            let est = dense.error_estimate.unwrap();
            assert!(est < rtol, "D = {size}: estimate {est:e}");
            assert!(
                2 * dense.work.evaluations < each.work.evaluations,
                "D = {size}: {} integrand evaluations on the grid, {} height by height",
                dense.work.evaluations,
                each.work.evaluations
            );
        }
    }

    /// A few heights are not worth a grid.
    #[test]
    fn few_heights_keep_the_height_by_height_path() {
        let col = Column::new(Geometry::Cylinder, 16.0).unwrap();
        let p = Profile::new(&Params::default(), &col);
        let hs: Vec<f64> = (1..200).map(|i| i as f64 * 0.3).collect();
        assert!(solve_dense(&p, &hs, 1e-10).unwrap().is_none());
    }
}
