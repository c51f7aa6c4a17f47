//! The flags of the commands that inspect the models: `eval` and `lobe`,
//! and the parsers of their values.

use super::material::{MaterialArgs, ModelArgs, model_parser};
use clap::Args;
use glam::Vec3;
use hilight::Error;
use hilight::brdf::{ModelKind, ModelSpec};
use hilight::inspect::eval::EvalRequest;
use hilight::inspect::lobe::{LobeRequest, LobeSpec};
use std::path::PathBuf;

/// `hilight eval`: one model at one geometry (see [`Command::Eval`]).
#[derive(Clone, Debug, Args)]
pub struct EvalArgs {
    /// The reflection model.
    #[arg(long, value_name = "MODEL", default_value = "torrance-sparrow",
          value_parser = model_parser())]
    pub model: ModelKind,
    /// Torrance-Sparrow's choices.
    #[command(flatten)]
    pub choices: ModelArgs,
    /// The material.
    #[command(flatten)]
    pub material: MaterialArgs,
    /// Surface normal N.
    #[arg(long, value_name = "X,Y,Z", default_value = "0,0,1",
          value_parser = parse_vec3, allow_hyphen_values = true)]
    pub normal: Vec3,
    /// Direction towards the light L.
    #[arg(long, value_name = "X,Y,Z", default_value = "0,0,1",
          value_parser = parse_vec3, allow_hyphen_values = true)]
    pub light: Vec3,
    /// Direction towards the eye E.
    #[arg(long, value_name = "X,Y,Z", default_value = "0,0,1",
          value_parser = parse_vec3, allow_hyphen_values = true)]
    pub eye: Vec3,
}

impl EvalArgs {
    /// The library's request.
    pub fn request(&self) -> hilight::Result<EvalRequest> {
        let spec = self.choices.spec(self.model);
        self.choices.check_used(&self.material, &[spec], "eval")?;
        Ok(EvalRequest {
            spec,
            material: self.material.resolve()?,
            normal: self.normal,
            light: self.light,
            eye: self.eye,
        })
    }
}

/// `hilight lobe`: the paper's Figures 5 and 6 (see [`Command::Lobe`]).
#[derive(Clone, Debug, Args)]
pub struct LobeArgs {
    /// The material.
    #[command(flatten)]
    pub material: MaterialArgs,
    /// Angle(s) of incidence θi in degrees, in [0, 90], comma-separated.
    #[arg(long, value_name = "DEG[,DEG...]", value_delimiter = ',', default_value = "30,70",
          allow_negative_numbers = true,
          value_parser = parse_incidence)]
    pub incidence: Vec<f32>,
    /// Models, comma-separated: lambert, phong, blinn-phong, torrance-sparrow,
    /// or a torrance-sparrow label naming its choices (torrance-sparrow-d1-schlick).
    #[arg(
        long,
        value_name = "LIST",
        value_delimiter = ',',
        default_value = "blinn-phong,torrance-sparrow"
    )]
    pub models: Vec<String>,
    /// Torrance-Sparrow's choices, for the models that do not name them.
    #[command(flatten)]
    pub choices: ModelArgs,
    /// Step between exit angles, in degrees, in [0.001, 90].
    #[arg(
        long,
        value_name = "DEG",
        default_value = "1",
        allow_negative_numbers = true
    )]
    pub step: f64,
    /// Write the samples as CSV to FILE.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Draw the polar plot into FILE (PNG, one panel per incidence).
    #[arg(long, value_name = "FILE")]
    pub png: Option<PathBuf>,
    /// Sweep the incidence over whole degrees A to B (in [0, 90]): one plot
    /// per degree, into DIR/png/lobe/ and the movie
    /// DIR/lobe-sweep.mp4 (an animated GIF without ffmpeg on PATH).
    #[arg(long, value_name = "A-B", value_parser = parse_sweep, conflicts_with_all = ["incidence", "csv", "png"])]
    pub sweep: Option<(u32, u32)>,
    /// The sweep's output directory.
    #[arg(
        long,
        value_name = "DIR",
        default_value = "out/lobe",
        requires = "sweep"
    )]
    pub out: PathBuf,
    /// The sweep movie's frames per second.
    #[arg(long, value_name = "FPS", default_value = "24", requires = "sweep", value_parser = parse_fps)]
    pub fps: f32,
}

/// Parse a sweep of incidences `A-B`, whole degrees with 0 ≤ A ≤ B ≤ 90.
pub fn parse_sweep(text: &str) -> Result<(u32, u32), String> {
    let bad = || format!("`{text}` is not a sweep A-B of whole degrees with 0 ≤ A ≤ B ≤ 90");
    let (first, last) = text.split_once('-').ok_or_else(bad)?;
    let first: u32 = first.trim().parse().map_err(|_| bad())?;
    let last: u32 = last.trim().parse().map_err(|_| bad())?;
    if first > last || last > 90 {
        return Err(bad());
    }
    Ok((first, last))
}

/// Parse a frame rate in the range a timeline's `fps` takes (what ffmpeg
/// encodes), so that a sweep is refused before its plots are drawn.
pub fn parse_fps(text: &str) -> Result<f32, String> {
    let (slowest, fastest) = hilight::scene::FPS_RANGE;
    match text.trim().parse::<f32>() {
        Ok(fps) if (slowest..=fastest).contains(&fps) => Ok(fps),
        _ => Err(format!(
            "`{text}` is not a frame rate in {slowest}..={fastest}"
        )),
    }
}

impl LobeArgs {
    /// The library's request.
    pub fn request(&self) -> hilight::Result<LobeRequest> {
        if self.material.pa.is_some() {
            return Err(Error::Input(
                "--pa has no effect on `lobe`: its values have no ambient term \
                 (pd·max(0, N·L) + ps·s)"
                    .into(),
            ));
        }
        let material = self.material.resolve()?;
        let (d, f) = self.choices.choices();
        let models = (self.models.iter())
            .map(|label| {
                ModelSpec::from_label(label.trim(), d, f).ok_or_else(|| unknown_model(label))
            })
            .collect::<hilight::Result<Vec<_>>>()?;
        self.choices.check_used(&self.material, &models, "lobe")?;
        Ok(LobeRequest {
            spec: LobeSpec {
                material,
                models,
                incidences_deg: self.incidence.clone(),
                step_deg: self.step,
            },
            title: self.material.describe(&material),
            csv: self.csv.clone(),
            png: self.png.clone(),
        })
    }
}

/// A model label [`ModelSpec::from_label`] does not know.
fn unknown_model(label: &str) -> Error {
    let names = ModelKind::ALL.map(ModelKind::name);
    Error::Input(format!(
        "unknown model '{label}': the models are {} (torrance-sparrow may be followed by \
         -d1, -d2, -d3 and -exact, -schlick, -one)",
        names.join(", ")
    ))
}

/// Parse `X,Y,Z`: exactly three comma-separated finite numbers (spaces
/// around them allowed).
pub fn parse_vec3(text: &str) -> Result<Vec3, String> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(format!(
            "expected three comma-separated numbers X,Y,Z, got {} part(s) in '{text}'",
            parts.len()
        ));
    }
    let mut xyz = [0f32; 3];
    for (slot, part) in xyz.iter_mut().zip(&parts) {
        *slot = match part.parse::<f32>() {
            Ok(value) if value.is_finite() => value,
            _ => return Err(format!("'{part}' in '{text}' is not a finite number")),
        };
    }
    Ok(Vec3::from_array(xyz))
}

/// Parse one angle of incidence in degrees, in [0, 90].
pub fn parse_incidence(text: &str) -> Result<f32, String> {
    match text.trim().parse::<f32>() {
        Ok(deg) if (0.0..=90.0).contains(&deg) => Ok(deg),
        Ok(deg) => Err(format!("{deg}° is outside [0, 90]")),
        Err(_) => Err(format!("'{text}' is not a number")),
    }
}
