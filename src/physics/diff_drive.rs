//! Differential-drive actuator: twist -> limited wheel speeds -> bounded wheel forces on a rigid body.

use rapier2d::prelude::*;

use crate::control::Twist;
use crate::physics::drive_limits::DriveLimits;
use crate::physics::units::{GRAVITY_CM_S2, JOULES_PER_INTERNAL_ENERGY};
use crate::physics::wheel_ground::{body_axes, rolling_impulses, turned_by, wheel_ground_speeds};
use crate::world::EnergyMeter;

/// What the actuator did during one physics step, kept to meter its work afterwards.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DriveStep {
    /// Traction force of each wheel along the heading (internal units).
    pub force: [f32; 2],
    /// Each wheel's ground speed at the start of the step.
    pub ground_speed_before_cm_s: [f32; 2],
    /// Whether the motors were on (off, they draw nothing at all).
    pub driven: bool,
}

/// The drive state of one robot: wheel-speed setpoints ramped by the acceleration limit.
#[derive(Debug, Clone, PartialEq)]
pub struct DiffDrive {
    /// The robot's limits.
    pub limits: DriveLimits,
    /// Current wheel speed setpoints (left, right), cm/s.
    pub wheel_speed_cm_s: [f32; 2],
    /// What the last step did: wheel speeds, forces and energy.
    pub last_step: DriveStep,
    /// The speed servo's integral term per wheel (internal force units).
    pub integral_force: [f32; 2],
    /// The proportional part's gain per step, `1 - exp(-dt / tau)`, with
    /// the step it is for (the exponential is taken once per run).
    servo_gain_for: (f32, f32),
}

/// Integral gain of the wheel-speed servo, 1/s^2 (per kg on the wheel): a
/// stalled wheel 30 cm/s below its setpoint winds up to a 1 N limit in
/// about 0.2 s on a 0.3 kg robot.
const DRIVE_INTEGRAL_GAIN_PER_S2: f32 = 100.0;

/// Time constant of the wheel-speed servo's proportional part, s: what a
/// wheel falls short of its setpoint decays as `exp(-t / SERVO_TIME_CONSTANT_S)`
/// on a free robot, at any step. Chosen by measurement
/// (`examples/step_convergence.rs`): at 0.02 s a struck target's slide at
/// dt 1/60 is within 10% of its value at 1/960, and a pushing pair runs at
/// the same speed within 1% at dt 1/60 and 1/240.
pub const SERVO_TIME_CONSTANT_S: f64 = 0.02;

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

impl DiffDrive {
    /// A drive at rest with `limits`.
    pub fn new(limits: DriveLimits) -> Self {
        Self {
            limits,
            wheel_speed_cm_s: [0.0; 2],
            integral_force: [0.0; 2],
            last_step: DriveStep::default(),
            servo_gain_for: (0.0, 0.0),
        }
    }

    /// The share of a shortfall the proportional part removes in one step
    /// of `dt_s`: `1 - exp(-dt / SERVO_TIME_CONSTANT_S)`.
    fn servo_gain(&mut self, dt_s: f32) -> f32 {
        if self.servo_gain_for.0 != dt_s {
            let gain = 1.0 - crate::math::exp(-f64::from(dt_s) / SERVO_TIME_CONSTANT_S);
            self.servo_gain_for = (dt_s, gain as f32);
        }
        self.servo_gain_for.1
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
                let raw_shortfall = [0, 1].map(|i| self.wheel_speed_cm_s[i] - speeds[i]);
                let shortfall = raw_shortfall
                    .map(|short| short - short.clamp(-SERVO_DEAD_BAND_CM_S, SERVO_DEAD_BAND_CM_S));
                let max_change = limits.ramp_accel_cm_s2() * dt_s;
                let setpoint_before = self.wheel_speed_cm_s;
                for (setpoint, wanted) in self.wheel_speed_cm_s.iter_mut().zip(wanted) {
                    *setpoint += (wanted - *setpoint).clamp(-max_change, max_change);
                }
                let [left_set, right_set] = self.wheel_speed_cm_s;
                let forward_set = 0.5 * (left_set + right_set);
                let angular_set = (right_set - left_set) / limits.wheel_base_cm;
                // The speed servo's proportional part: the setpoint's change
                // and the rolling resistance are fed forward, so a free
                // robot meets its setpoint every step, and what the wheels
                // fall short of the last setpoint decays as
                // exp(-t / SERVO_TIME_CONSTANT_S) whatever the step. A gain
                // of m / dt instead, one step to the setpoint at every dt,
                // left a pushing robot short of its setpoint by F dt / m:
                // a pair pushing at 30 cm/s ran at 27.2 cm/s at dt 1/60
                // and 29.1 at 1/240, and a struck target braked harder at
                // larger steps.
                let gain = self.servo_gain(dt_s);
                let [left_before, right_before] = setpoint_before;
                let forward_before = 0.5 * (left_before + right_before);
                let angular_before = (right_before - left_before) / limits.wheel_base_cm;
                let forward_goal =
                    forward + (forward_set - forward_before) + gain * (forward_before - forward);
                let angular_goal =
                    angular + (angular_set - angular_before) + gain * (angular_before - angular);
                let force_sum = mass * (forward_goal - forward_after_rolling) / dt_s;
                let torque = inertia * (angular_goal - angular_after_rolling) / dt_s;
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
                    // (Unwinding ignores the dead band: a wound term held
                    // a robot that a push had left at up to the band's
                    // speed, 0.1 cm/s, creeping for good.)
                    if raw_shortfall[i] * wound < 0.0 {
                        integral = wound + 0.5 * mass * gain * raw_shortfall[i] / dt_s;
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
        // Traction and rolling resistance are held over the whole step, so
        // a wheel's speed changes evenly from its speed at the start (not
        // after the rolling resistance, which undercounted a steady push by
        // c g dt / 2v) to its speed at the end.
        self.last_step.ground_speed_before_cm_s = speeds;
        self.last_step.driven = command.is_some();
    }

    /// Energy drawn by the motors in the last step (internal units), from
    /// the wheel forces and the wheels' mean ground speed over the step,
    /// `W_i = F_i * (u_i,before + u_i,after) / 2 * dt`, metered as
    /// [`DriveLimits::meter`] says:
    /// - mechanical: `sum |W_i| / efficiency`;
    /// - electrical: each motor's electrical energy `E_i = W_i + I_i^2 R dt`
    ///   with `I_i = F_i r / k_t`, plus `P_electronics dt`. A generating
    ///   motor (`E_i < 0`) charges the battery by `eta * |E_i|` with
    ///   regenerative braking (the step's draw is then negative) and costs
    ///   nothing without it, where the drive still pays the copper losses
    ///   of braking (`max(W_i, 0) + I_i^2 R dt`). The forces are held over
    ///   the step, so the copper losses are exact.
    pub fn drawn_energy(&self, body_after: &RigidBody, dt_s: f32) -> f64 {
        let after = wheel_ground_speeds(body_after, self.limits.wheel_base_cm);
        let step = &self.last_step;
        let work = |i: usize| {
            f64::from(step.force[i])
                * 0.5
                * f64::from(step.ground_speed_before_cm_s[i] + after[i])
                * f64::from(dt_s)
        };
        let limits = &self.limits;
        match limits.meter {
            EnergyMeter::Mechanical => {
                (work(0).abs() + work(1).abs()) / f64::from(limits.drive_efficiency)
            }
            EnergyMeter::Electrical => {
                let dt = f64::from(dt_s);
                let electronics_j = limits.electronics_power_w * dt;
                if !step.driven {
                    return electronics_j / JOULES_PER_INTERNAL_ENERGY;
                }
                let mut drawn_j = electronics_j;
                for i in 0..2 {
                    let current_a = f64::from(step.force[i]) * limits.amps_per_force;
                    let copper_j = current_a * current_a * limits.winding_resistance_ohm * dt;
                    let mechanical_j = work(i) * JOULES_PER_INTERNAL_ENERGY;
                    drawn_j += if limits.regenerative_braking {
                        let electrical_j = mechanical_j + copper_j;
                        if electrical_j < 0.0 {
                            electrical_j * limits.regeneration_efficiency
                        } else {
                            electrical_j
                        }
                    } else {
                        copper_j + mechanical_j.max(0.0)
                    };
                }
                drawn_j / JOULES_PER_INTERNAL_ENERGY
            }
        }
    }
}
