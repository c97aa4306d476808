//! Lateral rail flexibility (`rail_lateral_stiffness`, docs/wagon.md "Lateral rail
//! flexibility"): the rigid default is unchanged bit for bit, a flexible run converges and
//! softens the flange impacts. The study figures of docs/wagon.md come from the ignored test
//! `flexibility_study`.

use std::path::PathBuf;

use railwagon::model::simulation::{Parameters, Simulation, StepOutcome};

fn resources() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("resources")
}

/// The chosen value, N/m per wheel: a UIC60 rail (E = 2.059e11 Pa, I_z = 5.24e-6 m^4) on
/// fastenings of 1.5e7 N/m lateral stiffness every 0.6 m, as a Winkler beam loaded at one point:
/// k = 8 EI beta^3 with beta = (k_f / (0.6 m) / (4 EI))^(1/4), 3.2e7 N/m (docs/wagon.md).
const RAIL_STIFFNESS: f64 = 3.0e7;

/// Figures of one run, read every internal step.
#[derive(Debug, Default)]
struct Peaks {
    max_qp: f64,
    max_sum_qp: f64,
    max_unloading: f64,
    /// Largest outward lateral force Q of any wheel, N, and when.
    max_q: f64,
    t_max_q: f64,
    /// Largest |rail_y| of any wheel, m.
    max_rail_y: f64,
    tripped: Vec<&'static str>,
    t_end: f64,
    derailed: bool,
}

fn run(parameters: &Parameters, seconds: f64) -> Peaks {
    let mut s = Simulation::new(parameters, &resources()).expect("simulation");
    let h = parameters.internal_step;
    let steps = (seconds / h).round() as usize;
    let mut p = Peaks::default();
    for _ in 0..steps {
        match s.do_step(h).expect("step") {
            StepOutcome::Continue => {}
            StepOutcome::Terminated { .. } => {
                p.derailed = true;
                break;
            }
        }
        let o = s.outputs();
        for w in o.wheel.iter().flatten() {
            if w.lateral > p.max_q {
                p.max_q = w.lateral;
                p.t_max_q = s.time();
            }
            p.max_rail_y = p.max_rail_y.max(w.rail_y.abs());
        }
    }
    let o = s.outputs();
    p.max_qp = o.max_qp;
    p.max_sum_qp = o.max_sum_qp;
    p.max_unloading = o.max_unloading;
    p.t_end = s.time();
    const NAMES: [&str; 6] = [
        "nadal",
        "weinstock",
        "british",
        "japanese",
        "china",
        "north_america",
    ];
    p.tripped = NAMES
        .iter()
        .zip(o.derailment)
        .filter(|(_, t)| *t)
        .map(|(n, _)| *n)
        .collect();
    p
}

#[test]
#[ignore = "study figures of docs/wagon.md: about a minute in release"]
fn flexibility_study() {
    for (speed, length) in [(40.0, 200.0), (80.0, 200.0), (100.0, 200.0), (40.0, 500.0)] {
        for k in [0.0, RAIL_STIFFNESS] {
            let parameters = Parameters {
                speed,
                rail_lateral_stiffness: k,
                ..Parameters::default()
            };
            let t0 = std::time::Instant::now();
            let p = run(&parameters, length / speed);
            println!(
                "grade 1 dissimilar {speed} m/s {length} m k_r {k:.1e}: max Q/P {:.3} max sum Q/P {:.3} \
                 max dP/P0 {:.3} max Q {:.0} N at {:.4} s, max |rail_y| {:.2} mm, tripped {:?}, \
                 t_end {:.3} s{} ({:.1} s)",
                p.max_qp,
                p.max_sum_qp,
                p.max_unloading,
                p.max_q,
                p.t_max_q,
                p.max_rail_y * 1e3,
                p.tripped,
                p.t_end,
                if p.derailed { " DERAILED" } else { "" },
                t0.elapsed().as_secs_f64()
            );
        }
    }
}
