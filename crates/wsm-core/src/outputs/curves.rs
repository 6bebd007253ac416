//! Fail-rate and mean-f_suit curves against evaluations, several runs per algorithm.
//!
//! Runs may sample evaluations at different points: every run is linearly interpolated
//! on a common grid of [`GRID_POINTS`] evaluation counts spanning all runs. A run
//! contributes from its first point on and holds its last value after its end. For each
//! algorithm the median over runs is drawn as a line and the min–max range as a band.

use std::path::Path;

use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

use super::draw::{Area, save_png};
use super::error::{OutputError, plot_err};
use super::font::FONT_FAMILY;
use super::stats::fmt_num;
use crate::results::CurvePoint;

/// Points of the common evaluation grid.
pub const GRID_POINTS: usize = 200;

const SIZE: (u32, u32) = (1000, 800);

/// Colours of the algorithms, in order (cycled).
const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

/// Median and min–max of one algorithm at the grid points where some run contributes.
struct Band {
    name: String,
    /// `(evaluations, median, min, max)`.
    points: Vec<(f64, f64, f64, f64)>,
}

/// Writes a PNG with the fail rate (top) and the mean f_suit (bottom, log scale when
/// positive) against evaluations: one colour per algorithm, median over its runs and
/// min–max band. `curves` holds `(algorithm, runs)`, a run being its progress curve.
pub fn fail_rate_plot(
    curves: &[(String, Vec<Vec<CurvePoint>>)],
    png_path: &Path,
) -> Result<(), OutputError> {
    let runs = curves
        .iter()
        .flat_map(|(_, r)| r.iter())
        .filter(|r| !r.is_empty());
    let (mut x_lo, mut x_hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for r in runs {
        for p in r {
            x_lo = x_lo.min(p.evaluations as f64);
            x_hi = x_hi.max(p.evaluations as f64);
        }
    }
    if x_lo > x_hi {
        return Err(OutputError::Invalid("no curve point to plot".into()));
    }
    if x_hi <= x_lo {
        x_hi = x_lo + 1.0;
    }
    let grid: Vec<f64> = (0..GRID_POINTS)
        .map(|k| x_lo + (x_hi - x_lo) * k as f64 / (GRID_POINTS - 1) as f64)
        .collect();
    let fail: Vec<Band> = bands(curves, &grid, |p| p.fail_rate);
    let suit: Vec<Band> = bands(curves, &grid, |p| p.mean_f_suit);
    let (s_lo, s_hi) = value_range(&suit);
    save_png(png_path, SIZE, |root| {
        let (top, bottom) = root.split_vertically(SIZE.1 / 2);
        let x = x_lo..x_hi;
        panel(&top, "Fail rate", "fail rate", x.clone(), 0.0..1.0, &fail)?;
        if s_lo > 0.0 {
            let y = (s_lo / 1.2..s_hi * 1.2).log_scale();
            panel(&bottom, "Mean f_suit", "mean f_suit (log)", x, y, &suit)
        } else {
            let pad = 0.05 * (s_hi - s_lo).max(1e-9);
            panel(
                &bottom,
                "Mean f_suit",
                "mean f_suit",
                x,
                s_lo - pad..s_hi + pad,
                &suit,
            )
        }
    })
}

/// The bands of every algorithm for the field `f`.
fn bands(
    curves: &[(String, Vec<Vec<CurvePoint>>)],
    grid: &[f64],
    f: fn(&CurvePoint) -> f64,
) -> Vec<Band> {
    curves
        .iter()
        .map(|(name, runs)| {
            let sorted: Vec<Vec<(f64, f64)>> = runs
                .iter()
                .map(|r| {
                    let mut pts: Vec<(f64, f64)> = r
                        .iter()
                        .map(|p| (p.evaluations as f64, f(p)))
                        .filter(|(_, y)| y.is_finite())
                        .collect();
                    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                    pts
                })
                .collect();
            let points = grid
                .iter()
                .filter_map(|&x| {
                    let mut ys: Vec<f64> = sorted.iter().filter_map(|r| interp(r, x)).collect();
                    if ys.is_empty() {
                        return None;
                    }
                    ys.sort_by(f64::total_cmp);
                    let n = ys.len();
                    let median = if n % 2 == 1 {
                        ys[n / 2]
                    } else {
                        0.5 * (ys[n / 2 - 1] + ys[n / 2])
                    };
                    Some((x, median, ys[0], ys[n - 1]))
                })
                .collect();
            Band {
                name: name.clone(),
                points,
            }
        })
        .collect()
}

/// A run's value at `x`: linear between its points, `None` before its first, held after
/// its last.
pub(crate) fn interp(run: &[(f64, f64)], x: f64) -> Option<f64> {
    let first = run.first()?;
    if x < first.0 {
        return None;
    }
    let i = run.partition_point(|p| p.0 <= x);
    if i == run.len() {
        return Some(run[i - 1].1);
    }
    let (a, b) = (run[i - 1], run[i]);
    Some(a.1 + (x - a.0) / (b.0 - a.0) * (b.1 - a.1))
}

fn value_range(bands: &[Band]) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (_, _, a, b) in bands.iter().flat_map(|b| b.points.iter()) {
        lo = lo.min(*a);
        hi = hi.max(*b);
    }
    if lo > hi {
        (0.0, 1.0)
    } else if hi <= lo {
        (lo, lo + lo.abs().max(1.0))
    } else {
        (lo, hi)
    }
}

/// One chart: bands, median lines and legend.
fn panel<DB, Y>(
    area: &Area<DB>,
    caption: &str,
    y_desc: &str,
    x: std::ops::Range<f64>,
    y: Y,
    bands: &[Band],
) -> Result<(), OutputError>
where
    DB: DrawingBackend,
    Y: AsRangedCoord<Value = f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FONT_FAMILY, 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x, y)
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_desc("evaluations")
        .y_desc(y_desc)
        .x_label_formatter(&|v| fmt_num(*v))
        .label_style((FONT_FAMILY, 13))
        .axis_desc_style((FONT_FAMILY, 15))
        .draw()
        .map_err(plot_err)?;
    for (k, band) in bands.iter().enumerate() {
        let colour = PALETTE[k % PALETTE.len()];
        if band.points.is_empty() {
            continue;
        }
        let mut outline: Vec<(f64, f64)> = band.points.iter().map(|p| (p.0, p.3)).collect();
        outline.extend(band.points.iter().rev().map(|p| (p.0, p.2)));
        chart
            .draw_series(std::iter::once(Polygon::new(
                outline,
                colour.mix(0.2).filled(),
            )))
            .map_err(plot_err)?;
        chart
            .draw_series(LineSeries::new(
                band.points.iter().map(|p| (p.0, p.1)),
                colour.stroke_width(2),
            ))
            .map_err(plot_err)?
            .label(format!("{} (median, min–max)", band.name))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .label_font((FONT_FAMILY, 14))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(plot_err)
}
