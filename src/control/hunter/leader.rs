//! The leader's duties: location, slots, recruitment, conflict-free assignment and re-sending the table.

use nalgebra::Point2;

use crate::control::controller::DecisionContext;
use crate::control::formation::{Formation, Slot};
use crate::control::tracking::wrap_angle;
use crate::mission::{EventKind, Location, Message, MessageBody, assign_slots, classify};
use crate::sensing::Observation;

use super::Hunter;
use super::role::{LeaderState, Role};

impl<F: Formation> Hunter<F> {
    /// Become the leader of `target`'s hunt, announced as `text`.
    pub(super) fn take_lead(
        &mut self,
        target: usize,
        extent_cm: f64,
        now: f64,
        me: usize,
        context: &mut DecisionContext<'_>,
        text: String,
    ) {
        Self::event(context, now, me, EventKind::LeaderElected, text);
        self.center.reset();
        self.formation.reset();
        self.role = Role::Leader(LeaderState {
            target,
            since_s: now,
            members: Vec::new(),
            table: Vec::new(),
            layout_slots: Vec::new(),
            seq: 0,
            last_recruit_s: f64::NEG_INFINITY,
            location: Location::Center,
            extent_cm,
            needed: 0,
        });
    }

    /// The leader's duties for this tick: location, slots, recruitment,
    /// assignment and (re-)sending the table until acknowledged.
    pub(super) fn lead(
        &mut self,
        observation: &Observation,
        center: Point2<f64>,
        context: &mut DecisionContext<'_>,
    ) {
        let me = observation.index;
        let now = observation.time_s;
        let settings = self.settings;
        let Role::Leader(state) = &mut self.role else {
            return;
        };
        let mut layout = settings.layout;
        layout.radius_cm += state.extent_cm;
        let team_size = 1 + state.members.len();
        let slots = self.formation.slots(
            center,
            observation.position_cm(),
            team_size,
            &layout,
            &context.map.static_map,
        );
        // The location, and so the team, are the target's: judged where the
        // target is, not where the (converging) formation center is yet.
        let target_cm = self.track.map_or(center, |t| t.predict(now));
        let location = classify(
            target_cm,
            context.map.width_cm,
            context.map.height_cm,
            layout.radius_cm,
            layout.hunter_radius_cm,
        );
        let slots_at_target = self.formation.slots(
            target_cm,
            observation.position_cm(),
            team_size,
            &layout,
            &context.map.static_map,
        );
        let needed = self
            .formation
            .team_needed(location, &slots_at_target, &layout);
        state.needed = needed;
        // A member not heard from for a while has left (gone back to
        // patrol out of range, or stopped): free its slot; the team then
        // recruits again.
        let lost_after_s = settings.lost_after_s;
        let silent: Vec<usize> = state
            .members
            .iter()
            .filter(|m| now - m.last_heard_s > lost_after_s)
            .map(|m| m.id)
            .collect();
        if !silent.is_empty() {
            state.members.retain(|m| !silent.contains(&m.id));
            for entry in state.table.iter_mut() {
                if entry.1.is_some_and(|h| silent.contains(&h)) {
                    entry.1 = None;
                }
            }
        }
        // A team larger than the location needs (joins accepted while the
        // location was still open space) sends its farthest members back to
        // patrol, the paper's "the remaining hunters continue patrolling".
        while 1 + state.members.len() > needed {
            let farthest = state
                .members
                .iter()
                .enumerate()
                .max_by(|a, b| {
                    let da = (a.1.position_cm - target_cm).norm_squared();
                    let db = (b.1.position_cm - target_cm).norm_squared();
                    da.total_cmp(&db).then(a.1.id.cmp(&b.1.id))
                })
                .map(|(k, _)| k)
                .expect("members to release");
            let released = state.members.remove(farthest);
            for entry in state.table.iter_mut() {
                if entry.1 == Some(released.id) {
                    entry.1 = None;
                }
            }
            context.mailbox.outbox.push(Message {
                sender_position_cm: Point2::origin(),
                from: me,
                to: Some(released.id),
                sent_s: now,
                body: MessageBody::Dismiss {
                    target: state.target,
                },
            });
        }
        let team_size = 1 + state.members.len();
        if location != state.location {
            state.location = location;
            state.last_recruit_s = f64::NEG_INFINITY;
        }
        if team_size < needed && now - state.last_recruit_s >= settings.resend_period_s {
            if state.last_recruit_s == f64::NEG_INFINITY {
                Self::event(
                    context,
                    now,
                    me,
                    EventKind::Recruitment,
                    format!(
                        "leader {me} recruits {} for target {} at the {}",
                        needed - team_size,
                        state.target,
                        location.name()
                    ),
                );
            }
            state.last_recruit_s = now;
            Self::send(
                context,
                me,
                None,
                now,
                MessageBody::Recruit {
                    target: state.target,
                    leader: me,
                    needed: needed - team_size,
                    location,
                    position_cm: center,
                    hops: 0,
                },
            );
        }
        // Conflict-free assignment of the team to the real slots.
        let real: Vec<&Slot> = slots.iter().filter(|s| !s.is_virtual).collect();
        let reassigns = self.formation.reassigns();
        // A slot keeps its holder from one tick to the next: the entry at
        // its angle, or within a quarter of the slots' spacing of it (a slot
        // slid along the ring to fit beside a wall moves as the centre does).
        let same_slot_rad = std::f64::consts::TAU / (4.0 * layout.full_count.max(1) as f64);
        let previous: Vec<Option<usize>> = real
            .iter()
            .enumerate()
            .map(|(k, slot)| {
                if reassigns {
                    state
                        .table
                        .iter()
                        .map(|&(angle, holder)| (wrap_angle(angle - slot.angle_rad).abs(), holder))
                        .filter(|&(apart, _)| apart < same_slot_rad)
                        .min_by(|a, b| a.0.total_cmp(&b.0))
                        .and_then(|e| e.1)
                } else {
                    state.table.get(k).and_then(|e| e.1)
                }
            })
            .collect();
        let mut team: Vec<(usize, Point2<f64>)> = vec![(me, observation.position_cm())];
        for member in &state.members {
            let position = observation
                .sensed_hunter(member.id)
                .map_or(member.position_cm, |h| h.position_cm);
            team.push((member.id, position));
        }
        let positions: Vec<Point2<f64>> = real.iter().map(|s| s.position_cm).collect();
        // The rigid formation keeps its table while the polygon stays the same.
        let keep_rigid = !reassigns
            && state.table.len() == real.len()
            && previous.iter().flatten().count() == team.len().min(real.len());
        let holders = if keep_rigid {
            previous.clone()
        } else {
            assign_slots(center, &positions, &team, &previous)
        };
        let table: Vec<(f64, Option<usize>)> = real
            .iter()
            .zip(holders)
            .map(|(s, h)| (s.angle_rad, h))
            .collect();
        if table != state.table {
            // Slots that only slid along the ring (the same slots, holders
            // and order, each within a quarter spacing of where it was) are
            // sent to the team but are no news for the event log.
            let slid_only = table.len() == state.table.len()
                && table.iter().zip(&state.table).all(|(new, old)| {
                    new.1 == old.1 && wrap_angle(new.0 - old.0).abs() < same_slot_rad
                });
            let is_news = !slid_only;
            state.seq += 1;
            state.table = table;
            if is_news {
                Self::event(
                    context,
                    now,
                    me,
                    EventKind::SlotAssignment,
                    format!(
                        "leader {me} assigns {} slots around target {}: {}",
                        state.table.len(),
                        state.target,
                        state
                            .table
                            .iter()
                            .map(|(a, h)| match h {
                                Some(h) => format!("hunter {h} at {:.0}°", a.to_degrees()),
                                None => format!("{:.0}° open", a.to_degrees()),
                            })
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                );
            }
        }
        state.layout_slots = slots;
        let angles: Vec<f64> = state.table.iter().map(|e| e.0).collect();
        let holders: Vec<Option<usize>> = state.table.iter().map(|e| e.1).collect();
        for member in state.members.iter_mut() {
            if member.acked_seq < state.seq && now - member.last_sent_s >= settings.resend_period_s
            {
                member.last_sent_s = now;
                context.mailbox.outbox.push(Message {
                    sender_position_cm: Point2::origin(),
                    from: me,
                    to: Some(member.id),
                    sent_s: now,
                    body: MessageBody::Assign {
                        target: state.target,
                        seq: state.seq,
                        slot_angles_rad: angles.clone(),
                        table: holders.clone(),
                        radius_cm: layout.radius_cm,
                    },
                });
            }
        }
    }
}
