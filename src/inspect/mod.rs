//! Inspection of the reflection models: one evaluation with its factors
//! ([`eval`], `hilight eval`) and the light reflected in the plane of
//! incidence, the paper's Figures 5 and 6 ([`lobe`] as data, [`crate::output::lobe_plot`] as a
//! picture, `hilight lobe`).
//!
//! Everything is computed by [`crate::brdf`], in f32, exactly as the renderer
//! does; this module only chooses the vectors and formats the results.

pub mod eval;
pub mod lobe;
pub mod sweep;

use crate::brdf::{Distribution, FresnelKind, ModelKind, ModelSpec};
use thiserror::Error;

/// An input the user can correct: a bad value or a degenerate request
/// (the binary's exit code 2).
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("{0}")]
pub struct InputError(pub String);

/// Parse a model name or label: `lambert`, `phong`, `blinn-phong`,
/// `torrance-sparrow`, the latter optionally followed by `-d1`/`-d2`/`-d3`
/// and `-exact`/`-schlick`/`-one` as in [`ModelSpec::label`]. The choices it
/// does not name are `distribution` and `fresnel`.
pub fn parse_model_label(
    label: &str,
    distribution: Distribution,
    fresnel: FresnelKind,
) -> Result<ModelSpec, InputError> {
    let unknown = || {
        let names: Vec<&str> = ModelKind::ALL.iter().map(|m| m.name()).collect();
        InputError(format!(
            "unknown model '{label}': the models are {} (torrance-sparrow may be followed by \
             -d1, -d2, -d3 and -exact, -schlick, -one)",
            names.join(", ")
        ))
    };
    let label = label.trim();
    let kind = ModelKind::from_name(label)
        .or_else(|| {
            label
                .starts_with("torrance-sparrow-")
                .then_some(ModelKind::TorranceSparrow)
        })
        .ok_or_else(unknown)?;
    let mut spec = ModelSpec {
        kind,
        distribution,
        fresnel,
    };
    let choices = label.strip_prefix(kind.name()).unwrap_or_default();
    for choice in choices.split('-').filter(|c| !c.is_empty()) {
        if let Some(d) = Distribution::from_name(choice) {
            spec.distribution = d;
        } else if let Some(f) = FresnelKind::from_name(choice) {
            spec.fresnel = f;
        } else {
            return Err(unknown());
        }
    }
    Ok(spec)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_parse_back() {
        let (d, f) = (Distribution::D3, FresnelKind::Exact);
        for kind in ModelKind::ALL {
            assert_eq!(
                parse_model_label(kind.name(), d, f),
                Ok(ModelSpec::new(kind))
            );
        }
        let spec = parse_model_label("torrance-sparrow-d1-schlick", d, f).unwrap();
        assert_eq!(spec.label(), "torrance-sparrow-d1-schlick");
        let spec = parse_model_label("torrance-sparrow", Distribution::D2, f).unwrap();
        assert_eq!(spec.distribution, Distribution::D2);
        for bad in [
            "cook-torrance",
            "torrance-sparrow-d4",
            "phong-d1",
            "torrance-sparrowx",
            "",
        ] {
            assert!(parse_model_label(bad, d, f).is_err(), "{bad}");
        }
    }
}
