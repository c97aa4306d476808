//! `Simulation::do_step` computes the outputs once, at the end of the call, instead of after
//! every internal step (issue 14): they must be exactly those of the state the call ends in,
//! whatever happened in between. The reference is a fresh evaluation of the outputs at that
//! state: a copy of the simulation restored from the saved state (`restore_state` computes
//! every output from the state, the wheel forces and the assessment it restores).

use std::path::PathBuf;

use railwagon::model::simulation::{Parameters, Simulation, StepOutcome};

fn resources() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("resources")
}

#[test]
fn outputs_after_many_internal_steps_are_those_of_the_final_state() {
    // Grade 4 dissimilar at 40 m/s, the strip default and Hertz: 10 ms and 20 ms calls
    // (100 and 200 internal steps), the maxima and verdicts accumulated over them.
    for normal_contact in [3, 1] {
        let parameters = Parameters {
            speed: 40.0,
            grade: 4,
            rail_irregularity: 2,
            normal_contact,
            ..Parameters::default()
        };
        let mut s = Simulation::new(&parameters, &resources()).expect("simulation");
        for step in [0.01, 0.02, 0.01] {
            assert!(matches!(s.do_step(step), Ok(StepOutcome::Continue)));
            let mut saved = Vec::new();
            s.save_state(&mut saved);
            let mut fresh = s.clone();
            fresh.restore_state(&saved).expect("restore");
            // Debug prints every f64 so that it reads back to its bits.
            assert_eq!(
                format!("{:?}", s.outputs()),
                format!("{:?}", fresh.outputs()),
                "normal_contact {normal_contact}, t = {}",
                s.time()
            );
        }
        assert!(s.outputs().max_qp > 0.0 && s.outputs().x > 1.5);
    }
}
