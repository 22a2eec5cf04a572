//! Typed files: a JSON or CSV file read into, and written from, one serde struct, so that a
//! missing or renamed key or column is an input error naming the file and the key (never a
//! NaN). The structs themselves live with the layer that owns the file (the run folder's in
//! `dem::run_files`).

use crate::error::{Error, Result};
use serde::de::DeserializeOwned;
use serde::Serialize;
use std::path::Path;

/// Reads `path` as JSON into `T`; a missing key, a wrong type or a broken file is an input
/// error at the path that names the key.
pub fn read_json<T: DeserializeOwned>(path: &Path, hint: &str) -> Result<T> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse_json(&text, &path.display().to_string(), hint)
}

/// [`read_json`] of text named `origin`.
pub fn parse_json<T: DeserializeOwned>(text: &str, origin: &str, hint: &str) -> Result<T> {
    serde_json::from_str(text).map_err(|e| {
        Error::input(
            format!("{origin}:{}", e.line()),
            format!("{e}").replace(&format!(" at line {} column {}", e.line(), e.column()), ""),
            hint,
        )
    })
}

/// JSON text of `v` as every JSON output of the project is written: pretty, with the keys of
/// every object in sorted order (serde_json's map order), whatever the struct's field order.
pub fn json_text<T: Serialize>(v: &T) -> Result<String> {
    let value = serde_json::to_value(v)
        .map_err(|e| Error::runtime(format!("cannot serialise to JSON: {e}")))?;
    serde_json::to_string_pretty(&value)
        .map_err(|e| Error::runtime(format!("cannot serialise to JSON: {e}")))
}

/// Reads the rows of CSV text named `origin` into `T` by column name (lines starting with `#`
/// are comments); a missing column or an unreadable cell is an input error naming the file,
/// the line and the column.
pub fn parse_csv<T: DeserializeOwned>(text: &str, origin: &str, hint: &str) -> Result<Vec<T>> {
    let mut r = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header = r
        .headers()
        .map_err(|e| Error::input(origin, format!("unreadable header: {e}"), hint))?
        .clone();
    let mut rows = vec![];
    for rec in r.deserialize::<T>() {
        rows.push(rec.map_err(|e| csv_error(&e, origin, &header, hint))?);
    }
    Ok(rows)
}

/// Reads the CSV file `path` into rows of `T` ([`parse_csv`]).
pub fn read_csv<T: DeserializeOwned>(path: &Path, hint: &str) -> Result<Vec<T>> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse_csv(&text, &path.display().to_string(), hint)
}

/// One CSV line of `row` (no header, no line end), written by the csv crate.
pub fn csv_line<T: Serialize>(row: &T) -> Result<String> {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(vec![]);
    w.serialize(row)
        .map_err(|e| Error::runtime(format!("cannot write a CSV row: {e}")))?;
    let bytes = w
        .into_inner()
        .map_err(|e| Error::runtime(format!("cannot write a CSV row: {e}")))?;
    let mut s = String::from_utf8(bytes).map_err(|e| Error::runtime(e.to_string()))?;
    s.pop(); // the terminator
    Ok(s)
}

/// The header line `row`'s struct writes (its column names), for checking a file's layout
/// constant against the struct.
pub fn csv_header<T: Serialize>(row: &T) -> Result<String> {
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(vec![]);
    w.serialize(row)
        .map_err(|e| Error::runtime(format!("cannot write a CSV header: {e}")))?;
    let bytes = w
        .into_inner()
        .map_err(|e| Error::runtime(format!("cannot write a CSV header: {e}")))?;
    let s = String::from_utf8(bytes).map_err(|e| Error::runtime(e.to_string()))?;
    Ok(s.lines().next().unwrap_or_default().to_string())
}

/// Number formats of CSV columns (`#[serde(serialize_with = "fmt::f6")]`): the fixed
/// precision each file has always been written with.
pub mod fmt {
    use serde::Serializer;

    macro_rules! format_fn {
        ($name:ident, $f:literal, $doc:literal) => {
            #[doc = $doc]
            pub fn $name<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
                s.collect_str(&format_args!($f, v))
            }
        };
    }
    format_fn!(f6, "{:.6}", "6 decimals.");
    format_fn!(f9, "{:.9}", "9 decimals.");
    format_fn!(f10, "{:.10}", "10 decimals.");
    format_fn!(f12, "{:.12}", "12 decimals.");
    format_fn!(e6, "{:.6e}", "Scientific, 6 decimals.");
    format_fn!(e9, "{:.9e}", "Scientific, 9 decimals.");
    format_fn!(
        shortest,
        "{}",
        "Rust's shortest round-trip form (`8`, not `8.0`)."
    );
}

/// Reads a number that JSON may hold as `null`: serde_json writes a NaN as `null`, so a file
/// written from an `f64` that was NaN reads back as NaN (`#[serde(deserialize_with =
/// "typed::null_as_nan")]`); a missing key is still an error.
pub fn null_as_nan<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<f64, D::Error> {
    use serde::Deserialize;
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

fn csv_error(e: &csv::Error, origin: &str, header: &csv::StringRecord, hint: &str) -> Error {
    let line = e.position().map(|p| p.line()).unwrap_or(0);
    let at = format!("{origin}:{line}");
    match e.kind() {
        csv::ErrorKind::Deserialize { err, .. } => {
            let column = err
                .field()
                .and_then(|k| header.get(k as usize))
                .map(|c| format!(", column '{c}'"))
                .unwrap_or_default();
            let what = match err.kind() {
                csv::DeserializeErrorKind::Message(m) if m.starts_with("missing field") => {
                    format!(
                        "{m} (the columns are: {})",
                        header.iter().collect::<Vec<_>>().join(",")
                    )
                }
                k => format!("{k}"),
            };
            Error::input(format!("{at}{column}"), what, hint)
        }
        _ => Error::input(at, e.to_string(), hint),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, serde::Deserialize, serde::Serialize, PartialEq)]
    struct R {
        a: f64,
        b: u32,
    }

    #[test]
    fn a_missing_column_names_the_file_and_the_column() {
        let rows: Vec<R> = parse_csv("# c\na,b\n1.5,2\n", "t.csv", "h").unwrap();
        assert_eq!(rows, vec![R { a: 1.5, b: 2 }]);
        let e = parse_csv::<R>("a,c\n1.5,2\n", "t.csv", "h").unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("t.csv") && msg.contains("missing field `b`"),
            "{msg}"
        );
        assert_eq!(e.exit_code(), 2);
        let e = parse_csv::<R>("a,b\nx,2\n", "t.csv", "h").unwrap_err();
        assert!(e.to_string().contains("t.csv:2, column 'a'"), "{e}");
    }

    #[test]
    fn a_missing_key_names_the_file_and_the_key() {
        let e = parse_json::<R>("{\"a\": 1.0}", "s.json", "h").unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("s.json") && msg.contains("missing field `b`"),
            "{msg}"
        );
        assert_eq!(e.exit_code(), 2);
        assert_eq!(
            json_text(&R { a: 1.0, b: 2 }).unwrap(),
            "{\n  \"a\": 1.0,\n  \"b\": 2\n}"
        );
    }
}
