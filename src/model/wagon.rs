//! The 48-DOF wagon of the paper (section 2, Table 1, Figs. 2-3) assembled from its parts:
//! car body (6 DOF), two bolsters (3 DOF each), two bogie frames (6 DOF each) and four
//! wheelsets (6 DOF each, including the axial rotation), connected by the primary and
//! secondary suspensions, the centre plates and the side pads, and running on the track
//! through elastic multi-point wheel-rail contact (eq. 6) with Kalker creep forces.
//!
//! # Coordinates
//! Every body's six coordinates are (x, y, z, yaw psi, roll phi, pitch theta) in the order of
//! [`bodies`]: displacements of its centre of mass from its nominal position in the track frame
//! that moves along the tangent track at the constant `speed` V (an inertial frame), and the
//! psi-phi-theta angles of eqs. 12-15. A wheelset's sixth coordinate is beta, its axial rotation
//! on top of the nominal V t / r0 (so the spin angle itself never appears).
//!
//! The global state vector (48 entries) is laid out as
//! ```text
//!   0..6    car body            x y z yaw roll pitch
//!   6..12   bolster 1, 2        y z roll                 (3 each)
//!   12..24  bogie frame 1, 2    x y z yaw roll pitch     (6 each)
//!   24..48  wheelset 1..4       x y z yaw roll beta      (6 each; 1 leads)
//! ```
//!
//! # Which three DOF a bolster has, and why
//! The bolster sits in the window of its bogie frame between longitudinal guides (traction
//! stops) and turns with the frame: it cannot move along the track, pitch or yaw relative to
//! the frame, so those three of its coordinates are the frame's (x, pitch and yaw map to the
//! frame's entries; its inertia adds to the frame's equations exactly, by the chain rule of the
//! coordinate map). What the bolster does on its own is what its secondary springs let it do:
//! move laterally and vertically on the springs and roll on them: **y, z and roll**. The car
//! body rests on it through the centre plate, a stiff pivot (the paper's kinematic constraint,
//! enforced by a stiff penalty connection so that the DOF count is the paper's 48) about which
//! the bogie turns under the car body against the centre-plate friction torque, and through
//! the side pads, unilateral contacts with clearance and friction that limit the relative roll.
//! Two yaw dampers per bogie (longitudinal, car body to frame side beams) resist the bogie's yaw
//! under the body; a draft gear holds the car body at V against the rest of the train.
//!
//! # Forces
//! Each connection joins a point of body A and a point of body B; its deflection is measured in
//! A's axes from the nominal (static) position, `d = R_A^T (p_B - p_A) - d_0`, its rate is
//! `R_A^T (v_B - v_A)`. The suspension laws of [`suspension`] return the force that B receives
//! with the opposite sign; vertical springs carry their static preload through their static
//! deflection (their laws count deflection from the free length), so the nominal position is the
//! loaded one and the bump stops keep their real travels.
//!
//! At each wheel the contact search of [`contact`] gives the patches; each gets the normal force
//! of eq. 6 from its penetration and penetration rate, and the tangential force and spin moment
//! of Kalker's theory ([`creep`]) from the exact (unlinearised) creepages of the wheel and rail
//! material velocities at the contact point: the rail material moves at (-V, 0, 0) in the moving
//! frame, and its surface rises under a fixed point at V dr/dx.
//!
//! [`bodies`]: crate::model::bodies
//! [`suspension`]: crate::model::suspension
//! [`contact`]: crate::model::contact
//! [`creep`]: crate::model::creep

use std::cell::RefCell;
use std::fmt;
use std::sync::Arc;

use nalgebra::{Matrix3, Vector3};

use crate::model::alignment::Alignment;
use crate::model::bodies::{
    self, BodyError, RigidBody, Vector6, Wheelset, PITCH, ROLL, X, Y, YAW, Z,
};
use crate::model::contact::{
    normal_force, Patches, PoseTrig, StripWindow, WheelRailContact, WheelsetPose,
};
use crate::model::creep::{creepage, CreepSolver};
use crate::model::newmark::{
    finite_difference_tangents, IterationMatrices, LuFactors, Matrix, SecondOrderSystem,
    SwitchingDamping, SwitchingLaw, Vector, MAX_SWITCHING,
};
use crate::model::profile::Side;
use crate::model::suspension::{approximate_coulomb_interval, SuspensionUnit, UnitForce};
use crate::model::track::{RailHeight, Track};
pub use crate::model::vehicle::{
    Connections, CENTRE_PLATE_DAMPING, CENTRE_PLATE_STIFFNESS, DRAFT_GEAR_DAMPING,
    DRAFT_GEAR_STIFFNESS,
};
use crate::model::vehicle::{VehicleParameters, GRAVITY};

mod coupling;
pub use coupling::CouplerPoint;
use coupling::Coupling;
mod curving;
mod switching;
use switching::{
    CENTRE_PLATE_SLOTS, PRIMARY_SLOTS, SECONDARY_SLOTS, SIDE_PAD_SLOTS, YAW_DAMPER_SLOTS,
};

/// Degrees of freedom of the wagon (Table 1).
pub const N_DOF: usize = 48;
/// A vector of the 48 generalised coordinates (m, rad), velocities or accelerations.
pub type Dofs = Vector<N_DOF>;
/// A 48 x 48 matrix.
pub type DofMatrix = Matrix<N_DOF>;
/// Wheelsets of the wagon.
pub const N_WHEELSETS: usize = 4;
/// Bogies of the wagon.
pub const N_BOGIES: usize = 2;
/// Rigid bodies: car body, 2 bolsters, 2 bogie frames, 4 wheelsets.
pub const N_BODIES: usize = 9;

/// First global index of the car body's coordinates (x y z yaw roll pitch).
pub const CAR_BODY_DOF: usize = 0;
/// First global index of bolster `k`'s coordinates (y z roll), k = 0, 1.
pub const fn bolster_dof(k: usize) -> usize {
    6 + 3 * k
}
/// First global index of bogie frame `k`'s coordinates (x y z yaw roll pitch), k = 0, 1.
pub const fn frame_dof(k: usize) -> usize {
    12 + 6 * k
}
/// First global index of wheelset `i`'s coordinates (x y z yaw roll beta), i = 0..4 (0 leads).
pub const fn wheelset_dof(i: usize) -> usize {
    24 + 6 * i
}

const CAR_BODY: usize = 0;
const fn bolster_body(k: usize) -> usize {
    1 + k
}
const fn frame_body(k: usize) -> usize {
    3 + k
}
const fn wheelset_body(i: usize) -> usize {
    5 + i
}
/// Index of the bogie that carries wheelset `i`.
const fn bogie_of(i: usize) -> usize {
    i / 2
}

/// Human names of the bodies, for messages.
pub const BODY_NAMES: [&str; N_BODIES] = [
    "car body",
    "bolster 1",
    "bolster 2",
    "bogie frame 1",
    "bogie frame 2",
    "wheelset 1",
    "wheelset 2",
    "wheelset 3",
    "wheelset 4",
];

/// The body a global DOF belongs to, and the coordinate's name, for messages.
pub fn dof_name(dof: usize) -> (&'static str, &'static str) {
    const SIX: [&str; 6] = ["x", "y", "z", "yaw", "roll", "pitch"];
    const WHEELSET: [&str; 6] = ["x", "y", "z", "yaw", "roll", "axial rotation"];
    const BOLSTER: [&str; 3] = ["y", "z", "roll"];
    match dof {
        0..=5 => (BODY_NAMES[0], SIX[dof]),
        6..=11 => (BODY_NAMES[1 + (dof - 6) / 3], BOLSTER[(dof - 6) % 3]),
        12..=23 => (BODY_NAMES[3 + (dof - 12) / 6], SIX[(dof - 12) % 6]),
        24..=47 => (BODY_NAMES[5 + (dof - 24) / 6], WHEELSET[(dof - 24) % 6]),
        _ => ("(none)", "(none)"),
    }
}

/// Parameters of the wagon that are not the vehicle's: the operating point and the
/// wheel-rail interface.
#[derive(Clone, Debug)]
pub struct RunParameters {
    /// Running speed V, m/s (> 0).
    pub speed: f64,
    /// Wheel-rail friction coefficient mu.
    pub friction_coefficient: f64,
    /// Shear modulus of wheel and rail steel, Pa (E / (2 (1 + nu))).
    pub shear_modulus: f64,
    /// Poisson's ratio of wheel and rail steel.
    pub poisson_ratio: f64,
}

/// Everything that can go wrong building or solving the wagon.
#[derive(Clone, Debug, PartialEq)]
pub enum WagonError {
    /// A body of the vehicle file is not physical.
    Body(BodyError),
    /// A vertical spring cannot carry its static load (its name, the load in N).
    SpringOverloaded {
        /// Which spring.
        spring: &'static str,
        /// Its static load, N.
        load: f64,
    },
    /// The static equilibrium was not found.
    NoEquilibrium {
        /// Newton iterations made.
        iterations: usize,
        /// Largest remaining acceleration, m/s^2 or rad/s^2.
        acceleration: f64,
        /// Where it is.
        dof: usize,
    },
    /// The rails under a wheel are not level at t = 0: a wagon running on sloping rails has
    /// no static equilibrium to start from (its wheels must rise and fall at V dr/dx).
    UnevenStart {
        /// Wheelset, 1-based.
        wheelset: usize,
        /// "left" or "right".
        side: &'static str,
        /// Rail height there, m.
        height: f64,
        /// Rail slope there.
        slope: f64,
    },
    /// A curved alignment under a body at t = 0: the static equilibrium is solved on
    /// tangent track, so the curve must begin ahead of the leading wheelset.
    CurvedStart {
        /// The body.
        body: &'static str,
        /// Its distance along the track at t = 0, m.
        station: f64,
    },
    /// The speed is not positive and finite.
    Speed(f64),
    /// The rail's lateral stiffness is not 0 (rigid) or positive and finite, N/m.
    RailStiffness(f64),
    /// A connection constant is out of range (stiffness > 0, damping >= 0, finite).
    Connection {
        /// Which constant.
        name: &'static str,
        /// Its value.
        value: f64,
    },
}

impl fmt::Display for WagonError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WagonError::Body(e) => write!(f, "vehicle: {e}"),
            WagonError::SpringOverloaded { spring, load } => write!(
                f,
                "vehicle: the {spring} spring cannot carry its static load of {load:.0} N"
            ),
            WagonError::NoEquilibrium {
                iterations,
                acceleration,
                dof,
            } => {
                let (body, coordinate) = dof_name(*dof);
                write!(
                    f,
                    "no static equilibrium found after {iterations} Newton iterations: \
                     acceleration {acceleration:e} left in the {coordinate} of the {body}"
                )
            }
            WagonError::UnevenStart {
                wheelset,
                side,
                height,
                slope,
            } => write!(
                f,
                "the run must start on level rails, but under wheelset {wheelset} {side} the rail \
                 is {:.3} mm high with slope {slope:.2e} at t = 0: a wagon at speed on sloping \
                 rails has no static equilibrium to start from. Use fade_in_length > 0 (default \
                 50 m) or a track file that starts level",
                height * 1e3
            ),
            WagonError::CurvedStart { body, station } => write!(
                f,
                "the run must start on tangent track, but the alignment under the {body} \
                 ({station:.2} m along the track at t = 0) is curved, canted or about to be: \
                 start the curve ahead of the leading wheelset (curve_start > 0)"
            ),
            WagonError::Speed(v) => write!(f, "speed {v} m/s must be positive and finite"),
            WagonError::RailStiffness(k) => write!(
                f,
                "rail lateral stiffness {k} N/m out of range: 0 (rigid rail) or positive and finite"
            ),
            WagonError::Connection { name, value } => write!(
                f,
                "{name} {value} out of range (stiffness > 0, damping >= 0, finite)"
            ),
        }
    }
}

impl std::error::Error for WagonError {}

impl From<BodyError> for WagonError {
    fn from(e: BodyError) -> Self {
        WagonError::Body(e)
    }
}

/// The inertia of one body: a general rigid body or an axisymmetric spinning wheelset.
#[derive(Clone, Copy, Debug)]
enum Inertia {
    Rigid(RigidBody),
    Wheelset(Wheelset),
}

/// One rigid body of the wagon: its inertia, nominal position and coordinate map.
#[derive(Clone, Copy, Debug)]
struct Body {
    inertia: Inertia,
    /// Nominal (static) centre of mass in the moving track frame, m.
    nominal: Vector3<f64>,
    /// Global index of each of its six coordinates (x y z yaw roll pitch).
    map: [usize; 6],
}

/// Kinematics of one body at one evaluation.
#[derive(Clone, Copy, Debug)]
struct Kinematics {
    q: Vector6,
    qd: Vector6,
    /// Centre of mass in the moving track frame, m.
    position: Vector3<f64>,
    /// Its velocity, m/s.
    velocity: Vector3<f64>,
    /// Body (or wheelset yaw-roll frame) to track rotation.
    rotation: Matrix3<f64>,
    /// Angular velocity of the body axes (for a wheelset: of its non-spinning frame), track axes.
    omega: Vector3<f64>,
    /// Sines and cosines of the body's angles (computed once per evaluation).
    trig: bodies::Trig,
    /// E_t, track-axes angular velocity per angle rate (eq. 14), for the generalised torques.
    track_rate: Matrix3<f64>,
}

impl Default for Kinematics {
    fn default() -> Self {
        Kinematics {
            q: Vector6::zeros(),
            qd: Vector6::zeros(),
            position: Vector3::zeros(),
            velocity: Vector3::zeros(),
            rotation: Matrix3::identity(),
            omega: Vector3::zeros(),
            trig: bodies::Trig::default(),
            track_rate: bodies::track_rate_matrix_of(&bodies::Trig::default()),
        }
    }
}

/// A point fixed in a body, in body axes from its centre of mass, m.
#[derive(Clone, Copy, Debug)]
struct Mount {
    body: usize,
    point: Vector3<f64>,
}

/// Two mounts joined by a force element; deflections are measured in A's axes from `nominal`.
#[derive(Clone, Copy, Debug)]
struct Link {
    a: Mount,
    b: Mount,
    /// R_A^T (p_B - p_A) in the nominal position, m.
    nominal: Vector3<f64>,
}

/// Deflection of a link: displacement and rate of B relative to A in A's axes.
struct Deflection {
    d: Vector3<f64>,
    rate: Vector3<f64>,
    rotation_a: Matrix3<f64>,
    arm_a: Vector3<f64>,
    arm_b: Vector3<f64>,
    /// p_B - p_A, track axes, m: where B's mount is seen from A's.
    separation: Vector3<f64>,
}

/// A suspension stage at one place: x, y, z units in the axes of body A.
#[derive(Clone, Copy, Debug)]
struct SpringSet {
    link: Link,
    longitudinal: SuspensionUnit,
    lateral: SuspensionUnit,
    vertical: SuspensionUnit,
    /// Static compression of the vertical spring from its free length, m.
    vertical_static: f64,
}

/// Contact forces of one wheel at one evaluation, the rail's on the wheel.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WheelForce {
    /// Sum of the normal-force magnitudes of all its patches, N.
    pub normal: f64,
    /// Resultant force, track axes, N.
    pub force: Vector3<f64>,
    /// Number of patches in contact.
    pub patches: usize,
    /// Largest contact angle among the loaded patches, rad.
    pub contact_angle: f64,
    /// Lateral deflection of the rail head under this wheel, m, track y (left positive): the
    /// rail moves outwards under a flange force. 0 on the rigid track
    /// ([`Wagon::rail_lateral_stiffness`] = 0).
    pub rail_y: f64,
    /// Lateral position of the contact point on the rail, m, track y (left positive): the
    /// normal-force weighted mean over the patches, from the rail head's crown where the
    /// rail head is (moved by a rail input and by `rail_y`). 0 with no contact.
    pub contact_y: f64,
}

/// Contact forces of all wheels: `[wheelset][side]`, side 0 left, 1 right.
pub type WheelForces = [[WheelForce; 2]; N_WHEELSETS];

/// Position and velocity of the rail head under one wheel on a track that gives
/// ([`crate::model::track_support`]): its displacement from the undeflected (irregular) rail and
/// its rate, track axes (y left positive, z up), m and m/s.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RailMotion {
    /// Lateral displacement of the rail head, m.
    pub y: f64,
    /// Vertical displacement of the rail head, m (negative: pressed down).
    pub z: f64,
    /// Lateral velocity, m/s.
    pub vy: f64,
    /// Vertical velocity, m/s.
    pub vz: f64,
}

/// Rail head motions of all wheels: `[wheelset][side]`, side 0 left, 1 right.
pub type RailMotions = [[RailMotion; 2]; N_WHEELSETS];

/// Potential energy of the wagon by kind, J (see [`Wagon::potential_energy`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PotentialEnergy {
    /// Gravity, m g z of every body's centre of mass above the rail-top plane.
    pub gravity: f64,
    /// Primary and secondary springs (Fig. 4a laws, vertical from the free length).
    pub suspension: f64,
    /// Centre plate pivot (translation and rocking), side pads and draft gear.
    pub connections: f64,
    /// Hertz contact, 2/5 K_h delta^2.5 per patch (the integral of eq. 6's K_h delta^1.5),
    /// and on flexible rails the rail springs, 1/2 k_r y_r^2 per wheel.
    pub contact: f64,
}

impl PotentialEnergy {
    /// Sum of the parts, J.
    pub fn total(&self) -> f64 {
        self.gravity + self.suspension + self.connections + self.contact
    }
}

/// The assembled wagon on its track: the system the Newmark integrator solves.
#[derive(Clone)]
pub struct Wagon {
    speed: f64,
    friction_coefficient: f64,
    shear_modulus: f64,
    poisson_ratio: f64,
    contact_damping: f64,
    nominal_radius: f64,
    static_wheel_load: f64,
    bodies: [Body; N_BODIES],
    primary: [SpringSet; 8],
    secondary: [SpringSet; 4],
    centre_plate: [Link; 2],
    centre_plate_static: f64,
    centre_plate_friction: crate::model::suspension::CentrePlateFriction,
    side_pads: [Link; 4],
    side_pad: crate::model::suspension::SidePad,
    /// Yaw dampers: car body (A) to bogie frame (B), each side of each bogie.
    yaw_dampers: [Link; 4],
    yaw_damper: crate::model::suspension::PiecewiseLinearDamper,
    connections: Connections,
    /// Lateral stiffness of the rail head under each wheel, N/m; 0 = rigid rail (the paper's).
    rail_lateral_stiffness: f64,
    /// Lateral damping of the rail head under each wheel, N s/m (`RAIL_LATERAL_DAMPING`;
    /// used only when `rail_lateral_stiffness` > 0).
    rail_lateral_damping: f64,
    /// Rail head deflections of the last accepted step (`[wheelset][side]`, m) and its time,
    /// s (NaN: none yet, the rail then takes its static equilibrium).
    rail_history: [[f64; 2]; N_WHEELSETS],
    rail_history_time: f64,
    /// Rail head motions under the wheels on a track that gives (track_support.rs), set by the
    /// extended system before each evaluation; `None` on the rigid (or massless-spring) rail.
    rail_motion: Option<RailMotions>,
    /// Contact evaluations made by the rail deflection solves (a cost counter, not state).
    rail_solve_evaluations: u64,
    /// Rail head deflections under the wheels (`[wheelset][side]`, m) when they are the
    /// integrator's unknowns (rail_heads.rs), set by that system before each evaluation;
    /// `None`: the deflection solve of `flexible_wheel_contact` finds them.
    rail_deflection: Option<[[f64; 2]; N_WHEELSETS]>,
    /// Distance of each wheelset behind the leading one along the track, m (0 for wheelset 1).
    wheelset_lag: [f64; N_WHEELSETS],
    /// The partner's inputs (docs/coupling.md) and how the wagon uses them.
    coupling: Coupling,
    /// The curved alignment (src/model/curving.rs); `None` on tangent track, the paper's.
    alignment: Option<Arc<Alignment>>,
    /// Scratch of a curved evaluation: each body's station frame, and the rail plane under
    /// each wheelset.
    stations: [curving::Station; N_BODIES],
    rail_plane: [Option<curving::RailPlane>; N_WHEELSETS],
    track: Arc<Track>,
    contact: Arc<WheelRailContact>,
    creep: CreepSolver,
    // Scratch of one evaluation (no allocation in the step).
    kin: [Kinematics; N_BODIES],
    force: [Vector3<f64>; N_BODIES],
    moment: [Vector3<f64>; N_BODIES],
    patches: Patches,
    wheel: WheelForces,
    /// Each switching damping element's law at the last evaluation (switching.rs slots).
    switching_law: [SwitchingLaw; MAX_SWITCHING],
    /// Each wheel's strip window of its last contact call (contact/strips/window.rs): a
    /// cache, not state (a kept window gives the full walk's bits); forgotten at a restore.
    strip_windows: RefCell<[[StripWindow; 2]; N_WHEELSETS]>,
}

impl fmt::Debug for Wagon {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Wagon")
            .field("speed", &self.speed)
            .field("static_wheel_load", &self.static_wheel_load)
            .finish_non_exhaustive()
    }
}

impl Wagon {
    /// Assembles the wagon of `vehicle` running at `run.speed` on `track` with `contact`.
    pub fn new(
        vehicle: &VehicleParameters,
        run: &RunParameters,
        track: Arc<Track>,
        contact: Arc<WheelRailContact>,
        creep: CreepSolver,
    ) -> Result<Wagon, WagonError> {
        if !(run.speed.is_finite() && run.speed > 0.0) {
            return Err(WagonError::Speed(run.speed));
        }
        let g = &vehicle.geometry;
        let r0 = g.wheel_radius;
        let lc = g.bogie_pivot_semi_distance;
        let lw = g.bogie_semi_wheelbase;
        let inertia = |b: &crate::model::vehicle::BodyInertia| Vector3::new(b.ix, b.iy, b.iz);

        let identity_map = |first: usize| core::array::from_fn(|j| first + j);
        let mut bodies = [Body {
            inertia: Inertia::Rigid(RigidBody::new(
                vehicle.car_body.mass,
                inertia(&vehicle.car_body),
            )?),
            nominal: Vector3::new(0.0, 0.0, g.car_body_cg_height),
            map: identity_map(CAR_BODY_DOF),
        }; N_BODIES];
        let bogie_x = [lc, -lc];
        for k in 0..N_BOGIES {
            let f = frame_dof(k);
            let b = bolster_dof(k);
            bodies[bolster_body(k)] = Body {
                inertia: Inertia::Rigid(RigidBody::new(
                    vehicle.bolster.mass,
                    inertia(&vehicle.bolster),
                )?),
                nominal: Vector3::new(bogie_x[k], 0.0, g.bolster_cg_height),
                // x, yaw and pitch are the frame's (see the module docs).
                map: [f + X, b, b + 1, f + YAW, b + 2, f + PITCH],
            };
            bodies[frame_body(k)] = Body {
                inertia: Inertia::Rigid(RigidBody::new(
                    vehicle.bogie_frame.mass,
                    inertia(&vehicle.bogie_frame),
                )?),
                nominal: Vector3::new(bogie_x[k], 0.0, g.bogie_frame_cg_height),
                map: identity_map(f),
            };
        }
        let mut wheelset_x = [0.0; N_WHEELSETS];
        for (i, x) in wheelset_x.iter_mut().enumerate() {
            let k = bogie_of(i);
            *x = bogie_x[k] + if i % 2 == 0 { lw } else { -lw };
            bodies[wheelset_body(i)] = Body {
                inertia: Inertia::Wheelset(Wheelset::new(
                    vehicle.wheelset.mass,
                    vehicle.wheelset.ix,
                    vehicle.wheelset.iy,
                    run.speed,
                    r0,
                )?),
                nominal: Vector3::new(*x, 0.0, r0),
                map: identity_map(wheelset_dof(i)),
            };
        }
        let wheelset_lag = wheelset_x.map(|x| wheelset_x[0] - x);

        let link = |a: Mount, b: Mount| {
            // Nominal positions: no rotation, so R_A = I.
            let pa = bodies[a.body].nominal + a.point;
            let pb = bodies[b.body].nominal + b.point;
            Link {
                a,
                b,
                nominal: pb - pa,
            }
        };

        // Primary suspension: bogie frame (A) above each axle box (B), at +-b1.
        let primary_load = vehicle.static_primary_load();
        let primary_static =
            VehicleParameters::static_deflection(&vehicle.primary.vertical.spring, primary_load)
                .ok_or(WagonError::SpringOverloaded {
                    spring: "primary vertical",
                    load: primary_load,
                })?;
        let b1 = g.primary_spring_semi_spacing;
        let primary = core::array::from_fn(|j| {
            let i = j / 2;
            let side = if j % 2 == 0 { 1.0 } else { -1.0 };
            let k = bogie_of(i);
            let frame = frame_body(k);
            let axle_height = r0 - g.bogie_frame_cg_height;
            SpringSet {
                link: link(
                    Mount {
                        body: frame,
                        point: Vector3::new(wheelset_x[i] - bogie_x[k], side * b1, axle_height),
                    },
                    Mount {
                        body: wheelset_body(i),
                        point: Vector3::new(0.0, side * b1, 0.0),
                    },
                ),
                longitudinal: vehicle.primary.longitudinal,
                lateral: vehicle.primary.lateral,
                vertical: vehicle.primary.vertical,
                vertical_static: primary_static,
            }
        });

        // Secondary suspension: bolster (A) above the bogie frame (B), at +-b2.
        let secondary_load = vehicle.static_secondary_load();
        let secondary_static = VehicleParameters::static_deflection(
            &vehicle.secondary.vertical.spring,
            secondary_load,
        )
        .ok_or(WagonError::SpringOverloaded {
            spring: "secondary vertical",
            load: secondary_load,
        })?;
        let b2 = g.secondary_spring_semi_spacing;
        let secondary = core::array::from_fn(|j| {
            let k = j / 2;
            let side = if j % 2 == 0 { 1.0 } else { -1.0 };
            SpringSet {
                link: link(
                    Mount {
                        body: bolster_body(k),
                        point: Vector3::new(
                            0.0,
                            side * b2,
                            g.secondary_height - g.bolster_cg_height,
                        ),
                    },
                    Mount {
                        body: frame_body(k),
                        point: Vector3::new(
                            0.0,
                            side * b2,
                            g.secondary_height - g.bogie_frame_cg_height,
                        ),
                    },
                ),
                longitudinal: vehicle.secondary.longitudinal,
                lateral: vehicle.secondary.lateral,
                vertical: vehicle.secondary.vertical,
                vertical_static: secondary_static,
            }
        });

        // Centre plates: car body (A) on bolster (B), and the side pads beside them.
        let plate = |k: usize, y: f64| {
            link(
                Mount {
                    body: CAR_BODY,
                    point: Vector3::new(
                        bogie_x[k],
                        y,
                        g.centre_plate_height - g.car_body_cg_height,
                    ),
                },
                Mount {
                    body: bolster_body(k),
                    point: Vector3::new(0.0, y, g.centre_plate_height - g.bolster_cg_height),
                },
            )
        };
        let centre_plate = [plate(0, 0.0), plate(1, 0.0)];
        let bsp = g.side_pad_semi_spacing;
        let side_pads = [plate(0, bsp), plate(0, -bsp), plate(1, bsp), plate(1, -bsp)];
        // Yaw dampers: longitudinal, from the car body to the frame side beams at the frame's
        // centre-of-gravity height, +-b_yd.
        let byd = g.yaw_damper_semi_spacing;
        let yaw_damper = |k: usize, y: f64| {
            link(
                Mount {
                    body: CAR_BODY,
                    point: Vector3::new(
                        bogie_x[k],
                        y,
                        g.bogie_frame_cg_height - g.car_body_cg_height,
                    ),
                },
                Mount {
                    body: frame_body(k),
                    point: Vector3::new(0.0, y, 0.0),
                },
            )
        };
        let yaw_dampers = [
            yaw_damper(0, byd),
            yaw_damper(0, -byd),
            yaw_damper(1, byd),
            yaw_damper(1, -byd),
        ];
        let connections = vehicle.connections;
        let centre_plate_static =
            vehicle.car_body.mass * GRAVITY / 2.0 / connections.centre_plate_stiffness;

        Ok(Wagon {
            speed: run.speed,
            friction_coefficient: run.friction_coefficient,
            shear_modulus: run.shear_modulus,
            poisson_ratio: run.poisson_ratio,
            contact_damping: vehicle.contact_damping,
            nominal_radius: r0,
            static_wheel_load: vehicle.static_wheel_load(),
            bodies,
            primary,
            secondary,
            centre_plate,
            centre_plate_static,
            centre_plate_friction: vehicle.centre_plate,
            side_pads,
            side_pad: vehicle.side_pad,
            yaw_dampers,
            yaw_damper: vehicle.yaw_damper,
            connections,
            rail_lateral_stiffness: 0.0,
            rail_lateral_damping: RAIL_LATERAL_DAMPING,
            rail_history: [[0.0; 2]; N_WHEELSETS],
            rail_history_time: f64::NAN,
            rail_motion: None,
            rail_deflection: None,
            rail_solve_evaluations: 0,
            wheelset_lag,
            coupling: Coupling::new(run.speed, g),
            alignment: None,
            stations: [curving::Station::default(); N_BODIES],
            rail_plane: [None; N_WHEELSETS],
            track,
            contact,
            creep,
            kin: [Kinematics::default(); N_BODIES],
            force: [Vector3::zeros(); N_BODIES],
            moment: [Vector3::zeros(); N_BODIES],
            patches: Patches::default(),
            wheel: [[WheelForce::default(); 2]; N_WHEELSETS],
            switching_law: [SwitchingLaw::default(); MAX_SWITCHING],
            strip_windows: RefCell::new(core::array::from_fn(|_| {
                [StripWindow::new(), StripWindow::new()]
            })),
        })
    }

    /// Running speed V, m/s.
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Static wheel load P0 = total mass g / 8, N.
    pub fn static_wheel_load(&self) -> f64 {
        self.static_wheel_load
    }

    /// The track the wagon runs on.
    pub fn track(&self) -> &Track {
        &self.track
    }

    /// The wheel-rail contact model.
    pub fn contact(&self) -> &WheelRailContact {
        &self.contact
    }

    /// Distance along the track of wheelset `i`'s nominal position at time `t` with its
    /// longitudinal displacement `x`, m: the leading wheelset starts at the start position
    /// (0 unless [`Wagon::set_start_position`]).
    pub fn wheelset_track_position(&self, i: usize, t: f64, x: f64) -> f64 {
        self.start_position() + self.distance(t) - self.wheelset_lag[i] + x
    }

    /// Wheel forces of the last evaluation (`residual` or `evaluate`).
    pub fn wheel_forces(&self) -> &WheelForces {
        &self.wheel
    }

    /// Replaces the recorded wheel forces (a restored FMU state brings its own).
    pub fn set_wheel_forces(&mut self, forces: WheelForces) {
        self.wheel = forces;
        self.forget_strip_windows();
    }

    /// Drops every wheel's kept strip window (the next contact calls walk in full).
    pub fn forget_strip_windows(&mut self) {
        for w in self.strip_windows.get_mut().iter_mut().flatten() {
            w.forget();
        }
    }

    /// Deepest-point (Hertz) contact calls that kept their wheel's held minima, and full
    /// scans, summed over the wheels (cost counters: contact/minima_window.rs).
    pub fn minima_window_counts(&self) -> (u64, u64) {
        self.strip_windows
            .borrow()
            .iter()
            .flatten()
            .fold((0, 0), |(k, n), w| {
                let (dk, dn) = w.minima_counts();
                (k + dk, n + dn)
            })
    }

    /// Strip contact calls that kept their wheel's window (of them, with near tests
    /// recomputed), and full walks, summed over the wheels (cost counters:
    /// contact/strips/window.rs).
    pub fn strip_window_counts(&self) -> (u64, u64, u64) {
        self.strip_windows
            .borrow()
            .iter()
            .flatten()
            .fold((0, 0, 0), |(k, r, n), w| {
                let (dk, dr, dn) = w.counts();
                (k + dk, r + dr, n + dn)
            })
    }

    /// Evaluates all forces at (t, q, v) so that [`Wagon::wheel_forces`] describes that state.
    pub fn evaluate(&mut self, t: f64, q: &Dofs, v: &Dofs) {
        let mut r = Dofs::zeros();
        self.residual(t, q, v, &Dofs::zeros(), &mut r);
    }

    /// The wheelset pose that the contact search takes, from the global state.
    pub fn wheelset_pose(&self, i: usize, q: &Dofs) -> WheelsetPose {
        let d = wheelset_dof(i);
        WheelsetPose {
            y: q[d + Y],
            z: self.nominal_radius + q[d + Z],
            roll: q[d + ROLL],
            yaw: q[d + YAW],
        }
    }

    /// The six coordinates and rates of body `b` gathered from the global vectors.
    fn gather(&self, b: usize, q: &Dofs, v: &Dofs) -> (Vector6, Vector6) {
        let map = &self.bodies[b].map;
        (
            Vector6::from_fn(|j, _| q[map[j]]),
            Vector6::from_fn(|j, _| v[map[j]]),
        )
    }

    fn kinematics(&mut self, q: &Dofs, v: &Dofs) {
        for b in 0..N_BODIES {
            let (qb, vb) = self.gather(b, q, v);
            let body = &self.bodies[b];
            // One sin_cos per angle; the rotation, rate matrices and the Euler equations of
            // `scatter` all take these (the same bits as computing them in each).
            let trig = match &body.inertia {
                Inertia::Rigid(_) => bodies::Trig::of(&qb),
                Inertia::Wheelset(_) => bodies::Trig::of_frame(&qb),
            };
            let track_rate = bodies::track_rate_matrix_of(&trig);
            let (rotation, omega) = match &body.inertia {
                Inertia::Rigid(_) => (
                    bodies::rotation_of(&trig),
                    track_rate * Vector3::new(vb[YAW], vb[ROLL], vb[PITCH]),
                ),
                Inertia::Wheelset(w) => {
                    // The yaw-roll frame's own rotation and angular velocity (no spin): the
                    // axle boxes do not spin.
                    let mut non_spinning = vb;
                    non_spinning[PITCH] = -w.nominal_spin;
                    (
                        w.frame_rotation_of(&trig),
                        w.angular_velocity_track_of(&trig, &non_spinning),
                    )
                }
            };
            self.kin[b] = Kinematics {
                q: qb,
                qd: vb,
                position: body.nominal + Vector3::new(qb[X], qb[Y], qb[Z]),
                velocity: Vector3::new(vb[X], vb[Y], vb[Z]),
                rotation,
                omega,
                trig,
                track_rate,
            };
        }
    }

    fn deflection(&self, link: &Link) -> Deflection {
        let ka = &self.kin[link.a.body];
        let kb = &self.kin[link.b.body];
        let arm_a = ka.rotation * link.a.point;
        let arm_b = kb.rotation * link.b.point;
        let pa = ka.position + arm_a;
        let pb = kb.position + arm_b;
        let va = ka.velocity + ka.omega.cross(&arm_a);
        let vb = kb.velocity + kb.omega.cross(&arm_b);
        let rt = ka.rotation.transpose();
        Deflection {
            d: rt * (pb - pa) - link.nominal,
            rate: rt * (vb - va),
            rotation_a: ka.rotation,
            arm_a,
            arm_b,
            separation: pb - pa,
        }
    }

    /// Applies `force_on_b` (A's axes, N) to B at its mount and the reaction to A at the same
    /// point, B's mount (Newton's third law with a common line of action). Applying the reaction
    /// at A's own mount would leave the couple (p_B - p_A) x f unbalanced whenever the mounts
    /// separate, e.g. a secondary coil carrying 52 kN sheared 35 mm sideways: 1.8 kN m that
    /// nothing in the wagon reacts. At B's mount the pair is the generalised force of the
    /// link's energy V(d), d = R_A^T (p_B - p_A) (docs/coupling.md, lateral load at height h).
    fn apply(&mut self, link: &Link, def: &Deflection, force_on_b: Vector3<f64>) {
        let f = def.rotation_a * force_on_b;
        self.force[link.b.body] += f;
        self.moment[link.b.body] += def.arm_b.cross(&f);
        // B's mount from A's centre of mass: A's arm plus the mounts' separation.
        let arm_a_to_b = def.arm_a + def.separation;
        self.force[link.a.body] -= f;
        self.moment[link.a.body] -= arm_a_to_b.cross(&f);
    }

    /// The three units of `set`; their slopes go to the switching slots from `slot` on.
    fn spring_set(&mut self, set: &SpringSet, slot: usize) {
        let def = self.deflection(&set.link);
        // The laws return the force with the sign of the deflection of B relative to A; B gets
        // its negative. Vertical: B below A, so B moving up compresses the spring.
        let fx = set.longitudinal.force(def.d.x, def.rate.x);
        let fy = set.lateral.force(def.d.y, def.rate.y);
        let fz = set
            .vertical
            .force(set.vertical_static + def.d.z, def.rate.z);
        let law = |unit: &SuspensionUnit, force: &UnitForce, rate: f64| {
            let (low, high) = unit.rate_interval(rate);
            SwitchingLaw {
                slope: force.damping,
                rate,
                low,
                high,
            }
        };
        self.switching_law[slot] = law(&set.longitudinal, &fx, def.rate.x);
        self.switching_law[slot + 1] = law(&set.lateral, &fy, def.rate.y);
        self.switching_law[slot + 2] = law(&set.vertical, &fz, def.rate.z);
        self.apply(&set.link, &def, -Vector3::new(fx.force, fy.force, fz.force));
    }

    fn centre_plates(&mut self) {
        for k in 0..N_BOGIES {
            let link = self.centre_plate[k];
            let def = self.deflection(&link);
            let k_cp = self.connections.centre_plate_stiffness;
            let c_cp = self.connections.centre_plate_damping;
            // The bolster (B, below) pushes the car body up while they touch; the plate
            // cannot pull (lift-off is possible).
            let load = (k_cp * (self.centre_plate_static + def.d.z) + c_cp * def.rate.z).max(0.0);
            let fx = k_cp * def.d.x + c_cp * def.rate.x;
            let fy = k_cp * def.d.y + c_cp * def.rate.y;
            self.apply(&link, &def, Vector3::new(-fx, -fy, -load));
            // Rocking of the flat plate: the car body's weight on a face of radius R resists
            // the relative roll with k R^2 / 4 (a uniformly stiff disc) until the load reaches
            // the rim, M <= N R; without it the body (centre of mass above the plate) would
            // fall over onto its side pads. Pitch stays free: the bolster's pitch is the frame's.
            let radius = 1.5 * self.centre_plate_friction.effective_radius;
            let roll_axis = def.rotation_a * Vector3::x();
            let relative_roll = self.kin[CAR_BODY].q[ROLL] - self.kin[link.b.body].q[ROLL];
            let relative_roll_rate = self.kin[CAR_BODY].qd[ROLL] - self.kin[link.b.body].qd[ROLL];
            let rocking = (k_cp * radius * radius / 4.0 * relative_roll
                + c_cp * radius * radius / 4.0 * relative_roll_rate)
                .clamp(-load * radius, load * radius);
            self.moment[link.b.body] += roll_axis * rocking;
            self.moment[CAR_BODY] -= roll_axis * rocking;
            // Friction torque about the car body's z axis against the relative yaw rate.
            let axis = def.rotation_a * Vector3::z();
            let rate = (self.kin[CAR_BODY].omega - self.kin[link.b.body].omega).dot(&axis);
            let law = self.centre_plate_friction.torque(rate, load);
            let (low, high) = approximate_coulomb_interval(
                rate,
                self.centre_plate_friction.breakout_torque(load),
                self.centre_plate_friction.yaw_rate_band,
            );
            self.switching_law[CENTRE_PLATE_SLOTS + k] = SwitchingLaw {
                slope: law.d_torque_d_rate,
                rate,
                low,
                high,
            };
            let torque = law.torque;
            self.moment[link.b.body] += axis * torque;
            self.moment[CAR_BODY] -= axis * torque;
        }
        for j in 0..4 {
            let link = self.side_pads[j];
            let def = self.deflection(&link);
            // Closure: the bolster's pad face rising towards the car body's. Friction against
            // the longitudinal sliding of the faces (relative yaw).
            let pad = self.side_pad.force(def.d.z, def.rate.x);
            let (low, high) = approximate_coulomb_interval(
                def.rate.x,
                self.side_pad.friction_coefficient * pad.normal,
                self.side_pad.slip_velocity_band,
            );
            self.switching_law[SIDE_PAD_SLOTS + j] = SwitchingLaw {
                slope: pad.d_friction_d_slip,
                rate: def.rate.x,
                low,
                high,
            };
            self.apply(&link, &def, Vector3::new(-pad.friction, 0.0, -pad.normal));
        }
    }

    fn yaw_dampers(&mut self) {
        for j in 0..4 {
            let link = self.yaw_dampers[j];
            let def = self.deflection(&link);
            // The law's force has the sign of B's (the frame's) longitudinal rate relative to
            // the body; the frame gets its negative.
            let law = self.yaw_damper.force(def.rate.x);
            let (low, high) = self.yaw_damper.slope_interval(def.rate.x);
            self.switching_law[YAW_DAMPER_SLOTS + j] = SwitchingLaw {
                slope: law.slope,
                rate: def.rate.x,
                low,
                high,
            };
            self.apply(&link, &def, Vector3::new(-law.force, 0.0, 0.0));
        }
    }

    fn draft_gear(&mut self) {
        let k = &self.kin[CAR_BODY];
        let fx = -self.connections.draft_gear_stiffness * k.q[X]
            - self.connections.draft_gear_damping * k.qd[X];
        self.force[CAR_BODY].x += fx;
        self.draft_gear_moment(fx);
    }

    /// Contact forces of wheel `side` of wheelset `i` with its rail head shifted laterally by
    /// `rail_y` (m, track y) and by the track's lateral irregularity `rail.y`: the contact search
    /// sees the wheelset at `pose.y - rail_y - rail.y`. The irregularity enters the penetration
    /// rate as the vertical one does (the rail surface under the moving contact moves at
    /// V dy/dx sideways); the creepages need nothing, the rail's material being at rest (its
    /// small yaw dy/dx turns the contact frame by a few mrad, a second-order change). The
    /// patch forces are added one by one to `force` and `moment` (the wheelset's accumulators,
    /// in the order the rigid model always used, so a zero shift reproduces it bit for bit).
    /// The flexible rail head is massless: its lateral velocity is left out of the penetration
    /// rate and the creepages. A rail input (`coupling.rs`) moves the rail head on top of that:
    /// its displacement shifts the pose and the rail height, the displacement's rate along the
    /// wheel's path enters the penetration rate, and the rail material's velocity input the
    /// creepages (besides the frame's -V).
    #[allow(clippy::too_many_arguments)]
    fn wheel_contact(
        &self,
        i: usize,
        side: Side,
        rail: RailHeight,
        rail_y: f64,
        omega_total: &Vector3<f64>,
        force: &mut Vector3<f64>,
        moment: &mut Vector3<f64>,
    ) -> WheelForce {
        let v = self.coupling.speed_now;
        let input = self.coupling.now.rail[i][side as usize];
        let rail_velocity = Vector3::new(-v, input.vy, input.vz);
        let b = wheelset_body(i);
        // On a curve: the wheelset in the canted rail plane's axes (curving.rs).
        let plane = self.rail_plane[i]
            .as_ref()
            .filter(|_| self.alignment.is_some());
        let kin = plane.map_or(&self.kin[b], |p| &p.kin);
        let Inertia::Wheelset(_) = &self.bodies[b].inertia else {
            return WheelForce::default();
        };
        let pose = WheelsetPose {
            y: kin.q[Y] - rail_y - rail.y - input.y,
            z: self.nominal_radius + kin.q[Z],
            roll: kin.q[ROLL],
            yaw: kin.q[YAW],
        };
        // The kinematics' sin_cos of the same roll and yaw (`Trig::of_frame`, `Trig::of` on a
        // curve), shared by the wheelset's two wheels.
        let trig = PoseTrig {
            sin_roll: kin.trig.sf,
            cos_roll: kin.trig.cf,
            sin_yaw: kin.trig.sp,
            cos_yaw: kin.trig.cp,
        };
        let mut patches = self.patches;
        self.contact.patches_keeping(
            side,
            &pose,
            &trig,
            rail.z + input.z,
            &mut self.strip_windows.borrow_mut()[i][side as usize],
            &mut patches,
        );
        let mut wheel = WheelForce {
            rail_y,
            ..WheelForce::default()
        };
        for p in patches.as_slice() {
            // Penetration rate: the wheel's geometric point approaching the rail
            // surface, which rises under it at V dr/dx and moves sideways at V dy/dx (spin
            // moves the material tangentially only).
            let v_geometric = kin.velocity + kin.omega.cross(&p.point);
            // (The lateral term last: on vertical-only tracks it adds an exact 0.)
            let rate = -v_geometric.dot(&p.normal)
                + v * rail.slope * p.normal.z
                + v * rail.y_slope * p.normal.y
                + input.dz * p.normal.z
                + input.dy * p.normal.y;
            let n = normal_force(p.hertz_stiffness, self.contact_damping, p.penetration, rate);
            if n <= 0.0 {
                continue;
            }
            // The wheel material's velocity x' + Omega x r (Wheelset::point_velocity, with
            // the wheelset's Omega computed once per wheel by the caller). On a curve, in the
            // rail plane's axes relative to it, and the rail material's velocity there
            // (curving.rs).
            let (omega_wheel, rail_velocity, omega_total) = match plane {
                None => (omega_total, rail_velocity, omega_total),
                Some(plane) => (
                    &plane.omega_total,
                    plane.rail_velocity(&p.point),
                    &plane.omega_absolute,
                ),
            };
            let v_wheel = kin.velocity + omega_wheel.cross(&p.point);
            let xi = creepage(
                &v_wheel,
                &rail_velocity,
                &p.normal,
                &p.longitudinal,
                &p.lateral,
                omega_total,
                v,
            )
            .unwrap_or_default();
            let t_force = self.creep.forces(
                p.semi_axis_a,
                p.semi_axis_b,
                self.shear_modulus,
                self.poisson_ratio,
                self.friction_coefficient,
                n,
                &xi,
            );
            let f =
                p.normal * n + p.longitudinal * t_force.longitudinal + p.lateral * t_force.lateral;
            let torque = p.point.cross(&f) + p.normal * t_force.spin_moment;
            match plane {
                None => {
                    *force += f;
                    *moment += torque;
                }
                Some(plane) => {
                    *force += plane.to_station * f;
                    *moment += plane.to_station * torque;
                }
            }
            wheel.normal += n;
            wheel.force += f;
            wheel.patches += 1;
            wheel.contact_angle = wheel.contact_angle.max(p.contact_angle);
            wheel.contact_y += n * p.point.y;
        }
        if wheel.normal > 0.0 {
            // From the normal-weighted sum of the arms to the crown of the moved rail head.
            let crown = side.sign() * self.contact.rail_top() + rail_y + input.y;
            wheel.contact_y = kin.q[Y] + wheel.contact_y / wheel.normal - crown;
        }
        wheel
    }

    /// The rail head deflection under one wheel and that wheel's contact forces there.
    ///
    /// The rail head is held laterally by a massless spring k_r to the ground, in series with
    /// the contact. With F_y(y_r) the track-y force of the rail on the wheel's patches when
    /// the rail head sits at y_r, the force on the rail is -F_y and its equilibrium is
    /// ```text
    ///   g(y_r) = k_r y_r + F_y(y_r) = 0.
    /// ```
    /// Shifting the rail by y_r is moving the wheel by -y_r relative to it; F_y stiffens as
    /// the wheel closes on its rail (dF_y/dy_r >= 0 wherever the lateral contact stiffness is
    /// positive), so g is increasing and its root lies between 0 and y_max = -F_y(0) / k_r,
    /// where g(y_max) = F_y(y_max) - F_y(0) has the other sign. The root is found on that
    /// bracket by regula falsi with the Illinois modification, falling back to bisection
    /// when the secant point leaves the bracket or the bracket stops shrinking, down to
    /// |g| <= 1e-6 N (1e-6 of the 1 N Newmark residual tolerance) or a bracket of a few
    /// ulps. If g(y_max) has the sign of g(0) (a non-monotone F_y) the bracket is widened by
    /// doubling y_max (at most 60 times). The solve always runs (a wheel in the air returns
    /// F_y(0) = 0 and y_r = 0 exactly), so the residual stays continuous.
    #[allow(clippy::too_many_arguments)]
    fn flexible_wheel_contact(
        &mut self,
        i: usize,
        side: Side,
        rail: RailHeight,
        (start, damping_rate): (f64, f64),
        omega_total: &Vector3<f64>,
        force: &mut Vector3<f64>,
        moment: &mut Vector3<f64>,
    ) -> WheelForce {
        const FORCE_TOLERANCE: f64 = 1e-6;
        const MAX_EVALUATIONS: u64 = 100;
        let k = self.rail_lateral_stiffness;
        let (f0, m0) = (*force, *moment);
        let evaluations = std::cell::Cell::new(0u64);
        // At the accepted time itself the damper holds the rail where it was.
        let hold = damping_rate == f64::INFINITY;
        let (start, damping_rate) = if hold {
            (start, 0.0)
        } else if damping_rate > 0.0 {
            (start, damping_rate)
        } else {
            // No history (or no damper): the massless rail's static equilibrium from 0.
            (0.0, 0.0)
        };
        // g(y) with the wheel's forces accumulated onto copies of the accumulators.
        let eval = |w: &Wagon, y: f64| {
            evaluations.set(evaluations.get() + 1);
            let (mut f, mut m) = (f0, m0);
            let wheel = w.wheel_contact(i, side, rail, y, omega_total, &mut f, &mut m);
            let damper = if damping_rate > 0.0 {
                damping_rate * (y - start)
            } else {
                0.0
            };
            (k * y + damper + wheel.force.y, wheel, f, m)
        };
        let first = eval(self, start);
        let mut best = first;
        if first.0 != 0.0 && !hold {
            let (mut a, mut ga) = (start, first.0);
            let mut b = start - first.0 / (k + damping_rate);
            let mut hi = eval(self, b);
            let mut widen = 0;
            while hi.0 != 0.0 && hi.0.signum() == ga.signum() && widen < 60 {
                // Not yet bracketed: the wheel's lateral force grew as the rail gave way.
                if hi.0.abs() < best.0.abs() {
                    best = hi;
                }
                a = b;
                ga = hi.0;
                b = start + 2.0 * (b - start);
                hi = eval(self, b);
                widen += 1;
            }
            let mut gb = hi.0;
            if hi.0.abs() < best.0.abs() {
                best = hi;
            }
            if ga.signum() != gb.signum() && hi.0 != 0.0 {
                // Illinois regula falsi on [a, b] with g(a) g(b) < 0.
                let mut side_kept = 0i8;
                while best.0.abs() > FORCE_TOLERANCE && evaluations.get() < MAX_EVALUATIONS {
                    let width = (b - a).abs();
                    if width <= 4.0 * f64::EPSILON * a.abs().max(b.abs()) {
                        break;
                    }
                    let mut y = b - gb * (b - a) / (gb - ga);
                    let (lo, up) = if a < b { (a, b) } else { (b, a) };
                    if !(y > lo && y < up) {
                        y = 0.5 * (a + b);
                    }
                    let trial = eval(self, y);
                    if trial.0.abs() < best.0.abs() {
                        best = trial;
                    }
                    if trial.0 == 0.0 {
                        break;
                    }
                    if trial.0.signum() == gb.signum() {
                        // y replaces b; a is kept: halve its value if it was kept before.
                        b = y;
                        gb = trial.0;
                        if side_kept == -1 {
                            ga *= 0.5;
                        }
                        side_kept = -1;
                    } else {
                        a = y;
                        ga = trial.0;
                        if side_kept == 1 {
                            gb *= 0.5;
                        }
                        side_kept = 1;
                    }
                }
            }
        }
        self.rail_solve_evaluations += evaluations.get();
        let (_, wheel, f, m) = best;
        *force = f;
        *moment = m;
        wheel
    }

    /// Contact forces of one wheel on a rail head that moves (a track that gives,
    /// `track_support.rs`): the head sits at (y, z) from the undeflected irregular rail and
    /// moves at (vy, vz). The contact sees the wheel relative to it: the search with the
    /// wheelset shifted by -y (as on the massless lateral spring) over a rail top raised by z,
    /// and the penetration rate and creepages from the wheelset's translation velocity less
    /// the rail head's (both depend on the relative velocity only; the rail material still
    /// runs at -V along x).
    #[allow(clippy::too_many_arguments)]
    fn moving_rail_contact(
        &mut self,
        i: usize,
        side: Side,
        rail: RailHeight,
        motion: RailMotion,
        omega_total: &Vector3<f64>,
        force: &mut Vector3<f64>,
        moment: &mut Vector3<f64>,
    ) -> WheelForce {
        let b = wheelset_body(i);
        let saved = self.kin[b];
        let kin = &mut self.kin[b];
        kin.velocity.y -= motion.vy;
        kin.velocity.z -= motion.vz;
        kin.qd[Y] -= motion.vy;
        kin.qd[Z] -= motion.vz;
        let raised = RailHeight {
            z: rail.z + motion.z,
            ..rail
        };
        let wheel = self.wheel_contact(i, side, raised, motion.y, omega_total, force, moment);
        self.kin[b] = saved;
        wheel
    }

    fn wheel_rail(&mut self, t: f64) {
        for i in 0..N_WHEELSETS {
            let b = wheelset_body(i);
            let kin = self.kin[b];
            let Inertia::Wheelset(ws) = self.bodies[b].inertia else {
                continue;
            };
            let x_track = self.wheelset_track_position(i, t, kin.q[X]);
            let omega_total = ws.angular_velocity_track_of(&kin.trig, &kin.qd);
            for (s, side) in [Side::Left, Side::Right].into_iter().enumerate() {
                let rail = self.track.rail(side, x_track);
                let mut force = self.force[b];
                let mut moment = self.moment[b];
                self.wheel[i][s] = if let Some(motion) = self.rail_motion {
                    self.moving_rail_contact(
                        i,
                        side,
                        rail,
                        motion[i][s],
                        &omega_total,
                        &mut force,
                        &mut moment,
                    )
                } else if let Some(deflection) = self.rail_deflection {
                    let y = deflection[i][s];
                    self.wheel_contact(i, side, rail, y, &omega_total, &mut force, &mut moment)
                } else if self.rail_lateral_stiffness > 0.0 {
                    // The rail head's damper over the step from the last accepted state
                    // (backward Euler): c (y - y_n) / (t - t_n) adds a stiffness c / h.
                    let h = t - self.rail_history_time;
                    let damping_rate = if h.is_nan() {
                        0.0
                    } else if h > 0.0 {
                        self.rail_lateral_damping / h
                    } else {
                        f64::INFINITY
                    };
                    let start = self.rail_history[i][s];
                    self.flexible_wheel_contact(
                        i,
                        side,
                        rail,
                        (start, damping_rate),
                        &omega_total,
                        &mut force,
                        &mut moment,
                    )
                } else {
                    self.wheel_contact(i, side, rail, 0.0, &omega_total, &mut force, &mut moment)
                };
                self.force[b] = force;
                self.moment[b] = moment;
            }
        }
    }

    /// Generalised forces (applied minus inertial) of every body, scattered into `r` with the
    /// sign of the residual r = M a + bias - Q.
    fn scatter(&self, a: &Dofs, r: &mut Dofs) {
        r.fill(0.0);
        for b in 0..N_BODIES {
            let body = &self.bodies[b];
            let kin = &self.kin[b];
            let ab = Vector6::from_fn(|j, _| a[body.map[j]]);
            let (inertial, rate_matrix, weight) = match &body.inertia {
                Inertia::Rigid(rb) => (
                    rb.inertial_forces_of(&kin.trig, &kin.qd, &ab),
                    kin.track_rate,
                    rb.weight(GRAVITY),
                ),
                Inertia::Wheelset(ws) => (
                    ws.inertial_forces_of(&kin.trig, &kin.qd, &ab),
                    kin.track_rate,
                    ws.weight(GRAVITY),
                ),
            };
            let torque = rate_matrix.transpose() * self.moment[b];
            let f = &self.force[b];
            let mut applied = Vector6::new(f.x, f.y, f.z, torque.x, torque.y, torque.z) + weight;
            if let Some(load) = self.dalembert(b, &kin.q) {
                applied += load;
            }
            let mut res = inertial - applied;
            if self.alignment.is_some() {
                res += self.frame_forces(b);
            }
            for j in 0..6 {
                r[body.map[j]] += res[j];
            }
        }
    }

    /// The generalised mass matrix M(q), kg and kg m^2.
    pub fn mass_matrix(&mut self, q: &Dofs, out: &mut DofMatrix) {
        out.fill(0.0);
        for b in 0..N_BODIES {
            let (qb, _) = self.gather(b, q, q);
            let body = &self.bodies[b];
            let m = match &body.inertia {
                Inertia::Rigid(rb) => rb.generalised_mass(&qb),
                Inertia::Wheelset(ws) => ws.generalised_mass(&qb),
            };
            for i in 0..6 {
                for j in 0..6 {
                    out[(body.map[i], body.map[j])] += m[(i, j)];
                }
            }
        }
    }

    /// Kinetic energy of the perturbation motion plus the nominal spin, J.
    pub fn kinetic_energy(&self, q: &Dofs, v: &Dofs) -> f64 {
        (0..N_BODIES)
            .map(|b| {
                let (qb, vb) = self.gather(b, q, v);
                match &self.bodies[b].inertia {
                    Inertia::Rigid(rb) => rb.kinetic_energy(&qb, &vb),
                    Inertia::Wheelset(ws) => ws.kinetic_energy(&qb, &vb),
                }
            })
            .sum()
    }

    /// Vertical position of the car body's centre of mass above its nominal height, m.
    pub fn nominal_height(&self, body: usize) -> f64 {
        self.bodies[body].nominal.z
    }

    /// The centre plate and draft gear constants in use.
    pub fn connections(&self) -> Connections {
        self.connections
    }

    /// Replaces the centre plate and draft gear constants (e.g. zero damping for an energy
    /// check). The centre plate's static compression follows the new stiffness, so the
    /// nominal position stays the loaded one. Errors on a non-positive stiffness or a
    /// negative damping, naming the value.
    pub fn set_connections(&mut self, connections: Connections) -> Result<(), WagonError> {
        let c = connections;
        for (name, value, positive) in [
            ("centre plate stiffness", c.centre_plate_stiffness, true),
            ("centre plate damping", c.centre_plate_damping, false),
            ("draft gear stiffness", c.draft_gear_stiffness, true),
            ("draft gear damping", c.draft_gear_damping, false),
        ] {
            let ok = value.is_finite() && if positive { value > 0.0 } else { value >= 0.0 };
            if !ok {
                return Err(WagonError::Connection { name, value });
            }
        }
        let mass = match &self.bodies[CAR_BODY].inertia {
            Inertia::Rigid(rb) => rb.mass,
            Inertia::Wheelset(ws) => ws.mass,
        };
        self.centre_plate_static = mass * GRAVITY / 2.0 / c.centre_plate_stiffness;
        self.connections = c;
        Ok(())
    }

    /// Lateral stiffness of the rail head under each wheel, N/m (0: rigid rail, the default).
    pub fn rail_lateral_stiffness(&self) -> f64 {
        self.rail_lateral_stiffness
    }

    /// Makes the rails laterally flexible: under each wheel the rail head rests on a massless
    /// lateral spring of `stiffness` N/m in series with the contact (see
    /// `flexible_wheel_contact`); 0 restores the rigid rail of the paper. Errors on a negative
    /// or non-finite value, naming it.
    pub fn set_rail_lateral_stiffness(&mut self, stiffness: f64) -> Result<(), WagonError> {
        if !(stiffness.is_finite() && stiffness >= 0.0) {
            return Err(WagonError::RailStiffness(stiffness));
        }
        self.rail_lateral_stiffness = stiffness;
        Ok(())
    }

    /// Takes the rail head deflections of the last evaluation as the accepted state at time
    /// `t`, the start of the next step's rail damper (`Newmark` calls it through
    /// `SecondOrderSystem::step_accepted`; a restored FMU state calls it after
    /// [`Wagon::set_wheel_forces`]).
    pub fn accept_rail_state(&mut self, t: f64) {
        for i in 0..N_WHEELSETS {
            for s in 0..2 {
                self.rail_history[i][s] = self.wheel[i][s].rail_y;
            }
        }
        self.rail_history_time = t;
    }

    /// Places the rail heads under the wheels at the given lateral deflections (`[wheelset]
    /// [side]`, m, track y) for the evaluations that follow: the rail heads as the integrator's
    /// unknowns (rail_heads.rs); `None` restores the deflection solve.
    pub fn set_rail_deflection(&mut self, deflection: Option<[[f64; 2]; N_WHEELSETS]>) {
        self.rail_deflection = deflection;
    }

    /// The rail head's force balance under wheel (`wheelset`, `side`) at the last evaluation
    /// (time `t`), N: `g(y_r) = k_r y_r + c_r (y_r - y_n) / (t - t_n) + F_y`, the function whose
    /// root `flexible_wheel_contact` finds (its damper by backward Euler from the accepted
    /// deflection y_n at t_n). `nominal_step` (s) stands in for t - t_n at the accepted time
    /// itself (where the solve holds the rail; only the initial acceleration evaluates there,
    /// and it does not use this row), so the matrices evaluated there suit the steps after.
    /// With no history yet the rail is the massless spring's static equilibrium.
    pub fn rail_head_residual(
        &self,
        t: f64,
        wheelset: usize,
        side: usize,
        nominal_step: f64,
    ) -> f64 {
        let wheel = &self.wheel[wheelset][side];
        let y = wheel.rail_y;
        let h = t - self.rail_history_time;
        let damper = if h.is_nan() {
            0.0
        } else {
            let h = if h > 0.0 { h } else { nominal_step };
            self.rail_lateral_damping / h * (y - self.rail_history[wheelset][side])
        };
        self.rail_lateral_stiffness * y + damper + wheel.force.y
    }

    /// Takes `deflection` (`[wheelset][side]`, m) as the rail heads' accepted state at time `t`
    /// (the rail heads as the integrator's unknowns, rail_heads.rs).
    pub fn accept_rail_deflection(&mut self, t: f64, deflection: &[[f64; 2]; N_WHEELSETS]) {
        self.rail_history = *deflection;
        self.rail_history_time = t;
    }

    /// Lateral damping of the rail head under each wheel, N s/m (`RAIL_LATERAL_DAMPING`).
    pub fn rail_lateral_damping(&self) -> f64 {
        self.rail_lateral_damping
    }

    /// Sets the rail head's lateral damping, N s/m; 0 makes the flexible rail the massless,
    /// undamped spring of session 2 (whose root can jump where F_y is not monotone). Errors
    /// on a negative or non-finite value.
    pub fn set_rail_lateral_damping(&mut self, damping: f64) -> Result<(), WagonError> {
        if !(damping.is_finite() && damping >= 0.0) {
            return Err(WagonError::RailStiffness(damping));
        }
        self.rail_lateral_damping = damping;
        Ok(())
    }

    /// Contact evaluations made by the rail deflection solves since the wagon was built
    /// (0 on the rigid rail): their number over the residual evaluations is the cost factor
    /// of the flexibility.
    pub fn rail_solve_evaluations(&self) -> u64 {
        self.rail_solve_evaluations
    }

    /// Places the rail heads under the wheels (a track that gives, `track_support.rs`); `None`
    /// restores the rail of `rail_lateral_stiffness` (rigid by default). The extended system
    /// sets this before every evaluation.
    pub fn set_rail_motion(&mut self, motion: Option<RailMotions>) {
        self.rail_motion = motion;
    }

    /// The rail head motions in use, `None` when the rails do not move with a track model.
    pub fn rail_motion(&self) -> Option<&RailMotions> {
        self.rail_motion.as_ref()
    }

    /// Potential energy of the wagon at time `t` and coordinates `q`, J, by kind: gravity, the
    /// suspension springs (their Fig. 4a laws integrated, [`PiecewiseLinearSpring::energy`]),
    /// the centre plates (pivot 1/2 k d^2 while loaded, rocking 1/2 (k R^2 / 4) dphi^2 inside
    /// its N R limit), side pads 1/2 k (d - c)^2 when closed, the draft gear 1/2 k x^2, and the
    /// Hertz contacts, 2/5 K_h delta^2.5 per patch. With the dampings and frictions zero the
    /// total of this and [`Wagon::kinetic_energy`] is conserved where every force is the
    /// gradient of it: exactly for the springs and gravity, and for Hertz contact as long as
    /// K_h is constant, i.e. the contact point stays where it is on the profiles (a contact
    /// point moving across the profiles' curvatures changes K_h). Updates the scratch
    /// kinematics (hence `&mut`), allocates nothing.
    ///
    /// [`PiecewiseLinearSpring::energy`]: crate::model::suspension::PiecewiseLinearSpring::energy
    pub fn potential_energy(&mut self, t: f64, q: &Dofs) -> PotentialEnergy {
        self.kinematics(q, &Dofs::zeros());
        let mut e = PotentialEnergy::default();
        for b in 0..N_BODIES {
            let mass = match &self.bodies[b].inertia {
                Inertia::Rigid(rb) => rb.mass,
                Inertia::Wheelset(ws) => ws.mass,
            };
            e.gravity += mass * GRAVITY * self.kin[b].position.z;
        }
        for set in self.primary.iter().chain(self.secondary.iter()) {
            let d = self.deflection(&set.link).d;
            e.suspension += set.longitudinal.spring.energy(d.x)
                + set.lateral.spring.energy(d.y)
                + set.vertical.spring.energy(set.vertical_static + d.z);
        }
        let k_cp = self.connections.centre_plate_stiffness;
        for k in 0..N_BOGIES {
            let link = self.centre_plate[k];
            let d = self.deflection(&link).d;
            let compression = self.centre_plate_static + d.z;
            let load = (k_cp * compression).max(0.0);
            e.connections += 0.5 * k_cp * (d.x * d.x + d.y * d.y);
            if compression > 0.0 {
                e.connections += 0.5 * k_cp * compression * compression;
            }
            let radius = 1.5 * self.centre_plate_friction.effective_radius;
            let k_rock = k_cp * radius * radius / 4.0;
            let relative_roll = self.kin[CAR_BODY].q[ROLL] - self.kin[link.b.body].q[ROLL];
            // Inside the N R limit the rocking moment is elastic; beyond it the moment is N R,
            // whose work is added: a potential only while the load N stays constant.
            let limit = load * radius / k_rock;
            let r = relative_roll.clamp(-limit, limit);
            e.connections += 0.5 * k_rock * r * r + load * radius * (relative_roll.abs() - r.abs());
        }
        for j in 0..4 {
            let link = self.side_pads[j];
            let d = self.deflection(&link).d;
            e.connections += self.side_pad.energy(d.z);
        }
        let x = self.kin[CAR_BODY].q[X];
        e.connections += 0.5 * self.connections.draft_gear_stiffness * x * x;
        for i in 0..N_WHEELSETS {
            let pose = self.wheelset_pose(i, q);
            let x_track = self.wheelset_track_position(i, t, q[wheelset_dof(i) + X]);
            for side in [Side::Left, Side::Right] {
                let rail = self.track.rail(side, x_track);
                let mut shifted = pose;
                if self.rail_lateral_stiffness > 0.0 {
                    // The massless rail head sits where the contact force (at rest) balances
                    // its spring; its energy is 1/2 k_r y_r^2 (a potential with mu = 0 and
                    // no contact damping, where that force is the Hertz force alone).
                    let b = wheelset_body(i);
                    let omega = match &self.bodies[b].inertia {
                        Inertia::Wheelset(ws) => {
                            ws.angular_velocity_track(&self.kin[b].q, &self.kin[b].qd)
                        }
                        Inertia::Rigid(_) => Vector3::zeros(),
                    };
                    let (mut f, mut m) = (Vector3::zeros(), Vector3::zeros());
                    let y_r = self
                        .flexible_wheel_contact(i, side, rail, (0.0, 0.0), &omega, &mut f, &mut m)
                        .rail_y;
                    e.contact += 0.5 * self.rail_lateral_stiffness * y_r * y_r;
                    shifted.y -= y_r;
                }
                let mut patches = self.patches;
                self.contact.patches(side, &shifted, rail.z, &mut patches);
                for p in patches.as_slice() {
                    e.contact += 0.4 * p.hertz_stiffness * p.penetration.powf(2.5);
                }
            }
        }
        e
    }

    /// Solves for the static (steady rolling) equilibrium on the track at t = 0: the
    /// coordinates at which every acceleration vanishes with all velocities zero except the
    /// wheelsets' axial rotation rates, which are unknowns too (a wheel whose rolling radius
    /// differs from r0 turns at V / r, so its longitudinal creepage vanishes). Newton's method
    /// on the residual with a finite-difference Jacobian and a backtracking line search.
    ///
    /// Returns (q, v) and the largest remaining acceleration, m/s^2 or rad/s^2.
    pub fn static_equilibrium(&mut self) -> Result<(Dofs, Dofs, f64), WagonError> {
        // Steady rolling with all velocities zero needs the rails under the wheels to be level
        // and straight (slopes below 1e-6): on a slope the wheels would have to rise at V dr/dx
        // (or move sideways at V dy/dx; the larger slope is reported).
        for i in 0..N_WHEELSETS {
            for side in [Side::Left, Side::Right] {
                let rail = self
                    .track
                    .rail(side, self.wheelset_track_position(i, 0.0, 0.0));
                if rail.slope.abs().max(rail.y_slope.abs()) > 1e-6 {
                    return Err(WagonError::UnevenStart {
                        wheelset: i + 1,
                        side: if side == Side::Left { "left" } else { "right" },
                        height: rail.z,
                        slope: if rail.slope.abs() >= rail.y_slope.abs() {
                            rail.slope
                        } else {
                            rail.y_slope
                        },
                    });
                }
            }
        }
        // Start with the wheels resting at their Hertz penetration: every body lowered by the
        // static penetration under P0, from one contact evaluation at the nominal height.
        let mut u = Dofs::zeros();
        let mut pose = self.wheelset_pose(0, &u);
        // On a track that gives the rail head starts displaced (0 on the rigid rail), and a
        // partner's rail input displaces it too (a flexible track's static bowl: without it
        // in the guess the wheels start above a lowered rail, out of contact, and Newton
        // finds no force to work with).
        self.prepare_inputs(0.0);
        let rail_z0 = self.rail_motion.map_or(0.0, |m| m[0][0].z) + self.rail_input(0, 0).z;
        if let Some(gap) = self.contact.min_gap(Side::Left, &pose, rail_z0) {
            pose.z -= gap.gap + 1e-4;
            let mut patches = Patches::default();
            self.contact
                .patches(Side::Left, &pose, rail_z0, &mut patches);
            if let Some(p) = patches.as_slice().first() {
                let target = (self.static_wheel_load / p.hertz_stiffness).powf(2.0 / 3.0);
                for b in 0..N_BODIES {
                    u[self.bodies[b].map[Z]] = -(gap.gap + target);
                }
            }
        }

        self.rolling_equilibrium(0.0, u)
    }

    /// The steady rolling equilibrium at time `t` (as [`Wagon::static_equilibrium`], without
    /// its level-start check), from the guess (q, v) (only v's axial rotation rates are
    /// used): the steady state of the wagon in a circular curve, where nothing depends on
    /// t, or the quasi-static state at a very low speed on a twisted track.
    pub fn rolling_equilibrium_at(
        &mut self,
        t: f64,
        q: &Dofs,
        v: &Dofs,
    ) -> Result<(Dofs, Dofs, f64), WagonError> {
        let mut u = *q;
        for i in 0..N_WHEELSETS {
            u[wheelset_dof(i) + PITCH] = v[wheelset_dof(i) + PITCH];
        }
        self.rolling_equilibrium(t, u)
    }

    /// Newton on the residual at time `t` from `u` (q with each wheelset's beta replaced by
    /// its rate).
    fn rolling_equilibrium(
        &mut self,
        t: f64,
        mut u: Dofs,
    ) -> Result<(Dofs, Dofs, f64), WagonError> {
        // Unknowns: q, with each wheelset's beta replaced by its rate.
        let spin = |i: usize| wheelset_dof(i) + PITCH;
        let split = |u: &Dofs| {
            let mut q = *u;
            let mut v = Dofs::zeros();
            for i in 0..N_WHEELSETS {
                v[spin(i)] = u[spin(i)];
                q[spin(i)] = 0.0;
            }
            (q, v)
        };
        let mut mass = DofMatrix::zeros();
        // Scale of each equation's acceleration: M's diagonal.
        self.mass_matrix(&Dofs::zeros(), &mut mass);
        let scale = Dofs::from_fn(|j, _| 1.0 / mass[(j, j)]);

        let residual = |w: &mut Wagon, u: &Dofs| {
            let (q, v) = split(u);
            let mut r = Dofs::zeros();
            w.residual(t, &q, &v, &Dofs::zeros(), &mut r);
            r
        };
        let norm = |r: &Dofs| r.component_mul(&scale).amax();
        let mut r = residual(self, &u);
        let mut jac = DofMatrix::zeros();
        let mut lu = LuFactors::<N_DOF>::default();
        let tolerance = 1e-7;
        let max_iterations = 60;
        for _ in 0..max_iterations {
            if norm(&r) < tolerance {
                break;
            }
            for j in 0..N_DOF {
                let h = 1e-8 * (1.0 + u[j].abs());
                let mut up = u;
                up[j] += h;
                let rp = residual(self, &up);
                jac.set_column(j, &((rp - r) / h));
            }
            // An unknown that no equation depends on, and whose own equation is (nearly)
            // identically zero, stays where it is: the spin rates when mu = 0 (no creep, no
            // torque on the axle), which would otherwise leave the matrix singular. "Nearly":
            // on 1:40 rails the spin equation keeps round-off entries of 5e-12 kg m/s^2
            // (the normal forces' leads), which made the matrix singular at mu = 0.
            let row_floor = 1e-9 * jac.amax();
            for j in 0..N_DOF {
                if jac.column(j).amax() == 0.0 && jac.row(j).amax() <= row_floor {
                    jac[(j, j)] = 1.0;
                }
            }
            if lu.factor(&jac).is_err() {
                break;
            }
            let mut du = -r;
            lu.solve_in_place(&mut du);

            // Backtracking: accept the first step that lowers the scaled residual.
            let mut step = 1.0;
            let current = norm(&r);
            loop {
                let trial = u + du * step;
                let rt = residual(self, &trial);
                if norm(&rt) < current || step < 1e-4 {
                    u = trial;
                    r = rt;
                    break;
                }
                step *= 0.5;
            }
        }
        let (dof, acceleration) =
            r.component_mul(&scale)
                .iter()
                .enumerate()
                .fold((0, 0.0f64), |(bi, bv), (i, x)| {
                    if x.abs() > bv {
                        (i, x.abs())
                    } else {
                        (bi, bv)
                    }
                });
        if acceleration.is_nan() || acceleration >= 1e-4 {
            return Err(WagonError::NoEquilibrium {
                iterations: max_iterations,
                acceleration,
                dof,
            });
        }
        let (q, v) = split(&u);
        self.evaluate(t, &q, &v);
        Ok((q, v, acceleration))
    }
}

impl SecondOrderSystem<N_DOF> for Wagon {
    fn residual(&mut self, t: f64, q: &Dofs, v: &Dofs, a: &Dofs, r: &mut Dofs) {
        self.prepare_inputs(t);
        self.kinematics(q, v);
        // On a curve the links are evaluated in the car body's frame (curving.rs).
        let own = self
            .alignment
            .is_some()
            .then(|| self.enter_car_body_frame(t));
        self.force = [Vector3::zeros(); N_BODIES];
        self.moment = [Vector3::zeros(); N_BODIES];
        let primary = self.primary;
        for (i, set) in primary.iter().enumerate() {
            self.spring_set(set, PRIMARY_SLOTS + 3 * i);
        }
        let secondary = self.secondary;
        for (i, set) in secondary.iter().enumerate() {
            self.spring_set(set, SECONDARY_SLOTS + 3 * i);
        }
        self.centre_plates();
        self.yaw_dampers();
        self.draft_gear();
        if let Some(own) = own {
            self.leave_car_body_frame(own);
        }
        self.external_loads();
        self.wheel_rail(t);
        self.scatter(a, r);
    }

    fn iteration_matrices(
        &mut self,
        t: f64,
        q: &Dofs,
        v: &Dofs,
        a: &Dofs,
        out: &mut IterationMatrices<N_DOF>,
    ) {
        // The mass matrix is exact; damping and stiffness by forward differences, with a
        // q step 1e-2 of sqrt(eps) for the stiff Hertz contact.
        self.mass_matrix(q, &mut out.mass);
        let mut r0 = Dofs::zeros();
        self.residual(t, q, v, a, &mut r0);
        finite_difference_tangents(self, t, q, v, a, &r0, 1e-2, out);
        // Leave the scratch describing (t, q, v, a).
        self.residual(t, q, v, a, &mut r0);
    }

    fn step_accepted(&mut self, t: f64, _q: &Dofs) {
        self.accept_rail_state(t);
    }

    fn switching_damping(
        &mut self,
        t: f64,
        q: &Dofs,
        v: &Dofs,
        a: &Dofs,
        out: &mut SwitchingDamping<N_DOF>,
    ) {
        self.switching_rows(t, q, v, a, out);
    }

    fn switching_laws(&self, laws: &mut [SwitchingLaw; MAX_SWITCHING]) {
        *laws = self.switching_law;
    }

    /// The smallest vertical wheel load of the last evaluation, N (0 when a wheel lifts): the
    /// Q/P of an unloaded wheel is as sensitive to an unbalanced force as its load is small.
    fn load_scale(&self) -> f64 {
        self.wheel
            .iter()
            .flatten()
            .map(|w| w.force.z)
            .fold(f64::INFINITY, f64::min)
            .max(0.0)
    }

    /// The number of loaded patches of each wheel (4 bits each, at most 15 counted) at the
    /// last evaluation: a patch appearing or vanishing (a flange patch, a wheel lifting) is a
    /// new branch of the contact force law.
    fn force_law_branch(&self) -> u64 {
        self.wheel
            .iter()
            .flatten()
            .fold(0, |branch, w| branch << 4 | w.patches.min(15) as u64)
    }
}

/// Lateral damping of the rail head under each wheel, N s/m, with the flexible rail.
///
/// The published lateral fastener damping c_f = 5e4 N s/m beside the k_f = 1.5e7 N/m of
/// `rail_lateral_stiffness`'s derivation (Table 2 of Advances in Civil Engineering 2021,
/// 8847633 and of Shock and Vibration 2019, 2015465), carried through the same beam on a
/// Winkler foundation: the point stiffness 8 EI beta^3 grows as k^(3/4) of the foundation's
/// k, so k -> k + i w c gives at low frequency c_eq = 3/4 k_eq c_f / k_f
/// = 0.75 x 3.2e7 x 5e4 / 1.5e7 = 8.0e4 N s/m. Beyond its physics it makes the rail's
/// equilibrium in a step unique: backward Euler adds c / h = 8e8 N/m (h = 1e-4 s) to the
/// rail spring, more than the steepest fall of the contact's lateral force with the rail's
/// position, so the root no longer jumps where F_y is not monotone (the massless rail's
/// stalls at 80-150 m/s, docs/wagon.md).
pub const RAIL_LATERAL_DAMPING: f64 = 8.0e4;

/// The force laws of the wagon, for naming a discontinuity ([`Wagon::locate_discontinuity`]).
const FORCE_LAWS: [&str; 6] = [
    "primary suspension",
    "secondary suspension",
    "centre plates and side pads",
    "yaw dampers",
    "draft gear",
    "wheel-rail contact",
];

impl Wagon {
    /// The body forces and moments of one force law alone (index into `FORCE_LAWS`) at (q, v).
    fn force_law(
        &mut self,
        t: f64,
        q: &Dofs,
        v: &Dofs,
        law: usize,
    ) -> [Vector3<f64>; 2 * N_BODIES] {
        self.kinematics(q, v);
        self.force = [Vector3::zeros(); N_BODIES];
        self.moment = [Vector3::zeros(); N_BODIES];
        match law {
            0 => {
                let primary = self.primary;
                for (i, set) in primary.iter().enumerate() {
                    self.spring_set(set, PRIMARY_SLOTS + 3 * i);
                }
            }
            1 => {
                let secondary = self.secondary;
                for (i, set) in secondary.iter().enumerate() {
                    self.spring_set(set, SECONDARY_SLOTS + 3 * i);
                }
            }
            2 => self.centre_plates(),
            3 => self.yaw_dampers(),
            4 => self.draft_gear(),
            _ => self.wheel_rail(t),
        }
        let mut out = [Vector3::zeros(); 2 * N_BODIES];
        out[..N_BODIES].copy_from_slice(&self.force);
        out[N_BODIES..].copy_from_slice(&self.moment);
        out
    }

    /// Looks for a force law that is not continuous in the state along the last Newton
    /// correction of a failed step: the segment from the iterate (q, v, a) to the corrected
    /// one (a + da, q + beta h^2 da, v + gamma h da) is bisected 50 times, each time keeping
    /// the half over which the residual changes most. A continuous residual changes by a
    /// vanishing amount over the last interval (~1e-15 of the correction); one that still
    /// changes by more than 1 N there jumps. The law named is the one whose forces jump most;
    /// for the wheel-rail contact the wheel, its patch count and normal force either side.
    /// `None` if the residual is continuous along the segment (the step was then too long
    /// or the Newton matrix too poor, not a discontinuity). Leaves the scratch describing
    /// an arbitrary state: call `evaluate` before reading forces.
    pub fn locate_discontinuity(
        &mut self,
        t: f64,
        step: f64,
        q: &Dofs,
        v: &Dofs,
        a: &Dofs,
        da: &Dofs,
    ) -> Option<String> {
        const BETA: f64 = 0.25;
        const GAMMA: f64 = 0.5;
        let at = |lambda: f64| {
            (
                q + da * (lambda * BETA * step * step),
                v + da * (lambda * GAMMA * step),
                a + da * lambda,
            )
        };
        let residual_at = |w: &mut Wagon, lambda: f64| {
            let (qq, vv, aa) = at(lambda);
            let mut r = Dofs::zeros();
            w.residual(t, &qq, &vv, &aa, &mut r);
            (r, w.wheel)
        };
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        let (mut r_lo, mut w_lo) = residual_at(self, lo);
        let (mut r_hi, mut w_hi) = residual_at(self, hi);
        for _ in 0..50 {
            let mid = 0.5 * (lo + hi);
            let (r_mid, w_mid) = residual_at(self, mid);
            if (r_mid - r_lo).amax() >= (r_hi - r_mid).amax() {
                hi = mid;
                r_hi = r_mid;
                w_hi = w_mid;
            } else {
                lo = mid;
                r_lo = r_mid;
                w_lo = w_mid;
            }
        }
        let jump = (r_hi - r_lo).amax();
        if jump.is_nan() || jump <= 1.0 {
            return None;
        }
        let (q_lo, v_lo, _) = at(lo);
        let (q_hi, v_hi, _) = at(hi);
        let mut worst = (0usize, 0.0f64);
        for law in 0..FORCE_LAWS.len() {
            let f_lo = self.force_law(t, &q_lo, &v_lo, law);
            let f_hi = self.force_law(t, &q_hi, &v_hi, law);
            let d = f_lo
                .iter()
                .zip(f_hi.iter())
                .map(|(x, y)| (x - y).amax())
                .fold(0.0, f64::max);
            if d > worst.1 {
                worst = (law, d);
            }
        }
        let mut text = format!(
            "discontinuous force law: {} (the residual jumps by {jump:.3e} within {:.1e} of the correction; its forces by {:.3e})",
            FORCE_LAWS[worst.0],
            hi - lo,
            worst.1
        );
        if worst.0 == FORCE_LAWS.len() - 1 {
            let mut best = (0usize, 0usize, 0.0f64);
            for i in 0..N_WHEELSETS {
                for s in 0..2 {
                    let d = (w_hi[i][s].force - w_lo[i][s].force).amax();
                    if d > best.2 {
                        best = (i, s, d);
                    }
                }
            }
            let (i, s, _) = best;
            let (a, b) = (&w_lo[i][s], &w_hi[i][s]);
            let pose = self.wheelset_pose(i, &q_lo);
            let side = if s == 0 { Side::Left } else { Side::Right };
            let x_track = self.wheelset_track_position(i, t, q_lo[wheelset_dof(i) + X]);
            let rail = self.track.rail(side, x_track);
            text.push_str(&format!(
                " at pose y {:.9e} m, z {:.9e} m, roll {:.9e}, yaw {:.9e}, rail z {:.9e} m",
                pose.y, pose.z, pose.roll, pose.yaw, rail.z
            ));
            text.push_str(&format!(
                ": wheelset {} {}, patches {} -> {}, normal force {:.1} -> {:.1} N, lateral {:.1} -> {:.1} N, rail_y {:.4e} -> {:.4e} m",
                i + 1,
                if s == 0 { "left" } else { "right" },
                a.patches,
                b.patches,
                a.normal,
                b.normal,
                a.force.y,
                b.force.y,
                a.rail_y,
                b.rail_y
            ));
        }
        Some(text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::contact::ContactGeometry;
    use crate::model::newmark::{Newmark, NewmarkSettings};
    use crate::model::profile::{RailProfile, WheelProfile};
    use crate::model::track::{RailIrregularity, TrackSpec};

    pub(crate) fn wagon_on(grade: u8, irregularity: RailIrregularity, speed: f64) -> Wagon {
        wagon_with(&TrackSpec::synthetic(grade, irregularity, 1), speed, 0.3)
    }

    /// The shipped wagon on S1002 / UIC60 over `spec` at `speed` with friction `mu`.
    fn wagon_with(spec: &TrackSpec, speed: f64, mu: f64) -> Wagon {
        let vehicle = VehicleParameters::default_passenger_wagon();
        let geometry = ContactGeometry::default();
        let contact =
            WheelRailContact::new(&WheelProfile::s1002(), &RailProfile::uic60(), &geometry)
                .expect("contact tables");
        let track = Track::new(spec).expect("track");
        let run = RunParameters {
            speed,
            friction_coefficient: mu,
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

    /// Runs `steps` internal steps of 1e-4 s from the static equilibrium, calling `each`
    /// with the wagon and the stepper after every step.
    fn run(w: &mut Wagon, steps: usize, mut each: impl FnMut(&Wagon, &Newmark<N_DOF>)) {
        let (q, v, _) = w.static_equilibrium().expect("equilibrium");
        let settings = NewmarkSettings {
            residual_tolerance: 1.0,
            displacement_tolerance: 1e-10,
            ..NewmarkSettings::default()
        };
        let mut nm = Newmark::new(settings, w, 0.0, &q, &v).expect("newmark");
        for k in 1..=steps {
            nm.step_with_halving(w, k as f64 * 1e-4, 3).expect("step");
            each(w, &nm);
        }
    }

    /// A frictionless wagon on ideal track at its static equilibrium (velocities zero): the
    /// wheel-rail force is then the Hertz force alone, a function of the pose.
    fn frictionless_at_rest() -> (Wagon, Dofs) {
        let mut w = wagon_with(
            &TrackSpec::synthetic(0, RailIrregularity::Similar, 1),
            40.0,
            0.0,
        );
        let (q, _, _) = w.static_equilibrium().unwrap();
        (w, q)
    }

    /// The left wheel of wheelset 1 with the wheelset moved to `y` (m) from equilibrium `q`,
    /// at rest: rigid rail (stiffness 0) or the rail deflection solve.
    fn left_wheel(w: &mut Wagon, q: &Dofs, y: f64) -> WheelForce {
        let mut q = *q;
        q[wheelset_dof(0) + Y] = y;
        w.kinematics(&q, &Dofs::zeros());
        let rail = w.track.rail(Side::Left, 0.0);
        let (mut f, mut m) = (Vector3::zeros(), Vector3::zeros());
        let omega = Vector3::zeros();
        if w.rail_lateral_stiffness > 0.0 {
            w.flexible_wheel_contact(0, Side::Left, rail, (0.0, 0.0), &omega, &mut f, &mut m)
        } else {
            w.wheel_contact(0, Side::Left, rail, 0.0, &omega, &mut f, &mut m)
        }
    }

    /// Lateral position of wheelset 1 (from `q`, rigid rail) at which its left flange first
    /// carries a patch steeper than 0.6 rad, m, by a 10 micrometre scan from 0 to 15 mm.
    fn flange_touch(w: &mut Wagon, q: &Dofs) -> f64 {
        let stiffness = w.rail_lateral_stiffness;
        w.rail_lateral_stiffness = 0.0;
        let y = (0..1500)
            .map(|k| k as f64 * 1e-5)
            .find(|&y| left_wheel(w, q, y).contact_angle > 0.6)
            .expect("flange contact within 15 mm");
        w.rail_lateral_stiffness = stiffness;
        y
    }

    #[test]
    fn flexible_rail_under_a_held_flange_load_is_the_series_spring() {
        // A wheelset held 0.5 mm past its rigid-rail flange touch (z, roll, yaw fixed at the
        // static equilibrium, at rest, mu = 0: the force is the Hertz force alone); on the
        // flexible rail the wheel then bears on its flange root (contact angle above the 0.35
        // rad the simulation counts as flanging) with about 30 kN. Closed forms of a
        // massless rail spring k_r in series with the contact:
        //   rail deflection y_r = Q / k_r (Q the outward lateral load, -F_y on the left wheel),
        //   lateral stiffness dQ/dy = 1 / (1 / k_c + 1 / k_r), k_c = dQ/du of the rigid contact
        //   at the same wheel-to-rail offset u = y - y_r.
        let (mut w, q) = frictionless_at_rest();
        let k_r = 3.0e7;
        let touch = flange_touch(&mut w, &q);
        w.set_rail_lateral_stiffness(k_r).unwrap();
        let y = touch + 0.5e-3;
        let wheel = left_wheel(&mut w, &q, y);
        let load = -wheel.force.y;
        assert!(wheel.contact_angle > 0.35, "{}", wheel.contact_angle);
        assert!(load > 2e4, "flange load {load} N");
        assert!(
            (k_r * wheel.rail_y - load).abs() < 1e-5,
            "k_r y_r = {} N vs Q = {load} N",
            k_r * wheel.rail_y
        );
        // Central differences with a 2 micrometre step (the contact search's jitter there,
        // below 0.3 N, is 2.5e-3 of the 120 N difference on the flexible rail).
        let h = 2e-6;
        let flexible = (left_wheel(&mut w, &q, y - h).force.y
            - left_wheel(&mut w, &q, y + h).force.y)
            / (2.0 * h);
        w.set_rail_lateral_stiffness(0.0).unwrap();
        let u = y - wheel.rail_y;
        let rigid_at_u = left_wheel(&mut w, &q, u);
        assert!(
            (rigid_at_u.force.y - wheel.force.y).abs() < 1e-3,
            "the rigid contact at u carries the same load"
        );
        let k_c = (left_wheel(&mut w, &q, u - h).force.y - left_wheel(&mut w, &q, u + h).force.y)
            / (2.0 * h);
        let series = 1.0 / (1.0 / k_c + 1.0 / k_r);
        assert!(k_c > 3.0 * k_r, "flange contact stiffness {k_c} N/m");
        assert!(
            (flexible / series - 1.0).abs() < 0.01,
            "dQ/dy {flexible} N/m vs series {series} N/m (k_c {k_c} N/m)"
        );
    }

    #[test]
    fn flexible_rail_force_has_no_jump_through_flange_contact() {
        // Sweep the wheelset from the centre to 0.8 mm past its rigid-rail flange touch (on the
        // flexible rail: tread, two-point contact, flange root up to ~38 kN) in 2 micrometre
        // steps, through the whole residual. On the flexible rail F_y = -k_r y_r with
        // dy_r/dy = k_c / (k_c + k_r) in [0, 1], so no step can change F_y by more than k_r dy
        // (plus the contact search's noise); the rigid rail's flange does (k_c ~ 1e9 N/m), so
        // the same bound fails there: the check can fail. Beyond ~45 kN on a held wheelset the
        // contact search itself jumps by up to ~300 N between poses a picometre apart (seen on
        // the rigid rail at the same wheel-to-rail offset), and the flexible rail inherits
        // those jumps: docs/wagon.md.
        let (mut w, q) = frictionless_at_rest();
        let k_r = 3.0e7;
        let touch = flange_touch(&mut w, &q);
        let dy = 2e-6;
        let steps = ((touch + 0.8e-3) / dy) as usize;
        let sweep = |w: &mut Wagon| {
            let mut previous: Option<WheelForce> = None;
            let mut worst_force = 0.0f64;
            let mut worst_rail = 0.0f64;
            let mut r = Dofs::zeros();
            for k in 0..=steps {
                let mut qk = q;
                qk[wheelset_dof(0) + Y] = k as f64 * dy;
                w.residual(0.0, &qk, &Dofs::zeros(), &Dofs::zeros(), &mut r);
                assert!(r.iter().all(|x| x.is_finite()));
                let wheel = w.wheel_forces()[0][0];
                if let Some(p) = previous {
                    worst_force = worst_force.max((wheel.force.y - p.force.y).abs());
                    worst_rail = worst_rail.max((wheel.rail_y - p.rail_y).abs());
                }
                previous = Some(wheel);
            }
            (worst_force, worst_rail, previous.unwrap())
        };
        let (rigid_jump, _, _) = sweep(&mut w);
        w.set_rail_lateral_stiffness(k_r).unwrap();
        let (flexible_jump, rail_jump, last) = sweep(&mut w);
        let bound = k_r * dy * (1.0 + 1e-6) + 0.05;
        assert!(rigid_jump > 10.0 * bound, "rigid step {rigid_jump} N");
        assert!(
            flexible_jump <= bound,
            "flexible step {flexible_jump} N > {bound} N"
        );
        assert!(rail_jump <= dy * (1.0 + 1e-6) + 1e-12, "{rail_jump} m");
        // And the end of the sweep is on the flange, the rail pushed outwards.
        assert!(last.contact_angle > 0.35 && last.rail_y > 1e-3, "{last:?}");
    }

    #[test]
    fn rail_lateral_stiffness_rejects_negative_and_non_finite() {
        let mut w = wagon_on(0, RailIrregularity::Similar, 40.0);
        for bad in [-1.0, f64::NAN, f64::INFINITY] {
            let e = w.set_rail_lateral_stiffness(bad).unwrap_err();
            assert!(
                matches!(e, WagonError::RailStiffness(k) if k.to_bits() == bad.to_bits()),
                "{e:?}"
            );
            assert!(e.to_string().contains("rail lateral stiffness"), "{e}");
        }
        assert_eq!(w.rail_lateral_stiffness(), 0.0);
        w.set_rail_lateral_stiffness(3e7).unwrap();
        assert_eq!(w.rail_lateral_stiffness(), 3e7);
    }

    #[test]
    fn set_connections_rejects_negative_damping_and_zero_stiffness() {
        // The error names the constant and carries its value.
        let mut w = wagon_on(0, RailIrregularity::Similar, 40.0);
        let bad = Connections {
            draft_gear_damping: -1.0,
            ..Connections::default()
        };
        assert_eq!(
            w.set_connections(bad),
            Err(WagonError::Connection {
                name: "draft gear damping",
                value: -1.0
            })
        );
        let bad = Connections {
            centre_plate_stiffness: 0.0,
            ..Connections::default()
        };
        assert!(w.set_connections(bad).is_err());
        assert_eq!(w.connections(), Connections::default());
    }

    /// The wagon on ideal track at its static equilibrium (40 m/s, mu = 0.5), then made
    /// conservative: no friction, no contact damping, no centre plate or draft gear damping.
    fn conservative_at_rest() -> (Wagon, Dofs) {
        let mut w = wagon_on(0, RailIrregularity::Similar, 40.0);
        let (q, _, _) = w.static_equilibrium().unwrap();
        w.friction_coefficient = 0.0;
        w.contact_damping = 0.0;
        w.set_connections(Connections {
            centre_plate_damping: 0.0,
            draft_gear_damping: 0.0,
            ..Connections::default()
        })
        .unwrap();
        (w, q)
    }

    #[test]
    fn potential_energy_gradient_is_the_static_generalised_force() {
        // At rest (v = 0, a = 0) the residual is -Q(q), the applied generalised forces; for the
        // conservative parts Q = -dV/dq. With zero dampings the residual at rest, minus the
        // creep forces (zero at rest with mu = 0), is dV/dq: central differences of
        // potential_energy against the residual on the car body, bolster, frame and wheelset
        // vertical and lateral coordinates, 1 mm off the equilibrium.
        let (mut w, mut q) = conservative_at_rest();
        q[CAR_BODY_DOF + Z] += 1e-3;
        q[frame_dof(0) + Y] += 1e-3;
        let v = Dofs::zeros();
        let mut r = Dofs::zeros();
        w.residual(0.0, &q, &v, &Dofs::zeros(), &mut r);
        for dof in [
            CAR_BODY_DOF + Z,
            CAR_BODY_DOF + Y,
            bolster_dof(1) + 1,
            frame_dof(0) + Y,
            frame_dof(1) + Z,
            wheelset_dof(2) + Z,
        ] {
            let h = 1e-7;
            let (mut qp, mut qm) = (q, q);
            qp[dof] += h;
            qm[dof] -= h;
            let dv = (w.potential_energy(0.0, &qp).total() - w.potential_energy(0.0, &qm).total())
                / (2.0 * h);
            assert!(
                (dv - r[dof]).abs() < 1e-3 * (1.0 + r[dof].abs()) + 0.5,
                "{:?}: dV/dq {dv} vs residual {}",
                dof_name(dof),
                r[dof]
            );
        }
    }

    #[test]
    fn potential_energy_gradient_includes_the_rail_springs() {
        // As above on flexible rails (k_r = 3e7 N/m) with wheelset 1 held 3 mm left on its
        // tread. The potential is min over y_r of (Hertz + 1/2 k_r y_r^2) per wheel, whose
        // gradient is the contact force at the solved y_r (the envelope theorem). Hertz's
        // 2/5 K_h delta^2.5 is itself a potential only where K_h is constant, and at 1:20 the
        // tread contacts sit at the field-side R300/R80 joint of the rail, where its averaged
        // curvature, and so K_h, changes with the contact position (2/5 delta^2.5 dK_h/dq): on
        // the rigid rail that leaves 0.03 N here, but the rail's solved shift y_r moves the
        // contact along that joint too, which the envelope argument does not see: 12.4 N of
        // 8,837 N on the wheelset's z (0.14 %). Hence the check, on dV/dq minus the residual,
        // flexible minus rigid, is to 2e-3 of the residual. The rail springs' own share,
        // d(1/2 k_r y_r^2)/dz of about -260 N on the wheelset's z, is more than ten times the
        // tolerance, so leaving them out fails the check.
        let (mut w, mut q) = conservative_at_rest();
        let k_r = 3e7;
        q[wheelset_dof(0) + Y] = 3e-3;
        let v = Dofs::zeros();
        let rail_y = |w: &mut Wagon, q: &Dofs| {
            let mut scratch = Dofs::zeros();
            w.residual(0.0, q, &v, &Dofs::zeros(), &mut scratch);
            w.wheel_forces()[0][0].rail_y
        };
        // dV/dq - residual at q for the coordinate `dof`, and the residual.
        let mismatch = |w: &mut Wagon, dof: usize| {
            let mut r = Dofs::zeros();
            w.residual(0.0, &q, &v, &Dofs::zeros(), &mut r);
            let h = 1e-7;
            let (mut qp, mut qm) = (q, q);
            qp[dof] += h;
            qm[dof] -= h;
            let dv = (w.potential_energy(0.0, &qp).total() - w.potential_energy(0.0, &qm).total())
                / (2.0 * h);
            (dv - r[dof], r[dof])
        };
        w.set_rail_lateral_stiffness(k_r).unwrap();
        assert!(rail_y(&mut w, &q) > 1e-5);
        for dof in [
            wheelset_dof(0) + Y,
            wheelset_dof(0) + Z,
            wheelset_dof(0) + ROLL,
            frame_dof(0) + Y,
        ] {
            w.set_rail_lateral_stiffness(0.0).unwrap();
            let (rigid, _) = mismatch(&mut w, dof);
            w.set_rail_lateral_stiffness(k_r).unwrap();
            let (flexible, r) = mismatch(&mut w, dof);
            let tolerance = 2e-3 * (1.0 + r.abs()) + 0.5;
            println!(
                "{:?}: flexible {flexible:.3} N, rigid {rigid:.3} N, residual {r:.1} N",
                dof_name(dof)
            );
            assert!(
                (flexible - rigid).abs() < tolerance,
                "{:?}: dV/dq - residual {flexible} N flexible, {rigid} N rigid",
                dof_name(dof)
            );
            if dof == wheelset_dof(0) + Z {
                let h = 1e-7;
                let (mut qp, mut qm) = (q, q);
                qp[dof] += h;
                qm[dof] -= h;
                let springs =
                    0.5 * k_r * (rail_y(&mut w, &qp).powi(2) - rail_y(&mut w, &qm).powi(2))
                        / (2.0 * h);
                assert!(springs.abs() > 10.0 * tolerance, "{springs} N");
            }
        }
    }

    #[test]
    fn static_equilibrium_carries_p0_on_every_wheel_at_rest() {
        // Issue 5: each wheel carries P0 = total mass g / 8 within 0.5 % (Table 3 masses,
        // 26,980 kg: P0 = 33.08 kN), and the wagon starts at rest (accelerations < 1e-3).
        let mut w = wagon_on(0, RailIrregularity::Similar, 40.0);
        let (q, v, acceleration) = w.static_equilibrium().expect("equilibrium");
        let p0 = w.static_wheel_load();
        assert!((p0 - 26_980.0 * GRAVITY / 8.0).abs() < 1e-9);
        assert!((p0 - 33_084.0).abs() < 1.0, "{p0}");
        for i in 0..N_WHEELSETS {
            for s in 0..2 {
                let p = w.wheel_forces()[i][s].force.z;
                assert!(
                    (p / p0 - 1.0).abs() < 0.005,
                    "wheelset {i} side {s}: P = {p}"
                );
            }
        }
        assert!(acceleration < 1e-3, "{acceleration}");
        // The accelerations of the consistent initial state (solved by the integrator).
        let nm = Newmark::new(NewmarkSettings::default(), &mut w, 0.0, &q, &v).unwrap();
        assert!(nm.a().amax() < 1e-3, "{}", nm.a().amax());
    }

    #[test]
    fn static_equilibrium_without_friction() {
        // mu = 0 is a legal FMU parameter: without creep the spin rates are free (their
        // equations vanish), and the equilibrium must still be found with P0 on every wheel.
        let mut w = wagon_with(
            &TrackSpec::synthetic(0, RailIrregularity::Similar, 1),
            40.0,
            0.0,
        );
        let (_, _, acceleration) = w.static_equilibrium().expect("equilibrium with mu = 0");
        assert!(acceleration < 1e-3, "{acceleration}");
        let p0 = w.static_wheel_load();
        for wheelset in w.wheel_forces() {
            for wheel in wheelset {
                assert!(
                    (wheel.force.z / p0 - 1.0).abs() < 0.005,
                    "{}",
                    wheel.force.z
                );
            }
        }
    }

    #[test]
    fn a_start_on_sloping_rails_is_a_clear_error() {
        // Regression (FMI audit): with fade_in_length = 0 the wheels start on grade-1 rails and
        // the equilibrium failed with "no static equilibrium after 60 Newton iterations". A
        // wagon at speed on sloping rails has no steady state with zero velocities (its wheels
        // must rise at V dr/dx): the error now says so and names the wheel.
        let spec = TrackSpec {
            fade_in_length: 0.0,
            ..TrackSpec::synthetic(1, RailIrregularity::Dissimilar, 1)
        };
        let mut w = wagon_with(&spec, 40.0, 0.3);
        let e = w.static_equilibrium().unwrap_err();
        assert!(
            matches!(e, WagonError::UnevenStart { wheelset: 1, .. }),
            "{e}"
        );
        let text = e.to_string();
        assert!(
            text.contains("wheelset 1") && text.contains("fade_in_length"),
            "{text}"
        );
    }

    #[test]
    fn similar_irregularities_give_no_lateral_motion() {
        // Issue 5 / paper section 7.1: with similar irregularities and a centred start the
        // problem is mirror-symmetric: no lateral motion (|y| < 1e-9 m), and on each axle the
        // two wheels' outward Q equal within 1 N (no net lateral force), so Q/P stays near its
        // static value. 1.5 s of grade 1 at 40 m/s (60 m, past the 50 m fade-in), both readings
        // of eq. 7. On the default (cycles/m) track the wheel loads vary far more (measured P from
        // 0, a lifted wheel, to 87 kN; rad/m 32.4-33.6 kN); Q/P stays near its static value
        // while P > P0 / 2 (measured 0.010), and reaches 0.11 only as P goes to zero (a quotient
        // of a vanishing load); the unguarded bound 0.05 is the rad/m reading's (measured 0.002).
        use crate::model::track::SpectrumUnit;
        for unit in [SpectrumUnit::RadiansPerMetre, SpectrumUnit::CyclesPerMetre] {
            let spec = TrackSpec {
                spectrum_unit: unit,
                ..TrackSpec::synthetic(1, RailIrregularity::Similar, 1)
            };
            let mut w = wagon_with(&spec, 40.0, 0.3);
            let p0 = w.static_wheel_load();
            let mut worst_y = 0.0f64;
            let mut worst_q = 0.0f64;
            let mut worst_qp = 0.0f64;
            let mut worst_loaded_qp = 0.0f64;
            let mut p_range = (f64::MAX, 0.0f64);
            run(&mut w, 15000, |w, nm| {
                for i in 0..N_WHEELSETS {
                    worst_y = worst_y.max(nm.q()[wheelset_dof(i) + Y].abs());
                    let f = &w.wheel_forces()[i];
                    let (q_left, q_right) = (-f[0].force.y, f[1].force.y);
                    worst_q = worst_q.max((q_left - q_right).abs());
                    let qp = (q_left / f[0].force.z).abs();
                    worst_qp = worst_qp.max(qp);
                    if f[0].force.z > 0.5 * p0 {
                        worst_loaded_qp = worst_loaded_qp.max(qp);
                    }
                    p_range = (p_range.0.min(f[0].force.z), p_range.1.max(f[0].force.z));
                }
            });
            assert!(worst_y < 1e-9, "{unit:?}: {worst_y}");
            assert!(worst_q < 1.0, "{unit:?}: {worst_q}");
            // The vertical load does vary (the irregularity acts), the quotient does not.
            assert!(p_range.1 - p_range.0 > 1000.0, "{unit:?}: {p_range:?}");
            assert!(worst_loaded_qp < 0.05, "{unit:?}: {worst_loaded_qp}");
            if unit == SpectrumUnit::RadiansPerMetre {
                assert!(worst_qp < 0.05, "{worst_qp}");
            }
        }
    }

    #[test]
    fn car_body_modes_lie_below_2_5_hz() {
        // Paper section 7: "principal frequencies of wagon body vibrations for all cases are
        // less than 2.5 Hz". The modal analysis about the equilibrium: every mode whose kinetic
        // energy is mostly the car body's lies below 2.5 Hz, and the six rigid-body modes of the
        // car body are all there.
        let mut w = wagon_on(0, RailIrregularity::Similar, 40.0);
        let (q, v, _) = w.static_equilibrium().unwrap();
        let lin = crate::model::modal::linearise(&mut w, &q, &v);
        let modes = crate::model::modal::natural_modes(&lin, 0.05);
        let body: Vec<_> = modes
            .iter()
            .filter(|m| m.body == "car body" && m.energy_share > 0.5)
            .collect();
        for m in &modes {
            eprintln!(
                "{:9.3} Hz  {:14} {:6} {:.2}",
                m.frequency, m.body, m.coordinate, m.energy_share
            );
        }
        assert_eq!(body.len(), 6, "{body:?}");
        assert!(body.iter().all(|m| m.frequency < 2.5), "{body:?}");
    }
}
