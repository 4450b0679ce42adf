//! The default escape policy sees walls: a target at a wall with open sides
//! gets out, and it uses a gap between a hunter and a wall that its body
//! fits through; the paper's policy stays available by name.

use crate::common;

use common::{position, simulation};

/// A target at the bottom wall with still hunters around it at the given
/// (x, y) positions, escaping with `policy`.
fn at_the_wall(hunters: &[(f64, f64)], target: (f64, f64), policy: &str) -> corral::Simulation {
    let poses: Vec<String> = hunters
        .iter()
        .map(|(x, y)| format!("[{x}, {y}, 90.0]"))
        .collect();
    simulation(&format!(
        r#"
algorithm = "scripted"
[arena]
width_cm = 600.0
height_cm = 280.0
[hunters]
count = {count}
spawn.poses = [{poses}]
[targets]
count = 1
policy = "{policy}"
spawn.poses = [[{tx}, {ty}, 0.0]]
[timing]
max_time_s = 20.0
[capture]
hold_s = 1000.0
[scripted]
segments = [{{ duration_s = 100.0, v_cm_s = 0.0 }}]
"#,
        count = hunters.len(),
        poses = poses.join(", "),
        tx = target.0,
        ty = target.1,
    ))
}

/// Hunters on a 20 cm circle round (300, 5.5) at 60, 90 and 120 degrees.
fn three_above() -> Vec<(f64, f64)> {
    [60.0_f64, 90.0, 120.0]
        .iter()
        .map(|a| {
            let a = a.to_radians();
            (300.0 + 20.0 * a.cos(), 5.5 + 20.0 * a.sin())
        })
        .collect()
}

#[test]
fn a_target_at_a_wall_with_open_sides_gets_out_within_two_seconds() {
    let mut sim = at_the_wall(&three_above(), (300.0, 5.5), "escape");
    sim.run_for(2.0);
    let (x, _) = position(&sim, 3);
    assert!(
        (x - 300.0).abs() > 20.0,
        "the target is at x = {x} after 2 s"
    );
}

#[test]
fn the_papers_policy_is_still_pinned_at_the_same_wall_after_two_seconds() {
    let mut sim = at_the_wall(&three_above(), (300.0, 5.5), "paper_escape");
    sim.run_for(2.0);
    let (x, y) = position(&sim, 3);
    assert!(
        ((x - 300.0).powi(2) + (y - 5.5).powi(2)).sqrt() < 20.0,
        "the paper's target moved to ({x}, {y})"
    );
}

#[test]
fn a_target_uses_a_hunter_wall_gap_one_centimetre_wider_than_its_body() {
    // The target sits at the wall; one hunter stands beside it with 11 cm
    // between its body and the wall (the target is 10 cm wide), the others
    // close every other way. The target leaves through the gap, past the
    // hunter at x = 320.
    let hunters = [
        (320.0, 11.0 + 5.0),
        (300.0, 25.0),
        (285.0, 22.0),
        (275.0, 10.0),
        (312.0, 29.0),
    ];
    let mut sim = at_the_wall(&hunters, (300.0, 5.5), "escape");
    sim.run_for(6.0);
    let (x, _) = position(&sim, hunters.len());
    assert!(
        x > 330.0,
        "the target is at x = {x}: it did not pass the gap"
    );
}
