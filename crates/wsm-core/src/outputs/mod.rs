//! Campaign outputs ([method §8](../../../../docs/method.md#8-outputs)): machine-readable archives and logs, the suitability map,
//! the REBA map, progress curves, parameter maps, time-series plots and the comparison
//! of two runs.
//!
//! * Every file is written atomically ([`write_atomic`]): a temporary file in the same
//!   directory, `fsync`, then `rename`, so a reader never sees a half-written output.
//! * All text is drawn with the DejaVu Sans font embedded by the `dejavu` crate and
//!   registered once with plotters ([`ensure_fonts`]); nothing depends on system fonts
//!   or fontconfig.
//! * Plots are drawn with plotters (bitmap and SVG backends). Contour lines are computed
//!   by this module's own marching squares ([`marching_squares`]), as plotters has none.

mod archive;
mod atomic;
mod color;
mod compare;
mod contour;
mod curves;
mod draw;
mod error;
mod evaluations;
mod font;
mod layout;
mod map;
mod params;
mod reba_map;
mod series_plots;
mod stats;

pub use archive::{
    LOG_COLUMNS, archive_columns, read_archive_json, read_log_csv, sex_name, write_archive_csv,
    write_archive_json, write_log_csv,
};
pub use atomic::write_atomic;
pub use color::{green_scale, red_scale, viridis};
pub use compare::{compare, compare_summary};
pub use contour::{Segment, marching_squares, percentile};
pub use curves::fail_rate_plot;
pub use draw::RgbImage;
pub use error::OutputError;
pub use evaluations::{
    EVALUATION_COLUMNS, EvaluationRow, append_evaluations, evaluation_header, is_evaluation_header,
    read_evaluations_csv, truncate_evaluations,
};
pub use font::{FONT_FAMILY, ensure_fonts};
pub use layout::{MapLayout, Margins};
pub use map::{
    MAP_SIZE, map_caption, map_layout, map_size, render_suitability_map, suitability_map,
};
pub use params::{parameter_distributions, parameter_maps};
pub use reba_map::{
    REBA_MAP_SIZE, RebaLevel, RebaPanel, reba_level, reba_map, reba_map_layout, reba_map_panels,
    render_reba_map,
};
pub use series_plots::time_series_plots;
pub use stats::{StatusCounts, status_counts};
