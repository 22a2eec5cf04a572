//! The continuum model: dΣ/dz = ρg − (P/A) τ(z) with the paper's piecewise wall-force profile.
