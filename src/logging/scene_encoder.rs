//! Turns frames, the arena and events into Foxglove messages (scene in metres, z up).

use crate::control::{FormationView, Slot};
use crate::logging::foxglove_types::*;
use crate::logging::frame::{Frame, RobotState};
use crate::mission::{EventKind, MissionEvent};
use crate::physics::ContactRecord;
use crate::world::{ObstacleShape, WorldSpec};

const CM: f64 = 0.01;
const ROBOT_HEIGHT_M: f64 = 0.04;
const RING_Z_M: f64 = 0.002;

fn rgba(r: f64, g: f64, b: f64, a: f64) -> Color {
    Color { r, g, b, a }
}

/// The color of a role: patrolling, leader, follower, target, captured target.
pub fn role_color(role: &str) -> Color {
    match role {
        "leader" => rgba(0.85, 0.1, 0.1, 1.0),
        "follower" => rgba(1.0, 0.6, 0.0, 1.0),
        "target" => rgba(0.1, 0.75, 0.2, 1.0),
        "captured target" => rgba(0.55, 0.2, 0.8, 1.0),
        _ => rgba(0.35, 0.5, 0.85, 1.0),
    }
}

/// Points of a circle about the origin: the same every frame for one radius.
fn circle_points(radius_cm: f64, z_m: f64) -> Vec<Vector3> {
    const SEGMENTS: usize = 32;
    (0..SEGMENTS)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / SEGMENTS as f64;
            Vector3::scene(radius_cm * a.cos() * CM, radius_cm * a.sin() * CM, z_m)
        })
        .collect()
}

/// A flat translucent disc (one primitive instead of a ring of points).
fn disc(cx_cm: f64, cy_cm: f64, radius_cm: f64, color: Color) -> CylinderPrimitive {
    let d = 2.0 * radius_cm * CM;
    CylinderPrimitive {
        pose: Pose::planar(cx_cm * CM, cy_cm * CM, 0.0005, 0.0),
        size: Vector3 {
            x: d,
            y: d,
            z: 0.001,
        },
        bottom_scale: 1.0,
        top_scale: 1.0,
        color,
    }
}

/// `/arena`: walls and obstacles, sent once with lifetime 0 (forever).
pub fn arena(spec: &WorldSpec) -> SceneUpdate {
    let arena = &spec.file.arena;
    let (w, h, t) = (arena.width_cm, arena.height_cm, arena.wall_thickness_cm);
    let wall_color = rgba(0.45, 0.45, 0.45, 1.0);
    let mut walls = SceneEntity::new(Time::ZERO, "walls".to_owned());
    for (x, y, sx, sy) in [
        (0.5 * w, -0.5 * t, w + 2.0 * t, t),
        (0.5 * w, h + 0.5 * t, w + 2.0 * t, t),
        (-0.5 * t, 0.5 * h, t, h + 2.0 * t),
        (w + 0.5 * t, 0.5 * h, t, h + 2.0 * t),
    ] {
        walls.cubes.push(BoxPrimitive {
            pose: Pose::planar(x * CM, y * CM, 0.05, 0.0),
            size: Vector3 {
                x: sx * CM,
                y: sy * CM,
                z: 0.1,
            },
            color: wall_color,
        });
    }
    let mut floor = SceneEntity::new(Time::ZERO, "floor".to_owned());
    floor.cubes.push(BoxPrimitive {
        pose: Pose::planar(0.5 * w * CM, 0.5 * h * CM, -0.001, 0.0),
        size: Vector3 {
            x: w * CM,
            y: h * CM,
            z: 0.002,
        },
        color: rgba(0.93, 0.93, 0.9, 1.0),
    });
    let mut obstacles = SceneEntity::new(Time::ZERO, "obstacles".to_owned());
    let obstacle_color = rgba(0.3, 0.3, 0.35, 1.0);
    for obstacle in &spec.file.obstacles {
        let yaw = obstacle.angle_deg.to_radians();
        let (x, y) = (obstacle.x_cm * CM, obstacle.y_cm * CM);
        match obstacle.shape {
            ObstacleShape::Box => obstacles.cubes.push(BoxPrimitive {
                pose: Pose::planar(x, y, 0.05, yaw),
                size: Vector3 {
                    x: 2.0 * obstacle.half_width_cm.unwrap_or(0.0) * CM,
                    y: 2.0 * obstacle.half_height_cm.unwrap_or(0.0) * CM,
                    z: 0.1,
                },
                color: obstacle_color,
            }),
            ObstacleShape::Disc => {
                let d = 2.0 * obstacle.radius_cm.unwrap_or(0.0) * CM;
                obstacles.cylinders.push(CylinderPrimitive {
                    pose: Pose::planar(x, y, 0.05, 0.0),
                    size: Vector3 { x: d, y: d, z: 0.1 },
                    bottom_scale: 1.0,
                    top_scale: 1.0,
                    color: obstacle_color,
                });
            }
            ObstacleShape::Polygon => {
                let points: Vec<Vector3> = obstacle
                    .points_cm
                    .iter()
                    .flatten()
                    .map(|[px, py]| Vector3 {
                        x: px * CM,
                        y: py * CM,
                        z: 0.1,
                    })
                    .collect();
                let indices: Vec<u32> = (1..points.len().saturating_sub(1) as u32)
                    .flat_map(|k| [0, k, k + 1])
                    .collect();
                obstacles.triangles.push(TriangleListPrimitive {
                    pose: Pose::planar(x, y, 0.0, yaw),
                    points,
                    color: obstacle_color,
                    colors: Vec::new(),
                    indices,
                });
            }
        }
    }
    SceneUpdate {
        deletions: Vec::new(),
        entities: vec![floor, walls, obstacles],
    }
}

/// One robot's entity, drawn in its own tf frame `robot_<id>` and locked to
/// it, so that its content changes only with its role (color and label).
pub fn robot_entity(time: Time, robot: &RobotState, radius_cm: f64) -> SceneEntity {
    let mut entity = SceneEntity::new(time, format!("robot_{}", robot.id));
    entity.frame_id = format!("robot_{}", robot.id);
    entity.frame_locked = true;
    let color = role_color(&robot.role);
    let diameter = 2.0 * radius_cm * CM;
    entity.cylinders.push(CylinderPrimitive {
        pose: Pose::planar(0.0, 0.0, 0.5 * ROBOT_HEIGHT_M, 0.0),
        size: Vector3::scene(diameter, diameter, ROBOT_HEIGHT_M),
        bottom_scale: 1.0,
        top_scale: 1.0,
        color,
    });
    let size = |factor: f64| round_to(factor * diameter, SCENE_STEP_M);
    entity.arrows.push(ArrowPrimitive {
        pose: Pose::planar(0.0, 0.0, ROBOT_HEIGHT_M + 0.005, 0.0),
        shaft_length: size(0.7),
        shaft_diameter: size(0.15),
        head_length: size(0.35),
        head_diameter: size(0.4),
        color: rgba(0.1, 0.1, 0.1, 1.0),
    });
    entity.texts.push(TextPrimitive {
        pose: Pose::planar(0.0, 0.0, ROBOT_HEIGHT_M + 0.06, 0.0),
        billboard: true,
        font_size: 12.0,
        scale_invariant: true,
        color: rgba(0.0, 0.0, 0.0, 1.0),
        text: format!("{} {} ({})", robot.kind, robot.id, robot.role),
    });
    entity.metadata = vec![
        KeyValuePair {
            key: "kind".to_owned(),
            value: robot.kind.to_string(),
        },
        KeyValuePair {
            key: "role".to_owned(),
            value: robot.role.to_string(),
        },
    ];
    entity
}

/// A slot of a formation: real slots small and green, virtual ones larger and grey.
pub fn slot_marker(slot: &Slot) -> BoxPrimitive {
    let (sx, sy) = (slot.position_cm.x, slot.position_cm.y);
    let (color, size) = if slot.is_virtual {
        (rgba(0.6, 0.6, 0.6, 0.35), 0.05)
    } else {
        (rgba(0.1, 0.7, 0.3, 0.9), 0.035)
    };
    BoxPrimitive {
        pose: Pose::planar(sx * CM, sy * CM, 0.01, 0.0),
        size: Vector3 {
            x: size,
            y: size,
            z: size,
        },
        color,
    }
}

/// How long a contact's marker stays in the 3D view, ns.
const CONTACT_MARKER_NS: u64 = 1_000_000_000;

/// `/contact_markers`: a disc where a contact started, redder the harder
/// the impact (full red at 60 cm/s), shown for a second.
pub fn contact_marker(id: usize, contact: &ContactRecord, time_ns: u64) -> SceneUpdate {
    let mut entity = SceneEntity::new(Time::from_ns(time_ns), format!("contact_{id}"));
    entity.lifetime = Time::from_ns(CONTACT_MARKER_NS);
    let hardness = (contact.impact_speed_cm_s / 60.0).clamp(0.0, 1.0);
    entity.spheres.push(BoxPrimitive {
        pose: Pose::planar(contact.point_cm.x * CM, contact.point_cm.y * CM, 0.03, 0.0),
        size: Vector3 {
            x: 0.025,
            y: 0.025,
            z: 0.025,
        },
        color: rgba(1.0, 0.85 * (1.0 - hardness), 0.0, 0.9),
    });
    entity.metadata = vec![KeyValuePair {
        key: "impact_speed_cm_s".to_owned(),
        value: format!("{:.2}", contact.impact_speed_cm_s),
    }];
    SceneUpdate {
        deletions: Vec::new(),
        entities: vec![entity],
    }
}

/// The link from a hunter to the slot it holds.
pub fn holder_link(holder: &RobotState, slot: &Slot) -> LinePrimitive {
    LinePrimitive {
        line_type: 0,
        pose: Pose::planar(0.0, 0.0, 0.0, 0.0),
        thickness: 0.003,
        scale_invariant: false,
        points: vec![
            Vector3::scene(
                f64::from(holder.x_cm) * CM,
                f64::from(holder.y_cm) * CM,
                0.02,
            ),
            Vector3::scene(slot.position_cm.x * CM, slot.position_cm.y * CM, 0.02),
        ],
        color: rgba(1.0, 0.6, 0.0, 0.9),
        colors: Vec::new(),
        indices: Vec::new(),
    }
}

/// The formation's slot circle, posed at its center. Its `points` (the same
/// for every formation of one radius) are [`formation_ring_points`].
pub fn formation_ring(view: &FormationView, points: Vec<Vector3>) -> LinePrimitive {
    LinePrimitive {
        line_type: 1,
        pose: Pose::planar(view.center_cm.x * CM, view.center_cm.y * CM, 0.0, 0.0),
        thickness: 0.004,
        scale_invariant: false,
        points,
        color: rgba(0.2, 0.2, 0.2, 0.8),
        colors: Vec::new(),
        indices: Vec::new(),
    }
}

pub fn formation_ring_points(view: &FormationView) -> Vec<Vector3> {
    circle_points(view.radius_cm, RING_Z_M)
}

/// The leader of `view`'s hunt, if one is logged.
pub fn formation_leader<'a>(frame: &'a Frame, view: &FormationView) -> Option<&'a RobotState> {
    frame
        .robots
        .iter()
        .find(|r| r.role == "leader" && r.target == Some(view.target))
}

/// A leader's detection radius and communication range, as flat discs.
pub fn leader_discs(frame: &Frame, leader: &RobotState) -> [CylinderPrimitive; 2] {
    let (x, y) = (f64::from(leader.x_cm), f64::from(leader.y_cm));
    [
        disc(x, y, frame.detection_radius_cm, rgba(0.85, 0.1, 0.1, 0.12)),
        disc(
            x,
            y,
            frame.communication_range_cm,
            rgba(0.85, 0.1, 0.1, 0.05),
        ),
    ]
}

/// A robot's `/tf` translation and rotation in `world`.
pub fn robot_transform(robot: &RobotState) -> (Vector3, Quaternion) {
    (
        Vector3::scene(f64::from(robot.x_cm) * CM, f64::from(robot.y_cm) * CM, 0.0),
        Quaternion::yaw(f64::from(robot.heading_rad)),
    )
}

/// The entity id of the formation around `target`.
pub fn formation_id(target: usize) -> String {
    format!("formation_{target}")
}

/// `/robots` built whole with serde: what [`FrameWriter`](super::frame_writer::FrameWriter) must reproduce.
#[cfg(test)]
pub fn robots(frame: &Frame) -> SceneUpdate {
    let time = Time::from_ns(frame.time_ns);
    SceneUpdate {
        deletions: Vec::new(),
        entities: frame
            .robots
            .iter()
            .zip(&frame.radii_cm)
            .map(|(r, radius)| robot_entity(time, r, *radius))
            .collect(),
    }
}

/// `/formation` built whole with serde: per leader its slot circle, real and
/// virtual slots, each holder's link to its slot, and the leader's r and R
/// rings; formations that ended are deleted. What the writer must reproduce.
#[cfg(test)]
pub fn formation(frame: &Frame, previous_ids: &mut Vec<String>) -> SceneUpdate {
    let time = Time::from_ns(frame.time_ns);
    let mut entities = Vec::new();
    for view in &frame.formations {
        let mut entity = SceneEntity::new(time, formation_id(view.target));
        entity
            .lines
            .push(formation_ring(view, formation_ring_points(view)));
        for (slot, holder) in &view.slots {
            entity.spheres.push(slot_marker(slot));
            if let Some(h) = holder.and_then(|h| frame.robots.get(h)) {
                entity.lines.push(holder_link(h, slot));
            }
        }
        if let Some(leader) = formation_leader(frame, view) {
            entity.cylinders.extend(leader_discs(frame, leader));
        }
        entity.metadata = vec![KeyValuePair {
            key: "location".to_owned(),
            value: view.location.name().to_owned(),
        }];
        entities.push(entity);
    }
    let ids: Vec<String> = entities.iter().map(|e| e.id.clone()).collect();
    let deletions = previous_ids
        .iter()
        .filter(|id| !ids.contains(id))
        .map(|id| SceneEntityDeletion {
            timestamp: time,
            deletion_type: 0,
            id: id.clone(),
        })
        .collect();
    *previous_ids = ids;
    SceneUpdate {
        deletions,
        entities,
    }
}

/// `/tf` built whole with serde: a frame `robot_<id>` per robot under `world`.
#[cfg(test)]
pub fn transforms(frame: &Frame) -> FrameTransforms {
    let time = Time::from_ns(frame.time_ns);
    FrameTransforms {
        transforms: frame
            .robots
            .iter()
            .map(|r| {
                let (translation, rotation) = robot_transform(r);
                FrameTransform {
                    timestamp: time,
                    parent_frame_id: "world".to_owned(),
                    child_frame_id: format!("robot_{}", r.id),
                    translation,
                    rotation,
                }
            })
            .collect(),
    }
}

/// `/events`: one Log per mission event.
pub fn event(event: &MissionEvent, time_ns: u64) -> Log {
    let level = match event.kind {
        EventKind::MessageDropped => 1,
        EventKind::EnergyExhausted => 3,
        EventKind::Fault => 3,
        _ => 2,
    };
    Log {
        timestamp: Time::from_ns(time_ns),
        level,
        message: event.text.clone(),
        name: event
            .robot
            .map_or_else(|| "corral".to_owned(), |r| format!("robot_{r}")),
        file: event.kind.name().to_owned(),
        line: 0,
    }
}
