//! Invariants checked after every step (`corral run --check-invariants`): robots inside the arena, overlaps within tolerance, wheels within their limit, energy never given back, every state finite.

use crate::control::Command;
use crate::error::Result;
use crate::physics::{ContactParty, wheel_ground_speeds};
use crate::simulation::{RunLog, Simulation};

/// How deep two bodies (or a body and a wall) may overlap, cm. rapier
/// resolves contacts with a small allowed penetration and a soft
/// correction, and a push against a grip or a wall presses bodies into each
/// other by a fraction of a millimetre; 0.5 cm is 5% of a paper robot's
/// diameter, far beyond either, and far below a body passing through.
pub const OVERLAP_TOLERANCE_CM: f64 = 0.5;

/// How far a driven wheel's ground speed may exceed its limit: 2% plus
/// 0.1 cm/s, for the servo's overshoot within one step. Robots in contact,
/// and for [`CONTACT_GRACE_S`] after it, are exempt: another body can push
/// a wheel faster than its motor, and the motor needs a step or two to
/// brake what the push gave.
pub const WHEEL_SPEED_TOLERANCE: f64 = 0.02;
/// Slack on the wheel-speed limit beyond the 2% tolerance, cm/s.
pub const WHEEL_SPEED_SLACK_CM_S: f64 = 0.1;
/// A robot in contact, and for this long after, may outrun its motors, s.
pub const CONTACT_GRACE_S: f64 = 0.1;

/// The first broken invariant: when, who, what, how much, against what.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    /// Simulated time, s.
    pub time_s: f64,
    /// The robot (index).
    pub robot: usize,
    /// What was out of bounds.
    pub quantity: String,
    /// Its value.
    pub value: f64,
    /// The bound it crossed.
    pub limit: f64,
}

impl std::fmt::Display for Violation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "t = {:.6} s, robot {}: {} = {} (limit {})",
            self.time_s, self.robot, self.quantity, self.value, self.limit
        )
    }
}

/// Checks every step and keeps the first violation.
#[derive(Debug, Default)]
pub struct InvariantCheck {
    energy_before: Vec<f64>,
    /// The wheel speed each robot's motor can be held to now, cm/s: its
    /// limit, or, just after the limit dropped (a weak-motor fault), what
    /// the wheels can have braked to since at their acceleration limit.
    wheel_allowance_cm_s: Vec<f64>,
    /// When each robot last touched anything.
    last_touch_s: Vec<f64>,
    first: Option<Violation>,
    steps_checked: u64,
}

impl InvariantCheck {
    /// A check that has seen no step yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// The first violation, if any.
    pub fn violation(&self) -> Option<&Violation> {
        self.first.as_ref()
    }

    /// Check the simulation as it is now (tests that change a state by hand).
    pub fn record_now(&mut self, sim: &Simulation) {
        if self.first.is_none() {
            self.first = self.check(sim);
        }
    }

    /// Steps checked so far.
    pub fn steps_checked(&self) -> u64 {
        self.steps_checked
    }

    fn check(&mut self, sim: &Simulation) -> Option<Violation> {
        let time_s = sim.time_s();
        let arena = &sim.spec.file.arena;
        let violation = |robot, quantity: &str, value: f64, limit: f64| {
            Some(Violation {
                time_s,
                robot,
                quantity: quantity.to_owned(),
                value,
                limit,
            })
        };
        self.energy_before.resize(sim.robot_count(), 0.0);
        self.wheel_allowance_cm_s
            .resize(sim.robot_count(), f64::INFINITY);
        self.last_touch_s
            .resize(sim.robot_count(), f64::NEG_INFINITY);
        for (robot, other, depth_cm) in sim.scene.open_depths() {
            self.last_touch_s[robot] = time_s;
            if let ContactParty::Robot(j) = other {
                self.last_touch_s[j] = time_s;
            }
            if depth_cm > OVERLAP_TOLERANCE_CM {
                let what = match other {
                    ContactParty::Robot(j) => format!("overlap with robot {j} (cm)"),
                    ContactParty::Wall => "overlap with a wall (cm)".to_owned(),
                    ContactParty::Obstacle => "overlap with an obstacle (cm)".to_owned(),
                };
                return violation(robot, &what, depth_cm, OVERLAP_TOLERANCE_CM);
            }
        }
        for i in 0..sim.robot_count() {
            let body = sim.scene.body(i);
            let p = body.translation();
            let v = body.linvel();
            let state = [p.x, p.y, body.rotation().angle(), v.x, v.y, body.angvel()];
            if let Some(bad) = state.iter().find(|x| !x.is_finite()) {
                return violation(i, "pose or velocity (finite)", f64::from(*bad), f64::MAX);
            }
            let energy = sim.energy_used(i);
            if !energy.is_finite() {
                return violation(i, "energy used (finite)", energy, f64::MAX);
            }
            // Only a regenerating motor gives energy back.
            let regenerates = sim.scene.robots[i].drive.limits.regenerative_braking;
            if energy < self.energy_before[i] && !regenerates {
                return violation(
                    i,
                    "energy used (never decreasing)",
                    energy,
                    self.energy_before[i],
                );
            }
            self.energy_before[i] = energy;
            let limits = &sim.scene.robots[i].drive.limits;
            // A lowered limit is reached at the acceleration limit.
            let dt = sim.spec.dt_s();
            let limit_now = f64::from(limits.max_wheel_speed_cm_s);
            let previous = self.wheel_allowance_cm_s[i];
            let braked = if previous.is_finite() {
                previous - f64::from(limits.ramp_accel_cm_s2()) * dt
            } else {
                limit_now
            };
            self.wheel_allowance_cm_s[i] = braked.max(limit_now);
            let radius = f64::from(limits.radius_cm);
            let (x, y) = (f64::from(p.x), f64::from(p.y));
            let inside = radius - OVERLAP_TOLERANCE_CM;
            let outside = [
                (x, inside),
                (arena.width_cm - x, inside),
                (y, inside),
                (arena.height_cm - y, inside),
            ];
            if let Some((clearance, limit)) = outside.iter().find(|(c, l)| c < l) {
                return violation(
                    i,
                    "distance of the centre from the arena's edge (cm)",
                    *clearance,
                    *limit,
                );
            }
            if matches!(sim.command(i), Command::Drive(_))
                && time_s - self.last_touch_s[i] > CONTACT_GRACE_S
                && sim.stats(i).exhausted_at_s.is_none()
            {
                let [left, right] = wheel_ground_speeds(body, limits.wheel_base_cm);
                let fastest = f64::from(left.abs().max(right.abs()));
                let max = self.wheel_allowance_cm_s[i];
                let limit = max * (1.0 + WHEEL_SPEED_TOLERANCE) + WHEEL_SPEED_SLACK_CM_S;
                if fastest > limit {
                    return violation(i, "driven wheel ground speed (cm/s)", fastest, limit);
                }
            }
        }
        None
    }
}

impl RunLog for InvariantCheck {
    fn record(&mut self, sim: &Simulation) -> Result<()> {
        if self.first.is_none() {
            self.steps_checked += 1;
            self.first = self.check(sim);
        }
        Ok(())
    }
}
