//! Criterion benches of writing one frame: the EXR compressions the `exr`
//! crate can encode (and its own ZIP encoder, which hilight replaced), the
//! ZIP blocks' deflaters (zlib-rs, libdeflate's levels), the PNG encoders'
//! settings (the `image` crate's, and a PNG on libdeflate) and the tone
//! map, on frame 7 of
//! `sequences/bench-orbit.json` (512², 4 models), rendered once outside the
//! timed loops. Run with `cargo bench --bench output`; the figures are
//! quoted in docs/speed.md. Each file's size is printed once, before its
//! timing.
//!
//! Timed as the CPU time of a one-thread rayon pool (`hilight render`
//! writes two frames at once on two cores, so a frame's CPU time is what
//! counts), which unlike wall time does not grow when the shared machine's
//! other work preempts the bench.

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main};
use exr::prelude::*;
use hilight::film::{Framebuffers, ToneMap};
use hilight::output::{exr as exr_out, png};
use hilight::plan::SequencePlan;
use hilight::scene::{ExrPrecision, Scene};
use hilight::trace::Renderer;
use hilight::trace::build;
use image::ImageEncoder;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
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

/// The CPU time the process has used, on every thread (the `exr` crate's
/// image API compresses on a pool of its own).
fn process_cpu() -> Duration {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime only writes the one timespec it is given.
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut t) };
    Duration::new(t.tv_sec as u64, t.tv_nsec as u32)
}

/// Criterion's `iter_custom` body: `iters` calls of `f` on a one-thread
/// pool, timed by the process's CPU clock (nothing else runs meanwhile).
fn on_one_thread(pool: &rayon::ThreadPool, iters: u64, mut f: impl FnMut() + Send) -> Duration {
    pool.install(|| {
        let start = process_cpu();
        for _ in 0..iters {
            f();
        }
        process_cpu() - start
    })
}

fn one_thread() -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a one-thread pool")
}

/// The bench orbit's scene and its frame 7 (light at 45° azimuth).
fn frame() -> (Scene, Vec<String>, Framebuffers) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("sequences/bench-orbit.json");
    let scene = hilight::scene::load(&path).expect("the bench orbit loads");
    let plan = SequencePlan::new(&scene).expect("the bench orbit plans");
    let renderer = Renderer::new(&scene, &build(&scene).unwrap(), plan);
    let film = Framebuffers::rendered(&renderer, &renderer.plan().frame(&scene, 7));
    let labels = renderer.plan().labels.clone();
    (scene, labels, film)
}

/// The frame written as hilight did before its own ZIP encoder: planes per
/// channel through the `exr` crate's image API (ZIP16 at miniz_oxide's level
/// 4, blocks compressed by a thread pool the crate builds per file).
fn write_with_image_api(path: &Path, film: &Framebuffers, labels: &[String]) {
    let channel = |name: String, values: Vec<f32>| {
        let mut halves = vec![f16::ZERO; values.len()];
        half::slice::HalfFloatSliceExt::convert_from_f32_slice(&mut halves[..], &values);
        AnyChannel::new(name.as_str(), FlatSamples::F16(halves))
    };
    let mut channels = Vec::new();
    for (model, label) in labels.iter().enumerate() {
        for (component, suffix) in ["R", "G", "B"].into_iter().enumerate() {
            let plane = film.color.iter().skip(model).step_by(film.models);
            channels.push(channel(
                format!("{label}.{suffix}"),
                plane.map(|c| c[component]).collect(),
            ));
        }
        channels.push(channel(format!("{label}.A"), film.alpha.clone()));
    }
    let size = (film.width as usize, film.height as usize);
    let channels = AnyChannels::sort(SmallVec::from_vec(channels));
    let layer = Layer::new(
        size,
        LayerAttributes::default(),
        Encoding::SMALL_LOSSLESS,
        channels,
    );
    Image::from_layer(layer)
        .write()
        .to_file(path)
        .expect("the frame writes");
}

/// Every compression the `exr` crate writes, half floats: NONE, RLE, ZIPS
/// (ZIP per line), ZIP (16 lines; hilight's encoder), PIZ and PXR24 are
/// lossless for half; B44 and B44A are lossy (4×4 blocks at a fixed rate).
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
    let mut group = short(c, "exr half 512² 4 models, CPU");
    let size = |path: &Path| std::fs::metadata(path).map_or(0, |m| m.len());
    for (name, compression) in compressions {
        let path = dir.path().join(format!("{name}.exr"));
        let write = || {
            exr_out::write(&path, &film, &labels, ExrPrecision::Half, compression, &[])
                .expect("the frame writes");
        };
        write();
        eprintln!("exr {name}: {} bytes", size(&path));
        group.bench_function(name, |b| b.iter_custom(|n| on_one_thread(&pool, n, write)));
    }
    let path = dir.path().join("image-api.exr");
    write_with_image_api(&path, &film, &labels);
    eprintln!("exr ZIP, the exr crate's image API: {} bytes", size(&path));
    group.bench_function("ZIP, the exr crate's image API", |b| {
        b.iter_custom(|n| on_one_thread(&pool, n, || write_with_image_api(&path, &film, &labels)))
    });
    group.finish();
}

/// The ZIP blocks' deflate alone (after the predictor), all 32 blocks of
/// the frame: zlib-rs (through flate2) at level 2, the encoder before
/// libdeflate, against libdeflate's levels. Each stream's total size is
/// printed before its timing.
fn deflate(c: &mut Criterion) {
    let (_, labels, film) = frame();
    let blocks = exr_out::zip_inputs(&film, &labels, ExrPrecision::Half);
    let pool = one_thread();
    let mut group = short(c, "exr ZIP blocks' deflate 512² 4 models, CPU");
    let zlib_rs = |level: u32| {
        let mut total = 0;
        let mut deflate = flate2::Compress::new(flate2::Compression::new(level), true);
        for block in &blocks {
            deflate.reset();
            let mut out = Vec::with_capacity(block.len());
            let _ = deflate.compress_vec(block, &mut out, flate2::FlushCompress::Finish);
            total += out.len();
        }
        total
    };
    let libdeflate = |level: i32| {
        let level = libdeflater::CompressionLvl::new(level).expect("a libdeflate level");
        let mut deflate = libdeflater::Compressor::new(level);
        let mut total = 0;
        for block in &blocks {
            let mut out = vec![0; deflate.zlib_compress_bound(block.len())];
            total += deflate
                .zlib_compress(block, &mut out)
                .expect("room for the stream");
        }
        total
    };
    eprintln!("deflate zlib-rs level 2: {} bytes", zlib_rs(2));
    group.bench_function("zlib-rs level 2", |b| {
        b.iter_custom(|n| {
            on_one_thread(&pool, n, || {
                black_box(zlib_rs(2));
            })
        })
    });
    for level in [1, 2, 3, 4, 6] {
        eprintln!(
            "deflate libdeflate level {level}: {} bytes",
            libdeflate(level)
        );
        group.bench_function(format!("libdeflate level {level}"), |b| {
            b.iter_custom(|n| {
                on_one_thread(&pool, n, || {
                    black_box(libdeflate(level));
                })
            })
        });
    }
    group.finish();
}

/// The tone map and the PNG encoder's settings on one model's frame.
fn png(c: &mut Criterion) {
    let (scene, _, film) = frame();
    let pool = one_thread();
    let tone = ToneMap::of(&scene.output);
    let model = 3; // torrance-sparrow: the highlight
    let encoder = tone.encoder();
    let rgb = png::model_rgb8(&film, model, &encoder);
    let mut group = short(c, "png 512² one model, CPU");
    group.bench_function("ToneMap::encoder (once a frame)", |b| {
        b.iter_custom(|n| on_one_thread(&pool, n, || drop(black_box(tone.encoder()))))
    });
    group.bench_function("tone map (model_rgb8)", |b| {
        b.iter_custom(|n| {
            on_one_thread(&pool, n, || {
                drop(png::model_rgb8(black_box(&film), model, &encoder))
            })
        })
    });
    group.bench_function("tone map per pixel (ToneMap::apply)", |b| {
        let per_pixel = || {
            let colors = film.color.iter().skip(model).step_by(film.models);
            black_box(colors.map(|c| tone.apply(*c)).collect::<Vec<_>>());
        };
        b.iter_custom(|n| on_one_thread(&pool, n, per_pixel))
    });
    let settings = [
        ("Fast Adaptive", CompressionType::Fast, FilterType::Adaptive),
        ("Fast Up", CompressionType::Fast, FilterType::Up),
        ("Level(1) Up", CompressionType::Level(1), FilterType::Up),
        (
            "Level(1) Adaptive",
            CompressionType::Level(1),
            FilterType::Adaptive,
        ),
        ("Level(2) Up", CompressionType::Level(2), FilterType::Up),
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
                .write_image(
                    &rgb,
                    film.width,
                    film.height,
                    image::ExtendedColorType::Rgb8,
                )
                .expect("the frame encodes");
            bytes
        };
        eprintln!("png {name}: {} bytes", encode().len());
        group.bench_function(name, |b| {
            b.iter_custom(|n| on_one_thread(&pool, n, || drop(encode())))
        });
    }
    for number in [1, 2, 4, 6] {
        let level = libdeflater::CompressionLvl::new(number).expect("a libdeflate level");
        let encode = || libdeflate_png(film.width, film.height, &rgb, level);
        let decoded = image::load_from_memory(&encode()).expect("a valid PNG");
        assert_eq!(decoded.to_rgb8().into_raw(), rgb, "the PNG holds the frame");
        let name = format!("Up, libdeflate level {number}");
        eprintln!("png {name}: {} bytes", encode().len());
        group.bench_function(name, |b| {
            b.iter_custom(|n| on_one_thread(&pool, n, || drop(encode())))
        });
    }
    group.finish();
}

/// A PNG of an RGB8 image with every row filtered `Up` and the rows
/// deflated by libdeflate at `level` into one IDAT chunk: the candidate
/// encoder the `image` crate's settings are measured against (it lost on
/// time: docs/speed.md, "PNG settings").
fn libdeflate_png(
    width: u32,
    height: u32,
    rgb: &[u8],
    level: libdeflater::CompressionLvl,
) -> Vec<u8> {
    let row = 3 * width as usize;
    let mut filtered = Vec::with_capacity((row + 1) * height as usize);
    let mut above: &[u8] = &vec![0; row];
    for pixels in rgb.chunks_exact(row) {
        filtered.push(2); // the filter type Up
        filtered.extend(pixels.iter().zip(above).map(|(x, b)| x.wrapping_sub(*b)));
        above = pixels;
    }
    let mut compressor = libdeflater::Compressor::new(level);
    let mut zlib = vec![0; compressor.zlib_compress_bound(filtered.len())];
    let length = (compressor.zlib_compress(&filtered, &mut zlib)).expect("room for the stream");
    zlib.truncate(length);
    let mut header = [0; 13];
    header[..4].copy_from_slice(&width.to_be_bytes());
    header[4..8].copy_from_slice(&height.to_be_bytes());
    // Bit depth 8, colour type 2 (RGB), deflate, adaptive filtering, no interlace.
    header[8..].copy_from_slice(&[8, 2, 0, 0, 0]);
    let mut png = vec![0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1A, b'\n'];
    for (kind, data) in [
        (b"IHDR", &header[..]),
        (b"IDAT", &zlib[..]),
        (b"IEND", &[][..]),
    ] {
        png.extend((data.len() as u32).to_be_bytes());
        let start = png.len();
        png.extend(kind);
        png.extend(data);
        let crc = libdeflater::crc32(&png[start..]);
        png.extend(crc.to_be_bytes());
    }
    png
}

criterion_group! {
    name = benches;
    // No plots: the plotters backend needs system fonts this machine lacks.
    config = Criterion::default().without_plots();
    targets = exr, deflate, png
}
criterion_main!(benches);
