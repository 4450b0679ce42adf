//! One contact between a robot and another robot, a wall or an obstacle: when, where, how hard.

use nalgebra::{Point2, Vector2};
use serde::{Deserialize, Serialize};

/// What a robot touched.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactParty {
    /// Another robot (index).
    Robot(usize),
    /// An arena wall.
    Wall,
    /// An obstacle.
    Obstacle,
}

impl ContactParty {
    /// Its name in logs and tables (`robot 3`, `wall`, `obstacle`).
    pub fn name(self) -> String {
        match self {
            ContactParty::Robot(i) => format!("robot {i}"),
            ContactParty::Wall => "the wall".to_owned(),
            ContactParty::Obstacle => "an obstacle".to_owned(),
        }
    }
}

/// A contact from its start to its end, measured from rapier's contact pairs.
///
/// For two robots, `robot` is the lower index. The impact speed is the
/// closing speed along the normal from the velocities just before the step
/// the contact started in; impulses are the solver's normal impulses summed
/// over the contact's steps.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactRecord {
    /// When it started, s.
    pub start_s: f64,
    /// `None` while the contact lasts.
    pub end_s: Option<f64>,
    /// The robot (index).
    pub robot: usize,
    /// What it touched.
    pub other: ContactParty,
    /// Where the bodies touch, world frame.
    pub point_cm: Point2<f64>,
    /// Unit normal from `robot` towards `other`, world frame.
    pub normal: Vector2<f64>,
    /// Closing speed along the normal when it started, cm/s.
    pub impact_speed_cm_s: f64,
    /// The largest normal force in one step of the contact, N.
    pub peak_force_n: f64,
    /// The normal impulse over the whole contact, N s.
    pub total_impulse_n_s: f64,
}

impl ContactRecord {
    /// How long the contact lasted (or has lasted by `now_s`).
    pub fn duration_s(&self, now_s: f64) -> f64 {
        self.end_s.unwrap_or(now_s) - self.start_s
    }

    /// True when robot `index` is one of the two parties.
    pub fn involves(&self, index: usize) -> bool {
        self.robot == index || self.other == ContactParty::Robot(index)
    }
}
