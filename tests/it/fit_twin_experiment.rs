//! Twin experiments: readings synthesized from known reverse-model parameters (3 diameters,
//! 3 realizations, 2% relative noise) are refitted from perturbed starts. Every shared
//! parameter must come back within 3 reported standard errors, and over 40 seeds the 1-σ
//! intervals must cover the truth in 55–80% of cases (68% if the errors are right).

use janssen::continuum::{Geometry, Params};
use janssen::fit::fitter::{fit, FitConfig, StartValues};
use janssen::fit::models::LawKind;
use janssen::fit::problem::Choices;
use janssen::fit::solvers::SolverSettings;
use janssen::fit::synth::{generate, SynthSpec};

const DIAMETERS: [f64; 3] = [8.2, 16.0, 29.0];
const SHARED: [&str; 4] = ["xi", "h_a", "h_star", "f_c"];

fn truth(d: f64) -> Params {
    Params {
        xi: 5.0,
        h_a: 9.0,
        h_star: 17.0,
        f_c: -1.4,
        k: 0.12 * (8.2 / d).sqrt(),
        phi: 0.6,
        a: 0.8,
        b: 0.9,
        anomaly_min_diameter: 2.0,
    }
}

fn values(p: &Params) -> Vec<f64> {
    Params::NAMES.iter().map(|n| p.get(n).unwrap()).collect()
}

/// Synthesize with `seed`, refit from a start perturbed by ±15–25%; returns (value, se, truth)
/// of each shared parameter.
fn twin(seed: u64) -> Vec<(String, f64, f64, f64)> {
    let spec = SynthSpec {
        law: LawKind::Reverse,
        geometry: Geometry::Cylinder,
        diameters: DIAMETERS.to_vec(),
        heights: (1..=60).map(|i| i as f64).collect(),
        noise: 0.02,
        noise_abs: 0.0,
        std_column: true,
        height_jitter: 0.0,
        realizations: 3,
        seed,
        phi: 0.6,
        rtol: 1e-8,
    };
    let series = generate(&spec, &|d| Ok(values(&truth(d)))).unwrap();
    let sign = |i: u64| if (seed >> i) & 1 == 0 { 1.0 } else { -1.0 };
    let per_series = DIAMETERS
        .iter()
        .map(|&d| {
            let mut p = truth(d);
            p.xi *= 1.0 + 0.2 * sign(0);
            p.h_a *= 1.0 + 0.15 * sign(1);
            p.h_star *= 1.0 + 0.15 * sign(2);
            p.f_c *= 1.0 + 0.25 * sign(3);
            p.k *= 1.0 + 0.2 * sign(4);
            p
        })
        .collect();
    let cfg = FitConfig {
        choices: Choices {
            per_series: vec!["k".into()],
            ..Choices::default()
        },
        starts: StartValues {
            per_series,
            z0: 10.0,
        },
        loss: Default::default(),
        weights: None,
        solver: SolverSettings {
            starts: 2,
            seed,
            ..SolverSettings::default()
        },
        rtol: 1e-8,
        bootstrap: 0,
        bootstrap_seed: 0,
        predict_diameters: vec![],
    };
    let r = fit(LawKind::Reverse, &series, &cfg).unwrap();
    assert!(r.outcome.converged, "seed {seed}: not converged");
    SHARED
        .iter()
        .map(|n| {
            let e = r.params.iter().find(|e| e.label == *n).unwrap();
            (n.to_string(), e.value, e.se, truth(8.2).get(n).unwrap())
        })
        .collect()
}

#[test]
fn shared_parameters_come_back_within_three_standard_errors() {
    for (name, v, se, t) in twin(7) {
        eprintln!("{name}: {v:.4} ± {se:.4} (truth {t})");
        assert!(se > 0.0 && se.is_finite(), "{name}: se {se}");
        assert!((v - t).abs() < 3.0 * se, "{name}: {v} ± {se}, truth {t}");
    }
}

#[test]
fn one_sigma_intervals_cover_the_truth_in_55_to_80_percent_over_40_seeds() {
    let mut hit = 0;
    let mut all = 0;
    for seed in 100..140 {
        for (_, v, se, t) in twin(seed) {
            all += 1;
            if (v - t).abs() <= se {
                hit += 1;
            }
        }
    }
    let frac = hit as f64 / all as f64;
    eprintln!("coverage: {hit}/{all} = {frac:.3}");
    assert!((0.55..=0.80).contains(&frac), "coverage {frac}");
}

/// The 2D DEM's geometry: a slot (P/A = 2/W), the paper's simulation set, all five shared.
#[test]
fn slot_twin_recovers_the_simulation_set() {
    let truth = Params::default();
    let spec = SynthSpec {
        law: LawKind::Reverse,
        geometry: Geometry::Slot,
        diameters: vec![6.0, 10.0, 20.0],
        heights: (1..=80).map(|i| 0.5 * i as f64).collect(),
        noise: 0.02,
        noise_abs: 0.0,
        std_column: true,
        height_jitter: 0.0,
        realizations: 3,
        seed: 31,
        phi: 0.6,
        rtol: 1e-8,
    };
    let series = generate(&spec, &|_| Ok(values(&truth))).unwrap();
    let start = Params {
        xi: 4.0,
        h_a: 7.0,
        h_star: 9.0,
        f_c: -0.5,
        k: 0.1,
        ..truth
    };
    let cfg = FitConfig {
        choices: Choices::default(),
        starts: StartValues {
            per_series: vec![start; 3],
            z0: 10.0,
        },
        loss: Default::default(),
        weights: None,
        solver: SolverSettings {
            starts: 2,
            ..SolverSettings::default()
        },
        rtol: 1e-8,
        bootstrap: 0,
        bootstrap_seed: 0,
        predict_diameters: vec![],
    };
    let r = fit(LawKind::Reverse, &series, &cfg).unwrap();
    for e in &r.params {
        let t = truth.get(&e.name).unwrap();
        eprintln!("{}: {:.4} ± {:.4} (truth {t})", e.label, e.value, e.se);
        assert!(
            (e.value - t).abs() < 3.0 * e.se,
            "{}: {} ± {}, truth {t}",
            e.label,
            e.value,
            e.se
        );
    }
}
