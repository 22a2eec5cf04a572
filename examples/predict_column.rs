//! Predict a column from Rust: build the paper's simulation model
//! (`models/paper-simulation.toml`) for a few cylinder diameters, solve the depth-dependent
//! Janssen equation, and print m_a/m(h) with the derived quantities (h*, max(m_a/m) − 1 and its
//! closed form, paper Eq. maxan; h_d; m∞).
//!
//! ```sh
//! cargo run --example predict_column            # D = 4, 8, 16σ
//! cargo run --example predict_column -- 6 29    # other diameters (σ)
//! ```
//!
//! The model is described in docs/physics.md §3; the command-line equivalent is
//! `janssen predict --model models/paper-simulation.toml --diameter 8`.

use janssen::continuum::{load_and_build, ModelSpec, Solver};
use std::path::Path;

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(e.exit_code());
    }
}

fn run() -> janssen::Result<()> {
    let model_file = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/paper-simulation.toml");
    let mut diameters = Vec::new();
    for arg in std::env::args().skip(1) {
        let d = arg.parse::<f64>().map_err(|_| {
            janssen::Error::input(
                "argument",
                format!("'{arg}' is not a diameter"),
                "give cylinder diameters in grain diameters σ, e.g. `-- 6 29`",
            )
        })?;
        diameters.push(d);
    }
    if diameters.is_empty() {
        diameters = vec![4.0, 8.0, 16.0];
    }
    let solver = Solver::default(); // exact path, rtol = 1e-12
    let heights = [5.6, 8.0, 10.5, 13.0, 20.0];

    println!("model models/paper-simulation.toml: m_a/m at h (σ), then the derived quantities");
    print!("{:>6}", "D/σ");
    for h in heights {
        print!("{:>9}", format!("h={h}"));
    }
    println!(" |  h*/σ    max−1    maxan   h_d/σ     m∞/M");
    for d in diameters {
        let built = load_and_build(
            &model_file,
            &ModelSpec {
                size: d,
                ..ModelSpec::default()
            },
        )?;
        let model = built.model;
        let ratio = model.ratio(&heights, &solver)?;
        let s = model.summary(&solver)?;
        print!("{d:>6}");
        for r in ratio {
            print!("{r:>9.5}");
        }
        let h_d = s.h_d.map_or("none".to_string(), |h| format!("{h:.3}"));
        let m_inf = s.m_inf.map_or("none".to_string(), |m| format!("{m:.1}"));
        println!(
            " | {:>5.2} {:>8.5} {:>8.5} {:>7} {:>8}",
            s.h_star, s.excess, s.excess_analytic, h_d, m_inf
        );
        for note in &built.notes {
            println!("       note: {note}");
        }
    }
    Ok(())
}
