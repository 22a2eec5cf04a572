//! Head-on restitution of the linear spring–dashpot (gran/hooke/history, γ_t = 0, areal
//! density 1): at dt = 1e-4 and 1e-5 the engine must reproduce Debian LAMMPS's numbers of
//! docs/physics.md §4 to all printed digits (same law, same integrator, same stage order), and at
//! dt = 1e-6 approach the analytic e_n = exp(−γ_n t_c / 2), t_c = π/√(k_n/m_eff − γ_n²/4).

use crate::common::*;

fn analytic(meff: f64) -> f64 {
    let (kn, gn) = (2.0e5_f64, 50.0_f64);
    let tc = std::f64::consts::PI / (kn / meff - 0.25 * gn * gn).sqrt();
    (-0.5 * gn * tc).exp()
}

#[test]
fn disk_disk_matches_lammps_numbers() {
    let e4 = disk_disk_restitution(1e-4);
    let e5 = disk_disk_restitution(1e-5);
    assert!((e4 - 0.90008751).abs() < 5e-9, "dt=1e-4: {e4:.10}");
    assert!((e5 - 0.89591128).abs() < 5e-9, "dt=1e-5: {e5:.10}");
}

#[test]
fn disk_wall_matches_lammps_numbers() {
    let e4 = disk_wall_restitution(1e-4);
    let e5 = disk_wall_restitution(1e-5);
    assert!((e4 - 0.85681827).abs() < 5e-9, "dt=1e-4: {e4:.10}");
    assert!((e5 - 0.85579422).abs() < 5e-9, "dt=1e-5: {e5:.10}");
}

#[test]
fn small_dt_approaches_analytic() {
    let m = std::f64::consts::PI / 4.0;
    let (ad, aw) = (analytic(0.5 * m), analytic(m));
    let e6d = disk_disk_restitution(1e-6);
    let e6w = disk_wall_restitution(1e-6);
    eprintln!(
        "dt=1e-6: disk-disk {e6d:.8} (analytic {ad:.8}), disk-wall {e6w:.8} (analytic {aw:.8})"
    );
    assert!((e6d - ad).abs() < 2e-4, "{e6d} vs {ad}");
    assert!((e6w - aw).abs() < 2e-4, "{e6w} vs {aw}");
    // and the error shrinks with dt
    assert!((disk_disk_restitution(1e-5) - ad).abs() > (e6d - ad).abs());
}
