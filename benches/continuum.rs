//! What a 1000-point m_a/m curve costs with each solver path (D = 8σ, paper simulation set,
//! heights 0.04…40σ). The goal: `exact` under 1 ms per curve in release.

use criterion::{criterion_group, criterion_main, Criterion};
use janssen::continuum::{solve, Column, Geometry, Model, Params, Solver};
use std::hint::black_box;

fn curve(c: &mut Criterion) {
    let m = Model::new(
        Params::default(),
        Column::new(Geometry::Cylinder, 8.0).unwrap(),
    )
    .unwrap();
    let p = m.profile();
    let hs: Vec<f64> = (1..=1000).map(|i| 0.04 * i as f64).collect();
    let mut g = c.benchmark_group("continuum_1000_point_curve");
    for s in [
        Solver::Exact { rtol: 1e-12 },
        Solver::Dopri5 {
            rtol: 1e-10,
            atol: 1e-12,
        },
        Solver::Dop853 {
            rtol: 1e-10,
            atol: 1e-12,
        },
        Solver::Rk4 { steps: 2000 },
    ] {
        g.bench_function(s.to_string(), |b| {
            b.iter(|| solve(black_box(&p), black_box(&hs), &s).unwrap())
        });
    }
    g.finish();
    c.bench_function("summary_with_h_d_exact", |b| {
        b.iter(|| m.summary(black_box(&Solver::default())).unwrap())
    });
}

criterion_group!(benches, curve);
criterion_main!(benches);
