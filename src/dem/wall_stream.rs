//! The wall force by depth, streamed through a deposition (`[output] wall_stream`): after every
//! relaxation, the side-wall contacts of the record are binned by depth below the pile top
//! (1σ bins) and one row per occupied bin is appended to `fw_bins.csv` (contacts, Σ f_t,up,
//! Σ f_t,up², Σ f_n). At the end of the run `fw_stream.csv` sums the bins of the settled
//! records over all insertions and fill heights: ⟨F_w⟩ by depth with the number of contacts
//! behind it, the quantity the continuum model's F_c comes from. [`fw_stream`] does the same
//! over a fill-height window for any run's `fw_bins.csv`.
//!
//! With `[output] wall_track_every = K > 0`, `wall_track.csv` also gets every side-wall
//! contact of the grains whose index is a multiple of K, after every relaxation: one grain's
//! wall force as it is buried.

use crate::dem::dim::Dim;
use crate::dem::protocols::deposit::InsertionRecord;
use crate::error::{Error, Result};
use crate::io::typed;
use crate::stats::Moments;
use std::path::Path;

/// Column line of `fw_bins.csv`.
pub const BINS_COLUMNS: &str =
    "n,height_sigma,settled,depth_lo,depth_hi,contacts,sum_ft_up,sum_ft_up_sq,sum_fn";

/// Column line of `wall_track.csv`.
pub const TRACK_COLUMNS: &str = "n,height_sigma,settled,id,z,depth,fn,ft_up";

/// Header of `fw_bins.csv` (after the run's own header lines).
pub fn bins_head(header: &str) -> String {
    format!(
        "{header}# simulated: side-wall contacts of every record binned by depth below the pile top (1 sigma bins, depth = top - grain centre); ft_up = vertical friction of the wall on the grain [Mg], positive = up (supportive); fn = normal force magnitude [Mg]; one row per occupied bin\n{BINS_COLUMNS}\n"
    )
}

/// Header of `wall_track.csv`.
pub fn track_head(header: &str, every: usize) -> String {
    format!(
        "{header}# simulated: every side-wall contact of the grains with index divisible by {every}, after every relaxation; depth = pile top - grain centre [sigma]; ft_up = vertical friction of the wall on the grain [Mg], positive = up; fn [Mg]\n{TRACK_COLUMNS}\n"
    )
}

/// The `fw_bins.csv` rows of one record.
pub fn bins_rows<D: Dim>(rec: &InsertionRecord<D>) -> Vec<String> {
    let nb = rec
        .wall_contacts
        .iter()
        .map(|c| c.depth.max(0.0).floor() as usize + 1)
        .max()
        .unwrap_or(0);
    let mut acc = vec![(0usize, 0.0f64, 0.0f64, 0.0f64); nb];
    for c in &rec.wall_contacts {
        let b = &mut acc[c.depth.max(0.0).floor() as usize];
        b.0 += 1;
        b.1 += c.f_t;
        b.2 += c.f_t * c.f_t;
        b.3 += c.f_n;
    }
    acc.iter()
        .enumerate()
        .filter(|(_, b)| b.0 > 0)
        .map(|(k, b)| {
            let row = FwBinsRow {
                n: rec.n,
                height: rec.height,
                settled: rec.relax.converged as u8,
                depth_lo: k,
                depth_hi: k + 1,
                contacts: b.0 as u64,
                sum_ft_up: b.1,
                sum_ft_up_sq: b.2,
                sum_fn: b.3,
            };
            typed::csv_line(&row).unwrap_or_default()
        })
        .collect()
}

/// The `wall_track.csv` rows of one record.
pub fn track_rows<D: Dim>(rec: &InsertionRecord<D>, every: usize) -> Vec<String> {
    if every == 0 {
        return vec![];
    }
    rec.wall_contacts
        .iter()
        .filter(|c| c.disk % every == 0)
        .map(|c| {
            let row = TrackRow {
                n: rec.n,
                height: rec.height,
                settled: rec.relax.converged as u8,
                id: c.disk,
                z: c.pos[D::UP],
                depth: c.depth,
                f_n: c.f_n,
                ft_up: c.f_t,
            };
            typed::csv_line(&row).unwrap_or_default()
        })
        .collect()
}

pub use crate::dem::run_files::wall_stream::{FwBin, FwBinsRow, TrackRow};

/// A fill-height window `[lo, hi)` \[σ\] of the records summed by [`fw_stream`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// Lowest fill height.
    pub lo: f64,
    /// Fill heights below this one.
    pub hi: f64,
}

impl Window {
    /// Every fill height.
    pub const ALL: Window = Window {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };
}

/// Sums `fw_bins.csv` text over the settled records whose fill height is in `window`.
/// `origin` names the file in errors.
pub fn fw_stream(text: &str, origin: &str, window: Window) -> Result<Vec<FwBin>> {
    // the columns say which file this is
    if let Some((k, line)) = text
        .lines()
        .enumerate()
        .find(|(_, l)| !l.starts_with('#') && !l.trim().is_empty())
    {
        if line != BINS_COLUMNS {
            return Err(Error::input(
                format!("{origin}:{}", k + 1),
                format!("expected the columns {BINS_COLUMNS}, found {line}"),
                "give the fw_bins.csv of a run made with [output] wall_stream = true",
            ));
        }
    }
    let rows: Vec<FwBinsRow> = typed::parse_csv(
        text,
        origin,
        "the file is damaged: rerun the run or restore it from git",
    )?;
    // per depth bin: the contacts' one-pass sums, the records, Σ f_n
    let mut acc: Vec<(Moments, u64, f64)> = vec![];
    for r in rows {
        if r.settled != 1 || r.height < window.lo || r.height >= window.hi {
            continue;
        }
        let b = r.depth_lo;
        if acc.len() <= b {
            acc.resize(b + 1, Default::default());
        }
        let a = &mut acc[b];
        a.0.n += r.contacts;
        a.0.sum += r.sum_ft_up;
        a.0.sum_sq += r.sum_ft_up_sq;
        a.1 += 1;
        a.2 += r.sum_fn;
    }
    Ok(acc
        .iter()
        .enumerate()
        .filter(|(_, a)| a.0.n > 0)
        .map(|(b, a)| FwBin {
            depth_lo: b as f64,
            depth_hi: b as f64 + 1.0,
            contacts: a.0.n,
            records: a.1,
            fw_mean: a.0.mean(),
            fw_sd: a.0.sd().unwrap_or(f64::NAN),
            fn_mean: a.2 / a.0.n as f64,
        })
        .collect())
}

/// `fw_stream.csv` text of [`fw_stream`]'s bins.
pub fn fw_stream_csv(bins: &[FwBin], what: &str, window: Window) -> String {
    let mut t = format!(
        "# simulated: {what}; side-wall friction by depth, summed over the settled records with fill height in [{}, {}) sigma; fw_mean = <ft_up> per contact [Mg] (positive = up, supportive); fw_sd = its s.d. over the contacts (records of one run are correlated: use the seed-to-seed scatter as the error)\ndepth_lo,depth_hi,contacts,records,fw_mean,fw_sd,fn_mean\n",
        window.lo, window.hi
    );
    for b in bins {
        t.push_str(&typed::csv_line(b).unwrap_or_default());
        t.push('\n');
    }
    t
}

/// Reads a run folder's `fw_bins.csv` and sums it ([`fw_stream`]).
pub fn fw_stream_of_run(dir: &Path, window: Window) -> Result<Vec<FwBin>> {
    let p = dir.join("fw_bins.csv");
    let text = std::fs::read_to_string(&p).map_err(|e| Error::io(&p, e))?;
    fw_stream(&text, &p.display().to_string(), window)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(rows: &[&str]) -> String {
        format!("# head\n{BINS_COLUMNS}\n{}\n", rows.join("\n"))
    }

    #[test]
    fn sums_settled_records_in_the_window_by_hand() {
        // bin 0: settled records at h = 5 (2 contacts, f = 1, 3) and h = 7 (1 contact, f = -1);
        // an unsettled record (f = 100) is left out
        let t = text(&[
            "1,5.0,1,0,1,2,4.0,10.0,6.0",
            "2,6.0,0,0,1,1,100.0,10000.0,1.0",
            "3,7.0,1,0,1,1,-1.0,1.0,2.0",
            "3,7.0,1,2,3,1,0.5,0.25,1.0",
        ]);
        let b = fw_stream(&t, "t", Window::ALL).unwrap();
        assert_eq!(b.len(), 2);
        assert_eq!((b[0].contacts, b[0].records), (3, 2));
        assert!((b[0].fw_mean - 1.0).abs() < 1e-15);
        // values 1, 3, -1: sample s.d. = 2
        assert!((b[0].fw_sd - 2.0).abs() < 1e-12, "{}", b[0].fw_sd);
        assert!((b[0].fn_mean - 8.0 / 3.0).abs() < 1e-12);
        assert_eq!((b[1].depth_lo, b[1].depth_hi, b[1].contacts), (2.0, 3.0, 1));
        assert!(b[1].fw_sd.is_nan(), "one contact has no s.d.");
        // the window [6, 8) keeps only the record at h = 7
        let w = fw_stream(&t, "t", Window { lo: 6.0, hi: 8.0 }).unwrap();
        assert_eq!(w[0].contacts, 1);
        assert!((w[0].fw_mean + 1.0).abs() < 1e-15);
    }

    #[test]
    fn the_structs_write_the_files_columns() {
        let h = |line: &str| line.to_string();
        let bins = FwBinsRow {
            n: 1,
            height: 1.0,
            settled: 1,
            depth_lo: 0,
            depth_hi: 1,
            contacts: 1,
            sum_ft_up: 0.0,
            sum_ft_up_sq: 0.0,
            sum_fn: 0.0,
        };
        assert_eq!(typed::csv_header(&bins).unwrap(), h(BINS_COLUMNS));
        let track = TrackRow {
            n: 1,
            height: 1.0,
            settled: 1,
            id: 0,
            z: 0.5,
            depth: 0.5,
            f_n: 1.0,
            ft_up: 0.0,
        };
        assert_eq!(typed::csv_header(&track).unwrap(), h(TRACK_COLUMNS));
        let bin = fw_stream(&text(&["1,5.0,1,0,1,2,4.0,10.0,6.0"]), "t", Window::ALL).unwrap();
        let csv = fw_stream_csv(&bin, "t", Window::ALL);
        let rows: Vec<FwBin> = typed::parse_csv(&csv, "fw_stream.csv", "").unwrap();
        // fw_stream.csv reads back through FwBin (to its 7 significant digits)
        assert_eq!(
            (rows[0].contacts, rows[0].records),
            (bin[0].contacts, bin[0].records)
        );
        assert!((rows[0].fw_sd - bin[0].fw_sd).abs() < 1e-6 * bin[0].fw_sd);
    }

    #[test]
    fn a_file_of_another_kind_is_an_input_error_naming_the_line() {
        let e = fw_stream("# x\na,b,c\n", "run/fw_bins.csv", Window::ALL).unwrap_err();
        let m = e.to_string();
        assert!(m.contains("run/fw_bins.csv:2"), "{m}");
        let e = fw_stream(&text(&["1,5.0,1,0,1,x,4.0,10.0,6.0"]), "f", Window::ALL).unwrap_err();
        assert!(e.to_string().contains("f:3"), "{e}");
    }
}
