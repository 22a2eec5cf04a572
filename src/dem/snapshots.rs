//! What a deposition keeps besides its records: `readings.csv` (the settled records in the
//! fit toolkit's readings format) and per-contact snapshots at chosen fill heights —
//! `wall_contacts_h{H}.csv` (every grain–side-wall contact: position, radius, the wall's
//! normal and tangential force on the grain, and the contact-point slip of the last step
//! split into its translational and rotational parts) at the first settled record with pile
//! top ≥ H, the same for the next record (`wall_contacts_h{H}_next.csv`, for friction
//! reversals between consecutive additions), and `contacts_h{H}.csv` (every grain–grain
//! contact). Heights in σ as plain numbers (`wall_contacts_h10.csv`).

use super::dim::{dot, Dim};
use super::engine::EngineN;
use super::protocols::deposit::InsertionRecord;
use super::run_files::snapshot::{PairContactRow, WallSnapshotRow};
use super::scene::Scene;
use super::walls::{WallGeometry, BOTTOM};
use crate::error::Result;
use crate::io::write_atomic;
use std::path::{Path, PathBuf};

/// Columns of `readings.csv`.
pub const READINGS_COLUMNS: &str =
    "series,geometry,diameter_sigma,height_sigma,added_mass_M,apparent_mass_M";

/// Series name of a deposition run: `dem3d_D4_seed1` (2D: `dem2d_W4_seed1`).
pub fn series_name(scene: &Scene) -> String {
    let (tag, letter) = match scene.dimension.n() {
        2 => ("dem2d", "W"),
        _ => ("dem3d", "D"),
    };
    format!(
        "{tag}_{letter}{}_seed{}",
        scene.container.size(),
        scene.seed
    )
}

/// A readings row of a settled record.
pub fn readings_row<D: Dim>(scene: &Scene, rec: &InsertionRecord<D>) -> Option<String> {
    if !rec.relax.converged {
        return None;
    }
    use crate::continuum::Geometry;
    let row = crate::dem::run_files::deposit::ReadingRow {
        series: series_name(scene),
        geometry: if D::N == 2 {
            Geometry::Slot
        } else {
            Geometry::Cylinder
        },
        diameter: scene.container.size(),
        height: rec.height,
        added_mass: rec.added_mass,
        apparent_mass: rec.apparent_mass,
    };
    crate::io::typed::csv_line(&row).ok()
}

/// The whole `readings.csv` from its rows.
pub fn readings_csv(scene: &Scene, rows: &[String]) -> String {
    let mut t = format!(
        "# simulated: janssen {}D DEM sequential deposition, scene={} seed={} {}={} mu={} (settled records only)\n# reduced units sigma = M = g = 1; height_sigma = pile top = max grain-centre height + radius; apparent_mass_M = floor force / g\n",
        scene.dimension.n(),
        scene.name,
        scene.seed,
        scene.container.size_key(),
        scene.container.size(),
        scene.material.mu
    );
    t.push_str(READINGS_COLUMNS);
    t.push('\n');
    for r in rows {
        t.push_str(r);
        t.push('\n');
    }
    t
}

/// A fill height as a file-name number (`10`, `12.5`).
pub fn height_tag(h: f64) -> String {
    format!("{h}")
}

/// Snapshot bookkeeping of one deposition run.
pub struct Snapshots {
    dir: PathBuf,
    wall_at: Vec<f64>,
    pairs_at: Vec<f64>,
    next_due: Vec<f64>,
    /// Heights whose snapshot is written (`wall_contacts`, `contacts`): the state a checkpoint
    /// carries, so that a resumed run writes exactly the snapshots an uninterrupted one would.
    done: [Vec<f64>; 2],
    /// Decide by the files on disk instead (a run resumed from a checkpoint that predates
    /// this state).
    by_files: bool,
}

impl Snapshots {
    /// From the scene's `[output] wall_contacts_at`, `contacts_at`.
    pub fn new(scene: &Scene, dir: &Path) -> Snapshots {
        Snapshots {
            dir: dir.to_path_buf(),
            wall_at: scene.output.wall_contacts_at.clone(),
            pairs_at: scene.output.contacts_at.clone(),
            next_due: vec![],
            done: [vec![], vec![]],
            by_files: false,
        }
    }

    /// The state to carry in a checkpoint, as (name, value) entries.
    pub fn state(&self) -> Vec<(String, u64)> {
        let mut v = vec![];
        for (tag, hs) in [
            ("wall", &self.done[0]),
            ("pairs", &self.done[1]),
            ("next", &self.next_due),
        ] {
            v.extend(hs.iter().map(|h| (format!("snapshot:{tag}"), h.to_bits())));
        }
        v
    }

    /// Restores [`Snapshots::state`] from a checkpoint's entries; with no entries at all (a
    /// checkpoint from before appended files), snapshots already on disk count as written.
    pub fn restore(&mut self, entries: &[(String, u64)]) {
        for (name, bits) in entries {
            let h = f64::from_bits(*bits);
            match name.as_str() {
                "snapshot:wall" => self.done[0].push(h),
                "snapshot:pairs" => self.done[1].push(h),
                "snapshot:next" => self.next_due.push(h),
                _ => {}
            }
        }
        // checkpoints with appended-file lengths always list deposit.csv
        self.by_files = entries.is_empty();
    }

    /// The snapshot files that [`Snapshots::restore`] says were written but that are not on
    /// disk (file names), `_next` files included once their state has been recorded.
    pub fn missing(&self) -> Vec<String> {
        let mut v = vec![];
        if self.by_files {
            return v;
        }
        let mut check = |p: PathBuf| {
            if !p.exists() {
                v.push(
                    p.file_name()
                        .map(|f| f.to_string_lossy().into_owned())
                        .unwrap_or_default(),
                );
            }
        };
        for &h in &self.done[0] {
            check(self.path("wall_contacts", h, ""));
            if !self.next_due.contains(&h) {
                check(self.path("wall_contacts", h, "_next"));
            }
        }
        for &h in &self.done[1] {
            check(self.path("contacts", h, ""));
        }
        v
    }

    fn due(&self, k: usize, h: f64, p: &Path) -> bool {
        if self.by_files {
            !p.exists()
        } else {
            !self.done[k].contains(&h)
        }
    }

    fn path(&self, what: &str, h: f64, suffix: &str) -> PathBuf {
        self.dir
            .join(format!("{what}_h{}{suffix}.csv", height_tag(h)))
    }

    /// Writes the snapshots that `rec` (just recorded, engine in that state) is due for. A
    /// snapshot already on disk (a resumed run) is not rewritten.
    pub fn after_record<D: WallGeometry>(
        &mut self,
        eng: &EngineN<D>,
        rec: &InsertionRecord<D>,
    ) -> Result<()> {
        for h in std::mem::take(&mut self.next_due) {
            let p = self.path("wall_contacts", h, "_next");
            write_atomic(&p, wall_contacts_csv(eng, rec)?.as_bytes())?;
        }
        if !rec.relax.converged {
            return Ok(());
        }
        for h in self.wall_at.clone() {
            let p = self.path("wall_contacts", h, "");
            if rec.height >= h && self.due(0, h, &p) {
                write_atomic(&p, wall_contacts_csv(eng, rec)?.as_bytes())?;
                self.next_due.push(h);
                self.done[0].push(h);
            }
        }
        for h in self.pairs_at.clone() {
            let p = self.path("contacts", h, "");
            if rec.height >= h && self.due(1, h, &p) {
                write_atomic(&p, pair_contacts_csv(eng, rec)?.as_bytes())?;
                self.done[1].push(h);
            }
        }
        Ok(())
    }
}

/// Every grain–side-wall contact of the state (rows
/// [`crate::dem::run_files::snapshot::WallSnapshotRow`]).
pub fn wall_contacts_csv<D: WallGeometry>(
    eng: &EngineN<D>,
    rec: &InsertionRecord<D>,
) -> Result<String> {
    let mut t = format!(
        "# simulated ({}D DEM): side-wall contacts after insertion {} (pile top {:.6} sigma, {} grains, settled={}); forces of the wall on the grain [Mg]; slip_t/slip_r = translational/rotational contact-point slip of one step [sigma]\n{}\n",
        D::N,
        rec.n,
        rec.height,
        eng.n(),
        rec.relax.converged,
        WallSnapshotRow::header(D::N)?
    );
    let three = D::N == 3;
    for i in 0..eng.n() {
        for c in eng.wall_contacts_of(i) {
            if c.wall == BOTTOM {
                continue;
            }
            let p = eng.pos(i);
            let v = eng.vel(i);
            let rsq = dot::<D>(&c.del, &c.del);
            let vnnr = dot::<D>(&v, &c.del);
            let vt = D::vec(|k| v[k] - c.del[k] * vnnr / rsq);
            let wsum = if eng.flags.rotation {
                D::wscale(eng.radius[i], eng.omega[i])
            } else {
                D::W::default()
            };
            let vtr = D::slip(vt, c.del, wsum, 1.0 / rsq.sqrt());
            let slip_t = |k: usize| vt[k] * eng.dt;
            let slip_r = |k: usize| (vtr[k] - vt[k]) * eng.dt;
            let row = WallSnapshotRow {
                id: i,
                x: p[0],
                y: p[1],
                z: three.then(|| p[2]),
                radius: eng.radius[i],
                fn_x: c.fn_v[0],
                fn_y: c.fn_v[1],
                fn_z: three.then(|| c.fn_v[2]),
                ft_x: c.ft_v[0],
                ft_y: c.ft_v[1],
                ft_z: three.then(|| c.ft_v[2]),
                slip_t_x: slip_t(0),
                slip_t_y: slip_t(1),
                slip_t_z: three.then(|| slip_t(2)),
                slip_r_x: slip_r(0),
                slip_r_y: slip_r(1),
                slip_r_z: three.then(|| slip_r(2)),
            };
            t.push_str(&crate::io::typed::csv_line(&row)?);
            t.push('\n');
        }
    }
    Ok(t)
}

/// Every grain–grain contact of the state: |F_n|, |F_t| and both centres (rows
/// [`crate::dem::run_files::snapshot::PairContactRow`]).
pub fn pair_contacts_csv<D: WallGeometry>(
    eng: &EngineN<D>,
    rec: &InsertionRecord<D>,
) -> Result<String> {
    let mut t = format!(
        "# simulated ({}D DEM): grain-grain contacts after insertion {} (pile top {:.6} sigma, {} grains); fn, ft = normal and tangential force magnitudes [Mg]\n{}\n",
        D::N,
        rec.n,
        rec.height,
        eng.n(),
        PairContactRow::header(D::N)?
    );
    let three = D::N == 3;
    for c in eng.contacts() {
        let Some(j) = c.j else { continue };
        let (pi, pj) = (eng.pos(c.i), eng.pos(j));
        let row = PairContactRow {
            i: c.i,
            j,
            f_n: dot::<D>(&c.fn_v, &c.fn_v).sqrt(),
            f_t: dot::<D>(&c.ft_v, &c.ft_v).sqrt(),
            i_x: pi[0],
            i_y: pi[1],
            i_z: three.then(|| pi[2]),
            j_x: pj[0],
            j_y: pj[1],
            j_z: three.then(|| pj[2]),
        };
        t.push_str(&crate::io::typed::csv_line(&row)?);
        t.push('\n');
    }
    Ok(t)
}
