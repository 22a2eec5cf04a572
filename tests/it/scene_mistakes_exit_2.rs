//! Mistakes in a scene a user wrote exit with code 2 and say what and where, before any step:
//! a scene with no grains and a protocol that adds none; two initial grains overlapping by
//! half a diameter (named, with their positions, instead of a later "runaway kinetic energy");
//! an output folder below a regular file (the flag is named). A relative `particles_csv` is
//! read next to the scene file, wherever the command runs from. A `[protocol]` key of another
//! kind is refused with the keys the kind takes.

use crate::common::janssen;

fn fails(args: &[&str], must: &[&str]) {
    let r = janssen(args);
    let err = String::from_utf8_lossy(&r.stderr).to_string();
    assert_eq!(r.status.code(), Some(2), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for m in must {
        assert!(err.contains(m), "{args:?}: '{m}' not in: {err}");
    }
}

const HEAD: &str = "name = \"mine\"\n[container]\nside_walls = false\nbottom = false\n[effects]\ngravity = false\n";

#[test]
fn empty_and_overlapping_scenes_and_a_bad_out_are_refused_before_any_step() {
    let dir = tempfile::tempdir().unwrap();
    let empty = dir.path().join("empty.toml");
    std::fs::write(
        &empty,
        format!("{HEAD}[protocol]\nkind = \"run\"\nsteps = 10\n"),
    )
    .unwrap();
    let out = dir.path().join("o");
    let o = out.to_str().unwrap();
    fails(
        &["simulate", empty.to_str().unwrap(), "--out", o],
        &["no grains", "protocol 'run' adds none", "[[particles]]"],
    );
    assert!(!out.join("summary.json").exists());

    let overlap = dir.path().join("overlap.toml");
    std::fs::write(
        &overlap,
        format!(
            "{HEAD}[[particles]]\nx = 0.0\ny = 5.0\n[[particles]]\nx = 2.0\ny = 5.0\n[[particles]]\nx = 2.5\ny = 5.0\n[protocol]\nkind = \"run\"\nsteps = 10\n"
        ),
    )
    .unwrap();
    fails(
        &["simulate", overlap.to_str().unwrap(), "--out", o],
        &[
            "grains 1 at (2.0000, 5.0000) and 2 at (2.5000, 5.0000)",
            "50 %",
            "move them apart",
        ],
    );

    let file = dir.path().join("a-file");
    std::fs::write(&file, "x").unwrap();
    let below = file.join("run");
    fails(
        &[
            "simulate",
            "models/scenes/collision.toml",
            "--out",
            below.to_str().unwrap(),
        ],
        &["--out", "is a file"],
    );
}

#[test]
fn particles_csv_is_read_next_to_the_scene_file() {
    let dir = tempfile::tempdir().unwrap();
    let rows: Vec<String> = std::fs::read_to_string("models/scenes/column500.csv")
        .unwrap()
        .lines()
        .take(4)
        .map(String::from)
        .collect();
    std::fs::write(dir.path().join("p.csv"), rows.join("\n") + "\n").unwrap();
    let scene = dir.path().join("three.toml");
    std::fs::write(
        &scene,
        "name = \"three\"\ndimension = 3\nparticles_csv = \"p.csv\"\n[container]\nkind = \"cylinder\"\ndiameter = 6.0\n[protocol]\nkind = \"run\"\nsteps = 10\n",
    )
    .unwrap();
    let out = dir.path().join("o");
    let r = janssen(&[
        "simulate",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["grains"], 3);
}

/// `[protocol]` is one variant per kind: a `run` scene cannot carry a deposition key, and the
/// error names the keys the kind takes (file and `--set` alike).
#[test]
fn a_protocol_key_of_another_kind_is_refused_with_the_allowed_keys() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("run.toml");
    std::fs::write(
        &scene,
        format!("{HEAD}[protocol]\nkind = \"run\"\nsteps = 10\ntarget_height = 3.0\n"),
    )
    .unwrap();
    let out = dir.path().join("o");
    fails(
        &[
            "simulate",
            scene.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        &[
            "run.toml",
            "protocol.target_height is not a key of kind = \"run\"",
            "allowed keys: kind, steps",
        ],
    );
    fails(
        &[
            "simulate",
            "models/scenes/pile.toml",
            "--set",
            "protocol.n_insert=3",
            "--out",
            out.to_str().unwrap(),
        ],
        &[
            "--set protocol.n_insert",
            "kind = \"relax\"",
            "allowed keys: kind, ke_per_disk",
        ],
    );
    assert!(!out.exists());
}
