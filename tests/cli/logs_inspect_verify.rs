//! Logs through the built binary: default path, inspect, verify (passing on a
//! fresh log, failing on an edited world), and a SIGINT that still leaves a readable file.

use crate::common;
use crate::common::corral_command as corral;

use std::path::PathBuf;
use std::process::Command;
use std::time::Duration;

fn temp_dir() -> PathBuf {
    common::scratch_dir("cli-logs")
}

#[test]
fn inspect_and_verify_a_fresh_log_then_fail_on_an_edited_world() {
    let dir = temp_dir();
    let log = dir.join("paper.mcap");
    let output = corral()
        .args(["run", "worlds/paper.toml", "--seed", "3", "--out"])
        .arg(&log)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let inspect = corral().arg("inspect").arg(&log).output().unwrap();
    let text = String::from_utf8_lossy(&inspect.stdout);
    assert!(inspect.status.success());
    for needle in [
        "/robots",
        "/formation",
        "/tf",
        "/events",
        "/metrics",
        "/robot_states",
        "corral.RobotStates",
        "seed = 3",
        "outcome: captured",
    ] {
        assert!(text.contains(needle), "inspect lacks {needle}:\n{text}");
    }
    let verify = corral().arg("verify").arg(&log).output().unwrap();
    assert_eq!(
        verify.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&verify.stdout)
    );
    assert!(String::from_utf8_lossy(&verify.stdout).contains("identical"));

    // The same log checked against an edited world diverges and names where.
    let edited = dir.join("paper-edited.toml");
    let world = std::fs::read_to_string("worlds/paper.toml").unwrap();
    std::fs::write(
        &edited,
        world.replace("max_wheel_speed_cm_s = 30.0", "max_wheel_speed_cm_s = 29.0"),
    )
    .unwrap();
    let verify = corral()
        .arg("verify")
        .arg(&log)
        .arg("--world")
        .arg(&edited)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&verify.stdout);
    assert_eq!(verify.status.code(), Some(1), "{text}");
    assert!(
        text.contains("diverged at t =") && text.contains("robot"),
        "{text}"
    );
}

#[test]
fn verify_fails_when_the_attached_world_was_edited() {
    let dir = temp_dir();
    let log = dir.join("tiny.mcap");
    run_tiny(&log, "5");
    // Rewrite the log with an edited world attachment (everything else copied).
    let tampered = dir.join("tiny-tampered.mcap");
    copy_log(
        &log,
        &tampered,
        LogEdit {
            world: &|text| text.replace("max_speed_cm_s = 15.0", "max_speed_cm_s = 14.0"),
            ..LogEdit::NONE
        },
    );
    let untouched = corral().arg("verify").arg(&log).output().unwrap();
    assert_eq!(
        untouched.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&untouched.stdout)
    );
    let verify = corral().arg("verify").arg(&tampered).output().unwrap();
    assert_eq!(
        verify.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&verify.stdout)
    );
}

/// `corral run worlds/tiny.toml --duration SECONDS --out LOG`, which must succeed.
fn run_tiny(log: &std::path::Path, seconds: &str) {
    let status = corral()
        .args(["run", "worlds/tiny.toml", "--duration", seconds, "--out"])
        .arg(log)
        .status()
        .unwrap();
    assert!(status.success());
}

/// A divergence says which build wrote the log: another build, or one
/// without enhanced determinism, explains bits that differ.
#[test]
fn verify_names_the_build_that_wrote_a_diverging_log() {
    let dir = temp_dir();
    let log = dir.join("tiny-build.mcap");
    run_tiny(&log, "5");
    let inspect = corral().arg("inspect").arg(&log).output().unwrap();
    let this_build = corral::logging::build_name();
    assert!(
        String::from_utf8_lossy(&inspect.stdout).contains(&format!("build = {this_build}")),
        "the log records its build"
    );
    let other = if this_build == "default" {
        "enhanced-determinism"
    } else {
        "default"
    };
    let foreign = dir.join("tiny-foreign.mcap");
    copy_log(
        &log,
        &foreign,
        LogEdit {
            metadata: &|name, entries| {
                if name == "corral" {
                    entries.insert("build".to_owned(), other.to_owned());
                }
            },
            world: &|text| text.replace("max_speed_cm_s = 15.0", "max_speed_cm_s = 14.0"),
            ..LogEdit::NONE
        },
    );
    let verify = corral().arg("verify").arg(&foreign).output().unwrap();
    let text = String::from_utf8_lossy(&verify.stdout);
    assert_eq!(verify.status.code(), Some(1), "{text}");
    assert!(
        text.contains(&format!(
            "written by a {other} build and this is a {this_build} build"
        )),
        "{text}"
    );
}

#[test]
fn verify_replays_under_the_runs_own_time_limit() {
    // --duration 200 outlasts tiny.toml's 60 s limit; verify must replay all 200 s.
    let dir = temp_dir();
    let log = dir.join("long.mcap");
    let output = corral()
        .args([
            "run",
            "worlds/tiny.toml",
            "--algorithm",
            "patrol",
            "--duration",
            "200",
            "--out",
        ])
        .arg(&log)
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&output.stdout).contains("simulated 200.00 s"));
    let verify = corral().arg("verify").arg(&log).output().unwrap();
    let text = String::from_utf8_lossy(&verify.stdout);
    assert_eq!(verify.status.code(), Some(0), "{text}");
    assert!(text.contains("6001 frames"), "{text}");
}

#[test]
fn default_log_path_is_printed_and_no_log_writes_none() {
    let dir = temp_dir().join("default");
    std::fs::create_dir_all(&dir).unwrap();
    let world = std::fs::canonicalize("worlds/tiny.toml").unwrap();
    let output = corral()
        .current_dir(&dir)
        .arg("run")
        .arg(&world)
        .args(["--duration", "1"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(
        text.contains("log: runs/tiny-adaptive-seed3.mcap"),
        "{text}"
    );
    assert!(dir.join("runs/tiny-adaptive-seed3.mcap").exists());
    let none = dir.join("none");
    std::fs::create_dir_all(&none).unwrap();
    let output = corral()
        .current_dir(&none)
        .arg("run")
        .arg(&world)
        .args(["--duration", "1", "--no-log"])
        .output()
        .unwrap();
    assert!(output.status.success());
    assert!(!none.join("runs").exists());
}

#[test]
fn sigint_midway_leaves_a_finished_readable_log() {
    interrupted_run_leaves_a_finished_readable_log("-INT");
}

#[test]
fn sigterm_midway_leaves_a_finished_readable_log() {
    // What kill, Slurm and Kubernetes send.
    interrupted_run_leaves_a_finished_readable_log("-TERM");
}

fn interrupted_run_leaves_a_finished_readable_log(signal: &str) {
    let dir = temp_dir().join(signal.trim_start_matches('-'));
    std::fs::create_dir_all(&dir).unwrap();
    let log = dir.join("interrupted.mcap");
    let summary_json = dir.join("summary.json");
    let child = corral()
        .args(["run", "worlds/swarm.toml", "--duration", "100000", "--out"])
        .arg(&log)
        .arg("--summary-json")
        .arg(&summary_json)
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1500));
    // Until it is finished, the log is written under another name: a file
    // at the final path is always a whole log.
    assert!(!log.exists(), "the log appears only when finished");
    let status = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let output = child.wait_with_output().unwrap();
    assert_eq!(output.status.code(), Some(130), "{signal}");
    assert!(String::from_utf8_lossy(&output.stdout).contains("interrupted at"));
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .filter(|n| n != "interrupted.mcap" && n != "summary.json")
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    let bytes = std::fs::read(&log).unwrap();
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("finished file has a summary");
    assert!(summary.stats.unwrap().message_count > 0);
    let overview = corral::logging::LogFile::open(&log)
        .unwrap()
        .overview()
        .unwrap();
    assert_eq!(overview.metadata["corral.outcome"]["interrupted"], "true");
    // Recorded as interrupted, with the time, not as a timeout.
    assert_eq!(
        overview.metadata["corral.outcome"]["outcome"],
        "interrupted"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary_json).unwrap()).unwrap();
    assert_eq!(json["outcome"], "interrupted", "{json}");
    assert!(json["sim_time_s"].as_f64().unwrap() > 0.0);
    // Every message reads back, CRCs included.
    assert!(mcap::MessageStream::new(&bytes).unwrap().all(|m| m.is_ok()));
}

/// What [`copy_log`] changes on the way.
/// Rewrites a message's bytes, given its topic and schema.
type EditData = dyn Fn(&str, &mcap::Schema<'_>, &[u8]) -> Vec<u8>;

struct LogEdit<'a> {
    /// Edit metadata records by name.
    metadata: &'a dyn Fn(&str, &mut std::collections::BTreeMap<String, String>),
    /// Edit the attached world file's text.
    world: &'a dyn Fn(&str) -> String,
    /// Keep a message (by topic and log time in ns)?
    keep: &'a dyn Fn(&str, u64) -> bool,
    /// Edit a kept message's bytes (by topic and its schema).
    data: &'a EditData,
    /// Edit a channel's schema bytes (by topic).
    schema: &'a dyn Fn(&str, &[u8]) -> Vec<u8>,
}

impl LogEdit<'_> {
    const NONE: LogEdit<'static> = LogEdit {
        metadata: &|_, _| {},
        world: &|text| text.to_owned(),
        keep: &|_, _| true,
        data: &|_, _, data| data.to_vec(),
        schema: &|_, data| data.to_vec(),
    };
}

/// Copy `log` to `out` record by record (metadata, attachments, messages), as edited.
fn copy_log(log: &std::path::Path, out: &std::path::Path, edit: LogEdit<'_>) {
    let bytes = std::fs::read(log).unwrap();
    let mut writer = mcap::WriteOptions::new()
        .create(std::io::BufWriter::new(std::fs::File::create(out).unwrap()))
        .unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    for index in &summary.metadata_indexes {
        let mut metadata = mcap::read::metadata(&bytes, index).unwrap();
        (edit.metadata)(&metadata.name.clone(), &mut metadata.metadata);
        writer.write_metadata(&metadata).unwrap();
    }
    for index in &summary.attachment_indexes {
        let original = mcap::read::attachment(&bytes, index).unwrap();
        let text = (edit.world)(std::str::from_utf8(&original.data).unwrap());
        writer
            .attach(&mcap::Attachment {
                data: std::borrow::Cow::Borrowed(text.as_bytes()),
                name: original.name.clone(),
                ..original
            })
            .unwrap();
    }
    let mut channels: std::collections::BTreeMap<u16, std::sync::Arc<mcap::Channel<'_>>> =
        std::collections::BTreeMap::new();
    for message in mcap::MessageStream::new(&bytes).unwrap() {
        let message = message.unwrap();
        if (edit.keep)(&message.channel.topic, message.log_time) {
            let schema = message.channel.schema.as_ref().expect("a schema");
            let data = (edit.data)(&message.channel.topic, schema, &message.data);
            let channel = channels
                .entry(message.channel.id)
                .or_insert_with(|| {
                    let schema_data = (edit.schema)(&message.channel.topic, &schema.data);
                    std::sync::Arc::new(mcap::Channel {
                        schema: Some(std::sync::Arc::new(mcap::Schema {
                            data: std::borrow::Cow::Owned(schema_data),
                            ..(**schema).clone()
                        })),
                        ..(*message.channel).clone()
                    })
                })
                .clone();
            writer
                .write(&mcap::Message {
                    data: std::borrow::Cow::Owned(data),
                    channel,
                    ..message
                })
                .unwrap();
        }
    }
    writer.finish().unwrap();
}

/// A `/robot_states` message re-encoded without robot 1 (with the log's own schema).
fn without_robot_1(topic: &str, schema: &mcap::Schema<'_>, data: &[u8]) -> Vec<u8> {
    use prost_reflect::{DescriptorPool, DynamicMessage, Value};
    if topic != "/robot_states" {
        return data.to_vec();
    }
    let pool = DescriptorPool::decode(&schema.data[..]).unwrap();
    let descriptor = pool.get_message_by_name(&schema.name).unwrap();
    let mut message = DynamicMessage::decode(descriptor, data).unwrap();
    let robots = message.get_field_by_name_mut("robots").unwrap();
    if let Value::List(list) = robots {
        list.retain(|r| {
            r.as_message()
                .unwrap()
                .get_field_by_name("id")
                .unwrap()
                .as_u32()
                != Some(1)
        });
    }
    prost::Message::encode_to_vec(&message)
}

/// Copy `log` to `out` with only the messages `keep` accepts.
fn rewrite_log(log: &std::path::Path, out: &std::path::Path, keep: impl Fn(&str, u64) -> bool) {
    copy_log(
        log,
        out,
        LogEdit {
            keep: &keep,
            ..LogEdit::NONE
        },
    );
}

#[test]
fn verify_fails_on_a_log_with_nothing_to_check_or_cut_short() {
    let dir = temp_dir();
    let log = dir.join("tiny.mcap");
    run_tiny(&log, "3");
    let is_state = |topic: &str| topic == "/robot_states";
    // Every robot state removed: nothing to verify is a failure, not "identical".
    let stateless = dir.join("stateless.mcap");
    rewrite_log(&log, &stateless, |topic, _| !is_state(topic));
    let verify = corral().arg("verify").arg(&stateless).output().unwrap();
    let text = String::from_utf8_lossy(&verify.stdout);
    assert_eq!(verify.status.code(), Some(1), "{text}");
    assert!(text.contains("no /robot_states messages"), "{text}");
    // Frames after 2 s removed: they stop before the recorded end (3 s).
    let cut = dir.join("cut.mcap");
    rewrite_log(&log, &cut, |topic, time| {
        !is_state(topic) || time <= 2_000_000_000
    });
    let verify = corral().arg("verify").arg(&cut).output().unwrap();
    let text = String::from_utf8_lossy(&verify.stdout);
    assert_eq!(verify.status.code(), Some(1), "{text}");
    assert!(text.contains("stop at 2.0"), "{text}");
    // One robot's states removed: a frame without every robot.
    let partial = dir.join("partial.mcap");
    copy_log(
        &log,
        &partial,
        LogEdit {
            data: &without_robot_1,
            ..LogEdit::NONE
        },
    );
    let verify = corral().arg("verify").arg(&partial).output().unwrap();
    let text = String::from_utf8_lossy(&verify.stdout);
    assert_eq!(verify.status.code(), Some(1), "{text}");
    assert!(text.contains("holds 4 states, not one for each"), "{text}");
    // The untouched log still verifies.
    let verify = corral().arg("verify").arg(&log).output().unwrap();
    assert_eq!(
        verify.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&verify.stdout)
    );
}

#[test]
fn a_write_error_mid_run_stops_the_run_with_a_clear_error_and_keeps_what_was_written() {
    // A file-size limit makes the log's writes fail part-way, as a full disk would.
    let dir = temp_dir().join("write-error");
    std::fs::create_dir_all(&dir).unwrap();
    let log = dir.join("big.mcap");
    let output = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -f 200; exec '{}' run worlds/swarm.toml --duration 30 --out '{}'",
            env!("CARGO_BIN_EXE_corral"),
            log.display()
        ))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("File too large") && stderr.contains("the run stopped at"),
        "{stderr}"
    );
    assert!(!log.exists(), "no whole-looking log at the final path");
    let kept: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(kept.len(), 1, "{kept:?}");
    assert!(
        stderr.contains(&*kept[0].display().to_string()),
        "names the kept file: {stderr}"
    );
    assert!(std::fs::metadata(&kept[0]).unwrap().len() > 0);
}

#[test]
fn verify_of_a_crafted_log_ends_by_what_the_log_holds() {
    let dir = temp_dir().join("crafted");
    std::fs::create_dir_all(&dir).unwrap();
    let log = dir.join("tiny.mcap");
    run_tiny(&log, "3");
    let craft =
        |name: &str, edit: &dyn Fn(&mut std::collections::BTreeMap<String, String>, &str)| {
            let out = dir.join(name);
            copy_log(
                &log,
                &out,
                LogEdit {
                    metadata: &|record, metadata| edit(metadata, record),
                    ..LogEdit::NONE
                },
            );
            out
        };
    // A step count of 1e18 in the metadata: the replay stops with the frames.
    let huge_steps = craft("steps.mcap", &|m, record| {
        if record == "corral.outcome" {
            m.insert("steps".into(), "1000000000000000000".into());
        }
    });
    let started = std::time::Instant::now();
    let output = corral().arg("verify").arg(&huge_steps).output().unwrap();
    assert!(started.elapsed() < Duration::from_secs(20), "verify ran on");
    assert_eq!(
        output.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&output.stdout)
    );
    // A non-finite time limit is refused.
    let nan_limit = craft("nan.mcap", &|m, record| {
        if record == "corral" {
            m.insert("max_time_s".into(), "NaN".into());
        }
    });
    let output = corral().arg("verify").arg(&nan_limit).output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("max_time_s"), "{stderr}");
}

/// A `/robot_states` message re-encoded with every robot's id set to 0.
fn every_robot_named_0(topic: &str, schema: &mcap::Schema<'_>, data: &[u8]) -> Vec<u8> {
    use prost_reflect::{DescriptorPool, DynamicMessage, Value};
    if topic != "/robot_states" {
        return data.to_vec();
    }
    let pool = DescriptorPool::decode(&schema.data[..]).unwrap();
    let descriptor = pool.get_message_by_name(&schema.name).unwrap();
    let mut message = DynamicMessage::decode(descriptor, data).unwrap();
    if let Value::List(list) = message.get_field_by_name_mut("robots").unwrap() {
        for robot in list.iter_mut() {
            if let Value::Message(robot) = robot {
                robot.set_field_by_name("id", Value::U32(0));
            }
        }
    }
    prost::Message::encode_to_vec(&message)
}

#[test]
fn verify_and_diff_refuse_frames_that_do_not_name_each_robot_once() {
    let dir = temp_dir().join("robot-0");
    std::fs::create_dir_all(&dir).unwrap();
    let log = dir.join("tiny.mcap");
    run_tiny(&log, "2");
    let crafted = dir.join("all-robot-0.mcap");
    copy_log(
        &log,
        &crafted,
        LogEdit {
            data: &every_robot_named_0,
            ..LogEdit::NONE
        },
    );
    let output = corral().arg("verify").arg(&crafted).output().unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert_ne!(output.status.code(), Some(0), "{stdout}");
    assert!(stdout.contains("names robot 0 more than once"), "{stdout}");
    let output = corral()
        .arg("diff")
        .arg(&log)
        .arg(&crafted)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("does not name each of its"), "{stderr}");
}

#[test]
fn diff_counts_frames_one_log_lacks_as_a_difference() {
    let dir = temp_dir().join("lengths");
    std::fs::create_dir_all(&dir).unwrap();
    let (short, long) = (dir.join("short.mcap"), dir.join("long.mcap"));
    run_tiny(&short, "2");
    run_tiny(&long, "4");
    let output = corral()
        .arg("diff")
        .arg(&short)
        .arg(&long)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert_eq!(output.status.code(), Some(1), "{stdout}");
    assert!(stdout.contains("frames only in"), "{stdout}");
    assert!(stdout.contains("beyond tolerance"), "{stdout}");
    // The same log against itself is still within tolerance.
    let same = corral()
        .arg("diff")
        .arg(&short)
        .arg(&short)
        .output()
        .unwrap();
    assert_eq!(same.status.code(), Some(0));
}

#[test]
fn a_schema_prost_reflect_cannot_take_is_a_one_line_error() {
    let dir = temp_dir().join("proto4");
    std::fs::create_dir_all(&dir).unwrap();
    let log = dir.join("tiny.mcap");
    run_tiny(&log, "2");
    let crafted = dir.join("proto4.mcap");
    let proto4 = |topic: &str, data: &[u8]| {
        let mut data = data.to_vec();
        if topic == "/robot_states" {
            let at = data
                .windows(6)
                .position(|w| w == b"proto3")
                .expect("the schema names its syntax");
            data[at + 5] = b'4';
        }
        data
    };
    copy_log(
        &log,
        &crafted,
        LogEdit {
            schema: &proto4,
            ..LogEdit::NONE
        },
    );
    for args in [vec!["verify"], vec!["diff", log.to_str().unwrap()]] {
        let output = corral().args(&args).arg(&crafted).output().unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
        assert!(stderr.contains("proto4"), "{stderr}");
    }
}

#[test]
fn an_unfinished_log_is_named_as_such_and_recover_makes_it_readable() {
    let dir = temp_dir().join("recover");
    std::fs::create_dir_all(&dir).unwrap();
    let log = dir.join("tiny.mcap");
    // Long enough for more than one chunk; cut inside the second, so the
    // first is whole (a chunk cut short cannot have its CRC checked, and
    // recover writes none of it).
    run_tiny(&log, "20");
    let bytes = std::fs::read(&log).unwrap();
    let chunks = mcap::Summary::read(&bytes).unwrap().unwrap().chunk_indexes;
    assert!(chunks.len() >= 2, "{} chunks", chunks.len());
    let cut_at = (chunks[1].chunk_start_offset + chunks[1].chunk_length / 2) as usize;
    let cut = dir.join("cut.mcap");
    std::fs::write(&cut, &bytes[..cut_at]).unwrap();
    // Every reader names the log as unfinished and points to recover.
    for command in [
        vec!["inspect"],
        vec!["contacts"],
        vec!["verify"],
        vec!["diff", log.to_str().unwrap()],
    ] {
        let output = corral().args(&command).arg(&cut).output().unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{command:?}: {stderr}");
        assert!(stderr.contains("unfinished log"), "{command:?}: {stderr}");
        assert!(stderr.contains("corral recover"), "{command:?}: {stderr}");
    }
    let recovered = dir.join("recovered.mcap");
    let output = corral()
        .arg("recover")
        .arg(&cut)
        .arg("--out")
        .arg(&recovered)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(stdout.contains("cut short"), "{stdout}");
    // Finished and indexed: inspect reads it, and every message in it
    // reads back.
    let inspect = corral().arg("inspect").arg(&recovered).output().unwrap();
    assert!(
        inspect.status.success(),
        "{}",
        String::from_utf8_lossy(&inspect.stderr)
    );
    let text = std::fs::read(&recovered).unwrap();
    let summary = mcap::Summary::read(&text)
        .unwrap()
        .expect("a summary section");
    assert!(!summary.chunk_indexes.is_empty(), "indexed");
    let kept = mcap::MessageStream::new(&text).unwrap().count();
    assert!(kept > 0);
    // The frames it kept are the original's, bit for bit; the rest is
    // reported as missing.
    let diff = corral()
        .arg("diff")
        .arg(&log)
        .arg(&recovered)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&diff.stdout);
    assert_eq!(diff.status.code(), Some(1), "{stdout}");
    assert!(stdout.contains("no divergence"), "{stdout}");
    assert!(stdout.contains("frames only in"), "{stdout}");
    // It will not write over its input.
    let onto = corral()
        .arg("recover")
        .arg(&cut)
        .arg("--out")
        .arg(&cut)
        .output()
        .unwrap();
    assert_eq!(onto.status.code(), Some(2));
}

#[test]
fn a_full_stdout_is_one_line_and_exit_2_and_usage_errors_are_one_line() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        return;
    };
    for args in [vec!["layout"], vec!["check", "worlds/tiny.toml"]] {
        let output = corral()
            .args(&args)
            .stdout(full.try_clone().unwrap())
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
        assert!(stderr.contains("standard output"), "{stderr}");
    }
    let output = corral().args(["run", "--bogus"]).output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("--bogus") && stderr.contains("usage: corral run"),
        "{stderr}"
    );
}

#[test]
fn a_live_run_at_a_slow_pace_ends_within_a_second_of_sigterm() {
    let dir = temp_dir().join("slow-live");
    std::fs::create_dir_all(&dir).unwrap();
    let log = dir.join("slow.mcap");
    // 0.001 x real time: one physics step is 17 s of wall time.
    let mut child = corral()
        .args([
            "run",
            "worlds/tiny.toml",
            "--live",
            "--port",
            "0",
            "--speed",
            "0.001",
            "--out",
        ])
        .arg(&log)
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1500));
    let sent = std::time::Instant::now();
    assert!(
        Command::new("kill")
            .args(["-TERM", &child.id().to_string()])
            .status()
            .unwrap()
            .success()
    );
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        assert!(
            sent.elapsed() < Duration::from_secs(5),
            "still running 5 s after SIGTERM"
        );
        std::thread::sleep(Duration::from_millis(20));
    };
    let took = sent.elapsed();
    assert_eq!(status.code(), Some(130));
    assert!(
        took < Duration::from_secs(1),
        "ended {took:?} after SIGTERM"
    );
    assert!(log.exists(), "the log is finished");
}
