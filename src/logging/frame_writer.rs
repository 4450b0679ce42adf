//! Writes the per-frame messages (`/robots`, `/formation`, `/tf`,
//! `/robot/<id>/state`) as JSON straight from a [`Frame`], without building
//! message structs: the scene changes little from frame to frame, so what
//! repeats (robot entities, ring points, colors) is serialised once and
//! copied. The text parses to exactly what serde writes for the
//! [`foxglove_types`](super::foxglove_types) built by the scene encoder.

use std::borrow::Cow;

use crate::logging::foxglove_types::*;
use crate::logging::frame::{Frame, RobotState};
use crate::logging::json_out::JsonOut;
use crate::logging::scene_encoder;

/// Per-run caches for the per-frame messages.
#[derive(Debug, Default)]
pub struct FrameWriter {
    /// Per robot: the role its entity was serialised with, and the entity's
    /// JSON after `{"timestamp":{..}`.
    robot_entities: Vec<Option<(Cow<'static, str>, String)>>,
    /// Ring points per radius (f64 bits), as a JSON array.
    ring_points: Vec<(u64, String)>,
    colors: Colors,
    /// Targets whose formation the last frame showed (to delete ended ones).
    shown_formations: Vec<usize>,
}

fn time(out: &mut JsonOut, time: Time) {
    out.raw(r#"{"sec":"#)
        .uint(time.sec.into())
        .raw(r#","nsec":"#)
        .uint(time.nsec.into())
        .raw("}");
}

fn vector3(out: &mut JsonOut, v: &Vector3) {
    out.raw(r#"{"x":"#)
        .f64(v.x)
        .raw(r#","y":"#)
        .f64(v.y)
        .raw(r#","z":"#)
        .f64(v.z)
        .raw("}");
}

fn quaternion(out: &mut JsonOut, q: &Quaternion) {
    out.raw(r#"{"x":"#)
        .f64(q.x)
        .raw(r#","y":"#)
        .f64(q.y)
        .raw(r#","z":"#)
        .f64(q.z)
        .raw(r#","w":"#)
        .f64(q.w)
        .raw("}");
}

fn pose(out: &mut JsonOut, pose: &Pose) {
    out.raw(r#"{"position":"#);
    vector3(out, &pose.position);
    out.raw(r#","orientation":"#);
    quaternion(out, &pose.orientation);
    out.raw("}");
}

/// Colors seen so far (f64 bits), as JSON objects.
#[derive(Debug, Default)]
struct Colors(Vec<([u64; 4], String)>);

impl Colors {
    fn write(&mut self, out: &mut JsonOut, color: &Color) {
        let key = [color.r, color.g, color.b, color.a].map(f64::to_bits);
        let index = match self.0.iter().position(|(k, _)| *k == key) {
            Some(index) => index,
            None => {
                let json = serde_json::to_string(color).expect("colors serialise");
                self.0.push((key, json));
                self.0.len() - 1
            }
        };
        out.raw(&self.0[index].1);
    }
}

fn sphere(out: &mut JsonOut, colors: &mut Colors, primitive: &BoxPrimitive) {
    out.raw(r#"{"pose":"#);
    pose(out, &primitive.pose);
    out.raw(r#","size":"#);
    vector3(out, &primitive.size);
    out.raw(r#","color":"#);
    colors.write(out, &primitive.color);
    out.raw("}");
}

fn cylinder(out: &mut JsonOut, colors: &mut Colors, primitive: &CylinderPrimitive) {
    out.raw(r#"{"pose":"#);
    pose(out, &primitive.pose);
    out.raw(r#","size":"#);
    vector3(out, &primitive.size);
    out.raw(r#","bottom_scale":"#)
        .f64(primitive.bottom_scale)
        .raw(r#","top_scale":"#)
        .f64(primitive.top_scale)
        .raw(r#","color":"#);
    colors.write(out, &primitive.color);
    out.raw("}");
}

/// A line without per-point colors or indices; `points_json`, when given,
/// replaces `line.points`.
fn line(out: &mut JsonOut, colors: &mut Colors, line: &LinePrimitive, points_json: Option<&str>) {
    debug_assert!(line.colors.is_empty() && line.indices.is_empty());
    out.raw(r#"{"type":"#)
        .uint(line.line_type.into())
        .raw(r#","pose":"#);
    pose(out, &line.pose);
    out.raw(r#","thickness":"#)
        .f64(line.thickness)
        .raw(r#","scale_invariant":"#)
        .raw(if line.scale_invariant {
            "true"
        } else {
            "false"
        })
        .raw(r#","points":"#);
    match points_json {
        Some(points) => {
            out.raw(points);
        }
        None => {
            out.raw("[");
            for (k, point) in line.points.iter().enumerate() {
                if k > 0 {
                    out.raw(",");
                }
                vector3(out, point);
            }
            out.raw("]");
        }
    }
    out.raw(r#","color":"#);
    colors.write(out, &line.color);
    out.raw(r#","colors":[],"indices":[]}"#);
}

impl FrameWriter {
    /// `/robots`: every robot's entity, re-serialised only when its role changes.
    pub fn robots(&mut self, frame: &Frame, bytes: &mut Vec<u8>) {
        self.robot_entities.resize(frame.robots.len(), None);
        let mut out = JsonOut::new(bytes);
        let stamp = Time::from_ns(frame.time_ns);
        out.raw(r#"{"deletions":[],"entities":["#);
        for (k, (robot, radius)) in frame.robots.iter().zip(&frame.radii_cm).enumerate() {
            let cached = &mut self.robot_entities[k];
            if cached.as_ref().is_none_or(|(role, _)| *role != robot.role) {
                let json =
                    serde_json::to_string(&scene_encoder::robot_entity(Time::ZERO, robot, *radius))
                        .expect("entities serialise");
                let prefix = r#"{"timestamp":{"sec":0,"nsec":0}"#;
                debug_assert!(json.starts_with(prefix));
                *cached = Some((robot.role.clone(), json[prefix.len()..].to_owned()));
            }
            if k > 0 {
                out.raw(",");
            }
            out.raw(r#"{"timestamp":"#);
            time(&mut out, stamp);
            out.raw(&cached.as_ref().expect("cached above").1);
        }
        out.raw("]}");
    }

    /// `/formation`: per leader its slot circle, real and virtual slots, each
    /// holder's link to its slot, and the leader's r and R rings. Formations
    /// that ended are deleted.
    pub fn formation(&mut self, frame: &Frame, bytes: &mut Vec<u8>) {
        let mut out = JsonOut::new(bytes);
        let stamp = Time::from_ns(frame.time_ns);
        out.raw(r#"{"deletions":["#);
        let mut first = true;
        for &target in &self.shown_formations {
            if frame.formations.iter().all(|v| v.target != target) {
                if !first {
                    out.raw(",");
                }
                first = false;
                out.raw(r#"{"timestamp":"#);
                time(&mut out, stamp);
                out.raw(r#","type":0,"id":"#)
                    .string(&scene_encoder::formation_id(target))
                    .raw("}");
            }
        }
        out.raw(r#"],"entities":["#);
        for (k, view) in frame.formations.iter().enumerate() {
            if k > 0 {
                out.raw(",");
            }
            out.raw(r#"{"timestamp":"#);
            time(&mut out, stamp);
            out.raw(r#","frame_id":"world","id":"#)
                .string(&scene_encoder::formation_id(view.target))
                .raw(r#","lifetime":{"sec":0,"nsec":0},"frame_locked":false,"metadata":[{"key":"location","value":"#)
                .string(view.location.name())
                .raw(r#"}],"arrows":[],"cubes":[],"spheres":["#);
            for (s, (slot, _)) in view.slots.iter().enumerate() {
                if s > 0 {
                    out.raw(",");
                }
                sphere(
                    &mut out,
                    &mut self.colors,
                    &scene_encoder::slot_marker(slot),
                );
            }
            out.raw(r#"],"cylinders":["#);
            if let Some(leader) = scene_encoder::formation_leader(frame, view) {
                let [detection, communication] = scene_encoder::leader_discs(frame, leader);
                cylinder(&mut out, &mut self.colors, &detection);
                out.raw(",");
                cylinder(&mut out, &mut self.colors, &communication);
            }
            out.raw(r#"],"lines":["#);
            let radius_bits = view.radius_cm.to_bits();
            let points = match self.ring_points.iter().position(|(r, _)| *r == radius_bits) {
                Some(index) => index,
                None => {
                    let json = serde_json::to_string(&scene_encoder::formation_ring_points(view))
                        .expect("points serialise");
                    self.ring_points.push((radius_bits, json));
                    self.ring_points.len() - 1
                }
            };
            let ring = scene_encoder::formation_ring(view, Vec::new());
            line(
                &mut out,
                &mut self.colors,
                &ring,
                Some(&self.ring_points[points].1),
            );
            for (slot, holder) in &view.slots {
                if let Some(h) = holder.and_then(|h| frame.robots.get(h)) {
                    out.raw(",");
                    line(
                        &mut out,
                        &mut self.colors,
                        &scene_encoder::holder_link(h, slot),
                        None,
                    );
                }
            }
            out.raw(r#"],"triangles":[],"texts":[],"models":[]}"#);
        }
        out.raw("]}");
        self.shown_formations.clear();
        self.shown_formations
            .extend(frame.formations.iter().map(|v| v.target));
    }

    /// `/tf`: a frame `robot_<id>` per robot under `world`.
    pub fn transforms(&mut self, frame: &Frame, bytes: &mut Vec<u8>) {
        let mut out = JsonOut::new(bytes);
        let stamp = Time::from_ns(frame.time_ns);
        out.raw(r#"{"transforms":["#);
        for (k, robot) in frame.robots.iter().enumerate() {
            if k > 0 {
                out.raw(",");
            }
            let (translation, rotation) = scene_encoder::robot_transform(robot);
            out.raw(r#"{"timestamp":"#);
            time(&mut out, stamp);
            out.raw(r#","parent_frame_id":"world","child_frame_id":"robot_"#)
                .uint(robot.id as u64)
                .raw(r#"","translation":"#);
            vector3(&mut out, &translation);
            out.raw(r#","rotation":"#);
            quaternion(&mut out, &rotation);
            out.raw("}");
        }
        out.raw("]}");
    }

    /// `/robot/<id>/state`.
    pub fn robot_state(&mut self, state: &RobotState, bytes: &mut Vec<u8>) {
        let mut out = JsonOut::new(bytes);
        out.raw(r#"{"id":"#)
            .uint(state.id as u64)
            .raw(r#","kind":"#)
            .string(&state.kind)
            .raw(r#","role":"#)
            .string(&state.role)
            .raw(r#","x_cm":"#)
            .f32(state.x_cm)
            .raw(r#","y_cm":"#)
            .f32(state.y_cm)
            .raw(r#","heading_rad":"#)
            .f32(state.heading_rad)
            .raw(r#","vx_cm_s":"#)
            .f64(state.vx_cm_s)
            .raw(r#","vy_cm_s":"#)
            .f64(state.vy_cm_s)
            .raw(r#","speed_cm_s":"#)
            .f64(state.speed_cm_s)
            .raw(r#","omega_rad_s":"#)
            .f64(state.omega_rad_s)
            .raw(r#","cmd_v_cm_s":"#)
            .optional_f64(state.cmd_v_cm_s)
            .raw(r#","cmd_omega_rad_s":"#)
            .optional_f64(state.cmd_omega_rad_s)
            .raw(r#","wheel_left_cm_s":"#)
            .f64(state.wheel_left_cm_s)
            .raw(r#","wheel_right_cm_s":"#)
            .f64(state.wheel_right_cm_s)
            .raw(r#","energy_used":"#)
            .f64(state.energy_used)
            .raw(r#","target":"#)
            .optional_uint(state.target)
            .raw(r#","leader":"#)
            .optional_uint(state.leader)
            .raw("}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::WorldSpec;

    fn parse(bytes: &[u8]) -> serde_json::Value {
        serde_json::from_slice(bytes).expect("the writer writes valid JSON")
    }

    /// What serde writes for `message`, read back (as a reader sees it).
    fn serde_text<T: serde::Serialize>(message: &T) -> serde_json::Value {
        parse(&serde_json::to_vec(message).unwrap())
    }

    /// Every per-frame message, over whole hunts in worlds with borders,
    /// corners and two targets, parses to what serde writes for the message
    /// structs.
    #[test]
    fn written_messages_equal_the_serde_ones() {
        // The last world ends a formation for sure: its target outruns the
        // one slow hunter that leads it, so deletions are compared too.
        let outrun = r#"
[hunters]
count = 1
spawn.poses = [[280.0, 140.0, 0.0]]
model.max_wheel_speed_cm_s = 5.0
[targets]
count = 1
policy = "scripted"
max_speed_cm_s = 60.0
spawn.poses = [[300.0, 140.0, 0.0]]
[scripted]
segments = [{ duration_s = 1.0, v_cm_s = 0.0 }, { duration_s = 4.0, v_cm_s = 60.0 }]
[timing]
max_time_s = 20.0
"#;
        let cases = [
            ("worlds/paper.toml", 2),
            ("worlds/two_targets.toml", 1),
            ("worlds/corner.toml", 3),
            ("outrun", 1),
        ];
        let mut outrun_deletions = 0;
        for (world, seed) in cases {
            let spec = if world == "outrun" {
                WorldSpec::from_toml(std::path::Path::new("outrun.toml"), outrun).unwrap()
            } else {
                WorldSpec::load(std::path::Path::new(world)).unwrap()
            };
            let mut sim = crate::Simulation::new(&spec, Some(seed), None).unwrap();
            let mut writer = FrameWriter::default();
            let mut formation_ids = Vec::new();
            let (mut formations_seen, mut deletions_seen) = (0, 0);
            let mut bytes = Vec::new();
            for _ in 0..300 {
                if sim.run_for(0.25).is_some() {
                    break;
                }
                let frame = Frame::capture(&sim);

                bytes.clear();
                writer.robots(&frame, &mut bytes);
                let whole = serde_text(&scene_encoder::robots(&frame));
                assert_eq!(parse(&bytes), whole, "{world}: /robots");

                bytes.clear();
                writer.formation(&frame, &mut bytes);
                let update = scene_encoder::formation(&frame, &mut formation_ids);
                formations_seen += update.entities.len();
                deletions_seen += update.deletions.len();
                assert_eq!(parse(&bytes), serde_text(&update), "{world}: /formation");

                bytes.clear();
                writer.transforms(&frame, &mut bytes);
                let whole = serde_text(&scene_encoder::transforms(&frame));
                assert_eq!(parse(&bytes), whole, "{world}: /tf");

                for state in &frame.robots {
                    bytes.clear();
                    writer.robot_state(state, &mut bytes);
                    assert_eq!(
                        parse(&bytes),
                        serde_text(state),
                        "{world}: /robot/{}/state",
                        state.id
                    );
                }
            }
            assert!(formations_seen > 0, "{world}: no formation was drawn");
            if world == "outrun" {
                outrun_deletions += deletions_seen;
            }
        }
        assert!(
            outrun_deletions > 0,
            "the outrun leader's formation did not end"
        );
    }
}
