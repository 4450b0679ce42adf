//! The center controller f1 as the paper defines it: the formation center
//! starts from the team, follows the target and converges on it, and the
//! paper's criterion |l_avg - l_tar| (logged on `/metrics`) decays as the
//! ring closes.

use crate::common;

use corral::logging::Frame;

fn center_world(time_constant_s: f64) -> String {
    format!(
        r#"
seed = 3
[hunters]
count = 8
spawn.region_cm = [150.0, 40.0, 450.0, 240.0]
[targets]
count = 1
policy = "still"
spawn.poses = [[300.0, 140.0, 0.0]]
[formation]
center_time_constant_s = {time_constant_s}
[timing]
max_time_s = 200.0
"#
    )
}

/// (time, |l_avg - l_tar|, |c - l_tar|) every 0.1 s while a formation exists.
fn errors(time_constant_s: f64) -> (Vec<(f64, f64, f64)>, Option<f64>) {
    let mut sim = common::simulation(&center_world(time_constant_s));
    let mut samples = Vec::new();
    while sim.run_for(0.1).is_none() {
        let metrics = Frame::capture(&sim).metrics;
        if let (Some(team), Some(center)) = (
            metrics.formation_center_error_cm,
            metrics.center_controller_error_cm,
        ) {
            samples.push((sim.time_s(), team, center));
        }
    }
    let capture = sim.summary(0.0).capture_time_s;
    (samples, capture)
}

#[test]
fn the_center_starts_at_the_team_and_the_team_center_closes_on_the_target() {
    let (samples, capture) = errors(0.5);
    assert!(capture.is_some(), "the center world is captured");
    let (t0, team0, center0) = samples[0];
    // When the first leader starts, the center is the team's mean position
    // (the leader alone, about r = 33 cm from the target), not the target.
    assert!(
        center0 > 10.0 && team0 > 10.0,
        "at {t0} s: center {center0} cm, team {team0} cm from the target"
    );
    // The f1 center converges on the (still) target at its time constant.
    let after_2s = samples.iter().find(|s| s.0 >= t0 + 2.0).expect("samples");
    assert!(
        after_2s.2 < 0.1 * center0,
        "center error after 2 s: {after_2s:?}"
    );
    // The paper's criterion decays as the ring closes: small at capture.
    let (_, team_end, _) = *samples.last().unwrap();
    assert!(
        team_end < 2.0 && team_end < 0.2 * team0,
        "|l_avg - l_tar| at capture: {team_end} cm"
    );
    let nonzero = samples.iter().filter(|s| s.1 > 0.5).count();
    assert!(
        nonzero > 10,
        "non-zero while the team gathers ({nonzero} samples)"
    );
}

#[test]
fn the_time_constant_sets_how_fast_the_center_converges() {
    let (fast, _) = errors(0.2);
    let (slow, _) = errors(3.0);
    let after = |samples: &[(f64, f64, f64)], dt: f64| {
        let t0 = samples[0].0;
        samples.iter().find(|s| s.0 >= t0 + dt).expect("samples").2
    };
    assert!(
        after(&slow, 1.0) > 3.0 * after(&fast, 1.0).max(0.1),
        "slow {} cm vs fast {} cm after 1 s",
        after(&slow, 1.0),
        after(&fast, 1.0)
    );
}
