//! Every frame of a hunt places each robot's name (a `/labels` entity
//! locked to its own tf frame, which `/tf` moves) inside the arena, above
//! the bodies, on no body and on no other label: through the paper world's
//! capture, where hunters press round the target, and in a corner world,
//! where a wall stands beside every label.

use std::path::Path;

use corral::logging::{LogFile, RunRecorder};
use corral::{Simulation, WorldSpec};

/// A drawn character's width per font height: Foxglove's label font is
/// narrower than this, so boxes this wide that do not overlap are labels
/// that do not overlap.
const CHAR_WIDTH_PER_FONT: f64 = 0.6;

struct Label {
    x_cm: f64,
    y_cm: f64,
    half_width_cm: f64,
    half_height_cm: f64,
}

/// Each label's frame id and (half width, half height), cm, from a
/// `/labels` message: each is locked to its own frame, above the bodies.
fn label_sizes(json: &serde_json::Value) -> Vec<(String, f64, f64)> {
    json["entities"]
        .as_array()
        .unwrap()
        .iter()
        .map(|entity| {
            let text = &entity["texts"][0];
            let font_cm = text["font_size"].as_f64().unwrap() * 100.0;
            let chars = text["text"].as_str().unwrap().chars().count();
            assert_eq!(entity["frame_locked"], true);
            assert!(
                text["pose"]["position"]["z"].as_f64().unwrap() > 0.1,
                "a label under the bodies"
            );
            (
                entity["frame_id"].as_str().unwrap().to_owned(),
                0.5 * CHAR_WIDTH_PER_FONT * font_cm * chars as f64,
                0.5 * font_cm,
            )
        })
        .collect()
}

/// The labels as one `/tf` message places them.
fn labels_at(tf: &serde_json::Value, sizes: &[(String, f64, f64)]) -> Vec<Label> {
    let transforms = tf["transforms"].as_array().unwrap();
    sizes
        .iter()
        .map(|(frame, half_width_cm, half_height_cm)| {
            let transform = transforms
                .iter()
                .find(|t| t["child_frame_id"] == frame.as_str())
                .unwrap_or_else(|| panic!("no tf frame {frame}"));
            assert_eq!(transform["parent_frame_id"], "world");
            let translation = &transform["translation"];
            Label {
                x_cm: translation["x"].as_f64().unwrap_or(0.0) * 100.0,
                y_cm: translation["y"].as_f64().unwrap_or(0.0) * 100.0,
                half_width_cm: *half_width_cm,
                half_height_cm: *half_height_cm,
            }
        })
        .collect()
}

fn check_world(world: &str, seed: u64) {
    let spec = WorldSpec::load(Path::new(world)).unwrap();
    let (width_cm, height_cm) = (spec.file.arena.width_cm, spec.file.arena.height_cm);
    let mut sim = Simulation::new(&spec, Some(seed), None).unwrap();
    let radii_cm: Vec<f64> = (0..sim.robot_count())
        .map(|i| f64::from(sim.scene.robots[i].drive.limits.radius_cm))
        .collect();
    let mut recorder = RunRecorder::to_memory(&sim).unwrap();
    while sim.step_with(&mut recorder).unwrap().is_none() {}
    let log = LogFile::from_bytes(world, recorder.finish(&sim, false).unwrap().unwrap());
    let states = log.robot_states().unwrap();
    let labels = log.messages_json("/labels").unwrap();
    let sizes = label_sizes(&labels[0].1);
    let tf = log.messages_json("/tf").unwrap();
    assert!(tf.len() > 100, "{world}: {} tf messages", tf.len());
    // Robots move less than 0.1 mm between a state and its tf (f32 against
    // the tf's 2^-16 m): a body is cleared by that much less.
    let slack_cm = 0.01;
    for (t, json) in &tf {
        let placed = labels_at(json, &sizes);
        let robots: Vec<_> = states
            .iter()
            .filter(|(at, _)| at == t)
            .map(|(_, s)| s)
            .collect();
        assert_eq!(placed.len(), robots.len(), "{world} at {t} ns");
        for (i, label) in placed.iter().enumerate() {
            assert!(
                label.x_cm - label.half_width_cm >= -slack_cm
                    && label.x_cm + label.half_width_cm <= width_cm + slack_cm
                    && label.y_cm - label.half_height_cm >= -slack_cm
                    && label.y_cm + label.half_height_cm <= height_cm + slack_cm,
                "{world} at {t} ns: label {i} crosses a wall"
            );
            for other in &placed[i + 1..] {
                let apart = (label.x_cm - other.x_cm).abs()
                    >= label.half_width_cm + other.half_width_cm - slack_cm
                    || (label.y_cm - other.y_cm).abs()
                        >= label.half_height_cm + other.half_height_cm - slack_cm;
                assert!(apart, "{world} at {t} ns: two labels overlap");
            }
            for robot in &robots {
                let r = radii_cm[robot.id as usize];
                let (x, y) = (f64::from(robot.x_cm), f64::from(robot.y_cm));
                let nx = x.clamp(
                    label.x_cm - label.half_width_cm,
                    label.x_cm + label.half_width_cm,
                );
                let ny = y.clamp(
                    label.y_cm - label.half_height_cm,
                    label.y_cm + label.half_height_cm,
                );
                assert!(
                    (x - nx).hypot(y - ny) >= r - slack_cm,
                    "{world} at {t} ns: label {i} covers robot {}",
                    robot.id
                );
            }
        }
    }
}

#[test]
fn labels_in_the_papers_capture_cover_no_body_no_label_and_no_wall() {
    check_world("worlds/paper.toml", 3);
}

#[test]
fn labels_in_a_corner_hunt_cover_no_body_no_label_and_no_wall() {
    check_world("worlds/corner.toml", 1);
}
