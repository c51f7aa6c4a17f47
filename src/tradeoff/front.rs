//! The error a trade is judged on, and the Pareto front of time against it.
//!
//! One frame is judged by what a still shows, its mean ꟻLIP error against
//! the reference. A run of frames is judged by what a movie shows, its
//! mean flicker: a configuration whose error stays put from frame to frame
//! looks steady however large its ꟻLIP, and one whose error moves shimmers
//! even when each frame alone scores well.

use super::Row;

/// The error on the front's axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Judged {
    /// The mean ꟻLIP error of the frame (of the frames, over a run).
    Flip,
    /// The mean flicker over the run, in levels of 255.
    Flicker,
}

impl Judged {
    /// Flicker over a run of frames, ꟻLIP for one.
    pub fn on(frames: usize) -> Judged {
        if frames > 1 {
            Judged::Flicker
        } else {
            Judged::Flip
        }
    }

    /// The row's error on this axis. A row measured without flicker (one
    /// frame) has ꟻLIP's.
    pub fn error(self, row: &Row) -> f64 {
        match (self, row.flicker) {
            (Judged::Flicker, Some(flicker)) => flicker.mean,
            _ => row.error.flip,
        }
    }

    /// What the axis measures, as the tables and plots name it.
    pub fn name(self) -> &'static str {
        match self {
            Judged::Flip => "mean ꟻLIP error",
            Judged::Flicker => "mean flicker (levels of 255)",
        }
    }
}

/// Set `pareto` on the rows no other row dominates in (time, error).
pub fn mark_pareto(rows: &mut [Row], judged: Judged) {
    let points: Vec<(f64, f64)> = rows.iter().map(|r| (r.ms, judged.error(r))).collect();
    for (row, &(ms, error)) in rows.iter_mut().zip(&points) {
        row.pareto = !points
            .iter()
            .any(|&(m, e)| m <= ms && e <= error && (m < ms || e < error));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::ModelKind;
    use crate::plan::Kernel;
    use crate::tradeoff::configuration::reference;
    use crate::tradeoff::metrics::ImageError;
    use crate::tradeoff::{Flicker, RelativeError};

    fn row(ms: f64, flip: f64, flicker: Option<f64>) -> Row {
        Row {
            configuration: reference(ModelKind::Phong),
            kernel: Kernel::General,
            ms,
            speedup: 1.0,
            error: ImageError {
                psnr_db: 0.0,
                max_abs: 0,
                flip,
            },
            relative: RelativeError::default(),
            flicker: flicker.map(|mean| Flicker { mean, max: 0 }),
            pareto: false,
        }
    }

    fn front(rows: &mut [Row], judged: Judged) -> Vec<bool> {
        mark_pareto(rows, judged);
        rows.iter().map(|r| r.pareto).collect()
    }

    #[test]
    fn pareto_front_keeps_only_undominated_points() {
        let mut rows = vec![
            row(10.0, 0.0, None),
            row(1.0, 0.2, None),
            row(2.0, 0.1, None),
            row(3.0, 0.15, None),
        ];
        rows.push(row(1.0, 0.2, None)); // a tie dominates neither copy
        assert_eq!(
            front(&mut rows, Judged::Flip),
            [true, true, true, false, true]
        );
    }

    #[test]
    fn a_run_of_frames_is_judged_by_its_flicker() {
        // The second row is the better still and the worse movie.
        let mut rows = vec![row(1.0, 0.3, Some(0.01)), row(2.0, 0.1, Some(0.05))];
        assert_eq!(Judged::on(24), Judged::Flicker);
        assert_eq!(front(&mut rows, Judged::on(24)), [true, false]);
        assert_eq!(Judged::on(1), Judged::Flip);
        assert_eq!(front(&mut rows, Judged::on(1)), [true, true]);
    }
}
