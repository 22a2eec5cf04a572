//! A run's end state as plain data for its picture ([`SnapshotView`]), and the hook,
//! [`DrawSnapshot`], through which [`super::simulate`] has `snapshot.svg` drawn. The engine
//! does not draw (plotting is a layer above `dem`): the caller passes the drawing function,
//! `janssen::plot::dem::snapshot`.

use super::dim::dot;
use super::walls::WallGeometry;
use super::EngineN;
use crate::error::Result;
use std::path::Path;

/// What the snapshot figure shows: grains, walls and contacts at the end of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct SnapshotView {
    /// Spheres in a cylinder (a side view is drawn) rather than disks in a slot.
    pub three_d: bool,
    /// Slot width or cylinder diameter \[σ\].
    pub width: f64,
    /// Height of the highest grain top \[σ\].
    pub top: f64,
    /// The side walls are on.
    pub side: bool,
    /// The floor is on.
    pub bottom: bool,
    /// Horizontal coordinate of each grain (x) \[σ\].
    pub x: Vec<f64>,
    /// Height of each grain \[σ\].
    pub up: Vec<f64>,
    /// Radius of each grain \[σ\].
    pub radius: Vec<f64>,
    /// Every contact: grain i, grain j (`None`: a wall) and |F_n| \[Mg\].
    pub contacts: Vec<(usize, Option<usize>, f64)>,
}

impl SnapshotView {
    /// The view of an engine's current state.
    pub fn of<D: WallGeometry>(eng: &EngineN<D>) -> Self {
        let n = eng.n();
        SnapshotView {
            three_d: D::N == 3,
            width: eng.walls.width,
            top: eng.top(),
            side: eng.walls.side,
            bottom: eng.walls.bottom,
            x: (0..n).map(|i| eng.pos(i)[0]).collect(),
            up: (0..n).map(|i| eng.up(i)).collect(),
            radius: eng.radius.clone(),
            contacts: eng
                .contacts()
                .iter()
                .map(|c| (c.i, c.j, dot::<D>(&c.fn_v, &c.fn_v).sqrt()))
                .collect(),
        }
    }
}

/// Draws a [`SnapshotView`] with a title to an SVG file (`janssen::plot::dem::snapshot`).
pub type DrawSnapshot = fn(&SnapshotView, &str, &Path) -> Result<()>;
