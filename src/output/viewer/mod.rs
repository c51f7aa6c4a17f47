//! The viewer page `DIR/index.html`: every model of a render side by side,
//! played at the timeline's frame rate, with an A/B flip, a wipe and the
//! difference of two pictures, a live exposure and tone curve over the
//! linear values, zoom and pan, a readout of every model's linear RGB under
//! the cursor, and the curves of the models' differences per frame.
//!
//! The page is static and self-contained: it opens from `file://` with no
//! server and no network. Its script and style are ours, embedded here and
//! inlined into the page with the render's description ([`Page`]); each
//! frame's values come from a script of its own beside it ([`frame`]).
//! `hilight view DIR` serves the same files over loopback HTTP.

pub mod frame;

use serde::Serialize;
use std::io;
use std::path::Path;

const TEMPLATE: &str = include_str!("page.html");
const STYLE: &str = include_str!("viewer.css");
const SCRIPT: &str = include_str!("viewer.js");

/// What the page shows of a render.
#[derive(Clone, Debug, Serialize)]
pub struct Page {
    /// The timeline's name.
    pub name: String,
    /// Frames of the sequence.
    pub frames: u32,
    /// Playback rate.
    pub fps: f32,
    /// Frame width in pixels.
    pub width: u32,
    /// Frame height in pixels.
    pub height: u32,
    /// The starting exposure, stops (the sequence's own).
    pub exposure: f32,
    /// The starting tone curve (`clip` or `filmic`).
    pub curve: String,
    /// Where [`crate::scene::Curve::Filmic`] leaves the identity.
    pub filmic_knee: f32,
    /// The starting A and B of the comparison (cell indices), if the
    /// timeline names a difference.
    pub difference: Option<CellPair>,
    /// The linear difference at the top of the difference's colour map.
    pub difference_scale: f32,
    /// The parts (the variants, or the timeline itself), in order.
    pub parts: Vec<PagePart>,
    /// The differences per frame.
    pub metrics: Metrics,
    /// Movies and contact sheets, relative to the page.
    pub movies: Vec<String>,
    /// The difference colour map (inferno), 256 entries.
    pub inferno: Vec<[u8; 3]>,
}

/// Two cells of the page, by index (parts' models in order).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct CellPair {
    /// Cell A.
    pub a: usize,
    /// Cell B.
    pub b: usize,
}

/// One part of the page.
#[derive(Clone, Debug, Serialize)]
pub struct PagePart {
    /// The variant's name (empty without variants).
    pub name: String,
    /// The folder of its frame scripts relative to the page, with a
    /// trailing `/`.
    pub folder: String,
    /// The scripts' names before the frame number.
    pub prefix: String,
    /// Digits of the frame number.
    pub digits: usize,
    /// Model labels.
    pub models: Vec<String>,
    /// Azimuth and elevation of the first light, degrees, per frame.
    pub lights: Vec<[f32; 2]>,
}

/// The per-frame differences the page plots.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Metrics {
    /// The reference model's label.
    pub reference: String,
    /// One curve per model (and variant) against its reference.
    pub series: Vec<Series>,
}

/// One model's differences, per frame (None where unknown).
#[derive(Clone, Debug, Default, Serialize)]
pub struct Series {
    /// The curve's label.
    pub name: String,
    /// Its name in `metrics.csv`'s column names (`VARIANT/MODEL`).
    pub column: String,
    /// Mean |Δ| of the linear values.
    pub mean_abs: Vec<Option<f64>>,
    /// Largest |Δ|.
    pub max_abs: Vec<Option<f64>>,
    /// ꟻLIP mean.
    pub flip_mean: Vec<Option<f64>>,
}

/// The page's HTML: the template with the style, the description and the
/// script in place.
pub fn html(page: &Page) -> String {
    // Inside a <script> element only "</" can end the data early.
    let data = serde_json::to_string(page)
        .unwrap_or_else(|_| "{}".to_owned())
        .replace("</", "<\\/");
    TEMPLATE
        .replacen("/*STYLE*/", STYLE, 1)
        .replacen("/*DATA*/", &data, 1)
        .replacen("/*SCRIPT*/", SCRIPT, 1)
}

/// The frame number in the viewer script at `path`, or why it is not a
/// complete one.
pub fn read_frame_number(path: &Path) -> Result<u32, String> {
    let text = std::fs::read_to_string(path).map_err(|e| e.to_string())?;
    frame::frame_number(&text).ok_or_else(|| "not a complete viewer frame".to_owned())
}

/// Write `page` to `path` (atomically).
pub fn write(path: &Path, page: &Page) -> io::Result<()> {
    let text = html(page);
    super::write_atomically(path, |temporary| std::fs::write(temporary, &text))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_page_holds_its_parts_and_no_early_script_end() {
        let page = Page {
            name: "</script><b>".into(),
            frames: 2,
            fps: 24.0,
            width: 4,
            height: 3,
            exposure: 0.0,
            curve: "filmic".into(),
            filmic_knee: 0.6,
            difference: None,
            difference_scale: 1.0,
            parts: Vec::new(),
            metrics: Metrics::default(),
            movies: Vec::new(),
            inferno: vec![[0, 0, 0]; 256],
        };
        let html = html(&page);
        assert_eq!(html.matches("</script>").count(), 2, "only the page's own");
        assert!(html.contains(r#""name":"<\/script><b>""#));
        assert!(!html.contains("/*DATA*/") && !html.contains("/*SCRIPT*/"));
        assert!(html.contains("DecompressionStream"));
    }
}
