//! Labels true to the run: a 3D sweep's tables say "3D DEM", a cylinder's `summary.json` names
//! one cylinder wall and spheres (no left/right walls, no disks), n_c of a cylinder run is the
//! number of grains on the side wall per unit height (checked against the engine's own
//! side-wall contact list of the shipped D = 4σ run), and no help text speaks in tracker words
//! or calls the DEM 2D only.

use crate::common::janssen;
use std::path::Path;

#[test]
fn cylinder_n_c_counts_the_grains_on_the_side_wall() {
    let run = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/dem3d/sweep-diameter/D4/seed1");
    // the engine's list of side-wall contacts after the last insertion (pile top in its comment)
    let text = std::fs::read_to_string(run.join("wall_contacts_h16.csv")).unwrap();
    assert!(text.contains("after insertion 201"));
    let contacts = text.lines().filter(|l| !l.starts_with('#')).count() - 1;
    let m = janssen::dem::metrics::run_metrics(&run).unwrap();
    assert_eq!(m.n_insert, 201);
    let want = contacts as f64 / m.final_height;
    assert!(
        (m.n_c - want).abs() < 1e-12,
        "n_c {} vs {contacts} contacts / {}σ",
        m.n_c,
        m.final_height
    );
}

#[test]
fn a_3d_sweep_is_labelled_3d_with_one_cylinder_wall() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sw3");
    let r = janssen(&[
        "sweep",
        "models/scenes/deposit3d-small.toml",
        "--param",
        "container.diameter=4",
        "--seeds",
        "1",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--threads",
        "1",
        "--set",
        "protocol.n_insert=6",
        "--set",
        "protocol.ke_per_disk=1e-5",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    for f in ["summary.csv", "curves.csv"] {
        let t = std::fs::read_to_string(out.join(f)).unwrap();
        assert!(
            t.starts_with("# ") && t.lines().next().unwrap().contains("3D DEM"),
            "{f}: {t}"
        );
        assert!(!t.contains("2D"), "{f}: {t}");
    }
    let s: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("container.diameter=4,seed=1/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(s["spheres"], 6);
    assert!(s["cylinder_wall_force"].is_array());
    for k in ["disks", "left_wall_force", "right_wall_force"] {
        assert!(s.get(k).is_none(), "{k} in a cylinder's summary");
    }
}

#[test]
fn help_texts_cover_3d_and_use_no_tracker_words() {
    let top = String::from_utf8_lossy(&janssen(&["--help"]).stdout).to_string();
    assert!(!top.contains("Run a 2D disk DEM scene"), "{top}");
    for cmd in [
        vec!["simulate"],
        vec!["study"],
        vec!["sweep"],
        vec!["fit"],
        vec!["predict"],
        vec!["ensemble", "summary"],
        vec!["ensemble", "fit"],
        vec!["ensemble", "compare"],
    ] {
        let mut a = cmd.clone();
        a.push("--help");
        let h = String::from_utf8_lossy(&janssen(&a).stdout).to_string();
        assert!(!h.is_empty(), "{cmd:?}");
        assert!(!h.to_lowercase().contains("issue "), "{cmd:?}: {h}");
        if cmd[0] == "simulate" || cmd[0] == "study" {
            assert!(h.contains("3D"), "{cmd:?} help does not cover 3D: {h}");
        }
    }
}
