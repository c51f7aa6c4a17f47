//! The measurement as Markdown tables (one a model) and as CSV.

use super::metrics::format_psnr;
use super::{Row, Tradeoff};
use crate::brdf::ModelKind;
use crate::plan::Kernel;
use crate::scene::Sampling;
use crate::words::count;
use std::fmt::Write;

/// The kernel's short name.
fn kernel_name(kernel: Kernel) -> &'static str {
    match kernel {
        Kernel::General => "general",
        Kernel::GeneralF64 => "general-f64",
        Kernel::OrthographicSphere { .. } => "orthographic-sphere",
    }
}

/// The cells of one row, in the order of [`HEADER`], then the flicker's
/// mean and maximum (empty for one frame).
fn cells(row: &Row) -> Vec<String> {
    let c = &row.configuration;
    let (distribution, fresnel) = if c.spec.kind == ModelKind::TorranceSparrow {
        (
            c.spec.distribution.name().to_string(),
            c.spec.fresnel.to_string(),
        )
    } else {
        ("–".to_string(), "–".to_string())
    };
    let (flicker_mean, flicker_max) = match row.flicker {
        Some(flicker) => (format!("{:.3}", flicker.mean), flicker.max.to_string()),
        None => (String::new(), String::new()),
    };
    vec![
        c.name.clone(),
        match c.sampling {
            Sampling::Stratified(samples) => samples.to_string(),
            Sampling::Adaptive => "adaptive".to_string(),
        },
        distribution,
        fresnel,
        kernel_name(row.kernel).to_string(),
        format!("{:.2}", row.ms),
        format!("{:.3}", row.speedup),
        format_psnr(row.error.psnr_db),
        row.error.max_abs.to_string(),
        format!("{:.4}", row.error.flip),
        format!("{:.3}", row.relative.rim),
        format!("{:.3}", row.relative.interior),
        flicker_mean,
        flicker_max,
    ]
}

const HEADER: [&str; 14] = [
    "option",
    "spp",
    "D",
    "F",
    "kernel",
    "ms/frame",
    "speed-up",
    "PSNR dB",
    "max \\|Δ\\| (of 255)",
    "ꟻLIP mean",
    "worst rel. error, rim",
    "worst rel. error, interior",
    "flicker mean (of 255)",
    "flicker max (of 255)",
];

/// Markdown: a title with the scene and frames, then a table for each
/// model; Pareto rows in bold. The flicker columns only over a run of
/// frames.
pub fn markdown(tradeoff: &Tradeoff) -> String {
    let run = tradeoff.frames.len() > 1;
    let columns = if run { HEADER.len() } else { HEADER.len() - 2 };
    let over_frames = if run {
        " over the frames: the worst frame's PSNR, max |Δ| and relative error, the mean ꟻLIP;"
    } else {
        ";"
    };
    let mut text = format!(
        "{} {} ({}×{}), median of {}; error against each model's reference (256 \
         samples, f64) on the tone-mapped 8-bit image, and as a fraction of max(1, value) on \
         the linear one{over_frames} **bold**: on the model's Pareto front of time against \
         {}.\n",
        tradeoff.scene,
        tradeoff.frames_label(),
        tradeoff.size.0,
        tradeoff.size.1,
        count(tradeoff.runs as u64, "run"),
        tradeoff.judged().name(),
    );
    for &kind in &tradeoff.models {
        // Writing into a String cannot fail.
        let _ = write!(
            text,
            "\n**{}**\n\n| {} |\n|{}\n",
            kind.name(),
            HEADER[..columns].join(" | "),
            " --- |".repeat(columns),
        );
        for row in tradeoff.rows_of(kind) {
            let mut cells = cells(row);
            cells.truncate(columns);
            if row.pareto {
                cells[0] = format!("**{}**", cells[0]);
            }
            let _ = writeln!(text, "| {} |", cells.join(" | "));
        }
    }
    text
}

/// CSV with a header line, a row per model and configuration; `pareto` is
/// true or false, the flicker cells empty for one frame.
pub fn csv(tradeoff: &Tradeoff) -> String {
    let mut text = "model,option,spp,distribution,fresnel,kernel,ms_per_frame,speedup,psnr_db,\
                    max_abs_255,flip_mean,relative_rim,relative_interior,flicker_mean,\
                    flicker_max,pareto\n"
        .to_string();
    for row in &tradeoff.rows {
        // No cell holds a comma: the names are ours.
        let _ = writeln!(
            text,
            "{},{},{}",
            row.configuration.spec.kind.name(),
            cells(row).join(","),
            row.pareto
        );
    }
    text
}
