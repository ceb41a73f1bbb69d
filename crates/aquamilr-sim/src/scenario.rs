//! The scenario: every parameter of a trial as plain data, with the paper's values (or a
//! documented estimate) as defaults, parsed from JSON with unknown keys refused and validated
//! once, with errors that name the dotted key and its allowed range.

use aquamilr_control::{CableGeometry, JOINT_COUNT};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::error::SimError;

// The number of rigid segments (the head, then one behind each joint) is the controller's.
pub use aquamilr_control::SEGMENT_COUNT;

/// A whole scenario. Every key is optional; a missing one takes its default.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scenario {
    /// A name for reports.
    pub name: String,
    /// Free text: what the scenario is for.
    #[serde(skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// The gait template (eq. 1).
    pub gait: Gait,
    /// Compliance policy and feedback controller (eqs. 3-4).
    pub compliance: Compliance,
    /// The control loop.
    pub control: Control,
    /// The body.
    pub body: Body,
    /// The cable geometry of each joint (eq. 2).
    pub cable: Cable,
    /// The cable servos.
    pub servo: Servo,
    /// The water.
    pub fluid: Fluid,
    /// The posts.
    pub lattice: Lattice,
    /// The trial protocol.
    pub trial: Trial,
    /// The integrator.
    pub sim: Sim,
}

/// `gait.*`: the serpenoid template.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Gait {
    /// A, deg (paper: 55).
    pub amplitude_deg: f64,
    /// xi, waves along the body (paper: 0.6).
    pub spatial_freq: f64,
    /// omega, Hz (paper: 0.05 for the G sweep).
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

/// Which servo register the feedback controller reads as a servo's load.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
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

/// Which form of eq. 3 the controller runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Policy {
    /// The lab's control script, as the robot ran it: the loosened cable is
    /// `L(gamma) + l0 |gamma -+ alpha|`.
    AsRun,
    /// Eq. 3 as printed in the paper: `L(min(A, gamma)) + l0 (gamma -+ alpha)`.
    AsPrinted,
}

/// `compliance.*`: the compliance policy and the feedback controller.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Compliance {
    /// G (>= 0): fixed, and the base G of the feedback controller.
    pub g: JointG,
    /// Run the torque-feedback controller (eq. 4).
    pub feedback: bool,
    /// Load thresholds, fractions of stall torque, ascending (paper: 0.3, 0.5, 0.7).
    pub thresholds: Vec<f64>,
    /// G added per threshold reached (paper: 0.2).
    pub step: f64,
    /// How long a raised G is held, s (paper: 0.5).
    pub hold_s: f64,
    /// l0, mm of slack per degree (paper: 0.73).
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
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Control {
    /// Control rate, Hz (lab code: 20).
    pub rate_hz: f64,
    /// Where goals are clamped, if not at the cable lengths of `body.joint_range_deg` (absent:
    /// there). `{}` is the lab script's clamp.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub goal_clamp: Option<GoalClampSettings>,
}

impl Default for Control {
    fn default() -> Self {
        Self { rate_hz: 20.0, goal_clamp: None }
    }
}

/// `control.goal_clamp.*`: goals clamped to the cable lengths at `±angle_deg` of joint angle,
/// both bounds `extra_slack_mm` longer.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GoalClampSettings {
    /// The joint angle whose cable lengths bound the goals, deg (lab code: 90).
    pub angle_deg: f64,
    /// Cable paid out beyond both bounds, mm (lab code: 500 ticks of 2 pi 4.76 mm / 4096 =
    /// 3.651 mm).
    pub extra_slack_mm: f64,
}

impl Default for GoalClampSettings {
    fn default() -> Self {
        Self { angle_deg: 90.0, extra_slack_mm: 3.651 }
    }
}

/// `body.*`: the six segments, head first.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Body {
    /// Pin-to-pin length of segments 0 (head) to 5, m (66 cm in all; equal split, estimate).
    pub segment_length_m: [f64; SEGMENT_COUNT],
    /// Mass of segments 0 (head) to 5, kg (estimate: 1.2 kg in all, head heavier).
    pub segment_mass_kg: [f64; SEGMENT_COUNT],
    /// Width (hull diameter), m (estimate from buoyancy: 6.8 cm).
    pub width_m: f64,
    /// Mechanical range of each joint, +- deg (below eq. 2's 84 deg monotonic limit).
    pub joint_range_deg: f64,
    /// Stiffness of the sleeve about each joint, towards straight, N m/rad (estimate).
    pub sleeve_stiffness_nm_per_rad: f64,
    /// Damping of the sleeve about each joint, N m s/rad (estimate).
    pub sleeve_damping_nms_per_rad: f64,
    /// Stiffness of the segments' mechanical stop past the joint range, N m/rad (estimate: a
    /// few degrees of give under the largest post loads).
    pub stop_stiffness_nm_per_rad: f64,
    /// Damping of the mechanical stop, N m s/rad (estimate).
    pub stop_damping_nms_per_rad: f64,
}

impl Default for Body {
    fn default() -> Self {
        Self {
            segment_length_m: [0.11; SEGMENT_COUNT],
            segment_mass_kg: [0.30, 0.18, 0.18, 0.18, 0.18, 0.18],
            width_m: 0.068,
            joint_range_deg: 80.0,
            sleeve_stiffness_nm_per_rad: 0.02,
            sleeve_damping_nms_per_rad: 0.005,
            stop_stiffness_nm_per_rad: 500.0,
            stop_damping_nms_per_rad: 2.0,
        }
    }
}

/// `cable.*`: the geometry of fig. 2A.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Cable {
    /// Lc, lateral offset of a cable anchor, mm (lab code: 21.95).
    pub lc_mm: f64,
    /// Lj, axial offset of a cable anchor from the pin, mm (lab code: 24.38).
    pub lj_mm: f64,
    /// Stiffness of one cable run with what it pulls on, N/mm (estimate: a low-stretch braid
    /// stretches 3-5 % at its break load; 0.05 m of it near the servo's 294 N stall tension then
    /// gives ~3 mm, i.e. ~100 N/mm; range 50-300 N/mm, a judgement). The paper calls the cables
    /// non-elastic: 0.3 mm at 30 N is that.
    pub stiffness_n_per_mm: f64,
    /// Damping of a cable's stretch, N s/m (estimate: a polymer loss factor of ~0.05 on the
    /// joint's cable mode).
    pub damping_n_s_per_m: f64,
}

impl Default for Cable {
    fn default() -> Self {
        let geometry = CableGeometry::default();
        Self {
            lc_mm: geometry.lc_m * 1e3,
            lj_mm: geometry.lj_m * 1e3,
            stiffness_n_per_mm: 100.0,
            damping_n_s_per_m: 20.0,
        }
    }
}

/// `servo.*`: a Dynamixel 2XL430-W250-T axis on its pulley.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Servo {
    /// Stall torque T, N m (default `aquamilr_xl430::STALL_TORQUE_NM`, the paper's 1.4).
    pub stall_torque_nm: f64,
    /// No-load speed, rpm (default `aquamilr_xl430::NO_LOAD_SPEED_RPM`, the e-manual's 57 at 11.1 V).
    pub no_load_speed_rpm: f64,
    /// Pulley radius, mm (lab code: 4096 ticks of 0.0073 mm a turn = 4.76).
    pub pulley_radius_mm: f64,
    /// Position error at which the drive saturates, deg of pulley (default P gain 640/128 and
    /// PWM limit 885: 177 ticks = 15.6 deg).
    pub saturation_error_deg: f64,
    /// Friction of the gearbox against being back-driven, at the shaft, N m: a taut cable whose
    /// servo pulls holds up to this much more than the torque-speed line before it is paid out
    /// (no XL430 measurement exists; an XL330 identification finds ~0.02 N m of Coulomb
    /// friction; range 0.02-0.1 N m, a judgement).
    pub backdrive_torque_nm: f64,
    /// Time at stall torque before the overload shutdown trips, s (estimate; not published).
    pub overload_time_s: f64,
    /// Averaging window of the Present Load and Present PWM registers and of the overload
    /// timer, s (estimate: the firmware's filter is not published; 0.05 s is the lab's control
    /// period, so each reading is the mean over the tick before it).
    pub load_window_s: f64,
}

impl Default for Servo {
    fn default() -> Self {
        Self {
            stall_torque_nm: aquamilr_xl430::STALL_TORQUE_NM,
            no_load_speed_rpm: aquamilr_xl430::NO_LOAD_SPEED_RPM,
            pulley_radius_mm: 4.76,
            saturation_error_deg: 15.6,
            backdrive_torque_nm: 0.05,
            overload_time_s: 1.0,
            load_window_s: 0.05,
        }
    }
}

/// `fluid.*`: resistive drag and added mass of the water, per segment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Fluid {
    /// Water density, kg/m^3.
    pub density_kg_m3: f64,
    /// Cross-flow drag coefficient on the immersed depth (cylinder, subcritical: 1.0-1.2).
    pub drag_normal: f64,
    /// Along-axis drag coefficient on the same reference (skin friction on the wetted
    /// perimeter, about 0.03, plus form drag of the ends and sleeve).
    pub drag_axial: f64,
    /// Sideways added-mass coefficient on rho pi r^2 times the immersed fraction (potential
    /// flow: 1).
    pub added_mass_lateral: f64,
    /// Along-axis added-mass coefficient on the same reference (prolate spheroid of aspect 10:
    /// 0.02).
    pub added_mass_axial: f64,
    /// Immersed fraction of the hull's cross-section (floating at its axis: 0.5).
    pub immersed_fraction: f64,
}

impl Default for Fluid {
    fn default() -> Self {
        Self {
            density_kg_m3: 1000.0,
            drag_normal: 1.1,
            drag_axial: 0.1,
            added_mass_lateral: 1.0,
            added_mass_axial: 0.02,
            immersed_fraction: 0.5,
        }
    }
}

/// How the posts are laid out.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Layout {
    /// A triangular grid, optionally perturbed.
    Triangular,
    /// No posts: open water.
    None,
    /// The centres in `lattice.posts` (or read from `lattice.posts_file`).
    List,
}

/// `lattice.*`: the posts and the region the robot must leave.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Lattice {
    /// Post layout.
    pub layout: Layout,
    /// Centre-to-centre distance of neighbouring posts, m (paper: 0.25).
    pub spacing_m: f64,
    /// Post diameter, m (paper: 0.09).
    pub post_diameter_m: f64,
    /// Width and height of the lattice region, m (paper: 2 x 2); its corner is the origin.
    pub region_m: [f64; 2],
    /// Largest displacement of a post from its grid point, m (random lattice; not published).
    pub perturbation_m: f64,
    /// Smallest surface-to-surface gap between posts, m.
    pub min_gap_m: f64,
    /// Seed of the perturbation: one lattice for every trial, as in the tank.
    pub seed: u64,
    /// Post centres for layout `list`, m.
    pub posts: Vec<[f64; 2]>,
    /// A CSV file of post centres (`x_m,y_m`), read into `posts` when the scenario is loaded;
    /// relative paths are relative to the scenario file.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub posts_file: Option<String>,
    /// Coulomb friction between hull and post (polyethylene sleeve on wet PVC: no data exist;
    /// cable jackets in PVC conduit give 0.35 lubricated to 0.65 dry, so 0.3 with a range of
    /// 0.1-0.65, a judgement).
    pub friction: f64,
    /// Restitution of a hull-post impact.
    pub restitution: f64,
}

impl Default for Lattice {
    fn default() -> Self {
        Self {
            layout: Layout::Triangular,
            spacing_m: 0.25,
            post_diameter_m: 0.09,
            region_m: [2.0, 2.0],
            perturbation_m: 0.0,
            min_gap_m: 0.02,
            seed: 0,
            posts: Vec::new(),
            posts_file: None,
            friction: 0.3,
            restitution: 0.1,
        }
    }
}

/// `trial.*`: the protocol.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Trial {
    /// Longest trial, s; a trial still running then ends as `timeout`.
    pub max_time_s: f64,
    /// The jam window, in gait periods.
    pub jam_window_periods: f64,
    /// Net head progress over the jam window below which the robot is `jammed`, m.
    pub jam_distance_m: f64,
    /// The body's centre starts at least this far inside the region's edge, m.
    pub start_margin_m: f64,
    /// Least distance between the start pose's hull and any post, m.
    pub start_clearance_m: f64,
    /// Random start poses tried before giving up.
    pub placement_attempts: u32,
}

impl Default for Trial {
    fn default() -> Self {
        Self {
            max_time_s: 240.0,
            jam_window_periods: 2.0,
            jam_distance_m: 0.1,
            start_margin_m: 0.35,
            start_clearance_m: 0.005,
            placement_attempts: 10_000,
        }
    }
}

/// `sim.*`: the integrator.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Sim {
    /// Physics time step, s; the control period must be a whole number of steps.
    pub dt_s: f64,
    /// rapier solver substeps per step.
    pub substeps: usize,
    /// rapier's projected Gauss-Seidel iterations per substep.
    pub solver_iterations: usize,
    /// rapier's length unit (scales its contact tolerances), m.
    pub length_unit_m: f64,
    /// Time constant of the low-pass on the axial acceleration that drives the along-axis
    /// added-mass correction, s (0: unfiltered). Numerical: it damps a step-to-step oscillation
    /// of the lagged correction in the jointed chain; 0.05 s is under 1 % of a gait period.
    pub added_mass_filter_s: f64,
}

impl Default for Sim {
    fn default() -> Self {
        Self { dt_s: 0.005, substeps: 1, solver_iterations: 4, length_unit_m: 0.1, added_mass_filter_s: 0.05 }
    }
}

/// An interval of allowed values, open or closed at each end, with its unit: it checks a value
/// and says itself the way the errors print it, e.g. `(0, 100] N m`.
#[derive(Clone, Copy, Debug)]
struct Span {
    low: f64,
    low_closed: bool,
    high: f64,
    high_closed: bool,
    unit: &'static str,
}

impl Span {
    const fn new(low: f64, low_closed: bool, high: f64, high_closed: bool, unit: &'static str) -> Self {
        Self { low, low_closed, high, high_closed, unit }
    }

    /// `(low, high]`.
    const fn open_closed(low: f64, high: f64, unit: &'static str) -> Self {
        Self::new(low, false, high, true, unit)
    }

    /// `[low, high]`.
    const fn closed(low: f64, high: f64, unit: &'static str) -> Self {
        Self::new(low, true, high, true, unit)
    }

    /// `(low, high)`.
    const fn open(low: f64, high: f64, unit: &'static str) -> Self {
        Self::new(low, false, high, false, unit)
    }

    fn contains(&self, value: f64) -> bool {
        let above = if self.low_closed { value >= self.low } else { value > self.low };
        let below = if self.high_closed { value <= self.high } else { value < self.high };
        above && below
    }
}

impl std::fmt::Display for Span {
    fn fmt(&self, formatter: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (open, close) =
            (if self.low_closed { '[' } else { '(' }, if self.high_closed { ']' } else { ')' });
        write!(formatter, "{open}{}, {}{close}", self.low, self.high)?;
        if !self.unit.is_empty() {
            write!(formatter, " {}", self.unit)?;
        }
        Ok(())
    }
}

/// Checks that `value` lies in `span`, naming `key` and the span when it does not.
fn within(key: &str, value: f64, span: Span) -> Result<(), SimError> {
    check(key, value, |v| span.contains(v), &span.to_string())
}

/// Checks `value` and names `key` and the allowed range when it fails.
fn check(key: &str, value: f64, ok: impl Fn(f64) -> bool, allowed: &str) -> Result<(), SimError> {
    if value.is_finite() && ok(value) {
        Ok(())
    } else {
        Err(SimError::scenario(key, format!("{value} is out of range: allowed {allowed}")))
    }
}

/// Sets `value` at the dotted `key` (`"gait.amplitude_deg"`) of a scenario document, creating
/// objects along the way. Unknown keys are left for [`Scenario::from_value`] to name.
pub fn set_key(
    document: &mut serde_json::Value,
    key: &str,
    value: serde_json::Value,
) -> Result<(), SimError> {
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|part| part.is_empty()) {
        return Err(SimError::scenario(
            key,
            "the key has an empty part; use a dotted path such as compliance.g",
        ));
    }
    let mut node = document;
    for (depth, part) in parts.iter().enumerate() {
        let here = parts[..depth].join(".");
        let object = node.as_object_mut().ok_or_else(|| {
            let owner = if here.is_empty() { "the scenario".to_string() } else { here.clone() };
            SimError::scenario(key, format!("{owner} is not an object, so it has no key {part}"))
        })?;
        if depth + 1 == parts.len() {
            object.insert(part.to_string(), value);
            return Ok(());
        }
        node =
            object.entry(part.to_string()).or_insert_with(|| serde_json::Value::Object(Default::default()));
    }
    Ok(())
}

impl Scenario {
    /// Parses and validates a scenario from JSON, naming the dotted key of any problem.
    pub fn from_value(value: serde_json::Value) -> Result<Self, SimError> {
        let scenario: Scenario = serde_path_to_error::deserialize(value).map_err(|error| {
            let key = error.path().to_string();
            let key = if key == "." { String::new() } else { key };
            SimError::scenario(key, error.into_inner().to_string())
        })?;
        scenario.validate()?;
        Ok(scenario)
    }

    /// The cable geometry in metres.
    pub fn cable_geometry(&self) -> CableGeometry {
        CableGeometry { lc_m: self.cable.lc_mm * 1e-3, lj_m: self.cable.lj_mm * 1e-3 }
    }

    /// Physics steps per control tick.
    pub fn steps_per_tick(&self) -> usize {
        (1.0 / (self.control.rate_hz * self.sim.dt_s)).round() as usize
    }

    /// Checks every value against its allowed range.
    pub fn validate(&self) -> Result<(), SimError> {
        let limit_deg = self.cable_geometry().monotonic_limit_rad().to_degrees();
        let positive = |v: f64| v > 0.0;
        let non_negative = |v: f64| v >= 0.0;

        for (key, value, span) in [
            ("cable.lc_mm", self.cable.lc_mm, Span::open(0.0, 200.0, "mm")),
            ("cable.lj_mm", self.cable.lj_mm, Span::open(0.0, 200.0, "mm")),
            ("cable.stiffness_n_per_mm", self.cable.stiffness_n_per_mm, Span::open_closed(0.0, 1e5, "N/mm")),
            ("cable.damping_n_s_per_m", self.cable.damping_n_s_per_m, Span::closed(0.0, 1e5, "N s/m")),
        ] {
            within(key, value, span)?;
        }

        let body = &self.body;
        let range_allowed =
            format!("(0, {limit_deg:.2}) deg, below the bend where eq. 2 stops being monotonic");
        check("body.joint_range_deg", body.joint_range_deg, |v| v > 0.0 && v < limit_deg, &range_allowed)?;
        for (k, &length) in body.segment_length_m.iter().enumerate() {
            let key = format!("body.segment_length_m[{k}]");
            within(&key, length, Span::open_closed(0.0, 1.0, "m"))?;
            let lj_m = self.cable.lj_mm * 1e-3;
            if length < 2.0 * lj_m {
                return Err(SimError::scenario(
                    key,
                    format!(
                        "{length} m is shorter than the two cable anchors need: at least 2 cable.lj_mm = {:.4} m",
                        2.0 * lj_m
                    ),
                ));
            }
        }
        for (k, &mass) in body.segment_mass_kg.iter().enumerate() {
            within(&format!("body.segment_mass_kg[{k}]"), mass, Span::open_closed(0.0, 100.0, "kg"))?;
        }
        let shortest = body.segment_length_m.iter().copied().fold(f64::INFINITY, f64::min);
        check("body.width_m", body.width_m, |v| v > 0.0 && v < shortest, "(0, shortest segment length) m")?;
        for (key, value, span) in [
            (
                "body.sleeve_stiffness_nm_per_rad",
                body.sleeve_stiffness_nm_per_rad,
                Span::closed(0.0, 10.0, "N m/rad"),
            ),
            (
                "body.sleeve_damping_nms_per_rad",
                body.sleeve_damping_nms_per_rad,
                Span::closed(0.0, 10.0, "N m s/rad"),
            ),
            (
                "body.stop_stiffness_nm_per_rad",
                body.stop_stiffness_nm_per_rad,
                Span::open_closed(0.0, 1e5, "N m/rad"),
            ),
            (
                "body.stop_damping_nms_per_rad",
                body.stop_damping_nms_per_rad,
                Span::closed(0.0, 1e4, "N m s/rad"),
            ),
        ] {
            within(key, value, span)?;
        }

        let gait = &self.gait;
        let amplitude_allowed = format!("(0, {}] deg (body.joint_range_deg)", body.joint_range_deg);
        check(
            "gait.amplitude_deg",
            gait.amplitude_deg,
            |v| v > 0.0 && v <= body.joint_range_deg,
            &amplitude_allowed,
        )?;
        for (key, value, span) in [
            ("gait.spatial_freq", gait.spatial_freq, Span::open_closed(0.0, 5.0, "")),
            ("gait.temporal_freq_hz", gait.temporal_freq_hz, Span::open_closed(0.0, 5.0, "Hz")),
        ] {
            within(key, value, span)?;
        }

        let compliance = &self.compliance;
        for (k, g) in compliance.g.per_joint().into_iter().enumerate() {
            let key = match compliance.g {
                JointG::Uniform(_) => "compliance.g".to_string(),
                JointG::PerJoint(_) => format!("compliance.g[{k}]"),
            };
            within(&key, g, Span::closed(0.0, 10.0, ""))?;
        }
        // compliance.thresholds: the controller's rule (ascending, in (0, 1]), checked below.
        for (key, value, span) in [
            ("compliance.step", compliance.step, Span::closed(0.0, 5.0, "")),
            ("compliance.hold_s", compliance.hold_s, Span::closed(0.0, 60.0, "s")),
            (
                "compliance.slack_mm_per_deg",
                compliance.slack_mm_per_deg,
                Span::open_closed(0.0, 10.0, "mm/deg"),
            ),
        ] {
            within(key, value, span)?;
        }

        for (key, value, span) in [
            ("control.rate_hz", self.control.rate_hz, Span::open_closed(0.0, 1000.0, "Hz")),
            ("sim.dt_s", self.sim.dt_s, Span::open_closed(0.0, 0.05, "s")),
        ] {
            within(key, value, span)?;
        }
        if let Some(clamp) = &self.control.goal_clamp {
            let shortest_deg = 180.0 - limit_deg;
            let allowed = format!("(0, {shortest_deg:.2}) deg, where the shorter cable still has a length");
            check(
                "control.goal_clamp.angle_deg",
                clamp.angle_deg,
                |v| v > 0.0 && v < shortest_deg,
                &allowed,
            )?;
            within(
                "control.goal_clamp.extra_slack_mm",
                clamp.extra_slack_mm,
                Span::closed(0.0, 100.0, "mm"),
            )?;
        }
        let steps = 1.0 / (self.control.rate_hz * self.sim.dt_s);
        if steps < 0.999_999 || (steps - steps.round()).abs() > 1e-6 {
            return Err(SimError::scenario(
                "sim.dt_s",
                format!(
                    "{} s does not divide the control period 1/control.rate_hz = {} s into whole steps",
                    self.sim.dt_s,
                    1.0 / self.control.rate_hz
                ),
            ));
        }
        if !(1..=64).contains(&self.sim.substeps) {
            return Err(SimError::scenario(
                "sim.substeps",
                format!("{} is out of range: allowed 1 to 64", self.sim.substeps),
            ));
        }
        if !(1..=64).contains(&self.sim.solver_iterations) {
            return Err(SimError::scenario(
                "sim.solver_iterations",
                format!("{} is out of range: allowed 1 to 64", self.sim.solver_iterations),
            ));
        }
        for (key, value, span) in [
            ("sim.added_mass_filter_s", self.sim.added_mass_filter_s, Span::closed(0.0, 10.0, "s")),
            ("sim.length_unit_m", self.sim.length_unit_m, Span::open_closed(0.0, 10.0, "m")),
        ] {
            within(key, value, span)?;
        }

        let servo = &self.servo;
        for (key, value, span) in [
            ("servo.stall_torque_nm", servo.stall_torque_nm, Span::open_closed(0.0, 100.0, "N m")),
            ("servo.no_load_speed_rpm", servo.no_load_speed_rpm, Span::open_closed(0.0, 10_000.0, "rpm")),
            ("servo.pulley_radius_mm", servo.pulley_radius_mm, Span::open_closed(0.0, 100.0, "mm")),
            ("servo.saturation_error_deg", servo.saturation_error_deg, Span::open_closed(0.0, 360.0, "deg")),
        ] {
            within(key, value, span)?;
        }
        check(
            "servo.backdrive_torque_nm",
            servo.backdrive_torque_nm,
            |v| v >= 0.0 && v < servo.stall_torque_nm,
            "[0, servo.stall_torque_nm) N m",
        )?;
        check("servo.overload_time_s", servo.overload_time_s, positive, "> 0 s")?;
        within("servo.load_window_s", servo.load_window_s, Span::open_closed(0.0, 10.0, "s"))?;
        let window_steps = servo.load_window_s / self.sim.dt_s;
        if (window_steps - window_steps.round()).abs() > 1e-6 {
            return Err(SimError::scenario(
                "servo.load_window_s",
                format!(
                    "{} s is not a whole number of physics steps of sim.dt_s = {} s",
                    servo.load_window_s, self.sim.dt_s
                ),
            ));
        }

        let fluid = &self.fluid;
        for (key, value, span) in [
            ("fluid.density_kg_m3", fluid.density_kg_m3, Span::open_closed(0.0, 20_000.0, "kg/m^3")),
            ("fluid.drag_normal", fluid.drag_normal, Span::closed(0.0, 10.0, "")),
            ("fluid.drag_axial", fluid.drag_axial, Span::closed(0.0, 10.0, "")),
            ("fluid.added_mass_lateral", fluid.added_mass_lateral, Span::closed(0.0, 10.0, "")),
        ] {
            within(key, value, span)?;
        }
        let axial_allowed = format!("[0, fluid.added_mass_lateral = {}]", fluid.added_mass_lateral);
        check(
            "fluid.added_mass_axial",
            fluid.added_mass_axial,
            |v| v >= 0.0 && v <= fluid.added_mass_lateral,
            &axial_allowed,
        )?;
        within("fluid.immersed_fraction", fluid.immersed_fraction, Span::open_closed(0.0, 1.0, ""))?;

        let lattice = &self.lattice;
        for (key, value, span) in [
            ("lattice.region_m[0]", lattice.region_m[0], Span::open_closed(0.0, 1000.0, "m")),
            ("lattice.region_m[1]", lattice.region_m[1], Span::open_closed(0.0, 1000.0, "m")),
            ("lattice.post_diameter_m", lattice.post_diameter_m, Span::open_closed(0.0, 10.0, "m")),
        ] {
            within(key, value, span)?;
        }
        check("lattice.min_gap_m", lattice.min_gap_m, non_negative, ">= 0 m")?;
        check("lattice.perturbation_m", lattice.perturbation_m, non_negative, ">= 0 m")?;
        for (key, value, span) in [
            ("lattice.friction", lattice.friction, Span::closed(0.0, 10.0, "")),
            ("lattice.restitution", lattice.restitution, Span::closed(0.0, 1.0, "")),
            ("lattice.spacing_m", lattice.spacing_m, Span::open_closed(0.0, 100.0, "m")),
        ] {
            within(key, value, span)?;
        }
        if lattice.layout == Layout::Triangular {
            let gap = lattice.spacing_m - lattice.post_diameter_m;
            if gap < lattice.min_gap_m {
                return Err(SimError::scenario(
                    "lattice.post_diameter_m",
                    format!(
                        "{} m makes neighbouring posts overlap or nearly touch: lattice.spacing_m - lattice.post_diameter_m = {gap:.4} m must be at least lattice.min_gap_m = {} m",
                        lattice.post_diameter_m, lattice.min_gap_m
                    ),
                ));
            }
        }
        if lattice.layout == Layout::List {
            if lattice.posts.is_empty() {
                return Err(SimError::scenario(
                    "lattice.posts",
                    "layout \"list\" needs at least one post centre (lattice.posts or lattice.posts_file)",
                ));
            }
            for (k, post) in lattice.posts.iter().enumerate() {
                check(&format!("lattice.posts[{k}][0]"), post[0], |_| true, "a finite number")?;
                check(&format!("lattice.posts[{k}][1]"), post[1], |_| true, "a finite number")?;
            }
            let least = lattice.post_diameter_m + lattice.min_gap_m;
            for i in 0..lattice.posts.len() {
                for j in 0..i {
                    let (a, b) = (lattice.posts[i], lattice.posts[j]);
                    let distance = (a[0] - b[0]).hypot(a[1] - b[1]);
                    if distance < least {
                        return Err(SimError::scenario(
                            format!("lattice.posts[{i}]"),
                            format!(
                                "post at ({}, {}) is {distance:.4} m from post {j} at ({}, {}): centres must be at least lattice.post_diameter_m + lattice.min_gap_m = {least:.4} m apart",
                                a[0], a[1], b[0], b[1]
                            ),
                        ));
                    }
                }
            }
        }

        let trial = &self.trial;
        for (key, value, span) in [
            ("trial.max_time_s", trial.max_time_s, Span::open_closed(0.0, 1e5, "s")),
            (
                "trial.jam_window_periods",
                trial.jam_window_periods,
                Span::open_closed(0.0, 100.0, "gait periods"),
            ),
        ] {
            within(key, value, span)?;
        }
        check("trial.jam_distance_m", trial.jam_distance_m, non_negative, ">= 0 m")?;
        let half_region = lattice.region_m[0].min(lattice.region_m[1]) / 2.0;
        let margin_allowed = format!("[0, {half_region}) m (half the smaller side of lattice.region_m)");
        check(
            "trial.start_margin_m",
            trial.start_margin_m,
            |v| v >= 0.0 && v < half_region,
            &margin_allowed,
        )?;
        check("trial.start_clearance_m", trial.start_clearance_m, non_negative, ">= 0 m")?;
        if trial.placement_attempts == 0 {
            return Err(SimError::scenario("trial.placement_attempts", "0 is out of range: allowed >= 1"));
        }
        // The controller's own rules, under the scenario keys they come from; eq. 4's
        // thresholds are checked even with the feedback off, so a file is refused for them
        // whatever the switch says.
        use crate::model::{controller_config, controller_error, feedback_params};
        feedback_params(self).check().map_err(controller_error)?;
        aquamilr_control::Controller::new(controller_config(self)).map_err(controller_error)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn error_key(value: serde_json::Value) -> (String, String) {
        match Scenario::from_value(value) {
            Err(SimError::Scenario { key, message }) => (key, message),
            other => panic!("expected a scenario error, got {other:?}"),
        }
    }

    #[test]
    fn empty_document_is_the_paper_default() {
        let scenario = Scenario::from_value(json!({})).unwrap();
        assert_eq!(scenario, Scenario::default());
        assert_eq!(scenario.steps_per_tick(), 10);
    }

    #[test]
    fn defaults_survive_a_json_round_trip() {
        let text = serde_json::to_value(Scenario::default()).unwrap();
        assert_eq!(Scenario::from_value(text).unwrap(), Scenario::default());
    }

    #[test]
    fn unknown_keys_are_named_with_their_path() {
        let (key, message) = error_key(json!({"gait": {"amplitud_deg": 40}}));
        assert_eq!(key, "gait.amplitud_deg");
        assert!(message.contains("unknown field"), "{message}");
        let (key, _) = error_key(json!({"gaits": {}}));
        assert_eq!(key, "gaits");
    }

    #[test]
    fn wrong_types_are_named() {
        let (key, _) = error_key(json!({"gait": {"amplitude_deg": "big"}}));
        assert_eq!(key, "gait.amplitude_deg");
        let (key, message) = error_key(json!({"compliance": {"g": [1, 2]}}));
        assert_eq!(key, "compliance.g");
        assert!(message.contains("list of 5"), "{message}");
    }

    #[test]
    fn out_of_range_values_name_key_and_range() {
        // (document, key named, words the message must hold)
        let cases = [
            (json!({"compliance": {"g": -0.5}}), "compliance.g", "[0, 10]"),
            (json!({"gait": {"amplitude_deg": 85}}), "gait.amplitude_deg", "(0, 80]"),
            (json!({"body": {"joint_range_deg": 85}}), "body.joint_range_deg", "monotonic"),
            (json!({"gait": {"temporal_freq_hz": 0}}), "gait.temporal_freq_hz", "(0, 5] Hz"),
            (json!({"compliance": {"g": [1, 1, -1, 1, 1]}}), "compliance.g[2]", "[0, 10]"),
            (
                json!({"control": {"goal_clamp": {"angle_deg": 97}}}),
                "control.goal_clamp.angle_deg",
                "(0, 96.00)",
            ),
            (
                json!({"control": {"goal_clamp": {"extra_slack_mm": -1}}}),
                "control.goal_clamp.extra_slack_mm",
                "[0, 100] mm",
            ),
            // The controller's own rule, under the scenario's key.
            (json!({"compliance": {"thresholds": [0.5, 0.3]}}), "compliance.thresholds[1]", "ascending"),
            (json!({"compliance": {"thresholds": []}}), "compliance.thresholds", "1 to 10 thresholds"),
        ];
        for (document, expected_key, words) in cases {
            let (key, message) = error_key(document);
            assert_eq!(key, expected_key);
            assert!(message.contains(words), "{key}: {message}");
        }
    }

    #[test]
    fn dt_must_divide_the_control_period() {
        let (key, message) = error_key(json!({"sim": {"dt_s": 0.003}}));
        assert_eq!(key, "sim.dt_s");
        assert!(message.contains("whole steps"), "{message}");
        assert!(Scenario::from_value(json!({"sim": {"dt_s": 0.0025}})).is_ok());
        let (key, _) = error_key(json!({"sim": {"dt_s": -0.001}}));
        assert_eq!(key, "sim.dt_s");
    }

    #[test]
    fn overlapping_posts_are_refused() {
        let (key, message) = error_key(json!({"lattice": {"post_diameter_m": 0.3}}));
        assert_eq!(key, "lattice.post_diameter_m");
        assert!(message.contains("overlap"), "{message}");
        let (key, _) = error_key(json!({"lattice": {"layout": "list", "posts": [[0.5, 0.5], [0.55, 0.5]]}}));
        assert_eq!(key, "lattice.posts[1]");
        let (key, _) = error_key(json!({"lattice": {"layout": "list"}}));
        assert_eq!(key, "lattice.posts");
    }
}
