//! Colour scales and fixed colours of the plots.

use plotters::style::RGBColor;

/// Grey of not-evaluated cells.
pub(crate) const NOT_EVALUATED: RGBColor = RGBColor(175, 175, 175);
/// Dark red of terminated cells.
pub(crate) const TERMINATED: RGBColor = RGBColor(95, 12, 12);
/// Hatching over terminated cells.
pub(crate) const TERMINATED_HATCH: RGBColor = RGBColor(150, 45, 45);
/// The × marker over terminated cells (light red, so the cell stays red-ish).
pub(crate) const TERMINATED_MARK: RGBColor = RGBColor(240, 140, 140);
/// Contour lines.
pub(crate) const CONTOUR: RGBColor = RGBColor(20, 20, 70);
/// Thin separators between cells.
pub(crate) const CELL_BORDER: RGBColor = RGBColor(255, 255, 255);

/// Red scale for f_perf over M_p− (`t` = 0: light salmon, 1: strong red); `t` clamped.
pub fn red_scale(t: f64) -> RGBColor {
    ramp(&[(254, 204, 187), (246, 120, 94), (203, 24, 29)], t)
}

/// Green scale for f_ergo over M_p+ (`t` = 0, low effort: light green; 1: dark green).
pub fn green_scale(t: f64) -> RGBColor {
    ramp(&[(199, 233, 192), (116, 196, 118), (0, 100, 40)], t)
}

/// A viridis-like scale (dark blue → green → yellow) for parameter and effort maps.
pub fn viridis(t: f64) -> RGBColor {
    ramp(
        &[
            (68, 1, 84),
            (59, 82, 139),
            (33, 145, 140),
            (94, 201, 98),
            (253, 231, 37),
        ],
        t,
    )
}

/// Diverging scale for differences (`t` = −1: blue, 0: white, 1: orange-red).
pub(crate) fn diverging(t: f64) -> RGBColor {
    let t = if t.is_finite() {
        t.clamp(-1.0, 1.0)
    } else {
        0.0
    };
    ramp(
        &[
            (33, 102, 172),
            (146, 197, 222),
            (247, 247, 247),
            (244, 165, 130),
            (178, 24, 43),
        ],
        0.5 * (t + 1.0),
    )
}

/// Piecewise-linear interpolation between `stops` spaced evenly over [0, 1].
fn ramp(stops: &[(u8, u8, u8)], t: f64) -> RGBColor {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = t * (stops.len() - 1) as f64;
    let i = (s.floor() as usize).min(stops.len() - 2);
    let f = s - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (stops[i], stops[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Maps values of a range onto [0, 1] for a colour scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Normaliser {
    /// Value mapped to 0.
    pub lo: f64,
    /// Value mapped to 1.
    pub hi: f64,
}

impl Normaliser {
    /// The range of the finite `values` ([0, 1] when there are none; widened if flat).
    pub fn of(values: impl IntoIterator<Item = f64>) -> Self {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in values.into_iter().filter(|v| v.is_finite()) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if lo > hi {
            return Self { lo: 0.0, hi: 1.0 };
        }
        Self::new(lo, hi)
    }

    /// `[lo, hi]`, widened around `lo` when empty or reversed.
    pub fn new(lo: f64, hi: f64) -> Self {
        if hi > lo {
            Self { lo, hi }
        } else {
            let pad = if lo == 0.0 { 1.0 } else { 0.05 * lo.abs() };
            Self {
                lo: lo - pad,
                hi: lo + pad,
            }
        }
    }

    /// `(v − lo) / (hi − lo)`.
    pub fn t(&self, v: f64) -> f64 {
        (v - self.lo) / (self.hi - self.lo)
    }
}
