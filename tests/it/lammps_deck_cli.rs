//! `janssen lammps deck` through the binary: the same command gives the same bytes, another seed
//! changes them, and bad input (a missing scene file, a missing diameter, a bad dump list) exits
//! with 2.

use std::process::{Command, Output};

fn janssen(args: &[&str], cwd: &std::path::Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_janssen"))
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap()
}

#[test]
fn same_command_same_deck_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = [
        "--quiet",
        "lammps",
        "deck",
        "--diameter",
        "6",
        "--height",
        "20",
        "--dump-heights",
        "5,10",
    ];
    let mut bytes = Vec::new();
    for (seed, out) in [("4", "a.in"), ("4", "b.in"), ("5", "c.in")] {
        let mut a = base.to_vec();
        a.extend(["--seed", seed, "--out", out]);
        assert!(janssen(&a, d).status.success());
        bytes.push(std::fs::read(d.join(out)).unwrap());
    }
    // The header quotes the command, whose --out differs; compare the rest.
    let body = |b: &[u8]| {
        String::from_utf8_lossy(b)
            .lines()
            .filter(|l| !l.starts_with("# made by:"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(body(&bytes[0]), body(&bytes[1]));
    assert_ne!(body(&bytes[0]), body(&bytes[2]));
    let text = String::from_utf8_lossy(&bytes[0]);
    assert!(text.contains("# made by: janssen --quiet lammps deck --diameter 6"));
    assert!(text.contains("zcylinder 3 contacts"));
    assert!(text.contains("random(0,1,4)"));
}

#[test]
fn bad_deck_input_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (args, needle) in [
        (
            vec!["lammps", "deck", "--scene", "missing-scene.toml"],
            "missing-scene.toml: cannot read scene",
        ),
        (vec!["lammps", "deck", "--height", "20"], "--diameter"),
        (
            vec![
                "lammps",
                "deck",
                "--diameter",
                "4",
                "--height",
                "20",
                "--dump-heights",
                "5,x",
            ],
            "--dump-heights",
        ),
    ] {
        let out = janssen(&args, d);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    assert!(!d.join("in.deposit").exists());
}
