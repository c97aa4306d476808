//! The track that gives (`track_model` = 1, src/model/track_support.rs, docs/wagon.md "A track
//! that gives"): the rigid default is unchanged bit for bit, the lumped track runs, presses its
//! rail heads down by the static wheel load over its stiffness, saves and restores exactly,
//! and is refused together with the massless lateral rail spring. The study figures of
//! docs/wagon.md come from the ignored test `track_study`.

mod common;
use common::state_hash;

use std::path::PathBuf;

use railwagon::model::simulation::{
    Parameters, Simulation, StepOutcome, TRACK_LUMPED, TRACK_RIGID,
};
use railwagon::model::track_support::TrackSupport;

fn resources() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("resources")
}

#[test]
fn rigid_track_model_is_the_rigid_model_bit_for_bit() {
    // The same program and expected bits as
    // tests/rail_flexibility.rs::zero_rail_stiffness_is_the_rigid_model_bit_for_bit: the
    // rigid model before the track option existed. The bits are those of the rad/m reading of
    // eq. 7 (spectrum_unit = 2), the default track when they were recorded (issue 10 made
    // cycles per metre the default), as in that test; re-recorded with it when the links took
    // each reaction at B's mount (wagon.rs `apply`, issue 13). Recorded with Hertz at the
    // deepest point (`normal_contact` = 1, the default until issue 11) and with the reference
    // Newton iteration (`newton_mode` = 2, the only one until issue 14), as in that test.
    let parameters = Parameters {
        track_model: TRACK_RIGID,
        spectrum_unit: 2,
        normal_contact: railwagon::model::simulation::NORMAL_HERTZ,
        newton_mode: railwagon::model::simulation::NEWTON_REFERENCE,
        // FASTSIM per patch, whose bits these are (the default until session 9).
        creep_model: railwagon::model::simulation::CREEP_FASTSIM,
        ..Parameters::default()
    };
    assert_eq!(
        Parameters::default().track_model,
        TRACK_RIGID,
        "rigid is the default"
    );
    let mut s = Simulation::new(&parameters, &resources()).expect("simulation");
    assert!(s.stepper().track_support().is_none());
    assert_eq!(s.do_step(0.7), Ok(StepOutcome::Continue));
    let o = s.outputs();
    assert_eq!(state_hash(&s), 0x0647_3e07_5562_287a, "q, v bits");
    assert_eq!(o.wheel[0][0].normal.to_bits(), 0x40df_9d45_4787_4588);
    assert_eq!(o.max_qp.to_bits(), 0x3f85_5fa1_8d31_e104);
    assert!(o
        .wheel
        .iter()
        .flatten()
        .all(|w| w.rail_z == 0.0 && w.rail_y == 0.0));
}

#[test]
fn lumped_track_presses_the_rails_down_and_restores_exactly() {
    let parameters = Parameters {
        track_model: TRACK_LUMPED,
        ..Parameters::default()
    };
    let mut s = Simulation::new(&parameters, &resources()).expect("simulation");
    let k = s
        .stepper()
        .track_support()
        .expect("lumped")
        .vertical
        .stiffness();
    let p0 = s.wagon().static_wheel_load();
    // At rest on level rails every rail head is down by P0 / k (pad and ballast in series).
    for w in s.outputs().wheel.iter().flatten() {
        assert!(
            (w.rail_z + w.vertical / k).abs() < 1e-12,
            "{} vs {}",
            w.rail_z,
            -w.vertical / k
        );
        assert!((w.rail_z + p0 / k).abs() < 1e-3 * p0 / k);
    }
    assert_eq!(s.do_step(0.2), Ok(StepOutcome::Continue));
    let mut saved = Vec::new();
    s.save_state(&mut saved);
    let mut copy = s.clone();
    assert_eq!(s.do_step(0.1), Ok(StepOutcome::Continue));
    copy.restore_state(&saved).expect("restore");
    assert_eq!(copy.do_step(0.1), Ok(StepOutcome::Continue));
    assert_eq!(state_hash(&s), state_hash(&copy));
    assert_eq!(s.outputs(), copy.outputs());
    // Running on grade 1 the rail heads move about the static drop, laterally too.
    let o = s.outputs();
    assert!(o
        .wheel
        .iter()
        .flatten()
        .all(|w| w.rail_z < 0.0 && w.rail_z.is_finite()));
    assert!(o.wheel.iter().flatten().any(|w| w.rail_y != 0.0));
}

#[test]
fn lumped_track_with_a_lateral_rail_spring_is_refused_by_name() {
    let parameters = Parameters {
        track_model: TRACK_LUMPED,
        rail_lateral_stiffness: 3e7,
        ..Parameters::default()
    };
    let e = Simulation::new(&parameters, &resources())
        .unwrap_err()
        .to_string();
    assert!(e.contains("rail_lateral_stiffness"), "{e}");
    let bad = Parameters {
        track_model: 2,
        ..Parameters::default()
    };
    assert!(bad
        .validate()
        .unwrap_err()
        .to_string()
        .contains("track_model"));
    let missing = Parameters {
        track_model: TRACK_LUMPED,
        track_support_file: "track/none.txt".into(),
        ..Parameters::default()
    };
    let e = Simulation::new(&missing, &resources())
        .unwrap_err()
        .to_string();
    assert!(e.contains("track_support_file"), "{e}");
    // The shipped file loads.
    TrackSupport::from_file(&resources().join("track/ballasted_uic60.txt")).expect("shipped");
}

/// Figures of one run, read every internal step.
#[derive(Debug, Default)]
struct Figures {
    max_qp: f64,
    max_sum_qp: f64,
    max_unloading: f64,
    /// Largest outward lateral force of any wheel, N.
    max_q: f64,
    /// Largest vertical wheel force, N.
    max_p: f64,
    /// Standard deviation of the vertical wheel force over all wheels and steps, N.
    sigma_p: f64,
    /// Largest rail head drop and lateral deflection, m.
    max_rail_z: f64,
    max_rail_y: f64,
    tripped: Vec<&'static str>,
    t_end: f64,
    failure: Option<String>,
}

fn run(parameters: &Parameters, seconds: f64) -> Figures {
    let mut s = Simulation::new(parameters, &resources()).expect("simulation");
    let h = parameters.internal_step;
    let steps = (seconds / h).round() as usize;
    let mut f = Figures::default();
    let (mut n, mut sum, mut sum2) = (0.0, 0.0, 0.0);
    // Statistics after the 50 m fade-in of the irregularity.
    let settle = 50.0 / parameters.speed;
    for _ in 0..steps {
        match s.do_step(h) {
            Ok(StepOutcome::Continue) => {}
            Ok(StepOutcome::Terminated { reason, .. }) => {
                f.failure = Some(reason);
                break;
            }
            Err(e) => {
                f.failure = Some(e.to_string());
                break;
            }
        }
        let o = s.outputs();
        for w in o.wheel.iter().flatten() {
            f.max_q = f.max_q.max(w.lateral);
            f.max_p = f.max_p.max(w.vertical);
            f.max_rail_z = f.max_rail_z.max(-w.rail_z);
            f.max_rail_y = f.max_rail_y.max(w.rail_y.abs());
            if s.time() > settle {
                n += 1.0;
                sum += w.vertical;
                sum2 += w.vertical * w.vertical;
            }
        }
    }
    let o = s.outputs();
    f.max_qp = o.max_qp;
    f.max_sum_qp = o.max_sum_qp;
    f.max_unloading = o.max_unloading;
    f.sigma_p = if n > 1.0 {
        (sum2 / n - (sum / n).powi(2)).max(0.0).sqrt()
    } else {
        0.0
    };
    f.t_end = s.time();
    const NAMES: [&str; 6] = [
        "nadal",
        "weinstock",
        "british",
        "japanese",
        "china",
        "north_america",
    ];
    f.tripped = NAMES
        .iter()
        .zip(o.derailment)
        .filter(|(_, t)| *t)
        .map(|(n, _)| *n)
        .collect();
    f
}

#[test]
#[ignore = "study figures of docs/wagon.md: a few minutes in release"]
fn track_study() {
    let p0 = 33.08e3;
    // RAILWAGON_AMPLITUDE = 2 reruns it on the one-sided reading of eq. 9 (amplitude_convention).
    let convention: i32 = std::env::var("RAILWAGON_AMPLITUDE")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    for grade in [1, 4] {
        for speed in [40.0, 80.0, 100.0] {
            for track_model in [TRACK_RIGID, TRACK_LUMPED] {
                let parameters = Parameters {
                    speed,
                    grade,
                    track_model,
                    amplitude_convention: convention,
                    ..Parameters::default()
                };
                let t0 = std::time::Instant::now();
                let f = run(&parameters, 200.0 / speed);
                println!(
                    "amplitude convention {convention}, grade {grade} dissimilar {speed} m/s 200 m track_model {track_model}: max Q/P {:.3} \
                     max sum Q/P {:.3} max dP/P0 {:.3} max Q {:.1} kN max P {:.1} kN sigma P/P0 {:.3} \
                     max rail drop {:.2} mm max |rail_y| {:.2} mm tripped {:?} t_end {:.3} s{} ({:.1} s)",
                    f.max_qp,
                    f.max_sum_qp,
                    f.max_unloading,
                    f.max_q * 1e-3,
                    f.max_p * 1e-3,
                    f.sigma_p / p0,
                    f.max_rail_z * 1e3,
                    f.max_rail_y * 1e3,
                    f.tripped,
                    f.t_end,
                    f.failure.map(|e| format!(" STOPPED: {e}")).unwrap_or_default(),
                    t0.elapsed().as_secs_f64()
                );
            }
        }
    }
}
