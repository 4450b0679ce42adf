//! Control: the controller trait, twists, tracking laws and the basic controllers.

mod controller;
mod patrol;
mod scripted;
pub mod tracking;
mod twist;

pub use controller::{Controller, DecisionContext, MapKnowledge};
pub use patrol::Patrol;
pub use scripted::Scripted;
pub use twist::{Command, Twist};
