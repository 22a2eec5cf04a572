//! Benchmark of the fitting toolkit: a global 5-parameter reverse-model fit (ξ, h_a, h*, F_c, k
//! shared) of 3 series × 60 readings, from the default start with the default settings of
//! `janssen fit` (4 Nelder–Mead starts, Levenberg–Marquardt to 1e-10). Goal: < 100 ms.
//! Also the cost of one model evaluation (all residuals) at two solver tolerances.

use criterion::{criterion_group, criterion_main, Criterion};
use janssen::continuum::{Geometry, ModelFile, Params};
use janssen::fit::fitter::{fit, FitConfig, StartValues};
use janssen::fit::models::LawKind;
use janssen::fit::problem::{Choices, FitProblem, Layout};
use janssen::fit::readings::Series;
use janssen::fit::solvers::SolverSettings;
use janssen::fit::synth::{generate, SynthSpec};

fn data() -> Vec<Series> {
    let m = ModelFile::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/models/paper-simulation.toml"
    ))
    .unwrap();
    let spec = SynthSpec {
        law: LawKind::Reverse,
        geometry: Geometry::Cylinder,
        diameters: vec![8.0, 16.0, 29.0],
        heights: (1..=60).map(|i| i as f64).collect(),
        noise: 0.02,
        noise_abs: 0.0,
        std_column: true,
        height_jitter: 0.0,
        realizations: 1,
        seed: 3,
        phi: 0.6,
        rtol: 1e-12,
    };
    generate(&spec, &|d| {
        let p = m.params_for(d)?;
        Ok(Params::NAMES.iter().map(|n| p.get(n).unwrap()).collect())
    })
    .unwrap()
}

fn config(series: &[Series]) -> FitConfig {
    FitConfig {
        choices: Choices::default(),
        starts: StartValues {
            per_series: vec![Params::default(); series.len()],
            z0: 10.0,
        },
        loss: Default::default(),
        weights: None,
        solver: SolverSettings::default(),
        rtol: 1e-10,
        bootstrap: 0,
        bootstrap_seed: 0,
        predict_diameters: vec![],
    }
}

fn bench(c: &mut Criterion) {
    let series = data();
    let cfg = config(&series);
    let r = fit(LawKind::Reverse, &series, &cfg).unwrap();
    eprintln!(
        "global 5-parameter fit: {} cost evaluations, {} NM + {} LM iterations, χ²/dof {:.3}, {:.1} ms",
        r.outcome.cost_evaluations,
        r.outcome.nm_iterations,
        r.outcome.lm_iterations,
        r.reduced_chi2,
        1e3 * r.outcome.seconds
    );
    c.bench_function("fit/reverse_global_5p_3x60", |b| {
        b.iter(|| fit(LawKind::Reverse, &series, &cfg).unwrap())
    });
    for rtol in [1e-10, 1e-6] {
        let law = LawKind::Reverse.build(rtol);
        let names: Vec<String> = series.iter().map(|s| s.name.clone()).collect();
        let lay = Layout::new(law.as_ref(), &names, &Choices::default(), &|n, _| {
            Ok(Params::default().get(n).unwrap())
        })
        .unwrap();
        let start = lay.start.clone();
        let prob = FitProblem::new(law.as_ref(), series.clone(), lay, Default::default(), rtol);
        c.bench_function(&format!("fit/residuals_3x60_rtol{rtol:e}"), |b| {
            b.iter(|| prob.residuals(&start).unwrap())
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(4));
    targets = bench
}
criterion_main!(benches);
