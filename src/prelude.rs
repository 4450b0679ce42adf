//! What a controller or an experiment written against corral needs, in one `use corral::prelude::*;`.

pub use crate::control::{Command, Controller, DecisionContext, MapKnowledge, Twist};
pub use crate::experiments::{
    ComparisonSummary, Contender, ContenderOrder, TrialResult, contender_order, run_contenders,
    summarize, table,
};
pub use crate::metrics::{Outcome, RunSummary};
pub use crate::mission::{Message, MessageBody};
pub use crate::nalgebra::{Point2, Vector2};
pub use crate::physics::RobotKind;
pub use crate::rand_chacha::ChaCha8Rng;
pub use crate::sensing::{Observation, PoseInWorld, SensedRobot, SensedSurface};
pub use crate::world::Algorithm;
pub use crate::{
    ControllerFactory, ControllerSetup, CorralError, NamedFactory, Result, Simulation,
    SimulationBuilder, WorldSpec,
};
