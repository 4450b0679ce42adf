//! The default escape policy sees walls: a target at a wall with open sides
//! gets out, and it uses a gap between a hunter and a wall that its body
//! fits through; the paper's policy stays available by name.

use crate::common;

use common::{position, simulation};

/// A target at the bottom wall with still hunters around it at the given
/// (x, y) positions, escaping with `policy`.
fn at_the_wall(hunters: &[(f64, f64)], target: (f64, f64), policy: &str) -> corral::Simulation {
    at_the_wall_facing(hunters, target, 0.0, policy)
}

/// [`at_the_wall`] with the target starting at `heading_deg`.
fn at_the_wall_facing(
    hunters: &[(f64, f64)],
    target: (f64, f64),
    heading_deg: f64,
    policy: &str,
) -> corral::Simulation {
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
spawn.poses = [[{tx}, {ty}, {heading_deg}]]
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

/// Five still hunters round a target at (300, 5.5) against the bottom wall
/// with one 11 cm gap between a hunter and the wall, on the left, or (the
/// mirror image) on the right; the target starts at `heading_deg`. Returns
/// when its centre first leaves a 40 cm box round its start, if within 10 s.
fn escape_time_s(gap_on_the_left: bool, heading_deg: f64) -> Option<f64> {
    let layout = [
        (280.0, 16.0),
        (300.0, 25.0),
        (315.0, 22.0),
        (325.0, 10.0),
        (288.0, 29.0),
    ];
    let hunters: Vec<(f64, f64)> = layout
        .iter()
        .map(|&(x, y)| (if gap_on_the_left { x } else { 600.0 - x }, y))
        .collect();
    let mut sim = at_the_wall_facing(&hunters, (300.0, 5.5), heading_deg, "escape");
    while sim.time_s() < 10.0 {
        sim.step();
        let (x, y) = position(&sim, 5);
        if (x - 300.0).abs() > 40.0 || y > 45.0 {
            return Some(sim.time_s());
        }
    }
    None
}

#[test]
fn mirror_image_gaps_are_used_alike_whichever_way_the_target_faces() {
    // Facing its gap or facing away, the target leaves through it: once it
    // drove while turning, into the hunters or the wall depending on which
    // way the turn swept, and one of these four never got out.
    let times: Vec<(bool, f64, f64)> = [(true, 0.0), (false, 0.0), (true, 180.0), (false, 180.0)]
        .into_iter()
        .map(|(left, heading)| {
            let t = escape_time_s(left, heading)
                .unwrap_or_else(|| panic!("gap left {left}, heading {heading}: no escape in 10 s"));
            (left, heading, t)
        })
        .collect();
    let time = |left: bool, heading: f64| {
        times
            .iter()
            .find(|(l, h, _)| *l == left && *h == heading)
            .unwrap()
            .2
    };
    // A mirror world with a mirrored heading escapes at the same step.
    assert!(
        (time(true, 0.0) - time(false, 180.0)).abs() < 1e-9,
        "{times:?}"
    );
    assert!(
        (time(true, 180.0) - time(false, 0.0)).abs() < 1e-9,
        "{times:?}"
    );
    // Facing away costs the turn (about 1.8 s with today's heading law,
    // which overshoots a half turn), not the escape.
    assert!(
        (time(true, 0.0) - time(true, 180.0)).abs() < 2.0,
        "{times:?}"
    );
}
