//! The paper's section 2 controllers: center f1, angle f2 and radius f3, giving each hunter a goal.

use nalgebra::{Point2, Vector2};

use crate::control::tracking::wrap_angle;

/// f1, the paper's center controller `f1 = U_avg(t) + [U_tar(t+dt) - U_tar(t)]`:
/// the formation center starts from the team's mean position `l_avg`, follows
/// the target's displacement every control tick and converges on it, so that
/// `|l_avg - l_tar| -> 0` as the hunters take the slots laid around it:
///
/// `c(t+dt) = c(t) + [l_tar(t+dt) - l_tar(t)] + (1 - exp(-dt/tau)) * (l_tar(t+dt) - c(t) - [l_tar(t+dt) - l_tar(t)])`
///
/// The error to the target decays as `exp(-t/tau)` whatever the control
/// period (`formation.center_time_constant_s` is tau).
#[derive(Debug, Clone, PartialEq)]
pub struct CenterController {
    time_constant_s: f64,
    state: Option<CenterState>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct CenterState {
    center_cm: Point2<f64>,
    /// The target estimate at `time_s`.
    target_cm: Point2<f64>,
    time_s: f64,
}

impl CenterController {
    /// A center that converges on the target as `exp(-t / time_constant_s)`.
    pub fn new(time_constant_s: f64) -> Self {
        Self {
            time_constant_s,
            state: None,
        }
    }

    /// Whether the center has been started for the current hunt.
    pub fn is_started(&self) -> bool {
        self.state.is_some()
    }

    /// Start (or take over) the center at `center_cm` while the target is
    /// at `target_cm` at `time_s`: the team's mean position when a leader
    /// starts, the leader's broadcast center for a follower.
    pub fn start(&mut self, center_cm: Point2<f64>, target_cm: Point2<f64>, time_s: f64) {
        self.state = Some(CenterState {
            center_cm,
            target_cm,
            time_s,
        });
    }

    /// Advance to `time_s` with the target estimated at `target_cm`; returns
    /// the new center. Not started yet: it starts on the target.
    pub fn update(&mut self, target_cm: Point2<f64>, time_s: f64) -> Point2<f64> {
        let state = self.state.get_or_insert(CenterState {
            center_cm: target_cm,
            target_cm,
            time_s,
        });
        let dt = (time_s - state.time_s).max(0.0);
        let followed = state.center_cm + (target_cm - state.target_cm);
        let gain = 1.0 - crate::math::exp(-dt / self.time_constant_s);
        let center = followed + (target_cm - followed) * gain;
        *state = CenterState {
            center_cm: center,
            target_cm,
            time_s,
        };
        center
    }

    /// The current formation center, once started.
    pub fn center(&self) -> Option<Point2<f64>> {
        self.state.map(|s| s.center_cm)
    }

    /// The target estimate the center was last advanced with.
    pub fn target(&self) -> Option<Point2<f64>> {
        self.state.map(|s| s.target_cm)
    }

    /// Forget the center, so the next update starts again at the target.
    pub fn reset(&mut self) {
        self.state = None;
    }
}

/// f2: `delta theta = preset - (theta_i - theta_next)`, where `theta_next` is
/// the polar angle of the hunter clockwise of hunter i.
pub fn angle_correction(theta_i: f64, theta_next: f64, preset_rad: f64) -> f64 {
    preset_rad - wrap_angle(theta_i - theta_next).rem_euclid(std::f64::consts::TAU)
}

/// f3: `delta rho = rho - |y_i - l_tar|`.
pub fn radius_correction(radius_cm: f64, hunter_cm: Point2<f64>, center_cm: Point2<f64>) -> f64 {
    radius_cm - (hunter_cm - center_cm).norm()
}

/// Largest change of polar angle asked for in one control period: hunters
/// orbit to their slot instead of cutting across the target.
const MAX_ANGLE_STEP_RAD: f64 = 0.6;

/// Combine f2 and f3 into a goal position. The angle goal pulls towards the
/// hunter's slot angle and, when the clockwise neighbour is known, evens the
/// spacing with it (f2); the radius goal removes the radius offset (f3).
pub fn formation_goal(
    hunter_cm: Point2<f64>,
    center_cm: Point2<f64>,
    radius_cm: f64,
    slot_angle_rad: f64,
    neighbour: Option<(f64, f64)>,
) -> Point2<f64> {
    let offset = hunter_cm - center_cm;
    let theta_i = crate::math::atan2(offset.y, offset.x);
    let to_slot = wrap_angle(slot_angle_rad - theta_i);
    // f2 applies while the neighbour is behind this hunter by less than two
    // preset angles; a hunter on the wrong side of it goes to its slot first.
    let spaced = neighbour.filter(|(theta_next, preset)| {
        wrap_angle(theta_i - theta_next).rem_euclid(std::f64::consts::TAU) < 2.0 * preset
    });
    let delta_theta = match spaced {
        // (theta_next, preset angle between the two slots)
        Some((theta_next, preset)) => {
            0.5 * to_slot + 0.5 * angle_correction(theta_i, theta_next, preset).clamp(-1.0, 1.0)
        }
        None => to_slot,
    };
    let theta_goal = theta_i + delta_theta.clamp(-MAX_ANGLE_STEP_RAD, MAX_ANGLE_STEP_RAD);
    let rho = offset.norm();
    let rho_goal = rho + radius_correction(radius_cm, hunter_cm, center_cm);
    center_cm + Vector2::new(crate::math::cos(theta_goal), crate::math::sin(theta_goal)) * rho_goal
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn center_starts_at_the_team_follows_the_target_and_converges_at_its_rate() {
        let tau = 0.5;
        let mut f1 = CenterController::new(tau);
        // The team gathers 30 cm to the left of a target moving right.
        let mut target = Point2::new(100.0, 50.0);
        f1.start(Point2::new(70.0, 50.0), target, 0.0);
        let mut errors = Vec::new();
        for tick in 1..=30 {
            target += Vector2::new(2.0, 0.0);
            let c = f1.update(target, 0.1 * f64::from(tick));
            errors.push((c - target).norm());
        }
        // It starts from the team (not on the target)...
        assert!(
            (errors[0] - 30.0 * crate::math::exp(-0.1_f64 / tau)).abs() < 1e-9,
            "{}",
            errors[0]
        );
        // ...keeps up with the target's motion and closes the rest as exp(-t/tau).
        for (k, e) in errors.iter().enumerate() {
            let t = 0.1 * (k + 1) as f64;
            assert!(
                (e - 30.0 * crate::math::exp(-t / tau)).abs() < 1e-9,
                "tick {k}: {e}"
            );
        }
        // A slower law converges more slowly: the gain matters.
        let mut slow = CenterController::new(5.0);
        slow.start(Point2::new(70.0, 50.0), Point2::new(100.0, 50.0), 0.0);
        let c = slow.update(Point2::new(100.0, 50.0), 1.0);
        assert!(
            ((Point2::new(100.0, 50.0) - c).norm() - 30.0 * crate::math::exp(-0.2_f64)).abs()
                < 1e-9
        );
    }

    #[test]
    fn angle_and_radius_corrections_vanish_in_formation() {
        let preset = std::f64::consts::FRAC_PI_4;
        assert!(angle_correction(preset, 0.0, preset).abs() < 1e-12);
        assert!((angle_correction(0.5, 0.0, preset) - (preset - 0.5)).abs() < 1e-12);
        let c = Point2::new(10.0, 10.0);
        assert!(radius_correction(20.0, Point2::new(30.0, 10.0), c).abs() < 1e-12);
        assert!((radius_correction(20.0, Point2::new(25.0, 10.0), c) - 5.0).abs() < 1e-12);
        // A hunter on its slot stays there.
        let goal = formation_goal(
            Point2::new(30.0, 10.0),
            c,
            20.0,
            0.0,
            Some((-preset, preset)),
        );
        assert!((goal - Point2::new(30.0, 10.0)).norm() < 1e-9);
    }

    #[test]
    fn far_slot_is_reached_by_orbiting() {
        let c = Point2::new(0.0, 0.0);
        let goal = formation_goal(Point2::new(20.0, 0.0), c, 20.0, std::f64::consts::PI, None);
        assert!((goal.coords.norm() - 20.0).abs() < 1e-9);
        assert!(goal.y.abs() > 5.0, "goes round, not through: {goal}");
    }
}
