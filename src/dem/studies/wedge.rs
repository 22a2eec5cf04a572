//! The wedge test (paper Fig. 4b) analysed: on a frictionless packing relaxed by FIRE, one disk
//! **a** is added on top; every disk's equilibrium displacement is measured. The automatic
//! finding names the wall-touching disks **b** that moved *up*, and for each the wedge **c**:
//! a disk in contact with b, below it, that moved outward (towards b's wall) — pushed sideways by
//! the load from above, c drives b up along the wall.

use crate::dem::dim::Two;
use crate::dem::engine::Engine;
use crate::dem::protocols::add_one::{add_one, AddOne, AddOneResult};
use crate::dem::protocols::{Guard, RelaxParams};
use crate::dem::walls::{LEFT, RIGHT};
use crate::error::Result;

/// One disk of the wedge test.
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub struct WedgeDisk {
    /// Disk id.
    pub id: usize,
    /// Centre before the addition [σ].
    pub x: f64,
    /// Centre before the addition [σ].
    pub y: f64,
    /// Radius [σ].
    pub r: f64,
    /// Displacement [σ].
    pub dx: f64,
    /// Displacement [σ].
    pub dy: f64,
    /// Wall touched before the addition (`"left"`, `"right"` or `""`).
    pub wall: &'static str,
}

/// A risen wall disk and its wedge.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Rise {
    /// The wall disk b that moved up.
    pub disk: usize,
    /// Its wall.
    pub wall: &'static str,
    /// Its upward displacement [σ].
    pub dy: f64,
    /// Height of b below the pile top [σ].
    pub depth: f64,
    /// The wedge c (None if no neighbour below moved outward).
    pub wedge: Option<usize>,
    /// Outward displacement of c [σ].
    pub wedge_outward: f64,
    /// Normal force c exerts on b after the addition [Mg] (vertical component, + = up).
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
    /// Rise threshold [σ] (far above the displacement error).
    pub threshold: f64,
    /// Largest |displacement| [σ].
    pub max_displacement: f64,
    /// Max net force after each FIRE relaxation [Mg].
    pub residual_before: f64,
    /// Max net force after each FIRE relaxation [Mg].
    pub residual_after: f64,
}

/// Which side wall a disk at `x` with radius `r` touches in a slot of width `w`.
pub fn touching_wall(x: f64, r: f64, w: f64) -> &'static str {
    if x < r {
        "left"
    } else if x > w - r {
        "right"
    } else {
        ""
    }
}

/// Runs the add-one test and analyses it. `threshold`: smallest rise that counts [σ].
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
    let contacts = eng.contacts();
    let top = eng.top();
    let mut risen = vec![];
    for b in disks
        .iter()
        .filter(|d| !d.wall.is_empty() && d.dy > threshold)
    {
        let outward = |c: &WedgeDisk| if b.wall == "left" { -c.dx } else { c.dx };
        let mut best: Option<(usize, f64, f64)> = None;
        for ct in &contacts {
            let (other, sign) = match ct.j {
                Some(j) if ct.i == b.id => (j, 1.0),
                Some(j) if j == b.id => (ct.i, -1.0),
                _ => continue,
            };
            if other >= disks.len() {
                continue; // the added disk itself
            }
            let c = &disks[other];
            // fn_v is the force on i; the push of c on b, vertical component:
            let push_up = sign * ct.fn_v[1];
            if c.y < b.y
                && outward(c) > 0.0
                && push_up > 0.0
                && best.map(|bb| outward(c) > bb.1).unwrap_or(true)
            {
                best = Some((other, outward(c), push_up));
            }
        }
        risen.push(Rise {
            disk: b.id,
            wall: b.wall,
            dy: b.dy,
            depth: top - b.y,
            wedge: best.map(|b| b.0),
            wedge_outward: best.map(|b| b.1).unwrap_or(0.0),
            wedge_push_up: best.map(|b| b.2).unwrap_or(0.0),
        });
    }
    risen.sort_by(|a, b| b.dy.total_cmp(&a.dy));
    let _ = (LEFT, RIGHT);
    WedgeFinding {
        added: disks.len(),
        disks: disks.to_vec(),
        risen,
        wall_disks: disks.iter().filter(|d| !d.wall.is_empty()).count(),
        threshold,
        max_displacement: disks.iter().map(|d| d.dx.hypot(d.dy)).fold(0.0, f64::max),
        residual_before: res.before.max_force,
        residual_after: res.after.max_force,
    }
}

/// CSV of the displacements: `id,x,y,r,dx,dy,wall,role` (role: risen / wedge / added / "").
pub fn csv(f: &WedgeFinding, added_xy: (f64, f64, f64), width: f64) -> String {
    let mut s = format!(
        "# wedge test (simulated, 2D DEM, frictionless, FIRE)\n# width_sigma={width}\nid,x,y,r,dx,dy,wall,role\n"
    );
    for d in &f.disks {
        let role = if f.risen.iter().any(|r| r.disk == d.id) {
            "risen"
        } else if f.risen.iter().any(|r| r.wedge == Some(d.id)) {
            "wedge"
        } else {
            ""
        };
        s.push_str(&format!(
            "{},{:.12},{:.12},{:.6},{:.9e},{:.9e},{},{}\n",
            d.id, d.x, d.y, d.r, d.dx, d.dy, d.wall, role
        ));
    }
    s.push_str(&format!(
        "{},{:.12},{:.12},{:.6},0,0,,added\n",
        f.added, added_xy.0, added_xy.1, added_xy.2
    ));
    s
}
