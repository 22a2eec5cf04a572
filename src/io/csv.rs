//! The one CSV reader of the crate, on the `csv` crate: readings, LAMMPS-derived tables, study
//! data and particle files all come through [`parse`] / [`read`].
//!
//! What it accepts, so that a file saved by a spreadsheet reads as it is:
//! - quoted fields (`"a, b"`, `""` for a quote), a UTF-8 byte-order mark, CRLF line ends;
//! - `#` comment lines anywhere (kept, with their line numbers, for provenance and
//!   `# geometry=… diameter_sigma=…` tokens) and blank lines;
//! - Excel's `sep=;` first line, else the delimiter sniffed from the header (`,` `;` tab `|`);
//! - every error names `file:line` (and the column where there is one) and says how to fix it.
//!
//! [`Table::match_layout`] matches a header against the accepted layouts; its error lists the
//! columns it saw and every accepted layout. [`Table::check_field_counts`] names a wrong
//! delimiter when a row would split right with another one. [`read_floats`] reads a table of
//! named float columns and [`read_particles`] the particle files of the DEM (2D and 3D).

use crate::error::{Error, Result};
use std::collections::BTreeMap;
use std::path::Path;

/// A `#` comment line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Comment {
    /// 1-based line in the file.
    pub line: usize,
    /// The text after `#`, trimmed.
    pub text: String,
}

/// One data row.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Row {
    /// 1-based line in the file where the row starts.
    pub line: usize,
    /// The fields, trimmed and unquoted.
    pub fields: Vec<String>,
}

/// A parsed CSV table: comments, header and rows, with line numbers.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Table {
    /// The file name used in messages.
    pub origin: String,
    /// The delimiter (from `sep=` or sniffed from the header).
    pub delimiter: u8,
    /// Whether the delimiter came from an Excel `sep=` line.
    pub sep_line: bool,
    /// Comment lines in file order.
    pub comments: Vec<Comment>,
    /// Header names as written (trimmed, unquoted); empty for a file with no header.
    pub header: Vec<String>,
    /// 1-based line of the header (0 when there is none).
    pub header_line: usize,
    /// Data rows in file order.
    pub rows: Vec<Row>,
    /// Number of lines in the file.
    pub lines: usize,
}

/// Name of a delimiter for messages.
pub fn delimiter_name(d: u8) -> &'static str {
    match d {
        b',' => "',' (comma)",
        b';' => "';' (semicolon)",
        b'\t' => "tab",
        b'|' => "'|'",
        b' ' => "space",
        _ => "an unusual character",
    }
}

const CANDIDATES: [u8; 4] = [b',', b';', b'\t', b'|'];

/// Counts `d` in `line` outside double quotes.
fn count_outside_quotes(line: &str, d: u8) -> usize {
    let mut inq = false;
    let mut n = 0;
    for b in line.bytes() {
        if b == b'"' {
            inq = !inq;
        } else if b == d && !inq {
            n += 1;
        }
    }
    n
}

/// The delimiter that splits `line` most often (`,` on ties and when none occurs).
fn sniff(line: &str) -> u8 {
    let mut best = (b',', count_outside_quotes(line, b','));
    for d in CANDIDATES {
        let n = count_outside_quotes(line, d);
        if n > best.1 {
            best = (d, n);
        }
    }
    best.0
}

/// Reads and parses `path` (see the module docs).
pub fn read(path: &Path) -> Result<Table> {
    let bytes = std::fs::read(path).map_err(|e| {
        Error::input(
            path.display().to_string(),
            format!("cannot read file: {e}"),
            "check the path (relative paths start from the current folder)",
        )
    })?;
    let origin = path.display().to_string();
    let text = utf8(&bytes, &origin)?;
    parse(text, &origin)
}

/// The text of `bytes`, or an error naming the line of the first byte that is not UTF-8.
pub fn utf8<'a>(bytes: &'a [u8], origin: &str) -> Result<&'a str> {
    std::str::from_utf8(bytes).map_err(|e| {
        let at = e.valid_up_to();
        let line = bytes[..at].iter().filter(|b| **b == b'\n').count() + 1;
        Error::input(
            format!("{origin}:{line}"),
            format!(
                "not UTF-8 text (byte 0x{:02X} at offset {at})",
                bytes[at]
            ),
            "save the file as UTF-8 (in a spreadsheet: \"CSV UTF-8\"); units in names are written _mm, _g, not with ° or µ",
        )
    })
}

/// Parses CSV `text` named `origin` in messages (see the module docs).
pub fn parse(text: &str, origin: &str) -> Result<Table> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let raw: Vec<&str> = text.split('\n').collect();
    let n_lines = if text.ends_with('\n') {
        raw.len() - 1
    } else {
        raw.len()
    };
    let mut kept: Vec<&str> = Vec::with_capacity(raw.len());
    let mut comments = Vec::new();
    let mut delimiter = None;
    let mut sep_line = false;
    let mut header_line = 0;
    for (i, l) in raw.iter().enumerate() {
        let l = l.strip_suffix('\r').unwrap_or(l);
        let t = l.trim();
        if let Some(c) = t.strip_prefix('#') {
            comments.push(Comment {
                line: i + 1,
                text: c.trim().to_string(),
            });
            kept.push("");
            continue;
        }
        if t.is_empty() {
            kept.push("");
            continue;
        }
        if header_line == 0 {
            let u = t.trim_matches('"');
            if u.len() == 5 && u[..4].eq_ignore_ascii_case("sep=") && delimiter.is_none() {
                delimiter = Some(u.as_bytes()[4]);
                sep_line = true;
                kept.push("");
                continue;
            }
            header_line = i + 1;
            if delimiter.is_none() {
                delimiter = Some(sniff(t));
            }
        }
        kept.push(l);
    }
    let delimiter = delimiter.unwrap_or(b',');
    let cleaned = kept.join("\n");
    let mut rdr = csv::ReaderBuilder::new()
        .delimiter(delimiter)
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(cleaned.as_bytes());
    let mut header = Vec::new();
    let mut rows = Vec::new();
    let mut first = true;
    for rec in rdr.records() {
        let rec = rec.map_err(|e| {
            let line = e.position().map(|p| p.line() as usize).unwrap_or(0);
            Error::input(
                format!("{origin}:{line}"),
                format!("cannot read this CSV line: {e}"),
                "check for an unclosed quote (\") on this line",
            )
        })?;
        // The reader's position is where it started reading, before any blank lines it
        // skipped: step over them, then count lines.
        let line = rec
            .position()
            .map(|p| {
                let mut b = p.byte() as usize;
                while cleaned.as_bytes().get(b) == Some(&b'\n') {
                    b += 1;
                }
                cleaned.as_bytes()[..b.min(cleaned.len())]
                    .iter()
                    .filter(|c| **c == b'\n')
                    .count()
                    + 1
            })
            .unwrap_or(0);
        let mut fields: Vec<String> = rec.iter().map(|s| s.to_string()).collect();
        if fields.iter().all(|f| f.is_empty()) {
            continue;
        }
        // Spreadsheets often end every line with a delimiter: drop trailing empty header names,
        // and trailing empty fields of a row beyond the header's length.
        if first {
            while fields.len() > 1 && fields.last().map(|f| f.is_empty()).unwrap_or(false) {
                fields.pop();
            }
            header = fields;
            first = false;
        } else {
            while fields.len() > header.len()
                && fields.last().map(|f| f.is_empty()).unwrap_or(false)
            {
                fields.pop();
            }
            rows.push(Row { line, fields });
        }
    }
    Ok(Table {
        origin: origin.to_string(),
        delimiter,
        sep_line,
        comments,
        header,
        header_line,
        rows,
        lines: n_lines.max(1),
    })
}

/// A header name in canonical form: lower case, units in brackets become a suffix
/// (`Diameter (mm)` → `diameter_mm`, `apparent mass [g]` → `apparent_mass_g`), spaces and
/// dashes become `_`.
pub fn normalize(name: &str) -> String {
    let mut s = name.trim().trim_matches('"').trim().to_string();
    for (open, close) in [('(', ')'), ('[', ']')] {
        if let (Some(a), Some(b)) = (s.find(open), s.rfind(close)) {
            if a < b && b == s.len() - close.len_utf8() {
                let unit = s[a + 1..b].trim().to_string();
                s = format!("{}_{unit}", s[..a].trim_end());
            }
        }
    }
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        if c.is_whitespace() || c == '-' {
            if !out.ends_with('_') {
                out.push('_');
            }
        } else {
            out.extend(c.to_lowercase());
        }
    }
    out.replace("σ", "sigma").replace("__", "_")
}

/// An accepted header layout: columns that must be there, groups of which at least one must be
/// there, and optional columns (canonical names, see [`normalize`]).
#[derive(Debug, Clone, Copy)]
pub struct Layout {
    /// Name shown in messages, e.g. `lab units`.
    pub name: &'static str,
    /// Columns that must be present.
    pub required: &'static [&'static str],
    /// At least one of these must be present (empty: no such group).
    pub one_of: &'static [&'static str],
    /// Columns that may be present.
    pub optional: &'static [&'static str],
}

impl Layout {
    /// The layout as one line: `a, b, c or d [, e, f]`.
    pub fn describe(&self) -> String {
        let mut s = self.required.join(", ");
        if !self.one_of.is_empty() {
            if !s.is_empty() {
                s.push_str(", ");
            }
            s.push_str(&format!("and {} (at least one)", self.one_of.join(" or ")));
        }
        if !self.optional.is_empty() {
            s.push_str(&format!(" [optional: {}]", self.optional.join(", ")));
        }
        format!("{}: {s}", self.name)
    }

    fn missing(&self, present: &BTreeMap<String, usize>) -> Vec<String> {
        let mut m: Vec<String> = self
            .required
            .iter()
            .filter(|c| !present.contains_key(&normalize(c)))
            .map(|c| c.to_string())
            .collect();
        if !self.one_of.is_empty()
            && !self
                .one_of
                .iter()
                .any(|c| present.contains_key(&normalize(c)))
        {
            m.push(self.one_of.join(" or "));
        }
        m
    }
}

/// A header matched to a layout.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Matched {
    /// Index of the layout in the list given to [`Table::match_layout`].
    pub layout: usize,
    /// Column index by the layout's name for it, for every column of the layout that is present.
    pub columns: BTreeMap<String, usize>,
    /// Header names that are not part of the layout (as written).
    pub unused: Vec<String>,
}

impl Matched {
    /// Column index of canonical name `name`, if present.
    pub fn get(&self, name: &str) -> Option<usize> {
        self.columns.get(name).copied()
    }
}

impl Table {
    /// `origin:line`.
    pub fn at(&self, line: usize) -> String {
        format!("{}:{line}", self.origin)
    }

    /// Where the header is, for messages (`file:line`).
    pub fn header_at(&self) -> String {
        self.at(self.header_line.max(1))
    }

    /// An input error for a file with no header.
    pub fn require_header(&self, hint: &str) -> Result<()> {
        if self.header.is_empty() {
            return Err(Error::input(
                self.at(self.lines),
                "empty file: no header and no readings",
                hint,
            ));
        }
        Ok(())
    }

    /// Header names in canonical form.
    pub fn normalized_header(&self) -> Vec<String> {
        self.header.iter().map(|h| normalize(h)).collect()
    }

    /// `'a', 'b', 'c' — separated by ',' (comma)` for messages.
    pub fn columns_seen(&self) -> String {
        let cols: Vec<String> = self.header.iter().map(|h| format!("'{h}'")).collect();
        format!(
            "{} — separated by {}{}",
            cols.join(", "),
            delimiter_name(self.delimiter),
            if self.sep_line {
                ", from the sep= line"
            } else {
                ""
            }
        )
    }

    /// A note when the header looks split by something other than the delimiter (spaces,
    /// another candidate inside a single name).
    pub fn delimiter_note(&self) -> Option<String> {
        if self.header.len() == 1 {
            let h = &self.header[0];
            for d in CANDIDATES.iter().copied().chain([b' ']) {
                if d != self.delimiter && h.as_bytes().contains(&d) {
                    return Some(format!(
                        "the header is one column: it looks separated by {}, not by {}",
                        delimiter_name(d),
                        delimiter_name(self.delimiter)
                    ));
                }
            }
        }
        None
    }

    /// Matches the header against `layouts` (first that fits wins). The error lists the columns
    /// seen, every accepted layout with what it lacks, and names a wrong delimiter.
    pub fn match_layout(&self, layouts: &[Layout], hint: &str) -> Result<Matched> {
        let names = self.normalized_header();
        let mut present = BTreeMap::new();
        for (j, n) in names.iter().enumerate() {
            present.entry(n.clone()).or_insert(j);
        }
        for (li, l) in layouts.iter().enumerate() {
            if l.missing(&present).is_empty() {
                let known: Vec<(&str, String)> = l
                    .required
                    .iter()
                    .chain(l.one_of)
                    .chain(l.optional)
                    .map(|c| (*c, normalize(c)))
                    .collect();
                let columns = known
                    .iter()
                    .filter_map(|(c, n)| present.get(n).map(|j| (c.to_string(), *j)))
                    .collect();
                let unused = self
                    .header
                    .iter()
                    .zip(&names)
                    .filter(|(_, n)| !known.iter().any(|(_, k)| k == *n))
                    .map(|(h, _)| h.clone())
                    .collect();
                return Ok(Matched {
                    layout: li,
                    columns,
                    unused,
                });
            }
        }
        Err(self.layout_error(layouts, "the header matches no accepted layout", hint))
    }

    /// The "matches no layout" error with `message` in front (used by callers that find a more
    /// precise first sentence, e.g. "missing column 'apparent_mass_M'").
    pub fn layout_error(&self, layouts: &[Layout], message: &str, hint: &str) -> Error {
        let names = self.normalized_header();
        let mut present = BTreeMap::new();
        for (j, n) in names.iter().enumerate() {
            present.entry(n.clone()).or_insert(j);
        }
        let mut msg = format!("{message}\n  columns seen: {}", self.columns_seen());
        if let Some(n) = self.delimiter_note() {
            msg.push_str(&format!("\n  {n}"));
        }
        msg.push_str("\n  accepted layouts:");
        for l in layouts {
            let miss = l.missing(&present);
            msg.push_str(&format!(
                "\n    {} — lacks {}",
                l.describe(),
                miss.join(", ")
            ));
        }
        Error::input(self.header_at(), msg, hint)
    }

    /// Every row must have as many fields as the header; the error names the line, both counts
    /// and, when another delimiter would split the row right, that delimiter.
    pub fn check_field_counts(&self) -> Result<()> {
        let n = self.header.len();
        for r in &self.rows {
            if r.fields.len() != n {
                let joined = r
                    .fields
                    .join(std::str::from_utf8(&[self.delimiter]).unwrap_or(","));
                let other = CANDIDATES
                    .iter()
                    .copied()
                    .filter(|d| *d != self.delimiter)
                    .find(|d| count_outside_quotes(&joined, *d) + 1 == n);
                if r.fields.iter().any(|f| f.contains('\n')) {
                    return Err(Error::input(
                        self.at(r.line),
                        "a quote (\") opened on this line is never closed: it swallows the lines after it",
                        "close the quote, or remove it",
                    ));
                }
                let mut msg = format!(
                    "expected {n} fields as in the header (line {}), found {}",
                    self.header_line,
                    r.fields.len()
                );
                if let Some(d) = other {
                    msg.push_str(&format!(
                        "; this line looks separated by {} but the header by {}",
                        delimiter_name(d),
                        delimiter_name(self.delimiter)
                    ));
                }
                let hint = if other.is_some() {
                    "use one delimiter for the whole file".to_string()
                } else {
                    format!(
                        "every row needs one value per header column, separated by {}; quote a value that contains it (\"a,b\")",
                        delimiter_name(self.delimiter)
                    )
                };
                return Err(Error::input(self.at(r.line), msg, hint));
            }
        }
        Ok(())
    }
}

/// Parses a number the way readings are written; the error says what is wrong and how to fix
/// it (a decimal comma, a unit in the cell, an empty cell, NaN/inf).
pub fn parse_number(cell: &str, loc: &str) -> Result<f64> {
    if cell.is_empty() {
        return Err(Error::input(
            loc,
            "empty value",
            "every row needs a number here",
        ));
    }
    match cell.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(Error::input(
            loc,
            format!("'{cell}' is not a finite number"),
            "NaN and infinities are not readings; remove the row or fix the value",
        )),
        Err(_) => {
            let hint = if cell.contains(',') && cell.replace(',', ".").parse::<f64>().is_ok() {
                format!(
                    "decimal comma? write {} (and separate fields with ',' or ';')",
                    cell.replace(',', ".")
                )
            } else if cell
                .trim_end_matches(|c: char| c.is_alphabetic() || c == ' ')
                .parse::<f64>()
                .is_ok()
            {
                "write the number alone; the unit belongs in the column name (e.g. height_mm)"
                    .to_string()
            } else {
                "write a decimal number, e.g. 12.5".to_string()
            };
            Err(Error::input(loc, format!("'{cell}' is not a number"), hint))
        }
    }
}

/// A table of named float columns (every value a finite number).
#[derive(Debug, Clone, PartialEq)]
pub struct FloatTable {
    /// The file name used in messages.
    pub origin: String,
    /// Which of the layouts given to [`read_floats`] matched.
    pub layout: usize,
    /// Column index (into each row's values) by canonical name.
    pub columns: BTreeMap<String, usize>,
    /// Rows: (line, values in header order).
    pub rows: Vec<(usize, Vec<f64>)>,
}

impl FloatTable {
    /// Value of column `name` in row `r`, if the column exists.
    pub fn get(&self, r: usize, name: &str) -> Option<f64> {
        self.columns.get(name).map(|&j| self.rows[r].1[j])
    }
}

/// Reads a table whose columns (the matched layout's) are all numbers; columns outside the
/// layout are ignored. Errors name `file:line` and the column.
pub fn read_floats(path: &Path, layouts: &[Layout], hint: &str) -> Result<FloatTable> {
    let t = read(path)?;
    floats_of(&t, layouts, hint)
}

/// [`read_floats`] on an already parsed table.
pub fn floats_of(t: &Table, layouts: &[Layout], hint: &str) -> Result<FloatTable> {
    t.require_header(hint)?;
    let m = t.match_layout(layouts, hint)?;
    t.check_field_counts()?;
    let mut rows = Vec::with_capacity(t.rows.len());
    for r in &t.rows {
        let mut v = vec![f64::NAN; t.header.len()];
        for (name, &j) in &m.columns {
            v[j] = parse_number(&r.fields[j], &format!("{}, column '{name}'", t.at(r.line)))?;
        }
        rows.push((r.line, v));
    }
    Ok(FloatTable {
        origin: t.origin.clone(),
        layout: m.layout,
        columns: m.columns,
        rows,
    })
}

/// Particle file layout in 2D (`final.csv` of `janssen simulate`).
pub const PARTICLES_2D: Layout = Layout {
    name: "2D particles",
    required: &["x", "y", "diameter"],
    one_of: &[],
    optional: &["id", "vx", "vy", "omega", "mass"],
};

/// Particle file layout in 3D.
pub const PARTICLES_3D: Layout = Layout {
    name: "3D particles",
    required: &["x", "y", "z", "diameter"],
    one_of: &[],
    optional: &[
        "id", "vx", "vy", "vz", "omega_x", "omega_y", "omega_z", "mass",
    ],
};

/// One particle of a particle file (reduced units); absent optional columns are 0 (`mass`:
/// None, for the engine to compute from the density).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParticleRow {
    /// 1-based line in the file.
    pub line: usize,
    /// `id` column, if present.
    pub id: Option<f64>,
    /// Position (z = 0 in 2D) \[σ\].
    pub pos: [f64; 3],
    /// Velocity (vz = 0 in 2D) [√(gσ)].
    pub vel: [f64; 3],
    /// Angular velocity: 2D `omega` is the z component [√(g/σ)].
    pub omega: [f64; 3],
    /// Diameter \[σ\], > 0.
    pub diameter: f64,
    /// Mass \[M\], if the file gives it.
    pub mass: Option<f64>,
}

/// Reads a particle file: 3D when it has a `z` column, else 2D (`id,x,y,vx,vy,omega,diameter,mass`
/// or `id,x,y,z,vx,vy,vz,omega_x,omega_y,omega_z,diameter,mass`; only x, y, \[z,\] diameter are
/// required). Returns the dimension (2 or 3) and the rows; diameters must be > 0.
pub fn read_particles(path: &Path) -> Result<(usize, Vec<ParticleRow>)> {
    let hint = "expected a header like id,x,y,vx,vy,omega,diameter,mass (2D) or id,x,y,z,vx,vy,vz,omega_x,omega_y,omega_z,diameter,mass (3D), as janssen simulate writes in final.csv";
    let t = read(path)?;
    let layouts = [PARTICLES_3D, PARTICLES_2D];
    let f = floats_of(&t, &layouts, hint)?;
    let dim = if f.layout == 0 { 3 } else { 2 };
    let g = |r: usize, n: &str| f.get(r, n).unwrap_or(0.0);
    let mut out = Vec::with_capacity(f.rows.len());
    for (r, (line, _)) in f.rows.iter().enumerate() {
        let d = g(r, "diameter");
        if d <= 0.0 {
            return Err(Error::input(
                format!("{}, column 'diameter'", t.at(*line)),
                format!("diameter {d} must be > 0"),
                hint,
            ));
        }
        let omega = if dim == 3 {
            [g(r, "omega_x"), g(r, "omega_y"), g(r, "omega_z")]
        } else {
            [0.0, 0.0, g(r, "omega")]
        };
        out.push(ParticleRow {
            line: *line,
            id: f.get(r, "id"),
            pos: [g(r, "x"), g(r, "y"), g(r, "z")],
            vel: [g(r, "vx"), g(r, "vy"), g(r, "vz")],
            omega,
            diameter: d,
            mass: f.get(r, "mass"),
        });
    }
    Ok((dim, out))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quotes_bom_crlf_comments_and_sep_line() {
        let t = "\u{feff}sep=;\r\n# made by hand\r\n\"series\";\"diameter (mm)\";height_mm\r\n\r\n\"A; left\";49,1;10\r\n# mid\r\nB;95;20;\r\n";
        let t = parse(t, "x.csv").unwrap();
        assert_eq!(t.delimiter, b';');
        assert!(t.sep_line);
        assert_eq!(t.header_line, 3);
        assert_eq!(t.header, ["series", "diameter (mm)", "height_mm"]);
        assert_eq!(t.normalized_header()[1], "diameter_mm");
        assert_eq!(t.rows.len(), 2);
        assert_eq!(t.rows[0].line, 5);
        assert_eq!(t.rows[0].fields, ["A; left", "49,1", "10"]);
        assert_eq!(t.rows[1].line, 7);
        assert_eq!(t.rows[1].fields, ["B", "95", "20"]);
        assert_eq!(t.comments[0].line, 2);
        assert_eq!(t.comments[1].text, "mid");
        // Empty trailing fields within the header's width are values.
        let t = parse("a,b,c\n1,,\n", "e.csv").unwrap();
        assert_eq!(t.rows[0].fields, ["1", "", ""]);
        let e = parse_number("49,1", "x.csv:5").unwrap_err().to_string();
        assert!(e.contains("decimal comma? write 49.1"), "{e}");
    }

    #[test]
    fn tab_and_semicolon_are_sniffed() {
        let t = parse("a\tb\tc\n1\t2\t3\n", "t").unwrap();
        assert_eq!(t.delimiter, b'\t');
        assert_eq!(t.rows[0].fields, ["1", "2", "3"]);
        let t = parse("a;b;c\n1;2;3\n", "t").unwrap();
        assert_eq!(t.delimiter, b';');
    }

    #[test]
    fn layout_error_lists_columns_and_layouts_and_wrong_delimiters() {
        const L: [Layout; 1] = [Layout {
            name: "demo",
            required: &["x", "y"],
            one_of: &["u", "v"],
            optional: &["w"],
        }];
        let t = parse("x y u\n1 2 3\n", "s.csv").unwrap();
        let e = t.match_layout(&L, "see docs").unwrap_err().to_string();
        assert!(
            e.starts_with("s.csv:1: the header matches no accepted layout"),
            "{e}"
        );
        assert!(e.contains("columns seen: 'x y u'"), "{e}");
        assert!(e.contains("looks separated by space"), "{e}");
        assert!(
            e.contains("demo: x, y, and u or v (at least one) [optional: w] — lacks x, y, u or v"),
            "{e}"
        );
        let t = parse("x,y,v,extra\n1,2,3,4\n", "s.csv").unwrap();
        let m = t.match_layout(&L, "").unwrap();
        assert_eq!(m.get("v"), Some(2));
        assert_eq!(m.unused, ["extra"]);
        let t = parse("x,y,v\n1;2;3\n", "s.csv").unwrap();
        let e = t.check_field_counts().unwrap_err().to_string();
        assert!(e.starts_with("s.csv:2: expected 3 fields"), "{e}");
        assert!(e.contains("looks separated by ';' (semicolon)"), "{e}");
    }

    #[test]
    fn not_utf8_names_the_line() {
        let e = utf8(b"a,b\n1,2\n3,\xb5\n", "u.csv")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("u.csv:3: not UTF-8"), "{e}");
    }

    #[test]
    fn particle_files_2d_and_3d() {
        let dir = tempfile::tempdir().unwrap();
        let p2 = dir.path().join("final.csv");
        std::fs::write(
            &p2,
            "id,x,y,vx,vy,omega,diameter,mass\n0,1,2,0.1,0.2,0.3,1,0.785\n",
        )
        .unwrap();
        let (dim, rows) = read_particles(&p2).unwrap();
        assert_eq!(dim, 2);
        assert_eq!(rows[0].pos, [1.0, 2.0, 0.0]);
        assert_eq!(rows[0].omega, [0.0, 0.0, 0.3]);
        assert_eq!(rows[0].mass, Some(0.785));
        let p3 = dir.path().join("final3.csv");
        std::fs::write(&p3, "x,y,z,diameter\n1,2,3,0.9\n").unwrap();
        let (dim, rows) = read_particles(&p3).unwrap();
        assert_eq!(dim, 3);
        assert_eq!(rows[0].pos, [1.0, 2.0, 3.0]);
        assert_eq!(rows[0].mass, None);
        std::fs::write(&p3, "x,y,z,diameter\n1,2,x,0.9\n").unwrap();
        let e = read_particles(&p3).unwrap_err().to_string();
        assert!(e.contains("final3.csv:2, column 'z'"), "{e}");
    }
}
