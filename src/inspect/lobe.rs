//! `hilight lobe` as data: the light reflected in each direction of the
//! plane of incidence (Blinn 1977, Figures 5 and 6).
//!
//! N = (0, 0, 1), the light at θi on the left, L = (−sin θi, 0, cos θi), and
//! the eye at θe, E = (sin θe, 0, cos θe), θe from −90° (the light's side)
//! to 90°. Each value is pd·max(0, N·L) + ps·s, without the ambient term: a
//! half circle of radius pd·cos θi (the diffuse part) plus a bump (the
//! specular part). At exactly θe = ±90° the eye lies in the surface plane,
//! N·E = 0, and the models define s = 0 there; the samples at ±89.5°,
//! ±89.9° and ±89.99° show how the specular part behaves on the way (the
//! Torrance-Sparrow 1/(N·E) grows until G caps it).

use crate::brdf::lobe::{Lobe, exit_angles, sample_lobe};
use crate::brdf::{Material, ModelSpec, Shader};
use crate::error::{Error, Result};
use crate::output::lobe_plot;
use std::fmt::Write as _;
use std::path::PathBuf;

/// What to sample.
#[derive(Clone, Debug, PartialEq)]
pub struct LobeSpec {
    /// The material (validated again when the models are resolved).
    pub material: Material,
    /// The models, one curve each; their labels must differ.
    pub models: Vec<ModelSpec>,
    /// The angles of incidence θi in degrees, in [0, 90]: one lobe each.
    pub incidences_deg: Vec<f32>,
    /// The step between exit angles in degrees, in [0.001, 90].
    pub step_deg: f64,
}

/// A [`LobeSpec`] with where to write it.
#[derive(Clone, Debug, PartialEq)]
pub struct LobeRequest {
    /// The samples.
    pub spec: LobeSpec,
    /// The material's description, for the plot's titles.
    pub title: String,
    /// Where to write the CSV.
    pub csv: Option<PathBuf>,
    /// Where to write the PNG.
    pub png: Option<PathBuf>,
}

/// The models of `spec` resolved for its material, with their labels.
fn shaders(spec: &LobeSpec) -> Result<Vec<(String, Shader)>> {
    if spec.models.is_empty() {
        return Err(Error::Input("--models needs at least one model".into()));
    }
    let mut shaders: Vec<(String, Shader)> = Vec::new();
    for &model in &spec.models {
        let label = model.label();
        if shaders.iter().any(|(l, _)| *l == label) {
            return Err(Error::Input(format!("the model {label} is listed twice")));
        }
        let shader = Shader::new(model, spec.material).map_err(|source| Error::Parameter {
            context: format!("cannot use {label} with this material"),
            source,
        })?;
        shaders.push((label, shader));
    }
    Ok(shaders)
}

/// One lobe per angle of incidence of `spec`.
pub fn sample(spec: &LobeSpec) -> Result<Vec<Lobe>> {
    if spec.incidences_deg.is_empty() {
        return Err(Error::Input("--incidence needs at least one angle".into()));
    }
    if let Some(bad) = (spec.incidences_deg.iter()).find(|d| !(0.0..=90.0).contains(*d)) {
        return Err(Error::Input(format!(
            "the incidence {bad}° is outside [0, 90]"
        )));
    }
    let shaders = shaders(spec)?;
    let exits = exit_angles(spec.step_deg).map_err(Error::Input)?;
    Ok(spec
        .incidences_deg
        .iter()
        .map(|&incidence| sample_lobe(&shaders, incidence, &exits))
        .collect())
}

/// The lobes as CSV: `exit_deg,<label>...` for one lobe, and
/// `incidence_deg,exit_deg,<label>...` (the rows of each incidence in turn)
/// for several. Numbers are f32 in their shortest exact form.
pub fn to_csv(lobes: &[Lobe]) -> String {
    let several = lobes.len() > 1;
    let mut csv = String::new();
    if several {
        csv.push_str("incidence_deg,");
    }
    csv.push_str("exit_deg");
    for curve in lobes.first().map_or(&[][..], |l| &l.curves) {
        csv.push(',');
        csv.push_str(&curve.label);
    }
    csv.push('\n');
    for lobe in lobes {
        for (row, exit) in lobe.exit_deg.iter().enumerate() {
            if several {
                let _ = write!(csv, "{},", lobe.incidence_deg);
            }
            let _ = write!(csv, "{exit}");
            for curve in &lobe.curves {
                let _ = write!(csv, ",{}", curve.values[row]);
            }
            csv.push('\n');
        }
    }
    csv
}

/// Sample `request`, write its CSV and PNG where asked, and return the CSV
/// when neither was asked (for stdout).
pub fn run(request: &LobeRequest) -> Result<Option<String>> {
    let lobes = sample(&request.spec)?;
    let csv = to_csv(&lobes);
    if let Some(path) = &request.csv {
        std::fs::write(path, &csv).map_err(|source| Error::Io {
            path: path.clone(),
            source,
        })?;
    }
    if let Some(path) = &request.png {
        lobe_plot::render(&lobes, &request.title)?
            .save_with_format(path, image::ImageFormat::Png)
            .map_err(|source| Error::Image {
                path: path.clone(),
                source,
            })?;
    }
    Ok((request.csv.is_none() && request.png.is_none()).then_some(csv))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::lobe::plane_direction;
    use crate::brdf::{ModelKind, fresnel_dielectric};
    use glam::Vec3;

    fn spec(models: &[ModelKind], incidences: &[f32]) -> LobeSpec {
        LobeSpec {
            material: Material::preset("aluminum").unwrap(),
            models: models.iter().map(|&k| ModelSpec::new(k)).collect(),
            incidences_deg: incidences.to_vec(),
            step_deg: 1.0,
        }
    }

    #[test]
    fn exit_angles_cover_the_half_plane_and_the_grazing_samples() {
        let angles = exit_angles(1.0).unwrap();
        assert_eq!(angles.len(), 181 + 6);
        assert_eq!((angles[0], angles[angles.len() - 1]), (-90.0, 90.0));
        assert!(angles.windows(2).all(|w| w[0] < w[1]));
        for a in [-89.99, -89.9, -89.5, 0.0, 89.5, 89.9, 89.99] {
            assert!(angles.contains(&a), "{a}");
        }
        // A step that does not divide 180 still ends at 90; one that hits 89.5 has no duplicate.
        assert_eq!(exit_angles(7.0).unwrap().last(), Some(&90.0));
        assert_eq!(exit_angles(0.5).unwrap().len(), 361 + 4);
        assert!(exit_angles(0.0).is_err() && exit_angles(f64::NAN).is_err());
        let fine = exit_angles(0.1).unwrap();
        assert!(fine.contains(&30.0) && fine.contains(&-0.1) && fine.contains(&89.9));
        assert_eq!(fine.len(), 1801 + 2); // ±89.5 and ±89.9 are on the grid.
    }

    #[test]
    fn directions_are_unit_and_exact_at_the_ends() {
        assert_eq!(plane_direction(0.0), Vec3::Z);
        assert_eq!(plane_direction(90.0), Vec3::X);
        assert_eq!(plane_direction(-90.0), -Vec3::X);
        let d = plane_direction(-30.0);
        assert!((d.x + 0.5).abs() < 1e-7 && (d.length() - 1.0).abs() < 1e-7);
    }

    #[test]
    fn lambert_is_a_half_circle() {
        let lobes = sample(&spec(&[ModelKind::Lambert], &[30.0, 70.0])).unwrap();
        for lobe in &lobes {
            let expected = 0.6 * lobe.incidence_deg.to_radians().cos();
            assert!(
                lobe.curves[0]
                    .values
                    .iter()
                    .all(|v| (v - expected).abs() < 1e-6)
            );
        }
    }

    #[test]
    fn mirror_direction_hand_worked() {
        // θe = θi: H = N, D = 1, G = 1, s = F(cos θi)/cos θi for Torrance-Sparrow
        // and s = 1 for Blinn-Phong.
        let lobes = sample(&spec(
            &[ModelKind::BlinnPhong, ModelKind::TorranceSparrow],
            &[30.0],
        ))
        .unwrap();
        let row = lobes[0].exit_deg.iter().position(|&a| a == 30.0).unwrap();
        let cos = 30f32.to_radians().cos();
        let blinn = 0.6 * cos + 0.4;
        let ts = 0.6 * cos + 0.4 * fresnel_dielectric(cos, 200.0) / cos;
        assert!((lobes[0].curves[0].values[row] - blinn).abs() < 1e-5);
        assert!((lobes[0].curves[1].values[row] - ts).abs() < 1e-5);
        assert_eq!(lobes[0].peak(0).map(|p| p.0), Some(30.0));
    }

    #[test]
    fn grazing_torrance_sparrow_is_finite_and_zero_at_90() {
        let lobes = sample(&spec(&[ModelKind::TorranceSparrow], &[70.0])).unwrap();
        let lobe = &lobes[0];
        let at =
            |a: f32| lobe.curves[0].values[lobe.exit_deg.iter().position(|&x| x == a).unwrap()];
        assert!(
            lobe.curves[0]
                .values
                .iter()
                .all(|v| v.is_finite() && *v >= 0.0)
        );
        let diffuse = 0.6 * 70f32.to_radians().cos();
        assert!((at(90.0) - diffuse).abs() < 1e-6);
        assert!(at(89.99) > diffuse);
    }

    #[test]
    fn csv_has_one_column_per_model_and_an_incidence_column_for_several() {
        let one = to_csv(&sample(&spec(&[ModelKind::Lambert, ModelKind::Phong], &[30.0])).unwrap());
        assert!(one.starts_with("exit_deg,lambert,phong\n-90,"));
        assert_eq!(one.lines().count(), 1 + 187);
        let two = to_csv(&sample(&spec(&[ModelKind::Lambert], &[30.0, 70.0])).unwrap());
        assert!(two.starts_with("incidence_deg,exit_deg,lambert\n30,-90,"));
        assert_eq!(two.lines().count(), 1 + 2 * 187);
    }

    #[test]
    fn bad_requests_are_input_errors() {
        let twice = spec(&[ModelKind::Phong, ModelKind::Phong], &[30.0]);
        let err = sample(&twice).unwrap_err();
        assert!(matches!(err, Error::Input(_)), "{err}");
        assert_eq!(err.exit_code(), 2);
        assert!(sample(&spec(&[], &[30.0])).is_err());
        assert!(sample(&spec(&[ModelKind::Phong], &[95.0])).is_err());
    }
}
