//! The faults stage of a step: faults due now start on the robots they name, those ending give their robots back, and both are logged.

use super::Simulation;
use crate::mission::{EventKind, MissionEvent, describe_fault};
use crate::physics::RobotKind;
use crate::world::{FaultFile, FaultKind, FaultRobot, fault_name};

impl Simulation {
    /// Faults: reads the fault schedule and the hunters' roles; writes which
    /// robots are failed, the wheel-speed limits of weak motors, and an
    /// event per fault that starts or ends.
    pub(super) fn apply_faults(&mut self, time_s: f64) {
        self.start_due_faults(time_s);
        self.end_faults(time_s);
    }

    /// Start the faults due at `time_s` whose robot exists (a fault on a
    /// role waits until some hunter has that role).
    fn start_due_faults(&mut self, time_s: f64) {
        for (k, fault) in self.faults.due(time_s) {
            let robot = self.fault_robot(&fault);
            if robot.is_none() && fault.robot.is_some() {
                // No robot has that role yet: the fault waits for one.
                continue;
            }
            self.faults.start(k, time_s, robot);
            match (fault.kind, robot) {
                (FaultKind::Stop, Some(i)) => self.failed[i] = true,
                (FaultKind::WeakMotor, Some(i)) => {
                    let limit = fault.max_wheel_speed_cm_s.unwrap_or(0.0) as f32;
                    let limits = &mut self.scene.robots[i].drive.limits;
                    limits.max_wheel_speed_cm_s = limits.max_wheel_speed_cm_s.min(limit);
                }
                _ => {}
            }
            self.events.push(MissionEvent {
                time_s,
                robot,
                kind: EventKind::Fault,
                text: describe_fault(&fault, robot),
            });
        }
    }

    /// The robot `fault` strikes now: the one it names, or the first
    /// working hunter in the role it names (a follower, else a leader), in
    /// target order. `None` for a fault on no robot, or on a role nobody has.
    fn fault_robot(&self, fault: &FaultFile) -> Option<usize> {
        let follower_of = |t: usize| {
            (0..self.controllers.len()).find(|&i| {
                !self.is_out_of_hunt(i)
                    && self.controllers[i]
                        .hunt_status()
                        .is_some_and(|s| s.target == t && s.leader.is_some())
            })
        };
        let mut targets = self.target_indices.iter().copied();
        match &fault.robot {
            Some(FaultRobot::Index(i)) => Some(*i),
            Some(FaultRobot::Role(role)) if role == "follower" => targets.find_map(follower_of),
            Some(FaultRobot::Role(_)) => targets.find_map(|t| self.leader_of(t)),
            None => None,
        }
    }

    /// End the faults that end on this step and give their robots back,
    /// unless another fault of the same kind still holds them.
    fn end_faults(&mut self, time_s: f64) {
        let dt = self.spec.dt_s();
        let ended: Vec<(FaultKind, Option<usize>)> = self
            .faults
            .ending_on(time_s, dt)
            .into_iter()
            .map(|(f, robot)| (f.kind, robot))
            .collect();
        for (kind, robot) in ended {
            match (kind, robot) {
                (FaultKind::Stop, Some(i)) => self.failed[i] = self.faults.stopped(time_s, i),
                (FaultKind::WeakMotor, Some(i)) => {
                    let nominal = self.nominal_wheel_speed_cm_s(i);
                    let limit = self
                        .faults
                        .weak_motor_limit(time_s, i)
                        .map_or(nominal, |weak| weak.min(nominal));
                    self.scene.robots[i].drive.limits.max_wheel_speed_cm_s = limit as f32;
                }
                _ => {}
            }
            self.events.push(MissionEvent {
                time_s,
                robot,
                kind: EventKind::Fault,
                text: match robot {
                    Some(i) => format!("fault {} on robot {i} ends", fault_name(kind)),
                    None => format!("fault {} ends", fault_name(kind)),
                },
            });
        }
    }

    /// Robot `index`'s wheel-speed limit from its world-file model.
    fn nominal_wheel_speed_cm_s(&self, index: usize) -> f64 {
        let file = &self.spec.file;
        match self.scene.robots[index].kind {
            RobotKind::Hunter => file.hunters.model.max_wheel_speed_cm_s,
            RobotKind::Target => file.targets.model.max_wheel_speed_cm_s,
        }
    }
}
