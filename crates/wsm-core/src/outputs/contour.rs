//! Contour lines by marching squares, and percentiles.
//!
//! The field is sampled on a regular grid: `values[row * ncols + col]`, with `x = col`
//! and `y = row` as continuous coordinates (the suitability map puts each sample at its
//! cell centre). Each square of four neighbouring samples is classified by which corners
//! are at or above the level (16 cases); every edge whose two corners are on opposite
//! sides is crossed at the linearly interpolated point, and the crossing points are
//! joined into one segment (two crossed edges) or two (a saddle: four crossed edges,
//! resolved by the mean of the four corners). Squares with a non-finite corner (e.g. cells outside M_p+) are
//! skipped, so contours stay inside the region where the field is defined. Because the
//! interpolation is linear, a linear field's contour is exact.

/// A contour segment between two points `(x, y)` in grid coordinates (`x` = column, `y` = row).
pub type Segment = [(f64, f64); 2];

/// The segments of the `level` iso-line of the `nrows × ncols` row-major field `values`.
///
/// # Panics
/// If `values.len() != nrows * ncols`.
pub fn marching_squares(values: &[f64], nrows: usize, ncols: usize, level: f64) -> Vec<Segment> {
    assert_eq!(values.len(), nrows * ncols, "field size");
    let mut out = Vec::new();
    if nrows < 2 || ncols < 2 || !level.is_finite() {
        return out;
    }
    let at = |r: usize, c: usize| values[r * ncols + c];
    for r in 0..nrows - 1 {
        for c in 0..ncols - 1 {
            // Corners counter-clockwise from (c, r): a, b, cc, d.
            let (x0, y0, x1, y1) = (c as f64, r as f64, c as f64 + 1.0, r as f64 + 1.0);
            let corners = [
                ((x0, y0), at(r, c)),
                ((x1, y0), at(r, c + 1)),
                ((x1, y1), at(r + 1, c + 1)),
                ((x0, y1), at(r + 1, c)),
            ];
            if corners.iter().any(|(_, v)| !v.is_finite()) {
                continue;
            }
            square_segments(&corners, level, &mut out);
        }
    }
    out
}

/// Adds the segments of one square (corners counter-clockwise) to `out`.
fn square_segments(corners: &[((f64, f64), f64); 4], level: f64, out: &mut Vec<Segment>) {
    let inside = |v: f64| v >= level;
    // Crossing point of edge k (corner k → corner k+1), if crossed.
    let crossing = |k: usize| {
        let (pa, va) = corners[k];
        let (pb, vb) = corners[(k + 1) % 4];
        (inside(va) != inside(vb)).then(|| {
            let t = (level - va) / (vb - va);
            (pa.0 + t * (pb.0 - pa.0), pa.1 + t * (pb.1 - pa.1))
        })
    };
    let edges: Vec<(usize, (f64, f64))> =
        (0..4).filter_map(|k| crossing(k).map(|p| (k, p))).collect();
    // A corner exactly on the level makes its two edges cross at the corner itself: drop
    // such zero-length segments.
    let mut push = |a: (f64, f64), b: (f64, f64)| {
        if a != b {
            out.push([a, b]);
        }
    };
    match edges.len() {
        2 => push(edges[0].1, edges[1].1),
        4 => {
            let p = |k: usize| edges[k].1;
            let mean = corners.iter().map(|(_, v)| v).sum::<f64>() / 4.0;
            if inside(mean) == inside(corners[0].1) {
                // Corner 0 joins corner 2 through the centre: cut off corners 1 and 3.
                push(p(0), p(1));
                push(p(2), p(3));
            } else {
                // Cut off corners 0 and 2.
                push(p(3), p(0));
                push(p(1), p(2));
            }
        }
        _ => {}
    }
}

/// The `p`-th percentile (0–100) of the finite `values`, linearly interpolated between
/// order statistics (numpy's default); `None` when there are none.
pub fn percentile(values: &[f64], p: f64) -> Option<f64> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let pos = (p.clamp(0.0, 100.0) / 100.0) * (v.len() - 1) as f64;
    let lo = pos.floor() as usize;
    let hi = (lo + 1).min(v.len() - 1);
    Some(v[lo] + (pos - lo as f64) * (v[hi] - v[lo]))
}
