//! The build step: a scene's descriptions turned into the geometry the
//! kernels intersect. The OBJ, BPT and image files a timeline names are read
//! here (each bounded, `crate::input`), meshes and patch sets are
//! transformed, tessellated and given their BVHs, once per sequence. The
//! scene itself reads only the timeline, so `verify` and `movie` never open
//! these files. A relative path is read from the timeline's directory
//! ([`Scene::resolve`]).

use super::bezier::{PatchSurface, load_patches};
use super::mesh::Mesh;
use super::shapes::Shape;
use super::texture::{Image, Pattern, Texture};
use crate::scene::{self, Scene};
use std::fmt;
use std::sync::Arc;

/// A scene's objects as geometry, in the scene's order.
#[derive(Clone, Debug)]
pub struct Geometry {
    shapes: Vec<Shape>,
    textures: Vec<Option<Texture>>,
}

impl Geometry {
    /// The shapes, one per object.
    pub fn shapes(&self) -> &[Shape] {
        &self.shapes
    }

    /// Object `object`'s roughness texture, if it has one.
    pub fn texture(&self, object: usize) -> Option<&Texture> {
        self.textures.get(object).and_then(Option::as_ref)
    }

    /// The triangles the meshes and patch sets were tessellated into.
    pub fn triangle_count(&self) -> usize {
        (self.shapes.iter())
            .map(|shape| match shape {
                Shape::Mesh { mesh } => mesh.triangle_count(),
                Shape::Bezier { surface } => surface.triangle_count(),
                _ => 0,
            })
            .sum()
    }
}

/// Files a timeline names that could not be read or used, each with its key.
#[derive(Debug, thiserror::Error)]
pub struct BuildError {
    /// (key, what is wrong), in the order of the objects.
    pub errors: Vec<(String, String)>,
}

impl fmt::Display for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (index, (key, message)) in self.errors.iter().enumerate() {
            if index > 0 {
                f.write_str("\n")?;
            }
            write!(f, "{key}: {message}")?;
        }
        Ok(())
    }
}

/// The geometry of every object of `scene`; every file that fails is
/// reported, not only the first.
pub fn build(scene: &Scene) -> Result<Geometry, BuildError> {
    let mut errors = Vec::new();
    let mut shapes = Vec::with_capacity(scene.objects.len());
    let mut textures = Vec::with_capacity(scene.objects.len());
    for (index, object) in scene.objects.iter().enumerate() {
        let at = |key: &str| format!("objects[{index}].{key}");
        match shape(scene, &object.shape) {
            Ok(shape) => shapes.push(shape),
            Err((key, message)) => errors.push((at(key), message)),
        }
        match (object.roughness_texture.as_ref())
            .map(|t| texture(scene, t))
            .transpose()
        {
            Ok(texture) => textures.push(texture),
            Err(message) => {
                errors.push((at("material.roughness_texture.file"), message));
            }
        }
    }
    if errors.is_empty() {
        Ok(Geometry { shapes, textures })
    } else {
        Err(BuildError { errors })
    }
}

/// One object's geometry, or the key of the file that failed and why.
fn shape(scene: &Scene, shape: &scene::Shape) -> Result<Shape, (&'static str, String)> {
    Ok(match shape {
        &scene::Shape::Sphere { center, radius } => Shape::Sphere { center, radius },
        &scene::Shape::Plane { point, normal } => Shape::Plane { point, normal },
        &scene::Shape::Torus {
            center,
            axis,
            major_radius,
            minor_radius,
        } => Shape::Torus {
            center,
            axis,
            major_radius,
            minor_radius,
        },
        scene::Shape::Mesh { file, transform } => Shape::Mesh {
            mesh: Arc::new(
                Mesh::load(&scene.resolve(file), transform).map_err(|e| ("file", e.to_string()))?,
            ),
        },
        scene::Shape::Bezier { source, transform } => {
            let (key, source) = match source {
                scene::PatchSource::Teapot => ("builtin", scene::PatchSource::Teapot),
                scene::PatchSource::File(file) => {
                    ("file", scene::PatchSource::File(scene.resolve(file)))
                }
            };
            let patches = load_patches(&source).map_err(|e| (key, e.0))?;
            Shape::Bezier {
                surface: Arc::new(PatchSurface::new(&patches, transform)),
            }
        }
    })
}

/// A roughness texture with its image read, if it has one.
fn texture(scene: &Scene, texture: &scene::Texture) -> Result<Texture, String> {
    let pattern = match &texture.pattern {
        scene::Pattern::Checker => Pattern::Checker,
        scene::Pattern::Stripes => Pattern::Stripes,
        scene::Pattern::Rings => Pattern::Rings,
        scene::Pattern::Noise => Pattern::Noise,
        scene::Pattern::Image { file } => {
            Pattern::Image(Arc::new(Image::load(&scene.resolve(file))?))
        }
    };
    Ok(Texture {
        pattern,
        scale: texture.scale,
    })
}
