//! A captured target that keeps escaping tests the ring physically: a ring
//! of hunters that drive into the target holds it against a full-force
//! push, a ring of braked, lighter hunters with wider gaps does not, and
//! the break-out is recorded with its time and gap.

use crate::common;

use common::simulation;
use corral::metrics::Outcome;
use corral::mission::GapSide;
use corral::world::Algorithm;

/// Six hunters on a circle of `ring_radius_cm` round a target at (300,
/// 140), facing it, all running `segments`; the target flees with the
/// default policy and keeps escaping once captured. `hunter_model` is
/// extra `[hunters]` model keys.
fn ring(ring_radius_cm: f64, segments: &str, hunter_model: &str) -> corral::Simulation {
    ring_where(ring_radius_cm, segments, hunter_model, "keeps_escaping")
}

/// [`ring`], with the captured target doing `captured_target`.
fn ring_where(
    ring_radius_cm: f64,
    segments: &str,
    hunter_model: &str,
    captured_target: &str,
) -> corral::Simulation {
    let poses: Vec<String> = (0..6)
        .map(|k| {
            let angle = 30.0 + 60.0 * f64::from(k);
            let (s, c) = angle.to_radians().sin_cos();
            format!(
                "[{}, {}, {}]",
                300.0 + ring_radius_cm * c,
                140.0 + ring_radius_cm * s,
                angle + 180.0
            )
        })
        .collect();
    simulation(&format!(
        r#"
algorithm = "scripted"
[arena]
width_cm = 600.0
height_cm = 280.0
[hunters]
count = 6
spawn.poses = [{poses}]
{hunter_model}
[targets]
count = 1
spawn.poses = [[300.0, 140.0, 0.0]]
[timing]
max_time_s = 60.0
[capture]
captured_target = "{captured_target}"
contained_for_s = 10.0
[scripted]
segments = {segments}
"#,
        poses = poses.join(", "),
    ))
}

#[test]
fn a_ring_with_six_cm_gaps_that_presses_in_holds_a_full_force_push() {
    // Centres 16 cm from the target: 16 cm apart, 6 cm between bodies.
    let mut sim = ring(16.0, "[{ duration_s = 100.0, v_cm_s = 10.0 }]", "");
    let outcome = sim.run_for(60.0);
    assert_eq!(outcome, Some(Outcome::Captured));
    let summary = sim.summary(0.0);
    let target = &summary.targets[0];
    let captured_at = target.capture_time_s.expect("captured");
    assert_eq!(target.contained, Some(true), "{target:?}");
    assert!(target.break_out.is_none());
    // The run went on for the window after the capture, then stopped.
    assert!(
        (summary.sim_time_s - (captured_at + 10.0)).abs() < 0.2,
        "ran to {} s after a capture at {captured_at} s",
        summary.sim_time_s
    );
    // And the target pushed all along: it is a full-force push that held.
    assert!(
        summary.robots[6].energy_used_fraction > 0.0,
        "the target drew no energy: it did not push"
    );
}

#[test]
fn a_weak_ring_of_braked_light_hunters_lets_the_target_out_and_says_when() {
    // Braked 0.15 kg hunters with 9 cm between bodies: the 10 cm target
    // wedges through. (At 0.1 kg its first strike throws them apart before
    // the capture is judged, and it is out before it was ever captured.)
    let mut sim = ring(
        19.0,
        "[{ duration_s = 100.0, v_cm_s = 0.0 }]",
        "model.mass_kg = 0.15",
    );
    let outcome = sim.run_for(60.0);
    assert_eq!(outcome, Some(Outcome::Captured));
    let summary = sim.summary(0.0);
    let target = &summary.targets[0];
    let captured_at = target.capture_time_s.expect("captured");
    assert_eq!(target.contained, Some(false), "{target:?}");
    let out = target.break_out.expect("a break-out is recorded");
    assert!(
        out.time_s > captured_at && out.time_s < captured_at + 10.0,
        "broke out at {} s, captured at {captured_at} s",
        out.time_s
    );
    // Between two of the ring's hunters, neighbours on the ring, whose gap
    // was about the 9 cm they started with (pushed apart a little).
    let [GapSide::Hunter(a), GapSide::Hunter(b)] = out.between else {
        panic!("not between two hunters: {out:?}");
    };
    assert!(
        (a + 6 - b) % 6 == 1 || (b + 6 - a) % 6 == 1,
        "hunters {a} and {b} are not neighbours"
    );
    assert!(
        out.gap_cm > 8.0 && out.gap_cm < 20.0,
        "gap {} cm",
        out.gap_cm
    );
    // The run stopped once the containment was known, not at the window's end.
    assert!(summary.sim_time_s < captured_at + 10.0);
}

#[test]
fn a_target_that_stops_ends_the_run_at_its_capture_and_reports_no_containment() {
    let mut sim = ring_where(16.0, "[{ duration_s = 100.0, v_cm_s = 0.0 }]", "", "stops");
    assert_eq!(sim.run_for(60.0), Some(Outcome::Captured));
    let summary = sim.summary(0.0);
    let target = &summary.targets[0];
    assert_eq!(summary.sim_time_s, target.capture_time_s.unwrap());
    assert_eq!(target.contained, None);
    assert!(target.break_out.is_none());
}

#[test]
fn every_recorded_break_out_is_a_gap_the_target_fitted_through() {
    // The paper world with the escaping target kept escaping once caught:
    // rings that press in and drift with it, and break-outs between hunters
    // and beside walls. The recorded gap is the one the target's centre
    // crossed, as wide as it was then, so the target's body fitted: no
    // narrower than its diameter, less what the contact solver lets two
    // pressed bodies overlap. (Recording the gap ahead of the target when
    // its ring opened, or the line between hunters that drifted past where
    // it had been, gave 9.58 cm at rigid seed 2.)
    let paper = std::fs::read_to_string("worlds/paper.toml").unwrap();
    let world = paper.replace("policy = \"paper_escape\"", "policy = \"escape\"")
        + "\n[capture]\ncaptured_target = \"keeps_escaping\"\n";
    let spec = common::world(&world);
    let diameter_cm = 2.0 * spec.file.targets.model.radius_cm;
    let mut break_outs = 0;
    for algorithm in [Algorithm::Rigid, Algorithm::Adaptive] {
        for seed in 1..=12 {
            let mut sim = corral::Simulation::new(&spec, Some(seed), Some(algorithm)).unwrap();
            let summary = sim.run_to_end(None);
            let Some(out) = summary.targets[0].break_out else {
                continue;
            };
            break_outs += 1;
            assert!(
                out.gap_cm >= diameter_cm - SOLVER_OVERLAP_CM,
                "{algorithm:?} seed {seed}: recorded a {} cm gap for a {diameter_cm} cm target: {out:?}",
                out.gap_cm
            );
        }
    }
    assert!(break_outs >= 6, "only {break_outs} break-outs to judge");
}

/// How far two pressed bodies overlap at most in these hunts, both
/// contacts together, cm (rapier keeps each within about 0.01 cm; pressing
/// hunters push a little past it).
const SOLVER_OVERLAP_CM: f64 = 0.05;
