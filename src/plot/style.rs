//! The shared look of every figure: size, fonts, palette, and atomic SVG output.

use crate::error::Result;
use plotters::prelude::*;
use std::path::Path;

/// Default figure size in pixels (width, height).
pub const SIZE: (u32, u32) = (900, 620);
/// Font family used everywhere.
pub const FONT: &str = "sans-serif";

/// A colour-blind-safe palette (Okabe–Ito), in order of use; Okabe–Ito's yellow
/// (240, 228, 66), unreadable as a thin line on white, is replaced by Tol's wine.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
    RGBColor(136, 34, 85),
];

/// The i-th palette colour (wraps around).
pub fn color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Renders an SVG into a string with `draw`, then writes it to `path` (atomically for regular
/// files, in place for FIFOs and devices). `draw` gets the root drawing area already filled
/// white.
pub fn render_svg<F>(path: impl AsRef<Path>, size: (u32, u32), draw: F) -> Result<()>
where
    F: FnOnce(&DrawingArea<SVGBackend, plotters::coord::Shift>) -> std::result::Result<(), String>,
{
    let buf = svg_string(size, draw)?;
    crate::io::write_atomic(path, buf.as_bytes())
}

/// Renders an SVG into a string with `draw` (the root area is filled white first).
pub fn svg_string<F>(size: (u32, u32), draw: F) -> Result<String>
where
    F: FnOnce(&DrawingArea<SVGBackend, plotters::coord::Shift>) -> std::result::Result<(), String>,
{
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, size).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|e| crate::error::Error::runtime(e.to_string()))?;
        draw(&root).map_err(|e| crate::error::Error::runtime(format!("drawing failed: {e}")))?;
        root.present()
            .map_err(|e| crate::error::Error::runtime(e.to_string()))?;
    }
    Ok(buf)
}

/// Converts any plotters error into the `String` that [`render_svg`] closures return.
pub fn e2s<E: std::fmt::Debug>(e: E) -> String {
    format!("{e:?}")
}
