//! Where each file of a sequence goes.
//!
//! ```text
//! DIR/exr/NAME.####.exr          one multi-layer EXR per frame
//! DIR/png/MODEL/NAME.####.png    one PNG sequence per model
//! DIR/manifest.json              the resolved timeline, frames, files, timings
//! DIR/png/compare/NAME.####.png  the comparison grid of each frame
//! DIR/NAME-compare.mp4           the comparison movie (.gif without ffmpeg)
//! DIR/NAME-contact.png           the contact sheet
//! DIR/variants/VARIANT/...       each variant's exr/, png/, viewer/ and manifest
//! DIR/viewer/NAME.####.js        each frame's linear values for the viewer page
//! DIR/index.html                 the viewer page
//! DIR/metrics.csv                the models' differences per frame
//! DIR/NAME-differences.png       the same as a plot
//! ```
//! Frame numbers are zero-padded to at least 4 digits, and to as many as the
//! last frame needs.

use std::path::{Path, PathBuf};

/// The folder of the comparison frames under `png/` (`compare` is not a
/// model label, so it never collides with a model's folder).
pub const COMPARE_FOLDER: &str = "compare";

/// The folder of the viewer's frame scripts.
pub const VIEWER_FOLDER: &str = "viewer";

/// The file names of one sequence.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    dir: PathBuf,
    name: String,
    digits: usize,
}

impl Layout {
    /// The layout of sequence `name` in `dir`, whose last frame is `last_frame`.
    pub fn new(dir: &Path, name: &str, last_frame: u32) -> Layout {
        let digits = last_frame.to_string().len().max(4);
        Layout {
            dir: dir.to_path_buf(),
            name: name.to_string(),
            digits,
        }
    }

    /// The output directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    fn frame_file(&self, frame: u32, extension: &str) -> String {
        format!(
            "{}.{:0width$}.{extension}",
            self.name,
            frame,
            width = self.digits
        )
    }

    /// `DIR/exr/NAME.####.exr`.
    pub fn exr(&self, frame: u32) -> PathBuf {
        self.dir.join("exr").join(self.frame_file(frame, "exr"))
    }

    /// `DIR/png/MODEL/NAME.####.png`.
    pub fn png(&self, model: &str, frame: u32) -> PathBuf {
        self.dir
            .join("png")
            .join(model)
            .join(self.frame_file(frame, "png"))
    }

    /// The pattern of `MODEL`'s PNG frames for ffmpeg: `DIR/png/MODEL/NAME.%0Nd.png`.
    pub fn png_pattern(&self, model: &str) -> PathBuf {
        let file = format!("{}.%0{}d.png", self.name, self.digits);
        self.dir.join("png").join(model).join(file)
    }

    /// `DIR/viewer/NAME.####.js`, a frame's data for the viewer page.
    pub fn viewer(&self, frame: u32) -> PathBuf {
        self.dir
            .join(VIEWER_FOLDER)
            .join(self.frame_file(frame, "js"))
    }

    /// The viewer scripts' names before the frame number (`NAME.`), and the
    /// number's digits.
    pub fn viewer_prefix(&self) -> (String, usize) {
        (format!("{}.", self.name), self.digits)
    }

    /// `DIR/png/compare/NAME.####.png`, the comparison frames.
    pub fn compare_png(&self, frame: u32) -> PathBuf {
        self.png(COMPARE_FOLDER, frame)
    }

    /// `DIR/NAME-SUFFIX.EXTENSION`: movies and the contact sheet.
    pub fn beside(&self, suffix: &str, extension: &str) -> PathBuf {
        self.dir.join(format!("{}-{suffix}.{extension}", self.name))
    }

    /// `DIR/manifest.json`.
    pub fn manifest(&self) -> PathBuf {
        self.dir.join("manifest.json")
    }

    /// `DIR/index.html`, the viewer page.
    pub fn page(&self) -> PathBuf {
        self.dir.join("index.html")
    }

    /// `DIR/metrics.csv`, the models' differences per frame.
    pub fn metrics(&self) -> PathBuf {
        self.dir.join("metrics.csv")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_padded_to_four_digits_or_more() {
        let short = Layout::new(Path::new("out/x"), "orbit", 48);
        assert_eq!(short.exr(7), Path::new("out/x/exr/orbit.0007.exr"));
        assert_eq!(
            short.png("torrance-sparrow", 48),
            Path::new("out/x/png/torrance-sparrow/orbit.0048.png")
        );
        let long = Layout::new(Path::new("o"), "s", 123_456);
        assert_eq!(long.exr(12), Path::new("o/exr/s.000012.exr"));
        assert_eq!(long.manifest(), Path::new("o/manifest.json"));
        assert_eq!(long.page(), Path::new("o/index.html"));
        assert_eq!(long.metrics(), Path::new("o/metrics.csv"));
        assert_eq!(short.viewer(5), Path::new("out/x/viewer/orbit.0005.js"));
        assert_eq!(long.viewer_prefix(), ("s.".to_owned(), 6));
        assert_eq!(
            short.compare_png(3),
            Path::new("out/x/png/compare/orbit.0003.png")
        );
        assert_eq!(
            short.png_pattern("compare"),
            Path::new("out/x/png/compare/orbit.%04d.png")
        );
        assert_eq!(
            long.png_pattern("phong"),
            Path::new("o/png/phong/s.%06d.png")
        );
        assert_eq!(
            short.beside("compare", "mp4"),
            Path::new("out/x/orbit-compare.mp4")
        );
    }
}
