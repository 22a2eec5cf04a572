//! Small parsers and helpers shared by the subcommands: ranges (one self-describing syntax for
//! heights and diameters: `a,b,c`, `START:STOP:step=S`, `START:STOP:n=N`, `START:STOP:log=N`),
//! `NAME=VALUE` overrides, the grain and lab sizes, and where text goes. Errors name the flag
//! and show the expected form.

use janssen::continuum::ModelFile;
use janssen::error::{Error, Result};
pub use janssen::ranges::{parse_assignment, parse_range, parse_step_range, RANGE_FORMS};
use janssen::units::Grain;

/// `--set NAME=VALUE` overrides, in order.
pub fn parse_overrides(sets: &[String]) -> Result<Vec<(String, f64)>> {
    sets.iter().map(|s| parse_assignment(s, "--set")).collect()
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

#[cfg(test)]
mod tests {
    use super::*;
    use janssen::ranges::parse_list;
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
