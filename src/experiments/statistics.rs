//! Descriptive statistics and the paired-difference confidence interval.

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
/// Summary statistics of a sample.
pub struct Describe {
    /// Sample size.
    pub n: usize,
    /// Median (`None` for an empty sample).
    pub median: Option<f64>,
    /// Mean.
    pub mean: Option<f64>,
    /// Sample standard deviation (n - 1).
    pub std: Option<f64>,
    /// Smallest value.
    pub min: Option<f64>,
    /// Largest value.
    pub max: Option<f64>,
}

/// Median, mean, standard deviation, minimum and maximum of `values`.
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

/// Two-sided 95% Student-t quantile for `df` degrees of freedom (statrs).
pub fn t_quantile_975(df: usize) -> f64 {
    use statrs::distribution::{ContinuousCDF, StudentsT};
    if df == 0 {
        return f64::NAN;
    }
    StudentsT::new(0.0, 1.0, df as f64)
        .expect("a t distribution with positive degrees of freedom")
        .inverse_cdf(0.975)
}

/// Two-sided p-value of the Wilcoxon signed-rank test that paired
/// differences are centred on zero. Capture times are skewed, so this
/// rank test stands beside the t interval. Zero differences are dropped
/// (Wilcoxon's convention); tied magnitudes get mid-ranks. Exact (the
/// distribution of the positive rank sum, counted) up to 30 non-zero pairs
/// without ties; otherwise the normal approximation with the tie
/// correction and a continuity correction. `None` without non-zero pairs.
pub fn wilcoxon_signed_rank_p(differences: &[f64]) -> Option<f64> {
    use statrs::distribution::{ContinuousCDF, Normal};
    let mut nonzero: Vec<f64> = differences.iter().copied().filter(|d| *d != 0.0).collect();
    let n = nonzero.len();
    if n == 0 {
        return None;
    }
    nonzero.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
    // Mid-ranks of |d|, and the tie groups' sizes.
    let mut ranks = vec![0.0; n];
    let mut ties = Vec::new();
    let mut i = 0;
    while i < n {
        let mut j = i;
        while j + 1 < n && nonzero[j + 1].abs() == nonzero[i].abs() {
            j += 1;
        }
        let rank = (i + j) as f64 / 2.0 + 1.0;
        ranks[i..=j].fill(rank);
        ties.push(j - i + 1);
        i = j + 1;
    }
    let w_plus: f64 = nonzero
        .iter()
        .zip(&ranks)
        .filter(|(d, _)| **d > 0.0)
        .map(|(_, r)| r)
        .sum();
    let total = (n * (n + 1)) as f64 / 2.0;
    let tied = ties.iter().any(|&t| t > 1);
    if n <= 30 && !tied {
        // counts[s]: the number of sign patterns whose positive ranks sum to s.
        let max = n * (n + 1) / 2;
        let mut counts = vec![0.0_f64; max + 1];
        counts[0] = 1.0;
        for rank in 1..=n {
            for s in (rank..=max).rev() {
                counts[s] += counts[s - rank];
            }
        }
        let all = 2.0_f64.powi(n as i32);
        let low = w_plus.min(total - w_plus).round() as usize;
        let tail: f64 = counts[..=low].iter().sum::<f64>() / all;
        return Some((2.0 * tail).min(1.0));
    }
    let mean = total / 2.0;
    let tie_term: f64 = ties.iter().map(|&t| (t * t * t - t) as f64).sum::<f64>() / 48.0;
    let variance = (n * (n + 1) * (2 * n + 1)) as f64 / 24.0 - tie_term;
    if variance <= 0.0 {
        return Some(1.0);
    }
    let z = ((w_plus - mean).abs() - 0.5).max(0.0) / variance.sqrt();
    let normal = Normal::new(0.0, 1.0).expect("the standard normal");
    // The upper tail directly: 1 - cdf(z) rounds to zero beyond z of 8.
    Some((2.0 * normal.sf(z)).min(1.0))
}

/// Mean of paired differences with its 95% confidence interval, and the
/// Wilcoxon signed-rank p-value.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PairedDifference {
    /// Pairs compared.
    pub pairs: usize,
    /// Mean of the differences.
    pub mean_difference: Option<f64>,
    /// Lower end of its 95% confidence interval (Student's t).
    pub ci95_low: Option<f64>,
    /// Upper end of that interval.
    pub ci95_high: Option<f64>,
    /// Two-sided Wilcoxon signed-rank p-value (exact for small samples).
    pub wilcoxon_p: Option<f64>,
    /// `wilcoxon_p` adjusted by Holm's step-down method over the
    /// comparison's family (the reference against each other contender);
    /// equal to `wilcoxon_p` when the family holds one test.
    pub wilcoxon_p_holm: Option<f64>,
    /// Half the width of the 95% interval: the precision reached.
    #[serde(default)]
    pub half_width: Option<f64>,
    /// The smallest true mean difference a two-sided paired t test at the
    /// 5% level finds with 80% power at this N and spread:
    /// `(t(0.975) + t(0.80)) * std / sqrt(n)`.
    #[serde(default)]
    pub detectable_effect: Option<f64>,
}

/// The mean, 95% interval and Wilcoxon test of paired `differences`.
pub fn paired_difference(differences: &[f64]) -> PairedDifference {
    let d = describe(differences);
    let standard_error = match (d.std, d.n) {
        (Some(std), n) if n > 1 => Some(std / (n as f64).sqrt()),
        _ => None,
    };
    let half = standard_error.map(|se| t_quantile_975(d.n - 1) * se);
    PairedDifference {
        pairs: d.n,
        mean_difference: d.mean,
        ci95_low: d.mean.zip(half).map(|(m, h)| m - h),
        ci95_high: d.mean.zip(half).map(|(m, h)| m + h),
        wilcoxon_p: wilcoxon_signed_rank_p(differences),
        wilcoxon_p_holm: None,
        half_width: half,
        detectable_effect: standard_error
            .map(|se| (t_quantile_975(d.n - 1) + t_quantile(0.8, d.n - 1)) * se),
    }
}

/// The `probability` quantile of Student's t with `df` degrees of freedom.
fn t_quantile(probability: f64, df: usize) -> f64 {
    use statrs::distribution::{ContinuousCDF, StudentsT};
    StudentsT::new(0.0, 1.0, df as f64)
        .expect("a t distribution with positive degrees of freedom")
        .inverse_cdf(probability)
}

/// A p-value as a table prints it: `p = ` and three significant digits
/// (`0.0170`, `4.17e-5`), `p < 1e-300` below that, `p = -` without one.
pub fn format_p(p: Option<f64>) -> String {
    match p {
        None => "p = -".to_owned(),
        Some(p) if p < 1e-300 => "p < 1e-300".to_owned(),
        Some(p) if p >= 1e-3 => {
            let digits = (2 - p.log10().floor() as i32).max(2) as usize;
            format!("p = {p:.digits$}")
        }
        Some(p) => format!("p = {p:.2e}"),
    }
}

/// Holm's step-down adjustment of a family of p-values (tests without a
/// p-value are not in the family): the i-th smallest of m is multiplied
/// by m - i + 1, then made monotone and capped at 1. It controls the
/// family-wise error rate at any dependence between the tests.
pub fn holm_adjusted(p_values: &[Option<f64>]) -> Vec<Option<f64>> {
    let mut order: Vec<usize> = (0..p_values.len())
        .filter(|&k| p_values[k].is_some())
        .collect();
    order.sort_by(|&a, &b| p_values[a].unwrap().total_cmp(&p_values[b].unwrap()));
    let m = order.len();
    let mut adjusted = vec![None; p_values.len()];
    let mut running = 0.0_f64;
    for (i, &k) in order.iter().enumerate() {
        running = running.max(((m - i) as f64 * p_values[k].unwrap()).min(1.0));
        adjusted[k] = Some(running);
    }
    adjusted
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn p_values_print_three_significant_digits_and_never_zero() {
        assert_eq!(format_p(Some(0.01734)), "p = 0.0173");
        assert_eq!(format_p(Some(0.5)), "p = 0.500");
        assert_eq!(format_p(Some(1.0)), "p = 1.00");
        assert_eq!(format_p(Some(4.1696e-5)), "p = 4.17e-5");
        assert_eq!(format_p(Some(0.0)), "p < 1e-300");
        assert_eq!(format_p(Some(1e-320)), "p < 1e-300");
        assert_eq!(format_p(None), "p = -");
    }

    #[test]
    fn the_normal_wilcoxon_tail_survives_far_beyond_eight_sigma() {
        // 400 positive differences, all distinct: z is about 17, where
        // 1 - cdf(z) is exactly 0 in doubles but the tail is not.
        let differences: Vec<f64> = (1..=400).map(f64::from).collect();
        let p = wilcoxon_signed_rank_p(&differences).unwrap();
        assert!(p > 0.0 && p < 1e-60, "{p}");
    }

    #[test]
    fn the_detectable_effect_is_the_power_formula() {
        // n = 10, std 1: (t(0.975, 9) + t(0.8, 9)) / sqrt(10), with the
        // table values 2.262157 and 0.883404 (scipy.stats.t.ppf).
        let differences = [-1.5, -1.0, -0.5, 0.0, 0.5, 1.5, 1.0, 0.5, -0.5, 0.0];
        let d = paired_difference(&differences);
        let std = describe(&differences).std.unwrap();
        let expected = (2.262_157 + 0.883_404) * std / 10f64.sqrt();
        assert!((d.detectable_effect.unwrap() - expected).abs() < 1e-5);
        assert!((d.half_width.unwrap() - 2.262_157 * std / 10f64.sqrt()).abs() < 1e-5);
        assert_eq!(paired_difference(&[1.0]).detectable_effect, None);
    }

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
    fn t_quantiles_match_published_tables() {
        // Student's t, two-sided 95%: the values every table prints.
        for (df, t) in [
            (1, 12.706),
            (5, 2.571),
            (10, 2.228),
            (39, 2.023),
            (1000, 1.962),
        ] {
            assert!(
                (t_quantile_975(df) - t).abs() < 1e-3,
                "df {df}: {}",
                t_quantile_975(df)
            );
        }
    }

    #[test]
    #[allow(clippy::approx_constant)] // 3.14 is a datum of the reference sample, not pi.
    fn wilcoxon_matches_reference_values() {
        // Exact: n = 5, all positive: p = 2 / 32.
        let p = wilcoxon_signed_rank_p(&[1.0, 2.0, 3.0, 4.0, 5.0]).unwrap();
        assert!((p - 0.0625).abs() < 1e-12, "{p}");
        // Exact, mixed signs (R: wilcox.test(c(1.83, 0.50, 1.62, 2.48, 1.68,
        // 1.88, 1.55, 3.06, 1.30) - c(0.878, 0.647, 0.598, 2.05, 1.06, 1.29,
        // 1.06, 3.14, 1.29), paired) gives V = 40, p = 0.03906).
        let x = [1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30];
        let y = [0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29];
        let d: Vec<f64> = x.iter().zip(&y).map(|(a, b)| a - b).collect();
        let p = wilcoxon_signed_rank_p(&d).unwrap();
        assert!((p - 0.039_062_5).abs() < 1e-9, "{p}");
        // Symmetric differences: no evidence either way.
        let p = wilcoxon_signed_rank_p(&[-3.0, -1.0, 1.0, 3.0, -2.0, 2.0]).unwrap();
        assert!(p > 0.9, "{p}");
        // Large n with ties takes the normal approximation: a clear shift.
        let shifted: Vec<f64> = (0..40).map(|k| f64::from(k % 7) - 1.0).collect();
        let p = wilcoxon_signed_rank_p(&shifted).unwrap();
        assert!(p < 0.001, "{p}");
        assert_eq!(wilcoxon_signed_rank_p(&[0.0, 0.0]), None);
    }

    #[test]
    fn holm_matches_r_p_adjust() {
        // R: p.adjust(c(0.01, 0.04, 0.03, 0.005), "holm") = 0.03 0.06 0.06 0.02
        let adjusted = holm_adjusted(&[Some(0.01), Some(0.04), None, Some(0.03), Some(0.005)]);
        let expected = [Some(0.03), Some(0.06), None, Some(0.06), Some(0.02)];
        for (a, e) in adjusted.iter().zip(expected) {
            assert_eq!(a.is_some(), e.is_some());
            if let (Some(a), Some(e)) = (a, e) {
                assert!((a - e).abs() < 1e-12, "{adjusted:?}");
            }
        }
        assert_eq!(
            holm_adjusted(&[Some(0.7), Some(0.6)]),
            [Some(1.0), Some(1.0)]
        );
        assert_eq!(holm_adjusted(&[Some(0.2)]), [Some(0.2)]);
    }

    #[test]
    fn paired_ci_contains_mean() {
        let p = paired_difference(&[-1.0, -2.0, -3.0, -2.0]);
        assert_eq!(p.mean_difference, Some(-2.0));
        let (lo, hi) = (p.ci95_low.unwrap(), p.ci95_high.unwrap());
        assert!(lo < -2.0 && hi > -2.0 && hi < 0.0);
    }
}
