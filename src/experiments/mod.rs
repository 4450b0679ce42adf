//! Experiments: paired comparisons across seeds, sweeps, shards and the paper's figures.

mod baseline;
mod comparison;
mod comparison_summary;
mod comparison_table;
mod contender;
mod contender_order;
mod convergence;
mod drawing;
mod output_lock;
mod pdf_backend;
mod plots;
mod precision;
mod reproduce_condition;
mod reproduction;
mod shard;
mod shard_manifest;
mod side_by_side;
mod spread_comparison;
mod statistics;
mod survival;
mod survival_plot;
mod survival_summary;
mod sweep;
mod sweep_summary;
mod trial_plan;
mod trial_result;

pub use crate::provenance::world_hash;
pub use baseline::{
    BaselineChange, Change, SIGNIFICANCE, baseline_table, compare_to_baseline, mcnemar_exact_p,
};
pub use comparison::{COMPARE_OUTPUTS, plural, read_trials, table, write_outputs};
pub use comparison_summary::{AlgorithmSummary, ComparisonSummary, PairedSummary, summarize};
pub use contender::{Contender, contender_order, run_contenders};
pub use contender_order::ContenderOrder;
pub use convergence::{
    CONVERGED_RELATIVE, ConvergedQuantity, ConvergenceReport, Judgement, step_convergence,
    step_convergence_of,
};
pub use output_lock::OutputLock;
pub use plots::FigureOptions;
pub use precision::{PrecisionOn, PrecisionReached, PrecisionRule, run_to_precision};
pub use reproduce_condition::{CONDITIONS, Condition};
pub use reproduction::{
    CLAIM_LEVEL, Claim, ClaimCell, ConditionResult, ContenderCounts, Verdict, claims_table, judge,
};
pub use shard::Shard;
pub use shard_manifest::{MANIFEST_FILE, MAX_TRIALS, ShardManifest};
pub use side_by_side::run_side_by_side;
pub use spread_comparison::{
    BOOTSTRAP_RESAMPLES, SpreadComparison, brown_forsythe, compare_spread,
};
pub use statistics::{
    Describe, PairedDifference, describe, format_p, holm_adjusted, paired_difference,
    wilcoxon_signed_rank_p,
};
pub use survival::{KaplanMeier, LogRank, Observation, SurvivalStep, log_rank};
pub use survival_summary::{SurvivalSummary, observation, time_limit_s};
pub use sweep::{SweepAxis, combinations, with_setting};
pub use sweep_summary::{SweepPoint, sweep_table, write_sweep_outputs};
pub use trial_plan::{TrialSpec, canonical, plan_trials, run_trial, run_trials};
pub use trial_result::{CSV_HEADER, TrialResult};
