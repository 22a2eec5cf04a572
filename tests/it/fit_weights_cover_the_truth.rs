//! Which weighting gives honest error bars on lab readings? Twin experiments with realistic
//! scale noise: three cylinders (D = 49.1, 95, 172 mm, the paper's grain σ = 5.94 mm,
//! M = 112.6 mg), the paper's experimental parameters with k per D, h = 1…60σ, two
//! realizations, and a scale whose noise grows with the load (1.5 % of the reading) plus a
//! resolution of 0.05 g — written in mm and g *without* a std column, read back through the lab
//! path, and refitted from perturbed starts with each weighting.
//!
//! Over 30 seeds, with `relative` weights (the default without a std column) the 1-σ intervals
//! of the four shared parameters (ξ, h_a, h*, F_c) cover the truth in 55–80 % of cases (68 %
//! if the errors are right) and for every parameter the rms of (value − truth)/se is within
//! 0.65–1.4 (1 if the stated errors match the scatter). With `absolute` weights the heaviest
//! column dominates: the estimates are at least twice as far from the truth, and the stated
//! errors do not match the scatter (for some parameter the rms of the z-scores is below 0.7:
//! the error bars are too wide there). With the std column written, the `column` default
//! covers at the stated rate too.

use janssen::continuum::{Geometry, Params};
use janssen::fit::fitter::{fit, FitConfig, StartValues};
use janssen::fit::models::LawKind;
use janssen::fit::problem::{Choices, Weights};
use janssen::fit::readings::{self, ReadOptions, Series};
use janssen::fit::solvers::SolverSettings;
use janssen::fit::synth::{generate, to_csv_lab, SynthSpec};
use janssen::units::Grain;

const D_MM: [f64; 3] = [49.1, 95.0, 172.0];
const SHARED: [&str; 4] = ["xi", "h_a", "h_star", "f_c"];

fn truth(d: f64) -> Params {
    Params {
        xi: 5.0,
        h_a: 9.0,
        h_star: 17.0,
        f_c: -1.4,
        k: 0.12 * (8.27 / d).sqrt(),
        ..Params::default()
    }
}

fn values(p: &Params) -> Vec<f64> {
    Params::NAMES.iter().map(|n| p.get(n).unwrap()).collect()
}

/// Lab readings (mm, g) of one seed, read back through the readings parser.
fn lab_readings(seed: u64, std_column: bool) -> Vec<Series> {
    let g = Grain::PAPER;
    let spec = SynthSpec {
        law: LawKind::Reverse,
        geometry: Geometry::Cylinder,
        diameters: D_MM.iter().map(|d| g.mm_to_sigma(*d)).collect(),
        heights: (1..=60).map(|i| i as f64).collect(),
        noise: 0.015,
        noise_abs: g.g_to_m(0.05),
        std_column,
        height_jitter: 0.0,
        realizations: 2,
        seed,
        phi: 0.6,
        rtol: 1e-8,
    };
    let series = generate(&spec, &|d| Ok(values(&truth(d)))).unwrap();
    let text = to_csv_lab(&series, &["synthetic lab readings (test)".into()], g);
    let opts = ReadOptions {
        grain: Some(g),
        ..ReadOptions::default()
    };
    let r = readings::parse(&text, "lab.csv", &opts, None).unwrap();
    assert_eq!(r.has_std(), std_column);
    assert_eq!(r.grain(), Some(g));
    r.series
}

/// Refit with `weights` from a start perturbed by ±15–25 %; (value, se, truth) per shared
/// parameter.
fn twin(seed: u64, weights: Option<Weights>, std_column: bool) -> Vec<(f64, f64, f64)> {
    let series = lab_readings(seed, std_column);
    let sign = |i: u64| if (seed >> i) & 1 == 0 { 1.0 } else { -1.0 };
    let per_series = series
        .iter()
        .map(|s| {
            let mut p = truth(s.column.size);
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
        weights,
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
    if let Some(w) = weights {
        assert_eq!(r.weights, w);
    }
    SHARED
        .iter()
        .map(|n| {
            let e = r.params.iter().find(|e| e.label == *n).unwrap();
            (e.value, e.se, truth(8.27).get(n).unwrap())
        })
        .collect()
}

/// Per weighting: pooled coverage of the 1-σ intervals, rms z-score per parameter, and the
/// mean |value − truth|/|truth|.
struct Stats {
    coverage: f64,
    rms_z: Vec<f64>,
    mean_error: f64,
}

fn stats(weights: Option<Weights>, std_column: bool, seeds: std::ops::Range<u64>) -> Stats {
    let mut z = vec![vec![]; SHARED.len()];
    let mut err = vec![];
    for seed in seeds {
        for (i, (v, se, t)) in twin(seed, weights, std_column).into_iter().enumerate() {
            z[i].push((v - t) / se);
            err.push(((v - t) / t).abs());
        }
    }
    let all: Vec<f64> = z.iter().flatten().copied().collect();
    Stats {
        coverage: all.iter().filter(|x| x.abs() <= 1.0).count() as f64 / all.len() as f64,
        rms_z: z
            .iter()
            .map(|v| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt())
            .collect(),
        mean_error: err.iter().sum::<f64>() / err.len() as f64,
    }
}

fn show(name: &str, s: &Stats) {
    let z: Vec<String> = SHARED
        .iter()
        .zip(&s.rms_z)
        .map(|(n, z)| format!("{n} {z:.2}"))
        .collect();
    eprintln!(
        "{name}: coverage {:.3}, rms z-score [{}], mean |error|/truth {:.4}",
        s.coverage,
        z.join(", "),
        s.mean_error
    );
}

#[test]
fn relative_weights_give_honest_errors_absolute_weights_do_not() {
    let rel = stats(None, false, 200..230);
    let abs = stats(Some(Weights::Absolute), false, 200..230);
    show("no std column, relative (default)", &rel);
    show("no std column, absolute", &abs);
    assert!(
        (0.55..=0.80).contains(&rel.coverage),
        "relative coverage {}",
        rel.coverage
    );
    for (n, z) in SHARED.iter().zip(&rel.rms_z) {
        assert!((0.65..=1.4).contains(z), "relative: rms z of {n} = {z}");
    }
    assert!(
        abs.mean_error > 2.0 * rel.mean_error,
        "absolute {} vs relative {}",
        abs.mean_error,
        rel.mean_error
    );
    let worst = abs.rms_z.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(worst < 0.7, "absolute: smallest rms z {worst}");
}

#[test]
fn with_a_std_column_the_default_is_column_and_covers_the_truth() {
    let col = stats(None, true, 300..330);
    show("std column, column (default)", &col);
    assert!(
        (0.55..=0.80).contains(&col.coverage),
        "column coverage {}",
        col.coverage
    );
    for (n, z) in SHARED.iter().zip(&col.rms_z) {
        assert!((0.65..=1.4).contains(z), "column: rms z of {n} = {z}");
    }
}
