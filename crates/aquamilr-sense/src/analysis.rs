//! The trials of each group pooled into one map and scored, with 95 % intervals from a
//! bootstrap over trials: trials drawn with replacement (a fixed seed), the pooled statistics
//! recomputed, the 2.5 and 97.5 percentiles kept. Resampling whole trials keeps the ticks of one
//! trial together, which are far from independent.

use std::collections::{BTreeMap, BTreeSet};

use aquamilr_control::JOINT_COUNT;
use aquamilr_sim::Outcome;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::roc::{Confusion, ScoreCounts, spearman};
use crate::trial_stats::{Level, Scene, TrialStats};

/// What the map is made and scored with.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SenseOptions {
    /// r: a post counts as at a joint when its surface is within r of the joint's point, m.
    pub radius_m: f64,
    /// Side of the map's cells, m.
    pub cell_m: f64,
    /// A cell's post density counts the posts whose centre lies within this distance of the
    /// cell's centre, m (a disc larger than a cell, so that a lattice's density is not read as
    /// the 0, 1 or 2 posts a cell happens to hold).
    pub density_radius_m: f64,
    /// Cells where joints spent fewer joint-ticks (all trials of the group) are left out of the
    /// cell scores and greyed on the figure.
    pub min_joint_ticks: u64,
    /// Bootstrap replicates.
    pub replicates: usize,
    /// The bootstrap's seed.
    pub seed: u64,
}

impl Default for SenseOptions {
    fn default() -> Self {
        Self {
            radius_m: 0.04,
            cell_m: 0.25,
            density_radius_m: 0.3,
            min_joint_ticks: 20,
            replicates: 2000,
            seed: 21,
        }
    }
}

/// A statistic and its 95 % bootstrap interval over trials (NaN bounds with one trial).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Estimate {
    /// On all the group's trials.
    pub value: f64,
    /// 2.5th percentile of the replicates.
    pub low: f64,
    /// 97.5th percentile of the replicates.
    pub high: f64,
}

/// Scores of one joint, or of all joints together.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct JointScores {
    /// ROC AUC of G above its base against "a post within r".
    pub auc: Estimate,
    /// Of the joint-ticks with G raised, the share with a post within r.
    pub precision: Estimate,
    /// Of the joint-ticks with a post within r, the share with G raised.
    pub recall: Estimate,
    /// Share of joint-ticks with G raised.
    pub raised_fraction: f64,
    /// Share of joint-ticks with a post within r.
    pub prevalence: f64,
    /// ROC AUC of G above its base against "the body presses a post" (anywhere along it, as
    /// the simulator's contact force says): whether G tells contact at all, wherever it is.
    pub contact_auc: Estimate,
    /// Share of ticks with the body pressing a post.
    pub contact_prevalence: f64,
}

/// One cell of a group's map, pooled over its trials.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Cell {
    /// Column and row.
    pub position: (usize, usize),
    /// Centre, m.
    pub centre_m: [f64; 2],
    /// Posts whose centre lies in the cell.
    pub posts: u64,
    /// Posts per m^2 within `density_radius_m` of the centre.
    pub post_density_per_m2: f64,
    /// Whether the cell's centre lies in the lattice's region (only those are scored: the
    /// margin around it is open water, which would make any map look right).
    pub inside_region: bool,
    /// Joint-ticks spent in the cell.
    pub joint_ticks: u64,
    /// Joint-ticks with G raised, per joint.
    pub raised: [u64; JOINT_COUNT],
}

impl Cell {
    /// Raised joint-ticks over joint-ticks: the raised-G density (NaN if never visited).
    pub fn raised_fraction(&self) -> f64 {
        let raised: u64 = self.raised.iter().sum();
        if self.joint_ticks == 0 { f64::NAN } else { raised as f64 / self.joint_ticks as f64 }
    }
}

/// The swimming of a group's trials (those whose end is known).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Swimming {
    /// Trials with a known end.
    pub trials: usize,
    /// Of them, traversed.
    pub traversed: usize,
    /// Wilson 95 % interval of the traversal rate.
    pub traversal_low: f64,
    /// Upper bound.
    pub traversal_high: f64,
    /// Mean of the trials' mean speeds, m/s.
    pub mean_speed_m_s: f64,
    /// Their standard deviation, m/s.
    pub speed_sd_m_s: f64,
}

/// Raised-G density in the denser and the sparser cells.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DenseSparse {
    /// The post density parting dense from sparse cells: midway between the least and the most
    /// dense scored cell, per m^2 (for a lattice of two densities, the two halves, however
    /// often the robot visited each).
    pub split_per_m2: f64,
    /// Scored cells denser than the split.
    pub dense_cells: usize,
    /// Scored cells at or below it.
    pub sparse_cells: usize,
    /// Raised joint-ticks over joint-ticks in the dense cells.
    pub dense: Estimate,
    /// The same in the sparse cells.
    pub sparse: Estimate,
    /// dense - sparse.
    pub difference: Estimate,
}

/// One group, pooled and scored.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GroupAnalysis {
    /// Position among the groups (sorted by label).
    pub index: usize,
    /// Its name.
    pub label: String,
    /// Trials pooled.
    pub trials: usize,
    /// Control ticks pooled.
    pub ticks: u64,
    /// Joint-ticks off the map's grid.
    pub off_grid: u64,
    /// The tank.
    #[serde(skip)]
    pub scene: Scene,
    /// Every cell of the grid.
    pub cells: Vec<Cell>,
    /// The swimming, when the trials' ends are known.
    pub swimming: Option<Swimming>,
    /// The scores, when the posts are the truth.
    pub scores: Option<Scores>,
}

/// A group's scores against its posts.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Scores {
    /// All joints pooled.
    pub all: JointScores,
    /// Joints 1..=5.
    pub joints: [JointScores; JOINT_COUNT],
    /// Spearman correlation over the scored cells of raised-G density against post density.
    pub spearman: Estimate,
    /// Cells scored: in the lattice's region, with at least `min_joint_ticks`.
    pub scored_cells: usize,
    /// Dense against sparse cells.
    pub dense_sparse: DenseSparse,
}

/// Everything `sense` found.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Analysis {
    /// What it was made with.
    pub options: SenseOptions,
    /// The groups, sorted by label.
    pub groups: Vec<GroupAnalysis>,
}

/// Pools `trials` into their groups (trials sharing a group key) and scores each.
pub fn analyse(trials: Vec<TrialStats>, options: &SenseOptions) -> Analysis {
    let mut by_key: BTreeMap<String, Vec<TrialStats>> = BTreeMap::new();
    for trial in trials {
        by_key.entry(trial.group_key.clone()).or_default().push(trial);
    }
    let mut groups: Vec<Vec<TrialStats>> = by_key.into_values().collect();
    for group in &mut groups {
        group.sort_by(|a, b| a.label.cmp(&b.label));
    }
    groups.sort_by(|a, b| (&a[0].group_label, &a[0].label).cmp(&(&b[0].group_label, &b[0].label)));
    let groups =
        groups.iter().enumerate().map(|(index, trials)| analyse_group(index, trials, options)).collect();
    Analysis { options: options.clone(), groups }
}

/// Per-trial sufficient statistics on the group's G levels.
struct Pooled {
    counts: [ScoreCounts; JOINT_COUNT],
    contact: [ScoreCounts; JOINT_COUNT],
    confusion: [Confusion; JOINT_COUNT],
    cell_joint_ticks: Vec<u64>,
    cell_raised: Vec<u64>,
}

impl Pooled {
    fn empty(levels: usize, cells: usize) -> Self {
        Self {
            counts: std::array::from_fn(|_| ScoreCounts::new(levels)),
            contact: std::array::from_fn(|_| ScoreCounts::new(levels)),
            confusion: Default::default(),
            cell_joint_ticks: vec![0; cells],
            cell_raised: vec![0; cells],
        }
    }

    fn of(trial: &TrialStats, level_index: &BTreeMap<Level, usize>) -> Self {
        let mut pooled = Self::empty(level_index.len(), trial.cell_joint_ticks.len());
        for j in 0..JOINT_COUNT {
            for (level, (positives, negatives)) in &trial.levels[j] {
                let k = level_index[level];
                pooled.counts[j].positives[k] += positives;
                pooled.counts[j].negatives[k] += negatives;
            }
            for (level, (positives, negatives)) in &trial.contact_levels[j] {
                let k = level_index[level];
                pooled.contact[j].positives[k] += positives;
                pooled.contact[j].negatives[k] += negatives;
            }
        }
        pooled.confusion = trial.confusion;
        pooled.cell_joint_ticks.clone_from(&trial.cell_joint_ticks);
        pooled.cell_raised = trial.cell_raised.iter().map(|r| r.iter().sum()).collect();
        pooled
    }

    /// The counts of all joints together.
    fn all_joints(&self) -> (ScoreCounts, Confusion, ScoreCounts) {
        let (mut counts, mut confusion, mut contact) =
            (self.counts[0].clone(), self.confusion[0], self.contact[0].clone());
        for j in 1..JOINT_COUNT {
            counts.merge(&self.counts[j]);
            confusion.merge(&self.confusion[j]);
            contact.merge(&self.contact[j]);
        }
        (counts, confusion, contact)
    }

    fn merge(&mut self, other: &Pooled) {
        for j in 0..JOINT_COUNT {
            self.counts[j].merge(&other.counts[j]);
            self.contact[j].merge(&other.contact[j]);
            self.confusion[j].merge(&other.confusion[j]);
        }
        for (a, b) in self.cell_joint_ticks.iter_mut().zip(&other.cell_joint_ticks) {
            *a += b;
        }
        for (a, b) in self.cell_raised.iter_mut().zip(&other.cell_raised) {
            *a += b;
        }
    }
}

/// Statistics per joint and for all joints pooled: AUC, precision, recall, contact AUC.
const PER_JOINT: usize = 4;

/// The statistics bootstrapped, in a fixed order: per joint, then all joints pooled
/// ([`PER_JOINT`] each: AUC, precision, recall, contact AUC), then Spearman, dense, sparse,
/// dense - sparse.
fn statistics(pooled: &Pooled, scored: &[usize], density: &[f64], dense: &[bool]) -> Vec<f64> {
    let mut out = Vec::with_capacity(PER_JOINT * (JOINT_COUNT + 1) + 4);
    let (all_counts, all_confusion, all_contact) = pooled.all_joints();
    for j in 0..JOINT_COUNT {
        out.extend([
            pooled.counts[j].auc(),
            pooled.confusion[j].precision(),
            pooled.confusion[j].recall(),
            pooled.contact[j].auc(),
        ]);
    }
    out.extend([all_counts.auc(), all_confusion.precision(), all_confusion.recall(), all_contact.auc()]);
    let visited: Vec<usize> = scored.iter().copied().filter(|&c| pooled.cell_joint_ticks[c] > 0).collect();
    let x: Vec<f64> = visited.iter().map(|&c| density[c]).collect();
    let y: Vec<f64> =
        visited.iter().map(|&c| pooled.cell_raised[c] as f64 / pooled.cell_joint_ticks[c] as f64).collect();
    out.push(spearman(&x, &y));
    let share = |want_dense: bool| {
        let (mut raised, mut ticks) = (0u64, 0u64);
        for (&c, &is_dense) in scored.iter().zip(dense) {
            if is_dense == want_dense {
                raised += pooled.cell_raised[c];
                ticks += pooled.cell_joint_ticks[c];
            }
        }
        if ticks == 0 { f64::NAN } else { raised as f64 / ticks as f64 }
    };
    let (d, s) = (share(true), share(false));
    out.extend([d, s, d - s]);
    out
}

fn percentile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let position = q * (sorted.len() - 1) as f64;
    let (below, above) = (position.floor() as usize, position.ceil() as usize);
    sorted[below] + (sorted[above] - sorted[below]) * (position - below as f64)
}

fn analyse_group(index: usize, trials: &[TrialStats], options: &SenseOptions) -> GroupAnalysis {
    let scene = trials[0].scene.clone();
    let grid = &scene.grid;
    let levels: BTreeSet<Level> =
        trials.iter().flat_map(|t| t.levels.iter().flat_map(|l| l.keys().copied())).collect();
    let level_index: BTreeMap<Level, usize> = levels.iter().enumerate().map(|(k, &l)| (l, k)).collect();
    let per_trial: Vec<Pooled> = trials.iter().map(|t| Pooled::of(t, &level_index)).collect();
    let mut pooled = Pooled::empty(level_index.len(), grid.len());
    for trial in &per_trial {
        pooled.merge(trial);
    }

    let posts = scene.posts_per_cell();
    let density = scene.post_density_per_m2(options.density_radius_m);
    let mut cells: Vec<Cell> = (0..grid.len())
        .map(|c| {
            let corner = grid.corner_m(c);
            Cell {
                position: grid.position(c),
                centre_m: [corner[0] + grid.cell_m / 2.0, corner[1] + grid.cell_m / 2.0],
                posts: posts[c],
                post_density_per_m2: density[c],
                inside_region: {
                    let centre = [corner[0] + grid.cell_m / 2.0, corner[1] + grid.cell_m / 2.0];
                    (0.0..=scene.region_m[0]).contains(&centre[0])
                        && (0.0..=scene.region_m[1]).contains(&centre[1])
                },
                joint_ticks: 0,
                raised: [0; JOINT_COUNT],
            }
        })
        .collect();
    for trial in trials {
        for (cell, (ticks, raised)) in
            cells.iter_mut().zip(trial.cell_joint_ticks.iter().zip(&trial.cell_raised))
        {
            cell.joint_ticks += ticks;
            for j in 0..JOINT_COUNT {
                cell.raised[j] += raised[j];
            }
        }
    }

    let scores = scene.posts_are_truth.then(|| {
        let scored: Vec<usize> = (0..grid.len())
            .filter(|&c| cells[c].inside_region && cells[c].joint_ticks >= options.min_joint_ticks)
            .collect();
        let least = scored.iter().map(|&c| density[c]).fold(f64::INFINITY, f64::min);
        let most = scored.iter().map(|&c| density[c]).fold(f64::NEG_INFINITY, f64::max);
        let split_per_m2 = (least + most) / 2.0;
        let dense: Vec<bool> = scored.iter().map(|&c| density[c] > split_per_m2).collect();
        let value = statistics(&pooled, &scored, &density, &dense);
        let mut replicates: Vec<Vec<f64>> = vec![Vec::with_capacity(options.replicates); value.len()];
        if trials.len() > 1 {
            let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
            for _ in 0..options.replicates {
                let mut sample = Pooled::empty(level_index.len(), grid.len());
                for _ in 0..trials.len() {
                    let k = (rng.next_u64() % trials.len() as u64) as usize;
                    sample.merge(&per_trial[k]);
                }
                for (series, x) in replicates.iter_mut().zip(statistics(&sample, &scored, &density, &dense)) {
                    if x.is_finite() {
                        series.push(x);
                    }
                }
            }
        }
        let estimates: Vec<Estimate> = value
            .iter()
            .zip(&mut replicates)
            .map(|(&value, series)| {
                series.sort_by(f64::total_cmp);
                let enough = series.len() * 10 >= options.replicates * 9 && trials.len() > 1;
                let (low, high) = if enough {
                    (percentile(series, 0.025), percentile(series, 0.975))
                } else {
                    (f64::NAN, f64::NAN)
                };
                Estimate { value, low, high }
            })
            .collect();
        let joint = |j: usize, confusion: &Confusion, contact: &ScoreCounts| {
            let total = (confusion.true_positives
                + confusion.false_positives
                + confusion.false_negatives
                + confusion.true_negatives) as f64;
            let contacts: u64 = contact.positives.iter().sum();
            let ticks: u64 = contacts + contact.negatives.iter().sum::<u64>();
            JointScores {
                auc: estimates[PER_JOINT * j],
                precision: estimates[PER_JOINT * j + 1],
                recall: estimates[PER_JOINT * j + 2],
                contact_auc: estimates[PER_JOINT * j + 3],
                raised_fraction: (confusion.true_positives + confusion.false_positives) as f64 / total,
                prevalence: confusion.prevalence(),
                contact_prevalence: if ticks == 0 { f64::NAN } else { contacts as f64 / ticks as f64 },
            }
        };
        let joints: [JointScores; JOINT_COUNT] =
            std::array::from_fn(|j| joint(j, &pooled.confusion[j], &pooled.contact[j]));
        let (_, all_confusion, all_contact) = pooled.all_joints();
        let n = PER_JOINT * (JOINT_COUNT + 1);
        Scores {
            all: joint(JOINT_COUNT, &all_confusion, &all_contact),
            joints,
            spearman: estimates[n],
            scored_cells: scored.len(),
            dense_sparse: DenseSparse {
                split_per_m2,
                dense_cells: dense.iter().filter(|&&d| d).count(),
                sparse_cells: dense.iter().filter(|&&d| !d).count(),
                dense: estimates[n + 1],
                sparse: estimates[n + 2],
                difference: estimates[n + 3],
            },
        }
    });

    GroupAnalysis {
        index,
        label: trials[0].group_label.clone(),
        trials: trials.len(),
        ticks: trials.iter().map(|t| t.ticks).sum(),
        off_grid: trials.iter().map(|t| t.off_grid).sum(),
        swimming: swimming(trials),
        scene,
        cells,
        scores,
    }
}

fn swimming(trials: &[TrialStats]) -> Option<Swimming> {
    let ends: Vec<_> = trials.iter().filter_map(|t| t.end).collect();
    if ends.is_empty() {
        return None;
    }
    let n = ends.len();
    let traversed = ends.iter().filter(|e| e.outcome == Outcome::Traversed).count();
    let (low, high) = aquamilr_sweep::stats::wilson_interval(traversed, n, 1.96);
    let mean = ends.iter().map(|e| e.mean_speed_m_s).sum::<f64>() / n as f64;
    let sd = if n > 1 {
        (ends.iter().map(|e| (e.mean_speed_m_s - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
    } else {
        f64::NAN
    };
    Some(Swimming {
        trials: n,
        traversed,
        traversal_low: low,
        traversal_high: high,
        mean_speed_m_s: mean,
        speed_sd_m_s: sd,
    })
}
