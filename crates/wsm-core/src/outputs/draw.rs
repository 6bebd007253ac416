//! Drawing plumbing shared by the plots: backends (PNG file, SVG string, RGB buffer),
//! text, colour bars and hatching.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::atomic::{from_atomic, write_atomic};
use super::color::Normaliser;
use super::error::{OutputError, plot_err};
use super::font::{FONT_FAMILY, ensure_fonts};
use super::stats::fmt_num;

/// A drawing area in pixel coordinates.
pub(crate) type Area<DB> = DrawingArea<DB, Shift>;

/// An RGB image in memory (8 bits per channel, row-major), as drawn for a PNG.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RgbImage {
    /// Width (px).
    pub width: u32,
    /// Height (px).
    pub height: u32,
    /// `width × height × 3` bytes.
    pub data: Vec<u8>,
}

impl RgbImage {
    /// The colour at (`x`, `y`).
    ///
    /// # Panics
    /// Outside the image.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        assert!(
            x < self.width && y < self.height,
            "pixel ({x}, {y}) outside"
        );
        let i = 3 * (y as usize * self.width as usize + x as usize);
        [self.data[i], self.data[i + 1], self.data[i + 2]]
    }
}

/// Draws a PNG of `size` with `draw` and writes it atomically to `path`
/// ([`mtme::atomic::replace_with`]).
pub(crate) fn save_png<F>(path: &Path, size: (u32, u32), draw: F) -> Result<(), OutputError>
where
    F: for<'a> FnOnce(&Area<BitMapBackend<'a>>) -> Result<(), OutputError>,
{
    ensure_fonts()?;
    // The encoder picks the format by the extension: the temporary file ends in `.png`.
    mtme::atomic::replace_with(path, ".tmp.png", |tmp| {
        let root = BitMapBackend::new(tmp, size).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        draw(&root)?;
        root.present().map_err(plot_err)
    })
    .map_err(|e| from_atomic(path, e))
}

/// Draws into an in-memory RGB image of `size`.
pub(crate) fn render_rgb<F>(size: (u32, u32), draw: F) -> Result<RgbImage, OutputError>
where
    F: for<'a> FnOnce(&Area<BitMapBackend<'a>>) -> Result<(), OutputError>,
{
    ensure_fonts()?;
    let mut data = vec![255u8; size.0 as usize * size.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut data, size).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        draw(&root)?;
        root.present().map_err(plot_err)?;
    }
    Ok(RgbImage {
        width: size.0,
        height: size.1,
        data,
    })
}

/// Draws an SVG of `size` and writes it atomically to `path`.
pub(crate) fn save_svg<F>(path: &Path, size: (u32, u32), draw: F) -> Result<(), OutputError>
where
    F: for<'a> FnOnce(&Area<SVGBackend<'a>>) -> Result<(), OutputError>,
{
    ensure_fonts()?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        draw(&root)?;
        root.present().map_err(plot_err)?;
    }
    write_atomic(path, svg.as_bytes())
}

/// A text style of the embedded font.
pub(crate) fn font(size: f64, color: RGBColor, h: HPos, v: VPos) -> TextStyle<'static> {
    TextStyle {
        font: (FONT_FAMILY, size).into_font(),
        color: color.to_backend_color(),
        pos: Pos::new(h, v),
    }
}

/// Draws `s` at `pos` with `style`.
pub(crate) fn text<DB: DrawingBackend>(
    area: &Area<DB>,
    s: &str,
    pos: (i32, i32),
    style: &TextStyle<'_>,
) -> Result<(), OutputError> {
    area.draw(&Text::new(s.to_string(), pos, style.clone()))
        .map_err(plot_err)
}

/// Fills the rectangle `(left, top)`–`(right, bottom)`.
pub(crate) fn fill_rect<DB: DrawingBackend>(
    area: &Area<DB>,
    rect: ((i32, i32), (i32, i32)),
    color: RGBColor,
) -> Result<(), OutputError> {
    area.draw(&Rectangle::new([rect.0, rect.1], color.filled()))
        .map_err(plot_err)
}

/// Outlines the rectangle `(left, top)`–`(right, bottom)`.
pub(crate) fn outline_rect<DB: DrawingBackend>(
    area: &Area<DB>,
    rect: ((i32, i32), (i32, i32)),
    color: RGBColor,
) -> Result<(), OutputError> {
    area.draw(&Rectangle::new([rect.0, rect.1], color.stroke_width(1)))
        .map_err(plot_err)
}

/// Draws a polyline.
pub(crate) fn line<DB: DrawingBackend>(
    area: &Area<DB>,
    points: Vec<(i32, i32)>,
    color: RGBColor,
    width: u32,
) -> Result<(), OutputError> {
    area.draw(&PathElement::new(points, color.stroke_width(width)))
        .map_err(plot_err)
}

/// Segments of "/" hatching lines `x + y = c` every `spacing` px, clipped to `rect`.
pub(crate) fn hatch_lines(rect: ((i32, i32), (i32, i32)), spacing: i32) -> Vec<[(i32, i32); 2]> {
    let ((x0, y0), (x1, y1)) = rect;
    let mut out = Vec::new();
    let mut c = x0 + y0 + spacing;
    while c < x1 + y1 {
        let xa = x0.max(c - y1);
        let xb = x1.min(c - y0);
        if xa < xb {
            out.push([(xa, c - xa), (xb, c - xb)]);
        }
        c += spacing;
    }
    out
}

/// A vertical colour bar in `rect` (`scale(0)` at the bottom), titled above, with five
/// tick labels on the right and optional marked values (black ticks, labelled on the left).
pub(crate) fn colour_bar<DB: DrawingBackend>(
    area: &Area<DB>,
    rect: ((i32, i32), (i32, i32)),
    scale: fn(f64) -> RGBColor,
    range: Normaliser,
    title: &str,
    marks: &[(f64, String)],
) -> Result<(), OutputError> {
    let ((x0, y0), (x1, y1)) = rect;
    let steps = 100;
    let h = (y1 - y0) as f64;
    for k in 0..steps {
        let top = y1 as f64 - (k + 1) as f64 * h / steps as f64;
        let bottom = y1 as f64 - k as f64 * h / steps as f64;
        let c = scale((k as f64 + 0.5) / steps as f64);
        fill_rect(
            area,
            ((x0, top.floor() as i32), (x1, bottom.ceil() as i32)),
            c,
        )?;
    }
    outline_rect(area, rect, BLACK)?;
    let title_style = font(15.0, BLACK, HPos::Center, VPos::Bottom);
    text(area, title, ((x0 + x1) / 2, y0 - 6), &title_style)?;
    let label = font(12.0, BLACK, HPos::Left, VPos::Center);
    for k in 0..5 {
        let t = k as f64 / 4.0;
        let y = (y1 as f64 - t * h).round() as i32;
        line(area, vec![(x1, y), (x1 + 4, y)], BLACK, 1)?;
        let v = range.lo + t * (range.hi - range.lo);
        text(area, &fmt_num(v), (x1 + 7, y), &label)?;
    }
    let mark_label = font(11.0, BLACK, HPos::Right, VPos::Center);
    for (v, name) in marks {
        let t = range.t(*v).clamp(0.0, 1.0);
        let y = (y1 as f64 - t * h).round() as i32;
        line(area, vec![(x0 - 3, y), (x1, y)], BLACK, 2)?;
        text(area, name, (x0 - 5, y), &mark_label)?;
    }
    Ok(())
}
