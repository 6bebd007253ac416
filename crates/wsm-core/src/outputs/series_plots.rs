//! Plots of one evaluation's time series (`wsm simulate --plots DIR`): back flexion, CoM
//! stability margin, normalised lumbar torques, per-joint normalised effort (heat map:
//! joints × time) and tracking error.

use std::path::{Path, PathBuf};

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::color::{Normaliser, viridis};
use super::draw::{Area, colour_bar, font, save_png, text};
use super::error::{OutputError, plot_err};
use super::font::FONT_FAMILY;
use crate::activity::series::TimeSeries;

const SIZE: (u32, u32) = (1000, 500);
const HEATMAP_SIZE: (u32, u32) = (1000, 650);
/// At most this many time columns in the effort heat map (max over each bin).
const MAX_COLUMNS: usize = 500;
/// One line chart: file name, title, y-axis description, named lines.
type LineChart<'a> = (&'a str, &'a str, &'a str, Vec<(&'a str, Vec<f64>)>);

const COLOURS: [RGBColor; 3] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
];

/// Writes `back_flexion.png`, `com_margin.png`, `lumbar_torques.png`, `joint_effort.png`
/// and `tracking_error.png` into `dir` (created if missing); returns their paths.
pub fn time_series_plots(series: &TimeSeries, dir: &Path) -> Result<Vec<PathBuf>, OutputError> {
    std::fs::create_dir_all(dir).map_err(|e| OutputError::io(dir, e))?;
    let t = &series.t;
    let lumbar = |k: usize| series.lumbar.iter().map(|l| l[k]).collect::<Vec<_>>();
    let charts: [LineChart; 4] = [
        (
            "back_flexion.png",
            "Back flexion (REBA trunk flexion)",
            "flexion [deg]",
            vec![("back flexion", series.back_flexion.clone())],
        ),
        (
            "com_margin.png",
            "CoM stability margin (to the support polygon's front edge)",
            "margin [m]",
            vec![("CoM margin", series.com_margin.clone())],
        ),
        (
            "lumbar_torques.png",
            "Normalised lumbar (L5/S1) torques",
            "τ / τ_max",
            vec![
                ("flexion", lumbar(0)),
                ("lateral bending", lumbar(1)),
                ("axial rotation", lumbar(2)),
            ],
        ),
        (
            "tracking_error.png",
            "Tracking error of the controlled frame",
            "distance [m]",
            vec![("tracking error", series.tracking_error.clone())],
        ),
    ];
    let mut written = Vec::new();
    for (file, title, y_desc, lines) in &charts {
        let path = dir.join(file);
        save_png(&path, SIZE, |root| {
            line_chart(root, title, y_desc, t, lines)
        })?;
        written.push(path);
    }
    let path = dir.join("joint_effort.png");
    save_png(&path, HEATMAP_SIZE, |root| effort_heatmap(root, series))?;
    written.push(path);
    Ok(written)
}

/// Time range of the samples (`[0, 1]` when empty).
fn time_range(t: &[f64]) -> (f64, f64) {
    match (t.first(), t.last()) {
        (Some(a), Some(b)) if b > a => (*a, *b),
        (Some(a), _) => (*a, *a + 1.0),
        _ => (0.0, 1.0),
    }
}

fn line_chart<DB: DrawingBackend>(
    root: &Area<DB>,
    title: &str,
    y_desc: &str,
    t: &[f64],
    lines: &[(&str, Vec<f64>)],
) -> Result<(), OutputError> {
    let (t0, t1) = time_range(t);
    let range = Normaliser::of(lines.iter().flat_map(|(_, v)| v.iter().copied()));
    let pad = 0.05 * (range.hi - range.lo);
    let mut chart = ChartBuilder::on(root)
        .caption(title, (FONT_FAMILY, 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(t0..t1, range.lo - pad..range.hi + pad)
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_desc("time [s]")
        .y_desc(y_desc)
        .label_style((FONT_FAMILY, 13))
        .axis_desc_style((FONT_FAMILY, 15))
        .draw()
        .map_err(plot_err)?;
    for (k, (name, values)) in lines.iter().enumerate() {
        let colour = COLOURS[k % COLOURS.len()];
        let pts = t
            .iter()
            .copied()
            .zip(values.iter().copied())
            .filter(|p| p.1.is_finite());
        chart
            .draw_series(LineSeries::new(pts, colour.stroke_width(2)))
            .map_err(plot_err)?
            .label(*name)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .label_font((FONT_FAMILY, 13))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(plot_err)
}

/// Per-joint effort resampled on at most [`MAX_COLUMNS`] time bins (max over each bin).
fn effort_columns(series: &TimeSeries) -> (Vec<f64>, Vec<Vec<f64>>) {
    let n = series.t.len().min(series.joint_effort.len());
    let cols = n.min(MAX_COLUMNS);
    let mut edges = Vec::with_capacity(cols + 1);
    let mut values = Vec::with_capacity(cols);
    for c in 0..cols {
        let (a, b) = (c * n / cols, ((c + 1) * n / cols).max(c * n / cols + 1));
        let n_joints = series.joint_effort[a].len();
        let column = (0..n_joints)
            .map(|j| {
                series.joint_effort[a..b]
                    .iter()
                    .filter_map(|row| row.get(j).copied())
                    .fold(f64::NAN, f64::max)
            })
            .collect();
        values.push(column);
        edges.push(series.t[a]);
    }
    let (_, t1) = time_range(&series.t[..n]);
    edges.push(t1);
    (edges, values)
}

fn effort_heatmap<DB: DrawingBackend>(
    root: &Area<DB>,
    series: &TimeSeries,
) -> Result<(), OutputError> {
    let (edges, columns) = effort_columns(series);
    let n_joints = columns
        .first()
        .map_or(series.joint_names.len(), Vec::len)
        .max(1);
    let (t0, t1) = (
        edges.first().copied().unwrap_or(0.0),
        edges.last().copied().unwrap_or(1.0),
    );
    let t1 = if t1 > t0 { t1 } else { t0 + 1.0 };
    let mut chart = ChartBuilder::on(root)
        .caption(
            "Normalised joint effort (max over DoFs of |τ| / τ_max)",
            (FONT_FAMILY, 20),
        )
        .margin(12)
        .margin_right(110)
        .x_label_area_size(40)
        .y_label_area_size(130)
        .build_cartesian_2d(t0..t1, 0.0..n_joints as f64)
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .y_labels(0)
        .x_desc("time [s]")
        .label_style((FONT_FAMILY, 13))
        .axis_desc_style((FONT_FAMILY, 15))
        .draw()
        .map_err(plot_err)?;
    let cells = columns.iter().enumerate().flat_map(|(c, column)| {
        let (xa, xb) = (edges[c], edges[c + 1]);
        column.iter().enumerate().map(move |(j, v)| {
            let y = (n_joints - 1 - j) as f64;
            Rectangle::new([(xa, y), (xb, y + 1.0)], viridis(*v).filled())
        })
    });
    chart.draw_series(cells).map_err(plot_err)?;
    let label = font(12.0, BLACK, HPos::Right, VPos::Center);
    for j in 0..n_joints {
        let name = series
            .joint_names
            .get(j)
            .map_or_else(|| format!("joint {j}"), Clone::clone);
        let (x, y) = chart.backend_coord(&(t0, (n_joints - 1 - j) as f64 + 0.5));
        text(root, &name, (x - 6, y), &label)?;
    }
    let (_, top) = chart.backend_coord(&(t0, n_joints as f64));
    let (_, bottom) = chart.backend_coord(&(t0, 0.0));
    let x = SIZE.0 as i32 - 90;
    colour_bar(
        root,
        ((x, top + 20), (x + 18, bottom)),
        viridis,
        Normaliser::new(0.0, 1.0),
        "effort",
        &[],
    )?;
    Ok(())
}
