//! Write a BPT patch set's uniform grid as a Wavefront OBJ, with each
//! vertex's normal the patch's own S_u × S_v, so that another renderer can
//! draw the same surface (`scripts/peers.sh` gives it to Mitsuba).
//!
//! ```sh
//! cargo run --release --example tessellate -- assets/teapot.bpt 50 teapot.obj
//! ```
//!
//! The patches are written untransformed: the peer applies the timeline's
//! transform itself.

use hilight::trace::bezier::{Grid, parse_bpt};
use std::io::{BufWriter, Write};
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [bpt, cells, obj] = args.as_slice() else {
        eprintln!("usage: tessellate PATCHES.bpt CELLS_PER_SIDE OUT.obj");
        return ExitCode::from(2);
    };
    match write(bpt, cells, obj) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}

fn write(bpt: &str, cells: &str, obj: &str) -> Result<(), String> {
    let cells: usize = (cells.parse().ok())
        .filter(|&n| (1..=1000).contains(&n))
        .ok_or_else(|| {
            format!("CELLS_PER_SIDE must be a whole number in 1..=1000, not `{cells}`")
        })?;
    let text = std::fs::read_to_string(bpt).map_err(|e| format!("{bpt}: {e}"))?;
    let patches = parse_bpt(&text).map_err(|e| format!("{bpt}: {e}"))?;
    let grid = Grid::new(&patches, cells);
    let file = std::fs::File::create(obj).map_err(|e| format!("{obj}: {e}"))?;
    let mut out = BufWriter::new(file);
    (grid
        .write_obj(&patches, &mut out)
        .and_then(|()| out.flush()))
    .map_err(|e| format!("{obj}: {e}"))
}
