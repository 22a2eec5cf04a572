//! The equilibrium rules of a relaxation (`[protocol] equilibrium`), on cases whose answer is
//! known. A sphere resting on the floor and spinning about the vertical has no contact slip,
//! so this law (no twisting resistance) never damps its spin: it exerts no force and is in
//! mechanical equilibrium, which `force_balance` and `backbone_balance` say at once, while
//! `mean_ke` (the rule of runs made before 2026-12-18) can never be met. A sphere in free
//! fall is in equilibrium for no rule. A deposition whose relaxations all hit the step cap
//! still stops at its target height, and its summary counts the capped relaxations. Bad
//! values are input errors that name the key and the allowed values.

use crate::common::janssen;
use janssen::dem::dim::Three;
use janssen::dem::engine::EngineN;
use janssen::dem::protocols::relax::{backbone_imbalance, relax};
use janssen::dem::protocols::{Guard, RelaxParams};
use janssen::dem::scene::Equilibrium;
use janssen::dem::Scene;

fn sphere(z: f64, vz: f64, omega_z: f64) -> (EngineN<Three>, Guard<Three>) {
    let text = format!(
        "dimension = 3\n[container]\nkind = \"cylinder\"\ndiameter = 4.0\n[protocol]\nkind = \"relax\"\n[[particles]]\nx = 0.3\ny = -0.2\nz = {z:?}\nvz = {vz:?}\nomega_z = {omega_z:?}\n"
    );
    let scene = Scene::parse(&text, "t.toml", &[]).unwrap();
    (
        EngineN::<Three>::from_scene(&scene).unwrap(),
        Guard::from_scene(&scene),
    )
}

fn params(rule: Equilibrium, max_steps: u64) -> RelaxParams {
    RelaxParams {
        ke_per_disk: 1e-8,
        max_force: 0.0,
        check_every: 500,
        max_steps,
        rule,
        force_tol: 1e-3,
    }
}

#[test]
fn a_spinning_sphere_at_rest_on_the_floor_is_in_equilibrium() {
    // resting overlap m g / k_n = 5e-6σ: the sphere starts where it will stay
    let z = 0.5 - 1.0 / 2.0e5;
    for rule in [Equilibrium::ForceBalance, Equilibrium::BackboneBalance] {
        let (mut e, mut g) = sphere(z, 0.0, 5.0);
        let r = relax(&mut e, &mut g, &params(rule, 20_000)).unwrap();
        assert!(r.converged, "{rule}: {r:?}");
        assert!(r.steps <= 2_000, "{rule}: {} steps", r.steps);
        // the spin is still there: nothing damps it
        let w = e.omega[0][2];
        assert!((w - 5.0).abs() < 1e-6, "{rule}: ω_z = {w}");
    }
    let (mut e, mut g) = sphere(z, 0.0, 5.0);
    let r = relax(&mut e, &mut g, &params(Equilibrium::MeanKe, 20_000)).unwrap();
    assert!(!r.converged, "mean_ke met with a spinning sphere: {r:?}");
    assert!(r.ke_per_disk > 1.0, "rotational KE ½Iω² = 1.25: {r:?}");
}

#[test]
fn a_falling_sphere_is_never_in_equilibrium() {
    let (mut e, _) = sphere(3.0, 0.0, 0.0);
    e.setup();
    let (f, _) = e.max_imbalance();
    assert!((f - 1.0).abs() < 1e-12, "free fall: |F|/(m g) = {f}");
    assert_eq!(backbone_imbalance(&e), None, "a grain touching nothing");
    for rule in [
        Equilibrium::ForceBalance,
        Equilibrium::BackboneBalance,
        Equilibrium::TranslationalKe,
        Equilibrium::MeanKe,
    ] {
        let (mut e, mut g) = sphere(3.0, 0.0, 0.0);
        // 1000 steps = 0.1 τ: still falling (it lands after ≈ 2.1 τ)
        let r = relax(&mut e, &mut g, &params(rule, 1_000)).unwrap();
        assert!(!r.converged, "{rule} met in free fall");
    }
}

#[test]
fn a_capped_deposition_stops_at_its_target_height() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    // 2000 steps per insertion cannot settle a falling sphere: every relaxation is capped
    let o = janssen(&[
        "--quiet",
        "simulate",
        "models/scenes/deposit3d-small.toml",
        "--set",
        "container.diameter=1.8",
        "--set",
        "protocol.target_height=4",
        "--set",
        "protocol.max_steps=2000",
        "--set",
        "output.wall_contacts_at=[]",
        "--set",
        "output.contacts_at=[]",
        "--set",
        "output.snapshot=false",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let capped = s["capped"].as_u64().unwrap();
    let n = s["relaxations"].as_u64().unwrap();
    assert!(capped * 2 > n, "{capped} of {n} capped");
    let csv = std::fs::read_to_string(out.join("deposit.csv")).unwrap();
    let heights: Vec<f64> = csv
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with('n'))
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    let last = *heights.last().unwrap();
    assert!(last >= 4.0, "stopped below the target: {last}");
    assert!(
        heights[..heights.len() - 1].iter().all(|h| *h < 4.0),
        "went on past the first record at the target: {heights:?}"
    );
    assert_eq!(s["equilibrium"], "mean_ke");
}

#[test]
fn bad_equilibrium_settings_are_input_errors() {
    let cases: [(&str, &[&str]); 4] = [
        (
            "protocol.equilibrium=\"dance\"",
            &[
                "equilibrium",
                "force_balance",
                "backbone_balance",
                "mean_ke",
            ],
        ),
        ("protocol.chunk=0", &["protocol.chunk", ">= 1"]),
        ("protocol.force_tol=-1", &["protocol.force_tol", "> 0"]),
        (
            "effects.gravity=false",
            &["protocol.equilibrium", "gravity"],
        ),
    ];
    for (set, must) in cases {
        let mut args = vec![
            "simulate",
            "models/scenes/deposit3d-small.toml",
            "--set",
            "protocol.equilibrium=\"force_balance\"",
            "--set",
        ];
        args.push(set);
        args.extend(["--out", "/nonexistent/never-written"]);
        let o = janssen(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{set}: {err}");
        assert!(!err.contains("panicked"), "{err}");
        for m in must {
            assert!(err.contains(m), "{set}: '{m}' not in: {err}");
        }
    }
}
