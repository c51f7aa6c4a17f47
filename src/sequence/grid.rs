//! The grid step of a comparison timeline's frame: the grid of every
//! part's framebuffers (each variant's models, their differences, the lobe
//! insets), titled with the frame's lights, written as
//! `DIR/png/compare/NAME.####.png`. The movies and the contact sheet are
//! made from these once every frame is on disk ([`super::finish`]).

use super::track::Track;
use super::with_path;
use crate::brdf::Shader;
use crate::brdf::lobe;
use crate::compare::{CellSource, ComparePlan, frame_title, overlay_inset};
use crate::error::{Error, Result};
use crate::film::Framebuffers;
use crate::output::lobe_plot;
use crate::output::{self, layout::Layout};
use crate::scene::Scene;
use image::RgbImage;
use std::path::Path;

/// Write the grid of frame `frame` of `scene` (`grid`), made from every
/// track's framebuffers `films` and display images `images`, into `top`.
pub(super) fn write_frame(
    scene: &Scene,
    grid: &ComparePlan,
    tracks: &[Track<'_, '_>],
    top: &Layout,
    frame: u32,
    films: &[Framebuffers],
    images: &[Vec<Vec<u8>>],
) -> Result<()> {
    let mut lights = Vec::with_capacity(tracks.len());
    for track in tracks {
        let plan = track.renderer.plan().frame(track.part.scene, frame);
        if let Some(light) = plan.lights.first() {
            let degrees = (light.azimuth.to_degrees(), light.elevation.to_degrees());
            lights.push((track.part.name.clone(), degrees.0, degrees.1));
        }
    }
    // A track's images are the grid's cells when its tone map is the
    // grid's, as a sequence makes it: the grid then copies them rather
    // than tone-mapping every model again.
    let shown: Vec<&[Vec<u8>]> = (tracks.iter().zip(images))
        .map(|(track, images)| match track.encoder.tone() == grid.tone {
            true => images.as_slice(),
            false => &[],
        })
        .collect();
    let mut images = grid.cell_images(films, &shown);
    if scene.compare.as_ref().is_some_and(|c| c.lobe_inset) {
        add_lobe_insets(tracks, grid, frame, &mut images)?;
    }
    let title = frame_title(&scene.name, frame, scene.frames, &lights);
    write_png(&top.compare_png(frame), &grid.compose(&images, &title))
}

/// Lay the lobe of each row's variant over the row's first cell: the
/// reflected light in the plane of incidence (Figures 5 and 6) of the grid's
/// models on the first object, at the first light's highlight point, where
/// N = H and the incidence is half the angle between L and E. (The point
/// facing the camera would be unlit by an edge-on light, whose lobe is the
/// one the movie is for.)
fn add_lobe_insets(
    tracks: &[Track<'_, '_>],
    grid: &ComparePlan,
    frame: u32,
    images: &mut [Vec<RgbImage>],
) -> Result<()> {
    let exits = lobe::exit_angles(1.0).map_err(Error::Input)?;
    for (row, cells) in grid.cells.iter().zip(images.iter_mut()) {
        let (Some(first), Some(image)) = (row.first(), cells.first_mut()) else {
            continue;
        };
        let (CellSource::Model { variant, .. } | CellSource::Difference { variant }) = first.source;
        let track = &tracks[variant];
        let plan = track.renderer.plan();
        let Some(light) = plan
            .frame(track.part.scene, frame)
            .lights
            .first()
            .map(|l| l.direction)
        else {
            continue;
        };
        let incidence = 0.5
            * light
                .dot(-plan.basis.forward)
                .clamp(-1.0, 1.0)
                .acos()
                .to_degrees();
        let shaders: Vec<(String, Shader)> = plan
            .labels
            .iter()
            .cloned()
            .zip(plan.shaders[0].iter().copied())
            .collect();
        let lobe = lobe::sample_lobe(&shaders, incidence, &exits);
        let inset = lobe_plot::render(&[lobe], &track.part.name)?;
        overlay_inset(image, &inset);
    }
    Ok(())
}

/// Write `image` as a PNG at `path`, atomically.
pub(super) fn write_png(path: &Path, image: &RgbImage) -> Result<()> {
    output::write_atomically(path, |temporary| {
        output::png::write_rgb8(temporary, image.width(), image.height(), image.as_raw()).map_err(
            |source| Error::Image {
                path: path.to_path_buf(),
                source,
            },
        )
    })
    .map_err(|e| with_path(e, path))
}
