//! corral: a physics-based multi-robot encirclement simulator on rapier2d.
//!
//! Hunters patrol an arena, detect targets, and close an adaptive (or rigid)
//! formation around them; every robot is a rapier rigid body driven by a
//! force-limited differential drive. Modules follow the step's stages:
//! [`world`] loading, [`physics`] and actuation, [`sensing`], [`mission`]
//! logic, [`control`], [`metrics`], [`logging`] and [`experiments`].

pub mod control;
pub mod error;
pub mod experiments;
pub mod files;
pub mod logging;
pub mod math;
pub mod metrics;
pub mod mission;
pub mod physics;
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
