//! `DIR/metrics.csv`: one row per frame, the light's angles, then each
//! model's differences from the reference model (see
//! [`crate::film::differences`]); an empty cell where a frame's values are
//! unknown.

use super::viewer::{PagePart, Series};
use std::fmt::Write;

/// The CSV text of `series` over `frames` frames, with the lights of
/// `parts` (one pair of columns per part, prefixed by its folder name
/// when there are several).
pub fn csv(frames: u32, parts: &[(String, &PagePart)], series: &[Series], flip: bool) -> String {
    let mut header = vec!["frame".to_owned()];
    for (slug, _) in parts {
        let prefix = match slug.as_str() {
            "" => String::new(),
            slug => format!("{slug}:"),
        };
        header.push(format!("{prefix}azimuth_deg"));
        header.push(format!("{prefix}elevation_deg"));
    }
    let measures: &[&str] = match flip {
        true => &["mean_abs", "max_abs", "flip_mean"],
        false => &["mean_abs", "max_abs"],
    };
    for s in series {
        header.extend(measures.iter().map(|m| format!("{}_{m}", s.column)));
    }
    let mut text = header.join(",");
    text.push('\n');
    for f in 0..frames as usize {
        let mut row = vec![(f + 1).to_string()];
        for (_, part) in parts {
            let [azimuth, elevation] = part.lights.get(f).copied().unwrap_or([f32::NAN; 2]);
            row.push(format!("{azimuth:.3}"));
            row.push(format!("{elevation:.3}"));
        }
        for s in series {
            let columns = [&s.mean_abs, &s.max_abs, &s.flip_mean];
            for values in columns.iter().take(measures.len()) {
                let cell = values.get(f).copied().flatten();
                row.push(cell.map(|v| format!("{v:.6e}")).unwrap_or_default());
            }
        }
        let _ = writeln!(text, "{}", row.join(","));
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_hold_the_lights_and_every_measure() {
        let part = PagePart {
            name: String::new(),
            folder: "viewer/".into(),
            prefix: "x.".into(),
            digits: 4,
            models: vec!["phong".into(), "torrance-sparrow".into()],
            lights: vec![[0.0, 10.0], [7.5, 10.0]],
        };
        let series = [Series {
            name: "phong".into(),
            column: "phong".into(),
            mean_abs: vec![Some(0.25), None],
            max_abs: vec![Some(1.5), None],
            flip_mean: vec![Some(0.125), None],
        }];
        let text = csv(2, &[(String::new(), &part)], &series, true);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines,
            [
                "frame,azimuth_deg,elevation_deg,phong_mean_abs,phong_max_abs,phong_flip_mean",
                "1,0.000,10.000,2.500000e-1,1.500000e0,1.250000e-1",
                "2,7.500,10.000,,,",
            ]
        );
        let without_flip = csv(2, &[("edge-lit".into(), &part)], &series, false);
        assert!(without_flip.starts_with(
            "frame,edge-lit:azimuth_deg,edge-lit:elevation_deg,phong_mean_abs,phong_max_abs\n"
        ));
    }
}
