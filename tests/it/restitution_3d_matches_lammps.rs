//! Head-on restitution of spheres with the linear spring–dashpot (gran/hooke/history, γ_t = 0,
//! density 6/π so a unit sphere has mass 1) at dt = 1e-4: sphere–sphere (m_eff = M/2),
//! sphere–floor and sphere–cylinder wall (m_eff = M, the wall has infinite mass). Each sphere
//! feels one force at a time, so no sum can be reordered and the engine must reproduce lmp's
//! run bit for bit; e_n = −Δv_after/Δv_before is printed for both and pinned to the numbers
//! Debian LAMMPS (20220106) prints. At this dt they sit above the analytic
//! e_n = exp(−γ_n t_c/2), t_c = π/√(k_n/m_eff − γ_n²/4) (0.88313 and 0.83871), as in 2D
//! (docs/physics.md §4): the dashpot sees the half-step velocity.

use crate::common::lmp_or_skip;
use crate::common3d::*;

const BASE: &str = "dimension = 3\n\
    [material]\ngamma_t = 0.0\nmu = 0.0\n\
    [effects]\ngravity = false\nfriction = false\nwall_friction = false\n\
    [integrator]\ndt = 1e-4\n\
    [protocol]\nkind = \"run\"\n";

fn analytic(meff: f64) -> f64 {
    let (kn, gn) = (2.0e5_f64, 50.0_f64);
    let tc = std::f64::consts::PI / (kn / meff - 0.25 * gn * gn).sqrt();
    (-0.5 * gn * tc).exp()
}

fn check(name: &str, text: &str, steps: u64, e_n: impl Fn(&[Vec<f64>]) -> f64, pinned: f64) {
    let s = scene(text);
    let c = compare_with_lmp(&s, steps);
    let (el, ee) = (e_n(&c.lmp), e_n(&rows(&c.engine)));
    eprintln!(
        "{name}: lmp e_n = {el:.10}, engine e_n = {ee:.10} (Δ = {:e}); state max |Δx| = {:e}, |Δv| = {:e}",
        ee - el,
        c.dx,
        c.dv
    );
    assert!(
        (el - pinned).abs() < 5e-9,
        "{name}: lmp printed {el:.10}, expected {pinned}"
    );
    assert_eq!(ee, el, "{name}: engine e_n differs from lmp's");
    assert_eq!(c.dx, 0.0, "{name}: positions differ");
    assert_eq!(c.dv, 0.0, "{name}: velocities differ");
}

#[test]
fn sphere_sphere_and_sphere_wall_restitution_equal_lmp() {
    if !lmp_or_skip("restitution_3d_matches_lammps") {
        return;
    }
    let free =
        "[container]\nkind = \"cylinder\"\ndiameter = 4.0\nside_walls = false\nbottom = false\n";
    let pair = format!(
        "{BASE}steps = 200\n{free}\
         [[particles]]\nx = 0.0\ny = 0.0\nz = 5.0\nvx = 0.5\n\
         [[particles]]\nx = 1.0\ny = 0.0\nz = 5.0\nvx = -0.5\n"
    );
    check(
        "sphere-sphere",
        &pair,
        200,
        |r| r[1][3] - r[0][3],
        0.88626564,
    );
    let floor =
        "[container]\nkind = \"cylinder\"\ndiameter = 4.0\nside_walls = false\nbottom = true\n";
    let drop =
        format!("{BASE}steps = 1200\n{floor}[[particles]]\nx = 0.0\ny = 0.0\nz = 0.6\nvz = -1.0\n");
    check("sphere-floor", &drop, 1200, |r| r[0][5], 0.83980886);
    let cyl =
        "[container]\nkind = \"cylinder\"\ndiameter = 4.0\nside_walls = true\nbottom = false\n";
    let side =
        format!("{BASE}steps = 1200\n{cyl}[[particles]]\nx = 1.4\ny = 0.0\nz = 3.0\nvx = 1.0\n");
    check("sphere-cylinder", &side, 1200, |r| -r[0][3], 0.83980886);
    eprintln!(
        "analytic: sphere-sphere {:.8}, sphere-wall {:.8}",
        analytic(0.5),
        analytic(1.0)
    );
}
