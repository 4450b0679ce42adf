//! The closed-form grip of a robot nothing touches agrees with the grip joint
//! solved by rapier ([`GripPolicy::AlwaysInSolver`]): scripted drives follow
//! the same path, a push is still met inside the solver, and hunts show no
//! shift in capture time or energy over many seeds.

use std::path::Path;

use corral::experiments::wilcoxon_signed_rank_p;
use corral::physics::GripPolicy;
use corral::world::Algorithm;
use corral::{Simulation, WorldSpec};

/// Every robot's (x, y, heading) after every step of a scripted world.
fn scripted_path(world: &str, policy: GripPolicy) -> (Vec<Vec<[f32; 3]>>, usize) {
    let spec = WorldSpec::load(Path::new(world)).unwrap();
    let mut sim = Simulation::new(&spec, None, None).unwrap();
    sim.scene.grip_policy = policy;
    let steps = (spec.file.timing.max_time_s / spec.dt_s()).round() as usize;
    let mut path = Vec::with_capacity(steps);
    let mut solver_steps = 0;
    for _ in 0..steps {
        if sim.step().is_some() {
            break;
        }
        solver_steps += sim
            .scene
            .robots
            .iter()
            .filter(|r| r.grip_in_solver())
            .count();
        path.push(
            (0..sim.robot_count())
                .map(|i| {
                    let body = sim.scene.body(i);
                    let p = body.translation();
                    [p.x, p.y, body.rotation().angle()]
                })
                .collect(),
        );
    }
    (path, solver_steps)
}

#[test]
fn straight_drives_follow_the_solver_grip_path() {
    for world in [
        "worlds/golden/accelerate.toml",
        "worlds/golden/stop.toml",
        "worlds/golden/turn_at_limit.toml",
    ] {
        let (closed, solver_steps) = scripted_path(world, GripPolicy::InSolverWhenTouching);
        let (solver, _) = scripted_path(world, GripPolicy::AlwaysInSolver);
        // Nothing touches these robots, so the closed form did all the work.
        assert_eq!(
            solver_steps, 0,
            "{world}: a free robot's grip was in the solver"
        );
        assert_eq!(closed.len(), solver.len(), "{world}");
        let (mut worst_cm, mut worst_rad) = (0.0_f32, 0.0_f32);
        for (a, b) in closed.iter().zip(&solver) {
            for (p, q) in a.iter().zip(b) {
                worst_cm = worst_cm.max((p[0] - q[0]).hypot(p[1] - q[1]));
                let turn = (p[2] - q[2]).rem_euclid(std::f32::consts::TAU);
                worst_rad = worst_rad.max(turn.min(std::f32::consts::TAU - turn));
            }
        }
        assert!(
            worst_cm <= 1e-4 && worst_rad <= 1e-4,
            "{world}: closed-form grip is {worst_cm} cm and {worst_rad} rad off the solver's"
        );
    }
}

/// A robot's steady (speed, turn rate) after 10 s of a 20 cm/s, 0.5 rad/s
/// command, and its sideways speed.
fn steady_circle(policy: GripPolicy) -> (f32, f32, f32) {
    let spec = WorldSpec::load(Path::new("worlds/golden/circle.toml")).unwrap();
    let mut sim = Simulation::new(&spec, None, None).unwrap();
    sim.scene.grip_policy = policy;
    for _ in 0..600 {
        sim.step();
    }
    let body = sim.scene.body(0);
    let heading = body.rotation().angle();
    let sideways = body.linvel().dot(rapier2d::prelude::Vector::new(
        -heading.sin(),
        heading.cos(),
    ));
    (body.linvel().length(), body.angvel(), sideways)
}

#[test]
fn on_a_circle_the_closed_form_grip_holds_the_commanded_twist_at_least_as_well() {
    let (v_closed, omega_closed, side_closed) = steady_circle(GripPolicy::InSolverWhenTouching);
    let (v_solver, omega_solver, _) = steady_circle(GripPolicy::AlwaysInSolver);
    let off = |v: f32, omega: f32| ((v - 20.0).abs() / 20.0).max((omega - 0.5).abs() / 0.5);
    let (closed, solver) = (off(v_closed, omega_closed), off(v_solver, omega_solver));
    // The joint, solved in four substeps, lets the robot drift outwards a
    // little (0.2% here); the closed form turns the velocity with the body.
    assert!(
        closed <= 1e-4 && closed <= solver && side_closed.abs() < 1e-3,
        "closed form: v {v_closed}, omega {omega_closed}, sideways {side_closed} \
         (off by {closed}); solver: v {v_solver}, omega {omega_solver} (off by {solver})"
    );
}

#[test]
fn a_pushed_robot_has_its_grip_in_the_solver_and_slides_the_same() {
    for world in [
        "worlds/golden/push_below_grip.toml",
        "worlds/golden/push_above_grip.toml",
    ] {
        let (closed, solver_steps) = scripted_path(world, GripPolicy::InSolverWhenTouching);
        let (solver, _) = scripted_path(world, GripPolicy::AlwaysInSolver);
        assert!(
            solver_steps > 60,
            "{world}: the push never reached the solver"
        );
        let last = |path: &Vec<Vec<[f32; 3]>>| path.last().unwrap().clone();
        for (p, q) in last(&closed).iter().zip(&last(&solver)) {
            let off = (p[0] - q[0]).hypot(p[1] - q[1]);
            assert!(
                off < 0.01,
                "{world}: ends {off} cm from the solver-grip run"
            );
        }
    }
}

/// Capture time and energy per seed, for one algorithm and grip policy.
fn hunts(algorithm: Algorithm, policy: GripPolicy, seeds: std::ops::Range<u64>) -> Vec<(f64, f64)> {
    let spec = WorldSpec::load(Path::new("worlds/paper.toml")).unwrap();
    let seeds: Vec<u64> = seeds.collect();
    let run = |seed: &u64| {
        let mut sim = Simulation::new(&spec, Some(*seed), Some(algorithm)).unwrap();
        sim.scene.grip_policy = policy;
        let summary = sim.run_to_end(None);
        (summary.sim_time_s, summary.hunter_energy_used_mean)
    };
    let half = seeds.len() / 2;
    std::thread::scope(|scope| {
        let first = scope.spawn(|| seeds[..half].iter().map(run).collect::<Vec<_>>());
        let mut all: Vec<(f64, f64)> = seeds[half..].iter().map(run).collect();
        let mut front = first.join().unwrap();
        front.append(&mut all);
        front
    })
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    0.5 * (values[(n - 1) / 2] + values[n / 2])
}

#[test]
fn hunts_with_the_closed_form_grip_show_no_shift_over_160_seeds() {
    for algorithm in [Algorithm::Adaptive, Algorithm::Rigid] {
        let closed = hunts(algorithm, GripPolicy::InSolverWhenTouching, 1..161);
        let solver = hunts(algorithm, GripPolicy::AlwaysInSolver, 1..161);
        for (quantity, pick) in [
            (
                "capture time",
                (|r: &(f64, f64)| r.0) as fn(&(f64, f64)) -> f64,
            ),
            ("energy", |r: &(f64, f64)| r.1),
        ] {
            let a: Vec<f64> = closed.iter().map(pick).collect();
            let b: Vec<f64> = solver.iter().map(pick).collect();
            let differences: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x - y).collect();
            let p = wilcoxon_signed_rank_p(&differences).unwrap_or(1.0);
            let (ma, mb) = (median(a), median(b));
            println!(
                "{algorithm:?} {quantity}: median {ma:.4} (closed form) vs {mb:.4} (solver), Wilcoxon p = {p:.3}"
            );
            // Four paired tests: at p > 0.01 each, a shift shows in any one.
            assert!(
                p > 0.01,
                "{algorithm:?} {quantity}: median {ma} with the closed-form grip against {mb} in the solver (paired Wilcoxon p = {p})"
            );
        }
    }
}
