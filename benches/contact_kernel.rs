//! The contact kernels side by side on the shipped settled column of 500 spheres (D = 6σ,
//! μ = 0.2, about 1000 pair and 300 wall contacts; `models/scenes/column500.toml`): 1000 steps
//! of `EngineN::run` on one thread with the contacts evaluated one at a time (`Scalar`, the
//! kernel before the block kernel), in blocks with the instructions every x86-64 has
//! (`Baseline`: SSE2, two lanes), in blocks with AVX2 (`Avx2`, four lanes) and in blocks with
//! the widest lanes the CPU has (`Auto`, the default: AVX-512, eight lanes, where the CPU has
//! it; on a CPU without AVX2 it is the scalar loop). All give the same bits (`tests/it/lane_kernel_gives_scalar_bits.rs`);
//! the benchmark says what the blocks buy. Run: `cargo bench --bench contact_kernel`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use janssen::dem::{ContactKernel, Engine3, Scene};

fn engine(kernel: ContactKernel) -> Engine3 {
    let scene = Scene::load("models/scenes/column500.toml", &[]).unwrap();
    let mut e = Engine3::from_scene(&scene).unwrap();
    e.set_threads(1);
    e.set_contact_kernel(kernel);
    e.run(2000); // the contacts rebuild their shear history (the CSV carries none)
    e
}

fn bench(c: &mut Criterion) {
    let steps = 1000;
    let mut g = c.benchmark_group("column500_1000_steps_1_thread");
    g.throughput(Throughput::Elements(500 * steps));
    g.sample_size(20);
    for (name, kernel) in [
        ("scalar", ContactKernel::Scalar),
        ("blocks_sse2", ContactKernel::Baseline),
        ("blocks_avx2", ContactKernel::Avx2),
        ("blocks_auto_widest", ContactKernel::Auto),
    ] {
        let mut e = engine(kernel);
        g.bench_function(name, |b| b.iter(|| e.run(steps)));
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
