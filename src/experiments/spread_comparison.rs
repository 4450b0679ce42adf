//! Is one contender steadier than another: the Brown-Forsythe test of equal spread and a bootstrap interval of the difference in standard deviations.
//!
//! "Steadier" is a claim about spread, so it gets a test of spread. The
//! Brown-Forsythe test (Levene's test about the median) is robust to the
//! skew capture times have; the bootstrap interval says how large the
//! difference in standard deviations may be. Both use captured trials
//! only: a timeout's time is the limit, not a capture time.

use rand::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};

use crate::experiments::statistics::describe;

/// Bootstrap resamples behind the interval.
pub const BOOTSTRAP_RESAMPLES: usize = 2000;

/// The bootstrap's own seed: fixed, so the interval is a function of the
/// data alone (and merged shards print what one run prints).
const BOOTSTRAP_SEED: u64 = 0x5eed_b007;

/// The spread of two samples compared.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpreadComparison {
    /// Standard deviation of the first sample.
    pub std_first: f64,
    /// Standard deviation of the second.
    pub std_second: f64,
    /// `std_first - std_second`.
    pub std_difference: f64,
    /// Lower end of its bootstrap 95% interval (percentile method,
    /// each sample resampled on its own).
    pub ci95_low: f64,
    /// Upper end of that interval.
    pub ci95_high: f64,
    /// The Brown-Forsythe statistic, F with 1 and n - 2 degrees of freedom.
    pub brown_forsythe_f: f64,
    /// Its p-value.
    pub p: f64,
}

/// The Brown-Forsythe statistic and p-value for `groups` (each needs two
/// values; `None` when the deviations do not vary within any group).
pub fn brown_forsythe(groups: &[&[f64]]) -> Option<(f64, f64)> {
    use statrs::distribution::{ContinuousCDF, FisherSnedecor};
    if groups.len() < 2 || groups.iter().any(|g| g.len() < 2) {
        return None;
    }
    let deviations: Vec<Vec<f64>> = groups
        .iter()
        .map(|g| {
            let median = describe(g).median.expect("a non-empty group");
            g.iter().map(|x| (x - median).abs()).collect()
        })
        .collect();
    let total: usize = deviations.iter().map(Vec::len).sum();
    let grand = deviations.iter().flatten().sum::<f64>() / total as f64;
    let (mut between, mut within) = (0.0, 0.0);
    for group in &deviations {
        let mean = group.iter().sum::<f64>() / group.len() as f64;
        between += group.len() as f64 * (mean - grand).powi(2);
        within += group.iter().map(|z| (z - mean).powi(2)).sum::<f64>();
    }
    if within <= 0.0 {
        return None;
    }
    let (df_between, df_within) = ((groups.len() - 1) as f64, (total - groups.len()) as f64);
    let f = (between / df_between) / (within / df_within);
    let p = FisherSnedecor::new(df_between, df_within)
        .expect("positive degrees of freedom")
        .sf(f);
    Some((f, p))
}

/// `first` against `second`: their standard deviations, the bootstrap
/// interval of the difference and the Brown-Forsythe test (`None` with
/// fewer than two values in either or nothing to test).
pub fn compare_spread(first: &[f64], second: &[f64]) -> Option<SpreadComparison> {
    let (f, p) = brown_forsythe(&[first, second])?;
    // describe's formula without its sort (the median is not needed):
    // 4000 resamples a comparison would otherwise sort.
    let std = |values: &[f64]| {
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
    };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(BOOTSTRAP_SEED);
    let mut resample = |values: &[f64]| {
        let drawn: Vec<f64> = (0..values.len())
            .map(|_| values[rng.random_range(0..values.len())])
            .collect();
        std(&drawn)
    };
    let mut differences: Vec<f64> = (0..BOOTSTRAP_RESAMPLES)
        .map(|_| resample(first) - resample(second))
        .collect();
    differences.sort_by(f64::total_cmp);
    let at = |q: f64| {
        differences[((q * BOOTSTRAP_RESAMPLES as f64) as usize).min(BOOTSTRAP_RESAMPLES - 1)]
    };
    Some(SpreadComparison {
        std_first: std(first),
        std_second: std(second),
        std_difference: std(first) - std(second),
        ci95_low: at(0.025),
        ci95_high: at(0.975),
        brown_forsythe_f: f,
        p,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brown_forsythe_matches_the_nist_gear_example() {
        // SciPy's `levene` example (center = 'median', the Brown-Forsythe
        // form): three samples of gear diameters.
        let a = [8.88, 9.12, 9.04, 8.98, 9.00, 9.08, 9.01, 8.85, 9.06, 8.99];
        let b = [8.88, 8.95, 9.29, 9.44, 9.15, 9.58, 8.36, 9.18, 8.67, 9.05];
        let c = [8.95, 9.12, 8.95, 8.85, 9.03, 8.84, 9.07, 8.98, 8.86, 8.98];
        let (f, p) = brown_forsythe(&[&a, &b, &c]).unwrap();
        assert!((f - 7.584_952_754_501_659).abs() < 1e-9, "{f}");
        assert!((p - 0.002_431_505_967_249_681).abs() < 1e-9, "{p}");
    }

    #[test]
    fn a_wider_sample_is_found_wider_and_the_interval_holds_the_difference() {
        let narrow: Vec<f64> = (0..60).map(|k| 20.0 + f64::from(k % 7)).collect();
        let wide: Vec<f64> = (0..60).map(|k| 20.0 + 4.0 * f64::from(k % 7)).collect();
        let test = compare_spread(&narrow, &wide).unwrap();
        assert!(test.p < 1e-6, "{test:?}");
        assert!(test.std_difference < 0.0);
        assert!(test.ci95_low < test.std_difference && test.std_difference < test.ci95_high);
        assert!(test.ci95_high < 0.0, "{test:?}");
        // Same spread, shifted: nothing to find.
        let shifted: Vec<f64> = narrow.iter().map(|x| x + 50.0).collect();
        let same = compare_spread(&narrow, &shifted).unwrap();
        assert!(
            same.p > 0.99 && same.ci95_low < 0.0 && same.ci95_high > 0.0,
            "{same:?}"
        );
        // The interval is a function of the data: asked twice, it agrees.
        assert_eq!(
            compare_spread(&narrow, &wide).unwrap().ci95_low.to_bits(),
            test.ci95_low.to_bits()
        );
        assert_eq!(compare_spread(&[1.0], &wide), None);
        // The standard deviations are describe's, to the bit.
        assert_eq!(
            test.std_second.to_bits(),
            describe(&wide).std.unwrap().to_bits()
        );
    }
}
