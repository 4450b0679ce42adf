//! Faults injected into a run from its `[[faults]]`: when each starts and ends, and what it does to the radio, sensing and robots.

use nalgebra::Point2;
use rand::Rng;

use crate::world::{FaultFile, FaultKind, FaultRobot, fault_name};

/// One fault with its start resolved (random starts drawn at build).
#[derive(Debug, Clone, PartialEq)]
pub struct ScheduledFault {
    /// The fault as the world file gives it.
    pub file: FaultFile,
    /// When it starts, s (drawn for a random start).
    pub start_s: f64,
    /// When it ends, s (infinity: never).
    pub end_s: f64,
    /// It has started (and been logged).
    pub started: bool,
    /// The robot a stop or weak-motor fault hit, once it started.
    pub robot: Option<usize>,
}

/// What the radio suffers at one moment.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RadioConditions {
    /// The whole radio is off.
    pub blackout: bool,
    /// Off inside these regions (sender or recipient inside).
    pub blackout_regions: Vec<[f64; 4]>,
    /// Loss probability to use instead of the configured one, if higher.
    pub drop_probability: Option<f64>,
    /// Delay added to every message, s.
    pub extra_latency_s: f64,
}

impl RadioConditions {
    /// Whether a message between these two positions is cut by a blackout.
    pub fn blacked_out(&self, from: Point2<f64>, to: Point2<f64>) -> bool {
        let inside = |p: Point2<f64>, [x0, y0, x1, y1]: [f64; 4]| {
            (x0..=x1).contains(&p.x) && (y0..=y1).contains(&p.y)
        };
        self.blackout
            || self
                .blackout_regions
                .iter()
                .any(|&r| inside(from, r) || inside(to, r))
    }
}

/// The run's faults.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FaultSchedule {
    /// Every fault, in the world file's order.
    pub faults: Vec<ScheduledFault>,
}

impl FaultSchedule {
    /// Resolve start times; random ones are drawn from `rng` in file order.
    pub fn new(files: &[FaultFile], rng: &mut impl Rng) -> Self {
        let faults = files
            .iter()
            .map(|file| {
                let start_s = match (file.at_s, file.random_at_s) {
                    (Some(at), _) => at,
                    (None, Some([from, to])) if to > from => rng.random_range(from..to),
                    (None, Some([from, _])) => from,
                    (None, None) => 0.0,
                };
                ScheduledFault {
                    file: file.clone(),
                    start_s,
                    end_s: file.duration_s.map_or(f64::INFINITY, |d| start_s + d),
                    started: false,
                    robot: None,
                }
            })
            .collect();
        Self { faults }
    }

    /// The indices of the faults due by `time_s` that have not started, in
    /// file order. The caller starts each with [`FaultSchedule::start`]; a
    /// fault on a role (`"leader"`) waits until some robot has that role.
    pub fn due(&self, time_s: f64) -> Vec<usize> {
        self.faults
            .iter()
            .enumerate()
            .filter(|(_, f)| !f.started && time_s >= f.start_s - 1e-9)
            .map(|(k, _)| k)
            .collect()
    }

    /// Mark fault `k` as started at `time_s` on `robot`, if it hits one
    /// (its window runs from then).
    pub fn start(&mut self, k: usize, time_s: f64, robot: Option<usize>) {
        let fault = &mut self.faults[k];
        fault.started = true;
        fault.robot = robot;
        if fault.start_s < time_s {
            let length = fault.end_s - fault.start_s;
            fault.start_s = time_s;
            fault.end_s = time_s + length;
        }
    }

    fn active(&self, time_s: f64, kind: FaultKind) -> impl Iterator<Item = &ScheduledFault> {
        self.faults.iter().filter(move |f| {
            f.file.kind == kind && f.started && time_s >= f.start_s - 1e-9 && time_s < f.end_s
        })
    }

    /// What the radio faults active at `time_s` do.
    pub fn radio(&self, time_s: f64) -> RadioConditions {
        let mut conditions = RadioConditions::default();
        for fault in self.active(time_s, FaultKind::Blackout) {
            match fault.file.region_cm {
                Some(region) => conditions.blackout_regions.push(region),
                None => conditions.blackout = true,
            }
        }
        for fault in self.active(time_s, FaultKind::MessageLoss) {
            let p = fault.file.drop_probability.unwrap_or(0.0);
            conditions.drop_probability =
                Some(conditions.drop_probability.map_or(p, |q: f64| q.max(p)));
        }
        conditions.extra_latency_s = self
            .active(time_s, FaultKind::Latency)
            .map(|f| f.file.latency_s.unwrap_or(0.0))
            .sum();
        conditions
    }

    /// The probability that a hunter misses a target it should see.
    pub fn sensor_miss(&self, time_s: f64) -> f64 {
        self.active(time_s, FaultKind::SensorMiss)
            .map(|f| f.file.probability.unwrap_or(0.0))
            .fold(0.0, f64::max)
    }

    /// Whether robot `robot` is stopped by a fault active at `time_s`.
    pub fn stopped(&self, time_s: f64, robot: usize) -> bool {
        self.active(time_s, FaultKind::Stop)
            .any(|f| f.robot == Some(robot))
    }

    /// The lowest wheel-speed limit of the weak-motor faults on `robot`
    /// active at `time_s`, if any.
    pub fn weak_motor_limit(&self, time_s: f64, robot: usize) -> Option<f64> {
        self.active(time_s, FaultKind::WeakMotor)
            .filter(|f| f.robot == Some(robot))
            .filter_map(|f| f.file.max_wheel_speed_cm_s)
            .reduce(f64::min)
    }

    /// Faults that end at `time_s` (within one step of `dt_s`), with the
    /// robot each hit, in file order.
    pub fn ending_on(&self, time_s: f64, dt_s: f64) -> Vec<(&FaultFile, Option<usize>)> {
        self.faults
            .iter()
            .filter(|f| {
                f.started
                    && f.end_s.is_finite()
                    && time_s >= f.end_s - 1e-9
                    && time_s - dt_s < f.end_s - 1e-9
            })
            .map(|f| (&f.file, f.robot))
            .collect()
    }
}

/// A sentence for the event log.
pub fn describe(fault: &FaultFile, robot: Option<usize>) -> String {
    let who = match (robot, &fault.robot) {
        (Some(r), Some(FaultRobot::Role(role))) => format!(" ({role}: robot {r})"),
        (Some(r), _) => format!(" (robot {r})"),
        _ => String::new(),
    };
    let window = fault
        .duration_s
        .map_or_else(String::new, |d| format!(" for {d} s"));
    let detail = match fault.kind {
        FaultKind::Stop => "stops dead".to_owned(),
        FaultKind::Blackout => match fault.region_cm {
            Some(r) => format!("radio blackout in [{}, {}, {}, {}]", r[0], r[1], r[2], r[3]),
            None => "radio blackout everywhere".to_owned(),
        },
        FaultKind::MessageLoss => format!(
            "messages lost with probability {}",
            fault.drop_probability.unwrap_or(0.0)
        ),
        FaultKind::Latency => format!("messages {} s slower", fault.latency_s.unwrap_or(0.0)),
        FaultKind::SensorMiss => format!(
            "hunters miss targets with probability {}",
            fault.probability.unwrap_or(0.0)
        ),
        FaultKind::WeakMotor => format!(
            "wheel speed limited to {} cm/s",
            fault.max_wheel_speed_cm_s.unwrap_or(0.0)
        ),
    };
    format!("fault {}{who}: {detail}{window}", fault_name(fault.kind))
}
