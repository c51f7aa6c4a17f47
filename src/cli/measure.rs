//! The flags of the commands that measure: `bench` and `tradeoff`.

use clap::Args;
use clap::builder::TypedValueParser;
use hilight::tradeoff::FrameRun;
use std::path::PathBuf;

/// The most runs `bench` and `tradeoff` take: each run's timing is kept.
pub const MAX_RUNS: u32 = 1000;

/// `hilight bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// The timeline (JSON), e.g. sequences/bench-orbit.json.
    pub timeline: PathBuf,
    /// How many times to render all frames (the median is reported), 1 to 1000.
    #[arg(long, default_value_t = 5,
          value_parser = clap::value_parser!(u32).range(1..=MAX_RUNS as i64).map(|runs| runs as usize))]
    pub runs: usize,
    /// Time only N frames, spread evenly over the timeline (first and last
    /// included).
    #[arg(long, value_name = "N")]
    pub frames: Option<u32>,
    /// Square resolutions to time instead of the timeline's, e.g.
    /// 256,512,1024,2048: one row of a cost-growth table each.
    #[arg(long, value_delimiter = ',', value_name = "N,..")]
    pub size: Vec<u32>,
    /// Samples per pixel to time instead of the timeline's, e.g. 1,4,16,64.
    #[arg(long, value_delimiter = ',', value_name = "N,..")]
    pub samples: Vec<u32>,
    /// Numbers of models to time, e.g. 1,2,4,6: the timeline's first ones,
    /// extended by those of lambert, phong, blinn-phong, torrance-sparrow,
    /// torrance-sparrow-d1, torrance-sparrow-d2 and the three with Schlick's
    /// Fresnel that it lacks. With several lists, every combination.
    #[arg(long, value_delimiter = ',', value_name = "N,..")]
    pub models: Vec<usize>,
    /// Trace the primary visibility every frame, even where the plan would
    /// trace it once for the sequence (the uncached path, for comparison).
    #[arg(long)]
    pub per_frame: bool,
}

/// `hilight tradeoff`.
#[derive(Debug, Args)]
pub struct TradeoffArgs {
    /// The timeline (JSON), e.g. sequences/bench-orbit.json.
    pub timeline: PathBuf,
    /// The frame to measure (1-based); the middle frame by default.
    #[arg(long, value_name = "N", conflicts_with = "frames")]
    pub frame: Option<u32>,
    /// Measure a run of consecutive frames instead, e.g. 1-24: each frame
    /// against the reference, and the flicker of the frame-to-frame changes.
    #[arg(long, value_name = "A-B")]
    pub frames: Option<FrameRun>,
    /// Write tradeoff.md, tradeoff.csv and tradeoff.png into DIR instead of
    /// out/tradeoff/NAME.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// How many times to render each configuration a frame (the median is
    /// reported), 1 to 1000.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=MAX_RUNS as i64))]
    pub runs: u32,
}
