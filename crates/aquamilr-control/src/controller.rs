//! The whole controller: gait, compliance policy and (optionally) torque feedback, one tick at
//! a time, with the goal clamp the robot applies.

use crate::actuator::{CableGoals, LoadSignal, RobotReading};
use crate::cable::CablePair;
use crate::feedback::{FeedbackParams, TorqueFeedback};
use crate::gait::{JOINT_COUNT, Serpenoid};
use crate::policy::CompliancePolicy;

/// Everything that defines a controller, compiled from its settings by
/// [`ControllerSettings::compile`](crate::ControllerSettings::compile), which checked it: the controller trusts it. Read its fields
/// freely; build one only through the settings.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct ControllerConfig {
    /// The gait template.
    pub gait: Serpenoid,
    /// Cable geometry and slack rate.
    pub policy: CompliancePolicy,
    /// G of each joint, 1..=5: the fixed G, or the feedback controller's base G.
    pub g: [f64; JOINT_COUNT],
    /// Torque feedback (eq. 4); `None` keeps G fixed.
    pub feedback: Option<FeedbackParams>,
    /// Mechanical range of every joint, `|alpha| <=` this, rad.
    pub joint_range_rad: f64,
    /// `(shortest, longest)` goal length of each cable, m: the cable lengths at the ends of the
    /// joint's range (or of `control.goal_clamp`'s angle, both bounds its extra slack longer).
    /// Goals are clamped to them, as on the robot, so slack is never paid out beyond what the
    /// joint can use.
    pub goal_range_m: CablePair<(f64, f64)>,
    /// The control rate, Hz.
    pub rate_hz: f64,
    /// The register the feedback controller reads as a servo's load.
    pub load_signal: LoadSignal,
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
}

impl Controller {
    /// The controller of a compiled (so checked) configuration, at rest.
    pub fn new(config: ControllerConfig) -> Self {
        let feedback = config.feedback.clone().map(|params| TorqueFeedback::new(params, config.g));
        Self { config, feedback }
    }

    /// The configuration the controller was built from.
    pub fn config(&self) -> &ControllerConfig {
        &self.config
    }

    /// `(shortest, longest)` goal the clamp allows for each cable, m.
    pub fn goal_range_m(&self) -> CablePair<(f64, f64)> {
        self.config.goal_range_m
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
                let (shortest, longest) = *self.config.goal_range_m.get(side);
                lengths.get(side).clamp(shortest, longest)
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuator::ServoReading;
    use crate::cable::Side;

    fn idle() -> RobotReading {
        [CablePair::<ServoReading>::default(); JOINT_COUNT]
    }

    #[test]
    fn fixed_g_goals_follow_the_policy_inside_the_range() {
        let mut c = Controller::new(ControllerConfig { g: [0.0; JOINT_COUNT], ..Default::default() });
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
        let mut c = Controller::new(ControllerConfig::default());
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
        let mut c = Controller::new(config);
        let mut reading = idle();
        reading[3].right.load_fraction = -0.52;
        reading[3].left.load_fraction = 0.1;
        let tick = c.tick(0.0, &reading);
        assert!((tick.g[3] - 1.4).abs() < 1e-12);
        assert_eq!(tick.g[0], 1.0);
        assert_eq!(tick.g_held, [false, false, false, true, false], "the raise starts a hold");
    }
}
