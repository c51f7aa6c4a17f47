//! Comparison frames: every model of every variant side by side in a
//! labelled grid, with an optional false-colour difference of two models
//! and its scale bar, and the contact sheet of a few frames. [`plan`]
//! decides the cells, [`grid`] lays them out and [`draw`] draws them.
//!
//! Every cell goes through the same [`crate::film::ToneMap`], so that cells
//! compare; the difference is taken on the linear values.

pub mod draw;
pub mod grid;
pub mod plan;

pub use draw::{
    difference_image, difference_values, false_colour, frame_title, model_image, overlay_inset,
};
pub use plan::{Cell, CellSource, ComparePlan};
