//! The table `corral compare` prints: each contender, every trial as survival data, the spread of capture times and the paired differences with the precision they reached.

use crate::experiments::comparison_summary::ComparisonSummary;
use crate::experiments::statistics::{PairedDifference, format_p};

fn opt(value: Option<f64>, scale: f64, digits: usize) -> String {
    value.map_or_else(|| "-".to_owned(), |v| format!("{:.*}", digits, v * scale))
}

/// The table `corral compare` prints.
pub fn table(summary: &ComparisonSummary) -> String {
    let mut text = format!("{} over {}\n", summary.world, plural(summary.seeds, "seed"));
    // Wide enough for the longest name (your own controller's, say).
    let width = summary
        .algorithms
        .iter()
        .map(|a| a.algorithm.len())
        .fold(10, usize::max);
    text.push_str(&format!(
        "{:<width$} team  trials  captured  rate   time median  mean    std     min     max   | energy median  mean    std | contacts/run  fastest impact | at wall  contained\n",
        "algorithm"
    ));
    for a in &summary.algorithms {
        let t = &a.capture_time_s;
        let e = &a.energy_used;
        text.push_str(&format!(
            "{:<width$} {:>4}  {:>6}  {:>8}  {:>4.0}%  {:>9} s {:>7} {:>7} {:>7} {:>7} | {:>11}% {:>6}% {:>6}% | {:>12.1} {:>9.1} cm/s | {:>7}  {:>9}\n",
            a.algorithm,
            a.hunters,
            a.trials,
            a.captured,
            100.0 * a.capture_rate,
            opt(t.median, 1.0, 2),
            opt(t.mean, 1.0, 2),
            opt(t.std, 1.0, 2),
            opt(t.min, 1.0, 2),
            opt(t.max, 1.0, 2),
            opt(e.median, 100.0, 1),
            opt(e.mean, 100.0, 1),
            opt(e.std, 100.0, 1),
            a.contacts_mean,
            a.max_impact_speed_cm_s,
            format!("{}/{}", a.captured_near_wall, a.captured),
            if a.containment_watched == 0 {
                "-".to_owned()
            } else {
                format!("{}/{}", a.contained, a.containment_watched)
            },
        ));
    }
    for a in &summary.algorithms {
        if let (Some(contacts), Some(energy)) = (a.hold_contacts_mean, a.hold_energy_used_mean) {
            text.push_str(&format!(
                "{} in the containment hold after the capture (not in the columns above, which stop at it): {contacts:.1} contacts/run, {:.1}% energy\n",
                a.algorithm,
                100.0 * energy
            ));
        }
    }
    text.push_str(&survival_lines(summary, width));
    let family = summary.paired.len();
    for p in &summary.paired {
        text.push_str(&format!(
            "paired {} - {} restricted mean time to capture, every seed ({}): {} over {}\n",
            p.first,
            p.second,
            misses(summary, "a miss counts"),
            difference(&p.restricted_mean_s, 1.0, "s", false),
            plural(p.restricted_mean_s.pairs, "seed"),
        ));
        if let Some(test) = &p.log_rank {
            text.push_str(&format!(
                "log-rank {} vs {}, every trial: chi-square {:.2}, {} ({} captured {}, {:.2} expected at the pooled rate)\n",
                p.first,
                p.second,
                test.chi_square,
                format_p(Some(test.p)),
                p.first,
                test.observed_first,
                test.expected_first,
            ));
        }
        if let Some(spread) = &p.spread {
            text.push_str(&format!(
                "spread {} vs {}, captured times: std {:.2} against {:.2} s, difference {:.2} s (bootstrap 95% CI {:.2} .. {:.2}); Brown-Forsythe {}\n",
                p.first,
                p.second,
                spread.std_first,
                spread.std_second,
                spread.std_difference,
                spread.ci95_low,
                spread.ci95_high,
                format_p(Some(spread.p)),
            ));
        }
        let line = |name: &str, d: &PairedDifference, scale: f64, unit: &str| {
            format!(
                "paired {} - {} {name}, captured pairs only: {} over the {} both captured\n",
                p.first,
                p.second,
                difference(d, scale, unit, family > 1),
                plural(d.pairs, "seed"),
            )
        };
        text.push_str(&line("capture time", &p.capture_time_s, 1.0, "s"));
        text.push_str(&line("energy used", &p.energy_used, 100.0, "% of budget"));
    }
    if family > 1 {
        text.push_str(&format!(
            "Holm: p-values adjusted by Holm's step-down method over the {family} pairs with {}, per quantity\n",
            summary.reference
        ));
    }
    text
}

/// Each contender's time to capture with every trial counted.
fn survival_lines(summary: &ComparisonSummary, width: usize) -> String {
    let mut text = format!(
        "time to capture, every trial (Kaplan-Meier; {}):\n",
        misses(summary, "a miss is censored at")
    );
    for a in &summary.algorithms {
        let s = &a.survival;
        text.push_str(&format!(
            "  {:<width$} median {} (95% CI {} .. {}), restricted mean {:.2} s, {} of {} still free\n",
            a.algorithm,
            reached(s.median_s),
            reached(s.median_ci95_low_s),
            reached(s.median_ci95_high_s),
            s.restricted_mean_s,
            s.still_free,
            a.trials,
        ));
    }
    text
}

/// A time on the survival curve, or `not reached` where the curve never
/// comes down to it.
fn reached(time_s: Option<f64>) -> String {
    time_s.map_or_else(|| "not reached".to_owned(), |t| format!("{t:.2} s"))
}

/// How the table counts a target still free at the limit: `{counts} 300
/// s`, or `no misses` when every trial captured (then the limit does not
/// matter).
fn misses(summary: &ComparisonSummary, counts: &str) -> String {
    if summary.algorithms.iter().any(|a| a.survival.still_free > 0) {
        format!("{counts} the {:.0} s limit", summary.time_limit_s)
    } else {
        "no misses".to_owned()
    }
}

/// A paired difference as the table prints it: the mean, its interval,
/// the precision reached and the Wilcoxon test (Holm-adjusted too when
/// `holm`).
fn difference(d: &PairedDifference, scale: f64, unit: &str, holm: bool) -> String {
    let holm = if holm {
        format!(", Holm {}", format_p(d.wilcoxon_p_holm))
    } else {
        String::new()
    };
    format!(
        "{} {unit} (95% CI {} .. {}, half-width {}; detectable at 80% power {}; Wilcoxon {}{holm})",
        opt(d.mean_difference, scale, 2),
        opt(d.ci95_low, scale, 2),
        opt(d.ci95_high, scale, 2),
        opt(d.half_width, scale, 2),
        opt(d.detectable_effect, scale, 2),
        format_p(d.wilcoxon_p),
    )
}

/// `1 seed`, `2 seeds`: a count and its noun.
pub fn plural(count: usize, noun: &str) -> String {
    if count == 1 {
        format!("1 {noun}")
    } else {
        format!("{count} {noun}s")
    }
}
