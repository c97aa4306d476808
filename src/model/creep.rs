//! Creepages and tangential (creep) forces in a wheel-rail contact patch.
//!
//! Paper section 3: "the creep forces are determined using Kalker's nonlinear theory \[17\].
//! No linearization is used in the calculations of the creepages."  This module provides
//!
//! * [`creepage`]: Kalker's creepages from the exact relative velocity of wheel and rail
//!   material at the contact point (no small-angle or small-velocity linearisation);
//! * [`kalker_coefficients`]: Kalker's linear-theory coefficients C11, C22, C23, C33
//!   (Kalker 1990, Table E.3), interpolated in a/b and Poisson's ratio;
//! * [`CreepSolver::forces`]: tangential forces by FASTSIM (Kalker's simplified theory with
//!   spin, on an elliptic patch, saturating at mu N), by FASTSIM with its full-adhesion case
//!   in closed form (the same forces to round-off, 3 times cheaper where no cell slips), or by
//!   Polach's fast method with spin (see [`CreepModel`] and docs/creep.md);
//! * [`linear_creep_coefficients`]: the tangent d(force)/d(creepage) at zero creepage, for
//!   the implicit integrator's iteration matrix.
//!
//! # Frame and sign convention (docs/ARCHITECTURE.md)
//! The contact frame is (longitudinal t_x, lateral t_y, normal n), right-handed, with n the
//! direction of the normal force on the wheel (from the rail into the wheel) and t_x the
//! rolling direction.  Creepages are the velocity of the wheel material relative to the rail
//! material at the contact point divided by the reference speed V; spin is the relative
//! angular velocity about n divided by V (1/m).  Forces are those the rail exerts on the
//! wheel; they oppose the slip.  At small creepage (c = sqrt(ab)):
//!
//! ```text
//!   F_x = -G c^2 C11 xi_x
//!   F_y = -G c^2 (C22 xi_y + c C23 phi)
//!   M_z =  G c^3 (C23 xi_y - c C33 phi)
//! ```
//!
//! Nothing in [`CreepSolver::forces`] allocates; the grid (and the table) live in the solver.
//!
//! Usage by the wagon: make one `CreepSolver` at initialisation (`CreepSolver::new(model, nx,
//! ny)?`, checked by [`validate_material`] for G, nu, mu), per patch compute the creepage with
//! [`creepage`] from the rigid-body velocities at the contact point, call `forces`, and
//! rotate the result from the contact frame back to the track frame; take the iteration
//! matrix's creep part from [`linear_creep_coefficients`].
#![deny(missing_docs)]

use nalgebra::Vector3;
use std::f64::consts::PI;
use std::fmt;
use std::sync::Arc;

/// Kalker's creepages in the contact frame (dimensionless, spin in 1/m).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Creepage {
    /// Longitudinal creepage xi_x: relative slip velocity along t_x over V, dimensionless.
    pub longitudinal: f64,
    /// Lateral creepage xi_y: relative slip velocity along t_y over V, dimensionless.
    pub lateral: f64,
    /// Spin creepage phi: relative angular velocity about the contact normal over V, 1/m.
    pub spin: f64,
}

/// Tangential contact force and spin moment the rail exerts on the wheel, contact frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CreepForce {
    /// Force along t_x (rolling direction), N.
    pub longitudinal: f64,
    /// Force along t_y, N.
    pub lateral: f64,
    /// Moment about the contact normal n, through the patch centre, N m.
    pub spin_moment: f64,
}

impl CreepForce {
    /// The force (N) and moment (N m) in the track frame, from the contact frame unit
    /// vectors (track frame): F = F_x t_x + F_y t_y, M = M_z n.
    pub fn to_track(
        &self,
        longitudinal: &Vector3<f64>,
        lateral: &Vector3<f64>,
        normal: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        (
            longitudinal * self.longitudinal + lateral * self.lateral,
            normal * self.spin_moment,
        )
    }
}

/// Kalker's linear-theory creep coefficients (dimensionless), Kalker (1990) Table E.3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KalkerCoefficients {
    /// C11: longitudinal force per longitudinal creepage.
    pub c11: f64,
    /// C22: lateral force per lateral creepage.
    pub c22: f64,
    /// C23: lateral force per spin (and spin moment per lateral creepage).
    pub c23: f64,
    /// C33: spin moment per spin.
    pub c33: f64,
}

/// Errors of the creep module; each carries the offending values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CreepError {
    /// FASTSIM grid with too few or too many cells per direction.
    InvalidGrid {
        /// Cells along the rolling direction requested.
        nx: usize,
        /// Strips across the rolling direction requested.
        ny: usize,
    },
    /// Reference speed for the creepages is not a positive finite number, m/s.
    InvalidReferenceSpeed {
        /// The speed given, m/s.
        speed: f64,
    },
    /// Material or friction data out of range.
    InvalidMaterial {
        /// Shear modulus given, Pa (must be > 0 and finite).
        shear_modulus: f64,
        /// Poisson's ratio given (must be in [0, 0.5]).
        poisson_ratio: f64,
        /// Friction coefficient given (must be >= 0 and finite).
        mu: f64,
    },
}

impl fmt::Display for CreepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            CreepError::InvalidGrid { nx, ny } => write!(
                f,
                "FASTSIM grid {nx} x {ny} is invalid: cells along and across the rolling \
                 direction must each be in {MIN_GRID}..={MAX_GRID}"
            ),
            CreepError::InvalidReferenceSpeed { speed } => write!(
                f,
                "reference speed {speed} m/s for the creepages must be positive and finite"
            ),
            CreepError::InvalidMaterial {
                shear_modulus,
                poisson_ratio,
                mu,
            } => write!(
                f,
                "creep material data invalid: shear modulus {shear_modulus} Pa (must be > 0), \
                 Poisson ratio {poisson_ratio} (must be in [0, 0.5]), friction coefficient \
                 {mu} (must be >= 0)"
            ),
        }
    }
}

impl std::error::Error for CreepError {}

/// Checks the material and friction data once, at initialisation; [`CreepSolver::forces`]
/// clamps rather than fails in the hot path.
pub fn validate_material(
    shear_modulus: f64,
    poisson_ratio: f64,
    mu: f64,
) -> Result<(), CreepError> {
    let ok = shear_modulus.is_finite()
        && shear_modulus > 0.0
        && (0.0..=0.5).contains(&poisson_ratio)
        && mu.is_finite()
        && mu >= 0.0;
    if ok {
        Ok(())
    } else {
        Err(CreepError::InvalidMaterial {
            shear_modulus,
            poisson_ratio,
            mu,
        })
    }
}

// ---------------------------------------------------------------------------------------
// Creepages from the exact relative velocity
// ---------------------------------------------------------------------------------------

/// Kalker's creepages from the exact relative motion at the contact point.
///
/// * `wheel_velocity`, `rail_velocity`: velocity of the wheel material and of the rail
///   material at the contact point, track frame, m/s (rigid-body velocity v + omega x r of
///   each body evaluated at the contact point, so no linearisation enters);
/// * `normal`, `longitudinal`, `lateral`: the contact frame unit vectors, track frame;
/// * `relative_angular_velocity`: omega_wheel - omega_rail, track frame, rad/s;
/// * `reference_speed`: V, m/s (the rolling speed; the wagon's `speed`).
///
/// ```text
///   xi_x = (v_w - v_r) . t_x / V,   xi_y = (v_w - v_r) . t_y / V,   phi = (w_w - w_r) . n / V
/// ```
pub fn creepage(
    wheel_velocity: &Vector3<f64>,
    rail_velocity: &Vector3<f64>,
    normal: &Vector3<f64>,
    longitudinal: &Vector3<f64>,
    lateral: &Vector3<f64>,
    relative_angular_velocity: &Vector3<f64>,
    reference_speed: f64,
) -> Result<Creepage, CreepError> {
    if !(reference_speed.is_finite() && reference_speed > 0.0) {
        return Err(CreepError::InvalidReferenceSpeed {
            speed: reference_speed,
        });
    }
    let slip = wheel_velocity - rail_velocity;
    let inv_v = 1.0 / reference_speed;
    Ok(Creepage {
        longitudinal: slip.dot(longitudinal) * inv_v,
        lateral: slip.dot(lateral) * inv_v,
        spin: relative_angular_velocity.dot(normal) * inv_v,
    })
}

// ---------------------------------------------------------------------------------------
// Kalker's coefficients
// ---------------------------------------------------------------------------------------

/// Number of nodes of each half of Table E.3 (g = 0.1, 0.2, ..., 1.0).
const KALKER_NODES: usize = 10;

/// One coefficient of Table E.3: `[node][nu]` with nu = 0, 0.25, 0.5.
type KalkerColumn = [[f64; 3]; KALKER_NODES];

// Kalker (1990) "Three-dimensional elastic bodies in rolling contact", Table E.3.
// First half: a/b = g = 0.1 .. 1.0 (patch short in the rolling direction).
// C11, C22, C23 agree digit for digit with the table in the CONTACT program
// (eve70a/CONTACT, src/m_hertz.f90, routine linrol). CONTACT does not tabulate C33; its
// column is from a public MATLAB-exported copy of the whole table (Table_Kalker.c) whose
// C11, C22, C23 columns agree with CONTACT's digit for digit.
const C11_A_LE_B: KalkerColumn = [
    [2.51, 3.31, 4.85],
    [2.59, 3.37, 4.81],
    [2.68, 3.44, 4.80],
    [2.78, 3.53, 4.82],
    [2.88, 3.62, 4.83],
    [2.98, 3.72, 4.91],
    [3.09, 3.81, 4.97],
    [3.19, 3.91, 5.05],
    [3.29, 4.01, 5.12],
    [3.40, 4.12, 5.20],
];
// 3.14 below is Kalker's tabulated C22 (a/b = 0.5, nu = 0.5 and a/b = 0.6, nu = 0.25), not pi.
#[allow(clippy::approx_constant)]
const C22_A_LE_B: KalkerColumn = [
    [2.51, 2.52, 2.53],
    [2.59, 2.63, 2.66],
    [2.68, 2.75, 2.81],
    [2.78, 2.88, 2.98],
    [2.88, 3.01, 3.14],
    [2.98, 3.14, 3.31],
    [3.09, 3.28, 3.48],
    [3.19, 3.41, 3.65],
    [3.29, 3.54, 3.82],
    [3.40, 3.67, 3.98],
];
const C23_A_LE_B: KalkerColumn = [
    [0.334, 0.473, 0.731],
    [0.483, 0.603, 0.809],
    [0.607, 0.715, 0.889],
    [0.720, 0.823, 0.977],
    [0.827, 0.929, 1.07],
    [0.930, 1.03, 1.18],
    [1.03, 1.14, 1.29],
    [1.13, 1.25, 1.40],
    [1.23, 1.36, 1.51],
    [1.33, 1.47, 1.63],
];
const C33_A_LE_B: KalkerColumn = [
    [6.42, 8.28, 11.7],
    [3.46, 4.27, 5.66],
    [2.49, 2.96, 3.72],
    [2.02, 2.32, 2.77],
    [1.74, 1.93, 2.22],
    [1.56, 1.68, 1.86],
    [1.43, 1.50, 1.60],
    [1.34, 1.37, 1.42],
    [1.27, 1.27, 1.27],
    [1.21, 1.19, 1.16],
];
// Second half: b/a = g = 0.1 .. 1.0 (patch long in the rolling direction).
const C11_A_GT_B: KalkerColumn = [
    [10.7, 11.7, 12.9],
    [6.96, 7.78, 8.82],
    [5.57, 6.34, 7.34],
    [4.84, 5.57, 6.57],
    [4.37, 5.10, 6.11],
    [4.06, 4.78, 5.80],
    [3.82, 4.54, 5.58],
    [3.65, 4.36, 5.42],
    [3.51, 4.22, 5.30],
    [3.40, 4.12, 5.20],
];
const C22_A_GT_B: KalkerColumn = [
    [10.7, 12.8, 16.0],
    [6.96, 8.14, 9.79],
    [5.57, 6.40, 7.51],
    [4.84, 5.48, 6.31],
    [4.37, 4.90, 5.56],
    [4.06, 4.50, 5.04],
    [3.82, 4.21, 4.67],
    [3.65, 3.99, 4.39],
    [3.51, 3.81, 4.16],
    [3.40, 3.67, 3.98],
];
const C23_A_GT_B: KalkerColumn = [
    [12.2, 14.6, 18.0],
    [5.72, 6.63, 7.89],
    [3.79, 4.32, 5.01],
    [2.88, 3.24, 3.70],
    [2.35, 2.62, 2.96],
    [2.01, 2.23, 2.50],
    [1.76, 1.95, 2.18],
    [1.58, 1.75, 1.94],
    [1.44, 1.59, 1.77],
    [1.33, 1.47, 1.63],
];
const C33_A_GT_B: KalkerColumn = [
    [0.795, 0.526, 0.228],
    [0.828, 0.601, 0.341],
    [0.868, 0.674, 0.446],
    [0.912, 0.747, 0.549],
    [0.958, 0.819, 0.650],
    [1.01, 0.892, 0.751],
    [1.05, 0.965, 0.852],
    [1.10, 1.04, 0.954],
    [1.16, 1.11, 1.06],
    [1.21, 1.19, 1.16],
];

/// Smallest tabulated ellipticity g = min(a/b, b/a); beyond it the table end is held.
pub const KALKER_TABLE_MIN_RATIO: f64 = 0.1;

/// Kalker's coefficients C11, C22, C23, C33 for the semi-axis ratio a/b (a along the
/// rolling direction) and Poisson's ratio.
///
/// Interpolation: linear in g = a/b (for a <= b) or g = b/a (for a > b) between the nodes
/// g = 0.1, 0.2, ..., 1 of Table E.3; in nu, the quadratic through nu = 0, 0.25, 0.5 applied
/// to 1/C (C grows roughly like 1/(1-nu), so its reciprocal is the smoother function; this is
/// also how CONTACT interpolates).  Both reproduce the table exactly at its nodes.
///
/// Out of range: a/b outside [0.1, 10] is held at the table end, nu is clamped to [0, 0.5],
/// a non-finite or non-positive a/b is taken as 1 (circular patch).  These never occur for a
/// Hertz patch of wheel on rail (a/b stays within about 0.2..5); [`validate_material`] is the
/// place to reject a bad nu at initialisation.
pub fn kalker_coefficients(a_over_b: f64, poisson_ratio: f64) -> KalkerCoefficients {
    let ratio = if a_over_b.is_finite() && a_over_b > 0.0 {
        a_over_b
    } else {
        1.0
    };
    let nu = if poisson_ratio.is_nan() {
        0.25
    } else {
        poisson_ratio.clamp(0.0, 0.5)
    };
    let (g, tables) = if ratio <= 1.0 {
        (ratio, [&C11_A_LE_B, &C22_A_LE_B, &C23_A_LE_B, &C33_A_LE_B])
    } else {
        (
            1.0 / ratio,
            [&C11_A_GT_B, &C22_A_GT_B, &C23_A_GT_B, &C33_A_GT_B],
        )
    };
    // Node position: g = 0.1 (index 0) .. 1.0 (index 9).
    let s = ((g.clamp(KALKER_TABLE_MIN_RATIO, 1.0) - 0.1) * 10.0).clamp(0.0, 9.0);
    let lo = (s.floor() as usize).min(KALKER_NODES - 2);
    let w = s - lo as f64;
    // Lagrange weights of the quadratic in nu through 0, 0.25, 0.5.
    let l0 = (nu - 0.25) * (nu - 0.5) / ((0.0 - 0.25) * (0.0 - 0.5));
    let l1 = (nu - 0.0) * (nu - 0.5) / ((0.25 - 0.0) * (0.25 - 0.5));
    let l2 = (nu - 0.0) * (nu - 0.25) / ((0.5 - 0.0) * (0.5 - 0.25));
    let mut c = [0.0; 4];
    for (k, table) in tables.iter().enumerate() {
        let mut inv = 0.0;
        for (inu, l) in [l0, l1, l2].into_iter().enumerate() {
            let value = (1.0 - w) * table[lo][inu] + w * table[lo + 1][inu];
            inv += l / value;
        }
        c[k] = 1.0 / inv;
    }
    KalkerCoefficients {
        c11: c[0],
        c22: c[1],
        c23: c[2],
        c33: c[3],
    }
}

// ---------------------------------------------------------------------------------------
// Linear creep coefficients: the tangent for the implicit integrator
// ---------------------------------------------------------------------------------------

/// Kalker's linear creep stiffnesses of one patch (c = sqrt(ab)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CreepStiffness {
    /// f11 = G c^2 C11, N: -dF_x/d(xi_x) at zero creepage.
    pub f11: f64,
    /// f22 = G c^2 C22, N: -dF_y/d(xi_y).
    pub f22: f64,
    /// f23 = G c^3 C23, N m: -dF_y/d(phi) = dM_z/d(xi_y).
    pub f23: f64,
    /// f33 = G c^4 C33, N m^2: -dM_z/d(phi).
    pub f33: f64,
}

impl CreepStiffness {
    /// The Jacobian d(F_x, F_y, M_z)/d(xi_x, xi_y, phi) at zero creepage, row-major.
    pub fn jacobian(&self) -> [[f64; 3]; 3] {
        [
            [-self.f11, 0.0, 0.0],
            [0.0, -self.f22, -self.f23],
            [0.0, self.f23, -self.f33],
        ]
    }
}

/// Linear creep stiffnesses (d force / d creepage at zero creepage) of a patch with
/// semi-axes `a` (rolling direction) and `b`, m, shear modulus G, Pa, Poisson's ratio.
/// Zero for an empty patch.
pub fn linear_creep_coefficients(
    a: f64,
    b: f64,
    shear_modulus: f64,
    poisson_ratio: f64,
) -> CreepStiffness {
    if !(a > 0.0 && b > 0.0 && a.is_finite() && b.is_finite()) {
        return CreepStiffness {
            f11: 0.0,
            f22: 0.0,
            f23: 0.0,
            f33: 0.0,
        };
    }
    let k = kalker_coefficients(a / b, poisson_ratio);
    let c2 = a * b;
    let c = c2.sqrt();
    let g = shear_modulus;
    CreepStiffness {
        f11: g * c2 * k.c11,
        f22: g * c2 * k.c22,
        f23: g * c2 * c * k.c23,
        f33: g * c2 * c2 * k.c33,
    }
}

// ---------------------------------------------------------------------------------------
// The creep force models
// ---------------------------------------------------------------------------------------

/// Which tangential contact model [`CreepSolver::forces`] uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CreepModel {
    /// Kalker's simplified theory by FASTSIM (Kalker 1982), three flexibilities, with spin.
    /// The reference model of the paper ("Kalker's nonlinear theory").
    Fastsim,
    /// Polach's method (Polach 1999/2000, "A fast wheel-rail forces calculation computer
    /// code", VSD 33 suppl.) with its spin term, on Kalker's coefficients. About 6 times
    /// faster than FASTSIM at the default grid; close to FASTSIM without spin, but far from
    /// it under large spin combined with lateral creepage (docs/creep.md). The spin moment is
    /// Kalker's linear one scaled by Polach's saturation.
    Polach,
    /// FASTSIM with its full-adhesion case in closed form: where no cell of the grid slips,
    /// FASTSIM's force is linear in the creepages, and the grid's constants (tabulated once
    /// per solver, see [`FastsimTable`]) give it, and the test that no cell slips, without
    /// the march: the same force as [`CreepModel::Fastsim`] to round-off, everywhere. As soon
    /// as a cell slips, FASTSIM itself runs. (Until session 9 this model interpolated a
    /// table of FASTSIM results; that missed the reference's maxima by up to 26 %, measured
    /// in docs/performance.md.)
    FastsimTable,
}

/// Smallest FASTSIM cell count per direction.
pub const MIN_GRID: usize = 2;
/// Largest FASTSIM cell count per direction (keeps a call bounded in time).
pub const MAX_GRID: usize = 400;
/// Default FASTSIM cells along the rolling direction (per strip); see docs/creep.md for the
/// accuracy-versus-cost measurement that chose it.
pub const DEFAULT_NX: usize = 10;
/// Default FASTSIM strips across the rolling direction.
pub const DEFAULT_NY: usize = 10;

/// Tangential contact solver: the model and FASTSIM's grid. Built once; `forces` does not
/// allocate.
/// Cheap to clone: the table, if any, is shared and immutable.
#[derive(Debug, Clone)]
pub struct CreepSolver {
    model: CreepModel,
    nx: usize,
    ny: usize,
    /// Sum over the grid of the normalised parabolic pressure (1 - u^2 - v^2) du dv on the
    /// unit disc (pi/2 in the limit); dividing by it makes the discrete pressure integrate
    /// to N exactly, so |F| <= mu N holds exactly on any grid.
    pressure_sum: f64,
    /// The grid constants of [`CreepModel::FastsimTable`]'s closed-form full-adhesion case.
    table: Option<Arc<FastsimTable>>,
}

impl Default for CreepSolver {
    fn default() -> Self {
        // DEFAULT_NX, DEFAULT_NY are inside the valid range, so this cannot fail.
        match CreepSolver::new(CreepModel::Fastsim, DEFAULT_NX, DEFAULT_NY) {
            Ok(s) => s,
            Err(_) => CreepSolver {
                model: CreepModel::Fastsim,
                nx: DEFAULT_NX,
                ny: DEFAULT_NY,
                pressure_sum: PI / 2.0,
                table: None,
            },
        }
    }
}

impl CreepSolver {
    /// A solver for `model` with FASTSIM grid `nx` cells along the rolling direction in each
    /// of `ny` strips across it (both in `MIN_GRID..=MAX_GRID`; the grid is ignored by
    /// [`CreepModel::Polach`] but still checked).
    pub fn new(model: CreepModel, nx: usize, ny: usize) -> Result<CreepSolver, CreepError> {
        if !(MIN_GRID..=MAX_GRID).contains(&nx) || !(MIN_GRID..=MAX_GRID).contains(&ny) {
            return Err(CreepError::InvalidGrid { nx, ny });
        }
        let dv = 2.0 / ny as f64;
        let mut sum = 0.0;
        for j in 0..ny {
            let v = -1.0 + (j as f64 + 0.5) * dv;
            let half = (1.0 - v * v).sqrt();
            let du = 2.0 * half / nx as f64;
            for i in 0..nx {
                let u = half - (i as f64 + 0.5) * du;
                sum += (1.0 - u * u - v * v) * du * dv;
            }
        }
        let mut solver = CreepSolver {
            model,
            nx,
            ny,
            pressure_sum: sum,
            table: None,
        };
        if model == CreepModel::FastsimTable {
            solver.table = Some(Arc::new(FastsimTable::build(&solver)));
        }
        Ok(solver)
    }

    /// The model in use.
    pub fn model(&self) -> CreepModel {
        self.model
    }

    /// FASTSIM grid (cells along, strips across the rolling direction).
    pub fn grid(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    /// Tangential force and spin moment on the wheel for one elliptic patch.
    ///
    /// `a`, `b`: Hertz semi-axes along and across the rolling direction, m; `shear_modulus`
    /// G, Pa; `poisson_ratio`; `mu` friction coefficient; `normal_force` N, N; `creepage`
    /// in the contact frame. An empty patch (N <= 0, a or b <= 0, or any of them not finite)
    /// or mu <= 0 gives zero force, never NaN. |F| <= mu N always.
    #[allow(clippy::too_many_arguments)]
    pub fn forces(
        &self,
        a: f64,
        b: f64,
        shear_modulus: f64,
        poisson_ratio: f64,
        mu: f64,
        normal_force: f64,
        creepage: &Creepage,
    ) -> CreepForce {
        if !patch_is_loaded(a, b, shear_modulus, mu, normal_force, creepage) {
            return CreepForce::default();
        }
        let k = kalker_coefficients(a / b, poisson_ratio);
        match self.model {
            CreepModel::Fastsim => {
                self.fastsim(a, b, shear_modulus, &k, mu, normal_force, creepage)
            }
            CreepModel::Polach => polach(a, b, shear_modulus, &k, mu, normal_force, creepage),
            // FASTSIM's full-adhesion case in closed form (exactly FASTSIM's force, to
            // round-off), FASTSIM itself as soon as a cell slips (docs/performance.md,
            // session 9).
            CreepModel::FastsimTable => self
                .table
                .as_ref()
                .and_then(|t| t.forces(a, b, shear_modulus, &k, mu, normal_force, creepage))
                .unwrap_or_else(|| {
                    self.fastsim(a, b, shear_modulus, &k, mu, normal_force, creepage)
                }),
        }
    }

    /// Whether [`CreepModel::FastsimTable`] serves this patch in closed form (no cell of the
    /// grid slips: FASTSIM's full-adhesion case); false for the other models and for an empty
    /// patch. For benchmarks and diagnostics (examples/creep_range.rs counts the share).
    #[allow(clippy::too_many_arguments)]
    pub fn in_full_adhesion(
        &self,
        a: f64,
        b: f64,
        shear_modulus: f64,
        poisson_ratio: f64,
        mu: f64,
        normal_force: f64,
        creepage: &Creepage,
    ) -> bool {
        match self.table.as_ref() {
            Some(t) if patch_is_loaded(a, b, shear_modulus, mu, normal_force, creepage) => {
                let k = kalker_coefficients(a / b, poisson_ratio);
                t.forces(a, b, shear_modulus, &k, mu, normal_force, creepage)
                    .is_some()
            }
            _ => false,
        }
    }

    /// FASTSIM, Kalker's algorithm for the simplified theory.
    ///
    /// ```text
    ///   flexibilities (so that small creepage gives the linear theory exactly):
    ///     L1 = 8a / (3 G C11),  L2 = 8a / (3 G C22),  L3 = pi a sqrt(a/b) / (4 G C23)
    ///   rigid slip of the wheel over the rail at (x, y), per unit rolled distance:
    ///     w_x = xi_x - phi y,   w_y = xi_y + phi x
    ///   traction bound (parabolic pressure of the simplified theory):
    ///     g(x, y) = mu p_z,  p_z = 2N/(pi a b) (1 - x^2/a^2 - y^2/b^2)
    ///   material enters at the leading edge x = a(y) = a sqrt(1 - y^2/b^2) unloaded and
    ///   moves to x = -a(y); on each step dx of the strip
    ///     p_H = p(x + dx) - (w_x / L1, w_y / L2 with phi parts / L3) dx
    ///     p   = p_H                   if |p_H| <= g   (adhesion)
    ///     p   = g p_H / |p_H|         otherwise       (slip)
    ///   F = sum p dA,  M_z = sum (x p_y - y p_x) dA
    /// ```
    /// Tractions sit at cell centres; the increment between centres integrates the linear
    /// rigid slip exactly (midpoint of the step), so a fully adhering strip gives the exact
    /// linear-theory integral; the strips are midpoint-sampled in y.
    #[allow(clippy::too_many_arguments)]
    fn fastsim(
        &self,
        a: f64,
        b: f64,
        shear_modulus: f64,
        k: &KalkerCoefficients,
        mu: f64,
        normal_force: f64,
        creepage: &Creepage,
    ) -> CreepForce {
        let g = shear_modulus;
        let inv_l1 = 3.0 * g * k.c11 / (8.0 * a);
        let inv_l2 = 3.0 * g * k.c22 / (8.0 * a);
        let inv_l3 = 4.0 * g * k.c23 / (PI * a * (a / b).sqrt());
        let xi = creepage.longitudinal;
        let eta = creepage.lateral;
        let phi = creepage.spin;
        // Traction bound at normalised radius^2 r2: mu p_z = bound_scale (1 - r2), scaled so
        // the discrete pressure integrates to N exactly on this grid.
        let bound_scale = mu * normal_force / (a * b * self.pressure_sum);
        let inv_a2 = 1.0 / (a * a);
        let dy = 2.0 * b / self.ny as f64;
        let (mut fx, mut fy, mut mz) = (0.0, 0.0, 0.0);
        // Strips j and ny-1-j are mirror images (y -> -y): same half-length, cells and
        // traction bound. Marching them together shares that work and gives the CPU two
        // independent dependency chains (the traction recursion is serial along a strip).
        let pairs = self.ny / 2;
        // With vectors wider than the baseline's (AVX2), blocks of `PAIR_LANES` pairs side
        // by side (`fastsim_pairs`: each pair's operations in their order, so the same
        // bits; their sums added here in the order of j); the rest one pair at a time.
        let mut first = 0;
        if crate::simd::wide() {
            let grid = PairGrid {
                a,
                b,
                dy,
                nx: self.nx,
                sx: xi * inv_l1,
                phi,
                inv_l3,
                sy: eta * inv_l2,
                sphi: phi * inv_l3,
                bound_scale,
                inv_a2,
            };
            while first + PAIR_LANES <= pairs {
                let [sfx, sfy, smz, da] = crate::simd::dispatch(
                    #[inline(always)]
                    || fastsim_pairs(&grid, first),
                );
                for l in 0..PAIR_LANES {
                    fx += sfx[l] * da[l];
                    fy += sfy[l] * da[l];
                    mz += smz[l] * da[l];
                }
                first += PAIR_LANES;
            }
        }
        for j in first..pairs {
            let y = -b + (j as f64 + 0.5) * dy; // < 0; its mirror strip is at -y
            let v2 = (y / b) * (y / b);
            let half = a * (1.0 - v2).max(0.0).sqrt();
            let dx = 2.0 * half / self.nx as f64;
            // Rigid-slip terms constant along the strips, already divided by flexibilities.
            let sx_lo = xi * inv_l1 - phi * y * inv_l3;
            let sx_hi = xi * inv_l1 + phi * y * inv_l3;
            let sy = eta * inv_l2;
            let sphi = phi * inv_l3;
            let (mut px_lo, mut py_lo, mut px_hi, mut py_hi) = (0.0, 0.0, 0.0, 0.0);
            let (mut sfx, mut sfy, mut smz) = (0.0, 0.0, 0.0);
            let mut x_prev = half;
            // The cell index as a float, counted (exact: a small integer; the unsigned
            // conversion of i took several instructions per cell).
            let mut fi = 0.0f64;
            for _ in 0..self.nx {
                let x = half - (fi + 0.5) * dx;
                fi += 1.0;
                let step = x_prev - x;
                let dwy = (sy + sphi * 0.5 * (x_prev + x)) * step;
                px_lo -= sx_lo * step;
                py_lo -= dwy;
                px_hi -= sx_hi * step;
                py_hi -= dwy;
                let bound = bound_scale * (1.0 - v2 - x * x * inv_a2);
                let bound2 = bound * bound;
                let mag2_lo = px_lo * px_lo + py_lo * py_lo;
                if mag2_lo > bound2 {
                    // Slip: traction at the bound, along the would-be traction.
                    let scale = bound.max(0.0) / mag2_lo.sqrt();
                    px_lo *= scale;
                    py_lo *= scale;
                }
                let mag2_hi = px_hi * px_hi + py_hi * py_hi;
                if mag2_hi > bound2 {
                    let scale = bound.max(0.0) / mag2_hi.sqrt();
                    px_hi *= scale;
                    py_hi *= scale;
                }
                sfx += px_lo + px_hi;
                sfy += py_lo + py_hi;
                // x p_y - y p_x for the strip at y and for its mirror at -y.
                smz += x * (py_lo + py_hi) - y * (px_lo - px_hi);
                x_prev = x;
            }
            let da = dx * dy;
            fx += sfx * da;
            fy += sfy * da;
            mz += smz * da;
        }
        if self.ny % 2 == 1 {
            // The middle strip, y = 0, alone.
            let half = a;
            let dx = 2.0 * half / self.nx as f64;
            let sx = xi * inv_l1;
            let sy = eta * inv_l2;
            let sphi = phi * inv_l3;
            let (mut px, mut py) = (0.0, 0.0);
            let (mut sfx, mut sfy, mut smz) = (0.0, 0.0, 0.0);
            let mut x_prev = half;
            let mut fi = 0.0f64;
            for _ in 0..self.nx {
                let x = half - (fi + 0.5) * dx;
                fi += 1.0;
                let step = x_prev - x;
                px -= sx * step;
                py -= (sy + sphi * 0.5 * (x_prev + x)) * step;
                let bound = bound_scale * (1.0 - x * x * inv_a2);
                let mag2 = px * px + py * py;
                if mag2 > bound * bound {
                    let scale = bound.max(0.0) / mag2.sqrt();
                    px *= scale;
                    py *= scale;
                }
                sfx += px;
                sfy += py;
                smz += x * py;
                x_prev = x;
            }
            let da = dx * dy;
            fx += sfx * da;
            fy += sfy * da;
            mz += smz * da;
        }
        CreepForce {
            longitudinal: fx,
            lateral: fy,
            spin_moment: mz,
        }
    }
}

/// Strip pairs marched side by side by [`CreepSolver::fastsim`] (one AVX2 vector).
const PAIR_LANES: usize = 4;

/// What the strip pairs of one FASTSIM call share.
struct PairGrid {
    /// Semi-axes, m, and the strip width, m.
    a: f64,
    b: f64,
    dy: f64,
    /// Cells per strip.
    nx: usize,
    /// xi / L1, the spin and 1 / L3, eta / L2 and phi / L3 (`fastsim`'s terms).
    sx: f64,
    phi: f64,
    inv_l3: f64,
    sy: f64,
    sphi: f64,
    /// The traction bound's scale, N/m^2, and 1 / a^2.
    bound_scale: f64,
    inv_a2: f64,
}

/// FASTSIM's strip pairs `j0 .. j0 + PAIR_LANES`, lane by lane: per lane the sums of p_x,
/// p_y and x p_y - y p_x over both strips of the pair, and the cell area dx dy. Each lane
/// runs the operations of `fastsim`'s pair loop in their order; the slip's scale is
/// computed for every lane of a cell where any lane slips and applied where that lane's
/// traction exceeds the bound, so every value has the pair loop's bits.
#[inline(always)]
fn fastsim_pairs(g: &PairGrid, j0: usize) -> [[f64; PAIR_LANES]; 4] {
    const L: usize = PAIR_LANES;
    let (a, b, dy) = (g.a, g.b, g.dy);
    let (mut y, mut v2, mut half, mut dx) = ([0.0f64; L], [0.0; L], [0.0; L], [0.0; L]);
    let (mut sx_lo, mut sx_hi) = ([0.0f64; L], [0.0; L]);
    for l in 0..L {
        y[l] = -b + ((j0 + l) as f64 + 0.5) * dy;
        v2[l] = (y[l] / b) * (y[l] / b);
        half[l] = a * (1.0 - v2[l]).max(0.0).sqrt();
        dx[l] = 2.0 * half[l] / g.nx as f64;
        sx_lo[l] = g.sx - g.phi * y[l] * g.inv_l3;
        sx_hi[l] = g.sx + g.phi * y[l] * g.inv_l3;
    }
    let (sy, sphi) = (g.sy, g.sphi);
    let (mut px_lo, mut py_lo, mut px_hi, mut py_hi) = ([0.0f64; L], [0.0; L], [0.0; L], [0.0; L]);
    let (mut sfx, mut sfy, mut smz) = ([0.0f64; L], [0.0; L], [0.0; L]);
    let (mut x, mut bound, mut bound2) = ([0.0f64; L], [0.0; L], [0.0; L]);
    let (mut mag2_lo, mut mag2_hi) = ([0.0f64; L], [0.0; L]);
    let mut x_prev = half;
    let mut fi = 0.0f64;
    for _ in 0..g.nx {
        let c = fi + 0.5;
        fi += 1.0;
        for l in 0..L {
            x[l] = half[l] - c * dx[l];
            let step = x_prev[l] - x[l];
            let dwy = (sy + sphi * 0.5 * (x_prev[l] + x[l])) * step;
            px_lo[l] -= sx_lo[l] * step;
            py_lo[l] -= dwy;
            px_hi[l] -= sx_hi[l] * step;
            py_hi[l] -= dwy;
            bound[l] = g.bound_scale * (1.0 - v2[l] - x[l] * x[l] * g.inv_a2);
            bound2[l] = bound[l] * bound[l];
            mag2_lo[l] = px_lo[l] * px_lo[l] + py_lo[l] * py_lo[l];
            mag2_hi[l] = px_hi[l] * px_hi[l] + py_hi[l] * py_hi[l];
        }
        let mut any_slip = false;
        for l in 0..L {
            any_slip |= (mag2_lo[l] > bound2[l]) | (mag2_hi[l] > bound2[l]);
        }
        if any_slip {
            for l in 0..L {
                // Slip: traction at the bound, along the would-be traction.
                let limit = bound[l].max(0.0);
                let (scale_lo, scale_hi) = (limit / mag2_lo[l].sqrt(), limit / mag2_hi[l].sqrt());
                if mag2_lo[l] > bound2[l] {
                    px_lo[l] *= scale_lo;
                    py_lo[l] *= scale_lo;
                }
                if mag2_hi[l] > bound2[l] {
                    px_hi[l] *= scale_hi;
                    py_hi[l] *= scale_hi;
                }
            }
        }
        for l in 0..L {
            sfx[l] += px_lo[l] + px_hi[l];
            sfy[l] += py_lo[l] + py_hi[l];
            smz[l] += x[l] * (py_lo[l] + py_hi[l]) - y[l] * (px_lo[l] - px_hi[l]);
        }
        x_prev = x;
    }
    let mut da = [0.0f64; L];
    for l in 0..L {
        da[l] = dx[l] * dy;
    }
    [sfx, sfy, smz, da]
}

/// Whether [`CreepSolver::forces`] has a patch to solve: positive, finite semi-axes, shear
/// modulus, friction coefficient and normal force, and finite creepages (else zero force).
fn patch_is_loaded(
    a: f64,
    b: f64,
    shear_modulus: f64,
    mu: f64,
    normal_force: f64,
    creepage: &Creepage,
) -> bool {
    let positive = |x: f64| x > 0.0 && x.is_finite();
    positive(a)
        && positive(b)
        && positive(normal_force)
        && positive(mu)
        && positive(shear_modulus)
        && creepage.longitudinal.is_finite()
        && creepage.lateral.is_finite()
        && creepage.spin.is_finite()
}

/// Cells of the full-adhesion test side by side (one AVX2 vector of f64).
const ADHESION_LANES: usize = 4;
/// Blocks of [`ADHESION_LANES`] cells checked between two looks at the result (the test stops
/// at the first group with a slipping cell; the cells most likely to slip come first).
const ADHESION_GROUP: usize = 2;

/// One block of cells of the full-adhesion test: ((3/8) d, (4/pi) v d, (4/pi) e, bound^2),
/// each for [`ADHESION_LANES`] cells.
type AdhesionBlock = [[f64; ADHESION_LANES]; 4];

/// Whether every cell of `blocks` adheres under the normalised creepages (|nu_x|, |nu_s| / r,
/// nu_y, nu_s) (see [`FastsimTable`]). Lane-wise IEEE arithmetic and compares only, so the
/// baseline and the AVX2 instance decide alike (tested in
/// `full_adhesion_case_is_fastsim_to_round_off`).
#[inline(always)]
fn cells_adhere(blocks: &[AdhesionBlock], ax: f64, asr: f64, nu_y: f64, nu_s: f64) -> bool {
    for group in blocks.chunks(ADHESION_GROUP) {
        // |p|^2 - bound^2 > 0 exactly when |p|^2 > bound^2 (a difference of finite floats
        // rounds to zero only if they are equal), and the inputs are finite.
        let mut excess = [f64::NEG_INFINITY; ADHESION_LANES];
        for [ad, bvd, de, bound2] in group {
            for l in 0..ADHESION_LANES {
                let px = ad[l] * ax + bvd[l] * asr;
                let py = ad[l] * nu_y + de[l] * nu_s;
                let e = px * px + py * py - bound2[l];
                excess[l] = if e > excess[l] { e } else { excess[l] };
            }
        }
        if excess.iter().any(|&e| e > 0.0) {
            return false;
        }
    }
    true
}

/// FASTSIM's grid constants for the case where no cell slips (`CreepModel::FastsimTable`).
///
/// In the normalised problem (coordinates x' = x/a, v = y/b on the unit disc; normalised
/// creepages nu_x = G c^2 C11 xi_x / (mu N), nu_y = G c^2 C22 xi_y / (mu N), nu_s = G c^3 C23
/// phi / (mu N), c = sqrt(ab), r = a/b; tractions in units of mu N / (ab)), a cell at (x', v)
/// of a strip of half-length h = sqrt(1 - v^2) that FASTSIM has marched from the leading
/// edge without slipping holds the would-be traction (the rigid slip integrated exactly,
/// d = h - x', e = (h^2 - x'^2) / 2, from L1 = L2 = 8a/(3 G C), L3 = pi a sqrt(a/b)/(4 G C23)):
///
/// ```text
///   p_x = -(3/8) nu_x d + (4/pi) (nu_s / r) v d,    p_y = -(3/8) nu_y d - (4/pi) nu_s e
/// ```
///
/// and FASTSIM slips there when |p| exceeds its bound (1 - v^2 - x'^2) / P (P: the grid's
/// pressure sum). If no cell slips, FASTSIM's force is these tractions summed, linear in the
/// creepages with the grid sums S_d = sum d, S_e = sum e, S_xd = sum x' d, S_xe = sum x' e,
/// S_vvd = sum v^2 d (each times the cell area dx' dv):
///
/// ```text
///   F_x / (mu N) = -(3/8) S_d nu_x,      F_y / (mu N) = -(3/8) S_d nu_y - (4/pi) S_e nu_s,
///   M_z / (mu N c) = -sqrt(r) ((3/8) S_xd nu_y + (4/pi) S_xe nu_s) - (4/pi) S_vvd nu_s / r^1.5
/// ```
///
/// (the v-odd sums vanish between mirror strips). That is FASTSIM's own result to round-off,
/// not an approximation of it. The test: over the mirror pair at +-v the larger |p_x| is
/// (3/8) d |nu_x| + (4/pi) v d |nu_s| / r, so a cell of the upper half adheres in both strips
/// iff that squared plus p_y^2 stays within the bound squared.
pub struct FastsimTable {
    /// The cells of the half v >= 0, ordered by how soon they slip under a unit creepage
    /// (trailing cells of the outer strips first), in blocks of [`ADHESION_LANES`]; the last
    /// block padded with cells that never slip (zero traction, infinite bound).
    cells: Vec<AdhesionBlock>,
    /// (3/8) S_d, (4/pi) S_e, (3/8) S_xd, (4/pi) S_xe, (4/pi) S_vvd.
    sums: [f64; 5],
}

impl fmt::Debug for FastsimTable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "FastsimTable {{ {} cells, {} bytes }}",
            self.cells
                .iter()
                .flat_map(|block| block[3])
                .filter(|bound2| bound2.is_finite())
                .count(),
            std::mem::size_of_val(self.cells.as_slice()) + std::mem::size_of_val(&self.sums)
        )
    }
}

impl FastsimTable {
    /// The grid constants of `solver`'s FASTSIM grid (nx ny / 2 cells, built in microseconds).
    fn build(solver: &CreepSolver) -> FastsimTable {
        let (nx, ny) = (solver.nx, solver.ny);
        let k1 = 3.0 / 8.0;
        let k3 = 4.0 / PI;
        let dv = 2.0 / ny as f64;
        let mut cells = Vec::with_capacity(nx * ny.div_ceil(2));
        let mut capacity = Vec::with_capacity(nx * ny.div_ceil(2));
        let mut sums = [0.0; 5];
        for j in 0..ny {
            let v = -1.0 + (j as f64 + 0.5) * dv;
            let half = (1.0 - v * v).max(0.0).sqrt();
            let dx = 2.0 * half / nx as f64;
            for i in 0..nx {
                let x = half - (i as f64 + 0.5) * dx;
                let d = half - x;
                let e = 0.5 * (half * half - x * x);
                let area = dx * dv;
                sums[0] += k1 * d * area;
                sums[1] += k3 * e * area;
                sums[2] += k1 * x * d * area;
                sums[3] += k3 * x * e * area;
                sums[4] += k3 * v * v * d * area;
                if v >= 0.0 {
                    let bound = (1.0 - v * v - x * x) / solver.pressure_sum;
                    cells.push([k1 * d, k3 * v * d, k3 * e, bound * bound]);
                    capacity.push(bound / (k1 * d + k3 * v * d + k3 * e));
                }
            }
        }
        let mut order: Vec<usize> = (0..cells.len()).collect();
        order.sort_by(|&p, &q| capacity[p].total_cmp(&capacity[q]));
        let blocks = order
            .chunks(ADHESION_LANES)
            .map(|chunk| {
                let mut block = [[0.0; ADHESION_LANES]; 4];
                block[3] = [f64::INFINITY; ADHESION_LANES];
                for (l, &i) in chunk.iter().enumerate() {
                    for m in 0..4 {
                        block[m][l] = cells[i][m];
                    }
                }
                block
            })
            .collect();
        FastsimTable {
            cells: blocks,
            sums,
        }
    }

    /// FASTSIM's force if no cell of the grid slips, else `None`; `nu` = (nu_x, nu_y, nu_s),
    /// `ratio` = a/b. Allocates nothing.
    fn adhesion(&self, nu: [f64; 3], ratio: f64) -> Option<[f64; 3]> {
        let [nu_x, nu_y, nu_s] = nu;
        let (ax, asr) = (nu_x.abs(), nu_s.abs() / ratio);
        let cells = &self.cells;
        if !crate::simd::dispatch(
            #[inline(always)]
            || cells_adhere(cells, ax, asr, nu_y, nu_s),
        ) {
            return None;
        }
        let [sd, se, sxd, sxe, svvd] = self.sums;
        let root = ratio.sqrt();
        Some([
            -sd * nu_x,
            -sd * nu_y - se * nu_s,
            -root * (sxd * nu_y + sxe * nu_s) - svvd * nu_s / (ratio * root),
        ])
    }

    /// The force of one patch if no cell slips (see [`FastsimTable`]), else `None`.
    #[allow(clippy::too_many_arguments)]
    fn forces(
        &self,
        a: f64,
        b: f64,
        shear_modulus: f64,
        k: &KalkerCoefficients,
        mu: f64,
        normal_force: f64,
        creepage: &Creepage,
    ) -> Option<CreepForce> {
        let mun = mu * normal_force;
        let c2 = a * b;
        let c = c2.sqrt();
        let scale = shear_modulus * c2 / mun;
        let nu = [
            scale * k.c11 * creepage.longitudinal,
            scale * k.c22 * creepage.lateral,
            scale * c * k.c23 * creepage.spin,
        ];
        // Creepages overflowing the normalisation go to FASTSIM (which handles them).
        if !nu.iter().all(|x| x.is_finite()) {
            return None;
        }
        let [fx, fy, mz] = self.adhesion(nu, a / b)?;
        Some(CreepForce {
            longitudinal: mun * fx,
            lateral: mun * fy,
            spin_moment: mun * c * mz,
        })
    }
}

/// Polach's method with spin (Polach 2000, VSD 33 suppl., pp. 728-739).
///
/// ```text
///   s_yC = xi_y + phi a   if |xi_y + phi a| > |xi_y|,   else xi_y
///   s_C  = sqrt(xi_x^2 + s_yC^2),   s = sqrt(xi_x^2 + xi_y^2)
///   C_J  = sqrt((C11 xi_x/s)^2 + (C22 xi_y/s)^2)          (C22 if s = 0)
///   eps  = pi G a b C_J s_C / (4 mu N)                     gradient of tangential stress
///   F    = 2 mu N / pi (eps / (1 + eps^2) + atan eps)
///   K_S  = 1 + 6.3 (1 - exp(-a/b))
///   eps_M = 8 G b sqrt(ab) C23 |s_yC| / (3 K_S mu N),  delta = (eps_M^2 - 1)/(eps_M^2 + 1)
///   K_M  = eps_M (delta^3/3 - delta^2/2 + 1/6) - sqrt((1 - delta^2)^3) / 3
///   F_x = -F xi_x / s_C,   F_y = -F xi_y / s_C + 9/16 a mu N K_S K_M phi / s_C
/// ```
/// Small creepage gives Kalker's linear F_x, F_y (G c^2 C11 xi_x, G c^2 C22 xi_y,
/// G c^3 C23 phi). |F| <= mu N is enforced by a final scaling (the spin term alone can
/// exceed it slightly at large spin). Polach gives no spin moment: M_z is Kalker's linear
/// moment times F / F_linear (the same saturation as the translational force).
fn polach(
    a: f64,
    b: f64,
    shear_modulus: f64,
    k: &KalkerCoefficients,
    mu: f64,
    normal_force: f64,
    creepage: &Creepage,
) -> CreepForce {
    let g = shear_modulus;
    let xi = creepage.longitudinal;
    let eta = creepage.lateral;
    let phi = creepage.spin;
    let with_spin = eta + phi * a;
    let syc = if with_spin.abs() > eta.abs() {
        with_spin
    } else {
        eta
    };
    let sc = (xi * xi + syc * syc).sqrt();
    if sc == 0.0 {
        return CreepForce::default();
    }
    let s = (xi * xi + eta * eta).sqrt();
    let cj = if s > 0.0 {
        ((k.c11 * xi / s).powi(2) + (k.c22 * eta / s).powi(2)).sqrt()
    } else {
        k.c22
    };
    let mun = mu * normal_force;
    let eps = PI * g * a * b * cj * sc / (4.0 * mun);
    let f = 2.0 * mun / PI * (eps / (1.0 + eps * eps) + eps.atan());
    let ks = 1.0 + 6.3 * (1.0 - (-a / b).exp());
    let eps_m = 8.0 * g * b * (a * b).sqrt() * k.c23 * syc.abs() / (3.0 * ks * mun);
    let e2 = eps_m * eps_m;
    let delta = (e2 - 1.0) / (e2 + 1.0);
    let km = eps_m * (delta.powi(3) / 3.0 - delta * delta / 2.0 + 1.0 / 6.0)
        - (1.0 - delta * delta).max(0.0).powf(1.5) / 3.0;
    let mut fx = -f * xi / sc;
    let mut fy = -f * eta / sc + 9.0 / 16.0 * a * mun * ks * km * phi / sc;
    let total = (fx * fx + fy * fy).sqrt();
    if total > mun {
        let scale = mun / total;
        fx *= scale;
        fy *= scale;
    }
    // Saturation of the translational force: F / (G c^2 C_J s_C), 1 at small creepage.
    let c2 = a * b;
    let c = c2.sqrt();
    let linear = g * c2 * cj * sc;
    let saturation = if linear > 0.0 {
        (f / linear).min(1.0)
    } else {
        1.0
    };
    let mz = saturation * g * c2 * c * (k.c23 * eta - c * k.c33 * phi);
    CreepForce {
        longitudinal: fx,
        lateral: fy,
        spin_moment: mz,
    }
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)]
mod tests {
    use super::*;

    /// Wheel-rail steel: G = E / (2 (1 + nu)) with E = 210 GPa, nu = 0.3 (Table 3 material).
    const G_STEEL: f64 = 210e9 / 2.6;
    const NU: f64 = 0.3;
    const MU: f64 = 0.3;
    const N: f64 = 60e3;
    /// A typical tread patch: a = 6 mm along, b = 5 mm across.
    const A: f64 = 6e-3;
    const B: f64 = 5e-3;

    fn fastsim() -> CreepSolver {
        CreepSolver::default()
    }

    /// The table model, built once for all tests (FASTSIM 20 x 20 underneath).
    fn table() -> CreepSolver {
        static TABLE: std::sync::OnceLock<CreepSolver> = std::sync::OnceLock::new();
        TABLE
            .get_or_init(|| CreepSolver::new(CreepModel::FastsimTable, 20, 20).unwrap())
            .clone()
    }

    fn solver(model: CreepModel) -> CreepSolver {
        match model {
            CreepModel::FastsimTable => table(),
            _ => CreepSolver::new(model, DEFAULT_NX, DEFAULT_NY).unwrap(),
        }
    }

    const MODELS: [CreepModel; 3] = [
        CreepModel::Fastsim,
        CreepModel::Polach,
        CreepModel::FastsimTable,
    ];

    fn rel(x: f64, y: f64) -> f64 {
        (x - y).abs() / y.abs()
    }

    fn cr(xi: f64, eta: f64, phi: f64) -> Creepage {
        Creepage {
            longitudinal: xi,
            lateral: eta,
            spin: phi,
        }
    }

    #[test]
    fn kalker_table_is_reproduced_at_its_nodes() {
        // Expected: Kalker (1990) Table E.3, every node of both halves, nu = 0, 0.25, 0.5.
        let halves = [
            ([&C11_A_LE_B, &C22_A_LE_B, &C23_A_LE_B, &C33_A_LE_B], false),
            ([&C11_A_GT_B, &C22_A_GT_B, &C23_A_GT_B, &C33_A_GT_B], true),
        ];
        for (tables, inverted) in halves {
            for node in 0..KALKER_NODES {
                let g = 0.1 * (node + 1) as f64;
                let a_over_b = if inverted { 1.0 / g } else { g };
                for (inu, nu) in [0.0, 0.25, 0.5].into_iter().enumerate() {
                    let c = kalker_coefficients(a_over_b, nu);
                    let got = [c.c11, c.c22, c.c23, c.c33];
                    for k in 0..4 {
                        let want = tables[k][node][inu];
                        assert!(
                            rel(got[k], want) < 1e-9,
                            "a/b {a_over_b} nu {nu} coefficient {k}: {} vs {want}",
                            got[k]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn kalker_table_approaches_its_asymptotes_for_a_thin_patch() {
        // An independent check of the C33 transcription (one public copy, issue 4): Kalker's
        // closed-form limits for a patch short in the rolling direction, g = a/b -> 0
        // (Kalker 1967, also in Kalker 1990 sect. 3): C11 = pi^2 / (4 (1 - nu)),
        // C22 = pi^2 / 4, C23 = pi sqrt(g) / (3 (1 - nu)) (1 + nu (Lambda / 2 + ln 4 - 5)),
        // C33 = pi^2 / (16 (1 - nu) g), Lambda = ln(16 / g^2). At the table's first node
        // g = 0.1 the tabulated values lie within 3 % (C11, C22), 7 % (C23) and 6 % (C33) of
        // them (measured: C33 +4.0 / +0.7 / -5.2 % at nu = 0 / 0.25 / 0.5), and the
        // differences shrink from g = 0.2 to 0.1 as an asymptote's should.
        let pi2 = std::f64::consts::PI.powi(2);
        let limit = |g: f64, nu: f64| {
            let lambda = (16.0 / (g * g)).ln();
            [
                pi2 / (4.0 * (1.0 - nu)),
                pi2 / 4.0,
                std::f64::consts::PI * g.sqrt() / (3.0 * (1.0 - nu))
                    * (1.0 + nu * (0.5 * lambda + 4f64.ln() - 5.0)),
                pi2 / (16.0 * (1.0 - nu) * g),
            ]
        };
        let deviation = |g: f64, nu: f64| {
            let c = kalker_coefficients(g, nu);
            let got = [c.c11, c.c22, c.c23, c.c33];
            let want = limit(g, nu);
            [0, 1, 2, 3].map(|k| (got[k] / want[k] - 1.0).abs())
        };
        for nu in [0.0, 0.25, 0.5] {
            let near = deviation(0.1, nu);
            let far = deviation(0.2, nu);
            println!(
                "nu {nu}: |table / asymptote - 1| at g = 0.1: {near:.3?}, at g = 0.2: {far:.3?}"
            );
            for (k, bound) in [(0, 0.03), (1, 0.03), (2, 0.07), (3, 0.06)] {
                assert!(near[k] < bound, "nu {nu} C{k}: {near:?}");
            }
            // C33 and C23 converge towards their limits as g falls.
            assert!(
                near[3] < far[3] && near[2] < far[2],
                "nu {nu}: {near:?} vs {far:?}"
            );
        }
    }

    #[test]
    fn kalker_spot_values_from_the_published_table() {
        // Expected: Kalker (1990) Table E.3, typed independently of the constant arrays:
        // circle, nu = 0.25: C11 4.12, C22 3.67, C23 1.47, C33 1.19;
        // b/a = 0.5, nu = 0.5: C11 6.11, C22 5.56, C23 2.96, C33 0.650;
        // a/b = 0.1, nu = 0: C11 2.51, C22 2.51, C23 0.334, C33 6.42;
        // b/a = 0.1, nu = 0: C11 10.7, C22 10.7, C23 12.2, C33 0.795;
        // circle, nu = 0: C33 1.21.
        let cases = [
            (1.0, 0.25, [4.12, 3.67, 1.47, 1.19]),
            (10.0, 0.0, [10.7, 10.7, 12.2, 0.795]),
            (1.0, 0.0, [3.40, 3.40, 1.33, 1.21]),
            (2.0, 0.5, [6.11, 5.56, 2.96, 0.650]),
            (0.1, 0.0, [2.51, 2.51, 0.334, 6.42]),
        ];
        for (ab, nu, want) in cases {
            let c = kalker_coefficients(ab, nu);
            let got = [c.c11, c.c22, c.c23, c.c33];
            for k in 0..4 {
                assert!(
                    rel(got[k], want[k]) < 1e-9,
                    "{ab} {nu} {k}: {} vs {}",
                    got[k],
                    want[k]
                );
            }
        }
        // Property of the elastic solution: at nu = 0 longitudinal and lateral are the same
        // problem, so C11 = C22 at every a/b (Kalker 1990, Table E.3 columns).
        for i in 1..=40 {
            let ab = 0.1 * 1.1f64.powi(i);
            let c = kalker_coefficients(ab, 0.0);
            assert!(rel(c.c11, c.c22) < 1e-12, "a/b {ab}");
        }
    }

    #[test]
    fn kalker_interpolation_is_continuous_and_bounded_between_nodes() {
        // Between two nodes the linear interpolant lies between the node values (Table E.3
        // is monotone in a/b for C11, C22, C23); at a/b = 1 both halves meet.
        let lo = kalker_coefficients(0.5, NU);
        let mid = kalker_coefficients(0.55, NU);
        let hi = kalker_coefficients(0.6, NU);
        assert!(lo.c11 < mid.c11 && mid.c11 < hi.c11);
        assert!(lo.c23 < mid.c23 && mid.c23 < hi.c23);
        let below = kalker_coefficients(1.0 - 1e-9, NU);
        let above = kalker_coefficients(1.0 + 1e-9, NU);
        assert!(rel(below.c11, above.c11) < 1e-6 && rel(below.c33, above.c33) < 1e-6);
        // Nu between nodes: C11 at nu = 0.3 lies between the 0.25 and 0.5 values.
        let c25 = kalker_coefficients(0.5, 0.25);
        let c50 = kalker_coefficients(0.5, 0.5);
        let c30 = kalker_coefficients(0.5, 0.3);
        assert!(c25.c11 < c30.c11 && c30.c11 < c50.c11);
        // Bad input is held, never NaN.
        let bad = kalker_coefficients(f64::NAN, f64::NAN);
        assert!(bad.c11.is_finite() && bad.c33.is_finite());
        let far = kalker_coefficients(100.0, 0.25);
        assert_eq!(far, kalker_coefficients(10.0, 0.25));
    }

    #[test]
    fn fastsim_small_creepage_equals_linear_theory() {
        // Expected: Kalker's linear theory, F_x = -G c^2 C11 xi, F_y = -G c^2 C22 eta,
        // F_y = -G c^3 C23 phi (Kalker 1990; docs/ARCHITECTURE.md), within 2%.
        let s = fastsim();
        let lin = linear_creep_coefficients(A, B, G_STEEL, NU);
        // Creepages giving a linear force of 0.1% of mu N: deep in full adhesion.
        let xi = 1e-3 * MU * N / lin.f11;
        let f = s.forces(A, B, G_STEEL, NU, MU, N, &cr(xi, 0.0, 0.0));
        assert!(rel(f.longitudinal, -lin.f11 * xi) < 0.02, "{f:?}");
        assert!(f.lateral.abs() < 1e-9 * f.longitudinal.abs());
        let eta = 1e-3 * MU * N / lin.f22;
        let f = s.forces(A, B, G_STEEL, NU, MU, N, &cr(0.0, eta, 0.0));
        assert!(rel(f.lateral, -lin.f22 * eta) < 0.02, "{f:?}");
        let phi = 1e-3 * MU * N / lin.f23;
        let f = s.forces(A, B, G_STEEL, NU, MU, N, &cr(0.0, 0.0, phi));
        assert!(rel(f.lateral, -lin.f23 * phi) < 0.02, "{f:?}");
        // Also for elongated patches at both ends of the usual range.
        for (a, b) in [(3e-3, 9e-3), (9e-3, 3e-3)] {
            let lin = linear_creep_coefficients(a, b, G_STEEL, NU);
            let xi = 1e-3 * MU * N / lin.f11;
            let f = s.forces(a, b, G_STEEL, NU, MU, N, &cr(xi, 0.0, 0.0));
            assert!(rel(f.longitudinal, -lin.f11 * xi) < 0.02, "{a} {b} {f:?}");
        }
    }

    #[test]
    fn fastsim_pair_lanes_are_the_pair_loop_bit_for_bit() {
        // With AVX2, blocks of four strip pairs are marched side by side (`fastsim_pairs`);
        // held on the baseline, every pair runs the one-pair loop. Both must give the same
        // forces to the last bit: over grids with 0-5 blocks and a remainder (and odd ny,
        // the middle strip), ellipses from 1:5 to 5:1, and creepages from full adhesion
        // through partial slip to full sliding, with spin of both signs.
        use crate::simd::{tests::with_level, Level};
        let mut compared = 0;
        for (nx, ny) in [(10, 10), (10, 16), (7, 9), (20, 20), (12, 41), (3, 2)] {
            let s = CreepSolver::new(CreepModel::Fastsim, nx, ny).unwrap();
            for (a, b) in [(6e-3, 5e-3), (2e-3, 1e-2), (1.1e-2, 2.2e-3)] {
                for k in 0..40 {
                    let t = k as f64 / 39.0;
                    let xi = 3e-3 * (6.0 * t).sin() * 10f64.powf(-3.0 + 3.0 * t);
                    let eta = -2e-3 * (4.0 * t).cos() * 10f64.powf(-2.5 + 2.5 * t);
                    let phi = 2.0 * (t - 0.4) * 10f64.powf(-1.0 + t);
                    let c = cr(xi, eta, phi);
                    let dispatched = s.forces(a, b, G_STEEL, NU, MU, N, &c);
                    let baseline =
                        with_level(Level::Baseline, || s.forces(a, b, G_STEEL, NU, MU, N, &c));
                    assert_eq!(
                        format!("{dispatched:?}"),
                        format!("{baseline:?}"),
                        "{nx}x{ny} {a} {b} {c:?}"
                    );
                    compared += 1;
                }
            }
        }
        assert_eq!(compared, 6 * 3 * 40);
    }

    #[test]
    fn fastsim_large_creepage_saturates_at_mu_n() {
        // Expected: full sliding, |F| -> mu N (Coulomb), along -creepage.
        let s = fastsim();
        let f = s.forces(A, B, G_STEEL, NU, MU, N, &cr(0.1, 0.0, 0.0));
        let mag = f.longitudinal.hypot(f.lateral);
        assert!(
            mag <= MU * N * (1.0 + 1e-12) && mag > 0.999 * MU * N,
            "{mag}"
        );
        assert!(f.longitudinal < 0.0);
        let f = s.forces(A, B, G_STEEL, NU, MU, N, &cr(0.03, -0.04, 0.0));
        let mag = f.longitudinal.hypot(f.lateral);
        assert!(rel(mag, MU * N) < 1e-3);
        // In full sliding FASTSIM's force opposes (xi/L1, eta/L2), i.e. (C11 xi, C22 eta)
        // (Kalker 1982: the slip-zone traction is parallel to the would-be traction); this is
        // within a few degrees (3.2 here) of the creepage direction (0.6, -0.8) as C11 ~ C22.
        let k = kalker_coefficients(A / B, NU);
        let want = (-k.c11 * 0.03).atan2(k.c22 * 0.04);
        let got = f.longitudinal.atan2(f.lateral);
        assert!((got - want).abs() < 1e-3, "{got} vs {want}");
        let creep_dir = (-0.03f64).atan2(0.04);
        assert!(
            (got - creep_dir).abs() < 5f64.to_radians(),
            "{}",
            (got - creep_dir).to_degrees()
        );
    }

    #[test]
    fn creep_force_never_exceeds_mu_n() {
        // Coulomb's bound |F| <= mu N holds for both models over a sweep including spin.
        for model in MODELS {
            let s = solver(model);
            for &(a, b) in &[(6e-3, 5e-3), (2e-3, 10e-3), (10e-3, 2e-3)] {
                for i in -6..=6 {
                    for j in -6..=6 {
                        for k in -4i32..=4 {
                            let c = cr(
                                2e-3 * i as f64,
                                3e-3 * j as f64,
                                0.5 * k as f64 * k.abs() as f64,
                            );
                            let f = s.forces(a, b, G_STEEL, NU, MU, N, &c);
                            let mag = f.longitudinal.hypot(f.lateral);
                            assert!(mag <= MU * N * (1.0 + 1e-12), "{model:?} {c:?} {mag}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn pure_spin_gives_lateral_force_of_linear_theory_sign() {
        // Expected: F_y = -G c^3 C23 phi at small spin (Kalker linear theory): opposite sign
        // to phi; F_x vanishes by the symmetry y -> -y of the patch.
        for model in MODELS {
            let s = solver(model);
            for phi in [0.05, 0.5, 2.0] {
                let f = s.forces(A, B, G_STEEL, NU, MU, N, &cr(0.0, 0.0, phi));
                assert!(f.lateral < 0.0, "{model:?} phi {phi}: {f:?}");
                assert!(
                    f.longitudinal.abs() < 1e-6 * f.lateral.abs(),
                    "{model:?} {f:?}"
                );
                let g = s.forces(A, B, G_STEEL, NU, MU, N, &cr(0.0, 0.0, -phi));
                assert!(g.lateral > 0.0);
            }
        }
        // FASTSIM spin moment opposes the spin (Kalker: M_z = -G c^4 C33 phi, sign).
        let f = fastsim().forces(A, B, G_STEEL, NU, MU, N, &cr(0.0, 0.0, 0.1));
        assert!(f.spin_moment < 0.0);
    }

    #[test]
    fn creep_force_is_odd_in_creepage() {
        // Expected: F(-c) = -F(c) (the patch and the pressure are symmetric about its centre).
        for model in MODELS {
            let s = solver(model);
            for c in [
                cr(1e-3, -2e-3, 0.3),
                cr(-4e-4, 1e-3, -1.2),
                cr(5e-3, 0.0, 0.0),
            ] {
                let f = s.forces(A, B, G_STEEL, NU, MU, N, &c);
                let g = s.forces(
                    A,
                    B,
                    G_STEEL,
                    NU,
                    MU,
                    N,
                    &cr(-c.longitudinal, -c.lateral, -c.spin),
                );
                let scale = MU * N;
                assert!(
                    (f.longitudinal + g.longitudinal).abs() < 1e-9 * scale,
                    "{model:?}"
                );
                assert!((f.lateral + g.lateral).abs() < 1e-9 * scale, "{model:?}");
                assert!(
                    (f.spin_moment + g.spin_moment).abs() < 1e-9 * scale * A,
                    "{model:?}"
                );
            }
        }
    }

    #[test]
    fn fastsim_converges_with_grid_size() {
        // Expected: the discretisation error against a 320 x 320 grid falls as the grid is
        // refined (first order or better), at a creepage half way to saturation with spin.
        let c = cr(1.5e-3, -1.0e-3, 0.4);
        let reference = CreepSolver::new(CreepModel::Fastsim, 320, 320)
            .unwrap()
            .forces(A, B, G_STEEL, NU, MU, N, &c);
        let err = |n: usize| {
            let f = CreepSolver::new(CreepModel::Fastsim, n, n)
                .unwrap()
                .forces(A, B, G_STEEL, NU, MU, N, &c);
            (f.longitudinal - reference.longitudinal).hypot(f.lateral - reference.lateral)
                / (MU * N)
        };
        let e = [err(5), err(10), err(20), err(40), err(80)];
        for w in e.windows(2) {
            assert!(w[1] < w[0], "{e:?}");
        }
        assert!(e[4] < e[0] / 8.0, "{e:?}");
        assert!(e[1] < 0.02, "{e:?}");
    }

    /// The simplified theory's closed form for pure longitudinal creepage, strip by strip:
    /// on a strip of half-length l with parabolic bound mu p0 (1 - t^2), t = x / l, and
    /// adhesion traction (xi / L1)(l - x), slip starts at t_s = k - 1 with
    /// k = xi l / (L1 mu p0), and the strip force per unit width is
    /// mu p0 l f(k), f(k) = k (2 - k)^2 / 2 + (k - 1) - (k - 1)^3 / 3 + 2/3 for k < 2 (4/3
    /// beyond); integrated over y numerically (Simpson, 4000 intervals).
    fn simplified_theory_longitudinal(
        a: f64,
        b: f64,
        g: f64,
        c11: f64,
        mu: f64,
        n: f64,
        xi: f64,
    ) -> f64 {
        let l1 = 8.0 * a / (3.0 * g * c11);
        let f = |k: f64| {
            if k >= 2.0 {
                4.0 / 3.0
            } else {
                k * (2.0 - k).powi(2) / 2.0 + (k - 1.0) - (k - 1.0).powi(3) / 3.0 + 2.0 / 3.0
            }
        };
        let strip = |y: f64| {
            let v2 = (y / b).powi(2);
            let l = a * (1.0 - v2).max(0.0).sqrt();
            let p0 = 2.0 * n / (PI * a * b) * (1.0 - v2);
            if l <= 0.0 || p0 <= 0.0 {
                return 0.0;
            }
            mu * p0 * l * f(xi.abs() * l / (l1 * mu * p0))
        };
        let m = 4000;
        let h = 2.0 * b / m as f64;
        let mut sum = strip(-b) + strip(b);
        for i in 1..m {
            let w = if i % 2 == 1 { 4.0 } else { 2.0 };
            sum += w * strip(-b + i as f64 * h);
        }
        -xi.signum() * sum * h / 3.0
    }

    #[test]
    fn fastsim_follows_the_simplified_theory_closed_form() {
        // Expected: the strip-wise closed form of Kalker's simplified theory above, over the
        // whole creep curve, within 1% of mu N at the default grid.
        let s = fastsim();
        let k = kalker_coefficients(A / B, NU);
        for i in 1..=20 {
            let xi = 2e-4 * i as f64;
            let want = simplified_theory_longitudinal(A, B, G_STEEL, k.c11, MU, N, xi);
            let f = s.forces(A, B, G_STEEL, NU, MU, N, &cr(xi, 0.0, 0.0));
            assert!(
                (f.longitudinal - want).abs() < 0.01 * MU * N,
                "xi {xi}: {} vs {want}",
                f.longitudinal
            );
        }
    }

    #[test]
    fn empty_patch_gives_zero_force_never_nan() {
        // Expected: no contact, no force (N = 0 is the lifted wheel of the derailment study).
        for model in MODELS {
            let s = solver(model);
            let c = cr(1e-3, 1e-3, 0.1);
            for (a, b, n, mu) in [
                (A, B, 0.0, MU),
                (A, B, -5.0, MU),
                (0.0, B, N, MU),
                (A, 0.0, N, MU),
                (f64::NAN, B, N, MU),
                (A, B, f64::INFINITY, MU),
                (A, B, N, 0.0),
            ] {
                let f = s.forces(a, b, G_STEEL, NU, mu, n, &c);
                assert_eq!(f, CreepForce::default(), "{model:?} {a} {b} {n} {mu}");
            }
            let f = s.forces(A, B, G_STEEL, NU, MU, N, &cr(f64::NAN, 0.0, 0.0));
            assert_eq!(f, CreepForce::default());
            let f = s.forces(A, B, G_STEEL, NU, MU, N, &cr(0.0, 0.0, 0.0));
            assert_eq!(
                f.longitudinal.abs() + f.lateral.abs() + f.spin_moment.abs(),
                0.0
            );
        }
    }

    #[test]
    fn polach_small_creepage_equals_linear_theory() {
        // Expected: Kalker's linear theory (as for FASTSIM), within 1%; Polach 2000 is built
        // to reproduce it at small creepage.
        let s = CreepSolver::new(CreepModel::Polach, DEFAULT_NX, DEFAULT_NY).unwrap();
        let lin = linear_creep_coefficients(A, B, G_STEEL, NU);
        let xi = 1e-4 * MU * N / lin.f11;
        let f = s.forces(A, B, G_STEEL, NU, MU, N, &cr(xi, 0.0, 0.0));
        assert!(rel(f.longitudinal, -lin.f11 * xi) < 0.01, "{f:?}");
        let eta = 1e-4 * MU * N / lin.f22;
        let f = s.forces(A, B, G_STEEL, NU, MU, N, &cr(0.0, eta, 0.0));
        assert!(rel(f.lateral, -lin.f22 * eta) < 0.01, "{f:?}");
        assert!(rel(f.spin_moment, lin.f23 * eta) < 0.01, "{f:?}");
        let phi = 1e-4 * MU * N / lin.f23;
        let f = s.forces(A, B, G_STEEL, NU, MU, N, &cr(0.0, 0.0, phi));
        assert!(rel(f.lateral, -lin.f23 * phi) < 0.01, "{f:?}");
        // And saturates at mu N for large creepage.
        let f = s.forces(A, B, G_STEEL, NU, MU, N, &cr(0.1, 0.0, 0.0));
        assert!(rel(-f.longitudinal, MU * N) < 0.01);
    }

    #[test]
    fn full_adhesion_case_is_fastsim_to_round_off() {
        // Expected: where the closed form serves a patch (no cell of the grid slips) it is
        // FASTSIM's own force: the same sums of the same linear tractions, so equal to
        // round-off (1e-12 of mu N allows 1e4 ulps over a hundred cells); where it does not,
        // FASTSIM itself runs (equal to the bit). The sweep straddles the adhesion limit
        // (the first cell slips near |nu| = 0.07, docs/performance.md), on even, odd and
        // non-square grids and elongated patches beyond the old table's a/b range.
        use crate::simd::{tests::with_level, Level};
        let mut served = 0;
        let mut declined = 0;
        for (nx, ny) in [(10, 10), (11, 11), (7, 13), (20, 20)] {
            let table = CreepSolver::new(CreepModel::FastsimTable, nx, ny).unwrap();
            let fastsim = CreepSolver::new(CreepModel::Fastsim, nx, ny).unwrap();
            for (a, b) in [(6e-3, 5e-3), (2e-3, 10e-3), (9e-3, 3.5e-3), (12e-3, 1e-3)] {
                let k = kalker_coefficients(a / b, NU);
                let c = f64::sqrt(a * b);
                let unit = MU * N / (G_STEEL * c * c);
                for i in -4..=4 {
                    for j in -4..=4 {
                        for s in -4..=4 {
                            // Normalised creepages in steps of 0.025 (up to 0.1) per axis.
                            let creep = cr(
                                0.025 * i as f64 * unit / k.c11,
                                0.025 * j as f64 * unit / k.c22,
                                0.025 * s as f64 * unit / (c * k.c23),
                            );
                            let x = table.forces(a, b, G_STEEL, NU, MU, N, &creep);
                            let y = fastsim.forces(a, b, G_STEEL, NU, MU, N, &creep);
                            // The baseline instance of the test decides as the AVX2 one.
                            let z = with_level(Level::Baseline, || {
                                table.forces(a, b, G_STEEL, NU, MU, N, &creep)
                            });
                            assert_eq!(format!("{x:?}"), format!("{z:?}"));
                            if table.in_full_adhesion(a, b, G_STEEL, NU, MU, N, &creep) {
                                served += 1;
                                let e =
                                    (x.longitudinal - y.longitudinal).hypot(x.lateral - y.lateral);
                                assert!(e < 1e-12 * MU * N, "{a} {b} {creep:?}: {x:?} {y:?}");
                                let m = (x.spin_moment - y.spin_moment).abs();
                                assert!(m < 1e-12 * MU * N * c, "{x:?} {y:?}");
                            } else {
                                declined += 1;
                                assert_eq!(format!("{x:?}"), format!("{y:?}"));
                            }
                        }
                    }
                }
            }
        }
        assert!(served > 1000 && declined > 1000, "{served} {declined}");
    }

    #[test]
    fn full_adhesion_case_has_the_linear_limit_and_saturates_through_fastsim() {
        // Expected: at small creepage (0.1 % of mu N) the closed form serves the patch and
        // gives Kalker's linear law F_x = -G c^2 C11 xi, F_y = -G c^2 (C22 eta + c C23 phi)
        // within FASTSIM's calibration error on this grid (1 %: FASTSIM 20 x 20's slope is
        // 1.001-1.005 of the linear theory, docs/creep.md); in full sliding it declines and
        // FASTSIM gives |F| -> mu N (Coulomb).
        let t = table();
        for (a, b) in [(A, B), (3e-3, 9e-3), (9e-3, 3e-3)] {
            let lin = linear_creep_coefficients(a, b, G_STEEL, NU);
            let small = 1e-3 * MU * N;
            for (creep, fx, fy) in [
                (cr(small / lin.f11, 0.0, 0.0), -small, 0.0),
                (cr(0.0, small / lin.f22, 0.0), 0.0, -small),
                (cr(0.0, 0.0, small / lin.f23), 0.0, -small),
            ] {
                assert!(t.in_full_adhesion(a, b, G_STEEL, NU, MU, N, &creep));
                let f = t.forces(a, b, G_STEEL, NU, MU, N, &creep);
                let err = (f.longitudinal - fx).hypot(f.lateral - fy);
                assert!(err < 0.01 * small, "{a} {b} {creep:?}: {f:?}");
            }
            let slide = cr(0.03, -0.04, 0.0);
            assert!(!t.in_full_adhesion(a, b, G_STEEL, NU, MU, N, &slide));
            let f = t.forces(a, b, G_STEEL, NU, MU, N, &slide);
            let mag = f.longitudinal.hypot(f.lateral);
            assert!(
                mag <= MU * N * (1.0 + 1e-12) && mag > 0.999 * MU * N,
                "{mag}"
            );
        }
    }

    #[test]
    fn odd_strip_count_uses_the_middle_strip_correctly() {
        // Expected: with an odd number of strips the middle one (y = 0) is marched alone;
        // the result agrees with the linear theory at small creepage (2%) and with the even
        // neighbours at mid creepage (within their measured discretisation error, 3% mu N).
        let lin = linear_creep_coefficients(A, B, G_STEEL, NU);
        let s11 = CreepSolver::new(CreepModel::Fastsim, 11, 11).unwrap();
        let s12 = CreepSolver::new(CreepModel::Fastsim, 12, 12).unwrap();
        let phi = 1e-3 * MU * N / lin.f23;
        let f = s11.forces(A, B, G_STEEL, NU, MU, N, &cr(0.0, 0.0, phi));
        assert!(rel(f.lateral, -lin.f23 * phi) < 0.02, "{f:?}");
        let c = cr(1e-3, 5e-4, 0.3);
        let f = s11.forces(A, B, G_STEEL, NU, MU, N, &c);
        let g = s12.forces(A, B, G_STEEL, NU, MU, N, &c);
        let e = (f.longitudinal - g.longitudinal).hypot(f.lateral - g.lateral) / (MU * N);
        assert!(e < 0.03, "{e}");
    }

    #[test]
    fn linear_coefficients_jacobian_matches_fastsim_slope() {
        // Expected: the finite-difference slope of FASTSIM at zero creepage equals the
        // Jacobian entries -G c^2 C11, -G c^2 C22, -G c^3 C23 within 2%.
        let s = fastsim();
        let lin = linear_creep_coefficients(A, B, G_STEEL, NU);
        let j = lin.jacobian();
        let h = 1e-7;
        let fx = s.forces(A, B, G_STEEL, NU, MU, N, &cr(h, 0.0, 0.0));
        assert!(rel(fx.longitudinal / h, j[0][0]) < 0.02);
        let fy = s.forces(A, B, G_STEEL, NU, MU, N, &cr(0.0, h, 0.0));
        assert!(rel(fy.lateral / h, j[1][1]) < 0.02);
        let hs = 1e-5;
        let fs = s.forces(A, B, G_STEEL, NU, MU, N, &cr(0.0, 0.0, hs));
        assert!(rel(fs.lateral / hs, j[1][2]) < 0.02);
        // Empty patch: zero stiffness.
        assert_eq!(linear_creep_coefficients(0.0, B, G_STEEL, NU).f11, 0.0);
    }

    #[test]
    fn creepage_of_a_yawed_rolling_wheel_is_exact() {
        // Expected: a wheel rolling without slip about its own axle at speed V, axle yawed by
        // psi, has xi_x = cos(psi) - 1 and xi_y = -sin(psi) in the frame of its rolling
        // direction (closed form; the linearised theory would give 0 and -psi).
        let v = 30.0;
        let r = 0.46;
        for psi in [0.0f64, 0.01, 0.3] {
            let omega = (v / r) * Vector3::new(-psi.sin(), psi.cos(), 0.0);
            let to_contact = Vector3::new(0.0, 0.0, -r);
            let wheel = Vector3::new(v, 0.0, 0.0) + omega.cross(&to_contact);
            let n = Vector3::z();
            let t = Vector3::new(psi.cos(), psi.sin(), 0.0);
            let l = n.cross(&t);
            let c = creepage(&wheel, &Vector3::zeros(), &n, &t, &l, &omega, v).unwrap();
            assert!((c.longitudinal - (psi.cos() - 1.0)).abs() < 1e-12);
            assert!((c.lateral + psi.sin()).abs() < 1e-12);
            assert!(c.spin.abs() < 1e-12);
        }
    }

    #[test]
    fn creepage_spin_of_an_inclined_contact() {
        // Expected: a wheel rolling at omega = V / r about its axle (y) with the contact normal
        // inclined by the contact angle gamma has spin = omega . n / V = sin(gamma) / r
        // (exact; e.g. a 60 degree flange contact).
        let v = 20.0;
        let r = 0.47;
        let gamma = 60f64.to_radians();
        let omega = Vector3::new(0.0, v / r, 0.0);
        let n = Vector3::new(0.0, gamma.sin(), gamma.cos());
        let t = Vector3::x();
        let l = n.cross(&t);
        let c = creepage(&Vector3::zeros(), &Vector3::zeros(), &n, &t, &l, &omega, v).unwrap();
        assert!((c.spin - gamma.sin() / r).abs() < 1e-12);
        assert!(matches!(
            creepage(&Vector3::zeros(), &Vector3::zeros(), &n, &t, &l, &omega, 0.0),
            Err(CreepError::InvalidReferenceSpeed { speed }) if speed == 0.0
        ));
    }

    #[test]
    fn creep_force_back_to_the_track_frame() {
        // Expected: with n = (0, sin gamma, cos gamma) and t_x = x, the cross product gives
        // t_y = n x t_x = (0, cos gamma, -sin gamma); so F = (F_x, F_y cos gamma,
        // -F_y sin gamma) and M = M_z n.
        let gamma = 0.6f64;
        let n = Vector3::new(0.0, gamma.sin(), gamma.cos());
        let t = Vector3::x();
        let l = n.cross(&t);
        assert!((l - Vector3::new(0.0, gamma.cos(), -gamma.sin())).norm() < 1e-15);
        let f = CreepForce {
            longitudinal: 2.0,
            lateral: 3.0,
            spin_moment: 5.0,
        };
        let (force, moment) = f.to_track(&t, &l, &n);
        assert!((force - Vector3::new(2.0, 3.0 * gamma.cos(), -3.0 * gamma.sin())).norm() < 1e-12);
        assert!((moment - 5.0 * n).norm() < 1e-12);
    }

    #[test]
    fn invalid_settings_are_errors_naming_the_values() {
        let e = CreepSolver::new(CreepModel::Fastsim, 1, 10).unwrap_err();
        assert_eq!(e, CreepError::InvalidGrid { nx: 1, ny: 10 });
        assert!(e.to_string().contains("1 x 10"));
        let e = validate_material(80e9, 0.7, 0.3).unwrap_err();
        assert!(e.to_string().contains("0.7"));
        assert!(validate_material(80e9, 0.3, 0.3).is_ok());
    }
}
