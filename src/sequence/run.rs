//! Running a render's frames in parallel until all are done, one fails, or
//! a signal asks to stop ([`interrupt`]): after the first failure or the
//! signal no new frame is started, and the frames in flight are finished.

use super::progress::{Progress, Reporter};
use super::{frames::FrameRanges, interrupt};
use crate::error::{Error, Result};
use crate::film::Pool;
use rayon::prelude::*;
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// The least time between two checkpoints.
const CHECKPOINT_EVERY: Duration = Duration::from_millis(200);

/// A checkpoint costs at most this share of the render: the next waits
/// this many times as long as the last took (a manifest of many frames
/// takes longer to write).
const CHECKPOINT_SHARE: u32 = 20;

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
/// `progress` asks (no bar if `quiet`). Now and then, as frames finish,
/// `checkpoint(done)` is given every frame done so far (in the order they
/// finished), so that a process killed outright (SIGKILL, a node lost)
/// leaves a manifest of most of what it wrote: without one, a comparison
/// grid's frames cannot be told from another timeline's, and `--resume`
/// rendered them all again.
pub(super) fn run_frames<S: Send, T: Send>(
    todo: &[u32],
    (progress, quiet): (Progress, bool),
    init: impl Fn() -> S + Send + Sync,
    work: impl Fn(&mut S, u32) -> Result<T> + Send + Sync,
    checkpoint: impl Fn(&[T]) + Sync,
) -> Ran<T> {
    let progress = Reporter::new(progress, quiet, todo.len());
    let failed = AtomicBool::new(false);
    let pool = Pool::default();
    // The frames done: each one's place in `todo`, and what it returned.
    let done: Mutex<(Vec<usize>, Vec<T>)> = Mutex::new((Vec::new(), Vec::new()));
    // The first frame done is checkpointed at once.
    let next_checkpoint = Mutex::new(Instant::now());
    // None for a frame not started, else its failure if it failed.
    let results: Vec<Option<Option<Error>>> = (todo.par_iter().enumerate())
        .map(|(index, &frame)| {
            if interrupt::requested().is_some() || failed.load(Ordering::SeqCst) {
                return None;
            }
            let mut state = pool.take().unwrap_or_else(&init);
            let result = work(&mut state, frame);
            pool.give(state);
            failed.fetch_or(result.is_err(), Ordering::SeqCst);
            let value = match result {
                Ok(value) => value,
                Err(error) => return Some(Some(error)),
            };
            progress.finished(frame);
            let mut done = done.lock().expect("no thread panicked holding it");
            done.0.push(index);
            done.1.push(value);
            let mut next = next_checkpoint
                .lock()
                .expect("no thread panicked holding it");
            if Instant::now() >= *next {
                let started = Instant::now();
                checkpoint(&done.1);
                *next = Instant::now() + CHECKPOINT_EVERY.max(started.elapsed() * CHECKPOINT_SHARE);
            }
            Some(None)
        })
        .collect();
    progress.finish();
    let not_started = (todo.iter().zip(&results))
        .filter_map(|(frame, result)| result.is_none().then_some(*frame))
        .collect();
    let (indices, values) = done.into_inner().expect("no thread panicked holding it");
    let mut in_order: Vec<(usize, T)> = indices.into_iter().zip(values).collect();
    in_order.sort_unstable_by_key(|(index, _)| *index);
    Ran {
        done: in_order.into_iter().map(|(_, value)| value).collect(),
        error: results.into_iter().flatten().flatten().next(),
        not_started,
    }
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
