//! The argument groups `eval` and `lobe` share: the material
//! ([`MaterialArgs`]) and the models' choices ([`ModelArgs`]).

use clap::Args;
use clap::builder::{PossibleValuesParser, TypedValueParser};
use hilight::Error;
use hilight::brdf::{
    Distribution, FresnelKind, Material, ModelKind, ModelSpec, PRESETS, Shininess,
};

/// The material: a preset, with any of its parameters overridden.
#[derive(Clone, Debug, Args)]
pub struct MaterialArgs {
    /// Preset to start from (Blinn 1977, Figure 7).
    #[arg(long, value_name = "NAME", default_value = "aluminum",
          value_parser = PossibleValuesParser::new(PRESETS))]
    pub material: String,
    /// Ambient proportion pa (default 0).
    #[arg(long, value_name = "PA", allow_negative_numbers = true)]
    pub pa: Option<f32>,
    /// Diffuse proportion pd.
    #[arg(long, value_name = "PD", allow_negative_numbers = true)]
    pub pd: Option<f32>,
    /// Specular proportion ps.
    #[arg(long, value_name = "PS", allow_negative_numbers = true)]
    pub ps: Option<f32>,
    /// Index of refraction n, in [1, 1e6].
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub ior: Option<f32>,
    /// Shininess as c1, the exponent of D1 and of Blinn-Phong's (N·H)^c1,
    /// whose half falloff is β. Phong's (R·E) exponent is the one whose half
    /// falloff is 2β, as R·E spreads twice as fast: --c1 10 gives Phong the
    /// exponent 2.31 (`eval` prints it as "exponent").
    #[arg(long, value_name = "C1", allow_negative_numbers = true, conflicts_with_all = ["c2", "c3", "beta"])]
    pub c1: Option<f32>,
    /// Shininess as the D2 Gaussian's c2 (per radian).
    #[arg(long, value_name = "C2", allow_negative_numbers = true, conflicts_with_all = ["c3", "beta"])]
    pub c2: Option<f32>,
    /// Shininess as the D3 eccentricity c3, in [1e-4, 1].
    #[arg(
        long,
        value_name = "C3",
        allow_negative_numbers = true,
        conflicts_with = "beta"
    )]
    pub c3: Option<f32>,
    /// Shininess as the half-falloff angle β, in degrees.
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub beta: Option<f32>,
}

impl MaterialArgs {
    /// The material: the preset with the given parameters replaced, validated.
    pub fn resolve(&self) -> hilight::Result<Material> {
        let mut material = Material::preset(&self.material).ok_or_else(|| {
            Error::Input(format!(
                "unknown material '{}': the presets are {}",
                self.material,
                PRESETS.join(", ")
            ))
        })?;
        material.pa = self.pa.unwrap_or(0.0);
        material.pd = self.pd.unwrap_or(material.pd);
        material.ps = self.ps.unwrap_or(material.ps);
        material.ior = self.ior.unwrap_or(material.ior);
        if let Some(shininess) = self.shininess() {
            material.shininess = shininess;
        }
        material.validate().map_err(|source| Error::Parameter {
            context: "invalid material".into(),
            source,
        })?;
        Ok(material)
    }

    /// The shininess given on the command line, if any (β converted to radians).
    fn shininess(&self) -> Option<Shininess> {
        (self.c1.map(Shininess::C1))
            .or(self.c2.map(Shininess::C2))
            .or(self.c3.map(Shininess::C3))
            .or(self.beta.map(|deg| Shininess::Beta(deg.to_radians())))
    }

    /// A one-line description for plot titles: the preset's name, and the
    /// parameters as resolved.
    pub fn describe(&self, material: &Material) -> String {
        let shininess = match material.shininess {
            Shininess::C1(c1) => format!("c1 {c1}"),
            Shininess::C2(c2) => format!("c2 {c2}"),
            Shininess::C3(c3) => format!("c3 {c3}"),
            // β round-trips through radians: 10° would read 10.000001°.
            Shininess::Beta(beta) => format!("β {:.2}°", beta.to_degrees()),
        };
        let overridden = [self.pa, self.pd, self.ps, self.ior]
            .iter()
            .any(Option::is_some)
            || self.shininess().is_some();
        let name = if overridden {
            format!("{} (modified)", self.material)
        } else {
            self.material.clone()
        };
        format!(
            "{name}: pd {}, ps {}, n {}, {shininess}",
            material.pd, material.ps, material.ior
        )
    }
}

/// The Torrance-Sparrow model's choices.
#[derive(Clone, Copy, Debug, Args)]
pub struct ModelArgs {
    /// Torrance-Sparrow's facet distribution [default: d3].
    #[arg(long, value_name = "D", value_parser = distribution_parser())]
    pub distribution: Option<Distribution>,
    /// Torrance-Sparrow's Fresnel term [default: exact].
    #[arg(long, value_name = "F", value_parser = fresnel_parser())]
    pub fresnel: Option<FresnelKind>,
}

impl ModelArgs {
    /// The distribution and Fresnel term, the paper's where not given.
    pub fn choices(&self) -> (Distribution, FresnelKind) {
        (
            self.distribution.unwrap_or(Distribution::D3),
            self.fresnel.unwrap_or(FresnelKind::Exact),
        )
    }

    /// `kind` with these choices.
    pub fn spec(&self, kind: ModelKind) -> ModelSpec {
        let (distribution, fresnel) = self.choices();
        ModelSpec {
            kind,
            distribution,
            fresnel,
        }
    }

    /// The flags given that only Torrance-Sparrow reads, with `--ior` if
    /// `material` gives it: an error naming them when no model of `models`
    /// is Torrance-Sparrow, since they would change nothing.
    pub(super) fn check_used(
        &self,
        material: &MaterialArgs,
        models: &[ModelSpec],
        command: &str,
    ) -> hilight::Result<()> {
        if models.iter().any(|m| m.kind == ModelKind::TorranceSparrow) {
            return Ok(());
        }
        let given = [
            ("--distribution", self.distribution.is_some()),
            ("--fresnel", self.fresnel.is_some()),
            ("--ior", material.ior.is_some()),
        ];
        let unused: Vec<&str> = (given.iter())
            .filter(|(_, g)| *g)
            .map(|(f, _)| *f)
            .collect();
        match unused.as_slice() {
            [] => Ok(()),
            flags => Err(Error::Input(format!(
                "{} {} no effect on `{command}` without a torrance-sparrow model: only \
                 Torrance-Sparrow has a facet distribution and a Fresnel term",
                flags.join(", "),
                if flags.len() == 1 { "has" } else { "have" }
            ))),
        }
    }
}

fn distribution_parser() -> impl TypedValueParser<Value = Distribution> {
    PossibleValuesParser::new(Distribution::ALL.map(Distribution::name))
        .try_map(|name| Distribution::from_name(&name).ok_or("unknown distribution"))
}

fn fresnel_parser() -> impl TypedValueParser<Value = FresnelKind> {
    PossibleValuesParser::new(FresnelKind::ALL.map(FresnelKind::name))
        .try_map(|name| FresnelKind::from_name(&name).ok_or("unknown Fresnel term"))
}

pub(super) fn model_parser() -> impl TypedValueParser<Value = ModelKind> {
    PossibleValuesParser::new(ModelKind::ALL.map(ModelKind::name))
        .try_map(|name| ModelKind::from_name(&name).ok_or("unknown model"))
}
