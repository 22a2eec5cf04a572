//! Walls as LAMMPS `fix wall/gran hooke/history`. 2D: `... xplane 0 W` (both side walls in one
//! fix: each disk interacts with the nearer one) and `... yplane 0 NULL` (the floor); 3D:
//! `... zcylinder R` around the z axis and `... zplane 0 NULL`. The wall is a body of infinite
//! mass and radius at rest: m_eff = m_i, no ω_j term, one history per grain and wall.

use super::dim::{Dim, Three, Two};

/// Index of the walls in totals and contact records.
pub const LEFT: usize = 0;
/// Right side wall x = width.
pub const RIGHT: usize = 1;
/// Floor y = 0.
pub const BOTTOM: usize = 2;
/// Names used in outputs.
pub const NAMES: [&str; 3] = ["left", "right", "bottom"];

/// A wall of the container, by name (as outputs write it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Wall {
    /// 2D: the side wall x = 0.
    Left,
    /// 2D: the side wall x = width.
    Right,
    /// 3D: the cylinder's side wall.
    Side,
    /// The floor.
    Bottom,
}

impl Wall {
    /// The name in outputs.
    pub fn name(self) -> &'static str {
        match self {
            Wall::Left => "left",
            Wall::Right => "right",
            Wall::Side => "side",
            Wall::Bottom => "bottom",
        }
    }

    /// The 2D wall of index [`LEFT`], [`RIGHT`] or [`BOTTOM`].
    pub fn of_slot(index: usize) -> Wall {
        [Wall::Left, Wall::Right, Wall::Bottom][index]
    }

    /// The name of an optional wall, `""` for none (CSV and JSON fields of grains off the wall).
    pub fn name_or_empty(w: Option<Wall>) -> &'static str {
        w.map_or("", Wall::name)
    }

    /// Serializes an optional wall as its name or `""`.
    pub fn serialize_or_empty<S: serde::Serializer>(
        w: &Option<Wall>,
        s: S,
    ) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_str(Wall::name_or_empty(*w))
    }
}

impl std::fmt::Display for Wall {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The container's walls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Walls {
    /// Side walls (2D: x = 0 and x = width; 3D: the cylinder of diameter `width`).
    pub side: bool,
    /// Slot width (2D) or cylinder diameter (3D) \[σ\].
    pub width: f64,
    /// Floor at up = 0 (y in 2D, z in 3D).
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
/// 3D: the side wall of a cylinder of radius R around the z axis, as LAMMPS
/// `fix wall/gran ... zcylinder R`: for a grain at (x, y), with ρ = √(x² + y²) and
/// δ_r = R − ρ, no contact when δ_r > r_i (the separation is then set to (0, 0, R), so that
/// |d|² > r_i² also clears the history), else d = (−δ_r/ρ · x, −δ_r/ρ · y, 0).
#[inline(always)]
pub fn cylinder_del(x: f64, y: f64, cylradius: f64, radius: f64) -> [f64; 3] {
    let delxy = (x * x + y * y).sqrt();
    let delr = cylradius - delxy;
    if delr > radius {
        [0.0, 0.0, cylradius]
    } else {
        [-delr / delxy * x, -delr / delxy * y, 0.0]
    }
}

/// Index of the cylinder's side wall in the wall totals (3D).
pub const SIDE: usize = 0;
/// Wall names in 3D outputs.
pub const NAMES_3D: [&str; 3] = ["side", "unused", "bottom"];

/// The walls' geometry per dimension: the separation vector d = x_i − (contact point) of a
/// grain from the side walls and from the floor, and which wall total it adds to.
pub trait WallGeometry: Dim {
    /// Names of the wall totals.
    const WALL_NAMES: [&'static str; 3];
    /// Separation from the side wall(s) of a container of width (2D) or diameter (3D) `width`.
    fn side_del(p: &Self::V, width: f64, radius: f64) -> (Self::V, usize);
    /// R_eff of a grain touching the side wall(s), as `fix wall/gran granular` takes it: the
    /// grain radius for a plane; R r_w/(R + r_w) for the cylinder, r_w = −2 R_c inside
    /// (+2 R_c outside).
    fn side_reff(p: &Self::V, width: f64, radius: f64) -> f64;
    /// Separation from the floor at up = 0.
    fn floor_del(p: &Self::V) -> Self::V;
    /// Whether a grain within `reach` of a wall could touch it before the next list build.
    fn near_wall(p: &Self::V, w: &Walls, reach: f64) -> bool;
    /// Whether a grain is outside the container by more than its radius.
    fn outside(p: &Self::V, w: &Walls, r: f64) -> bool;
}

impl WallGeometry for Two {
    const WALL_NAMES: [&'static str; 3] = NAMES;
    #[inline(always)]
    fn side_del(p: &[f64; 2], width: f64, _radius: f64) -> ([f64; 2], usize) {
        let (dx, which) = side_gap(p[0], width);
        ([dx, 0.0], which)
    }
    #[inline(always)]
    fn side_reff(_p: &[f64; 2], _width: f64, radius: f64) -> f64 {
        radius
    }
    #[inline(always)]
    fn floor_del(p: &[f64; 2]) -> [f64; 2] {
        [0.0, floor_gap(p[1])]
    }
    fn near_wall(p: &[f64; 2], w: &Walls, r: f64) -> bool {
        (w.side && (p[0] < r || p[0] > w.width - r)) || (w.bottom && p[1] < r)
    }
    fn outside(p: &[f64; 2], w: &Walls, r: f64) -> bool {
        (w.side && (p[0] < -r || p[0] > w.width + r)) || (w.bottom && p[1] < -r)
    }
}

impl WallGeometry for Three {
    const WALL_NAMES: [&'static str; 3] = NAMES_3D;
    #[inline(always)]
    fn side_del(p: &[f64; 3], width: f64, radius: f64) -> ([f64; 3], usize) {
        (cylinder_del(p[0], p[1], 0.5 * width, radius), SIDE)
    }
    #[inline(always)]
    fn side_reff(p: &[f64; 3], width: f64, radius: f64) -> f64 {
        let cylradius = 0.5 * width;
        let delxy = (p[0] * p[0] + p[1] * p[1]).sqrt();
        let rwall = if delxy < cylradius {
            -2.0 * cylradius
        } else {
            2.0 * cylradius
        };
        radius * rwall / (radius + rwall)
    }
    #[inline(always)]
    fn floor_del(p: &[f64; 3]) -> [f64; 3] {
        [0.0, 0.0, floor_gap(p[2])]
    }
    fn near_wall(p: &[f64; 3], w: &Walls, r: f64) -> bool {
        let rho = (p[0] * p[0] + p[1] * p[1]).sqrt();
        (w.side && 0.5 * w.width - rho < r) || (w.bottom && p[2] < r)
    }
    fn outside(p: &[f64; 3], w: &Walls, r: f64) -> bool {
        let rho = (p[0] * p[0] + p[1] * p[1]).sqrt();
        (w.side && rho > 0.5 * w.width + r) || (w.bottom && p[2] < -r)
    }
}

/// Sum of one wall's forces on the grains at the last force evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(bound = "")]
pub struct WallTotal<D: Dim> {
    /// Total force (normal + tangential).
    pub force: D::V,
    /// Tangential part.
    pub tangential: D::V,
    /// Number of contacts.
    pub contacts: usize,
}
