//! Controller factories: what a factory knows about the robot it builds for, and a named hunter factory, shared by the run's construction and the builder.

use std::sync::Arc;

use crate::control::{Controller, MapKnowledge};
use crate::physics::RobotKind;
use crate::world::WorldSpec;

/// What a factory knows about the robot it builds a controller for.
pub struct ControllerSetup<'a> {
    /// The robot's index (hunters first, then targets).
    pub index: usize,
    /// Hunter or target.
    pub kind: RobotKind,
    /// The world being run.
    pub spec: &'a WorldSpec,
    /// What the robot knows of the map and of its own limits.
    pub map: &'a MapKnowledge,
}

/// Builds one robot's controller. Called once per robot, in index order,
/// when the simulation is built (after the spawn has been drawn from the
/// run's RNG stream).
pub type ControllerFactory = Arc<dyn Fn(&ControllerSetup<'_>) -> Box<dyn Controller> + Send + Sync>;

/// A hunter factory and the name summaries, tables and logs give it.
#[derive(Clone)]
pub struct NamedFactory {
    /// The name rows, tables and logs give these controllers.
    pub name: String,
    /// Builds one controller per robot.
    pub factory: ControllerFactory,
}

impl NamedFactory {
    /// `factory`'s controllers, called `name` in rows, tables and logs.
    pub fn new(
        name: &str,
        factory: impl Fn(&ControllerSetup<'_>) -> Box<dyn Controller> + Send + Sync + 'static,
    ) -> Self {
        Self {
            name: name.to_owned(),
            factory: Arc::new(factory),
        }
    }
}
