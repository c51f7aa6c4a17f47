//! The crate's error type and the exit codes it maps to, the only place
//! they are decided: bad input 2, an incomplete sequence 3, a signal
//! 128 + its number, anything else 1.

use crate::brdf::ParameterError;
use crate::output::chart::DrawError;
use crate::scene::TimelineError;
use crate::trace::build::BuildError;
use std::fmt;
use std::path::PathBuf;

/// Anything that stops a command.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The timeline could not be read or is invalid.
    #[error("{0}")]
    Timeline(#[from] TimelineError),
    /// A file the timeline names (OBJ, BPT, texture image) could not be
    /// read or used.
    #[error("{0}")]
    Geometry(#[from] BuildError),
    /// A model parameter is out of range or cannot be converted.
    #[error("{context}: {source}")]
    Parameter {
        /// Where the parameter comes from.
        context: String,
        /// What is wrong with it.
        source: ParameterError,
    },
    /// Bad input other than a timeline (a command-line value).
    #[error("{0}")]
    Input(String),
    /// A file could not be written or read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The system's error.
        source: std::io::Error,
    },
    /// An EXR file could not be written or read.
    #[error("{}: {source}", path.display())]
    Exr {
        /// The file.
        path: PathBuf,
        /// The exr crate's error.
        source: exr::error::Error,
    },
    /// A render stopped by Ctrl-C or SIGTERM before all its frames.
    #[error(
        "interrupted by {signal}: {done} frames written to {}; frames {left} were not \
         rendered. Run the same command with --resume to finish the sequence",
        dir.display()
    )]
    Interrupted {
        /// The signal that stopped it.
        signal: Stop,
        /// The output directory.
        dir: PathBuf,
        /// Frames written before the stop.
        done: usize,
        /// The frames not started.
        left: String,
    },
    /// A render stopped by Ctrl-C or SIGTERM once every frame was written,
    /// before its movies and viewer page were all made.
    #[error(
        "interrupted by {signal} after every frame was written to {}: the movies and the \
         viewer page were not all made. Run the same command with --resume to make them",
        dir.display()
    )]
    InterruptedFinishing {
        /// The signal that stopped it.
        signal: Stop,
        /// The output directory.
        dir: PathBuf,
    },
    /// Another render holds the output directory's lock.
    #[error("{0}")]
    Busy(String),
    /// `hilight verify` found the sequence incomplete.
    #[error("{0}")]
    Incomplete(String),
    /// A chart could not be drawn.
    #[error("{0}")]
    Draw(#[from] DrawError),
    /// A result hilight should never produce (a defect: please report it).
    #[error("internal error: {0}")]
    Internal(String),
    /// A PNG file could not be written or read.
    #[error("{}: {source}", path.display())]
    Image {
        /// The file.
        path: PathBuf,
        /// The image crate's error.
        source: image::ImageError,
    },
}

impl Error {
    /// 2 for bad input (the user's to fix), 3 for an incomplete sequence
    /// (`hilight verify`, `manifest merge`, a damaged manifest), 1 for a
    /// directory another render holds (retry later), 128 + the signal for an interrupted render (130
    /// for SIGINT, 143 for SIGTERM), 1 for anything else.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Timeline(_) | Error::Geometry(_) | Error::Parameter { .. } | Error::Input(_) => {
                2
            }
            Error::Incomplete(_) => 3,
            Error::Interrupted { signal, .. } | Error::InterruptedFinishing { signal, .. } => {
                signal.exit_code()
            }
            _ => 1,
        }
    }
}

/// An I/O error whose file is not known where it arose (inside
/// `output::write_atomically`); the caller names it (`sequence::with_path`).
impl From<std::io::Error> for Error {
    fn from(source: std::io::Error) -> Error {
        Error::Io {
            path: PathBuf::new(),
            source,
        }
    }
}

/// The signal that asked the render to stop.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Stop {
    /// SIGINT: Ctrl-C (on Windows also Ctrl-Break).
    #[default]
    Interrupt,
    /// SIGTERM: `kill`, or a batch system cancelling, preempting or timing
    /// out the job.
    Terminate,
}

impl Stop {
    /// The signal's number on POSIX systems.
    pub fn signal(self) -> i32 {
        match self {
            Stop::Interrupt => 2,
            Stop::Terminate => 15,
        }
    }

    /// The exit code of a command it stopped: 128 + the signal's number.
    pub fn exit_code(self) -> u8 {
        match self {
            Stop::Interrupt => 130,
            Stop::Terminate => 143,
        }
    }

    /// The stop a signal's number asks for, if it is one of them.
    pub fn from_signal(signal: i32) -> Option<Stop> {
        [Stop::Interrupt, Stop::Terminate]
            .into_iter()
            .find(|stop| stop.signal() == signal)
    }
}

impl fmt::Display for Stop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Stop::Interrupt => "SIGINT",
            Stop::Terminate => "SIGTERM",
        })
    }
}

/// The crate's result type.
pub type Result<T> = std::result::Result<T, Error>;
