//! Outputs never replace inputs, devices or each other, and appear whole or
//! not at all; inputs are regular files of bounded size whose rows are
//! checked before anything is written. Each through the binary.

use crate::common;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use common::{assert_bad_input, corral_command, fresh_dir, make_fifo, run_ok};

/// A finished 4-trial compare of tiny.toml in `dir`/`name`.
fn compare_output(dir: &Path, name: &str, extra: &[&str]) -> PathBuf {
    let out = dir.join(name);
    run_ok(
        corral_command()
            .args([
                "compare",
                "worlds/tiny.toml",
                "--trials",
                "4",
                "--jobs",
                "1",
            ])
            .args(extra)
            .arg("--out")
            .arg(&out),
    );
    out
}

fn names_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn the_summary_never_replaces_the_world_the_log_or_a_fifo() {
    let dir = fresh_dir("summary-json");
    let world = dir.join("w.toml");
    std::fs::copy("worlds/tiny.toml", &world).unwrap();
    let before = std::fs::read(&world).unwrap();
    let over_world = corral_command()
        .args(["run", "--no-log", "--summary-json"])
        .arg(&world)
        .arg(&world)
        .output()
        .unwrap();
    assert_bad_input(&over_world, &["--summary-json", "w.toml", "input"]);
    assert_eq!(std::fs::read(&world).unwrap(), before);
    let log = dir.join("run.mcap");
    let over_log = corral_command()
        .arg("run")
        .arg(&world)
        .arg("--out")
        .arg(&log)
        .arg("--summary-json")
        .arg(&log)
        .output()
        .unwrap();
    assert_bad_input(&over_log, &["--summary-json", "run.mcap"]);
    let fifo = dir.join("summary.fifo");
    make_fifo(&fifo);
    let started = Instant::now();
    let into_fifo = corral_command()
        .args(["run", "--no-log", "--summary-json"])
        .arg(&fifo)
        .arg(&world)
        .output()
        .unwrap();
    assert_bad_input(&into_fifo, &["summary.fifo", "not a regular file"]);
    assert!(started.elapsed() < Duration::from_secs(10));
    // A good summary appears whole, with no partial file beside it.
    let json = dir.join("s.json");
    run_ok(
        corral_command()
            .args(["run", "--no-log", "--summary-json"])
            .arg(&json)
            .arg(&world),
    );
    assert!(
        std::fs::read_to_string(&json)
            .unwrap()
            .contains("\"outcome\"")
    );
    assert!(!names_in(&dir).iter().any(|n| n.contains(".partial-")));
}

#[test]
fn diff_writes_its_csv_only_to_a_new_path_or_a_regular_file() {
    let dir = fresh_dir("diff-csv");
    let log = dir.join("a.mcap");
    run_ok(
        corral_command()
            .args(["run", "worlds/tiny.toml", "--duration", "2", "--out"])
            .arg(&log),
    );
    let fifo = dir.join("deviation.fifo");
    make_fifo(&fifo);
    for (target, words) in [
        (fifo.clone(), vec!["--csv", "not a regular file"]),
        (log.clone(), vec!["--csv", "input"]),
        (PathBuf::from("/dev/null"), vec!["--csv", "/dev/null"]),
    ] {
        let output = corral_command()
            .arg("diff")
            .arg(&log)
            .arg(&log)
            .arg("--csv")
            .arg(&target)
            .output()
            .unwrap();
        assert_bad_input(&output, &words);
    }
    assert!(
        std::fs::metadata("/dev/null")
            .unwrap()
            .file_type()
            .is_char_device_like()
    );
}

/// `is_char_device` through a small trait so the assertion above reads.
trait CharDevice {
    fn is_char_device_like(&self) -> bool;
}

impl CharDevice for std::fs::FileType {
    fn is_char_device_like(&self) -> bool {
        use std::os::unix::fs::FileTypeExt;
        self.is_char_device()
    }
}

#[test]
fn a_live_server_that_cannot_bind_leaves_the_finished_log_as_it_was() {
    let dir = fresh_dir("live-port");
    let log = dir.join("run.mcap");
    run_ok(
        corral_command()
            .args(["run", "worlds/tiny.toml", "--duration", "2", "--out"])
            .arg(&log),
    );
    let before = std::fs::read(&log).unwrap();
    let taken = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = taken.local_addr().unwrap().port().to_string();
    let output = corral_command()
        .args([
            "run",
            "worlds/tiny.toml",
            "--live",
            "--port",
            &port,
            "--out",
        ])
        .arg(&log)
        .output()
        .unwrap();
    assert_bad_input(&output, &[&port]);
    assert_eq!(std::fs::read(&log).unwrap(), before, "the log was replaced");
    assert_eq!(names_in(&dir), ["run.mcap"]);
}

#[test]
fn compare_refuses_to_overwrite_its_baseline_or_to_compare_another_world() {
    let dir = fresh_dir("baseline");
    let base = compare_output(&dir, "base", &[]);
    let before = std::fs::read(base.join("trials.csv")).unwrap();
    let onto_itself = corral_command()
        .args(["compare", "worlds/tiny.toml", "--trials", "4", "--baseline"])
        .arg(&base)
        .arg("--out")
        .arg(&base)
        .output()
        .unwrap();
    assert_bad_input(&onto_itself, &["--baseline", "overwrite"]);
    assert_eq!(std::fs::read(base.join("trials.csv")).unwrap(), before);
    let other_world = corral_command()
        .args([
            "compare",
            "worlds/corner.toml",
            "--trials",
            "4",
            "--baseline",
        ])
        .arg(&base)
        .arg("--out")
        .arg(dir.join("corner"))
        .output()
        .unwrap();
    assert_bad_input(&other_world, &["tiny.toml", "corner.toml"]);
    assert!(
        !dir.join("corner").exists(),
        "nothing written before the check"
    );
    // A baseline whose rows are not finite numbers is refused, by row.
    let text = String::from_utf8(before).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let fields: Vec<&str> = lines[2].split(',').collect();
    let mut broken: Vec<String> = fields.iter().map(|f| (*f).to_owned()).collect();
    broken[6] = "NaN".into();
    lines[2] = broken.join(",");
    let nan = dir.join("nan");
    std::fs::create_dir_all(&nan).unwrap();
    std::fs::write(nan.join("trials.csv"), lines.join("\n") + "\n").unwrap();
    std::fs::copy(base.join("shard.json"), nan.join("shard.json")).unwrap();
    let output = corral_command()
        .args(["compare", "worlds/tiny.toml", "--trials", "4", "--baseline"])
        .arg(&nan)
        .arg("--out")
        .arg(dir.join("after-nan"))
        .output()
        .unwrap();
    assert_bad_input(&output, &["line 3", "energy_used"]);
    // A FIFO for trials.csv is refused at once, not read.
    let fifo_dir = dir.join("fifo");
    std::fs::create_dir_all(&fifo_dir).unwrap();
    make_fifo(&fifo_dir.join("trials.csv"));
    std::fs::copy(base.join("shard.json"), fifo_dir.join("shard.json")).unwrap();
    let started = Instant::now();
    let output = corral_command()
        .args(["compare", "worlds/tiny.toml", "--trials", "4", "--baseline"])
        .arg(&fifo_dir)
        .arg("--out")
        .arg(dir.join("after-fifo"))
        .output()
        .unwrap();
    assert_bad_input(&output, &["trials.csv", "not a regular file"]);
    assert!(started.elapsed() < Duration::from_secs(10));
}

#[test]
fn merge_checks_every_row_and_count_before_it_writes() {
    let dir = fresh_dir("merge-rows");
    let s0 = compare_output(&dir, "s0", &["--shard", "0/2"]);
    let s1 = compare_output(&dir, "s1", &["--shard", "1/2"]);
    let merge = |shards: &[&PathBuf], out: &str| {
        corral_command()
            .arg("merge")
            .args(shards)
            .arg("--out")
            .arg(dir.join(out))
            .output()
            .unwrap()
    };
    // Shard 1's manifest over shard 0's rows: the seeds are not its own.
    let swapped = dir.join("swapped");
    std::fs::create_dir_all(&swapped).unwrap();
    std::fs::copy(s0.join("trials.csv"), swapped.join("trials.csv")).unwrap();
    std::fs::copy(s1.join("shard.json"), swapped.join("shard.json")).unwrap();
    assert_bad_input(&merge(&[&s0, &swapped], "m1"), &["row 2", "seed"]);
    assert!(!dir.join("m1").exists());
    // A shard that lost its rows.
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let header = std::fs::read_to_string(s1.join("trials.csv")).unwrap();
    std::fs::write(
        empty.join("trials.csv"),
        header.lines().next().unwrap().to_owned() + "\n",
    )
    .unwrap();
    let manifest = std::fs::read_to_string(s1.join("shard.json")).unwrap();
    std::fs::write(
        empty.join("shard.json"),
        manifest.replace("\"rows\": 4", "\"rows\": 0"),
    )
    .unwrap();
    assert_bad_input(&merge(&[&s0, &empty], "m2"), &["0 rows", "has 4"]);
    // A manifest that would size a huge allocation is refused at once.
    let huge = dir.join("huge");
    std::fs::create_dir_all(&huge).unwrap();
    std::fs::copy(s1.join("trials.csv"), huge.join("trials.csv")).unwrap();
    std::fs::write(
        huge.join("shard.json"),
        manifest.replace("\"shard_count\": 2", "\"shard_count\": 100000000"),
    )
    .unwrap();
    let started = Instant::now();
    let line = assert_bad_input(&merge(&[&s0, &huge], "m3"), &["shard_count 100000000"]);
    assert!(line.len() < 300, "{line}");
    assert!(started.elapsed() < Duration::from_secs(10));
    // trials.csv linked to an endless device.
    let zero = dir.join("zero");
    std::fs::create_dir_all(&zero).unwrap();
    std::os::unix::fs::symlink("/dev/zero", zero.join("trials.csv")).unwrap();
    std::fs::copy(s1.join("shard.json"), zero.join("shard.json")).unwrap();
    assert_bad_input(&merge(&[&s0, &zero], "m4"), &["not a regular file"]);
    // The good pair still merges, and onto one of its shards it may not.
    run_ok(
        corral_command()
            .arg("merge")
            .arg(&s0)
            .arg(&s1)
            .arg("--out")
            .arg(dir.join("good")),
    );
    assert_bad_input(&merge(&[&s0, &s1], "s0"), &["merge --out", "refusing"]);
}

#[test]
fn a_compare_whose_figure_cannot_be_written_leaves_the_earlier_outputs_whole() {
    let dir = fresh_dir("compare-fails");
    let out = compare_output(&dir, "out", &[]);
    assert!(out.join("shard.json").exists());
    // time.svg cannot be replaced (a directory stands there). The compare
    // is refused before its first run, so the directory still holds the
    // earlier compare whole, not a mix of two (it once failed after
    // writing trials.csv, and had to drop the manifest).
    std::fs::remove_file(out.join("time.svg")).unwrap();
    std::fs::create_dir_all(out.join("time.svg")).unwrap();
    let before: Vec<(String, Vec<u8>)> = names_in(&out)
        .into_iter()
        .filter(|n| n != "time.svg")
        .map(|n| (n.clone(), std::fs::read(out.join(&n)).unwrap()))
        .collect();
    let output = corral_command()
        .args([
            "compare",
            "worlds/tiny.toml",
            "--trials",
            "4",
            "--seed-base",
            "101",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert_bad_input(&output, &["time.svg"]);
    let names = names_in(&out);
    assert!(!names.iter().any(|n| n.contains(".partial-")), "{names:?}");
    for (name, bytes) in before {
        assert_eq!(
            std::fs::read(out.join(&name)).unwrap(),
            bytes,
            "{name} changed"
        );
    }
}

#[test]
fn layout_writes_whole_to_out_and_never_over_its_world() {
    let dir = fresh_dir("layout-out");
    let world = dir.join("w.toml");
    std::fs::copy("worlds/tiny.toml", &world).unwrap();
    let out = dir.join("corral.json");
    run_ok(
        corral_command()
            .arg("layout")
            .arg(&world)
            .arg("--out")
            .arg(&out),
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert!(json["configById"].is_object());
    let over = corral_command()
        .arg("layout")
        .arg(&world)
        .arg("--out")
        .arg(&world)
        .output()
        .unwrap();
    assert_bad_input(&over, &["--out", "input"]);
    assert_eq!(
        std::fs::read(&world).unwrap(),
        std::fs::read("worlds/tiny.toml").unwrap()
    );
}

#[test]
fn a_world_file_that_an_output_would_replace_is_refused_before_any_run() {
    // Every name compare writes, and the sweep's, as the world's own name
    // in the output directory: refused with exit 2, the world untouched,
    // nothing else written.
    let world = std::fs::read_to_string("worlds/tiny.toml").unwrap();
    let compare_names = [
        "trials.csv",
        "summary.json",
        "shard.json",
        "invocation.json",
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
    let sweep_names = [
        "summary.json",
        "summary.txt",
        "invocation.json",
        "sweep-hunters.count.svg",
    ];
    let runs = compare_names
        .iter()
        .map(|name| ("compare", *name))
        .chain(sweep_names.iter().map(|name| ("sweep", *name)));
    for (k, (command, name)) in runs.enumerate() {
        let dir = fresh_dir(&format!("world-as-output-{k}"));
        let path = dir.join(name);
        std::fs::write(&path, &world).unwrap();
        let mut run = corral_command();
        run.arg(command).arg(&path);
        if command == "sweep" {
            run.args(["--set", "hunters.count=2,3"]);
        }
        let output = run
            .args(["--trials", "1", "--jobs", "1", "--out"])
            .arg(&dir)
            .output()
            .unwrap();
        assert_bad_input(&output, &["--out", name, "is the input"]);
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            world,
            "{command} over {name}"
        );
        assert_eq!(
            names_in(&dir),
            vec![name.to_owned()],
            "{command} over {name}"
        );
    }
}

#[test]
fn a_figure_path_that_cannot_be_written_is_refused_before_any_run() {
    let dir = fresh_dir("figure-path-is-a-directory");
    std::fs::create_dir_all(dir.join("time.pdf")).unwrap();
    let output = corral_command()
        .args([
            "compare",
            "worlds/tiny.toml",
            "--trials",
            "2",
            "--jobs",
            "1",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert_bad_input(&output, &["time.pdf", "not a regular file"]);
    assert_eq!(names_in(&dir), vec!["time.pdf".to_owned()]);
}

#[test]
fn a_second_writer_into_one_output_directory_is_refused() {
    let dir = common::fresh_dir("locked-out");
    std::fs::create_dir_all(&dir).unwrap();
    // The lock a running compare holds (an flock on the directory), taken
    // here by the test as a first writer would.
    let first_writer = std::fs::File::open(&dir).unwrap();
    first_writer.try_lock().unwrap();
    let compare = [
        "compare",
        "worlds/tiny.toml",
        "--trials",
        "1",
        "--jobs",
        "1",
    ];
    for command in [
        compare.to_vec(),
        vec![
            "sweep",
            "worlds/tiny.toml",
            "--trials",
            "1",
            "--jobs",
            "1",
            "--set",
            "timing.max_time_s=5,6",
        ],
    ] {
        let output = common::corral_command()
            .args(&command)
            .arg("--out")
            .arg(&dir)
            .output()
            .unwrap();
        common::assert_bad_input(&output, &["--out", "another corral is writing there"]);
    }
    // Nothing was written beside the first writer's files.
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
    drop(first_writer);
    common::run_ok(
        common::corral_command()
            .args(compare)
            .arg("--out")
            .arg(&dir),
    );
    let _ = std::fs::remove_dir_all(&dir);
}
