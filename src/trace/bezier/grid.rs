//! The uniform (u, v) grid of a patch set, two triangles a cell: what seeds
//! the ray–patch intersection ([`super::PatchSurface`]), and what
//! `examples/tessellate.rs` writes as a Wavefront OBJ so that the peers
//! render the same surface (`scripts/peers.sh`).

use super::Patch;
use glam::{Vec2, Vec3};
use std::io::{self, Write};

/// Every patch's (n+1)² vertices (patch after patch, row i along u, column
/// j along v) and its n² cells, each split into two triangles along the
/// diagonal from (i, j) to (i+1, j+1). Vertices on a shared patch edge are
/// repeated, once a patch, and evaluate to the same point (the Bézier
/// evaluation is exact there), so the triangles leave no cracks.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// Cells per patch side.
    pub cells: usize,
    /// S(u, v) at every vertex.
    pub positions: Vec<Vec3>,
    /// (u, v) of every vertex on its own patch.
    pub uvs: Vec<Vec2>,
    /// Vertex indices of the triangles, patch after patch (2·n² each).
    pub faces: Vec<[u32; 3]>,
}

impl Grid {
    /// The grid of `cells`×`cells` cells on every patch.
    pub fn new(patches: &[Patch], cells: usize) -> Grid {
        let side = cells + 1;
        let param = |k: usize| k as f64 / cells as f64;
        let mut grid = Grid {
            cells,
            positions: Vec::with_capacity(patches.len() * side * side),
            uvs: Vec::with_capacity(patches.len() * side * side),
            faces: Vec::with_capacity(patches.len() * cells * cells * 2),
        };
        for patch in patches {
            let base = grid.positions.len();
            for i in 0..side {
                for j in 0..side {
                    let point = patch.eval(param(i), param(j)).point;
                    grid.positions.push(point.as_vec3());
                    grid.uvs.push(Vec2::new(param(i) as f32, param(j) as f32));
                }
            }
            let at = |i: usize, j: usize| (base + i * side + j) as u32;
            for i in 0..cells {
                for j in 0..cells {
                    grid.faces.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
                    grid.faces.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
                }
            }
        }
        grid
    }

    /// The patch that face `face` lies on.
    pub fn patch_of_face(&self, face: usize) -> usize {
        face / (2 * self.cells * self.cells)
    }

    /// The patch that vertex `vertex` lies on.
    fn patch_of_vertex(&self, vertex: usize) -> usize {
        vertex / (self.cells + 1).pow(2)
    }

    /// Write the grid of `patches` (those it was made from) as a Wavefront
    /// OBJ: `v`, `vt` (the patch's (u, v)) and `vn` per vertex, the normal
    /// being the patch's own, S_u × S_v ([`Patch::normal`]), and one `f`
    /// line a triangle. A vertex where the patch has no normal at all is
    /// an error naming it.
    pub fn write_obj(&self, patches: &[Patch], out: &mut impl Write) -> io::Result<()> {
        writeln!(
            out,
            "# {} Bézier patches, {}×{} cells each, written by hilight",
            patches.len(),
            self.cells,
            self.cells
        )?;
        for p in &self.positions {
            writeln!(out, "v {} {} {}", p.x, p.y, p.z)?;
        }
        for uv in &self.uvs {
            writeln!(out, "vt {} {}", uv.x, uv.y)?;
        }
        for (vertex, uv) in self.uvs.iter().enumerate() {
            let patch = self.patch_of_vertex(vertex);
            let normal = patches[patch]
                .normal(uv.x.into(), uv.y.into())
                .ok_or_else(|| {
                    io::Error::other(format!(
                        "patch {patch} has no normal at (u, v) = ({}, {})",
                        uv.x, uv.y
                    ))
                })?
                .as_vec3();
            writeln!(out, "vn {} {} {}", normal.x, normal.y, normal.z)?;
        }
        for face in &self.faces {
            let [a, b, c] = face.map(|i| i + 1);
            writeln!(out, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}")?;
        }
        Ok(())
    }
}
