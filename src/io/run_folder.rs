//! A run folder is a unit: files of two runs never mix. A folder that holds a run (its
//! `scene.toml`, `summary.json`, `checkpoint.bin`, ...) is refused unless the caller resumes it
//! or replaces it; a replacement is built beside the old folder and swapped into place, so the
//! old run's files do not survive next to the new run's, and a killed run's checkpoint is only
//! discarded when asked to. While a run is being written its folder is held ([`lock`]), so a
//! second process cannot write into it at the same time.

use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// Files whose presence means a folder holds a (finished, killed or failed) run.
pub const RUN_FILES: [&str; 6] = [
    "scene.toml",
    "summary.json",
    "checkpoint.bin",
    "final.csv",
    "deposit.csv",
    "metrics.json",
];

/// What a folder holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Holds {
    /// Nothing of a run (missing, empty, or other files only).
    Nothing,
    /// A killed deposition: a checkpoint to resume from.
    Checkpoint,
    /// A run that finished (`summary.json` says `complete`).
    Finished,
    /// Run files without a checkpoint or a finished summary (a failed or killed run).
    Partial,
}

/// The one key of `summary.json` (`dem::run_files::RunSummary`) that says what a folder
/// holds: whether the run finished. Absent in the oldest runs (not known to be complete); a
/// summary that cannot be read says nothing either, so the folder counts as unfinished.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Deserialize)]
struct Completion {
    #[serde(default)]
    complete: Option<bool>,
}

impl Completion {
    fn of(dir: &Path) -> Completion {
        std::fs::read_to_string(dir.join("summary.json"))
            .ok()
            .and_then(|s| serde_json::from_str(&s).ok())
            .unwrap_or_default()
    }
}

/// What `dir` holds.
pub fn holds(dir: &Path) -> Holds {
    if dir.join("checkpoint.bin").exists() {
        return Holds::Checkpoint;
    }
    if Completion::of(dir).complete == Some(true) {
        Holds::Finished
    } else if RUN_FILES.iter().any(|f| dir.join(f).exists()) {
        Holds::Partial
    } else {
        Holds::Nothing
    }
}

/// The refusal for writing a new run into `dir` (None when `dir` holds no run). `resume` says
/// whether the caller can resume (`--resume`), `command` names it in the message.
pub fn refusal(dir: &Path, command: &str, resume: bool) -> Option<Error> {
    let shown = dir.display();
    let (what, hint) = match holds(dir) {
        Holds::Nothing => return None,
        Holds::Checkpoint => (
            "a killed run (checkpoint.bin)",
            if resume {
                "--resume continues it; --force discards it and starts over; or choose another --out folder"
            } else {
                "--force discards it and starts over; or choose another --out folder"
            },
        ),
        Holds::Finished => (
            "a finished run",
            "--force replaces it; or choose another --out folder (--resume leaves a finished run as it is)",
        ),
        Holds::Partial => (
            "the files of an unfinished run (no checkpoint)",
            "--force replaces them; or choose another --out folder",
        ),
    };
    Some(Error::input(
        "--out",
        format!("{shown} already holds {what}; {command} will not mix a new run into it"),
        hint,
    ))
}

/// An exclusive hold on a run folder, kept for as long as the value lives: while one process
/// writes a run, a second one (another `janssen simulate --resume`, a second sweep over the
/// same `--out`) is refused instead of writing into the same folder. It is an advisory
/// `flock` on the folder itself (no file is added to the run), released when the process
/// ends, however it ends. Where the platform or the file system has no such lock, the hold is
/// empty and nothing is checked.
#[derive(Debug)]
pub struct RunLock {
    _file: Option<std::fs::File>,
}

/// Takes the hold on the existing folder `dir`, or says that another process holds it.
pub fn lock(dir: &Path) -> Result<RunLock> {
    let file = match std::fs::File::open(dir) {
        Ok(f) => f,
        // a folder cannot be opened as a file on every platform: no lock there
        Err(_) if !cfg!(unix) => return Ok(RunLock { _file: None }),
        Err(e) => return Err(Error::io(dir, e)),
    };
    match file.try_lock() {
        Ok(()) => Ok(RunLock { _file: Some(file) }),
        Err(std::fs::TryLockError::WouldBlock) => Err(Error::input(
            "--out",
            format!(
                "{} is in use: another janssen process is writing this run",
                dir.display()
            ),
            "wait for that process to finish (or stop it) and run again; two processes never write one run folder",
        )),
        Err(std::fs::TryLockError::Error(e)) if e.kind() == std::io::ErrorKind::Unsupported => {
            Ok(RunLock { _file: None })
        }
        Err(std::fs::TryLockError::Error(e)) => Err(Error::io(dir, e)),
    }
}

/// A fresh folder beside `dir` (same parent, so the final rename stays on one file system).
fn beside(dir: &Path, tag: &str) -> PathBuf {
    let leaf = dir
        .file_name()
        .map(|f| f.to_string_lossy().to_string())
        .unwrap_or_else(|| "run".into());
    let parent = dir.parent().unwrap_or(Path::new("."));
    parent.join(format!(".{leaf}.{tag}-{}", std::process::id()))
}

/// Replaces `dir` by a new folder whose first files `fill` writes: the new folder is made
/// beside `dir`, filled, and swapped into place (old renamed aside, new renamed in, old
/// removed), so that at no time are files of both runs in `dir`.
pub fn replace(dir: &Path, fill: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let new = beside(dir, "new");
    let _ = std::fs::remove_dir_all(&new);
    std::fs::create_dir_all(&new).map_err(|e| Error::io(&new, e))?;
    if let Err(e) = fill(&new) {
        let _ = std::fs::remove_dir_all(&new);
        return Err(e);
    }
    if dir.exists() {
        let old = beside(dir, "old");
        let _ = std::fs::remove_dir_all(&old);
        std::fs::rename(dir, &old).map_err(|e| Error::io(dir, e))?;
        if let Err(e) = std::fs::rename(&new, dir) {
            // put the old run back rather than leave nothing
            let _ = std::fs::rename(&old, dir);
            return Err(Error::io(dir, e));
        }
        std::fs::remove_dir_all(&old).map_err(|e| Error::io(&old, e))?;
    } else {
        std::fs::rename(&new, dir).map_err(|e| Error::io(dir, e))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_folder_with_run_files_is_refused_and_replace_leaves_only_the_new_files() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        assert!(refusal(&dir, "simulate", true).is_none());
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("notes.txt"), "mine").unwrap();
        assert!(refusal(&dir, "simulate", true).is_none());
        std::fs::write(dir.join("checkpoint.bin"), "x").unwrap();
        assert_eq!(holds(&dir), Holds::Checkpoint);
        let e = refusal(&dir, "simulate", true).unwrap();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains("--resume") && e.to_string().contains("--force"));
        std::fs::remove_file(dir.join("checkpoint.bin")).unwrap();
        std::fs::write(dir.join("summary.json"), r#"{"complete": true}"#).unwrap();
        std::fs::write(dir.join("final.csv"), "old").unwrap();
        assert_eq!(holds(&dir), Holds::Finished);
        replace(&dir, |d| {
            std::fs::write(d.join("scene.toml"), "new").map_err(|e| Error::io(d, e))
        })
        .unwrap();
        let mut names: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
            .collect();
        names.sort();
        assert_eq!(names, vec!["scene.toml"]);
        let left: Vec<_> = std::fs::read_dir(tmp.path()).unwrap().collect();
        assert_eq!(left.len(), 1, "no folder left beside the run");
    }
}
