//! The readings reader: scale readings (lab or reduced units), the 2D DEM per-insertion CSV and
//! the LAMMPS ingest CSV, all into [`Series`] in reduced units (σ = M = g = 1).
//!
//! Format (README "Fitting readings"): CSV with a header whose names carry units, `#` comment
//! lines anywhere, blank lines ignored. Lab units: `series, diameter_mm, height_mm,
//! added_mass_g, apparent_mass_g[, apparent_mass_std_g]`; reduced units: `diameter_sigma,
//! height_sigma, added_mass_M, apparent_mass_M[, apparent_mass_std_M]`. Optional `series` and
//! `geometry` columns. Either heights or added masses may be missing (derived with φ; the report
//! says so). Columns the reader does not know (the DEM's `n`, `wall_friction_M`, ...) are listed
//! in the notes and not used. Every bad row is an error naming `file:line` and the column.

use crate::continuum::{Column, Geometry};
use crate::error::{Error, Result};
use crate::units::Grain;
use std::collections::BTreeMap;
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
    /// True when every reading carries a standard deviation (weighted least squares).
    pub fn weighted(&self) -> bool {
        !self.is_empty()
            && self
                .series
                .iter()
                .all(|s| s.points.iter().all(|p| p.std.is_some()))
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

fn classify(name: &str) -> Option<(Quantity, Units)> {
    use Quantity::*;
    Some(match name.to_ascii_lowercase().as_str() {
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
        _ => return None,
    })
}

/// Header names that look like ours but lack a unit: a helpful error instead of "missing column".
const UNITLESS: [(&str, &str); 6] = [
    ("diameter", "diameter_mm or diameter_sigma"),
    ("height", "height_mm or height_sigma"),
    ("added_mass", "added_mass_g or added_mass_M"),
    ("apparent_mass", "apparent_mass_g or apparent_mass_M"),
    (
        "apparent_mass_std",
        "apparent_mass_std_g or apparent_mass_std_M",
    ),
    ("mass", "added_mass_g / apparent_mass_g (or _M)"),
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
    let text = std::fs::read_to_string(path).map_err(|e| {
        Error::input(
            path.display().to_string(),
            format!("cannot read readings file: {e}"),
            "check the path (run from the repository root, or give an absolute path)",
        )
    })?;
    let file_stem = if name_by_file { Some(stem(path)) } else { None };
    parse(
        &text,
        &path.display().to_string(),
        opts,
        file_stem.as_deref(),
    )
}

/// Parses readings `text` (named `origin` in messages). `file_stem`: series name to use when
/// the file has no `series` column (one series per diameter otherwise).
pub fn parse(
    text: &str,
    origin: &str,
    opts: &ReadOptions,
    file_stem: Option<&str>,
) -> Result<Readings> {
    let at = |line: usize| format!("{origin}:{line}");
    let mut out = Readings::default();
    let mut comment_geometry: Option<(Geometry, usize)> = None;
    let mut comment_diameter: Option<(f64, usize)> = None;
    let mut header: Option<(Vec<String>, usize)> = None;
    let mut rows: Vec<(usize, Vec<String>)> = Vec::new();
    let mut first_comment = true;

    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let t = raw.trim();
        if t.is_empty() {
            continue;
        }
        if let Some(c) = t.strip_prefix('#') {
            let c = c.trim();
            if first_comment {
                out.provenance.push(format!("{origin}: {c}"));
                first_comment = false;
            }
            for tok in c.split_whitespace() {
                if let Some(v) = tok.strip_prefix("geometry=") {
                    let g: Geometry = v.parse().map_err(|_| {
                        Error::input(
                            at(line),
                            format!("comment gives unknown geometry '{v}'"),
                            "allowed: geometry=cylinder|slot|square",
                        )
                    })?;
                    comment_geometry = Some((g, line));
                } else if let Some(v) = tok.strip_prefix("diameter_sigma=") {
                    let d: f64 = v
                        .parse()
                        .ok()
                        .filter(|d: &f64| d.is_finite() && *d > 0.0)
                        .ok_or_else(|| {
                            Error::input(
                                at(line),
                                format!("comment gives diameter_sigma='{v}', not a number > 0"),
                                "write e.g. # geometry=slot diameter_sigma=10",
                            )
                        })?;
                    comment_diameter = Some((d, line));
                }
            }
            continue;
        }
        let cells: Vec<String> = t.split(',').map(|c| c.trim().to_string()).collect();
        if header.is_none() {
            header = Some((cells, line));
        } else {
            rows.push((line, cells));
        }
    }

    let (names, hline) = header.ok_or_else(|| {
        Error::input(
            at(text.lines().count().max(1)),
            "empty file: no header and no readings",
            FORMAT_HINT,
        )
    })?;

    // Header: classify every column, refuse duplicates, unit-less names and mixed units.
    let mut cols: BTreeMap<Quantity, (usize, Units, String)> = BTreeMap::new();
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    let mut ignored = Vec::new();
    for (j, n) in names.iter().enumerate() {
        if n.is_empty() {
            return Err(Error::input(
                format!("{}, column {}", at(hline), j + 1),
                "empty header name",
                FORMAT_HINT,
            ));
        }
        if let Some(prev) = seen.insert(n.to_ascii_lowercase(), j) {
            return Err(Error::input(
                format!("{}, column '{n}'", at(hline)),
                format!(
                    "duplicated header '{n}' (columns {} and {})",
                    prev + 1,
                    j + 1
                ),
                "each column name may appear once",
            ));
        }
        match classify(n) {
            Some((q, u)) => {
                if let Some((k, _, other)) = cols.get(&q) {
                    return Err(Error::input(
                        format!("{}, column '{n}'", at(hline)),
                        format!(
                            "'{n}' and '{other}' (column {}) give the same quantity",
                            k + 1
                        ),
                        "keep one of them",
                    ));
                }
                cols.insert(q, (j, u, n.clone()));
            }
            None => {
                if let Some((_, fix)) = UNITLESS.iter().find(|(u, _)| n.eq_ignore_ascii_case(u)) {
                    return Err(Error::input(
                        format!("{}, column '{n}'", at(hline)),
                        format!("column '{n}' has no unit"),
                        format!("write {fix}"),
                    ));
                }
                ignored.push(n.clone());
            }
        }
    }
    let units: Vec<(Units, &String)> = cols
        .values()
        .filter(|(_, u, _)| *u != Units::None)
        .map(|(_, u, n)| (*u, n))
        .collect();
    let lab = units.iter().any(|(u, _)| *u == Units::Lab);
    if let (Some(l), Some(r)) = (
        units.iter().find(|(u, _)| *u == Units::Lab),
        units.iter().find(|(u, _)| *u == Units::Reduced),
    ) {
        return Err(Error::input(
            format!("{}, column '{}'", at(hline), r.1),
            format!(
                "mixed units: '{}' is in lab units (mm, g) but '{}' in reduced units (σ, M)",
                l.1, r.1
            ),
            "use lab units (…_mm, …_g) or reduced units (…_sigma, …_M) for every column",
        ));
    }
    let suffix = |q: &str| {
        if lab {
            match q {
                "d" => "diameter_mm",
                "h" => "height_mm",
                "m" => "added_mass_g",
                _ => "apparent_mass_g",
            }
        } else {
            match q {
                "d" => "diameter_sigma",
                "h" => "height_sigma",
                "m" => "added_mass_M",
                _ => "apparent_mass_M",
            }
        }
    };
    if !cols.contains_key(&Quantity::ApparentMass) {
        return Err(Error::input(
            at(hline),
            format!("missing column '{}'", suffix("ma")),
            FORMAT_HINT,
        ));
    }
    if !cols.contains_key(&Quantity::Height) && !cols.contains_key(&Quantity::AddedMass) {
        return Err(Error::input(
            at(hline),
            format!(
                "missing columns '{}' and '{}': need at least one of them",
                suffix("h"),
                suffix("m")
            ),
            FORMAT_HINT,
        ));
    }
    let grain = if lab {
        Some(opts.grain.ok_or_else(|| {
            Error::input(
                at(hline),
                "readings are in lab units (mm, g) but no grain is known to convert them",
                "give --grain-diameter-mm and --grain-mass-mg, or a --model file with a [grain] section",
            )
        })?)
    } else {
        None
    };
    if !ignored.is_empty() {
        out.notes.push(format!(
            "{origin}: columns not used by the fit: {}",
            ignored.join(", ")
        ));
    }

    // File-level geometry and diameter (comment, then flag; they must agree).
    let file_geometry = match (comment_geometry, opts.geometry) {
        (Some((c, line)), Some(f)) if c != f => {
            return Err(Error::input(
                at(line),
                format!("comment says geometry={c} but --geometry {f}"),
                "drop --geometry or make it agree with the file",
            ))
        }
        (Some((c, _)), _) => Some(c),
        (None, f) => f,
    };
    let file_diameter = match (comment_diameter, opts.diameter) {
        (Some((c, line)), Some(f)) if (c - f).abs() > 1e-9 * c.max(1.0) => {
            return Err(Error::input(
                at(line),
                format!("comment says diameter_sigma={c} but --diameter {f}"),
                "drop --diameter or make it agree with the file",
            ))
        }
        (Some((c, _)), _) => Some(c),
        (None, f) => f,
    };
    if !cols.contains_key(&Quantity::Diameter) && file_diameter.is_none() {
        return Err(Error::input(
            at(hline),
            format!(
                "no '{}' column and no '# geometry=… diameter_sigma=…' comment: the column size is unknown",
                suffix("d")
            ),
            "add the column, or pass --diameter SIZE (in σ)",
        ));
    }
    if rows.is_empty() {
        return Err(Error::input(
            at(hline),
            "the file has a header but no readings",
            FORMAT_HINT,
        ));
    }

    let ncols = names.len();
    let mut order: Vec<String> = Vec::new();
    let mut by_name: BTreeMap<String, Series> = BTreeMap::new();
    let mut any_height_derived = false;
    let mut any_mass_derived = false;
    for (line, cells) in rows {
        if cells.len() != ncols {
            return Err(Error::input(
                at(line),
                format!(
                    "expected {ncols} fields as in the header (line {hline}), found {}",
                    cells.len()
                ),
                "every row needs one value per header column, separated by commas",
            ));
        }
        let num =
            |q: Quantity, min_excl: Option<f64>, min_incl: Option<f64>| -> Result<Option<f64>> {
                let Some((j, _, name)) = cols.get(&q) else {
                    return Ok(None);
                };
                let cell = &cells[*j];
                let loc = format!("{}, column '{name}'", at(line));
                if cell.is_empty() {
                    return Err(Error::input(
                        loc,
                        "empty value",
                        "every reading needs a number here",
                    ));
                }
                let v: f64 = cell.parse().map_err(|_| {
                    Error::input(
                        loc.clone(),
                        format!("'{cell}' is not a number"),
                        "write a decimal number, e.g. 12.5",
                    )
                })?;
                if !v.is_finite() {
                    return Err(Error::input(
                        loc,
                        format!("'{cell}' is not a finite number"),
                        "NaN and infinities are not readings; remove the row or fix the value",
                    ));
                }
                if let Some(m) = min_excl {
                    if v <= m {
                        return Err(Error::input(
                            loc,
                            format!("value {v} must be > {m}"),
                            "masses, heights, diameters and std must be positive",
                        ));
                    }
                }
                if let Some(m) = min_incl {
                    if v < m {
                        return Err(Error::input(
                            loc,
                            format!("value {v} is negative"),
                            "masses must be >= 0",
                        ));
                    }
                }
                Ok(Some(v))
            };
        let geometry = match cols.get(&Quantity::Geometry) {
            Some((j, _, name)) => cells[*j].parse::<Geometry>().map_err(|_| {
                Error::input(
                    format!("{}, column '{name}'", at(line)),
                    format!("unknown geometry '{}'", cells[*j]),
                    "allowed: cylinder, slot, square",
                )
            })?,
            None => file_geometry.unwrap_or_default(),
        };
        let conv_len = |v: f64| grain.map(|g| g.mm_to_sigma(v)).unwrap_or(v);
        let conv_mass = |v: f64| grain.map(|g| g.g_to_m(v)).unwrap_or(v);
        let size = match num(Quantity::Diameter, Some(0.0), None)? {
            Some(d) => conv_len(d),
            None => file_diameter.unwrap_or(f64::NAN),
        };
        let column = Column::new(geometry, size)
            .map_err(|e| Error::input(at(line), e.to_string(), "column size must be > 0"))?;
        let rho_a = column.bulk_density(opts.phi) * column.area();
        let h = num(Quantity::Height, None, Some(0.0))?.map(conv_len);
        let m = num(Quantity::AddedMass, Some(0.0), None)?.map(conv_mass);
        let ma = conv_mass(num(Quantity::ApparentMass, None, Some(0.0))?.unwrap_or(f64::NAN));
        let std = num(Quantity::ApparentStd, Some(0.0), None)?.map(conv_mass);
        let (height, added_mass) = match (h, m) {
            (Some(h), Some(m)) => (h, m),
            (None, Some(m)) => {
                any_height_derived = true;
                (m / rho_a, m)
            }
            (Some(h), None) => {
                any_mass_derived = true;
                (h, rho_a * h)
            }
            (None, None) => unreachable!("header check guarantees one of them"),
        };
        if height <= 0.0 {
            let name = cols
                .get(&Quantity::Height)
                .map(|c| c.2.clone())
                .unwrap_or_else(|| suffix("h").into());
            return Err(Error::input(
                format!("{}, column '{name}'", at(line)),
                "height must be > 0 (m_a/m is undefined at h = 0)",
                "drop the empty-column reading or fix the value",
            ));
        }
        let name = match cols.get(&Quantity::Series) {
            Some((j, _, sname)) => {
                if cells[*j].is_empty() {
                    return Err(Error::input(
                        format!("{}, column '{sname}'", at(line)),
                        "empty series name",
                        "give every row a series name",
                    ));
                }
                cells[*j].clone()
            }
            None => match file_stem {
                Some(s) if file_diameter.is_some() && !cols.contains_key(&Quantity::Diameter) => {
                    s.to_string()
                }
                Some(s) => format!("{s}:D={}", fmt_size(size)),
                None => format!("D={}", fmt_size(size)),
            },
        };
        let point = Point {
            height,
            added_mass,
            apparent_mass: ma,
            std,
            line,
        };
        match by_name.get_mut(&name) {
            Some(s) => {
                if s.column != column {
                    let dcol = cols
                        .get(&Quantity::Diameter)
                        .or(cols.get(&Quantity::Geometry))
                        .map(|c| c.2.clone())
                        .unwrap_or_else(|| suffix("d").into());
                    return Err(Error::input(
                        format!("{}, column '{dcol}'", at(line)),
                        format!(
                            "series '{name}' changes column: {} {} here, {} {} at line {}",
                            column.geometry,
                            fmt_size(column.size),
                            s.column.geometry,
                            fmt_size(s.column.size),
                            s.points[0].line
                        ),
                        "one series is one column: give each diameter its own series name",
                    ));
                }
                s.points.push(point);
            }
            None => {
                order.push(name.clone());
                by_name.insert(
                    name.clone(),
                    Series {
                        name,
                        column,
                        points: vec![point],
                        source: origin.to_string(),
                        heights_derived: false,
                        masses_derived: false,
                    },
                );
            }
        }
    }
    if cols.contains_key(&Quantity::ApparentStd) {
        // A std column must be complete (checked per row above); nothing to do.
    }
    for n in order {
        let mut s = by_name.remove(&n).expect("series recorded");
        s.heights_derived = any_height_derived;
        s.masses_derived = any_mass_derived;
        out.series.push(s);
    }
    if any_height_derived {
        out.notes.push(format!(
            "{origin}: no height column: heights derived from added masses as h = m/(ρA) with φ = {}",
            opts.phi
        ));
    }
    if any_mass_derived {
        out.notes.push(format!(
            "{origin}: no added-mass column: added masses derived from heights as m = ρAh with φ = {}",
            opts.phi
        ));
    }
    Ok(out)
}

/// A column size for names and messages: at most 3 decimals, no trailing zeros.
pub fn fmt_size(s: f64) -> String {
    let t = format!("{s:.3}");
    t.trim_end_matches('0').trim_end_matches('.').to_string()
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
