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
    chart.draw_series(LineSeries::new(front, colour.stroke_width(px(2))))?;
    let font = (FONT, px(13)).into_text_style(area);
    let pixels: Vec<(i32, i32)> = points.iter().map(|&p| chart.backend_coord(&p)).collect();
    let mut placed: Vec<Rect> = pixels.iter().map(|&(x, y)| dot(x, y)).collect();
    let edges = chart.plotting_area().get_pixel_range();
    for ((row, &point), &(x, y)) in rows.iter().zip(&points).zip(&pixels) {
        let ink = if row.pareto { colour } else { OTHER };
        let label = format!("{} ({:.1} ms)", row.configuration.name, row.ms);
        let (w, h) = area.estimate_text_size(&label, &font)?;
        let offset = place((x, y), (w as i32, h as i32), &edges, &placed);
        placed.push(Rect {
            x0: x + offset.0,
            y0: y + offset.1,
            x1: x + offset.0 + w as i32,
            y1: y + offset.1 + h as i32,
        });
        chart.draw_series(std::iter::once(
            EmptyElement::at(point)
                + Circle::new((0, 0), px(5), ink.filled())
                + Text::new(label, offset, font.color(&ink)),
        ))?;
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
    fn overlaps(&self, other: &Rect) -> bool {
        self.x0 < other.x1 && other.x0 < self.x1 && self.y0 < other.y1 && other.y0 < self.y1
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
/// above-right, below-right, above-left, below-left (further out each round)
/// that overlaps no box already `placed` and stays within the plot's `edges`
/// (x, then y), off the axes' tick labels (a point at no error sits on the
/// x axis, and a label below it ran into the axis's numbers).
fn place(
    at: (i32, i32),
    size: (i32, i32),
    (xs, ys): &(std::ops::Range<i32>, std::ops::Range<i32>),
    placed: &[Rect],
) -> (i32, i32) {
    let gap = px(8) as i32;
    let candidates = (0..5).flat_map(|round| {
        let lift = round * size.1;
        [
            (gap, -size.1 - gap - lift),
            (gap, gap + lift),
            (-size.0 - gap, -size.1 - gap - lift),
            (-size.0 - gap, gap + lift),
        ]
    });
    let fits = |&(dx, dy): &(i32, i32)| {
        let rect = Rect {
            x0: at.0 + dx,
            y0: at.1 + dy,
            x1: at.0 + dx + size.0,
            y1: at.1 + dy + size.1,
        };
        let inside = xs.start <= rect.x0 && rect.x1 <= xs.end;
        inside
            && ys.start <= rect.y0
            && rect.y1 <= ys.end
            && !placed.iter().any(|p| p.overlaps(&rect))
    };
    let candidates: Vec<(i32, i32)> = candidates.collect();
    // Where every spot is taken, above-right, overlapping.
    candidates
        .iter()
        .copied()
        .find(fits)
        .unwrap_or((gap, -size.1 - gap))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The box from (x0, y0) to (x1, y1).
    fn rect(x0: i32, y0: i32, x1: i32, y1: i32) -> Rect {
        Rect { x0, y0, x1, y1 }
    }

    #[test]
    fn labels_avoid_each_other_and_the_edges() {
        let size = (100, 20);
        let edges = (0..1000, 0..1000);
        // Nothing in the way: above and to the right.
        let free = place((500, 500), size, &edges, &[]);
        assert!(free.0 > 0 && free.1 < 0);
        // The right-hand spots taken: to the left.
        let taken = [rect(500, 400, 700, 600)];
        let left = place((500, 500), size, &edges, &taken);
        assert!(left.0 < 0, "{left:?}");
        // Near the right edge: to the left.
        let edge = place((950, 500), size, &edges, &[]);
        assert!(edge.0 < 0, "{edge:?}");
        // Near the left edge, with the right-hand spots taken: below, to the right.
        let taken = [rect(50, 380, 200, 500)];
        let low = place((50, 500), size, &edges, &taken);
        assert!(low.0 > 0 && low.1 > 0, "{low:?}");
        // On the bottom edge (no error), with the spot above-right taken:
        // above-left, not below into the x axis's tick labels.
        let taken = [rect(500, 900, 700, 1000)];
        let bottom = place((500, 1000), size, &edges, &taken);
        assert!(bottom.0 < 0 && bottom.1 < 0, "{bottom:?}");
        // At the top edge: below.
        let top = place((500, 5), size, &edges, &[]);
        assert!(top.1 > 0, "{top:?}");
        assert!(5 + top.1 + size.1 <= 1000);
    }
}
