//! Where the wheels meet the ground: the body's axes, each wheel's ground speed, and the rolling-resistance impulses the two wheels share.

use rapier2d::prelude::*;

/// Gauss-Seidel sweeps over the two wheels' rolling resistance.
const ROLLING_ITERATIONS: usize = 4;

/// A heading (with its left normal) turned by `angle_rad`.
pub(super) fn turned_by(heading: Vector, normal: Vector, angle_rad: f32) -> Vector {
    if angle_rad == 0.0 {
        // What the turn below gives for no turn, without the sine and cosine.
        return heading;
    }
    let (sin, cos) = angle_rad.sin_cos();
    heading * cos + normal * sin
}

/// Heading unit vector and its left normal for a body.
pub(super) fn body_axes(body: &RigidBody) -> (Vector, Vector) {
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
pub(super) fn rolling_impulses(speeds: [f32; 2], own: f32, cross: f32, cap: f32) -> [f32; 2] {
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

#[cfg(test)]
mod tests {
    use super::*;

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
}
