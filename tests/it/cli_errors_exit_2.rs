//! Bad input to the continuum commands exits with code 2 and a message that names the field and
//! the allowed values; nothing panics.

use crate::common::janssen;

fn fails_with(args: &[&str], must_contain: &[&str]) {
    let o = janssen(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "args {args:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for m in must_contain {
        assert!(err.contains(m), "args {args:?}: '{m}' not in: {err}");
    }
}

const M: &str = "models/paper-simulation.toml";

#[test]
fn bad_inputs_exit_2_naming_the_field() {
    fails_with(
        &[
            "predict",
            "--model",
            M,
            "--diameter",
            "8",
            "--set",
            "kappa=1",
        ],
        &["kappa", "allowed names", "xi"],
    );
    fails_with(
        &[
            "predict",
            "--model",
            M,
            "--diameter",
            "8",
            "--set",
            "h_a=20",
        ],
        &["h_a", "h_star"],
    );
    fails_with(
        &["predict", "--model", M, "--diameter", "8", "--set", "xi=0"],
        &["xi", "xi > 0"],
    );
    fails_with(
        &["predict", "--model", M, "--diameter", "8", "--set", "xi=-1"],
        &["xi"],
    );
    fails_with(
        &["predict", "--model", M, "--diameter", "0"],
        &["--diameter", "> 0"],
    );
    fails_with(
        &["predict", "--model", M, "--diameter", "-3"],
        &["--diameter"],
    );
    fails_with(
        &[
            "predict",
            "--model",
            M,
            "--diameter",
            "8",
            "--heights",
            "10:1:step=1",
        ],
        &["--heights", "STOP must be >= START"],
    );
    fails_with(
        &[
            "predict",
            "--model",
            M,
            "--diameter",
            "8",
            "--heights",
            "0:10:step=1",
        ],
        &["--heights", "height 0 must be > 0"],
    );
    fails_with(
        &[
            "predict",
            "--model",
            M,
            "--diameter",
            "8",
            "--heights",
            "a:b",
        ],
        &["--heights"],
    );
    fails_with(
        &["predict", "--model", "models/nope.toml", "--diameter", "8"],
        &["nope.toml", "cannot read"],
    );
    fails_with(
        &[
            "predict",
            "--model",
            M,
            "--diameter",
            "8",
            "--solver",
            "euler",
        ],
        &["--solver", "exact, dopri5, dop853, rk4"],
    );
    fails_with(
        &[
            "predict",
            "--model",
            M,
            "--diameter",
            "8",
            "--geometry",
            "tube",
        ],
        &["--geometry", "cylinder, slot, square"],
    );
    fails_with(
        &["predict", "--model", M, "--diameter", "8", "--rtol", "0"],
        &["--rtol"],
    );
    fails_with(
        &["predict", "--model", M, "--diameter", "8", "--set", "k=x"],
        &["--set", "not a number"],
    );
    fails_with(
        &["scaling", "--model", M, "--diameters", "8,-1"],
        &["--diameters", "> 0"],
    );
    fails_with(
        &["scaling", "--model", M, "--diameters", "1:10:n=1"],
        &["--diameters", "N >= 2"],
    );
    // A bare third number is refused: the message shows both readings (issue 11: one
    // self-describing range syntax).
    fails_with(
        &["scaling", "--model", M, "--diameters", "1:10:1"],
        &["--diameters", "1:10:step=1", "1:10:n=1"],
    );
    fails_with(
        &[
            "predict",
            "--model",
            M,
            "--diameter",
            "8",
            "--diameter-mm",
            "49",
        ],
        &["--diameter"],
    );
    fails_with(
        &["predict", "--model", M, "--diameter-mm", "49"],
        &["--diameter-mm", "grain"],
    );
}

#[test]
fn bad_model_files_name_the_line_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let good = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/models/paper-simulation.toml"
    ))
    .unwrap();
    let cases = [
        (
            good.replace("\nk = 0.14", "\nk = 0.14\nkappa = 2"),
            vec!["kappa", "unknown field"],
        ),
        (
            good.replace("\nxi = 5.6", "\nxi = \"five\""),
            vec!["xi", ":"],
        ),
        (good.replace("\nk = 0.14", "\n#"), vec!["missing `k`"]),
        (
            good.replace("\nh_a = 5.6", "\nh_a = 11.0"),
            vec!["h_a", "h_star"],
        ),
        (
            good.replace("\nphi = 0.6", "\nphi = 1.5"),
            vec!["phi", "0 < phi < 1"],
        ),
        (
            good.replace("\nf_c = -0.36", "\nf_c = 0.36"),
            vec!["f_c", "f_c <= 0"],
        ),
    ];
    for (i, (text, want)) in cases.iter().enumerate() {
        let p = dir.path().join(format!("m{i}.toml"));
        std::fs::write(&p, text).unwrap();
        let mut must: Vec<&str> = want.clone();
        let name = format!("m{i}.toml");
        must.push(&name);
        fails_with(
            &["predict", "--model", p.to_str().unwrap(), "--diameter", "8"],
            &must,
        );
    }
    // The unknown-key error carries the line number.
    let p = dir.path().join("m0.toml");
    let o = janssen(&["predict", "--model", p.to_str().unwrap(), "--diameter", "8"]);
    let err = String::from_utf8_lossy(&o.stderr);
    let line = good
        .lines()
        .position(|l| l.starts_with("k = 0.14"))
        .unwrap()
        + 2;
    assert!(err.contains(&format!("m0.toml:{line}:")), "{err}");
}
