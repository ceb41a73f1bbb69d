//! `run.json`: what a robot run ran and on what, how it ended, and how the servos' replies
//! went. `aquamilr hardware run` writes it, `aquamilr view` and `aquamilr calibrate` read it,
//! through these types.

use std::path::Path;

use aquamilr_control::Overrun;
use aquamilr_control::dynamixel::{ReplyTally, RobotConfig};
use aquamilr_sim::{Scenario, ValidScenario};
use serde::{Deserialize, Serialize};

use crate::error::IoError;
use crate::trial_output::{read_typed, validate_stored};

/// Whether the servos were driven.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunMode {
    /// Every check and configuration write, torque left off, no goal written.
    DryRun,
    /// The servos ran the controller.
    Live,
}

/// How the run ended.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum RunEnd {
    /// It ran for its whole duration.
    Completed,
    /// It was stopped (Ctrl-C, SIGTERM) before the tick `tick`.
    Stopped {
        /// The first tick that did not run.
        tick: u64,
    },
    /// The robot faulted (and shut down).
    Faulted {
        /// The tick of the fault.
        tick: u64,
        /// Its time, s.
        t_s: f64,
        /// The fault, in words.
        cause: String,
        /// Whether a servo tripped its overload shutdown (Hardware Error Status, overload bit):
        /// the robot's motor failure.
        #[serde(default)]
        overload: bool,
        /// Why it stopped, as the run reported it (a servo that went silent is named first).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        reason: Option<String>,
    },
    /// The log could not be written, so the run was stopped.
    LogFailed {
        /// The tick whose record failed.
        tick: u64,
        /// Why.
        error: String,
        /// Why it stopped, as the run reported it.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        reason: Option<String>,
    },
}

impl RunEnd {
    /// How long the run ran before it stopped short, s, if it did (stopped, or faulted on
    /// anything but an overload, or the log failed); `None` for a run that ran its course (a
    /// motor failure is an outcome of the trial, not a cut).
    pub fn cut_at_s(&self, ticks_run: u64, rate_hz: f64) -> Option<f64> {
        match self {
            RunEnd::Completed => None,
            RunEnd::Faulted { overload: true, .. } => None,
            RunEnd::Faulted { t_s, .. } => Some(*t_s),
            RunEnd::Stopped { .. } | RunEnd::LogFailed { .. } => Some(ticks_run as f64 / rate_hz),
        }
    }

    /// Whether the run ended on a servo's overload shutdown.
    pub fn overload(&self) -> bool {
        matches!(self, RunEnd::Faulted { overload: true, .. })
    }
}

/// A tick that overran its deadline.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OverrunRecord {
    /// The late tick.
    pub tick: u64,
    /// How late it finished, s.
    pub overrun_s: f64,
    /// Scheduled ticks skipped after it.
    pub skipped_ticks: u64,
}

impl From<&Overrun> for OverrunRecord {
    fn from(overrun: &Overrun) -> Self {
        Self { tick: overrun.tick, overrun_s: overrun.overrun_s, skipped_ticks: overrun.skipped_ticks }
    }
}

/// One servo's replies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ServoReplyCounts {
    /// Its ID.
    pub id: u8,
    /// Replies that arrived intact.
    pub intact: u64,
    /// Replies that arrived corrupt.
    pub corrupt: u64,
    /// Exchanges with no reply before the deadline.
    pub no_reply: u64,
}

/// Every servo's replies, sorted by ID, and their sum.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReplySummary {
    /// Intact replies, all servos.
    pub intact: u64,
    /// Corrupt replies, all servos.
    pub corrupt: u64,
    /// Missing replies, all servos.
    pub no_reply: u64,
    /// Corrupt over intact and corrupt.
    pub corrupt_fraction: f64,
    /// Per servo, sorted by ID.
    pub servos: Vec<ServoReplyCounts>,
}

impl ReplySummary {
    /// The summary of `tally`.
    pub fn of(tally: &ReplyTally) -> Self {
        let total = tally.total();
        Self {
            intact: total.intact,
            corrupt: total.corrupt,
            no_reply: total.no_reply,
            corrupt_fraction: total.corrupt_fraction(),
            servos: tally
                .servos()
                .iter()
                .map(|servo| ServoReplyCounts {
                    id: servo.id,
                    intact: servo.replies.intact,
                    corrupt: servo.replies.corrupt,
                    no_reply: servo.replies.no_reply,
                })
                .collect(),
        }
    }
}

/// The replies of start-up and of the run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunReplies {
    /// During start-up.
    pub start_up: ReplySummary,
    /// During the run, to its end or its fault.
    pub run: ReplySummary,
}

/// `run.json` (fields in the file's order). `aquamilr hardware run` writes every field; a log
/// made by other means (a lab's own script) needs only `mode`, `outcome` and `scenario`, the
/// rest then read as: version unknown, no planned duration (0: not cut short), no overrun, no
/// reply counted, the robot file's defaults, no tick, no torque confirmed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunFile {
    /// The aquamilr version that ran it.
    #[serde(default)]
    pub aquamilr_version: String,
    /// The run's planned duration, s.
    #[serde(default)]
    pub duration_s: f64,
    /// Live or dry run.
    pub mode: RunMode,
    /// How it ended.
    pub outcome: RunEnd,
    /// Ticks that overran their deadline.
    #[serde(default)]
    pub overruns: Vec<OverrunRecord>,
    /// How the servos' replies went.
    #[serde(default)]
    pub replies: RunReplies,
    /// The robot file it ran with.
    #[serde(default)]
    pub robot: RobotConfig,
    /// The scenario it ran, resolved.
    pub scenario: Scenario,
    /// Ticks run and logged.
    #[serde(default)]
    pub ticks_run: u64,
    /// Servos whose torque was read back off at the end.
    #[serde(default)]
    pub torque_confirmed_off: Vec<u8>,
    /// Servos whose torque could not be confirmed off.
    #[serde(default)]
    pub torque_unconfirmed: Vec<u8>,
}

impl RunFile {
    /// Pretty JSON with a final newline.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a run file always serializes") + "\n"
    }

    /// Reads `run.json` at `path`, naming the field of any problem.
    pub fn read(path: &Path) -> Result<Self, IoError> {
        read_typed(path)
    }

    /// Its scenario, checked again.
    pub fn valid_scenario(&self, path: &Path) -> Result<ValidScenario, IoError> {
        validate_stored(&self.scenario, path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_ending_reads_back_as_written() {
        let endings = [
            RunEnd::Completed,
            RunEnd::Stopped { tick: 7 },
            RunEnd::Faulted {
                tick: 70,
                t_s: 3.5,
                cause: "hardware error on servo 9: overload (0x20)".into(),
                overload: true,
                reason: None,
            },
            RunEnd::LogFailed { tick: 3, error: "disk full".into(), reason: Some("the log failed".into()) },
        ];
        for ending in endings {
            let text = serde_json::to_string(&ending).unwrap();
            assert_eq!(serde_json::from_str::<RunEnd>(&text).unwrap(), ending, "{text}");
        }
        assert_eq!(serde_json::to_string(&RunEnd::Completed).unwrap(), r#"{"kind":"completed"}"#);
        // A bus fault cuts the run; an overload is the trial's motor failure.
        let bus =
            RunEnd::Faulted { tick: 70, t_s: 3.5, cause: "missed".into(), overload: false, reason: None };
        assert_eq!(bus.cut_at_s(70, 20.0), Some(3.5));
        let overload =
            RunEnd::Faulted { tick: 70, t_s: 3.5, cause: "x".into(), overload: true, reason: None };
        assert_eq!((overload.cut_at_s(70, 20.0), overload.overload()), (None, true));
        assert_eq!(RunEnd::Stopped { tick: 100 }.cut_at_s(100, 20.0), Some(5.0));
    }
}
