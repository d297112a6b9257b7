use std::path::Path;

use gensim_mesh::{TriMesh, Vec3};

use crate::View;

/// An RGB picture.
#[derive(Debug, Clone)]
pub struct Image {
    pub width: usize,
    pub height: usize,
    pub rgb: Vec<u8>,
}

#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error("nothing to render")]
    Empty,
    #[error("cannot write {path}: {message}")]
    Write { path: String, message: String },
    #[error("plot: {0}")]
    Plot(String),
}

/// `gensim render`: a garment in the garment colour over a body in the body colour (a lone
/// mesh in the body colour), from the front, three-quarter, side and back, written to `out`.
pub fn render_files(garment: &TriMesh, body: Option<&TriMesh>, size: usize, out: &Path) -> Result<(), RenderError> {
    let mut meshes = vec![(garment, if body.is_some() { crate::GARMENT_RGB } else { crate::BODY_RGB })];
    if let Some(b) = body {
        meshes.push((b, crate::BODY_RGB));
    }
    let views = [crate::View::FRONT, crate::View::THREE_QUARTER, crate::View::SIDE, crate::View::BACK];
    write_png(&render_views(&meshes, &views, size)?, out)
}

/// Renders `meshes` (each with an RGB colour in 0..1) from each view, side by side; each view is
/// `size` pixels high. All views share one scale so sizes compare.
pub fn render_views(meshes: &[(&TriMesh, [f64; 3])], views: &[View], size: usize) -> Result<Image, RenderError> {
    if meshes.is_empty() || views.is_empty() || meshes.iter().all(|(m, _)| m.faces.is_empty()) {
        return Err(RenderError::Empty);
    }
    let framing = Framing::around(meshes.iter().map(|m| m.0));
    let mut img = Image { width: size * views.len(), height: size, rgb: vec![255; size * views.len() * size * 3] };
    for (vi, view) in views.iter().enumerate() {
        draw_tile(&mut img, vi, meshes, view, size, &framing);
    }
    Ok(img)
}

/// A contact sheet: each frame's meshes (with their colours) from `view`, frames side by side in
/// one row, all at one scale and centre so the motion shows; each tile is `size` pixels high.
pub fn render_sheet(frames: &[Vec<(&TriMesh, [f64; 3])>], view: &View, size: usize) -> Result<Image, RenderError> {
    if frames.is_empty() || frames.iter().flatten().all(|(m, _)| m.faces.is_empty()) {
        return Err(RenderError::Empty);
    }
    let framing = Framing::around(frames.iter().flatten().map(|m| m.0));
    let mut img = Image { width: size * frames.len(), height: size, rgb: vec![255; size * frames.len() * size * 3] };
    for (i, meshes) in frames.iter().enumerate() {
        draw_tile(&mut img, i, meshes, view, size, &framing);
    }
    Ok(img)
}

/// The bounding sphere every tile of a picture is framed on.
struct Framing {
    centre: Vec3,
    radius: f64,
}

impl Framing {
    fn around<'a>(meshes: impl Iterator<Item = &'a TriMesh>) -> Self {
        let mut lo = Vec3::repeat(f64::INFINITY);
        let mut hi = Vec3::repeat(f64::NEG_INFINITY);
        for m in meshes {
            for p in &m.positions {
                lo = lo.inf(p);
                hi = hi.sup(p);
            }
        }
        Self { centre: (lo + hi) / 2.0, radius: ((hi - lo).norm() / 2.0).max(1e-6) }
    }
}

/// Rasterises `meshes` from `view` into the `tile`-th `size`-pixel square of `img`.
fn draw_tile(
    img: &mut Image,
    tile: usize,
    meshes: &[(&TriMesh, [f64; 3])],
    view: &View,
    size: usize,
    framing: &Framing,
) {
    let w = img.width;
    let (centre, radius) = (framing.centre, framing.radius);
    let light = Vec3::new(0.3, 0.5, 1.0).normalize();
    let mut depth = vec![f64::NEG_INFINITY; size * size];
    let scale = size as f64 / (2.05 * radius);
    let to_px = |p: &Vec3| {
        let c = view.to_camera(&(p - centre));
        Vec3::new(size as f64 / 2.0 + c.x * scale, size as f64 / 2.0 - c.y * scale, c.z)
    };
    for (mesh, colour) in meshes {
        let px: Vec<Vec3> = mesh.positions.iter().map(to_px).collect();
        for t in &mesh.faces {
            let [a, b, c] = t.map(|i| px[i as usize]);
            let [wa, wb, wc] = t.map(|i| view.to_camera(&mesh.positions[i as usize]));
            let n = (wb - wa).cross(&(wc - wa));
            let nn = n.norm();
            if nn.is_nan() || nn <= 0.0 {
                continue;
            }
            // Two-sided Lambert plus ambient.
            let shade = 0.25 + 0.75 * (n.dot(&light) / nn).abs();
            let rgb = colour.map(|x| (x * shade * 255.0).clamp(0.0, 255.0) as u8);
            let (x0, x1) =
                (a.x.min(b.x).min(c.x).floor().max(0.0) as usize, a.x.max(b.x).max(c.x).ceil().min(size as f64 - 1.0));
            let (y0, y1) =
                (a.y.min(b.y).min(c.y).floor().max(0.0) as usize, a.y.max(b.y).max(c.y).ceil().min(size as f64 - 1.0));
            if x1 < 0.0 || y1 < 0.0 {
                continue;
            }
            let area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
            if area.abs() < 1e-12 {
                continue;
            }
            for y in y0..=(y1 as usize) {
                for x in x0..=(x1 as usize) {
                    let (fx, fy) = (x as f64 + 0.5, y as f64 + 0.5);
                    let w0 = ((b.x - fx) * (c.y - fy) - (b.y - fy) * (c.x - fx)) / area;
                    let w1 = ((c.x - fx) * (a.y - fy) - (c.y - fy) * (a.x - fx)) / area;
                    let w2 = 1.0 - w0 - w1;
                    if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                        continue;
                    }
                    let z = w0 * a.z + w1 * b.z + w2 * c.z;
                    let k = y * size + x;
                    if z > depth[k] {
                        depth[k] = z;
                        let o = (y * w + tile * size + x) * 3;
                        img.rgb[o..o + 3].copy_from_slice(&rgb);
                    }
                }
            }
        }
    }
}

/// Writes an image as PNG.
pub fn write_png(img: &Image, path: &Path) -> Result<(), RenderError> {
    let err = |e: String| RenderError::Write { path: path.display().to_string(), message: e };
    let file = std::fs::File::create(path).map_err(|e| err(e.to_string()))?;
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), img.width as u32, img.height as u32);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut writer = enc.write_header().map_err(|e| err(e.to_string()))?;
    writer.write_image_data(&img.rgb).map_err(|e| err(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_triangle_covers_pixels_in_its_colour() {
        let m = TriMesh::new(
            vec![Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(0.0, 1.0, 0.0)],
            vec![[0, 1, 2]],
        )
        .expect("valid");
        let img = render_views(&[(&m, [1.0, 0.0, 0.0])], &[View::FRONT], 64).expect("renders");
        let centre = (32 * 64 + 32) * 3;
        assert!(img.rgb[centre] > 100 && img.rgb[centre + 1] == 0);
        assert_eq!(&img.rgb[0..3], &[255, 255, 255]);
    }
}
