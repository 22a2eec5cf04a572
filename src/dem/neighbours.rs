//! Neighbour lists: a half Verlet list (pairs i < j within R_i + R_j + skin, built with a cell
//! grid, rebuilt when a disk moved more than skin/2) and a brute-force list of all pairs. Both
//! are stored as CSR with each row sorted by j, so force sums run in the same order. Contact
//! history lives per list entry and is carried over a rebuild for touching pairs only, as LAMMPS
//! `fix NEIGH_HISTORY` does (history is deleted when a pair separates).

/// How the list is built.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mode {
    /// Cell-grid Verlet list with this skin [σ].
    Verlet { skin: f64 },
    /// Every pair i < j (reference; O(N²)).
    Brute,
}

/// A half neighbour list with optional per-pair shear history.
#[derive(Debug, Clone)]
pub struct NeighbourList {
    /// Build mode.
    pub mode: Mode,
    /// Row starts: neighbours of i are `nbr[start[i]..start[i+1]]`.
    pub start: Vec<u32>,
    /// Neighbour indices j > i.
    pub nbr: Vec<u32>,
    /// Effective mass m_i m_j/(m_i + m_j) per entry (computed once per build, same bits as
    /// computing it per contact).
    pub meff: Vec<f64>,
    /// Shear history per entry (empty when friction is off).
    pub shear: Vec<[f64; 2]>,
    /// Whether the entry touched at the last force evaluation (empty when friction is off).
    pub touch: Vec<bool>,
    /// Whether this list stores history at all.
    pub history: bool,
    /// Positions at the last build.
    x0: Vec<f64>,
    y0: Vec<f64>,
    /// Number of builds so far.
    pub builds: u64,
    // scratch
    cell_head: Vec<i32>,
    cell_next: Vec<i32>,
    row: Vec<u32>,
}

impl NeighbourList {
    /// An empty list; `history` creates the shear store.
    pub fn new(mode: Mode, history: bool) -> Self {
        NeighbourList {
            mode,
            start: vec![0],
            nbr: vec![],
            meff: vec![],
            shear: vec![],
            touch: vec![],
            history,
            x0: vec![],
            y0: vec![],
            builds: 0,
            cell_head: vec![],
            cell_next: vec![],
            row: vec![],
        }
    }

    /// Whether the list must be rebuilt before the next force evaluation.
    pub fn needs_rebuild(&self, x: &[f64], y: &[f64]) -> bool {
        if self.x0.len() != x.len() {
            return true;
        }
        match self.mode {
            Mode::Brute => false,
            Mode::Verlet { skin } => {
                let lim = 0.25 * skin * skin;
                x.iter()
                    .zip(y)
                    .zip(self.x0.iter().zip(&self.y0))
                    .any(|((a, b), (c, d))| {
                        let dx = a - c;
                        let dy = b - d;
                        dx * dx + dy * dy > lim
                    })
            }
        }
    }

    /// Rebuilds the list for positions x, y and radii, carrying the history of touching pairs.
    pub fn build(&mut self, x: &[f64], y: &[f64], radius: &[f64], mass: &[f64]) {
        let n = x.len();
        let old_start = std::mem::take(&mut self.start);
        let old_nbr = std::mem::take(&mut self.nbr);
        let old_shear = std::mem::take(&mut self.shear);
        let old_touch = std::mem::take(&mut self.touch);
        let mut start = Vec::with_capacity(n + 1);
        let mut nbr: Vec<u32> = Vec::with_capacity(old_nbr.len().max(4 * n));
        start.push(0u32);
        match self.mode {
            Mode::Brute => {
                for i in 0..n {
                    for j in i + 1..n {
                        nbr.push(j as u32);
                    }
                    start.push(nbr.len() as u32);
                }
            }
            Mode::Verlet { skin } => self.build_cells(x, y, radius, skin, &mut start, &mut nbr),
        }
        if self.history {
            let mut shear = vec![[0.0; 2]; nbr.len()];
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
        self.meff = meff;
        self.start = start;
        self.nbr = nbr;
        self.x0 = x.to_vec();
        self.y0 = y.to_vec();
        self.builds += 1;
    }

    fn build_cells(
        &mut self,
        x: &[f64],
        y: &[f64],
        radius: &[f64],
        skin: f64,
        start: &mut Vec<u32>,
        nbr: &mut Vec<u32>,
    ) {
        let n = x.len();
        if n == 0 {
            return;
        }
        let rmax = radius.iter().cloned().fold(0.0, f64::max);
        let cell = 2.0 * rmax + skin;
        let (mut xmin, mut xmax, mut ymin, mut ymax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for i in 0..n {
            xmin = xmin.min(x[i]);
            xmax = xmax.max(x[i]);
            ymin = ymin.min(y[i]);
            ymax = ymax.max(y[i]);
        }
        let nx = (((xmax - xmin) / cell).floor() as usize + 1).clamp(1, 1 << 14);
        let ny = (((ymax - ymin) / cell).floor() as usize + 1).clamp(1, 1 << 16);
        self.cell_head.clear();
        self.cell_head.resize(nx * ny, -1);
        self.cell_next.clear();
        self.cell_next.resize(n, -1);
        let cell_of = |xi: f64, yi: f64| {
            let cx = (((xi - xmin) / cell) as usize).min(nx - 1);
            let cy = (((yi - ymin) / cell) as usize).min(ny - 1);
            (cx, cy)
        };
        for i in (0..n).rev() {
            let (cx, cy) = cell_of(x[i], y[i]);
            let c = cy * nx + cx;
            self.cell_next[i] = self.cell_head[c];
            self.cell_head[c] = i as i32;
        }
        for i in 0..n {
            let (cx, cy) = cell_of(x[i], y[i]);
            self.row.clear();
            for ddy in -1i64..=1 {
                let yy = cy as i64 + ddy;
                if yy < 0 || yy >= ny as i64 {
                    continue;
                }
                for ddx in -1i64..=1 {
                    let xx = cx as i64 + ddx;
                    if xx < 0 || xx >= nx as i64 {
                        continue;
                    }
                    let mut j = self.cell_head[yy as usize * nx + xx as usize];
                    while j >= 0 {
                        let ju = j as usize;
                        if ju > i {
                            let dx = x[i] - x[ju];
                            let dy = y[i] - y[ju];
                            let cut = radius[i] + radius[ju] + skin;
                            if dx * dx + dy * dy < cut * cut {
                                self.row.push(ju as u32);
                            }
                        }
                        j = self.cell_next[ju];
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

    /// Marks the list stale (e.g. after a disk was added).
    pub fn invalidate(&mut self) {
        self.x0.clear();
        self.y0.clear();
    }

    /// Touching pairs with their shear history: (i, j, shear).
    pub fn history_entries(&self) -> Vec<(u32, u32, [f64; 2])> {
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

    /// Restores history entries (after [`NeighbourList::build`] on the same positions).
    pub fn restore_history(&mut self, entries: &[(u32, u32, [f64; 2])]) {
        if !self.history {
            return;
        }
        for &(i, j, s) in entries {
            let (a, b) = (
                self.start[i as usize] as usize,
                self.start[i as usize + 1] as usize,
            );
            if let Ok(k) = self.nbr[a..b].binary_search(&j) {
                self.shear[a + k] = s;
                self.touch[a + k] = true;
            }
        }
    }
}
