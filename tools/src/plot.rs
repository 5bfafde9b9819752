//! Line plots written as PNG files: axes with ticks and numbers, a legend, linear or
//! logarithmic axes. For "look rather than read" results of validate, bench and stress.

use crate::font::glyph;

/// One curve.
pub struct Series {
    /// Legend text.
    pub label: String,
    /// (x, y) points, in order.
    pub points: Vec<(f64, f64)>,
    /// RGB colour.
    pub colour: [u8; 3],
    /// Draw markers at the points instead of only a line.
    pub markers: bool,
    /// Join the points with a line.
    pub line: bool,
    /// A colour per point (markers only); empty: every point in `colour`.
    pub point_colours: Vec<[u8; 3]>,
}

impl Series {
    /// A line through `points`.
    pub fn line(label: &str, points: Vec<(f64, f64)>, colour: [u8; 3]) -> Self {
        Series {
            label: label.into(),
            points,
            colour,
            markers: false,
            line: true,
            point_colours: Vec::new(),
        }
    }
}

/// A blue–green–yellow colour for `t` in [0, 1].
pub fn colour_map(t: f64) -> [u8; 3] {
    let stops = [
        [68.0, 1.0, 84.0],
        [33.0, 145.0, 140.0],
        [253.0, 231.0, 37.0],
    ];
    let t = t.clamp(0.0, 1.0) * 2.0;
    let (i, f) = ((t.floor() as usize).min(1), t - t.floor().min(1.0));
    let c = |k: usize| (stops[i][k] + f * (stops[i + 1][k] - stops[i][k])) as u8;
    [c(0), c(1), c(2)]
}

/// A figure with one set of axes.
pub struct Plot {
    /// Title above the axes.
    pub title: String,
    /// x axis label.
    pub x_label: String,
    /// y axis label.
    pub y_label: String,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Logarithmic y axis.
    pub log_y: bool,
    /// The curves.
    pub series: Vec<Series>,
}

/// Colours for successive series.
pub const PALETTE: [[u8; 3]; 5] = [
    [31, 119, 180],
    [214, 39, 40],
    [44, 160, 44],
    [148, 103, 189],
    [255, 127, 14],
];

struct Canvas {
    w: usize,
    h: usize,
    px: Vec<u8>,
}

impl Canvas {
    fn set(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as usize) < self.w && (y as usize) < self.h {
            let i = 3 * (y as usize * self.w + x as usize);
            self.px[i..i + 3].copy_from_slice(&c);
        }
    }
    fn dot(&mut self, x: i64, y: i64, c: [u8; 3], r: i64) {
        for dy in -r..=r {
            for dx in -r..=r {
                self.set(x + dx, y + dy, c);
            }
        }
    }
    fn line(&mut self, (x0, y0): (f64, f64), (x1, y1): (f64, f64), c: [u8; 3]) {
        let n = ((x1 - x0).abs().max((y1 - y0).abs()).ceil() as usize).max(1);
        for i in 0..=n {
            let t = i as f64 / n as f64;
            let (x, y) = (x0 + t * (x1 - x0), y0 + t * (y1 - y0));
            self.dot(x.round() as i64, y.round() as i64, c, 1);
        }
    }
    fn text(&mut self, x: i64, y: i64, s: &str, c: [u8; 3]) {
        for (k, ch) in s.chars().enumerate() {
            if let Some(rows) = glyph(ch) {
                for (r, bits) in rows.iter().enumerate() {
                    for col in 0..5 {
                        if bits & (0x10 >> col) != 0 {
                            let (px, py) = (x + 12 * k as i64 + 2 * col, y + 2 * r as i64);
                            self.dot(px, py, c, 0);
                            self.set(px + 1, py, c);
                            self.set(px, py + 1, c);
                            self.set(px + 1, py + 1, c);
                        }
                    }
                }
            }
        }
    }
}

fn text_width(s: &str) -> i64 {
    12 * s.chars().count() as i64
}

/// Tick values across [lo, hi]: powers of ten on a log axis, 1-2-5 steps otherwise.
fn ticks(lo: f64, hi: f64, log: bool) -> Vec<f64> {
    if log {
        let (a, b) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
        return (a..=b)
            .map(|e| 10f64.powi(e))
            .filter(|t| *t >= lo * 0.999 && *t <= hi * 1.001)
            .collect();
    }
    let raw = (hi - lo) / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(mag * 10.0);
    let mut t = (lo / step).ceil() * step;
    let mut out = Vec::new();
    while t <= hi + 1e-9 * step {
        out.push(if t.abs() < 1e-12 * step { 0.0 } else { t });
        t += step;
    }
    out
}

fn format_tick(t: f64) -> String {
    if t != 0.0 && (t.abs() >= 1e4 || t.abs() < 1e-2) {
        format!("{t:.0e}")
    } else {
        let s = format!("{t:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

impl Plot {
    /// Render to a PNG file of 900×600 pixels.
    pub fn write(&self, path: &std::path::Path) -> std::io::Result<()> {
        let (w, h) = (900usize, 600usize);
        let mut cv = Canvas {
            w,
            h,
            px: vec![255; w * h * 3],
        };
        let (left, right, top, bottom) = (110.0, 870.0, 60.0, 520.0);
        let pts = self.series.iter().flat_map(|s| s.points.iter().copied());
        let tf = |v: f64, log: bool| if log { v.max(1e-300).log10() } else { v };
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for (x, y) in pts {
            if (self.log_x && x <= 0.0)
                || (self.log_y && y <= 0.0)
                || !x.is_finite()
                || !y.is_finite()
            {
                continue;
            }
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        if x0 > x1 {
            (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
        }
        let pad = |lo: f64, hi: f64, log: bool| {
            if log {
                (lo / 1.5, hi * 1.5)
            } else {
                let d = (hi - lo).abs().max(1e-12 * hi.abs().max(1.0));
                (lo - 0.05 * d, hi + 0.05 * d)
            }
        };
        let (x0, x1) = pad(x0, x1, self.log_x);
        let (y0, y1) = pad(y0, y1, self.log_y);
        let sx = |x: f64| {
            left + (tf(x, self.log_x) - tf(x0, self.log_x))
                / (tf(x1, self.log_x) - tf(x0, self.log_x))
                * (right - left)
        };
        let sy = |y: f64| {
            bottom
                - (tf(y, self.log_y) - tf(y0, self.log_y))
                    / (tf(y1, self.log_y) - tf(y0, self.log_y))
                    * (bottom - top)
        };
        let black = [0, 0, 0];
        let grey = [220, 220, 220];
        for t in ticks(x0, x1, self.log_x) {
            let x = sx(t);
            cv.line((x, top), (x, bottom), grey);
            let s = format_tick(t);
            cv.text(x as i64 - text_width(&s) / 2, bottom as i64 + 10, &s, black);
        }
        for t in ticks(y0, y1, self.log_y) {
            let y = sy(t);
            cv.line((left, y), (right, y), grey);
            let s = format_tick(t);
            cv.text(left as i64 - 8 - text_width(&s), y as i64 - 7, &s, black);
        }
        cv.line((left, top), (left, bottom), black);
        cv.line((left, bottom), (right, bottom), black);
        cv.text(
            (w as i64 - text_width(&self.title)) / 2,
            20,
            &self.title,
            black,
        );
        cv.text(
            (w as i64 - text_width(&self.x_label)) / 2,
            bottom as i64 + 40,
            &self.x_label,
            black,
        );
        cv.text(10, top as i64 - 24, &self.y_label, black);
        for (k, s) in self.series.iter().enumerate() {
            let mut prev: Option<(f64, f64)> = None;
            for (i, &(x, y)) in s.points.iter().enumerate() {
                if !(x.is_finite() && y.is_finite())
                    || (self.log_x && x <= 0.0)
                    || (self.log_y && y <= 0.0)
                {
                    prev = None;
                    continue;
                }
                let p = (sx(x), sy(y));
                if let (true, Some(q)) = (s.line, prev) {
                    cv.line(q, p, s.colour);
                }
                if s.markers {
                    let c = s.point_colours.get(i).copied().unwrap_or(s.colour);
                    cv.dot(p.0 as i64, p.1 as i64, c, if s.line { 4 } else { 1 });
                }
                prev = Some(p);
            }
            let ly = top as i64 + 12 + 22 * k as i64;
            cv.line(
                (right - 330.0, ly as f64 + 6.0),
                (right - 300.0, ly as f64 + 6.0),
                s.colour,
            );
            cv.text(right as i64 - 290, ly, &s.label, black);
        }
        std::fs::write(path, crate::png::encode(w, h, &cv.px))
    }
}
