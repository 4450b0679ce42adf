//! Mission logic: target location, messages and the radio, slot assignment, the capture referee.

mod blockers_round;
mod capture;
mod capture_referee;
mod fault_schedule;
mod location;
mod mailbox;
mod message;
mod mission_event;
mod ordered_matching;
mod radio;
mod slot_assignment;
mod spatial_grid;
mod static_map;

pub use blockers_round::{BlockersRound, GapSide, PassedGap};
pub use capture::is_enclosed;
pub use capture_referee::{BreakOut, CaptureReferee};
pub use fault_schedule::{
    FaultSchedule, RadioConditions, ScheduledFault, describe as describe_fault,
};
pub use location::{Location, MinimumTeam, classify};
pub use mailbox::Mailbox;
pub use message::{Message, MessageBody};
pub use mission_event::{EventKind, MissionEvent};
pub use radio::Radio;
pub use slot_assignment::{assign_slots, choose_own_slot};
pub use spatial_grid::SpatialGrid;
pub use static_map::{StaticMap, to_f32};
