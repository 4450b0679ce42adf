//! A hunter's controller: patrol, leader election, recruitment, slot assignment,
//! prediction and formation control, over any [`Formation`] strategy. Each
//! role has its own file: the leader's duties, the follower's, message
//! handling and motion.

mod follower;
mod leader;
mod messages;
mod motion;
mod role;
mod target_group;

use nalgebra::Point2;

use crate::control::controller::{Controller, DecisionContext, HuntStatus};
use crate::control::formation::{Formation, FormationLayout};
use crate::control::formation_control::CenterController;
use crate::control::formation_view::FormationView;
use crate::control::patrol::Patrol;
use crate::control::prediction::TargetTrack;
use crate::control::twist::Command;
use crate::mission::{EventKind, Message, MessageBody, MissionEvent};
use crate::sensing::Observation;

use role::Role;
use target_group::TargetGroups;

/// Mission parameters every hunter shares.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HuntSettings {
    /// The formation's geometry: slot radius, body size and minimum teams.
    pub layout: FormationLayout,
    /// Targets closer than this to each other are hunted as one group.
    pub group_distance_cm: f64,
    /// How often a leader re-sends unacknowledged slot tables and recruitments, s.
    pub resend_period_s: f64,
    /// A leader that has not seen its target, or a follower that has not
    /// heard its leader, for this long goes back to patrol.
    pub lost_after_s: f64,
    /// Speed of the patrol before any target is seen, cm/s.
    pub patrol_speed_cm_s: f64,
    /// f1's convergence time constant (see [`CenterController`]).
    pub center_time_constant_s: f64,
    /// The mission's capture distance: a hunter this close to the target
    /// (body to body) that sees it enclosed holds the ring (drives into the
    /// target instead of keeping its slot).
    pub capture_distance_cm: f64,
}

/// A hunter running the paper's algorithm with formation strategy `F`.
pub struct Hunter<F: Formation> {
    formation: F,
    settings: HuntSettings,
    patrol: Patrol,
    role: Role,
    track: Option<TargetTrack>,
    center: CenterController,
    /// Latest leader heard of per target: (target, leader, leader since, heard at).
    known_leaders: Vec<(usize, usize, f64, f64)>,
    /// A relayed recruitment: where the hunt is, and until when to head there.
    summoned: Option<(Point2<f64>, f64)>,
    last_relay_s: f64,
    /// Dismissed from `target`'s complete team: do not offer again until then.
    dismissed: Option<(usize, f64)>,
    /// An empty message list that lends its memory to the next tick's inbox.
    spare_inbox: Vec<Message>,
    /// The sensed targets grouped, regrouped every tick in the same memory.
    target_groups: TargetGroups,
    /// The target this hunter saw last tick, if any: a detection is
    /// reported once per sighting, not every tick it lasts.
    sighted: Option<usize>,
}

/// How many times followers and free hunters pass a recruitment on.
const MAX_RECRUIT_HOPS: u8 = 3;

impl<F: Formation> Hunter<F> {
    /// A hunter that closes `formation` around the targets it finds, with `settings`.
    pub fn new(formation: F, settings: HuntSettings) -> Self {
        Self {
            formation,
            patrol: Patrol::spreading_out(settings.patrol_speed_cm_s),
            settings,
            role: Role::Patrolling,
            track: None,
            center: CenterController::new(settings.center_time_constant_s),
            known_leaders: Vec::new(),
            summoned: None,
            last_relay_s: f64::NEG_INFINITY,
            dismissed: None,
            spare_inbox: Vec::new(),
            target_groups: TargetGroups::default(),
            sighted: None,
        }
    }

    fn send(
        context: &mut DecisionContext<'_>,
        from: usize,
        to: Option<usize>,
        now: f64,
        body: MessageBody,
    ) {
        context.mailbox.outbox.push(Message {
            sender_position_cm: Point2::origin(),
            from,
            to,
            sent_s: now,
            body,
        });
    }

    fn event(
        context: &mut DecisionContext<'_>,
        now: f64,
        me: usize,
        kind: EventKind,
        text: String,
    ) {
        context.events.push(MissionEvent {
            time_s: now,
            robot: Some(me),
            kind,
            text,
        });
    }

    fn was_dismissed(&self, target: usize, now: f64) -> bool {
        self.dismissed
            .is_some_and(|(t, until_s)| t == target && now < until_s)
    }

    fn known_leader(&self, target: usize, now: f64) -> Option<usize> {
        self.known_leaders
            .iter()
            .find(|(t, _, _, heard)| *t == target && now - heard <= self.settings.lost_after_s)
            .map(|(_, leader, _, _)| *leader)
    }

    fn remember_leader(&mut self, target: usize, leader: usize, since: f64, now: f64) {
        match self.known_leaders.iter_mut().find(|(t, ..)| *t == target) {
            Some(entry) => *entry = (target, leader, since, now),
            None => self.known_leaders.push((target, leader, since, now)),
        }
    }

    fn update_track(&mut self, track: TargetTrack) {
        let newer = self
            .track
            .is_none_or(|old| old.target != track.target || track.stamp_s >= old.stamp_s);
        if newer {
            self.track = Some(track);
        }
    }
}

impl<F: Formation> Controller for Hunter<F> {
    fn decide(&mut self, observation: &Observation, context: &mut DecisionContext<'_>) -> Command {
        let me = observation.index;
        let now = observation.time_s;
        let position = observation.position_cm();
        // Taken for the tick (the hunter's other state changes meanwhile) and
        // put back at its end.
        let mut groups = std::mem::take(&mut self.target_groups);
        groups.regroup(&observation.targets, self.settings.group_distance_cm);

        // The mailbox gets the spare (empty) list for the next tick's
        // messages, and this tick's list becomes the spare once read: no
        // allocation per tick.
        let mut inbox = std::mem::replace(
            &mut context.mailbox.inbox,
            std::mem::take(&mut self.spare_inbox),
        );
        for message in inbox.drain(..) {
            self.handle_message(message, observation, context);
        }
        self.spare_inbox = inbox;
        self.report_to_leader(now, me, context);

        // Own sightings.
        let committed = match &self.role {
            Role::Leader(state) => Some(state.target),
            Role::Follower(state) => Some(state.target),
            Role::Patrolling => None,
        };
        let seen = match committed {
            Some(target) => groups
                .iter()
                .find(|g| g.id == target || groups.members(g).contains(&target)),
            None => groups.iter().min_by(|a, b| {
                (a.centroid_cm - position)
                    .norm_squared()
                    .total_cmp(&(b.centroid_cm - position).norm_squared())
            }),
        };
        if seen.is_none() {
            self.sighted = None;
        }
        if let Some(group) = seen {
            let target = committed.unwrap_or(group.id);
            self.update_track(TargetTrack {
                target,
                position_cm: group.centroid_cm,
                velocity_cm_s: group.velocity_cm_s,
                stamp_s: now,
            });
            if let Role::Leader(state) = &mut self.role {
                state.extent_cm = group.extent_cm;
            }
            // Once per sighting, and never of a target already captured.
            let new_sighting = self.sighted != Some(target);
            self.sighted = Some(target);
            let captured = observation
                .targets
                .iter()
                .any(|t| t.index == target && t.declared_captured);
            if self.role == Role::Patrolling {
                if new_sighting && !captured {
                    Self::event(
                        context,
                        now,
                        me,
                        EventKind::Detection,
                        format!("hunter {me} detects target {target}"),
                    );
                }
                match self.known_leader(target, now) {
                    // Dismissed from a complete team: go on patrolling.
                    Some(leader) if leader != me && self.was_dismissed(target, now) => {}
                    Some(leader) if leader != me => {
                        self.become_follower(target, leader, now, me, context)
                    }
                    _ => self.take_lead(
                        target,
                        group.extent_cm,
                        now,
                        me,
                        context,
                        format!("hunter {me} leads target {target}"),
                    ),
                }
            }
        }

        // A follower that still sees the target but has not heard its leader
        // for a while takes the lead (the paper's first-to-see rule), so a
        // team whose leader dropped out is not left without one.
        if let (Role::Follower(state), Some(group)) = (&self.role, seen)
            && now - state.last_heard_s > self.settings.lost_after_s
        {
            let (target, silent) = (state.target, state.leader);
            self.take_lead(
                target,
                group.extent_cm,
                now,
                me,
                context,
                format!("hunter {me} takes over target {target}: leader {silent} is silent"),
            );
        }

        // Losing the target or the leader sends a hunter back to patrol.
        let lost = match &self.role {
            Role::Leader(_) => self
                .track
                .is_none_or(|t| now - t.stamp_s > self.settings.lost_after_s),
            Role::Follower(state) => {
                now - state.last_heard_s > self.settings.lost_after_s && seen.is_none()
            }
            Role::Patrolling => false,
        };
        if lost {
            self.role = Role::Patrolling;
            self.track = None;
            self.center.reset();
        }

        // f1: a leader starts the formation center from its team's mean
        // position; a follower takes the leader's (from its sightings).
        if let (Role::Leader(state), Some(track)) = (&self.role, self.track)
            && !self.center.is_started()
        {
            let team: Vec<Point2<f64>> = std::iter::once(position)
                .chain(state.members.iter().map(|m| m.position_cm))
                .collect();
            let mean = Point2::from(
                team.iter()
                    .map(|p| p.coords)
                    .sum::<nalgebra::Vector2<f64>>()
                    / team.len() as f64,
            );
            self.center.start(mean, track.predict(now), now);
        }
        let center = self.track.map(|t| self.center.update(t.predict(now), now));
        if let (Role::Leader(state), Some(track), Some(center)) = (&self.role, self.track, center)
            && track.stamp_s >= now - 1e-9
        {
            Self::send(
                context,
                me,
                None,
                now,
                MessageBody::Sighting {
                    target: state.target,
                    position_cm: track.position_cm,
                    velocity_cm_s: track.velocity_cm_s,
                    stamp_s: track.stamp_s,
                    leader: me,
                    leader_since_s: state.since_s,
                    center_cm: center,
                },
            );
        }
        if let Some(center) = center {
            if matches!(self.role, Role::Leader(_)) {
                self.lead(observation, center, context);
            }
            // A follower that sees the target picks its own slot (adaptive only).
            if self.formation.reassigns() && seen.is_some() {
                self.claim_own_slot(observation, center, context);
            }
        }
        let command = self.motion(observation, center, context);
        self.target_groups = groups;
        command
    }

    fn role(&self) -> &'static str {
        match self.role {
            Role::Patrolling => "patrolling",
            Role::Leader(_) => "leader",
            Role::Follower(_) => "follower",
        }
    }

    fn hunt_status(&self) -> Option<HuntStatus> {
        match &self.role {
            Role::Patrolling => None,
            Role::Leader(state) => Some(HuntStatus {
                target: state.target,
                leader: None,
            }),
            Role::Follower(state) => Some(HuntStatus {
                target: state.target,
                leader: Some(state.leader),
            }),
        }
    }

    fn formation_view(&self) -> Option<FormationView> {
        let Role::Leader(state) = &self.role else {
            return None;
        };
        let center = self.center.center()?;
        let slots = state
            .layout_slots
            .iter()
            .map(|slot| {
                let holder = state
                    .table
                    .iter()
                    .find(|(a, _)| (a - slot.angle_rad).abs() < 1e-9)
                    .and_then(|e| e.1);
                (*slot, if slot.is_virtual { None } else { holder })
            })
            .collect();
        Some(FormationView {
            target: state.target,
            center_cm: center,
            radius_cm: self.settings.layout.radius_cm + state.extent_cm,
            location: state.location,
            slots,
            members: state.members.iter().map(|m| m.id).collect(),
            team_needed: state.needed,
        })
    }
}
