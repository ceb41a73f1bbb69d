//! The 2XL430-W250 facts the backend relies on: control-table addresses, model number, limits.

/// Model Number of the 2XL430-W250 (register 0).
pub const MODEL_2XL430_W250: u16 = 1090;

/// Highest ID a servo may have (253 is reserved, 254 is broadcast).
pub const MAX_ID: u8 = 252;

/// PWM Limit at 100 %, units of 0.113 %.
pub const PWM_LIMIT_MAX: u16 = 885;

/// Bus Watchdog unit, ms.
pub const WATCHDOG_UNIT_MS: u32 = 20;

/// Bus Watchdog value once it has fired (-1).
pub const WATCHDOG_TRIPPED: u8 = 0xFF;

/// Goal/Present Position range in extended position mode, ticks.
pub const EXTENDED_POSITION_RANGE_TICKS: i32 = 1_048_575;

/// Encoder ticks in one pulley turn.
pub const TICKS_PER_TURN: f64 = 4096.0;

/// Present Load full scale: ±1000 units of 0.1 %.
pub const LOAD_FULL_SCALE: f64 = 1000.0;

/// Stall torque of the 2XL430-W250 at 11.1 V (the paper's T), N m.
pub const STALL_TORQUE_NM: f64 = 1.4;

/// Hardware Error Status (70) bits and their e-manual names. Only a reboot clears a set bit.
pub const HARDWARE_ERROR_BITS: [(u8, &str); 5] = [
    (0x01, "input voltage"),
    (0x04, "overheating"),
    (0x08, "encoder"),
    (0x10, "electrical shock"),
    (0x20, "overload"),
];

/// The names of the bits set in a Hardware Error Status, e.g. `overheating, overload` for 0x24;
/// a bit the e-manual does not name reads as `bit 0x40`.
pub fn hardware_error_names(status: u8) -> String {
    (0..8)
        .map(|bit| 1u8 << bit)
        .filter(|&mask| status & mask != 0)
        .map(|mask| match HARDWARE_ERROR_BITS.iter().find(|(named, _)| *named == mask) {
            Some((_, name)) => (*name).to_string(),
            None => format!("bit 0x{mask:02X}"),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Baud rates the 2XL430 supports, bit/s, with their Baud Rate register value.
pub const BAUD_RATES: [(u32, u8); 8] = [
    (9_600, 0),
    (57_600, 1),
    (115_200, 2),
    (1_000_000, 3),
    (2_000_000, 4),
    (3_000_000, 5),
    (4_000_000, 6),
    (4_500_000, 7),
];

/// Control-table addresses (e-manual names; size in bytes in the docs).
pub mod address {
    /// Model Number (2).
    pub const MODEL_NUMBER: u16 = 0;
    /// Operating Mode (1), EEPROM: 3 position, 4 extended position.
    pub const OPERATING_MODE: u16 = 11;
    /// Temperature Limit (1), EEPROM, deg C.
    pub const TEMPERATURE_LIMIT: u16 = 31;
    /// PWM Limit (2), EEPROM, units of 0.113 %.
    pub const PWM_LIMIT: u16 = 36;
    /// Max Position Limit (4), EEPROM, ticks.
    pub const MAX_POSITION_LIMIT: u16 = 48;
    /// Min Position Limit (4), EEPROM, ticks.
    pub const MIN_POSITION_LIMIT: u16 = 52;
    /// Torque Enable (1).
    pub const TORQUE_ENABLE: u16 = 64;
    /// Hardware Error Status (1).
    pub const HARDWARE_ERROR_STATUS: u16 = 70;
    /// Bus Watchdog (1), units of 20 ms; 0xFF once fired.
    pub const BUS_WATCHDOG: u16 = 98;
    /// Profile Acceleration (4).
    pub const PROFILE_ACCELERATION: u16 = 108;
    /// Profile Velocity (4).
    pub const PROFILE_VELOCITY: u16 = 112;
    /// Goal Position (4, signed), ticks.
    pub const GOAL_POSITION: u16 = 116;
    /// Present Load (2, signed), units of 0.1 %.
    pub const PRESENT_LOAD: u16 = 126;
    /// Present Position (4, signed), ticks.
    pub const PRESENT_POSITION: u16 = 132;
    /// Present Temperature (1), deg C.
    pub const PRESENT_TEMPERATURE: u16 = 146;
}

/// The block one tick reads: Present Load (126, 2), Present Velocity (128, 4), Present
/// Position (132, 4): 10 bytes from 126.
pub const STATE_BLOCK_LEN: u16 = 10;

/// Offset of Present Position in the state block.
pub const STATE_BLOCK_POSITION_AT: usize = (address::PRESENT_POSITION - address::PRESENT_LOAD) as usize;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hardware_error_bits_read_as_their_names() {
        assert_eq!(hardware_error_names(0x20), "overload");
        assert_eq!(hardware_error_names(0x01 | 0x04), "input voltage, overheating");
        assert_eq!(hardware_error_names(0x08 | 0x10), "encoder, electrical shock");
        assert_eq!(hardware_error_names(0x42), "bit 0x02, bit 0x40");
        assert_eq!(hardware_error_names(0), "");
    }
}
