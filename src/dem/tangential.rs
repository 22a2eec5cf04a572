//! Tangential force with shear history and Coulomb cap (LAMMPS `gran/hooke/history`, the
//! history branch), in 2D and 3D: the shear-displacement update with its projection onto the
//! tangent plane (the rotation of the history onto the current contact), the spring–dashpot
//! force and its rescaling to μ|F_n|. The slip velocity is dimension-specific ([`Dim::slip`]).

use super::dim::{dot, Dim};

/// Parameters of the tangential force and its history (docs/physics.md §4).
#[derive(Debug, Clone, Copy)]
pub struct TangentialParams {
    /// k_t [Mg/σ].
    pub kt: f64,
    /// γ_t [√(g/σ)].
    pub gamma_t: f64,
    /// Coulomb coefficient μ.
    pub mu: f64,
    /// Time step (the shear increment is v_s dt).
    pub dt: f64,
}

/// Updates the shear history `s` and returns the tangential force (fs1, fs2) on i:
///
/// s += v_s dt (if `update`); s −= (s·d) d / r² (if `update`);
/// F_t = −(k_t s + m_eff γ_t v_s); if |F_t| > μ|F_n|: s = (μ|F_n|/|F_t|)(s + m_eff γ_t v_s/k_t)
/// − m_eff γ_t v_s/k_t and F_t scaled to μ|F_n| (F_t = 0 if s was 0 before the projection).
///
/// `fn_abs_r` = |ccel · r| = |F_n|. Order of operations is LAMMPS's.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn history_force<D: Dim>(
    p: &TangentialParams,
    meff: f64,
    del: &D::V,
    rsqinv: f64,
    fn_abs: f64,
    vtr: &D::V,
    s: &mut D::V,
    update: bool,
) -> D::V {
    if update {
        for k in 0..D::N {
            s[k] += vtr[k] * p.dt;
        }
    }
    // LAMMPS tests sqrt(|s|²) != 0, which holds exactly when |s|² != 0: the sqrt is skipped.
    let shrmag2 = dot::<D>(s, s);
    let rsht = dot::<D>(s, del) * rsqinv;
    if update {
        for k in 0..D::N {
            s[k] -= rsht * del[k];
        }
    }
    let mg = meff * p.gamma_t;
    let mut fs = D::vec(|k| -(p.kt * s[k] + mg * vtr[k]));
    let fsq = dot::<D>(&fs, &fs);
    let fnc = p.mu * fn_abs;
    // LAMMPS tests sqrt(fsq) > fnc. sqrt is correctly rounded and monotone, so away from the
    // boundary the squared comparison decides it exactly; near it (or for tiny fnc) take the sqrt.
    let capped = if fnc > 1e-150 && fsq < fnc * fnc * (1.0 - 1e-12) {
        false
    } else {
        fsq.sqrt() > fnc
    };
    if capped {
        let f = fsq.sqrt();
        if shrmag2 != 0.0 {
            for k in 0..D::N {
                let c = mg * vtr[k] / p.kt;
                s[k] = (fnc / f) * (s[k] + c) - c;
                fs[k] *= fnc / f;
            }
        } else {
            fs = D::V::default();
        }
    }
    fs
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::dim::Two;
    #[test]
    fn capped_at_coulomb() {
        let p = TangentialParams {
            kt: 1e5,
            gamma_t: 0.0,
            mu: 0.5,
            dt: 1e-4,
        };
        let mut s = [0.0, 0.0];
        // contact along x; slip along y of speed 10 for one step: s = 1e-3, F = 100 > μ·10.
        let [f1, f2] =
            history_force::<Two>(&p, 1.0, &[1.0, 0.0], 1.0, 10.0, &[0.0, 10.0], &mut s, true);
        assert_eq!(f1, 0.0);
        assert!((f2 + 5.0).abs() < 1e-12);
        assert!((s[1] - 5e-5).abs() < 1e-15);
        // within the cone: elastic
        let mut s = [0.0, 1e-6];
        let [_, f2] =
            history_force::<Two>(&p, 1.0, &[1.0, 0.0], 1.0, 10.0, &[0.0, 0.0], &mut s, true);
        assert!((f2 + 0.1).abs() < 1e-12);
    }
}
