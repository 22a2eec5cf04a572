//! The readings reader: scale readings (lab or reduced units), the 2D DEM per-insertion CSV and
//! the LAMMPS ingest CSV, all into [`Series`] in reduced units (σ = M = g = 1).
//!
//! Format (docs/fitting.md, "The readings format"): CSV with a header whose names carry units,
//! read by the crate's one CSV reader ([`crate::io::csv`]: quotes, BOM, CRLF, `#` comments,
//! `sep=` line, `,` `;` or tab). Lab units: `series, diameter_mm, height_mm, added_mass_g,
//! apparent_mass_g[, apparent_mass_std_g]`; reduced units: `diameter_sigma, height_sigma,
//! added_mass_M, apparent_mass_M[, apparent_mass_std_M]`. Optional `series` and `geometry`
//! columns; names are matched without regard to case, and `diameter (mm)` reads as
//! `diameter_mm`. Either heights or added masses may be missing (derived with φ; the report says
//! so). Columns the reader does not know (the DEM's `n`, `wall_friction_M`, ...) are listed in
//! the notes. Every bad row is an error naming `file:line` and the column; duplicate rows and
//! implausible values (a diameter above 1 m, a reading above ten times the added mass, a packing
//! fraction the units cannot give) are warnings naming the line.
//!
//! The parser runs in four steps: [`scan`] (CSV table and comment tokens) → [`header`] (what
//! each column is, in which units) → [`rows`] (one checked reading per line, in σ and M) →
//! [`group`] (series, derived quantities, warnings).

use crate::continuum::{Column, Geometry};
use crate::error::{Error, Result};
use crate::io::csv::{self, Layout, Table};
use crate::units::Grain;
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

/// How to interpret files that do not say everything themselves.
#[derive(Debug, Clone, Copy)]
pub struct ReadOptions {
    /// Geometry for files with no `geometry` column or comment (`--geometry`).
    pub geometry: Option<Geometry>,
    /// Column size in σ for files with no diameter column or comment (`--diameter`).
    pub diameter: Option<f64>,
    /// The grain for lab units (model file `[grain]` or `--grain-diameter-mm/--grain-mass-mg`).
    pub grain: Option<Grain>,
    /// Packing fraction φ used to derive heights from added masses (or the reverse).
    pub phi: f64,
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions {
            geometry: None,
            diameter: None,
            grain: None,
            phi: 0.6,
        }
    }
}

/// One reading: a filling height and the masses, in reduced units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// Filling height h (σ).
    pub height: f64,
    /// Added mass m (M).
    pub added_mass: f64,
    /// Apparent mass m_a read on the scale (M).
    pub apparent_mass: f64,
    /// Standard deviation of m_a (M), when the file has a std column.
    pub std: Option<f64>,
    /// 1-based line in the source file.
    pub line: usize,
}

/// One series: readings from one column (one diameter), possibly several realizations.
#[derive(Debug, Clone)]
pub struct Series {
    /// Series name (from the `series` column, the file name, or `D=<size>`).
    pub name: String,
    /// The column the readings come from.
    pub column: Column,
    /// The readings in file order.
    pub points: Vec<Point>,
    /// The file they come from.
    pub source: String,
    /// Heights were derived from added masses with φ (h = m/(ρA)).
    pub heights_derived: bool,
    /// Added masses were derived from heights with φ (m = ρAh).
    pub masses_derived: bool,
    /// The grain that converted them, when the file was in lab units (mm, g).
    pub grain: Option<Grain>,
}

/// Everything read from the files given to `janssen fit`.
#[derive(Debug, Clone, Default)]
pub struct Readings {
    /// The series, in order of first appearance.
    pub series: Vec<Series>,
    /// First comment line of each file (says "synthetic" or "simulated" for such files).
    pub provenance: Vec<String>,
    /// Things the reader did that the report must mention (derived heights, ignored columns).
    pub notes: Vec<String>,
    /// Suspicious but readable input (`file:line: ...`): duplicate rows, implausible values.
    pub warnings: Vec<String>,
}

impl Readings {
    /// Total number of readings.
    pub fn len(&self) -> usize {
        self.series.iter().map(|s| s.points.len()).sum()
    }
    /// True when there are no readings.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// True when every reading carries a standard deviation (a std column in every file).
    pub fn weighted(&self) -> bool {
        self.has_std()
    }
    /// True when every reading carries a standard deviation.
    pub fn has_std(&self) -> bool {
        !self.is_empty()
            && self
                .series
                .iter()
                .all(|s| s.points.iter().all(|p| p.std.is_some()))
    }
    /// The grain of the lab-unit files, if any file was in lab units (results are then also
    /// shown in mm and g).
    pub fn grain(&self) -> Option<Grain> {
        self.series.iter().find_map(|s| s.grain)
    }
}

/// How to shrink a long series before fitting (`janssen fit --bin N` / `--thin N`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reduce {
    /// Average each run of N consecutive readings of a series (file order): mean height,
    /// added and apparent mass; a std column combines as √(Σ s²)/n.
    Bin(usize),
    /// Keep every N-th reading of a series (the first, the (N+1)-th, ...).
    Thin(usize),
}

impl Reduce {
    /// Checks N ≥ 1.
    pub fn validate(&self) -> Result<()> {
        let (flag, n) = match *self {
            Reduce::Bin(n) => ("--bin", n),
            Reduce::Thin(n) => ("--thin", n),
        };
        if n == 0 {
            return Err(Error::input(
                flag,
                "0 readings per group",
                format!("give N >= 1, e.g. {flag} 100 (1 keeps every reading)"),
            ));
        }
        Ok(())
    }

    /// Applies the reduction to every series and adds a note saying what was done.
    pub fn apply(&self, r: &mut Readings) {
        let before = r.len();
        for ser in &mut r.series {
            ser.points = match *self {
                Reduce::Thin(n) => ser.points.iter().step_by(n.max(1)).copied().collect(),
                Reduce::Bin(n) => ser.points.chunks(n.max(1)).map(mean_point).collect(),
            };
        }
        let what = match *self {
            Reduce::Bin(n) => format!(
                "binned: each {n} consecutive readings of a series averaged into one (mean height, added and apparent mass; a std column combined as √(Σ s²)/n)"
            ),
            Reduce::Thin(n) => format!("thinned: every {n}-th reading of a series kept"),
        };
        r.notes
            .push(format!("readings {what}: {before} → {} readings", r.len()));
    }
}

fn mean_point(g: &[Point]) -> Point {
    let n = g.len() as f64;
    let mean = |f: fn(&Point) -> f64| g.iter().map(f).sum::<f64>() / n;
    let std = if g.iter().all(|p| p.std.is_some()) {
        Some(
            g.iter()
                .map(|p| p.std.unwrap_or(0.0).powi(2))
                .sum::<f64>()
                .sqrt()
                / n,
        )
    } else {
        None
    };
    Point {
        height: mean(|p| p.height),
        added_mass: mean(|p| p.added_mass),
        apparent_mass: mean(|p| p.apparent_mass),
        std,
        line: g[0].line,
    }
}

/// Physical quantity of a header column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Quantity {
    Series,
    Geometry,
    Diameter,
    Height,
    AddedMass,
    ApparentMass,
    ApparentStd,
}

/// Unit system of a header column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Units {
    Lab,
    Reduced,
    None,
}

/// What a canonical (normalized, lower-case) column name is.
fn classify(name: &str) -> Option<(Quantity, Units)> {
    use Quantity::*;
    Some(match name {
        "series" => (Series, Units::None),
        "geometry" => (Geometry, Units::None),
        "diameter_mm" => (Diameter, Units::Lab),
        "diameter_sigma" => (Diameter, Units::Reduced),
        "height_mm" => (Height, Units::Lab),
        "height_sigma" => (Height, Units::Reduced),
        "added_mass_g" => (AddedMass, Units::Lab),
        "added_mass_m" => (AddedMass, Units::Reduced),
        "apparent_mass_g" => (ApparentMass, Units::Lab),
        "apparent_mass_m" => (ApparentMass, Units::Reduced),
        "apparent_mass_std_g" => (ApparentStd, Units::Lab),
        "apparent_mass_std_m" => (ApparentStd, Units::Reduced),
        // names a lab spreadsheet uses for the same columns
        "scale_reading_g" | "scale_g" | "reading_g" | "apparent_g" => (ApparentMass, Units::Lab),
        "std_g" | "sd_g" | "scale_reading_std_g" | "apparent_mass_sd_g" => {
            (ApparentStd, Units::Lab)
        }
        "added_g" | "mass_added_g" | "poured_mass_g" => (AddedMass, Units::Lab),
        "fill_height_mm" | "filling_height_mm" => (Height, Units::Lab),
        "column_diameter_mm" => (Diameter, Units::Lab),
        _ => return None,
    })
}

/// The documented name of a quantity in a unit system (for messages).
fn doc_name(q: Quantity, lab: bool) -> &'static str {
    use Quantity::*;
    match (q, lab) {
        (Series, _) => "series",
        (Geometry, _) => "geometry",
        (Diameter, true) => "diameter_mm",
        (Diameter, false) => "diameter_sigma",
        (Height, true) => "height_mm",
        (Height, false) => "height_sigma",
        (AddedMass, true) => "added_mass_g",
        (AddedMass, false) => "added_mass_M",
        (ApparentMass, true) => "apparent_mass_g",
        (ApparentMass, false) => "apparent_mass_M",
        (ApparentStd, true) => "apparent_mass_std_g",
        (ApparentStd, false) => "apparent_mass_std_M",
    }
}

/// Header names that look like ours but lack a unit: a helpful error instead of "missing column".
const UNITLESS: [(&str, &str); 7] = [
    ("diameter", "diameter_mm or diameter_sigma"),
    ("height", "height_mm or height_sigma"),
    ("added_mass", "added_mass_g or added_mass_M"),
    ("apparent_mass", "apparent_mass_g or apparent_mass_M"),
    (
        "apparent_mass_std",
        "apparent_mass_std_g or apparent_mass_std_M",
    ),
    ("mass", "added_mass_g / apparent_mass_g (or _M)"),
    ("std", "apparent_mass_std_g or apparent_mass_std_M"),
];

/// A column of ours in a unit the reader does not take (`added_mass_kg`, `height_cm`):
/// (unit, how to convert).
fn other_unit(name: &str) -> Option<(&'static str, String)> {
    const UNITS: [(&str, &str, &str, f64); 7] = [
        ("kg", "g", "mass", 1000.0),
        ("mg", "g", "mass", 1e-3),
        ("lb", "g", "mass", 453.59237),
        ("cm", "mm", "length", 10.0),
        ("in", "mm", "length", 25.4),
        ("um", "mm", "length", 1e-3),
        ("µm", "mm", "length", 1e-3),
    ];
    let (stem, unit) = name.rsplit_once('_')?;
    let (u, ours, what, factor) = UNITS.iter().find(|u| u.0 == unit)?;
    let known = [
        "diameter",
        "height",
        "added_mass",
        "apparent_mass",
        "apparent_mass_std",
        "scale_reading",
        "std",
        "mass",
    ];
    known.contains(&stem).then(|| {
        (
            *u,
            format!(
                "convert the {what} to {ours} ({stem}_{ours} = {factor} × {stem}_{u}) and name the column {stem}_{ours}"
            ),
        )
    })
}

/// The header layouts the reader accepts (for the "matches no layout" message).
pub const LAYOUTS: [Layout; 3] = [
    Layout {
        name: "lab units (mm, g)",
        required: &["diameter_mm", "apparent_mass_g"],
        one_of: &["height_mm", "added_mass_g"],
        optional: &["apparent_mass_std_g", "series", "geometry"],
    },
    Layout {
        name: "reduced units (σ, M)",
        required: &["diameter_sigma", "apparent_mass_M"],
        one_of: &["height_sigma", "added_mass_M"],
        optional: &["apparent_mass_std_M", "series", "geometry"],
    },
    Layout {
        name: "2D DEM deposit.csv (size from its '# geometry=slot diameter_sigma=W' comment)",
        required: &["height_sigma", "added_mass_M", "apparent_mass_M"],
        one_of: &[],
        optional: &["n", "wall_friction_M", "kinetic_energy", "steps"],
    },
];

const FORMAT_HINT: &str = "header example: series,diameter_mm,height_mm,added_mass_g,apparent_mass_g[,apparent_mass_std_g] (lab) or diameter_sigma,height_sigma,added_mass_M,apparent_mass_M[,apparent_mass_std_M] (reduced); see data/README.md";

/// Reads several files; series from different files never merge (a name used in two files gets
/// the file stem as prefix).
pub fn read_files(paths: &[PathBuf], opts: &ReadOptions) -> Result<Readings> {
    if paths.is_empty() {
        return Err(Error::input(
            "janssen fit",
            "no readings file given",
            "pass one or more CSV files, e.g. janssen fit data/synthetic-reverse.csv",
        ));
    }
    let mut out = Readings::default();
    for path in paths {
        let r = read_file(path, opts, paths.len() > 1)?;
        for mut s in r.series {
            if out.series.iter().any(|t| t.name == s.name) {
                s.name = format!("{}:{}", stem(path), s.name);
            }
            out.series.push(s);
        }
        out.provenance.extend(r.provenance);
        out.notes.extend(r.notes);
        out.warnings.extend(r.warnings);
    }
    Ok(out)
}

fn stem(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.display().to_string())
}

/// Reads one file. `name_by_file`: without a `series` column, name the series after the file
/// (several files given) rather than after the diameter.
pub fn read_file(path: &Path, opts: &ReadOptions, name_by_file: bool) -> Result<Readings> {
    let bytes = std::fs::read(path).map_err(|e| {
        Error::input(
            path.display().to_string(),
            format!("cannot read readings file: {e}"),
            "check the path (relative paths start from the current folder)",
        )
    })?;
    let origin = path.display().to_string();
    let text = csv::utf8(&bytes, &origin)?;
    let file_stem = if name_by_file { Some(stem(path)) } else { None };
    parse(text, &origin, opts, file_stem.as_deref())
}

/// Parses readings `text` (named `origin` in messages). `file_stem`: series name to use when
/// the file has no `series` column (one series per diameter otherwise).
pub fn parse(
    text: &str,
    origin: &str,
    opts: &ReadOptions,
    file_stem: Option<&str>,
) -> Result<Readings> {
    let scanned = scan(text, origin)?;
    let head = header(&scanned, opts)?;
    let readings = rows(&scanned, &head, opts)?;
    group(&scanned, &head, readings, opts, file_stem)
}

/// Step 1: the CSV table, the provenance line and the `# geometry=… diameter_sigma=…` tokens.
pub struct Scanned {
    /// The table.
    pub table: Table,
    /// First comment line, `origin: text`.
    pub provenance: Option<String>,
    /// `geometry=` from a comment, with its line.
    pub geometry: Option<(Geometry, usize)>,
    /// `diameter_sigma=` from a comment, with its line.
    pub diameter: Option<(f64, usize)>,
}

/// Step 1: reads the CSV and the comment tokens.
pub fn scan(text: &str, origin: &str) -> Result<Scanned> {
    let table = csv::parse(text, origin)?;
    let mut geometry = None;
    let mut diameter = None;
    for c in &table.comments {
        for tok in c.text.split_whitespace() {
            if let Some(v) = tok.strip_prefix("geometry=") {
                let g: Geometry = v.parse().map_err(|_| {
                    Error::input(
                        table.at(c.line),
                        format!("comment gives unknown geometry '{v}'"),
                        "allowed: geometry=cylinder|slot|square",
                    )
                })?;
                geometry = Some((g, c.line));
            } else if let Some(v) = tok.strip_prefix("diameter_sigma=") {
                let d: f64 = v
                    .parse()
                    .ok()
                    .filter(|d: &f64| d.is_finite() && *d > 0.0)
                    .ok_or_else(|| {
                        Error::input(
                            table.at(c.line),
                            format!("comment gives diameter_sigma='{v}', not a number > 0"),
                            "write e.g. # geometry=slot diameter_sigma=10",
                        )
                    })?;
                diameter = Some((d, c.line));
            }
        }
    }
    let provenance = table
        .comments
        .first()
        .map(|c| format!("{origin}: {}", c.text));
    Ok(Scanned {
        table,
        provenance,
        geometry,
        diameter,
    })
}

/// Step 2: what each column is.
pub struct Header {
    cols: BTreeMap<Quantity, (usize, String)>,
    /// The file is in lab units (mm, g).
    pub lab: bool,
    /// The grain converting lab units.
    pub grain: Option<Grain>,
    /// Columns not used (as written).
    pub ignored: Vec<String>,
    /// File-level geometry (comment, else flag).
    pub geometry: Option<Geometry>,
    /// File-level column size in σ (comment, else flag).
    pub diameter: Option<f64>,
}

impl Header {
    fn col(&self, q: Quantity) -> Option<(usize, &str)> {
        self.cols.get(&q).map(|(j, n)| (*j, n.as_str()))
    }
    fn name(&self, q: Quantity) -> String {
        self.col(q)
            .map(|c| c.1.to_string())
            .unwrap_or_else(|| doc_name(q, self.lab).to_string())
    }
}

/// Step 2: classifies the header (duplicates, unit-less names, mixed units, missing columns,
/// the grain for lab units, file-level geometry and size from comments and flags).
pub fn header(s: &Scanned, opts: &ReadOptions) -> Result<Header> {
    let t = &s.table;
    t.require_header(FORMAT_HINT)?;
    let hat = t.header_at();
    let names = t.normalized_header();
    let mut cols: BTreeMap<Quantity, (usize, String, Units)> = BTreeMap::new();
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    let mut ignored = Vec::new();
    for (j, (raw, n)) in t.header.iter().zip(&names).enumerate() {
        if n.is_empty() {
            return Err(Error::input(
                format!("{hat}, column {}", j + 1),
                format!("empty header name; columns seen: {}", t.columns_seen()),
                FORMAT_HINT,
            ));
        }
        if let Some(prev) = seen.insert(n.clone(), j) {
            return Err(Error::input(
                format!("{hat}, column '{raw}'"),
                format!(
                    "duplicated header '{raw}' (columns {} and {})",
                    prev + 1,
                    j + 1
                ),
                "each column name may appear once",
            ));
        }
        match classify(n) {
            Some((q, u)) => {
                if let Some((k, other, _)) = cols.get(&q) {
                    return Err(Error::input(
                        format!("{hat}, column '{raw}'"),
                        format!(
                            "'{raw}' and '{other}' (column {}) give the same quantity",
                            k + 1
                        ),
                        "keep one of them",
                    ));
                }
                cols.insert(q, (j, raw.clone(), u));
            }
            None => {
                if let Some((_, fix)) = UNITLESS.iter().find(|(u, _)| n == u) {
                    return Err(Error::input(
                        format!("{hat}, column '{raw}'"),
                        format!("column '{raw}' has no unit"),
                        format!("write {fix}"),
                    ));
                }
                if let Some((unit, fix)) = other_unit(n) {
                    return Err(Error::input(
                        format!("{hat}, column '{raw}'"),
                        format!("unit '{unit}' is not supported: lab files are in mm and g, reduced files in σ and M"),
                        fix,
                    ));
                }
                ignored.push(raw.clone());
            }
        }
    }
    let lab_col = cols.values().find(|c| c.2 == Units::Lab);
    let red_col = cols.values().find(|c| c.2 == Units::Reduced);
    if let (Some(l), Some(r)) = (lab_col, red_col) {
        return Err(Error::input(
            format!("{hat}, column '{}'", r.1),
            format!(
                "mixed units: '{}' is in lab units (mm, g) but '{}' in reduced units (σ, M)",
                l.1, r.1
            ),
            "use lab units (…_mm, …_g) or reduced units (…_sigma, …_M) for every column",
        ));
    }
    let lab = lab_col.is_some();
    if lab_col.is_none() && red_col.is_none() {
        return Err(t.layout_error(
            &LAYOUTS,
            "the header matches no accepted layout (no column with a known name and unit)",
            FORMAT_HINT,
        ));
    }
    let has = |q: Quantity| cols.contains_key(&q);
    if !has(Quantity::ApparentMass) {
        return Err(t.layout_error(
            &LAYOUTS,
            &format!("missing column '{}'", doc_name(Quantity::ApparentMass, lab)),
            FORMAT_HINT,
        ));
    }
    if !has(Quantity::Height) && !has(Quantity::AddedMass) {
        return Err(t.layout_error(
            &LAYOUTS,
            &format!(
                "missing columns '{}' and '{}': need at least one of them",
                doc_name(Quantity::Height, lab),
                doc_name(Quantity::AddedMass, lab)
            ),
            FORMAT_HINT,
        ));
    }
    let grain = if lab {
        Some(opts.grain.ok_or_else(|| {
            Error::input(
                &hat,
                "readings are in lab units (mm, g) but no grain is known to convert them",
                "give --grain-diameter-mm and --grain-mass-mg, or a --model file with a [grain] section",
            )
        })?)
    } else {
        None
    };
    // File-level geometry and diameter (comment, then flag; they must agree).
    let geometry = match (s.geometry, opts.geometry) {
        (Some((c, line)), Some(f)) if c != f => {
            return Err(Error::input(
                t.at(line),
                format!("comment says geometry={c} but --geometry {f}"),
                "drop --geometry or make it agree with the file",
            ))
        }
        (Some((c, _)), _) => Some(c),
        (None, f) => f,
    };
    let diameter = match (s.diameter, opts.diameter) {
        (Some((c, line)), Some(f)) if (c - f).abs() > 1e-9 * c.max(1.0) => {
            return Err(Error::input(
                t.at(line),
                format!("comment says diameter_sigma={c} but --diameter {f}"),
                "drop --diameter or make it agree with the file",
            ))
        }
        (Some((c, _)), _) => Some(c),
        (None, f) => f,
    };
    if !has(Quantity::Diameter) && diameter.is_none() {
        return Err(Error::input(
            &hat,
            format!(
                "no '{}' column and no '# geometry=… diameter_sigma=…' comment: the column size is unknown; columns seen: {}",
                doc_name(Quantity::Diameter, lab),
                t.columns_seen()
            ),
            "add the column, or pass --diameter SIZE (in σ) or --diameter-mm SIZE",
        ));
    }
    if t.rows.is_empty() {
        return Err(Error::input(
            &hat,
            "the file has a header but no readings",
            FORMAT_HINT,
        ));
    }
    Ok(Header {
        cols: cols.into_iter().map(|(q, (j, n, _))| (q, (j, n))).collect(),
        lab,
        grain,
        ignored,
        geometry,
        diameter,
    })
}

/// Step 3: one checked reading, converted to σ and M.
#[derive(Debug, Clone)]
pub struct RowReading {
    /// 1-based line.
    pub line: usize,
    /// The `series` cell, if the file has that column.
    pub series: Option<String>,
    /// The column.
    pub column: Column,
    /// The reading (height and added mass derived with φ when missing).
    pub point: Point,
    /// Index of the row in the table's `rows` (its fields, for the duplicate check).
    pub row: usize,
}

/// Step 3: every row checked and converted (errors name `file:line, column`).
pub fn rows(s: &Scanned, h: &Header, opts: &ReadOptions) -> Result<Vec<RowReading>> {
    let t = &s.table;
    t.check_field_counts()?;
    let mut out = Vec::with_capacity(t.rows.len());
    let conv_len = |v: f64| h.grain.map(|g| g.mm_to_sigma(v)).unwrap_or(v);
    let conv_mass = |v: f64| h.grain.map(|g| g.g_to_m(v)).unwrap_or(v);
    for (row, r) in t.rows.iter().enumerate() {
        let line = r.line;
        let loc = |name: &str| format!("{}, column '{name}'", t.at(line));
        // A value of quantity q: None when the column is absent; errors name the column.
        let num = |q: Quantity, positive: bool| -> Result<Option<f64>> {
            let Some((j, name)) = h.col(q) else {
                return Ok(None);
            };
            let v = csv::parse_number(&r.fields[j], &loc(name))?;
            if positive && v <= 0.0 {
                return Err(Error::input(
                    loc(name),
                    format!("value {v} must be > 0"),
                    "masses, heights, diameters and std must be positive",
                ));
            }
            if v < 0.0 {
                return Err(Error::input(
                    loc(name),
                    format!("value {v} is negative"),
                    "masses and heights must be >= 0",
                ));
            }
            Ok(Some(v))
        };
        let geometry = match h.col(Quantity::Geometry) {
            Some((j, name)) => r.fields[j].parse::<Geometry>().map_err(|_| {
                Error::input(
                    loc(name),
                    format!("unknown geometry '{}'", r.fields[j]),
                    "allowed: cylinder, slot, square",
                )
            })?,
            None => h.geometry.unwrap_or_default(),
        };
        let size = match num(Quantity::Diameter, true)? {
            Some(d) => conv_len(d),
            None => h.diameter.unwrap_or(f64::NAN),
        };
        let column = Column::new(geometry, size)
            .map_err(|e| Error::input(t.at(line), e.to_string(), "column size must be > 0"))?;
        let rho_a = column.bulk_density(opts.phi) * column.area();
        let height = num(Quantity::Height, false)?.map(conv_len);
        let mass = num(Quantity::AddedMass, true)?.map(conv_mass);
        let ma = num(Quantity::ApparentMass, false)?
            .map(conv_mass)
            .expect("header check guarantees the apparent mass column");
        let std = num(Quantity::ApparentStd, true)?.map(conv_mass);
        let (height, added_mass) = match (height, mass) {
            (Some(hh), Some(m)) => (hh, m),
            (None, Some(m)) => (m / rho_a, m),
            (Some(hh), None) => (hh, rho_a * hh),
            (None, None) => unreachable!("header check guarantees one of them"),
        };
        if height <= 0.0 {
            return Err(Error::input(
                loc(&h.name(Quantity::Height)),
                "height must be > 0 (m_a/m is undefined at h = 0)",
                "drop the empty-column reading or fix the value",
            ));
        }
        let series = match h.col(Quantity::Series) {
            Some((j, name)) => {
                if r.fields[j].is_empty() {
                    return Err(Error::input(
                        loc(name),
                        "empty series name",
                        "give every row a series name",
                    ));
                }
                Some(r.fields[j].clone())
            }
            None => None,
        };
        out.push(RowReading {
            line,
            series,
            column,
            point: Point {
                height,
                added_mass,
                apparent_mass: ma,
                std,
                line,
            },
            row,
        });
    }
    Ok(out)
}

/// Step 4: readings grouped into series (a series is one column), with notes and warnings.
pub fn group(
    s: &Scanned,
    h: &Header,
    rows: Vec<RowReading>,
    opts: &ReadOptions,
    file_stem: Option<&str>,
) -> Result<Readings> {
    let t = &s.table;
    let origin = t.origin.as_str();
    let mut out = Readings::default();
    out.provenance.extend(s.provenance.clone());
    if !h.ignored.is_empty() {
        out.notes.push(format!(
            "{origin}: columns not used by the fit: {}",
            h.ignored.join(", ")
        ));
    }
    let size_name = |c: &Column| match h.grain {
        Some(g) => format!("{}mm", fmt_size(g.sigma_to_mm(c.size))),
        None => fmt_size(c.size),
    };
    let mut order: Vec<String> = Vec::new();
    let mut by_name: BTreeMap<String, Series> = BTreeMap::new();
    // Rows borrowed from the table (no copy of 10⁶ rows); the implied series name is
    // remembered for the last column seen (a logger file is one column).
    let mut first_seen: HashMap<&[String], usize> = HashMap::new();
    let mut last_name: Option<(Column, String)> = None;
    for r in rows {
        warn_row(&mut out.warnings, t, h, &r, &mut first_seen);
        let implied = r.series.is_none();
        let name = match r.series {
            Some(n) => n,
            None if last_name.as_ref().map(|l| l.0 == r.column).unwrap_or(false) => {
                last_name.as_ref().map(|l| l.1.clone()).unwrap_or_default()
            }
            None => match file_stem {
                Some(st) if h.diameter.is_some() && h.col(Quantity::Diameter).is_none() => {
                    st.to_string()
                }
                Some(st) => format!("{st}:D={}", size_name(&r.column)),
                None => format!("D={}", size_name(&r.column)),
            },
        };
        if implied {
            last_name = Some((r.column, name.clone()));
        }
        match by_name.get_mut(&name) {
            Some(ser) => {
                if ser.column != r.column {
                    let dcol = h
                        .col(Quantity::Diameter)
                        .or(h.col(Quantity::Geometry))
                        .map(|c| c.1.to_string())
                        .unwrap_or_else(|| doc_name(Quantity::Diameter, h.lab).into());
                    return Err(Error::input(
                        format!("{}, column '{dcol}'", t.at(r.line)),
                        format!(
                            "series '{name}' changes column: {} {} here, {} {} at line {}",
                            r.column.geometry,
                            size_name(&r.column),
                            ser.column.geometry,
                            size_name(&ser.column),
                            ser.points[0].line
                        ),
                        "one series is one column: give each diameter its own series name",
                    ));
                }
                ser.points.push(r.point);
            }
            None => {
                order.push(name.clone());
                by_name.insert(
                    name.clone(),
                    Series {
                        name,
                        column: r.column,
                        points: vec![r.point],
                        source: origin.to_string(),
                        heights_derived: h.col(Quantity::Height).is_none(),
                        masses_derived: h.col(Quantity::AddedMass).is_none(),
                        grain: h.grain,
                    },
                );
            }
        }
    }
    for n in order {
        let ser = by_name.remove(&n).expect("series recorded");
        if !ser.heights_derived && !ser.masses_derived {
            warn_packing(&mut out.warnings, t, h, &ser);
        }
        out.series.push(ser);
    }
    if h.col(Quantity::Height).is_none() {
        out.notes.push(format!(
            "{origin}: no height column: heights derived from added masses as h = m/(ρA) with φ = {}",
            opts.phi
        ));
    }
    if h.col(Quantity::AddedMass).is_none() {
        out.notes.push(format!(
            "{origin}: no added-mass column: added masses derived from heights as m = ρAh with φ = {}",
            opts.phi
        ));
    }
    Ok(out)
}

/// Largest column a reading may plausibly come from: 1 m.
const MAX_DIAMETER_MM: f64 = 1000.0;

/// Warnings on one row: an exact repeat of an earlier row, a column wider than 1 m or
/// narrower than a grain, a reading above ten times the added mass.
fn warn_row<'t>(
    w: &mut Vec<String>,
    t: &'t Table,
    h: &Header,
    r: &RowReading,
    first_seen: &mut HashMap<&'t [String], usize>,
) {
    let at = t.at(r.line);
    let fields: &'t [String] = &t.rows[r.row].fields;
    if let Some(prev) = first_seen.get(fields) {
        w.push(format!(
            "{at}: same values as line {prev} (duplicate row?); both are used"
        ));
    } else {
        first_seen.insert(fields, r.line);
    }
    let size = r.column.size;
    match h.grain {
        Some(g) if g.sigma_to_mm(size) > MAX_DIAMETER_MM => w.push(format!(
            "{at}: diameter {} mm is above 1 m: is the unit right (mm)?",
            fmt_num(g.sigma_to_mm(size))
        )),
        None if size > 1e4 => w.push(format!(
            "{at}: diameter {} σ is wider than 10⁴ grains: is the unit right (σ)?",
            fmt_num(size)
        )),
        _ => {}
    }
    if size < 1.0 {
        w.push(format!(
            "{at}: the column ({} σ) is narrower than one grain: is the unit right?",
            fmt_size(size)
        ));
    }
    let p = &r.point;
    if p.apparent_mass > 10.0 * p.added_mass {
        let (ma, m, unit) = match h.grain {
            Some(g) => (g.m_to_g(p.apparent_mass), g.m_to_g(p.added_mass), "g"),
            None => (p.apparent_mass, p.added_mass, "M"),
        };
        w.push(format!(
            "{at}: apparent mass {} {unit} is more than ten times the added mass {} {unit}",
            fmt_num(ma),
            fmt_num(m)
        ));
    }
}

/// Warning when heights and added masses imply a packing fraction no grains can have (checked
/// on the fullest reading of a series: a units slip such as kg for g or cm for mm shows here).
fn warn_packing(w: &mut Vec<String>, t: &Table, h: &Header, s: &Series) {
    let Some(p) = s.points.iter().max_by(|a, b| a.height.total_cmp(&b.height)) else {
        return;
    };
    let phi = p.added_mass / (s.column.bulk_density(1.0) * s.column.area() * p.height);
    if !(0.15..=1.05).contains(&phi) {
        w.push(format!(
            "{}: added mass and height give a packing fraction φ = {} for series '{}' (poured grains: about 0.55–0.65){}: are the units right?",
            t.at(p.line),
            fmt_num(phi),
            s.name,
            if h.lab { " (lab units: mm and g, with the grain)" } else { "" }
        ));
    }
}

fn fmt_num(v: f64) -> String {
    if v != 0.0 && (v.abs() >= 1e5 || v.abs() < 1e-3) {
        format!("{v:.3e}")
    } else {
        fmt_size(v)
    }
}

/// A column size for names and messages: at most 3 decimals, no trailing zeros.
pub fn fmt_size(s: f64) -> String {
    crate::io::typed::fmt::size_text(s)
}

/// Seed number at the end of a series name such as `lammps3d_D4_seed3`.
pub fn seed_from_name(name: &str) -> Option<u64> {
    let i = name.rfind("seed")?;
    name[i + 4..].parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opts() -> ReadOptions {
        ReadOptions::default()
    }

    #[test]
    fn reduced_file_groups_by_diameter_and_derives_heights() {
        let t = "# synthetic\ndiameter_sigma,added_mass_M,apparent_mass_M\n8,10,9\n8,20,17\n# mid comment\n16,30,29\n";
        let r = parse(t, "x.csv", &opts(), None).unwrap();
        assert_eq!(r.series.len(), 2);
        assert_eq!(r.series[0].name, "D=8");
        assert!(r.series[0].heights_derived);
        let c = r.series[0].column;
        let h = 10.0 / (c.bulk_density(0.6) * c.area());
        assert!((r.series[0].points[0].height - h).abs() < 1e-12);
        assert_eq!(r.series[1].points[0].line, 6);
        assert_eq!(r.provenance, vec!["x.csv: synthetic".to_string()]);
    }

    #[test]
    fn dem_file_takes_geometry_from_comment() {
        let t = "# janssen deposit: scene=s seed=1 (simulated, 2D DEM)\n# geometry=slot diameter_sigma=10\nn,height_sigma,added_mass_M,apparent_mass_M,wall_friction_M,kinetic_energy,steps\n1,1.0,1,1,0,1e-9,100\n2,1.5,2,1.9,0.1,1e-9,100\n";
        let r = parse(t, "dem.csv", &opts(), None).unwrap();
        assert_eq!(r.series.len(), 1);
        assert_eq!(r.series[0].column.geometry, Geometry::Slot);
        assert_eq!(r.series[0].column.size, 10.0);
        assert!(r.notes[0].contains("wall_friction_M"));
    }

    #[test]
    fn lab_units_need_a_grain_and_convert() {
        let t =
            "series,diameter_mm,height_mm,added_mass_g,apparent_mass_g\nA,49.1,59.4,1.126,1.0\n";
        let e = parse(t, "lab.csv", &opts(), None).unwrap_err();
        assert!(e.to_string().contains("--grain-diameter-mm"), "{e}");
        let o = ReadOptions {
            grain: Some(Grain::PAPER),
            ..opts()
        };
        let r = parse(t, "lab.csv", &o, None).unwrap();
        let p = r.series[0].points[0];
        assert!((p.height - 10.0).abs() < 1e-12);
        assert!((p.added_mass - 10.0).abs() < 1e-9);
        assert_eq!(r.grain(), Some(Grain::PAPER));
    }

    #[test]
    fn spreadsheet_exports_read_as_they_are() {
        let o = ReadOptions {
            grain: Some(Grain::PAPER),
            ..opts()
        };
        // Semicolons, quotes, unit in brackets, BOM, CRLF, a trailing delimiter.
        let t = "\u{feff}\"Diameter (mm)\";\"height (mm)\";added_mass_g;apparent mass [g];\r\n49.1;59.4;1.126;1.0;\r\n";
        let r = parse(t, "x.csv", &o, None).unwrap();
        assert_eq!(r.series[0].name, "D=49.1mm");
        assert!((r.series[0].points[0].height - 10.0).abs() < 1e-12);
        let t = "sep=,\ndiameter_mm,height_mm,added_mass_g,apparent_mass_g\n49.1,59.4,1.126,1.0\n";
        assert_eq!(parse(t, "x.csv", &o, None).unwrap().len(), 1);
    }

    #[test]
    fn lab_spreadsheet_names_read_and_other_units_are_refused_with_the_conversion() {
        let o = ReadOptions {
            grain: Some(Grain::PAPER),
            ..opts()
        };
        let t = "Series;Diameter (mm);Height (mm);Added mass (g);Scale reading (g);Std (g)\nA;49.1;59.4;1.2;1.1;0.05\n";
        let r = parse(t, "x.csv", &o, None).unwrap();
        let p = r.series[0].points[0];
        assert!((p.height - 10.0).abs() < 1e-12);
        assert!((Grain::PAPER.m_to_g(p.apparent_mass) - 1.1).abs() < 1e-12);
        assert!((Grain::PAPER.m_to_g(p.std.unwrap()) - 0.05).abs() < 1e-12);
        for (t, unit) in [
            (
                "diameter_mm,height_mm,added_mass_kg,apparent_mass_kg\n49,1,1,1\n",
                "'kg'",
            ),
            (
                "diameter_mm,height_cm,added_mass_g,apparent_mass_g\n49,1,1,1\n",
                "'cm'",
            ),
        ] {
            let e = parse(t, "x.csv", &o, None).unwrap_err().to_string();
            assert!(
                e.contains(unit) && e.contains("mm and g") && e.contains("convert"),
                "{e}"
            );
        }
    }

    #[test]
    fn binning_averages_runs_of_readings_and_says_so() {
        let t = "diameter_sigma,height_sigma,added_mass_M,apparent_mass_M,apparent_mass_std_M\n8,1,1,1,0.3\n8,2,2,3,0.4\n8,3,3,2,0.1\n";
        let mut r = parse(t, "x.csv", &opts(), None).unwrap();
        Reduce::Bin(2).apply(&mut r);
        let p = &r.series[0].points;
        assert_eq!(p.len(), 2);
        assert_eq!((p[0].height, p[0].apparent_mass), (1.5, 2.0));
        assert!((p[0].std.unwrap() - 0.25).abs() < 1e-15);
        assert_eq!((p[1].height, p[1].std), (3.0, Some(0.1)));
        assert!(r
            .notes
            .iter()
            .any(|n| n.contains("binned") && n.contains("3 → 2")));
        let mut r = parse(t, "x.csv", &opts(), None).unwrap();
        Reduce::Thin(2).apply(&mut r);
        let hs: Vec<f64> = r.series[0].points.iter().map(|p| p.height).collect();
        assert_eq!(hs, vec![1.0, 3.0]);
        assert!(Reduce::Bin(0).validate().is_err());
    }

    #[test]
    fn unknown_header_lists_what_it_saw_and_what_it_accepts() {
        let t = "D;h;m;ma\n8;1;1;1\n";
        let e = parse(t, "h.csv", &opts(), None).unwrap_err().to_string();
        assert!(
            e.starts_with("h.csv:1: the header matches no accepted layout"),
            "{e}"
        );
        assert!(
            e.contains("columns seen: 'D', 'h', 'm', 'ma' — separated by ';'"),
            "{e}"
        );
        assert!(
            e.contains("lab units (mm, g): diameter_mm, apparent_mass_g"),
            "{e}"
        );
        assert!(e.contains("reduced units (σ, M)"), "{e}");
    }

    #[test]
    fn duplicates_and_implausible_values_warn_with_the_line() {
        let o = ReadOptions {
            grain: Some(Grain::PAPER),
            ..opts()
        };
        let t = "series,diameter_mm,height_mm,added_mass_g,apparent_mass_g\nA,49.1,59.4,1.126,1.0\nA,49.1,59.4,1.126,1.0\nB,1e9,59.4,1.126,1e12\n";
        let r = parse(t, "w.csv", &o, None).unwrap();
        let w = r.warnings.join("\n");
        assert!(w.contains("w.csv:3: same values as line 2"), "{w}");
        assert!(
            w.contains("w.csv:4: diameter 1.000e9 mm is above 1 m"),
            "{w}"
        );
        assert!(
            w.contains("w.csv:4: apparent mass 1.000e12 g is more than ten times"),
            "{w}"
        );
        assert!(w.contains("packing fraction"), "{w}");
    }

    #[test]
    fn bad_rows_name_line_and_column() {
        let base = "diameter_sigma,height_sigma,added_mass_M,apparent_mass_M\n8,1,1,1\n";
        let e = parse(&format!("{base}8,2,x,1\n"), "b.csv", &opts(), None).unwrap_err();
        assert!(
            e.to_string().starts_with("b.csv:3, column 'added_mass_M'"),
            "{e}"
        );
        let e = parse(&format!("{base}8,2,2,-1\n"), "b.csv", &opts(), None).unwrap_err();
        assert!(e.to_string().contains("apparent_mass_M"), "{e}");
        let e = parse("", "b.csv", &opts(), None).unwrap_err();
        assert!(e.to_string().contains("empty"), "{e}");
        assert_eq!(e.exit_code(), 2);
    }
}
