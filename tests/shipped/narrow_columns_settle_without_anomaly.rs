//! Issue 18 item 5 (paper Fig. S5) on the shipped data: in columns narrower than 2σ
//! (`data/dem3d/sweep-narrow-cap2e7`, D = 1.5σ, 1.8σ, 2σ, 10 seeds each to 20σ), every
//! relaxation settled under the default rule before the 2·10⁷-step cap, and m_a/m stays below 1
//! in every 2σ bin by more than two standard errors over seeds. A deposition whose rule or step
//! cap let capped records through, or an engine that made narrow columns overshoot, would fail
//! once the runs were regenerated; so would a docs table that no longer matched the runs.

use crate::data;
use janssen::fit::ensemble::{self, Bins};

#[test]
fn every_relaxation_settled_before_the_cap() {
    for d in ["D1.5", "D1.8", "D2"] {
        for seed in 1..=10 {
            let f = data(&format!("sweep-narrow-cap2e7/{d}/seed{seed}/summary.json"));
            let s: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(&f).unwrap()).unwrap();
            assert_eq!(s["capped"], 0, "{}", f.display());
            assert!(s["relaxations"].as_u64().unwrap() >= 20, "{}", f.display());
            let scene = std::fs::read_to_string(f.with_file_name("scene.toml")).unwrap();
            assert!(scene.contains("max_steps = 20000000"), "{}", f.display());
        }
    }
}

#[test]
fn no_bin_reaches_the_added_mass() {
    let ens = ensemble::load_dir(&data("sweep-narrow-cap2e7")).unwrap();
    let ds: Vec<f64> = ens.iter().map(|e| e.diameter).collect();
    assert_eq!(ds, [1.5, 1.8, 2.0]);
    let bins = Bins {
        start: 2.0,
        width: 2.0,
        stop: 20.0,
        min_records: 2,
    };
    for e in &ens {
        assert_eq!(e.replicates.len(), 10, "D = {}", e.diameter);
        let c = ensemble::binned_curve(e, &bins);
        for b in &c.stats {
            assert!(
                b.in_every_seed,
                "D = {}: bin [{}, {})",
                e.diameter, b.lo, b.hi
            );
            let se = b.se.unwrap();
            // the seed scatter of 10 settled narrow columns is a few 0.01 at most
            assert!(
                se < 0.02,
                "D = {}: bin [{}, {}) se {se}",
                e.diameter,
                b.lo,
                b.hi
            );
            assert!(
                b.mean + 2.0 * se < 1.0,
                "D = {}: bin [{}, {}): {} ± {se}",
                e.diameter,
                b.lo,
                b.hi,
                b.mean
            );
        }
    }
}
