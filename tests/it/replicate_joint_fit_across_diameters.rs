//! Joint replicate-aware fit across diameters (the paper's fit): shared ξ, h_a, h*, F_c and one
//! k per diameter, three synthetic seeds per diameter with correlated per-seed deviations. The
//! layout must give one k per column (`k[D=3]`, …), the shared parameters once, the degrees of
//! freedom N − K for shared parameters and G − 1 per column, and the 95% intervals must hold the
//! true values (one draw, fixed seed; every quantity of this draw is within its interval).

use janssen::continuum::Params;
use janssen::fit::replicates::{fit_replicates, report, ReplicateSettings};
use janssen::fit::twin::{synth_replicates, TwinSpec};
use janssen::fit::{fitter::FitConfig, fitter::StartValues, loss::Loss, models::LawKind};
use janssen::fit::{problem::Choices, solvers::SolverSettings};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[test]
fn joint_fit_shares_parameters_and_keeps_k_per_diameter() {
    let ks = [(3.0, 0.12), (4.0, 0.14), (6.0, 0.18)];
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut series = Vec::new();
    for (d, k) in ks {
        let spec = TwinSpec {
            diameter: d,
            seeds: 3,
            truth: Params {
                k,
                ..Params::default()
            },
            correlated: 0.015,
            white: 0.01,
            ..TwinSpec::default()
        };
        series.extend(synth_replicates(&spec, &mut rng).unwrap());
    }
    let p = Params::default();
    let cfg = FitConfig {
        choices: Choices {
            per_series: vec!["k".into()],
            ..Choices::default()
        },
        starts: StartValues {
            per_series: vec![p; series.len()],
            z0: p.h_star,
        },
        loss: Loss::default(),
        weights: Some(janssen::fit::problem::Weights::Absolute),
        solver: SolverSettings {
            starts: 4,
            ..SolverSettings::default()
        },
        rtol: 1e-8,
        bootstrap: 0,
        bootstrap_seed: 1,
        predict_diameters: vec![],
    };
    let rs = ReplicateSettings {
        bootstrap: 60,
        seed: 2,
        single_fits: false,
        ..ReplicateSettings::default()
    };
    let f = fit_replicates(LawKind::Reverse, &series, &cfg, &rs).unwrap();
    println!("{}", report(&f));
    assert_eq!(f.groups.len(), 3);
    assert!(f.groups.iter().all(|g| g.replicates.len() == 3));
    let labels: Vec<&str> = f.pooled.params.iter().map(|q| q.label.as_str()).collect();
    assert_eq!(
        labels,
        ["xi", "h_a", "h_star", "f_c", "k[D=3]", "k[D=4]", "k[D=6]"]
    );
    for name in ["h_a", "h_star", "f_c"] {
        let q = f.get(name, "D=4").unwrap();
        assert!(q.group.is_none());
        let b = q.between.unwrap();
        assert_eq!(b.dof, 6.0, "N − K = 9 − 3");
        let truth = p.get(name).unwrap();
        assert!(
            b.lo95 <= truth && truth <= b.hi95,
            "{name}: {truth} not in [{}, {}]",
            b.lo95,
            b.hi95
        );
    }
    for (d, _k) in ks {
        let g = format!("D={d}");
        let kq = f.get("k", &g).unwrap();
        assert_eq!(kq.group.as_deref(), Some(g.as_str()));
        assert_eq!(kq.between.unwrap().dof, 2.0);
        let ex = f.get("excess", &g).unwrap();
        let col =
            janssen::continuum::Column::new(janssen::continuum::Geometry::Cylinder, d).unwrap();
        let truth = janssen::continuum::Model::new(Params { k: _k, ..p }, col)
            .unwrap()
            .summary(&janssen::continuum::Solver::Exact { rtol: 1e-12 })
            .unwrap()
            .excess;
        let b = ex.between.unwrap();
        assert!(
            b.lo95 <= truth && truth <= b.hi95,
            "{g} excess {truth} not in [{}, {}]",
            b.lo95,
            b.hi95
        );
    }
}
