//! Force evaluation: the pair loop over the neighbour list, gravity and the walls, all through
//! the one contact kernel ([`crate::dem::contact::contact`]), and the contact visitor that the
//! observers use ([`EngineN::contacts`]): the same geometry ([`pair_geometry`],
//! [`WallGeometry`]) and the same kernel, evaluated without updating any history.

use super::{batch, pos_of, EngineN};
use crate::dem::contact::{contact, ContactForce, NormalParams};
use crate::dem::dim::{dot, Dim};
use crate::dem::tangential::TangentialParams;
use crate::dem::walls::{WallGeometry, WallTotal, Walls, BOTTOM};

/// One contact of a state, evaluated as in the force loop (history not updated).
#[derive(Debug, Clone, Copy)]
pub struct ContactRecord<D: Dim> {
    /// Grain i.
    pub i: usize,
    /// Grain j, or `None` for a wall.
    pub j: Option<usize>,
    /// Wall index (walls::LEFT/RIGHT/BOTTOM in 2D, SIDE/BOTTOM in 3D) when `j` is `None`.
    pub wall: usize,
    /// Normal force on i.
    pub fn_v: D::V,
    /// Tangential force on i.
    pub ft_v: D::V,
    /// Shear history.
    pub shear: D::V,
    /// Overlap R_i + R_j − r (walls: R_i − r).
    pub overlap: f64,
    /// Separation d = x_i − x_j (walls: from the contact point).
    pub del: D::V,
}

/// Separation, squared distance and radius sum of the pair (i, j).
#[inline(always)]
pub(crate) fn pair_geometry<D: Dim>(
    x: &[f64],
    y: &[f64],
    z: &[f64],
    rad: &[f64],
    i: usize,
    j: usize,
) -> (D::V, f64, f64) {
    assert!(i < rad.len() && j < rad.len());
    // SAFETY: i, j < n checked above; x, y (and z in 3D) have n entries (engine invariant).
    let (pi, pj) = unsafe { (pos_at::<D>(x, y, z, i), pos_at::<D>(x, y, z, j)) };
    let del = D::vec(|k| pi[k] - pj[k]);
    (del, dot::<D>(&del, &del), rad[i] + rad[j])
}

/// Component vector of grain i without bounds checks (the hot loops).
///
/// # Safety
/// `i` must be below the length of `x`, `y` and, in 3D, `z`.
#[inline(always)]
pub(crate) unsafe fn pos_at<D: Dim>(x: &[f64], y: &[f64], z: &[f64], i: usize) -> D::V {
    D::vec(|k| match k {
        0 => *x.get_unchecked(i),
        1 => *y.get_unchecked(i),
        _ => *z.get_unchecked(i),
    })
}

/// The kernel with its switches taken from runtime flags (observers; not the hot loop).
#[allow(clippy::too_many_arguments)]
pub(crate) fn eval<D: Dim>(
    fric: bool,
    rot: bool,
    damp: bool,
    np: &NormalParams,
    tp: &TangentialParams,
    del: &D::V,
    rsq: f64,
    radsum: f64,
    vr: &D::V,
    wsum: D::W,
    meff: f64,
    s: &mut D::V,
) -> ContactForce<D> {
    macro_rules! c {
        ($a:literal, $b:literal, $c:literal) => {
            contact::<D, $a, $b, $c>(np, tp, del, rsq, radsum, vr, wsum, meff, s, false)
        };
    }
    match (fric, rot, damp) {
        (false, false, false) => c!(false, false, false),
        (false, false, true) => c!(false, false, true),
        (false, true, false) => c!(false, true, false),
        (false, true, true) => c!(false, true, true),
        (true, false, false) => c!(true, false, false),
        (true, false, true) => c!(true, false, true),
        (true, true, false) => c!(true, true, false),
        (true, true, true) => c!(true, true, true),
    }
}

/// The side-wall and floor contacts of one grain at `p` (side first, then floor, as the
/// fixes are defined in LAMMPS decks); the caller adds the forces in that order.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn wall_kernel<D: WallGeometry, const WF: bool, const R: bool, const DA: bool>(
    np: &NormalParams,
    tp: &TangentialParams,
    w: &Walls,
    radi: f64,
    p: &D::V,
    v: &D::V,
    omi: D::W,
    mi: f64,
    side_hist: &mut D::V,
    floor_hist: &mut D::V,
    update: bool,
) -> [Option<(usize, ContactForce<D>)>; 2] {
    let mut out = [None, None];
    for (slot, wall) in [(0usize, w.side), (1, w.bottom)] {
        if !wall {
            continue;
        }
        let (del, which) = if slot == 0 {
            D::side_del(p, w.width, radi)
        } else {
            (D::floor_del(p), BOTTOM)
        };
        let rsq = dot::<D>(&del, &del);
        let hist = if slot == 0 {
            &mut *side_hist
        } else {
            &mut *floor_hist
        };
        if rsq > radi * radi {
            if WF && *hist != D::V::default() {
                *hist = D::V::default();
            }
            continue;
        }
        let wsum = if R {
            D::wscale(radi, omi)
        } else {
            D::W::default()
        };
        let c = contact::<D, WF, R, DA>(np, tp, &del, rsq, radi, v, wsum, mi, hist, update);
        out[slot] = Some((which, c));
    }
    out
}

impl<D: WallGeometry> EngineN<D> {
    pub(super) fn forces_impl<const F: bool, const WF: bool, const R: bool, const DA: bool>(
        &mut self,
        update: bool,
    ) {
        let n = self.n();
        self.fx.iter_mut().for_each(|v| *v = 0.0);
        self.fy.iter_mut().for_each(|v| *v = 0.0);
        self.fz.iter_mut().for_each(|v| *v = 0.0);
        if R {
            self.torque.iter_mut().for_each(|v| *v = D::W::default());
        }
        let np = self.normal;
        let tp = self.tangential;
        let mut dummy = D::V::default();
        if self.list.start.len() != n + 1 {
            self.rebuild();
        }
        let list = &mut self.list;
        let (x, y, z, rad) = (&self.x[..], &self.y[..], &self.z[..], &self.radius[..n]);
        let (vx, vy, vz) = (&self.vx[..], &self.vy[..], &self.vz[..]);
        let (fx, fy, fz) = (&mut self.fx[..], &mut self.fy[..], &mut self.fz[..]);
        let (om, tq) = (&self.omega[..], &mut self.torque[..]);
        assert!(!R || (om.len() == n && tq.len() == n));
        assert!(x.len() == n && y.len() == n && (D::N == 2 || z.len() == n));
        assert!(vx.len() == n && vy.len() == n && (D::N == 2 || vz.len() == n));
        if let (3, true, true, true, Some(lanes)) = (D::N, F, R, DA, self.kernel.lanes()) {
            let rows = batch::Rows::<D> {
                x: [x, y, z],
                v: [vx, vy, vz],
                omega: om,
                radius: rad,
                start: &list.start,
                nbr: &list.nbr,
                meff: &list.meff,
                shear: list.shear.as_mut_ptr(),
                touch: list.touch.as_mut_ptr(),
                out: std::ptr::null_mut(),
                sum: Some(batch::Sums {
                    f: [fx.as_mut_ptr(), fy.as_mut_ptr(), fz.as_mut_ptr()],
                    torque: tq.as_mut_ptr(),
                }),
            };
            assert!(list.shear.len() == list.nbr.len() && list.touch.len() == list.nbr.len());
            assert!(list.start.len() == n + 1 && list.meff.len() == list.nbr.len());
            assert!(fz.len() == n && tq.len() == n);
            // SAFETY: the list arrays have one entry per list entry and the grain arrays n
            // (asserted), the neighbours are below n (list invariant); one thread.
            unsafe { batch::rows_into(&rows, &np, &tp, 0..n, update, lanes) };
        } else {
            for i in 0..n {
                let radi = rad[i];
                let omi = if R { om[i] } else { D::W::default() };
                let vi = pos_of::<D>(vx, vy, vz, i);
                let mut fi = pos_of::<D>(fx, fy, fz, i);
                let mut tqi = if R { tq[i] } else { D::W::default() };
                let (a, b) = (list.start[i] as usize, list.start[i + 1] as usize);
                for k in a..b {
                    let j = list.nbr[k] as usize;
                    let (del, rsq, radsum) = pair_geometry::<D>(x, y, z, rad, i, j);
                    if rsq >= radsum * radsum {
                        if F && list.touch[k] {
                            list.touch[k] = false;
                            list.shear[k] = D::V::default();
                        }
                        continue;
                    }
                    // SAFETY: j < n (checked in pair_geometry); the velocity arrays have n entries.
                    let vj = unsafe { pos_at::<D>(vx, vy, vz, j) };
                    let vr = D::vec(|c| vi[c] - vj[c]);
                    let wsum = if R {
                        D::wsum(radi, omi, rad[j], om[j])
                    } else {
                        D::W::default()
                    };
                    let shear = if F {
                        list.touch[k] = true;
                        &mut list.shear[k]
                    } else {
                        &mut dummy
                    };
                    let c = contact::<D, F, R, DA>(
                        &np,
                        &tp,
                        &del,
                        rsq,
                        radsum,
                        &vr,
                        wsum,
                        list.meff[k],
                        shear,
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
                    if R {
                        D::sub_torque(&mut tqi, radi, c.tor);
                        D::sub_torque(&mut tq[j], rad[j], c.tor);
                    }
                }
                fx[i] = fi[0];
                fy[i] = fi[1];
                if D::N == 3 {
                    fz[i] = fi[2];
                }
                if R {
                    tq[i] = tqi;
                }
            }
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
        if (self.walls.side || self.walls.bottom)
            && D::N == 3
            && WF
            && R
            && DA
            && self.kernel.lanes().is_some()
        {
            let mut totals: [WallTotal<D>; 3] = Default::default();
            let n = self.n();
            let rows = batch::WallRows::<D> {
                x: [&self.x, &self.y, &self.z],
                v: [&self.vx, &self.vy, &self.vz],
                omega: &self.omega,
                radius: &self.radius,
                mass: &self.mass,
                cand: &self.wall_cand,
                walls: self.walls,
                side_hist: self.side_hist.as_mut_ptr(),
                floor_hist: self.floor_hist.as_mut_ptr(),
            };
            assert!(self.x.len() == n && self.z.len() == n && self.vz.len() == n);
            assert!(self.omega.len() == n && self.mass.len() == n);
            assert!(self.side_hist.len() == n && self.floor_hist.len() == n);
            assert!(self.wall_cand.iter().all(|&i| (i as usize) < n));
            let (fx, fy, fz) = (&mut self.fx, &mut self.fy, &mut self.fz);
            let (tq, rad) = (&mut self.torque, &self.radius);
            let tpw = self.tangential_wall;
            let lanes = self.kernel.lanes().unwrap_or(batch::Lanes::Baseline);
            // SAFETY: the candidates and the arrays are checked above; one thread.
            unsafe {
                batch::walls_into(&rows, &np, &tpw, 0..rows.cand.len(), update, lanes, |h| {
                    fx[h.i] += h.f[0];
                    fy[h.i] += h.f[1];
                    fz[h.i] += h.f[2];
                    D::sub_torque(&mut tq[h.i], rad[h.i], D::from_w3(h.tor));
                    let tot = &mut totals[h.which];
                    for q in 0..D::N {
                        tot.force[q] += h.f[q];
                        tot.tangential[q] += h.fs[q];
                    }
                    tot.contacts += 1;
                })
            };
            self.wall_totals = totals;
        } else if self.walls.side || self.walls.bottom {
            let mut totals: [WallTotal<D>; 3] = Default::default();
            for c in 0..self.wall_cand.len() {
                let i = self.wall_cand[c] as usize;
                let parts = self.wall_forces::<WF, R, DA>(i, update);
                for (which, t) in parts.into_iter().flatten() {
                    let tot = &mut totals[which];
                    for q in 0..D::N {
                        tot.force[q] += t.force[q];
                        tot.tangential[q] += t.tangential[q];
                    }
                    tot.contacts += 1;
                }
            }
            self.wall_totals = totals;
        }
    }

    /// The side-wall and floor contacts of grain i: adds their forces and torques to grain i
    /// and returns each contact's (wall index, force, tangential force).
    #[inline(always)]
    pub(super) fn wall_forces<const WF: bool, const R: bool, const DA: bool>(
        &mut self,
        i: usize,
        update: bool,
    ) -> [Option<(usize, WallTotal<D>)>; 2] {
        let (mut d1, mut d2) = (D::V::default(), D::V::default());
        let (sh, fh) = if WF {
            (&mut self.side_hist[i], &mut self.floor_hist[i])
        } else {
            (&mut d1, &mut d2)
        };
        let omi = if R { self.omega[i] } else { D::W::default() };
        let p = pos_of::<D>(&self.x, &self.y, &self.z, i);
        let v = pos_of::<D>(&self.vx, &self.vy, &self.vz, i);
        let cs = wall_kernel::<D, WF, R, DA>(
            &self.normal,
            &self.tangential_wall,
            &self.walls,
            self.radius[i],
            &p,
            &v,
            omi,
            self.mass[i],
            sh,
            fh,
            update,
        );
        let mut out = [None, None];
        for (slot, c) in cs.into_iter().enumerate() {
            if let Some((which, c)) = c {
                self.fx[i] += c.f[0];
                self.fy[i] += c.f[1];
                if D::N == 3 {
                    self.fz[i] += c.f[2];
                }
                if R {
                    D::sub_torque(&mut self.torque[i], self.radius[i], c.tor);
                }
                out[slot] = Some((
                    which,
                    WallTotal {
                        force: c.f,
                        tangential: c.fs,
                        contacts: 1,
                    },
                ));
            }
        }
        out
    }

    /// Every contact of the current state with its forces and history, from the same geometry
    /// and kernel as the force loop (history not updated).
    pub fn contacts(&self) -> Vec<ContactRecord<D>> {
        if self.flags.granular() {
            return self.granular_contacts();
        }
        let mut out = vec![];
        let fl = self.flags;
        let n = self.n();
        let mut list = self.list.clone();
        let (x, y, z) = (&self.x, &self.y, &self.z);
        if list.needs_rebuild(n, |i| pos_of::<D>(x, y, z, i)) {
            list.build(n, |i| pos_of::<D>(x, y, z, i), &self.radius, &self.mass);
        }
        for i in 0..n {
            for k in list.start[i] as usize..list.start[i + 1] as usize {
                let j = list.nbr[k] as usize;
                let (del, rsq, radsum) = pair_geometry::<D>(x, y, z, &self.radius, i, j);
                if rsq >= radsum * radsum {
                    continue;
                }
                let meff = self.mass[i] * self.mass[j] / (self.mass[i] + self.mass[j]);
                let wsum = if fl.rotation {
                    D::wsum(self.radius[i], self.omega[i], self.radius[j], self.omega[j])
                } else {
                    D::W::default()
                };
                let (vi, vj) = (self.vel(i), self.vel(j));
                let vr = D::vec(|c| vi[c] - vj[c]);
                let mut s = if fl.friction {
                    list.shear[k]
                } else {
                    D::V::default()
                };
                let c = eval::<D>(
                    fl.friction,
                    fl.rotation,
                    fl.damping,
                    &self.normal,
                    &self.tangential,
                    &del,
                    rsq,
                    radsum,
                    &vr,
                    wsum,
                    meff,
                    &mut s,
                );
                out.push(ContactRecord {
                    i,
                    j: Some(j),
                    wall: 0,
                    fn_v: D::vec(|q| del[q] * c.ccel),
                    ft_v: c.fs,
                    shear: s,
                    overlap: radsum - rsq.sqrt(),
                    del,
                });
            }
        }
        for i in 0..n {
            out.extend(self.wall_contacts_of(i));
        }
        out
    }

    /// The wall contacts of grain i (as [`EngineN::contacts`]).
    pub fn wall_contacts_of(&self, i: usize) -> Vec<ContactRecord<D>> {
        if self.flags.granular() {
            return self.granular_wall_contacts_of(i);
        }
        let fl = self.flags;
        let w = self.walls;
        let radi = self.radius[i];
        let p = self.pos(i);
        let mut out = vec![];
        for (slot, wall) in [(0usize, w.side), (1, w.bottom)] {
            if !wall {
                continue;
            }
            let (del, which) = if slot == 0 {
                D::side_del(&p, w.width, radi)
            } else {
                (D::floor_del(&p), BOTTOM)
            };
            let rsq = dot::<D>(&del, &del);
            if rsq > radi * radi {
                continue;
            }
            let mut s = if !fl.wall_friction {
                D::V::default()
            } else if slot == 0 {
                self.side_hist[i]
            } else {
                self.floor_hist[i]
            };
            let wsum = if fl.rotation {
                D::wscale(radi, self.omega[i])
            } else {
                D::W::default()
            };
            let c = eval::<D>(
                fl.wall_friction,
                fl.rotation,
                fl.damping,
                &self.normal,
                &self.tangential_wall,
                &del,
                rsq,
                radi,
                &self.vel(i),
                wsum,
                self.mass[i],
                &mut s,
            );
            out.push(ContactRecord {
                i,
                j: None,
                wall: which,
                fn_v: D::vec(|q| del[q] * c.ccel),
                ft_v: c.fs,
                shear: s,
                overlap: radi - rsq.sqrt(),
                del,
            });
        }
        out
    }
}
