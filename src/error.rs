//! The crate's error type and the exit codes it maps to.

use crate::brdf::ParameterError;
use crate::scene::TimelineError;
use std::path::PathBuf;

/// Anything that stops a command.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The timeline could not be read or is invalid.
    #[error("{0}")]
    Timeline(#[from] TimelineError),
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
    /// 2 for bad input (the user's to fix), 1 for anything else.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Timeline(_) | Error::Parameter { .. } | Error::Input(_) => 2,
            _ => 1,
        }
    }
}

/// The crate's result type.
pub type Result<T> = std::result::Result<T, Error>;
