//! `hilight eval`: one model evaluated at one geometry, with the
//! Torrance-Sparrow factors D, G and F.
//!
//! Degenerate input: a zero vector is an error naming the vector; L = −E
//! leaves H undefined, which [`Geometry`] flags as `opposite` and the models
//! answer with s = 0 (and D = G = F = 0): a defined, finite answer, reported
//! in [`EvalReport::opposite`]. Nothing non-finite is ever returned.

use crate::brdf::{Geometry, Material, ModelSpec, Shader, SpecularLobe, intensity, lambert};
use crate::error::{Error, Result};
use glam::Vec3;
use serde::Serialize;

/// What to evaluate: a model, a material and the three vectors (any length).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EvalRequest {
    /// The model with its choices.
    pub spec: ModelSpec,
    /// The material (already validated or not: it is validated again here).
    pub material: Material,
    /// The surface normal N.
    pub normal: Vec3,
    /// The direction towards the light L.
    pub light: Vec3,
    /// The direction towards the eye E.
    pub eye: Vec3,
}

/// One evaluation, serialised as `hilight eval` prints it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EvalReport {
    /// The model's label ([`ModelSpec::label`]).
    pub model: String,
    /// The diffuse term max(0, N·L).
    pub diffuse: f32,
    /// The specular term s.
    pub specular: f32,
    /// The facet distribution D (Torrance-Sparrow only, else null).
    pub d: Option<f32>,
    /// The geometrical attenuation G (Torrance-Sparrow only, else null).
    pub g: Option<f32>,
    /// The Fresnel term F (Torrance-Sparrow only, else null).
    pub f: Option<f32>,
    /// pa + pd·diffuse + ps·specular.
    pub intensity: f32,
    /// The exponent the specular term used: c1 for Blinn-Phong's (N·H)^c1,
    /// and for Phong's (R·E)^exponent the one of half falloff 2β (null for
    /// the other models).
    pub exponent: Option<f32>,
    /// The shininess as the D1 exponent c1 (null where it has no β to
    /// convert through, as for c3 ≥ 0.841).
    pub c1: Option<f32>,
    /// The shininess as the D2 Gaussian's c2, per radian.
    pub c2: Option<f32>,
    /// The shininess as the D3 eccentricity c3.
    pub c3: Option<f32>,
    /// The shininess as the half-falloff angle β, degrees.
    pub beta_deg: Option<f32>,
    /// L and E are opposite, H is undefined and s is 0 by definition (not serialised).
    #[serde(skip)]
    pub opposite: bool,
}

impl EvalReport {
    /// The report as one line of JSON.
    pub fn to_json(&self) -> Result<String> {
        serde_json::to_string(self)
            .map_err(|e| Error::Internal(format!("cannot serialise the evaluation: {e}")))
    }

    fn check_finite(&self) -> Result<()> {
        let values = [
            Some(self.diffuse),
            Some(self.specular),
            self.d,
            self.g,
            self.f,
            self.exponent,
            self.c1,
            self.c2,
            self.c3,
            self.beta_deg,
        ];
        let all = values.into_iter().flatten().chain([self.intensity]);
        if all.into_iter().all(f32::is_finite) {
            Ok(())
        } else {
            Err(Error::Internal(format!("a non-finite result for {self:?}")))
        }
    }
}

/// Evaluate `request` with the renderer's code: [`Shader::new`],
/// [`Geometry::new`], [`crate::brdf::SpecularLobe::eval`], [`lambert`] and [`intensity`].
pub fn evaluate(request: &EvalRequest) -> Result<EvalReport> {
    let spec = request.spec;
    let shader = Shader::new(spec, request.material).map_err(|source| Error::Parameter {
        context: format!("cannot use {spec} with this material"),
        source,
    })?;
    let geometry = Geometry::new(request.normal, request.light, request.eye)
        .map_err(|e| Error::Input(format!("invalid vectors: {e}")))?;
    let terms = shader.lobe.eval(&geometry);
    let diffuse = lambert(geometry.n_dot_l);
    let m = &shader.material;
    let exponent = match shader.lobe {
        SpecularLobe::Phong { c1 } | SpecularLobe::BlinnPhong { c1 } => Some(c1),
        SpecularLobe::None | SpecularLobe::TorranceSparrow { .. } => None,
    };
    let shininess = m.shininess;
    let report = EvalReport {
        model: spec.label(),
        diffuse,
        specular: terms.s,
        d: terms.d,
        g: terms.g,
        f: terms.f,
        intensity: intensity(m.pa, m.pd, m.ps, diffuse, terms.s),
        exponent,
        c1: shininess.c1().ok(),
        c2: shininess.c2().ok(),
        c3: shininess.c3().ok(),
        beta_deg: shininess.beta().ok().map(f32::to_degrees),
        opposite: geometry.opposite,
    };
    report.check_finite()?;
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::{ModelKind, fresnel_dielectric};

    fn request(kind: ModelKind, light: Vec3, eye: Vec3) -> EvalRequest {
        EvalRequest {
            spec: ModelSpec::new(kind),
            material: Material::preset("aluminum").unwrap(),
            normal: Vec3::Z,
            light,
            eye,
        }
    }

    #[test]
    fn normal_incidence_torrance_sparrow_is_f() {
        let r = evaluate(&request(ModelKind::TorranceSparrow, Vec3::Z, Vec3::Z)).unwrap();
        let f = fresnel_dielectric(1.0, 200.0);
        assert_eq!((r.d, r.g, r.f), (Some(1.0), Some(1.0), Some(f)));
        assert_eq!(r.specular, f);
        assert!((r.intensity - (0.6 + 0.4 * f)).abs() < 1e-6);
    }

    #[test]
    fn vectors_of_any_length_work() {
        let tiny = evaluate(&request(ModelKind::Lambert, Vec3::Z * 1e-30, Vec3::Z)).unwrap();
        assert_eq!(tiny.diffuse, 1.0);
        let huge = evaluate(&request(
            ModelKind::Lambert,
            Vec3::new(1e30, 0.0, 1e30),
            Vec3::Z,
        ))
        .unwrap();
        assert!((huge.diffuse - std::f32::consts::FRAC_1_SQRT_2).abs() < 1e-7);
    }

    #[test]
    fn opposite_light_and_eye_give_zero_specular() {
        let r = evaluate(&request(ModelKind::TorranceSparrow, Vec3::X, -Vec3::X)).unwrap();
        assert!(r.opposite);
        assert_eq!(
            (r.specular, r.d, r.g, r.f),
            (0.0, Some(0.0), Some(0.0), Some(0.0))
        );
    }

    #[test]
    fn zero_vectors_are_named() {
        let r = request(ModelKind::Phong, Vec3::ZERO, Vec3::Z);
        let message = format!("{:#}", evaluate(&r).unwrap_err());
        assert!(message.contains("light vector"), "{message}");
    }
}
