//! Every test that runs `lmp` goes through `common::lmp_or_skip` (skip with a printed reason on
//! a machine without LAMMPS, fail under CI=true): a test file that runs `lmp` without calling
//! the gate, or that decides on `lmp`'s presence by itself, would pass silently in CI.

use std::path::Path;

/// What running `lmp` looks like in a test: the library's runners, the `common3d` comparison
/// helpers, or the executable spawned by name.
const RUNS_LMP: [&str; 6] = [
    "run_lmp(",
    "run_lmp_deck(",
    "compare_with_lmp(",
    "lmp_only(",
    "lmp_rows(",
    "Command::new(\"lmp\")",
];

fn test_files() -> Vec<std::path::PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests");
    let mut out = Vec::new();
    let mut stack = vec![root];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

#[test]
fn every_lmp_test_calls_the_gate() {
    let files = test_files();
    assert!(files.len() > 50, "found only {} test files", files.len());
    let mut bad = Vec::new();
    for p in &files {
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        if matches!(
            name.as_str(),
            "common.rs" | "common3d.rs" | "lmp_tests_use_the_one_gate.rs"
        ) {
            continue;
        }
        let text = std::fs::read_to_string(p).unwrap();
        if RUNS_LMP.iter().any(|k| text.contains(k)) && !text.contains("lmp_or_skip(") {
            bad.push(format!(
                "{}: runs lmp without common::lmp_or_skip",
                p.display()
            ));
        }
        if text.contains("lmp_available(") || text.contains("env::var(\"CI\")") {
            bad.push(format!(
                "{}: decides on lmp or CI itself; use common::lmp_or_skip",
                p.display()
            ));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}
