//! Sensing: read-only observations of the physics state for each robot.

mod observation;
mod sensor;

pub use observation::{Observation, PoseInWorld, SensedRobot, SensedSurface};
pub use sensor::Sensor;
