//! What every chart shares (the lobe plot, the differences plot, the
//! trade-off plot): the embedded font, the curves' colours, the
//! supersampling, and the error a drawing can fail with.

use super::text::FONT_BYTES;
use plotters::style::{FontStyle, RGBColor};
use std::sync::OnceLock;

/// The panels are drawn this many times larger and filtered down.
pub const SUPERSAMPLING: u32 = 2;

/// The family name the embedded font is registered under.
pub const FONT: &str = "sans-serif";
/// The curves' colours, in order (also the differences plot's).
pub const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// Register the embedded DejaVu Sans as plotters' `sans-serif` (once).
pub fn register_font() -> Result<(), DrawError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok()
    });
    ok.then_some(())
        .ok_or_else(|| DrawError("the embedded font DejaVuSans.ttf cannot be read".into()))
}

/// A chart could not be drawn (plotters' backend failed): a fault of the
/// program, not of the input.
#[derive(Debug, thiserror::Error)]
#[error("drawing a chart: {0}")]
pub struct DrawError(pub String);

impl DrawError {
    /// Wraps any drawing failure, saying what was being drawn.
    pub fn while_drawing(what: &str, error: impl std::fmt::Display) -> DrawError {
        DrawError(format!("{what}: {error}"))
    }
}

impl<E: std::error::Error + Send + Sync> From<plotters::drawing::DrawingAreaErrorKind<E>>
    for DrawError
{
    fn from(error: plotters::drawing::DrawingAreaErrorKind<E>) -> DrawError {
        DrawError(error.to_string())
    }
}
