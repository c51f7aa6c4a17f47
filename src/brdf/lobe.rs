//! A model's lobe: the light reflected in each direction of the plane of
//! incidence (Blinn 1977, Figures 5 and 6), the data `hilight lobe` writes
//! and the comparison grid's inset draws.
//!
//!
//! N = (0, 0, 1), the light at θi on the left, L = (−sin θi, 0, cos θi), and
//! the eye at θe, E = (sin θe, 0, cos θe), θe from −90° (the light's side)
//! to 90°. Each value is pd·max(0, N·L) + ps·s, without the ambient term: a
//! half circle of radius pd·cos θi (the diffuse part) plus a bump (the
//! specular part). At exactly θe = ±90° the eye lies in the surface plane,
//! N·E = 0, and the models define s = 0 there; the samples at ±89.5°,
//! ±89.9° and ±89.99° show how the specular part behaves on the way (the
//! Torrance-Sparrow 1/(N·E) grows until G caps it).

use super::{Geometry, HalfVector, Shader, intensity, lambert};
use glam::Vec3;

/// The extra exit angles, as distances from ±90°, added to the regular steps.
pub const GRAZING_OFFSETS_DEG: [f32; 3] = [0.5, 0.1, 0.01];

/// The smallest step between exit angles, in degrees (180 001 rows).
pub const MIN_STEP_DEG: f64 = 0.001;

/// One model's values over the exit angles of a [`Lobe`].
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// The model's label ([`super::ModelSpec::label`]).
    pub label: String,
    /// pd·max(0, N·L) + ps·s at each exit angle.
    pub values: Vec<f32>,
}

/// The reflected light at one angle of incidence, for every model.
#[derive(Clone, Debug, PartialEq)]
pub struct Lobe {
    /// θi in degrees.
    pub incidence_deg: f32,
    /// The exit angles θe in degrees, increasing from −90 to 90.
    pub exit_deg: Vec<f32>,
    /// One curve per model, in the order asked.
    pub curves: Vec<Curve>,
}

impl Lobe {
    /// The largest value of curve `index` and its exit angle (the first, if tied).
    pub fn peak(&self, index: usize) -> Option<(f32, f32)> {
        let curve = self.curves.get(index)?;
        let mut best: Option<(f32, f32)> = None;
        for (&angle, &value) in self.exit_deg.iter().zip(&curve.values) {
            if best.is_none_or(|(_, v)| value > v) {
                best = Some((angle, value));
            }
        }
        best
    }
}

/// The exit angles: −90 to 90 by `step_deg` (90 always included), plus
/// ±(90 − offset) for each of [`GRAZING_OFFSETS_DEG`], sorted and without
/// duplicates. The step is f64 so that a decimal step such as 0.1 lands on
/// the decimal angles (30, not 30.000002) once rounded to f32.
pub fn exit_angles(step_deg: f64) -> Result<Vec<f32>, String> {
    if !(MIN_STEP_DEG..=90.0).contains(&step_deg) {
        return Err(format!(
            "--step {step_deg} is out of range: it must be in [{MIN_STEP_DEG}, 90] degrees"
        ));
    }
    let step = step_deg;
    let steps = (180.0 / step + 1e-9).floor() as u32;
    let mut angles: Vec<f32> = (0..=steps)
        .map(|k| (-90.0 + f64::from(k) * step) as f32)
        .collect();
    angles.push(90.0);
    for offset in GRAZING_OFFSETS_DEG {
        angles.extend([offset - 90.0, 90.0 - offset]);
    }
    angles.sort_by(f32::total_cmp);
    angles.dedup_by(|a, b| (*a - *b).abs() < 1e-6);
    Ok(angles)
}

/// (sin θ, 0, cos θ) for θ in degrees: the unit vector in the plane of
/// incidence at θ from the normal, positive towards +x. Exact at 0 and ±90°,
/// so that θe = ±90° is exactly in the surface plane.
pub fn plane_direction(theta_deg: f32) -> Vec3 {
    if theta_deg.abs() == 90.0 {
        return Vec3::new(theta_deg.signum(), 0.0, 0.0);
    }
    let (sin, cos) = f64::from(theta_deg).to_radians().sin_cos();
    Vec3::new(sin as f32, 0.0, cos as f32)
}

/// pd·max(0, N·L) + ps·s for light at `incidence_deg` (on the left) and the
/// eye at `exit_deg`, by the renderer's path: [`Geometry::from_unit`],
/// [`super::SpecularLobe::fresnel`] and [`super::SpecularLobe::specular`].
pub fn reflected(shader: &Shader, incidence_deg: f32, exit_deg: f32) -> f32 {
    let light = plane_direction(-incidence_deg).into();
    let eye = plane_direction(exit_deg).into();
    let half = HalfVector::new(light, eye);
    let geometry = Geometry::from_unit(Vec3::Z.into(), light, eye, &half);
    let s = shader
        .lobe
        .specular(&geometry, shader.lobe.fresnel(&geometry));
    let m = &shader.material;
    intensity(0.0, m.pd, m.ps, lambert(geometry.n_dot_l), s)
}

/// Every model's values at one angle of incidence.
pub fn sample_lobe(shaders: &[(String, Shader)], incidence_deg: f32, exit_deg: &[f32]) -> Lobe {
    let curves = shaders
        .iter()
        .map(|(label, shader)| Curve {
            label: label.clone(),
            values: exit_deg
                .iter()
                .map(|&exit| reflected(shader, incidence_deg, exit))
                .collect(),
        })
        .collect();
    Lobe {
        incidence_deg,
        exit_deg: exit_deg.to_vec(),
        curves,
    }
}
