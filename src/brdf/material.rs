//! Materials: the proportions of ambient, diffuse and specular reflection,
//! the index of refraction, the shininess and the colour.
//!
//! | parameter | meaning | range | default |
//! |---|---|---|---|
//! | `pa` | ambient proportion | [0, ∞) | 0 (a timeline's `ambient`) |
//! | `pd` | diffuse proportion | [0, ∞) | preset's |
//! | `ps` | specular proportion | [0, ∞) | preset's |
//! | `ior` n | index of refraction | [1, 1e6] | preset's |
//! | shininess | one of `c1`, `c2`, `c3`, `beta` | see [`Shininess`] | preset's |
//! | `color` | object colour, scales ambient and diffuse | [0, ∞)³ | white |
//! | `specular_color` | scales the specular (metals, an extension) | [0, ∞)³ | white |

use super::{ParameterError, Shininess};
use glam::Vec3;

/// The names of the paper's measured materials (Figure 7; docs/models.md).
pub const PRESETS: [&str; 2] = ["aluminum", "mgo"];

/// A surface's reflection parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Ambient proportion pa.
    pub pa: f32,
    /// Diffuse proportion pd.
    pub pd: f32,
    /// Specular proportion ps.
    pub ps: f32,
    /// Index of refraction n.
    pub ior: f32,
    /// Shininess, in the unit it was given.
    pub shininess: Shininess,
    /// Object colour: scales the ambient and diffuse parts only, so that
    /// highlights stay white (the paper's rule).
    pub color: Vec3,
    /// Specular colour, white unless given (coloured metals, an extension).
    pub specular_color: Vec3,
}

impl Material {
    /// A preset by name: `aluminum` (ps .4, pd .6, n 200, c3 .35) or `mgo`
    /// (magnesium oxide ceramic: ps .667, pd .333, n 1.8, c3 .35), both as
    /// measured in Blinn 1977, Figure 7, with pa 0.
    pub fn preset(name: &str) -> Option<Material> {
        let (ps, pd, ior) = match name {
            "aluminum" => (0.4, 0.6, 200.0),
            "mgo" => (0.667, 0.333, 1.8),
            _ => return None,
        };
        Some(Material {
            pa: 0.0,
            pd,
            ps,
            ior,
            shininess: Shininess::C3(0.35),
            color: Vec3::ONE,
            specular_color: Vec3::ONE,
        })
    }

    /// Check every parameter against its range.
    pub fn validate(&self) -> Result<(), ParameterError> {
        let weight = "[0, ∞)";
        let checks = [
            ("pa", self.pa, self.pa >= 0.0 && self.pa.is_finite(), weight),
            ("pd", self.pd, self.pd >= 0.0 && self.pd.is_finite(), weight),
            ("ps", self.ps, self.ps >= 0.0 && self.ps.is_finite(), weight),
            ("ior", self.ior, (1.0..=1e6).contains(&self.ior), "[1, 1e6]"),
        ];
        for (parameter, value, ok, range) in checks {
            if !ok {
                return Err(ParameterError::OutOfRange {
                    parameter,
                    value,
                    range,
                });
            }
        }
        for (parameter, colour) in [
            ("color", self.color),
            ("specular_color", self.specular_color),
        ] {
            if let Some(&value) = colour
                .to_array()
                .iter()
                .find(|c| !(c.is_finite() && **c >= 0.0))
            {
                return Err(ParameterError::OutOfRange {
                    parameter,
                    value,
                    range: weight,
                });
            }
        }
        self.shininess.validate().map(|_| ())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_are_the_papers_figure_7_values() {
        let al = Material::preset("aluminum").unwrap();
        assert_eq!(
            (al.ps, al.pd, al.ior, al.shininess),
            (0.4, 0.6, 200.0, Shininess::C3(0.35))
        );
        let mgo = Material::preset("mgo").unwrap();
        assert_eq!((mgo.ps, mgo.pd, mgo.ior), (0.667, 0.333, 1.8));
        assert!(
            PRESETS
                .iter()
                .all(|name| Material::preset(name).unwrap().validate().is_ok())
        );
        assert_eq!(Material::preset("gold"), None);
    }

    #[test]
    fn out_of_range_parameters_are_named() {
        let mut m = Material::preset("mgo").unwrap();
        m.ior = 0.5;
        assert!(matches!(
            m.validate(),
            Err(ParameterError::OutOfRange {
                parameter: "ior",
                ..
            })
        ));
        m.ior = 1.8;
        m.color = Vec3::new(1.0, f32::NAN, 0.0);
        assert!(matches!(
            m.validate(),
            Err(ParameterError::OutOfRange {
                parameter: "color",
                ..
            })
        ));
    }
}
