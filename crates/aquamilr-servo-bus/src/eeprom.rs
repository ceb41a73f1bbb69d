//! What a servo's EEPROM holds when it powers up: the factory values, or the settings a robot
//! file says were stored in it beforehand (a lab sets the mode and the baud rate once, with
//! ROBOTIS's Dynamixel Wizard, and its script never writes them).

use aquamilr_xl430::{REGISTERS, address};

use crate::error::BusError;
use crate::table::ControlTable;

/// The stored settings every servo of a bus powers up with, besides its ID. [`Default`] is the
/// factory state of the 2XL430-W250's control table (e-manual, "Control Table of EEPROM Area").
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EepromSettings {
    /// Baud Rate (8), the register's code: 1 = 57 600 bit/s (factory), 3 = 1 Mbps.
    pub baud_rate: u8,
    /// Operating Mode (11): 3 = position, one turn, inside the position limits (factory);
    /// 4 = extended position, ±256 turns.
    pub operating_mode: u8,
    /// Temperature Limit (31), deg C (factory 72).
    pub temperature_limit_c: u8,
    /// PWM Limit (36), units of 0.113 % (factory 885 = 100 %).
    pub pwm_limit: u16,
}

/// The factory value of the register at `address`.
fn factory(address: u16) -> i64 {
    REGISTERS.iter().find(|register| register.address == address).map_or(0, |register| register.default)
}

impl Default for EepromSettings {
    fn default() -> Self {
        Self {
            baud_rate: factory(address::BAUD_RATE) as u8,
            operating_mode: factory(address::OPERATING_MODE) as u8,
            temperature_limit_c: factory(address::TEMPERATURE_LIMIT) as u8,
            pwm_limit: factory(address::PWM_LIMIT) as u16,
        }
    }
}

impl EepromSettings {
    /// Every setting as (address, little-endian bytes), in address order.
    fn items(&self) -> [(u16, Vec<u8>); 4] {
        [
            (address::BAUD_RATE, vec![self.baud_rate]),
            (address::OPERATING_MODE, vec![self.operating_mode]),
            (address::TEMPERATURE_LIMIT, vec![self.temperature_limit_c]),
            (address::PWM_LIMIT, self.pwm_limit.to_le_bytes().to_vec()),
        ]
    }

    /// The control table of servo `id` at power-up: factory defaults, then these settings, each
    /// checked as the servo checks a host's write (range, a mode it has).
    pub fn table(&self, id: u8) -> Result<ControlTable, BusError> {
        let mut table = ControlTable::with_id(id);
        for (at, bytes) in self.items() {
            table.write(at, &bytes).map_err(|refusal| {
                let name = REGISTERS.iter().find(|register| register.address == at).map_or("?", |r| r.name);
                let mut raw = [0u8; 8];
                raw[..bytes.len()].copy_from_slice(&bytes);
                BusError::InvalidEeprom { register: name, value: i64::from_le_bytes(raw), refusal }
            })?;
        }
        Ok(table)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::status_error::StatusError;

    /// Factory state, as the e-manual's 2XL430-W250 page gives it.
    #[test]
    fn default_is_the_factory_state() {
        let settings = EepromSettings::default();
        assert_eq!(
            settings,
            EepromSettings { baud_rate: 1, operating_mode: 3, temperature_limit_c: 72, pwm_limit: 885 }
        );
        assert_eq!(settings.table(4).unwrap(), ControlTable::with_id(4));
    }

    /// A robot's stored settings land in its table; a mode the servo does not have is refused
    /// with the register's name.
    #[test]
    fn stored_settings_power_up_and_bad_ones_are_named() {
        let lab = EepromSettings { baud_rate: 3, operating_mode: 4, temperature_limit_c: 70, pwm_limit: 600 };
        let table = lab.table(9).unwrap();
        assert_eq!(table.operating_mode(), 4);
        assert_eq!(table.value(address::BAUD_RATE), 3);
        assert_eq!(table.value(address::TEMPERATURE_LIMIT), 70);
        assert_eq!(table.value(address::PWM_LIMIT), 600);
        assert_eq!(table.id(), 9);
        let error = EepromSettings { operating_mode: 5, ..lab }.table(9).unwrap_err();
        assert!(
            matches!(
                error,
                BusError::InvalidEeprom {
                    register: "Operating Mode",
                    value: 5,
                    refusal: StatusError::DataRange
                }
            ),
            "{error:?}"
        );
        assert_eq!(
            error.to_string(),
            "Operating Mode = 5 cannot be stored in a 2XL430's EEPROM (Data Range Error)"
        );
    }
}
