//! The map and its scores as CSV text and a short summary for people. Numbers are printed in
//! Rust's shortest round-trip form; a NaN (a statistic without data, an interval of one trial)
//! is an empty cell.

use aquamilr_control::JOINT_COUNT;

use crate::analysis::{Analysis, Estimate, GroupAnalysis};

fn number(value: f64) -> String {
    if value.is_finite() { format!("{value}") } else { String::new() }
}

fn estimate(e: &Estimate) -> [String; 3] {
    [number(e.value), number(e.low), number(e.high)]
}

fn quoted(text: &str) -> String {
    if text.contains([',', '"', '\n']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

fn lines(header: Vec<String>, rows: Vec<Vec<String>>) -> String {
    let mut out = header.join(",");
    out.push('\n');
    for row in rows {
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

/// `map.csv`: one row per cell of every group's grid, sorted by group, then row, then column.
pub fn map_csv(analysis: &Analysis) -> String {
    let mut header: Vec<String> = [
        "group",
        "column",
        "row",
        "x_m",
        "y_m",
        "posts",
        "post_density_per_m2",
        "inside_region",
        "joint_ticks",
        "raised_joint_ticks",
        "raised_fraction",
    ]
    .map(String::from)
    .to_vec();
    header.extend((1..=JOINT_COUNT).map(|j| format!("raised_{j}")));
    let mut rows = Vec::new();
    for group in &analysis.groups {
        for cell in &group.cells {
            let mut row = vec![
                group.index.to_string(),
                cell.position.0.to_string(),
                cell.position.1.to_string(),
                number(cell.centre_m[0]),
                number(cell.centre_m[1]),
                cell.posts.to_string(),
                number(cell.post_density_per_m2),
                cell.inside_region.to_string(),
                cell.joint_ticks.to_string(),
                cell.raised.iter().sum::<u64>().to_string(),
                number(cell.raised_fraction()),
            ];
            row.extend(cell.raised.iter().map(u64::to_string));
            rows.push(row);
        }
    }
    lines(header, rows)
}

/// `scores.csv`: one row per group: what it is, its swimming, its scores (value, low, high).
pub fn scores_csv(analysis: &Analysis) -> String {
    let mut header: Vec<String> = ["group", "label", "trials", "ticks", "scored"].map(String::from).to_vec();
    for name in ["traversal_rate", "mean_speed_m_s"] {
        header.extend([name.to_string(), format!("{name}_low"), format!("{name}_high")]);
    }
    header.extend(["raised_fraction", "prevalence", "contact_prevalence"].map(String::from));
    for name in [
        "auc",
        "precision",
        "recall",
        "contact_auc",
        "spearman",
        "dense_raised_fraction",
        "sparse_raised_fraction",
        "dense_minus_sparse",
    ] {
        header.extend([name.to_string(), format!("{name}_low"), format!("{name}_high")]);
    }
    header.extend(["scored_cells", "split_per_m2", "dense_cells", "sparse_cells"].map(String::from));
    let rows = analysis.groups.iter().map(score_row).collect();
    lines(header, rows)
}

fn score_row(group: &GroupAnalysis) -> Vec<String> {
    let mut row = vec![
        group.index.to_string(),
        quoted(&group.label),
        group.trials.to_string(),
        group.ticks.to_string(),
        group.scores.is_some().to_string(),
    ];
    match &group.swimming {
        Some(s) => {
            row.extend([
                number(s.traversed as f64 / s.trials as f64),
                number(s.traversal_low),
                number(s.traversal_high),
            ]);
            let sd = s.speed_sd_m_s;
            row.extend([
                number(s.mean_speed_m_s),
                number(s.mean_speed_m_s - sd),
                number(s.mean_speed_m_s + sd),
            ]);
        }
        None => row.extend(std::iter::repeat_n(String::new(), 6)),
    }
    match &group.scores {
        Some(scores) => {
            let all = &scores.all;
            row.extend([number(all.raised_fraction), number(all.prevalence), number(all.contact_prevalence)]);
            for e in [&all.auc, &all.precision, &all.recall, &all.contact_auc, &scores.spearman] {
                row.extend(estimate(e));
            }
            let ds = &scores.dense_sparse;
            for e in [&ds.dense, &ds.sparse, &ds.difference] {
                row.extend(estimate(e));
            }
            row.extend([
                scores.scored_cells.to_string(),
                number(ds.split_per_m2),
                ds.dense_cells.to_string(),
                ds.sparse_cells.to_string(),
            ]);
        }
        None => row.extend(std::iter::repeat_n(String::new(), 3 + 8 * 3 + 4)),
    }
    row
}

/// `joints.csv`: per group and joint (1 = next to the head), AUC, precision, recall and the AUC
/// against contact with their intervals, the share of ticks with G raised and with a post
/// within r.
pub fn joints_csv(analysis: &Analysis) -> String {
    let mut header: Vec<String> = ["group", "joint"].map(String::from).to_vec();
    for name in ["auc", "precision", "recall", "contact_auc"] {
        header.extend([name.to_string(), format!("{name}_low"), format!("{name}_high")]);
    }
    header.extend(["raised_fraction", "prevalence"].map(String::from));
    let mut rows = Vec::new();
    for group in &analysis.groups {
        let Some(scores) = &group.scores else { continue };
        for (j, joint) in scores.joints.iter().enumerate() {
            let mut row = vec![group.index.to_string(), (j + 1).to_string()];
            for e in [&joint.auc, &joint.precision, &joint.recall, &joint.contact_auc] {
                row.extend(estimate(e));
            }
            row.extend([number(joint.raised_fraction), number(joint.prevalence)]);
            rows.push(row);
        }
    }
    lines(header, rows)
}

/// `e` as `value [low, high]`, or why it has no value or no interval.
fn interval(e: &Estimate, digits: usize, trials: usize) -> String {
    if !e.value.is_finite() {
        "undefined (no joint-tick on one side of the truth, or none decided)".to_string()
    } else if e.low.is_finite() && e.high.is_finite() {
        format!("{:.digits$} [{:.digits$}, {:.digits$}]", e.value, e.low, e.high)
    } else if trials < 2 {
        format!("{:.digits$} [no interval: one trial]", e.value)
    } else {
        format!("{:.digits$} [no interval: undefined in over 10 % of the resamples]", e.value)
    }
}

/// Below this share of joint-ticks with G raised, the summary says the map has little to say.
pub const RARELY_RAISED: f64 = 0.01;

/// Whether the raised-G density is higher in the dense cells, and why it may not be.
fn verdict(raised_fraction: f64, difference: &Estimate) -> String {
    let answer = if !difference.value.is_finite() {
        "dense against sparse: undefined (no scored cell on one side)".to_string()
    } else if difference.low > 0.0 {
        "raised-G density is higher in the dense cells (the interval of the difference is above 0)"
            .to_string()
    } else if difference.value > 0.0 {
        "raised-G density is higher in the dense cells, but not beyond chance over these trials (the interval of the difference reaches 0)".to_string()
    } else {
        "raised-G density is not higher in the dense cells".to_string()
    };
    if raised_fraction < RARELY_RAISED {
        format!(
            "{answer}; G was raised on only {:.1} % of joint-ticks: the servos' load rarely reached the first threshold, so the map has little to say (lower compliance.thresholds raise G more often)",
            100.0 * raised_fraction
        )
    } else {
        answer
    }
}

/// The summary printed on stdout: per group, the AUC with its interval first.
pub fn summary(analysis: &Analysis) -> String {
    let options = &analysis.options;
    let mut out = format!(
        "sense: r = {} m, cells {} m, post density within {} m, 95 % intervals by bootstrap over trials ({} replicates, seed {})\n",
        options.radius_m, options.cell_m, options.density_radius_m, options.replicates, options.seed
    );
    for group in &analysis.groups {
        out.push_str(&format!(
            "[{}] {}: {} trials, {} ticks\n",
            group.index, group.label, group.trials, group.ticks
        ));
        if let Some(s) = &group.swimming {
            out.push_str(&format!(
                "  swimming: traversed {}/{} ({:.2} [{:.2}, {:.2}] Wilson), mean speed {:.4} m/s (sd {:.4})\n",
                s.traversed,
                s.trials,
                s.traversed as f64 / s.trials as f64,
                s.traversal_low,
                s.traversal_high,
                s.mean_speed_m_s,
                s.speed_sd_m_s
            ));
        }
        match &group.scores {
            Some(scores) => {
                let all = &scores.all;
                let n = group.trials;
                out.push_str(&format!("  AUC {}\n", interval(&all.auc, 3, n)));
                out.push_str(&format!(
                    "  precision {}, recall {} (G raised {:.3} of joint-ticks, a post within r {:.3})\n",
                    interval(&all.precision, 3, n),
                    interval(&all.recall, 3, n),
                    all.raised_fraction,
                    all.prevalence
                ));
                let per_joint: Vec<String> = scores
                    .joints
                    .iter()
                    .enumerate()
                    .map(|(j, s)| format!("{}: {:.3}", j + 1, s.auc.value))
                    .collect();
                out.push_str(&format!("  AUC per joint (1 = head end) {}\n", per_joint.join(", ")));
                out.push_str(&format!(
                    "  AUC against contact anywhere on the body {} (the body presses a post {:.3} of ticks)\n",
                    interval(&all.contact_auc, 3, n),
                    all.contact_prevalence
                ));
                let ds = &scores.dense_sparse;
                out.push_str(&format!(
                    "  cells in the lattice: Spearman {} over {} cells (raised-G density against post density)\n",
                    interval(&scores.spearman, 3, n),
                    scores.scored_cells,
                ));
                out.push_str(&format!(
                    "  raised-G density: dense cells {} ({} cells, over {:.1} posts/m^2), sparse {} ({} cells), dense - sparse {}\n",
                    interval(&ds.dense, 3, n),
                    ds.dense_cells,
                    ds.split_per_m2,
                    interval(&ds.sparse, 3, n),
                    ds.sparse_cells,
                    interval(&ds.difference, 3, n),
                ));
                out.push_str(&format!("  {}\n", verdict(all.raised_fraction, &ds.difference)));
            }
            None => {
                out.push_str("  not scored: the posts are the scenario's plan of the tank, not the truth\n")
            }
        }
    }
    out
}
