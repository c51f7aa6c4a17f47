//! Drawing comparison frames: the cells tone-mapped or in false colour,
//! the labels, the title, the scale bar, and contact sheets of a few frames.

use super::grid::{GAP, GridLayout, Rect};
use super::plan::{Cell, CellSource, ComparePlan};
use crate::film::{Encoder, Framebuffers};
use crate::output::text::{self, Align};
use crate::scene::Difference;
use ab_glyph::FontRef;
use image::{Rgb, RgbImage, imageops};
use std::cell::OnceCell;

const BACKGROUND: [u8; 3] = [24, 24, 24];
/// Background of the label strips.
const LABEL_BACKGROUND: [u8; 3] = [44, 44, 44];
/// Text colour.
const INK: [u8; 3] = [235, 235, 235];
/// The second line of a label.
const SECOND_INK: [u8; 3] = [170, 170, 170];

impl ComparePlan {
    /// Every cell's image from `films[variant]`, row by row. A model's
    /// cell is `shown[variant][model]` (RGB8, in this plan's tone map) where
    /// the variant has it, and is tone-mapped from the film where not.
    pub fn cell_images(&self, films: &[Framebuffers], shown: &[&[Vec<u8>]]) -> Vec<Vec<RgbImage>> {
        // The tone map as a table, built at most once a grid: the formula
        // per pixel took a tenth of the teapot orbit's render.
        let encoder = OnceCell::new();
        self.cells
            .iter()
            .map(|row| {
                row.iter()
                    .map(|cell| self.cell_image(cell.source, films, shown, &encoder))
                    .collect()
            })
            .collect()
    }

    fn cell_image(
        &self,
        source: CellSource,
        films: &[Framebuffers],
        shown: &[&[Vec<u8>]],
        encoder: &OnceCell<Encoder>,
    ) -> RgbImage {
        match (source, self.difference) {
            (CellSource::Model { variant, model }, _) => {
                let film = &films[variant];
                let image = (shown.get(variant).and_then(|images| images.get(model)))
                    .and_then(|rgb| RgbImage::from_raw(film.width, film.height, rgb.clone()));
                image.unwrap_or_else(|| {
                    model_image(film, model, encoder.get_or_init(|| self.tone.encoder()))
                })
            }
            (CellSource::Difference { variant }, Some(d)) => difference_image(&films[variant], d),
            (CellSource::Difference { variant }, None) => {
                RgbImage::new(films[variant].width, films[variant].height)
            }
        }
    }

    /// The comparison frame: `title` over the labelled `images` (from
    /// [`ComparePlan::cell_images`]) and the scale bar.
    pub fn compose(&self, images: &[Vec<RgbImage>], title: &str) -> RgbImage {
        let labels: Vec<Vec<(String, String)>> = self
            .cells
            .iter()
            .map(|row| {
                row.iter()
                    .map(|c| (c.title.clone(), c.subtitle.clone()))
                    .collect()
            })
            .collect();
        self.draw(images, &labels, title)
    }

    /// The cell images of a comparison frame made by [`ComparePlan::compose`]
    /// from cells of `width` × `height`, cut back out of it: the same pixels
    /// (`compose` copies them verbatim), so that the contact sheet can be
    /// made from the frames on disk.
    pub fn cells_of(&self, frame: &RgbImage, width: u32, height: u32) -> Vec<Vec<RgbImage>> {
        let layout = self.layout(width, height);
        (self.cells.iter().enumerate())
            .map(|(r, row)| {
                (0..row.len() as u32)
                    .map(|c| {
                        let cell = layout.cell(r as u32, c);
                        imageops::crop_imm(frame, cell.x, cell.y, cell.width, cell.height)
                            .to_image()
                    })
                    .collect()
            })
            .collect()
    }

    /// The contact sheet: a row per cell of the grid (each variant and
    /// model, and each difference), a column per frame of `frames`.
    pub fn contact_sheet(&self, frames: &[(u32, Vec<Vec<RgbImage>>)], title: &str) -> RgbImage {
        let cells: Vec<&Cell> = self.cells.iter().flatten().collect();
        let images: Vec<Vec<RgbImage>> = (0..cells.len())
            .map(|i| {
                frames
                    .iter()
                    .filter_map(|(_, grid)| grid.iter().flatten().nth(i).cloned())
                    .collect()
            })
            .collect();
        let labels = cells
            .iter()
            .map(|cell| {
                frames
                    .iter()
                    .map(|(frame, _)| {
                        let second = match cell.subtitle.as_str() {
                            "" => format!("frame {frame}"),
                            variant => format!("{variant} · frame {frame}"),
                        };
                        (cell.title.clone(), second)
                    })
                    .collect()
            })
            .collect::<Vec<Vec<_>>>();
        self.draw(&images, &labels, title)
    }

    fn draw(
        &self,
        images: &[Vec<RgbImage>],
        labels: &[Vec<(String, String)>],
        title: &str,
    ) -> RgbImage {
        let (width, height) = images
            .first()
            .and_then(|row| row.first())
            .map_or((1, 1), |i| (i.width(), i.height()));
        let layout = GridLayout {
            rows: images.len() as u32,
            columns: images.iter().map(Vec::len).max().unwrap_or(0) as u32,
            cell_width: width,
            cell_height: height,
            footer: self.difference.is_some(),
        };
        let (w, h) = layout.size();
        let mut canvas = RgbImage::from_pixel(w, h, Rgb(BACKGROUND));
        let font = text::font();
        let bar = layout.title();
        text::draw(
            &mut canvas,
            &font,
            title,
            18.0,
            (GAP + 4, bar.width - 2 * GAP - 8),
            23,
            Align::Left,
            INK,
        );
        for (r, (row, row_labels)) in images.iter().zip(labels).enumerate() {
            for (c, (image, (first, second))) in row.iter().zip(row_labels).enumerate() {
                let (r, c) = (r as u32, c as u32);
                draw_label(&mut canvas, &font, layout.label(r, c), first, second);
                let cell = layout.cell(r, c);
                imageops::replace(&mut canvas, image, i64::from(cell.x), i64::from(cell.y));
            }
        }
        if let (Some(footer), Some(d)) = (layout.footer(), self.difference) {
            let caption = format!(
                "|{} − {}|, linear, largest of R, G, B",
                self.models[d.a], self.models[d.b]
            );
            draw_scale_bar(&mut canvas, &font, footer, d.scale, &caption);
        }
        canvas
    }
}

fn draw_label(canvas: &mut RgbImage, font: &FontRef<'_>, rect: Rect, first: &str, second: &str) {
    fill(canvas, rect, LABEL_BACKGROUND);
    let inner = (rect.x + 6, rect.width.saturating_sub(12));
    text::draw(
        canvas,
        font,
        first,
        16.0,
        inner,
        rect.y + 17,
        Align::Left,
        INK,
    );
    text::draw(
        canvas,
        font,
        second,
        14.0,
        inner,
        rect.y + 35,
        Align::Left,
        SECOND_INK,
    );
}

fn fill(canvas: &mut RgbImage, rect: Rect, colour: [u8; 3]) {
    for y in rect.y..(rect.y + rect.height).min(canvas.height()) {
        for x in rect.x..(rect.x + rect.width).min(canvas.width()) {
            canvas.put_pixel(x, y, Rgb(colour));
        }
    }
}

/// The image of one model, tone-mapped by `encoder`.
pub fn model_image(film: &Framebuffers, model: usize, encoder: &Encoder) -> RgbImage {
    let mut image = RgbImage::new(film.width, film.height);
    for (index, pixel) in image.pixels_mut().enumerate() {
        *pixel = Rgb(encoder.apply(film.color[index * film.models + model]));
    }
    image
}

/// The colour of difference `value` on a map from 0 to `scale` (inferno:
/// black, purple, orange, pale yellow; perceptually uniform).
pub fn false_colour(value: f32, scale: f32) -> [u8; 3] {
    let t = if value.is_nan() {
        0.0
    } else {
        (value / scale).clamp(0.0, 1.0)
    };
    let c = colorous::INFERNO.eval_continuous(f64::from(t));
    [c.r, c.g, c.b]
}

/// The largest of the R, G and B differences |a − b| at every pixel.
pub fn difference_values(film: &Framebuffers, a: usize, b: usize) -> Vec<f32> {
    film.color
        .chunks_exact(film.models)
        .map(|pixel| (pixel[a] - pixel[b]).abs().max_element())
        .collect()
}

/// The difference of two models in false colour.
pub fn difference_image(film: &Framebuffers, difference: Difference) -> RgbImage {
    let values = difference_values(film, difference.a, difference.b);
    let mut image = RgbImage::new(film.width, film.height);
    for (pixel, value) in image.pixels_mut().zip(values) {
        *pixel = Rgb(false_colour(value, difference.scale));
    }
    image
}

/// A horizontal colour bar from 0 to `scale` with its caption and ticks.
fn draw_scale_bar(
    canvas: &mut RgbImage,
    font: &FontRef<'_>,
    footer: Rect,
    scale: f32,
    caption: &str,
) {
    let bar_width = footer.width.saturating_sub(80).clamp(2, 512);
    let x0 = footer.x + (footer.width - bar_width) / 2;
    text::draw(
        canvas,
        font,
        caption,
        13.0,
        (x0, bar_width),
        footer.y + 14,
        Align::Centre,
        INK,
    );
    let (y0, bar_height) = (footer.y + 18, 12);
    for dx in 0..bar_width {
        let colour = false_colour(scale * dx as f32 / (bar_width - 1) as f32, scale);
        for y in y0..y0 + bar_height {
            canvas.put_pixel(x0 + dx, y, Rgb(colour));
        }
    }
    let tick = |v: f32| format!("{}", (v * 1000.0).round() / 1000.0);
    let baseline = y0 + bar_height + 13;
    let third = bar_width / 3;
    text::draw(
        canvas,
        font,
        "0",
        12.0,
        (x0, third),
        baseline,
        Align::Left,
        SECOND_INK,
    );
    text::draw(
        canvas,
        font,
        &tick(scale / 2.0),
        12.0,
        (x0 + third, third),
        baseline,
        Align::Centre,
        SECOND_INK,
    );
    let above = format!("≥ {}", tick(scale));
    text::draw(
        canvas,
        font,
        &above,
        12.0,
        (x0 + 2 * third, bar_width - 2 * third),
        baseline,
        Align::Right,
        SECOND_INK,
    );
}

/// The title of a comparison frame: the timeline's name, the frame, and the
/// first light's azimuth and elevation (in degrees) of each variant.
pub fn frame_title(name: &str, frame: u32, frames: u32, lights: &[(String, f32, f32)]) -> String {
    let angles: Vec<String> = lights
        .iter()
        .map(|(variant, azimuth, elevation)| {
            let prefix = if variant.is_empty() {
                String::new()
            } else {
                format!("{variant}: ")
            };
            format!("{prefix}azimuth {azimuth:.1}°, elevation {elevation:.1}°")
        })
        .collect();
    format!(
        "{name}   frame {frame}/{frames}   light {}",
        angles.join("  ·  ")
    )
}

/// `inset` shrunk to half the width of `cell` and laid over its lower
/// right corner.
pub fn overlay_inset(cell: &mut RgbImage, inset: &RgbImage) {
    let width = (cell.width() / 2).max(1);
    let height =
        (u64::from(width) * u64::from(inset.height()) / u64::from(inset.width().max(1))) as u32;
    let small = imageops::resize(inset, width, height.max(1), imageops::FilterType::Triangle);
    let x = i64::from(cell.width() - small.width());
    let y = i64::from(cell.height().saturating_sub(small.height()));
    imageops::overlay(cell, &small, x, y);
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn the_difference_of_a_model_with_itself_is_zero() {
        let mut film = Framebuffers::new(2, 1, 2);
        film.color = vec![
            Vec3::new(0.2, 3.0, 1.0),
            Vec3::new(0.2, 3.0, 1.0),
            Vec3::ONE,
            Vec3::ZERO,
        ];
        assert_eq!(difference_values(&film, 0, 1), vec![0.0, 1.0]);
        assert_eq!(false_colour(0.0, 1.0), false_colour(-0.0, 1.0));
        assert_eq!(false_colour(f32::NAN, 1.0), false_colour(0.0, 1.0));
        assert_eq!(false_colour(5.0, 1.0), false_colour(1.0, 1.0));
    }

    /// The grid of two variants, "a" and "b", of lambert and phong on
    /// `width` × `height` frames, with `compare` (a `"compare"` key after a
    /// comma, or nothing).
    fn two_variants(width: u32, height: u32, compare: &str) -> ComparePlan {
        let json = format!(
            r#"{{"name": "c", "frames": 1, "resolution": [{width}, {height}],
          "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "mgo"}}],
          "lights": [{{"keys": [{{"frame": 1, "azimuth": 30}}]}}],
          "models": ["lambert", "phong"],
          "variants": [{{"name": "a", "override": {{}}}}, {{"name": "b", "override": {{}}}}]
          {compare}}}"#
        );
        ComparePlan::new(&crate::scene::parse(&json, "c.json").unwrap()).unwrap()
    }

    #[test]
    fn cells_cut_out_of_a_composed_frame_are_the_cells() {
        let plan = two_variants(7, 5, r#", "compare": {"difference": ["lambert", "phong"]}"#);
        // Every cell a different colour and pattern, so a shifted cut differs.
        let images: Vec<Vec<RgbImage>> = (0..2u8)
            .map(|r| {
                (0..3u8)
                    .map(|c| {
                        RgbImage::from_fn(7, 5, |x, y| {
                            Rgb([r * 100 + x as u8, c * 70 + y as u8, 9])
                        })
                    })
                    .collect()
            })
            .collect();
        let frame = plan.compose(&images, "title");
        assert_eq!(plan.cells_of(&frame, 7, 5), images);
    }

    #[test]
    fn a_variants_shown_images_are_its_cells_and_the_rest_are_tone_mapped() {
        let plan = two_variants(3, 2, "");
        let mut film = Framebuffers::new(3, 2, 2);
        film.color = (0..12).map(|i| Vec3::splat(i as f32 / 8.0)).collect();
        let films = [film.clone(), film];
        let encoder = plan.tone.encoder();
        let mapped: Vec<RgbImage> = (0..2)
            .map(|m| model_image(&films[0], m, &encoder))
            .collect();
        // Variant b's images, marked so that a copy shows: model m is m + 1.
        let shown: Vec<Vec<u8>> = (1..=2u8).map(|m| vec![m; 3 * 2 * 3]).collect();
        let cells = plan.cell_images(&films, &[&[], &shown]);
        let b_row = (plan.cells.iter())
            .position(|row| matches!(row[0].source, CellSource::Model { variant: 1, .. }))
            .unwrap();
        for (r, row) in plan.cells.iter().enumerate() {
            for (cell, image) in row.iter().zip(&cells[r]) {
                let CellSource::Model { variant, model } = cell.source else {
                    continue;
                };
                match variant {
                    1 => assert_eq!(image.as_raw(), &shown[model], "row {r}"),
                    _ => assert_eq!(image, &mapped[model], "row {r}"),
                }
            }
        }
        assert_ne!(b_row, 0, "variant b has a row of its own");
        // Without images every cell is tone-mapped from its film.
        let plain = plan.cell_images(&films, &[]);
        assert!(plain.iter().flatten().all(|image| mapped.contains(image)));
    }

    #[test]
    fn titles_name_the_frame_and_the_lights() {
        let lights = [
            ("edge lit".to_owned(), 160.0, 0.0),
            ("front lit".to_owned(), 10.0, 5.0),
        ];
        let title = frame_title("fig7", 3, 48, &lights);
        assert_eq!(
            title,
            "fig7   frame 3/48   light edge lit: azimuth 160.0°, elevation 0.0°  ·  \
             front lit: azimuth 10.0°, elevation 5.0°"
        );
    }
}
