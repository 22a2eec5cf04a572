//! 2D LAMMPS decks written from a DEM scene's current state, with the same law, walls, gravity,
//! time step and fix order as [`crate::dem::Engine`]:
//! `pair_style gran/hooke/history` (dampflag 1), `fix nve/sphere disc`, `fix gravity`,
//! `fix wall/gran hooke/history ... xplane 0 W`, `... yplane 0 NULL`, `fix enforce2d`.
//! Masses are set per atom (`set atom ID mass`) with round-trip decimal output, so both codes
//! start from bit-identical states. Also reads back the last frame of a custom dump.

use crate::dem::Engine;
use crate::error::{Error, Result};
use std::fmt::Write as _;
use std::path::Path;

/// What to write into a deck.
#[derive(Debug, Clone)]
pub struct DeckOptions {
    /// Steps to run.
    pub steps: u64,
    /// Dump every this many steps (the last frame is at `steps`).
    pub dump_every: u64,
    /// Dump file name (relative to the deck's folder).
    pub dump_file: String,
    /// Data file name (relative to the deck's folder).
    pub data_file: String,
    /// Neighbour skin.
    pub skin: f64,
}

impl Default for DeckOptions {
    fn default() -> Self {
        DeckOptions {
            steps: 1000,
            dump_every: 1000,
            dump_file: "dump.lammpstrj".into(),
            data_file: "scene.data".into(),
            skin: 0.1,
        }
    }
}

/// Writes the deck of a scene's initial state (explicit, CSV and generated disks), running
/// `protocol.steps` steps with the scene's skin; returns the deck path.
pub fn write_scene_deck(scene: &crate::dem::Scene, dir: &Path) -> Result<std::path::PathBuf> {
    let eng = Engine::from_scene(scene)?;
    let opts = DeckOptions {
        steps: scene.protocol.steps,
        dump_every: scene.protocol.steps.max(1),
        skin: scene.integrator.skin,
        ..Default::default()
    };
    write_deck(&eng, dir, &opts)
}

/// Writes `in.deck` and the data file into `dir`; returns the deck path.
pub fn write_deck(engine: &Engine, dir: &Path, opts: &DeckOptions) -> Result<std::path::PathBuf> {
    let n = engine.n();
    let (mut ylo, mut yhi) = (0.0f64, 1.0f64);
    let (mut xlo, mut xhi) = (0.0f64, engine.walls.width);
    for i in 0..n {
        ylo = ylo.min(engine.y[i] - 2.0);
        yhi = yhi.max(engine.y[i] + 2.0);
        xlo = xlo.min(engine.x[i] - 2.0);
        xhi = xhi.max(engine.x[i] + 2.0);
    }
    if engine.walls.bottom {
        ylo = ylo.min(-0.5);
    }
    yhi += 50.0;
    let mut data = String::new();
    let _ = writeln!(data, "LAMMPS data file written by janssen (2D DEM scene)\n");
    let _ = writeln!(data, "{n} atoms\n1 atom types\n");
    let _ = writeln!(
        data,
        "{xlo} {xhi} xlo xhi\n{ylo} {yhi} ylo yhi\n-0.5 0.5 zlo zhi\n"
    );
    let _ = writeln!(data, "Atoms # sphere\n");
    for i in 0..n {
        let _ = writeln!(
            data,
            "{} 1 {} 1.0 {} {} 0.0",
            i + 1,
            2.0 * engine.radius[i],
            engine.x[i],
            engine.y[i]
        );
    }
    let _ = writeln!(data, "\nVelocities\n");
    for i in 0..n {
        let om = if engine.flags.rotation {
            engine.omega[i]
        } else {
            0.0
        };
        let _ = writeln!(
            data,
            "{} {} {} 0.0 0.0 0.0 {}",
            i + 1,
            engine.vx[i],
            engine.vy[i],
            om
        );
    }
    crate::io::write_atomic(dir.join(&opts.data_file), data.as_bytes())?;

    let fl = engine.flags;
    let np = engine.normal;
    let tp = engine.tangential;
    let tw = engine.tangential_wall;
    let mu = if fl.friction { tp.mu } else { 0.0 };
    let muw = if fl.wall_friction { tw.mu } else { 0.0 };
    let mut d = String::new();
    let _ = writeln!(
        d,
        "# 2D DEM scene written by janssen: same law, fixes and order as the Rust engine"
    );
    let _ = writeln!(
        d,
        "units lj\ndimension 2\nboundary m m p\natom_style sphere\ncomm_modify vel yes"
    );
    let _ = writeln!(d, "read_data {}", opts.data_file);
    for i in 0..n {
        let _ = writeln!(d, "set atom {} mass {}", i + 1, engine.mass[i]);
    }
    let _ = writeln!(
        d,
        "neighbor {} bin\nneigh_modify delay 0 every 1 check yes",
        opts.skin
    );
    let _ = writeln!(
        d,
        "pair_style gran/hooke/history {} {} {} {} {} 1\npair_coeff * *",
        np.kn, tp.kt, np.gamma_n, tp.gamma_t, mu
    );
    let _ = writeln!(d, "timestep {}", engine.dt);
    if fl.rotation {
        let _ = writeln!(d, "fix integ all nve/sphere disc");
    } else {
        let _ = writeln!(d, "fix integ all nve");
    }
    if fl.gravity {
        let _ = writeln!(d, "fix grav all gravity {} vector 0 -1 0", engine.g);
    }
    let wall = |d: &mut String, id: &str, style: &str| {
        let _ = writeln!(
            d,
            "fix {id} all wall/gran hooke/history {} {} {} {} {} 1 {style}",
            np.kn, tw.kt, np.gamma_n, tw.gamma_t, muw
        );
    };
    if engine.walls.side {
        wall(
            &mut d,
            "sides",
            &format!("xplane 0.0 {}", engine.walls.width),
        );
    }
    if engine.walls.bottom {
        wall(&mut d, "floor", "yplane 0.0 NULL");
    }
    let _ = writeln!(d, "fix twod all enforce2d");
    let _ = writeln!(d, "thermo {}\nthermo_modify lost error", opts.steps.max(1));
    let _ = writeln!(
        d,
        "dump out all custom {} {} id x y vx vy omegaz\ndump_modify out sort id format float %.17g",
        opts.dump_every.max(1),
        opts.dump_file
    );
    let _ = writeln!(d, "run {}", opts.steps);
    let path = dir.join("in.deck");
    crate::io::write_atomic(&path, d.as_bytes())?;
    Ok(path)
}

/// One frame of a custom dump with columns id x y vx vy omegaz.
#[derive(Debug, Clone, Default)]
pub struct DumpFrame {
    /// Timestep.
    pub step: u64,
    /// Rows (x, y, vx, vy, omegaz), by id − 1.
    pub atoms: Vec<[f64; 5]>,
}

/// Reads the last frame of a LAMMPS custom dump (`id x y vx vy omegaz`, any column order).
pub fn read_last_frame(path: &Path) -> Result<DumpFrame> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let mut frame = DumpFrame::default();
    let mut lines = text.lines().peekable();
    while let Some(line) = lines.next() {
        if line.starts_with("ITEM: TIMESTEP") {
            frame = DumpFrame::default();
            frame.step = lines.next().unwrap_or("0").trim().parse().unwrap_or(0);
        } else if line.starts_with("ITEM: NUMBER OF ATOMS") {
            let n: usize = lines.next().unwrap_or("0").trim().parse().unwrap_or(0);
            frame.atoms = vec![[f64::NAN; 5]; n];
        } else if let Some(cols) = line.strip_prefix("ITEM: ATOMS") {
            let names: Vec<&str> = cols.split_whitespace().collect();
            let idx = |k: &str| names.iter().position(|c| *c == k);
            let id = idx("id").ok_or_else(|| {
                Error::runtime(format!("{}: dump has no id column", path.display()))
            })?;
            let want = ["x", "y", "vx", "vy", "omegaz"].map(idx);
            for _ in 0..frame.atoms.len() {
                let l = lines.next().unwrap_or("");
                let v: Vec<&str> = l.split_whitespace().collect();
                let k: usize = v.get(id).and_then(|s| s.parse().ok()).unwrap_or(0);
                if k == 0 || k > frame.atoms.len() {
                    return Err(Error::runtime(format!(
                        "{}: bad atom line '{l}'",
                        path.display()
                    )));
                }
                for (c, w) in want.iter().enumerate() {
                    if let Some(w) = w {
                        frame.atoms[k - 1][c] =
                            v.get(*w).and_then(|s| s.parse().ok()).unwrap_or(f64::NAN);
                    }
                }
            }
        }
    }
    Ok(frame)
}

/// Whether `lmp` is on PATH.
pub fn lmp_available() -> bool {
    std::process::Command::new("lmp")
        .arg("-h")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .map(|s| s.success())
        .unwrap_or(false)
}

/// Runs `lmp -in in.deck` in `dir` (single core, no screen output); errors carry the log tail.
pub fn run_lmp(dir: &Path) -> Result<()> {
    let out = std::process::Command::new("lmp")
        .args(["-in", "in.deck", "-log", "log.lammps", "-screen", "none"])
        .current_dir(dir)
        .env("OMP_NUM_THREADS", "1")
        .output()
        .map_err(|e| Error::runtime(format!("cannot run lmp: {e}")))?;
    if !out.status.success() {
        let log = std::fs::read_to_string(dir.join("log.lammps")).unwrap_or_default();
        let tail: Vec<&str> = log.lines().rev().take(15).collect();
        return Err(Error::runtime(format!(
            "lmp failed ({}):\n{}",
            out.status,
            tail.into_iter().rev().collect::<Vec<_>>().join("\n")
        )));
    }
    Ok(())
}
