//! The command line of the `hilight` binary: one clap `Cli` with a
//! [`Command`] per subcommand, the argument groups the subcommands share
//! ([`MaterialArgs`], [`ModelArgs`]) and their conversion into the library's
//! requests. A new subcommand is a new [`Command`] variant with its own
//! `Args` struct that flattens the shared groups it needs.
//!
//! It is the binary's, not the library's: the library's API is what these
//! flags are turned into. Errors are the library's [`Error`], whose
//! [`Error::exit_code`] decides every exit code.

use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::{Args, Parser, Subcommand};
use glam::Vec3;
use hilight::Error;
use hilight::brdf::{
    Distribution, FresnelKind, Material, ModelKind, ModelSpec, PRESETS, Shininess,
};
use hilight::inspect::eval::EvalRequest;
use hilight::inspect::lobe::{LobeRequest, LobeSpec};
use hilight::sequence::RenderOptions;
use hilight::sequence::frames::FrameRanges;
use hilight::sequence::progress::Progress;
use hilight::sequence::shard::{Shard, ShardMode};
use std::path::PathBuf;

/// hilight: the reflection models of Blinn 1977 ("Models of Light Reflection
/// for Computer Synthesized Pictures").
#[derive(Debug, Parser)]
#[command(name = "hilight", version, about, long_about = None)]
pub struct Cli {
    /// The subcommand to run; without one, hilight renders its embedded
    /// default sequence (a copy of sequences/default.json) into out/default.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// `hilight render`.
#[derive(Debug, Default, Args)]
pub struct RenderArgs {
    /// The timeline (JSON), `-` for the standard input; without it, the
    /// embedded default sequence.
    pub timeline: Option<PathBuf>,
    /// Write into DIR instead of the timeline's `output.dir`.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Render only these frames (1-based): A-B, A, or a comma-separated
    /// list of them (3-5,9), as `hilight verify` prints.
    #[arg(long, value_name = "A-B,...")]
    pub frames: Option<FrameRanges>,
    /// No progress bar and no summary line.
    #[arg(long)]
    pub quiet: bool,
    /// How to report finished frames: a bar on a terminal, one JSON line
    /// a frame on stderr ({"frame","done","total","elapsed","eta"}) for a
    /// render farm's manager, or nothing.
    #[arg(long, value_name = "HOW", default_value = "bar")]
    pub progress: Progress,
    /// Render only shard K of N (1 ≤ K ≤ N) of the frames, for N processes
    /// sharing a sequence; writes manifest.shard-K-of-N.json.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<Shard>,
    /// How --shard deals out the frames.
    #[arg(
        long,
        value_name = "MODE",
        default_value = "interleaved",
        requires = "shard"
    )]
    pub shard_mode: ShardMode,
    /// Skip the frames already complete in the output directory and made
    /// from this timeline; render the missing ones.
    #[arg(long)]
    pub resume: bool,
    /// Render even into a directory holding another timeline's frames,
    /// replacing them.
    #[arg(long)]
    pub force: bool,
    /// Print which specialisations the scene got (kernel, shadow rays,
    /// hoisted terms) and why, before rendering.
    #[arg(long)]
    pub explain: bool,
}

impl RenderArgs {
    /// The render options these flags ask for.
    pub fn options(&self) -> RenderOptions {
        RenderOptions {
            out: self.out.clone(),
            frames: self.frames.clone(),
            quiet: self.quiet,
            progress: self.progress,
            shard: self.shard.map(|shard| Shard {
                mode: self.shard_mode,
                ..shard
            }),
            resume: self.resume,
            force: self.force,
        }
    }
}

/// `hilight verify`.
#[derive(Debug, Args)]
pub struct VerifyArgs {
    /// The output directory of a render (or of all its shards).
    pub dir: PathBuf,
    /// The timeline; without it, the one recorded in the directory's manifest.
    #[arg(long, value_name = "FILE")]
    pub timeline: Option<PathBuf>,
}

/// `hilight manifest`.
#[derive(Debug, Args)]
pub struct ManifestArgs {
    /// What to do with the manifests.
    #[command(subcommand)]
    pub action: ManifestAction,
}

/// `hilight manifest ...`.
#[derive(Debug, Subcommand)]
pub enum ManifestAction {
    /// Join the shard manifests (manifest.shard-K-of-N.json) of DIR into
    /// DIR/manifest.json.
    Merge {
        /// The output directory the shards rendered into.
        dir: PathBuf,
    },
}

/// `hilight check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The timeline (JSON); `-` reads it from the standard input.
    pub timeline: PathBuf,
}

/// `hilight movie`.
#[derive(Debug, Args)]
pub struct MovieArgs {
    /// The output directory of a render.
    pub dir: PathBuf,
}

/// `hilight view`.
#[derive(Debug, Args)]
pub struct ViewArgs {
    /// The output directory of a render (it holds index.html).
    pub dir: PathBuf,
    /// The port on 127.0.0.1; 0 picks a free one.
    #[arg(long, default_value_t = 0)]
    pub port: u16,
}

/// `hilight bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// The timeline (JSON), e.g. sequences/bench-orbit.json.
    pub timeline: PathBuf,
    /// How many times to render all frames (the median is reported), at least 1.
    #[arg(long, default_value_t = 5,
          value_parser = clap::value_parser!(u64).range(1..).map(|runs| runs as usize))]
    pub runs: usize,
    /// Time only N frames, spread evenly over the timeline (first and last
    /// included).
    #[arg(long, value_name = "N")]
    pub frames: Option<u32>,
    /// Square resolutions to time instead of the timeline's, e.g.
    /// 256,512,1024,2048: one row of a cost-growth table each.
    #[arg(long, value_delimiter = ',', value_name = "N,..")]
    pub size: Vec<u32>,
    /// Samples per pixel to time instead of the timeline's, e.g. 1,4,16,64.
    #[arg(long, value_delimiter = ',', value_name = "N,..")]
    pub samples: Vec<u32>,
    /// Numbers of models to time, e.g. 1,2,4,6: the timeline's first ones,
    /// extended by those of lambert, phong, blinn-phong, torrance-sparrow,
    /// torrance-sparrow-d1, torrance-sparrow-d2 and the three with Schlick's
    /// Fresnel that it lacks. With several lists, every combination.
    #[arg(long, value_delimiter = ',', value_name = "N,..")]
    pub models: Vec<usize>,
    /// Trace the primary visibility every frame, even where the plan would
    /// trace it once for the sequence (the uncached path, for comparison).
    #[arg(long)]
    pub per_frame: bool,
}

/// `hilight tradeoff`.
#[derive(Debug, Args)]
pub struct TradeoffArgs {
    /// The timeline (JSON), e.g. sequences/bench-orbit.json.
    pub timeline: PathBuf,
    /// The frame to measure (1-based); the middle frame by default.
    #[arg(long, value_name = "N")]
    pub frame: Option<u32>,
    /// Write tradeoff.md, tradeoff.csv and tradeoff.png into DIR instead of
    /// out/tradeoff/NAME.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// How many times to render each configuration (the median is reported).
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..))]
    pub runs: u32,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Render a timeline: a frame sequence for every model (EXR and PNG),
    /// and a manifest.
    Render(RenderArgs),
    /// Validate a timeline without rendering and print its summary.
    Check(CheckArgs),
    /// Measure the trace+shade core on a timeline, output off.
    Bench(BenchArgs),
    /// Make a render's movies, contact sheet, viewer page and differences
    /// again from the frames on disk (the timeline is read from
    /// OUT_DIR/manifest.json, or a shard's manifest); lists the frames to
    /// render if some are missing.
    Movie(MovieArgs),
    /// Serve a render's viewer page on 127.0.0.1 (for a remote or headless
    /// machine: `ssh -L PORT:127.0.0.1:PORT`) and print its URL; files
    /// outside OUT_DIR are never served.
    View(ViewArgs),
    /// Measure speed against accuracy on one frame: a 256-sample reference
    /// shaded in f64, then fewer samples, Schlick's F, D1 and D2, the general
    /// kernel and f64 shading, each timed and compared with the reference
    /// (PSNR, max error, ꟻLIP).
    Tradeoff(TradeoffArgs),
    /// Evaluate one model at one geometry and print its terms as JSON.
    ///
    /// Prints {"model", "diffuse", "specular", "d", "g", "f", "intensity",
    /// "exponent", "c1", "c2", "c3", "beta_deg"}: diffuse = max(0, N·L),
    /// specular = s, d/g/f the Torrance-Sparrow factors (null for the other
    /// models), intensity = pa + pd·diffuse + ps·specular, exponent the one
    /// Phong or Blinn-Phong used (null for the others), then the material's
    /// shininess in each unit (null where it has no half-falloff angle).
    /// The numbers are the f32 results, each written as the shortest decimal
    /// that reads back to it: 0.36 + 0.6 is 0.96000004 in f32.
    /// The vectors need not be unit length; a zero vector is an error (exit 2).
    /// L = −E leaves H undefined: the specular term (and d, g, f) is then 0 by
    /// definition, with a note on stderr.
    Eval(EvalArgs),
    /// Sample the light reflected in the plane of incidence (the paper's
    /// Figures 5 and 6) as CSV and/or a polar plot.
    ///
    /// N = (0,0,1), L = (−sin θi, 0, cos θi), E = (sin θe, 0, cos θe). Each
    /// value is pd·max(0, N·L) + ps·s (no ambient). The CSV's header is
    /// `exit_deg,` then one column per model label; with several incidences it
    /// is `incidence_deg,exit_deg,...`, the rows of each incidence in turn.
    /// The exit angles run from −90 to 90 by --step, plus ±89.5, ±89.9 and
    /// ±89.99 to show the grazing behaviour; at exactly ±90 the eye is in the
    /// surface plane and s = 0. Without --csv or --png the CSV goes to stdout.
    Lobe(LobeArgs),
    /// Check that a rendered sequence is complete: every frame of the
    /// timeline present, readable and made from it, nothing extra.
    ///
    /// Exits 0 when complete, 3 when not, printing what is missing as a
    /// --frames list to render again.
    Verify(VerifyArgs),
    /// Manifests of sharded renders.
    Manifest(ManifestArgs),
}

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
    fn check_used(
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

fn model_parser() -> impl TypedValueParser<Value = ModelKind> {
    PossibleValuesParser::new(ModelKind::ALL.map(ModelKind::name))
        .try_map(|name| ModelKind::from_name(&name).ok_or("unknown model"))
}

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

/// Parse a frame rate: a finite number > 0.
pub fn parse_fps(text: &str) -> Result<f32, String> {
    match text.trim().parse::<f32>() {
        Ok(fps) if fps.is_finite() && fps > 0.0 => Ok(fps),
        _ => Err(format!("`{text}` is not a frame rate > 0")),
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

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn bench_growth_flags_are_lists() {
        let cli = Cli::parse_from([
            "hilight",
            "bench",
            "t.json",
            "--size",
            "256,512,1024,2048",
            "--samples",
            "1,4",
            "--models",
            "1,2,4,6",
            "--frames",
            "8",
        ]);
        let Some(Command::Bench(args)) = cli.command else {
            panic!("not bench")
        };
        assert_eq!(args.size, [256, 512, 1024, 2048]);
        assert_eq!(args.samples, [1, 4]);
        assert_eq!(args.models, [1, 2, 4, 6]);
        assert_eq!((args.frames, args.runs), (Some(8), 5));
        let plain = Cli::parse_from(["hilight", "bench", "t.json"]);
        let Some(Command::Bench(args)) = plain.command else {
            panic!("not bench")
        };
        assert!(args.size.is_empty() && args.models.is_empty() && args.frames.is_none());
        for bad in [["--size", "256,x"], ["--models", "-1"], ["--frames", "two"]] {
            let mut argv = vec!["hilight", "bench", "t.json"];
            argv.extend(bad);
            assert!(Cli::try_parse_from(argv).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn render_flags_become_options() {
        let cli = Cli::parse_from([
            "hilight",
            "render",
            "t.json",
            "--frames",
            "3-7,9",
            "--shard",
            "2/3",
            "--shard-mode",
            "blocked",
            "--resume",
        ]);
        let Some(Command::Render(args)) = cli.command else {
            panic!("not render")
        };
        let options = args.options();
        assert_eq!(options.frames.unwrap().to_string(), "3-7,9");
        let shard = options.shard.unwrap();
        assert_eq!(
            (shard.index, shard.count, shard.mode),
            (2, 3, ShardMode::Blocked)
        );
        assert!(options.resume && !options.force);
        for bad in [
            ["--frames", "0-3"],
            ["--shard", "4/3"],
            ["--shard-mode", "blocked"],
        ] {
            let args = ["hilight", "render", "t.json", bad[0], bad[1]];
            assert!(Cli::try_parse_from(args).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn sweeps_parse() {
        assert_eq!(parse_sweep("0-89"), Ok((0, 89)));
        assert_eq!(parse_sweep("30-30"), Ok((30, 30)));
        for bad in ["5-2", "0-91", "-3", "a-b", "30"] {
            assert!(parse_sweep(bad).is_err(), "{bad}");
        }
        assert!(parse_fps("0").is_err() && parse_fps("nan").is_err());
    }

    #[test]
    fn the_cli_is_consistent() {
        Cli::command().debug_assert();
    }

    #[test]
    fn vectors_parse_strictly() {
        assert_eq!(parse_vec3("1, -2,3e-1"), Ok(Vec3::new(1.0, -2.0, 0.3)));
        for bad in [
            "1,2", "1,2,3,4", "1,x,3", "1,inf,0", "nan,0,0", "1e39,0,0", "",
        ] {
            assert!(parse_vec3(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn material_overrides_apply() {
        let cli = Cli::parse_from([
            "hilight",
            "eval",
            "--material",
            "mgo",
            "--pa",
            "0.1",
            "--beta",
            "10",
        ]);
        let Some(Command::Eval(args)) = cli.command else {
            panic!("not eval")
        };
        let m = args.material.resolve().unwrap();
        assert_eq!((m.pa, m.pd, m.ior), (0.1, 0.333, 1.8));
        assert_eq!(m.shininess, Shininess::Beta(10f32.to_radians()));
        let title = args.material.describe(&m);
        assert_eq!(title, "mgo (modified): pd 0.333, ps 0.667, n 1.8, β 10.00°");
    }
}
