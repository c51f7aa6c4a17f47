//! Each distinct geometry of a render built once: the variants of a
//! comparison that change only materials, lights or models, and the
//! auto-exposure pass over every part at a smaller size, all intersect the
//! same objects, and reading, tessellating and building the BVHs of a mesh
//! or a patch set is most of a render's setup (the teapot: 160,000
//! triangles). The geometry shares its meshes and images behind `Arc`s, so
//! a part's copy costs no more than its object list.

use crate::error::Result;
use crate::scene::{Object, Scene, Shape, Texture};
use crate::trace::build::{Geometry, build};
use std::cell::RefCell;
use std::path::PathBuf;

/// What a scene's geometry is made from: the directory its relative files
/// are read from ([`Scene::resolve`]) and each object's shape and texture.
/// Two scenes with equal keys name the same files with the same transforms,
/// so they build the same geometry.
#[derive(Debug, PartialEq)]
struct Key {
    base_dir: PathBuf,
    objects: Vec<(Shape, Option<Texture>)>,
}

impl Key {
    fn of(scene: &Scene) -> Key {
        Key {
            base_dir: scene.base_dir.clone(),
            objects: (scene.objects.iter())
                .map(
                    |Object {
                         shape,
                         roughness_texture,
                         ..
                     }| { (shape.clone(), roughness_texture.clone()) },
                )
                .collect(),
        }
    }
}

/// The geometries of one render, each built the first time a scene asks.
#[derive(Debug, Default)]
pub(super) struct Geometries {
    built: RefCell<Vec<(Key, Geometry)>>,
}

impl Geometries {
    /// The geometry of `scene`'s objects: built now ([`build`]), or the one
    /// built earlier for a scene of the same objects.
    pub fn of(&self, scene: &Scene) -> Result<Geometry> {
        let key = Key::of(scene);
        if let Some((_, geometry)) = self.built.borrow().iter().find(|(k, _)| *k == key) {
            return Ok(geometry.clone());
        }
        let geometry = build(scene)?;
        self.built.borrow_mut().push((key, geometry.clone()));
        Ok(geometry)
    }

    /// How many geometries were built.
    #[cfg(test)]
    fn count(&self) -> usize {
        self.built.borrow().len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(objects: &str, models: &str) -> Scene {
        let json = format!(
            r#"{{"name": "g", "frames": 2, "resolution": [8, 8],
                "objects": [{objects}], "models": [{models}],
                "lights": [{{"keys": [{{"frame": 1, "azimuth": 0}}]}}]}}"#
        );
        crate::scene::parse(&json, "g.json").unwrap()
    }

    #[test]
    fn scenes_of_the_same_objects_share_one_build() {
        let teapot = r#"{"type": "bezier", "builtin": "teapot", "material": "mgo"}"#;
        let aluminum = r#"{"type": "bezier", "builtin": "teapot", "material": "aluminum"}"#;
        let geometries = Geometries::default();
        let first = scene(teapot, r#""phong""#);
        let small = Scene {
            width: 2,
            samples: crate::scene::Sampling::Stratified(1),
            ..first.clone()
        };
        geometries.of(&first).unwrap();
        geometries.of(&small).unwrap();
        geometries
            .of(&scene(teapot, r#""lambert", "phong""#))
            .unwrap();
        // The material is not geometry.
        geometries.of(&scene(aluminum, r#""phong""#)).unwrap();
        assert_eq!(geometries.count(), 1);
        let moved = r#"{"type": "bezier", "builtin": "teapot", "material": "mgo",
                        "transform": {"scale": 2}}"#;
        geometries.of(&scene(moved, r#""phong""#)).unwrap();
        assert_eq!(geometries.count(), 2);
    }
}
