//! Text drawn into RGB images with the embedded DejaVu Sans (ab_glyph
//! rasterises the outlines; the coverage is blended over the background).

use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};
use image::{Rgb, RgbImage};

/// DejaVu Sans (assets/fonts, under its licence LICENSE-DejaVu.txt), built
/// into the binary so that labels never depend on the system's fonts.
pub const FONT_BYTES: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// The smallest size text is shrunk to when it does not fit its box.
pub const MIN_PX: f32 = 9.0;

/// The embedded font.
pub fn font() -> FontRef<'static> {
    // The bytes are the shipped DejaVuSans.ttf, a valid font: a test parses them.
    FontRef::try_from_slice(FONT_BYTES).unwrap_or_else(|_| unreachable!("DejaVuSans.ttf parses"))
}

/// The width in pixels of `text` at `px`.
pub fn width(font: &FontRef<'_>, text: &str, px: f32) -> f32 {
    let scaled = font.as_scaled(PxScale::from(px));
    let mut width = 0.0;
    let mut previous = None;
    for ch in text.chars() {
        let id = scaled.glyph_id(ch);
        if let Some(previous) = previous {
            width += scaled.kern(previous, id);
        }
        width += scaled.h_advance(id);
        previous = Some(id);
    }
    width
}

/// The size at most `px` at which `text` is at most `max_width` wide.
pub fn fitting_px(font: &FontRef<'_>, text: &str, px: f32, max_width: f32) -> f32 {
    let natural = width(font, text, px);
    if natural <= max_width || natural <= 0.0 {
        px
    } else {
        (px * max_width / natural).max(MIN_PX)
    }
}

/// Where a line of text goes in its box.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Align {
    /// From the box's left edge.
    Left,
    /// Centred in the box.
    Centre,
    /// Ending at the box's right edge.
    Right,
}

/// Draw `text` in `colour` with its baseline at `baseline`, within
/// [x, x + box_width) as `align` says, shrunk to fit the box; pixels outside
/// the image are skipped.
#[allow(clippy::too_many_arguments)]
pub fn draw(
    image: &mut RgbImage,
    font: &FontRef<'_>,
    text: &str,
    px: f32,
    (x, box_width): (u32, u32),
    baseline: u32,
    align: Align,
    colour: [u8; 3],
) {
    let px = fitting_px(font, text, px, box_width as f32);
    let scaled = font.as_scaled(PxScale::from(px));
    let text_width = width(font, text, px);
    let start = match align {
        Align::Left => x as f32,
        Align::Centre => x as f32 + (box_width as f32 - text_width).max(0.0) / 2.0,
        Align::Right => x as f32 + (box_width as f32 - text_width).max(0.0),
    };
    let mut caret = start;
    let mut previous = None;
    for ch in text.chars() {
        let id = scaled.glyph_id(ch);
        if let Some(previous) = previous {
            caret += scaled.kern(previous, id);
        }
        let glyph = id.with_scale_and_position(px, point(caret, baseline as f32));
        caret += scaled.h_advance(id);
        previous = Some(id);
        let Some(outline) = font.outline_glyph(glyph) else {
            continue; // a space
        };
        let bounds = outline.px_bounds();
        outline.draw(|gx, gy, coverage| {
            let px_x = bounds.min.x as i64 + i64::from(gx);
            let px_y = bounds.min.y as i64 + i64::from(gy);
            blend(image, px_x, px_y, colour, coverage);
        });
    }
}

/// `colour` over the pixel at (x, y) with opacity `coverage`.
fn blend(image: &mut RgbImage, x: i64, y: i64, colour: [u8; 3], coverage: f32) {
    let (Ok(x), Ok(y)) = (u32::try_from(x), u32::try_from(y)) else {
        return;
    };
    if x >= image.width() || y >= image.height() {
        return;
    }
    let a = coverage.clamp(0.0, 1.0);
    let Rgb(old) = *image.get_pixel(x, y);
    let mix = |o: u8, c: u8| (f32::from(o) * (1.0 - a) + f32::from(c) * a + 0.5) as u8;
    image.put_pixel(
        x,
        y,
        Rgb([
            mix(old[0], colour[0]),
            mix(old[1], colour[1]),
            mix(old[2], colour[2]),
        ]),
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_font_parses_and_text_has_width() {
        let font = font();
        let w = width(&font, "torrance-sparrow", 16.0);
        assert!(w > 80.0 && w < 200.0, "{w}");
        assert_eq!(width(&font, "", 16.0), 0.0);
        assert!(fitting_px(&font, "torrance-sparrow", 16.0, w / 2.0) < 9.0 + 8.0);
    }

    #[test]
    fn drawn_text_marks_its_box_only() {
        let font = font();
        let mut image = RgbImage::new(200, 40);
        draw(
            &mut image,
            &font,
            "edge lit",
            18.0,
            (10, 180),
            28,
            Align::Left,
            [255; 3],
        );
        let lit =
            |x0: u32, x1: u32| (x0..x1).any(|x| (0..40).any(|y| image.get_pixel(x, y).0[0] > 128));
        assert!(lit(10, 100));
        assert!(!lit(0, 9));
        assert!(!lit(150, 200));
    }
}
