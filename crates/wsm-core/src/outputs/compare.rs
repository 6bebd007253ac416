//! Comparison of two campaigns on the same grid (`wsm compare RUN_A RUN_B`): side-by-side
//! maps, a difference map and a text summary.

use std::fmt::Write as _;
use std::path::Path;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::atomic::write_atomic;
use super::color::{self, Normaliser, diverging};
use super::draw::{Area, colour_bar, fill_rect, font, save_png, text};
use super::error::OutputError;
use super::layout::MapLayout;
use super::map::{MAP_SIZE, draw_axes, draw_suitability_map, map_layout, map_scales};
use super::stats::{check_grid, mean_sd, status_counts};
use crate::results::{CampaignResults, MorphologyResult, Status};

const LOST: RGBColor = RGBColor(118, 42, 131);
const GAINED: RGBColor = RGBColor(0, 109, 110);
const BOTH_FAIL: RGBColor = RGBColor(228, 208, 208);

/// Compares `a` and `b` (same grids): writes `dir/compare_maps.png` (the two suitability
/// maps side by side, with shared colour ranges; one row per sex),
/// `dir/difference.png` (B − A: f_ergo difference where both are in M_p+, flips between
/// M_p+ and M_p− marked; one panel per sex) and `dir/summary.txt`, and returns the
/// summary ([`compare_summary`]).
pub fn compare(
    a: &CampaignResults,
    b: &CampaignResults,
    dir: &Path,
) -> Result<String, OutputError> {
    let summary = compare_summary(a, b)?;
    let (pa, pb) = (a.panels(), b.panels());
    let n = pa.len() as u32;
    save_png(
        &dir.join("compare_maps.png"),
        (2 * MAP_SIZE.0, n * MAP_SIZE.1),
        |root| {
            // Shared colour ranges: equal colours mean equal costs in both maps.
            let runs: Vec<&CampaignResults> = pa.iter().chain(&pb).map(|(_, r)| r).collect();
            let scales = map_scales(&runs);
            let areas = root.split_evenly((pa.len(), 2));
            for (k, ((sex, x), (_, y))) in pa.iter().zip(&pb).enumerate() {
                draw_suitability_map(&areas[2 * k], x, &map_layout(x), scales, *sex)?;
                draw_suitability_map(&areas[2 * k + 1], y, &map_layout(y), scales, *sex)?;
            }
            Ok(())
        },
    )?;
    save_png(
        &dir.join("difference.png"),
        (n * MAP_SIZE.0, MAP_SIZE.1),
        |root| {
            let areas = root.split_evenly((1, pa.len()));
            for (((sex, x), (_, y)), area) in pa.iter().zip(&pb).zip(&areas) {
                draw_difference(area, x, y, *sex)?;
            }
            Ok(())
        },
    )?;
    write_atomic(&dir.join("summary.txt"), summary.as_bytes())?;
    Ok(summary)
}

fn check_same_grid(a: &CampaignResults, b: &CampaignResults) -> Result<(), OutputError> {
    check_grid(a)?;
    check_grid(b)?;
    let sexes = |r: &CampaignResults| r.grid_list().iter().map(|g| g.sex).collect::<Vec<_>>();
    if sexes(a) != sexes(b) {
        return Err(OutputError::Invalid(
            "the two campaigns have different sexes".into(),
        ));
    }
    let same = |x: &[f64], y: &[f64]| {
        x.len() == y.len()
            && x.iter()
                .zip(y)
                .all(|(p, q)| (p - q).abs() <= 1e-9 * p.abs().max(1.0))
    };
    if !same(&a.heights, &b.heights) || !same(&a.bmis, &b.bmis) {
        return Err(OutputError::Invalid(
            "the two campaigns have different grids".into(),
        ));
    }
    Ok(())
}

fn in_plus(m: &MorphologyResult) -> bool {
    m.status == Status::Suitable
}

fn in_minus(m: &MorphologyResult) -> bool {
    matches!(m.status, Status::Inaccurate | Status::Terminated)
}

/// The text summary of [`compare`]: with a reference population, the share of the
/// workforce that can do the job on each and the difference in points (overall and per
/// sex); then per sex: fail counts of each run, mean ± sd (n − 1) of f_ergo over M_p+,
/// mean f_ergo over M_p+ per height and per BMI, and the morphologies that flip between
/// M_p+ and M_p− (not-evaluated morphologies never count as flips).
pub fn compare_summary(a: &CampaignResults, b: &CampaignResults) -> Result<String, OutputError> {
    check_same_grid(a, b)?;
    let mut s = String::new();
    if let (Some(x), Some(y)) = (&a.workforce, &b.workforce) {
        let (sa, sb) = (&x.share, &y.share);
        let points = 100.0 * (sb.overall - sa.overall);
        let _ = writeln!(
            s,
            "Workforce ({}): {:.1} % can do the job on A, {:.1} % on B: {}{:.1} points of the \
             workforce on B",
            x.title,
            100.0 * sa.overall,
            100.0 * sb.overall,
            if points >= 0.0 { "+" } else { "−" },
            points.abs()
        );
        for ((sex, ca, _), (_, cb, _)) in sa.by_sex.iter().zip(&sb.by_sex) {
            let _ = writeln!(
                s,
                "  {}: {:.1} % on A, {:.1} % on B ({:+.1} points)",
                crate::results::sex_plural(*sex),
                100.0 * ca,
                100.0 * cb,
                100.0 * (cb - ca)
            );
        }
        let _ = writeln!(s, "  resolution: {}", x.resolution);
    }
    let (pa, pb) = (a.panels(), b.panels());
    for ((sex, x), (_, y)) in pa.iter().zip(&pb) {
        if let Some(sex) = sex {
            let _ = writeln!(s, "— {} —", crate::results::sex_plural(*sex));
        }
        s.push_str(&panel_summary(x, y)?);
    }
    Ok(s)
}

fn panel_summary(a: &CampaignResults, b: &CampaignResults) -> Result<String, OutputError> {
    check_same_grid(a, b)?;
    let mut s = String::new();
    for (tag, r) in [("A", a), ("B", b)] {
        let c = status_counts(r);
        let _ = writeln!(
            s,
            "{tag}: {} · {}: {} / {} cannot do the job ({} inaccurate, {} terminated, {} not \
             evaluated)",
            r.scenario,
            r.algorithm,
            c.failing(),
            c.total(),
            c.inaccurate,
            c.terminated,
            c.not_evaluated
        );
    }
    let ergo = |r: &CampaignResults, keep: &dyn Fn(usize) -> bool| -> Vec<f64> {
        r.morphologies
            .iter()
            .enumerate()
            .filter(|(i, m)| {
                in_plus(m) && crate::results::nan(m.record.f_ergo).is_finite() && keep(*i)
            })
            .map(|(_, m)| crate::results::nan(m.record.f_ergo))
            .collect()
    };
    let stat = |v: &[f64]| match mean_sd(v) {
        Some((m, sd)) => format!("{m:.4} ± {sd:.4} (n = {})", v.len()),
        None => "— (n = 0)".to_string(),
    };
    let mean = |v: &[f64]| mean_sd(v).map_or("—".to_string(), |(m, _)| format!("{m:.4}"));
    let _ = writeln!(
        s,
        "f_ergo over M_p+ (mean ± sd): A {} | B {}",
        stat(&ergo(a, &|_| true)),
        stat(&ergo(b, &|_| true))
    );
    let nb = a.bmis.len();
    let _ = writeln!(s, "Mean f_ergo over M_p+ per height (A | B):");
    for (i, h) in a.heights.iter().enumerate() {
        let row = |k: usize| k / nb == i;
        let _ = writeln!(
            s,
            "  H = {h:.3} m: {} | {}",
            mean(&ergo(a, &row)),
            mean(&ergo(b, &row))
        );
    }
    let _ = writeln!(s, "Mean f_ergo over M_p+ per BMI (A | B):");
    for (j, bmi) in a.bmis.iter().enumerate() {
        let col = |k: usize| k % nb == j;
        let _ = writeln!(
            s,
            "  BMI = {bmi:.2} kg/m²: {} | {}",
            mean(&ergo(a, &col)),
            mean(&ergo(b, &col))
        );
    }
    flips_summary(&mut s, a, b);
    Ok(s)
}

/// The flips of [`compare_summary`]'s panel: how many morphologies move between M_p+ and
/// M_p− from `a` to `b` (each way), then one line per flip with its status in both.
fn flips_summary(s: &mut String, a: &CampaignResults, b: &CampaignResults) {
    let flips: Vec<(&MorphologyResult, &MorphologyResult)> = a
        .morphologies
        .iter()
        .zip(&b.morphologies)
        .filter(|(x, y)| (in_plus(x) && in_minus(y)) || (in_minus(x) && in_plus(y)))
        .collect();
    let lost = flips.iter().filter(|(x, _)| in_plus(x)).count();
    let _ = writeln!(
        s,
        "Morphologies flipping between M_p+ and M_p−: {} (M_p+ → M_p−: {lost}, M_p− → M_p+: {})",
        flips.len(),
        flips.len() - lost
    );
    for (x, y) in flips {
        let _ = writeln!(
            s,
            "  H = {:.3} m, BMI = {:.2} kg/m²: {} → {}",
            x.height_m,
            x.bmi,
            x.status.as_str(),
            y.status.as_str()
        );
    }
}

fn diverging01(t: f64) -> RGBColor {
    diverging(2.0 * t - 1.0)
}

fn draw_difference<DB: DrawingBackend>(
    area: &Area<DB>,
    a: &CampaignResults,
    b: &CampaignResults,
    sex: Option<dhm::Sex>,
) -> Result<(), OutputError> {
    let layout = map_layout(a);
    let pairs: Vec<(&MorphologyResult, &MorphologyResult)> =
        a.morphologies.iter().zip(&b.morphologies).collect();
    let max_diff = pairs
        .iter()
        .filter(|(x, y)| in_plus(x) && in_plus(y))
        .map(|(x, y)| {
            (crate::results::nan(y.record.f_ergo) - crate::results::nan(x.record.f_ergo)).abs()
        })
        .filter(|d| d.is_finite())
        .fold(0.0, f64::max);
    let m = if max_diff > 0.0 { max_diff } else { 1.0 };
    let (lost, gained) = difference_cells(area, &layout, &pairs, m)?;
    draw_axes(area, a, &layout)?;
    let cx = (MAP_SIZE.0 / 2) as i32;
    let mut title = format!(
        "Difference B − A: {} · {} vs {} · {}",
        b.scenario, b.algorithm, a.scenario, a.algorithm
    );
    if let Some(sex) = sex {
        title.push_str(&format!(" · {}", crate::results::sex_plural(sex)));
    }
    text(
        area,
        &title,
        (cx, 24),
        &font(22.0, BLACK, HPos::Center, VPos::Center),
    )?;
    let sub = format!(
        "{} flips: {lost} M_p+ → M_p−, {gained} M_p− → M_p+",
        lost + gained
    );
    text(
        area,
        &sub,
        (cx, 54),
        &font(17.0, BLACK, HPos::Center, VPos::Center),
    )?;
    difference_legend(area, &layout, m)
}

/// The cells of [`draw_difference`] (`pairs` of A's and B's results, laid out as `layout`):
/// Δ f_ergo = f_ergo(B) − f_ergo(A) over ±`m` (diverging) where both are in M_p+, a mark
/// where a morphology flips between M_p+ and M_p−. Returns how many flip each way (M_p+ →
/// M_p−, M_p− → M_p+).
fn difference_cells<DB: DrawingBackend>(
    area: &Area<DB>,
    layout: &MapLayout,
    pairs: &[(&MorphologyResult, &MorphologyResult)],
    m: f64,
) -> Result<(usize, usize), OutputError> {
    let (mut lost, mut gained) = (0, 0);
    let mark = font(22.0, WHITE, HPos::Center, VPos::Center);
    for (i, (x, y)) in pairs.iter().enumerate() {
        let (row, col) = (i / layout.ncols, i % layout.ncols);
        let rect = layout.cell_rect(row, col);
        let (colour, sign) = if x.status == Status::NotEvaluated || y.status == Status::NotEvaluated
        {
            (color::NOT_EVALUATED, None)
        } else if in_plus(x) && in_plus(y) {
            (
                diverging(
                    (crate::results::nan(y.record.f_ergo) - crate::results::nan(x.record.f_ergo))
                        / m,
                ),
                None,
            )
        } else if in_plus(x) {
            lost += 1;
            (LOST, Some("−"))
        } else if in_plus(y) {
            gained += 1;
            (GAINED, Some("+"))
        } else {
            (BOTH_FAIL, None)
        };
        fill_rect(area, rect, colour)?;
        let ((l, t), (r, bt)) = rect;
        super::draw::line(area, vec![(l, bt), (l, t), (r, t)], color::CELL_BORDER, 1)?;
        if let Some(sign) = sign {
            text(area, sign, layout.cell_center(row, col), &mark)?;
        }
    }
    Ok((lost, gained))
}

/// The legend of [`draw_difference`] right of the grid (`layout`): the Δ f_ergo colour
/// bar over −`m`..`m`, then a swatch per flip kind and for the not-evaluated cells.
fn difference_legend<DB: DrawingBackend>(
    area: &Area<DB>,
    layout: &MapLayout,
    m: f64,
) -> Result<(), OutputError> {
    let bar_bottom = layout.y1 as i32 - 150;
    colour_bar(
        area,
        ((830, layout.y0 as i32 + 10), (848, bar_bottom)),
        diverging01,
        Normaliser::new(-m, m),
        "Δ f_ergo",
        &[],
    )?;
    let label = font(13.0, BLACK, HPos::Left, VPos::Center);
    let entries = [
        (LOST, "M_p+ → M_p− (−)"),
        (GAINED, "M_p− → M_p+ (+)"),
        (BOTH_FAIL, "M_p− in both"),
        (color::NOT_EVALUATED, "not evaluated"),
    ];
    for (k, (c, name)) in entries.iter().enumerate() {
        let y = bar_bottom + 35 + 28 * k as i32;
        fill_rect(area, ((790, y - 9), (812, y + 9)), *c)?;
        text(area, name, (820, y), &label)?;
    }
    Ok(())
}
