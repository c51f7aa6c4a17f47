//! The CPU ray tracer: camera rays, intersections, shading of every model
//! from one hit.

pub mod camera;
pub mod ray;
pub mod render;
pub mod sampling;
pub mod shapes;
pub mod world;
