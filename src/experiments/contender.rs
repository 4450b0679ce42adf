//! Comparisons from Rust with your own hunter controller next to the built-in algorithms: the same seeds, the same physics, the same table.

use crate::control::NamedFactory;
use crate::error::Result;
use crate::experiments::contender_order::ContenderOrder;
use crate::experiments::side_by_side::run_side_by_side;
use crate::experiments::trial_result::TrialResult;
use crate::simulation::Simulation;
use crate::world::{Algorithm, WorldSpec};

/// What drives the hunters in one arm of a comparison.
#[derive(Clone)]
pub enum Contender {
    /// One of corral's algorithms.
    BuiltIn(Algorithm),
    /// Your own controller (see [`SimulationBuilder`](crate::SimulationBuilder)).
    Custom(NamedFactory),
}

impl Contender {
    /// The name rows and tables give it.
    pub fn name(&self) -> String {
        match self {
            Self::BuiltIn(algorithm) => algorithm.name().to_owned(),
            Self::Custom(custom) => custom.name.clone(),
        }
    }

    fn simulation(&self, spec: &WorldSpec, seed: u64) -> Result<Simulation> {
        let builder = Simulation::builder(spec).seed(seed);
        match self {
            Self::BuiltIn(algorithm) => builder.algorithm(*algorithm).build(),
            Self::Custom(custom) => builder.hunter_factory(custom.clone()).build(),
        }
    }

    /// One trial on `seed`, run to its end (single-threaded and deterministic).
    pub fn run(&self, spec: &WorldSpec, seed: u64) -> Result<TrialResult> {
        let mut sim = self.simulation(spec, seed)?;
        let summary = sim.run_to_end(None);
        Ok(TrialResult::from_summary(&spec.name(), &summary))
    }
}

/// The order `contenders` are given in, for [`summarize`](super::summarize):
/// paired against `reference` (default: the first).
pub fn contender_order(
    contenders: &[Contender],
    reference: Option<&str>,
) -> Result<ContenderOrder> {
    let names: Vec<String> = contenders.iter().map(Contender::name).collect();
    ContenderOrder::new(&names, reference)
}

/// Run every contender on seeds `seed_base .. seed_base + trials` (the same
/// spawn for all in a trial) on `jobs` threads, one run per thread at a
/// time. Rows come seed-major, contenders in the order given, whatever
/// `jobs` is; pass them with [`contender_order`] to [`summarize`](super::summarize) and
/// [`table`](super::table) for the comparison `corral compare` prints.
pub fn run_contenders(
    spec: &WorldSpec,
    contenders: &[Contender],
    seed_base: u64,
    trials: usize,
    jobs: usize,
) -> Result<Vec<TrialResult>> {
    let plan: Vec<(&Contender, u64)> = (0..trials as u64)
        .flat_map(|k| contenders.iter().map(move |c| (c, seed_base + k)))
        .collect();
    run_side_by_side(jobs, &plan, |(contender, seed)| contender.run(spec, *seed))
}
