//! Protocols (filled below).
