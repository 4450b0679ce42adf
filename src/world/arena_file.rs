//! `[arena]` and `[[obstacles]]`: the platform, its walls and what stands on it.

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
/// `[arena]`: the platform and its walls.
pub struct ArenaFile {
    /// Platform width, cm.
    pub width_cm: f64,
    /// Platform height, cm.
    pub height_cm: f64,
    /// Thickness of the four boundary walls, outside the arena.
    pub wall_thickness_cm: f64,
    /// The walls' bounciness (0 = plastic, 1 = elastic). A contact bounces
    /// with the mean of its two surfaces' restitutions and rubs with the
    /// mean of their frictions (rapier's `Average` combine rule): a robot
    /// of restitution 0.3 against a wall of 0.3 bounces with 0.3.
    pub restitution: f64,
    /// The walls' Coulomb friction coefficient against a robot's body.
    pub friction: f64,
}

impl Default for ArenaFile {
    fn default() -> Self {
        Self {
            width_cm: 600.0,
            height_cm: 280.0,
            wall_thickness_cm: 20.0,
            restitution: WALL_RESTITUTION,
            friction: WALL_FRICTION,
        }
    }
}

/// Default restitution of walls and obstacles: that of a robot, so a robot
/// bounces off a wall as it is configured to.
pub const WALL_RESTITUTION: f64 = 0.3;
/// Default friction of walls and obstacles against a robot's body.
pub const WALL_FRICTION: f64 = 0.3;

/// A fixed obstacle. `shape` selects which of the size keys apply.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleFile {
    /// Box, disc or polygon.
    pub shape: ObstacleShape,
    /// Centre of the obstacle (its local origin for polygons).
    pub x_cm: f64,
    /// Centre y, cm.
    pub y_cm: f64,
    #[serde(default)]
    /// Rotation, degrees.
    pub angle_deg: f64,
    /// box: half extents.
    pub half_width_cm: Option<f64>,
    /// Half height of a box, cm.
    pub half_height_cm: Option<f64>,
    /// disc: radius.
    pub radius_cm: Option<f64>,
    /// polygon: vertices in the obstacle's frame, convex, counter-clockwise or not.
    #[serde(default, deserialize_with = "crate::world::exact_array::points")]
    pub points_cm: Option<Vec<[f64; 2]>>,
    /// Bounciness (default: the arena's walls', `arena.restitution`).
    pub restitution: Option<f64>,
    /// Friction against a robot's body (default: `arena.friction`).
    pub friction: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
/// An obstacle's shape.
pub enum ObstacleShape {
    /// A box (`half_width_cm`, `half_height_cm`).
    Box,
    /// A disc (`radius_cm`).
    Disc,
    /// A convex polygon (`points_cm`).
    Polygon,
}
