//! How a hunter moves: to its slot through f2/f3 once near, intercepting or chasing before, patrolling otherwise.

use nalgebra::{Point2, Vector2};

use crate::control::controller::{Controller, DecisionContext, MapKnowledge};
use crate::control::formation::Formation;
use crate::control::formation_control::formation_goal;
use crate::control::prediction::{interception_point, target_approaches};
use crate::control::tracking::{follow_velocity, pursuit_velocity, wrap_angle};
use crate::control::twist::Command;
use crate::sensing::Observation;

use super::Hunter;
use super::role::Role;

/// A hunter holding a closed ring closes on the target this much faster
/// than the target moves, cm/s: blocked by the target's body, its servo
/// then pushes with up to the motor's force, as a robot braced against a
/// push would.
const HOLD_PRESS_CM_S: f64 = 5.0;

impl<F: Formation> Hunter<F> {
    /// Slot angle and the f2 neighbour (theta_next, preset) for `me` in `table`.
    fn my_slot(
        table: &[(f64, Option<usize>)],
        me: usize,
        center: Point2<f64>,
        radius_cm: f64,
        observation: &Observation,
    ) -> Option<(f64, Option<(f64, f64)>)> {
        let k = table.iter().position(|e| e.1 == Some(me))?;
        let angle = table[k].0;
        // Clockwise neighbour: the held slot with the largest angle below mine (wrapping).
        let neighbour = table
            .iter()
            .filter(|(a, h)| h.is_some() && *h != Some(me) && (a - angle).abs() > 1e-9)
            .map(|(a, h)| {
                (
                    (angle - a).rem_euclid(std::f64::consts::TAU),
                    *a,
                    h.unwrap(),
                )
            })
            .min_by(|x, y| x.0.total_cmp(&y.0))
            .map(|(preset, slot_angle, holder)| {
                // f2 spaces a hunter from its neighbour once the neighbour
                // is on the circle; one still on its way (or passing in the
                // outer lane) counts as at its slot, or the two would wait
                // for each other.
                let theta_next = observation
                    .sensed_hunter(holder)
                    .filter(|h| {
                        ((h.position_cm - center).norm() - radius_cm).abs() < radius_cm * 0.25
                    })
                    .map(|h| {
                        let d = h.position_cm - center;
                        crate::math::atan2(d.y, d.x)
                    })
                    .unwrap_or(slot_angle);
                (theta_next, preset)
            });
        Some((angle, neighbour))
    }

    /// Drive towards a wanted velocity, sliding along walls instead of into them.
    fn drive(observation: &Observation, wanted: Vector2<f64>, map: &MapKnowledge) -> Command {
        let mut wanted = wanted;
        let mut facing_wall = false;
        if let Some((wall, distance)) = observation.nearest_surface() {
            let normal = observation.position_cm() - wall;
            if distance < 2.0 * map.robot_radius_cm && normal.norm() > 1e-9 {
                let normal = normal / normal.norm();
                let into = wanted.dot(&normal);
                if into < 0.0 {
                    wanted -= normal * into;
                }
                // Touching a wall nose first, the tyres cannot slide the
                // robot along it and the push pins it by friction: turn on
                // the spot until the heading leaves the wall.
                let heading = observation.pose_in_world.heading_rad;
                let ahead = Vector2::new(crate::math::cos(heading), crate::math::sin(heading));
                facing_wall = distance < map.robot_radius_cm + 1.0 && ahead.dot(&normal) < -0.05;
            }
        }
        let mut twist = follow_velocity(&observation.pose_in_world, wanted, map);
        if facing_wall {
            twist.v_cm_s = 0.0;
        }
        Command::Drive(twist)
    }

    /// Hold a captured target's ring: when this hunter sees its target
    /// declared captured, is within the capture distance of it, and the
    /// gaps either side of it, as it senses them, are
    /// too narrow for the target (to its nearest sensed neighbour round the
    /// target, hunter or wall), it drives into the target, at the target's
    /// velocity plus [`HOLD_PRESS_CM_S`], instead of keeping its slot, which
    /// moves away as the target pushes. Each hunter judges only its own two
    /// gaps (it cannot see across the ring), so a closed ring is held all
    /// round while an open one is not. `None` otherwise.
    fn hold(
        &self,
        observation: &Observation,
        target: usize,
        target_cm: Point2<f64>,
        target_velocity_cm_s: Vector2<f64>,
        map: &MapKnowledge,
    ) -> Option<Vector2<f64>> {
        if !observation
            .targets
            .iter()
            .any(|t| t.index == target && t.declared_captured)
        {
            return None;
        }
        let position = observation.position_cm();
        // Sensed hunters are taken to be this hunter's size, as is the target.
        let radius = map.robot_radius_cm;
        let to_target = target_cm - position;
        let distance = to_target.norm();
        let reach = self.settings.capture_distance_cm + 2.0 * radius;
        if distance > reach || distance < 1e-9 {
            return None;
        }
        let angle_of = |p: Point2<f64>| {
            let d = p - target_cm;
            crate::math::atan2(d.y, d.x)
        };
        let mine = angle_of(position);
        // Angle of each other blocker anticlockwise from me, and the width of
        // the gap between it and me.
        let mut sides: Vec<(f64, f64)> = observation
            .hunters
            .iter()
            .filter(|h| (h.position_cm - target_cm).norm() <= reach)
            .map(|h| {
                let offset = (angle_of(h.position_cm) - mine).rem_euclid(std::f64::consts::TAU);
                (offset, (h.position_cm - position).norm() - 2.0 * radius)
            })
            .collect();
        let wall_gap = map.static_map.clearance_cm(position) - radius;
        for (pose, shape) in map.static_map.shapes_near(target_cm, reach) {
            let p = shape
                .project_point(pose, crate::mission::to_f32(target_cm), true)
                .point;
            let point = Point2::new(f64::from(p.x), f64::from(p.y));
            let offset = (angle_of(point) - mine).rem_euclid(std::f64::consts::TAU);
            sides.push((offset, wall_gap));
        }
        let anticlockwise = sides.iter().min_by(|a, b| a.0.total_cmp(&b.0))?;
        let clockwise = sides.iter().max_by(|a, b| a.0.total_cmp(&b.0))?;
        let closed = |gap_cm: f64| gap_cm < 2.0 * radius;
        (closed(anticlockwise.1) && closed(clockwise.1))
            .then(|| target_velocity_cm_s + to_target / distance * HOLD_PRESS_CM_S)
    }

    /// The circle a hunter orbits on towards its slot: the formation circle,
    /// or an outer lane while another hunter on the circle stands between it
    /// and its slot (or on the slot), so hunters pass each other instead of
    /// jamming nose to tail on the ring.
    fn lane_radius(
        observation: &Observation,
        center: Point2<f64>,
        radius_cm: f64,
        slot_angle_rad: f64,
        map: &MapKnowledge,
    ) -> f64 {
        let offset = observation.position_cm() - center;
        let theta = crate::math::atan2(offset.y, offset.x);
        let to_slot = wrap_angle(slot_angle_rad - theta);
        let body_cm = 2.0 * map.robot_radius_cm;
        // Angle one body width subtends on the circle.
        let body_rad = body_cm / radius_cm.max(body_cm);
        if to_slot.abs() < 0.5 * body_rad {
            return radius_cm;
        }
        // Counter-clockwise movers pass one body width outside the circle,
        // clockwise movers two: two hunters passing each other in opposite
        // directions do not meet head-on in the same lane.
        let lane = if to_slot > 0.0 {
            radius_cm + 1.5 * body_cm
        } else {
            radius_cm + 2.7 * body_cm
        };
        let blocked = observation.hunters.iter().any(|other| {
            let relative = other.position_cm - center;
            let distance = relative.norm();
            let in_the_way = distance > radius_cm - body_cm && distance < radius_cm + body_cm + 1.0;
            let ahead = wrap_angle(crate::math::atan2(relative.y, relative.x) - theta);
            in_the_way && ahead * to_slot > 0.0 && ahead.abs() < to_slot.abs() + body_rad
        });
        if blocked { lane } else { radius_cm }
    }

    pub(super) fn motion(
        &mut self,
        observation: &Observation,
        center: Option<Point2<f64>>,
        context: &mut DecisionContext<'_>,
    ) -> Command {
        let me = observation.index;
        let now = observation.time_s;
        let position = observation.position_cm();
        let (Some(track), Some(center)) = (self.track, center) else {
            if let Some((place, until_s)) = self.summoned {
                if now < until_s && self.role == Role::Patrolling {
                    let wanted = pursuit_velocity(
                        &observation.pose_in_world,
                        place,
                        Vector2::zeros(),
                        context.map.max_speed_cm_s,
                    );
                    return Self::drive(observation, wanted, context.map);
                }
                self.summoned = None;
            }
            return self.patrol.decide(observation, context);
        };
        let estimate = track.predict(now);
        let max_speed = context.map.max_speed_cm_s;
        let (table, radius) = match &self.role {
            Role::Leader(state) => (
                &state.table,
                self.settings.layout.radius_cm + state.extent_cm,
            ),
            Role::Follower(state) => (&state.table, state.radius_cm),
            Role::Patrolling => return self.patrol.decide(observation, context),
        };
        let distance = (position - estimate).norm();
        let slot = Self::my_slot(table, me, center, radius, observation);
        // A closed ring is held whatever slot, if any, this hunter has.
        if let Some(press) = self.hold(
            observation,
            track.target,
            estimate,
            track.velocity_cm_s,
            context.map,
        ) {
            return Self::drive(observation, press, context.map);
        }
        let wanted = match slot {
            Some((angle, neighbour)) if distance <= 3.0 * radius => {
                let lane = Self::lane_radius(observation, center, radius, angle, context.map);
                // Passing in the lane, spacing from the neighbour waits.
                let neighbour = neighbour.filter(|_| lane == radius);
                let goal = formation_goal(position, center, lane, angle, neighbour);
                pursuit_velocity(
                    &observation.pose_in_world,
                    goal,
                    track.velocity_cm_s,
                    max_speed,
                )
            }
            _ => {
                // Approach: the follower the target runs towards intercepts;
                // the others chase its (predicted) position.
                let slot_point = slot.map_or_else(
                    || {
                        let away = position - estimate;
                        let away = if away.norm() > 1e-9 {
                            away / away.norm()
                        } else {
                            Vector2::x()
                        };
                        estimate + away * 2.0 * radius
                    },
                    |(angle, _)| {
                        center
                            + Vector2::new(crate::math::cos(angle), crate::math::sin(angle))
                                * radius
                    },
                );
                let aim = if target_approaches(position, estimate, track.velocity_cm_s) {
                    interception_point(position, max_speed, estimate, track.velocity_cm_s)
                        .unwrap_or(slot_point)
                } else {
                    slot_point
                };
                pursuit_velocity(
                    &observation.pose_in_world,
                    aim,
                    track.velocity_cm_s,
                    max_speed,
                )
            }
        };
        Self::drive(observation, wanted, context.map)
    }
}
