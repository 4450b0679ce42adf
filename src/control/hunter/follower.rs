//! A follower's duties: joining a leader and, when it sees the target, claiming its own best slot.

use nalgebra::Point2;

use crate::control::controller::DecisionContext;
use crate::control::formation::Formation;
use crate::control::tracking::wrap_angle;
use crate::mission::{MessageBody, choose_own_slot};
use crate::sensing::Observation;

use super::Hunter;
use super::role::{FollowerState, Role};

impl<F: Formation> Hunter<F> {
    pub(super) fn become_follower(
        &mut self,
        target: usize,
        leader: usize,
        now: f64,
        me: usize,
        context: &mut DecisionContext<'_>,
    ) {
        self.role = Role::Follower(FollowerState::new(
            target,
            leader,
            self.settings.layout.radius_cm,
            now,
        ));
        Self::send(context, me, Some(leader), now, MessageBody::Join { target });
    }

    /// A follower reports to its leader every resend period: with its
    /// acknowledgement of the table it holds a slot in (a heartbeat the
    /// leader drops silent members by), or, without a slot, by offering
    /// itself again, like the leader re-sends its table (the answer, a table
    /// or a dismissal from a complete team, may have been lost or sent while
    /// it was out of range).
    pub(super) fn report_to_leader(
        &mut self,
        now: f64,
        me: usize,
        context: &mut DecisionContext<'_>,
    ) {
        let resend_period_s = self.settings.resend_period_s;
        let Role::Follower(state) = &mut self.role else {
            return;
        };
        if now - state.last_join_s < resend_period_s {
            return;
        }
        state.last_join_s = now;
        let assigned = state.table.iter().any(|(_, holder)| *holder == Some(me));
        let (target, leader, seq) = (state.target, state.leader, state.seq);
        let body = if assigned {
            MessageBody::Ack { target, seq }
        } else {
            MessageBody::Join { target }
        };
        Self::send(context, me, Some(leader), now, body);
    }

    /// A follower that sees the target picks the nearer of its own best slot
    /// and the leader's, or the next free one (the paper's 3.3), and claims it.
    pub(super) fn claim_own_slot(
        &mut self,
        observation: &Observation,
        center: Point2<f64>,
        context: &mut DecisionContext<'_>,
    ) {
        let me = observation.index;
        let now = observation.time_s;
        let position = observation.position_cm();
        let resend_period_s = self.settings.resend_period_s;
        let Role::Follower(state) = &mut self.role else {
            return;
        };
        if state.table.is_empty() {
            return;
        }
        debug_assert_eq!(state.slot_directions().len(), state.table.len());
        let positions: Vec<Point2<f64>> = state
            .slot_directions()
            .iter()
            .map(|direction| center + direction * state.radius_cm)
            .collect();
        let holders: Vec<Option<usize>> = state.table.iter().map(|e| e.1).collect();
        let assigned = holders.iter().position(|h| *h == Some(me));
        let Some(choice) = choose_own_slot(me, position, &positions, &holders, assigned) else {
            return;
        };
        if Some(choice) == assigned || now - state.last_claim_s < resend_period_s {
            return;
        }
        // A claim that would take this hunter past a slot another hunter
        // holds would make the two cross on the ring: keep the leader's
        // (order-preserving) assignment instead.
        let offset = position - center;
        let theta = crate::math::atan2(offset.y, offset.x);
        let to_choice = wrap_angle(state.table[choice].0 - theta);
        let crosses = state.table.iter().any(|(angle, holder)| {
            let ahead = wrap_angle(angle - theta);
            holder.is_some_and(|h| h != me)
                && ahead * to_choice > 0.0
                && ahead.abs() < to_choice.abs()
        });
        if crosses {
            return;
        }
        state.last_claim_s = now;
        for entry in state.table.iter_mut() {
            if entry.1 == Some(me) {
                entry.1 = None;
            }
        }
        state.table[choice].1 = Some(me);
        let (target, leader) = (state.target, state.leader);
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
