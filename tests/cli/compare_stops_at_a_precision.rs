//! `compare --precision-s` runs seeds in batches until the paired
//! difference's 95% half-width reaches the target: it stops at the first
//! batch that does, its outputs are those of `--trials N` byte for byte
//! (so a study re-runs or shards at that N), and impossible rules are bad
//! input.

use std::path::Path;

use crate::common;

fn compare(args: &[&str], out: &Path) -> String {
    common::run_ok(
        common::corral_command()
            .args(["compare", "worlds/paper.toml", "--jobs", "2"])
            .args(args)
            .arg("--out")
            .arg(out),
    )
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn half_width(dir: &Path) -> f64 {
    json(&dir.join("summary.json"))["paired"][0]["restricted_mean_s"]["half_width"]
        .as_f64()
        .unwrap()
}

#[test]
fn precision_stops_at_the_first_batch_that_reaches_it_and_matches_fixed_trials() {
    let dir = common::fresh_dir("precision");
    let (chosen, fixed, before) = (dir.join("chosen"), dir.join("fixed"), dir.join("before"));
    // The paper world's paired difference has a spread near 30 s: 5 s
    // needs several batches of 10 seeds and fewer than the cap.
    let target = 5.0;
    let printed = compare(
        &[
            "--trials",
            "10",
            "--precision-s",
            "5",
            "--max-trials",
            "300",
        ],
        &chosen,
    );
    let record = &json(&chosen.join("invocation.json"))["precision"];
    let trials = record["trials"].as_u64().unwrap() as usize;
    assert!(record["reached"].as_bool().unwrap(), "{record}");
    assert!((20..300).contains(&trials), "N = {trials}");
    assert_eq!(trials % 10, 0, "whole batches: {trials}");
    assert!(printed.contains("trials chosen by precision"), "{printed}");
    assert!(half_width(&chosen) <= target);
    // One batch fewer had not reached it: the stop is the first that does.
    compare(&["--trials", &(trials - 10).to_string()], &before);
    assert!(half_width(&before) > target, "{}", half_width(&before));
    // The outputs are what `--trials N` writes.
    compare(&["--trials", &trials.to_string()], &fixed);
    for file in ["trials.csv", "summary.json", "shard.json", "survival.svg"] {
        assert!(
            std::fs::read(chosen.join(file)).unwrap() == std::fs::read(fixed.join(file)).unwrap(),
            "{file} differs between --precision-s and --trials {trials}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn impossible_precision_rules_are_bad_input() {
    let dir = common::fresh_dir("precision-bad");
    for (args, words) in [
        (
            vec!["--precision-s", "0"],
            vec!["--precision-s", "positive"],
        ),
        (vec!["--precision-s", "nan"], vec!["--precision-s"]),
        (
            vec!["--precision-s", "1", "--trials", "40", "--max-trials", "10"],
            vec!["--max-trials", "batch"],
        ),
        (
            vec!["--precision-s", "1", "--shard", "0/2"],
            vec!["--precision-s", "shard"],
        ),
        (
            vec!["--precision-s", "1", "--algorithms", "adaptive"],
            vec!["--precision-s", "two algorithms"],
        ),
        (
            vec!["--precision-on", "fastest"],
            vec!["--precision-on", "fastest"],
        ),
    ] {
        let output = common::corral_command()
            .args(["compare", "worlds/paper.toml"])
            .args(&args)
            .arg("--out")
            .arg(&dir)
            .output()
            .unwrap();
        common::assert_bad_input(&output, &words);
    }
    let _ = std::fs::remove_dir_all(&dir);
}
