//! The ways of rendering a frame that `tradeoff` measures, for each model:
//! the reference first, the default second, then the cheaper options.

use crate::brdf::{Distribution, FresnelKind, ModelKind, ModelSpec};
use crate::scene::{Sampling, SpecularFilter};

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
    /// The timeline's `specular_filter` (none but in the filter's rows).
    pub specular_filter: SpecularFilter,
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
        specular_filter: SpecularFilter::None,
    }
}

/// The configurations of `kind` measured, the [`reference()`] first and the
/// default (one sample, the planned kernel) second, then 4 and 16 samples
/// and adaptive sampling (`samples: "adaptive"`). Torrance-Sparrow, the
/// only model with a choice of D and F, adds Schlick's F, D1 and D2. Every
/// model with a highlight adds the footprint filter (`specular_filter:
/// "footprint"`) at 1 sample and adaptive, and at [`REFERENCE_SAMPLES`],
/// where its error against the unfiltered reference is its bias (for
/// Torrance-Sparrow also with D1 and D2 at 1 sample).
pub fn configurations(kind: ModelKind) -> Vec<Configuration> {
    let exact = ModelSpec::new(kind);
    let with = |name: &str, samples, spec, kernel| Configuration {
        name: name.to_string(),
        sampling: Sampling::Stratified(samples),
        spec,
        kernel,
        specular_filter: SpecularFilter::None,
    };
    let filtered = |name: &str, sampling, spec| Configuration {
        name: name.to_string(),
        sampling,
        spec,
        kernel: KernelChoice::Planned,
        specular_filter: SpecularFilter::Footprint,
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
            specular_filter: SpecularFilter::None,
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
    if kind != ModelKind::Lambert {
        let bias = format!("{REFERENCE_SAMPLES} spp + filter (its bias)");
        all.extend([
            filtered("1 spp + filter", Sampling::Stratified(1), exact),
            filtered("adaptive + filter", Sampling::Adaptive, exact),
            filtered(&bias, Sampling::Stratified(REFERENCE_SAMPLES), exact),
        ]);
    }
    if kind == ModelKind::TorranceSparrow {
        let distribution = |distribution| ModelSpec {
            distribution,
            ..exact
        };
        all.extend([
            filtered(
                "D1 + filter",
                Sampling::Stratified(1),
                distribution(Distribution::D1),
            ),
            filtered(
                "D2 + filter",
                Sampling::Stratified(1),
                distribution(Distribution::D2),
            ),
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
        assert_eq!(varied(ModelKind::TorranceSparrow), 5);
        for kind in [ModelKind::Lambert, ModelKind::Phong, ModelKind::BlinnPhong] {
            assert_eq!(varied(kind), 0);
        }
    }

    #[test]
    fn every_model_with_a_highlight_measures_the_filter_and_its_bias() {
        for kind in ModelKind::ALL {
            let all = configurations(kind);
            let filtered: Vec<&Configuration> = (all.iter())
                .filter(|c| c.specular_filter == SpecularFilter::Footprint)
                .collect();
            if kind == ModelKind::Lambert {
                assert!(filtered.is_empty());
                continue;
            }
            let sampled = |s| {
                filtered
                    .iter()
                    .any(|c| c.sampling == s && c.spec == ModelSpec::new(kind))
            };
            assert!(sampled(Sampling::Stratified(1)) && sampled(Sampling::Adaptive));
            assert!(
                sampled(Sampling::Stratified(REFERENCE_SAMPLES)),
                "the bias row"
            );
            assert_eq!(
                all[0].specular_filter,
                SpecularFilter::None,
                "the reference"
            );
            assert_eq!(all[1].specular_filter, SpecularFilter::None, "the default");
        }
    }
}
