//! The geometry of a comparison grid: a title bar, then rows of cells, each
//! a label strip over an image, and an optional footer for the scale bar.
//! Pure arithmetic; [`ComparePlan::compose`](super::ComparePlan::compose) draws into it.
//!
//! ```text
//! ┌──────────────── title ────────────────┐
//! │ label      │ label      │ label       │
//! │ image      │ image      │ image       │   × rows
//! ├────────────┴────────────┴─────────────┤
//! │ footer (scale bar)                    │
//! └───────────────────────────────────────┘
//! ```

/// Height of the title bar, pixels.
pub const TITLE_HEIGHT: u32 = 34;
/// Height of a cell's label strip (two lines), pixels.
pub const LABEL_HEIGHT: u32 = 40;
/// Gap between cells and around the grid, pixels.
pub const GAP: u32 = 4;
/// Height of the footer holding the difference's scale bar, pixels.
pub const FOOTER_HEIGHT: u32 = 46;

/// A rectangle in pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rect {
    /// Left edge.
    pub x: u32,
    /// Top edge.
    pub y: u32,
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
}

impl Rect {
    /// Whether (x, y) lies inside.
    pub fn contains(&self, x: u32, y: u32) -> bool {
        x >= self.x && x < self.x + self.width && y >= self.y && y < self.y + self.height
    }
}

/// A grid of `rows` × `columns` cells of `cell_width` × `cell_height` pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GridLayout {
    /// Rows of cells.
    pub rows: u32,
    /// Columns of cells.
    pub columns: u32,
    /// Width of a cell's image.
    pub cell_width: u32,
    /// Height of a cell's image.
    pub cell_height: u32,
    /// Whether there is a footer.
    pub footer: bool,
}

impl GridLayout {
    /// The whole image's width and height.
    pub fn size(&self) -> (u32, u32) {
        let width = GAP + self.columns * (self.cell_width + GAP);
        let footer = if self.footer { FOOTER_HEIGHT } else { 0 };
        let height = TITLE_HEIGHT + self.rows * (LABEL_HEIGHT + self.cell_height + GAP) + footer;
        (width, height)
    }

    /// The title bar, across the top.
    pub fn title(&self) -> Rect {
        Rect {
            x: 0,
            y: 0,
            width: self.size().0,
            height: TITLE_HEIGHT,
        }
    }

    fn column_x(&self, column: u32) -> u32 {
        GAP + column * (self.cell_width + GAP)
    }

    fn row_y(&self, row: u32) -> u32 {
        TITLE_HEIGHT + row * (LABEL_HEIGHT + self.cell_height + GAP)
    }

    /// The label strip of the cell at (row, column), above its image.
    pub fn label(&self, row: u32, column: u32) -> Rect {
        Rect {
            x: self.column_x(column),
            y: self.row_y(row),
            width: self.cell_width,
            height: LABEL_HEIGHT,
        }
    }

    /// The image of the cell at (row, column).
    pub fn cell(&self, row: u32, column: u32) -> Rect {
        Rect {
            x: self.column_x(column),
            y: self.row_y(row) + LABEL_HEIGHT,
            width: self.cell_width,
            height: self.cell_height,
        }
    }

    /// The footer, across the bottom, if any.
    pub fn footer(&self) -> Option<Rect> {
        let (width, height) = self.size();
        self.footer.then_some(Rect {
            x: 0,
            y: height - FOOTER_HEIGHT,
            width,
            height: FOOTER_HEIGHT,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_by_three_cells_of_256() {
        let grid = GridLayout {
            rows: 2,
            columns: 3,
            cell_width: 256,
            cell_height: 256,
            footer: true,
        };
        // 4 + 3·260 = 784 wide; 34 + 2·(40 + 256 + 4) + 46 = 680 high.
        assert_eq!(grid.size(), (784, 680));
        assert_eq!(
            grid.label(0, 0),
            Rect {
                x: 4,
                y: 34,
                width: 256,
                height: 40
            }
        );
        assert_eq!(
            grid.cell(0, 0),
            Rect {
                x: 4,
                y: 74,
                width: 256,
                height: 256
            }
        );
        assert_eq!(
            grid.cell(1, 2),
            Rect {
                x: 524,
                y: 374,
                width: 256,
                height: 256
            }
        );
        assert_eq!(
            grid.footer(),
            Some(Rect {
                x: 0,
                y: 634,
                width: 784,
                height: 46
            })
        );
        // The last cell ends inside the image, before the footer.
        let last = grid.cell(1, 2);
        assert!(last.x + last.width <= 784 && last.y + last.height <= 634);
    }

    #[test]
    fn cells_do_not_overlap() {
        let grid = GridLayout {
            rows: 3,
            columns: 2,
            cell_width: 65,
            cell_height: 33,
            footer: false,
        };
        assert_eq!(grid.footer(), None);
        let rects: Vec<Rect> = (0..3)
            .flat_map(|r| (0..2).flat_map(move |c| [grid.cell(r, c), grid.label(r, c)]))
            .collect();
        for (i, a) in rects.iter().enumerate() {
            for b in &rects[i + 1..] {
                let apart = a.x + a.width <= b.x
                    || b.x + b.width <= a.x
                    || a.y + a.height <= b.y
                    || b.y + b.height <= a.y;
                assert!(apart, "{a:?} overlaps {b:?}");
            }
        }
        assert!(!grid.cell(0, 0).contains(0, 0));
        assert!(grid.cell(0, 0).contains(4, 74));
    }
}
