//! The adaptive render's decision: from the whole frame's first pass,
//! which pixels get refined ([`refined_pixels`]; the criterion is in
//! [`super::adaptive`] and docs/sampling.md).
//!
//! Both tests compare a pixel with a neighbour, and both are symmetric, so
//! each pair of neighbours is compared once and marks both pixels. Rows
//! are taken in chunks, so that the pairs between two rows of a chunk are
//! compared once too, and each comparison is a pass along a row of plain
//! arrays that the compiler vectorises: the decision visits every pixel of
//! every frame, and it was a quarter of an adaptive frame's time when each
//! pixel looked at its 8 neighbours in turn. Two background pixels never
//! call for samples, so each pass covers only the span of its rows from
//! the first pixel that hit something to the last ([`occupied`]): a
//! third of the bench orbit's frame is background.

use super::adaptive::{FirstRow, MISS, PARTIAL};
use crate::plan::{REFINE_TOLERANCE, REFINE_TURN_COS};
use glam::Vec3;
use rayon::prelude::*;
use std::ops::Range;

/// The rows a task decides: the pairs across a chunk's edge are compared by
/// both chunks, 1 row in 16.
const CHUNK_ROWS: usize = 16;

/// The pixels to refine in each row of the frame whose first pass is
/// `rows`, in order. `exact`: the coverage is exact (the orthographic
/// sphere), so that a neighbour off the object does not call for samples.
/// A pixel is refined where its centre is flagged [`PARTIAL`]; where it
/// and one of its 8 neighbours hit different things ([`disagree`]); or
/// where it and a horizontal or vertical neighbour hit the same thing and
/// differ in value ([`varies`]) or in normal ([`turns`]).
pub(super) fn refined_pixels(rows: &[FirstRow], models: usize, exact: bool) -> Vec<Vec<u32>> {
    let height = rows.len();
    (0..height.div_ceil(CHUNK_ROWS))
        .into_par_iter()
        .flat_map_iter(|chunk| {
            let first = chunk * CHUNK_ROWS;
            let chunk = Chunk::new(rows, first..(first + CHUNK_ROWS).min(height), models);
            chunk.decide(exact)
        })
        .collect()
}

/// Whether two neighbours' centres hit different things, their partial
/// flags aside; with the exact coverage, a miss differs from nothing.
#[inline(always)]
fn disagree(a: u32, b: u32, exact: bool) -> bool {
    ((a ^ b) & !PARTIAL != 0) & !(exact & ((a == MISS) | (b == MISS)))
}

/// Whether a horizontal or vertical pair of neighbours that hit `a` and
/// `b` calls for samples: they [`disagree`], or they hit the same and
/// some model's value `varied` ([`varies`], [`any_model`]) or the normal
/// `turned` ([`turns`]). Without a branch, so that a row of pairs is
/// decided in SIMD lanes.
#[inline(always)]
fn differ(a: u32, b: u32, varied: bool, turned: bool, exact: bool) -> bool {
    disagree(a, b, exact) | (a == b) & (a != MISS) & (varied | turned)
}

/// For each pair, whether some model's value varies: `values` holds the
/// `models` flags of each pair in turn. The usual model counts have their
/// own loop, whose groups the compiler unrolls and vectorises; with the
/// count known only at run time, this pass was most of the decision's
/// time.
fn any_model(values: &[bool], models: usize, out: &mut [bool]) {
    fn groups<const M: usize>(values: &[bool], out: &mut [bool]) {
        for (out, group) in out.iter_mut().zip(values.chunks_exact(M)) {
            *out = group.iter().fold(false, |any, &v| any | v);
        }
    }
    match models {
        1 => out.copy_from_slice(&values[..out.len()]),
        2 => groups::<2>(values, out),
        3 => groups::<3>(values, out),
        4 => groups::<4>(values, out),
        5 => groups::<5>(values, out),
        6 => groups::<6>(values, out),
        _ => {
            for (out, group) in out.iter_mut().zip(values.chunks_exact(models)) {
                *out = group.iter().any(|&v| v);
            }
        }
    }
}

/// Whether two neighbours' unit normals turn by more than the angle whose
/// cosine is [`REFINE_TURN_COS`]: a fold, a rolled lip or a crease
/// between their centres, where a feature narrower than a pixel (the
/// teapot's lit lip under its lid) can lie that neither centre sees.
#[inline(always)]
fn turns(a: Vec3, b: Vec3) -> bool {
    a.dot(b) < REFINE_TURN_COS
}

/// [`turns`] for each pair of `a` and `b` into `out`; where the rows have
/// no normals (the orthographic sphere), none.
fn turned(out: &mut [bool], a: Option<&[Vec3]>, b: Option<&[Vec3]>) {
    match a.zip(b) {
        Some((a, b)) => {
            for ((out, &a), &b) in out.iter_mut().zip(a).zip(b) {
                *out = turns(a, b);
            }
        }
        None => out.fill(false),
    }
}

/// Whether two neighbours' values of one model, r + g + b each, differ by
/// more than [`REFINE_TOLERANCE`] of max(1, either value's mean), or either
/// is not finite: a centre whose sum overflowed (lights and coefficients
/// near their limits) compares as no larger than ∞ and as nothing at all
/// when NaN, yet its samples may be finite.
#[inline(always)]
fn varies(a: f32, b: f32) -> bool {
    !(a.is_finite() & b.is_finite()) | ((a - b).abs() > REFINE_TOLERANCE * a.max(b).max(3.0))
}

/// The pixels of a row from the first whose centre hit something to the
/// last; empty where none did.
fn occupied(hits: &[u32]) -> Range<usize> {
    let Some(start) = hits.iter().position(|&hit| hit != MISS) else {
        return 0..0;
    };
    let end = hits.iter().rposition(|&hit| hit != MISS).unwrap_or(start);
    start..end + 1
}

/// The smallest range that holds both `a` and `b`; empty where both are.
fn hull(a: Range<usize>, b: Range<usize>) -> Range<usize> {
    match (a.is_empty(), b.is_empty()) {
        (true, _) => b,
        (_, true) => a,
        _ => a.start.min(b.start)..a.end.max(b.end),
    }
}

/// The pairs (x, x + 1) of a row `width` wide with either pixel in
/// `span`, by x; empty where `span` is.
fn pairs_of(span: &Range<usize>, width: usize) -> Range<usize> {
    if span.is_empty() {
        return 0..0;
    }
    span.start.saturating_sub(1)..span.end.min(width.saturating_sub(1))
}

/// The rows `rows` of a frame being decided, with a mark per pixel.
struct Chunk<'f, 'r> {
    frame: &'f [FirstRow<'r>],
    rows: std::ops::Range<usize>,
    models: usize,
    width: usize,
    /// `marks[(y − rows.start) · width + x]`: pixel (x, y) is refined.
    marks: Vec<bool>,
    /// `spans[y − rows.start + 1]`: row y's [`occupied`] pixels, for the
    /// chunk's rows and the one each side of them.
    spans: Vec<Range<usize>>,
    /// Each pair's outcome along a row: pixel x against x + 1.
    pairs: Vec<bool>,
    /// Each pair's outcome between a row and the next: pixel x against the
    /// one below, against x + 1 below, and x + 1 against x below.
    across: [Vec<bool>; 3],
    /// For each value of a row's pairs in a span, from the span's start,
    /// whether it varies from its pair's.
    values: Vec<bool>,
    /// For each of a row's pairs in a span, from the span's start, whether
    /// some model's value varies ([`any_model`] of `values`).
    varied: Vec<bool>,
    /// For each of a row's pairs in a span, from the span's start, whether
    /// the normal turns between them.
    normals: Vec<bool>,
}

impl<'f, 'r> Chunk<'f, 'r> {
    fn new(frame: &'f [FirstRow<'r>], rows: std::ops::Range<usize>, models: usize) -> Self {
        let width = frame[0].hits.len();
        let around = rows.start.saturating_sub(1)..(rows.end + 1).min(frame.len());
        let mut spans = vec![0..0; rows.len() + 2];
        for y in around {
            spans[y + 1 - rows.start] = occupied(frame[y].hits);
        }
        Chunk {
            marks: vec![false; rows.len() * width],
            spans,
            pairs: vec![false; width.saturating_sub(1)],
            across: [width, width.saturating_sub(1), width.saturating_sub(1)]
                .map(|len| vec![false; len]),
            values: vec![false; width * models],
            varied: vec![false; width],
            normals: vec![false; width],
            frame,
            rows,
            models,
            width,
        }
    }

    /// Mark every pixel of the chunk that is refined, and list them row by
    /// row.
    fn decide(mut self, exact: bool) -> impl Iterator<Item = Vec<u32>> {
        let below = self.rows.start.saturating_sub(1);
        let above = (self.rows.end + 1).min(self.frame.len());
        for y in self.rows.clone() {
            self.partial(y);
            self.along(y, exact);
        }
        for y in below..above - 1 {
            self.across(y, exact);
        }
        let width = self.width;
        let marks = self.marks;
        (0..self.rows.len()).map(move |row| {
            let marks = &marks[row * width..][..width];
            (0..width as u32).filter(|&x| marks[x as usize]).collect()
        })
    }

    /// Row `y`'s [`occupied`] pixels: `y` is in the chunk or next to it.
    fn span(&self, y: usize) -> Range<usize> {
        self.spans[y + 1 - self.rows.start].clone()
    }

    /// Row `y`'s marks, if the chunk holds it.
    fn marks(&mut self, y: usize) -> Option<&mut [bool]> {
        let row = y
            .checked_sub(self.rows.start)
            .filter(|_| y < self.rows.end)?;
        Some(&mut self.marks[row * self.width..][..self.width])
    }

    /// Mark row `y`'s pixels flagged [`PARTIAL`].
    fn partial(&mut self, y: usize) {
        let span = self.span(y);
        let hits = &self.frame[y].hits[span.clone()];
        let marks = &mut self.marks(y).expect("a row of the chunk")[span];
        for (mark, &hit) in marks.iter_mut().zip(hits) {
            *mark |= hit & PARTIAL != 0;
        }
    }

    /// Compare each pixel of row `y` with the next one; mark both where
    /// they disagree or vary.
    fn along(&mut self, y: usize, exact: bool) {
        let FirstRow {
            sums,
            hits,
            normals,
            ..
        } = self.frame[y];
        let (width, models) = (self.width, self.models);
        let pairs = pairs_of(&self.span(y), width);
        if pairs.is_empty() {
            return;
        }
        let turned_at = &mut self.normals[..pairs.len()];
        let (a, b) = (pairs.start, pairs.start + 1);
        turned(
            turned_at,
            normals.map(|n| &n[a..]),
            normals.map(|n| &n[b..]),
        );
        let values = &mut self.values[..pairs.len() * models];
        let (sums, next) = (
            &sums[pairs.start * models..],
            &sums[(pairs.start + 1) * models..],
        );
        for ((out, &a), &b) in values.iter_mut().zip(sums).zip(next) {
            *out = varies(a, b);
        }
        let varied = &mut self.varied[..pairs.len()];
        any_model(values, models, varied);
        let pixels = hits[pairs.start..].iter().zip(&hits[pairs.start + 1..]);
        let outcomes = &mut self.pairs[pairs.clone()];
        for (pair, (((&a, &b), &varied), &turned)) in outcomes
            .iter_mut()
            .zip(pixels.zip(&*varied).zip(&*turned_at))
        {
            *pair = differ(a, b, varied, turned, exact);
        }
        let marks = &mut self.marks[(y - self.rows.start) * width..][..width];
        for (mark, &pair) in marks[pairs.clone()]
            .iter_mut()
            .zip(&self.pairs[pairs.clone()])
        {
            *mark |= pair;
        }
        for (mark, &pair) in marks[pairs.start + 1..].iter_mut().zip(&self.pairs[pairs]) {
            *mark |= pair;
        }
    }

    /// Compare each pixel of row `y` with the three of row `y + 1` it
    /// touches (the one below for both tests, the diagonal ones for
    /// [`disagree`]); mark both pixels of each pair where the chunk holds
    /// their row.
    fn across(&mut self, y: usize, exact: bool) {
        let (row, next) = (self.frame[y], self.frame[y + 1]);
        let (sums, hits, sums_below, below) = (row.sums, row.hits, next.sums, next.hits);
        let (width, models) = (self.width, self.models);
        let span = hull(self.span(y), self.span(y + 1));
        let diagonals = pairs_of(&span, width);
        if span.is_empty() {
            return;
        }
        let values = &mut self.values[..span.len() * models];
        let (sums, sums_below) = (
            &sums[span.start * models..],
            &sums_below[span.start * models..],
        );
        for ((out, &a), &b) in values.iter_mut().zip(sums).zip(sums_below) {
            *out = varies(a, b);
        }
        let turned_at = &mut self.normals[..span.len()];
        let at_span = |normals: Option<&'r [Vec3]>| normals.map(|n| &n[span.start..]);
        turned(turned_at, at_span(row.normals), at_span(next.normals));
        let [vertical, down_right, down_left] = &mut self.across;
        let varied = &mut self.varied[..span.len()];
        any_model(values, models, varied);
        let pixels = hits[span.clone()].iter().zip(&below[span.clone()]);
        for (pair, (((&a, &b), &varied), &turned)) in vertical[span.clone()]
            .iter_mut()
            .zip(pixels.zip(&*varied).zip(&*turned_at))
        {
            *pair = differ(a, b, varied, turned, exact);
        }
        // (x, y) against (x + 1, y + 1), and (x + 1, y) against (x, y + 1).
        for x in diagonals.clone() {
            down_right[x] = disagree(hits[x], below[x + 1], exact);
            down_left[x] = disagree(hits[x + 1], below[x], exact);
        }
        let [vertical, down_right, down_left] = std::mem::take(&mut self.across);
        // Row y's pixel x meets x + 1 below through down_right[x], and its
        // pixel x + 1 meets x below through down_left[x]; row y + 1 the
        // other way round.
        for (row, (to_next, from_next)) in [
            (y, (&down_right, &down_left)),
            (y + 1, (&down_left, &down_right)),
        ] {
            let Some(marks) = self.marks(row) else {
                continue;
            };
            for (mark, &pair) in marks[span.clone()].iter_mut().zip(&vertical[span.clone()]) {
                *mark |= pair;
            }
            for (mark, &pair) in marks[diagonals.clone()]
                .iter_mut()
                .zip(&to_next[diagonals.clone()])
            {
                *mark |= pair;
            }
            let from = &from_next[diagonals.clone()];
            for (mark, &pair) in marks[diagonals.start + 1..].iter_mut().zip(from) {
                *mark |= pair;
            }
        }
        self.across = [vertical, down_right, down_left];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::mix;

    /// The criterion as the docs state it, pixel by pixel: its 8
    /// neighbours for [`disagree`], its 4 for [`varies`] and [`turns`].
    fn one_by_one(frame: &[FirstRow], models: usize, exact: bool) -> Vec<Vec<u32>> {
        let (height, width) = (frame.len() as i64, frame[0].hits.len() as i64);
        let at = |x: i64, y: i64| (0..width).contains(&x) && (0..height).contains(&y);
        (0..height)
            .map(|y| {
                (0..width)
                    .filter(|&x| {
                        let own = frame[y as usize].hits[x as usize];
                        let sums = |x: i64, y: i64| {
                            &frame[y as usize].sums[x as usize * models..][..models]
                        };
                        let normal =
                            |x: i64, y: i64| frame[y as usize].normals.map(|n| n[x as usize]);
                        let geometric = (-1..=1).flat_map(|dy| (-1..=1).map(move |dx| (dx, dy)));
                        let shading = [(-1, 0), (1, 0), (0, -1), (0, 1)];
                        own & PARTIAL != 0
                            || geometric
                                .filter(|&(dx, dy)| at(x + dx, y + dy))
                                .any(|(dx, dy)| {
                                    disagree(
                                        own,
                                        frame[(y + dy) as usize].hits[(x + dx) as usize],
                                        exact,
                                    )
                                })
                            || shading.iter().filter(|(dx, dy)| at(x + dx, y + dy)).any(
                                |&(dx, dy)| {
                                    let other = frame[(y + dy) as usize].hits[(x + dx) as usize];
                                    let turned = (normal(x, y).zip(normal(x + dx, y + dy)))
                                        .is_some_and(|(a, b)| turns(a, b));
                                    own == other
                                        && own != MISS
                                        && (turned
                                            || (sums(x, y).iter().zip(sums(x + dx, y + dy)))
                                                .any(|(&a, &b)| varies(a, b)))
                                },
                            )
                    })
                    .map(|x| x as u32)
                    .collect()
            })
            .collect()
    }

    #[test]
    fn a_centre_that_is_not_finite_is_refined() {
        for value in [f32::INFINITY, f32::NEG_INFINITY, f32::NAN] {
            for exact in [false, true] {
                // 5×5 of one object and one value, the middle centre not finite.
                let hits = vec![1u32; 5];
                let normals = vec![Vec3::Z; 5];
                let mut sums = vec![vec![1.0f32; 5]; 5];
                sums[2][2] = value;
                let frame: Vec<FirstRow> = (sums.iter())
                    .map(|sums| FirstRow {
                        sums,
                        hits: &hits,
                        normals: (!exact).then_some(normals.as_slice()),
                        shadowed: None,
                    })
                    .collect();
                let refined = refined_pixels(&frame, 1, exact);
                let expected = |y: u32| match y {
                    1 | 3 => vec![2],
                    2 => vec![1, 2, 3],
                    _ => vec![],
                };
                for (y, row) in refined.iter().enumerate() {
                    assert_eq!(*row, expected(y as u32), "{value}, row {y}, exact {exact}");
                }
            }
        }
    }

    #[test]
    fn each_pair_compared_once_refines_what_each_pixel_against_its_neighbours_does() {
        let mut counter = 0u64;
        let mut next = || {
            counter = counter.wrapping_add(0x9E37_79B9_7F4A_7C15);
            mix(counter)
        };
        // Sizes across the chunks' edges, a row or a column alone.
        for (width, height, models) in [
            (1, 1, 1),
            (1, 40, 2),
            (37, 1, 4),
            (9, 33, 3),
            (64, 17, 4),
            (23, 19, 5),
            (30, 18, 6),
            (11, 21, 7),
        ] {
            for exact in [false, true] {
                // Few distinct hits and values, mostly the same, so that
                // every case occurs and most pixels are not refined.
                // Background runs at each end of half the rows, as around
                // a disc: up to a quarter of the row, or all of a row 1 or
                // 2 pixels wide.
                let hits: Vec<Vec<u32>> = (0..height)
                    .map(|_| {
                        let run = |n: u64| (n % 2) as usize * (n / 2) as usize % (width / 4 + 2);
                        let (left, right) = (run(next()), run(next()));
                        (0..width)
                            .map(|x| match next() % 100 {
                                _ if x < left || x + right >= width => MISS,
                                0 => MISS,
                                1 => 1 | PARTIAL,
                                2 => 2,
                                _ => 1,
                            })
                            .collect()
                    })
                    .collect();
                let sums: Vec<Vec<f32>> = (0..height)
                    .map(|_| {
                        let values = [0.0, 1.0, 2.9, 3.0, 3.2, 10.4];
                        (0..width * models)
                            .map(|_| *values.get(next() as usize % 150).unwrap_or(&10.0))
                            .collect()
                    })
                    .collect();
                // Mostly one normal; a few tilted by 5° (no turn) and by
                // 40° (a turn). The sphere's rows (exact) have none.
                let tilted = |degrees: f32| {
                    let (sin, cos) = degrees.to_radians().sin_cos();
                    Vec3::new(sin, 0.0, cos)
                };
                let normals: Vec<Vec<Vec3>> = (0..height)
                    .map(|_| {
                        (0..width)
                            .map(|_| match next() % 60 {
                                0 => tilted(40.0),
                                1 | 2 => tilted(5.0),
                                _ => Vec3::Z,
                            })
                            .collect()
                    })
                    .collect();
                let frame: Vec<FirstRow> = (sums.iter().zip(&hits).zip(&normals))
                    .map(|((sums, hits), normals)| FirstRow {
                        sums,
                        hits,
                        normals: (!exact).then_some(normals.as_slice()),
                        shadowed: None,
                    })
                    .collect();
                let expected = one_by_one(&frame, models, exact);
                let refined: usize = expected.iter().map(Vec::len).sum();
                assert!(
                    refined < width * height || width * height == 1,
                    "every pixel of {width}×{height} refined: the test would prove little"
                );
                assert_eq!(
                    refined_pixels(&frame, models, exact),
                    expected,
                    "{width}×{height}, {models} models, exact {exact}"
                );
            }
        }
    }
}
