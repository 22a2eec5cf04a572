//! The global start: Nelder–Mead (argmin) from several seeded starts around the initial guess.
//!
//! Starts are the initial guess and `starts − 1` random points: each free parameter is the
//! start value times e^{N(0, 0.5²)} (or, for a start at 0, its typical scale times U(0, 1)),
//! projected onto the feasible set. The simplex around each start has edges of 20% of the
//! parameters' typical scales (Nelder & Mead 1965; argmin's `NelderMead`).

use crate::error::{Error, Result};
use crate::fit::problem::{from_argmin, FitProblem};
use argmin::core::{Executor, State};
use argmin::solver::neldermead::NelderMead;
use nalgebra::DVector;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal, Uniform};

/// Start points for the global stage.
pub fn start_points(problem: &FitProblem, starts: usize, seed: u64) -> Vec<Vec<f64>> {
    let lay = &problem.layout;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = Normal::<f64>::new(0.0, 0.5).expect("valid normal");
    let u = Uniform::<f64>::new(0.0, 1.0);
    let mut out = vec![lay.start.clone()];
    for _ in 1..starts.max(1) {
        let mut t: Vec<f64> = lay
            .start
            .iter()
            .zip(&lay.scale)
            .map(|(&v, &s)| {
                if v != 0.0 {
                    v * n.sample(&mut rng).exp()
                } else {
                    s * u.sample(&mut rng)
                }
            })
            .collect();
        lay.project(&mut t);
        out.push(t);
    }
    out
}

/// One Nelder–Mead run from `start`; returns the best point, its cost and the iterations.
pub fn nelder_mead(
    problem: &FitProblem,
    start: &[f64],
    max_iters: u64,
) -> Result<(Vec<f64>, f64, u64)> {
    let lay = &problem.layout;
    let p0 = DVector::from_vec(start.to_vec());
    let mut simplex = vec![p0.clone()];
    for i in 0..start.len() {
        let mut v = p0.clone();
        let step = 0.2 * lay.scale[i];
        // Step into the feasible side of a bound.
        v[i] = if v[i] + step <= lay.hi[i] {
            v[i] + step
        } else {
            v[i] - step
        };
        simplex.push(v);
    }
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(1e-10)
        .map_err(from_argmin)?;
    let res = Executor::new(problem, solver)
        .configure(|s| s.max_iters(max_iters))
        .run()
        .map_err(from_argmin)?;
    let st = res.state();
    let best = st
        .get_best_param()
        .ok_or_else(|| Error::runtime("Nelder–Mead returned no point"))?;
    let mut t = best.as_slice().to_vec();
    lay.project(&mut t);
    Ok((t, st.get_best_cost(), st.get_iter()))
}
