//! Each solver path converges to the reference as its knob is tightened, at the rate its order
//! promises: RK4's error falls ~16× per step doubling; dopri5/dop853 errors follow rtol; the exact
//! path is at round-off. A wrong stage coefficient or a kink handled badly would break these.

use janssen::continuum::{accuracy, Column, Geometry, Model, Params, Solver};

fn max_err(m: &Model, hs: &[f64], r: &[f64], s: &Solver) -> f64 {
    m.ratio(hs, s)
        .unwrap()
        .iter()
        .zip(r)
        .map(|(a, b)| ((a - b) / b).abs())
        .fold(0.0, f64::max)
}

#[test]
fn errors_fall_at_the_promised_rates() {
    let m = Model::new(
        Params::default(),
        Column::new(Geometry::Cylinder, 8.0).unwrap(),
    )
    .unwrap();
    // A coarse grid so that RK4's step is set by `steps` (h_max/steps = 0.5σ and 0.25σ divide
    // the 1σ output spacing), not by the output points.
    let hs: Vec<f64> = (1..=40).map(|i| i as f64).collect();
    let r = accuracy::reference(&m, &hs).unwrap();
    // The reference agrees with an independent path (dop853, tight) to ~1e-13.
    let e853 = max_err(
        &m,
        &hs,
        &r,
        &Solver::Dop853 {
            rtol: 1e-14,
            atol: 1e-16,
        },
    );
    assert!(e853 < 1e-12, "dop853 vs reference {e853:e}");
    let e1 = max_err(&m, &hs, &r, &Solver::Rk4 { steps: 80 });
    let e2 = max_err(&m, &hs, &r, &Solver::Rk4 { steps: 160 });
    let ratio = e1 / e2;
    assert!(
        (10.0..24.0).contains(&ratio),
        "RK4 error ratio {ratio} ({e1:e} → {e2:e})"
    );
    for s in [
        |t: f64| Solver::Dopri5 {
            rtol: t,
            atol: t * 1e-2,
        },
        |t: f64| Solver::Dop853 {
            rtol: t,
            atol: t * 1e-2,
        },
    ] {
        let loose = max_err(&m, &hs, &r, &s(1e-5));
        let tight = max_err(&m, &hs, &r, &s(1e-10));
        assert!(
            loose < 1e-3 && tight < 1e-8 && tight < loose / 100.0,
            "{loose:e} {tight:e}"
        );
    }
    let ex = max_err(&m, &hs, &r, &Solver::Exact { rtol: 1e-12 });
    assert!(ex < 1e-14, "exact {ex:e}");
    // The report has every solver and setting, each with work > 0.
    let entries = accuracy::report(&m, &hs, &accuracy::default_settings(), 0.0).unwrap();
    assert_eq!(entries.len(), accuracy::default_settings().len());
    assert!(entries
        .iter()
        .all(|e| e.evaluations > 0 && e.seconds_per_curve > 0.0));
}
