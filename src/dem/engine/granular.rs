//! The force loop of the `pair granular` law ([`crate::dem::granular`]), used when a scene
//! asks for rolling or twisting resistance: the pair loop in the order of
//! `PairGranular::compute` (forces f_i += F, f_j −= F; torques by arm R − δ/2, then twisting,
//! then rolling), gravity, then the side wall and the floor as `fix wall/gran granular`
//! (arm R_i). `ROLL` and `TWIST` are chosen once per step; absent terms hold no history.
//! Serial only for now ([`EngineN::run`] does not split this law over threads).

use super::forces::{pair_geometry, ContactRecord};
use super::EngineN;
use crate::dem::dim::dot;
use crate::dem::granular::{
    granular_contact, torque_on_i, torque_on_j, GranularForce, GranularHistory,
};
use crate::dem::walls::{WallGeometry, WallTotal, BOTTOM};

impl<D: WallGeometry> EngineN<D> {
    pub(super) fn forces_granular<const RO: bool, const TW: bool>(&mut self, update: bool) {
        let n = self.n();
        self.fx.iter_mut().for_each(|v| *v = 0.0);
        self.fy.iter_mut().for_each(|v| *v = 0.0);
        self.fz.iter_mut().for_each(|v| *v = 0.0);
        self.torque.iter_mut().for_each(|v| *v = D::W::default());
        let law = self.granular.expect("granular law");
        if self.list.start.len() != n + 1 {
            self.rebuild();
        }
        let (mut droll, mut dtwist) = (D::V::default(), 0.0);
        let list = &mut self.list;
        let (x, y, z, rad) = (&self.x[..], &self.y[..], &self.z[..], &self.radius[..n]);
        let (vx, vy, vz) = (&self.vx[..], &self.vy[..], &self.vz[..]);
        let (fx, fy, fz) = (&mut self.fx[..], &mut self.fy[..], &mut self.fz[..]);
        let (om, tq) = (&self.omega[..], &mut self.torque[..]);
        for i in 0..n {
            let radi = rad[i];
            let omi = om[i];
            let vi = super::pos_of::<D>(vx, vy, vz, i);
            let mut fi = super::pos_of::<D>(fx, fy, fz, i);
            let mut tqi = tq[i];
            let (a, b) = (list.start[i] as usize, list.start[i + 1] as usize);
            for k in a..b {
                let j = list.nbr[k] as usize;
                let (del, rsq, radsum) = pair_geometry::<D>(x, y, z, rad, i, j);
                if rsq >= radsum * radsum {
                    if list.touch[k] {
                        list.touch[k] = false;
                        list.shear[k] = D::V::default();
                        if RO {
                            list.roll[k] = D::V::default();
                        }
                        if TW {
                            list.twist[k] = 0.0;
                        }
                    }
                    continue;
                }
                let radj = rad[j];
                let vj = super::pos_of::<D>(vx, vy, vz, j);
                let vr = D::vec(|c| vi[c] - vj[c]);
                let omj = om[j];
                list.touch[k] = true;
                let h = GranularHistory {
                    shear: &mut list.shear[k],
                    roll: if RO { &mut list.roll[k] } else { &mut droll },
                    twist: if TW { &mut list.twist[k] } else { &mut dtwist },
                };
                let c = granular_contact::<D, RO, TW>(
                    &law.pair,
                    &del,
                    rsq,
                    radsum,
                    radi * radj / radsum,
                    &vr,
                    D::wsum(radi, omi, radj, omj),
                    D::wdiff(omi, omj),
                    list.meff[k],
                    h,
                    update,
                );
                for q in 0..D::N {
                    fi[q] += c.f[q];
                }
                fx[j] -= c.f[0];
                fy[j] -= c.f[1];
                if D::N == 3 {
                    fz[j] -= c.f[2];
                }
                torque_on_i(&mut tqi, radi - 0.5 * c.delta, &c);
                torque_on_j(&mut tq[j], radj - 0.5 * c.delta, &c);
            }
            fx[i] = fi[0];
            fy[i] = fi[1];
            if D::N == 3 {
                fz[i] = fi[2];
            }
            tq[i] = tqi;
        }
        if self.flags.gravity {
            let ga = -self.g;
            let up = if D::UP == 1 {
                &mut self.fy
            } else {
                &mut self.fz
            };
            for (f, m) in up.iter_mut().zip(&self.mass) {
                *f += m * ga;
            }
        }
        self.wall_totals = Default::default();
        if self.walls.side || self.walls.bottom {
            let mut totals: [WallTotal<D>; 3] = Default::default();
            for c in 0..self.wall_cand.len() {
                let i = self.wall_cand[c] as usize;
                for (which, wc) in self
                    .granular_walls::<RO, TW>(i, update)
                    .into_iter()
                    .flatten()
                {
                    self.fx[i] += wc.f[0];
                    self.fy[i] += wc.f[1];
                    if D::N == 3 {
                        self.fz[i] += wc.f[2];
                    }
                    torque_on_i(&mut self.torque[i], self.radius[i], &wc);
                    let tot = &mut totals[which];
                    for q in 0..D::N {
                        tot.force[q] += wc.f[q];
                        tot.tangential[q] += wc.fs[q];
                    }
                    tot.contacts += 1;
                }
            }
            self.wall_totals = totals;
        }
    }

    /// The side-wall and floor contacts of grain i (side first), histories updated when
    /// `update`; a wall the grain does not touch has its histories cleared.
    fn granular_walls<const RO: bool, const TW: bool>(
        &mut self,
        i: usize,
        update: bool,
    ) -> [Option<(usize, GranularForce<D>)>; 2] {
        let law = self.granular.expect("granular law").wall;
        let w = self.walls;
        let radi = self.radius[i];
        let p = self.pos(i);
        let v = self.vel(i);
        let omi = self.omega[i];
        let (mut droll, mut dtwist) = (D::V::default(), 0.0);
        let mut out = [None, None];
        for (slot, on) in [(0usize, w.side), (1, w.bottom)] {
            if !on {
                continue;
            }
            let (del, which, reff) = if slot == 0 {
                let (d, which) = D::side_del(&p, w.width, radi);
                (d, which, D::side_reff(&p, w.width, radi))
            } else {
                (D::floor_del(&p), BOTTOM, radi)
            };
            let rsq = dot::<D>(&del, &del);
            let shear = if slot == 0 {
                &mut self.side_hist[i]
            } else {
                &mut self.floor_hist[i]
            };
            let [roll_s, roll_f] = &mut self.wall_roll;
            let [twist_s, twist_f] = &mut self.wall_twist;
            let roll = match (RO, slot) {
                (false, _) => &mut droll,
                (true, 0) => &mut roll_s[i],
                _ => &mut roll_f[i],
            };
            let twist = match (TW, slot) {
                (false, _) => &mut dtwist,
                (true, 0) => &mut twist_s[i],
                _ => &mut twist_f[i],
            };
            if rsq > radi * radi {
                *shear = D::V::default();
                *roll = D::V::default();
                *twist = 0.0;
                continue;
            }
            let c = granular_contact::<D, RO, TW>(
                &law,
                &del,
                rsq,
                radi,
                reff,
                &v,
                D::wscale(radi, omi),
                omi,
                self.mass[i],
                GranularHistory { shear, roll, twist },
                update,
            );
            out[slot] = Some((which, c));
        }
        out
    }

    /// Every contact of the current state under the `pair granular` law (history not
    /// updated), as [`EngineN::contacts`].
    pub(super) fn granular_contacts(&self) -> Vec<ContactRecord<D>> {
        let n = self.n();
        let mut list = self.list.clone();
        let (x, y, z) = (&self.x, &self.y, &self.z);
        if list.needs_rebuild(n, |i| super::pos_of::<D>(x, y, z, i)) {
            list.build(
                n,
                |i| super::pos_of::<D>(x, y, z, i),
                &self.radius,
                &self.mass,
            );
        }
        let law = self.granular.expect("granular law");
        let mut out = vec![];
        for i in 0..n {
            for k in list.start[i] as usize..list.start[i + 1] as usize {
                let j = list.nbr[k] as usize;
                let (del, rsq, radsum) = pair_geometry::<D>(x, y, z, &self.radius, i, j);
                if rsq >= radsum * radsum {
                    continue;
                }
                let (radi, radj) = (self.radius[i], self.radius[j]);
                let (vi, vj) = (self.vel(i), self.vel(j));
                let vr = D::vec(|c| vi[c] - vj[c]);
                let mut s = list.shear[k];
                let mut roll = list.roll.get(k).copied().unwrap_or_default();
                let mut twist = list.twist.get(k).copied().unwrap_or_default();
                let (wi, wj) = (self.omega[i], self.omega[j]);
                let c = self.eval_granular(
                    &law.pair,
                    &del,
                    rsq,
                    radsum,
                    radi * radj / radsum,
                    &vr,
                    D::wsum(radi, wi, radj, wj),
                    D::wdiff(wi, wj),
                    list.meff[k],
                    GranularHistory {
                        shear: &mut s,
                        roll: &mut roll,
                        twist: &mut twist,
                    },
                );
                out.push(ContactRecord {
                    i,
                    j: Some(j),
                    wall: 0,
                    fn_v: c.fn_v,
                    ft_v: c.fs,
                    shear: s,
                    overlap: c.delta,
                    del,
                });
            }
        }
        for i in 0..n {
            out.extend(self.granular_wall_contacts_of(i));
        }
        out
    }

    /// The wall contacts of grain i under the `pair granular` law (history not updated).
    pub(super) fn granular_wall_contacts_of(&self, i: usize) -> Vec<ContactRecord<D>> {
        let law = self.granular.expect("granular law").wall;
        let w = self.walls;
        let radi = self.radius[i];
        let p = self.pos(i);
        let omi = self.omega[i];
        let mut out = vec![];
        for (slot, on) in [(0usize, w.side), (1, w.bottom)] {
            if !on {
                continue;
            }
            let (del, which, reff) = if slot == 0 {
                let (d, which) = D::side_del(&p, w.width, radi);
                (d, which, D::side_reff(&p, w.width, radi))
            } else {
                (D::floor_del(&p), BOTTOM, radi)
            };
            let rsq = dot::<D>(&del, &del);
            if rsq > radi * radi {
                continue;
            }
            let mut s = if slot == 0 {
                self.side_hist[i]
            } else {
                self.floor_hist[i]
            };
            let mut roll = self.wall_roll[slot].get(i).copied().unwrap_or_default();
            let mut twist = self.wall_twist[slot].get(i).copied().unwrap_or_default();
            let c = self.eval_granular(
                &law,
                &del,
                rsq,
                radi,
                reff,
                &self.vel(i),
                D::wscale(radi, omi),
                omi,
                self.mass[i],
                GranularHistory {
                    shear: &mut s,
                    roll: &mut roll,
                    twist: &mut twist,
                },
            );
            out.push(ContactRecord {
                i,
                j: None,
                wall: which,
                fn_v: c.fn_v,
                ft_v: c.fs,
                shear: s,
                overlap: c.delta,
                del,
            });
        }
        out
    }

    /// The kernel with this engine's terms, history not updated (observers).
    #[allow(clippy::too_many_arguments)]
    fn eval_granular(
        &self,
        p: &crate::dem::granular::GranularParams,
        del: &D::V,
        rsq: f64,
        radsum: f64,
        reff: f64,
        vr: &D::V,
        wsum: D::W,
        relrot: D::W,
        meff: f64,
        h: GranularHistory<'_, D>,
    ) -> GranularForce<D> {
        macro_rules! g {
            ($r:literal, $t:literal) => {
                granular_contact::<D, $r, $t>(
                    p, del, rsq, radsum, reff, vr, wsum, relrot, meff, h, false,
                )
            };
        }
        match (self.flags.rolling, self.flags.twisting) {
            (true, true) => g!(true, true),
            (true, false) => g!(true, false),
            _ => g!(false, true),
        }
    }
}
