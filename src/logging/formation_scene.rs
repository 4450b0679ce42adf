//! `/formation`: each leader's slot circle, real and virtual slots, holders' links and its sensing and radio ranges, drawn at a legible size at any zoom.

use foxglove::schemas::{
    CubePrimitive, KeyValuePair, LinePrimitive, Point3, SceneEntity, SceneEntityDeletion,
    SceneUpdate, line_primitive, scene_entity_deletion,
};

use crate::control::{FormationView, Slot};
use crate::logging::arena_disc::{ArenaDisc, arena_disc};
use crate::logging::corral_messages::{RobotState, Role};
use crate::logging::frame::Frame;
use crate::logging::scene_primitives::{CM, entity, planar, point, rgba, scene, timestamp, vector};

const RING_Z_M: f64 = 0.002;

/// The smaller slot marker's size, m.
const REAL_SLOT_M: f64 = 0.035;

/// A slot of a formation: real slots small and green, virtual ones larger and grey.
fn slot_marker(slot: &Slot) -> CubePrimitive {
    let (color, size) = if slot.is_virtual {
        (rgba(0.6, 0.6, 0.6, 0.35), 0.05)
    } else {
        (rgba(0.1, 0.7, 0.3, 0.9), REAL_SLOT_M)
    };
    CubePrimitive {
        pose: planar(
            scene(slot.position_cm.x * CM),
            scene(slot.position_cm.y * CM),
            0.01,
            0.0,
        ),
        size: vector(size, size, size),
        color,
    }
}

/// Points of a closed circle about the origin: a segment per 4 px of its
/// circumference at `cm_per_px`, 8 to 32 of them.
fn circle_points(radius_cm: f64, cm_per_px: f64) -> Vec<Point3> {
    let circumference_px = std::f64::consts::TAU * radius_cm / cm_per_px;
    let segments = ((circumference_px / 4.0).round() as usize).clamp(8, 32);
    (0..=segments)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / segments as f64;
            point(radius_cm * a.cos(), radius_cm * a.sin())
        })
        .collect()
}

/// Line widths in screen pixels (scale invariant), so that the formation
/// circle and the slot links stay visible at any zoom.
const RING_PX: f64 = 2.0;
const LINK_PX: f64 = 1.5;

/// The entity id of the formation around `target`.
pub fn formation_id(target: usize) -> String {
    format!("formation_{target}")
}

/// `/formation`: per leader its slot circle, real and virtual slots, each
/// holder's link to its slot, and the leader's detection radius and
/// communication range. Formations shown before and gone now are deleted
/// (`shown` holds the targets shown last time and is updated). Circles get
/// as many segments as they are drawn wide at `cm_per_px`, and slot
/// markers smaller than a pixel are left out (the links still end at the
/// held slots).
pub fn formation(frame: &Frame, shown: &mut Vec<usize>, cm_per_px: f64) -> SceneUpdate {
    let time_ns = frame.time_ns;
    let robots = &frame.states.robots;
    // Each target's leader, in one pass over the robots.
    let mut leaders: Vec<Option<&RobotState>> = vec![None; robots.len()];
    for robot in robots.iter().filter(|r| r.role == Role::Leader) {
        if let Some(target) = robot
            .target
            .map(|t| t as usize)
            .filter(|&t| t < robots.len())
            && leaders[target].is_none()
        {
            leaders[target] = Some(robot);
        }
    }
    let mut entities = Vec::with_capacity(frame.formations.len());
    for view in &frame.formations {
        let leader = leaders.get(view.target).copied().flatten();
        entities.push(formation_entity(frame, view, time_ns, leader, cm_per_px));
    }
    let deletions = shown
        .iter()
        .filter(|target| frame.formations.iter().all(|v| v.target != **target))
        .map(|&target| SceneEntityDeletion {
            timestamp: Some(timestamp(time_ns)),
            r#type: scene_entity_deletion::Type::MatchingId as i32,
            id: formation_id(target),
        })
        .collect();
    shown.clear();
    shown.extend(frame.formations.iter().map(|v| v.target));
    SceneUpdate {
        deletions,
        entities,
    }
}

fn formation_entity(
    frame: &Frame,
    view: &FormationView,
    time_ns: u64,
    leader: Option<&RobotState>,
    cm_per_px: f64,
) -> SceneEntity {
    let robots = &frame.states.robots;
    let mut entity = entity(time_ns, formation_id(view.target));
    let center = (scene(view.center_cm.x * CM), scene(view.center_cm.y * CM));
    entity.lines.push(LinePrimitive {
        r#type: line_primitive::Type::LineStrip as i32,
        pose: planar(center.0, center.1, RING_Z_M, 0.0),
        thickness: RING_PX,
        scale_invariant: true,
        points: circle_points(view.radius_cm, cm_per_px),
        color: rgba(0.2, 0.2, 0.2, 0.8),
        colors: Vec::new(),
        indices: Vec::new(),
    });
    // Every holder's link to its slot, as one list of segments.
    let mut links = Vec::new();
    let slots_visible = REAL_SLOT_M / CM >= cm_per_px;
    for (slot, holder) in &view.slots {
        if slots_visible {
            entity.cubes.push(slot_marker(slot));
        }
        if let Some(h) = holder.and_then(|h| robots.get(h)) {
            links.push(point(f64::from(h.x_cm), f64::from(h.y_cm)));
            links.push(point(slot.position_cm.x, slot.position_cm.y));
        }
    }
    if !links.is_empty() {
        entity.lines.push(LinePrimitive {
            r#type: line_primitive::Type::LineList as i32,
            pose: planar(0.0, 0.0, 0.02, 0.0),
            thickness: LINK_PX,
            scale_invariant: true,
            points: links,
            color: rgba(1.0, 0.6, 0.0, 0.9),
            colors: Vec::new(),
            indices: Vec::new(),
        });
    }
    if let Some(leader) = leader {
        let centre = (f64::from(leader.x_cm), f64::from(leader.y_cm));
        for (radius_cm, alpha) in [
            (frame.detection_radius_cm, 0.12),
            (frame.communication_range_cm, 0.05),
        ] {
            match arena_disc(
                centre,
                radius_cm,
                rgba(0.85, 0.1, 0.1, alpha),
                frame.arena_cm,
            ) {
                ArenaDisc::Whole(cylinder) => entity.cylinders.push(cylinder),
                ArenaDisc::Clipped(triangles) => entity.triangles.push(triangles),
                ArenaDisc::Outside => {}
            }
        }
    }
    entity.metadata = vec![KeyValuePair {
        key: "location".to_owned(),
        value: view.location.name().to_owned(),
    }];
    entity
}
