//! Inline SVG figures of the report: the workstation in top and side view, the
//! suitability map (one `rect.cell` per morphology carrying its numbers as `data-`
//! attributes), the REBA map (one `rect.reba-cell` per morphology, labelled with its
//! peak score), line plots of the campaign's curves and small parameter maps.

use std::fmt::Write;

use crate::activity::world::workstation_boxes;
use crate::outputs::{RebaLevel, green_scale, reba_level, red_scale, viridis};
use crate::results::{CampaignResults, MorphologyResult, Status};
use crate::scenario::Scenario;

/// `s` with `& < > " '` escaped for HTML text and attribute values.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A number for display: 4 significant digits, "–" when not finite.
pub fn num(v: f64) -> String {
    if !v.is_finite() {
        return "–".into();
    }
    let a = v.abs();
    if v.fract() == 0.0 && a < 1e6 {
        return format!("{v:.0}");
    }
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{v:.3e}")
    } else {
        let digits = if a >= 1.0 {
            3usize.saturating_sub(a.log10().floor() as usize)
        } else {
            4
        };
        format!("{v:.digits$}")
    }
}

fn hex(c: plotters::style::RGBColor) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

/// Maps a world rectangle onto an SVG viewport: x to the right, the other axis up.
struct View {
    x0: f64,
    y0: f64,
    scale: f64,
    height: f64,
}

impl View {
    fn fit(xs: (f64, f64), ys: (f64, f64), width: f64) -> View {
        let scale = width / (xs.1 - xs.0).max(1e-9);
        View {
            x0: xs.0,
            y0: ys.0,
            scale,
            height: (ys.1 - ys.0) * scale,
        }
    }
    fn x(&self, x: f64) -> f64 {
        (x - self.x0) * self.scale
    }
    fn y(&self, y: f64) -> f64 {
        self.height - (y - self.y0) * self.scale
    }
    fn rect(&self, out: &mut String, (x, y): (f64, f64), (w, h): (f64, f64), class: &str) {
        let _ = write!(
            out,
            r#"<rect class="{class}" x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}"/>"#,
            self.x(x),
            self.y(y + h),
            w * self.scale,
            h * self.scale
        );
    }
    fn dot(&self, out: &mut String, (x, y): (f64, f64), class: &str, label: &str) {
        let _ = write!(
            out,
            r#"<circle class="{class}" cx="{:.1}" cy="{:.1}" r="4"><title>{}</title></circle>"#,
            self.x(x),
            self.y(y),
            escape(label)
        );
    }
}

/// Top (x–y) and side (x–z) views of the workstation drawn from the scenario's own
/// geometry: belt, panel, tool holder, holes, tool and the area the feet midpoint may take.
pub fn workstation(s: &Scenario) -> String {
    let boxes = workstation_boxes(s);
    let o = s.stance.origin;
    let fx = s.search.feet_x_root;
    let fy = s.search.feet_y_root;
    let stance = ((o[0] + fx[0], o[1] + fy[0]), (fx[1] - fx[0], fy[1] - fy[0]));
    let (mut xs, mut ys, mut zs) = (
        (stance.0.0, stance.0.0 + stance.1.0),
        (stance.0.1, stance.0.1 + stance.1.1),
        (0.0f64, 0.0f64),
    );
    for (_, c, h) in &boxes {
        xs = (xs.0.min(c.x - h.x), xs.1.max(c.x + h.x));
        ys = (ys.0.min(c.y - h.y), ys.1.max(c.y + h.y));
        zs = (zs.0.min(c.z - h.z), zs.1.max(c.z + h.z));
    }
    let pad = 0.1;
    let (xs, ys, zs) = (
        (xs.0 - pad, xs.1 + pad),
        (ys.0 - pad, ys.1 + pad),
        (zs.0, zs.1 + pad),
    );
    let mut out = String::new();
    for (title, vertical) in [
        ("top view (x forward, y left)", false),
        ("side view (x forward, z up)", true),
    ] {
        let other = if vertical { zs } else { ys };
        let v = View::fit(xs, other, 420.0);
        let _ = write!(
            out,
            r#"<figure class="view"><svg xmlns="http://www.w3.org/2000/svg" width="420" height="{:.0}" viewBox="0 0 420 {:.0}">"#,
            v.height, v.height
        );
        if !vertical {
            v.rect(&mut out, stance.0, stance.1, "stance");
        } else {
            let _ = write!(
                out,
                r#"<line class="ground" x1="0" y1="{0:.1}" x2="420" y2="{0:.1}"/>"#,
                v.y(0.0)
            );
        }
        for (name, c, h) in &boxes {
            let (a, b) = if vertical { (c.z, h.z) } else { (c.y, h.y) };
            v.rect(&mut out, (c.x - h.x, a - b), (2.0 * h.x, 2.0 * b), name);
        }
        for hole in &s.holes {
            let p = hole.position;
            v.dot(
                &mut out,
                (p[0], if vertical { p[2] } else { p[1] }),
                "hole",
                &hole.name,
            );
        }
        let t = s.tool.holder_position;
        v.dot(
            &mut out,
            (t[0], if vertical { t[2] } else { t[1] }),
            "tool",
            "tool on its holder",
        );
        let _ = write!(out, "</svg><figcaption>{title}</figcaption></figure>");
    }
    out
}

/// Colour of a map cell (as the PNG map: f_ergo green over M_p+, f_perf red over the
/// inaccurate cells, dark red when terminated, grey when not evaluated).
fn cell_colour(m: &MorphologyResult, perf: (f64, f64), ergo: (f64, f64)) -> String {
    let t = |v: f64, (lo, hi): (f64, f64)| if hi > lo { (v - lo) / (hi - lo) } else { 0.5 };
    match m.status {
        Status::Suitable => hex(green_scale(t(crate::results::nan(m.record.f_ergo), ergo))),
        Status::Inaccurate => hex(red_scale(t(crate::results::nan(m.record.f_perf), perf))),
        Status::Terminated => "#5f0c0c".into(),
        Status::NotEvaluated => "#afafaf".into(),
    }
}

/// The smallest and the largest of `values`; (+∞, −∞) when there is none.
fn extent(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    })
}

fn range_of(r: &CampaignResults, status: Status, f: fn(&MorphologyResult) -> f64) -> (f64, f64) {
    extent(
        r.morphologies
            .iter()
            .filter(|m| m.status == status)
            .map(f)
            .filter(|v| v.is_finite()),
    )
}

/// The suitability map: heights as rows (tallest on top), BMIs as columns; each cell is a
/// `rect.cell.<status>` with its morphology's numbers in `data-` attributes and a
/// `<title>` tooltip.
pub fn suitability_map(r: &CampaignResults, id: &str) -> String {
    suitability_map_at(r, id, 0)
}

/// The suitability map of every panel (sex) of `r`, each under its heading; cell
/// indices count over all of `r`'s morphologies.
pub fn suitability_maps(r: &CampaignResults, id: &str) -> String {
    panel_maps(r, id, suitability_map_at)
}

/// One map per panel (sex) of `r` drawn by `draw(panel, id, first cell index)`, each
/// under its heading; the whole `r` when it has one grid.
fn panel_maps(
    r: &CampaignResults,
    id: &str,
    draw: fn(&CampaignResults, &str, usize) -> String,
) -> String {
    let panels = r.panels();
    if panels.len() == 1 {
        return draw(r, id, 0);
    }
    let mut out = String::new();
    let mut offset = 0;
    for (sex, p) in &panels {
        let name = sex.map_or("", crate::results::sex_plural);
        let _ = write!(
            out,
            "<div class=\"panel\"><h3>{name}</h3>{}</div>",
            draw(p, &format!("{id}-{name}"), offset)
        );
        offset += p.morphologies.len();
    }
    out
}

/// Where the cells of a map of `r` go: `nr` height rows (tallest on top) by `nc` BMI
/// columns of square cells of `cell` px, the grid's top-left corner at (`left`, `top`), in
/// an SVG of `w` × `h` px (room for the axes on the left and below).
struct Grid {
    nr: usize,
    nc: usize,
    cell: f64,
    left: f64,
    top: f64,
    w: f64,
    h: f64,
}

impl Grid {
    /// The layout of the suitability and REBA maps of `r`: cells of 440 px / the larger
    /// grid side, clamped to 24–60 px.
    fn of(r: &CampaignResults) -> Self {
        let (nr, nc) = (r.heights.len(), r.bmis.len());
        let cell = (440.0 / nc.max(nr) as f64).clamp(24.0, 60.0);
        let (left, top) = (60.0, 10.0);
        let (w, h) = (
            left + cell * nc as f64 + 10.0,
            top + cell * nr as f64 + 40.0,
        );
        Self {
            nr,
            nc,
            cell,
            left,
            top,
            w,
            h,
        }
    }

    /// The opening `<svg>` tag of the map, with its `id` and `class`.
    fn open(&self, id: &str, class: &str) -> String {
        let (w, h) = (self.w, self.h);
        format!(
            r#"<svg id="{id}" class="{class}" xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}">"#
        )
    }

    /// The top-left corner (x, y) of the cell of morphology `k` (row-major, shortest
    /// height first).
    fn corner(&self, k: usize) -> (f64, f64) {
        let (row, col) = (k / self.nc.max(1), k % self.nc.max(1));
        (
            self.left + col as f64 * self.cell,
            self.top + (self.nr - 1 - row) as f64 * self.cell,
        )
    }
}

/// The height and BMI ticks and the axis titles of a map of `r` laid out as `g`; closes
/// the `<svg>`.
fn grid_axes(out: &mut String, r: &CampaignResults, g: &Grid) {
    let (nr, nc, cell, left, top, h) = (g.nr, g.nc, g.cell, g.left, g.top, g.h);
    for (row, hgt) in r.heights.iter().enumerate() {
        let y = top + (nr - 1 - row) as f64 * cell + 0.5 * cell + 4.0;
        let _ = write!(
            out,
            r#"<text class="tick" x="{:.1}" y="{y:.1}" text-anchor="end">{:.3}</text>"#,
            left - 6.0,
            hgt
        );
    }
    for (col, b) in r.bmis.iter().enumerate() {
        let x = left + col as f64 * cell + 0.5 * cell;
        let _ = write!(
            out,
            r#"<text class="tick" x="{x:.1}" y="{:.1}" text-anchor="middle">{b:.1}</text>"#,
            top + nr as f64 * cell + 14.0
        );
    }
    let _ = write!(
        out,
        r#"<text class="axis" x="{:.1}" y="{:.1}" text-anchor="middle">BMI [kg/m²]</text><text class="axis" x="12" y="{:.1}" transform="rotate(-90 12 {:.1})" text-anchor="middle">stature [m]</text></svg>"#,
        left + 0.5 * cell * nc as f64,
        h - 6.0,
        top + 0.5 * cell * nr as f64,
        top + 0.5 * cell * nr as f64
    );
}

/// [`suitability_map`] with cell indices starting at `offset`.
fn suitability_map_at(r: &CampaignResults, id: &str, offset: usize) -> String {
    let g = Grid::of(r);
    let cell = g.cell;
    let perf = range_of(r, Status::Inaccurate, |m| {
        crate::results::nan(m.record.f_perf)
    });
    let ergo = range_of(r, Status::Suitable, |m| {
        crate::results::nan(m.record.f_ergo)
    });
    let mut out = g.open(id, "suitability-map");
    for (k, m) in r.morphologies.iter().enumerate() {
        let i = offset + k;
        let (x, y) = g.corner(k);
        let class = m.status.as_str().replace('_', "-");
        let term = m.record.termination.clone().unwrap_or_default();
        let _ = write!(
            out,
            r#"<rect class="cell {class}" data-index="{i}" data-height="{}" data-bmi="{}" data-verdict="{}" data-termination="{}" data-f-suit="{}" data-f-perf="{}" data-f-ergo="{}" data-eps-p="{}" data-eps-r="{}" x="{x:.1}" y="{y:.1}" width="{:.1}" height="{:.1}" fill="{}"><title>{} m, BMI {}: {}{}</title></rect>"#,
            m.height_m,
            m.bmi,
            m.status.as_str(),
            escape(&term),
            m.f_suit,
            crate::results::nan(m.record.f_perf),
            crate::results::nan(m.record.f_ergo),
            crate::results::nan(m.record.eps_p),
            crate::results::nan(m.record.eps_r),
            cell - 1.0,
            cell - 1.0,
            cell_colour(m, perf, ergo),
            num(m.height_m),
            num(m.bmi),
            m.status.as_str(),
            if term.is_empty() {
                String::new()
            } else {
                format!(" ({term})")
            },
        );
    }
    grid_axes(&mut out, r, &g);
    out
}

/// The REBA map: the layout of [`suitability_map`], each cell a `rect.reba-cell` coloured
/// by the REBA action level of the elite's peak score (grey without an elite or a score)
/// and labelled with the score.
pub fn reba_map(r: &CampaignResults, id: &str) -> String {
    panel_maps(r, id, reba_map_at)
}

/// The REBA map of one grid, cell indices starting at `offset`.
fn reba_map_at(r: &CampaignResults, id: &str, offset: usize) -> String {
    let g = Grid::of(r);
    let cell = g.cell;
    let mut out = g.open(id, "reba-map");
    for (k, m) in r.morphologies.iter().enumerate() {
        let i = offset + k;
        let (x, y) = g.corner(k);
        let v = if m.status == Status::NotEvaluated {
            f64::NAN
        } else {
            crate::results::nan(m.record.reba_peak)
        };
        let level = reba_level(v);
        let fill = level.map_or("#afafaf".to_string(), |l| hex(l.colour()));
        let what = level.map_or("no REBA score".to_string(), |l| {
            format!("REBA peak {}, {} risk", num(v), l.name())
        });
        let _ = write!(
            out,
            r#"<rect class="reba-cell" data-index="{i}" data-reba-peak="{v}" x="{x:.1}" y="{y:.1}" width="{:.1}" height="{:.1}" fill="{fill}"><title>{} m, BMI {}: {what}</title></rect>"#,
            cell - 1.0,
            cell - 1.0,
            num(m.height_m),
            num(m.bmi),
        );
        if let Some(l) = level {
            let ink = match l {
                RebaLevel::Negligible | RebaLevel::VeryHigh => "#fff",
                _ => "#000",
            };
            let _ = write!(
                out,
                r#"<text class="reba-label" x="{:.1}" y="{:.1}" text-anchor="middle" style="fill:{ink};pointer-events:none">{}</text>"#,
                x + 0.5 * (cell - 1.0),
                y + 0.5 * (cell - 1.0) + 4.0,
                num(v)
            );
        }
    }
    grid_axes(&mut out, r, &g);
    out
}

/// The legend of [`reba_map`]: one swatch per action level, then "not evaluated".
pub fn reba_legend() -> String {
    let mut out = String::from(r#"<div class="legend">"#);
    for l in RebaLevel::ALL {
        let (lo, hi) = l.scores();
        let scores = if lo == hi {
            lo.to_string()
        } else {
            format!("{lo}–{hi}")
        };
        let _ = write!(
            out,
            r#"<span style="background:{}"></span>{scores} {}"#,
            hex(l.colour()),
            l.name()
        );
    }
    out.push_str(r#"<span style="background:#afafaf"></span>not evaluated</div>"#);
    out
}

/// The frame of [`line_plot`]: an SVG of `w` × `h` px, the data area inset by `l`, `b`,
/// `t` and `r` px (left, bottom, top, right).
struct Frame {
    w: f64,
    h: f64,
    l: f64,
    b: f64,
    t: f64,
    r: f64,
}

const LINE_PLOT: Frame = Frame {
    w: 420.0,
    h: 240.0,
    l: 56.0,
    b: 36.0,
    t: 24.0,
    r: 12.0,
};

/// A line plot of `points` (x, y) with its title and axis labels, `id` on the `<svg>`;
/// the y axis spans `y_range` when given, else the data.
pub fn line_plot(
    id: &str,
    title: &str,
    xlabel: &str,
    points: &[(f64, f64)],
    y_range: Option<(f64, f64)>,
) -> String {
    let Frame { w, h, l, b, t, r } = LINE_PLOT;
    let finite: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect();
    let ((x0, x1), (y0, y1)) = plot_ranges(&finite, y_range);
    let px = |x: f64| l + (x - x0) / (x1 - x0) * (w - l - r);
    let py = |y: f64| h - b - (y - y0) / (y1 - y0) * (h - b - t);
    let mut out = format!(
        r#"<svg id="{id}" class="plot" xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}"><text class="title" x="{}" y="16" text-anchor="middle">{}</text>"#,
        0.5 * w,
        escape(title)
    );
    let _ = write!(
        out,
        r#"<rect class="frame" x="{l}" y="{t}" width="{}" height="{}"/>"#,
        w - l - r,
        h - b - t
    );
    if !finite.is_empty() {
        let pts: Vec<String> = finite
            .iter()
            .map(|&(x, y)| format!("{:.1},{:.1}", px(x), py(y)))
            .collect();
        let _ = write!(
            out,
            r#"<polyline class="curve" points="{}"/>"#,
            pts.join(" ")
        );
        if finite.len() <= 40 {
            for &(x, y) in &finite {
                let _ = write!(
                    out,
                    r#"<circle class="point" cx="{:.1}" cy="{:.1}" r="2.5"/>"#,
                    px(x),
                    py(y)
                );
            }
        }
    }
    plot_axes(&mut out, (x0, x1), (y0, y1), xlabel);
    out
}

/// The x and y ranges of [`line_plot`] over its `finite` points: the data's, widened to
/// ±1 around a single x and ±0.5 around a single y; y is `y_range` when given.
fn plot_ranges(finite: &[(f64, f64)], y_range: Option<(f64, f64)>) -> ((f64, f64), (f64, f64)) {
    let (x0, x1) = extent(finite.iter().map(|p| p.0));
    let (y0, y1) = extent(finite.iter().map(|p| p.1));
    let x = if x1 > x0 {
        (x0, x1)
    } else {
        (x0 - 1.0, x0 + 1.0)
    };
    let y = match y_range {
        Some(r) => r,
        None if y1 > y0 => (y0, y1),
        None => (y0 - 0.5, y0 + 0.5),
    };
    (x, y)
}

/// The end ticks of the x range (`x0`, `x1`) and y range (`y0`, `y1`) of a [`line_plot`]
/// and its x label; closes the `<svg>`.
fn plot_axes(out: &mut String, (x0, x1): (f64, f64), (y0, y1): (f64, f64), xlabel: &str) {
    let Frame { w, h, l, b, t, r } = LINE_PLOT;
    for (v, anchor, x, y) in [
        (num(x0), "start", l, h - b + 14.0),
        (num(x1), "end", w - r, h - b + 14.0),
    ] {
        let _ = write!(
            out,
            r#"<text class="tick" x="{x}" y="{y}" text-anchor="{anchor}">{v}</text>"#
        );
    }
    for (v, y) in [(num(y0), h - b), (num(y1), t + 8.0)] {
        let _ = write!(
            out,
            r#"<text class="tick" x="{}" y="{y}" text-anchor="end">{v}</text>"#,
            l - 4.0
        );
    }
    let _ = write!(
        out,
        r#"<text class="axis" x="{}" y="{}" text-anchor="middle">{}</text></svg>"#,
        l + 0.5 * (w - l - r),
        h - 6.0,
        escape(xlabel)
    );
}

/// One small map per optimised parameter: each evaluated morphology's elite value on a
/// viridis scale over the parameter's range.
pub fn parameter_maps(r: &CampaignResults) -> String {
    let (nr, nc) = (r.heights.len(), r.bmis.len().max(1));
    let cell = (150.0 / nc.max(nr) as f64).clamp(6.0, 30.0);
    let mut out = String::new();
    for (p, name) in r.parameter_names.iter().enumerate() {
        let [lo, hi] = r.parameter_ranges.get(p).copied().unwrap_or([0.0, 1.0]);
        let (w, h) = (cell * nc as f64, cell * nr as f64);
        let _ = write!(
            out,
            r#"<figure class="param"><svg class="parameter-map" data-parameter="{0}" xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}">"#,
            escape(name)
        );
        for (i, m) in r.morphologies.iter().enumerate() {
            let (row, col) = (i / nc, i % nc);
            let v = m.parameters.get(p).copied().unwrap_or(f64::NAN);
            let fill = if v.is_finite() && hi > lo {
                hex(viridis((v - lo) / (hi - lo)))
            } else {
                "#afafaf".into()
            };
            let _ = write!(
                out,
                r#"<rect x="{:.1}" y="{:.1}" width="{cell:.1}" height="{cell:.1}" fill="{fill}"><title>{} m, BMI {}: {}</title></rect>"#,
                col as f64 * cell,
                (nr - 1 - row) as f64 * cell,
                num(m.height_m),
                num(m.bmi),
                num(v)
            );
        }
        let _ = write!(
            out,
            "</svg><figcaption>{} [{} – {}]</figcaption></figure>",
            escape(name),
            num(lo),
            num(hi)
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escaping_and_numbers() {
        assert_eq!(
            escape(r#"<a href="x">&'"#),
            "&lt;a href=&quot;x&quot;&gt;&amp;&#39;"
        );
        assert_eq!(num(f64::NAN), "–");
        assert_eq!(num(0.10366), "0.1037");
        assert_eq!(num(1000.4104), "1000");
        assert_eq!(num(12.5), "12.50");
        assert_eq!(num(12.0), "12");
        assert_eq!(num(2.5e-5), "2.500e-5");
    }
}
