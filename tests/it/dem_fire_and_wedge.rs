//! FIRE minimisation of a frictionless pile reaches static equilibrium: with no friction the
//! floor carries exactly the weight, to 1e-9. The wedge test (add one disk on top of a
//! FIRE-relaxed frictionless packing) moves the disks by amounts of order (added weight)/k_n — some of them up, the wedge — and the
//! displacement field is written by `janssen simulate` as `displacement.csv`.

use janssen::dem::protocols::{add_one, fire, Guard, RelaxParams};
use janssen::dem::scene::Equilibrium;
use janssen::dem::walls::BOTTOM;
use janssen::dem::{Engine, Scene};

#[test]
fn fire_relaxes_a_frictionless_pile_exactly() {
    let s = Scene::load("models/scenes/wedge.toml", &[]).unwrap();
    let mut e = Engine::from_scene(&s).unwrap();
    let mut g = Guard::from_scene(&s);
    let p = RelaxParams {
        ke_per_disk: 1e-20,
        max_force: 1e-9,
        check_every: 100,
        max_steps: 1_000_000,
        rule: Equilibrium::MeanKe,
        force_tol: 0.0,
    };
    let r = fire::fire(&mut e, &mut g, &p, &fire::FireParams::default()).unwrap();
    assert!(r.converged, "{r:?}");
    let base = e.wall_totals[BOTTOM].force[1];
    assert!(
        (base - e.weight()).abs() < 1e-9 * e.weight(),
        "{base} vs {}",
        e.weight()
    );
    assert_eq!(e.dt, s.integrator.dt, "FIRE must restore the scene's dt");
}

#[test]
fn fire_is_refused_with_friction() {
    let e = Scene::load(
        "models/scenes/wedge.toml",
        &["effects.friction=true".into()],
    )
    .unwrap_err();
    assert_eq!(e.exit_code(), 2);
    assert!(e.to_string().contains("frictionless"), "{e}");
}

#[test]
fn adding_a_disk_is_carried_by_the_floor_elastically() {
    let s = Scene::load("models/scenes/wedge.toml", &[]).unwrap();
    let mut e = Engine::from_scene(&s).unwrap();
    let mut g = Guard::from_scene(&s);
    let p = RelaxParams {
        ke_per_disk: 1e-16,
        max_force: 1e-7,
        check_every: 100,
        max_steps: 1_000_000,
        rule: Equilibrium::MeanKe,
        force_tol: 0.0,
    };
    let a = add_one::AddOne {
        x: 3.1,
        y: 0.0,
        diameter: 1.0,
        on_top: true,
        gap: 0.05,
        fire: true,
    };
    let w0 = e.weight();
    let r = add_one::add_one(&mut e, &mut g, &p, &a).unwrap();
    assert!(r.before.converged && r.after.converged);
    assert_eq!(r.displacement.len(), e.n() - 1);
    // Small response, no collapse (frictionless packings may shift locally by ~1e-3).
    let dmax = r
        .displacement
        .iter()
        .map(|d| d[0].hypot(d[1]))
        .fold(0.0, f64::max);
    assert!(dmax > 1e-7 && dmax < 5e-2, "max displacement {dmax}");
    let base = e.wall_totals[BOTTOM].force[1];
    assert!(
        (base - w0 - 1.0).abs() < 1e-5,
        "floor carries the added unit weight: {base} vs {}",
        w0 + 1.0
    );
}

#[test]
fn same_seed_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let bin = env!("CARGO_BIN_EXE_janssen");
    for k in 0..2 {
        let st = std::process::Command::new(bin)
            .args([
                "--quiet",
                "simulate",
                "models/scenes/pile.toml",
                "--set",
                "protocol.kind=\"run\"",
                "--set",
                "protocol.steps=3000",
                "--set",
                "generator.kind=\"random\"",
                "--out",
            ])
            .arg(dir.path().join(k.to_string()))
            .status()
            .unwrap();
        assert!(st.success());
    }
    for f in ["final.csv", "contacts.csv"] {
        assert_eq!(
            std::fs::read(dir.path().join("0").join(f)).unwrap(),
            std::fs::read(dir.path().join("1").join(f)).unwrap(),
            "{f}"
        );
    }
}
