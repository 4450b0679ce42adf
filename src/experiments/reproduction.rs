//! `corral reproduce`: the paper's claims (faster, steadier, cheaper, no blind angle at borders and corners) judged under each condition the paper's results depend on.
//!
//! Every condition is a world of `worlds/` with a few keys set; each runs
//! adaptive against rigid on the same seeds, N chosen by the precision of
//! the paired restricted-mean difference. A claim holds when its test
//! says so at the 5% level in the paper's direction, and does not hold
//! otherwise (too few seeds to tell and a reversed effect alike: the cell
//! gives the effect and interval to tell them apart).

use serde::{Deserialize, Serialize};

use crate::experiments::comparison_summary::ComparisonSummary;
use crate::experiments::precision::PrecisionReached;
use crate::experiments::statistics::format_p;

/// The level every claim is tested at.
pub const CLAIM_LEVEL: f64 = 0.05;

/// One of the paper's claims about the adaptive formation against the rigid one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Claim {
    /// Captures sooner: the paired restricted mean time to capture, every seed.
    Faster,
    /// Capture times spread less: Brown-Forsythe on the captured times.
    Steadier,
    /// Uses less energy: the paired energy over the seeds both captured.
    Cheaper,
    /// No blind angle where the target is at a border or in a corner:
    /// faster there, as the faster claim measures it.
    BlindAngle,
}

impl Claim {
    /// Every claim, in the report's column order.
    pub const ALL: [Claim; 4] = [
        Self::Faster,
        Self::Steadier,
        Self::Cheaper,
        Self::BlindAngle,
    ];

    /// Its column heading.
    pub fn heading(self) -> &'static str {
        match self {
            Self::Faster => "faster (restricted mean, s)",
            Self::Steadier => "steadier (std of captured times, s)",
            Self::Cheaper => "cheaper (energy, % of budget)",
            Self::BlindAngle => "no blind angle (restricted mean at the wall, s)",
        }
    }
}

/// What the data say about a claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The test finds the paper's direction at the 5% level.
    Holds,
    /// It does not (no difference shown, or the other way).
    DoesNotHold,
    /// The condition does not test this claim.
    NotTested,
}

impl Verdict {
    /// As the report writes it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Holds => "holds",
            Self::DoesNotHold => "does not hold",
            Self::NotTested => "not tested",
        }
    }
}

/// One claim under one condition.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ClaimCell {
    /// The claim.
    pub claim: Claim,
    /// The verdict.
    pub verdict: Verdict,
    /// adaptive - rigid, in the claim's unit.
    pub effect: Option<f64>,
    /// Lower end of the effect's 95% interval.
    pub ci95_low: Option<f64>,
    /// Upper end.
    pub ci95_high: Option<f64>,
    /// The test's p-value.
    pub p: Option<f64>,
}

impl ClaimCell {
    fn untested(claim: Claim) -> Self {
        Self {
            claim,
            verdict: Verdict::NotTested,
            effect: None,
            ci95_low: None,
            ci95_high: None,
            p: None,
        }
    }

    /// The cell as the report's table writes it.
    pub fn text(&self) -> String {
        if self.verdict == Verdict::NotTested {
            return "not tested".to_owned();
        }
        let number = |v: Option<f64>| v.map_or_else(|| "-".to_owned(), |v| format!("{v:.2}"));
        format!(
            "{}: {} (95% CI {} .. {}; {})",
            self.verdict.name(),
            number(self.effect),
            number(self.ci95_low),
            number(self.ci95_high),
            format_p(self.p)
        )
    }
}

/// The verdict of a two-sided interval on adaptive - rigid: the paper says
/// the difference is negative.
fn negative(high: Option<f64>) -> Verdict {
    if high.is_some_and(|h| h < 0.0) {
        Verdict::Holds
    } else {
        Verdict::DoesNotHold
    }
}

/// Each claim judged from `summary` (adaptive the reference, rigid the
/// first other): the blind angle only `at_a_wall`.
pub fn judge(summary: &ComparisonSummary, at_a_wall: bool) -> Vec<ClaimCell> {
    let Some(pair) = summary.paired.first() else {
        return Claim::ALL.map(ClaimCell::untested).to_vec();
    };
    let time = &pair.restricted_mean_s;
    let faster = |claim| ClaimCell {
        claim,
        verdict: negative(time.ci95_high),
        effect: time.mean_difference,
        ci95_low: time.ci95_low,
        ci95_high: time.ci95_high,
        p: time.wilcoxon_p,
    };
    let steadier = match &pair.spread {
        Some(spread) => ClaimCell {
            claim: Claim::Steadier,
            verdict: if spread.std_difference < 0.0 && spread.p < CLAIM_LEVEL {
                Verdict::Holds
            } else {
                Verdict::DoesNotHold
            },
            effect: Some(spread.std_difference),
            ci95_low: Some(spread.ci95_low),
            ci95_high: Some(spread.ci95_high),
            p: Some(spread.p),
        },
        None => ClaimCell::untested(Claim::Steadier),
    };
    let energy = &pair.energy_used;
    let percent = |v: Option<f64>| v.map(|v| 100.0 * v);
    let cheaper = ClaimCell {
        claim: Claim::Cheaper,
        verdict: negative(energy.ci95_high),
        effect: percent(energy.mean_difference),
        ci95_low: percent(energy.ci95_low),
        ci95_high: percent(energy.ci95_high),
        p: energy.wilcoxon_p,
    };
    vec![
        faster(Claim::Faster),
        steadier,
        cheaper,
        if at_a_wall {
            faster(Claim::BlindAngle)
        } else {
            ClaimCell::untested(Claim::BlindAngle)
        },
    ]
}

/// One condition's result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConditionResult {
    /// The condition's directory name.
    pub slug: String,
    /// Its row heading.
    pub name: String,
    /// What the condition changes.
    pub note: String,
    /// The world and the keys set on it.
    pub world: String,
    /// How N was chosen.
    pub precision: PrecisionReached,
    /// The smallest restricted-mean difference detectable at 80% power
    /// with that N, s.
    pub detectable_effect_s: Option<f64>,
    /// Each claim.
    pub claims: Vec<ClaimCell>,
    /// Each contender's captures and containment, for the report's text.
    pub contenders: Vec<ContenderCounts>,
}

/// How often one contender captured, and held the capture.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContenderCounts {
    /// The contender.
    pub algorithm: String,
    /// Trials run.
    pub trials: usize,
    /// Trials captured.
    pub captured: usize,
    /// Captures held for `capture.contained_for_s` (targets that keep escaping).
    pub contained: usize,
    /// Captures watched that long.
    pub containment_watched: usize,
}

impl ContenderCounts {
    /// Each contender of `summary`.
    pub fn of(summary: &ComparisonSummary) -> Vec<Self> {
        summary
            .algorithms
            .iter()
            .map(|a| Self {
                algorithm: a.algorithm.clone(),
                trials: a.trials,
                captured: a.captured,
                contained: a.contained,
                containment_watched: a.containment_watched,
            })
            .collect()
    }

    /// `adaptive captured 600/600 (held 590/600)`.
    pub fn text(&self) -> String {
        let held = if self.containment_watched > 0 {
            format!(
                " (the capture held {} of {} times)",
                self.contained, self.containment_watched
            )
        } else {
            String::new()
        };
        format!(
            "{} captured {}/{}{held}",
            self.algorithm, self.captured, self.trials
        )
    }
}

impl ConditionResult {
    /// The row's N cell: the seeds and why there were that many.
    pub fn trials_text(&self) -> String {
        let half = self
            .precision
            .half_width_s
            .map_or_else(|| "-".to_owned(), |h| format!("{h:.2}"));
        let detectable = self
            .detectable_effect_s
            .map_or_else(|| "-".to_owned(), |d| format!("{d:.2}"));
        let cap = if self.precision.reached { "" } else { "cap; " };
        format!(
            "{} ({cap}half-width {half} s, detects {detectable} s)",
            self.precision.trials
        )
    }

    /// The row of the report's table.
    pub fn row(&self) -> String {
        let cells: Vec<String> = self.claims.iter().map(ClaimCell::text).collect();
        format!(
            "| {} | {} | {} |",
            self.name,
            self.trials_text(),
            cells.join(" | ")
        )
    }
}

/// The report's table: a header, then a row per condition.
pub fn claims_table(results: &[ConditionResult]) -> String {
    let headings: Vec<&str> = Claim::ALL.iter().map(|c| c.heading()).collect();
    let mut text = format!("| condition | N (seeds) | {} |\n", headings.join(" | "));
    text.push_str(&format!("|{}\n", " --- |".repeat(2 + headings.len())));
    for result in results {
        text.push_str(&result.row());
        text.push('\n');
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::comparison_summary::summarize;
    use crate::experiments::contender_order::ContenderOrder;
    use crate::experiments::trial_result::TrialResult;

    fn row(algorithm: &str, seed: u64, capture_time_s: f64, energy_used: f64) -> TrialResult {
        crate::experiments::trial_result::test_row(
            algorithm,
            seed,
            Some(capture_time_s),
            energy_used,
        )
    }

    /// Adaptive captures each seed `faster_by` s sooner than rigid, with a
    /// spread `spread` times rigid's, and 1% less energy.
    fn judged(faster_by: f64, spread: f64, at_a_wall: bool) -> Vec<ClaimCell> {
        let mut rows = Vec::new();
        for seed in 1..=60 {
            let rigid = 30.0 + f64::from((seed * 7 % 13) as u8) * 2.0;
            rows.push(row(
                "adaptive",
                seed,
                30.0 + (rigid - 30.0) * spread - faster_by,
                0.05,
            ));
            rows.push(row("rigid", seed, rigid, 0.06));
        }
        let order = ContenderOrder::new(&["adaptive".into(), "rigid".into()], None).unwrap();
        judge(&summarize(&rows, &order), at_a_wall)
    }

    #[test]
    fn each_claim_holds_only_in_the_papers_direction() {
        let cells = judged(3.0, 0.5, true);
        let verdicts: Vec<Verdict> = cells.iter().map(|c| c.verdict).collect();
        assert_eq!(verdicts, [Verdict::Holds; 4]);
        assert!(cells[2].effect.is_some_and(|e| (e + 1.0).abs() < 1e-9));
        // Slower and wider: faster, steadier and the blind angle do not hold.
        let reversed = judged(-3.0, 2.0, true);
        assert_eq!(reversed[0].verdict, Verdict::DoesNotHold);
        assert_eq!(reversed[1].verdict, Verdict::DoesNotHold);
        assert_eq!(reversed[3].verdict, Verdict::DoesNotHold);
        // Away from a wall the blind angle is not tested.
        let open = judged(3.0, 0.5, false);
        assert_eq!(open[3].verdict, Verdict::NotTested);
        assert_eq!(open[3].text(), "not tested");
        let text = open[0].text();
        assert!(
            text.starts_with("holds: -") && text.contains("(95% CI"),
            "{text}"
        );
    }
}
