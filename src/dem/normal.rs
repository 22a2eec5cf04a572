//! Normal contact force: Hooke spring plus velocity dashpot (Silbert et al. 2001; LAMMPS
//! `pair gran/hooke/history`, `fix wall/gran hooke/history`).

/// The normal force divided by r (LAMMPS `ccel`), so that F_n = ccel · (x_i − x_j):
///
/// ccel = k_n (R_i + R_j − r)/r − m_eff γ_n (v·d)/r²
///
/// with d = x_i − x_j, `vnnr` = v·d. Expression order is LAMMPS's, for round-off agreement.
/// `DAMP = false` drops the dashpot term (no work is done for it).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn hooke_ccel<const DAMP: bool>(
    kn: f64,
    gamma_n: f64,
    meff: f64,
    radsum: f64,
    r: f64,
    rinv: f64,
    rsqinv: f64,
    vnnr: f64,
) -> f64 {
    if DAMP {
        let damp = meff * gamma_n * vnnr * rsqinv;
        kn * (radsum - r) * rinv - damp
    } else {
        kn * (radsum - r) * rinv
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn spring_and_dashpot() {
        // overlap 0.01 at r = 0.99: F = kn δ = 2000; closing at speed 1 adds meff γn.
        let r: f64 = 0.99;
        let c = hooke_ccel::<false>(2e5, 50.0, 0.5, 1.0, r, 1.0 / r, 1.0 / (r * r), 0.0);
        assert!((c * r - 2000.0).abs() < 1e-9);
        let c = hooke_ccel::<true>(2e5, 50.0, 0.5, 1.0, r, 1.0 / r, 1.0 / (r * r), -r);
        assert!((c * r - 2025.0).abs() < 1e-9);
    }
}
