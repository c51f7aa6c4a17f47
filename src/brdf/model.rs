//! The models by name, and a model resolved for one material's parameters.

use super::Real;
use super::torrance_sparrow::facet_fresnel;
use super::{
    Distribution, Facets, Fresnel, FresnelKind, Geometry, LobeTerms, Material, ParameterError,
    TermsUsed, attenuation, blinn_phong_with, phong_with, torrance_sparrow_with,
};
use std::fmt;

/// The four reflection models.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ModelKind {
    /// Ambient and diffuse only: i = pa + pd·max(0, N·L).
    Lambert,
    /// Phong 1975: s = max(0, R·E)^c1.
    Phong,
    /// The paper's "Phong": s = (N·H)^c1.
    BlinnPhong,
    /// Torrance-Sparrow: s = D·G·F/(N·E).
    TorranceSparrow,
}

impl ModelKind {
    /// All models, in the paper's order.
    pub const ALL: [ModelKind; 4] = [
        ModelKind::Lambert,
        ModelKind::Phong,
        ModelKind::BlinnPhong,
        ModelKind::TorranceSparrow,
    ];

    /// The name used on the command line, in timelines and in EXR layers.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Lambert => "lambert",
            ModelKind::Phong => "phong",
            ModelKind::BlinnPhong => "blinn-phong",
            ModelKind::TorranceSparrow => "torrance-sparrow",
        }
    }

    /// Parse a model name.
    pub fn from_name(name: &str) -> Option<ModelKind> {
        ModelKind::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// A model with its choices (the distribution and Fresnel term only matter
/// for Torrance-Sparrow).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ModelSpec {
    /// Which model.
    pub kind: ModelKind,
    /// Torrance-Sparrow's facet distribution.
    pub distribution: Distribution,
    /// Torrance-Sparrow's Fresnel term.
    pub fresnel: FresnelKind,
}

impl ModelSpec {
    /// The model with the paper's choices (D3, exact Fresnel).
    pub fn new(kind: ModelKind) -> ModelSpec {
        ModelSpec {
            kind,
            distribution: Distribution::D3,
            fresnel: FresnelKind::Exact,
        }
    }

    /// A name unique to these choices: the model's name, followed by the
    /// distribution and Fresnel term where they are not the paper's
    /// (`torrance-sparrow`, `torrance-sparrow-d1-schlick`).
    pub fn label(&self) -> String {
        let mut label = self.kind.name().to_string();
        if self.kind == ModelKind::TorranceSparrow {
            if self.distribution != Distribution::D3 {
                label = format!("{label}-{}", self.distribution);
            }
            if self.fresnel != FresnelKind::Exact {
                label = format!("{label}-{}", self.fresnel);
            }
        }
        label
    }

    /// The model a label names ([`ModelSpec::label`] read back): a model's
    /// name, for torrance-sparrow followed by a distribution (`-d1`, `-d2`,
    /// `-d3`) and a Fresnel term (`-exact`, `-schlick`, `-one`), each at most
    /// once. The choices it does not name are `distribution` and `fresnel`.
    /// The timeline's `models` and `hilight lobe --models` both read labels
    /// with it.
    pub fn from_label(
        label: &str,
        distribution: Distribution,
        fresnel: FresnelKind,
    ) -> Option<ModelSpec> {
        let (kind, choices) = match ModelKind::from_name(label) {
            Some(kind) => (kind, None),
            None => {
                let choices = label.strip_prefix("torrance-sparrow-")?;
                (ModelKind::TorranceSparrow, Some(choices))
            }
        };
        let mut spec = ModelSpec {
            kind,
            distribution,
            fresnel,
        };
        let (mut named_distribution, mut named_fresnel) = (false, false);
        for choice in choices.into_iter().flat_map(|c| c.split('-')) {
            if let Some(d) = Distribution::from_name(choice).filter(|_| !named_distribution) {
                (spec.distribution, named_distribution) = (d, true);
            } else if let Some(f) = FresnelKind::from_name(choice).filter(|_| !named_fresnel) {
                (spec.fresnel, named_fresnel) = (f, true);
            } else {
                return None;
            }
        }
        Some(spec)
    }

    /// The specular lobe of this model for `material`'s shininess and index.
    pub fn lobe(&self, material: &Material) -> Result<SpecularLobe, ParameterError> {
        let shininess = material.shininess;
        Ok(match self.kind {
            ModelKind::Lambert => SpecularLobe::None,
            ModelKind::Phong => SpecularLobe::Phong {
                c1: shininess.phong_c1()?,
            },
            ModelKind::BlinnPhong => SpecularLobe::BlinnPhong {
                c1: shininess.c1()?,
            },
            ModelKind::TorranceSparrow => SpecularLobe::TorranceSparrow {
                facets: self.distribution.facets(shininess)?,
                fresnel: self.fresnel.with_ior(material.ior),
            },
        })
    }
}

impl fmt::Display for ModelSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.label())
    }
}

/// A model's specular term with its parameters resolved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SpecularLobe {
    /// No specular term (Lambert).
    None,
    /// Phong's (R·E)^c1.
    Phong {
        /// Exponent (half falloff 2β).
        c1: f32,
    },
    /// The paper's (N·H)^c1.
    BlinnPhong {
        /// Exponent (half falloff β).
        c1: f32,
    },
    /// D·G·F/(N·E).
    TorranceSparrow {
        /// The distribution D with its parameter.
        facets: Facets,
        /// The Fresnel term F.
        fresnel: Fresnel,
    },
}

/// The specular term s and, for Torrance-Sparrow, its factors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpecularTerms {
    /// The specular term s.
    pub s: f32,
    /// The facet distribution D (Torrance-Sparrow only).
    pub d: Option<f32>,
    /// The attenuation G (Torrance-Sparrow only).
    pub g: Option<f32>,
    /// The Fresnel term F (Torrance-Sparrow only).
    pub f: Option<f32>,
}

impl SpecularLobe {
    /// F at this geometry: 1 for the models without one. With light and eye
    /// at infinity it is the same for every pixel of a frame, so a renderer
    /// computes it once and passes it to [`SpecularLobe::specular`].
    #[inline(always)]
    pub fn fresnel<R: Real>(&self, geometry: &Geometry<R>) -> R {
        match *self {
            SpecularLobe::TorranceSparrow { fresnel, .. } => facet_fresnel(geometry, fresnel),
            _ => R::splat(1.0),
        }
    }

    /// The specular term s, given F from [`SpecularLobe::fresnel`].
    #[inline(always)]
    pub fn specular<R: Real>(&self, geometry: &Geometry<R>, fresnel: R) -> R {
        let terms = LobeTerms::new(geometry, self.terms_used());
        self.specular_with(geometry, &terms, fresnel)
    }

    /// [`SpecularLobe::specular`] given the geometry's [`LobeTerms`], which
    /// must hold this lobe's ([`SpecularLobe::terms_used`]): a renderer
    /// computes them once for all its models.
    #[inline(always)]
    pub fn specular_with<R: Real>(
        &self,
        geometry: &Geometry<R>,
        terms: &LobeTerms<R>,
        fresnel: R,
    ) -> R {
        let g = geometry;
        match *self {
            SpecularLobe::None => R::splat(0.0),
            SpecularLobe::Phong { c1 } => phong_with(g, terms.ln_r_dot_e, R::splat(c1)),
            SpecularLobe::BlinnPhong { c1 } => {
                blinn_phong_with(g, terms.ln_cos_alpha, R::splat(c1))
            }
            SpecularLobe::TorranceSparrow { facets, .. } => torrance_sparrow_with(
                g,
                terms.attenuation,
                #[inline(always)]
                || facets.eval_with(g.n_dot_h, g.sin2_alpha, terms),
                fresnel,
            ),
        }
    }

    /// The terms of the geometry this lobe takes ([`LobeTerms`]).
    pub fn terms_used(&self) -> TermsUsed {
        match *self {
            SpecularLobe::None => TermsUsed::default(),
            SpecularLobe::Phong { .. } => TermsUsed {
                ln_r_dot_e: true,
                ..TermsUsed::default()
            },
            SpecularLobe::BlinnPhong { .. } => TermsUsed {
                ln_cos_alpha: true,
                ..TermsUsed::default()
            },
            SpecularLobe::TorranceSparrow { facets, .. } => facets.terms_used(),
        }
    }

    /// s with its factors D, G and F, for inspection (`hilight eval`).
    pub fn eval(&self, geometry: &Geometry) -> SpecularTerms {
        let fresnel = self.fresnel(geometry);
        let s = self.specular(geometry, fresnel);
        match *self {
            SpecularLobe::TorranceSparrow { facets, .. } => {
                let g = geometry;
                SpecularTerms {
                    s,
                    d: Some(facets.eval(g.n_dot_h, g.sin2_alpha)),
                    g: Some(attenuation(g.n_dot_h, g.n_dot_e, g.n_dot_l, g.e_dot_h)),
                    f: Some(fresnel),
                }
            }
            _ => SpecularTerms {
                s,
                d: None,
                g: None,
                f: None,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_parse_back() {
        let (d, f) = (Distribution::D3, FresnelKind::Exact);
        for kind in ModelKind::ALL {
            assert_eq!(
                ModelSpec::from_label(kind.name(), d, f),
                Some(ModelSpec::new(kind))
            );
        }
        for distribution in Distribution::ALL {
            for fresnel in FresnelKind::ALL {
                let spec = ModelSpec {
                    kind: ModelKind::TorranceSparrow,
                    distribution,
                    fresnel,
                };
                assert_eq!(ModelSpec::from_label(&spec.label(), d, f), Some(spec));
            }
        }
        let spec = ModelSpec::from_label("torrance-sparrow", Distribution::D2, f).unwrap();
        assert_eq!(spec.distribution, Distribution::D2);
        for bad in [
            "cook-torrance",
            "torrance-sparrow-d4",
            "torrance-sparrow-d1-d2",
            "torrance-sparrow-",
            "torrance-sparrow-d1-",
            "phong-d1",
            "torrance-sparrowx",
            "",
        ] {
            assert_eq!(ModelSpec::from_label(bad, d, f), None, "{bad}");
        }
    }

    #[test]
    fn names_round_trip() {
        for kind in ModelKind::ALL {
            assert_eq!(ModelKind::from_name(kind.name()), Some(kind));
        }
        assert_eq!(ModelKind::from_name("cook-torrance"), None);
    }

    #[test]
    fn labels_name_only_non_default_choices() {
        let mut spec = ModelSpec::new(ModelKind::TorranceSparrow);
        assert_eq!(spec.label(), "torrance-sparrow");
        spec.distribution = Distribution::D1;
        spec.fresnel = FresnelKind::Schlick;
        assert_eq!(spec.label(), "torrance-sparrow-d1-schlick");
        let phong = ModelSpec {
            distribution: Distribution::D2,
            ..ModelSpec::new(ModelKind::Phong)
        };
        assert_eq!(phong.label(), "phong");
    }

    #[test]
    fn equal_beta_gives_equal_highlight_size() {
        // At α = β every N·H model is at half its peak.
        let aluminum = Material::preset("aluminum").unwrap();
        let beta = aluminum.shininess.beta().unwrap();
        let h = glam::Vec3::new(beta.sin(), 0.0, beta.cos());
        let geometry = Geometry::new(glam::Vec3::Z, h, h).unwrap();
        for distribution in Distribution::ALL {
            let facets = distribution.facets(aluminum.shininess).unwrap();
            let d = facets.eval(geometry.n_dot_h, geometry.sin2_alpha);
            assert!((d - 0.5).abs() < 1e-5, "{distribution}: {d}");
        }
    }
}
