//! How a swarm's robots are drawn: every robot as one point of a point cloud, in its role's colour, a fixed size on screen.
//!
//! A world of more than [`POINT_DRAWN_ROBOTS_ABOVE`] robots logs
//! `/robot_points` (one `foxglove.PointCloud` per frame, in `world`)
//! instead of a tf frame, a body entity and a label per robot. In the 1,000-
//! hunter swarm those were 1,101 frames in the Transforms tree and 2,200
//! entities for the 3D panel to build and place at every seek; a point
//! cloud is one buffer the panel draws in one call, 16 bytes per robot.
//! At the fitted camera a swarm robot is a fraction of a pixel wide, so
//! the points are drawn [`ROBOT_POINT_PX`] wide whatever the zoom (the
//! layout sets it), and their colours can be told apart. Exact poses stay
//! on `/robot_states`.

use foxglove::schemas::{PackedElementField, PointCloud, packed_element_field::NumericType};

use crate::logging::corral_messages::RobotState;
use crate::logging::scene_primitives::{CM, ROBOT_HEIGHT_M, planar, role_color, timestamp};

/// Worlds with more robots than this draw them as points.
pub const POINT_DRAWN_ROBOTS_ABOVE: usize = 100;

/// How wide a point-drawn robot is on screen, px.
pub const ROBOT_POINT_PX: f64 = 6.0;

/// Bytes per point: x, y, z as f32, then the colour packed as a u32
/// `0xAARRGGBB` in a field named `rgba` (the point-cloud convention of
/// rviz and PCL, which Foxglove picks by itself).
const POINT_STRIDE: u32 = 16;

/// Whether a world of `robot_count` robots draws them as points.
pub fn drawn_as_points(robot_count: usize) -> bool {
    robot_count > POINT_DRAWN_ROBOTS_ABOVE
}

fn field(name: &str, offset: u32, numeric: NumericType) -> PackedElementField {
    PackedElementField {
        name: name.to_owned(),
        offset,
        r#type: numeric as i32,
    }
}

/// `/robot_points` at `time_ns`: one point per robot, in index order, at
/// its position (m, `world`) in its role's colour.
pub fn robot_points(time_ns: u64, robots: &[RobotState]) -> PointCloud {
    let mut data = Vec::with_capacity(robots.len() * POINT_STRIDE as usize);
    for robot in robots {
        let color = role_color(robot.role).expect("every role has a colour");
        for metres in [
            f64::from(robot.x_cm) * CM,
            f64::from(robot.y_cm) * CM,
            ROBOT_HEIGHT_M,
        ] {
            data.extend_from_slice(&(metres as f32).to_le_bytes());
        }
        let byte = |channel: f64| u32::from((channel * 255.0).round() as u8);
        let packed = byte(color.a) << 24 | byte(color.r) << 16 | byte(color.g) << 8 | byte(color.b);
        data.extend_from_slice(&packed.to_le_bytes());
    }
    PointCloud {
        timestamp: Some(timestamp(time_ns)),
        frame_id: "world".to_owned(),
        pose: planar(0.0, 0.0, 0.0, 0.0),
        point_stride: POINT_STRIDE,
        fields: vec![
            field("x", 0, NumericType::Float32),
            field("y", 4, NumericType::Float32),
            field("z", 8, NumericType::Float32),
            field("rgba", 12, NumericType::Uint32),
        ],
        data: data.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logging::corral_messages::Role;

    fn robot(id: u32, role: Role, x_cm: f32, y_cm: f32) -> RobotState {
        RobotState::resting_hunter(id, role, x_cm, y_cm)
    }

    #[test]
    fn each_robot_is_a_point_at_its_position_in_its_role_colour() {
        let robots = [
            robot(0, Role::Leader, 150.0, -20.0),
            robot(1, Role::Patrolling, 3000.0, 2799.5),
        ];
        let cloud = robot_points(7, &robots);
        assert_eq!(cloud.data.len(), 2 * POINT_STRIDE as usize);
        for (k, robot) in robots.iter().enumerate() {
            let point = &cloud.data[k * 16..(k + 1) * 16];
            let f = |at: usize| f32::from_le_bytes(point[at..at + 4].try_into().unwrap());
            assert!((f(0) - robot.x_cm / 100.0).abs() < 1e-5, "{}", f(0));
            assert!((f(4) - robot.y_cm / 100.0).abs() < 1e-5, "{}", f(4));
            assert!((f(8) - ROBOT_HEIGHT_M as f32).abs() < 1e-6);
            let color = role_color(robot.role).unwrap();
            let packed = u32::from_le_bytes(point[12..16].try_into().unwrap());
            let byte = |shift: u32| ((packed >> shift) & 0xff) as f64 / 255.0;
            for (got, want) in [
                (byte(16), color.r),
                (byte(8), color.g),
                (byte(0), color.b),
                (byte(24), color.a),
            ] {
                assert!((got - want).abs() <= 0.5 / 255.0, "{got} against {want}");
            }
        }
        assert_ne!(
            cloud.data[12..16],
            cloud.data[28..32],
            "two roles, two colours"
        );
    }

    #[test]
    fn only_swarms_are_drawn_as_points() {
        assert!(!drawn_as_points(11));
        assert!(!drawn_as_points(POINT_DRAWN_ROBOTS_ABOVE));
        assert!(drawn_as_points(1_100));
    }
}
