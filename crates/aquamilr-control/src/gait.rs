//! The serpenoid gait template (paper, eq. 1): the suggested angle of every joint over time.

use std::f64::consts::TAU;

/// Number of bending joints on AquaMILR (N in eq. 1). Joint i = 1..=5 joins segment i-1 to i.
pub const JOINT_COUNT: usize = 5;

/// Body segments: one more than the joints (segment 0 is the head).
pub const SEGMENT_COUNT: usize = JOINT_COUNT + 1;

/// The serpenoid template `alpha_i(t) = A sin(2 pi xi i / N - 2 pi omega t)`.
///
/// The phase grows with the joint index and falls with time, so the wave travels from the head
/// (joint 1) to the tail (joint 5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Serpenoid {
    /// A: amplitude, rad.
    pub amplitude_rad: f64,
    /// xi: spatial frequency, waves along the body (dimensionless).
    pub spatial_freq: f64,
    /// omega: temporal frequency, Hz.
    pub temporal_freq_hz: f64,
}

impl Default for Serpenoid {
    /// The paper's reference gait: A = 55 deg, xi = 0.6, omega = 0.05 Hz.
    fn default() -> Self {
        Self { amplitude_rad: 55f64.to_radians(), spatial_freq: 0.6, temporal_freq_hz: 0.05 }
    }
}

impl Serpenoid {
    fn phase_rad(&self, joint: usize, t_s: f64) -> f64 {
        TAU * self.spatial_freq * joint as f64 / JOINT_COUNT as f64 - TAU * self.temporal_freq_hz * t_s
    }

    /// Suggested angle of joint `joint` (1..=5) at time `t_s`, rad.
    pub fn suggested_angle_rad(&self, joint: usize, t_s: f64) -> f64 {
        self.amplitude_rad * self.phase_rad(joint, t_s).sin()
    }

    /// Rate of change of the suggested angle of joint `joint` (1..=5) at `t_s`, rad/s.
    pub fn suggested_rate_rad_s(&self, joint: usize, t_s: f64) -> f64 {
        -TAU * self.temporal_freq_hz * self.amplitude_rad * self.phase_rad(joint, t_s).cos()
    }

    /// Suggested angles of joints 1..=5 at `t_s` (index 0 is joint 1), rad.
    pub fn suggested_angles_rad(&self, t_s: f64) -> [f64; JOINT_COUNT] {
        std::array::from_fn(|k| self.suggested_angle_rad(k + 1, t_s))
    }

    /// One gait cycle, s.
    pub fn period_s(&self) -> f64 {
        1.0 / self.temporal_freq_hz
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const A: f64 = 0.959_931_088_596_881_3; // 55 deg

    #[test]
    fn joint_angles_at_t0_follow_the_spatial_phase() {
        let gait = Serpenoid::default();
        // xi = 0.6, N = 5: phase of joint i is 2 pi 0.12 i = 0.754 i rad.
        // sin(0.753 982) = 0.684 547, sin(1.507 964) = 0.998 027, sin(2.261 947) = 0.770 513,
        // sin(3.015 929) = 0.125 333, sin(3.769 911) = -0.587 785.
        let expected = [0.684_547, 0.998_027, 0.770_513, 0.125_333, -0.587_785];
        for (angle, want) in gait.suggested_angles_rad(0.0).iter().zip(expected) {
            assert!((angle - A * want).abs() < 1e-6, "{angle} vs {}", A * want);
        }
    }

    #[test]
    fn wave_travels_from_head_to_tail() {
        // The phase seen at joint i at time t is seen at joint i+1 a time xi/(N omega) later.
        let gait = Serpenoid::default();
        let lag_s = gait.spatial_freq / (JOINT_COUNT as f64 * gait.temporal_freq_hz);
        for t in [0.0, 1.3, 7.7] {
            let head = gait.suggested_angle_rad(2, t);
            let later = gait.suggested_angle_rad(3, t + lag_s);
            assert!((head - later).abs() < 1e-12);
        }
    }

    #[test]
    fn rate_is_the_time_derivative() {
        let gait = Serpenoid::default();
        let h = 1e-6;
        for t in [0.0, 2.0, 13.0] {
            let numeric =
                (gait.suggested_angle_rad(4, t + h) - gait.suggested_angle_rad(4, t - h)) / (2.0 * h);
            assert!((numeric - gait.suggested_rate_rad_s(4, t)).abs() < 1e-8);
        }
        assert_eq!(gait.period_s(), 20.0);
    }
}
