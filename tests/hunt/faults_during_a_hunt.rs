//! Faults injected from the world file during a hunt: a failed follower, a
//! failed leader (a new one is elected and the slots reassigned), message
//! loss, blackouts, sensor misses and a weak motor, each logged as an
//! event; the adaptive hunt still captures under the first three.

use crate::common;

use corral::Simulation;
use corral::metrics::Outcome;
use corral::mission::EventKind;
use corral::world::Algorithm;

fn paper_with(fault: &str) -> corral::WorldSpec {
    let paper = std::fs::read_to_string("worlds/paper.toml").unwrap();
    common::world(&format!("{paper}\n[[faults]]\n{fault}\n"))
}

/// Run to the end; returns the simulation and every event of the run.
fn hunt(spec: &corral::WorldSpec, seed: u64) -> (Simulation, Vec<corral::mission::MissionEvent>) {
    let mut sim = Simulation::new(spec, Some(seed), Some(Algorithm::Adaptive)).unwrap();
    let mut events = Vec::new();
    while sim.step().is_none() {
        events.extend(sim.step_events().iter().cloned());
    }
    events.extend(sim.step_events().iter().cloned());
    (sim, events)
}

/// The run's first fault event.
fn first_fault(events: &[corral::mission::MissionEvent]) -> &corral::mission::MissionEvent {
    events
        .iter()
        .find(|e| e.kind == EventKind::Fault)
        .expect("logged")
}

fn assert_captured(sim: &Simulation, seed: u64) {
    assert_eq!(
        sim.outcome().map(|o| o.0),
        Some(Outcome::Captured),
        "seed {seed}"
    );
}

#[test]
fn the_adaptive_hunt_captures_with_a_failed_follower() {
    let spec = paper_with("kind = \"stop\"\nrobot = \"follower\"\nat_s = 12.0");
    for seed in [2, 3, 4] {
        let (sim, events) = hunt(&spec, seed);
        let fault = first_fault(&events);
        let failed = fault.robot.expect("a follower was there to fail");
        assert!(sim.is_failed(failed), "{}", fault.text);
        assert_eq!(sim.summary(0.0).robots[failed].role, "failed");
        assert_captured(&sim, seed);
    }
}

#[test]
fn a_failed_leader_is_replaced_and_the_hunt_still_captures() {
    // (Seed 1 is left out: its ring is all but closed when the leader
    // fails, and the failed leader's body completes it.)
    let spec = paper_with("kind = \"stop\"\nrobot = \"leader\"\nat_s = 10.0");
    for seed in [2, 3, 4] {
        let (sim, events) = hunt(&spec, seed);
        let fault = first_fault(&events);
        let old_leader = fault.robot.expect("a leader was there to fail");
        assert!(fault.text.contains("leader"), "{}", fault.text);
        // Someone else takes the lead after the fault and lays out slots.
        let new_leader = events
            .iter()
            .find(|e| e.time_s > fault.time_s && e.kind == EventKind::LeaderElected)
            .unwrap_or_else(|| panic!("seed {seed}: no new leader after {}", fault.time_s));
        assert_ne!(new_leader.robot, Some(old_leader));
        assert!(
            events.iter().any(|e| e.time_s >= new_leader.time_s
                && e.kind == EventKind::SlotAssignment
                && e.robot == new_leader.robot),
            "seed {seed}: the new leader assigned slots"
        );
        assert_captured(&sim, seed);
        assert_ne!(sim.summary(0.0).targets[0].leader, Some(old_leader));
    }
}

#[test]
fn the_adaptive_hunt_captures_under_thirty_percent_message_loss() {
    let spec = paper_with("kind = \"message_loss\"\ndrop_probability = 0.3\nat_s = 0.0");
    let (mut dropped, mut sent) = (0, 0);
    for seed in [1, 2, 3] {
        let (sim, _) = hunt(&spec, seed);
        dropped += sim.radio().dropped;
        sent += sim.radio().sent;
        assert_captured(&sim, seed);
    }
    // Each copy is lost with probability 0.3: over the three runs' copies
    // the share lost is within 4 binomial standard deviations of it (a
    // drop probability of 0.25 or 0.35 would be about 8 away over the 5,611
    // copies these runs send).
    let lost = dropped as f64 / sent as f64;
    let sigma = (0.3 * 0.7 / sent as f64).sqrt();
    assert!(
        sent > 500 && (lost - 0.3).abs() < 4.0 * sigma,
        "loss {lost} ({dropped} of {sent} copies, sigma {sigma:.4})"
    );
}

#[test]
fn blackouts_sensor_misses_and_weak_motors_act_and_are_logged() {
    // A blackout everywhere for 5 s: nothing is delivered in it.
    let spec = paper_with("kind = \"blackout\"\nat_s = 2.0\nduration_s = 5.0");
    let mut sim = Simulation::new(&spec, Some(1), Some(Algorithm::Adaptive)).unwrap();
    sim.run_for(2.5);
    let delivered = sim.radio().delivered;
    sim.run_for(4.0);
    assert!(
        sim.radio().delivered <= delivered + 1,
        "delivered in a blackout"
    );
    sim.run_for(10.0);
    assert!(sim.radio().delivered > delivered, "the radio comes back");
    // Sensors that always miss: nobody ever detects the target.
    let mut spec = paper_with("kind = \"sensor_miss\"\nprobability = 1.0\nat_s = 0.0");
    spec.file.timing.max_time_s = 30.0;
    let spec = corral::WorldSpec::from_file(std::path::Path::new("blind.toml"), spec.file).unwrap();
    let (sim, events) = hunt(&spec, 1);
    assert!(
        !events.iter().any(|e| e.kind == EventKind::Detection),
        "detected through blind sensors"
    );
    assert_ne!(sim.outcome().map(|o| o.0), Some(Outcome::Captured));
    // A weak motor: that robot never goes faster than its new limit.
    let spec =
        paper_with("kind = \"weak_motor\"\nrobot = 0\nmax_wheel_speed_cm_s = 5.0\nat_s = 0.0");
    let mut sim = Simulation::new(&spec, Some(1), Some(Algorithm::Adaptive)).unwrap();
    sim.run_for(20.0);
    assert!(
        sim.stats(0).max_speed_cm_s < 5.5,
        "{}",
        sim.stats(0).max_speed_cm_s
    );
    assert!(sim.stats(1).max_speed_cm_s > 10.0);
}

#[test]
fn bad_fault_entries_are_refused_naming_the_key() {
    let paper = std::fs::read_to_string("worlds/paper.toml").unwrap();
    for (fault, key) in [
        ("kind = \"stop\"\nat_s = 1.0", "faults[0].robot"),
        ("kind = \"stop\"\nrobot = 99\nat_s = 1.0", "faults[0].robot"),
        (
            "kind = \"stop\"\nrobot = \"captain\"\nat_s = 1.0",
            "faults[0].robot",
        ),
        (
            "kind = \"message_loss\"\nat_s = 1.0",
            "faults[0].drop_probability",
        ),
        (
            "kind = \"message_loss\"\ndrop_probability = 1.5\nat_s = 1.0",
            "faults[0].drop_probability",
        ),
        ("kind = \"blackout\"", "faults[0].at_s"),
        (
            "kind = \"blackout\"\nat_s = 1.0\nregion_cm = [10.0, 10.0, 5.0, 5.0]",
            "faults[0].region_cm",
        ),
        (
            "kind = \"sensor_miss\"\nprobability = 0.5\nrandom_at_s = [5.0, 1.0]",
            "faults[0].random_at_s",
        ),
        // Each kind has exactly its own keys.
        (
            "kind = \"stop\"\nrobot = 1\nat_s = 1.0\ndrop_probability = 0.5",
            "faults[0].drop_probability",
        ),
        (
            "kind = \"latency\"\nlatency_s = 0.1\nat_s = 1.0\nprobability = 0.5",
            "faults[0].probability",
        ),
        // Windows and regions are exact lengths.
        (
            "kind = \"blackout\"\nrandom_at_s = [1.0, 2.0, 3.0]",
            "expected 2 numbers",
        ),
        (
            "kind = \"blackout\"\nat_s = 1.0\nregion_cm = [0.0, 0.0, 5.0, 5.0, 9.0]",
            "expected 4 numbers",
        ),
        // A negative robot is named as such, not as an untagged enum.
        ("kind = \"stop\"\nrobot = -1\nat_s = 1.0", "robot -1"),
    ] {
        let text = format!("{paper}\n[[faults]]\n{fault}\n");
        let error =
            corral::WorldSpec::from_toml(std::path::Path::new("f.toml"), &text).unwrap_err();
        assert!(error.to_string().contains(key), "{fault}: {error}");
    }
}

#[test]
fn faults_can_be_given_on_the_command_line() {
    let dir = common::fresh_dir("fault-cli");
    let summary = dir.join("summary.json");
    let output = common::corral_command()
        .args([
            "run",
            "worlds/paper.toml",
            "--seed",
            "3",
            "--no-log",
            "--fault",
        ])
        .arg("kind = \"stop\", robot = 4, at_s = 1")
        .arg("--summary-json")
        .arg(&summary)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    assert_eq!(json["robots"][4]["role"], "failed");
    let bad = common::corral_command()
        .args([
            "run",
            "worlds/paper.toml",
            "--no-log",
            "--fault",
            "kind = \"stop\", at_s = 1",
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert_eq!(bad.status.code(), Some(2), "{stderr}");
    // The problem is the flag's: it names the flag and the key inside it.
    assert!(
        stderr.contains("--fault `kind") && stderr.contains("key `robot`"),
        "{stderr}"
    );
}

/// Robot `index`'s speed, cm/s.
fn speed_of(sim: &Simulation, index: usize) -> f64 {
    let v = sim.scene.body(index).linvel();
    f64::from(v.x.hypot(v.y))
}

#[test]
fn timed_stop_and_weak_motor_faults_end_when_they_say() {
    // A patrolling hunter stopped for 2 s drives again after it.
    let paper = std::fs::read_to_string("worlds/paper.toml").unwrap();
    let stopped = common::world(&format!(
        "{paper}\n[[faults]]\nkind = \"stop\"\nrobot = 2\nat_s = 1.0\nduration_s = 2.0\n"
    ));
    let mut sim = Simulation::new(&stopped, Some(3), Some(Algorithm::Patrol)).unwrap();
    sim.run_for(2.5);
    assert!(sim.is_failed(2), "stopped during the window");
    assert!(
        speed_of(&sim, 2) < 0.5,
        "moving while stopped: {}",
        speed_of(&sim, 2)
    );
    sim.run_for(2.0);
    assert!(!sim.is_failed(2), "still failed after the window");
    assert!(
        speed_of(&sim, 2) > 2.0,
        "did not drive again: {}",
        speed_of(&sim, 2)
    );
    // A weak motor for 2 s: the limit drops, then comes back.
    let weak = common::world(&format!(
        "{paper}\n[[faults]]\nkind = \"weak_motor\"\nrobot = 2\nat_s = 1.0\nduration_s = 2.0\nmax_wheel_speed_cm_s = 2.0\n"
    ));
    let mut sim = Simulation::new(&weak, Some(3), Some(Algorithm::Patrol)).unwrap();
    let limit = |sim: &Simulation| sim.scene.robots[2].drive.limits.max_wheel_speed_cm_s;
    sim.run_for(2.0);
    assert_eq!(limit(&sim), 2.0);
    sim.run_for(2.0);
    assert_eq!(limit(&sim), 30.0, "the limit did not come back");
}

#[test]
fn a_weak_motor_passes_the_invariant_check_while_its_wheels_brake() {
    let output = common::corral_command()
        .args([
            "run",
            "worlds/paper.toml",
            "--seed",
            "3",
            "--no-log",
            "--algorithm",
            "patrol",
        ])
        .args(["--duration", "6", "--check-invariants", "--fault"])
        .arg("kind = \"weak_motor\", robot = 2, at_s = 2, duration_s = 2, max_wheel_speed_cm_s = 2")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{stdout}");
    assert!(stdout.contains("invariants held"), "{stdout}");
}

#[test]
fn a_fault_given_on_the_command_line_is_one_entry_only() {
    for text in [
        "kind = \"stop\", robot = 1, at_s = 1 }\nseed = 9\nx = {",
        "kind = \"stop\", robot = 1, at_s = 1\n",
    ] {
        let output = common::corral_command()
            .args(["run", "worlds/paper.toml", "--no-log", "--fault", text])
            .output()
            .unwrap();
        common::assert_bad_input(&output, &["--fault", "one line"]);
    }
}

#[test]
fn many_faults_ending_together_leave_each_robot_to_those_still_active() {
    // Thousands of copies ending on one step (once worked out once per
    // copy, which grew as the square of their number) and single ones
    // ending later: each robot keeps exactly what is still active.
    let paper = std::fs::read_to_string("worlds/paper.toml").unwrap();
    let fault = |text: &str, copies: usize| format!("\n[[faults]]\n{text}\n").repeat(copies);
    let world = format!(
        "{paper}{}{}{}{}{}",
        fault(
            "kind = \"weak_motor\"\nrobot = 2\nat_s = 1.0\nduration_s = 2.0\nmax_wheel_speed_cm_s = 2.0",
            1
        ),
        fault(
            "kind = \"weak_motor\"\nrobot = 2\nat_s = 1.0\nduration_s = 4.0\nmax_wheel_speed_cm_s = 4.0",
            2000
        ),
        fault(
            "kind = \"weak_motor\"\nrobot = 2\nat_s = 1.0\nduration_s = 6.0\nmax_wheel_speed_cm_s = 6.0",
            1
        ),
        fault(
            "kind = \"stop\"\nrobot = 3\nat_s = 1.0\nduration_s = 1.0",
            1000
        ),
        fault(
            "kind = \"stop\"\nrobot = 3\nat_s = 1.0\nduration_s = 2.0",
            1
        ),
    );
    let spec = common::world(&world);
    let mut sim = Simulation::new(&spec, Some(3), Some(Algorithm::Patrol)).unwrap();
    let limit = |sim: &Simulation| sim.scene.robots[2].drive.limits.max_wheel_speed_cm_s;
    let mut fault_events = 0;
    let mut run_for = |sim: &mut Simulation, seconds: f64| {
        let end = sim.time_s() + seconds - 1e-9;
        while sim.time_s() < end {
            assert!(sim.step().is_none(), "the patrol ended");
            fault_events += sim
                .step_events()
                .iter()
                .filter(|e| e.kind == EventKind::Fault)
                .count();
        }
    };
    run_for(&mut sim, 2.5);
    assert_eq!(limit(&sim), 2.0);
    assert!(
        sim.is_failed(3),
        "the longer stop ended with the 1,000 short ones"
    );
    run_for(&mut sim, 1.0);
    assert_eq!(limit(&sim), 4.0);
    assert!(!sim.is_failed(3), "still stopped after every stop ended");
    run_for(&mut sim, 2.0);
    assert_eq!(limit(&sim), 6.0, "the 2,000 copies did not let go together");
    run_for(&mut sim, 2.0);
    assert_eq!(limit(&sim), 30.0, "the limit did not come back");
    // Each fault is logged once as it starts and once as it ends.
    assert_eq!(fault_events, 2 * (1 + 2000 + 1 + 1000 + 1));
}
