//! Capture time as survival data: the Kaplan-Meier estimate of "still free at t", its median with a confidence interval, the restricted mean and the log-rank test.
//!
//! A trial not captured by the time limit is right-censored: the target
//! was still free when the run ended. The conventions are lifelines'
//! (Davidson-Pilon, `KaplanMeierFitter`): censorings at an event time are
//! at risk at it; the pointwise 95% interval is Greenwood's variance on the
//! log(-log) scale; the median is the first time the estimate is at or
//! below one half, and its interval is where the interval's bands reach it.

use serde::{Deserialize, Serialize};

/// One trial as survival data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// When the target was captured, or when the trial stopped watching it, s.
    pub time_s: f64,
    /// True for a capture at `time_s`, false for a target still free then.
    pub captured: bool,
}

/// The estimate just after one distinct time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SurvivalStep {
    /// The time, s.
    pub time_s: f64,
    /// Trials still free just before it.
    pub at_risk: usize,
    /// Captures at it.
    pub captured: usize,
    /// Trials censored at it (still free when their run ended).
    pub censored: usize,
    /// Estimated fraction still free just after it.
    pub free: f64,
    /// Lower end of its pointwise 95% interval.
    pub ci95_low: f64,
    /// Upper end of that interval.
    pub ci95_high: f64,
}

/// The Kaplan-Meier estimate of the fraction of targets still free, by time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KaplanMeier {
    /// Trials in the estimate.
    pub trials: usize,
    /// One step per distinct time (capture or censoring), in time order.
    pub steps: Vec<SurvivalStep>,
}

/// The two-sided 95% normal quantile.
const Z_975: f64 = 1.959_963_984_540_054;

impl KaplanMeier {
    /// The estimate from `observations` (any order).
    pub fn fit(observations: &[Observation]) -> Self {
        let mut sorted = observations.to_vec();
        sorted.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
        let mut steps = Vec::new();
        let (mut free, mut greenwood) = (1.0_f64, 0.0_f64);
        let mut at_risk = sorted.len();
        let mut i = 0;
        while i < sorted.len() {
            let time_s = sorted[i].time_s;
            let same = sorted[i..]
                .iter()
                .take_while(|o| o.time_s == time_s)
                .count();
            let captured = sorted[i..i + same].iter().filter(|o| o.captured).count();
            if captured > 0 {
                free *= 1.0 - captured as f64 / at_risk as f64;
                greenwood += if captured < at_risk {
                    captured as f64 / (at_risk as f64 * (at_risk - captured) as f64)
                } else {
                    f64::INFINITY
                };
            }
            let (ci95_low, ci95_high) = log_log_interval(free, greenwood);
            steps.push(SurvivalStep {
                time_s,
                at_risk,
                captured,
                censored: same - captured,
                free,
                ci95_low,
                ci95_high,
            });
            at_risk -= same;
            i += same;
        }
        Self {
            trials: observations.len(),
            steps,
        }
    }

    /// The estimated fraction still free at `time_s` (steps are taken at
    /// their time: a capture at t counts at t).
    pub fn free_at(&self, time_s: f64) -> f64 {
        self.steps
            .iter()
            .take_while(|s| s.time_s <= time_s)
            .last()
            .map_or(1.0, |s| s.free)
    }

    /// The first time the curve `band` gives is at or below one half. The
    /// product of the steps' factors lands a rounding error off an exact
    /// half (200 captures of 400 give 0.5000000000000011), so "at" allows
    /// for that.
    fn first_half(&self, band: impl Fn(&SurvivalStep) -> f64) -> Option<f64> {
        const ROUNDING: f64 = 1e-12;
        self.steps
            .iter()
            .find(|s| band(s) <= 0.5 + ROUNDING)
            .map(|s| s.time_s)
    }

    /// The median time to capture: the first time at most half the
    /// targets are still free (`None` if more than half stay free).
    pub fn median_s(&self) -> Option<f64> {
        self.first_half(|s| s.free)
    }

    /// The median's 95% interval: from where the interval's lower band
    /// reaches one half to where its upper band does (`None` for an end
    /// the data do not reach).
    pub fn median_ci95_s(&self) -> (Option<f64>, Option<f64>) {
        (
            self.first_half(|s| s.ci95_low),
            self.first_half(|s| s.ci95_high),
        )
    }

    /// The restricted mean time to capture up to `limit_s`: the area under
    /// the curve from 0 to `limit_s`, s (a target free at the limit counts
    /// the whole limit).
    pub fn restricted_mean_s(&self, limit_s: f64) -> f64 {
        let (mut area, mut last_time, mut last_free) = (0.0, 0.0, 1.0);
        for step in self.steps.iter().take_while(|s| s.time_s <= limit_s) {
            area += last_free * (step.time_s - last_time);
            (last_time, last_free) = (step.time_s, step.free);
        }
        area + last_free * (limit_s - last_time).max(0.0)
    }
}

/// The pointwise 95% interval of `free` with Greenwood sum `greenwood`, on
/// the log(-log) scale (it stays within 0 and 1).
fn log_log_interval(free: f64, greenwood: f64) -> (f64, f64) {
    if free <= 0.0 || free >= 1.0 || !greenwood.is_finite() {
        return (free, free);
    }
    let log_free = free.ln();
    let spread = Z_975 * (greenwood / (log_free * log_free)).sqrt();
    (free.powf(spread.exp()), free.powf((-spread).exp()))
}

/// The log-rank test that two groups are captured at the same rate at
/// every time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LogRank {
    /// Captures in the first group.
    pub observed_first: usize,
    /// Captures the first group would have had at the pooled rate.
    pub expected_first: f64,
    /// The test statistic, chi-square with one degree of freedom.
    pub chi_square: f64,
    /// Its two-sided p-value.
    pub p: f64,
}

/// The log-rank test of `first` against `second` (`None` without a capture
/// or with no variance to test).
pub fn log_rank(first: &[Observation], second: &[Observation]) -> Option<LogRank> {
    use statrs::distribution::{ChiSquared, ContinuousCDF};
    let mut times: Vec<f64> = first
        .iter()
        .chain(second)
        .filter(|o| o.captured)
        .map(|o| o.time_s)
        .collect();
    times.sort_by(f64::total_cmp);
    times.dedup();
    let at = |group: &[Observation], t: f64| {
        let at_risk = group.iter().filter(|o| o.time_s >= t).count() as f64;
        let captured = group.iter().filter(|o| o.captured && o.time_s == t).count() as f64;
        (at_risk, captured)
    };
    let (mut observed, mut expected, mut variance) = (0.0, 0.0, 0.0);
    for t in times {
        let ((n1, d1), (n2, d2)) = (at(first, t), at(second, t));
        let (n, d) = (n1 + n2, d1 + d2);
        observed += d1;
        expected += d * n1 / n;
        if n > 1.0 {
            variance += d * (n1 / n) * (n2 / n) * (n - d) / (n - 1.0);
        }
    }
    if variance <= 0.0 {
        return None;
    }
    let chi_square = (observed - expected).powi(2) / variance;
    let p = ChiSquared::new(1.0)
        .expect("one degree of freedom")
        .sf(chi_square);
    Some(LogRank {
        observed_first: observed as usize,
        expected_first: expected,
        chi_square,
        p,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Freireich et al. (1963), as Gehan (1965) and Kleinbaum & Klein,
    /// *Survival Analysis* (3rd ed., ch. 2) give it: weeks in remission of
    /// 21 leukaemia patients on 6-MP (negative: censored) and 21 on placebo.
    fn six_mp() -> Vec<Observation> {
        [
            6, 6, 6, -6, 7, -9, 10, -10, -11, 13, 16, -17, -19, -20, 22, 23, -25, -32, -32, -34,
            -35,
        ]
        .iter()
        .map(|&w: &i32| Observation {
            time_s: f64::from(w.abs()),
            captured: w > 0,
        })
        .collect()
    }

    fn placebo() -> Vec<Observation> {
        [
            1, 1, 2, 2, 3, 4, 4, 5, 5, 8, 8, 8, 8, 11, 11, 12, 12, 15, 17, 22, 23,
        ]
        .iter()
        .map(|&w| Observation {
            time_s: f64::from(w),
            captured: true,
        })
        .collect()
    }

    #[test]
    fn kaplan_meier_matches_the_published_six_mp_table() {
        let km = KaplanMeier::fit(&six_mp());
        // Kleinbaum & Klein, table 2.2 (and Kalbfleisch & Prentice).
        for (t, free) in [
            (6.0, 0.8571),
            (7.0, 0.8067),
            (10.0, 0.7529),
            (13.0, 0.6902),
            (16.0, 0.6275),
            (22.0, 0.5378),
            (23.0, 0.4482),
            (35.0, 0.4482),
        ] {
            assert!(
                (km.free_at(t) - free).abs() < 1e-4,
                "S({t}) = {}",
                km.free_at(t)
            );
        }
        assert_eq!(km.free_at(5.9), 1.0);
        assert_eq!(km.median_s(), Some(23.0));
        // lifelines: median 23 weeks, 95% interval 13 weeks to unreached.
        assert_eq!(km.median_ci95_s(), (Some(13.0), None));
        let six = km.steps.iter().find(|s| s.time_s == 6.0).unwrap();
        assert_eq!((six.at_risk, six.captured, six.censored), (21, 3, 1));
        // The log(-log) interval at 6 weeks, as lifelines prints it.
        assert!((six.ci95_low - 0.6197).abs() < 1e-4, "{}", six.ci95_low);
        assert!((six.ci95_high - 0.9516).abs() < 1e-4, "{}", six.ci95_high);
        // The placebo group's median is 8 weeks (every patient relapsed).
        assert_eq!(KaplanMeier::fit(&placebo()).median_s(), Some(8.0));
    }

    #[test]
    fn log_rank_matches_the_published_six_mp_test() {
        // Kleinbaum & Klein, ch. 2: O - E = -10.25 for 6-MP, chi-square 16.79.
        let test = log_rank(&six_mp(), &placebo()).unwrap();
        assert_eq!(test.observed_first, 9);
        assert!((test.expected_first - 19.25).abs() < 0.01, "{test:?}");
        assert!((test.chi_square - 16.79).abs() < 0.01, "{test:?}");
        assert!((test.p - 4.17e-5).abs() < 0.01e-5, "{test:?}");
    }

    #[test]
    fn the_restricted_mean_is_the_mean_of_times_cut_at_the_limit() {
        // Censoring only at the limit: the area under the curve is the mean
        // of min(time, limit) over all trials.
        let limit = 30.0;
        let trials: Vec<Observation> = [3.0, 7.5, 7.5, 12.0, 29.0, 30.0, 30.0]
            .iter()
            .map(|&t| Observation {
                time_s: t,
                captured: t < limit,
            })
            .collect();
        let km = KaplanMeier::fit(&trials);
        let mean = trials.iter().map(|o| o.time_s).sum::<f64>() / trials.len() as f64;
        assert!((km.restricted_mean_s(limit) - mean).abs() < 1e-12);
        // Cut earlier, the two free at the limit and the capture at 29 count 20.
        let cut = (3.0 + 7.5 + 7.5 + 12.0 + 3.0 * 20.0) / 7.0;
        assert!((km.restricted_mean_s(20.0) - cut).abs() < 1e-12);
        assert_eq!(km.median_s(), Some(12.0));
    }

    #[test]
    fn exactly_half_free_is_the_median_despite_rounding() {
        // 400 distinct captures: after the 200th the product of the factors
        // is a rounding error away from 0.5, and the median is that time.
        let trials: Vec<Observation> = (1..=400)
            .map(|k| Observation {
                time_s: f64::from(k),
                captured: true,
            })
            .collect();
        assert_eq!(KaplanMeier::fit(&trials).median_s(), Some(200.0));
    }

    #[test]
    fn more_than_half_free_has_no_median() {
        let trials = [
            Observation {
                time_s: 5.0,
                captured: true,
            },
            Observation {
                time_s: 9.0,
                captured: false,
            },
            Observation {
                time_s: 9.0,
                captured: false,
            },
        ];
        let km = KaplanMeier::fit(&trials);
        assert_eq!(km.median_s(), None);
        assert_eq!(km.median_ci95_s().1, None);
        assert!(log_rank(&trials, &trials).is_some_and(|t| t.chi_square == 0.0));
    }
}
