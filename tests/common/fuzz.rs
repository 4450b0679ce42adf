//! World-file fuzzing shared by the bounded test and the long campaign
//! example: generated worlds from hostile values, and byte- and
//! token-level mutations of the shipped worlds.
#![allow(dead_code)]

use std::path::Path;

use corral::{Simulation, WorldSpec};

/// Values chosen to break things: zero, negatives, extremes, f32 edges.
pub const HOSTILE_NUMBERS: &[&str] = &[
    "0",
    "-1",
    "1",
    "0.5",
    "1e-40",
    "1e39",
    "1.7e308",
    "-1.7e308",
    "nan",
    "inf",
    "-inf",
    "1e9",
    "3.4e38",
    "1e-9",
    "600.0",
    "280.0",
    "5",
    "33",
    "100",
    "4294967296",
    "18446744073709551615",
];

/// Keys of a world file with the numbers that go there.
pub const NUMERIC_KEYS: &[&str] = &[
    "arena.width_cm",
    "arena.height_cm",
    "arena.wall_thickness_cm",
    "hunters.count",
    "targets.count",
    "hunters.model.radius_cm",
    "hunters.model.mass_kg",
    "hunters.model.wheel_base_cm",
    "hunters.model.max_wheel_speed_cm_s",
    "hunters.model.max_wheel_accel_cm_s2",
    "hunters.model.max_drive_force_n",
    "hunters.model.lateral_grip",
    "targets.model.radius_cm",
    "targets.max_speed_cm_s",
    "sensing.detection_radius_cm",
    "sensing.position_noise_cm",
    "communication.range_cm",
    "communication.latency_s",
    "communication.drop_probability",
    "formation.radius_cm",
    "formation.min_hunters_center",
    "formation.min_hunters_border",
    "formation.center_time_constant_s",
    "capture.distance_cm",
    "capture.hold_s",
    "energy.budget",
    "timing.physics_dt_s",
    "timing.control_period_s",
    "timing.max_time_s",
    "logging.rate_hz",
];

/// A world file setting `keys[i] = values[j]` for each pair (dotted keys
/// under their tables).
pub fn world_with(settings: &[(usize, usize)]) -> String {
    let mut tables: std::collections::BTreeMap<String, Vec<String>> = Default::default();
    for &(k, v) in settings {
        let key = NUMERIC_KEYS[k % NUMERIC_KEYS.len()];
        let value = HOSTILE_NUMBERS[v % HOSTILE_NUMBERS.len()];
        let (table, rest) = key.split_once('.').unwrap();
        tables
            .entry(table.to_owned())
            .or_default()
            .push(format!("{rest} = {value}"));
    }
    let mut text = String::new();
    for (table, lines) in tables {
        text.push_str(&format!("[{table}]\n"));
        for line in lines {
            text.push_str(&line);
            text.push('\n');
        }
    }
    text
}

/// `text` with the byte at `at` replaced, or a slice removed or repeated.
pub fn mutate(text: &str, kind: u8, at: usize, len: usize, byte: u8) -> String {
    let mut bytes = text.as_bytes().to_vec();
    if bytes.is_empty() {
        return String::new();
    }
    let at = at % bytes.len();
    let end = (at + len % 32).min(bytes.len());
    match kind % 4 {
        0 => bytes[at] = byte,
        1 => {
            bytes.drain(at..end);
        }
        2 => {
            let slice = bytes[at..end].to_vec();
            bytes.splice(at..at, slice);
        }
        _ => {
            // Swap a number for a hostile one.
            let value = HOSTILE_NUMBERS[usize::from(byte) % HOSTILE_NUMBERS.len()].as_bytes();
            let start = (0..=at)
                .rev()
                .find(|&i| !bytes[i].is_ascii_digit() && bytes[i] != b'.')
                .map_or(0, |i| i + 1);
            let stop = (at..bytes.len())
                .find(|&i| !bytes[i].is_ascii_digit() && bytes[i] != b'.')
                .unwrap_or(bytes.len());
            bytes.splice(start..stop.max(start), value.iter().copied());
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

/// Parse, validate and, if accepted, build and step the world a little.
/// Anything may be refused; nothing may panic or hang. Returns whether the
/// world was accepted.
pub fn exercise(text: &str) -> bool {
    let Ok(spec) = WorldSpec::from_toml(Path::new("fuzz.toml"), text) else {
        return false;
    };
    // A world accepted with very many robots is spawned but not stepped
    // (that is a benchmark, not a fuzz case).
    let robots = spec.file.hunters.count + spec.file.targets.count;
    match Simulation::new(&spec, Some(1), None) {
        Ok(mut sim) if robots <= 200 => {
            for _ in 0..30 {
                if sim.step().is_some() {
                    break;
                }
            }
            true
        }
        Ok(_) => true,
        Err(_) => false,
    }
}

/// The shipped worlds, as mutation seeds.
pub fn shipped_worlds() -> Vec<String> {
    let mut worlds: Vec<String> = std::fs::read_dir("worlds")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| std::fs::read_to_string(p).unwrap())
        .collect();
    worlds.sort();
    worlds
}

/// Keys a `[[faults]]` entry may hold, and values to put there (right and
/// wrong types, lengths and ranges).
pub const FAULT_KEYS: &[&str] = &[
    "kind",
    "robot",
    "at_s",
    "random_at_s",
    "duration_s",
    "region_cm",
    "drop_probability",
    "latency_s",
    "probability",
    "max_wheel_speed_cm_s",
    "bogus",
];
pub const FAULT_VALUES: &[&str] = &[
    "\"stop\"",
    "\"blackout\"",
    "\"message_loss\"",
    "\"latency\"",
    "\"sensor_miss\"",
    "\"weak_motor\"",
    "\"leader\"",
    "\"follower\"",
    "\"captain\"",
    "0",
    "3",
    "-1",
    "99999999999",
    "0.5",
    "1.5",
    "1e308",
    "nan",
    "inf",
    "[1.0, 2.0]",
    "[2.0, 1.0]",
    "[1.0, 2.0, \"three\", [4]]",
    "[0.0, 0.0, 100.0, 100.0]",
    "[0.0, 0.0, 100.0]",
    "[]",
    "true",
    "{ a = 1 }",
];

/// The keys and values `picks` chooses, as `key = value` pairs. Half the
/// cases start from a kind and a start time, so that more of them get past
/// the parser to validation and the run.
fn fault_pairs(picks: &[(usize, usize)]) -> Vec<String> {
    let skeleton = picks.first().filter(|(k, _)| k % 2 == 0).map(|&(_, v)| {
        let kinds = [
            "stop",
            "blackout",
            "message_loss",
            "latency",
            "sensor_miss",
            "weak_motor",
        ];
        vec![
            format!("kind = \"{}\"", kinds[v % kinds.len()]),
            "at_s = 1.0".to_owned(),
        ]
    });
    let with_skeleton = skeleton.is_some();
    let picked = picks
        .iter()
        .skip(usize::from(with_skeleton))
        .filter(move |&&(k, _)| {
            // Keys the skeleton holds are not repeated.
            !with_skeleton || !matches!(FAULT_KEYS[k % FAULT_KEYS.len()], "kind" | "at_s")
        });
    skeleton
        .into_iter()
        .flatten()
        .chain(picked.map(|&(k, v)| {
            format!(
                "{} = {}",
                FAULT_KEYS[k % FAULT_KEYS.len()],
                FAULT_VALUES[v % FAULT_VALUES.len()]
            )
        }))
        .collect()
}

/// The paper world with one `[[faults]]` table of the picked keys.
pub fn fault_table(picks: &[(usize, usize)]) -> String {
    let paper = std::fs::read_to_string("worlds/paper.toml").unwrap();
    format!("{paper}\n[[faults]]\n{}\n", fault_pairs(picks).join("\n"))
}

/// A `--fault` string of the picked keys (or, with `raw`, the bytes given).
pub fn fault_string(picks: &[(usize, usize)]) -> String {
    fault_pairs(picks).join(", ")
}

/// Build and step a world given as a spec.
fn exercise_spec(spec: &WorldSpec) -> bool {
    match Simulation::new(spec, Some(1), None) {
        Ok(mut sim) => {
            for _ in 0..30 {
                if sim.step().is_some() {
                    break;
                }
            }
            true
        }
        Err(_) => false,
    }
}

/// A `--fault` string on the paper world: refused, or run a little.
pub fn exercise_fault_string(text: &str) -> bool {
    let spec = WorldSpec::load(Path::new("worlds/paper.toml")).unwrap();
    match spec.with_fault_entries(&[text.to_owned()]) {
        Ok(spec) => exercise_spec(&spec),
        Err(_) => false,
    }
}

/// A directory of this process's own for one fuzz case's files.
fn case_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "corral-fuzz-{name}-{}-{:?}",
        std::process::id(),
        std::thread::current().id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A real shard's files: (trials.csv, shard.json) of a 4-seed tiny compare.
pub fn shard_files() -> (String, String) {
    use corral::experiments::{ContenderOrder, Shard, ShardManifest, plan_trials, run_trials};
    use corral::world::Algorithm;
    let spec = WorldSpec::load(Path::new("worlds/tiny.toml")).unwrap();
    let algorithms = [Algorithm::Adaptive, Algorithm::Rigid];
    let shard = Shard { index: 0, count: 1 };
    let plan = plan_trials(&algorithms, 1, 4, shard);
    let rows = run_trials(&spec, &plan, 1, &|| {}).unwrap();
    let mut csv = String::from(corral::experiments::CSV_HEADER) + "\n";
    let names = ["adaptive".to_owned(), "rigid".to_owned()];
    let order = ContenderOrder::new(&names, None).unwrap();
    for row in corral::experiments::canonical(rows.clone(), &order) {
        csv.push_str(&row.to_csv());
        csv.push('\n');
    }
    let provenance = corral::provenance::Provenance {
        algorithms: names.to_vec(),
        reference: names[0].clone(),
        seed_base: 1,
        trials: 4,
        ..corral::provenance::Provenance::of_this_build("tiny.toml", &spec.source)
    };
    let manifest = ShardManifest::new(provenance, shard, rows.len());
    (csv, serde_json::to_string_pretty(&manifest).unwrap())
}

/// A shard directory of `trials` and `manifest` text, read and checked as
/// merge and compare --baseline do: refused, or accepted. Never a panic,
/// never a huge allocation.
pub fn exercise_shard(trials: &str, manifest: &str) -> bool {
    let dir = case_dir("shard");
    std::fs::write(dir.join("trials.csv"), trials).unwrap();
    std::fs::write(dir.join("shard.json"), manifest).unwrap();
    let Ok(Some(manifest)) = corral::experiments::ShardManifest::read(&dir) else {
        return false;
    };
    let path = dir.join("trials.csv");
    let Ok(rows) = corral::experiments::read_trials(&path) else {
        return false;
    };
    manifest.check_rows(&rows, &path).is_ok()
}

/// A log read as inspect, verify and diff read it: its overview, its
/// robot states, and a diff against itself. Returns whether it was read.
pub fn exercise_log(bytes: Vec<u8>) -> bool {
    let log = corral::logging::LogFile::from_bytes("fuzz.mcap", bytes);
    let overview = log.overview().is_ok();
    let states = log.robot_states().is_ok();
    let diff = corral::logging::diff(&log, &log, 0.0).is_ok();
    overview && states && diff
}

/// `log` rewritten with one message's payload or one schema mutated:
/// `target` picks which record, the rest as [`mutate`] on bytes.
pub fn mutate_log(log: &[u8], target: usize, kind: u8, at: usize, len: usize, byte: u8) -> Vec<u8> {
    let mut writer = mcap::WriteOptions::new()
        .create(std::io::Cursor::new(Vec::new()))
        .unwrap();
    // The log's metadata and attachment (its world) go along, so the
    // readers get past them to the messages.
    let summary = mcap::Summary::read(log).unwrap().unwrap();
    for index in &summary.metadata_indexes {
        writer
            .write_metadata(&mcap::read::metadata(log, index).unwrap())
            .unwrap();
    }
    for index in &summary.attachment_indexes {
        writer
            .attach(&mcap::read::attachment(log, index).unwrap())
            .unwrap();
    }
    let messages: Vec<mcap::Message<'_>> = mcap::MessageStream::new(log)
        .unwrap()
        .map(|m| m.unwrap())
        .collect();
    let pick = target % (messages.len().max(1));
    let schema_too = target.is_multiple_of(7);
    let mut swapped: std::collections::BTreeMap<u16, std::sync::Arc<mcap::Channel<'_>>> =
        Default::default();
    for (k, message) in messages.into_iter().enumerate() {
        let mutate_bytes = |data: &[u8]| {
            let mut bytes = data.to_vec();
            if bytes.is_empty() {
                return bytes;
            }
            let at = at % bytes.len();
            let end = (at + len % 16).min(bytes.len());
            match kind % 3 {
                0 => bytes[at] = byte,
                1 => {
                    bytes.drain(at..end);
                }
                _ => {
                    let slice = bytes[at..end].to_vec();
                    bytes.splice(at..at, slice);
                }
            }
            bytes
        };
        let channel = if schema_too && k == pick {
            swapped
                .entry(message.channel.id)
                .or_insert_with(|| {
                    let schema = message.channel.schema.as_ref().unwrap();
                    // New ids: the writer keeps one content per id.
                    std::sync::Arc::new(mcap::Channel {
                        id: message.channel.id + 1000,
                        schema: Some(std::sync::Arc::new(mcap::Schema {
                            id: schema.id + 1000,
                            data: std::borrow::Cow::Owned(mutate_bytes(&schema.data)),
                            ..(**schema).clone()
                        })),
                        ..(*message.channel).clone()
                    })
                })
                .clone()
        } else {
            swapped
                .get(&message.channel.id)
                .cloned()
                .unwrap_or_else(|| message.channel.clone())
        };
        let data = if k == pick && !schema_too {
            mutate_bytes(&message.data)
        } else {
            message.data.to_vec()
        };
        let _ = writer.write(&mcap::Message {
            channel,
            data: std::borrow::Cow::Owned(data),
            ..message
        });
    }
    writer.finish().unwrap();
    writer.into_inner().into_inner()
}

/// A real short log of tiny.toml, in memory.
pub fn tiny_log() -> Vec<u8> {
    let spec = WorldSpec::load(Path::new("worlds/tiny.toml")).unwrap();
    let mut sim = Simulation::new(&spec, None, None).unwrap();
    let mut recorder = corral::logging::RunRecorder::to_memory(&sim).unwrap();
    for _ in 0..120 {
        if sim.step_with(&mut recorder).unwrap().is_some() {
            break;
        }
    }
    recorder.finish(&sim, false).unwrap().unwrap()
}

/// A real log of the paper world with patrolling hunters, `seconds` long,
/// in memory: several chunks, so damage can fall between intact ones.
pub fn patrol_log(seconds: f64) -> Vec<u8> {
    let spec = WorldSpec::load(Path::new("worlds/paper.toml")).unwrap();
    let mut sim = Simulation::new(&spec, None, Some(corral::world::Algorithm::Patrol)).unwrap();
    let mut recorder = corral::logging::RunRecorder::to_memory(&sim).unwrap();
    while sim.time_s() < seconds {
        if sim.step_with(&mut recorder).unwrap().is_some() {
            break;
        }
    }
    recorder.finish(&sim, false).unwrap().unwrap()
}

/// A log's messages as (channel topic, log time, payload).
pub type MessageSet = std::collections::BTreeSet<(String, u64, Vec<u8>)>;

/// Every message of a log as (channel topic, log time, payload).
pub fn message_set(bytes: &[u8]) -> MessageSet {
    mcap::MessageStream::new(bytes)
        .unwrap()
        .map(|m| {
            let m = m.unwrap();
            (m.channel.topic.clone(), m.log_time, m.data.to_vec())
        })
        .collect()
}

/// `log` cut at `cut` (a fraction of its length, 1 for none) and with a
/// bit flipped at each of `flips` (fractions of its length).
pub fn damage(log: &[u8], cut: f64, flips: &[(f64, u8)]) -> Vec<u8> {
    let mut bytes = log.to_vec();
    for &(at, bit) in flips {
        let at = ((at * bytes.len() as f64) as usize).clamp(8, bytes.len() - 1);
        bytes[at] ^= 1 << (bit % 8);
    }
    bytes.truncate(((cut * log.len() as f64) as usize).max(8));
    bytes
}

/// `recover` on `bytes`, as the command runs it, in a scratch directory:
/// it must not panic, and what it writes must be a finished log whose
/// every message is one of `original`'s. Returns the messages kept
/// (`None` when it refused the input).
pub fn exercise_recover(
    bytes: &[u8],
    original: &MessageSet,
    dir: &Path,
    name: &str,
) -> Option<usize> {
    let partial = dir.join(format!("{name}.partial"));
    let out = dir.join(format!("{name}.mcap"));
    std::fs::write(&partial, bytes).unwrap();
    let _ = std::fs::remove_file(&out);
    let recovered = corral::logging::recover(&partial, &out).ok()?;
    let written = std::fs::read(&out).unwrap();
    let kept = message_set(&written);
    assert_eq!(kept.len() as u64, recovered.messages);
    assert!(
        kept.is_subset(original),
        "recover wrote {} messages the log never held",
        kept.difference(original).count()
    );
    // The output is a finished log every reader takes.
    corral::logging::LogFile::from_bytes("recovered.mcap", written)
        .overview()
        .unwrap();
    Some(kept.len())
}
