//! The trial protocol of the paper: a random start clear of every post, the controller at its
//! rate, and the end as traversed, jammed, motor failure or timeout.

use std::convert::Infallible;

use aquamilr_control::{
    CableActuator, CableGoals, CablePair, Controller, JOINT_COUNT, RobotReading, ServoReading,
};
use parry2d_f64::math::{Pose, Vector};
use parry2d_f64::shape::{Ball, Capsule};
use rand::RngExt;

use crate::body::{Pose2, centred_poses};
use crate::error::SimError;
use crate::hull::segment_hull;
use crate::model::Model;
use crate::record::{Outcome, TickRecord, TickSink, TrialResult};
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

/// The simulated robot behind the controller's actuator trait.
pub struct SimRobot<'a> {
    model: &'a Model,
    /// The physics.
    pub world: World,
}

impl<'a> SimRobot<'a> {
    /// The robot at `start`, its cables at rest with `goals_m`.
    pub fn new(model: &'a Model, start: &Start, goals_m: &CableGoals) -> Self {
        Self { model, world: World::new(model, &start.poses, &start.alpha_rad, goals_m) }
    }

    /// Integrates one control period.
    pub fn advance_tick(&mut self) {
        for _ in 0..self.model.steps_per_tick {
            self.world.step(self.model);
        }
    }
}

impl CableActuator for SimRobot<'_> {
    type Error = Infallible;

    fn read(&mut self) -> Result<RobotReading, Infallible> {
        let (cables, registers) = (self.world.cables(), self.world.registers());
        let signal = self.model.scenario.compliance.load_signal;
        Ok(std::array::from_fn(|j| {
            CablePair::from_fn(|side| ServoReading {
                cable_length_m: cables[j].get(side).length_m,
                load_fraction: registers[j].get(side).reading(signal),
            })
        }))
    }

    fn command(&mut self, goals_m: &CableGoals) -> Result<(), Infallible> {
        self.world.set_goals(goals_m);
        Ok(())
    }
}

/// Runs one trial with trial seed `seed`, sending every tick to `sink`.
pub fn run_trial(model: &Model, seed: u64, sink: &mut impl TickSink) -> Result<TrialResult, SimError> {
    let start = place(model, seed)?;
    let mut controller =
        Controller::new(model.controller.clone()).map_err(|e| SimError::scenario("gait", e.to_string()))?;
    let idle = [CablePair::<ServoReading>::default(); JOINT_COUNT];
    let first_goals = controller.clone().tick(0.0, &idle).goals_m;
    let mut robot = SimRobot::new(model, &start, &first_goals);
    let trial = &model.scenario.trial;
    let tick_s = model.tick_s();
    let mut heads: Vec<Pose2> = Vec::new();
    let mut steps = 0u64;
    for k in 0u64.. {
        let t_s = k as f64 * tick_s;
        let reading = robot.read().unwrap_or_else(|never| match never {});
        let tick = controller.tick(t_s, &reading);
        robot.command(&tick.goals_m).unwrap_or_else(|never| match never {});
        let record = tick_record(model, &mut robot.world, &tick, &reading);
        sink.record(&record);
        let head = record.head;
        let window = model.jam_window_ticks;
        let outcome = if robot.world.longest_stall_s() >= model.servo.overload_time_s {
            Some(Outcome::MotorFailure)
        } else if !model.in_region(head.x_m, head.y_m) {
            Some(Outcome::Traversed)
        } else if k as usize >= window && heads[k as usize - window].distance_m(&head) < trial.jam_distance_m
        {
            Some(Outcome::Jammed)
        } else if t_s >= trial.max_time_s - 1e-9 {
            Some(Outcome::Timeout)
        } else {
            None
        };
        if let Some(outcome) = outcome {
            let start_head = heads.first().copied().unwrap_or(head);
            let distance_m = start_head.distance_m(&head);
            return Ok(TrialResult {
                seed,
                outcome,
                start: start_head,
                end: head,
                distance_m,
                duration_s: t_s,
                mean_speed_m_s: if t_s > 0.0 { distance_m / t_s } else { 0.0 },
                steps,
            });
        }
        heads.push(head);
        robot.advance_tick();
        steps += model.steps_per_tick as u64;
    }
    unreachable!("the trial loop only ends by returning")
}

fn tick_record(
    model: &Model,
    world: &mut World,
    tick: &aquamilr_control::Tick,
    reading: &RobotReading,
) -> TickRecord {
    let segments = world.segment_poses();
    let joints = world.joint_state();
    let (cables, registers) = (world.cables(), world.registers());
    TickRecord {
        t_s: tick.t_s,
        head: segments[0],
        segments,
        alpha_suggested_rad: tick.alpha_suggested_rad,
        alpha_rad: joints.angle_rad,
        g: tick.g,
        g_held: tick.g_held,
        goal_m: tick.goals_m,
        cable_m: std::array::from_fn(|j| cables[j].map(|c| c.length_m)),
        tension_n: std::array::from_fn(|j| registers[j].map(|r| r.tension_n)),
        shaft_torque_nm: std::array::from_fn(|j| registers[j].map(|r| r.shaft_torque_nm(&model.servo))),
        present_load: std::array::from_fn(|j| registers[j].map(|r| r.present_load)),
        present_pwm: std::array::from_fn(|j| registers[j].map(|r| r.present_pwm)),
        load: std::array::from_fn(|j| reading[j].map(|r| r.load_fraction)),
        contact_force_n: world.take_mean_contact_force_n(),
        post_forces: world.take_post_forces(),
    }
}
