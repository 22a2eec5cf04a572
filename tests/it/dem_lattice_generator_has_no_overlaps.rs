//! Regression: the lattice generator once stacked odd rows directly above even rows when the
//! half-spacing shift did not fit between the walls, so rows 0.87 a apart overlapped by up to
//! 7 % of a diameter and the "settling" pile exploded (kinetic energy jumped from 0 to 270 Mgσ
//! in 0.1 time units). Generated packings, lattice or random, must start without overlaps and
//! inside the walls, for any width and polydispersity.

use janssen::dem::{Engine, Scene};

fn check(kind: &str, width: f64, poly: f64, n: usize) {
    let t = format!(
        "seed = 9\n[container]\nwidth = {width}\n[generator]\nkind = \"{kind}\"\nn = {n}\npolydispersity = {poly}\n"
    );
    let s = Scene::parse(&t, "t.toml", &[]).unwrap();
    let e = Engine::from_scene(&s).unwrap();
    assert_eq!(e.n(), n);
    for i in 0..n {
        assert!(
            e.x[i] - e.radius[i] >= 0.0 && e.x[i] + e.radius[i] <= width,
            "{kind} W={width} p={poly}: disk {i} outside"
        );
        assert!(e.y[i] - e.radius[i] >= 0.0);
        for j in i + 1..n {
            let d = (e.x[i] - e.x[j]).hypot(e.y[i] - e.y[j]);
            assert!(
                d >= e.radius[i] + e.radius[j],
                "{kind} W={width} p={poly}: disks {i},{j} overlap"
            );
        }
    }
}

#[test]
fn generated_packings_do_not_overlap() {
    for width in [1.5, 2.3, 3.0, 5.0, 5.7, 8.0, 16.0] {
        for poly in [0.0, 0.1, 0.2] {
            check("lattice", width, poly, 60);
            check("random", width, poly, 30);
        }
    }
}

#[test]
fn a_generated_lattice_settles_without_exploding() {
    let s = Scene::parse(
        "[container]\nwidth = 5.0\n[generator]\nkind = \"lattice\"\nn = 40\npolydispersity = 0.1\n",
        "t.toml",
        &[],
    )
    .unwrap();
    let mut e = Engine::from_scene(&s).unwrap();
    let pe0: f64 = (0..e.n()).map(|i| e.mass[i] * e.y[i]).sum();
    for _ in 0..10 {
        e.run(1000);
        let pe: f64 = (0..e.n()).map(|i| e.mass[i] * e.y[i]).sum();
        // dissipative dynamics: total energy never exceeds the initial potential energy
        assert!(e.kinetic_energy() + pe <= pe0 + 1e-9, "energy grew");
    }
}
