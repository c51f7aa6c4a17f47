//! Triangle meshes (from OBJ files, or built in code) with smooth vertex
//! normals and UVs, intersected through a [`Triangles`] BVH.
//!
//! - Normals: the file's, interpolated over each triangle; when the file has
//!   none, each vertex gets the area-weighted mean of its faces' normals
//!   (faces sharing a vertex index are smoothed together). Where the
//!   interpolated normal vanishes the face normal is used.
//! - uv: the file's texture coordinates, interpolated and wrapped into
//!   [0, 1); without them, the hit's barycentrics (b1, b2) on its triangle.
//! - Orientation: as the file winds its faces; the renderer shades meshes
//!   from both sides, so open meshes and inconsistent windings are fine.

use super::bvh::Aabb;
use super::obj_faces::check_faces;
use super::ray::{Hit, Ray, Segment};
use super::triangle::{TriangleHit, Triangles};
use crate::math::transform::{NormalMap, Transform};
use glam::{DVec3, Vec2, Vec3};
use std::io::Cursor;
use std::path::Path;

/// A triangle mesh ready to intersect.
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    uvs: Option<Vec<Vec2>>,
    faces: Vec<[u32; 3]>,
    triangles: Triangles,
}

/// Why a mesh could not be made.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// The file could not be read, or is not a regular file of a sane size.
    #[error("{0}")]
    Read(#[from] crate::input::ReadError),
    /// The OBJ parser refused it.
    #[error("{path} is not a valid OBJ file: {reason}")]
    Obj {
        /// The file.
        path: String,
        /// The parser's error.
        reason: String,
    },
    /// A face refers to a vertex that does not exist, or there are no faces.
    #[error("{0}")]
    Invalid(String),
}

impl Mesh {
    /// Load every object of the OBJ file at `path` (triangulated, one index
    /// per vertex) and apply `transform` to its vertices and normals.
    pub fn load(path: &Path, transform: &Transform) -> Result<Mesh, MeshError> {
        let name = path.display().to_string();
        let bytes = crate::input::read_bounded(path, crate::input::OBJ_LIMIT, "an OBJ file")?;
        // Text that is not UTF-8 is the parser's to refuse.
        if let Ok(text) = std::str::from_utf8(&bytes) {
            check_faces(text).map_err(|reason| MeshError::Obj {
                path: name.clone(),
                reason,
            })?;
        }
        let options = tobj::LoadOptions {
            triangulate: true,
            single_index: true,
            ignore_points: true,
            ignore_lines: true,
        };
        // Materials (.mtl) are not used: the timeline gives the material.
        let no_materials = |_: &Path| Err(tobj::LoadError::GenericFailure);
        let (models, _) = tobj::load_obj_buf(&mut Cursor::new(bytes), &options, no_materials)
            .map_err(|e| MeshError::Obj {
                path: name.clone(),
                reason: e.to_string(),
            })?;
        let mut parts = MeshParts::default();
        for model in &models {
            parts.append(&model.mesh);
        }
        parts
            .into_mesh(transform)
            .map_err(|e| MeshError::Invalid(format!("{name}: {e}")))
    }

    /// A mesh of these vertices and faces (normals and uvs per vertex,
    /// optional), transformed by `transform`.
    pub fn new(
        positions: Vec<Vec3>,
        faces: Vec<[u32; 3]>,
        normals: Option<Vec<Vec3>>,
        uvs: Option<Vec<Vec2>>,
        transform: &Transform,
    ) -> Result<Mesh, String> {
        MeshParts {
            positions,
            faces,
            normals,
            uvs,
        }
        .into_mesh(transform)
    }

    /// The box around every triangle.
    pub fn bounds(&self) -> Aabb {
        self.triangles.bounds()
    }

    /// How many triangles.
    pub fn triangle_count(&self) -> usize {
        self.faces.len()
    }

    /// Nearest hit with t in (t_min, t_max).
    pub fn intersect(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
        let hit = self.triangles.nearest(ray, t_min, t_max)?;
        Some(self.surface_at(&hit))
    }

    /// Whether any triangle lies on the ray with t in (t_min, t_max).
    pub fn occludes(&self, ray: &Ray, t_min: f32, t_max: f32) -> bool {
        self.triangles
            .walk(ray, t_min, t_max, true, |hit, _| Some(hit.t))
    }

    /// [`Mesh::occludes`] for each of `segments` whose bit is set in
    /// `open`, the rays walking together: the mask of those blocked.
    #[inline(always)]
    pub fn occludes_packet(&self, segments: &[Segment], open: u32) -> u32 {
        self.triangles.any_packet(segments, open, |_, _, _| true)
    }

    /// Point, normal and uv of a triangle hit, interpolated from its corners.
    fn surface_at(&self, hit: &TriangleHit) -> Hit {
        let [i, j, k] = self.faces[hit.id as usize].map(|i| i as usize);
        let (b1, b2) = (hit.b1.clamp(0.0, 1.0), hit.b2.clamp(0.0, 1.0));
        let b0 = (1.0 - b1 - b2).max(0.0);
        let p = &self.positions;
        let point = b0 * p[i] + b1 * p[j] + b2 * p[k];
        let n = &self.normals;
        let smooth = b0 * n[i] + b1 * n[j] + b2 * n[k];
        let normal = smooth
            .try_normalize()
            .or_else(|| (p[j] - p[i]).cross(p[k] - p[i]).try_normalize())
            .unwrap_or(Vec3::Z);
        let uv = match &self.uvs {
            Some(uv) => {
                let uv = b0 * uv[i] + b1 * uv[j] + b2 * uv[k];
                Vec2::new(wrap(uv.x), wrap(uv.y))
            }
            None => Vec2::new(b1, b2),
        };
        Hit {
            t: hit.t,
            point,
            normal,
            uv,
        }
    }
}

/// x − floor(x), kept below 1 when rounding would reach it.
fn wrap(x: f32) -> f32 {
    let f = x - x.floor();
    if f >= 1.0 { 0.0 } else { f }
}

/// A mesh's arrays before checking and building.
#[derive(Default)]
struct MeshParts {
    positions: Vec<Vec3>,
    faces: Vec<[u32; 3]>,
    normals: Option<Vec<Vec3>>,
    uvs: Option<Vec<Vec2>>,
}

impl MeshParts {
    /// Add one OBJ object; normals and uvs are kept only if every object has them.
    fn append(&mut self, mesh: &tobj::Mesh) {
        let base = self.positions.len() as u32;
        let first = self.faces.is_empty() && self.positions.is_empty();
        let vec3s = |v: &[f32]| v.chunks_exact(3).map(Vec3::from_slice).collect::<Vec<_>>();
        let count = mesh.positions.len() / 3;
        self.positions.extend(vec3s(&mesh.positions));
        self.faces.extend(
            (mesh.indices.chunks_exact(3)).map(|f| [f[0] + base, f[1] + base, f[2] + base]),
        );
        let normals = (mesh.normals.len() == 3 * count).then(|| vec3s(&mesh.normals));
        let uvs = (mesh.texcoords.len() == 2 * count).then(|| {
            (mesh.texcoords.chunks_exact(2))
                .map(Vec2::from_slice)
                .collect::<Vec<_>>()
        });
        merge(&mut self.normals, normals, first);
        merge(&mut self.uvs, uvs, first);
    }

    fn into_mesh(self, transform: &Transform) -> Result<Mesh, String> {
        let count = self.positions.len();
        if self.faces.is_empty() {
            return Err("the mesh has no faces".into());
        }
        if let Some(bad) = self.faces.iter().flatten().find(|&&i| i as usize >= count) {
            return Err(format!("a face uses vertex {bad}, but there are {count}"));
        }
        for (what, len) in [
            ("normals", self.normals.as_ref().map(Vec::len)),
            ("uvs", self.uvs.as_ref().map(Vec::len)),
        ] {
            if len.is_some_and(|len| len != count) {
                return Err(format!("{what} must be given per vertex ({count})"));
            }
        }
        let matrix = transform.matrix();
        let positions: Vec<Vec3> = (self.positions.iter())
            .map(|p| matrix.transform_point3(p.as_dvec3()).as_vec3())
            .collect();
        // NaN, ∞ or a coordinate past f32 (in the file or after the
        // transform) would leave its triangles out of every box and hit.
        let not_finite = |what: &str, i: usize| {
            format!("{what} {} is not finite (NaN, ∞, or past ±3.4e38)", i + 1)
        };
        if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
            return Err(not_finite("vertex", i) + " after the transform");
        }
        if let Some(i) = self.normals.iter().flatten().position(|n| !n.is_finite()) {
            return Err(not_finite("normal", i));
        }
        if let Some(i) = self.uvs.iter().flatten().position(|uv| !uv.is_finite()) {
            return Err(not_finite("uv", i));
        }
        let normals = match self.normals {
            Some(normals) => {
                let map = NormalMap::new(&matrix);
                normals
                    .iter()
                    .map(|n| map.apply(n.as_dvec3()).as_vec3())
                    .collect()
            }
            None => smooth_normals(&positions, &self.faces),
        };
        let corners: Vec<[Vec3; 3]> = (self.faces.iter())
            .map(|f| f.map(|i| positions[i as usize]))
            .collect();
        Ok(Mesh {
            triangles: Triangles::new(&corners),
            positions,
            normals,
            uvs: self.uvs,
            faces: self.faces,
        })
    }
}

/// Keep an attribute only while every part has it.
fn merge<T>(all: &mut Option<Vec<T>>, part: Option<Vec<T>>, first: bool) {
    *all = match (all.take(), part) {
        (Some(mut all), Some(part)) => {
            all.extend(part);
            Some(all)
        }
        (None, Some(part)) if first => Some(part),
        _ => None,
    };
}

/// Area-weighted vertex normals: the sum of the (unnormalised) cross
/// products of the faces around each vertex, computed in f64.
fn smooth_normals(positions: &[Vec3], faces: &[[u32; 3]]) -> Vec<Vec3> {
    let mut sums = vec![DVec3::ZERO; positions.len()];
    for face in faces {
        let [a, b, c] = face.map(|i| positions[i as usize].as_dvec3());
        let n = (b - a).cross(c - a);
        for &i in face {
            sums[i as usize] += n;
        }
    }
    sums.iter()
        .map(|n| n.normalize_or_zero().as_vec3())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    const QUAD: &str =
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n";

    fn load(text: &str, transform: &Transform) -> Result<Mesh, MeshError> {
        let mut file = tempfile::NamedTempFile::new().unwrap();
        file.write_all(text.as_bytes()).unwrap();
        Mesh::load(file.path(), transform)
    }

    #[test]
    fn obj_quad_is_two_triangles_with_uvs_and_computed_normals() {
        let mesh = load(QUAD, &Transform::default()).unwrap();
        assert_eq!(mesh.triangle_count(), 2);
        let ray = Ray {
            origin: Vec3::new(0.25, 0.75, 1.0),
            dir: -Vec3::Z,
        };
        let hit = mesh.intersect(&ray, 0.0, f32::INFINITY).unwrap();
        assert!((hit.t - 1.0).abs() < 1e-6);
        assert!(
            (hit.uv - Vec2::new(0.25, 0.75)).length() < 1e-6,
            "{:?}",
            hit.uv
        );
        assert!((hit.normal - Vec3::Z).length() < 1e-6);
    }

    #[test]
    fn the_transform_moves_vertices_and_normals() {
        let transform = Transform {
            translate: Vec3::new(0.0, 0.0, -2.0),
            rotate: crate::math::transform::Rotation::Euler(Vec3::new(90.0, 0.0, 0.0)),
            scale: Vec3::splat(2.0),
        };
        let mesh = load(QUAD, &transform).unwrap();
        // x by 90° maps the quad's +z normal to −y and its y extent to z.
        let ray = Ray {
            origin: Vec3::new(1.0, -5.0, -1.0),
            dir: Vec3::Y,
        };
        let hit = mesh.intersect(&ray, 0.0, f32::INFINITY).unwrap();
        assert!((hit.point - Vec3::new(1.0, 0.0, -1.0)).length() < 1e-6);
        assert!((hit.normal + Vec3::Y).length() < 1e-6, "{}", hit.normal);
    }

    #[test]
    fn bad_files_are_clear_errors() {
        let missing = Mesh::load(Path::new("/no/such.obj"), &Transform::default());
        assert!(matches!(missing, Err(MeshError::Read(_))));
        let no_faces = load("v 0 0 0\n", &Transform::default()).unwrap_err();
        assert!(no_faces.to_string().contains("no faces"), "{no_faces}");
        let bad_index = load("v 0 0 0\nf 1 2 3\n", &Transform::default()).unwrap_err();
        assert!(!bad_index.to_string().is_empty());
    }

    /// Found by fault injection: a normal or uv index 0 was taken by the
    /// parser as no index, which dropped the file's normals for computed
    /// ones without a word, and a relative index reaching back past the
    /// first element panicked inside it.
    #[test]
    fn face_indices_that_refer_to_nothing_name_their_line() {
        let triangle =
            |face: &str| format!("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n{face}\n");
        for (face, message) in [
            ("f 1//1 2//0 3//1", "line 6: index 0"),
            ("f 1/0 2/1 3/1", "line 6: index 0"),
            ("f 0 2 3", "line 6: index 0"),
            (
                "f 1//1 2//-5 3//1",
                "line 6: index -5 reaches back past the first of the 1 normal",
            ),
            (
                "f 1/-2 2/1 3/1",
                "line 6: index -2 reaches back past the first of the 1 uv",
            ),
            (
                "f -4 -2 -1",
                "line 6: index -4 reaches back past the first of the 3 vertices",
            ),
            (
                "f 1//1 2//7 3//1",
                "line 6: index 7, but the file has 1 normal",
            ),
            ("f 1/1 2/9 3/1", "line 6: index 9, but the file has 1 uv"),
            ("f 1 2 4", "line 6: index 4, but the file has 3 vertices"),
        ] {
            let error = load(&triangle(face), &Transform::default()).unwrap_err();
            assert!(matches!(error, MeshError::Obj { .. }), "{face}: {error}");
            assert!(error.to_string().contains(message), "{face}: {error}");
        }
        // Relative indices and indices to elements given later are fine.
        let mesh = load(&triangle("f -3/-1/-1 -2/1/1 -1/1/1"), &Transform::default()).unwrap();
        assert_eq!(mesh.triangle_count(), 1);
        let later = load(
            "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n",
            &Transform::default(),
        )
        .unwrap();
        assert_eq!(later.triangle_count(), 1);
    }

    /// A face giving normals (or uvs) at some corners only, or none where
    /// another face gives them, made the loader compute every normal (or
    /// drop every uv) without a word, the file's own lost.
    #[test]
    fn faces_that_give_normals_or_uvs_unlike_the_others_name_their_line() {
        let faces =
            |faces: &str| format!("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0.6 0.8\n{faces}\n");
        for (text, message) in [
            (
                faces("f 1//1 2 3"),
                "line 6: the face gives 1 normal for its 3 corners",
            ),
            (
                faces("f 1/1 2/1 3"),
                "line 6: the face gives 2 uvs for its 3 corners",
            ),
            (
                faces("f 1//1 2//1 3//1\nf 1 2 3"),
                "line 7: the face gives no normals, but the face on line 6 does",
            ),
            (
                faces("f 1 2 3\nf 1/1/1 2/1/1 3/1/1"),
                "line 6: the face gives no uvs, but the face on line 7 does",
            ),
            (
                faces("o a\nf 1//1 2//1 3//1\no b\nf 3 2 1"),
                "line 9: the face gives no normals, but the face on line 7 does",
            ),
        ] {
            let error = load(&text, &Transform::default()).unwrap_err();
            assert!(matches!(error, MeshError::Obj { .. }), "{text}: {error}");
            assert!(error.to_string().contains(message), "{text}: {error}");
        }
        // Every face with its normals and uvs keeps the file's.
        let mesh = load(&faces("f 1/1/1 2/1/1 3/1/1"), &Transform::default()).unwrap();
        let ray = Ray {
            origin: Vec3::new(0.2, 0.2, 1.0),
            dir: -Vec3::Z,
        };
        let hit = mesh.intersect(&ray, 0.0, f32::INFINITY).unwrap();
        assert!(
            (hit.normal - Vec3::new(0.0, 0.6, 0.8)).length() < 1e-6,
            "{:?}",
            hit.normal
        );
    }

    /// Coordinates that are not finite were taken as they were, and their
    /// triangles silently never rendered.
    #[test]
    fn coordinates_that_are_not_finite_are_clear_errors() {
        let triangle = |a: &str| format!("v 0 0 0\nv 1 0 0\nv {a}\nf 1 2 3\n");
        for (text, transform, message) in [
            (triangle("nan 0 0"), Transform::default(), "vertex 3"),
            (triangle("inf 0 0"), Transform::default(), "vertex 3"),
            (triangle("1e39 0 0"), Transform::default(), "vertex 3"),
            (
                triangle("0 1 0"),
                Transform {
                    scale: Vec3::splat(1e38),
                    translate: Vec3::new(3e38, 0.0, 0.0),
                    ..Transform::default()
                },
                "vertex 2",
            ),
            (
                "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 1\nvn nan 0 1\nf 1//1 2//2 3//3\n"
                    .into(),
                Transform::default(),
                "normal 3",
            ),
            (
                "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt inf 1\nf 1/1 2/2 3/3\n".into(),
                Transform::default(),
                "uv 3",
            ),
        ] {
            let error = load(&text, &transform).unwrap_err().to_string();
            assert!(
                error.contains(message) && error.contains("not finite"),
                "{text}: {error}"
            );
        }
        assert!(load(&triangle("0 1 0"), &Transform::default()).is_ok());
    }
}
