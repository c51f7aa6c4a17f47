//! The CPU ray tracer: camera rays, intersections, shading of every model
//! from one hit.

pub mod bezier;
pub mod build;
pub mod bvh;
pub mod camera;
pub mod mesh;
pub mod ray;
pub mod render;
pub mod sampling;
pub mod shapes;
pub mod texture;
pub mod triangle;
pub mod world;
