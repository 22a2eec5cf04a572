//! `janssen lammps ingest` (a LAMMPS log and its wall-force dumps back into readings and
//! profiles, [`janssen::lammps::ingest`]) and `janssen lammps plot` (their figures).

use crate::cli::util::Text;
use janssen::error::{Error, Result};
use janssen::io::output::{check_distinct, write_all, Output};
use janssen::lammps::ingest;
use std::path::PathBuf;

/// Arguments of `janssen lammps plot`.
#[derive(Debug, clap::Args)]
pub struct PlotArgs {
    /// LAMMPS logs of janssen decks (their dumps are read from the log's folder).
    #[arg(required = true)]
    pub logs: Vec<PathBuf>,
    /// m_a/m vs h figure (SVG); `-` for stdout.
    #[arg(long)]
    pub out: PathBuf,
    /// ⟨F_w⟩ vs depth figure (SVG), from every dump named in the logs; `-` for stdout.
    #[arg(long)]
    pub fw_out: Option<PathBuf>,
}

/// Arguments of `janssen lammps ingest`.
#[derive(Debug, clap::Args)]
pub struct IngestArgs {
    /// LAMMPS log (or captured screen output) with JANSSEN_RECORD lines, or a batch folder
    /// (`janssen lammps batch`): every finished task into seed{S}/readings.csv + run.json.
    pub log: PathBuf,
    /// Folder holding the wall-force dumps named in the log's JANSSEN_DUMP lines.
    #[arg(long)]
    pub dumps: Option<PathBuf>,
    /// The readings CSV (series,geometry,diameter_sigma,height_sigma,added_mass_M,
    /// apparent_mass_M); `-` for stdout.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Wall-force profile CSV (⟨F_w⟩ and f_t/(μ f_n) vs depth); needs --dumps; `-` for stdout.
    #[arg(long)]
    pub profile_out: Option<PathBuf>,
    /// Print the log's summary as JSON on stdout instead of text.
    #[arg(long)]
    pub json: bool,
    /// Series name in the readings (default lammps3d_D<D>_seed<S>).
    #[arg(long)]
    pub series: Option<String>,
    /// Keep only records that met the equilibrium threshold (drop those that hit the step cap).
    #[arg(long)]
    pub settled_only: bool,
}

/// Runs `janssen lammps ingest`.
pub fn run_ingest(a: IngestArgs, quiet: bool) -> Result<()> {
    if a.log.is_dir() {
        return crate::cli::lammps_batch::run_ingest_batch(&a.log);
    }
    let out = Output::optional("--out", a.out.as_ref())?;
    let profile_out = Output::optional("--profile-out", a.profile_out.as_ref())?;
    let outs: Vec<&Output> = out.iter().chain(profile_out.iter()).collect();
    check_distinct(&outs)?;
    if a.json && outs.iter().any(|o| o.is_stdout()) {
        return Err(Error::input(
            "--json",
            "--json prints on stdout, and so does an output given as -",
            "send the other output to a file, or drop --json",
        ));
    }
    match (&a.dumps, &profile_out) {
        (None, Some(_)) => {
            return Err(Error::input(
                "--profile-out",
                "a wall-force profile needs the dumps",
                "add --dumps DIR (the folder where LAMMPS ran)",
            ))
        }
        (Some(_), None) => {
            return Err(Error::input(
                "--dumps",
                "dumps given but nowhere to write the profile",
                "add --profile-out fw.csv",
            ))
        }
        _ => {}
    }
    let mut log = ingest::parse_log_file(&a.log)?;
    let s = ingest::summary(&log);
    if a.settled_only {
        log.records.retain(|r| r.settled);
        if log.records.is_empty() {
            return Err(Error::input(
                a.log.display().to_string(),
                "no record met the equilibrium threshold",
                "drop --settled-only, or rerun with a larger --max-steps",
            ));
        }
    }
    let series = a
        .series
        .clone()
        .unwrap_or_else(|| ingest::default_series(&log));
    let source = if a.settled_only {
        format!("{} (settled records only)", a.log.display())
    } else {
        a.log.display().to_string()
    };
    let csv = ingest::readings_csv(&log, &source, &series)?;
    let dumps = match &a.dumps {
        Some(dir) => Some(ingest::read_dumps(&log, dir)?),
        None => None,
    };
    let text = Text {
        to_stderr: outs.iter().any(|o| o.is_stdout()),
        quiet,
    };
    if a.json {
        let v = ingest::IngestReport::new(
            &a.log,
            &log,
            &series,
            s.clone(),
            dumps.as_ref().map(|d| d.len()),
        );
        crate::cli::util::print_out(&format!("{}\n", v.text()?));
    } else {
        text.result(&format!(
            "{}: {} records ({} settled), settled |base + wall − n|/n: median {:.2e}, max {:.2e}; {:.0} steps per grain; max m_a/m (settled) = {:.4} at h = {:.3} σ (n = {}){}{}\n",
            a.log.display(),
            s.records,
            s.settled,
            s.median_balance_error,
            s.max_balance_error,
            s.steps_per_grain,
            s.max_ratio,
            s.max_ratio_height,
            s.max_ratio_n,
            out.as_ref().map(|o| format!(" -> {}", o.describe())).unwrap_or_default(),
            if a.settled_only {
                format!(" ({} settled records)", log.records.len())
            } else {
                String::new()
            }
        ));
        if let (Some(d), Some(dir), Some(p)) = (&dumps, &a.dumps, &profile_out) {
            text.result(&format!(
                "{} dumps from {} -> {}\n",
                d.len(),
                dir.display(),
                p.describe()
            ));
        }
    }
    let mut items = Vec::new();
    if let Some(o) = &out {
        items.push((o, Ok(csv.into_bytes())));
    }
    if let (Some(o), Some(d)) = (&profile_out, &dumps) {
        items.push((
            o,
            ingest::profile_csv(&log, d, &a.log.display().to_string()).map(String::into_bytes),
        ));
    }
    write_all(items)?;
    Ok(())
}

/// Runs `janssen lammps plot`.
pub fn run_plot(a: PlotArgs, quiet: bool) -> Result<()> {
    use janssen::plot::lammps::{ratio_vs_height_svg, wall_force_vs_depth_svg};
    let out = Output::file("--out", &a.out)?;
    let fw_out = Output::optional("--fw-out", a.fw_out.as_ref())?;
    let outs: Vec<&Output> = std::iter::once(&out).chain(fw_out.iter()).collect();
    check_distinct(&outs)?;
    let (ratios, profiles) = janssen::lammps::series::read_series(&a.logs, a.fw_out.is_some())?;
    if fw_out.is_some() && profiles.is_empty() {
        return Err(Error::input(
            "--fw-out",
            "none of the logs names a wall-force dump",
            "make the decks with --dump-heights and keep the dumps next to the logs",
        ));
    }
    let mut items = vec![(&out, ratio_vs_height_svg(&ratios).map(String::into_bytes))];
    if let Some(o) = &fw_out {
        items.push((
            o,
            wall_force_vs_depth_svg(&profiles).map(String::into_bytes),
        ));
    }
    let text = Text {
        to_stderr: outs.iter().any(|o| o.is_stdout()),
        quiet,
    };
    for w in write_all(items)? {
        text.chatter(&format!("wrote {w}\n"));
    }
    Ok(())
}
