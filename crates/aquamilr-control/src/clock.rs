//! The control loop's injected time: the real clock on the robot, a manual one in tests.

use std::time::{Duration, Instant};

/// Where the control loop gets its time and how it waits.
pub trait Clock {
    /// Time since the clock's origin, s.
    fn now_s(&self) -> f64;

    /// Returns once `now_s() >= t_s` (at once if that time has passed).
    fn sleep_until(&mut self, t_s: f64);
}

/// Wall time from a monotonic [`Instant`], origin at construction.
#[derive(Clone, Copy, Debug)]
pub struct RealTimeClock {
    origin: Instant,
}

impl RealTimeClock {
    /// A clock reading 0 now.
    pub fn new() -> Self {
        Self { origin: Instant::now() }
    }
}

impl Default for RealTimeClock {
    fn default() -> Self {
        Self::new()
    }
}

impl Clock for RealTimeClock {
    fn now_s(&self) -> f64 {
        self.origin.elapsed().as_secs_f64()
    }

    fn sleep_until(&mut self, t_s: f64) {
        let wait_s = t_s - self.now_s();
        if wait_s > 0.0 {
            std::thread::sleep(Duration::from_secs_f64(wait_s));
        }
    }
}

/// Time that moves only when told: `sleep_until` jumps to the wake time, and nothing else
/// moves it (I/O takes no time), so schedules are exact and tests deterministic.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ManualClock {
    /// The current time, s.
    pub now_s: f64,
}

impl Clock for ManualClock {
    fn now_s(&self) -> f64 {
        self.now_s
    }

    fn sleep_until(&mut self, t_s: f64) {
        self.now_s = self.now_s.max(t_s);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn manual_clock_jumps_forward_only() {
        let mut clock = ManualClock::default();
        clock.sleep_until(0.25);
        assert_eq!(clock.now_s(), 0.25);
        clock.sleep_until(0.1);
        assert_eq!(clock.now_s(), 0.25);
    }

    #[test]
    fn real_time_clock_sleeps_until_the_time_and_not_for_the_past() {
        let mut clock = RealTimeClock::new();
        // A time in the past returns (a negative sleep would panic in Duration).
        clock.sleep_until(-1.0);
        let before_s = clock.now_s();
        let wake_s = before_s + 0.005;
        clock.sleep_until(wake_s);
        assert!(clock.now_s() >= wake_s, "woke at {} s, before {wake_s} s", clock.now_s());
    }
}
