//! Pictures a person can look at: an orthographic z-buffer rasteriser with two-sided Lambert
//! shading, several meshes in their own colours, several views side by side, written as PNG;
//! and line plots (training curves, error against run time) drawn with `plotters`.
//!
//! Architecture invariant: depends on the mesh crate only among the project's crates; needs no
//! system library or font (the plot font is embedded).

mod line_plot;
mod rasterise;
mod view;

pub use line_plot::{LinePlot, Marker, PALETTE, Series};
pub use rasterise::{Image, RenderError, render_files, render_sheet, render_views, write_png};
pub use view::View;

/// Garment colour in pictures (RGB, 0..1).
pub const GARMENT_RGB: [f64; 3] = [0.25, 0.45, 0.85];
/// Body colour in pictures.
pub const BODY_RGB: [f64; 3] = [0.85, 0.72, 0.62];
