//! Creep benchmark: cost and accuracy of FASTSIM per grid, cost of Polach's model and its
//! deviation from FASTSIM. Prints its figures; asserts nothing about time.
//!
//! Run: `cargo run --example creep_bench` (the dev profile is optimised).

use railwagon::model::creep::{
    kalker_coefficients, CreepForce, CreepModel, CreepSolver, Creepage, DEFAULT_NX, DEFAULT_NY,
};
use std::hint::black_box;
use std::time::Instant;

/// Steel, E = 210 GPa, nu = 0.3.
const G: f64 = 210e9 / 2.6;
const NU: f64 = 0.3;
const MU: f64 = 0.3;
const N: f64 = 60e3;

/// Patch shapes of wheel on rail: (a, b) in m, a/b from 0.4 to 3.
const PATCHES: [(f64, f64); 3] = [(4e-3, 10e-3), (6e-3, 5e-3), (9e-3, 3e-3)];

/// Creepages of the sweep for one patch: normalised creepages
/// nu_x = G ab C11 xi / (mu N), nu_y likewise with C22, nu_s = G (ab)^1.5 C23 phi / (mu N),
/// each over -3..3 (0 = rolling, |nu| > 3 is full sliding).
fn sweep(a: f64, b: f64, with_spin: bool) -> Vec<Creepage> {
    let k = kalker_coefficients(a / b, NU);
    let c = (a * b).sqrt();
    let sx = MU * N / (G * c * c * k.c11);
    let sy = MU * N / (G * c * c * k.c22);
    let ss = MU * N / (G * c * c * c * k.c23);
    let levels = [-3.0, -1.5, -0.6, -0.2, 0.0, 0.2, 0.6, 1.5, 3.0];
    let spins: &[f64] = if with_spin {
        &[-1.5, -0.5, 0.5, 1.5]
    } else {
        &[0.0]
    };
    let mut out = Vec::new();
    for &x in &levels {
        for &y in &levels {
            for &s in spins {
                out.push(Creepage {
                    longitudinal: x * sx,
                    lateral: y * sy,
                    spin: s * ss,
                });
            }
        }
    }
    out
}

fn eval(s: &CreepSolver, a: f64, b: f64, c: &Creepage) -> CreepForce {
    s.forces(a, b, G, NU, MU, N, c)
}

#[path = "support/cpu_time.rs"]
mod cpu_time;
use cpu_time::thread_cpu_seconds;

/// Microseconds per call over the whole sweep, best of 5 repetitions: (wall, thread CPU).
fn time_per_call(s: &CreepSolver, cases: &[(f64, f64, Creepage)]) -> (f64, f64) {
    let reps = 200;
    let mut best = (f64::INFINITY, f64::INFINITY);
    for _ in 0..5 {
        let t = Instant::now();
        let c0 = thread_cpu_seconds();
        for _ in 0..reps {
            for (a, b, c) in cases {
                black_box(eval(s, black_box(*a), *b, black_box(c)));
            }
        }
        let calls = (reps * cases.len()) as f64;
        let wall = t.elapsed().as_secs_f64() * 1e6 / calls;
        let cpu = (thread_cpu_seconds() - c0) * 1e6 / calls;
        best = (best.0.min(wall), best.1.min(cpu));
    }
    best
}

/// Max and RMS of |F - F_ref| / (mu N) over the cases, and the index of the worst case.
fn deviation(
    s: &CreepSolver,
    reference: &[CreepForce],
    cases: &[(f64, f64, Creepage)],
) -> (f64, f64, usize) {
    let mut max: f64 = 0.0;
    let mut worst = 0;
    let mut sum = 0.0;
    for (i, ((a, b, c), r)) in cases.iter().zip(reference).enumerate() {
        let f = eval(s, *a, *b, c);
        let e = (f.longitudinal - r.longitudinal).hypot(f.lateral - r.lateral) / (MU * N);
        if e > max {
            max = e;
            worst = i;
        }
        sum += e * e;
    }
    (max, (sum / cases.len() as f64).sqrt(), worst)
}

/// The case in normalised creepages (as in `sweep`) and both models' forces / (mu N).
fn describe(s: &CreepSolver, reference: &CreepForce, case: &(f64, f64, Creepage)) -> String {
    let (a, b, c) = case;
    let k = kalker_coefficients(a / b, NU);
    let cc = (a * b).sqrt();
    let scale = MU * N;
    let f = eval(s, *a, *b, c);
    format!(
        "a/b {:.2}, nu_x {:.2}, nu_y {:.2}, nu_spin {:.2}: FASTSIM ({:.3}, {:.3}), model ({:.3}, {:.3})",
        a / b,
        G * cc * cc * k.c11 * c.longitudinal / scale,
        G * cc * cc * k.c22 * c.lateral / scale,
        G * cc * cc * cc * k.c23 * c.spin / scale,
        reference.longitudinal / scale,
        reference.lateral / scale,
        f.longitudinal / scale,
        f.lateral / scale
    )
}

fn main() {
    if std::env::args().nth(1).as_deref() == Some("table") {
        table_on_the_wagon_grid();
        return;
    }
    let mut all = Vec::new();
    let mut no_spin = Vec::new();
    for &(a, b) in &PATCHES {
        for c in sweep(a, b, false) {
            no_spin.push((a, b, c));
            all.push((a, b, c));
        }
        for c in sweep(a, b, true) {
            all.push((a, b, c));
        }
    }
    let fine = CreepSolver::new(CreepModel::Fastsim, 320, 320).expect("grid in range");
    let reference: Vec<CreepForce> = all.iter().map(|(a, b, c)| eval(&fine, *a, *b, c)).collect();

    println!("FASTSIM accuracy vs cost ({} cases: a/b 0.4..3, normalised creepages -3..3, with and without spin)", all.len());
    println!("reference: FASTSIM 320 x 320; error = |F - F_ref| / (mu N)");
    println!(
        "{:>9} {:>14} {:>14} {:>10} {:>10}",
        "grid", "us/call wall", "us/call cpu", "max err", "rms err"
    );
    for n in [4usize, 6, 8, 10, 12, 16, 20, 30, 40] {
        let s = CreepSolver::new(CreepModel::Fastsim, n, n).expect("grid in range");
        let (wall, cpu) = time_per_call(&s, &all);
        let (max, rms, _) = deviation(&s, &reference, &all);
        println!("{n:>4} x {n:<3} {wall:>14.3} {cpu:>14.3} {max:>10.4} {rms:>10.4}");
    }

    let fastsim = CreepSolver::new(CreepModel::Fastsim, DEFAULT_NX, DEFAULT_NY).expect("grid");
    let polach = CreepSolver::new(CreepModel::Polach, DEFAULT_NX, DEFAULT_NY).expect("grid");
    let t0 = Instant::now();
    let table = CreepSolver::new(CreepModel::FastsimTable, 20, 20).expect("grid");
    let t_build = t0.elapsed().as_secs_f64();
    let t_fastsim = time_per_call(&fastsim, &all);
    let t_polach = time_per_call(&polach, &all);
    let t_table = time_per_call(&table, &all);
    println!();
    println!(
        "FASTSIM {DEFAULT_NX} x {DEFAULT_NY} (default): {:.3} us/call wall, {:.3} us/call cpu",
        t_fastsim.0, t_fastsim.1
    );
    println!(
        "Polach:                   {:.3} us/call wall, {:.3} us/call cpu",
        t_polach.0, t_polach.1
    );
    println!(
        "creep_model 3 (on 20 x 20): {:.3} us/call wall, {:.3} us/call cpu (built in {:.2} s)",
        t_table.0, t_table.1, t_build
    );
    println!(
        "per Newton iteration of the wagon (8 wheels x 3 patches = 24 calls, cpu): FASTSIM {:.2} us, Polach {:.2} us, table {:.2} us",
        24.0 * t_fastsim.1,
        24.0 * t_polach.1,
        24.0 * t_table.1
    );

    let ref_no_spin: Vec<CreepForce> = no_spin
        .iter()
        .map(|(a, b, c)| eval(&fine, *a, *b, c))
        .collect();
    let (max_ns, rms_ns, w_ns) = deviation(&polach, &ref_no_spin, &no_spin);
    let (max_all, rms_all, w_all) = deviation(&polach, &reference, &all);
    println!();
    println!("Polach deviation from FASTSIM 320 x 320, |dF| / (mu N):");
    println!(
        "  without spin ({} cases): max {max_ns:.4}, rms {rms_ns:.4}",
        no_spin.len()
    );
    println!(
        "    worst: {}",
        describe(&polach, &ref_no_spin[w_ns], &no_spin[w_ns])
    );
    println!(
        "  all, with spin ({} cases): max {max_all:.4}, rms {rms_all:.4}",
        all.len()
    );
    println!(
        "    worst: {}",
        describe(&polach, &reference[w_all], &all[w_all])
    );
    // Deviation over the spin cases of wheel-rail size: |nu_spin| <= 1.5 is a tread or
    // flange-root patch; split the sweep by spin level.
    for level in [0.5, 1.5] {
        let idx: Vec<usize> = (0..all.len())
            .filter(|&i| {
                let (a, b, c) = all[i];
                let k = kalker_coefficients(a / b, NU);
                let cc = (a * b).sqrt();
                let ns = (G * cc * cc * cc * k.c23 * c.spin / (MU * N)).abs();
                (ns - level).abs() < 1e-6
            })
            .collect();
        let cases: Vec<_> = idx.iter().map(|&i| all[i]).collect();
        let refs: Vec<_> = idx.iter().map(|&i| reference[i]).collect();
        let (m, r, _) = deviation(&polach, &refs, &cases);
        println!(
            "  |nu_spin| = {level} ({} cases): max {m:.4}, rms {r:.4}",
            cases.len()
        );
    }

    let (max_ns, rms_ns, w_ns) = deviation(&table, &ref_no_spin, &no_spin);
    let (max_all, rms_all, w_all) = deviation(&table, &reference, &all);
    println!();
    println!("creep_model 3 on FASTSIM 20 x 20 (its full-adhesion case in closed form) against FASTSIM 320 x 320, |dF| / (mu N):");
    println!(
        "  without spin ({} cases): max {max_ns:.4}, rms {rms_ns:.4}",
        no_spin.len()
    );
    println!(
        "    worst: {}",
        describe(&table, &ref_no_spin[w_ns], &no_spin[w_ns])
    );
    println!(
        "  all, with spin ({} cases): max {max_all:.4}, rms {rms_all:.4}",
        all.len()
    );
    println!(
        "    worst: {}",
        describe(&table, &reference[w_all], &all[w_all])
    );
    let f20 = CreepSolver::new(CreepModel::Fastsim, 20, 20).expect("grid");
    let ref20: Vec<CreepForce> = all.iter().map(|(a, b, c)| eval(&f20, *a, *b, c)).collect();
    let (m20, r20, _) = deviation(&table, &ref20, &all);
    println!(
        "  against FASTSIM 20 x 20 (its own grid; interpolation only): max {m20:.4}, rms {r20:.4}"
    );
    let (mf, rf, _) = deviation(&fastsim, &reference, &all);
    println!("  (FASTSIM {DEFAULT_NX} x {DEFAULT_NY} itself against 320 x 320: max {mf:.4}, rms {rf:.4})");
    // Slope at zero creepage relative to Kalker's linear theory.
    let (a, b) = PATCHES[1];
    let lin = railwagon::model::creep::linear_creep_coefficients(a, b, G, NU);
    let xi = 1e-4 * MU * N / lin.f11;
    let tiny = Creepage {
        longitudinal: xi,
        lateral: 0.0,
        spin: 0.0,
    };
    for (name, s) in [
        ("FASTSIM", &fastsim),
        ("Polach", &polach),
        ("table", &table),
    ] {
        let f = eval(s, a, b, &tiny);
        println!(
            "  slope at zero creepage, {name}: {:.4} of G c^2 C11",
            -f.longitudinal / (lin.f11 * xi)
        );
    }

    // Creep curves: pure longitudinal and pure spin, F / (mu N), for the round patch.
    let (a, b) = PATCHES[1];
    let k = kalker_coefficients(a / b, NU);
    let c = (a * b).sqrt();
    println!();
    println!(
        "creep curve, a/b = {:.2}: normalised creepage -> F/(mu N) FASTSIM | Polach",
        a / b
    );
    for nx in [0.1, 0.3, 0.6, 1.0, 1.5, 2.0, 3.0, 5.0] {
        let xi = nx * MU * N / (G * c * c * k.c11);
        let cr = Creepage {
            longitudinal: xi,
            lateral: 0.0,
            spin: 0.0,
        };
        let f = eval(&fine, a, b, &cr).longitudinal / (MU * N);
        let p = eval(&polach, a, b, &cr).longitudinal / (MU * N);
        println!("  xi   {nx:>4.1}: {f:>8.4} | {p:>8.4}");
    }
    for ns in [0.1, 0.3, 0.6, 1.0, 1.5, 2.0, 3.0, 5.0] {
        let phi = ns * MU * N / (G * c * c * c * k.c23);
        let cr = Creepage {
            longitudinal: 0.0,
            lateral: 0.0,
            spin: phi,
        };
        let f = eval(&fine, a, b, &cr);
        let p = eval(&polach, a, b, &cr);
        println!(
            "  spin {ns:>4.1}: F_y {:>8.4} | {:>8.4}   M_z/(mu N c) {:>8.4} | {:>8.4}",
            f.lateral / (MU * N),
            p.lateral / (MU * N),
            f.spin_moment / (MU * N * c),
            p.spin_moment / (MU * N * c)
        );
    }
}

/// `creep_model` 3 on the wagon's grid (FASTSIM 10 x 10, as `Simulation` builds it): its
/// build time and size, its cost per call against FASTSIM 10 x 10 where the closed-form
/// full-adhesion case serves (normalised creepages up to 0.05) and where it declines (0.1 to
/// 1.2: the test's cost on top of FASTSIM), and its deviation from FASTSIM (issue 14,
/// docs/performance.md, session 9). `cargo run --release --example creep_bench table`.
fn table_on_the_wagon_grid() {
    let t0 = Instant::now();
    let table = CreepSolver::new(CreepModel::FastsimTable, DEFAULT_NX, DEFAULT_NY).expect("grid");
    let build = t0.elapsed().as_secs_f64();
    let fastsim = CreepSolver::new(CreepModel::Fastsim, DEFAULT_NX, DEFAULT_NY).expect("grid");
    println!("{table:?}: built in {:.1} us", build * 1e6);
    // a/b of the wagon's tread patches (0.5 to 3, examples/creep_range.rs).
    let patches = [(3e-3, 6e-3), (5e-3, 5e-3), (7e-3, 3.1e-3), (8e-3, 2.7e-3)];
    let sweep = |levels: &[f64]| {
        let mut cases = Vec::new();
        for &(a, b) in &patches {
            let k = kalker_coefficients(a / b, NU);
            let c = f64::sqrt(a * b);
            let unit = MU * N / (G * c * c);
            for &x in levels {
                for &l in levels {
                    for &s in levels {
                        cases.push((
                            a,
                            b,
                            Creepage {
                                longitudinal: x * unit / k.c11,
                                lateral: l * unit / k.c22,
                                spin: s * unit / (c * k.c23),
                            },
                        ));
                    }
                }
            }
        }
        cases
    };
    // Normalised creepages up to 0.05 per axis (most in full adhesion) and 0.1 to 1.2
    // (slipping), split by whether the closed form serves them.
    let mut cases = sweep(&[-0.05, -0.031, -0.017, -0.006, 0.0, 0.009, 0.023, 0.04]);
    cases.extend(sweep(&[-1.2, -0.7, -0.35, -0.15, 0.1, 0.25, 0.5, 0.9]));
    let (served, declined): (Vec<_>, Vec<_>) = cases
        .into_iter()
        .partition(|(a, b, c)| table.in_full_adhesion(*a, *b, G, NU, MU, N, c));
    for (name, cases) in [
        ("served in closed form (no cell slips)", &served),
        ("declined (FASTSIM runs after the test)", &declined),
    ] {
        let reference: Vec<CreepForce> = cases
            .iter()
            .map(|(a, b, c)| eval(&fastsim, *a, *b, c))
            .collect();
        let (max, _, _) = deviation(&table, &reference, cases);
        println!(
            "{name}: {} cases, max |dF| / (mu N) against FASTSIM {max:.1e}",
            cases.len()
        );
        for round in 0..3 {
            let tf = time_per_call(&fastsim, cases);
            let tt = time_per_call(&table, cases);
            println!(
                "  round {round}: FASTSIM {:.3} us/call cpu ({:.3} wall), creep_model 3 {:.3} us/call cpu ({:.3} wall)",
                tf.1, tf.0, tt.1, tt.0
            );
        }
    }
}
