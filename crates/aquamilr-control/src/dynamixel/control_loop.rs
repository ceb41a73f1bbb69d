//! The fixed-rate control loop on the robot: read, decide, command, log, on a deadline grid.

use crate::actuator::CableActuator;
use crate::cable::CablePair;
use crate::controller::Controller;
use crate::gait::JOINT_COUNT;

use super::clock::Clock;
use super::error::{DynamixelError, FaultCause, ShutdownReport};
use super::pulley::joint_angle_rad;
use super::robot::DynamixelRobot;
use super::tally::ReplyTally;
use aquamilr_xl430::STALL_TORQUE_NM;

/// What happened in one control tick. Field names follow the simulator's `TickRecord`, so a
/// sink can write the same `trajectory.csv` columns.
#[derive(Clone, Debug, PartialEq)]
pub struct TickLog {
    /// Tick index on the schedule (gaps where ticks were skipped after an overrun).
    pub tick: u64,
    /// Scheduled time of the tick since the run started, `tick / rate_hz`, s.
    pub t_s: f64,
    /// Suggested angle of joints 1..=5, rad.
    pub alpha_suggested_rad: [f64; JOINT_COUNT],
    /// Joint angle inferred from the two actual cable lengths (midpoint of the interval they
    /// leave free; exact with both taut), rad; NaN if neither cable bounds it.
    pub alpha_rad: [f64; JOINT_COUNT],
    /// G applied to joints 1..=5.
    pub g: [f64; JOINT_COUNT],
    /// Whether each joint's G is held raised by the feedback controller (eq. 4's hold).
    pub g_held: [bool; JOINT_COUNT],
    /// Goal cable lengths as sent (after the joint-range and encoder clamps), m.
    pub goal_m: [CablePair<f64>; JOINT_COUNT],
    /// Actual cable lengths from Present Position, m.
    pub cable_m: [CablePair<f64>; JOINT_COUNT],
    /// Present Load / 1000, signed, as the controller read it.
    pub load: [CablePair<f64>; JOINT_COUNT],
    /// Torque estimate `|load| * 1.4 N m` (stall torque), N m.
    pub shaft_torque_nm: [CablePair<f64>; JOINT_COUNT],
    /// Consecutive missed reads of every servo after this tick's read (0 = fresh reading).
    pub missed_reads: [CablePair<u32>; JOINT_COUNT],
    /// How far past its deadline (the next tick's scheduled time) this tick finished, s; 0 if on time.
    pub overrun_s: f64,
}

/// Where tick logs go; the caller decides the format (the CLI writes CSV).
pub trait LogSink {
    /// Receives one tick.
    fn record(&mut self, log: &TickLog);

    /// Asked before every tick: `true` ends the run cleanly (e.g. on Ctrl-C).
    fn stop_requested(&self) -> bool {
        false
    }
}

impl LogSink for Vec<TickLog> {
    fn record(&mut self, log: &TickLog) {
        self.push(log.clone());
    }
}

/// A tick that finished after its deadline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Overrun {
    /// The late tick.
    pub tick: u64,
    /// Its scheduled time, s.
    pub t_s: f64,
    /// How late it finished, s.
    pub overrun_s: f64,
    /// Scheduled ticks skipped after it, to get back on the grid.
    pub skipped_ticks: u64,
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum RunOutcome {
    /// Every tick of the duration ran.
    Completed,
    /// The sink asked to stop before tick `tick`.
    Stopped {
        /// The tick that did not run.
        tick: u64,
    },
    /// The robot faulted in tick `tick` (which was not logged).
    Faulted {
        /// The tick.
        tick: u64,
        /// Its scheduled time, s.
        t_s: f64,
        /// Why.
        cause: FaultCause,
    },
}

/// The result of [`run`]: the robot has been shut down.
#[derive(Clone, Debug, PartialEq)]
pub struct RunReport {
    /// How it ended.
    pub outcome: RunOutcome,
    /// Ticks run and logged.
    pub ticks_run: u64,
    /// Ticks that overran their deadline, in order.
    pub overruns: Vec<Overrun>,
    /// How every servo's replies went during start-up.
    pub start_up_replies: ReplyTally,
    /// How every servo's replies went during the run, to its end or its fault (the shutdown's
    /// read-backs not included).
    pub replies: ReplyTally,
    /// The safe shutdown at the end (or at the fault).
    pub shutdown: ShutdownReport,
}

/// Runs `controller` on `robot` for `duration_s` at the robot's `rate_hz`, then shuts it down.
///
/// Tick k is scheduled at `origin + k / rate_hz` (origin = `clock.now_s()` at the call) and the
/// controller sees `t_s = k / rate_hz`. Each tick sleeps until its time, reads (each bus
/// exchange has its own deadline, so an absent servo costs at most the read budget, not the
/// tick), decides, commands and logs. Its deadline is the next tick's time: a tick that finishes
/// later is reported as an [`Overrun`] and the ticks whose time has passed are skipped, so the
/// schedule never drifts and never bursts. A fault ends the run (the robot has already shut
/// down); so does `sink.stop_requested()`.
pub fn run<K: Clock, S: LogSink>(
    controller: &mut Controller,
    mut robot: DynamixelRobot,
    clock: &mut K,
    duration_s: f64,
    sink: &mut S,
) -> RunReport {
    let rate_hz = robot.config().rate_hz;
    let origin_s = clock.now_s();
    let geometry = *robot.geometry();
    let mut tick: u64 = 0;
    let mut ticks_run = 0;
    let mut overruns = Vec::new();
    let outcome = loop {
        // k / rate is exactly rounded: tick 12 at 20 Hz is 0.6 s, not 12 * 0.05 = 0.600...01.
        let t_s = tick as f64 / rate_hz;
        if t_s >= duration_s {
            break RunOutcome::Completed;
        }
        if sink.stop_requested() {
            break RunOutcome::Stopped { tick };
        }
        clock.sleep_until(origin_s + t_s);
        let reading = match robot.read() {
            Ok(reading) => reading,
            Err(error) => break faulted(tick, t_s, error),
        };
        let decision = controller.tick(t_s, &reading);
        if let Err(error) = robot.command(&decision.goals_m) {
            break faulted(tick, t_s, error);
        }
        let finished_s = clock.now_s() - origin_s;
        let overrun_s = (finished_s - (tick + 1) as f64 / rate_hz).max(0.0);
        let next_tick = if overrun_s > 0.0 { (finished_s * rate_hz).floor() as u64 + 1 } else { tick + 1 };
        if overrun_s > 0.0 {
            overruns.push(Overrun { tick, t_s, overrun_s, skipped_ticks: next_tick - tick - 1 });
        }
        let cable_m = reading.map(|pair| pair.map(|servo| servo.cable_length_m));
        let load = reading.map(|pair| pair.map(|servo| servo.load_fraction));
        sink.record(&TickLog {
            tick,
            t_s,
            alpha_suggested_rad: decision.alpha_suggested_rad,
            alpha_rad: cable_m.map(|lengths| joint_angle_rad(&geometry, lengths)),
            g: decision.g,
            g_held: decision.g_held,
            goal_m: robot.commanded_m(),
            cable_m,
            load,
            shaft_torque_nm: load.map(|pair| pair.map(|fraction| fraction.abs() * STALL_TORQUE_NM)),
            missed_reads: robot.missed_reads(),
            overrun_s,
        });
        ticks_run += 1;
        tick = next_tick;
    };
    let start_up_replies = robot.start_up_replies().clone();
    let replies = robot.replies().clone();
    RunReport { outcome, ticks_run, overruns, start_up_replies, replies, shutdown: robot.shut_down() }
}

fn faulted(tick: u64, t_s: f64, error: DynamixelError) -> RunOutcome {
    let cause = match error {
        DynamixelError::Fault { cause, .. } => *cause,
        other => FaultCause::Port(super::transfer::ReplyFault::Port(other.to_string())),
    };
    RunOutcome::Faulted { tick, t_s, cause }
}
