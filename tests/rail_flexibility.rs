//! Lateral rail flexibility (`rail_lateral_stiffness`, docs/wagon.md "Lateral rail
//! flexibility"): the rigid default is unchanged bit for bit, a flexible run converges and
//! softens the flange impacts. The study figures of docs/wagon.md come from the ignored test
//! `flexibility_study`.

mod common;
use common::state_hash;

use std::path::PathBuf;
use std::sync::Arc;

use railwagon::model::contact::{ContactGeometry, WheelRailContact};
use railwagon::model::creep::CreepSolver;
use railwagon::model::newmark::{Newmark, NewmarkSettings};
use railwagon::model::profile::{RailProfile, WheelProfile};
use railwagon::model::simulation::{
    Parameters, Simulation, StepOutcome, NEWTON_RAIL_HEADS, NEWTON_SWITCHING,
};
use railwagon::model::track::{RailIrregularity, Track, TrackSpec};
use railwagon::model::track_support::WagonStepper;
use railwagon::model::vehicle::VehicleParameters;
use railwagon::model::wagon::{wheelset_dof, RunParameters, Wagon, N_DOF};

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
    /// Sperling lateral index and the largest |body.ay|, m/s^2 (the car body's ride).
    sperling_y: f64,
    max_body_ay: f64,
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
    p.sperling_y = o.sperling_y;
    p.max_body_ay = o.max_body_ay;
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
fn zero_rail_stiffness_is_the_rigid_model_bit_for_bit() {
    // The expected bits were printed by the rigid model before the flexibility existed
    // (commit 657060b, same program: default parameters, grade 1, dissimilar, 40 m/s, one
    // 0.7 s communication step; the default internal step 1e-4 s), and re-recorded once when
    // the rail curvature became interpolated between its table nodes (contact.rs, a deliberate
    // change of the rigid model: its nearest-node steps moved K_h by kN on the flange root),
    // and again when the suspension links took each reaction at B's mount instead of A's
    // (wagon.rs `apply`, issue 13: an unbalanced couple under shear; the same program printed
    // the new bits, wheel 1 left N 32417.6 -> 32373.1 N, wheelset 1 y 4.96 -> 4.98 mm).
    // k_r = 0 must take the rigid code path and reproduce them exactly, with every rail_y
    // output 0; any other change of these bits changes the model and must be meant. The bits
    // are those of the rad/m reading of eq. 7 (spectrum_unit = 2), the default track until
    // issue 10 made cycles/m the default: the rigid path is the same on either track, and the
    // rad/m track is built bit for bit as before.
    // The bits are Hertz's at the deepest point (`normal_contact` = 1), the default normal
    // contact until issue 11 made the continuous strip contact the default: the rigid path
    // is the same with either contact law, and Hertz keeps its bits (the contact search's
    // scan in chunks, issue 14, visits the same samples). And they are the reference Newton
    // iteration's (`newton_mode` = 2), the only one until issue 14 made the fast one the
    // default: the rigid path is the same with either iteration. And FASTSIM per patch's
    // (`creep_model` = 1), the default until session 9 made its closed-form full-adhesion case
    // (`creep_model` = 3, the same forces to round-off, not to the bit) the default.
    let parameters = Parameters {
        rail_lateral_stiffness: 0.0,
        spectrum_unit: 2,
        normal_contact: railwagon::model::simulation::NORMAL_HERTZ,
        newton_mode: railwagon::model::simulation::NEWTON_REFERENCE,
        creep_model: railwagon::model::simulation::CREEP_FASTSIM,
        ..Parameters::default()
    };
    assert_eq!(
        Parameters::default().rail_lateral_stiffness,
        0.0,
        "0 is the default"
    );
    let mut s = Simulation::new(&parameters, &resources()).expect("simulation");
    assert_eq!(s.do_step(0.7), Ok(StepOutcome::Continue));
    let o = s.outputs();
    assert_eq!(state_hash(&s), 0x0647_3e07_5562_287a, "q, v bits");
    assert_eq!(o.wheel[0][0].normal.to_bits(), 0x40df_9d45_4787_4588);
    assert_eq!(o.max_qp.to_bits(), 0x3f85_5fa1_8d31_e104);
    assert_eq!(o.wheelset_y[0].to_bits(), 0x3f74_6196_fd86_5fd3);
    assert!(o.wheel.iter().flatten().all(|w| w.rail_y == 0.0));
    assert_eq!(s.wagon().rail_solve_evaluations(), 0);
}

/// The wagon on ideal track (mu = 0.5, 40 m/s) at its static equilibrium, with wheelset 1
/// thrown at its left flange: moved 5.5 mm to the left (its flange touches at ~6.5 mm) with
/// lateral velocity `v0` m/s. Runs 0.1 s at 1e-4 s (Newmark with
/// the simulation's tolerances, no halving allowed) and returns the largest outward lateral
/// force on that wheel, N, the largest contact angle there, rad, and the largest rail_y, m.
fn flange_impact(rail_lateral_stiffness: f64, v0: f64) -> (f64, f64, f64) {
    let geometry = ContactGeometry::default();
    let contact = WheelRailContact::new(&WheelProfile::s1002(), &RailProfile::uic60(), &geometry)
        .expect("contact");
    let track = Track::new(&TrackSpec::synthetic(0, RailIrregularity::Similar, 1)).expect("track");
    let run = RunParameters {
        speed: 40.0,
        friction_coefficient: 0.5,
        shear_modulus: geometry.young_modulus / (2.0 * (1.0 + geometry.poisson_ratio)),
        poisson_ratio: geometry.poisson_ratio,
    };
    let mut w = Wagon::new(
        &VehicleParameters::default_passenger_wagon(),
        &run,
        Arc::new(track),
        Arc::new(contact),
        CreepSolver::default(),
    )
    .expect("wagon");
    w.set_rail_lateral_stiffness(rail_lateral_stiffness)
        .expect("stiffness");
    let (mut q, mut v, _) = w.static_equilibrium().expect("equilibrium");
    q[wheelset_dof(0) + 1] = 5.5e-3;
    v[wheelset_dof(0) + 1] = v0;
    // The FMU's Newmark settings (simulation.rs): 1 N, 1e-10 m, up to 3 halvings.
    let settings = NewmarkSettings {
        residual_tolerance: 1.0,
        displacement_tolerance: 1e-10,
        ..NewmarkSettings::default()
    };
    let mut nm = Newmark::<N_DOF>::new(settings, &mut w, 0.0, &q, &v).expect("newmark");
    let (mut peak, mut angle, mut rail) = (0.0f64, 0.0f64, 0.0f64);
    for k in 1..=1000 {
        nm.step_with_halving(&mut w, k as f64 * 1e-4, settings.max_halvings)
            .unwrap_or_else(|e| panic!("k_r {rail_lateral_stiffness}: step {k}: {e}"));
        let left = w.wheel_forces()[0][0];
        peak = peak.max(-left.force.y);
        angle = angle.max(left.contact_angle);
        rail = rail.max(left.rail_y);
    }
    (peak, angle, rail)
}

#[test]
fn flexible_rail_converges_and_softens_a_flange_impact() {
    // A wheelset thrown at its flange at 0.5 m/s: on the rigid rail the impact meets the
    // ~1e9 N/m flange contact; with k_r = 3e7 N/m in series the contact is some 30 times
    // softer, so for the same kinetic energy the peak force falls (for a linear spring by
    // sqrt(k_series / k_c)). Every step converges with the FMU's settings (up to 3 halvings);
    // the rail moves outwards.
    let v0 = 0.5;
    let (rigid, rigid_angle, rigid_rail) = flange_impact(0.0, v0);
    let (flexible, flexible_angle, flexible_rail) = flange_impact(RAIL_STIFFNESS, v0);
    println!(
        "peak Q rigid {rigid:.0} N (angle {rigid_angle:.3} rad), flexible {flexible:.0} N \
         (angle {flexible_angle:.3} rad, rail_y {:.3} mm)",
        flexible_rail * 1e3
    );
    assert!(rigid_angle > 0.35, "the rigid run reaches the flange");
    assert!(flexible_angle > 0.35, "the flexible run reaches the flange");
    assert_eq!(rigid_rail, 0.0);
    assert!(flexible < 0.8 * rigid, "{flexible} N vs {rigid} N");
    // The rail head deflection is that peak's Q / k_r or less (k_r y_r + c_r dy_r/dt = Q:
    // where y_r peaks, dy_r/dt = 0 and k_r y_r = Q <= the peak Q).
    assert!(flexible_rail > 0.0 && flexible_rail <= flexible / RAIL_STIFFNESS * (1.0 + 1e-9));
}

#[test]
fn flexible_rail_simulation_saves_and_restores_rail_y() {
    // The FMU path: rail_lateral_stiffness reaches the wagon, rail_y is output, and a restored
    // state continues bit for bit (rail_y is in the saved wheel forces).
    // The deflection solve inside each residual (`newton_mode` 6; 7 makes the deflections
    // Newton unknowns, `rail_heads_as_newton_unknowns_balance_the_rail_head`).
    let parameters = Parameters {
        speed: 80.0,
        rail_lateral_stiffness: RAIL_STIFFNESS,
        newton_mode: NEWTON_SWITCHING,
        ..Parameters::default()
    };
    let mut a = Simulation::new(&parameters, &resources()).expect("simulation");
    a.do_step(0.1).unwrap();
    let mut blob = Vec::new();
    a.save_state(&mut blob);
    a.do_step(0.1).unwrap();
    let mut b = Simulation::new(&parameters, &resources()).expect("simulation");
    b.restore_state(&blob).unwrap();
    b.do_step(0.1).unwrap();
    assert_eq!(a.outputs(), b.outputs());
    // Left rail_y is the left wheel's rail moved outwards (+y), the right one's outwards (-y):
    // the rail head's spring and damper carry Q, k_r y + c_r dy/dt = Q, with dy/dt the
    // backward difference over the internal step (docs/wagon.md), to the solve's 1e-6 N.
    let before = a.outputs().clone();
    let h = parameters.internal_step;
    a.do_step(h).unwrap();
    let c = a.wagon().rail_lateral_damping();
    for (w0, w) in before
        .wheel
        .iter()
        .flatten()
        .zip(a.outputs().wheel.iter().flatten())
    {
        let spring = w.rail_y * RAIL_STIFFNESS;
        let damper = c * (w.rail_y - w0.rail_y) / h;
        println!(
            "Q {:9.2} N: spring {spring:9.2} N, damper {damper:8.2} N",
            w.lateral
        );
        assert!((spring + damper - w.lateral).abs() < 1e-3, "{w:?}");
    }
    let o = a.outputs();
    assert!(o.wheel.iter().flatten().any(|w| w.rail_y.abs() > 1e-6));
    assert!(a.wagon().rail_solve_evaluations() > 0);
}

#[test]
fn rail_heads_as_newton_unknowns_balance_the_rail_head() {
    // `newton_mode` 7 (the default): the eight deflections are coordinates of the iteration,
    // which makes no deflection solve. The outputs are the forces of a step's last residual,
    // one correction before its accepted state, so they balance the rail head,
    // k_r y + c_r (y - y_n) / h = Q, to that residual's rail row: the bounded test accepts
    // it up to its predicted tolerance over the contraction bound, 3.3 N / 0.02 = 165 N
    // (simulation.rs); measured here about 0.1 N.
    let parameters = Parameters {
        speed: 80.0,
        rail_lateral_stiffness: RAIL_STIFFNESS,
        ..Parameters::default()
    };
    assert_eq!(parameters.newton_mode, NEWTON_RAIL_HEADS);
    let mut a = Simulation::new(&parameters, &resources()).expect("simulation");
    // The start's static equilibrium is the deflection solve's; the steps make none.
    let at_start = a.wagon().rail_solve_evaluations();
    a.do_step(0.3).unwrap();
    let h = parameters.internal_step;
    let before: Vec<f64> = a
        .outputs()
        .wheel
        .iter()
        .flatten()
        .map(|w| w.rail_y)
        .collect();
    let previous = *a.stepper().q();
    a.do_step(h).unwrap();
    assert_eq!(a.wagon().rail_solve_evaluations(), at_start);
    let c = a.wagon().rail_lateral_damping();
    let o = a.outputs();
    let mut worst = 0.0f64;
    for (w0, w) in before.iter().zip(o.wheel.iter().flatten()) {
        let balance = w.rail_y * RAIL_STIFFNESS + c * (w.rail_y - w0) / h - w.lateral;
        worst = worst.max(balance.abs());
    }
    println!("largest rail head imbalance of the outputs: {worst:.3} N");
    assert!(worst < 165.0, "{worst} N");
    assert!(o.wheel.iter().flatten().any(|w| w.rail_y.abs() > 1e-6));
    assert!(previous != *a.stepper().q());
    // The same equations as the deflection solve: over 0.3 s the outputs agree with mode 6's.
    let mut nested = Simulation::new(
        &Parameters {
            newton_mode: NEWTON_SWITCHING,
            ..parameters.clone()
        },
        &resources(),
    )
    .expect("simulation");
    nested.do_step(0.3 + h).unwrap();
    for (x, y) in o
        .wheel
        .iter()
        .flatten()
        .zip(nested.outputs().wheel.iter().flatten())
    {
        assert!(
            (x.rail_y - y.rail_y).abs() < 1e-8,
            "{} {} m",
            x.rail_y,
            y.rail_y
        );
        assert!(
            (x.lateral - y.lateral).abs() < 10.0,
            "{} {} N",
            x.lateral,
            y.lateral
        );
    }
}

#[test]
fn a_step_the_rail_head_iteration_cannot_converge_is_taken_with_the_solve() {
    // Grade 1 dissimilar at 100 m/s on a stiff rail (3e8 N/m, the sensitivity study's): at
    // t = 1.1413 s a patch of wheelset 4 appears and vanishes between iterates and the
    // iteration with the rail heads as unknowns cycles (a 9 kN residual, even in steps of
    // h / 8); the step is retaken with the deflection solve, as `newton_mode` 6 would, and
    // the run goes on (found by `flexibility_sensitivity`; `examples/stall_probe 100 1 2 3e8`).
    let parameters = Parameters {
        speed: 100.0,
        rail_lateral_stiffness: 3e8,
        ..Parameters::default()
    };
    let mut s = Simulation::new(&parameters, &resources()).expect("simulation");
    let h = parameters.internal_step;
    for _ in 0..11_500 {
        s.do_step(h).expect("step");
    }
    let WagonStepper::RailHeads(stepper) = s.stepper() else {
        panic!("newton_mode 7 on a flexible rail runs the 56-DOF stepper");
    };
    assert!(stepper.nested_steps() >= 1, "{}", stepper.nested_steps());
    assert!(s
        .outputs()
        .wheel
        .iter()
        .flatten()
        .all(|w| w.rail_y.is_finite()));
}

#[test]
fn rigid_rail_newton_modes_6_and_7_are_the_same_bit_for_bit() {
    // On the rigid rail `newton_mode` 7 takes mode 6's 48-DOF stepper: the same bits.
    let run = |newton_mode| {
        let mut s = Simulation::new(
            &Parameters {
                newton_mode,
                grade: 4,
                ..Parameters::default()
            },
            &resources(),
        )
        .expect("simulation");
        s.do_step(0.2).unwrap();
        (state_hash(&s), s.outputs().clone())
    };
    let (six, seven) = (run(NEWTON_SWITCHING), run(NEWTON_RAIL_HEADS));
    assert_eq!(six.0, seven.0);
    assert_eq!(six.1, seven.1);
}

#[test]
fn rail_lateral_stiffness_out_of_range_is_refused_by_name() {
    for bad in [-1.0, 1.0, 0.5e6, 1.1e10, f64::NAN, f64::INFINITY] {
        let p = Parameters {
            rail_lateral_stiffness: bad,
            ..Parameters::default()
        };
        let message = p.validate().unwrap_err().to_string();
        assert!(message.contains("rail_lateral_stiffness"), "{message}");
        assert!(message.contains("0 (rigid rail) or 1e6"), "{message}");
    }
    for good in [0.0, 1e6, RAIL_STIFFNESS, 1e10] {
        let p = Parameters {
            rail_lateral_stiffness: good,
            ..Parameters::default()
        };
        assert_eq!(p.validate(), Ok(()), "{good}");
    }
}

#[test]
#[ignore = "study figures of docs/wagon.md: about a minute in release"]
fn flexibility_study() {
    for (speed, length, seed) in [
        (40.0, 200.0, 1),
        (80.0, 200.0, 1),
        (100.0, 200.0, 1),
        (40.0, 500.0, 1),
        (40.0, 200.0, 2),
        (80.0, 200.0, 2),
    ] {
        for k in [0.0, RAIL_STIFFNESS] {
            let parameters = Parameters {
                speed,
                seed,
                rail_lateral_stiffness: k,
                ..Parameters::default()
            };
            let t0 = std::time::Instant::now();
            let p = run(&parameters, length / speed);
            println!(
                "grade 1 dissimilar seed {seed} {speed} m/s {length} m k_r {k:.1e}: max Q/P {:.3} \
                 max sum Q/P {:.3} max dP/P0 {:.3} max Q {:.0} N at {:.4} s, max |rail_y| {:.2} mm, \
                 Wz_y {:.2}, max |ay| {:.2} m/s2, tripped {:?}, t_end {:.3} s{} ({:.1} s)",
                p.max_qp,
                p.max_sum_qp,
                p.max_unloading,
                p.max_q,
                p.t_max_q,
                p.max_rail_y * 1e3,
                p.sperling_y,
                p.max_body_ay,
                p.tripped,
                p.t_end,
                if p.derailed { " DERAILED" } else { "" },
                t0.elapsed().as_secs_f64()
            );
        }
    }
}

#[test]
#[ignore = "sensitivity figures of docs/wagon.md: about a minute in release"]
fn flexibility_sensitivity() {
    for speed in [80.0, 100.0] {
        for k in [1e7, 1e8, 3e8, 1e9] {
            let parameters = Parameters {
                speed,
                rail_lateral_stiffness: k,
                ..Parameters::default()
            };
            let p = run(&parameters, 200.0 / speed);
            println!(
                "grade 1 dissimilar seed 1 {speed} m/s 200 m k_r {k:.1e}: max Q/P {:.3} max sum Q/P \
                 {:.3} max dP/P0 {:.3} max Q {:.0} N, max |rail_y| {:.2} mm, tripped {:?}{}",
                p.max_qp,
                p.max_sum_qp,
                p.max_unloading,
                p.max_q,
                p.max_rail_y * 1e3,
                p.tripped,
                if p.derailed { " DERAILED" } else { "" },
            );
        }
    }
}
