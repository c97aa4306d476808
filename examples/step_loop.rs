//! The step loop alone, for profilers (`perf record -g target/release/examples/step_loop 4`):
//! grade 4, dissimilar, 40 m/s, h = 1e-4 s, as `wagon_bench`, without its part timings, so a
//! profile shows where the internal steps spend their time. Prints the CPU time per step.
//!
//! `cargo run --release --example step_loop [seconds] [creep_model] [rail_lateral_stiffness]
//! [normal_contact] [newton_mode]` (the last two default to the FMU's defaults).

use std::path::PathBuf;

use railwagon::model::simulation::{Parameters, Simulation, StepOutcome};

#[path = "support/cpu_time.rs"]
mod cpu_time;
use cpu_time::thread_cpu_seconds;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let seconds: f64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(4.0);
    let defaults = Parameters::default();
    let creep_model: i32 = args
        .get(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(defaults.creep_model);
    let rail_lateral_stiffness: f64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(0.0);
    let normal_contact: i32 = args
        .get(4)
        .and_then(|s| s.parse().ok())
        .unwrap_or(defaults.normal_contact);
    let newton_mode: i32 = args
        .get(5)
        .and_then(|s| s.parse().ok())
        .unwrap_or(defaults.newton_mode);
    let resources = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("resources");
    let parameters = Parameters {
        speed: 40.0,
        grade: 4,
        rail_irregularity: 2,
        creep_model,
        rail_lateral_stiffness,
        normal_contact,
        newton_mode,
        ..defaults
    };
    let mut sim = Simulation::new(&parameters, &resources).expect("simulation");
    let cpu0 = thread_cpu_seconds();
    for _ in 0..(seconds / 0.01).round() as usize {
        if !matches!(sim.do_step(0.01), Ok(StepOutcome::Continue)) {
            break;
        }
    }
    let cpu = thread_cpu_seconds() - cpu0;
    let steps = sim.stepper().statistics().steps.max(1);
    println!(
        "step loop: creep_model {creep_model}, rail_lateral_stiffness {rail_lateral_stiffness:.1e} N/m, \
         normal_contact {normal_contact}, newton_mode {newton_mode}: \
         {:.2} us per internal step ({steps} steps, {:.2}x real time per CPU second)",
        cpu / steps as f64 * 1e6,
        sim.time() / cpu
    );
    let (kept, scanned) = sim.wagon().minima_window_counts();
    if kept + scanned > 0 {
        println!(
            "held minima kept in {kept} of {} Hertz contact calls ({:.1} %)",
            kept + scanned,
            100.0 * kept as f64 / (kept + scanned) as f64
        );
    }
    let (kept, rechecked, walked) = sim.wagon().strip_window_counts();
    if kept + walked > 0 {
        println!(
            "strip windows kept in {kept} of {} strip contact calls ({:.1} %; {rechecked} with near tests recomputed)",
            kept + walked,
            100.0 * kept as f64 / (kept + walked) as f64
        );
    }
}
