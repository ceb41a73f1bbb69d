//! The fit: CMA-ES (the `cmaes` crate) over the free parameters' unit cube, started from the
//! base scenario's values, each candidate evaluated by [`evaluate`]. Deterministic: the
//! optimizer's draws come from the calibration's seed and every candidate runs the same seeds,
//! so the same file gives the same sequence of candidates. That makes it resumable: a journal
//! of finished evaluations is replayed (the optimizer asks again for exactly the candidates it
//! asked for before, and is told the journalled values) and only new candidates are simulated.

use std::collections::BTreeMap;

use aquamilr_keys::Key;

use cmaes::{CMAESOptions, DVector, ObjectiveFunction};

use super::definition::Calibration;
use super::objective::{EvaluationRecord, Stage, evaluate};
use crate::error::SweepError;

/// The optimizer's initial step, in units of each parameter's range.
pub const INITIAL_STEP: f64 = 0.25;

/// Where finished evaluations go (the CLI journals them and moves its progress bar).
pub trait EvaluationSink {
    /// Takes one new evaluation; `best` is the best fitted evaluation so far.
    fn finished(&self, record: &EvaluationRecord, best: &EvaluationRecord) -> Result<(), String>;
}

/// A finished calibration.
#[derive(Clone, Debug)]
pub struct CalibrationRun {
    /// Every fitted evaluation, in order; the first is at the base scenario's values.
    pub fit: Vec<EvaluationRecord>,
    /// The held-out terms at the start and at the best (none if nothing is held out).
    pub held_out: Vec<EvaluationRecord>,
    /// The best fitted evaluation (lowest objective, the earliest of equals).
    pub best: usize,
    /// Why the optimizer stopped.
    pub stopped: String,
}

impl CalibrationRun {
    /// The best fitted evaluation.
    pub fn best(&self) -> &EvaluationRecord {
        &self.fit[self.best]
    }

    /// The held-out evaluation at the parameters of fitted evaluation `evaluation`.
    pub fn held_out_at(&self, evaluation: usize) -> Option<&EvaluationRecord> {
        self.held_out.iter().find(|r| r.parameters == self.fit[evaluation].parameters)
    }
}

/// The index of the best of `records` (lowest objective, earliest of equals).
pub fn best_of(records: &[EvaluationRecord]) -> usize {
    let mut best = 0;
    for (k, record) in records.iter().enumerate() {
        if record.objective_or_infinite() < records[best].objective_or_infinite() {
            best = k;
        }
    }
    best
}

/// A unit coordinate folded into [0, 1] by reflection at the ends: the optimizer searches an
/// unbounded space and every point of it is a candidate inside the ranges.
pub fn reflect(unit: f64) -> f64 {
    let folded = unit.rem_euclid(2.0);
    if folded > 1.0 { 2.0 - folded } else { folded }
}

struct Driver<'a, S: EvaluationSink> {
    calibration: &'a Calibration,
    pool: rayon::ThreadPool,
    budget: usize,
    known: Vec<EvaluationRecord>,
    fit: Vec<EvaluationRecord>,
    sink: &'a S,
    failure: Option<SweepError>,
    exhausted: bool,
}

impl<S: EvaluationSink> Driver<'_, S> {
    /// The objective at `parameters` (NaN, which stops the optimizer, once the budget is used
    /// or something failed).
    fn objective_at(&mut self, parameters: BTreeMap<Key, f64>) -> f64 {
        let index = self.fit.len();
        if self.failure.is_some() {
            return f64::NAN;
        }
        if index >= self.budget {
            self.exhausted = true;
            return f64::NAN;
        }
        let record = match self.known.get(index) {
            Some(known) if known.parameters == parameters => known.clone(),
            Some(known) => {
                self.failure = Some(SweepError::Definition {
                    field: "journal".into(),
                    message: format!(
                        "evaluation {index} was journalled at {:?}, but the optimizer now asks for {parameters:?}: the journal is not this calibration's",
                        known.parameters
                    ),
                });
                return f64::NAN;
            }
            None => match evaluate(self.calibration, &parameters, Stage::Fit, index, &self.pool) {
                Ok(record) => {
                    let best = best_of(&self.fit);
                    let best = match self.fit.get(best) {
                        Some(b) if b.objective_or_infinite() <= record.objective_or_infinite() => b,
                        _ => &record,
                    };
                    if let Err(message) = self.sink.finished(&record, best) {
                        self.failure = Some(SweepError::Sink(message));
                        return f64::NAN;
                    }
                    record
                }
                Err(error) => {
                    self.failure = Some(error);
                    return f64::NAN;
                }
            },
        };
        let value = record.objective_or_infinite();
        self.fit.push(record);
        value
    }
}

impl<S: EvaluationSink> ObjectiveFunction for &mut Driver<'_, S> {
    fn evaluate(&mut self, point: &DVector<f64>) -> f64 {
        let units: Vec<f64> = point.iter().map(|&u| reflect(u)).collect();
        let parameters = self.calibration.parameters_at(&units);
        self.objective_at(parameters)
    }
}

/// Runs the calibration for at most `budget` fitted evaluations on `jobs` threads, replaying
/// `journal` (evaluations finished before, in any order) and sending each new evaluation to
/// `sink`; then evaluates the held-out terms at the start and at the best.
pub fn calibrate(
    calibration: &Calibration,
    budget: usize,
    jobs: usize,
    journal: Vec<EvaluationRecord>,
    sink: &impl EvaluationSink,
) -> Result<CalibrationRun, SweepError> {
    crate::limits::CALIBRATION_BUDGET.check("--budget", budget as u64)?;
    let pool = crate::runner::thread_pool(jobs)?;
    let (mut known, held_known): (Vec<EvaluationRecord>, Vec<EvaluationRecord>) =
        journal.into_iter().partition(|r| r.stage == Stage::Fit);
    known.sort_by_key(|r| r.evaluation);
    known.dedup_by_key(|r| r.evaluation);
    if let Some((k, _)) = known.iter().enumerate().find(|(k, r)| r.evaluation != *k) {
        return Err(SweepError::Definition {
            field: "journal".into(),
            message: format!("evaluation {k} is missing while later ones are journalled"),
        });
    }
    let mut driver =
        Driver { calibration, pool, budget, known, fit: Vec::new(), sink, failure: None, exhausted: false };
    driver.objective_at(calibration.start());
    let start_units: Vec<f64> = calibration.free.iter().map(|p| p.unit_of(p.start)).collect();
    let mut stopped = String::new();
    if driver.failure.is_none() && !driver.exhausted {
        let mut optimizer = CMAESOptions::new(start_units, INITIAL_STEP)
            .seed(calibration.definition.seed)
            .build(&mut driver)
            .map_err(|e| SweepError::Definition {
                field: "free".into(),
                message: format!("the optimizer refuses: {e:?}"),
            })?;
        let termination = loop {
            if let Some(termination) = optimizer.next() {
                break termination;
            }
        };
        stopped = termination.reasons.iter().map(|r| r.to_string()).collect::<Vec<_>>().join(", ");
    }
    if let Some(failure) = driver.failure.take() {
        return Err(failure);
    }
    let stopped = if driver.exhausted || driver.fit.len() >= budget {
        format!("the budget of {budget} evaluations was used")
    } else {
        format!("CMA-ES stopped after {} evaluations: {stopped}", driver.fit.len())
    };
    let fit = driver.fit;
    let best = best_of(&fit);
    let mut held_out: Vec<EvaluationRecord> = Vec::new();
    if calibration.terms.iter().any(|t| t.held_out) {
        let mut at = vec![0];
        if best != 0 {
            at.push(best);
        }
        for index in at {
            let parameters = &fit[index].parameters;
            let record = match held_known.iter().find(|r| &r.parameters == parameters) {
                Some(known) => known.clone(),
                None => {
                    let record = evaluate(calibration, parameters, Stage::HeldOut, index, &driver.pool)?;
                    sink.finished(&record, &fit[best]).map_err(SweepError::Sink)?;
                    record
                }
            };
            held_out.push(record);
        }
    }
    Ok(CalibrationRun { fit, held_out, best, stopped })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflection_folds_every_point_into_the_unit_interval() {
        assert_eq!(reflect(0.25), 0.25);
        assert_eq!(reflect(1.25), 0.75);
        assert_eq!(reflect(-0.25), 0.25);
        assert_eq!(reflect(2.5), 0.5);
        assert_eq!(reflect(-1.5), 0.5);
        assert_eq!(reflect(1.0), 1.0);
    }
}
