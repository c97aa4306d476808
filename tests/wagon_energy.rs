//! Issue 5, energy: an undamped, frictionless wagon (tests/data/undamped_frictionless_wagon.txt:
//! every damper, friction element and the contact damping C of eq. 6 zero; wheel-rail mu = 0,
//! so no creep forces; centre plate and draft gear dampings zero) conserves its total energy,
//! kinetic + springs + gravity + Hertz 2/5 K delta^2.5, after an initial disturbance.
//!
//! The disturbance lifts the car body with its bolsters 5 mm and the bogie frames 2 mm: the
//! motion stays in the
//! vertical plane of symmetry, so the wheels keep their contact points on the profiles and the
//! Hertz constant K_h stays constant, which makes the contact force the gradient of
//! 2/5 K_h delta^2.5. Newmark-beta with gamma 1/2, beta 1/4 (the trapezoidal rule) conserves
//! energy exactly on a linear undamped system; on this nonlinear one the energy error stays
//! bounded and small (it is O(h^2) of the contact nonlinearity), and Newton is iterated to a
//! 1e-6 N residual so that the iteration leaves no drift.

use std::path::PathBuf;
use std::sync::Arc;

use railwagon::model::contact::{ContactGeometry, WheelRailContact};
use railwagon::model::creep::CreepSolver;
use railwagon::model::newmark::{Newmark, NewmarkSettings};
use railwagon::model::profile::{RailProfile, WheelProfile};
use railwagon::model::track::{RailIrregularity, Track, TrackSpec};
use railwagon::model::vehicle::VehicleParameters;
use railwagon::model::wagon::{bolster_dof, frame_dof, RunParameters, Wagon, CAR_BODY_DOF, N_DOF};

/// Vertical coordinate index within a six-coordinate body.
const Z: usize = 2;

fn undamped_wagon(friction_coefficient: f64) -> Wagon {
    let file = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/undamped_frictionless_wagon.txt");
    let vehicle = VehicleParameters::from_file(&file).expect("vehicle file");
    let geometry = ContactGeometry::default();
    let contact = WheelRailContact::new(&WheelProfile::s1002(), &RailProfile::uic60(), &geometry)
        .expect("contact");
    let track = Track::new(&TrackSpec::synthetic(0, RailIrregularity::Similar, 1)).expect("track");
    let run = RunParameters {
        speed: 40.0,
        friction_coefficient,
        shear_modulus: geometry.young_modulus / (2.0 * (1.0 + geometry.poisson_ratio)),
        poisson_ratio: geometry.poisson_ratio,
    };
    Wagon::new(
        &vehicle,
        &run,
        Arc::new(track),
        Arc::new(contact),
        CreepSolver::default(),
    )
    .expect("wagon")
}

/// Runs `seconds` from the disturbed equilibrium at step `h` and returns the largest energy
/// deviation from the start, J, the start's total energy, J, and the disturbance energy
/// (start minus static equilibrium), J.
fn energy_drift(seconds: f64, h: f64) -> (f64, f64, f64) {
    // With mu = 0 the wheelset spin rates drop out of the equilibrium equations (its Jacobian
    // is singular), so the equilibrium is solved on the same wagon with friction: at rest
    // with the wheels turning at V / r the creepages vanish, the creep forces are zero and
    // the equilibrium is the frictionless wagon's too (up to the small creep forces it held).
    let (q_static, v, _) = undamped_wagon(0.5)
        .static_equilibrium()
        .expect("equilibrium");
    let mut w = undamped_wagon(0.0);
    let energy = |w: &mut Wagon, t: f64, q: &_, v: &_| {
        let p = w.potential_energy(t, q);
        (w.kinetic_energy(q, v) + p.total(), p)
    };
    let (e_static, _) = energy(&mut w, 0.0, &q_static, &v);
    let at_rest = Newmark::<N_DOF>::new(NewmarkSettings::default(), &mut w, 0.0, &q_static, &v)
        .expect("newmark");
    // Not exactly at rest (the frictional twin's creep forces held ~1e-3 m/s^2 of it): the
    // reference is then an upper estimate of the static energy, which is all it is used for.
    println!(
        "largest acceleration at the equilibrium: {:.2e}",
        at_rest.a().amax()
    );
    let mut q = q_static;
    // Bounce of the car body on the secondary springs (body and bolsters together, so the
    // stiff centre plates keep their static compression) and of the frames on the primary.
    q[CAR_BODY_DOF + Z] += 0.005;
    for k in 0..2 {
        q[bolster_dof(k) + 1] += 0.005;
        q[frame_dof(k) + Z] += 0.002;
    }
    let (e0, p0) = energy(&mut w, 0.0, &q, &v);
    println!("start: {p0:?}");
    let settings = NewmarkSettings {
        step: h,
        residual_tolerance: 1e-6,
        displacement_tolerance: 1e-14,
        max_iterations: 40,
        ..NewmarkSettings::default()
    };
    let mut nm = Newmark::<N_DOF>::new(settings, &mut w, 0.0, &q, &v).expect("newmark");
    let steps = (seconds / h).round() as usize;
    let mut worst = 0.0f64;
    for k in 1..=steps {
        let t = k as f64 * h;
        nm.step_with_halving(&mut w, t, 3).expect("step");
        let (qk, vk) = (*nm.q(), *nm.v());
        let (e, _) = energy(&mut w, t, &qk, &vk);
        worst = worst.max((e - e0).abs());
        if k % (steps / 10).max(1) == 0 {
            println!(
                "t = {t:.2} s: E - E0 = {:.3e} J, car body z {:.3e} m",
                e - e0,
                qk[CAR_BODY_DOF + 2]
            );
        }
    }
    let disturbance = e0 - e_static;
    println!(
        "{seconds} s at h = {h}: largest |E - E0| {worst:.3e} J of E0 = {e0:.6e} J ({:.2e} relative), \
         of the disturbance energy {disturbance:.3} J ({:.2e} relative)",
        worst / e0.abs(),
        worst / disturbance
    );
    (worst, e0, disturbance)
}

#[test]
fn undamped_frictionless_wagon_conserves_energy_over_1_s() {
    // 1 s in CI (10,000 steps); 10 s is the ignored test below. Issue 5: drift below 1e-6 of
    // the total energy.
    let (worst, e0, disturbance) = energy_drift(1.0, 1e-4);
    assert!(disturbance > 10.0, "{disturbance}");
    assert!(worst / e0.abs() < 1e-6, "{worst} of {e0}");
    // The datum-free measure too: 1e-6 of the energy put in by the disturbance.
    assert!(worst / disturbance < 1e-6, "{worst} of {disturbance}");
}

#[test]
#[ignore = "10 s at 1e-4 s: 100,000 steps; run with --ignored"]
fn undamped_frictionless_wagon_conserves_energy_over_10_s() {
    let (worst, e0, disturbance) = energy_drift(10.0, 1e-4);
    assert!(worst / e0.abs() < 1e-6, "{worst} of {e0}");
    assert!(worst / disturbance < 1e-6, "{worst} of {disturbance}");
}
