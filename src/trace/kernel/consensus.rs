//! A refined pixel's shadow rays that its neighbourhood already answers.
//!
//! The first pass of an adaptive frame casts the shadow rays of every
//! pixel's centre, and keeps which were cast and which of those were
//! blocked ([`Shadowed`]). A refined pixel's samples lie among its centre
//! and its 8 neighbours' centres. Where every one of those 9 that hit
//! something cast a ray towards light j and none was blocked, no edge of
//! j's shadows passes between them, and the refined samples that face j
//! take it as reaching them instead of casting their own rays
//! ([`consensus`]). Elsewhere every sample casts its ray: where a centre's
//! ray was blocked, a shadow edge may cross the neighbourhood; where a
//! centre that hit something faces away from j, so does the terminator, and
//! a shadow can begin at it unseen.
//!
//! Only the lit answer is taken, never the blocked one. A lit sliver
//! between shadowed centres is common: the grazing rim at a silhouette, lit
//! from behind while the body next to it is in its own shadow, or a rolled
//! lip under a lid. On the 48 frames of the adaptive teapot orbit, taking
//! both answers darkened such rims by up to 0.18; taking the lit one only
//! left the frames as close to the 64-sample reference as casting every
//! ray (docs/sampling.md). What it leaves out is a shadow narrower than the
//! spacing of the centres that falls between them, which the first pass
//! misses too wherever the pixel is not refined for another reason.
//!
//! The consensus is a function of the whole frame's first pass, as the
//! decision is, so a frame keeps the same bits for any thread count, any
//! split into bands, and with or without the trace-once cache.

use super::adaptive::{FirstRow, LIT_LIGHTS, MISS};

/// The shadow rays of a pixel's centre towards the first [`LIT_LIGHTS`]
/// lights: which were cast, and which of those were blocked, a bit a light.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(super) struct Shadowed {
    cast: u8,
    blocked: u8,
}

impl Shadowed {
    /// Record the ray towards light `light`, `blocked` or not.
    #[inline]
    pub(super) fn add(&mut self, light: usize, blocked: bool) {
        if light < LIT_LIGHTS {
            self.cast |= 1 << light;
            self.blocked |= u8::from(blocked) << light;
        }
    }

    /// The rays of both.
    #[inline]
    pub(super) fn union(self, other: Shadowed) -> Shadowed {
        Shadowed {
            cast: self.cast | other.cast,
            blocked: self.blocked | other.blocked,
        }
    }
}

/// The lights a refined pixel's neighbourhood shows reaching it, a bit a
/// light: its samples' shadow rays towards them are not cast.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Consensus {
    lit: u8,
}

impl Consensus {
    /// No light known to reach the pixel: every shadow ray is cast.
    pub(super) const NONE: Consensus = Consensus { lit: 0 };

    /// Whether light `light` (its index in the frame) is known to reach
    /// the pixel.
    #[inline]
    pub(super) fn reaches(self, light: usize) -> bool {
        light < LIT_LIGHTS && self.lit & 1 << light != 0
    }

    /// Whether no light is known to reach the pixel.
    #[inline]
    pub(super) fn is_none(self) -> bool {
        self.lit == 0
    }
}

/// The lights that pixel (x, y)'s neighbourhood in the first pass `rows`
/// shows reaching it: those towards which every centre of the 3×3 block
/// around it that hit something cast a shadow ray, none of them blocked;
/// none where the rows keep no [`Shadowed`] rays (the sphere's kernel).
pub(super) fn consensus(rows: &[FirstRow], (x, y): (u32, u32)) -> Consensus {
    let (x, y) = (x as usize, y as usize);
    let width = rows[y].hits.len();
    // The lights every centre that hit something cast a ray towards, and
    // those any ray reached or found blocked.
    let (mut cast, mut reached, mut blocked) = (u8::MAX, 0, 0);
    for row in &rows[y.saturating_sub(1)..(y + 2).min(rows.len())] {
        let Some(shadowed) = row.shadowed else {
            return Consensus::NONE;
        };
        let columns = x.saturating_sub(1)..(x + 2).min(width);
        for (&hit, centre) in row.hits[columns.clone()].iter().zip(&shadowed[columns]) {
            if hit == MISS {
                continue;
            }
            cast &= centre.cast;
            reached |= centre.cast & !centre.blocked;
            blocked |= centre.cast & centre.blocked;
        }
    }
    Consensus {
        lit: cast & reached & !blocked,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What a centre hit and cast: `None` a miss, else its rays.
    type Centre = Option<Shadowed>;

    /// Light 0's ray: cast and reached, cast and blocked, or not cast.
    const REACHED: Centre = Some(Shadowed {
        cast: 1,
        blocked: 0,
    });
    const BLOCKED: Centre = Some(Shadowed {
        cast: 1,
        blocked: 1,
    });
    const FACING_AWAY: Centre = Some(Shadowed {
        cast: 0,
        blocked: 0,
    });

    /// The consensus at (x, y) of a first pass whose centres are `grid`,
    /// row by row.
    fn at(grid: &[&[Centre]], (x, y): (u32, u32)) -> Consensus {
        let hits: Vec<Vec<u32>> = (grid.iter())
            .map(|row| {
                row.iter()
                    .map(|c| if c.is_some() { 1 } else { MISS })
                    .collect()
            })
            .collect();
        let shadowed: Vec<Vec<Shadowed>> = (grid.iter())
            .map(|row| row.iter().map(|c| c.unwrap_or_default()).collect())
            .collect();
        let rows: Vec<FirstRow> = (hits.iter().zip(&shadowed))
            .map(|(hits, shadowed)| FirstRow {
                sums: &[],
                hits,
                normals: None,
                shadowed: Some(shadowed),
            })
            .collect();
        consensus(&rows, (x, y))
    }

    const R: Centre = REACHED;

    #[test]
    fn a_light_every_centre_around_saw_reaches_the_pixel() {
        let grid: &[&[Centre]] = &[&[R, R, R, R], &[R, R, R, R], &[R, R, R, R]];
        assert!(at(grid, (1, 1)).reaches(0));
        // At the frame's corner, the 4 centres there.
        assert!(at(grid, (3, 2)).reaches(0));
        // A miss (the background beside a silhouette) does not count.
        let grid: &[&[Centre]] = &[&[None, R, R], &[None, R, R], &[None, None, R]];
        assert!(at(grid, (1, 1)).reaches(0));
        // Light 1 was cast towards by none of them.
        assert!(!at(grid, (1, 1)).reaches(1));
    }

    #[test]
    fn one_blocked_or_facing_away_centre_keeps_every_ray() {
        for odd in [BLOCKED, FACING_AWAY] {
            for k in 0..9 {
                let mut cells = [R; 9];
                cells[k] = odd;
                let grid: &[&[Centre]] = &[&cells[0..3], &cells[3..6], &cells[6..9]];
                assert_eq!(at(grid, (1, 1)), Consensus::NONE, "{odd:?} at {k}");
            }
        }
        // Outside the 3×3 block, it does not matter.
        let grid: &[&[Centre]] = &[&[R, R, R, BLOCKED], &[R, R, R, FACING_AWAY]];
        assert!(at(grid, (1, 1)).reaches(0));
        assert!(at(grid, (1, 0)).reaches(0));
    }

    #[test]
    fn a_blocked_neighbourhood_is_not_taken_as_blocked() {
        // A lit sliver can lie between shadowed centres (the rim lit from
        // behind): every ray is cast.
        let grid: &[&[Centre]] = &[&[BLOCKED; 3], &[BLOCKED; 3], &[BLOCKED; 3]];
        assert_eq!(at(grid, (1, 1)), Consensus::NONE);
    }

    #[test]
    fn nothing_is_known_without_a_centre_or_past_the_recorded_lights() {
        let grid: &[&[Centre]] = &[&[None; 3], &[None; 3], &[None; 3]];
        assert_eq!(at(grid, (1, 1)), Consensus::NONE);
        let mut all = Shadowed::default();
        for light in 0..10 {
            all.add(light, false);
        }
        let a = Some(all);
        let grid: &[&[Centre]] = &[&[a; 3], &[a; 3], &[a; 3]];
        let known = at(grid, (1, 1));
        assert!((0..LIT_LIGHTS).all(|light| known.reaches(light)));
        assert!((LIT_LIGHTS..40).all(|light| !known.reaches(light)));
    }

    #[test]
    fn the_sphere_kernel_keeps_no_rays_and_knows_nothing() {
        let hits = [1u32; 3];
        let row = FirstRow {
            sums: &[],
            hits: &hits,
            normals: None,
            shadowed: None,
        };
        assert_eq!(consensus(&[row; 3], (1, 1)), Consensus::NONE);
    }
}
