//! Turns frames, events and contacts into SDK messages on a run's channels, and decides what each frame needs to send.
//!
//! What is written, and how often:
//! - `/robot_states` (every robot in one message), `/metrics` and
//!   `/formation`: every frame, at `logging.rate_hz`;
//! - robots drawn as bodies (up to
//!   [`POINT_DRAWN_ROBOTS_ABOVE`](crate::logging::robot_points::POINT_DRAWN_ROBOTS_ABOVE)
//!   robots): `/tf` (a frame per robot) every frame; `/robots` (one entity
//!   per robot, locked to its tf frame), every robot in one message, when a
//!   role changes (at most every [`ROBOTS_MIN_INTERVAL_NS`], so a change
//!   waits at most that long) and once a second; `/labels` (one label per
//!   robot, locked to its own tf frame `label_<id>`, which `/tf` moves every
//!   frame to a place clear of every body and label and inside the arena)
//!   once a second;
//! - robots drawn as points (a swarm): `/robot_points`, every robot, every
//!   frame (see [`robot_points`](crate::logging::robot_points));
//! - `/arena` (floor, walls, obstacles, the legend of role colours): once a
//!   second;
//! - `/events`, `/contacts`: when they happen; `/contact_markers` when a
//!   contact starts, with every contact that started in the last second.
//!
//! The plotted topics, `/metrics` and `/contacts`, are held back while a
//! file is written and sent together at the end of each chunk, so that
//! they fill chunks of their own: Foxglove's plots then read those chunks
//! alone, not the chunks of `/robot_states`, which hold most of a swarm's
//! log. A live run sends them at once.
//!
//! After a seek Foxglove draws each scene topic's latest message alone, so
//! every `/robots` and `/robot_points` message carries every robot and
//! every `/formation` message every formation: the scene is whole at any
//! moment. The
//! once-a-second copies show a live viewer the whole scene within a second
//! of connecting.

use std::sync::Arc;

use foxglove::Context;
use foxglove::schemas::{FrameTransforms, Log, PointCloud, SceneUpdate};

use crate::logging::corral_messages::{Contact, ContactPhase, Metrics, RobotStates, Role};
use crate::logging::encoded_channel::EncodedChannel;
use crate::logging::frame::{Frame, time_ns};
use crate::logging::{formation_scene, robot_points, scene_encoder, scene_primitives};
use crate::mission::MissionEvent;

/// How often the scenery and every robot entity are sent again.
const REFRESH_NS: u64 = 1_000_000_000;
/// The shortest time between two `/robots` messages sent for role changes.
pub const ROBOTS_MIN_INTERVAL_NS: u64 = 250_000_000;

/// How the robots are drawn, and on which channels.
enum RobotDrawing {
    /// A body and a label per robot, each locked to the robot's tf frame.
    Bodies(BodyDrawing),
    /// One point per robot (a swarm).
    Points { points: EncodedChannel<PointCloud> },
}

/// Bodies, labels and tf frames, and what was last sent of them.
struct BodyDrawing {
    robots: EncodedChannel<SceneUpdate>,
    labels: EncodedChannel<SceneUpdate>,
    tf: EncodedChannel<FrameTransforms>,
    /// Per robot: the role its entity was last sent with.
    shown_roles: Vec<Option<Role>>,
    /// When `/robots` was last sent, ns.
    robots_sent_ns: Option<u64>,
    /// `robot_<id>`, built once.
    frame_ids: Vec<String>,
    /// `label_<id>`, built once.
    label_frame_ids: Vec<String>,
}

/// The run's channels, all on its own context.
struct Channels {
    arena: EncodedChannel<SceneUpdate>,
    drawing: RobotDrawing,
    formation: EncodedChannel<SceneUpdate>,
    contact_markers: EncodedChannel<SceneUpdate>,
    events: EncodedChannel<Log>,
    robot_states: EncodedChannel<RobotStates>,
    metrics: EncodedChannel<Metrics>,
    contacts: EncodedChannel<Contact>,
}

/// What the simulation hands the logger.
pub enum LogItem {
    Frame(Box<Frame>),
    Events(Vec<MissionEvent>),
    /// Contact messages and their log times.
    Contacts(Vec<(u64, Contact)>),
    /// Send the scenery and every robot with the next frame (a viewer connected).
    Refresh,
    /// Close the MCAP chunk being written, so everything logged so far is
    /// on disk and recoverable (the logger thread hands it to the writer),
    /// then write the held plotted messages into a chunk of their own.
    EndChunk,
    /// A live server started: send the plotted topics at once from now on.
    Live,
}

/// A plotted message held for the plot chunk, with its log time.
enum HeldPlot {
    Metrics(Metrics, u64),
    Contact(Contact, u64),
}

/// Per-run state of the messages: channels and what was last sent.
pub struct FrameLogger {
    channels: Channels,
    /// The arena, built once; its timestamps are set when it is sent.
    arena: SceneUpdate,
    next_refresh_ns: u64,
    /// Targets whose formation the last frame showed.
    shown_formations: Vec<usize>,
    /// Contacts that started within the last marker lifetime: start ns, contact.
    recent_contacts: Vec<(u64, Contact)>,
    /// How wide a contact marker is drawn: the widest robot as drawn, m.
    marker_diameter_m: f64,
    /// The smallest radius a robot is drawn with, cm (see
    /// [`scene_encoder::min_drawn_radius_cm`]).
    min_drawn_radius_cm: f64,
    /// Centimetres per pixel at the fitted camera (see
    /// [`scene_encoder::fitted_cm_per_px`]).
    cm_per_px: f64,
    /// Plotted messages held until the chunk ends; `None` sends them at
    /// once (a live run, or no file).
    held_plots: Option<Vec<HeldPlot>>,
}

impl FrameLogger {
    /// `plot_chunks`: hold the plotted topics for chunks of their own
    /// (see [`FrameLogger::release_plots`]).
    pub fn new(
        context: &Arc<Context>,
        arena: SceneUpdate,
        robot_count: usize,
        arena_width_cm: f64,
        plot_chunks: bool,
    ) -> Self {
        let drawing = if robot_points::drawn_as_points(robot_count) {
            RobotDrawing::Points {
                points: EncodedChannel::foxglove(context, "/robot_points"),
            }
        } else {
            RobotDrawing::Bodies(BodyDrawing {
                robots: EncodedChannel::foxglove(context, "/robots"),
                labels: EncodedChannel::foxglove(context, "/labels"),
                tf: EncodedChannel::foxglove(context, "/tf"),
                shown_roles: vec![None; robot_count],
                robots_sent_ns: None,
                frame_ids: (0..robot_count as u32)
                    .map(scene_encoder::robot_frame)
                    .collect(),
                label_frame_ids: (0..robot_count as u32)
                    .map(scene_encoder::label_id)
                    .collect(),
            })
        };
        Self {
            channels: Channels {
                arena: EncodedChannel::foxglove(context, "/arena"),
                drawing,
                formation: EncodedChannel::foxglove(context, "/formation"),
                contact_markers: EncodedChannel::foxglove(context, "/contact_markers"),
                events: EncodedChannel::foxglove(context, "/events"),
                robot_states: EncodedChannel::corral(context, "/robot_states"),
                metrics: EncodedChannel::corral(context, "/metrics"),
                contacts: EncodedChannel::corral(context, "/contacts"),
            },
            arena,
            next_refresh_ns: 0,
            shown_formations: Vec::new(),
            recent_contacts: Vec::new(),
            marker_diameter_m: 0.0,
            min_drawn_radius_cm: scene_encoder::min_drawn_radius_cm(arena_width_cm),
            cm_per_px: scene_encoder::fitted_cm_per_px(arena_width_cm),
            held_plots: plot_chunks.then(Vec::new),
        }
    }

    /// Send the held plotted messages, in the order they came; true when
    /// there were any (the caller then ends the chunk they are in).
    pub fn release_plots(&mut self) -> bool {
        let Some(held) = self.held_plots.as_mut() else {
            return false;
        };
        if held.is_empty() {
            return false;
        }
        for plot in held.drain(..) {
            match plot {
                HeldPlot::Metrics(metrics, t) => self.channels.metrics.log(&metrics, t),
                HeldPlot::Contact(contact, t) => self.channels.contacts.log(&contact, t),
            }
        }
        true
    }

    pub fn log(&mut self, item: LogItem) {
        match item {
            LogItem::Frame(frame) => self.frame(&frame),
            LogItem::Events(events) => self.events(&events),
            LogItem::Contacts(contacts) => self.contacts(&contacts),
            LogItem::Refresh => self.next_refresh_ns = 0,
            LogItem::Live => {
                self.release_plots();
                self.held_plots = None;
            }
            // The logger queue's thread ends chunks and releases the plots.
            LogItem::EndChunk => {}
        }
    }

    fn frame(&mut self, frame: &Frame) {
        let t = frame.time_ns;
        let refresh = t >= self.next_refresh_ns;
        if refresh {
            let stamp = scene_primitives::timestamp(t);
            for entity in &mut self.arena.entities {
                entity.timestamp = Some(stamp);
            }
            self.channels.arena.log(&self.arena, t);
            self.next_refresh_ns = t.saturating_add(REFRESH_NS);
        }
        if self.marker_diameter_m == 0.0 {
            let widest_cm = frame.radii_cm.iter().copied().fold(0.0, f64::max);
            self.marker_diameter_m = 2.0 * 0.01 * widest_cm.max(self.min_drawn_radius_cm);
        }
        self.robots(frame, refresh);
        let channels = &mut self.channels;
        let formation =
            formation_scene::formation(frame, &mut self.shown_formations, self.cm_per_px);
        if !(formation.entities.is_empty() && formation.deletions.is_empty()) {
            channels.formation.log(&formation, t);
        }
        channels.robot_states.log(&frame.states, t);
        match &mut self.held_plots {
            Some(held) => held.push(HeldPlot::Metrics(frame.metrics.clone(), t)),
            None => channels.metrics.log(&frame.metrics, t),
        }
    }

    /// The robots' drawing for this frame: points every frame, or tf every
    /// frame with bodies and labels when they are due.
    fn robots(&mut self, frame: &Frame, refresh: bool) {
        let t = frame.time_ns;
        match &mut self.channels.drawing {
            RobotDrawing::Points { points } => {
                points.log(&robot_points::robot_points(t, &frame.states.robots), t);
            }
            RobotDrawing::Bodies(bodies) => bodies.log(frame, refresh, self.min_drawn_radius_cm),
        }
    }

    /// Contacts that started (a message and the markers of every contact
    /// started in the last second), ended or are still open at the end (a
    /// message with the totals).
    fn contacts(&mut self, contacts: &[(u64, Contact)]) {
        for (t, contact) in contacts {
            let t = *t;
            match &mut self.held_plots {
                Some(held) => held.push(HeldPlot::Contact(contact.clone(), t)),
                None => self.channels.contacts.log(contact, t),
            }
            if contact.phase == ContactPhase::Start {
                self.recent_contacts.retain(|(start, _)| {
                    start.saturating_add(scene_encoder::CONTACT_MARKER_NS) > t
                });
                self.recent_contacts.push((t, contact.clone()));
                let markers =
                    scene_encoder::contact_markers(&self.recent_contacts, self.marker_diameter_m);
                self.channels.contact_markers.log(&markers, t);
            }
        }
    }

    fn events(&mut self, events: &[MissionEvent]) {
        for event in events {
            let t = time_ns(event.time_s);
            self.channels.events.log(&scene_encoder::event(event, t), t);
        }
    }
}

impl BodyDrawing {
    /// Labels on a refresh; every body on a refresh or a role change (at
    /// most every [`ROBOTS_MIN_INTERVAL_NS`]); tf every frame, with each
    /// label's frame where it is placed this frame. Robots are drawn at
    /// least `min_drawn_radius_cm` wide.
    fn log(&mut self, frame: &Frame, refresh: bool, min_drawn_radius_cm: f64) {
        let t = frame.time_ns;
        let robots = &frame.states.robots;
        let drawn_radius = |radius: &f64| radius.max(min_drawn_radius_cm);
        let drawn_radii: Vec<f64> = frame.radii_cm.iter().map(drawn_radius).collect();
        // As tall as the smallest robot is wide.
        let font_cm = 2.0 * drawn_radii.iter().copied().fold(f64::INFINITY, f64::min);
        if refresh {
            self.labels
                .log(&scene_encoder::robot_labels(t, robots, font_cm), t);
        }
        let role_changed = robots
            .iter()
            .zip(&self.shown_roles)
            .any(|(robot, shown)| *shown != Some(robot.role));
        let due = self
            .robots_sent_ns
            .is_none_or(|sent| t >= sent.saturating_add(ROBOTS_MIN_INTERVAL_NS));
        if refresh || (role_changed && due) {
            let entities = robots
                .iter()
                .zip(&frame.radii_cm)
                .zip(&mut self.shown_roles)
                .map(|((robot, radius), shown)| {
                    *shown = Some(robot.role);
                    scene_encoder::robot_entity(t, robot, drawn_radius(radius))
                })
                .collect();
            let update = SceneUpdate {
                deletions: Vec::new(),
                entities,
            };
            self.robots.log(&update, t);
            self.robots_sent_ns = Some(t);
        }
        let places = scene_encoder::label_places(frame, &drawn_radii, font_cm);
        self.tf.log(
            &scene_encoder::transforms(frame, &self.frame_ids, &self.label_frame_ids, &places),
            t,
        );
    }
}
