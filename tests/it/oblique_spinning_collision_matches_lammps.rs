//! An oblique collision of two spinning spheres of different sizes (models/scenes/collision3d.toml:
//! friction, rotation, damping, no gravity, no walls), once sliding (μ = 0.3) and once mostly
//! sticking (μ = 2): the contact normal turns while they touch, so this checks the 3D slip
//! v_t − (R_i ω_i + R_j ω_j) × n, the torques −R n × F_t, the shear history rotated onto the
//! current tangent plane (without restoring its length, as LAMMPS does) and the Coulomb
//! rescale, against lmp from the same bit-identical state. Two bodies, so agreement is to the
//! last bits of the force sums (|Δx| < 1e-12).

use crate::common::lmp_or_skip;
use crate::common3d::*;

#[test]
fn oblique_spinning_collision_agrees_with_lmp() {
    if !lmp_or_skip("oblique_spinning_collision_matches_lammps") {
        return;
    }
    for mu in ["0.3", "2.0"] {
        let s = janssen::dem::Scene::load(
            "models/scenes/collision3d.toml",
            &[format!("material.mu={mu}")],
        )
        .unwrap();
        let c = compare_with_lmp(&s, s.protocol.run_steps());
        let e = &c.engine;
        let sep =
            ((e.x[1] - e.x[0]).powi(2) + (e.y[1] - e.y[0]).powi(2) + (e.z[1] - e.z[0]).powi(2))
                .sqrt();
        eprintln!(
            "μ = {mu}: max |Δx| = {:e}, |Δv| = {:e}, |Δω| = {:e}; spheres {sep:.4} apart; ω_A = {:?}",
            c.dx, c.dv, c.dw, e.omega[0]
        );
        assert!(
            sep > e.radius[0] + e.radius[1],
            "the spheres must have separated"
        );
        assert!(
            (c.lmp[0][6] - 2.0).abs() > 0.1,
            "the collision must change the spins"
        );
        assert!(c.dx < 1e-12, "μ = {mu}: positions differ by {:e}", c.dx);
        assert!(
            c.dv < 1e-10 && c.dw < 1e-10,
            "μ = {mu}: Δv {:e}, Δω {:e}",
            c.dv,
            c.dw
        );
    }
}
