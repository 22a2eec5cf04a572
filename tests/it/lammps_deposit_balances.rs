//! A small 3D deposition deck (D = 4σ, about 40 grains) run in the real LAMMPS binary balances
//! forces at every equilibrium record, and its ingest round-trips.
//!
//! Physics: at mechanical equilibrium the n grains (the one just inserted included, since the
//! record is taken after it has come to rest) carry their weight n M g through the two walls
//! only, so the floor's and the side wall's vertical forces on the grains, both counted + = up,
//! add up to n M g. A wrong sign of the wall friction, a wrong `contacts` column or a wrong grain
//! mass (density 6/π) breaks this at the percent level.
//!
//! The protocol's threshold, KE per grain < 1e-8, leaves residual contact oscillations that
//! unbalance the forces by a few 1e-3 (measured: up to ~5e-3 in a 44-grain run), so this test's
//! deck uses KE per grain < 1e-11 (measured residual: up to 6e-4, for n = 2, else < 1.4e-4) and,
//! since fewer runs reach that, a cap of 2·10⁵ steps per insertion instead of 10⁵. Records whose
//! run hit the cap (`settled=0`: typically grains still rolling on the bare floor or on the pile,
//! which spheres without rolling resistance do for a long time) are not at equilibrium: they
//! are counted (at least a third of the records must settle) but not balance-checked.
//!
//! Skipped with a printed reason when `lmp` is not on PATH, and a failure then under CI=true.

use crate::common::lmp_or_skip;
use janssen::lammps::ingest;
use std::path::Path;
use std::process::Command;

fn janssen(args: &[&str], cwd: &Path) {
    let out = Command::new(env!("CARGO_BIN_EXE_janssen"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("run janssen");
    assert!(
        out.status.success(),
        "janssen {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn deposit_records_balance_and_ingest_round_trips() {
    if !lmp_or_skip("lammps_deposit_balances") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    janssen(
        &[
            "--quiet",
            "lammps",
            "deck",
            "--diameter",
            "4",
            "--height",
            "3.5",
            "--seed",
            "3",
            "--ke-threshold",
            "1e-11",
            "--max-steps",
            "200000",
            "--dump-heights",
            "3",
            "--out",
            "in.deposit",
        ],
        d,
    );
    let status = Command::new("lmp")
        .args(["-in", "in.deposit", "-log", "log.lammps", "-screen", "none"])
        .current_dir(d)
        .status()
        .expect("run lmp");
    assert!(
        status.success(),
        "lmp failed; see {}",
        d.join("log.lammps").display()
    );

    let log = ingest::parse_log_file(&d.join("log.lammps")).unwrap();
    assert!(log.done, "deck did not reach its height");
    assert!(log.version.as_deref().unwrap_or("").starts_with("LAMMPS ("));
    let n_rec = log.records.len();
    assert!((30..=60).contains(&n_rec), "{n_rec} records");
    let settled: Vec<_> = log.records.iter().filter(|r| r.settled).collect();
    assert!(
        settled.len() * 3 >= n_rec && settled.len() >= 10,
        "only {} of {n_rec} records settled",
        settled.len()
    );
    let mut worst = 0.0_f64;
    for r in &settled {
        let e = r.balance_error();
        worst = worst.max(e);
        assert!(
            e < 1e-3,
            "record {} (log line {}): base {} + wall {} != weight {} (rel. error {e:.2e})",
            r.i,
            r.line,
            r.base_fz,
            r.wall_fz,
            r.n
        );
    }
    // Records are consecutive single-grain insertions and the wall does carry load.
    for (k, r) in log.records.iter().enumerate() {
        assert_eq!(r.n, k + 1);
    }
    assert!(log.records.iter().any(|r| r.wall_fz.abs() > 1e-2));
    eprintln!(
        "{n_rec} records, {} settled, max balance error {worst:.2e}",
        settled.len()
    );

    // Ingest through the CLI, then re-read the CSV: the same numbers, bit for bit.
    janssen(
        &[
            "--quiet",
            "lammps",
            "ingest",
            "log.lammps",
            "--dumps",
            ".",
            "--out",
            "readings.csv",
            "--profile-out",
            "fw.csv",
        ],
        d,
    );
    let text = std::fs::read_to_string(d.join("readings.csv")).unwrap();
    assert!(text.starts_with("# simulated: LAMMPS 3D sequential deposition"));
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let header: Vec<String> = rdr.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(
        header,
        [
            "series",
            "geometry",
            "diameter_sigma",
            "height_sigma",
            "added_mass_M",
            "apparent_mass_M"
        ]
    );
    let rows: Vec<csv::StringRecord> = rdr.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), n_rec);
    for (row, r) in rows.iter().zip(&log.records) {
        assert_eq!(&row[1], "cylinder");
        assert_eq!(row[2].parse::<f64>().unwrap(), 4.0);
        assert_eq!(row[3].parse::<f64>().unwrap(), r.top);
        assert_eq!(row[4].parse::<f64>().unwrap(), r.n as f64);
        assert_eq!(row[5].parse::<f64>().unwrap(), r.base_fz);
    }
    let fw = std::fs::read_to_string(d.join("fw.csv")).unwrap();
    let bins = fw
        .lines()
        .filter(|l| l.starts_with("wall_h3.dump,"))
        .count();
    assert!(bins >= 2, "wall-force profile has {bins} bins:\n{fw}");
}
