//! The pictures of the `sphdem` commands, each drawn from plain data (so tests draw them
//! without a run): the Taylor–Green decay and particles, `bench`'s error against run time,
//! `scale`'s speed-up and efficiency, `stress`'s stability map, and one picture per validation
//! case (Poiseuille, dem_bounce, dem_impacts).

use crate::plot::{figure, Axis, Category, Curve, Drawn, Field, Grid, LineChart, Mark, PALETTE};
use plotters::prelude::{RGBColor, SeriesLabelPosition};
use sphdem_mpi::driver::DriverError;
use std::path::Path;

/// Size of a one-panel figure and of a two-panel one, in pixels.
const ONE: (u32, u32) = (1000, 700);
const TWO: (u32, u32) = (1500, 650);

/// A figure of two charts side by side.
fn pair(path: &Path, title: &str, left: &LineChart, right: &LineChart) -> Result<(), DriverError> {
    figure(path, TWO, title, |area| -> Drawn {
        let (a, b) = area.split_horizontally(TWO.0 / 2);
        left.draw(&a)?;
        right.draw(&b)
    })
}

/// A figure of one chart.
fn single(path: &Path, title: &str, chart: &LineChart) -> Result<(), DriverError> {
    figure(path, ONE, title, |area| chart.draw(area))
}

/// Pairs of `x` and `y`.
fn zip(x: &[f64], y: impl IntoIterator<Item = f64>) -> Vec<(f64, f64)> {
    x.iter().copied().zip(y).collect()
}

/// `validate taylor_green`: max|v| and the kinetic energy E over time, each relative to its
/// start, against the exact decay (left, logarithmic), and the relative error of max|v| with
/// the pass bound `bound` (right). `exact[i]` is e^(−8π²t/Re) at `time[i]`.
pub fn taylor_green_decay(
    path: &Path,
    title: &str,
    time: &[f64],
    max_v: &[f64],
    energy: &[f64],
    exact: &[f64],
    bound: f64,
) -> Result<(), DriverError> {
    let relative = |v: &[f64]| zip(time, v.iter().map(|x| x / v[0]));
    let mut decay = LineChart::fitted(
        "time t",
        "max|v| / max|v|(0)   and   E / E(0)",
        (false, true),
        vec![
            Curve::new("sphdem max|v|", relative(max_v), PALETTE[0], Mark::Line),
            Curve::new(
                "exact e^(−8π²t/Re)",
                zip(time, exact.iter().copied()),
                PALETTE[0],
                Mark::Dashed,
            ),
            Curve::new(
                "sphdem kinetic energy E",
                relative(energy),
                PALETTE[1],
                Mark::Line,
            ),
            Curve::new(
                "exact e^(−16π²t/Re)",
                zip(time, exact.iter().map(|e| e * e)),
                PALETTE[1],
                Mark::Dashed,
            ),
        ],
    );
    decay.legend = SeriesLabelPosition::LowerLeft;
    let error = time
        .iter()
        .zip(max_v.iter().zip(exact))
        .map(|(t, (v, e))| (*t, 100.0 * (v / (max_v[0] * e) - 1.0)))
        .collect();
    let (t0, t1) = (time[0], time[time.len() - 1]);
    let b = 100.0 * bound;
    let mut err = LineChart::fitted(
        "time t",
        "relative error of max|v| (%)",
        (false, false),
        vec![
            Curve::new("sphdem against exact", error, PALETTE[0], Mark::Line),
            Curve::new(
                &format!("pass bound ±{b} % (at the end)"),
                vec![(t0, b), (t1, b)],
                PALETTE[1],
                Mark::Dashed,
            ),
            Curve::new("", vec![(t0, -b), (t1, -b)], PALETTE[1], Mark::Dashed),
        ],
    );
    err.legend = SeriesLabelPosition::LowerRight;
    pair(path, title, &decay, &err)
}

/// `validate taylor_green`: the particles of the last output coloured by their speed.
pub fn particles(path: &Path, title: &str, field: &Field) -> Result<(), DriverError> {
    figure(path, (1000, 860), title, |area| field.draw(area))
}

/// One resolution of `bench taylor_green`.
pub struct BenchPoint {
    /// Particles per side.
    pub nx: usize,
    /// Wall-clock seconds of the run.
    pub seconds: f64,
    /// Largest relative error of max|v| over the run.
    pub error: f64,
}

/// `bench taylor_green`: the largest error of max|v| against the run time, one point per
/// resolution, logarithmic axes.
pub fn bench(path: &Path, title: &str, points: &[BenchPoint]) -> Result<(), DriverError> {
    let mut curve = Curve::new(
        "sphdem, one point per resolution",
        points
            .iter()
            .map(|p| (p.seconds, 100.0 * p.error))
            .collect(),
        PALETTE[0],
        Mark::LineDots,
    );
    curve.notes = points.iter().map(|p| format!("nx = {}", p.nx)).collect();
    let chart = LineChart::fitted(
        "run time (s)",
        "largest error of max|v| over the run (%)",
        (true, true),
        vec![curve],
    );
    single(path, title, &chart)
}

/// One combination of `bench --options`.
pub struct OptionsPoint {
    /// The kernel's name (one colour per kernel).
    pub kernel: &'static str,
    /// The text beside the point: the viscosity and the switches.
    pub label: String,
    /// Wall-clock seconds of the run.
    pub seconds: f64,
    /// The case's error.
    pub error: f64,
}

/// `bench --options`: the error (axis title `y_label`) against the run time, one labelled
/// point per combination, one colour per kernel, logarithmic axes.
pub fn bench_options(
    path: &Path,
    title: &str,
    y_label: &str,
    points: &[OptionsPoint],
) -> Result<(), DriverError> {
    let mut kernels: Vec<&str> = Vec::new();
    for p in points {
        if !kernels.contains(&p.kernel) {
            kernels.push(p.kernel);
        }
    }
    let curves = kernels
        .iter()
        .zip(PALETTE.iter().cycle())
        .map(|(kernel, colour)| {
            let of_kernel = || points.iter().filter(|p| p.kernel == *kernel);
            let mut curve = Curve::new(
                kernel,
                of_kernel().map(|p| (p.seconds, 100.0 * p.error)).collect(),
                *colour,
                Mark::Dots,
            );
            curve.notes = of_kernel().map(|p| p.label.clone()).collect();
            curve
        })
        .collect();
    let chart = LineChart::fitted("run time (s)", y_label, (true, true), curves);
    single(path, title, &chart)
}

/// One rank count of `scale taylor_green`.
pub struct ScalePoint {
    /// Number of ranks.
    pub ranks: usize,
    /// Speed-up over the first rank count's run, times that count.
    pub speed_up: f64,
    /// Parallel efficiency T(1) / (P·T(P)).
    pub efficiency: f64,
}

/// `scale taylor_green`: speed-up (left, with the ideal) and parallel efficiency (right)
/// against the number of ranks.
pub fn scale(path: &Path, title: &str, points: &[ScalePoint]) -> Result<(), DriverError> {
    let ranks: Vec<f64> = points.iter().map(|p| p.ranks as f64).collect();
    let mut speed_up = LineChart::fitted(
        "MPI ranks (one thread each)",
        "speed-up T(1) / T(P)",
        (false, false),
        vec![
            Curve::new(
                "ideal",
                zip(&ranks, ranks.iter().copied()),
                PALETTE[1],
                Mark::Dashed,
            ),
            Curve::new(
                "sphdem",
                zip(&ranks, points.iter().map(|p| p.speed_up)),
                PALETTE[0],
                Mark::LineDots,
            ),
        ],
    );
    speed_up.legend = SeriesLabelPosition::UpperLeft;
    speed_up.x_ticks = points.len();
    let mut efficiency = LineChart::fitted(
        "MPI ranks (one thread each)",
        "parallel efficiency T(1) / (P T(P)) (%)",
        (false, false),
        vec![
            Curve::new(
                "ideal",
                zip(&ranks, ranks.iter().map(|_| 100.0)),
                PALETTE[1],
                Mark::Dashed,
            ),
            Curve::new(
                "sphdem",
                zip(&ranks, points.iter().map(|p| 100.0 * p.efficiency)),
                PALETTE[0],
                Mark::LineDots,
            ),
            // the efficiency axis always shows 0
            Curve::new("", vec![(ranks[0], 0.0)], PALETTE[0], Mark::Dots),
        ],
    );
    efficiency.legend = SeriesLabelPosition::LowerLeft;
    efficiency.x_ticks = points.len();
    pair(path, title, &speed_up, &efficiency)
}

/// The outcomes of a `stress` run, in the order of [`STRESS_OUTCOMES`].
pub const STRESS_OUTCOMES: [Category; 4] = [
    Category {
        name: "stable (error < 10 %)",
        colour: RGBColor(102, 189, 99),
    },
    Category {
        name: "bounded, inaccurate",
        colour: RGBColor(254, 224, 139),
    },
    Category {
        name: "unbounded (energy grew)",
        colour: RGBColor(244, 109, 67),
    },
    Category {
        name: "blow-up",
        colour: RGBColor(165, 0, 38),
    },
];

/// `stress taylor_green`: the stability map over CFL factors (x) and initial noise (y); each
/// cell `(cfl index, noise index, outcome index, text)`.
pub fn stress(
    path: &Path,
    title: &str,
    cfls: &[f64],
    noises: &[f64],
    cells: Vec<(usize, usize, usize, String)>,
) -> Result<(), DriverError> {
    let grid = Grid {
        x_label: "CFL factor (dt = CFL h / v_sig)".into(),
        x_values: cfls.iter().map(|c| c.to_string()).collect(),
        y_label: "initial position noise (fraction of the spacing)".into(),
        y_values: noises.iter().map(|n| n.to_string()).collect(),
        categories: STRESS_OUTCOMES.into(),
        cells,
    };
    figure(path, ONE, title, |area| grid.draw(area))
}

/// `validate poiseuille`: the velocity profile u(y) of the particles at several times
/// (`profiles`: time and (y, u) of each particle) against the series solution `exact(y, t)`.
pub fn poiseuille(
    path: &Path,
    title: &str,
    profiles: &[(f64, Vec<(f64, f64)>)],
    exact: impl Fn(f64, f64) -> f64,
) -> Result<(), DriverError> {
    let mut curves = Vec::new();
    for (k, (t, points)) in profiles.iter().enumerate() {
        let colour = PALETTE[k % PALETTE.len()];
        let ys: Vec<f64> = (0..=100).map(|i| i as f64 / 100.0).collect();
        let series = zip(&ys, ys.iter().map(|y| exact(*y, *t)));
        curves.push(Curve::new(
            &format!("t = {t:.2}"),
            series,
            colour,
            Mark::Line,
        ));
        curves.push(Curve::new("", points.clone(), colour, Mark::Dots));
    }
    curves.push(Curve::new(
        "lines: series solution",
        Vec::new(),
        RGBColor(0, 0, 0),
        Mark::Line,
    ));
    curves.push(Curve::new(
        "dots: sphdem particles",
        Vec::new(),
        RGBColor(0, 0, 0),
        Mark::Dots,
    ));
    let mut chart = LineChart::fitted(
        "y (across the channel, walls at 0 and 1)",
        "velocity along the channel u",
        (false, false),
        curves,
    );
    // room above the profiles for the legend (the steady u_max is 1)
    chart.y = Axis::Linear(-0.02, 1.25);
    single(path, title, &chart)
}

/// A measured quantity against its reference over time, in milli-units on both axes
/// (`samples`: time, measured, reference; `axes`: the x and y labels; `names`: the reference's
/// and the measurement's legend): the settling grain of `validate sediment`, the porous block,
/// the flow through the fixed bed.
pub fn measured_against(
    path: &Path,
    title: &str,
    axes: [&str; 2],
    names: [&str; 2],
    samples: &[(f64, f64, f64)],
) -> Result<(), DriverError> {
    let milli = |v: f64| 1e3 * v;
    let measured = samples.iter().map(|s| (milli(s.0), milli(s.1))).collect();
    let reference = samples.iter().map(|s| (milli(s.0), milli(s.2))).collect();
    let curves = vec![
        Curve::new(names[0], reference, RGBColor(0, 0, 0), Mark::Dashed),
        Curve::new(names[1], measured, PALETTE[0], Mark::LineDots),
    ];
    let chart = LineChart::fitted(axes[0], axes[1], (false, false), curves);
    single(path, title, &chart)
}

/// Two errors (%) against a swept parameter, with the zero line (`rows`: x, first error,
/// second error; `axes`: the x and y labels; `names`: the two errors' legends): the sweeps of the
/// coupled projects. `line` (legend, a, b): the straight line a + b x fitted to the first error,
/// drawn dashed from x = 0 (the extrapolation).
pub fn errors_against(
    path: &Path,
    title: &str,
    axes: [&str; 2],
    names: [&str; 2],
    log_x: bool,
    rows: &[(f64, f64, f64)],
    line: Option<(&str, f64, f64)>,
) -> Result<(), DriverError> {
    let (lo, hi) = rows.iter().fold((f64::MAX, f64::MIN), |(lo, hi), r| {
        (lo.min(r.0), hi.max(r.0))
    });
    let lo = if line.is_some() { lo.min(0.0) } else { lo };
    let mut curves = vec![
        Curve::new(
            "",
            vec![(lo, 0.0), (hi, 0.0)],
            RGBColor(0, 0, 0),
            Mark::Dashed,
        ),
        Curve::new(
            names[0],
            rows.iter().map(|r| (r.0, r.1)).collect(),
            PALETTE[0],
            Mark::LineDots,
        ),
        Curve::new(
            names[1],
            rows.iter().map(|r| (r.0, r.2)).collect(),
            PALETTE[1],
            Mark::LineDots,
        ),
    ];
    if let Some((label, a, b)) = line {
        curves.push(Curve::new(
            label,
            vec![(0.0, a), (hi, a + b * hi)],
            PALETTE[0],
            Mark::Dashed,
        ));
    }
    let chart = LineChart::fitted(axes[0], axes[1], (log_x, false), curves);
    single(path, title, &chart)
}

/// One bounce of `validate dem_bounce`.
pub struct Bounce {
    /// Apex gap after the bounce: measured, reference (gravity in contact), rigid e^(2n) h0.
    pub apex: (f64, f64, f64),
    /// Restitution of the bounce: measured and reference.
    pub restitution: (f64, f64),
}

/// `validate dem_bounce`: apex heights per bounce (left, logarithmic) and each bounce's
/// restitution (right), against the reference with gravity in contact and the rigid body.
pub fn dem_bounce(path: &Path, title: &str, e: f64, bounces: &[Bounce]) -> Result<(), DriverError> {
    let n: Vec<f64> = (1..=bounces.len()).map(|n| n as f64).collect();
    let mut apex = LineChart::fitted(
        "bounce n",
        "apex gap above the floor (m)",
        (false, true),
        vec![
            Curve::new(
                "rigid body e²ⁿ h₀",
                zip(&n, bounces.iter().map(|b| b.apex.2)),
                PALETTE[1],
                Mark::Dashed,
            ),
            Curve::new(
                "reference (gravity during contact)",
                zip(&n, bounces.iter().map(|b| b.apex.1)),
                PALETTE[2],
                Mark::Line,
            ),
            Curve::new(
                "sphdem",
                zip(&n, bounces.iter().map(|b| b.apex.0)),
                PALETTE[0],
                Mark::Dots,
            ),
        ],
    );
    apex.x_ticks = bounces.len();
    let mut rest = LineChart::fitted(
        "bounce n",
        "restitution of the bounce √(hₙ / hₙ₋₁)",
        (false, false),
        vec![
            Curve::new(
                &format!("contact law's e = {e}"),
                zip(&n, bounces.iter().map(|_| e)),
                PALETTE[1],
                Mark::Dashed,
            ),
            Curve::new(
                "reference (gravity during contact)",
                zip(&n, bounces.iter().map(|b| b.restitution.1)),
                PALETTE[2],
                Mark::LineDots,
            ),
            Curve::new(
                "sphdem",
                zip(&n, bounces.iter().map(|b| b.restitution.0)),
                PALETTE[0],
                Mark::Dots,
            ),
        ],
    );
    rest.legend = SeriesLabelPosition::LowerLeft;
    rest.x_ticks = bounces.len();
    pair(path, title, &apex, &rest)
}

/// One oblique impact of `validate dem_impacts`.
pub struct Impact {
    /// Angle of incidence from the normal (°).
    pub theta: f64,
    /// Rebound angle from the normal (°): measured and rigid-body.
    pub rebound: (f64, f64),
    /// Rebound spin ω′R / v: measured and rigid-body.
    pub spin: (f64, f64),
}

/// `validate dem_impacts`: rebound angle (left) and rebound spin (right) against the angle of
/// incidence, with the rigid-body Coulomb solution.
pub fn dem_impacts(path: &Path, title: &str, sweep: &[Impact]) -> Result<(), DriverError> {
    let theta: Vec<f64> = sweep.iter().map(|s| s.theta).collect();
    let chart = |y: &str, f: &dyn Fn(&Impact) -> (f64, f64)| {
        let mut c = LineChart::fitted(
            "angle of incidence from the normal (°)",
            y,
            (false, false),
            vec![
                Curve::new(
                    "rigid body, Coulomb friction",
                    zip(&theta, sweep.iter().map(|s| f(s).1)),
                    PALETTE[1],
                    Mark::Line,
                ),
                Curve::new(
                    "sphdem",
                    zip(&theta, sweep.iter().map(|s| f(s).0)),
                    PALETTE[0],
                    Mark::Dots,
                ),
            ],
        );
        c.legend = SeriesLabelPosition::UpperLeft;
        c
    };
    pair(
        path,
        title,
        &chart("rebound angle from the normal (°)", &|s| s.rebound),
        &chart("rebound spin ω′R / v", &|s| s.spin),
    )
}

/// Simulated curves (lines) against measured or tabulated data (dots), on linear axes.
pub fn simulated_against_data(
    path: &Path,
    title: &str,
    axes: [&str; 2],
    simulated: &[(String, Vec<(f64, f64)>)],
    data: &[(String, Vec<(f64, f64)>)],
) -> Result<(), DriverError> {
    let mut curves = Vec::new();
    for (k, (label, points)) in simulated.iter().enumerate() {
        curves.push(Curve::new(
            label,
            points.clone(),
            PALETTE[k % PALETTE.len()],
            Mark::Line,
        ));
    }
    let shades = [
        RGBColor(0, 0, 0),
        RGBColor(120, 120, 120),
        RGBColor(200, 120, 0),
    ];
    for (k, (label, points)) in data.iter().enumerate() {
        curves.push(Curve::new(
            label,
            points.clone(),
            shades[k % shades.len()],
            Mark::Dots,
        ));
    }
    let chart = LineChart::fitted(axes[0], axes[1], (false, false), curves);
    single(path, title, &chart)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::tests::{decode, scratch};

    /// Draw with `draw` into a fresh file and return its decoded size and colour count.
    fn drawn(name: &str, draw: impl FnOnce(&Path) -> Result<(), DriverError>) -> (u32, u32, usize) {
        let dir = scratch(name);
        let path = dir.join(format!("{name}.png"));
        draw(&path).unwrap();
        let decoded = decode(&path);
        std::fs::remove_dir_all(dir).unwrap();
        decoded
    }

    #[test]
    fn taylor_green_decay_is_two_panels() {
        let t: Vec<f64> = (0..=20).map(|i| 0.1 * i as f64).collect();
        let exact: Vec<f64> = t
            .iter()
            .map(|t| (-0.08 * std::f64::consts::PI.powi(2) * t).exp())
            .collect();
        let v: Vec<f64> = exact.iter().map(|e| 1.01 * e).collect();
        let ke: Vec<f64> = exact.iter().map(|e| 0.25 * e * e).collect();
        let (w, h, colours) = drawn("decay", |p| {
            taylor_green_decay(p, "Taylor–Green", &t, &v, &ke, &exact, 0.02)
        });
        assert_eq!((w, h), TWO);
        assert!(colours > 20, "{colours}");
    }

    #[test]
    fn particles_have_a_colour_bar() {
        let n = 20;
        let points: Vec<(f64, f64)> = (0..n * n)
            .map(|k| {
                (
                    (k % n) as f64 / n as f64 + 0.025,
                    (k / n) as f64 / n as f64 + 0.025,
                )
            })
            .collect();
        let values = points.iter().map(|(x, y)| x * y).collect();
        let field = Field {
            points,
            values,
            quantity: "|v|".into(),
            spacing: 0.05,
            bounds: ((0.0, 0.0), (1.0, 1.0)),
            x_label: "x".into(),
            y_label: "y".into(),
        };
        let (w, h, colours) = drawn("particles", |p| particles(p, "particles", &field));
        assert_eq!((w, h), (1000, 860));
        // the colour bar alone has 256 shades
        assert!(colours > 256, "{colours}");
    }

    #[test]
    fn bench_scale_and_stress_pictures() {
        let points = [(25, 0.4, 0.033), (50, 2.2, 0.021), (100, 15.0, 0.0066)]
            .map(|(nx, seconds, error)| BenchPoint { nx, seconds, error });
        assert_eq!(drawn("bench", |p| bench(p, "bench", &points)).0, ONE.0);
        let points = [(1, 1.0, 1.0), (2, 2.07, 1.04), (4, 1.76, 0.44)].map(
            |(ranks, speed_up, efficiency)| ScalePoint {
                ranks,
                speed_up,
                efficiency,
            },
        );
        assert_eq!(drawn("scale", |p| scale(p, "scale", &points)).0, TWO.0);
        let cells = (0..6)
            .map(|k| (k % 3, k / 3, k % 4, format!("{k} %")))
            .collect();
        let (w, h, colours) = drawn("stress", |p| {
            stress(p, "stress", &[0.3, 0.6, 0.9], &[0.0, 0.1], cells)
        });
        assert_eq!((w, h), ONE);
        assert!(colours > 10, "{colours}");
    }

    #[test]
    fn validation_pictures() {
        let profile = vec![(0.5, (0..10).map(|j| (0.05 + 0.1 * j as f64, 0.4)).collect())];
        let (w, h, _) = drawn("poiseuille", |p| {
            poiseuille(p, "Poiseuille", &profile, |y, _| 4.0 * y * (1.0 - y))
        });
        assert_eq!((w, h), ONE);
        let bounces: Vec<Bounce> = (1..=3)
            .map(|n| Bounce {
                apex: (
                    0.01 / 4f64.powi(n),
                    0.0101 / 4f64.powi(n),
                    0.01 / 4f64.powi(n),
                ),
                restitution: (0.4995, 0.5),
            })
            .collect();
        assert_eq!(
            drawn("bounce", |p| dem_bounce(p, "bounce", 0.5, &bounces)).1,
            TWO.1
        );
        let sweep: Vec<Impact> = (0..8)
            .map(|k| {
                let x = k as f64;
                Impact {
                    theta: 10.0 * x,
                    rebound: (9.0 * x, 9.0 * x),
                    spin: (0.1 * x, 0.1 * x),
                }
            })
            .collect();
        assert_eq!(
            drawn("impacts", |p| dem_impacts(p, "impacts", &sweep)).0,
            TWO.0
        );
    }
}
