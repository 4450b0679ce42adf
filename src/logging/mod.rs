//! Logging: runs recorded through the Foxglove SDK as protobuf MCAP (scene, robots, formation, events, plots), and served live.

mod arena_disc;
mod arena_image;
mod chunk_scan;
mod contact_table;
mod corral_messages;
mod encoded_channel;
mod formation_scene;
mod frame;
mod frame_logger;
mod label_placement;
mod layout;
mod live_serving;
mod log_diff;
mod log_reader;
mod log_recovery;
mod log_target;
mod log_verifier;
mod logger_queue;
mod positioned_writer;
mod robot_points;
mod role_legend;
mod run_info;
mod run_recorder;
mod scene_encoder;
mod scene_primitives;
mod subprotocol_relay;

pub use arena_image::arena_image;
pub use contact_table::{CONTACT_CSV_HEADER, ContactRow, contact_csv, contact_rows};
pub use corral_messages::{
    Contact, ContactOther, ContactPhase, Kind, Metrics, RobotState, RobotStates, Role,
};
pub use encoded_channel::corral_schema;
pub use frame::{Frame, time_ns};
pub use layout::{ArenaExtent, foxglove_layout, plotted_paths};
pub use log_diff::{Deviation, Endings, LargestDifference, LogDiff, RobotDifference, diff};
pub use log_reader::{LogFile, LogOverview};
pub use log_recovery::{Recovery, SkippedBytes, recover};
pub use log_verifier::{Verification, verify};
pub use robot_points::{POINT_DRAWN_ROBOTS_ABOVE, ROBOT_POINT_PX, drawn_as_points, robot_points};
pub use run_info::{RunInfo, build_name, run_info};
pub use run_recorder::RunRecorder;
pub use scene_encoder::event_level;
