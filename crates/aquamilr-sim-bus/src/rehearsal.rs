//! A rehearsal: the simulated robot driven by a host over the bus, in the host's time, judged
//! by the trial rules of `aquamilr run`. Pure: the time is given, nothing sleeps or reads a
//! clock (the real-time thread around it is [`LiveRobot`](crate::LiveRobot)'s).
//!
//! The trial starts when the host first switches a servo's torque on (until then the body
//! floats still at the start pose of its seed). From then on the physics is brought, in whole
//! `sim.dt_s` steps, to the time it is given; every control period of the scenario
//! (`control.rate_hz`) the body is recorded as a [`TickRecord`] and judged (traversed, jammed,
//! motor failure, timeout). The goals are the host's, so the record's suggested angles and G
//! are unknown (NaN). Once the trial is decided the physics goes on, so the servos keep
//! answering, but nothing more is recorded.

use std::convert::Infallible;

use aquamilr_control::dynamixel::CableServo;
use aquamilr_control::dynamixel::slots::SERVO_COUNT;
use aquamilr_control::{CableActuator, JOINT_COUNT, Plant, Tick, TickRecord};
use aquamilr_sim::{Judge, Model, Outcome, Pose2, SimRobot, TrialResult, World};

use crate::robot::{AxisCommand, AxisState, Drives};

/// Times the physics fell behind the time it was given by more than one control period, and
/// caught up in whole steps: the host did not run it (a busy or suspended machine).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HostStalls {
    /// How many.
    pub count: u64,
    /// The longest, s: how late the physics was when it ran again.
    pub longest_s: f64,
}

/// How a rehearsal's trial ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TrialEnd {
    /// By the trial rules: the outcome is the judge's.
    Decided,
    /// Stopped (Ctrl-C, SIGTERM) before the rules decided it: the trial ends at its last tick
    /// as a timeout, the rehearsal's length being its time limit.
    Stopped,
}

/// A rehearsal's trial, as `aquamilr run` reports one, with the host stalls.
#[derive(Clone, Debug, PartialEq)]
pub struct RehearsalRecord {
    /// The trial: seed, outcome, start and end, distance, duration, physics steps.
    pub result: TrialResult,
    /// Whether the rules decided it or a stop cut it short.
    pub end: TrialEnd,
    /// The host stalls the physics caught up after, up to the trial's end.
    pub stalls: HostStalls,
    /// Every tick recorded, for `trajectory.csv` and the replay.
    pub ticks: Vec<TickRecord>,
}

/// What a rehearsal shows while it runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// Trial time, s; `None` before the host switched torque on.
    pub t_s: Option<f64>,
    /// The head now.
    pub head: Pose2,
    /// The head's distance from where the trial started, m.
    pub distance_m: f64,
    /// The outcome and the trial time it was decided at, once decided.
    pub decided: Option<(Outcome, f64)>,
    /// The host stalls so far.
    pub stalls: HostStalls,
}

/// The simulated robot of a rehearsal and its judge.
pub struct Rehearsal<'m> {
    model: &'m Model,
    robot: SimRobot<'m>,
    drives: Drives,
    judge: Judge<'m, Vec<TickRecord>>,
    seed: u64,
    /// The time given when the host first switched torque on, s.
    started_at_s: Option<f64>,
    /// Host stalls until the trial was decided, and after.
    stalls: HostStalls,
    /// Stalls as they stood when the trial was decided.
    stalls_when_decided: HostStalls,
    /// Physics steps taken when the trial was decided.
    steps_when_decided: u64,
}

impl<'m> Rehearsal<'m> {
    /// The robot of `model` in `world` (its trial's start), its servos `servos` (bus order),
    /// every servo off; trial seed `seed`.
    pub fn new(model: &'m Model, world: World, servos: [CableServo; SERVO_COUNT], seed: u64) -> Self {
        let drives = Drives::new(servos, &world);
        Self {
            model,
            robot: SimRobot::from_world(model, world),
            drives,
            judge: Judge::new(model, Vec::new()),
            seed,
            started_at_s: None,
            stalls: HostStalls::default(),
            stalls_when_decided: HostStalls::default(),
            steps_when_decided: 0,
        }
    }

    /// Axis `slot`'s command, from now on.
    pub fn post(&mut self, slot: usize, command: AxisCommand) {
        self.drives.post(slot, command, &self.robot.world);
    }

    /// What axis `slot` reads now (an overload trip once per stall).
    pub fn state(&mut self, slot: usize) -> AxisState {
        self.drives.state(slot, self.model, &self.robot.world)
    }

    /// Brings the physics to `now_s` (the caller's clock): before the trial, starts it if a
    /// servo drives; during and after it, steps whole steps up to the trial time `now_s` is,
    /// recording and judging each control tick, and counts a host stall if the physics was
    /// more than one control period late.
    pub fn advance_to(&mut self, now_s: f64) {
        let Some(started_at_s) = self.started_at_s else {
            if self.drives.any_driving() {
                self.started_at_s = Some(now_s);
                self.record_tick();
            }
            return;
        };
        let dt_s = self.model.dt_s();
        let t_s = now_s - started_at_s;
        let due = self.model.steps_due(t_s);
        if due <= self.robot.steps {
            return;
        }
        let late_s = t_s - (self.robot.steps + 1) as f64 * dt_s;
        if late_s > self.model.tick_s {
            self.stalls.count += 1;
            self.stalls.longest_s = self.stalls.longest_s.max(late_s);
        }
        while self.robot.steps < due {
            self.robot.world.set_goals(&self.drives.goals_m());
            self.robot.world.step(self.model);
            self.robot.steps += 1;
            if self.robot.steps % self.model.steps_per_tick as u64 == 0 {
                self.record_tick();
            }
        }
    }

    /// The time of the physics' next step on the caller's clock, s; `None` before the trial.
    pub fn next_step_s(&self) -> Option<f64> {
        self.started_at_s.map(|start| start + (self.robot.steps + 1) as f64 * self.model.dt_s())
    }

    /// Records and judges the tick the physics is at, unless the trial is decided.
    fn record_tick(&mut self) {
        if self.judge.decided().is_some() {
            return;
        }
        let steps_per_tick = self.model.steps_per_tick as u64;
        let tick = self.robot.steps / steps_per_tick;
        let t_s = tick as f64 * self.model.tick_s;
        let reading = match self.robot.read() {
            Ok(reading) => reading,
            Err(never) => match never {},
        };
        let decision = Tick {
            t_s,
            alpha_suggested_rad: [f64::NAN; JOINT_COUNT],
            g: [f64::NAN; JOINT_COUNT],
            g_held: [false; JOINT_COUNT],
            goals_m: self.drives.goals_m(),
        };
        // The simulated robot observes no bus of its own: the record's bus is None, as in a trial.
        let record = self.robot.observe(&decision, &reading).record(tick, t_s, &decision, &reading, 0.0);
        let recorded: Result<bool, Infallible> = aquamilr_control::Sink::record(&mut self.judge, &record);
        let _go_on_is_the_judges = recorded;
        if self.judge.decided().is_some() {
            self.stalls_when_decided = self.stalls;
            self.steps_when_decided = self.robot.steps;
        }
    }

    /// Whether the trial rules have decided the trial.
    pub fn is_decided(&self) -> bool {
        self.judge.decided().is_some()
    }

    /// What the rehearsal shows now.
    pub fn progress(&self) -> Progress {
        let head = self.robot.world.segment_poses()[0];
        let start = self.judge.heads().first().copied().unwrap_or(head);
        Progress {
            t_s: self.started_at_s.map(|_| self.robot.steps as f64 * self.model.dt_s()),
            head,
            distance_m: start.distance_m(&head),
            decided: self.judge.decided().map(|(outcome, t_s, _)| (outcome, t_s)),
            stalls: self.stalls,
        }
    }

    /// The trial as it stands: decided, or (if stopped now) a timeout at its last tick; `None`
    /// if it never started.
    pub fn record(&self) -> Option<RehearsalRecord> {
        let ticks = self.judge.sink();
        if let Some(result) = self.judge.result(self.seed, self.steps_when_decided) {
            return Some(RehearsalRecord {
                result,
                end: TrialEnd::Decided,
                stalls: self.stalls_when_decided,
                ticks: ticks.clone(),
            });
        }
        let (first, last) = (ticks.first()?, ticks.last()?);
        let (start, end) = (first.body().head, last.body().head);
        let distance_m = start.distance_m(&end);
        let duration_s = last.t_s;
        let result = TrialResult {
            seed: self.seed,
            outcome: Outcome::Timeout,
            start,
            end,
            distance_m,
            duration_s,
            mean_speed_m_s: if duration_s > 0.0 { distance_m / duration_s } else { 0.0 },
            steps: self.robot.steps,
        };
        Some(RehearsalRecord { result, end: TrialEnd::Stopped, stalls: self.stalls, ticks: ticks.clone() })
    }
}

#[cfg(test)]
mod tests {
    use aquamilr_control::dynamixel::RobotConfig;
    use aquamilr_sim::{Scenario, TrialResult};

    use super::*;
    use crate::pulleys::cable_servos;
    use crate::robot::start_world_with;

    /// Open water, trials of 3 s.
    fn model() -> Model {
        let scenario = Scenario::from_value(serde_json::json!({
            "lattice": {"layout": "none"},
            "trial": {"max_time_s": 3.0}
        }))
        .unwrap();
        Model::new(&scenario)
    }

    fn rehearsal(model: &Model) -> Rehearsal<'_> {
        let robot = RobotConfig::default();
        let world = start_world_with(model, &robot, 4).unwrap();
        Rehearsal::new(model, world, cable_servos(&robot, &model.geometry), 4)
    }

    fn torque_on(rehearsal: &mut Rehearsal<'_>) {
        for slot in 0..SERVO_COUNT {
            let goal_ticks = rehearsal.drives.servos()[slot].zero_offset_ticks;
            rehearsal.post(slot, AxisCommand { torque_enabled: true, goal_ticks });
        }
    }

    /// Nothing moves and nothing is recorded before the host switches torque on; then the
    /// trial's clock starts at that moment, and the physics follows the given time in whole
    /// 5 ms steps, one record per 50 ms tick.
    #[test]
    fn the_trial_starts_at_torque_on_and_follows_the_given_time() {
        let model = model();
        let mut rehearsal = rehearsal(&model);
        rehearsal.advance_to(7.0);
        assert_eq!(rehearsal.progress().t_s, None);
        assert!(rehearsal.record().is_none(), "no trial before torque on");
        torque_on(&mut rehearsal);
        rehearsal.advance_to(10.0);
        rehearsal.advance_to(10.0123);
        assert_eq!(rehearsal.robot.steps, 2, "12.3 ms: two whole steps");
        assert!((rehearsal.next_step_s().unwrap() - 10.015).abs() < 1e-9);
        for k in 3..=100 {
            rehearsal.advance_to(10.0 + f64::from(k) * 0.005);
        }
        assert_eq!(rehearsal.robot.steps, 100);
        let ticks = rehearsal.judge.sink();
        assert_eq!(ticks.iter().map(|tick| tick.tick).collect::<Vec<_>>(), (0..=10).collect::<Vec<_>>());
        assert_eq!(ticks[4].t_s, 4.0 * 0.05);
        assert!(ticks[4].g[0].is_nan() && ticks[4].alpha_suggested_rad[0].is_nan(), "the host's goals");
        assert_eq!(rehearsal.progress().stalls, HostStalls::default(), "on time: no stall");
    }

    /// Time given late by more than a control period is a host stall: it is counted with its
    /// length, and the physics catches up in whole steps (no time is dropped).
    #[test]
    fn a_late_physics_counts_a_stall_and_catches_up() {
        let model = model();
        let mut rehearsal = rehearsal(&model);
        torque_on(&mut rehearsal);
        for k in 0..=20 {
            rehearsal.advance_to(f64::from(k) * 0.005);
        }
        rehearsal.advance_to(0.14);
        assert_eq!(rehearsal.progress().stalls.count, 0, "35 ms late is within a tick");
        rehearsal.advance_to(0.5);
        let stalls = rehearsal.progress().stalls;
        assert_eq!(stalls.count, 1);
        assert!((stalls.longest_s - 0.355).abs() < 1e-9, "{stalls:?}");
        assert_eq!(rehearsal.robot.steps, 100, "caught up to 0.5 s");
        assert_eq!(rehearsal.judge.sink().len(), 11, "every tick of the stall recorded");
    }

    /// The trial is judged by `aquamilr run`'s rules: idle servos in open water neither move
    /// nor traverse, and the trial times out at its 3 s limit; the physics goes on after it,
    /// recording nothing more. Stopped before a decision, the trial ends at its last tick.
    #[test]
    fn the_trial_rules_decide_and_a_stop_cuts_it_short() {
        let model = model();
        let mut rehearsal = rehearsal(&model);
        torque_on(&mut rehearsal);
        rehearsal.advance_to(0.0);
        rehearsal.advance_to(1.234);
        let stopped = rehearsal.record().unwrap();
        assert_eq!(stopped.end, TrialEnd::Stopped);
        assert_eq!(stopped.result.outcome, Outcome::Timeout);
        assert!((stopped.result.duration_s - 1.2).abs() < 1e-9, "its last tick");
        rehearsal.advance_to(5.0);
        let decided = rehearsal.record().unwrap();
        assert_eq!(decided.end, TrialEnd::Decided);
        let TrialResult { outcome, duration_s, steps, .. } = decided.result;
        assert_eq!((outcome, steps), (Outcome::Timeout, 600));
        assert!((duration_s - 3.0).abs() < 1e-9);
        assert_eq!(decided.ticks.len(), 61);
        assert_eq!(rehearsal.robot.steps, 1000, "the physics went on");
        assert!(
            matches!(rehearsal.progress().decided, Some((Outcome::Timeout, t_s)) if (t_s - 3.0).abs() < 1e-9)
        );
    }
}
