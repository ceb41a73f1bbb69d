//! The posts: a regular triangular lattice, a seeded perturbation of it, or a given list.

use rand::RngExt;

use crate::error::SimError;
use crate::scenario::{Lattice, Layout};
use crate::seed::{Stream, rng};

/// Draws per post before a perturbation gives up.
const PERTURBATION_ATTEMPTS: usize = 1000;

/// Points of a triangular grid with `spacing_m` between neighbours, rows `spacing sqrt(3)/2`
/// apart, centred in the `region_m` rectangle whose corner is the origin; odd rows are shifted
/// by half a spacing. Sorted by row, then by x.
pub fn triangular_grid(spacing_m: f64, region_m: [f64; 2]) -> Vec<[f64; 2]> {
    let row_pitch = spacing_m * 3f64.sqrt() / 2.0;
    let (columns, rows) = grid_size(spacing_m, region_m);
    let (columns, rows) = (columns as usize, rows as usize);
    let x0 = (region_m[0] - (columns - 1) as f64 * spacing_m) / 2.0;
    let y0 = (region_m[1] - (rows - 1) as f64 * row_pitch) / 2.0;
    let mut points = Vec::new();
    for row in 0..rows {
        let shift = if row % 2 == 1 { spacing_m / 2.0 } else { 0.0 };
        for column in 0..columns {
            let x = x0 + shift + column as f64 * spacing_m;
            if x <= region_m[0] + 1e-9 {
                points.push([x, y0 + row as f64 * row_pitch]);
            }
        }
    }
    points
}

/// The columns and rows of [`triangular_grid`] (as floats, so that any region and spacing can
/// be counted before anything is allocated): it holds at most their product of posts.
pub fn grid_size(spacing_m: f64, region_m: [f64; 2]) -> (f64, f64) {
    let row_pitch = spacing_m * 3f64.sqrt() / 2.0;
    ((region_m[0] / spacing_m + 1e-9).floor() + 1.0, (region_m[1] / row_pitch + 1e-9).floor() + 1.0)
}

/// Moves each post to a uniform random point within `perturbation_m` of its place, in order,
/// redrawing until it keeps `post_diameter_m + min_gap_m` to every post already placed.
pub fn perturb(points: &[[f64; 2]], lattice: &Lattice) -> Result<Vec<[f64; 2]>, SimError> {
    let mut rng = rng(lattice.seed, Stream::Lattice);
    let least = lattice.post_diameter_m + lattice.min_gap_m;
    let mut placed: Vec<[f64; 2]> = Vec::with_capacity(points.len());
    for (index, point) in points.iter().enumerate() {
        let mut found = None;
        for _ in 0..PERTURBATION_ATTEMPTS {
            let radius = lattice.perturbation_m * rng.random::<f64>().sqrt();
            let angle = std::f64::consts::TAU * rng.random::<f64>();
            let candidate = [point[0] + radius * angle.cos(), point[1] + radius * angle.sin()];
            if placed.iter().all(|p| (p[0] - candidate[0]).hypot(p[1] - candidate[1]) >= least) {
                found = Some(candidate);
                break;
            }
        }
        match found {
            Some(candidate) => placed.push(candidate),
            None => {
                return Err(SimError::Perturbation {
                    post: index,
                    perturbation_m: lattice.perturbation_m,
                    min_gap_m: lattice.min_gap_m,
                });
            }
        }
    }
    Ok(placed)
}

/// The post centres a (validated) lattice section describes, m.
pub fn post_centres(lattice: &Lattice) -> Result<Vec<[f64; 2]>, SimError> {
    match lattice.layout {
        Layout::None => Ok(Vec::new()),
        Layout::List => Ok(lattice.posts.clone()),
        Layout::Triangular => {
            let grid = triangular_grid(lattice.spacing_m, lattice.region_m);
            if lattice.perturbation_m > 0.0 { perturb(&grid, lattice) } else { Ok(grid) }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_lattice_has_85_posts_25_cm_apart() {
        let points = triangular_grid(0.25, [2.0, 2.0]);
        // 10 rows 21.65 cm apart: 5 of 9 posts and 5 of 8.
        assert_eq!(points.len(), 85);
        let mut nearest = f64::INFINITY;
        for (i, a) in points.iter().enumerate() {
            assert!(a[0] >= -1e-9 && a[0] <= 2.0 + 1e-9 && a[1] >= 0.0 && a[1] <= 2.0);
            for b in &points[..i] {
                nearest = nearest.min((a[0] - b[0]).hypot(a[1] - b[1]));
            }
        }
        assert!((nearest - 0.25).abs() < 1e-12);
        // Each interior post has six neighbours at the spacing.
        let centre = points.iter().find(|p| (p[0] - 1.0).abs() < 0.13 && (p[1] - 1.0).abs() < 0.12).unwrap();
        let neighbours = points
            .iter()
            .filter(|p| ((p[0] - centre[0]).hypot(p[1] - centre[1]) - 0.25).abs() < 1e-9)
            .count();
        assert_eq!(neighbours, 6);
    }

    #[test]
    fn perturbation_is_seeded_bounded_and_keeps_the_gap() {
        let lattice = Lattice { perturbation_m: 0.06, seed: 3, ..Lattice::default() };
        let grid = triangular_grid(lattice.spacing_m, lattice.region_m);
        let moved = perturb(&grid, &lattice).unwrap();
        assert_eq!(moved, perturb(&grid, &lattice).unwrap());
        assert_ne!(moved, perturb(&grid, &Lattice { seed: 4, ..lattice.clone() }).unwrap());
        let mut largest = 0.0f64;
        for (i, (a, g)) in moved.iter().zip(&grid).enumerate() {
            let shift = (a[0] - g[0]).hypot(a[1] - g[1]);
            assert!(shift <= 0.06 + 1e-12);
            largest = largest.max(shift);
            for b in &moved[..i] {
                assert!((a[0] - b[0]).hypot(a[1] - b[1]) >= 0.09 + 0.02 - 1e-12);
            }
        }
        assert!(largest > 0.03, "posts actually move");
    }

    #[test]
    fn impossible_perturbation_is_an_error() {
        let lattice = Lattice { perturbation_m: 0.0, min_gap_m: 0.2, ..Lattice::default() };
        let grid = triangular_grid(0.25, [1.0, 1.0]);
        assert!(matches!(perturb(&grid, &lattice), Err(SimError::Perturbation { post: 1, .. })));
    }
}
