//! A sphere launched sliding (v0 = 1, ω = 0) on a frictional floor: Coulomb friction slows the
//! centre and spins the sphere up until the contact point stops slipping, v = R ω. The
//! friction impulse J changes m v by −J and I ω by +J R (LAMMPS applies the torque at the
//! radius R), so m (v0 − v) R = I ω with I = 2/5 m R², whence v_final = v0/(1 + 2/5) = 5/7 v0
//! (a disk's ½ gives 2/3). The integrator keeps that linear relation to round-off (v and ω
//! are kicked by the same force each half step), so the only departure from 5/7 is the
//! tangential spring's ringing after the stick, damped by γ_t: after 4 time units (the roll
//! starts at 2/7 / μ = 0.57) it is far below the 1e-9 asserted (lmp: 5/7 + 4e-13).

use janssen::dem::{Engine3, Scene};

#[test]
fn sliding_sphere_ends_rolling_at_five_sevenths() {
    let s = Scene::load("models/scenes/sliding3d.toml", &[]).unwrap();
    let mut e = Engine3::from_scene(&s).unwrap();
    e.run(s.protocol.run_steps());
    let v = e.vx[0];
    let rw = e.radius[0] * e.omega[0][1];
    eprintln!(
        "final v = {v:.15}, R ω_y = {rw:.15}, 5/7 = {:.15}, v − 5/7 = {:e}",
        5.0 / 7.0,
        v - 5.0 / 7.0
    );
    assert!((v - 5.0 / 7.0).abs() < 1e-9, "final speed {v}");
    assert!((v - rw).abs() < 1e-9, "not rolling: v = {v}, R ω_y = {rw}");
    assert!(e.vy[0].abs() < 1e-12 && e.omega[0][0].abs() < 1e-12 && e.omega[0][2].abs() < 1e-12);
}

#[test]
fn without_rotation_the_sphere_slides_to_rest() {
    let s = Scene::load(
        "models/scenes/sliding3d.toml",
        &["effects.rotation=false".into()],
    )
    .unwrap();
    let mut e = Engine3::from_scene(&s).unwrap();
    assert!(e.omega.is_empty());
    e.run(s.protocol.run_steps());
    assert!(e.vx[0].abs() < 1e-3, "{}", e.vx[0]);
}
