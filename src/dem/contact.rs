//! One disk–disk or disk–wall contact: the normal and tangential kernels composed in LAMMPS's
//! order (`PairGranHookeHistory::compute`, `FixWallGran::hooke_history`). A pure function: the
//! brute-force loop, the Verlet-list loop and the wall loop all call it.

use super::normal::hooke_ccel;
use super::tangential::{history_force, slip, TangentialParams};

/// What a contact produces. The force on i is (fx, fy) = ccel·d + (fs1, fs2); the torque on i
/// is −R_i·tor3 and on j −R_j·tor3.
#[derive(Debug, Clone, Copy, Default)]
pub struct ContactForce {
    /// Total force on i, x.
    pub fx: f64,
    /// Total force on i, y.
    pub fy: f64,
    /// Tangential force on i, x.
    pub fs1: f64,
    /// Tangential force on i, y.
    pub fs2: f64,
    /// Normal force / r (so F_n = ccel·d).
    pub ccel: f64,
    /// Torque factor: (d × F_t)_z / r.
    pub tor3: f64,
}

/// Normal-law parameters.
#[derive(Debug, Clone, Copy)]
pub struct NormalParams {
    /// k_n [Mg/σ].
    pub kn: f64,
    /// γ_n [√(g/σ)].
    pub gamma_n: f64,
}

/// The contact of i with j (or a wall) at separation d = (delx, dely), |d|² = rsq < radsum²,
/// relative velocity (vr1, vr2) = v_i − v_j, `wsum` = R_i ω_i + R_j ω_j. `shear` is the history
/// (ignored when `FRIC` is false), updated when `update` (LAMMPS does not update it in setup).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn contact<const FRIC: bool, const ROT: bool, const DAMP: bool>(
    np: &NormalParams,
    tp: &TangentialParams,
    delx: f64,
    dely: f64,
    rsq: f64,
    radsum: f64,
    vr1: f64,
    vr2: f64,
    wsum: f64,
    meff: f64,
    shear: &mut [f64; 2],
    update: bool,
) -> ContactForce {
    let r = rsq.sqrt();
    let rinv = 1.0 / r;
    let rsqinv = 1.0 / rsq;
    let vnnr = vr1 * delx + vr2 * dely;
    let ccel = hooke_ccel::<DAMP>(np.kn, np.gamma_n, meff, radsum, r, rinv, rsqinv, vnnr);
    if !FRIC {
        return ContactForce {
            fx: delx * ccel,
            fy: dely * ccel,
            fs1: 0.0,
            fs2: 0.0,
            ccel,
            tor3: 0.0,
        };
    }
    let vn1 = delx * vnnr * rsqinv;
    let vn2 = dely * vnnr * rsqinv;
    let vt1 = vr1 - vn1;
    let vt2 = vr2 - vn2;
    let (vtr1, vtr2) = slip::<ROT>(vt1, vt2, delx, dely, wsum, rinv);
    let fn_abs = (ccel * r).abs();
    let (fs1, fs2) = history_force(
        tp, meff, delx, dely, rsqinv, fn_abs, vtr1, vtr2, shear, update,
    );
    let tor3 = if ROT {
        rinv * (delx * fs2 - dely * fs1)
    } else {
        0.0
    };
    ContactForce {
        fx: delx * ccel + fs1,
        fy: dely * ccel + fs2,
        fs1,
        fs2,
        ccel,
        tor3,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn newton_third_law_and_sign_symmetry() {
        let np = NormalParams {
            kn: 2e5,
            gamma_n: 50.0,
        };
        let tp = TangentialParams {
            kt: 2e5 * 2.0 / 7.0,
            gamma_t: 25.0,
            mu: 0.5,
            dt: 1e-4,
        };
        let (dx, dy) = (0.6, 0.79);
        let rsq = dx * dx + dy * dy;
        let mut s1 = [1e-4, -2e-5];
        let mut s2 = [-1e-4, 2e-5];
        let a = contact::<true, true, true>(
            &np, &tp, dx, dy, rsq, 1.0, 0.3, -0.2, 0.7, 0.5, &mut s1, true,
        );
        let b = contact::<true, true, true>(
            &np, &tp, -dx, -dy, rsq, 1.0, -0.3, 0.2, 0.7, 0.5, &mut s2, true,
        );
        assert_eq!(a.fx, -b.fx);
        assert_eq!(a.fy, -b.fy);
        assert_eq!(a.tor3, b.tor3);
        assert_eq!(s1[0], -s2[0]);
        // the normal part is repulsive for an overlap at rest
        let c = contact::<false, false, false>(
            &np, &tp, dx, dy, rsq, 1.0, 0.0, 0.0, 0.0, 0.5, &mut s1, true,
        );
        assert!(c.fx > 0.0 && c.fy > 0.0);
    }
}
