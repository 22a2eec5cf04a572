//! Parsers of ranges and assignments shared by the library and the subcommands: one
//! self-describing syntax for heights and diameters (`a,b,c`, `START:STOP:step=S`,
//! `START:STOP:n=N`, `START:STOP:log=N`), the older `START:STOP:STEP` / `START:STOP:N` forms
//! where a flag documents them, and `NAME=VALUE`. Errors name the flag and show the form.

use crate::error::{Error, Result};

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
