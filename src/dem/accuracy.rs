//! What accuracy costs in time (filled below).
