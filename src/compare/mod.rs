//! Comparison frames: every model of every variant side by side in a
//! labelled grid, with an optional false-colour difference of two models
//! and its scale bar, and the contact sheet of a few frames. `plan.rs`
//! decides the cells, `grid.rs` lays them out and `draw.rs` draws them.
//!
//! Every cell goes through the same [`crate::film::ToneMap`], so that cells
//! compare; the difference is taken on the linear values.

mod draw;
mod grid;
mod plan;

pub use draw::{
    difference_image, difference_values, false_colour, frame_title, model_image, overlay_inset,
};
pub use grid::{FOOTER_HEIGHT, GAP, LABEL_HEIGHT, TITLE_HEIGHT};
pub use plan::{Cell, CellSource, ComparePlan};
