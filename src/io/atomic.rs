//! File output that never leaves a half-written file and never replaces what it must not.
//!
//! A regular file (or a name that does not exist yet) is written to a temporary file in the
//! same folder, synced, then renamed over the target, so a reader never sees a half-written file
//! and a killed run never leaves one; the temporary file is removed on every error. A FIFO, a
//! device (`/dev/null`, a terminal) or any other special file is opened and written in place:
//! renaming over it would replace it by a regular file. A symbolic link is followed, so the
//! file it points to is replaced and the link stays.

use crate::error::{Error, Result};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Writes `bytes` to `path`: atomically (temp file + fsync + rename) for regular files and new
/// names, in place for FIFOs, devices and other special files. Creates missing parent folders.
pub fn write_atomic(path: impl AsRef<Path>, bytes: &[u8]) -> Result<()> {
    let mut w = AtomicWriter::create(path)?;
    if let Err(e) = w.write_all(bytes) {
        let at = w.working_path().to_path_buf();
        return Err(Error::io(at, e));
    }
    w.commit()
}

/// What an existing path is, for deciding how to write it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Existing {
    /// Nothing there (yet).
    Missing,
    /// A regular file: replaced atomically.
    Regular,
    /// A folder: cannot be written as a file.
    Folder,
    /// A FIFO, device, socket or other special file: opened and written in place.
    Special,
}

/// Classifies `path`, following symbolic links (a dangling link counts as missing).
pub fn classify(path: &Path) -> Existing {
    match std::fs::metadata(path) {
        Err(_) => Existing::Missing,
        Ok(m) if m.is_dir() => Existing::Folder,
        Ok(m) if m.is_file() => Existing::Regular,
        Ok(_) => Existing::Special,
    }
}

/// The real target of `path`: a symbolic link is resolved, so that the rename replaces the
/// file it points to rather than the link.
fn resolve(path: &Path) -> PathBuf {
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => {
            std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf())
        }
        _ => path.to_path_buf(),
    }
}

enum Mode {
    /// Temp file next to the target, renamed over it on commit.
    Replace { target: PathBuf, tmp: PathBuf },
    /// A special file written in place.
    InPlace { target: PathBuf },
}

/// A buffered writer whose content appears at `path` only when [`AtomicWriter::commit`] is called
/// (for special files: written as it goes, flushed on commit). Dropping it without committing
/// removes the temporary file.
pub struct AtomicWriter {
    mode: Mode,
    inner: Option<BufWriter<File>>,
}

impl AtomicWriter {
    /// Opens a temporary file next to `path` (or, for a special file, the file itself).
    pub fn create(path: impl AsRef<Path>) -> Result<Self> {
        let target = resolve(path.as_ref());
        match classify(&target) {
            Existing::Folder => {
                return Err(Error::input(
                    target.display().to_string(),
                    "is a folder, not a file",
                    "give a file name inside it, e.g. DIR/out.csv",
                ))
            }
            Existing::Special => {
                let file = std::fs::OpenOptions::new()
                    .write(true)
                    .open(&target)
                    .map_err(|e| Error::io(&target, e))?;
                return Ok(AtomicWriter {
                    mode: Mode::InPlace { target },
                    inner: Some(BufWriter::new(file)),
                });
            }
            Existing::Missing | Existing::Regular => {}
        }
        if let Some(parent) = target.parent() {
            if !parent.as_os_str().is_empty() {
                std::fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
            }
        }
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "out".into());
        let tmp = target.with_file_name(format!(".{name}.tmp{}", std::process::id()));
        let file = File::create(&tmp).map_err(|e| Error::io(&tmp, e))?;
        Ok(AtomicWriter {
            mode: Mode::Replace { target, tmp },
            inner: Some(BufWriter::new(file)),
        })
    }

    /// The file being written now (the temporary file, or the special file itself).
    pub fn working_path(&self) -> &Path {
        match &self.mode {
            Mode::Replace { tmp, .. } => tmp,
            Mode::InPlace { target } => target,
        }
    }

    /// Flushes, syncs and renames the temporary file over the target (special files: flushes).
    /// On any error the temporary file is removed.
    pub fn commit(mut self) -> Result<()> {
        let w = self.inner.take().expect("writer present until commit");
        match &self.mode {
            Mode::InPlace { target } => {
                let mut file = w
                    .into_inner()
                    .map_err(|e| Error::io(target, e.into_error()))?;
                file.flush().map_err(|e| Error::io(target, e))
            }
            Mode::Replace { target, tmp } => {
                let result = (|| {
                    let file = w.into_inner().map_err(|e| Error::io(tmp, e.into_error()))?;
                    file.sync_all().map_err(|e| Error::io(tmp, e))?;
                    drop(file);
                    std::fs::rename(tmp, target).map_err(|e| Error::io(target, e))
                })();
                if result.is_err() {
                    let _ = std::fs::remove_file(tmp);
                }
                result
            }
        }
    }
}

impl Write for AtomicWriter {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.inner.as_mut().expect("open writer").write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.as_mut().expect("open writer").flush()
    }
}

impl Drop for AtomicWriter {
    fn drop(&mut self) {
        if self.inner.take().is_some() {
            if let Mode::Replace { tmp, .. } = &self.mode {
                let _ = std::fs::remove_file(tmp);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uncommitted_writer_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.csv");
        {
            let mut w = AtomicWriter::create(&p).unwrap();
            w.write_all(b"x").unwrap();
        }
        assert!(!p.exists());
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
        write_atomic(&p, b"hello").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"hello");
    }

    #[test]
    fn a_folder_is_refused_and_leaves_no_temp_file() {
        let dir = tempfile::tempdir().unwrap();
        let sub = dir.path().join("sub");
        std::fs::create_dir(&sub).unwrap();
        let e = write_atomic(&sub, b"x").unwrap_err();
        assert_eq!(e.exit_code(), 2, "{e}");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        assert_eq!(std::fs::read_dir(&sub).unwrap().count(), 0);
    }

    #[test]
    fn dev_null_stays_a_device() {
        let p = Path::new("/dev/null");
        if classify(p) != Existing::Special {
            return;
        }
        write_atomic(p, b"discarded").unwrap();
        assert_eq!(classify(p), Existing::Special);
    }

    #[test]
    fn a_fifo_stays_a_fifo_and_receives_the_bytes() {
        use std::os::unix::fs::FileTypeExt;
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("pipe");
        let ok = std::process::Command::new("mkfifo")
            .arg(&p)
            .status()
            .map(|s| s.success())
            .unwrap_or(false);
        if !ok {
            eprintln!("skipped: mkfifo not available");
            return;
        }
        let q = p.clone();
        let reader = std::thread::spawn(move || std::fs::read(q).unwrap());
        write_atomic(&p, b"through the pipe").unwrap();
        assert_eq!(reader.join().unwrap(), b"through the pipe");
        let ft = std::fs::symlink_metadata(&p).unwrap().file_type();
        assert!(ft.is_fifo());
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn a_symlink_keeps_pointing_at_the_replaced_file() {
        let dir = tempfile::tempdir().unwrap();
        let real = dir.path().join("real.csv");
        std::fs::write(&real, b"old").unwrap();
        let link = dir.path().join("link.csv");
        std::os::unix::fs::symlink(&real, &link).unwrap();
        write_atomic(&link, b"new").unwrap();
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read(&real).unwrap(), b"new");
    }
}
