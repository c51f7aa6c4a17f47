//! What a render did, and how the binary says it.

use crate::words::count;
use std::fmt;
use std::path::PathBuf;
use std::time::Duration;

/// What a render did.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderSummary {
    /// The output directory.
    pub dir: PathBuf,
    /// Frames written.
    pub frames: usize,
    /// Frames skipped by `--resume` because they were already done.
    pub skipped: usize,
    /// Frames rendered again over another timeline's (an earlier version
    /// of this one), with `--resume` or `--force`.
    pub replaced: usize,
    /// The variants of a comparison timeline (0 without variants).
    pub variants: usize,
    /// Models per frame.
    pub models: usize,
    /// Wall time.
    pub wall: Duration,
    /// Frame pixels per second, in millions: each frame's pixels once per
    /// variant traced, whatever the number of models shaded from them.
    pub mpixels_per_s: f64,
    /// The fraction of the frames' pixels that adaptive sampling refined
    /// in every part (None without adaptive sampling).
    pub refined: Option<f64>,
    /// The pixels whose refined samples were traced once and kept for
    /// every frame that refines them (the general kernel's trace-once
    /// cache).
    pub refined_kept: u64,
    /// Half-float samples clamped at 65504.
    pub saturated: usize,
    /// Non-finite or huge values clamped in the framebuffers
    /// ([`crate::film::clamp_to_finite`]).
    pub clamped: usize,
    /// The exposure the display images got, stops (chosen with
    /// `exposure: "auto"`).
    pub exposure: f32,
    /// Movies, contact sheets, the viewer page and the differences written.
    pub movies: Vec<PathBuf>,
    /// Something the user should know (a GIF written for want of ffmpeg).
    pub note: Option<String>,
    /// What the user should be warned of: damaged manifests rebuilt,
    /// values clamped.
    pub warnings: Vec<String>,
}

impl RenderSummary {
    /// The warnings of the values clamped, after those already gathered.
    pub(super) fn warn_of_clamping(&mut self) {
        if self.saturated > 0 {
            self.warnings.push(format!(
                "{} samples exceeded the half-float maximum 65504 and were clamped; set \
                 \"output\": {{\"exr\": \"float\"}} to keep them",
                self.saturated
            ));
        }
        if self.clamped > 0 {
            self.warnings.push(format!(
                "{} values were infinite, undefined (0·∞) or above {:e} and were clamped (a \
                 point light on or very near a surface, or coefficients near their bound)",
                self.clamped,
                crate::film::MAX_RADIANCE
            ));
        }
    }
}

/// "N frames were", "1 frame was".
fn frames_were(frames: usize) -> String {
    match frames {
        1 => "1 frame was".to_owned(),
        n => format!("{n} frames were"),
    }
}

impl fmt::Display for RenderSummary {
    /// The lines the binary prints after a render: the frames kept and
    /// replaced, then what was rendered, how fast, and where.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.skipped > 0 {
            writeln!(f, "{} already done (--resume)", frames_were(self.skipped))?;
        }
        if self.replaced > 0 {
            let verb = if self.replaced == 1 { "is" } else { "are" };
            writeln!(
                f,
                "{} made from another version of the timeline and {verb} rendered again",
                frames_were(self.replaced)
            )?;
        }
        let variants = match self.variants {
            0 => String::new(),
            n => format!(" × {}", count(n as u64, "variant")),
        };
        writeln!(
            f,
            "{}{variants} × {} in {:.2} s ({:.1} Mpixel/s) → {}",
            count(self.frames as u64, "frame"),
            count(self.models as u64, "model"),
            self.wall.as_secs_f64(),
            self.mpixels_per_s,
            self.dir.display()
        )?;
        match self.refined {
            Some(fraction) => {
                write!(
                    f,
                    "adaptive sampling refined {:.2}% of the pixels",
                    100.0 * fraction
                )?;
                if self.refined_kept > 0 {
                    write!(
                        f,
                        "; the samples of {} traced once for every frame that refines them",
                        count(self.refined_kept, "pixel")
                    )?;
                }
                writeln!(f)
            }
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_agree_in_number() {
        let mut summary = RenderSummary {
            dir: PathBuf::from("out/x"),
            frames: 1,
            skipped: 1,
            replaced: 1,
            variants: 0,
            models: 1,
            wall: Duration::from_millis(1500),
            mpixels_per_s: 2.3,
            refined: None,
            refined_kept: 0,
            saturated: 0,
            clamped: 0,
            exposure: 0.0,
            movies: Vec::new(),
            note: None,
            warnings: Vec::new(),
        };
        assert_eq!(
            summary.to_string(),
            "1 frame was already done (--resume)\n\
             1 frame was made from another version of the timeline and is rendered again\n\
             1 frame × 1 model in 1.50 s (2.3 Mpixel/s) → out/x\n"
        );
        (summary.frames, summary.skipped, summary.replaced) = (3, 0, 2);
        (summary.variants, summary.models) = (2, 4);
        assert_eq!(
            summary.to_string(),
            "2 frames were made from another version of the timeline and are rendered again\n\
             3 frames × 2 variants × 4 models in 1.50 s (2.3 Mpixel/s) → out/x\n"
        );
        summary.refined = Some(0.0123);
        assert!((summary.to_string()).ends_with("adaptive sampling refined 1.23% of the pixels\n"));
        summary.refined_kept = 2;
        assert!(summary.to_string().ends_with(
            "adaptive sampling refined 1.23% of the pixels; the samples of 2 pixels traced once \
             for every frame that refines them\n"
        ));
    }
}
