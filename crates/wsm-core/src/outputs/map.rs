//! The suitability map: the height × BMI grid coloured by status and cost.
//!
//! M_p− cells that completed the activity (inaccurate) are coloured by f_perf on a red
//! scale, terminated cells are dark red, hatched and marked with a light-red ×, M_p+ cells are
//! coloured by f_ergo on a green scale (light = low effort) and not-evaluated cells are
//! grey. Contour lines join the 20th, 40th, 60th and 80th percentiles of f_ergo over M_p+
//! (marching squares on the cell centres, see [`super::marching_squares`]); they are
//! labelled `p20`…`p80` on the map and marked on the f_ergo colour bar.

use std::path::Path;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::color::{self, Normaliser, green_scale, red_scale};
use super::contour::{marching_squares, percentile};
use super::draw::{
    Area, RgbImage, colour_bar, fill_rect, font, hatch_lines, line, render_rgb, save_png, save_svg,
    text,
};
use super::error::OutputError;
use super::layout::{MapLayout, Margins};
use super::stats::{check_grid, fmt_num, status_counts};
use crate::results::{CampaignResults, Status, sex_plural};

/// Size of the suitability map images (px).
pub const MAP_SIZE: (u32, u32) = (1000, 800);

/// Margins of the grid in a [`MAP_SIZE`] map (the REBA map uses the same).
pub(crate) const MAP_MARGINS: Margins = Margins {
    left: 100,
    right: 230,
    top: 85,
    bottom: 90,
};

/// Percentiles of f_ergo over M_p+ drawn as contour lines.
const CONTOUR_PERCENTILES: [f64; 4] = [20.0, 40.0, 60.0, 80.0];

/// The layout of `results`' grid in a [`MAP_SIZE`] map (cell (row = height index,
/// column = BMI index) → pixels).
pub fn map_layout(results: &CampaignResults) -> MapLayout {
    MapLayout::new(
        results.heights.len(),
        results.bmis.len(),
        MAP_SIZE,
        MAP_MARGINS,
    )
}

/// The size of the map image of `results`: one [`MAP_SIZE`] panel per grid (sex), side
/// by side.
pub fn map_size(results: &CampaignResults) -> (u32, u32) {
    let n = results.grid_list().len() as u32;
    (MAP_SIZE.0 * n, MAP_SIZE.1)
}

/// Writes the suitability map of `results` as a PNG and an SVG of [`map_size`]: one panel
/// per sex, sharing the colour scales.
pub fn suitability_map(
    results: &CampaignResults,
    png_path: &Path,
    svg_path: &Path,
) -> Result<(), OutputError> {
    check_grid(results)?;
    let size = map_size(results);
    save_png(png_path, size, |root| draw_panels(root, results))?;
    save_svg(svg_path, size, |root| draw_panels(root, results))
}

/// The suitability map drawn in memory: the same pixels as the PNG of [`suitability_map`].
pub fn render_suitability_map(results: &CampaignResults) -> Result<RgbImage, OutputError> {
    check_grid(results)?;
    render_rgb(map_size(results), |root| draw_panels(root, results))
}

/// Every panel of `results` side by side on `root`.
fn draw_panels<DB: DrawingBackend>(
    root: &Area<DB>,
    results: &CampaignResults,
) -> Result<(), OutputError> {
    let panels = results.panels();
    let runs: Vec<&CampaignResults> = panels.iter().map(|(_, p)| p).collect();
    let scales = map_scales(&runs);
    let areas = root.split_evenly((1, panels.len()));
    for ((sex, panel), area) in panels.iter().zip(&areas) {
        let layout = map_layout(panel);
        draw_suitability_map(area, panel, &layout, scales, *sex)?;
    }
    Ok(())
}

/// The title and subtitle of a map panel: scenario, algorithm, the panel's sex (with its
/// share of the workforce), how many cannot do the job, and the share of the workforce
/// (or of the panel's sex) that can.
pub fn map_caption(results: &CampaignResults, sex: Option<dhm::Sex>) -> (String, String) {
    let counts = status_counts(results);
    let share = results.workforce.as_ref().map(|w| &w.share);
    let mut title = format!(
        "Suitability map — {} · {}",
        results.scenario, results.algorithm
    );
    let mut sub = counts.fail_text();
    match (sex, share) {
        (Some(sex), Some(share)) => {
            if let Some((_, can, of_workforce)) = share.by_sex.iter().find(|s| s.0 == sex) {
                title.push_str(&format!(
                    " · {} ({:.0} % of the workforce)",
                    sex_plural(sex),
                    100.0 * of_workforce
                ));
                sub.push_str(&format!(
                    " · {:.1} % of {} can do it (workforce: {:.1} %)",
                    100.0 * can,
                    sex_plural(sex),
                    100.0 * share.overall
                ));
            }
        }
        (Some(sex), None) => title.push_str(&format!(" · {}", sex_plural(sex))),
        (None, Some(share)) => sub.push_str(&format!(
            " · {:.1} % of the workforce can do it",
            100.0 * share.overall
        )),
        (None, None) => {}
    }
    (title, sub)
}

/// The title and subtitle of a map figure of `MAP_SIZE`, centred at its top.
pub(crate) fn draw_caption<DB: DrawingBackend>(
    area: &Area<DB>,
    title: &str,
    sub: &str,
) -> Result<(), OutputError> {
    let cx = (MAP_SIZE.0 / 2) as i32;
    text(
        area,
        title,
        (cx, 24),
        &font(22.0, BLACK, HPos::Center, VPos::Center),
    )?;
    text(
        area,
        sub,
        (cx, 54),
        &font(16.0, BLACK, HPos::Center, VPos::Center),
    )
}

/// Draws the whole map (title, cells, axes, contours, colour bars, legend) on `area`,
/// with the colour ranges `(f_perf, f_ergo)` of [`map_scales`]; `sex` labels a panel of a
/// campaign of both sexes.
pub(crate) fn draw_suitability_map<DB: DrawingBackend>(
    area: &Area<DB>,
    results: &CampaignResults,
    layout: &MapLayout,
    (perf, ergo): (Normaliser, Normaliser),
    sex: Option<dhm::Sex>,
) -> Result<(), OutputError> {
    let (title, sub) = map_caption(results, sex);
    draw_caption(area, &title, &sub)?;

    draw_cells(area, results, layout, perf, ergo)?;
    draw_axes(area, results, layout)?;
    let levels = contour_levels(results);
    draw_contours(area, results, layout, &levels)?;

    let bar_top = layout.y0 as i32 + 10;
    let bar_bottom = layout.y1 as i32 - 130;
    let marks: Vec<(f64, String)> = levels
        .iter()
        .map(|(p, v)| (*v, format!("p{p:.0}")))
        .collect();
    colour_bar(
        area,
        ((800, bar_top), (818, bar_bottom)),
        red_scale,
        perf,
        "f_perf",
        &[],
    )?;
    colour_bar(
        area,
        ((915, bar_top), (933, bar_bottom)),
        green_scale,
        ergo,
        "f_ergo",
        &marks,
    )?;
    draw_legend(area, bar_bottom + 30)
}

/// Colour ranges over all of `runs` (shared by side-by-side maps): f_perf over the
/// inaccurate cells, f_ergo over M_p+.
pub(crate) fn map_scales(runs: &[&CampaignResults]) -> (Normaliser, Normaliser) {
    let of = |status: Status, f: fn(&crate::results::MorphologyResult) -> f64| {
        Normaliser::of(
            runs.iter()
                .flat_map(|r| r.morphologies.iter())
                .filter(|m| m.status == status)
                .map(f),
        )
    };
    (
        of(Status::Inaccurate, |m| crate::results::nan(m.record.f_perf)),
        of(Status::Suitable, |m| crate::results::nan(m.record.f_ergo)),
    )
}

fn draw_cells<DB: DrawingBackend>(
    area: &Area<DB>,
    results: &CampaignResults,
    layout: &MapLayout,
    perf: Normaliser,
    ergo: Normaliser,
) -> Result<(), OutputError> {
    let ncols = layout.ncols;
    for (i, m) in results.morphologies.iter().enumerate() {
        let (row, col) = (i / ncols, i % ncols);
        let rect = layout.cell_rect(row, col);
        let colour = match m.status {
            Status::Suitable => green_scale(ergo.t(crate::results::nan(m.record.f_ergo))),
            Status::Inaccurate => red_scale(perf.t(crate::results::nan(m.record.f_perf))),
            Status::Terminated => color::TERMINATED,
            Status::NotEvaluated => color::NOT_EVALUATED,
        };
        fill_rect(area, rect, colour)?;
        if m.status == Status::Terminated {
            for [a, b] in hatch_lines(rect, 9) {
                line(area, vec![a, b], color::TERMINATED_HATCH, 1)?;
            }
            let (x, y) = layout.cell_center(row, col);
            let s = (0.18 * layout.cell_width().min(layout.cell_height())).round() as i32;
            line(
                area,
                vec![(x - s, y - s), (x + s, y + s)],
                color::TERMINATED_MARK,
                2,
            )?;
            line(
                area,
                vec![(x - s, y + s), (x + s, y - s)],
                color::TERMINATED_MARK,
                2,
            )?;
        }
        // The label of a cell that is not suitable, in its top-left corner.
        if let Some(l) = m.label {
            let mark = font(12.0, BLACK, HPos::Left, VPos::Top);
            let ((l0, t0), _) = rect;
            text(area, label_mark(l), (l0 + 3, t0 + 2), &mark)?;
        }
        // Thin separators on the left and top edges of every cell.
        let ((l, t), (r, b)) = rect;
        line(area, vec![(l, b), (l, t), (r, t)], color::CELL_BORDER, 1)?;
    }
    Ok(())
}

pub(crate) fn draw_axes<DB: DrawingBackend>(
    area: &Area<DB>,
    results: &CampaignResults,
    layout: &MapLayout,
) -> Result<(), OutputError> {
    draw_grid_axes(area, &results.heights, &results.bmis, layout)
}

/// The BMI (below) and height (left) tick labels and axis titles of a grid of `heights`
/// (rows) × `bmis` (columns) drawn with `layout`.
pub(crate) fn draw_grid_axes<DB: DrawingBackend>(
    area: &Area<DB>,
    heights: &[f64],
    bmis: &[f64],
    layout: &MapLayout,
) -> Result<(), OutputError> {
    let every = |n: usize| n.div_ceil(15).max(1);
    let below = font(13.0, BLACK, HPos::Center, VPos::Top);
    for (j, b) in bmis.iter().enumerate().step_by(every(bmis.len())) {
        let (x, _) = layout.cell_center(0, j);
        text(area, &fmt_num(*b), (x, layout.y1 as i32 + 6), &below)?;
    }
    let left = font(13.0, BLACK, HPos::Right, VPos::Center);
    for (i, h) in heights.iter().enumerate().step_by(every(heights.len())) {
        let (_, y) = layout.cell_center(i, 0);
        text(area, &format!("{h:.2}"), (layout.x0 as i32 - 8, y), &left)?;
    }
    let mid_x = ((layout.x0 + layout.x1) / 2.0) as i32;
    let axis = font(16.0, BLACK, HPos::Center, VPos::Top);
    text(area, "BMI [kg/m²]", (mid_x, layout.y1 as i32 + 30), &axis)?;
    let mid_y = ((layout.y0 + layout.y1) / 2.0) as i32;
    let rotated = font(16.0, BLACK, HPos::Center, VPos::Center).transform(FontTransform::Rotate270);
    text(area, "height [m]", (28, mid_y), &rotated)
}

/// The distinct contour levels `(percentile, f_ergo)` over M_p+ (none with < 2 cells).
fn contour_levels(results: &CampaignResults) -> Vec<(f64, f64)> {
    let values: Vec<f64> = results
        .morphologies
        .iter()
        .filter(|m| {
            m.status == Status::Suitable && crate::results::nan(m.record.f_ergo).is_finite()
        })
        .map(|m| crate::results::nan(m.record.f_ergo))
        .collect();
    let mut levels: Vec<(f64, f64)> = Vec::new();
    if values.len() < 2 {
        return levels;
    }
    for p in CONTOUR_PERCENTILES {
        let Some(v) = percentile(&values, p) else {
            continue;
        };
        if levels.last().is_none_or(|(_, last)| v > *last) {
            levels.push((p, v));
        }
    }
    levels
}

/// The f_ergo field on the grid: NaN outside M_p+.
fn ergo_field(results: &CampaignResults) -> Vec<f64> {
    results
        .morphologies
        .iter()
        .map(|m| {
            if m.status == Status::Suitable {
                crate::results::nan(m.record.f_ergo)
            } else {
                f64::NAN
            }
        })
        .collect()
}

fn draw_contours<DB: DrawingBackend>(
    area: &Area<DB>,
    results: &CampaignResults,
    layout: &MapLayout,
    levels: &[(f64, f64)],
) -> Result<(), OutputError> {
    let field = ergo_field(results);
    let px = |(x, y): (f64, f64)| {
        let (u, v) = layout.to_pixel(x, y);
        (u.round() as i32, v.round() as i32)
    };
    let (bw, bh) = (30.0, 16.0);
    let label = font(12.0, color::CONTOUR, HPos::Center, VPos::Center);
    for (p, level) in levels {
        let segments = marching_squares(&field, layout.nrows, layout.ncols, *level);
        for [a, b] in &segments {
            line(area, vec![px(*a), px(*b)], color::CONTOUR, 2)?;
        }
        // Label on the segment whose midpoint keeps the label box farthest from any cell
        // centre, so the label never hides a cell's colour.
        let score = |[a, b]: &[(f64, f64); 2]| {
            let (mx, my) = ((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0);
            let dx = (mx - mx.round()).abs() * layout.cell_width() - bw / 2.0;
            let dy = (my - my.round()).abs() * layout.cell_height() - bh / 2.0;
            dx.max(dy)
        };
        if let Some([a, b]) = segments.iter().max_by(|s, t| score(s).total_cmp(&score(t))) {
            let (x, y) = px(((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0));
            let (hw, hh) = ((bw / 2.0) as i32, (bh / 2.0) as i32);
            fill_rect(area, ((x - hw, y - hh), (x + hw, y + hh)), WHITE)?;
            text(area, &format!("p{p:.0}"), (x, y), &label)?;
        }
    }
    Ok(())
}

fn draw_legend<DB: DrawingBackend>(area: &Area<DB>, top: i32) -> Result<(), OutputError> {
    let label = font(13.0, BLACK, HPos::Left, VPos::Center);
    let x = 790;
    let swatch = |y: i32| ((x, y - 9), (x + 22, y + 9));
    let y = top;
    fill_rect(area, swatch(y), color::TERMINATED)?;
    for [a, b] in hatch_lines(swatch(y), 9) {
        line(area, vec![a, b], color::TERMINATED_HATCH, 1)?;
    }
    line(
        area,
        vec![(x + 6, y - 5), (x + 16, y + 5)],
        color::TERMINATED_MARK,
        2,
    )?;
    line(
        area,
        vec![(x + 6, y + 5), (x + 16, y - 5)],
        color::TERMINATED_MARK,
        2,
    )?;
    text(area, "terminated", (x + 30, y), &label)?;
    let y = top + 30;
    fill_rect(area, swatch(y), color::NOT_EVALUATED)?;
    text(area, "not evaluated", (x + 30, y), &label)?;
    let y = top + 60;
    line(area, vec![(x, y), (x + 22, y)], color::CONTOUR, 2)?;
    text(area, "f_ergo percentiles", (x + 30, y), &label)?;
    text(area, "over M_p+", (x + 30, y + 17), &label)?;
    // The labels of the cells that are not suitable (crate::labels).
    let y = top + 100;
    for (k, (l, words)) in [
        (crate::labels::Label::ProvenUnable, "proven unable"),
        (crate::labels::Label::Open, "open"),
        (crate::labels::Label::UnableInMotion, "unable in motion"),
    ]
    .into_iter()
    .enumerate()
    {
        let y = y + 22 * k as i32;
        text(area, label_mark(l), (x + 6, y), &label)?;
        text(area, words, (x + 30, y), &label)?;
    }
    Ok(())
}

/// The mark of a label on the map: `P` proven unable, `O` open, `M` unable in motion.
fn label_mark(l: crate::labels::Label) -> &'static str {
    match l {
        crate::labels::Label::ProvenUnable => "P",
        crate::labels::Label::Open => "O",
        crate::labels::Label::UnableInMotion => "M",
    }
}
