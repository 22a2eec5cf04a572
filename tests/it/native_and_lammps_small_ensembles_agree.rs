//! The native 3D engine and `lmp` run the same small deposition ensemble and give the same
//! binned m_a/m curve within the seed scatter.
//!
//! The shipped comparison (`shipped::native_and_lammps_d4_ensembles_agree`) re-reads runs made
//! once, so an engine that drifted since would pass it until the data were regenerated. This
//! test runs both codes now: six seeds of sequential deposition of 30 grains into a narrow
//! cylinder (D = 2σ, μ = 0.2 grain–grain and grain–wall, the paper's contact law and insertion
//! rule: [`SCENE`]). The column is narrow so that it is cheap (about 5 s of CPU per seed and
//! code) and the walls carry much of the weight (m_a/m ≈ 0.75 at h ≈ 10σ). `lmp` inserts at the
//! engine's positions (the deck lists them) and applies the engine's equilibrium rule
//! (`mean_ke`: KE per grain < 1e-6, checked every 1000 steps, at most 4·10⁴ steps per grain);
//! only settled records count, as in the shipped ensembles (about 40% settle: spheres without
//! rolling resistance keep spinning). Chaos decorrelates a seed's two trajectories after a
//! few insertions, so each code's curve is an independent ensemble mean, and the two must
//! agree in every 2σ bin of pile height within 3 combined standard errors.
//!
//! The test can fail: the combined standard errors must stay small (< 0.06 above 3σ, where
//! every seed has records; measured 0.02–0.04), so an engine whose m_a/m drifted by ~0.1
//! (e.g. wall friction off: the floor carries everything, m_a/m → 1 against ≈ 0.75) fails.

use crate::common::{janssen_sets, lmp_or_skip};
use janssen::fit::ensemble::{self, Bins, Ensemble, Replicate};
use std::path::Path;

/// The column (everything else is the scene defaults: k_n = 2·10⁵, γ_n = 50, dt = 10⁻⁴).
const SCENE: &str = "name = \"deposit3d-check\"\ndimension = 3\nseed = 1\n\n\
[container]\nkind = \"cylinder\"\ndiameter = 2.0\n\n[material]\nmu = 0.2\n\n\
[protocol]\nkind = \"deposit\"\nn_insert = 30\ntarget_height = 0.0\ndrop_height = 0.0\n\
equilibrium = \"mean_ke\"\nke_per_disk = 1e-6\nmax_force = 0.0\ncheck_every = 1000\n\
max_steps = 40000\n\n\
[output]\ncontacts = false\nsnapshot = false\n";

const SEEDS: [u64; 6] = [1, 2, 3, 4, 5, 6];
/// Agreement threshold in combined standard errors.
const Z_MAX: f64 = 3.0;

/// Runs `janssen ARGS --set seed=S`, panicking with its stderr on failure.
fn run(args: &[&str], seed: u64) {
    let o = janssen_sets(args, &[&format!("seed={seed}")]);
    assert!(
        o.status.success(),
        "janssen {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// The native ensemble of `SEEDS` (one `janssen simulate` per seed) under `dir`.
fn native_ensemble(scene: &Path, dir: &Path) -> Ensemble {
    let replicates = std::thread::scope(|s| {
        let handles: Vec<_> = SEEDS
            .iter()
            .map(|&seed| {
                s.spawn(move || {
                    let out = dir.join(format!("seed{seed}"));
                    let (sc, o) = (scene.to_str().unwrap(), out.to_str().unwrap());
                    run(
                        &["--quiet", "simulate", sc, "--threads", "1", "--out", o],
                        seed,
                    );
                    let r = out.join("readings.csv");
                    ensemble::read_replicate(&r, &format!("seed{seed}"), Some(seed)).unwrap()
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap())
            .collect::<Vec<Replicate>>()
    });
    ensemble_of(replicates)
}

/// The `lmp` ensemble of `SEEDS`: the scene's deck per seed, run, settled records ingested.
fn lmp_ensemble(scene: &Path, dir: &Path) -> Ensemble {
    let replicates = std::thread::scope(|s| {
        let handles: Vec<_> = SEEDS
            .iter()
            .map(|&seed| {
                s.spawn(move || {
                    let deck = dir.join(format!("seed{seed}"));
                    let (sc, d) = (scene.to_str().unwrap(), deck.to_str().unwrap());
                    run(
                        &["--quiet", "lammps", "deck", "--scene", sc, "--out", d],
                        seed,
                    );
                    janssen::lammps::lmp::run_lmp_deck(&deck, "in.deposit").unwrap();
                    let (log, r) = (deck.join("log.lammps"), deck.join("readings.csv"));
                    let series = format!("lammps_seed{seed}");
                    let o = crate::common::janssen(&[
                        "--quiet",
                        "lammps",
                        "ingest",
                        log.to_str().unwrap(),
                        "--settled-only",
                        "--series",
                        &series,
                        "--out",
                        r.to_str().unwrap(),
                    ]);
                    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
                    ensemble::read_replicate(&r, &format!("seed{seed}"), Some(seed)).unwrap()
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap())
            .collect::<Vec<Replicate>>()
    });
    ensemble_of(replicates)
}

/// One ensemble of a 2σ cylinder from its seeds.
fn ensemble_of(replicates: Vec<Replicate>) -> Ensemble {
    Ensemble {
        geometry: replicates[0].series.column.geometry,
        diameter: 2.0,
        replicates,
    }
}

#[test]
fn native_and_lammps_agree_bin_by_bin() {
    if !lmp_or_skip("native_and_lammps_small_ensembles_agree") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("scene.toml");
    std::fs::write(&scene, SCENE).unwrap();
    let native = native_ensemble(&scene, &dir.path().join("native"));
    let lmp = lmp_ensemble(&scene, &dir.path().join("lmp"));
    let bins = Bins {
        start: 1.0,
        width: 2.0,
        stop: 11.0,
        min_records: 1,
    };
    let (cn, cl) = (
        ensemble::binned_curve(&native, &bins),
        ensemble::binned_curve(&lmp, &bins),
    );
    let rows = ensemble::compare_curves(&cn, &cl, Z_MAX).unwrap();
    print!(
        "{}",
        ensemble::comparison_table(&rows, "native", "LAMMPS", Z_MAX)
    );
    assert_eq!(
        rows.len(),
        bins.len(),
        "every bin has ≥ 2 seeds on both sides"
    );
    for r in &rows {
        let bound = if r.lo >= 3.0 { 0.06 } else { 0.12 };
        assert!(
            r.se < bound,
            "bin [{}, {})σ: combined s.e. {:.4} ≥ {bound}: the test would not see a drift",
            r.lo,
            r.hi,
            r.se
        );
        assert!(
            r.agree,
            "bin [{}, {})σ: native {:.4} ± {:.4}, LAMMPS {:.4} ± {:.4}, |z| = {:.2} > {Z_MAX}",
            r.lo, r.hi, r.mean_a, r.se_a, r.mean_b, r.se_b, r.z
        );
    }
}
