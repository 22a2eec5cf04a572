//! What accuracy costs in time.
//!
//! 1. Time step: for dt from t_c/10 to t_c/1000, the head-on restitution error against the
//!    analytic e_n = exp(−γ_n t_c/2), and the static base force of a relaxed frictional pile
//!    (its deviation from the finest-dt pile, and the balance error |F_base + F_wall − W|/W),
//!    with the wall time of each.
//! 2. Equilibrium thresholds: a frictionless pile relaxed by damped dynamics and by FIRE to
//!    max-force thresholds 1e-2 … 1e-8; the error of the base force against its exact
//!    equilibrium value (the weight: no wall friction) vs wall time.

use super::engine::Engine;
use super::protocols::{fire, relax, Guard, RelaxParams};
use super::scene::Scene;
use super::walls::{BOTTOM, LEFT, RIGHT};
use crate::dem::scene::Equilibrium;
use crate::error::Result;
use crate::io::typed::{self, fmt};
use std::time::Instant;

/// Which study a row of the report belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Study {
    /// The time-step study.
    Dt,
    /// The threshold study with damped dynamics.
    Relax,
    /// The threshold study with FIRE.
    Fire,
}

impl Study {
    /// The name in the report.
    pub fn name(self) -> &'static str {
        match self {
            Study::Dt => "dt",
            Study::Relax => "relax",
            Study::Fire => "fire",
        }
    }
}

impl std::fmt::Display for Study {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Study {
    type Err = crate::error::Error;
    fn from_str(s: &str) -> Result<Study> {
        match s {
            "dt" => Ok(Study::Dt),
            "relax" => Ok(Study::Relax),
            "fire" => Ok(Study::Fire),
            other => Err(crate::error::Error::input(
                "study",
                format!("unknown study '{other}'"),
                "allowed values: dt, relax, fire",
            )),
        }
    }
}

/// One row of the report, and of the table `janssen accuracy dem --out` writes
/// ([`rows_csv`]) and `--from` reads back ([`read_rows`]).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Row {
    /// `dt`, `relax` or `fire`.
    pub study: Study,
    /// Name of the controlled parameter.
    pub x_name: String,
    /// Its value.
    #[serde(serialize_with = "fmt::e")]
    pub x: f64,
    /// The quantity whose error is reported.
    pub quantity: String,
    /// The measured value.
    #[serde(serialize_with = "fmt::e12")]
    pub value: f64,
    /// Its error (relative unless stated in `quantity`).
    #[serde(serialize_with = "fmt::e4")]
    pub error: f64,
    /// Wall time of the run \[s\].
    #[serde(serialize_with = "fmt::e4")]
    pub seconds: f64,
}

/// The table `janssen accuracy dem --out` writes, one [`Row`] per line.
pub fn rows_csv(rows: &[Row]) -> Result<String> {
    let mut table = String::from("study,x_name,x,quantity,value,error,seconds\n");
    for r in rows {
        table.push_str(&typed::csv_line(r)?);
        table.push('\n');
    }
    Ok(table)
}

/// Reads a table written by `janssen accuracy dem --out` ([`rows_csv`]); a missing column or
/// an unreadable cell is an input error naming the file, line and column.
pub fn read_rows(path: &std::path::Path) -> Result<Vec<Row>> {
    typed::read_csv(path, "give a CSV written by janssen accuracy dem --out")
}

fn collision_scene(dt: f64) -> Result<Scene> {
    let t = format!(
        "[container]\nside_walls=false\nbottom=false\n[material]\ndensity=1.0\ngamma_t=0.0\nmu=0.0\n\
         [effects]\ngravity=false\nfriction=false\nwall_friction=false\n[integrator]\ndt={dt:e}\nmax_dt_fraction=0.5\n\
         [[particles]]\nx=0.0\ny=5.0\nvx=0.5\n[[particles]]\nx=1.0\ny=5.0\nvx=-0.5\n"
    );
    Scene::parse(&t, "accuracy:collision", &[])
}

fn pile_scene(friction: bool, dt: f64) -> Result<Scene> {
    let f = if friction { "true" } else { "false" };
    let t = format!(
        "seed = 2\n[container]\nwidth = 4.0\n[effects]\nfriction={f}\nwall_friction={f}\n\
         [integrator]\ndt={dt:e}\nmax_dt_fraction=0.5\n[generator]\nkind=\"lattice\"\nn=20\npolydispersity=0.1\n"
    );
    Scene::parse(&t, "accuracy:pile", &[])
}

/// Restitution at time step `dt` (docs/physics.md §4 protocol) and the analytic value.
pub fn restitution(dt: f64) -> Result<(f64, f64)> {
    let s = collision_scene(dt)?;
    let mut e = Engine::from_scene(&s)?;
    e.run((0.02 / dt).ceil() as u64);
    let meff = 0.5 * s.material.mass(1.0);
    let (kn, gn) = (s.material.kn, s.material.gamma_n);
    let tc = std::f64::consts::PI / (kn / meff - 0.25 * gn * gn).sqrt();
    Ok((-(e.vx[0] - e.vx[1]), (-0.5 * gn * tc).exp()))
}

/// Relaxes the frictional 20-disk pile at `dt`; returns (base force, balance error, seconds).
pub fn frictional_pile(dt: f64) -> Result<(f64, f64, f64)> {
    let s = pile_scene(true, dt)?;
    let mut e = Engine::from_scene(&s)?;
    let mut g = Guard::from_scene(&s);
    let t = Instant::now();
    let p = RelaxParams {
        ke_per_disk: 1e-12,
        max_force: 1e-7,
        check_every: 1000,
        max_steps: (100.0 / dt) as u64,
        rule: Equilibrium::MeanKe,
        force_tol: 0.0,
        new_from: usize::MAX,
    };
    relax::relax(&mut e, &mut g, &p)?;
    let wt = e.wall_totals;
    let base = wt[BOTTOM].force[1];
    let bal =
        (base + wt[LEFT].tangential[1] + wt[RIGHT].tangential[1] - e.weight()).abs() / e.weight();
    Ok((base, bal, t.elapsed().as_secs_f64()))
}

/// The time-step study.
pub fn dt_study(fractions: &[f64], mut progress: impl FnMut()) -> Result<Vec<Row>> {
    let s = collision_scene(1e-5)?;
    let meff = 0.5 * s.material.mass(1.0);
    let tc =
        std::f64::consts::PI / (s.material.kn / meff - 0.25 * s.material.gamma_n.powi(2)).sqrt();
    // Pile disks have mass ≈ 1 (default density): their t_c.
    let sp = pile_scene(true, 1e-5)?;
    let tcp = sp.collision_time(1.0);
    let mut rows = vec![];
    let mut piles = vec![];
    for &f in fractions {
        let t = Instant::now();
        let (e, a) = restitution(f * tc)?;
        let secs = t.elapsed().as_secs_f64();
        rows.push(Row {
            study: Study::Dt,
            x_name: "dt_over_tc".into(),
            x: f,
            quantity: "restitution".into(),
            value: e,
            error: ((e - a) / a).abs(),
            seconds: secs,
        });
        let (base, bal, secs) = frictional_pile(f * tcp)?;
        piles.push((f, base, bal, secs));
        progress();
    }
    let finest = piles
        .iter()
        .min_by(|a, b| a.0.partial_cmp(&b.0).unwrap())
        .map(|p| p.1)
        .unwrap_or(f64::NAN);
    let w = Engine::from_scene(&sp)?.weight();
    for (f, base, bal, secs) in piles {
        rows.push(Row {
            study: Study::Dt,
            x_name: "dt_over_tc".into(),
            x: f,
            quantity: "base_force_vs_finest".into(),
            value: base,
            error: (base - finest).abs() / w,
            seconds: secs,
        });
        rows.push(Row {
            study: Study::Dt,
            x_name: "dt_over_tc".into(),
            x: f,
            quantity: "base_force_balance".into(),
            value: base,
            error: bal,
            seconds: secs,
        });
    }
    Ok(rows)
}

/// The threshold study on a frictionless pile (exact base force = weight).
pub fn threshold_study(max_forces: &[f64], mut progress: impl FnMut()) -> Result<Vec<Row>> {
    let s = pile_scene(false, 1e-4)?;
    let mut rows = vec![];
    for method in [Study::Relax, Study::Fire] {
        for &mf in max_forces {
            let mut e = Engine::from_scene(&s)?;
            let mut g = Guard::from_scene(&s);
            let p = RelaxParams {
                ke_per_disk: mf * mf,
                max_force: mf,
                check_every: 100,
                max_steps: 3_000_000,
                rule: Equilibrium::MeanKe,
                force_tol: 0.0,
                new_from: usize::MAX,
            };
            let t = Instant::now();
            if method == Study::Fire {
                fire::fire(&mut e, &mut g, &p, &fire::FireParams::default())?;
            } else {
                relax::relax(&mut e, &mut g, &p)?;
            }
            let secs = t.elapsed().as_secs_f64();
            let base = e.wall_totals[BOTTOM].force[1];
            let w = e.weight();
            rows.push(Row {
                study: method,
                x_name: "max_force".into(),
                x: mf,
                quantity: "base_force".into(),
                value: base,
                error: (base - w).abs() / w,
                seconds: secs,
            });
            progress();
        }
    }
    Ok(rows)
}
