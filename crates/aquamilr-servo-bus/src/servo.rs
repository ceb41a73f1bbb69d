//! One virtual 2XL430-W250 axis: control table, firmware behaviour (watchdog, errors, reboot), motor.

use crate::axis::{AxisModel, SpeedLimitedAxis};
use crate::faults::ServoFaults;
use crate::status_error::{ALERT_BIT, StatusError};
use crate::table::ControlTable;
use crate::tally::ServoTally;
use aquamilr_xl430::{WATCHDOG_TRIPPED, WATCHDOG_UNIT_MS, address};

/// Slack on time comparisons so that sums of float steps trip on time (s).
const TIME_EPSILON_S: f64 = 1e-9;

/// One servo ID on the bus.
pub struct VirtualServo {
    /// The control table the host reads and writes.
    pub table: ControlTable,
    /// Injected faults.
    pub faults: ServoFaults,
    /// What the host asked of it and what it answered.
    pub tally: ServoTally,
    /// The motor model behind the table.
    axis: Box<dyn AxisModel>,
    /// Bus time of the last instruction addressed to this servo (s), or of the last step with
    /// the watchdog idle.
    last_contact_s: f64,
}

impl std::fmt::Debug for VirtualServo {
    fn fmt(&self, formatter: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        formatter
            .debug_struct("VirtualServo")
            .field("id", &self.table.id())
            .field("faults", &self.faults)
            .field("last_contact_s", &self.last_contact_s)
            .finish_non_exhaustive()
    }
}

impl VirtualServo {
    /// A servo with factory defaults, the given ID and the default [`SpeedLimitedAxis`].
    pub fn new(id: u8) -> Self {
        Self::with_axis(id, Box::new(SpeedLimitedAxis::default()))
    }

    /// A servo with factory defaults, the given ID and a custom motor model.
    pub fn with_axis(id: u8, axis: Box<dyn AxisModel>) -> Self {
        Self::powered_up(ControlTable::with_id(id), axis)
    }

    /// A servo that powers up with `table` (its ID and stored settings) and a motor model.
    pub fn powered_up(table: ControlTable, axis: Box<dyn AxisModel>) -> Self {
        VirtualServo {
            table,
            faults: ServoFaults::default(),
            tally: ServoTally::default(),
            axis,
            last_contact_s: 0.0,
        }
    }

    /// Current ID (register 7).
    pub fn id(&self) -> u8 {
        self.table.id()
    }

    /// Replaces the motor model.
    pub fn set_axis_model(&mut self, axis: Box<dyn AxisModel>) {
        self.axis = axis;
    }

    /// Latches the injected hardware condition: sets its bits, forces torque off.
    pub(crate) fn apply_faults(&mut self) {
        let bits = self.faults.hardware_error_bits;
        if bits != 0 {
            let latched = self.table.hardware_error_status() | bits;
            self.table.set_value(address::HARDWARE_ERROR_STATUS, i64::from(latched));
        }
        if self.table.hardware_error_status() != 0 {
            self.table.set_value(address::TORQUE_ENABLE, 0);
        }
    }

    /// Records that an instruction addressed to this servo arrived at `now_s`.
    pub(crate) fn touch(&mut self, now_s: f64) {
        self.last_contact_s = now_s;
    }

    /// Steps firmware and motor from `now_s - dt_s` to `now_s`: latch faults, run the Bus
    /// Watchdog, advance the motor model, update Realtime Tick.
    pub fn advance(&mut self, now_s: f64, dt_s: f64) {
        self.apply_faults();
        let watchdog = self.table.value(address::BUS_WATCHDOG);
        let armed = self.table.torque_enabled() && (1..=127).contains(&watchdog);
        if !armed {
            self.last_contact_s = now_s;
        } else if now_s - self.last_contact_s + TIME_EPSILON_S
            >= watchdog as f64 * f64::from(WATCHDOG_UNIT_MS) / 1000.0
        {
            self.trip_watchdog();
        }
        self.axis.advance(&mut self.table, dt_s);
        let tick_ms = (now_s * 1000.0).floor() as i64 % 32768;
        self.table.set_value(address::REALTIME_TICK, tick_ms);
    }

    /// The watchdog fired: stop (goals := present state) and mark register 98 as -1.
    fn trip_watchdog(&mut self) {
        let present = self.table.value(address::PRESENT_POSITION);
        self.table.set_value(address::GOAL_POSITION, present);
        self.table.set_value(address::GOAL_VELOCITY, 0);
        self.table.set_value(address::GOAL_PWM, 0);
        self.table.set_value(address::BUS_WATCHDOG, i64::from(WATCHDOG_TRIPPED));
    }

    /// The ERR byte for an outcome: the code, plus the alert bit if a hardware error is latched.
    pub(crate) fn error_byte(&self, outcome: Result<(), StatusError>) -> u8 {
        let code = outcome.err().map_or(0, StatusError::code);
        if self.table.hardware_error_status() != 0 { code | ALERT_BIT } else { code }
    }

    /// Reboot: RAM to defaults (torque off, hardware error cleared, watchdog off), Present Position
    /// kept within one turn, Goal Position := Present Position.
    pub(crate) fn reboot(&mut self, now_s: f64) {
        let turn_ticks = self.table.value(address::PRESENT_POSITION).rem_euclid(4096);
        self.table.reset_ram();
        self.table.set_value(address::PRESENT_POSITION, turn_ticks);
        self.table.set_value(address::GOAL_POSITION, turn_ticks);
        self.last_contact_s = now_s;
        self.apply_faults();
    }
}
