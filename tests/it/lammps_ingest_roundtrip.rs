//! Ingest round-trips: records written in the deck's log format, ingested through the CLI and
//! re-read from the readings CSV give back exactly the same numbers (no LAMMPS needed).

use std::fmt::Write as _;
use std::process::Command;

#[test]
fn records_survive_log_to_csv_to_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let mut log = String::from(
        "LAMMPS (29 Sep 2021 - Update 2)\n\
         JANSSEN_DECK geometry=cylinder diameter=6 height=20 mu=0.2 seed=11 drop_height=0.5 chunk=1 ke_threshold=1e-8 check_every=1000 max_steps=100000\n",
    );
    let mut expect = Vec::new();
    for i in 1..=50usize {
        // Awkward but representable values, as LAMMPS prints them with %.12g.
        let base = format!("{:.12}", i as f64 * 1.0123456789 - 1e-7 * (i * i) as f64);
        let base: f64 = format!("{:.12e}", base.parse::<f64>().unwrap())
            .parse()
            .unwrap();
        let top = 0.5 + 0.0371 * i as f64 + 1.0 / 3.0;
        let top: f64 = format!("{top:.10}").parse().unwrap();
        writeln!(
            log,
            "JANSSEN_RECORD i={i} n={i} base_fz={base:.12e} wall_fz=-0.01 top={top:.10} steps=64000 settled=1 kepg=9e-09 x=0.1 y=-0.2"
        )
        .unwrap();
        expect.push((top, i as f64, base));
    }
    std::fs::write(dir.path().join("log.lammps"), &log).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_janssen"))
        .args([
            "--quiet",
            "lammps",
            "ingest",
            "log.lammps",
            "--out",
            "r.csv",
        ])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(dir.path().join("r.csv")).unwrap();
    let first = text.lines().next().unwrap();
    assert!(first.starts_with("# simulated: LAMMPS 3D"), "{first}");
    assert!(first.contains("seed=11"));
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let rows: Vec<csv::StringRecord> = rdr.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), expect.len());
    for (row, (top, n, base)) in rows.iter().zip(&expect) {
        assert_eq!(&row[0], "lammps3d_D6_seed11");
        assert_eq!(&row[1], "cylinder");
        assert_eq!(row[2].parse::<f64>().unwrap(), 6.0);
        assert_eq!(row[3].parse::<f64>().unwrap(), *top);
        assert_eq!(row[4].parse::<f64>().unwrap(), *n);
        assert_eq!(row[5].parse::<f64>().unwrap(), *base);
    }
}

#[test]
fn a_broken_record_is_named_by_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("bad.log"),
        "JANSSEN_DECK geometry=cylinder diameter=4 height=20 mu=0.2 seed=1 drop_height=0 chunk=1 ke_threshold=1e-8 check_every=1000 max_steps=100000\n\
         JANSSEN_RECORD i=1 n=1 base_fz=1 wall_fz=0 top=1 steps=1000 settled=1 kepg=1e-9 x=0 y=0\n\
         JANSSEN_RECORD i=2 n=2 base_fz=2.0x wall_fz=0 top=1 steps=1000 settled=1 kepg=1e-9 x=0 y=0\n",
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_janssen"))
        .args(["lammps", "ingest", "bad.log", "--out", "r.csv"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.log:3"), "{err}");
    assert!(!dir.path().join("r.csv").exists());
}
