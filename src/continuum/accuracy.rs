//! Work–precision of the Σ(z) solvers.
