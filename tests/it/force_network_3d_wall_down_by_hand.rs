//! The 3D force-network numbers (paper Fig. 2c, d) on hand-built snapshots whose answers are
//! known: the strongest 5 % of grain–grain forces |F| = √(f_n² + f_t²) are picked by |F| (not
//! by f_n alone), a contact touches the wall when one of its grains is in the wall-contact file
//! and points down when the other centre is below that wall grain's, and the per-seed
//! fractions are averaged over seeds with their standard error. A run still going
//! (`.tmp-seed3`) counts only when asked for; a run without the snapshot, or whose two files
//! were taken after different insertions, is left out and listed with the reason.
//! `janssen ensemble network` writes the same numbers to network.csv.

use janssen::analysis::network3d::{self, PairContact};
use std::collections::HashSet;
use std::path::Path;
use std::process::Command;

/// A contact row i,j,fn,ft,i_x,i_y,i_z,j_x,j_y,j_z.
fn row(i: usize, j: usize, f_n: f64, f_t: f64, zi: f64, zj: f64) -> String {
    format!("{i},{j},{f_n},{f_t},3.5,0,{zi},2.5,0,{zj}\n")
}

const WALL_HEADER: &str = "# simulated (3D DEM): side-wall contacts after insertion 9 (pile top 10.2 sigma, 9 grains, settled=true)\nid,x,y,z,radius,fn_x,fn_y,fn_z,ft_x,ft_y,ft_z,slip_t_x,slip_t_y,slip_t_z,slip_r_x,slip_r_y,slip_r_z\n";

fn wall_file(ids: &[usize]) -> String {
    let mut t = WALL_HEADER.to_string();
    for id in ids {
        t.push_str(&format!(
            "{id},3.5,0,5,0.5,1,0,0,0,0,-0.1,0,0,1e-9,0,1e-9,0\n"
        ));
    }
    t
}

/// 60 contacts: the top ceil(5 % · 60) = 3 by |F|, then 57 weak ones of which `weak_down`
/// point down from wall grain 100. `top` gives the three strong rows.
fn contacts_file(top: &[String; 3], weak_down: usize) -> String {
    let mut t = "# simulated (3D DEM): grain-grain contacts\ni,j,fn,ft,i_x,i_y,i_z,j_x,j_y,j_z\n"
        .to_string();
    for r in top {
        t.push_str(r);
    }
    for k in 0..57 {
        if k < weak_down {
            t.push_str(&row(100, 10 + k, 1.0, 0.0, 5.0, 4.5));
        } else {
            t.push_str(&row(10 + k, 11 + k, 1.0, 0.0, 5.0, 4.5));
        }
    }
    t
}

fn write_run(dir: &Path, name: &str, finished: bool, contacts: Option<String>) {
    let p = dir.join("D8").join(name);
    std::fs::create_dir_all(&p).unwrap();
    if finished {
        std::fs::write(p.join("run.json"), "{}").unwrap();
    }
    std::fs::write(p.join("wall_contacts_h10.csv"), wall_file(&[100, 101])).unwrap();
    if let Some(c) = contacts {
        std::fs::write(p.join("contacts_h10.csv"), c).unwrap();
    }
}

/// Seed 1: of the top three, one is wall-down (grain 1 below wall grain 100), one touches the
/// wall but points up (grain 1 above wall grain 101), one misses the wall: 1/3. All: 1 + 9
/// wall-down of 60 = 1/6. Seed 2: all three strong contacts wall-down (one with the wall
/// grain as j), and 3 weak ones: 1 and 6/60 = 0.1. The strongest contact of seed 1 is strong
/// by its tangential force only (f_n small, f_t large): |F| must decide.
fn ensemble(dir: &Path) {
    let s1 = [
        row(100, 1, 0.5, 9.0, 5.0, 4.2),
        row(1, 101, 8.0, 0.0, 5.6, 5.0),
        row(2, 3, 7.0, 0.0, 3.0, 2.0),
    ];
    write_run(dir, "seed1", true, Some(contacts_file(&s1, 9)));
    let s2 = [
        row(100, 1, 9.0, 1.0, 5.0, 4.2),
        row(2, 101, 8.0, 0.0, 4.0, 5.0),
        row(101, 3, 7.0, 0.0, 5.0, 4.9),
    ];
    write_run(dir, "seed2", true, Some(contacts_file(&s2, 3)));
    // Still running: all three strong contacts miss the wall.
    let s3 = [
        row(2, 3, 9.0, 0.0, 3.0, 2.0),
        row(2, 4, 8.0, 0.0, 3.0, 2.0),
        row(2, 5, 7.0, 0.0, 3.0, 2.0),
    ];
    write_run(dir, ".tmp-seed3", false, Some(contacts_file(&s3, 0)));
    // Finished, but started before the contacts option existed.
    write_run(dir, "seed4", true, None);
    // Resumed with the option newly set: its contacts file is from a later insertion.
    let late = contacts_file(&s3, 0).replace(
        "grain-grain contacts",
        "grain-grain contacts after insertion 12 (pile top 11 sigma)",
    );
    write_run(dir, "seed5", true, Some(late));
}

#[test]
fn wall_down_fractions_of_a_hand_built_ensemble() {
    let dir = tempfile::tempdir().unwrap();
    ensemble(dir.path());
    let s = network3d::network_study(dir.path(), 8.0, &[10.0], false).unwrap();
    let per: Vec<(u64, usize, usize, usize)> = s
        .snapshots
        .iter()
        .map(|n| (n.seed, n.top, n.top_wall_down, n.all_wall_down))
        .collect();
    assert_eq!(per, [(1, 3, 1, 10), (2, 3, 3, 6)]);
    // Seed 1: (1/3 − 1/6) / √((1/6)(5/6)/3) = 0.7746.
    assert!((s.snapshots[0].z_vs_baseline() - 0.774_596_669).abs() < 1e-6);
    assert_eq!(
        s.missing,
        [
            (4, 10.0, "no contacts_h10.csv".to_string()),
            (
                5,
                10.0,
                "contacts after insertion 12, wall contacts after insertion 9".into()
            )
        ]
    );
    let r = &s.rows[0];
    assert_eq!(r.seeds, [1, 2]);
    // Mean of 1/3 and 1; s.e. = sample s.d. / √2 = |1 − 1/3| / 2.
    assert!((r.frac_wall_down.0 - 2.0 / 3.0).abs() < 1e-12, "{r:?}");
    assert!((r.frac_wall_down.1 - 1.0 / 3.0).abs() < 1e-12, "{r:?}");
    assert!(
        (r.baseline.0 - (1.0 / 6.0 + 0.1) / 2.0).abs() < 1e-12,
        "{r:?}"
    );
    assert!(
        (r.baseline.1 - (1.0 / 6.0 - 0.1) / 2.0).abs() < 1e-12,
        "{r:?}"
    );
    // The strongest contact of seed 1 is picked by |F|: by f_n alone it would be the weakest.
    let w = network3d::strongest_segments(
        &janssen::analysis::mechanism::ensemble_runs_with(dir.path(), false).unwrap()[0],
        10.0,
    )
    .unwrap()
    .unwrap()
    .0;
    assert!((w[0].force - 0.5f64.hypot(9.0)).abs() < 1e-12);
    assert!(w[0].wall_down);
    assert_eq!(w[0].a, (3.5, 5.0), "segments are in the (r, h) plane");

    let s = network3d::network_study(dir.path(), 8.0, &[10.0], true).unwrap();
    assert_eq!(s.rows[0].seeds, [1, 2, 3], "--unfinished reads .tmp-seed3");
    assert!(s.snapshots[2].unfinished);
    assert_eq!(s.snapshots[2].top_wall_down, 0);
}

#[test]
fn wall_down_counts_either_side_of_the_contact() {
    let wall: HashSet<usize> = [5].into_iter().collect();
    let c = |i, j, zi, zj| PairContact {
        i,
        j,
        f_n: 1.0,
        f_t: 0.0,
        pos_i: [0.0, 0.0, zi],
        pos_j: [0.0, 0.0, zj],
    };
    let set = [
        c(5, 1, 3.0, 2.0), // down from wall grain i
        c(1, 5, 2.0, 3.0), // down from wall grain j
        c(5, 1, 3.0, 3.5), // up
        c(1, 2, 3.0, 2.0), // no wall grain
    ];
    let (top, _, top_down, all_down) = network3d::analyse(&set, &wall, 0.5);
    assert_eq!((top, all_down), (2, 2));
    assert_eq!(
        top_down, 2,
        "ties keep file order: the first two are the top half"
    );
}

#[test]
fn cli_writes_network_csv_with_the_stated_columns() {
    let dir = tempfile::tempdir().unwrap();
    ensemble(dir.path());
    let out = dir.path().join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_janssen"))
        .args(["ensemble", "network"])
        .arg(dir.path())
        .args(["--diameter", "8", "--heights", "10", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let t = std::fs::read_to_string(out.join("network.csv")).unwrap();
    assert!(t.starts_with("# simulated"), "{t}");
    assert!(
        t.contains("below that wall grain's centre"),
        "the definition is stated"
    );
    let lines: Vec<&str> = t.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(
        lines[0],
        "diameter_sigma,fill_height_sigma,seeds,top_contacts_mean,frac_wall_down_mean,frac_wall_down_se,baseline_mean,baseline_se"
    );
    assert_eq!(lines[1], "8,10,2,3.0,0.6667,0.3333,0.1333,0.0333");
    assert!(out.join("network_seeds.csv").is_file());
    assert!(out.join("network-D8.svg").is_file());
    let svg = std::fs::read_to_string(out.join("network-D8.svg")).unwrap();
    assert!(
        svg.contains("Simulated") && svg.contains("seed 1"),
        "title says so"
    );
}
