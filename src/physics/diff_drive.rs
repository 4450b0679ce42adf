//! Differential-drive actuator: twist -> limited wheel speeds -> bounded wheel forces on a rigid body.

use rapier2d::prelude::*;

use crate::control::Twist;
use crate::physics::units::{FORCE_PER_NEWTON, GRAVITY_CM_S2};
use crate::world::RobotModelFile;

/// The physical limits of one robot's drive, in internal units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveLimits {
    pub radius_cm: f32,
    pub mass_kg: f32,
    pub wheel_base_cm: f32,
    pub max_wheel_speed_cm_s: f32,
    pub max_wheel_accel_cm_s2: f32,
    /// Per wheel, internal force units.
    pub max_force: f32,
    pub lateral_grip: f32,
    pub rolling_resistance: f32,
    pub drive_efficiency: f32,
}

impl DriveLimits {
    pub fn from_model(model: &RobotModelFile) -> Self {
        Self {
            radius_cm: model.radius_cm as f32,
            mass_kg: model.mass_kg as f32,
            wheel_base_cm: model.wheel_base_cm as f32,
            max_wheel_speed_cm_s: model.max_wheel_speed_cm_s as f32,
            max_wheel_accel_cm_s2: model.max_wheel_accel_cm_s2 as f32,
            max_force: model.max_drive_force_n as f32 * FORCE_PER_NEWTON,
            lateral_grip: model.lateral_grip as f32,
            rolling_resistance: model.rolling_resistance as f32,
            drive_efficiency: model.drive_efficiency as f32,
        }
    }

    /// Largest traction force of one wheel, internal units: the motor's
    /// force limit, or tyre-ground friction (the grip coefficient times the
    /// wheel's half of the weight), whichever is lower.
    pub fn traction_limit(&self) -> f32 {
        self.max_force
            .min(self.lateral_grip * 0.5 * self.mass_kg * GRAVITY_CM_S2)
    }

    /// Largest sideways grip force of the tyres, internal units: Coulomb
    /// friction, the grip coefficient times the weight.
    pub fn grip_limit(&self) -> f32 {
        self.lateral_grip * self.mass_kg * GRAVITY_CM_S2
    }

    /// Yaw inertia of a uniform disc, kg*cm^2.
    pub fn inertia(&self) -> f32 {
        0.5 * self.mass_kg * self.radius_cm * self.radius_cm
    }

    /// Wheel speeds (left, right) for a twist, scaled together so the faster
    /// wheel respects the speed limit and the path's curvature is kept.
    pub fn wheel_speeds_for(&self, twist: Twist) -> [f32; 2] {
        let half_base = 0.5 * self.wheel_base_cm;
        let v = twist.v_cm_s as f32;
        let omega = twist.omega_rad_s as f32;
        let (left, right) = (v - omega * half_base, v + omega * half_base);
        let fastest = left.abs().max(right.abs());
        if fastest > self.max_wheel_speed_cm_s {
            let scale = self.max_wheel_speed_cm_s / fastest;
            [left * scale, right * scale]
        } else {
            [left, right]
        }
    }
}

/// What the actuator did during one physics step, kept to meter its work afterwards.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DriveStep {
    /// Traction force of each wheel along the heading (internal units).
    pub force: [f32; 2],
    /// Each wheel's ground speed just before the traction impulse.
    pub ground_speed_before_cm_s: [f32; 2],
}

/// The drive state of one robot: wheel-speed setpoints ramped by the acceleration limit.
#[derive(Debug, Clone, PartialEq)]
pub struct DiffDrive {
    pub limits: DriveLimits,
    /// Current wheel speed setpoints (left, right), cm/s.
    pub wheel_speed_cm_s: [f32; 2],
    pub last_step: DriveStep,
    /// The speed servo's integral term per wheel (internal force units).
    pub integral_force: [f32; 2],
}

/// Gauss-Seidel sweeps over the two wheels' rolling resistance.
const ROLLING_ITERATIONS: usize = 4;

/// Integral gain of the wheel-speed servo, 1/s^2 (per kg on the wheel): a
/// stalled wheel 30 cm/s below its setpoint winds up to a 1 N limit in
/// about 0.2 s on a 0.3 kg robot.
const DRIVE_INTEGRAL_GAIN_PER_S2: f32 = 100.0;

/// Wheel-speed shortfall the servo's integral ignores, cm/s.
const SERVO_DEAD_BAND_CM_S: f32 = 0.1;

/// Where a robot's sideways tyre grip is solved this step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GripSolve {
    /// In rapier's velocity solver, as a joint motor next to the contacts.
    InSolver,
    /// By the drive, on the body alone (nothing can push the robot this step).
    OnBody,
}

/// A heading (with its left normal) turned by `angle_rad`.
fn turned_by(heading: Vector, normal: Vector, angle_rad: f32) -> Vector {
    if angle_rad == 0.0 {
        // What the turn below gives for no turn, without the sine and cosine.
        return heading;
    }
    let (sin, cos) = angle_rad.sin_cos();
    heading * cos + normal * sin
}

/// Heading unit vector and its left normal for a body.
fn body_axes(body: &RigidBody) -> (Vector, Vector) {
    let rotation = body.rotation();
    let heading = Vector::new(rotation.cos(), rotation.sin());
    (heading, Vector::new(-heading.y, heading.x))
}

/// Ground speeds (left, right) of the wheel contacts along the heading.
pub fn wheel_ground_speeds(body: &RigidBody, wheel_base_cm: f32) -> [f32; 2] {
    let (heading, _) = body_axes(body);
    let forward = body.linvel().dot(heading);
    let spin = body.angvel() * 0.5 * wheel_base_cm;
    [forward - spin, forward + spin]
}

/// The two wheels' rolling-resistance impulses for wheel ground speeds
/// `speeds`: projected Gauss-Seidel sweeps of `r_i <- clamp(r_i - u_i / own)`
/// with `u_i` the wheel's speed after both impulses (`own`, `cross`: the
/// wheel's response to its own and the other wheel's impulse), each impulse
/// within `cap`, until a sweep changes nothing or after
/// [`ROLLING_ITERATIONS`] sweeps.
///
/// A rolling wheel is almost always at its bound. Where the division cannot
/// change the clamped result, it is skipped: a wheel at a bound whose speed
/// pushes it further out stays there, and a first update from zero whose
/// speed is more than `own * cap` reaches the bound. Both give the same bits
/// as the division and clamp would (`rolling_impulses_match_the_plain_sweeps`).
fn rolling_impulses(speeds: [f32; 2], own: f32, cross: f32, cap: f32) -> [f32; 2] {
    // For a normal positive bound, a speed above this is above own * cap
    // whatever the rounding of the product, so its quotient is at least cap.
    let saturating = own * cap * (1.0 + 1.0e-4);
    let shortcuts = cap > 0.0 && (own * cap).is_normal() && saturating.is_finite();
    let update = |r: f32, now: f32| {
        if shortcuts {
            if (r == -cap && now >= 0.0) || (r == 0.0 && now > saturating) {
                return -cap;
            }
            if (r == cap && now <= 0.0) || (r == 0.0 && now < -saturating) {
                return cap;
            }
        }
        (r - now / own).clamp(-cap, cap)
    };
    let mut rolling = [0.0_f32; 2];
    for _ in 0..ROLLING_ITERATIONS {
        let before = rolling;
        for i in 0..2 {
            let now = speeds[i] + own * rolling[i] + cross * rolling[1 - i];
            rolling[i] = update(rolling[i], now);
        }
        // A sweep that changed nothing is a fixed point: the remaining
        // sweeps would repeat it (usually both wheels at the cap).
        if rolling.map(f32::to_bits) == before.map(f32::to_bits) {
            break;
        }
    }
    rolling
}

impl DiffDrive {
    pub fn new(limits: DriveLimits) -> Self {
        Self {
            limits,
            wheel_speed_cm_s: [0.0; 2],
            integral_force: [0.0; 2],
            last_step: DriveStep::default(),
        }
    }

    /// Apply one step of rolling resistance and traction to `body` as a force
    /// and a torque held over the step.
    ///
    /// `command` is `None` when the motors are off: the wheels roll freely and
    /// only rolling resistance and lateral grip act. Otherwise the wheel
    /// setpoints move towards the twist's wheel speeds by at most the
    /// acceleration limit, and each wheel pushes with the force that would
    /// make its ground speed meet its setpoint this step, capped by the force limit.
    /// What it did is kept in `last_step`, to meter its work after the step.
    pub fn actuate(
        &mut self,
        body: &mut RigidBody,
        command: Option<Twist>,
        grip: GripSolve,
        dt_s: f32,
    ) {
        let limits = self.limits;
        let mass = limits.mass_kg;
        let inertia = limits.inertia();
        let half_base = 0.5 * limits.wheel_base_cm;
        let (heading, normal) = body_axes(body);
        let velocity = body.linvel();
        let angular = body.angvel();
        let forward = velocity.dot(heading);

        // Rolling resistance acts at each wheel against that wheel's own
        // ground speed, c * m * g / 2 per wheel, and never reverses it (a
        // projected Gauss-Seidel solve of the two coupled wheels, as for
        // friction). On a circle both wheels roll forwards and no spin
        // resistance is charged on top of the forward one.
        let wheel_load = 0.5 * mass * GRAVITY_CM_S2;
        let rolling_cap = limits.rolling_resistance * wheel_load * dt_s;
        let own = 1.0 / mass + half_base * half_base / inertia;
        let cross = 1.0 / mass - half_base * half_base / inertia;
        let speeds = [forward - angular * half_base, forward + angular * half_base];
        let rolling = rolling_impulses(speeds, own, cross, rolling_cap);
        let forward_rolling = rolling[0] + rolling[1];
        let spin_rolling = (rolling[1] - rolling[0]) * half_base;
        let forward_after_rolling = forward + forward_rolling / mass;
        let angular_after_rolling = angular + spin_rolling / inertia;
        let ground_speed_before_cm_s = [
            forward_after_rolling - angular_after_rolling * half_base,
            forward_after_rolling + angular_after_rolling * half_base,
        ];

        let force = match command {
            None => {
                // Free-rolling wheels follow the body.
                self.wheel_speed_cm_s = ground_speed_before_cm_s;
                self.integral_force = [0.0; 2];
                [0.0, 0.0]
            }
            Some(twist) => {
                let wanted = limits.wheel_speeds_for(twist);
                // What the wheels fell short of last step's setpoints.
                // (Below a small dead band a free robot's rounding is not a load.)
                let shortfall = [0, 1].map(|i| {
                    let short = self.wheel_speed_cm_s[i] - speeds[i];
                    short - short.clamp(-SERVO_DEAD_BAND_CM_S, SERVO_DEAD_BAND_CM_S)
                });
                let max_change = limits.max_wheel_accel_cm_s2 * dt_s;
                for (setpoint, wanted) in self.wheel_speed_cm_s.iter_mut().zip(wanted) {
                    *setpoint += (wanted - *setpoint).clamp(-max_change, max_change);
                }
                let [left_set, right_set] = self.wheel_speed_cm_s;
                let forward_set = 0.5 * (left_set + right_set);
                let angular_set = (right_set - left_set) / limits.wheel_base_cm;
                let force_sum = mass * (forward_set - forward_after_rolling) / dt_s;
                let torque = inertia * (angular_set - angular_after_rolling) / dt_s;
                let force_difference = torque / half_base;
                let max_force = limits.traction_limit();
                let proportional = [
                    0.5 * (force_sum - force_difference),
                    0.5 * (force_sum + force_difference),
                ];
                // The speed servo: the proportional part meets the setpoint
                // in one step when the robot is free; the integral part winds
                // up on what a steady load (a push, a wall) kept it from, so a loaded wheel
                // ends at its force limit or its setpoint whatever the step.
                // When a wheel overshoots its setpoint in the direction the
                // integral pushes, the load it held is gone (a wall left
                // behind): the overshoot comes off the integral at once, as
                // the proportional part would, and never past zero. Without
                // this the wound-up term drove a robot leaving a wall up to
                // a quarter above its wheel-speed limit for seconds (found
                // by `corral run --check-invariants`).
                let mut force = [0.0; 2];
                for i in 0..2 {
                    let wound = self.integral_force[i];
                    let mut integral =
                        wound + DRIVE_INTEGRAL_GAIN_PER_S2 * 0.5 * mass * shortfall[i] * dt_s;
                    if shortfall[i] * wound < 0.0 {
                        integral = wound + 0.5 * mass * shortfall[i] / dt_s;
                        if integral * wound < 0.0 {
                            integral = 0.0;
                        }
                    }
                    self.integral_force[i] = integral.clamp(-max_force, max_force);
                    force[i] =
                        (proportional[i] + self.integral_force[i]).clamp(-max_force, max_force);
                }
                force
            }
        };

        let traction_impulse = (force[0] + force[1]) * dt_s;
        let torque_impulse = spin_rolling + (force[1] - force[0]) * half_base * dt_s;
        let mut impulse = heading * (forward_rolling + traction_impulse);
        if grip == GripSolve::OnBody {
            // Nothing touches the robot: the tyres' sideways grip turns the
            // velocity with the heading over the step and leaves no sideways
            // speed, as the joint motor would, within the grip limit.
            let forward_after = forward_after_rolling + traction_impulse / mass;
            let angular_after = angular_after_rolling + (torque_impulse - spin_rolling) / inertia;
            let turned = turned_by(heading, normal, angular_after * dt_s);
            let wanted = turned * forward_after;
            let mut grip_impulse = mass * (wanted - velocity) - impulse;
            let limit = limits.grip_limit() * dt_s;
            // Free robots are almost never near the bound: the square root
            // is only taken within a margin of it (the test is then exact).
            if grip_impulse.length_squared() > 0.99 * limit * limit {
                let size = grip_impulse.length();
                if size > limit {
                    grip_impulse *= limit / size;
                }
            }
            impulse += grip_impulse;
        }
        // Applied as a force and torque held over the step, so rapier spreads
        // them over its substeps like the contact and grip forces they meet.
        // (One impulse at the start of the step kicked a pushing robot ahead
        // of the contact solve, and the pair crept forward every step.)
        body.reset_forces(false);
        body.reset_torques(false);
        body.add_force(impulse / dt_s, true);
        body.add_torque(torque_impulse / dt_s, true);
        self.last_step.force = force;
        self.last_step.ground_speed_before_cm_s = ground_speed_before_cm_s;
    }

    /// Energy drawn by the motors in the last step (internal units), from the
    /// wheel forces and the wheels' mean ground speed over the step:
    /// `sum |F_i * (u_i,before + u_i,after) / 2| * dt / efficiency`.
    pub fn drawn_energy(&self, body_after: &RigidBody, dt_s: f32) -> f64 {
        let after = wheel_ground_speeds(body_after, self.limits.wheel_base_cm);
        let step = &self.last_step;
        let work: f32 = (0..2)
            .map(|i| {
                (step.force[i] * 0.5 * (step.ground_speed_before_cm_s[i] + after[i])).abs() * dt_s
            })
            .sum();
        f64::from(work / self.limits.drive_efficiency)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> DriveLimits {
        DriveLimits::from_model(&RobotModelFile::default())
    }

    #[test]
    fn wheel_speeds_keep_curvature_when_clamped() {
        let limits = limits();
        let twist = Twist {
            v_cm_s: 100.0,
            omega_rad_s: 2.0,
        };
        let [left, right] = limits.wheel_speeds_for(twist);
        assert!((right - limits.max_wheel_speed_cm_s).abs() < 1e-4);
        let curvature = (right - left) / limits.wheel_base_cm / (0.5 * (left + right));
        assert!((curvature - 0.02).abs() < 1e-5, "{curvature}");
    }

    /// The sweeps as they were written before the shortcuts: every update divides.
    fn plain_sweeps(speeds: [f32; 2], own: f32, cross: f32, cap: f32) -> [f32; 2] {
        let mut rolling = [0.0_f32; 2];
        for _ in 0..ROLLING_ITERATIONS {
            let before = rolling;
            for i in 0..2 {
                let now = speeds[i] + own * rolling[i] + cross * rolling[1 - i];
                rolling[i] = (rolling[i] - now / own).clamp(-cap, cap);
            }
            if rolling.map(f32::to_bits) == before.map(f32::to_bits) {
                break;
            }
        }
        rolling
    }

    proptest::proptest! {
        #[test]
        fn rolling_impulses_match_the_plain_sweeps(
            left in proptest::prop_oneof![-60.0f32..60.0, -1.0f32..1.0, proptest::num::f32::ANY],
            right in proptest::prop_oneof![-60.0f32..60.0, -1.0f32..1.0, proptest::num::f32::ANY],
            own in proptest::prop_oneof![1.0f32..20.0, proptest::num::f32::POSITIVE],
            cross in -20.0f32..20.0,
            cap in proptest::prop_oneof![0.0f32..0.2, proptest::num::f32::POSITIVE | proptest::num::f32::ZERO],
        ) {
            // Speeds right at the bound and a few ulps below it, where
            // rounding decides.
            let at_bound = own * cap;
            let below = |ulps: u32| f32::from_bits(at_bound.to_bits().saturating_sub(ulps));
            for speeds in [
                [left, right],
                [at_bound, -at_bound],
                [below(1), -below(2)],
                [below(3), right],
                [left, at_bound * 1.0001],
            ] {
                let fast = rolling_impulses(speeds, own, cross, cap).map(f32::to_bits);
                let plain = plain_sweeps(speeds, own, cross, cap).map(f32::to_bits);
                proptest::prop_assert_eq!(fast, plain, "speeds {:?}", speeds);
            }
        }
    }

    #[test]
    fn spin_in_place_uses_opposite_wheels() {
        let [left, right] = limits().wheel_speeds_for(Twist {
            v_cm_s: 0.0,
            omega_rad_s: 1.0,
        });
        assert!((left + right).abs() < 1e-6 && right > 0.0);
    }
}
