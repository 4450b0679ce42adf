//! Physics and actuation: the rapier scene, the differential drive and unit conversions.

mod collider_role;
mod contact_record;
mod contact_tracker;
mod diff_drive;
mod physics_scene;
mod robot_body;
mod robot_kind;
pub mod units;

pub use collider_role::ColliderRole;
pub use contact_record::{ContactParty, ContactRecord};
pub use contact_tracker::{CONTACT_REJOIN_S, CollisionCounts, ContactChanges, ContactTotals};
pub use diff_drive::{DiffDrive, DriveLimits, DriveStep, GripSolve, wheel_ground_speeds};
pub use physics_scene::{GripPolicy, PhysicsScene};
pub use robot_body::RobotBody;
pub use robot_kind::RobotKind;
