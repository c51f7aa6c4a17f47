//! hilight: movies of light reflection, after J. F. Blinn, "Models of Light
//! Reflection for Computer Synthesized Pictures" (SIGGRAPH 1977).
//!
//! Data flows one way: a timeline (JSON) is parsed and validated into a
//! [`scene::Scene`]; [`plan`] resolves the models once per sequence and
//! snapshots each frame; [`trace`] shades every model from one hit per
//! sample into [`film::Framebuffers`]; [`output`] writes EXR, PNG and the
//! manifest; [`sequence`] runs the frames in parallel (resumable, in
//! shards); [`verify`] checks a rendered sequence for completeness.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod bench;
pub mod brdf;
pub mod compare;
pub mod error;
pub mod film;
pub mod input;
pub mod inspect;
pub mod math;
pub mod output;
pub mod plan;
pub mod scene;
pub mod sequence;
pub mod serve;
pub mod trace;
pub mod tradeoff;
pub mod verify;
pub mod words;

pub use error::{Error, Result};
