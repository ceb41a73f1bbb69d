//! The progress of a search (a calibration, a tuning): a bar over the budget with the best
//! objective so far on a terminal, a plain line every 10 s otherwise.

use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};

/// Reports finished evaluations.
pub struct EvaluationProgress {
    /// The bar, on a terminal.
    pub bar: Option<ProgressBar>,
    state: Mutex<(usize, Instant)>,
    budget: usize,
    label: String,
}

impl EvaluationProgress {
    /// Progress over `budget` evaluations of which `done` were finished before, the best of
    /// them `best`.
    pub fn new(label: &str, budget: usize, done: usize, best: Option<f64>) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = ProgressBar::new(budget as u64);
            bar.set_style(
                ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} evaluations, {msg}, ETA {eta}")
                    .expect("valid template")
                    .progress_chars("=> "),
            );
            bar.set_prefix(label.to_string());
            bar.set_position(done as u64);
            bar.set_message(best.map_or("no evaluation yet".into(), |b| format!("best {b:.4}")));
            bar.reset_eta();
            bar
        });
        Self {
            bar,
            state: Mutex::new((done, Instant::now() - Duration::from_secs(10))),
            budget,
            label: label.into(),
        }
    }

    /// One evaluation finished: `counted` if it counts against the budget, `this` its objective
    /// in words, `best` the best so far in words (`best 0.12 (evaluation 7)`), `stage` a note
    /// for the plain line.
    pub fn finished(&self, counted: bool, this: &str, best: &str, stage: &str) {
        let mut state = self.state.lock().expect("progress lock");
        if counted {
            state.0 += 1;
        }
        match &self.bar {
            Some(bar) => {
                bar.set_message(best.to_string());
                bar.set_position(state.0 as u64);
            }
            None if state.1.elapsed() >= Duration::from_secs(10) || state.0 == self.budget => {
                state.1 = Instant::now();
                eprintln!(
                    "{}: {}/{} evaluations{stage}, this one {this}, {best}",
                    self.label, state.0, self.budget
                );
            }
            None => {}
        }
    }
}
