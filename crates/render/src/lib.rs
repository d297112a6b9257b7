//! Pictures a person can look at: an orthographic z-buffer rasteriser with two-sided Lambert
//! shading, several meshes in their own colours, several views side by side, written as PNG.
//!
//! Architecture invariant: depends on the mesh crate only.

mod rasterise;
mod view;

pub use rasterise::{Image, RenderError, render_views, write_png};
pub use view::View;
