//! The fixed-size observation vector an agent gets: what its own sensor and radio gave it at the last control tick, slot by slot.

use corral::mission::{Message, MessageBody};
use corral::sensing::Observation;

/// How many of each sensed thing the vector has room for; the nearest
/// come first, and a mask slot says whether each entry is filled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ObservationLayout {
    pub hunters: usize,
    pub targets: usize,
    pub surfaces: usize,
    pub messages: usize,
    /// The controlled robots' infrared sensors (their model's ring; 0
    /// without one): one reading each, last in the vector.
    pub proximity: usize,
}

/// Slots about the robot itself.
const SELF_SLOTS: [&str; 7] = [
    "self.v_forward_m_s",
    "self.v_left_m_s",
    "self.cos_heading",
    "self.sin_heading",
    "self.x_fraction",
    "self.y_fraction",
    "self.energy_left_fraction",
];
const ROBOT_SLOTS: [&str; 5] = ["present", "dx_m", "dy_m", "dvx_m_s", "dvy_m_s"];
const SURFACE_SLOTS: [&str; 4] = ["present", "dx_m", "dy_m", "is_boundary_wall"];
const MESSAGE_SLOTS: [&str; 5] = ["present", "kind", "sender_dx_m", "sender_dy_m", "age_s"];

/// The message kinds' codes in the `kind` slot.
pub fn message_kind(body: &MessageBody) -> f32 {
    match body {
        MessageBody::Sighting { .. } => 1.0,
        MessageBody::Recruit { .. } => 2.0,
        MessageBody::Join { .. } => 3.0,
        MessageBody::Assign { .. } => 4.0,
        MessageBody::Ack { .. } => 5.0,
        MessageBody::Claim { .. } => 6.0,
        MessageBody::Dismiss { .. } => 7.0,
        MessageBody::Leave => 8.0,
    }
}

impl ObservationLayout {
    /// The vector's length.
    pub fn dim(&self) -> usize {
        SELF_SLOTS.len()
            + self.hunters * ROBOT_SLOTS.len()
            + self.targets * (ROBOT_SLOTS.len() + 1)
            + self.surfaces * SURFACE_SLOTS.len()
            + self.messages * MESSAGE_SLOTS.len()
            + self.proximity
    }

    /// Every slot's name, in order (`hunter0.dx_m`, ...).
    pub fn slot_names(&self) -> Vec<String> {
        let mut names: Vec<String> = SELF_SLOTS.iter().map(|s| (*s).to_owned()).collect();
        for k in 0..self.hunters {
            names.extend(ROBOT_SLOTS.iter().map(|s| format!("hunter{k}.{s}")));
        }
        for k in 0..self.targets {
            names.extend(ROBOT_SLOTS.iter().map(|s| format!("target{k}.{s}")));
            names.push(format!("target{k}.declared_captured"));
        }
        for k in 0..self.surfaces {
            names.extend(SURFACE_SLOTS.iter().map(|s| format!("surface{k}.{s}")));
        }
        for k in 0..self.messages {
            names.extend(MESSAGE_SLOTS.iter().map(|s| format!("message{k}.{s}")));
        }
        names.extend((0..self.proximity).map(|k| format!("proximity{k}.distance_m")));
        names
    }

    /// Write `observation` and the `inbox` it heard into `out` (length
    /// [`dim`](Self::dim)). Positions and velocities are in the robot's own
    /// frame (x forward, y to its left), in metres and m/s. The energy slot
    /// is left for the caller (the robot's own meter, read after the step).
    pub fn write(
        &self,
        observation: &Observation,
        inbox: &[Message],
        arena_cm: (f64, f64),
        out: &mut [f32],
    ) {
        out.fill(0.0);
        let pose = observation.pose_in_world;
        let (cos, sin) = (pose.heading_rad.cos(), pose.heading_rad.sin());
        // World vector (cm) into the robot's frame (m).
        let own = |x: f64, y: f64| ((cos * x + sin * y) / 100.0, (-sin * x + cos * y) / 100.0);
        let v = own(
            observation.velocity_in_world_cm_s.x,
            observation.velocity_in_world_cm_s.y,
        );
        let here = pose.position_cm;
        let head = [
            v.0,
            v.1,
            cos,
            sin,
            here.x / arena_cm.0,
            here.y / arena_cm.1,
            0.0,
        ];
        for (slot, value) in out.iter_mut().zip(head) {
            *slot = value as f32;
        }
        let mut at = SELF_SLOTS.len();
        let distance = |p: corral::nalgebra::Point2<f64>| (p - here).norm();
        let mut robots =
            |list: &[corral::sensing::SensedRobot], room: usize, with_capture: bool| {
                let mut nearest: Vec<&corral::sensing::SensedRobot> = list.iter().collect();
                nearest.sort_by(|a, b| {
                    distance(a.position_cm)
                        .total_cmp(&distance(b.position_cm))
                        .then(a.index.cmp(&b.index))
                });
                let width = ROBOT_SLOTS.len() + usize::from(with_capture);
                for k in 0..room {
                    if let Some(r) = nearest.get(k) {
                        let d = own(r.position_cm.x - here.x, r.position_cm.y - here.y);
                        let dv = own(r.velocity_cm_s.x, r.velocity_cm_s.y);
                        let mut values = vec![1.0, d.0, d.1, dv.0, dv.1];
                        if with_capture {
                            values.push(f64::from(u8::from(r.declared_captured)));
                        }
                        for (j, value) in values.into_iter().enumerate() {
                            out[at + j] = value as f32;
                        }
                    }
                    at += width;
                }
            };
        robots(&observation.hunters, self.hunters, false);
        robots(&observation.targets, self.targets, true);
        let mut surfaces: Vec<_> = observation.surfaces.iter().collect();
        surfaces
            .sort_by(|a, b| distance(a.closest_point_cm).total_cmp(&distance(b.closest_point_cm)));
        for k in 0..self.surfaces {
            if let Some(s) = surfaces.get(k) {
                let d = own(s.closest_point_cm.x - here.x, s.closest_point_cm.y - here.y);
                let values = [1.0, d.0, d.1, f64::from(u8::from(s.is_boundary_wall))];
                for (j, value) in values.into_iter().enumerate() {
                    out[at + j] = value as f32;
                }
            }
            at += SURFACE_SLOTS.len();
        }
        // The latest messages first.
        let mut heard: Vec<&Message> = inbox.iter().collect();
        heard.sort_by(|a, b| b.sent_s.total_cmp(&a.sent_s).then(a.from.cmp(&b.from)));
        for k in 0..self.messages {
            if let Some(m) = heard.get(k) {
                let d = own(
                    m.sender_position_cm.x - here.x,
                    m.sender_position_cm.y - here.y,
                );
                let values = [
                    1.0,
                    f64::from(message_kind(&m.body)),
                    d.0,
                    d.1,
                    observation.time_s - m.sent_s,
                ];
                for (j, value) in values.into_iter().enumerate() {
                    out[at + j] = value as f32;
                }
            }
            at += MESSAGE_SLOTS.len();
        }
        // Each infrared sensor's reading, m, in its ring's order (the
        // range when it sees nothing).
        for k in 0..self.proximity {
            out[at] = observation.proximity_cm.get(k).map_or(0.0, |d| d / 100.0) as f32;
            at += 1;
        }
        debug_assert_eq!(at, self.dim());
    }

    /// Where the energy slot is.
    pub const ENERGY_SLOT: usize = 6;
}
