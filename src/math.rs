//! Elementary functions for the simulation: the standard library's by default, the `libm` crate's (the same bits on every machine) with the `enhanced-determinism` feature.
//!
//! `f64::sin` and friends call the platform's C library, which may pick a
//! different implementation per CPU (with or without FMA); rapier and parry
//! switch to `libm` under their own `enhanced-determinism`, and so does
//! corral here.

macro_rules! unary {
    ($($name:ident),*) => {$(
        #[doc = concat!("`f64::", stringify!($name), "`, or `libm::", stringify!($name), "` with `enhanced-determinism`.")]
        #[inline]
        pub fn $name(x: f64) -> f64 {
            #[cfg(feature = "enhanced-determinism")]
            {
                libm::$name(x)
            }
            #[cfg(not(feature = "enhanced-determinism"))]
            {
                x.$name()
            }
        }
    )*};
}

unary!(sin, cos, asin, exp);

/// The angle of (x, y), as `y.atan2(x)`.
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    #[cfg(feature = "enhanced-determinism")]
    {
        libm::atan2(y, x)
    }
    #[cfg(not(feature = "enhanced-determinism"))]
    {
        y.atan2(x)
    }
}

/// sqrt(x² + y²), as `x.hypot(y)`.
#[inline]
pub fn hypot(x: f64, y: f64) -> f64 {
    #[cfg(feature = "enhanced-determinism")]
    {
        libm::hypot(x, y)
    }
    #[cfg(not(feature = "enhanced-determinism"))]
    {
        x.hypot(y)
    }
}

/// A number as a message shows it: short (`1e308`, `5e-324`, `0.25`),
/// never hundreds of digits.
pub fn short_number(value: f64) -> String {
    let magnitude = value.abs();
    if value.is_finite() && magnitude != 0.0 && !(1e-4..1e9).contains(&magnitude) {
        format!("{value:e}")
    } else {
        format!("{value}")
    }
}

#[cfg(test)]
mod short_number_tests {
    use super::short_number;

    #[test]
    fn extremes_are_short_and_ordinary_numbers_plain() {
        assert_eq!(short_number(1e308), "1e308");
        assert_eq!(short_number(5e-324), "5e-324");
        assert_eq!(short_number(-2.5e12), "-2.5e12");
        assert_eq!(short_number(0.25), "0.25");
        assert_eq!(short_number(600.0), "600");
        assert_eq!(short_number(f64::NAN), "NaN");
    }
}
