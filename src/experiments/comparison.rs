//! A comparison's outputs: the table `corral compare` prints, `trials.csv`, `summary.json` and the figures.

use std::path::Path;

use serde::Serialize;

use crate::error::{CorralError, Result};
use crate::experiments::comparison_summary::{ComparisonSummary, summarize};
use crate::experiments::contender_order::ContenderOrder;
use crate::experiments::plots::FigureOptions;
use crate::experiments::statistics::PairedDifference;
use crate::experiments::trial_plan::canonical;
use crate::experiments::trial_result::{CSV_HEADER, TrialResult};
use crate::files::write_atomically;
use crate::provenance::Provenance;

/// Every file [`write_outputs`] writes into its directory, figures in each
/// of their formats: checked against the inputs before the first run.
pub const COMPARE_OUTPUTS: [&str; 9] = [
    "trials.csv",
    "summary.json",
    crate::experiments::shard_manifest::MANIFEST_FILE,
    "time.svg",
    "time.png",
    "time.pdf",
    "energy.svg",
    "energy.png",
    "energy.pdf",
];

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
    let family = summary.paired.len();
    for p in &summary.paired {
        let line = |name: &str, d: &PairedDifference, scale: f64, unit: &str| {
            let p_text = |p: Option<f64>| p.map_or_else(|| "-".to_owned(), |p| format!("{p:.2e}"));
            let holm = if family > 1 {
                format!(", Holm {}", p_text(d.wilcoxon_p_holm))
            } else {
                String::new()
            };
            format!(
                "paired {} - {} {name}: {} {unit} (95% CI {} .. {}; Wilcoxon p = {}{holm}) over the {} both captured\n",
                p.first,
                p.second,
                opt(d.mean_difference, scale, 2),
                opt(d.ci95_low, scale, 2),
                opt(d.ci95_high, scale, 2),
                p_text(d.wilcoxon_p),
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

/// `1 seed`, `2 seeds`: a count and its noun.
pub fn plural(count: usize, noun: &str) -> String {
    if count == 1 {
        format!("1 {noun}")
    } else {
        format!("{count} {noun}s")
    }
}

/// `summary.json`: the study's provenance, then its summary.
#[derive(Serialize)]
struct SummaryFile<'a> {
    provenance: &'a Provenance,
    #[serde(flatten)]
    summary: &'a ComparisonSummary,
}

/// Write `trials.csv`, `summary.json` and the `time` and `energy` figures
/// (SVG, PNG, PDF) into `dir`, contenders in the order `provenance` gives.
/// Every file is a function of the rows and the study's provenance alone,
/// so merged shards match an unsharded run byte for byte.
pub fn write_outputs(
    dir: &Path,
    rows: &[TrialResult],
    provenance: &Provenance,
    figures: &FigureOptions,
) -> Result<ComparisonSummary> {
    let write_error = |path: &Path, source: std::io::Error| CorralError::Write {
        path: path.to_owned(),
        source,
    };
    let order = ContenderOrder::new(&provenance.algorithms, Some(&provenance.reference))?;
    std::fs::create_dir_all(dir).map_err(|e| write_error(dir, e))?;
    // The completion mark goes first, so an output that fails half-way
    // is never taken for a finished one.
    let manifest = dir.join(crate::experiments::shard_manifest::MANIFEST_FILE);
    match std::fs::remove_file(&manifest) {
        Err(error) if error.kind() != std::io::ErrorKind::NotFound => {
            return Err(write_error(&manifest, error));
        }
        _ => {}
    }
    let rows = canonical(rows.to_vec(), &order);
    let mut csv = String::from(CSV_HEADER);
    csv.push('\n');
    for row in &rows {
        csv.push_str(&row.to_csv());
        csv.push('\n');
    }
    write_atomically(&dir.join("trials.csv"), csv.as_bytes())?;
    let summary = summarize(&rows, &order);
    let file = SummaryFile {
        provenance,
        summary: &summary,
    };
    let json = serde_json::to_string_pretty(&file).expect("summary serialises") + "\n";
    write_atomically(&dir.join("summary.json"), json.as_bytes())?;
    crate::experiments::plots::draw(dir, &rows, &order, figures, &provenance.one_line())?;
    Ok(summary)
}

/// Read a `trials.csv` written by `compare`.
pub fn read_trials(path: &Path) -> Result<Vec<TrialResult>> {
    let text = crate::files::read_regular_text(path)?;
    let mut lines = text.lines();
    if lines.next() != Some(CSV_HEADER) {
        return Err(CorralError::Argument {
            what: path.display().to_string(),
            problem: "not a corral trials.csv (header differs)".to_owned(),
        });
    }
    lines
        .enumerate()
        .filter(|(_, line)| !line.is_empty())
        .map(|(k, line)| TrialResult::from_csv(line, &path.display().to_string(), k + 2))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::Outcome;

    fn row(
        algorithm: &str,
        seed: u64,
        capture_time_s: Option<f64>,
        energy_used: f64,
    ) -> TrialResult {
        TrialResult {
            world: "w.toml".into(),
            algorithm: algorithm.into(),
            seed,
            outcome: if capture_time_s.is_some() {
                Outcome::Captured
            } else {
                Outcome::Timeout
            },
            capture_time_s,
            sim_time_s: capture_time_s.unwrap_or(300.0),
            energy_used,
            collisions_robot_robot: 0,
            collisions_robot_wall: 0,
            hunter_distance_cm: 0.0,
            max_impact_speed_cm_s: 0.0,
            hunters: 8,
            contained: capture_time_s.map(|_| seed != 2),
            capture_clearance_cm: capture_time_s.map(|_| 10.0 * seed as f64),
            collisions_robot_obstacle: 0,
            collisions_hunter_hunter: 0,
            collisions_hunter_target: 0,
            collisions_target_target: 0,
            hold_contacts: None,
            hold_energy_used: None,
        }
    }

    #[test]
    fn pairs_are_only_the_seeds_both_captured_and_a_timeout_costs_no_energy() {
        let rows = vec![
            row("adaptive", 1, Some(10.0), 0.10),
            row("rigid", 1, Some(12.0), 0.20),
            row("adaptive", 2, Some(11.0), 0.10),
            // A timeout burns its whole time limit's energy: it must not pair.
            row("rigid", 2, None, 0.90),
            row("adaptive", 3, Some(9.0), 0.10),
            row("rigid", 3, Some(13.0), 0.30),
        ];
        let order =
            ContenderOrder::new(&["adaptive".to_owned(), "rigid".to_owned()], None).unwrap();
        let summary = summarize(&rows, &order);
        let paired = summary.paired[0].clone();
        assert_eq!(paired.capture_time_s.pairs, 2);
        assert_eq!(paired.energy_used.pairs, 2);
        assert!((paired.energy_used.mean_difference.unwrap() + 0.15).abs() < 1e-12);
        let rigid = &summary.algorithms[1];
        assert_eq!(rigid.captured, 2);
        // The energy column is over captures only.
        assert!((rigid.energy_used.median.unwrap() - 0.25).abs() < 1e-12);
        let adaptive = &summary.algorithms[0];
        assert_eq!((adaptive.contained, adaptive.containment_watched), (2, 3));
        // Seeds 1, 2 and 3 were captured 10, 20 and 30 cm from a wall.
        assert_eq!(adaptive.captured_near_wall, 3);
        assert_eq!(adaptive.hunters, 8);
        assert!(table(&summarize(&rows, &order)).contains("over the 2 seeds both captured"));
    }

    #[test]
    fn the_order_given_and_the_reference_decide_the_pairs_and_holm_adjusts_them() {
        let mut rows = Vec::new();
        for seed in 1..=6 {
            let t = seed as f64;
            rows.push(row("nearest-chase", seed, Some(5.0 + t), 0.1));
            rows.push(row("rigid", seed, Some(12.0 + t), 0.2));
            rows.push(row("adaptive", seed, Some(10.0 + 1.1 * t), 0.1));
        }
        let names = |list: &[&str]| list.iter().map(|s| (*s).to_owned()).collect::<Vec<_>>();
        let order = ContenderOrder::new(
            &names(&["rigid", "nearest-chase", "adaptive"]),
            Some("adaptive"),
        )
        .unwrap();
        let summary = summarize(&rows, &order);
        let listed: Vec<&str> = summary
            .algorithms
            .iter()
            .map(|a| a.algorithm.as_str())
            .collect();
        assert_eq!(listed, ["rigid", "nearest-chase", "adaptive"]);
        let pairs: Vec<(&str, &str)> = summary
            .paired
            .iter()
            .map(|p| (p.first.as_str(), p.second.as_str()))
            .collect();
        assert_eq!(
            pairs,
            [("adaptive", "rigid"), ("adaptive", "nearest-chase")]
        );
        // Both pairs differ on every seed in one direction: p = 2/64 each,
        // so Holm makes both 2 x 2/64 (the second is max(2p, p)).
        for pair in &summary.paired {
            let p = pair.capture_time_s.wilcoxon_p.unwrap();
            assert!((p - 2.0 / 64.0).abs() < 1e-12, "{p}");
            assert!((pair.capture_time_s.wilcoxon_p_holm.unwrap() - 4.0 / 64.0).abs() < 1e-12);
        }
        let text = table(&summary);
        assert!(text.contains("Holm"), "{text}");
        assert!(
            text.contains("paired adaptive - rigid capture time"),
            "{text}"
        );
        // Rows come by seed, then in the order given.
        let canonical_rows = canonical(rows.clone(), &order);
        assert_eq!(canonical_rows[0].algorithm, "rigid");
        assert_eq!(canonical_rows[2].algorithm, "adaptive");
    }
}
