//! Water on one segment: quadratic (resistive) drag across and along it, integrated exactly
//! along its length, and the added mass of the water it pushes sideways.

/// `int_{-l/2}^{l/2} (a + b s)|a + b s| ds` and `int s (a + b s)|a + b s| ds`: the drag
/// integrals of a straight segment whose normal velocity is `a + b s` at arc length `s` from
/// its centre (`a` the centre's normal velocity, `b` its angular velocity), exact including a
/// sign change of the velocity along the segment.
pub fn quadratic_moments(a: f64, b: f64, length: f64) -> (f64, f64) {
    let half = length / 2.0;
    if (b * half).abs() <= a.abs() {
        // No sign change: (a + b s)^2 times sign(a), a polynomial.
        let sign = a.signum();
        let force = sign * (a * a * length + b * b * length.powi(3) / 12.0);
        let moment = sign * a * b * length.powi(3) / 6.0;
        (force, moment)
    } else {
        // The velocity changes sign inside: integrate x|x| in x = a + b s (b is not small).
        let (x1, x2) = (a - b * half, a + b * half);
        let square = |x: f64| x * x * x.abs() / 3.0;
        let cube = |x: f64| x * x * x * x.abs() / 4.0 - a * x * x.abs() * x / 3.0;
        ((square(x2) - square(x1)) / b, (cube(x2) - cube(x1)) / (b * b))
    }
}

/// Drag and added-mass coefficients of one segment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentFluid {
    /// Segment length, m.
    pub length_m: f64,
    /// `rho C_n h / 2`: normal drag per unit length per (m/s)^2, kg/m^2.
    pub normal_drag_kg_m2: f64,
    /// `rho C_t h / 2`: axial drag per unit length per (m/s)^2, kg/m^2.
    pub axial_drag_kg_m2: f64,
    /// Sideways added mass, kg.
    pub lateral_added_mass_kg: f64,
    /// Along-axis added mass, kg.
    pub axial_added_mass_kg: f64,
}

/// Drag on a segment in its own frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentDrag {
    /// Force along the segment's axis (positive towards the head end), N.
    pub axial_n: f64,
    /// Force along the segment's left normal, N.
    pub normal_n: f64,
    /// Torque about its centre, positive counter-clockwise, N m.
    pub torque_nm: f64,
}

impl SegmentFluid {
    /// Drag for centre velocity (`axial_m_s`, `normal_m_s`) in the segment's frame and angular
    /// velocity `omega_rad_s`.
    pub fn drag(&self, axial_m_s: f64, normal_m_s: f64, omega_rad_s: f64) -> SegmentDrag {
        let (force, moment) = quadratic_moments(normal_m_s, omega_rad_s, self.length_m);
        SegmentDrag {
            axial_n: -self.axial_drag_kg_m2 * self.length_m * axial_m_s * axial_m_s.abs(),
            normal_n: -self.normal_drag_kg_m2 * force,
            torque_nm: -self.normal_drag_kg_m2 * moment,
        }
    }

    /// Added rotational inertia about the centre (strip theory: lateral added mass times
    /// `l^2 / 12`), kg m^2.
    pub fn added_inertia_kg_m2(&self) -> f64 {
        self.lateral_added_mass_kg * self.length_m * self.length_m / 12.0
    }
}

/// Which end of the body a segment is: the ends shed the water's momentum (Lighthill) and carry
/// the end faces' pressure drag.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BodyEnd {
    /// The head segment: its front face leads; it is the trailing end while the body backs.
    Head,
    /// A segment between the two.
    Middle,
    /// The tail segment: the trailing end while the body swims forwards.
    Tail,
}

/// The reactive forces that carrying the sideways added mass isotropically leaves out, and the
/// ends' pressure drag (`fluid.added_mass_cross_terms`, `fluid.tail_flux`,
/// `fluid.head_end_drag`, `fluid.tail_end_drag`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Reactive {
    /// Weight of Kirchhoff's cross terms, [0, 1].
    pub cross_terms: f64,
    /// Weight of Lighthill's momentum flux at the trailing end, [0, 1].
    pub tail_flux: f64,
    /// `rho C A / 2` of the head's end face, kg/m.
    pub head_drag_kg_m: f64,
    /// `rho C A / 2` of the tail's end face, kg/m.
    pub tail_drag_kg_m: f64,
}

impl Reactive {
    /// Whether it adds anything (a model without it steps exactly as before it existed).
    pub fn is_active(&self) -> bool {
        self.cross_terms != 0.0
            || self.tail_flux != 0.0
            || self.head_drag_kg_m != 0.0
            || self.tail_drag_kg_m != 0.0
    }
}

impl SegmentFluid {
    /// The reactive forces on this segment moving at `u` along its axis and `w` along its left
    /// normal (m/s) while turning at `omega` (rad/s), in its frame; `end` says whether it is the
    /// head or the tail.
    ///
    /// The body carries the sideways added mass `m_lat` in its own mass and inertia and the model
    /// removes `(m_lat - m_ax)` times the axial acceleration with a lagged force, so the water
    /// applies `-(m_ax (u' - w omega), m_lat (w' + u omega))`. Kirchhoff's equations for the
    /// water's momentum `(m_ax u, m_lat w)` give `-(m_ax u' - m_lat w omega, m_lat w' + m_ax u
    /// omega)` and Munk's moment `-(m_lat - m_ax) u w`: missing are `dm w omega` along the axis,
    /// `dm u omega` along the normal and the moment, `dm = m_lat - m_ax` (the cross terms). With
    /// them the energy `(m + m_ax) u^2/2 + (m + m_lat) w^2/2 + (I + I_a) omega^2/2` is conserved.
    ///
    /// Lighthill's (1971) elongated-body thrust is the momentum shed at the trailing end: the water
    /// leaves the body's reach with sideways momentum `m' w` per length at the rate `u`, and a
    /// pressure term `m' w^2 / 2` acts along the axis: `F = m' (w^2/2 e_a - u w e_n)` at the tail
    /// point (u > 0; `w` the tail point's normal speed, `m'` the sideways added mass per length),
    /// mirrored at the head while the body backs. In the small-amplitude limit its mean is
    /// Lighthill's thrust `m'/2 (h_t^2 - U^2 h_x^2)`.
    ///
    /// The end faces: `-rho C A u|u| / 2` along the axis of the head and of the tail.
    pub fn reactive(&self, reactive: &Reactive, end: BodyEnd, u: f64, w: f64, omega: f64) -> SegmentDrag {
        let dm = self.lateral_added_mass_kg - self.axial_added_mass_kg;
        let cross = reactive.cross_terms;
        let mut force = SegmentDrag {
            axial_n: cross * dm * w * omega,
            normal_n: cross * dm * u * omega,
            torque_nm: -cross * dm * u * w,
        };
        let half = self.length_m / 2.0;
        let per_length = self.lateral_added_mass_kg / self.length_m;
        let flux = reactive.tail_flux * per_length;
        match end {
            BodyEnd::Tail => {
                // The tail point is half a segment behind the centre.
                let w_tail = w - omega * half;
                if u > 0.0 {
                    let normal = -flux * u * w_tail;
                    force.axial_n += flux * 0.5 * w_tail * w_tail;
                    force.normal_n += normal;
                    force.torque_nm -= half * normal;
                }
                force.axial_n -= reactive.tail_drag_kg_m * u * u.abs();
            }
            BodyEnd::Head => {
                let w_head = w + omega * half;
                if u < 0.0 {
                    let normal = flux * u * w_head;
                    force.axial_n -= flux * 0.5 * w_head * w_head;
                    force.normal_n += normal;
                    force.torque_nm += half * normal;
                }
                force.axial_n -= reactive.head_drag_kg_m * u * u.abs();
            }
            BodyEnd::Middle => {}
        }
        force
    }
}

/// Depth of a floating circle of diameter `diameter_m` whose immersed area is `fraction` of
/// its cross-section, m (the projected height seen by a sideways flow).
pub fn immersed_depth_m(diameter_m: f64, fraction: f64) -> f64 {
    // Immersed area fraction of a circular segment of central angle t: (t - sin t) / (2 pi);
    // depth = r (1 - cos(t/2)). Bisection on t in [0, 2 pi] (the fraction is monotonic in t;
    // it is flat to third order at 2 pi, so a full circle is answered directly).
    if fraction >= 1.0 {
        return diameter_m;
    }
    let (mut low, mut high) = (0.0, std::f64::consts::TAU);
    for _ in 0..100 {
        let mid = 0.5 * (low + high);
        if (mid - f64::sin(mid)) / std::f64::consts::TAU < fraction {
            low = mid;
        } else {
            high = mid;
        }
    }
    let angle = 0.5 * (low + high);
    diameter_m / 2.0 * (1.0 - (angle / 2.0).cos())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn numeric(a: f64, b: f64, length: f64) -> (f64, f64) {
        let n = 200_000;
        let ds = length / n as f64;
        let (mut force, mut moment) = (0.0, 0.0);
        for k in 0..n {
            let s = -length / 2.0 + (k as f64 + 0.5) * ds;
            let v = a + b * s;
            force += v * v.abs() * ds;
            moment += s * v * v.abs() * ds;
        }
        (force, moment)
    }

    #[test]
    fn moments_match_quadrature_with_and_without_a_sign_change() {
        for (a, b) in
            [(0.3, 0.0), (0.3, 1.0), (-0.2, 2.5), (0.05, 3.0), (0.0, -1.0), (0.0, 0.0), (-0.4, -0.5)]
        {
            let (force, moment) = quadratic_moments(a, b, 0.11);
            let (nf, nm) = numeric(a, b, 0.11);
            assert!((force - nf).abs() < 1e-9 * (1.0 + nf.abs()), "force {a} {b}: {force} vs {nf}");
            assert!((moment - nm).abs() < 1e-10 * (1.0 + nm.abs()), "moment {a} {b}: {moment} vs {nm}");
        }
    }

    #[test]
    fn pure_rotation_has_no_net_force_and_the_l4_over_32_moment() {
        // v = b s: force 0 by symmetry; moment = b|b| int s^2 |s| ds = b|b| l^4 / 32.
        let (force, moment) = quadratic_moments(0.0, 2.0, 0.2);
        assert!(force.abs() < 1e-15);
        assert!((moment - 4.0 * 0.2f64.powi(4) / 32.0).abs() < 1e-15);
    }

    #[test]
    fn drag_opposes_motion() {
        let segment = SegmentFluid {
            length_m: 0.11,
            normal_drag_kg_m2: 20.0,
            axial_drag_kg_m2: 2.0,
            lateral_added_mass_kg: 0.2,
            axial_added_mass_kg: 0.004,
        };
        let drag = segment.drag(0.1, -0.2, 0.5);
        assert!(drag.axial_n < 0.0 && drag.normal_n > 0.0 && drag.torque_nm < 0.0);
        // Broadside at 0.2 m/s: 20 kg/m^2 * 0.11 m * 0.04 m^2/s^2 = 0.088 N.
        assert!((segment.drag(0.0, 0.2, 0.0).normal_n + 0.088).abs() < 1e-12);
    }

    #[test]
    fn half_immersed_circle_is_immersed_to_its_radius() {
        assert!((immersed_depth_m(0.068, 0.5) - 0.034).abs() < 1e-12);
        assert!((immersed_depth_m(0.068, 1.0) - 0.068).abs() < 1e-12);
        assert!(immersed_depth_m(0.068, 0.25) < 0.034);
    }
}
