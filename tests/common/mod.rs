//! Helpers shared by the integration tests: run the binary, read CSVs.
#![allow(dead_code)]

use std::process::{Command, Output};

/// Runs `janssen ARGS` from the repository root.
pub fn janssen(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_janssen"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run janssen")
}

/// Reads a numeric CSV (header + rows); "none" cells become NaN.
pub fn read_csv(path: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).expect("csv");
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<String> = lines
        .next()
        .expect("header")
        .split(',')
        .map(|s| s.to_string())
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|c| c.trim().parse::<f64>().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    (header, rows)
}
