//! Scores of a binary truth against a score: ROC AUC from counts per distinct score, precision
//! and recall of a decision, and Spearman's rank correlation.

/// Positives and negatives at each distinct score, scores ascending (the index is the rank of
/// the score among the distinct scores).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ScoreCounts {
    /// Positives (truth true) at each distinct score.
    pub positives: Vec<u64>,
    /// Negatives at each distinct score.
    pub negatives: Vec<u64>,
}

impl ScoreCounts {
    /// Empty counts over `levels` distinct scores.
    pub fn new(levels: usize) -> Self {
        Self { positives: vec![0; levels], negatives: vec![0; levels] }
    }

    /// Adds one sample at score level `level`.
    pub fn add(&mut self, level: usize, positive: bool) {
        if positive {
            self.positives[level] += 1;
        } else {
            self.negatives[level] += 1;
        }
    }

    /// Adds `other`'s counts (same levels).
    pub fn merge(&mut self, other: &ScoreCounts) {
        for (a, b) in self.positives.iter_mut().zip(&other.positives) {
            *a += b;
        }
        for (a, b) in self.negatives.iter_mut().zip(&other.negatives) {
            *a += b;
        }
    }

    /// ROC AUC: the probability that a random positive scores above a random negative, ties
    /// counting one half (the Mann-Whitney U over P N). NaN without a positive or a negative.
    pub fn auc(&self) -> f64 {
        let positives: u64 = self.positives.iter().sum();
        let negatives: u64 = self.negatives.iter().sum();
        if positives == 0 || negatives == 0 {
            return f64::NAN;
        }
        let mut below = 0u64;
        let mut wins = 0.0;
        for (p, n) in self.positives.iter().zip(&self.negatives) {
            wins += *p as f64 * (below as f64 + 0.5 * *n as f64);
            below += n;
        }
        wins / (positives as f64 * negatives as f64)
    }
}

/// A decision against the truth: true and false positives, false negatives.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Confusion {
    /// Decided true, truly true.
    pub true_positives: u64,
    /// Decided true, truly false.
    pub false_positives: u64,
    /// Decided false, truly true.
    pub false_negatives: u64,
    /// Decided false, truly false.
    pub true_negatives: u64,
}

impl Confusion {
    /// Counts one sample.
    pub fn add(&mut self, decided: bool, truth: bool) {
        match (decided, truth) {
            (true, true) => self.true_positives += 1,
            (true, false) => self.false_positives += 1,
            (false, true) => self.false_negatives += 1,
            (false, false) => self.true_negatives += 1,
        }
    }

    /// Adds `other`'s counts.
    pub fn merge(&mut self, other: &Confusion) {
        self.true_positives += other.true_positives;
        self.false_positives += other.false_positives;
        self.false_negatives += other.false_negatives;
        self.true_negatives += other.true_negatives;
    }

    /// TP / (TP + FP); NaN when nothing was decided true.
    pub fn precision(&self) -> f64 {
        ratio(self.true_positives, self.true_positives + self.false_positives)
    }

    /// TP / (TP + FN); NaN when nothing is truly true.
    pub fn recall(&self) -> f64 {
        ratio(self.true_positives, self.true_positives + self.false_negatives)
    }

    /// (TP + FN) / all: how often the truth is true.
    pub fn prevalence(&self) -> f64 {
        let all = self.true_positives + self.false_positives + self.false_negatives + self.true_negatives;
        ratio(self.true_positives + self.false_negatives, all)
    }
}

fn ratio(a: u64, b: u64) -> f64 {
    if b == 0 { f64::NAN } else { a as f64 / b as f64 }
}

/// Ranks of `values`, 1-based, ties given their mean rank.
pub fn ranks(values: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
    let mut ranks = vec![0.0; values.len()];
    let mut start = 0;
    while start < order.len() {
        let mut end = start + 1;
        while end < order.len() && values[order[end]] == values[order[start]] {
            end += 1;
        }
        let mean_rank = (start + end + 1) as f64 / 2.0;
        for &k in &order[start..end] {
            ranks[k] = mean_rank;
        }
        start = end;
    }
    ranks
}

/// Spearman's rank correlation of `x` and `y` (the Pearson correlation of their mid-ranks);
/// NaN with fewer than 3 pairs or when either is constant.
pub fn spearman(x: &[f64], y: &[f64]) -> f64 {
    assert_eq!(x.len(), y.len(), "paired samples");
    if x.len() < 3 {
        return f64::NAN;
    }
    pearson(&ranks(x), &ranks(y))
}

fn pearson(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    if sxx == 0.0 || syy == 0.0 { f64::NAN } else { sxy / (sxx * syy).sqrt() }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn counts(samples: &[(usize, bool)], levels: usize) -> ScoreCounts {
        let mut counts = ScoreCounts::new(levels);
        for &(level, positive) in samples {
            counts.add(level, positive);
        }
        counts
    }

    #[test]
    fn auc_of_a_perfect_an_inverted_and_a_tied_score() {
        assert_eq!(counts(&[(0, false), (0, false), (1, true)], 2).auc(), 1.0);
        assert_eq!(counts(&[(1, false), (0, true)], 2).auc(), 0.0);
        // Every sample at one score: every pair is a tie.
        assert_eq!(counts(&[(0, false), (0, true), (0, true)], 1).auc(), 0.5);
        assert!(counts(&[(0, true)], 1).auc().is_nan());
    }

    #[test]
    fn auc_by_hand() {
        // Positives at 1 and 2, negatives at 0 and 1: pairs (1,0) win, (1,1) tie, (2,0) and
        // (2,1) win: (3 + 0.5) / 4.
        assert_eq!(counts(&[(1, true), (2, true), (0, false), (1, false)], 3).auc(), 0.875);
    }

    #[test]
    fn precision_and_recall_by_hand() {
        let mut c = Confusion::default();
        for (decided, truth) in [(true, true), (true, false), (false, true), (false, true), (false, false)] {
            c.add(decided, truth);
        }
        assert_eq!(c.precision(), 0.5);
        assert_eq!(c.recall(), 1.0 / 3.0);
        assert_eq!(c.prevalence(), 3.0 / 5.0);
    }

    #[test]
    fn spearman_by_hand() {
        assert!((spearman(&[1.0, 2.0, 3.0, 4.0], &[10.0, 20.0, 25.0, 100.0]) - 1.0).abs() < 1e-12);
        assert!((spearman(&[1.0, 2.0, 3.0], &[3.0, 2.0, 1.0]) + 1.0).abs() < 1e-12);
        assert_eq!(ranks(&[5.0, 1.0, 5.0, 2.0]), vec![3.5, 1.0, 3.5, 2.0]);
        // d = (0, 0, 1, -1): 1 - 6 * 2 / (4 * 15) = 0.8.
        assert!((spearman(&[1.0, 2.0, 3.0, 4.0], &[1.0, 2.0, 4.0, 3.0]) - 0.8).abs() < 1e-12);
        assert!(spearman(&[1.0, 1.0, 1.0], &[1.0, 2.0, 3.0]).is_nan());
    }
}
