//! Exact cable geometry of one joint (paper, eq. 2) and its inverse: cable length <-> the
//! joint-angle bound that length imposes.

use serde::{Deserialize, Serialize};

/// Which cable of a joint. The left cable lies on the body's left; it lengthens as alpha grows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Side {
    /// The cable on the body's left: it bounds alpha from above.
    Left,
    /// The cable on the body's right: it bounds alpha from below.
    Right,
}

impl Side {
    /// Both sides, left first.
    pub const BOTH: [Side; 2] = [Side::Left, Side::Right];

    /// `"left"` or `"right"`.
    pub fn name(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }
}

/// A value for each cable of a joint. In files it is `{"left": .., "right": ..}`, either key
/// defaulted if missing, no other key allowed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default, bound(deserialize = "T: Deserialize<'de> + Default"))]
pub struct CablePair<T> {
    /// The left cable's value.
    pub left: T,
    /// The right cable's value.
    pub right: T,
}

impl<T> CablePair<T> {
    /// The value of `side`.
    pub fn get(&self, side: Side) -> &T {
        match side {
            Side::Left => &self.left,
            Side::Right => &self.right,
        }
    }

    /// The value of `side`, mutably.
    pub fn get_mut(&mut self, side: Side) -> &mut T {
        match side {
            Side::Left => &mut self.left,
            Side::Right => &mut self.right,
        }
    }

    /// Builds a pair by calling `f` for the left, then the right cable.
    pub fn from_fn(mut f: impl FnMut(Side) -> T) -> Self {
        let left = f(Side::Left);
        let right = f(Side::Right);
        Self { left, right }
    }

    /// Applies `f` to both values.
    pub fn map<U>(self, mut f: impl FnMut(T) -> U) -> CablePair<U> {
        CablePair { left: f(self.left), right: f(self.right) }
    }
}

/// The geometry of fig. 2A: each cable runs between two anchors `Lc` off the body axis and `Lj`
/// before and after the joint's pin.
///
/// `L_left(alpha) = 2 sqrt(Lc^2 + Lj^2) cos(-alpha/2 + atan(Lc/Lj))`, and `L_right` with `+alpha/2`.
/// Positive alpha bends the body to its right, so the left cable is then the longer one.
///
/// Built by [`CableGeometry::new`], which computes the two quantities every length and lever
/// needs once (they were an `atan2` and a `hypot` per call, in the physics step's hot path).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CableGeometry {
    /// Lc: lateral offset of a cable anchor from the body axis, m.
    pub lc_m: f64,
    /// Lj: axial distance from the joint pin to a cable anchor, m.
    pub lj_m: f64,
    /// `sqrt(Lc^2 + Lj^2)`, m.
    half_span_m: f64,
    /// `atan(Lc / Lj)`, rad.
    anchor_angle_rad: f64,
}

impl Default for CableGeometry {
    /// The lab control code's geometry: `2 sqrt(Lc^2+Lj^2)` = 8988.36 ticks of 0.0073 mm and
    /// `atan(Lc/Lj)` = 0.7328 rad, i.e. Lc = 21.95 mm, Lj = 24.38 mm.
    fn default() -> Self {
        Self::new(0.021_95, 0.024_38)
    }
}

impl CableGeometry {
    /// The geometry of anchors `lc_m` off the axis and `lj_m` from the pin, m.
    pub fn new(lc_m: f64, lj_m: f64) -> Self {
        Self { lc_m, lj_m, half_span_m: lc_m.hypot(lj_m), anchor_angle_rad: lc_m.atan2(lj_m) }
    }

    /// `sqrt(Lc^2 + Lj^2)`, m.
    pub fn half_span_m(&self) -> f64 {
        self.half_span_m
    }

    /// `atan(Lc / Lj)`, rad.
    pub fn anchor_angle_rad(&self) -> f64 {
        self.anchor_angle_rad
    }

    /// The bend beyond which eq. 2 stops being monotonic, `2 atan(Lc/Lj)` (about 84 deg), rad.
    /// The left cable is longest there; amplitudes and joint ranges must stay below it.
    pub fn monotonic_limit_rad(&self) -> f64 {
        2.0 * self.anchor_angle_rad()
    }

    /// The longest a cable can be stretched by bending the joint, `2 sqrt(Lc^2 + Lj^2)`, m.
    pub fn longest_m(&self) -> f64 {
        2.0 * self.half_span_m()
    }

    /// Length of the `side` cable when the joint is at `alpha_rad` and the cable taut, m (eq. 2).
    pub fn length_m(&self, side: Side, alpha_rad: f64) -> f64 {
        let beta = self.anchor_angle_rad();
        let half = match side {
            Side::Left => -alpha_rad / 2.0,
            Side::Right => alpha_rad / 2.0,
        };
        2.0 * self.half_span_m() * (half + beta).cos()
    }

    /// `|dL/dalpha|` of the `side` cable at `alpha_rad`: its lever arm about the pin, m.
    /// A tension F in the cable puts a torque F times this on the joint.
    pub fn lever_arm_m(&self, side: Side, alpha_rad: f64) -> f64 {
        let beta = self.anchor_angle_rad();
        let half = match side {
            Side::Left => -alpha_rad / 2.0,
            Side::Right => alpha_rad / 2.0,
        };
        self.half_span_m() * (beta + half).sin()
    }

    /// The joint-angle bound a taut `side` cable of length `length_m` imposes, rad: an upper
    /// bound for the left cable, a lower bound for the right one (the inverse of eq. 2 on its
    /// monotonic branch). A cable longer than [`Self::longest_m`] imposes none: the result is
    /// `+inf` (left) or `-inf` (right).
    pub fn bound_rad(&self, side: Side, length_m: f64) -> f64 {
        let ratio = length_m / self.longest_m();
        let beta = self.anchor_angle_rad();
        match side {
            Side::Left if ratio >= 1.0 => f64::INFINITY,
            Side::Right if ratio >= 1.0 => f64::NEG_INFINITY,
            Side::Left => 2.0 * (beta - ratio.max(-1.0).acos()),
            Side::Right => 2.0 * (ratio.max(-1.0).acos() - beta),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geometry() -> CableGeometry {
        CableGeometry::default()
    }

    #[test]
    fn straight_joint_has_both_cables_at_twice_lj() {
        // alpha = 0: cos(atan(Lc/Lj)) = Lj / sqrt(Lc^2+Lj^2), so L = 2 Lj = 48.76 mm.
        let g = geometry();
        for side in Side::BOTH {
            assert!((g.length_m(side, 0.0) - 0.048_76).abs() < 1e-12);
            // The lever arm of a straight joint is Lc.
            assert!((g.lever_arm_m(side, 0.0) - 0.021_95).abs() < 1e-12);
        }
    }

    #[test]
    fn lengths_match_hand_computed_values() {
        // Computed by hand (python math) from eq. 2 with Lc = 21.95 mm, Lj = 24.38 mm.
        let g = geometry();
        let a55 = 55f64.to_radians();
        assert!((g.length_m(Side::Left, 0.5) - 0.058_105_203_5).abs() < 1e-9);
        assert!((g.length_m(Side::Right, 0.5) - 0.036_383_135_9).abs() < 1e-9);
        assert!((g.length_m(Side::Left, a55) - 0.063_521_412_3).abs() < 1e-9);
        assert!((g.length_m(Side::Right, a55) - 0.022_979_884_1).abs() < 1e-9);
        assert!((g.lever_arm_m(Side::Left, a55) - 0.008_212_456_6).abs() < 1e-9);
        assert!((g.lever_arm_m(Side::Right, a55) - 0.030_727_319_0).abs() < 1e-9);
        // Mirror symmetry: the left cable at alpha is the right cable at -alpha.
        assert_eq!(g.length_m(Side::Left, -0.7), g.length_m(Side::Right, 0.7));
    }

    #[test]
    fn positive_alpha_makes_the_left_cable_longer() {
        let g = geometry();
        for alpha in [0.1, 0.5, 1.2] {
            assert!(g.length_m(Side::Left, alpha) > g.length_m(Side::Right, alpha));
        }
    }

    #[test]
    fn monotonic_limit_is_about_84_degrees() {
        let g = geometry();
        assert!((g.monotonic_limit_rad().to_degrees() - 84.0).abs() < 0.05);
        let peak = g.length_m(Side::Left, g.monotonic_limit_rad());
        assert!((peak - g.longest_m()).abs() < 1e-15);
        assert!(g.length_m(Side::Left, g.monotonic_limit_rad() + 0.1) < peak);
    }

    #[test]
    fn lever_arm_is_the_derivative_of_length() {
        let g = geometry();
        let h = 1e-7;
        for alpha in [-1.0, -0.2, 0.0, 0.4, 1.1] {
            let dl = (g.length_m(Side::Left, alpha + h) - g.length_m(Side::Left, alpha - h)) / (2.0 * h);
            let dr = (g.length_m(Side::Right, alpha + h) - g.length_m(Side::Right, alpha - h)) / (2.0 * h);
            assert!((dl - g.lever_arm_m(Side::Left, alpha)).abs() < 1e-8);
            assert!((dr + g.lever_arm_m(Side::Right, alpha)).abs() < 1e-8);
        }
    }

    #[test]
    fn bound_inverts_length_on_the_monotonic_branch() {
        let g = geometry();
        for alpha in [-1.3, -0.6, 0.0, 0.3, 0.96, 1.4] {
            for side in Side::BOTH {
                let back = g.bound_rad(side, g.length_m(side, alpha));
                assert!((back - alpha).abs() < 1e-9, "{side:?} {alpha} -> {back}");
            }
        }
        assert_eq!(g.bound_rad(Side::Left, 0.08), f64::INFINITY);
        assert_eq!(g.bound_rad(Side::Right, 0.08), f64::NEG_INFINITY);
    }
}
