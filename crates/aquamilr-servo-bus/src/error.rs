//! The crate's one error enum, for misuse of the bus and for transport failures.

/// What can go wrong building, driving or serving a virtual bus.
///
/// Protocol-level refusals that a real servo reports in its status packet are not
/// errors of this crate: they are [`crate::StatusError`] codes sent on the wire.
#[derive(Debug, thiserror::Error)]
pub enum BusError {
    /// A servo ID outside the device range 0..=252 (253..=255 are reserved; 0xFE is broadcast).
    #[error("servo id {0} is not a device id (0..=252)")]
    InvalidId(u8),

    /// Two servos configured with the same ID.
    #[error("servo id {0} appears twice on the bus")]
    DuplicateId(u8),

    /// A stored setting the servo would refuse (a value out of range, a mode it does not have).
    #[error("{register} = {value} cannot be stored in a 2XL430's EEPROM ({refusal})")]
    InvalidEeprom {
        /// The register's e-manual name, e.g. `Operating Mode`.
        register: &'static str,
        /// The value asked for.
        value: i64,
        /// How the servo refuses it.
        refusal: crate::StatusError,
    },

    /// A call named an ID that no servo on the bus has.
    #[error("no servo with id {0} on the bus")]
    UnknownServo(u8),

    /// A line-noise fraction outside [0, 1].
    #[error("spoiled_fraction {0} is not a fraction in [0, 1]")]
    InvalidSpoiledFraction(f64),

    /// Bytes that do not form a Protocol 2.0 packet.
    #[error("malformed packet: {0}")]
    MalformedPacket(&'static str),

    /// A packet whose CRC does not match its bytes.
    #[error("packet CRC mismatch: received {received:#06x}, computed {computed:#06x}")]
    CrcMismatch {
        /// The CRC carried by the packet.
        received: u16,
        /// The CRC computed over the packet's bytes.
        computed: u16,
    },

    /// Reading or writing the byte stream (or opening the pseudo-terminal) failed.
    #[error("serial I/O failed: {0}")]
    Io(#[from] std::io::Error),

    /// The background server thread panicked.
    #[error("the bus server thread panicked")]
    ServerPanicked,
}
