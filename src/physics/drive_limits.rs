//! The physical limits of one robot's drive: wheel speed and acceleration, traction and grip, and the wheel speeds a twist asks for.

use crate::control::Twist;
use crate::physics::units::{FORCE_PER_NEWTON, GRAVITY_CM_S2};
use crate::world::{EnergyMeter, RobotModelFile};

/// The physical limits of one robot's drive, in internal units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveLimits {
    /// Body radius, cm.
    pub radius_cm: f32,
    /// Mass, kg.
    pub mass_kg: f32,
    /// Distance between the wheels, cm.
    pub wheel_base_cm: f32,
    /// Wheel speed limit, cm/s.
    pub max_wheel_speed_cm_s: f32,
    /// Wheel acceleration limit, cm/s^2.
    pub max_wheel_accel_cm_s2: f32,
    /// Per wheel, internal force units.
    pub max_force: f32,
    /// Tyre-ground friction coefficient.
    pub lateral_grip: f32,
    /// Rolling-resistance coefficient.
    pub rolling_resistance: f32,
    /// Share of drawn energy that becomes wheel work (mechanical meter).
    pub drive_efficiency: f32,
    /// How the motors' drawn energy is metered, and the motor model's
    /// constants for the electrical meter.
    pub meter: EnergyMeter,
    /// Amperes per unit of internal wheel force: wheel radius / k_t.
    pub amps_per_force: f64,
    /// Motor winding resistance R, ohm.
    pub winding_resistance_ohm: f64,
    /// Constant draw of the electronics, W.
    pub electronics_power_w: f64,
    /// A generating motor charges the battery.
    pub regenerative_braking: bool,
    /// Share of a generating motor's electrical power the battery takes back.
    pub regeneration_efficiency: f64,
}

impl DriveLimits {
    /// Limits of a robot with the paper's mechanical meter; see [`DriveLimits::with_meter`].
    pub fn from_model(model: &RobotModelFile) -> Self {
        Self::with_meter(model, EnergyMeter::Mechanical)
    }

    /// The limits of `model`, metered by `meter`.
    pub fn with_meter(model: &RobotModelFile, meter: EnergyMeter) -> Self {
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
            meter,
            // Internal force is 0.01 N, the wheel radius cm / 100 m.
            amps_per_force: (0.01 * model.wheel_radius_cm * 0.01)
                / model.motor.torque_constant_n_m_per_a,
            winding_resistance_ohm: model.motor.winding_resistance_ohm,
            electronics_power_w: model.motor.electronics_power_w,
            regenerative_braking: model.motor.regenerative_braking,
            regeneration_efficiency: model.motor.regeneration_efficiency,
        }
    }

    /// Largest traction force of one wheel, internal units: the motor's
    /// force limit, or tyre-ground friction (the grip coefficient times the
    /// wheel's half of the weight), whichever is lower.
    pub fn traction_limit(&self) -> f32 {
        self.max_force
            .min(self.lateral_grip * 0.5 * self.mass_kg * GRAVITY_CM_S2)
    }

    /// How fast a wheel's setpoint may ramp, cm/s^2: the acceleration
    /// limit, or the acceleration the two wheels' traction limits give the
    /// robot against its rolling resistance, whichever is lower. A setpoint
    /// ramped faster than the body can follow left the speed servo short
    /// for steps on end; its integral wound up on that shortfall and drove
    /// the golden strike's hunter (10000 cm/s^2 asked, 647 possible) to
    /// 30.74 cm/s against its 30 cm/s limit.
    pub fn ramp_accel_cm_s2(&self) -> f32 {
        let traction = (2.0 * self.traction_limit()
            - self.rolling_resistance * self.mass_kg * GRAVITY_CM_S2)
            / self.mass_kg;
        if traction > 0.0 {
            self.max_wheel_accel_cm_s2.min(traction)
        } else {
            self.max_wheel_accel_cm_s2
        }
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

    #[test]
    fn spin_in_place_uses_opposite_wheels() {
        let [left, right] = limits().wheel_speeds_for(Twist {
            v_cm_s: 0.0,
            omega_rad_s: 1.0,
        });
        assert!((left + right).abs() < 1e-6 && right > 0.0);
    }
}
