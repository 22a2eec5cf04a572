//! Outputs of a DEM run, all written atomically: `final.csv`, `summary.json`, `contacts.csv`,
//! LAMMPS-dump trajectories (OVITO reads `radius`), and binary checkpoints that restore the
//! state bit for bit (floats stored as their IEEE bits).

use super::dim::Dim;
use super::engine::{EngineN, Snapshot};
use super::walls::WallGeometry;
use crate::error::{Error, Result};
use crate::io::{typed, write_atomic, AtomicWriter};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

/// Header of final.csv.
pub const FINAL_COLUMNS: &str = "id,x,y,vx,vy,omega,diameter,mass";
/// Header of a 3D `final.csv`.
pub const FINAL_COLUMNS_3D: &str = "id,x,y,z,vx,vy,vz,omega_x,omega_y,omega_z,diameter,mass";

/// A float with 17 significant digits (round-trips exactly).
fn g17(t: &mut String, v: f64) {
    let _ = write!(t, "{v:.16e}");
}

/// `final.csv`: one row per grain, every float with 17 significant digits (exact round trip).
/// 2D columns [`FINAL_COLUMNS`], 3D [`FINAL_COLUMNS_3D`]; the mass follows from the density.
pub fn final_csv<D: WallGeometry>(s: &Snapshot<D>, density: f64) -> String {
    let mut t = String::with_capacity(32 * (2 * D::N + 3) * s.x.len() + 64);
    t.push_str(if D::N == 2 {
        FINAL_COLUMNS
    } else {
        FINAL_COLUMNS_3D
    });
    t.push('\n');
    for i in 0..s.x.len() {
        let _ = write!(t, "{i}");
        let w = D::w3(s.omega[i]);
        let mut vals = vec![s.x[i], s.y[i]];
        if D::N == 3 {
            vals.push(s.z[i]);
        }
        vals.extend([s.vx[i], s.vy[i]]);
        if D::N == 3 {
            vals.extend([s.vz[i], w[0], w[1], w[2]]);
        } else {
            vals.push(w[2]);
        }
        vals.extend([s.diameter[i], D::mass(s.diameter[i], density)]);
        for v in vals {
            t.push(',');
            g17(&mut t, v);
        }
        t.push('\n');
    }
    t
}

/// Writes `final.csv` of the current state.
pub fn write_final<D: WallGeometry>(eng: &EngineN<D>, path: &Path) -> Result<()> {
    write_atomic(path, final_csv(&eng.snapshot(), eng.density).as_bytes())
}

/// Writes `contacts.csv`: every contact with its normal and tangential force on i, shear
/// history and overlap (j = wall name for wall contacts).
pub fn write_contacts<D: WallGeometry>(eng: &EngineN<D>, path: &Path) -> Result<()> {
    use super::run_files::contacts::{header, ContactRow2, ContactRow3};
    let mut t = String::from(header(D::N));
    t.push('\n');
    for c in eng.contacts() {
        let j = match c.j {
            Some(j) => j.to_string(),
            None => D::WALL_NAMES[c.wall].to_string(),
        };
        let (f, s, h) = (&c.fn_v, &c.ft_v, &c.shear);
        let line = if D::N == 2 {
            typed::csv_line(&ContactRow2 {
                i: c.i,
                j,
                fn_x: f[0],
                fn_y: f[1],
                ft_x: s[0],
                ft_y: s[1],
                shear_x: h[0],
                shear_y: h[1],
                overlap: c.overlap,
            })?
        } else {
            typed::csv_line(&ContactRow3 {
                i: c.i,
                j,
                fn_x: f[0],
                fn_y: f[1],
                fn_z: f[2],
                ft_x: s[0],
                ft_y: s[1],
                ft_z: s[2],
                shear_x: h[0],
                shear_y: h[1],
                shear_z: h[2],
                overlap: c.overlap,
            })?
        };
        t.push_str(&line);
        t.push('\n');
    }
    write_atomic(path, t.as_bytes())
}

/// atomically when finished.
pub struct DumpWriter {
    w: AtomicWriter,
    path: String,
}

impl DumpWriter {
    /// Opens `path`.
    pub fn create(path: &Path) -> Result<DumpWriter> {
        Ok(DumpWriter {
            w: AtomicWriter::create(path)?,
            path: path.display().to_string(),
        })
    }

    /// Appends one frame.
    pub fn frame<D: WallGeometry>(&mut self, eng: &EngineN<D>) -> Result<()> {
        let n = eng.n();
        let mut lo = [0.0f64, 0.0, -0.5];
        let mut hi = [eng.walls.width, 1.0, 0.5];
        if D::N == 3 {
            lo = [-0.5 * eng.walls.width, -0.5 * eng.walls.width, 0.0];
            hi = [0.5 * eng.walls.width, 0.5 * eng.walls.width, 1.0];
        }
        for i in 0..n {
            let p = eng.pos(i);
            for k in 0..D::N {
                lo[k] = lo[k].min(p[k] - eng.radius[i]);
                hi[k] = hi[k].max(p[k] + eng.radius[i]);
            }
        }
        let mut t = String::new();
        let _ = write!(
            t,
            "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{n}\nITEM: BOX BOUNDS ff ff {}\n{} {}\n{} {}\n{} {}\nITEM: ATOMS id type x y z vx vy vz radius omegax omegay omegaz fx fy fz\n",
            eng.step,
            if D::N == 2 { "pp" } else { "ff" },
            lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]
        );
        for i in 0..n {
            let w = if eng.flags.rotation {
                D::w3(eng.omega[i])
            } else {
                [0.0; 3]
            };
            let (p, v, f) = (eng.pos(i), eng.vel(i), eng.force(i));
            let c = |a: &D::V, k: usize| if k < D::N { a[k] } else { 0.0 };
            let _ = writeln!(
                t,
                "{} 1 {} {} {} {} {} {} {} {} {} {} {} {} {}",
                i + 1,
                c(&p, 0),
                c(&p, 1),
                c(&p, 2),
                c(&v, 0),
                c(&v, 1),
                c(&v, 2),
                eng.radius[i],
                w[0],
                w[1],
                w[2],
                c(&f, 0),
                c(&f, 1),
                c(&f, 2)
            );
        }
        self.w
            .write_all(t.as_bytes())
            .map_err(|e| Error::io(&self.path, e))
    }

    /// Finishes the file.
    pub fn commit(self) -> Result<()> {
        self.w.commit()
    }
}

/// A deposit checkpoint: the engine state, insertions done, and the CSV rows so far.
#[derive(Debug, Clone, PartialEq)]
pub struct Checkpoint<D: WallGeometry> {
    /// Hash of the resolved scene (a checkpoint only resumes the same scene).
    pub scene_hash: u64,
    /// Insertions done.
    pub done: usize,
    /// Engine state.
    pub state: Snapshot<D>,
    /// Per-insertion CSV rows.
    pub rows: Vec<String>,
    /// Wall-contact CSV rows.
    pub wall_rows: Vec<String>,
    /// `readings.csv` rows (settled records).
    pub readings: Vec<String>,
    /// What the run has cost so far, carried across resumes.
    pub totals: RunTotals,
    /// Byte lengths of the appended per-insertion files at this checkpoint (file name,
    /// length): a resumed run cuts each file back to its length and appends from there.
    /// Empty in checkpoints that carry their rows instead (written before 2026-12-18).
    pub lengths: Vec<(String, u64)>,
}

/// Cost and relaxation outcomes accumulated by a deposition up to a checkpoint, so that a
/// resumed run reports the whole run's CPU time, wall time and settled fraction, not only
/// the last process's. Checkpoints written before this field existed read as zero.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunTotals {
    /// CPU seconds spent before this checkpoint (all processes).
    pub cpu_seconds: f64,
    /// Wall seconds spent before this checkpoint (all processes).
    pub wall_seconds: f64,
    /// One report per relaxation so far.
    pub reports: Vec<crate::dem::protocols::RelaxReport>,
}

const MAGIC: &[u8; 7] = b"JNSDEM2";
/// Marks the rolling/twisting history section after the run totals.
const RESISTANCE_TAG: u64 = u64::from_le_bytes(*b"ROLLTWST");
/// Marks the particle-steps counter (last).
const PARTICLE_STEPS_TAG: u64 = u64::from_le_bytes(*b"PARTSTEP");

struct Buf(Vec<u8>);
impl Buf {
    fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }
    fn fs(&mut self, v: &[f64]) {
        self.u64(v.len() as u64);
        v.iter().for_each(|x| self.f64(*x));
    }
    fn s(&mut self, v: &str) {
        self.u64(v.len() as u64);
        self.0.extend_from_slice(v.as_bytes());
    }
}

fn corrupt(what: &str) -> Error {
    Error::input(
        "checkpoint.bin",
        format!("the checkpoint is {what}"),
        "it was damaged (e.g. by a full disk): delete checkpoint.bin and run without --resume",
    )
}

struct Rd<'a>(&'a [u8], usize);
impl Rd<'_> {
    fn u64(&mut self) -> Result<u64> {
        let b = self
            .0
            .get(self.1..self.1 + 8)
            .ok_or_else(|| corrupt("truncated"))?;
        self.1 += 8;
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        Ok(u64::from_le_bytes(a))
    }
    fn f64(&mut self) -> Result<f64> {
        Ok(f64::from_bits(self.u64()?))
    }
    fn len(&mut self) -> Result<usize> {
        let n = self.u64()?;
        if n > (self.0.len() - self.1.min(self.0.len())) as u64 {
            return Err(corrupt("corrupt (a length exceeds the file)"));
        }
        Ok(n as usize)
    }
    fn fs(&mut self) -> Result<Vec<f64>> {
        let n = self.len()?;
        (0..n).map(|_| self.f64()).collect()
    }
    fn s(&mut self) -> Result<String> {
        let n = self.len()?;
        let b = self
            .0
            .get(self.1..self.1 + n)
            .ok_or_else(|| corrupt("truncated"))?;
        self.1 += n;
        String::from_utf8(b.to_vec()).map_err(|_| corrupt("corrupt (text is not UTF-8)"))
    }
    fn v<D: Dim>(&mut self) -> Result<D::V> {
        let mut a = [0.0; 3];
        for x in a.iter_mut().take(D::N) {
            *x = self.f64()?;
        }
        Ok(D::vec(|k| a[k]))
    }
}

impl<D: WallGeometry> Checkpoint<D> {
    /// Serialises to bytes (exact floats).
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut b = Buf(MAGIC.to_vec());
        b.0.push(D::N as u8);
        b.u64(self.scene_hash);
        b.u64(self.done as u64);
        let s = &self.state;
        b.u64(s.step);
        for v in [
            &s.x,
            &s.y,
            &s.z,
            &s.vx,
            &s.vy,
            &s.vz,
            &s.fx,
            &s.fy,
            &s.fz,
            &s.diameter,
        ] {
            b.fs(v);
        }
        for w in [&s.omega, &s.torque] {
            let flat: Vec<f64> = w.iter().flat_map(|w| D::w3(*w)).collect();
            b.fs(&flat);
        }
        b.u64(s.pair_history.len() as u64);
        for (i, j, h) in &s.pair_history {
            b.u64(*i as u64);
            b.u64(*j as u64);
            h.as_ref().iter().for_each(|x| b.f64(*x));
        }
        for hs in [&s.side_history, &s.floor_history] {
            b.u64(hs.len() as u64);
            for h in hs.iter() {
                h.as_ref().iter().for_each(|x| b.f64(*x));
            }
        }
        for rows in [&self.rows, &self.wall_rows, &self.readings] {
            b.u64(rows.len() as u64);
            rows.iter().for_each(|r| b.s(r));
        }
        // trailer (absent in older checkpoints): run totals
        let t = &self.totals;
        b.f64(t.cpu_seconds);
        b.f64(t.wall_seconds);
        b.u64(t.reports.len() as u64);
        for r in &t.reports {
            b.u64(r.steps);
            b.u64(r.converged as u64);
            b.f64(r.ke_per_disk);
            b.f64(r.max_force);
        }
        // second trailer (absent in older checkpoints): appended files' lengths
        b.u64(self.lengths.len() as u64);
        for (name, len) in &self.lengths {
            b.s(name);
            b.u64(*len);
        }
        // tagged trailers: rolling/twisting histories (only with those terms), particle-steps
        let vs = |b: &mut Buf, v: &[D::V]| {
            b.u64(v.len() as u64);
            v.iter()
                .for_each(|h| h.as_ref().iter().for_each(|x| b.f64(*x)));
        };
        if !s.pair_roll.is_empty()
            || !s.pair_twist.is_empty()
            || s.wall_roll.iter().any(|h| !h.is_empty())
            || s.wall_twist.iter().any(|h| !h.is_empty())
        {
            b.u64(RESISTANCE_TAG);
            vs(&mut b, &s.pair_roll);
            b.fs(&s.pair_twist);
            vs(&mut b, &s.wall_roll[0]);
            vs(&mut b, &s.wall_roll[1]);
            b.fs(&s.wall_twist[0]);
            b.fs(&s.wall_twist[1]);
        }
        b.u64(PARTICLE_STEPS_TAG);
        b.u64(s.particle_steps);
        b.0
    }

    /// Parses bytes written by [`Checkpoint::to_bytes`]; a truncated or inconsistent file is
    /// an input error.
    pub fn from_bytes(bytes: &[u8]) -> Result<Checkpoint<D>> {
        if bytes.len() < 8 || &bytes[..7] != MAGIC {
            return Err(corrupt(
                "not a janssen DEM checkpoint (or from an older version)",
            ));
        }
        if bytes[7] as usize != D::N {
            return Err(corrupt(&format!(
                "for a {}D scene, not this {}D one",
                bytes[7],
                D::N
            )));
        }
        let mut r = Rd(bytes, 8);
        let scene_hash = r.u64()?;
        let done = r.u64()? as usize;
        let step = r.u64()?;
        let mut v: Vec<Vec<f64>> = vec![];
        for _ in 0..10 {
            v.push(r.fs()?);
        }
        let mut ws = vec![];
        for _ in 0..2 {
            let flat = r.fs()?;
            if flat.len() % 3 != 0 {
                return Err(corrupt("corrupt (angular arrays)"));
            }
            ws.push(
                flat.chunks(3)
                    .map(|c| D::from_w3([c[0], c[1], c[2]]))
                    .collect::<Vec<_>>(),
            );
        }
        let np = r.len()?;
        let mut pair_history = Vec::with_capacity(np);
        for _ in 0..np {
            let (i, j) = (r.u64()? as u32, r.u64()? as u32);
            pair_history.push((i, j, r.v::<D>()?));
        }
        let mut hist = vec![];
        for _ in 0..2 {
            let n = r.len()?;
            let mut h = Vec::with_capacity(n);
            for _ in 0..n {
                h.push(r.v::<D>()?);
            }
            hist.push(h);
        }
        let mut rows = [vec![], vec![], vec![]];
        for rr in rows.iter_mut() {
            let n = r.len()?;
            for _ in 0..n {
                rr.push(r.s()?);
            }
        }
        let mut totals = RunTotals::default();
        if r.1 != bytes.len() {
            totals.cpu_seconds = r.f64()?;
            totals.wall_seconds = r.f64()?;
            let n = r.len()?;
            for _ in 0..n {
                totals.reports.push(crate::dem::protocols::RelaxReport {
                    steps: r.u64()?,
                    converged: match r.u64()? {
                        0 => false,
                        1 => true,
                        _ => return Err(corrupt("corrupt (relaxation flag)")),
                    },
                    ke_per_disk: r.f64()?,
                    max_force: r.f64()?,
                });
            }
        }
        let mut lengths = vec![];
        if r.1 != bytes.len() {
            let n = r.len()?;
            for _ in 0..n {
                let name = r.s()?;
                lengths.push((name, r.u64()?));
            }
        }
        let (mut pair_roll, mut pair_twist) = (vec![], vec![]);
        let (mut wall_roll, mut wall_twist): ([Vec<D::V>; 2], [Vec<f64>; 2]) = Default::default();
        let mut particle_steps = None;
        // tagged trailers, each at most once, in this order
        let mut last_tag = 0;
        while r.1 != bytes.len() {
            let tag = r.u64()?;
            let order = match tag {
                RESISTANCE_TAG => 1,
                PARTICLE_STEPS_TAG => 2,
                _ => 0,
            };
            if order <= last_tag {
                return Err(corrupt("corrupt (trailing bytes)"));
            }
            last_tag = order;
            if tag == RESISTANCE_TAG {
                let vs = |r: &mut Rd| -> Result<Vec<D::V>> {
                    let n = r.len()?;
                    (0..n).map(|_| r.v::<D>()).collect()
                };
                pair_roll = vs(&mut r)?;
                pair_twist = r.fs()?;
                wall_roll = [vs(&mut r)?, vs(&mut r)?];
                wall_twist = [r.fs()?, r.fs()?];
            } else {
                particle_steps = Some(r.u64()?);
            }
        }
        let [rows, wall_rows, readings] = rows;
        let mut it = v.into_iter();
        let mut nx = || it.next().unwrap_or_default();
        let (x, y, z, vx, vy, vz, fx, fy, fz, diameter) =
            (nx(), nx(), nx(), nx(), nx(), nx(), nx(), nx(), nx(), nx());
        let mut wi = ws.into_iter();
        let (omega, torque) = (wi.next().unwrap_or_default(), wi.next().unwrap_or_default());
        let mut hi = hist.into_iter();
        let (side_history, floor_history) =
            (hi.next().unwrap_or_default(), hi.next().unwrap_or_default());
        // checkpoints from before the counter: the old estimate, steps × final N
        let particle_steps = particle_steps.unwrap_or(step * x.len() as u64);
        let state = Snapshot {
            step,
            particle_steps,
            x,
            y,
            z,
            vx,
            vy,
            vz,
            omega,
            fx,
            fy,
            fz,
            torque,
            diameter,
            pair_history,
            side_history,
            floor_history,
            pair_roll,
            pair_twist,
            wall_roll,
            wall_twist,
        };
        state.validate()?;
        Ok(Checkpoint {
            scene_hash,
            done,
            state,
            rows,
            wall_rows,
            readings,
            totals,
            lengths,
        })
    }

    /// Writes atomically.
    pub fn write(&self, path: &Path) -> Result<()> {
        write_atomic(path, &self.to_bytes())
    }

    /// Reads.
    pub fn read(path: &Path) -> Result<Checkpoint<D>> {
        let b = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        Checkpoint::from_bytes(&b)
    }
}

/// FNV-1a hash of a string (scene identity for checkpoints).
pub fn fnv1a(text: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// The identity of a resolved scene for checkpoints: the hash of its canonical TOML. Fails
/// (never hashes an empty text) when the scene cannot be serialised.
pub fn scene_hash(scene: &crate::dem::Scene) -> Result<u64> {
    let text = toml::to_string(scene)
        .map_err(|e| Error::runtime(format!("cannot serialise the scene for its hash: {e}")))?;
    Ok(fnv1a(&text))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::Engine;

    #[test]
    fn checkpoint_round_trips_bit_for_bit() {
        let s = crate::dem::Scene::parse(
            "[container]\nwidth = 4.0\n[generator]\nkind = \"lattice\"\nn = 12\npolydispersity = 0.1\n",
            "t.toml",
            &[],
        )
        .unwrap();
        let mut e = Engine::from_scene(&s).unwrap();
        e.run(20_000);
        let ck = Checkpoint {
            scene_hash: 42,
            done: 3,
            state: e.snapshot(),
            rows: vec!["1,2".into(), "é,ü".into()],
            wall_rows: vec![],
            readings: vec!["a,b".into()],
            totals: RunTotals {
                cpu_seconds: 12.5,
                wall_seconds: 20.25,
                reports: vec![crate::dem::protocols::RelaxReport {
                    steps: 900,
                    converged: true,
                    ke_per_disk: 1e-9,
                    max_force: 0.5,
                }],
            },
            lengths: vec![("deposit.csv".into(), 1234), ("readings.csv".into(), 56)],
        };
        assert!(
            !ck.state.pair_history.is_empty(),
            "test needs touching pairs"
        );
        let bytes = ck.to_bytes();
        let back = Checkpoint::from_bytes(&bytes).unwrap();
        assert_eq!(back, ck);
        // a checkpoint from before the lengths trailer (a count; per file a length-prefixed
        // name and a length) reads with no lengths
        // (and before the particle-steps trailer, a tag and a count, the last 16 bytes)
        let lens_bytes = 8 + (8 + 11 + 8) + (8 + 12 + 8);
        let no_lens = &bytes[..bytes.len() - 16 - lens_bytes];
        let back_nl = Checkpoint::<crate::dem::dim::Two>::from_bytes(no_lens).unwrap();
        assert!(back_nl.lengths.is_empty());
        assert_eq!(back_nl.totals, ck.totals);
        // a checkpoint from before the run-totals trailer (2 f64, a count, 4 words per
        // report) still resumes, with zero totals
        let old = &no_lens[..no_lens.len() - 8 * (3 + 4)];
        let back_old = Checkpoint::<crate::dem::dim::Two>::from_bytes(old).unwrap();
        assert_eq!(back_old.totals, RunTotals::default());
        assert_eq!(back_old.readings, ck.readings);
        // an engine restored from it continues exactly like the original
        let mut f = e.clone();
        f.restore(&back.state).unwrap();
        e.run(500);
        f.run(500);
        assert_eq!(e.x, f.x);
        assert_eq!(e.omega, f.omega);
        // every truncation is an input error, never a panic
        for cut in [0, 7, 8, 40, bytes.len() / 2, bytes.len() - 1] {
            let err = Checkpoint::<crate::dem::dim::Two>::from_bytes(&bytes[..cut]).unwrap_err();
            assert_eq!(err.exit_code(), 2, "{err}");
        }
        // arrays that disagree in length are refused
        let mut bad = ck.clone();
        bad.state.vx.pop();
        let err = Checkpoint::<crate::dem::dim::Two>::from_bytes(&bad.to_bytes()).unwrap_err();
        assert!(err.to_string().contains("vx"), "{err}");
        // a 2D checkpoint is not a 3D one
        assert!(Checkpoint::<crate::dem::dim::Three>::from_bytes(&bytes).is_err());
    }
}
