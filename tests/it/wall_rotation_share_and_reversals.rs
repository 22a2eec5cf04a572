//! Rotation against translation at the wall (paper SM) on constructed snapshots: the share of a
//! contact's slip due to rotation is |slip_r| / (|slip_t| + |slip_r|) of the tangential slip
//! vectors (3-4-5 triangles make the magnitudes exact), rotation dominates only above one half,
//! a contact that did not slip is neither rotation- nor translation-dominated, and a reversal
//! is a sign change of the vertical wall friction f_t,z between a snapshot and the next one,
//! for grains on the wall in both. The per-D table averages per-seed fractions over seeds.

use janssen::analysis::mechanism::{self, rotation_share, Reversals};
use std::path::Path;

const HEADER: &str = "id,x,y,z,radius,fn_x,fn_y,fn_z,ft_x,ft_y,ft_z,slip_t_x,slip_t_y,slip_t_z,slip_r_x,slip_r_y,slip_r_z\n";

/// A wall-contact row: grain id, f_t,z, translational and rotational slip vectors.
fn row(id: usize, ft_z: f64, st: [f64; 3], sr: [f64; 3]) -> String {
    format!(
        "{id},3.5,0,5,0.5,-1,0,0,0,0.01,{ft_z},{},{},{},{},{},{}\n",
        st[0], st[1], st[2], sr[0], sr[1], sr[2]
    )
}

fn write(path: &Path, rows: &[String]) {
    let mut t = format!("# simulated (3D DEM): side-wall contacts after insertion 5 (pile top 10.1 sigma, 5 grains, settled=true)\n{HEADER}");
    for r in rows {
        t.push_str(r);
    }
    std::fs::write(path, t).unwrap();
}

/// Before: grains 1–5 on the wall. After: grain 1 rotation-dominated (share 5/(3+5)) and
/// reversed; grain 2 translation-dominated (share 3/(5+3)) and reversed; grain 3 exactly one
/// half (translation-dominated by the rule) and not reversed; grain 4 not slipping, reversed;
/// grain 5 left the wall; grain 6 is new (its share counts, it has no reversal).
fn pair(dir: &Path) {
    write(
        &dir.join("wall_contacts_h10.csv"),
        &[
            row(1, 0.2, [0.0; 3], [0.0; 3]),
            row(2, -0.1, [0.0; 3], [0.0; 3]),
            row(3, 0.3, [0.0; 3], [0.0; 3]),
            row(4, 0.3, [0.0; 3], [0.0; 3]),
            row(5, 0.3, [0.0; 3], [0.0; 3]),
        ],
    );
    write(
        &dir.join("wall_contacts_h10_next.csv"),
        &[
            row(1, -0.2, [3.0, 0.0, 0.0], [0.0, 3.0, 4.0]),
            row(2, 0.1, [0.0, 3.0, 4.0], [3.0, 0.0, 0.0]),
            row(3, 0.3, [3.0, 4.0, 0.0], [0.0, 4.0, 3.0]),
            row(4, -0.3, [0.0; 3], [0.0; 3]),
            row(6, 0.3, [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        ],
    );
}

#[test]
fn share_dominance_and_reversals_of_a_constructed_addition() {
    let dir = tempfile::tempdir().unwrap();
    pair(dir.path());
    let a = mechanism::read_wall_snapshot(&dir.path().join("wall_contacts_h10.csv")).unwrap();
    let b = mechanism::read_wall_snapshot(&dir.path().join("wall_contacts_h10_next.csv")).unwrap();
    let shares: Vec<Option<f64>> = b.rows.iter().map(rotation_share).collect();
    assert_eq!(
        shares,
        [Some(5.0 / 8.0), Some(3.0 / 8.0), Some(0.5), None, Some(0.5)]
    );
    let r = mechanism::reversals(&a, &b);
    assert_eq!(
        r,
        Reversals {
            share_sum: 5.0 / 8.0 + 3.0 / 8.0 + 0.5 + 0.5,
            slipping: 4,
            matched: 4,
            reversed: 3,
            rot: 1,
            reversed_rot: 1,
            trans: 2,
            reversed_trans: 1,
        }
    );
    assert_eq!(r.share_mean(), 0.5);
    assert_eq!(r.reversed_fraction(), 0.75);
    assert_eq!(r.reversed_trans_fraction(), 0.5);
    let bins = mechanism::reversals_by_share(&a, &b);
    // Shares 3/8 → [0.2, 0.4), 1/2 → [0.4, 0.6), 5/8 → [0.6, 0.8).
    assert_eq!(bins, [(0, 0), (1, 1), (1, 0), (1, 1), (0, 0)]);
}

#[test]
fn per_diameter_table_averages_seeds() {
    let dir = tempfile::tempdir().unwrap();
    for s in [1, 2] {
        let p = dir.path().join(format!("D4/seed{s}"));
        std::fs::create_dir_all(&p).unwrap();
        std::fs::write(p.join("run.json"), "{}").unwrap();
        pair(&p);
    }
    // Seed 2 differs: no reversal of grain 1.
    let p = dir.path().join("D4/seed2/wall_contacts_h10_next.csv");
    let t = std::fs::read_to_string(&p).unwrap().replace(
        "\n1,3.5,0,5,0.5,-1,0,0,0,0.01,-0.2,",
        "\n1,3.5,0,5,0.5,-1,0,0,0,0.01,0.2,",
    );
    std::fs::write(&p, t).unwrap();
    let adds = mechanism::seed_additions(dir.path(), &[10.0, 12.0]).unwrap();
    assert_eq!(adds.len(), 2);
    let csv = mechanism::rotation_by_diameter_rows(&adds).unwrap();
    let line = csv.lines().find(|l| l.starts_with("4,")).unwrap();
    // share 0.5 ± 0; rotation-dominated 1/3 ± 0; reversed 3/4 and 2/4: 0.625 ± 0.125;
    // reversed | rotation 1 and 0: 0.5 ± 0.5; reversed | translation 0.5 ± 0.
    assert_eq!(
        line,
        "4,10,2,8,0.5000,0.0000,0.3333,0.0000,0.6250,0.1250,0.5000,0.5000,0.5000,0.0000"
    );
}
