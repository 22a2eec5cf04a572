//! `janssen sweep` runs independent jobs: shards split them without overlap, a finished run is
//! skipped on rerun, a lost run is redone with the same bytes (same seed → same run), and the
//! summary holds one row per parameter value with the number of seeds it averaged.

use janssen::dem::sweep::{parse_params, parse_shard, plan, sweep};
use std::path::Path;

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap()
}

#[test]
fn shards_resume_and_summarise() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sw");
    let scene = Path::new("models/scenes/deposit-small.toml");
    let params = parse_params(&["container.width=3,4".into()]).unwrap();
    let set = vec![
        "protocol.n_insert=3".into(),
        "protocol.max_steps=20000".into(),
    ];
    assert_eq!(plan(&params, 2).len(), 4);
    assert_eq!(parse_shard("2/2").unwrap(), (2, 2));
    assert!(parse_shard("3/2").is_err());
    let a = sweep(scene, &params, 2, (1, 2), 1, &set, &out, true).unwrap();
    assert_eq!((a.ran, a.skipped, a.other_shards), (2, 0, 2));
    let b = sweep(scene, &params, 2, (2, 2), 2, &set, &out, true).unwrap();
    assert_eq!((b.ran, b.skipped, b.other_shards), (2, 0, 2));
    let c = sweep(scene, &params, 2, (1, 1), 2, &set, &out, true).unwrap();
    assert_eq!((c.ran, c.skipped), (0, 4));
    // Lose one run: it is redone, byte-identical.
    let run = out.join("container.width=4,seed=2");
    let before = read(&run.join("deposit.csv"));
    std::fs::remove_dir_all(&run).unwrap();
    let d = sweep(scene, &params, 2, (1, 1), 1, &set, &out, true).unwrap();
    assert_eq!((d.ran, d.skipped), (1, 3));
    assert_eq!(read(&run.join("deposit.csv")), before);
    assert!(!run.join("checkpoint.bin").exists());
    let summary = read(&out.join("summary.csv"));
    let rows: Vec<&str> = summary.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(rows.len(), 3, "{summary}");
    assert!(rows[0].starts_with("container.width,n_seeds,"));
    assert!(
        rows[1].starts_with("3,2,") && rows[2].starts_with("4,2,"),
        "{summary}"
    );
    assert!(!std::fs::read_dir(&out).unwrap().any(|e| e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .starts_with(".tmp")));
}
