//! PNG figures through `plotters`: its charts draw into [`Canvas`], an RGB picture in memory,
//! the `png` crate encodes it and `sphdem_io::atomic` writes it. Text is set in DejaVu Sans,
//! bundled by the `dejavu` crate (free licence) and rasterised by `ab_glyph`, so no system font
//! is needed. (The canvas sets each glyph itself: plotters 0.3.7's own `ab_glyph` drawing drops
//! the glyphs' side bearings, which opens gaps after a "1".)
//!
//! [`LineChart`] draws curves and markers on linear or logarithmic axes; [`figure`] lays out a
//! titled picture of one or more panels; [`Field`] and [`Grid`] draw particles coloured by a
//! quantity (with a colour bar) and a coloured grid of outcomes.

use ab_glyph::{point, Font, FontRef, PxScale, ScaleFont};
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{BackendColor, BackendCoord, BackendTextStyle, DrawingErrorKind};
use sphdem_mpi::driver::DriverError;
use std::path::Path;

/// The drawing surface of a figure or of one of its panels.
pub type Area<'a> = DrawingArea<Canvas<'a>, Shift>;

/// What drawing returns: plotters' errors, boxed.
pub type Drawn = Result<(), Box<dyn std::error::Error>>;

/// The font family every text of a figure uses (registered once, from the bundled font).
const FONT: &str = "sans-serif";

/// Colours for successive curves (the "tab10" palette, distinguishable in colour-blind vision).
pub const PALETTE: [RGBColor; 5] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
];

/// Register the bundled face with plotters, which measures text with it.
fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let bytes = dejavu::sans::regular();
        if plotters::style::register_font(FONT, FontStyle::Normal, bytes).is_err() {
            unreachable!("the bundled DejaVu Sans is a valid TrueType font");
        }
    });
}

/// An RGB picture in memory that plotters draws on: pixels blended by their alpha, text set
/// glyph by glyph with ab_glyph, in the regular face (titles too).
pub struct Canvas<'a> {
    rgb: &'a mut [u8],
    size: (u32, u32),
    font: FontRef<'static>,
}

impl<'a> Canvas<'a> {
    fn new(rgb: &'a mut [u8], size: (u32, u32)) -> Self {
        let font = FontRef::try_from_slice(dejavu::sans::regular())
            .expect("the bundled DejaVu Sans is a valid font");
        Canvas { rgb, size, font }
    }

    /// Blend `colour` at coverage `cover` into pixel (x, y), if it lies on the canvas.
    fn blend(&mut self, (x, y): BackendCoord, colour: BackendColor, cover: f64) {
        let (w, h) = self.size;
        if x < 0 || y < 0 || x >= w as i32 || y >= h as i32 {
            return;
        }
        let a = (colour.alpha * cover).clamp(0.0, 1.0);
        let i = 3 * (y as usize * w as usize + x as usize);
        let (r, g, b) = colour.rgb;
        for (old, new) in self.rgb[i..i + 3].iter_mut().zip([r, g, b]) {
            *old = (f64::from(*old) * (1.0 - a) + f64::from(new) * a).round() as u8;
        }
    }
}

impl DrawingBackend for Canvas<'_> {
    type ErrorType = std::convert::Infallible;

    fn get_size(&self) -> (u32, u32) {
        self.size
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        Ok(())
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        Ok(())
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        colour: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.blend(point, colour, 1.0);
        Ok(())
    }

    /// The text in the box plotters measured for it (anchored as asked, rotated as asked), each
    /// glyph at its own bearing, kerned, the baseline at 0.72 of the size below the box's top.
    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let colour = style.color();
        let ((x0, y0), (x1, y1)) = style
            .layout_box(text)
            .map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?;
        let (width, height) = (x1 - x0, y1 - y0);
        let anchor = style.anchor();
        let dx = match anchor.h_pos {
            HPos::Left => 0,
            HPos::Right => -width,
            HPos::Center => -width / 2,
        };
        let dy = match anchor.v_pos {
            VPos::Top => 0,
            VPos::Center => -height / 2,
            VPos::Bottom => -height,
        };
        let font = self.font.clone();
        let scale = PxScale::from(style.size() as f32);
        let scaled = font.as_scaled(scale);
        let transform = style.transform();
        let baseline = 0.72 * style.size() as f32;
        let (mut caret, mut previous) = (0.0f32, None);
        for c in text.chars() {
            let id = scaled.glyph_id(c);
            if let Some(p) = previous {
                caret += scaled.kern(p, id);
            }
            let glyph = id.with_scale_and_position(scale, point(caret, baseline));
            if let Some(outline) = font.outline_glyph(glyph) {
                let bounds = outline.px_bounds();
                let mut pixels = Vec::new();
                outline.draw(|x, y, cover| {
                    pixels.push((
                        bounds.min.x as i32 + x as i32,
                        bounds.min.y as i32 + y as i32,
                        cover,
                    ))
                });
                for (x, y, cover) in pixels {
                    let (x, y) = transform.transform(x + dx, y + dy);
                    self.blend((pos.0 + x, pos.1 + y), colour, f64::from(cover));
                }
            }
            caret += scaled.h_advance(id);
            previous = Some(id);
        }
        Ok(())
    }
}

/// Text of `size` pixels in the figures' font.
pub fn text(size: u32) -> TextStyle<'static> {
    (FONT, size).into_font().color(&BLACK)
}

/// Draw a `width`×`height` picture titled `title` (with `draw` filling the area below the
/// title) and write it to `path` as a PNG, atomically.
pub fn figure(
    path: &Path,
    (width, height): (u32, u32),
    title: &str,
    draw: impl FnOnce(&Area) -> Drawn,
) -> Result<(), DriverError> {
    register_font();
    let mut rgb = vec![255u8; 3 * width as usize * height as usize];
    let fail = |e: &dyn std::fmt::Display| DriverError::Usage(format!("{}: {e}", path.display()));
    (|| -> Drawn {
        let root = Canvas::new(&mut rgb, (width, height)).into_drawing_area();
        let body = root.titled(title, text(24))?;
        draw(&body)?;
        root.present()?;
        Ok(())
    })()
    .map_err(|e| fail(&format!("cannot draw the plot: {e}")))?;
    let mut png = Vec::new();
    let mut encoder = png::Encoder::new(&mut png, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder
        .write_header()
        .and_then(|mut w| w.write_image_data(&rgb))
        .map_err(|e| fail(&format!("cannot encode the PNG: {e}")))?;
    sphdem_io::atomic::write_atomic(path, &png)?;
    Ok(())
}

/// A number as an axis label: plain where short ("0.05", "200"), otherwise with a power of ten
/// in superscript ("2×10⁻⁴", "10⁶").
pub fn number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let exponent = v.abs().log10().floor() as i32;
    let mantissa = v / 10f64.powi(exponent);
    let mantissa = (mantissa * 1000.0).round() / 1000.0;
    if (-2..=4).contains(&exponent) {
        let scale = 10f64.powi(3 - exponent);
        return format!("{}", (v * scale).round() / scale);
    }
    let power = format!("10{}", superscript(exponent));
    if (mantissa.abs() - 1.0).abs() < 1e-9 {
        format!("{}{power}", if mantissa < 0.0 { "−" } else { "" })
    } else {
        format!("{mantissa}×{power}")
    }
}

/// `n` in superscript digits ("⁻³").
fn superscript(n: i32) -> String {
    n.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            d => ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'][d as usize - '0' as usize],
        })
        .collect()
}

/// One axis: linear or logarithmic over `[lo, hi]`.
#[derive(Copy, Clone, Debug)]
pub enum Axis {
    /// Linear from the first to the second value.
    Linear(f64, f64),
    /// Logarithmic from the first to the second (positive) value.
    Log(f64, f64),
}

impl Axis {
    /// A tick value as its label shows it: on a linear axis, a tick within round-off of zero
    /// (plotters places ticks at lower + k·step) is zero, not "−5.551×10⁻¹⁷".
    pub fn tick(self, v: f64) -> f64 {
        match self {
            Axis::Linear(lo, hi) if v.abs() <= 1e-9 * (hi - lo).abs() => 0.0,
            _ => v,
        }
    }

    /// A linear axis holding `values` with 5 % room on each side.
    pub fn linear_around(values: impl IntoIterator<Item = f64>) -> Axis {
        let (lo, hi) = extent(values);
        let room = 0.05 * (hi - lo).max(1e-12 * hi.abs().max(1.0));
        Axis::Linear(lo - room, hi + room)
    }

    /// A logarithmic axis holding the positive `values` with a factor 1.5 of room each side;
    /// widened to whole decades where the values span less than one and a half (plotters puts
    /// no numbers on a shorter logarithmic axis).
    pub fn log_around(values: impl IntoIterator<Item = f64>) -> Axis {
        let (lo, hi) = extent(values.into_iter().filter(|v| *v > 0.0));
        if (hi / lo).log10() < 1.5 {
            let decade = |x: f64, round: fn(f64) -> f64| 10f64.powf(round(x.log10()));
            Axis::Log(decade(lo / 1.2, f64::floor), decade(hi * 1.2, f64::ceil))
        } else {
            Axis::Log(lo / 1.5, hi * 1.5)
        }
    }
}

/// Smallest and largest finite value (0, 1 if there is none).
fn extent(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::MAX, f64::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if lo > hi {
        (0.0, 1.0)
    } else {
        (lo, hi)
    }
}

/// How a curve is drawn.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Mark {
    /// A solid line through the points.
    Line,
    /// A dashed line through the points (reference solutions).
    Dashed,
    /// A dot at each point.
    Dots,
    /// A line with a dot at each point.
    LineDots,
}

/// One curve of a chart.
pub struct Curve {
    /// Legend text (empty: no legend entry).
    pub label: String,
    /// (x, y) points, in order.
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub colour: RGBColor,
    /// Line, dashes or dots.
    pub mark: Mark,
    /// Text beside each point (empty: none).
    pub notes: Vec<String>,
}

impl Curve {
    /// A curve through `points`, drawn as `mark`.
    pub fn new(label: &str, points: Vec<(f64, f64)>, colour: RGBColor, mark: Mark) -> Self {
        Curve {
            label: label.into(),
            points,
            colour,
            mark,
            notes: Vec::new(),
        }
    }
}

/// A set of axes with curves and a legend.
pub struct LineChart {
    /// x axis title (with units).
    pub x_label: String,
    /// y axis title (with units).
    pub y_label: String,
    /// The x axis.
    pub x: Axis,
    /// The y axis.
    pub y: Axis,
    /// The curves, drawn in order.
    pub curves: Vec<Curve>,
    /// Where the legend goes.
    pub legend: SeriesLabelPosition,
    /// About how many numbers the x axis shows.
    pub x_ticks: usize,
}

impl LineChart {
    /// Axes fitted to every point of `curves` (linear, or logarithmic where asked), legend at
    /// the upper right.
    pub fn fitted(x_label: &str, y_label: &str, log: (bool, bool), curves: Vec<Curve>) -> Self {
        let xs = curves.iter().flat_map(|c| c.points.iter().map(|p| p.0));
        let ys = curves.iter().flat_map(|c| c.points.iter().map(|p| p.1));
        let axis = |log: bool, v: Vec<f64>| {
            if log {
                Axis::log_around(v)
            } else {
                Axis::linear_around(v)
            }
        };
        LineChart {
            x_label: x_label.into(),
            y_label: y_label.into(),
            x: axis(log.0, xs.collect()),
            y: axis(log.1, ys.collect()),
            curves,
            legend: SeriesLabelPosition::UpperRight,
            x_ticks: 10,
        }
    }

    /// Draw the chart filling `area`.
    pub fn draw(&self, area: &Area) -> Drawn {
        use Axis::{Linear, Log};
        match (self.x, self.y) {
            (Linear(a, b), Linear(c, d)) => self.draw_in(area, a..b, c..d),
            (Linear(a, b), Log(c, d)) => self.draw_in(area, a..b, (c..d).log_scale()),
            (Log(a, b), Linear(c, d)) => self.draw_in(area, (a..b).log_scale(), c..d),
            (Log(a, b), Log(c, d)) => self.draw_in(area, (a..b).log_scale(), (c..d).log_scale()),
        }
    }

    fn draw_in<X, Y>(&self, area: &Area, x: X, y: Y) -> Drawn
    where
        X: AsRangedCoord<Value = f64>,
        Y: AsRangedCoord<Value = f64>,
        X::CoordDescType: ValueFormatter<f64>,
        Y::CoordDescType: ValueFormatter<f64>,
    {
        let mut chart = ChartBuilder::on(area)
            .margin(16)
            .x_label_area_size(56)
            .y_label_area_size(84)
            .build_cartesian_2d(x, y)?;
        chart
            .configure_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .x_labels(self.x_ticks)
            .x_label_formatter(&|v| number(self.x.tick(*v)))
            .y_label_formatter(&|v| number(self.y.tick(*v)))
            .label_style(text(16))
            .axis_desc_style(text(19))
            .light_line_style(WHITE)
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()?;
        for c in &self.curves {
            let colour = c.colour;
            let points = c
                .points
                .iter()
                .copied()
                .filter(|(x, y)| x.is_finite() && y.is_finite());
            let line = colour.stroke_width(2);
            let drawn = match c.mark {
                Mark::Line | Mark::LineDots => {
                    chart.draw_series(LineSeries::new(points.clone(), line))?
                }
                Mark::Dashed => {
                    chart.draw_series(DashedLineSeries::new(points.clone(), 8, 5, line))?
                }
                Mark::Dots => {
                    chart.draw_series(points.clone().map(|p| Circle::new(p, 4, colour.filled())))?
                }
            };
            if !c.label.is_empty() {
                // a line, a dot or both, as the curve is drawn
                let line = if c.mark == Mark::Dots { 0.0 } else { 1.0 };
                let dot = if matches!(c.mark, Mark::Dots | Mark::LineDots) {
                    1.0
                } else {
                    0.0
                };
                let gap = if c.mark == Mark::Dashed { 16 } else { 10 };
                drawn.label(c.label.as_str()).legend(move |(x, y)| {
                    let stroke = colour.mix(line).stroke_width(3);
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (10, 0)], stroke)
                        + PathElement::new(vec![(gap, 0), (26, 0)], stroke)
                        + Circle::new((13, 0), 4, colour.mix(dot).filled())
                });
            }
            if c.mark == Mark::LineDots {
                chart.draw_series(points.clone().map(|p| Circle::new(p, 4, colour.filled())))?;
            }
            chart.draw_series(points.zip(&c.notes).map(|(p, note)| {
                EmptyElement::at(p) + Text::new(note.clone(), (8, -20), text(15))
            }))?;
        }
        chart
            .configure_series_labels()
            .position(self.legend.clone())
            .label_font(text(16))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .draw()?;
        Ok(())
    }
}

/// Particles in a rectangle of the plane, each a disc as wide as the particle spacing, coloured
/// by a quantity, with a colour bar; the axes have equal scales.
pub struct Field {
    /// (x, y) of each particle.
    pub points: Vec<(f64, f64)>,
    /// The quantity at each particle.
    pub values: Vec<f64>,
    /// The quantity's name, with units (the colour bar's title).
    pub quantity: String,
    /// Particle spacing (sets the size of the discs).
    pub spacing: f64,
    /// Lower and upper corners of the rectangle.
    pub bounds: ((f64, f64), (f64, f64)),
    /// Axis titles.
    pub x_label: String,
    /// y axis title.
    pub y_label: String,
}

impl Field {
    /// Draw the particles and, to their right, the colour bar, filling `area`.
    pub fn draw(&self, area: &Area) -> Drawn {
        let (w, h) = area.dim_in_pixel();
        let (plot, bar) = area.split_horizontally(w.saturating_sub(150));
        let (lo, hi) = extent(self.values.iter().copied());
        let hi = if hi > lo { hi } else { lo + 1.0 };
        // equal scales: the rectangle, widened or heightened to the shape of the plotting area
        let (margin, x_area, y_area) = (16u32, 56u32, 70u32);
        let pw = (w.saturating_sub(150) - 2 * margin - y_area) as f64;
        let ph = (h - 2 * margin - x_area) as f64;
        let ((x0, y0), (x1, y1)) = self.bounds;
        let scale = ((x1 - x0) / pw).max((y1 - y0) / ph);
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        let (hx, hy) = (scale * pw / 2.0, scale * ph / 2.0);
        let mut chart = ChartBuilder::on(&plot)
            .margin(margin)
            .x_label_area_size(x_area)
            .y_label_area_size(y_area)
            .build_cartesian_2d(cx - hx..cx + hx, cy - hy..cy + hy)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .x_label_formatter(&|v| number(*v))
            .y_label_formatter(&|v| number(*v))
            .label_style(text(16))
            .axis_desc_style(text(19))
            .draw()?;
        let radius = ((0.5 * self.spacing / scale).round() as i32).max(1);
        chart.draw_series(self.points.iter().zip(&self.values).map(|(&p, &v)| {
            Circle::new(
                p,
                radius,
                ViridisRGB::get_color_normalized(v, lo, hi).filled(),
            )
        }))?;
        // the bar below its title, its foot level with the plot's
        bar.draw(&Text::new(
            self.quantity.as_str(),
            (10, margin as i32),
            text(19),
        ))?;
        let mut bar_chart = ChartBuilder::on(&bar)
            .margin_top(margin + 36)
            .margin_bottom(margin + x_area)
            .margin_left(10)
            .set_label_area_size(LabelAreaPosition::Right, 90)
            .build_cartesian_2d(0.0..1.0, lo..hi)?;
        bar_chart
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_label_formatter(&|v| number(*v))
            .label_style(text(16))
            .axis_desc_style(text(19))
            .draw()?;
        let n = 256;
        bar_chart.draw_series((0..n).map(|i| {
            let (a, b) = (
                lo + (hi - lo) * i as f64 / n as f64,
                lo + (hi - lo) * (i + 1) as f64 / n as f64,
            );
            let c = ViridisRGB::get_color_normalized(0.5 * (a + b), lo, hi);
            Rectangle::new([(0.0, a), (1.0, b)], c.filled())
        }))?;
        Ok(())
    }
}

/// One category of a [`Grid`]: its name and colour.
pub struct Category {
    /// Legend text.
    pub name: &'static str,
    /// Fill colour of its cells.
    pub colour: RGBColor,
}

/// A grid of cells over two lists of parameter values, each cell coloured by its category and
/// labelled with a short text; the legend below names the categories.
pub struct Grid {
    /// x axis title and the values along x.
    pub x_label: String,
    /// The values along x, as printed.
    pub x_values: Vec<String>,
    /// y axis title.
    pub y_label: String,
    /// The values along y, as printed.
    pub y_values: Vec<String>,
    /// The categories.
    pub categories: Vec<Category>,
    /// Each cell: (x index, y index, category index, text in the cell).
    pub cells: Vec<(usize, usize, usize, String)>,
}

impl Grid {
    /// Draw the grid and its legend, filling `area`.
    pub fn draw(&self, area: &Area) -> Drawn {
        let (_, h) = area.dim_in_pixel();
        let (plot, legend) = area.split_vertically(h.saturating_sub(44));
        let (nx, ny) = (self.x_values.len() as u32, self.y_values.len() as u32);
        let mut chart = ChartBuilder::on(&plot)
            .margin(16)
            .x_label_area_size(56)
            .y_label_area_size(84)
            // a segmented range a..b has a segment for b too
            .build_cartesian_2d(
                (0..nx.max(1) - 1).into_segmented(),
                (0..ny.max(1) - 1).into_segmented(),
            )?;
        let name = |values: &[String], v: &SegmentValue<u32>| match v {
            SegmentValue::CenterOf(i) => values.get(*i as usize).cloned().unwrap_or_default(),
            _ => String::new(),
        };
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .x_labels(nx as usize + 1)
            .y_labels(ny as usize + 1)
            .x_label_formatter(&|v| name(&self.x_values, v))
            .y_label_formatter(&|v| name(&self.y_values, v))
            .label_style(text(16))
            .axis_desc_style(text(19))
            .draw()?;
        let corner =
            |i: usize, j: usize| (SegmentValue::Exact(i as u32), SegmentValue::Exact(j as u32));
        chart.draw_series(self.cells.iter().map(|(i, j, k, _)| {
            let colour = self.categories[*k].colour;
            Rectangle::new([corner(*i, *j), corner(i + 1, j + 1)], colour.filled())
        }))?;
        chart.draw_series(self.cells.iter().map(|(i, j, _, _)| {
            Rectangle::new(
                [corner(*i, *j), corner(i + 1, j + 1)],
                WHITE.stroke_width(2),
            )
        }))?;
        chart.draw_series(self.cells.iter().map(|(i, j, _, note)| {
            let centre = (
                SegmentValue::CenterOf(*i as u32),
                SegmentValue::CenterOf(*j as u32),
            );
            Text::new(
                note.clone(),
                centre,
                text(15).pos(plotters::style::text_anchor::Pos::new(
                    HPos::Center,
                    VPos::Center,
                )),
            )
        }))?;
        let mut x = 110;
        for c in &self.categories {
            legend.draw(&Rectangle::new([(x, 8), (x + 22, 30)], c.colour.filled()))?;
            legend.draw(&Text::new(c.name, (x + 30, 9), text(17)))?;
            x += 40 + 10 * c.name.chars().count() as i32;
        }
        Ok(())
    }
}

#[cfg(test)]
pub mod tests {
    use super::*;

    /// Width, height and number of distinct colours of the PNG at `path`, decoded.
    pub fn decode(path: &Path) -> (u32, u32, usize) {
        let decoder =
            png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        let colours: std::collections::HashSet<_> = buf[..info.buffer_size()]
            .chunks(3)
            .map(|c| (c[0], c[1], c[2]))
            .collect();
        (info.width, info.height, colours.len())
    }

    /// A fresh directory for the test `name`.
    pub fn scratch(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("sphdem-plot-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn numbers_print_plainly_or_with_superscript_powers() {
        assert_eq!(number(0.05), "0.05");
        assert_eq!(number(200.0), "200");
        assert_eq!(number(0.30000000000000004), "0.3");
        assert_eq!(number(1e-4), "10⁻⁴");
        assert_eq!(number(2e-4), "2×10⁻⁴");
        assert_eq!(number(1e6), "10⁶");
        assert_eq!(number(0.0), "0");
    }

    #[test]
    fn a_tick_at_round_off_from_zero_is_zero_on_a_linear_axis() {
        let axis = Axis::Linear(-0.52, 1.0);
        assert_eq!(number(axis.tick(-5.551115123125783e-17)), "0");
        assert_eq!(number(axis.tick(0.2)), "0.2");
        assert_eq!(Axis::Log(1e-20, 1.0).tick(1e-18), 1e-18);
    }

    #[test]
    fn a_line_chart_on_log_axes_is_a_png_of_the_asked_size() {
        let dir = scratch("chart");
        let path = dir.join("chart.png");
        let chart = LineChart::fitted(
            "run time (s)",
            "error of max|v| (%)",
            (true, true),
            vec![Curve::new(
                "sphdem",
                vec![(0.4, 3.3), (2.2, 2.1), (15.0, 0.66)],
                PALETTE[0],
                Mark::LineDots,
            )],
        );
        figure(&path, (800, 500), "Taylor–Green, Re = 100", |a| {
            chart.draw(a)
        })
        .unwrap();
        let (w, h, colours) = decode(&path);
        assert_eq!((w, h), (800, 500));
        // white, black text, grey grid, the curve's colour and antialiasing shades
        assert!(colours > 20, "{colours} colours: nothing drawn?");
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn an_unwritable_path_is_a_clear_error() {
        let path = Path::new("/nonexistent-dir/plot.png");
        let chart = LineChart::fitted("x", "y", (false, false), Vec::new());
        let err = figure(path, (300, 200), "t", |a| chart.draw(a))
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("/nonexistent-dir/plot.png: cannot write"),
            "{err}"
        );
    }
}
