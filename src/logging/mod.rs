//! Logging: runs recorded as MCAP that Foxglove opens (scene, robots, formation, events, plots).

mod foxglove_types;
mod frame;
mod frame_writer;
mod json_out;
mod layout;
mod log_reader;
mod log_sink;
mod log_verifier;
mod positioned_writer;
mod run_recorder;
mod scene_encoder;
pub mod schema_text;
mod threaded_sink;

pub use foxglove_types::*;
pub use frame::{ANGULAR_STEP, ENERGY_STEP, Frame, Metrics, RobotState, SPEED_STEP, time_ns};
pub use layout::foxglove_layout;
pub use log_reader::{LogFile, LogOverview};
pub use log_sink::{LogSink, McapSink, MemorySink, RunInfo};
pub use log_verifier::{Verification, verify};
pub use run_recorder::{RunRecorder, run_info};
pub use threaded_sink::ThreadedSink;
