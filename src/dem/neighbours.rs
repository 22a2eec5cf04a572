//! Neighbour lists: a half Verlet list (pairs i < j within R_i + R_j + skin, built with a cell
//! grid, rebuilt when a grain moved more than skin/2) and a brute-force list of all pairs, in
//! 2D or 3D. Both are stored as CSR with each row sorted by j, so force sums run in the same order. Contact
//! history lives per list entry and is carried over a rebuild for touching pairs only, as LAMMPS
//! `fix NEIGH_HISTORY` does (history is deleted when a pair separates).

use super::dim::{dot, Dim};

/// How the list is built.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mode {
    /// Cell-grid Verlet list with a skin: rebuilt when a grain moved more than skin/2.
    Verlet {
        /// Verlet-list skin \[σ\].
        skin: f64,
    },
    /// Every pair i < j (reference; O(N²)).
    Brute,
}

/// A half neighbour list in CSR form with per-entry contact history.
#[derive(Debug, Clone)]
pub struct NeighbourList<D: Dim> {
    /// Brute force or Verlet.
    pub mode: Mode,
    /// Row starts (n + 1 entries).
    pub start: Vec<u32>,
    /// Neighbour j of each entry (j > i, sorted within a row).
    pub nbr: Vec<u32>,
    /// m_i m_j / (m_i + m_j) per entry.
    pub meff: Vec<f64>,
    /// Shear history per entry (empty without friction).
    pub shear: Vec<D::V>,
    /// Whether the pair touched at the last force evaluation (empty without friction).
    pub touch: Vec<bool>,
    /// Whether the list carries history (friction on).
    pub history: bool,
    /// Transposed rows: for grain p, the entries (i, p) with i < p, in increasing i (built only
    /// for the multi-threaded force sum).
    pub tstart: Vec<u32>,
    /// Entry indices of the transposed rows.
    pub tentry: Vec<u32>,
    /// Whether to build the transposed rows.
    pub transpose: bool,
    x0: Vec<D::V>,
    /// Number of builds so far.
    pub builds: u64,
    // scratch
    cell_head: Vec<i32>,
    cell_next: Vec<i32>,
    row: Vec<u32>,
}

impl<D: Dim> NeighbourList<D> {
    /// An empty list.
    pub fn new(mode: Mode, history: bool) -> Self {
        NeighbourList {
            mode,
            start: vec![0],
            nbr: vec![],
            meff: vec![],
            shear: vec![],
            touch: vec![],
            history,
            tstart: vec![],
            tentry: vec![],
            transpose: false,
            x0: vec![],
            builds: 0,
            cell_head: vec![],
            cell_next: vec![],
            row: vec![],
        }
    }

    /// Whether a rebuild is due (grain count changed, or some grain moved more than skin/2).
    pub fn needs_rebuild(&self, n: usize, pos: impl Fn(usize) -> D::V) -> bool {
        if self.x0.len() != n {
            return true;
        }
        match self.mode {
            Mode::Brute => false,
            Mode::Verlet { skin } => {
                let lim = 0.25 * skin * skin;
                self.x0.iter().enumerate().any(|(i, p0)| {
                    let p = pos(i);
                    let d = D::vec(|k| p[k] - p0[k]);
                    dot::<D>(&d, &d) > lim
                })
            }
        }
    }

    /// Whether grains `range` moved more than skin/2 (the per-thread part of the check).
    pub fn moved_beyond_skin(
        &self,
        range: std::ops::Range<usize>,
        pos: impl Fn(usize) -> D::V,
    ) -> bool {
        match self.mode {
            Mode::Brute => false,
            Mode::Verlet { skin } => {
                let lim = 0.25 * skin * skin;
                range.into_iter().any(|i| {
                    let (p, p0) = (pos(i), self.x0[i]);
                    let d = D::vec(|k| p[k] - p0[k]);
                    dot::<D>(&d, &d) > lim
                })
            }
        }
    }

    /// Rebuilds the list, carrying the history of touching pairs over.
    pub fn build(&mut self, n: usize, pos: impl Fn(usize) -> D::V, radius: &[f64], mass: &[f64]) {
        let old_start = std::mem::take(&mut self.start);
        let old_nbr = std::mem::take(&mut self.nbr);
        let old_shear = std::mem::take(&mut self.shear);
        let old_touch = std::mem::take(&mut self.touch);
        let mut start = Vec::with_capacity(n + 1);
        let mut nbr: Vec<u32> = Vec::with_capacity(old_nbr.len().max(4 * n));
        start.push(0u32);
        let p: Vec<D::V> = (0..n).map(&pos).collect();
        match self.mode {
            Mode::Brute => {
                for i in 0..n {
                    for j in i + 1..n {
                        nbr.push(j as u32);
                    }
                    start.push(nbr.len() as u32);
                }
            }
            Mode::Verlet { skin } => self.build_cells(&p, radius, skin, &mut start, &mut nbr),
        }
        if self.history {
            let mut shear = vec![D::V::default(); nbr.len()];
            let mut touch = vec![false; nbr.len()];
            let old_rows = old_start.len().saturating_sub(1);
            for i in 0..n.min(old_rows) {
                let (mut a, ae) = (old_start[i] as usize, old_start[i + 1] as usize);
                let (mut b, be) = (start[i] as usize, start[i + 1] as usize);
                while a < ae && b < be {
                    match old_nbr[a].cmp(&nbr[b]) {
                        std::cmp::Ordering::Less => a += 1,
                        std::cmp::Ordering::Greater => b += 1,
                        std::cmp::Ordering::Equal => {
                            if old_touch[a] {
                                shear[b] = old_shear[a];
                                touch[b] = true;
                            }
                            a += 1;
                            b += 1;
                        }
                    }
                }
            }
            self.shear = shear;
            self.touch = touch;
        }
        let mut meff = Vec::with_capacity(nbr.len());
        for i in 0..n {
            let mi = mass[i];
            for &j in &nbr[start[i] as usize..start[i + 1] as usize] {
                let mj = mass[j as usize];
                meff.push(mi * mj / (mi + mj));
            }
        }
        if self.transpose {
            // counting sort by j; rows are visited in increasing i, so each bucket is sorted by i
            let mut count = vec![0u32; n + 1];
            for &j in &nbr {
                count[j as usize + 1] += 1;
            }
            for p in 0..n {
                count[p + 1] += count[p];
            }
            let mut fill = count.clone();
            let mut tentry = vec![0u32; nbr.len()];
            for (k, &j) in nbr.iter().enumerate() {
                let f = &mut fill[j as usize];
                tentry[*f as usize] = k as u32;
                *f += 1;
            }
            self.tstart = count;
            self.tentry = tentry;
        } else {
            self.tstart.clear();
            self.tentry.clear();
        }
        self.meff = meff;
        self.start = start;
        self.nbr = nbr;
        self.x0 = p;
        self.builds += 1;
    }

    fn build_cells(
        &mut self,
        p: &[D::V],
        radius: &[f64],
        skin: f64,
        start: &mut Vec<u32>,
        nbr: &mut Vec<u32>,
    ) {
        let n = p.len();
        if n == 0 {
            return;
        }
        let rmax = radius.iter().cloned().fold(0.0, f64::max);
        let cell = 2.0 * rmax + skin;
        let mut lo = [0.0f64; 3];
        let mut nc = [1usize; 3];
        for k in 0..D::N {
            let (mut a, mut b) = (f64::MAX, f64::MIN);
            for q in p {
                a = a.min(q[k]);
                b = b.max(q[k]);
            }
            lo[k] = a;
            let cap = if k == D::UP { 1 << 16 } else { 1 << 14 };
            nc[k] = (((b - a) / cell).floor() as usize + 1).clamp(1, cap);
        }
        let cell_of = |q: &D::V| {
            let mut c = [0usize; 3];
            for k in 0..D::N {
                c[k] = (((q[k] - lo[k]) / cell) as usize).min(nc[k] - 1);
            }
            c
        };
        let flat = |c: [usize; 3]| (c[2] * nc[1] + c[1]) * nc[0] + c[0];
        self.cell_head.clear();
        self.cell_head.resize(nc[0] * nc[1] * nc[2], -1);
        self.cell_next.clear();
        self.cell_next.resize(n, -1);
        for i in (0..n).rev() {
            let c = flat(cell_of(&p[i]));
            self.cell_next[i] = self.cell_head[c];
            self.cell_head[c] = i as i32;
        }
        let span = |c: usize, k: usize| {
            if k < D::N {
                c.saturating_sub(1)..(c + 2).min(nc[k])
            } else {
                0..1
            }
        };
        for i in 0..n {
            let ci = cell_of(&p[i]);
            self.row.clear();
            for cz in span(ci[2], 2) {
                for cy in span(ci[1], 1) {
                    for cx in span(ci[0], 0) {
                        let mut j = self.cell_head[flat([cx, cy, cz])];
                        while j >= 0 {
                            let ju = j as usize;
                            if ju > i {
                                let d = D::vec(|k| p[i][k] - p[ju][k]);
                                let cut = radius[i] + radius[ju] + skin;
                                if dot::<D>(&d, &d) < cut * cut {
                                    self.row.push(ju as u32);
                                }
                            }
                            j = self.cell_next[ju];
                        }
                    }
                }
            }
            self.row.sort_unstable();
            nbr.extend_from_slice(&self.row);
            start.push(nbr.len() as u32);
        }
    }

    /// Number of entries.
    pub fn len(&self) -> usize {
        self.nbr.len()
    }

    /// Whether the list is empty.
    pub fn is_empty(&self) -> bool {
        self.nbr.is_empty()
    }

    /// Forces a rebuild at the next check.
    pub fn invalidate(&mut self) {
        self.x0.clear();
    }

    /// The history of touching pairs as (i, j, s).
    pub fn history_entries(&self) -> Vec<(u32, u32, D::V)> {
        let mut out = vec![];
        if !self.history {
            return out;
        }
        for i in 0..self.start.len().saturating_sub(1) {
            for k in self.start[i] as usize..self.start[i + 1] as usize {
                if self.touch[k] {
                    out.push((i as u32, self.nbr[k], self.shear[k]));
                }
            }
        }
        out
    }

    /// Restores history entries (after a build for the same positions). Entries whose pair
    /// is not in the list are an error (a checkpoint that does not belong to this state).
    pub fn restore_history(&mut self, entries: &[(u32, u32, D::V)]) -> Result<(), String> {
        if !self.history {
            return Ok(());
        }
        let rows = self.start.len().saturating_sub(1);
        for &(i, j, s) in entries {
            if i as usize >= rows {
                return Err(format!("history entry for grain {i} of {rows}"));
            }
            let (a, b) = (
                self.start[i as usize] as usize,
                self.start[i as usize + 1] as usize,
            );
            match self.nbr[a..b].binary_search(&j) {
                Ok(k) => {
                    self.shear[a + k] = s;
                    self.touch[a + k] = true;
                }
                Err(_) => return Err(format!("history entry for pair ({i}, {j}) not in range")),
            }
        }
        Ok(())
    }
}
