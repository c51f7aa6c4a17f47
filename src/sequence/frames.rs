//! Sets of frame numbers as the command line writes them: `3-5,9,12-20`.
//! `--frames` reads them; `hilight verify` and an interrupted render print
//! what is left to do in the same form, ready to paste back.

use std::fmt;
use std::str::FromStr;

/// Inclusive ranges of 1-based frame numbers, as given (not merged).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FrameRanges(Vec<(u32, u32)>);

impl FrameRanges {
    /// The frames `first..=last`.
    pub fn range(first: u32, last: u32) -> FrameRanges {
        FrameRanges(vec![(first, last)])
    }

    /// The shortest list of ranges covering exactly `frames` (any order,
    /// duplicates ignored).
    pub fn covering(frames: &[u32]) -> FrameRanges {
        let mut sorted = frames.to_vec();
        sorted.sort_unstable();
        sorted.dedup();
        let mut ranges: Vec<(u32, u32)> = Vec::new();
        for frame in sorted {
            match ranges.last_mut() {
                Some((_, last)) if last.checked_add(1) == Some(frame) => *last = frame,
                _ => ranges.push((frame, frame)),
            }
        }
        FrameRanges(ranges)
    }

    /// Whether no frame is listed.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The listed frames, sorted and without duplicates, if every one lies
    /// in `1..=last`; otherwise the first range that does not.
    pub fn frames(&self, last: u32) -> Result<Vec<u32>, (u32, u32)> {
        if let Some(&bad) = self.0.iter().find(|(_, b)| *b > last) {
            return Err(bad);
        }
        let mut frames: Vec<u32> = self.0.iter().flat_map(|&(a, b)| a..=b).collect();
        frames.sort_unstable();
        frames.dedup();
        Ok(frames)
    }
}

impl fmt::Display for FrameRanges {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (index, &(first, last)) in self.0.iter().enumerate() {
            if index > 0 {
                f.write_str(",")?;
            }
            if first == last {
                write!(f, "{first}")?;
            } else {
                write!(f, "{first}-{last}")?;
            }
        }
        Ok(())
    }
}

impl FromStr for FrameRanges {
    type Err = String;

    /// `A-B` or `A`, comma-separated, with 1 ≤ A ≤ B.
    fn from_str(text: &str) -> Result<FrameRanges, String> {
        let number = |part: &str| {
            part.trim().parse::<u32>().map_err(|_| {
                format!("`{part}` is not a frame number (expected A-B or A, comma-separated)")
            })
        };
        let range = |item: &str| {
            let (first, last) = match item.split_once('-') {
                Some((first, last)) => (number(first)?, number(last)?),
                None => (number(item)?, number(item)?),
            };
            if first == 0 || first > last {
                return Err(format!(
                    "`{item}` is not a range of frames A-B with 1 ≤ A ≤ B"
                ));
            }
            Ok((first, last))
        };
        text.split(',')
            .map(range)
            .collect::<Result<Vec<_>, _>>()
            .map(FrameRanges)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_parse_and_print_back() {
        let ranges: FrameRanges = "3-5,9, 12-12".parse().unwrap();
        assert_eq!(ranges, FrameRanges(vec![(3, 5), (9, 9), (12, 12)]));
        assert_eq!(ranges.to_string(), "3-5,9,12");
        assert_eq!(ranges.frames(12), Ok(vec![3, 4, 5, 9, 12]));
        assert_eq!(ranges.frames(10), Err((12, 12)));
        for bad in ["0-3", "5-2", "a-b", "", "3-", "1,,2", "4294967296"] {
            assert!(bad.parse::<FrameRanges>().is_err(), "{bad}");
        }
    }

    #[test]
    fn covering_merges_runs() {
        let ranges = FrameRanges::covering(&[9, 3, 4, 5, 5, 12, 11, u32::MAX]);
        assert_eq!(ranges.to_string(), format!("3-5,9,11-12,{}", u32::MAX));
        assert!(FrameRanges::covering(&[]).is_empty());
        assert_eq!(FrameRanges::covering(&[1, 2, 3]), FrameRanges::range(1, 3));
    }

    #[test]
    fn overlapping_ranges_give_each_frame_once() {
        let ranges: FrameRanges = "1-4,3-6,2".parse().unwrap();
        assert_eq!(ranges.frames(6), Ok(vec![1, 2, 3, 4, 5, 6]));
    }
}
