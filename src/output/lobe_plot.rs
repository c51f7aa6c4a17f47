//! `hilight lobe` as a picture: the polar plots of the paper's Figures 5 and 6.
//!
//! One panel per angle of incidence, side by side. Each model's curve puts
//! the light reflected towards θe at that distance from the origin, in the
//! direction θe from the normal (x = value·sin θe, y = value·cos θe), on
//! equal x and y scales so that the diffuse half circle is round. The panel
//! also draws the surface, the normal, the incoming light ray (from the left)
//! and the mirror direction (dashed). The samples at exactly θe = ±90°,
//! where the models define s = 0, are in the CSV but not drawn.

use super::chart::{COLOURS, DrawError, FONT, SUPERSAMPLING, register_font};
use crate::brdf::lobe::Lobe;
use image::RgbImage;
use image::imageops::{self, FilterType};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf32;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The size of one panel in pixels.
pub const PANEL_SIZE: (u32, u32) = (900, 500);

const REFERENCE: RGBColor = RGBColor(90, 90, 90);
const LIGHT: RGBColor = RGBColor(200, 150, 0);

type Chart<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf32, RangedCoordf32>>;
type Area<'b> = DrawingArea<BitMapBackend<'b>, Shift>;

/// Draw `lobes` side by side into an image of [`PANEL_SIZE`] per lobe,
/// titled with `material` and each lobe's incidence. The panels are drawn
/// at [`SUPERSAMPLING`] times the size and filtered down, which smooths the
/// curves and the text (plotters' bitmap lines are not anti-aliased).
pub fn render(lobes: &[Lobe], material: &str) -> Result<RgbImage, DrawError> {
    register_font()?;
    let panels =
        u32::try_from(lobes.len().max(1)).map_err(|_| DrawError("too many panels".into()))?;
    let (width, height) = (PANEL_SIZE.0 * panels, PANEL_SIZE.1);
    let (big_width, big_height) = (width * SUPERSAMPLING, height * SUPERSAMPLING);
    let mut buffer = vec![255u8; (big_width * big_height * 3) as usize];
    {
        let root =
            BitMapBackend::with_buffer(&mut buffer, (big_width, big_height)).into_drawing_area();
        root.fill(&WHITE)?;
        let areas = root.split_evenly((1, lobes.len().max(1)));
        for (area, lobe) in areas.iter().zip(lobes) {
            draw_panel(area, lobe, material)?;
        }
        root.present()?;
    }
    let big = RgbImage::from_raw(big_width, big_height, buffer)
        .ok_or_else(|| DrawError("the plot buffer is too small".into()))?;
    Ok(imageops::resize(&big, width, height, FilterType::Triangle))
}

/// A size in final-image pixels, in the supersampled drawing's pixels.
const fn px(pixels: u32) -> u32 {
    pixels * SUPERSAMPLING
}

/// The curve as (x, y) points. The samples at exactly ±90° are left out: the
/// eye is in the surface plane there and the models define s = 0, which would
/// draw a spurious stroke along the surface from the grazing value.
fn polar_points(exit_deg: &[f32], values: &[f32]) -> Vec<(f32, f32)> {
    exit_deg
        .iter()
        .zip(values)
        .filter(|(angle, _)| angle.abs() < 90.0)
        .map(|(&angle, &value)| {
            let (sin, cos) = f64::from(angle).to_radians().sin_cos();
            (value * sin as f32, value * cos as f32)
        })
        .collect()
}

/// The largest |x| and y over the curves (at least a small positive size).
fn extent(curves: &[Vec<(f32, f32)>]) -> (f32, f32) {
    let points = curves.iter().flatten();
    let x = points.clone().fold(1e-3f32, |m, p| m.max(p.0.abs()));
    let y = points.fold(1e-3f32, |m, p| m.max(p.1));
    (x, y)
}

/// Axis ranges (half width, bottom, top) holding ±`x` and [0, `y`] with some
/// room, with one data unit the same number of pixels on both axes of a
/// `pixels` plotting area. The bottom 5 % is below the surface, for its hatching.
fn equal_scale_ranges((x, y): (f32, f32), pixels: (u32, u32)) -> (f32, f32, f32) {
    let (w, h) = (pixels.0.max(1) as f32, pixels.1.max(1) as f32);
    let units_per_pixel = (2.12 * x / w).max(1.2 * y / h);
    let height = h * units_per_pixel;
    (0.5 * w * units_per_pixel, -0.05 * height, 0.95 * height)
}

/// A tick label with as many decimals as a tenth of `span` needs, and no "-0".
fn tick_label(value: f32, span: f32) -> String {
    let decimals = (-(span / 10.0).log10().floor()).clamp(0.0, 6.0) as usize;
    let text = format!("{value:.decimals$}");
    if text.trim_start_matches(['-', '0', '.']).is_empty() {
        text.trim_start_matches('-').to_string()
    } else {
        text
    }
}

/// The plotting area's coordinates: (half width, bottom, top) and data units per pixel.
#[derive(Clone, Copy, Debug)]
struct Frame {
    half_width: f32,
    bottom: f32,
    top: f32,
    units_per_pixel: f32,
}

fn draw_panel(area: &Area<'_>, lobe: &Lobe, material: &str) -> Result<(), DrawError> {
    let title = format!("{material}; light at {}° incidence", lobe.incidence_deg);
    // ab_glyph draws glyphs above the box plotters lays out: leave room on top.
    let area = area
        .margin(px(12), 0, 0, 0)
        .titled(&title, (FONT, px(22)))?;
    let curves: Vec<Vec<(f32, f32)>> = (lobe.curves.iter())
        .map(|c| polar_points(&lobe.exit_deg, &c.values))
        .collect();
    let mut builder = ChartBuilder::on(&area);
    builder
        .margin(px(10))
        .margin_right(px(24))
        .x_label_area_size(px(58))
        .y_label_area_size(px(66));
    let pixels = builder
        .build_cartesian_2d(0f32..1f32, 0f32..1f32)?
        .plotting_area()
        .dim_in_pixel();
    let (half_width, bottom, top) = equal_scale_ranges(extent(&curves), pixels);
    let frame = Frame {
        half_width,
        bottom,
        top,
        units_per_pixel: (top - bottom) / pixels.1.max(1) as f32,
    };
    let mut chart = builder.build_cartesian_2d(-half_width..half_width, bottom..top)?;
    draw_axes(&mut chart, &frame)?;
    draw_references(&mut chart, lobe.incidence_deg, &frame)?;
    draw_curves(&mut chart, lobe, &curves)?;
    Ok(())
}

fn draw_axes(chart: &mut Chart<'_, '_>, frame: &Frame) -> Result<(), DrawError> {
    let x_span = 2.0 * frame.half_width;
    let y_span = frame.top - frame.bottom;
    let x_label = move |v: &f32| tick_label(*v, x_span);
    let y_label = move |v: &f32| tick_label(*v, y_span);
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(9)
        .y_labels(6)
        .x_label_formatter(&x_label)
        .y_label_formatter(&y_label)
        .x_desc("along the surface:  value · sin θe")
        .y_desc("along the normal:  value · cos θe")
        .label_style((FONT, px(16)))
        .axis_desc_style((FONT, px(18)))
        .axis_style(BLACK.stroke_width(px(1)))
        .set_all_tick_mark_size(px(5))
        .draw()?;
    Ok(())
}

fn draw_curves<'a>(
    chart: &mut Chart<'a, 'a>,
    lobe: &Lobe,
    curves: &[Vec<(f32, f32)>],
) -> Result<(), DrawError> {
    for (i, (curve, points)) in lobe.curves.iter().zip(curves).enumerate() {
        let style = COLOURS[i % COLOURS.len()].stroke_width(px(3));
        chart
            .draw_series(LineSeries::new(points.iter().copied(), style))?
            .label(curve.label.as_str())
            .legend(move |(x, y)| PathElement::new([(x, y), (x + px(30) as i32, y)], style));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .margin(px(10))
        .legend_area_size(px(36))
        .label_font((FONT, px(18)))
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK.mix(0.4).stroke_width(px(1)))
        .draw()?;
    Ok(())
}

/// The surface line, with hatching below it.
fn draw_surface(chart: &mut Chart<'_, '_>, frame: &Frame) -> Result<(), DrawError> {
    let (half_width, bottom) = (frame.half_width, frame.bottom);
    let spacing = px(16) as f32 * frame.units_per_pixel;
    let hatch = REFERENCE.stroke_width(px(1));
    chart.draw_series((0..=(2.0 * half_width / spacing) as i32).map(|k| {
        let x = -half_width + (k as f32 + 0.5) * spacing;
        PathElement::new([(x, 0.0), (x + 0.8 * bottom, 0.8 * bottom)], hatch)
    }))?;
    let surface = [(-half_width, 0.0), (half_width, 0.0)];
    chart.draw_series([PathElement::new(surface, BLACK.stroke_width(px(2)))])?;
    Ok(())
}

/// The surface, the normal (dotted), the light's arrow from the left and the
/// mirror direction (dashed), with their labels.
fn draw_references(
    chart: &mut Chart<'_, '_>,
    incidence_deg: f32,
    frame: &Frame,
) -> Result<(), DrawError> {
    draw_surface(chart, frame)?;
    let (half_width, top, unit) = (frame.half_width, frame.top, frame.units_per_pixel);
    let (sin, cos) = incidence_deg.to_radians().sin_cos();
    let reach = (half_width / sin.max(1e-6)).min(top / cos.max(1e-6));
    let dash = |style: ShapeStyle, end: (f32, f32), length: u32| {
        DashedLineSeries::new([(0.0, 0.0), end], px(length), px(6), style)
    };
    chart.draw_series(dash(REFERENCE.stroke_width(px(1)), (0.0, 0.92 * top), 6))?;
    let mirror = (0.92 * reach * sin, 0.92 * reach * cos);
    // Within a few degrees of normal incidence the mirror direction is the normal.
    let show_mirror = incidence_deg >= 4.0;
    if show_mirror {
        chart.draw_series(dash(REFERENCE.stroke_width(px(2)), mirror, 12))?;
    }
    let tail = (-0.75 * reach * sin, 0.75 * reach * cos);
    draw_light_arrow(chart, tail, unit)?;
    let gap = px(8) as f32 * unit;
    let label = |text: &str, (x, y): (f32, f32), h: HPos| {
        let style = TextStyle::from((FONT, px(18)).into_font()).pos(Pos::new(h, VPos::Bottom));
        Text::new(text.to_string(), (x + gap, y + gap), style)
    };
    // Near the right edge the mirror's label goes above its end, else beside it.
    let mirror_side = if mirror.0 > 0.7 * half_width {
        HPos::Right
    } else {
        HPos::Left
    };
    chart.draw_series([
        label("N", (0.0, 0.92 * top), HPos::Left),
        label("light", tail, HPos::Left),
    ])?;
    if show_mirror {
        chart.draw_series([label("mirror", mirror, mirror_side)])?;
    }
    Ok(())
}

/// The incoming ray: from `tail` to the origin, with an arrowhead at the origin.
fn draw_light_arrow(
    chart: &mut Chart<'_, '_>,
    tail: (f32, f32),
    unit: f32,
) -> Result<(), DrawError> {
    let (head, half) = (px(20) as f32 * unit, px(7) as f32 * unit);
    // The unit vector of travel, from the light towards the origin.
    let length = tail.0.hypot(tail.1).max(f32::MIN_POSITIVE);
    let (dx, dy) = (-tail.0 / length, -tail.1 / length);
    let base = (-dx * head, -dy * head);
    let shaft = [tail, base];
    chart.draw_series([PathElement::new(shaft, LIGHT.stroke_width(px(3)))])?;
    let tip = [
        (0.0, 0.0),
        (base.0 - dy * half, base.1 + dx * half),
        (base.0 + dy * half, base.1 - dx * half),
    ];
    chart.draw_series([Polygon::new(tip, LIGHT.filled())])?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_have_equal_scales_and_hold_the_extent() {
        let (w, h) = (800u32, 380u32);
        for extent in [(1.0, 1.0), (3.0, 0.5), (0.2, 2.0)] {
            let (half, bottom, top) = equal_scale_ranges(extent, (w, h));
            let (sx, sy) = (2.0 * half / w as f32, (top - bottom) / h as f32);
            assert!((sx - sy).abs() < 1e-5 * sx, "{extent:?}");
            assert!(half >= extent.0 && top >= extent.1 && bottom < 0.0);
        }
    }

    #[test]
    fn tick_labels_have_no_negative_zero() {
        assert_eq!(tick_label(-1e-8, 2.0), "0.0");
        assert_eq!(tick_label(-0.4, 2.0), "-0.4");
        assert_eq!(tick_label(2.5, 6.0), "2.5");
        assert_eq!(tick_label(20.0, 200.0), "20");
    }
}
