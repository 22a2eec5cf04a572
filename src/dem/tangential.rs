//! Tangential force with shear history and Coulomb cap (LAMMPS `gran/hooke/history`, the
//! history branch), in 2D: the slip velocity, the shear-displacement update with its projection
//! onto the tangent line, the spring–dashpot force and its rescaling to μ|F_n|.

/// Contact-point slip velocity v_s = v_t − (R_i ω_i + R_j ω_j) ẑ × n, with
/// `wsum` = R_i ω_i + R_j ω_j (walls: R_i ω_i), d = x_i − x_j, v_t the tangential relative
/// velocity. LAMMPS: wr3 = wsum/r, vtr1 = vt1 − (0 − dy wr3), vtr2 = vt2 − dx wr3.
#[inline(always)]
pub fn slip<const ROT: bool>(
    vt1: f64,
    vt2: f64,
    delx: f64,
    dely: f64,
    wsum: f64,
    rinv: f64,
) -> (f64, f64) {
    if ROT {
        let wr3 = wsum * rinv;
        (vt1 + dely * wr3, vt2 - delx * wr3)
    } else {
        (vt1, vt2)
    }
}

/// Parameters of the tangential law.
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
pub fn history_force(
    p: &TangentialParams,
    meff: f64,
    delx: f64,
    dely: f64,
    rsqinv: f64,
    fn_abs: f64,
    vtr1: f64,
    vtr2: f64,
    s: &mut [f64; 2],
    update: bool,
) -> (f64, f64) {
    if update {
        s[0] += vtr1 * p.dt;
        s[1] += vtr2 * p.dt;
    }
    // LAMMPS tests sqrt(|s|²) != 0, which holds exactly when |s|² != 0: the sqrt is skipped.
    let shrmag2 = s[0] * s[0] + s[1] * s[1];
    let rsht = (s[0] * delx + s[1] * dely) * rsqinv;
    if update {
        s[0] -= rsht * delx;
        s[1] -= rsht * dely;
    }
    let mg = meff * p.gamma_t;
    let mut fs1 = -(p.kt * s[0] + mg * vtr1);
    let mut fs2 = -(p.kt * s[1] + mg * vtr2);
    let fsq = fs1 * fs1 + fs2 * fs2;
    let fnc = p.mu * fn_abs;
    // LAMMPS tests sqrt(fsq) > fnc. sqrt is correctly rounded and monotone, so away from the
    // boundary the squared comparison decides it exactly; near it (or for tiny fnc) take the sqrt.
    let capped = if fnc > 1e-150 && fsq < fnc * fnc * (1.0 - 1e-12) {
        false
    } else {
        fsq.sqrt() > fnc
    };
    if capped {
        let fs = fsq.sqrt();
        if shrmag2 != 0.0 {
            let c1 = mg * vtr1 / p.kt;
            let c2 = mg * vtr2 / p.kt;
            s[0] = (fnc / fs) * (s[0] + c1) - c1;
            s[1] = (fnc / fs) * (s[1] + c2) - c2;
            fs1 *= fnc / fs;
            fs2 *= fnc / fs;
        } else {
            fs1 = 0.0;
            fs2 = 0.0;
        }
    }
    (fs1, fs2)
}

#[cfg(test)]
mod tests {
    use super::*;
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
        let (f1, f2) = history_force(&p, 1.0, 1.0, 0.0, 1.0, 10.0, 0.0, 10.0, &mut s, true);
        assert_eq!(f1, 0.0);
        assert!((f2 + 5.0).abs() < 1e-12);
        assert!((s[1] - 5e-5).abs() < 1e-15);
        // within the cone: elastic
        let mut s = [0.0, 1e-6];
        let (_, f2) = history_force(&p, 1.0, 1.0, 0.0, 1.0, 10.0, 0.0, 0.0, &mut s, true);
        assert!((f2 + 0.1).abs() < 1e-12);
    }
}
