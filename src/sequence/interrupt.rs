//! Ctrl-C and SIGTERM: the first asks the render to stop taking new frames
//! (the frames in flight are finished and written, the manifest records
//! what was done, and the command says how to resume); a second one ends
//! the process at once. Either way no file is left half-written under its
//! final name (see [`crate::output::write_atomically`]); a temporary file
//! left by the second is removed by the next render of that frame.
//!
//! The exit code follows the shell's convention, 128 + the signal's number:
//! 130 for SIGINT, 143 for SIGTERM (what a batch system that sent SIGTERM
//! expects to see, and can tell apart from a user's Ctrl-C).

use crate::error::Stop;
use std::sync::atomic::{AtomicI32, Ordering};

/// The first signal received (its number), 0 before any.
static RECEIVED: AtomicI32 = AtomicI32::new(0);

/// Route SIGINT and SIGTERM (Ctrl-C and `kill`; Ctrl-C and Ctrl-Break on
/// Windows) to a flag the render loop polls (`requested`). The binary calls it once; the library never
/// does, so that programs embedding it keep their own handlers.
#[cfg(unix)]
pub fn install() -> std::io::Result<()> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM])?;
    // The handler only wakes this thread, which may then print and exit.
    std::thread::Builder::new()
        .name("signals".into())
        .spawn(move || {
            for signal in signals.forever() {
                receive(Stop::from_signal(signal).unwrap_or_default());
            }
        })?;
    Ok(())
}

/// Route Ctrl-C and Ctrl-Break to [`requested`] (as [`Stop::Interrupt`]).
/// The binary calls it once; the library never does, so that programs
/// embedding it keep their own handlers.
#[cfg(not(unix))]
pub fn install() -> std::io::Result<()> {
    ctrlc::set_handler(|| receive(Stop::Interrupt)).map_err(std::io::Error::other)
}

/// The first signal is recorded and announced; a second ends the process.
fn receive(stop: Stop) {
    let first = RECEIVED.compare_exchange(0, stop.signal(), Ordering::SeqCst, Ordering::SeqCst);
    if first.is_err() {
        // The second signal: the user does not want to wait.
        std::process::exit(i32::from(stop.exit_code()));
    }
    eprintln!("\n{stop}: finishing the frames in flight (interrupt again to quit now)");
}

/// The signal that asked the render to stop, if one did.
pub fn requested() -> Option<Stop> {
    Stop::from_signal(RECEIVED.load(Ordering::SeqCst))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exit_codes_are_128_plus_the_signal() {
        for stop in [Stop::Interrupt, Stop::Terminate] {
            assert_eq!(i32::from(stop.exit_code()), 128 + stop.signal());
            assert_eq!(Stop::from_signal(stop.signal()), Some(stop));
        }
        assert_eq!(Stop::from_signal(0), None);
        assert_eq!(Stop::Terminate.to_string(), "SIGTERM");
    }
}
