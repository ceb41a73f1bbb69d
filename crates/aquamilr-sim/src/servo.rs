//! One cable on its servo: a stiff, elastic cable in series with a rate- and force-limited
//! position servo, that can only pull; written as a bounded velocity row that rapier solves with
//! the contacts; and the registers the servo reports.
//!
//! The servo drives its pulley with effort `u = clamp((p - p_goal) / e_sat, -1, 1)` (`p` the
//! cable length the pulley lets out; positive `u` reels in) along its torque-speed line: a
//! pulley reeling in at speed `v` under tension `F` obeys `F = T_s (u - v / v_0)`, `T_s` the
//! stall tension (stall torque / pulley radius) and `v_0` the no-load speed. Reeling in, a
//! loaded servo is slower than an unloaded one; paid out under load (back-driven) it resists
//! with the line's continuation (`F > T_s u`) plus its gearbox's back-drive friction `F_b`, and
//! at rest it holds anything between `T_s u` and `T_s u + F_b`.
//!
//! The cable between the joint and the pulley is a stiff spring-damper (`k`, `c`): its stretch
//! `s = L(alpha) - p` (eq. 2's length `L`) carries `F = k s + c s'` while positive; a cable
//! with `s < 0` is slack and carries nothing, so it can only pull. Over a step of `dt`, with `q'`
//! the joint's rate in the direction the cable pulls and `lambda = |dL/dalpha|` its lever,
//! `s' = -lambda q' + v`, implicitly, so `F` is linear in `q'` (see [`ServoModel::cable_row`]):
//! one bounded row of the velocity solve, `tau = clamp(c_row (V - alpha'), min, max)`, zero on
//! the side it would push. A slack cable that the joint takes up within the step engages within
//! that step. rapier solves the rows with the posts as joint motors with one-sided bounds (the
//! vendored rapier's patch), and the tension read back is the impulse the solver applied.
//!
//! The cable's elasticity is real (a low-stretch braid still stretches a few percent at its
//! break load) and it keeps the rows soft enough for rapier's Gauss-Seidel solver: a cable
//! modelled as rigid makes every row as stiff as the servo's damping against link inertias a
//! hundred times smaller, and the solve then needs tens of iterations to converge.

use aquamilr_control::{CableGeometry, LoadSignal, Side};

/// Fraction of stall torque at which a servo counts as stalled for the overload timer.
pub const STALL_FRACTION: f64 = 0.99;

/// Tension guard on a back-driven servo, in stall tensions: the torque-speed line is followed
/// into back-drive up to this (a numerical bound, not a property of the servo; a servo is never
/// back-driven anywhere near it in a trial).
const LINE_GUARD_STALLS: f64 = 10.0;

/// Torque guard of the mechanical stop's row, N m (a numerical bound: the stop is stiff).
const STOP_GUARD_NM: f64 = 1.0e3;

/// Below this tension a cable counts as slack, N.
const TAUT_TENSION_N: f64 = 1e-9;

/// Parameters shared by all ten servos.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ServoModel {
    /// Stall torque, N m.
    pub stall_torque_nm: f64,
    /// Pulley radius, m.
    pub pulley_radius_m: f64,
    /// No-load cable speed `v_0` (no-load shaft speed times pulley radius), m/s.
    pub no_load_speed_m_s: f64,
    /// Cable-length error at which the drive saturates, `e_sat`, m.
    pub saturation_error_m: f64,
    /// Friction torque of the gearbox against being back-driven, at the shaft, N m.
    pub backdrive_torque_nm: f64,
    /// Stiffness of a cable between its anchors (with the links and pulley it pulls on), N/m.
    pub cable_stiffness_n_per_m: f64,
    /// Damping of a cable's stretch, N s/m.
    pub cable_damping_n_s_per_m: f64,
    /// Slack of every cable before it carries load (`cable.slack_mm`), m.
    pub slack_m: f64,
    /// The overload as thermal protection (`servo.overload_i2t`): the continuous torque as a
    /// fraction of stall above which the servo heats (`Some`), or a timer at stall (`None`).
    pub thermal_continuous_fraction: Option<f64>,
}

impl ServoModel {
    /// Stall tension `T_s`, N.
    pub fn stall_tension_n(&self) -> f64 {
        self.stall_torque_nm / self.pulley_radius_m
    }

    /// Back-drive friction as a cable tension `F_b`, N.
    pub fn backdrive_tension_n(&self) -> f64 {
        self.backdrive_torque_nm / self.pulley_radius_m
    }

    /// Drive effort for a cable of `length_m` and goal `goal_m` (positive reels in), in [-1, 1].
    pub fn drive(&self, length_m: f64, goal_m: f64) -> f64 {
        ((length_m - goal_m) / self.saturation_error_m).clamp(-1.0, 1.0)
    }

    /// Moves a slack cable's length towards `goal_m` for `dt_s` at the no-load line (exact for
    /// the saturated and the linear part of the drive), m.
    pub fn slack_length_m(&self, length_m: f64, goal_m: f64, dt_s: f64) -> f64 {
        let error = length_m - goal_m;
        let band = self.saturation_error_m;
        let rate = self.no_load_speed_m_s / band;
        let (mut magnitude, mut time) = (error.abs(), dt_s);
        if magnitude > band {
            let to_band = (magnitude - band) / self.no_load_speed_m_s;
            if to_band >= time {
                return goal_m + error.signum() * (magnitude - self.no_load_speed_m_s * time);
            }
            magnitude = band;
            time -= to_band;
        }
        goal_m + error.signum() * magnitude * (-rate * time).exp()
    }
}

/// The direction a cable pulls alpha: -1 for the left cable (it bounds alpha from above), +1
/// for the right one.
pub fn pull_direction(side: Side) -> f64 {
    match side {
        Side::Left => -1.0,
        Side::Right => 1.0,
    }
}

/// One cable's state between steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CableState {
    /// Cable length the pulley lets out, m: eq. 2's length at the joint's angle less the cable's
    /// stretch while taut, more while slack.
    pub length_m: f64,
    /// Taut at the end of the last step (it pulled during it).
    pub taut: bool,
    /// Tension over the last step: the impulse the solver applied through the cable divided
    /// by the step, N.
    pub tension_n: f64,
    /// Drive effort at the end of the last step, [-1, 1], positive reeling in.
    pub drive: f64,
}

impl CableState {
    /// A cable at rest with its goal: as long as the goal, but never shorter than the joint at
    /// `alpha_rad` allows, and taut if it is held at that bound.
    pub fn at_rest(geometry: &CableGeometry, side: Side, alpha_rad: f64, goal_m: f64) -> Self {
        let bound = geometry.length_m(side, alpha_rad);
        Self { length_m: goal_m.max(bound), taut: goal_m <= bound, tension_n: 0.0, drive: 0.0 }
    }

    /// Servo shaft torque over the last step, N m.
    pub fn shaft_torque_nm(&self, servo: &ServoModel) -> f64 {
        self.tension_n * servo.pulley_radius_m
    }
}

/// A bounded velocity row on a joint's angle: the generalized force
/// `tau = clamp(c (V - alpha'), min, max)` at the end of the step, solved implicitly.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BoundedRow {
    /// `c`, N m s/rad.
    pub damping_nms_per_rad: f64,
    /// `V`, rad/s.
    pub target_rate_rad_s: f64,
    /// Least generalized force, N m.
    pub min_nm: f64,
    /// Largest generalized force, N m.
    pub max_nm: f64,
}

impl BoundedRow {
    /// A row that applies nothing.
    pub const IDLE: BoundedRow =
        BoundedRow { damping_nms_per_rad: 1.0, target_rate_rad_s: 0.0, min_nm: 0.0, max_nm: 0.0 };

    /// The generalized force at the end-of-step rate `rate_rad_s`, N m.
    pub fn torque_nm(&self, rate_rad_s: f64) -> f64 {
        (self.damping_nms_per_rad * (self.target_rate_rad_s - rate_rad_s)).clamp(self.min_nm, self.max_nm)
    }

    /// The same row clamped into `[min, max]`' bounds of a motor whose impulse `lambda` acts as
    /// `-lambda / dt` on alpha (rapier's sign): the motor's force bounds are `[-max, -min]`.
    pub fn motor_force_bounds_nm(&self) -> (f64, f64) {
        (-self.max_nm, -self.min_nm)
    }
}

impl ServoModel {
    /// The pulley's reel-in speed `v` when its cable pulls with `tension_n` and its drive effort
    /// is `drive` (the line's no-load speed already corrected for the band, `no_load_m_s`):
    /// the torque-speed line `v = v_0 (u - F / T_s)`, except that a pulling servo (`u > 0`) held
    /// against more than `T_s u` is not paid out until the tension also beats the gearbox's
    /// back-drive friction `F_b`, m/s.
    fn pulley_speed_m_s(&self, drive: f64, tension_n: f64, no_load_m_s: f64) -> f64 {
        let stall = self.stall_tension_n();
        let held = stall * drive;
        if drive <= 0.0 || tension_n <= held {
            no_load_m_s * (drive - tension_n / stall)
        } else if tension_n <= held + self.backdrive_tension_n() {
            0.0
        } else {
            no_load_m_s * (drive - (tension_n - self.backdrive_tension_n()) / stall)
        }
    }

    /// The line's no-load speed for a step of `dt_s` with the pulley at `length_m` and its goal at
    /// `goal_m`: inside the drive's linear band the effort itself falls as the pulley reels in
    /// (`u' = u - v dt / e_sat`, implicit Euler), which slows the pulley to
    /// `v_0 / (1 + v_0 dt / e_sat)`, m/s.
    fn step_no_load_m_s(&self, length_m: f64, goal_m: f64, dt_s: f64) -> f64 {
        if (length_m - goal_m).abs() < self.saturation_error_m {
            self.no_load_speed_m_s / (1.0 + self.no_load_speed_m_s * dt_s / self.saturation_error_m)
        } else {
            self.no_load_speed_m_s
        }
    }

    /// The row of the `side` cable for a step of `dt_s` from the joint at `alpha_rad`, with its
    /// pulley at `state.length_m` driving towards `goal_m`.
    ///
    /// The cable is a stiff spring-damper (`k`, `c`) between the joint and the pulley; its
    /// stretch is `s = L(alpha) - p - slack` (negative: slack; `slack` the free play of
    /// `cable.slack_mm`). Over the step, with `q'` the joint's rate
    /// in the pull direction and `lambda` the lever, `s' = -lambda q' + v` and the pulley reels
    /// in at `v = v_0 (u - F / T_s)`; implicitly, `F = k s_n + (k dt + c) s'`, so
    /// `F = [k s_n + K v_0 u - K lambda q'] / (1 + K v_0 / T_s)` with `K = k dt + c`. The row is
    /// that force on the joint, zero where it would push.
    pub fn cable_row(
        &self,
        geometry: &CableGeometry,
        side: Side,
        alpha_rad: f64,
        goal_m: f64,
        state: &CableState,
        dt_s: f64,
    ) -> BoundedRow {
        let lever = geometry.lever_arm_m(side, alpha_rad).max(1e-4);
        let stretch = geometry.length_m(side, alpha_rad) - state.length_m - self.slack_m;
        let drive = self.drive(state.length_m, goal_m);
        let no_load = self.step_no_load_m_s(state.length_m, goal_m, dt_s);
        let stall = self.stall_tension_n();
        let impulse_per_m = self.cable_stiffness_n_per_m * dt_s + self.cable_damping_n_s_per_m;
        let pulley_give = 1.0 + impulse_per_m * no_load / stall;
        let direction = pull_direction(side);
        let pull_rate = (self.cable_stiffness_n_per_m * stretch + impulse_per_m * no_load * drive)
            / (impulse_per_m * lever);
        let bound = LINE_GUARD_STALLS * stall * lever;
        BoundedRow {
            damping_nms_per_rad: impulse_per_m * lever * lever / pulley_give,
            target_rate_rad_s: direction * pull_rate,
            min_nm: if direction > 0.0 { 0.0 } else { -bound },
            max_nm: if direction > 0.0 { bound } else { 0.0 },
        }
    }

    /// Completes a step in which the cable pulled with `tension_n` (from the solver's impulse):
    /// the pulley moves as its servo's line and back-drive friction say under that tension (a
    /// slack cable's pulley moves freely to its goal, exactly), and the cable is taut if it
    /// pulled.
    pub fn finish(&self, goal_m: f64, tension_n: f64, dt_s: f64, state: &mut CableState) {
        state.taut = tension_n > TAUT_TENSION_N;
        state.tension_n = tension_n.max(0.0);
        state.length_m = if state.taut {
            let drive = self.drive(state.length_m, goal_m);
            let no_load = self.step_no_load_m_s(state.length_m, goal_m, dt_s);
            state.length_m - self.pulley_speed_m_s(drive, state.tension_n, no_load) * dt_s
        } else {
            self.slack_length_m(state.length_m, goal_m, dt_s)
        };
        state.drive = self.drive(state.length_m, goal_m);
    }
}

/// The segments' mechanical stop at the end of the joint's range, as a row: a stiff spring and
/// damper `k (s R - alpha) - c alpha'` on the side `s` the joint is on, pushing back only, solved
/// implicitly (`alpha` at the end of the step), so it engages within the step the joint would
/// pass the range in.
pub fn stop_row(
    stiffness_nm_per_rad: f64,
    damping_nms_per_rad: f64,
    range_rad: f64,
    alpha_rad: f64,
    dt_s: f64,
) -> BoundedRow {
    let side = if alpha_rad >= 0.0 { 1.0 } else { -1.0 };
    let damping = damping_nms_per_rad + stiffness_nm_per_rad * dt_s;
    BoundedRow {
        damping_nms_per_rad: damping,
        target_rate_rad_s: stiffness_nm_per_rad * (side * range_rad - alpha_rad) / damping,
        min_nm: if side > 0.0 { -STOP_GUARD_NM } else { 0.0 },
        max_nm: if side > 0.0 { 0.0 } else { STOP_GUARD_NM },
    }
}

/// The registers of one servo, as the firmware reports them: means over the last complete
/// averaging window.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ServoRegisters {
    /// Present Load: the shaft torque as a fraction of stall torque, in 0.1 % steps.
    pub present_load: f64,
    /// Present PWM: the drive effort, in steps of the PWM limit's 885.
    pub present_pwm: f64,
    /// Mean cable tension over the window, N.
    pub tension_n: f64,
    /// Time the servo has been held at stall so far, s; as thermal protection
    /// (`servo.overload_i2t`), the heat it has gathered, in seconds at stall.
    pub stall_time_s: f64,
}

impl ServoRegisters {
    /// The load the feedback controller reads, from the register `signal` names.
    pub fn reading(&self, signal: LoadSignal) -> f64 {
        match signal {
            LoadSignal::PresentLoad => self.present_load,
            LoadSignal::PresentPwm => self.present_pwm,
        }
    }

    /// Shaft torque over the window, N m.
    pub fn shaft_torque_nm(&self, servo: &ServoModel) -> f64 {
        self.tension_n * servo.pulley_radius_m
    }
}

/// Resolution of Present Load: one unit of the register's full scale (0.1 % of maximum torque).
pub const LOAD_STEP: f64 = 1.0 / aquamilr_xl430::LOAD_FULL_SCALE;
/// Resolution of Present PWM: one unit of the PWM limit that is full drive.
pub const PWM_STEP: f64 = 1.0 / aquamilr_xl430::PWM_LIMIT_MAX as f64;

/// `value` rounded to a whole number of `step`s.
pub fn quantize(value: f64, step: f64) -> f64 {
    (value / step).round() * step
}

/// A window's running sums for one servo.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WindowSums {
    /// Sum of tension times step, N s.
    pub tension_impulse_n_s: f64,
    /// Sum of drive effort times step, s.
    pub drive_s: f64,
    /// Time summed, s.
    pub time_s: f64,
}

impl WindowSums {
    /// Adds one step.
    pub fn add(&mut self, state: &CableState, dt_s: f64) {
        self.tension_impulse_n_s += state.tension_n * dt_s;
        self.drive_s += state.drive * dt_s;
        self.time_s += dt_s;
    }

    /// The registers at the end of this window, given the previous ones (for the stall timer).
    ///
    /// The overload's clock: by default a timer that runs while the window's load is at least
    /// [`STALL_FRACTION`] of stall and resets below. As thermal protection, an I^2 t integrator
    /// `H' = (f^2 - f_c^2) / (1 - f_c^2)` (f the window's load over stall, f_c the continuous
    /// fraction), never below 0: at stall it gathers a second a second, at a load f it trips
    /// `(1 - f_c^2) / (f^2 - f_c^2)` times later, and at or below f_c never.
    pub fn close(&self, servo: &ServoModel, previous: &ServoRegisters) -> ServoRegisters {
        let time = self.time_s.max(f64::MIN_POSITIVE);
        let tension_n = self.tension_impulse_n_s / time;
        let torque_fraction = tension_n * servo.pulley_radius_m / servo.stall_torque_nm;
        let stall_time_s = match servo.thermal_continuous_fraction {
            None if torque_fraction >= STALL_FRACTION => previous.stall_time_s + self.time_s,
            None => 0.0,
            Some(continuous) => {
                let f = torque_fraction.min(LINE_GUARD_STALLS);
                let heating = (f * f - continuous * continuous) / (1.0 - continuous * continuous);
                (previous.stall_time_s + heating * self.time_s).max(0.0)
            }
        };
        ServoRegisters {
            present_load: quantize(torque_fraction, LOAD_STEP),
            present_pwm: quantize(self.drive_s / time, PWM_STEP),
            tension_n,
            stall_time_s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn servo() -> ServoModel {
        ServoModel {
            stall_torque_nm: 1.4,
            pulley_radius_m: 0.00476,
            no_load_speed_m_s: 57.0 * std::f64::consts::TAU / 60.0 * 0.00476,
            saturation_error_m: 15.6f64.to_radians() * 0.00476,
            backdrive_torque_nm: 0.05,
            cable_stiffness_n_per_m: 1e5,
            cable_damping_n_s_per_m: 20.0,
            slack_m: 0.0,
            thermal_continuous_fraction: None,
        }
    }

    fn taut(geometry: &CableGeometry, side: Side, alpha: f64) -> CableState {
        CableState { length_m: geometry.length_m(side, alpha), taut: true, tension_n: 0.0, drive: 0.0 }
    }

    #[test]
    fn stall_tension_is_torque_over_radius() {
        assert!((servo().stall_tension_n() - 294.117_647).abs() < 1e-5);
        // No-load cable speed: 57 rpm on a 4.76 mm pulley = 28.4 mm/s.
        assert!((servo().no_load_speed_m_s - 0.028_412).abs() < 1e-6);
        // Back-drive friction 0.05 N m on 4.76 mm: 10.5 N.
        assert!((servo().backdrive_tension_n() - 10.504_2).abs() < 1e-3);
    }

    #[test]
    fn slack_cable_moves_at_no_load_speed_then_settles() {
        let s = servo();
        // 10 mm too long: saturated, so it reels in v_0 dt.
        let after = s.slack_length_m(0.060, 0.050, 0.01);
        assert!((0.060 - after - s.no_load_speed_m_s * 0.01).abs() < 1e-12);
        // Inside the band it decays exponentially and never overshoots.
        let mut length = 0.0505;
        for _ in 0..1000 {
            length = s.slack_length_m(length, 0.050, 0.01);
            assert!(length >= 0.050);
        }
        assert!((length - 0.050).abs() < 1e-9);
        // Crossing into the band within a step is continuous.
        let start = 0.050 + s.saturation_error_m + 1e-5;
        let crossing = s.slack_length_m(start, 0.050, 0.01);
        assert!(crossing < 0.050 + s.saturation_error_m && crossing > 0.050);
    }

    #[test]
    fn a_held_cable_row_is_the_cable_spring_against_the_servo_line() {
        let (s, geometry, alpha, dt) = (servo(), CableGeometry::default(), 0.3, 0.005);
        let length = geometry.length_m(Side::Left, alpha);
        // Stretched by 0.1 mm, goal 5 mm shorter (saturated reel-in, u = 1).
        let state = CableState { length_m: length - 0.0001, ..taut(&geometry, Side::Left, alpha) };
        let row = s.cable_row(&geometry, Side::Left, alpha, length - 0.005, &state, dt);
        let lever = geometry.lever_arm_m(Side::Left, alpha);
        // Hand-computed: K = k dt + c, F = [k s + K v0 u - K lever q'] / (1 + K v0 / Ts).
        let big_k = s.cable_stiffness_n_per_m * dt + s.cable_damping_n_s_per_m;
        let give = 1.0 + big_k * s.no_load_speed_m_s / s.stall_tension_n();
        let tension = |q_rate: f64| {
            (s.cable_stiffness_n_per_m * 0.0001 + big_k * s.no_load_speed_m_s - big_k * lever * q_rate) / give
        };
        // The left cable pulls alpha down: q' = -alpha'.
        for rate in [0.0, 0.5, -0.5] {
            let expected = tension(-rate).max(0.0) * lever;
            assert!(
                (row.torque_nm(rate) + expected).abs() < 1e-9,
                "{rate}: {} vs {}",
                row.torque_nm(rate),
                -expected
            );
        }
        // Fast enough in the pull direction and the cable goes slack: it never pushes.
        assert_eq!(row.torque_nm(-10.0), 0.0);
    }

    #[test]
    fn a_rigid_cable_is_the_torque_speed_line() {
        // As k grows (and c = 0) the row tends to the servo's own line, F = T_s (u - v / v_0),
        // with v the joint's reel-in speed (u = 1: saturated).
        let s = ServoModel { cable_stiffness_n_per_m: 1e12, cable_damping_n_s_per_m: 0.0, ..servo() };
        let (geometry, alpha, dt) = (CableGeometry::default(), -0.2, 0.005);
        let state = taut(&geometry, Side::Right, alpha);
        let row = s.cable_row(&geometry, Side::Right, alpha, state.length_m - 0.005, &state, dt);
        let lever = geometry.lever_arm_m(Side::Right, alpha);
        let free = s.no_load_speed_m_s / lever;
        for fraction in [0.0, 0.25, 0.5, 0.9] {
            let expected = s.stall_tension_n() * (1.0 - fraction) * lever;
            let got = row.torque_nm(fraction * free);
            assert!((got / expected - 1.0).abs() < 1e-5, "{fraction}: {got} vs {expected}");
        }
    }

    #[test]
    fn a_slack_cable_engages_only_once_the_joint_takes_up_its_slack() {
        let (s, geometry, alpha, dt) = (servo(), CableGeometry::default(), 0.2, 0.005);
        let length = geometry.length_m(Side::Left, alpha) + 0.001;
        let state = CableState { length_m: length, taut: false, tension_n: 0.0, drive: 0.0 };
        // Goal = its length: no drive. 1 mm of slack: alpha may grow by 0.001 / lever within the
        // step (less the damper's share) before the cable pulls.
        let row = s.cable_row(&geometry, Side::Left, alpha, length, &state, dt);
        let lever = geometry.lever_arm_m(Side::Left, alpha);
        let big_k = s.cable_stiffness_n_per_m * dt + s.cable_damping_n_s_per_m;
        let takes_up = s.cable_stiffness_n_per_m * 0.001 / (big_k * lever);
        assert_eq!(row.torque_nm(0.99 * takes_up), 0.0);
        assert!(row.torque_nm(1.01 * takes_up) < 0.0);
    }

    #[test]
    fn the_pulley_reels_in_along_the_line_and_holds_against_back_drive_friction() {
        let (s, dt) = (servo(), 0.005);
        let stall = s.stall_tension_n();
        let goal = 0.040;
        let moved = |tension: f64| {
            let mut state = CableState { length_m: 0.050, taut: true, tension_n: 0.0, drive: 0.0 };
            s.finish(goal, tension, dt, &mut state);
            0.050 - state.length_m
        };
        // u = 1 (10 mm long). Half stall: half the no-load speed.
        assert!((moved(0.5 * stall) - 0.5 * s.no_load_speed_m_s * dt).abs() < 1e-12);
        // Between stall and stall + F_b: held.
        assert_eq!(moved(stall + 0.5 * s.backdrive_tension_n()), 0.0);
        // Past it: paid out along the line shifted by F_b.
        let over = 0.2 * stall;
        assert!(
            (moved(stall + s.backdrive_tension_n() + over) + over / stall * s.no_load_speed_m_s * dt).abs()
                < 1e-12
        );
        // A slack cable's pulley moves freely (saturated: v_0).
        assert!((moved(0.0) - s.no_load_speed_m_s * dt).abs() < 1e-12);
    }

    #[test]
    fn the_stop_pushes_back_only_past_the_range() {
        let (range, dt) = (1.4, 0.005);
        let row = stop_row(500.0, 2.0, range, 1.3, dt);
        // Arriving within the step: 0.1 rad away, so up to 0.1 / dt (less the damper's share).
        assert_eq!(row.torque_nm(10.0), 0.0);
        assert!(row.torque_nm(30.0) < 0.0);
        // Past the range it pushes back even at rest.
        assert!(stop_row(500.0, 2.0, range, -1.45, dt).torque_nm(0.0) > 0.0);
    }

    #[test]
    fn registers_are_window_means_and_the_stall_timer_runs_only_at_stall() {
        let s = servo();
        let mut sums = WindowSums::default();
        let stalled = CableState { length_m: 0.05, taut: true, tension_n: s.stall_tension_n(), drive: 1.0 };
        for _ in 0..10 {
            sums.add(&stalled, 0.005);
        }
        let first = sums.close(&s, &ServoRegisters::default());
        assert!((first.present_load - 1.0).abs() < 1e-12 && (first.present_pwm - 1.0).abs() < 1e-12);
        assert!((first.stall_time_s - 0.05).abs() < 1e-12);
        let second = sums.close(&s, &first);
        assert!((second.stall_time_s - 0.1).abs() < 1e-12);
        let mut idle = WindowSums::default();
        idle.add(&CableState { tension_n: 0.3 * s.stall_tension_n(), drive: 0.3333, ..stalled }, 0.05);
        let relaxed = idle.close(&s, &second);
        assert_eq!(relaxed.stall_time_s, 0.0);
        assert!((relaxed.present_load - 0.3).abs() < 1e-12);
        // 0.3333 of 885 is 295 PWM units.
        assert!((relaxed.present_pwm - 295.0 / 885.0).abs() < 1e-12);
    }
}
