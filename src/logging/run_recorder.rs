//! Records a run as Foxglove-ready messages: the arena once, then frames at
//! the log rate and every event, encoded as they happen; a
//! [`ThreadedSink`] moves compression and I/O to a writer thread.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::error::Result;
use crate::logging::foxglove_types::SceneUpdate;
use crate::logging::frame::{ContactMessage, Frame, time_ns};
use crate::logging::frame_writer::FrameWriter;
use crate::logging::log_sink::{LogSink, RunInfo};
use crate::logging::scene_encoder;
use crate::logging::schema_text;
use crate::logging::threaded_sink::ThreadedSink;
use crate::mission::MissionEvent;
use crate::simulation::{RunLog, Simulation};

struct Channels {
    robots: u16,
    formation: u16,
    tf: u16,
    events: u16,
    metrics: u16,
    contacts: u16,
    contact_markers: u16,
    robot_states: Vec<u16>,
}

/// Turns frames and events into messages on a sink.
struct FrameEncoder<S: LogSink> {
    sink: S,
    channels: Channels,
    frame_writer: FrameWriter,
}

impl<S: LogSink> FrameEncoder<S> {
    fn start(mut sink: S, robot_count: usize, arena: &SceneUpdate) -> Result<Self> {
        let arena_channel =
            sink.add_channel("/arena", "foxglove.SceneUpdate", schema_text::SCENE_UPDATE)?;
        let robots =
            sink.add_channel("/robots", "foxglove.SceneUpdate", schema_text::SCENE_UPDATE)?;
        let formation = sink.add_channel(
            "/formation",
            "foxglove.SceneUpdate",
            schema_text::SCENE_UPDATE,
        )?;
        let tf = sink.add_channel(
            "/tf",
            "foxglove.FrameTransforms",
            schema_text::FRAME_TRANSFORMS,
        )?;
        let events = sink.add_channel("/events", "foxglove.Log", schema_text::LOG)?;
        let metrics = sink.add_channel("/metrics", "corral.Metrics", schema_text::METRICS)?;
        let contacts = sink.add_channel("/contacts", "corral.Contact", schema_text::CONTACT)?;
        let contact_markers = sink.add_channel(
            "/contact_markers",
            "foxglove.SceneUpdate",
            schema_text::SCENE_UPDATE,
        )?;
        let robot_states = (0..robot_count)
            .map(|i| {
                sink.add_channel(
                    &format!("/robot/{i}/state"),
                    "corral.RobotState",
                    schema_text::ROBOT_STATE,
                )
            })
            .collect::<Result<Vec<u16>>>()?;
        let mut encoder = Self {
            sink,
            channels: Channels {
                robots,
                formation,
                tf,
                events,
                metrics,
                contacts,
                contact_markers,
                robot_states,
            },
            frame_writer: FrameWriter::default(),
        };
        encoder.write(arena_channel, 0, arena)?;
        Ok(encoder)
    }

    fn write<T: Serialize>(&mut self, channel: u16, log_time_ns: u64, message: &T) -> Result<()> {
        self.sink.write_encoded(channel, log_time_ns, &mut |out| {
            serde_json::to_writer(out, message).expect("log messages serialise")
        })
    }

    fn frame(&mut self, frame: &Frame) -> Result<()> {
        let t = frame.time_ns;
        let (writer, sink, channels) = (&mut self.frame_writer, &mut self.sink, &self.channels);
        sink.write_encoded(channels.robots, t, &mut |out| writer.robots(frame, out))?;
        sink.write_encoded(channels.formation, t, &mut |out| {
            writer.formation(frame, out)
        })?;
        sink.write_encoded(channels.tf, t, &mut |out| writer.transforms(frame, out))?;
        for (state, &channel) in frame.robots.iter().zip(&channels.robot_states) {
            sink.write_encoded(channel, t, &mut |out| writer.robot_state(state, out))?;
        }
        self.write(self.channels.metrics, t, &frame.metrics)
    }

    /// Contacts that started (a message and a marker) or ended (a message
    /// with the totals) in the last step.
    fn contacts(&mut self, sim: &Simulation) -> Result<()> {
        let changes = sim.scene.contact_changes();
        let now_s = sim.time_s();
        let t = time_ns(now_s);
        for (id, record) in &changes.started {
            let message = ContactMessage::new(*id, record, now_s, false);
            self.write(self.channels.contacts, t, &message)?;
            let marker = scene_encoder::contact_marker(*id, record, t);
            self.write(self.channels.contact_markers, t, &marker)?;
        }
        for (id, record) in &changes.ended {
            let message = ContactMessage::new(*id, record, now_s, true);
            self.write(self.channels.contacts, t, &message)?;
        }
        Ok(())
    }

    /// Contacts still open when the run ends, with their totals so far.
    fn open_contacts(&mut self, sim: &Simulation) -> Result<()> {
        let now_s = sim.time_s();
        for (id, record) in sim.scene.open_contacts() {
            let mut message = ContactMessage::new(id, record, now_s, true);
            message.phase = "open".to_owned();
            self.write(self.channels.contacts, time_ns(now_s), &message)?;
        }
        Ok(())
    }

    fn events(&mut self, events: &[MissionEvent]) -> Result<()> {
        for event in events {
            let t = time_ns(event.time_s);
            self.write(self.channels.events, t, &scene_encoder::event(event, t))?;
        }
        Ok(())
    }
}

/// Writes a run to a [`LogSink`]. Log time is simulation time in ns from 0.
pub struct RunRecorder<S: LogSink + 'static> {
    encoder: FrameEncoder<S>,
    steps_per_frame: u64,
}

/// The metadata a log opens with.
pub fn run_info(sim: &Simulation) -> RunInfo {
    let spec = &sim.spec;
    let mut metadata = BTreeMap::new();
    metadata.insert("seed".to_owned(), sim.seed.to_string());
    metadata.insert("algorithm".to_owned(), sim.algorithm.name().to_owned());
    metadata.insert("world".to_owned(), spec.path.display().to_string());
    metadata.insert(
        "corral_version".to_owned(),
        env!("CARGO_PKG_VERSION").to_owned(),
    );
    metadata.insert(
        "log_rate_hz".to_owned(),
        spec.file.logging.rate_hz.to_string(),
    );
    metadata.insert("physics_dt_s".to_owned(), spec.dt_s().to_string());
    // The run's time limit, which `--duration` may have changed from the world file's.
    metadata.insert(
        "max_time_s".to_owned(),
        spec.file.timing.max_time_s.to_string(),
    );
    RunInfo {
        metadata,
        world_name: spec.path.file_name().map_or_else(
            || "world.toml".to_owned(),
            |n| n.to_string_lossy().into_owned(),
        ),
        world_text: spec.source.clone(),
    }
}

impl<S: LogSink + 'static> RunRecorder<S> {
    /// Register channels and write the arena and the frame at t = 0.
    pub fn start(sink: S, sim: &Simulation) -> Result<Self> {
        let encoder =
            FrameEncoder::start(sink, sim.robot_count(), &scene_encoder::arena(&sim.spec))?;
        let rate = sim.spec.file.logging.rate_hz;
        let steps_per_frame = ((1.0 / (rate * sim.spec.dt_s())).round() as u64).max(1);
        let mut recorder = Self {
            encoder,
            steps_per_frame,
        };
        recorder.encoder.frame(&Frame::capture(sim))?;
        Ok(recorder)
    }

    /// Write the last frame and how the run ended, complete the log, return the sink.
    pub fn finish(mut self, sim: &Simulation, interrupted: bool) -> Result<S> {
        if !sim.steps().is_multiple_of(self.steps_per_frame) {
            self.encoder.frame(&Frame::capture(sim))?;
        }
        self.encoder.open_contacts(sim)?;
        let summary = sim.summary(0.0);
        let mut closing = BTreeMap::new();
        closing.insert("outcome".to_owned(), summary.outcome.name().to_owned());
        closing.insert(
            "capture_time_s".to_owned(),
            summary
                .capture_time_s
                .map_or_else(|| "null".to_owned(), |t| t.to_string()),
        );
        closing.insert("sim_time_s".to_owned(), sim.time_s().to_string());
        closing.insert("steps".to_owned(), sim.steps().to_string());
        closing.insert("interrupted".to_owned(), interrupted.to_string());
        self.encoder.sink.finish(closing)?;
        Ok(self.encoder.sink)
    }
}

impl<S: LogSink + 'static> RunRecorder<ThreadedSink<S>> {
    /// As [`RunRecorder::start`], with compression and I/O on a writer
    /// thread ([`ThreadedSink`]); what `corral run` uses.
    pub fn start_threaded(sink: S, sim: &Simulation) -> Result<Self> {
        Self::start(ThreadedSink::new(sink), sim)
    }
}

impl<S: LogSink + 'static> RunLog for RunRecorder<S> {
    fn record(&mut self, sim: &Simulation) -> Result<()> {
        self.encoder.events(sim.step_events())?;
        self.encoder.contacts(sim)?;
        if sim.steps().is_multiple_of(self.steps_per_frame) {
            self.encoder.frame(&Frame::capture(sim))?;
        }
        Ok(())
    }
}
