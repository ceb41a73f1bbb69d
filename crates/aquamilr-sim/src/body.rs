//! Body kinematics: where the six segments are for a head pose and joint angles.

use aquamilr_control::{JOINT_COUNT, SEGMENT_COUNT};

pub use aquamilr_control::Pose2;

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
    fn centred_poses_have_their_mean_where_asked() {
        let alpha = [0.5, -0.2, 0.7, 0.1, -0.9];
        let poses = centred_poses(&[0.11, 0.12, 0.1, 0.11, 0.11, 0.11], [0.7, 0.4], 1.3, &alpha);
        let mx = poses.iter().map(|p| p.x_m).sum::<f64>() / 6.0;
        let my = poses.iter().map(|p| p.y_m).sum::<f64>() / 6.0;
        assert!((mx - 0.7).abs() < 1e-12 && (my - 0.4).abs() < 1e-12);
        assert!((poses[0].heading_rad - 1.3).abs() < 1e-12);
    }
}
