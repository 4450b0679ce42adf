//! A hunter's controller: patrol, leader election, recruitment, slot assignment,
//! prediction and formation control, over any [`Formation`] strategy.

use nalgebra::{Point2, Vector2};

use crate::control::controller::{Controller, DecisionContext, HuntStatus, MapKnowledge};
use crate::control::formation::{Formation, FormationLayout, Slot};
use crate::control::formation_control::{CenterController, formation_goal};
use crate::control::patrol::Patrol;
use crate::control::prediction::{TargetTrack, interception_point, target_approaches};
use crate::control::tracking::{follow_velocity, pursuit_velocity};
use crate::control::twist::Command;
use crate::mission::{
    EventKind, Location, Message, MessageBody, MissionEvent, assign_slots, choose_own_slot,
    classify,
};
use crate::sensing::{Observation, SensedRobot};

/// Mission parameters every hunter shares.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HuntSettings {
    pub layout: FormationLayout,
    /// Targets closer than this to each other are hunted as one group.
    pub group_distance_cm: f64,
    pub resend_period_s: f64,
    /// A leader that has not seen its target, or a follower that has not
    /// heard its leader, for this long goes back to patrol.
    pub lost_after_s: f64,
    pub patrol_speed_cm_s: f64,
}

/// Targets seen together, hunted as one: named by their lowest index.
#[derive(Debug, Clone, PartialEq)]
struct TargetGroup {
    id: usize,
    members: Vec<usize>,
    centroid_cm: Point2<f64>,
    velocity_cm_s: Vector2<f64>,
    extent_cm: f64,
}

/// Cluster the sensed targets: a target within `distance_cm` of a group joins it.
fn group_targets(targets: &[SensedRobot], distance_cm: f64) -> Vec<TargetGroup> {
    let mut label: Vec<usize> = (0..targets.len()).collect();
    for i in 0..targets.len() {
        for j in 0..i {
            if (targets[i].position_cm - targets[j].position_cm).norm() <= distance_cm {
                let (old, new) = (label[i].max(label[j]), label[i].min(label[j]));
                for l in label.iter_mut() {
                    if *l == old {
                        *l = new;
                    }
                }
            }
        }
    }
    let mut groups = Vec::new();
    for root in 0..targets.len() {
        let members: Vec<&SensedRobot> = (0..targets.len())
            .filter(|&k| label[k] == root)
            .map(|k| &targets[k])
            .collect();
        if members.is_empty() {
            continue;
        }
        let n = members.len() as f64;
        let centroid = Point2::from(
            members
                .iter()
                .map(|t| t.position_cm.coords)
                .sum::<Vector2<f64>>()
                / n,
        );
        let velocity = members
            .iter()
            .map(|t| t.velocity_cm_s)
            .sum::<Vector2<f64>>()
            / n;
        let extent = members
            .iter()
            .map(|t| (t.position_cm - centroid).norm())
            .fold(0.0, f64::max);
        let mut ids: Vec<usize> = members.iter().map(|t| t.index).collect();
        ids.sort_unstable();
        groups.push(TargetGroup {
            id: ids[0],
            members: ids,
            centroid_cm: centroid,
            velocity_cm_s: velocity,
            extent_cm: extent,
        });
    }
    groups
}

#[derive(Debug, Clone, PartialEq)]
struct Member {
    id: usize,
    position_cm: Point2<f64>,
    acked_seq: u64,
    last_sent_s: f64,
}

#[derive(Debug, Clone, PartialEq)]
struct LeaderState {
    target: usize,
    since_s: f64,
    members: Vec<Member>,
    /// Real slots: (angle, holder).
    table: Vec<(f64, Option<usize>)>,
    /// Every slot of the last layout, virtual ones included (for logs).
    layout_slots: Vec<Slot>,
    seq: u64,
    last_recruit_s: f64,
    location: Location,
    extent_cm: f64,
}

#[derive(Debug, Clone, PartialEq)]
struct FollowerState {
    target: usize,
    leader: usize,
    table: Vec<(f64, Option<usize>)>,
    radius_cm: f64,
    seq: u64,
    last_heard_s: f64,
    last_claim_s: f64,
}

#[derive(Debug, Clone, PartialEq)]
enum Role {
    Patrolling,
    Leader(LeaderState),
    Follower(FollowerState),
}

/// What a leader shows of its formation (for the log's `/formation` topic).
#[derive(Debug, Clone, PartialEq)]
pub struct FormationView {
    pub target: usize,
    pub center_cm: Point2<f64>,
    pub radius_cm: f64,
    pub location: Location,
    /// Every slot with its holder (virtual slots have none).
    pub slots: Vec<(Slot, Option<usize>)>,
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
}

/// How many times followers and free hunters pass a recruitment on.
const MAX_RECRUIT_HOPS: u8 = 3;

impl<F: Formation> Hunter<F> {
    pub fn new(formation: F, settings: HuntSettings) -> Self {
        Self {
            formation,
            patrol: Patrol::new(settings.patrol_speed_cm_s, true),
            settings,
            role: Role::Patrolling,
            track: None,
            center: CenterController::default(),
            known_leaders: Vec::new(),
            summoned: None,
            last_relay_s: f64::NEG_INFINITY,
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

    fn become_follower(
        &mut self,
        target: usize,
        leader: usize,
        now: f64,
        me: usize,
        context: &mut DecisionContext<'_>,
    ) {
        self.role = Role::Follower(FollowerState {
            target,
            leader,
            table: Vec::new(),
            radius_cm: self.settings.layout.radius_cm,
            seq: 0,
            last_heard_s: now,
            last_claim_s: f64::NEG_INFINITY,
        });
        Self::send(context, me, Some(leader), now, MessageBody::Join { target });
    }

    /// Pass a recruitment on (one hop further), at most once per resend period.
    fn relay_recruit(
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

    fn handle_message(
        &mut self,
        message: Message,
        observation: &Observation,
        context: &mut DecisionContext<'_>,
    ) {
        let me = observation.index;
        let now = observation.time_s;
        let position = observation.position_cm();
        match message.body {
            MessageBody::Sighting {
                target,
                position_cm,
                velocity_cm_s,
                stamp_s,
                leader,
                leader_since_s,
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
                if let Role::Follower(state) = &mut self.role {
                    if state.leader == message.from {
                        state.last_heard_s = now;
                    }
                }
                // Deterministic tie-break between two leaders of one target:
                // the earlier claim wins, then the lower index.
                if let Role::Leader(state) = &self.role {
                    if state.target == target && (leader_since_s, leader) < (state.since_s, me) {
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
                if self.role == Role::Patrolling {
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
                if let Role::Leader(state) = &mut self.role {
                    if state.target == target && !state.members.iter().any(|m| m.id == message.from)
                    {
                        state.members.push(Member {
                            id: message.from,
                            position_cm: position,
                            acked_seq: 0,
                            last_sent_s: f64::NEG_INFINITY,
                        });
                    }
                } else {
                    // Not (or no longer) leading it: send the hunter back to patrol.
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
                if let Role::Follower(state) = &mut self.role {
                    if state.target == target && state.leader == message.from {
                        if seq >= state.seq {
                            state.seq = seq;
                            state.table = slot_angles_rad.into_iter().zip(table).collect();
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
            }
            MessageBody::Ack { target, seq } => {
                if let Role::Leader(state) = &mut self.role {
                    if state.target == target {
                        if let Some(member) =
                            state.members.iter_mut().find(|m| m.id == message.from)
                        {
                            member.acked_seq = member.acked_seq.max(seq);
                        }
                    }
                }
            }
            MessageBody::Claim { target, slot } => {
                if let Role::Leader(state) = &mut self.role {
                    if state.target == target && slot < state.table.len() {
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
            }
            MessageBody::Dismiss { target } => {
                if let Role::Follower(state) = &self.role {
                    if state.target == target && state.leader == message.from {
                        self.role = Role::Patrolling;
                        self.track = None;
                    }
                }
            }
        }
    }

    /// The leader's duties for this tick: location, slots, recruitment,
    /// assignment and (re-)sending the table until acknowledged.
    fn lead(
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
        let slots = self
            .formation
            .slots(center, team_size, &layout, &context.map.static_map);
        let location = classify(
            center,
            context.map.width_cm,
            context.map.height_cm,
            layout.radius_cm,
            layout.hunter_radius_cm,
        );
        let needed = self.formation.team_needed(location, &slots, &layout);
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
        let previous: Vec<Option<usize>> = real
            .iter()
            .enumerate()
            .map(|(k, slot)| {
                if reassigns {
                    state
                        .table
                        .iter()
                        .find(|(angle, _)| (angle - slot.angle_rad).abs() < 1e-9)
                        .and_then(|e| e.1)
                } else {
                    state.table.get(k).and_then(|e| e.1)
                }
            })
            .collect();
        let mut team: Vec<(usize, Point2<f64>)> = vec![(me, observation.position_cm())];
        for member in &state.members {
            let position = observation
                .hunters
                .iter()
                .find(|h| h.index == member.id)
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
            state.seq += 1;
            state.table = table;
            Self::event(
                context,
                now,
                me,
                EventKind::SlotAssignment,
                format!(
                    "leader {me}: target {} {} slots {:?}",
                    state.target,
                    state.table.len(),
                    state
                        .table
                        .iter()
                        .map(|(a, h)| (format!("{:.0}deg", a.to_degrees()), *h))
                        .collect::<Vec<_>>()
                ),
            );
        }
        state.layout_slots = slots;
        let angles: Vec<f64> = state.table.iter().map(|e| e.0).collect();
        let holders: Vec<Option<usize>> = state.table.iter().map(|e| e.1).collect();
        for member in state.members.iter_mut() {
            if member.acked_seq < state.seq && now - member.last_sent_s >= settings.resend_period_s
            {
                member.last_sent_s = now;
                context.mailbox.outbox.push(Message {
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

    /// Slot angle and the f2 neighbour (theta_next, preset) for `me` in `table`.
    fn my_slot(
        table: &[(f64, Option<usize>)],
        me: usize,
        center: Point2<f64>,
        observation: &Observation,
    ) -> Option<(f64, Option<(f64, f64)>)> {
        let k = table.iter().position(|e| e.1 == Some(me))?;
        let angle = table[k].0;
        // Clockwise neighbour: the held slot with the largest angle below mine (wrapping).
        let neighbour = table
            .iter()
            .filter(|(a, h)| h.is_some() && *h != Some(me) && (a - angle).abs() > 1e-9)
            .map(|(a, h)| {
                (
                    (angle - a).rem_euclid(std::f64::consts::TAU),
                    *a,
                    h.unwrap(),
                )
            })
            .min_by(|x, y| x.0.total_cmp(&y.0))
            .map(|(preset, slot_angle, holder)| {
                let theta_next = observation
                    .hunters
                    .iter()
                    .find(|h| h.index == holder)
                    .map(|h| {
                        let d = h.position_cm - center;
                        d.y.atan2(d.x)
                    })
                    .unwrap_or(slot_angle);
                (theta_next, preset)
            });
        Some((angle, neighbour))
    }

    /// Drive towards a wanted velocity, sliding along walls instead of into them.
    fn drive(observation: &Observation, wanted: Vector2<f64>, map: &MapKnowledge) -> Command {
        let mut wanted = wanted;
        if let Some((wall, distance)) = observation.nearest_surface() {
            let normal = observation.position_cm() - wall;
            if distance < 2.0 * map.robot_radius_cm && normal.norm() > 1e-9 {
                let normal = normal / normal.norm();
                let into = wanted.dot(&normal);
                if into < 0.0 {
                    wanted -= normal * into;
                }
            }
        }
        Command::Drive(follow_velocity(&observation.pose_in_world, wanted, map))
    }

    fn motion(
        &mut self,
        observation: &Observation,
        center: Option<Point2<f64>>,
        context: &mut DecisionContext<'_>,
    ) -> Command {
        let me = observation.index;
        let now = observation.time_s;
        let position = observation.position_cm();
        let (Some(track), Some(center)) = (self.track, center) else {
            if let Some((place, until_s)) = self.summoned {
                if now < until_s && self.role == Role::Patrolling {
                    let wanted = pursuit_velocity(
                        &observation.pose_in_world,
                        place,
                        Vector2::zeros(),
                        context.map.max_speed_cm_s,
                    );
                    return Self::drive(observation, wanted, context.map);
                }
                self.summoned = None;
            }
            return self.patrol.decide(observation, context);
        };
        let estimate = track.predict(now);
        let max_speed = context.map.max_speed_cm_s;
        let (table, radius) = match &self.role {
            Role::Leader(state) => (
                state.table.clone(),
                self.settings.layout.radius_cm + state.extent_cm,
            ),
            Role::Follower(state) => (state.table.clone(), state.radius_cm),
            Role::Patrolling => return self.patrol.decide(observation, context),
        };
        let distance = (position - estimate).norm();
        let slot = Self::my_slot(&table, me, center, observation);
        let wanted = match slot {
            Some((angle, neighbour)) if distance <= 3.0 * radius => {
                let goal = formation_goal(position, center, radius, angle, neighbour);
                pursuit_velocity(
                    &observation.pose_in_world,
                    goal,
                    track.velocity_cm_s,
                    max_speed,
                )
            }
            _ => {
                // Approach: the follower the target runs towards intercepts;
                // the others chase its (predicted) position.
                let slot_point = slot.map_or_else(
                    || {
                        let away = position - estimate;
                        let away = if away.norm() > 1e-9 {
                            away / away.norm()
                        } else {
                            Vector2::x()
                        };
                        estimate + away * 2.0 * radius
                    },
                    |(angle, _)| center + Vector2::new(angle.cos(), angle.sin()) * radius,
                );
                let aim = if target_approaches(position, estimate, track.velocity_cm_s) {
                    interception_point(position, max_speed, estimate, track.velocity_cm_s)
                        .unwrap_or(slot_point)
                } else {
                    slot_point
                };
                pursuit_velocity(
                    &observation.pose_in_world,
                    aim,
                    track.velocity_cm_s,
                    max_speed,
                )
            }
        };
        Self::drive(observation, wanted, context.map)
    }
}

impl<F: Formation> Controller for Hunter<F> {
    fn name(&self) -> &'static str {
        self.formation.name()
    }

    fn decide(&mut self, observation: &Observation, context: &mut DecisionContext<'_>) -> Command {
        let me = observation.index;
        let now = observation.time_s;
        let position = observation.position_cm();
        let groups = group_targets(&observation.targets, self.settings.group_distance_cm);

        for message in std::mem::take(&mut context.mailbox.inbox) {
            self.handle_message(message, observation, context);
        }

        // Own sightings.
        let committed = match &self.role {
            Role::Leader(state) => Some(state.target),
            Role::Follower(state) => Some(state.target),
            Role::Patrolling => None,
        };
        let seen = match committed {
            Some(target) => groups
                .iter()
                .find(|g| g.id == target || g.members.contains(&target)),
            None => groups.iter().min_by(|a, b| {
                (a.centroid_cm - position)
                    .norm_squared()
                    .total_cmp(&(b.centroid_cm - position).norm_squared())
            }),
        };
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
            if self.role == Role::Patrolling {
                Self::event(
                    context,
                    now,
                    me,
                    EventKind::Detection,
                    format!("hunter {me} detects target {target}"),
                );
                match self.known_leader(target, now) {
                    Some(leader) if leader != me => {
                        self.become_follower(target, leader, now, me, context)
                    }
                    _ => {
                        Self::event(
                            context,
                            now,
                            me,
                            EventKind::LeaderElected,
                            format!("hunter {me} leads target {target}"),
                        );
                        self.center.reset();
                        self.role = Role::Leader(LeaderState {
                            target,
                            since_s: now,
                            members: Vec::new(),
                            table: Vec::new(),
                            layout_slots: Vec::new(),
                            seq: 0,
                            last_recruit_s: f64::NEG_INFINITY,
                            location: Location::Center,
                            extent_cm: group.extent_cm,
                        });
                    }
                }
            }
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

        let center = self.track.map(|t| self.center.update(t.predict(now)));
        if let (Role::Leader(state), Some(track)) = (&self.role, self.track) {
            if track.stamp_s >= now - 1e-9 {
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
                    },
                );
            }
        }
        if let Some(center) = center {
            if matches!(self.role, Role::Leader(_)) {
                self.lead(observation, center, context);
            }
            // A follower that sees the target picks its own slot (adaptive only).
            if self.formation.reassigns() && seen.is_some() {
                if let Role::Follower(state) = &mut self.role {
                    if !state.table.is_empty() {
                        let positions: Vec<Point2<f64>> = state
                            .table
                            .iter()
                            .map(|(a, _)| center + Vector2::new(a.cos(), a.sin()) * state.radius_cm)
                            .collect();
                        let holders: Vec<Option<usize>> = state.table.iter().map(|e| e.1).collect();
                        let assigned = holders.iter().position(|h| *h == Some(me));
                        if let Some(choice) =
                            choose_own_slot(me, position, &positions, &holders, assigned)
                        {
                            if Some(choice) != assigned
                                && now - state.last_claim_s >= self.settings.resend_period_s
                            {
                                state.last_claim_s = now;
                                for entry in state.table.iter_mut() {
                                    if entry.1 == Some(me) {
                                        entry.1 = None;
                                    }
                                }
                                state.table[choice].1 = Some(me);
                                let target = state.target;
                                let leader = state.leader;
                                Self::send(
                                    context,
                                    me,
                                    Some(leader),
                                    now,
                                    MessageBody::Claim {
                                        target,
                                        slot: choice,
                                    },
                                );
                            }
                        }
                    }
                }
            }
        }
        self.motion(observation, center, context)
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
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::RobotKind;

    fn target(index: usize, x: f64, y: f64) -> SensedRobot {
        SensedRobot {
            index,
            kind: RobotKind::Target,
            position_cm: Point2::new(x, y),
            velocity_cm_s: Vector2::zeros(),
        }
    }

    #[test]
    fn targets_close_together_form_one_group() {
        let groups = group_targets(
            &[
                target(12, 0.0, 0.0),
                target(10, 20.0, 0.0),
                target(11, 200.0, 0.0),
            ],
            25.0,
        );
        assert_eq!(groups.len(), 2);
        assert_eq!(groups[0].members, vec![10, 12]);
        assert_eq!(groups[0].id, 10);
        assert!((groups[0].centroid_cm.x - 10.0).abs() < 1e-12);
        assert_eq!(groups[1].members, vec![11]);
    }
}
