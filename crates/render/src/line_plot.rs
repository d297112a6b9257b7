use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::ranged1d::{AsRangedCoord, Ranged, ValueFormatter};
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::{Image, RenderError, write_png};

/// How a series marks its points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    None,
    Circle,
    Square,
    Triangle,
    Cross,
}

impl Marker {
    /// The markers in the order [`PALETTE`] pairs them with colours.
    pub const CYCLE: [Marker; 4] = [Marker::Circle, Marker::Square, Marker::Triangle, Marker::Cross];
}

/// Twelve distinct colours (Tableau's ten, black and navy): series `i` takes colour `i` and
/// marker `i % 4`, so no two of twelve series look alike.
pub const PALETTE: [[u8; 3]; 12] = [
    [31, 119, 180],
    [255, 127, 14],
    [44, 160, 44],
    [214, 39, 40],
    [148, 103, 189],
    [140, 86, 75],
    [227, 119, 194],
    [127, 127, 127],
    [188, 189, 34],
    [23, 190, 207],
    [0, 0, 0],
    [0, 0, 128],
];

/// One curve of a plot.
#[derive(Debug, Clone)]
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
    pub rgb: [u8; 3],
    pub marker: Marker,
    /// Join the points with a line.
    pub line: bool,
}

impl Series {
    /// Series `index` of a plot in its own colour and marker ([`PALETTE`], [`Marker::CYCLE`]).
    pub fn styled(index: usize, name: impl Into<String>, points: Vec<(f64, f64)>, line: bool) -> Self {
        Self {
            name: name.into(),
            points,
            rgb: PALETTE[index % PALETTE.len()],
            marker: Marker::CYCLE[index % Marker::CYCLE.len()],
            line,
        }
    }
}

/// A line plot drawn with `plotters`: a title above the axes, labelled axes (linear or log),
/// the curves, and a legend in a panel of its own beside the axes (so it covers no point).
#[derive(Debug, Clone, Default)]
pub struct LinePlot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
    pub series: Vec<Series>,
}

const FONT: &str = "sans-serif";

type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;

/// Registers the embedded font with plotters once (no system font is needed).
fn register_font() -> Result<(), RenderError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT).is_ok()
    });
    if ok { Ok(()) } else { Err(RenderError::Plot("the embedded font did not load".into())) }
}

fn plot_err(e: impl std::fmt::Display) -> RenderError {
    RenderError::Plot(e.to_string())
}

impl LinePlot {
    /// Draws the plot at `width` × `height` pixels. Non-finite points (and non-positive ones
    /// on a log axis) are left out.
    pub fn render(&self, width: usize, height: usize) -> Result<Image, RenderError> {
        register_font()?;
        let (w, h) = (width.max(320) as u32, height.max(240) as u32);
        let mut rgb = vec![255u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
            root.fill(&WHITE).map_err(plot_err)?;
            let root = root.titled(&self.title, (FONT, 22)).map_err(plot_err)?;
            let legend_w = self.legend_width();
            let (chart_area, legend_area) = root.split_horizontally(w.saturating_sub(legend_w));
            self.draw_chart(&chart_area)?;
            self.draw_legend(&legend_area)?;
            root.present().map_err(plot_err)?;
        }
        Ok(Image { width: w as usize, height: h as usize, rgb })
    }

    /// [`LinePlot::render`], written as PNG.
    pub fn write_png(&self, path: &Path, width: usize, height: usize) -> Result<(), RenderError> {
        write_png(&self.render(width, height)?, path)
    }

    fn legend_width(&self) -> u32 {
        let longest = self.series.iter().map(|s| s.name.chars().count()).max().unwrap_or(0) as u32;
        (longest * 8 + 56).clamp(120, 360)
    }

    /// The drawable points of each series (non-finite ones, and non-positive ones on a log
    /// axis, left out) and their range, padded.
    fn points_and_range(&self) -> (Vec<Vec<(f64, f64)>>, [f64; 4]) {
        let keep = |v: f64, log: bool| v.is_finite() && (!log || v > 0.0);
        let pts: Vec<Vec<(f64, f64)>> = self
            .series
            .iter()
            .map(|s| s.points.iter().copied().filter(|&(x, y)| keep(x, self.log_x) && keep(y, self.log_y)).collect())
            .collect();
        let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for &(x, y) in pts.iter().flatten() {
            (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
        }
        if !x0.is_finite() {
            (x0, x1, y0, y1) = (1.0, 10.0, 1.0, 10.0);
        }
        // 6 % of the span on each side (a factor on a log axis).
        let pad = |a: f64, b: f64, log: bool| {
            if log {
                let f = (b / a).max(1.0 + 1e-9).powf(0.06).max(1.05);
                (a / f, b * f)
            } else {
                let d = (b - a).abs().max(1e-9) * 0.06;
                (a - d, b + d)
            }
        };
        let ((x0, x1), (y0, y1)) = (pad(x0, x1, self.log_x), pad(y0, y1, self.log_y));
        (pts, [x0, x1, y0, y1])
    }

    fn draw_chart(&self, area: &Area<'_>) -> Result<(), RenderError> {
        let (pts, [x0, x1, y0, y1]) = self.points_and_range();
        match (self.log_x, self.log_y) {
            (false, false) => self.draw_axes(area, &pts, x0..x1, y0..y1),
            (true, false) => self.draw_axes(area, &pts, (x0..x1).log_scale(), y0..y1),
            (false, true) => self.draw_axes(area, &pts, x0..x1, (y0..y1).log_scale()),
            (true, true) => self.draw_axes(area, &pts, (x0..x1).log_scale(), (y0..y1).log_scale()),
        }
    }

    fn draw_axes<X, Y>(&self, area: &Area<'_>, pts: &[Vec<(f64, f64)>], x: X, y: Y) -> Result<(), RenderError>
    where
        X: AsRangedCoord<Value = f64>,
        Y: AsRangedCoord<Value = f64>,
        X::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
        Y::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
    {
        let mut chart = ChartBuilder::on(area)
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(x, y)
            .map_err(plot_err)?;
        let fmt = |v: &f64| tick(*v);
        chart
            .configure_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .x_labels(12)
            .y_labels(12)
            .x_label_formatter(&fmt)
            .y_label_formatter(&fmt)
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 16))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(plot_err)?;
        for (s, p) in self.series.iter().zip(pts) {
            let colour = RGBColor(s.rgb[0], s.rgb[1], s.rgb[2]);
            if s.line && p.len() > 1 {
                // Thick polylines get spiky mitre joins at sharp turns: dense curves are thin.
                let width = if p.len() > 50 { 1 } else { 2 };
                chart.draw_series(LineSeries::new(p.iter().copied(), colour.stroke_width(width))).map_err(plot_err)?;
            }
            let style = colour.filled();
            match s.marker {
                Marker::None => {}
                Marker::Circle => {
                    chart.draw_series(p.iter().map(|&q| Circle::new(q, 5, style))).map_err(plot_err)?;
                }
                Marker::Square => {
                    chart
                        .draw_series(p.iter().map(|&q| EmptyElement::at(q) + Rectangle::new([(-5, -5), (5, 5)], style)))
                        .map_err(plot_err)?;
                }
                Marker::Triangle => {
                    chart.draw_series(p.iter().map(|&q| TriangleMarker::new(q, 7, style))).map_err(plot_err)?;
                }
                Marker::Cross => {
                    chart.draw_series(p.iter().map(|&q| Cross::new(q, 6, colour.stroke_width(3)))).map_err(plot_err)?;
                }
            }
        }
        Ok(())
    }

    fn draw_legend(&self, area: &Area<'_>) -> Result<(), RenderError> {
        let text = TextStyle::from((FONT, 14).into_font()).color(&BLACK);
        for (i, s) in self.series.iter().enumerate() {
            let y = 40 + 24 * i as i32;
            let colour = RGBColor(s.rgb[0], s.rgb[1], s.rgb[2]);
            if s.line {
                area.draw(&PathElement::new(vec![(6, y), (34, y)], colour.stroke_width(2))).map_err(plot_err)?;
            }
            let style = colour.filled();
            let c = (20, y);
            match s.marker {
                Marker::None => {}
                Marker::Circle => area.draw(&Circle::new(c, 5, style)).map_err(plot_err)?,
                Marker::Square => area.draw(&Rectangle::new([(15, y - 5), (25, y + 5)], style)).map_err(plot_err)?,
                Marker::Triangle => area.draw(&TriangleMarker::new(c, 7, style)).map_err(plot_err)?,
                Marker::Cross => area.draw(&Cross::new(c, 6, colour.stroke_width(3))).map_err(plot_err)?,
            }
            area.draw(&Text::new(s.name.clone(), (42, y - 8), text.clone())).map_err(plot_err)?;
        }
        Ok(())
    }
}

/// A tick label: at most three significant digits, no trailing zeros.
fn tick(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let digits = (2 - v.abs().log10().floor() as i32).max(0) as usize;
    let text = format!("{v:.digits$}");
    if text.contains('.') { text.trim_end_matches('0').trim_end_matches('.').to_string() } else { text }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_curves_markers_and_text() {
        let plot = LinePlot {
            title: "t".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            log_x: true,
            log_y: true,
            series: (0..12)
                .map(|i| Series::styled(i, format!("s{i}"), vec![(1.0 + i as f64, 2.0), (10.0, 3.0)], i == 0))
                .collect(),
        };
        let img = plot.render(800, 500).expect("renders");
        assert_eq!(img.rgb.len(), 800 * 500 * 3);
        // Every palette colour appears (each series drew its marker and legend entry).
        for c in PALETTE {
            assert!(img.rgb.chunks_exact(3).any(|p| p == c), "{c:?} missing");
        }
        // Text was drawn: some dark grey anti-aliased pixels that are no palette colour.
        assert!(img.rgb.chunks_exact(3).any(|p| p[0] == p[1] && p[1] == p[2] && p[0] > 40 && p[0] < 200));
        assert_eq!(tick(31.62), "31.6");
        assert_eq!(tick(0.004), "0.004");
        assert_eq!(tick(200.0), "200");
    }
}
