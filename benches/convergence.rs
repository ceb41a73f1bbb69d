//! Time-step convergence of the paper's experiments: each case below runs its sweep's own trial
//! seeds at the default step and at the step divided by `--factor` (default 4), and the table
//! says whether the outcome counts agree within their Wilson 95 % intervals and the mean load
//! reading within 10 %, with the exact McNemar p of each outcome share, trial by trial (a small p
//! says the step moved the outcomes; the interval rule alone also flags chance). Run it with
//! `benches/convergence.sh` (or
//! `cargo bench -p aquamilr-cli --bench convergence -- [--trials N] [--factor F] [--jobs N]`).
//! `--overlay FILE` puts a partial scenario on every case, as `aquamilr reproduce --calibrated`
//! does: `--overlay scenarios/calibrated.json` checks the calibrated model at its own step and at
//! a quarter of it.

use std::path::Path;

use aquamilr_sweep::convergence::{Comparison, LOAD_FLOOR, LOAD_TOLERANCE, LOADED_FRACTION};
use aquamilr_sweep::trial_seed;

/// A case: its label, a sweep file and the grid values that pick one of its configurations.
type Case = (&'static str, &'static str, &'static [(&'static str, f64)]);

/// The cases of issue 8 (the controller experiment, the G sweep's low and reference G, and the
/// top of the omega sweep) and of issue 18 (the xi sweep's G = 0 at xi = 0.3, the one
/// configuration whose outcomes moved with the step in the calibrated model at 5 ms).
const CASES: &[Case] = &[
    ("controller, fixed G = 1", "controller.json", &[("compliance.feedback", 0.0)]),
    ("controller, feedback", "controller.json", &[("compliance.feedback", 1.0)]),
    ("G sweep, G = 0", "g_sweep.json", &[("compliance.g", 0.0)]),
    ("G sweep, G = 0.25", "g_sweep.json", &[("compliance.g", 0.25)]),
    ("G sweep, G = 1", "g_sweep.json", &[("compliance.g", 1.0)]),
    ("omega sweep, 0.15 Hz", "omega_sweep.json", &[("gait.temporal_freq_hz", 0.15)]),
    ("xi sweep, G = 0, xi = 0.3", "xi_sweep.json", &[("compliance.g", 0.0), ("gait.spatial_freq", 0.3)]),
];

fn value_of(value: &serde_json::Value) -> f64 {
    value.as_f64().or_else(|| value.as_bool().map(|b| if b { 1.0 } else { 0.0 })).unwrap_or(f64::NAN)
}

fn argument(args: &[String], name: &str) -> Option<usize> {
    args.iter().position(|a| a == name).and_then(|k| args.get(k + 1)).and_then(|v| v.parse().ok())
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let trials = argument(&args, "--trials").unwrap_or(30);
    let factor = argument(&args, "--factor").unwrap_or(4);
    let jobs = argument(&args, "--jobs").unwrap_or(0);
    let only: Option<String> = args.iter().position(|a| a == "--only").and_then(|k| args.get(k + 1)).cloned();
    // --set KEY=VALUE (repeatable): overrides applied to every case's scenario.
    let sets: Vec<(aquamilr_keys::Key, serde_json::Value)> = args
        .iter()
        .enumerate()
        .filter(|(_, a)| *a == "--set")
        .filter_map(|(k, _)| args.get(k + 1))
        .map(|kv| {
            let (key, value) = kv.split_once('=').expect("--set KEY=VALUE");
            let key = aquamilr_keys::Key::parse(key).expect("--set KEY=VALUE with a dotted KEY");
            (key, serde_json::from_str(value).unwrap_or(serde_json::Value::String(value.into())))
        })
        .collect();
    // --overlay FILE: a partial scenario (such as scenarios/calibrated.json) set on every case
    // before the --set overrides.
    let overlay: Vec<(aquamilr_keys::Key, serde_json::Value)> =
        match args.iter().position(|a| a == "--overlay").and_then(|k| args.get(k + 1)) {
            // cargo runs a bench in its package's folder: a relative FILE is the workspace's.
            Some(file) => aquamilr_report::reproduction::overlay_of(
                &aquamilr_files::read_json(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(file))
                    .expect("--overlay FILE: a JSON scenario overlay"),
            ),
            None => Vec::new(),
        };
    let sweeps = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/sweeps");
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs).build().expect("worker threads start");
    println!(
        "| case | dt (ms) | traversed | jammed | motor failures | timeouts | mean speed (m/s) | mean load | ticks >= {LOADED_FRACTION} T | outcomes agree | paired p (traversed, events) | load within {:.0} % or {LOAD_FLOOR} |",
        LOAD_TOLERANCE * 100.0
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut all = true;
    for (label, file, pick) in CASES {
        if only.as_ref().is_some_and(|o| !label.contains(o.as_str())) {
            continue;
        }
        let plan = aquamilr_files::sweep_files::load_plan(&sweeps.join(file), Some(trials), None)
            .expect("the sweep file loads");
        let position =
            |key: &str| plan.varied_keys.iter().position(|k| k.to_string() == key).expect("a swept key");
        let configuration = plan
            .configurations
            .iter()
            .find(|c| {
                pick.iter().all(|(key, wanted)| (value_of(&c.values[position(key)]) - wanted).abs() < 1e-9)
            })
            .expect("the configuration is in the sweep");
        let mut document = configuration.scenario.to_value();
        for (key, value) in overlay.iter().chain(&sets) {
            key.set(&mut document, value.clone()).expect("a scenario key");
        }
        let scenario = aquamilr_sim::Scenario::from_value(document).expect("a valid override");
        let seeds: Vec<u64> =
            (0..trials).map(|t| trial_seed(plan.definition.seed, configuration.index, t)).collect();
        let started = std::time::Instant::now();
        let comparison =
            pool.install(|| Comparison::run(label, &scenario, &seeds, factor)).expect("the trials run");
        let agree = comparison.outcomes_agree();
        let load_ok = comparison.loads_agree();
        all &= agree && load_ok;
        for (ensemble, verdicts) in [(&comparison.coarse, true), (&comparison.fine, false)] {
            let [traversed, jammed, failed, timeout] = ensemble.counts();
            let n = ensemble.n();
            let (agree_cell, paired_cell, load_cell) = if verdicts {
                let (p_traversed, p_events) = comparison.paired_p_values();
                (
                    if agree { "yes".to_string() } else { "**no**".to_string() },
                    format!("{p_traversed:.2}, {p_events:.2}"),
                    format!(
                        "{} ({:+.4})",
                        if load_ok { "yes" } else { "**no**" },
                        comparison.fine.mean_load() - comparison.coarse.mean_load()
                    ),
                )
            } else {
                (String::new(), String::new(), String::new())
            };
            println!(
                "| {} | {} | {traversed}/{n} | {jammed} | {failed} | {timeout} | {:.4} | {:.3} | {:.1} % | {agree_cell} | {paired_cell} | {load_cell} |",
                if verdicts { label } else { "" },
                ensemble.dt_s * 1e3,
                ensemble.mean_speed_m_s(),
                ensemble.mean_load(),
                ensemble.loaded_tick_share() * 100.0,
            );
        }
        eprintln!(
            "{label}: {:.1} s; median load {:.4} / {:.4}; unstalled mean {:.4} / {:.4}",
            started.elapsed().as_secs_f64(),
            comparison.coarse.median_load(),
            comparison.fine.median_load(),
            comparison.coarse.mean_unstalled_load(),
            comparison.fine.mean_unstalled_load()
        );
    }
    println!();
    println!(
        "{}",
        if all { "converged: every case agrees" } else { "NOT converged: see the rows marked **no**" }
    );
}
