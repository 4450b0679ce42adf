//! Contact physics that does not move with the time step: a struck target's
//! slide, a pushing pair's speed, contact counts, wall restitution, script
//! timing, the overlap of heavy robots, and `corral converge` on the golden
//! impact worlds.

use crate::common;

use std::path::Path;

use common::{scripted_world, simulation, world};
use corral::experiments::step_convergence;
use corral::{Simulation, WorldSpec};

/// `spec` at physics step `dt_s`.
fn at_step(spec: &WorldSpec, dt_s: f64) -> WorldSpec {
    let mut file = spec.file.clone();
    file.timing.physics_dt_s = dt_s;
    WorldSpec::from_file(&spec.path, file).unwrap()
}

fn golden(name: &str) -> WorldSpec {
    WorldSpec::load(Path::new(&format!("worlds/golden/{name}.toml"))).unwrap()
}

/// How far the struck target of `impact_slide.toml` slides at `dt_s`, cm.
fn impact_slide_cm(dt_s: f64) -> f64 {
    let mut sim = Simulation::new(&at_step(&golden("impact_slide"), dt_s), None, None).unwrap();
    let start = sim.scene.body(1).translation().x;
    sim.run_to_end(None);
    f64::from(sim.scene.body(1).translation().x - start)
}

#[test]
fn a_struck_target_slides_within_ten_percent_of_its_converged_slide_at_the_default_step() {
    let default = impact_slide_cm(1.0 / 60.0);
    let converged = impact_slide_cm(1.0 / 960.0);
    assert!(converged > 0.2, "the target slides: {converged} cm");
    let off = (default - converged).abs() / converged;
    assert!(
        off <= 0.10,
        "slide {default:.4} cm at dt 1/60 against {converged:.4} cm at 1/960 ({:.1}% off)",
        off * 100.0
    );
}

/// The median speed of the pushed target 1-2 s into `push_above_grip.toml`,
/// the steady push (the hunter strikes the target at 0.35 s, and the pair
/// is still speeding up from the impact until about 0.8 s).
fn pair_speed_cm_s(dt_s: f64) -> f64 {
    let mut sim = Simulation::new(&at_step(&golden("push_above_grip"), dt_s), None, None).unwrap();
    let mut speeds = Vec::new();
    while sim.time_s() < 2.0 - 1e-9 {
        sim.step();
        if sim.time_s() > 1.0 + 1e-9 {
            speeds.push(f64::from(sim.scene.body(1).linvel().length()));
        }
    }
    speeds.sort_by(f64::total_cmp);
    speeds[speeds.len() / 2]
}

#[test]
fn a_pushing_pair_runs_at_the_same_speed_within_two_percent_at_three_steps() {
    let speeds: Vec<f64> = [60.0, 120.0, 240.0]
        .iter()
        .map(|steps| pair_speed_cm_s(1.0 / steps))
        .collect();
    let fine = speeds[2];
    assert!(fine > 20.0, "the pair moves: {speeds:?}");
    for speed in &speeds {
        assert!(
            (speed - fine).abs() / fine <= 0.02,
            "pair speeds at dt 1/60, 1/120, 1/240: {speeds:?}"
        );
    }
}

#[test]
fn a_free_robot_still_meets_its_setpoint_every_step_at_every_step() {
    for steps in [60.0, 240.0] {
        let toml = scripted_world(
            "[[100.0, 500.0, 0.0]]",
            "[{ duration_s = 3.0, v_cm_s = 20.0 }]",
            "",
        )
        .replace(
            "max_time_s = 1000.0",
            &format!("max_time_s = 3.0\nphysics_dt_s = {}", 1.0 / steps),
        );
        let mut sim = simulation(&toml);
        sim.run_for(2.0);
        let speed = common::forward_speed(&sim, 0);
        assert!((speed - 20.0).abs() < 0.01, "dt 1/{steps}: {speed} cm/s");
    }
}

/// A robot bounces off the right wall; the ratio of its speeds after and before.
fn wall_bounce(robot_restitution: f64, wall_restitution: f64) -> f64 {
    let toml = scripted_world(
        "[[560.0, 500.0, 0.0]]",
        "[{ duration_s = 0.5, v_cm_s = 30.0 }, { duration_s = 1.5, drive = false }]",
        &format!(
            "[hunters.model]\nrestitution = {robot_restitution}\nmax_wheel_accel_cm_s2 = 10000.0\nrolling_resistance = 0.0"
        ),
    )
    .replace(
        "height_cm = 1000.0",
        &format!("height_cm = 1000.0\nrestitution = {wall_restitution}"),
    )
    .replace("width_cm = 1000.0", "width_cm = 600.0");
    let mut sim = simulation(&toml);
    let (mut before, mut after) = (0.0_f64, 0.0_f64);
    while sim.time_s() < 2.0 {
        sim.step();
        let v = common::velocity(&sim, 0).0;
        if v > 0.0 && after == 0.0 {
            before = before.max(v);
        } else if v < 0.0 {
            after = after.min(v);
        }
    }
    -after / before
}

#[test]
fn walls_bounce_with_the_mean_of_the_two_restitutions() {
    let same = wall_bounce(0.3, 0.3);
    assert!((same - 0.3).abs() <= 0.01, "0.3 against 0.3: {same}");
    // rapier's solver loses a little of an elastic bounce (measured 0.488).
    let mixed = wall_bounce(1.0, 0.0);
    assert!((mixed - 0.5).abs() <= 0.02, "1.0 against 0.0: {mixed}");
}

#[test]
fn obstacles_take_their_own_material() {
    let spec = world(
        "[[obstacles]]\nshape = \"disc\"\nx_cm = 100.0\ny_cm = 100.0\nradius_cm = 10.0\nrestitution = 0.9\nfriction = 0.1\n",
    );
    let sim = Simulation::new(&spec, None, None).unwrap();
    let restitutions: Vec<f32> = sim
        .scene
        .world
        .colliders
        .iter()
        .filter(|(_, c)| c.parent().is_none())
        .map(|(_, c)| c.restitution())
        .collect();
    assert_eq!(restitutions.iter().filter(|&&r| r == 0.9).count(), 1);
    assert_eq!(restitutions.iter().filter(|&&r| r == 0.3).count(), 4);
}

#[test]
fn a_scripted_segment_lasts_its_duration_within_one_step() {
    for steps in [60.0, 240.0] {
        let dt = 1.0 / steps;
        let toml = scripted_world(
            "[[100.0, 500.0, 0.0]]",
            "[{ duration_s = 0.95, v_cm_s = 20.0 }, { duration_s = 1.0, v_cm_s = 0.0 }]",
            "",
        )
        .replace(
            "max_time_s = 1000.0",
            &format!("max_time_s = 3.0\nphysics_dt_s = {dt}"),
        );
        let mut sim = simulation(&toml);
        let mut braking_from = None;
        while sim.time_s() < 2.0 && braking_from.is_none() {
            let t = sim.time_s();
            sim.step();
            if sim
                .command(0)
                .twist()
                .is_some_and(|twist| twist.v_cm_s == 0.0)
            {
                braking_from = Some(t);
            }
        }
        let from = braking_from.expect("the second segment starts");
        assert!(
            (from - 0.95).abs() <= dt + 1e-9,
            "dt 1/{steps}: the first segment ended at {from} s"
        );
    }
}

/// Contacts counted in a rigid border hunt over seeds, at `dt_s`.
fn border_contacts(dt_s: f64) -> Vec<u64> {
    let spec = at_step(
        &WorldSpec::load(Path::new("worlds/border_team_of_five.toml")).unwrap(),
        dt_s,
    );
    (1..=6)
        .map(|seed| {
            let mut sim =
                Simulation::new(&spec, Some(seed), Some(corral::world::Algorithm::Rigid)).unwrap();
            sim.run_for(40.0);
            let c = sim.collisions();
            c.robot_robot + c.robot_wall
        })
        .collect()
}

#[test]
fn one_physical_contact_is_one_record_at_three_steps() {
    // A single strike is one contact at every step, though the bodies
    // part and touch again within milliseconds as the target brakes.
    for steps in [60.0, 120.0, 240.0] {
        let mut sim =
            Simulation::new(&at_step(&golden("impact_slide"), 1.0 / steps), None, None).unwrap();
        sim.run_to_end(None);
        assert_eq!(sim.collisions().robot_robot, 1, "dt 1/{steps}");
    }
    // Border hunts: the total over seeds moves by at most a fifth.
    let totals: Vec<u64> = [60.0, 120.0, 240.0]
        .iter()
        .map(|steps| border_contacts(1.0 / steps).iter().sum())
        .collect();
    let fine = totals[2] as f64;
    for total in &totals {
        assert!(
            (*total as f64 - fine).abs() <= 0.2 * fine.max(5.0),
            "contacts over 6 border hunts at dt 1/60, 1/120, 1/240: {totals:?}"
        );
    }
}

#[test]
fn a_heavy_hunter_pressing_a_target_into_a_wall_overlaps_it_less_than_the_invariant_bound() {
    let toml = r#"
algorithm = "scripted"
[arena]
width_cm = 600.0
height_cm = 600.0
[hunters]
count = 1
spawn.poses = [[560.0, 300.0, 0.0]]
model.mass_kg = 5.0
model.max_drive_force_n = 50.0
# A motor that gives 50 N: 98 N at stall.
model.motor.winding_resistance_ohm = 1.0
model.lateral_grip = 3.0
[targets]
count = 1
policy = "still"
spawn.poses = [[580.0, 300.0, 0.0]]
[timing]
max_time_s = 4.0
[energy]
budget = 1.0e9
[capture]
hold_s = 1000.0
[scripted]
segments = [{ duration_s = 4.0, v_cm_s = 30.0 }]
"#;
    let mut sim = simulation(toml);
    let mut deepest = 0.0_f64;
    while sim.step().is_none() {
        for (_, _, depth) in sim.scene.open_depths() {
            deepest = deepest.max(depth);
        }
    }
    assert!(deepest > 0.0, "the bodies are pressed together");
    assert!(
        deepest <= corral::metrics::OVERLAP_TOLERANCE_CM,
        "overlap {deepest} cm"
    );
}

#[test]
fn the_golden_impact_worlds_converge_at_their_own_step() {
    for name in ["head_on", "wall_impact"] {
        let report = step_convergence(&golden(name), None, None, 3).unwrap();
        assert!(report.converged(), "{name}:\n{}", report.to_text());
    }
}

/// The golden side strike (#47's world) with its impact steps left whole,
/// as every step was before impacts were split: the target slides about
/// 0.5 cm at 1/60 and 1.06 cm at 1/960.
fn side_strike_unsplit() -> String {
    let world = std::fs::read_to_string("worlds/golden/side_strike.toml").unwrap();
    format!("{world}\n[physics]\nimpact_substeps = 1\n")
}

/// How far robot 1 of `spec` ends from where it started at `dt_s`, cm.
fn struck_slide_cm(spec: &WorldSpec, dt_s: f64) -> f64 {
    let mut sim = Simulation::new(&at_step(spec, dt_s), None, None).unwrap();
    let start = sim.scene.body(1).translation();
    sim.run_to_end(None);
    f64::from((sim.scene.body(1).translation() - start).length())
}

#[test]
fn side_and_heavy_strikes_slide_within_ten_percent_of_their_converged_slides_at_the_default_step() {
    for (name, at_least_cm) in [("side_strike", 0.8), ("heavy_strike", 0.2)] {
        let spec = golden(name);
        let default = struck_slide_cm(&spec, 1.0 / 60.0);
        let converged = struck_slide_cm(&spec, 1.0 / 960.0);
        assert!(
            converged > at_least_cm,
            "{name}: the target slides {converged} cm"
        );
        let off = (default - converged).abs() / converged;
        assert!(
            off <= 0.10,
            "{name}: slide {default:.4} cm at dt 1/60 against {converged:.4} cm at 1/960 ({:.1}% off)",
            off * 100.0
        );
    }
    // Left whole, the side strike's impact step is not resolved: the split
    // is what converges it.
    let whole = struck_slide_cm(&common::world(&side_strike_unsplit()), 1.0 / 60.0);
    let converged = struck_slide_cm(&golden("side_strike"), 1.0 / 960.0);
    assert!(
        whole < 0.7 * converged,
        "unsplit {whole:.4} cm against {converged:.4} cm"
    );
}

#[test]
fn steps_without_an_impact_are_not_split() {
    // A patrol of the paper world whose hunters never touch one another
    // runs bit for bit alike with impacts split or never split.
    let run = |substeps: usize| {
        let mut spec = WorldSpec::load(Path::new("worlds/paper.toml")).unwrap();
        spec.file.algorithm = corral::world::Algorithm::Patrol;
        spec.file.targets.count = 0;
        spec.file.timing.max_time_s = 10.0;
        spec.file.physics.impact_substeps = substeps;
        let spec = WorldSpec::from_file(Path::new("worlds/paper.toml"), spec.file).unwrap();
        let mut sim = Simulation::new(&spec, Some(2), None).unwrap();
        sim.run_to_end(None);
        let hunter_contacts = sim.collisions().hunter_hunter;
        let poses: Vec<[u32; 3]> = (0..sim.robot_count())
            .map(|i| {
                let body = sim.scene.body(i);
                let p = body.translation();
                [
                    p.x.to_bits(),
                    p.y.to_bits(),
                    body.rotation().angle().to_bits(),
                ]
            })
            .collect();
        (hunter_contacts, poses)
    };
    let (contacts, split) = run(8);
    assert_eq!(contacts, 0, "the patrol's hunters never touch");
    assert_eq!(split, run(1).1);
}

#[test]
fn a_slide_smaller_than_the_old_position_tolerance_is_judged_relative_to_itself() {
    // Left unsplit, the struck target's slide moves 0.5 cm with the step,
    // as much as the whole slide and as much as the 0.5 cm tolerance
    // `converge` once had: judged against itself it is far from converged.
    // The hunter's 10 cm of driving does not hide it: the robot that moves
    // most relative to itself is the one judged.
    let report = step_convergence(&common::world(&side_strike_unsplit()), None, None, 3).unwrap();
    let slide = report
        .quantities
        .iter()
        .find(|q| q.name.starts_with("final displacement"))
        .unwrap();
    assert_eq!(
        slide.name,
        "final displacement, robot 1 (cm)",
        "{}",
        report.to_text()
    );
    let coarse = slide.values[0].unwrap();
    let fine = slide.values.last().unwrap().unwrap();
    assert!(
        fine > 0.6 && fine < 1.5 && coarse < fine,
        "{}",
        report.to_text()
    );
    assert_eq!(
        slide.judgement(),
        corral::experiments::Judgement::NotConverged,
        "{}",
        report.to_text()
    );
    assert!(!report.converged());
    // The moved share is printed against the finest value.
    let share = format!("{:+.1}%", 100.0 * (coarse - fine) / fine);
    assert!(
        report.to_text().contains(&share),
        "{share}: {}",
        report.to_text()
    );
    // A quantity no run has (no capture) is not judged either way.
    let capture = &report.quantities[0];
    assert_eq!(
        capture.judgement(),
        corral::experiments::Judgement::Unjudged
    );
}

#[test]
fn a_world_that_moves_with_the_step_is_reported_as_not_converged() {
    // A hunt is chaotic: where the robots end after 20 s moves with the
    // step far more than half a centimetre.
    let mut paper = WorldSpec::load(Path::new("worlds/paper.toml")).unwrap();
    paper.file.timing.max_time_s = 20.0;
    let paper = WorldSpec::from_file(Path::new("worlds/paper.toml"), paper.file).unwrap();
    let report = step_convergence(&paper, Some(1), None, 3).unwrap();
    assert!(!report.converged(), "{}", report.to_text());
}
