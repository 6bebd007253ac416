//! The static map of `wsm reach` ([`crate::statics::StaticMap`]): `reach.csv` (one row
//! per morphology and hole, and one `all` row per morphology: the worst over its holes),
//! `reach.json` (the whole map, postures included) and `reach_map.png`/`.svg` (the grid
//! coloured by verdict, each cell marked with its factor and margin, or its peak torque).

use std::path::Path;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::archive::sex_name;
use super::atomic::write_atomic;
use super::draw::{Area, fill_rect, font, line, save_png, save_svg, text};
use super::error::OutputError;
use super::layout::MapLayout;
use super::map::{MAP_MARGINS, MAP_SIZE, draw_caption, draw_grid_axes};
use crate::scenario::Scenario;
use crate::statics::{CellStatics, Factor, StaticMap, StaticVerdict};

/// Columns of `reach.csv`.
pub const REACH_COLUMNS: [&str; 20] = [
    "height_m",
    "bmi",
    "sex",
    "hole",
    "verdict",
    "factor",
    "margin_mm",
    "proven_in_motion",
    "reach_gap_mm",
    "balance_gap_mm",
    "tip_error_mm",
    "axis_deg",
    "com_margin_mm",
    "torque_ratio",
    "torque_dof",
    "feet_dx",
    "feet_dy",
    "feet_x_root",
    "feet_y_root",
    "sentence",
];

/// Proven unable: dark red; reachable at rest: green; open: amber.
pub(crate) const PROVEN_UNABLE: RGBColor = RGBColor(150, 20, 30);
pub(crate) const REACHABLE_AT_REST: RGBColor = RGBColor(116, 196, 118);
pub(crate) const OPEN: RGBColor = RGBColor(250, 190, 80);

fn mm(v: Option<f64>) -> String {
    v.filter(|x| x.is_finite())
        .map_or(String::new(), |x| format!("{:.1}", x * 1e3))
}

fn num(v: Option<f64>, digits: usize) -> String {
    v.filter(|x| x.is_finite())
        .map_or(String::new(), |x| format!("{x:.digits$}"))
}

/// Writes `reach.csv` of `map` (computed on `scenario`).
pub fn write_reach_csv(
    map: &StaticMap,
    scenario: &Scenario,
    path: &Path,
) -> Result<(), OutputError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(REACH_COLUMNS)?;
    for c in &map.cells {
        let lead = |hole: &str| -> Vec<String> {
            vec![
                c.height_m.to_string(),
                c.bmi.to_string(),
                sex_name(c.sex).to_string(),
                hole.to_string(),
            ]
        };
        for h in c.holes(scenario) {
            let mut row = lead(&h.hole);
            let k = h.check.as_ref();
            row.extend([
                h.verdict.as_str().to_string(),
                h.factor.map_or("", Factor::as_str).to_string(),
                mm(h.margin),
                (h.verdict == StaticVerdict::ProvenUnable
                    && c.proven_in_motion
                    && h.factor == Some(Factor::Reach))
                .to_string(),
                mm(Some(h.reach_gap)),
                mm(Some(h.balance_gap)),
                mm(k.map(|k| k.tip_error)),
                num(k.map(|k| k.axis_deg), 2),
                mm(k.map(|k| k.com_margin)),
                num(k.and_then(|k| k.torque_ratio), 3),
                k.map_or(String::new(), |k| k.torque_dof.clone()),
            ]);
            row.extend((0..4).map(|i| num(k.map(|k| k.feet[i]), 4)));
            row.push(String::new());
            w.write_record(&row)?;
        }
        let mut row = lead("all");
        let p = c.posture.as_ref();
        let torque = p.and_then(|p| p.torque_ratio());
        row.extend([
            c.verdict.as_str().to_string(),
            c.factor.map_or("", Factor::as_str).to_string(),
            mm(c.margin),
            c.proven_in_motion.to_string(),
            mm(Some(c.bounds.iter().map(|b| b.gap).fold(0.0, f64::max))),
            mm(Some(
                c.balance
                    .iter()
                    .map(|b| b.gap)
                    .fold(f64::NEG_INFINITY, f64::max),
            )),
            mm(p.map(|p| p.checks.iter().map(|k| k.tip_error).fold(0.0, f64::max))),
            num(
                p.map(|p| p.checks.iter().map(|k| k.axis_deg).fold(0.0, f64::max)),
                2,
            ),
            mm(p.map(|p| p.com_margin())),
            num(torque.map(|t| t.0), 3),
            torque.map_or(String::new(), |t| t.1.to_string()),
        ]);
        row.extend((0..4).map(|i| num(p.map(|p| p.feet[i]), 4)));
        row.push(c.sentence());
        w.write_record(&row)?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| OutputError::Invalid(e.to_string()))?;
    write_atomic(path, &bytes)
}

/// Writes `reach.json`: the whole [`StaticMap`].
pub fn write_reach_json(map: &StaticMap, path: &Path) -> Result<(), OutputError> {
    write_atomic(path, serde_json::to_string_pretty(map)?.as_bytes())
}

/// Reads a `reach.json`.
pub fn read_reach_json(path: &Path) -> Result<StaticMap, OutputError> {
    let text = std::fs::read_to_string(path).map_err(|e| OutputError::io(path, e))?;
    Ok(serde_json::from_str(&text)?)
}

/// Writes the static map figure: one [`MAP_SIZE`] panel per sex, side by side.
pub fn reach_map(map: &StaticMap, png: &Path, svg: &Path) -> Result<(), OutputError> {
    let size = (MAP_SIZE.0 * map.grids.len().max(1) as u32, MAP_SIZE.1);
    save_png(png, size, |root| draw_reach_panels(root, map))?;
    save_svg(svg, size, |root| draw_reach_panels(root, map))
}

fn draw_reach_panels<DB: DrawingBackend>(
    root: &Area<DB>,
    map: &StaticMap,
) -> Result<(), OutputError> {
    let areas = root.split_evenly((1, map.grids.len().max(1)));
    let mut start = 0;
    for ((sex, heights, bmis), area) in map.grids.iter().zip(&areas) {
        let n = heights.len() * bmis.len();
        let cells = map.cells.get(start..start + n).ok_or_else(|| {
            OutputError::Invalid(format!("{} cells for a {n}-cell grid", map.cells.len()))
        })?;
        start += n;
        let title = format!("Static map — {} · {}", map.scenario, sex_name(*sex));
        draw_reach_panel(area, &title, heights, bmis, cells)?;
    }
    Ok(())
}

/// The short mark of a cell: the factor and margin (proven), the peak torque ratio (at
/// rest), the first failed check (open).
fn cell_mark(c: &CellStatics) -> (String, String) {
    match c.verdict {
        StaticVerdict::ProvenUnable => (
            c.factor.map_or("proven", Factor::as_str).to_string(),
            format!("+{:.0} mm", c.margin.unwrap_or(0.0) * 1e3),
        ),
        StaticVerdict::ReachableAtRest => {
            let p = c.posture.as_ref();
            let t = p.and_then(|p| p.torque_ratio()).map_or(0.0, |t| t.0);
            let com = p.map_or(0.0, |p| p.com_margin());
            (
                format!("τ {:.0} %", 100.0 * t),
                format!("CoM {:.0}", com * 1e3),
            )
        }
        StaticVerdict::Open => (
            "open".to_string(),
            c.factor.map_or("", Factor::as_str).to_string(),
        ),
    }
}

fn draw_reach_panel<DB: DrawingBackend>(
    area: &Area<DB>,
    title: &str,
    heights: &[f64],
    bmis: &[f64],
    cells: &[CellStatics],
) -> Result<(), OutputError> {
    let layout = MapLayout::new(heights.len(), bmis.len(), MAP_SIZE, MAP_MARGINS);
    let counts = |v: StaticVerdict| cells.iter().filter(|c| c.verdict == v).count();
    let sub = format!(
        "{} proven unable · {} reachable at rest · {} open",
        counts(StaticVerdict::ProvenUnable),
        counts(StaticVerdict::ReachableAtRest),
        counts(StaticVerdict::Open)
    );
    draw_caption(area, title, &sub)?;
    let small = layout.cell_height() < 40.0 || layout.cell_width() < 60.0;
    let size = if small { 10.0 } else { 12.0 };
    for (i, c) in cells.iter().enumerate() {
        let (row, col) = (i / bmis.len(), i % bmis.len());
        let rect = layout.cell_rect(row, col);
        let (colour, ink) = match c.verdict {
            StaticVerdict::ProvenUnable => (PROVEN_UNABLE, WHITE),
            StaticVerdict::ReachableAtRest => (REACHABLE_AT_REST, BLACK),
            StaticVerdict::Open => (OPEN, BLACK),
        };
        fill_rect(area, rect, colour)?;
        let ((l, t), (r, b)) = rect;
        line(
            area,
            vec![(l, b), (l, t), (r, t)],
            super::color::CELL_BORDER,
            1,
        )?;
        let (x, y) = layout.cell_center(row, col);
        let (a, bottom) = cell_mark(c);
        let style = font(size, ink, HPos::Center, VPos::Center);
        text(area, &a, (x, y - 7), &style)?;
        text(area, &bottom, (x, y + 7), &style)?;
    }
    draw_grid_axes(area, heights, bmis, &layout)?;
    let legend = font(13.0, BLACK, HPos::Left, VPos::Center);
    let x = 790;
    let top = layout.y0 as i32 + 20;
    let items = [
        (PROVEN_UNABLE, "proven unable", "factor, margin"),
        (
            REACHABLE_AT_REST,
            "reachable at rest",
            "peak τ/τmax, CoM mm",
        ),
        (OPEN, "open", "first failed check"),
    ];
    for (k, (colour, name, what)) in items.iter().enumerate() {
        let y = top + 50 * k as i32;
        fill_rect(area, ((x, y - 9), (x + 22, y + 9)), *colour)?;
        text(area, name, (x + 30, y), &legend)?;
        text(
            area,
            what,
            (x + 30, y + 17),
            &font(11.0, BLACK, HPos::Left, VPos::Center),
        )?;
    }
    Ok(())
}

/// Writes `reach.csv`, `reach.json`, `reach_map.png` and `reach_map.svg` into `dir`;
/// returns their names.
pub fn write_reach_outputs(
    map: &StaticMap,
    scenario: &Scenario,
    dir: &Path,
) -> Result<Vec<String>, OutputError> {
    std::fs::create_dir_all(dir).map_err(|e| OutputError::io(dir, e))?;
    write_reach_csv(map, scenario, &dir.join("reach.csv"))?;
    write_reach_json(map, &dir.join("reach.json"))?;
    reach_map(map, &dir.join("reach_map.png"), &dir.join("reach_map.svg"))?;
    Ok(
        ["reach.csv", "reach.json", "reach_map.png", "reach_map.svg"]
            .map(String::from)
            .to_vec(),
    )
}
