//! Small parsers and helpers shared by the subcommands: ranges (one self-describing syntax for
//! heights and diameters: `a,b,c`, `START:STOP:step=S`, `START:STOP:n=N`, `START:STOP:log=N`),
//! `NAME=VALUE` overrides, the grain and lab sizes, and where text goes. Errors name the flag
//! and show the expected form.

use crate::continuum::{Geometry, ModelFile};
use crate::error::{Error, Result};
use crate::units::Grain;

/// The range syntax, for help texts and messages.
pub const RANGE_FORMS: &str =
    "a list 4,8,16, or START:STOP:step=S, START:STOP:n=N (N points) or START:STOP:log=N (N points, geometric)";

/// Parses a range or list in the one syntax of every range flag:
/// `a,b,c` (a list, or one value), `START:STOP:step=S` (START, START+S, … ≤ STOP),
/// `START:STOP:n=N` (N evenly spaced points, ends included) and `START:STOP:log=N` (N
/// geometrically spaced points). A bare `START:STOP:X` is refused: the message shows both
/// readings, so a step is never taken for a count or the reverse.
pub fn parse_range(text: &str, flag: &str) -> Result<Vec<f64>> {
    let bad = |msg: String| {
        Error::input(
            flag,
            format!("bad range '{text}': {msg}"),
            format!("write {RANGE_FORMS}"),
        )
    };
    let num = |s: &str, what: &str| -> Result<f64> {
        let v: f64 = s
            .trim()
            .parse()
            .map_err(|_| bad(format!("{what} '{}' is not a number", s.trim())))?;
        if !v.is_finite() {
            return Err(bad(format!("{what} must be finite")));
        }
        Ok(v)
    };
    if !text.contains(':') {
        let v: Vec<f64> = text
            .split(',')
            .map(|p| num(p, "value"))
            .collect::<Result<_>>()?;
        return Ok(v);
    }
    let parts: Vec<&str> = text.split(':').collect();
    if parts.len() != 3 {
        return Err(bad(
            "expected START:STOP:step=S, START:STOP:n=N or START:STOP:log=N".into(),
        ));
    }
    let a = num(parts[0], "START")?;
    let b = num(parts[1], "STOP")?;
    let third = parts[2].trim();
    let Some((key, val)) = third.split_once('=') else {
        let mut m = format!("say what '{third}' is: {a}:{b}:step={third} (every {third})");
        if third.parse::<usize>().is_ok() {
            m.push_str(&format!(" or {a}:{b}:n={third} ({third} points)"));
        }
        return Err(bad(m));
    };
    match key.trim() {
        "step" => {
            let s = num(val, "step")?;
            if s <= 0.0 {
                return Err(bad("step must be > 0".into()));
            }
            if b < a {
                return Err(bad("STOP must be >= START".into()));
            }
            let n = ((b - a) / s + 1e-9).floor() as usize;
            if n > 10_000_000 {
                return Err(bad("more than 10^7 points".into()));
            }
            Ok((0..=n).map(|i| a + i as f64 * s).collect())
        }
        k @ ("n" | "log") => {
            let n: usize = val
                .trim()
                .parse()
                .map_err(|_| bad(format!("{k}= needs a whole number of points, got '{val}'")))?;
            if n < 2 {
                return Err(bad(format!("{k}=N needs N >= 2")));
            }
            if n > 10_000_000 {
                return Err(bad("more than 10^7 points".into()));
            }
            if b <= a {
                return Err(bad("need START < STOP".into()));
            }
            let log = k == "log";
            if log && a <= 0.0 {
                return Err(bad("log=N needs START > 0".into()));
            }
            Ok((0..n)
                .map(|i| {
                    let t = i as f64 / (n - 1) as f64;
                    if i == 0 {
                        a
                    } else if i == n - 1 {
                        b
                    } else if log {
                        (a.ln() + t * (b.ln() - a.ln())).exp()
                    } else {
                        a + t * (b - a)
                    }
                })
                .collect())
        }
        other => Err(bad(format!("unknown '{other}='; use step=, n= or log="))),
    }
}

/// `--geometry` value, if given.
pub fn parse_geometry(text: Option<&str>) -> Result<Option<Geometry>> {
    text.map(|g| {
        g.parse().map_err(|_| {
            Error::input(
                "--geometry",
                format!("unknown geometry '{g}'"),
                "allowed values: cylinder, slot, square",
            )
        })
    })
    .transpose()
}

/// `--set NAME=VALUE` overrides, in order.
pub fn parse_overrides(sets: &[String]) -> Result<Vec<(String, f64)>> {
    sets.iter().map(|s| parse_assignment(s, "--set")).collect()
}

/// Moves a library error onto a flag: its location becomes `flag` (the library's location,
/// e.g. `parameter 'kappa'`, is kept in brackets when it says more).
pub fn at_flag(e: Error, flag: &str) -> Error {
    match e {
        Error::Input { message, hint, .. } => Error::input(flag, message, hint),
        other => other,
    }
}

/// The grain for lab units: `--grain-diameter-mm` and `--grain-mass-mg` together, else the
/// model file's `[grain]`, else none.
pub fn grain_from(
    diameter_mm: Option<f64>,
    mass_mg: Option<f64>,
    model: Option<&ModelFile>,
) -> Result<Option<Grain>> {
    match (diameter_mm, mass_mg) {
        (Some(d), Some(m)) => {
            if !(d > 0.0 && m > 0.0 && d.is_finite() && m.is_finite()) {
                return Err(Error::input(
                    "--grain-diameter-mm/--grain-mass-mg",
                    "must be > 0",
                    "e.g. --grain-diameter-mm 5.94 --grain-mass-mg 112.6",
                ));
            }
            Ok(Some(Grain {
                diameter_mm: d,
                mass_mg: m,
            }))
        }
        (None, None) => Ok(model.and_then(|m| m.grain)),
        _ => Err(Error::input(
            "--grain-diameter-mm/--grain-mass-mg",
            "give both or neither",
            "e.g. --grain-diameter-mm 5.94 --grain-mass-mg 112.6",
        )),
    }
}

/// A grain that lab sizes need: an input error naming `flag` when there is none.
pub fn need_grain(grain: Option<Grain>, flag: &str) -> Result<Grain> {
    grain.ok_or_else(|| {
        Error::input(
            flag,
            "lab sizes need the grain that sets the units",
            "use a model file with a [grain] section (models/paper-experiment.toml), or give --grain-diameter-mm and --grain-mass-mg",
        )
    })
}

/// Column sizes in σ from a σ flag or an mm flag (exactly one of them), each > 0; returns the
/// sizes and whether they were given in mm.
pub fn sizes_sigma(
    sigma: Option<&str>,
    mm: Option<&str>,
    flags: (&str, &str),
    grain: Option<Grain>,
) -> Result<(Vec<f64>, bool)> {
    let (v, flag, lab) = match (sigma, mm) {
        (Some(s), None) => (parse_range(s, flags.0)?, flags.0, false),
        (None, Some(m)) => (parse_range(m, flags.1)?, flags.1, true),
        (Some(_), Some(_)) => {
            return Err(Error::input(
                format!("{}/{}", flags.0, flags.1),
                "give the sizes in σ or in mm, not both",
                format!("e.g. {} 8 or {} 49.1", flags.0, flags.1),
            ))
        }
        (None, None) => {
            return Err(Error::input(
                format!("{}/{}", flags.0, flags.1),
                "no column size given",
                format!(
                    "give {} (grain diameters σ) or {} (millimetres, with the model's grain)",
                    flags.0, flags.1
                ),
            ))
        }
    };
    if let Some(d) = v.iter().find(|d| **d <= 0.0) {
        return Err(Error::input(
            flag,
            format!("size {d} must be > 0"),
            format!("e.g. {flag} 8"),
        ));
    }
    if lab {
        let g = need_grain(grain, flag)?;
        Ok((v.iter().map(|&d| g.mm_to_sigma(d)).collect(), true))
    } else {
        Ok((v, false))
    }
}

/// Where the text report goes: stdout, unless a data output was sent to stdout (`-`); then to
/// stderr, so the data stay clean. `--quiet` drops chatter ([`Text::chatter`]) but never
/// results ([`Text::result`]).
#[derive(Debug, Clone, Copy)]
pub struct Text {
    /// Results and chatter go to stderr.
    pub to_stderr: bool,
    /// `--quiet`.
    pub quiet: bool,
}

/// Writes `s` to stdout; a closed pipe (`janssen fit … | head`) ends the output quietly
/// instead of panicking as `print!` does.
pub fn print_out(s: &str) {
    use std::io::Write;
    let mut o = std::io::stdout().lock();
    let _ = o.write_all(s.as_bytes()).and_then(|_| o.flush());
}

/// Writes `s` to stderr, ignoring a closed pipe.
pub fn print_err(s: &str) {
    use std::io::Write;
    let _ = std::io::stderr().lock().write_all(s.as_bytes());
}

impl Text {
    /// Prints a result (always).
    pub fn result(&self, s: &str) {
        if self.to_stderr {
            print_err(s);
        } else {
            print_out(s);
        }
    }
    /// Prints chatter ("wrote …"), unless `--quiet`.
    pub fn chatter(&self, s: &str) {
        if !self.quiet {
            self.result(s);
        }
    }
}

/// Legacy (used by `sweep --param` until it moves to [`parse_range`]): parses `START:STOP:STEP` into the points START, START+STEP, … ≤ STOP (inclusive within
/// 1e-9·STEP). Requires STEP > 0 and STOP ≥ START; `flag` names the option in messages.
pub fn parse_step_range(text: &str, flag: &str) -> Result<Vec<f64>> {
    let parts: Vec<&str> = text.split(':').collect();
    let bad = |msg: &str| {
        Error::input(
            flag,
            format!("bad range '{text}': {msg}"),
            "write START:STOP:STEP with numbers, STEP > 0 and STOP >= START, e.g. 0.5:40:0.5",
        )
    };
    if parts.len() != 3 {
        return Err(bad("expected three numbers separated by ':'"));
    }
    let nums: Vec<f64> = parts
        .iter()
        .map(|p| p.trim().parse::<f64>())
        .collect::<std::result::Result<_, _>>()
        .map_err(|_| bad("not a number"))?;
    let (a, b, s) = (nums[0], nums[1], nums[2]);
    if !(a.is_finite() && b.is_finite() && s.is_finite()) {
        return Err(bad("values must be finite"));
    }
    if s <= 0.0 {
        return Err(bad("STEP must be > 0"));
    }
    if b < a {
        return Err(bad("STOP must be >= START"));
    }
    let n = ((b - a) / s + 1e-9).floor() as usize;
    if n > 10_000_000 {
        return Err(bad("more than 10^7 points"));
    }
    Ok((0..=n).map(|i| a + i as f64 * s).collect())
}

/// Legacy (used by `sweep --param` until it moves to [`parse_range`]): parses a list `a,b,c` or `START:STOP:N` (N points, linear, or geometric when `log`).
pub fn parse_list(text: &str, flag: &str, log: bool) -> Result<Vec<f64>> {
    let bad = |msg: &str| {
        Error::input(
            flag,
            format!("bad list '{text}': {msg}"),
            "write comma-separated numbers (4,8,16) or START:STOP:N with N >= 2 (add --log for geometric spacing)",
        )
    };
    if text.contains(':') {
        let parts: Vec<&str> = text.split(':').collect();
        if parts.len() != 3 {
            return Err(bad("expected START:STOP:N"));
        }
        let a: f64 = parts[0]
            .trim()
            .parse()
            .map_err(|_| bad("START is not a number"))?;
        let b: f64 = parts[1]
            .trim()
            .parse()
            .map_err(|_| bad("STOP is not a number"))?;
        let n: usize = parts[2]
            .trim()
            .parse()
            .map_err(|_| bad("N is not a whole number"))?;
        if n < 2 {
            return Err(bad("N must be >= 2"));
        }
        if !(a.is_finite() && b.is_finite()) || b <= a {
            return Err(bad("need finite START < STOP"));
        }
        if log && a <= 0.0 {
            return Err(bad("--log needs START > 0"));
        }
        Ok((0..n)
            .map(|i| {
                let t = i as f64 / (n - 1) as f64;
                if i == 0 {
                    a
                } else if i == n - 1 {
                    b
                } else if log {
                    (a.ln() + t * (b.ln() - a.ln())).exp()
                } else {
                    a + t * (b - a)
                }
            })
            .collect())
    } else {
        let v: Vec<f64> = text
            .split(',')
            .map(|p| p.trim().parse::<f64>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| bad("not a number"))?;
        if v.is_empty() || v.iter().any(|x| !x.is_finite()) {
            return Err(bad("values must be finite numbers"));
        }
        Ok(v)
    }
}

/// Parses `NAME=VALUE` with a numeric value.
pub fn parse_assignment(text: &str, flag: &str) -> Result<(String, f64)> {
    let (name, value) = text.split_once('=').ok_or_else(|| {
        Error::input(
            flag,
            format!("'{text}' is not NAME=VALUE"),
            "write e.g. --set xi=5.6",
        )
    })?;
    let v: f64 = value.trim().parse().map_err(|_| {
        Error::input(
            flag,
            format!("value of '{name}' is not a number: '{value}'"),
            "write e.g. --set xi=5.6",
        )
    })?;
    Ok((name.trim().to_string(), v))
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn one_range_syntax() {
        assert_eq!(
            parse_range("0.5:2:step=0.5", "--heights").unwrap(),
            vec![0.5, 1.0, 1.5, 2.0]
        );
        let l = parse_range("10:1000:log=3", "--diameters").unwrap();
        assert!((l[1] - 100.0).abs() < 1e-9);
        assert_eq!(
            parse_range("0:10:n=3", "--d").unwrap(),
            vec![0.0, 5.0, 10.0]
        );
        assert_eq!(parse_range("4,8", "--d").unwrap(), vec![4.0, 8.0]);
        assert_eq!(parse_range("8", "--d").unwrap(), vec![8.0]);
        let e = parse_range("1:10:1", "--heights").unwrap_err().to_string();
        assert!(e.contains("1:10:step=1") && e.contains("1:10:n=1"), "{e}");
        for bad in [
            "1:0:step=1",
            "0:1:step=0",
            "0:1",
            "1:10:n=1",
            "0:10:log=3",
            "4,x",
            "1:2:k=3",
        ] {
            assert!(parse_range(bad, "--d").is_err(), "{bad}");
        }
    }

    #[test]
    fn ranges_and_lists() {
        let r = parse_step_range("0.5:2:0.5", "--heights").unwrap();
        assert_eq!(r, vec![0.5, 1.0, 1.5, 2.0]);
        assert!(parse_step_range("1:0:1", "--heights").is_err());
        assert!(parse_step_range("0:1:0", "--heights").is_err());
        assert!(parse_step_range("0:1", "--heights").is_err());
        let l = parse_list("10:1000:3", "--diameters", true).unwrap();
        assert!((l[1] - 100.0).abs() < 1e-9);
        assert_eq!(
            parse_list("4,8", "--diameters", false).unwrap(),
            vec![4.0, 8.0]
        );
        assert!(parse_list("4,x", "--diameters", false).is_err());
        assert_eq!(
            parse_assignment("xi=2", "--set").unwrap(),
            ("xi".into(), 2.0)
        );
    }
}
