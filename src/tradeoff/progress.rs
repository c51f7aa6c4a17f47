//! What `tradeoff` says while it measures, on stderr (stdout is the
//! table's): a bar when stderr is a terminal, otherwise plain lines that a
//! log keeps readable: one per configuration measured, and one per render
//! when [`QUIET_AT_MOST`] has passed without a line (the references take
//! seconds a frame).

use crate::words::count;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::cell::Cell;
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// The longest plain-line reporting stays silent while renders finish.
pub const QUIET_AT_MOST: Duration = Duration::from_secs(5);

/// The reporter of one measurement of `total` renders.
#[derive(Debug)]
pub struct Progress {
    how: How,
    total: u64,
    done: Cell<u64>,
    start: Instant,
    /// When the last plain line was written.
    last_line: Cell<Instant>,
}

#[derive(Debug)]
enum How {
    Silent,
    Bar(ProgressBar),
    Lines,
}

impl Progress {
    /// A reporter of `total` renders: silent unless `report`.
    pub fn new(report: bool, total: u64) -> Progress {
        let how = if !report {
            How::Silent
        } else if std::io::stderr().is_terminal() {
            How::Bar(bar(total))
        } else {
            How::Lines
        };
        Progress {
            how,
            total,
            done: Cell::new(0),
            start: Instant::now(),
            last_line: Cell::new(Instant::now()),
        }
    }

    /// One render of `what` is done.
    pub fn rendered(&self, what: &str) {
        self.done.set(self.done.get() + 1);
        match &self.how {
            How::Bar(bar) => {
                bar.set_message(what.to_string());
                bar.inc(1);
            }
            How::Lines if self.last_line.get().elapsed() >= QUIET_AT_MOST => self.line(what),
            How::Silent | How::Lines => {}
        }
    }

    /// A configuration is measured: `line` says what and how it did.
    pub fn measured(&self, line: &str) {
        self.line(line);
    }

    /// Write `line` with the count of renders done and the time so far.
    fn line(&self, line: &str) {
        self.last_line.set(Instant::now());
        let line = format!(
            "tradeoff: {line} ({} of {}, {:.1} s)",
            self.done.get(),
            count(self.total, "render"),
            self.start.elapsed().as_secs_f64()
        );
        match &self.how {
            How::Silent => {}
            How::Bar(bar) => bar.println(line),
            How::Lines => eprintln!("{line}"),
        }
    }

    /// The measurement is over: the bar goes.
    pub fn finish(&self) {
        if let How::Bar(bar) = &self.how {
            bar.finish_and_clear();
        }
    }
}

fn bar(total: u64) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
    let style = ProgressStyle::with_template(
        "{bar:40} {pos}/{len} renders  {elapsed} elapsed, {eta} left  {msg}",
    );
    if let Ok(style) = style {
        bar.set_style(style);
    }
    bar
}
