//! corral: a physics-based multi-robot encirclement simulator on rapier2d.
//!
//! Hunters patrol an arena, detect targets, and close an adaptive (or rigid)
//! formation around them; every robot is a rapier rigid body driven by a
//! force-limited differential drive. Modules follow the step's stages:
//! [`world`] loading, [`physics`] and actuation, [`sensing`], [`mission`]
//! logic, [`control`], [`metrics`], [`logging`] and [`experiments`].
//!
//! # Quick start
//!
//! Load a world, run it to its end, and read how it went:
//!
//! ```
//! use corral::{Simulation, WorldSpec};
//!
//! let spec = WorldSpec::load(std::path::Path::new("worlds/paper.toml"))?;
//! let mut sim = Simulation::builder(&spec).seed(3).build()?;
//! let summary = sim.run_to_end(None);
//! assert_eq!(summary.outcome.name(), "captured");
//! println!("captured at {:.2} s", summary.capture_time_s.unwrap());
//! # Ok::<(), corral::CorralError>(())
//! ```
//!
//! [`prelude`] holds what a controller or an experiment needs. Your own
//! hunters implement [`control::Controller`] and go in through
//! [`SimulationBuilder::hunter_factory`]; `docs/controllers.md` has a
//! complete one (it is compiled and run as a doctest), and
//! [`experiments::run_contenders`] compares it with the built-ins.

#![warn(missing_docs)]

pub mod commit_stamp;
pub mod control;
pub mod error;
pub mod experiments;
pub mod files;
pub mod logging;
pub mod math;
pub mod metrics;
pub mod mission;
pub mod physics;
pub mod prelude;
pub mod provenance;
pub mod sensing;
pub mod simulation;
pub mod simulation_builder;
pub mod world;

pub use error::{CorralError, Result};
/// The vector and point types of corral's API (positions in cm, world frame).
pub use nalgebra;
/// The run's RNG, as [`control::DecisionContext`] hands it to controllers.
pub use rand_chacha;
pub use simulation::Simulation;
pub use simulation_builder::{ControllerFactory, ControllerSetup, NamedFactory, SimulationBuilder};
pub use world::WorldSpec;

/// `docs/controllers.md`, whose code is compiled and run with the doctests.
#[cfg(doctest)]
#[doc = include_str!("../docs/controllers.md")]
pub struct ControllersGuide;
