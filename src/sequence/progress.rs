//! How a render reports its frames as they finish (`--progress`): a bar for
//! a person at a terminal, or one JSON line a frame on stderr for a render
//! farm's manager (Deadline, OpenCue and Tractor plugins read progress from
//! a job's output this way; see docs/farm.md).

use super::progress_bar;
use indicatif::ProgressBar;
use std::io::Write;
use std::sync::Mutex;
use std::time::Instant;

/// How to report progress.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Progress {
    /// A progress bar on stderr, drawn only when stdout and stderr are both
    /// a terminal.
    #[default]
    Bar,
    /// One JSON line on stderr per finished frame: {"frame", "done",
    /// "total", "elapsed", "eta"}, seconds as numbers.
    Json,
    /// Nothing.
    None,
}

/// The reporter of one run of frames.
pub(super) enum Reporter {
    /// A bar (hidden where it would not be drawn).
    Bar(ProgressBar),
    /// JSON lines; the count of frames done so far, under the lock that
    /// also orders the lines.
    Json {
        start: Instant,
        total: usize,
        done: Mutex<usize>,
    },
}

impl Reporter {
    /// A reporter of `total` frames; `quiet` hides the bar (not the JSON
    /// lines, which were asked for by name).
    pub fn new(progress: Progress, quiet: bool, total: usize) -> Reporter {
        match progress {
            Progress::Json => Reporter::Json {
                start: Instant::now(),
                total,
                done: Mutex::new(0),
            },
            Progress::Bar | Progress::None => Reporter::Bar(progress_bar(
                total as u64,
                quiet || progress == Progress::None,
            )),
        }
    }

    /// `frame` is finished.
    pub fn finished(&self, frame: u32) {
        match self {
            Reporter::Bar(bar) => bar.inc(1),
            Reporter::Json { start, total, done } => {
                // A poisoned count is still a count: a panicking frame does not stop the others' lines.
                let mut done = done.lock().unwrap_or_else(|poison| poison.into_inner());
                *done += 1;
                let line = json_line(frame, *done, *total, start.elapsed().as_secs_f64());
                // Progress is advice: a closed stderr must not fail the render.
                let _ = writeln!(std::io::stderr().lock(), "{line}");
            }
        }
    }

    /// Every frame was run (or the run stopped).
    pub fn finish(&self) {
        if let Reporter::Bar(bar) = self {
            bar.finish_and_clear();
        }
    }
}

/// The line for `frame`, the `done`-th of `total` to finish, `elapsed`
/// seconds after the start: the time left estimated at the mean time a
/// frame so far, times in milliseconds' precision.
fn json_line(frame: u32, done: usize, total: usize, elapsed: f64) -> String {
    let eta = elapsed / done as f64 * (total - done.min(total)) as f64;
    let seconds = |s: f64| (s * 1000.0).round() / 1000.0;
    serde_json::json!({
        "frame": frame,
        "done": done,
        "total": total,
        "elapsed": seconds(elapsed),
        "eta": seconds(eta),
    })
    .to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_is_one_json_object_with_the_time_left() {
        let line = json_line(7, 2, 8, 1.5);
        assert!(!line.contains('\n'));
        let value: serde_json::Value = serde_json::from_str(&line).unwrap();
        assert_eq!(value["frame"], 7);
        assert_eq!(value["done"], 2);
        assert_eq!(value["total"], 8);
        assert_eq!(value["elapsed"], 1.5);
        // 0.75 s a frame so far, 6 frames left.
        assert_eq!(value["eta"], 4.5);
        assert!(json_line(1, 8, 8, 3.0).contains("\"eta\":0.0"));
    }
}
