//! Texture-mapped shininess (Blinn 1977, Figure 8): a pattern t(u, v) in
//! [0, 1] over an object's surface parameters sets its D3 eccentricity
//! c3 = c_min + (1 − c_min)·t, normalised by c_min (the material's c3), so
//! the highlight's peak stays ≤ 1 everywhere and only its spread varies.
//!
//! The texture drives the Torrance-Sparrow D3 lobe only; Phong,
//! Blinn-Phong, D1 and D2 keep the material's shininess (the paper's
//! Figure 8 uses D3, whose normalisation is what makes the mapping work).
//!
//! | pattern | t(u, v), with s = `scale` |
//! |---|---|
//! | `checker` | 1 on alternate squares of side 1/s, else 0 |
//! | `stripes` | ½ − ½·cos(2π·s·u): soft stripes across u |
//! | `rings` | ½ − ½·cos(2π·s·r), r = distance of (u, v) from (½, ½) |
//! | `noise` | value noise: hashed lattice values on a 1/s grid, smoothstep-interpolated; tiles seamlessly in u and v when s is whole |
//! | `image` | the picture's grey level (luminance, 0..1 as stored), repeated s times, wrapped, bilinear |

use crate::brdf::{Facets, SpecularLobe, textured_c3};
use glam::Vec2;
use std::f32::consts::TAU;
use std::path::Path;
use std::sync::Arc;

/// A grey image: row-major texels in [0, 1].
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    width: usize,
    height: usize,
    texels: Vec<f32>,
}

impl Image {
    /// Read any format the `image` crate decodes; t is its luminance. The
    /// file and the decoded picture are bounded ([`crate::input`]): a small
    /// file can claim a huge picture.
    pub fn load(path: &Path) -> Result<Image, String> {
        use crate::input::{IMAGE_DECODE_LIMIT, IMAGE_FILE_LIMIT, IMAGE_SIDE_LIMIT};
        let bytes = crate::input::read_bounded(path, IMAGE_FILE_LIMIT, "a texture image")
            .map_err(|e| e.to_string())?;
        let mut limits = image::Limits::default();
        limits.max_image_width = Some(IMAGE_SIDE_LIMIT);
        limits.max_image_height = Some(IMAGE_SIDE_LIMIT);
        limits.max_alloc = Some(IMAGE_DECODE_LIMIT);
        let mut reader = image::ImageReader::new(std::io::Cursor::new(bytes));
        // The extension names the format where the content does not (TGA).
        if let Ok(format) = image::ImageFormat::from_path(path) {
            reader.set_format(format);
        }
        let mut reader = reader
            .with_guessed_format()
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        reader.limits(limits);
        let picture = reader.decode().map_err(|e| {
            format!(
                "cannot read {}: {e} (at most {IMAGE_SIDE_LIMIT}×{IMAGE_SIDE_LIMIT} pixels)",
                path.display()
            )
        })?;
        let grey = picture.to_luma32f();
        Image::new(
            grey.width() as usize,
            grey.height() as usize,
            grey.into_raw(),
        )
    }

    /// An image of `width`×`height` texels (clamped into [0, 1]).
    pub fn new(width: usize, height: usize, texels: Vec<f32>) -> Result<Image, String> {
        if width == 0 || height == 0 || texels.len() != width * height {
            return Err(format!(
                "an image of {width}×{height} needs that many texels"
            ));
        }
        let texels = texels
            .into_iter()
            .map(|t| if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) })
            .collect();
        Ok(Image {
            width,
            height,
            texels,
        })
    }

    /// Bilinear lookup with wrapping: texel (i, j) sits at ((i + ½)/w, (j + ½)/h),
    /// v = 0 at the top row.
    pub fn bilinear(&self, uv: Vec2) -> f32 {
        let x = uv.x * self.width as f32 - 0.5;
        let y = uv.y * self.height as f32 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let texel = |i: f32, j: f32| {
            let i = (i as i64).rem_euclid(self.width as i64) as usize;
            let j = (j as i64).rem_euclid(self.height as i64) as usize;
            self.texels[j * self.width + i]
        };
        let top = texel(x0, y0) * (1.0 - fx) + texel(x0 + 1.0, y0) * fx;
        let bottom = texel(x0, y0 + 1.0) * (1.0 - fx) + texel(x0 + 1.0, y0 + 1.0) * fx;
        top * (1.0 - fy) + bottom * fy
    }
}

/// The pattern of a texture.
#[derive(Clone, Debug, PartialEq)]
pub enum Pattern {
    /// Alternate squares.
    Checker,
    /// Soft stripes across u.
    Stripes,
    /// Soft rings about the uv centre.
    Rings,
    /// Value noise.
    Noise,
    /// A picture's grey level: its texels.
    Image(Arc<Image>),
}

/// A roughness texture: a pattern repeated `scale` times per unit of uv.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    /// What t looks like.
    pub pattern: Pattern,
    /// Repeats per unit of u and v (> 0).
    pub scale: f32,
}

impl Texture {
    /// t(u, v) in [0, 1].
    pub fn value(&self, uv: Vec2) -> f32 {
        let s = self.scale;
        let t = match &self.pattern {
            Pattern::Checker => {
                let cell = (uv * s).floor();
                ((cell.x + cell.y) as i64).rem_euclid(2) as f32
            }
            Pattern::Stripes => 0.5 - 0.5 * (TAU * s * uv.x).cos(),
            Pattern::Rings => 0.5 - 0.5 * (TAU * s * (uv - 0.5).length()).cos(),
            Pattern::Noise => value_noise(uv * s, s.round().max(1.0) as i64),
            Pattern::Image(image) => image.bilinear(uv * s),
        };
        t.clamp(0.0, 1.0)
    }
}

/// Value noise at p: a hashed value in [0, 1] at each lattice point (taken
/// modulo `period`, so whole scales tile), blended with smoothstep.
fn value_noise(p: Vec2, period: i64) -> f32 {
    let cell = p.floor();
    let f = p - cell;
    let w = f * f * (3.0 - 2.0 * f);
    let corner = |dx: i64, dy: i64| {
        let x = (cell.x as i64 + dx).rem_euclid(period) as u64;
        let y = (cell.y as i64 + dy).rem_euclid(period) as u64;
        lattice_value(x, y)
    };
    let top = corner(0, 0) * (1.0 - w.x) + corner(1, 0) * w.x;
    let bottom = corner(0, 1) * (1.0 - w.x) + corner(1, 1) * w.x;
    top * (1.0 - w.y) + bottom * w.y
}

/// A value in [0, 1] for lattice point (x, y) (SplitMix64's finaliser).
fn lattice_value(x: u64, y: u64) -> f32 {
    let mut z = x.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ y.wrapping_mul(0xC2B2_AE3D_27D4_EB4F);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 40) as f32 / (1u64 << 24) as f32
}

/// `lobe` at a point whose texel is `t`: a Torrance-Sparrow D3 lobe becomes
/// the texture-mapped D3 with c_min its own c3; every other lobe is
/// returned as it is.
#[inline]
pub fn textured_lobe(lobe: SpecularLobe, t: f32) -> SpecularLobe {
    match lobe {
        SpecularLobe::TorranceSparrow {
            facets: Facets::D3 { c3: c_min },
            fresnel,
        } => SpecularLobe::TorranceSparrow {
            facets: Facets::D3Textured {
                c3: textured_c3(c_min, t),
                c_min,
            },
            fresnel,
        },
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::{Fresnel, Geometry};
    use glam::Vec3;

    fn texture(pattern: Pattern) -> Texture {
        Texture {
            pattern,
            scale: 4.0,
        }
    }

    #[test]
    fn patterns_stay_in_zero_one_and_hit_both_ends() {
        for pattern in [
            Pattern::Checker,
            Pattern::Stripes,
            Pattern::Rings,
            Pattern::Noise,
        ] {
            let name = format!("{pattern:?}");
            let t = texture(pattern);
            let values: Vec<f32> = (0..10_000)
                .map(|k| t.value(Vec2::new((k % 100) as f32 / 99.0, (k / 100) as f32 / 99.0)))
                .collect();
            let (lo, hi) = values
                .iter()
                .fold((1f32, 0f32), |(lo, hi), &v| (lo.min(v), hi.max(v)));
            assert!(lo >= 0.0 && hi <= 1.0, "{name}");
            assert!(lo < 0.15 && hi > 0.85, "{name}: {lo}..{hi}");
        }
    }

    #[test]
    fn checker_and_stripes_by_hand() {
        let checker = texture(Pattern::Checker);
        assert_eq!(checker.value(Vec2::new(0.1, 0.1)), 0.0);
        assert_eq!(checker.value(Vec2::new(0.3, 0.1)), 1.0);
        let stripes = texture(Pattern::Stripes);
        assert!((stripes.value(Vec2::new(0.125, 0.7)) - 1.0).abs() < 1e-6);
        assert!(stripes.value(Vec2::new(0.0, 0.2)).abs() < 1e-6);
    }

    #[test]
    fn noise_tiles_across_the_seam_when_the_scale_is_whole() {
        let noise = texture(Pattern::Noise);
        for k in 0..20 {
            let v = k as f32 / 20.0;
            let (a, b) = (
                noise.value(Vec2::new(0.0, v)),
                noise.value(Vec2::new(1.0, v)),
            );
            assert!((a - b).abs() < 1e-5, "{a} vs {b}");
        }
    }

    #[test]
    fn image_lookup_is_bilinear_and_wraps() {
        let image = Image::new(2, 1, vec![0.0, 1.0]).unwrap();
        // Texel centres at u = 0.25 and 0.75; halfway is 0.5; u = 0 wraps between them.
        assert_eq!(image.bilinear(Vec2::new(0.25, 0.5)), 0.0);
        assert_eq!(image.bilinear(Vec2::new(0.75, 0.5)), 1.0);
        assert!((image.bilinear(Vec2::new(0.5, 0.5)) - 0.5).abs() < 1e-6);
        assert!((image.bilinear(Vec2::new(0.0, 0.5)) - 0.5).abs() < 1e-6);
        assert!((image.bilinear(Vec2::new(-3.0, 7.5)) - 0.5).abs() < 1e-6);
        assert!(Image::new(2, 2, vec![0.0; 3]).is_err());
    }

    #[test]
    fn the_textured_lobe_is_plain_d3_at_t_zero_and_never_brighter() {
        let lobe = SpecularLobe::TorranceSparrow {
            facets: Facets::D3 { c3: 0.35 },
            fresnel: Fresnel::One,
        };
        for alpha in [0f32, 2.0, 10.0, 30.0, 70.0] {
            let h = Vec3::new(alpha.to_radians().sin(), 0.0, alpha.to_radians().cos());
            let g = Geometry::new(Vec3::Z, h, h).unwrap();
            let plain = lobe.specular(&g, 1.0);
            assert_eq!(textured_lobe(lobe, 0.0).specular(&g, 1.0), plain);
            for t in [0.1, 0.5, 1.0] {
                assert!(textured_lobe(lobe, t).specular(&g, 1.0) <= plain + 1e-7);
            }
        }
        let phong = SpecularLobe::Phong { c1: 10.0 };
        assert_eq!(textured_lobe(phong, 0.7), phong);
    }
}
