//! The smallest pieces of a Foxglove scene that every drawing shares: units, colours, poses, entities and timestamps.

use foxglove::schemas::{Color, Point3, Pose, Quaternion, SceneEntity, Timestamp, Vector3};

use crate::logging::corral_messages::Role;
use crate::logging::frame::quantize;

/// Metres per centimetre: corral works in cm, Foxglove's scene in metres.
pub(crate) const CM: f64 = 0.01;
/// How tall a robot is drawn, m.
pub(crate) const ROBOT_HEIGHT_M: f64 = 0.04;

/// Log time (simulation ns) as a Foxglove timestamp.
pub fn timestamp(time_ns: u64) -> Timestamp {
    Timestamp::new(
        (time_ns / 1_000_000_000) as u32,
        (time_ns % 1_000_000_000) as u32,
    )
}

/// A colour from its red, green, blue and alpha, 0 to 1.
pub(crate) fn rgba(r: f64, g: f64, b: f64, a: f64) -> Option<Color> {
    Some(Color { r, g, b, a })
}

/// A vector in the scene, m.
pub(crate) fn vector(x: f64, y: f64, z: f64) -> Option<Vector3> {
    Some(Vector3 { x, y, z })
}

/// Rotation by `yaw_rad` about +z.
pub(crate) fn yaw(yaw_rad: f64) -> Quaternion {
    let half = 0.5 * yaw_rad;
    Quaternion {
        x: 0.0,
        y: 0.0,
        z: half.sin(),
        w: half.cos(),
    }
}

/// A pose in the plane, metres and radians.
pub(crate) fn planar(x_m: f64, y_m: f64, z_m: f64, yaw_rad: f64) -> Option<Pose> {
    Some(Pose {
        position: vector(x_m, y_m, z_m),
        orientation: Some(yaw(yaw_rad)),
    })
}

/// An empty entity `id` in the world frame at `time_ns`.
pub(crate) fn entity(time_ns: u64, id: String) -> SceneEntity {
    SceneEntity {
        timestamp: Some(timestamp(time_ns)),
        frame_id: "world".to_owned(),
        id,
        ..Default::default()
    }
}

/// The color of a role.
pub fn role_color(role: Role) -> Option<Color> {
    match role {
        Role::Leader => rgba(0.85, 0.1, 0.1, 1.0),
        Role::Follower => rgba(1.0, 0.6, 0.0, 1.0),
        Role::Free => rgba(0.1, 0.75, 0.2, 1.0),
        Role::Captured => rgba(0.55, 0.2, 0.8, 1.0),
        Role::Failed | Role::Exhausted => rgba(0.3, 0.3, 0.3, 1.0),
        Role::Patrolling => rgba(0.35, 0.5, 0.85, 1.0),
    }
}

/// Scene coordinates that change every frame are kept to 2^-16 m (15 µm),
/// so that they compress (see [`quantize`]).
pub(crate) fn scene(value_m: f64) -> f64 {
    quantize(value_m, 16)
}

/// A point in the plane (z from the primitive's pose), cm in, m out.
pub(crate) fn point(x_cm: f64, y_cm: f64) -> Point3 {
    Point3 {
        x: scene(x_cm * CM),
        y: scene(y_cm * CM),
        z: 0.0,
    }
}
