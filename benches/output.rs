//! Criterion benches of writing one frame: the EXR compressions the `exr`
//! crate can encode, the PNG encoder's settings and the tone map, on frame 7
//! of `sequences/bench-orbit.json` (512², 4 models), rendered once outside
//! the timed loops. Run with `cargo bench --bench output`; the figures are
//! quoted in docs/speed.md. Each file's size is printed once, before its
//! timing.
//!
//! One thread unless the name says otherwise: `hilight render` writes two
//! frames at once on two cores, so a frame's CPU time is what counts.

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main};
use exr::prelude::Compression;
use hilight::film::Framebuffers;
use hilight::output::{exr as exr_out, png};
use hilight::plan::SequencePlan;
use hilight::scene::{ExrPrecision, Scene};
use hilight::trace::render::Renderer;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ExtendedColorType, ImageEncoder};
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

fn short<'c>(c: &'c mut Criterion, name: &str) -> BenchmarkGroup<'c, WallTime> {
    let mut group = c.benchmark_group(name);
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2));
    group
}

/// The bench orbit's scene and its frame 7 (light at 45° azimuth).
fn frame() -> (Scene, Vec<String>, Framebuffers) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("sequences/bench-orbit.json");
    let scene = hilight::scene::load(&path).expect("the bench orbit loads");
    let plan = SequencePlan::new(&scene).expect("the bench orbit plans");
    let renderer = Renderer::new(&scene, plan);
    let film = renderer.render(&renderer.plan().frame(&scene, 7));
    let labels = renderer.plan().labels.clone();
    (scene, labels, film)
}

fn one_thread() -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a one-thread pool")
}

/// Every compression the `exr` crate writes, half floats; PXR24 is lossless
/// for half, B44/B44A are lossy (4×4 blocks at a fixed rate).
fn exr(c: &mut Criterion) {
    let (_, labels, film) = frame();
    let dir = tempfile::tempdir().expect("a temporary directory");
    let pool = one_thread();
    let compressions = [
        ("NONE", Compression::Uncompressed),
        ("RLE", Compression::RLE),
        ("ZIPS", Compression::ZIP1),
        ("ZIP", Compression::ZIP16),
        ("PIZ", Compression::PIZ),
        ("PXR24", Compression::PXR24),
        ("B44", Compression::B44),
        ("B44A", Compression::B44A),
    ];
    let mut group = short(c, "exr half 512² 4 models");
    for (name, compression) in compressions {
        let path = dir.path().join(format!("{name}.exr"));
        let write = || {
            exr_out::write(&path, &film, &labels, ExrPrecision::Half, compression, &[])
                .expect("the frame writes")
        };
        write();
        let bytes = std::fs::metadata(&path).map_or(0, |m| m.len());
        eprintln!("exr {name}: {bytes} bytes");
        group.bench_function(format!("{name} 1 thread"), |b| {
            b.iter(|| pool.install(write))
        });
        if compression == exr_out::DEFAULT_COMPRESSION {
            group.bench_function(format!("{name} 2 threads"), |b| b.iter(write));
        }
    }
    group.finish();
}

/// The PNG encoder's settings on one model's tone-mapped frame, and the tone
/// map itself.
fn png(c: &mut Criterion) {
    let (scene, _, film) = frame();
    let tone = scene.output.tone_map();
    let model = 3; // torrance-sparrow: the highlight
    let encoder = tone.encoder();
    let rgb = png::model_rgb8(&film, model, &encoder);
    let mut group = short(c, "png 512² one model");
    group.bench_function("tone map (model_rgb8)", |b| {
        b.iter(|| png::model_rgb8(black_box(&film), model, &tone.encoder()))
    });
    let settings = [
        ("Fast Adaptive", CompressionType::Fast, FilterType::Adaptive),
        ("Fast Sub", CompressionType::Fast, FilterType::Sub),
        ("Fast Up", CompressionType::Fast, FilterType::Up),
        ("Fast Paeth", CompressionType::Fast, FilterType::Paeth),
        ("Fast NoFilter", CompressionType::Fast, FilterType::NoFilter),
        (
            "Default Adaptive",
            CompressionType::Default,
            FilterType::Adaptive,
        ),
        (
            "Uncompressed",
            CompressionType::Uncompressed,
            FilterType::NoFilter,
        ),
    ];
    for (name, compression, filter) in settings {
        let encode = || {
            let mut bytes = Vec::with_capacity(1 << 20);
            PngEncoder::new_with_quality(&mut bytes, compression, filter)
                .write_image(&rgb, film.width, film.height, ExtendedColorType::Rgb8)
                .expect("the frame encodes");
            bytes
        };
        eprintln!("png {name}: {} bytes", encode().len());
        group.bench_function(name, |b| b.iter(encode));
    }
    group.finish();
}

criterion_group! {
    name = benches;
    // No plots: the plotters backend needs system fonts this machine lacks.
    config = Criterion::default().without_plots();
    targets = exr, png
}
criterion_main!(benches);
