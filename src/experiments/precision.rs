//! Trials chosen by precision: seeds run in batches, in seed order, until the paired difference's 95% half-width reaches a target or a trial cap does.
//!
//! The stop is decided between batches from every row so far, so the same
//! world, seeds and rule always stop at the same N, and the rows are the
//! rows `--trials N` gives (a study can be re-run or sharded at that N).

use serde::{Deserialize, Serialize};

use crate::error::{CorralError, Result};
use crate::experiments::comparison_summary::{ComparisonSummary, summarize};
use crate::experiments::contender_order::ContenderOrder;
use crate::experiments::shard::Shard;
use crate::experiments::trial_plan::{canonical, plan_trials, run_trials};
use crate::experiments::trial_result::TrialResult;
use crate::world::{Algorithm, WorldSpec};

/// Which paired difference the precision is asked of.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PrecisionOn {
    /// The restricted mean time to capture over every seed, a miss
    /// counting the limit.
    RestrictedMean,
    /// The capture time over the seeds both captured.
    CapturedPairs,
}

impl PrecisionOn {
    /// Its name on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Self::RestrictedMean => "restricted-mean",
            Self::CapturedPairs => "captured-pairs",
        }
    }

    /// The flag's value, or what it accepts.
    pub fn parse(text: &str) -> std::result::Result<Self, String> {
        match text {
            "restricted-mean" => Ok(Self::RestrictedMean),
            "captured-pairs" => Ok(Self::CapturedPairs),
            other => Err(format!(
                "unknown quantity `{other}`; expected restricted-mean or captured-pairs"
            )),
        }
    }
}

/// When to stop adding seeds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PrecisionRule {
    /// Stop once every pair's 95% half-width is at most this, s.
    pub half_width_s: f64,
    /// The quantity whose interval is measured.
    pub on: PrecisionOn,
    /// Seeds per batch.
    pub batch: usize,
    /// Stop here even if the half-width is not reached.
    pub max_trials: usize,
}

impl PrecisionRule {
    /// The rule, checked: a positive finite half-width, a batch of at
    /// least two seeds (an interval needs two), a cap of at least one batch.
    pub fn new(
        half_width_s: f64,
        on: PrecisionOn,
        batch: usize,
        max_trials: usize,
    ) -> Result<Self> {
        let bad = |what: &str, problem: String| {
            Err(CorralError::Argument {
                what: what.to_owned(),
                problem,
            })
        };
        if !(half_width_s.is_finite() && half_width_s > 0.0) {
            return bad(
                "--precision-s",
                format!("must be a positive number of seconds, got {half_width_s}"),
            );
        }
        if batch < 2 {
            return bad(
                "--trials",
                format!("with --precision-s it is the batch size, at least 2, got {batch}"),
            );
        }
        if max_trials < batch {
            return bad(
                "--max-trials",
                format!("must be at least one batch (--trials {batch}), got {max_trials}"),
            );
        }
        Ok(Self {
            half_width_s,
            on,
            batch,
            max_trials,
        })
    }

    /// The widest half-width over the pairs in `summary` (`None` while a
    /// pair has no interval yet).
    pub fn widest_half_width_s(&self, summary: &ComparisonSummary) -> Option<f64> {
        summary
            .paired
            .iter()
            .map(|pair| match self.on {
                PrecisionOn::RestrictedMean => pair.restricted_mean_s.half_width,
                PrecisionOn::CapturedPairs => pair.capture_time_s.half_width,
            })
            .try_fold(0.0_f64, |widest, half| half.map(|h| widest.max(h)))
    }
}

/// How a precision-chosen N came about.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PrecisionReached {
    /// The rule.
    pub rule: PrecisionRule,
    /// Seeds run.
    pub trials: usize,
    /// Batches run.
    pub batches: usize,
    /// The widest half-width at the stop, s.
    pub half_width_s: Option<f64>,
    /// Whether it reached the rule's half-width (else the cap stopped it).
    pub reached: bool,
}

impl PrecisionReached {
    /// The line the table ends with.
    pub fn line(&self) -> String {
        let half = self
            .half_width_s
            .map_or_else(|| "-".to_owned(), |h| format!("{h:.2} s"));
        if self.reached {
            format!(
                "trials chosen by precision: the {} difference's 95% half-width reached {half} (target {} s) at {} seeds, {} batches of {}",
                self.rule.on.name(),
                self.rule.half_width_s,
                self.trials,
                self.batches,
                self.rule.batch
            )
        } else {
            format!(
                "trials chosen by precision: the {} difference's 95% half-width was still {half} (target {} s) at the --max-trials cap of {} seeds",
                self.rule.on.name(),
                self.rule.half_width_s,
                self.trials
            )
        }
    }
}

/// Run `algorithms` from `seed_base` in batches of `rule.batch` seeds until
/// `rule` is met, on `jobs` threads; the rows in canonical order and how N
/// was reached. `tick` is called as runs finish.
pub fn run_to_precision(
    spec: &WorldSpec,
    algorithms: &[Algorithm],
    order: &ContenderOrder,
    seed_base: u64,
    rule: PrecisionRule,
    jobs: usize,
    tick: &(dyn Fn() + Sync),
) -> Result<(Vec<TrialResult>, PrecisionReached)> {
    if order.others().next().is_none() {
        return Err(CorralError::Argument {
            what: "--precision-s".to_owned(),
            problem: "needs at least two algorithms: it measures a paired difference".to_owned(),
        });
    }
    let mut rows = Vec::new();
    let mut batches = 0;
    loop {
        let done = batches * rule.batch;
        let size = rule.batch.min(rule.max_trials - done);
        let plan = plan_trials(algorithms, seed_base + done as u64, size, Shard::WHOLE);
        rows.extend(run_trials(spec, &plan, jobs, tick)?);
        batches += 1;
        rows = canonical(rows, order);
        let half_width_s = rule.widest_half_width_s(&summarize(&rows, order));
        let trials = done + size;
        let reached = half_width_s.is_some_and(|h| h <= rule.half_width_s);
        if reached || trials >= rule.max_trials {
            return Ok((
                rows,
                PrecisionReached {
                    rule,
                    trials,
                    batches,
                    half_width_s,
                    reached,
                },
            ));
        }
    }
}
