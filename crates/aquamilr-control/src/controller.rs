//! The whole controller: gait, compliance policy and (optionally) torque feedback, one tick at
//! a time, with the goal clamp the robot applies.

use crate::actuator::{CableGoals, RobotReading};
use crate::cable::{CablePair, Side};
use crate::error::{ControlError, check};
use crate::feedback::{FeedbackParams, TorqueFeedback};
use crate::gait::{JOINT_COUNT, Serpenoid};
use crate::policy::CompliancePolicy;

/// Where goals are clamped, when not at the joint's mechanical range: the cable lengths at
/// `±angle_rad` of joint angle, both bounds `extra_slack_m` longer. The lab's script clamps at
/// ±90 deg less 500 ticks (3.65 mm of cable paid out beyond both ±90 deg lengths).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GoalClamp {
    /// The joint angle whose cable lengths bound the goals, rad: in (0, pi - 2 atan(Lc/Lj)),
    /// where the shorter cable still has a length.
    pub angle_rad: f64,
    /// Cable added to both bounds, m (>= 0).
    pub extra_slack_m: f64,
}

/// Everything that defines a controller.
#[derive(Clone, Debug, PartialEq)]
pub struct ControllerConfig {
    /// The gait template.
    pub gait: Serpenoid,
    /// Cable geometry and slack rate.
    pub policy: CompliancePolicy,
    /// G of each joint, 1..=5: the fixed G, or the feedback controller's base G.
    pub g: [f64; JOINT_COUNT],
    /// Torque feedback (eq. 4); `None` keeps G fixed.
    pub feedback: Option<FeedbackParams>,
    /// Mechanical range of every joint, `|alpha| <=` this, rad. Goals are clamped to the cable
    /// lengths at the ends of this range, as on the robot, so slack is never paid out beyond
    /// what the joint can use.
    pub joint_range_rad: f64,
    /// Another clamp than the joint range's (e.g. the lab script's); `None`: the cable lengths
    /// at `±joint_range_rad`.
    pub goal_clamp: Option<GoalClamp>,
}

impl Default for ControllerConfig {
    fn default() -> Self {
        Self {
            gait: Serpenoid::default(),
            policy: CompliancePolicy::default(),
            g: [1.0; JOINT_COUNT],
            feedback: None,
            joint_range_rad: 80f64.to_radians(),
            goal_clamp: None,
        }
    }
}

/// What the controller decided in one tick.
#[derive(Clone, Debug, PartialEq)]
pub struct Tick {
    /// Time of the tick, s.
    pub t_s: f64,
    /// Suggested angle of joints 1..=5, rad.
    pub alpha_suggested_rad: [f64; JOINT_COUNT],
    /// G applied to joints 1..=5.
    pub g: [f64; JOINT_COUNT],
    /// Whether each joint's G is held raised by the feedback controller this tick (eq. 4's
    /// hold; always false with fixed G).
    pub g_held: [bool; JOINT_COUNT],
    /// Goal cable lengths after the range clamp, m.
    pub goals_m: CableGoals,
}

/// The controller: pure, driven by injected time and the servos' readings.
#[derive(Clone, Debug)]
pub struct Controller {
    config: ControllerConfig,
    feedback: Option<TorqueFeedback>,
    /// `(shortest, longest)` goal length of each cable, m.
    goal_range_m: CablePair<(f64, f64)>,
}

impl Controller {
    /// Builds a controller, refusing parameters its math does not support.
    pub fn new(config: ControllerConfig) -> Result<Self, ControlError> {
        let geometry = config.policy.geometry;
        check("lc_m", geometry.lc_m, geometry.lc_m > 0.0, "> 0")?;
        check("lj_m", geometry.lj_m, geometry.lj_m > 0.0, "> 0")?;
        let limit = geometry.monotonic_limit_rad();
        let below_limit = format!("in (0, {limit:.4}) rad, where eq. 2 is monotonic");
        check(
            "joint_range_rad",
            config.joint_range_rad,
            config.joint_range_rad > 0.0 && config.joint_range_rad < limit,
            below_limit.clone(),
        )?;
        let amplitude = config.gait.amplitude_rad;
        check(
            "amplitude_rad",
            amplitude,
            amplitude > 0.0 && amplitude <= config.joint_range_rad,
            format!("in (0, joint_range_rad = {:.4}] rad", config.joint_range_rad),
        )?;
        check("spatial_freq", config.gait.spatial_freq, config.gait.spatial_freq > 0.0, "> 0")?;
        check(
            "temporal_freq_hz",
            config.gait.temporal_freq_hz,
            config.gait.temporal_freq_hz > 0.0,
            "> 0 Hz",
        )?;
        check(
            "slack_m_per_rad",
            config.policy.slack_m_per_rad,
            config.policy.slack_m_per_rad > 0.0,
            "> 0 m/rad",
        )?;
        for g in config.g {
            check("g", g, g >= 0.0, ">= 0")?;
        }
        if let Some(feedback) = &config.feedback {
            feedback.check()?;
        }
        let clamp =
            config.goal_clamp.unwrap_or(GoalClamp { angle_rad: config.joint_range_rad, extra_slack_m: 0.0 });
        let shortest_limit = std::f64::consts::PI - limit;
        check(
            "goal_clamp_angle_rad",
            clamp.angle_rad,
            clamp.angle_rad > 0.0 && clamp.angle_rad < shortest_limit,
            format!("in (0, {shortest_limit:.4}) rad, where the shorter cable has a length"),
        )?;
        check("goal_clamp_extra_slack_m", clamp.extra_slack_m, clamp.extra_slack_m >= 0.0, ">= 0 m")?;
        let (angle, extra) = (clamp.angle_rad, clamp.extra_slack_m);
        let goal_range_m = CablePair {
            left: (
                geometry.length_m(Side::Left, -angle) + extra,
                geometry.length_m(Side::Left, angle) + extra,
            ),
            right: (
                geometry.length_m(Side::Right, angle) + extra,
                geometry.length_m(Side::Right, -angle) + extra,
            ),
        };
        let feedback = config.feedback.clone().map(|params| TorqueFeedback::new(params, config.g));
        Ok(Self { config, feedback, goal_range_m })
    }

    /// The configuration the controller was built from.
    pub fn config(&self) -> &ControllerConfig {
        &self.config
    }

    /// `(shortest, longest)` goal the clamp allows for each cable, m.
    pub fn goal_range_m(&self) -> CablePair<(f64, f64)> {
        self.goal_range_m
    }

    /// Decides the tick at time `t_s` from the servos' `reading`.
    pub fn tick(&mut self, t_s: f64, reading: &RobotReading) -> Tick {
        let alpha_suggested_rad = self.config.gait.suggested_angles_rad(t_s);
        let (g, g_held) = match &mut self.feedback {
            Some(feedback) => {
                let g = feedback.update(std::array::from_fn(|joint| {
                    let pair = &reading[joint];
                    pair.left.load_fraction.abs().max(pair.right.load_fraction.abs())
                }));
                (g, feedback.held())
            }
            None => (self.config.g, [false; JOINT_COUNT]),
        };
        let goals_m = self.goals_m(&alpha_suggested_rad, &g);
        Tick { t_s, alpha_suggested_rad, g, g_held, goals_m }
    }

    /// The goals for suggested angles `alpha_rad` and compliances `g` of joints 1..=5: eq. 3
    /// at the gait's amplitude, then the clamp, m.
    pub fn goals_m(&self, alpha_rad: &[f64; JOINT_COUNT], g: &[f64; JOINT_COUNT]) -> CableGoals {
        let amplitude = self.config.gait.amplitude_rad;
        std::array::from_fn(|joint| {
            let lengths = self.config.policy.cable_lengths_m(amplitude, g[joint], alpha_rad[joint]);
            CablePair::from_fn(|side| {
                let (shortest, longest) = *self.goal_range_m.get(side);
                lengths.get(side).clamp(shortest, longest)
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuator::ServoReading;

    const A55: f64 = 0.959_931_088_596_881_3;

    fn idle() -> RobotReading {
        [CablePair::<ServoReading>::default(); JOINT_COUNT]
    }

    #[test]
    fn fixed_g_goals_follow_the_policy_inside_the_range() {
        let mut c =
            Controller::new(ControllerConfig { g: [0.0; JOINT_COUNT], ..Default::default() }).unwrap();
        let tick = c.tick(3.0, &idle());
        let geometry = c.config().policy.geometry;
        for joint in 0..JOINT_COUNT {
            let alpha = tick.alpha_suggested_rad[joint];
            assert!((tick.goals_m[joint].left - geometry.length_m(Side::Left, alpha)).abs() < 1e-12);
            assert!((tick.goals_m[joint].right - geometry.length_m(Side::Right, alpha)).abs() < 1e-12);
        }
    }

    #[test]
    fn goals_are_clamped_to_the_mechanical_range() {
        // At G = 1 the slack branch asks for more cable than an 80 deg bend can use.
        let mut c = Controller::new(ControllerConfig::default()).unwrap();
        let longest_left = c.goal_range_m().left.1;
        let mut clamped = 0;
        for k in 0..200 {
            let tick = c.tick(k as f64 * 0.1, &idle());
            for pair in tick.goals_m {
                assert!(pair.left <= longest_left + 1e-15);
                assert!(pair.right <= c.goal_range_m().right.1 + 1e-15);
                clamped += (pair.left == longest_left) as usize;
            }
        }
        assert!(clamped > 0, "the clamp must act at G = 1");
        // Hand value: L_left(80 deg) = 2 R cos(-40 deg + 0.733 rad) = 65.58 mm.
        assert!((longest_left - 0.065_58).abs() < 5e-5);
    }

    #[test]
    fn feedback_uses_the_larger_load_of_a_joint() {
        let config = ControllerConfig { feedback: Some(FeedbackParams::default()), ..Default::default() };
        let mut c = Controller::new(config).unwrap();
        let mut reading = idle();
        reading[3].right.load_fraction = -0.52;
        reading[3].left.load_fraction = 0.1;
        let tick = c.tick(0.0, &reading);
        assert!((tick.g[3] - 1.4).abs() < 1e-12);
        assert_eq!(tick.g[0], 1.0);
        assert_eq!(tick.g_held, [false, false, false, true, false], "the raise starts a hold");
    }

    #[test]
    fn a_goal_clamp_bounds_the_goals_at_its_angle_plus_its_slack() {
        // The lab's clamp: +-90 deg, 3.65 mm longer. Hand values with 2 R = 65.6106 mm and
        // atan(Lc/Lj) = 0.73300: L_right(90 deg) = 65.6106 cos(1.51840) = 3.4365 mm and
        // L_right(-90 deg) = 65.6106 cos(-0.05240) = 65.5205 mm.
        let clamp = GoalClamp { angle_rad: 90f64.to_radians(), extra_slack_m: 3.65e-3 };
        let c = Controller::new(ControllerConfig { goal_clamp: Some(clamp), ..Default::default() }).unwrap();
        let (shortest, longest) = c.goal_range_m().right;
        assert!((shortest - (3.4365e-3 + 3.65e-3)).abs() < 1e-7, "{shortest}");
        assert!((longest - (65.5205e-3 + 3.65e-3)).abs() < 1e-7, "{longest}");
        assert_eq!(c.goal_range_m().left, c.goal_range_m().right, "the two cables mirror each other");
        // At G = 1 the right cable's slack branch at alpha = -A asks for more than that: clamped.
        let goals = c.goals_m(&[-A55; JOINT_COUNT], &[1.0; JOINT_COUNT]);
        assert_eq!(goals[0].right, longest);
        // Past the shorter cable's end the clamp refuses, naming itself.
        let past = GoalClamp { angle_rad: 97f64.to_radians(), ..clamp };
        let error =
            Controller::new(ControllerConfig { goal_clamp: Some(past), ..Default::default() }).unwrap_err();
        assert!(matches!(error, ControlError::OutOfRange { field, .. } if field == "goal_clamp_angle_rad"));
    }

    #[test]
    fn refuses_amplitudes_past_the_monotonic_limit() {
        let mut config = ControllerConfig { joint_range_rad: 85f64.to_radians(), ..Default::default() };
        assert!(matches!(
            Controller::new(config.clone()),
            Err(ControlError::OutOfRange { field, .. }) if field == "joint_range_rad"
        ));
        config.joint_range_rad = 80f64.to_radians();
        config.gait.amplitude_rad = 81f64.to_radians();
        assert!(matches!(
            Controller::new(config),
            Err(ControlError::OutOfRange { field, .. }) if field == "amplitude_rad"
        ));
    }
}
