//! `janssen simulate --resume` on a finished deposition changes nothing (every file keeps its
//! bytes and the command says the run is already complete), and `--resume` into a folder made
//! from a different scene is an input error (exit 2) that names the differing key.

use crate::common::janssen;
use std::collections::BTreeMap;

fn files(dir: &std::path::Path) -> BTreeMap<String, (Vec<u8>, std::time::SystemTime)> {
    std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| {
            let m = e.metadata().unwrap();
            (
                e.file_name().to_string_lossy().to_string(),
                (std::fs::read(e.path()).unwrap(), m.modified().unwrap()),
            )
        })
        .collect()
}

#[test]
fn resume_of_a_finished_run_leaves_every_file_as_it_was() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let o = out.to_str().unwrap();
    let base = [
        "simulate",
        "models/scenes/deposit-small.toml",
        "--out",
        o,
        "--threads",
        "1",
        "--set",
        "protocol.n_insert=4",
        "--set",
        "protocol.max_steps=20000",
    ];
    let r = janssen(&base);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let before = files(&out);
    assert!(before.contains_key("deposit.csv") && before.contains_key("summary.json"));
    let mut again = base.to_vec();
    again.push("--resume");
    let r = janssen(&again);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let said = String::from_utf8_lossy(&r.stdout).to_string();
    assert!(said.contains("already complete"), "{said}");
    assert_eq!(
        files(&out),
        before,
        "a resumed finished run must not touch any file"
    );

    // a different scene in the same folder: exit 2, naming the key that differs
    let mut other = again.clone();
    other.extend(["--set", "material.mu=0.5"]);
    let r = janssen(&other);
    assert_eq!(r.status.code(), Some(2));
    let err = String::from_utf8_lossy(&r.stderr).to_string();
    assert!(err.contains("material.mu"), "{err}");
    assert_eq!(files(&out), before);
}
