//! A bounding volume hierarchy over primitives given by their boxes, built
//! with the binned surface area heuristic and flattened into one array.
//!
//! Build: at each node the primitives' centroids are binned into
//! [`BINS`] slabs along the widest centroid axis; the split between bins
//! with the lowest SAH cost `1 + (A_l·N_l + A_r·N_r)/A` wins if it beats a
//! leaf's cost `N` (below [`MAX_LEAF`] primitives). Nodes are stored
//! depth first: a node's left child follows it, the right child's index is
//! stored. Traversal visits the nearer child first and stops descending
//! into boxes beyond the nearest hit so far.
//!
//! Any-hit queries (shadow rays) walk a second, 4-wide copy of the same
//! tree ([`WideNode`]): each node holds up to four of the binary tree's
//! descendants, found by opening its largest inner children, and tests their
//! four boxes in one SIMD step. The leaves are the binary tree's, and each
//! box is tested with the same IEEE operations, so the wide walk reaches
//! exactly the leaves the binary one would (a box inside its parent's is
//! entered only if the parent is: the slab arithmetic is monotonic); an
//! any-hit answer does not depend on the order of the visits. Nearest hits
//! keep the binary tree, whose visiting order decides ties and which
//! candidates a patch refines.

mod packet;

use super::ray::Ray;
use glam::{BVec4A, Vec3, Vec3A, Vec4};
pub use packet::PACKET;

/// Centroid bins per split search.
pub const BINS: usize = 16;
/// A node with more primitives than this is always split (if its centroids differ).
pub const MAX_LEAF: usize = 8;

/// An axis-aligned box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Least corner.
    pub min: Vec3,
    /// Greatest corner.
    pub max: Vec3,
}

impl Aabb {
    /// The empty box (the identity of [`Aabb::union`]).
    pub const EMPTY: Aabb = Aabb {
        min: Vec3::INFINITY,
        max: Vec3::NEG_INFINITY,
    };

    /// The box of these points.
    pub fn of(points: &[Vec3]) -> Aabb {
        points.iter().fold(Aabb::EMPTY, |b, &p| Aabb {
            min: b.min.min(p),
            max: b.max.max(p),
        })
    }

    /// The smallest box holding both.
    pub fn union(self, other: Aabb) -> Aabb {
        Aabb {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
        }
    }

    /// Half the surface area (the SAH only compares areas); 0 when empty.
    pub fn half_area(self) -> f32 {
        let d = (self.max - self.min).max(Vec3::ZERO);
        d.x * d.y + d.y * d.z + d.z * d.x
    }

    /// The centre.
    pub fn centroid(self) -> Vec3 {
        0.5 * (self.min + self.max)
    }

    /// The eight corners.
    pub fn corners(self) -> [Vec3; 8] {
        let (lo, hi) = (self.min, self.max);
        std::array::from_fn(|i| {
            let pick = |bit: usize, lo: f32, hi: f32| if i >> bit & 1 == 0 { lo } else { hi };
            Vec3::new(
                pick(0, lo.x, hi.x),
                pick(1, lo.y, hi.y),
                pick(2, lo.z, hi.z),
            )
        })
    }
}

/// A node's box in 16-byte lanes, so that its slab test is a few SIMD
/// operations: the same IEEE operations, lane by lane, as on [`Vec3`].
#[derive(Clone, Copy, Debug, PartialEq)]
struct Slabs {
    min: Vec3A,
    max: Vec3A,
}

impl From<Aabb> for Slabs {
    fn from(b: Aabb) -> Slabs {
        Slabs {
            min: b.min.into(),
            max: b.max.into(),
        }
    }
}

impl Slabs {
    /// Entry distance of the ray into the box within (t_min, t_max), if it
    /// enters (slabs; `inv_dir` = 1/dir, infinite components are fine).
    #[inline]
    fn entry(&self, origin: Vec3A, inv_dir: Vec3A, t_min: f32, t_max: f32) -> Option<f32> {
        let t0 = (self.min - origin) * inv_dir;
        let t1 = (self.max - origin) * inv_dir;
        // 0·∞ = NaN: the ray is parallel to that slab and starts on one of
        // its planes, so it is inside the slab all along.
        let on_plane = t0.is_nan_mask() | t1.is_nan_mask();
        let near = Vec3A::select(on_plane, Vec3A::NEG_INFINITY, t0.min(t1));
        let far = Vec3A::select(on_plane, Vec3A::INFINITY, t0.max(t1));
        let near = near.max_element().max(t_min);
        let far = far.min_element().min(t_max);
        (near <= far).then_some(near)
    }
}

/// One node: its box, and either its primitives (`count > 0`: the range
/// `first..first + count` of [`Bvh::order`]) or its right child (`count == 0`,
/// the left child is the next node).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Node {
    bounds: Slabs,
    first_or_right: u32,
    count: u32,
}

/// Up to four children of the 4-wide tree, their boxes axis by axis in SIMD
/// lanes (lane k: child k), so that one set of vector operations tests all
/// four with the arithmetic of [`Slabs::entry`].
#[derive(Clone, Copy, Debug, PartialEq)]
struct WideNode {
    /// Least corners: x of the four children, then y, then z.
    min: [Vec4; 3],
    /// Greatest corners, likewise.
    max: [Vec4; 3],
    /// Child k: a leaf's first position in [`Bvh::order`] (`count[k] > 0`)
    /// or a wide node's index (`count[k] == 0`).
    first_or_node: [u32; 4],
    /// Child k's primitive count, 0 for an inner node.
    count: [u32; 4],
    /// The lanes holding a child, as a bit mask (the others are unused).
    lanes: u32,
}

/// The flattened hierarchy.
#[derive(Clone, Debug, PartialEq)]
pub struct Bvh {
    nodes: Vec<Node>,
    /// The same tree four children a node, for any-hit queries.
    wide: Vec<WideNode>,
    /// Primitive indices in leaf order: a leaf's primitives are contiguous here.
    pub order: Vec<u32>,
}

/// A primitive during the build.
#[derive(Clone, Copy)]
struct Item {
    bounds: Aabb,
    centroid: Vec3,
    index: u32,
}

impl Bvh {
    /// The hierarchy over primitives with these boxes (index = position).
    pub fn build(boxes: &[Aabb]) -> Bvh {
        let mut items: Vec<Item> = (boxes.iter().enumerate())
            .map(|(i, &bounds)| Item {
                bounds,
                centroid: bounds.centroid(),
                index: i as u32,
            })
            .collect();
        let mut nodes = Vec::with_capacity(2 * boxes.len());
        let mut wide = Vec::new();
        if !items.is_empty() {
            build_node(&mut nodes, &mut items, 0, 0);
            widen(&nodes, &mut wide, 0);
        }
        Bvh {
            nodes,
            wide,
            order: items.iter().map(|item| item.index).collect(),
        }
    }

    /// The box of everything (empty for no primitives).
    pub fn bounds(&self) -> Aabb {
        (self.nodes.first()).map_or(Aabb::EMPTY, |n| Aabb {
            min: n.bounds.min.into(),
            max: n.bounds.max.into(),
        })
    }

    /// Visit the primitives whose boxes the ray enters before the nearest
    /// hit so far: `visit(position, t_max)`, with `position` the primitive's
    /// index in [`Bvh::order`] (so that primitive data stored in that order
    /// is read contiguously), returns the t of a hit it found
    /// below `t_max`, which then becomes the bound. With `any`, stops at the
    /// first hit (walking the 4-wide tree). Returns whether anything was hit.
    #[inline]
    pub fn traverse(
        &self,
        ray: &Ray,
        t_min: f32,
        t_max: f32,
        any: bool,
        visit: impl FnMut(u32, f32) -> Option<f32>,
    ) -> bool {
        if any {
            self.traverse_any(ray, t_min, t_max, visit)
        } else {
            self.traverse_nearest(ray, t_min, t_max, visit)
        }
    }

    /// [`Bvh::traverse`] for the nearest hit, on the binary tree, nearer
    /// child first.
    #[inline]
    fn traverse_nearest(
        &self,
        ray: &Ray,
        t_min: f32,
        mut t_max: f32,
        mut visit: impl FnMut(u32, f32) -> Option<f32>,
    ) -> bool {
        let Some(root) = self.nodes.first() else {
            return false;
        };
        let (origin, inv_dir) = (Vec3A::from(ray.origin), Vec3A::from(ray.dir.recip()));
        if root.bounds.entry(origin, inv_dir, t_min, t_max).is_none() {
            return false;
        }
        let mut hit = false;
        let mut stack = [0u32; 64];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            if node.count > 0 {
                let first = node.first_or_right as usize;
                for position in first..first + node.count as usize {
                    if let Some(t) = visit(position as u32, t_max) {
                        hit = true;
                        t_max = t;
                    }
                }
                continue;
            }
            let left = stack[top] + 1;
            let right = node.first_or_right;
            let enter = |i: u32| {
                let bounds = self.nodes[i as usize].bounds;
                bounds.entry(origin, inv_dir, t_min, t_max)
            };
            match (enter(left), enter(right)) {
                (Some(l), Some(r)) => {
                    // Push the farther child first, so the nearer is visited first.
                    let (near, far) = if l <= r { (left, right) } else { (right, left) };
                    stack[top] = far;
                    stack[top + 1] = near;
                    top += 2;
                }
                (Some(_), None) => {
                    stack[top] = left;
                    top += 1;
                }
                (None, Some(_)) => {
                    stack[top] = right;
                    top += 1;
                }
                (None, None) => {}
            }
        }
        hit
    }

    /// [`Bvh::traverse`] for any hit, on the 4-wide tree: the entered
    /// children are visited farthest entry first, so a shadow ray looks
    /// towards its light before among the triangles around its origin
    /// (which it leaves, but whose patches it must refine to know that).
    #[inline]
    fn traverse_any(
        &self,
        ray: &Ray,
        t_min: f32,
        t_max: f32,
        visit: impl FnMut(u32, f32) -> Option<f32>,
    ) -> bool {
        if self.wide.is_empty() {
            return false;
        }
        let rays = RayLanes::new(ray, t_min, t_max);
        // Only a ray parallel to an axis can meet 0·∞ in the slab test;
        // every other ray skips its check, with the same results.
        if rays.inv_dir.iter().all(|lanes| lanes.is_finite()) {
            self.walk_any::<false>(&rays, t_max, visit)
        } else {
            self.walk_any::<true>(&rays, t_max, visit)
        }
    }

    /// [`Bvh::traverse_any`]'s walk, with `PARALLEL` if the ray is
    /// parallel to an axis ([`RayLanes::enter`]).
    #[inline]
    fn walk_any<const PARALLEL: bool>(
        &self,
        rays: &RayLanes,
        t_max: f32,
        mut visit: impl FnMut(u32, f32) -> Option<f32>,
    ) -> bool {
        // Each visit pops one entry and pushes at most four: 3 a level of
        // the tree, whose depth is below 64 (see `SAH_DEPTH`).
        let mut stack = [(0u32, 0u32); 3 * 64 + 1];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let (first, count) = stack[top];
            if count > 0 {
                for position in first..first + count {
                    if visit(position, t_max).is_some() {
                        return true;
                    }
                }
                continue;
            }
            let node = &self.wide[first as usize];
            let (near, mut entered) = rays.enter::<PARALLEL>(node);
            let near = near.to_array();
            // Push the entered children nearest first, so the farthest pops first.
            let mut order = [0usize; 4];
            let mut n = 0;
            while entered != 0 {
                let lane = entered.trailing_zeros() as usize;
                entered &= entered - 1;
                let mut k = n;
                while k > 0 && near[order[k - 1]] > near[lane] {
                    order[k] = order[k - 1];
                    k -= 1;
                }
                order[k] = lane;
                n += 1;
            }
            for &lane in &order[..n] {
                stack[top] = (node.first_or_node[lane], node.count[lane]);
                top += 1;
            }
        }
        false
    }
}

/// A ray's origin, inverse direction and interval, each splatted over
/// four lanes for [`WideNode`]'s box tests.
struct RayLanes {
    origin: [Vec4; 3],
    inv_dir: [Vec4; 3],
    t_min: Vec4,
    t_max: Vec4,
}

impl RayLanes {
    fn new(ray: &Ray, t_min: f32, t_max: f32) -> RayLanes {
        let inv_dir = ray.dir.recip();
        RayLanes {
            origin: ray.origin.to_array().map(Vec4::splat),
            inv_dir: inv_dir.to_array().map(Vec4::splat),
            t_min: Vec4::splat(t_min),
            t_max: Vec4::splat(t_max),
        }
    }

    /// The four children's entry distances and the mask of those the ray
    /// enters within (t_min, t_max): per lane, the operations of
    /// [`Slabs::entry`] (maxima and minima are exact, in any order). Only
    /// with `PARALLEL` (an infinite 1/dir component) can a product be
    /// 0·∞ = NaN, so only then is it checked for.
    #[inline]
    fn enter<const PARALLEL: bool>(&self, node: &WideNode) -> (Vec4, u32) {
        let mut near = self.t_min;
        let mut far = self.t_max;
        for axis in 0..3 {
            let t0 = (node.min[axis] - self.origin[axis]) * self.inv_dir[axis];
            let t1 = (node.max[axis] - self.origin[axis]) * self.inv_dir[axis];
            let (mut low, mut high) = (t0.min(t1), t0.max(t1));
            if PARALLEL {
                // 0·∞ = NaN: parallel to the slab and on one of its planes, so inside it.
                let on_plane: BVec4A = t0.is_nan_mask() | t1.is_nan_mask();
                low = Vec4::select(on_plane, Vec4::NEG_INFINITY, low);
                high = Vec4::select(on_plane, Vec4::INFINITY, high);
            }
            near = near.max(low);
            far = far.min(high);
        }
        (near, near.cmple(far).bitmask() & node.lanes)
    }
}

/// Append to `wide` the 4-wide node standing for binary node `index` (an
/// inner node, or the root whatever it is) and its subtree; returns its
/// index. Its children are found by opening, while there are fewer than
/// four, the child of largest area that is not a leaf.
fn widen(nodes: &[Node], wide: &mut Vec<WideNode>, index: u32) -> u32 {
    let area = |i: u32| {
        let b = nodes[i as usize].bounds;
        Aabb {
            min: b.min.into(),
            max: b.max.into(),
        }
        .half_area()
    };
    let mut children = [index; 4];
    let mut n = 1;
    while n < 4 {
        let inner = (0..n).filter(|&k| nodes[children[k] as usize].count == 0);
        let Some(k) = inner.max_by(|&a, &b| area(children[a]).total_cmp(&area(children[b]))) else {
            break;
        };
        let open = children[k];
        children[k] = open + 1;
        children[n] = nodes[open as usize].first_or_right;
        n += 1;
    }
    let slot = wide.len();
    wide.push(WideNode {
        min: [Vec4::ZERO; 3],
        max: [Vec4::ZERO; 3],
        first_or_node: [0; 4],
        count: [0; 4],
        lanes: (1 << n) - 1,
    });
    let mut node = wide[slot];
    for (lane, &child) in children[..n].iter().enumerate() {
        let binary = &nodes[child as usize];
        for axis in 0..3 {
            node.min[axis][lane] = binary.bounds.min[axis];
            node.max[axis][lane] = binary.bounds.max[axis];
        }
        node.count[lane] = binary.count;
        node.first_or_node[lane] = if binary.count > 0 {
            binary.first_or_right
        } else {
            widen(nodes, wide, child)
        };
    }
    wide[slot] = node;
    slot as u32
}

/// Build the node of `items` (which starts at `offset` in the final order)
/// and its subtree; returns its index.
fn build_node(nodes: &mut Vec<Node>, items: &mut [Item], offset: usize, depth: usize) -> u32 {
    let index = nodes.len() as u32;
    let bounds = items.iter().fold(Aabb::EMPTY, |b, i| b.union(i.bounds));
    nodes.push(Node {
        bounds: bounds.into(),
        first_or_right: offset as u32,
        count: items.len() as u32,
    });
    let split = if depth < SAH_DEPTH {
        choose_split(items, bounds)
    } else {
        median_split(items)
    };
    let Some(split) = split else {
        return index;
    };
    let (left, right) = items.split_at_mut(split);
    build_node(nodes, left, offset, depth + 1);
    let right_index = build_node(nodes, right, offset + split, depth + 1);
    nodes[index as usize].first_or_right = right_index;
    nodes[index as usize].count = 0;
    index
}

/// Below this depth the SAH chooses the splits; deeper, the object median
/// does, which halves the count at every level: the depth stays below
/// `SAH_DEPTH + log2(n)`, within the traversal stack's 64 for n < 2²⁴.
const SAH_DEPTH: usize = 36;

/// Split at the median centroid along the widest centroid axis (None for a
/// leaf when there are few primitives).
fn median_split(items: &mut [Item]) -> Option<usize> {
    if items.len() <= MAX_LEAF {
        return None;
    }
    let centroids = items.iter().fold(Aabb::EMPTY, |b, i| Aabb {
        min: b.min.min(i.centroid),
        max: b.max.max(i.centroid),
    });
    let axis = (centroids.max - centroids.min).max_position();
    let mid = items.len() / 2;
    items.select_nth_unstable_by(mid, |a, b| a.centroid[axis].total_cmp(&b.centroid[axis]));
    Some(mid)
}

/// Partition `items` at the best binned-SAH split and return the size of the
/// left part, or None to make a leaf. Every split leaves both sides
/// non-empty; a leaf of more than [`MAX_LEAF`] is made only when the
/// centroids coincide.
fn choose_split(items: &mut [Item], bounds: Aabb) -> Option<usize> {
    let n = items.len();
    if n <= 2 {
        return None;
    }
    let centroids = items.iter().fold(Aabb::EMPTY, |b, i| Aabb {
        min: b.min.min(i.centroid),
        max: b.max.max(i.centroid),
    });
    let extent = centroids.max - centroids.min;
    let axis = extent.max_position();
    if extent[axis] <= 0.0 {
        return None;
    }
    let bin_of = |item: &Item| {
        let x = (item.centroid[axis] - centroids.min[axis]) / extent[axis];
        ((x * BINS as f32) as usize).min(BINS - 1)
    };
    let mut bins = [(Aabb::EMPTY, 0usize); BINS];
    for item in items.iter() {
        let bin = &mut bins[bin_of(item)];
        *bin = (bin.0.union(item.bounds), bin.1 + 1);
    }
    // Costs of splitting after bin k: sweep areas and counts from both ends.
    let mut right_area = [0f32; BINS];
    let (mut acc, mut count) = (Aabb::EMPTY, 0);
    let mut right_count = [0usize; BINS];
    for k in (1..BINS).rev() {
        acc = acc.union(bins[k].0);
        count += bins[k].1;
        right_area[k] = acc.half_area();
        right_count[k] = count;
    }
    let (mut acc, mut count) = (Aabb::EMPTY, 0);
    let mut best = (f32::INFINITY, 0);
    for k in 0..BINS - 1 {
        acc = acc.union(bins[k].0);
        count += bins[k].1;
        let (nl, nr) = (count, right_count[k + 1]);
        if nl == 0 || nr == 0 {
            continue;
        }
        let cost = acc.half_area() * nl as f32 + right_area[k + 1] * nr as f32;
        if cost < best.0 {
            best = (cost, k);
        }
    }
    let area = bounds.half_area().max(f32::MIN_POSITIVE);
    let split_cost = 1.0 + best.0 / area;
    if best.0.is_infinite() || (n <= MAX_LEAF && split_cost >= n as f32) {
        return None;
    }
    let mut left = 0;
    for i in 0..n {
        if bin_of(&items[i]) <= best.1 {
            items.swap(i, left);
            left += 1;
        }
    }
    Some(left)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_box(center: Vec3) -> Aabb {
        Aabb {
            min: center - 0.25,
            max: center + 0.25,
        }
    }

    #[test]
    fn every_primitive_is_in_exactly_one_leaf() {
        let boxes: Vec<Aabb> = (0..1000)
            .map(|i| {
                unit_box(Vec3::new(
                    (i % 10) as f32,
                    (i / 10 % 10) as f32,
                    (i / 100) as f32,
                ))
            })
            .collect();
        let bvh = Bvh::build(&boxes);
        let mut seen = bvh.order.clone();
        seen.sort_unstable();
        assert_eq!(seen, (0..1000).collect::<Vec<u32>>());
        assert!(bvh.nodes.iter().all(|n| n.count as usize <= MAX_LEAF));
    }

    /// The positions a walk visits when nothing is ever hit, sorted.
    fn visited(bvh: &Bvh, ray: &Ray, any: bool) -> Vec<u32> {
        let mut seen = Vec::new();
        bvh.traverse(ray, 0.0, f32::INFINITY, any, |position, _| {
            seen.push(position);
            None
        });
        seen.sort_unstable();
        seen
    }

    /// The 4-wide tree reaches exactly the primitives the binary tree does,
    /// ray by ray, on rays that graze, cross and miss boxes of every size,
    /// among them rays along the axes that start on box planes.
    #[test]
    fn the_wide_tree_visits_the_same_primitives_as_the_binary_one() {
        let mut state = 11u64;
        let mut next = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 40) as f32 / (1u64 << 24) as f32 * 2.0 - 1.0
        };
        let boxes: Vec<Aabb> = (0..3000)
            .map(|i| {
                let c = Vec3::new(next(), next(), next());
                let half =
                    if i % 50 == 0 { 0.3 } else { 0.02 } * Vec3::new(next(), next(), next()).abs();
                Aabb {
                    min: c - half,
                    max: c + half,
                }
            })
            .collect();
        let bvh = Bvh::build(&boxes);
        assert!(
            bvh.wide.len() * 2 < bvh.nodes.len(),
            "the tree did not widen"
        );
        let mut reached = 0;
        for k in 0..3000 {
            let origin = Vec3::new(next(), next(), next()) * 1.5;
            let ray = if k % 10 == 0 {
                // Along an axis from a box's corner: the on-plane case.
                Ray {
                    origin: boxes[k].min,
                    dir: [Vec3::X, Vec3::Y, Vec3::Z][k % 3],
                }
            } else {
                Ray {
                    origin,
                    dir: (Vec3::new(next(), next(), next()) - origin).normalize(),
                }
            };
            let wide = visited(&bvh, &ray, true);
            assert_eq!(wide, visited(&bvh, &ray, false), "ray {ray:?}");
            reached += wide.len();
        }
        assert!(
            reached > 10_000,
            "only {reached} visits: the test would prove little"
        );
    }

    #[test]
    fn identical_boxes_make_one_leaf() {
        let bvh = Bvh::build(&[unit_box(Vec3::ZERO); 20]);
        assert_eq!(bvh.nodes.len(), 1);
        assert_eq!(bvh.nodes[0].count, 20);
    }

    #[test]
    fn a_ray_parallel_to_a_slab_is_handled() {
        let b = Slabs::from(unit_box(Vec3::ZERO));
        let inv = Vec3A::new(1.0, 0.0, 0.0).recip();
        assert!(
            b.entry(Vec3A::new(-5.0, 0.0, 0.0), inv, 0.0, f32::INFINITY)
                .is_some()
        );
        assert!(
            b.entry(Vec3A::new(-5.0, 1.0, 0.0), inv, 0.0, f32::INFINITY)
                .is_none()
        );
    }
}
