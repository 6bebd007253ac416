//! The REBA map: the peak REBA score (Hignett & McAtamney 2000, [`crate::reba`]) of each
//! morphology's best behaviour on the height × BMI grid of the suitability map (same
//! image size and cell layout), coloured by the REBA action levels (1 negligible, 2–3
//! low, 4–7 medium, 8–10 high, 11–15 very high) and labelled with the score. Cells
//! without a value (no elite yet, or no posture sampled) are grey as not evaluated;
//! elites that do not do the job (M_p−) carry a small black dot.
//!
//! The drawing takes the grid and the per-cell values ([`RebaPanel`]), not a whole
//! campaign, so that one figure can hold several panels side by side
//! ([`reba_map_panels`]).

use std::path::Path;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::color;
use super::draw::{
    Area, RgbImage, fill_rect, font, line, outline_rect, render_rgb, save_png, text,
};
use super::error::{OutputError, plot_err};
use super::layout::MapLayout;
use super::map::{MAP_MARGINS, MAP_SIZE, draw_grid_axes};
use super::stats::{check_grid, fmt_num};
use crate::results::{CampaignResults, Status};

/// Size of one REBA map panel (px): that of the suitability map.
pub const REBA_MAP_SIZE: (u32, u32) = MAP_SIZE;

/// The REBA action levels (Hignett & McAtamney 2000).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RebaLevel {
    /// Score 1: negligible risk, no action necessary.
    Negligible,
    /// Scores 2–3: low risk, action may be necessary.
    Low,
    /// Scores 4–7: medium risk, action necessary.
    Medium,
    /// Scores 8–10: high risk, action necessary soon.
    High,
    /// Scores 11–15: very high risk, action necessary now.
    VeryHigh,
}

impl RebaLevel {
    /// Every level, from the lowest.
    pub const ALL: [RebaLevel; 5] = [
        RebaLevel::Negligible,
        RebaLevel::Low,
        RebaLevel::Medium,
        RebaLevel::High,
        RebaLevel::VeryHigh,
    ];

    /// Its name (`negligible`, `low`, `medium`, `high`, `very high`).
    pub fn name(self) -> &'static str {
        match self {
            RebaLevel::Negligible => "negligible",
            RebaLevel::Low => "low",
            RebaLevel::Medium => "medium",
            RebaLevel::High => "high",
            RebaLevel::VeryHigh => "very high",
        }
    }

    /// The REBA scores of the level, `(lowest, highest)`.
    pub fn scores(self) -> (u8, u8) {
        match self {
            RebaLevel::Negligible => (1, 1),
            RebaLevel::Low => (2, 3),
            RebaLevel::Medium => (4, 7),
            RebaLevel::High => (8, 10),
            RebaLevel::VeryHigh => (11, 15),
        }
    }

    /// Its colour on the map (green → red).
    pub(crate) fn colour(self) -> RGBColor {
        match self {
            RebaLevel::Negligible => RGBColor(26, 150, 65),
            RebaLevel::Low => RGBColor(166, 217, 106),
            RebaLevel::Medium => RGBColor(254, 224, 110),
            RebaLevel::High => RGBColor(253, 141, 60),
            RebaLevel::VeryHigh => RGBColor(215, 25, 28),
        }
    }

    /// The colour of a label drawn on its colour.
    fn label_colour(self) -> RGBColor {
        match self {
            RebaLevel::Negligible | RebaLevel::VeryHigh => WHITE,
            _ => BLACK,
        }
    }
}

/// The action level of REBA score `score` (a fractional score gets the level of the next
/// integer up); `None` when it is not a number.
pub fn reba_level(score: f64) -> Option<RebaLevel> {
    if score.is_nan() {
        return None;
    }
    RebaLevel::ALL
        .into_iter()
        .find(|l| score <= f64::from(l.scores().1))
        .or(Some(RebaLevel::VeryHigh))
}

/// One REBA map panel: a grid and its per-cell values.
#[derive(Debug, Clone, Copy)]
pub struct RebaPanel<'a> {
    /// Title line.
    pub title: &'a str,
    /// Grid statures [m] (rows, bottom to top).
    pub heights: &'a [f64],
    /// Grid BMIs [kg/m²] (columns, left to right).
    pub bmis: &'a [f64],
    /// Per cell (heights outer, BMIs inner): the REBA score shown; NaN: no value (drawn
    /// as not evaluated).
    pub values: &'a [f64],
    /// Per cell: whether to mark it with a dot (an elite that does not do the job); empty:
    /// no marks.
    pub marked: &'a [bool],
}

impl RebaPanel<'_> {
    fn check(&self) -> Result<(), OutputError> {
        let n = self.heights.len() * self.bmis.len();
        if n == 0 || self.values.len() != n || !(self.marked.is_empty() || self.marked.len() == n) {
            return Err(OutputError::Invalid(format!(
                "REBA map: {} values and {} marks for a {} × {} grid",
                self.values.len(),
                self.marked.len(),
                self.heights.len(),
                self.bmis.len()
            )));
        }
        Ok(())
    }
}

/// The layout of an `nrows × ncols` grid in a [`REBA_MAP_SIZE`] panel: the same as the
/// suitability map's ([`super::map_layout`]).
pub fn reba_map_layout(nrows: usize, ncols: usize) -> MapLayout {
    MapLayout::new(nrows, ncols, REBA_MAP_SIZE, MAP_MARGINS)
}

/// The title of the REBA map of `results`.
fn title_of(results: &CampaignResults) -> String {
    format!(
        "REBA peak of the best behaviours — {} · {}",
        results.scenario, results.algorithm
    )
}

/// The peak REBA of each morphology's elite (NaN without an elite) and the M_p− marks.
fn cells_of(results: &CampaignResults) -> (Vec<f64>, Vec<bool>) {
    results
        .morphologies
        .iter()
        .map(|m| match m.status {
            Status::NotEvaluated => (f64::NAN, false),
            s => (
                crate::results::nan(m.record.reba_peak),
                s != Status::Suitable,
            ),
        })
        .unzip()
}

/// Writes the REBA map of `results` (one panel, [`REBA_MAP_SIZE`]) as a PNG.
pub fn reba_map(results: &CampaignResults, png_path: &Path) -> Result<(), OutputError> {
    check_grid(results)?;
    let cells = sex_panels(results);
    reba_map_panels(&panel_refs(&cells), png_path)
}

/// The REBA map of `results` drawn in memory: the same pixels as the PNG of [`reba_map`].
pub fn render_reba_map(results: &CampaignResults) -> Result<RgbImage, OutputError> {
    check_grid(results)?;
    let cells = sex_panels(results);
    let panels = panel_refs(&cells);
    for p in &panels {
        p.check()?;
    }
    let size = (REBA_MAP_SIZE.0 * panels.len() as u32, REBA_MAP_SIZE.1);
    render_rgb(size, |root| {
        for (area, panel) in root.split_evenly((1, panels.len())).iter().zip(&panels) {
            draw_reba_panel(area, panel)?;
        }
        Ok(())
    })
}

/// One panel per sex of `results`: (title, heights, BMIs, values, marks).
type PanelCells = (String, Vec<f64>, Vec<f64>, Vec<f64>, Vec<bool>);

fn sex_panels(results: &CampaignResults) -> Vec<PanelCells> {
    results
        .panels()
        .into_iter()
        .map(|(sex, r)| {
            let (values, marked) = cells_of(&r);
            let mut title = title_of(&r);
            if let Some(sex) = sex {
                title.push_str(&format!(" · {}", crate::results::sex_plural(sex)));
            }
            (title, r.heights, r.bmis, values, marked)
        })
        .collect()
}

fn panel_refs(cells: &[PanelCells]) -> Vec<RebaPanel<'_>> {
    cells
        .iter()
        .map(|(title, heights, bmis, values, marked)| RebaPanel {
            title,
            heights,
            bmis,
            values,
            marked,
        })
        .collect()
}

/// Writes `panels` side by side (each [`REBA_MAP_SIZE`]) as one PNG.
pub fn reba_map_panels(panels: &[RebaPanel<'_>], png_path: &Path) -> Result<(), OutputError> {
    if panels.is_empty() {
        return Err(OutputError::Invalid("REBA map: no panel".into()));
    }
    for p in panels {
        p.check()?;
    }
    let size = (REBA_MAP_SIZE.0 * panels.len() as u32, REBA_MAP_SIZE.1);
    save_png(png_path, size, |root| {
        for (area, panel) in root.split_evenly((1, panels.len())).iter().zip(panels) {
            draw_reba_panel(area, panel)?;
        }
        Ok(())
    })
}

/// Draws one panel (title, level counts, cells with their scores, axes, legend) on
/// `area` of [`REBA_MAP_SIZE`].
pub(crate) fn draw_reba_panel<DB: DrawingBackend>(
    area: &Area<DB>,
    panel: &RebaPanel<'_>,
) -> Result<(), OutputError> {
    let layout = reba_map_layout(panel.heights.len(), panel.bmis.len());
    let cx = (REBA_MAP_SIZE.0 / 2) as i32;
    text(
        area,
        panel.title,
        (cx, 24),
        &font(24.0, BLACK, HPos::Center, VPos::Center),
    )?;
    let counts: Vec<String> = RebaLevel::ALL
        .iter()
        .map(|&l| {
            let n = panel
                .values
                .iter()
                .filter(|v| reba_level(**v) == Some(l))
                .count();
            format!("{} {n}", l.name())
        })
        .collect();
    text(
        area,
        &format!("morphologies per action level: {}", counts.join(" · ")),
        (cx, 54),
        &font(17.0, BLACK, HPos::Center, VPos::Center),
    )?;
    draw_cells(area, panel, &layout)?;
    draw_grid_axes(area, panel.heights, panel.bmis, &layout)?;
    draw_legend(area, layout.y0 as i32 + 10)
}

fn draw_cells<DB: DrawingBackend>(
    area: &Area<DB>,
    panel: &RebaPanel<'_>,
    layout: &MapLayout,
) -> Result<(), OutputError> {
    let size = (0.32 * layout.cell_width().min(layout.cell_height())).clamp(8.0, 20.0);
    let dot = (0.06 * layout.cell_width().min(layout.cell_height())).clamp(1.5, 4.0) as i32;
    for (i, &v) in panel.values.iter().enumerate() {
        let (row, col) = (i / layout.ncols, i % layout.ncols);
        let rect = layout.cell_rect(row, col);
        let level = reba_level(v);
        fill_rect(
            area,
            rect,
            level.map_or(color::NOT_EVALUATED, RebaLevel::colour),
        )?;
        if let Some(l) = level {
            let label = if v.fract() == 0.0 {
                format!("{v:.0}")
            } else {
                fmt_num(v)
            };
            let style = font(size, l.label_colour(), HPos::Center, VPos::Center);
            text(area, &label, layout.cell_center(row, col), &style)?;
        }
        if panel.marked.get(i).copied().unwrap_or(false) {
            let ((l, t), _) = rect;
            let c = (l + 3 * dot, t + 3 * dot);
            area.draw(&Circle::new(c, dot, BLACK.filled()))
                .map_err(plot_err)?;
        }
        let ((l, t), (r, b)) = rect;
        line(area, vec![(l, b), (l, t), (r, t)], color::CELL_BORDER, 1)?;
    }
    Ok(())
}

fn draw_legend<DB: DrawingBackend>(area: &Area<DB>, top: i32) -> Result<(), OutputError> {
    let x = 790;
    let label = font(13.0, BLACK, HPos::Left, VPos::Center);
    text(
        area,
        "REBA action level",
        (x, top),
        &font(15.0, BLACK, HPos::Left, VPos::Center),
    )?;
    let swatch = |y: i32| ((x, y - 9), (x + 22, y + 9));
    let mut y = top + 30;
    for l in RebaLevel::ALL {
        fill_rect(area, swatch(y), l.colour())?;
        outline_rect(area, swatch(y), RGBColor(90, 90, 90))?;
        let (lo, hi) = l.scores();
        let scores = if lo == hi {
            lo.to_string()
        } else {
            format!("{lo}–{hi}")
        };
        text(
            area,
            &format!("{scores}  {}", l.name()),
            (x + 30, y),
            &label,
        )?;
        y += 28;
    }
    fill_rect(area, swatch(y), color::NOT_EVALUATED)?;
    text(area, "not evaluated", (x + 30, y), &label)?;
    text(area, "(or no REBA score)", (x + 30, y + 17), &label)?;
    y += 17;
    y += 28;
    area.draw(&Circle::new((x + 11, y), 3, BLACK.filled()))
        .map_err(plot_err)?;
    text(area, "elite not suitable", (x + 30, y), &label)?;
    text(area, "(M_p−)", (x + 30, y + 17), &label)?;
    y += 50;
    let small = font(12.0, RGBColor(70, 70, 70), HPos::Left, VPos::Center);
    for (k, s) in [
        "cell label = the peak",
        "REBA score over the",
        "best behaviour",
        "(Hignett & McAtamney",
        "2000; tool mass as load)",
    ]
    .iter()
    .enumerate()
    {
        text(area, s, (x, y + 16 * k as i32), &small)?;
    }
    Ok(())
}
