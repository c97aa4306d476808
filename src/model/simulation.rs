//! The facade the FMI adapter drives: parameters, construction, stepping, outputs and
//! state save/restore. Knows nothing of FMI.
//!
//! A [`Simulation`] is the 48-DOF wagon of [`wagon`] on the [`track`] at constant `speed`,
//! started from its static equilibrium, integrated by Newmark-beta ([`newmark`]) with the
//! internal step `internal_step`, and assessed after every internal step ([`assess`]).
//! Communication steps of any size end exactly on their communication point.
//!
//! [`wagon`]: crate::model::wagon
//! [`track`]: crate::model::track
//! [`newmark`]: crate::model::newmark
//! [`assess`]: crate::model::assess

use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::model::alignment::{cant_deficiency, Alignment, CurveDesign};
use crate::model::assess::{AssessInput, Assessment, AssessmentSettings, WheelInput};
use crate::model::bodies::{PITCH, ROLL, X, Y, YAW, Z};
use crate::model::contact::{
    ContactGeometry, NormalModel, Refine, StripCut, StripRule, WheelRailContact, WheelsetPose,
};
use crate::model::creep::{CreepModel, CreepSolver};
use crate::model::input_files::InputFiles;
use crate::model::inputs::{
    rail_input, InputLines, Inputs, BODY_LOAD, N_INPUTS, RAIL_QUANTITIES, SPEED,
};
use crate::model::newmark::{ConvergenceTest, Newmark, NewmarkError, NewmarkSettings, Predictor};
use crate::model::profile::{RailProfile, Side, WheelProfile};
use crate::model::rail_heads::RailHeadStepper;
use crate::model::track::{
    AmplitudeConvention, MeasuredInterpolation, RailIrregularity, SpectrumUnit, Track, TrackSpec,
};
use crate::model::track_support::{TrackSupport, WagonStepper};
use crate::model::vehicle::{VehicleParameters, GRAVITY};
use crate::model::wagon::{
    dof_name, wheelset_dof, CouplerPoint, DofMatrix, RunParameters, Wagon, WheelForce,
    CAR_BODY_DOF, N_WHEELSETS,
};

/// A jump of the speed input at a communication point at most this large (m/s) is taken as
/// the rounding of a line continued by its value and derivative, not as a step of the frame's
/// speed (`Simulation::set_inputs`): 1e-9 m/s, against ~1e-14 m/s of rounding at 40 m/s.
pub const SPEED_JUMP_ROUNDING: f64 = 1e-9;

/// Largest |start_position|, m (a train a thousand kilometres long).
pub const START_POSITION_MAX: f64 = 1e6;

/// Allowed range of `speed`, m/s: from walking pace (the creepages are normalised by V, so
/// V -> 0 is singular: below about 1e-7 m/s the static equilibrium is no longer found, FMI
/// audit) to 150 m/s, above the paper's highest case (100 m/s, section 7).
pub const SPEED_MIN: f64 = 0.1;
/// See [`SPEED_MIN`].
pub const SPEED_MAX: f64 = 150.0;
/// Highest line grade: the paper's Table 2 lists FRA grades 1..6; 0 is ideal track.
pub const GRADE_MAX: i32 = 6;
/// `rail_irregularity` value for identical irregularity on both rails (paper section 7, case 1).
pub const RAIL_IRREGULARITY_SIMILAR: i32 = 1;
/// `rail_irregularity` value for independent irregularity on each rail (paper section 7, case 2).
pub const RAIL_IRREGULARITY_DISSIMILAR: i32 = 2;
/// `rail_irregularity` value for coherent rails: one centre-line profile (eq. 7) with the FRA
/// cross-level, alignment and gauge of the same class (docs/track.md).
pub const RAIL_IRREGULARITY_COHERENT: i32 = 3;
/// `spectrum_unit` value reading eq. 7 in cycles per metre (the default, docs/track.md).
pub const SPECTRUM_CYCLES_PER_METRE: i32 = 1;
/// `spectrum_unit` value reading eq. 7 in radians per metre (the reading before issue 10).
pub const SPECTRUM_RADIANS_PER_METRE: i32 = 2;
/// Highest admitted wheel-rail friction coefficient. Dry steel on steel is about 0.5
/// (49 CFR 238 app. C uses mu = 0.5 for Nadal's limit); 1 leaves room for studies.
pub const MU_MAX: f64 = 1.0;
/// Smallest admitted internal step, s.
pub const INTERNAL_STEP_MIN: f64 = 1e-6;
/// Largest admitted internal step, s: the wheel-on-rail mode near 190 Hz needs at least ~20
/// steps a period.
pub const INTERNAL_STEP_MAX: f64 = 2.5e-4;
/// `amplitude_convention` value of the paper's eq. 9, a_k = 2 sqrt(G dw).
pub const AMPLITUDE_PAPER: i32 = 1;
/// `amplitude_convention` value of the usual one-sided a_k = sqrt(2 G dw).
pub const AMPLITUDE_ONE_SIDED: i32 = 2;
/// `creep_model` value of FASTSIM (Kalker's simplified theory).
pub const CREEP_FASTSIM: i32 = 1;
/// `creep_model` value of Polach's method.
pub const CREEP_POLACH: i32 = 2;
/// `creep_model` value of FASTSIM with its full-adhesion case in closed form (the same forces
/// to round-off; `CreepModel::FastsimTable`): the default since issue 14's session 9.
pub const CREEP_FASTSIM_TABLE: i32 = 3;
/// `normal_contact` value of Hertz at the deepest point (the paper's eq. 6).
pub const NORMAL_HERTZ: i32 = 1;
/// `normal_contact` value of the semi-Hertzian patch (Kik-Piotrowski calibrated on Hertz).
pub const NORMAL_SEMI_HERTZIAN: i32 = 2;
/// `normal_contact` value of the strip-wise contact, continuous in the pose (`strips.rs`).
pub const NORMAL_STRIPS: i32 = 3;
/// `normal_contact` value of the strip-wise contact with one 0.5-mm strip per tread interval
/// instead of two (`StripCut::Interval`): 18 % fewer instructions per step, the verdicts of 3
/// and on the rigid rail its first trip times (issue 14, session 14; docs/performance.md).
pub const NORMAL_STRIPS_WIDE_TREAD: i32 = 4;
/// `normal_contact` value of the strip-wise contact with one strip per tread interval, each
/// strip's load the integral of the parabola through its interpenetrations at its start,
/// middle and end (`StripRule::Parabola`) instead of its midpoint's (issue 14, session 15;
/// docs/performance.md).
pub const NORMAL_STRIPS_PARABOLIC: i32 = 5;
/// `normal_contact` value of the strip-wise contact on strips of 0.05 mm (`StripCut::Fine`,
/// the midpoint rule): the converged quadrature the others are measured against, about
/// 2.5 times the default's cost (issue 14, session 15).
pub const NORMAL_STRIPS_FINE: i32 = 6;
/// `newton_mode` value of the fast step (the default of issue 14's session 5): the quadratic
/// predictor and the reference convergence test (newmark.rs module docs, docs/performance.md).
pub const NEWTON_FAST: i32 = 1;
/// `newton_mode` value of the reference step: linear predictor, tolerances on the iterate
/// before the last correction (the only iteration before issue 14).
pub const NEWTON_REFERENCE: i32 = 2;
/// `newton_mode` value of the quadratic predictor with the tolerances on the iterate after
/// the last correction, predicted from the measured contraction rate: fewer residuals, but
/// the maxima at a wheel lift move by more than 1 % (docs/performance.md), so not the default.
pub const NEWTON_PREDICTED: i32 = 3;
/// `newton_mode` value of the quadratic predictor with the tolerances on the iterate after
/// any correction, predicted with the contraction rate bounded below (0.1) and only while no
/// wheel's set of loaded patches changes (newmark.rs `ConvergenceTest::Bounded`): the default
/// of issue 14's sessions 6-8, which holds the accuracy table (docs/performance.md).
pub const NEWTON_BOUNDED: i32 = 4;
/// `newton_mode` value of the bounded prediction (as 4) with the residual it predicts after
/// the last correction within [`PREDICTED_RESIDUAL_FRACTION`] of the smallest vertical wheel
/// load of the step's evaluations (3.3 N at the static 33 kN), never below 1 N; the residual
/// at an iterate is still judged at 1 N. Fewer second residuals per step; it holds the
/// accuracy table (docs/performance.md, session 9); the default of session 9.
pub const NEWTON_BOUNDED_LOAD: i32 = 5;
/// `newton_mode` value of the load-scaled bounded prediction (as 5) with an iteration matrix
/// that carries the suspension's switching damping elements (approximate Coulomb friction in
/// or out of its band, dampers past their knee) at their slopes of the step before
/// (newmark.rs `NewmarkSettings::switching_damping`), and the contraction bound lowered to
/// [`SWITCHING_CONTRACTION_BOUND`], with a memory of the rates measured of half-life
/// [`RECENT_RATE_HALF_LIFE`]: 21 % fewer residuals per step on the bench case; it holds the
/// accuracy table, and is the default since session 10 (docs/performance.md).
pub const NEWTON_SWITCHING: i32 = 6;
/// `newton_mode` value of the switching-damping iteration (as 6) with, on a flexible rail
/// (`rail_lateral_stiffness` > 0), the eight rail head deflections as unknowns of the Newton
/// iteration instead of a deflection solve inside every residual (rail_heads.rs): the same
/// equations, one contact evaluation per wheel and residual instead of 3.3. On the rigid rail
/// and the lumped track it is mode 6, bit for bit. The default since session 11: on the
/// flexible rail it holds the accuracy table within 0.04 % (docs/performance.md).
pub const NEWTON_RAIL_HEADS: i32 = 7;
/// The bounded test's contraction bound of `newton_mode` 6: the true rates of the steps it
/// accepted on the study cases, with the switching elements carried, were 0.001 in the median
/// and at most 0.023 on grade 4 (0.1 in `newton_mode` 4 and 5; docs/performance.md, session 10).
pub const SWITCHING_CONTRACTION_BOUND: f64 = 0.02;
/// Half-life of `newton_mode` 6's memory of the largest contraction rate its steps measured,
/// s: on grade 1 (flange contact, wheel lifts) the rates reach 0.09, and every step whose
/// true residual exceeded its tolerance under the bound 0.02 alone came within 0.1 s after a
/// step that had measured more than 0.03 (docs/performance.md, session 10).
pub const RECENT_RATE_HALF_LIFE: f64 = 0.1;
/// Tolerance of `newton_mode` 5's predicted residual as a fraction of the smallest wheel load
/// P: 1e-4, so that an unbalanced force of that size moves Q/P by about 1e-4 however far the
/// wheel unloads (a tolerance of 1e-4 of the static load, 3.3 N, moved max Q/P at a wheel lift
/// by 1.3 %, docs/performance.md).
pub const PREDICTED_RESIDUAL_FRACTION: f64 = 1e-4;
/// Longest admitted fade-in of the irregularity, m.
pub const FADE_IN_MAX: f64 = 1000.0;
/// Softest admitted rail lateral stiffness (per wheel), N/m, besides 0 (rigid): 1 MN/m lets a
/// 50 kN flange force move the rail head by 50 mm, beyond any fastening, and lower values
/// would move it past the flange.
pub const RAIL_LATERAL_STIFFNESS_MIN: f64 = 1e6;
/// Stiffest admitted rail lateral stiffness, N/m: 1e10 is ten times the flange contact's
/// ~1e9 N/m, where the rail is practically rigid again.
pub const RAIL_LATERAL_STIFFNESS_MAX: f64 = 1e10;
/// `speed_mode` value of the constant `speed` parameter (the default, the paper's model).
pub const SPEED_MODE_PARAMETER: i32 = 1;
/// `speed_mode` value of the speed input (the frame accelerates with it, docs/coupling.md).
pub const SPEED_MODE_INPUT: i32 = 2;

/// Smallest admitted curve radius besides 0 (tangent), m: |curvature| <= 0.02 1/m
/// ([`crate::model::alignment::MAX_CURVATURE`]).
pub const CURVE_RADIUS_MIN: f64 = 50.0;
/// Largest admitted curve radius, m (beyond it a curve is tangent track for the wagon).
pub const CURVE_RADIUS_MAX: f64 = 1e6;
/// Largest admitted cant, m ([`crate::model::alignment::MAX_CANT`]).
pub const CURVE_CANT_MAX: f64 = 0.3;
/// Shortest admitted transition, m: the clothoid keeps the frames' yaw rate V kappa
/// continuous (an abrupt curvature step would kick every body's yaw rate).
pub const TRANSITION_LENGTH_MIN: f64 = 1.0;
/// Shortest admitted tangent before the curve, m: the run starts on tangent track.
pub const CURVE_START_MIN: f64 = 1e-3;
/// Longest admitted transition, curve and tangent before the curve, m.
pub const CURVE_LENGTH_MAX: f64 = 1e5;
/// `track_model` value of the paper's rigid rail (the default).
pub const TRACK_RIGID: i32 = 0;
/// `track_model` value of the per-wheel rail and sleeper masses on pads and ballast
/// (`track_support.rs`).
pub const TRACK_LUMPED: i32 = 1;
/// Largest admitted rail inclination, rad: 1:10, beyond the 1:20 and 1:40 in use.
pub const RAIL_INCLINATION_MAX: f64 = 0.1;

/// The model's parameters, SI. Each field is one row of the FMI variable table
/// (`fmi2::variables`), which gives its start value, range and description.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameters {
    /// Wagon speed V along the track, m/s. Default 40 m/s (the paper's Figures 7, 8, 11, 12).
    pub speed: f64,
    /// Line grade 0..=6: 0 is ideal (smooth) track, 1..6 the FRA grades of the paper's Table 2.
    pub grade: i32,
    /// 1 = similar irregularity on both rails, 2 = dissimilar (paper section 7), 3 = coherent
    /// rails with the FRA cross-level, alignment and gauge (docs/track.md). Default 2.
    pub rail_irregularity: i32,
    /// Seed of the random irregularity synthesis (paper eqs. 8-11): one seed, one track.
    pub seed: i32,
    /// Wheel-rail friction coefficient, dimensionless. Default 0.5 (49 CFR 238 app. C).
    pub mu: f64,
    /// Internal Newmark-beta step, s. Default 1e-4 s, the paper's (section 7).
    pub internal_step: f64,
    /// 1 = the paper's amplitudes a_k = 2 sqrt(G dw) (eq. 9, default), 2 = one-sided sqrt(2 G dw).
    pub amplitude_convention: i32,
    /// Length over which the irregularity ramps in from the leading wheelset's start, m.
    pub fade_in_length: f64,
    /// Unit of eq. 7's frequency variable: 1 = cycles per metre (default, wavelengths
    /// 0.14-100 m), 2 = radians per metre (the earlier reading, 0.9-628 m); docs/track.md.
    pub spectrum_unit: i32,
    /// Measured track file (CSV x, left z, right z in m, optionally left y, right y, curvature,
    /// cant) replacing the synthetic irregularity; empty for none. Relative names are looked up
    /// in the FMU's resources folder.
    pub track_file: String,
    /// Vehicle parameter file, relative to resources/ or absolute.
    pub vehicle_file: String,
    /// Wheel profile file (y, z in mm), relative to resources/ or absolute.
    pub wheel_profile: String,
    /// Rail profile file (y, z in mm), relative to resources/ or absolute.
    pub rail_profile: String,
    /// Tangential contact model: 1 FASTSIM (the reference), 2 Polach, 3 FASTSIM with its
    /// full-adhesion case in closed form (the default since session 9: FASTSIM's forces to
    /// round-off, fewer instructions).
    pub creep_model: i32,
    /// Normal contact model: 1 Hertz at the deepest point (eq. 6, the paper's), 2 semi-Hertzian
    /// patch from the real gap (conformal and worn profiles; ~5x slower), 3 strips, continuous
    /// in the pose by construction (the default since issue 11; docs/contact.md).
    pub normal_contact: i32,
    /// Lateral stiffness of the rail head under each wheel, N/m: a massless spring to the
    /// ground in series with the contact (docs/wagon.md). 0 = rigid rail, the paper's and
    /// the default; otherwise 1e6..1e10 N/m (published ballasted track: 2e7-5e7 N/m).
    pub rail_lateral_stiffness: f64,
    /// Where the speed comes from: 1 the constant `speed` (default), 2 the speed input, which
    /// may vary (the frame accelerates with it; docs/coupling.md).
    pub speed_mode: i32,
    /// Radius of the designed curve, m: 0 = tangent track (the default, the paper's),
    /// positive a left-hand curve, negative a right-hand one; 50..1e6 m in magnitude.
    pub curve_radius: f64,
    /// Superelevation of the outer rail in the full curve, m (0..0.3; cant angle asin(h / s)
    /// with s = 1.5 m between the rail centres). Default 0.
    pub curve_cant: f64,
    /// Length of each clothoid transition (linear curvature and cant ramp), m. Default 100 m.
    pub transition_length: f64,
    /// Length of the circular curve at full radius and cant, m. Default 300 m.
    pub curve_length: f64,
    /// Tangent length from the leading wheelset's start to the entry transition, m (> 0:
    /// the run starts on tangent track). Default 50 m.
    pub curve_start: f64,
    /// Track under the rails: 0 = rigid (the paper's, default), 1 = per wheel a rail mass and
    /// a sleeper mass on pad and ballast springs and dampers, vertically and laterally, with
    /// the values of `track_support_file` (docs/wagon.md).
    pub track_model: i32,
    /// Track parameter file for `track_model` = 1, relative to resources/ or absolute.
    pub track_support_file: String,
    /// Rail inclination towards the track centre, rad: 0.05 (about 1:20, Table 3, default);
    /// 1:40 is atan(1/40) = 0.025. Range 0..0.1.
    pub rail_inclination: f64,
    /// Newton iteration of each internal step: 1 = fast: the first iterate extrapolated
    /// quadratically from the last three accelerations; 2 = the reference: extrapolated
    /// linearly from the last two; both accept on the residual at the iterate and the
    /// correction from it; 3 = as 1 with the tolerances on the iterate after the last
    /// correction, predicted from the measured contraction rate (not within 1 % at a wheel
    /// lift); 4 = bounded prediction: as 3 after any correction, with the contraction rate
    /// taken as at least 0.1, and only while no wheel's set of loaded patches changes; 5 (the
    /// default) = as 4 with the predicted residual within 1e-4 of the smallest wheel load
    /// (never below 1 N) instead of 1 N. docs/performance.md compares them.
    pub newton_mode: i32,
    /// Track position of the leading wheelset at t = 0, m (default 0, the track's origin): a
    /// wagon behind another starts one wagon length behind it (docs/coupling.md).
    pub start_position: f64,
}

impl Default for Parameters {
    fn default() -> Self {
        Parameters {
            speed: 40.0,
            grade: 1,
            rail_irregularity: RAIL_IRREGULARITY_DISSIMILAR,
            seed: 1,
            mu: 0.5,
            internal_step: 1e-4,
            amplitude_convention: AMPLITUDE_PAPER,
            fade_in_length: crate::model::track::DEFAULT_FADE_IN_LENGTH,
            spectrum_unit: SPECTRUM_CYCLES_PER_METRE,
            track_file: String::new(),
            vehicle_file: "vehicle/passenger_wagon.txt".to_string(),
            wheel_profile: "profiles/s1002.txt".to_string(),
            rail_profile: "profiles/uic60.txt".to_string(),
            creep_model: CREEP_FASTSIM_TABLE,
            normal_contact: NORMAL_STRIPS,
            rail_lateral_stiffness: 0.0,
            speed_mode: SPEED_MODE_PARAMETER,
            curve_radius: 0.0,
            curve_cant: 0.0,
            transition_length: 100.0,
            curve_length: 300.0,
            curve_start: 50.0,
            track_model: TRACK_RIGID,
            track_support_file: "track/ballasted_uic60.txt".to_string(),
            rail_inclination: 0.05,
            newton_mode: NEWTON_RAIL_HEADS,
            start_position: 0.0,
        }
    }
}

impl Parameters {
    /// Checks every parameter against its allowed range. Nothing is clamped: the first
    /// offending parameter is returned with its value and the range it must lie in.
    pub fn validate(&self) -> Result<(), ModelError> {
        let out = |name: &'static str, value: f64, allowed: &'static str| {
            Err(ModelError::ParameterOutOfRange {
                name,
                value,
                allowed,
            })
        };
        if !(self.speed.is_finite() && (SPEED_MIN..=SPEED_MAX).contains(&self.speed)) {
            return out("speed", self.speed, "0.1 m/s <= speed <= 150 m/s (finite)");
        }
        if !(0..=GRADE_MAX).contains(&self.grade) {
            return out(
                "grade",
                f64::from(self.grade),
                "0 (ideal track) ..= 6 (paper Table 2)",
            );
        }
        if !(RAIL_IRREGULARITY_SIMILAR..=RAIL_IRREGULARITY_COHERENT)
            .contains(&self.rail_irregularity)
        {
            return out(
                "rail_irregularity",
                f64::from(self.rail_irregularity),
                "1 (similar), 2 (dissimilar) or 3 (coherent, FRA four channels)",
            );
        }
        if !(SPECTRUM_CYCLES_PER_METRE..=SPECTRUM_RADIANS_PER_METRE).contains(&self.spectrum_unit) {
            return out(
                "spectrum_unit",
                f64::from(self.spectrum_unit),
                "1 (cycles per metre) or 2 (radians per metre)",
            );
        }
        if !(self.mu.is_finite() && (0.0..=MU_MAX).contains(&self.mu)) {
            return out("mu", self.mu, "0 <= mu <= 1 (finite)");
        }
        if !(self.internal_step.is_finite()
            && (INTERNAL_STEP_MIN..=INTERNAL_STEP_MAX).contains(&self.internal_step))
        {
            return out(
                "internal_step",
                self.internal_step,
                "1e-6 s <= internal_step <= 2.5e-4 s",
            );
        }
        if !(AMPLITUDE_PAPER..=AMPLITUDE_ONE_SIDED).contains(&self.amplitude_convention) {
            return out(
                "amplitude_convention",
                f64::from(self.amplitude_convention),
                "1 (paper eq. 9) or 2 (one-sided)",
            );
        }
        if !(self.fade_in_length.is_finite() && (0.0..=FADE_IN_MAX).contains(&self.fade_in_length))
        {
            return out(
                "fade_in_length",
                self.fade_in_length,
                "0 <= fade_in_length <= 1000 m",
            );
        }
        if !(NORMAL_HERTZ..=NORMAL_STRIPS_FINE).contains(&self.normal_contact) {
            return out(
                "normal_contact",
                f64::from(self.normal_contact),
                "1 (Hertz, eq. 6), 2 (semi-Hertzian), 3 (strips), 4 (strips, wide on the tread), 5 (strips, parabolic) or 6 (strips, fine)",
            );
        }
        let k_r = self.rail_lateral_stiffness;
        if !(k_r == 0.0 || (RAIL_LATERAL_STIFFNESS_MIN..=RAIL_LATERAL_STIFFNESS_MAX).contains(&k_r))
        {
            return out(
                "rail_lateral_stiffness",
                k_r,
                "0 (rigid rail) or 1e6 N/m <= rail_lateral_stiffness <= 1e10 N/m",
            );
        }
        if !(SPEED_MODE_PARAMETER..=SPEED_MODE_INPUT).contains(&self.speed_mode) {
            return out(
                "speed_mode",
                f64::from(self.speed_mode),
                "1 (the speed parameter) or 2 (the speed input)",
            );
        }
        let r = self.curve_radius;
        if !(r == 0.0 || (CURVE_RADIUS_MIN..=CURVE_RADIUS_MAX).contains(&r.abs())) {
            return out(
                "curve_radius",
                r,
                "0 (tangent track) or 50 m <= |curve_radius| <= 1e6 m (positive left, negative right)",
            );
        }
        if !(self.curve_cant.is_finite() && (0.0..=CURVE_CANT_MAX).contains(&self.curve_cant)) {
            return out("curve_cant", self.curve_cant, "0 <= curve_cant <= 0.3 m");
        }
        if !(self.transition_length.is_finite()
            && (TRANSITION_LENGTH_MIN..=CURVE_LENGTH_MAX).contains(&self.transition_length))
        {
            return out(
                "transition_length",
                self.transition_length,
                "1 m <= transition_length <= 1e5 m",
            );
        }
        if !(self.curve_length.is_finite() && (0.0..=CURVE_LENGTH_MAX).contains(&self.curve_length))
        {
            return out(
                "curve_length",
                self.curve_length,
                "0 <= curve_length <= 1e5 m",
            );
        }
        if !(self.curve_start.is_finite()
            && (CURVE_START_MIN..=CURVE_LENGTH_MAX).contains(&self.curve_start))
        {
            return out(
                "curve_start",
                self.curve_start,
                "1e-3 m <= curve_start <= 1e5 m (the run starts on tangent track)",
            );
        }
        if !(TRACK_RIGID..=TRACK_LUMPED).contains(&self.track_model) {
            return out(
                "track_model",
                f64::from(self.track_model),
                "0 (rigid rail) or 1 (rail and sleeper masses on pads and ballast)",
            );
        }
        if self.track_model == TRACK_LUMPED && k_r != 0.0 {
            return out(
                "rail_lateral_stiffness",
                k_r,
                "0 with track_model = 1 (the lumped track carries the rail on its own lateral pad and ballast)",
            );
        }
        if !(0.0..=RAIL_INCLINATION_MAX).contains(&self.rail_inclination) {
            return out(
                "rail_inclination",
                self.rail_inclination,
                "0 <= rail_inclination <= 0.1 rad (1:20 = 0.05, 1:40 = 0.025)",
            );
        }
        if !(NEWTON_FAST..=NEWTON_RAIL_HEADS).contains(&self.newton_mode) {
            return out(
                "newton_mode",
                f64::from(self.newton_mode),
                "1 (fast), 2 (the reference), 3 (predicted convergence), 4 (bounded prediction), 5 (bounded prediction at 1e-4 of the smallest wheel load) 6 (5 with the switching suspension damping in the iteration matrix) or 7 (6 with a flexible rail's head deflections as Newton unknowns)",
            );
        }
        if !(self.start_position.is_finite() && self.start_position.abs() <= START_POSITION_MAX) {
            return out(
                "start_position",
                self.start_position,
                "-1e6 m <= start_position <= 1e6 m",
            );
        }
        if !(CREEP_FASTSIM..=CREEP_FASTSIM_TABLE).contains(&self.creep_model) {
            return out(
                "creep_model",
                f64::from(self.creep_model),
                "1 (FASTSIM), 2 (Polach) or 3 (FASTSIM, full adhesion in closed form)",
            );
        }
        Ok(())
    }
}

/// Forces and derailment quotients of one wheel, as output.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WheelOutputs {
    /// Total normal force over all contact patches, N.
    pub normal: f64,
    /// Vertical wheel-rail force P, N (upwards on the wheel).
    pub vertical: f64,
    /// Lateral wheel-rail force Q, N, positive pushing the rail outwards.
    pub lateral: f64,
    /// Derailment quotient Q/P (0 while the wheel is off the rail).
    pub qp: f64,
    /// Wheel unloading (P0 - P)/P0, positive when the wheel unloads.
    pub unloading: f64,
    /// Lateral deflection of the rail head under the wheel, m, positive outwards (0 on the
    /// rigid rail).
    pub rail_y: f64,
    /// Vertical deflection of the rail head under the wheel, m, up positive (0 unless
    /// `track_model` = 1).
    pub rail_z: f64,
    /// Force the wheel puts on its rail, N, track axes (x forward, y left, z up): minus the
    /// rail's force on the wheel.
    pub rail_force: [f64; 3],
    /// Lateral position of the contact point on the rail, m, track y from the rail head's
    /// crown (normal-force weighted over the patches; 0 off the rail).
    pub contact_y: f64,
    /// The internal track's rail height under the wheel, m (the irregularity, up positive;
    /// rail inputs not included).
    pub track_z: f64,
    /// Its rate V dr/dx under the moving wheel, m/s.
    pub track_vz: f64,
    /// The internal track's lateral rail position under the wheel, m, track y.
    pub track_y: f64,
    /// Its rate V dy/dx under the moving wheel, m/s.
    pub track_vy: f64,
}

/// Every declared output, SI. Each field is one row (or one loop of rows) of the FMI
/// variable table. Declare an output only when it is computed for real.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Outputs {
    /// Distance travelled along the track since the start, m: `x = V t`.
    pub x: f64,
    /// Irregularity of the left rail under the leading wheelset, m.
    pub track_left_z: f64,
    /// Irregularity of the right rail under the leading wheelset, m.
    pub track_right_z: f64,
    /// Lateral irregularity of the left rail under the leading wheelset, m, track y (left +).
    pub track_left_y: f64,
    /// Lateral irregularity of the right rail under the leading wheelset, m, track y (left +).
    pub track_right_y: f64,
    /// Cross-level deviation under the leading wheelset, m: left rail top minus right rail top.
    pub track_cross_level: f64,
    /// Gauge deviation under the leading wheelset, m: left rail y minus right rail y (wider +).
    pub track_gauge: f64,
    /// Curvature of the alignment under the leading wheelset, 1/m (positive left).
    pub track_curvature: f64,
    /// Cant under the leading wheelset: height of the left rail top above the right, m
    /// (negative in a canted left-hand curve).
    pub track_cant: f64,
    /// Cant deficiency under the leading wheelset, m: s V^2 |kappa| / g less the outer rail's
    /// superelevation (s = 1.5 m; negative for a cant excess, 0 on tangent track).
    pub track_cant_deficiency: f64,
    /// `wheel[i][0]` left, `wheel[i][1]` right wheel of wheelset i (0 leads).
    pub wheel: [[WheelOutputs; 2]; N_WHEELSETS],
    /// Lateral displacement of each wheelset from the track centre line, m.
    pub wheelset_y: [f64; N_WHEELSETS],
    /// Yaw angle of each wheelset, rad.
    pub wheelset_yaw: [f64; N_WHEELSETS],
    /// Axle sum of |Q/P| of each wheelset (Weinstock's quantity).
    pub wheelset_sum_qp: [f64; N_WHEELSETS],
    /// Absolute position of each wheelset's centre along the track, m (the leading one starts
    /// at `start_position`).
    pub wheelset_x: [f64; N_WHEELSETS],
    /// Car body velocity of its centre of mass, m/s, track axes: x absolute along the track
    /// (V + x'), y, z.
    pub body_velocity: [f64; 3],
    /// Car body angle rates (roll, pitch, yaw), rad/s.
    pub body_angle_rate: [f64; 3],
    /// Car body longitudinal acceleration at its centre of mass, absolute (dV/dt + x''), m/s^2.
    pub body_ax: f64,
    /// Absolute position of the car body's centre of mass along the track, m (its coupler
    /// points are `geometry.coupler_semi_distance` ahead and behind).
    pub body_x: f64,
    /// Car body lateral displacement of its centre of mass, m.
    pub body_y: f64,
    /// The car body's coupler points `[front, rear]`: position (x absolute along the track,
    /// y, z above the rail plane, m) and velocity (x absolute, m/s), track axes.
    pub coupler: [CouplerPoint; 2],
    /// Car body pitch angle, rad (nose down positive: about y, left).
    pub body_pitch: f64,
    /// Car body yaw angle, rad (front to the left positive).
    pub body_yaw: f64,
    /// Car body vertical acceleration at its centre of mass, m/s^2 (without gravity).
    pub body_az: f64,
    /// Car body lateral acceleration at its centre of mass, m/s^2.
    pub body_ay: f64,
    /// Car body vertical displacement from its static position, m.
    pub body_z: f64,
    /// Car body roll angle, rad.
    pub body_roll: f64,
    /// Nadal's limit of Q/P (eq. 2) for the wheel profile's flange angle and mu.
    pub limit_nadal: f64,
    /// Weinstock's limit of the axle sum of |Q/P| (eq. 3).
    pub limit_weinstock: f64,
    /// Latched verdicts: Nadal, Weinstock, British, Japanese, Chinese, North American.
    pub derailment: [bool; 6],
    /// Running maximum of Q/P over all wheels.
    pub max_qp: f64,
    /// Running maximum of the axle sum of |Q/P|.
    pub max_sum_qp: f64,
    /// Running maximum of the unloading dP/P0.
    pub max_unloading: f64,
    /// Running maximum of |body.az|, m/s^2.
    pub max_body_az: f64,
    /// Running maximum of |body.ay|, m/s^2.
    pub max_body_ay: f64,
    /// Sperling ride index Wz, vertical.
    pub sperling_z: f64,
    /// Sperling ride index Wz, lateral.
    pub sperling_y: f64,
    /// EN 12299 mean comfort index N_MV at the car body's centre of mass (0 until the first
    /// 5 s block is complete, see `comfort_blocks`).
    pub comfort_n_mv: f64,
    /// Completed 5 s blocks behind `comfort_n_mv` (at most 60, the standard's 5 minutes).
    pub comfort_blocks: i32,
    /// True once a wheel has physically derailed (flange over the rail crown, or lifted
    /// above the flange height); the run stops there.
    pub derailed: bool,
}

/// How a step ended.
#[derive(Clone, Debug, PartialEq)]
pub enum StepOutcome {
    /// The step reached its end; the simulation can go on.
    Continue,
    /// The model ended the run physically (a derailment). The step did not complete; the
    /// state is the one at `last_good_time`.
    Terminated {
        /// Time of the last state that is valid, s.
        last_good_time: f64,
        /// Why the run ended, for the log.
        reason: String,
    },
}

/// Errors of the model, each carrying the offending values.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelError {
    /// A parameter outside its allowed range, or not finite.
    ParameterOutOfRange {
        /// Variable name, as in the FMI variable table.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// An input outside its allowed range, or not finite.
    InputOutOfRange {
        /// Which input.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// A step size that is not a finite positive number, s.
    InvalidStepSize {
        /// The rejected step size, s.
        step: f64,
    },
    /// The step would leave the state non-finite (time or an output overflowed).
    NonFiniteState {
        /// Time at the start of the failed step, s.
        time: f64,
        /// Step size of the failed step, s.
        step: f64,
        /// Which quantity became non-finite.
        quantity: &'static str,
    },
    /// The resources folder is missing or not a directory.
    ResourcesMissing {
        /// The path that was given.
        path: PathBuf,
    },
    /// A saved state that cannot be restored.
    BadState {
        /// Expected length, bytes.
        expected: usize,
        /// Length given, bytes.
        found: usize,
    },
    /// Building the model failed: a file, the track, the contact tables, the equilibrium.
    Setup {
        /// The parameter or part concerned (e.g. "vehicle_file", "static equilibrium").
        part: &'static str,
        /// What went wrong, with the values.
        message: String,
    },
    /// The run reached the end of its measured track file (the rails are not defined beyond).
    OutsideTrack {
        /// The track's message: file, line, where the file ends and where the wheel is.
        message: String,
    },
    /// A communication step longer than one call may take ([`MAX_INTERNAL_STEPS_PER_CALL`]
    /// internal steps): refused before anything runs.
    StepTooLong {
        /// The step asked for, s.
        step: f64,
        /// The internal step, s.
        internal_step: f64,
    },
    /// A saved state whose content cannot be restored here: it was saved on other input
    /// files, or a value in it is not finite or out of its range.
    StateRefused {
        /// What is wrong, naming the file or the value.
        message: String,
    },
    /// The integrator failed (no convergence, a non-finite state).
    Integration {
        /// The integrator's message: times, DOF and residual.
        message: String,
        /// The body and coordinate of the worst DOF.
        body: &'static str,
        /// Its coordinate.
        coordinate: &'static str,
    },
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::ParameterOutOfRange {
                name,
                value,
                allowed,
            } => write!(
                f,
                "parameter {name} = {value} is out of range: allowed {allowed}"
            ),
            ModelError::InputOutOfRange {
                name,
                value,
                allowed,
            } => write!(
                f,
                "input {name} = {value} is out of range: allowed {allowed}"
            ),
            ModelError::InvalidStepSize { step } => {
                write!(f, "step size {step} s is not a finite positive number")
            }
            ModelError::NonFiniteState {
                time,
                step,
                quantity,
            } => write!(
                f,
                "step of {step} s from t = {time} s would make {quantity} non-finite"
            ),
            ModelError::ResourcesMissing { path } => {
                write!(f, "resources folder {} is not a directory", path.display())
            }
            ModelError::BadState { expected, found } => write!(
                f,
                "saved simulation state has {found} bytes, expected {expected}"
            ),
            ModelError::Setup { part, message } => write!(f, "{part}: {message}"),
            ModelError::OutsideTrack { message } => write!(f, "track_file: {message}"),
            ModelError::Integration {
                message,
                body,
                coordinate,
            } => write!(f, "{message} ({coordinate} of the {body})"),
            ModelError::StepTooLong {
                step,
                internal_step,
            } => write!(
                f,
                "a step of {step:?} s is {:?} internal steps of {internal_step:?} s; one step \
                 takes at most {MAX_INTERNAL_STEPS_PER_CALL:e} ({:?} s at this internal_step, \
                 so that one call's work stays bounded): split it into shorter communication steps",
                step / internal_step,
                MAX_INTERNAL_STEPS_PER_CALL * internal_step
            ),
            ModelError::StateRefused { message } => {
                write!(f, "saved simulation state refused: {message}")
            }
        }
    }
}

impl std::error::Error for ModelError {}

/// Resolves a file parameter (vehicle, profiles, measured track): absolute as given,
/// relative against the FMU's resources folder, never the working directory.
pub fn resolve_resource(resources: &Path, name: &str) -> PathBuf {
    let p = Path::new(name);
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        resources.join(p)
    }
}

/// The most internal steps one [`Simulation::do_step`] (one fmi2DoStep) takes: 1e6, 100 s of
/// model time at the default `internal_step` of 1e-4 s (about 15 s of CPU at 14.6 us per
/// step), 1 s at the smallest (1e-6 s). A longer step is refused before anything runs
/// ([`ModelError::StepTooLong`], fmi2Error): without a stop time, fmi2DoStep(0, 1e300) ran
/// for minutes (issue 16). Masters step in milliseconds to seconds.
pub const MAX_INTERNAL_STEPS_PER_CALL: f64 = 1e6;

/// Contact angle (rad, 20 deg) above which a wheel counts as flanging for the derailment
/// check; S1002 treads run below 0.05 rad, the flange root starts near 0.4 rad.
const FLANGE_CHECK_ANGLE: f64 = 0.35;

/// Remainder of a communication step, in internal steps, below which it is taken into the
/// last internal step instead of making a sliver step of its own: 1e-4 h (10 ns at the default
/// 1e-4 s). A master's clock in whole nanoseconds (libcosim) gives steps up to 1 ns off a
/// multiple of h, and a 1 ns Newmark step changed the results by ~1e-6 relative; lengthening
/// one step by 1e-4 of itself does not change its accuracy.
const SLIVER: f64 = 1e-4;

/// Magic of the saved simulation state ("RWSIM" + version 4: the wheel forces carry the
/// rail head deflection and the contact position; the inputs, the distance anchor and the
/// car body accelerations follow the derailment status; version 4 ends with the input files'
/// names, lengths and FNV-1a 64 hashes, `input_files.rs`).
const STATE_MAGIC: u64 = 0x5257_5349_4d00_0004;

/// The whole simulation. Its state is a plain `Clone` value, so an FMU state is a clone.
#[derive(Clone, Debug)]
pub struct Simulation {
    parameters: Parameters,
    wagon: Wagon,
    stepper: WagonStepper,
    assessment: Assessment,
    outputs: Outputs,
    flange_angle: f64,
    /// Set once a wheel derailed: the run cannot continue.
    derailed: Option<String>,
    /// The car body's generalised accelerations (x y z yaw roll pitch) behind the outputs:
    /// the integrator's after a step, the algebraic ones at the new inputs after
    /// [`Simulation::set_inputs`] (the direct feedthrough of the body loads).
    body_acceleration: [f64; 6],
    /// The input files it was built on, by content (a saved state carries them).
    input_files: InputFiles,
}

impl Simulation {
    /// Builds the simulation at t = 0 from validated parameters: reads the vehicle and profile
    /// files (and the measured track) from `resources` (the FMU's resources folder, never the
    /// working directory), synthesises the track, builds the contact tables and solves the
    /// static equilibrium the run starts from.
    pub fn new(parameters: &Parameters, resources: &Path) -> Result<Simulation, ModelError> {
        Simulation::with_horizon(parameters, resources, None)
    }

    /// As [`new`](Self::new), with the run's horizon (its end in model time, s) when known: a
    /// measured track file must then cover the whole run (from the rearmost wheel at t = 0 to
    /// the leading wheel at the horizon) or the construction fails naming the file and line.
    /// Without a horizon only the start is checked, and a step that would take the leading
    /// wheel past the file's end fails with [`ModelError::OutsideTrack`].
    pub fn with_horizon(
        parameters: &Parameters,
        resources: &Path,
        horizon: Option<f64>,
    ) -> Result<Simulation, ModelError> {
        Self::with_inputs_until(
            parameters,
            resources,
            &Inputs::new(parameters.speed),
            horizon,
        )
    }

    /// As [`new`](Self::new) with the partner's inputs at t = 0 (docs/coupling.md): the static
    /// equilibrium is solved with them (the rail positions, the loads, and with
    /// `speed_mode` = 2 the speed input and its derivative).
    pub fn with_inputs(
        parameters: &Parameters,
        resources: &Path,
        inputs: &Inputs,
    ) -> Result<Simulation, ModelError> {
        Self::with_inputs_until(parameters, resources, inputs, None)
    }

    /// [`with_inputs`](Self::with_inputs) and [`with_horizon`](Self::with_horizon) together.
    /// Every input file read is recorded by content ([`Simulation::input_files`]).
    pub fn with_inputs_until(
        parameters: &Parameters,
        resources: &Path,
        inputs: &Inputs,
        horizon: Option<f64>,
    ) -> Result<Simulation, ModelError> {
        let (built, reads) = crate::model::textfile::recording_reads(|| {
            Self::build_from_files(parameters, resources, inputs, horizon)
        });
        let mut simulation = built?;
        simulation.input_files = InputFiles::from_reads(parameters, resources, &reads);
        Ok(simulation)
    }

    /// The input files the simulation was built on: each file parameter's file (and any
    /// other file read), with its length and the FNV-1a 64 of its bytes.
    pub fn input_files(&self) -> &InputFiles {
        &self.input_files
    }

    fn build_from_files(
        parameters: &Parameters,
        resources: &Path,
        inputs: &Inputs,
        horizon: Option<f64>,
    ) -> Result<Simulation, ModelError> {
        parameters.validate()?;
        let lines = InputLines::new(inputs, 0.0);
        validate_inputs(parameters, &lines, 0.0)?;
        let speed_input = parameters.speed_mode == SPEED_MODE_INPUT;
        let speed = if speed_input {
            lines.at(SPEED, 0.0)
        } else {
            parameters.speed
        };
        if !resources.is_dir() {
            return Err(ModelError::ResourcesMissing {
                path: resources.to_path_buf(),
            });
        }
        let setup = |part: &'static str| {
            move |e: &dyn fmt::Display| ModelError::Setup {
                part,
                message: e.to_string(),
            }
        };
        let vehicle =
            VehicleParameters::from_file(&resolve_resource(resources, &parameters.vehicle_file))
                .map_err(|e| setup("vehicle_file")(&e))?;
        let geometry = ContactGeometry {
            nominal_radius: vehicle.geometry.wheel_radius,
            rail_inclination: parameters.rail_inclination,
            ..ContactGeometry::default()
        };
        let (contact, flange_angle) = contact_tables(parameters, resources, &geometry)?;
        let spec = TrackSpec {
            grade: parameters.grade as u8,
            irregularity: match parameters.rail_irregularity {
                RAIL_IRREGULARITY_SIMILAR => RailIrregularity::Similar,
                RAIL_IRREGULARITY_COHERENT => RailIrregularity::Coherent,
                _ => RailIrregularity::Dissimilar,
            },
            // The FMU's seed is an Integer; its 32 bits are the generator's seed
            // (docs/track.md), so negative seeds are distinct tracks too.
            seed: u64::from(parameters.seed as u32),
            convention: if parameters.amplitude_convention == AMPLITUDE_PAPER {
                AmplitudeConvention::Paper
            } else {
                AmplitudeConvention::OneSided
            },
            fade_in_length: parameters.fade_in_length,
            measured_file: if parameters.track_file.is_empty() {
                None
            } else {
                Some(resolve_resource(resources, &parameters.track_file))
            },
            measured_interpolation: MeasuredInterpolation::Cubic,
            spectrum_unit: if parameters.spectrum_unit == SPECTRUM_RADIANS_PER_METRE {
                SpectrumUnit::RadiansPerMetre
            } else {
                SpectrumUnit::CyclesPerMetre
            },
        };
        let track = Track::new(&spec).map_err(|e| setup("track")(&e))?;
        let creep_model = match parameters.creep_model {
            CREEP_POLACH => CreepModel::Polach,
            CREEP_FASTSIM_TABLE => CreepModel::FastsimTable,
            _ => CreepModel::Fastsim,
        };
        let (nx, ny) = CreepSolver::default().grid();
        let creep = CreepSolver::new(creep_model, nx, ny).map_err(|e| setup("creep_model")(&e))?;
        let run = RunParameters {
            speed,
            friction_coefficient: parameters.mu,
            shear_modulus: geometry.young_modulus / (2.0 * (1.0 + geometry.poisson_ratio)),
            poisson_ratio: geometry.poisson_ratio,
        };
        let mut wagon = Wagon::new(&vehicle, &run, Arc::new(track), contact, creep)
            .map_err(|e| setup("vehicle_file")(&e))?;
        wagon
            .set_rail_lateral_stiffness(parameters.rail_lateral_stiffness)
            .map_err(|e| setup("rail_lateral_stiffness")(&e))?;
        wagon.set_start_position(parameters.start_position);
        // A measured file covers the run: from the rearmost wheelset at t = 0 to the leading one
        // at the horizon (both at their nominal positions).
        let rear = (0..N_WHEELSETS)
            .map(|i| wagon.wheelset_track_position(i, 0.0, 0.0))
            .fold(f64::INFINITY, f64::min);
        let end = horizon.map(|t| wagon.wheelset_track_position(0, t.max(0.0), 0.0));
        wagon
            .track()
            .check_coverage(rear, end)
            .map_err(|e| setup("track_file")(&e))?;
        if parameters.curve_radius != 0.0 {
            let alignment = Alignment::designed(&CurveDesign {
                radius: parameters.curve_radius,
                cant: parameters.curve_cant,
                transition_length: parameters.transition_length,
                curve_length: parameters.curve_length,
                start: parameters.curve_start,
            })
            .map_err(|e| setup("curve_radius")(&e))?;
            wagon
                .set_alignment(Some(Arc::new(alignment)))
                .map_err(|e| setup("curve_start")(&e))?;
        }
        // A 7-column track file's curvature and cant channels are the alignment (a file of
        // tangent track, all zeros, keeps the tangent-track path); one curve at a time.
        let measured_alignment = wagon.track().measured_alignment().and_then(|(x, k, c)| {
            k.iter()
                .chain(c)
                .any(|v| *v != 0.0)
                .then(|| Alignment::from_table(x, k, c))
        });
        if let Some(alignment) = measured_alignment {
            if parameters.curve_radius != 0.0 {
                return Err(ModelError::ParameterOutOfRange {
                    name: "curve_radius",
                    value: parameters.curve_radius,
                    allowed: "0 when track_file has curvature or cant channels (the file's curve is the alignment)",
                });
            }
            let alignment = alignment.map_err(|e| setup("track_file")(&e))?;
            wagon
                .set_alignment(Some(Arc::new(alignment)))
                .map_err(|e| setup("track_file")(&e))?;
        }
        wagon.set_speed_input(speed_input);
        wagon.set_inputs(&lines, 0.0);
        let switching = matches!(parameters.newton_mode, NEWTON_SWITCHING | NEWTON_RAIL_HEADS);
        let settings = NewmarkSettings {
            step: parameters.internal_step,
            // The equations are in N and N m with wheel loads of 3.3e4 N: 1 N is 3e-5 of them,
            // and above the ~1e-2 N noise floor of the contact search's iterative refinement
            // (a 1e-12 m gap tolerance on a 1e9 N/m contact), which a tighter tolerance hits.
            residual_tolerance: 1.0,
            predicted_residual_fraction: if matches!(
                parameters.newton_mode,
                NEWTON_BOUNDED_LOAD | NEWTON_SWITCHING | NEWTON_RAIL_HEADS
            ) {
                PREDICTED_RESIDUAL_FRACTION
            } else {
                0.0
            },
            // 1e-10 m: 2e-6 of the 50 micrometre static Hertz penetration.
            displacement_tolerance: 1e-10,
            convergence: match parameters.newton_mode {
                NEWTON_PREDICTED => ConvergenceTest::Predicted,
                NEWTON_BOUNDED | NEWTON_BOUNDED_LOAD | NEWTON_SWITCHING | NEWTON_RAIL_HEADS => {
                    ConvergenceTest::Bounded
                }
                _ => ConvergenceTest::Residual,
            },
            switching_damping: switching,
            contraction_bound: if switching {
                SWITCHING_CONTRACTION_BOUND
            } else {
                NewmarkSettings::default().contraction_bound
            },
            recent_rate_half_life: if switching {
                RECENT_RATE_HALF_LIFE
            } else {
                0.0
            },
            predictor: if parameters.newton_mode == NEWTON_REFERENCE {
                Predictor::Linear
            } else {
                Predictor::Quadratic
            },
            ..NewmarkSettings::default()
        };
        let stepper = if parameters.track_model == TRACK_LUMPED {
            let support = TrackSupport::from_file(&resolve_resource(
                resources,
                &parameters.track_support_file,
            ))
            .map_err(|e| setup("track_support_file")(&e))?;
            WagonStepper::supported(settings, &mut wagon, support)
                .map_err(|e| setup("track_model")(&e))?
        } else if parameters.rail_lateral_stiffness > 0.0
            && parameters.newton_mode == NEWTON_RAIL_HEADS
        {
            WagonStepper::RailHeads(
                RailHeadStepper::start(settings, &mut wagon)
                    .map_err(|e| setup("rail heads")(&e))?,
            )
        } else {
            let (q, v, _) = wagon
                .static_equilibrium()
                .map_err(|e| setup("static equilibrium")(&e))?;
            WagonStepper::Rigid(
                Newmark::new(settings, &mut wagon, 0.0, &q, &v)
                    .map_err(|e| setup("initial acceleration")(&e))?,
            )
        };
        let (q, v) = (*stepper.q(), *stepper.v());
        let assessment = Assessment::new(&AssessmentSettings {
            speed,
            ride_start_time: 0.0,
        })
        .map_err(|e| setup("assessment")(&e))?;
        let mut simulation = Simulation {
            parameters: parameters.clone(),
            wagon,
            stepper,
            assessment,
            outputs: Outputs::default(),
            flange_angle,
            derailed: None,
            body_acceleration: [0.0; 6],
            input_files: InputFiles::default(),
        };
        simulation.body_acceleration = simulation.integrator_body_acceleration();
        simulation.wagon.evaluate(0.0, &q, &v);
        simulation.update_outputs();
        Ok(simulation)
    }

    /// Model time since the start, s.
    pub fn time(&self) -> f64 {
        self.stepper.time()
    }

    /// The parameters the simulation was built with.
    pub fn parameters(&self) -> &Parameters {
        &self.parameters
    }

    /// The wagon (its forces are those of the last evaluation).
    pub fn wagon(&self) -> &Wagon {
        &self.wagon
    }

    /// The integrator (state, statistics).
    pub fn stepper(&self) -> &WagonStepper {
        &self.stepper
    }

    /// The assessment (criteria, maxima, ride indices).
    pub fn assessment(&self) -> &Assessment {
        &self.assessment
    }

    /// The master's inputs last taken (docs/coupling.md).
    pub fn inputs(&self) -> &Inputs {
        self.wagon.inputs().taken()
    }

    /// The inputs as lines in time, as the model uses them.
    pub fn input_lines(&self) -> &InputLines {
        self.wagon.inputs()
    }

    /// Takes the partner's inputs from the present time on (values and first derivatives, see
    /// [`Inputs`]). The outputs that depend on the inputs directly are recomputed at once at the
    /// present state: every wheel's forces, contact position and rail deflection (the contact
    /// is algebraic in the rail position and in the speed), the car body's accelerations (the
    /// body load and coupler forces), its absolute velocity (the speed); the integrator's state
    /// is left as it is. Unchanged inputs change nothing. A non-finite input, or a speed input
    /// outside 0.1..150 m/s with `speed_mode` = 2, is refused and nothing is changed.
    pub fn set_inputs(&mut self, inputs: &Inputs) -> Result<(), ModelError> {
        let t = self.time();
        let old = *self.wagon.inputs();
        let mut lines = old;
        lines.take(inputs, t);
        validate_inputs(&self.parameters, &lines, t)?;
        let changed = |k: usize| {
            old.at(k, t).to_bits() != lines.at(k, t).to_bits()
                || old.derivative(k).to_bits() != lines.derivative(k).to_bits()
        };
        let speed_changed = self.wagon.speed_input() && changed(SPEED);
        let wheels: [[bool; 2]; N_WHEELSETS] = core::array::from_fn(|i| {
            core::array::from_fn(|side| {
                speed_changed || (0..RAIL_QUANTITIES).any(|q| changed(rail_input(i, side, q)))
            })
        });
        let loads_changed = (BODY_LOAD..SPEED).any(changed);
        // Kept to undo inputs whose direct feedthrough is not finite (below).
        let (saved_forces, saved_acceleration) =
            (*self.wagon.wheel_forces(), self.body_acceleration);
        let anchor = self.wagon.distance_anchor();
        self.wagon.set_inputs(&lines, t);
        if self.derailed.is_some() {
            return Ok(());
        }
        // A held speed value that changes at a communication point (a master that passes no
        // derivatives, libcosim: a staircase) is a step of the frame's speed: its d'Alembert
        // load is an impulse, which leaves every body's absolute velocity as it was (see
        // Wagon::add_speed_jump); the accelerations are then solved anew at that state. Below
        // SPEED_JUMP_ROUNDING it is the rounding of a line continued by value and derivative.
        let jump = if self.wagon.speed_input() {
            lines.at(SPEED, t) - old.at(SPEED, t)
        } else {
            0.0
        };
        let impulse = jump.abs() > SPEED_JUMP_ROUNDING;
        let saved_stepper = impulse.then(|| self.stepper.clone());
        if impulse {
            let mut v = *self.stepper.v();
            self.wagon.add_speed_jump(jump, &mut v);
            if let Err(e) = self.stepper.set_velocities(&mut self.wagon, &v) {
                self.wagon.restore_inputs(&old, anchor);
                self.wagon.set_wheel_forces(saved_forces);
                return Err(integration_error(&e));
            }
            self.body_acceleration = self.integrator_body_acceleration();
        }
        if wheels.iter().flatten().any(|&w| w) {
            // The contact is algebraic in the rail position and the speed: the wheels whose
            // inputs changed get their forces at the present state; the others keep those
            // of the step (re-evaluating them would move them by the step's tolerance).
            let mut forces = *self.wagon.wheel_forces();
            let (q, v) = (*self.stepper.q(), *self.stepper.v());
            self.wagon.evaluate(t, &q, &v);
            let fresh = *self.wagon.wheel_forces();
            for i in 0..N_WHEELSETS {
                for side in 0..2 {
                    if wheels[i][side] {
                        forces[i][side] = fresh[i][side];
                    }
                }
            }
            self.wagon.set_wheel_forces(forces);
        }
        if loads_changed && !impulse {
            // The car body's translation equations are m a = F: a force input changes its
            // acceleration by its change over m (moments change only the angular ones). After
            // an impulse the accelerations solved anew include the new loads already.
            let mut mass = DofMatrix::zeros();
            self.wagon.mass_matrix(self.stepper.q(), &mut mass);
            let m = mass[(CAR_BODY_DOF + X, CAR_BODY_DOF + X)];
            let (a, b) = (old.sample(t), lines.sample(t));
            let df = (b.body_force + b.coupler[0] + b.coupler[1])
                - (a.body_force + a.coupler[0] + a.coupler[1]);
            for (j, axis) in [X, Y, Z].into_iter().enumerate() {
                self.body_acceleration[axis] += df[j] / m;
            }
        }
        if speed_changed && !impulse {
            // A new dV/dt is a new d'Alembert load -m dV/dt on every body: the car body's
            // acceleration relative to the frame changes by -d(dV/dt), its absolute one not.
            self.body_acceleration[X] -= lines.derivative(SPEED) - old.derivative(SPEED);
        }
        // Finite inputs can still give infinite forces: a rail displacement rate of 1e300 m/s
        // enters the contact damping (found by tests/proptest_fmu.rs; the outputs were NaN with
        // fmi2OK). Such inputs are refused and undone, so the outputs stay those before.
        let finite_wheel = |w: &WheelForce| {
            [w.normal, w.contact_angle, w.rail_y, w.contact_y]
                .iter()
                .chain(w.force.iter())
                .all(|x| x.is_finite())
        };
        let finite = self.wagon.wheel_forces().iter().flatten().all(finite_wheel)
            && self.body_acceleration.iter().all(|x| x.is_finite());
        if !finite {
            if let Some(stepper) = saved_stepper {
                self.stepper = stepper;
            }
            self.wagon.restore_inputs(&old, anchor);
            self.wagon.set_wheel_forces(saved_forces);
            self.body_acceleration = saved_acceleration;
            let k = (0..N_INPUTS).find(|&k| changed(k)).unwrap_or(SPEED);
            return Err(ModelError::InputOutOfRange {
                name: crate::model::inputs::input_name(k),
                value: if lines.derivative(k) != old.derivative(k) {
                    lines.derivative(k)
                } else {
                    lines.at(k, t)
                },
                allowed: "a value and derivative (fmi2SetRealInputDerivatives) whose contact and \
                          body forces stay finite",
            });
        }
        self.update_outputs();
        Ok(())
    }

    /// The car body's accelerations of the integrator's state.
    fn integrator_body_acceleration(&self) -> [f64; 6] {
        let a = self.stepper.a();
        core::array::from_fn(|j| a[CAR_BODY_DOF + j])
    }

    /// The assessment input of the present state: every wheel's Q and P, the body's
    /// accelerations at its centre of mass.
    fn assess_input(&self) -> AssessInput {
        let p0 = self.wagon.static_wheel_load();
        let mut input = AssessInput::default();
        for (inputs, forces) in input.wheel.iter_mut().zip(self.wagon.wheel_forces()) {
            for (s, (wheel, force)) in inputs.iter_mut().zip(forces).enumerate() {
                let w = wheel_outputs(force, s, p0);
                *wheel = WheelInput {
                    q: w.lateral,
                    p: w.vertical.max(0.0),
                    p0,
                    flange_angle: self.flange_angle,
                    mu: self.parameters.mu,
                };
            }
        }
        let a = self.stepper.a();
        input.body_ax = a[CAR_BODY_DOF + X];
        input.body_ay = a[CAR_BODY_DOF + Y];
        input.body_az = a[CAR_BODY_DOF + Z];
        input
    }

    /// Outputs from the wagon's last evaluation, the integrator state and the assessment.
    fn update_outputs(&mut self) {
        let t = self.time();
        let q = *self.stepper.q();
        let p0 = self.wagon.static_wheel_load();
        let v = *self.stepper.v();
        let speed = self.wagon.speed_at(t);
        let o = &mut self.outputs;
        o.x = self.wagon.distance(t);
        let x_lead = self
            .wagon
            .wheelset_track_position(0, t, q[wheelset_dof(0) + X]);
        let (left, right) = (
            self.wagon.track().rail(Side::Left, x_lead),
            self.wagon.track().rail(Side::Right, x_lead),
        );
        o.track_left_z = left.z;
        o.track_right_z = right.z;
        o.track_left_y = left.y;
        o.track_right_y = right.y;
        o.track_cross_level = left.z - right.z;
        o.track_gauge = left.y - right.y;
        if let Some(alignment) = self.wagon.alignment() {
            let point = alignment.at(x_lead);
            o.track_curvature = point.curvature;
            o.track_cant = point.cant;
            o.track_cant_deficiency = cant_deficiency(&point, self.parameters.speed, GRAVITY);
        }
        let forces = self.wagon.wheel_forces();
        for (i, wheelset) in forces.iter().enumerate() {
            let d = wheelset_dof(i);
            let x_i = self.wagon.wheelset_track_position(i, t, q[d + X]);
            for (s, f) in wheelset.iter().enumerate() {
                o.wheel[i][s] = wheel_outputs(f, s, p0);
                o.wheel[i][s].rail_z = self.stepper.rail_motion(i, s).z;
                let side = if s == 0 { Side::Left } else { Side::Right };
                let rail = self.wagon.track().rail(side, x_i);
                o.wheel[i][s].track_z = rail.z;
                o.wheel[i][s].track_vz = speed * rail.slope;
                o.wheel[i][s].track_y = rail.y;
                o.wheel[i][s].track_vy = speed * rail.y_slope;
            }
            o.wheelset_x[i] = x_i;
            o.wheelset_y[i] = q[d + Y];
            o.wheelset_yaw[i] = q[d + YAW];
            o.wheelset_sum_qp[i] = self.assessment.wheelset_sum_qp(i);
        }
        let b = &self.body_acceleration;
        o.body_az = b[Z];
        o.body_ay = b[Y];
        o.body_ax = self.wagon.frame_acceleration() + b[X];
        o.body_z = q[CAR_BODY_DOF + Z];
        o.body_roll = q[CAR_BODY_DOF + ROLL];
        o.body_x = self.wagon.start_position() + o.x + q[CAR_BODY_DOF + X];
        o.body_y = q[CAR_BODY_DOF + Y];
        o.body_pitch = q[CAR_BODY_DOF + PITCH];
        o.body_yaw = q[CAR_BODY_DOF + YAW];
        o.body_velocity = [
            speed + v[CAR_BODY_DOF + X],
            v[CAR_BODY_DOF + Y],
            v[CAR_BODY_DOF + Z],
        ];
        o.body_angle_rate = [
            v[CAR_BODY_DOF + ROLL],
            v[CAR_BODY_DOF + PITCH],
            v[CAR_BODY_DOF + YAW],
        ];
        o.coupler = self.wagon.coupler_points(t, &q, &v);
        let v = self.assessment.verdicts();
        o.derailment = [
            v.nadal.tripped,
            v.weinstock.tripped,
            v.british.tripped,
            v.japanese.tripped,
            v.china.tripped,
            v.north_america.tripped,
        ];
        let m = self.assessment.maxima();
        o.max_qp = m.qp.max(0.0);
        o.max_sum_qp = m.sum_qp.max(0.0);
        o.max_unloading = m.unloading.max(0.0);
        o.max_body_az = m.body_az;
        o.max_body_ay = m.body_ay;
        o.limit_nadal = crate::model::assess::nadal_limit(self.flange_angle, self.parameters.mu);
        o.limit_weinstock = crate::model::assess::weinstock_limit(
            self.flange_angle,
            self.parameters.mu,
            self.parameters.mu,
        );
        o.sperling_z = self.assessment.sperling_z();
        o.sperling_y = self.assessment.sperling_y();
        o.comfort_n_mv = self.assessment.comfort_n_mv().unwrap_or(0.0);
        o.comfort_blocks = self.assessment.comfort_blocks() as i32;
        o.derailed = self.derailed.is_some();
    }

    /// The physical derailment check after a step: a flange tip past the rail crown, or a wheel
    /// lifted so far that its flange tip is above the rail top. Returns the message.
    fn derailment_check(&self) -> Option<String> {
        // Climbing needs a flange contact, leaving the rail a wheel without contact: while every
        // wheel rolls on its tread the flange tips are far below the rail tops (about -28 mm),
        // so the eight flange-position searches are skipped on the hot path.
        let forces = self.wagon.wheel_forces();
        if forces
            .iter()
            .flatten()
            .all(|w| w.patches > 0 && w.contact_angle < FLANGE_CHECK_ANGLE)
        {
            return None;
        }
        let t = self.time();
        let q = self.stepper.q();
        for i in 0..N_WHEELSETS {
            let pose = self.wagon.wheelset_pose_on_rails(i, t, q);
            let x = self
                .wagon
                .wheelset_track_position(i, t, q[wheelset_dof(i) + X]);
            for (s, side) in [Side::Left, Side::Right].into_iter().enumerate() {
                let rail = self.wagon.track().rail(side, x);
                // Relative to its rail head, which a flexible rail has moved by rail_y, the
                // track's lateral irregularity by rail.y and a rail input by its displacement;
                // on a track that gives, the rail head is also pressed down by rail_z.
                let input = self.wagon.rail_input(i, s);
                let rail_z = rail.z + self.stepper.rail_motion(i, s).z + input.z;
                let relative = WheelsetPose {
                    y: pose.y - forces[i][s].rail_y - rail.y - input.y,
                    ..pose
                };
                let climb = self.wagon.contact().flange_climb(side, &relative, rail_z);
                if climb.tip_past_crown > 0.0 || climb.tip_height > 0.0 {
                    return Some(format!(
                        "wheelset {} {} wheel derailed at t = {t:.4} s, {x:.2} m along the track: \
                         flange tip {:.1} mm above the rail top and {:.1} mm past its crown \
                         (wheelset y = {:.1} mm, roll = {:.2} mrad)",
                        i + 1,
                        if side == Side::Left { "left" } else { "right" },
                        climb.tip_height * 1e3,
                        climb.tip_past_crown * 1e3,
                        pose.y * 1e3,
                        pose.roll * 1e3
                    ));
                }
            }
        }
        None
    }

    /// Whether [`do_step`](Self::do_step) takes a step of `step` s: finite, positive and at
    /// most [`MAX_INTERNAL_STEPS_PER_CALL`] internal steps long (a rounding of 1e-9 of it
    /// over is taken).
    pub fn check_step(&self, step: f64) -> Result<(), ModelError> {
        if !(step.is_finite() && step > 0.0) {
            return Err(ModelError::InvalidStepSize { step });
        }
        let h = self.parameters.internal_step;
        if step > MAX_INTERNAL_STEPS_PER_CALL * h * (1.0 + 1e-9) {
            return Err(ModelError::StepTooLong {
                step,
                internal_step: h,
            });
        }
        Ok(())
    }

    /// Advances by `step` seconds, ending exactly at `time() + step`, with internal steps of
    /// `internal_step` (the last one shortened). After each internal step the outputs and the
    /// assessment are updated and the derailment check runs. On an integration failure the state
    /// is left at the last good internal step; on a derailment the run stops there for good.
    /// Allocates nothing.
    pub fn do_step(&mut self, step: f64) -> Result<StepOutcome, ModelError> {
        self.check_step(step)?;
        if let Some(reason) = &self.derailed {
            return Ok(StepOutcome::Terminated {
                last_good_time: self.time(),
                reason: reason.clone(),
            });
        }
        let t_start = self.time();
        let t_end = t_start + step;
        if !t_end.is_finite() {
            return Err(ModelError::NonFiniteState {
                time: t_start,
                step,
                quantity: "time",
            });
        }
        if self.wagon.speed_input() {
            let v_end = self.wagon.speed_at(t_end);
            if !(v_end.is_finite() && (SPEED_MIN..=SPEED_MAX).contains(&v_end)) {
                return Err(ModelError::InputOutOfRange {
                    name: "speed input",
                    value: v_end,
                    allowed: "0.1 m/s <= speed <= 150 m/s over the whole step (value + derivative * step)",
                });
            }
        }
        let h = self.parameters.internal_step;
        // Step ends are t_start + k h, each rounded once; a remainder within SLIVER h of the end
        // is taken into the last step, so no sliver step is made.
        let slack = SLIVER * h + 4.0 * f64::EPSILON * t_end.abs();
        let mut k = 1.0;
        // The outputs are a function of the state, the wheel forces and the assessment: they
        // are computed once, at the end of the call (or where it ends early), not after every
        // internal step (6 k instructions per step, 3.5 % of a Hertz step; issue 14).
        let mut stepped = false;
        while self.time() < t_end {
            let t_k = t_start + k * h;
            let t_next = if t_k >= t_end - slack { t_end } else { t_k };
            let t_before = self.time();
            // A measured track ends somewhere: refuse to roll the leading wheel off it.
            let x_lead = self.wagon.wheelset_track_position(
                0,
                t_next,
                self.stepper.q()[wheelset_dof(0) + X],
            );
            if let Some(e) = self.wagon.track().beyond_end(x_lead) {
                if stepped {
                    self.update_outputs();
                }
                return Err(ModelError::OutsideTrack {
                    message: format!("at t = {t_next:.6} s: {e}"),
                });
            }
            let halvings = self.stepper.settings().max_halvings;
            if let Err(e) = self
                .stepper
                .step_with_halving(&mut self.wagon, t_next, halvings)
            {
                let mut error = integration_error(&e);
                if let (
                    NewmarkError::NotConverged { .. },
                    ModelError::Integration { message, .. },
                ) = (&e, &mut error)
                {
                    // Name the force law that is not continuous, if one is (a large residual
                    // with a tiny correction), then restore the scratch of the last good state.
                    let f = self.stepper.failed_iterate();
                    if let Some(found) = self
                        .wagon
                        .locate_discontinuity(f.time, f.step, &f.q, &f.v, &f.a, &f.da)
                    {
                        message.push_str("; ");
                        message.push_str(&found);
                    }
                }
                // Restores the scratch of the last good state, and brings the assessment and
                // the outputs to it.
                self.settle_after_failure(t_before);
                return Err(error);
            }
            // The wheel forces are those of the last residual evaluation of the step, at the
            // converged iterate (within the displacement tolerance of the accepted state). (An
            // assessment error, a non-finite input the converged Newton iteration excludes,
            // leaves the outputs of the call before.)
            let input = self.assess_input();
            self.assessment
                .update(self.time() - t_before, &input)
                .map_err(|e| ModelError::Setup {
                    part: "assessment",
                    message: e.to_string(),
                })?;
            self.body_acceleration = self.integrator_body_acceleration();
            stepped = true;
            if let Some(reason) = self.derailment_check() {
                self.derailed = Some(reason.clone());
                self.update_outputs();
                self.outputs.derailed = true;
                return Ok(StepOutcome::Terminated {
                    last_good_time: self.time(),
                    reason,
                });
            }
            k += 1.0;
        }
        if stepped {
            self.update_outputs();
        }
        Ok(StepOutcome::Continue)
    }

    /// After a failed internal step begun at `t_before`: the integrator kept its last accepted
    /// state, at `time()` (a halving may have advanced it inside the step), while the wheel
    /// forces are those of the failed iteration and the outputs those of the last completed
    /// internal step. Evaluates the wagon at the accepted state and brings the assessment and
    /// the outputs to it, so that after fmi2Discard the outputs are those of
    /// fmi2LastSuccessfulTime.
    fn settle_after_failure(&mut self, t_before: f64) {
        let t = self.time();
        let (q, v) = (*self.stepper.q(), *self.stepper.v());
        self.wagon.evaluate(t, &q, &v);
        if t > t_before {
            let input = self.assess_input();
            // A failing assessment leaves its previous values: the step fails either way.
            let _ = self.assessment.update(t - t_before, &input);
        }
        self.update_outputs();
    }

    /// Every declared output at `time()`.
    pub fn outputs(&self) -> &Outputs {
        &self.outputs
    }

    /// Appends the dynamic state (not the parameters) to `out`, pointer-free, little-endian:
    /// the integrator's whole state (so a restored run continues bit for bit), the
    /// assessment's, the wheel forces of the last evaluation and the derailment status.
    pub fn save_state(&self, out: &mut Vec<u8>) {
        let word = |out: &mut Vec<u8>, x: u64| out.extend_from_slice(&x.to_le_bytes());
        word(out, STATE_MAGIC);
        let mut integrator = Vec::new();
        self.stepper.write_state(&mut integrator);
        word(out, integrator.len() as u64);
        out.extend_from_slice(&integrator);
        let mut assessment = Vec::new();
        self.assessment.save(&mut assessment);
        word(out, assessment.len() as u64);
        for x in assessment {
            word(out, x.to_bits());
        }
        let forces = self.wagon.wheel_forces();
        for wheelset in forces {
            for w in wheelset {
                for x in [
                    w.normal,
                    w.force.x,
                    w.force.y,
                    w.force.z,
                    w.contact_angle,
                    w.rail_y,
                    w.contact_y,
                ] {
                    word(out, x.to_bits());
                }
                word(out, w.patches as u64);
            }
        }
        let reason = self.derailed.as_deref().unwrap_or("");
        word(out, u64::from(self.derailed.is_some()));
        word(out, reason.len() as u64);
        out.extend_from_slice(reason.as_bytes());
        self.wagon.inputs().save(out);
        let (t0, s0) = self.wagon.distance_anchor();
        for x in [t0, s0].iter().chain(&self.body_acceleration) {
            word(out, x.to_bits());
        }
        self.input_files.save(out);
    }

    /// Restores a state written by [`save_state`](Self::save_state) on a simulation built
    /// by [`new`](Self::new) with the same parameters.
    pub fn restore_state(&mut self, data: &[u8]) -> Result<(), ModelError> {
        let bad = |found: usize| ModelError::BadState { expected: 0, found };
        let mut at = 0usize;
        let word = |at: &mut usize| -> Result<u64, ModelError> {
            let bytes: [u8; 8] = data
                .get(*at..*at + 8)
                .and_then(|b| b.try_into().ok())
                .ok_or(bad(data.len()))?;
            *at += 8;
            Ok(u64::from_le_bytes(bytes))
        };
        if word(&mut at)? != STATE_MAGIC {
            return Err(bad(data.len()));
        }
        let n = word(&mut at)? as usize;
        let integrator = data.get(at..at.saturating_add(n)).ok_or(bad(data.len()))?;
        at += n;
        let mut stepper = self.stepper.clone();
        stepper
            .read_state(integrator)
            .map_err(|_| bad(data.len()))?;
        let n = word(&mut at)? as usize;
        if n > data.len() / 8 {
            return Err(bad(data.len()));
        }
        let mut values = Vec::with_capacity(n);
        for _ in 0..n {
            values.push(f64::from_bits(word(&mut at)?));
        }
        let mut assessment = self.assessment.clone();
        assessment.restore(&values).map_err(|_| bad(data.len()))?;
        let mut forces = *self.wagon.wheel_forces();
        for wheelset in forces.iter_mut() {
            for w in wheelset.iter_mut() {
                let mut v = [0.0; 7];
                for x in v.iter_mut() {
                    *x = f64::from_bits(word(&mut at)?);
                }
                w.normal = v[0];
                w.force = nalgebra::Vector3::new(v[1], v[2], v[3]);
                w.contact_angle = v[4];
                w.rail_y = v[5];
                w.contact_y = v[6];
                w.patches = word(&mut at)? as usize;
            }
        }
        let derailed = word(&mut at)? != 0;
        let n = word(&mut at)? as usize;
        let reason = data.get(at..at.saturating_add(n)).ok_or(bad(data.len()))?;
        at += n;
        let inputs = data
            .get(at..at.saturating_add(InputLines::SAVED_BYTES))
            .and_then(InputLines::restore)
            .ok_or(bad(data.len()))?;
        at += InputLines::SAVED_BYTES;
        let mut tail = [0.0; 8];
        for x in tail.iter_mut() {
            *x = f64::from_bits(word(&mut at)?);
        }
        let files = InputFiles::read_saved(data, &mut at).ok_or(bad(data.len()))?;
        if at != data.len() || tail.iter().any(|x| !x.is_finite()) {
            return Err(bad(data.len()));
        }
        // A state continues only on the data it was saved on (issue 16).
        self.input_files
            .check_saved(&files)
            .map_err(|message| ModelError::StateRefused { message })?;
        // A blob with a valid checksum may still hold values no run makes (issue 16: a NaN
        // wheel force was given out with fmi2OK): every value is checked before it is taken.
        check_restored(&stepper, &forces, tail[0])?;
        let reason = String::from_utf8(reason.to_vec()).map_err(|_| bad(data.len()))?;
        if [stepper.time()]
            .iter()
            .chain(stepper.q().iter())
            .any(|x| !x.is_finite())
        {
            return Err(ModelError::NonFiniteState {
                time: stepper.time(),
                step: 0.0,
                quantity: "restored state",
            });
        }
        validate_inputs(&self.parameters, &inputs, tail[0])?;
        self.stepper = stepper;
        self.assessment = assessment;
        self.wagon.restore_inputs(&inputs, (tail[0], tail[1]));
        self.body_acceleration = core::array::from_fn(|j| tail[2 + j]);
        self.wagon.set_wheel_forces(forces);
        self.wagon.accept_rail_state(self.stepper.time());
        self.stepper.place_rails(&mut self.wagon);
        self.derailed = derailed.then_some(reason);
        self.update_outputs();
        Ok(())
    }
}

/// The checks of a restored state beyond its layout: the integrator's time, coordinates,
/// velocities and accelerations finite (time >= 0); every wheel force finite, its normal
/// force >= 0, its contact angle within +-pi and at most MAX_PATCHES patches; the distance
/// anchor's time within the run. The error names the value.
fn check_restored(
    stepper: &WagonStepper,
    forces: &[[WheelForce; 2]; N_WHEELSETS],
    anchor_time: f64,
) -> Result<(), ModelError> {
    let refuse = |message: String| Err(ModelError::StateRefused { message });
    let t = stepper.time();
    if !(t.is_finite() && t >= 0.0) {
        return refuse(format!("integrator time {t:?} s is not a finite time >= 0"));
    }
    for (what, values) in [
        ("coordinate", stepper.q().as_slice()),
        ("velocity", stepper.v().as_slice()),
        ("acceleration", stepper.a().as_slice()),
    ] {
        if let Some(k) = values.iter().position(|x| !x.is_finite()) {
            return refuse(format!("integrator {what} {k} is {:?}", values[k]));
        }
    }
    for (i, wheelset) in forces.iter().enumerate() {
        for (side, w) in wheelset.iter().enumerate() {
            let wheel = format!(
                "wheelset {} {} wheel",
                i + 1,
                if side == 0 { "left" } else { "right" }
            );
            let values = [
                ("normal force", w.normal),
                ("force x", w.force.x),
                ("force y", w.force.y),
                ("force z", w.force.z),
                ("contact angle", w.contact_angle),
                ("rail_y", w.rail_y),
                ("contact_y", w.contact_y),
            ];
            if let Some((name, x)) = values.iter().find(|(_, x)| !x.is_finite()) {
                return refuse(format!("{wheel}: {name} is {x:?}"));
            }
            if w.normal < 0.0 {
                return refuse(format!("{wheel}: normal force {:?} N < 0", w.normal));
            }
            if w.contact_angle.abs() > std::f64::consts::PI {
                return refuse(format!(
                    "{wheel}: contact angle {:?} rad beyond +-pi",
                    w.contact_angle
                ));
            }
            if w.patches > crate::model::contact::MAX_PATCHES {
                return refuse(format!(
                    "{wheel}: {} contact patches, at most {}",
                    w.patches,
                    crate::model::contact::MAX_PATCHES
                ));
            }
        }
    }
    if !(0.0..=t).contains(&anchor_time) {
        return refuse(format!(
            "distance anchor time {anchor_time:?} s is not within the run (0..{t:?} s)"
        ));
    }
    Ok(())
}

/// Checks the inputs at time `t`: every value and derivative finite; with the speed input
/// (`speed_mode` = 2) the speed within 0.1..150 m/s.
fn validate_inputs(parameters: &Parameters, inputs: &InputLines, t: f64) -> Result<(), ModelError> {
    for k in 0..N_INPUTS {
        let (u, d) = (inputs.at(k, t), inputs.derivative(k));
        if !(u.is_finite() && d.is_finite()) {
            return Err(ModelError::InputOutOfRange {
                name: crate::model::inputs::input_name(k),
                value: if u.is_finite() { d } else { u },
                allowed: "finite values and derivatives",
            });
        }
    }
    let v = inputs.at(SPEED, t);
    if parameters.speed_mode == SPEED_MODE_INPUT && !(SPEED_MIN..=SPEED_MAX).contains(&v) {
        return Err(ModelError::InputOutOfRange {
            name: "speed input",
            value: v,
            allowed: "0.1 m/s <= speed <= 150 m/s",
        });
    }
    Ok(())
}

/// Output quantities of one wheel (side 0 left, 1 right) from its contact force: P upwards,
/// Q positive pushing the rail outwards, Q/P (0 off the rail), unloading (P0 - P)/P0.
/// The contact tables of the parameters' wheel and rail profiles (and the wheel's largest
/// flange angle), shared by every simulation of the process with the same profile files
/// (byte for byte), geometry, normal model and refinement: they are immutable, and building them is most
/// of a simulation's set-up (the range table, the Hertz table; 0.1-0.2 s), which a study of
/// many short runs or an FMU instantiated again would otherwise pay every time.
fn contact_tables(
    parameters: &Parameters,
    resources: &Path,
    geometry: &ContactGeometry,
) -> Result<(Arc<WheelRailContact>, f64), ModelError> {
    struct Entry {
        wheel: Vec<u8>,
        rail: Vec<u8>,
        geometry: ContactGeometry,
        normal_model: NormalModel,
        refine: Refine,
        strip_cut: StripCut,
        strip_rule: StripRule,
        contact: Arc<WheelRailContact>,
        flange_angle: f64,
    }
    /// Entries kept (the most recent); a study uses one.
    const KEEP: usize = 4;
    static TABLES: std::sync::Mutex<Vec<Entry>> = std::sync::Mutex::new(Vec::new());
    let setup = |part: &'static str| {
        move |e: &dyn fmt::Display| ModelError::Setup {
            part,
            message: e.to_string(),
        }
    };
    let normal_model = match parameters.normal_contact {
        NORMAL_SEMI_HERTZIAN => NormalModel::SemiHertzian,
        NORMAL_STRIPS | NORMAL_STRIPS_WIDE_TREAD | NORMAL_STRIPS_PARABOLIC | NORMAL_STRIPS_FINE => {
            NormalModel::Strips
        }
        _ => NormalModel::Hertz,
    };
    // The reference step keeps the reference refinement of the contact search (issue 14).
    let refine = if parameters.newton_mode == NEWTON_REFERENCE {
        Refine::Bracketed
    } else {
        Refine::FromVertex
    };
    let (strip_cut, strip_rule) = match parameters.normal_contact {
        NORMAL_STRIPS_WIDE_TREAD => (StripCut::Interval, StripRule::Midpoint),
        NORMAL_STRIPS_PARABOLIC => (StripCut::Interval, StripRule::Parabola),
        NORMAL_STRIPS_FINE => (StripCut::Fine, StripRule::Midpoint),
        _ => (StripCut::Arc, StripRule::Midpoint),
    };
    let wheel_path = resolve_resource(resources, &parameters.wheel_profile);
    let rail_path = resolve_resource(resources, &parameters.rail_profile);
    // Unreadable files are not looked up: the parsers below say what is wrong with them.
    // Read with the bounded reader: a plain read blocks on a FIFO (tests/python/test_audit.py).
    let read = |path: &Path| {
        crate::model::textfile::read_text(path)
            .ok()
            .map(String::into_bytes)
    };
    let bytes = read(&wheel_path).zip(read(&rail_path));
    if let Some((wheel, rail)) = &bytes {
        let tables = TABLES.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(e) = tables.iter().find(|e| {
            e.wheel == *wheel
                && e.rail == *rail
                && e.geometry == *geometry
                && e.normal_model == normal_model
                && e.refine == refine
                && e.strip_cut == strip_cut
                && e.strip_rule == strip_rule
        }) {
            return Ok((Arc::clone(&e.contact), e.flange_angle));
        }
    }
    let wheel = WheelProfile::from_file(&wheel_path).map_err(|e| setup("wheel_profile")(&e))?;
    let rail = RailProfile::from_file(&rail_path).map_err(|e| setup("rail_profile")(&e))?;
    let contact = Arc::new(
        WheelRailContact::new(&wheel, &rail, geometry)
            .map_err(|e| setup("wheel_profile / rail_profile")(&e))?
            .with_normal_model(normal_model)
            .with_refine(refine)
            .with_strip_cut(strip_cut)
            .with_strip_rule(strip_rule),
    );
    let flange_angle = wheel.max_flange_angle();
    if let Some((wheel, rail)) = bytes {
        let mut tables = TABLES.lock().unwrap_or_else(|e| e.into_inner());
        if tables.len() >= KEEP {
            tables.remove(0);
        }
        tables.push(Entry {
            wheel,
            rail,
            geometry: *geometry,
            normal_model,
            refine,
            strip_cut,
            strip_rule,
            contact: Arc::clone(&contact),
            flange_angle,
        });
    }
    Ok((contact, flange_angle))
}

fn wheel_outputs(f: &WheelForce, side: usize, p0: f64) -> WheelOutputs {
    let outward = if side == 0 { -f.force.y } else { f.force.y };
    let p = f.force.z;
    WheelOutputs {
        normal: f.normal,
        vertical: p,
        lateral: outward,
        qp: if p > 0.0 { outward / p } else { 0.0 },
        unloading: (p0 - p) / p0,
        rail_y: if side == 0 { f.rail_y } else { -f.rail_y },
        rail_z: 0.0,
        rail_force: [-f.force.x, -f.force.y, -f.force.z],
        contact_y: f.contact_y,
        track_z: 0.0,
        track_vz: 0.0,
        track_y: 0.0,
        track_vy: 0.0,
    }
}

/// Maps an integrator failure to the model's error, naming the body and coordinate.
fn integration_error(e: &NewmarkError) -> ModelError {
    let dof = match *e {
        NewmarkError::NotConverged { worst_dof, .. }
        | NewmarkError::NonFinite { worst_dof, .. }
        | NewmarkError::SingularMatrix { worst_dof, .. } => worst_dof,
        _ => usize::MAX,
    };
    let (body, coordinate) = dof_name(dof);
    ModelError::Integration {
        message: e.to_string(),
        body,
        coordinate,
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    fn resources() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("resources")
    }

    #[test]
    fn defaults_are_valid() {
        // The start values of the FMU must pass their own validation.
        assert_eq!(Parameters::default().validate(), Ok(()));
    }

    #[test]
    fn out_of_range_parameters_are_named() {
        // Ranges from the issue: speed > 0, grade 0..=6, rail_irregularity 1..=2, mu in [0, 1].
        type Spoil = fn(&mut Parameters);
        let cases: [(Spoil, &str); 9] = [
            (|p| p.normal_contact = 7, "normal_contact"),
            (|p| p.speed = 0.0, "speed"),
            (|p| p.speed = 0.5 * SPEED_MIN, "speed"),
            (|p| p.speed = f64::NAN, "speed"),
            (|p| p.grade = 7, "grade"),
            (|p| p.grade = -1, "grade"),
            (|p| p.rail_irregularity = 0, "rail_irregularity"),
            (|p| p.mu = f64::INFINITY, "mu"),
            (|p| p.mu = -0.1, "mu"),
        ];
        for (spoil, expected) in cases {
            let mut p = Parameters::default();
            spoil(&mut p);
            match p.validate() {
                Err(ModelError::ParameterOutOfRange { name, .. }) => assert_eq!(name, expected),
                other => panic!("{expected}: expected a range error, got {other:?}"),
            }
            let message = p.validate().unwrap_err().to_string();
            assert!(message.contains(expected), "{message}");
            assert!(message.contains("allowed"), "{message}");
        }
    }

    #[test]
    fn semi_hertzian_normal_contact_carries_the_wagon() {
        // normal_contact = 2: the static equilibrium puts P0 on every wheel (the weight is the
        // weight, whatever the contact law), and the run on grade 1 steps with finite outputs
        // and static-like loads (dP/P0 < 0.5 on 0.2 s of 40 m/s inside the fade-in).
        let p = Parameters {
            normal_contact: NORMAL_SEMI_HERTZIAN,
            ..Parameters::default()
        };
        let mut s = Simulation::new(&p, &resources()).unwrap();
        let p0 = 33_084.0;
        for wheelset in &s.outputs().wheel {
            for wheel in wheelset {
                assert!((wheel.vertical / p0 - 1.0).abs() < 1e-3, "{wheel:?}");
            }
        }
        assert_eq!(s.do_step(0.2), Ok(StepOutcome::Continue));
        for wheelset in &s.outputs().wheel {
            for wheel in wheelset {
                assert!(
                    wheel.normal.is_finite() && wheel.unloading < 0.5,
                    "{wheel:?}"
                );
            }
        }
    }

    #[test]
    fn the_slowest_speed_runs() {
        // SPEED_MIN = 0.1 m/s (below ~1e-7 m/s the static equilibrium was not found, FMI
        // audit): it initializes and steps with finite forces, P near P0 on the ideal track.
        let p = Parameters {
            speed: SPEED_MIN,
            grade: 0,
            ..Parameters::default()
        };
        let mut s = Simulation::new(&p, &resources()).unwrap();
        assert_eq!(s.do_step(0.05), Ok(StepOutcome::Continue));
        let o = s.outputs();
        assert!((o.x - 0.005).abs() < 1e-12);
        let p0 = 33_084.0;
        assert!(
            (o.wheel[0][0].vertical / p0 - 1.0).abs() < 1e-3,
            "{:?}",
            o.wheel[0][0]
        );
    }

    #[test]
    fn distance_is_speed_times_time() {
        // x = V t (ARCHITECTURE.md: the frame moves at V). 40 m/s * 0.25 s * 4 = 40 m,
        // exact in binary floating point.
        let p = Parameters::default();
        let mut s = Simulation::new(&p, &resources()).unwrap();
        assert_eq!(s.outputs().x, 0.0);
        for _ in 0..4 {
            assert_eq!(s.do_step(0.25), Ok(StepOutcome::Continue));
        }
        assert_eq!(s.time(), 1.0);
        assert_eq!(s.outputs().x, 40.0);
    }

    #[test]
    fn a_communication_step_a_hair_over_a_multiple_of_the_internal_step_takes_no_sliver_step() {
        // Regression (issue 13, libcosim): a master's nanosecond clock gives communication
        // steps a few ulps to 1 ns longer than 10 internal steps; the remainder made an 11th
        // Newmark step of 1 ns, which changed the results by ~1e-6 relative. Now it is taken
        // into the 10th step: the same number of internal steps as the exact multiple, and
        // results equal to 1e-7 relative (the run is 20 ns longer: dN/dt times 20 ns is ~2e-9 of N).
        let p = Parameters::default();
        let run = |step: f64| {
            let mut s = Simulation::new(&p, &resources()).unwrap();
            for _ in 0..20 {
                assert_eq!(s.do_step(step), Ok(StepOutcome::Continue));
            }
            s
        };
        let exact = run(1e-3);
        let steps = exact.stepper().statistics().steps;
        for over in [4.0 * f64::EPSILON * 1e-3, 1e-9] {
            let s = run(1e-3 + over);
            assert_eq!(s.stepper().statistics().steps, steps, "over {over:e} s");
            let (a, b) = (exact.outputs(), s.outputs());
            for i in 0..N_WHEELSETS {
                for w in 0..2 {
                    let (na, nb) = (a.wheel[i][w].normal, b.wheel[i][w].normal);
                    assert!(
                        (na - nb).abs() <= 1e-7 * na.abs(),
                        "{na} {nb} over {over:e} s"
                    );
                }
            }
        }
    }

    /// A measured track whose right rail drops by 0.3 m between 2 and 2.5 m: far more than the
    /// 28 mm flange height, so the leading right wheel must leave its rail there.
    pub(crate) fn rail_drop_track(tag: &str) -> PathBuf {
        let path =
            std::env::temp_dir().join(format!("railwagon-drop-{tag}-{}.csv", std::process::id()));
        let mut text = String::from("x,left_z,right_z\n");
        let mut x: f64 = -40.0;
        while x <= 60.0 {
            let drop = -0.3 * ((x - 2.0) / 0.5).clamp(0.0, 1.0);
            text.push_str(&format!("{x},0,{drop}\n"));
            x += 0.05;
        }
        std::fs::write(&path, text).unwrap();
        path
    }

    #[test]
    fn comfort_index_appears_after_the_first_block() {
        // EN 12299: N_MV is over completed 5 s blocks: none (output 0, 0 blocks) before 5 s,
        // one block after. Grade 4 at 40 m/s moves the body by ~0.1 m/s^2, so N_MV = 6 x
        // (weighted rms) lies well inside (0.05, 6): "very comfortable" to "uncomfortable".
        let p = Parameters {
            grade: 4,
            ..Parameters::default()
        };
        let mut s = Simulation::new(&p, &resources()).unwrap();
        s.do_step(4.9).unwrap();
        assert_eq!(s.outputs().comfort_blocks, 0);
        assert_eq!(s.outputs().comfort_n_mv, 0.0);
        s.do_step(0.2).unwrap();
        assert_eq!(s.outputs().comfort_blocks, 1);
        let n_mv = s.outputs().comfort_n_mv;
        assert!(n_mv > 0.05 && n_mv < 6.0, "{n_mv}");
        assert_eq!(Some(n_mv), s.assessment().comfort_n_mv());
    }

    #[test]
    fn resources_resolve_relative_names_and_keep_absolute_paths() {
        let resources = Path::new("/fmu/resources");
        assert_eq!(
            resolve_resource(resources, "track/a.csv"),
            PathBuf::from("/fmu/resources/track/a.csv")
        );
        assert_eq!(
            resolve_resource(resources, "/data/b.csv"),
            PathBuf::from("/data/b.csv")
        );
    }

    #[test]
    fn track_outputs_are_the_track_modules_values_under_the_leading_wheelset() {
        // Issue 3: track.left.z / track.right.z at x equal the track module's own values at
        // the leading wheelset's distance along the track, x = V t + its small longitudinal
        // displacement, for an independently built track of the same spec (seed 7 -> 7).
        let p = Parameters {
            grade: 4,
            seed: 7,
            ..Parameters::default()
        };
        let mut s = Simulation::new(&p, &resources()).unwrap();
        s.do_step(0.3).unwrap();
        let spec = TrackSpec::synthetic(4, RailIrregularity::Dissimilar, 7);
        let track = Track::new(&spec).unwrap();
        let x = 40.0 * s.time() + s.stepper().q()[wheelset_dof(0) + X];
        assert_eq!(s.outputs().x, 40.0 * s.time());
        assert_eq!(s.outputs().track_left_z, track.rail(Side::Left, x).z);
        assert_eq!(s.outputs().track_right_z, track.rail(Side::Right, x).z);
        // 12 m in, a quarter into the 50 m fade-in: a real irregularity, different on the two rails.
        assert!(s.outputs().track_left_z != s.outputs().track_right_z);
        assert!(s.outputs().track_left_z.abs() > 1e-6);
    }

    #[test]
    fn derailment_stops_the_run_and_keeps_last_good_state() {
        let p = Parameters {
            track_file: rail_drop_track("sim").display().to_string(),
            fade_in_length: 0.0,
            ..Parameters::default()
        };
        let mut s = Simulation::new(&p, &resources()).unwrap();
        match s.do_step(0.5).unwrap() {
            StepOutcome::Terminated {
                last_good_time,
                reason,
            } => {
                // At 40 m/s the leading wheelset reaches x = 2 m after 0.05 s; it is off its
                // rail before the drop is complete (x = 2.5 m, t = 0.0625 s).
                assert!(
                    last_good_time > 0.04 && last_good_time < 0.07,
                    "{last_good_time}"
                );
                assert!(reason.contains("wheelset 1 right"), "{reason}");
                assert_eq!(s.time(), last_good_time);
            }
            other => panic!("expected a derailment, got {other:?}"),
        }
        assert!(s.outputs().derailed);
        let frozen = s.outputs().clone();
        // It stays stopped, with its last valid outputs.
        assert!(matches!(s.do_step(0.1), Ok(StepOutcome::Terminated { .. })));
        assert_eq!(s.outputs(), &frozen);
        assert!(matches!(
            s.do_step(-1.0),
            Err(ModelError::InvalidStepSize { .. })
        ));
    }

    #[test]
    fn save_restore_round_trip() {
        // Restoring the saved state must reproduce the continuation bit for bit.
        let p = Parameters::default();
        let mut a = Simulation::new(&p, &resources()).unwrap();
        a.do_step(0.1).unwrap();
        let mut blob = Vec::new();
        a.save_state(&mut blob);
        a.do_step(0.3).unwrap();
        let mut b = Simulation::new(&p, &resources()).unwrap();
        b.restore_state(&blob).unwrap();
        b.do_step(0.3).unwrap();
        assert_eq!(a.time().to_bits(), b.time().to_bits());
        assert_eq!(a.outputs(), b.outputs());
        assert!(b.restore_state(&blob[..4]).is_err());
    }

    #[test]
    fn missing_resources_rejected() {
        let err =
            Simulation::new(&Parameters::default(), Path::new("/nonexistent/rw")).unwrap_err();
        assert!(matches!(err, ModelError::ResourcesMissing { .. }));
    }
}
