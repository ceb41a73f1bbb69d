//! The hull: the shape each segment collides with, in the segment's own frame. The world's
//! colliders, the start placement's clearance test and the replay viewer's drawing all take
//! it from [`segment_hull`], so what is drawn is what collides.

use serde::Serialize;

use crate::model::Model;

/// A segment's hull: a capsule along the segment's axis, centred on the segment's centre
/// (the points within `radius_m` of the axis from `-half_length_m` to `+half_length_m`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SegmentHull {
    /// Half the length of the capsule's core segment, along the heading, m.
    pub half_length_m: f64,
    /// The capsule's radius, m.
    pub radius_m: f64,
}

impl SegmentHull {
    /// The farthest the hull reaches from the segment's centre, m.
    pub fn reach_m(&self) -> f64 {
        self.half_length_m + self.radius_m
    }
}

/// The hull of segment `segment` (0 = head): the body's width across, its ends rounded within
/// the segment's pin-to-pin length.
pub fn segment_hull(model: &Model, segment: usize) -> SegmentHull {
    let radius_m = model.scenario.body.width_m / 2.0;
    SegmentHull { half_length_m: (model.segments[segment].length_m / 2.0 - radius_m).max(0.0), radius_m }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scenario;

    #[test]
    fn the_default_hull_spans_the_segment_within_its_pins() {
        // 11 cm segments, 6.8 cm wide: a core of 11 - 6.8 = 4.2 cm, reaching 5.5 cm each way.
        let model = Model::new(&Scenario::default()).unwrap();
        let hull = segment_hull(&model, 2);
        assert!((hull.radius_m - 0.034).abs() < 1e-12);
        assert!((hull.half_length_m - 0.021).abs() < 1e-12);
        assert!((hull.reach_m() - 0.055).abs() < 1e-12);
    }
}
