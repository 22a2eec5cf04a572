//! The tables a study writes and another reads back (the ensemble summaries, the threshold and
//! friction tables, the 2D sweep, fit, wedge and rotation tables, the replicate fit report) are
//! read through one serde struct each: a shipped table reads, and the same table with one
//! column (or key) renamed is an input error (exit 2) naming the file and the column, never
//! a column of NaNs.

use janssen::error::Result;
use std::path::{Path, PathBuf};

fn shipped(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data").join(rel)
}

/// Reads the shipped `rel` with `read`; then a copy whose header has `column` renamed, which
/// must fail naming the file and the column.
fn check<T>(rel: &str, column: &str, read: impl Fn(&Path) -> Result<T>) {
    let file = shipped(rel);
    read(&file).unwrap_or_else(|e| panic!("shipped {rel}: {e}"));
    let text = std::fs::read_to_string(&file).unwrap();
    let renamed = format!("{column}_renamed");
    let bad = if rel.ends_with(".json") {
        text.replacen(&format!("\"{column}\":"), &format!("\"{renamed}\":"), 1)
    } else {
        // the header is the first line that is not a comment
        let mut seen_header = false;
        let mut lines = vec![];
        for l in text.lines() {
            if !seen_header && !l.starts_with('#') {
                seen_header = true;
                let cells: Vec<&str> = l
                    .split(',')
                    .map(|c| if c == column { renamed.as_str() } else { c })
                    .collect();
                lines.push(cells.join(","));
            } else {
                lines.push(l.to_string());
            }
        }
        lines.join("\n") + "\n"
    };
    assert_ne!(bad, text, "{rel} has no column {column}");
    let dir = tempfile::tempdir().unwrap();
    let name = file.file_name().unwrap();
    let copy = dir.path().join(name);
    std::fs::write(&copy, bad).unwrap();
    let e = match read(&copy) {
        Ok(_) => panic!("{rel} with {column} renamed was read"),
        Err(e) => e,
    };
    let msg = e.to_string();
    assert!(
        msg.contains(&name.to_string_lossy().to_string()) && msg.contains(column),
        "{rel}: {msg}"
    );
    assert_eq!(e.exit_code(), 2, "{msg}");
}

#[test]
fn ensemble_tables() {
    use janssen::fit::ensemble;
    check(
        "dem3d/sweep-diameter/summary.csv",
        "h_star_se",
        ensemble::read_summary,
    );
    check(
        "dem3d/sweep-diameter/summary.csv",
        "flags",
        ensemble::read_summary,
    );
    check(
        "dem3d/sweep-diameter/summary_bins.csv",
        "se_ratio",
        ensemble::read_bins,
    );
    check(
        "dem3d/sweep-diameter/summary_bins.csv",
        "in_every_seed",
        ensemble::read_bins,
    );
    check(
        "dem3d/sweep-mu/summary_bins.csv",
        "mean_ratio",
        janssen::analysis::friction::read_bins,
    );
    check(
        "dem3d/threshold/threshold.csv",
        "noise_sd",
        janssen::analysis::threshold::read_table,
    );
    check(
        "dem3d/sweep-diameter/joint_fit.json",
        "pooled",
        janssen::fit::replicates::read_reports,
    );
}

#[test]
fn study_tables_2d() {
    check(
        "dem2d/sweep-width/summary.csv",
        "curve_max_ratio_sem",
        janssen::dem::sweep::read_summary,
    );
    check(
        "dem2d/sweep-mu/curves.csv",
        "ratio_std",
        janssen::dem::sweep::read_curves,
    );
    check(
        "dem2d/fit/fits.csv",
        "excess_se",
        janssen::analysis::study2d::read_fits,
    );
    check(
        "dem2d/fit/fit-curve-W=8.csv",
        "ratio",
        janssen::fit::job::read_curves,
    );
    check(
        "dem2d/wedge/wedge.csv",
        "role",
        janssen::analysis::wedge::read_csv,
    );
    check(
        "dem2d/rotation/rotation.csv",
        "f_t_after",
        janssen::analysis::rotation::read_csv,
    );
    check(
        "dem3d/wedge/seed3.csv",
        "wedge",
        janssen::analysis::wedge3d::read_csv,
    );
}

#[test]
fn mechanism_tables_3d() {
    use janssen::analysis::mechanism::{self, RotationByDiameterKey, RotationStats};
    check(
        "dem3d/mechanism/rotation_bins.csv",
        "reversed_mean",
        mechanism::read_rotation_bins,
    );
    check(
        "dem3d/mechanism/rotation_by_diameter.csv",
        "reversed_when_rotation_dominated_se",
        mechanism::read_keyed::<RotationByDiameterKey>,
    );
    let rows: Vec<(RotationByDiameterKey, RotationStats)> =
        mechanism::read_keyed(&shipped("dem3d/mechanism/rotation_by_diameter.csv")).unwrap();
    assert!(!rows.is_empty() && rows.iter().all(|r| r.1.rotation_share_mean.is_some()));
}
