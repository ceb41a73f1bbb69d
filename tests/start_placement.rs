//! The robot starts at a random position inside the lattice, in its t = 0 gait shape, with a
//! random heading, clear of every post; when no such pose exists the trial refuses with a
//! clear error instead of starting inside a post.

use aquamilr_sim::trial::clear_of_posts;
use aquamilr_sim::{Model, Scenario, SimError, place};

#[test]
fn starts_are_clear_inside_the_region_and_in_the_gait_shape() {
    let scenario = Scenario::default().validate().unwrap();
    let model = Model::new(&scenario);
    let gait = model.controller.gait.suggested_angles_rad(0.0);
    let mut headings = Vec::new();
    for seed in 0..40 {
        let start = place(&model, seed).unwrap();
        assert!(clear_of_posts(&model, &start.poses, scenario.trial.start_clearance_m));
        assert_eq!(start.alpha_rad, gait);
        let n = start.poses.len() as f64;
        let centre = [
            start.poses.iter().map(|p| p.x_m).sum::<f64>() / n,
            start.poses.iter().map(|p| p.y_m).sum::<f64>() / n,
        ];
        let margin = scenario.trial.start_margin_m;
        assert!(centre.iter().all(|c| (margin - 1e-9..=2.0 - margin + 1e-9).contains(c)), "{centre:?}");
        headings.push(start.poses[0].heading_rad);
    }
    // Headings cover the circle.
    assert!(headings.iter().any(|h| *h > 2.0) && headings.iter().any(|h| *h < -2.0));
}

#[test]
fn a_lattice_with_no_room_is_a_clear_error() {
    let scenario = Scenario::from_value(serde_json::json!({
        "lattice": {"spacing_m": 0.12, "post_diameter_m": 0.1, "min_gap_m": 0.0},
        "trial": {"placement_attempts": 200},
    }))
    .unwrap();
    let model = Model::new(&scenario);
    let error = place(&model, 1).unwrap_err();
    assert!(matches!(error, SimError::Placement { attempts: 200, .. }));
    assert!(error.to_string().contains("trial.placement_attempts"), "{error}");
}
