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
