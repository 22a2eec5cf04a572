//! Flat walls as LAMMPS `fix wall/gran hooke/history ... xplane 0 W` (both side walls in one
//! fix: each disk interacts with the nearer one) and `... yplane 0 NULL` (the floor). The wall is
//! a body of infinite mass and radius at rest: m_eff = m_i, no ω_j term, one history per disk.

/// Index of the walls in totals and contact records.
pub const LEFT: usize = 0;
/// Right side wall x = width.
pub const RIGHT: usize = 1;
/// Floor y = 0.
pub const BOTTOM: usize = 2;
/// Names used in outputs.
pub const NAMES: [&str; 3] = ["left", "right", "bottom"];

/// The container's walls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Walls {
    /// Side walls at x = 0 and x = width.
    pub side: bool,
    /// Slot width [σ].
    pub width: f64,
    /// Floor at y = 0.
    pub bottom: bool,
}

/// Signed distance vector from the nearer side wall to disk centre x (LAMMPS xplane lo hi):
/// returns (dx, wall index).
#[inline(always)]
pub fn side_gap(x: f64, width: f64) -> (f64, usize) {
    let del1 = x - 0.0;
    let del2 = width - x;
    if del1 < del2 {
        (del1, LEFT)
    } else {
        (-del2, RIGHT)
    }
}

/// Signed distance from the floor (LAMMPS yplane 0 NULL: hi = 1e20).
#[inline(always)]
pub fn floor_gap(y: f64) -> f64 {
    const BIG: f64 = 1.0e20;
    let del1 = y - 0.0;
    let del2 = BIG - y;
    if del1 < del2 {
        del1
    } else {
        -del2
    }
}

/// Totals of the force one wall exerts on the disks.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WallTotal {
    /// Total force [x, y] on the disks [Mg].
    pub force: [f64; 2],
    /// Its tangential (friction) part [x, y] [Mg].
    pub tangential: [f64; 2],
    /// Number of disks touching it.
    pub contacts: usize,
}
