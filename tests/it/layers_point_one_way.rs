//! The folders of `src/` are layers that use only the layers below them:
//! io / units / error / ranges → continuum → dem → lammps → fit → analysis → plot → figures →
//! cli (the binary). This test reads every source file's `crate::…` paths (`janssen::…` in the
//! binary's `cli/`), `use` lines and inline paths alike, with comments and `#[cfg(test)]`
//! modules left out, and fails on
//! - an import of a later layer (naming the file, the path and both layers), and
//! - two files that import each other (naming both), a module's `mod.rs` and its own children
//!   excepted (the facade re-exports them, they use its shared items).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The layers, bottom first; folders in the same entry may use each other.
const LAYERS: [&[&str]; 9] = [
    &["io", "units", "error", "ranges", "stats"],
    &["continuum"],
    &["dem"],
    &["lammps"],
    &["fit"],
    &["analysis"],
    &["plot"],
    &["figures"],
    &["cli"],
];

fn layer_of(folder: &str) -> Option<usize> {
    LAYERS.iter().position(|l| l.contains(&folder))
}

fn rs_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rs_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The module path of a file under `src/` (`src/fit/solvers/mod.rs` → [fit, solvers]).
fn module_path(rel: &str) -> Vec<String> {
    let mut m: Vec<String> = rel
        .trim_start_matches("src/")
        .trim_end_matches(".rs")
        .split('/')
        .map(String::from)
        .collect();
    if m.last().is_some_and(|s| s == "mod") {
        m.pop();
    }
    m
}

/// The code of a file without comments and without its `#[cfg(test)]` modules.
fn code(text: &str) -> String {
    let text = text.split("#[cfg(test)]").next().unwrap();
    text.lines()
        .map(|l| match l.find("//") {
            Some(i) => &l[..i],
            None => l,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Every path that follows `root::` in `code`, braces of `use` trees expanded
/// (`crate::fit::{ensemble::{self, Bins}, loss}` → fit::ensemble, fit::ensemble::Bins, fit::loss).
fn paths_after(code: &str, root: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let key = format!("{root}::");
    let mut from = 0;
    while let Some(i) = code[from..].find(&key) {
        let start = from + i;
        from = start + key.len();
        let before = code[..start].chars().next_back();
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        tree(&code[from..], Vec::new(), &mut out);
    }
    out
}

/// Parses one use tree at the start of `s` under `prefix`; returns the bytes consumed.
fn tree(s: &str, prefix: Vec<String>, out: &mut Vec<Vec<String>>) -> usize {
    let mut path = prefix;
    let mut i = 0;
    let b = s.as_bytes();
    loop {
        while i < b.len() && b[i].is_ascii_whitespace() {
            i += 1;
        }
        if i < b.len() && b[i] == b'{' {
            i += 1;
            loop {
                while i < b.len() && (b[i].is_ascii_whitespace() || b[i] == b',') {
                    i += 1;
                }
                if i >= b.len() || b[i] == b'}' {
                    return i + 1;
                }
                i += tree(&s[i..], path.clone(), out);
            }
        }
        let start = i;
        while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
            i += 1;
        }
        if i > start {
            let seg = &s[start..i];
            if seg != "self" {
                path.push(seg.to_string());
            }
        }
        if s[i..].starts_with("::") {
            i += 2;
            continue;
        }
        if !path.is_empty() {
            out.push(path);
        }
        return i;
    }
}

/// The file a module path points into: the longest prefix that is a file under `src/`.
fn resolve(src: &Path, path: &[String]) -> Option<String> {
    for k in (1..=path.len()).rev() {
        let base = path[..k].join("/");
        for cand in [format!("{base}.rs"), format!("{base}/mod.rs")] {
            if src.join(&cand).is_file() {
                return Some(format!("src/{cand}"));
            }
        }
    }
    None
}

/// Whether `a` is a `mod.rs` whose folder holds `b` (a module and its own children).
fn parent_of(a: &str, b: &str) -> bool {
    a.strip_suffix("mod.rs")
        .is_some_and(|dir| b.starts_with(dir) && b != a)
}

#[test]
fn layers_point_one_way_and_no_two_files_import_each_other() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let src = root.join("src");
    let mut files = Vec::new();
    rs_files(&src, &mut files);
    files.sort();
    assert!(files.len() > 100, "found only {} source files", files.len());
    let order = LAYERS.map(|l| l.join("/")).join(" → ");
    let mut upward = BTreeMap::new();
    let mut edges: BTreeSet<(String, String)> = BTreeSet::new();
    for f in &files {
        let rel = f
            .strip_prefix(root)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        if rel == "src/lib.rs" || rel == "src/main.rs" {
            continue;
        }
        let module = module_path(&rel);
        let layer = layer_of(&module[0])
            .unwrap_or_else(|| panic!("{rel}: folder `{}` is in no layer ({order})", module[0]));
        let text = code(&std::fs::read_to_string(f).unwrap());
        let root_name = if module[0] == "cli" {
            "janssen"
        } else {
            "crate"
        };
        let mut targets: Vec<Vec<String>> = paths_after(&text, root_name);
        if module[0] == "cli" {
            // the binary's own modules are `crate::cli::…`
            targets.extend(paths_after(&text, "crate"));
        }
        let parent = &module[..module.len() - 1];
        for p in paths_after(&text, "super") {
            targets.push(parent.iter().cloned().chain(p).collect());
        }
        for t in &targets {
            if let Some(tl) = layer_of(&t[0]) {
                if tl > layer {
                    upward
                        .entry((rel.clone(), t[0].clone()))
                        .or_insert_with(|| t.join("::"));
                }
            }
            if let Some(to) = resolve(&src, t) {
                if to != rel {
                    edges.insert((rel.clone(), to));
                }
            }
        }
    }
    let mut problems = Vec::new();
    for ((file, to), path) in &upward {
        let from = file.split('/').nth(1).unwrap().trim_end_matches(".rs");
        problems.push(format!(
            "{file} imports {path}: `{to}` is above `{from}` in the layer order ({order})"
        ));
    }
    let mut pairs = BTreeSet::new();
    for (a, b) in &edges {
        if a < b && edges.contains(&(b.clone(), a.clone())) && !parent_of(a, b) && !parent_of(b, a)
        {
            pairs.insert((a.clone(), b.clone()));
        }
    }
    for (a, b) in &pairs {
        problems.push(format!("{a} and {b} import each other"));
    }
    assert!(problems.is_empty(), "\n{}", problems.join("\n"));
}

#[test]
fn the_cli_is_the_binary_and_its_files_stay_small() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let lib = code(&std::fs::read_to_string(src.join("lib.rs")).unwrap());
    assert!(
        !lib.contains("mod cli"),
        "src/lib.rs declares the cli module: the command line belongs to the binary (src/main.rs)"
    );
    // A command file parses, calls one library function and prints; past ~250 lines it holds
    // something that belongs in the library.
    let mut files = Vec::new();
    rs_files(&src.join("cli"), &mut files);
    let long: Vec<String> = files
        .iter()
        .filter_map(|f| {
            let n = std::fs::read_to_string(f).unwrap().lines().count();
            (n > 260).then(|| format!("{} has {n} lines", f.display()))
        })
        .collect();
    assert!(
        long.is_empty(),
        "src/cli files over 260 lines:\n{}",
        long.join("\n")
    );
}
