//! What the body did in a sweep's kept trajectories (trial 0 of each configuration): the
//! share of the commanded amplitude it held, how fast its head went along its path against
//! how fast it got anywhere, the G it ran and how hard it pressed posts. The reproduction's
//! report uses it to name mechanisms with measured numbers.

use std::path::Path;

use aquamilr_control::JOINT_COUNT;
use aquamilr_sweep::Plan;
use aquamilr_sweep::calibration::ShapeStats;

use crate::CsvTable;
use crate::error::IoError;
use crate::sweep_files::trajectory_path;

/// Trial 0 of one configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyRow {
    /// Configuration index.
    pub configuration: usize,
    /// Its gait frequency, Hz.
    pub omega_hz: f64,
    /// rms(alpha) / rms(alpha_suggested) over joints and ticks.
    pub amplitude_ratio: f64,
    /// Start-to-end distance of the head over the duration, m/s.
    pub displacement_speed_m_s: f64,
    /// The head's path length over the duration, m/s.
    pub head_path_speed_m_s: f64,
    /// Mean G over joints and ticks.
    pub mean_g: f64,
    /// Mean of the summed post contact force, N.
    pub mean_contact_force_n: f64,
}

/// The joint angles and G of a trajectory table (the simulator's `trajectory.csv` or the
/// robot's; empty cells, an angle the robot could not infer, are left out).
pub fn table_shape(table: &CsvTable) -> Result<ShapeStats, IoError> {
    let columns = |name: &str| -> Result<Vec<usize>, IoError> {
        (1..=JOINT_COUNT).map(|j| table.column(&format!("{name}_{j}"))).collect()
    };
    let (alpha, suggested, g) = (columns("alpha_deg")?, columns("alpha_suggested_deg")?, columns("g")?);
    let mut shape = ShapeStats::default();
    for row in 0..table.len() {
        let values = |cols: &[usize]| cols.iter().map(|&c| table.number(row, c)).collect::<Vec<f64>>();
        shape.add(&values(&alpha), &values(&suggested), &values(&g));
    }
    Ok(shape)
}

/// The body rows of every configuration of `plan` whose trajectory `dir` keeps, in order.
pub fn body_rows(dir: &Path, plan: &Plan) -> Result<Vec<BodyRow>, IoError> {
    let mut rows = Vec::new();
    for configuration in &plan.configurations {
        let path = trajectory_path(dir, configuration.index);
        if !path.is_file() {
            continue;
        }
        let table = CsvTable::read(&path)?;
        let (t, x, y, force) = (
            table.column("t_s")?,
            table.column("head_x_m")?,
            table.column("head_y_m")?,
            table.column("contact_force_n")?,
        );
        let shape = table_shape(&table)?;
        let (mut path_m, mut force_sum) = (0.0, 0.0);
        for row in 0..table.len() {
            force_sum += table.number(row, force);
            if row > 0 {
                path_m += (table.number(row, x) - table.number(row - 1, x))
                    .hypot(table.number(row, y) - table.number(row - 1, y));
            }
        }
        let last = table.len().saturating_sub(1);
        let duration_s = table.number(last, t) - table.number(0, t);
        let displacement_m =
            (table.number(last, x) - table.number(0, x)).hypot(table.number(last, y) - table.number(0, y));
        rows.push(BodyRow {
            configuration: configuration.index,
            omega_hz: configuration.scenario.gait.temporal_freq_hz,
            amplitude_ratio: shape.amplitude_ratio(),
            displacement_speed_m_s: displacement_m / duration_s,
            head_path_speed_m_s: path_m / duration_s,
            mean_g: shape.mean_g(),
            mean_contact_force_n: force_sum / table.len() as f64,
        });
    }
    Ok(rows)
}
