//! LAMMPS `fix nve/sphere disc` (velocity Verlet for disks, I = ½ M R²):
//! `initial_integrate`: v += dt/(2m) F, x += dt v, ω += dt/(2·½ m R²) τ;
//! forces at the new x with the half-step v, ω;
//! `final_integrate`: v += dt/(2m) F, ω += dt/(2·½ m R²) τ.
//! The factors are cached per disk exactly as LAMMPS computes them (dtf/m, (dtf/0.5)/(R² m)).

/// dtf/m for mass m (LAMMPS `dtfm`), dtf = ½ dt.
#[inline]
pub fn dtfm(dt: f64, m: f64) -> f64 {
    (0.5 * dt) / m
}

/// (dtf/inertia)/(R² m) with inertia = 0.5 (LAMMPS `dtirotate`, `disc`).
#[inline]
pub fn dtirotate(dt: f64, m: f64, r: f64) -> f64 {
    ((0.5 * dt) / 0.5) / (r * r * m)
}

/// First half kick and drift.
#[allow(clippy::too_many_arguments)]
pub fn initial_integrate<const ROT: bool>(
    dt: f64,
    x: &mut [f64],
    y: &mut [f64],
    vx: &mut [f64],
    vy: &mut [f64],
    fx: &[f64],
    fy: &[f64],
    cfm: &[f64],
    omega: &mut [f64],
    torque: &[f64],
    cirot: &[f64],
) {
    let n = x.len();
    for i in 0..n {
        let d = cfm[i];
        vx[i] += d * fx[i];
        vy[i] += d * fy[i];
        x[i] += dt * vx[i];
        y[i] += dt * vy[i];
    }
    if ROT {
        for i in 0..n {
            omega[i] += cirot[i] * torque[i];
        }
    }
}

/// Second half kick.
#[allow(clippy::too_many_arguments)]
pub fn final_integrate<const ROT: bool>(
    vx: &mut [f64],
    vy: &mut [f64],
    fx: &[f64],
    fy: &[f64],
    cfm: &[f64],
    omega: &mut [f64],
    torque: &[f64],
    cirot: &[f64],
) {
    let n = vx.len();
    for i in 0..n {
        let d = cfm[i];
        vx[i] += d * fx[i];
        vy[i] += d * fy[i];
    }
    if ROT {
        for i in 0..n {
            omega[i] += cirot[i] * torque[i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn free_fall_is_exact_for_constant_force() {
        // Velocity Verlet integrates constant acceleration exactly: y(t) = -t²/2.
        let dt = 0.01;
        let (mut x, mut y, mut vx, mut vy) = (vec![0.0], vec![0.0], vec![0.0], vec![0.0]);
        let (fx, fy) = (vec![0.0], vec![-2.0]);
        let cfm = vec![dtfm(dt, 2.0)];
        let mut om = vec![0.0];
        for _ in 0..100 {
            initial_integrate::<false>(
                dt,
                &mut x,
                &mut y,
                &mut vx,
                &mut vy,
                &fx,
                &fy,
                &cfm,
                &mut om,
                &[],
                &[],
            );
            final_integrate::<false>(&mut vx, &mut vy, &fx, &fy, &cfm, &mut om, &[], &[]);
        }
        assert!((y[0] + 0.5).abs() < 1e-12, "{}", y[0]);
        assert!((vy[0] + 1.0).abs() < 1e-12);
        assert!((dtirotate(1.0, 2.0, 0.5) - 2.0).abs() < 1e-15);
    }
}
