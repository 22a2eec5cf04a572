//! The dimension of an engine, chosen once as a type: [`Two`] (disks in a slot, ω a scalar
//! about z, `nve/sphere disc`) or [`Three`] (spheres in a cylinder, ω a vector, `nve/sphere`).
//! Everything that differs between disks and spheres lives here: the vector type, the
//! rotational slip and torque cross products (LAMMPS `pair gran/hooke/history` writes them
//! component by component; the 2D forms are the 3D ones with the z components zero, written
//! out so that no `0·x` term is evaluated), the moment-of-inertia factor and the mass of a
//! grain from its density. The contact kernel, pair loop, walls, integrator and protocols are
//! generic over [`Dim`] and monomorphised, so the dimension is never branched on at run time.

use serde::de::DeserializeOwned;
use serde::Serialize;
use std::fmt::Debug;
use std::ops::{Index, IndexMut};

/// A spatial dimension (2 or 3).
pub trait Dim: Copy + Clone + Debug + Default + Send + Sync + PartialEq + 'static {
    /// Number of Cartesian components.
    const N: usize;
    /// Index of the vertical ("up") axis: y in 2D, z in 3D.
    const UP: usize;
    /// Moment of inertia over M R² (½ for a disk, 2/5 for a sphere).
    const INERTIA: f64;
    /// Name for outputs.
    const NAME: &'static str;
    /// A vector (positions, forces, shear displacement).
    type V: Copy
        + Default
        + Debug
        + PartialEq
        + Send
        + Sync
        + Index<usize, Output = f64>
        + IndexMut<usize>
        + Serialize
        + DeserializeOwned
        + AsRef<[f64]>;
    /// An angular quantity (ω, torque): a scalar about z in 2D, a vector in 3D.
    type W: Copy + Default + Debug + PartialEq + Send + Sync + Serialize + DeserializeOwned;

    /// Builds a vector component by component.
    fn vec(f: impl FnMut(usize) -> f64) -> Self::V;
    /// `a·ω_i + b·ω_j` (the `radi*omega[i] + radj*omega[j]` of LAMMPS).
    fn wsum(a: f64, wi: Self::W, b: f64, wj: Self::W) -> Self::W;
    /// `a·ω`.
    fn wscale(a: f64, w: Self::W) -> Self::W;
    /// Contact-point slip `v_t − (del × wr)` with `wr = wsum / r` (LAMMPS `vtr`).
    fn slip(vt: Self::V, del: Self::V, wsum: Self::W, rinv: f64) -> Self::V;
    /// Torque of a tangential force, before the radius factor: `rinv (del × fs)` (LAMMPS
    /// `tor1..3`); a grain gets `torque -= R · this`.
    fn torque(del: Self::V, fs: Self::V, rinv: f64) -> Self::W;
    /// `t -= r · tor`.
    fn sub_torque(t: &mut Self::W, r: f64, tor: Self::W);
    /// `t += w`.
    fn add_w(t: &mut Self::W, w: Self::W);
    /// `t -= w`.
    fn sub_w(t: &mut Self::W, w: Self::W);
    /// `ω_i − ω_j`.
    fn wdiff(a: Self::W, b: Self::W) -> Self::W;
    /// `w × v` (LAMMPS `pair granular` rolling velocity before the R_eff factor).
    fn cross_wv(w: Self::W, v: Self::V) -> Self::V;
    /// `w · v` (the twisting rate (ω_i − ω_j)·n).
    fn w_dot_v(w: Self::W, v: Self::V) -> f64;
    /// `m v` as an angular quantity (the twisting torque M n).
    fn w_along(m: f64, v: Self::V) -> Self::W;
    /// `ω += c · τ` (half kick of the angular velocity).
    fn kick(w: &mut Self::W, c: f64, t: Self::W);
    /// |ω|².
    fn wsq(w: Self::W) -> f64;
    /// Rotational kinetic energy ½ I |ω|².
    fn rot_ke(inertia: f64, w: Self::W) -> f64;
    /// Components of ω for outputs (z only in 2D: `[0, 0, ω]`).
    fn w3(w: Self::W) -> [f64; 3];
    /// ω from its three components (2D takes the z one).
    fn from_w3(w: [f64; 3]) -> Self::W;
    /// Mass of a grain of diameter `d` and density `rho` (areal in 2D), computed as LAMMPS
    /// `set density` does (`MY_PI*r*r*ρ` for a disk, `4.0*MY_PI/3.0*r*r*r*ρ` for a sphere).
    fn mass(d: f64, rho: f64) -> f64;
}

/// Dot product in LAMMPS's order (`a0 b0 + a1 b1 [+ a2 b2]`).
#[inline(always)]
pub fn dot<D: Dim>(a: &D::V, b: &D::V) -> f64 {
    let mut s = a[0] * b[0];
    for k in 1..D::N {
        s += a[k] * b[k];
    }
    s
}

/// Disks in the plane.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Two;

/// Spheres in space.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Three;

impl Dim for Two {
    const N: usize = 2;
    const UP: usize = 1;
    const INERTIA: f64 = 0.5;
    const NAME: &'static str = "2d";
    type V = [f64; 2];
    type W = f64;

    #[inline(always)]
    fn vec(mut f: impl FnMut(usize) -> f64) -> [f64; 2] {
        [f(0), f(1)]
    }
    #[inline(always)]
    fn wsum(a: f64, wi: f64, b: f64, wj: f64) -> f64 {
        a * wi + b * wj
    }
    #[inline(always)]
    fn wscale(a: f64, w: f64) -> f64 {
        a * w
    }
    #[inline(always)]
    fn slip(vt: [f64; 2], del: [f64; 2], wsum: f64, rinv: f64) -> [f64; 2] {
        let wr3 = wsum * rinv;
        [vt[0] + del[1] * wr3, vt[1] - del[0] * wr3]
    }
    #[inline(always)]
    fn torque(del: [f64; 2], fs: [f64; 2], rinv: f64) -> f64 {
        rinv * (del[0] * fs[1] - del[1] * fs[0])
    }
    #[inline(always)]
    fn sub_torque(t: &mut f64, r: f64, tor: f64) {
        *t -= r * tor;
    }
    #[inline(always)]
    fn add_w(t: &mut f64, w: f64) {
        *t += w;
    }
    #[inline(always)]
    fn sub_w(t: &mut f64, w: f64) {
        *t -= w;
    }
    #[inline(always)]
    fn wdiff(a: f64, b: f64) -> f64 {
        a - b
    }
    #[inline(always)]
    fn cross_wv(w: f64, v: [f64; 2]) -> [f64; 2] {
        // the 3D form with ω = (0, 0, w), v_z = 0
        [0.0 - w * v[1], w * v[0] - 0.0]
    }
    #[inline(always)]
    fn w_dot_v(w: f64, v: [f64; 2]) -> f64 {
        0.0 * v[0] + 0.0 * v[1] + w * 0.0
    }
    #[inline(always)]
    fn w_along(m: f64, _v: [f64; 2]) -> f64 {
        m * 0.0
    }
    #[inline(always)]
    fn kick(w: &mut f64, c: f64, t: f64) {
        *w += c * t;
    }
    #[inline(always)]
    fn wsq(w: f64) -> f64 {
        w * w
    }
    fn rot_ke(inertia: f64, w: f64) -> f64 {
        0.5 * inertia * w * w
    }
    fn w3(w: f64) -> [f64; 3] {
        [0.0, 0.0, w]
    }
    fn from_w3(w: [f64; 3]) -> f64 {
        w[2]
    }
    fn mass(d: f64, rho: f64) -> f64 {
        let r = 0.5 * d;
        std::f64::consts::PI * r * r * rho
    }
}

impl Dim for Three {
    const N: usize = 3;
    const UP: usize = 2;
    const INERTIA: f64 = 0.4;
    const NAME: &'static str = "3d";
    type V = [f64; 3];
    type W = [f64; 3];

    #[inline(always)]
    fn vec(mut f: impl FnMut(usize) -> f64) -> [f64; 3] {
        [f(0), f(1), f(2)]
    }
    #[inline(always)]
    fn wsum(a: f64, wi: [f64; 3], b: f64, wj: [f64; 3]) -> [f64; 3] {
        [
            a * wi[0] + b * wj[0],
            a * wi[1] + b * wj[1],
            a * wi[2] + b * wj[2],
        ]
    }
    #[inline(always)]
    fn wscale(a: f64, w: [f64; 3]) -> [f64; 3] {
        [a * w[0], a * w[1], a * w[2]]
    }
    #[inline(always)]
    fn slip(vt: [f64; 3], del: [f64; 3], wsum: [f64; 3], rinv: f64) -> [f64; 3] {
        let (wr1, wr2, wr3) = (wsum[0] * rinv, wsum[1] * rinv, wsum[2] * rinv);
        let (delx, dely, delz) = (del[0], del[1], del[2]);
        [
            vt[0] - (delz * wr2 - dely * wr3),
            vt[1] - (delx * wr3 - delz * wr1),
            vt[2] - (dely * wr1 - delx * wr2),
        ]
    }
    #[inline(always)]
    fn torque(del: [f64; 3], fs: [f64; 3], rinv: f64) -> [f64; 3] {
        let (delx, dely, delz) = (del[0], del[1], del[2]);
        [
            rinv * (dely * fs[2] - delz * fs[1]),
            rinv * (delz * fs[0] - delx * fs[2]),
            rinv * (delx * fs[1] - dely * fs[0]),
        ]
    }
    #[inline(always)]
    fn sub_torque(t: &mut [f64; 3], r: f64, tor: [f64; 3]) {
        t[0] -= r * tor[0];
        t[1] -= r * tor[1];
        t[2] -= r * tor[2];
    }
    #[inline(always)]
    fn add_w(t: &mut [f64; 3], w: [f64; 3]) {
        t[0] += w[0];
        t[1] += w[1];
        t[2] += w[2];
    }
    #[inline(always)]
    fn sub_w(t: &mut [f64; 3], w: [f64; 3]) {
        t[0] -= w[0];
        t[1] -= w[1];
        t[2] -= w[2];
    }
    #[inline(always)]
    fn wdiff(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
        [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
    }
    #[inline(always)]
    fn cross_wv(w: [f64; 3], v: [f64; 3]) -> [f64; 3] {
        [
            w[1] * v[2] - w[2] * v[1],
            w[2] * v[0] - w[0] * v[2],
            w[0] * v[1] - w[1] * v[0],
        ]
    }
    #[inline(always)]
    fn w_dot_v(w: [f64; 3], v: [f64; 3]) -> f64 {
        w[0] * v[0] + w[1] * v[1] + w[2] * v[2]
    }
    #[inline(always)]
    fn w_along(m: f64, v: [f64; 3]) -> [f64; 3] {
        [m * v[0], m * v[1], m * v[2]]
    }
    #[inline(always)]
    fn kick(w: &mut [f64; 3], c: f64, t: [f64; 3]) {
        w[0] += c * t[0];
        w[1] += c * t[1];
        w[2] += c * t[2];
    }
    #[inline(always)]
    fn wsq(w: [f64; 3]) -> f64 {
        w[0] * w[0] + w[1] * w[1] + w[2] * w[2]
    }
    fn rot_ke(inertia: f64, w: [f64; 3]) -> f64 {
        0.5 * inertia * Self::wsq(w)
    }
    fn w3(w: [f64; 3]) -> [f64; 3] {
        w
    }
    fn from_w3(w: [f64; 3]) -> [f64; 3] {
        w
    }
    fn mass(d: f64, rho: f64) -> f64 {
        let r = 0.5 * d;
        4.0 * std::f64::consts::PI / 3.0 * r * r * r * rho
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_d_forms_are_the_three_d_ones_with_zero_z() {
        let del = [0.3, -0.7];
        let vt = [1.1, 0.4];
        let (w, rinv) = (0.9, 1.3);
        let s2 = Two::slip(vt, del, w, rinv);
        let s3 = Three::slip(
            [vt[0], vt[1], 0.0],
            [del[0], del[1], 0.0],
            [0.0, 0.0, w],
            rinv,
        );
        assert_eq!([s2[0], s2[1]], [s3[0], s3[1]]);
        assert_eq!(s3[2], 0.0);
        let fs = [0.2, 0.5];
        let t2 = Two::torque(del, fs, rinv);
        let t3 = Three::torque([del[0], del[1], 0.0], [fs[0], fs[1], 0.0], rinv);
        assert_eq!(t2, t3[2]);
        assert_eq!(t3[0].abs() + t3[1].abs(), 0.0);
    }

    #[test]
    fn unit_grains_have_unit_mass() {
        assert!((Two::mass(1.0, 4.0 / std::f64::consts::PI) - 1.0).abs() < 1e-15);
        assert!((Three::mass(1.0, 6.0 / std::f64::consts::PI) - 1.0).abs() < 1e-15);
    }
}
