//! The grid of the tank the map is drawn on: square cells over the lattice's region and a margin
//! of one body length around it (the robot starts at the region's edge and ends past it).

use serde::Serialize;

/// The most cells a map may have (a 1000 x 1000 grid): each cell is a row of `map.csv`.
pub const MAX_CELLS: usize = 1_000_000;

/// Square cells, row-major from the lower-left corner.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Grid {
    /// Lower-left corner of cell (0, 0), m.
    pub origin_m: [f64; 2],
    /// Side of a cell, m.
    pub cell_m: f64,
    /// Cells along x.
    pub columns: usize,
    /// Cells along y.
    pub rows: usize,
}

impl Grid {
    /// The grid of cells of side `cell_m` covering `[0, width] x [0, height]` grown by
    /// `margin_m` on every side, its corner on a multiple of `cell_m`; `None` past [`MAX_CELLS`].
    pub fn covering(region_m: [f64; 2], margin_m: f64, cell_m: f64) -> Option<Self> {
        let x0 = (-margin_m / cell_m).floor();
        let y0 = x0;
        let x1 = ((region_m[0] + margin_m) / cell_m).ceil();
        let y1 = ((region_m[1] + margin_m) / cell_m).ceil();
        let (columns, rows) = ((x1 - x0).max(1.0), (y1 - y0).max(1.0));
        let cells = columns * rows;
        if cells.is_nan() || cells > MAX_CELLS as f64 {
            return None;
        }
        Some(Self {
            origin_m: [x0 * cell_m, y0 * cell_m],
            cell_m,
            columns: columns as usize,
            rows: rows as usize,
        })
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.columns * self.rows
    }

    /// Whether the grid has no cell (never, by construction).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The cell holding `point_m`, `None` off the grid.
    pub fn cell_of(&self, point_m: [f64; 2]) -> Option<usize> {
        let cx = ((point_m[0] - self.origin_m[0]) / self.cell_m).floor();
        let cy = ((point_m[1] - self.origin_m[1]) / self.cell_m).floor();
        if cx >= 0.0 && cy >= 0.0 && (cx as usize) < self.columns && (cy as usize) < self.rows {
            Some(cy as usize * self.columns + cx as usize)
        } else {
            None
        }
    }

    /// Column and row of cell `index`.
    pub fn position(&self, index: usize) -> (usize, usize) {
        (index % self.columns, index / self.columns)
    }

    /// Lower-left corner of cell `index`, m.
    pub fn corner_m(&self, index: usize) -> [f64; 2] {
        let (ix, iy) = self.position(index);
        [self.origin_m[0] + ix as f64 * self.cell_m, self.origin_m[1] + iy as f64 * self.cell_m]
    }

    /// Area of one cell, m^2.
    pub fn cell_area_m2(&self) -> f64 {
        self.cell_m * self.cell_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_cover_the_region_and_its_margin() {
        let grid = Grid::covering([2.0, 1.0], 0.3, 0.25).unwrap();
        assert_eq!(grid.origin_m, [-0.5, -0.5]);
        assert_eq!((grid.columns, grid.rows), (12, 8));
        assert_eq!(grid.cell_of([-0.5, -0.5]), Some(0));
        assert_eq!(grid.cell_of([0.01, 0.01]), Some(2 * 12 + 2));
        assert_eq!(grid.cell_of([2.6, 0.0]), None);
        assert_eq!(grid.corner_m(2 * 12 + 2), [0.0, 0.0]);
        assert!(Grid::covering([2.0, 2.0], 0.0, 0.0001).is_none());
    }
}
