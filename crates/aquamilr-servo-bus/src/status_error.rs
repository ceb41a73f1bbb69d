//! Status-packet error codes of Protocol 2.0 (the ERR byte's low 7 bits) and the alert bit.

/// Bit 7 of the ERR byte: the device has a latched hardware error (see Hardware Error Status).
pub const ALERT_BIT: u8 = 0x80;

/// Why a device refused an instruction; sent as the low 7 bits of the status ERR byte.
///
/// Meanings follow the ROBOTIS e-manual (Protocol 2.0, "Status Packet").
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StatusError {
    /// 1: the instruction failed (here: Torque Enable while a hardware error is latched).
    ResultFail,
    /// 2: undefined instruction (or Action without Reg Write).
    Instruction,
    /// 3: the instruction packet's CRC does not match.
    Crc,
    /// 4: a value outside the register's range (or a goal write after a watchdog trip).
    DataRange,
    /// 5: data shorter than the register (partial register write) or malformed parameters.
    DataLength,
    /// 6: a value outside a configured limit (Goal Position outside the position limits).
    DataLimit,
    /// 7: read-only/undefined address, or an EEPROM write while torque is on.
    Access,
}

impl StatusError {
    /// The code as sent in the ERR byte (1..=7).
    pub fn code(self) -> u8 {
        match self {
            StatusError::ResultFail => 1,
            StatusError::Instruction => 2,
            StatusError::Crc => 3,
            StatusError::DataRange => 4,
            StatusError::DataLength => 5,
            StatusError::DataLimit => 6,
            StatusError::Access => 7,
        }
    }
}

impl std::fmt::Display for StatusError {
    /// The e-manual's name of the error, e.g. `Data Limit Error`.
    fn fmt(&self, formatter: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        formatter.write_str(match self {
            StatusError::ResultFail => "Result Fail",
            StatusError::Instruction => "Instruction Error",
            StatusError::Crc => "CRC Error",
            StatusError::DataRange => "Data Range Error",
            StatusError::DataLength => "Data Length Error",
            StatusError::DataLimit => "Data Limit Error",
            StatusError::Access => "Access Error",
        })
    }
}
