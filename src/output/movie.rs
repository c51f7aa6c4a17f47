//! Movies from PNG frame sequences: H.264 MP4 (yuv420p) through the
//! system's `ffmpeg` when it is on PATH (looked up at run time), otherwise
//! an animated GIF written by the image crate.
//!
//! Install ffmpeg with `apt-get install ffmpeg` (Debian, Ubuntu) or your
//! system's package manager.

use super::write_atomically;
use image::codecs::gif::{GifEncoder, Repeat};
use image::{Delay, Frame};
use std::fs::File;
use std::io::{self, BufWriter};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The note shown when a GIF was written instead of an MP4.
pub const NO_FFMPEG_NOTE: &str = "ffmpeg is not on PATH, so the movies are animated GIFs; install ffmpeg (apt-get install ffmpeg) for MP4";

/// A PNG sequence: `pattern` (with one `%0Nd`) numbered `first..=last`.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameSequence {
    /// The printf-style pattern ffmpeg reads.
    pub pattern: PathBuf,
    /// The first frame number.
    pub first: u32,
    /// The last frame number.
    pub last: u32,
    /// Frames per second.
    pub fps: f32,
}

impl FrameSequence {
    /// The path of frame `frame`: the pattern with its `%0Nd` filled in.
    pub fn frame_path(&self, frame: u32) -> PathBuf {
        let pattern = self.pattern.to_string_lossy();
        let Some(start) = pattern.find("%0") else {
            return self.pattern.clone();
        };
        let rest = &pattern[start + 2..];
        let digits_end = rest.find('d').unwrap_or(0);
        let width: usize = rest[..digits_end].parse().unwrap_or(0);
        let number = format!("{frame:0width$}");
        PathBuf::from(format!(
            "{}{number}{}",
            &pattern[..start],
            &rest[digits_end + 1..]
        ))
    }
}

/// The first executable called `name` in the directories of PATH.
pub fn find_program(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|dir| dir.join(name))
        .find(|candidate| is_executable(candidate))
}

#[cfg(unix)]
fn is_executable(path: &Path) -> bool {
    use std::os::unix::fs::PermissionsExt;
    path.metadata()
        .is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
}

#[cfg(not(unix))]
fn is_executable(path: &Path) -> bool {
    path.is_file()
}

/// Encode `frames` as an MP4 at `stem`.mp4 with `ffmpeg`, or as a GIF at
/// `stem`.gif when `ffmpeg` is None. Returns the file written.
pub fn encode(frames: &FrameSequence, ffmpeg: Option<&Path>, stem: &Path) -> io::Result<PathBuf> {
    match ffmpeg {
        Some(ffmpeg) => {
            let path = stem.with_extension("mp4");
            write_atomically(&path, |temporary| mp4(ffmpeg, frames, temporary))?;
            Ok(path)
        }
        None => {
            let path = stem.with_extension("gif");
            write_atomically(&path, |temporary| gif(frames, temporary))?;
            Ok(path)
        }
    }
}

/// H.264, yuv420p (what every player plays), sides padded to even numbers
/// (yuv420p needs them), the timeline's frame rate.
fn mp4(ffmpeg: &Path, frames: &FrameSequence, out: &Path) -> io::Result<()> {
    let count = frames.last - frames.first + 1;
    let output = Command::new(ffmpeg)
        .args(["-y", "-hide_banner", "-loglevel", "error", "-framerate"])
        .arg(frames.fps.to_string())
        .arg("-start_number")
        .arg(frames.first.to_string())
        .arg("-i")
        .arg(&frames.pattern)
        .arg("-frames:v")
        .arg(count.to_string())
        .args([
            "-c:v", "libx264", "-preset", "veryfast", "-pix_fmt", "yuv420p", "-crf", "18",
        ])
        .args(["-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2"])
        .args(["-movflags", "+faststart", "-f", "mp4"])
        .arg(out)
        .stdin(std::process::Stdio::null())
        .output()?;
    if !output.status.success() {
        let stderr = String::from_utf8_lossy(&output.stderr);
        return Err(io::Error::other(format!(
            "ffmpeg failed ({}): {}",
            output.status,
            stderr.trim()
        )));
    }
    // ffmpeg can succeed and leave a movie cut short (a disk filling up):
    // the movie is renamed into place only once ffprobe counts its frames.
    match find_program("ffprobe") {
        Some(ffprobe) => match count_frames(&ffprobe, out)? {
            found if found == u64::from(count) => Ok(()),
            found => Err(io::Error::other(format!(
                "ffprobe counts {found} frames in the movie ffmpeg wrote, not {count}"
            ))),
        },
        None => Ok(()),
    }
}

/// The video frames of the movie at `path`, counted by `ffprobe` (which
/// decodes them: a movie cut short is an error or a lower count).
pub fn count_frames(ffprobe: &Path, path: &Path) -> io::Result<u64> {
    let output = Command::new(ffprobe)
        .args(["-v", "error", "-count_frames", "-select_streams", "v:0"])
        .args(["-show_entries", "stream=nb_read_frames", "-of", "csv=p=0"])
        .arg(path)
        .stdin(std::process::Stdio::null())
        .output()?;
    let text = String::from_utf8_lossy(&output.stdout);
    match (output.status.success(), text.trim().parse()) {
        (true, Ok(count)) => Ok(count),
        _ => Err(io::Error::other(format!(
            "ffprobe cannot read the movie: {}",
            String::from_utf8_lossy(&output.stderr).trim()
        ))),
    }
}

/// The frames of the GIF at `path`, decoded (a GIF cut short is an error).
pub fn count_gif_frames(path: &Path) -> io::Result<u64> {
    use image::AnimationDecoder;
    let file = io::BufReader::new(File::open(path)?);
    let decoder = image::codecs::gif::GifDecoder::new(file).map_err(io::Error::other)?;
    let mut count = 0;
    for frame in decoder.into_frames() {
        frame.map_err(io::Error::other)?;
        count += 1;
    }
    Ok(count)
}

/// An endlessly looping GIF; each frame lasts 1/fps s (GIF counts in 10 ms).
fn gif(frames: &FrameSequence, out: &Path) -> io::Result<()> {
    let file = BufWriter::new(File::create(out)?);
    let mut encoder = GifEncoder::new_with_speed(file, 10);
    encoder
        .set_repeat(Repeat::Infinite)
        .map_err(io::Error::other)?;
    // fps > 0 is validated; the clamp keeps a bad value from panicking.
    let seconds = (1.0 / frames.fps).clamp(0.01, 60.0);
    let delay = Delay::from_saturating_duration(std::time::Duration::from_secs_f32(seconds));
    for frame in frames.first..=frames.last {
        let image = image::open(frames.frame_path(frame)).map_err(io::Error::other)?;
        let frame = Frame::from_parts(image.to_rgba8(), 0, 0, delay);
        encoder.encode_frame(frame).map_err(io::Error::other)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_paths_fill_the_pattern() {
        let frames = FrameSequence {
            pattern: PathBuf::from("o/png/compare/fig7.%04d.png"),
            first: 1,
            last: 3,
            fps: 24.0,
        };
        assert_eq!(
            frames.frame_path(12),
            PathBuf::from("o/png/compare/fig7.0012.png")
        );
    }

    #[test]
    fn a_program_not_on_path_is_not_found() {
        assert_eq!(find_program("hilight-no-such-program-7f3a"), None);
    }
}
