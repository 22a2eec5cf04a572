//! Every kind of bad readings file in tests/data/bad/ makes `janssen fit` exit with code 2
//! and a message naming file:line (and the column where there is one) and saying what is wrong;
//! none panics. Suspicious but readable files in tests/data/warn/ fit, with a warning naming
//! the line.

use std::path::Path;
use std::process::Command;

/// (file, line the message must name, text the message must contain)
const CASES: [(&str, usize, &str); 36] = [
    ("empty.csv", 1, "empty file"),
    ("comments_only.csv", 2, "empty file"),
    ("header_only.csv", 1, "no readings"),
    ("non_number.csv", 3, "column 'height_sigma'"),
    ("nan.csv", 3, "column 'apparent_mass_M'"),
    ("infinite.csv", 3, "column 'apparent_mass_M'"),
    ("negative_mass.csv", 4, "column 'apparent_mass_M'"),
    ("zero_added_mass.csv", 2, "column 'added_mass_M'"),
    ("missing_column.csv", 1, "missing column 'apparent_mass_M'"),
    (
        "duplicated_header.csv",
        1,
        "duplicated header 'height_sigma'",
    ),
    ("mixed_units.csv", 1, "mixed units"),
    ("unitless_header.csv", 1, "column 'height' has no unit"),
    ("wrong_field_count.csv", 3, "expected 5 fields"),
    ("empty_cell.csv", 3, "column 'added_mass_M'"),
    ("unknown_geometry.csv", 3, "column 'geometry'"),
    ("zero_height.csv", 2, "column 'height_sigma'"),
    ("zero_std.csv", 3, "column 'apparent_mass_std_M'"),
    (
        "series_changes_diameter.csv",
        3,
        "series 'A' changes column",
    ),
    ("lab_units_without_grain.csv", 1, "--grain-diameter-mm"),
    ("no_diameter.csv", 1, "--diameter"),
    ("bad_comment_diameter.csv", 2, "diameter_sigma='wide'"),
    ("negative_diameter.csv", 2, "column 'diameter_sigma'"),
    ("empty_header_name.csv", 1, "empty header name"),
    (
        "rows_use_another_delimiter.csv",
        2,
        "this line looks separated by ',' (comma) but the header by ';'",
    ),
    ("unknown_header.csv", 1, "columns seen: 'D', 'h', 'm', 'ma'"),
    ("space_separated.csv", 1, "looks separated by space"),
    ("decimal_comma.csv", 2, "decimal comma? write 8.5"),
    ("unit_in_cell.csv", 3, "the unit belongs in the column name"),
    ("not_utf8.csv", 3, "not UTF-8"),
    ("unclosed_quote.csv", 3, "never closed"),
    (
        "duplicated_after_normalising.csv",
        1,
        "duplicated header 'Diameter (mm)'",
    ),
    (
        "negative_height.csv",
        2,
        "column 'height_sigma': value -1 is negative",
    ),
    ("only_series_column.csv", 1, "accepted layouts:"),
    ("kilogram_header.csv", 1, "unit 'kg' is not supported"),
    ("centimetre_header.csv", 1, "unit 'cm' is not supported"),
    (
        "sep_line_disagrees.csv",
        2,
        "looks separated by ',' (comma), not by ';'",
    ),
];

#[test]
fn every_bad_file_exits_2_naming_the_line() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/bad");
    let files = std::fs::read_dir(&dir).unwrap().count();
    assert_eq!(
        files,
        CASES.len(),
        "every file in tests/data/bad has a case"
    );
    assert!(CASES.len() >= 25);
    for (file, line, text) in CASES {
        let path = dir.join(file);
        let out = Command::new(env!("CARGO_BIN_EXE_janssen"))
            .args(["fit", "--law", "janssen", "--starts", "0"])
            .arg(&path)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{file}: {err}");
        assert!(!err.contains("panicked"), "{file}: {err}");
        let loc = format!("{}:{line}", path.display());
        assert!(err.contains(&loc), "{file}: expected '{loc}' in: {err}");
        assert!(err.contains(text), "{file}: expected '{text}' in: {err}");
    }
}

#[test]
fn suspicious_files_fit_with_a_warning_naming_the_line() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/warn");
    const WARN: [(&str, &str); 4] = [
        ("duplicate_rows.csv", ":4: same values as line 3"),
        (
            "diameter_above_1m.csv",
            ":3: diameter 1.000e9 mm is above 1 m",
        ),
        (
            "reading_above_10x.csv",
            ":4: apparent mass 1.000e12 g is more than ten times",
        ),
        ("kilograms_for_grams.csv", "packing fraction"),
    ];
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), WARN.len());
    for (file, text) in WARN {
        let path = dir.join(file);
        let out = Command::new(env!("CARGO_BIN_EXE_janssen"))
            .args(["fit", "--law", "janssen", "--starts", "0"])
            .args(["--grain-diameter-mm", "5.94", "--grain-mass-mg", "112.6"])
            .arg(&path)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{file}: {err}");
        let want = format!("warning: {}{text}", path.display());
        assert!(
            err.contains(&want) || (text == "packing fraction" && err.contains(text)),
            "{file}: expected '{want}' in: {err}"
        );
    }
}

#[test]
fn bad_flags_exit_2() {
    let good = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/synthetic-reverse.csv");
    for args in [
        vec!["--law", "parabola"],
        vec!["--loss", "l3"],
        vec!["--free", "zeta"],
        vec!["--fix", "xi=-1"],
        vec!["--per-series", "kk"],
        vec!["--weights", "sqrt"],
        vec!["--predict-diameter", "4:50:5"],
        vec!["--predict-diameter-mm", "49"],
        vec!["--diameter-mm", "49"],
        vec!["--grain-diameter-mm", "5.94"],
        vec!["--bin", "0"],
        vec!["--thin", "0"],
        vec!["--bin", "10", "--thin", "10"],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_janssen"))
            .arg("fit")
            .arg(&good)
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn bad_synth_flags_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let out_csv = dir.path().join("s.csv");
    let out_csv = out_csv.to_str().unwrap();
    let model = concat!(env!("CARGO_MANIFEST_DIR"), "/models/paper-experiment.toml");
    for args in [
        vec!["--noise", "-0.1", "--diameters", "8"],
        vec!["--diameters", "8,x"],
        vec!["--diameters", "8", "--heights", "5:1:step=1"],
        vec!["--diameters", "8", "--realizations", "0"],
        vec!["--diameters", "8", "--law", "linear"],
        vec!["--diameters", "8", "--set", "xi=-2"],
    ] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_janssen"))
            .args(["synth", "--model", model, "--out", out_csv])
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(!Path::new(out_csv).exists(), "{args:?} wrote a file");
    }
}
