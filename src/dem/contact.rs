//! One grain–grain or grain–wall contact, disks or spheres ([`Dim`]): the normal and tangential kernels composed in LAMMPS's
//! order (`PairGranHookeHistory::compute`, `FixWallGran::hooke_history`). A pure function: the
//! brute-force loop, the Verlet-list loop and the wall loop all call it.

use super::dim::{dot, Dim};
use super::normal::hooke_ccel;
use super::tangential::{history_force, TangentialParams};

/// Forces of one contact on grain i (the other body gets the opposite force).
#[derive(Debug, Clone, Copy, Default)]
pub struct ContactForce<D: Dim> {
    /// Total force on i (normal + tangential).
    pub f: D::V,
    /// Tangential part.
    pub fs: D::V,
    /// Normal force over distance (F_n = ccel · d).
    pub ccel: f64,
    /// `rinv (d × F_t)`: i gets torque −R_i · tor, j gets −R_j · tor.
    pub tor: D::W,
}

/// Parameters of the normal force (docs/physics.md §4).
#[derive(Debug, Clone, Copy)]
pub struct NormalParams {
    /// k_n [Mg/σ].
    pub kn: f64,
    /// γ_n [√(g/σ)].
    pub gamma_n: f64,
}

/// The contact of i with j (or a wall) at separation d = x_i − x_j, |d|² = rsq < radsum²,
/// relative velocity vr = v_i − v_j, `wsum` = R_i ω_i + R_j ω_j. `shear` is the history
/// (ignored when `FRIC` is false), updated when `update` (LAMMPS does not update it in setup).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn contact<D: Dim, const FRIC: bool, const ROT: bool, const DAMP: bool>(
    np: &NormalParams,
    tp: &TangentialParams,
    del: &D::V,
    rsq: f64,
    radsum: f64,
    vr: &D::V,
    wsum: D::W,
    meff: f64,
    shear: &mut D::V,
    update: bool,
) -> ContactForce<D> {
    let r = rsq.sqrt();
    let rinv = 1.0 / r;
    let rsqinv = 1.0 / rsq;
    let vnnr = dot::<D>(vr, del);
    let ccel = hooke_ccel::<DAMP>(np.kn, np.gamma_n, meff, radsum, r, rinv, rsqinv, vnnr);
    if !FRIC {
        return ContactForce {
            f: D::vec(|k| del[k] * ccel),
            fs: D::V::default(),
            ccel,
            tor: D::W::default(),
        };
    }
    let vt = D::vec(|k| vr[k] - del[k] * vnnr * rsqinv);
    let vtr = if ROT {
        D::slip(vt, *del, wsum, rinv)
    } else {
        vt
    };
    let fn_abs = (ccel * r).abs();
    let fs = history_force::<D>(tp, meff, del, rsqinv, fn_abs, &vtr, shear, update);
    let tor = if ROT {
        D::torque(*del, fs, rinv)
    } else {
        D::W::default()
    };
    ContactForce {
        f: D::vec(|k| del[k] * ccel + fs[k]),
        fs,
        ccel,
        tor,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::dim::Two;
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
        let a = contact::<Two, true, true, true>(
            &np,
            &tp,
            &[dx, dy],
            rsq,
            1.0,
            &[0.3, -0.2],
            0.7,
            0.5,
            &mut s1,
            true,
        );
        let b = contact::<Two, true, true, true>(
            &np,
            &tp,
            &[-dx, -dy],
            rsq,
            1.0,
            &[-0.3, 0.2],
            0.7,
            0.5,
            &mut s2,
            true,
        );
        assert_eq!(a.f[0], -b.f[0]);
        assert_eq!(a.f[1], -b.f[1]);
        assert_eq!(a.tor, b.tor);
        assert_eq!(s1[0], -s2[0]);
        // the normal part is repulsive for an overlap at rest
        let c = contact::<Two, false, false, false>(
            &np,
            &tp,
            &[dx, dy],
            rsq,
            1.0,
            &[0.0, 0.0],
            0.0,
            0.5,
            &mut s1,
            true,
        );
        assert!(c.f[0] > 0.0 && c.f[1] > 0.0);
    }
}
