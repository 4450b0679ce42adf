//! The referee and judge stages of a step, and the run's summary: captures and break-outs from ground truth, how the run ended, and what it reports.

use nalgebra::Point2;

use super::Simulation;
use crate::metrics::{Outcome, RobotSummary, RunSummary, TargetSummary};
use crate::mission::{BlockersRound, EventKind, GapSide, MissionEvent, is_enclosed};
use crate::physics::RobotKind;
use crate::world::CapturedTarget;

impl Simulation {
    /// Referee: reads every robot's measured position (ground truth, not
    /// what anyone sensed) and the static map; writes which targets are
    /// captured and when, a captured target's break-out when it keeps
    /// escaping, and their events.
    pub(super) fn referee(&mut self, time_s: f64) {
        if self.target_indices.is_empty() {
            return;
        }
        let watch_captured =
            self.spec.file.capture.captured_target == CapturedTarget::KeepsEscaping;
        let positions: Vec<Point2<f64>> = self.stats.iter().map(|s| s.last_position_cm).collect();
        // Only hunters whose bodies come within the capture distance of a
        // target's body can block it: look them up, in index order.
        let reach_cm = self.spec.file.capture.distance_cm + 2.0 * self.widest_radius_cm;
        let scene = &self.scene;
        self.referee_grid
            .rebuild(&positions, reach_cm, |i| scene.kind(i) == RobotKind::Hunter);
        let mut nearby = Vec::new();
        for k in 0..self.target_indices.len() {
            let captured = self.referee.captured_at_s[k].is_some();
            // A capture of a target that stops stands: nothing left to judge;
            // nor is there once a target has broken out.
            if captured && (!watch_captured || self.referee.broke_out[k].is_some()) {
                continue;
            }
            let index = self.target_indices[k];
            let distance_cm = self.spec.file.capture.distance_cm;
            self.referee_grid.near(
                positions[index],
                distance_cm + self.radius_cm(index) + self.widest_radius_cm,
                &mut nearby,
            );
            let hunters: Vec<(Point2<f64>, f64)> = nearby
                .iter()
                .map(|&i| (positions[i], self.radius_cm(i)))
                .collect();
            let map = &self.hunter_map.static_map;
            let enclosed = is_enclosed(
                positions[index],
                self.radius_cm(index),
                &hunters,
                map,
                distance_cm,
            );
            if captured {
                self.watch_for_break_out(k, enclosed, &positions, &nearby, time_s);
            } else {
                self.judge_capture(k, enclosed, time_s);
            }
        }
    }

    /// Robot `index`'s body radius, cm.
    fn radius_cm(&self, index: usize) -> f64 {
        f64::from(self.scene.robots[index].drive.limits.radius_cm)
    }

    /// Referee, a free target: captured once it has been enclosed for the
    /// hold time; records the capture's clearance from walls and the
    /// hunters' energy when the last target falls.
    fn judge_capture(&mut self, k: usize, enclosed: bool, time_s: f64) {
        if !self.referee.update(k, enclosed, time_s) {
            return;
        }
        let index = self.target_indices[k];
        let position = self.stats[index].last_position_cm;
        self.capture_clearance_cm[k] = Some(self.hunter_map.static_map.clearance_cm(position));
        if self.referee.all_captured() {
            self.energy_at_capture = Some(self.hunter_energy_mean());
            self.collisions_at_capture = Some((self.collisions, self.max_impact_speed_cm_s()));
        }
        self.events.push(MissionEvent {
            time_s,
            robot: Some(index),
            kind: EventKind::Capture,
            text: format!("target {index} captured at {time_s:.2} s"),
        });
    }

    /// Referee, a captured target that keeps escaping: a break-out once its
    /// ring has stayed open for the hold time, recorded with the gap it
    /// left through (the blockers either side of its path from where it was
    /// when the ring opened, as wide as they were when it crossed them).
    fn watch_for_break_out(
        &mut self,
        k: usize,
        enclosed: bool,
        positions: &[Point2<f64>],
        nearby: &[usize],
        time_s: f64,
    ) {
        let index = self.target_indices[k];
        let position = positions[index];
        let map = &self.hunter_map.static_map;
        let reach = self.spec.file.capture.distance_cm + 2.0 * self.radius_cm(index);
        let robots = &self.scene.robots;
        let look = || {
            let sides: Vec<(usize, Point2<f64>, f64)> = nearby
                .iter()
                .map(|&i| (i, positions[i], f64::from(robots[i].drive.limits.radius_cm)))
                .collect();
            BlockersRound::look(position, &sides, map, reach)
        };
        let Some(out) = self.referee.watch(k, enclosed, time_s, look, map) else {
            return;
        };
        let side = |s: GapSide| match s {
            GapSide::Hunter(i) => format!("hunter {i}"),
            GapSide::Surface => "a wall".to_owned(),
        };
        self.events.push(MissionEvent {
            time_s,
            robot: Some(index),
            kind: EventKind::BreakOut,
            text: format!(
                "target {index} broke out at {:.2} s between {} and {} ({:.1} cm gap)",
                out.time_s,
                side(out.between[0]),
                side(out.between[1]),
                out.gap_cm
            ),
        });
    }

    /// Judge: reads the referee's captures and containments, the hunters'
    /// energy and the clock; returns how and when the run ended, once it has.
    pub(super) fn judge(&self, time_s: f64) -> Option<(Outcome, f64)> {
        if self.referee.all_captured() {
            let last = self
                .referee
                .captured_at_s
                .iter()
                .flatten()
                .fold(0.0, |a: f64, &b| a.max(b));
            let capture = &self.spec.file.capture;
            // A target that keeps escaping is watched until its containment
            // is known (or the time limit).
            let watched = capture.captured_target == CapturedTarget::KeepsEscaping
                && time_s < self.spec.file.timing.max_time_s - 1e-9
                && (0..self.target_indices.len()).any(|k| {
                    self.referee
                        .contained(k, capture.contained_for_s, time_s)
                        .is_none()
                });
            return (!watched).then_some((Outcome::Captured, last));
        }
        let mut hunters = self
            .scene
            .robots
            .iter()
            .zip(&self.stats)
            .filter(|(robot, _)| robot.kind == RobotKind::Hunter)
            .peekable();
        if hunters.peek().is_some() && hunters.all(|(_, stats)| stats.exhausted_at_s.is_some()) {
            return Some((Outcome::Escaped, time_s));
        }
        if time_s >= self.spec.file.timing.max_time_s - 1e-9 {
            return Some((Outcome::Timeout, time_s));
        }
        None
    }

    /// The fastest impact of any robot so far, cm/s.
    fn max_impact_speed_cm_s(&self) -> f64 {
        (0..self.scene.robots.len())
            .map(|i| self.scene.contact_totals(i).max_impact_speed_cm_s)
            .fold(0.0, f64::max)
    }

    /// Mean energy used by the hunters, as a fraction of the budget.
    fn hunter_energy_mean(&self) -> f64 {
        let hunters: Vec<f64> = (0..self.scene.robots.len())
            .filter(|&i| self.scene.robots[i].kind == RobotKind::Hunter)
            .map(|i| self.energy_used(i))
            .collect();
        if hunters.is_empty() {
            0.0
        } else {
            hunters.iter().sum::<f64>() / hunters.len() as f64
        }
    }

    /// Everything the JSON summary reports. `wall_time_s` is passed in by the caller who timed it.
    pub fn summary(&self, wall_time_s: f64) -> RunSummary {
        let (outcome, capture_time_s) = match self.outcome {
            Some((Outcome::Captured, t)) => (Outcome::Captured, Some(t)),
            Some((outcome, _)) => (outcome, None),
            None => (Outcome::Timeout, None),
        };
        let robots = self.robot_summaries();
        let at_capture = self
            .collisions_at_capture
            .filter(|_| self.spec.file.capture.captured_target == CapturedTarget::KeepsEscaping);
        RunSummary {
            world: self.spec.path.display().to_string(),
            seed: self.seed,
            algorithm: self.algorithm_name.clone(),
            outcome,
            capture_time_s,
            sim_time_s: self.time_s(),
            wall_time_s,
            steps: self.step_index,
            collisions: self.collisions,
            max_impact_speed_cm_s: robots
                .iter()
                .map(|r| r.max_impact_speed_cm_s)
                .fold(0.0, f64::max),
            hunter_energy_used_mean: self.hunter_energy_mean(),
            hunter_energy_used_at_capture_mean: self.energy_at_capture.filter(|_| {
                self.spec.file.capture.captured_target == CapturedTarget::KeepsEscaping
            }),
            collisions_at_capture: at_capture.map(|(collisions, _)| collisions),
            max_impact_speed_at_capture_cm_s: at_capture.map(|(_, fastest)| fastest),
            targets: self.target_summaries(),
            robots,
        }
    }

    /// The summary's line for every robot, in index order.
    fn robot_summaries(&self) -> Vec<RobotSummary> {
        self.scene
            .robots
            .iter()
            .enumerate()
            .map(|(i, robot)| (i, robot, self.scene.contact_totals(i)))
            .map(|(i, robot, contacts)| RobotSummary {
                contacts: contacts.count,
                max_impact_speed_cm_s: contacts.max_impact_speed_cm_s,
                contact_impulse_n_s: contacts.impulse_n_s,
                role: self.role(i).to_owned(),
                id: i,
                kind: robot.kind.name().to_owned(),
                energy_used_fraction: self.energy_used(i),
                distance_cm: self.stats[i].distance_cm,
                max_speed_seen_cm_s: self.stats[i].max_speed_cm_s,
                energy_exhausted_at_s: self.stats[i].exhausted_at_s,
            })
            .collect()
    }

    /// The summary's line for every target, in target order.
    fn target_summaries(&self) -> Vec<TargetSummary> {
        // Each target's leader, the lowest index first, in one pass.
        let mut leaders: Vec<Option<usize>> = vec![None; self.scene.robots.len()];
        for (i, controller) in self.controllers.iter().enumerate().rev() {
            if let Some(status) = controller.hunt_status()
                && status.leader.is_none()
                && !self.is_out_of_hunt(i)
                && status.target < leaders.len()
            {
                leaders[status.target] = Some(i);
            }
        }
        let capture = &self.spec.file.capture;
        self.target_indices
            .iter()
            .enumerate()
            .map(|(k, &index)| TargetSummary {
                id: index,
                captured: self.referee.captured_at_s[k].is_some(),
                capture_time_s: self.referee.captured_at_s[k],
                leader: leaders[index],
                capture_clearance_cm: self.capture_clearance_cm[k],
                contained: (capture.captured_target == CapturedTarget::KeepsEscaping)
                    .then(|| {
                        self.referee
                            .contained(k, capture.contained_for_s, self.time_s())
                    })
                    .flatten(),
                break_out: self.referee.broke_out[k],
            })
            .collect()
    }
}
