//! Which frames `tradeoff` measures: one (`--frame N`, the middle one by
//! default) or a run of consecutive frames (`--frames A-B`), whose
//! frame-to-frame changes give the flicker.

use crate::error::{Error, Result};
use std::fmt;
use std::str::FromStr;

/// Consecutive 1-based frames `first..=last`, at least two.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FrameRun {
    /// The first frame.
    pub first: u32,
    /// The last frame, after the first.
    pub last: u32,
}

impl FromStr for FrameRun {
    type Err = String;

    /// `A-B` with 1 ≤ A < B.
    fn from_str(text: &str) -> std::result::Result<FrameRun, String> {
        let bad = || format!("`{text}` is not a run of frames A-B with 1 ≤ A < B");
        let (first, last) = text.split_once('-').ok_or_else(bad)?;
        let number = |part: &str| part.trim().parse::<u32>().map_err(|_| bad());
        let (first, last) = (number(first)?, number(last)?);
        if first == 0 || first >= last {
            return Err(bad());
        }
        Ok(FrameRun { first, last })
    }
}

impl fmt::Display for FrameRun {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}-{}", self.first, self.last)
    }
}

/// The frames to measure.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Frames {
    /// The timeline's middle frame.
    #[default]
    Middle,
    /// One frame (`--frame N`).
    One(u32),
    /// A run of frames (`--frames A-B`).
    Run(FrameRun),
}

impl Frames {
    /// The frame numbers of a timeline of `frames` frames; a frame it does
    /// not have is bad input naming the flag.
    pub fn resolve(self, frames: u32) -> Result<Vec<u32>> {
        let outside =
            |flag: String| Error::Input(format!("{flag}: the timeline has frames 1 to {frames}"));
        match self {
            Frames::Middle => Ok(vec![frames.div_ceil(2)]),
            Frames::One(frame) if (1..=frames).contains(&frame) => Ok(vec![frame]),
            Frames::One(frame) => Err(outside(format!("--frame {frame}"))),
            Frames::Run(run) if run.last <= frames => Ok((run.first..=run.last).collect()),
            Frames::Run(run) => Err(outside(format!("--frames {run}"))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_parse_and_print_back() {
        let run: FrameRun = "3-24".parse().unwrap();
        assert_eq!(run, FrameRun { first: 3, last: 24 });
        assert_eq!(run.to_string(), "3-24");
        for bad in ["0-3", "5-5", "6-2", "7", "a-b", "", "3-", "1-2-3", "1,2"] {
            let error = bad.parse::<FrameRun>().unwrap_err();
            assert!(error.contains(&format!("`{bad}`")), "{error}");
        }
    }

    #[test]
    fn frames_resolve_within_the_timeline() {
        assert_eq!(Frames::Middle.resolve(48).unwrap(), [24]);
        assert_eq!(Frames::Middle.resolve(3).unwrap(), [2]);
        assert_eq!(Frames::One(3).resolve(3).unwrap(), [3]);
        let run = FrameRun { first: 2, last: 4 };
        assert_eq!(Frames::Run(run).resolve(4).unwrap(), [2, 3, 4]);
        let message = |frames: Frames| match frames.resolve(3) {
            Err(Error::Input(message)) => message,
            other => panic!("{other:?}"),
        };
        assert_eq!(
            message(Frames::One(4)),
            "--frame 4: the timeline has frames 1 to 3"
        );
        assert_eq!(
            message(Frames::Run(run)),
            "--frames 2-4: the timeline has frames 1 to 3"
        );
    }
}
