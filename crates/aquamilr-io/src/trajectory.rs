//! `trajectory.csv`: one row per control tick, angles in degrees, cable lengths in mm.

use aquamilr_control::JOINT_COUNT;
use aquamilr_sim::scenario::SEGMENT_COUNT;
use aquamilr_sim::{PostForce, TickRecord};

/// Per-joint columns, in order; each is suffixed with the joint number 1..=5.
pub const JOINT_COLUMNS: [&str; 15] = [
    "alpha_suggested_deg",
    "alpha_deg",
    "torque_left_nm",
    "torque_right_nm",
    "g",
    "goal_left_mm",
    "goal_right_mm",
    "cable_left_mm",
    "cable_right_mm",
    "load_left",
    "load_right",
    "tension_left_n",
    "tension_right_n",
    "pwm_left",
    "pwm_right",
];

/// Per-segment pose columns, in order; each is prefixed with `seg<k>_`, k = 0 (head) ..= 5.
pub const SEGMENT_COLUMNS: [&str; 3] = ["x_m", "y_m", "heading_rad"];

/// The last column: the posts pressed this tick, `post:force_n` pairs joined by `;`, sorted by
/// post index (the index into the scenario's post list), e.g. `17:2.5;23:0.41`; empty when no
/// post is touched.
pub const POST_FORCES_COLUMN: &str = "post_forces";

/// The name of segment `segment`'s pose column `column` (one of [`SEGMENT_COLUMNS`]).
pub fn segment_column(segment: usize, column: &str) -> String {
    format!("seg{segment}_{column}")
}

/// The header: `t_s, head_x_m, head_y_m, heading_rad`, the joint columns of joints 1..=5,
/// `contact_force_n`; then (appended later, so older readers keep their positions) every
/// segment's pose `seg0_x_m, seg0_y_m, seg0_heading_rad, ..., seg5_heading_rad`, the hold
/// flags `g_held_1..g_held_5` (1 while eq. 4 holds the joint's G raised, else 0) and
/// `post_forces`.
pub fn header() -> Vec<String> {
    let mut columns: Vec<String> = ["t_s", "head_x_m", "head_y_m", "heading_rad"].map(String::from).to_vec();
    for joint in 1..=JOINT_COUNT {
        columns.extend(JOINT_COLUMNS.iter().map(|name| format!("{name}_{joint}")));
    }
    columns.push("contact_force_n".into());
    for segment in 0..SEGMENT_COUNT {
        columns.extend(SEGMENT_COLUMNS.iter().map(|name| segment_column(segment, name)));
    }
    columns.extend((1..=JOINT_COUNT).map(|joint| format!("g_held_{joint}")));
    columns.push(POST_FORCES_COLUMN.into());
    columns
}

/// The numeric values of one tick in [`header`] order, every column but the last
/// ([`POST_FORCES_COLUMN`], see [`post_forces_text`]).
pub fn row(tick: &TickRecord) -> Vec<f64> {
    let mut values = vec![tick.t_s, tick.head.x_m, tick.head.y_m, tick.head.heading_rad];
    for j in 0..JOINT_COUNT {
        values.extend([
            tick.alpha_suggested_rad[j].to_degrees(),
            tick.alpha_rad[j].to_degrees(),
            tick.shaft_torque_nm[j].left,
            tick.shaft_torque_nm[j].right,
            tick.g[j],
            tick.goal_m[j].left * 1e3,
            tick.goal_m[j].right * 1e3,
            tick.cable_m[j].left * 1e3,
            tick.cable_m[j].right * 1e3,
            tick.load[j].left,
            tick.load[j].right,
            tick.tension_n[j].left,
            tick.tension_n[j].right,
            tick.present_pwm[j].left,
            tick.present_pwm[j].right,
        ]);
    }
    values.push(tick.contact_force_n);
    for pose in &tick.segments {
        values.extend([pose.x_m, pose.y_m, pose.heading_rad]);
    }
    values.extend(tick.g_held.map(|held| if held { 1.0 } else { 0.0 }));
    values
}

/// The [`POST_FORCES_COLUMN`] cell of a tick.
pub fn post_forces_text(forces: &[PostForce]) -> String {
    forces.iter().map(|force| format!("{}:{}", force.post, force.force_n)).collect::<Vec<_>>().join(";")
}

/// Reads a [`POST_FORCES_COLUMN`] cell; the error names the first malformed pair.
pub fn parse_post_forces(text: &str) -> Result<Vec<PostForce>, String> {
    text.split(';')
        .map(str::trim)
        .filter(|pair| !pair.is_empty())
        .map(|pair| {
            let parsed = pair.split_once(':').and_then(|(post, force)| {
                Some(PostForce { post: post.trim().parse().ok()?, force_n: force.trim().parse().ok()? })
            });
            parsed.ok_or_else(|| format!("{pair:?} is not post:force_n"))
        })
        .collect()
}

/// The whole CSV in memory (numbers printed in Rust's shortest round-trip form, so the same
/// trial gives the same bytes).
pub fn to_csv(ticks: &[TickRecord]) -> Vec<u8> {
    let mut writer = csv::Writer::from_writer(Vec::new());
    writer.write_record(header()).expect("writing to memory cannot fail");
    for tick in ticks {
        let mut cells: Vec<String> = row(tick).iter().map(|v| v.to_string()).collect();
        cells.push(post_forces_text(&tick.post_forces));
        writer.write_record(cells).expect("writing to memory cannot fail");
    }
    writer.into_inner().expect("writing to memory cannot fail")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_has_every_column_once_with_the_new_ones_at_the_end() {
        let header = header();
        let joint = JOINT_COLUMNS.len();
        assert_eq!(header.len(), 4 + joint * 5 + 1 + 3 * 6 + 5 + 1);
        assert_eq!(header[4], "alpha_suggested_deg_1");
        assert_eq!(header[4 + joint - 1], "pwm_right_1");
        // The poses, holds and post forces follow contact_force_n.
        assert_eq!(header[4 + joint * 5], "contact_force_n");
        assert_eq!(header[4 + joint * 5 + 1], "seg0_x_m");
        assert_eq!(header[4 + joint * 5 + 18], "seg5_heading_rad");
        assert_eq!(header[header.len() - 2], "g_held_5");
        assert_eq!(header.last().unwrap(), POST_FORCES_COLUMN);
        let mut sorted = header.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), header.len());
    }

    #[test]
    fn post_forces_round_trip_through_their_cell() {
        let forces = vec![PostForce { post: 3, force_n: 2.5 }, PostForce { post: 40, force_n: 0.125 }];
        let text = post_forces_text(&forces);
        assert_eq!(text, "3:2.5;40:0.125");
        assert_eq!(parse_post_forces(&text).unwrap(), forces);
        assert_eq!(parse_post_forces("").unwrap(), vec![]);
        assert!(parse_post_forces("3:2.5;x").unwrap_err().contains("\"x\""));
    }
}
