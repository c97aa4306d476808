//! Rigid bodies of the wagon: the psi-phi-theta rotations (paper eqs. 12-13), the angular velocity
//! (eqs. 14-15) and the Euler equations (eq. 16) written in generalised coordinates, plus the
//! axisymmetric wheelset in its non-spinning yaw-roll frame (the paper's "simpler coordinate
//! systems", its ref. \[16\]).
//!
//! # Coordinates
//! Every body has six coordinates, in this order (indices [`X`] .. [`PITCH`]):
//!
//! ```text
//!     q = (x, y, z, psi, phi, theta)     m, m, m, rad, rad, rad
//! ```
//!
//! x, y, z: centre of mass in the track frame (x forward, y left, z up; the frame moves with the
//! wagon at constant speed V on tangent track, so it is inertial), measured from the body's nominal
//! position. psi (yaw) about z, then phi (roll) about the once-turned x'' axis, then theta (pitch)
//! about the twice-turned y' axis (paper section 6):
//!
//! ```text
//!     {P}_track = R {P}_body,   R = T_psi T_phi T_theta                    (eq. 12, 13a-c)
//! ```
//!
//! For a wheelset the sixth coordinate is the spin perturbation beta = theta - Omega0 t about the
//! axle, Omega0 = V / r0 (see [`Wheelset`]).
//!
//! # Angular velocity
//! Omega = psi' k'' + phi' i'' + theta' j' (eq. 14). In body axes (eq. 15) and in track axes
//!
//! ```text
//!     Omega_body  = E_b(phi, theta) [psi', phi', theta']^T,
//!                   E_b = | -cos phi sin theta   cos theta   0 |
//!                         |  sin phi             0           1 |
//!                         |  cos phi cos theta   sin theta   0 |
//!     Omega_track = E_t(psi, phi) [psi', phi', theta']^T = R Omega_body,
//!                   E_t = | 0   cos psi   -sin psi cos phi |
//!                         | 0   sin psi    cos psi cos phi |
//!                         | 1   0          sin phi         |
//! ```
//!
//! det E_b = cos phi: the coordinates are singular only at a roll of 90 degrees.
//!
//! # Equations of motion
//! Translation: m x'' = F (eq. 16a-c). Rotation: Euler's equations in body axes (eq. 16d-f),
//! I Omega' + Omega x I Omega = M_body, with Omega' = E_b theta'' + E_b' theta'. Projected on the
//! generalised coordinates by virtual work (delta pi_body = E_b delta theta), they become
//! Lagrange's equations for (psi, phi, theta):
//!
//! ```text
//!     E_b^T I E_b theta'' + E_b^T (I E_b' theta' + Omega x I Omega) = E_b^T M_body
//!     \_ generalised mass_/  \________ bias (velocity terms) ______/   \ gen. torque /
//! ```
//!
//! A force F (track axes) at a body point p (body axes, from the centre of mass) contributes
//! F to the translational equations and E_t^T ((R p) x F) to the rotational ones.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use std::fmt;

/// Six generalised coordinates (or rates, accelerations, forces) of one body.
pub type Vector6 = SVector<f64, 6>;
/// 6 x 6 generalised mass of one body.
pub type Matrix6 = SMatrix<f64, 6, 6>;

/// Index of x, the longitudinal offset of the centre of mass, m.
pub const X: usize = 0;
/// Index of y, the lateral displacement (left positive), m.
pub const Y: usize = 1;
/// Index of z, the vertical displacement (up positive), m.
pub const Z: usize = 2;
/// Index of psi, yaw about z (front to the left positive), rad.
pub const YAW: usize = 3;
/// Index of phi, roll about x'' (left side up positive), rad.
pub const ROLL: usize = 4;
/// Index of theta, pitch about y' (for a wheelset: the spin perturbation beta), rad.
pub const PITCH: usize = 5;

/// Sines and cosines of a body's three angles (yaw psi, roll phi, pitch theta), computed once
/// per evaluation and shared by the rotation, the rate matrices and the Euler equations, which
/// otherwise take them again each (the `*_of` functions; each plain function is its `*_of`
/// of [`Trig::of`], so both give the same bits).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trig {
    /// sin psi.
    pub sp: f64,
    /// cos psi.
    pub cp: f64,
    /// sin phi.
    pub sf: f64,
    /// cos phi.
    pub cf: f64,
    /// sin theta.
    pub st: f64,
    /// cos theta.
    pub ct: f64,
}

impl Trig {
    /// The sines and cosines of q's yaw, roll and pitch.
    pub fn of(q: &Vector6) -> Trig {
        let (sp, cp) = q[YAW].sin_cos();
        let (sf, cf) = q[ROLL].sin_cos();
        let (st, ct) = q[PITCH].sin_cos();
        Trig {
            sp,
            cp,
            sf,
            cf,
            st,
            ct,
        }
    }
}

impl Trig {
    /// The sines and cosines of q's yaw and roll, the pitch's left at zero: a wheelset's
    /// yaw-roll frame does not spin, and nothing of it reads its axial rotation's angle
    /// (`Wheelset::frame_rotation_of`, `angular_velocity_track_of`, `inertial_forces_of`), so
    /// its sin_cos, one of three per wheelset and residual, is not computed.
    pub fn of_frame(q: &Vector6) -> Trig {
        let (sp, cp) = q[YAW].sin_cos();
        let (sf, cf) = q[ROLL].sin_cos();
        Trig {
            sp,
            cp,
            sf,
            cf,
            st: 0.0,
            ct: 1.0,
        }
    }
}

impl Default for Trig {
    /// All angles zero.
    fn default() -> Self {
        Trig {
            sp: 0.0,
            cp: 1.0,
            sf: 0.0,
            cf: 1.0,
            st: 0.0,
            ct: 1.0,
        }
    }
}

fn t_psi_sc(s: f64, c: f64) -> Matrix3<f64> {
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

fn t_phi_sc(s: f64, c: f64) -> Matrix3<f64> {
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

fn t_theta_sc(s: f64, c: f64) -> Matrix3<f64> {
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// Rotation through psi about z (eq. 13a).
pub fn t_psi(psi: f64) -> Matrix3<f64> {
    let (s, c) = psi.sin_cos();
    t_psi_sc(s, c)
}

/// Rotation through phi about x (eq. 13b).
pub fn t_phi(phi: f64) -> Matrix3<f64> {
    let (s, c) = phi.sin_cos();
    t_phi_sc(s, c)
}

/// Rotation through theta about y (eq. 13c).
pub fn t_theta(theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    t_theta_sc(s, c)
}

/// Body-to-track rotation R = T_psi T_phi T_theta (eq. 12) of the coordinates `q`.
pub fn rotation(q: &Vector6) -> Matrix3<f64> {
    rotation_of(&Trig::of(q))
}

/// [`rotation`] from the angles' sines and cosines.
pub fn rotation_of(t: &Trig) -> Matrix3<f64> {
    t_psi_sc(t.sp, t.cp) * t_phi_sc(t.sf, t.cf) * t_theta_sc(t.st, t.ct)
}

/// E_b: body-axes angular velocity per angle rate, Omega_body = E_b (psi', phi', theta') (eq. 15).
pub fn body_rate_matrix(q: &Vector6) -> Matrix3<f64> {
    body_rate_matrix_of(&Trig::of(q))
}

/// [`body_rate_matrix`] from the angles' sines and cosines.
pub fn body_rate_matrix_of(t: &Trig) -> Matrix3<f64> {
    let (sf, cf, st, ct) = (t.sf, t.cf, t.st, t.ct);
    Matrix3::new(-cf * st, ct, 0.0, sf, 0.0, 1.0, cf * ct, st, 0.0)
}

/// E_t: track-axes angular velocity per angle rate, Omega_track = E_t (psi', phi', theta'); its
/// columns are k'', i'' and j' of eq. 14 in track axes. Equals R E_b.
pub fn track_rate_matrix(q: &Vector6) -> Matrix3<f64> {
    track_rate_matrix_of(&Trig::of(q))
}

/// [`track_rate_matrix`] from the angles' sines and cosines.
pub fn track_rate_matrix_of(t: &Trig) -> Matrix3<f64> {
    let (sp, cp, sf, cf) = (t.sp, t.cp, t.sf, t.cf);
    Matrix3::new(0.0, cp, -sp * cf, 0.0, sp, cp * cf, 1.0, 0.0, sf)
}

/// The angle rates (psi', phi', theta') of a 6-vector of rates.
fn angle_rates(qd: &Vector6) -> Vector3<f64> {
    Vector3::new(qd[YAW], qd[ROLL], qd[PITCH])
}

/// Angular velocity in body axes, rad/s (eq. 15).
pub fn angular_velocity_body(q: &Vector6, qd: &Vector6) -> Vector3<f64> {
    body_rate_matrix(q) * angle_rates(qd)
}

/// Angular velocity in track axes, rad/s (eq. 14).
pub fn angular_velocity_track(q: &Vector6, qd: &Vector6) -> Vector3<f64> {
    track_rate_matrix(q) * angle_rates(qd)
}

/// E_b' theta': the part of the body-axes angular acceleration that comes from the rates alone,
/// so that Omega_body' = E_b theta'' + E_b' theta', rad/s^2 (time derivative of eq. 15).
pub fn body_rate_derivative_term(q: &Vector6, qd: &Vector6) -> Vector3<f64> {
    body_rate_derivative_term_of(&Trig::of(q), qd)
}

/// [`body_rate_derivative_term`] from the angles' sines and cosines.
pub fn body_rate_derivative_term_of(t: &Trig, qd: &Vector6) -> Vector3<f64> {
    let (sf, cf, st, ct) = (t.sf, t.cf, t.st, t.ct);
    let (dpsi, dphi, dtheta) = (qd[YAW], qd[ROLL], qd[PITCH]);
    Vector3::new(
        (sf * st * dphi - cf * ct * dtheta) * dpsi - st * dtheta * dphi,
        cf * dphi * dpsi,
        (-sf * ct * dphi - cf * st * dtheta) * dpsi + ct * dtheta * dphi,
    )
}

/// Position in track axes of a body point given in body axes from the centre of mass, m,
/// relative to the body's nominal position.
pub fn point_position(q: &Vector6, point_body: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(q[X], q[Y], q[Z]) + rotation(q) * point_body
}

/// Velocity in track axes of a body point given in body axes, m/s: x' + Omega x (R p). Relative
/// to the moving track frame (add V along x for the velocity over the ground).
pub fn point_velocity(q: &Vector6, qd: &Vector6, point_body: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(qd[X], qd[Y], qd[Z])
        + angular_velocity_track(q, qd).cross(&(rotation(q) * point_body))
}

/// Generalised force of a force `force_track` (N, track axes) applied at a body point
/// `point_body` (m, body axes from the centre of mass): (F, E_t^T ((R p) x F)), N and N m.
pub fn generalised_force_at_point(
    q: &Vector6,
    force_track: &Vector3<f64>,
    point_body: &Vector3<f64>,
) -> Vector6 {
    let arm = rotation(q) * point_body;
    let torque = track_rate_matrix(q).transpose() * arm.cross(force_track);
    Vector6::new(
        force_track.x,
        force_track.y,
        force_track.z,
        torque.x,
        torque.y,
        torque.z,
    )
}

/// Generalised torque (N m) of a moment given in body axes: E_b^T M_body.
pub fn generalised_torque_of_body_moment(q: &Vector6, moment_body: &Vector3<f64>) -> Vector6 {
    let t = body_rate_matrix(q).transpose() * moment_body;
    Vector6::new(0.0, 0.0, 0.0, t.x, t.y, t.z)
}

/// Generalised torque (N m) of a moment given in track axes: E_t^T M_track.
pub fn generalised_torque_of_track_moment(q: &Vector6, moment_track: &Vector3<f64>) -> Vector6 {
    let t = track_rate_matrix(q).transpose() * moment_track;
    Vector6::new(0.0, 0.0, 0.0, t.x, t.y, t.z)
}

/// 3 x 6 Jacobian of a point's track position with respect to the body's coordinates.
pub type PointJacobian = SMatrix<f64, 3, 6>;

/// Jacobian J of a point's track position x + R p with respect to q, for a point given by its arm
/// `arm_track` = R p from the centre of mass in track axes: J = [ I | -skew(arm) E_t ]. It gives
/// the point's velocity J q' and, by virtual work, the generalised force J^T F of a force F at the
/// point; a spring of stiffness k along a unit direction n between points of two bodies a and b
/// then contributes J_a^T n k n^T J_a (and the cross terms) to the stiffness matrix.
pub fn point_jacobian_from_arm(q: &Vector6, arm_track: &Vector3<f64>) -> PointJacobian {
    let rot = -arm_track.cross_matrix() * track_rate_matrix(q);
    let mut j = PointJacobian::zeros();
    j.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&Matrix3::identity());
    j.fixed_view_mut::<3, 3>(0, 3).copy_from(&rot);
    j
}

/// Jacobian of the track position of the body point `point_body` (body axes, from the centre
/// of mass); see [`point_jacobian_from_arm`].
pub fn point_jacobian(q: &Vector6, point_body: &Vector3<f64>) -> PointJacobian {
    point_jacobian_from_arm(q, &(rotation(q) * point_body))
}

/// Tangents of a body's inertial forces g(q, q', q'') = M(q) q'' + bias(q, q') for the
/// integrator's iteration matrix: `mass` = dg/dq'' = M, `damping` = dg/dq' (gyroscopic and
/// Coriolis terms), `stiffness` = dg/dq.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InertialTangents {
    /// dg/dq'' = M(q), kg, kg m^2.
    pub mass: Matrix6,
    /// dg/dq', N s/m, N m s/rad.
    pub damping: Matrix6,
    /// dg/dq, N/m, N m/rad.
    pub stiffness: Matrix6,
}

/// Central differences of the inertial forces: exact (to round-off) in q' because the bias is
/// quadratic in the rates, O(1e-12) relative in q with the 1e-6 rad step. 24 evaluations of
/// 6-vector functions, no allocation.
fn inertial_tangents(
    mass: Matrix6,
    forces: impl Fn(&Vector6, &Vector6) -> Vector6,
    q: &Vector6,
    qd: &Vector6,
) -> InertialTangents {
    let mut damping = Matrix6::zeros();
    let mut stiffness = Matrix6::zeros();
    for j in 0..6 {
        let mut e = Vector6::zeros();
        e[j] = 1e-6;
        damping.set_column(j, &((forces(q, &(qd + e)) - forces(q, &(qd - e))) / 2e-6));
        stiffness.set_column(j, &((forces(&(q + e), qd) - forces(&(q - e), qd)) / 2e-6));
    }
    InertialTangents {
        mass,
        damping,
        stiffness,
    }
}

/// Why a body could not be built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BodyError {
    /// Mass not finite and positive, kg.
    Mass {
        /// The mass given.
        mass: f64,
    },
    /// A principal moment of inertia not finite and positive, kg m^2.
    Inertia {
        /// Axis: 0 = x, 1 = y, 2 = z.
        axis: usize,
        /// The value given.
        value: f64,
    },
    /// Principal moments that no real mass distribution has (each must be at most the sum of the
    /// other two), kg m^2.
    TriangleInequality {
        /// Ix, Iy, Iz given.
        inertia: [f64; 3],
    },
    /// Nominal spin not finite, or a rolling radius not finite and positive (wheelset).
    Spin {
        /// Speed, m/s.
        speed: f64,
        /// Rolling radius, m.
        rolling_radius: f64,
    },
}

impl fmt::Display for BodyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            BodyError::Mass { mass } => write!(f, "body mass {mass} kg must be finite and > 0"),
            BodyError::Inertia { axis, value } => write!(
                f,
                "moment of inertia about {} = {value} kg m^2 must be finite and > 0",
                ["x", "y", "z"][axis.min(2)]
            ),
            BodyError::TriangleInequality { inertia } => write!(
                f,
                "principal inertias {inertia:?} kg m^2 violate Ii <= Ij + Ik (no real body has them)"
            ),
            BodyError::Spin { speed, rolling_radius } => write!(
                f,
                "wheelset spin from speed {speed} m/s and rolling radius {rolling_radius} m: \
                 speed must be finite, radius finite and > 0"
            ),
        }
    }
}

impl std::error::Error for BodyError {}

fn check_mass_inertia(mass: f64, inertia: &Vector3<f64>) -> Result<(), BodyError> {
    if !(mass.is_finite() && mass > 0.0) {
        return Err(BodyError::Mass { mass });
    }
    for axis in 0..3 {
        if !(inertia[axis].is_finite() && inertia[axis] > 0.0) {
            return Err(BodyError::Inertia {
                axis,
                value: inertia[axis],
            });
        }
    }
    let (a, b, c) = (inertia.x, inertia.y, inertia.z);
    // 1e-9 slack: a thin disc has Iy = Ix + Iz exactly, round-off must not reject it.
    let slack = 1e-9 * (a + b + c);
    if a > b + c + slack || b > a + c + slack || c > a + b + slack {
        return Err(BodyError::TriangleInequality { inertia: [a, b, c] });
    }
    Ok(())
}

/// A rigid body with principal axes along its body axes (car body, bolster, bogie frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidBody {
    /// Mass, kg.
    pub mass: f64,
    /// Principal moments of inertia (Ix, Iy, Iz) about the centre of mass, kg m^2 (paper Table 3).
    pub inertia: Vector3<f64>,
}

impl RigidBody {
    /// A body of `mass` (kg) and principal `inertia` (kg m^2); rejects non-physical values.
    pub fn new(mass: f64, inertia: Vector3<f64>) -> Result<Self, BodyError> {
        check_mass_inertia(mass, &inertia)?;
        Ok(RigidBody { mass, inertia })
    }

    /// Generalised mass: diag(m, m, m) and E_b^T I E_b (kg, kg m^2); symmetric, positive definite
    /// away from roll = 90 degrees.
    pub fn generalised_mass(&self, q: &Vector6) -> Matrix6 {
        self.generalised_mass_of(&Trig::of(q))
    }

    /// [`Self::generalised_mass`] from the angles' sines and cosines.
    pub fn generalised_mass_of(&self, t: &Trig) -> Matrix6 {
        let e = body_rate_matrix_of(t);
        let j = e.transpose() * Matrix3::from_diagonal(&self.inertia) * e;
        let mut m = Matrix6::zeros();
        m[(0, 0)] = self.mass;
        m[(1, 1)] = self.mass;
        m[(2, 2)] = self.mass;
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&j);
        m
    }

    /// Velocity-dependent inertial terms E_b^T (I E_b' theta' + Omega x I Omega), N m; zero for
    /// translation, since the track frame is inertial.
    pub fn bias(&self, q: &Vector6, qd: &Vector6) -> Vector6 {
        self.bias_of(&Trig::of(q), qd)
    }

    /// [`Self::bias`] from the angles' sines and cosines.
    pub fn bias_of(&self, trig: &Trig, qd: &Vector6) -> Vector6 {
        let e = body_rate_matrix_of(trig);
        let omega = e * angle_rates(qd);
        let h = self.inertia.component_mul(&omega);
        let inner = self
            .inertia
            .component_mul(&body_rate_derivative_term_of(trig, qd))
            + omega.cross(&h);
        let t = e.transpose() * inner;
        Vector6::new(0.0, 0.0, 0.0, t.x, t.y, t.z)
    }

    /// Left-hand side of the equations of motion, M(q) q'' + bias(q, q'): set it equal to the sum
    /// of generalised forces.
    pub fn inertial_forces(&self, q: &Vector6, qd: &Vector6, qdd: &Vector6) -> Vector6 {
        self.inertial_forces_of(&Trig::of(q), qd, qdd)
    }

    /// [`Self::inertial_forces`] from the angles' sines and cosines.
    pub fn inertial_forces_of(&self, t: &Trig, qd: &Vector6, qdd: &Vector6) -> Vector6 {
        self.generalised_mass_of(t) * qdd + self.bias_of(t, qd)
    }

    /// Generalised weight (N): -m g along z.
    pub fn weight(&self, gravity: f64) -> Vector6 {
        Vector6::new(0.0, 0.0, -self.mass * gravity, 0.0, 0.0, 0.0)
    }

    /// Tangents of [`Self::inertial_forces`] at (q, q', q'').
    pub fn inertial_tangents(&self, q: &Vector6, qd: &Vector6, qdd: &Vector6) -> InertialTangents {
        inertial_tangents(
            self.generalised_mass(q),
            |q, qd| self.inertial_forces(q, qd, qdd),
            q,
            qd,
        )
    }

    /// Kinetic energy m |x'|^2 / 2 + Omega.I Omega / 2, J.
    pub fn kinetic_energy(&self, q: &Vector6, qd: &Vector6) -> f64 {
        let omega = angular_velocity_body(q, qd);
        let v = Vector3::new(qd[X], qd[Y], qd[Z]);
        0.5 * self.mass * v.norm_squared() + 0.5 * omega.dot(&self.inertia.component_mul(&omega))
    }

    /// Angular momentum about the centre of mass in track axes, R I Omega_body, N m s.
    pub fn angular_momentum_track(&self, q: &Vector6, qd: &Vector6) -> Vector3<f64> {
        rotation(q) * self.inertia.component_mul(&angular_velocity_body(q, qd))
    }
}

/// An axisymmetric wheelset (Ix = Iz) rolling forward at the nominal spin Omega0 = V / r0 about
/// its axle (body y), described in the non-spinning yaw-roll frame F = T_psi T_phi, where its
/// inertia diag(I0, Iy, I0) is constant, so the spin angle never appears (paper section 6 and its
/// ref. \[16\]).
///
/// Coordinates (x, y, z, psi, phi, beta): beta = theta - Omega0 t is the spin perturbation, so the
/// spin rate about the axle is theta' = Omega0 + beta'. Positive Omega0 for forward running: the
/// contact point r = -r0 k then has zero velocity over the ground (V i + Omega0 j x (-r0 k) = 0).
///
/// In F the body's angular velocity and the frame's own angular velocity are
///
/// ```text
///     omega   = E_f (psi', phi', theta') = (phi', psi' sin phi + theta', psi' cos phi)
///     omega_F = (phi', psi' sin phi, psi' cos phi)
///     E_f     = | 0        1  0 |
///               | sin phi  0  1 |
///               | cos phi  0  0 |
/// ```
///
/// and Euler's law in the rotating frame, dH/dt = H'|_F + omega_F x H, projected on the
/// coordinates gives
///
/// ```text
///     E_f^T I' E_f theta'' + E_f^T (I' E_f' theta' + omega_F x I' omega) = Q
/// ```
///
/// Written out, with w_y = psi' sin phi + theta' the spin:
///
/// ```text
///     roll:  I0 phi'' + I0 psi'^2 sin phi cos phi - Iy w_y psi' cos phi           = Q_phi
///     yaw:   (Iy sin^2 phi + I0 cos^2 phi) psi'' + Iy sin phi beta''
///            + Iy w_y phi' cos phi + (Iy - 2 I0) sin phi cos phi phi' psi'         = Q_psi
///     spin:  Iy (beta'' + psi'' sin phi + psi' phi' cos phi)                       = Q_beta
/// ```
///
/// whose gyroscopic coupling at small angles is -Iy Omega0 psi' in roll and +Iy Omega0 phi' in
/// yaw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wheelset {
    /// Mass, kg (Table 3: 1180).
    pub mass: f64,
    /// I0 = Ix = Iz, about a diameter, kg m^2 (Table 3: 680).
    pub diametral_inertia: f64,
    /// Iy about the axle, kg m^2 (Table 3: 73).
    pub axial_inertia: f64,
    /// Omega0 = V / r0, nominal spin about the axle, rad/s.
    pub nominal_spin: f64,
}

/// E_f (see [`Wheelset`]): angular velocity in the yaw-roll frame per angle rate.
fn frame_rate_matrix(phi: f64) -> Matrix3<f64> {
    let (sf, cf) = phi.sin_cos();
    frame_rate_matrix_sc(sf, cf)
}

fn frame_rate_matrix_sc(sf: f64, cf: f64) -> Matrix3<f64> {
    Matrix3::new(0.0, 1.0, 0.0, sf, 0.0, 1.0, cf, 0.0, 0.0)
}

impl Wheelset {
    /// A wheelset of `mass` (kg), diametral and axial inertias (kg m^2), running at `speed` (m/s)
    /// on wheels of nominal rolling radius `rolling_radius` (m).
    pub fn new(
        mass: f64,
        diametral_inertia: f64,
        axial_inertia: f64,
        speed: f64,
        rolling_radius: f64,
    ) -> Result<Self, BodyError> {
        check_mass_inertia(
            mass,
            &Vector3::new(diametral_inertia, axial_inertia, diametral_inertia),
        )?;
        if !(speed.is_finite() && rolling_radius.is_finite() && rolling_radius > 0.0) {
            return Err(BodyError::Spin {
                speed,
                rolling_radius,
            });
        }
        Ok(Wheelset {
            mass,
            diametral_inertia,
            axial_inertia,
            nominal_spin: speed / rolling_radius,
        })
    }

    /// The angle rates (psi', phi', theta') with theta' = Omega0 + beta'.
    fn angle_rates(&self, qd: &Vector6) -> Vector3<f64> {
        Vector3::new(qd[YAW], qd[ROLL], self.nominal_spin + qd[PITCH])
    }

    fn inertia(&self) -> Vector3<f64> {
        Vector3::new(
            self.diametral_inertia,
            self.axial_inertia,
            self.diametral_inertia,
        )
    }

    /// Yaw-roll frame to track rotation T_psi T_phi (no spin).
    pub fn frame_rotation(&self, q: &Vector6) -> Matrix3<f64> {
        self.frame_rotation_of(&Trig::of(q))
    }

    /// [`Self::frame_rotation`] from the angles' sines and cosines.
    pub fn frame_rotation_of(&self, t: &Trig) -> Matrix3<f64> {
        t_psi_sc(t.sp, t.cp) * t_phi_sc(t.sf, t.cf)
    }

    /// Spin rate about the axle relative to the yaw-roll frame, theta' = Omega0 + beta', rad/s.
    pub fn spin_rate(&self, qd: &Vector6) -> f64 {
        self.nominal_spin + qd[PITCH]
    }

    /// Angular velocity in yaw-roll frame axes, rad/s.
    pub fn angular_velocity_frame(&self, q: &Vector6, qd: &Vector6) -> Vector3<f64> {
        frame_rate_matrix(q[ROLL]) * self.angle_rates(qd)
    }

    /// Angular velocity in track axes, rad/s.
    pub fn angular_velocity_track(&self, q: &Vector6, qd: &Vector6) -> Vector3<f64> {
        self.angular_velocity_track_of(&Trig::of(q), qd)
    }

    /// [`Self::angular_velocity_track`] from the angles' sines and cosines.
    pub fn angular_velocity_track_of(&self, t: &Trig, qd: &Vector6) -> Vector3<f64> {
        track_rate_matrix_of(t) * self.angle_rates(qd)
    }

    /// Generalised mass (kg, kg m^2): diag(m, m, m) and E_f^T diag(I0, Iy, I0) E_f.
    pub fn generalised_mass(&self, q: &Vector6) -> Matrix6 {
        self.generalised_mass_of(&Trig::of(q))
    }

    /// [`Self::generalised_mass`] from the angles' sines and cosines.
    pub fn generalised_mass_of(&self, t: &Trig) -> Matrix6 {
        let e = frame_rate_matrix_sc(t.sf, t.cf);
        let j = e.transpose() * Matrix3::from_diagonal(&self.inertia()) * e;
        let mut m = Matrix6::zeros();
        m[(0, 0)] = self.mass;
        m[(1, 1)] = self.mass;
        m[(2, 2)] = self.mass;
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&j);
        m
    }

    /// Velocity-dependent terms E_f^T (I' E_f' theta' + omega_F x I' omega), N m, including the
    /// gyroscopic coupling of the spin.
    pub fn bias(&self, q: &Vector6, qd: &Vector6) -> Vector6 {
        self.bias_of(&Trig::of(q), qd)
    }

    /// [`Self::bias`] from the angles' sines and cosines.
    pub fn bias_of(&self, trig: &Trig, qd: &Vector6) -> Vector6 {
        let (sf, cf) = (trig.sf, trig.cf);
        let (dpsi, dphi) = (qd[YAW], qd[ROLL]);
        let rates = self.angle_rates(qd);
        let e = frame_rate_matrix_sc(sf, cf);
        let omega = e * rates;
        let omega_frame = Vector3::new(dphi, dpsi * sf, dpsi * cf);
        let inertia = self.inertia();
        // E_f' theta' = (0, cos phi phi' psi', -sin phi phi' psi')
        let e_dot_rates = Vector3::new(0.0, cf * dphi * dpsi, -sf * dphi * dpsi);
        let inner =
            inertia.component_mul(&e_dot_rates) + omega_frame.cross(&inertia.component_mul(&omega));
        let t = e.transpose() * inner;
        Vector6::new(0.0, 0.0, 0.0, t.x, t.y, t.z)
    }

    /// M(q) q'' + bias(q, q').
    pub fn inertial_forces(&self, q: &Vector6, qd: &Vector6, qdd: &Vector6) -> Vector6 {
        self.inertial_forces_of(&Trig::of(q), qd, qdd)
    }

    /// [`Self::inertial_forces`] from the angles' sines and cosines.
    pub fn inertial_forces_of(&self, t: &Trig, qd: &Vector6, qdd: &Vector6) -> Vector6 {
        self.generalised_mass_of(t) * qdd + self.bias_of(t, qd)
    }

    /// Generalised weight (N): -m g along z.
    pub fn weight(&self, gravity: f64) -> Vector6 {
        Vector6::new(0.0, 0.0, -self.mass * gravity, 0.0, 0.0, 0.0)
    }

    /// Velocity (m/s, track axes, relative to the moving track frame) of the wheelset material at
    /// `r_track`, a point given in track axes from the wheelset centre (as contact patches are):
    /// x' + Omega_track x r. At the nominal contact point r = -r0 k of an undisturbed wheelset it
    /// is -V i: the rail material's velocity in the moving frame, so the creepage is zero.
    pub fn point_velocity(
        &self,
        q: &Vector6,
        qd: &Vector6,
        r_track: &Vector3<f64>,
    ) -> Vector3<f64> {
        Vector3::new(qd[X], qd[Y], qd[Z]) + self.angular_velocity_track(q, qd).cross(r_track)
    }

    /// Generalised force (N, N m) of `force_track` (N, track axes) applied at `r_track` (m, track
    /// axes from the wheelset centre): (F, E_t^T (r x F)); its last entry is the torque about the
    /// axle that drives beta.
    pub fn generalised_force_at_point(
        &self,
        q: &Vector6,
        force_track: &Vector3<f64>,
        r_track: &Vector3<f64>,
    ) -> Vector6 {
        let t = track_rate_matrix(q).transpose() * r_track.cross(force_track);
        Vector6::new(force_track.x, force_track.y, force_track.z, t.x, t.y, t.z)
    }

    /// Tangents of [`Self::inertial_forces`] at (q, q', q''); at zero angles the damping block
    /// holds the gyroscopic pair C(roll, yaw) = -Iy Omega0, C(yaw, roll) = +Iy Omega0.
    pub fn inertial_tangents(&self, q: &Vector6, qd: &Vector6, qdd: &Vector6) -> InertialTangents {
        inertial_tangents(
            self.generalised_mass(q),
            |q, qd| self.inertial_forces(q, qd, qdd),
            q,
            qd,
        )
    }

    /// Jacobian of the track position of the wheelset material point at `r_track` (track axes
    /// from the centre) with respect to the coordinates: velocity J q' plus the nominal spin's
    /// Omega0 j' x r, generalised force J^T F.
    pub fn point_jacobian(&self, q: &Vector6, r_track: &Vector3<f64>) -> PointJacobian {
        point_jacobian_from_arm(q, r_track)
    }

    /// Kinetic energy (J), including the nominal spin's.
    pub fn kinetic_energy(&self, q: &Vector6, qd: &Vector6) -> f64 {
        let omega = self.angular_velocity_frame(q, qd);
        let v = Vector3::new(qd[X], qd[Y], qd[Z]);
        0.5 * self.mass * v.norm_squared() + 0.5 * omega.dot(&self.inertia().component_mul(&omega))
    }

    /// Angular momentum about the centre in track axes, N m s.
    pub fn angular_momentum_track(&self, q: &Vector6, qd: &Vector6) -> Vector3<f64> {
        self.frame_rotation(q)
            * self
                .inertia()
                .component_mul(&self.angular_velocity_frame(q, qd))
    }
}

/// The motion of a moving reference frame in which a body's coordinates are measured (the
/// track-following frame of a curve): its angular velocity w and the rate of change w' of
/// those components, both in its own axes, and the acceleration a_o of its origin in its own
/// axes. Zero for the inertial frame of tangent track.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameMotion {
    /// w, rad/s, frame axes.
    pub angular_velocity: Vector3<f64>,
    /// w' (derivative of the frame-axes components), rad/s^2.
    pub angular_acceleration: Vector3<f64>,
    /// a_o, m/s^2, frame axes.
    pub origin_acceleration: Vector3<f64>,
}

/// Translational inertial terms of a moving frame for a mass m whose centre is at r (m, from
/// the frame's origin, frame axes) moving at r' relative to the frame:
/// ```text
///   m (a_o + w' x r + w x (w x r) + 2 w x r')      (absolute acceleration less r'')
/// ```
fn frame_translation(
    mass: f64,
    frame: &FrameMotion,
    r: &Vector3<f64>,
    rd: &Vector3<f64>,
) -> Vector3<f64> {
    let w = &frame.angular_velocity;
    (frame.origin_acceleration
        + frame.angular_acceleration.cross(r)
        + w.cross(&w.cross(r))
        + 2.0 * w.cross(rd))
        * mass
}

impl RigidBody {
    /// Extra inertial generalised forces (N, N m) when the coordinates q are measured in a
    /// moving frame (`frame`), to be added to [`Self::inertial_forces`]; `r` is the centre of
    /// mass from the frame's origin in frame axes, m (the frame's nominal offset plus x, y, z).
    ///
    /// With R the body-to-frame rotation, Omega_r = E_b theta' the angular velocity relative
    /// to the frame (body axes) and w_b = R^T w, the absolute angular velocity is
    /// Omega = Omega_r + w_b and, since R' = R [Omega_r]x, its body-axes rate is
    /// Omega' = Omega_r' - Omega_r x w_b + R^T w'. Euler's I Omega' + Omega x I Omega less the
    /// relative-motion terms already in `inertial_forces` leaves
    /// ```text
    ///   dM = I (R^T w' - Omega_r x w_b) + Omega_r x I w_b + w_b x I Omega_r + w_b x I w_b,
    /// ```
    /// projected by E_b^T; the translation gets [`frame_translation`]. Exact (no small-angle
    /// approximation); zero for a frame at rest.
    pub fn frame_forces(
        &self,
        q: &Vector6,
        qd: &Vector6,
        r: &Vector3<f64>,
        frame: &FrameMotion,
    ) -> Vector6 {
        let rotation = rotation(q);
        let omega_r = angular_velocity_body(q, qd);
        let wb = rotation.transpose() * frame.angular_velocity;
        let wb_dot = rotation.transpose() * frame.angular_acceleration;
        let i = &self.inertia;
        let dm = i.component_mul(&(wb_dot - omega_r.cross(&wb)))
            + omega_r.cross(&i.component_mul(&wb))
            + wb.cross(&i.component_mul(&omega_r))
            + wb.cross(&i.component_mul(&wb));
        let t = body_rate_matrix(q).transpose() * dm;
        let f = frame_translation(self.mass, frame, r, &Vector3::new(qd[X], qd[Y], qd[Z]));
        Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z)
    }
}

impl Wheelset {
    /// Extra inertial generalised forces (N, N m) of a moving frame (see
    /// [`RigidBody::frame_forces`]) for the wheelset in its yaw-roll frame F. With R_F the
    /// F-to-frame rotation, omega_F F's angular velocity relative to the frame, omega the
    /// wheelset's (with the spin) and w_b = R_F^T w, both absolute rates gain w_b, and
    /// Euler's law in F less the relative terms of [`Self::inertial_forces`] leaves
    /// ```text
    ///   dM = I' (R_F^T w' - omega_F x w_b) + omega_F x I' w_b + w_b x I' (omega + w_b),
    /// ```
    /// projected by E_f^T. Its leading term in a curve is the gyroscopic roll moment of the
    /// spin precessing with the track, w_b x I' omega = -Iy Omega0 V kappa about x.
    pub fn frame_forces(
        &self,
        q: &Vector6,
        qd: &Vector6,
        r: &Vector3<f64>,
        frame: &FrameMotion,
    ) -> Vector6 {
        let (sf, cf) = q[ROLL].sin_cos();
        let (dpsi, dphi) = (qd[YAW], qd[ROLL]);
        let e = frame_rate_matrix(q[ROLL]);
        let omega = e * self.angle_rates(qd);
        let omega_frame = Vector3::new(dphi, dpsi * sf, dpsi * cf);
        let rt = self.frame_rotation(q).transpose();
        let wb = rt * frame.angular_velocity;
        let wb_dot = rt * frame.angular_acceleration;
        let i = self.inertia();
        let dm = i.component_mul(&(wb_dot - omega_frame.cross(&wb)))
            + omega_frame.cross(&i.component_mul(&wb))
            + wb.cross(&i.component_mul(&(omega + wb)));
        let t = e.transpose() * dm;
        let f = frame_translation(self.mass, frame, r, &Vector3::new(qd[X], qd[Y], qd[Z]));
        Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::newmark::{
        finite_difference_matrices, IterationMatrices, Newmark, NewmarkSettings, SecondOrderSystem,
        Vector as NVector,
    };

    fn skew_vector(m: &Matrix3<f64>) -> Vector3<f64> {
        Vector3::new(m[(2, 1)], m[(0, 2)], m[(1, 0)])
    }

    #[test]
    fn a_wheelset_frame_does_not_read_its_axial_rotation() {
        // `Trig::of_frame` leaves the pitch's sine and cosine at 0 and 1: every wheelset
        // quantity the wagon takes from a `Trig` must be the same bit for bit as from the full
        // one, at any axial rotation.
        let ws = Wheelset::new(1180.0, 680.0, 73.0, 40.0, 0.46).unwrap();
        for pitch in [-3.0, -0.2, 0.0, 0.01, 1.7, 250.0] {
            let mut q = sample_q();
            q[PITCH] = pitch;
            let (full, frame) = (Trig::of(&q), Trig::of_frame(&q));
            assert_eq!(ws.frame_rotation_of(&full), ws.frame_rotation_of(&frame));
            let (qd, qdd) = (sample_qd(), sample_qdd());
            assert_eq!(
                ws.angular_velocity_track_of(&full, &qd),
                ws.angular_velocity_track_of(&frame, &qd)
            );
            assert_eq!(
                ws.inertial_forces_of(&full, &qd, &qdd),
                ws.inertial_forces_of(&frame, &qd, &qdd)
            );
        }
    }

    fn sample_q() -> Vector6 {
        Vector6::new(0.01, -0.02, 0.003, 0.4, -0.3, 0.7)
    }
    fn sample_qd() -> Vector6 {
        Vector6::new(0.2, -0.1, 0.05, 0.9, -1.3, 2.1)
    }
    fn sample_qdd() -> Vector6 {
        Vector6::new(1.0, 2.0, -3.0, -0.7, 1.1, 0.4)
    }

    #[test]
    fn rotations_are_orthonormal_and_follow_the_sign_conventions() {
        let q = sample_q();
        let r = rotation(&q);
        // R^T R = I, det R = +1 (proper rotation)
        assert!((r.transpose() * r - Matrix3::identity()).amax() < 1e-15);
        assert!((r.determinant() - 1.0).abs() < 1e-15);
        for m in [t_psi(0.3), t_phi(-1.2), t_theta(2.0)] {
            assert!((m.transpose() * m - Matrix3::identity()).amax() < 1e-15);
        }
        // ARCHITECTURE.md: positive yaw turns the front (x) left (+y); positive roll lifts the left
        // side (+y goes up, +z); positive pitch about y turns x down (right-hand rule).
        let x = Vector3::x();
        let y = Vector3::y();
        assert!((rotation(&Vector6::new(0.0, 0.0, 0.0, 0.1, 0.0, 0.0)) * x).y > 0.0);
        assert!((rotation(&Vector6::new(0.0, 0.0, 0.0, 0.0, 0.1, 0.0)) * y).z > 0.0);
        assert!((rotation(&Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.1)) * x).z < 0.0);
        // E_t = R E_b (the same vector in two bases)
        assert!((track_rate_matrix(&q) - r * body_rate_matrix(&q)).amax() < 1e-15);
        // det E_b = cos(phi)
        assert!((body_rate_matrix(&q).determinant() - q[ROLL].cos()).abs() < 1e-15);
    }

    #[test]
    fn eq15_angular_velocity_equals_the_numerical_derivative_of_the_rotation() {
        // skew(Omega_body) = R^T dR/dt and skew(Omega_track) = dR/dt R^T (rigid-body kinematics);
        // dR/dt by central differences along q(t) = q + qd t, error O(dt^2) ~ 1e-10.
        let (q, qd) = (sample_q(), sample_qd());
        let dt = 1e-5;
        let r_dot = (rotation(&(q + qd * dt)) - rotation(&(q - qd * dt))) / (2.0 * dt);
        let r = rotation(&q);
        let body = r.transpose() * r_dot;
        let track = r_dot * r.transpose();
        assert!(
            (body + body.transpose()).amax() < 1e-9,
            "R^T R' must be skew"
        );
        assert!((skew_vector(&body) - angular_velocity_body(&q, &qd)).amax() < 1e-9);
        assert!((skew_vector(&track) - angular_velocity_track(&q, &qd)).amax() < 1e-9);
        // and eq. 15 written out by the paper, term by term
        let (sf, cf) = q[ROLL].sin_cos();
        let (st, ct) = q[PITCH].sin_cos();
        let paper = Vector3::new(
            -qd[YAW] * cf * st + qd[ROLL] * ct,
            qd[YAW] * sf + qd[PITCH],
            qd[YAW] * cf * ct + qd[ROLL] * st,
        );
        assert!((paper - angular_velocity_body(&q, &qd)).amax() < 1e-15);
    }

    #[test]
    fn angular_acceleration_terms_match_the_numerical_derivative() {
        // Omega_body' = E_b theta'' + E_b' theta' on the path q(t) = q + qd t + qdd t^2 / 2.
        let (q, qd, qdd) = (sample_q(), sample_qd(), sample_qdd());
        let dt = 1e-5;
        let omega =
            |t: f64| angular_velocity_body(&(q + qd * t + qdd * (0.5 * t * t)), &(qd + qdd * t));
        let numeric = (omega(dt) - omega(-dt)) / (2.0 * dt);
        let analytic = body_rate_matrix(&q) * Vector3::new(qdd[YAW], qdd[ROLL], qdd[PITCH])
            + body_rate_derivative_term(&q, &qd);
        assert!((numeric - analytic).amax() < 1e-8, "{numeric} {analytic}");
    }

    /// Absolute rotation of a body whose coordinates are measured in a frame yawed by
    /// psi_f(t) = w t + w' t^2 / 2 (about the vertical): the numerical derivative of the
    /// absolute angular momentum and of the absolute momentum against the generalised
    /// inertial forces plus the frame terms (the frame's origin accelerates at `acc` in
    /// ground axes, so its frame-axes acceleration at t = 0 is `acc`, the frame at psi_f = 0).
    #[test]
    fn frame_terms_are_the_absolute_momentum_rates() {
        let (q, qd, qdd) = (sample_q(), sample_qd(), sample_qdd());
        let (w, wd) = (0.37, -0.8);
        let acc = Vector3::new(0.3, 2.7, -0.4);
        let offset = Vector3::new(1.2, -0.4, 1.8);
        let frame = FrameMotion {
            angular_velocity: Vector3::new(0.0, 0.0, w),
            angular_acceleration: Vector3::new(0.0, 0.0, wd),
            origin_acceleration: acc,
        };
        let dt = 1e-4;
        let path = |t: f64| (q + qd * t + qdd * (0.5 * t * t), qd + qdd * t);
        let frame_rot = |t: f64| t_psi(w * t + 0.5 * wd * t * t);
        let position = |t: f64| {
            let (qt, _) = path(t);
            acc * (0.5 * t * t) + frame_rot(t) * (offset + Vector3::new(qt[X], qt[Y], qt[Z]))
        };
        let r = offset + Vector3::new(q[X], q[Y], q[Z]);
        // Translation: m X'' by central differences (O(dt^2)).
        let x_dd = (position(dt) - 2.0 * position(0.0) + position(-dt)) / (dt * dt);
        // Rigid body.
        let body = RigidBody::new(300.0, Vector3::new(120.0, 200.0, 250.0)).unwrap();
        let abs_rot = |t: f64| frame_rot(t) * rotation(&path(t).0);
        let angular_momentum = |t: f64| {
            let h = 1e-6;
            let rdot = (abs_rot(t + h) - abs_rot(t - h)) / (2.0 * h);
            let omega = skew_vector(&(abs_rot(t).transpose() * rdot));
            abs_rot(t) * body.inertia.component_mul(&omega)
        };
        let l_dot = (angular_momentum(dt) - angular_momentum(-dt)) / (2.0 * dt);
        let torque = body_rate_matrix(&q).transpose() * (abs_rot(0.0).transpose() * l_dot);
        let expected = Vector6::new(
            body.mass * x_dd.x,
            body.mass * x_dd.y,
            body.mass * x_dd.z,
            torque.x,
            torque.y,
            torque.z,
        );
        let got = body.inertial_forces(&q, &qd, &qdd) + body.frame_forces(&q, &qd, &r, &frame);
        assert!(
            (got - expected).amax() < 1e-4 * expected.amax(),
            "{got} {expected}"
        );
        // Without the frame terms it is wrong by far more.
        assert!((body.inertial_forces(&q, &qd, &qdd) - expected).amax() > 1e-2 * expected.amax());
        // Wheelset: spin angle Omega0 t + beta, momentum of the spinning body.
        let ws = Wheelset::new(1180.0, 680.0, 73.0, 40.0, 0.46).unwrap();
        let spin_rot = |t: f64| {
            let (qt, _) = path(t);
            frame_rot(t)
                * t_psi(qt[YAW])
                * t_phi(qt[ROLL])
                * t_theta(ws.nominal_spin * t + qt[PITCH])
        };
        let inertia = Vector3::new(680.0, 73.0, 680.0);
        let ws_momentum = |t: f64| {
            let h = 1e-7;
            let rdot = (spin_rot(t + h) - spin_rot(t - h)) / (2.0 * h);
            let omega = skew_vector(&(spin_rot(t).transpose() * rdot));
            spin_rot(t) * inertia.component_mul(&omega)
        };
        let l_dot = (ws_momentum(dt) - ws_momentum(-dt)) / (2.0 * dt);
        let f_abs = frame_rot(0.0) * ws.frame_rotation(&q);
        let torque = frame_rate_matrix(q[ROLL]).transpose() * (f_abs.transpose() * l_dot);
        let expected = Vector6::new(
            ws.mass * x_dd.x,
            ws.mass * x_dd.y,
            ws.mass * x_dd.z,
            torque.x,
            torque.y,
            torque.z,
        );
        let got = ws.inertial_forces(&q, &qd, &qdd) + ws.frame_forces(&q, &qd, &r, &frame);
        assert!(
            (got - expected).amax() < 1e-4 * expected.amax(),
            "{got} {expected}"
        );
        // At rest in a frame turning at w about the vertical, the spin's gyroscopic roll
        // moment is -Iy Omega0 w (the leading curving term).
        let zero = Vector6::zeros();
        let gyro = ws.frame_forces(&zero, &zero, &Vector3::zeros(), &frame);
        assert!(
            (gyro[ROLL] + 73.0 * ws.nominal_spin * w).abs() < 1e-9,
            "{gyro}"
        );
    }

    /// Lagrange's equations, evaluated numerically from the kinetic energy alone:
    /// d/dt (dT/dq') - dT/dq, with dT/dq' = M(q) (q' + s) (s the nominal spin, zero for a plain body)
    /// differentiated along q(t) = q + qd t + qdd t^2/2, and dT/dq by central differences.
    fn lagrange_numeric(
        mass: impl Fn(&Vector6) -> Matrix6,
        energy: impl Fn(&Vector6, &Vector6) -> f64,
        spin: Vector6,
        q: &Vector6,
        qd: &Vector6,
        qdd: &Vector6,
    ) -> Vector6 {
        let dt = 1e-5;
        let p = |t: f64| mass(&(q + qd * t + qdd * (0.5 * t * t))) * (qd + qdd * t + spin);
        let p_dot = (p(dt) - p(-dt)) / (2.0 * dt);
        let mut dt_dq = Vector6::zeros();
        for j in 0..6 {
            let mut e = Vector6::zeros();
            e[j] = 1e-6;
            dt_dq[j] = (energy(&(q + e), qd) - energy(&(q - e), qd)) / 2e-6;
        }
        p_dot - dt_dq
    }

    #[test]
    fn generalised_euler_equations_are_lagrange_equations_of_the_kinetic_energy() {
        // Bogie frame of Table 3: 500 kg, (250, 150, 300) kg m^2, asymmetric.
        let body = RigidBody::new(500.0, Vector3::new(250.0, 150.0, 300.0)).unwrap();
        let (q, qd, qdd) = (sample_q(), sample_qd(), sample_qdd());
        let m = body.generalised_mass(&q);
        assert!((m - m.transpose()).amax() < 1e-12);
        assert!(
            m.cholesky().is_some(),
            "generalised mass must be positive definite"
        );
        // T = q'^T M q' / 2
        assert!((body.kinetic_energy(&q, &qd) - 0.5 * qd.dot(&(m * qd))).abs() < 1e-10);
        let numeric = lagrange_numeric(
            |q| body.generalised_mass(q),
            |q, qd| body.kinetic_energy(q, qd),
            Vector6::zeros(),
            &q,
            &qd,
            &qdd,
        );
        let analytic = body.inertial_forces(&q, &qd, &qdd);
        assert!((numeric - analytic).amax() < 1e-5, "{numeric} {analytic}");
        // and the generalised torque of a body moment is E_b^T M: virtual work M . delta pi
        let moment = Vector3::new(3.0, -2.0, 5.0);
        let gen = generalised_torque_of_body_moment(&q, &moment);
        let rates = Vector3::new(qd[YAW], qd[ROLL], qd[PITCH]);
        let power = moment.dot(&angular_velocity_body(&q, &qd));
        assert!((gen.fixed_rows::<3>(3).dot(&rates) - power).abs() < 1e-12);
        let moment_track = rotation(&q) * moment;
        assert!((generalised_torque_of_track_moment(&q, &moment_track) - gen).amax() < 1e-12);
    }

    #[test]
    fn point_velocity_and_point_force_agree_with_differentiated_position() {
        let (q, qd) = (sample_q(), sample_qd());
        let p = Vector3::new(1.2, -0.8, 0.5);
        let dt = 1e-6;
        let numeric =
            (point_position(&(q + qd * dt), &p) - point_position(&(q - qd * dt), &p)) / (2.0 * dt);
        assert!((numeric - point_velocity(&q, &qd, &p)).amax() < 1e-8);
        // virtual work: Q_j = F . d(position)/dq_j
        let f = Vector3::new(100.0, -250.0, 4000.0);
        let gen = generalised_force_at_point(&q, &f, &p);
        for j in 0..6 {
            let mut e = Vector6::zeros();
            e[j] = 1e-6;
            let d = (point_position(&(q + e), &p) - point_position(&(q - e), &p)) / 2e-6;
            assert!(
                (f.dot(&d) - gen[j]).abs() < 1e-5,
                "dof {j}: {} vs {}",
                f.dot(&d),
                gen[j]
            );
        }
    }

    /// A body with no forces at all, for the integrator.
    struct FreeBody(RigidBody);
    impl SecondOrderSystem<6> for FreeBody {
        fn residual(
            &mut self,
            _t: f64,
            q: &NVector<6>,
            v: &NVector<6>,
            a: &NVector<6>,
            r: &mut NVector<6>,
        ) {
            *r = self.0.inertial_forces(q, v, a);
        }
        fn iteration_matrices(
            &mut self,
            t: f64,
            q: &NVector<6>,
            v: &NVector<6>,
            a: &NVector<6>,
            out: &mut IterationMatrices<6>,
        ) {
            finite_difference_matrices(self, t, q, v, a, out);
        }
    }

    #[test]
    fn torque_free_asymmetric_body_conserves_energy_and_angular_momentum() {
        // Torque-free motion (Euler-Poinsot): kinetic energy and the angular momentum vector in
        // the inertial frame are constants of the motion. Bogie inertias of Table 3, spinning
        // mainly about z (its largest axis, a stable spin) at 2 rad/s with wobble.
        let body = RigidBody::new(500.0, Vector3::new(250.0, 150.0, 300.0)).unwrap();
        let mut sys = FreeBody(body);
        let q0 = Vector6::zeros();
        // at zero angles Omega_body = (phi', theta', psi')
        let v0 = Vector6::new(0.1, 0.0, 0.0, 2.0, 0.3, 0.2);
        let e0 = body.kinetic_energy(&q0, &v0);
        let h0 = body.angular_momentum_track(&q0, &v0);
        let mut nm = Newmark::new(NewmarkSettings::default(), &mut sys, 0.0, &q0, &v0).unwrap();
        let (mut de, mut dh): (f64, f64) = (0.0, 0.0);
        for i in 1..=200 {
            nm.advance_to(&mut sys, i as f64 * 0.05).unwrap();
            de = de.max((body.kinetic_energy(nm.q(), nm.v()) - e0).abs() / e0);
            dh = dh.max((body.angular_momentum_track(nm.q(), nm.v()) - h0).norm() / h0.norm());
        }
        println!(
            "torque-free body, 10 s at h = 1e-4 s: energy {de:.2e}, angular momentum {dh:.2e} (relative); {:?}",
            nm.statistics()
        );
        assert!(nm.q()[YAW] > 15.0, "it did spin: psi = {}", nm.q()[YAW]);
        assert!(de < 1e-8 && dh < 1e-8, "energy {de:e}, momentum {dh:e}");
        // the centre of mass moves uniformly: x = 0.1 t
        assert!((nm.q()[X] - 1.0).abs() < 1e-9, "x(10 s) = {}", nm.q()[X]);
    }

    /// A bogie frame hung from the ground by four 3-D springs of rest length L0 at its corners,
    /// under gravity: conservative, geometrically nonlinear, assembled the way the wagon will
    /// (point Jacobians for the forces, J^T k n n^T J + inertial tangents for the matrix).
    struct HungBody {
        body: RigidBody,
        anchors: [Vector3<f64>; 4],
        points: [Vector3<f64>; 4],
        k: f64,
        rest_length: f64,
        g: f64,
    }
    impl HungBody {
        fn spring(&self, q: &Vector6, i: usize) -> (Vector3<f64>, Vector3<f64>, f64) {
            // (force on the body, unit direction anchor -> point, stretch)
            let d = point_position(q, &self.points[i]) - self.anchors[i];
            let length = d.norm();
            let n = d / length;
            let stretch = length - self.rest_length;
            (-n * (self.k * stretch), n, stretch)
        }
        fn energy(&self, q: &Vector6, qd: &Vector6) -> f64 {
            let springs: f64 = (0..4)
                .map(|i| 0.5 * self.k * self.spring(q, i).2.powi(2))
                .sum();
            self.body.kinetic_energy(q, qd) + springs + self.body.mass * self.g * q[Z]
        }
    }
    impl SecondOrderSystem<6> for HungBody {
        fn residual(
            &mut self,
            _t: f64,
            q: &NVector<6>,
            v: &NVector<6>,
            a: &NVector<6>,
            r: &mut NVector<6>,
        ) {
            *r = self.body.inertial_forces(q, v, a) - self.body.weight(self.g);
            for i in 0..4 {
                *r -= generalised_force_at_point(q, &self.spring(q, i).0, &self.points[i]);
            }
        }
        fn iteration_matrices(
            &mut self,
            _t: f64,
            q: &NVector<6>,
            v: &NVector<6>,
            a: &NVector<6>,
            out: &mut IterationMatrices<6>,
        ) {
            let t = self.body.inertial_tangents(q, v, a);
            out.mass = t.mass;
            out.damping = t.damping;
            out.stiffness = t.stiffness;
            for i in 0..4 {
                let j = point_jacobian(q, &self.points[i]);
                let n = self.spring(q, i).1;
                // axial stiffness only; the geometric (k stretch / L) terms are left out
                out.stiffness += j.transpose() * (n * n.transpose()) * j * self.k;
            }
        }
    }

    #[test]
    fn hung_bogie_frame_conserves_energy_over_ten_seconds() {
        // Conservative system: E = T + sum k s^2/2 + m g z is a constant of the motion. Bogie
        // frame of Table 3 (500 kg; 250, 150, 300 kg m^2) hung 1 m below four anchors by springs
        // of 1e5 N/m whose rest length makes q = 0 the static equilibrium (4 k s = m g), started
        // displaced, rotated and moving. Errors are relative to the vibration energy E0 - E(0, 0).
        let body = RigidBody::new(500.0, Vector3::new(250.0, 150.0, 300.0)).unwrap();
        let corners = [(1.2, 0.9), (1.2, -0.9), (-1.2, 0.9), (-1.2, -0.9)];
        let (k, g) = (1e5, 9.81);
        let mut sys = HungBody {
            body,
            anchors: corners.map(|(x, y)| Vector3::new(x, y, 1.0)),
            points: corners.map(|(x, y)| Vector3::new(x, y, 0.0)),
            k,
            rest_length: 1.0 - body.mass * g / (4.0 * k),
            g,
        };
        let rest = Vector6::zeros();
        let mut r = Vector6::zeros();
        sys.residual(0.0, &rest, &rest, &rest, &mut r);
        assert!(r.amax() < 1e-9, "q = 0 is the equilibrium: {r}");
        let q0 = Vector6::new(0.02, -0.03, -0.02, 0.05, -0.04, 0.03);
        let v0 = Vector6::new(0.1, 0.05, -0.2, 0.3, 0.2, -0.25);
        let e0 = sys.energy(&q0, &v0);
        let vibration = e0 - sys.energy(&rest, &rest);
        let mut nm = Newmark::new(NewmarkSettings::default(), &mut sys, 0.0, &q0, &v0).unwrap();
        // least-squares trend of the energy error over the run (drift), and its largest value
        let (mut sum_t, mut sum_e, mut sum_tt, mut sum_te, mut worst) =
            (0.0, 0.0, 0.0, 0.0, 0.0f64);
        let samples = 1000;
        for i in 1..=samples {
            let t = i as f64 * 0.01;
            nm.advance_to(&mut sys, t).unwrap();
            let e = (sys.energy(nm.q(), nm.v()) - e0) / vibration;
            worst = worst.max(e.abs());
            sum_t += t;
            sum_e += e;
            sum_tt += t * t;
            sum_te += t * e;
        }
        let n = samples as f64;
        let slope = (n * sum_te - sum_t * sum_e) / (n * sum_tt - sum_t * sum_t);
        let drift = slope.abs() * 10.0;
        println!(
            "hung bogie frame, 10 s at 1e-4 s: energy trend {drift:.2e}, largest error {worst:.2e} \
             of the vibration energy {vibration:.1} J; {:?}",
            nm.statistics()
        );
        // The trapezoidal rule is symmetric: bounded O((w h)^2) error, no secular trend.
        assert!(drift < 1e-6, "trend over 10 s {drift:e}");
        assert!(worst < 1e-5, "largest error {worst:e}");
    }

    fn table3_wheelset(speed: f64) -> Wheelset {
        // Table 3: 1180 kg, Ix = Iz = 680, Iy = 73 kg m^2, r = 0.46 m
        Wheelset::new(1180.0, 680.0, 73.0, speed, 0.46).unwrap()
    }

    #[test]
    fn wheelset_equations_are_lagrange_equations_and_reduce_to_the_body_form() {
        let ws = table3_wheelset(40.0);
        let (q, qd, qdd) = (sample_q(), sample_qd(), sample_qdd());
        let spin = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, ws.nominal_spin);
        let numeric = lagrange_numeric(
            |q| ws.generalised_mass(q),
            |q, qd| ws.kinetic_energy(q, qd),
            spin,
            &q,
            &qd,
            &qdd,
        );
        let analytic = ws.inertial_forces(&q, &qd, &qdd);
        assert!(
            (numeric - analytic).amax() < 1e-4 * analytic.amax(),
            "{numeric} {analytic}"
        );
        // Axisymmetric: the general body form with theta = Omega0 t + beta gives the same forces
        // for any spin angle (here theta = 0.7 rad), so the spin angle indeed drops out.
        let body = RigidBody::new(ws.mass, Vector3::new(680.0, 73.0, 680.0)).unwrap();
        let qd_abs = qd + spin;
        assert!((body.inertial_forces(&q, &qd_abs, &qdd) - analytic).amax() < 1e-9);
        assert!((body.kinetic_energy(&q, &qd_abs) - ws.kinetic_energy(&q, &qd)).abs() < 1e-9);
        assert!(
            (ws.angular_velocity_track(&q, &qd) - angular_velocity_track(&q, &qd_abs)).amax()
                < 1e-12
        );
    }

    #[test]
    fn rolling_wheelset_contact_point_moves_with_the_rail() {
        // Pure rolling: the wheel material at r = -r0 k moves at -V i in the moving track frame,
        // exactly as the rail does, so the creepage is zero.
        let speed = 40.0;
        let ws = table3_wheelset(speed);
        let (q, qd) = (Vector6::zeros(), Vector6::zeros());
        let r = Vector3::new(0.0, 0.75, -0.46);
        assert!((ws.point_velocity(&q, &qd, &r) - Vector3::new(-speed, 0.0, 0.0)).norm() < 1e-12);
        // a rearward friction force F at the tread spins the wheel up: torque r0 F about +y
        let gen = ws.generalised_force_at_point(&q, &Vector3::new(-1000.0, 0.0, 0.0), &r);
        assert!((gen[PITCH] - 460.0).abs() < 1e-9);
        // and turns the wheelset: the left wheel (y = +0.75) pulled back yaws it left, +0.75 F
        assert!((gen[YAW] - 750.0).abs() < 1e-9);
    }

    /// A wheelset with a constant generalised roll moment (about the yawed x'' axis).
    struct TorquedWheelset {
        ws: Wheelset,
        roll_moment: f64,
    }
    impl SecondOrderSystem<6> for TorquedWheelset {
        fn residual(
            &mut self,
            _t: f64,
            q: &NVector<6>,
            v: &NVector<6>,
            a: &NVector<6>,
            r: &mut NVector<6>,
        ) {
            *r = self.ws.inertial_forces(q, v, a);
            r[ROLL] -= self.roll_moment;
        }
        fn iteration_matrices(
            &mut self,
            t: f64,
            q: &NVector<6>,
            v: &NVector<6>,
            a: &NVector<6>,
            out: &mut IterationMatrices<6>,
        ) {
            finite_difference_matrices(self, t, q, v, a, out);
        }
    }

    #[test]
    fn spinning_wheelset_precesses_at_the_gyroscopic_rate() {
        // Gyroscope with spin momentum H = Iy Omega0 under a roll moment M (any dynamics text,
        // e.g. Meriam & Kraige 7/7): steady precession psi' = -M / H with phi = 0 is an exact
        // solution of the nonlinear equations (dH/dt = M turns the axle y towards x, i.e. about -z).
        let ws = table3_wheelset(40.0);
        let spin_momentum = ws.axial_inertia * ws.nominal_spin;
        let moment = 100.0;
        let precession = -moment / spin_momentum;
        let mut sys = TorquedWheelset {
            ws,
            roll_moment: moment,
        };
        let v0 = Vector6::new(0.0, 0.0, 0.0, precession, 0.0, 0.0);
        let mut nm = Newmark::new(
            NewmarkSettings::default(),
            &mut sys,
            0.0,
            &Vector6::zeros(),
            &v0,
        )
        .unwrap();
        nm.advance_to(&mut sys, 2.0).unwrap();
        assert!(
            (nm.q()[YAW] - 2.0 * precession).abs() < 1e-12,
            "{}",
            nm.q()[YAW]
        );
        assert!(nm.q()[ROLL].abs() < 1e-12 && nm.q()[PITCH].abs() < 1e-12);

        // From rest the same moment gives nutation about that precession. Linearised
        // (I0 phi'' - H psi' = M, I0 psi'' + H phi' = 0), with w_n = H / I0:
        //   psi = -(M/H) (t - sin(w_n t)/w_n),   phi = M/(H w_n) (1 - cos(w_n t)).
        let i0 = ws.diametral_inertia;
        let wn = spin_momentum / i0;
        let mut nm = Newmark::new(
            NewmarkSettings::default(),
            &mut sys,
            0.0,
            &Vector6::zeros(),
            &Vector6::zeros(),
        )
        .unwrap();
        let amplitude = moment / (spin_momentum * wn);
        let mut worst: f64 = 0.0;
        for i in 1..=200 {
            let t = i as f64 * 0.01;
            nm.advance_to(&mut sys, t).unwrap();
            let psi = -(moment / spin_momentum) * (t - (wn * t).sin() / wn);
            let phi = amplitude * (1.0 - (wn * t).cos());
            worst = worst
                .max((nm.q()[YAW] - psi).abs())
                .max((nm.q()[ROLL] - phi).abs());
        }
        println!("gyroscopic nutation: worst error {worst:.2e} rad of amplitude {amplitude:.2e} rad, w_n = {wn:.3} rad/s");
        // the neglected nonlinear terms are O(phi) ~ 2e-3 relative: allow 0.1 % (measured 2e-4)
        assert!(
            worst < 1e-3 * amplitude,
            "error {worst:e} rad of amplitude {amplitude:e}"
        );
    }

    #[test]
    fn point_jacobian_gives_velocity_and_generalised_force() {
        let (q, qd) = (sample_q(), sample_qd());
        let p = Vector3::new(-2.0, 0.9, 0.3);
        let j = point_jacobian(&q, &p);
        assert!((j * qd - point_velocity(&q, &qd, &p)).amax() < 1e-14);
        let f = Vector3::new(-300.0, 1200.0, 5e4);
        assert!((j.transpose() * f - generalised_force_at_point(&q, &f, &p)).amax() < 1e-9);
        // wheelset: J q' + Omega0 j' x r is the material velocity
        let ws = table3_wheelset(30.0);
        let r = Vector3::new(0.01, -0.75, -0.46);
        let j_prime = track_rate_matrix(&q).column(2).into_owned();
        let v = ws.point_jacobian(&q, &r) * qd + ws.nominal_spin * j_prime.cross(&r);
        assert!((v - ws.point_velocity(&q, &qd, &r)).amax() < 1e-12);
    }

    #[test]
    fn inertial_tangents_pass_the_taylor_test() {
        // First-order Taylor remainder |g(x + d) - g(x) - T d| must shrink as |d|^2: halving d
        // divides it by 4 (independent of how T was computed).
        let body = RigidBody::new(630.0, Vector3::new(160.0, 100.0, 160.0)).unwrap();
        let (q, qd, qdd) = (sample_q(), sample_qd(), sample_qdd());
        let t = body.inertial_tangents(&q, &qd, &qdd);
        assert_eq!(t.mass, body.generalised_mass(&q));
        let g0 = body.inertial_forces(&q, &qd, &qdd);
        let dir = Vector6::new(0.3, -0.2, 0.5, 0.7, -0.4, 0.6);
        let remainder = |eps: f64, on_q: bool| {
            let d = dir * eps;
            if on_q {
                (body.inertial_forces(&(q + d), &qd, &qdd) - g0 - t.stiffness * d).norm()
            } else {
                (body.inertial_forces(&q, &(qd + d), &qdd) - g0 - t.damping * d).norm()
            }
        };
        for on_q in [true, false] {
            let ratio = remainder(1e-2, on_q) / remainder(5e-3, on_q);
            assert!((ratio - 4.0).abs() < 0.2, "on q: {on_q}, ratio {ratio}");
        }
        // Wheelset at rest in yaw and roll: the gyroscopic damping pair of the spin
        // (a rotor of spin momentum H = Iy Omega0 j turned at omega needs d(H)/dt = omega x H:
        // roll rate about x gives +H along z (yaw eq.), yaw rate about z gives -H along x (roll eq.)).
        let ws = table3_wheelset(40.0);
        let c = ws
            .inertial_tangents(&Vector6::zeros(), &Vector6::zeros(), &Vector6::zeros())
            .damping;
        let h = ws.axial_inertia * ws.nominal_spin;
        assert!((c[(ROLL, YAW)] + h).abs() < 1e-6 * h && (c[(YAW, ROLL)] - h).abs() < 1e-6 * h);
        assert!(
            (c - c.transpose()).amax() > 1.9 * h,
            "gyroscopic coupling is skew"
        );
    }

    #[test]
    fn non_physical_bodies_are_rejected_with_their_values() {
        assert_eq!(
            RigidBody::new(0.0, Vector3::new(1.0, 1.0, 1.0)),
            Err(BodyError::Mass { mass: 0.0 })
        );
        assert_eq!(
            RigidBody::new(1.0, Vector3::new(1.0, f64::NAN, 1.0))
                .unwrap_err()
                .to_string(),
            BodyError::Inertia {
                axis: 1,
                value: f64::NAN
            }
            .to_string()
        );
        assert!(matches!(
            RigidBody::new(1.0, Vector3::new(1.0, 1.0, 3.0)),
            Err(BodyError::TriangleInequality { .. })
        ));
        assert!(matches!(
            Wheelset::new(1180.0, 680.0, 73.0, 40.0, 0.0),
            Err(BodyError::Spin { .. })
        ));
        // a thin disc (Iy = Ix + Iz) is a real body
        assert!(RigidBody::new(1.0, Vector3::new(1.0, 2.0, 1.0)).is_ok());
    }
}
