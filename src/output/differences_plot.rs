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
    chart
        .configure_series_labels()
        .label_font((FONT, px(15)))
        .border_style(RGBColor(150, 150, 150))
        .background_style(WHITE.mix(0.9))
        .position(SeriesLabelPosition::UpperLeft)
        .draw()?;
    Ok(())
}
