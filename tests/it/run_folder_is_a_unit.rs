//! A run folder is a unit: `janssen simulate` into a folder that holds a finished run, or a
//! killed run's checkpoint, refuses (exit 2, naming the folder, `--resume` / `--force`);
//! `--force` replaces it so that no file of the old run is left beside the new one;
//! `janssen sweep` refuses a folder holding runs of another scene, and any bad swept value,
//! before it runs anything.

use crate::common::janssen;
use std::path::Path;

const SCENE: &str = "models/scenes/deposit-small.toml";

fn simulate(out: &Path, extra: &[&str]) -> std::process::Output {
    let mut a = vec![
        "simulate",
        SCENE,
        "--out",
        out.to_str().unwrap(),
        "--threads",
        "1",
        "--quiet",
        "--set",
        "protocol.n_insert=2",
        "--set",
        "protocol.max_steps=20000",
    ];
    a.extend(extra);
    janssen(&a)
}

fn err(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    v.sort();
    v
}

#[test]
fn simulate_refuses_a_folder_holding_a_run_and_force_replaces_it_whole() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let r = simulate(&out, &[]);
    assert!(r.status.success(), "{}", err(&r));
    let before = std::fs::read(out.join("deposit.csv")).unwrap();

    // a finished run: refused, nothing touched
    let r = simulate(&out, &["--set", "seed=5"]);
    assert_eq!(r.status.code(), Some(2), "{}", err(&r));
    let e = err(&r);
    assert!(
        e.contains(out.to_str().unwrap()) && e.contains("finished run"),
        "{e}"
    );
    assert!(e.contains("--force"), "{e}");
    assert_eq!(std::fs::read(out.join("deposit.csv")).unwrap(), before);

    // a killed run: refused with both ways out, the checkpoint kept
    std::fs::write(out.join("checkpoint.bin"), b"not really").unwrap();
    let r = simulate(&out, &["--set", "seed=5"]);
    assert_eq!(r.status.code(), Some(2), "{}", err(&r));
    let e = err(&r);
    assert!(
        e.contains("--resume") && e.contains("--force") && e.contains("checkpoint"),
        "{e}"
    );
    assert!(
        out.join("checkpoint.bin").exists(),
        "the checkpoint must survive a refusal"
    );

    // --force: a new run in its place, and only its files (a stray file of the old run goes too)
    std::fs::write(out.join("wall_contacts_h99.csv"), b"old run").unwrap();
    let r = simulate(&out, &["--set", "seed=5", "--force"]);
    assert!(r.status.success(), "{}", err(&r));
    let now = names(&out);
    assert!(!now.contains(&"checkpoint.bin".to_string()), "{now:?}");
    assert!(
        !now.contains(&"wall_contacts_h99.csv".to_string()),
        "{now:?}"
    );
    let scene = std::fs::read_to_string(out.join("scene.toml")).unwrap();
    assert!(scene.contains("seed = 5"), "{scene}");
    assert_ne!(std::fs::read(out.join("deposit.csv")).unwrap(), before);
    // nothing left beside the folder
    assert_eq!(names(dir.path()), vec!["run".to_string()]);

    // --resume and --force together make no sense
    let r = simulate(&out, &["--resume", "--force"]);
    assert_eq!(r.status.code(), Some(2), "{}", err(&r));
}

#[test]
fn sweep_checks_every_value_and_the_folder_before_running_anything() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sw");
    let o = out.to_str().unwrap();
    let base = [
        "sweep",
        SCENE,
        "--seeds",
        "1",
        "--out",
        o,
        "--quiet",
        "--set",
        "protocol.n_insert=2",
        "--set",
        "protocol.max_steps=20000",
    ];
    // a bad value among good ones: refused, no run made
    let mut bad = base.to_vec();
    bad.extend(["--param", "container.width=4,-4"]);
    let r = janssen(&bad);
    assert_eq!(r.status.code(), Some(2), "{}", err(&r));
    assert!(err(&r).contains("nothing was run"), "{}", err(&r));
    assert!(!out.join("container.width=4,seed=1").exists());

    let mut good = base.to_vec();
    good.extend(["--param", "container.width=4"]);
    let r = janssen(&good);
    assert!(r.status.success(), "{}", err(&r));
    // the same sweep again continues it (the finished run is skipped)
    let r = janssen(&good);
    assert!(r.status.success(), "{}", err(&r));
    assert!(String::from_utf8_lossy(&r.stdout).contains("1 already finished"));
    // another scene into the same folder: refused, naming the key
    let mut other = good.clone();
    other.extend(["--set", "material.mu=0.5"]);
    let r = janssen(&other);
    assert_eq!(r.status.code(), Some(2), "{}", err(&r));
    let e = err(&r);
    assert!(e.contains("material.mu") && e.contains("--force"), "{e}");
    // --force replaces it
    other.push("--force");
    let r = janssen(&other);
    assert!(r.status.success(), "{}", err(&r));
    let scene = std::fs::read_to_string(out.join("container.width=4,seed=1/scene.toml")).unwrap();
    assert!(scene.contains("mu = 0.5"), "{scene}");

    // a sweep into the folder of a single run is refused
    let single = dir.path().join("single");
    let r = simulate(&single, &[]);
    assert!(r.status.success(), "{}", err(&r));
    let mut into = good.clone();
    let k = into.iter().position(|a| *a == o).unwrap();
    let s = single.to_str().unwrap().to_string();
    into[k] = &s;
    let r = janssen(&into);
    assert_eq!(r.status.code(), Some(2), "{}", err(&r));
    assert!(err(&r).contains("single run"), "{}", err(&r));
}

#[test]
fn a_folder_another_process_is_writing_is_refused_and_left_alone() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let r = simulate(&out, &[]);
    assert!(r.status.success(), "{}", err(&r));
    let files = names(&out);
    let before = std::fs::read(out.join("deposit.csv")).unwrap();

    // this test process plays the other writer: it holds the folder
    let hold = janssen::io::run_folder::lock(&out).unwrap();
    for extra in [&["--resume"][..], &["--force", "--set", "seed=7"][..]] {
        let r = simulate(&out, extra);
        assert_eq!(r.status.code(), Some(2), "{extra:?}: {}", err(&r));
        let e = err(&r);
        assert!(
            e.contains(out.to_str().unwrap()) && e.contains("in use"),
            "{extra:?}: {e}"
        );
        assert_eq!(names(&out), files, "{extra:?}");
        assert_eq!(std::fs::read(out.join("deposit.csv")).unwrap(), before);
    }
    drop(hold);
    let r = simulate(&out, &["--resume"]);
    assert!(r.status.success(), "{}", err(&r));

    // a sweep whose unfinished run another process is writing: that run is not touched, the
    // sweep says why and fails; once the folder is free, the same command finishes it
    let sw = dir.path().join("sw");
    let tmp = sw.join(".tmp-seed1");
    std::fs::create_dir_all(&tmp).unwrap();
    let sweep = [
        "sweep",
        SCENE,
        "--seeds",
        "1",
        "--layout",
        "seed{seed}",
        "--out",
        sw.to_str().unwrap(),
        "--quiet",
        "--set",
        "protocol.n_insert=2",
        "--set",
        "protocol.max_steps=20000",
    ];
    let hold = janssen::io::run_folder::lock(&tmp).unwrap();
    let status = |seeds: &str| {
        let mut a = sweep.to_vec();
        a[3] = seeds;
        a.push("--status");
        let r = janssen(&a);
        assert!(r.status.success(), "{}", err(&r));
        String::from_utf8_lossy(&r.stdout).to_string()
    };
    let st = status("2");
    assert!(
        st.contains("seed1") && st.contains("unfinished: 0 grains") && st.contains("running now"),
        "{st}"
    );
    assert!(st.contains("seed2") && st.contains("not started"), "{st}");
    assert!(
        st.contains("0 finished, 1 unfinished (1 running now), 1 not started"),
        "{st}"
    );
    assert!(
        names(&tmp).is_empty(),
        "--status wrote into the run: {:?}",
        names(&tmp)
    );
    let r = janssen(&sweep);
    assert!(!r.status.success(), "{}", err(&r));
    assert!(err(&r).contains("in use"), "{}", err(&r));
    assert!(names(&tmp).is_empty(), "{:?}", names(&tmp));
    assert!(!sw.join("seed1").exists());
    drop(hold);
    let r = janssen(&sweep);
    assert!(r.status.success(), "{}", err(&r));
    assert!(sw.join("seed1/metrics.json").exists());
    let st = status("2");
    assert!(
        st.contains("1 finished, 0 unfinished (0 running now), 1 not started"),
        "{st}"
    );
    assert!(!sw.join("seed2").exists() && !sw.join(".tmp-seed2").exists());
}
