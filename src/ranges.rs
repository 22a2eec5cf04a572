//! Small parsers shared by the subcommands: ranges `START:STOP:STEP`, lists `a,b,c` or
//! `START:STOP:N`, and `NAME=VALUE` overrides. Errors name the flag and show the expected form.

use crate::error::{Error, Result};

/// Parses `START:STOP:STEP` into the points START, START+STEP, … ≤ STOP (inclusive within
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

/// Parses a list `a,b,c` or `START:STOP:N` (N points, linear, or geometric when `log`).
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
