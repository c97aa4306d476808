//! A saved state restored into a simulation that has already run on (what
//! fmi2DeSerializeFMUstate does when the instance holds the same parameters, instead of
//! building a new one: issue 16) continues bit for bit as the saved run does. This is the
//! condition `Model::restores_whole_state` states for RailWagon: `save_state` holds
//! everything that changes after the build.

mod common;
use common::state_hash;

use std::path::PathBuf;

use railwagon::model::simulation::{Parameters, Simulation, NEWTON_RAIL_HEADS, TRACK_LUMPED};

fn resources() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("resources")
}

fn continues_bit_for_bit_after_restoring_into_a_later_state(parameters: Parameters) {
    let mut s = Simulation::new(&parameters, &resources()).expect("simulation");
    s.do_step(0.05).unwrap();
    let mut saved = Vec::new();
    s.save_state(&mut saved);
    let mut reference = s.clone();
    reference.do_step(0.05).unwrap();
    // Run on well past the saved time, then restore into this later simulation.
    s.do_step(0.1).unwrap();
    s.restore_state(&saved).expect("restore");
    s.do_step(0.05).unwrap();
    assert_eq!(state_hash(&s), state_hash(&reference));
    assert_eq!(s.outputs(), reference.outputs());
    let (mut a, mut b) = (Vec::new(), Vec::new());
    s.assessment().save(&mut a);
    reference.assessment().save(&mut b);
    assert_eq!(
        a.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
        b.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    );
}

#[test]
fn rigid_track_default() {
    continues_bit_for_bit_after_restoring_into_a_later_state(Parameters::default());
}

#[test]
fn flexible_rail_and_coherent_track() {
    continues_bit_for_bit_after_restoring_into_a_later_state(Parameters {
        rail_lateral_stiffness: 3e7,
        rail_irregularity: 3,
        speed: 60.0,
        ..Parameters::default()
    });
}

#[test]
fn flexible_rail_with_its_rail_heads_as_newton_unknowns() {
    // newton_mode 7: the rail heads are coordinates of the 56-DOF stepper, and the damper's
    // history is the accepted state's (restored from the stepper, not from the wheel forces).
    continues_bit_for_bit_after_restoring_into_a_later_state(Parameters {
        rail_lateral_stiffness: 3e7,
        rail_irregularity: 3,
        speed: 60.0,
        newton_mode: NEWTON_RAIL_HEADS,
        ..Parameters::default()
    });
}

#[test]
fn track_that_gives() {
    // On the test thread's own 2 MiB of stack: the 80-DOF stepper keeps its matrices on the
    // heap (newmark.rs).
    continues_bit_for_bit_after_restoring_into_a_later_state(Parameters {
        track_model: TRACK_LUMPED,
        ..Parameters::default()
    });
}
