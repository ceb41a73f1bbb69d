//! The hull: the shape each segment collides with, in the segment's own frame. The world's
//! colliders, the start placement's clearance test, trial.svg and the replay viewer all take
//! it from [`segment_hull`], so what is drawn is what collides.

use serde::Serialize;

use crate::body::Pose2;
use crate::model::Model;

/// A segment's hull: a capsule along the segment's axis, centred on the segment's centre
/// (the points within `radius_m` of the axis from `-half_length_m` to `+half_length_m`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SegmentHull {
    /// Half the length of the capsule's core segment, along the heading, m.
    pub half_length_m: f64,
    /// The capsule's radius, m.
    pub radius_m: f64,
}

impl SegmentHull {
    /// The farthest the hull reaches from the segment's centre, m.
    pub fn reach_m(&self) -> f64 {
        self.half_length_m + self.radius_m
    }

    /// The hull's outline for a segment at `pose`, in world coordinates, m: a closed polygon
    /// (last point = first) of `points_per_end` points on each rounded end, the front end first.
    pub fn outline_m(&self, pose: &Pose2, points_per_end: usize) -> Vec<[f64; 2]> {
        let [c, s] = pose.axis();
        let steps = points_per_end.max(2) - 1;
        let mut outline = Vec::with_capacity(2 * steps + 3);
        for (end, centre) in [(0.0, self.half_length_m), (std::f64::consts::PI, -self.half_length_m)] {
            let (cx, cy) = (pose.x_m + centre * c, pose.y_m + centre * s);
            for k in 0..=steps {
                let angle = pose.heading_rad + end - std::f64::consts::FRAC_PI_2
                    + std::f64::consts::PI * k as f64 / steps as f64;
                outline.push([cx + self.radius_m * angle.cos(), cy + self.radius_m * angle.sin()]);
            }
        }
        outline.push(outline[0]);
        outline
    }
}

/// The hull of segment `segment` (0 = head): the body's width across, its ends rounded within
/// the segment's pin-to-pin length.
pub fn segment_hull(model: &Model, segment: usize) -> SegmentHull {
    let radius_m = model.scenario.body.width_m / 2.0;
    SegmentHull { half_length_m: (model.segments[segment].length_m / 2.0 - radius_m).max(0.0), radius_m }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scenario;

    #[test]
    fn the_default_hull_spans_the_segment_within_its_pins() {
        // 11 cm segments, 6.8 cm wide: a core of 11 - 6.8 = 4.2 cm, reaching 5.5 cm each way.
        let model = Model::new(&Scenario::default()).unwrap();
        let hull = segment_hull(&model, 2);
        assert!((hull.radius_m - 0.034).abs() < 1e-12);
        assert!((hull.half_length_m - 0.021).abs() < 1e-12);
        assert!((hull.reach_m() - 0.055).abs() < 1e-12);
    }

    #[test]
    fn the_outline_lies_at_the_radius_from_the_core_and_reaches_both_ends() {
        let hull = SegmentHull { half_length_m: 0.02, radius_m: 0.03 };
        let pose = Pose2 { x_m: 1.0, y_m: 2.0, heading_rad: 0.7 };
        let outline = hull.outline_m(&pose, 9);
        assert_eq!(outline.len(), 19);
        assert_eq!(outline[0], outline[18], "closed");
        let [c, s] = pose.axis();
        for [x, y] in &outline {
            // Distance to the core segment from (1, 2) - 0.02 axis to (1, 2) + 0.02 axis.
            let along = ((x - 1.0) * c + (y - 2.0) * s).clamp(-0.02, 0.02);
            let distance = (x - 1.0 - along * c).hypot(y - 2.0 - along * s);
            assert!((distance - 0.03).abs() < 1e-12, "{x}, {y}: {distance}");
        }
        // The middle point of the front end is the hull's tip, 5 cm ahead of the centre.
        assert!(
            (outline[4][0] - (1.0 + 0.05 * c)).abs() < 1e-12
                && (outline[4][1] - (2.0 + 0.05 * s)).abs() < 1e-12
        );
    }
}
