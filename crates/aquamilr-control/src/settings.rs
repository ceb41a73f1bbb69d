//! The controller's settings as plain data, the way a scenario file holds them (`gait.*`,
//! `compliance.*`, `control.*`, `cable.*`, and `body.joint_range_deg`), with the paper's or the
//! lab code's values as defaults, unknown fields refused, and each key's range declared on its
//! field. [`ControllerSettings::compile`] validates them, once, into the [`ControllerConfig`]
//! the controller trusts; every error names the dotted scenario key and the allowed range.

use std::borrow::Cow;

use aquamilr_keys::{Key, KeyError};
use schemars::{JsonSchema, Schema, SchemaGenerator, json_schema};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::actuator::LoadSignal;
use crate::cable::{CableGeometry, CablePair, Side};
use crate::controller::ControllerConfig;
use crate::feedback::FeedbackParams;
use crate::gait::{JOINT_COUNT, Serpenoid};
use crate::policy::{CompliancePolicy, Policy};

/// The joints' mechanical range, +- deg: the largest on which eq. 2's cable length and the
/// angle correspond one to one (eq. 2 stops being monotonic at 84 deg for the lab's geometry);
/// the lab code clamps its goals to +-90 deg less a margin.
pub const JOINT_RANGE_DEG: f64 = 80.0;

/// `gait.*`: the serpenoid template (eq. 1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
#[schemars(extend("x-never-free" = "A, xi and omega are what the experiments vary, never fitted"))]
pub struct Gait {
    /// A, deg (paper: 55); at most `body.joint_range_deg`.
    #[schemars(extend("x-unit" = "deg", "x-symbol" = "A", "x-quantity" = "amplitude"))]
    pub amplitude_deg: f64,
    /// xi, waves along the body (paper: 0.6).
    #[schemars(extend("x-range" = "(0, 5]", "x-symbol" = "xi", "x-quantity" = "spatial frequency"))]
    pub spatial_freq: f64,
    /// omega, Hz (paper: 0.05 for the G sweep).
    #[schemars(extend(
        "x-range" = "(0, 5]",
        "x-unit" = "Hz",
        "x-symbol" = "omega",
        "x-quantity" = "temporal frequency"
    ))]
    pub temporal_freq_hz: f64,
}

impl Default for Gait {
    fn default() -> Self {
        Self { amplitude_deg: 55.0, spatial_freq: 0.6, temporal_freq_hz: 0.05 }
    }
}

/// G of every joint: one number for all, or one per joint (joint 1 first).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointG {
    /// The same G on every joint.
    Uniform(f64),
    /// G of joints 1..=5.
    PerJoint([f64; JOINT_COUNT]),
}

impl JointG {
    /// G of joints 1..=5.
    pub fn per_joint(&self) -> [f64; JOINT_COUNT] {
        match *self {
            JointG::Uniform(g) => [g; JOINT_COUNT],
            JointG::PerJoint(g) => g,
        }
    }
}

impl Serialize for JointG {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self {
            JointG::Uniform(g) => g.serialize(serializer),
            JointG::PerJoint(g) => g.serialize(serializer),
        }
    }
}

impl<'de> Deserialize<'de> for JointG {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let value = serde_json::Value::deserialize(deserializer)?;
        let expected = "expected a number or a list of 5 numbers (joints 1..5)";
        match &value {
            serde_json::Value::Number(n) => Ok(JointG::Uniform(n.as_f64().unwrap_or(f64::NAN))),
            serde_json::Value::Array(items) if items.len() == JOINT_COUNT => {
                let mut g = [0.0; JOINT_COUNT];
                for (slot, item) in g.iter_mut().zip(items) {
                    *slot = item.as_f64().ok_or_else(|| serde::de::Error::custom(expected))?;
                }
                Ok(JointG::PerJoint(g))
            }
            _ => Err(serde::de::Error::custom(format!("{expected}, got {value}"))),
        }
    }
}

impl JsonSchema for JointG {
    fn schema_name() -> Cow<'static, str> {
        "JointG".into()
    }

    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({
            "description": "One G for every joint, or a list of 5 (joint 1 first).",
            "anyOf": [
                {"type": "number"},
                {"type": "array", "items": {"type": "number"}, "minItems": JOINT_COUNT, "maxItems": JOINT_COUNT}
            ]
        })
    }
}

/// `compliance.*`: the compliance policy (eq. 3) and the feedback controller (eq. 4).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
#[schemars(extend("x-never-free" = "G and the controller are what the experiments vary, never fitted"))]
pub struct Compliance {
    /// G: fixed, and the base G of the feedback controller.
    #[schemars(extend("x-range" = "[0, 10]", "x-symbol" = "G"))]
    pub g: JointG,
    /// Run the torque-feedback controller (eq. 4).
    #[schemars(extend("x-quantity" = "feedback controller"))]
    pub feedback: bool,
    /// Load thresholds, fractions of stall torque, ascending, each in (0, 1], 1 to 10 of them
    /// (paper: 0.3, 0.5, 0.7); checked even with the feedback off.
    pub thresholds: Vec<f64>,
    /// G added per threshold reached (paper: 0.2).
    #[schemars(extend("x-range" = "[0, 5]"))]
    pub step: f64,
    /// How long a raised G is held, s (paper: 0.5).
    #[schemars(extend("x-range" = "[0, 60]", "x-unit" = "s"))]
    pub hold_s: f64,
    /// l0, mm of slack per degree (paper: 0.73).
    #[schemars(extend("x-range" = "(0, 10]", "x-unit" = "mm/deg"))]
    pub slack_mm_per_deg: f64,
    /// The register the feedback controller reads as the load (lab script: Present Load).
    pub load_signal: LoadSignal,
    /// The form of eq. 3 (default: as the robot ran it; they differ only above G = 1).
    pub policy: Policy,
}

impl Default for Compliance {
    fn default() -> Self {
        Self {
            g: JointG::Uniform(1.0),
            feedback: false,
            thresholds: vec![0.3, 0.5, 0.7],
            step: 0.2,
            hold_s: 0.5,
            slack_mm_per_deg: 0.73,
            load_signal: LoadSignal::PresentLoad,
            policy: Policy::AsRun,
        }
    }
}

/// `control.*`: the control loop.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
#[schemars(extend("x-never-free" = "the control loop is the lab code's, not a physical unknown"))]
pub struct Control {
    /// Control rate, Hz (lab code: 20). At least 1 Hz (a slower loop is not a controller, and
    /// each tick's physics steps grow as 1/rate); with `trial.max_time_s` at most 100,000 ticks
    /// a trial (the simulator's cost rule).
    #[schemars(extend("x-range" = "[1, 1000]", "x-unit" = "Hz"))]
    pub rate_hz: f64,
    /// Where goals are clamped, if not at the cable lengths of `body.joint_range_deg` (absent:
    /// there): `{}` is the lab script's clamp.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub goal_clamp: Option<GoalClampSettings>,
}

impl Default for Control {
    fn default() -> Self {
        Self { rate_hz: 20.0, goal_clamp: None }
    }
}

/// `control.goal_clamp.*`: goals clamped to the cable lengths at `+-angle_deg` of joint angle,
/// both bounds `extra_slack_mm` longer. Absent (the default), goals are clamped at the cable
/// lengths of `body.joint_range_deg`, with no extra slack.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct GoalClampSettings {
    /// With `control.goal_clamp` given (absent: no such clamp, goals end at the cable lengths of
    /// `body.joint_range_deg`), the joint angle whose cable lengths bound the goals, +- deg
    /// (lab code: 90). Below 180 deg less the bend where eq. 2 stops being monotonic (96 deg
    /// for the lab's geometry), where the shorter cable still has a length.
    #[schemars(extend("x-unit" = "deg"))]
    pub angle_deg: f64,
    /// With `control.goal_clamp` given, cable paid out beyond both bounds of the clamp, mm (lab
    /// code: 500 ticks of 2 pi 4.76 mm / 4096 = 3.651 mm).
    #[schemars(extend("x-range" = "[0, 100]", "x-unit" = "mm"))]
    pub extra_slack_mm: f64,
}

impl Default for GoalClampSettings {
    fn default() -> Self {
        Self { angle_deg: 90.0, extra_slack_mm: 3.651 }
    }
}

/// `cable.*`: the geometry of fig. 2A (eq. 2), and the cable's own elasticity (which only the
/// simulator uses).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct Cable {
    /// Lc, lateral offset of a cable anchor, mm (lab code: 21.95).
    #[schemars(extend(
        "x-range" = "(0, 200)",
        "x-unit" = "mm",
        "x-never-free" = "the cable geometry is the lab code's, and with l0 it sets how far a G lets the joint go"
    ))]
    pub lc_mm: f64,
    /// Lj, axial offset of a cable anchor from the pin, mm (lab code: 24.38).
    #[schemars(extend(
        "x-range" = "(0, 200)",
        "x-unit" = "mm",
        "x-never-free" = "the cable geometry is the lab code's, and with l0 it sets how far a G lets the joint go"
    ))]
    pub lj_mm: f64,
    /// Stiffness of one cable run with what it pulls on, N/mm (estimate: a low-stretch braid
    /// stretches 3-5 % at its break load; 0.05 m of it near the servo's 294 N stall tension then
    /// gives ~3 mm, i.e. ~100 N/mm; range 50-300 N/mm, a judgement). The paper calls the cables
    /// non-elastic: 0.3 mm at 30 N is that.
    #[schemars(extend("x-range" = "(0, 100000]", "x-unit" = "N/mm"))]
    pub stiffness_n_per_mm: f64,
    /// Damping of a cable's stretch, N s/m (estimate: a polymer loss factor of ~0.05 on the
    /// joint's cable mode).
    #[schemars(extend("x-range" = "[0, 100000]", "x-unit" = "N s/m"))]
    pub damping_n_s_per_m: f64,
    /// Slack of every cable before it carries load, mm: the free play of its knots, its wrap on
    /// the pulley and the PLA's creep (0: none). A joint held by both cables then has a free
    /// play of `+- slack / lever` (lever ~22 mm: +-2.6 deg a mm). No measurement of the robot
    /// exists; 0-5 mm is the defended range, a judgement (docs/mechanisms.md).
    #[schemars(extend("x-range" = "[0, 20]", "x-unit" = "mm"))]
    pub slack_mm: f64,
}

impl Default for Cable {
    fn default() -> Self {
        let geometry = CableGeometry::default();
        Self {
            lc_mm: geometry.lc_m * 1e3,
            lj_mm: geometry.lj_m * 1e3,
            stiffness_n_per_mm: 100.0,
            damping_n_s_per_m: 20.0,
            slack_mm: 0.0,
        }
    }
}

impl Cable {
    /// The cable geometry in metres.
    pub fn geometry(&self) -> CableGeometry {
        CableGeometry::new(self.lc_mm * 1e-3, self.lj_mm * 1e-3)
    }
}

/// Everything the controller is built from, as a scenario holds it.
#[derive(Clone, Debug, PartialEq)]
pub struct ControllerSettings {
    /// `gait.*`.
    pub gait: Gait,
    /// `compliance.*`.
    pub compliance: Compliance,
    /// `control.*`.
    pub control: Control,
    /// `cable.*`.
    pub cable: Cable,
    /// `body.joint_range_deg`: the joints' mechanical range, +- deg.
    pub joint_range_deg: f64,
}

impl Default for ControllerSettings {
    fn default() -> Self {
        Self {
            gait: Gait::default(),
            compliance: Compliance::default(),
            control: Control::default(),
            cable: Cable::default(),
            joint_range_deg: JOINT_RANGE_DEG,
        }
    }
}

fn key(text: &str) -> Key {
    Key::parse(text).expect("a settings key")
}

fn out_of_range(key: impl Into<String>, value: f64, allowed: impl std::fmt::Display) -> KeyError {
    KeyError::new(key, format!("{value} is out of range: allowed {allowed}"))
}

/// Eq. 4's thresholds: 1 to 10, ascending, each in (0, 1] of stall torque.
fn check_thresholds(thresholds: &[f64]) -> Result<(), KeyError> {
    let count = thresholds.len();
    if !(1..=10).contains(&count) {
        return Err(out_of_range("compliance.thresholds", count as f64, "1 to 10 thresholds"));
    }
    let mut previous = 0.0;
    for (k, &threshold) in thresholds.iter().enumerate() {
        if !(threshold.is_finite() && threshold > previous && threshold <= 1.0) {
            return Err(out_of_range(
                format!("compliance.thresholds[{k}]"),
                threshold,
                "ascending, each in (0, 1] of stall torque",
            ));
        }
        previous = threshold;
    }
    Ok(())
}

impl Default for ControllerConfig {
    /// The paper's controller: its settings' defaults, compiled.
    fn default() -> Self {
        ControllerSettings::default().compile().expect("the paper's settings are valid")
    }
}

impl ControllerSettings {
    /// Checks every setting, once, and compiles the controller's configuration: the gait in
    /// radians, the policy in metres, eq. 4's hold in ticks, the goal range the joints allow.
    pub fn compile(&self) -> Result<ControllerConfig, KeyError> {
        aquamilr_keys::check(&self.gait, &key("gait"))?;
        aquamilr_keys::check(&self.compliance, &key("compliance"))?;
        aquamilr_keys::check(&self.control, &key("control"))?;
        aquamilr_keys::check(&self.cable, &key("cable"))?;
        let geometry = self.cable.geometry();
        let limit_deg = geometry.monotonic_limit_rad().to_degrees();
        let range_deg = self.joint_range_deg;
        if !(range_deg.is_finite() && range_deg > 0.0 && range_deg < limit_deg) {
            return Err(out_of_range(
                "body.joint_range_deg",
                range_deg,
                format!("(0, {limit_deg:.2}) deg, below the bend where eq. 2 stops being monotonic"),
            ));
        }
        let amplitude_deg = self.gait.amplitude_deg;
        if !(amplitude_deg.is_finite() && amplitude_deg > 0.0 && amplitude_deg <= range_deg) {
            return Err(out_of_range(
                "gait.amplitude_deg",
                amplitude_deg,
                format!("(0, {range_deg}] deg (body.joint_range_deg)"),
            ));
        }
        // Checked even with the feedback off, so a file is refused for them whatever the switch.
        let compliance = &self.compliance;
        check_thresholds(&compliance.thresholds)?;
        let rate_hz = self.control.rate_hz;
        let feedback = compliance.feedback.then(|| FeedbackParams {
            thresholds: compliance.thresholds.clone(),
            step: compliance.step,
            hold_ticks: (compliance.hold_s * rate_hz).round() as u32,
        });
        let joint_range_rad = range_deg.to_radians();
        let (clamp_rad, extra_m) = match &self.control.goal_clamp {
            None => (joint_range_rad, 0.0),
            Some(clamp) => {
                let shortest_deg = 180.0 - limit_deg;
                let angle_deg = clamp.angle_deg;
                if !(angle_deg.is_finite() && angle_deg > 0.0 && angle_deg < shortest_deg) {
                    return Err(out_of_range(
                        "control.goal_clamp.angle_deg",
                        angle_deg,
                        format!("(0, {shortest_deg:.2}) deg, where the shorter cable still has a length"),
                    ));
                }
                (angle_deg.to_radians(), clamp.extra_slack_mm * 1e-3)
            }
        };
        Ok(ControllerConfig {
            gait: Serpenoid {
                amplitude_rad: amplitude_deg.to_radians(),
                spatial_freq: self.gait.spatial_freq,
                temporal_freq_hz: self.gait.temporal_freq_hz,
            },
            policy: CompliancePolicy {
                geometry,
                slack_m_per_rad: compliance.slack_mm_per_deg * 1e-3 * 180.0 / std::f64::consts::PI,
                form: compliance.policy,
            },
            g: compliance.g.per_joint(),
            feedback,
            joint_range_rad,
            goal_range_m: CablePair {
                left: (
                    geometry.length_m(Side::Left, -clamp_rad) + extra_m,
                    geometry.length_m(Side::Left, clamp_rad) + extra_m,
                ),
                right: (
                    geometry.length_m(Side::Right, clamp_rad) + extra_m,
                    geometry.length_m(Side::Right, -clamp_rad) + extra_m,
                ),
            },
            rate_hz,
            load_signal: compliance.load_signal,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn error_of(settings: ControllerSettings) -> KeyError {
        settings.compile().expect_err("refused")
    }

    #[test]
    fn the_paper_settings_compile_to_the_paper_controller() {
        let config = ControllerSettings::default().compile().unwrap();
        assert!((config.gait.amplitude_rad - 55f64.to_radians()).abs() < 1e-15);
        assert_eq!(config.g, [1.0; JOINT_COUNT]);
        assert_eq!(config.feedback, None);
        let with_feedback = ControllerSettings {
            compliance: Compliance { feedback: true, ..Compliance::default() },
            ..ControllerSettings::default()
        };
        // 0.5 s at 20 Hz.
        assert_eq!(with_feedback.compile().unwrap().feedback.unwrap().hold_ticks, 10);
    }

    #[test]
    fn a_goal_clamp_bounds_the_goals_at_its_angle_plus_its_slack() {
        // The lab's clamp: +-90 deg, 3.651 mm longer. Hand values with 2 R = 65.6106 mm and
        // atan(Lc/Lj) = 0.73300: L_right(90 deg) = 65.6106 cos(1.51840) = 3.4365 mm and
        // L_right(-90 deg) = 65.6106 cos(-0.05240) = 65.5205 mm.
        let settings = ControllerSettings {
            control: Control { goal_clamp: Some(GoalClampSettings::default()), ..Control::default() },
            ..ControllerSettings::default()
        };
        let config = settings.compile().unwrap();
        let (shortest, longest) = config.goal_range_m.right;
        assert!((shortest - (3.4365e-3 + 3.651e-3)).abs() < 1e-7, "{shortest}");
        assert!((longest - (65.5205e-3 + 3.651e-3)).abs() < 1e-7, "{longest}");
        assert_eq!(config.goal_range_m.left, config.goal_range_m.right, "the two cables mirror each other");
        // At G = 1 the right cable's slack branch at alpha = -A asks for more than that: clamped.
        let controller = crate::Controller::new(config);
        let goals = controller.goals_m(&[-55f64.to_radians(); JOINT_COUNT], &[1.0; JOINT_COUNT]);
        assert_eq!(goals[0].right, longest);
        // Without a clamp, the bounds are the joint range's.
        let plain = ControllerSettings::default().compile().unwrap();
        let at_80 = plain.policy.geometry.length_m(Side::Right, -80f64.to_radians());
        assert_eq!(plain.goal_range_m.right.1, at_80);
    }

    #[test]
    fn errors_name_the_scenario_key_and_the_range() {
        // (settings, key named, words the message must hold)
        let cases = [
            (
                ControllerSettings {
                    compliance: Compliance { g: JointG::Uniform(-0.5), ..Compliance::default() },
                    ..ControllerSettings::default()
                },
                "compliance.g",
                "[0, 10]",
            ),
            (
                ControllerSettings {
                    compliance: Compliance {
                        g: JointG::PerJoint([1.0, 1.0, -1.0, 1.0, 1.0]),
                        ..Compliance::default()
                    },
                    ..ControllerSettings::default()
                },
                "compliance.g[2]",
                "[0, 10]",
            ),
            (
                ControllerSettings {
                    gait: Gait { amplitude_deg: 85.0, ..Gait::default() },
                    ..ControllerSettings::default()
                },
                "gait.amplitude_deg",
                "(0, 80] deg",
            ),
            (
                ControllerSettings { joint_range_deg: 85.0, ..ControllerSettings::default() },
                "body.joint_range_deg",
                "monotonic",
            ),
            (
                ControllerSettings {
                    gait: Gait { temporal_freq_hz: 0.0, ..Gait::default() },
                    ..ControllerSettings::default()
                },
                "gait.temporal_freq_hz",
                "(0, 5] Hz",
            ),
            (
                ControllerSettings {
                    compliance: Compliance { thresholds: vec![0.5, 0.3], ..Compliance::default() },
                    ..ControllerSettings::default()
                },
                "compliance.thresholds[1]",
                "ascending",
            ),
            (
                ControllerSettings {
                    compliance: Compliance { thresholds: vec![], ..Compliance::default() },
                    ..ControllerSettings::default()
                },
                "compliance.thresholds",
                "1 to 10 thresholds",
            ),
            (
                ControllerSettings {
                    cable: Cable { lc_mm: 0.0, ..Cable::default() },
                    ..ControllerSettings::default()
                },
                "cable.lc_mm",
                "(0, 200) mm",
            ),
        ];
        let clamp = |clamp: GoalClampSettings| ControllerSettings {
            control: Control { goal_clamp: Some(clamp), ..Control::default() },
            ..ControllerSettings::default()
        };
        let cases = cases.into_iter().chain([
            (
                clamp(GoalClampSettings { angle_deg: 97.0, ..GoalClampSettings::default() }),
                "control.goal_clamp.angle_deg",
                "(0, 96.00) deg",
            ),
            (
                clamp(GoalClampSettings { extra_slack_mm: -1.0, ..GoalClampSettings::default() }),
                "control.goal_clamp.extra_slack_mm",
                "[0, 100] mm",
            ),
        ]);
        for (settings, expected_key, words) in cases {
            let error = error_of(settings);
            assert_eq!(error.key, expected_key);
            assert!(error.message.contains(words), "{error}");
        }
    }
}
