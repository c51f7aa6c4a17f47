//! The ways of rendering a frame that `tradeoff` measures, for each model:
//! the reference first, the default second, then the cheaper options.

use crate::brdf::{Distribution, FresnelKind, ModelKind, ModelSpec};
use crate::scene::Sampling;

/// Samples per pixel of every model's reference image.
pub const REFERENCE_SAMPLES: u32 = 256;

/// One way of rendering the frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Configuration {
    /// A short name for tables and the plot.
    pub name: String,
    /// Where the samples go: the timeline's `samples`.
    pub sampling: Sampling,
    /// The model with its distribution and Fresnel term.
    pub spec: ModelSpec,
    /// The kernel: the plan's choice, or one forced.
    pub kernel: KernelChoice,
}

/// Which kernel a [`Configuration`] renders with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KernelChoice {
    /// What [`SequencePlan::new`](crate::plan::SequencePlan::new) chooses for the scene.
    Planned,
    /// The general kernel, even where a specialised one applies.
    General,
    /// The general kernel shading in f64.
    GeneralF64,
}

/// The reference of `kind`: the model in its most accurate form,
/// [`REFERENCE_SAMPLES`] stratified samples shaded in f64 (F per pixel),
/// and for Torrance-Sparrow the paper's D3 with the exact Fresnel term.
pub fn reference(kind: ModelKind) -> Configuration {
    Configuration {
        name: "reference".to_string(),
        sampling: Sampling::Stratified(REFERENCE_SAMPLES),
        spec: ModelSpec::new(kind),
        kernel: KernelChoice::GeneralF64,
    }
}

/// The configurations of `kind` measured, the [`reference()`] first and the
/// default (one sample, the planned kernel) second, then 4 and 16 samples
/// and adaptive sampling (`samples: "adaptive"`). Torrance-Sparrow, the
/// only model with a choice of D and F, adds Schlick's F, D1 and D2.
pub fn configurations(kind: ModelKind) -> Vec<Configuration> {
    let exact = ModelSpec::new(kind);
    let with = |name: &str, samples, spec, kernel| Configuration {
        name: name.to_string(),
        sampling: Sampling::Stratified(samples),
        spec,
        kernel,
    };
    use KernelChoice::{General, GeneralF64, Planned};
    let mut all = vec![
        reference(kind),
        with("default (1 spp)", 1, exact, Planned),
        with("4 spp", 4, exact, Planned),
        with("16 spp", 16, exact, Planned),
        Configuration {
            name: "adaptive".to_string(),
            sampling: Sampling::Adaptive,
            spec: exact,
            kernel: Planned,
        },
    ];
    if kind == ModelKind::TorranceSparrow {
        let distribution = |distribution| ModelSpec {
            distribution,
            ..exact
        };
        let schlick = ModelSpec {
            fresnel: FresnelKind::Schlick,
            ..exact
        };
        all.extend([
            with("Schlick F", 1, schlick, Planned),
            with("D1", 1, distribution(Distribution::D1), Planned),
            with("D2", 1, distribution(Distribution::D2), Planned),
        ]);
    }
    all.extend([
        with("general kernel", 1, exact, General),
        with("f64 shading", 1, exact, GeneralF64),
    ]);
    all
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_model_has_its_own_reference_first_and_default_second() {
        for kind in ModelKind::ALL {
            let all = configurations(kind);
            assert_eq!(all[0], reference(kind));
            assert_eq!(all[0].spec, ModelSpec::new(kind));
            assert_eq!(all[1].sampling, Sampling::Stratified(1));
            assert_eq!(all[1].kernel, KernelChoice::Planned);
            assert!(all.iter().all(|c| c.spec.kind == kind), "{kind:?}");
            let forced = |k| all.iter().filter(|c| c.kernel == k).count();
            assert_eq!(forced(KernelChoice::General), 1);
            assert_eq!(forced(KernelChoice::GeneralF64), 2, "the reference and f64");
        }
    }

    #[test]
    fn only_torrance_sparrow_varies_d_and_f() {
        let varied = |kind| {
            configurations(kind)
                .iter()
                .filter(|c| c.spec != ModelSpec::new(kind))
                .count()
        };
        assert_eq!(varied(ModelKind::TorranceSparrow), 3);
        for kind in [ModelKind::Lambert, ModelKind::Phong, ModelKind::BlinnPhong] {
            assert_eq!(varied(kind), 0);
        }
    }
}
