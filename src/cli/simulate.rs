//! `janssen simulate SCENE --out DIR [--set section.key=value]... [--resume]`: runs a 2D DEM
//! scene's protocol and writes final.csv, summary.json, contacts.csv, snapshot.svg (and per
//! protocol: trajectory.lammpstrj, deposit.csv + deposit_wall_contacts.csv + checkpoint.bin,
//! displacement.csv). On a blow-up the last good state is written before the error.

use crate::dem::engine::Engine;
use crate::dem::output::{self, Checkpoint, DumpWriter};
use crate::dem::protocols::{
    self, add_one, deposit, fire, relax, run as runp, Guard, RelaxParams, RelaxReport,
};
use crate::dem::scene::Scene;
use crate::dem::walls::{BOTTOM, LEFT, RIGHT};
use crate::error::{Error, Result};
use crate::io::write_atomic;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `janssen simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scene file (TOML), e.g. models/scenes/pile.toml.
    pub scene: PathBuf,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
    /// Override a scene value: --set section.key=value (TOML syntax), repeatable.
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
    /// Resume a killed `deposit` run from OUT/checkpoint.bin.
    #[arg(long)]
    pub resume: bool,
    /// Also write a LAMMPS deck (DIR/in.deck + data) that runs protocol.steps steps from the
    /// scene's initial state with the same law, fixes and order (for comparisons and speed).
    #[arg(long, value_name = "DIR")]
    pub lammps_deck: Option<PathBuf>,
}

fn bar(len: u64, quiet: bool, what: &str) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::new(len);
    pb.set_style(
        ProgressStyle::with_template(&format!(
            "{what} [{{elapsed_precise}}] {{bar:40}} {{pos}}/{{len}} (eta {{eta}})"
        ))
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    pb
}

/// A spinner with elapsed time for protocols of unknown length (cleared on drop).
struct Spinner(ProgressBar);

impl Spinner {
    fn new(quiet: bool, what: &str) -> Spinner {
        if quiet {
            return Spinner(ProgressBar::hidden());
        }
        let pb = ProgressBar::new_spinner();
        pb.set_style(
            ProgressStyle::with_template("{spinner} {msg} [{elapsed_precise}]")
                .unwrap_or_else(|_| ProgressStyle::default_spinner()),
        );
        pb.set_message(what.to_string());
        pb.enable_steady_tick(std::time::Duration::from_millis(200));
        Spinner(pb)
    }
}

impl Drop for Spinner {
    fn drop(&mut self) {
        self.0.finish_and_clear();
    }
}

/// Runs `janssen simulate`.
pub fn run(args: Args, quiet: bool) -> Result<()> {
    let scene = Scene::load(&args.scene, &args.set)?;
    if args.resume && scene.protocol.kind != "deposit" {
        return Err(Error::input(
            "--resume",
            format!("protocol '{}' does not checkpoint", scene.protocol.kind),
            "only kind = \"deposit\" runs can be resumed; drop --resume",
        ));
    }
    let out = args.out.clone();
    std::fs::create_dir_all(&out).map_err(|e| Error::io(&out, e))?;
    let mut eng = Engine::from_scene(&scene)?;
    let mut guard = Guard::from_scene(&scene);
    if let Some(dir) = &args.lammps_deck {
        let opts = crate::lammps::deck2d::DeckOptions {
            steps: scene.protocol.steps,
            dump_every: scene.protocol.steps.max(1),
            skin: scene.integrator.skin,
            ..Default::default()
        };
        let deck = crate::lammps::deck2d::write_deck(&eng, dir, &opts)?;
        if !quiet {
            println!("wrote {}", deck.display());
        }
    }
    let t0 = Instant::now();
    let mut relax_reports: Vec<RelaxReport> = vec![];
    let mut insertions = 0usize;
    let result = run_protocol(
        &scene,
        &args,
        &out,
        &mut eng,
        &mut guard,
        &mut relax_reports,
        &mut insertions,
        quiet,
    );
    if let Err(e) = result {
        if matches!(e, Error::Input { .. }) {
            return Err(e);
        }
        if let Some(s) = &guard.last_good {
            write_atomic(
                out.join("final.csv"),
                output::final_csv(s, eng.density).as_bytes(),
            )?;
            return Err(Error::runtime(format!(
                "{e}\n  the last good state (step {}) is in {}",
                s.step,
                out.join("final.csv").display()
            )));
        }
        return Err(e);
    }
    let wall = t0.elapsed().as_secs_f64();
    output::write_final(&eng, &out.join("final.csv"))?;
    let t = Instant::now();
    if scene.output.contacts {
        output::write_contacts(&eng, &out.join("contacts.csv"))?;
    }
    if scene.output.snapshot {
        let title = format!("{}: {} disks, step {}", scene.name, eng.n(), eng.step);
        crate::plot::dem::snapshot(&eng, &title, &out.join("snapshot.svg"))?;
    }
    eng.timers.observe += t.elapsed().as_secs_f64();
    let summary = summary_json(&scene, &eng, &relax_reports, insertions, wall);
    write_atomic(out.join("summary.json"), summary.as_bytes())?;
    if !quiet {
        let wt = &eng.wall_totals;
        println!(
            "{}: protocol {}, {} disks, {} steps in {:.2} s ({:.2} M particle-steps/s)",
            scene.name,
            scene.protocol.kind,
            eng.n(),
            eng.step,
            wall,
            eng.step as f64 * eng.n() as f64 / wall.max(1e-9) / 1e6
        );
        println!(
            "  kinetic energy {:.3e}, base force [{:.6}, {:.6}], weight {:.6}, wall friction (vertical) {:.6}",
            eng.kinetic_energy(),
            wt[BOTTOM].force[0],
            wt[BOTTOM].force[1],
            eng.weight(),
            wt[LEFT].tangential[1] + wt[RIGHT].tangential[1]
        );
        println!("  wrote {}", out.display());
    }
    // Deposition caps each insertion at protocol.max_steps (as the paper's LAMMPS runs do) and
    // records the steps taken; other protocols must reach equilibrium.
    let capped = relax_reports.iter().filter(|r| !r.converged).count();
    if scene.protocol.kind == "deposit" {
        if capped > 0 && !quiet {
            eprintln!(
                "note: {capped} of {} insertions stopped at protocol.max_steps = {} before the thresholds were met",
                relax_reports.len(),
                scene.protocol.max_steps
            );
        }
    } else if let Some(r) = relax_reports.iter().find(|r| !r.converged) {
        return Err(protocols::not_converged(r, "relaxation"));
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn run_protocol(
    scene: &Scene,
    args: &Args,
    out: &Path,
    eng: &mut Engine,
    guard: &mut Guard,
    reports: &mut Vec<RelaxReport>,
    insertions: &mut usize,
    quiet: bool,
) -> Result<()> {
    let p = &scene.protocol;
    let rp = RelaxParams::from_scene(scene);
    eng.setup();
    guard.check(eng)?;
    match p.kind.as_str() {
        "run" => {
            let every = scene.output.dump_every;
            let mut dump = if every > 0 {
                Some(DumpWriter::create(&out.join("trajectory.lammpstrj"))?)
            } else {
                None
            };
            let pb = bar(p.steps, quiet, "run");
            runp::run(
                eng,
                guard,
                p.steps,
                every,
                |e| match dump.as_mut() {
                    Some(d) => d.frame(e),
                    None => Ok(()),
                },
                |k| pb.set_position(k),
            )?;
            pb.finish_and_clear();
            if let Some(d) = dump {
                d.commit()?;
            }
        }
        "relax" | "fire" => {
            let _spin = Spinner::new(quiet, "relaxing");
            let r = if p.kind == "fire" || p.fire {
                fire::fire(eng, guard, &rp, &fire::FireParams::default())?
            } else {
                relax::relax(eng, guard, &rp)?
            };
            reports.push(r);
        }
        "add-one" => {
            let a = add_one::AddOne::from_scene(scene);
            let spin = Spinner::new(quiet, "add-one: relax, add, relax");
            let r = add_one::add_one(eng, guard, &rp, &a)?;
            drop(spin);
            reports.push(r.before);
            reports.push(r.after);
            let mut t = String::from("id,x,y,dx,dy\n");
            for (i, (d, x0)) in r.displacement.iter().zip(&r.x0).enumerate() {
                t.push_str(&format!(
                    "{i},{:.12},{:.12},{:.9e},{:.9e}\n",
                    x0.0, x0.1, d.0, d.1
                ));
            }
            write_atomic(out.join("displacement.csv"), t.as_bytes())?;
        }
        "deposit" => {
            let dp = deposit::DepositParams::from_scene(scene);
            let hash = output::fnv1a(&toml::to_string(scene).unwrap_or_default());
            let ck_path = out.join("checkpoint.bin");
            let mut rows: Vec<String> = vec![];
            let mut wall_rows: Vec<String> = vec![];
            let mut start = 0;
            if args.resume && ck_path.exists() {
                let ck = Checkpoint::read(&ck_path)?;
                if ck.scene_hash != hash {
                    return Err(Error::input(
                        "--resume",
                        format!("{} was written for a different scene or --set values", ck_path.display()),
                        "resume with the same scene file and --set flags, or remove the checkpoint to start over",
                    ));
                }
                eng.restore(&ck.state);
                start = ck.done;
                rows = ck.rows;
                wall_rows = ck.wall_rows;
                if !quiet {
                    eprintln!("resuming after insertion {start} (step {})", eng.step);
                }
            } else if args.resume && !quiet {
                eprintln!(
                    "no checkpoint in {}: starting from the beginning",
                    out.display()
                );
            }
            let header = format!(
                "# janssen deposit: scene={} seed={} (simulated, 2D DEM)\n# geometry=slot diameter_sigma={}\n",
                scene.name, scene.seed, scene.container.width
            );
            let mu_wall = if scene.effects.wall_friction {
                scene.material.mu_wall()
            } else {
                0.0
            };
            let pb = bar(dp.n_insert as u64, quiet, "deposit");
            pb.set_position(start as u64);
            let csv_path = out.join("deposit.csv");
            let wall_path = out.join("deposit_wall_contacts.csv");
            let write_csvs = |rows: &[String], wall_rows: &[String]| -> Result<()> {
                let mut t = header.clone();
                t.push_str(deposit::CSV_COLUMNS);
                t.push('\n');
                rows.iter().for_each(|r| {
                    t.push_str(r);
                    t.push('\n');
                });
                write_atomic(&csv_path, t.as_bytes())?;
                let mut t = header.clone();
                t.push_str(deposit::WALL_CSV_COLUMNS);
                t.push('\n');
                wall_rows.iter().for_each(|r| {
                    t.push_str(r);
                    t.push('\n');
                });
                write_atomic(&wall_path, t.as_bytes())
            };
            write_csvs(&rows, &wall_rows)?;
            deposit::deposit(eng, guard, &dp, start, |e, rec| {
                let t = Instant::now();
                rows.push(rec.csv_row());
                wall_rows.extend(rec.wall_rows(mu_wall));
                write_csvs(&rows, &wall_rows)?;
                Checkpoint {
                    scene_hash: hash,
                    done: rec.n,
                    state: e.snapshot(),
                    rows: rows.clone(),
                    wall_rows: wall_rows.clone(),
                }
                .write(&ck_path)?;
                reports.push(rec.relax);
                *insertions = rec.n;
                pb.set_position(rec.n as u64);
                let _ = t;
                Ok(())
            })?;
            pb.finish_and_clear();
            *insertions = dp.n_insert;
        }
        other => {
            return Err(Error::input(
                "protocol.kind",
                format!("unknown protocol '{other}'"),
                "allowed: run, relax, fire, deposit, add-one",
            ))
        }
    }
    Ok(())
}

fn summary_json(
    scene: &Scene,
    eng: &Engine,
    reports: &[RelaxReport],
    insertions: usize,
    wall: f64,
) -> String {
    let wt = &eng.wall_totals;
    let t = eng.timers;
    let steps_total: u64 = eng.step;
    let v = serde_json::json!({
        "name": scene.name,
        "protocol": scene.protocol.kind,
        "disks": eng.n(),
        "steps": steps_total,
        "kinetic_energy": eng.kinetic_energy(),
        "base_force": wt[BOTTOM].force,
        "left_wall_force": wt[LEFT].force,
        "right_wall_force": wt[RIGHT].force,
        "wall_friction_vertical": wt[LEFT].tangential[1] + wt[RIGHT].tangential[1],
        "weight": eng.weight(),
        "max_net_force": eng.max_net_force(),
        "insertions": insertions,
        "relaxations": reports.len(),
        "relax_converged": reports.iter().all(|r| r.converged),
        "last_relax": reports.last(),
        "terms": eng.terms(),
        "neighbour_builds": eng.list.builds,
        "timings_seconds": {
            "neighbours": t.neighbours,
            "forces": t.forces,
            "integrate": t.integrate,
            "observe": t.observe,
            "total": wall,
        },
        "particle_steps_per_second": if wall > 0.0 { steps_total as f64 * eng.n() as f64 / wall } else { 0.0 },
    });
    serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"
}
