//! Robust losses resist outliers, and bootstrap spreads agree with the Jacobian errors.
//! Janssen readings (k = 0.1, D = 8, 2% noise) with 10% of them corrupted by +50%: ordinary
//! least squares is pulled far off k, the cauchy and soft_l1 losses (as in scipy's
//! least_squares) come back near the truth. On clean readings the pairs bootstrap's standard
//! deviation of k matches the covariance standard error within a factor 1.5.

use janssen::continuum::{Geometry, Params};
use janssen::fit::fitter::{fit, FitConfig, StartValues};
use janssen::fit::loss::{Loss, LossKind};
use janssen::fit::models::LawKind;
use janssen::fit::problem::Choices;
use janssen::fit::readings::Series;
use janssen::fit::solvers::SolverSettings;
use janssen::fit::synth::{generate, SynthSpec};

fn data(seed: u64) -> Vec<Series> {
    let spec = SynthSpec {
        law: LawKind::Janssen,
        geometry: Geometry::Cylinder,
        diameters: vec![8.0],
        heights: (1..=100).map(|i| 0.5 * i as f64).collect(),
        noise: 0.02,
        noise_abs: 0.0,
        std_column: true,
        height_jitter: 0.0,
        realizations: 1,
        seed,
        phi: 0.6,
        rtol: 1e-10,
    };
    generate(&spec, &|_| Ok(vec![0.1])).unwrap()
}

fn cfg(loss: Loss, bootstrap: usize) -> FitConfig {
    let p = Params {
        k: 0.3,
        ..Params::default()
    };
    FitConfig {
        choices: Choices::default(),
        starts: StartValues {
            per_series: vec![p],
            z0: 10.0,
        },
        loss,
        weights: None,
        solver: SolverSettings::default(),
        rtol: 1e-10,
        bootstrap,
        bootstrap_seed: 5,
        predict_diameters: vec![],
    }
}

#[test]
fn robust_losses_resist_outliers() {
    let mut s = data(21);
    for p in s[0].points.iter_mut().step_by(10) {
        p.apparent_mass *= 1.5;
    }
    let k = |kind| {
        let r = fit(LawKind::Janssen, &s, &cfg(Loss { kind, f_scale: 1.0 }, 0)).unwrap();
        r.params[0].value
    };
    let linear = k(LossKind::Linear);
    let cauchy = k(LossKind::Cauchy);
    let soft = k(LossKind::SoftL1);
    eprintln!("k: linear {linear:.4}, cauchy {cauchy:.4}, soft_l1 {soft:.4} (truth 0.1)");
    assert!(
        (linear - 0.1).abs() > 0.005,
        "outliers should bias plain least squares: {linear}"
    );
    assert!((cauchy - 0.1).abs() < 0.003, "cauchy {cauchy}");
    assert!(
        (soft - 0.1).abs() < 0.5 * (linear - 0.1).abs(),
        "soft_l1 {soft}"
    );
}

#[test]
fn bootstrap_spread_matches_standard_error() {
    let s = data(22);
    let r = fit(LawKind::Janssen, &s, &cfg(Loss::default(), 200)).unwrap();
    let e = &r.params[0];
    let b = e.bootstrap.unwrap();
    eprintln!(
        "k = {} ± {} (bootstrap std {}, 68% [{}, {}])",
        e.value, e.se, b.std, b.lo68, b.hi68
    );
    assert!(
        b.std > e.se / 1.5 && b.std < e.se * 1.5,
        "{} vs {}",
        b.std,
        e.se
    );
    assert!(b.lo68 < e.value && e.value < b.hi68);
    assert!(e.flags.is_empty(), "{:?}", e.flags);
}
