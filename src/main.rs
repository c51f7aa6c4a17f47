//! The `hilight` binary: parses the command line, runs the subcommand from
//! the library and prints its result; errors go to stderr as `error: ...`
//! with their causes, and set the exit code (0 ok, 2 bad input, 1 other).

use clap::Parser;
use hilight::cli::{CheckArgs, Cli, Command, EvalArgs, LobeArgs, RenderArgs, exit_code};
use hilight::inspect::{eval, lobe, sweep};
use hilight::scene::{self, Scene};
use hilight::sequence::render_sequence;
use std::path::Path;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(error) => {
            // Usage errors exit 2 (clap's convention, and ours); --help and --version 0.
            let _ = error.print();
            return ExitCode::from(if error.use_stderr() { 2 } else { 0 });
        }
    };
    let result = match cli.command {
        None => run_render(&RenderArgs::default()),
        Some(Command::Render(args)) => run_render(&args),
        Some(Command::Check(args)) => run_check(&args),
        Some(Command::Eval(args)) => run_eval(&args),
        Some(Command::Lobe(args)) => run_lobe(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            exit_code(&error)
        }
    }
}

fn run_eval(args: &EvalArgs) -> anyhow::Result<()> {
    let report = eval::evaluate(&args.request()?)?;
    if report.opposite {
        eprintln!("note: L and E are opposite, so H is undefined: the specular term is 0");
    }
    println!("{}", report.to_json()?);
    Ok(())
}

fn run_lobe(args: &LobeArgs) -> anyhow::Result<()> {
    if let Some(range) = args.sweep {
        let report = sweep::run(&args.request()?, range, &args.out, args.fps)?;
        if !report.ffmpeg {
            eprintln!("note: {}", hilight::output::movie::NO_FFMPEG_NOTE);
        }
        println!("{} frames → {}", report.frames, report.movie.display());
        return Ok(());
    }
    if let Some(csv) = lobe::run(&args.request()?)? {
        print!("{csv}");
    }
    Ok(())
}

fn load(timeline: Option<&Path>) -> anyhow::Result<Scene> {
    Ok(match timeline {
        Some(path) => scene::load(path)?,
        None => scene::parse(
            scene::DEFAULT_TIMELINE,
            "the embedded sequences/default.json",
        )?,
    })
}

fn run_render(args: &RenderArgs) -> anyhow::Result<()> {
    let scene = load(args.timeline.as_deref())?;
    let summary = render_sequence(&scene, &args.options())?;
    if summary.saturated > 0 {
        eprintln!(
            "warning: {} samples exceeded the half-float maximum 65504 and were clamped; \
             set \"output\": {{\"exr\": \"float\"}} to keep them",
            summary.saturated
        );
    }
    if let Some(note) = &summary.note {
        eprintln!("note: {note}");
    }
    if !args.quiet {
        for movie in &summary.movies {
            println!("wrote {}", movie.display());
        }
        println!(
            "{} frames × {} models in {:.2} s ({:.0} Mpixel/s) → {}",
            summary.frames,
            summary.models,
            summary.wall.as_secs_f64(),
            summary.mpixels_per_s,
            summary.dir.display()
        );
    }
    Ok(())
}

fn run_check(args: &CheckArgs) -> anyhow::Result<()> {
    let scene = load(Some(&args.timeline))?;
    hilight::plan::SequencePlan::new(&scene)?;
    print!("{}", scene.summary());
    Ok(())
}
