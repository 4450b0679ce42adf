//! The default escape policy: head for the widest way out that neither a hunter nor a wall or obstacle blocks.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use nalgebra::{Point2, Vector2};

use crate::control::controller::{Controller, DecisionContext};
use crate::control::escape::Escape;
use crate::control::tracking::{follow_velocity, wrap_angle};
use crate::control::twist::Command;
use crate::sensing::Observation;

/// Flees at up to V_T through the widest open sector of directions. A
/// direction is open when the target's body, moved along it, meets no
/// sensed hunter (within sensing range) and no wall or obstacle within
/// 3 body radii: the hunters grown by the target's
/// radius and the surfaces, each the half-plane behind its nearest point,
/// grown by the same. So a gap between a hunter and a wall that the body
/// fits through is open, and a wall straight ahead is not.
///
/// With no hunter in sight, or no open direction at all, it behaves as the
/// paper's policy ([`Escape`]).
#[derive(Debug, Clone)]
pub struct WallAwareEscape {
    fallback: Escape,
    /// The direction chosen last tick, rad: the target stays in that
    /// direction's sector while it is nearly as wide as the widest, so two
    /// equal ways out do not make it turn back and forth on the spot.
    previous_angle_rad: Option<f64>,
    /// The unit vector of each of the [`DIRECTIONS`], in order: the same
    /// cosines and sines every tick, so worked out once (180 of each per
    /// target per tick were 2% of the 1,000-hunter hunt's profile).
    directions: Vec<Vector2<f64>>,
}

/// The sector of the last choice is kept while it is at least this
/// fraction of the widest one.
const KEEP_SECTOR_FRACTION: f64 = 0.6;

/// Directions tried, evenly spaced.
const DIRECTIONS: usize = 180;
/// How far ahead a wall or obstacle blocks a direction, in body radii.
pub const WALL_LOOKAHEAD_RADII: f64 = 3.0;
/// Clearance kept from a hunter's body, cm.
const HUNTER_MARGIN_CM: f64 = 0.1;
/// In a wide open sector the target turns towards the direction away from
/// the hunters, keeping this far inside the sector's edges, rad.
const EDGE_MARGIN_RAD: f64 = 0.35;

/// A way out within this of straight behind is a half turn either way, rad.
const HALF_TURN_TIE_RAD: f64 = 0.05;

/// The index of the tried direction nearest `angle_rad`.
fn direction_index(angle_rad: f64) -> usize {
    let step = TAU / DIRECTIONS as f64;
    ((angle_rad.rem_euclid(TAU) / step).round() as usize) % DIRECTIONS
}

/// Distance along unit `direction` from `from` to the disc at `centre` of
/// `radius`, if the ray meets it.
fn ray_to_disc(
    from: Point2<f64>,
    direction: Vector2<f64>,
    centre: Point2<f64>,
    radius: f64,
) -> Option<f64> {
    let to_centre = centre - from;
    let along = to_centre.dot(&direction);
    let closest_sq = to_centre.norm_squared() - along * along;
    let radius_sq = radius * radius;
    if closest_sq > radius_sq {
        return None;
    }
    let half_chord = (radius_sq - closest_sq).sqrt();
    // Inside the grown disc already: blocked only when moving inwards.
    if to_centre.norm_squared() < radius_sq {
        return (along > 0.0).then_some(0.0);
    }
    let near = along - half_chord;
    (near >= 0.0).then_some(near)
}

impl WallAwareEscape {
    /// A target fleeing at up to `max_speed_cm_s` that keeps off walls and corners, together with the other targets when `alliance` is set.
    pub fn new(max_speed_cm_s: f64, alliance: bool) -> Self {
        Self {
            fallback: Escape::new(max_speed_cm_s, alliance),
            previous_angle_rad: None,
            directions: (0..DIRECTIONS)
                .map(|k| {
                    let angle = k as f64 * TAU / DIRECTIONS as f64;
                    Vector2::new(crate::math::cos(angle), crate::math::sin(angle))
                })
                .collect(),
        }
    }

    /// Which of the [`DIRECTIONS`] are open for a target of `radius_cm`.
    fn open_directions(&self, observation: &Observation, radius_cm: f64) -> Vec<bool> {
        let me = observation.position_cm();
        let wall_reach = WALL_LOOKAHEAD_RADII * radius_cm;
        self.directions
            .iter()
            .map(|&direction| {
                let hunter_blocks = observation.hunters.iter().any(|hunter| {
                    // Sensed hunters are taken to be the target's size.
                    ray_to_disc(
                        me,
                        direction,
                        hunter.position_cm,
                        2.0 * radius_cm + HUNTER_MARGIN_CM,
                    )
                    .is_some()
                });
                let surface_blocks = observation.surfaces.iter().any(|surface| {
                    let towards = surface.closest_point_cm - me;
                    let distance = towards.norm();
                    if distance < 1e-9 {
                        return true;
                    }
                    let normal = towards / distance;
                    let approach = direction.dot(&normal);
                    // The half-plane behind the nearest point, grown by
                    // the body: reached after (distance - r) / approach.
                    approach > 1e-9 && (distance - radius_cm).max(0.0) / approach < wall_reach
                });
                !(hunter_blocks || surface_blocks)
            })
            .collect()
    }

    /// Every run of open directions, as (first index, length), going round
    /// the circle, in order of their first index after a blocked one.
    fn open_sectors(open: &[bool]) -> Vec<(usize, usize)> {
        let n = open.len();
        if open.iter().all(|&o| o) {
            return vec![(0, n)];
        }
        // Start just after a blocked direction so no run wraps unseen.
        let Some(blocked) = (0..n).find(|&k| !open[k]) else {
            return Vec::new();
        };
        let start = blocked + 1;
        let mut sectors: Vec<(usize, usize)> = Vec::new();
        let mut in_run = false;
        for step in 0..n {
            let k = (start + step) % n;
            if open[k] {
                if in_run {
                    sectors.last_mut().expect("a run is open").1 += 1;
                } else {
                    sectors.push((k, 1));
                    in_run = true;
                }
            } else {
                in_run = false;
            }
        }
        sectors
    }

    /// The sector to flee through: the widest, unless the one holding last
    /// tick's direction is nearly as wide; `None` when none is open.
    fn chosen_sector(&self, open: &[bool]) -> Option<(usize, usize)> {
        let sectors = Self::open_sectors(open);
        let widest = sectors.iter().copied().max_by_key(|&(_, length)| length)?;
        let kept = self.previous_angle_rad.and_then(|angle| {
            let k = direction_index(angle);
            sectors.iter().copied().find(|&(first, length)| {
                (k + DIRECTIONS - first) % DIRECTIONS < length
                    && length as f64 >= KEEP_SECTOR_FRACTION * widest.1 as f64
            })
        });
        Some(kept.unwrap_or(widest))
    }
}

impl Controller for WallAwareEscape {
    fn decide(&mut self, observation: &Observation, context: &mut DecisionContext<'_>) -> Command {
        if observation.hunters.is_empty() {
            return self.fallback.decide(observation, context);
        }
        let radius = context.map.robot_radius_cm;
        let open = self.open_directions(observation, radius);
        let Some((first, length)) = self.chosen_sector(&open) else {
            self.previous_angle_rad = None;
            return self.fallback.decide(observation, context);
        };
        let step = TAU / DIRECTIONS as f64;
        let from = first as f64 * step;
        let width = (length - 1) as f64 * step;
        // Away from the hunters, kept inside the sector.
        let me = observation.position_cm();
        let mut flee = Vector2::zeros();
        for hunter in &observation.hunters {
            let away = me - hunter.position_cm;
            let d = away.norm().max(1.0);
            flee += away / (d * d);
        }
        let middle = from + 0.5 * width;
        let angle = if width > 2.0 * EDGE_MARGIN_RAD && flee.norm() > 1e-12 {
            let flee_angle = crate::math::atan2(flee.y, flee.x);
            // The flee direction as an offset from the sector's start, in [0, TAU).
            let offset = (flee_angle - from).rem_euclid(TAU);
            let inside = if offset <= width {
                offset
            } else if offset - width < TAU - offset {
                width
            } else {
                0.0
            };
            from + inside.clamp(EDGE_MARGIN_RAD, width - EDGE_MARGIN_RAD)
        } else {
            middle
        };
        self.previous_angle_rad = Some(angle);
        let direction = Vector2::new(crate::math::cos(angle), crate::math::sin(angle));
        let mut twist = follow_velocity(
            &observation.pose_in_world,
            direction * self.fallback.max_speed_cm_s,
            context.map,
        );
        // Turning towards a way out behind it, the target does not drive
        // along a heading it has just found blocked: it turns on the spot
        // until it faces open space. Otherwise which way the turn happens to
        // sweep (into the hunters, or into the wall) would decide the
        // escape, and mirror-image worlds would not escape alike.
        let heading = observation.pose_in_world.heading_rad;
        if !open[direction_index(heading)] {
            twist.v_cm_s = 0.0;
            // A way out straight behind can be turned to either way, and
            // rounding alone picked the way (mirror-image worlds turned the
            // same way, not mirrored ways): the turn sweeps the nose
            // through the side with more room from walls and obstacles.
            if wrap_angle(angle - heading).abs() > PI - HALF_TURN_TIE_RAD {
                let side_room = |side: f64| {
                    let toward = heading + side * FRAC_PI_2;
                    let point = me
                        + Vector2::new(crate::math::cos(toward), crate::math::sin(toward))
                            * (2.0 * radius);
                    context
                        .map
                        .static_map
                        .clearance_up_to_cm(point, 4.0 * radius)
                };
                let left = side_room(1.0) >= side_room(-1.0);
                twist.omega_rad_s = twist.omega_rad_s.abs() * if left { 1.0 } else { -1.0 };
            }
        }
        Command::Drive(twist)
    }

    fn role(&self) -> &'static str {
        "target"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_widest_sector_wraps_round_the_circle() {
        let mut open = vec![false; 10];
        for k in [8, 9, 0, 1, 4, 5] {
            open[k] = true;
        }
        assert_eq!(WallAwareEscape::open_sectors(&open), vec![(4, 2), (8, 4)]);
        assert!(WallAwareEscape::open_sectors(&[false; 4]).is_empty());
        assert_eq!(WallAwareEscape::open_sectors(&[true; 4]), vec![(0, 4)]);
    }

    #[test]
    fn a_ray_meets_a_disc_ahead_and_not_behind() {
        let from = Point2::new(0.0, 0.0);
        let east = Vector2::new(1.0, 0.0);
        let hit = ray_to_disc(from, east, Point2::new(10.0, 0.0), 2.0).unwrap();
        assert!((hit - 8.0).abs() < 1e-12);
        assert!(ray_to_disc(from, -east, Point2::new(10.0, 0.0), 2.0).is_none());
        assert!(ray_to_disc(from, east, Point2::new(10.0, 3.0), 2.0).is_none());
    }
}
