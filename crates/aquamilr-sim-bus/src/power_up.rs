//! What the robot file says the servos' EEPROM holds: the settings a lab stores once (mode,
//! baud rate, limits) and its script then takes for granted.

use aquamilr_control::dynamixel::RobotConfig;
use aquamilr_servo_bus::EepromSettings;
use aquamilr_xl430::BAUD_RATES;

/// The EEPROM of the robot file's servos: its `operating_mode`, `baud` (as the Baud Rate
/// register's code), `temperature_limit_c` and `pwm_limit`. Its RAM settings (profiles, Bus
/// Watchdog) are not stored: a servo powers up without them.
pub fn stored_settings(robot: &RobotConfig) -> EepromSettings {
    let factory = EepromSettings::default();
    EepromSettings {
        baud_rate: BAUD_RATES
            .iter()
            .find(|(baud, _)| *baud == robot.baud)
            .map_or(factory.baud_rate, |(_, code)| *code),
        operating_mode: robot.operating_mode,
        temperature_limit_c: robot.temperature_limit_c,
        pwm_limit: robot.pwm_limit,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lab's robot file: mode 4 at 1 Mbps (code 3), its limits.
    #[test]
    fn the_robot_files_eeprom() {
        let robot = RobotConfig { temperature_limit_c: 65, pwm_limit: 700, ..RobotConfig::default() };
        assert_eq!(
            stored_settings(&robot),
            EepromSettings { baud_rate: 3, operating_mode: 4, temperature_limit_c: 65, pwm_limit: 700 }
        );
        let slow = RobotConfig { baud: 57_600, operating_mode: 3, ..RobotConfig::default() };
        assert_eq!((stored_settings(&slow).baud_rate, stored_settings(&slow).operating_mode), (1, 3));
    }
}
