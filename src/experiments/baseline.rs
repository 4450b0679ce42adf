//! A compare run against an earlier one (`compare --baseline DIR`): per algorithm the change in capture rate, median capture time, energy and contacts, each with a paired test on the seeds both runs share.

use std::collections::BTreeMap;

use crate::experiments::contender_order::ContenderOrder;
use crate::experiments::statistics::{PairedDifference, describe, paired_difference};
use crate::experiments::trial_result::TrialResult;
use crate::metrics::Outcome;

/// Below this p-value a change is marked as beyond noise.
pub const SIGNIFICANCE: f64 = 0.05;

/// One quantity before and after: medians (or the rate) and the paired test.
#[derive(Debug, Clone, PartialEq)]
pub struct Change {
    /// The baseline's value (`None`: it has none, e.g. no capture).
    pub before: Option<f64>,
    /// This run's value.
    pub after: Option<f64>,
    /// Mean of the paired differences (after - before) over the seeds both
    /// runs share, with its test; for the capture rate, the change in rate
    /// with McNemar's exact test on the seeds that changed.
    pub paired: PairedDifference,
}

impl Change {
    /// Beyond noise: the paired test's p-value is below 0.05.
    pub fn significant(&self) -> bool {
        self.paired.wilcoxon_p.is_some_and(|p| p < SIGNIFICANCE)
    }
}

/// One algorithm's changes against the baseline.
#[derive(Debug, Clone, PartialEq)]
pub struct BaselineChange {
    /// The contender compared.
    pub algorithm: String,
    /// Seeds present in both runs.
    pub matched_seeds: usize,
    /// Share of trials captured.
    pub capture_rate: Change,
    /// Median capture time, s.
    pub capture_time_s: Change,
    /// Median hunter energy used, fraction of the budget.
    pub energy_used: Change,
    /// Mean robot-robot contacts per run.
    pub contacts: Change,
}

/// McNemar's exact test: of the `discordant` seeds whose outcome changed,
/// `gained` were captured only now. Two-sided binomial p at 1/2.
pub fn mcnemar_exact_p(gained: usize, discordant: usize) -> Option<f64> {
    if discordant == 0 {
        return None;
    }
    let low = gained.min(discordant - gained);
    // P(X <= low) for X ~ Binomial(discordant, 1/2), in log space.
    let ln_choose =
        |n: usize, k: usize| statrs::function::factorial::ln_binomial(n as u64, k as u64);
    let ln_half_n = discordant as f64 * 0.5_f64.ln();
    let tail: f64 = (0..=low)
        .map(|k| (ln_choose(discordant, k) + ln_half_n).exp())
        .sum();
    Some((2.0 * tail).min(1.0))
}

fn captured(row: &TrialResult) -> bool {
    row.outcome == Outcome::Captured
}

fn contacts(row: &TrialResult) -> f64 {
    (row.collisions_robot_robot + row.collisions_robot_wall + row.collisions_robot_obstacle) as f64
}

fn medians(
    before: &[&TrialResult],
    after: &[&TrialResult],
    value: impl Fn(&TrialResult) -> Option<f64>,
) -> (Option<f64>, Option<f64>) {
    let of = |rows: &[&TrialResult]| {
        let values: Vec<f64> = rows.iter().filter_map(|r| value(r)).collect();
        describe(&values).median
    };
    (of(before), of(after))
}

/// Compare `current` with `baseline`, algorithm by algorithm (those in both).
pub fn compare_to_baseline(
    baseline: &[TrialResult],
    current: &[TrialResult],
    order: &ContenderOrder,
) -> Vec<BaselineChange> {
    let group = |rows: &[TrialResult]| {
        let mut by: BTreeMap<String, BTreeMap<u64, TrialResult>> = BTreeMap::new();
        for row in rows {
            by.entry(row.algorithm.clone())
                .or_default()
                .insert(row.seed, row.clone());
        }
        by
    };
    let (old, new) = (group(baseline), group(current));
    let mut changes = Vec::new();
    // In the run's order, never by name.
    let mut algorithms: Vec<&String> = new.keys().collect();
    algorithms.sort_by_key(|name| order.rank(name));
    for algorithm in algorithms {
        let after = &new[algorithm];
        let Some(before) = old.get(algorithm) else {
            continue;
        };
        let pairs: Vec<(&TrialResult, &TrialResult)> = after
            .iter()
            .filter_map(|(seed, a)| before.get(seed).map(|b| (b, a)))
            .collect();
        let before_rows: Vec<&TrialResult> = before.values().collect();
        let after_rows: Vec<&TrialResult> = after.values().collect();
        let rate = |rows: &[&TrialResult]| {
            (!rows.is_empty())
                .then(|| rows.iter().filter(|r| captured(r)).count() as f64 / rows.len() as f64)
        };
        let gained = pairs
            .iter()
            .filter(|(b, a)| !captured(b) && captured(a))
            .count();
        let lost = pairs
            .iter()
            .filter(|(b, a)| captured(b) && !captured(a))
            .count();
        let rate_change = PairedDifference {
            pairs: pairs.len(),
            mean_difference: (!pairs.is_empty())
                .then(|| (gained as f64 - lost as f64) / pairs.len() as f64),
            ci95_low: None,
            ci95_high: None,
            wilcoxon_p: mcnemar_exact_p(gained, gained + lost),
            wilcoxon_p_holm: None,
            half_width: None,
            detectable_effect: None,
        };
        let paired = |value: &dyn Fn(&TrialResult) -> Option<f64>| {
            let differences: Vec<f64> = pairs
                .iter()
                .filter_map(|(b, a)| Some(value(a)? - value(b)?))
                .collect();
            paired_difference(&differences)
        };
        let time = |r: &TrialResult| r.capture_time_s;
        let energy = |r: &TrialResult| Some(r.energy_used);
        let touches = |r: &TrialResult| Some(contacts(r));
        let change = |value: &dyn Fn(&TrialResult) -> Option<f64>| {
            let (b, a) = medians(&before_rows, &after_rows, value);
            Change {
                before: b,
                after: a,
                paired: paired(value),
            }
        };
        changes.push(BaselineChange {
            algorithm: algorithm.clone(),
            matched_seeds: pairs.len(),
            capture_rate: Change {
                before: rate(&before_rows),
                after: rate(&after_rows),
                paired: rate_change,
            },
            capture_time_s: change(&time),
            energy_used: change(&energy),
            contacts: change(&touches),
        });
    }
    changes
}

fn number(value: Option<f64>, scale: f64, decimals: usize) -> String {
    value.map_or_else(|| "-".to_owned(), |v| format!("{:.*}", decimals, v * scale))
}

fn cell(change: &Change, scale: f64, decimals: usize, unit: &str, test: &str) -> String {
    let p = crate::experiments::statistics::format_p(change.paired.wilcoxon_p);
    // The 95% half-width, where the quantity has a t interval (the rate
    // change is a count, tested exactly, without one).
    let half = match (change.paired.half_width, change.paired.detectable_effect) {
        (Some(h), Some(d)) => format!(
            " ± {}{unit}, detectable {}{unit}",
            number(Some(h), scale, decimals),
            number(Some(d), scale, decimals)
        ),
        _ => String::new(),
    };
    format!(
        "{} -> {}{unit} (paired {}{unit}{half} over {}, {test} {p}){}",
        number(change.before, scale, decimals),
        number(change.after, scale, decimals),
        change.paired.mean_difference.map_or_else(
            || "-".to_owned(),
            |d| format!("{:+.*}", decimals, d * scale)
        ),
        change.paired.pairs,
        if change.significant() { " *" } else { "" }
    )
}

/// The change table `compare --baseline` prints; `*` marks p < 0.05.
pub fn baseline_table(changes: &[BaselineChange]) -> String {
    let mut out = String::new();
    for change in changes {
        out.push_str(&format!(
            "{} against the baseline ({} seeds in both):\n",
            change.algorithm, change.matched_seeds
        ));
        let rows = [
            (
                "capture rate",
                &change.capture_rate,
                100.0,
                1,
                "%",
                "McNemar",
            ),
            (
                "median capture time",
                &change.capture_time_s,
                1.0,
                2,
                " s",
                "Wilcoxon",
            ),
            (
                "median energy used",
                &change.energy_used,
                100.0,
                2,
                "%",
                "Wilcoxon",
            ),
            ("median contacts", &change.contacts, 1.0, 1, "", "Wilcoxon"),
        ];
        for (label, value, scale, digits, unit, test) in rows {
            out.push_str(&format!(
                "  {label:<19} {}\n",
                cell(value, scale, digits, unit, test)
            ));
        }
    }
    out.push_str(&format!("* a change beyond noise (p < {SIGNIFICANCE})\n"));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mcnemar_matches_the_binomial_by_hand() {
        // 1 of 6 discordant seeds gained: 2 * (1 + 6) / 64.
        let p = mcnemar_exact_p(1, 6).unwrap();
        assert!((p - 14.0 / 64.0).abs() < 1e-12, "{p}");
        assert_eq!(mcnemar_exact_p(3, 6), Some(1.0));
        assert_eq!(mcnemar_exact_p(0, 0), None);
        // 0 of 10: 2 / 1024.
        assert!((mcnemar_exact_p(0, 10).unwrap() - 2.0 / 1024.0).abs() < 1e-12);
    }
}
