//! Physics and actuation: the rapier scene, the differential drive and unit conversions.

mod contact_record;
mod contact_tracker;
mod diff_drive;
mod physics_scene;
pub mod units;

pub use contact_record::{ContactParty, ContactRecord};
pub use contact_tracker::{CONTACT_REJOIN_S, CollisionCounts, ContactChanges, ContactTotals};
pub use diff_drive::{DiffDrive, DriveLimits, DriveStep, GripSolve, wheel_ground_speeds};
pub use physics_scene::{ColliderRole, GripPolicy, PhysicsScene, RobotBody, RobotKind};
