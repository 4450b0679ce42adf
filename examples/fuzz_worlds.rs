//! A long fuzz campaign: `cargo run --release --example fuzz_worlds --
//! SECONDS [SEED] [TARGET]`, TARGET one of `worlds` (the default: hostile
//! and mutated world files), `faults` (`[[faults]]` tables), `fault_strings`
//! (`--fault` arguments), `shards` (mutated shard.json and trials.csv, read
//! as merge and compare --baseline read them) and `logs` (a real log with a
//! message payload or schema mutated, read as inspect and diff read it).
//! Runs the bounded property tests' generators until time runs out; prints
//! how many inputs it tried and how many were accepted, and saves any input
//! that panicked to `fuzz-crash-<n>`.

#[path = "../tests/common/fuzz.rs"]
mod fuzz;

use std::time::{Duration, Instant};

use rand::{Rng, SeedableRng};

fn main() {
    let mut args = std::env::args().skip(1);
    let seconds: u64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(60);
    let seed: u64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(1);
    let target = args.next().unwrap_or_else(|| "worlds".to_owned());
    if !["worlds", "faults", "fault_strings", "shards", "logs"].contains(&target.as_str()) {
        eprintln!(
            "fuzz_worlds: unknown target `{target}` (worlds, faults, fault_strings, shards, logs)"
        );
        std::process::exit(2);
    }
    let (shard_trials, shard_manifest) = if target == "shards" {
        fuzz::shard_files()
    } else {
        (String::new(), String::new())
    };
    let log = if target == "logs" {
        fuzz::tiny_log()
    } else {
        Vec::new()
    };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let worlds = fuzz::shipped_worlds();
    let deadline = Instant::now() + Duration::from_secs(seconds);
    std::panic::set_hook(Box::new(|_| {}));
    let (mut tried, mut accepted, mut crashes) = (0_u64, 0_u64, 0_u64);
    while Instant::now() < deadline {
        let picks = |rng: &mut rand_chacha::ChaCha8Rng| -> Vec<(usize, usize)> {
            (0..rng.random_range(1..8))
                .map(|_| (rng.random_range(0..64), rng.random_range(0..64)))
                .collect()
        };
        let mutated = |text: &str, rng: &mut rand_chacha::ChaCha8Rng| {
            let mut text = text.to_owned();
            for _ in 0..rng.random_range(1..4) {
                let (at, len) = (rng.random::<u64>() as usize, rng.random::<u64>() as usize);
                text = fuzz::mutate(&text, rng.random(), at, len, rng.random());
            }
            text
        };
        let case: Case = match target.as_str() {
            "faults" => Case::World(fuzz::fault_table(&picks(&mut rng))),
            "fault_strings" => Case::FaultString(fuzz::fault_string(&picks(&mut rng))),
            "shards" if rng.random_bool(0.5) => {
                Case::Shard(mutated(&shard_trials, &mut rng), shard_manifest.clone())
            }
            "shards" => Case::Shard(shard_trials.clone(), mutated(&shard_manifest, &mut rng)),
            "logs" => Case::Log(fuzz::mutate_log(
                &log,
                rng.random::<u64>() as usize,
                rng.random(),
                rng.random::<u64>() as usize,
                rng.random::<u64>() as usize,
                rng.random(),
            )),
            _ if rng.random_bool(0.5) => Case::World(fuzz::world_with(&picks(&mut rng))),
            _ => Case::World(mutated(
                &worlds[rng.random_range(0..worlds.len())],
                &mut rng,
            )),
        };
        tried += 1;
        match std::panic::catch_unwind(|| case.exercise()) {
            Ok(true) => accepted += 1,
            Ok(false) => {}
            Err(_) => {
                crashes += 1;
                let _ = std::fs::write(format!("fuzz-crash-{crashes}"), case.bytes());
            }
        }
    }
    println!(
        "{target}: {tried} inputs in {seconds} s (seed {seed}): {accepted} accepted, {} refused, {crashes} panicked",
        tried - accepted - crashes
    );
    if crashes > 0 {
        std::process::exit(1);
    }
}

/// One fuzz input.
enum Case {
    World(String),
    FaultString(String),
    Shard(String, String),
    Log(Vec<u8>),
}

impl Case {
    fn exercise(&self) -> bool {
        match self {
            Case::World(text) => fuzz::exercise(text),
            Case::FaultString(text) => fuzz::exercise_fault_string(text),
            Case::Shard(trials, manifest) => fuzz::exercise_shard(trials, manifest),
            Case::Log(bytes) => fuzz::exercise_log(bytes.clone()),
        }
    }

    fn bytes(&self) -> Vec<u8> {
        match self {
            Case::World(text) | Case::FaultString(text) => text.as_bytes().to_vec(),
            Case::Shard(trials, manifest) => format!("{manifest}\n----\n{trials}").into_bytes(),
            Case::Log(bytes) => bytes.clone(),
        }
    }
}
