//! What a trial produces: a typed record per control tick, sent to a sink, and the result.

use aquamilr_control::{CablePair, JOINT_COUNT};
use serde::Serialize;

use crate::body::Pose2;
use crate::contacts::PostForce;
use crate::scenario::SEGMENT_COUNT;

/// How a trial ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// The head left the lattice region.
    Traversed,
    /// Net head progress over the jam window fell below the jam distance.
    Jammed,
    /// A servo was held at stall past its overload time and shut down.
    MotorFailure,
    /// The trial reached its time limit.
    Timeout,
}

impl Outcome {
    /// Every outcome, in report order.
    pub const ALL: [Outcome; 4] =
        [Outcome::Traversed, Outcome::Jammed, Outcome::MotorFailure, Outcome::Timeout];

    /// The outcome's name in files (`traversed`, `jammed`, `motor_failure`, `timeout`).
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Traversed => "traversed",
            Outcome::Jammed => "jammed",
            Outcome::MotorFailure => "motor_failure",
            Outcome::Timeout => "timeout",
        }
    }
}

/// The state of the robot and its controller at one control tick.
#[derive(Clone, Debug, PartialEq)]
pub struct TickRecord {
    /// Time, s.
    pub t_s: f64,
    /// Head segment pose (its centre: the tracked dot).
    pub head: Pose2,
    /// Every segment's pose, head first.
    pub segments: [Pose2; SEGMENT_COUNT],
    /// Suggested angle of joints 1..=5, rad.
    pub alpha_suggested_rad: [f64; JOINT_COUNT],
    /// Actual angle of joints 1..=5, rad.
    pub alpha_rad: [f64; JOINT_COUNT],
    /// G of joints 1..=5.
    pub g: [f64; JOINT_COUNT],
    /// Whether the feedback controller holds each joint's G raised this tick (eq. 4's hold).
    pub g_held: [bool; JOINT_COUNT],
    /// Commanded cable lengths, m.
    pub goal_m: [CablePair<f64>; JOINT_COUNT],
    /// Actual cable lengths (pulley position), m.
    pub cable_m: [CablePair<f64>; JOINT_COUNT],
    /// Cable tension, the solver's impulse over the servo's last averaging window divided by
    /// the window, N.
    pub tension_n: [CablePair<f64>; JOINT_COUNT],
    /// Servo shaft torque (that tension times pulley radius), N m.
    pub shaft_torque_nm: [CablePair<f64>; JOINT_COUNT],
    /// Present Load of every servo, fraction of stall torque.
    pub present_load: [CablePair<f64>; JOINT_COUNT],
    /// Present PWM of every servo, fraction of full drive.
    pub present_pwm: [CablePair<f64>; JOINT_COUNT],
    /// The load the controller read this tick (the register `compliance.load_signal` names),
    /// fraction of maximum.
    pub load: [CablePair<f64>; JOINT_COUNT],
    /// Sum of all post contact forces, mean over the last control period, N.
    pub contact_force_n: f64,
    /// The posts pressed and each one's contact force, mean over the last control period,
    /// sorted by post (their sum is `contact_force_n`).
    pub post_forces: Vec<PostForce>,
}

/// Where tick records go. The simulator never formats output; sinks do.
pub trait TickSink {
    /// Receives one tick.
    fn record(&mut self, tick: &TickRecord);
}

impl TickSink for Vec<TickRecord> {
    fn record(&mut self, tick: &TickRecord) {
        self.push(tick.clone());
    }
}

/// A sink that keeps nothing.
pub struct Discard;

impl TickSink for Discard {
    fn record(&mut self, _tick: &TickRecord) {}
}

/// A finished trial.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TrialResult {
    /// The trial seed.
    pub seed: u64,
    /// How it ended.
    pub outcome: Outcome,
    /// Head pose at the start.
    pub start: Pose2,
    /// Head pose at the end.
    pub end: Pose2,
    /// Start-to-end distance of the head, m.
    pub distance_m: f64,
    /// Trial duration, s.
    pub duration_s: f64,
    /// `distance_m / duration_s`, m/s.
    pub mean_speed_m_s: f64,
    /// Physics steps taken.
    pub steps: u64,
}
