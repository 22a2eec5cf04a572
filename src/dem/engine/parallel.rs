//! The same velocity-Verlet step on several threads, with the same bits as the serial loop.
//!
//! The serial loop sums the forces on grain p in a fixed order: first the pairs (i, p) with
//! i < p in increasing i (p's entries in earlier rows), then p's own row in increasing j;
//! then gravity, then the side wall, then the floor. Here a step is split into phases over a
//! persistent team of scoped threads, separated by spin barriers:
//!
//! 1. each thread kicks and drifts its own range of grains and checks whether one of them
//!    moved beyond skin/2;
//! 2. if any did, thread 0 rebuilds the list (the others wait);
//! 3. each thread evaluates the contacts of its own rows of the list into a per-entry buffer
//!    (force and torque factor) and updates those entries' shear history;
//! 4. each thread sums, for its own grains, the buffered entries in exactly the serial order
//!    (the transposed rows give the entries (i, p), i < p, in increasing i), adds gravity and
//!    the wall contacts, and gives the second half kick.
//!
//! Every operation on a given float is the one the serial loop does, in the same order, so the
//! result is the same for every thread count (tests compare the bytes of `final.csv`).
//! Threads write only their own grains or their own list entries between two barriers; the
//! raw pointers below are valid for the whole run because nothing is resized except by
//! thread 0 while the others wait at a barrier, after which the pointers are re-read.

use super::batch::{self, PairOut};
use super::forces::{pair_geometry, wall_kernel};
use super::{EngineN, TIMER_EVERY};
use crate::dem::contact::contact;
use crate::dem::walls::{WallGeometry, WallTotal};
use std::cell::UnsafeCell;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Instant;

/// A spinning barrier for a small team (threads ≤ cores); yields after a while so that an
/// overloaded machine does not starve the thread being waited for.
struct Barrier {
    count: AtomicUsize,
    generation: AtomicUsize,
    n: usize,
}

impl Barrier {
    fn new(n: usize) -> Self {
        Barrier {
            count: AtomicUsize::new(0),
            generation: AtomicUsize::new(0),
            n,
        }
    }

    fn wait(&self) {
        let gen = self.generation.load(Ordering::Acquire);
        if self.count.fetch_add(1, Ordering::AcqRel) + 1 == self.n {
            self.count.store(0, Ordering::Relaxed);
            self.generation.fetch_add(1, Ordering::Release);
            return;
        }
        let mut spins = 0u32;
        while self.generation.load(Ordering::Acquire) == gen {
            if spins < 4_000 {
                std::hint::spin_loop();
                spins += 1;
            } else {
                std::thread::yield_now();
            }
        }
    }
}

/// Work split: grains `grains[t]..grains[t+1]`, list rows `rows[t]..rows[t+1]`, wall
/// candidates `cands[t]..cands[t+1]` (positions in the candidate list).
#[derive(Clone, Default)]
struct Split {
    grains: Vec<usize>,
    rows: Vec<usize>,
    cands: Vec<usize>,
}

/// State shared by the team. Accessed through `UnsafeCell` under the phase discipline above.
struct Shared<D: WallGeometry> {
    eng: *mut EngineN<D>,
    ptrs: UnsafeCell<Ptrs<D>>,
    timers: UnsafeCell<[f64; 4]>,
    out: UnsafeCell<Vec<PairOut<D>>>,
    split: UnsafeCell<Split>,
    moved: Vec<AtomicBool>,
}

// SAFETY: the team accesses disjoint parts between barriers (module docs).
unsafe impl<D: WallGeometry> Sync for Shared<D> {}
unsafe impl<D: WallGeometry> Send for Shared<D> {}

fn split_evenly(n: usize, t: usize) -> Vec<usize> {
    (0..=t).map(|k| n * k / t).collect()
}

impl<D: WallGeometry> EngineN<D> {
    fn make_split(&self, t: usize) -> Split {
        let n = self.n();
        let grains = split_evenly(n, t);
        let total = self.list.nbr.len();
        let rows = (0..=t)
            .map(|k| {
                if k == t {
                    n
                } else {
                    let target = (total * k / t) as u32;
                    self.list.start[..n].partition_point(|&s| s < target)
                }
            })
            .collect();
        let cands = grains
            .iter()
            .map(|&g| self.wall_cand.partition_point(|&c| (c as usize) < g))
            .collect();
        Split {
            grains,
            rows,
            cands,
        }
    }

    /// Runs `n` steps on `self.threads` threads (forces must be ready).
    pub(super) fn run_par<const F: bool, const WF: bool, const R: bool, const DA: bool>(
        &mut self,
        steps: u64,
    ) {
        let t = self.threads;
        let n = self.n();
        if self.list.tstart.len() != n + 1 || self.needs_rebuild() {
            self.list.transpose = true;
            self.rebuild();
        }
        self.wall_parts.resize(n, Default::default());
        let split = self.make_split(t);
        let ptrs = Ptrs::of(self);
        let shared = Shared {
            eng: self as *mut EngineN<D>,
            ptrs: UnsafeCell::new(ptrs),
            timers: UnsafeCell::new([0.0; 4]),
            out: UnsafeCell::new(vec![PairOut::default(); self.list.nbr.len()]),
            split: UnsafeCell::new(split),
            moved: (0..t).map(|_| AtomicBool::new(false)).collect(),
        };
        let barrier = Barrier::new(t);
        let step0 = self.step;
        std::thread::scope(|s| {
            for id in 1..t {
                let (sh, b) = (&shared, &barrier);
                s.spawn(move || unsafe { team::<D, F, WF, R, DA>(sh, b, id, steps, step0) });
            }
            unsafe { team::<D, F, WF, R, DA>(&shared, &barrier, 0, steps, step0) };
        });
        // wall totals of the last evaluation, summed in grain order as the serial loop does
        let mut totals: [WallTotal<D>; 3] = Default::default();
        for &c in &self.wall_cand {
            for (which, part) in self.wall_parts[c as usize].iter().enumerate() {
                if part.contacts > 0 {
                    let w = if which == 0 {
                        // side-wall index as the geometry reported it (2D: left or right)
                        part.contacts - 1
                    } else {
                        crate::dem::walls::BOTTOM
                    };
                    let tot = &mut totals[w];
                    for q in 0..D::N {
                        tot.force[q] += part.force[q];
                        tot.tangential[q] += part.tangential[q];
                    }
                    tot.contacts += 1;
                }
            }
        }
        self.wall_totals = totals;
        self.step += steps;
        self.particle_steps += steps * n as u64;
        let [integrate, sync, neighbours, forces] = shared.timers.into_inner();
        self.timers.integrate += integrate;
        self.timers.sync += sync;
        self.timers.neighbours += neighbours;
        self.timers.forces += forces;
    }
}

/// One thread's share of `steps` steps.
///
/// # Safety
/// Called by every member of the team with distinct `id`s while `sh.eng` is exclusively
/// borrowed by [`EngineN::run_par`].
unsafe fn team<D: WallGeometry, const F: bool, const WF: bool, const R: bool, const DA: bool>(
    sh: &Shared<D>,
    b: &Barrier,
    id: usize,
    steps: u64,
    step0: u64,
) {
    let e = sh.eng;
    for s in 0..steps {
        let timed = id == 0 && (step0 + s).is_multiple_of(TIMER_EVERY);
        let t0 = timed.then(Instant::now);
        // phase 1: own grains' first half step, and the skin check
        let (g0, g1) = {
            let sp = &*sh.split.get();
            (sp.grains[id], sp.grains[id + 1])
        };
        {
            let eng = &*e;
            let dt = eng.dt;
            let p = &*sh.ptrs.get();
            for i in g0..g1 {
                let c = *p.cfm.add(i);
                for k in 0..D::N {
                    let v = p.v[k].add(i);
                    *v += c * *p.f[k].add(i);
                    *p.x[k].add(i) += dt * *v;
                }
                if R {
                    D::kick(&mut *p.omega.add(i), *p.cirot.add(i), *p.torque.add(i));
                }
            }
            let moved = eng
                .list
                .moved_beyond_skin(g0..g1, |i| D::vec(|k| *p.x[k].add(i)));
            sh.moved[id].store(moved, Ordering::Relaxed);
        }
        let t1 = timed.then(Instant::now);
        b.wait();
        let t2 = timed.then(Instant::now);
        // phase 2: rebuild if any grain moved too far
        if sh.moved.iter().any(|m| m.load(Ordering::Relaxed)) {
            b.wait(); // everyone has read the flags
            if id == 0 {
                let eng = &mut *e;
                eng.rebuild();
                let out = &mut *sh.out.get();
                out.clear();
                out.resize(eng.list.nbr.len(), PairOut::default());
                *sh.split.get() = eng.make_split(eng.threads);
                *sh.ptrs.get() = Ptrs::of(eng);
            }
            b.wait();
        }
        let t3 = timed.then(Instant::now);
        // phase 3: own rows' contacts into the entry buffer
        {
            let eng = &*e;
            let p = &*sh.ptrs.get();
            let sp = &*sh.split.get();
            let (r0, r1) = (sp.rows[id], sp.rows[id + 1]);
            let list = &eng.list;
            let out = (*sh.out.get()).as_mut_ptr();
            let (shear, touch) = (p.shear, p.touch);
            let n = eng.n();
            let x = std::slice::from_raw_parts(p.x[0], n);
            let y = std::slice::from_raw_parts(p.x[1], n);
            let z = if D::N == 3 {
                std::slice::from_raw_parts(p.x[2], n)
            } else {
                &[][..]
            };
            let (np, tp) = (eng.normal, eng.tangential);
            let mut dummy = D::V::default();
            let lanes = (D::N == 3 && F && R && DA)
                .then(|| eng.kernel.lanes())
                .flatten();
            if let Some(lanes) = lanes {
                let rows = batch::Rows::<D> {
                    x: [x, y, z],
                    v: p.slices(&p.v, n),
                    omega: std::slice::from_raw_parts(p.omega, n),
                    radius: &eng.radius,
                    start: &list.start,
                    nbr: &list.nbr,
                    meff: &list.meff,
                    shear,
                    touch,
                    out,
                    sum: None,
                };
                batch::rows_into(&rows, &np, &tp, r0..r1, true, lanes);
            }
            for i in (r0..r1).filter(|_| lanes.is_none()) {
                let radi = eng.radius[i];
                let vi = D::vec(|k| *p.v[k].add(i));
                let omi = if R { *p.omega.add(i) } else { D::W::default() };
                for k in list.start[i] as usize..list.start[i + 1] as usize {
                    let j = list.nbr[k] as usize;
                    let (del, rsq, radsum) = pair_geometry::<D>(x, y, z, &eng.radius, i, j);
                    let o = &mut *out.add(k);
                    if rsq >= radsum * radsum {
                        if F && *touch.add(k) {
                            *touch.add(k) = false;
                            *shear.add(k) = D::V::default();
                        }
                        o.active = false;
                        continue;
                    }
                    let vj = D::vec(|c| *p.v[c].add(j));
                    let vr = D::vec(|c| vi[c] - vj[c]);
                    let wsum = if R {
                        D::wsum(radi, omi, eng.radius[j], *p.omega.add(j))
                    } else {
                        D::W::default()
                    };
                    let hist = if F {
                        *touch.add(k) = true;
                        &mut *shear.add(k)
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
                        hist,
                        true,
                    );
                    *o = PairOut {
                        f: c.f,
                        tor: c.tor,
                        active: true,
                    };
                }
            }
        }
        let t4 = timed.then(Instant::now);
        b.wait();
        let t5 = timed.then(Instant::now);
        // phase 4: own grains' sums in the serial order, gravity, walls, second half kick
        {
            let eng = &*e;
            let p = &*sh.ptrs.get();
            let sp = &*sh.split.get();
            let list = &eng.list;
            let out = &*sh.out.get();
            for i in g0..g1 {
                let radi = eng.radius[i];
                let mut f = D::V::default();
                let mut tq = D::W::default();
                for &k in &list.tentry[list.tstart[i] as usize..list.tstart[i + 1] as usize] {
                    let o = &out[k as usize];
                    if o.active {
                        for q in 0..D::N {
                            f[q] -= o.f[q];
                        }
                        if R {
                            D::sub_torque(&mut tq, radi, o.tor);
                        }
                    }
                }
                for o in &out[list.start[i] as usize..list.start[i + 1] as usize] {
                    if o.active {
                        for q in 0..D::N {
                            f[q] += o.f[q];
                        }
                        if R {
                            D::sub_torque(&mut tq, radi, o.tor);
                        }
                    }
                }
                if eng.flags.gravity {
                    f[D::UP] += eng.mass[i] * -eng.g;
                }
                for k in 0..D::N {
                    *p.f[k].add(i) = f[k];
                }
                if R {
                    *p.torque.add(i) = tq;
                }
            }
            let wall_lanes = (D::N == 3 && WF && R && DA)
                .then(|| eng.kernel.lanes())
                .flatten();
            if let (true, Some(lanes)) = (eng.walls.side || eng.walls.bottom, wall_lanes) {
                let parts = p.wall_parts;
                let n = eng.n();
                let rows = batch::WallRows::<D> {
                    x: p.slices(&p.x, n),
                    v: p.slices(&p.v, n),
                    omega: std::slice::from_raw_parts(p.omega, n),
                    radius: &eng.radius,
                    mass: &eng.mass,
                    cand: &eng.wall_cand,
                    walls: eng.walls,
                    side_hist: p.side_hist,
                    floor_hist: p.floor_hist,
                };
                let (c0, c1) = (sp.cands[id], sp.cands[id + 1]);
                for c in c0..c1 {
                    *parts.add(eng.wall_cand[c] as usize) = Default::default();
                }
                batch::walls_into(
                    &rows,
                    &eng.normal,
                    &eng.tangential_wall,
                    c0..c1,
                    true,
                    lanes,
                    |h| {
                        for k in 0..D::N {
                            *p.f[k].add(h.i) += h.f[k];
                        }
                        D::sub_torque(&mut *p.torque.add(h.i), eng.radius[h.i], D::from_w3(h.tor));
                        // side slot: contacts = 1 + wall index (2D left/right), floor: 1
                        (*parts.add(h.i))[h.slot] = WallTotal {
                            force: D::vec(|k| h.f[k]),
                            tangential: D::vec(|k| h.fs[k]),
                            contacts: if h.slot == 0 { h.which + 1 } else { 1 },
                        };
                    },
                );
            } else if eng.walls.side || eng.walls.bottom {
                let parts = p.wall_parts;
                for c in sp.cands[id]..sp.cands[id + 1] {
                    let i = eng.wall_cand[c] as usize;
                    let (mut d1, mut d2) = (D::V::default(), D::V::default());
                    let (shist, fhist) = if WF {
                        (&mut *p.side_hist.add(i), &mut *p.floor_hist.add(i))
                    } else {
                        (&mut d1, &mut d2)
                    };
                    let omi = if R { *p.omega.add(i) } else { D::W::default() };
                    let pos = D::vec(|k| *p.x[k].add(i));
                    let vel = D::vec(|k| *p.v[k].add(i));
                    let cs = wall_kernel::<D, WF, R, DA>(
                        &eng.normal,
                        &eng.tangential_wall,
                        &eng.walls,
                        eng.radius[i],
                        &pos,
                        &vel,
                        omi,
                        eng.mass[i],
                        shist,
                        fhist,
                        true,
                    );
                    let mut rec: [WallTotal<D>; 2] = Default::default();
                    for (slot, c) in cs.into_iter().enumerate() {
                        if let Some((which, c)) = c {
                            for k in 0..D::N {
                                *p.f[k].add(i) += c.f[k];
                            }
                            if R {
                                D::sub_torque(&mut *p.torque.add(i), eng.radius[i], c.tor);
                            }
                            // side slot: contacts = 1 + wall index (2D left/right), floor: 1
                            rec[slot] = WallTotal {
                                force: c.f,
                                tangential: c.fs,
                                contacts: if slot == 0 { which + 1 } else { 1 },
                            };
                        }
                    }
                    *parts.add(i) = rec;
                }
            }
            for i in g0..g1 {
                let c = *p.cfm.add(i);
                for k in 0..D::N {
                    *p.v[k].add(i) += c * *p.f[k].add(i);
                }
                if R {
                    D::kick(&mut *p.omega.add(i), *p.cirot.add(i), *p.torque.add(i));
                }
            }
        }
        if let (Some(t0), Some(t1), Some(t2), Some(t3), Some(t4), Some(t5)) =
            (t0, t1, t2, t3, t4, t5)
        {
            // only thread 0 times, into its own accumulators
            let tm = &mut *sh.timers.get();
            let k = TIMER_EVERY as f64;
            let t6 = Instant::now();
            tm[0] += k * (t1 - t0).as_secs_f64();
            tm[1] += k * ((t2 - t1).as_secs_f64() + (t5 - t4).as_secs_f64());
            tm[2] += k * (t3 - t2).as_secs_f64();
            tm[3] += k * ((t4 - t3).as_secs_f64() + (t6 - t5).as_secs_f64());
        }
    }
    b.wait();
}

/// Raw pointers to the per-grain arrays of an engine (re-read after every rebuild).
struct Ptrs<D: WallGeometry> {
    x: [*mut f64; 3],
    v: [*mut f64; 3],
    f: [*mut f64; 3],
    omega: *mut D::W,
    torque: *mut D::W,
    cfm: *const f64,
    cirot: *const f64,
    side_hist: *mut D::V,
    floor_hist: *mut D::V,
    wall_parts: *mut [WallTotal<D>; 2],
    shear: *mut D::V,
    touch: *mut bool,
}

impl<D: WallGeometry> Ptrs<D> {
    /// The three component arrays behind `c` (positions or velocities) as slices of `n`.
    ///
    /// # Safety
    /// The arrays have `n` entries, and no thread writes them while the slices are used.
    unsafe fn slices<'a>(&self, c: &[*mut f64; 3], n: usize) -> [&'a [f64]; 3] {
        c.map(|a| std::slice::from_raw_parts(a as *const f64, n))
    }

    /// Pointers into the engine's buffers, taken with exclusive access.
    fn of(eng: &mut EngineN<D>) -> Self {
        Ptrs {
            x: [eng.x.as_mut_ptr(), eng.y.as_mut_ptr(), eng.z.as_mut_ptr()],
            v: [
                eng.vx.as_mut_ptr(),
                eng.vy.as_mut_ptr(),
                eng.vz.as_mut_ptr(),
            ],
            f: [
                eng.fx.as_mut_ptr(),
                eng.fy.as_mut_ptr(),
                eng.fz.as_mut_ptr(),
            ],
            omega: eng.omega.as_mut_ptr(),
            torque: eng.torque.as_mut_ptr(),
            cfm: eng.cfm.as_ptr(),
            cirot: eng.cirot.as_ptr(),
            side_hist: eng.side_hist.as_mut_ptr(),
            floor_hist: eng.floor_hist.as_mut_ptr(),
            wall_parts: eng.wall_parts.as_mut_ptr(),
            shear: eng.list.shear.as_mut_ptr(),
            touch: eng.list.touch.as_mut_ptr(),
        }
    }
}
