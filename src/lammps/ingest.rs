//! Reading LAMMPS logs and dumps back into readings and wall-force profiles.
