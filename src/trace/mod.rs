//! The CPU ray tracer: camera rays, intersections, shading of every model
//! from one hit.

mod band;
pub mod bezier;
pub mod build;
pub mod bvh;
pub mod camera;
pub mod kernel;
pub mod mesh;
pub mod ray;
pub mod sampling;
pub mod shapes;
pub mod texture;
pub mod triangle;
pub mod world;

pub use band::{BAND_ROWS, Band};
pub use kernel::Renderer;
