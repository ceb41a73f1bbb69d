//! `aquamilr validate`: the check before deploying. The exact controller configuration that
//! `hardware run` would build is simulated for N trials; each figure is compared with the
//! servo's limit and the table says PASS, WARN (the robot runs, with the reason to look) or
//! FAIL. Exit 0 unless a check fails.
//!
//! The limits, and why the paper's settings pass and a 0.5 Hz gait fails, are in the README
//! ("Validating before deploying").

use std::path::PathBuf;
use std::time::Instant;

use aquamilr_control::dynamixel::{CableServo, RobotConfig, SERVO_COUNT};
use aquamilr_control::{CablePair, Controller, JOINT_COUNT, ServoReading, Side};
use aquamilr_io::{Override, load_scenario};
use aquamilr_sim::servo::STALL_FRACTION;
use aquamilr_sim::{Model, Outcome, TickRecord, TrialResult, run_trial};
use clap::Args;

use crate::UsageError;

/// Time above a torque fraction theta is allowed while it alone stays within the thermal budget
/// of the servo's continuous torque: `p theta^2 <= CONTINUOUS_TORQUE_FRACTION^2`.
use aquamilr_xl430::{CONTINUOUS_TORQUE_FRACTION, VELOCITY_UNIT_RPM};

/// The share of a control period left for the controller: the backend gives 80 % of it to the
/// tick's bus exchanges (`RobotConfig::attempt_timeout_s`).
const COMPUTE_SHARE_OF_PERIOD: f64 = 0.2;

/// The quantile of controller compute times judged (the rest are the OS's, not the code's).
const COMPUTE_QUANTILE: f64 = 0.999;

/// Arguments of `aquamilr validate`.
#[derive(Args)]
pub struct ValidateArgs {
    /// Scenario file (JSON): the gait, compliance and control rate to deploy.
    scenario: PathBuf,
    /// Robot file (JSON): encoder range, pulley, loop rate [default: the lab's robot in extended
    /// position mode, the only mode in which the paper's gait fits].
    #[arg(long)]
    robot: Option<PathBuf>,
    /// Simulated trials.
    #[arg(long, default_value_t = 20)]
    trials: u64,
    /// Seed of the first trial; trial k uses seed + k, as `aquamilr run --seed`.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Override a scenario key by its dotted path, value as JSON (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
}

/// A check's verdict.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Verdict {
    /// Within the limit.
    Pass,
    /// The robot runs, but the figure says where to look.
    Warn,
    /// Past the limit: do not deploy.
    Fail,
}

impl Verdict {
    fn word(self) -> &'static str {
        match self {
            Verdict::Pass => "PASS",
            Verdict::Warn => "WARN",
            Verdict::Fail => "FAIL",
        }
    }

    fn passing(pass: bool) -> Self {
        if pass { Verdict::Pass } else { Verdict::Fail }
    }
}

/// The share of trials ending in an overload shutdown above which validate fails: a servo that
/// trips in one trial of twenty is a warning; one that trips in more than one of ten is a FAIL.
const MOTOR_FAILURE_FAIL_SHARE: f64 = 0.1;

/// The reel-in speed asked of a pulling cable, in no-load speeds, above which validate fails:
/// between 1 and 2 the servo lags (the joint falls short of the template's curvature); past 2
/// the gait is not the one commanded.
const CABLE_SPEED_FAIL_FACTOR: f64 = 2.0;

/// Tension above which a cable counts as pulling, N.
const PULLING_TENSION_N: f64 = 1.0;

/// One row of the table.
struct Check {
    name: String,
    figure: String,
    limit: String,
    verdict: Verdict,
}

/// Every simulated trial, in seed order.
struct Trials {
    model: Model,
    results: Vec<TrialResult>,
    ticks: Vec<Vec<TickRecord>>,
}

impl Trials {
    fn records(&self) -> impl Iterator<Item = &TickRecord> {
        self.ticks.iter().flatten()
    }

    fn tick_count(&self) -> usize {
        self.ticks.iter().map(Vec::len).sum()
    }

    /// Consecutive ticks of the same trial.
    fn pairs(&self) -> impl Iterator<Item = (&TickRecord, &TickRecord)> {
        self.ticks.iter().flat_map(|ticks| ticks.windows(2).map(|pair| (&pair[0], &pair[1])))
    }
}

fn usage(message: String) -> anyhow::Error {
    anyhow::Error::new(UsageError(anyhow::anyhow!(message)))
}

/// The robot checked against: the given file, or the lab's robot in extended position mode.
fn robot(args: &ValidateArgs) -> anyhow::Result<(RobotConfig, String)> {
    match &args.robot {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .map_err(|error| usage(format!("cannot read the robot file {}: {error}", path.display())))?;
            let robot = RobotConfig::from_json(&text)
                .map_err(|error| usage(format!("robot file {}: {error}", path.display())))?;
            Ok((robot, path.display().to_string()))
        }
        None => {
            Ok((RobotConfig::default(), "the lab's defaults in extended position mode (no --robot)".into()))
        }
    }
}

/// Runs the validation and prints the table; fails (exit 1) naming every failing check.
pub fn run(args: ValidateArgs) -> anyhow::Result<()> {
    let overrides = args
        .sets
        .iter()
        .map(|text| Override::parse(text))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|error| usage(format!("{error:#}")))?;
    let loaded = load_scenario(&args.scenario, &overrides).map_err(|error| usage(format!("{error:#}")))?;
    let model = Model::new(&loaded.scenario).map_err(|error| usage(format!("{error:#}")))?;
    let (robot, robot_name) = robot(&args)?;
    if args.trials == 0 {
        return Err(usage("--trials 0 is out of range: allowed >= 1".into()));
    }
    let scenario = &loaded.scenario;
    robot
        .check_scenario(scenario.servo.pulley_radius_mm, scenario.control.rate_hz)
        .map_err(|error| usage(format!("robot file {robot_name}: {error}")))?;

    let seeds = args.seed..args.seed + args.trials;
    let mut trials = Trials { model, results: Vec::new(), ticks: Vec::new() };
    for seed in seeds.clone() {
        let mut ticks = Vec::new();
        let result =
            run_trial(&trials.model, seed, &mut ticks).map_err(|error| usage(format!("{error:#}")))?;
        trials.results.push(result);
        trials.ticks.push(ticks);
    }

    let mut checks = vec![cable_speed(&trials, &robot), stall_time(&trials)];
    checks.extend(time_above_thresholds(&trials));
    checks.push(motor_failures(&trials));
    checks.push(g_range(&trials));
    checks.push(encoder_range(&trials, &robot));
    checks.push(compute_time(&trials, &robot));

    println!(
        "validate {}: {} simulated trials (seeds {}..={}), robot: {robot_name}",
        scenario.name,
        args.trials,
        seeds.start,
        seeds.end - 1
    );
    println!("controller: {}", describe_controller(&trials.model));
    println!();
    print!("{}", table(&checks));
    let named = |verdict: Verdict| -> Vec<&str> {
        checks.iter().filter(|check| check.verdict == verdict).map(|check| check.name.as_str()).collect()
    };
    let (failed, warned) = (named(Verdict::Fail), named(Verdict::Warn));
    println!();
    if failed.is_empty() {
        if warned.is_empty() {
            println!("PASS: all {} checks", checks.len());
        } else {
            println!("PASS: {} checks, {} with a warning: {}", checks.len(), warned.len(), warned.join(", "));
        }
        Ok(())
    } else {
        anyhow::bail!("FAIL: {} of {} checks: {}", failed.len(), checks.len(), failed.join(", "))
    }
}

fn describe_controller(model: &Model) -> String {
    let scenario = &model.scenario;
    let gait = &scenario.gait;
    let compliance = &scenario.compliance;
    let g = compliance.g.per_joint();
    let g_text = if g.iter().all(|&value| value == g[0]) { format!("{}", g[0]) } else { format!("{g:?}") };
    let compliance_text = if compliance.feedback {
        format!(
            "base G {g_text} with eq. 4 feedback (thresholds {:?} of stall, step {}, hold {} s, load {})",
            compliance.thresholds,
            compliance.step,
            compliance.hold_s,
            serde_json::to_value(compliance.load_signal)
                .ok()
                .and_then(|name| name.as_str().map(String::from))
                .unwrap_or_default()
        )
    } else {
        format!("fixed G {g_text}")
    };
    format!(
        "A {} deg, xi {}, omega {} Hz, {compliance_text}, {} Hz",
        gait.amplitude_deg, gait.spatial_freq, gait.temporal_freq_hz, scenario.control.rate_hz
    )
}

fn table(checks: &[Check]) -> String {
    let header = ["check", "figure", "limit", "verdict"];
    let rows: Vec<[&str; 4]> = checks
        .iter()
        .map(|check| [check.name.as_str(), check.figure.as_str(), check.limit.as_str(), check.verdict.word()])
        .collect();
    let widths: [usize; 4] = std::array::from_fn(|column| {
        rows.iter().map(|row| row[column].len()).chain([header[column].len()]).max().unwrap_or(0)
    });
    let line = |cells: [&str; 4]| {
        let text: Vec<String> =
            cells.iter().zip(widths).map(|(cell, width)| format!("{cell:<width$}")).collect();
        format!("{}\n", text.join("  ").trim_end())
    };
    let mut out = line(header);
    for row in rows {
        out.push_str(&line(row));
    }
    out
}

fn joint_side_name(joint: usize, side: Side) -> String {
    format!("joint {} {}", joint + 1, side.name())
}

/// The reel-in speed asked of a pulling cable: at every tick, how fast the goal of each cable
/// that carries load shortens. At G = 1 that cable is on eq. 3's slack branch (`l0 d alpha/dt`,
/// up to 37.8 mm/s at 0.15 Hz), not on eq. 2's exact length; a servo asked for more than its
/// no-load speed lags and the joint falls short of the template's curvature (WARN); more than
/// twice that, and the gait run is not the one commanded (FAIL). Goals of slack cables are
/// reported, not judged, and the steps of a G change are left out.
fn cable_speed(trials: &Trials, robot: &RobotConfig) -> Check {
    let model = &trials.model;
    let (mut pulling_m_s, mut pulling_at) = (0.0_f64, String::new());
    let mut any_m_s = 0.0_f64;
    for (before, after) in trials.pairs() {
        let dt_s = after.t_s - before.t_s;
        for joint in 0..JOINT_COUNT {
            // A change of G steps the goals by design (a 0.2 step asks ~16 mm at once, which the
            // servo takes ~0.6 s to follow): the steady speed is judged between G changes.
            if before.g[joint] != after.g[joint] {
                continue;
            }
            for side in Side::BOTH {
                let reel_in_m_s = (before.goal_m[joint].get(side) - after.goal_m[joint].get(side)) / dt_s;
                any_m_s = any_m_s.max(reel_in_m_s);
                if *before.body().tension_n[joint].get(side) > PULLING_TENSION_N && reel_in_m_s > pulling_m_s
                {
                    pulling_m_s = reel_in_m_s;
                    pulling_at = joint_side_name(joint, side);
                }
            }
        }
    }
    let radius_m = model.servo.pulley_radius_m;
    let no_load_m_s = model.servo.no_load_speed_m_s;
    let (limit_m_s, limit_source) = if robot.profile_velocity > 0 {
        let profile_m_s =
            f64::from(robot.profile_velocity) * VELOCITY_UNIT_RPM * std::f64::consts::TAU / 60.0 * radius_m;
        if profile_m_s < no_load_m_s {
            (profile_m_s, format!("the robot's profile_velocity {}", robot.profile_velocity))
        } else {
            (no_load_m_s, format!("no-load {} rpm", model.scenario.servo.no_load_speed_rpm))
        }
    } else {
        (no_load_m_s, format!("no-load {} rpm", model.scenario.servo.no_load_speed_rpm))
    };
    let at = if pulling_at.is_empty() { String::new() } else { format!(" ({pulling_at})") };
    Check {
        name: "reel-in speed of a pulling cable".into(),
        figure: format!("{:.1} mm/s{at}; any goal {:.1} mm/s, not judged", pulling_m_s * 1e3, any_m_s * 1e3),
        limit: format!(
            "<= {:.1} mm/s ({limit_source}); WARN up to {CABLE_SPEED_FAIL_FACTOR}x: the servo lags",
            limit_m_s * 1e3
        ),
        verdict: if pulling_m_s <= limit_m_s {
            Verdict::Pass
        } else if pulling_m_s <= CABLE_SPEED_FAIL_FACTOR * limit_m_s {
            Verdict::Warn
        } else {
            Verdict::Fail
        },
    }
}

/// Per servo, pooled over every trial: the fraction of ticks at which its shaft torque was at
/// least `fraction` of stall, and the peak; returns the worst servo.
struct TorqueShare {
    share: f64,
    /// ` (joint 3 left)`: the worst servo, or empty if none got there.
    worst: String,
}

fn torque_share(trials: &Trials, fraction: f64) -> TorqueShare {
    let stall_nm = trials.model.servo.stall_torque_nm;
    let mut counts = [0usize; SERVO_COUNT];
    for record in trials.records() {
        for joint in 0..JOINT_COUNT {
            for (index, side) in Side::BOTH.into_iter().enumerate() {
                if *record.shaft_torque_nm[joint].get(side) >= fraction * stall_nm {
                    counts[2 * joint + index] += 1;
                }
            }
        }
    }
    let (slot, count) =
        counts.iter().enumerate().max_by_key(|&(slot, count)| (*count, usize::MAX - slot)).unwrap_or((0, &0));
    let total = trials.tick_count().max(1);
    TorqueShare {
        share: *count as f64 / total as f64,
        worst: if *count > 0 {
            format!(" ({})", joint_side_name(slot / 2, Side::BOTH[slot % 2]))
        } else {
            String::new()
        },
    }
}

/// The share of time above `fraction` of stall the thermal budget allows.
fn allowed_share(fraction: f64) -> f64 {
    (CONTINUOUS_TORQUE_FRACTION / fraction).powi(2).min(1.0)
}

/// Peak servo torque against stall, judged by the time spent at stall.
fn stall_time(trials: &Trials) -> Check {
    let stall_nm = trials.model.servo.stall_torque_nm;
    let peak_nm = trials
        .records()
        .flat_map(|record| record.shaft_torque_nm.iter().flat_map(|pair| [pair.left, pair.right]))
        .fold(0.0_f64, f64::max);
    let at_stall = torque_share(trials, STALL_FRACTION);
    let allowed = allowed_share(STALL_FRACTION);
    Check {
        name: "peak servo torque".into(),
        figure: format!(
            "peak {peak_nm:.2} N m = {:.0} % of stall; at stall {:.2} % of the time{}",
            100.0 * peak_nm / stall_nm,
            100.0 * at_stall.share,
            at_stall.worst
        ),
        limit: format!(
            "at stall (>= {:.0} % of {stall_nm} N m) <= {:.1} %",
            100.0 * STALL_FRACTION,
            100.0 * allowed
        ),
        verdict: Verdict::passing(at_stall.share <= allowed),
    }
}

/// Time each servo spends above each of eq. 4's thresholds, worst servo.
fn time_above_thresholds(trials: &Trials) -> Vec<Check> {
    trials
        .model
        .scenario
        .compliance
        .thresholds
        .iter()
        .map(|&threshold| {
            let above = torque_share(trials, threshold);
            let allowed = allowed_share(threshold);
            Check {
                name: format!("time above {threshold} T"),
                figure: format!("{:.2} %{}", 100.0 * above.share, above.worst),
                limit: format!("<= {:.1} % = (0.2 / {threshold})^2", 100.0 * allowed),
                verdict: Verdict::passing(above.share <= allowed),
            }
        })
        .collect()
}

fn motor_failures(trials: &Trials) -> Check {
    let count = |outcome: Outcome| trials.results.iter().filter(|result| result.outcome == outcome).count();
    let outcomes: Vec<String> = Outcome::ALL
        .iter()
        .filter(|&&outcome| count(outcome) > 0)
        .map(|&outcome| format!("{} {}", count(outcome), outcome.name()))
        .collect();
    let failures = count(Outcome::MotorFailure);
    let share = failures as f64 / trials.results.len().max(1) as f64;
    Check {
        name: "motor failures".into(),
        figure: format!("{failures} of {} trials ({})", trials.results.len(), outcomes.join(", ")),
        limit: format!(
            "0 (stall past servo.overload_time_s); WARN up to {:.0} % of trials",
            100.0 * MOTOR_FAILURE_FAIL_SHARE
        ),
        verdict: if failures == 0 {
            Verdict::Pass
        } else if share <= MOTOR_FAILURE_FAIL_SHARE {
            Verdict::Warn
        } else {
            Verdict::Fail
        },
    }
}

/// G stays in the range the controller is defined for: from the base G up to eq. 4's ceiling
/// (base + step per threshold), inside compliance.g's [0, 10].
fn g_range(trials: &Trials) -> Check {
    let compliance = &trials.model.scenario.compliance;
    let base = compliance.g.per_joint();
    let floor = base.iter().copied().fold(f64::INFINITY, f64::min);
    let mut ceiling = base.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if compliance.feedback {
        ceiling += compliance.step * compliance.thresholds.len() as f64;
    }
    let values = || trials.records().flat_map(|record| record.g);
    let lowest = values().fold(f64::INFINITY, f64::min);
    let highest = values().fold(f64::NEG_INFINITY, f64::max);
    let at_ceiling =
        values().filter(|&g| g >= ceiling - 1e-9).count() as f64 / values().count().max(1) as f64;
    let figure = if compliance.feedback {
        format!("{lowest}..{highest}; at {ceiling} {:.0} % of joint ticks", 100.0 * at_ceiling)
    } else {
        format!("{lowest}..{highest}")
    };
    Check {
        name: "G range".into(),
        figure,
        limit: format!("within [{}, {}], eq. 4's reach", floor.max(0.0), ceiling.min(10.0)),
        verdict: Verdict::passing(lowest >= floor.max(0.0) - 1e-9 && highest <= ceiling.min(10.0) + 1e-9),
    }
}

/// Every commanded goal converted to Goal Position as the backend converts it (the robot file's
/// directions, zero offsets and pulley), before the backend's encoder clamp.
fn encoder_range(trials: &Trials, robot: &RobotConfig) -> Check {
    let geometry = trials.model.geometry;
    let servos: [CablePair<CableServo>; JOINT_COUNT] = std::array::from_fn(|joint| {
        CablePair::from_fn(|side| CableServo::from_robot(robot, &geometry, joint, side))
    });
    let (mut lowest, mut highest) = ((i32::MAX, String::new()), (i32::MIN, String::new()));
    for record in trials.records() {
        for joint in 0..JOINT_COUNT {
            for side in Side::BOTH {
                let servo = servos[joint].get(side);
                let ticks = servo.goal_ticks(*record.goal_m[joint].get(side));
                if ticks < lowest.0 {
                    lowest = (ticks, format!("ID {}", servo.id));
                }
                if ticks > highest.0 {
                    highest = (ticks, format!("ID {}", servo.id));
                }
            }
        }
    }
    let (low, high) = robot.encoder_range_ticks();
    Check {
        name: "goal positions".into(),
        figure: format!("{} ({}) .. {} ({}) ticks", lowest.0, lowest.1, highest.0, highest.1),
        limit: format!("within {low}..={high} (operating_mode {})", robot.operating_mode),
        verdict: Verdict::passing(lowest.0 >= low && highest.0 <= high),
    }
}

/// The controller's own time per tick, measured by replaying every simulated tick's reading
/// through the same controller configuration.
fn compute_time(trials: &Trials, robot: &RobotConfig) -> Check {
    let mut times_s = Vec::with_capacity(trials.tick_count());
    for ticks in &trials.ticks {
        let mut controller = Controller::new(trials.model.controller.clone()).expect("the model built it");
        for record in ticks {
            let reading = std::array::from_fn(|joint| {
                CablePair::from_fn(|side| ServoReading {
                    cable_length_m: *record.cable_m[joint].get(side),
                    load_fraction: *record.load[joint].get(side),
                })
            });
            let started = Instant::now();
            let tick = controller.tick(record.t_s, &reading);
            times_s.push(started.elapsed().as_secs_f64());
            std::hint::black_box(tick);
        }
    }
    times_s.sort_by(f64::total_cmp);
    let quantile =
        |q: f64| times_s.get(((times_s.len() as f64 - 1.0) * q).round() as usize).copied().unwrap_or(0.0);
    let mean_s = times_s.iter().sum::<f64>() / times_s.len().max(1) as f64;
    let judged_s = quantile(COMPUTE_QUANTILE);
    let budget_s = COMPUTE_SHARE_OF_PERIOD * robot.period_s();
    Check {
        name: "controller compute time".into(),
        figure: format!(
            "mean {:.1} us, 99.9 % {:.1} us, max {:.1} us over {} ticks",
            mean_s * 1e6,
            judged_s * 1e6,
            quantile(1.0) * 1e6,
            times_s.len()
        ),
        limit: format!(
            "99.9 % <= {:.1} ms ({:.0} % of the {:.0} ms period)",
            budget_s * 1e3,
            100.0 * COMPUTE_SHARE_OF_PERIOD,
            robot.period_s() * 1e3
        ),
        verdict: Verdict::passing(judged_s <= budget_s),
    }
}
