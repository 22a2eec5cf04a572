//! `janssen synth`: synthetic readings from a model file and a law, labelled synthetic in the
//! file's first comment line (noise model in `fit::synth`).

use crate::cli::util::{parse_assignment, parse_list, parse_step_range};
use crate::continuum::{Geometry, ModelFile, Params};
use crate::error::{Error, Result};
use crate::fit::models::LawKind;
use crate::fit::synth::{generate, to_csv, SynthSpec};
use std::path::PathBuf;

/// Arguments of `janssen synth`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Model file (models/*.toml): parameters, φ, k per diameter.
    #[arg(long)]
    pub model: PathBuf,
    /// Law that makes the data: reverse, janssen, janssen-offset, hydrostatic.
    #[arg(long, default_value = "reverse")]
    pub law: String,
    /// Column sizes in σ: list 8.27,16,28.96 or START:STOP:N.
    #[arg(long)]
    pub diameters: String,
    /// True filling heights START:STOP:STEP in σ.
    #[arg(long, default_value = "1:60:1")]
    pub heights: String,
    /// Relative Gaussian noise on the apparent mass (0.02 = 2%).
    #[arg(long, default_value_t = 0.02)]
    pub noise: f64,
    /// Absolute Gaussian jitter on the recorded heights (σ).
    #[arg(long, default_value_t = 0.0)]
    pub height_jitter: f64,
    /// Realizations per diameter (same heights, fresh noise).
    #[arg(long, default_value_t = 1)]
    pub realizations: usize,
    /// Random seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Geometry (default: the model file's).
    #[arg(long)]
    pub geometry: Option<String>,
    /// Override a parameter: NAME=VALUE (model parameters, or z0 for janssen-offset).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Output CSV (reduced units).
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `janssen synth`.
pub fn run(args: Args, quiet: bool) -> Result<()> {
    let file = ModelFile::load(&args.model)?;
    let law: LawKind = args.law.parse()?;
    let geometry: Geometry = match &args.geometry {
        Some(g) => g.parse().map_err(|_| {
            Error::input(
                "--geometry",
                format!("unknown geometry '{g}'"),
                "allowed: cylinder, slot, square",
            )
        })?,
        None => file.geometry(),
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
    let spec = SynthSpec {
        law,
        geometry,
        diameters: parse_list(&args.diameters, "--diameters", false)?,
        heights: parse_step_range(&args.heights, "--heights")?,
        noise: args.noise,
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
    let comments = vec![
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
        "reduced units (σ = M = g = 1); apparent_mass_std_M is the known noise level".to_string(),
    ];
    crate::io::write_atomic(&args.out, to_csv(&series, &comments).as_bytes())?;
    if !quiet {
        let n: usize = series.iter().map(|s| s.points.len()).sum();
        println!(
            "wrote {} ({} series, {} readings, synthetic)",
            args.out.display(),
            series.len(),
            n
        );
    }
    Ok(())
}
