//! Per-robot running totals: energy drawn, distance, top speed.

use nalgebra::Point2;

/// Accumulated per step in the simulation's measure stage.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotStats {
    /// Energy drawn by the motors, net of what regenerative braking gave
    /// back, internal units (kg*cm^2/s^2): never more than the budget,
    /// which is all the battery holds, and never below zero (a full
    /// battery takes no more).
    pub energy_drawn: f64,
    /// Distance driven, cm.
    pub distance_cm: f64,
    /// Fastest ground speed seen, cm/s.
    pub max_speed_cm_s: f64,
    /// Where it was at the last step, world frame, cm.
    pub last_position_cm: Point2<f64>,
    /// When the robot ran out of energy, if it did: the end of the step in
    /// which its drawn energy reached the budget.
    pub exhausted_at_s: Option<f64>,
}

impl RobotStats {
    /// A robot starting at `position_cm`.
    pub fn new(position_cm: Point2<f64>) -> Self {
        Self {
            energy_drawn: 0.0,
            distance_cm: 0.0,
            max_speed_cm_s: 0.0,
            last_position_cm: position_cm,
            exhausted_at_s: None,
        }
    }

    /// Fold one step in; returns true when this step exhausted the budget.
    /// The step that crosses the budget draws only what was left of it.
    pub fn record(
        &mut self,
        position_cm: Point2<f64>,
        speed_cm_s: f64,
        energy: f64,
        budget: f64,
        time_s: f64,
    ) -> bool {
        self.distance_cm += (position_cm - self.last_position_cm).norm();
        self.last_position_cm = position_cm;
        self.max_speed_cm_s = self.max_speed_cm_s.max(speed_cm_s);
        self.energy_drawn = (self.energy_drawn + energy).clamp(0.0, budget);
        if self.exhausted_at_s.is_none() && self.energy_drawn >= budget {
            self.exhausted_at_s = Some(time_s);
            return true;
        }
        false
    }
}
