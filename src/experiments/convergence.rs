//! Step convergence: a world run at dt, dt/2, dt/4... and how far each summary quantity moves.

use std::path::Path;

use crate::Simulation;
use crate::error::Result;
use crate::world::{Algorithm, WorldSpec};

/// How far a quantity may move between the world's step and the finest
/// step for the world's step to count as converged: this share of the
/// finest value, or the quantity's own absolute floor, whichever is larger.
pub const CONVERGED_RELATIVE: f64 = 0.10;

/// One summary quantity at every step tried.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvergedQuantity {
    /// What was measured.
    pub name: &'static str,
    /// The value at each step, coarsest (the world's own) first; `None`
    /// where the run has none (no capture).
    pub values: Vec<Option<f64>>,
    /// Below this absolute difference a quantity counts as converged
    /// whatever its relative change (a count of 0 against 1, say).
    pub floor: f64,
}

impl ConvergedQuantity {
    /// How far the world's step is from the finest step (`None` when one
    /// of them has no value and the other has).
    pub fn moved(&self) -> Option<f64> {
        match (self.values.first()?, self.values.last()?) {
            (Some(coarse), Some(fine)) => Some((coarse - fine).abs()),
            (None, None) => Some(0.0),
            _ => None,
        }
    }

    /// Whether the world's step is within [`CONVERGED_RELATIVE`] (or the floor) of the finest.
    pub fn converged(&self) -> bool {
        let fine = self.values.last().copied().flatten().unwrap_or(0.0);
        self.moved()
            .is_some_and(|moved| moved <= (CONVERGED_RELATIVE * fine.abs()).max(self.floor))
    }
}

/// A world run at several steps.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvergenceReport {
    /// The physics steps tried, s, coarsest first.
    pub steps_s: Vec<f64>,
    /// Every quantity, each with its values at each step size.
    pub quantities: Vec<ConvergedQuantity>,
}

impl ConvergenceReport {
    /// Whether every quantity is converged at the world's own step.
    pub fn converged(&self) -> bool {
        self.quantities.iter().all(ConvergedQuantity::converged)
    }

    /// The table `corral converge` prints.
    pub fn to_text(&self) -> String {
        let mut text = format!("{:<34}", "quantity");
        for dt in &self.steps_s {
            text += &format!(" {:>12}", format!("dt 1/{:.0}", 1.0 / dt));
        }
        text += &format!(" {:>10}  converged\n", "moved");
        for quantity in &self.quantities {
            text += &format!("{:<34}", quantity.name);
            for value in &quantity.values {
                text += &match value {
                    Some(v) => format!(" {v:>12.4}"),
                    None => format!(" {:>12}", "none"),
                };
            }
            let moved = quantity
                .moved()
                .map_or("-".to_owned(), |m| format!("{m:.4}"));
            let verdict = if quantity.converged() { "yes" } else { "no" };
            text += &format!(" {moved:>10}  {verdict}\n");
        }
        let dt = self.steps_s.first().copied().unwrap_or(0.0);
        text += &if self.converged() {
            format!(
                "the world's step (1/{:.0} s) is converged: every quantity is within {:.0}% (or its floor) of its value at 1/{:.0} s\n",
                1.0 / dt,
                CONVERGED_RELATIVE * 100.0,
                1.0 / self.steps_s.last().copied().unwrap_or(dt)
            )
        } else {
            format!(
                "the world's step (1/{:.0} s) is not converged: the quantities marked no move by more than {:.0}% (or their floor) at smaller steps\n",
                1.0 / dt,
                CONVERGED_RELATIVE * 100.0
            )
        };
        text
    }
}

/// `spec` with the physics step divided by `divisor` (the control period
/// and everything else unchanged).
fn with_step_divided(spec: &WorldSpec, divisor: f64) -> Result<WorldSpec> {
    let mut file = spec.file.clone();
    file.timing.physics_dt_s /= divisor;
    WorldSpec::from_file(&spec.path, file)
}

/// Run `spec` with `seed` and `algorithm` at its own step and at `levels - 1`
/// successive halvings of it, and gather what the summary holds.
pub fn step_convergence(
    spec: &WorldSpec,
    seed: Option<u64>,
    algorithm: Option<Algorithm>,
    levels: usize,
) -> Result<ConvergenceReport> {
    let mut steps_s = Vec::new();
    let mut columns: Vec<Vec<Option<f64>>> = Vec::new();
    let mut first_positions: Option<Vec<(f64, f64)>> = None;
    let mut position_moves: Vec<Vec<Option<f64>>> = Vec::new();
    for level in 0..levels.max(2) {
        let spec = with_step_divided(spec, f64::from(1u32 << level))?;
        let mut sim = Simulation::new(&spec, seed, algorithm)?;
        let summary = sim.run_to_end(None);
        steps_s.push(spec.dt_s());
        let positions: Vec<(f64, f64)> = (0..sim.robot_count())
            .map(|i| {
                let p = sim.scene.body(i).translation();
                (f64::from(p.x), f64::from(p.y))
            })
            .collect();
        let first = first_positions.get_or_insert_with(|| positions.clone());
        // Each robot's final position, as its distance from where it ended
        // at the world's own step.
        position_moves.push(
            positions
                .iter()
                .zip(first.iter())
                .map(|(p, q)| Some(((p.0 - q.0).powi(2) + (p.1 - q.1).powi(2)).sqrt()))
                .collect(),
        );
        columns.push(vec![
            summary.capture_time_s,
            Some(summary.collisions.robot_robot as f64),
            Some(summary.collisions.robot_wall as f64),
            Some(summary.max_impact_speed_cm_s),
            Some(summary.hunter_energy_used_mean),
            Some(summary.robots.iter().map(|r| r.distance_cm).sum::<f64>()),
            Some(
                summary
                    .robots
                    .iter()
                    .map(|r| r.contact_impulse_n_s)
                    .sum::<f64>(),
            ),
        ]);
    }
    const NAMES: [(&str, f64); 7] = [
        ("capture_time_s", 0.1),
        ("contacts robot-robot", 1.0),
        ("contacts robot-wall", 1.0),
        ("max_impact_speed_cm_s", 0.5),
        ("hunter_energy_used_mean (budget)", 1e-4),
        ("distance_cm (all robots)", 1.0),
        ("contact_impulse_n_s (all robots)", 1e-3),
    ];
    let mut quantities: Vec<ConvergedQuantity> = NAMES
        .iter()
        .enumerate()
        .map(|(k, (name, floor))| ConvergedQuantity {
            name,
            values: columns.iter().map(|column| column[k]).collect(),
            floor: *floor,
        })
        .collect();
    // The robot whose final position moves most decides.
    let robots = position_moves.first().map_or(0, Vec::len);
    let worst = (0..robots).max_by(|&a, &b| {
        let last = |i: usize| position_moves.last().and_then(|m| m[i]).unwrap_or(0.0);
        last(a).total_cmp(&last(b))
    });
    if let Some(worst) = worst {
        // As a position: the final x, y distance from the world step's own,
        // so the finest step's value is how far it moved and the floor
        // (0.5 cm, a tenth of a paper robot's radius) decides.
        quantities.push(ConvergedQuantity {
            name: "final position, farthest robot (cm)",
            values: position_moves.iter().map(|m| m[worst]).collect(),
            floor: 0.5,
        });
    }
    Ok(ConvergenceReport {
        steps_s,
        quantities,
    })
}

/// Load `path` and run [`step_convergence`] on it.
pub fn step_convergence_of(
    path: &Path,
    seed: Option<u64>,
    algorithm: Option<Algorithm>,
    levels: usize,
) -> Result<ConvergenceReport> {
    step_convergence(&WorldSpec::load(path)?, seed, algorithm, levels)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_quantity_converges_within_its_share_or_floor() {
        let quantity = |values: Vec<Option<f64>>| ConvergedQuantity {
            name: "q",
            values,
            floor: 0.5,
        };
        assert!(quantity(vec![Some(9.5), Some(10.0)]).converged());
        assert!(!quantity(vec![Some(8.0), Some(10.0)]).converged());
        assert!(quantity(vec![Some(0.0), Some(0.4)]).converged());
        assert!(!quantity(vec![None, Some(1.0)]).converged());
        assert!(quantity(vec![None, None]).converged());
    }
}
