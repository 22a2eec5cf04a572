//! Safety: a time step above max_dt_fraction · t_c is refused with the limit in the message
//! (exit code 2); a violent initial overlap that launches disks out of the container stops the
//! run with a clear error (exit code 1) and leaves the last good state in final.csv.

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_janssen");

#[test]
fn large_dt_is_refused_with_the_limit() {
    let dir = tempfile::tempdir().unwrap();
    let o = Command::new(BIN)
        .args([
            "--quiet",
            "simulate",
            "models/scenes/pile.toml",
            "--set",
            "integrator.dt=1e-3",
            "--out",
        ])
        .arg(dir.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--set integrator.dt") && err.contains("use dt <="),
        "{err}"
    );
}

#[test]
fn escaped_disks_stop_the_run_and_keep_the_last_good_state() {
    // two disks overlapping by 9 % (deeper overlaps are refused as input) with a stiff
    // spring: the stored energy ½ k δ² ≈ 8·10⁴ Mgσ blows them apart at the first check
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("bad.toml");
    std::fs::write(
        &scene,
        "name = \"bad\"\n[container]\nwidth = 3.0\n[material]\nkn = 2e7\n[integrator]\ndt = 1e-5\n[safety]\ncheck_every = 100\n\
         [[particles]]\nx = 1.5\ny = 0.5\n[[particles]]\nx = 1.5\ny = 1.41\n[protocol]\nkind = \"run\"\nsteps = 100000\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = Command::new(BIN)
        .args(["--quiet", "simulate"])
        .arg(&scene)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("escaped") || err.contains("runaway") || err.contains("NaN"),
        "{err}"
    );
    assert!(err.contains("last good state"), "{err}");
    let csv = std::fs::read_to_string(out.join("final.csv")).unwrap();
    assert!(csv.starts_with("id,x,y,vx,vy,omega,diameter,mass\n"));
    assert_eq!(csv.lines().count(), 3);
}
