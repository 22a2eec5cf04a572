//! Outputs named on the command line, checked before any work starts and written so that
//! nothing is lost.
//!
//! - `-` means standard output, for every file output;
//! - a path is checked at once ([`Output::file`]): a folder, a parent that cannot be created (a
//!   file in the way) or a place where nothing can be written is an input error (exit code 2)
//!   that names the flag, so a long fit or simulation never ends in a lost result;
//! - regular files are replaced atomically, FIFOs and devices are written in place
//!   ([`crate::io::atomic`]); no temporary file is left behind on any error;
//! - [`write_all`] writes several outputs, every one of them even when another fails, and the
//!   error names each output that failed.

use super::atomic::{classify, write_atomic, Existing};
use crate::error::{Error, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Where an output goes.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Target {
    Stdout,
    Path(PathBuf),
}

/// A checked file output: standard output (`-`) or a path that can be written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Output {
    flag: String,
    target: Target,
}

impl Output {
    /// Checks the output `path` given with `flag` (e.g. `--svg`) before any work: `-` is
    /// standard output; otherwise the path must not be a folder, its nearest existing ancestor
    /// must be a folder, and something must be writable there.
    pub fn file(flag: &str, path: &Path) -> Result<Output> {
        if path.as_os_str() == "-" {
            return Ok(Output::stdout(flag));
        }
        check_file_path(flag, path)?;
        Ok(Output {
            flag: flag.to_string(),
            target: Target::Path(path.to_path_buf()),
        })
    }

    /// [`Output::file`] for an optional flag.
    pub fn optional(flag: &str, path: Option<&PathBuf>) -> Result<Option<Output>> {
        path.map(|p| Output::file(flag, p)).transpose()
    }

    /// Standard output under `flag`.
    pub fn stdout(flag: &str) -> Output {
        Output {
            flag: flag.to_string(),
            target: Target::Stdout,
        }
    }

    /// True for `-`.
    pub fn is_stdout(&self) -> bool {
        self.target == Target::Stdout
    }

    /// The path, unless this is standard output.
    pub fn path(&self) -> Option<&Path> {
        match &self.target {
            Target::Stdout => None,
            Target::Path(p) => Some(p),
        }
    }

    /// The flag this output was given with.
    pub fn flag(&self) -> &str {
        &self.flag
    }

    /// The path as text, or `stdout`.
    pub fn describe(&self) -> String {
        match &self.target {
            Target::Stdout => "stdout".into(),
            Target::Path(p) => p.display().to_string(),
        }
    }

    /// Writes `bytes` (stdout: as they are; files: atomically or in place, see the module).
    /// Errors name the flag.
    pub fn write(&self, bytes: &[u8]) -> Result<()> {
        match &self.target {
            Target::Stdout => {
                let mut out = std::io::stdout().lock();
                out.write_all(bytes).and_then(|_| out.flush()).map_err(|e| {
                    Error::runtime(format!("{}: cannot write to stdout: {e}", self.flag))
                })
            }
            Target::Path(p) => write_atomic(p, bytes).map_err(|e| name_flag(&self.flag, e)),
        }
    }
}

/// Puts the flag in front of an error's location.
fn name_flag(flag: &str, e: Error) -> Error {
    match e {
        Error::Input {
            location,
            message,
            hint,
        } => Error::input(format!("{flag} {location}"), message, hint),
        Error::Io { path, source } => Error::Io {
            path: format!("{flag} {path}"),
            source,
        },
        Error::Runtime(m) => Error::runtime(format!("{flag}: {m}")),
    }
}

/// Checks a file output path (see [`Output::file`]); nothing is created.
pub fn check_file_path(flag: &str, path: &Path) -> Result<()> {
    let shown = path.display().to_string();
    if path.as_os_str().is_empty() {
        return Err(Error::input(
            flag,
            "empty file name",
            "give a file name, or - for standard output",
        ));
    }
    if shown.ends_with('/') {
        return Err(Error::input(
            flag,
            format!("'{shown}' ends with '/': that names a folder, not a file"),
            format!(
                "give a file name inside it, e.g. {shown}out.{}",
                ext_hint(flag)
            ),
        ));
    }
    match classify(path) {
        Existing::Folder => Err(Error::input(
            flag,
            format!("'{shown}' is a folder, not a file"),
            format!(
                "give a file name inside it, e.g. {}/out.{}",
                shown.trim_end_matches('/'),
                ext_hint(flag)
            ),
        )),
        Existing::Special => Ok(()),
        Existing::Regular | Existing::Missing => {
            let parent = match path.parent() {
                Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
                _ => PathBuf::from("."),
            };
            check_can_create_in(flag, &parent)
        }
    }
}

/// Checks an output folder (`simulate --out DIR`, `figures --out DIR`): it must be a folder
/// or creatable, and writable. Nothing is created.
pub fn check_dir_path(flag: &str, path: &Path) -> Result<()> {
    let shown = path.display().to_string();
    if path.as_os_str().is_empty() || path.as_os_str() == "-" {
        return Err(Error::input(
            flag,
            format!("'{shown}' is not a folder name"),
            "give a folder, e.g. --out out/run1",
        ));
    }
    match classify(path) {
        Existing::Folder => probe(flag, path),
        Existing::Regular | Existing::Special => Err(Error::input(
            flag,
            format!("'{shown}' is a file, not a folder"),
            "give a folder name (it is created if missing)",
        )),
        Existing::Missing => check_can_create_in(flag, path),
    }
}

/// The nearest existing ancestor of `dir` (or `dir` itself) must be a folder we can write in.
fn check_can_create_in(flag: &str, dir: &Path) -> Result<()> {
    let mut cur = dir.to_path_buf();
    loop {
        match classify(&cur) {
            Existing::Folder => return probe(flag, &cur),
            Existing::Regular | Existing::Special => {
                return Err(Error::input(
                    flag,
                    format!(
                        "cannot create folder '{}': '{}' is a file",
                        dir.display(),
                        cur.display()
                    ),
                    "choose a path whose folders are folders",
                ))
            }
            Existing::Missing => {}
        }
        match cur.parent() {
            Some(p) if !p.as_os_str().is_empty() => cur = p.to_path_buf(),
            _ => return probe(flag, Path::new(".")),
        }
    }
}

/// Creates and removes a probe file in `dir`: the only reliable test that a file can be made
/// there (permissions, read-only mounts, /proc).
fn probe(flag: &str, dir: &Path) -> Result<()> {
    use std::sync::atomic::{AtomicU64, Ordering};
    static N: AtomicU64 = AtomicU64::new(0);
    let p = dir.join(format!(
        ".janssen-probe-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ));
    match std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&p)
    {
        Ok(f) => {
            drop(f);
            let _ = std::fs::remove_file(&p);
            Ok(())
        }
        Err(e) => Err(Error::input(
            flag,
            format!("cannot write in folder '{}': {e}", dir.display()),
            "choose a folder you can write to",
        )),
    }
}

fn ext_hint(flag: &str) -> &'static str {
    match flag {
        "--svg" | "--fw-out" => "svg",
        "--json" => "json",
        _ => "csv",
    }
}

/// Checks that no two outputs name the same file and that at most one is standard output.
pub fn check_distinct(outputs: &[&Output]) -> Result<()> {
    for (i, a) in outputs.iter().enumerate() {
        for b in &outputs[..i] {
            if a.target == b.target {
                return Err(Error::input(
                    format!("{} and {}", b.flag, a.flag),
                    format!("both write to {}", a.describe()),
                    "give each output its own file (at most one may be -)",
                ));
            }
        }
    }
    Ok(())
}

/// Writes every output whose content could be made, even when others fail. Returns the
/// paths written (`stdout` for `-`); when any failed, the error lists each
/// failed output with its reason (exit code 2 if every failure is an input error, else 1).
pub fn write_all(items: Vec<(&Output, Result<Vec<u8>>)>) -> Result<Vec<String>> {
    let mut written = Vec::new();
    let mut failed: Vec<(String, Error)> = Vec::new();
    for (out, content) in items {
        match content.and_then(|bytes| out.write(&bytes)) {
            Ok(()) => written.push(out.describe()),
            Err(e) => failed.push((out.flag.clone(), e)),
        }
    }
    if failed.is_empty() {
        return Ok(written);
    }
    let all_input = failed.iter().all(|(_, e)| e.exit_code() == 2);
    let lines: Vec<String> = failed
        .iter()
        .map(|(flag, e)| {
            let text = e.to_string().replace("\n  hint:", ";");
            if text.starts_with(flag.as_str()) {
                text
            } else {
                format!("{flag}: {text}")
            }
        })
        .collect();
    let ok = if written.is_empty() {
        "nothing was written".to_string()
    } else {
        format!("written: {}", written.join(", "))
    };
    let msg = format!(
        "{} of {} outputs failed ({ok}):\n  {}",
        failed.len(),
        failed.len() + written.len(),
        lines.join("\n  ")
    );
    Err(if all_input {
        Error::input("outputs", msg, "")
    } else {
        Error::runtime(msg)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checks_refuse_folders_files_in_the_way_and_unwritable_places() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let e = Output::file("--svg", d).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().starts_with("--svg: "), "{e}");
        assert!(e.to_string().contains("is a folder"), "{e}");
        std::fs::write(d.join("f"), b"x").unwrap();
        let e = Output::file("--out", &d.join("f/g/h.csv")).unwrap_err();
        assert!(e.to_string().contains("is a file"), "{e}");
        assert!(Output::file("--out", &d.join("new/deeper/h.csv")).is_ok());
        // Nothing was created by the checks.
        let names: Vec<_> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
        if Path::new("/proc/self").exists() {
            let e = Output::file("--curve", Path::new("/proc/janssen-test.csv")).unwrap_err();
            assert!(e.to_string().contains("cannot write"), "{e}");
        }
        assert!(Output::file("--svg", Path::new("-")).unwrap().is_stdout());
        assert!(check_dir_path("--out", &d.join("f")).is_err());
        assert!(check_dir_path("--out", &d.join("newdir")).is_ok());
    }

    #[test]
    fn one_failed_output_does_not_stop_the_others() {
        let dir = tempfile::tempdir().unwrap();
        let a = Output::file("--out", &dir.path().join("a.json")).unwrap();
        let b = Output::file("--svg", &dir.path().join("b.svg")).unwrap();
        let e = write_all(vec![
            (&a, Ok(b"{}".to_vec())),
            (&b, Err(Error::runtime("drawing failed: boom"))),
        ])
        .unwrap_err();
        let s = e.to_string();
        assert!(s.contains("1 of 2 outputs failed"), "{s}");
        assert!(s.contains("--svg: drawing failed: boom"), "{s}");
        assert!(s.contains("written: ") && s.contains("a.json"), "{s}");
        assert_eq!(std::fs::read(dir.path().join("a.json")).unwrap(), b"{}");
        assert!(!dir.path().join("b.svg").exists());
        assert!(check_distinct(&[&a, &b]).is_ok());
        assert!(check_distinct(&[&a, &a.clone()]).is_err());
    }
}
