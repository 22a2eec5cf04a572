//! LAMMPS `fix nve/sphere` (velocity Verlet for disks with `disc`, I = ½ M R², and for
//! spheres, I = 2/5 M R²):
//! `initial_integrate`: v += dt/(2m) F, x += dt v, ω += dt/(2 I) τ;
//! forces at the new x with the half-step v, ω;
//! `final_integrate`: v += dt/(2m) F, ω += dt/(2 I) τ.
//! The factors are cached per grain exactly as LAMMPS computes them (`dtf/m`,
//! `(dtf/inertia)/(R² m)`). Each function works on one Cartesian component, so a range of
//! grains can be integrated by one thread.

use super::dim::Dim;

/// dt/(2m), as LAMMPS `dtf / rmass[i]`.
#[inline]
pub fn dtfm(dt: f64, m: f64) -> f64 {
    (0.5 * dt) / m
}

/// dt/(2 I) for I = `inertia` M R², as LAMMPS `dtfrotate / (radius*radius*rmass)` with
/// `dtfrotate = dtf / inertia`.
#[inline]
pub fn dtirotate(dt: f64, m: f64, r: f64, inertia: f64) -> f64 {
    ((0.5 * dt) / inertia) / (r * r * m)
}

/// Half kick and drift of one component: v += c F, x += dt v.
#[inline]
pub fn kick_drift(dt: f64, x: &mut [f64], v: &mut [f64], f: &[f64], cfm: &[f64]) {
    for i in 0..x.len() {
        v[i] += cfm[i] * f[i];
        x[i] += dt * v[i];
    }
}

/// Half kick of one component: v += c F.
#[inline]
pub fn kick(v: &mut [f64], f: &[f64], cfm: &[f64]) {
    for i in 0..v.len() {
        v[i] += cfm[i] * f[i];
    }
}

/// Half kick of the angular velocity: ω += c τ.
#[inline]
pub fn kick_spin<D: Dim>(omega: &mut [D::W], torque: &[D::W], cirot: &[f64]) {
    for i in 0..omega.len() {
        D::kick(&mut omega[i], cirot[i], torque[i]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn free_fall_is_exact_for_constant_force() {
        // Velocity Verlet integrates constant acceleration exactly: y(t) = -t²/2.
        let dt = 0.01;
        let (mut y, mut vy) = (vec![0.0], vec![0.0]);
        let fy = vec![-2.0];
        let cfm = vec![dtfm(dt, 2.0)];
        for _ in 0..100 {
            kick_drift(dt, &mut y, &mut vy, &fy, &cfm);
            kick(&mut vy, &fy, &cfm);
        }
        assert!((y[0] + 0.5).abs() < 1e-12, "{}", y[0]);
        assert!((vy[0] + 1.0).abs() < 1e-12);
        assert!((dtirotate(1.0, 2.0, 0.5, 0.5) - 2.0).abs() < 1e-15);
        assert!((dtirotate(1.0, 2.0, 0.5, 0.4) - 2.5).abs() < 1e-15);
    }
}
