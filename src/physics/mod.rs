//! Physics and actuation: the rapier scene, the differential drive and unit conversions.

mod collider_role;
mod contact_record;
mod contact_tracker;
mod diff_drive;
mod drive_limits;
mod impact_forecast;
mod physics_scene;
mod robot_body;
mod robot_kind;
mod scene_contacts;
pub mod units;
mod wheel_ground;

pub use collider_role::ColliderRole;
pub use contact_record::{ContactParty, ContactRecord};
pub use contact_tracker::{CONTACT_REJOIN_S, CollisionCounts, ContactChanges, ContactTotals};
pub use diff_drive::{DiffDrive, DriveStep, GripSolve};
pub use drive_limits::DriveLimits;
pub use impact_forecast::ImpactForecast;
pub use physics_scene::{GripPolicy, PhysicsScene};
pub use robot_body::RobotBody;
pub use robot_kind::RobotKind;
pub use wheel_ground::wheel_ground_speeds;
