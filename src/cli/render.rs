//! The flags of the commands that render and look after a render:
//! `render`, `check`, `verify`, `manifest`, `movie` and `view`.

use clap::{Args, Subcommand};
use hilight::sequence::FrameRanges;
use hilight::sequence::Progress;
use hilight::sequence::RenderOptions;
use hilight::sequence::{Shard, ShardMode};
use std::path::PathBuf;

/// `hilight render`.
#[derive(Debug, Default, Args)]
pub struct RenderArgs {
    /// The timeline (JSON), `-` for the standard input; without it, the
    /// embedded default sequence.
    pub timeline: Option<PathBuf>,
    /// Write into DIR instead of the timeline's `output.dir`.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Render only these frames (1-based): A-B, A, or a comma-separated
    /// list of them (3-5,9), as `hilight verify` prints.
    #[arg(long, value_name = "A-B,...")]
    pub frames: Option<FrameRanges>,
    /// No progress bar and no summary line.
    #[arg(long)]
    pub quiet: bool,
    /// How to report finished frames: a bar on a terminal, one JSON line
    /// a frame on stderr ({"frame","done","total","elapsed","eta"}) for a
    /// render farm's manager, or nothing.
    #[arg(long, value_name = "HOW", default_value = "bar")]
    pub progress: Progress,
    /// Render only shard K of N (1 ≤ K ≤ N) of the frames, for N processes
    /// sharing a sequence; writes manifest.shard-K-of-N.json.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<Shard>,
    /// How --shard deals out the frames.
    #[arg(
        long,
        value_name = "MODE",
        default_value = "interleaved",
        requires = "shard"
    )]
    pub shard_mode: ShardMode,
    /// Skip the frames already complete in the output directory and made
    /// from this timeline; render the missing ones.
    #[arg(long)]
    pub resume: bool,
    /// Render even into a directory holding another timeline's frames,
    /// replacing them.
    #[arg(long)]
    pub force: bool,
    /// Print which specialisations the scene got (kernel, shadow rays,
    /// hoisted terms) and why, before rendering.
    #[arg(long)]
    pub explain: bool,
}

impl RenderArgs {
    /// The render options these flags ask for.
    pub fn options(&self) -> RenderOptions {
        RenderOptions {
            out: self.out.clone(),
            frames: self.frames.clone(),
            quiet: self.quiet,
            progress: self.progress,
            shard: self.shard.map(|shard| Shard {
                mode: self.shard_mode,
                ..shard
            }),
            resume: self.resume,
            force: self.force,
        }
    }
}

/// `hilight verify`.
#[derive(Debug, Args)]
pub struct VerifyArgs {
    /// The output directory of a render (or of all its shards).
    pub dir: PathBuf,
    /// The timeline; without it, the one recorded in the directory's manifest.
    #[arg(long, value_name = "FILE")]
    pub timeline: Option<PathBuf>,
}

/// `hilight manifest`.
#[derive(Debug, Args)]
pub struct ManifestArgs {
    /// What to do with the manifests.
    #[command(subcommand)]
    pub action: ManifestAction,
}

/// `hilight manifest ...`.
#[derive(Debug, Subcommand)]
pub enum ManifestAction {
    /// Join the shard manifests (manifest.shard-K-of-N.json) of DIR into
    /// DIR/manifest.json.
    Merge {
        /// The output directory the shards rendered into.
        dir: PathBuf,
    },
}

/// `hilight check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The timeline (JSON); `-` reads it from the standard input.
    pub timeline: PathBuf,
}

/// `hilight movie`.
#[derive(Debug, Args)]
pub struct MovieArgs {
    /// The output directory of a render.
    pub dir: PathBuf,
}

/// `hilight view`.
#[derive(Debug, Args)]
pub struct ViewArgs {
    /// The output directory of a render (it holds index.html).
    pub dir: PathBuf,
    /// The port on 127.0.0.1; 0 picks a free one.
    #[arg(long, default_value_t = 0)]
    pub port: u16,
}
