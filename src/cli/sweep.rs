//! `janssen sweep SCENE --param section.key=LIST --seeds N [--shard K/N] [--jobs J]
//! [--threads T] [--layout TEMPLATE] --out DIR`: runs a DEM scene over the product of
//! parameter lists × seeds through [`janssen::dem::sweep::run_sweep`].

use janssen::dem::sweep::{
    parse_params, parse_shard, run_sweep, sweep_status, RunState, SweepConfig,
};
use janssen::error::{Error, Result};
use std::path::PathBuf;

/// Arguments of `janssen sweep`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scene file (TOML), e.g. models/scenes/deposit.toml.
    pub scene: PathBuf,
    /// Swept parameter: section.key=LIST (a,b,c or START:STOP:N); repeat for a product.
    #[arg(long, value_name = "SECTION.KEY=LIST")]
    pub param: Vec<String>,
    /// Seeds 1..=N per parameter value (the scene's `seed`).
    #[arg(long, default_value_t = 3)]
    pub seeds: u64,
    /// First seed (runs seeds FIRST..=N; earlier seeds are left alone).
    #[arg(long, default_value_t = 1)]
    pub first_seed: u64,
    /// Run only shard K of N (1-based, runs i with i mod N = K − 1), for job arrays.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Runs at the same time.
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// Engine threads per run (default: cores / jobs, at least 1; 1 on a busy machine; more
    /// than cores / jobs is clamped with a note).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Run-folder template, e.g. 'D{container.diameter}/seed{seed}': it may name {seed} and the --param keys; write a --set value as text (default key=value,...,seed=S).
    #[arg(long)]
    pub layout: Option<String>,
    /// Run all parameter values at seed 1 first, then seed 2, … (useful partial results).
    #[arg(long)]
    pub seeds_first: bool,
    /// Fixed override for every run (as in `simulate --set`), repeatable.
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
    /// Output folder. Rerunning into it continues the sweep (finished runs skipped, killed
    /// ones resumed); a run folder made from a different scene is refused.
    #[arg(long)]
    pub out: PathBuf,
    /// Make this share's runs anew: finished runs are replaced (each when its new run is
    /// done), checkpoints discarded.
    #[arg(long)]
    pub force: bool,
    /// Run nothing: say where each run of this share stands (finished, unfinished with its
    /// height and whether it is running now, not started). Same flags as the sweep itself.
    #[arg(long, conflicts_with = "force")]
    pub status: bool,
}

/// Runs `janssen sweep`.
pub fn run(args: Args, quiet: bool) -> Result<()> {
    let params = parse_params(&args.param)?;
    let shard = match &args.shard {
        Some(s) => parse_shard(s)?,
        None => (1, 1),
    };
    if args.seeds == 0 || args.first_seed == 0 || args.first_seed > args.seeds {
        return Err(Error::input(
            "--seeds",
            format!("seeds {}..={} is empty", args.first_seed, args.seeds),
            "write e.g. --seeds 3 (seeds 1..=3) or --first-seed 4 --seeds 6",
        ));
    }
    let jobs = args.jobs.max(1);
    let (threads, note) = super::simulate::check_threads(args.threads, jobs)?;
    if let Some(n) = note {
        eprintln!("{n}");
    }
    let cfg = SweepConfig {
        scene: args.scene.clone(),
        params,
        seeds: args.seeds,
        first_seed: args.first_seed,
        shard,
        jobs,
        threads,
        set: args.set.clone(),
        out: args.out.clone(),
        layout: args.layout.clone(),
        seeds_first: args.seeds_first,
        quiet,
        force: args.force,
        command: std::env::args().collect::<Vec<_>>().join(" "),
        draw_snapshot: Some(janssen::plot::dem::snapshot),
    };
    if args.status {
        print_status(&sweep_status(&cfg)?);
        return Ok(());
    }
    let o = run_sweep(&cfg)?;
    println!(
        "sweep: {} runs made, {} already finished, {} left to other shards; wrote {}",
        o.ran,
        o.skipped,
        o.other_shards,
        args.out.display()
    );
    Ok(())
}

/// Prints `--status`: one line per run, then the counts.
fn print_status(rows: &[janssen::dem::sweep::RunStatus]) {
    let (mut fin, mut unf, mut running, mut todo) = (0, 0, 0, 0);
    for r in rows {
        let target = match r.target_height > 0.0 {
            true => format!(" of {}σ", r.target_height),
            false => String::new(),
        };
        let what = match &r.state {
            RunState::Finished {
                grains,
                cpu_seconds,
            } => {
                fin += 1;
                format!("finished: {grains} grains, {cpu_seconds:.0} CPU s")
            }
            RunState::Unfinished {
                grains,
                height,
                checkpoint,
                running: now,
            } => {
                unf += 1;
                running += usize::from(*now);
                format!(
                    "unfinished: {grains} grains, at {height:.2}σ{target}; {}{}",
                    match checkpoint {
                        true => "resumes from its checkpoint",
                        false => "no checkpoint (starts over)",
                    },
                    match now {
                        true => "; running now (another process)",
                        false => "",
                    }
                )
            }
            RunState::NotStarted => {
                todo += 1;
                "not started".to_string()
            }
        };
        println!("{:<32} {what}", r.dir);
    }
    println!(
        "status: {fin} finished, {unf} unfinished ({running} running now), {todo} not started; \
         the same command without --status continues the sweep"
    );
}
