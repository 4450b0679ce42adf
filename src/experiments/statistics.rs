//! Descriptive statistics and the paired-difference confidence interval.

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Describe {
    pub n: usize,
    pub median: Option<f64>,
    pub mean: Option<f64>,
    /// Sample standard deviation (n - 1).
    pub std: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
}

pub fn describe(values: &[f64]) -> Describe {
    let n = values.len();
    if n == 0 {
        return Describe {
            n,
            median: None,
            mean: None,
            std: None,
            min: None,
            max: None,
        };
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let median = if n % 2 == 1 {
        sorted[n / 2]
    } else {
        0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
    };
    let mean = values.iter().sum::<f64>() / n as f64;
    let std = (n > 1)
        .then(|| (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt());
    Describe {
        n,
        median: Some(median),
        mean: Some(mean),
        std,
        min: Some(sorted[0]),
        max: Some(sorted[n - 1]),
    }
}

/// Two-sided 95% Student-t quantile for `df` degrees of freedom.
pub fn t_quantile_975(df: usize) -> f64 {
    const TABLE: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042,
    ];
    match df {
        0 => f64::NAN,
        1..=30 => TABLE[df - 1],
        31..=40 => 2.021,
        41..=60 => 2.000,
        61..=120 => 1.980,
        _ => 1.960,
    }
}

/// Mean of paired differences with its 95% confidence interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PairedDifference {
    pub pairs: usize,
    pub mean_difference: Option<f64>,
    pub ci95_low: Option<f64>,
    pub ci95_high: Option<f64>,
}

pub fn paired_difference(differences: &[f64]) -> PairedDifference {
    let d = describe(differences);
    let half = match (d.std, d.n) {
        (Some(std), n) if n > 1 => Some(t_quantile_975(n - 1) * std / (n as f64).sqrt()),
        _ => None,
    };
    PairedDifference {
        pairs: d.n,
        mean_difference: d.mean,
        ci95_low: d.mean.zip(half).map(|(m, h)| m - h),
        ci95_high: d.mean.zip(half).map(|(m, h)| m + h),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn describe_small_sample() {
        let d = describe(&[3.0, 1.0, 2.0, 10.0]);
        assert_eq!(d.median, Some(2.5));
        assert_eq!(d.mean, Some(4.0));
        assert!((d.std.unwrap() - 4.0824829).abs() < 1e-6);
        assert_eq!((d.min, d.max), (Some(1.0), Some(10.0)));
        assert_eq!(describe(&[]).median, None);
    }

    #[test]
    fn paired_ci_contains_mean() {
        let p = paired_difference(&[-1.0, -2.0, -3.0, -2.0]);
        assert_eq!(p.mean_difference, Some(-2.0));
        let (lo, hi) = (p.ci95_low.unwrap(), p.ci95_high.unwrap());
        assert!(lo < -2.0 && hi > -2.0 && hi < 0.0);
    }
}
