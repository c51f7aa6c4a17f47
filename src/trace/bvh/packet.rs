//! Up to sixteen any-hit queries walking the 4-wide tree together.
//!
//! Shadow rays from neighbouring samples towards one light enter mostly
//! the same boxes: walking them as one packet fetches, tests and orders
//! each node once for all of them, and tests its four boxes against the
//! sixteen rays in SIMD lanes (one AVX-512 register, two AVX2 ones; the
//! refined pixel's samples of adaptive sampling are one packet). Sixteen
//! made the 4-sample teapot's frames 1.06× faster than eight at AVX2
//! (docs/speed.md). Each lane does the arithmetic of
//! [`RayLanes::enter`](super::RayLanes) for its own ray, so it enters
//! exactly the boxes its ray would enter alone, and its answer is the
//! single walk's (an any-hit answer does not depend on the order of the
//! visits). A ray parallel to an axis, whose slab test needs the check for
//! 0·∞, walks alone.

use super::{Bvh, WideNode};
use crate::math::F32x16;
use crate::trace::ray::Segment;
use glam::Vec3;

/// The most queries a packet holds.
pub const PACKET: usize = 16;

/// The packet's rays lane by lane: origins, inverse directions, intervals.
struct Lanes {
    origin: [F32x16; 3],
    inv_dir: [F32x16; 3],
    t_min: F32x16,
    t_max: F32x16,
    /// Where the walking rays' directions all have the same signs, as
    /// shadow rays towards a light at infinity do: for each axis, whether
    /// they point down it.
    down: Option<[bool; 3]>,
}

impl Lanes {
    /// No ray: every lane's interval empty.
    const EMPTY: Lanes = Lanes {
        origin: [F32x16::ZERO; 3],
        inv_dir: [F32x16::ONE; 3],
        t_min: F32x16::ONE,
        t_max: F32x16::ZERO,
        down: None,
    };

    /// `segment` into lane `k`, with its ray's inverse direction `inv_dir`.
    fn put(&mut self, k: usize, segment: &Segment, inv_dir: Vec3) {
        for axis in 0..3 {
            self.origin[axis].0[k] = segment.ray.origin[axis];
            self.inv_dir[axis].0[k] = inv_dir[axis];
        }
        self.t_min.0[k] = segment.t_min;
        self.t_max.0[k] = segment.t_max;
    }

    /// [`Lanes::down`] of the rays in the lanes `open`.
    fn common_signs(&self, open: u32) -> Option<[bool; 3]> {
        let down =
            (self.inv_dir).map(|d| d.compare(F32x16::ZERO, |d, zero| d < zero).bits() & open);
        (down.iter().all(|&lanes| lanes == 0 || lanes == open))
            .then(|| down.map(|lanes| lanes != 0))
    }

    /// Child `child` of `node`: each lane's entry distance, and the lanes
    /// that enter it within their interval.
    #[inline(always)]
    fn enter(&self, node: &WideNode, child: usize) -> (F32x16, u32) {
        let mut near = self.t_min;
        let mut far = self.t_max;
        let min = |a: f32, b: f32| if a < b { a } else { b };
        let max = |a: f32, b: f32| if a > b { a } else { b };
        if let Some(down) = self.down {
            // The slab's near plane is known without comparing: the same
            // distances and answers as below, with two operations fewer an
            // axis (where min(t0, t1) is t0, t0 ≤ t1; ±0 compare equal).
            for (axis, &backwards) in down.iter().enumerate() {
                let (low, high) = (node.min[axis][child], node.max[axis][child]);
                let (entry, exit) = if backwards { (high, low) } else { (low, high) };
                let t0 = (F32x16::splat(entry) - self.origin[axis]) * self.inv_dir[axis];
                let t1 = (F32x16::splat(exit) - self.origin[axis]) * self.inv_dir[axis];
                near = near.zip(t0, max);
                far = far.zip(t1, min);
            }
            return (near, near.compare(far, |n, f| n <= f).bits());
        }
        for axis in 0..3 {
            let low = F32x16::splat(node.min[axis][child]);
            let high = F32x16::splat(node.max[axis][child]);
            let t0 = (low - self.origin[axis]) * self.inv_dir[axis];
            let t1 = (high - self.origin[axis]) * self.inv_dir[axis];
            // SSE's minps and maxps, as glam's Vec4 has them (no NaN arises here).
            near = near.zip(t0.zip(t1, min), max);
            far = far.zip(t0.zip(t1, max), min);
        }
        (near, near.compare(far, |n, f| n <= f).bits())
    }
}

impl Bvh {
    /// For each of `segments` (at most [`PACKET`]) whose bit is set in
    /// `open`, whether `visit(k, position)` accepts a primitive among those
    /// the ray of segment k reaches within its interval: the answers of
    /// [`Bvh::traverse`] with `any` for each alone, as a bit mask (bit k for
    /// segment k). `visit` is asked nothing more for a segment it accepted.
    #[inline(always)]
    pub fn traverse_any_packet(
        &self,
        segments: &[Segment],
        open: u32,
        mut visit: impl FnMut(usize, u32) -> bool,
    ) -> u32 {
        assert!(
            segments.len() <= PACKET,
            "a packet of {} rays",
            segments.len()
        );
        if self.wide.is_empty() {
            return 0;
        }
        let mut lanes = Lanes::EMPTY;
        let (mut together, mut hit) = (0u32, 0u32);
        for (k, segment) in segments.iter().enumerate() {
            if open & (1 << k) == 0 {
                continue;
            }
            let Segment { ray, t_min, t_max } = *segment;
            let inv_dir = ray.dir.recip();
            if inv_dir.is_finite() {
                lanes.put(k, segment, inv_dir);
                together |= 1 << k;
            } else if self.traverse(&ray, t_min, t_max, true, |p, _| {
                visit(k, p).then_some(t_max)
            }) {
                hit |= 1 << k;
            }
        }
        if together != 0 {
            lanes.down = lanes.common_signs(together);
            hit |= self.walk_packet(&lanes, together, visit);
        }
        hit
    }

    /// [`Bvh::traverse_any_packet`]'s walk of the lanes `open`.
    #[inline(always)]
    fn walk_packet(
        &self,
        lanes: &Lanes,
        open: u32,
        mut visit: impl FnMut(usize, u32) -> bool,
    ) -> u32 {
        // As in the single walk: a visit pops one entry and pushes at most four.
        let mut stack = [(0u32, 0u32, 0u32); 3 * 64 + 1];
        stack[0].2 = open;
        let (mut top, mut hit) = (1, 0u32);
        while top > 0 {
            top -= 1;
            let (first, count, entering) = stack[top];
            let mut waiting = entering & !hit;
            if waiting == 0 {
                continue;
            }
            if count > 0 {
                while waiting != 0 {
                    let k = waiting.trailing_zeros() as usize;
                    waiting &= waiting - 1;
                    if (first..first + count).any(|position| visit(k, position)) {
                        hit |= 1 << k;
                    }
                }
                if hit == open {
                    break;
                }
                continue;
            }
            let node = &self.wide[first as usize];
            // The first waiting lane's entry distances order the children,
            // farthest popped first, as the single walk orders them.
            let lead = waiting.trailing_zeros() as usize;
            let mut order = [(0usize, 0f32, 0u32); 4];
            let mut n = 0;
            let mut children = node.lanes;
            while children != 0 {
                let child = children.trailing_zeros() as usize;
                children &= children - 1;
                let (near, entered) = lanes.enter(node, child);
                let entered = entered & waiting;
                if entered == 0 {
                    continue;
                }
                let near = near.0[lead];
                let mut k = n;
                while k > 0 && order[k - 1].1 > near {
                    order[k] = order[k - 1];
                    k -= 1;
                }
                order[k] = (child, near, entered);
                n += 1;
            }
            for &(child, _, entered) in &order[..n] {
                stack[top] = (node.first_or_node[child], node.count[child], entered);
                top += 1;
            }
        }
        hit
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::bvh::Aabb;
    use crate::trace::ray::Ray;
    use glam::Vec3;

    /// Boxes along a helix, some overlapping, some flat.
    fn boxes() -> Vec<Aabb> {
        (0..300)
            .map(|i| {
                let a = i as f32 * 0.37;
                let center = Vec3::new(3.0 * a.cos(), i as f32 * 0.02 - 3.0, 3.0 * a.sin());
                let half = Vec3::new(0.2 + 0.1 * (a * 3.0).sin().abs(), 0.15, 0.0);
                Aabb {
                    min: center - half,
                    max: center + half,
                }
            })
            .collect()
    }

    /// What `accept` accepts among the primitives the single walk visits.
    fn alone(bvh: &Bvh, s: &Segment, accept: impl Fn(u32) -> bool) -> bool {
        bvh.traverse(&s.ray, s.t_min, s.t_max, true, |p, _| {
            accept(p).then_some(0.0)
        })
    }

    #[test]
    fn a_packet_answers_as_each_ray_alone() {
        let bvh = Bvh::build(&boxes());
        // Accept some primitives only, so that rays pass some boxes and stop in others.
        let accept = |p: u32| bvh.order[p as usize].is_multiple_of(3);
        let mut segments = Vec::new();
        for i in 0..500 {
            let f = i as f32;
            let origin = Vec3::new(
                (f * 0.71).sin() * 3.0,
                (f * 0.13).cos() * 3.0,
                (f * 0.29).sin(),
            );
            let dir = match i % 5 {
                // Axis-parallel rays, some from a box's plane, walk alone.
                0 => Vec3::X,
                1 => Vec3::new(0.0, -1.0, 0.0),
                _ => Vec3::new((f * 0.3).cos(), 0.4, (f * 0.3).sin()).normalize(),
            };
            let t_max = if i % 4 == 0 { 2.0 } else { f32::INFINITY };
            segments.push(Segment {
                ray: Ray { origin, dir },
                t_min: 0.0,
                t_max,
            });
        }
        let (mut blocked, mut open_lanes) = (0, 0);
        for (c, chunk) in segments.chunks(PACKET).enumerate() {
            // Leave some lanes out of some packets.
            let open = if c % 3 == 0 {
                0b1010_0110_1011_0110
            } else {
                (1 << chunk.len()) - 1
            };
            let mut accepted = 0u32;
            let hit = bvh.traverse_any_packet(chunk, open, |k, p| {
                assert!(open & (1 << k) != 0, "lane {k} was left out");
                assert!(accepted & (1 << k) == 0, "lane {k} was asked again");
                let yes = accept(p);
                accepted |= u32::from(yes) << k;
                yes
            });
            assert_eq!(hit, accepted);
            for (k, s) in chunk.iter().enumerate() {
                let expected = open & (1 << k) != 0 && alone(&bvh, s, accept);
                assert_eq!(hit & (1 << k) != 0, expected, "packet {c}, lane {k}");
                blocked += usize::from(expected);
                open_lanes += usize::from(open & (1 << k) != 0);
            }
        }
        // Both answers occur often enough to mean something.
        assert!(
            blocked > 40 && blocked + 40 < open_lanes,
            "{blocked} of {open_lanes}"
        );
    }

    /// Sixteen rays whose directions have the signs `signs` (±1 an axis),
    /// from origins around the helix.
    fn one_sign(signs: Vec3, seed: f32) -> Vec<Segment> {
        (0..PACKET)
            .map(|k| {
                let f = seed + k as f32;
                let origin = Vec3::new((f * 0.71).sin() * 3.5, (f * 0.13).cos() * 3.0, f.cos());
                // Some components tiny, so that some slabs are crossed steeply.
                let size = Vec3::new(
                    0.1 + (f * 0.9).sin().abs(),
                    1e-4 + (f * 0.4).cos().abs(),
                    0.3,
                );
                Segment {
                    ray: Ray {
                        origin,
                        dir: (signs * size).normalize(),
                    },
                    t_min: 0.0,
                    t_max: if k % 3 == 0 { 1.5 } else { f32::INFINITY },
                }
            })
            .collect()
    }

    #[test]
    fn rays_of_one_sign_enter_the_same_boxes_without_comparing_planes() {
        let bvh = Bvh::build(&boxes());
        let accept = |p: u32| bvh.order[p as usize].is_multiple_of(3);
        let (mut entered, mut tested, mut blocked) = (0, 0, 0);
        for corner in 0..8 {
            let bit = |b: u32| if corner & b == 0 { 1.0 } else { -1.0 };
            let signs = Vec3::new(bit(1), bit(2), bit(4));
            let segments = one_sign(signs, corner as f32 * 17.0);
            let mut lanes = Lanes::EMPTY;
            for (k, s) in segments.iter().enumerate() {
                lanes.put(k, s, s.ray.dir.recip());
            }
            let all = (1 << PACKET) - 1;
            let down = signs.to_array().map(|s| s < 0.0);
            assert_eq!(lanes.common_signs(all), Some(down), "corner {corner}");
            let known = Lanes {
                down: Some(down),
                ..lanes
            };
            for node in &bvh.wide {
                for child in (0..4).filter(|c| node.lanes & 1 << c != 0) {
                    let (near, mask) = lanes.enter(node, child);
                    let (known_near, known_mask) = known.enter(node, child);
                    assert_eq!(known_mask, mask, "corner {corner}");
                    for k in (0..PACKET).filter(|k| mask & 1 << k != 0) {
                        assert!(known_near.0[k] == near.0[k], "corner {corner}, lane {k}");
                    }
                    entered += mask.count_ones();
                    tested += PACKET as u32;
                }
            }
            // And the walk that uses it answers as each ray alone.
            let hit = bvh.traverse_any_packet(&segments, all, |_, p| accept(p));
            for (k, s) in segments.iter().enumerate() {
                assert_eq!(
                    hit & 1 << k != 0,
                    alone(&bvh, s, accept),
                    "corner {corner}, lane {k}"
                );
            }
            blocked += hit.count_ones();
            // One ray of another sign, and the planes are compared again.
            lanes.inv_dir[corner as usize % 3].0[5] *= -1.0;
            assert_eq!(lanes.common_signs(all), None, "corner {corner}");
            assert_eq!(
                lanes.common_signs(all & !(1 << 5)),
                Some(down),
                "corner {corner}"
            );
        }
        assert!(
            entered > 200 && entered + 200 < tested,
            "{entered} of {tested}"
        );
        assert!(
            blocked > 10 && blocked + 10 < 8 * PACKET as u32,
            "{blocked} blocked"
        );
    }

    #[test]
    fn an_empty_tree_or_packet_blocks_nothing() {
        let ray = Ray {
            origin: Vec3::ZERO,
            dir: Vec3::X,
        };
        let segment = Segment {
            ray,
            t_min: 0.0,
            t_max: f32::INFINITY,
        };
        assert_eq!(
            Bvh::build(&[]).traverse_any_packet(&[segment], 1, |_, _| true),
            0
        );
        let bvh = Bvh::build(&boxes());
        assert_eq!(bvh.traverse_any_packet(&[], 0, |_, _| true), 0);
        assert_eq!(bvh.traverse_any_packet(&[segment; 3], 0, |_, _| true), 0);
    }
}
