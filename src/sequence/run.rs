//! Running a render's frames in parallel until all are done, one fails, or
//! a signal asks to stop ([`interrupt`]): after the first failure or the
//! signal no new frame is started, and the frames in flight are finished.

use super::progress::{Progress, Reporter};
use super::{frames::FrameRanges, interrupt};
use crate::error::{Error, Result};
use crate::film::Pool;
use rayon::prelude::*;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

/// What running the frames left.
pub(super) struct Ran<T> {
    /// What each frame done returned, in the order of the frames given.
    pub done: Vec<T>,
    /// The first failure.
    pub error: Option<Error>,
    /// The frames never started (after a failure or a signal).
    pub not_started: Vec<u32>,
}

/// Run `work(state, frame)` for every frame of `todo` on the rayon pool,
/// each frame with a `state` (its framebuffers) that an earlier frame gave
/// back, or a new one from `init`, reporting each finished frame as
/// `progress` asks (no bar if `quiet`).
pub(super) fn run_frames<S: Send, T: Send>(
    todo: &[u32],
    (progress, quiet): (Progress, bool),
    init: impl Fn() -> S + Send + Sync,
    work: impl Fn(&mut S, u32) -> Result<T> + Send + Sync,
) -> Ran<T> {
    let progress = Reporter::new(progress, quiet, todo.len());
    let failed = AtomicBool::new(false);
    let pool = Pool::default();
    let results: Vec<Option<Result<T>>> = todo
        .par_iter()
        .map(|&frame| {
            if interrupt::requested().is_some() || failed.load(Ordering::SeqCst) {
                return None;
            }
            let mut state = pool.take().unwrap_or_else(&init);
            let result = work(&mut state, frame);
            pool.give(state);
            failed.fetch_or(result.is_err(), Ordering::SeqCst);
            if result.is_ok() {
                progress.finished(frame);
            }
            Some(result)
        })
        .collect();
    progress.finish();
    let not_started = (todo.iter().zip(&results))
        .filter_map(|(frame, result)| result.is_none().then_some(*frame))
        .collect();
    let mut ran = Ran {
        done: Vec::new(),
        error: None,
        not_started,
    };
    for result in results.into_iter().flatten() {
        match result {
            Ok(value) => ran.done.push(value),
            Err(error) => {
                ran.error.get_or_insert(error);
            }
        }
    }
    ran
}

impl<T> Ran<T> {
    /// The render's outcome once its manifests were written (`manifests`
    /// says how that went): the first frame's failure, else the manifests',
    /// else [`Error::Interrupted`] if frames were not started, else Ok. A
    /// failed frame's error comes first: a full disk, say, fails the frame
    /// and then the manifest, and the frame's file is the one to name.
    pub fn outcome(&mut self, dir: &Path, manifests: Result<()>) -> Result<()> {
        if let Some(error) = self.error.take() {
            return Err(error);
        }
        manifests?;
        if self.not_started.is_empty() {
            return Ok(());
        }
        Err(Error::Interrupted {
            signal: interrupt::requested().unwrap_or_default(),
            dir: dir.to_path_buf(),
            done: self.done.len(),
            left: FrameRanges::covering(&self.not_started).to_string(),
        })
    }
}
