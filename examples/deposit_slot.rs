//! Drive the DEM engine from Rust: sequential deposition of disks into a 5σ slot (the shipped
//! scene `models/scenes/deposit-small.toml`, here 20 insertions), printing one record per
//! insertion as the protocol hands it over — what the studies do with the relaxed pile.
//!
//! ```sh
//! cargo run --release --example deposit_slot
//! ```
//!
//! The contact law and the protocol: docs/physics.md §4, §5; scenes and outputs: docs/dem.md.

use janssen::dem::protocols::{deposit, Guard};
use janssen::dem::{Engine, Scene};
use std::path::Path;

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(e.exit_code());
    }
}

fn run() -> janssen::Result<()> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/scenes/deposit-small.toml");
    let scene = Scene::load(&path, &["protocol.n_insert=20".into()])?;
    let mut eng = Engine::from_scene(&scene)?;
    let mut guard = Guard::from_scene(&scene);
    let p = deposit::DepositParams::from_scene(&scene);
    println!("n,height_sigma,added_mass_M,apparent_mass_M,wall_friction_M,kinetic_energy,steps");
    let mut last_ratio = 1.0;
    deposit::deposit(&mut eng, &mut guard, &p, 0, |_eng, rec| {
        // rec: n, height, added_mass, apparent_mass, wall_friction, kinetic_energy, steps,
        // relax, wall_contacts; the engine is the relaxed pile.
        println!("{}", rec.csv_row());
        last_ratio = rec.apparent_mass / rec.added_mass;
        Ok(())
    })?;
    println!(
        "{} disks, pile top {:.3}σ, m_a/m = {last_ratio:.4}",
        eng.n(),
        eng.top()
    );
    Ok(())
}
