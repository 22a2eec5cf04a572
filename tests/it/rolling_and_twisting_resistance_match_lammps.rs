//! Rolling and twisting resistance (`effects.rolling`, `effects.twisting`) switch the contact
//! law to LAMMPS's `pair_style granular` (`hooke k_n γ_n damping mass_velocity tangential
//! linear_history k_t x_γt μ rolling sds k_r γ_r μ_r twisting marshall|sds …`) and the walls to
//! `fix wall/gran granular` with the same sub-models. Checked against lmp from bit-identical
//! states:
//!
//! - a spinning sphere thrown into a narrow cylinder (D = 3σ) under gravity hits the curved
//!   wall and the floor many times and ends rolling on them: the wall's R_eff (r_w = −2 R_c for
//!   the cylinder, R for the floor), the rolling history turned into the tangent plane, the
//!   twisting cap 2/3 a μ |F_n| and the torque order (tangential, twisting, rolling) — one body,
//!   so to the last bits (|Δx| < 1e-12);
//! - an oblique collision of two spinning spheres of different sizes (R_eff = R_i R_j/(R_i+R_j),
//!   torque arm R − δ/2, `twisting sds`), sliding and sticking;
//! - a settling pile of 40 polydisperse spheres (3000 steps, |Δx| ≤ 1e-10 as for the base law,
//!   tests/settling_pile_3d_matches_lammps.rs);
//!
//! - a small deposition written by `janssen lammps deck --scene` (`pair_style granular`, `fix
//!   wall/gran granular … contacts`) settles each grain after the same number of steps as
//!   `janssen simulate`, with the same floor force;
//!
//! and, engine only, the physics the terms exist for: a sphere rolling without slip on the
//! floor rolls on for ever under the paper's law, and stops under rolling resistance, within
//! the distance its kinetic energy pays for against the rolling torque R μ_r F_n.

// the gate and the CLI helpers are in tests/it/common.rs, the 3D scenes in common3d.rs
use crate::common::{self, lmp_or_skip};
use crate::common3d::*;

const CYL: &str = "dimension = 3\n[container]\nkind = \"cylinder\"\ndiameter = 3.0\n\
    [effects]\nrolling = true\ntwisting = true\n\
    [material]\nmu = 0.3\nmu_wall = 0.25\nmu_r = 0.1\nkr = 20000.0\ngamma_r = 3.0\n\
    [protocol]\nkind = \"run\"\nsteps = 30000\n";

#[test]
fn spinning_sphere_with_rolling_and_twisting_resistance_agrees_with_lmp() {
    if !lmp_or_skip("rolling_and_twisting_resistance_match_lammps") {
        return;
    }
    let s = scene(&scene_text(
        CYL,
        &[Sphere {
            pos: [0.3, -0.2, 0.9],
            vel: [1.5, 0.8, -1.0],
            omega: [4.0, -6.0, 10.0],
            d: 1.0,
        }],
    ));
    // count the wall hits along the way in the engine alone
    let mut e = janssen::dem::Engine3::from_scene(&s).unwrap();
    let (mut side, mut floor, mut was) = (0, 0, (0, 0, 0));
    for _ in 0..30000 {
        e.step();
        let now = contact_counts(&e);
        side += usize::from(now.1 > was.1);
        floor += usize::from(now.2 > was.2);
        was = now;
    }
    let c = compare_with_lmp(&s, 30000);
    assert!(c
        .engine
        .terms()
        .contains(&janssen::dem::Term::RollingResistance));
    eprintln!(
        "sphere in cylinder, rolling + twisting: {side} side-wall and {floor} floor contacts began; max |Δx| = {:e}, |Δv| = {:e}, |Δω| = {:e}; ω = {:?}",
        c.dx, c.dv, c.dw, c.engine.omega[0]
    );
    assert!(
        side >= 2 && floor >= 2,
        "the sphere must hit both walls more than once"
    );
    assert!(c.dx < 1e-12, "positions differ by {:e}", c.dx);
    assert!(c.dv < 1e-10 && c.dw < 1e-10, "Δv {:e}, Δω {:e}", c.dv, c.dw);
}

#[test]
fn oblique_collision_with_rolling_and_sds_twisting_agrees_with_lmp() {
    if !lmp_or_skip("rolling_and_twisting_resistance_match_lammps") {
        return;
    }
    for mu in ["0.3", "2.0"] {
        let s = janssen::dem::Scene::load(
            "models/scenes/collision3d.toml",
            &[
                format!("material.mu={mu}"),
                "effects.rolling=true".into(),
                "effects.twisting=true".into(),
                "material.mu_r=0.2".into(),
                "material.twist_model=\"sds\"".into(),
                "material.k_tw=50.0".into(),
                "material.gamma_tw=0.5".into(),
                "material.mu_tw=0.05".into(),
            ],
        )
        .unwrap();
        let c = compare_with_lmp(&s, s.protocol.run_steps());
        eprintln!(
            "μ = {mu}: max |Δx| = {:e}, |Δv| = {:e}, |Δω| = {:e}; ω_A = {:?}",
            c.dx, c.dv, c.dw, c.engine.omega[0]
        );
        assert!(
            (c.lmp[0][6] - 2.0).abs() > 0.1,
            "the collision must change the spins"
        );
        assert!(c.dx < 1e-12, "μ = {mu}: positions differ by {:e}", c.dx);
        assert!(
            c.dv < 1e-10 && c.dw < 1e-10,
            "μ = {mu}: Δv {:e}, Δω {:e}",
            c.dv,
            c.dw
        );
    }
}

const PILE: &str = "dimension = 3\n[container]\nkind = \"cylinder\"\ndiameter = 3.5\n\
    [effects]\nrolling = true\ntwisting = true\n\
    [material]\nmu = 0.2\nmu_r = 0.1\n[protocol]\nkind = \"run\"\nsteps = 3000\n";

#[test]
fn settling_pile_with_rolling_and_twisting_resistance_agrees_with_lmp() {
    if !lmp_or_skip("rolling_and_twisting_resistance_match_lammps") {
        return;
    }
    let loose = loose_pile(3.5, 8, 1.12, 0.1, 0.5, 2.0, 7);
    let poured = lmp_only(&scene(&scene_text(PILE, &loose)), 50_000);
    let d: Vec<f64> = loose.iter().map(|s| s.d).collect();
    let s = scene(&scene_text(PILE, &spheres_from_rows(&poured, &d)));
    let c = compare_with_lmp(&s, 3000);
    let (p, w, f) = contact_counts(&c.engine);
    eprintln!(
        "40 spheres with rolling + twisting, 3000 steps: max |Δx| = {:e}, |Δv| = {:e}, |Δω| = {:e}; contacts {p} pair, {w} side, {f} floor",
        c.dx, c.dv, c.dw
    );
    assert!(
        p >= 40 && w >= 10 && f >= 3,
        "the pile must be dense: {p} {w} {f}"
    );
    assert!(c.dx <= 1e-10, "positions differ by {:e}", c.dx);
}

/// A sphere on the floor of a wide cylinder, rolling without slip at speed `v` along x.
fn roller(extra: &str, v: f64) -> janssen::dem::Engine3 {
    let text = format!(
        "dimension = 3\n[container]\nkind = \"cylinder\"\ndiameter = 20.0\n{extra}\
         [[particles]]\nx = -5.0\ny = 0.0\nz = 0.49999\nvx = {v}\nomega_y = {}\n",
        2.0 * v
    );
    janssen::dem::Engine3::from_scene(&scene(&text)).unwrap()
}

#[test]
fn rolling_resistance_stops_a_rolling_sphere() {
    let v = 0.5;
    // the paper's law: no slip, so nothing slows it down
    let mut free = roller("", v);
    free.run(100_000);
    assert!(
        (free.vx[0] - v).abs() < 1e-3 * v,
        "without rolling resistance it keeps rolling: vx = {}",
        free.vx[0]
    );
    // with rolling resistance it stops, within the distance its kinetic energy pays for
    let mu_r = 0.1;
    let mut e = roller(
        &format!("[effects]\nrolling = true\n[material]\nmu_r = {mu_r}\n"),
        v,
    );
    let x0 = e.x[0];
    e.run(100_000);
    let (m, r) = (e.mass[0], e.radius[0]);
    // KE of rolling without slip, (1/2 + 1/5) m v², against the torque r μ_r m g over the
    // rolling angle x/r: x_stop = 0.7 v² / μ_r
    let x_stop = 0.7 * v * v / mu_r;
    let travelled = e.x[0] - x0;
    eprintln!(
        "rolling resistance μ_r = {mu_r}: travelled {travelled:.4}σ (energy bound {x_stop:.4}σ), vx = {:e}, ω_y = {:e}",
        e.vx[0], e.omega[0][1]
    );
    assert!(
        e.vx[0].abs() < 1e-3 && e.omega[0][1].abs() < 2e-3,
        "it must stop"
    );
    assert!(
        travelled > 0.5 * x_stop && travelled < 1.05 * x_stop,
        "travelled {travelled} vs {x_stop} (m = {m}, r = {r})"
    );
}

#[test]
fn checkpoint_carries_rolling_and_twisting_history_bit_for_bit() {
    use janssen::dem::output::{Checkpoint, RunTotals};
    let loose = loose_pile(3.5, 3, 1.12, 0.1, 0.5, 2.0, 3);
    let s = scene(&scene_text(PILE, &loose));
    let mut e = janssen::dem::Engine3::from_scene(&s).unwrap();
    e.run(20_000);
    let ck = Checkpoint {
        scene_hash: 7,
        done: 0,
        state: e.snapshot(),
        rows: vec![],
        wall_rows: vec![],
        readings: vec![],
        totals: RunTotals::default(),
        lengths: vec![],
    };
    let st = &ck.state;
    assert!(!st.pair_roll.is_empty() && st.pair_twist.len() == st.pair_roll.len());
    assert!(st.pair_roll.iter().any(|h| h.iter().any(|c| *c != 0.0)));
    let back = Checkpoint::<janssen::dem::dim::Three>::from_bytes(&ck.to_bytes()).unwrap();
    assert_eq!(back, ck);
    let mut f = janssen::dem::Engine3::from_scene(&s).unwrap();
    f.restore(&back.state).unwrap();
    e.run(3000);
    f.run(3000);
    assert_eq!((&e.x, &e.z, &e.omega), (&f.x, &f.z, &f.omega));
    assert_eq!(e.snapshot(), f.snapshot());
    // a state without them does not restore into an engine that needs them
    let mut plain = back.state.clone();
    plain.pair_roll.clear();
    assert_eq!(f.restore(&plain).unwrap_err().exit_code(), 2);
}

/// lmp's rows after `steps` steps of the engine's state under `law`.
fn lmp_with_law(
    e: &janssen::dem::Engine3,
    law: janssen::lammps::rundeck::Law,
    steps: u64,
) -> Vec<Vec<f64>> {
    use janssen::lammps::rundeck::{run_state, write_run_deck, DeckOptions};
    let dir = tempfile::tempdir().unwrap();
    let opts = DeckOptions {
        steps,
        dump_every: steps,
        skin: 0.1,
        ..Default::default()
    };
    let mut st = run_state(e);
    st.law = law;
    write_run_deck(&st, dir.path(), &opts, "law comparison").unwrap();
    janssen::lammps::lmp::run_lmp(dir.path()).unwrap();
    janssen::lammps::lmp::read_last_frame_3d(&dir.path().join(&opts.dump_file))
        .unwrap()
        .rows
}

/// The paper's law written as `pair granular` (`hooke … damping mass_velocity tangential
/// linear_history …`, with `rolling sds 0 0 0`, which adds nothing) is not `gran/hooke/history`
/// to round-off: on the dense 40-sphere pile, 3000 steps in lmp alone, the two differ far above
/// round-off (3e-13 for the same law in both codes above; collisions amplify any difference)
/// but stay the same packing, because the two forms differ only in the torque arm (R − δ/2
/// against R) and in how the shear history is turned into the tangent plane. Measured: max
/// |Δx| = 2.6e-5, |Δv| = 4e-3, |Δω| = 9e-3.
#[test]
fn paper_law_in_pair_granular_form_is_close_to_but_not_gran_hooke_history() {
    if !lmp_or_skip("rolling_and_twisting_resistance_match_lammps") {
        return;
    }
    const BASE: &str = "dimension = 3\n[container]\nkind = \"cylinder\"\ndiameter = 3.5\n\
        [material]\nmu = 0.2\n[protocol]\nkind = \"run\"\nsteps = 3000\n";
    let loose = loose_pile(3.5, 8, 1.12, 0.1, 0.5, 2.0, 7);
    let poured = lmp_only(&scene(&scene_text(BASE, &loose)), 50_000);
    let d: Vec<f64> = loose.iter().map(|s| s.d).collect();
    let e = janssen::dem::Engine3::from_scene(&scene(&scene_text(
        BASE,
        &spheres_from_rows(&poured, &d),
    )))
    .unwrap();
    let law = janssen::lammps::rundeck::Law::of(&e);
    let hooke = lmp_with_law(&e, law, 3000);
    let mut granular = law;
    granular.rolling = Some(janssen::dem::granular::RollParams {
        k: 0.0,
        gamma: 0.0,
        mu: 0.0,
    });
    let gran = lmp_with_law(&e, granular, 3000);
    let (dx, dv, dw) = max_diff(&hooke, &gran);
    eprintln!(
        "gran/hooke/history vs pair granular (same parameters), 40 spheres, 3000 steps: max |Δx| = {dx:e}, |Δv| = {dv:e}, |Δω| = {dw:e}"
    );
    assert!(dx > 1e-9, "the two forms agree to round-off ({dx:e})");
    assert!(dx < 1e-3, "the two forms give different packings ({dx:e})");
}

#[test]
fn deposition_deck_with_rolling_and_twisting_reruns_the_engine_deposition() {
    const SCENE: &str = "models/scenes/deposit3d-small.toml";
    const SETS: [&str; 6] = [
        "protocol.n_insert=4",
        "protocol.max_steps=30000",
        "effects.rolling=true",
        "effects.twisting=true",
        "material.mu_r=0.1",
        "output.snapshot=false",
    ];
    let dir = tempfile::tempdir().unwrap();
    let deck_dir = dir.path().join("deck");
    let o = common::janssen_sets(
        &[
            "lammps",
            "deck",
            "--scene",
            SCENE,
            "--out",
            deck_dir.to_str().unwrap(),
        ],
        &SETS,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(deck_dir.join("in.deposit")).unwrap();
    for must in [
        "pair_style granular\npair_coeff * * hooke 200000 50 damping mass_velocity tangential linear_history 57142.857142857145 0.5 0.2 rolling sds 57142.857142857145 12.5 0.1 twisting marshall\n",
        "fix side all wall/gran granular hooke 200000 50 damping mass_velocity tangential linear_history 57142.857142857145 0.5 0.2 rolling sds 57142.857142857145 12.5 0.1 twisting marshall zcylinder 2 contacts\n",
        "fix floor all wall/gran granular hooke",
    ] {
        assert!(text.contains(must), "deck lacks {must}");
    }
    let sim = dir.path().join("sim");
    let o = common::janssen_sets(
        &["--quiet", "simulate", SCENE, "--out", sim.to_str().unwrap()],
        &SETS,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (head, dem) = common::read_csv(&sim.join("deposit.csv"));
    let col = |k: &str| head.iter().position(|h| h == k).unwrap();
    assert_eq!(dem.len(), 4);
    if !lmp_or_skip("rolling_and_twisting_resistance_match_lammps") {
        return;
    }
    janssen::lammps::lmp::run_lmp_deck(&deck_dir, "in.deposit").unwrap();
    let records: Vec<String> = std::fs::read_to_string(deck_dir.join("log.lammps"))
        .unwrap()
        .lines()
        .filter(|l| l.starts_with("JANSSEN_RECORD"))
        .map(String::from)
        .collect();
    assert_eq!(records.len(), dem.len());
    let field = |r: &str, k: &str| -> f64 {
        r.split_whitespace()
            .find_map(|t| t.strip_prefix(&format!("{k}=")))
            .unwrap()
            .parse()
            .unwrap()
    };
    for (k, (r, d)) in records.iter().zip(&dem).enumerate() {
        let (steps_l, steps_e) = (field(r, "steps"), d[col("steps")]);
        let (base_l, base_e) = (field(r, "base_fz"), d[col("apparent_mass_M")]);
        eprintln!(
            "insertion {}: lmp steps {steps_l}, base {base_l}; engine steps {steps_e}, apparent mass {base_e}",
            k + 1
        );
        assert_eq!(steps_l, steps_e, "insertion {}: steps differ", k + 1);
        assert!(
            (base_l - base_e).abs() < 1e-6,
            "insertion {}: base force {base_l} vs {base_e}",
            k + 1
        );
    }
}
