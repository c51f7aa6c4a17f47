//! Reading the files hilight is given (timelines, OBJ and BPT files,
//! texture images, manifests): regular files only, each kind with a size
//! limit, so that a timeline naming `/dev/zero`, `/dev/urandom` or a FIFO
//! gets an error naming the file instead of filling memory or blocking for
//! ever. The limits are documented in `docs/limits.md`.

use std::fs::File;
use std::io::{self, Read};
use std::path::{Path, PathBuf};

/// The largest timeline file: 16 MiB (the largest shipped one is 8 KB).
pub const TIMELINE_LIMIT: u64 = 16 << 20;
/// The largest manifest: 256 MiB (100,000 frames of a comparison timeline
/// with many variants take about 100 MB).
pub const MANIFEST_LIMIT: u64 = 256 << 20;
/// The largest OBJ file: 1 GiB.
pub const OBJ_LIMIT: u64 = 1 << 30;
/// The largest BPT file: 64 MiB (over 300,000 patches).
pub const BPT_LIMIT: u64 = 64 << 20;
/// The largest texture image file: 256 MiB.
pub const IMAGE_FILE_LIMIT: u64 = 256 << 20;
/// The largest decoded texture image: 8192 pixels a side, and at most 512
/// MiB for the decoder's buffers.
pub const IMAGE_SIDE_LIMIT: u32 = 8192;
/// See [`IMAGE_SIDE_LIMIT`].
pub const IMAGE_DECODE_LIMIT: u64 = 512 << 20;

/// Why a file was not read.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// Not a regular file: a directory, device, FIFO or socket.
    #[error("{} is not a regular file (it is {kind}): give a file", path.display())]
    NotRegular {
        /// The file.
        path: PathBuf,
        /// What it is instead.
        kind: &'static str,
    },
    /// Larger than its kind's limit.
    #[error("{} is larger than the limit of {} MiB for {what}", path.display(), limit >> 20)]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// What it was read as.
        what: &'static str,
        /// The limit, bytes.
        limit: u64,
    },
    /// The system refused to read it.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The system's error.
        source: io::Error,
    },
}

impl ReadError {
    /// Whether the file itself is the problem (the user's to fix), rather
    /// than the system failing to read it.
    pub fn is_bad_input(&self) -> bool {
        !matches!(self, ReadError::Io { .. })
    }
}

/// The bytes of the regular file at `path` (`what` says what it is, for
/// the message), at most `limit` of them.
pub fn read_bounded(path: &Path, limit: u64, what: &'static str) -> Result<Vec<u8>, ReadError> {
    let io_error = |source| ReadError::Io {
        path: path.to_path_buf(),
        source,
    };
    // Checked before opening: opening a FIFO blocks until a writer comes.
    let kind = std::fs::metadata(path).map_err(io_error)?.file_type();
    if !kind.is_file() {
        return Err(ReadError::NotRegular {
            path: path.to_path_buf(),
            kind: describe(&kind),
        });
    }
    let file = File::open(path).map_err(io_error)?;
    read_limited(file, path, limit, what)
}

/// At most `limit` bytes of `reader` (`path` names it in messages).
fn read_limited(
    reader: impl Read,
    path: &Path,
    limit: u64,
    what: &'static str,
) -> Result<Vec<u8>, ReadError> {
    let mut bytes = Vec::new();
    // One byte past the limit tells a file at the limit from a larger one,
    // and a file that grows while it is read is bounded all the same.
    reader
        .take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(|source| ReadError::Io {
            path: path.to_path_buf(),
            source,
        })?;
    if bytes.len() as u64 > limit {
        return Err(ReadError::TooLarge {
            path: path.to_path_buf(),
            what,
            limit,
        });
    }
    Ok(bytes)
}

/// Whether `path` is `-`, which names the standard input on the command line.
pub fn is_stdin(path: &Path) -> bool {
    path == Path::new("-")
}

/// [`read_text`] of the file at `path`, or of the standard input for `-`
/// (bounded the same way, and named "the standard input" in messages).
pub fn read_text_or_stdin(
    path: &Path,
    limit: u64,
    what: &'static str,
) -> Result<String, ReadError> {
    if !is_stdin(path) {
        return read_text(path, limit, what);
    }
    let name = Path::new("the standard input");
    let bytes = read_limited(io::stdin().lock(), name, limit, what)?;
    utf8(bytes, name)
}

/// [`read_bounded`] as UTF-8 text.
pub fn read_text(path: &Path, limit: u64, what: &'static str) -> Result<String, ReadError> {
    utf8(read_bounded(path, limit, what)?, path)
}

fn utf8(bytes: Vec<u8>, path: &Path) -> Result<String, ReadError> {
    String::from_utf8(bytes).map_err(|e| ReadError::Io {
        path: path.to_path_buf(),
        source: io::Error::new(io::ErrorKind::InvalidData, e),
    })
}

fn describe(kind: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_fifo() {
            return "a FIFO";
        }
        if kind.is_char_device() || kind.is_block_device() {
            return "a device";
        }
        if kind.is_socket() {
            return "a socket";
        }
    }
    if kind.is_dir() {
        "a directory"
    } else {
        "not a file"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_at_the_limit_are_read_and_larger_ones_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("f");
        std::fs::write(&path, b"12345").unwrap();
        assert_eq!(read_bounded(&path, 5, "test").unwrap(), b"12345");
        let error = read_bounded(&path, 4, "test").unwrap_err();
        assert!(
            matches!(error, ReadError::TooLarge { limit: 4, .. }),
            "{error}"
        );
        let error = read_bounded(dir.path(), 5, "test").unwrap_err();
        assert!(error.to_string().contains("a directory"), "{error}");
        assert!(error.is_bad_input());
    }

    #[cfg(unix)]
    #[test]
    fn devices_are_refused() {
        let error = read_bounded(Path::new("/dev/zero"), 5, "test").unwrap_err();
        assert!(error.to_string().contains("a device"), "{error}");
    }
}
