//! The trade as a picture: a panel for each model, the error it is judged
//! on (ꟻLIP for a frame, flicker over a run) against milliseconds per frame
//! (log scale), every configuration a labelled point, the model's Pareto
//! front joined and drawn in the model's colour.

use super::{Judged, Row, Tradeoff};
use crate::output::chart::{COLOURS, DrawError, FONT, SUPERSAMPLING, register_font};
use image::RgbImage;
use image::imageops::{self, FilterType};
use plotters::coord::Shift;
use plotters::prelude::*;

/// The plot's size in pixels.
pub const SIZE: (u32, u32) = (1400, 1000);

const OTHER: RGBColor = RGBColor(110, 110, 110);

/// A size in final-image pixels, in the supersampled drawing's pixels.
const fn px(pixels: u32) -> u32 {
    pixels * SUPERSAMPLING
}

/// The plot of `tradeoff`, drawn at `SUPERSAMPLING` times [`SIZE`] and
/// filtered down (plotters' bitmap lines are not anti-aliased).
pub fn render(tradeoff: &Tradeoff) -> Result<RgbImage, DrawError> {
    register_font()?;
    let (width, height) = (px(SIZE.0), px(SIZE.1));
    let mut buffer = vec![255u8; (width * height * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (width, height)).into_drawing_area();
        root.fill(&WHITE)?;
        let title = format!(
            "{} {}: error against time, each model against its own reference ({}×{})",
            tradeoff.scene,
            tradeoff.frames_label(),
            tradeoff.size.0,
            tradeoff.size.1
        );
        let body = root
            .margin(px(10), 0, 0, 0)
            .titled(&title, (FONT, px(24)))?;
        let columns = tradeoff.models.len().clamp(1, 2);
        let rows = tradeoff.models.len().div_ceil(columns).max(1);
        let panels = body.split_evenly((rows, columns));
        for (index, (&kind, panel)) in tradeoff.models.iter().zip(&panels).enumerate() {
            let rows: Vec<&Row> = tradeoff.rows_of(kind).collect();
            let colour = COLOURS[index % COLOURS.len()];
            draw(panel, kind.name(), &rows, tradeoff.judged(), colour)?;
        }
        root.present()?;
    }
    let big = RgbImage::from_raw(width, height, buffer)
        .ok_or_else(|| DrawError("the plot buffer is too small".into()))?;
    Ok(imageops::resize(&big, SIZE.0, SIZE.1, FilterType::Triangle))
}

/// The x range (ms, log scale) and y range (the error) holding every point with
/// room for the labels: half a decade either side, 15 % above.
fn ranges(points: &[(f64, f64)]) -> ((f64, f64), (f64, f64)) {
    let fold = |f: fn(&(f64, f64)) -> f64, start: f64, pick: fn(f64, f64) -> f64| {
        points.iter().map(f).fold(start, pick)
    };
    let low = fold(|p| p.0, f64::INFINITY, f64::min).max(1e-3);
    let high = fold(|p| p.0, 0.0, f64::max).max(low * 10.0);
    let top = fold(|p| p.1, 0.0, f64::max).max(1e-3);
    ((low / 2.0, high * 2.0), (0.0, top * 1.15))
}

/// One model's panel: its rows' `judged` error, its front in `colour`.
fn draw(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    model: &str,
    rows: &[&Row],
    judged: Judged,
    colour: RGBColor,
) -> Result<(), DrawError> {
    let points: Vec<(f64, f64)> = rows.iter().map(|r| (r.ms, judged.error(r))).collect();
    let ((x0, x1), (y0, y1)) = ranges(&points);
    let mut chart = ChartBuilder::on(area)
        .caption(model, (FONT, px(22)).into_font().color(&colour))
        .margin(px(14))
        .x_label_area_size(px(48))
        .y_label_area_size(px(72))
        .build_cartesian_2d((x0..x1).log_scale(), y0..y1)?;
    chart
        .configure_mesh()
        .x_desc("milliseconds per frame (log scale, median)")
        .y_desc(judged.name())
        .label_style((FONT, px(14)))
        .axis_desc_style((FONT, px(15)))
        .x_label_formatter(&|v| format!("{v}"))
        .y_label_formatter(&|v| format!("{v:.4}"))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    let mut front: Vec<(f64, f64)> = (rows.iter().zip(&points))
        .filter(|(row, _)| row.pareto)
        .map(|(_, &p)| p)
        .collect();
    front.sort_by(|a, b| a.0.total_cmp(&b.0));
    let corners: Vec<(i32, i32)> = front.iter().map(|p| chart.backend_coord(p)).collect();
    let lines: Vec<Segment> = corners.windows(2).map(|w| (w[0], w[1])).collect();
    chart.draw_series(LineSeries::new(front, colour.stroke_width(px(2))))?;
    let font = (FONT, px(13)).into_text_style(area);
    let pixels: Vec<(i32, i32)> = points.iter().map(|&p| chart.backend_coord(&p)).collect();
    let mut taken = Taken {
        dots: pixels.iter().map(|&(x, y)| dot(x, y)).collect(),
        labels: Vec::new(),
        lines,
    };
    let edges = chart.plotting_area().get_pixel_range();
    for ((row, &point), &(x, y)) in rows.iter().zip(&points).zip(&pixels) {
        let ink = if row.pareto { colour } else { OTHER };
        let label = format!("{} ({:.1} ms)", row.configuration.name, row.ms);
        let (w, h) = area.estimate_text_size(&label, &font)?;
        let offset = place((x, y), (w as i32, h as i32), &edges, &taken);
        let rect = Rect::label((x, y), offset, (w as i32, h as i32));
        taken.labels.push(rect);
        // A label pushed away from its point is tied back to it.
        let near = (x.clamp(rect.x0, rect.x1) - x, y.clamp(rect.y0, rect.y1) - y);
        let tied = near.0.pow(2) + near.1.pow(2) > (2 * px(8) as i32).pow(2);
        let leader = tied.then(|| PathElement::new(vec![(0, 0), near], ink.stroke_width(px(1))));
        chart.draw_series(std::iter::once(
            EmptyElement::at(point)
                + Circle::new((0, 0), px(5), ink.filled())
                + Text::new(label, offset, font.color(&ink)),
        ))?;
        chart.draw_series(leader.map(|line| EmptyElement::at(point) + line))?;
    }
    Ok(())
}

/// A label's or a point's box in drawing pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Rect {
    x0: i32,
    y0: i32,
    x1: i32,
    y1: i32,
}

impl Rect {
    /// The box of a label of `size` drawn at `offset` from its point at `at`.
    fn label(at: (i32, i32), offset: (i32, i32), size: (i32, i32)) -> Rect {
        let (x0, y0) = (at.0 + offset.0, at.1 + offset.1);
        Rect {
            x0,
            y0,
            x1: x0 + size.0,
            y1: y0 + size.1,
        }
    }

    /// The area the two share (0 if they do not overlap).
    fn overlap(&self, other: &Rect) -> i64 {
        let w = self.x1.min(other.x1) - self.x0.max(other.x0);
        let h = self.y1.min(other.y1) - self.y0.max(other.y0);
        i64::from(w.max(0)) * i64::from(h.max(0))
    }

    /// Whether the segment from `a` to `b` passes through the box
    /// (Liang–Barsky clipping: some part of it lies inside).
    fn crossed_by(&self, (a, b): Segment) -> bool {
        let (dx, dy) = (f64::from(b.0 - a.0), f64::from(b.1 - a.1));
        let (mut enter, mut leave) = (0f64, 1f64);
        let sides = [
            (-dx, f64::from(a.0 - self.x0)),
            (dx, f64::from(self.x1 - a.0)),
            (-dy, f64::from(a.1 - self.y0)),
            (dy, f64::from(self.y1 - a.1)),
        ];
        for (p, q) in sides {
            if p == 0.0 {
                if q < 0.0 {
                    return false;
                }
            } else if p < 0.0 {
                enter = enter.max(q / p);
            } else {
                leave = leave.min(q / p);
            }
        }
        enter < leave
    }
}

/// A line between two points in drawing pixels: a piece of the front.
type Segment = ((i32, i32), (i32, i32));

/// What a label keeps off: the points' dots, the labels placed so far and
/// the front's lines.
struct Taken {
    dots: Vec<Rect>,
    labels: Vec<Rect>,
    lines: Vec<Segment>,
}

impl Taken {
    /// How much of what is there a label at `r` covers: the labels' area
    /// it shares, and for each dot it touches or line through it, its
    /// whole `area` (a label may half hide another, never a point or the
    /// front).
    fn covered(&self, r: &Rect, area: i64) -> i64 {
        let labels: i64 = self.labels.iter().map(|p| p.overlap(r)).sum();
        let dots = self.dots.iter().filter(|d| d.overlap(r) > 0).count();
        let lines = self
            .lines
            .iter()
            .filter(|&&line| r.crossed_by(line))
            .count();
        labels + (dots + lines) as i64 * area
    }
}

/// The box a point's dot covers.
fn dot(x: i32, y: i32) -> Rect {
    let r = px(7) as i32;
    Rect {
        x0: x - r,
        y0: y - r,
        x1: x + r,
        y1: y + r,
    }
}

/// Where a label of `size` goes relative to its point at `at`: the first of
/// above-right, below-right, above-left, below-left, right and left
/// (further out each round) that covers nothing `taken` and stays within
/// the plot's `edges` (x, then y), off the axes' tick labels (a point at no
/// error sits on the x axis, and a label below it ran into the axis's
/// numbers). In a cluster where every spot is taken, the one that covers
/// the least of it ([`Taken::covered`]).
fn place(
    at: (i32, i32),
    size: (i32, i32),
    (xs, ys): &(std::ops::Range<i32>, std::ops::Range<i32>),
    taken: &Taken,
) -> (i32, i32) {
    let gap = px(8) as i32;
    let candidates = (0..6).flat_map(|round| {
        let lift = round * size.1;
        let (right, left) = (gap + round * gap, -size.0 - gap - round * gap);
        [
            (gap, -size.1 - gap - lift),
            (gap, gap + lift),
            (-size.0 - gap, -size.1 - gap - lift),
            (-size.0 - gap, gap + lift),
            (right, -size.1 / 2),
            (left, -size.1 / 2),
        ]
    });
    let inside =
        |r: &Rect| xs.start <= r.x0 && r.x1 <= xs.end && ys.start <= r.y0 && r.y1 <= ys.end;
    let area = i64::from(size.0) * i64::from(size.1);
    let mut best = ((gap, -size.1 - gap), i64::MAX);
    for offset in candidates {
        let r = Rect::label(at, offset, size);
        if !inside(&r) {
            continue;
        }
        let cost = taken.covered(&r, area);
        if cost == 0 {
            return offset;
        }
        if cost < best.1 {
            best = (offset, cost);
        }
    }
    best.0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The box from (x0, y0) to (x1, y1).
    fn rect(x0: i32, y0: i32, x1: i32, y1: i32) -> Rect {
        Rect { x0, y0, x1, y1 }
    }

    /// These labels placed, nothing else.
    fn labels(labels: &[Rect]) -> Taken {
        Taken {
            dots: Vec::new(),
            labels: labels.to_vec(),
            lines: Vec::new(),
        }
    }

    #[test]
    fn labels_avoid_each_other_and_the_edges() {
        let size = (100, 20);
        let edges = (0..1000, 0..1000);
        // Nothing in the way: above and to the right.
        let free = place((500, 500), size, &edges, &labels(&[]));
        assert!(free.0 > 0 && free.1 < 0);
        // The right-hand spots taken: to the left.
        let taken = [rect(500, 400, 700, 600)];
        let left = place((500, 500), size, &edges, &labels(&taken));
        assert!(left.0 < 0, "{left:?}");
        // Near the right edge: to the left.
        let edge = place((950, 500), size, &edges, &labels(&[]));
        assert!(edge.0 < 0, "{edge:?}");
        // Near the left edge, with the right-hand spots taken: below, to the right.
        let taken = [rect(50, 380, 200, 500)];
        let low = place((50, 500), size, &edges, &labels(&taken));
        assert!(low.0 > 0 && low.1 > 0, "{low:?}");
        // On the bottom edge (no error), with the spot above-right taken:
        // above-left, not below into the x axis's tick labels.
        let taken = [rect(500, 900, 700, 1000)];
        let bottom = place((500, 1000), size, &edges, &labels(&taken));
        assert!(bottom.0 < 0 && bottom.1 < 0, "{bottom:?}");
        // At the top edge: below.
        let top = place((500, 5), size, &edges, &labels(&[]));
        assert!(top.1 > 0, "{top:?}");
        assert!(5 + top.1 + size.1 <= 1000);
    }

    #[test]
    fn labels_keep_off_the_front() {
        let (size, edges) = ((100, 20), (0..1000, 0..1000));
        // The front leaves the point up and to the right, through the
        // first spot, and down to the right through the second.
        let lines = [((500, 500), (700, 380)), ((500, 500), (700, 600))];
        let taken = Taken {
            lines: lines.to_vec(),
            ..labels(&[])
        };
        let spot = place((500, 500), size, &edges, &taken);
        let r = rect(500 + spot.0, 500 + spot.1, 600 + spot.0, 520 + spot.1);
        assert!(!lines.iter().any(|&l| r.crossed_by(l)), "{spot:?}");
        assert!(spot.0 < 0, "{spot:?}: the left is free");
    }

    /// A label would rather cover more of other labels than any point.
    #[test]
    fn labels_keep_off_the_points() {
        let (size, edges) = ((100, 20), (0..1000, 0..1000));
        // Labels cover all but the band 468..490, into which the spots
        // above the point (500, 500) reach; a point sits in each of them.
        let taken = Taken {
            dots: vec![rect(530, 470, 540, 480), rect(450, 470, 460, 480)],
            labels: vec![rect(0, 0, 1000, 468), rect(0, 490, 1000, 1000)],
            lines: Vec::new(),
        };
        let spot = place((500, 500), size, &edges, &taken);
        let r = rect(500 + spot.0, 500 + spot.1, 600 + spot.0, 520 + spot.1);
        let hidden = taken.dots.iter().filter(|d| d.overlap(&r) > 0).count();
        assert_eq!(hidden, 0, "{spot:?} hides a point");
    }

    #[test]
    fn a_full_cluster_takes_the_least_covered_spot() {
        let (size, edges) = ((100, 20), (0..1000, 0..1000));
        // Everything is taken: every spot covers as much, so the first,
        // above-right.
        let full = place((500, 500), size, &edges, &labels(&[rect(0, 0, 1000, 1000)]));
        assert!(full.0 > 0 && full.1 < 0, "{full:?}");
        // All but a band as high as a label through the point: the label
        // sits in it, beside the point.
        let band = [rect(0, 0, 1000, 490), rect(0, 510, 1000, 1000)];
        let beside = place((500, 500), size, &edges, &labels(&band));
        assert!(beside.0 > 0 && beside.1 == -size.1 / 2, "{beside:?}");
        // The band half as high: the spot that covers least of the rest.
        let narrow = [rect(0, 0, 1000, 495), rect(0, 505, 1000, 1000)];
        let least = place((500, 500), size, &edges, &labels(&narrow));
        assert_eq!(least.1, -size.1 / 2, "{least:?}");
    }

    #[test]
    fn segments_cross_boxes_they_pass_through_only() {
        let r = rect(100, 100, 200, 150);
        assert!(r.crossed_by(((0, 0), (300, 250))));
        assert!(r.crossed_by(((150, 0), (150, 300))));
        assert!(r.crossed_by(((120, 120), (130, 130))), "wholly inside");
        assert!(!r.crossed_by(((0, 0), (90, 300))));
        assert!(!r.crossed_by(((0, 200), (300, 200))));
        assert!(!r.crossed_by(((210, 0), (400, 100))));
    }
}
