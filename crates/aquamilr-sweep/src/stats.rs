//! Statistics of trial outcomes: the Wilson score interval of a success rate, Kaplan-Meier
//! survival against distance with Greenwood's band, the exact McNemar test of paired outcomes,
//! and the moments of a sample.

/// z of a two-sided 95 % normal interval.
pub const Z_95: f64 = 1.959_963_984_540_054;

/// The Wilson score interval `(low, high)` of `successes` out of `n` at normal quantile `z`.
pub fn wilson_interval(successes: usize, n: usize, z: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (k, n) = (successes as f64, n as f64);
    let p = k / n;
    let z2 = z * z;
    let denominator = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denominator;
    let half = z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / denominator;
    // At k = 0 or k = n one bound is exactly 0 or 1; say so rather than round to 1 - 1e-16.
    let low = if successes == 0 { 0.0 } else { (centre - half).max(0.0) };
    let high = if successes as f64 == n { 1.0 } else { (centre + half).min(1.0) };
    (low, high)
}

/// One observation for survival analysis: how far it went and whether it ended by an event
/// (a jam or a motor failure) or was censored (it traversed or timed out: still "alive").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observation {
    /// Distance travelled, m.
    pub distance_m: f64,
    /// An event (true) or censored (false).
    pub event: bool,
}

/// One step of a Kaplan-Meier curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurvivalPoint {
    /// Distance, m.
    pub distance_m: f64,
    /// Observations still at risk just before this distance.
    pub at_risk: usize,
    /// Events at this distance.
    pub events: usize,
    /// Censored observations at this distance.
    pub censored: usize,
    /// Survival just after this distance.
    pub survival: f64,
    /// Greenwood 95 % band, low.
    pub low: f64,
    /// Greenwood 95 % band, high.
    pub high: f64,
}

/// The Kaplan-Meier estimate of survival against distance: `S(d) = prod (1 - d_i / n_i)` over
/// event distances up to d, with Greenwood's variance `S^2 sum d_i / (n_i (n_i - d_i))` for a
/// 95 % band `S +- 1.96 sd` clipped to [0, 1]. Ties: events are counted before censorings at
/// the same distance. The first point is distance 0 with survival 1.
pub fn kaplan_meier(observations: &[Observation]) -> Vec<SurvivalPoint> {
    let mut sorted = observations.to_vec();
    sorted.sort_by(|a, b| a.distance_m.total_cmp(&b.distance_m));
    let mut at_risk = sorted.len();
    let mut points = vec![SurvivalPoint {
        distance_m: 0.0,
        at_risk,
        events: 0,
        censored: 0,
        survival: 1.0,
        low: 1.0,
        high: 1.0,
    }];
    let (mut survival, mut greenwood) = (1.0f64, 0.0f64);
    let mut i = 0;
    while i < sorted.len() {
        let distance = sorted[i].distance_m;
        let mut j = i;
        while j < sorted.len() && sorted[j].distance_m == distance {
            j += 1;
        }
        let events = sorted[i..j].iter().filter(|o| o.event).count();
        let censored = j - i - events;
        if events > 0 {
            survival *= 1.0 - events as f64 / at_risk as f64;
            if at_risk > events {
                greenwood += events as f64 / (at_risk as f64 * (at_risk - events) as f64);
            }
        }
        let sd = survival * greenwood.sqrt();
        points.push(SurvivalPoint {
            distance_m: distance,
            at_risk,
            events,
            censored,
            survival,
            low: (survival - Z_95 * sd).max(0.0),
            high: (survival + Z_95 * sd).min(1.0),
        });
        at_risk -= j - i;
        i = j;
    }
    points
}

/// Mean and sample standard deviation (n - 1; 0 for fewer than two values).
pub fn mean_sd(values: &[f64]) -> (f64, f64) {
    if values.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    if values.len() < 2 {
        return (mean, 0.0);
    }
    let variance = values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0);
    (mean, variance.sqrt())
}

/// The median (mean of the two middle values for an even count).
pub fn median(values: &[f64]) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let middle = sorted.len() / 2;
    if sorted.len() % 2 == 0 { (sorted[middle - 1] + sorted[middle]) / 2.0 } else { sorted[middle] }
}

/// The exact McNemar test, two-sided: the p-value that paired trials (the same seed under two
/// settings) changed one way in `b` pairs and the other way in `c` by chance alone, each
/// discordant pair as likely either way (a binomial of `b + c` at 1/2). Pairs that end the same
/// way at both settings carry no information and are not counted.
pub fn mcnemar_exact(b: usize, c: usize) -> f64 {
    let n = b + c;
    if n == 0 {
        return 1.0;
    }
    // C(n, i) / 2^n summed for i <= min(b, c), in logarithms so that large n does not overflow.
    let mut log_term = -(n as f64) * std::f64::consts::LN_2;
    let mut tail = 0.0;
    for i in 0..=b.min(c) {
        tail += log_term.exp();
        log_term += ((n - i) as f64).ln() - ((i + 1) as f64).ln();
    }
    (2.0 * tail).min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mcnemar_exact_is_the_binomial_tail() {
        // 5 discordant pairs, all one way: 2 / 2^5.
        assert!((mcnemar_exact(5, 0) - 2.0 / 32.0).abs() < 1e-15);
        assert_eq!(mcnemar_exact(0, 5), mcnemar_exact(5, 0));
        // 1 against 9: 2 (1 + 10) / 1024.
        assert!((mcnemar_exact(1, 9) - 22.0 / 1024.0).abs() < 1e-15);
        // As many each way, or none: no evidence at all.
        assert_eq!(mcnemar_exact(4, 4), 1.0);
        assert_eq!(mcnemar_exact(0, 0), 1.0);
        // Large counts stay finite: 600 against 400 is far beyond chance.
        let p = mcnemar_exact(600, 400);
        assert!(p > 0.0 && p < 1e-9, "{p}");
    }

    #[test]
    fn wilson_matches_hand_computed_values() {
        // 7 of 10 at z = 1.96: centre (0.7 + 0.19208) / 1.38416 = 0.644486; half =
        // 1.96 sqrt(0.021 + 0.009604) / 1.38416 = 0.247718 -> (0.396768, 0.892204).
        let (low, high) = wilson_interval(7, 10, 1.96);
        assert!((low - 0.396_768).abs() < 1e-5 && (high - 0.892_204).abs() < 1e-5, "({low}, {high})");
        // 0 of 30: (0, z^2 / (n + z^2)) = (0, 3.8416 / 33.8416 = 0.113518).
        let (low, high) = wilson_interval(0, 30, 1.96);
        assert_eq!(low, 0.0);
        assert!((high - 0.113_518).abs() < 1e-5);
        // 30 of 30 mirrors it.
        let (low, high) = wilson_interval(30, 30, 1.96);
        assert!((low - (1.0 - 0.113_518)).abs() < 1e-5 && high == 1.0);
    }

    #[test]
    fn kaplan_meier_with_censoring_matches_a_hand_computed_example() {
        // Distances (event *): 1*, 2, 3*, 3*, 4, 5*.
        // d=1: n=6, 1 event -> S = 5/6 = 0.833333; G = 1/(6*5) = 0.033333.
        // d=2: censored, n=5 -> S unchanged.
        // d=3: n=4, 2 events -> S = 5/6 * 2/4 = 0.416667; G += 2/(4*2) = 0.25 -> 0.283333.
        // d=4: censored, n=2.
        // d=5: n=1, 1 event -> S = 0; Greenwood term undefined (n = d): not added.
        let o = |d: f64, e: bool| Observation { distance_m: d, event: e };
        let points = kaplan_meier(&[
            o(3.0, true),
            o(1.0, true),
            o(5.0, true),
            o(2.0, false),
            o(4.0, false),
            o(3.0, true),
        ]);
        let survival: Vec<f64> = points.iter().map(|p| p.survival).collect();
        let expected = [1.0, 5.0 / 6.0, 5.0 / 6.0, 5.0 / 12.0, 5.0 / 12.0, 0.0];
        for (s, e) in survival.iter().zip(expected) {
            assert!((s - e).abs() < 1e-12, "{survival:?}");
        }
        assert_eq!(points.iter().map(|p| p.at_risk).collect::<Vec<_>>(), [6, 6, 5, 4, 2, 1]);
        assert_eq!(points[3].events, 2);
        assert_eq!(points[2].censored, 1);
        // Band at d = 3: sd = S sqrt(G) = 0.416667 * sqrt(0.283333) = 0.221786, so
        // 0.416667 -+ 1.96 sd = (-0.018032 -> clipped to 0, 0.851366).
        assert_eq!(points[3].low, 0.0);
        assert!((points[3].high - 0.851_366).abs() < 1e-5, "{}", points[3].high);
        // At d = 1: sd = 5/6 sqrt(1/30) = 0.152145 -> (0.535133, 1 clipped).
        assert!((points[1].low - 0.535_133).abs() < 1e-5 && points[1].high == 1.0, "{:?}", points[1]);
    }

    #[test]
    fn all_censored_survival_stays_at_one() {
        let points = kaplan_meier(&[
            Observation { distance_m: 1.2, event: false },
            Observation { distance_m: 0.4, event: false },
        ]);
        assert!(points.iter().all(|p| p.survival == 1.0 && p.low == 1.0));
    }

    #[test]
    fn moments_and_median() {
        let (mean, sd) = mean_sd(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(mean, 2.5);
        assert!((sd - (5.0f64 / 3.0).sqrt()).abs() < 1e-12);
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
        assert_eq!(mean_sd(&[2.0]), (2.0, 0.0));
    }
}
