//! Physics and actuation: the rapier scene, the differential drive and unit conversions.

mod diff_drive;
mod physics_scene;
pub mod units;

pub use diff_drive::{DiffDrive, DriveLimits, DriveStep, wheel_ground_speeds};
pub use physics_scene::{ColliderRole, CollisionCounts, PhysicsScene, RobotBody, RobotKind};
