//! The intensity: ambient, diffuse and specular parts combined.

use super::{Material, ModelSpec, ParameterError, Real, SpecularLobe, Vector3};
use glam::Vec3;

/// i = pa + pd·d + ps·s (docs/models.md (2)).
#[inline(always)]
pub fn intensity(pa: f32, pd: f32, ps: f32, d: f32, s: f32) -> f32 {
    pa + pd * d + ps * s
}

/// One model resolved for one material: everything a shading point needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shader {
    /// The material's parameters.
    pub material: Material,
    /// The model's specular term with its parameters.
    pub lobe: SpecularLobe,
}

impl Shader {
    /// Resolve `spec` for `material` (converting its shininess).
    pub fn new(spec: ModelSpec, material: Material) -> Result<Shader, ParameterError> {
        material.validate()?;
        Ok(Shader {
            material,
            lobe: spec.lobe(&material)?,
        })
    }

    /// The ambient part, pa·colour.
    #[inline(always)]
    pub fn ambient(&self) -> Vec3 {
        self.material.pa * self.material.color
    }

    /// The diffuse and specular parts for a white light of intensity 1:
    /// pd·d·colour + ps·s·specular colour. Only the diffuse part takes the
    /// object's colour, so highlights stay white (the paper's rule,
    /// docs/models.md (3)).
    #[inline(always)]
    pub fn reflected<R: Real>(&self, d: R, s: R) -> Vector3<R> {
        let m = &self.material;
        let (diffuse, specular) = (R::splat(m.pd) * d, R::splat(m.ps) * s);
        Vector3::splat(m.color) * diffuse + Vector3::splat(m.specular_color) * specular
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::ModelKind;

    #[test]
    fn intensity_is_the_weighted_sum() {
        assert_eq!(intensity(0.1, 0.6, 0.4, 0.5, 2.0), 0.1 + 0.3 + 0.8);
    }

    #[test]
    fn colour_scales_only_ambient_and_diffuse() {
        let mut m = Material::preset("mgo").unwrap();
        m.pa = 0.1;
        m.color = Vec3::new(1.0, 0.5, 0.0);
        let shader = Shader::new(ModelSpec::new(ModelKind::BlinnPhong), m).unwrap();
        let total = shader.ambient() + Vec3::from(shader.reflected(0.5f32, 1.0));
        let white_specular = m.ps;
        assert!((total.z - white_specular).abs() < 1e-7);
        assert!((total.x - intensity(0.1, m.pd, m.ps, 0.5, 1.0)).abs() < 1e-7);
        assert!((total.y - (0.05 + 0.5 * m.pd * 0.5 + white_specular)).abs() < 1e-6);
    }
}
