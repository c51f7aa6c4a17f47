//! The command line of the `hilight` binary: one clap `Cli` with a
//! [`Command`] per subcommand, the argument groups the subcommands share
//! ([`material::MaterialArgs`], [`material::ModelArgs`]) and their conversion into the library's
//! requests. A new subcommand is a new [`Command`] variant with its own
//! `Args` struct that flattens the shared groups it needs.
//!
//! It is the binary's, not the library's: the library's API is what these
//! flags are turned into. Errors are the library's [`Error`], whose
//! [`Error::exit_code`] decides every exit code.

mod inspect;
mod material;
mod measure;
mod render;

pub use inspect::*;
pub use measure::*;
pub use render::*;

use clap::{Parser, Subcommand};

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
    /// Measure speed against accuracy for every model, on one frame or a
    /// run of frames: each model's 256-sample reference shaded in f64, then
    /// fewer samples (and for Torrance-Sparrow Schlick's F, D1 and D2), the
    /// general kernel and f64 shading, each timed and compared with the
    /// reference (PSNR, max error, ꟻLIP, relative error, flicker).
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
    /// At L = −E no normal sees both above its surface, and H is undefined:
    /// the specular term (and d, g, f) is then 0, with a note on stderr for
    /// the models that have one.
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

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;
    use glam::Vec3;
    use hilight::brdf::Shininess;
    use hilight::sequence::ShardMode;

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

    /// A count of runs past what anyone times is refused as the flag's
    /// error: the timings of every run were reserved first, and 2⁶⁴ − 1
    /// panicked, 10¹¹ aborted out of memory.
    #[test]
    fn runs_are_at_most_a_thousand() {
        for command in ["bench", "tradeoff"] {
            let runs = |n: &str| Cli::try_parse_from(["hilight", command, "t.json", "--runs", n]);
            assert!(runs(&MAX_RUNS.to_string()).is_ok(), "{command}");
            for bad in [
                "0",
                "1001",
                "99999999999",
                "4294967295",
                "18446744073709551615",
            ] {
                let error = runs(bad).unwrap_err();
                assert!(
                    error.to_string().contains("--runs"),
                    "{command} {bad}: {error}"
                );
                assert_eq!(error.exit_code(), 2, "{command} {bad}");
            }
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
        // Past what ffmpeg takes, which the timeline's `fps` also refuses.
        for bad in ["1e-45", "0.001", "1001", "1e10", "inf"] {
            assert!(parse_fps(bad).is_err(), "{bad}");
        }
        assert_eq!(parse_fps("0.01"), Ok(0.01));
        assert_eq!(parse_fps("1000"), Ok(1000.0));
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
