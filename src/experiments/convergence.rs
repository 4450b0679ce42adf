//! Step convergence: a world run at dt, dt/2, dt/4... and how far each summary quantity moves.

use std::path::Path;

use crate::Simulation;
use crate::error::Result;
use crate::world::{Algorithm, WorldSpec};

/// How far a quantity may move between the world's step and the finest
/// step for the world's step to count as converged: this share of the
/// finest value (the targets: impacts within 10%).
pub const CONVERGED_RELATIVE: f64 = 0.10;

/// One summary quantity at every step tried.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvergedQuantity {
    /// What was measured.
    pub name: String,
    /// The value at each step, coarsest (the world's own) first; `None`
    /// where the run has none (no capture).
    pub values: Vec<Option<f64>>,
    /// The smallest value this quantity resolves: well below any value
    /// worth judging. A quantity whose finest value is below its floor is
    /// not judged at all (a 0.5 cm tolerance on a 0.45 cm slide said
    /// nothing), and a change below the floor is no change.
    pub floor: f64,
}

/// How one quantity fared at the world's step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Judgement {
    /// Within [`CONVERGED_RELATIVE`] of the finest step's value.
    Converged,
    /// Farther than that, or present at one step and absent at the other.
    NotConverged,
    /// Absent at every step, or smaller than its floor at the finest: too
    /// small to judge.
    Unjudged,
}

impl ConvergedQuantity {
    /// The value at the world's own step and at the finest step (`None`
    /// where that run has none).
    pub fn ends(&self) -> (Option<f64>, Option<f64>) {
        (
            self.values.first().copied().flatten(),
            self.values.last().copied().flatten(),
        )
    }

    /// The world's step against the finest, relative to the finest value.
    pub fn judgement(&self) -> Judgement {
        match self.ends() {
            (None, None) => Judgement::Unjudged,
            (Some(_), None) | (None, Some(_)) => Judgement::NotConverged,
            (Some(coarse), Some(fine)) => {
                if fine.abs() < self.floor && coarse.abs() < self.floor {
                    Judgement::Unjudged
                } else if (coarse - fine).abs() <= (CONVERGED_RELATIVE * fine.abs()).max(self.floor)
                {
                    Judgement::Converged
                } else {
                    Judgement::NotConverged
                }
            }
        }
    }

    /// Whether the world's step is within [`CONVERGED_RELATIVE`] of the
    /// finest (false for a quantity too small to judge).
    pub fn converged(&self) -> bool {
        self.judgement() == Judgement::Converged
    }

    /// The convergence order the three finest steps show, `log2` of how
    /// much the change shrinks per halving: `Some(Ok(p))`, `Some(Err(()))`
    /// when the changes swap sign (not monotone), `None` with fewer than
    /// three values or changes below the floor.
    pub fn observed_order(&self) -> Option<std::result::Result<f64, ()>> {
        let n = self.values.len();
        if n < 3 {
            return None;
        }
        let values: Vec<f64> = self.values.iter().copied().collect::<Option<_>>()?;
        // Every change from one step to the next, where it is measurable,
        // must go the same way: 0.407, 0.422, 0.474, 0.447, 0.434 does not.
        let changes: Vec<f64> = values
            .windows(2)
            .map(|w| w[0] - w[1])
            .filter(|change| change.abs() >= self.floor)
            .collect();
        if changes.windows(2).any(|w| w[0] * w[1] < 0.0) {
            return Some(Err(()));
        }
        let coarse_change = values[n - 3] - values[n - 2];
        let fine_change = values[n - 2] - values[n - 1];
        if coarse_change.abs() < self.floor || fine_change.abs() < self.floor {
            return None;
        }
        Some(Ok((coarse_change / fine_change).log2()))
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
    /// Whether every quantity that can be judged is converged at the
    /// world's own step.
    pub fn converged(&self) -> bool {
        self.quantities
            .iter()
            .all(|q| q.judgement() != Judgement::NotConverged)
    }

    /// The table `corral converge` prints.
    pub fn to_text(&self) -> String {
        let mut text = format!("{:<40}", "quantity");
        for dt in &self.steps_s {
            text += &format!(" {:>12}", format!("dt 1/{:.0}", 1.0 / dt));
        }
        text += &format!(" {:>9} {:>13}  converged\n", "moved", "order");
        for quantity in &self.quantities {
            text += &format!("{:<40}", quantity.name);
            for value in &quantity.values {
                text += &match value {
                    Some(v) => format!(" {v:>12.4}"),
                    None => format!(" {:>12}", "none"),
                };
            }
            // The world's step against the finest, signed, as a share of
            // the finest value where it is large enough.
            let moved = match quantity.ends() {
                (Some(coarse), Some(fine)) if fine.abs() >= quantity.floor => {
                    format!("{:+.1}%", 100.0 * (coarse - fine) / fine.abs())
                }
                (Some(coarse), Some(fine)) => format!("{:+.4}", coarse - fine),
                (None, None) => "0".to_owned(),
                _ => "-".to_owned(),
            };
            let order = match quantity.observed_order() {
                Some(Ok(p)) => format!("{p:.2}"),
                Some(Err(())) => "not monotone".to_owned(),
                None => "-".to_owned(),
            };
            let verdict = match quantity.judgement() {
                Judgement::Converged => "yes".to_owned(),
                Judgement::NotConverged => "no".to_owned(),
                Judgement::Unjudged if quantity.values.iter().all(Option::is_none) => {
                    "none at any step".to_owned()
                }
                Judgement::Unjudged => format!("too small to judge (floor {})", quantity.floor),
            };
            text += &format!(" {moved:>9} {order:>13}  {verdict}\n");
        }
        let dt = self.steps_s.first().copied().unwrap_or(0.0);
        text += &if self.converged() {
            format!(
                "the world's step (1/{:.0} s) is converged: every quantity large enough to judge is within {:.0}% of its value at 1/{:.0} s\n",
                1.0 / dt,
                CONVERGED_RELATIVE * 100.0,
                1.0 / self.steps_s.last().copied().unwrap_or(dt)
            )
        } else {
            format!(
                "the world's step (1/{:.0} s) is not converged: the quantities marked no move by more than {:.0}% at smaller steps\n",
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
    let mut displacements: Vec<Vec<f64>> = Vec::new();
    for level in 0..levels.max(2) {
        let spec = with_step_divided(spec, f64::from(1u32 << level))?;
        let mut sim = Simulation::new(&spec, seed, algorithm)?;
        let starts: Vec<(f64, f64)> = (0..sim.robot_count())
            .map(|i| {
                let p = sim.scene.body(i).translation();
                (f64::from(p.x), f64::from(p.y))
            })
            .collect();
        let summary = sim.run_to_end(None);
        steps_s.push(spec.dt_s());
        displacements.push(
            starts
                .iter()
                .enumerate()
                .map(|(i, start)| {
                    let p = sim.scene.body(i).translation();
                    (f64::from(p.x) - start.0).hypot(f64::from(p.y) - start.1)
                })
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
    // Floors: what each quantity resolves, far below what is worth judging.
    const NAMES: [(&str, f64); 7] = [
        ("capture_time_s", 0.01),
        ("contacts robot-robot", 0.5),
        ("contacts robot-wall", 0.5),
        ("max_impact_speed_cm_s", 0.01),
        ("hunter_energy_used_mean (budget)", 1e-7),
        ("distance_cm (all robots)", 0.01),
        ("contact_impulse_n_s (all robots)", 1e-5),
    ];
    let mut quantities: Vec<ConvergedQuantity> = NAMES
        .iter()
        .enumerate()
        .map(|(k, (name, floor))| ConvergedQuantity {
            name: (*name).to_owned(),
            values: columns.iter().map(|column| column[k]).collect(),
            floor: *floor,
        })
        .collect();
    // Where each robot ended, as its displacement from its start: the
    // robot whose displacement changes most with the step, relative to
    // it, decides (a struck target's 0.4 cm slide, not the hunter's 10 cm).
    const POSITION_FLOOR_CM: f64 = 0.001;
    let robots = displacements.first().map_or(0, Vec::len);
    let relative_change = |i: usize| {
        let coarse = displacements.first().map_or(0.0, |d| d[i]);
        let fine = displacements.last().map_or(0.0, |d| d[i]);
        if fine.abs().max(coarse.abs()) < POSITION_FLOOR_CM {
            0.0
        } else {
            (coarse - fine).abs() / fine.abs().max(POSITION_FLOOR_CM)
        }
    };
    if let Some(worst) =
        (0..robots).max_by(|&a, &b| relative_change(a).total_cmp(&relative_change(b)))
    {
        quantities.push(ConvergedQuantity {
            name: format!("final displacement, robot {worst} (cm)"),
            values: displacements.iter().map(|d| Some(d[worst])).collect(),
            floor: POSITION_FLOOR_CM,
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
    fn a_quantity_is_judged_relative_to_itself_and_not_below_its_floor() {
        let quantity = |values: Vec<Option<f64>>, floor: f64| ConvergedQuantity {
            name: "q".to_owned(),
            values,
            floor,
        };
        assert!(quantity(vec![Some(9.5), Some(10.0)], 0.01).converged());
        assert!(!quantity(vec![Some(8.0), Some(10.0)], 0.01).converged());
        // The side strike's slide: 0.488 cm at 1/60 against 1.060 at 1/960.
        assert_eq!(
            quantity(vec![Some(0.488), Some(1.060)], 0.001).judgement(),
            Judgement::NotConverged
        );
        // Below its floor at every step: not judged, either way.
        assert_eq!(
            quantity(vec![Some(0.0004), Some(0.0009)], 0.001).judgement(),
            Judgement::Unjudged
        );
        assert_eq!(
            quantity(vec![None, None], 0.1).judgement(),
            Judgement::Unjudged
        );
        assert!(!quantity(vec![None, Some(1.0)], 0.1).converged());
    }

    #[test]
    fn the_observed_order_is_how_fast_changes_shrink_per_halving() {
        let quantity = |values: Vec<f64>| ConvergedQuantity {
            name: "q".to_owned(),
            values: values.into_iter().map(Some).collect(),
            floor: 1e-6,
        };
        // First order: the change halves with the step.
        let order = quantity(vec![1.4, 1.2, 1.1])
            .observed_order()
            .unwrap()
            .unwrap();
        assert!((order - 1.0).abs() < 1e-9, "{order}");
        let order = quantity(vec![2.0, 1.25, 1.0625])
            .observed_order()
            .unwrap()
            .unwrap();
        assert!((order - 2.0).abs() < 1e-9, "{order}");
        assert_eq!(
            quantity(vec![0.4, 0.47, 0.45]).observed_order(),
            Some(Err(()))
        );
        // The golden slide: monotone over its finest three steps, not over all.
        assert_eq!(
            quantity(vec![0.407, 0.422, 0.474, 0.447, 0.434]).observed_order(),
            Some(Err(()))
        );
        assert_eq!(quantity(vec![1.0, 1.0]).observed_order(), None);
    }
}
