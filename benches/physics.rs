//! Speed of the physics: one step of the regular lattice, one control tick (ten steps and the
//! controller), and one whole trial. The target is one simulated minute of the regular lattice
//! in at most 0.15 s of wall time on one core (>= 400x real time) at the default step.

use aquamilr_control::{CableActuator, Controller, Plant};
use aquamilr_sim::record::Discard;
use aquamilr_sim::trial::SimRobot;
use aquamilr_sim::{Model, Scenario, place, run_trial};
use criterion::{Criterion, criterion_group, criterion_main};

fn regular_lattice() -> Model {
    Model::new(&Scenario::default().validate().unwrap())
}

fn step(c: &mut Criterion) {
    let model = regular_lattice();
    let start = place(&model, 1).unwrap();
    let mut controller = Controller::new(model.controller.clone());
    let goals = controller.clone().tick(0.0, &Default::default()).goals_m;
    let mut robot = SimRobot::new(&model, &start, &goals);
    let mut tick = 0u64;
    c.bench_function("physics step (regular lattice, 5 ms)", |b| b.iter(|| robot.world.step(&model)));
    let mut robot = SimRobot::new(&model, &start, &goals);
    c.bench_function("control tick (controller + 10 steps)", |b| {
        b.iter(|| {
            let t = tick as f64 * model.tick_s;
            let reading = robot.read().unwrap();
            let decision = controller.tick(t, &reading);
            robot.command(&decision.goals_m).unwrap();
            tick += 1;
            robot.advance_to(tick as f64 * model.tick_s).unwrap();
        })
    });
}

fn trial(c: &mut Criterion) {
    let model = regular_lattice();
    let simulated_s = run_trial(&model, 1, &mut Discard).unwrap().duration_s;
    let mut group = c.benchmark_group("whole trial");
    group.sample_size(20);
    group.bench_function(format!("regular lattice, seed 1 ({simulated_s:.1} s simulated)"), |b| {
        b.iter(|| run_trial(&model, 1, &mut Discard).unwrap())
    });
    group.finish();
}

criterion_group!(benches, step, trial);
criterion_main!(benches);
