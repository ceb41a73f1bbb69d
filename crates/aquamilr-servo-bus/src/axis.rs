//! The motor behind one servo ID: a small trait and the default speed-limited model.

use crate::table::ControlTable;
use aquamilr_xl430::{
    LOAD_FULL_SCALE, NO_LOAD_SPEED_RPM, TICKS_PER_TURN, VELOCITY_UNIT_RPM, address, rpm_to_ticks_per_s,
};

/// A motor model: moves the present state of one axis for `dt_s` of injected time.
///
/// The servo firmware model (watchdog, hardware errors, reboot, the wire protocol) is done by the
/// time `advance` is called. An implementation reads the command registers from `table` (Torque
/// Enable 64, Operating Mode 11, Goal PWM 100, Goal Velocity 104, Profile Velocity 112, Goal
/// Position 116, the limits) and writes the present ones (Present Position 132, Present Velocity
/// 128, Present Load 126, Present PWM 124, Moving 122) with [`ControlTable::set_value`]. It may
/// also write Present Input Voltage 144 and Present Temperature 146. It must read no clock: all
/// time is `dt_s`.
///
/// Another crate can replace the default model: e.g. the physics simulator, where Goal Position
/// drives a simulated cable and the present registers report the simulated pulley.
pub trait AxisModel: Send {
    /// Advance the axis by `dt_s` seconds (≥ 0) of injected time.
    fn advance(&mut self, table: &mut ControlTable, dt_s: f64);
}

/// Default model: an unloaded motor that slews to its goal at a capped speed.
///
/// With torque on, position modes (3, 4) move Present Position towards Goal Position at no more
/// than the no-load speed (57 rpm = 3891.2 ticks/s), or Profile Velocity if non-zero and lower;
/// velocity mode (1) turns at Goal Velocity; PWM mode (16) turns at Goal PWM / 885 of the no-load
/// speed. Present Load is the signed fraction of the speed cap in use (±1000 = 100 %), Present
/// PWM the same fraction of PWM Limit, Moving is 1 while not at the goal. With torque off nothing
/// moves. Acceleration profiles are ignored.
#[derive(Clone, Debug, Default)]
pub struct SpeedLimitedAxis {
    /// Position with sub-tick resolution (ticks); resynced when the register was changed
    /// from outside (e.g. by a reboot).
    position_ticks: f64,
}

impl SpeedLimitedAxis {
    /// The speed cap in position modes (ticks/s).
    fn position_mode_speed_cap(table: &ControlTable) -> f64 {
        let no_load = rpm_to_ticks_per_s(NO_LOAD_SPEED_RPM);
        let profile = table.value(address::PROFILE_VELOCITY) as f64;
        if profile > 0.0 { no_load.min(rpm_to_ticks_per_s(profile * VELOCITY_UNIT_RPM)) } else { no_load }
    }
}

impl AxisModel for SpeedLimitedAxis {
    fn advance(&mut self, table: &mut ControlTable, dt_s: f64) {
        let register_ticks = table.value(address::PRESENT_POSITION);
        if self.position_ticks.round() as i64 != register_ticks {
            self.position_ticks = register_ticks as f64;
        }
        let no_load = rpm_to_ticks_per_s(NO_LOAD_SPEED_RPM);
        let mut velocity_ticks_per_s = 0.0;
        let mut speed_cap_ticks_per_s = no_load;
        let mut moving = false;
        if table.torque_enabled() && dt_s > 0.0 {
            let step_ticks = match table.operating_mode() {
                1 => {
                    let goal = table.value(address::GOAL_VELOCITY) as f64 * VELOCITY_UNIT_RPM;
                    rpm_to_ticks_per_s(goal).clamp(-no_load, no_load) * dt_s
                }
                16 => {
                    let fraction = table.value(address::GOAL_PWM) as f64 / 885.0;
                    fraction.clamp(-1.0, 1.0) * no_load * dt_s
                }
                _ => {
                    speed_cap_ticks_per_s = Self::position_mode_speed_cap(table);
                    let goal = table.value(address::GOAL_POSITION) as f64;
                    let max_step = speed_cap_ticks_per_s * dt_s;
                    (goal - self.position_ticks).clamp(-max_step, max_step)
                }
            };
            self.position_ticks += step_ticks;
            velocity_ticks_per_s = step_ticks / dt_s;
        }
        let present_ticks = self.position_ticks.round() as i64;
        if table.torque_enabled() {
            moving = match table.operating_mode() {
                1 | 16 => velocity_ticks_per_s != 0.0,
                _ => table.value(address::GOAL_POSITION) != present_ticks,
            };
        }
        let velocity_rpm = velocity_ticks_per_s * 60.0 / TICKS_PER_TURN;
        let load_fraction = (velocity_ticks_per_s / speed_cap_ticks_per_s).clamp(-1.0, 1.0);
        let pwm_limit = table.value(address::PWM_LIMIT) as f64;
        table.set_value(address::PRESENT_POSITION, present_ticks);
        table.set_value(address::PRESENT_VELOCITY, (velocity_rpm / VELOCITY_UNIT_RPM).round() as i64);
        table.set_value(address::PRESENT_LOAD, (load_fraction * LOAD_FULL_SCALE).round() as i64);
        table.set_value(address::PRESENT_PWM, (load_fraction * pwm_limit).round() as i64);
        table.set_value(address::MOVING, i64::from(moving));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn torque_on_with_goal(goal_ticks: i32) -> ControlTable {
        let mut table = ControlTable::default();
        table.write(address::GOAL_POSITION, &goal_ticks.to_le_bytes()).unwrap();
        table.write(address::TORQUE_ENABLE, &[1]).unwrap();
        table
    }

    /// At no-load speed 57 rpm the axis covers 3891.2 ticks/s: 389 ticks in 0.1 s, then reaches a
    /// 1000-tick goal exactly and stops.
    /// Reported velocity is the mean over the last step.
    #[test]
    fn slews_at_no_load_speed_then_settles() {
        let mut table = torque_on_with_goal(1000);
        let mut axis = SpeedLimitedAxis::default();
        axis.advance(&mut table, 0.1);
        assert_eq!(table.value(address::PRESENT_POSITION), 389);
        assert_eq!(table.value(address::PRESENT_VELOCITY), 249, "57 rpm / 0.229 rpm");
        assert_eq!(table.value(address::PRESENT_LOAD), 1000);
        assert_eq!(table.value(address::MOVING), 1);
        axis.advance(&mut table, 1.0);
        assert_eq!(table.value(address::PRESENT_POSITION), 1000);
        assert_eq!(table.value(address::MOVING), 0);
        axis.advance(&mut table, 0.01);
        assert_eq!(table.value(address::PRESENT_VELOCITY), 0, "velocity is the step's mean: 0 once at rest");
        assert_eq!(table.value(address::PRESENT_LOAD), 0);
    }

    /// A lower Profile Velocity caps the speed: 100 × 0.229 rpm = 1563.3 ticks/s; going down the
    /// load is negative.
    #[test]
    fn profile_velocity_caps_speed() {
        let mut table = torque_on_with_goal(0);
        table.set_value(address::PRESENT_POSITION, 3000);
        table.write(address::PROFILE_VELOCITY, &100u32.to_le_bytes()).unwrap();
        let mut axis = SpeedLimitedAxis::default();
        axis.advance(&mut table, 0.5);
        assert_eq!(table.value(address::PRESENT_POSITION), 3000 - 782);
        assert_eq!(table.value(address::PRESENT_VELOCITY), -100);
        assert_eq!(table.value(address::PRESENT_LOAD), -1000);
    }

    /// With torque off the axis stays where it is.
    #[test]
    fn torque_off_holds_still() {
        let mut table = ControlTable::default();
        table.write(address::GOAL_POSITION, &3000i32.to_le_bytes()).unwrap();
        let mut axis = SpeedLimitedAxis::default();
        axis.advance(&mut table, 1.0);
        assert_eq!(table.value(address::PRESENT_POSITION), 0);
        assert_eq!(table.value(address::MOVING), 0);
    }
}
