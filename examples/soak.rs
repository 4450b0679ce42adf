//! Soak: a long swarm hunt that never ends in capture, measured in windows
//! of simulated time: resident memory and wall time per step must stay flat.
//! `cargo run --release --example soak -- WALL_SECONDS` (CI runs it for 60 s);
//! exits 1 if memory grows or the step time drifts.

use std::path::Path;
use std::time::{Duration, Instant};

use corral::{Simulation, WorldSpec};

/// 300 hunters hunting 30 escaping targets at the paper's density; the hold
/// time is out of reach, so the hunt goes on for as long as it is run.
const WORLD: &str = r#"
seed = 4
algorithm = "adaptive"
[arena]
width_cm = 3286.0
height_cm = 1534.0
[hunters]
count = 300
[targets]
count = 30
policy = "escape"
[capture]
hold_s = 1.0e9
[energy]
budget = 1.0e9
[timing]
max_time_s = 1.0e9
"#;

fn resident_bytes() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap_or_default();
    let pages: u64 = statm
        .split_whitespace()
        .nth(1)
        .and_then(|p| p.parse().ok())
        .unwrap_or(0);
    pages * 4096
}

fn main() {
    let wall_s: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(60);
    let spec = WorldSpec::from_toml(Path::new("soak.toml"), WORLD).expect("soak world");
    let mut sim = Simulation::new(&spec, None, None).expect("soak world builds");
    let window_s = 120.0;
    let deadline = Instant::now() + Duration::from_secs(wall_s);
    let mut windows: Vec<(f64, u64, f64)> = Vec::new();
    println!("window  sim time  resident MB  ms per step  contacts so far");
    while Instant::now() < deadline {
        let started = Instant::now();
        let steps_before = sim.steps();
        assert!(sim.run_for(window_s).is_none(), "the soak hunt ended");
        let ms_per_step =
            started.elapsed().as_secs_f64() * 1e3 / (sim.steps() - steps_before) as f64;
        let resident = resident_bytes();
        println!(
            "{:>6}  {:>6.0} s  {:>11.1}  {:>11.3}  {:>15}",
            windows.len(),
            sim.time_s(),
            resident as f64 / 1e6,
            ms_per_step,
            sim.scene.contact_count()
        );
        windows.push((sim.time_s(), resident, ms_per_step));
    }
    if windows.len() < 4 {
        println!("too few windows to judge ({}): run longer", windows.len());
        return;
    }
    // The first window warms up (allocations, broad phase, hunts forming).
    let (_, first_memory, _) = windows[1];
    let (_, peak_memory, _) = windows[1..]
        .iter()
        .copied()
        .fold((0.0, 0, 0.0), |a, w| if w.1 > a.1 { w } else { a });
    let times: Vec<f64> = windows[1..].iter().map(|w| w.2).collect();
    let early = median(&mut times[..times.len() / 2].to_vec());
    let late = median(&mut times[times.len() / 2..].to_vec());
    println!(
        "resident {:.1} MB after the first window, peak {:.1} MB; median ms per step {:.3} in the first half, {:.3} in the second",
        first_memory as f64 / 1e6,
        peak_memory as f64 / 1e6,
        early,
        late
    );
    let memory_grew = peak_memory > first_memory + first_memory / 10 + 8_000_000;
    let time_drifted = late > 1.5 * early;
    if memory_grew || time_drifted {
        println!("soak failed: memory grew {memory_grew}, step time drifted {time_drifted}");
        std::process::exit(1);
    }
    println!(
        "soak passed: memory flat and step time steady over {:.0} s of simulated time",
        sim.time_s()
    );
}

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}
