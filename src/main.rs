//! The `hilight` binary: parses the command line, runs the subcommand from
//! the library and prints its result; errors go to stderr as `error: ...`
//! with their causes, and set the exit code (0 ok, 2 bad input, 3 incomplete
//! output, 130 interrupted by SIGINT and 143 by SIGTERM, 1 other, among them
//! a directory another render holds; docs/limits.md).

mod cli;

use clap::Parser;
use cli::{
    BenchArgs, CheckArgs, Cli, Command, EvalArgs, LobeArgs, ManifestAction, MovieArgs, RenderArgs,
    TradeoffArgs, VerifyArgs, ViewArgs,
};
use hilight::brdf::ModelKind;
use hilight::inspect::{eval, lobe, sweep};
use hilight::scene::{self, Scene};
use hilight::sequence::{install_interrupt_handlers, merge_manifests, render_sequence};
use hilight::tradeoff::Frames;
use hilight::{Error, Result};
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

/// Set once stdout is found closed (`hilight lobe | head`): later output
/// is dropped.
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// Write to stdout. A closed stdout ends the output quietly and the command
/// goes on to the status it would have had (ripgrep's convention); any
/// other failure, such as a full disk, is an error naming stdout.
fn emit(text: std::fmt::Arguments<'_>) -> hilight::Result<()> {
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return Ok(());
    }
    let mut stdout = std::io::stdout().lock();
    match stdout.write_fmt(text).and_then(|()| stdout.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
            STDOUT_CLOSED.store(true, Ordering::Relaxed);
            Ok(())
        }
        result => result.map_err(|source| Error::Io {
            path: PathBuf::from("stdout"),
            source,
        }),
    }
}

/// `print!` through [`emit`].
macro_rules! out {
    ($($arg:tt)*) => { emit(format_args!($($arg)*)) };
}

/// `println!` through [`emit`].
macro_rules! outln {
    () => { emit(format_args!("\n")) };
    ($($arg:tt)*) => { emit(format_args!("{}\n", format_args!($($arg)*))) };
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(error) => {
            // Usage errors exit 2 (clap's convention, and ours); --help and --version 0.
            let _ = error.print();
            return ExitCode::from(if error.use_stderr() { 2 } else { 0 });
        }
    };
    // HILIGHT_SIMD is checked before any command runs: a bad one is bad input.
    let result = hilight::math::simd::Level::from_env()
        .map_err(Error::Input)
        .and_then(|_| run(cli.command));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {}", message(&error));
            ExitCode::from(error.exit_code())
        }
    }
}

/// Run `command` (None: render the embedded default sequence).
fn run(command: Option<Command>) -> Result<()> {
    match command {
        // The embedded default always renders into out/default, replacing
        // what an older build of hilight left there.
        None => run_render(&RenderArgs {
            force: true,
            ..RenderArgs::default()
        }),
        Some(Command::Render(args)) => run_render(&args),
        Some(Command::Check(args)) => run_check(&args),
        Some(Command::Bench(args)) => run_bench(&args),
        Some(Command::Movie(args)) => run_movie(&args),
        Some(Command::View(args)) => run_view(&args),
        Some(Command::Tradeoff(args)) => run_tradeoff(&args),
        Some(Command::Eval(args)) => run_eval(&args),
        Some(Command::Lobe(args)) => run_lobe(&args),
        Some(Command::Verify(args)) => run_verify(&args),
        Some(Command::Manifest(args)) => match args.action {
            ManifestAction::Merge { dir } => run_merge(&dir),
        },
    }
}

/// The error and its causes, each cause only if the message does not
/// already end with it (several of our errors and of serde's print their
/// cause themselves).
fn message(error: &Error) -> String {
    let mut text = String::new();
    let chain = std::iter::successors(Some(error as &dyn std::error::Error), |e| e.source());
    for cause in chain {
        let cause = cause.to_string();
        if !text.ends_with(&cause) {
            if !text.is_empty() {
                text.push_str(": ");
            }
            text.push_str(&cause);
        }
    }
    text
}

/// The plan of `scene`; a model its materials cannot take is bad input.
fn plan(scene: &Scene) -> Result<hilight::plan::SequencePlan> {
    hilight::plan::SequencePlan::new(scene).map_err(|source| Error::Parameter {
        context: scene.name.clone(),
        source,
    })
}

fn run_eval(args: &EvalArgs) -> Result<()> {
    let request = args.request()?;
    let report = eval::evaluate(&request)?;
    // Lambert has no specular term, and Phong's R·E needs no H.
    let note = match request.spec.kind {
        _ if !report.opposite => None,
        ModelKind::Lambert => None,
        ModelKind::Phong => Some("no normal sees both above its surface"),
        ModelKind::BlinnPhong | ModelKind::TorranceSparrow => Some("so H is undefined"),
    };
    if let Some(why) = note {
        eprintln!("note: L and E are opposite, {why}: the specular term is 0");
    }
    outln!("{}", report.to_json()?)?;
    Ok(())
}

fn run_lobe(args: &LobeArgs) -> Result<()> {
    if let Some(range) = args.sweep {
        let report = sweep::run(&args.request()?, range, &args.out, args.fps)?;
        if !report.ffmpeg {
            eprintln!("note: {}", hilight::output::movie::NO_FFMPEG_NOTE);
        }
        outln!("{} frames → {}", report.frames, report.movie.display())?;
        return Ok(());
    }
    if let Some(csv) = lobe::run(&args.request()?)? {
        out!("{csv}")?;
    }
    Ok(())
}

fn load(timeline: Option<&Path>) -> Result<Scene> {
    Ok(match timeline {
        Some(path) => scene::load(path)?,
        None => scene::parse(
            scene::DEFAULT_TIMELINE,
            "the embedded sequences/default.json",
        )?,
    })
}

fn run_render(args: &RenderArgs) -> Result<()> {
    let scene = load(args.timeline.as_deref())?;
    if args.explain {
        for line in plan(&scene)?.explain() {
            outln!("{line}")?;
        }
    }
    // Without the handler Ctrl-C still stops the render at once, and no file
    // is left half-written: only the manifest of the frames done is lost.
    if let Err(error) = install_interrupt_handlers() {
        eprintln!("warning: Ctrl-C will not write the manifest: {error}");
    }
    let summary = render_sequence(&scene, &args.options())?;
    for warning in &summary.warnings {
        eprintln!("warning: {warning}");
    }
    if let Some(note) = &summary.note {
        eprintln!("note: {note}");
    }
    if !args.quiet {
        if scene.output.auto_exposure {
            outln!(
                "exposure: auto, {:+.2} stops for every frame and model",
                summary.exposure
            )?;
        }
        out!("{summary}")?;
        print_watch(&summary.dir, &summary.movies)?;
    }
    Ok(())
}

/// What to open: the movies, then the viewer page (the last line).
fn print_watch(dir: &Path, written: &[PathBuf]) -> hilight::Result<()> {
    let is = |path: &&PathBuf, extension: &str| path.extension().is_some_and(|e| e == extension);
    for movie in written.iter().filter(|p| is(p, "mp4") || is(p, "gif")) {
        outln!("movie: {}", movie.display())?;
    }
    if let Some(page) = written.iter().find(|p| is(p, "html")) {
        outln!(
            "open {} in a browser (or run `hilight view {}`)",
            page.display(),
            dir.display()
        )?;
    }
    Ok(())
}

fn run_check(args: &CheckArgs) -> Result<()> {
    let scene = load(Some(&args.timeline))?;
    // The scene and each variant's are planned and built (their OBJ, BPT
    // and image files read) as a render would, so that what `check`
    // accepts, `render` can start.
    let mut triangles = 0;
    for scene in std::iter::once(&scene).chain(scene.variants.iter().map(|v| &v.scene)) {
        plan(scene)?;
        let geometry = hilight::trace::build(scene).map_err(Error::from)?;
        triangles = triangles.max(geometry.triangle_count());
    }
    outln!("{}", scene.summary().trim_end())?;
    if triangles > 0 {
        outln!("geometry: {triangles} triangles after tessellation")?;
    }
    Ok(())
}

fn run_bench(args: &BenchArgs) -> Result<()> {
    use hilight::bench::growth;
    let scene = load(Some(&args.timeline))?;
    let threads = rayon::current_num_threads();
    let tracing = if args.per_frame {
        hilight::bench::Tracing::PerFrame
    } else {
        hilight::bench::Tracing::Planned
    };
    if !(args.size.is_empty() && args.samples.is_empty() && args.models.is_empty()) {
        let settings = growth::settings(&args.size, &args.samples, &args.models);
        let rows = growth::growth(&scene, &settings, (args.frames, args.runs), tracing)?;
        let frames = rows.first().map_or(0, |r| r.speed.frames);
        outln!(
            "{}: {}, output off, {threads} threads, median of {}\n",
            scene.name,
            hilight::words::count(frames.into(), "frame"),
            hilight::words::count(args.runs as u64, "run")
        )?;
        out!("{}", growth::table(&rows))?;
        return Ok(());
    }
    let frames = growth::frames(scene.frames, args.frames)?;
    let speed = hilight::bench::core_speed_of(&scene, &frames, args.runs, tracing)?;
    outln!("{}", speed.report(&scene.name, threads))?;
    Ok(())
}

fn run_tradeoff(args: &TradeoffArgs) -> Result<()> {
    let scene = load(Some(&args.timeline))?;
    let frames = match (args.frame, args.frames) {
        (_, Some(run)) => Frames::Run(run),
        (Some(frame), None) => Frames::One(frame),
        (None, None) => Frames::Middle,
    };
    let options = hilight::tradeoff::Options {
        frames,
        runs: args.runs as usize,
        progress: true,
    };
    let tradeoff = hilight::tradeoff::measure(&scene, &options)?;
    let dir = (args.out.clone()).unwrap_or_else(|| Path::new("out/tradeoff").join(&scene.name));
    hilight::tradeoff::write(&tradeoff, &dir)?;
    out!("{}", hilight::tradeoff::markdown(&tradeoff))?;
    outln!("wrote {}/tradeoff.{{md,csv,png}}", dir.display())?;
    Ok(())
}

fn run_verify(args: &VerifyArgs) -> Result<()> {
    let (scene, hash) = match &args.timeline {
        Some(path) => {
            let scene = scene::load(path)?;
            let hash = hilight::sequence::timeline_hash(&scene);
            (scene, hash)
        }
        None => hilight::verify::recorded_timeline(&args.dir)?,
    };
    let report = hilight::verify::verify(&args.dir, &scene, &hash);
    out!("{report}")?;
    if report.is_complete() {
        return Ok(());
    }
    let timeline = args
        .timeline
        .as_ref()
        .map_or("TIMELINE".into(), |p| p.display().to_string());
    let advice = report.advice(&timeline);
    Err(Error::Incomplete(format!(
        "{} is incomplete: {advice}",
        args.dir.display()
    )))
}

fn run_merge(dir: &Path) -> Result<()> {
    let report = merge_manifests(dir)?;
    for merged in std::iter::once(&report).chain(&report.variants) {
        outln!(
            "{} manifests → {} ({} frames)",
            merged.inputs,
            merged.path.display(),
            merged.frames
        )?;
    }
    Ok(())
}

fn run_view(args: &ViewArgs) -> Result<()> {
    let viewer = hilight::serve::Viewer::bind(&args.dir, args.port)?;
    outln!("serving {} at {}", args.dir.display(), viewer.url())?;
    outln!("press Ctrl-C to stop")?;
    std::io::Write::flush(&mut std::io::stdout())?;
    viewer.run();
    Ok(())
}

fn run_movie(args: &MovieArgs) -> Result<()> {
    let (scene, _) = hilight::verify::recorded_timeline(&args.dir)?;
    let (written, note) = hilight::sequence::remake_movies(&scene, &args.dir)?;
    if let Some(note) = note {
        eprintln!("note: {note}");
    }
    for file in &written {
        outln!("wrote {}", file.display())?;
    }
    print_watch(&args.dir, &written)?;
    Ok(())
}
