//! The CPU ray tracer: camera rays, intersections, shading of every model
//! from one hit.

mod band;
pub mod bezier;
pub(crate) mod build;
mod bvh;
mod camera;
mod footprint;
mod kernel;
mod mesh;
mod obj_faces;
mod ray;
pub(crate) mod sampling;
mod shapes;
mod texture;
mod triangle;
mod world;

pub use band::{BAND_ROWS, Band};
pub use build::{BuildError, Geometry, build};
pub use kernel::Renderer;
pub use mesh::{Mesh, MeshError};
pub use ray::{Hit, Ray};
pub use shapes::{Shape, sphere_candidate};
pub use triangle::Triangles;
