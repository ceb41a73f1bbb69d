//! What writing a trial's files costs, apart from simulating it: trajectory.csv, the replay
//! page trial.html (drawn from the ticks in memory) and trial.svg, for a 60 s trial of the
//! regular lattice (seed 2). `cargo bench -p aquamilr-cli --bench output`.

use std::path::Path;

use aquamilr_files::TrialFile;
use aquamilr_files::trajectory::{self, Layout, TickTable};
use aquamilr_sim::{Model, Scenario, TickRecord, run_trial};
use criterion::{Criterion, criterion_group, criterion_main};

fn output(c: &mut Criterion) {
    let scenario = Scenario::from_value(serde_json::json!({"trial": {"max_time_s": 60.0}})).unwrap();
    let model = Model::new(&scenario);
    let mut ticks: Vec<TickRecord> = Vec::new();
    let result = run_trial(&model, 2, &mut ticks).unwrap();
    let mut group = c.benchmark_group(format!("output of a {:.1} s trial", result.duration_s));
    group.sample_size(20);
    group.bench_function("trajectory.csv", |b| b.iter(|| trajectory::to_csv(&ticks)));
    let report = TrialFile::new(&scenario, &result);
    group.bench_function("trial.html (from memory)", |b| {
        b.iter(|| {
            let table = TickTable::new(Path::new("trajectory.csv"), &ticks, Layout::Trajectory);
            aquamilr_viewer::replay_html(
                &aquamilr_viewer::trial_replay(&report, Path::new("trial.json"), &table).unwrap(),
            )
        })
    });
    group.bench_function("trial.svg", |b| {
        b.iter(|| {
            aquamilr_report::trial_svg(&model, &scenario.name, &ticks, &result, Path::new("trial.svg"))
                .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, output);
criterion_main!(benches);
