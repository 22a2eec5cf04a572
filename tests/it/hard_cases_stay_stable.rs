//! Hard cases of the continuum model stay numerically stable: no NaN or ∞, no negative stress,
//! Σ increasing wherever the equation forces it (z ≤ h*, and above h* when the approach to Σ∞ is
//! from below with a step-like ξ), and agreement with closed forms that exist in the limits:
//! - ξ → 0 (a step): Σ(u) = Σ∞ + (Σ* − Σ∞) e^{−cu} above h*;
//! - ξ → ∞ and k = 0: Σ(u) = Σ* + ρu (no wall friction below h*);
//! - h = 10⁴σ: Σ = Σ∞ = ρgA/(Pk) to 1e-10;
//! - D = 10⁶σ: the excess (~5e-7) equals Eq. maxan to 1e-10 (no cancellation to 0);
//! - stiff walls k = 10³: the exact path stays finite, positive and on the quasi-static Σ∞(u).

use janssen::continuum::{Column, Geometry, Model, Params, Solver};

fn model(p: Params, d: f64) -> Model {
    Model::new(p, Column::new(Geometry::Cylinder, d).unwrap()).unwrap()
}

fn solvers() -> Vec<Solver> {
    vec![
        Solver::Exact { rtol: 1e-12 },
        Solver::Dopri5 {
            rtol: 1e-11,
            atol: 1e-13,
        },
        Solver::Dop853 {
            rtol: 1e-11,
            atol: 1e-13,
        },
        Solver::Rk4 { steps: 20_000 },
    ]
}

fn grid(stop: f64, n: usize) -> Vec<f64> {
    (1..=n).map(|i| stop * i as f64 / n as f64).collect()
}

/// Finite, non-negative, increasing up to h*.
fn sane(m: &Model, hs: &[f64], sigma: &[f64], what: &str) {
    for (h, s) in hs.iter().zip(sigma) {
        assert!(s.is_finite(), "{what}: Σ({h}) = {s}");
        assert!(*s >= 0.0, "{what}: negative stress Σ({h}) = {s}");
    }
    for w in hs.iter().zip(sigma).collect::<Vec<_>>().windows(2) {
        if *w[1].0 <= m.params.h_star {
            assert!(
                w[1].1 > w[0].1,
                "{what}: Σ not increasing at h = {}",
                w[1].0
            );
        }
    }
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[test]
fn xi_to_zero_is_a_step() {
    let p = Params {
        xi: 1e-9,
        ..Params::default()
    };
    let m = model(p, 8.0);
    let pr = m.profile();
    let s_star = pr.closed_form(pr.h_star);
    let s_inf = pr.sigma_inf().unwrap();
    let hs = grid(60.0, 300);
    for s in solvers() {
        let sol = m.stress(&hs, &s).unwrap();
        sane(&m, &hs, &sol.sigma, &format!("xi=1e-9 {}", s.name()));
        // The step is the ξ → 0 limit; at ξ = 1e-9 the true solution differs by O(cξ) ≈ 7e-11.
        let tol = 2.0 * pr.c * 1e-9 + if s.name() == "exact" { 1e-12 } else { 1e-9 };
        for (h, got) in hs.iter().zip(&sol.sigma) {
            let want = if *h <= pr.h_star {
                pr.closed_form(*h)
            } else {
                s_inf + (s_star - s_inf) * (-pr.c * (h - pr.h_star)).exp()
            };
            assert!(
                rel(*got, want) < tol,
                "{}: Σ({h}) = {got} vs {want}",
                s.name()
            );
        }
        // Approach from below to Σ∞: monotone.
        assert!(s_star < s_inf);
        assert!(sol.sigma.windows(2).all(|w| w[1] >= w[0]), "{}", s.name());
    }
}

#[test]
fn xi_to_infinity_and_k_zero_are_linear() {
    for (label, p) in [
        (
            "xi=1e12",
            Params {
                xi: 1e12,
                ..Params::default()
            },
        ),
        (
            "k=0",
            Params {
                k: 0.0,
                ..Params::default()
            },
        ),
    ] {
        let m = model(p, 8.0);
        let pr = m.profile();
        let hs = grid(200.0, 400);
        for s in solvers() {
            let sol = m.stress(&hs, &s).unwrap();
            sane(&m, &hs, &sol.sigma, label);
            for (h, got) in hs.iter().zip(&sol.sigma) {
                let want = pr.closed_form(h.min(pr.h_star)) + pr.rho * (h - pr.h_star).max(0.0);
                assert!(
                    rel(*got, want) < 1e-9,
                    "{label} {}: Σ({h}) {got} vs {want}",
                    s.name()
                );
            }
        }
        let sum = m.summary(&Solver::default()).unwrap();
        if label == "k=0" {
            assert_eq!(sum.h_d, None, "k = 0: m_a/m never returns to 1");
            assert_eq!(sum.m_inf, None);
        } else {
            // ξ → ∞: the wall coupling grows like c u²/(2ξ), so h_d moves out like √ξ.
            let hd = sum.h_d.expect("returns to 1 eventually");
            assert!(hd > 1e4, "h_d = {hd}");
        }
    }
}

#[test]
fn no_band_and_band_from_the_surface() {
    // h_a = h*: no compressive band, hydrostatic up to h*, then below 1: no anomaly at all.
    let m = model(
        Params {
            h_a: 10.5,
            ..Params::default()
        },
        8.0,
    );
    let hs = grid(40.0, 200);
    for s in solvers() {
        let r = m.ratio(&hs, &s).unwrap();
        for (h, x) in hs.iter().zip(&r) {
            assert!(
                x.is_finite() && *x <= 1.0 + 1e-14,
                "{}: m_a/m({h}) = {x}",
                s.name()
            );
            if *h <= 10.5 {
                assert!((x - 1.0).abs() < 1e-14);
            }
        }
    }
    let sum = m.summary(&Solver::default()).unwrap();
    assert_eq!(sum.excess, 0.0);
    assert_eq!(sum.h_d, None);
    // h_a = 0: the band starts at the surface, Σ = (ρ + C) z up to h*.
    let m = model(
        Params {
            h_a: 0.0,
            ..Params::default()
        },
        8.0,
    );
    let pr = m.profile();
    for s in solvers() {
        let sol = m.stress(&hs, &s).unwrap();
        sane(&m, &hs, &sol.sigma, "h_a=0");
        for (h, got) in hs.iter().zip(&sol.sigma).filter(|(h, _)| **h <= pr.h_star) {
            assert!(rel(*got, (pr.rho + pr.band) * h) < 1e-12, "{}", s.name());
        }
    }
    let sum = m.summary(&Solver::default()).unwrap();
    assert!((sum.excess / sum.excess_analytic - 1.0).abs() < 1e-12);
}

#[test]
fn stiff_walls_stay_finite_and_positive() {
    let m = model(
        Params {
            k: 1e3,
            ..Params::default()
        },
        8.0,
    );
    let pr = m.profile();
    let hs = grid(100.0, 1000);
    let sol = m.stress(&hs, &Solver::Exact { rtol: 1e-12 }).unwrap();
    sane(&m, &hs, &sol.sigma, "k=1e3");
    // Deep down Σ sits on the quasi-static ρ/rate(u) (rate = c(1 − e^{−u/ξ}), c = 500/σ): the
    // correction is O(rate'/rate²) ≈ 1e-5/c² here.
    let last = *sol.sigma.last().unwrap();
    let q = pr.rho / pr.rate(100.0 - pr.h_star);
    assert!(rel(last, q) < 1e-9, "Σ(100) = {last} vs quasi-static {q}");
    assert!(rel(q, pr.sigma_inf().unwrap()) < 1e-6);
    // Where the rate changes slowly, Σ follows the quasi-static ρ/rate(u) to O(1/(c ξ)).
    for (h, s) in hs.iter().zip(&sol.sigma).filter(|(h, _)| **h > 20.0) {
        let q = pr.rho / pr.rate(h - pr.h_star);
        assert!(rel(*s, q) < 1e-3, "Σ({h}) = {s} vs quasi-static {q}");
    }
    // The explicit adaptive paths either agree with the exact one or stop with a clear
    // stiffness error (never a NaN).
    for s in [
        Solver::Dopri5 {
            rtol: 1e-10,
            atol: 1e-14,
        },
        Solver::Dop853 {
            rtol: 1e-10,
            atol: 1e-14,
        },
    ] {
        match m.stress(&hs, &s) {
            Ok(ode) => {
                for (a, b) in ode.sigma.iter().zip(&sol.sigma) {
                    assert!(rel(*a, *b) < 1e-7, "{} {a} vs exact {b}", s.name());
                }
            }
            Err(e) => {
                let msg = e.to_string();
                assert!(msg.contains("stiff") && msg.contains("--solver"), "{msg}");
            }
        }
    }
}

#[test]
fn tall_column_saturates_to_sigma_inf() {
    for d in [4.0, 8.0, 29.0] {
        let m = model(Params::default(), d);
        let s_inf = m.profile().sigma_inf().unwrap();
        // Σ∞ = ρ g A/(P k) = ρ D/(4k) for the cylinder.
        assert!(rel(s_inf, m.density() * d / (4.0 * 0.14)) < 1e-14);
        for s in [
            Solver::Exact { rtol: 1e-12 },
            Solver::Dop853 {
                rtol: 1e-12,
                atol: 1e-14,
            },
        ] {
            let sol = m.stress(&[1e4], &s).unwrap();
            assert!(
                rel(sol.sigma[0], s_inf) < 1e-10,
                "D={d} {}: {} vs {s_inf}",
                s.name(),
                sol.sigma[0]
            );
            // And along a 1000-point curve up to 10⁴σ.
            let hs = grid(1e4, 1000);
            let sol = m.stress(&hs, &s).unwrap();
            sane(&m, &hs, &sol.sigma, "h=1e4");
            assert!(rel(*sol.sigma.last().unwrap(), s_inf) < 1e-10);
        }
    }
}

#[test]
fn narrow_and_huge_columns() {
    // D = 2.01σ: the anomaly exists and equals Eq. maxan.
    let m = model(Params::default(), 2.01);
    let s = m.summary(&Solver::default()).unwrap();
    assert!(!s.anomaly_suppressed && s.excess > 0.1);
    assert!(rel(s.excess, s.excess_analytic) < 1e-12);
    // D < 2σ: no wedge, F_c := 0; reported.
    let m = model(Params::default(), 1.5);
    let s = m.summary(&Solver::default()).unwrap();
    assert!(s.anomaly_suppressed);
    assert_eq!(s.excess, 0.0);
    assert_eq!(s.max_ratio, 1.0);
    let r = m.ratio(&grid(40.0, 100), &Solver::default()).unwrap();
    assert!(r.iter().all(|x| *x <= 1.0 + 1e-15 && x.is_finite()));
    // D = 10⁶σ: excess ~ 5e-7 must not cancel, for every solver.
    let m = model(Params::default(), 1e6);
    let want = m.excess_analytic();
    assert!(want > 1e-7 && want < 1e-6);
    for sv in solvers() {
        let s = m.summary(&sv).unwrap();
        assert!(
            rel(s.excess, want) < 1e-10,
            "{}: {} vs {want}",
            sv.name(),
            s.excess
        );
    }
}

#[test]
fn no_compressive_force_means_no_anomaly() {
    let m = model(
        Params {
            f_c: 0.0,
            ..Params::default()
        },
        8.0,
    );
    let hs = grid(40.0, 200);
    for s in solvers() {
        let sol = m.stress(&hs, &s).unwrap();
        sane(&m, &hs, &sol.sigma, "f_c=0");
        for (h, x) in hs.iter().zip(&sol.sigma) {
            assert!(*x <= m.density() * h * (1.0 + 1e-14));
        }
    }
    let s = m.summary(&Solver::default()).unwrap();
    assert_eq!(s.excess, 0.0);
    assert_eq!(s.h_d, None);
}
