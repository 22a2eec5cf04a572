//! One layout, read everywhere: `janssen ensemble summary` reads the folders `janssen sweep`
//! writes by default (`container.width=W,seed=S`), not only `D{D}/seed{S}`, and its summary
//! has one row per swept value with the seeds it found.

use crate::common::janssen;

#[test]
fn ensemble_summary_reads_the_sweep_default_layout() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sw");
    let o = out.to_str().unwrap();
    let r = janssen(&[
        "sweep",
        "models/scenes/deposit-small.toml",
        "--param",
        "container.width=4",
        "--seeds",
        "2",
        "--out",
        o,
        "--quiet",
        "--set",
        "protocol.n_insert=30",
        "--set",
        "protocol.ke_per_disk=1e-5",
        "--threads",
        "1",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let summary = dir.path().join("ens.csv");
    let r = janssen(&[
        "ensemble",
        "summary",
        o,
        "--no-fit",
        "--out",
        summary.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let text = std::fs::read_to_string(&summary).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert!(rows[0].ends_with(",flags"), "{text}");
    assert_eq!(rows.len(), 2, "{text}");
    assert!(rows[1].starts_with("4,2,"), "{text}");
}
