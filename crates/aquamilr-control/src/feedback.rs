//! The decentralised torque-feedback G controller (paper, eq. 4), as the robot runs it.

use crate::gait::JOINT_COUNT;

/// Constants of eq. 4, all evaluated per control tick, as `compliance.*` compiles to them
/// ([`crate::ControllerSettings::compile`] checks the thresholds).
#[derive(Clone, Debug, PartialEq)]
pub struct FeedbackParams {
    /// Load thresholds as fractions of stall torque T, ascending (paper: 0.3, 0.5, 0.7).
    pub thresholds: Vec<f64>,
    /// G added per threshold reached (paper: 0.2).
    pub step: f64,
    /// Ticks a raised G is held before it is re-evaluated (lab code: 10 ticks = 0.5 s at 20 Hz).
    pub hold_ticks: u32,
}

impl Default for FeedbackParams {
    fn default() -> Self {
        Self { thresholds: vec![0.3, 0.5, 0.7], step: 0.2, hold_ticks: 10 }
    }
}

/// Per-joint state of eq. 4: `G_i = G_base + step * #{thresholds <= tau_i}`.
///
/// As in the lab code: tau_i is the larger |load| of the joint's two servos; G is re-evaluated
/// only when no hold is running; a raise above the base starts a hold of `hold_ticks` ticks
/// (the raising tick included) during which G neither rises nor falls; when it ends, G is
/// recomputed from the load of that tick (back to the base if below every threshold).
#[derive(Clone, Debug, PartialEq)]
pub struct TorqueFeedback {
    params: FeedbackParams,
    base_g: [f64; JOINT_COUNT],
    g: [f64; JOINT_COUNT],
    hold_remaining: [u32; JOINT_COUNT],
    held: [bool; JOINT_COUNT],
}

impl TorqueFeedback {
    /// A controller at rest: every joint at its base G, no hold running.
    pub fn new(params: FeedbackParams, base_g: [f64; JOINT_COUNT]) -> Self {
        Self { params, base_g, g: base_g, hold_remaining: [0; JOINT_COUNT], held: [false; JOINT_COUNT] }
    }

    /// The G each joint currently has.
    pub fn g(&self) -> [f64; JOINT_COUNT] {
        self.g
    }

    /// Whether each joint's G of the last [`Self::update`] was under a hold: raised and held,
    /// not re-evaluated (the raising tick and the `hold_ticks - 1` after it).
    pub fn held(&self) -> [bool; JOINT_COUNT] {
        self.held
    }

    /// Advances one control tick with each joint's load (the larger |load| of its two servos,
    /// as a fraction of stall torque) and returns the G to apply this tick.
    pub fn update(&mut self, load_fraction: [f64; JOINT_COUNT]) -> [f64; JOINT_COUNT] {
        for joint in 0..JOINT_COUNT {
            if self.hold_remaining[joint] > 0 {
                self.hold_remaining[joint] -= 1;
                self.held[joint] = true;
                continue;
            }
            let load = load_fraction[joint].abs();
            let reached = self.params.thresholds.iter().filter(|&&threshold| load >= threshold).count();
            self.g[joint] = self.base_g[joint] + self.params.step * reached as f64;
            self.held[joint] = reached > 0 && self.params.hold_ticks > 0;
            if reached > 0 {
                self.hold_remaining[joint] = self.params.hold_ticks.saturating_sub(1);
            }
        }
        self.g
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn controller() -> TorqueFeedback {
        TorqueFeedback::new(FeedbackParams::default(), [1.0; JOINT_COUNT])
    }

    fn loads(joint: usize, load: f64) -> [f64; JOINT_COUNT] {
        let mut all = [0.0; JOINT_COUNT];
        all[joint] = load;
        all
    }

    #[test]
    fn each_threshold_adds_one_step() {
        for (load, want) in [
            (0.0, 1.0),
            (0.29, 1.0),
            (0.3, 1.2),
            (0.5, 1.4),
            (0.69, 1.4),
            (0.7, 1.6),
            (1.0, 1.6),
            (-0.55, 1.4),
        ] {
            let g = controller().update(loads(2, load));
            assert!((g[2] - want).abs() < 1e-12, "load {load}: G {} not {want}", g[2]);
            assert_eq!(g[0], 1.0, "other joints keep the base G");
        }
    }

    #[test]
    fn a_raise_holds_for_exactly_hold_ticks() {
        let mut c = controller();
        // Tick 0: a load above 0.3 T raises G to 1.2, then the load vanishes.
        assert!((c.update(loads(0, 0.35))[0] - 1.2).abs() < 1e-12);
        for tick in 1..10 {
            assert!((c.update(loads(0, 0.0))[0] - 1.2).abs() < 1e-12, "held at tick {tick}");
        }
        // Tick 10 (0.5 s at 20 Hz): re-evaluated, back to the base.
        assert_eq!(c.update(loads(0, 0.0))[0], 1.0);
    }

    #[test]
    fn the_hold_is_reported_on_exactly_the_held_ticks() {
        let mut c = controller();
        c.update(loads(3, 0.1));
        assert_eq!(c.held(), [false; JOINT_COUNT], "below every threshold nothing is held");
        // The raising tick and the nine after it are held; the tick that re-evaluates is not
        // (its load is below every threshold, so G is back at the base).
        for tick in 0..10 {
            c.update(loads(3, if tick == 0 { 0.6 } else { 0.0 }));
            assert_eq!(c.held(), [false, false, false, true, false], "tick {tick}");
        }
        c.update(loads(3, 0.0));
        assert_eq!(c.held(), [false; JOINT_COUNT]);
        // Without a hold (hold_ticks = 0) a raise is never reported as held.
        let params = FeedbackParams { hold_ticks: 0, ..FeedbackParams::default() };
        let mut unheld = TorqueFeedback::new(params, [1.0; JOINT_COUNT]);
        assert!((unheld.update(loads(0, 0.9))[0] - 1.6).abs() < 1e-12);
        assert_eq!(unheld.held(), [false; JOINT_COUNT]);
    }

    #[test]
    fn a_hold_neither_rises_nor_falls() {
        let mut c = controller();
        c.update(loads(1, 0.31));
        // A larger load during the hold does not raise G further.
        assert!((c.update(loads(1, 0.9))[1] - 1.2).abs() < 1e-12);
        for _ in 2..10 {
            c.update(loads(1, 0.9));
        }
        // When the hold ends, G follows the load of that tick and a new hold starts.
        assert!((c.update(loads(1, 0.9))[1] - 1.6).abs() < 1e-12);
        assert!((c.update(loads(1, 0.0))[1] - 1.6).abs() < 1e-12);
    }

    #[test]
    fn base_g_is_per_joint() {
        let mut c = TorqueFeedback::new(FeedbackParams::default(), [0.5, 1.0, 1.0, 1.0, 1.5]);
        let g = c.update([0.4, 0.0, 0.0, 0.0, 0.4]);
        assert!((g[0] - 0.7).abs() < 1e-12 && (g[4] - 1.7).abs() < 1e-12 && g[1] == 1.0);
    }
}
