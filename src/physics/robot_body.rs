//! One robot's handles into rapier's sets, and its drive.

use rapier2d::prelude::*;

use crate::physics::diff_drive::DiffDrive;
use crate::physics::robot_kind::RobotKind;

/// One robot's handles into the rapier sets, and its drive.
#[derive(Debug, Clone)]
pub struct RobotBody {
    /// Hunter or target.
    pub kind: RobotKind,
    /// Its rigid body in rapier's set.
    pub body: RigidBodyHandle,
    /// Its disc collider.
    pub collider: ColliderHandle,
    /// The tyres' sideways grip on the floor (see [`PhysicsScene::build`](crate::physics::PhysicsScene::build)),
    /// as a joint in rapier's set while it is in the solver.
    pub grip: Option<ImpulseJointHandle>,
    /// The grip joint's settings, to put it in the solver again: boxed, so
    /// the robot's entry (read for every robot every step by the drive and
    /// the measure stage) is 112 bytes instead of 304.
    pub grip_joint: Box<GenericJoint>,
    /// Its differential drive.
    pub drive: DiffDrive,
}

impl RobotBody {
    /// Whether the grip joint is in rapier's solver (only while the robot
    /// touches something; otherwise the drive applies the grip itself).
    pub fn grip_in_solver(&self) -> bool {
        self.grip.is_some()
    }
}
