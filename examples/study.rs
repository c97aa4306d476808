//! The speed x grade study of the paper's section 7 (Figs. 9, 13-17): for each speed, grade and
//! similar/dissimilar irregularity one run of the whole model, and one CSV line of figures per run:
//! max dP/P0, max Q/P (and when and where it happened, and how long Q/P stayed near it, to tell
//! a contact spike from a sustained flange load), max axle sum Q/P, max truck-side L/V, max 2 m
//! mean Q/P, max body accelerations, Sperling indices and every latched verdict with its first
//! trip time.
//!
//! `cargo run --example study -- <worker> <workers> [seed] [speeds,comma,separated] [fade_in_m] [rail_lateral_stiffness] [spectrum_unit] [irregularities,comma,separated]`
//! (`-` for a default; rail_lateral_stiffness in N/m, 0 = the paper's rigid rail; spectrum_unit 1
//! cycles/m (default) or 2 rad/m; irregularities default 1,2, 3 is the coherent track)
//!
//! `cargo run --example study -- trace <speed> <grade> <irregularity> <wheelset> <side> <t0> <t1> [normal_contact] [newton_mode]`
//! prints one line per internal step in [t0, t1] s for one wheel: normal force, P, Q, Q/P,
//! number of contact patches, contact angle of the largest patch, wheelset y and yaw: to look at
//! a Q/P spike step by step.
//!
//! With `<worker>` = `all` this process does every run on `<workers>` threads, each taking the
//! next run of the longest-first list when it finishes one, so that the threads finish within
//! about one short run of each other (a fixed split left one of two workers 36 % longer than
//! the other, session 14); lines come in the order the runs finish. With a number, runs i with
//! i % workers == worker are done by this process (several processes share the cores). Each
//! run covers max(200 m, 4 s) of track, as the brief asks. Lines go to stdout, flushed after
//! every run; `docs/study/plot.py` reads the collected CSV in any order.

use std::collections::VecDeque;
use std::io::Write;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use railwagon::model::contact::Patches;
use railwagon::model::profile::Side;
use railwagon::model::simulation::{Parameters, Simulation, StepOutcome};

/// Length of track per run, m, and the least simulated time, s.
const RUN_LENGTH: f64 = 200.0;
const RUN_TIME_MIN: f64 = 4.0;
/// The verdicts in the order of `Outputs::derailment`.
const VERDICT_NAMES: [&str; 6] = [
    "nadal",
    "weinstock",
    "british",
    "japanese",
    "china",
    "north_america",
];

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.get(1).map(String::as_str) == Some("trace") {
        trace(&args[2..]);
        return;
    }
    // None: every run, on `workers` threads sharing one queue.
    let worker: Option<usize> = match args.get(1).map(String::as_str) {
        Some("all") => None,
        other => Some(other.and_then(|s| s.parse().ok()).unwrap_or(0)),
    };
    let workers: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1).max(1);
    let seed: i32 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    let speeds: Vec<f64> = args
        .get(4)
        .map(|s| s.split(',').filter_map(|v| v.parse().ok()).collect())
        .unwrap_or_else(|| vec![5.0, 20.0, 40.0, 80.0, 100.0]);
    // Fade-in of the irregularity, m (default: the model's).
    let fade_in: Option<f64> = args.get(5).and_then(|s| s.parse().ok());
    // Lateral rail stiffness per wheel, N/m (default: the model's rigid rail).
    let rail_stiffness: Option<f64> = args.get(6).and_then(|s| s.parse().ok());
    // Unit of eq. 7 (default: the model's, cycles per metre).
    let spectrum_unit: Option<i32> = args.get(7).and_then(|s| s.parse().ok());
    let irregularities: Vec<i32> = args
        .get(8)
        .map(|s| s.split(',').filter_map(|v| v.parse().ok()).collect())
        .unwrap_or_else(|| vec![1, 2]);
    let resources = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("resources");

    // Runs ordered longest first (low speeds run longest), so two workers finish together.
    let mut runs = Vec::new();
    for &speed in &speeds {
        for grade in 1..=6 {
            for &irregularity in &irregularities {
                runs.push((speed, grade, irregularity));
            }
        }
    }
    runs.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap_or(std::cmp::Ordering::Equal));
    if worker.is_none_or(|w| w == 0) {
        let mut head = String::from(
            "speed,grade,irregularity,seed,t_end,wall_s,derailed,max_unloading,t_max_unloading,\
             max_qp,t_max_qp,wheel_max_qp,qp_held_1ms,qp_held_5ms,normal_at_max_qp,\
             max_sum_qp,max_truck_side_lv,max_qp_2m,max_body_az,max_body_ay,sperling_z,sperling_y",
        );
        for n in VERDICT_NAMES {
            head.push_str(&format!(",{n},t_{n}"));
        }
        println!("{head}");
    }
    let one = |&(speed, grade, irregularity): &(f64, i32, i32)| {
        let line = run(
            speed,
            grade,
            irregularity,
            seed,
            fade_in,
            rail_stiffness,
            spectrum_unit,
            &resources,
        );
        // One line per lock of stdout: the threads' lines never interleave.
        let mut out = std::io::stdout().lock();
        let _ = writeln!(out, "{line}");
        let _ = out.flush();
    };
    match worker {
        Some(worker) => runs
            .iter()
            .enumerate()
            .filter(|(i, _)| i % workers == worker)
            .for_each(|(_, r)| one(r)),
        None => {
            let next = AtomicUsize::new(0);
            std::thread::scope(|scope| {
                for _ in 0..workers {
                    scope.spawn(|| loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        match runs.get(i) {
                            Some(r) => one(r),
                            None => break,
                        }
                    });
                }
            });
        }
    }
}

/// One run; returns its CSV line.
#[allow(clippy::too_many_arguments)]
fn run(
    speed: f64,
    grade: i32,
    irregularity: i32,
    seed: i32,
    fade_in: Option<f64>,
    rail_stiffness: Option<f64>,
    spectrum_unit: Option<i32>,
    resources: &std::path::Path,
) -> String {
    let defaults = Parameters::default();
    let parameters = Parameters {
        speed,
        grade,
        rail_irregularity: irregularity,
        seed,
        fade_in_length: fade_in.unwrap_or(defaults.fade_in_length),
        rail_lateral_stiffness: rail_stiffness.unwrap_or(defaults.rail_lateral_stiffness),
        spectrum_unit: spectrum_unit.unwrap_or(defaults.spectrum_unit),
        ..defaults
    };
    let wall = Instant::now();
    let mut sim = match Simulation::new(&parameters, resources) {
        Ok(s) => s,
        Err(e) => return format!("{speed},{grade},{irregularity},{seed},error: {e}"),
    };
    let t_end = (RUN_LENGTH / speed).max(RUN_TIME_MIN);
    let h = parameters.internal_step;
    let n = (t_end / h).round() as usize;
    // Running records kept here from the outputs of every internal step.
    let mut max_qp = f64::NEG_INFINITY;
    let mut t_max_qp = f64::NAN;
    let mut wheel_max_qp = 0usize;
    let mut normal_at_max_qp = f64::NAN;
    let mut max_unloading = f64::NEG_INFINITY;
    let mut t_max_unloading = f64::NAN;
    // Largest level held by one wheel's Q/P for 1 ms and 5 ms (the max over time of the
    // min over a trailing window): a 1 ms spike raises max Q/P but not these.
    let w1 = (1e-3 / h).round().max(1.0) as usize;
    let w5 = (5e-3 / h).round().max(1.0) as usize;
    let mut trailing_1ms: [TrailingMin; 8] = std::array::from_fn(|_| TrailingMin::new(w1));
    let mut trailing_5ms: [TrailingMin; 8] = std::array::from_fn(|_| TrailingMin::new(w5));
    let mut held_1ms = f64::NEG_INFINITY;
    let mut held_5ms = f64::NEG_INFINITY;
    let mut derailed = false;
    let mut error = String::new();
    for k in 0..n {
        match sim.do_step(h) {
            Ok(StepOutcome::Continue) => {}
            Ok(StepOutcome::Terminated { .. }) => {
                derailed = true;
                break;
            }
            Err(e) => {
                error = format!("{e}").replace(',', ";");
                break;
            }
        }
        let o = sim.outputs();
        for w in 0..8 {
            let wheel = &o.wheel[w / 2][w % 2];
            if let Some(m) = trailing_1ms[w].push(k, wheel.qp) {
                held_1ms = held_1ms.max(m);
            }
            if let Some(m) = trailing_5ms[w].push(k, wheel.qp) {
                held_5ms = held_5ms.max(m);
            }
            if wheel.qp > max_qp {
                max_qp = wheel.qp;
                t_max_qp = sim.time();
                wheel_max_qp = w;
                normal_at_max_qp = wheel.normal;
            }
            if wheel.unloading > max_unloading {
                max_unloading = wheel.unloading;
                t_max_unloading = sim.time();
            }
        }
    }
    let o = sim.outputs();
    let m = sim.assessment().maxima();
    let v = sim.assessment().verdicts();
    let mut line = format!(
        "{speed},{grade},{irregularity},{seed},{:.4},{:.1},{},{max_unloading:.4},{t_max_unloading:.4},\
         {max_qp:.4},{t_max_qp:.4},{wheel_max_qp},{held_1ms:.4},{held_5ms:.4},{normal_at_max_qp:.0},\
         {:.4},{:.4},{:.4},{:.4},{:.4},{:.3},{:.3}",
        sim.time(),
        wall.elapsed().as_secs_f64(),
        if derailed { 1 } else if error.is_empty() { 0 } else { 2 },
        o.max_sum_qp,
        m.truck_side_lv,
        m.qp_2m,
        o.max_body_az,
        o.max_body_ay,
        o.sperling_z,
        o.sperling_y,
    );
    for verdict in v.in_order() {
        line.push_str(&format!(
            ",{},{:.4}",
            u8::from(verdict.tripped),
            verdict.first_time
        ));
    }
    if !error.is_empty() {
        eprintln!("run {speed} m/s grade {grade} irregularity {irregularity}: {error}");
    }
    line
}

/// The minimum of the last `window` values pushed (steps k - window + 1 ..= k), in O(1) per
/// step (ascending minima in a queue; the scan over the whole window it replaces cost up to
/// 60 comparisons per wheel and step). NaN values are left out, as `f64::min` leaves them out.
struct TrailingMin {
    window: usize,
    /// (step, value), values ascending from the front: the front is the window's minimum.
    minima: VecDeque<(usize, f64)>,
}

impl TrailingMin {
    fn new(window: usize) -> TrailingMin {
        TrailingMin {
            window,
            minima: VecDeque::with_capacity(window + 1),
        }
    }

    /// Adds step k's value; the window's minimum once it holds `window` steps (infinity if
    /// all its values were NaN), else None.
    fn push(&mut self, k: usize, value: f64) -> Option<f64> {
        if !value.is_nan() {
            while self.minima.back().is_some_and(|&(_, v)| v >= value) {
                self.minima.pop_back();
            }
            self.minima.push_back((k, value));
        }
        while self
            .minima
            .front()
            .is_some_and(|&(j, _)| j + self.window <= k)
        {
            self.minima.pop_front();
        }
        (k + 1 >= self.window).then(|| self.minima.front().map_or(f64::INFINITY, |&(_, v)| v))
    }
}

/// Step-by-step record of one wheel over a time window (see the module doc).
fn trace(args: &[String]) {
    let f = |i: usize, d: f64| args.get(i).and_then(|s| s.parse().ok()).unwrap_or(d);
    let (speed, grade, irregularity) = (f(0, 40.0), f(1, 1.0) as i32, f(2, 2.0) as i32);
    let (wheelset, side) = (f(3, 0.0) as usize % 4, f(4, 0.0) as usize % 2);
    let (t0, t1) = (f(5, 0.0), f(6, 1.0));
    let resources = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("resources");
    let defaults = Parameters::default();
    let parameters = Parameters {
        speed,
        grade,
        rail_irregularity: irregularity,
        seed: 1,
        normal_contact: f(7, f64::from(defaults.normal_contact)) as i32,
        newton_mode: f(8, f64::from(defaults.newton_mode)) as i32,
        ..defaults
    };
    let mut sim = Simulation::new(&parameters, &resources).expect("simulation");
    let h = parameters.internal_step;
    println!(
        "t,normal,P,Q,QP,patches,contact_angle,wheelset_y,wheelset_yaw,wheelset_roll,\
         rail_z_left,rail_z_right,patch_wheel_y_mm,patch_angle"
    );
    while sim.time() < t1 - 0.5 * h {
        match sim.do_step(h) {
            Ok(StepOutcome::Continue) => {}
            other => {
                println!("# stopped: {other:?}");
                break;
            }
        }
        if sim.time() >= t0 {
            let o = sim.outputs();
            let w = &o.wheel[wheelset][side];
            let force = &sim.wagon().wheel_forces()[wheelset][side];
            // The contact search at the present pose, to see which patches it finds.
            let q = sim.stepper().q();
            let pose = sim.wagon().wheelset_pose(wheelset, q);
            let dof = railwagon::model::wagon::wheelset_dof(wheelset);
            let x = sim
                .wagon()
                .wheelset_track_position(wheelset, sim.time(), q[dof]);
            let z_left = sim.wagon().track().rail(Side::Left, x).z;
            let z_right = sim.wagon().track().rail(Side::Right, x).z;
            let rail_side = if side == 0 { Side::Left } else { Side::Right };
            let mut patches = Patches::default();
            let rail_z = if side == 0 { z_left } else { z_right };
            sim.wagon()
                .contact()
                .patches(rail_side, &pose, rail_z, &mut patches);
            let mut wheel_y = String::new();
            let mut angle = String::new();
            for p in &patches.patch[..patches.count] {
                wheel_y.push_str(&format!("{:.1} ", p.wheel_y * 1e3));
                angle.push_str(&format!("{:.3} ", p.contact_angle));
            }
            println!(
                "{:.4},{:.0},{:.0},{:.0},{:.4},{},{:.4},{:.5},{:.5},{:.5},{:.5},{:.5},{wheel_y},{angle}",
                sim.time(),
                w.normal,
                w.vertical,
                w.lateral,
                w.qp,
                force.patches,
                force.contact_angle,
                o.wheelset_y[wheelset],
                o.wheelset_yaw[wheelset],
                pose.roll,
                z_left,
                z_right,
            );
        }
    }
}
