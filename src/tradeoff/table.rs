//! The measurement as a Markdown table and as CSV.

use super::metrics::format_psnr;
use super::{Row, Tradeoff};
use crate::plan::Kernel;
use std::fmt::Write;

/// The kernel's short name.
fn kernel_name(kernel: Kernel) -> &'static str {
    match kernel {
        Kernel::General => "general",
        Kernel::GeneralF64 => "general-f64",
        Kernel::OrthographicSphere { .. } => "orthographic-sphere",
    }
}

/// The cells of one row, in the order of [`HEADER`].
fn cells(row: &Row) -> [String; 10] {
    let c = &row.configuration;
    [
        c.name.clone(),
        c.samples.to_string(),
        c.spec.distribution.name().to_string(),
        c.spec.fresnel.to_string(),
        kernel_name(row.kernel).to_string(),
        format!("{:.2}", row.ms),
        format!("{:.3}", row.speedup),
        format_psnr(row.error.psnr_db),
        row.error.max_abs.to_string(),
        format!("{:.4}", row.error.flip),
    ]
}

const HEADER: [&str; 10] = [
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
];

/// A Markdown table, titled with the scene and frame; Pareto rows in bold.
pub fn markdown(tradeoff: &Tradeoff) -> String {
    let mut text = format!(
        "Torrance-Sparrow, {} frame {} ({}×{}), median of {} runs; error against the \
         reference on the tone-mapped 8-bit image; **bold**: on the Pareto front of time \
         against ꟻLIP.\n\n| {} |\n|{}\n",
        tradeoff.scene,
        tradeoff.frame,
        tradeoff.size.0,
        tradeoff.size.1,
        tradeoff.runs,
        HEADER.join(" | "),
        " --- |".repeat(HEADER.len()),
    );
    for row in &tradeoff.rows {
        let mut cells = cells(row);
        if row.pareto {
            cells[0] = format!("**{}**", cells[0]);
        }
        // Writing into a String cannot fail.
        let _ = writeln!(text, "| {} |", cells.join(" | "));
    }
    text
}

/// CSV with a header line; `pareto` is true or false.
pub fn csv(tradeoff: &Tradeoff) -> String {
    let mut text = "option,spp,distribution,fresnel,kernel,ms_per_frame,speedup,psnr_db,\
                    max_abs_255,flip_mean,pareto\n"
        .to_string();
    for row in &tradeoff.rows {
        // No cell holds a comma: the names are ours.
        let _ = writeln!(text, "{},{}", cells(row).join(","), row.pareto);
    }
    text
}
