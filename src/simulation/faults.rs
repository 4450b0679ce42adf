//! The faults stage of a step: faults due now start on the robots they name, those ending give their robots back, and both are logged.

use super::Simulation;
use crate::mission::{EventKind, MissionEvent, describe_fault};
use crate::physics::RobotKind;
use crate::world::{FaultKind, FaultRobot, fault_name};

impl Simulation {
    /// Faults: reads the fault schedule and the hunters' roles; writes which
    /// robots are failed, the wheel-speed limits of weak motors, and an
    /// event per fault that starts or ends.
    pub(super) fn apply_faults(&mut self, time_s: f64) {
        self.start_due_faults(time_s);
        self.end_faults(time_s);
    }

    /// Start the faults due at `time_s` whose robot exists (a fault on a
    /// role waits until some hunter has that role). Who holds a role is
    /// looked up once per step, and again only after a stop fault changes
    /// who is in the hunt, so many faults waiting for a role cost one scan
    /// of the hunters, not one each.
    fn start_due_faults(&mut self, time_s: f64) {
        let mut role_holders: [Option<Option<usize>>; 2] = [None, None];
        for k in self.faults.due(time_s) {
            let fault = &self.faults.faults[k].file;
            let robot = match &fault.robot {
                Some(FaultRobot::Index(i)) => Some(*i),
                Some(FaultRobot::Role(role)) => {
                    let slot = usize::from(role == "follower");
                    *role_holders[slot].get_or_insert_with(|| self.role_holder(slot == 1))
                }
                None => None,
            };
            if robot.is_none() && fault.robot.is_some() {
                // No robot has that role yet: the fault waits for one.
                continue;
            }
            let fault = fault.clone();
            self.faults.start(k, time_s, robot);
            match (fault.kind, robot) {
                (FaultKind::Stop, Some(i)) => {
                    self.failed[i] = true;
                    role_holders = [None, None];
                }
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

    /// The hunter a fault on a role strikes now: the first working
    /// follower (`follower`), else the first leader, in target order;
    /// `None` when nobody has that role.
    fn role_holder(&self, follower: bool) -> Option<usize> {
        let follower_of = |t: usize| {
            (0..self.controllers.len()).find(|&i| {
                !self.is_out_of_hunt(i)
                    && self.controllers[i]
                        .hunt_status()
                        .is_some_and(|s| s.target == t && s.leader.is_some())
            })
        };
        let mut targets = self.target_indices.iter().copied();
        if follower {
            targets.find_map(follower_of)
        } else {
            targets.find_map(|t| self.leader_of(t))
        }
    }

    /// End the faults that end on this step and give their robots back,
    /// unless another fault of the same kind still holds them. Each robot's
    /// state is worked out once, however many of its faults end together
    /// (once per fault made 40,000 weak motors ending at once cost 1.6e9
    /// fault visits in one step).
    fn end_faults(&mut self, time_s: f64) {
        let dt = self.spec.dt_s();
        let ended: Vec<(FaultKind, Option<usize>)> = self
            .faults
            .ending_on(time_s, dt)
            .into_iter()
            .map(|(f, robot)| (f.kind, robot))
            .collect();
        let mut released: Vec<(FaultKind, usize)> = ended
            .iter()
            .filter_map(|&(kind, robot)| Some((kind, robot?)))
            .filter(|(kind, _)| matches!(kind, FaultKind::Stop | FaultKind::WeakMotor))
            .collect();
        released.sort_unstable_by_key(|&(kind, robot)| (kind == FaultKind::Stop, robot));
        released.dedup();
        for (kind, i) in released {
            if kind == FaultKind::Stop {
                self.failed[i] = self.faults.stopped(time_s, i);
            } else {
                let nominal = self.nominal_wheel_speed_cm_s(i);
                let limit = self
                    .faults
                    .weak_motor_limit(time_s, i)
                    .map_or(nominal, |weak| weak.min(nominal));
                self.scene.robots[i].drive.limits.max_wheel_speed_cm_s = limit as f32;
            }
        }
        for (kind, robot) in ended {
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
