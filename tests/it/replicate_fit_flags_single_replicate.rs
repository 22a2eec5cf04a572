//! A column with a single replicate: there is nothing to resample, so the between-seed error is
//! unknown. The replicate-aware fit must say so ("between-seed scatter unknown (1 replicate)"),
//! give no interval, and the report must not show a confident table; with two columns, only the
//! one with a single seed is flagged, and a parameter shared by both has no between-seed error.

use janssen::fit::replicates::{fit_replicates, report, ReplicateSettings, SINGLE_REPLICATE};
use janssen::fit::twin::{synth_replicates, TwinSpec};
use janssen::fit::{fitter::FitConfig, fitter::StartValues, loss::Loss, models::LawKind};
use janssen::fit::{problem::Choices, solvers::SolverSettings};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn cfg(n: usize, per_series: &[&str]) -> FitConfig {
    let p = janssen::continuum::Params::default();
    FitConfig {
        choices: Choices {
            per_series: per_series.iter().map(|s| s.to_string()).collect(),
            ..Choices::default()
        },
        starts: StartValues {
            per_series: vec![p; n],
            z0: p.h_star,
        },
        loss: Loss::default(),
        weights: Some(janssen::fit::problem::Weights::Absolute),
        solver: SolverSettings {
            starts: 2,
            ..SolverSettings::default()
        },
        rtol: 1e-8,
        bootstrap: 0,
        bootstrap_seed: 1,
        predict_diameters: vec![],
    }
}

#[test]
fn single_replicate_reports_unknown_between_seed_error() {
    let spec = TwinSpec {
        seeds: 2,
        ..TwinSpec::default()
    };
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let s = synth_replicates(&spec, &mut rng).unwrap();
    let rs = ReplicateSettings {
        bootstrap: 30,
        ..ReplicateSettings::default()
    };
    let f = fit_replicates(LawKind::Reverse, &s[..1], &cfg(1, &[]), &rs).unwrap();
    assert_eq!(f.groups[0].replicates.len(), 1);
    assert!(f.quantities.iter().all(|q| q.between.is_none()));
    assert!(f
        .quantities
        .iter()
        .all(|q| q.flags.first().map(String::as_str) == Some(SINGLE_REPLICATE)));
    assert!(f.scatter.is_empty());
    let text = report(&f);
    println!("{text}");
    assert!(text.contains("1 replicate (seed1)"), "{text}");
    assert!(text.contains("WARNING"));
    assert!(text.contains(SINGLE_REPLICATE));
    // No interval anywhere in the table.
    assert!(!text.contains('['), "{text}");

    // Two columns: D = 4σ with two seeds, D = 6σ with one. k per column.
    let spec6 = TwinSpec {
        diameter: 6.0,
        seeds: 1,
        ..TwinSpec::default()
    };
    let mut all = s.clone();
    all.extend(synth_replicates(&spec6, &mut rng).unwrap());
    let f = fit_replicates(LawKind::Reverse, &all, &cfg(3, &["k"]), &rs).unwrap();
    assert_eq!(f.groups.len(), 2);
    let k4 = f.get("k", "D=4").unwrap();
    let k6 = f.get("k", "D=6").unwrap();
    assert_eq!(k4.replicates, 2);
    assert!(k4.between.is_some());
    assert!(k6.between.is_none() && k6.flags[0] == SINGLE_REPLICATE);
    let ha = f.get("h_a", "D=4").unwrap();
    assert!(ha.group.is_none(), "h_a is shared");
    assert!(
        ha.between.is_none(),
        "a shared parameter needs every column replicated"
    );
    assert!(f.get("excess", "D=4").unwrap().between.is_some());
    assert!(f.get("excess", "D=6").unwrap().between.is_none());
}

#[test]
fn cluster_bootstrap_is_the_same_on_any_thread_count() {
    let spec = TwinSpec {
        seeds: 4,
        ..TwinSpec::default()
    };
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let s = synth_replicates(&spec, &mut rng).unwrap();
    let fit = |threads| {
        let rs = ReplicateSettings {
            bootstrap: 24,
            single_fits: false,
            threads,
            ..ReplicateSettings::default()
        };
        fit_replicates(LawKind::Reverse, &s, &cfg(4, &[]), &rs).unwrap()
    };
    let (one, three) = (fit(1), fit(3));
    let between = |f: &janssen::fit::replicates::ReplicateFit| {
        f.quantities
            .iter()
            .map(|q| {
                let b = q.between.as_ref().expect("4 seeds: a between-seed error");
                (q.name.clone(), q.value.to_bits(), b.se.to_bits(), b.boot_n)
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(between(&one), between(&three));
    assert!(
        between(&one).iter().all(|q| q.3 >= 20),
        "most refits succeed"
    );
}
