//! `corral compare`, `sweep` and `merge` through the built binary: outputs,
//! agreement with single runs, independence from --jobs, shards that merge
//! byte for byte, and clear errors for malformed arguments.

use crate::common;
use crate::common::corral_command as corral;
use crate::common::run_ok;

use std::path::{Path, PathBuf};

fn temp_dir(name: &str) -> PathBuf {
    common::fresh_dir(&format!("compare-{name}"))
}

fn compare(out: &Path, extra: &[&str]) -> String {
    run_ok(
        corral()
            .args([
                "compare",
                "worlds/tiny.toml",
                "--trials",
                "4",
                "--seed-base",
                "11",
                "--out",
            ])
            .arg(out)
            .args(extra),
    )
}

#[test]
fn compare_writes_outputs_that_agree_with_single_runs() {
    let dir = temp_dir("outputs");
    let table = compare(&dir, &["--jobs", "2"]);
    assert!(
        table.contains("adaptive")
            && table.contains("rigid")
            && table.contains("paired adaptive - rigid"),
        "{table}"
    );
    for file in [
        "trials.csv",
        "summary.json",
        "time.svg",
        "energy.svg",
        "time.png",
        "energy.png",
        "time.pdf",
        "energy.pdf",
        "survival.svg",
        "survival.png",
        "survival.pdf",
    ] {
        let size = std::fs::metadata(dir.join(file))
            .map(|m| m.len())
            .unwrap_or(0);
        assert!(size > 100, "{file} missing or empty");
    }
    let svg = std::fs::read_to_string(dir.join("time.svg")).unwrap();
    assert!(svg.contains("capture time (s)") && svg.contains("trial (seed order)"));
    assert!(
        std::fs::read(dir.join("time.png"))
            .unwrap()
            .starts_with(b"\x89PNG")
    );
    assert!(
        std::fs::read(dir.join("time.pdf"))
            .unwrap()
            .starts_with(b"%PDF-")
    );
    let csv = std::fs::read_to_string(dir.join("trials.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 8);
    for row in &rows {
        let (algorithm, seed) = (row[1], row[2]);
        let json = dir.join(format!("single-{algorithm}-{seed}.json"));
        run_ok(
            corral()
                .args([
                    "run",
                    "worlds/tiny.toml",
                    "--no-log",
                    "--algorithm",
                    algorithm,
                    "--seed",
                    seed,
                    "--summary-json",
                ])
                .arg(&json),
        );
        let single: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        assert_eq!(
            row[3],
            single["outcome"].as_str().unwrap(),
            "{algorithm} {seed}"
        );
        let capture = single["capture_time_s"]
            .as_f64()
            .map_or_else(String::new, |t| t.to_string());
        assert_eq!(row[4], capture, "{algorithm} {seed}");
        assert_eq!(
            row[6],
            single["hunter_energy_used_mean"]
                .as_f64()
                .unwrap()
                .to_string(),
            "{algorithm} {seed}"
        );
        assert_eq!(row[7], single["collisions"]["robot_robot"].to_string());
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["algorithms"].as_array().unwrap().len(), 2);
    assert_eq!(summary["seeds"], 4);
}

#[test]
fn trials_do_not_depend_on_jobs_and_shards_merge_byte_for_byte() {
    let one = temp_dir("jobs1");
    let two = temp_dir("jobs2");
    compare(&one, &["--jobs", "1"]);
    compare(&two, &["--jobs", "2"]);
    let read = |dir: &Path, file: &str| std::fs::read(dir.join(file)).unwrap();
    assert_eq!(read(&one, "trials.csv"), read(&two, "trials.csv"));
    let shards: Vec<PathBuf> = (0..3)
        .map(|i| {
            let dir = temp_dir(&format!("shard{i}"));
            compare(&dir, &["--jobs", "1", "--shard", &format!("{i}/3")]);
            dir
        })
        .collect();
    let shard_rows: usize = shards
        .iter()
        .map(|d| {
            String::from_utf8(read(d, "trials.csv"))
                .unwrap()
                .lines()
                .count()
                - 1
        })
        .sum();
    assert_eq!(
        shard_rows, 8,
        "the shards are disjoint and cover every trial"
    );
    let merged = temp_dir("merged");
    run_ok(
        corral()
            .arg("merge")
            .args(&shards)
            .arg("--out")
            .arg(&merged),
    );
    for file in [
        "trials.csv",
        "summary.json",
        "time.svg",
        "energy.svg",
        "time.png",
        "energy.png",
        "time.pdf",
        "energy.pdf",
        "survival.svg",
        "survival.png",
        "survival.pdf",
    ] {
        assert!(
            read(&merged, file) == read(&one, file),
            "{file} differs after merging"
        );
    }
    // Merging a shard twice is refused.
    let twice = corral()
        .arg("merge")
        .arg(&shards[0])
        .arg(&shards[0])
        .arg("--out")
        .arg(temp_dir("twice"))
        .output()
        .unwrap();
    assert_eq!(twice.status.code(), Some(2));
}

#[test]
fn sweep_writes_one_row_per_run() {
    let dir = temp_dir("sweep");
    run_ok(
        corral()
            .args([
                "sweep",
                "worlds/tiny.toml",
                "--set",
                "hunters.count=4,5",
                "--set",
                "targets.max_speed_cm_s=10,15",
                "--trials",
                "2",
                "--algorithms",
                "adaptive",
                "--out",
            ])
            .arg(&dir),
    );
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert!(lines[0].starts_with("hunters.count,targets.max_speed_cm_s,world,algorithm,seed"));
    assert_eq!(lines.len(), 1 + 2 * 2 * 2);
    assert!(lines[1].starts_with("4,10,") && lines[8].starts_with("5,15,"));
}

#[test]
fn malformed_set_and_shard_are_clear_errors() {
    for args in [
        vec!["compare", "worlds/tiny.toml", "--shard", "3/3"],
        vec!["compare", "worlds/tiny.toml", "--shard", "x"],
        vec!["compare", "worlds/tiny.toml", "--shard", "1/0"],
        vec![
            "compare",
            "worlds/tiny.toml",
            "--algorithms",
            "adaptive,clever",
        ],
        vec!["sweep", "worlds/tiny.toml", "--set", "hunters.count"],
        vec!["sweep", "worlds/tiny.toml", "--set", "hunters.count=4,,5"],
        vec!["sweep", "worlds/tiny.toml", "--set", "hunters.colour=3"],
        vec![
            "sweep",
            "worlds/tiny.toml",
            "--set",
            "communication.range_cm=10",
        ],
    ] {
        let output = corral().args(&args).output().unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"));
        let named = [
            "--shard",
            "--algorithms",
            "--set",
            "hunters.colour",
            "communication.range_cm",
        ];
        assert!(
            named.iter().any(|n| stderr.contains(n)),
            "{args:?}: {stderr}"
        );
    }
}

fn merge(dirs: &[PathBuf], out: &Path, extra: &[&str]) -> std::process::Output {
    corral()
        .arg("merge")
        .args(dirs)
        .arg("--out")
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn merge_names_missing_shards_refuses_partial_results_and_mismatched_runs() {
    let dir = temp_dir("missing");
    let shard = |world: &str, index: usize| {
        let out = dir.join(format!("{}-{index}", world.replace('/', "_")));
        run_ok(
            corral()
                .args(["compare", world, "--trials", "6", "--jobs", "1"])
                .arg("--shard")
                .arg(format!("{index}/3"))
                .arg("--out")
                .arg(&out),
        );
        out
    };
    let (s0, s2) = (shard("worlds/tiny.toml", 0), shard("worlds/tiny.toml", 2));
    // Shard 1 never ran: its directory does not exist, or holds no manifest.
    let empty = dir.join("never-finished");
    std::fs::create_dir_all(&empty).unwrap();
    let out = dir.join("merged");
    let refused = merge(&[s0.clone(), empty.clone(), s2.clone()], &out, &[]);
    let message = String::from_utf8_lossy(&refused.stderr);
    assert_eq!(refused.status.code(), Some(2), "{message}");
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(
        message.contains("shard 1 of 3 is missing or incomplete"),
        "{message}"
    );
    // The Slurm re-run line only under Slurm.
    assert!(!message.contains("sbatch"), "{message}");
    let under_slurm = corral()
        .arg("merge")
        .args([&s0, &empty, &s2])
        .arg("--out")
        .arg(&out)
        .env("SLURM_ARRAY_JOB_ID", "77")
        .output()
        .unwrap();
    let message = String::from_utf8_lossy(&under_slurm.stderr);
    assert!(message.contains("sbatch --array=1"), "{message}");
    assert!(!out.join("trials.csv").exists(), "nothing written");
    // --allow-partial writes what there is, without a completion mark.
    let partial = merge(&[s0.clone(), s2.clone()], &out, &["--allow-partial"]);
    assert!(
        partial.status.success(),
        "{}",
        String::from_utf8_lossy(&partial.stderr)
    );
    let rows = std::fs::read_to_string(out.join("trials.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    assert_eq!(rows, 8, "shards 0 and 2 of 6 seeds x 2 algorithms");
    assert!(!out.join("shard.json").exists());
    // A shard of another world is another run.
    let other = shard("worlds/paper.toml", 1);
    let mixed = merge(&[s0, other, s2], &dir.join("mixed"), &[]);
    let message = String::from_utf8_lossy(&mixed.stderr);
    assert_eq!(mixed.status.code(), Some(2), "{message}");
    assert!(message.contains("shards of different runs"), "{message}");
}

#[test]
fn a_compare_killed_mid_run_leaves_no_shard_that_looks_finished() {
    let dir = temp_dir("killed");
    let out = dir.join("shard-0");
    let mut child = corral()
        .args([
            "compare",
            "worlds/paper.toml",
            "--trials",
            "2000",
            "--jobs",
            "1",
            "--shard",
            "0/2",
            "--out",
        ])
        .arg(&out)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(500));
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        !out.join("shard.json").exists(),
        "a killed shard has no manifest"
    );
    assert!(!out.join("trials.csv").exists(), "and no trials.csv");
    let merged = merge(&[out], &dir.join("merged"), &[]);
    assert_eq!(merged.status.code(), Some(2));
}

#[test]
fn the_docs_show_the_slurm_script_ci_runs() {
    let readme = std::fs::read_to_string("docs/experiments.md").unwrap();
    let script = std::fs::read_to_string("scripts/slurm/compare-array.sbatch").unwrap();
    let block = readme
        .split("```sh\n")
        .filter_map(|rest| rest.split_once("```").map(|(body, _)| body))
        .find(|body| body.contains("#SBATCH"))
        .expect("a Slurm script in docs/experiments.md");
    assert_eq!(
        block, script,
        "docs/experiments.md's job array differs from scripts/slurm/compare-array.sbatch"
    );
}
