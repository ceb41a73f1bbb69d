//! `trajectory.csv`: one row per control tick, angles in degrees, cable lengths in mm.

use aquamilr_control::JOINT_COUNT;
use aquamilr_sim::TickRecord;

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

/// The header: `t_s, head_x_m, head_y_m, heading_rad`, the joint columns of joints 1..=5,
/// then `contact_force_n`.
pub fn header() -> Vec<String> {
    let mut columns: Vec<String> = ["t_s", "head_x_m", "head_y_m", "heading_rad"].map(String::from).to_vec();
    for joint in 1..=JOINT_COUNT {
        columns.extend(JOINT_COLUMNS.iter().map(|name| format!("{name}_{joint}")));
    }
    columns.push("contact_force_n".into());
    columns
}

/// The values of one tick in [`header`] order.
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
    values
}

/// The whole CSV in memory (numbers printed in Rust's shortest round-trip form, so the same
/// trial gives the same bytes).
pub fn to_csv(ticks: &[TickRecord]) -> Vec<u8> {
    let mut writer = csv::Writer::from_writer(Vec::new());
    writer.write_record(header()).expect("writing to memory cannot fail");
    for tick in ticks {
        writer.write_record(row(tick).iter().map(|v| v.to_string())).expect("writing to memory cannot fail");
    }
    writer.into_inner().expect("writing to memory cannot fail")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_has_every_joint_column_once() {
        let header = header();
        assert_eq!(header.len(), 4 + 11 * 5 + 1);
        assert_eq!(header[4], "alpha_suggested_deg_1");
        assert_eq!(header[header.len() - 2], "load_right_5");
        let mut sorted = header.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), header.len());
    }
}
