//! The bits of a run on the track that gives (`track_model` = 1, the 80-DOF stepper), pinned:
//! the same with the stepper's 80 x 80 matrices on the stack (before issue 16) and on the heap
//! (src/model/newmark.rs), so that move, and any later change of storage, is bit for bit. A
//! change of the physics changes them: re-record them then (both storages gave these bits on
//! the physics of fd1bc16, after the suspension links' reaction fix).

mod common;
use common::state_hash;

use std::path::PathBuf;

use railwagon::model::simulation::{
    Parameters, Simulation, CREEP_FASTSIM, NEWTON_REFERENCE, NORMAL_HERTZ, TRACK_LUMPED,
};

#[test]
fn lumped_track_bits_are_those_recorded_with_the_matrices_on_the_stack() {
    // On the test thread's own 2 MiB of stack (scripts/test no longer enlarges it). The bits
    // were recorded with Hertz at the deepest point (`normal_contact` = 1), the default normal
    // contact until issue 11 made the strip contact the default: storage does not depend on
    // the contact law, and Hertz keeps its bits. Likewise with the reference Newton iteration
    // (`newton_mode` = 2), the only one until issue 14 made the fast one the default, and with
    // FASTSIM per patch (`creep_model` = 1), the default until session 9.
    let parameters = Parameters {
        track_model: TRACK_LUMPED,
        normal_contact: NORMAL_HERTZ,
        newton_mode: NEWTON_REFERENCE,
        creep_model: CREEP_FASTSIM,
        ..Parameters::default()
    };
    let resources = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("resources");
    let mut s = Simulation::new(&parameters, &resources).expect("simulation");
    for _ in 0..5 {
        s.do_step(0.02).unwrap();
    }
    let wheel = s.outputs().wheel[0][0].normal;
    println!(
        "state {:#018x}, N {:#018x}",
        state_hash(&s),
        wheel.to_bits()
    );
    assert_eq!(state_hash(&s), PINNED_STATE, "q, v bits");
    assert_eq!(
        wheel.to_bits(),
        PINNED_NORMAL,
        "wheelset 1 left normal force bits"
    );
}

// Re-recorded for the suspension links' reaction at B's mount (issue 13, commit b90a592),
// which the first recording (a11812c's branch) did not have: the same program printed these
// bits both at 3d4dca3 (the fix, matrices still on the stack) and on the heap after the merge,
// so the move stays bit for bit.
const PINNED_STATE: u64 = 0xfd0d_ebb3_7ead_1225;
const PINNED_NORMAL: u64 = 0x40e0_0ddb_d91c_bbbd;
