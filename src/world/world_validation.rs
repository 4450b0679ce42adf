//! Validation of a whole world file: every key in range, every count bounded, every obstacle a shape the physics can build.

use crate::error::{CorralError, Result};
use crate::world::arena_file::ObstacleShape;
use crate::world::team_file::TargetPolicy;
use crate::world::world_file::Algorithm;
use crate::world::world_spec::WorldSpec;

impl WorldSpec {
    pub(super) fn invalid(
        &self,
        key: impl Into<String>,
        problem: impl Into<String>,
    ) -> CorralError {
        CorralError::Invalid {
            path: self.path.clone(),
            key: key.into(),
            problem: problem.into(),
        }
    }

    /// A positive number that stays a normal, finite number in the f32
    /// physics (1e-40 is positive in f64 but subnormal in f32; 1e39 is inf).
    pub(super) fn positive(&self, key: &str, value: f64) -> Result<()> {
        if value.is_finite() && value > 0.0 && (value as f32).is_normal() {
            Ok(())
        } else if value.is_finite() && value > 0.0 {
            Err(self.invalid(
                key,
                format!(
                    "{} is outside what the f32 physics can represent (about 1.2e-38 to 3.4e38)",
                    crate::math::short_number(value)
                ),
            ))
        } else {
            Err(self.invalid(
                key,
                format!(
                    "must be a positive number, got {}",
                    crate::math::short_number(value)
                ),
            ))
        }
    }

    pub(super) fn in_range(&self, key: &str, value: f64, low: f64, high: f64) -> Result<()> {
        if value.is_finite() && (low..=high).contains(&value) {
            Ok(())
        } else {
            Err(self.invalid(
                key,
                format!(
                    "must lie in [{}, {}], got {}",
                    crate::math::short_number(low),
                    crate::math::short_number(high),
                    crate::math::short_number(value)
                ),
            ))
        }
    }

    /// A count with an upper bound, so no later stage allocates without end.
    pub(super) fn count_at_most(&self, key: &str, value: usize, high: usize) -> Result<()> {
        if value <= high {
            Ok(())
        } else {
            Err(self.invalid(key, format!("must be at most {high}, got {value}")))
        }
    }

    pub(super) fn validate(&self) -> Result<()> {
        let w = &self.file;
        // Lengths the f32 physics resolves to well under a millimetre: an
        // f32 has 24 bits, so 1e7 cm (100 km) keeps 1 cm steps and less.
        self.in_range("arena.width_cm", w.arena.width_cm, 1.0, MAX_LENGTH_CM)?;
        self.in_range("arena.height_cm", w.arena.height_cm, 1.0, MAX_LENGTH_CM)?;
        self.in_range(
            "arena.wall_thickness_cm",
            w.arena.wall_thickness_cm,
            0.1,
            MAX_LENGTH_CM,
        )?;
        self.in_range("arena.restitution", w.arena.restitution, 0.0, 1.0)?;
        self.in_range("arena.friction", w.arena.friction, 0.0, 10.0)?;
        self.count_at_most("obstacles", w.obstacles.len(), MAX_OBSTACLES)?;
        self.count_at_most("hunters.count", w.hunters.count, MAX_ROBOTS)?;
        self.count_at_most("targets.count", w.targets.count, MAX_ROBOTS)?;
        self.count_at_most("scripted.segments", w.scripted.segments.len(), MAX_SEGMENTS)?;
        for (i, obstacle) in w.obstacles.iter().enumerate() {
            let key = |k: &str| format!("obstacles[{i}].{k}");
            self.in_range(&key("x_cm"), obstacle.x_cm, -MAX_LENGTH_CM, MAX_LENGTH_CM)?;
            self.in_range(&key("y_cm"), obstacle.y_cm, -MAX_LENGTH_CM, MAX_LENGTH_CM)?;
            self.in_range(&key("angle_deg"), obstacle.angle_deg, -1e6, 1e6)?;
            if let Some(restitution) = obstacle.restitution {
                self.in_range(&key("restitution"), restitution, 0.0, 1.0)?;
            }
            if let Some(friction) = obstacle.friction {
                self.in_range(&key("friction"), friction, 0.0, 10.0)?;
            }
            match obstacle.shape {
                ObstacleShape::Box => {
                    for (name, value) in [
                        ("half_width_cm", obstacle.half_width_cm),
                        ("half_height_cm", obstacle.half_height_cm),
                    ] {
                        let value = value.ok_or_else(|| {
                            self.invalid(key(name), "required for shape = \"box\"")
                        })?;
                        self.positive(&key(name), value)?;
                    }
                }
                ObstacleShape::Disc => {
                    let radius = obstacle.radius_cm.ok_or_else(|| {
                        self.invalid(key("radius_cm"), "required for shape = \"disc\"")
                    })?;
                    self.positive(&key("radius_cm"), radius)?;
                }
                ObstacleShape::Polygon => {
                    let points = obstacle.points_cm.as_ref().ok_or_else(|| {
                        self.invalid(key("points_cm"), "required for shape = \"polygon\"")
                    })?;
                    if points.len() < 3 {
                        return Err(self.invalid(key("points_cm"), "needs at least 3 points"));
                    }
                    self.count_at_most(&key("points_cm"), points.len(), MAX_POLYGON_POINTS)?;
                    if points
                        .iter()
                        .flatten()
                        .any(|v| !(v.is_finite() && v.abs() <= MAX_LENGTH_CM))
                    {
                        return Err(self.invalid(
                            key("points_cm"),
                            format!("coordinates must be finite and within {MAX_LENGTH_CM} cm"),
                        ));
                    }
                    // Checked as the f32 physics will see it: convex in f64
                    // but degenerate after the cast is not convex.
                    let as_f32: Vec<[f64; 2]> = points
                        .iter()
                        .map(|p| p.map(|v| f64::from(v as f32)))
                        .collect();
                    if !is_convex(points)
                        || !is_convex(&as_f32)
                        || crate::world::obstacle_geometry::polygon_hull(points).is_none()
                    {
                        return Err(self.invalid(
                            key("points_cm"),
                            "polygon must be convex and simple (turning once around) with distinct vertices",
                        ));
                    }
                }
            }
        }
        self.validate_model("hunters.model", &w.hunters.model)?;
        self.validate_model("targets.model", &w.targets.model)?;
        self.validate_spawn("hunters", &w.hunters.spawn, w.hunters.count)?;
        self.validate_spawn("targets", &w.targets.spawn, w.targets.count)?;
        self.positive("targets.max_speed_cm_s", w.targets.max_speed_cm_s)?;
        if let Some(radius) = w.targets.sensing_radius_cm {
            self.positive("targets.sensing_radius_cm", radius)?;
        }
        let r = w.sensing.detection_radius_cm;
        self.positive("sensing.detection_radius_cm", r)?;
        self.in_range(
            "sensing.position_noise_cm",
            w.sensing.position_noise_cm,
            0.0,
            1e6,
        )?;
        let big_r = w.communication.range_cm;
        self.positive("communication.range_cm", big_r)?;
        if big_r < 2.0 * r {
            return Err(self.invalid(
                "communication.range_cm",
                format!(
                    "the paper requires R >= 2r: R = {big_r} but r = sensing.detection_radius_cm = {r}"
                ),
            ));
        }
        self.in_range(
            "communication.latency_s",
            w.communication.latency_s,
            0.0,
            1e6,
        )?;
        self.in_range(
            "communication.drop_probability",
            w.communication.drop_probability,
            0.0,
            1.0,
        )?;
        self.positive(
            "communication.resend_period_s",
            w.communication.resend_period_s,
        )?;
        self.positive("formation.radius_cm", w.formation.radius_cm)?;
        self.positive("formation.radius_factor", w.formation.radius_factor)?;
        for (key, value) in [
            (
                "formation.min_hunters_center",
                w.formation.min_hunters_center,
            ),
            (
                "formation.min_hunters_border",
                w.formation.min_hunters_border,
            ),
            (
                "formation.min_hunters_corner",
                w.formation.min_hunters_corner,
            ),
        ] {
            if value == 0 {
                return Err(self.invalid(key, "must be at least 1"));
            }
            self.count_at_most(key, value, MAX_TEAM)?;
        }
        self.in_range(
            "formation.group_distance_cm",
            w.formation.group_distance_cm,
            0.0,
            1e9,
        )?;
        self.in_range(
            "formation.center_time_constant_s",
            w.formation.center_time_constant_s,
            1e-3,
            1e6,
        )?;
        self.positive("capture.distance_cm", w.capture.distance_cm)?;
        self.in_range("capture.hold_s", w.capture.hold_s, 0.0, 1e9)?;
        self.in_range(
            "capture.contained_for_s",
            w.capture.contained_for_s,
            1e-6,
            1e9,
        )?;
        self.positive("energy.budget", w.energy.budget)?;
        self.positive("energy.unit_j", w.energy.unit_j)?;
        let dt = w.timing.physics_dt_s;
        self.in_range("timing.physics_dt_s", dt, 1e-5, 0.1)?;
        if !(w.timing.control_period_s.is_finite() && w.timing.control_period_s >= dt * 0.999) {
            return Err(self.invalid(
                "timing.control_period_s",
                format!(
                    "must be at least one physics step ({dt} s), got {}",
                    w.timing.control_period_s
                ),
            ));
        }
        self.positive("timing.max_time_s", w.timing.max_time_s)?;
        for (key, value) in [
            ("physics.substeps", w.physics.substeps),
            ("physics.solver_iterations", w.physics.solver_iterations),
            ("physics.impact_substeps", w.physics.impact_substeps),
        ] {
            if value == 0 {
                return Err(self.invalid(key, "must be at least 1"));
            }
            self.count_at_most(key, value, MAX_SOLVER_ITERATIONS)?;
        }
        self.in_range(
            "physics.contact_frequency_hz",
            w.physics.contact_frequency_hz,
            0.1,
            1e5,
        )?;
        self.in_range(
            "physics.contact_damping_ratio",
            w.physics.contact_damping_ratio,
            0.0,
            1e3,
        )?;
        self.in_range(
            "physics.impact_speed_cm_s",
            w.physics.impact_speed_cm_s,
            0.0,
            1e4,
        )?;
        self.positive("logging.rate_hz", w.logging.rate_hz)?;
        let scripted_used = w.algorithm == Algorithm::Scripted
            || (w.targets.policy == TargetPolicy::Scripted && w.targets.count > 0);
        if scripted_used && w.scripted.segments.is_empty() {
            return Err(self.invalid(
                "scripted.segments",
                "scripted hunters or targets need at least one segment",
            ));
        }
        self.count_at_most("faults", w.faults.len(), MAX_SEGMENTS)?;
        for (i, fault) in w.faults.iter().enumerate() {
            self.validate_fault(i, fault)?;
        }
        for (i, segment) in w.scripted.segments.iter().enumerate() {
            self.in_range(
                &format!("scripted.segments[{i}].duration_s"),
                segment.duration_s,
                1e-6,
                1e9,
            )?;
            self.in_range(
                &format!("scripted.segments[{i}].v_cm_s"),
                segment.v_cm_s,
                -1e6,
                1e6,
            )?;
            self.in_range(
                &format!("scripted.segments[{i}].omega_rad_s"),
                segment.omega_rad_s,
                -1e6,
                1e6,
            )?;
        }
        Ok(())
    }
}

/// Most solver substeps or sweeps a world may ask for (each multiplies the
/// cost of a step).
const MAX_SOLVER_ITERATIONS: usize = 64;
/// Largest arena side and obstacle coordinate, cm (100 km).
const MAX_LENGTH_CM: f64 = 1e7;
/// Most robots of one kind (a world of 100,000 hunters still builds in seconds).
const MAX_ROBOTS: usize = 1_000_000;
const MAX_OBSTACLES: usize = 100_000;
const MAX_POLYGON_POINTS: usize = 1024;
const MAX_SEGMENTS: usize = 100_000;
/// Largest formation minimum (the center count is also the number of slots).
const MAX_TEAM: usize = 360;

/// True when the points form a strictly convex polygon (either winding):
/// convex with distinct vertices and simple: every turn the same way, and
/// the turns add up to one full turn (a pentagram or a square walked twice
/// turns the same way at every vertex but twice around).
fn is_convex(points: &[[f64; 2]]) -> bool {
    let n = points.len();
    let mut turning = 0.0;
    for i in 0..n {
        let [ax, ay] = points[i];
        let [bx, by] = points[(i + 1) % n];
        let [cx, cy] = points[(i + 2) % n];
        let (u, v) = ((bx - ax, by - ay), (cx - bx, cy - by));
        turning += crate::math::atan2(u.0 * v.1 - u.1 * v.0, u.0 * v.0 + u.1 * v.1);
    }
    convex_turns(points) && (turning.abs() - std::f64::consts::TAU).abs() < 1e-6
}

fn convex_turns(points: &[[f64; 2]]) -> bool {
    let n = points.len();
    let mut sign = 0.0_f64;
    for i in 0..n {
        let [ax, ay] = points[i];
        let [bx, by] = points[(i + 1) % n];
        let [cx, cy] = points[(i + 2) % n];
        if !(ax.is_finite() && ay.is_finite()) {
            return false;
        }
        let cross = (bx - ax) * (cy - by) - (by - ay) * (cx - bx);
        if cross.abs() < 1e-9 {
            return false;
        }
        if sign == 0.0 {
            sign = cross.signum();
        } else if cross.signum() != sign {
            return false;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn convexity() {
        assert!(is_convex(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]));
        assert!(!is_convex(&[
            [0.0, 0.0],
            [2.0, 0.0],
            [1.0, 0.2],
            [1.0, 2.0]
        ]));
    }
}
