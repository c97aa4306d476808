//! The creepages and patch shapes the study visits, and the tabulated FASTSIM's error on
//! exactly those inputs (issue 14, docs/performance.md). Runs the wagon (FASTSIM, the default)
//! and, every `stride`-th internal step, rebuilds every wheel's patches and creepages from the
//! state with the public API (the wagon's own recipe: contact search at the wheelset pose,
//! eq. 6 normal force with the vehicle's contact damping, exact creepages), then evaluates
//! FASTSIM 10 x 10 and the table on them. Prints the range of a/b and of the normalised
//! creepages nu = G c^2 C xi / (mu N) (lateral: nu_y + nu_s, the table's axis), and the
//! table's error |F_table - F_fastsim| / (mu N), largest and rms, over all patches and over
//! the tread patches alone (contact angle below 0.2 rad). Prints figures; asserts nothing.
//!
//! `cargo run --release --example creep_range -- [speed] [grade] [irregularity] [distance_m] [stride]`

use std::path::PathBuf;

use nalgebra::Vector3;
use railwagon::model::bodies::{Wheelset, PITCH, X, Y, Z};
use railwagon::model::contact::{normal_force, Patches};
use railwagon::model::creep::{creepage, kalker_coefficients, CreepModel, CreepSolver};
use railwagon::model::profile::Side;
use railwagon::model::simulation::{resolve_resource, Parameters, Simulation, StepOutcome};
use railwagon::model::vehicle::VehicleParameters;
use railwagon::model::wagon::wheelset_dof;

/// Running range and error statistics of one class of patches.
#[derive(Default)]
struct Stats {
    n: usize,
    ratio: (f64, f64),
    nu_x: (f64, f64),
    nu_y: (f64, f64),
    nu_s: (f64, f64),
    max_err: f64,
    sum_err2: f64,
    max_err_case: String,
    /// Patches the closed-form full-adhesion case serves (`creep_model` 3).
    adhering: usize,
}

fn widen(r: &mut (f64, f64), x: f64, first: bool) {
    if first {
        *r = (x, x);
    } else {
        *r = (r.0.min(x), r.1.max(x));
    }
}

impl Stats {
    fn add(&mut self, ratio: f64, nu: [f64; 3], err: f64, adhering: bool, case: String) {
        let first = self.n == 0;
        self.adhering += usize::from(adhering);
        widen(&mut self.ratio, ratio, first);
        widen(&mut self.nu_x, nu[0], first);
        widen(&mut self.nu_y, nu[1], first);
        widen(&mut self.nu_s, nu[2], first);
        self.n += 1;
        self.sum_err2 += err * err;
        if err > self.max_err {
            self.max_err = err;
            self.max_err_case = case;
        }
    }

    fn print(&self, name: &str) {
        if self.n == 0 {
            println!("  {name}: no patches");
            return;
        }
        println!(
            "  {name}: {} patches; a/b {:.3}..{:.3}; nu_x {:.3}..{:.3}; nu_y + nu_s {:.3}..{:.3}; \
             nu_s {:.3}..{:.3}; in full adhesion (closed form): {:.1} %; error of creep_model 3 / (mu N): \
             max {:.2e}, rms {:.2e} (worst: {})",
            self.n,
            self.ratio.0,
            self.ratio.1,
            self.nu_x.0,
            self.nu_x.1,
            self.nu_y.0,
            self.nu_y.1,
            self.nu_s.0,
            self.nu_s.1,
            100.0 * self.adhering as f64 / self.n as f64,
            self.max_err,
            (self.sum_err2 / self.n as f64).sqrt(),
            self.max_err_case
        );
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |i: usize, d: f64| args.get(i).and_then(|s| s.parse().ok()).unwrap_or(d);
    let speed = arg(1, 40.0);
    let grade = arg(2, 1.0) as i32;
    let irregularity = arg(3, 2.0) as i32;
    let distance = arg(4, 200.0);
    let stride = arg(5, 10.0).max(1.0) as usize;
    let resources = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("resources");
    let parameters = Parameters {
        speed,
        grade,
        rail_irregularity: irregularity,
        ..Parameters::default()
    };
    let vehicle =
        VehicleParameters::from_file(&resolve_resource(&resources, &parameters.vehicle_file))
            .expect("vehicle");
    let mut sim = Simulation::new(&parameters, &resources).expect("simulation");
    let r0 = vehicle.geometry.wheel_radius;
    let ws = Wheelset::new(
        vehicle.wheelset.mass,
        vehicle.wheelset.ix,
        vehicle.wheelset.iy,
        speed,
        r0,
    )
    .expect("wheelset");
    let (nx, ny) = CreepSolver::default().grid();
    let fastsim = CreepSolver::new(CreepModel::Fastsim, nx, ny).expect("fastsim");
    let table = CreepSolver::new(CreepModel::FastsimTable, nx, ny).expect("table");
    let geometry = *sim.wagon().contact().geometry();
    let g = geometry.young_modulus / (2.0 * (1.0 + geometry.poisson_ratio));
    let nu_p = geometry.poisson_ratio;
    let mu = parameters.mu;
    let h = parameters.internal_step;
    let steps = (distance / speed / h).round() as usize;
    let (mut all, mut tread, mut flange) = (Stats::default(), Stats::default(), Stats::default());
    let mut patches = Patches::default();
    for k in 0..steps {
        if !matches!(sim.do_step(h), Ok(StepOutcome::Continue)) {
            break;
        }
        if k % stride != 0 {
            continue;
        }
        let t = sim.time();
        let q = *sim.stepper().q();
        let v = *sim.stepper().v();
        let wagon = sim.wagon();
        for i in 0..4 {
            let d = wheelset_dof(i);
            let qb = nalgebra::Vector6::from_fn(|j, _| q[d + j]);
            let vb = nalgebra::Vector6::from_fn(|j, _| v[d + j]);
            let mut non_spinning = vb;
            non_spinning[PITCH] = -ws.nominal_spin;
            let omega_frame = ws.angular_velocity_track(&qb, &non_spinning);
            let omega_total = ws.angular_velocity_track(&qb, &vb);
            let velocity = Vector3::new(vb[X], vb[Y], vb[Z]);
            let x_track = wagon.wheelset_track_position(i, t, q[d + X]);
            let pose = wagon.wheelset_pose(i, &q);
            for side in [Side::Left, Side::Right] {
                let rail = wagon.track().rail(side, x_track);
                wagon.contact().patches(side, &pose, rail.z, &mut patches);
                for p in patches.as_slice() {
                    let v_geometric = velocity + omega_frame.cross(&p.point);
                    let rate = -v_geometric.dot(&p.normal) + speed * rail.slope * p.normal.z;
                    let n = normal_force(
                        p.hertz_stiffness,
                        vehicle.contact_damping,
                        p.penetration,
                        rate,
                    );
                    if n <= 0.0 {
                        continue;
                    }
                    let v_wheel = velocity + omega_total.cross(&p.point);
                    let xi = creepage(
                        &v_wheel,
                        &Vector3::new(-speed, 0.0, 0.0),
                        &p.normal,
                        &p.longitudinal,
                        &p.lateral,
                        &omega_total,
                        speed,
                    )
                    .unwrap_or_default();
                    let (a, b) = (p.semi_axis_a, p.semi_axis_b);
                    let kc = kalker_coefficients(a / b, nu_p);
                    let scale = g * a * b / (mu * n);
                    let nu_x = scale * kc.c11 * xi.longitudinal;
                    let nu_s = scale * (a * b).sqrt() * kc.c23 * xi.spin;
                    let nu_y = scale * kc.c22 * xi.lateral + nu_s;
                    let f = fastsim.forces(a, b, g, nu_p, mu, n, &xi);
                    let ft = table.forces(a, b, g, nu_p, mu, n, &xi);
                    let err =
                        (ft.longitudinal - f.longitudinal).hypot(ft.lateral - f.lateral) / (mu * n);
                    let case = format!(
                        "t {t:.4} s wheelset {} {side:?}, a/b {:.2}, nu ({nu_x:.3}, {nu_y:.3}, {nu_s:.3}), \
                         F_y {:.0} N table {:.0} N",
                        i + 1,
                        a / b,
                        f.lateral,
                        ft.lateral
                    );
                    let adhering = table.in_full_adhesion(a, b, g, nu_p, mu, n, &xi);
                    all.add(a / b, [nu_x, nu_y, nu_s], err, adhering, case.clone());
                    if p.contact_angle.abs() < 0.2 {
                        tread.add(a / b, [nu_x, nu_y, nu_s], err, adhering, case);
                    } else {
                        flange.add(a / b, [nu_x, nu_y, nu_s], err, adhering, case);
                    }
                }
            }
        }
    }
    println!(
        "creep range: {speed} m/s, grade {grade}, irregularity {irregularity}, {distance} m, \
         every {stride}th internal step, FASTSIM {nx} x {ny} against its table"
    );
    all.print("all patches");
    tread.print("tread (|contact angle| < 0.2 rad)");
    flange.print("flange (|contact angle| >= 0.2 rad)");
}
