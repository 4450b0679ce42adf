//! Print a run's mission events (debugging aid): `cargo run --release --example events -- WORLD SEED ALGORITHM`.
use std::path::Path;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let spec = corral::WorldSpec::load(Path::new(&args[1])).unwrap();
    let algorithm = match args.get(3).map(String::as_str) {
        Some("rigid") => corral::world::Algorithm::Rigid,
        _ => corral::world::Algorithm::Adaptive,
    };
    let mut sim = corral::Simulation::new(
        &spec,
        args.get(2).map(|s| s.parse().unwrap()),
        Some(algorithm),
    )
    .unwrap();
    loop {
        let done = sim.step();
        for e in sim.step_events().to_vec() {
            if e.kind != corral::mission::EventKind::MessageDropped {
                println!("{:7.2} {:16} {}", e.time_s, e.kind.name(), e.text);
            }
        }
        if done.is_some() {
            break;
        }
    }
    for i in 0..sim.robot_count() {
        let p = sim.stats(i).last_position_cm;
        println!(
            "robot {i} {} at ({:.1},{:.1})",
            sim.controller(i).role(),
            p.x,
            p.y
        );
    }
}
