//! A comparison's outputs: the table `corral compare` prints, `trials.csv`, `summary.json` and the figures.

use std::path::Path;

use serde::Serialize;

use crate::error::{CorralError, Result};
use crate::experiments::comparison_summary::{ComparisonSummary, summarize};
pub use crate::experiments::comparison_table::{plural, table};
use crate::experiments::contender_order::ContenderOrder;
use crate::experiments::plots::FigureOptions;
use crate::experiments::trial_plan::canonical;
use crate::experiments::trial_result::{CSV_HEADER, TrialResult};
use crate::files::write_atomically;
use crate::provenance::Provenance;

/// Every file [`write_outputs`] writes into its directory, figures in each
/// of their formats: checked against the inputs before the first run.
pub const COMPARE_OUTPUTS: [&str; 12] = [
    "trials.csv",
    "summary.json",
    crate::experiments::shard_manifest::MANIFEST_FILE,
    "time.svg",
    "time.png",
    "time.pdf",
    "survival.svg",
    "survival.png",
    "survival.pdf",
    "energy.svg",
    "energy.png",
    "energy.pdf",
];

/// `summary.json`: the study's provenance, then its summary.
#[derive(Serialize)]
struct SummaryFile<'a> {
    provenance: &'a Provenance,
    #[serde(flatten)]
    summary: &'a ComparisonSummary,
}

/// Write `trials.csv`, `summary.json` and the `time`, `survival` and `energy` figures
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

    /// A test row, with seed 2's capture not contained and the capture
    /// 10 cm per seed from a wall.
    fn row(
        algorithm: &str,
        seed: u64,
        capture_time_s: Option<f64>,
        energy_used: f64,
    ) -> TrialResult {
        TrialResult {
            contained: capture_time_s.map(|_| seed != 2),
            capture_clearance_cm: capture_time_s.map(|_| 10.0 * seed as f64),
            ..crate::experiments::trial_result::test_row(
                algorithm,
                seed,
                capture_time_s,
                energy_used,
            )
        }
    }

    /// Three seeds; rigid times out on seed 2 (its whole limit's energy).
    fn rigid_misses_seed_2() -> Vec<TrialResult> {
        vec![
            row("adaptive", 1, Some(10.0), 0.10),
            row("rigid", 1, Some(12.0), 0.20),
            row("adaptive", 2, Some(11.0), 0.10),
            row("rigid", 2, None, 0.90),
            row("adaptive", 3, Some(9.0), 0.10),
            row("rigid", 3, Some(13.0), 0.30),
        ]
    }

    #[test]
    fn pairs_are_only_the_seeds_both_captured_and_a_timeout_costs_no_energy() {
        // A timeout burns its whole time limit's energy: it must not pair.
        let rows = rigid_misses_seed_2();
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
    fn every_trial_counts_in_the_survival_lines_a_miss_at_the_limit() {
        // Rigid misses seed 2: censored at the 300 s limit its run reached.
        let rows = rigid_misses_seed_2();
        let order =
            ContenderOrder::new(&["adaptive".to_owned(), "rigid".to_owned()], None).unwrap();
        let summary = summarize(&rows, &order);
        assert_eq!(summary.time_limit_s, 300.0);
        let rigid = &summary.algorithms[1].survival;
        assert_eq!(rigid.still_free, 1);
        // (12 + 300 + 13) / 3: the miss counts the whole limit.
        assert!((rigid.restricted_mean_s - 325.0 / 3.0).abs() < 1e-9);
        assert_eq!(rigid.median_s, Some(13.0));
        let pair = &summary.paired[0];
        // The captured pairs see two seeds; the restricted mean sees all three.
        assert_eq!(pair.capture_time_s.pairs, 2);
        assert_eq!(pair.restricted_mean_s.pairs, 3);
        let expected = ((10.0 - 12.0) + (11.0 - 300.0) + (9.0 - 13.0)) / 3.0;
        assert!((pair.restricted_mean_s.mean_difference.unwrap() - expected).abs() < 1e-9);
        let log_rank = pair.log_rank.unwrap();
        assert_eq!(log_rank.observed_first, 3);
        let text = table(&summary);
        assert!(
            text.contains("a miss is censored at the 300 s limit"),
            "{text}"
        );
        assert!(text.contains("1 of 3 still free"), "{text}");
        assert!(text.contains("capture time, captured pairs only"), "{text}");
        assert!(text.contains("Brown-Forsythe p = "), "{text}");
        assert!(!text.contains("0.00e0"), "{text}");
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
