//! Twin experiment for the replicate-aware fit (issue 10, item 4): synthetic ensembles of six
//! seeds from the paper's simulation parameters at D = 4σ, each seed with its own deviation
//! correlated along the column (Ornstein–Uhlenbeck, s.d. 0.03 over 3σ) plus 2% white noise —
//! the seed-to-seed scatter of the binned maximum is then ≈ 0.03, as issue 10 reports. The
//! cluster-bootstrap t-intervals must cover the true h_a, h*, h_d and max − 1 at their stated
//! rates; the pooled fit's own standard error (readings treated as independent) must not.
//! 100 ensembles: the binomial s.e. of a 95% coverage is 0.022, of a 68% coverage 0.047, so
//! the windows below are about ±3 binomial s.e.

use janssen::fit::twin::{report, run_twin, TwinSpec};

#[test]
fn cluster_bootstrap_intervals_cover_the_truth_at_the_stated_rate() {
    let spec = TwinSpec {
        trials: 100,
        bootstrap: 40,
        seed: 7,
        ..TwinSpec::default()
    };
    let r = run_twin(&spec).unwrap();
    println!("{}", report(&r));
    assert_eq!(r.failed, 0);
    assert!(
        (0.02..0.04).contains(&r.binned_max_seed_sd),
        "seed-to-seed scatter of the binned maximum {}",
        r.binned_max_seed_sd
    );
    let names: Vec<&str> = r.rows.iter().map(|x| x.name.as_str()).collect();
    assert_eq!(names, ["h_a", "h_star", "excess", "h_d"]);
    for row in &r.rows {
        assert_eq!(row.trials, 100, "{}", row.name);
        assert!(
            (0.88..=1.0).contains(&row.cover95),
            "{}: 95% coverage {}",
            row.name,
            row.cover95
        );
        assert!(
            (0.54..=0.82).contains(&row.cover68),
            "{}: 68% coverage {}",
            row.name,
            row.cover68
        );
        // The stated error matches the actual scatter of the estimates (within 30%).
        let q = row.mean_between_se / row.sd_estimate;
        assert!((0.7..1.3).contains(&q), "{}: se/sd = {q}", row.name);
    }
    // Ignoring the between-seed scatter is overconfident.
    let naive: f64 = r.rows.iter().map(|x| x.naive95).sum::<f64>() / r.rows.len() as f64;
    assert!(naive < 0.8, "naive 95% coverage {naive}");
}
