//! The one source of truth for the FMU's interface: one row per variable.
//!
//! The value-reference dispatch (fmi2Get*/fmi2Set*), modelDescription.xml (ModelVariables,
//! UnitDefinitions, TypeDefinitions, ModelStructure) and the GUID all follow from
//! [`variables`]. The value reference of a row is its position in the table.
//!
//! To add a parameter: add the field to `model::simulation::Parameters` (with its default
//! and its check in `validate`), then one `Variable::parameter(..)` row below.
//! To add an output: add the field to `Outputs`, then one `Variable::output(..)` row, or
//! one loop of rows for an indexed family (the row's `index` is passed to the getter):
//! ```text
//! for i in 0..4 { rows.push(Variable::output(format!("wheelset[{}].left.N", i + 1),
//!     Type::Real(Some(&FORCE)), "normal force on the left wheel, N", i,
//!     Getter::Real(|o, i| o.left_n[i]))); }
//! ```

pub use fmi2_adapter::table::{
    base, format_real, Binding, DeclaredType, Getter, InputAccess, ParameterAccess, Type, Unit,
};

use crate::model::inputs;
use crate::model::simulation::{self, Outputs};

/// A row of RailWagon's table (the adapter's row over [`simulation::Simulation`]).
pub type Variable = fmi2_adapter::Variable<simulation::Simulation>;

/// Metre.
pub static METRE: Unit = Unit {
    name: "m",
    base: base(0, 1, 0, 0),
    display: &[("mm", 1000.0, 0.0), ("km", 0.001, 0.0)],
};
/// Metre per second; km/h is the field's display unit (1 m/s = 3.6 km/h).
pub static METRE_PER_SECOND: Unit = Unit {
    name: "m/s",
    base: base(0, 1, -1, 0),
    display: &[("km/h", 3.6, 0.0)],
};
/// Dimensionless ratio.
pub static ONE: Unit = Unit {
    name: "1",
    base: base(0, 0, 0, 0),
    display: &[],
};
/// Newton (wheel-rail forces, once the physics lands); 1 N = 0.001 kN.
pub static NEWTON: Unit = Unit {
    name: "N",
    base: base(1, 1, -2, 0),
    display: &[("kN", 0.001, 0.0)],
};

/// Metre per second squared (accelerations); display in g would need an offset-free factor
/// 1/9.81, which FMI allows.
pub static METRE_PER_SECOND_SQUARED: Unit = Unit {
    name: "m/s2",
    base: base(0, 1, -2, 0),
    display: &[("g", 1.0 / 9.81, 0.0)],
};
/// Radian; mrad and deg for display.
pub static RADIAN: Unit = Unit {
    name: "rad",
    base: base(0, 0, 0, 1),
    display: &[("mrad", 1000.0, 0.0), ("deg", 57.295_779_513_082_32, 0.0)],
};
/// Second; ms for display.
pub static SECOND: Unit = Unit {
    name: "s",
    base: base(0, 0, 1, 0),
    display: &[("ms", 1000.0, 0.0)],
};
/// Acceleration.
pub static ACCELERATION: DeclaredType = DeclaredType {
    name: "Acceleration",
    quantity: "Acceleration",
    unit: &METRE_PER_SECOND_SQUARED,
    display_unit: None,
};
/// Angle.
pub static ANGLE: DeclaredType = DeclaredType {
    name: "Angle",
    quantity: "Angle",
    unit: &RADIAN,
    display_unit: Some("mrad"),
};
/// Time.
pub static TIME: DeclaredType = DeclaredType {
    name: "Time",
    quantity: "Time",
    unit: &SECOND,
    display_unit: None,
};
/// Dimensionless ratio (Q/P, dP/P0, ride indices).
pub static RATIO: DeclaredType = DeclaredType {
    name: "Ratio",
    quantity: "Ratio",
    unit: &ONE,
    display_unit: None,
};
/// Wagon speed.
pub static VELOCITY: DeclaredType = DeclaredType {
    name: "Velocity",
    quantity: "Velocity",
    unit: &METRE_PER_SECOND,
    display_unit: Some("km/h"),
};
/// Distance along the track.
pub static LENGTH: DeclaredType = DeclaredType {
    name: "Length",
    quantity: "Length",
    unit: &METRE,
    display_unit: None,
};
/// Coefficient of friction.
pub static FRICTION_COEFFICIENT: DeclaredType = DeclaredType {
    name: "FrictionCoefficient",
    quantity: "FrictionCoefficient",
    unit: &ONE,
    display_unit: None,
};
/// Newton per metre (the rail's lateral stiffness); MN/m for display.
pub static NEWTON_PER_METRE: Unit = Unit {
    name: "N/m",
    base: base(1, 0, -2, 0),
    display: &[("MN/m", 1e-6, 0.0)],
};
/// Translational stiffness.
pub static STIFFNESS: DeclaredType = DeclaredType {
    name: "TranslationalSpringConstant",
    quantity: "TranslationalSpringConstant",
    unit: &NEWTON_PER_METRE,
    display_unit: Some("MN/m"),
};
/// Newton metre (moments on the car body); kN.m for display.
pub static NEWTON_METRE: Unit = Unit {
    name: "N.m",
    base: base(1, 2, -2, 0),
    display: &[("kN.m", 0.001, 0.0)],
};
/// Moment (torque) of a load.
pub static TORQUE: DeclaredType = DeclaredType {
    name: "Torque",
    quantity: "Torque",
    unit: &NEWTON_METRE,
    display_unit: Some("kN.m"),
};
/// A velocity shown in m/s (rail and body vibration velocities).
pub static LINEAR_VELOCITY: DeclaredType = DeclaredType {
    name: "LinearVelocity",
    quantity: "Velocity",
    unit: &METRE_PER_SECOND,
    display_unit: None,
};
/// Radian per second.
pub static RADIAN_PER_SECOND: Unit = Unit {
    name: "rad/s",
    base: base(0, 0, -1, 1),
    display: &[],
};
/// Angular velocity.
pub static ANGULAR_VELOCITY: DeclaredType = DeclaredType {
    name: "AngularVelocity",
    quantity: "AngularVelocity",
    unit: &RADIAN_PER_SECOND,
    display_unit: None,
};
/// Reciprocal metre (curvature).
pub static PER_METRE: Unit = Unit {
    name: "1/m",
    base: base(0, -1, 0, 0),
    display: &[],
};
/// Curvature of the track alignment.
pub static CURVATURE: DeclaredType = DeclaredType {
    name: "Curvature",
    quantity: "Curvature",
    unit: &PER_METRE,
    display_unit: None,
};
/// Force.
pub static FORCE: DeclaredType = DeclaredType {
    name: "Force",
    quantity: "Force",
    unit: &NEWTON,
    display_unit: Some("kN"),
};

fn build() -> Vec<Variable> {
    use ParameterAccess as P;
    let mut rows = vec![
        // ---- parameters ------------------------------------------------------------
        Variable::parameter(
            "speed",
            Type::Real(Some(&VELOCITY)),
            "Wagon speed along the track, m/s (0.1 to 150)",
            // The model's own lower bound (declaring 0 promised a value it refuses).
            Some(simulation::SPEED_MIN),
            Some(simulation::SPEED_MAX),
            P::Real(|p| p.speed, |p, v| p.speed = v),
        ),
        Variable::parameter(
            "grade",
            Type::Integer,
            "Line grade: 0 = ideal track, 1..6 = FRA grades of the paper's Table 2",
            Some(0.0),
            Some(f64::from(simulation::GRADE_MAX)),
            P::Integer(|p| p.grade, |p, v| p.grade = v),
        ),
        Variable::parameter(
            "rail_irregularity",
            Type::Integer,
            "Irregularity of the two rails: 1 = similar, 2 = dissimilar (vertical, eq. 7 on each rail), 3 = coherent (eq. 7 centre-line profile with the FRA cross-level, alignment and gauge of the same class)",
            Some(f64::from(simulation::RAIL_IRREGULARITY_SIMILAR)),
            Some(f64::from(simulation::RAIL_IRREGULARITY_COHERENT)),
            P::Integer(|p| p.rail_irregularity, |p, v| p.rail_irregularity = v),
        ),
        Variable::parameter(
            "seed",
            Type::Integer,
            "Seed of the random rail irregularity: one seed gives one track",
            None,
            None,
            P::Integer(|p| p.seed, |p, v| p.seed = v),
        ),
        Variable::parameter(
            "mu",
            Type::Real(Some(&FRICTION_COEFFICIENT)),
            "Wheel-rail friction coefficient",
            Some(0.0),
            Some(simulation::MU_MAX),
            P::Real(|p| p.mu, |p, v| p.mu = v),
        ),
        Variable::parameter(
            "internal_step",
            Type::Real(Some(&TIME)),
            "Internal Newmark-beta time step, s (paper section 7: 1e-4 s); communication steps need not be multiples of it",
            Some(simulation::INTERNAL_STEP_MIN),
            Some(simulation::INTERNAL_STEP_MAX),
            P::Real(|p| p.internal_step, |p, v| p.internal_step = v),
        ),
        Variable::parameter(
            "amplitude_convention",
            Type::Integer,
            "Irregularity amplitudes: 1 = paper eq. 9, a_k = 2 sqrt(G dw) (variance 2 int G dw); 2 = one-sided a_k = sqrt(2 G dw)",
            Some(f64::from(simulation::AMPLITUDE_PAPER)),
            Some(f64::from(simulation::AMPLITUDE_ONE_SIDED)),
            P::Integer(|p| p.amplitude_convention, |p, v| p.amplitude_convention = v),
        ),
        Variable::parameter(
            "spectrum_unit",
            Type::Integer,
            "Unit of eq. 7's frequency: 1 = cycles per metre (terms cos(2 pi n x + phi), band 0.01-7 cycle/m = wavelengths 0.14-100 m; default), 2 = radians per metre (cos(w x + phi), wavelengths 0.9-628 m, the earlier reading)",
            Some(f64::from(simulation::SPECTRUM_CYCLES_PER_METRE)),
            Some(f64::from(simulation::SPECTRUM_RADIANS_PER_METRE)),
            P::Integer(|p| p.spectrum_unit, |p, v| p.spectrum_unit = v),
        ),
        Variable::parameter(
            "fade_in_length",
            Type::Real(Some(&LENGTH)),
            "Length over which the irregularity ramps in from the leading wheelset's start, m; 0 = no ramp, accepted where the rails under the wagon are level at the start (grade 0, or a track_file that starts level): a synthetic grade 1..6 needs > 0, as a wagon at speed has no static equilibrium on sloping rails (fmi2ExitInitializationMode says so)",
            Some(0.0),
            Some(simulation::FADE_IN_MAX),
            P::Real(|p| p.fade_in_length, |p, v| p.fade_in_length = v),
        ),
        Variable::parameter(
            "track_file",
            Type::String,
            "Measured track CSV (x, left z, right z in m; or x, left z, right z, left y, right y, curvature 1/m, cant m) replacing the synthetic irregularity; it must cover the run; relative to resources/ or absolute; empty for none",
            None,
            None,
            P::String(|p| &p.track_file, |p, v| p.track_file = v.to_owned()),
        ),
        Variable::parameter(
            "vehicle_file",
            Type::String,
            "Vehicle parameter file (key = value), relative to resources/ or absolute",
            None,
            None,
            P::String(|p| &p.vehicle_file, |p, v| p.vehicle_file = v.to_owned()),
        ),
        Variable::parameter(
            "wheel_profile",
            Type::String,
            "Wheel profile file (y, z in mm), relative to resources/ or absolute",
            None,
            None,
            P::String(|p| &p.wheel_profile, |p, v| p.wheel_profile = v.to_owned()),
        ),
        Variable::parameter(
            "rail_profile",
            Type::String,
            "Rail profile file (y, z in mm), relative to resources/ or absolute",
            None,
            None,
            P::String(|p| &p.rail_profile, |p, v| p.rail_profile = v.to_owned()),
        ),
        Variable::parameter(
            "creep_model",
            Type::Integer,
            "Tangential contact model: 1 = FASTSIM (Kalker; the reference), 2 = Polach, 3 = FASTSIM with its full-adhesion case in closed form (the same forces to round-off, fewer instructions; the default)",
            Some(f64::from(simulation::CREEP_FASTSIM)),
            Some(f64::from(simulation::CREEP_FASTSIM_TABLE)),
            P::Integer(|p| p.creep_model, |p, v| p.creep_model = v),
        ),
        Variable::parameter(
            "normal_contact",
            Type::Integer,
            "Normal contact model: 1 = Hertz at the deepest point (eq. 6, the paper's), 2 = semi-Hertzian patch from the real gap (conformal or worn profiles, about 5x slower), 3 = strips, continuous in the wheel's position by construction (default), 4 = strips as 3 with one 0.5-mm strip per tread interval instead of two (about 18 % fewer instructions per step; the verdicts of 3, on the rigid rail also its first trip times, maxima within 0.7 % but the max Q/P of a lifting wheel on similar rails, which no strip width resolves with its midpoint; docs/performance.md), 5 = strips as 4 with each strip's load the integral of the parabola through its interpenetrations at its start, middle and end instead of its midpoint's (resolves the patch edges and a patch narrower than a strip: the verdicts and first trip times of 6, its maxima on dissimilar rails within 0.31 % on the rigid rail and 0.94 % on the flexible one where 3 is off by up to 2 %, at the CPU of 3; docs/performance.md), 6 = strips of 0.05 mm (the converged quadrature the others are measured against, about 2.5x the CPU of 3)",
            Some(f64::from(simulation::NORMAL_HERTZ)),
            Some(f64::from(simulation::NORMAL_STRIPS_FINE)),
            P::Integer(|p| p.normal_contact, |p, v| p.normal_contact = v),
        ),
        Variable::parameter(
            "rail_lateral_stiffness",
            Type::Real(Some(&STIFFNESS)),
            "Lateral stiffness of the rail head under each wheel, N/m, a massless spring in series with the contact: 0 = rigid rail (the paper's, default), else 1e6..1e10 (ballasted track about 3e7)",
            Some(0.0),
            Some(simulation::RAIL_LATERAL_STIFFNESS_MAX),
            P::Real(|p| p.rail_lateral_stiffness, |p, v| p.rail_lateral_stiffness = v),
        ),
        Variable::parameter(
            "curve_radius",
            Type::Real(Some(&LENGTH)),
            "Radius of the designed curve, m: 0 = tangent track (default), positive left-hand, negative right-hand; 50..1e6 in magnitude (docs/curving.md)",
            Some(-simulation::CURVE_RADIUS_MAX),
            Some(simulation::CURVE_RADIUS_MAX),
            P::Real(|p| p.curve_radius, |p, v| p.curve_radius = v),
        ),
        Variable::parameter(
            "curve_cant",
            Type::Real(Some(&LENGTH)),
            "Superelevation of the outer rail in the full curve, m (cant angle asin(h / 1.5 m))",
            Some(0.0),
            Some(simulation::CURVE_CANT_MAX),
            P::Real(|p| p.curve_cant, |p, v| p.curve_cant = v),
        ),
        Variable::parameter(
            "transition_length",
            Type::Real(Some(&LENGTH)),
            "Length of each clothoid transition (linear curvature and cant ramp), m",
            Some(simulation::TRANSITION_LENGTH_MIN),
            Some(simulation::CURVE_LENGTH_MAX),
            P::Real(|p| p.transition_length, |p, v| p.transition_length = v),
        ),
        Variable::parameter(
            "curve_length",
            Type::Real(Some(&LENGTH)),
            "Length of the circular curve at full radius and cant, m",
            Some(0.0),
            Some(simulation::CURVE_LENGTH_MAX),
            P::Real(|p| p.curve_length, |p, v| p.curve_length = v),
        ),
        Variable::parameter(
            "curve_start",
            Type::Real(Some(&LENGTH)),
            "Tangent length from the leading wheelset's start to the entry transition, m (> 0: the run starts on tangent track)",
            Some(simulation::CURVE_START_MIN),
            Some(simulation::CURVE_LENGTH_MAX),
            P::Real(|p| p.curve_start, |p, v| p.curve_start = v),
        ),
        Variable::parameter(
            "track_model",
            Type::Integer,
            "Track under the rails: 0 = rigid (the paper's, default), 1 = per wheel a rail mass and a sleeper mass on pad and ballast springs and dampers, vertical and lateral (values from track_support_file; needs rail_lateral_stiffness = 0)",
            Some(f64::from(simulation::TRACK_RIGID)),
            Some(f64::from(simulation::TRACK_LUMPED)),
            P::Integer(|p| p.track_model, |p, v| p.track_model = v),
        ),
        Variable::parameter(
            "track_support_file",
            Type::String,
            "Track parameter file (key = value, per rail seat) for track_model = 1, relative to resources/ or absolute",
            None,
            None,
            P::String(|p| &p.track_support_file, |p, v| p.track_support_file = v.to_owned()),
        ),
        Variable::parameter(
            "rail_inclination",
            Type::Real(Some(&ANGLE)),
            "Rail inclination towards the track centre, rad: 0.05 (about 1:20, the paper's Table 3, default), 0.025 for 1:40",
            Some(0.0),
            Some(simulation::RAIL_INCLINATION_MAX),
            P::Real(|p| p.rail_inclination, |p, v| p.rail_inclination = v),
        ),
    ];
    // ---- outputs -------------------------------------------------------------------
    let real = |name: String,
                ty: &'static DeclaredType,
                description: String,
                index: usize,
                get: fn(&Outputs, usize) -> f64| {
        Variable::output(
            name,
            Type::Real(Some(ty)),
            description,
            index,
            Getter::Real(get),
        )
    };
    let boolean =
        |name: &str, description: &str, index: usize, get: fn(&Outputs, usize) -> bool| {
            Variable::output(
                name,
                Type::Boolean,
                description,
                index,
                Getter::Boolean(get),
            )
        };
    rows.push(real(
        "x".into(),
        &LENGTH,
        "Distance travelled along the track since startTime, m (x = speed * (time - startTime))"
            .into(),
        0,
        |o, _| o.x,
    ));
    rows.push(real(
        "track.left.z".into(),
        &LENGTH,
        "Irregularity of the left rail under the leading wheelset, m (up positive)".into(),
        0,
        |o, _| o.track_left_z,
    ));
    rows.push(real(
        "track.right.z".into(),
        &LENGTH,
        "Irregularity of the right rail under the leading wheelset, m (up positive)".into(),
        0,
        |o, _| o.track_right_z,
    ));
    rows.push(real(
        "track.left.y".into(),
        &LENGTH,
        "Lateral irregularity of the left rail under the leading wheelset, m (track y, left positive)".into(),
        0,
        |o, _| o.track_left_y,
    ));
    rows.push(real(
        "track.right.y".into(),
        &LENGTH,
        "Lateral irregularity of the right rail under the leading wheelset, m (track y, left positive)".into(),
        0,
        |o, _| o.track_right_y,
    ));
    rows.push(real(
        "track.cross_level".into(),
        &LENGTH,
        "Cross-level deviation under the leading wheelset, m: left rail top minus right rail top"
            .into(),
        0,
        |o, _| o.track_cross_level,
    ));
    rows.push(real(
        "track.gauge".into(),
        &LENGTH,
        "Gauge deviation under the leading wheelset, m: left rail y minus right rail y (positive wider)".into(),
        0,
        |o, _| o.track_gauge,
    ));
    rows.push(real(
        "track.curvature".into(),
        &CURVATURE,
        "Curvature of the alignment under the leading wheelset, 1/m (positive left; 0 on tangent track)".into(),
        0,
        |o, _| o.track_curvature,
    ));
    rows.push(real(
        "track.cant".into(),
        &LENGTH,
        "Cant under the leading wheelset: left rail top above the right one, m (negative in a canted left-hand curve)".into(),
        0,
        |o, _| o.track_cant,
    ));
    rows.push(real(
        "track.cant_deficiency".into(),
        &LENGTH,
        "Cant deficiency under the leading wheelset, m: 1.5 m V^2 |curvature| / g less the outer rail's superelevation (negative: cant excess)".into(),
        0,
        |o, _| o.track_cant_deficiency,
    ));
    const SIDES: [&str; 2] = ["left", "right"];
    for i in 0..4 {
        let n = i + 1;
        for (s, side) in SIDES.iter().enumerate() {
            // index = 2 i + s
            let k = 2 * i + s;
            rows.push(real(
                format!("wheelset[{n}].{side}.N"),
                &FORCE,
                format!(
                    "Wheelset {n}, {side} wheel: total normal force over all contact patches, N"
                ),
                k,
                |o, k| o.wheel[k / 2][k % 2].normal,
            ));
            rows.push(real(format!("wheelset[{n}].{side}.P"), &FORCE, format!("Wheelset {n}, {side} wheel: vertical wheel-rail force P, N (upwards on the wheel)"), k, |o, k| o.wheel[k / 2][k % 2].vertical));
            rows.push(real(format!("wheelset[{n}].{side}.Q"), &FORCE, format!("Wheelset {n}, {side} wheel: lateral wheel-rail force Q, N, positive pushing the rail outwards"), k, |o, k| o.wheel[k / 2][k % 2].lateral));
            rows.push(real(
                format!("wheelset[{n}].{side}.QP"),
                &RATIO,
                format!(
                    "Wheelset {n}, {side} wheel: derailment coefficient Q/P (0 while off the rail)"
                ),
                k,
                |o, k| o.wheel[k / 2][k % 2].qp,
            ));
            rows.push(real(format!("wheelset[{n}].{side}.unloading"), &RATIO, format!("Wheelset {n}, {side} wheel: unloading dP/P0 = (P0 - P)/P0, positive when the wheel unloads"), k, |o, k| o.wheel[k / 2][k % 2].unloading));
            rows.push(real(format!("wheelset[{n}].{side}.rail_y"), &LENGTH, format!("Wheelset {n}, {side} wheel: lateral deflection of the rail head under it, m, positive outwards (0 with rail_lateral_stiffness = 0)"), k, |o, k| o.wheel[k / 2][k % 2].rail_y));
            rows.push(real(format!("wheelset[{n}].{side}.rail_z"), &LENGTH, format!("Wheelset {n}, {side} wheel: vertical deflection of the rail head under it, m, up positive (0 with track_model = 0)"), k, |o, k| o.wheel[k / 2][k % 2].rail_z));
        }
        rows.push(real(
            format!("wheelset[{n}].y"),
            &LENGTH,
            format!(
                "Wheelset {n}: lateral displacement from the track centre line, m (left positive)"
            ),
            i,
            |o, i| o.wheelset_y[i],
        ));
        rows.push(real(
            format!("wheelset[{n}].yaw"),
            &ANGLE,
            format!("Wheelset {n}: yaw angle, rad (front to the left positive)"),
            i,
            |o, i| o.wheelset_yaw[i],
        ));
        rows.push(real(
            format!("wheelset[{n}].sumQP"),
            &RATIO,
            format!("Wheelset {n}: axle sum |Q/P| of its two wheels (Weinstock's quantity, eq. 3)"),
            i,
            |o, i| o.wheelset_sum_qp[i],
        ));
    }
    rows.push(real(
        "body.az".into(),
        &ACCELERATION,
        "Car body vertical acceleration at its centre of mass, m/s2 (without gravity)".into(),
        0,
        |o, _| o.body_az,
    ));
    rows.push(real(
        "body.ay".into(),
        &ACCELERATION,
        "Car body lateral acceleration at its centre of mass, m/s2 (left positive)".into(),
        0,
        |o, _| o.body_ay,
    ));
    rows.push(real(
        "body.z".into(),
        &LENGTH,
        "Car body vertical displacement from its static position, m".into(),
        0,
        |o, _| o.body_z,
    ));
    rows.push(real(
        "body.roll".into(),
        &ANGLE,
        "Car body roll angle, rad (left side up positive)".into(),
        0,
        |o, _| o.body_roll,
    ));
    rows.push(real(
        "limit.nadal".into(),
        &RATIO,
        "Nadal's limit of Q/P (paper eq. 2) for the wheel profile's maximum flange angle and mu"
            .into(),
        0,
        |o, _| o.limit_nadal,
    ));
    rows.push(real(
        "limit.weinstock".into(),
        &RATIO,
        "Weinstock's limit of the axle sum of |Q/P| (paper eq. 3)".into(),
        0,
        |o, _| o.limit_weinstock,
    ));
    rows.push(boolean(
        "derailment.nadal",
        "Latched: some wheel's Q/P reached Nadal's limit (eq. 2)",
        0,
        |o, _| o.derailment[0],
    ));
    rows.push(boolean(
        "derailment.weinstock",
        "Latched: some axle's sum |Q/P| reached Weinstock's limit (eq. 3)",
        1,
        |o, _| o.derailment[1],
    ));
    rows.push(boolean(
        "derailment.british",
        "Latched: Q/P above 1.2 for 0.05 s or more, or dP/P0 at 0.6 or more (eq. 4)",
        2,
        |o, _| o.derailment[2],
    ));
    rows.push(boolean("derailment.japanese", "Latched: Q/P at or above 0.8 for 0.05 s or more, or at or above 0.04/dt for a shorter exceedance of duration dt (eq. 5)", 3, |o, _| o.derailment[3]));
    rows.push(boolean(
        "derailment.china",
        "Latched: Q/P above 1.0",
        4,
        |o, _| o.derailment[4],
    ));
    rows.push(boolean(
        "derailment.north_america",
        "Latched: truck-side L/V above 0.6 over 5 ft of travel (49 CFR, see docs/assessment.md)",
        5,
        |o, _| o.derailment[5],
    ));
    rows.push(real(
        "max.QP".into(),
        &RATIO,
        "Running maximum of Q/P over all wheels since the start".into(),
        0,
        |o, _| o.max_qp,
    ));
    rows.push(real(
        "max.sumQP".into(),
        &RATIO,
        "Running maximum of the axle sum |Q/P| since the start".into(),
        0,
        |o, _| o.max_sum_qp,
    ));
    rows.push(real(
        "max.unloading".into(),
        &RATIO,
        "Running maximum of the wheel unloading dP/P0 since the start".into(),
        0,
        |o, _| o.max_unloading,
    ));
    rows.push(real(
        "max.body_az".into(),
        &ACCELERATION,
        "Running maximum of |body.az| since the start, m/s2".into(),
        0,
        |o, _| o.max_body_az,
    ));
    rows.push(real(
        "max.body_ay".into(),
        &ACCELERATION,
        "Running maximum of |body.ay| since the start, m/s2".into(),
        0,
        |o, _| o.max_body_ay,
    ));
    rows.push(real(
        "ride.sperling_z".into(),
        &RATIO,
        "Sperling ride index Wz, vertical, of the car body acceleration since the start".into(),
        0,
        |o, _| o.sperling_z,
    ));
    rows.push(real(
        "ride.sperling_y".into(),
        &RATIO,
        "Sperling ride index Wz, lateral, of the car body acceleration since the start".into(),
        0,
        |o, _| o.sperling_y,
    ));
    rows.push(real("ride.comfort_nmv".into(), &RATIO, "EN 12299 mean comfort index N_MV of the car body at its centre of mass (Wb vertical, Wd lateral and longitudinal, 5 s blocks, 95th percentile); 0 until ride.comfort_blocks >= 1".into(), 0, |o, _| o.comfort_n_mv));
    rows.push(Variable::output("ride.comfort_blocks", Type::Integer, "Completed 5 s blocks behind ride.comfort_nmv (the standard's window is 60 blocks, 5 minutes)", 0, Getter::Integer(|o, _| o.comfort_blocks)));
    rows.push(boolean("derailed", "A wheel has physically derailed (flange tip past the rail crown, or lifted above the rail top); the run stops there", 0, |o, _| o.derailed));
    rows.extend(partner_output_rows());
    // The coupling rows come last so that the value references of the rows above stay.
    rows.push(
Variable::parameter(
            "speed_mode",
            Type::Integer,
            "Where the speed comes from: 1 = the constant speed parameter (default), 2 = the input speed_input, which may vary: the frame accelerates with it and every body feels the d'Alembert load (docs/coupling.md)",
            Some(f64::from(simulation::SPEED_MODE_PARAMETER)),
            Some(f64::from(simulation::SPEED_MODE_INPUT)),
            P::Integer(|p| p.speed_mode, |p, v| p.speed_mode = v),
        ),
    );
    rows.extend(input_rows());
    // After the inputs, so that every value reference above stays.
    rows.extend(coupler_point_rows());
    rows.push(Variable::parameter(
        "start_position",
        Type::Real(Some(&LENGTH)),
        "Track position of the leading wheelset at startTime, m (default 0, the track's origin): every body's station along the track moves with it (the rails it sees, the absolute positions track_x, body.x, coupler.*.x), the distance x does not; a wagon coupled behind another starts one wagon length behind it, -26.4 m (docs/coupling.md)",
        Some(-simulation::START_POSITION_MAX),
        Some(simulation::START_POSITION_MAX),
        P::Real(|p| p.start_position, |p, v| p.start_position = v),
    ));
    rows.push(Variable::parameter(
        "newton_mode",
        Type::Integer,
        "Newton iteration of each internal step (docs/performance.md): 1 = quadratic predictor, the same tolerances, 2 = the reference iteration (linear predictor, as before issue 14, and the contact search's bracketed refinement of each minimum with normal_contact 1 or 2; every other mode refines from the parabola through the minimum's samples: the same roots, on the paper's configuration maxima within 0.1 % where round-off does not move them), 3 = also accept after one correction when the predicted residual is within tolerance (max Q/P moved by up to 1.2 % at a wheel lift), 4 = bounded prediction: accept after any correction when the residual predicted with a contraction rate of at least 0.1 is within 1 N and no wheel's set of loaded contact patches changed (maxima within 0.3 % of the reference, verdicts identical), 5 = as 4 with the predicted residual within 1e-4 of the smallest wheel load (3.3 N at the static load, never below 1 N; maxima within 0.4 %, verdicts identical), 6 = as 5 with the iteration matrix carrying the suspension's friction and damper slopes of the last residual (friction in or out of its velocity band, dampers past their knee) and the contraction rate bound 0.02 with a 0.1 s memory of the rates measured (maxima within 0.7 %, verdicts identical, about 20 % fewer residuals than 5), 7 = as 6 with a flexible rail's head deflections (rail_lateral_stiffness > 0) as unknowns of the iteration instead of solved inside every residual (the default: the same equations, maxima within 0.04 % on the flexible rail at less than half the cost; on the rigid rail and the lumped track it is 6 bit for bit)",
        Some(f64::from(simulation::NEWTON_FAST)),
        Some(f64::from(simulation::NEWTON_RAIL_HEADS)),
        P::Integer(|p| p.newton_mode, |p, v| p.newton_mode = v),
    ));
    for row in rows.iter_mut().filter(|r| r.is_output()) {
        row.depends_on = direct_dependencies(&row.name);
    }
    rows
}

/// The partner's inputs (docs/coupling.md): rail kinematics under each wheel, the load on
/// the car body, the coupler forces, the speed. Each row's index is the model's input index.
fn input_rows() -> Vec<Variable> {
    let access: InputAccess<inputs::Inputs> = InputAccess::Real(
        |u: &inputs::Inputs, k| u.value(k),
        |u: &mut inputs::Inputs, k, v| u.set(k, v),
    );
    let real = |ty: &'static DeclaredType| Type::Real(Some(ty));
    let mut rows = Vec::new();
    for i in 0..4 {
        let n = i + 1;
        for (s, side) in ["left", "right"].iter().enumerate() {
            let k = |q| inputs::rail_input(i, s, q);
            rows.push(Variable::input(format!("wheelset[{n}].{side}.rail.z"), real(&LENGTH), format!("Wheelset {n}, {side} wheel: vertical displacement of the rail head under the wheel, m, up positive, added to the track's irregularity; its derivative (fmi2SetRealInputDerivatives) is the rate along the wheel's path that enters the penetration rate"), k(inputs::RAIL_Z), access));
            rows.push(Variable::input(format!("wheelset[{n}].{side}.rail.y"), real(&LENGTH), format!("Wheelset {n}, {side} wheel: lateral displacement of the rail head under the wheel, m, track y (left positive); its derivative enters the penetration rate"), k(inputs::RAIL_Y), access));
            rows.push(Variable::input(format!("wheelset[{n}].{side}.rail.vz"), real(&LINEAR_VELOCITY), format!("Wheelset {n}, {side} wheel: vertical velocity of the rail material at the contact, m/s, up positive (enters the creepages)"), k(inputs::RAIL_VZ), access));
            rows.push(Variable::input(format!("wheelset[{n}].{side}.rail.vy"), real(&LINEAR_VELOCITY), format!("Wheelset {n}, {side} wheel: lateral velocity of the rail material at the contact, m/s, track y (enters the creepages)"), k(inputs::RAIL_VY), access));
        }
    }
    for (j, c) in ["Fx", "Fy", "Fz"].iter().enumerate() {
        rows.push(Variable::input(format!("body.load.{c}"), real(&FORCE), format!("Force on the car body at its centre of mass, track axes (x forward, y left, z up), {} component, N", &c[1..]), inputs::BODY_LOAD + j, access));
    }
    for (j, c) in ["Mx", "My", "Mz"].iter().enumerate() {
        rows.push(Variable::input(
            format!("body.load.{c}"),
            real(&TORQUE),
            format!(
                "Moment on the car body about its centre of mass, track axes, {} component, N.m",
                &c[1..]
            ),
            inputs::BODY_LOAD + 3 + j,
            access,
        ));
    }
    for (end, first) in [
        ("front", inputs::COUPLER_FRONT),
        ("rear", inputs::COUPLER_REAR),
    ] {
        for (j, c) in ["Fx", "Fy", "Fz"].iter().enumerate() {
            rows.push(Variable::input(format!("coupler.{end}.{c}"), real(&FORCE), format!("Coupler force on the car body at its {end} coupler point (vehicle file geometry.coupler_semi_distance, geometry.coupler_height), track axes, {} component, N", &c[1..]), first + j, access));
        }
    }
    rows.push(Variable::input("speed_input", real(&VELOCITY), "Running speed V, m/s, used with speed_mode = 2 (0.1 to 150 over every step); its derivative dV/dt accelerates the frame", inputs::SPEED, access));
    rows
}

/// The car body's coupler points' kinematics, what a coupler model between two wagons takes
/// (docs/coupling.md "Two wagons coupled"): at the points where the `coupler.<end>.F*` inputs
/// act.
fn coupler_point_rows() -> Vec<Variable> {
    type Get = fn(&Outputs, usize) -> f64;
    let quantities: [(&str, &'static DeclaredType, &str, Get); 6] = [
        ("x", &LENGTH, "absolute position along the track, m (the distance travelled plus the point's place on the moving wagon; track x)", |o, k| o.coupler[k].position[0]),
        ("y", &LENGTH, "lateral position from the track centre line, m (track y, left positive)", |o, k| o.coupler[k].position[1]),
        ("z", &LENGTH, "height above the rail plane, m (track z, up positive)", |o, k| o.coupler[k].position[2]),
        ("vx", &VELOCITY, "absolute velocity along the track, m/s (V + the point's velocity on the wagon)", |o, k| o.coupler[k].velocity[0]),
        ("vy", &LINEAR_VELOCITY, "lateral velocity, m/s (track y)", |o, k| o.coupler[k].velocity[1]),
        ("vz", &LINEAR_VELOCITY, "vertical velocity, m/s (track z)", |o, k| o.coupler[k].velocity[2]),
    ];
    let mut rows = Vec::new();
    for (k, end) in ["front", "rear"].iter().enumerate() {
        for (q, ty, text, get) in quantities {
            rows.push(Variable::output(
                format!("coupler.{end}.{q}"),
                Type::Real(Some(ty)),
                format!("Car body's {end} coupler point (where coupler.{end}.F* act: geometry.coupler_semi_distance, geometry.coupler_height of the vehicle file): {text}"),
                k,
                Getter::Real(get),
            ));
        }
    }
    rows
}

/// Outputs a partner needs (docs/coupling.md).
fn partner_output_rows() -> Vec<Variable> {
    let real = |name: String,
                ty: &'static DeclaredType,
                description: String,
                index: usize,
                get: fn(&Outputs, usize) -> f64| {
        Variable::output(
            name,
            Type::Real(Some(ty)),
            description,
            index,
            Getter::Real(get),
        )
    };
    let mut rows = Vec::new();
    for i in 0..4 {
        let n = i + 1;
        for (s, side) in ["left", "right"].iter().enumerate() {
            let k = 2 * i + s;
            for (j, axis) in ["x", "y", "z"].iter().enumerate() {
                let get: fn(&Outputs, usize) -> f64 = match j {
                    0 => |o, k| o.wheel[k / 2][k % 2].rail_force[0],
                    1 => |o, k| o.wheel[k / 2][k % 2].rail_force[1],
                    _ => |o, k| o.wheel[k / 2][k % 2].rail_force[2],
                };
                rows.push(real(format!("wheelset[{n}].{side}.rail_force.{axis}"), &FORCE, format!("Wheelset {n}, {side} wheel: force it puts on its rail, track axes (x forward, y left, z up), {axis} component, N"), k, get));
            }
            rows.push(real(format!("wheelset[{n}].{side}.contact_y"), &LENGTH, format!("Wheelset {n}, {side} wheel: lateral position of the contact point on the rail, m, track y from the crown of the (moved) rail head, normal-force weighted over the patches; 0 off the rail"), k, |o, k| o.wheel[k / 2][k % 2].contact_y));
            rows.push(real(format!("wheelset[{n}].{side}.track_z"), &LENGTH, format!("Wheelset {n}, {side} wheel: the internal track's rail height under it, m (irregularity, up positive; rail inputs not included)"), k, |o, k| o.wheel[k / 2][k % 2].track_z));
            rows.push(real(format!("wheelset[{n}].{side}.track_vz"), &LINEAR_VELOCITY, format!("Wheelset {n}, {side} wheel: rate V dr/dx of the internal track's rail height under the moving wheel, m/s"), k, |o, k| o.wheel[k / 2][k % 2].track_vz));
            rows.push(real(format!("wheelset[{n}].{side}.track_y"), &LENGTH, format!("Wheelset {n}, {side} wheel: the internal track's lateral rail position under it, m, track y (rail inputs not included)"), k, |o, k| o.wheel[k / 2][k % 2].track_y));
            rows.push(real(format!("wheelset[{n}].{side}.track_vy"), &LINEAR_VELOCITY, format!("Wheelset {n}, {side} wheel: rate V dy/dx of the internal track's lateral rail position under the moving wheel, m/s"), k, |o, k| o.wheel[k / 2][k % 2].track_vy));
        }
        rows.push(real(format!("wheelset[{n}].track_x"), &LENGTH, format!("Wheelset {n}: absolute position of its centre along the track, m (wheelset 1 starts at start_position)"), i, |o, i| o.wheelset_x[i]));
    }
    rows.push(real(
        "body.x".into(),
        &LENGTH,
        "Car body: absolute position of its centre of mass along the track, m".into(),
        0,
        |o, _| o.body_x,
    ));
    rows.push(real(
        "body.y".into(),
        &LENGTH,
        "Car body: lateral displacement of its centre of mass, m (left positive)".into(),
        0,
        |o, _| o.body_y,
    ));
    rows.push(real(
        "body.vx".into(),
        &VELOCITY,
        "Car body: absolute velocity of its centre of mass along the track, V + x', m/s".into(),
        0,
        |o, _| o.body_velocity[0],
    ));
    rows.push(real(
        "body.vy".into(),
        &LINEAR_VELOCITY,
        "Car body: lateral velocity of its centre of mass, m/s (left positive)".into(),
        0,
        |o, _| o.body_velocity[1],
    ));
    rows.push(real(
        "body.vz".into(),
        &LINEAR_VELOCITY,
        "Car body: vertical velocity of its centre of mass, m/s (up positive)".into(),
        0,
        |o, _| o.body_velocity[2],
    ));
    rows.push(real(
        "body.roll_rate".into(),
        &ANGULAR_VELOCITY,
        "Car body: roll angle rate, rad/s".into(),
        0,
        |o, _| o.body_angle_rate[0],
    ));
    rows.push(real(
        "body.pitch_rate".into(),
        &ANGULAR_VELOCITY,
        "Car body: pitch angle rate, rad/s".into(),
        0,
        |o, _| o.body_angle_rate[1],
    ));
    rows.push(real(
        "body.yaw_rate".into(),
        &ANGULAR_VELOCITY,
        "Car body: yaw angle rate, rad/s".into(),
        0,
        |o, _| o.body_angle_rate[2],
    ));
    rows.push(real(
        "body.ax".into(),
        &ACCELERATION,
        "Car body: absolute longitudinal acceleration at its centre of mass, dV/dt + x'', m/s2"
            .into(),
        0,
        |o, _| o.body_ax,
    ));
    rows.push(real(
        "body.pitch".into(),
        &ANGLE,
        "Car body: pitch angle, rad (nose down positive)".into(),
        0,
        |o, _| o.body_pitch,
    ));
    rows.push(real(
        "body.yaw".into(),
        &ANGLE,
        "Car body: yaw angle, rad (front to the left positive)".into(),
        0,
        |o, _| o.body_yaw,
    ));
    rows
}

/// The inputs an output depends on directly, at a fixed state (docs/coupling.md "Model
/// structure"): a wheel's forces on its own rail inputs and the speed (the contact is
/// algebraic in both), the internal track's rate under it and the absolute velocity of the
/// body and of its coupler points on the speed, the car body's translational accelerations on the forces on it along that axis
/// and on the speed (a jump of the held speed is an impulse, the accelerations are solved anew).
/// `tests/python/test_coupling.py` perturbs each input and checks exactly these move.
pub fn direct_dependencies(output: &str) -> Vec<String> {
    const WHEEL_FORCES: [&str; 10] = [
        "N",
        "P",
        "Q",
        "QP",
        "unloading",
        "rail_y",
        "rail_force.x",
        "rail_force.y",
        "rail_force.z",
        "contact_y",
    ];
    if let Some(rest) = output.strip_prefix("wheelset[") {
        let (n, rest) = rest.split_once("].").unwrap_or(("", ""));
        if let Some((side, quantity)) = rest.split_once('.') {
            if WHEEL_FORCES.contains(&quantity) {
                let mut d: Vec<String> = ["rail.z", "rail.y", "rail.vz", "rail.vy"]
                    .iter()
                    .map(|q| format!("wheelset[{n}].{side}.{q}"))
                    .collect();
                d.push("speed_input".into());
                return d;
            }
            if quantity == "track_vz" || quantity == "track_vy" {
                return vec!["speed_input".into()];
            }
        }
        return Vec::new();
    }
    // A jump of the held speed is an impulse on every body, after which the accelerations
    // are solved anew (Simulation::set_inputs): the car body's depend on the speed too.
    let force = |c: &str| {
        vec![
            format!("body.load.{c}"),
            format!("coupler.front.{c}"),
            format!("coupler.rear.{c}"),
            "speed_input".into(),
        ]
    };
    match output {
        "body.ax" => force("Fx"),
        "body.ay" => force("Fy"),
        "body.az" => force("Fz"),
        "body.vx" | "coupler.front.vx" | "coupler.rear.vx" => vec!["speed_input".into()],
        _ => Vec::new(),
    }
}

/// The interface table; the value reference of a row is its index. Built on each call (each
/// instance owns its copy, see fmi2-adapter).
pub fn variables() -> Vec<Variable> {
    build()
}

/// Start value of a parameter or input row as XML text (from the defaults).
pub fn start_text(row: &Variable) -> Option<String> {
    fmi2_adapter::table::start_text(row)
}
#[cfg(test)]
use ParameterAccess as P;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::simulation::Parameters;

    #[test]
    fn names_are_unique_and_types_match_bindings() {
        // Unique names, types agreeing with bindings, starts within bounds, dependencies
        // naming inputs: the adapter's checks of a table.
        fmi2_adapter::table::check(&variables()).unwrap();
    }

    #[test]
    fn setters_write_the_field_getters_read() {
        // Each parameter row must read back what it wrote (catches a row wired to the wrong field).
        let mut p = Parameters::default();
        for (k, row) in variables().iter().enumerate() {
            let v = 3 + k as i32;
            match row.binding {
                Binding::Parameter(P::Real(get, set)) => {
                    set(&mut p, f64::from(v) * 0.01);
                    assert_eq!(get(&p), f64::from(v) * 0.01, "{}", row.name);
                }
                Binding::Parameter(P::Integer(get, set)) => {
                    set(&mut p, v);
                    assert_eq!(get(&p), v, "{}", row.name);
                }
                _ => {}
            }
        }
        // Distinct rows wrote distinct fields, so every field now differs from its default.
        let d = Parameters::default();
        assert_ne!(p.speed, d.speed);
        assert_ne!(p.grade, d.grade);
        assert_ne!(p.rail_irregularity, d.rail_irregularity);
        assert_ne!(p.seed, d.seed);
        assert_ne!(p.mu, d.mu);
    }

    #[test]
    fn start_values_lie_within_xml_bounds() {
        for row in variables() {
            if let (Some(start), Type::Real(_) | Type::Integer) = (start_text(&row), row.ty) {
                let v: f64 = start.parse().unwrap();
                assert!(row.min.is_none_or(|m| v >= m), "{}", row.name);
                assert!(row.max.is_none_or(|m| v <= m), "{}", row.name);
            }
        }
    }
}
