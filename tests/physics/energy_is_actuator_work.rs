//! Energy is the motors' work: kinetic energy plus the documented losses,
//! nothing while standing still, never decreasing without regeneration,
//! and given back by a regenerating motor.

use crate::common;

use common::{forward_speed, position, scripted_world, simulation};

/// Energy used in joules by robot 0.
fn joules(sim: &corral::Simulation) -> f64 {
    sim.energy_used(0) * sim.spec.file.energy.budget * sim.spec.file.energy.unit_j
}

#[test]
fn accelerating_to_speed_costs_kinetic_energy_plus_rolling_and_motor_losses() {
    for (rolling, efficiency, v) in [(0.0, 1.0, 20.0), (0.02, 0.8, 20.0), (0.05, 0.6, 30.0)] {
        let toml = scripted_world(
            "[[100.0, 500.0, 0.0]]",
            &format!("[{{ duration_s = 100.0, v_cm_s = {v}, omega_rad_s = 0.0 }}]"),
            &format!(
                "[hunters.model]\nmass_kg = 0.5\nrolling_resistance = {rolling}\ndrive_efficiency = {efficiency}\nmax_wheel_speed_cm_s = 40.0\n[energy]\nmeter = \"mechanical\""
            ),
        );
        let mut sim = simulation(&toml);
        let (x0, _) = position(&sim, 0);
        while forward_speed(&sim, 0) < v * 0.9999 {
            sim.step();
            assert!(sim.time_s() < 5.0, "never reached {v} cm/s");
        }
        let (x1, _) = position(&sim, 0);
        let speed_m_s = forward_speed(&sim, 0) / 100.0;
        let distance_m = (x1 - x0) / 100.0;
        let mass = 0.5;
        let kinetic = 0.5 * mass * speed_m_s * speed_m_s;
        let rolling_loss = rolling * mass * 9.81 * distance_m;
        let expected = (kinetic + rolling_loss) / efficiency;
        let used = joules(&sim);
        assert!(
            (used - expected).abs() / expected < 0.05,
            "rolling {rolling} efficiency {efficiency}: used {used} J, expected {expected} J"
        );
    }
}

#[test]
fn stationary_robot_uses_no_energy() {
    let toml = scripted_world(
        "[[100.0, 500.0, 0.0], [300.0, 500.0, 90.0]]",
        "[{ duration_s = 100.0, v_cm_s = 0.0, omega_rad_s = 0.0 }]",
        "",
    );
    let mut sim = simulation(&toml);
    sim.run_for(10.0);
    assert_eq!(sim.energy_used(0), 0.0);
    assert_eq!(sim.energy_used(1), 0.0);
}

#[test]
fn energy_never_decreases_during_a_patrol() {
    let toml = r#"
seed = 11
algorithm = "patrol"
[hunters]
count = 10
[targets]
count = 1
policy = "wander"
"#;
    let mut sim = simulation(toml);
    let mut previous = vec![0.0; sim.robot_count()];
    for _ in 0..(30.0 / sim.spec.dt_s()) as usize {
        sim.step();
        for (i, last) in previous.iter_mut().enumerate() {
            let now = sim.energy_used(i);
            assert!(now >= *last, "robot {i}: energy went from {last} to {now}");
            *last = now;
        }
    }
    assert!(
        previous.iter().all(|&e| e > 0.0),
        "every patrolling robot drew energy"
    );
}

#[test]
fn exhausted_robot_stops_driving_and_is_reported() {
    let toml = scripted_world(
        "[[100.0, 500.0, 0.0]]",
        "[{ duration_s = 100.0, v_cm_s = 30.0, omega_rad_s = 0.5 }]",
        "[energy]\nbudget = 0.2\n",
    );
    let mut sim = simulation(&toml);
    let outcome = sim.run_for(60.0);
    let exhausted_at = sim.stats(0).exhausted_at_s.expect("budget exhausted");
    assert!(exhausted_at < 60.0);
    assert_eq!(outcome, Some(corral::metrics::Outcome::Escaped));
    let summary = sim.summary(0.0);
    assert!(summary.robots[0].energy_exhausted_at_s.is_some());
    // Coasting with rolling resistance: the robot comes to rest and draws nothing more.
    // The step that crossed the budget is the last one charged (this budget
    // is tiny: one step at speed is about 2% of it).
    let used = sim.energy_used(0);
    assert!((1.0..1.03).contains(&used), "used {used}");
    sim.run_for(10.0);
    assert_eq!(sim.energy_used(0), used, "nothing drawn after exhaustion");
}

#[test]
fn rolling_resistance_on_a_circle_is_charged_per_wheel_once() {
    // 20 cm/s on a 40 cm circle (omega = 1 rad/s): the wheels, 8 cm apart,
    // roll at 16 and 24 cm/s, both forwards. At steady speed the motors make
    // up exactly each wheel's rolling resistance, c * m * g / 2 per wheel,
    // over its own distance: c * m * g * v per second in all. (Charging
    // forward motion and spin separately on top of each other added
    // c * m * g * omega * b / 2, 20% more here.)
    let (rolling, mass, efficiency) = (0.05, 0.5, 0.8);
    let toml = scripted_world(
        "[[500.0, 500.0, 0.0]]",
        "[{ duration_s = 100.0, v_cm_s = 20.0, omega_rad_s = 1.0 }]",
        &format!(
            "[hunters.model]\nmass_kg = {mass}\nrolling_resistance = {rolling}\ndrive_efficiency = {efficiency}\n[energy]\nbudget = 1.0e6\nmeter = \"mechanical\""
        ),
    );
    let mut sim = simulation(&toml);
    sim.run_for(3.0);
    let before = joules(&sim);
    sim.run_for(10.0);
    let used = joules(&sim) - before;
    let expected = rolling * mass * 9.81 * 0.20 * 10.0 / efficiency;
    assert!(
        (used - expected).abs() / expected < 0.05,
        "used {used} J over 10 s, per-wheel rolling resistance predicts {expected} J"
    );
}

/// The default motor's current at a wheel force of `force_n`, A.
fn current_a(force_n: f64) -> f64 {
    let model = corral::world::RobotModelFile::default();
    force_n * model.wheel_radius_cm / 100.0 / model.motor.torque_constant_n_m_per_a
}

#[test]
fn a_stalled_motor_pays_its_copper_losses() {
    // Pushing the right wall at full force: the wheels stand still and
    // both motors hold their traction limit, 1 N each.
    let toml = scripted_world(
        "[[985.0, 500.0, 0.0]]",
        "[{ duration_s = 9.0, v_cm_s = 30.0 }]",
        "[energy]\nbudget = 1.0e6",
    );
    let mut sim = simulation(&toml);
    sim.run_for(1.0);
    let before = joules(&sim);
    sim.run_for(7.0);
    let stalled_j = joules(&sim) - before;
    let model = corral::world::RobotModelFile::default();
    let force_n = model.max_drive_force_n;
    for i in 0..2 {
        assert_eq!(
            f64::from(sim.scene.robots[0].drive.last_step.force[i]) / 100.0,
            force_n
        );
    }
    let expected_j = 2.0 * current_a(force_n).powi(2) * model.motor.winding_resistance_ohm * 7.0;
    assert!(expected_j > 1.0, "a stall costs: {expected_j} J");
    assert!(
        (stalled_j - expected_j).abs() <= 0.01 * expected_j,
        "7 s stall charged {stalled_j} J, I^2 R t = {expected_j} J"
    );
    // The paper's mechanical meter charges the same stall nothing.
    let mut sim =
        simulation(&toml.replace("budget = 1.0e6", "budget = 1.0e6\nmeter = \"mechanical\""));
    sim.run_for(1.0);
    let before = joules(&sim);
    sim.run_for(7.0);
    assert!(joules(&sim) - before < 1e-6 * expected_j);
}

/// A robot cruising at `v_cm_s` against rolling resistance: energy over
/// 5 s of the cruise, with `meter`, at step `dt_s`.
fn cruise_joules(meter: &str, v_cm_s: f64, dt_s: f64) -> f64 {
    let toml = scripted_world(
        "[[100.0, 500.0, 0.0]]",
        &format!("[{{ duration_s = 20.0, v_cm_s = {v_cm_s} }}]"),
        &format!(
            "[hunters.model]\nrolling_resistance = 0.02\ndrive_efficiency = 1.0\n[energy]\nbudget = 1.0e6\nmeter = \"{meter}\""
        ),
    )
    .replace("max_time_s = 1000.0", &format!("max_time_s = 1000.0\nphysics_dt_s = {dt_s}"));
    let mut sim = simulation(&toml);
    sim.run_for(2.0);
    let before = joules(&sim);
    sim.run_for(5.0);
    joules(&sim) - before
}

#[test]
fn the_meters_are_exact_against_an_analytic_steady_push() {
    let model = corral::world::RobotModelFile::default();
    let (v_m_s, seconds) = (0.2, 5.0);
    let load_n = model.rolling_resistance * model.mass_kg * 9.81;
    let mechanical_j = load_n * v_m_s * seconds;
    // Each wheel carries half the load.
    let copper_j =
        2.0 * current_a(0.5 * load_n).powi(2) * model.motor.winding_resistance_ohm * seconds;
    for dt in [1.0 / 60.0, 1.0 / 240.0] {
        let charged = cruise_joules("mechanical", 20.0, dt);
        assert!(
            (charged - mechanical_j).abs() <= 1e-3 * mechanical_j,
            "dt {dt}: mechanical meter {charged} J against F v t = {mechanical_j} J"
        );
        let charged = cruise_joules("electrical", 20.0, dt);
        let expected = mechanical_j + copper_j;
        assert!(
            (charged - expected).abs() <= 1e-3 * expected,
            "dt {dt}: electrical meter {charged} J against F v t + I^2 R t = {expected} J"
        );
    }
}

/// Joules a 0 -> 20 cm/s -> 0 start-stop draws (no rolling resistance),
/// with regeneration at `efficiency` (or none), at step `dt_s`.
fn start_stop_joules(regeneration: Option<f64>, dt_s: f64) -> f64 {
    let motor = match regeneration {
        Some(efficiency) => format!(
            "motor.regenerative_braking = true\nmotor.regeneration_efficiency = {efficiency}\n"
        ),
        None => String::new(),
    };
    let toml = scripted_world(
        "[[100.0, 500.0, 0.0]]",
        "[{ duration_s = 1.0, v_cm_s = 20.0 }, { duration_s = 2.0, v_cm_s = 0.0 }]",
        &format!("[hunters.model]\nrolling_resistance = 0.0\n{motor}[energy]\nbudget = 1.0e6"),
    )
    .replace(
        "max_time_s = 1000.0",
        &format!("max_time_s = 1000.0\nphysics_dt_s = {dt_s}"),
    );
    let mut sim = simulation(&toml);
    sim.run_for(3.0);
    assert!(forward_speed(&sim, 0).abs() < 1e-3, "still moving");
    sim.energy_drawn_j(0)
}

#[test]
fn regenerative_braking_returns_the_kinetic_energy_times_its_efficiency() {
    // Accelerating and braking at the wheel-acceleration limit a: each
    // wheel pushes m a / 2 for v / a, twice. At efficiency 1 the kinetic
    // energy comes back whole and only the copper losses are paid.
    let model = corral::world::RobotModelFile::default();
    let (v_m_s, a_m_s2) = (0.2, model.max_wheel_accel_cm_s2 / 100.0);
    let force_n = 0.5 * model.mass_kg * a_m_s2;
    let copper_j = 2.0
        * current_a(force_n).powi(2)
        * model.motor.winding_resistance_ohm
        * (2.0 * v_m_s / a_m_s2);
    let kinetic_j = 0.5 * model.mass_kg * v_m_s * v_m_s;
    for dt in [1.0 / 60.0, 1.0 / 240.0] {
        let ideal = start_stop_joules(Some(1.0), dt);
        assert!(
            (ideal - copper_j).abs() <= 1e-3 * copper_j,
            "dt {dt}: {ideal} J with ideal regeneration, copper losses {copper_j} J"
        );
        // Without regeneration the kinetic energy is lost, and braking
        // still pays its copper losses.
        let without = start_stop_joules(None, dt);
        assert!(
            (without - (kinetic_j + copper_j)).abs() <= 1e-3 * (kinetic_j + copper_j),
            "dt {dt}: {without} J without regeneration, 1/2 m v^2 + copper = {} J",
            kinetic_j + copper_j
        );
        // At efficiency 0.5 the battery takes back half of what each motor
        // generates while its braking power exceeds its copper losses
        // (above u* = I^2 R / F), and pays the copper losses below u*.
        let eta = 0.5;
        let heat_w = current_a(force_n).powi(2) * model.motor.winding_resistance_ohm;
        let u_star = heat_w / force_n;
        let accelerating = (force_n * v_m_s * v_m_s / 2.0 + heat_w * v_m_s) / a_m_s2;
        let generated = (force_n * (v_m_s * v_m_s - u_star * u_star) / 2.0
            - heat_w * (v_m_s - u_star))
            / a_m_s2;
        let consumed = (heat_w * u_star - force_n * u_star * u_star / 2.0) / a_m_s2;
        let expected = 2.0 * (accelerating + consumed - eta * generated);
        let half = start_stop_joules(Some(eta), dt);
        assert!(
            (half - expected).abs() <= 1e-3 * expected,
            "dt {dt}: {half} J at efficiency {eta}, analytic {expected} J"
        );
    }
}

#[test]
fn the_log_keeps_energy_in_joules_whatever_the_budget() {
    // A 1e6 budget: the logged fraction resolves 2^-24 of it (6 mJ), less
    // than the whole start-stop costs; the joules are kept to 1 nJ.
    let toml = scripted_world(
        "[[100.0, 500.0, 0.0]]",
        "[{ duration_s = 1.0, v_cm_s = 20.0 }, { duration_s = 1.0, v_cm_s = 0.0 }]",
        "[energy]\nbudget = 1.0e6\nunit_j = 1.0",
    );
    let mut sim = simulation(&toml);
    let mut recorder = corral::logging::RunRecorder::to_memory(&sim).unwrap();
    for _ in 0..120 {
        sim.step_with(&mut recorder).unwrap();
    }
    let bytes = recorder.finish(&sim, false).unwrap().unwrap();
    let log = corral::logging::LogFile::from_bytes("energy", bytes);
    let (_, last) = log
        .robot_states()
        .unwrap()
        .into_iter()
        .rfind(|(_, s)| s.id == 0)
        .unwrap();
    let drawn_j = sim.energy_drawn_j(0);
    assert!(drawn_j > 1e-3, "{drawn_j} J");
    assert!(
        (last.energy_drawn_j - drawn_j).abs() <= 2f64.powi(-30),
        "logged {} J, drawn {drawn_j} J",
        last.energy_drawn_j
    );
    // The fraction alone could not have told this run from nothing.
    assert!((last.energy_used * 1.0e6 - drawn_j).abs() > 0.1 * drawn_j);
}
