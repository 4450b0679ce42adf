//! Conversions between the world file's units and the simulator's internal ones.
//!
//! Inside the physics, length is in cm, time in s and mass in kg, so force is
//! in kg*cm/s^2 (0.01 N) and energy in kg*cm^2/s^2 (1e-4 J).

/// Standard gravity in cm/s^2 (for friction and rolling-resistance limits).
pub const GRAVITY_CM_S2: f32 = 981.0;
/// Internal force units per newton.
pub const FORCE_PER_NEWTON: f32 = 100.0;
/// Joules per internal energy unit.
pub const JOULES_PER_INTERNAL_ENERGY: f64 = 1e-4;
