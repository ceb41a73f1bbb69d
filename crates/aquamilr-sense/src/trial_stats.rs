//! What one trial tells, reduced tick by tick as the trial is read or simulated again: per
//! joint, G above its base against "a post within r of the joint" (counts per G level, and the
//! decision "G raised") and against "the body presses a post" (anywhere along it); per grid
//! cell, how often a joint was there and how often its G was raised. Nothing per tick is kept,
//! so a sweep of thousands of trials fits in memory.

use std::collections::BTreeMap;

use aquamilr_control::{JOINT_COUNT, SEGMENT_COUNT};
use aquamilr_sim::{Model, Outcome, Pose2, ValidScenario};

use crate::grid::Grid;
use crate::roc::Confusion;

/// G above its base by less than this is not raised (G values are sums of the step, so a raised
/// G is at least one step, 0.2 in the paper, above its base).
pub const RAISED_EPSILON: f64 = 1e-9;

/// The tank a trial swims in, as its scenario gives it: shared by every trial of a group.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The lattice's region, m (the trial protocol's `lattice.region_m`).
    pub region_m: [f64; 2],
    /// Post centres, m, in the scenario's order (empty without a lattice).
    pub posts_m: Vec<[f64; 2]>,
    /// Post radius, m.
    pub post_radius_m: f64,
    /// Whether the posts are where the trial swam (simulation), so the map can be scored; on the
    /// robot they are the scenario's plan of the tank, drawn but not scored.
    pub posts_are_truth: bool,
    /// Base G of joints 1..=5 (`compliance.g`): G above it is raised.
    pub base_g: [f64; JOINT_COUNT],
    /// Segment lengths, head first, m.
    pub segment_lengths_m: [f64; SEGMENT_COUNT],
    /// The map's grid.
    pub grid: Grid,
}

impl Scene {
    /// The scene of `scenario` with `model` built from it, on cells of side `cell_m`; `None`
    /// when the grid would exceed [`crate::grid::MAX_CELLS`].
    pub fn new(scenario: &ValidScenario, model: &Model, cell_m: f64, posts_are_truth: bool) -> Option<Self> {
        let region_m = model.rules.region_m;
        let grid = Grid::covering(region_m, model.body_length_m(), cell_m)?;
        Some(Self {
            region_m,
            posts_m: model.posts_m.clone(),
            post_radius_m: model.post_radius_m,
            posts_are_truth,
            base_g: scenario.compliance.g.per_joint(),
            segment_lengths_m: model.segment_lengths_m(),
            grid,
        })
    }

    /// Distance from `point_m` to the nearest post's surface, m (infinite without posts).
    pub fn post_clearance_m(&self, point_m: [f64; 2]) -> f64 {
        self.posts_m
            .iter()
            .map(|p| (p[0] - point_m[0]).hypot(p[1] - point_m[1]) - self.post_radius_m)
            .fold(f64::INFINITY, f64::min)
    }

    /// Per cell, the posts whose centre lies within `radius_m` of the cell's centre over the
    /// disc's area, per m^2.
    pub fn post_density_per_m2(&self, radius_m: f64) -> Vec<f64> {
        let area = std::f64::consts::PI * radius_m * radius_m;
        (0..self.grid.len())
            .map(|c| {
                let corner = self.grid.corner_m(c);
                let centre = [corner[0] + self.grid.cell_m / 2.0, corner[1] + self.grid.cell_m / 2.0];
                let near = self
                    .posts_m
                    .iter()
                    .filter(|p| (p[0] - centre[0]).hypot(p[1] - centre[1]) <= radius_m)
                    .count();
                near as f64 / area
            })
            .collect()
    }

    /// Posts whose centre lies in each cell.
    pub fn posts_per_cell(&self) -> Vec<u64> {
        let mut counts = vec![0; self.grid.len()];
        for post in &self.posts_m {
            if let Some(cell) = self.grid.cell_of(*post) {
                counts[cell] += 1;
            }
        }
        counts
    }
}

/// Where joints 1..=5 are for segment poses `segments` (head first): joint i joins segment
/// i-1 to i; its point is the mean of segment i-1's tail end and segment i's head end (the two
/// coincide but for the hinge's give).
pub fn joint_points_m(
    lengths_m: &[f64; SEGMENT_COUNT],
    segments: &[Pose2; SEGMENT_COUNT],
) -> [[f64; 2]; JOINT_COUNT] {
    let end = |k: usize, sign: f64| {
        let axis = segments[k].axis();
        let half = sign * lengths_m[k] / 2.0;
        [segments[k].x_m + half * axis[0], segments[k].y_m + half * axis[1]]
    };
    std::array::from_fn(|j| {
        let (tail, head) = (end(j, -1.0), end(j + 1, 1.0));
        [(tail[0] + head[0]) / 2.0, (tail[1] + head[1]) / 2.0]
    })
}

/// How a trial ended, when it is known.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrialEnd {
    /// The trial protocol's outcome.
    pub outcome: Outcome,
    /// Start-to-end distance of the head, m.
    pub distance_m: f64,
    /// Mean speed, m/s.
    pub mean_speed_m_s: f64,
}

/// A G level: G above its base, in units of 1e-9 (so equal G's compare equal).
pub type Level = i64;

/// The level of `excess_g`.
pub fn level_of(excess_g: f64) -> Level {
    (excess_g * 1e9).round() as Level
}

/// One trial, reduced.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialStats {
    /// Where it came from (a folder; a sweep's configuration and trial).
    pub label: String,
    /// The trials of one group share their scenario (but the seed) and are pooled.
    pub group_key: String,
    /// The group's name for people (the scenario's name; a sweep's varied values).
    pub group_label: String,
    /// The tank.
    pub scene: Scene,
    /// How it ended, when known.
    pub end: Option<TrialEnd>,
    /// Ticks reduced.
    pub ticks: u64,
    /// Per joint: positives and negatives ("a post within r") at each G level.
    pub levels: [BTreeMap<Level, (u64, u64)>; JOINT_COUNT],
    /// Per joint: "G raised" against "a post within r".
    pub confusion: [Confusion; JOINT_COUNT],
    /// Per joint: positives and negatives ("the body presses a post", anywhere along it) at
    /// each G level.
    pub contact_levels: [BTreeMap<Level, (u64, u64)>; JOINT_COUNT],
    /// Per cell: joint-ticks spent there (all joints).
    pub cell_joint_ticks: Vec<u64>,
    /// Per cell and joint: ticks that joint spent there with its G raised.
    pub cell_raised: Vec<[u64; JOINT_COUNT]>,
    /// Joint-ticks off the grid.
    pub off_grid: u64,
}

impl TrialStats {
    /// Empty statistics of a trial in `scene`.
    pub fn new(label: String, group_key: String, group_label: String, scene: Scene) -> Self {
        let cells = scene.grid.len();
        Self {
            label,
            group_key,
            group_label,
            scene,
            end: None,
            ticks: 0,
            levels: Default::default(),
            confusion: Default::default(),
            contact_levels: Default::default(),
            cell_joint_ticks: vec![0; cells],
            cell_raised: vec![[0; JOINT_COUNT]; cells],
            off_grid: 0,
        }
    }

    /// Adds one tick: the joints at `joints_m` with G `g`, the posts' total contact force on the
    /// body `contact_force_n` (N; NaN where unknown, as on the robot); `radius_m` is r, the
    /// distance from a joint to a post's surface within which the post counts as there.
    pub fn add_tick(
        &mut self,
        joints_m: &[[f64; 2]; JOINT_COUNT],
        g: &[f64; JOINT_COUNT],
        contact_force_n: f64,
        radius_m: f64,
    ) {
        self.ticks += 1;
        for j in 0..JOINT_COUNT {
            let point = joints_m[j];
            if !(point[0].is_finite() && point[1].is_finite() && g[j].is_finite()) {
                continue;
            }
            let excess = g[j] - self.scene.base_g[j];
            let raised = excess > RAISED_EPSILON;
            if self.scene.posts_are_truth {
                let near = self.scene.post_clearance_m(point) <= radius_m;
                let counts = self.levels[j].entry(level_of(excess)).or_default();
                if near {
                    counts.0 += 1;
                } else {
                    counts.1 += 1;
                }
                self.confusion[j].add(raised, near);
                if contact_force_n.is_finite() {
                    let counts = self.contact_levels[j].entry(level_of(excess)).or_default();
                    if contact_force_n > 0.0 {
                        counts.0 += 1;
                    } else {
                        counts.1 += 1;
                    }
                }
            }
            match self.scene.grid.cell_of(point) {
                Some(cell) => {
                    self.cell_joint_ticks[cell] += 1;
                    if raised {
                        self.cell_raised[cell][j] += 1;
                    }
                }
                None => self.off_grid += 1,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joints_of_a_straight_body_lie_between_its_segments() {
        let lengths = [0.1; SEGMENT_COUNT];
        let segments: [Pose2; SEGMENT_COUNT] =
            std::array::from_fn(|k| Pose2 { x_m: 1.0 - 0.1 * k as f64, y_m: 0.5, heading_rad: 0.0 });
        let joints = joint_points_m(&lengths, &segments);
        for (j, joint) in joints.iter().enumerate() {
            assert!((joint[0] - (0.95 - 0.1 * j as f64)).abs() < 1e-12 && (joint[1] - 0.5).abs() < 1e-12);
        }
    }
}
