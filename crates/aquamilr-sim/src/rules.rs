//! The trial's rule book: how a trial ends, the same for a simulated trial (judged tick by
//! tick) and for a robot's run read from its head track (judged sample by sample).

use crate::record::Outcome;
use crate::valid::ValidScenario;

/// The protocol's end rules, compiled from `trial.*`, the lattice region, the gait period and
/// the servos' overload time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrialRules {
    /// The lattice region, width and height from the origin, m.
    pub region_m: [f64; 2],
    /// Longest trial, s.
    pub max_time_s: f64,
    /// The jam window, s (`trial.jam_window_periods` gait periods).
    pub jam_window_s: f64,
    /// Net head progress over the jam window below which the body is jammed, m.
    pub jam_distance_m: f64,
    /// Time a servo may be held at stall before it shuts down, s.
    pub overload_time_s: f64,
}

/// What the rules look at, at one moment of a trial.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Moment {
    /// Time since the start, s.
    pub t_s: f64,
    /// The head's position, m.
    pub head_m: [f64; 2],
    /// The head's position one jam window earlier, once the trial has run that long, m.
    pub head_window_before_m: Option<[f64; 2]>,
    /// The longest any servo has been held at stall so far, s.
    pub longest_stall_s: f64,
    /// Whether the run is over at this moment for another reason (its time limit reached, or
    /// the end of a robot's record).
    pub last: bool,
}

impl TrialRules {
    /// The rules of `scenario`.
    pub fn of(scenario: &ValidScenario) -> Self {
        Self {
            region_m: scenario.lattice.region_m,
            max_time_s: scenario.trial.max_time_s,
            jam_window_s: scenario.trial.jam_window_periods / scenario.gait.temporal_freq_hz,
            jam_distance_m: scenario.trial.jam_distance_m,
            overload_time_s: scenario.servo.overload_time_s,
        }
    }

    /// Whether a servo held at stall for `stall_s` has tripped its overload shutdown.
    pub fn overloaded(&self, stall_s: f64) -> bool {
        stall_s >= self.overload_time_s
    }

    /// Whether `head_m` lies inside the lattice region.
    pub fn in_region(&self, head_m: [f64; 2]) -> bool {
        let [width, height] = self.region_m;
        (0.0..=width).contains(&head_m[0]) && (0.0..=height).contains(&head_m[1])
    }

    /// Whether a trial that has run `t_s` has reached its time limit.
    pub fn out_of_time(&self, t_s: f64) -> bool {
        t_s >= self.max_time_s - 1e-9
    }

    /// How the trial ends at `moment`, if it does, in this order: a servo tripped its overload
    /// shutdown (`motor_failure`); the head left the region (`traversed`); it moved less than
    /// the jam distance over the jam window (`jammed`); the run is over (`timeout`).
    pub fn decide(&self, moment: &Moment) -> Option<Outcome> {
        let jammed = moment.head_window_before_m.is_some_and(|before| {
            (moment.head_m[0] - before[0]).hypot(moment.head_m[1] - before[1]) < self.jam_distance_m
        });
        if self.overloaded(moment.longest_stall_s) {
            Some(Outcome::MotorFailure)
        } else if !self.in_region(moment.head_m) {
            Some(Outcome::Traversed)
        } else if jammed {
            Some(Outcome::Jammed)
        } else if moment.last {
            Some(Outcome::Timeout)
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rules() -> TrialRules {
        TrialRules {
            region_m: [2.0, 2.0],
            max_time_s: 240.0,
            jam_window_s: 40.0,
            jam_distance_m: 0.1,
            overload_time_s: 1.0,
        }
    }

    fn at(head_m: [f64; 2]) -> Moment {
        Moment { t_s: 50.0, head_m, head_window_before_m: None, longest_stall_s: 0.0, last: false }
    }

    #[test]
    fn each_rule_decides_in_its_order() {
        let rules = rules();
        assert_eq!(rules.decide(&at([1.0, 1.0])), None);
        assert_eq!(rules.decide(&at([2.1, 1.0])), Some(Outcome::Traversed));
        let stuck = Moment { head_window_before_m: Some([1.05, 1.0]), ..at([1.0, 1.0]) };
        assert_eq!(rules.decide(&stuck), Some(Outcome::Jammed));
        let moving = Moment { head_window_before_m: Some([1.2, 1.0]), ..at([1.0, 1.0]) };
        assert_eq!(rules.decide(&moving), None);
        assert_eq!(rules.decide(&Moment { last: true, ..moving }), Some(Outcome::Timeout));
        // An overload outranks everything; leaving the region outranks a jam.
        assert_eq!(rules.decide(&Moment { longest_stall_s: 1.0, ..stuck }), Some(Outcome::MotorFailure));
        let out_and_stuck = Moment { head_window_before_m: Some([2.1, 1.0]), ..at([2.1, 1.0]) };
        assert_eq!(rules.decide(&out_and_stuck), Some(Outcome::Traversed));
        assert!(rules.out_of_time(240.0 - 1e-12) && !rules.out_of_time(239.9));
    }
}
