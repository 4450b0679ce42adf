//! Runs with your own controllers: a builder on [`Simulation`] that takes a controller factory for the hunters or the targets, on the same physics, sensing and radio as the built-in algorithms.
//!
//! ```no_run
//! use corral::control::{Command, Controller, DecisionContext};
//! use corral::sensing::Observation;
//! use corral::{Simulation, WorldSpec};
//!
//! struct StandStill;
//! impl Controller for StandStill {
//!     fn decide(&mut self, _: &Observation, _: &mut DecisionContext<'_>) -> Command {
//!         Command::STOP
//!     }
//! }
//!
//! let spec = WorldSpec::load(std::path::Path::new("worlds/paper.toml")).unwrap();
//! let mut sim = Simulation::builder(&spec)
//!     .seed(3)
//!     .hunter_controller("stand-still", |_setup| Box::new(StandStill))
//!     .build()
//!     .unwrap();
//! let summary = sim.run_to_end(None);
//! assert_eq!(summary.algorithm, "stand-still");
//! ```

use std::sync::Arc;

use crate::control::Controller;
pub use crate::control::{ControllerFactory, ControllerSetup, NamedFactory};
use crate::error::Result;
use crate::simulation::Simulation;
use crate::world::{Algorithm, WorldSpec};

/// Builds a [`Simulation`], optionally with your own controllers.
pub struct SimulationBuilder<'a> {
    spec: &'a WorldSpec,
    seed: Option<u64>,
    algorithm: Option<Algorithm>,
    hunters: Option<NamedFactory>,
    targets: Option<ControllerFactory>,
}

impl Simulation {
    /// A builder for a run of `spec`: `.seed(..)`, `.algorithm(..)`,
    /// `.hunter_controller(..)`, `.target_controller(..)`, then `.build()`.
    pub fn builder(spec: &WorldSpec) -> SimulationBuilder<'_> {
        SimulationBuilder {
            spec,
            seed: None,
            algorithm: None,
            hunters: None,
            targets: None,
        }
    }
}

impl<'a> SimulationBuilder<'a> {
    /// The run's seed (default: the world file's).
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = Some(seed);
        self
    }

    /// A built-in hunter algorithm (default: the world file's).
    pub fn algorithm(mut self, algorithm: Algorithm) -> Self {
        self.algorithm = Some(algorithm);
        self
    }

    /// Drive every hunter with controllers from `factory`, named `name` in
    /// summaries, comparison tables and logs.
    pub fn hunter_controller(
        mut self,
        name: &str,
        factory: impl Fn(&ControllerSetup<'_>) -> Box<dyn Controller> + Send + Sync + 'static,
    ) -> Self {
        self.hunters = Some(NamedFactory::new(name, factory));
        self
    }

    /// [`hunter_controller`](Self::hunter_controller) with a factory already shared.
    pub fn hunter_factory(mut self, hunters: NamedFactory) -> Self {
        self.hunters = Some(hunters);
        self
    }

    /// Drive every target with controllers from `factory` instead of the
    /// world's target policy.
    pub fn target_controller(
        mut self,
        factory: impl Fn(&ControllerSetup<'_>) -> Box<dyn Controller> + Send + Sync + 'static,
    ) -> Self {
        self.targets = Some(Arc::new(factory));
        self
    }

    /// Build the simulation, with the robots spawned and nothing stepped.
    pub fn build(self) -> Result<Simulation> {
        Simulation::build(
            self.spec,
            self.seed,
            self.algorithm,
            self.hunters.as_ref(),
            self.targets.as_ref(),
        )
    }
}
