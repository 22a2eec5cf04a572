//! TOML loading with errors that name the file, the line and the key, so a typo in a model or
//! scene file is found at once. Structs loaded here use `#[serde(deny_unknown_fields)]`.

use crate::error::{Error, Result};
use serde::de::DeserializeOwned;
use std::path::Path;

/// Reads and parses a TOML file into `T`; errors carry `file:line:col` and serde's message
/// (which names the unknown or mistyped key and, for unknown keys, the allowed ones).
pub fn load_toml<T: DeserializeOwned>(path: impl AsRef<Path>) -> Result<T> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| {
        Error::input(
            path.display().to_string(),
            format!("cannot read file: {e}"),
            "check the path (run from the repository root, or give an absolute path)",
        )
    })?;
    parse_toml(&text, &path.display().to_string())
}

/// Parses TOML `text` (named `origin` in messages) into `T`.
pub fn parse_toml<T: DeserializeOwned>(text: &str, origin: &str) -> Result<T> {
    toml::from_str(text).map_err(|e| {
        let (loc, snippet) = match e.span() {
            Some(span) => {
                let (line, col) = line_col(text, span.start);
                let src = text.lines().nth(line - 1).unwrap_or("").trim();
                (format!("{origin}:{line}:{col}"), format!(" (in `{src}`)"))
            }
            None => (origin.to_string(), String::new()),
        };
        Error::input(
            loc,
            format!("{}{snippet}", e.message().trim()),
            "fix the key or value named above; see the model/scene documentation in README.md",
        )
    })
}

/// 1-based line and column of byte offset `pos` in `text`.
pub fn line_col(text: &str, pos: usize) -> (usize, usize) {
    let pos = pos.min(text.len());
    let before = &text[..pos];
    let line = before.matches('\n').count() + 1;
    let col = before.rfind('\n').map(|i| pos - i).unwrap_or(pos + 1);
    (line, col)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[derive(serde::Deserialize, Debug)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct T {
        a: f64,
    }

    #[test]
    fn unknown_key_names_line_and_key() {
        let e = parse_toml::<T>("a = 1.0\nzeta = 2\n", "m.toml").unwrap_err();
        let s = e.to_string();
        assert!(s.starts_with("m.toml:2:"), "{s}");
        assert!(s.contains("zeta"), "{s}");
        assert_eq!(e.exit_code(), 2);
    }
}
