//! The immutable model of a scenario: every derived quantity the step needs, computed once.

use aquamilr_control::{
    CableGeometry, CompliancePolicy, ControlError, ControllerConfig, FeedbackParams, GoalClamp, PolicyForm,
    Serpenoid,
};

use crate::error::SimError;
use crate::fluid::{SegmentFluid, immersed_depth_m};
use crate::hull::{SegmentHull, hulls};
use crate::lattice::post_centres;
use crate::scenario::{Policy, SEGMENT_COUNT, Scenario};
use crate::servo::ServoModel;

/// One rigid segment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentModel {
    /// Pin-to-pin length, m.
    pub length_m: f64,
    /// Dry mass, kg.
    pub mass_kg: f64,
    /// Dry moment of inertia about the centre (a uniform rectangle), kg m^2.
    pub inertia_kg_m2: f64,
    /// Its water.
    pub fluid: SegmentFluid,
}

/// A scenario made ready to simulate.
#[derive(Clone, Debug)]
pub struct Model {
    /// The scenario it was built from, fully resolved.
    pub scenario: Scenario,
    /// The controller every trial runs.
    pub controller: ControllerConfig,
    /// Cable geometry, m.
    pub geometry: CableGeometry,
    /// Segments 0 (head) to 5.
    pub segments: [SegmentModel; SEGMENT_COUNT],
    /// The collision outline of every segment: a continuous sleeve (see [`SegmentHull`]).
    pub hull: [SegmentHull; SEGMENT_COUNT],
    /// Mechanical range of each joint, +- rad.
    pub joint_range_rad: f64,
    /// The servos.
    pub servo: ServoModel,
    /// Post centres, m (sorted by row then x for a grid; as given for a list).
    pub posts_m: Vec<[f64; 2]>,
    /// Physics steps per control tick.
    pub steps_per_tick: usize,
    /// Jam window in control ticks.
    pub jam_window_ticks: usize,
    /// Weight of the newest step in the low-passed axial acceleration of the added-mass
    /// correction, `1 - exp(-dt / sim.added_mass_filter_s)` (1: unfiltered).
    pub added_mass_blend: f64,
}

impl Model {
    /// Builds the model of a validated scenario.
    pub fn new(scenario: &Scenario) -> Result<Self, SimError> {
        scenario.validate()?;
        let geometry = scenario.cable_geometry();
        let controller = controller_config(scenario);

        let fluid = &scenario.fluid;
        let body = &scenario.body;
        let depth = immersed_depth_m(body.width_m, fluid.immersed_fraction);
        let radius = body.width_m / 2.0;
        let added_per_length =
            fluid.density_kg_m3 * std::f64::consts::PI * radius * radius * fluid.immersed_fraction;
        let segments = std::array::from_fn(|k| {
            let length = body.segment_length_m[k];
            let mass = body.segment_mass_kg[k];
            SegmentModel {
                length_m: length,
                mass_kg: mass,
                inertia_kg_m2: mass * (length * length + body.width_m * body.width_m) / 12.0,
                fluid: SegmentFluid {
                    length_m: length,
                    normal_drag_kg_m2: 0.5 * fluid.density_kg_m3 * fluid.drag_normal * depth,
                    axial_drag_kg_m2: 0.5 * fluid.density_kg_m3 * fluid.drag_axial * depth,
                    lateral_added_mass_kg: fluid.added_mass_lateral * added_per_length * length,
                    axial_added_mass_kg: fluid.added_mass_axial * added_per_length * length,
                },
            }
        });

        let servo = &scenario.servo;
        let pulley_radius_m = servo.pulley_radius_mm * 1e-3;
        let servo = ServoModel {
            stall_torque_nm: servo.stall_torque_nm,
            pulley_radius_m,
            no_load_speed_m_s: servo.no_load_speed_rpm * std::f64::consts::TAU / 60.0 * pulley_radius_m,
            saturation_error_m: servo.saturation_error_deg.to_radians() * pulley_radius_m,
            backdrive_torque_nm: servo.backdrive_torque_nm,
            cable_stiffness_n_per_m: scenario.cable.stiffness_n_per_mm * 1e3,
            cable_damping_n_s_per_m: scenario.cable.damping_n_s_per_m,
            overload_time_s: servo.overload_time_s,
        };
        let window_s = scenario.trial.jam_window_periods / scenario.gait.temporal_freq_hz;
        Ok(Self {
            scenario: scenario.clone(),
            controller,
            geometry,
            segments,
            hull: hulls(&scenario.body.segment_length_m, scenario.body.width_m),
            joint_range_rad: scenario.body.joint_range_deg.to_radians(),
            servo,
            posts_m: post_centres(&scenario.lattice)?,
            steps_per_tick: scenario.steps_per_tick(),
            jam_window_ticks: (window_s * scenario.control.rate_hz).ceil() as usize,
            added_mass_blend: if scenario.sim.added_mass_filter_s > 0.0 {
                1.0 - (-scenario.sim.dt_s / scenario.sim.added_mass_filter_s).exp()
            } else {
                1.0
            },
        })
    }

    /// Segment lengths, head first, m.
    pub fn segment_lengths_m(&self) -> [f64; SEGMENT_COUNT] {
        std::array::from_fn(|k| self.segments[k].length_m)
    }

    /// Whole body length, m.
    pub fn body_length_m(&self) -> f64 {
        self.segments.iter().map(|s| s.length_m).sum()
    }

    /// Control period, s.
    pub fn tick_s(&self) -> f64 {
        1.0 / self.scenario.control.rate_hz
    }

    /// Physics step, s.
    pub fn dt_s(&self) -> f64 {
        self.scenario.sim.dt_s
    }

    /// Post radius, m.
    pub fn post_radius_m(&self) -> f64 {
        self.scenario.lattice.post_diameter_m / 2.0
    }

    /// Whether a point lies inside the lattice region.
    pub fn in_region(&self, x_m: f64, y_m: f64) -> bool {
        let [width, height] = self.scenario.lattice.region_m;
        (0.0..=width).contains(&x_m) && (0.0..=height).contains(&y_m)
    }
}

/// The controller a scenario describes (eq. 1 gait, eq. 2-3 policy, eq. 4 feedback).
pub fn controller_config(scenario: &Scenario) -> ControllerConfig {
    let geometry = scenario.cable_geometry();
    let gait = Serpenoid {
        amplitude_rad: scenario.gait.amplitude_deg.to_radians(),
        spatial_freq: scenario.gait.spatial_freq,
        temporal_freq_hz: scenario.gait.temporal_freq_hz,
    };
    let compliance = &scenario.compliance;
    let feedback = compliance.feedback.then(|| feedback_params(scenario));
    ControllerConfig {
        gait,
        policy: CompliancePolicy {
            geometry,
            slack_m_per_rad: compliance.slack_mm_per_deg * 1e-3 * 180.0 / std::f64::consts::PI,
            form: match compliance.policy {
                Policy::AsRun => PolicyForm::AsRun,
                Policy::AsPrinted => PolicyForm::AsPrinted,
            },
        },
        g: compliance.g.per_joint(),
        feedback,
        joint_range_rad: scenario.body.joint_range_deg.to_radians(),
        goal_clamp: scenario.control.goal_clamp.as_ref().map(|clamp| GoalClamp {
            angle_rad: clamp.angle_deg.to_radians(),
            extra_slack_m: clamp.extra_slack_mm * 1e-3,
        }),
    }
}

/// Eq. 4's constants as the scenario sets them (used only with `compliance.feedback`).
pub fn feedback_params(scenario: &Scenario) -> FeedbackParams {
    let compliance = &scenario.compliance;
    FeedbackParams {
        thresholds: compliance.thresholds.clone(),
        step: compliance.step,
        hold_ticks: (compliance.hold_s * scenario.control.rate_hz).round() as u32,
    }
}

/// A controller parameter's error under the scenario key it comes from (`thresholds[1]` is
/// `compliance.thresholds[1]`), its value in the scenario's unit.
pub fn controller_error(error: ControlError) -> SimError {
    let ControlError::OutOfRange { field, value, allowed } = error;
    let (name, index) = field.split_at(field.find('[').unwrap_or(field.len()));
    let (key, value) = match name {
        "thresholds" => ("compliance.thresholds", value),
        "step" => ("compliance.step", value),
        "g" => ("compliance.g", value),
        "amplitude_rad" => ("gait.amplitude_deg", value.to_degrees()),
        "spatial_freq" => ("gait.spatial_freq", value),
        "temporal_freq_hz" => ("gait.temporal_freq_hz", value),
        "joint_range_rad" => ("body.joint_range_deg", value.to_degrees()),
        "goal_clamp_angle_rad" => ("control.goal_clamp.angle_deg", value.to_degrees()),
        "goal_clamp_extra_slack_m" => ("control.goal_clamp.extra_slack_mm", value * 1e3),
        "slack_m_per_rad" => ("compliance.slack_mm_per_deg", value * std::f64::consts::PI / 180.0 * 1e3),
        "lc_m" => ("cable.lc_mm", value * 1e3),
        "lj_m" => ("cable.lj_mm", value * 1e3),
        other => (other, value),
    };
    SimError::scenario(format!("{key}{index}"), format!("{value} is out of range: allowed {allowed}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_model_has_the_documented_estimates() {
        let model = Model::new(&Scenario::default()).unwrap();
        assert_eq!(model.posts_m.len(), 85);
        assert!((model.body_length_m() - 0.66).abs() < 1e-12);
        let dry: f64 = model.segments.iter().map(|s| s.mass_kg).sum();
        let added: f64 = model.segments.iter().map(|s| s.fluid.lateral_added_mass_kg).sum();
        assert!((dry - 1.2).abs() < 1e-12);
        // rho pi r^2 / 2 over 0.66 m: 1000 pi 0.034^2 0.5 0.66 = 1.199 kg, about the body's mass.
        assert!((added - 1.198_4).abs() < 1e-3, "{added}");
        assert_eq!(model.steps_per_tick, 10);
        // 2 periods of 20 s at 20 Hz.
        assert_eq!(model.jam_window_ticks, 800);
    }
}
