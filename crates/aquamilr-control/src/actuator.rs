//! The robot as the controller sees it: ten cable servos it commands and reads back.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::cable::CablePair;
use crate::gait::JOINT_COUNT;

/// Which servo register the feedback controller reads as a servo's load: what
/// [`ServoReading::load_fraction`] holds (`compliance.load_signal`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum LoadSignal {
    /// Present Load (register 126), as the lab's script reads it: the firmware's estimate of
    /// the torque on the output, here the shaft torque (cable tension times pulley radius) over
    /// the register's averaging window, as a fraction of stall torque, in 0.1 % steps.
    #[serde(alias = "tension")]
    PresentLoad,
    /// Present PWM (register 124): the drive output, high under torque and also whenever the
    /// servo drives hard to keep up with a fast goal, loaded or not.
    #[serde(alias = "drive_effort")]
    PresentPwm,
}

/// What one cable servo reports each tick.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ServoReading {
    /// Length of the cable as the pulley's present position says, m.
    pub cable_length_m: f64,
    /// The servo's load register as a signed fraction of its maximum (Dynamixel Present Load /
    /// 1000); the controller uses its magnitude as `tau / T`.
    pub load_fraction: f64,
}

/// Goal length of every cable, joints 1..=5 (index 0 is joint 1), m.
pub type CableGoals = [CablePair<f64>; JOINT_COUNT];

/// Every servo's reading, joints 1..=5 (index 0 is joint 1).
pub type RobotReading = [CablePair<ServoReading>; JOINT_COUNT];

/// Ten cable servos: the simulator implements it, and so does the Dynamixel backend.
///
/// The controller only ever calls these two methods; time is passed to it, never read.
pub trait CableActuator {
    /// Why a command or a read failed.
    type Error;

    /// Reads every servo's cable length and load.
    fn read(&mut self) -> Result<RobotReading, Self::Error>;

    /// Commands every servo to the goal cable length, m.
    fn command(&mut self, goals_m: &CableGoals) -> Result<(), Self::Error>;
}
