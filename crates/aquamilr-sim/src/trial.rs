//! The trial protocol of the paper: a random start clear of every post, the controller at its
//! rate, and the end as traversed, jammed, motor failure or timeout.

use std::convert::Infallible;

use aquamilr_control::control_loop::{self, LoopEnd, Observation, Plant, Schedule};
use aquamilr_control::{
    BodyRecord, CableActuator, CableGoals, CablePair, Controller, JOINT_COUNT, RobotReading, ServoReading,
    Side, Sink, Tick, TickRecord,
};
use parry2d_f64::math::{Pose, Vector};
use parry2d_f64::shape::{Ball, Capsule};
use rand::RngExt;

use crate::body::{Pose2, centred_poses};
use crate::error::SimError;
use crate::hull::segment_hull;
use crate::model::Model;
use crate::record::{Outcome, TrialResult};
use crate::scenario::SEGMENT_COUNT;
use crate::seed::{Stream, rng};
use crate::world::World;

/// Where a trial starts.
#[derive(Clone, Debug, PartialEq)]
pub struct Start {
    /// Every segment's pose, head first.
    pub poses: [Pose2; SEGMENT_COUNT],
    /// Joint angles (the t = 0 gait shape), rad.
    pub alpha_rad: [f64; JOINT_COUNT],
}

/// Whether the hull at `poses` keeps `clearance_m` from every post.
pub fn clear_of_posts(model: &Model, poses: &[Pose2; SEGMENT_COUNT], clearance_m: f64) -> bool {
    let post = Ball::new(model.post_radius_m());
    poses.iter().enumerate().all(|(k, pose)| {
        let shape = segment_hull(model, k);
        let hull =
            Capsule::new(Vector::new(shape.back_m, 0.0), Vector::new(shape.front_m, 0.0), shape.radius_m);
        let at = Pose::new(Vector::new(pose.x_m, pose.y_m), pose.heading_rad);
        let reach = shape.reach_m() + model.post_radius_m() + clearance_m;
        model.posts_m.iter().all(|centre| {
            if (centre[0] - pose.x_m).hypot(centre[1] - pose.y_m) > reach {
                return true;
            }
            let post_at = Pose::new(Vector::new(centre[0], centre[1]), 0.0);
            parry2d_f64::query::distance(&at, &hull, &post_at, &post)
                .map(|d| d.distance > clearance_m)
                .unwrap_or(false)
        })
    })
}

/// Draws the start: the body in its t = 0 gait shape, its centre uniform in the region less
/// `trial.start_margin_m`, its heading uniform, redrawn until clear of every post.
pub fn place(model: &Model, seed: u64) -> Result<Start, SimError> {
    let trial = &model.scenario.trial;
    let [width, height] = model.scenario.lattice.region_m;
    let margin = trial.start_margin_m;
    let alpha_rad = model.controller.gait.suggested_angles_rad(0.0);
    let lengths = model.segment_lengths_m();
    let mut rng = rng(seed, Stream::Placement);
    for _ in 0..trial.placement_attempts {
        let centre = [rng.random_range(margin..=width - margin), rng.random_range(margin..=height - margin)];
        let heading = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
        let poses = centred_poses(&lengths, centre, heading, &alpha_rad);
        if clear_of_posts(model, &poses, trial.start_clearance_m) {
            return Ok(Start { poses, alpha_rad });
        }
    }
    Err(SimError::Placement { attempts: trial.placement_attempts, body_length_m: model.body_length_m() })
}

/// The controller of `model`; an invalid configuration is reported under its scenario key.
pub fn controller(model: &Model) -> Result<Controller, SimError> {
    Controller::new(model.controller.clone()).map_err(crate::model::controller_error)
}

/// The start of a trial, as the simulator and the simulated bus both begin: the body placed for
/// trial seed `seed` ([`place`]) with its cables at rest with the controller's first goals (its
/// decision at t = 0 on idle servos).
pub fn start_world(model: &Model, seed: u64) -> Result<World, SimError> {
    let start = place(model, seed)?;
    let idle = [CablePair::<ServoReading>::default(); JOINT_COUNT];
    let first_goals = controller(model)?.tick(0.0, &idle).goals_m;
    Ok(World::new(model, &start.poses, &start.alpha_rad, &first_goals))
}

/// What servo `side` of joint `joint` (0-based) reports: its pulley's cable length and the load
/// register `compliance.load_signal` names.
pub fn servo_reading(model: &Model, world: &World, joint: usize, side: Side) -> ServoReading {
    ServoReading {
        cable_length_m: world.cables()[joint].get(side).length_m,
        load_fraction: world.registers()[joint].get(side).reading(model.scenario.compliance.load_signal),
    }
}

/// The simulated robot: the controller's [`Plant`].
pub struct SimRobot<'a> {
    model: &'a Model,
    /// The physics.
    pub world: World,
    /// Physics steps taken.
    pub steps: u64,
}

impl<'a> SimRobot<'a> {
    /// The robot at `start`, its cables at rest with `goals_m`.
    pub fn new(model: &'a Model, start: &Start, goals_m: &CableGoals) -> Self {
        Self::from_world(model, World::new(model, &start.poses, &start.alpha_rad, goals_m))
    }

    /// The robot in `world`, its time taken as 0.
    pub fn from_world(model: &'a Model, world: World) -> Self {
        Self { model, world, steps: 0 }
    }

    /// Integrates one control period.
    pub fn advance_tick(&mut self) {
        for _ in 0..self.model.steps_per_tick {
            self.world.step(self.model);
            self.steps += 1;
        }
    }
}

impl CableActuator for SimRobot<'_> {
    type Error = Infallible;

    fn read(&mut self) -> Result<RobotReading, Infallible> {
        Ok(std::array::from_fn(|j| {
            CablePair::from_fn(|side| servo_reading(self.model, &self.world, j, side))
        }))
    }

    fn command(&mut self, goals_m: &CableGoals) -> Result<(), Infallible> {
        self.world.set_goals(goals_m);
        Ok(())
    }
}

impl Plant for SimRobot<'_> {
    /// Steps taken times `sim.dt_s`: the time of the last step, s.
    fn now_s(&self) -> f64 {
        self.steps as f64 * self.model.dt_s()
    }

    /// Integrates whole `sim.dt_s` steps up to `t_s`.
    fn advance_to(&mut self, t_s: f64) -> Result<(), Infallible> {
        let due = (t_s / self.model.dt_s()).round() as u64;
        while self.steps < due {
            self.world.step(self.model);
            self.steps += 1;
        }
        Ok(())
    }

    fn observe(&mut self, tick: &Tick, _reading: &RobotReading) -> Observation {
        let world = &mut self.world;
        let segments = world.segment_poses();
        let registers = *world.registers();
        let servo = &self.model.servo;
        let body = BodyRecord {
            head: segments[0],
            segments,
            tension_n: registers.map(|pair| pair.map(|r| r.tension_n)),
            present_load: registers.map(|pair| pair.map(|r| r.present_load)),
            present_pwm: registers.map(|pair| pair.map(|r| r.present_pwm)),
            longest_stall_s: world.longest_stall_s(),
            contact_force_n: world.take_mean_contact_force_n(),
            post_forces: world.take_post_forces(),
        };
        Observation {
            goal_m: tick.goals_m,
            alpha_rad: world.joint_state().angle_rad,
            shaft_torque_nm: registers.map(|pair| pair.map(|r| r.shaft_torque_nm(servo))),
            body: Some(body),
            bus: None,
        }
    }
}

/// The trial's outcome, judged tick by tick in front of the caller's sink: the sink sees every
/// tick, the judge ends the run on the first tick that decides it. [`run_trial`] judges with
/// it, and so does a rehearsal on the simulated bus (`aquamilr-sim-bus`).
pub struct Judge<'m, S> {
    model: &'m Model,
    sink: S,
    /// Head poses of the ticks before the current one.
    heads: Vec<Pose2>,
    /// The deciding tick: its outcome, time and head pose.
    decided: Option<(Outcome, f64, Pose2)>,
}

impl<'m, S: Sink> Judge<'m, S> {
    /// A judge of `model`'s trial rules in front of `sink`, before the first tick.
    pub fn new(model: &'m Model, sink: S) -> Self {
        Self { model, sink, heads: Vec::new(), decided: None }
    }

    /// The deciding tick's outcome, time (s) and head pose; `None` while undecided.
    pub fn decided(&self) -> Option<(Outcome, f64, Pose2)> {
        self.decided
    }

    /// The head poses of every undecided tick judged, in order.
    pub fn heads(&self) -> &[Pose2] {
        &self.heads
    }

    /// The sink.
    pub fn sink(&self) -> &S {
        &self.sink
    }

    /// The decided trial of seed `seed` after `steps` physics steps; `None` while undecided.
    pub fn result(&self, seed: u64, steps: u64) -> Option<TrialResult> {
        let (outcome, duration_s, end) = self.decided?;
        let start = self.heads.first().copied().unwrap_or(end);
        let distance_m = start.distance_m(&end);
        Some(TrialResult {
            seed,
            outcome,
            start,
            end,
            distance_m,
            duration_s,
            mean_speed_m_s: if duration_s > 0.0 { distance_m / duration_s } else { 0.0 },
            steps,
        })
    }

    fn outcome(&self, tick: &TickRecord) -> Option<Outcome> {
        let (model, body) = (self.model, tick.body());
        let k = self.heads.len();
        let window = model.jam_window_ticks;
        if body.longest_stall_s >= model.servo.overload_time_s {
            Some(Outcome::MotorFailure)
        } else if !model.in_region(body.head.x_m, body.head.y_m) {
            Some(Outcome::Traversed)
        } else if k >= window
            && self.heads[k - window].distance_m(&body.head) < model.scenario.trial.jam_distance_m
        {
            Some(Outcome::Jammed)
        } else if tick.t_s >= model.scenario.trial.max_time_s - 1e-9 {
            Some(Outcome::Timeout)
        } else {
            None
        }
    }
}

impl<S: Sink> Sink for Judge<'_, S> {
    type Error = S::Error;

    fn record(&mut self, tick: &TickRecord) -> Result<bool, S::Error> {
        let go_on = self.sink.record(tick)?;
        let head = tick.body().head;
        if let Some(outcome) = self.outcome(tick) {
            self.decided = Some((outcome, tick.t_s, head));
            return Ok(false);
        }
        self.heads.push(head);
        Ok(go_on)
    }
}

/// Runs one trial with trial seed `seed`: the control loop on the simulated robot, judged
/// (traversed, jammed, motor failure, timeout) after every tick; every tick goes to `sink`.
pub fn run_trial<S: Sink>(model: &Model, seed: u64, sink: &mut S) -> Result<TrialResult, SimError>
where
    S::Error: std::fmt::Display,
{
    let mut controller = controller(model)?;
    let mut robot = SimRobot::from_world(model, start_world(model, seed)?);
    let mut judge = Judge::new(model, sink);
    let schedule = Schedule { rate_hz: model.scenario.control.rate_hz, duration_s: f64::INFINITY };
    let report = control_loop::run(&mut controller, &mut robot, schedule, &mut judge);
    let t_s = schedule.time_s(report.ticks_run);
    match report.end {
        LoopEnd::SinkFailed { error, .. } => return Err(SimError::Sink(error.to_string())),
        LoopEnd::Faulted { cause, .. } => match cause {},
        LoopEnd::Completed | LoopEnd::Stopped { .. } => {}
    }
    judge.result(seed, robot.steps).ok_or(SimError::Stopped { t_s })
}
