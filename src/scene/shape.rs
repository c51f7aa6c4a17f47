//! What an object is, as the timeline describes it: a quadric with its
//! transform baked into its parameters, or a mesh or patch set named by its
//! file and transform. Reading those files is the trace's build step
//! (`trace::build`), not the scene's.

use crate::math::transform::Transform;
use glam::Vec3;
use std::path::PathBuf;

/// An object's surface. The uv each shape gives a texture is documented
/// where it is intersected (`trace::shapes`).
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// The sphere `|p − center| = radius`.
    Sphere {
        /// Centre.
        center: Vec3,
        /// Radius; must be positive.
        radius: f32,
    },
    /// The infinite plane through `point` with normal `normal`, seen from
    /// either side.
    Plane {
        /// A point on the plane; the origin of its uv.
        point: Vec3,
        /// Unit normal.
        normal: Vec3,
    },
    /// The surface at distance `minor_radius` from the circle of radius
    /// `major_radius` about `axis` through `center`.
    Torus {
        /// Centre of the core circle.
        center: Vec3,
        /// Unit axis of symmetry.
        axis: Vec3,
        /// Radius of the core circle (≥ 0).
        major_radius: f32,
        /// Radius of the tube (> 0).
        minor_radius: f32,
    },
    /// A triangle mesh read from an OBJ file, shaded from both sides.
    Mesh {
        /// The OBJ file, as the timeline names it.
        file: PathBuf,
        /// Applied to the file's vertices and normals.
        transform: Transform,
    },
    /// Bicubic Bézier patches, shaded from both sides.
    Bezier {
        /// The built-in teapot or a BPT file.
        source: PatchSource,
        /// Applied to the control points.
        transform: Transform,
    },
}

impl Shape {
    /// Whether the surface is seen from both sides (the renderer turns its
    /// normal towards the eye): planes, meshes and patch sets, which need
    /// not be closed nor consistently oriented.
    pub fn two_sided(&self) -> bool {
        matches!(
            self,
            Shape::Plane { .. } | Shape::Mesh { .. } | Shape::Bezier { .. }
        )
    }
}

/// Where a patch set comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum PatchSource {
    /// The built-in Utah teapot.
    Teapot,
    /// A BPT file, as the timeline names it.
    File(PathBuf),
}
