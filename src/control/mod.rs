//! Control: the controller trait, tracking laws, patrol, the hunt over two formation strategies, and the target's escapes (wall-aware, and the paper's).

mod adaptive_formation;
mod controller;
mod controller_factory;
mod escape;
mod formation;
pub mod formation_control;
mod formation_view;
mod hunter;
mod patrol;
pub mod prediction;
mod rigid_formation;
mod scripted;
pub mod tracking;
mod twist;
mod wall_aware_escape;

pub use adaptive_formation::AdaptiveFormation;
pub use controller::{Controller, DecisionContext, HuntStatus, MapKnowledge};
pub use controller_factory::{ControllerFactory, ControllerSetup, NamedFactory};
pub use escape::Escape;
pub use formation::{Formation, FormationLayout, Slot};
pub use formation_view::FormationView;
pub use hunter::{HuntSettings, Hunter};
pub use patrol::Patrol;
pub use rigid_formation::RigidFormation;
pub use scripted::Scripted;
pub use twist::{Command, Twist};
pub use wall_aware_escape::WallAwareEscape;
