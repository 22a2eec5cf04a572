//! The 3D pair and wall contacts run through a block kernel written for SIMD lanes (every deposition:
//! friction, rotation and damping on). It must give the bits of the one-contact-at-a-time
//! kernel the LAMMPS comparisons were made with, in every branch of the law: contacts inside
//! the Coulomb cone, contacts at the cap with a history, and contacts at the cap with no
//! history yet (where the tangential force is zero, LAMMPS's `shrmag != 0` test). A mixed,
//! violently moving packing of polydisperse spheres exercises all three; the forces of the
//! first evaluation (history not updated, as LAMMPS's setup) and the whole state after 3000
//! steps are compared bit for bit, serial and on two threads, for every width of lanes the CPU
//! has (`Auto` takes the widest: AVX-512 or AVX2).

use janssen::dem::{ContactKernel, Engine3, Scene};

/// 5 × 5 × 10 spheres on a lattice of spacing 1 in a D = 6σ cylinder, diameters 1 ± 0.004
/// (about half the lattice neighbours overlap, by up to 0.004σ), random velocities (±v) and
/// spins (±3v).
fn engine(kernel: ContactKernel, threads: usize, v: f64) -> Engine3 {
    let mut text = String::from(
        "dimension = 3\n[container]\nkind = \"cylinder\"\ndiameter = 6.0\n\
         [integrator]\ndt = 1e-4\nskin = 0.1\n",
    );
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    let mut u = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for iz in 0..10 {
        for iy in 0..5 {
            for ix in 0..5 {
                let (x, y, z) = (ix as f64 - 2.0, iy as f64 - 2.0, 0.6 + iz as f64);
                text += &format!(
                    "[[particles]]\nx = {x}\ny = {y}\nz = {z}\ndiameter = {}\n\
                     vx = {}\nvy = {}\nvz = {}\nomega_x = {}\nomega_y = {}\nomega_z = {}\n",
                    1.0 + 0.004 * u(),
                    v * u(),
                    v * u(),
                    v * u(),
                    3.0 * v * u(),
                    3.0 * v * u(),
                    3.0 * v * u()
                );
            }
        }
    }
    let mut e = Engine3::from_scene(&Scene::parse(&text, "lanes.toml", &[]).unwrap()).unwrap();
    e.set_contact_kernel(kernel);
    e.set_threads(threads);
    e
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn state(e: &Engine3) -> Vec<Vec<u64>> {
    let flat = |w: &[[f64; 3]]| w.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
    vec![
        bits(&e.x),
        bits(&e.y),
        bits(&e.z),
        bits(&e.vx),
        bits(&e.vy),
        bits(&e.vz),
        bits(&e.fx),
        bits(&e.fy),
        bits(&e.fz),
        flat(&e.omega),
        flat(&e.torque),
        flat(&e.list.shear),
        flat(
            &(0..e.n())
                .flat_map(|i| {
                    let (s, f) = e.wall_history(i);
                    [s, f]
                })
                .collect::<Vec<_>>(),
        ),
        e.wall_totals
            .iter()
            .flat_map(|t| {
                t.force
                    .iter()
                    .chain(&t.tangential)
                    .map(|x| x.to_bits())
                    .chain([t.contacts as u64])
            })
            .collect(),
    ]
}

#[test]
fn first_evaluation_has_scalar_bits_in_every_branch_of_the_law() {
    let mut scalar = engine(ContactKernel::Scalar, 1, 2.0);
    scalar.compute_forces(false);
    // the three branches occur: no history yet, so a contact at the cap has a zero tangential
    // force and one inside the cone the (nonzero) dashpot force
    let pairs: Vec<_> = scalar
        .contacts()
        .into_iter()
        .filter(|c| c.j.is_some())
        .collect();
    let zero = pairs.iter().filter(|c| c.ft_v == [0.0; 3]).count();
    eprintln!(
        "{} pair contacts, {zero} at the cap with no history",
        pairs.len()
    );
    assert!(pairs.len() > 100, "{} pair contacts", pairs.len());
    assert!(
        zero > 10 && zero < pairs.len() - 10,
        "{zero} of {}",
        pairs.len()
    );
    assert!(scalar.fx.iter().any(|f| *f != 0.0));
    for kernel in [
        ContactKernel::Auto,
        ContactKernel::Avx2,
        ContactKernel::Baseline,
    ] {
        let mut lanes = engine(kernel, 1, 2.0);
        lanes.compute_forces(false);
        assert_eq!(state(&lanes), state(&scalar), "{kernel:?}");
    }
}

/// The shipped settled column of 500 spheres (about 1000 contacts), every grain kicked with
/// a random velocity (±0.3) and spin (±1): the contacts slide, stick and open.
fn kicked_column(kernel: ContactKernel, threads: usize) -> Engine3 {
    let scene = Scene::load("models/scenes/column500.toml", &[]).unwrap();
    let mut e = Engine3::from_scene(&scene).unwrap();
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    let mut u = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for i in 0..e.n() {
        e.vx[i] = 0.3 * u();
        e.vy[i] = 0.3 * u();
        e.vz[i] = 0.3 * u();
        e.omega[i] = [u(), u(), u()];
    }
    e.set_contact_kernel(kernel);
    e.set_threads(threads);
    e
}

#[test]
fn three_thousand_steps_have_scalar_bits_serial_and_threaded() {
    let mut scalar = kicked_column(ContactKernel::Scalar, 1);
    scalar.run(3000);
    // the run reaches the cap with a history: |F_t| = μ|F_n| on a share of the contacts
    let mu = scalar.tangential.mu;
    let pairs: Vec<_> = scalar
        .contacts()
        .into_iter()
        .filter(|c| c.j.is_some())
        .collect();
    let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let at_cap = pairs
        .iter()
        .filter(|c| c.shear != [0.0; 3] && norm(c.ft_v) >= mu * norm(c.fn_v) * (1.0 - 1e-9))
        .count();
    eprintln!(
        "after 3000 steps: {} pair contacts, {at_cap} sliding",
        pairs.len()
    );
    assert!(pairs.len() > 500, "{} pair contacts", pairs.len());
    assert!(
        at_cap > 20 && at_cap < pairs.len() - 20,
        "{at_cap} of {}",
        pairs.len()
    );
    for (kernel, threads) in [
        (ContactKernel::Auto, 1),
        (ContactKernel::Auto, 2),
        (ContactKernel::Avx2, 1),
        (ContactKernel::Avx2, 2),
        (ContactKernel::Baseline, 1),
    ] {
        let mut lanes = kicked_column(kernel, threads);
        lanes.run(3000);
        assert_eq!(
            state(&lanes),
            state(&scalar),
            "{kernel:?}, {threads} thread(s)"
        );
    }
}
