//! Initial grains that are not listed one by one: generated packings (lattice or random, in
//! the slot or the cylinder) and particle files (`final.csv` of an earlier run).

use super::EngineN;
use crate::dem::dim::Dim;
use crate::dem::scene::{Generator, GeneratorKind, Scene};
use crate::dem::walls::WallGeometry;
use crate::error::{Error, Result};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Places the generator's grains (RNG stream derived from the scene seed).
pub(super) fn generate<D: WallGeometry>(
    eng: &mut EngineN<D>,
    scene: &Scene,
    g: &Generator,
) -> Result<()> {
    let mut rng = ChaCha8Rng::seed_from_u64(scene.seed);
    rng.set_stream(0x9e37_79b9);
    let dmax = g.diameter * (1.0 + g.polydispersity);
    let mut diam = || {
        if g.polydispersity > 0.0 {
            g.diameter * (1.0 + g.polydispersity * (2.0 * rng.gen::<f64>() - 1.0))
        } else {
            g.diameter
        }
    };
    let ds: Vec<f64> = (0..g.n).map(|_| diam()).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(scene.seed);
    rng.set_stream(0x7f4a_7c15);
    let placed = if D::N == 2 {
        slot(scene.container.width, g, &ds, dmax, &mut rng)?
    } else {
        cylinder(scene.container.diameter, g, &ds, dmax, &mut rng)?
    };
    for (p, d) in placed {
        eng.add_grain(D::vec(|k| p[k]), d, D::V::default(), D::W::default());
    }
    Ok(())
}

/// 2D: hexagonal rows, or random non-overlapping positions, in a slot of width `w`.
fn slot(
    w: f64,
    g: &Generator,
    ds: &[f64],
    dmax: f64,
    rng: &mut ChaCha8Rng,
) -> Result<Vec<([f64; 3], f64)>> {
    let mut out = vec![];
    match g.kind {
        GeneratorKind::Lattice => {
            let a = dmax + g.gap;
            let per_row = (((w - dmax) / a).floor() as usize + 1).max(1);
            let rowh = a * 3f64.sqrt() / 2.0;
            // Odd rows are shifted by a/2 and hold one disk fewer when the shift does not fit.
            let odd_fits = (per_row as f64 - 0.5) * a + dmax + 0.5 * g.gap <= w;
            let per_odd = if odd_fits || per_row == 1 {
                per_row
            } else {
                per_row - 1
            };
            let (mut row, mut col) = (0usize, 0usize);
            for &d in ds {
                let count = if row % 2 == 1 { per_odd } else { per_row };
                let shift = if row % 2 == 1 && per_row > 1 {
                    0.5 * a
                } else {
                    0.0
                };
                let rh = if per_row > 1 { rowh } else { a };
                let x = 0.5 * dmax + g.gap * 0.5 + col as f64 * a + shift;
                let y = g.y_min + 0.5 * dmax + g.gap * 0.5 + row as f64 * rh;
                out.push(([x.min(w - 0.5 * d), y, 0.0], d));
                col += 1;
                if col == count {
                    col = 0;
                    row += 1;
                }
            }
        }
        GeneratorKind::Random => {
            let area: f64 = ds.iter().map(|d| 0.25 * std::f64::consts::PI * d * d).sum();
            let h = g.height.unwrap_or(area / (0.3 * w) + dmax);
            let mut placed: Vec<(f64, f64, f64)> = vec![];
            for &d in ds {
                let r = 0.5 * d;
                let mut ok = false;
                for _ in 0..10_000 {
                    let x = r + (w - d) * rng.gen::<f64>();
                    let y = g.y_min + r + (h - d).max(0.0) * rng.gen::<f64>();
                    if placed.iter().all(|&(px, py, pr)| {
                        (px - x).powi(2) + (py - y).powi(2) >= (pr + r + 0.01).powi(2)
                    }) {
                        placed.push((x, y, r));
                        ok = true;
                        break;
                    }
                }
                if !ok {
                    return Err(Error::input(
                        "generator.height",
                        format!("could not place {} non-overlapping disks in {w} × {h}", g.n),
                        "raise generator.height or lower generator.n",
                    ));
                }
            }
            out = placed
                .into_iter()
                .map(|(x, y, r)| ([x, y, 0.0], 2.0 * r))
                .collect();
        }
    }
    Ok(out)
}

/// 3D: square layers inside the cylinder of diameter `dc` (alternate layers shifted by half a
/// spacing), or random non-overlapping positions.
fn cylinder(
    dc: f64,
    g: &Generator,
    ds: &[f64],
    dmax: f64,
    rng: &mut ChaCha8Rng,
) -> Result<Vec<([f64; 3], f64)>> {
    let rin = 0.5 * dc - 0.5 * dmax - 0.5 * g.gap;
    match g.kind {
        GeneratorKind::Lattice => {
            let a = dmax + g.gap;
            let sites = |shift: f64| {
                let m = (rin / a).ceil() as i64 + 1;
                let mut v = vec![];
                for iy in -m..=m {
                    for ix in -m..=m {
                        let (x, y) = (ix as f64 * a + shift, iy as f64 * a + shift);
                        if (x * x + y * y).sqrt() <= rin {
                            v.push((x, y));
                        }
                    }
                }
                if v.is_empty() {
                    v.push((0.0, 0.0));
                }
                v
            };
            let layers = [sites(0.0), sites(0.5 * a)];
            let mut out = vec![];
            let (mut layer, mut k) = (0usize, 0usize);
            for &d in ds {
                let s = &layers[layer % 2];
                let z = g.y_min + 0.5 * dmax + 0.5 * g.gap + layer as f64 * a;
                out.push(([s[k].0, s[k].1, z], d));
                k += 1;
                if k == s.len() {
                    k = 0;
                    layer += 1;
                }
            }
            Ok(out)
        }
        GeneratorKind::Random => {
            let vol: f64 = ds
                .iter()
                .map(|d| std::f64::consts::PI / 6.0 * d * d * d)
                .sum();
            let area = 0.25 * std::f64::consts::PI * dc * dc;
            let h = g.height.unwrap_or(vol / (0.3 * area) + dmax);
            let mut placed: Vec<([f64; 3], f64)> = vec![];
            for &d in ds {
                let r = 0.5 * d;
                let mut ok = false;
                let rr = (0.5 * dc - r).max(0.0);
                for _ in 0..10_000 {
                    let (u, v, w): (f64, f64, f64) = (rng.gen(), rng.gen(), rng.gen());
                    let (rho, th) = (rr * u.sqrt(), 2.0 * std::f64::consts::PI * v);
                    let p = [
                        rho * th.cos(),
                        rho * th.sin(),
                        g.y_min + r + (h - d).max(0.0) * w,
                    ];
                    if placed.iter().all(|(q, dq)| {
                        let s =
                            (q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2) + (q[2] - p[2]).powi(2);
                        s >= (0.5 * dq + r + 0.01).powi(2)
                    }) {
                        placed.push((p, d));
                        ok = true;
                        break;
                    }
                }
                if !ok {
                    return Err(Error::input(
                        "generator.height",
                        format!(
                            "could not place {} non-overlapping spheres in a cylinder of diameter {dc} and height {h}",
                            g.n
                        ),
                        "raise generator.height or lower generator.n",
                    ));
                }
            }
            Ok(placed)
        }
    }
}

/// Columns of a particle file: 2D `id,x,y,vx,vy,omega,diameter,mass`, 3D
/// `id,x,y,z,vx,vy,vz,omega_x,omega_y,omega_z,diameter,mass` (the `final.csv` of a run; the
/// mass column is informative, masses follow from the density).
pub fn particle_columns<D: Dim>() -> &'static [&'static str] {
    if D::N == 2 {
        &["id", "x", "y", "vx", "vy", "omega", "diameter", "mass"]
    } else {
        &[
            "id", "x", "y", "z", "vx", "vy", "vz", "omega_x", "omega_y", "omega_z", "diameter",
            "mass",
        ]
    }
}

/// Adds the grains of a particle file (columns by name, see [`particle_columns`]).
pub(super) fn load_csv<D: WallGeometry>(eng: &mut EngineN<D>, path: &str) -> Result<()> {
    let want = particle_columns::<D>();
    let hint = format!("expected the columns {}", want.join(","));
    let rows = read_columns(path, &want[1..want.len() - 1], &hint)?;
    for v in rows {
        // v holds the wanted columns in order, without id and mass
        let (pos, vel, w, d) = if D::N == 2 {
            ([v[0], v[1], 0.0], [v[2], v[3], 0.0], [0.0, 0.0, v[4]], v[5])
        } else {
            (
                [v[0], v[1], v[2]],
                [v[3], v[4], v[5]],
                [v[6], v[7], v[8]],
                v[9],
            )
        };
        eng.add_grain(D::vec(|k| pos[k]), d, D::vec(|k| vel[k]), D::from_w3(w));
    }
    Ok(())
}

/// Reads the named float columns of a CSV file (header row, `#` comments), in the order given.
fn read_columns(path: &str, cols: &[&str], hint: &str) -> Result<Vec<Vec<f64>>> {
    let mut rd = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| {
            Error::input(
                "particles_csv",
                format!("cannot read '{path}': {e}"),
                "give the path of a final.csv written by janssen simulate (a relative path is read next to the scene file, else from the current folder)",
            )
        })?;
    let header = rd
        .headers()
        .map_err(|e| Error::input(format!("{path}:1"), e.to_string(), hint))?
        .clone();
    let idx: Vec<usize> = cols
        .iter()
        .map(|c| {
            header.iter().position(|h| h == *c).ok_or_else(|| {
                Error::input(
                    format!("{path}:1"),
                    format!(
                        "missing column '{c}' (columns seen: {})",
                        header.iter().collect::<Vec<_>>().join(",")
                    ),
                    hint,
                )
            })
        })
        .collect::<Result<_>>()?;
    let mut out = vec![];
    for rec in rd.records() {
        let rec = rec.map_err(|e| {
            let line = e.position().map(|p| p.line()).unwrap_or(0);
            Error::input(format!("{path}:{line}"), e.to_string(), hint)
        })?;
        let line = rec.position().map(|p| p.line()).unwrap_or(0);
        let row = idx
            .iter()
            .map(|&k| {
                let cell = rec.get(k).unwrap_or("");
                cell.parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        Error::input(
                            format!("{path}:{line}, column '{}'", &header[k]),
                            format!("'{cell}' is not a finite number"),
                            hint,
                        )
                    })
            })
            .collect::<Result<Vec<f64>>>()?;
        out.push(row);
    }
    Ok(out)
}
