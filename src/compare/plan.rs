//! What a comparison frame shows: its cells (a model of a variant, or the
//! difference of two), their labels and the tone map they share, decided
//! once per sequence from the timeline.

use super::grid::GridLayout;
use crate::film::ToneMap;
use crate::scene::{Compare, CompareRows, Difference, Scene};

/// What one cell of the grid shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CellSource {
    /// A model of a variant, tone-mapped.
    Model {
        /// Index of the variant (0 for a timeline without variants).
        variant: usize,
        /// Index of the model.
        model: usize,
    },
    /// The false-colour difference of the two compared models of a variant.
    Difference {
        /// Index of the variant.
        variant: usize,
    },
}

/// A cell and its two label lines.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Cell {
    /// What it shows.
    pub source: CellSource,
    /// The label's first line: the model (or the difference).
    pub title: String,
    /// The label's second line: the variant (empty without variants).
    pub subtitle: String,
}

/// How the comparison frames of a scene are made.
#[derive(Clone, Debug, PartialEq)]
pub struct ComparePlan {
    /// The cells, row by row.
    pub cells: Vec<Vec<Cell>>,
    /// The difference shown, if any.
    pub difference: Option<Difference>,
    /// The tone map of every model cell.
    pub tone: ToneMap,
    /// The variants' names (one empty name without variants).
    pub variants: Vec<String>,
    /// The model labels.
    pub models: Vec<String>,
}

impl ComparePlan {
    /// The grid of `scene`, or None when it asks for none. A plain timeline
    /// of several models gets the grid of its models side by side, so that
    /// its movie compares them, unless it writes no movie.
    pub fn new(scene: &Scene) -> Option<ComparePlan> {
        let side_by_side =
            scene.variants.is_empty() && scene.models.len() > 1 && scene.output.movie;
        let compare = scene.compare.or(side_by_side.then(Compare::default))?;
        let variants: Vec<String> = if scene.variants.is_empty() {
            vec![String::new()]
        } else {
            scene.variants.iter().map(|v| v.name.clone()).collect()
        };
        let models: Vec<String> = scene.models.iter().map(|m| m.label()).collect();
        let difference = compare.difference;
        let cell = |source: CellSource| {
            let (title, variant) = match source {
                CellSource::Model { variant, model } => (models[model].clone(), variant),
                CellSource::Difference { variant } => {
                    // Difference is only built from validated indices into models.
                    let d = difference.unwrap_or(Difference {
                        a: 0,
                        b: 0,
                        scale: 1.0,
                    });
                    (format!("|{} − {}|", models[d.a], models[d.b]), variant)
                }
            };
            Cell {
                source,
                title,
                subtitle: variants[variant].clone(),
            }
        };
        let model = |variant, model| cell(CellSource::Model { variant, model });
        let cells = match compare.rows {
            CompareRows::Variants => (0..variants.len())
                .map(|v| {
                    let mut row: Vec<Cell> = (0..models.len()).map(|m| model(v, m)).collect();
                    if difference.is_some() {
                        row.push(cell(CellSource::Difference { variant: v }));
                    }
                    row
                })
                .collect(),
            CompareRows::Models => {
                let mut rows: Vec<Vec<Cell>> = (0..models.len())
                    .map(|m| (0..variants.len()).map(|v| model(v, m)).collect())
                    .collect();
                if difference.is_some() {
                    rows.push(
                        (0..variants.len())
                            .map(|variant| cell(CellSource::Difference { variant }))
                            .collect(),
                    );
                }
                rows
            }
        };
        Some(ComparePlan {
            cells,
            difference,
            tone: ToneMap::of(&scene.output),
            variants,
            models,
        })
    }

    /// The layout for cells of `width` × `height`.
    pub fn layout(&self, width: u32, height: u32) -> GridLayout {
        GridLayout {
            rows: self.cells.len() as u32,
            columns: self.cells.first().map_or(0, Vec::len) as u32,
            cell_width: width,
            cell_height: height,
            footer: self.difference.is_some(),
        }
    }
}
