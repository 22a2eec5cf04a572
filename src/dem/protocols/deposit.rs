//! Sequential deposition (paper protocol): insert one grain at a random horizontal position
//! just above the pile top (+ drop height), relax to equilibrium, record base force, wall
//! friction and the state, repeat. 2D: x uniform in [R, W − R]; 3D: the centre uniform in the
//! disc of radius D/2 − R around the axis (as `janssen lammps deck`). Insertion n draws its
//! position and diameter from an RNG derived from (seed, n) only, so a resumed run makes
//! exactly the same choices as an uninterrupted one, and a LAMMPS deck can be given the same
//! positions.

use super::relax::{relax_traced, residual, Residual, Trace};
use super::{Guard, RelaxParams, RelaxReport};
use crate::dem::dim::Dim;
use crate::dem::engine::EngineN;
use crate::dem::scene::{InsertRule, Scene};
use crate::dem::walls::{WallGeometry, BOTTOM};
use crate::error::Result;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Header of the per-insertion CSV (the fit toolkit reads these columns).
pub const CSV_COLUMNS: &str =
    "n,height_sigma,added_mass_M,apparent_mass_M,wall_friction_M,kinetic_energy,steps";
/// Header of the per-insertion wall-contact CSV (2D).
pub const WALL_CSV_COLUMNS: &str =
    "n,disk,wall,x_sigma,y_sigma,depth_sigma,f_n,f_t,f_t_over_mu_f_n";

/// Insertion parameters (from `[protocol]`).
#[derive(Debug, Clone, Copy)]
pub struct DepositParams {
    /// Grains to insert at most.
    pub n_insert: usize,
    /// Stop at the first settled record whose pile top reaches this height (0 = never).
    pub target_height: f64,
    /// Gap between pile top and the new grain's bottom \[σ\].
    pub drop_height: f64,
    /// Diameter of inserted grains \[σ\].
    pub diameter: f64,
    /// Relative polydispersity of inserted grains.
    pub polydispersity: f64,
    /// Initial downward speed.
    pub speed: f64,
    /// Insert on the axis instead of at a uniform random position.
    pub center: bool,
    /// Scene seed.
    pub seed: u64,
    /// Equilibrium thresholds.
    pub relax: RelaxParams,
    /// Grains inserted together before each relaxation.
    pub chunk: usize,
    /// Observe every relaxation every this many steps for its anatomy (0 = not traced).
    pub trace_every: u64,
}

impl DepositParams {
    /// From a scene.
    pub fn from_scene(scene: &Scene) -> DepositParams {
        // another kind has no insertion keys: the defaults
        let p = scene.protocol.deposit().cloned().unwrap_or_default();
        DepositParams {
            n_insert: p.n_insert,
            target_height: p.target_height,
            drop_height: p.drop_height,
            diameter: p.insert_diameter,
            polydispersity: p.insert_polydispersity,
            speed: p.insert_speed,
            center: p.insert_rule == InsertRule::Center,
            seed: scene.seed,
            relax: RelaxParams::from_scene(scene),
            chunk: p.chunk.max(1),
            trace_every: if scene.output.anatomy {
                (p.relaxation.check_every / 10).max(1)
            } else {
                0
            },
        }
    }
}

/// One side-wall contact of a relaxed pile.
#[derive(Debug, Clone, Copy)]
pub struct WallContact<D: Dim> {
    /// Grain index.
    pub disk: usize,
    /// Wall index (2D: walls::LEFT or RIGHT; 3D: walls::SIDE).
    pub wall: usize,
    /// Grain centre.
    pub pos: D::V,
    /// Depth below the pile top \[σ\].
    pub depth: f64,
    /// Normal force magnitude \[Mg\].
    pub f_n: f64,
    /// Vertical friction force on the grain (positive = up, supportive) \[Mg\].
    pub f_t: f64,
}

/// What is recorded after each insertion.
#[derive(Debug, Clone)]
pub struct InsertionRecord<D: Dim> {
    /// Number of grains inserted so far (1-based).
    pub n: usize,
    /// Pile top max(up + R) \[σ\].
    pub height: f64,
    /// Total mass of the grains \[M\].
    pub added_mass: f64,
    /// Base force / g \[M\].
    pub apparent_mass: f64,
    /// Vertical total of the side walls' tangential forces / g (positive = supportive) \[M\].
    pub wall_friction: f64,
    /// Kinetic energy at the end of the relaxation \[Mgσ\].
    pub kinetic_energy: f64,
    /// Steps of this insertion.
    pub steps: u64,
    /// Relaxation outcome.
    pub relax: RelaxReport,
    /// Side-wall contacts.
    pub wall_contacts: Vec<WallContact<D>>,
    /// Where the steps went and who holds the residual energy (`[output] anatomy`).
    pub anatomy: Option<(Trace, Residual)>,
}

impl<D: Dim> InsertionRecord<D> {
    /// The CSV row (fixed formatting: same state, same bytes).
    pub fn csv_row(&self) -> String {
        let row = crate::dem::run_files::deposit::DepositRow {
            n: self.n,
            height: self.height,
            added_mass: self.added_mass,
            apparent_mass: self.apparent_mass,
            wall_friction: self.wall_friction,
            kinetic_energy: self.kinetic_energy,
            steps: self.steps,
        };
        crate::io::typed::csv_line(&row).unwrap_or_default()
    }

    /// Wall-contact CSV rows (2D layout); `mu_wall` scales the mobilisation column.
    pub fn wall_rows(&self, mu_wall: f64) -> Vec<String> {
        self.wall_contacts
            .iter()
            .map(|c| {
                let mob = if mu_wall > 0.0 && c.f_n > 0.0 {
                    c.f_t / (mu_wall * c.f_n)
                } else {
                    0.0
                };
                let row = crate::dem::run_files::deposit::WallContactRow {
                    n: self.n,
                    disk: c.disk,
                    wall: crate::dem::walls::Wall::of_slot(c.wall),
                    x: c.pos[0],
                    y: c.pos[1],
                    depth: c.depth,
                    f_n: c.f_n,
                    f_t: c.f_t,
                    mobilisation: mob,
                };
                crate::io::typed::csv_line(&row).unwrap_or_default()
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

/// Diameter and horizontal position (x, y; y unused in 2D) of insertion `n` (0-based) into a
/// container of lateral size `size` (slot width or cylinder diameter).
pub fn insertion<D: Dim>(p: &DepositParams, size: f64, n: usize) -> (f64, [f64; 2]) {
    let mut rng = insertion_rng(p.seed, n);
    let u: f64 = rng.gen();
    let v: f64 = rng.gen();
    let d = p.diameter * (1.0 + p.polydispersity * (2.0 * u - 1.0));
    let r = 0.5 * d;
    if D::N == 2 {
        let x = if p.center {
            0.5 * size
        } else {
            r + (size - d) * v
        };
        (d, [x, 0.0])
    } else if p.center {
        (d, [0.0, 0.0])
    } else {
        let w: f64 = rng.gen();
        let rho = (0.5 * size - r) * v.sqrt();
        let th = 2.0 * std::f64::consts::PI * w;
        (d, [rho * th.cos(), rho * th.sin()])
    }
}

/// Heights of a chunk's grains above (pile top + drop height), from their diameters and
/// horizontal positions only: each grain as low as it can be without overlapping an earlier
/// grain of the chunk, its bottom no lower than the pile top + drop height. A chunk of one
/// grain gets R, as in one-at-a-time deposition.
pub fn chunk_offsets<D: Dim>(grains: &[(f64, [f64; 2])]) -> Vec<f64> {
    let mut off: Vec<f64> = Vec::with_capacity(grains.len());
    for (j, &(dj, xyj)) in grains.iter().enumerate() {
        let rj = 0.5 * dj;
        let mut h = rj;
        for (i, &(di, xyi)) in grains[..j].iter().enumerate() {
            let sum = 0.5 * di + rj;
            let dx = xyj[0] - xyi[0];
            let dy = if D::N == 3 { xyj[1] - xyi[1] } else { 0.0 };
            let d2 = dx * dx + dy * dy;
            if d2 < sum * sum {
                h = h.max(off[i] + (sum * sum - d2).sqrt());
            }
        }
        off.push(h);
    }
    off
}

/// Inserts grains `n..n + k` (0-based) above the pile, non-overlapping ([`chunk_offsets`]).
pub fn insert_chunk<D: WallGeometry>(eng: &mut EngineN<D>, p: &DepositParams, n: usize, k: usize) {
    let grains: Vec<(f64, [f64; 2])> = (n..n + k)
        .map(|m| insertion::<D>(p, eng.walls.width, m))
        .collect();
    let off = chunk_offsets::<D>(&grains);
    let base = eng.top() + p.drop_height;
    for (&(d, xy), o) in grains.iter().zip(off) {
        let up = base + o;
        let pos = D::vec(|k| if k == D::UP { up } else { xy[k] });
        let vel = D::vec(|k| if k == D::UP { -p.speed } else { 0.0 });
        eng.add_grain(pos, d, vel, D::W::default());
    }
}

/// Inserts grain number `n` (0-based) above the pile.
pub fn insert<D: WallGeometry>(eng: &mut EngineN<D>, p: &DepositParams, n: usize) {
    insert_chunk(eng, p, n, 1)
}

/// Records the relaxed state.
pub fn record<D: WallGeometry>(
    eng: &EngineN<D>,
    n: usize,
    steps: u64,
    relax: RelaxReport,
) -> InsertionRecord<D> {
    let top = eng.top();
    let wt = &eng.wall_totals;
    let mut wall_contacts = vec![];
    for i in 0..eng.n() {
        for c in eng.wall_contacts_of(i) {
            if c.wall != BOTTOM {
                let f_n = crate::dem::dim::dot::<D>(&c.fn_v, &c.fn_v).sqrt();
                wall_contacts.push(WallContact {
                    disk: c.i,
                    wall: c.wall,
                    pos: eng.pos(c.i),
                    depth: top - eng.up(c.i),
                    f_n,
                    f_t: c.ft_v[D::UP],
                });
            }
        }
    }
    // Reduced units: forces are in M g with g = 1.
    InsertionRecord {
        n,
        height: top,
        added_mass: eng.mass.iter().sum(),
        apparent_mass: wt[BOTTOM].force[D::UP],
        wall_friction: eng.wall_vertical_force(),
        kinetic_energy: eng.kinetic_energy(),
        steps,
        relax,
        wall_contacts,
        anatomy: None,
    }
}

/// Runs insertions `start..p.n_insert` (0-based), `p.chunk` grains per relaxation, stopping
/// at the first record whose pile top reaches the target height (settled or not: a run whose
/// relaxations hit the step cap still ends where it was asked to); `on_insert` gets the engine
/// and each record (the caller writes the CSVs and a checkpoint there). Returns the number of
/// grains inserted in total.
pub fn deposit<D: WallGeometry>(
    eng: &mut EngineN<D>,
    guard: &mut Guard<D>,
    p: &DepositParams,
    start: usize,
    mut on_insert: impl FnMut(&EngineN<D>, &InsertionRecord<D>) -> Result<()>,
) -> Result<usize> {
    let mut n = start;
    while n < p.n_insert {
        let k = p.chunk.min(p.n_insert - n);
        let new_from = eng.n();
        insert_chunk(eng, p, n, k);
        let mut trace = (p.trace_every > 0).then(|| Trace::new(p.trace_every, new_from));
        let rp = RelaxParams {
            new_from,
            ..p.relax
        };
        let rep = relax_traced(eng, guard, &rp, trace.as_mut())?;
        n += k;
        let mut rec = record(eng, n, rep.steps, rep);
        rec.anatomy = trace.map(|t| (t, residual(eng, new_from)));
        on_insert(eng, &rec)?;
        if reached(p, &rec) {
            return Ok(n);
        }
    }
    Ok(p.n_insert)
}

/// Whether a record ends the deposition: its pile top is at the target height, settled or
/// not.
pub fn reached<D: Dim>(p: &DepositParams, rec: &InsertionRecord<D>) -> bool {
    p.target_height > 0.0 && rec.height >= p.target_height
}
