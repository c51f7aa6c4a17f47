//! A roughness texture as the timeline describes it (Blinn 1977, Figure 8):
//! a pattern, or an image named by its file, repeated `scale` times per
//! unit of uv. What t(u, v) each pattern gives, and reading the image, is
//! `trace::texture`'s.

use std::path::PathBuf;

/// The pattern of a texture.
#[derive(Clone, Debug, PartialEq)]
pub enum Pattern {
    /// Alternate squares.
    Checker,
    /// Soft stripes across u.
    Stripes,
    /// Soft rings about the uv centre.
    Rings,
    /// Value noise.
    Noise,
    /// A picture's grey level.
    Image {
        /// The file, as the timeline names it.
        file: PathBuf,
    },
}

impl Pattern {
    /// The timeline names of the patterns.
    pub const NAMES: [&str; 5] = ["checker", "stripes", "rings", "noise", "image"];

    /// The timeline name of the pattern.
    pub fn name(&self) -> &'static str {
        match self {
            Pattern::Checker => "checker",
            Pattern::Stripes => "stripes",
            Pattern::Rings => "rings",
            Pattern::Noise => "noise",
            Pattern::Image { .. } => "image",
        }
    }
}

/// A roughness texture: a pattern repeated `scale` times per unit of uv.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    /// What t looks like.
    pub pattern: Pattern,
    /// Repeats per unit of u and v (> 0).
    pub scale: f32,
}
