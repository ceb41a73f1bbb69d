//! Body kinematics: where the six segments are for a head pose and joint angles.

use aquamilr_control::JOINT_COUNT;
use serde::Serialize;

use crate::scenario::SEGMENT_COUNT;

/// A planar pose: position and heading (the direction the segment's head end points,
/// counter-clockwise from +x).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Pose2 {
    /// x, m.
    pub x_m: f64,
    /// y, m.
    pub y_m: f64,
    /// Heading, rad.
    pub heading_rad: f64,
}

impl Pose2 {
    /// Unit vector along the heading.
    pub fn axis(&self) -> [f64; 2] {
        [self.heading_rad.cos(), self.heading_rad.sin()]
    }

    /// Distance between two poses' positions, m.
    pub fn distance_m(&self, other: &Pose2) -> f64 {
        (self.x_m - other.x_m).hypot(self.y_m - other.y_m)
    }
}

/// The collision outline of one segment, in its own frame (x towards the head): a capsule of
/// `radius_m` about the axis from `back_m` to `front_m`, m.
///
/// The hull is a continuous sleeve: every interior segment's axis runs pin to pin, so the
/// capsules of neighbouring segments share the pin's disc and their union is the body's polyline
/// swept by a disc, with no notch at a bent joint. The head's and the tail's outer ends are
/// pulled in by the radius so that the whole hull is exactly the body's pin-to-pin length.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SegmentHull {
    /// Front end of the axis, m (+x).
    pub front_m: f64,
    /// Back end of the axis, m.
    pub back_m: f64,
    /// Radius, m.
    pub radius_m: f64,
}

impl SegmentHull {
    /// The capsule's outline placed at `pose`, counter-clockwise, as a closed polygon with
    /// `cap_points` points on each end cap (world coordinates, m): the shape of the collider.
    pub fn outline(&self, pose: &Pose2, cap_points: usize) -> Vec<[f64; 2]> {
        let (c, s) = (pose.heading_rad.cos(), pose.heading_rad.sin());
        let place = |u: f64, v: f64| [pose.x_m + u * c - v * s, pose.y_m + u * s + v * c];
        let n = cap_points.max(2);
        let half_turn = |centre: f64, from: f64| {
            (0..n).map(move |k| {
                let angle = from + std::f64::consts::PI * k as f64 / (n - 1) as f64;
                (centre + self.radius_m * angle.cos(), self.radius_m * angle.sin())
            })
        };
        let mut points: Vec<[f64; 2]> = half_turn(self.front_m, -std::f64::consts::FRAC_PI_2)
            .chain(half_turn(self.back_m, std::f64::consts::FRAC_PI_2))
            .map(|(u, v)| place(u, v))
            .collect();
        points.push(points[0]);
        points
    }
}

/// The hull of every segment of lengths `lengths_m` (head first) and width `width_m`.
pub fn hull(lengths_m: &[f64; SEGMENT_COUNT], width_m: f64) -> [SegmentHull; SEGMENT_COUNT] {
    let radius = width_m / 2.0;
    std::array::from_fn(|k| {
        let half = lengths_m[k] / 2.0;
        let front = if k == 0 { half - radius } else { half };
        let back = if k == SEGMENT_COUNT - 1 { -half + radius } else { -half };
        // A segment shorter than the width (not allowed by the scenario) degenerates to a disc.
        let (front, back) =
            if front < back { (0.5 * (front + back), 0.5 * (front + back)) } else { (front, back) };
        SegmentHull { front_m: front, back_m: back, radius_m: radius }
    })
}

/// Segment centres and headings, head first, for the head segment at `head` and joint angles
/// `alpha_rad` (joint i joins segment i-1 to i; `heading_i = heading_{i-1} + alpha_i`, so a
/// positive alpha bends the body to its right).
pub fn segment_poses(
    lengths_m: &[f64; SEGMENT_COUNT],
    head: Pose2,
    alpha_rad: &[f64; JOINT_COUNT],
) -> [Pose2; SEGMENT_COUNT] {
    let mut poses = [head; SEGMENT_COUNT];
    let axis = head.axis();
    let mut pin = [head.x_m - lengths_m[0] / 2.0 * axis[0], head.y_m - lengths_m[0] / 2.0 * axis[1]];
    for k in 1..SEGMENT_COUNT {
        let heading = poses[k - 1].heading_rad + alpha_rad[k - 1];
        let (c, s) = (heading.cos(), heading.sin());
        let half = lengths_m[k] / 2.0;
        poses[k] = Pose2 { x_m: pin[0] - half * c, y_m: pin[1] - half * s, heading_rad: heading };
        pin = [pin[0] - lengths_m[k] * c, pin[1] - lengths_m[k] * s];
    }
    poses
}

/// As [`segment_poses`], shifted so the mean of the segment centres lies at `centre_m`.
pub fn centred_poses(
    lengths_m: &[f64; SEGMENT_COUNT],
    centre_m: [f64; 2],
    head_heading_rad: f64,
    alpha_rad: &[f64; JOINT_COUNT],
) -> [Pose2; SEGMENT_COUNT] {
    let mut poses =
        segment_poses(lengths_m, Pose2 { heading_rad: head_heading_rad, ..Pose2::default() }, alpha_rad);
    let n = SEGMENT_COUNT as f64;
    let mean_x = poses.iter().map(|p| p.x_m).sum::<f64>() / n;
    let mean_y = poses.iter().map(|p| p.y_m).sum::<f64>() / n;
    for pose in &mut poses {
        pose.x_m += centre_m[0] - mean_x;
        pose.y_m += centre_m[1] - mean_y;
    }
    poses
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn straight_body_lies_behind_its_head() {
        let poses = segment_poses(&[0.11; 6], Pose2 { x_m: 1.0, y_m: 2.0, heading_rad: 0.0 }, &[0.0; 5]);
        for (k, pose) in poses.iter().enumerate() {
            assert!((pose.x_m - (1.0 - 0.11 * k as f64)).abs() < 1e-12 && (pose.y_m - 2.0).abs() < 1e-12);
        }
    }

    #[test]
    fn positive_alpha_bends_the_body_to_its_right() {
        // Heading +x, the body's right is -y. Joint 1 at +30 deg: seen from the tail, the path
        // to the head turns right, so the tail swings to the head's left-behind... the segment
        // behind the joint points 30 deg counter-clockwise, its centre below-left of the pin.
        let poses = segment_poses(&[0.11; 6], Pose2::default(), &[30f64.to_radians(), 0.0, 0.0, 0.0, 0.0]);
        assert!((poses[1].heading_rad - 30f64.to_radians()).abs() < 1e-12);
        assert!(poses[1].y_m < 0.0, "the body behind the joint lies on the head's right (-y)");
        // Walking tail to head, the direction turns clockwise: the bend's inside is the right.
        let cross = poses[1].axis()[0] * poses[0].axis()[1] - poses[1].axis()[1] * poses[0].axis()[0];
        assert!(cross < 0.0);
    }

    #[test]
    fn the_hull_is_continuous_and_as_long_as_the_body() {
        let lengths = [0.11; 6];
        let hull = hull(&lengths, 0.068);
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
    }

    #[test]
    fn the_outline_spans_the_capsule() {
        let hull = SegmentHull { front_m: 0.02, back_m: -0.055, radius_m: 0.034 };
        let outline =
            hull.outline(&Pose2 { x_m: 1.0, y_m: 2.0, heading_rad: std::f64::consts::FRAC_PI_2 }, 9);
        // Heading +y: the front cap's tip is at y = 2 + 0.02 + 0.034, the back's at 2 - 0.089.
        let ys = outline.iter().map(|p| p[1]);
        let (low, high) = ys.fold((f64::MAX, f64::MIN), |(l, h), y| (l.min(y), h.max(y)));
        assert!((high - 2.054).abs() < 1e-12 && (low - 1.911).abs() < 1e-12, "{low} {high}");
        assert_eq!(outline.first(), outline.last());
    }

    #[test]
    fn centred_poses_have_their_mean_where_asked() {
        let alpha = [0.5, -0.2, 0.7, 0.1, -0.9];
        let poses = centred_poses(&[0.11, 0.12, 0.1, 0.11, 0.11, 0.11], [0.7, 0.4], 1.3, &alpha);
        let mx = poses.iter().map(|p| p.x_m).sum::<f64>() / 6.0;
        let my = poses.iter().map(|p| p.y_m).sum::<f64>() / 6.0;
        assert!((mx - 0.7).abs() < 1e-12 && (my - 0.4).abs() < 1e-12);
        assert!((poses[0].heading_rad - 1.3).abs() < 1e-12);
    }
}
