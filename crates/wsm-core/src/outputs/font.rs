//! Registration of the embedded DejaVu fonts with plotters.

use std::sync::OnceLock;

use plotters::style::{FontStyle, register_font};

use super::error::OutputError;

/// The font family every output draws its text with (DejaVu Sans, embedded).
pub const FONT_FAMILY: &str = "sans-serif";

static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();

/// Registers the embedded DejaVu fonts under the family names plotters uses
/// (`sans-serif`, `serif`, `monospace`). Idempotent and thread-safe: the first caller
/// registers, every other caller waits for it and gets the same result. Every plotting
/// function of this module calls it; plotters panics when drawing text in an
/// unregistered family.
pub fn ensure_fonts() -> Result<(), OutputError> {
    REGISTERED
        .get_or_init(register_all)
        .clone()
        .map_err(OutputError::Plot)
}

fn register_all() -> Result<(), String> {
    let fonts: [(&str, FontStyle, &'static [u8]); 7] = [
        (FONT_FAMILY, FontStyle::Normal, dejavu::sans::regular()),
        (FONT_FAMILY, FontStyle::Bold, dejavu::sans::bold()),
        (FONT_FAMILY, FontStyle::Italic, dejavu::sans::oblique()),
        (FONT_FAMILY, FontStyle::Oblique, dejavu::sans::oblique()),
        ("serif", FontStyle::Normal, dejavu::serif::regular()),
        ("monospace", FontStyle::Normal, dejavu::sans_mono::regular()),
        ("monospace", FontStyle::Bold, dejavu::sans_mono::bold()),
    ];
    for (family, style, bytes) in fonts {
        register_font(family, style, bytes)
            .map_err(|_| format!("invalid embedded font for {family} ({})", style.as_str()))?;
    }
    Ok(())
}
