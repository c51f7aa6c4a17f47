//! Inspection of the reflection models: one evaluation with its factors
//! ([`eval`], `hilight eval`) and the light reflected in the plane of
//! incidence, the paper's Figures 5 and 6 ([`lobe`] as data, `output/lobe_plot.rs` as a
//! picture, `hilight lobe`).
//!
//! Everything is computed by [`crate::brdf`], in f32, exactly as the renderer
//! does; this module only chooses the vectors and formats the results.

pub mod eval;
pub mod lobe;
pub mod sweep;
