//! The faster creep option against the reference (issue 14, docs/performance.md): the same run
//! with `creep_model` = 3 (the default since session 9) and = 1 (FASTSIM per patch, the reference). The
//! issue's constraint for a fast *default* is every maximum within 1 % and every verdict the
//! same over grade 1 and 4, similar and dissimilar, 40 and 100 m/s, 200 m each (the ignored
//! test `tabulated_creep_against_fastsim_over_the_study_cases`, run by
//! `scripts/accuracy-table`, prints that table). Until session 9 `creep_model` 3 interpolated a
//! table of FASTSIM results and missed the maxima by up to 26 % (a force-law change of 1e-4 of
//! mu N already moves a maximum by 1.65 %); since then it is FASTSIM with its full-adhesion
//! case in closed form, FASTSIM's force to round-off, and holds every maximum to 0.00 % except
//! in the case that round-off alone moves (100 m/s grade 1 dissimilar), where only the
//! verdicts are asserted; so it is the default (`closed_form_adhesion_is_the_default`). The noise
//! floor of the comparison, the reference against itself with mu changed in its last bits,
//! is the ignored test `round_off_sensitivity_of_the_maxima`.
//!
//! The Newton comparisons run the default creep model. The fast Newton iteration (`newton_mode` = 1, the quadratic predictor, src/model/newmark.rs)
//! against the reference iteration (`newton_mode` = 2) over the same cases is the ignored test
//! `fast_newton_against_the_reference_over_the_study_cases` (also run by
//! `scripts/accuracy-table`); it must hold the 1 % and every verdict, and the short case
//! `fast_newton_keeps_maxima_and_verdicts_on_a_short_run` checks one flange-impact run of it.
//! The bounded prediction (`newton_mode` = 4, the default of sessions 6-8: the predicted
//! convergence test with the contraction rate bounded below and only while no wheel's contact
//! patches change) is compared the same way by `bounded_newton_against_the_reference_over_the_study_cases`
//! and `bounded_newton_keeps_maxima_and_verdicts_on_a_short_run`; `newton_mode` = 5 (the
//! default since session 9: mode 4 with its predicted residual within 1e-4 of the smallest
//! wheel load) by `load_scaled_bounded_newton_against_the_reference_over_the_study_cases` and
//! `load_scaled_bounded_newton_keeps_maxima_and_verdicts_on_a_short_run`.

use std::path::PathBuf;

use railwagon::model::simulation::{
    Parameters, Simulation, StepOutcome, CREEP_FASTSIM, CREEP_FASTSIM_TABLE, NEWTON_BOUNDED,
    NEWTON_BOUNDED_LOAD, NEWTON_FAST, NEWTON_RAIL_HEADS, NEWTON_REFERENCE, NEWTON_SWITCHING,
    NORMAL_HERTZ, NORMAL_STRIPS, NORMAL_STRIPS_FINE, NORMAL_STRIPS_PARABOLIC,
    NORMAL_STRIPS_WIDE_TREAD,
};

fn resources() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("resources")
}

/// What the comparison compares: the assessment's maxima, the peak normal force and the
/// verdicts with their first trip times.
#[derive(Clone, Debug)]
struct Summary {
    max_qp: f64,
    max_unloading: f64,
    max_sum_qp: f64,
    /// Largest normal force (all patches of one wheel) of any wheel at any internal step, N.
    peak_normal: f64,
    max_body_az: f64,
    max_body_ay: f64,
    /// (tripped, first trip time s) of Nadal, Weinstock, British, Japanese, China, 49 CFR.
    verdicts: [(bool, f64); 6],
    /// Model time reached, s: both runs must cover the same span (their step counts may
    /// differ by a halved step where one Newton iteration needed it).
    time: f64,
}

const VERDICTS: [&str; 6] = [
    "Nadal",
    "Weinstock",
    "British",
    "Japanese",
    "China",
    "49 CFR",
];

fn run(creep_model: i32, speed: f64, grade: i32, irregularity: i32, distance: f64) -> Summary {
    run_with(creep_model, speed, grade, irregularity, distance, 0.5)
}

fn run_with(
    creep_model: i32,
    speed: f64,
    grade: i32,
    irregularity: i32,
    distance: f64,
    mu: f64,
) -> Summary {
    let parameters = Parameters {
        creep_model,
        ..case(speed, grade, irregularity, mu)
    };
    run_parameters(&parameters, distance)
}

/// The default model with the Newton iteration `newton_mode` and friction `mu`.
fn run_newton(
    newton_mode: i32,
    speed: f64,
    grade: i32,
    irregularity: i32,
    distance: f64,
    mu: f64,
) -> Summary {
    run_newton_on(RIGID, newton_mode, speed, grade, irregularity, distance, mu)
}

/// What a Newton comparison runs on besides the default model: the rail's lateral stiffness
/// (0: rigid) and the normal contact (`None`: the default, the strip contact).
#[derive(Debug, Clone, Copy)]
struct Model {
    rail_lateral_stiffness: f64,
    normal_contact: Option<i32>,
}

/// The default model (rigid rail, strip contact).
const RIGID: Model = Model {
    rail_lateral_stiffness: 0.0,
    normal_contact: None,
};

/// The paper's configuration: Hertz at the deepest point of each minimum on the rigid rail.
const HERTZ: Model = Model {
    rail_lateral_stiffness: 0.0,
    normal_contact: Some(NORMAL_HERTZ),
};

/// [`run_newton`] on `model`.
fn run_newton_on(
    model: Model,
    newton_mode: i32,
    speed: f64,
    grade: i32,
    irregularity: i32,
    distance: f64,
    mu: f64,
) -> Summary {
    let base = case(speed, grade, irregularity, mu);
    let parameters = Parameters {
        newton_mode,
        rail_lateral_stiffness: model.rail_lateral_stiffness,
        normal_contact: model.normal_contact.unwrap_or(base.normal_contact),
        ..base
    };
    run_parameters(&parameters, distance)
}

/// One study case of the table on the default model.
fn case(speed: f64, grade: i32, irregularity: i32, mu: f64) -> Parameters {
    Parameters {
        speed,
        grade,
        rail_irregularity: irregularity,
        mu,
        ..Parameters::default()
    }
}

fn run_parameters(parameters: &Parameters, distance: f64) -> Summary {
    let (speed, grade, irregularity) = (
        parameters.speed,
        parameters.grade,
        parameters.rail_irregularity,
    );
    let mut sim = Simulation::new(parameters, &resources()).expect("simulation");
    let h = parameters.internal_step;
    let n = (distance / speed / h).round() as usize;
    let mut peak_normal = 0.0f64;
    for _ in 0..n {
        // One internal step per call, so every step's normal force is seen.
        match sim.do_step(h) {
            Ok(StepOutcome::Continue) => {}
            other => panic!("{speed} m/s grade {grade} irregularity {irregularity}: {other:?}"),
        }
        for w in sim.outputs().wheel.iter().flatten() {
            peak_normal = peak_normal.max(w.normal);
        }
    }
    let o = sim.outputs();
    let v = sim.assessment().verdicts();
    let verdicts = [
        v.nadal,
        v.weinstock,
        v.british,
        v.japanese,
        v.china,
        v.north_america,
    ]
    .map(|x| (x.tripped, x.first_time));
    Summary {
        max_qp: o.max_qp,
        max_unloading: o.max_unloading,
        max_sum_qp: o.max_sum_qp,
        peak_normal,
        max_body_az: o.max_body_az,
        max_body_ay: o.max_body_ay,
        verdicts,
        time: sim.time(),
    }
}

/// Relative difference of `fast` from `reference`, against `floor` where the reference is
/// smaller than that (a Q/P of 1e-4 on similar rails, where there is no lateral motion, is
/// noise of the same size in both).
fn deviation(fast: f64, reference: f64, floor: f64) -> f64 {
    (fast - reference).abs() / reference.abs().max(floor)
}

/// Compares one case, prints its table rows, and returns the failures (empty if it holds).
fn compare(speed: f64, grade: i32, irregularity: i32, distance: f64) -> Vec<String> {
    let fast = run(CREEP_FASTSIM_TABLE, speed, grade, irregularity, distance);
    let reference = run(CREEP_FASTSIM, speed, grade, irregularity, distance);
    compare_summaries(&fast, &reference, speed, grade, irregularity, distance)
}

fn compare_summaries(
    fast: &Summary,
    reference: &Summary,
    speed: f64,
    grade: i32,
    irregularity: i32,
    distance: f64,
) -> Vec<String> {
    assert_eq!(fast.time, reference.time);
    let case = format!(
        "{speed} m/s, grade {grade}, {}",
        if irregularity == 1 {
            "similar"
        } else {
            "dissimilar"
        }
    );
    // Floors: Q/P and dP/P0 are ratios of order 0.1-1 (1e-3 is 0.1 % of a Q/P of 1), the
    // normal force is 33 kN static, the body accelerations are of order 0.1-1 m/s^2.
    let quantities = [
        ("max Q/P", fast.max_qp, reference.max_qp, 1e-3),
        (
            "max dP/P0",
            fast.max_unloading,
            reference.max_unloading,
            1e-3,
        ),
        ("max sum Q/P", fast.max_sum_qp, reference.max_sum_qp, 1e-3),
        ("peak N (N)", fast.peak_normal, reference.peak_normal, 1.0),
        (
            "max body az (m/s2)",
            fast.max_body_az,
            reference.max_body_az,
            1e-3,
        ),
        (
            "max body ay (m/s2)",
            fast.max_body_ay,
            reference.max_body_ay,
            1e-3,
        ),
    ];
    let mut failures = Vec::new();
    let mut cells = Vec::new();
    for (name, f, r, floor) in quantities {
        let d = deviation(f, r, floor);
        cells.push(format!(
            "{r:.4} / {f:.4} ({:+.2} %)",
            100.0 * (f - r) / r.abs().max(floor)
        ));
        if d.is_nan() || d > 0.01 {
            failures.push(format!(
                "{case}: {name} {f} against {r} ({:.2} %)",
                100.0 * d
            ));
        }
    }
    let mut verdicts = Vec::new();
    for (k, name) in VERDICTS.iter().enumerate() {
        let (ft, ftime) = fast.verdicts[k];
        let (rt, rtime) = reference.verdicts[k];
        if ft != rt {
            failures.push(format!("{case}: {name} tripped {ft} against {rt}"));
        }
        if rt || ft {
            verdicts.push(format!("{name} {rtime:.4} / {ftime:.4} s"));
            // The first trip time: within 1 % of the time run, as the maxima are.
            let run_time = distance / speed;
            if ft == rt && (ftime - rtime).abs() > 0.01 * run_time {
                failures.push(format!(
                    "{case}: {name} first tripped at {ftime} s against {rtime} s"
                ));
            }
        }
    }
    println!(
        "| {case} | {} | {} |",
        cells.join(" | "),
        if verdicts.is_empty() {
            "none".to_string()
        } else {
            verdicts.join(", ")
        }
    );
    failures
}

fn header() {
    header_for("reference FASTSIM / fast default (table)");
}

fn header_for(cells: &str) {
    println!(
        "| case | max Q/P | max dP/P0 | max sum Q/P | peak N (N) | max body az (m/s2) | \
         max body ay (m/s2) | tripped: first time (s) |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    println!("(each cell: {cells}, and the deviation)");
}

/// The fast Newton iteration against the reference on one case.
fn compare_newton(speed: f64, grade: i32, irregularity: i32, distance: f64) -> Vec<String> {
    compare_newton_mode(NEWTON_FAST, speed, grade, irregularity, distance)
}

/// The Newton iteration `newton_mode` against the reference on one case.
fn compare_newton_mode(
    newton_mode: i32,
    speed: f64,
    grade: i32,
    irregularity: i32,
    distance: f64,
) -> Vec<String> {
    let fast = run_newton(newton_mode, speed, grade, irregularity, distance, 0.5);
    let reference = run_newton(NEWTON_REFERENCE, speed, grade, irregularity, distance, 0.5);
    compare_summaries(&fast, &reference, speed, grade, irregularity, distance)
}

/// The benchmark's case (40 m/s, grade 4, dissimilar), 100 m: `newton_mode` on `model`
/// against the reference iteration on `reference_model`, as [`compare_summaries`] finds them.
fn bench_case_failures(model: Model, newton_mode: i32, reference_model: Model) -> Vec<String> {
    let fast = run_newton_on(model, newton_mode, 40.0, 4, 2, 100.0, 0.5);
    let reference = run_newton_on(reference_model, NEWTON_REFERENCE, 40.0, 4, 2, 100.0, 0.5);
    compare_summaries(&fast, &reference, 40.0, 4, 2, 100.0)
}

/// The failures of a comparison that are about maxima.
fn maxima_failures(failures: &[String]) -> Vec<String> {
    failures
        .iter()
        .filter(|f| !(f.contains(" tripped ") || f.contains(" first tripped ")))
        .cloned()
        .collect()
}

#[test]
fn the_rail_head_newton_iteration_is_the_default() {
    // `newton_mode` 6 holds the comparison below (docs/performance.md, session 10) with fewer
    // residuals than 5 (the default of session 9, which holds it too); 7 is 6 on the rigid
    // rail, bit for bit (tests/rail_flexibility.rs), and on the flexible rail holds the same
    // comparison at less than half the cost (session 11), so it is the default.
    assert_eq!(Parameters::default().newton_mode, NEWTON_RAIL_HEADS);
}

#[test]
fn fast_newton_keeps_maxima_and_verdicts_on_a_short_run() {
    // The benchmark's case (40 m/s, grade 4, dissimilar), 100 m: the wheel unloads fully
    // (dP/P0 = 1) and British trips at 1.27 s; the fast iteration must give the reference's
    // maxima within 1 % and the same verdicts and first trip times.
    header_for("reference Newton iteration / newton_mode 1");
    let failures = compare_newton(40.0, 4, 2, 100.0);
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
#[ignore = "24 runs of 200 m, several minutes; scripts/accuracy-table"]
fn fast_newton_against_the_reference_over_the_study_cases() {
    // The table for the fast Newton iteration (`newton_mode` = 1).
    header_for("reference Newton iteration / newton_mode 1");
    newton_table_against_the_reference(NEWTON_FAST);
}

/// The table for one Newton iteration over the study cases (grades 1 and 4, similar
/// and dissimilar, 40 and 100 m/s, 200 m): every maximum within 1 % of the reference's and
/// every verdict and first trip time the same. A case whose reference does not reproduce its
/// own maxima within 1 % when mu changes in its last bits (0.5 (1 + 4 eps)) is chaotic at
/// round-off level: its maxima are printed (the row after it: the reference against itself so
/// perturbed) but only its verdicts and first trip times are asserted.
fn newton_table_against_the_reference(newton_mode: i32) {
    newton_table_over(newton_mode, &[1, 4], &[40.0, 100.0], true);
}

/// [`newton_table_against_the_reference`] over `grades` x similar, dissimilar x `speeds`; with
/// `assert_maxima` false only the verdicts and first trip times are asserted (the maxima printed).
fn newton_table_over(newton_mode: i32, grades: &[i32], speeds: &[f64], assert_maxima: bool) {
    newton_table_on(RIGID, newton_mode, grades, speeds, assert_maxima, false);
}

/// [`newton_table_over`] on `model`; with `own_noise` a case also counts as chaotic where the
/// compared iteration's own maxima move by more than 1 % when mu changes in its last bits.
fn newton_table_on(
    model: Model,
    newton_mode: i32,
    grades: &[i32],
    speeds: &[f64],
    assert_maxima: bool,
    own_noise: bool,
) {
    let mut failures = Vec::new();
    let mut chaotic = Vec::new();
    for &grade in grades {
        for irregularity in [1, 2] {
            for &speed in speeds {
                let run =
                    |mode, mu| run_newton_on(model, mode, speed, grade, irregularity, 200.0, mu);
                let perturbed_mu = 0.5 * (1.0 + 4.0 * f64::EPSILON);
                let reference = run(NEWTON_REFERENCE, 0.5);
                let compare = |summary: &Summary, against: &Summary| {
                    compare_summaries(summary, against, speed, grade, irregularity, 200.0)
                };
                let fast = run(newton_mode, 0.5);
                let found = compare(&fast, &reference);
                let mut noise = compare(&run(NEWTON_REFERENCE, perturbed_mu), &reference);
                if own_noise {
                    noise.extend(compare(&run(newton_mode, perturbed_mu), &fast));
                }
                if assert_maxima && maxima_failures(&noise).is_empty() {
                    failures.extend(found);
                } else {
                    chaotic.extend(maxima_failures(&noise));
                    failures.extend(verdict_failures(found));
                }
            }
        }
    }
    for c in &chaotic {
        println!("round-off alone moves: {c}");
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn bounded_newton_keeps_maxima_and_verdicts_on_a_short_run() {
    // As `fast_newton_keeps_maxima_and_verdicts_on_a_short_run`, for the bounded prediction
    // (`newton_mode` = 4): the benchmark's case, 100 m, maxima within 1 % and the same
    // verdicts and first trip times as the reference.
    header_for("reference Newton iteration / bounded prediction");
    let failures = compare_newton_mode(NEWTON_BOUNDED, 40.0, 4, 2, 100.0);
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
#[ignore = "24 runs of 200 m, several minutes; scripts/accuracy-table"]
fn bounded_newton_against_the_reference_over_the_study_cases() {
    // The table for the bounded prediction (`newton_mode` = 4), with the rule of
    // `newton_table_against_the_reference`.
    header_for("reference Newton iteration / bounded prediction");
    newton_table_against_the_reference(NEWTON_BOUNDED);
}

#[test]
fn load_scaled_bounded_newton_keeps_maxima_and_verdicts_on_a_short_run() {
    // As `bounded_newton_keeps_maxima_and_verdicts_on_a_short_run`, for `newton_mode` = 5
    // (the bounded prediction with its predicted residual within 1e-4 of the static wheel
    // load, 3.3 N, instead of 1 N).
    header_for("reference Newton iteration / newton_mode 5");
    let failures = compare_newton_mode(NEWTON_BOUNDED_LOAD, 40.0, 4, 2, 100.0);
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
#[ignore = "24 runs of 200 m, about a minute; scripts/accuracy-table"]
fn load_scaled_bounded_newton_against_the_reference_over_the_study_cases() {
    // The table for `newton_mode` = 5, with the rule of
    // `newton_table_against_the_reference`.
    header_for("reference Newton iteration / newton_mode 5");
    newton_table_against_the_reference(NEWTON_BOUNDED_LOAD);
}

#[test]
#[ignore = "108 runs of 200 m, about 4 minutes; the sweep of docs/performance.md, session 9"]
fn load_scaled_bounded_newton_against_the_reference_over_every_grade() {
    // Beyond the table: grades 1-6, 40, 70 and 100 m/s, similar and dissimilar: every
    // verdict and first trip time asserted, the maxima printed (measured: all within 0.4 % but
    // flange impacts at wheel lifts on dissimilar grades 1-2 at 70-100 m/s, e.g. peak N at
    // 70 m/s grade 1 +1.21 %, where mode 4 gives +1.30 %; docs/performance.md, session 9).
    header_for("reference Newton iteration / newton_mode 5");
    newton_table_over(
        NEWTON_BOUNDED_LOAD,
        &[1, 2, 3, 4, 5, 6],
        &[40.0, 70.0, 100.0],
        false,
    );
}

#[test]
fn switching_damping_newton_keeps_maxima_and_verdicts_on_a_short_run() {
    // As `load_scaled_bounded_newton_keeps_maxima_and_verdicts_on_a_short_run`, for
    // `newton_mode` = 6 (mode 5 with the suspension's switching damping in the iteration
    // matrix and the contraction bound 0.02 with a 0.1-s memory of measured rates).
    header_for("reference Newton iteration / newton_mode 6");
    let failures = compare_newton_mode(NEWTON_SWITCHING, 40.0, 4, 2, 100.0);
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
#[ignore = "24 runs of 200 m, about a minute; scripts/accuracy-table"]
fn switching_damping_newton_against_the_reference_over_the_study_cases() {
    // The table for `newton_mode` = 6, with the rule of
    // `newton_table_against_the_reference`.
    header_for("reference Newton iteration / newton_mode 6");
    newton_table_against_the_reference(NEWTON_SWITCHING);
}

#[test]
#[ignore = "108 runs of 200 m, about 4 minutes; the sweep of docs/performance.md, session 10"]
fn switching_damping_newton_against_the_reference_over_every_grade() {
    // As `load_scaled_bounded_newton_against_the_reference_over_every_grade`, for mode 6:
    // every verdict and first trip time asserted, the maxima printed.
    header_for("reference Newton iteration / newton_mode 6");
    newton_table_over(
        NEWTON_SWITCHING,
        &[1, 2, 3, 4, 5, 6],
        &[40.0, 70.0, 100.0],
        false,
    );
}

/// The cases, (speed m/s, grade, irregularity) in the tables' order: grades 1 and 4,
/// similar and dissimilar, 40 and 100 m/s.
fn study_cases() -> impl Iterator<Item = (f64, i32, i32)> {
    [1, 4].into_iter().flat_map(|grade| {
        [1, 2]
            .into_iter()
            .flat_map(move |irregularity| [40.0, 100.0].map(|speed| (speed, grade, irregularity)))
    })
}

/// One case's 200-m run of a model with an iteration and a friction coefficient.
fn run_case(speed: f64, grade: i32, irregularity: i32) -> impl Fn(Model, i32, f64) -> Summary {
    move |model, mode, mu| run_newton_on(model, mode, speed, grade, irregularity, 200.0, mu)
}

/// One case's comparison of two summaries (`compare_summaries`).
fn compare_case(
    speed: f64,
    grade: i32,
    irregularity: i32,
) -> impl Fn(&Summary, &Summary) -> Vec<String> {
    move |summary, against| compare_summaries(summary, against, speed, grade, irregularity, 200.0)
}

/// The strips with one 0.5-mm strip per tread interval (`normal_contact` 4) on `rail`.
const fn wide_tread(rail_lateral_stiffness: f64) -> Model {
    Model {
        rail_lateral_stiffness,
        normal_contact: Some(NORMAL_STRIPS_WIDE_TREAD),
    }
}

/// The table of `normal_contact` 4 with the default iteration against the reference (the
/// default strips, two per tread interval, and the reference iteration) on the same rail, over
/// the cases (grades 1 and 4, similar and dissimilar, 40 and 100 m/s, 200 m), with the
/// rule of [`newton_table_against_the_reference`] but one: on similar rails max Q/P and max sum
/// Q/P are printed, not asserted. There they are the ratio of a lifting wheel (dP/P0 = 1 in
/// every such case), whose vanishing patch the strips do not resolve at any width: the
/// reference's own values move by up to 30 % when its tread strips are cut finer (0.17 and
/// 0.10 mm instead of 0.25; docs/performance.md, session 14) while every other maximum of it
/// stays within 0.03 %. On the flexible rail one first trip time moves (measured: British by
/// unloading at 40 m/s, grade 4, dissimilar, 1.2688 s in the reference, 1.7433 s here, where
/// the reference with finer strips keeps 1.2688 s: a dP/P0 peak at the 0.6 limit that the
/// wide strips leave just below it, max dP/P0 0.7919 against 0.7918), so there at most one
/// first trip time may differ; whether each criterion trips may not, anywhere.
fn wide_tread_table(rail_lateral_stiffness: f64) {
    let (wide, fine) = (
        wide_tread(rail_lateral_stiffness),
        Model {
            rail_lateral_stiffness,
            normal_contact: None,
        },
    );
    let mut failures = Vec::new();
    let (mut unresolved, mut moved) = (Vec::new(), Vec::new());
    let flexible = rail_lateral_stiffness > 0.0;
    for (speed, grade, irregularity) in study_cases() {
        let (run, compare) = (
            run_case(speed, grade, irregularity),
            compare_case(speed, grade, irregularity),
        );
        let reference = run(fine, NEWTON_REFERENCE, 0.5);
        let found = compare(&run(wide, NEWTON_RAIL_HEADS, 0.5), &reference);
        let perturbed = run(fine, NEWTON_REFERENCE, 0.5 * (1.0 + 4.0 * f64::EPSILON));
        let noise = compare(&perturbed, &reference);
        // Chaotic at round-off (the reference's maxima move beyond 1 % with mu in its
        // last bits): its verdicts alone, as in the other tables.
        let chaotic = !maxima_failures(&noise).is_empty();
        for f in found {
            let verdict = !verdict_failures(vec![f.clone()]).is_empty();
            let lift_ratio =
                irregularity == 1 && (f.contains(" max Q/P ") || f.contains(" max sum Q/P "));
            // On the flexible rail a first trip time may move (the one measured: module
            // docs of `wide_tread_table`); that a criterion trips or not may not.
            let moved_trip = flexible && f.contains(" first tripped ");
            if moved_trip {
                moved.push(f);
            } else if verdict || !(chaotic || lift_ratio) {
                failures.push(f);
            } else {
                unresolved.push(f);
            }
        }
    }
    for u in &unresolved {
        println!("not asserted: {u}");
    }
    for m in &moved {
        println!("moved: {m}");
    }
    assert!(failures.is_empty(), "{failures:#?}");
    // The one first trip time known to move (measured, session 14): at most that one.
    assert!(moved.len() <= 1, "{moved:#?}");
}

#[test]
fn wide_tread_strips_keep_maxima_and_verdicts_on_a_short_run() {
    // `normal_contact` 4 with the default iteration against the reference (the default strips,
    // the reference iteration) on the benchmark's case, 100 m: maxima within 1 % and the same
    // verdicts and first trip times (measured over 200 m: within 0.22 %).
    header_for("reference (strips, newton_mode 2) / normal_contact 4, newton_mode 7");
    let failures = bench_case_failures(wide_tread(0.0), NEWTON_RAIL_HEADS, RIGID);
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
#[ignore = "24 runs of 200 m, about two minutes; scripts/accuracy-table"]
fn wide_tread_strips_against_the_reference_over_the_study_cases() {
    header_for("reference (strips, newton_mode 2) / normal_contact 4, newton_mode 7");
    wide_tread_table(0.0);
}

#[test]
#[ignore = "24 runs of 200 m on the flexible rail, a few minutes; scripts/accuracy-table"]
fn wide_tread_strips_on_the_flexible_rail_over_the_study_cases() {
    header_for("reference (strips, newton_mode 2) / normal_contact 4, newton_mode 7, 3e7 N/m");
    wide_tread_table(3.0e7);
}

/// The strips of `normal_contact` `model` on a rail of lateral stiffness `rail` (0: rigid).
const fn strips(normal_contact: i32, rail_lateral_stiffness: f64) -> Model {
    Model {
        rail_lateral_stiffness,
        normal_contact: Some(normal_contact),
    }
}

/// `found` with `newton_mode` against the converged quadrature (`normal_contact` 6, strips of
/// 0.05 mm, with the reference iteration) on the same rail, over the cases (grades 1
/// and 4, similar and dissimilar, 40 and 100 m/s, 200 m): every verdict and first trip time
/// identical and every maximum within 1 % (`compare_summaries`), but where the converged
/// run is itself chaotic at round-off (its maxima move beyond 1 % with mu in its last bits:
/// the verdicts alone, as in every table) and, with `lift` = Some(tolerance), the max Q/P and
/// max sum Q/P on similar rails, there the ratios of a lifting wheel (dP/P0 = 1 in each such
/// case) whose patch vanishes, held to `tolerance` instead. Prints the rows; returns the
/// failures.
fn converged_table(found: Model, newton_mode: i32, lift: Option<f64>) -> Vec<String> {
    let converged = strips(NORMAL_STRIPS_FINE, found.rail_lateral_stiffness);
    let mut failures = Vec::new();
    for (speed, grade, irregularity) in study_cases() {
        let (run, compare) = (
            run_case(speed, grade, irregularity),
            compare_case(speed, grade, irregularity),
        );
        let reference = run(converged, NEWTON_REFERENCE, 0.5);
        let summary = run(found, newton_mode, 0.5);
        let found = compare(&summary, &reference);
        let perturbed = run(
            converged,
            NEWTON_REFERENCE,
            0.5 * (1.0 + 4.0 * f64::EPSILON),
        );
        let chaotic = !maxima_failures(&compare(&perturbed, &reference)).is_empty();
        for f in found {
            let verdict = !verdict_failures(vec![f.clone()]).is_empty();
            let lift_ratio =
                irregularity == 1 && (f.contains(" max Q/P ") || f.contains(" max sum Q/P "));
            if verdict || !(chaotic || lift_ratio && lift.is_some()) {
                failures.push(f);
            } else if chaotic {
                println!("chaotic, not asserted: {f}");
            } else {
                println!("lift ratio, held to {lift:?}: {f}");
            }
        }
        if let (Some(tolerance), 1, false) = (lift, irregularity, chaotic) {
            for (what, value, against) in [
                ("max Q/P", summary.max_qp, reference.max_qp),
                ("max sum Q/P", summary.max_sum_qp, reference.max_sum_qp),
            ] {
                if deviation(value, against, 1e-3) > tolerance {
                    failures.push(format!(
                        "{speed} m/s, grade {grade}, similar: {what} {value} against {against}"
                    ));
                }
            }
        }
    }
    failures
}

/// `normal_contact` 5 with the default iteration on `rail` against the converged strips
/// ([`converged_table`]), the similar rails' lift ratios held to 10 %.
fn parabolic_table(rail_lateral_stiffness: f64) {
    let failures = converged_table(
        strips(NORMAL_STRIPS_PARABOLIC, rail_lateral_stiffness),
        NEWTON_RAIL_HEADS,
        Some(0.1),
    );
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn parabolic_strips_keep_the_converged_maxima_and_verdicts_on_a_short_run() {
    // `normal_contact` 5 with the default iteration against the converged quadrature (the
    // strips of 0.05 mm, the reference iteration) on the benchmark's case, 100 m: maxima
    // within 1 % and the same verdicts and first trip times.
    header_for("converged (strips of 0.05 mm, newton_mode 2) / normal_contact 5, newton_mode 7");
    let failures = bench_case_failures(
        strips(NORMAL_STRIPS_PARABOLIC, 0.0),
        NEWTON_RAIL_HEADS,
        strips(NORMAL_STRIPS_FINE, 0.0),
    );
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
#[ignore = "40 runs of 200 m, about four minutes; scripts/accuracy-table"]
fn parabolic_strips_against_the_converged_strips_over_the_study_cases() {
    header_for("converged (strips of 0.05 mm, newton_mode 2) / normal_contact 5, newton_mode 7");
    // Measured (session 15): every verdict and first trip time of the converged strips, the
    // maxima on dissimilar rails within 0.31 %, the body accelerations within 0.02 %; the
    // similar rails' lift ratios within 6.3 % (max Q/P at 40 m/s, grade 1), where the
    // reference strips of every other table are off them by up to 16 %.
    parabolic_table(0.0);
}

#[test]
#[ignore = "40 runs of 200 m on the flexible rail, about ten minutes; scripts/accuracy-table"]
fn parabolic_strips_on_the_flexible_rail_against_the_converged_strips() {
    header_for(
        "converged (strips of 0.05 mm, newton_mode 2) / normal_contact 5, newton_mode 7, 3e7 N/m",
    );
    parabolic_table(3.0e7);
}

#[test]
#[ignore = "40 runs of 200 m, about four minutes; scripts/accuracy-table"]
fn default_strips_against_the_converged_strips_over_the_study_cases() {
    // The reference of every other table (the default strips, the reference iteration)
    // against the converged quadrature: how far the reference itself is from it. Printed;
    // only its verdicts are asserted (measured, session 15: at 100 m/s grade 4 dissimilar,
    // a flange impact, max Q/P 2.0 %, max sum Q/P 1.9 % and max body ay 1.7 % off; on
    // similar rails the lift ratios by up to 16 %).
    header_for("converged (strips of 0.05 mm, newton_mode 2) / normal_contact 3, newton_mode 2");
    let failures = converged_table(strips(NORMAL_STRIPS, 0.0), NEWTON_REFERENCE, None);
    for f in &failures {
        println!("the reference off the converged strips: {f}");
    }
    let verdicts = verdict_failures(failures);
    assert!(verdicts.is_empty(), "{verdicts:#?}");
}

/// The flexible rail of docs/wagon.md (a UIC60 rail on its fastenings, 3e7 N/m per wheel),
/// with the default contact.
const FLEXIBLE_RAIL: Model = Model {
    rail_lateral_stiffness: 3.0e7,
    normal_contact: None,
};

#[test]
fn rail_head_newton_keeps_maxima_and_verdicts_on_a_short_run() {
    // `newton_mode` 7 on the flexible rail: the rail heads' deflections are Newton unknowns
    // (rail_heads.rs) where the reference solves them inside every residual to 1e-6 N; the
    // same equations, so the same rule as the rigid rail's modes: maxima within 1 % of the
    // reference iteration on the same rail, verdicts and first trip times identical.
    header_for("reference Newton iteration / newton_mode 7, flexible rail 3e7 N/m");
    let failures = bench_case_failures(FLEXIBLE_RAIL, NEWTON_RAIL_HEADS, FLEXIBLE_RAIL);
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
#[ignore = "24 runs of 200 m on the flexible rail, a few minutes; scripts/accuracy-table"]
fn rail_head_newton_against_the_reference_over_the_study_cases() {
    // The table for `newton_mode` = 7 on the flexible rail (3e7 N/m), with the rule of
    // `newton_table_against_the_reference`: the reference is the reference iteration on the
    // same rail (its deflections solved inside each residual).
    header_for("reference Newton iteration / newton_mode 7, flexible rail 3e7 N/m");
    newton_table_on(
        FLEXIBLE_RAIL,
        NEWTON_RAIL_HEADS,
        &[1, 4],
        &[40.0, 100.0],
        true,
        false,
    );
}

#[test]
#[ignore = "24 runs of 200 m on the flexible rail, a few minutes; scripts/accuracy-table"]
fn switching_damping_newton_on_the_flexible_rail_over_the_study_cases() {
    // The same table for `newton_mode` = 6 (the deflections solved inside each residual), the
    // default on the flexible rail before mode 7: what mode 7's figures compare with.
    header_for("reference Newton iteration / newton_mode 6, flexible rail 3e7 N/m");
    newton_table_on(
        FLEXIBLE_RAIL,
        NEWTON_SWITCHING,
        &[1, 4],
        &[40.0, 100.0],
        true,
        false,
    );
}

#[test]
fn hertz_default_keeps_maxima_and_verdicts_on_a_short_run() {
    // The paper's configuration (Hertz at each minimum's deepest point, rigid rail): the
    // default iteration with its vertex refinement of the contact search (`newton_mode` 7,
    // `Refine::FromVertex`) against the reference iteration with the bracketed refinement
    // (`newton_mode` 2): the benchmark's case, 100 m, maxima within 1 %, the same verdicts and
    // first trip times (200 m measured: every maximum within 0.01 %; over the study cases within
    // 0.1 % where round-off does not move them, docs/performance.md).
    header_for("reference Newton iteration / newton_mode 7, Hertz");
    let fast = run_newton_on(HERTZ, NEWTON_RAIL_HEADS, 40.0, 4, 2, 100.0, 0.5);
    let reference = run_newton_on(HERTZ, NEWTON_REFERENCE, 40.0, 4, 2, 100.0, 0.5);
    let failures = compare_summaries(&fast, &reference, 40.0, 4, 2, 100.0);
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
#[ignore = "40 runs of 200 m with Hertz, a few minutes; scripts/accuracy-table"]
fn hertz_default_against_the_reference_over_the_study_cases() {
    // The table on the paper's configuration, with the rule of
    // `newton_table_against_the_reference` and one more noise floor: a Hertz patch that jumps
    // from the flange to its root (a 10-100 kN step of the normal force) makes the dissimilar
    // cases' flange-impact maxima sensitive to the contact search's last digits, so a case is
    // also chaotic where the default's own maxima move by more than 1 % with mu in its last
    // bits (40 m/s grade 1 dissimilar: its peak N 131.6 kN, 182.9 kN so perturbed; the
    // reference's is 115.7 kN, and 270.4 kN with its bracketed search's tolerance 1e-9 m
    // instead of 1e-7 m, docs/performance.md, session 12). There only the verdicts and first
    // trip times are asserted.
    header_for("reference Newton iteration / newton_mode 7, Hertz");
    newton_table_on(
        HERTZ,
        NEWTON_RAIL_HEADS,
        &[1, 4],
        &[40.0, 100.0],
        true,
        true,
    );
}

#[test]
fn closed_form_adhesion_is_the_default() {
    // `creep_model` 3 holds the comparison (every maximum within 0.00 % outside the chaotic
    // case, docs/performance.md, session 9) with 6-10 % fewer instructions per step: FASTSIM's
    // forces to round-off, so it is the default; FASTSIM per patch (1) stays the reference.
    assert_eq!(Parameters::default().creep_model, CREEP_FASTSIM_TABLE);
}

/// The failures of a comparison that are about verdicts (tripped or not, first trip time).
fn verdict_failures(failures: Vec<String>) -> Vec<String> {
    failures
        .into_iter()
        .filter(|f| f.contains(" tripped ") || f.contains(" first tripped "))
        .collect()
}

#[test]
fn tabulated_creep_keeps_maxima_and_verdicts_on_a_short_run() {
    // The benchmark's case (40 m/s, grade 4, dissimilar), 100 m: the wheel unloads fully
    // (dP/P0 = 1) and British trips at 1.27 s; `creep_model` 3 (the closed-form full-adhesion
    // case, 60 % of the tread patches of this run, examples/creep_range.rs) must give
    // FASTSIM's maxima within 1 % and the same verdicts and first trip times.
    header();
    let failures = compare(40.0, 4, 2, 100.0);
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
#[ignore = "24 runs of 200 m, about a minute; scripts/accuracy-table"]
fn tabulated_creep_against_fastsim_over_the_study_cases() {
    // The table for `creep_model` 3 against FASTSIM, with the rule of
    // `newton_table_against_the_reference`: every maximum within 1 % and every verdict and
    // first trip time the same, except that a case whose reference moves beyond 1 % under a
    // round-off change of mu (0.5 (1 + 4 eps)) asserts only its verdicts (measured, session
    // 9: the closed-form full-adhesion case is FASTSIM's force to round-off, and the maxima
    // hold to 0.00 % everywhere but the chaotic 100 m/s grade 1 dissimilar case).
    header();
    let mut failures = Vec::new();
    let mut chaotic = Vec::new();
    for grade in [1, 4] {
        for irregularity in [1, 2] {
            for speed in [40.0, 100.0] {
                let reference = run(CREEP_FASTSIM, speed, grade, irregularity, 200.0);
                let compare = |summary: &Summary| {
                    compare_summaries(summary, &reference, speed, grade, irregularity, 200.0)
                };
                let found = compare(&run(CREEP_FASTSIM_TABLE, speed, grade, irregularity, 200.0));
                let noise = compare(&run_with(
                    CREEP_FASTSIM,
                    speed,
                    grade,
                    irregularity,
                    200.0,
                    0.5 * (1.0 + 4.0 * f64::EPSILON),
                ));
                if maxima_failures(&noise).is_empty() {
                    failures.extend(found);
                } else {
                    chaotic.extend(maxima_failures(&noise));
                    for f in maxima_failures(&found) {
                        println!("beyond 1 % in a chaotic case: {f}");
                    }
                    failures.extend(verdict_failures(found));
                }
            }
        }
    }
    for c in &chaotic {
        println!("round-off alone moves: {c}");
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
#[ignore = "8 runs of 200 m; the noise floor of the comparison"]
fn round_off_sensitivity_of_the_maxima() {
    // The reference against itself with mu changed in its last bits (0.5 (1 + 4 eps)): what a
    // change of the numerics at round-off level does to the maxima over 200 m. Measured on
    // today's track (session 9): no change in 4 digits except at 100 m/s grade 1 dissimilar,
    // which is chaotic at that level (sum Q/P -3.2 % with newton_mode 5, max Q/P -16.8 % with
    // mode 4); the comparisons above
    // assert only the verdicts of such a case. Asserted here: every verdict and first trip
    // time holds under round-off, and the maxima of every case but that one within 1 %.
    header();
    let mut failures = Vec::new();
    for grade in [1, 4] {
        for speed in [40.0, 100.0] {
            let perturbed = run_with(
                CREEP_FASTSIM,
                speed,
                grade,
                2,
                200.0,
                0.5 * (1.0 + 4.0 * f64::EPSILON),
            );
            let reference = run(CREEP_FASTSIM, speed, grade, 2, 200.0);
            let found = compare_summaries(&perturbed, &reference, speed, grade, 2, 200.0);
            if grade == 1 && speed == 100.0 {
                for f in maxima_failures(&found) {
                    println!("round-off alone moves: {f}");
                }
                failures.extend(verdict_failures(found));
            } else {
                failures.extend(found);
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
