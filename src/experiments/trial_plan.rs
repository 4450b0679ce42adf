//! Planning and running a comparison's trials: which seeds and contenders, on how many threads, in canonical order.

use crate::error::Result;
use crate::experiments::contender::Contender;
use crate::experiments::contender_order::ContenderOrder;
use crate::experiments::shard::Shard;
use crate::experiments::side_by_side::run_side_by_side;
use crate::experiments::trial_result::TrialResult;
use crate::world::{Algorithm, WorldSpec};

/// One run to make.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TrialSpec {
    /// The hunters' algorithm.
    pub algorithm: Algorithm,
    /// The run's seed.
    pub seed: u64,
}

/// Every algorithm on each of `trials` seeds from `seed_base`, seed-major;
/// a shard keeps whole seeds, so both algorithms of a trial stay together.
pub fn plan_trials(
    algorithms: &[Algorithm],
    seed_base: u64,
    trials: usize,
    shard: Shard,
) -> Vec<TrialSpec> {
    (0..trials)
        .filter(|&k| shard.contains(k))
        .flat_map(|k| {
            algorithms.iter().map(move |&algorithm| TrialSpec {
                algorithm,
                seed: seed_base + k as u64,
            })
        })
        .collect()
}

/// Run one trial to its end (single-threaded and deterministic).
pub fn run_trial(spec: &WorldSpec, trial: TrialSpec) -> Result<TrialResult> {
    Contender::BuiltIn(trial.algorithm).run(spec, trial.seed)
}

/// Run `trials` on `jobs` threads (each run on one). The result order is the
/// plan's order whatever `jobs` is; `tick` is called as runs finish.
pub fn run_trials(
    spec: &WorldSpec,
    trials: &[TrialSpec],
    jobs: usize,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<TrialResult>> {
    run_side_by_side(jobs, trials, |&trial| {
        let result = run_trial(spec, trial);
        tick();
        result
    })
}

/// Rows in canonical order: by seed, then contender in the order given.
pub fn canonical(mut rows: Vec<TrialResult>, order: &ContenderOrder) -> Vec<TrialResult> {
    rows.sort_by(|a, b| {
        a.seed
            .cmp(&b.seed)
            .then_with(|| order.rank(&a.algorithm).cmp(&order.rank(&b.algorithm)))
            .then_with(|| a.algorithm.cmp(&b.algorithm))
    });
    rows
}
