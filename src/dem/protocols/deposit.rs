//! Sequential deposition (paper protocol): insert one disk at a random x just above the pile
//! top (+ drop height), relax to equilibrium, record base force, wall friction and the state,
//! repeat. Insertion n draws its position and diameter from an RNG derived from (seed, n) only,
//! so a resumed run makes exactly the same choices as an uninterrupted one.

use super::{relax::relax, Guard, RelaxParams, RelaxReport};
use crate::dem::engine::Engine;
use crate::dem::scene::Scene;
use crate::dem::walls::{BOTTOM, LEFT, NAMES, RIGHT};
use crate::error::Result;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Header of the per-insertion CSV (the fit toolkit reads these columns).
pub const CSV_COLUMNS: &str =
    "n,height_sigma,added_mass_M,apparent_mass_M,wall_friction_M,kinetic_energy,steps";
/// Header of the per-insertion wall-contact CSV.
pub const WALL_CSV_COLUMNS: &str =
    "n,disk,wall,x_sigma,y_sigma,depth_sigma,f_n,f_t,f_t_over_mu_f_n";

/// Insertion parameters (from `[protocol]`).
#[derive(Debug, Clone, Copy)]
pub struct DepositParams {
    /// Disks to insert in total.
    pub n_insert: usize,
    /// Gap between pile top and the new disk's bottom [σ].
    pub drop_height: f64,
    /// Diameter of inserted disks [σ].
    pub diameter: f64,
    /// Relative polydispersity of inserted disks.
    pub polydispersity: f64,
    /// Initial downward speed.
    pub speed: f64,
    /// Insert at the slot centre instead of a uniform random x.
    pub center: bool,
    /// Scene seed.
    pub seed: u64,
    /// Equilibrium thresholds.
    pub relax: RelaxParams,
}

impl DepositParams {
    /// From a scene.
    pub fn from_scene(scene: &Scene) -> DepositParams {
        let p = &scene.protocol;
        DepositParams {
            n_insert: p.n_insert,
            drop_height: p.drop_height,
            diameter: p.insert_diameter,
            polydispersity: p.insert_polydispersity,
            speed: p.insert_speed,
            center: p.insert_rule == "center",
            seed: scene.seed,
            relax: RelaxParams::from_scene(scene),
        }
    }
}

/// One wall contact of a relaxed pile.
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub struct WallContact {
    /// Disk index.
    pub disk: usize,
    /// Wall index (walls::LEFT or RIGHT).
    pub wall: usize,
    /// Disk centre.
    pub x: f64,
    /// Disk centre.
    pub y: f64,
    /// Depth below the pile top [σ].
    pub depth: f64,
    /// Normal force magnitude [Mg].
    pub f_n: f64,
    /// Vertical friction force on the disk (positive = up, supportive) [Mg].
    pub f_t: f64,
}

/// What is recorded after each insertion.
#[derive(Debug, Clone, serde::Serialize)]
pub struct InsertionRecord {
    /// Number of disks inserted so far (1-based).
    pub n: usize,
    /// Pile top max(y + R) [σ].
    pub height: f64,
    /// Total mass of the disks [M].
    pub added_mass: f64,
    /// Base force / g [M].
    pub apparent_mass: f64,
    /// Vertical total of the side walls' tangential forces / g (positive = supportive) [M].
    pub wall_friction: f64,
    /// Kinetic energy at the end of the relaxation [Mgσ].
    pub kinetic_energy: f64,
    /// Steps of this insertion.
    pub steps: u64,
    /// Relaxation outcome.
    pub relax: RelaxReport,
    /// Side-wall contacts.
    pub wall_contacts: Vec<WallContact>,
}

impl InsertionRecord {
    /// The CSV row (fixed formatting: same state, same bytes).
    pub fn csv_row(&self) -> String {
        format!(
            "{},{:.6},{:.6},{:.9},{:.9},{:.6e},{}",
            self.n,
            self.height,
            self.added_mass,
            self.apparent_mass,
            self.wall_friction,
            self.kinetic_energy,
            self.steps
        )
    }

    /// Wall-contact CSV rows; `mu_wall` scales the mobilisation column.
    pub fn wall_rows(&self, mu_wall: f64) -> Vec<String> {
        self.wall_contacts
            .iter()
            .map(|c| {
                let mob = if mu_wall > 0.0 && c.f_n > 0.0 {
                    c.f_t / (mu_wall * c.f_n)
                } else {
                    0.0
                };
                format!(
                    "{},{},{},{:.6},{:.6},{:.6},{:.9e},{:.9e},{:.6}",
                    self.n, c.disk, NAMES[c.wall], c.x, c.y, c.depth, c.f_n, c.f_t, mob
                )
            })
            .collect()
    }
}

/// The RNG of insertion `n` (0-based), from (seed, n) only.
pub fn insertion_rng(seed: u64, n: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xd1b5_4a32_d192_ed03);
    rng.set_stream(n as u64);
    rng
}

/// Inserts disk number `n` (0-based) above the pile.
pub fn insert(eng: &mut Engine, p: &DepositParams, n: usize) {
    let mut rng = insertion_rng(p.seed, n);
    let u: f64 = rng.gen();
    let v: f64 = rng.gen();
    let d = p.diameter * (1.0 + p.polydispersity * (2.0 * u - 1.0));
    let r = 0.5 * d;
    let w = eng.walls.width;
    let x = if p.center { 0.5 * w } else { r + (w - d) * v };
    let y = eng.top() + p.drop_height + r;
    eng.add_disk(x, y, d, 0.0, -p.speed, 0.0);
}

/// Records the relaxed state.
pub fn record(eng: &Engine, n: usize, steps: u64, relax: RelaxReport) -> InsertionRecord {
    let top = eng.top();
    let wt = &eng.wall_totals;
    let mut wall_contacts = vec![];
    for c in eng.contacts() {
        if c.j.is_none() && (c.wall == LEFT || c.wall == RIGHT) {
            let f_n = (c.fn_xy[0] * c.fn_xy[0] + c.fn_xy[1] * c.fn_xy[1]).sqrt();
            wall_contacts.push(WallContact {
                disk: c.i,
                wall: c.wall,
                x: eng.x[c.i],
                y: eng.y[c.i],
                depth: top - eng.y[c.i],
                f_n,
                f_t: c.ft_xy[1],
            });
        }
    }
    // Reduced units: forces are in M g with g = 1.
    InsertionRecord {
        n,
        height: top,
        added_mass: eng.mass.iter().sum(),
        apparent_mass: wt[BOTTOM].force[1],
        wall_friction: wt[LEFT].tangential[1] + wt[RIGHT].tangential[1],
        kinetic_energy: eng.kinetic_energy(),
        steps,
        relax,
        wall_contacts,
    }
}

/// Runs insertions `start..p.n_insert` (0-based); `on_insert` gets the engine and each record
/// (the CLI writes the CSVs and a checkpoint there).
pub fn deposit(
    eng: &mut Engine,
    guard: &mut Guard,
    p: &DepositParams,
    start: usize,
    mut on_insert: impl FnMut(&Engine, &InsertionRecord) -> Result<()>,
) -> Result<()> {
    for n in start..p.n_insert {
        insert(eng, p, n);
        let rep = relax(eng, guard, &p.relax)?;
        let rec = record(eng, n + 1, rep.steps, rep);
        on_insert(eng, &rec)?;
    }
    Ok(())
}
