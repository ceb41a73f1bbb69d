//! The hull: the shape each segment collides with, in the segment's own frame. The world's
//! colliders, the start placement's clearance test, trial.svg and the replay viewer all take
//! it from [`segment_hull`], so what is drawn is what collides.
//!
//! The hull is a continuous sleeve: every interior segment's capsule runs pin to pin, so the
//! capsules of neighbouring segments share the pin's disc and their union is the body's polyline
//! swept by a disc, with no notch at a bent joint. The head's front and the tail's back are
//! pulled in by the radius, so that the whole hull is exactly the body's pin-to-pin length.

use serde::Serialize;

use aquamilr_control::{Pose2, SEGMENT_COUNT};

/// A segment's hull: the points within `radius_m` of the segment's axis from `back_m` to
/// `front_m` (along its heading, from the segment's centre), m.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SegmentHull {
    /// Front end of the capsule's core, along the heading from the centre, m.
    pub front_m: f64,
    /// Back end of the capsule's core, m (`<= front_m`).
    pub back_m: f64,
    /// The capsule's radius, m.
    pub radius_m: f64,
}

impl SegmentHull {
    /// The farthest the hull reaches from the segment's centre, m.
    pub fn reach_m(&self) -> f64 {
        self.front_m.abs().max(self.back_m.abs()) + self.radius_m
    }

    /// The hull's outline for a segment at `pose`, in world coordinates, m: a closed polygon
    /// (last point = first) of `points_per_end` points on each rounded end, the front end first.
    pub fn outline_m(&self, pose: &Pose2, points_per_end: usize) -> Vec<[f64; 2]> {
        let [c, s] = pose.axis();
        let steps = points_per_end.max(2) - 1;
        let mut outline = Vec::with_capacity(2 * steps + 3);
        for (end, centre) in [(0.0, self.front_m), (std::f64::consts::PI, self.back_m)] {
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

/// The hull of every segment of pin-to-pin lengths `lengths_m` (head first) and width
/// `width_m` (what the model keeps).
pub fn hulls(lengths_m: &[f64; SEGMENT_COUNT], width_m: f64) -> [SegmentHull; SEGMENT_COUNT] {
    let radius = width_m / 2.0;
    std::array::from_fn(|k| {
        let half = lengths_m[k] / 2.0;
        let front = if k == 0 { half - radius } else { half };
        let back = if k == SEGMENT_COUNT - 1 { -half + radius } else { -half };
        // A segment shorter than the width (refused by the scenario) degenerates to a disc.
        let (front, back) =
            if front < back { (0.5 * (front + back), 0.5 * (front + back)) } else { (front, back) };
        SegmentHull { front_m: front, back_m: back, radius_m: radius }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hull_is_continuous_and_as_long_as_the_body() {
        let hull = hulls(&[0.11; SEGMENT_COUNT], 0.068);
        assert!((hull[2].radius_m - 0.034).abs() < 1e-12);
        // Outer ends: the head's front cap reaches the body's front, the tail's back cap its end.
        assert!((hull[0].front_m + hull[0].radius_m - 0.055).abs() < 1e-12);
        assert!((hull[5].back_m - hull[5].radius_m + 0.055).abs() < 1e-12);
        // Interior ends sit on the pins: neighbouring capsules share the pin's disc.
        for k in 0..5 {
            assert!((hull[k].back_m + 0.055).abs() < 1e-12 && (hull[k + 1].front_m - 0.055).abs() < 1e-12);
        }
        let span = hull[0].front_m + hull[0].radius_m - hull[0].back_m
            + (1..5).map(|k| hull[k].front_m - hull[k].back_m).sum::<f64>()
            + hull[5].front_m
            - hull[5].back_m
            + hull[5].radius_m;
        assert!((span - 0.66).abs() < 1e-12, "{span}");
        // An interior segment reaches past its pins by the radius.
        assert!((hull[2].reach_m() - 0.089).abs() < 1e-12);
    }

    #[test]
    fn the_outline_lies_at_the_radius_from_the_core_and_reaches_both_ends() {
        let hull = SegmentHull { front_m: 0.02, back_m: -0.03, radius_m: 0.03 };
        let pose = Pose2 { x_m: 1.0, y_m: 2.0, heading_rad: 0.7 };
        let outline = hull.outline_m(&pose, 9);
        assert_eq!(outline.len(), 19);
        assert_eq!(outline[0], outline[18], "closed");
        let [c, s] = pose.axis();
        for [x, y] in &outline {
            // Distance to the core segment from (1, 2) - 0.03 axis to (1, 2) + 0.02 axis.
            let along = ((x - 1.0) * c + (y - 2.0) * s).clamp(-0.03, 0.02);
            let distance = (x - 1.0 - along * c).hypot(y - 2.0 - along * s);
            assert!((distance - 0.03).abs() < 1e-12, "{x}, {y}: {distance}");
        }
        // The middle point of the front end is the hull's tip, 5 cm ahead of the centre; the
        // back end's is 6 cm behind.
        assert!(
            (outline[4][0] - (1.0 + 0.05 * c)).abs() < 1e-12
                && (outline[4][1] - (2.0 + 0.05 * s)).abs() < 1e-12
        );
        assert!(
            (outline[13][0] - (1.0 - 0.06 * c)).abs() < 1e-12
                && (outline[13][1] - (2.0 - 0.06 * s)).abs() < 1e-12
        );
    }
}
