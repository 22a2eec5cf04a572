//! The contacts of 3D scenes with friction, rotation and damping (every deposition), in
//! blocks: the pair loop and the wall loop gather up to 64 touching contacts, evaluate them in
//! one branch-free loop that the compiler turns into SIMD instructions (eight doubles at a
//! time with AVX-512, four with AVX2, detected at run time; on a CPU with neither the engine
//! keeps the one-at-a-time loop, which beats two-lane SSE2 blocks: `benches/contact_kernel.rs`),
//! and scatter the results: the history back to its entry, the forces into the grains' sums in
//! the order of the one-at-a-time loop (or, on the threaded step, into the per-entry buffer).
//!
//! Every contact goes through the operations of [`crate::dem::contact::contact`] in its
//! order (no fused multiply-add, no reassociation; the two outcomes of the Coulomb cap are
//! both computed and one is selected, as the scalar branch would choose), so forces, torques
//! and histories have the scalar kernel's bits, which keep LAMMPS's to round-off. The test
//! `lane_kernel_gives_scalar_bits` compares the two bit for bit in every branch of the law.

use crate::dem::contact::NormalParams;
use crate::dem::dim::Dim;
use crate::dem::tangential::TangentialParams;
use crate::dem::walls::{WallGeometry, Walls, BOTTOM};

thread_local! {
    /// Each thread's block (the serial step and every thread of the team).
    static BLOCK_BUF: std::cell::RefCell<Box<Block>> = std::cell::RefCell::new(Block::new());
    /// Each thread's wall contacts of the last call.
    static WALL_HITS: std::cell::RefCell<Vec<WallHit>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Contacts per block: gathered, evaluated in one vectorisable loop, scattered.
const BLOCK: usize = 64;

type B = [f64; BLOCK];

/// One list entry's contribution: force on i (j gets −f) and the torque factor.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct PairOut<D: Dim> {
    pub f: D::V,
    pub tor: D::W,
    pub active: bool,
}

/// A block of contacts, one array per quantity (inputs, then the history in and out, then
/// the results).
struct Block {
    del: [B; 3],
    rsq: B,
    radsum: B,
    vr: [B; 3],
    wsum: [B; 3],
    meff: B,
    s: [B; 3],
    f: [B; 3],
    fs: [B; 3],
    tor: [B; 3],
    /// For the cap: |F_t|², μ|F_n|, |s|², m_eff γ_t, F_n/r, 1/r.
    cap: [B; 6],
    check: [bool; BLOCK],
    entry: [usize; BLOCK],
    pair: [(u32, u32); BLOCK],
}

impl Block {
    fn new() -> Box<Self> {
        let z = [0.0; BLOCK];
        Box::new(Block {
            del: [z; 3],
            rsq: z,
            radsum: z,
            vr: [z; 3],
            wsum: [z; 3],
            meff: z,
            s: [z; 3],
            f: [z; 3],
            fs: [z; 3],
            tor: [z; 3],
            cap: [z; 6],
            check: [false; BLOCK],
            entry: [0; BLOCK],
            pair: [(0, 0); BLOCK],
        })
    }
}

/// The state the pair loop reads and writes, as raw parts (shared by the serial step and
/// the threads of the parallel one, which own disjoint rows).
pub(crate) struct Rows<'a, D: Dim> {
    pub x: [&'a [f64]; 3],
    pub v: [&'a [f64]; 3],
    pub omega: &'a [D::W],
    pub radius: &'a [f64],
    pub start: &'a [u32],
    pub nbr: &'a [u32],
    pub meff: &'a [f64],
    pub shear: *mut D::V,
    pub touch: *mut bool,
    pub out: *mut PairOut<D>,
    /// Forces and torques to add the contributions to directly, in list order (one thread),
    /// instead of writing `out`: the serial step's sums, with its order of operations.
    pub sum: Option<Sums<D>>,
}

/// Raw force and torque arrays of the serial step.
pub(crate) struct Sums<D: Dim> {
    pub f: [*mut f64; 3],
    pub torque: *mut D::W,
}

/// The scalar kernel (`contact::<Three, true, true, true>`) on the first `m` contacts of
/// the block, in two loops: the first, branch-free so that it vectorises, evaluates every
/// contact as if it were inside the Coulomb cone and flags those that may not be (the scalar
/// kernel's own fast test); the second takes the flagged ones one by one through the scalar
/// cap (square root, rescaled history and force) and recomputes their force and torque.
#[inline(always)]
fn kernel(np: &NormalParams, tp: &TangentialParams, b: &mut Block, m: usize, update: bool) {
    let m = m.min(BLOCK);
    for l in 0..m {
        let d = [b.del[0][l], b.del[1][l], b.del[2][l]];
        let vr = [b.vr[0][l], b.vr[1][l], b.vr[2][l]];
        let rsq = b.rsq[l];
        let meff = b.meff[l];
        let r = rsq.sqrt();
        let rinv = 1.0 / r;
        let rsqinv = 1.0 / rsq;
        let vnnr = vr[0] * d[0] + vr[1] * d[1] + vr[2] * d[2];
        let damp = meff * np.gamma_n * vnnr * rsqinv;
        let ccel = np.kn * (b.radsum[l] - r) * rinv - damp;
        let vt = [
            vr[0] - d[0] * vnnr * rsqinv,
            vr[1] - d[1] * vnnr * rsqinv,
            vr[2] - d[2] * vnnr * rsqinv,
        ];
        let wr = [
            b.wsum[0][l] * rinv,
            b.wsum[1][l] * rinv,
            b.wsum[2][l] * rinv,
        ];
        let vtr = [
            vt[0] - (d[2] * wr[1] - d[1] * wr[2]),
            vt[1] - (d[0] * wr[2] - d[2] * wr[0]),
            vt[2] - (d[1] * wr[0] - d[0] * wr[1]),
        ];
        let fn_abs = (ccel * r).abs();
        // history_force
        let mut s = [b.s[0][l], b.s[1][l], b.s[2][l]];
        if update {
            for k in 0..3 {
                s[k] += vtr[k] * tp.dt;
            }
        }
        let shrmag2 = s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
        let rsht = (s[0] * d[0] + s[1] * d[1] + s[2] * d[2]) * rsqinv;
        if update {
            for k in 0..3 {
                s[k] -= rsht * d[k];
            }
        }
        let mg = meff * tp.gamma_t;
        let fs = [
            -(tp.kt * s[0] + mg * vtr[0]),
            -(tp.kt * s[1] + mg * vtr[1]),
            -(tp.kt * s[2] + mg * vtr[2]),
        ];
        let fsq = fs[0] * fs[0] + fs[1] * fs[1] + fs[2] * fs[2];
        let fnc = tp.mu * fn_abs;
        // inside the cone for sure: the squared test of the scalar kernel
        let inside = (fnc > 1e-150) & (fsq < fnc * fnc * (1.0 - 1e-12));
        b.check[l] = !inside;
        b.tor[0][l] = rinv * (d[1] * fs[2] - d[2] * fs[1]);
        b.tor[1][l] = rinv * (d[2] * fs[0] - d[0] * fs[2]);
        b.tor[2][l] = rinv * (d[0] * fs[1] - d[1] * fs[0]);
        for k in 0..3 {
            b.f[k][l] = d[k] * ccel + fs[k];
            b.fs[k][l] = fs[k];
            b.s[k][l] = s[k];
            b.vr[k][l] = vtr[k];
        }
        b.cap[0][l] = fsq;
        b.cap[1][l] = fnc;
        b.cap[2][l] = shrmag2;
        b.cap[3][l] = mg;
        b.cap[4][l] = ccel;
        b.cap[5][l] = rinv;
    }
    for l in 0..m {
        if !b.check[l] {
            continue;
        }
        let [fsq, fnc, shrmag2, mg, ccel, rinv] = std::array::from_fn(|q| b.cap[q][l]);
        let f = fsq.sqrt();
        let capped = f > fnc;
        if !capped {
            continue;
        }
        let d = [b.del[0][l], b.del[1][l], b.del[2][l]];
        let mut fs = [b.fs[0][l], b.fs[1][l], b.fs[2][l]];
        if shrmag2 != 0.0 {
            for (k, fk) in fs.iter_mut().enumerate() {
                let c = mg * b.vr[k][l] / tp.kt;
                b.s[k][l] = (fnc / f) * (b.s[k][l] + c) - c;
                *fk *= fnc / f;
            }
        } else {
            fs = [0.0; 3];
        }
        b.tor[0][l] = rinv * (d[1] * fs[2] - d[2] * fs[1]);
        b.tor[1][l] = rinv * (d[2] * fs[0] - d[0] * fs[2]);
        b.tor[2][l] = rinv * (d[0] * fs[1] - d[1] * fs[0]);
        for k in 0..3 {
            b.f[k][l] = d[k] * ccel + fs[k];
            b.fs[k][l] = fs[k];
        }
    }
}

/// Runs the kernel on the block's first `m` contacts and stores their history and
/// contributions.
///
/// # Safety
/// As [`rows_into`]; `b.entry[..m]` are entries of the caller's rows.
#[inline(always)]
unsafe fn flush<D: Dim>(
    p: &Rows<D>,
    np: &NormalParams,
    tp: &TangentialParams,
    update: bool,
    b: &mut Block,
    m: usize,
) {
    kernel(np, tp, b, m, update);
    for l in 0..m {
        let e = b.entry[l];
        *p.shear.add(e) = D::vec(|k| b.s[k][l]);
        let tor = D::from_w3([b.tor[0][l], b.tor[1][l], b.tor[2][l]]);
        match &p.sum {
            None => {
                *p.out.add(e) = PairOut {
                    f: D::vec(|k| b.f[k][l]),
                    tor,
                    active: true,
                }
            }
            Some(sum) => {
                // the serial loop's operations: f_i += f, f_j −= f, τ_i −= R_i t, τ_j −= R_j t
                let (i, j) = (b.pair[l].0 as usize, b.pair[l].1 as usize);
                for k in 0..3 {
                    *sum.f[k].add(i) += b.f[k][l];
                }
                for k in 0..3 {
                    *sum.f[k].add(j) -= b.f[k][l];
                }
                D::sub_torque(&mut *sum.torque.add(i), *p.radius.get_unchecked(i), tor);
                D::sub_torque(&mut *sum.torque.add(j), *p.radius.get_unchecked(j), tor);
            }
        }
    }
}

/// Evaluates the list entries of rows `rows` into `out` (the contacts through the block
/// kernel, the others marked inactive, their history cleared as the scalar loop clears it).
///
/// # Safety
/// The pointers of `p` cover the list's entries, no other thread touches the entries of
/// `rows`, and `D` is three-dimensional.
#[inline(always)]
unsafe fn rows_into_impl<D: Dim>(
    p: &Rows<D>,
    np: &NormalParams,
    tp: &TangentialParams,
    rows: std::ops::Range<usize>,
    update: bool,
    b: &mut Block,
) {
    debug_assert!(D::N == 3);
    let [x, y, z] = p.x;
    let [vx, vy, vz] = p.v;
    let mut m = 0usize;
    for i in rows {
        let radi = *p.radius.get_unchecked(i);
        let pi = [
            *x.get_unchecked(i),
            *y.get_unchecked(i),
            *z.get_unchecked(i),
        ];
        let vi = [
            *vx.get_unchecked(i),
            *vy.get_unchecked(i),
            *vz.get_unchecked(i),
        ];
        let wi = D::w3(*p.omega.get_unchecked(i));
        let (a, e1) = (
            *p.start.get_unchecked(i) as usize,
            *p.start.get_unchecked(i + 1) as usize,
        );
        for e in a..e1 {
            let j = *p.nbr.get_unchecked(e) as usize;
            let del = [
                pi[0] - *x.get_unchecked(j),
                pi[1] - *y.get_unchecked(j),
                pi[2] - *z.get_unchecked(j),
            ];
            let rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
            let radj = *p.radius.get_unchecked(j);
            let radsum = radi + radj;
            if rsq >= radsum * radsum {
                let t = p.touch.add(e);
                if *t {
                    *t = false;
                    *p.shear.add(e) = D::V::default();
                }
                if p.sum.is_none() {
                    (*p.out.add(e)).active = false;
                }
                continue;
            }
            *p.touch.add(e) = true;
            let wj = D::w3(*p.omega.get_unchecked(j));
            let vj = [
                *vx.get_unchecked(j),
                *vy.get_unchecked(j),
                *vz.get_unchecked(j),
            ];
            let sh = *p.shear.add(e);
            let m0 = m.min(BLOCK - 1);
            for k in 0..3 {
                b.del[k][m0] = del[k];
                b.vr[k][m0] = vi[k] - vj[k];
                b.wsum[k][m0] = radi * wi[k] + radj * wj[k];
                b.s[k][m0] = sh[k];
            }
            b.rsq[m0] = rsq;
            b.radsum[m0] = radsum;
            b.meff[m0] = *p.meff.get_unchecked(e);
            b.entry[m0] = e;
            b.pair[m0] = (i as u32, j as u32);
            m += 1;
            if m == BLOCK {
                flush(p, np, tp, update, b, m);
                m = 0;
            }
        }
    }
    if m > 0 {
        flush(p, np, tp, update, b, m);
    }
}

/// What the wall loop reads and writes (one thread's candidates).
pub(crate) struct WallRows<'a, D: Dim> {
    pub x: [&'a [f64]; 3],
    pub v: [&'a [f64]; 3],
    pub omega: &'a [D::W],
    pub radius: &'a [f64],
    pub mass: &'a [f64],
    pub cand: &'a [u32],
    pub walls: Walls,
    pub side_hist: *mut D::V,
    pub floor_hist: *mut D::V,
}

/// One wall contact's result, handed to the caller in the scalar loop's order
/// (candidates in order, the side wall before the floor).
pub(crate) struct WallHit {
    pub i: usize,
    pub slot: usize,
    pub which: usize,
    pub f: [f64; 3],
    pub fs: [f64; 3],
    pub tor: [f64; 3],
}

/// Runs the kernel on the block's first `m` wall contacts, stores their history and hands
/// each result to `sink`.
///
/// # Safety
/// As [`walls_into`].
#[inline(always)]
unsafe fn flush_walls<D: Dim>(
    p: &WallRows<D>,
    np: &NormalParams,
    tp: &TangentialParams,
    update: bool,
    b: &mut Block,
    m: usize,
    hits: &mut Vec<WallHit>,
) {
    kernel(np, tp, b, m, update);
    for l in 0..m {
        let (i, (slot, which)) = (b.entry[l], b.pair[l]);
        let h = if slot == 0 { p.side_hist } else { p.floor_hist };
        *h.add(i) = D::vec(|k| b.s[k][l]);
        hits.push(WallHit {
            i,
            slot: slot as usize,
            which: which as usize,
            f: [b.f[0][l], b.f[1][l], b.f[2][l]],
            fs: [b.fs[0][l], b.fs[1][l], b.fs[2][l]],
            tor: [b.tor[0][l], b.tor[1][l], b.tor[2][l]],
        });
    }
}

/// The side-wall and floor contacts of candidates `cands` (3D, wall friction, rotation and
/// damping), as [`crate::dem::engine`]'s scalar `wall_kernel` evaluates them: a wall the
/// grain does not touch clears its history.
///
/// # Safety
/// `cands` index `p.cand`, whose grains index the grain arrays and both histories; no other
/// thread touches these grains' histories; `D` is three-dimensional.
#[inline(always)]
unsafe fn walls_into_impl<D: WallGeometry>(
    p: &WallRows<D>,
    np: &NormalParams,
    tp: &TangentialParams,
    cands: std::ops::Range<usize>,
    update: bool,
    b: &mut Block,
    hits: &mut Vec<WallHit>,
) {
    let [x, y, z] = p.x;
    let [vx, vy, vz] = p.v;
    let w = p.walls;
    let mut m = 0usize;
    for c in cands {
        let i = *p.cand.get_unchecked(c) as usize;
        let radi = *p.radius.get_unchecked(i);
        let pos = D::vec(|k| *[x, y, z][k].get_unchecked(i));
        let wi = D::w3(*p.omega.get_unchecked(i));
        for slot in 0..2usize {
            if (slot == 0 && !w.side) || (slot == 1 && !w.bottom) {
                continue;
            }
            let (del, which) = if slot == 0 {
                D::side_del(&pos, w.width, radi)
            } else {
                (D::floor_del(&pos), BOTTOM)
            };
            let h = if slot == 0 { p.side_hist } else { p.floor_hist }.add(i);
            let rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
            if rsq > radi * radi {
                if *h != D::V::default() {
                    *h = D::V::default();
                }
                continue;
            }
            let sh = *h;
            let m0 = m.min(BLOCK - 1);
            for k in 0..3 {
                b.del[k][m0] = del[k];
                b.vr[k][m0] = *[vx, vy, vz][k].get_unchecked(i);
                b.wsum[k][m0] = radi * wi[k];
                b.s[k][m0] = sh[k];
            }
            b.rsq[m0] = rsq;
            b.radsum[m0] = radi;
            b.meff[m0] = *p.mass.get_unchecked(i);
            b.entry[m0] = i;
            b.pair[m0] = (slot as u32, which as u32);
            m += 1;
            if m == BLOCK {
                flush_walls(p, np, tp, update, b, m, hits);
                m = 0;
            }
        }
    }
    if m > 0 {
        flush_walls(p, np, tp, update, b, m, hits);
    }
}

/// Evaluates the wall contacts of candidates `cands` and hands each to `sink`, in the
/// scalar loop's order (see [`walls_into_impl`]).
///
/// # Safety
/// As [`walls_into_impl`].
pub(crate) unsafe fn walls_into<D: WallGeometry>(
    p: &WallRows<D>,
    np: &NormalParams,
    tp: &TangentialParams,
    cands: std::ops::Range<usize>,
    update: bool,
    lanes: Lanes,
    mut sink: impl FnMut(&WallHit),
) {
    assert!(D::N == 3);
    WALL_HITS.with_borrow_mut(|hits| {
        hits.clear();
        BLOCK_BUF.with_borrow_mut(|b| match lanes.available() {
            #[cfg(target_arch = "x86_64")]
            Lanes::Avx512 => walls_into_avx512(p, np, tp, cands, update, b, hits),
            #[cfg(target_arch = "x86_64")]
            Lanes::Avx2 => walls_into_avx2(p, np, tp, cands, update, b, hits),
            _ => walls_into_impl(p, np, tp, cands, update, b, hits),
        });
        // the caller's sums, outside the lane functions so that they inline
        hits.iter().for_each(&mut sink);
    })
}

/// [`rows_into_impl`] and [`walls_into_impl`] compiled for an instruction set of x86-64.
macro_rules! compiled_for {
    ($rows:ident, $walls:ident, $features:literal) => {
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $features)]
        unsafe fn $rows<D: Dim>(
            p: &Rows<D>,
            np: &NormalParams,
            tp: &TangentialParams,
            rows: std::ops::Range<usize>,
            update: bool,
            b: &mut Block,
        ) {
            rows_into_impl(p, np, tp, rows, update, b)
        }

        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $features)]
        #[allow(clippy::too_many_arguments)]
        unsafe fn $walls<D: WallGeometry>(
            p: &WallRows<D>,
            np: &NormalParams,
            tp: &TangentialParams,
            cands: std::ops::Range<usize>,
            update: bool,
            b: &mut Block,
            hits: &mut Vec<WallHit>,
        ) {
            walls_into_impl(p, np, tp, cands, update, b, hits)
        }
    };
}
compiled_for!(rows_into_avx2, walls_into_avx2, "avx2");
compiled_for!(
    rows_into_avx512,
    walls_into_avx512,
    "avx2,avx512f,avx512dq,avx512vl,avx512bw"
);

/// The instruction set a block is evaluated with. Every choice gives the same bits: lanes
/// do per contact exactly the scalar operations, and IEEE addition, multiplication, division
/// and square root are correctly rounded whatever the vector width.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Lanes {
    /// The instructions every x86-64 has (SSE2: two doubles at a time), or plain code elsewhere.
    Baseline,
    /// AVX2, four doubles at a time.
    Avx2,
    /// AVX-512 (F, DQ, VL, BW), eight doubles at a time.
    Avx512,
}

impl Lanes {
    /// The widest set this CPU has (checked once).
    pub(crate) fn widest() -> Option<Lanes> {
        static WIDEST: std::sync::OnceLock<Option<Lanes>> = std::sync::OnceLock::new();
        *WIDEST.get_or_init(|| {
            #[cfg(target_arch = "x86_64")]
            {
                if std::is_x86_feature_detected!("avx512f")
                    && std::is_x86_feature_detected!("avx512dq")
                    && std::is_x86_feature_detected!("avx512vl")
                    && std::is_x86_feature_detected!("avx512bw")
                    && std::is_x86_feature_detected!("avx2")
                {
                    return Some(Lanes::Avx512);
                }
                if std::is_x86_feature_detected!("avx2") {
                    return Some(Lanes::Avx2);
                }
            }
            None
        })
    }

    /// This set if the CPU has it, else the widest it has (never wider than asked).
    fn available(self) -> Lanes {
        match (self, Lanes::widest()) {
            (Lanes::Baseline, _) | (_, None) => Lanes::Baseline,
            (Lanes::Avx512, Some(w)) => w,
            (Lanes::Avx2, Some(_)) => Lanes::Avx2,
        }
    }
}

/// Evaluates the list entries of rows `rows` into `p.out` (see the module docs).
///
/// # Safety
/// As for the private implementation: the pointers cover the list's entries, no other thread
/// touches the entries of `rows`, and `D` is three-dimensional.
pub(crate) unsafe fn rows_into<D: Dim>(
    p: &Rows<D>,
    np: &NormalParams,
    tp: &TangentialParams,
    rows: std::ops::Range<usize>,
    update: bool,
    lanes: Lanes,
) {
    assert!(D::N == 3);
    BLOCK_BUF.with_borrow_mut(|b| match lanes.available() {
        #[cfg(target_arch = "x86_64")]
        Lanes::Avx512 => rows_into_avx512(p, np, tp, rows, update, b),
        #[cfg(target_arch = "x86_64")]
        Lanes::Avx2 => rows_into_avx2(p, np, tp, rows, update, b),
        _ => rows_into_impl(p, np, tp, rows, update, b),
    })
}
