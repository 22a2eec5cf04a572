//! Frictionless vs frictional throughput on the same settled packing (304 disks, channel
//! width 16σ): the frictionless engine has no shear-history store and does no tangential work,
//! so it must be measurably faster. Also the full frictional engine with rotation off.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use janssen::dem::protocols::{relax::relax, Guard, RelaxParams};
use janssen::dem::scene::Particle;
use janssen::dem::{Engine, Scene};

fn settled() -> Vec<Particle> {
    let s = Scene::load("models/scenes/channel300.toml", &[]).unwrap();
    let mut e = Engine::from_scene(&s).unwrap();
    let mut g = Guard::from_scene(&s);
    let p = RelaxParams {
        ke_per_disk: 1e-5,
        max_force: 0.0,
        check_every: 2000,
        max_steps: 80_000,
        rule: janssen::dem::scene::Equilibrium::MeanKe,
        force_tol: 0.0,
        new_from: usize::MAX,
    };
    relax(&mut e, &mut g, &p).unwrap();
    (0..e.n())
        .map(|i| Particle {
            x: e.x[i],
            y: e.y[i],
            diameter: 2.0 * e.radius[i],
            z: 0.0,
            vx: 0.0,
            vy: 0.0,
            vz: 0.0,
            omega_x: 0.0,
            omega_y: 0.0,
            omega_z: 0.0,
        })
        .collect()
}

fn engine(particles: &[Particle], sets: &[&str]) -> Engine {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let mut s = Scene::load("models/scenes/channel300.toml", &sets).unwrap();
    s.generator = None;
    s.particles = particles.to_vec();
    let mut e = Engine::from_scene(&s).unwrap();
    e.run(2000); // let the contacts build up their history
    e
}

fn bench(c: &mut Criterion) {
    let p = settled();
    let steps = 200u64;
    let mut g = c.benchmark_group("settled_channel_304");
    g.throughput(Throughput::Elements(steps * p.len() as u64));
    g.sample_size(20);
    for (name, sets) in [
        ("frictional", vec![]),
        ("frictional_no_rotation", vec!["effects.rotation=false"]),
        (
            "frictionless",
            vec![
                "effects.friction=false",
                "effects.wall_friction=false",
                "effects.rotation=false",
            ],
        ),
    ] {
        let mut e = engine(&p, &sets);
        g.bench_function(name, |b| b.iter(|| e.run(steps)));
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
