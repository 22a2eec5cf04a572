//! Outputs of a DEM run, all written atomically: `final.csv`, `summary.json`, `contacts.csv`,
//! LAMMPS-dump trajectories (OVITO reads `radius`), and binary checkpoints that restore the
//! state bit for bit (floats stored as their IEEE bits).

use super::engine::{Engine, Snapshot};
use super::walls::NAMES;
use crate::error::{Error, Result};
use crate::io::{write_atomic, AtomicWriter};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

/// Header of final.csv.
pub const FINAL_COLUMNS: &str = "id,x,y,vx,vy,omega,diameter,mass";

/// final.csv text of a snapshot (ω = 0 without rotation).
pub fn final_csv(s: &Snapshot, density: f64) -> String {
    let mut t = String::with_capacity(64 * s.x.len() + 64);
    t.push_str(FINAL_COLUMNS);
    t.push('\n');
    for i in 0..s.x.len() {
        let r = 0.5 * s.diameter[i];
        let m = std::f64::consts::PI * r * r * density;
        let _ = writeln!(
            t,
            "{},{:.12},{:.12},{:.9e},{:.9e},{:.9e},{:.9},{:.9}",
            i, s.x[i], s.y[i], s.vx[i], s.vy[i], s.omega[i], s.diameter[i], m
        );
    }
    t
}

/// Writes final.csv of the engine's current state.
pub fn write_final(eng: &Engine, path: &Path) -> Result<()> {
    write_atomic(path, final_csv(&eng.snapshot(), eng.density).as_bytes())
}

/// Writes contacts.csv: `i,j,fn_x,fn_y,ft_x,ft_y,shear_x,shear_y,overlap` (j = wall name).
pub fn write_contacts(eng: &Engine, path: &Path) -> Result<()> {
    let mut t = String::from("i,j,fn_x,fn_y,ft_x,ft_y,shear_x,shear_y,overlap\n");
    for c in eng.contacts() {
        let j = match c.j {
            Some(j) => j.to_string(),
            None => NAMES[c.wall].to_string(),
        };
        let _ = writeln!(
            t,
            "{},{},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}",
            c.i,
            j,
            c.fn_xy[0],
            c.fn_xy[1],
            c.ft_xy[0],
            c.ft_xy[1],
            c.shear[0],
            c.shear[1],
            c.overlap
        );
    }
    write_atomic(path, t.as_bytes())
}

/// A LAMMPS text dump (`ITEM: ATOMS id type x y z vx vy vz radius omegaz fx fy`), committed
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
    pub fn frame(&mut self, eng: &Engine) -> Result<()> {
        let n = eng.n();
        let (mut ylo, mut yhi) = (0.0f64, 1.0f64);
        let (mut xlo, mut xhi) = (0.0f64, eng.walls.width);
        for i in 0..n {
            ylo = ylo.min(eng.y[i] - eng.radius[i]);
            yhi = yhi.max(eng.y[i] + eng.radius[i]);
            xlo = xlo.min(eng.x[i] - eng.radius[i]);
            xhi = xhi.max(eng.x[i] + eng.radius[i]);
        }
        let mut t = String::new();
        let _ = write!(
            t,
            "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{n}\nITEM: BOX BOUNDS ff ff pp\n{xlo} {xhi}\n{ylo} {yhi}\n-0.5 0.5\nITEM: ATOMS id type x y z vx vy vz radius omegaz fx fy\n",
            eng.step
        );
        for i in 0..n {
            let om = if eng.flags.rotation {
                eng.omega[i]
            } else {
                0.0
            };
            let _ = writeln!(
                t,
                "{} 1 {} {} 0 {} {} 0 {} {} {} {}",
                i + 1,
                eng.x[i],
                eng.y[i],
                eng.vx[i],
                eng.vy[i],
                eng.radius[i],
                om,
                eng.fx[i],
                eng.fy[i]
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
pub struct Checkpoint {
    /// Hash of the scene (a checkpoint only resumes the same scene).
    pub scene_hash: u64,
    /// Insertions done.
    pub done: usize,
    /// Engine state.
    pub state: Snapshot,
    /// Per-insertion CSV rows.
    pub rows: Vec<String>,
    /// Wall-contact CSV rows.
    pub wall_rows: Vec<String>,
}

const MAGIC: &[u8; 8] = b"JNSDEM01";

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

struct Rd<'a>(&'a [u8], usize);
impl Rd<'_> {
    fn u64(&mut self) -> Result<u64> {
        let b = self
            .0
            .get(self.1..self.1 + 8)
            .ok_or_else(|| Error::runtime("checkpoint is truncated"))?;
        self.1 += 8;
        Ok(u64::from_le_bytes(b.try_into().unwrap()))
    }
    fn f64(&mut self) -> Result<f64> {
        Ok(f64::from_bits(self.u64()?))
    }
    fn len(&mut self) -> Result<usize> {
        let n = self.u64()? as usize;
        if n > self.0.len() {
            return Err(Error::runtime("checkpoint is corrupt"));
        }
        Ok(n)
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
            .ok_or_else(|| Error::runtime("checkpoint is truncated"))?;
        self.1 += n;
        String::from_utf8(b.to_vec()).map_err(|_| Error::runtime("checkpoint is corrupt"))
    }
}

impl Checkpoint {
    /// Serialises to bytes (exact floats).
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut b = Buf(MAGIC.to_vec());
        b.u64(self.scene_hash);
        b.u64(self.done as u64);
        let s = &self.state;
        b.u64(s.step);
        for v in [
            &s.x,
            &s.y,
            &s.vx,
            &s.vy,
            &s.omega,
            &s.fx,
            &s.fy,
            &s.torque,
            &s.diameter,
        ] {
            b.fs(v);
        }
        b.u64(s.pair_history.len() as u64);
        for (i, j, h) in &s.pair_history {
            b.u64(*i as u64);
            b.u64(*j as u64);
            b.f64(h[0]);
            b.f64(h[1]);
        }
        b.u64(s.wall_history.len() as u64);
        for h in &s.wall_history {
            h.iter().for_each(|x| b.f64(*x));
        }
        for rows in [&self.rows, &self.wall_rows] {
            b.u64(rows.len() as u64);
            rows.iter().for_each(|r| b.s(r));
        }
        b.0
    }

    /// Parses bytes written by [`Checkpoint::to_bytes`].
    pub fn from_bytes(bytes: &[u8]) -> Result<Checkpoint> {
        if bytes.len() < 8 || &bytes[..8] != MAGIC {
            return Err(Error::runtime("not a janssen DEM checkpoint"));
        }
        let mut r = Rd(bytes, 8);
        let scene_hash = r.u64()?;
        let done = r.u64()? as usize;
        let step = r.u64()?;
        let mut v: Vec<Vec<f64>> = vec![];
        for _ in 0..9 {
            v.push(r.fs()?);
        }
        let np = r.len()?;
        let mut pair_history = Vec::with_capacity(np);
        for _ in 0..np {
            pair_history.push((r.u64()? as u32, r.u64()? as u32, [r.f64()?, r.f64()?]));
        }
        let nw = r.len()?;
        let mut wall_history = Vec::with_capacity(nw);
        for _ in 0..nw {
            wall_history.push([r.f64()?, r.f64()?, r.f64()?, r.f64()?]);
        }
        let mut rows = [vec![], vec![]];
        for rr in rows.iter_mut() {
            let n = r.len()?;
            for _ in 0..n {
                rr.push(r.s()?);
            }
        }
        let [rows, wall_rows] = rows;
        let mut it = v.into_iter();
        let mut nx = || it.next().unwrap();
        let state = Snapshot {
            step,
            x: nx(),
            y: nx(),
            vx: nx(),
            vy: nx(),
            omega: nx(),
            fx: nx(),
            fy: nx(),
            torque: nx(),
            diameter: nx(),
            pair_history,
            wall_history,
        };
        Ok(Checkpoint {
            scene_hash,
            done,
            state,
            rows,
            wall_rows,
        })
    }

    /// Writes atomically.
    pub fn write(&self, path: &Path) -> Result<()> {
        write_atomic(path, &self.to_bytes())
    }

    /// Reads.
    pub fn read(path: &Path) -> Result<Checkpoint> {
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

#[cfg(test)]
mod tests {
    use super::*;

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
        };
        assert!(
            !ck.state.pair_history.is_empty(),
            "test needs touching pairs"
        );
        let back = Checkpoint::from_bytes(&ck.to_bytes()).unwrap();
        assert_eq!(back, ck);
        // an engine restored from it continues exactly like the original
        let mut f = e.clone();
        f.restore(&back.state);
        e.run(500);
        f.run(500);
        assert_eq!(e.x, f.x);
        assert_eq!(e.omega, f.omega);
        assert!(Checkpoint::from_bytes(&ck.to_bytes()[..40]).is_err());
    }
}
