//! `run`: a fixed number of steps, with an optional observer called every `every` steps.

use super::Guard;
use crate::dem::engine::EngineN;
use crate::dem::walls::WallGeometry;
use crate::error::Result;

/// Runs `steps` steps; `observe(engine)` is called at the start and every `every` steps
/// (`every` = 0: never).
pub fn run<D: WallGeometry>(
    eng: &mut EngineN<D>,
    guard: &mut Guard<D>,
    steps: u64,
    every: u64,
    mut observe: impl FnMut(&EngineN<D>) -> Result<()>,
    mut progress: impl FnMut(u64),
) -> Result<()> {
    if every > 0 {
        eng.setup();
        observe(eng)?;
    }
    let chunk = if every > 0 {
        every
    } else {
        guard.check_every.max(1)
    };
    let mut done = 0;
    while done < steps {
        let k = chunk.min(steps - done);
        guard.steps(eng, k)?;
        done += k;
        if every > 0 && done % every == 0 {
            let t = std::time::Instant::now();
            observe(eng)?;
            eng.timers.observe += t.elapsed().as_secs_f64();
        }
        progress(done);
    }
    Ok(())
}
