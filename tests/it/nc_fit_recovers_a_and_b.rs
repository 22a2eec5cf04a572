//! The n_c(D) fit (paper SM Eq. S-ncd, σ n_c = a π D/(1 + b/D)): on noisy synthetic wall-contact
//! densities at D = 3, 4, 5, 6, 8σ (a = 0.8, b = 0.9, 2% errors), the fitted a and b scatter
//! about the truth with the standard errors the fit states: over 400 data sets the pulls
//! (estimate − truth)/s.e. have s.d. ≈ 1 and 68% of them lie within ±1.

use janssen::continuum::Geometry;
use janssen::fit::nc::{fit_nc, NcPoint};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

#[test]
fn nc_fit_errors_match_the_scatter() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (a, b) = (0.8, 0.9);
    let mut pulls_a = Vec::new();
    let mut pulls_b = Vec::new();
    for _ in 0..400 {
        let pts: Vec<NcPoint> = [3.0, 4.0, 5.0, 6.0, 8.0]
            .iter()
            .map(|&d| {
                let n = a * std::f64::consts::PI * d / (1.0 + b / d);
                let se = 0.02 * n;
                let z: f64 = StandardNormal.sample(&mut rng);
                NcPoint {
                    diameter: d,
                    n_c: n + se * z,
                    se,
                }
            })
            .collect();
        let f = fit_nc(Geometry::Cylinder, &pts).unwrap();
        pulls_a.push((f.a - a) / f.a_se);
        pulls_b.push((f.b - b) / f.b_se);
    }
    for (name, p) in [("a", &pulls_a), ("b", &pulls_b)] {
        let sd = janssen::fit::stats::sd(p).unwrap();
        let within = p.iter().filter(|x| x.abs() <= 1.0).count() as f64 / p.len() as f64;
        println!("{name}: pull s.d. {sd:.3}, within ±1: {within:.3}");
        assert!((0.85..1.15).contains(&sd), "{name}: pull s.d. {sd}");
        assert!((0.61..0.75).contains(&within), "{name}: {within}");
    }
}
