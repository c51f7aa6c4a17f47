//! Ctrl-C and SIGTERM: the first asks the render to stop taking new frames
//! (the frames in flight are finished and written, the manifest records
//! what was done, and the command says how to resume); a second one ends
//! the process at once. Either way no file is left half-written under its
//! final name (see [`crate::output::write_atomically`]); a temporary file
//! left by the second is removed by the next render of that frame.

use std::sync::atomic::{AtomicBool, Ordering};

/// The exit code of an interrupted command (128 + SIGINT, the shell's
/// convention).
pub const EXIT_INTERRUPTED: u8 = 130;

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// Route SIGINT and SIGTERM (Ctrl-C and `kill`; Ctrl-Break on Windows) to
/// [`requested`]. The binary calls it once; the library never does, so
/// that programs embedding it keep their own handlers.
pub fn install() -> Result<(), ctrlc::Error> {
    ctrlc::set_handler(|| {
        if REQUESTED.swap(true, Ordering::SeqCst) {
            // The second signal: the user does not want to wait.
            std::process::exit(i32::from(EXIT_INTERRUPTED));
        }
        eprintln!("\ninterrupted: finishing the frames in flight (interrupt again to quit now)");
    })
}

/// Whether a stop was asked for.
pub fn requested() -> bool {
    REQUESTED.load(Ordering::SeqCst)
}
