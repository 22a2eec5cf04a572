//! Noise-free readings pin the optimizer down: from starts a factor ~1.5 away, the global
//! stage plus Levenberg–Marquardt return the generating parameters of the reverse model
//! (5 shared parameters, 3 diameters) to 1e-5 relative, and those of janssen-offset to 1e-8.

use janssen::continuum::{Geometry, Params};
use janssen::fit::fitter::{fit, FitConfig, StartValues};
use janssen::fit::models::LawKind;
use janssen::fit::problem::Choices;
use janssen::fit::solvers::SolverSettings;
use janssen::fit::synth::{generate, SynthSpec};

fn spec(law: LawKind) -> SynthSpec {
    SynthSpec {
        law,
        geometry: Geometry::Cylinder,
        diameters: vec![8.0, 16.0, 29.0],
        heights: (1..=60).map(|i| i as f64).collect(),
        noise: 0.0,
        noise_abs: 0.0,
        std_column: true,
        height_jitter: 0.0,
        realizations: 1,
        seed: 1,
        phi: 0.6,
        rtol: 1e-12,
    }
}

fn config(start: Params, z0: f64) -> FitConfig {
    FitConfig {
        choices: Choices::default(),
        starts: StartValues {
            per_series: vec![start; 3],
            z0,
        },
        loss: Default::default(),
        weights: None,
        solver: SolverSettings {
            tol: 1e-14,
            ..SolverSettings::default()
        },
        rtol: 1e-12,
        bootstrap: 0,
        bootstrap_seed: 0,
        predict_diameters: vec![],
    }
}

#[test]
fn reverse_parameters_come_back_exactly() {
    let truth = Params::default();
    let series = generate(&spec(LawKind::Reverse), &|_| {
        Ok(Params::NAMES
            .iter()
            .map(|n| truth.get(n).unwrap())
            .collect())
    })
    .unwrap();
    let start = Params {
        xi: 8.0,
        h_a: 4.0,
        h_star: 14.0,
        f_c: -0.6,
        k: 0.09,
        ..truth
    };
    let r = fit(LawKind::Reverse, &series, &config(start, 0.0)).unwrap();
    assert!(r.outcome.chi2 < 1e-12, "χ² = {}", r.outcome.chi2);
    for e in &r.params {
        let t = truth.get(&e.name).unwrap();
        assert!(
            (e.value - t).abs() < 1e-5 * t.abs(),
            "{}: {} vs {t}",
            e.label,
            e.value
        );
    }
}

#[test]
fn janssen_offset_parameters_come_back_exactly() {
    let series = generate(&spec(LawKind::JanssenOffset), &|_| Ok(vec![0.1, 12.0])).unwrap();
    let start = Params {
        k: 0.2,
        ..Params::default()
    };
    let r = fit(LawKind::JanssenOffset, &series, &config(start, 6.0)).unwrap();
    let k = r.params[0].value;
    let z0 = r.params[1].value;
    assert!(
        (k - 0.1).abs() < 1e-9 && (z0 - 12.0).abs() < 1e-7,
        "k {k}, z0 {z0}"
    );
}
