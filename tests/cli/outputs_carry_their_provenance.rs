//! Every output says how it was made: compare, merge, sweep and run
//! outputs (and a log's metadata) record corral's version, commit and
//! build, the world's hash, the faults and overrides, the seeds and the
//! command line; `compare --baseline` says how two studies differ; an
//! output directory that is the baseline is never the default --out.

use crate::common;
use crate::common::corral_command as corral;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn temp_dir(name: &str) -> PathBuf {
    common::fresh_dir(&format!("provenance-{name}"))
}

fn ok(command: &mut Command) -> Output {
    let output = command.output().unwrap();
    assert!(
        output.status.success(),
        "{}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

const FAULT: &str = "kind = \"stop\", robot = \"leader\", at_s = 2";

/// The commit this test was built from, as corral records it (`None`
/// outside a git checkout).
fn git_commit() -> Option<String> {
    let output = Command::new("git")
        .args(["rev-parse", "--short=12", "HEAD"])
        .output()
        .ok()?;
    output
        .status
        .success()
        .then(|| String::from_utf8_lossy(&output.stdout).trim().to_owned())
}

/// The study record in `value` names this build, the world, the fault and the seeds.
fn check_study(value: &serde_json::Value, what: &str, fault: bool) {
    assert_eq!(value["corral_version"], env!("CARGO_PKG_VERSION"), "{what}");
    if let Some(commit) = git_commit() {
        let recorded = value["git_commit"].as_str().unwrap_or_default();
        assert!(
            recorded.starts_with(&commit),
            "{what}: {recorded} is not {commit}"
        );
    }
    assert!(value["build_features"].is_array(), "{what}");
    assert_eq!(value["world"], "tiny.toml", "{what}");
    assert_eq!(value["world_hash"].as_str().unwrap().len(), 16, "{what}");
    let faults: Vec<&str> = value["faults"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    assert_eq!(faults, if fault { vec![FAULT] } else { vec![] }, "{what}");
    assert_eq!(value["seed_base"], 5, "{what}");
    assert_eq!(value["trials"], 4, "{what}");
    assert_eq!(
        value["algorithms"],
        serde_json::json!(["rigid", "adaptive"]),
        "{what}"
    );
    assert_eq!(value["reference"], "rigid", "{what}");
}

/// Each figure embeds the one-line record: the world's hash and the fault.
fn check_figures(dir: &Path, stems: &[&str], hash: &str, expected: &str) {
    for stem in stems {
        for ext in ["svg", "png", "pdf"] {
            let path = dir.join(format!("{stem}.{ext}"));
            let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let text = String::from_utf8_lossy(&bytes);
            let escaped = expected.replace('"', "&quot;");
            assert!(
                text.contains(hash) && (text.contains(expected) || text.contains(&escaped)),
                "{} does not carry its provenance",
                path.display()
            );
            assert!(
                text.contains(env!("CARGO_PKG_VERSION")),
                "{}",
                path.display()
            );
        }
    }
}

fn compare(out: &Path, extra: &[&str]) -> Output {
    ok(corral()
        .args([
            "compare",
            "worlds/tiny.toml",
            "--trials",
            "4",
            "--seed-base",
            "5",
            "--algorithms",
            "rigid,adaptive",
            "--jobs",
            "2",
            "--fault",
            FAULT,
            "--out",
        ])
        .arg(out)
        .args(extra))
}

#[test]
fn compare_and_merge_outputs_record_the_build_world_faults_seeds_and_command() {
    let dir = temp_dir("compare");
    let whole = dir.join("whole");
    compare(&whole, &[]);
    let summary = json(&whole.join("summary.json"));
    check_study(&summary["provenance"], "summary.json", true);
    let manifest = json(&whole.join("shard.json"));
    check_study(&manifest["provenance"], "shard.json", true);
    assert_eq!(summary["provenance"], manifest["provenance"]);
    // trials.csv keeps a plain CSV header; its sidecars say how it was made.
    let csv = std::fs::read_to_string(whole.join("trials.csv")).unwrap();
    assert!(csv.starts_with("world,algorithm,seed,"));
    let invocation = json(&whole.join("invocation.json"));
    let command: Vec<&str> = invocation["command_line"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a.as_str().unwrap())
        .collect();
    assert!(
        command.contains(&"compare") && command.contains(&FAULT),
        "{command:?}"
    );
    assert_eq!(invocation["world_path"], "worlds/tiny.toml");
    let hash = summary["provenance"]["world_hash"]
        .as_str()
        .unwrap()
        .to_owned();
    check_figures(&whole, &["time", "survival", "energy"], &hash, FAULT);

    // Shards carry the same record, and so does their merge.
    let shards: Vec<PathBuf> = (0..2)
        .map(|i| {
            let out = dir.join(format!("shard{i}"));
            compare(&out, &["--shard", &format!("{i}/2")]);
            out
        })
        .collect();
    let merged = dir.join("merged");
    ok(corral()
        .arg("merge")
        .args(&shards)
        .arg("--out")
        .arg(&merged));
    for file in [
        "summary.json",
        "shard.json",
        "trials.csv",
        "time.svg",
        "survival.svg",
        "energy.pdf",
    ] {
        assert_eq!(
            std::fs::read(merged.join(file)).unwrap(),
            std::fs::read(whole.join(file)).unwrap(),
            "{file}: merged shards and one run differ"
        );
    }
    let invocation = json(&merged.join("invocation.json"));
    assert_eq!(
        invocation["inputs"].as_array().unwrap().len(),
        2,
        "the shards' invocations"
    );

    // Shards of another study (no fault) are not merged with these.
    let other = dir.join("other");
    ok(corral()
        .args([
            "compare",
            "worlds/tiny.toml",
            "--trials",
            "4",
            "--seed-base",
            "5",
            "--algorithms",
            "rigid,adaptive",
            "--shard",
            "1/2",
            "--out",
        ])
        .arg(&other));
    let refused = corral()
        .arg("merge")
        .arg(&shards[0])
        .arg(&other)
        .arg("--out")
        .arg(dir.join("mixed"))
        .output()
        .unwrap();
    let message = String::from_utf8_lossy(&refused.stderr);
    assert_eq!(refused.status.code(), Some(2), "{message}");
    assert!(message.contains("faults:"), "{message}");
}

#[test]
fn a_baseline_is_told_apart_before_it_is_compared_and_never_overwritten_by_default() {
    let dir = temp_dir("baseline");
    // The default --out, runs/compare-tiny, made the baseline: run from `dir`.
    let worlds = std::env::current_dir().unwrap().join("worlds");
    std::fs::create_dir_all(dir.join("worlds")).unwrap();
    std::fs::copy(worlds.join("tiny.toml"), dir.join("worlds/tiny.toml")).unwrap();
    let run = |extra: &[&str]| {
        ok(corral()
            .current_dir(&dir)
            .args([
                "compare",
                "worlds/tiny.toml",
                "--trials",
                "3",
                "--jobs",
                "2",
            ])
            .args(extra))
    };
    run(&[]);
    let baseline = dir.join("runs/compare-tiny");
    let before = std::fs::read(baseline.join("trials.csv")).unwrap();
    let second = run(&["--baseline", "runs/compare-tiny", "--fault", FAULT]);
    let stderr = String::from_utf8_lossy(&second.stderr);
    assert!(stderr.contains("differs from this run in"), "{stderr}");
    assert!(stderr.contains("faults: none -> "), "{stderr}");
    assert_eq!(
        std::fs::read(baseline.join("trials.csv")).unwrap(),
        before,
        "the baseline is untouched"
    );
    assert!(
        dir.join("runs/compare-tiny-2/summary.json").exists(),
        "{stderr}"
    );
}

#[test]
fn sweep_and_run_outputs_and_logs_record_their_provenance() {
    let dir = temp_dir("sweep");
    let out = dir.join("sweep");
    let sweep = ok(corral()
        .args([
            "sweep",
            "worlds/tiny.toml",
            "--set",
            "hunters.count=3,4",
            "--trials",
            "2",
            "--jobs",
            "2",
            "--out",
        ])
        .arg(&out));
    let table = String::from_utf8_lossy(&sweep.stdout);
    assert!(
        table.contains("hunters.count") && table.contains("adaptive"),
        "{table}"
    );
    let summary = json(&out.join("summary.json"));
    assert_eq!(
        summary["provenance"]["overrides"],
        serde_json::json!(["hunters.count=3,4"])
    );
    assert_eq!(summary["points"].as_array().unwrap().len(), 2);
    assert!(
        std::fs::read_to_string(out.join("summary.txt"))
            .unwrap()
            .contains("hunters.count")
    );
    let hash = summary["provenance"]["world_hash"]
        .as_str()
        .unwrap()
        .to_owned();
    check_figures(&out, &["sweep-hunters.count"], &hash, "hunters.count=3,4");
    assert!(json(&out.join("invocation.json"))["command_line"].is_array());

    let log = dir.join("run.mcap");
    let summary_path = dir.join("run.json");
    ok(corral()
        .args([
            "run",
            "worlds/tiny.toml",
            "--duration",
            "3",
            "--fault",
            FAULT,
            "--out",
        ])
        .arg(&log)
        .arg("--summary-json")
        .arg(&summary_path));
    let provenance = &json(&summary_path)["provenance"];
    assert_eq!(provenance["corral_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(provenance["world_path"], "worlds/tiny.toml");
    assert!(
        provenance["faults"][0]
            .as_str()
            .unwrap()
            .contains("kind = \"stop\"")
    );
    assert!(provenance["command_line"].as_array().unwrap().len() > 3);
    let inspect = ok(corral().arg("inspect").arg(&log));
    let text = String::from_utf8_lossy(&inspect.stdout);
    for key in [
        "git_commit = ",
        "build_features = ",
        "world_hash = ",
        "faults = ",
        "command_line = ",
    ] {
        assert!(text.contains(key), "the log's metadata lacks {key}: {text}");
    }
    assert!(
        text.contains(provenance["world_hash"].as_str().unwrap()),
        "{text}"
    );
}
