//! The 2D studies of `janssen study`, from a scene (or a width sweep) to the files they write
//! and the typed findings the command prints: the wedge test ([`wedge_study`]), the rotation
//! study ([`rotation_study`]), a deposition with its metrics ([`deposit_study`]) and closing
//! the loop with the continuum fit ([`closing_study`]). The figures are drawn by the caller
//! (`janssen::figures::studies`), above this layer.

use super::{closing, rotation, wedge};
use crate::continuum::Geometry;
use crate::dem::engine::Engine;
use crate::dem::metrics::{self, RunMetrics};
use crate::dem::profiles;
use crate::dem::protocols::add_one::AddOne;
use crate::dem::protocols::deposit::insertion_rng;
use crate::dem::protocols::{not_converged, Guard, RelaxParams};
use crate::dem::scene::Scene;
use crate::dem::simulate::{simulate, SimOptions};
use crate::dem::snapshot_view::DrawSnapshot;
use crate::error::{Error, Result};
use crate::fit::job::FitJob;
use crate::fit::problem::Choices;
use crate::io::typed::fmt;
use crate::io::write_atomic;
use rand::Rng;
use std::path::Path;

/// What the 2D wedge test found (`wedge.csv` and `summary.json` are written).
#[derive(Debug, Clone)]
pub struct WedgeStudy {
    /// The finding.
    pub finding: wedge::WedgeFinding,
    /// The larger FIRE residual force of the two relaxations \[Mg\].
    pub residual: f64,
    /// That residual over the normal stiffness: the displacement error \[σ\].
    pub displacement_error: f64,
}

/// `summary.json` of the 2D wedge test (keys sorted, as every JSON of the project).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WedgeSummary {
    /// `wedge`.
    pub study: String,
    /// What was simulated.
    pub simulated: String,
    /// Scene name.
    pub scene: String,
    /// Scene seed.
    pub seed: u64,
    /// Slot width \[σ\].
    pub width_sigma: f64,
    /// Disks before the addition.
    pub disks: usize,
    /// Id of the added disk.
    pub added_disk: usize,
    /// Where it came to rest (x, y) \[σ\].
    pub added_at: [f64; 2],
    /// Wall-touching disks.
    pub wall_disks: usize,
    /// Smallest rise that counts \[σ\].
    pub rise_threshold_sigma: f64,
    /// Largest displacement \[σ\].
    pub max_displacement_sigma: f64,
    /// FIRE residual force before the addition \[Mg\].
    #[serde(rename = "fire_residual_before_Mg")]
    pub fire_residual_before: f64,
    /// After \[Mg\].
    #[serde(rename = "fire_residual_after_Mg")]
    pub fire_residual_after: f64,
    /// The larger residual over the normal stiffness: the displacement error \[σ\].
    pub displacement_error_sigma: f64,
    /// The risen wall disks and their wedges.
    pub risen: Vec<wedge::Rise>,
    /// The finding in words.
    pub finding: String,
}

/// `summary.json` of the 2D rotation study (keys sorted).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RotationSummary {
    /// `rotation`.
    pub study: String,
    /// What was simulated.
    pub simulated: String,
    /// Scene name.
    pub scene: String,
    /// Scene seed.
    pub seed: u64,
    /// Slot width \[σ\].
    pub width_sigma: f64,
    /// Grain–grain friction coefficient.
    pub mu: f64,
    /// Grain–wall friction coefficient.
    pub mu_wall: f64,
    /// Grains added.
    pub additions: usize,
    /// Relaxations that did not meet their threshold.
    pub relaxations_not_converged: usize,
    /// The finding over every persisting wall contact.
    pub finding: rotation::RotationFinding,
}

/// The frictionless add-one test of a 2D scene (FIRE): `out/wedge.csv`, `out/summary.json`.
pub fn wedge_study(scene: &Scene, out: &Path) -> Result<WedgeStudy> {
    let mut eng = Engine::from_scene(scene)?;
    let mut guard = Guard::from_scene(scene);
    let p = RelaxParams::from_scene(scene);
    let a = AddOne::from_scene(scene);
    let (res, f) = wedge::wedge_test(&mut eng, &mut guard, &p, &a, wedge::RISE_THRESHOLD)?;
    for r in [&res.before, &res.after] {
        if !r.converged {
            return Err(not_converged(r, "FIRE"));
        }
    }
    let k = eng.n() - 1;
    let added = (eng.x[k], eng.y[k], eng.radius[k]);
    write_atomic(
        out.join("wedge.csv"),
        wedge::csv(&f, added, eng.walls.width)?.as_bytes(),
    )?;
    let summary = WedgeSummary {
        study: "wedge".into(),
        simulated: "2D DEM, frictionless, FIRE".into(),
        scene: scene.name.clone(),
        seed: scene.seed,
        width_sigma: eng.walls.width,
        disks: f.disks.len(),
        added_disk: f.added,
        added_at: [added.0, added.1],
        wall_disks: f.wall_disks,
        rise_threshold_sigma: f.threshold,
        max_displacement_sigma: f.max_displacement,
        fire_residual_before: f.residual_before,
        fire_residual_after: f.residual_after,
        displacement_error_sigma: f.residual_after.max(f.residual_before) / scene.material.kn,
        risen: f.risen.clone(),
        finding: wedge::finding_text(&f),
    };
    write_atomic(
        out.join("summary.json"),
        crate::io::typed::json_text(&summary)?.as_bytes(),
    )?;
    let residual = f.residual_after.max(f.residual_before);
    Ok(WedgeStudy {
        residual,
        displacement_error: residual / scene.material.kn,
        finding: f,
    })
}

/// What the rotation study found (`rotation.csv` and `summary.json` are written).
#[derive(Debug, Clone)]
pub struct RotationStudy {
    /// The finding over every persisting wall contact.
    pub finding: rotation::RotationFinding,
    /// Grains added.
    pub additions: usize,
}

/// The frictional add-one test of a 2D scene: `protocol.n_insert` successive additions (the
/// first at `add_x`, the others at random x), `out/rotation.csv`, `out/summary.json`.
pub fn rotation_study(scene: &Scene, out: &Path) -> Result<RotationStudy> {
    let mut eng = Engine::from_scene(scene)?;
    let mut guard = Guard::from_scene(scene);
    let p = RelaxParams::from_scene(scene);
    let settle = rotation::settle(&mut eng, &mut guard, &p)?;
    // the study runs add-one scenes (another kind: the default additions)
    let pr = scene.protocol.add_one().cloned().unwrap_or_default();
    let mut rows = vec![];
    let mut reports = vec![settle];
    let w = eng.walls.width;
    for k in 0..pr.n_insert.max(1) {
        let d = pr.add_diameter;
        let x = if k == 0 {
            pr.add_x
        } else {
            let mut rng = insertion_rng(scene.seed, k);
            0.5 * d + (w - d) * rng.gen::<f64>()
        };
        let (rep, r) =
            rotation::add_and_decompose(&mut eng, &mut guard, &p, x, d, pr.drop_height, k + 1)?;
        reports.push(rep);
        rows.extend(r);
    }
    let f = rotation::summarise(&rows);
    write_atomic(out.join("rotation.csv"), rotation::csv(&rows)?.as_bytes())?;
    let unconverged = reports.iter().filter(|r| !r.converged).count();
    let summary = RotationSummary {
        study: "rotation".into(),
        simulated: "2D DEM, frictional (shear history), damped dynamics".into(),
        scene: scene.name.clone(),
        seed: scene.seed,
        width_sigma: w,
        mu: scene.material.mu,
        mu_wall: scene.material.mu_wall(),
        additions: pr.n_insert.max(1),
        relaxations_not_converged: unconverged,
        finding: f.clone(),
    };
    write_atomic(
        out.join("summary.json"),
        crate::io::typed::json_text(&summary)?.as_bytes(),
    )?;
    Ok(RotationStudy {
        finding: f,
        additions: pr.n_insert.max(1),
    })
}

/// A 2D deposition run with its metrics and its final wall-friction profile.
#[derive(Debug, Clone)]
pub struct DepositStudy {
    /// The run's result lines (as `janssen simulate` prints them).
    pub lines: Vec<String>,
    /// The run's metrics (also written to `metrics.json`).
    pub metrics: RunMetrics,
    /// ⟨F_w⟩ of the final pile in 2σ depth bins \[Mg\].
    pub fw: Vec<profiles::Bin>,
}

/// Runs a 2D deposition scene into `out` (resumed from its checkpoint unless `force`), then
/// writes `metrics.json`; `draw_snapshot` draws `snapshot.svg` when the scene asks for it.
pub fn deposit_study(
    scene: &Scene,
    out: &Path,
    force: bool,
    quiet: bool,
    draw_snapshot: Option<DrawSnapshot>,
) -> Result<DepositStudy> {
    let rep = simulate(
        scene,
        &SimOptions {
            out: out.to_path_buf(),
            resume: !force && out.join("checkpoint.bin").exists(),
            force,
            threads: 1,
            quiet,
            checkpoint: Default::default(),
            draw_snapshot,
        },
    )?;
    let m = metrics::run_metrics(out)?;
    write_atomic(out.join("metrics.json"), m.to_json().as_bytes())?;
    let wall = profiles::read_wall_contacts(&out.join("deposit_wall_contacts.csv"))?;
    let last = profiles::last_state(&wall);
    let fw = profiles::bin_profile(
        &last.iter().map(|r| (r.depth, r.f_t)).collect::<Vec<_>>(),
        2.0,
    );
    Ok(DepositStudy {
        lines: rep.lines,
        metrics: m,
        fw,
    })
}

/// One width of `nc_fit.json`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NcFitPoint {
    /// Slot width W \[σ\].
    pub width: f64,
    /// Seeds.
    pub seeds: usize,
    /// Wall contacts per unit height, mean over seeds \[1/σ\].
    pub n_c: f64,
    /// Their s.d. over seeds (0 for one seed, as the seed tables write it; null when
    /// undefined).
    pub n_c_std: Option<f64>,
    /// Packing fraction φ (null when undefined).
    pub phi: Option<f64>,
}

/// `nc_fit.json` of the closing-the-loop study: n_c(W) and its fit σ n_c = 2a/(1 + b σ/W).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NcFitFile {
    /// What was simulated.
    pub simulated: String,
    /// The fitted law.
    pub law: String,
    /// Widths that entered the fit \[σ\].
    pub fitted_widths: Vec<f64>,
    /// How n_c was measured.
    pub note: String,
    /// a.
    pub a: f64,
    /// Its standard error (null when undefined).
    pub a_se: Option<f64>,
    /// b.
    pub b: f64,
    /// Its standard error (null when undefined).
    pub b_se: Option<f64>,
    /// Every width.
    pub points: Vec<NcFitPoint>,
}

impl NcFitFile {
    /// Reads `nc_fit.json` at `path`.
    pub fn read(path: &Path) -> Result<NcFitFile> {
        crate::io::typed::read_json(
            path,
            "regenerate it with janssen study data/dem2d/sweep-width --out DIR",
        )
    }
}

/// One row of `fits.csv` of the 2D closing-the-loop study: the continuum model fitted at one
/// slot width, written and read back through this struct. A quantity that does not exist (h_d
/// when m_a/m never returns to 1) or an error that cannot be propagated is an empty cell.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FitsRow {
    /// Slot width W \[σ\].
    #[serde(rename = "width_sigma", serialize_with = "fmt::shortest")]
    pub width: f64,
    /// Seeds.
    pub seeds: usize,
    /// Measured packing fraction φ (fixed in the fit).
    #[serde(serialize_with = "fmt::f5")]
    pub phi: f64,
    /// Measured wall contacts per unit height \[1/σ\].
    #[serde(serialize_with = "fmt::f5")]
    pub n_c: f64,
    /// ξ \[σ\].
    #[serde(
        serialize_with = "fmt::opt_e6",
        deserialize_with = "crate::io::typed::present"
    )]
    pub xi: Option<f64>,
    /// Its standard error.
    #[serde(
        serialize_with = "fmt::opt_e6",
        deserialize_with = "crate::io::typed::present"
    )]
    pub xi_se: Option<f64>,
    /// h_a \[σ\].
    #[serde(
        serialize_with = "fmt::opt_e6",
        deserialize_with = "crate::io::typed::present"
    )]
    pub h_a: Option<f64>,
    /// Its standard error.
    #[serde(
        serialize_with = "fmt::opt_e6",
        deserialize_with = "crate::io::typed::present"
    )]
    pub h_a_se: Option<f64>,
    /// h* \[σ\].
    #[serde(
        serialize_with = "fmt::opt_e6",
        deserialize_with = "crate::io::typed::present"
    )]
    pub h_star: Option<f64>,
    /// Its standard error.
    #[serde(
        serialize_with = "fmt::opt_e6",
        deserialize_with = "crate::io::typed::present"
    )]
    pub h_star_se: Option<f64>,
    /// F_c \[Mg\].
    #[serde(
        serialize_with = "fmt::opt_e6",
        deserialize_with = "crate::io::typed::present"
    )]
    pub f_c: Option<f64>,
    /// Its standard error.
    #[serde(
        serialize_with = "fmt::opt_e6",
        deserialize_with = "crate::io::typed::present"
    )]
    pub f_c_se: Option<f64>,
    /// k.
    #[serde(
        serialize_with = "fmt::opt_e6",
        deserialize_with = "crate::io::typed::present"
    )]
    pub k: Option<f64>,
    /// Its standard error.
    #[serde(
        serialize_with = "fmt::opt_e6",
        deserialize_with = "crate::io::typed::present"
    )]
    pub k_se: Option<f64>,
    /// h_d \[σ\] (empty when m_a/m never returns to 1).
    #[serde(
        serialize_with = "fmt::opt_e6",
        deserialize_with = "crate::io::typed::present"
    )]
    pub h_d: Option<f64>,
    /// Its standard error.
    #[serde(
        serialize_with = "fmt::opt_e6",
        deserialize_with = "crate::io::typed::present"
    )]
    pub h_d_se: Option<f64>,
    /// max(m_a/m) − 1 of the fitted model.
    #[serde(
        serialize_with = "fmt::opt_e6",
        deserialize_with = "crate::io::typed::present"
    )]
    pub excess: Option<f64>,
    /// Its standard error.
    #[serde(
        serialize_with = "fmt::opt_e6",
        deserialize_with = "crate::io::typed::present"
    )]
    pub excess_se: Option<f64>,
    /// Reduced χ² of the fit.
    #[serde(serialize_with = "fmt::f4")]
    pub reduced_chi2: f64,
}

/// What to do about a damaged `fits.csv`.
pub const FITS_HINT: &str = "regenerate it with janssen study data/dem2d/sweep-width";

/// Reads `fits.csv` through [`FitsRow`].
pub fn read_fits(path: &Path) -> Result<Vec<FitsRow>> {
    crate::io::typed::read_csv(path, FITS_HINT)
}

/// Closing the loop on a width sweep (`fits.csv`, `nc_fit.json`, per width `readings-W=…csv`,
/// `fit-W=…json`, `fit-curve-W=…csv`).
#[derive(Debug, Clone)]
pub struct ClosingStudy {
    /// a, b of σ n_c = 2a/(1 + bσ/W) and their standard errors (a, b, s.e. a, s.e. b).
    pub nc_fit: (f64, f64, f64, f64),
    /// Per fitted width: W and its `fits.csv` row.
    pub rows: Vec<(f64, String)>,
    /// Widths whose fit failed, with the reason.
    pub notes: Vec<String>,
}

/// `x` to 6 decimals (the values the fits are fixed at, as the reports print them).
fn round6(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

/// Per width of the sweep the seed-averaged readings, φ and n_c; σ n_c = 2a/(1 + bσ/W) fitted;
/// the continuum model (slot) fitted per width through [`FitJob`] (φ, a, b fixed at the
/// measured values).
pub fn closing_study(sweep: &Path, out: &Path) -> Result<ClosingStudy> {
    let ws = closing::widths(sweep)?;
    let mut nc_pts = vec![];
    let mut per_w = vec![];
    for &w in &ws {
        let runs = closing::runs_of_width(sweep, w)?;
        let ms: Vec<metrics::RunMetrics> = runs
            .iter()
            .map(|r| metrics::run_metrics(r))
            .collect::<Result<_>>()?;
        let (nc, nc_sd) = metrics::mean_std(&ms.iter().map(|m| m.n_c).collect::<Vec<_>>());
        let (rows, phi) = closing::averaged_readings(&runs)?;
        let file = out.join(format!("readings-W={w}.csv"));
        write_atomic(
            &file,
            closing::readings_csv(w, &rows, runs.len()).as_bytes(),
        )?;
        // n_c = wall contacts / pile height includes the sparser top layers, so only the
        // equally tall columns (≥ 25σ) enter the n_c(W) fit.
        let (hmean, _) = metrics::mean_std(&ms.iter().map(|m| m.final_height).collect::<Vec<_>>());
        if hmean >= 25.0 {
            nc_pts.push((w, nc));
        }
        per_w.push((w, runs.len(), phi, nc, nc_sd, file));
    }
    let (a, b, sa, sb) = closing::fit_nc(&nc_pts);
    let nc_file = NcFitFile {
        simulated: "2D DEM width sweep".into(),
        law: "sigma n_c = 2a/(1 + b sigma/W)".into(),
        fitted_widths: nc_pts.iter().map(|p| p.0).collect(),
        note: "n_c = side-wall contacts of the final pile / its height; only columns >= 25 sigma tall are fitted (shorter ones have a larger share of sparse top layers)".into(),
        // a NaN is written null, as serde_json always wrote it
        a,
        a_se: Some(sa),
        b,
        b_se: Some(sb),
        points: per_w
            .iter()
            .map(|p| NcFitPoint {
                width: p.0,
                seeds: p.1,
                n_c: p.3,
                n_c_std: Some(p.4),
                phi: Some(p.2),
            })
            .collect(),
    };
    write_atomic(
        out.join("nc_fit.json"),
        crate::io::typed::json_text(&nc_file)?.as_bytes(),
    )?;
    let mut rows_out = vec![];
    let mut notes = vec![];
    let mut csv = format!("# continuum model (slot) fitted to the seed-averaged 2D DEM depositions (simulated); phi, a, b fixed at the measured values; weighted by the standard error across seeds per 1σ bin (absolute errors)\n{}\n", crate::io::typed::csv_header(&FitsRow::default())?);
    for (w, seeds, phi, nc, _, file) in &per_w {
        let job = FitJob {
            files: vec![file.clone()],
            geometry: Some(Geometry::Slot),
            choices: Choices {
                fix: vec![
                    ("phi".into(), Some(round6(*phi))),
                    ("a".into(), Some(round6(a))),
                    ("b".into(), Some(round6(b))),
                ],
                ..Choices::default()
            },
            ..FitJob::default()
        };
        let run = match job.run() {
            Ok(r) => r,
            Err(e) => {
                notes.push(format!("fit at W = {w} failed: {e}"));
                continue;
            }
        };
        let rep = run.report(run.seconds);
        write_atomic(
            out.join(format!("fit-W={w}.json")),
            serde_json::to_string_pretty(&rep)
                .map_err(|e| Error::runtime(e.to_string()))?
                .as_bytes(),
        )?;
        write_atomic(
            out.join(format!("fit-curve-W={w}.csv")),
            run.curves_csv()?.as_bytes(),
        )?;
        // A quantity that does not exist (h_d when m_a/m never returns to 1) or an error that
        // cannot be propagated is an empty cell, not a number.
        let series = run.readings.series[0].name.clone();
        let est = |n: &str| run.estimate(n, Some(&series));
        let der = |n: &str| run.derived(n, &series);
        let row = FitsRow {
            width: *w,
            seeds: *seeds,
            phi: *phi,
            n_c: *nc,
            xi: est("xi").map(|x| x.0),
            xi_se: est("xi").map(|x| x.1),
            h_a: est("h_a").map(|x| x.0),
            h_a_se: est("h_a").map(|x| x.1),
            h_star: est("h_star").map(|x| x.0),
            h_star_se: est("h_star").map(|x| x.1),
            f_c: est("f_c").map(|x| x.0),
            f_c_se: est("f_c").map(|x| x.1),
            k: est("k").map(|x| x.0),
            k_se: est("k").map(|x| x.1),
            h_d: der("h_d").map(|x| x.0),
            h_d_se: der("h_d").and_then(|x| x.1),
            excess: der("excess").map(|x| x.0),
            excess_se: der("excess").and_then(|x| x.1),
            reduced_chi2: run.main_fit().reduced_chi2,
        };
        let line = crate::io::typed::csv_line(&row)?;
        csv.push_str(&line);
        csv.push('\n');
        rows_out.push((*w, line));
    }
    write_atomic(out.join("fits.csv"), csv.as_bytes())?;
    Ok(ClosingStudy {
        nc_fit: (a, b, sa, sb),
        rows: rows_out,
        notes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_nc_fit_reads_and_a_missing_key_is_named() {
        let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/dem2d/fit/nc_fit.json");
        let f = NcFitFile::read(&p).unwrap();
        assert!(f.a > 0.0 && !f.points.is_empty());
        let text = crate::io::typed::json_text(&f).unwrap();
        let back: NcFitFile = crate::io::typed::parse_json(&text, "nc_fit.json", "").unwrap();
        assert_eq!(back.points.len(), f.points.len());
        let e = crate::io::typed::parse_json::<NcFitFile>(
            &text.replace("\"b\":", "\"beta\":"),
            "nc_fit.json",
            "",
        )
        .unwrap_err();
        assert!(e.to_string().contains("missing field `b`"), "{e}");
    }
}
