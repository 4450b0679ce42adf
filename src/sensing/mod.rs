//! Sensing: read-only observations of the physics state for each robot.

mod observation;
mod robot_states;
mod sensor;

pub use observation::{Observation, PoseInWorld, SensedRobot, SensedSurface};
pub use robot_states::{RobotState, RobotStates};
pub use sensor::Sensor;
