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
    row_line(row, csv::QuoteStyle::Necessary)
}

/// One CSV line of `row` with the given quoting (no header, no line end).
fn row_line<T: Serialize>(row: &T, quote: csv::QuoteStyle) -> Result<String> {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .quote_style(quote)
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
/// precision each file has always been written with. `opt_*` write an absent value (`None`) as
/// an empty cell; `fin_*` write a value that is absent or not finite as an empty cell.
pub mod fmt {
    use serde::Serializer;

    macro_rules! format_fn {
        ($name:ident, $opt:ident, $fin:ident, $f:literal, $doc:literal) => {
            #[doc = $doc]
            pub fn $name<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
                s.collect_str(&format_args!($f, v))
            }
            #[doc = $doc]
            #[doc = " `None` is an empty cell."]
            pub fn $opt<S: Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
                match v {
                    Some(x) => s.collect_str(&format_args!($f, x)),
                    None => s.serialize_str(""),
                }
            }
            #[doc = $doc]
            #[doc = " `None`, a NaN or an infinity is an empty cell."]
            pub fn $fin<S: Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
                match v {
                    Some(x) if x.is_finite() => s.collect_str(&format_args!($f, x)),
                    _ => s.serialize_str(""),
                }
            }
        };
    }
    format_fn!(f1, opt_f1, fin_f1, "{:.1}", "1 decimal.");
    format_fn!(f2, opt_f2, fin_f2, "{:.2}", "2 decimals.");
    format_fn!(f4, opt_f4, fin_f4, "{:.4}", "4 decimals.");
    format_fn!(f5, opt_f5, fin_f5, "{:.5}", "5 decimals.");
    format_fn!(f6, opt_f6, fin_f6, "{:.6}", "6 decimals.");
    format_fn!(f8, opt_f8, fin_f8, "{:.8}", "8 decimals.");
    format_fn!(f9, opt_f9, fin_f9, "{:.9}", "9 decimals.");
    format_fn!(f10, opt_f10, fin_f10, "{:.10}", "10 decimals.");
    format_fn!(f12, opt_f12, fin_f12, "{:.12}", "12 decimals.");
    format_fn!(
        e,
        opt_e,
        fin_e,
        "{:e}",
        "Scientific, shortest round-trip mantissa (`1e-8`)."
    );
    format_fn!(e6, opt_e6, fin_e6, "{:.6e}", "Scientific, 6 decimals.");
    format_fn!(e4, opt_e4, fin_e4, "{:.4e}", "Scientific, 4 decimals.");
    format_fn!(e9, opt_e9, fin_e9, "{:.9e}", "Scientific, 9 decimals.");
    format_fn!(e12, opt_e12, fin_e12, "{:.12e}", "Scientific, 12 decimals.");
    format_fn!(
        shortest,
        opt_shortest,
        fin_shortest,
        "{}",
        "Rust's shortest round-trip form (`8`, not `8.0`)."
    );

    /// A column size or bin edge as the tables print it: 3 decimals, trailing zeros and point
    /// dropped (`4`, `1.5`, `0.125`).
    pub fn size_text(v: f64) -> String {
        let t = format!("{v:.3}");
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    }

    /// [`size_text`] as a CSV cell.
    pub fn size<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&size_text(*v))
    }

    /// A yes/no column written `1` / `0` (read back by [`super::bit`]).
    pub fn bit<S: Serializer>(v: &bool, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_u8(u8::from(*v))
    }
}

/// Reads a yes/no column written `1` / `0` ([`fmt::bit`]); `true` / `false` are read too.
pub fn bit<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<bool, D::Error> {
    use serde::Deserialize;
    match String::deserialize(d)?.trim() {
        "1" | "true" => Ok(true),
        "0" | "false" => Ok(false),
        other => Err(serde::de::Error::custom(format!("'{other}' is not 0 or 1"))),
    }
}

/// Reads an `Option` column or key that must be there (`#[serde(deserialize_with =
/// "typed::present")]`): serde reads a missing `Option` field as `None`, which would turn a
/// renamed column into empty values; with this a missing one is an error naming it, while an
/// empty cell (or a JSON `null`) is still `None`.
pub fn present<'de, D, T>(d: D) -> std::result::Result<Option<T>, D::Error>
where
    D: serde::Deserializer<'de>,
    T: serde::Deserialize<'de>,
{
    use serde::Deserialize;
    Option::<T>::deserialize(d)
}

/// Reads a number that JSON may hold as `null` or CSV as an empty cell: serde_json writes a
/// NaN as `null`, and the tables write a value they do not know as an empty cell, so a file
/// written from an `f64` that was NaN reads back as NaN (`#[serde(deserialize_with =
/// "typed::null_as_nan")]`); a missing key or column is still an error, and so is a cell that
/// is not a number.
pub fn null_as_nan<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<f64, D::Error> {
    use serde::Deserialize;
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// One CSV line of `row` written verbatim: no field is quoted or escaped, so a field the
/// struct writes pre-quoted (a free-text column that has always been written in quotes)
/// stays as it is. Only for rows whose other fields are numbers or plain words.
pub fn csv_line_verbatim<T: Serialize>(row: &T) -> Result<String> {
    row_line(row, csv::QuoteStyle::Never)
}

/// A row of a table with leading columns named by the file ([`parse_csv_led`]): the leading
/// (column, value) pairs and the row.
pub type Led<T> = (Vec<(String, f64)>, T);

/// The rows of CSV text whose first columns, up to the column `first`, are named by the file
/// itself (a sweep's swept parameters, `container.width`, ...): per row those leading
/// (column, value) pairs, and the row read into `T` by column name ([`parse_csv`]). A missing
/// `first` column or a leading cell that is not a number is an input error naming the file,
/// the line and the column.
pub fn parse_csv_led<T: DeserializeOwned>(
    text: &str,
    origin: &str,
    first: &str,
    hint: &str,
) -> Result<Vec<Led<T>>> {
    let mut r = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header = r
        .headers()
        .map_err(|e| Error::input(origin, format!("unreadable header: {e}"), hint))?
        .clone();
    let lead = header.iter().position(|c| c == first).ok_or_else(|| {
        Error::input(
            format!("{origin}:1"),
            format!(
                "no column '{first}' (the columns are: {})",
                header.iter().collect::<Vec<_>>().join(",")
            ),
            hint,
        )
    })?;
    let mut rows = vec![];
    for rec in r.records() {
        let rec = rec.map_err(|e| csv_error(&e, origin, &header, hint))?;
        let line = rec.position().map(|p| p.line()).unwrap_or(0);
        let mut values = vec![];
        for (k, name) in header.iter().take(lead).enumerate() {
            let cell = rec.get(k).unwrap_or("");
            let v = cell.parse::<f64>().map_err(|_| {
                Error::input(
                    format!("{origin}:{line}, column '{name}'"),
                    format!("'{cell}' is not a number"),
                    hint,
                )
            })?;
            values.push((name.to_string(), v));
        }
        let row = rec
            .deserialize::<T>(Some(&header))
            .map_err(|e| csv_error(&e, origin, &header, hint))?;
        rows.push((values, row));
    }
    Ok(rows)
}

/// Reads the CSV file `path` into leading values and rows of `T` ([`parse_csv_led`]).
pub fn read_csv_led<T: DeserializeOwned>(
    path: &Path,
    first: &str,
    hint: &str,
) -> Result<Vec<Led<T>>> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse_csv_led(&text, &path.display().to_string(), first, hint)
}

/// The header line of `row`'s struct with its first column renamed `first` (a table whose
/// first column is named by its caller, `ke_per_grain` or `force_tol`).
pub fn csv_header_renamed<T: Serialize>(row: &T, first: &str) -> Result<String> {
    let h = csv_header(row)?;
    Ok(match h.split_once(',') {
        Some((_, rest)) => format!("{first},{rest}"),
        None => first.to_string(),
    })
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
                    // serde says "missing field `x`"; a CSV's fields are its columns.
                    let name = m
                        .trim_start_matches("missing field")
                        .trim()
                        .trim_matches('`');
                    format!(
                        "no column '{name}' (the columns are: {})",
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
            msg.contains("t.csv") && msg.contains("no column 'b' (the columns are: a,c)"),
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
