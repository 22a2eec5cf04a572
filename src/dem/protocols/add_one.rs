//! The wedge test (paper Fig. 4b): relax a packing, add one disk, relax again, and report the
//! equilibrium displacement of every disk.

use super::{fire::fire, fire::FireParams, relax::relax, Guard, RelaxParams, RelaxReport};
use crate::dem::engine::Engine;
use crate::error::Result;

/// Where to add the disk.
#[derive(Debug, Clone, Copy)]
pub struct AddOne {
    /// x of the added disk.
    pub x: f64,
    /// y of the added disk (ignored with `on_top`).
    pub y: f64,
    /// Diameter.
    pub diameter: f64,
    /// Place it just above the pile top (gap `gap`) at x.
    pub on_top: bool,
    /// Gap above the top when `on_top`.
    pub gap: f64,
    /// Use FIRE (frictionless scenes).
    pub fire: bool,
}

impl AddOne {
    /// The disk a scene's `[protocol]` asks to add (`add_x`, `add_y`, `add_diameter`,
    /// `add_on_top`, gap `drop_height`, `fire`).
    pub fn from_scene(scene: &crate::dem::Scene) -> AddOne {
        let p = &scene.protocol;
        AddOne {
            x: p.add_x,
            y: p.add_y,
            diameter: p.add_diameter,
            on_top: p.add_on_top,
            gap: p.drop_height,
            fire: p.fire,
        }
    }
}

/// Result: relax reports and per-disk displacements (dx, dy) of the original disks.
#[derive(Debug, Clone)]
pub struct AddOneResult {
    /// First relaxation.
    pub before: RelaxReport,
    /// Second relaxation.
    pub after: RelaxReport,
    /// Positions before adding.
    pub x0: Vec<(f64, f64)>,
    /// Displacements of the original disks.
    pub displacement: Vec<(f64, f64)>,
}

/// Runs the wedge test.
pub fn add_one(
    eng: &mut Engine,
    guard: &mut Guard,
    p: &RelaxParams,
    a: &AddOne,
) -> Result<AddOneResult> {
    let go = |eng: &mut Engine, guard: &mut Guard| {
        if a.fire {
            fire(eng, guard, p, &FireParams::default())
        } else {
            relax(eng, guard, p)
        }
    };
    let before = go(eng, guard)?;
    let n0 = eng.n();
    let x0: Vec<(f64, f64)> = (0..n0).map(|i| (eng.x[i], eng.y[i])).collect();
    let y = if a.on_top {
        eng.top() + a.gap + 0.5 * a.diameter
    } else {
        a.y
    };
    eng.add_disk(a.x, y, a.diameter, 0.0, 0.0, 0.0);
    let after = go(eng, guard)?;
    let displacement = (0..n0)
        .map(|i| (eng.x[i] - x0[i].0, eng.y[i] - x0[i].1))
        .collect();
    Ok(AddOneResult {
        before,
        after,
        x0,
        displacement,
    })
}
