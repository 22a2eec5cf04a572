//! One error type for the whole crate: bad input (exit code 2) versus failures during a
//! computation (exit code 1). Messages say what is wrong, where (file:line, field) and how to fix it.

use std::fmt;

/// The crate's error. `Input` is anything the user can fix by changing a file or a flag.
#[derive(Debug)]
pub enum Error {
    /// Bad input: a file, a flag, a parameter value. Exit code 2.
    Input {
        /// Where: `file:line`, `--flag`, `model.toml: field xi`, ...
        location: String,
        /// What is wrong.
        message: String,
        /// How to fix it (allowed values, the limit, an example). May be empty.
        hint: String,
    },
    /// A computation failed (solver did not converge, simulation blew up). Exit code 1.
    Runtime(String),
    /// Reading or writing a file failed.
    Io {
        /// The file.
        path: String,
        /// What the operating system said.
        source: std::io::Error,
    },
}

/// The crate's result type.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// Bad input at `location`, with a `hint` on how to fix it.
    pub fn input(
        location: impl Into<String>,
        message: impl Into<String>,
        hint: impl Into<String>,
    ) -> Self {
        Error::Input {
            location: location.into(),
            message: message.into(),
            hint: hint.into(),
        }
    }

    /// A computation that failed.
    pub fn runtime(message: impl Into<String>) -> Self {
        Error::Runtime(message.into())
    }

    /// An I/O failure on `path`.
    pub fn io(path: impl AsRef<std::path::Path>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.as_ref().display().to_string(),
            source,
        }
    }

    /// The process exit code for this error: 2 for input the user can fix, 1 otherwise.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Input { .. } => 2,
            Error::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => 2,
            Error::Io { source, .. } if source.kind() == std::io::ErrorKind::PermissionDenied => 2,
            _ => 1,
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Input {
                location,
                message,
                hint,
            } => {
                write!(f, "{location}: {message}")?;
                if !hint.is_empty() {
                    write!(f, "\n  hint: {hint}")?;
                }
                Ok(())
            }
            Error::Runtime(m) => write!(f, "{m}"),
            Error::Io { path, source } => write!(f, "{path}: {source}"),
        }
    }
}

impl std::error::Error for Error {}
