//! One servo's control table as plain bytes, with the host's read/write rules (access, range, locks).

use crate::status_error::StatusError;
use aquamilr_xl430::operating_mode::{self, POSITION as POSITION_MODE};
use aquamilr_xl430::{Access, Area, REGISTERS, Register, TABLE_LEN, WATCHDOG_TRIPPED, address, register_at};

/// A 2XL430-W250 control table: [`TABLE_LEN`] bytes, little-endian items laid out as [`REGISTERS`].
///
/// [`ControlTable::read`]/[`ControlTable::write`] apply the rules a host sees on the wire;
/// [`ControlTable::value`]/[`ControlTable::set_value`] are the device side (no rules), for
/// the servo firmware model and axis models.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ControlTable {
    bytes: [u8; TABLE_LEN],
}

impl Default for ControlTable {
    /// Factory defaults, ID 1.
    fn default() -> Self {
        let mut table = ControlTable { bytes: [0; TABLE_LEN] };
        for register in REGISTERS {
            table.store(register, register.default);
        }
        table
    }
}

impl ControlTable {
    /// Factory defaults with the given ID.
    pub fn with_id(id: u8) -> Self {
        let mut table = ControlTable::default();
        table.set_value(address::ID, i64::from(id));
        table
    }

    /// The raw bytes, address 0 first.
    pub fn as_bytes(&self) -> &[u8] {
        &self.bytes
    }

    /// Host read of `length` bytes from `address`: reserved bytes read as 0; a range past the
    /// table is an Access error; an empty read a Data Length error.
    pub fn read(&self, address: u16, length: u16) -> Result<&[u8], StatusError> {
        let start = usize::from(address);
        let end = start + usize::from(length);
        if length == 0 {
            return Err(StatusError::DataLength);
        }
        if end > TABLE_LEN {
            return Err(StatusError::Access);
        }
        Ok(&self.bytes[start..end])
    }

    /// Host write of `data` at `address`, all or nothing.
    ///
    /// Refusals (first that applies): empty data → DataLength; any byte outside the table, reserved
    /// or read-only → Access; a register only partly covered → DataLength; EEPROM while torque is
    /// on → Access; a value outside the register's range, an unknown Operating Mode, a goal write
    /// after a watchdog trip, or a non-zero Bus Watchdog write while tripped → DataRange; Goal
    /// Position outside the position limits (position mode), Goal PWM beyond PWM Limit, Goal
    /// Velocity beyond Velocity Limit → DataLimit; Torque Enable = 1 while Hardware Error Status is
    /// non-zero → ResultFail. A write of Operating Mode resets Profile Acceleration and Profile
    /// Velocity to 0.
    pub fn write(&mut self, address: u16, data: &[u8]) -> Result<(), StatusError> {
        let registers = self.writable_registers(address, data.len())?;
        for register in &registers {
            let offset = usize::from(register.address - address);
            let value = decode(register, &data[offset..offset + usize::from(register.size)]);
            self.check_value(register, value)?;
        }
        let start = usize::from(address);
        self.bytes[start..start + data.len()].copy_from_slice(data);
        if registers.iter().any(|register| register.address == address::OPERATING_MODE) {
            self.set_value(address::PROFILE_ACCELERATION, 0);
            self.set_value(address::PROFILE_VELOCITY, 0);
        }
        Ok(())
    }

    /// The registers a write of `length` bytes at `address` covers, if the host may write them.
    fn writable_registers(&self, address: u16, length: usize) -> Result<Vec<&'static Register>, StatusError> {
        if length == 0 {
            return Err(StatusError::DataLength);
        }
        let end = usize::from(address) + length;
        if end > TABLE_LEN {
            return Err(StatusError::Access);
        }
        let mut registers = Vec::new();
        let mut cursor = usize::from(address);
        while cursor < end {
            let register = register_at(cursor as u16).ok_or(StatusError::Access)?;
            if register.access == Access::ReadOnly {
                return Err(StatusError::Access);
            }
            if register.address < address || usize::from(register.end()) > end {
                return Err(StatusError::DataLength);
            }
            if register.area == Area::Eeprom && self.torque_enabled() {
                return Err(StatusError::Access);
            }
            registers.push(register);
            cursor = usize::from(register.end());
        }
        Ok(registers)
    }

    /// Range, limit and state checks of one register's new value.
    fn check_value(&self, register: &Register, value: i64) -> Result<(), StatusError> {
        if value < register.min || value > register.max {
            return Err(StatusError::DataRange);
        }
        let is_goal =
            matches!(register.address, address::GOAL_PWM | address::GOAL_VELOCITY | address::GOAL_POSITION);
        if is_goal && self.watchdog_tripped() {
            return Err(StatusError::DataRange);
        }
        match register.address {
            address::OPERATING_MODE if !operating_mode::ALL.iter().any(|&mode| i64::from(mode) == value) => {
                Err(StatusError::DataRange)
            }
            address::BUS_WATCHDOG if self.watchdog_tripped() && value != 0 => Err(StatusError::DataRange),
            address::TORQUE_ENABLE if value == 1 && self.hardware_error_status() != 0 => {
                Err(StatusError::ResultFail)
            }
            address::GOAL_POSITION if self.operating_mode() == POSITION_MODE => {
                let min = self.value(address::MIN_POSITION_LIMIT);
                let max = self.value(address::MAX_POSITION_LIMIT);
                if (min..=max).contains(&value) { Ok(()) } else { Err(StatusError::DataLimit) }
            }
            address::GOAL_PWM if value.abs() > self.value(address::PWM_LIMIT) => Err(StatusError::DataLimit),
            address::GOAL_VELOCITY if value.abs() > self.value(address::VELOCITY_LIMIT) => {
                Err(StatusError::DataLimit)
            }
            _ => Ok(()),
        }
    }

    /// Device-side read of the register starting at `address`, sign-extended if signed.
    ///
    /// # Panics
    /// If no register starts at `address` (a programming error: use [`address`] constants).
    pub fn value(&self, address: u16) -> i64 {
        let register = register_starting_at(address);
        let start = usize::from(register.address);
        decode(register, &self.bytes[start..start + usize::from(register.size)])
    }

    /// Device-side write of the register starting at `address` (no access or range rules;
    /// the value is truncated to the register's size).
    ///
    /// # Panics
    /// If no register starts at `address`.
    pub fn set_value(&mut self, address: u16, value: i64) {
        let register = register_starting_at(address);
        self.store(register, value);
    }

    /// Resets every RAM register to its default (what a reboot does); EEPROM is kept.
    pub fn reset_ram(&mut self) {
        for register in REGISTERS.iter().filter(|register| register.area == Area::Ram) {
            self.store(register, register.default);
        }
    }

    /// ID (7).
    pub fn id(&self) -> u8 {
        self.bytes[usize::from(address::ID)]
    }

    /// Operating Mode (11).
    pub fn operating_mode(&self) -> u8 {
        self.bytes[usize::from(address::OPERATING_MODE)]
    }

    /// Torque Enable (64) is 1.
    pub fn torque_enabled(&self) -> bool {
        self.bytes[usize::from(address::TORQUE_ENABLE)] == 1
    }

    /// Hardware Error Status (70) bit flags.
    pub fn hardware_error_status(&self) -> u8 {
        self.bytes[usize::from(address::HARDWARE_ERROR_STATUS)]
    }

    /// Status Return Level (68): 0 ping only, 1 ping and reads, 2 every instruction.
    pub fn status_return_level(&self) -> u8 {
        self.bytes[usize::from(address::STATUS_RETURN_LEVEL)]
    }

    /// Bus Watchdog (98) reads -1: the watchdog fired and goal writes are refused.
    pub fn watchdog_tripped(&self) -> bool {
        self.bytes[usize::from(address::BUS_WATCHDOG)] == WATCHDOG_TRIPPED
    }

    fn store(&mut self, register: &Register, value: i64) {
        let start = usize::from(register.address);
        let size = usize::from(register.size);
        self.bytes[start..start + size].copy_from_slice(&value.to_le_bytes()[..size]);
    }
}

fn register_starting_at(address: u16) -> &'static Register {
    register_at(address)
        .filter(|register| register.address == address)
        .unwrap_or_else(|| panic!("no register starts at address {address}"))
}

/// Little-endian value of one register's bytes, sign-extended when the register is signed.
fn decode(register: &Register, bytes: &[u8]) -> i64 {
    let mut raw = [0u8; 8];
    raw[..bytes.len()].copy_from_slice(bytes);
    let unsigned = i64::from_le_bytes(raw);
    if register.is_signed() {
        let shift = 64 - 8 * bytes.len() as u32;
        (unsigned << shift) >> shift
    } else {
        unsigned
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Factory defaults that host software relies on.
    #[test]
    fn defaults() {
        let table = ControlTable::with_id(5);
        assert_eq!(table.value(address::MODEL_NUMBER), 1090);
        assert_eq!(table.read(0, 2).unwrap(), &[0x42, 0x04]);
        assert_eq!(table.id(), 5);
        assert_eq!(table.value(address::BAUD_RATE), 1, "57 600 bit/s, the e-manual's initial value");
        assert_eq!(table.operating_mode(), POSITION_MODE);
        assert_eq!(table.value(address::TEMPERATURE_LIMIT), 72);
        assert_eq!(table.value(address::PWM_LIMIT), 885);
        assert!(!table.torque_enabled());
    }

    /// Multi-byte items are little-endian and signed ones sign-extend.
    #[test]
    fn little_endian_signed_values() {
        let mut table = ControlTable::default();
        table.set_value(address::PRESENT_LOAD, -25);
        assert_eq!(table.read(address::PRESENT_LOAD, 2).unwrap(), &[0xE7, 0xFF]);
        assert_eq!(table.value(address::PRESENT_LOAD), -25);
        table.write(address::GOAL_POSITION, &2048u32.to_le_bytes()).unwrap();
        assert_eq!(table.value(address::GOAL_POSITION), 2048);
    }

    /// EEPROM is locked while torque is on (Access), RAM is not.
    #[test]
    fn eeprom_locked_while_torque_on() {
        let mut table = ControlTable::default();
        table.write(address::TORQUE_ENABLE, &[1]).unwrap();
        assert_eq!(table.write(address::OPERATING_MODE, &[4]), Err(StatusError::Access));
        assert_eq!(table.write(address::RETURN_DELAY_TIME, &[0]), Err(StatusError::Access));
        table.write(address::PROFILE_VELOCITY, &100u32.to_le_bytes()).unwrap();
        table.write(address::TORQUE_ENABLE, &[0]).unwrap();
        table.write(address::OPERATING_MODE, &[4]).unwrap();
    }

    /// Read-only and reserved bytes refuse writes with Access; partial items with DataLength.
    #[test]
    fn read_only_reserved_and_partial_writes() {
        let mut table = ControlTable::default();
        assert_eq!(table.write(address::PRESENT_POSITION, &[0; 4]), Err(StatusError::Access));
        assert_eq!(table.write(address::MODEL_NUMBER, &[0; 2]), Err(StatusError::Access));
        assert_eq!(table.write(address::HARDWARE_ERROR_STATUS, &[0]), Err(StatusError::Access));
        assert_eq!(table.write(14, &[0]), Err(StatusError::Access), "reserved");
        assert_eq!(table.write(200, &[0]), Err(StatusError::Access), "past the table");
        assert_eq!(table.write(address::GOAL_POSITION, &[0; 2]), Err(StatusError::DataLength));
        assert_eq!(table.write(address::GOAL_POSITION + 1, &[0; 3]), Err(StatusError::DataLength));
        assert_eq!(table.read(140, 10), Err(StatusError::Access));
    }

    /// Values outside a register's range → DataRange; outside a configured limit → DataLimit.
    #[test]
    fn range_and_limit_errors() {
        let mut table = ControlTable::default();
        assert_eq!(table.write(address::OPERATING_MODE, &[2]), Err(StatusError::DataRange));
        assert_eq!(table.write(address::TORQUE_ENABLE, &[2]), Err(StatusError::DataRange));
        assert_eq!(table.write(address::GOAL_POSITION, &4096i32.to_le_bytes()), Err(StatusError::DataLimit));
        assert_eq!(table.write(address::GOAL_POSITION, &(-1i32).to_le_bytes()), Err(StatusError::DataLimit));
        table.write(address::OPERATING_MODE, &[4]).unwrap();
        table.write(address::GOAL_POSITION, &(-5000i32).to_le_bytes()).unwrap();
        assert_eq!(
            table.write(address::GOAL_POSITION, &2_000_000i32.to_le_bytes()),
            Err(StatusError::DataRange)
        );
    }

    /// A refused multi-register write changes nothing.
    #[test]
    fn refused_write_is_atomic() {
        let mut table = ControlTable::default();
        let before = table.clone();
        let mut data = 50u32.to_le_bytes().to_vec(); // Profile Velocity 112
        data.extend_from_slice(&9999i32.to_le_bytes()); // Goal Position 116: over the limit
        assert_eq!(table.write(address::PROFILE_VELOCITY, &data), Err(StatusError::DataLimit));
        assert_eq!(table, before);
    }

    /// Writing Operating Mode resets the profile registers (e-manual: set the mode first).
    #[test]
    fn operating_mode_write_resets_profiles() {
        let mut table = ControlTable::default();
        table.write(address::PROFILE_ACCELERATION, &20u32.to_le_bytes()).unwrap();
        table.write(address::PROFILE_VELOCITY, &100u32.to_le_bytes()).unwrap();
        table.write(address::OPERATING_MODE, &[POSITION_MODE]).unwrap();
        assert_eq!(table.value(address::PROFILE_ACCELERATION), 0);
        assert_eq!(table.value(address::PROFILE_VELOCITY), 0);
    }

    /// Torque cannot be enabled over a latched hardware error (ResultFail).
    #[test]
    fn torque_enable_refused_with_hardware_error() {
        let mut table = ControlTable::default();
        table.set_value(address::HARDWARE_ERROR_STATUS, 0x20);
        assert_eq!(table.write(address::TORQUE_ENABLE, &[1]), Err(StatusError::ResultFail));
        table.write(address::TORQUE_ENABLE, &[0]).unwrap();
    }

    /// After a watchdog trip goal writes are refused until Bus Watchdog is written to 0.
    #[test]
    fn tripped_watchdog_refuses_goals() {
        let mut table = ControlTable::default();
        table.set_value(address::BUS_WATCHDOG, i64::from(WATCHDOG_TRIPPED));
        assert_eq!(table.value(address::BUS_WATCHDOG), 255, "read as u8; -1 as i8");
        assert_eq!(table.write(address::GOAL_POSITION, &[0; 4]), Err(StatusError::DataRange));
        assert_eq!(table.write(address::GOAL_PWM, &[0; 2]), Err(StatusError::DataRange));
        assert_eq!(table.write(address::BUS_WATCHDOG, &[5]), Err(StatusError::DataRange));
        table.write(address::BUS_WATCHDOG, &[0]).unwrap();
        table.write(address::GOAL_POSITION, &[0; 4]).unwrap();
    }

    /// Reboot's RAM reset keeps EEPROM.
    #[test]
    fn reset_ram_keeps_eeprom() {
        let mut table = ControlTable::with_id(9);
        table.write(address::RETURN_DELAY_TIME, &[0]).unwrap();
        table.write(address::TORQUE_ENABLE, &[1]).unwrap();
        table.reset_ram();
        assert!(!table.torque_enabled());
        assert_eq!(table.id(), 9);
        assert_eq!(table.value(address::RETURN_DELAY_TIME), 0);
    }
}
