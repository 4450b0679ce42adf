//! What a comparison found: each contender's statistics and the paired differences from the reference.

use serde::{Deserialize, Serialize};

use crate::experiments::contender_order::ContenderOrder;
use crate::experiments::spread_comparison::{SpreadComparison, compare_spread};
use crate::experiments::statistics::{Describe, PairedDifference, describe, paired_difference};
use crate::experiments::survival::{LogRank, Observation, log_rank};
use crate::experiments::survival_summary::{
    SurvivalSummary, observation, restricted_mean_difference, survival_summary, time_limit_s,
};
use crate::experiments::trial_result::TrialResult;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
/// One contender's results over a comparison's trials.
pub struct AlgorithmSummary {
    /// The contender's name.
    pub algorithm: String,
    /// Trials run.
    pub trials: usize,
    /// Trials captured within the time limit.
    pub captured: usize,
    /// `captured / trials`.
    pub capture_rate: f64,
    /// Over captured trials only.
    pub capture_time_s: Describe,
    /// Every trial, a miss censored at the time limit: the Kaplan-Meier
    /// median with its interval and the restricted mean.
    #[serde(default)]
    pub survival: SurvivalSummary,
    /// Mean hunter energy per trial up to its capture, fraction of the
    /// budget, over captured trials only (a timeout's energy is its time
    /// limit's, not a capture's).
    pub energy_used: Describe,
    /// Mean robot-robot contacts per run.
    pub collisions_robot_robot_mean: f64,
    /// Contact starts (robot-robot, robot-wall and robot-obstacle) per run,
    /// up to the capture when the run went on after it.
    pub contacts_mean: f64,
    /// With targets that keep escaping: contact starts per captured run in
    /// the hold after the capture (`None` when no run had one).
    #[serde(default)]
    pub hold_contacts_mean: Option<f64>,
    /// With targets that keep escaping: mean hunter energy used in the hold
    /// after the capture, fraction of the budget, per captured run.
    #[serde(default)]
    pub hold_energy_used_mean: Option<f64>,
    /// The fastest impact over all runs, cm/s.
    pub max_impact_speed_cm_s: f64,
    /// Hunters per run (the team the algorithm had; the largest if runs differ).
    pub hunters: usize,
    /// Captures that held for `capture.contained_for_s` against a target
    /// that kept escaping, and how many captures were watched that long
    /// (both 0 when targets stop at capture).
    pub contained: usize,
    /// Trials whose capture was watched for containment (targets that keep escaping).
    pub containment_watched: usize,
    /// Captures with the target's centre within 40 cm of a wall
    /// or obstacle.
    pub captured_near_wall: usize,
}

/// A capture this close to a wall or obstacle (target centre to surface)
/// counts as one at a wall, cm.
pub const NEAR_WALL_CM: f64 = 40.0;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
/// The reference against one other contender: every trial as survival
/// data, the spread of their capture times, and the paired differences
/// on the seeds both captured.
pub struct PairedSummary {
    /// `first - second`, per seed: `first` is the reference contender.
    pub first: String,
    /// The other contender.
    pub second: String,
    /// min(capture time, limit), a miss counting the limit, on every seed
    /// both ran: the paired difference of restricted mean times to capture.
    #[serde(default)]
    pub restricted_mean_s: PairedDifference,
    /// The log-rank test of equal capture rates at every time, every trial
    /// counted (`None` without a capture).
    #[serde(default)]
    pub log_rank: Option<LogRank>,
    /// The spread of the captured times: Brown-Forsythe and a bootstrap
    /// interval of the difference in standard deviations.
    #[serde(default)]
    pub spread: Option<SpreadComparison>,
    /// Over the seeds where both captured only, so a timeout is never set
    /// against a capture; `pairs` says how many.
    pub capture_time_s: PairedDifference,
    /// Energy used up to the capture, over the same seeds.
    pub energy_used: PairedDifference,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
/// What `corral compare` prints: each contender, then each pair against the reference.
pub struct ComparisonSummary {
    /// The world's file name.
    pub world: String,
    /// Distinct seeds in the rows.
    pub seeds: usize,
    /// The time limit a miss is censored at (the longest run), s.
    #[serde(default)]
    pub time_limit_s: f64,
    /// In the order given.
    pub algorithms: Vec<AlgorithmSummary>,
    /// The contender every other is paired against.
    pub reference: String,
    /// The reference against each other contender, in the order given.
    /// With more than one pair, each quantity's Wilcoxon p-values are
    /// Holm-adjusted over the pairs (`wilcoxon_p_holm`).
    pub paired: Vec<PairedSummary>,
}

/// The comparison of `rows`, contenders in `order` (a contender of the
/// order without rows is listed with none; rows of names outside it are
/// left out).
pub fn summarize(rows: &[TrialResult], order: &ContenderOrder) -> ComparisonSummary {
    let names = order.names();
    let limit_s = time_limit_s(rows);
    let algorithms: Vec<AlgorithmSummary> = names
        .iter()
        .map(|name| {
            let mine: Vec<&TrialResult> = rows.iter().filter(|r| &r.algorithm == name).collect();
            let captured: Vec<f64> = mine.iter().filter_map(|r| r.capture_time_s).collect();
            let energy: Vec<f64> = mine
                .iter()
                .filter(|r| r.capture_time_s.is_some())
                .map(|r| r.energy_used)
                .collect();
            let hold_contacts: Vec<f64> = mine
                .iter()
                .filter_map(|r| r.hold_contacts.map(|c| c as f64))
                .collect();
            let hold_energy: Vec<f64> = mine.iter().filter_map(|r| r.hold_energy_used).collect();
            AlgorithmSummary {
                algorithm: name.clone(),
                trials: mine.len(),
                captured: captured.len(),
                capture_rate: if mine.is_empty() {
                    0.0
                } else {
                    captured.len() as f64 / mine.len() as f64
                },
                capture_time_s: describe(&captured),
                survival: survival_summary(&mine, limit_s),
                energy_used: describe(&energy),
                collisions_robot_robot_mean: if mine.is_empty() {
                    0.0
                } else {
                    mine.iter()
                        .map(|r| r.collisions_robot_robot as f64)
                        .sum::<f64>()
                        / mine.len() as f64
                },
                contacts_mean: if mine.is_empty() {
                    0.0
                } else {
                    mine.iter()
                        .map(|r| {
                            (r.collisions_robot_robot
                                + r.collisions_robot_wall
                                + r.collisions_robot_obstacle) as f64
                        })
                        .sum::<f64>()
                        / mine.len() as f64
                },
                hold_contacts_mean: describe(&hold_contacts).mean,
                hold_energy_used_mean: describe(&hold_energy).mean,
                max_impact_speed_cm_s: mine
                    .iter()
                    .map(|r| r.max_impact_speed_cm_s)
                    .fold(0.0, f64::max),
                hunters: mine.iter().map(|r| r.hunters).max().unwrap_or(0),
                contained: mine.iter().filter(|r| r.contained == Some(true)).count(),
                containment_watched: mine.iter().filter(|r| r.contained.is_some()).count(),
                captured_near_wall: mine
                    .iter()
                    .filter(|r| r.capture_clearance_cm.is_some_and(|c| c <= NEAR_WALL_CM))
                    .count(),
            }
        })
        .collect();
    let reference = order.reference();
    let mut paired: Vec<PairedSummary> = order
        .others()
        .map(|other| paired_summary(rows, reference, other, limit_s))
        .collect();
    let holm = |p: &[Option<f64>]| crate::experiments::statistics::holm_adjusted(p);
    let time_p = holm(
        &paired
            .iter()
            .map(|p| p.capture_time_s.wilcoxon_p)
            .collect::<Vec<_>>(),
    );
    let energy_p = holm(
        &paired
            .iter()
            .map(|p| p.energy_used.wilcoxon_p)
            .collect::<Vec<_>>(),
    );
    for ((pair, time), energy) in paired.iter_mut().zip(time_p).zip(energy_p) {
        pair.capture_time_s.wilcoxon_p_holm = time;
        pair.energy_used.wilcoxon_p_holm = energy;
    }
    let mut seeds: Vec<u64> = rows.iter().map(|r| r.seed).collect();
    seeds.sort_unstable();
    seeds.dedup();
    ComparisonSummary {
        world: rows.first().map(|r| r.world.clone()).unwrap_or_default(),
        seeds: seeds.len(),
        time_limit_s: limit_s,
        algorithms,
        reference: reference.to_owned(),
        paired,
    }
}

/// `first` against `second`: survival and spread over all their trials,
/// `first - second` on the seeds both captured.
fn paired_summary(rows: &[TrialResult], first: &str, second: &str, limit_s: f64) -> PairedSummary {
    let of =
        |name: &str| -> Vec<&TrialResult> { rows.iter().filter(|r| r.algorithm == name).collect() };
    let as_survival = |mine: &[&TrialResult]| -> Vec<Observation> {
        mine.iter().map(|r| observation(r, limit_s)).collect()
    };
    let captured = |mine: &[&TrialResult]| -> Vec<f64> {
        mine.iter().filter_map(|r| r.capture_time_s).collect()
    };
    let (mine, theirs) = (of(first), of(second));
    let mut time_differences = Vec::new();
    let mut energy_differences = Vec::new();
    for a in rows.iter().filter(|r| r.algorithm == first) {
        if let Some(b) = rows
            .iter()
            .find(|r| r.algorithm == second && r.seed == a.seed)
            && let (Some(ta), Some(tb)) = (a.capture_time_s, b.capture_time_s)
        {
            time_differences.push(ta - tb);
            energy_differences.push(a.energy_used - b.energy_used);
        }
    }
    PairedSummary {
        first: first.to_owned(),
        second: second.to_owned(),
        restricted_mean_s: restricted_mean_difference(rows, first, second, limit_s),
        log_rank: log_rank(&as_survival(&mine), &as_survival(&theirs)),
        spread: compare_spread(&captured(&mine), &captured(&theirs)),
        capture_time_s: paired_difference(&time_differences),
        energy_used: paired_difference(&energy_differences),
    }
}
