//! The shipped 3D LAMMPS data (`data/lammps3d/`) are what ingest makes of the shipped logs and
//! dumps, byte for byte, and they hold the physics the README claims: settled records balance
//! their weight to < 1e-2 once there are 10 grains, and m_a/m exceeds 1 at intermediate heights
//! before falling below 1 near h = 20σ.

use janssen::lammps::ingest;
use std::path::Path;
use std::process::Command;

#[test]
fn shipped_readings_and_profiles_reingest_identically() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/lammps3d");
    for d in ["D4", "D6"] {
        let run = root.join(d);
        let out = tempfile::tempdir().unwrap();
        let status = Command::new(env!("CARGO_BIN_EXE_janssen"))
            .args(["--quiet", "lammps", "ingest", "log.lammps", "--dumps", "."])
            .arg("--out")
            .arg(out.path().join("readings.csv"))
            .arg("--profile-out")
            .arg(out.path().join("fw.csv"))
            .current_dir(&run)
            .status()
            .unwrap();
        assert!(status.success());
        for f in ["readings.csv", "fw.csv"] {
            let shipped = std::fs::read_to_string(run.join(f)).unwrap();
            let fresh = std::fs::read_to_string(out.path().join(f)).unwrap();
            assert!(shipped == fresh, "{d}/{f} differs from a fresh ingest");
        }

        let log = ingest::parse_log_file(&run.join("log.lammps")).unwrap();
        assert!(log.done);
        for r in log.records.iter().filter(|r| r.settled && r.n >= 10) {
            assert!(r.balance_error() < 1e-2, "{d} record {}", r.i);
        }
        let s = ingest::summary(&log);
        assert!(s.max_ratio > 1.03, "{d}: max m_a/m {}", s.max_ratio);
        assert!((6.0..12.0).contains(&s.max_ratio_height));
        let last = log.records.last().unwrap();
        assert!(last.top >= 20.0 && last.base_fz / (last.n as f64) < 0.9);
    }
}
