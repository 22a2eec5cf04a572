//! The wedge test (paper Fig. 4b): relax a packing, add one grain, relax again, and report the
//! equilibrium displacement of every grain (disks or spheres).

use super::{fire::fire, fire::FireParams, relax::relax, Guard, RelaxParams, RelaxReport};
use crate::dem::dim::Dim;
use crate::dem::engine::EngineN;
use crate::dem::walls::WallGeometry;
use crate::error::Result;

/// What to add (from `[protocol]`).
#[derive(Debug, Clone, Copy)]
pub struct AddOne {
    /// x of the added grain \[σ\].
    pub x: f64,
    /// y of the added grain \[σ\] (2D: its height unless `on_top`; 3D: horizontal, and the
    /// grain is always dropped on top).
    pub y: f64,
    /// Diameter \[σ\].
    pub diameter: f64,
    /// Drop it just above the pile top (gap `gap`) instead of at its given height.
    pub on_top: bool,
    /// Gap above the pile top \[σ\].
    pub gap: f64,
    /// Relax with FIRE (frictionless scenes) instead of damped dynamics.
    pub fire: bool,
}

impl AddOne {
    /// From a scene.
    pub fn from_scene(scene: &crate::dem::Scene) -> AddOne {
        // another kind has no addition keys: the defaults
        let p = scene.protocol.add_one().cloned().unwrap_or_default();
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

/// The outcome: both relaxations, positions before, displacements.
#[derive(Debug, Clone)]
pub struct AddOneResult<D: Dim> {
    /// First relaxation.
    pub before: RelaxReport,
    /// Second relaxation.
    pub after: RelaxReport,
    /// Positions of the original grains before the addition.
    pub x0: Vec<D::V>,
    /// Their displacements.
    pub displacement: Vec<D::V>,
}

/// Runs the protocol.
pub fn add_one<D: WallGeometry>(
    eng: &mut EngineN<D>,
    guard: &mut Guard<D>,
    p: &RelaxParams,
    a: &AddOne,
) -> Result<AddOneResult<D>> {
    let go = |eng: &mut EngineN<D>, guard: &mut Guard<D>, p: &RelaxParams| {
        if a.fire {
            fire(eng, guard, p, &FireParams::default())
        } else {
            relax(eng, guard, p)
        }
    };
    let before = go(eng, guard, p)?;
    let n0 = eng.n();
    let x0: Vec<D::V> = (0..n0).map(|i| eng.pos(i)).collect();
    let up = if a.on_top || D::N == 3 {
        eng.top() + a.gap + 0.5 * a.diameter
    } else {
        a.y
    };
    let pos = D::vec(|k| if k == D::UP { up } else { [a.x, a.y][k] });
    eng.add_grain(pos, a.diameter, D::V::default(), D::W::default());
    let after = go(eng, guard, &RelaxParams { new_from: n0, ..*p })?;
    let displacement = (0..n0)
        .map(|i| {
            let p = eng.pos(i);
            D::vec(|k| p[k] - x0[i][k])
        })
        .collect();
    Ok(AddOneResult {
        before,
        after,
        x0,
        displacement,
    })
}
