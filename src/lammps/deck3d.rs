//! 3D LAMMPS decks for sequential deposition in a cylinder.
//!
//! The deck implements the paper's protocol in reduced (lj) units (σ = M = g = 1,
//! docs/physics.md §2, §4b): spheres of diameter 1 and mass 1 (density 6/π),
//! `pair_style gran/hooke/history` with k_n = 2·10⁵, k_t = 2/7 k_n, γ_n = 50, γ_t = γ_n/2, μ,
//! dampflag 1; a `zcylinder` side wall of radius D/2 and a `zplane` floor at z = 0 with the same
//! law (`fix wall/gran ... contacts`);
//! gravity 1, dt = 10⁻⁴, `comm_modify vel yes`.
//!
//! Loop: insert `chunk` grains at rest at random horizontal positions (uniform in the disc of
//! radius D/2 − 1/2, so no grain touches the wall on insertion) with their bottoms at the pile top
//! plus the drop height (a chunk is stacked vertically, 1σ apart, so no two grains overlap); run
//! until the kinetic energy per grain (translational + rotational) is below the threshold,
//! checked every `check_every` steps by `fix halt`, at most `max_steps` steps; print one record
//!
//! ```text
//! JANSSEN_RECORD i=<insertion> n=<grains> base_fz=<floor force, z> wall_fz=<side wall force, z>
//!     top=<max z + 1/2> steps=<steps> settled=<0|1> kepg=<KE per grain> x=<x> y=<y>
//! ```
//!
//! (on one line) and, at the first settled record whose top reaches each dump height, a
//! per-grain dump of the side-wall forces. The loop ends at the first settled record whose top
//! reaches the target height (an unsettled record's top may include a grain in flight). Known
//! limitation: if many records in a row hit the step cap, the pile can grow past H before one
//! settles (seen once in a 2-rank check at H = 4σ, D = 4σ: top 5.6σ after 62 records); the loop
//! is bounded by [`Deck3d::max_cycles`].
//!
//! Wall forces come from the `contacts` keyword of `fix wall/gran` (present in Debian's LAMMPS
//! 29 Sep 2021): a per-atom array whose column 1 is non-zero for a grain touching the wall and
//! columns 2–4 are the force the wall exerts on it (normal + tangential). `compute reduce sum`
//! over column 4 of the floor fix is the base force; over column 4 of the side-wall fix, the
//! total vertical (purely tangential, since the cylinder normal is horizontal) wall force.
//! Both are exact per-step sums, not estimates. Signs: + = up on the grains, so at mechanical
//! equilibrium `base_fz + wall_fz = n M g`.
//!
//! Random positions use LAMMPS's equal-style `random(0,1,seed)`, evaluated identically on every
//! MPI rank (each rank substitutes the same input line with a generator seeded identically), so
//! `mpirun -np N` inserts the same grains; the record prints the x, y actually used.

use crate::error::{Error, Result};

/// Normal stiffness k_n (Mg/σ), docs/physics.md §4.
pub const KN: f64 = 2.0e5;
/// Normal damping γ_n (√(g/σ)), docs/physics.md §4.
pub const GAMMA_N: f64 = 50.0;
/// Mass density that gives a sphere of diameter 1 a mass of 1: 6/π.
pub const DENSITY: f64 = 6.0 / std::f64::consts::PI;
/// Time step (√(σ/g)).
pub const DT: f64 = 1.0e-4;

/// Parameters of a 3D sequential-deposition deck. Lengths in σ, energies in Mgσ.
#[derive(Debug, Clone, PartialEq)]
pub struct Deck3d {
    /// Cylinder diameter D (σ); the side wall has radius D/2. Must exceed 1.
    pub diameter: f64,
    /// Target fill height H (σ): the loop stops at the first settled record whose pile top
    /// (max z + 1/2) reaches it.
    pub height: f64,
    /// Friction coefficient μ, grain–grain and grain–wall.
    pub mu: f64,
    /// Seed of LAMMPS's equal-style random generator (1 ≤ seed < 2³¹).
    pub seed: u32,
    /// Drop height (σ): gap between the pile top and the bottom of an inserted grain.
    pub drop_height: f64,
    /// Grains inserted per cycle (stacked 1σ apart).
    pub chunk: usize,
    /// Fill heights (σ) at which the per-grain wall forces are dumped (first settled record with
    /// top ≥ h).
    pub dump_heights: Vec<f64>,
    /// Equilibrium threshold on kinetic energy per grain (Mgσ), translational + rotational.
    pub ke_threshold: f64,
    /// Steps between equilibrium checks (also the thermo interval).
    pub check_every: u64,
    /// Cap on steps per insertion (a multiple of `check_every`).
    pub max_steps: u64,
    /// The command line that made the deck, written into its header.
    pub command: String,
}

impl Default for Deck3d {
    fn default() -> Self {
        Deck3d {
            diameter: 4.0,
            height: 20.0,
            mu: 0.2,
            seed: 1,
            drop_height: 0.0,
            chunk: 1,
            dump_heights: Vec::new(),
            ke_threshold: 1.0e-8,
            check_every: 1000,
            max_steps: 100_000,
            command: String::new(),
        }
    }
}

impl Deck3d {
    /// Checks every parameter; the error names the flag and the allowed range.
    pub fn validate(&self) -> Result<()> {
        let bad = |flag: &str, msg: String, hint: &str| Err(Error::input(flag, msg, hint));
        if !(self.diameter.is_finite() && self.diameter > 1.0 && self.diameter <= 1000.0) {
            return bad(
                "--diameter",
                format!("diameter {} σ is out of range", self.diameter),
                "give 1 < D <= 1000 (grain diameters); the paper's simulations use 2..30",
            );
        }
        if !(self.height.is_finite() && self.height >= 1.0 && self.height <= 10_000.0) {
            return bad(
                "--height",
                format!("height {} σ is out of range", self.height),
                "give 1 <= H <= 10000 (grain diameters), e.g. --height 20",
            );
        }
        if !(self.mu.is_finite() && self.mu >= 0.0 && self.mu <= 10.0) {
            return bad(
                "--mu",
                format!("friction coefficient {} is out of range", self.mu),
                "give 0 <= mu <= 10, e.g. --mu 0.2",
            );
        }
        if self.seed == 0 || self.seed > i32::MAX as u32 {
            return bad(
                "--seed",
                format!("seed {} is not accepted by LAMMPS random()", self.seed),
                "give 1 <= seed <= 2147483647",
            );
        }
        if !(self.drop_height.is_finite() && self.drop_height >= 0.0 && self.drop_height <= 1000.0)
        {
            return bad(
                "--drop-height",
                format!("drop height {} σ is out of range", self.drop_height),
                "give 0 <= Z <= 1000 (grain diameters)",
            );
        }
        if self.chunk == 0 || self.chunk > 1000 {
            return bad(
                "--chunk",
                format!("chunk {} is out of range", self.chunk),
                "give 1 <= N <= 1000 grains per insertion",
            );
        }
        for &h in &self.dump_heights {
            if !(h.is_finite() && h > 0.0 && h <= self.height) {
                return bad(
                    "--dump-heights",
                    format!("dump height {h} σ is outside (0, H = {}]", self.height),
                    "give fill heights between 0 and --height, e.g. 5,10,15,20",
                );
            }
        }
        if !(self.ke_threshold.is_finite() && self.ke_threshold > 0.0) {
            return bad(
                "--ke-threshold",
                format!("threshold {} must be positive", self.ke_threshold),
                "e.g. 1e-8 (the paper's protocol)",
            );
        }
        if self.check_every == 0
            || self.max_steps == 0
            || !self.max_steps.is_multiple_of(self.check_every)
        {
            return bad(
                "--max-steps",
                format!(
                    "max steps {} must be a positive multiple of the check interval {}",
                    self.max_steps, self.check_every
                ),
                "e.g. --max-steps 100000 with --check-every 1000",
            );
        }
        Ok(())
    }

    /// Radius of the disc in which grain centres are inserted: D/2 − 1/2.
    pub fn insertion_radius(&self) -> f64 {
        0.5 * self.diameter - 0.5
    }

    /// Upper bound on the number of insertion cycles: a column of height H + 2 filled at
    /// φ = 0.74 (densest sphere packing), plus 10.
    pub fn max_cycles(&self) -> usize {
        let vol = std::f64::consts::PI * 0.25 * self.diameter * self.diameter * (self.height + 2.0);
        let n = 0.74 * vol / (std::f64::consts::PI / 6.0);
        (n / self.chunk as f64).ceil() as usize + 10
    }

    /// File name of the dump written at fill height `h`.
    pub fn dump_name(h: f64) -> String {
        format!("wall_h{}.dump", fmt_num(h))
    }

    /// Renders the LAMMPS input. Deterministic: the same parameters give the same bytes.
    pub fn render(&self) -> Result<String> {
        self.validate()?;
        let r = 0.5 * self.diameter;
        let kn = fmt_num(KN);
        let kt = fmt_num(KN * 2.0 / 7.0);
        let gn = fmt_num(GAMMA_N);
        let gt = fmt_num(GAMMA_N / 2.0);
        let mu = fmt_num(self.mu);
        let law = format!("{kn} {kt} {gn} {gt} {mu} 1");
        let half = fmt_num(r + 1.0);
        let zhi = fmt_num(self.height + 3.0 + self.drop_height + self.chunk as f64);
        let seed = self.seed;
        let rins = fmt_num(self.insertion_radius());
        let mut s = String::new();
        let mut w = |line: &str| {
            s.push_str(line);
            s.push('\n');
        };
        w("# janssen LAMMPS deck: 3D sequential deposition in a cylinder (reverse Janssen effect).");
        w(&format!(
            "# made by: {}",
            if self.command.is_empty() {
                "janssen (library call)"
            } else {
                &self.command
            }
        ));
        w(&format!("# janssen version {}", env!("CARGO_PKG_VERSION")));
        w("# units: lj (reduced): grain diameter sigma = 1, grain mass M = 1 (density 6/pi), g = 1.");
        w(&format!(
            "# cylinder: diameter D = {} (side wall zcylinder radius {}), floor zplane z = 0; target height H = {}",
            fmt_num(self.diameter),
            fmt_num(r),
            fmt_num(self.height)
        ));
        w(&format!(
            "# contact law (grain-grain and grain-wall): gran/hooke/history kn={kn} kt={kt} (2/7 kn) gamma_n={gn} gamma_t={gt} mu={mu} dampflag=1"
        ));
        w(&format!(
            "# protocol: insert {} grain(s) at rest, centre uniform in the disc r <= {rins}, bottom at pile top + {}; run until KE per grain (trans + rot) < {} (checked every {} steps), at most {} steps; one record per insertion",
            self.chunk,
            fmt_num(self.drop_height),
            fmt_e(self.ke_threshold),
            self.check_every,
            self.max_steps
        ));
        w("# record: JANSSEN_RECORD i n base_fz wall_fz top steps settled kepg x y  (forces on the grains, + = up; top = max z + 0.5)");
        if !self.dump_heights.is_empty() {
            w(&format!(
                "# dumps: side-wall forces per grain at fill heights {} -> wall_h<h>.dump (columns id x y z radius contact fx fy fz fn fphi)",
                self.dump_heights
                    .iter()
                    .map(|h| fmt_num(*h))
                    .collect::<Vec<_>>()
                    .join(",")
            ));
        }
        w("# run: lmp -in <this file>   or   mpirun -np N lmp -in <this file>");
        w("");
        w("units lj");
        w("atom_style sphere");
        w("dimension 3");
        w("boundary f f f");
        w("comm_modify vel yes");
        w(&format!(
            "region box block -{half} {half} -{half} {half} -1 {zhi} units box"
        ));
        w("create_box 1 box");
        w(&format!("pair_style gran/hooke/history {law}"));
        w("pair_coeff * *");
        w("neighbor 0.2 bin");
        w("neigh_modify delay 0 every 1 check yes");
        w(&format!("timestep {}", fmt_num(DT)));
        w("fix integ all nve/sphere");
        w("fix grav all gravity 1.0 vector 0 0 -1");
        w(&format!(
            "fix side all wall/gran hooke/history {law} zcylinder {} contacts",
            fmt_num(r)
        ));
        w(&format!(
            "fix floor all wall/gran hooke/history {law} zplane 0.0 NULL contacts"
        ));
        w("compute base all reduce sum f_floor[4]");
        w("compute wallz all reduce sum f_side[4]");
        w("compute ket all ke");
        w("compute ker all erotate/sphere");
        w("variable kepg equal (c_ket+c_ker)/(count(all)+(count(all)<1))");
        w("# side-wall normal force (magnitude, + = pushing the grain inward) and azimuthal friction");
        w("variable fn atom -(f_side[2]*x+f_side[3]*y)/sqrt(x*x+y*y+1e-300)");
        w("variable fphi atom (f_side[3]*x-f_side[2]*y)/sqrt(x*x+y*y+1e-300)");
        w("thermo_style custom step atoms v_kepg c_base c_wallz");
        w("thermo_modify norm no");
        w(&format!("thermo {}", self.check_every));
        w(&format!(
            "fix eq all halt {} v_kepg < {} error continue message no",
            self.check_every,
            fmt_e(self.ke_threshold)
        ));
        w(&format!(
            "print \"JANSSEN_DECK geometry=cylinder diameter={} height={} mu={mu} seed={seed} drop_height={} chunk={} ke_threshold={} check_every={} max_steps={}\"",
            fmt_num(self.diameter),
            fmt_num(self.height),
            fmt_num(self.drop_height),
            self.chunk,
            fmt_e(self.ke_threshold),
            self.check_every,
            self.max_steps
        ));
        for k in 0..self.dump_heights.len() {
            w(&format!("variable dumped{k} equal 0"));
        }
        w("");
        w("label loop");
        w(&format!("variable i loop {}", self.max_cycles()));
        w("  variable top equal $((count(all)>0)*(bound(all,zmax)+0.5)+0.0:%.10f)");
        for c in 0..self.chunk {
            w(&format!(
                "  variable rr equal $({rins}*sqrt(random(0,1,{seed})):%.12f)"
            ));
            w(&format!(
                "  variable th equal $(2*PI*random(0,1,{seed}):%.12f)"
            ));
            if c == 0 {
                w("  variable xi equal $(v_rr*cos(v_th):%.12f)");
                w("  variable yi equal $(v_rr*sin(v_th):%.12f)");
            }
            w(&format!(
                "  create_atoms 1 single $(v_rr*cos(v_th):%.12f) $(v_rr*sin(v_th):%.12f) $(v_top+{}:%.12f) units box",
                fmt_num(0.5 + self.drop_height + c as f64)
            ));
        }
        w(&format!(
            "  set type 1 diameter 1.0 density {}",
            fmt_num(DENSITY)
        ));
        w("  variable t0 equal $(step)");
        w(&format!("  run {}", self.max_steps));
        w("  variable steps equal $(step-v_t0)");
        w("  variable top equal $(bound(all,zmax)+0.5:%.10f)");
        w(&format!(
            "  variable settled equal $(v_kepg<{})",
            fmt_e(self.ke_threshold)
        ));
        w("  print \"JANSSEN_RECORD i=${i} n=$(count(all)) base_fz=$(c_base:%.12g) wall_fz=$(c_wallz:%.12g) top=${top} steps=${steps} settled=${settled} kepg=$(v_kepg:%.4e) x=${xi} y=${yi}\"");
        for (k, &h) in self.dump_heights.iter().enumerate() {
            let name = Self::dump_name(h);
            w(&format!(
                "  if \"${{top}} >= {} && ${{settled}} == 1 && ${{dumped{k}}} == 0\" then \"write_dump all custom {name} id x y z radius f_side[1] f_side[2] f_side[3] f_side[4] v_fn v_fphi modify sort id format float %.12g\" \"variable dumped{k} equal 1\" \"print 'JANSSEN_DUMP file={name} h={} i=${{i}} n=$(count(all)) top=${{top}}'\"",
                fmt_num(h),
                fmt_num(h)
            ));
        }
        w(&format!(
            "  if \"${{top}} >= {} && ${{settled}} == 1\" then \"jump SELF done\"",
            fmt_num(self.height)
        ));
        w("next i");
        w("jump SELF loop");
        w("label done");
        w("print \"JANSSEN_DONE n=$(count(all)) top=$(bound(all,zmax)+0.5:%.10f) step=$(step)\"");
        Ok(s)
    }
}

/// Shortest round-trip decimal form of `x` (Rust `{}`), e.g. `4`, `0.2`, `57142.857142857145`.
pub fn fmt_num(x: f64) -> String {
    format!("{x}")
}

/// Exponent form for thresholds, e.g. `1e-8`.
fn fmt_e(x: f64) -> String {
    format!("{x:e}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_parameters_give_same_bytes_and_seed_changes_them() {
        let d = Deck3d {
            dump_heights: vec![5.0, 10.0],
            ..Deck3d::default()
        };
        let a = d.render().unwrap();
        assert_eq!(a, d.render().unwrap());
        let b = Deck3d {
            seed: 2,
            ..d.clone()
        }
        .render()
        .unwrap();
        assert_ne!(a, b);
        assert!(a.contains("zcylinder 2 contacts"));
        assert!(a.contains("gran/hooke/history 200000 57142.857142857145 50 25 0.2 1"));
        assert!(a.contains("write_dump all custom wall_h10.dump"));
        assert!(a.contains("random(0,1,1)"));
    }

    #[test]
    fn bad_parameters_are_input_errors() {
        for d in [
            Deck3d {
                diameter: 0.5,
                ..Deck3d::default()
            },
            Deck3d {
                seed: 0,
                ..Deck3d::default()
            },
            Deck3d {
                dump_heights: vec![30.0],
                ..Deck3d::default()
            },
            Deck3d {
                max_steps: 1500,
                ..Deck3d::default()
            },
        ] {
            let e = d.render().unwrap_err();
            assert_eq!(e.exit_code(), 2, "{e}");
        }
    }

    #[test]
    fn chunk_grains_are_stacked_without_overlap() {
        let d = Deck3d {
            chunk: 3,
            ..Deck3d::default()
        };
        let t = d.render().unwrap();
        assert_eq!(t.matches("create_atoms 1 single").count(), 3);
        assert!(t.contains("$(v_top+2.5:%.12f)"));
    }
}
