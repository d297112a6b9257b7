//! Pictures a person can look at: an orthographic z-buffer rasteriser with two-sided Lambert
//! shading, several meshes in their own colours, several views side by side, written as PNG;
//! and line plots (training curves, error against run time) with a small pixel font.
//!
//! Architecture invariant: depends on the mesh crate only.

mod line_plot;
mod pixel_font;
mod rasterise;
mod view;

pub use line_plot::{LinePlot, Series};
pub use pixel_font::{draw_text, text_width};
pub use rasterise::{Image, RenderError, render_views, write_png};
pub use view::View;
