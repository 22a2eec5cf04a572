//! The same scene run in this engine and in the real `lmp` (Debian LAMMPS, GRANULAR) from
//! bit-identical initial states must agree to round-off: gran/hooke/history with friction and
//! rotation, side walls and floor with wall friction, gravity, `nve/sphere disc`. Forces are
//! summed in a different order in the two codes, so agreement is to round-off, not bits; the
//! collisions amplify round-off exponentially (measured on a 30-disk settling slot: 0 at 2.5
//! time units, 2e-12 at 3, 3e-9 at 3.5, 2e-6 at 4 without rotation; faster with rotation, where
//! a Coulomb-cap branch flip turns round-off into an O(dt) difference), so the runs stop at
//! 2–2.5 time units, before the amplification.
//! Skipped, with a printed reason, when `lmp` is not on PATH (a failure under CI=true).

use crate::common::lmp_or_skip;
use crate::common::scene;
use janssen::dem::Engine;
use janssen::lammps::deck2d::{read_last_frame, run_lmp, write_deck, DeckOptions};

fn compare(text: &str, steps: u64) -> (f64, f64, Vec<[f64; 5]>) {
    let dir = tempfile::tempdir().unwrap();
    let s = scene(text);
    let mut e = Engine::from_scene(&s).unwrap();
    let opts = DeckOptions {
        steps,
        dump_every: steps,
        skin: s.integrator.skin,
        ..Default::default()
    };
    write_deck(&e, dir.path(), &opts).unwrap();
    run_lmp(dir.path()).unwrap();
    let f = read_last_frame(&dir.path().join(&opts.dump_file)).unwrap();
    assert_eq!(f.step, steps);
    e.run(steps);
    let c = e.contacts();
    eprintln!(
        "contacts at the end: {} ({} with walls)",
        c.len(),
        c.iter().filter(|c| c.j.is_none()).count()
    );
    let (mut dx, mut dv) = (0.0f64, 0.0f64);
    for i in 0..e.n() {
        let a = f.atoms[i];
        dx = dx.max((a[0] - e.x[i]).abs()).max((a[1] - e.y[i]).abs());
        dv = dv.max((a[2] - e.vx[i]).abs()).max((a[3] - e.vy[i]).abs());
        if e.flags.rotation {
            dv = dv.max((a[4] - e.omega[i]).abs());
        }
    }
    (dx, dv, f.atoms)
}

#[test]
fn settling_slot_agrees_with_lmp() {
    if !lmp_or_skip("settling_slot_agrees_with_lmp") {
        return;
    }
    let text = "name = \"lmp-compare\"\nseed = 3\n[container]\nwidth = 5.0\n\
        [generator]\nkind = \"lattice\"\nn = 40\npolydispersity = 0.1\n\
        [[particles]]\nx = 2.5\ny = 14.0\nvx = 0.3\nvy = -2.0\nomega = 1.5\n";
    let (dx, dv, _) = compare(text, 20000);
    eprintln!("lmp vs engine after 20000 steps (40+1 disks, friction, rotation, walls): max |Δx| = {dx:.3e}, max |Δv| = {dv:.3e}");
    assert!(dx < 1e-10, "positions differ by {dx}");
}

#[test]
fn collisions_agree_with_lmp_bitwise() {
    if !lmp_or_skip("collisions_agree_with_lmp_bitwise") {
        return;
    }
    // The restitution protocols of docs/physics.md §4 run in lmp itself (e_n from the dump must
    // be the table's numbers) and in the engine: a single force per disk, so the sums cannot be
    // reordered and agreement must be exact.
    let base = "[integrator]\ndt=1e-4\n[material]\ndensity=1.0\ngamma_t=0.0\nmu=0.0\n[effects]\ngravity=false\nfriction=false\nwall_friction=false\n";
    let pair = format!("{base}[container]\nside_walls=false\nbottom=false\n[[particles]]\nx=3.0\ny=5.0\nvx=0.5\n[[particles]]\nx=4.0\ny=5.0\nvx=-0.5\n");
    let (dx, dv, lmp) = compare(&pair, 200);
    let e_lmp = -(lmp[0][2] - lmp[1][2]);
    eprintln!("lmp disk-disk e_n = {e_lmp:.8} (docs/physics.md §4: 0.90008751)");
    assert!((e_lmp - 0.90008751).abs() < 5e-9);
    eprintln!("pair collision: max |Δx| = {dx:e}, |Δv| = {dv:e}");
    assert_eq!(dx, 0.0);
    assert_eq!(dv, 0.0);
    let wall = format!(
        "{base}[container]\nside_walls=false\nbottom=true\n[[particles]]\nx=3.0\ny=0.6\nvy=-1.0\n"
    );
    let (dx, dv, lmp) = compare(&wall, 1200);
    let e_lmp = lmp[0][3];
    eprintln!("lmp disk-wall e_n = {e_lmp:.8} (docs/physics.md §4: 0.85681827)");
    assert!((e_lmp - 0.85681827).abs() < 5e-9);
    eprintln!("wall collision: max |Δx| = {dx:e}, |Δv| = {dv:e}");
    assert_eq!(dx, 0.0);
    assert_eq!(dv, 0.0);
}

#[test]
fn reduced_scenes_agree_with_lmp() {
    if !lmp_or_skip("reduced_scenes_agree_with_lmp") {
        return;
    }
    // The deck's other branches: no rotation (`fix nve`), no friction (μ = 0 in LAMMPS, no
    // tangential term here), no damping (γ = 0), no gravity with moving disks.
    let base = "seed = 8\n[container]\nwidth = 5.0\n[generator]\nkind = \"lattice\"\nn = 30\npolydispersity = 0.1\n";
    for extra in [
        "[effects]\nrotation = false\n",
        "[effects]\nfriction = false\nwall_friction = false\n",
        "[effects]\ndamping = false\nfriction = false\nwall_friction = false\nrotation = false\n",
    ] {
        let (dx, _, _) = compare(&format!("{base}{extra}"), 25000);
        eprintln!("{}: max |Δx| = {dx:.3e}", extra.replace('\n', " "));
        assert!(dx < 1e-10, "{extra}: {dx}");
    }
}
