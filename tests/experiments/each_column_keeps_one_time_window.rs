//! Under `captured_target = "keeps_escaping"` a run goes on after the
//! capture to watch containment. Every column of a trial row counts up to
//! the capture, as energy always did: contacts, their split and the fastest
//! impact are those of the same seed with targets that stop (the hunt up to
//! the capture is the same run). The hold after it has columns of its own.
//! Before, contacts counted the hold too: 22.7 against 8.8 per run.

use std::path::Path;

use corral::WorldSpec;
use corral::experiments::{TrialSpec, run_trial};
use corral::world::{Algorithm, CapturedTarget};

#[test]
fn a_trial_row_counts_up_to_the_capture_and_the_hold_apart() {
    let stops = WorldSpec::load(Path::new("worlds/paper.toml")).unwrap();
    let mut keeps = stops.clone();
    keeps.file.capture.captured_target = CapturedTarget::KeepsEscaping;
    let mut hold_contacts = 0;
    for algorithm in [Algorithm::Adaptive, Algorithm::Rigid] {
        let mut captured = 0;
        for seed in 1..=6 {
            let trial = TrialSpec { algorithm, seed };
            let plain = run_trial(&stops, trial).unwrap();
            let watched = run_trial(&keeps, trial).unwrap();
            let at = format!("{algorithm:?} seed {seed}");
            assert_eq!(watched.capture_time_s, plain.capture_time_s, "{at}");
            if plain.capture_time_s.is_none() {
                // A miss: no capture, so no hold to keep apart.
                continue;
            }
            captured += 1;
            assert!(
                watched.sim_time_s > plain.sim_time_s,
                "{at}: the hold was watched"
            );
            assert_eq!(
                watched.energy_used.to_bits(),
                plain.energy_used.to_bits(),
                "{at}"
            );
            assert_eq!(
                (
                    watched.collisions_robot_robot,
                    watched.collisions_robot_wall,
                    watched.collisions_robot_obstacle,
                    watched.collisions_hunter_hunter,
                    watched.collisions_hunter_target,
                    watched.collisions_target_target,
                ),
                (
                    plain.collisions_robot_robot,
                    plain.collisions_robot_wall,
                    plain.collisions_robot_obstacle,
                    plain.collisions_hunter_hunter,
                    plain.collisions_hunter_target,
                    plain.collisions_target_target,
                ),
                "{at}"
            );
            assert_eq!(
                watched.max_impact_speed_cm_s.to_bits(),
                plain.max_impact_speed_cm_s.to_bits(),
                "{at}"
            );
            assert_eq!(
                (plain.hold_contacts, plain.hold_energy_used),
                (None, None),
                "{at}"
            );
            let energy = watched.hold_energy_used.expect("the hold's energy");
            assert!(energy > 0.0, "{at}: holding the ring costs energy");
            hold_contacts += watched.hold_contacts.expect("the hold's contacts");
        }
        assert!(
            captured >= 5,
            "{algorithm:?} captured {captured} of 6 seeds"
        );
    }
    assert!(hold_contacts > 0, "hunters pressing the target touch it");
}
