//! Depth profiles (paper Figs. 3a, 3d) bin wall-contact values by depth below the pile top;
//! checked against a hand-computed case, and n_c against a counted one.

use janssen::dem::profiles::{bin_profile, n_c, WallRow};

#[test]
fn bins_match_a_hand_computed_case() {
    // width 2: bin 0 = [0, 2): depths 0.5, 1.9, and −1e-9 (round-off above the top) → values
    // 1, 3, 2: mean 2, sample std 1, sem 1/√3; bin 1 = [2, 4): empty; bin 2 = [4, 6): 4.0 → 10.
    let s = vec![(0.5, 1.0), (1.9, 3.0), (-1e-9, 2.0), (4.0, 10.0)];
    let b = bin_profile(&s, 2.0);
    assert_eq!(b.len(), 2);
    assert_eq!(b[0].n, 3);
    assert!((b[0].center - 1.0).abs() < 1e-15);
    assert!((b[0].mean - 2.0).abs() < 1e-15);
    assert!((b[0].sem - 1.0 / 3f64.sqrt()).abs() < 1e-12);
    assert_eq!(b[1].n, 1);
    assert!((b[1].center - 5.0).abs() < 1e-15);
    assert_eq!(b[1].mean, 10.0);
    assert_eq!(b[1].sem, 0.0);
}

#[test]
fn n_c_counts_contacts_per_unit_height() {
    let row = |disk| WallRow {
        n: 1,
        disk,
        wall: janssen::dem::walls::Wall::Left,
        x: 0.5,
        y: 0.0,
        depth: 0.0,
        f_n: 1.0,
        f_t: 0.0,
        mobilisation: 0.0,
    };
    let rows: Vec<WallRow> = (0..12).map(row).collect();
    assert!((n_c(&rows, 8.0) - 1.5).abs() < 1e-15);
}
