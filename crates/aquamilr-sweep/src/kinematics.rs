//! The kinematic bound on speed: how far a body that holds the commanded serpenoid shape can
//! advance in one gait cycle without slipping sideways (a train on a track of its own shape).
//!
//! Eq. 1 bends joint i by `A sin(2 pi xi i / N - 2 pi omega t)`. The heading of segment k is
//! the sum of the joint angles before it, a sinusoid along the body of amplitude
//! `theta = A / (2 sin(pi xi / N))` (the discrete sum of a sine of phase step `2 pi xi / N`).
//! Without slip the body slides along its own curve, one arc wavelength `lambda = N L / xi` per
//! cycle (L a segment's length); the curve's extent along the travel is `lambda J0(theta)`, the
//! mean of `cos(theta sin s)` over a wave. That is the no-slip advance per cycle.

/// The Bessel function J0 by its integral `(1/pi) int_0^pi cos(x sin t) dt` (Simpson, 400
/// intervals: |error| < 1e-12 for |x| <= 10).
pub fn bessel_j0(x: f64) -> f64 {
    let n = 400;
    let h = std::f64::consts::PI / n as f64;
    let f = |t: f64| (x * t.sin()).cos();
    let sum: f64 = (1..n).map(|k| if k % 2 == 1 { 4.0 } else { 2.0 } * f(k as f64 * h)).sum();
    (f(0.0) + sum + f(std::f64::consts::PI)) * h / 3.0 / std::f64::consts::PI
}

/// The amplitude of the segments' heading along the body, rad, for joint amplitude
/// `amplitude_rad`, `xi` waves along `joints` joints.
pub fn heading_amplitude_rad(amplitude_rad: f64, xi: f64, joints: usize) -> f64 {
    amplitude_rad / (2.0 * (std::f64::consts::PI * xi / joints as f64).sin())
}

/// The body's arc wavelength, m: `joints x segment length / xi`.
pub fn arc_wavelength_m(segment_length_m: f64, xi: f64, joints: usize) -> f64 {
    joints as f64 * segment_length_m / xi
}

/// The most a body holding the shape of joint amplitude `amplitude_rad` advances per cycle
/// without slip, m.
pub fn no_slip_advance_m(segment_length_m: f64, amplitude_rad: f64, xi: f64, joints: usize) -> f64 {
    arc_wavelength_m(segment_length_m, xi, joints)
        * bessel_j0(heading_amplitude_rad(amplitude_rad, xi, joints))
}

/// The joint amplitude, rad, at which the no-slip advance per cycle is `advance_m`; None if no
/// amplitude gives it (beyond one arc wavelength a cycle, a body must slip forward).
pub fn amplitude_for_advance_rad(
    advance_m: f64,
    segment_length_m: f64,
    xi: f64,
    joints: usize,
) -> Option<f64> {
    let wavelength = arc_wavelength_m(segment_length_m, xi, joints);
    let wanted = advance_m / wavelength;
    if !(0.0..=1.0).contains(&wanted) {
        return None;
    }
    // J0 falls from 1 at 0 to 0 at 2.4048: bisect the heading amplitude on that stretch.
    let (mut low, mut high) = (0.0f64, 2.404_825_557_695_773);
    for _ in 0..100 {
        let middle = 0.5 * (low + high);
        if bessel_j0(middle) > wanted { low = middle } else { high = middle }
    }
    let heading = 0.5 * (low + high);
    Some(heading * 2.0 * (std::f64::consts::PI * xi / joints as f64).sin())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn j0_matches_tabulated_values() {
        // Abramowitz & Stegun, table 9.1.
        assert!((bessel_j0(0.0) - 1.0).abs() < 1e-12);
        assert!((bessel_j0(1.0) - 0.765_197_686_557_967).abs() < 1e-12);
        assert!((bessel_j0(2.0) - 0.223_890_779_141_236).abs() < 1e-12);
        assert!(bessel_j0(2.404_825_557_695_773).abs() < 1e-12);
    }

    #[test]
    fn the_papers_gait_advances_at_most_0_57_m_a_cycle_without_slip() {
        // A = 55 deg, xi = 0.6, 5 joints of 0.11 m: phase step 0.754 rad, heading amplitude
        // 55 / (2 sin 0.377) = 74.7 deg = 1.3038 rad; lambda = 0.917 m; J0(1.3038) = 0.6181
        // (J0(1.3) = 0.62009, slope -J1(1.3) = -0.522): 0.5666 m.
        let heading = heading_amplitude_rad(55f64.to_radians(), 0.6, 5).to_degrees();
        assert!((heading - 74.70).abs() < 0.01, "{heading}");
        assert!((arc_wavelength_m(0.11, 0.6, 5) - 0.916_667).abs() < 1e-6);
        let advance = no_slip_advance_m(0.11, 55f64.to_radians(), 0.6, 5);
        assert!((advance - 0.5666).abs() < 0.0005, "{advance}");
        // 0.83 m a cycle needs J0(theta) = 0.9055: theta = 0.62 rad, a joint amplitude of 26 deg
        // (2 sin 0.377 x 0.62 rad).
        let needed = amplitude_for_advance_rad(0.83, 0.11, 0.6, 5).unwrap().to_degrees();
        assert!((no_slip_advance_m(0.11, needed.to_radians(), 0.6, 5) - 0.83).abs() < 1e-9);
        assert!((needed - 26.3).abs() < 0.2, "{needed}");
        assert_eq!(amplitude_for_advance_rad(1.0, 0.11, 0.6, 5), None);
    }
}
