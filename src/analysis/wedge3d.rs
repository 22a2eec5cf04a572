//! The wedge test in 3D (paper Fig. 4b, "the same scenario occurs in three dimensions"):
//! spheres in a cylinder, frictionless, relaxed by FIRE; one sphere **a** is dropped on top and
//! the packing relaxed again. The finding is the 2D one ([`super::wedge::find_rises`]): wall
//! spheres **b** (touching the cylinder before the addition) that moved up, and for each its
//! wedge **c**, a sphere in contact below b that moved radially outward towards b's wall
//! contact and pushes b up.
//!
//! Two things differ from the slot:
//! - A frictionless cylinder has a zero mode, the rigid rotation of the packing about its axis
//!   (the wall's forces are radial, the floor's vertical), so FIRE leaves it at an arbitrary
//!   angle. Its angle θ is fitted (a weighted median of the grains' own angles, robust to a few
//!   grains that rearrange) and removed from every displacement before the analysis.
//! - The displacement error of a relaxation is measured, not only estimated: after the second
//!   relaxation FIRE is run on to tolerances 100× tighter, and the largest change of any
//!   grain (rotation removed) is the `noise` the rise threshold must stand well above.

use super::wedge::{disp_e6, disp_of_cell, find_rises, Moved, Rise};
use crate::dem::engine::Engine3;
use crate::dem::protocols::add_one::{add_one, AddOne};
use crate::dem::protocols::fire::{fire, FireParams};
use crate::dem::protocols::{not_converged, Guard, RelaxParams, RelaxReport};
use crate::dem::scene::Scene;
use crate::dem::walls::Wall;
use crate::error::Result;
use crate::io::typed::{self, fmt};
use crate::io::write_atomic;
use crate::stats::mean;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A packing whose largest displacement (rotation removed) exceeds this has rearranged
/// (plastic event) rather than responded elastically \[σ\]: 200 × the elastic scale, the
/// added weight over one contact's stiffness (1 Mg / 2·10⁵ Mg/σ = 5·10⁻⁶ σ).
pub const REARRANGED: f64 = 1e-3;

/// The 3D finding of one packing.
#[derive(Debug, Clone)]
pub struct Wedge3Finding {
    /// Every original sphere, displacements with the rigid rotation removed.
    pub grains: Vec<Moved>,
    /// Radii of the original spheres \[σ\].
    pub radius: Vec<f64>,
    /// The added sphere: centre after the relaxation and radius \[σ\].
    pub added: ([f64; 3], f64),
    /// Risen wall spheres, largest rise first.
    pub risen: Vec<Rise>,
    /// The control: wall spheres that sank by more than the threshold, with a "wedge" found by
    /// the same criterion (it looks only at the neighbours' outward motion and push); `dy` is
    /// the sinking (> 0). If wedges drive the rises, risen spheres have one more often.
    pub sunk: Vec<Rise>,
    /// Wall-touching spheres before the addition.
    pub wall_grains: usize,
    /// Rise threshold \[σ\].
    pub threshold: f64,
    /// Angle of the removed rigid rotation about the axis \[rad\].
    pub rotation: f64,
    /// Largest |displacement| after removing the rotation \[σ\].
    pub max_displacement: f64,
    /// Largest change of a grain (rotation removed) when the final relaxation is tightened
    /// 100× \[σ\]: the measured displacement error.
    pub noise: f64,
    /// Pile top after the addition (depths are measured from it) \[σ\].
    pub top: f64,
    /// The relaxations: before the addition, after it, and the tightening.
    pub reports: [RelaxReport; 3],
}

impl Wedge3Finding {
    /// Whether the addition rearranged the packing (see [`REARRANGED`]).
    pub fn rearranged(&self) -> bool {
        self.max_displacement > REARRANGED
    }
    /// Whether some risen sphere has a wedge.
    pub fn wedge_found(&self) -> bool {
        self.risen.iter().any(|r| r.wedge.is_some())
    }
    /// The largest net force left by the two relaxations the displacements come from \[Mg\].
    pub fn residual(&self) -> f64 {
        self.reports[0].max_force.max(self.reports[2].max_force)
    }
}

/// Angle of the rigid rotation about the z axis in a displacement field: the median of each
/// grain's angle (x u_y − y u_x)/ρ², weighted by m ρ² (the grain's share of the moment of
/// inertia); grains within 0.25σ of the axis carry no angle. 0 when no grain qualifies.
pub fn rotation_angle(pos: &[[f64; 3]], disp: &[[f64; 3]], mass: &[f64]) -> f64 {
    let mut v: Vec<(f64, f64)> = pos
        .iter()
        .zip(disp)
        .zip(mass)
        .filter_map(|((p, u), m)| {
            let rr = p[0] * p[0] + p[1] * p[1];
            (rr > 0.0625).then(|| ((p[0] * u[1] - p[1] * u[0]) / rr, m * rr))
        })
        .collect();
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    let half = 0.5 * v.iter().map(|q| q.1).sum::<f64>();
    let mut acc = 0.0;
    for (th, w) in &v {
        acc += w;
        if acc >= half {
            return *th;
        }
    }
    v[v.len() - 1].0
}

/// `u − θ ẑ × p` (the displacement without the rigid rotation θ about the z axis).
pub fn without_rotation(p: &[f64; 3], u: &[f64; 3], theta: f64) -> [f64; 3] {
    [u[0] + theta * p[1], u[1] - theta * p[0], u[2]]
}

/// The outward unit vector of a sphere touching the cylinder wall (radius `cyl`), as the
/// contact visitor decides contact (R − ρ ≤ r), or `None`.
pub fn wall_outward(p: &[f64; 3], r: f64, cyl: f64) -> Option<[f64; 3]> {
    let rho = (p[0] * p[0] + p[1] * p[1]).sqrt();
    (cyl - rho <= r && rho > 0.0).then(|| [p[0] / rho, p[1] / rho, 0.0])
}

/// The grains of the analysis from positions before, displacements (rotation removed).
pub fn moved_grains(pos: &[[f64; 3]], disp: &[[f64; 3]], radius: &[f64], cyl: f64) -> Vec<Moved> {
    (0..pos.len())
        .map(|i| {
            let outward = wall_outward(&pos[i], radius[i], cyl);
            Moved {
                id: i,
                pos: pos[i],
                disp: disp[i],
                outward,
                wall: outward.map(|_| crate::dem::walls::Wall::Side),
            }
        })
        .collect()
}

/// Runs the 3D add-one test on a frictionless packing and analyses it. `threshold`: smallest
/// rise that counts \[σ\].
pub fn wedge3d_test(
    eng: &mut Engine3,
    guard: &mut Guard<crate::dem::dim::Three>,
    p: &RelaxParams,
    a: &AddOne,
    threshold: f64,
) -> Result<Wedge3Finding> {
    let res = add_one(eng, guard, p, a)?;
    let n0 = res.x0.len();
    let p1: Vec<[f64; 3]> = (0..n0).map(|i| eng.pos(i)).collect();
    let tight = RelaxParams {
        ke_per_disk: p.ke_per_disk * 1e-2,
        max_force: p.max_force * 1e-2,
        ..*p
    };
    let tightened = fire(eng, guard, &tight, &FireParams::default())?;
    let p2: Vec<[f64; 3]> = (0..n0).map(|i| eng.pos(i)).collect();
    let sub = |a: &[[f64; 3]], b: &[[f64; 3]]| -> Vec<[f64; 3]> {
        a.iter()
            .zip(b)
            .map(|(p, q)| [p[0] - q[0], p[1] - q[1], p[2] - q[2]])
            .collect()
    };
    let norm = |u: &[f64; 3]| (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
    let mass = &eng.mass[..n0];
    let change = sub(&p2, &p1);
    let th_noise = rotation_angle(&p1, &change, mass);
    let noise = (0..n0)
        .map(|i| norm(&without_rotation(&p1[i], &change[i], th_noise)))
        .fold(0.0, f64::max);
    let raw = sub(&p2, &res.x0);
    let theta = rotation_angle(&res.x0, &raw, mass);
    let disp: Vec<[f64; 3]> = (0..n0)
        .map(|i| without_rotation(&res.x0[i], &raw[i], theta))
        .collect();
    let radius = eng.radius[..n0].to_vec();
    let grains = moved_grains(&res.x0, &disp, &radius, 0.5 * eng.walls.width);
    let top = eng.top();
    let contacts = eng.contacts();
    let risen = find_rises(&contacts, &grains, top, threshold);
    let flipped: Vec<Moved> = grains
        .iter()
        .map(|g| Moved {
            disp: [g.disp[0], g.disp[1], -g.disp[2]],
            ..*g
        })
        .collect();
    let sunk = find_rises(&contacts, &flipped, top, threshold);
    let k = eng.n() - 1;
    Ok(Wedge3Finding {
        wall_grains: grains.iter().filter(|g| g.outward.is_some()).count(),
        max_displacement: disp.iter().map(norm).fold(0.0, f64::max),
        grains,
        radius,
        added: (eng.pos(k), eng.radius[k]),
        risen,
        sunk,
        threshold,
        rotation: theta,
        noise,
        top,
        reports: [res.before, res.after, tightened],
    })
}

/// One row of a packing's `seedS.csv`: a sphere before the addition and its displacement
/// (rigid rotation removed), written and read back through this struct.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Wedge3Row {
    /// Sphere id.
    pub id: usize,
    /// Centre x \[σ\].
    #[serde(serialize_with = "fmt::f9")]
    pub x: f64,
    /// Centre y \[σ\].
    #[serde(serialize_with = "fmt::f9")]
    pub y: f64,
    /// Centre height z \[σ\].
    #[serde(serialize_with = "fmt::f9")]
    pub z: f64,
    /// Radius \[σ\].
    #[serde(serialize_with = "fmt::f6")]
    pub r: f64,
    /// Distance from the axis \[σ\].
    #[serde(serialize_with = "fmt::f9")]
    pub rho: f64,
    /// Displacement x \[σ\] (None for the added sphere, written `0`).
    #[serde(serialize_with = "disp_e6", deserialize_with = "disp_of_cell")]
    pub dx: Option<f64>,
    /// Displacement y \[σ\].
    #[serde(serialize_with = "disp_e6", deserialize_with = "disp_of_cell")]
    pub dy: Option<f64>,
    /// Displacement z \[σ\].
    #[serde(serialize_with = "disp_e6", deserialize_with = "disp_of_cell")]
    pub dz: Option<f64>,
    /// Radial part of the displacement \[σ\].
    #[serde(serialize_with = "disp_e6", deserialize_with = "disp_of_cell")]
    pub d_rho: Option<f64>,
    /// The wall it touches (empty for none).
    #[serde(deserialize_with = "typed::present")]
    pub wall: Option<Wall>,
    /// `risen`, `wedge`, `added` or empty.
    pub role: String,
    /// A risen sphere's wedge c (empty otherwise).
    #[serde(deserialize_with = "typed::present")]
    pub wedge: Option<usize>,
}

/// The columns of a packing's table ([`Wedge3Row`]'s, checked by a test).
pub const COLUMNS: &str = "id,x,y,z,r,rho,dx,dy,dz,d_rho,wall,role,wedge";

/// What to do about a damaged packing table.
pub const TABLE_HINT: &str =
    "regenerate it with janssen study models/scenes/wedge3d.toml (or restore it from git)";

/// CSV of one packing: rows [`Wedge3Row`] (positions before the addition, displacements with
/// the rotation removed, d_rho the radial part; role: risen / wedge / added / ""; wedge: a
/// risen sphere's wedge c), with `#` lines saying it is simulated and giving the cylinder.
pub fn csv(f: &Wedge3Finding, seed: u64, diameter: f64) -> Result<String> {
    let mut s = format!(
        "# wedge test in 3D (simulated, 3D DEM spheres in a cylinder, frictionless, FIRE)\n\
         # seed={seed}\n# diameter_sigma={diameter}\n# top_sigma={:.9}\n\
         # rotation_removed_rad={:.6e}\n# displacements: final state minus the state before the addition, rigid rotation about the axis removed\n\
         {COLUMNS}\n",
        f.top, f.rotation
    );
    for g in &f.grains {
        let rise = f.risen.iter().find(|r| r.disk == g.id);
        let role = if rise.is_some() {
            "risen"
        } else if f.risen.iter().any(|r| r.wedge == Some(g.id)) {
            "wedge"
        } else {
            ""
        };
        let (p, u) = (g.pos, g.disp);
        let rho = p[0].hypot(p[1]);
        let d_rho = if rho > 0.0 {
            (p[0] * u[0] + p[1] * u[1]) / rho
        } else {
            0.0
        };
        let row = Wedge3Row {
            id: g.id,
            x: p[0],
            y: p[1],
            z: p[2],
            r: f.radius[g.id],
            rho,
            dx: Some(u[0]),
            dy: Some(u[1]),
            dz: Some(u[2]),
            d_rho: Some(d_rho),
            wall: g.wall,
            role: role.into(),
            wedge: rise.and_then(|r| r.wedge),
        };
        s.push_str(&typed::csv_line(&row)?);
        s.push('\n');
    }
    let (p, r) = f.added;
    let row = Wedge3Row {
        id: f.grains.len(),
        x: p[0],
        y: p[1],
        z: p[2],
        r,
        rho: p[0].hypot(p[1]),
        dx: None,
        dy: None,
        dz: None,
        d_rho: None,
        wall: None,
        role: "added".into(),
        wedge: None,
    };
    s.push_str(&typed::csv_line(&row)?);
    s.push('\n');
    Ok(s)
}

/// A packing's table read back: its rows, the cylinder diameter and the seed from its `#`
/// lines (None when a line is missing).
#[derive(Debug, Clone, PartialEq)]
pub struct Wedge3Table {
    /// The rows.
    pub rows: Vec<Wedge3Row>,
    /// `# diameter_sigma=D`.
    pub diameter: Option<f64>,
    /// `# seed=S`.
    pub seed: Option<String>,
}

/// Reads a packing's `seedS.csv` through [`Wedge3Row`].
pub fn read_csv(path: &Path) -> Result<Wedge3Table> {
    let text = std::fs::read_to_string(path).map_err(|e| crate::error::Error::io(path, e))?;
    let comment = |k: &str| {
        text.lines()
            .filter_map(|l| l.strip_prefix('#'))
            .find_map(|c| c.trim().strip_prefix(k).map(|v| v.trim().to_string()))
    };
    Ok(Wedge3Table {
        diameter: comment("diameter_sigma=").and_then(|v| v.parse().ok()),
        seed: comment("seed="),
        rows: typed::parse_csv(&text, &path.display().to_string(), TABLE_HINT)?,
    })
}

/// Header of `packings.csv`.
pub const PACKINGS_HEADER: &str = "seed,n_grains,n_wall,n_risen,max_rise_e5,depth_of_max,wedge_found,residual,n_risen_with_wedge,n_risen_above_1e-6,n_sunk,n_sunk_with_wedge,max_displacement_e5,rearranged,noise_sigma,rotation_rad,steps,seconds";

/// One row of `packings.csv` (`seconds`: wall time of the packing, a timing).
pub fn packing_row(seed: u64, f: &Wedge3Finding, seconds: f64) -> String {
    let (max_rise, depth) = f
        .risen
        .first()
        .map(|r| (format!("{:.4}", 1e5 * r.dy), format!("{:.3}", r.depth)))
        .unwrap_or_default();
    format!(
        "{seed},{},{},{},{max_rise},{depth},{},{:.3e},{},{},{},{},{:.4},{},{:.3e},{:.4e},{},{seconds:.2}",
        f.grains.len(),
        f.wall_grains,
        f.risen.len(),
        f.wedge_found(),
        f.residual(),
        f.risen.iter().filter(|r| r.wedge.is_some()).count(),
        f.risen.iter().filter(|r| r.dy > 1e-6).count(),
        f.sunk.len(),
        f.sunk.iter().filter(|r| r.wedge.is_some()).count(),
        1e5 * f.max_displacement,
        f.rearranged(),
        f.noise,
        f.rotation,
        f.reports.iter().map(|r| r.steps).sum::<u64>(),
    )
}

/// Smallest upward displacement that counts as a rise in 3D \[σ\]. FIRE stops at a net force
/// of 10⁻⁷ Mg, but soft modes (spheres near the top held mainly by gravity, stiffness ~ Mg/σ
/// rather than k_n) turn that residual into displacement errors far above 10⁻⁷/k_n: the
/// measured error (`noise`, the change when the last relaxation is tightened 100×) is
/// 0.4–14·10⁻⁹ σ in the shipped packings (`data/dem3d/wedge/**/summary.json`,
/// `max_noise_sigma`; a tighter tolerance is not reachable: the force round-off floor is
/// ~5·10⁻¹⁰ Mg). So 5·10⁻⁷ σ: ≥ 35× the largest measured error, 10× below the elastic scale
/// 1 Mg/k_n.
pub const RISE_THRESHOLD: f64 = 5e-7;

/// One packing of the ensemble.
#[derive(Debug, Clone)]
pub struct PackingRun {
    /// Its seed (generator and everything else).
    pub seed: u64,
    /// The finding.
    pub finding: Wedge3Finding,
    /// Wall time \[s\] (a timing).
    pub seconds: f64,
}

/// Generates the packing of `scene` with `seed`, runs the 3D wedge test (serial engine).
pub fn run_packing(scene: &Scene, seed: u64, threshold: f64) -> Result<PackingRun> {
    let mut scene = scene.clone();
    scene.seed = seed;
    let t = std::time::Instant::now();
    let mut eng = Engine3::from_scene(&scene)?;
    let mut guard = Guard::from_scene(&scene);
    let p = RelaxParams::from_scene(&scene);
    let a = AddOne::from_scene(&scene);
    let finding = wedge3d_test(&mut eng, &mut guard, &p, &a, threshold)?;
    for r in &finding.reports {
        if !r.converged {
            return Err(not_converged(r, &format!("FIRE (seed {seed})")));
        }
    }
    Ok(PackingRun {
        seed,
        finding,
        seconds: t.elapsed().as_secs_f64(),
    })
}

/// File name of one packing's table.
pub fn packing_file(seed: u64) -> String {
    format!("seed{seed}.csv")
}

/// The packing the figure shows: among the packings that responded elastically (else among
/// all), the one with the largest rise.
pub fn figure_packing(runs: &[PackingRun]) -> Option<&PackingRun> {
    let rise = |r: &&PackingRun| r.finding.risen.first().map(|x| x.dy).unwrap_or(0.0);
    let elastic: Vec<&PackingRun> = runs.iter().filter(|r| !r.finding.rearranged()).collect();
    let pool = if elastic.is_empty() {
        runs.iter().collect()
    } else {
        elastic
    };
    pool.into_iter().max_by(|a, b| rise(a).total_cmp(&rise(b)))
}

/// Statistics over a set of packings (`all` and `elastic` in the study's `summary.json`).
/// Over no packings (every one rearranged) the counts, fractions and means are 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PackingStats {
    /// Packings.
    pub packings: usize,
    /// Packings whose largest rise has a wedge.
    pub largest_rise_has_wedge: usize,
    /// Packings with a risen wall sphere.
    pub with_risen_wall_sphere: usize,
    /// Their share.
    pub fraction_with_risen_wall_sphere: f64,
    /// Packings with a wedge found.
    pub with_wedge: usize,
    /// Their share.
    pub fraction_with_wedge: f64,
    /// Mean number of wall spheres.
    pub mean_wall_spheres: f64,
    /// Mean number of risen wall spheres per addition.
    pub mean_risen_per_addition: f64,
    /// Fewest risen per addition (None over no packings).
    pub min_risen_per_addition: Option<f64>,
    /// Most risen per addition.
    pub max_risen_per_addition: f64,
    /// Share of the risen spheres with a wedge.
    pub risen_with_wedge_fraction: f64,
    /// Share of the sunk spheres (the control) with a wedge.
    pub control_sunk_with_wedge_fraction: f64,
    /// Mean number of sunk wall spheres per addition.
    pub mean_sunk_per_addition: f64,
    /// Largest rise per packing ×1e5 \[σ\].
    pub largest_rise_per_packing_e5: Vec<f64>,
    /// Its depth below the pile top \[σ\].
    pub its_depth_sigma: Vec<f64>,
    /// Median of the largest rises ×1e5 \[σ\].
    pub median_largest_rise_e5: Option<f64>,
    /// Median of their depths \[σ\].
    pub median_depth_of_largest_sigma: Option<f64>,
    /// The largest rise ×1e5 \[σ\].
    pub largest_rise_e5: Option<f64>,
    /// Its packing's seed.
    pub largest_rise_seed: Option<u64>,
    /// Its depth \[σ\].
    pub largest_rise_depth_sigma: Option<f64>,
}

/// [`PackingStats`] of `runs`.
fn stats(runs: &[&PackingRun]) -> PackingStats {
    let mean = |v: &[f64]| if v.is_empty() { 0.0 } else { mean(v) };
    let n = runs.len().max(1) as f64;
    let with_rise = runs.iter().filter(|r| !r.finding.risen.is_empty()).count();
    let with_wedge = runs.iter().filter(|r| r.finding.wedge_found()).count();
    let risen: Vec<f64> = runs.iter().map(|r| r.finding.risen.len() as f64).collect();
    let wall: Vec<f64> = runs.iter().map(|r| r.finding.wall_grains as f64).collect();
    let best = runs
        .iter()
        .filter_map(|r| r.finding.risen.first().map(|x| (r.seed, x)))
        .max_by(|a, b| a.1.dy.total_cmp(&b.1.dy));
    let rises_e5: Vec<f64> = runs
        .iter()
        .filter_map(|r| r.finding.risen.first().map(|x| 1e5 * x.dy))
        .collect();
    let depths: Vec<f64> = runs
        .iter()
        .filter_map(|r| r.finding.risen.first().map(|x| x.depth))
        .collect();
    let all_risen = runs.iter().flat_map(|r| &r.finding.risen).count();
    let all_wedged = runs
        .iter()
        .flat_map(|r| &r.finding.risen)
        .filter(|r| r.wedge.is_some())
        .count();
    let all_sunk = runs.iter().flat_map(|r| &r.finding.sunk).count();
    let sunk_wedged = runs
        .iter()
        .flat_map(|r| &r.finding.sunk)
        .filter(|r| r.wedge.is_some())
        .count();
    let largest_wedged = runs
        .iter()
        .filter(|r| {
            r.finding
                .risen
                .first()
                .map(|x| x.wedge.is_some())
                .unwrap_or(false)
        })
        .count();
    PackingStats {
        packings: runs.len(),
        largest_rise_has_wedge: largest_wedged,
        with_risen_wall_sphere: with_rise,
        fraction_with_risen_wall_sphere: with_rise as f64 / n,
        with_wedge,
        fraction_with_wedge: with_wedge as f64 / n,
        mean_wall_spheres: mean(&wall),
        mean_risen_per_addition: mean(&risen),
        min_risen_per_addition: risen.iter().cloned().reduce(f64::min),
        max_risen_per_addition: risen.iter().cloned().fold(0.0, f64::max),
        risen_with_wedge_fraction: if all_risen > 0 {
            all_wedged as f64 / all_risen as f64
        } else {
            0.0
        },
        control_sunk_with_wedge_fraction: if all_sunk > 0 {
            sunk_wedged as f64 / all_sunk as f64
        } else {
            0.0
        },
        mean_sunk_per_addition: all_sunk as f64 / n,
        median_largest_rise_e5: median(&rises_e5),
        median_depth_of_largest_sigma: median(&depths),
        largest_rise_per_packing_e5: rises_e5,
        its_depth_sigma: depths,
        largest_rise_e5: best.map(|b| 1e5 * b.1.dy),
        largest_rise_seed: best.map(|b| b.0),
        largest_rise_depth_sigma: best.map(|b| b.1.depth),
    }
}

fn median(v: &[f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    let mut s = v.to_vec();
    s.sort_by(|a, b| a.total_cmp(b));
    let m = s.len() / 2;
    Some(if s.len() % 2 == 1 {
        s[m]
    } else {
        0.5 * (s[m - 1] + s[m])
    })
}

/// One packing in the study's `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PackingSummary {
    /// Seed.
    pub seed: u64,
    /// Whether the packing rearranged (a displacement above `rearranged_above_sigma`).
    pub rearranged: bool,
    /// Rigid rotation of the packing \[rad\].
    pub rotation_rad: f64,
    /// Largest displacement \[σ\].
    pub max_displacement_sigma: f64,
    /// Measured displacement error \[σ\].
    pub noise_sigma: f64,
    /// The relaxations.
    pub relaxations: Vec<RelaxReport>,
    /// Risen wall spheres.
    pub n_risen: usize,
    /// The five largest rises.
    pub largest_five_risen: Vec<crate::analysis::wedge::Rise>,
}

/// The 3D wedge study's `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Wedge3dSummary {
    /// `wedge3d`.
    pub study: String,
    /// What was simulated.
    pub simulated: String,
    /// Scene name.
    pub scene: String,
    /// Cylinder diameter \[σ\].
    pub diameter_sigma: f64,
    /// Generated grains.
    pub grains: Option<usize>,
    /// Their polydispersity.
    pub polydispersity: Option<f64>,
    /// Where the grain was added (x, y) \[σ\].
    pub added_at_xy: [f64; 2],
    /// Seeds (packings).
    pub seeds: Vec<u64>,
    /// Smallest rise that counts \[σ\].
    pub rise_threshold_sigma: f64,
    /// Largest measured displacement error \[σ\].
    pub max_noise_sigma: f64,
    /// rise_threshold / max_noise (None without noise).
    pub threshold_over_noise: Option<f64>,
    /// Largest net force left \[Mg\].
    #[serde(rename = "max_residual_Mg")]
    pub max_residual: f64,
    /// A packing with a larger displacement rearranged \[σ\].
    pub rearranged_above_sigma: f64,
    /// Packings that rearranged.
    pub rearranged_packings: usize,
    /// Statistics over every packing.
    pub all: PackingStats,
    /// Statistics over the packings that did not rearrange.
    pub elastic: PackingStats,
    /// Wall time per packing \[s\] (a timing).
    pub seconds_per_packing_mean: f64,
    /// Steps per packing.
    pub steps_per_packing_mean: f64,
    /// The packing table the figure draws (None without packings).
    pub figure_csv: Option<String>,
    /// Per packing.
    pub per_packing: Vec<PackingSummary>,
}

/// What to do about a damaged study summary.
pub const SUMMARY_HINT: &str = "regenerate it with janssen study models/scenes/wedge3d.toml";

impl Wedge3dSummary {
    /// Reads `dir/summary.json`.
    pub fn read(dir: &Path) -> Result<Wedge3dSummary> {
        crate::io::typed::read_json(&dir.join("summary.json"), SUMMARY_HINT)
    }
}

/// Writes one packing table per seed, `packings.csv` and `summary.json` into `out`; returns
/// the summary.
pub fn write_study(scene: &Scene, runs: &[PackingRun], out: &Path) -> Result<Wedge3dSummary> {
    let d = scene.container.diameter;
    let mut table = format!(
        "# simulated: 3D DEM wedge test (frictionless spheres in a cylinder of diameter {d} sigma, FIRE), one row per packing (seed); max_rise_e5 = largest rise of a wall sphere x 1e5 [sigma], depth_of_max [sigma] below the pile top, residual = largest net force left [Mg], noise_sigma = measured displacement error, seconds = wall time (a timing)\n{PACKINGS_HEADER}\n"
    );
    for r in runs {
        write_atomic(
            out.join(packing_file(r.seed)),
            csv(&r.finding, r.seed, d)?.as_bytes(),
        )?;
        table.push_str(&packing_row(r.seed, &r.finding, r.seconds));
        table.push('\n');
    }
    write_atomic(out.join("packings.csv"), table.as_bytes())?;
    let all: Vec<&PackingRun> = runs.iter().collect();
    let elastic: Vec<&PackingRun> = runs.iter().filter(|r| !r.finding.rearranged()).collect();
    let fig = figure_packing(runs);
    let seconds: Vec<f64> = runs.iter().map(|r| r.seconds).collect();
    let steps: Vec<f64> = runs
        .iter()
        .map(|r| r.finding.reports.iter().map(|x| x.steps).sum::<u64>() as f64)
        .collect();
    let max_noise = runs.iter().map(|r| r.finding.noise).fold(0.0, f64::max);
    let threshold = runs.first().map(|r| r.finding.threshold).unwrap_or(0.0);
    let add = AddOne::from_scene(scene);
    let summary = Wedge3dSummary {
        study: "wedge3d".into(),
        simulated: "3D DEM, spheres in a cylinder, frictionless, FIRE".into(),
        scene: scene.name.clone(),
        diameter_sigma: d,
        grains: scene.generator.as_ref().map(|g| g.n),
        polydispersity: scene.generator.as_ref().map(|g| g.polydispersity),
        added_at_xy: [add.x, add.y],
        seeds: runs.iter().map(|r| r.seed).collect(),
        rise_threshold_sigma: threshold,
        max_noise_sigma: max_noise,
        // written null without noise, as the infinite ratio always was
        threshold_over_noise: (max_noise > 0.0).then(|| threshold / max_noise),
        max_residual: runs
            .iter()
            .map(|r| r.finding.residual())
            .fold(0.0, f64::max),
        rearranged_above_sigma: REARRANGED,
        rearranged_packings: runs.len() - elastic.len(),
        all: stats(&all),
        elastic: stats(&elastic),
        seconds_per_packing_mean: mean(&seconds),
        steps_per_packing_mean: mean(&steps),
        figure_csv: fig.map(|r| packing_file(r.seed)),
        per_packing: runs
            .iter()
            .map(|r| PackingSummary {
                seed: r.seed,
                rearranged: r.finding.rearranged(),
                rotation_rad: r.finding.rotation,
                max_displacement_sigma: r.finding.max_displacement,
                noise_sigma: r.finding.noise,
                relaxations: r.finding.reports.to_vec(),
                n_risen: r.finding.risen.len(),
                largest_five_risen: r.finding.risen[..r.finding.risen.len().min(5)].to_vec(),
            })
            .collect(),
    };
    write_atomic(
        out.join("summary.json"),
        crate::io::typed::json_text(&summary)?.as_bytes(),
    )?;
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_study_summaries_read_through_the_struct() {
        for dir in ["data/dem3d/wedge", "data/dem3d/wedge/add-d0.5"] {
            let d = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
            let s = Wedge3dSummary::read(&d).unwrap();
            assert!(s.figure_csv.is_some() && !s.per_packing.is_empty());
            let text = crate::io::typed::json_text(&s).unwrap();
            let keys = |t: &str| {
                let v: serde_json::Value = serde_json::from_str(t).unwrap();
                v.as_object().unwrap().keys().cloned().collect::<Vec<_>>()
            };
            let file = std::fs::read_to_string(d.join("summary.json")).unwrap();
            assert_eq!(keys(&text), keys(&file), "{dir}");
        }
    }
}
