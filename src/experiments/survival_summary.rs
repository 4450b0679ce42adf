//! A comparison's trials as survival data: each contender's median time to capture and restricted mean, every trial counted, a miss censored at the time limit.

use serde::{Deserialize, Serialize};

use crate::experiments::statistics::{PairedDifference, paired_difference};
use crate::experiments::survival::{KaplanMeier, Observation};
use crate::experiments::trial_result::TrialResult;

/// One contender's time to capture as survival data.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct SurvivalSummary {
    /// Trials still free when their run ended (censored).
    pub still_free: usize,
    /// The Kaplan-Meier median time to capture, s (`None` when more than
    /// half the targets stayed free).
    pub median_s: Option<f64>,
    /// Lower end of the median's 95% interval, s.
    pub median_ci95_low_s: Option<f64>,
    /// Upper end, s (`None` when the data never reach it).
    pub median_ci95_high_s: Option<f64>,
    /// The restricted mean time to capture up to the time limit: the mean
    /// of min(capture time, limit) with a miss counting the limit, s.
    pub restricted_mean_s: f64,
}

/// The time limit the trials were censored at: the longest run, s (a miss
/// runs to the limit; a comparison where every target was captured has
/// the same restricted mean at any limit past the last capture).
pub fn time_limit_s(rows: &[TrialResult]) -> f64 {
    rows.iter().map(|r| r.sim_time_s).fold(0.0, f64::max)
}

/// A trial as survival data: its capture, or still free at `limit_s`.
pub fn observation(row: &TrialResult, limit_s: f64) -> Observation {
    match row.capture_time_s {
        Some(time_s) => Observation {
            time_s,
            captured: true,
        },
        None => Observation {
            time_s: limit_s,
            captured: false,
        },
    }
}

/// The survival summary of `rows` (one contender's) censored at `limit_s`.
pub fn survival_summary(rows: &[&TrialResult], limit_s: f64) -> SurvivalSummary {
    let observations: Vec<Observation> = rows.iter().map(|r| observation(r, limit_s)).collect();
    let km = KaplanMeier::fit(&observations);
    let (median_ci95_low_s, median_ci95_high_s) = km.median_ci95_s();
    SurvivalSummary {
        still_free: observations.iter().filter(|o| !o.captured).count(),
        median_s: km.median_s(),
        median_ci95_low_s,
        median_ci95_high_s,
        restricted_mean_s: km.restricted_mean_s(limit_s),
    }
}

/// `first - second` of min(capture time, limit) on every seed both ran,
/// a miss counting the limit: the paired restricted mean difference.
pub fn restricted_mean_difference(
    rows: &[TrialResult],
    first: &str,
    second: &str,
    limit_s: f64,
) -> PairedDifference {
    let cut = |row: &TrialResult| observation(row, limit_s).time_s.min(limit_s);
    let differences: Vec<f64> = rows
        .iter()
        .filter(|r| r.algorithm == first)
        .filter_map(|a| {
            rows.iter()
                .find(|r| r.algorithm == second && r.seed == a.seed)
                .map(|b| cut(a) - cut(b))
        })
        .collect();
    paired_difference(&differences)
}
