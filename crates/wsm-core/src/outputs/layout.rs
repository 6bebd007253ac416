//! Pixel layout of a height × BMI grid inside an image (shared by drawing and tests).

/// Margins around a grid plot (px).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Margins {
    /// Left margin (height labels).
    pub left: u32,
    /// Right margin (colour bars).
    pub right: u32,
    /// Top margin (title).
    pub top: u32,
    /// Bottom margin (BMI labels).
    pub bottom: u32,
}

/// Where each cell of an `nrows × ncols` grid is drawn: BMI columns left to right,
/// height rows bottom to top (row 0 at the bottom).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapLayout {
    /// Number of rows (heights).
    pub nrows: usize,
    /// Number of columns (BMIs).
    pub ncols: usize,
    /// Left edge of the grid (px).
    pub x0: f64,
    /// Right edge of the grid (px).
    pub x1: f64,
    /// Top edge of the grid (px).
    pub y0: f64,
    /// Bottom edge of the grid (px).
    pub y1: f64,
}

impl MapLayout {
    /// The grid inside an image of `size` (width, height) with `margins`.
    pub fn new(nrows: usize, ncols: usize, size: (u32, u32), margins: Margins) -> Self {
        Self {
            nrows: nrows.max(1),
            ncols: ncols.max(1),
            x0: margins.left as f64,
            x1: size.0.saturating_sub(margins.right) as f64,
            y0: margins.top as f64,
            y1: size.1.saturating_sub(margins.bottom) as f64,
        }
    }

    /// Cell width (px).
    pub fn cell_width(&self) -> f64 {
        (self.x1 - self.x0) / self.ncols as f64
    }

    /// Cell height (px).
    pub fn cell_height(&self) -> f64 {
        (self.y1 - self.y0) / self.nrows as f64
    }

    /// Pixel position of the continuous grid point (`x` = column, `y` = row), cell
    /// centres being at integer coordinates.
    pub fn to_pixel(&self, x: f64, y: f64) -> (f64, f64) {
        (
            self.x0 + (x + 0.5) * self.cell_width(),
            self.y1 - (y + 0.5) * self.cell_height(),
        )
    }

    /// Rounded pixel corners `((left, top), (right, bottom))` of cell (`row`, `col`).
    pub fn cell_rect(&self, row: usize, col: usize) -> ((i32, i32), (i32, i32)) {
        let left = self.x0 + col as f64 * self.cell_width();
        let top = self.y1 - (row + 1) as f64 * self.cell_height();
        (
            (left.round() as i32, top.round() as i32),
            (
                (left + self.cell_width()).round() as i32,
                (top + self.cell_height()).round() as i32,
            ),
        )
    }

    /// Rounded pixel centre of cell (`row`, `col`).
    pub fn cell_center(&self, row: usize, col: usize) -> (i32, i32) {
        let (x, y) = self.to_pixel(col as f64, row as f64);
        (x.round() as i32, y.round() as i32)
    }
}
