use crate::{Image, draw_text, text_width};

/// One curve of a plot.
#[derive(Debug, Clone)]
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
    pub rgb: [u8; 3],
    /// Draw a square at each point.
    pub markers: bool,
}

/// A line plot: axes with their ranges labelled, curves, a legend.
#[derive(Debug, Clone, Default)]
pub struct LinePlot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
    pub series: Vec<Series>,
}

const MARGIN_L: usize = 90;
const MARGIN_R: usize = 20;
const MARGIN_T: usize = 40;
const MARGIN_B: usize = 50;

impl LinePlot {
    /// Renders at `width` × `height`. Non-finite points (and non-positive ones on a log axis)
    /// are left out.
    pub fn render(&self, width: usize, height: usize) -> Image {
        let mut img = Image::filled(width, height, [255, 255, 255]);
        let tx = |v: f64, log: bool| if log { if v > 0.0 { v.log10() } else { f64::NAN } } else { v };
        let pts: Vec<Vec<(f64, f64)>> = self
            .series
            .iter()
            .map(|s| {
                s.points
                    .iter()
                    .map(|&(x, y)| (tx(x, self.log_x), tx(y, self.log_y)))
                    .filter(|(x, y)| x.is_finite() && y.is_finite())
                    .collect()
            })
            .collect();
        let all = pts.iter().flatten();
        let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for &(x, y) in all {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        if !x0.is_finite() {
            (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
        }
        let pad = |a: f64, b: f64| {
            let d = (b - a).abs().max(1e-12) * 0.05;
            (a - d, b + d)
        };
        let (x0, x1) = pad(x0, x1);
        let (y0, y1) = pad(y0, y1);
        let (pw, ph) =
            (width.saturating_sub(MARGIN_L + MARGIN_R).max(1), height.saturating_sub(MARGIN_T + MARGIN_B).max(1));
        let px = |x: f64| MARGIN_L as f64 + (x - x0) / (x1 - x0) * pw as f64;
        let py = |y: f64| (MARGIN_T + ph) as f64 - (y - y0) / (y1 - y0) * ph as f64;
        let grey = [200, 200, 200];
        let black = [0, 0, 0];
        // Grid at 5 ticks per axis, labels at each.
        for k in 0..=4 {
            let f = k as f64 / 4.0;
            let (gx, gy) = (x0 + f * (x1 - x0), y0 + f * (y1 - y0));
            img.line(px(gx), MARGIN_T as f64, px(gx), (MARGIN_T + ph) as f64, grey, 1);
            img.line(MARGIN_L as f64, py(gy), (MARGIN_L + pw) as f64, py(gy), grey, 1);
            let lx = label(gx, self.log_x);
            let ly = label(gy, self.log_y);
            let xw = text_width(&lx, 2);
            draw_text(&mut img, (px(gx) as usize).saturating_sub(xw / 2), MARGIN_T + ph + 8, &lx, 2, black);
            let yw = text_width(&ly, 2);
            draw_text(&mut img, MARGIN_L.saturating_sub(yw + 6), (py(gy) as usize).saturating_sub(5), &ly, 2, black);
        }
        img.rect_outline(MARGIN_L, MARGIN_T, pw, ph, black);
        draw_text(&mut img, MARGIN_L, 10, &self.title, 3, black);
        let xl = &self.x_label;
        draw_text(
            &mut img,
            MARGIN_L + pw.saturating_sub(text_width(xl, 2)) / 2,
            height.saturating_sub(18),
            xl,
            2,
            black,
        );
        draw_text(&mut img, 4, MARGIN_T.saturating_sub(14), &self.y_label, 2, black);
        for (s, p) in self.series.iter().zip(&pts) {
            for w in p.windows(2) {
                img.line(px(w[0].0), py(w[0].1), px(w[1].0), py(w[1].1), s.rgb, 2);
            }
            if s.markers {
                for &(x, y) in p {
                    img.square(px(x), py(y), 7, s.rgb);
                }
            }
        }
        // Legend, top right inside the frame.
        let lw = self.series.iter().map(|s| text_width(&s.name, 2)).max().unwrap_or(0) + 40;
        let lx = (MARGIN_L + pw).saturating_sub(lw + 8);
        for (k, s) in self.series.iter().enumerate() {
            let y = MARGIN_T + 8 + 16 * k;
            img.line(lx as f64, y as f64 + 5.0, lx as f64 + 24.0, y as f64 + 5.0, s.rgb, 3);
            draw_text(&mut img, lx + 32, y, &s.name, 2, black);
        }
        img
    }
}

/// A tick label: the value (10^v on a log axis) with 3 significant digits.
fn label(v: f64, log: bool) -> String {
    let x = if log { 10f64.powf(v) } else { v };
    if x == 0.0 {
        "0".into()
    } else if x.abs() >= 1e4 || x.abs() < 1e-2 {
        format!("{x:.1e}")
    } else {
        let digits = (2 - x.abs().log10().floor() as i32).max(0) as usize;
        format!("{x:.digits$}")
    }
}

impl Image {
    pub fn filled(width: usize, height: usize, rgb: [u8; 3]) -> Self {
        Self { width, height, rgb: rgb.iter().copied().cycle().take(width * height * 3).collect() }
    }

    /// Sets one pixel; outside the image is a no-op.
    pub fn set(&mut self, x: usize, y: usize, rgb: [u8; 3]) {
        if x < self.width && y < self.height {
            let i = 3 * (y * self.width + x);
            self.rgb[i..i + 3].copy_from_slice(&rgb);
        }
    }

    /// A straight line `thickness` pixels wide (sampled at half-pixel steps).
    pub fn line(&mut self, x0: f64, y0: f64, x1: f64, y1: f64, rgb: [u8; 3], thickness: usize) {
        let steps = ((x1 - x0).abs().max((y1 - y0).abs()) * 2.0).ceil().clamp(1.0, 1e5) as usize;
        for k in 0..=steps {
            let t = k as f64 / steps as f64;
            let (x, y) = (x0 + t * (x1 - x0), y0 + t * (y1 - y0));
            self.square(x, y, thickness, rgb);
        }
    }

    /// A filled square of side `size` centred at (x, y).
    pub fn square(&mut self, x: f64, y: f64, size: usize, rgb: [u8; 3]) {
        if !(x.is_finite() && y.is_finite()) || x < -1e6 || y < -1e6 {
            return;
        }
        let h = size as f64 / 2.0;
        let (xs, ys) = ((x - h).round().max(0.0) as usize, (y - h).round().max(0.0) as usize);
        for dy in 0..size {
            for dx in 0..size {
                self.set(xs + dx, ys + dy, rgb);
            }
        }
    }

    pub fn rect_outline(&mut self, x: usize, y: usize, w: usize, h: usize, rgb: [u8; 3]) {
        let (x0, y0, x1, y1) = (x as f64, y as f64, (x + w) as f64, (y + h) as f64);
        self.line(x0, y0, x1, y0, rgb, 1);
        self.line(x1, y0, x1, y1, rgb, 1);
        self.line(x1, y1, x0, y1, rgb, 1);
        self.line(x0, y1, x0, y0, rgb, 1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_curves_in_their_colours() {
        let plot = LinePlot {
            title: "t".into(),
            log_y: true,
            series: vec![Series {
                name: "a".into(),
                points: vec![(0.0, 1.0), (1.0, 10.0), (2.0, f64::NAN), (3.0, -1.0)],
                rgb: [255, 0, 0],
                markers: true,
            }],
            ..Default::default()
        };
        let img = plot.render(400, 300);
        assert_eq!(img.rgb.len(), 400 * 300 * 3);
        let red = img.rgb.chunks(3).filter(|p| p == &[255, 0, 0]).count();
        assert!(red > 100, "{red} red pixels");
        assert_eq!(label(2.0, true), "100");
        assert_eq!(label(0.5, false), "0.500");
        assert_eq!(label(123.4, false), "123");
    }
}
