//! `DIR/NAME-differences.png`: where in the orbit the models part. x is
//! the frame, with the light's azimuth on the top axis; y is each model's
//! difference from the reference model over the object's pixels, one curve
//! per model (and variant): the mean |Δ| above (how much of the picture
//! differs), the largest |Δ| below (where a highlight differs most, as the
//! edge-lit rim does).

use super::chart::{COLOURS, DrawError, FONT, SUPERSAMPLING, register_font};
use super::viewer::{PagePart, Series};
use image::RgbImage;
use image::imageops::{self, FilterType};
use plotters::prelude::*;

/// The plot's size in pixels.
pub const SIZE: (u32, u32) = (1000, 700);

/// A size in final-image pixels, in the supersampled drawing's pixels.
const fn px(pixels: u32) -> u32 {
    pixels * SUPERSAMPLING
}

/// The plot of `series` (against `reference`) over the frames of `part`,
/// whose lights label the top axis.
pub fn render(
    name: &str,
    reference: &str,
    part: &PagePart,
    series: &[Series],
) -> Result<RgbImage, DrawError> {
    register_font()?;
    let (width, height) = (px(SIZE.0), px(SIZE.1));
    let mut buffer = vec![255u8; (width * height * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (width, height)).into_drawing_area();
        root.fill(&WHITE)?;
        draw(&root, name, reference, part, series)?;
        root.present()?;
    }
    let big = RgbImage::from_raw(width, height, buffer)
        .ok_or_else(|| DrawError("the plot buffer is too small".into()))?;
    Ok(imageops::resize(&big, SIZE.0, SIZE.1, FilterType::Triangle))
}

fn draw(
    root: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    name: &str,
    reference: &str,
    part: &PagePart,
    series: &[Series],
) -> Result<(), DrawError> {
    let root = root.titled(
        &format!("{name}: how far each model is from {reference}"),
        (FONT, px(22)),
    )?;
    let (upper, lower) = root.split_vertically(root.dim_in_pixel().1 / 2);
    let mean: Vec<(&str, &[Option<f64>])> = series
        .iter()
        .map(|s| (s.name.as_str(), &s.mean_abs[..]))
        .collect();
    let max: Vec<(&str, &[Option<f64>])> = series
        .iter()
        .map(|s| (s.name.as_str(), &s.max_abs[..]))
        .collect();
    panel(&upper, part, &mean, "mean |Δ| on the object", true)?;
    panel(&lower, part, &max, "largest |Δ| on the object", false)?;
    Ok(())
}

/// One panel: a curve per entry of `curves`, the azimuth on top if `top`.
fn panel(
    area: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    part: &PagePart,
    curves: &[(&str, &[Option<f64>])],
    what: &str,
    top: bool,
) -> Result<(), DrawError> {
    let frames = part.lights.len().max(2) as f64;
    let high = (curves.iter())
        .flat_map(|(_, values)| values.iter().flatten())
        .fold(0.0_f64, |a, &b| a.max(b))
        .max(1e-6)
        * 1.1;
    let mut chart = ChartBuilder::on(area)
        .margin(px(12))
        .x_label_area_size(px(44))
        .top_x_label_area_size(px(if top { 40 } else { 4 }))
        .y_label_area_size(px(80))
        .build_cartesian_2d(1.0..frames, 0.0..high)?
        .set_secondary_coord(1.0..frames, 0.0..high);
    chart
        .configure_mesh()
        .x_desc("frame")
        .y_desc(format!("{what} (linear)"))
        .label_style((FONT, px(15)))
        .axis_desc_style((FONT, px(17)))
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.3}"))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    if top {
        let azimuth = |frame: &f64| {
            let index = (frame.round() as usize).clamp(1, part.lights.len().max(1)) - 1;
            let degrees = part.lights.get(index).map_or(f32::NAN, |l| l[0]);
            format!("{degrees:.0}°")
        };
        chart
            .configure_secondary_axes()
            .x_desc(match part.name.as_str() {
                "" => "light azimuth".to_owned(),
                name => format!("light azimuth ({name})"),
            })
            .label_style((FONT, px(15)))
            .axis_desc_style((FONT, px(17)))
            .x_label_formatter(&azimuth)
            .y_labels(0)
            .draw()?;
    }
    for (i, (name, values)) in curves.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        let points =
            (values.iter().enumerate()).filter_map(|(f, v)| v.map(|v| ((f + 1) as f64, v)));
        chart
            .draw_series(LineSeries::new(points, colour.stroke_width(px(2))))?
            .label(name.to_string())
            .legend(move |(x, y)| {
                PathElement::new([(x, y), (x + px(20) as i32, y)], colour.stroke_width(px(2)))
            });
    }
    let font = (FONT, px(15)).into_text_style(area);
    let mut text = (0, 0);
    for (name, _) in curves {
        let (w, h) = area.estimate_text_size(name, &font)?;
        text = (text.0.max(w), text.1.max(h));
    }
    let legend = Legend {
        width: text.0 + SWATCH + 3 * LEGEND_MARGIN,
        height: curves.len() as u32 * (text.1 + px(6)) + 2 * LEGEND_MARGIN,
    };
    let plot = chart.plotting_area().dim_in_pixel();
    chart
        .configure_series_labels()
        .label_font(font.clone())
        .legend_area_size(SWATCH + px(6))
        .margin(LEGEND_MARGIN)
        .border_style(RGBColor(150, 150, 150))
        .background_style(WHITE.mix(0.9))
        .position(legend.least_in_the_way(curves, (frames, high), plot))
        .draw()?;
    Ok(())
}

/// The legend's line sample, and its box's margin, in drawing pixels.
const SWATCH: u32 = px(20);
const LEGEND_MARGIN: u32 = px(8);

/// The legend's box, in drawing pixels.
struct Legend {
    width: u32,
    height: u32,
}

impl Legend {
    /// Where the legend hides least of the curves, in a plotting area of
    /// `plot` pixels spanning frames 1 to `frames` and values 0 to `high`:
    /// the top corners and middle, then the bottom corners, counted by the
    /// points of the curves (16 along each segment) inside each box; the
    /// first of those places on a tie.
    fn least_in_the_way(
        &self,
        curves: &[(&str, &[Option<f64>])],
        (frames, high): (f64, f64),
        (width, height): (u32, u32),
    ) -> SeriesLabelPosition {
        let (w, h) = (f64::from(width), f64::from(height));
        let to_pixel = |frame: f64, value: f64| {
            let x = (frame - 1.0) / (frames - 1.0).max(1e-9) * w;
            (x, (1.0 - value / high) * h)
        };
        let mut points = Vec::new();
        for (_, values) in curves {
            let defined = values
                .iter()
                .enumerate()
                .map(|(f, v)| v.map(|v| ((f + 1) as f64, v)));
            let defined: Vec<Option<(f64, f64)>> = defined.collect();
            for pair in defined.windows(2) {
                if let [Some(a), Some(b)] = pair {
                    points.extend((0..16).map(|k| {
                        let t = f64::from(k) / 16.0;
                        to_pixel(a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
                    }));
                }
            }
        }
        let (m, lw, lh) = (
            f64::from(LEGEND_MARGIN),
            f64::from(self.width),
            f64::from(self.height),
        );
        let places = [
            (SeriesLabelPosition::UpperLeft, (m, m)),
            (SeriesLabelPosition::UpperMiddle, ((w - lw) / 2.0, m)),
            (SeriesLabelPosition::UpperRight, (w - m - lw, m)),
            (SeriesLabelPosition::LowerLeft, (m, h - m - lh)),
            (SeriesLabelPosition::LowerRight, (w - m - lw, h - m - lh)),
        ];
        let hidden = |&(x0, y0): &(f64, f64)| {
            (points.iter())
                .filter(|&&(x, y)| (x0..=x0 + lw).contains(&x) && (y0..=y0 + lh).contains(&y))
                .count()
        };
        let mut best = (usize::MAX, SeriesLabelPosition::UpperLeft);
        for (place, corner) in places {
            let count = hidden(&corner);
            if count < best.0 {
                best = (count, place);
            }
        }
        best.1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn place(values: &[f64]) -> SeriesLabelPosition {
        let values: Vec<Option<f64>> = values.iter().copied().map(Some).collect();
        let legend = Legend {
            width: 200,
            height: 60,
        };
        legend.least_in_the_way(&[("a", &values)], (values.len() as f64, 1.0), (1000, 300))
    }

    fn name(place: SeriesLabelPosition) -> &'static str {
        match place {
            SeriesLabelPosition::UpperLeft => "upper left",
            SeriesLabelPosition::UpperMiddle => "upper middle",
            SeriesLabelPosition::UpperRight => "upper right",
            SeriesLabelPosition::LowerLeft => "lower left",
            SeriesLabelPosition::LowerRight => "lower right",
            _ => "elsewhere",
        }
    }

    #[test]
    fn the_legend_goes_where_the_curves_are_not() {
        // Lambert against Torrance-Sparrow over an orbit: high at both
        // ends, low when the light is behind.
        let valley = [0.95, 0.9, 0.6, 0.2, 0.1, 0.2, 0.6, 0.9, 0.95];
        assert_eq!(name(place(&valley)), "upper middle");
        // The largest difference: a peak in the middle.
        let peak = [0.05, 0.1, 0.3, 0.9, 0.95, 0.9, 0.3, 0.1, 0.05];
        assert_eq!(name(place(&peak)), "upper left");
        // High but on the right.
        let falling = [0.95, 0.9, 0.9, 0.9, 0.9, 0.9, 0.5, 0.1, 0.1];
        assert_eq!(name(place(&falling)), "upper right");
        // High everywhere: below it.
        assert_eq!(name(place(&[0.9; 9])), "lower left");
    }
}
