//! Turns frames, the arena and events into Foxglove messages (the SDK's `foxglove.*` types; scene in metres, z up).

use foxglove::schemas::{
    ArrowPrimitive, CubePrimitive, CylinderPrimitive, Duration, FrameTransform, FrameTransforms,
    KeyValuePair, Log, Point3, Quaternion, SceneEntity, SceneUpdate, SpherePrimitive,
    TextPrimitive, TriangleListPrimitive, log,
};

use crate::logging::corral_messages::{Contact, Kind, RobotState};
use crate::logging::frame::{Frame, quantize};
use crate::logging::label_placement::{self, LabelBox};
use crate::logging::role_legend;
use crate::logging::scene_primitives::{
    CM, ROBOT_HEIGHT_M, entity, planar, rgba, role_color, timestamp, vector, yaw,
};
use crate::mission::{EventKind, MissionEvent};
use crate::world::{ObstacleShape, WorldSpec};

/// `/arena`: floor, walls, obstacles and the legend of role colours. Republished about once a second
/// (same entity ids, so each copy replaces the last) so that the scenery
/// is on screen again after a seek.
pub fn arena(spec: &WorldSpec, time_ns: u64) -> SceneUpdate {
    let arena = &spec.file.arena;
    let (w, h, t) = (arena.width_cm, arena.height_cm, arena.wall_thickness_cm);
    let wall_color = rgba(0.45, 0.45, 0.45, 1.0);
    let mut walls = entity(time_ns, "walls".to_owned());
    for (x, y, sx, sy) in [
        (0.5 * w, -0.5 * t, w + 2.0 * t, t),
        (0.5 * w, h + 0.5 * t, w + 2.0 * t, t),
        (-0.5 * t, 0.5 * h, t, h + 2.0 * t),
        (w + 0.5 * t, 0.5 * h, t, h + 2.0 * t),
    ] {
        walls.cubes.push(CubePrimitive {
            pose: planar(x * CM, y * CM, 0.05, 0.0),
            size: vector(sx * CM, sy * CM, 0.1),
            color: wall_color,
        });
    }
    let mut floor = entity(time_ns, "floor".to_owned());
    floor.cubes.push(CubePrimitive {
        pose: planar(0.5 * w * CM, 0.5 * h * CM, -0.001, 0.0),
        size: vector(w * CM, h * CM, 0.002),
        color: rgba(0.93, 0.93, 0.9, 1.0),
    });
    let mut obstacles = entity(time_ns, "obstacles".to_owned());
    let obstacle_color = rgba(0.3, 0.3, 0.35, 1.0);
    for obstacle in &spec.file.obstacles {
        let angle = obstacle.angle_deg.to_radians();
        let (x, y) = (obstacle.x_cm * CM, obstacle.y_cm * CM);
        match obstacle.shape {
            ObstacleShape::Box => obstacles.cubes.push(CubePrimitive {
                pose: planar(x, y, 0.05, angle),
                size: vector(
                    2.0 * obstacle.half_width_cm.unwrap_or(0.0) * CM,
                    2.0 * obstacle.half_height_cm.unwrap_or(0.0) * CM,
                    0.1,
                ),
                color: obstacle_color,
            }),
            ObstacleShape::Disc => {
                let d = 2.0 * obstacle.radius_cm.unwrap_or(0.0) * CM;
                obstacles.cylinders.push(CylinderPrimitive {
                    pose: planar(x, y, 0.05, 0.0),
                    size: vector(d, d, 0.1),
                    bottom_scale: 1.0,
                    top_scale: 1.0,
                    color: obstacle_color,
                });
            }
            ObstacleShape::Polygon => {
                let points: Vec<Point3> = obstacle
                    .points_cm
                    .iter()
                    .flatten()
                    .map(|[px, py]| Point3 {
                        x: px * CM,
                        y: py * CM,
                        z: 0.1,
                    })
                    .collect();
                let indices: Vec<u32> = (1..points.len().saturating_sub(1) as u32)
                    .flat_map(|k| [0, k, k + 1])
                    .collect();
                obstacles.triangles.push(TriangleListPrimitive {
                    pose: planar(x, y, 0.0, angle),
                    points,
                    color: obstacle_color,
                    colors: Vec::new(),
                    indices,
                });
            }
        }
    }
    let legend = role_legend::role_legend(time_ns, w, t);
    SceneUpdate {
        deletions: Vec::new(),
        entities: vec![floor, walls, obstacles, legend],
    }
}

/// The smallest radius a robot is drawn with in an arena `width_cm` wide:
/// 1/250 of the width, about 5 px across at the fitted camera. The paper's
/// robots (5 cm in 600 cm) are drawn at their size; in a 60 m swarm arena
/// they are drawn 48 cm wide, so that their colours can be told apart.
/// Only the drawing grows: physics and `/robot_states` keep the true size.
pub fn min_drawn_radius_cm(width_cm: f64) -> f64 {
    width_cm / 250.0
}

/// Centimetres per screen pixel at the layout's fitted camera in an arena
/// `width_cm` wide: the width spans about 625 px with the 3D settings
/// sidebar open (about 1 cm per pixel in the paper's arena, 10 cm in the
/// 60 m swarm arena). Drawings finer than a pixel are left out.
pub fn fitted_cm_per_px(width_cm: f64) -> f64 {
    width_cm / 625.0
}

/// The tf frame a robot is drawn in.
pub fn robot_frame(id: u32) -> String {
    format!("robot_{id}")
}

/// One robot's entity, drawn in its own tf frame and locked to it, so that
/// it changes only with the robot's role (color): a body and a heading arrow.
pub fn robot_entity(time_ns: u64, robot: &RobotState, radius_cm: f64) -> SceneEntity {
    let mut entity = entity(time_ns, robot_frame(robot.id));
    entity.frame_id = robot_frame(robot.id);
    entity.frame_locked = true;
    let diameter = 2.0 * radius_cm * CM;
    entity.cylinders.push(CylinderPrimitive {
        pose: planar(0.0, 0.0, 0.5 * ROBOT_HEIGHT_M, 0.0),
        size: vector(diameter, diameter, ROBOT_HEIGHT_M),
        bottom_scale: 1.0,
        top_scale: 1.0,
        color: role_color(robot.role),
    });
    entity.arrows.push(ArrowPrimitive {
        pose: planar(0.0, 0.0, ROBOT_HEIGHT_M + 0.005, 0.0),
        shaft_length: 0.7 * diameter,
        shaft_diameter: 0.15 * diameter,
        head_length: 0.35 * diameter,
        head_diameter: 0.4 * diameter,
        color: rgba(0.1, 0.1, 0.1, 1.0),
    });
    entity.metadata = vec![
        KeyValuePair {
            key: "kind".to_owned(),
            value: match robot.kind {
                Kind::Hunter => "hunter",
                Kind::Target => "target",
            }
            .to_owned(),
        },
        KeyValuePair {
            key: "role".to_owned(),
            value: robot.role.name().to_owned(),
        },
    ];
    entity
}

/// The entity id of a robot's label, and the tf frame it rides on
/// (`label_<id>`, under `world`, moved every frame to where the label is
/// placed).
pub fn label_id(id: u32) -> String {
    format!("label_{id}")
}

/// Height of the robots' labels, m: above the walls and obstacles (0.1 m)
/// and every body, which hid them at the bodies' own height (a robot by a
/// wall showed only "H", labels sat half under their neighbours).
const LABEL_Z_M: f64 = 0.12;

/// A robot's label text: "H3", "T10".
pub fn label_text(robot: &RobotState) -> String {
    let letter = match robot.kind {
        Kind::Hunter => 'H',
        Kind::Target => 'T',
    };
    format!("{letter}{}", robot.id)
}

/// Every robot's label on `/labels`, each locked to its `label_<id>` tf
/// frame, which [`transforms`] puts where
/// [`place_labels`](crate::logging::label_placement::place_labels) placed
/// it: beside its body, inside the arena, clear of every body and label. As
/// tall as `font_cm`. Labels are a topic of their own so that a view can
/// switch them off (the 3D panel's topic list), as the swarm layout does.
pub fn robot_labels(time_ns: u64, robots: &[RobotState], font_cm: f64) -> SceneUpdate {
    let entities = robots
        .iter()
        .map(|robot| {
            let mut entity = entity(time_ns, label_id(robot.id));
            entity.frame_id = label_id(robot.id);
            entity.frame_locked = true;
            // Text in metres (not scale invariant), so it keeps its
            // distance from the body at every zoom.
            entity.texts.push(TextPrimitive {
                pose: planar(0.0, 0.0, LABEL_Z_M, 0.0),
                billboard: true,
                font_size: font_cm * CM,
                scale_invariant: false,
                color: rgba(0.1, 0.1, 0.1, 1.0),
                text: label_text(robot),
            });
            entity
        })
        .collect();
    SceneUpdate {
        deletions: Vec::new(),
        entities,
    }
}

/// Where each robot's label goes this frame (see
/// [`place_labels`](crate::logging::label_placement::place_labels)), for
/// labels `font_cm` tall beside bodies of `radii_cm`.
pub fn label_places(frame: &Frame, radii_cm: &[f64], font_cm: f64) -> Vec<LabelBox> {
    let robots = &frame.states.robots;
    let chars: Vec<usize> = robots
        .iter()
        .map(|r| label_text(r).chars().count())
        .collect();
    label_placement::place_labels(robots, radii_cm, &chars, font_cm, frame.arena_cm)
}

/// How long a contact's marker stays in the 3D view, ns.
pub const CONTACT_MARKER_NS: u64 = 1_000_000_000;

/// `/contact_markers`: a ball per contact that started in the last
/// [`CONTACT_MARKER_NS`] (`recent`: start time ns and contact), where it
/// started, redder the harder the impact (full red at 60 cm/s), as wide as
/// a robot and drawn above the robots, each shown until a second after its
/// start. Every message carries all of them, so a seek shows them all.
pub fn contact_markers(recent: &[(u64, Contact)], diameter_m: f64) -> SceneUpdate {
    let entities = recent
        .iter()
        .map(|(start_ns, contact)| {
            let mut entity = entity(*start_ns, format!("contact_{}", contact.id));
            entity.lifetime = Some(Duration::new(
                (CONTACT_MARKER_NS / 1_000_000_000) as i32,
                (CONTACT_MARKER_NS % 1_000_000_000) as u32,
            ));
            let hardness = (contact.impact_speed_cm_s / 60.0).clamp(0.0, 1.0);
            entity.spheres.push(SpherePrimitive {
                pose: planar(
                    contact.x_cm * CM,
                    contact.y_cm * CM,
                    ROBOT_HEIGHT_M + 0.5 * diameter_m,
                    0.0,
                ),
                size: vector(diameter_m, diameter_m, diameter_m),
                color: rgba(1.0, 0.85 * (1.0 - hardness), 0.0, 0.75),
            });
            entity.metadata = vec![KeyValuePair {
                key: "impact_speed_cm_s".to_owned(),
                value: format!("{:.2}", contact.impact_speed_cm_s),
            }];
            entity
        })
        .collect();
    SceneUpdate {
        deletions: Vec::new(),
        entities,
    }
}

/// `/tf` translations are drawn, not replayed (exact poses are on
/// `/robot_states`): kept to 2^-16 m (15 µm), rotations to 2^-20.
const TF_TRANSLATION_BITS: i32 = 16;
const TF_ROTATION_BITS: i32 = 20;

/// `/tf`: a frame `robot_<id>` per robot under `world`, in metres, and a
/// frame `label_<id>` per robot (`label_frame_ids`), unrotated, at its
/// label's place (`label_places`).
pub fn transforms(
    frame: &Frame,
    frame_ids: &[String],
    label_frame_ids: &[String],
    label_places: &[LabelBox],
) -> FrameTransforms {
    let stamp = timestamp(frame.time_ns);
    let translation = |x_cm: f64, y_cm: f64| {
        vector(
            quantize(x_cm * CM, TF_TRANSLATION_BITS),
            quantize(y_cm * CM, TF_TRANSLATION_BITS),
            0.0,
        )
    };
    let robots = frame
        .states
        .robots
        .iter()
        .zip(frame_ids)
        .map(|(robot, child)| FrameTransform {
            timestamp: Some(stamp),
            parent_frame_id: "world".to_owned(),
            child_frame_id: child.clone(),
            translation: translation(f64::from(robot.x_cm), f64::from(robot.y_cm)),
            rotation: Some({
                let q = yaw(f64::from(robot.heading_rad));
                Quaternion {
                    z: quantize(q.z, TF_ROTATION_BITS),
                    w: quantize(q.w, TF_ROTATION_BITS),
                    ..q
                }
            }),
        });
    let labels = label_frame_ids
        .iter()
        .zip(label_places)
        .map(|(child, place)| FrameTransform {
            timestamp: Some(stamp),
            parent_frame_id: "world".to_owned(),
            child_frame_id: child.clone(),
            translation: translation(place.x_cm, place.y_cm),
            rotation: Some(yaw(0.0)),
        });
    FrameTransforms {
        transforms: robots.chain(labels).collect(),
    }
}

/// How much an event matters in the Log panel: lost messages, exhausted
/// energy and injected faults are warnings; the hunt's progress is info.
pub fn event_level(kind: EventKind) -> log::Level {
    match kind {
        EventKind::MessageDropped | EventKind::EnergyExhausted | EventKind::Fault => {
            log::Level::Warning
        }
        _ => log::Level::Info,
    }
}

/// `/events`: one Log per mission event.
pub fn event(event: &MissionEvent, time_ns: u64) -> Log {
    Log {
        timestamp: Some(timestamp(time_ns)),
        level: event_level(event.kind) as i32,
        message: event.text.clone(),
        name: event
            .robot
            .map_or_else(|| "corral".to_owned(), |r| format!("robot_{r}")),
        file: event.kind.name().to_owned(),
        line: 0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_are_drawn_above_every_wall_obstacle_and_body() {
        // At the bodies' own height a wall hid the label of a robot beside
        // it ("H" of "H3" showed) and neighbours covered each other's.
        let spec = WorldSpec::load(std::path::Path::new("worlds/obstacles.toml")).unwrap();
        let scenery = arena(&spec, 0);
        let tops = scenery.entities.iter().flat_map(|e| {
            let cubes = e.cubes.iter().map(|c| (c.pose.as_ref(), c.size.as_ref()));
            let cylinders = e
                .cylinders
                .iter()
                .map(|c| (c.pose.as_ref(), c.size.as_ref()));
            cubes.chain(cylinders).map(|(pose, size)| {
                pose.and_then(|p| p.position.as_ref()).map_or(0.0, |p| p.z)
                    + 0.5 * size.map_or(0.0, |s| s.z)
            })
        });
        let highest = tops.fold(ROBOT_HEIGHT_M, f64::max);
        assert!(highest >= 0.1 - 1e-9, "{highest}");
        assert!(
            LABEL_Z_M > highest,
            "labels at {LABEL_Z_M} m, scenery up to {highest} m"
        );
    }
}
