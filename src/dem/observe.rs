//! Observers of an engine's state: kinetic energy, net forces, weight, pile top, and the safety
//! check (NaN, escaped grains, runaway energy). Contacts are listed by the contact visitor
//! [`crate::dem::engine::EngineN::contacts`], which shares the force loop's geometry and kernel.

use super::dim::dot;
use super::engine::EngineN;
use super::walls::WallGeometry;
use crate::error::{Error, Result};

impl<D: WallGeometry> EngineN<D> {
    /// Total kinetic energy ½mv² + ½Iω² (I = ½mR² for disks, 2/5 mR² for spheres) \[Mgσ\].
    pub fn kinetic_energy(&self) -> f64 {
        let mut ke = 0.0;
        for i in 0..self.n() {
            let v = self.vel(i);
            ke += 0.5 * self.mass[i] * dot::<D>(&v, &v);
            if self.flags.rotation {
                let inertia = D::INERTIA * self.mass[i] * self.radius[i] * self.radius[i];
                ke += D::rot_ke(inertia, self.omega[i]);
            }
        }
        ke
    }

    /// Translational kinetic energy ½mv² summed over grains \[Mgσ\] (LAMMPS `compute ke`).
    pub fn translational_ke(&self) -> f64 {
        (0..self.n())
            .map(|i| {
                let v = self.vel(i);
                0.5 * self.mass[i] * dot::<D>(&v, &v)
            })
            .sum()
    }

    /// Rotational kinetic energy ½Iω² summed over grains (0 when rotation is off) \[Mgσ\].
    pub fn rotational_ke(&self) -> f64 {
        if !self.flags.rotation {
            return 0.0;
        }
        (0..self.n()).map(|i| self.grain_rotational_ke(i)).sum()
    }

    /// ½Iω² of grain i \[Mgσ\].
    pub fn grain_rotational_ke(&self, i: usize) -> f64 {
        let inertia = D::INERTIA * self.mass[i] * self.radius[i] * self.radius[i];
        D::rot_ke(inertia, self.omega[i])
    }

    /// Net-force and net-torque imbalance of grain i against its weight: |F_i|/(m_i g) and
    /// |T_i|/(m_i g R_i), with F_i the total force (contacts, walls and gravity) and T_i the
    /// total torque of the last evaluation. Both are 0 for a grain at rest in static
    /// equilibrium; a grain in free fall has |F_i|/(m_i g) = 1.
    pub fn imbalance(&self, i: usize) -> (f64, f64) {
        let w = self.mass[i] * self.g;
        let f = self.force(i);
        let fr = dot::<D>(&f, &f).sqrt() / w;
        let tr = if self.flags.rotation {
            D::wsq(self.torque[i]).sqrt() / (w * self.radius[i])
        } else {
            0.0
        };
        (fr, tr)
    }

    /// Largest force and torque imbalance over the grains ([`EngineN::imbalance`]); (0, 0)
    /// for an empty pile.
    pub fn max_imbalance(&self) -> (f64, f64) {
        (0..self.n()).fold((0.0, 0.0), |(a, b), i| {
            let (f, t) = self.imbalance(i);
            (f64::max(a, f), f64::max(b, t))
        })
    }

    /// Largest |net force| on a grain \[Mg\].
    pub fn max_net_force(&self) -> f64 {
        let mut m: f64 = 0.0;
        for i in 0..self.n() {
            let f = self.force(i);
            m = m.max(dot::<D>(&f, &f).sqrt());
        }
        m
    }

    /// Total weight \[Mg\].
    pub fn weight(&self) -> f64 {
        self.mass.iter().sum::<f64>() * self.g
    }

    /// Pile top: max(height + R) over grains (0 when empty) \[σ\].
    pub fn top(&self) -> f64 {
        (0..self.n())
            .map(|i| self.up(i) + self.radius[i])
            .fold(0.0, f64::max)
    }

    /// Safety check: finite state, no escaped grain, kinetic energy per grain below the limit.
    pub fn check(&self, max_ke_per_disk: f64, escape_height: f64) -> Result<()> {
        let w = self.walls;
        for i in 0..self.n() {
            let (p, v, r) = (self.pos(i), self.vel(i), self.radius[i]);
            let finite = (0..D::N).all(|k| p[k].is_finite() && v[k].is_finite());
            if !finite {
                return Err(Error::runtime(format!(
                    "step {}: grain {i} has a non-finite position or velocity (NaN): the time step is too large or the scene is unstable",
                    self.step
                )));
            }
            let far = (0..D::N).any(|k| p[k].abs() > 1e6);
            if D::outside(&p, &w, r) || self.up(i).abs() > escape_height || far {
                return Err(Error::runtime(format!(
                    "step {}: grain {i} escaped the container at {:?}; lower dt or check the initial overlaps",
                    self.step,
                    p.as_ref().iter().map(|c| (c * 1e4).round() / 1e4).collect::<Vec<_>>()
                )));
            }
        }
        let n = self.n().max(1) as f64;
        let ke = self.kinetic_energy();
        if ke.is_nan() || ke / n > max_ke_per_disk {
            return Err(Error::runtime(format!(
                "step {}: runaway kinetic energy {ke:.4e} ({:.4e} per grain > safety.max_ke_per_disk = {max_ke_per_disk})",
                self.step,
                ke / n
            )));
        }
        Ok(())
    }
}

/// Kinetic energy per grain helper for protocols.
pub fn ke_per_grain<D: WallGeometry>(e: &EngineN<D>) -> f64 {
    e.kinetic_energy() / e.n().max(1) as f64
}
