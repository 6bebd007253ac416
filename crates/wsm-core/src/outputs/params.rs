//! Maps of the optimised parameters over the morphology grid, and their distributions
//! over M_p+. One panel per parameter, five panels per row (2 × 5 for the 10 parameters).

use std::path::Path;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::color::{self, Normaliser, viridis};
use super::draw::{Area, fill_rect, font, outline_rect, save_png, text};
use super::error::{OutputError, plot_err};
use super::font::FONT_FAMILY;
use super::layout::{MapLayout, Margins};
use super::stats::{check_grid, fmt_num};
use crate::results::{CampaignResults, Status};

const COLS: usize = 5;
const PANEL: (u32, u32) = (300, 330);
const TITLE_H: u32 = 50;
/// Histogram bins over a parameter's range.
const BINS: usize = 12;

fn figure_size(n: usize) -> (usize, (u32, u32)) {
    let rows = n.div_ceil(COLS).max(1);
    let cols = n.clamp(1, COLS);
    (
        rows,
        (PANEL.0 * cols as u32, TITLE_H + PANEL.1 * rows as u32),
    )
}

fn check_parameters(results: &CampaignResults) -> Result<usize, OutputError> {
    check_grid(results)?;
    let n = results.parameter_names.len();
    if n == 0 || results.parameter_ranges.len() != n {
        return Err(OutputError::Invalid(format!(
            "{n} parameter names, {} ranges",
            results.parameter_ranges.len()
        )));
    }
    if let Some(m) = results
        .morphologies
        .iter()
        .find(|m| m.parameters.len() != n)
    {
        return Err(OutputError::Invalid(format!(
            "a morphology has {} parameters, expected {n}",
            m.parameters.len()
        )));
    }
    Ok(n)
}

/// Splits the figure into its title and one area per parameter.
fn panels<DB: DrawingBackend>(
    root: &Area<DB>,
    title: &str,
    n: usize,
) -> Result<Vec<Area<DB>>, OutputError> {
    let (rows, _) = figure_size(n);
    let body = root.titled(title, (FONT_FAMILY, 22)).map_err(plot_err)?;
    Ok(body.split_evenly((rows, n.clamp(1, COLS))))
}

/// Writes one heat map per optimised parameter over the height × BMI grid, coloured on
/// its physical range (viridis, bar below each panel). M_p− cells carry a black dot;
/// not-evaluated cells are grey.
pub fn parameter_maps(results: &CampaignResults, png_path: &Path) -> Result<(), OutputError> {
    let n = check_parameters(results)?;
    let (_, size) = figure_size(n);
    // One figure per sex, stacked.
    let sexes = results.panels();
    save_png(png_path, (size.0, size.1 * sexes.len() as u32), |root| {
        for ((sex, r), figure) in sexes.iter().zip(root.split_evenly((sexes.len(), 1))) {
            let mut title = format!(
                "Optimised parameters — {} · {}",
                results.scenario, results.algorithm
            );
            if let Some(sex) = sex {
                title.push_str(&format!(" · {}", crate::results::sex_plural(*sex)));
            }
            for (k, area) in panels(&figure, &title, n)?.iter().enumerate() {
                parameter_panel(area, r, k)?;
            }
        }
        Ok(())
    })
}

/// The panel of parameter `k`: its name and range, the grid of cells coloured by the
/// elites' values (a dot on M_p− cells), the ticks and the range bar.
fn parameter_panel<DB: DrawingBackend>(
    area: &Area<DB>,
    results: &CampaignResults,
    k: usize,
) -> Result<(), OutputError> {
    let [lo, hi] = results.parameter_ranges[k];
    let range = Normaliser::new(lo, hi);
    let margins = Margins {
        left: 48,
        right: 14,
        top: 30,
        bottom: 62,
    };
    let layout = MapLayout::new(results.heights.len(), results.bmis.len(), PANEL, margins);
    let name = &results.parameter_names[k];
    let head = format!("{name}  [{}, {}]", fmt_num(lo), fmt_num(hi));
    let mid = ((layout.x0 + layout.x1) / 2.0) as i32;
    text(
        area,
        &head,
        (mid, 14),
        &font(15.0, BLACK, HPos::Center, VPos::Center),
    )?;
    for (i, m) in results.morphologies.iter().enumerate() {
        let (row, col) = (i / layout.ncols, i % layout.ncols);
        let colour = match m.status {
            Status::NotEvaluated => color::NOT_EVALUATED,
            _ => viridis(range.t(m.parameters[k])),
        };
        fill_rect(area, layout.cell_rect(row, col), colour)?;
        if matches!(m.status, Status::Inaccurate | Status::Terminated) {
            let c = layout.cell_center(row, col);
            area.draw(&Circle::new(c, 2, BLACK.filled()))
                .map_err(plot_err)?;
        }
    }
    let (x0, x1, y0, y1) = (
        layout.x0 as i32,
        layout.x1 as i32,
        layout.y0 as i32,
        layout.y1 as i32,
    );
    outline_rect(area, ((x0, y0), (x1, y1)), BLACK)?;
    panel_ticks(area, results, &layout)?;
    range_bar(area, (x0, x1), y1, (lo, hi))
}

/// The first and last height and BMI ticks of a parameter panel whose grid is laid out
/// as `layout`, and the names of the axes.
fn panel_ticks<DB: DrawingBackend>(
    area: &Area<DB>,
    results: &CampaignResults,
    layout: &MapLayout,
) -> Result<(), OutputError> {
    let (x0, y0, y1) = (layout.x0 as i32, layout.y0 as i32, layout.y1 as i32);
    let mid = ((layout.x0 + layout.x1) / 2.0) as i32;
    let small = |h, v| font(11.0, BLACK, h, v);
    let (nh, nb) = (results.heights.len(), results.bmis.len());
    for i in [0, nh - 1] {
        let (_, y) = layout.cell_center(i, 0);
        let s = format!("{:.2}", results.heights[i]);
        text(area, &s, (x0 - 4, y), &small(HPos::Right, VPos::Center))?;
    }
    for j in [0, nb - 1] {
        let (x, _) = layout.cell_center(0, j);
        text(
            area,
            &fmt_num(results.bmis[j]),
            (x, y1 + 3),
            &small(HPos::Center, VPos::Top),
        )?;
    }
    text(area, "BMI", (mid, y1 + 3), &small(HPos::Center, VPos::Top))?;
    text(
        area,
        "H [m]",
        (4, y0 - 10),
        &small(HPos::Left, VPos::Center),
    )
}

/// The horizontal viridis bar of a parameter's range, `lo` to `hi`, under a panel's grid
/// (from `x0` to `x1` px, 22 px below the grid's bottom `y1`), with its end values.
fn range_bar<DB: DrawingBackend>(
    area: &Area<DB>,
    (x0, x1): (i32, i32),
    y1: i32,
    (lo, hi): (f64, f64),
) -> Result<(), OutputError> {
    let small = |h, v| font(11.0, BLACK, h, v);
    let (by0, by1) = (y1 + 22, y1 + 32);
    let steps = 60;
    for s in 0..steps {
        let xa = x0 + (x1 - x0) * s / steps;
        let xb = x0 + (x1 - x0) * (s + 1) / steps;
        fill_rect(
            area,
            ((xa, by0), (xb, by1)),
            viridis((s as f64 + 0.5) / steps as f64),
        )?;
    }
    outline_rect(area, ((x0, by0), (x1, by1)), BLACK)?;
    text(
        area,
        &fmt_num(lo),
        (x0, by1 + 3),
        &small(HPos::Left, VPos::Top),
    )?;
    text(
        area,
        &fmt_num(hi),
        (x1, by1 + 3),
        &small(HPos::Right, VPos::Top),
    )
}

/// Writes one histogram per optimised parameter of its values over M_p+, on the
/// parameter's physical range.
pub fn parameter_distributions(
    results: &CampaignResults,
    png_path: &Path,
) -> Result<(), OutputError> {
    let n = check_parameters(results)?;
    let (_, size) = figure_size(n);
    let title = format!(
        "Parameter distributions over M_p+ — {} · {}",
        results.scenario, results.algorithm
    );
    save_png(png_path, size, |root| {
        for (k, area) in panels(root, &title, n)?.iter().enumerate() {
            histogram_panel(area, results, k)?;
        }
        Ok(())
    })
}

/// Bin counts of `values` over `[lo, hi]` (values outside clamped to the end bins).
pub(crate) fn histogram(values: &[f64], lo: f64, hi: f64, bins: usize) -> Vec<usize> {
    let mut counts = vec![0; bins];
    let range = Normaliser::new(lo, hi);
    for v in values.iter().filter(|v| v.is_finite()) {
        let b = (range.t(*v) * bins as f64)
            .floor()
            .clamp(0.0, (bins - 1) as f64);
        counts[b as usize] += 1;
    }
    counts
}

fn histogram_panel<DB: DrawingBackend>(
    area: &Area<DB>,
    results: &CampaignResults,
    k: usize,
) -> Result<(), OutputError> {
    let range = {
        let [lo, hi] = results.parameter_ranges[k];
        Normaliser::new(lo, hi)
    };
    let values: Vec<f64> = results
        .morphologies
        .iter()
        .filter(|m| m.status == Status::Suitable)
        .map(|m| m.parameters[k])
        .collect();
    let counts = histogram(&values, range.lo, range.hi, BINS);
    let top = counts.iter().copied().max().unwrap_or(0).max(1) as f64 * 1.1;
    let caption = format!("{} (n = {})", results.parameter_names[k], values.len());
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FONT_FAMILY, 15))
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(36)
        .build_cartesian_2d(range.lo..range.hi, 0.0..top)
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_labels(4)
        .y_labels(5)
        .x_label_formatter(&|v| fmt_num(*v))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .label_style((FONT_FAMILY, 11))
        .draw()
        .map_err(plot_err)?;
    let w = (range.hi - range.lo) / BINS as f64;
    let bars = counts
        .iter()
        .enumerate()
        .filter(|(_, c)| **c > 0)
        .map(|(b, c)| {
            let x = range.lo + b as f64 * w;
            Rectangle::new(
                [(x, 0.0), (x + w, *c as f64)],
                RGBColor(44, 140, 70).filled(),
            )
        });
    chart.draw_series(bars).map_err(plot_err)?;
    if values.is_empty() {
        let s = font(13.0, RGBColor(90, 90, 90), HPos::Center, VPos::Center);
        let (w, h) = area.dim_in_pixel();
        text(
            area,
            "no morphology in M_p+",
            (w as i32 / 2, h as i32 / 2),
            &s,
        )?;
    }
    Ok(())
}
