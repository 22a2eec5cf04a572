//! The add-one test with friction (dynamics, shear history): for every side-wall contact that
//! exists before and after a disk is added on top, the growth of the contact's tangential
//! displacement is split into the translational part (vertical motion of the disk's centre,
//! Δy) and the rotational part (∓R Δθ): the contact-point slip on a wall is
//! v_s,y = v_y − R ω on the left wall (normal +x) and v_y + R ω on the right wall (normal −x)
//! (docs/physics.md §4 with the wall's radius term absent), integrated with the same half-step
//! velocities the integrator drifts with, so translational + rotational equals the growth of the
//! engine's shear history exactly while the contact sticks. The sign of the wall friction on
//! the disk (vertical, + = up, supportive; − = down, compressive) is recorded before and after.

use crate::dem::dim::Two;
use crate::dem::engine::Engine;
use crate::dem::protocols::{relax::relax, Guard, RelaxParams, RelaxReport};
use crate::dem::walls::{Wall, LEFT, RIGHT};
use crate::error::{Error, Result};
use crate::io::typed::{self, fmt};
use serde::{Deserialize, Serialize};

/// One wall contact across an addition.
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub struct WallSlip {
    /// Which addition (1-based).
    pub addition: usize,
    /// Disk id.
    pub disk: usize,
    /// `left` or `right`.
    pub wall: Wall,
    /// Depth below the pile top before the addition \[σ\].
    pub depth: f64,
    /// Translational part Δy of the tangential displacement growth \[σ\].
    pub translational: f64,
    /// Rotational part ∓R Δθ \[σ\].
    pub rotational: f64,
    /// Growth of the engine's stored shear history (vertical) \[σ\] (differs from
    /// translational + rotational only where the contact slid at the Coulomb limit).
    pub history_growth: f64,
    /// Vertical wall friction on the disk before \[Mg\] (+ = up).
    pub f_t_before: f64,
    /// After \[Mg\].
    pub f_t_after: f64,
    /// Normal force after \[Mg\].
    pub f_n_after: f64,
    /// The contact never opened during the relaxation (its shear history was never reset).
    pub continuous: bool,
}

impl WallSlip {
    /// Kinematic growth of the tangential displacement.
    pub fn total(&self) -> f64 {
        self.translational + self.rotational
    }
    /// |rotational| > |translational|.
    pub fn rotation_dominates(&self) -> bool {
        self.rotational.abs() > self.translational.abs()
    }
}

/// The side-wall contacts of a state: (disk, wall, f_n, vertical f_t).
pub fn wall_contacts(eng: &Engine) -> Vec<(usize, usize, f64, f64)> {
    eng.contacts()
        .iter()
        .filter(|c| c.j.is_none() && (c.wall == LEFT || c.wall == RIGHT))
        .map(|c| (c.i, c.wall, c.fn_v[0].hypot(c.fn_v[1]), c.ft_v[1]))
        .collect()
}

/// Steps the engine to equilibrium like [`relax`] while integrating every disk's rotation
/// angle with the half-step angular velocity (ω − ½ dt τ/I, the value the drift and the shear
/// update used). Returns the report and Δθ per disk.
pub fn relax_tracking(
    eng: &mut Engine,
    guard: &mut Guard<Two>,
    p: &RelaxParams,
    watch: &[(usize, usize)],
) -> Result<(RelaxReport, Vec<f64>, Vec<bool>)> {
    if !eng.has_angular_state() {
        return Err(Error::runtime(
            "the rotation study needs effects.rotation = true",
        ));
    }
    let n = eng.n();
    let mut theta = vec![0.0; n];
    let mut continuous = vec![true; watch.len()];
    let w = eng.walls.width;
    let mut steps = 0u64;
    loop {
        let k = p.check_every.min(p.max_steps - steps).max(1);
        for _ in 0..k {
            eng.step();
            let dt = eng.dt;
            for (i, th) in theta.iter_mut().enumerate() {
                let inertia = 0.5 * eng.mass[i] * eng.radius[i] * eng.radius[i];
                let w_half = eng.omega[i] - 0.5 * dt * eng.torque[i] / inertia;
                *th += dt * w_half;
            }
            for (k, &(i, wall)) in watch.iter().enumerate() {
                let gap = if wall == LEFT {
                    eng.x[i] - eng.radius[i]
                } else {
                    w - eng.x[i] - eng.radius[i]
                };
                if gap >= 0.0 {
                    continuous[k] = false;
                }
            }
        }
        steps += k;
        guard.check(eng)?;
        let met = p.met(eng);
        if met || steps >= p.max_steps {
            return Ok((
                RelaxReport {
                    steps,
                    converged: met,
                    ke_per_disk: eng.kinetic_energy() / n.max(1) as f64,
                    max_force: eng.max_net_force(),
                },
                theta,
                continuous,
            ));
        }
    }
}

/// Adds a disk of diameter `d` at (x, pile top + gap) and decomposes every persisting wall
/// contact's slip. `addition` labels the rows.
pub fn add_and_decompose(
    eng: &mut Engine,
    guard: &mut Guard<Two>,
    p: &RelaxParams,
    x: f64,
    d: f64,
    gap: f64,
    addition: usize,
) -> Result<(RelaxReport, Vec<WallSlip>)> {
    let n0 = eng.n();
    let top = eng.top();
    let before = wall_contacts(eng);
    let y0: Vec<f64> = eng.y[..n0].to_vec();
    let s0: Vec<f64> = (0..n0).map(|i| eng.wall_history(i).0[1]).collect();
    eng.add_disk(x, top + gap + 0.5 * d, d, 0.0, 0.0, 0.0);
    let watch: Vec<(usize, usize)> = before.iter().map(|b| (b.0, b.1)).collect();
    let (rep, theta, continuous) = relax_tracking(eng, guard, p, &watch)?;
    let after = wall_contacts(eng);
    let mut out = vec![];
    for (k, &(i, wall, _, ft0)) in before.iter().enumerate() {
        if let Some(&(_, _, fn1, ft1)) = after.iter().find(|a| a.0 == i && a.1 == wall) {
            let sign = if wall == LEFT { -1.0 } else { 1.0 };
            out.push(WallSlip {
                addition,
                disk: i,
                wall: Wall::of_slot(wall),
                depth: top - y0[i],
                translational: eng.y[i] - y0[i],
                rotational: sign * eng.radius[i] * theta[i],
                history_growth: eng.wall_history(i).0[1] - s0[i],
                f_t_before: ft0,
                f_t_after: ft1,
                f_n_after: fn1,
                continuous: continuous[k],
            });
        }
    }
    Ok((rep, out))
}

/// Summary of the rotation study.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RotationFinding {
    /// Persisting wall contacts analysed (over all additions).
    pub contacts: usize,
    /// Of them, where |R Δθ| > |Δy|.
    pub rotation_dominated: usize,
    /// Fraction rotation-dominated.
    pub rotation_fraction: f64,
    /// Contacts whose friction was up (or zero) before and points down after.
    pub turned_compressive: usize,
    /// Contacts whose friction was down before and points up after.
    pub turned_supportive: usize,
    /// Contacts compressive after the additions.
    pub compressive_after: usize,
    /// Contacts whose friction grew more compressive (f_t decreased) with the addition.
    pub more_compressive: usize,
    /// Contacts where the disk's centre moved up.
    pub centre_rose: usize,
    /// Contacts that never opened during their relaxation.
    pub continuous: usize,
    /// Rotation-dominated among them.
    pub continuous_rotation_dominated: usize,
    /// Same fractions restricted to contacts within 5σ of the top.
    pub near_top_contacts: usize,
    /// Rotation-dominated among them.
    pub near_top_rotation_dominated: usize,
    /// Turned compressive among them.
    pub near_top_turned_compressive: usize,
}

/// Counts over the decomposed contacts.
pub fn summarise(rows: &[WallSlip]) -> RotationFinding {
    let near: Vec<&WallSlip> = rows.iter().filter(|r| r.depth < 5.0).collect();
    let rd = rows.iter().filter(|r| r.rotation_dominates()).count();
    RotationFinding {
        contacts: rows.len(),
        rotation_dominated: rd,
        rotation_fraction: rd as f64 / rows.len().max(1) as f64,
        turned_compressive: rows
            .iter()
            .filter(|r| r.f_t_before >= 0.0 && r.f_t_after < 0.0)
            .count(),
        turned_supportive: rows
            .iter()
            .filter(|r| r.f_t_before < 0.0 && r.f_t_after >= 0.0)
            .count(),
        compressive_after: rows.iter().filter(|r| r.f_t_after < 0.0).count(),
        more_compressive: rows.iter().filter(|r| r.f_t_after < r.f_t_before).count(),
        centre_rose: rows.iter().filter(|r| r.translational > 0.0).count(),
        continuous: rows.iter().filter(|r| r.continuous).count(),
        continuous_rotation_dominated: rows
            .iter()
            .filter(|r| r.continuous && r.rotation_dominates())
            .count(),
        near_top_contacts: near.len(),
        near_top_rotation_dominated: near.iter().filter(|r| r.rotation_dominates()).count(),
        near_top_turned_compressive: near
            .iter()
            .filter(|r| r.f_t_before >= 0.0 && r.f_t_after < 0.0)
            .count(),
    }
}

/// One row of `rotation.csv` (2D): a persisting wall contact's slip over one addition,
/// written and read back through this struct.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RotationRow {
    /// Which addition (1-based).
    pub addition: usize,
    /// Disk id.
    pub disk: usize,
    /// `left` or `right`.
    pub wall: Wall,
    /// Depth below the pile top before the addition \[σ\].
    #[serde(rename = "depth_sigma", serialize_with = "fmt::f6")]
    pub depth: f64,
    /// Translational part Δy \[σ\].
    #[serde(rename = "translational_sigma", serialize_with = "fmt::e9")]
    pub translational: f64,
    /// Rotational part ∓R Δθ \[σ\].
    #[serde(rename = "rotational_sigma", serialize_with = "fmt::e9")]
    pub rotational: f64,
    /// Their sum \[σ\].
    #[serde(rename = "total_sigma", serialize_with = "fmt::e9")]
    pub total: f64,
    /// Growth of the stored shear history \[σ\].
    #[serde(rename = "history_growth_sigma", serialize_with = "fmt::e9")]
    pub history_growth: f64,
    /// Vertical wall friction before \[Mg\] (+ = up).
    #[serde(serialize_with = "fmt::e9")]
    pub f_t_before: f64,
    /// After \[Mg\].
    #[serde(serialize_with = "fmt::e9")]
    pub f_t_after: f64,
    /// Normal force after \[Mg\].
    #[serde(serialize_with = "fmt::e9")]
    pub f_n_after: f64,
    /// |rotational| > |translational|.
    pub rotation_dominates: bool,
    /// The contact never opened during the relaxation.
    pub continuous: bool,
}

impl RotationRow {
    /// The row of one decomposed contact.
    pub fn of(r: &WallSlip) -> RotationRow {
        RotationRow {
            addition: r.addition,
            disk: r.disk,
            wall: r.wall,
            depth: r.depth,
            translational: r.translational,
            rotational: r.rotational,
            total: r.total(),
            history_growth: r.history_growth,
            f_t_before: r.f_t_before,
            f_t_after: r.f_t_after,
            f_n_after: r.f_n_after,
            rotation_dominates: r.rotation_dominates(),
            continuous: r.continuous,
        }
    }
}

/// What to do about a damaged `rotation.csv`.
pub const HINT: &str =
    "regenerate it with janssen study models/scenes/rotation.toml (or restore it from git)";

/// The columns of `rotation.csv` ([`RotationRow`]'s, checked by a test).
pub const COLUMNS: &str = "addition,disk,wall,depth_sigma,translational_sigma,rotational_sigma,total_sigma,history_growth_sigma,f_t_before,f_t_after,f_n_after,rotation_dominates,continuous";

/// CSV of the decomposition (`rotation.csv`, rows [`RotationRow`]).
pub fn csv(rows: &[WallSlip]) -> Result<String> {
    let mut s = format!(
        "# rotation study: wall-contact slip split per addition (simulated, 2D DEM, frictional)\n{COLUMNS}\n"
    );
    for r in rows {
        s.push_str(&typed::csv_line(&RotationRow::of(r))?);
        s.push('\n');
    }
    Ok(s)
}

/// Reads `rotation.csv` through [`RotationRow`].
pub fn read_csv(path: &std::path::Path) -> Result<Vec<RotationRow>> {
    typed::read_csv(path, HINT)
}

/// Runs `relax` first (the packing's own settling), for callers that start from a generator.
pub fn settle(eng: &mut Engine, guard: &mut Guard<Two>, p: &RelaxParams) -> Result<RelaxReport> {
    relax(eng, guard, p)
}
