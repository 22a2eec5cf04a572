//! The contact law of LAMMPS `pair_style granular` and `fix wall/gran granular` (Debian's
//! LAMMPS 29 Sep 2021, `PairGranular::compute` and `FixWallGran::granular`), used when a scene
//! asks for rolling or twisting resistance (`effects.rolling`, `effects.twisting`). The
//! sub-models are the ones that give the project's Hooke law:
//!
//! ```text
//! pair_coeff * * hooke k_n γ_n damping mass_velocity tangential linear_history k_t x_γt μ
//!                [rolling sds k_r γ_r μ_r] [twisting marshall | twisting sds k_tw γ_tw μ_tw]
//! ```
//!
//! with n = d/|d|, δ = R_i + R_j − |d| (walls: R_i − |d|), R_eff = R_i R_j/(R_i + R_j)
//! (flat wall: R_i; the cylinder: R_i r_w/(R_i + r_w) with r_w = −2 R_c), a = √(δ R_eff):
//!
//! - normal: F_n = k_n δ − γ_n m_eff (v·n), on i along n;
//! - tangential (Luding 2008, eq. 17): the history ξ is first turned into the tangent plane
//!   keeping its length (when |ξ·n| k_t > 10⁻¹⁰ μ|F_n|), then ξ += v_t dt, where
//!   v_t = v − (v·n) n − n × (R_i ω_i + R_j ω_j); F_t = −k_t ξ − x_γt γ_n m_eff v_t, capped at
//!   μ|F_n| by resetting ξ;
//! - rolling (`sds`, Wang et al. 2015 eq. 31): v_r = R_eff (ω_i − ω_j) × n, a history ξ_r
//!   handled as ξ, F_r = −k_r ξ_r − γ_r v_r capped at μ_r|F_n|; torque R_eff n × F_r on i;
//! - twisting (Marshall 2009): Ω = (ω_i − ω_j)·n, θ += Ω dt, M = −k_tw θ − γ_tw Ω capped at
//!   μ_tw|F_n| (`marshall`: k_tw = k_t a²/2, γ_tw = x_γt γ_n m_eff a²/2, μ_tw = 2/3 a μ); torque
//!   M n on i.
//!
//! This is not `gran/hooke/history` written differently: the tangential history is turned
//! into the tangent plane before the increment and keeps its length (gran/hooke/history
//! projects after it, shortening ξ), and the pair torque arm is R_i − δ/2, not R_i. Operation
//! order is LAMMPS's, so results agree to round-off. A pure function: the pair loop, the wall
//! loop and the contact visitor call it.

use super::dim::{dot, Dim};

/// LAMMPS's threshold for turning a history into the tangent plane (`EPSILON`).
const EPSILON: f64 = 1e-10;
/// `MathConst::TWOTHIRDS`.
const TWOTHIRDS: f64 = 2.0 / 3.0;

/// Rolling resistance `rolling sds k_r γ_r μ_r`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RollParams {
    /// Rolling stiffness k_r [Mg/σ].
    pub k: f64,
    /// Rolling damping γ_r [M √(g/σ)] (force per rolling speed; not scaled by the mass).
    pub gamma: f64,
    /// Rolling friction coefficient μ_r (the rolling force is at most μ_r |F_n|).
    pub mu: f64,
}

/// Twisting resistance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TwistParams {
    /// `twisting marshall`: stiffness, damping and cap from the tangential law and the
    /// contact radius a.
    Marshall,
    /// `twisting sds k_tw γ_tw μ_tw`.
    Sds {
        /// Twisting stiffness \[Mgσ\].
        k: f64,
        /// Twisting damping [Mσ² √(g/σ)].
        gamma: f64,
        /// Twisting friction coefficient \[σ\] (the torque is at most μ_tw |F_n|).
        mu: f64,
    },
}

/// Parameters of one `pair_coeff` (or one wall fix).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GranularParams {
    /// k_n [Mg/σ].
    pub kn: f64,
    /// γ_n [√(g/σ)] of `damping mass_velocity` (0 without damping).
    pub gamma_n: f64,
    /// k_t [Mg/σ].
    pub kt: f64,
    /// x_γt: the tangential dashpot is x_γt γ_n m_eff (γ_t = x_γt γ_n).
    pub xgt: f64,
    /// μ.
    pub mu: f64,
    /// Time step.
    pub dt: f64,
    /// Rolling resistance (used when the kernel's `ROLL` is on).
    pub roll: RollParams,
    /// Twisting resistance (used when the kernel's `TWIST` is on).
    pub twist: TwistParams,
}

/// Histories of one contact: tangential ξ, rolling ξ_r, twisting θ.
pub struct GranularHistory<'a, D: Dim> {
    /// Tangential displacement.
    pub shear: &'a mut D::V,
    /// Rolling displacement (untouched unless `ROLL`).
    pub roll: &'a mut D::V,
    /// Twisting angle (untouched unless `TWIST`).
    pub twist: &'a mut f64,
}

/// Forces and torques of one contact on grain i.
#[derive(Debug, Clone, Copy, Default)]
pub struct GranularForce<D: Dim> {
    /// Total force on i, n F_n + F_t (j gets −f).
    pub f: D::V,
    /// Tangential force F_t.
    pub fs: D::V,
    /// Normal force on i, n F_n.
    pub fn_v: D::V,
    /// n × F_t: i gets torque −(R_i − δ/2)·tor, j gets −(R_j − δ/2)·tor (walls: −R_i·tor).
    pub tor: D::W,
    /// Overlap δ.
    pub delta: f64,
    /// Twisting torque M n on i (j gets −).
    pub twist: D::W,
    /// Rolling torque R_eff n × F_r on i (j gets −).
    pub roll: D::W,
}

/// Turns a history into the plane normal to n keeping its length, as LAMMPS does when
/// |ξ·n| k > ε F_crit, then adds `inc` dt.
#[inline(always)]
fn rotate_and_add<D: Dim>(h: &mut D::V, n: &D::V, k: f64, crit: f64, inc: &D::V, dt: f64) {
    let dotn = dot::<D>(h, n);
    if dotn.abs() * k > EPSILON * crit {
        let mag = dot::<D>(h, h).sqrt();
        for q in 0..D::N {
            h[q] -= dotn * n[q];
        }
        let prj = dot::<D>(h, h).sqrt();
        let scalefac = if prj > 0.0 { mag / prj } else { 0.0 };
        for q in 0..D::N {
            h[q] *= scalefac;
        }
    }
    for q in 0..D::N {
        h[q] += inc[q] * dt;
    }
}

/// Spring–dashpot force −k ξ − γ v capped at `crit` by resetting ξ (LAMMPS's tangential and
/// rolling branches).
#[inline(always)]
fn capped_spring<D: Dim>(h: &mut D::V, k: f64, gamma: f64, v: &D::V, crit: f64) -> D::V {
    let mut f = D::vec(|q| -k * h[q] - gamma * v[q]);
    let fm = dot::<D>(&f, &f).sqrt();
    if fm > crit {
        if dot::<D>(h, h).sqrt() != 0.0 {
            for q in 0..D::N {
                h[q] = -1.0 / k * (crit * f[q] / fm + gamma * v[q]);
                f[q] *= crit / fm;
            }
        } else {
            f = D::V::default();
        }
    }
    f
}

/// The contact of i with j (or a wall) at separation d = x_i − x_j, |d|² = rsq, `radsum` =
/// R_i + R_j (walls: R_i), relative velocity vr = v_i − v_j, `wsum` = R_i ω_i + R_j ω_j,
/// `relrot` = ω_i − ω_j (walls: ω_i). Histories are updated when `update` (not in setup).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn granular_contact<D: Dim, const ROLL: bool, const TWIST: bool>(
    p: &GranularParams,
    del: &D::V,
    rsq: f64,
    radsum: f64,
    reff: f64,
    vr: &D::V,
    wsum: D::W,
    relrot: D::W,
    meff: f64,
    h: GranularHistory<'_, D>,
    update: bool,
) -> GranularForce<D> {
    let r = rsq.sqrt();
    let rinv = 1.0 / r;
    let n = D::vec(|k| del[k] * rinv);
    let vnnr = dot::<D>(vr, &n);
    let delta = radsum - r;
    let dr = delta * reff;
    let a = dr.sqrt();
    let fne = p.kn * delta;
    let damp_normal_prefactor = p.gamma_n * meff;
    let fdamp = -damp_normal_prefactor * vnnr;
    let fntot = fne + fdamp;
    let vt = D::vec(|k| vr[k] - n[k] * vnnr);
    let vtr = D::slip(vt, n, wsum, 1.0);
    let fncrit = fntot.abs();
    let fscrit = p.mu * fncrit;
    let damp_t = p.xgt * damp_normal_prefactor;
    if update {
        rotate_and_add::<D>(h.shear, &n, p.kt, fscrit, &vtr, p.dt);
    }
    let fs = capped_spring::<D>(h.shear, p.kt, damp_t, &vtr, fscrit);
    let mut roll = D::W::default();
    if ROLL {
        let rp = &p.roll;
        let c = D::cross_wv(relrot, n);
        let vrl = D::vec(|k| reff * c[k]);
        let frcrit = rp.mu * fncrit;
        if update {
            rotate_and_add::<D>(h.roll, &n, rp.k, frcrit, &vrl, p.dt);
        }
        let fr = capped_spring::<D>(h.roll, rp.k, rp.gamma, &vrl, frcrit);
        roll = D::torque(n, fr, reff);
    }
    let mut twist = D::W::default();
    if TWIST {
        let magtwist = D::w_dot_v(relrot, n);
        let (k_twist, damp_twist, mu_twist) = match p.twist {
            TwistParams::Marshall => (
                0.5 * p.kt * a * a,
                0.5 * damp_t * a * a,
                TWOTHIRDS * a * p.mu,
            ),
            TwistParams::Sds { k, gamma, mu } => (k, gamma, mu),
        };
        if update {
            *h.twist += magtwist * p.dt;
        }
        let mut magtortwist = -k_twist * *h.twist - damp_twist * magtwist;
        let signtwist = ((magtwist > 0.0) as i32 - (magtwist < 0.0) as i32) as f64;
        let mtcrit = mu_twist * fncrit;
        if magtortwist.abs() > mtcrit {
            *h.twist = 1.0 / k_twist * (mtcrit * signtwist - damp_twist * magtwist);
            magtortwist = -mtcrit * signtwist;
        }
        twist = D::w_along(magtortwist, n);
    }
    let fn_v = D::vec(|k| n[k] * fntot);
    GranularForce {
        f: D::vec(|k| n[k] * fntot + fs[k]),
        fs,
        fn_v,
        tor: D::torque(n, fs, 1.0),
        delta,
        twist,
        roll,
    }
}

/// Adds contact `c` to grain i's torque `t` (R_i − δ/2 arm for a pair, R_i for a wall), in
/// LAMMPS's order: tangential, twisting, rolling.
#[inline(always)]
pub fn torque_on_i<D: Dim>(t: &mut D::W, arm: f64, c: &GranularForce<D>) {
    D::sub_torque(t, arm, c.tor);
    D::add_w(t, c.twist);
    D::add_w(t, c.roll);
}

/// Adds contact `c` to grain j's torque (arm R_j − δ/2).
#[inline(always)]
pub fn torque_on_j<D: Dim>(t: &mut D::W, arm: f64, c: &GranularForce<D>) {
    D::sub_torque(t, arm, c.tor);
    D::sub_w(t, c.twist);
    D::sub_w(t, c.roll);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::dim::Three;

    fn params() -> GranularParams {
        GranularParams {
            kn: 2e5,
            gamma_n: 50.0,
            kt: 2e5 * 2.0 / 7.0,
            xgt: 0.5,
            mu: 0.5,
            dt: 1e-4,
            roll: RollParams {
                k: 2e4,
                gamma: 5.0,
                mu: 0.1,
            },
            twist: TwistParams::Marshall,
        }
    }

    #[test]
    fn opposite_views_of_a_contact_give_opposite_forces() {
        let p = params();
        let del = [0.6, 0.3, 0.7];
        let rsq = dot::<Three>(&del, &del);
        let (wi, wj) = ([1.0, -2.0, 3.0], [0.5, 0.2, -1.0]);
        let run = |del: [f64; 3], vr: [f64; 3], wi: [f64; 3], wj: [f64; 3]| {
            let (mut s, mut rl, mut tw) = ([0.0; 3], [0.0; 3], 0.0);
            let mut out = None;
            for _ in 0..3 {
                out = Some(granular_contact::<Three, true, true>(
                    &p,
                    &del,
                    rsq,
                    1.0,
                    0.25,
                    &vr,
                    Three::wsum(0.5, wi, 0.5, wj),
                    [wi[0] - wj[0], wi[1] - wj[1], wi[2] - wj[2]],
                    0.5,
                    GranularHistory {
                        shear: &mut s,
                        roll: &mut rl,
                        twist: &mut tw,
                    },
                    true,
                ));
            }
            (out.unwrap(), s, rl, tw)
        };
        let (a, sa, ra, ta) = run(del, [0.3, -0.2, 0.1], wi, wj);
        let (b, sb, rb, tb) = run([-0.6, -0.3, -0.7], [-0.3, 0.2, -0.1], wj, wi);
        for k in 0..3 {
            assert_eq!(a.f[k], -b.f[k]);
            assert_eq!(sa[k], -sb[k]);
            // the rolling velocity (ω_i − ω_j) × n and its history are the same from both sides
            assert_eq!(ra[k], rb[k]);
            // both grains get the same tangential torque factor; twisting and rolling flip
            assert_eq!(a.tor[k], b.tor[k]);
            assert_eq!(a.twist[k], -b.twist[k]);
            assert_eq!(a.roll[k], -b.roll[k]);
        }
        assert_eq!(ta, tb);
        assert!(a.roll.iter().any(|x| *x != 0.0) && a.twist.iter().any(|x| *x != 0.0));
    }

    #[test]
    fn rolling_torque_is_capped_at_mu_r_fn_reff() {
        let mut p = params();
        p.gamma_n = 0.0;
        p.roll.gamma = 0.0;
        // a sphere pressed on a flat wall (reff = R = 0.5), rolling fast about x
        let del = [0.0, 0.0, 0.499];
        let (mut s, mut rl, mut tw) = ([0.0; 3], [0.0; 3], 0.0);
        let mut c = GranularForce::<Three>::default();
        for _ in 0..2000 {
            c = granular_contact::<Three, true, false>(
                &p,
                &del,
                0.499 * 0.499,
                0.5,
                0.5,
                &[0.0; 3],
                [0.0; 3],
                [50.0, 0.0, 0.0],
                1.0,
                GranularHistory {
                    shear: &mut s,
                    roll: &mut rl,
                    twist: &mut tw,
                },
                true,
            );
        }
        let fnorm = p.kn * 0.001;
        let m = (c.roll[0].powi(2) + c.roll[1].powi(2) + c.roll[2].powi(2)).sqrt();
        assert!((m - 0.5 * p.roll.mu * fnorm).abs() < 1e-9 * fnorm, "{m}");
        // it opposes the spin
        assert!(c.roll[0] < 0.0);
    }
}
