//! The height bins and name lists shared by the `janssen ensemble` subcommands.

use janssen::error::{Error, Result};
use janssen::fit::ensemble::Bins;

/// The height bins of the ensemble subcommands.
#[derive(Debug, Clone, clap::Args)]
pub struct BinArgs {
    /// Height bins START:STOP:WIDTH in σ: 2σ bins from 4σ to 16σ, as in the shipped summaries.
    #[arg(
        long = "bins",
        value_name = "START:STOP:WIDTH",
        default_value = "4:16:2"
    )]
    pub spec: String,
    /// Fewest records a seed needs in a bin.
    #[arg(long, default_value_t = 2)]
    pub min_records: usize,
}

impl BinArgs {
    /// The bins, validated.
    pub fn bins(&self) -> Result<Bins> {
        let text = &self.spec;
        let v: Vec<f64> = text
            .split(':')
            .map(|p| p.trim().parse::<f64>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| {
                Error::input("--bins", format!("bad bins '{text}'"), "e.g. --bins 4:16:2")
            })?;
        if v.len() != 3 {
            return Err(Error::input(
                "--bins",
                format!("bad bins '{text}'"),
                "START:STOP:WIDTH, e.g. --bins 4:16:2",
            ));
        }
        let b = Bins {
            start: v[0],
            stop: v[1],
            width: v[2],
            min_records: self.min_records,
        };
        b.validate()?;
        Ok(b)
    }
}

/// Comma- or repeat-separated names, trimmed, empty ones dropped.
pub fn split_names(v: &[String]) -> Vec<String> {
    v.iter()
        .flat_map(|s| s.split(','))
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .collect()
}
