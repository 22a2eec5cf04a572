//! `janssen synth`: synthetic readings from a model file and a law, labelled synthetic in the
//! file's first comment line (noise model in `fit::synth`), in reduced units or, with
//! `--diameters-mm` (or `--units lab`), in mm and g like a lab's scale readings.

use crate::cli::util::{grain_from, need_grain, parse_assignment, parse_range, sizes_sigma, Text};
use janssen::continuum::{Geometry, ModelFile, Params};
use janssen::error::{Error, Result};
use janssen::fit::models::LawKind;
use janssen::fit::synth::{generate, to_csv, to_csv_lab, SynthSpec};
use janssen::io::output::Output;
use std::path::PathBuf;

/// Arguments of `janssen synth`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Model file (models/*.toml): parameters, φ, k per diameter.
    #[arg(long)]
    pub model: PathBuf,
    /// Law that makes the data.
    #[arg(long, value_enum, default_value_t = LawKind::Reverse)]
    pub law: LawKind,
    /// Column sizes in σ: a list 8.27,16,28.96 or START:STOP:n=N.
    #[arg(long, conflicts_with = "diameters_mm")]
    pub diameters: Option<String>,
    /// Column sizes in mm (same syntax; needs the grain); the file is then in lab units.
    #[arg(long)]
    pub diameters_mm: Option<String>,
    /// Grain diameter in mm (overrides the model's [grain]; with --grain-mass-mg).
    #[arg(long)]
    pub grain_diameter_mm: Option<f64>,
    /// Grain mass in mg (with --grain-diameter-mm).
    #[arg(long)]
    pub grain_mass_mg: Option<f64>,
    /// Units of the file: lab (mm, g) or reduced (σ, M). Default: lab with --diameters-mm,
    /// else reduced.
    #[arg(long, value_name = "lab|reduced")]
    pub units: Option<String>,
    /// True filling heights in σ: START:STOP:step=S, START:STOP:n=N or a list.
    #[arg(long, default_value = "1:60:step=1")]
    pub heights: String,
    /// Relative Gaussian noise on the apparent mass (0.02 = 2%).
    #[arg(long, default_value = "0.02")]
    pub noise: f64,
    /// Absolute Gaussian noise on the apparent mass, the scale's resolution (g in lab units,
    /// M in reduced units).
    #[arg(long, default_value = "0")]
    pub noise_abs: f64,
    /// Leave out the apparent_mass_std column (as real scale readings have none).
    #[arg(long)]
    pub no_std: bool,
    /// Absolute Gaussian jitter on the recorded heights (σ).
    #[arg(long, default_value = "0")]
    pub height_jitter: f64,
    /// Realizations per diameter (same heights, fresh noise).
    #[arg(long, default_value_t = 1)]
    pub realizations: usize,
    /// Random seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Geometry (default: the model file's).
    #[arg(long, value_enum, ignore_case = true)]
    pub geometry: Option<Geometry>,
    /// Override a parameter: NAME=VALUE (model parameters, or z0 for janssen-offset).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// The readings CSV; `-` for stdout.
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `janssen synth`.
pub fn run(args: Args, quiet: bool) -> Result<()> {
    let out = Output::file("--out", &args.out)?;
    let file = ModelFile::load(&args.model)?;
    let law = args.law;
    let geometry = args.geometry.unwrap_or(file.geometry());
    let grain = grain_from(args.grain_diameter_mm, args.grain_mass_mg, Some(&file))?;
    let (diameters, lab_sizes) = sizes_sigma(
        args.diameters.as_deref(),
        args.diameters_mm.as_deref(),
        ("--diameters", "--diameters-mm"),
        grain,
    )?;
    let lab = match args.units.as_deref() {
        None => lab_sizes,
        Some("lab") => true,
        Some("reduced") => false,
        Some(other) => {
            return Err(Error::input(
                "--units",
                format!("unknown units '{other}'"),
                "allowed: lab (mm, g), reduced (σ, M)",
            ))
        }
    };
    let lab_grain = if lab {
        Some(need_grain(grain, "--units lab")?)
    } else {
        None
    };
    let sets: Vec<(String, f64)> = args
        .set
        .iter()
        .map(|s| parse_assignment(s, "--set"))
        .collect::<Result<_>>()?;
    let params_at = |d: f64| -> Result<Params> {
        let mut p = file.params_for(d)?;
        for (n, v) in sets.iter().filter(|(n, _)| n != "z0") {
            p.set(n, *v)?;
        }
        p.validate()?;
        Ok(p)
    };
    let phi = params_at(10.0)?.phi;
    let noise_abs = match lab_grain {
        Some(g) => g.g_to_m(args.noise_abs),
        None => args.noise_abs,
    };
    let spec = SynthSpec {
        law,
        geometry,
        diameters,
        heights: parse_range(&args.heights, "--heights")?,
        noise: args.noise,
        noise_abs,
        std_column: !args.no_std,
        height_jitter: args.height_jitter,
        realizations: args.realizations,
        seed: args.seed,
        phi,
        rtol: 1e-12,
    };
    let z0 = sets.iter().rev().find(|(n, _)| n == "z0").map(|x| x.1);
    let values = |d: f64| -> Result<Vec<f64>> {
        let p = params_at(d)?;
        Ok(match law {
            LawKind::Hydrostatic => vec![],
            LawKind::Janssen => vec![p.k],
            LawKind::JanssenOffset => vec![p.k, z0.unwrap_or(p.h_star)],
            LawKind::Reverse => Params::NAMES
                .iter()
                .map(|n| p.get(n).unwrap_or(0.0))
                .collect(),
        })
    };
    let series = generate(&spec, &values)?;
    let cmd: Vec<String> = std::env::args().skip(1).collect();
    let mut comments = vec![
        format!(
            "synthetic readings (janssen synth, not measured): law={} model={} noise={} (relative, on apparent mass) height_jitter={} realizations={} seed={}",
            law.name(),
            args.model.display(),
            args.noise,
            args.height_jitter,
            args.realizations,
            args.seed
        ),
        format!("made by: janssen {}", cmd.join(" ")),
    ];
    if args.noise_abs > 0.0 {
        comments.push(format!(
            "absolute noise (scale resolution) {} {} added to the apparent mass",
            args.noise_abs,
            if lab { "g" } else { "M" }
        ));
    }
    let std_note = match (args.no_std, lab) {
        (true, _) => "no std column (as a real scale's readings)",
        (false, true) => "apparent_mass_std_g is the known noise level",
        (false, false) => "apparent_mass_std_M is the known noise level",
    };
    let text = match lab_grain {
        Some(g) => {
            comments.push(format!(
                "lab units: mm and g, grain sigma = {} mm, M = {} mg; {std_note}",
                g.diameter_mm, g.mass_mg
            ));
            to_csv_lab(&series, &comments, g)
        }
        None => {
            comments.push(format!("reduced units (σ = M = g = 1); {std_note}"));
            to_csv(&series, &comments)
        }
    };
    out.write(text.as_bytes())?;
    let n: usize = series.iter().map(|s| s.points.len()).sum();
    Text {
        to_stderr: out.is_stdout(),
        quiet,
    }
    .chatter(&format!(
        "wrote {} ({} series, {} readings, synthetic, {} units)\n",
        out.describe(),
        series.len(),
        n,
        if lab { "lab" } else { "reduced" }
    ));
    Ok(())
}
