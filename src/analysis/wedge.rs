//! The wedge test (paper Fig. 4b) analysed: on a frictionless packing relaxed by FIRE, one disk
//! **a** is added on top; every disk's equilibrium displacement is measured. The automatic
//! finding names the wall-touching disks **b** that moved *up*, and for each the wedge **c**:
//! a disk in contact with b, below it, that moved outward (towards b's wall) — pushed sideways by
//! the load from above, c drives b up along the wall.
//!
//! The finding itself ([`find_rises`]) is shared with the 3D test (spheres in a cylinder,
//! [`super::wedge3d`]): grains are given with 3-component vectors and the outward unit vector
//! of their wall contact, and the vertical axis is the dimension's `UP`.

use crate::dem::dim::Two;
use crate::dem::engine::{ContactRecord, Engine};
use crate::dem::protocols::add_one::{add_one, AddOne, AddOneResult};
use crate::dem::protocols::{Guard, RelaxParams};
use crate::dem::walls::{Wall, WallGeometry};
use crate::error::Result;
use crate::io::typed::{self, fmt};
use serde::{Deserialize, Serialize};

/// One disk of the wedge test.
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub struct WedgeDisk {
    /// Disk id.
    pub id: usize,
    /// Centre before the addition \[σ\].
    pub x: f64,
    /// Centre before the addition \[σ\].
    pub y: f64,
    /// Radius \[σ\].
    pub r: f64,
    /// Displacement \[σ\].
    pub dx: f64,
    /// Displacement \[σ\].
    pub dy: f64,
    /// Wall touched before the addition (written `"left"`, `"right"` or `""`).
    #[serde(serialize_with = "Wall::serialize_or_empty")]
    pub wall: Option<Wall>,
}

/// A risen wall grain (disk or sphere) and its wedge.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Rise {
    /// The wall grain b that moved up.
    pub disk: usize,
    /// Its wall (`left`, `right`; 3D: `side`).
    pub wall: Wall,
    /// Its upward displacement (y in 2D, z in 3D) \[σ\].
    pub dy: f64,
    /// Height of b (before the addition) below the pile top after it \[σ\].
    pub depth: f64,
    /// The wedge c (None if no neighbour below moved outward).
    pub wedge: Option<usize>,
    /// Outward displacement of c \[σ\].
    pub wedge_outward: f64,
    /// Normal force c exerts on b after the addition \[Mg\] (vertical component, + = up).
    pub wedge_push_up: f64,
}

/// The finding of a wedge test.
#[derive(Debug, Clone, serde::Serialize)]
pub struct WedgeFinding {
    /// Id of the added disk a.
    pub added: usize,
    /// Every original disk.
    pub disks: Vec<WedgeDisk>,
    /// Wall-touching disks that moved up by more than `threshold`, largest rise first.
    pub risen: Vec<Rise>,
    /// Wall-touching disks in total.
    pub wall_disks: usize,
    /// Rise threshold \[σ\] (far above the displacement error).
    pub threshold: f64,
    /// Largest |displacement| \[σ\].
    pub max_displacement: f64,
    /// Max net force after each FIRE relaxation \[Mg\].
    pub residual_before: f64,
    /// Max net force after each FIRE relaxation \[Mg\].
    pub residual_after: f64,
}

/// Which side wall a disk at `x` with radius `r` touches in a slot of width `w`.
pub fn touching_wall(x: f64, r: f64, w: f64) -> Option<Wall> {
    if x < r {
        Some(Wall::Left)
    } else if x > w - r {
        Some(Wall::Right)
    } else {
        None
    }
}

/// Runs the add-one test and analyses it. `threshold`: smallest rise that counts \[σ\].
pub fn wedge_test(
    eng: &mut Engine,
    guard: &mut Guard<Two>,
    p: &RelaxParams,
    a: &AddOne,
    threshold: f64,
) -> Result<(AddOneResult<Two>, WedgeFinding)> {
    let w = eng.walls.width;
    let res = add_one(eng, guard, p, a)?;
    let n0 = res.x0.len();
    let disks: Vec<WedgeDisk> = (0..n0)
        .map(|i| WedgeDisk {
            id: i,
            x: res.x0[i][0],
            y: res.x0[i][1],
            r: eng.radius[i],
            dx: res.displacement[i][0],
            dy: res.displacement[i][1],
            wall: touching_wall(res.x0[i][0], eng.radius[i], w),
        })
        .collect();
    let f = analyse(eng, &disks, threshold, &res);
    Ok((res, f))
}

/// The automatic finding from displacements and the final contacts.
pub fn analyse(
    eng: &Engine,
    disks: &[WedgeDisk],
    threshold: f64,
    res: &AddOneResult<Two>,
) -> WedgeFinding {
    let grains: Vec<Moved> = disks
        .iter()
        .map(|d| Moved {
            id: d.id,
            pos: [d.x, d.y, 0.0],
            disp: [d.dx, d.dy, 0.0],
            outward: match d.wall {
                Some(Wall::Left) => Some([-1.0, 0.0, 0.0]),
                Some(Wall::Right) => Some([1.0, 0.0, 0.0]),
                _ => None,
            },
            wall: d.wall,
        })
        .collect();
    let risen = find_rises(&eng.contacts(), &grains, eng.top(), threshold);
    WedgeFinding {
        added: disks.len(),
        disks: disks.to_vec(),
        risen,
        wall_disks: disks.iter().filter(|d| d.wall.is_some()).count(),
        threshold,
        max_displacement: disks.iter().map(|d| d.dx.hypot(d.dy)).fold(0.0, f64::max),
        residual_before: res.before.max_force,
        residual_after: res.after.max_force,
    }
}

/// One original grain as the shared analysis ([`find_rises`]) sees it, in either dimension:
/// vectors have three components (2D: z = 0), the vertical one is `D::UP`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Moved {
    /// Grain id.
    pub id: usize,
    /// Centre before the addition \[σ\].
    pub pos: [f64; 3],
    /// Equilibrium displacement \[σ\].
    pub disp: [f64; 3],
    /// Unit vector from the centre towards its side-wall contact before the addition (2D:
    /// ∓x̂ for the left/right wall; 3D: the radial unit vector), `None` off the wall.
    pub outward: Option<[f64; 3]>,
    /// That wall (`None` off the wall).
    pub wall: Option<Wall>,
}

/// Component of `d` along the unit vector `u` (only u's nonzero components enter, so that in
/// 2D the projection on ∓x̂ is exactly ∓dx).
fn along(d: &[f64; 3], u: &[f64; 3]) -> f64 {
    (0..3).filter(|&k| u[k] != 0.0).map(|k| u[k] * d[k]).sum()
}

/// The shared core of the finding, for disks and spheres: every wall grain b whose vertical
/// displacement exceeds `threshold` is a rise; its wedge c is, among the grains in contact with
/// b after the addition, centred below b, that moved outward (component of c's displacement
/// along b's outward unit vector > 0) and push b up (vertical component of the normal force of
/// c on b > 0), the one that moved outward most. `top` is the pile top the depths are measured
/// from; contacts with grains beyond `grains` (the added one) are skipped. Largest rise first.
pub fn find_rises<D: WallGeometry>(
    contacts: &[ContactRecord<D>],
    grains: &[Moved],
    top: f64,
    threshold: f64,
) -> Vec<Rise> {
    let up = D::UP;
    let mut risen = vec![];
    for b in grains.iter().filter(|g| g.disp[up] > threshold) {
        let (Some(ob), Some(wall)) = (b.outward, b.wall) else {
            continue;
        };
        let outward = |c: &Moved| along(&c.disp, &ob);
        let mut best: Option<(usize, f64, f64)> = None;
        for ct in contacts {
            let (other, sign) = match ct.j {
                Some(j) if ct.i == b.id => (j, 1.0),
                Some(j) if j == b.id => (ct.i, -1.0),
                _ => continue,
            };
            if other >= grains.len() {
                continue; // the added grain itself
            }
            let c = &grains[other];
            // fn_v is the force on i; the push of c on b, vertical component:
            let push_up = sign * ct.fn_v[up];
            if c.pos[up] < b.pos[up]
                && outward(c) > 0.0
                && push_up > 0.0
                && best.map(|bb| outward(c) > bb.1).unwrap_or(true)
            {
                best = Some((other, outward(c), push_up));
            }
        }
        risen.push(Rise {
            disk: b.id,
            wall,
            dy: b.disp[up],
            depth: top - b.pos[up],
            wedge: best.map(|b| b.0),
            wedge_outward: best.map(|b| b.1).unwrap_or(0.0),
            wedge_push_up: best.map(|b| b.2).unwrap_or(0.0),
        });
    }
    risen.sort_by(|a, b| b.dy.total_cmp(&a.dy));
    risen
}

/// One row of `wedge.csv` (2D): a disk before the addition and its displacement, written and
/// read back through this struct.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WedgeRow {
    /// Disk id.
    pub id: usize,
    /// Centre x \[σ\].
    #[serde(serialize_with = "fmt::f12")]
    pub x: f64,
    /// Centre y \[σ\].
    #[serde(serialize_with = "fmt::f12")]
    pub y: f64,
    /// Radius \[σ\].
    #[serde(serialize_with = "fmt::f6")]
    pub r: f64,
    /// Displacement x \[σ\] (None for the added disk, written `0`).
    #[serde(serialize_with = "disp_e9", deserialize_with = "disp_of_cell")]
    pub dx: Option<f64>,
    /// Displacement y \[σ\] (None for the added disk).
    #[serde(serialize_with = "disp_e9", deserialize_with = "disp_of_cell")]
    pub dy: Option<f64>,
    /// The wall it touches (empty for none).
    #[serde(deserialize_with = "typed::present")]
    pub wall: Option<Wall>,
    /// `risen`, `wedge`, `added` or empty.
    pub role: String,
}

/// A displacement cell: `{:.9e}`, or a bare `0` for the added grain (which has none).
pub(crate) fn disp_e9<S: serde::Serializer>(
    v: &Option<f64>,
    s: S,
) -> std::result::Result<S::Ok, S::Error> {
    match v {
        Some(x) => s.collect_str(&format_args!("{x:.9e}")),
        None => s.serialize_str("0"),
    }
}

/// [`disp_e9`] with 6 decimals (the 3D table).
pub(crate) fn disp_e6<S: serde::Serializer>(
    v: &Option<f64>,
    s: S,
) -> std::result::Result<S::Ok, S::Error> {
    match v {
        Some(x) => s.collect_str(&format_args!("{x:.6e}")),
        None => s.serialize_str("0"),
    }
}

/// A displacement cell read back: a bare `0` is the added grain's (a measured displacement
/// is always written in scientific form), anything else must be a number.
pub(crate) fn disp_of_cell<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> std::result::Result<Option<f64>, D::Error> {
    let cell = String::deserialize(d)?;
    if cell == "0" {
        return Ok(None);
    }
    cell.parse()
        .map(Some)
        .map_err(|_| serde::de::Error::custom(format!("'{cell}' is not a number")))
}

/// What to do about a damaged wedge table.
pub const HINT: &str =
    "regenerate it with janssen study models/scenes/wedge.toml (or restore it from git)";

/// The columns of `wedge.csv` ([`WedgeRow`]'s, checked by a test).
pub const COLUMNS: &str = "id,x,y,r,dx,dy,wall,role";

/// CSV of the displacements (`wedge.csv`, rows [`WedgeRow`]; role: risen / wedge / added /
/// ""), after a `# width_sigma=W` line.
pub fn csv(f: &WedgeFinding, added_xy: (f64, f64, f64), width: f64) -> Result<String> {
    let mut s = format!(
        "# wedge test (simulated, 2D DEM, frictionless, FIRE)\n# width_sigma={width}\n{COLUMNS}\n"
    );
    let mut rows: Vec<WedgeRow> = f
        .disks
        .iter()
        .map(|d| WedgeRow {
            id: d.id,
            x: d.x,
            y: d.y,
            r: d.r,
            dx: Some(d.dx),
            dy: Some(d.dy),
            wall: d.wall,
            role: if f.risen.iter().any(|r| r.disk == d.id) {
                "risen"
            } else if f.risen.iter().any(|r| r.wedge == Some(d.id)) {
                "wedge"
            } else {
                ""
            }
            .into(),
        })
        .collect();
    rows.push(WedgeRow {
        id: f.added,
        x: added_xy.0,
        y: added_xy.1,
        r: added_xy.2,
        dx: None,
        dy: None,
        wall: None,
        role: "added".into(),
    });
    for r in &rows {
        s.push_str(&typed::csv_line(r)?);
        s.push('\n');
    }
    Ok(s)
}

/// Reads `wedge.csv`: the slot width from its `# width_sigma=W` line (None without one) and
/// the rows through [`WedgeRow`].
pub fn read_csv(path: &std::path::Path) -> Result<(Option<f64>, Vec<WedgeRow>)> {
    let text = std::fs::read_to_string(path).map_err(|e| crate::error::Error::io(path, e))?;
    let width = text
        .lines()
        .filter_map(|l| l.strip_prefix('#'))
        .find_map(|c| c.trim().strip_prefix("width_sigma="))
        .and_then(|v| v.trim().parse::<f64>().ok());
    let rows = typed::parse_csv(&text, &path.display().to_string(), HINT)?;
    Ok((width, rows))
}

/// Smallest upward displacement that counts as a rise in the 2D wedge finding \[σ\]; the FIRE
/// residual makes the displacement error ~1e-12σ (see wedge.toml).
pub const RISE_THRESHOLD: f64 = 1e-8;

/// The finding in words, as `janssen study` prints it and `summary.json` records it.
pub fn finding_text(f: &WedgeFinding) -> String {
    if f.risen.is_empty() {
        return format!(
            "wedge: none of the {} wall-touching disks rose after disk {} was added",
            f.wall_disks, f.added
        );
    }
    let parts: Vec<String> = f
        .risen
        .iter()
        .map(|r| {
            let w = match r.wedge {
                Some(c) => format!(
                    "wedge disk {c} (moved {:.2e} σ outward, pushes it up with {:.3} Mg)",
                    r.wedge_outward, r.wedge_push_up
                ),
                None => "no wedge found".into(),
            };
            format!(
                "disk {} ({} wall, {:.1} σ below the top) rose {:.2e} σ — {w}",
                r.disk, r.wall, r.depth, r.dy
            )
        })
        .collect();
    format!(
        "wedge: added disk {}; {} of {} wall-touching disks rose:\n  {}",
        f.added,
        f.risen.len(),
        f.wall_disks,
        parts.join("\n  ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_wedge_table_reads_and_round_trips() {
        let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/dem2d/wedge/wedge.csv");
        let (w, rows) = read_csv(&p).unwrap();
        assert_eq!(w, Some(6.0));
        assert_eq!(typed::csv_header(&rows[0]).unwrap(), COLUMNS);
        let added: Vec<&WedgeRow> = rows.iter().filter(|r| r.role == "added").collect();
        assert_eq!(added.len(), 1);
        assert_eq!(added[0].dx, None);
        let text = std::fs::read_to_string(&p).unwrap();
        for (row, line) in rows.iter().zip(text.lines().skip(3)) {
            assert_eq!(typed::csv_line(row).unwrap(), line);
        }
    }
}
