//! Runs one case and reports how it ends (a probe for integrator failures; docs/wagon.md).
//! `cargo run --release --example stall_probe -- speed grade irregularity k_r seconds [seed mu incl normal comm newton_mode]`

use std::path::PathBuf;

use railwagon::model::simulation::{Parameters, Simulation, StepOutcome};

fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().expect("number"))
        .collect();
    let get = |i: usize, d: f64| a.get(i).copied().unwrap_or(d);
    let parameters = Parameters {
        speed: get(0, 40.0),
        grade: get(1, 1.0) as i32,
        rail_irregularity: get(2, 2.0) as i32,
        rail_lateral_stiffness: get(3, 0.0),
        seed: get(5, 1.0) as i32,
        mu: get(6, 0.5),
        normal_contact: get(8, 1.0) as i32,
        newton_mode: get(10, f64::from(Parameters::default().newton_mode)) as i32,
        ..Parameters::default()
    };
    let seconds = get(4, 2.0);
    let comm = get(9, 0.001);
    let resources = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("resources");
    let mut sim = Simulation::new(&parameters, &resources).expect("simulation");
    let n = (seconds / comm).round() as usize;
    for _ in 0..n {
        match sim.do_step(comm) {
            Ok(StepOutcome::Continue) => {}
            Ok(StepOutcome::Terminated {
                last_good_time,
                reason,
            }) => {
                println!("TERMINATED at {last_good_time}: {reason}");
                return;
            }
            Err(e) => {
                println!("FAIL at t = {}: {e}", sim.time());
                return;
            }
        }
    }
    let st = sim.stepper().statistics();
    println!(
        "OK t = {} halvings {} steps {}",
        sim.time(),
        st.halvings,
        st.steps
    );
}
