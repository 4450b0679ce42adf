//! How a hunter handles what it hears: sightings, recruitments (relayed), joins, tables, acks, claims, dismissals, a teammate leaving.

use crate::control::controller::DecisionContext;
use crate::control::formation::Formation;
use crate::mission::{EventKind, Message, MessageBody};
use crate::sensing::Observation;

use super::role::{Member, Role};
use super::{Hunter, MAX_RECRUIT_HOPS};
use crate::control::prediction::TargetTrack;

impl<F: Formation> Hunter<F> {
    /// Pass a recruitment on (one hop further), at most once per resend period.
    pub(super) fn relay_recruit(
        &mut self,
        context: &mut DecisionContext<'_>,
        me: usize,
        now: f64,
        recruit: MessageBody,
    ) {
        let MessageBody::Recruit { hops, .. } = &recruit else {
            return;
        };
        if *hops >= MAX_RECRUIT_HOPS || now - self.last_relay_s < self.settings.resend_period_s {
            return;
        }
        self.last_relay_s = now;
        let mut relayed = recruit;
        if let MessageBody::Recruit { hops, .. } = &mut relayed {
            *hops += 1;
        }
        Self::send(context, me, None, now, relayed);
    }

    pub(super) fn handle_message(
        &mut self,
        message: Message,
        observation: &Observation,
        context: &mut DecisionContext<'_>,
    ) {
        let me = observation.index;
        let now = observation.time_s;
        // A leader keeps track of where its members are from what they send.
        if let Role::Leader(state) = &mut self.role
            && let Some(member) = state.members.iter_mut().find(|m| m.id == message.from)
        {
            member.position_cm = message.sender_position_cm;
            member.last_heard_s = now;
        }
        match message.body {
            MessageBody::Sighting {
                target,
                position_cm,
                velocity_cm_s,
                stamp_s,
                leader,
                leader_since_s,
                center_cm,
            } => {
                self.remember_leader(target, leader, leader_since_s, now);
                let relevant = match &self.role {
                    Role::Patrolling => false,
                    Role::Leader(state) => state.target == target,
                    Role::Follower(state) => state.target == target,
                };
                if relevant {
                    self.update_track(TargetTrack {
                        target,
                        position_cm,
                        velocity_cm_s,
                        stamp_s,
                    });
                }
                if let Role::Follower(state) = &mut self.role
                    && state.leader == message.from
                    && state.target == target
                {
                    state.last_heard_s = now;
                    // One formation center per team: the leader's, carried
                    // forward from its time stamp like the target.
                    self.center.start(center_cm, position_cm, stamp_s);
                }
                // Deterministic tie-break between two leaders of one target:
                // the earlier claim wins, then the lower index.
                if let Role::Leader(state) = &self.role
                    && state.target == target
                    && (leader_since_s, leader) < (state.since_s, me)
                {
                    Self::event(
                        context,
                        now,
                        me,
                        EventKind::LeaderYielded,
                        format!("hunter {me} yields target {target} to leader {leader}"),
                    );
                    self.become_follower(target, leader, now, me, context);
                }
            }
            MessageBody::Recruit {
                target,
                leader,
                needed,
                location,
                position_cm,
                hops,
            } => {
                let direct = message.from == leader;
                let relay = match &self.role {
                    Role::Patrolling => !direct,
                    Role::Follower(state) => state.leader == leader,
                    Role::Leader(_) => false,
                };
                if self.role == Role::Patrolling && !self.was_dismissed(target, now) {
                    if direct {
                        self.become_follower(target, leader, now, me, context);
                    } else {
                        // Heard second-hand: head for the hunt until the leader is in range.
                        self.summoned = Some((position_cm, now + self.settings.lost_after_s));
                    }
                }
                if relay {
                    let recruit = MessageBody::Recruit {
                        target,
                        leader,
                        needed,
                        location,
                        position_cm,
                        hops,
                    };
                    self.relay_recruit(context, me, now, recruit);
                }
            }
            MessageBody::Join { target } => {
                let joined = match &mut self.role {
                    Role::Leader(state) => {
                        if let Some(member) =
                            state.members.iter_mut().find(|m| m.id == message.from)
                        {
                            // A member joining again lost its table: send it anew.
                            member.acked_seq = 0;
                            member.last_sent_s = f64::NEG_INFINITY;
                            true
                        } else if state.target == target
                            && 1 + state.members.len() < state.needed.max(1)
                        {
                            state.members.push(Member {
                                id: message.from,
                                position_cm: message.sender_position_cm,
                                acked_seq: 0,
                                last_sent_s: f64::NEG_INFINITY,
                                last_heard_s: now,
                            });
                            true
                        } else {
                            false
                        }
                    }
                    _ => false,
                };
                if !joined {
                    // Not (or no longer) leading it, the team is complete for
                    // the target's location (the paper's minimum team), or this
                    // is another target: the hunter goes on patrolling.
                    Self::send(
                        context,
                        me,
                        Some(message.from),
                        now,
                        MessageBody::Dismiss { target },
                    );
                }
            }
            MessageBody::Assign {
                target,
                seq,
                slot_angles_rad,
                table,
                radius_cm,
            } => {
                if let Role::Follower(state) = &mut self.role
                    && state.target == target
                    && state.leader == message.from
                {
                    if seq >= state.seq {
                        state.seq = seq;
                        state.set_table(slot_angles_rad, table);
                        state.radius_cm = radius_cm;
                    }
                    state.last_heard_s = now;
                    Self::send(
                        context,
                        me,
                        Some(message.from),
                        now,
                        MessageBody::Ack { target, seq },
                    );
                }
            }
            MessageBody::Ack { target, seq } => {
                if let Role::Leader(state) = &mut self.role
                    && state.target == target
                    && let Some(member) = state.members.iter_mut().find(|m| m.id == message.from)
                {
                    member.acked_seq = member.acked_seq.max(seq);
                }
            }
            MessageBody::Claim { target, slot } => {
                if let Role::Leader(state) = &mut self.role
                    && state.target == target
                    && slot < state.table.len()
                {
                    let holder = state.table[slot].1;
                    if holder.is_none() {
                        for entry in state.table.iter_mut() {
                            if entry.1 == Some(message.from) {
                                entry.1 = None;
                            }
                        }
                        state.table[slot].1 = Some(message.from);
                        state.seq += 1;
                    }
                }
            }
            MessageBody::Dismiss { target } => {
                if let Role::Follower(state) = &self.role
                    && state.target == target
                    && state.leader == message.from
                {
                    self.role = Role::Patrolling;
                    self.track = None;
                    self.center.reset();
                    self.dismissed = Some((target, now + self.settings.lost_after_s));
                }
            }
            MessageBody::Leave => match &mut self.role {
                Role::Leader(state) => {
                    state.members.retain(|m| m.id != message.from);
                    for entry in state.table.iter_mut() {
                        if entry.1 == Some(message.from) {
                            entry.1 = None;
                        }
                    }
                }
                // As if silent for good: the follower takes over the target
                // if it sees it, or goes back to patrol.
                Role::Follower(state) if state.leader == message.from => {
                    state.last_heard_s = f64::NEG_INFINITY;
                }
                _ => {}
            },
        }
    }
}
