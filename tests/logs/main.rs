//! Logs: the MCAP file read back, the scene Foxglove draws after a seek, and the live view.
//!
//! One test binary per folder: each binary links the whole library, so
//! modules named for what they prove share one instead of a binary each.

#[path = "../common/mod.rs"]
mod common;

mod foxglove_scene_is_whole_after_a_seek;
mod labels_stay_clear_of_bodies_and_walls;
mod live_view_serves_foxglove_websocket;
mod mcap_log_round_trip;
mod plotted_topics_fill_chunks_of_their_own;
