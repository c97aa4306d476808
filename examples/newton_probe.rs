//! One accuracy-table case with a chosen `newton_mode`: prints the maxima the comparison of
//! tests/fast_mode_accuracy.rs uses, residuals per step and CPU time.
//! `cargo run --release --example newton_probe speed grade irregularity distance newton_mode [normal_contact] [mu_perturbation]`
//! `[mu_perturbation] [rail_lateral_stiffness] [curve_radius] [track_model]`
//! (`mu_perturbation` k: the friction coefficient 0.5 (1 + k eps), the accuracy table's noise floor with k = 4;
//! the last three as the FMU parameters of those names, default 0: a curve starts 10 m in with 0.1 m of cant
//! and 60-m transitions, as `wagon_bench`'s)
use std::path::PathBuf;

use railwagon::model::simulation::{Parameters, Simulation, StepOutcome};

#[path = "support/cpu_time.rs"]
mod cpu_time;
use cpu_time::thread_cpu_seconds;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let num = |i: usize, d: f64| a.get(i).and_then(|s| s.parse().ok()).unwrap_or(d);
    let (speed, grade, irr, distance, mode) = (
        num(1, 40.0),
        num(2, 4.0),
        num(3, 2.0),
        num(4, 200.0),
        num(5, 1.0),
    );
    let defaults = Parameters::default();
    let p = Parameters {
        speed,
        grade: grade as i32,
        rail_irregularity: irr as i32,
        newton_mode: mode as i32,
        normal_contact: num(6, defaults.normal_contact as f64) as i32,
        mu: defaults.mu * (1.0 + num(7, 0.0) * f64::EPSILON),
        rail_lateral_stiffness: num(8, 0.0),
        curve_radius: num(9, 0.0),
        curve_cant: if num(9, 0.0) != 0.0 { 0.1 } else { 0.0 },
        curve_start: if num(9, 0.0) != 0.0 {
            10.0
        } else {
            defaults.curve_start
        },
        transition_length: if num(9, 0.0) != 0.0 {
            60.0
        } else {
            defaults.transition_length
        },
        track_model: num(10, 0.0) as i32,
        ..defaults
    };
    let resources = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("resources");
    let mut sim = Simulation::new(&p, &resources).expect("simulation");
    let h = p.internal_step;
    let n = (distance / speed / h).round() as usize;
    let (mut peak, mut peak_at, mut peak_wheel) = (0.0f64, 0.0, 0);
    let c0 = thread_cpu_seconds();
    for _ in 0..n {
        match sim.do_step(h) {
            Ok(StepOutcome::Continue) => {}
            other => panic!("{other:?}"),
        }
        for (k, w) in sim.outputs().wheel.iter().flatten().enumerate() {
            if w.normal > peak {
                (peak, peak_at, peak_wheel) = (w.normal, sim.time(), k);
            }
        }
    }
    let cpu = thread_cpu_seconds() - c0;
    let o = sim.outputs();
    let v = sim.assessment().verdicts();
    let st = sim.stepper().statistics();
    let ver: Vec<String> = v
        .in_order()
        .iter()
        .map(|x| {
            if x.tripped {
                format!("{:.4}", x.first_time)
            } else {
                "-".into()
            }
        })
        .collect();
    // A fingerprint of the final state's bits: equal fingerprints, the same run bit for bit.
    let bits = sim
        .stepper()
        .q()
        .iter()
        .fold(0u64, |h, x| h.rotate_left(7) ^ x.to_bits());
    println!(
        "state fingerprint {bits:016x}, peak N bits {:016x}",
        peak.to_bits()
    );
    println!(
        "peak N at t = {peak_at:.4} s on wheel {peak_wheel} (wheelset {}, {})",
        peak_wheel / 2 + 1,
        if peak_wheel % 2 == 0 { "left" } else { "right" }
    );
    println!(
        "{speed} g{grade} i{irr} mode {mode}: qp {:.6} dp {:.6} sqp {:.6} N {:.4} az {:.6} ay {:.6} trips {} | res/step {:.4} us/step {:.1}",
        o.max_qp, o.max_unloading, o.max_sum_qp, peak, o.max_body_az, o.max_body_ay, ver.join(","),
        st.residual_evaluations as f64 / st.steps as f64, cpu / st.steps as f64 * 1e6
    );
    println!(
        "factorisations {} (switching {}), matrix evaluations {}, steps {}",
        st.factorisations, st.switching_updates, st.matrix_evaluations, st.steps
    );
}
