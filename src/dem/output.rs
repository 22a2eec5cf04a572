//! Outputs (filled below).
