//! Wheel-rail contact: the 3-D multi-point contact search, the Hertz constants and semi-axes
//! of each patch, and the normal force of the paper's eq. 6.
//!
//! # Method (docs/contact.md has the derivation and the measured accuracy)
//! The rail is a cylinder along x (its height varies only slowly, through `rail_z`), so the
//! 3-D problem reduces exactly to the y-z plane: what matters of the wheel is the lower
//! envelope of its surface of revolution projected along x. For the slice at profile
//! coordinate s (radius r(s), r' = dr/ds along the axle) of a wheel yawed by psi, the
//! envelope point is the one where the surface normal has no x component:
//!
//! ```text
//!   sin(theta) = -r' tan(psi)                    (theta: angle from the bottom of the circle)
//!   u = eta cos(psi) + r sin(theta) sin(psi)     (eta = b + s, b = axle position of the tape circle)
//!   z = -r cos(theta)
//!   x = -eta sin(psi) + r sin(theta) cos(psi)    (the longitudinal lead of the contact point)
//! ```
//!
//! Yaw-then-roll of the pose is rewritten as roll-then-yaw about the track axes with the same
//! axle direction (sin psi' = sin psi cos phi, tan phi' = tan phi / cos psi), so the roll is a
//! plain rotation of that envelope in the y-z plane. The envelope is sampled at the wheel
//! table's points (every 0.5 mm of s) within the rail head's reach, the vertical gap to a
//! precomputed rail height table (0.05 mm, upper envelope of the inclined rail) is formed,
//! and each local minimum of the gap below zero is one contact patch, refined by the root of
//! the analytic gap slope. Two minima joined by a hump that is itself below zero stay two
//! patches; the shallower is measured partly from the hump (`shared_overlap`), so that it
//! fades to zero depth as it merges with the hump instead of vanishing with its load.
//! Penetration along the normal is delta = -gap cos(gamma).
//!
//! # Sign conventions
//! Work is done per side in "side" coordinates: u = outwards (u = y on the left, -y on the
//! right), the pose mirrored accordingly; results are mapped back to the track frame.
//! The contact angle gamma is the angle of the normal to the vertical, positive towards the
//! flange: the normal force on the wheel is (0, -sin gamma, cos gamma) in side coordinates.

use std::fmt;

use nalgebra::Vector3;

use super::kik_piotrowski::{self, Section, VirtualPenetration, KIK_PIOTROWSKI};
use super::profile::{ProfileError, RailProfile, Side, WheelProfile};

mod batch;
mod gap_bound;
mod minima_window;
mod strips;

pub use strips::window::StripWindow;
pub use strips::{StripCut, StripRule};

/// Everything fixed about a wheel on its rail (Table 3 of the paper unless noted).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactGeometry {
    /// Track gauge between the gauge faces, measured 14 mm below the rail top, m (1.435).
    pub gauge: f64,
    /// Rail inclination towards the track centre, rad (Table 3: 0.05, i.e. about 1:20).
    pub rail_inclination: f64,
    /// Distance between the flange backs of the wheelset, m (1.360).
    pub flange_back_spacing: f64,
    /// Wheel radius at the tape circle, m (Table 3: 0.46).
    pub nominal_radius: f64,
    /// Young's modulus of wheel and rail steel, Pa (210e9).
    pub young_modulus: f64,
    /// Poisson's ratio of steel (0.28: the value of the Manchester benchmark / CONTACT input,
    /// within the 0.27..0.30 of rail steels; 0.3 changes K_h by 1%).
    pub poisson_ratio: f64,
}

impl Default for ContactGeometry {
    fn default() -> Self {
        ContactGeometry {
            gauge: 1.435,
            rail_inclination: 0.05,
            flange_back_spacing: 1.360,
            nominal_radius: 0.46,
            young_modulus: 210e9,
            poisson_ratio: 0.28,
        }
    }
}

/// The wheelset centre relative to the track frame.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WheelsetPose {
    /// Lateral displacement, m (positive left).
    pub y: f64,
    /// Height of the wheelset centre above the nominal rail-top plane, m (about r0 at rest).
    pub z: f64,
    /// Roll, rad (positive lifts the left wheel).
    pub roll: f64,
    /// Yaw, rad (positive turns the front to the left).
    pub yaw: f64,
}

/// The sines and cosines of a pose's roll and yaw, from which each wheel's frame is built: a
/// caller that has them (the wagon's body kinematics, `bodies::Trig`, the same `sin_cos` of
/// the same angles) passes them, so that the two wheels of a wheelset share one evaluation
/// (the right wheel's frame is the mirror: sin(-x) = -sin x, cos(-x) = cos x).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseTrig {
    /// sin and cos of [`WheelsetPose::roll`], 1.
    pub sin_roll: f64,
    pub cos_roll: f64,
    /// sin and cos of [`WheelsetPose::yaw`], 1.
    pub sin_yaw: f64,
    pub cos_yaw: f64,
}

impl PoseTrig {
    /// The pose's own roll and yaw, sine and cosine.
    #[inline]
    pub fn of(pose: &WheelsetPose) -> PoseTrig {
        let (sin_roll, cos_roll) = pose.roll.sin_cos();
        let (sin_yaw, cos_yaw) = pose.yaw.sin_cos();
        PoseTrig {
            sin_roll,
            cos_roll,
            sin_yaw,
            cos_yaw,
        }
    }

    /// The four values' bits (NaN poses compare too).
    pub fn bits(&self) -> [u64; 4] {
        [self.sin_roll, self.cos_roll, self.sin_yaw, self.cos_yaw].map(f64::to_bits)
    }
}

/// One contact patch of a wheel on its rail.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPatch {
    /// Penetration along the normal, m, > 0.
    pub penetration: f64,
    /// Contact point, track frame, relative to the wheelset centre, m.
    pub point: Vector3<f64>,
    /// Unit normal, track frame, direction of the normal force on the wheel.
    pub normal: Vector3<f64>,
    /// Unit tangent of the contact frame along the rail (rolling direction).
    pub longitudinal: Vector3<f64>,
    /// Unit tangent, normal x longitudinal.
    pub lateral: Vector3<f64>,
    /// Angle of the normal to the vertical, rad, positive towards the flange.
    pub contact_angle: f64,
    /// Wheel radius at the contact point, m.
    pub rolling_radius: f64,
    /// Hertz semi-axis along the rolling direction, m.
    pub semi_axis_a: f64,
    /// Hertz semi-axis across, m.
    pub semi_axis_b: f64,
    /// K_h in N = K_h delta^1.5, N/m^1.5.
    pub hertz_stiffness: f64,
    /// Lateral coordinate of the contact point on the wheel profile (from the tape circle,
    /// positive outwards), m.
    pub wheel_y: f64,
    /// Peak pressure over the mean pressure of the ellipse (a, b): 1.5 for Hertz; for a
    /// non-Hertzian patch, its own (the ellipse then only carries the area and width).
    pub peak_pressure_factor: f64,
}

impl Default for ContactPatch {
    fn default() -> Self {
        ContactPatch {
            penetration: 0.0,
            point: Vector3::zeros(),
            normal: Vector3::z(),
            longitudinal: Vector3::x(),
            lateral: Vector3::y(),
            contact_angle: 0.0,
            rolling_radius: 0.0,
            semi_axis_a: 0.0,
            semi_axis_b: 0.0,
            hertz_stiffness: 0.0,
            wheel_y: 0.0,
            peak_pressure_factor: 1.5,
        }
    }
}

impl ContactPatch {
    /// Elastic (Hertz) normal force at this patch's penetration, N.
    pub fn hertz_force(&self) -> f64 {
        normal_force(self.hertz_stiffness, 0.0, self.penetration, 0.0)
    }

    /// Peak pressure at this patch's penetration, Pa: Hertz's p0 = 3 N / (2 pi a b), or the
    /// non-Hertzian patch's own.
    pub fn peak_pressure(&self) -> f64 {
        let ab = self.semi_axis_a * self.semi_axis_b;
        if ab > 0.0 {
            self.peak_pressure_factor * self.hertz_force() / (std::f64::consts::PI * ab)
        } else {
            0.0
        }
    }
}

/// At most this many patches per wheel (tread, flange root, flange).
pub const MAX_PATCHES: usize = 3;

/// Passes of the fixed point that calibrates the semi-Hertzian virtual penetration.
const CALIBRATION_PASSES: usize = 2;

/// How the normal problem of each patch is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NormalModel {
    /// Hertz with the curvatures at the deepest point (the paper's eq. 6): an ellipse.
    #[default]
    Hertz,
    /// A non-Hertzian patch from the real gap around the deepest point: Kik and Piotrowski's
    /// method (`kik_piotrowski.rs`) with the virtual penetration calibrated on Hertz for the
    /// ellipse equivalent to the gap, so that it is Hertz for a gap of constant curvatures.
    /// For conformal contact (worn profiles, the flange root), where the curvature changes
    /// across the patch or vanishes. Force still by eq. 6, K_h = N(delta) / delta^1.5.
    SemiHertzian,
    /// Strips at fixed points of the wheel profile, each loaded by its own interpenetration
    /// with Hertz's stiffness for its curvatures (`contact/strips.rs`): the total force is
    /// continuous in the pose however the contact splits or merges, and equals Hertz's for
    /// a gap of constant curvatures.
    Strips,
}

/// The contact patches of one wheel; `patch[..count]` are valid.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Patches {
    /// Number of valid patches (0 for a lifted wheel).
    pub count: usize,
    /// The patches, ordered by wheel profile coordinate (flange first).
    pub patch: [ContactPatch; MAX_PATCHES],
}

impl Patches {
    /// The valid patches.
    pub fn as_slice(&self) -> &[ContactPatch] {
        &self.patch[..self.count]
    }
}

/// Why the contact model could not be built.
#[derive(Debug, Clone, PartialEq)]
pub enum ContactError {
    /// A geometry or material constant is not finite or out of its physical range.
    Parameter {
        /// Field of [`ContactGeometry`].
        name: &'static str,
        /// The value given.
        value: f64,
        /// Allowed range, as text.
        allowed: &'static str,
    },
    /// A profile file was rejected.
    Profile(ProfileError),
    /// The rail profile has no point 14 mm below its top on the gauge side.
    NoGaugePoint {
        /// Rail profile name.
        rail: String,
    },
}

impl fmt::Display for ContactError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ContactError::Parameter {
                name,
                value,
                allowed,
            } => write!(f, "contact geometry: {name} = {value} is outside {allowed}"),
            ContactError::Profile(e) => write!(f, "{e}"),
            ContactError::NoGaugePoint { rail } => write!(
                f,
                "rail profile {rail}: no gauge-face point 14 mm below the rail top to place it at the gauge"
            ),
        }
    }
}

impl std::error::Error for ContactError {}

impl From<ProfileError> for ContactError {
    fn from(e: ProfileError) -> Self {
        ContactError::Profile(e)
    }
}

/// Normal force of the paper's eq. 6 (magnitude, compressive positive), N:
///
/// ```text
///   N = K_h delta^1.5 + C ddelta/dt |delta|   for delta > 0,   N = max(N, 0)
/// ```
///
/// never tensile: a lifted wheel (delta <= 0) or a fast separation gives N = 0.
/// `hertz_stiffness` N/m^1.5, `damping` C in N s/m^2, `penetration` m, `penetration_rate` m/s.
pub fn normal_force(
    hertz_stiffness: f64,
    damping: f64,
    penetration: f64,
    penetration_rate: f64,
) -> f64 {
    // Also rejects NaN.
    if penetration.is_nan() || penetration <= 0.0 {
        return 0.0;
    }
    let n = hertz_stiffness * penetration * penetration.sqrt()
        + damping * penetration_rate * penetration;
    if n > 0.0 {
        n
    } else {
        0.0
    }
}

/// Dimensionless Hertz factors for a curvature ratio rho = B'/A' >= 1 (A' the smaller
/// relative curvature), with E* = E / (2 (1 - nu^2)) for two equal bodies:
///
/// ```text
///   a_major = (3 P / (E* A'))^(1/3) alpha(rho),  a_minor = (3 P / (E* A'))^(1/3) beta(rho)
///   delta   = (3 P / E*)^(2/3) A'^(1/3) kappa(rho)     =>  K_h = E*/3 A'^(-1/2) kappa^(-3/2)
/// ```
///
/// from Johnson, Contact Mechanics (1985) sect. 4.2: with e the eccentricity and K, E the
/// complete elliptic integrals of modulus e,
/// rho = ((1/(1-e^2)) E - K) / (K - E), a^3 = 3 P (K - E) / (2 pi E* e^2 A'),
/// delta = 3 P K / (2 pi a E*).
#[derive(Debug, Clone)]
struct HertzTable {
    alpha: Vec<f64>,
    beta: Vec<f64>,
    kappa: Vec<f64>,
}

/// ln(rho) spacing and range of the Hertz table: rho in [1, e^HERTZ_LN_MAX].
const HERTZ_NODES: usize = 600;
const HERTZ_LN_MAX: f64 = 9.0;

/// Complete elliptic integrals K(m), E(m) of parameter m = e^2 by the AGM.
fn elliptic_ke(m: f64) -> (f64, f64) {
    let mut a = 1.0f64;
    let mut b = (1.0 - m).sqrt();
    let mut c2_sum = 0.5 * m; // sum 2^(n-1) c_n^2, c_0^2 = m
    let mut pow = 0.5;
    for _ in 0..40 {
        let an = 0.5 * (a + b);
        let bn = (a * b).sqrt();
        let cn = 0.5 * (a - b);
        pow *= 2.0;
        c2_sum += pow * cn * cn;
        a = an;
        b = bn;
        if cn.abs() < 1e-17 {
            break;
        }
    }
    let k = std::f64::consts::PI / (2.0 * a);
    (k, k * (1.0 - c2_sum))
}

/// (alpha, beta, kappa) for eccentricity^2 m.
fn hertz_factors(m: f64) -> (f64, f64, f64, f64) {
    let pi = std::f64::consts::PI;
    if m < 1e-8 {
        return (1.0, 0.5, 0.5, 0.5);
    }
    let (k, e) = elliptic_ke(m);
    let rho = (e / (1.0 - m) - k) / (k - e);
    let alpha = ((k - e) / (2.0 * pi * m)).cbrt();
    let beta = alpha * (1.0 - m).sqrt();
    let kappa = k / (2.0 * pi * alpha);
    (rho, alpha, beta, kappa)
}

impl HertzTable {
    fn new() -> Self {
        let mut t = HertzTable {
            alpha: Vec::with_capacity(HERTZ_NODES),
            beta: Vec::with_capacity(HERTZ_NODES),
            kappa: Vec::with_capacity(HERTZ_NODES),
        };
        for i in 0..HERTZ_NODES {
            let rho = (HERTZ_LN_MAX * i as f64 / (HERTZ_NODES - 1) as f64).exp();
            // rho(e^2) increases monotonically from 1: bisection on m = e^2.
            let (mut lo, mut hi) = (0.0f64, 1.0f64 - 1e-15);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if hertz_factors(mid).0 < rho {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let (_, a, b, k) = hertz_factors(0.5 * (lo + hi));
            t.alpha.push(a);
            t.beta.push(b);
            t.kappa.push(k);
        }
        t
    }

    /// Interpolated kappa alone at rho >= 1 (the same bits as [`HertzTable::at`]).
    #[inline]
    fn kappa_at(&self, rho: f64) -> f64 {
        let x = (rho.max(1.0).ln() / HERTZ_LN_MAX * (HERTZ_NODES - 1) as f64)
            .min((HERTZ_NODES - 1) as f64 - 1e-9);
        let (i, fi) = table_index(x);
        let f = x - fi;
        self.kappa[i] + f * (self.kappa[i + 1] - self.kappa[i])
    }

    /// Interpolated (alpha, beta, kappa) at rho >= 1 (clamped to the table).
    fn at(&self, rho: f64) -> (f64, f64, f64) {
        let x = (rho.max(1.0).ln() / HERTZ_LN_MAX * (HERTZ_NODES - 1) as f64)
            .min((HERTZ_NODES - 1) as f64 - 1e-9);
        let (i, fi) = table_index(x);
        let f = x - fi;
        let l = |v: &Vec<f64>| v[i] + f * (v[i + 1] - v[i]);
        (l(&self.alpha), l(&self.beta), l(&self.kappa))
    }
}

/// `(x as usize, x as usize as f64)` for a table coordinate x in [0, 2^31) or NaN (0), the
/// same values through i32 (the unsigned conversions take several instructions each on
/// x86_64; the table lookups run tens of times per wheel and residual, issue 14).
#[inline(always)]
fn table_index(x: f64) -> (usize, f64) {
    let i = (x as i32).max(0);
    (i as usize, i as f64)
}

/// The Hertz solution of one contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hertz {
    /// K_h in N = K_h delta^1.5, N/m^1.5.
    pub stiffness: f64,
    /// Semi-axis along the direction of curvature sum `a_curv` (rolling), m.
    pub semi_axis_a: f64,
    /// Semi-axis along the direction of `b_curv` (lateral), m.
    pub semi_axis_b: f64,
}

/// Smallest relative curvature allowed, 1/m: a conformal (or slightly concave) lateral
/// mismatch is treated as a 50 m radius, so the ellipse stays finite (documented limitation).
const MIN_CURVATURE: f64 = 0.01;

/// Hertz's stiffness K_h alone (as [`hertz_with`] computes it, the same bits), N/m^1.5.
#[inline]
fn hertz_stiffness(table: &HertzTable, a_curv: f64, b_curv: f64, e_star: f64) -> f64 {
    let a_c = a_curv.max(MIN_CURVATURE);
    let b_c = b_curv.max(MIN_CURVATURE);
    let (small, rho) = if a_c <= b_c {
        (a_c, b_c / a_c)
    } else {
        (b_c, a_c / b_c)
    };
    let kappa = table.kappa_at(rho);
    e_star / 3.0 / (small.sqrt() * kappa * kappa.sqrt())
}

/// Hertz stiffness and semi-axes for the relative curvatures `a_curv = (1/R1x + 1/R2x)/2`
/// (rolling direction) and `b_curv` (lateral), 1/m, effective modulus `e_star` Pa, at
/// penetration `delta` m.
fn hertz_with(table: &HertzTable, a_curv: f64, b_curv: f64, e_star: f64, delta: f64) -> Hertz {
    hertz_shape(table, a_curv, b_curv, e_star).at(e_star, delta)
}

/// What [`hertz_with`] computes from the curvatures before the penetration enters: the
/// smaller (clamped) relative curvature, which axis it lies across, the semi-axis factors
/// and K_h (the same bits as [`hertz_stiffness`]).
#[derive(Debug, Clone, Copy)]
struct HertzShape {
    small: f64,
    major_along_a: bool,
    alpha: f64,
    beta: f64,
    stiffness: f64,
}

#[inline]
fn hertz_shape(table: &HertzTable, a_curv: f64, b_curv: f64, e_star: f64) -> HertzShape {
    let a_c = a_curv.max(MIN_CURVATURE);
    let b_c = b_curv.max(MIN_CURVATURE);
    let (small, rho) = if a_c <= b_c {
        (a_c, b_c / a_c)
    } else {
        (b_c, a_c / b_c)
    };
    let (alpha, beta, kappa) = table.at(rho);
    HertzShape {
        small,
        major_along_a: a_c <= b_c,
        alpha,
        beta,
        stiffness: e_star / 3.0 / (small.sqrt() * kappa * kappa.sqrt()),
    }
}

impl HertzShape {
    /// The Hertz solution at penetration `delta`, m.
    #[inline]
    fn at(&self, e_star: f64, delta: f64) -> Hertz {
        let d = delta.max(0.0);
        let load = self.stiffness * d * d.sqrt();
        let scale = (3.0 * load / (e_star * self.small)).cbrt();
        let (major, minor) = (scale * self.alpha, scale * self.beta);
        // The major axis lies along the direction of the smaller curvature.
        let (semi_axis_a, semi_axis_b) = if self.major_along_a {
            (major, minor)
        } else {
            (minor, major)
        };
        Hertz {
            stiffness: self.stiffness,
            semi_axis_a,
            semi_axis_b,
        }
    }
}

/// Hertz solution for two bodies of the same elastic material: relative curvatures
/// `a_curv`, `b_curv` (1/m, half the sums of the principal curvatures along and across the
/// rolling direction), Young's modulus `e` Pa, Poisson ratio `nu`, penetration `delta` m.
/// Builds the elliptic-integral table: for repeated use, [`WheelRailContact`] keeps one.
pub fn hertz(a_curv: f64, b_curv: f64, e: f64, nu: f64, delta: f64) -> Hertz {
    hertz_with(
        &HertzTable::new(),
        a_curv,
        b_curv,
        e / (2.0 * (1.0 - nu * nu)),
        delta,
    )
}

/// The wheel's profile sampled along s for the contact search.
#[derive(Debug, Clone)]
struct WheelTable {
    s0: f64,
    ds: f64,
    radius: Vec<f64>,
    /// dr/ds (negative on the flange).
    radius_slope: Vec<f64>,
    /// Signed curvature of the profile curve z(s), 1/m (positive: convex towards the rail).
    curvature: Vec<f64>,
    /// Whether the sample may touch the rail (slope below 80 degrees: not the flange back).
    contactable: Vec<bool>,
}

impl WheelTable {
    /// Cubic Hermite on the samples' radius and slope at continuous `s` (m): the sample
    /// index and fraction, and r, dr/ds, d2r/ds2 (exact to O(ds^4) in r).
    #[inline(always)]
    fn hermite(&self, s: f64) -> (usize, f64, f64, f64, f64) {
        let n = self.radius.len();
        let x = ((s - self.s0) / self.ds).clamp(0.0, (n - 1) as f64 - 1e-9);
        let (i, fi) = table_index(x);
        let t = x - fi;
        let h = self.ds;
        let (p0, p1) = (self.radius[i], self.radius[i + 1]);
        let (m0, m1) = (self.radius_slope[i] * h, self.radius_slope[i + 1] * h);
        let t2 = t * t;
        let t3 = t2 * t;
        let r = (2.0 * t3 - 3.0 * t2 + 1.0) * p0
            + (t3 - 2.0 * t2 + t) * m0
            + (-2.0 * t3 + 3.0 * t2) * p1
            + (t3 - t2) * m1;
        let dr = ((6.0 * t2 - 6.0 * t) * p0
            + (3.0 * t2 - 4.0 * t + 1.0) * m0
            + (-6.0 * t2 + 6.0 * t) * p1
            + (3.0 * t2 - 2.0 * t) * m1)
            / h;
        let d2r = ((12.0 * t - 6.0) * p0
            + (6.0 * t - 4.0) * m0
            + (-12.0 * t + 6.0) * p1
            + (6.0 * t - 2.0) * m1)
            / (h * h);
        (i, t, r, dr, d2r)
    }

    /// Radius, dr/ds and profile curvature at continuous `s` (m): the Hermite radius and
    /// slope, curvature linear between the samples.
    #[inline(always)]
    fn at(&self, s: f64) -> (f64, f64, f64) {
        let (i, t, r, dr, _) = self.hermite(s);
        let k = self.curvature[i] + t * (self.curvature[i + 1] - self.curvature[i]);
        (r, dr, k)
    }

    /// Radius, dr/ds and d2r/ds2 of the Hermite wheel at `s`.
    #[inline(always)]
    fn at2(&self, s: f64) -> (f64, f64, f64) {
        let (_, _, r, dr, d2r) = self.hermite(s);
        (r, dr, d2r)
    }
}

/// The inclined rail's height over u (side coordinates), upper envelope, with its curvature.
#[derive(Debug, Clone)]
struct RailTable {
    u0: f64,
    du: f64,
    inv_du: f64,
    z: Vec<f64>,
    /// dz/du at the nodes (Hermite interpolation where moderate).
    slope: Vec<f64>,
    curvature: Vec<f64>,
    /// u range where the rail exists.
    u_lo: f64,
    u_hi: f64,
    /// u of the rail top (highest point).
    u_top: f64,
}

/// Rail table slopes up to this use cubic Hermite interpolation (steeper: linear).
const HERMITE_MAX_SLOPE: f64 = 20.0;

/// Height used where there is no rail, m (far below anything a wheel reaches).
const NO_RAIL: f64 = -1.0;

/// Half-width over which the profiles' curvatures are averaged for the Hertz solution, m:
/// a sixth of the lateral semi-axis of a tread patch under the static wheel load (~6 mm):
/// enough to make K_h continuous across the arc joints, small against the gauge corner's R13
/// (3 mm blurred it: peak pressures of the Manchester cases at the R80/R13 joint fell by 18 %).
const CURVATURE_AVERAGING: f64 = 1e-3;

/// Moving average of `values` over +-`half` nodes, over the nodes where `valid` holds (the
/// others keep their value and do not enter the averages). O(n) with a prefix sum.
fn average_curvature(values: &mut [f64], valid: impl Fn(usize) -> bool, half: usize) {
    let n = values.len();
    let mut sum = vec![0.0; n + 1];
    let mut count = vec![0usize; n + 1];
    for i in 0..n {
        let ok = valid(i);
        sum[i + 1] = sum[i] + if ok { values[i] } else { 0.0 };
        count[i + 1] = count[i] + usize::from(ok);
    }
    for (i, value) in values.iter_mut().enumerate() {
        if !valid(i) {
            continue;
        }
        let (lo, hi) = (i.saturating_sub(half), (i + half + 1).min(n));
        let k = count[hi] - count[lo];
        if k > 0 {
            *value = (sum[hi] - sum[lo]) / k as f64;
        }
    }
}

impl RailTable {
    /// Linear interpolation: the scan's samples only choose where to refine.
    #[inline]
    fn height_linear(&self, u: f64) -> f64 {
        let x = (u - self.u0) * self.inv_du;
        if x.is_nan() || x < 0.0 || x >= (self.z.len() - 1) as f64 {
            return NO_RAIL;
        }
        let (i, fi) = table_index(x);
        let t = x - fi;
        self.z[i] + t * (self.z[i + 1] - self.z[i])
    }

    #[inline]
    fn height(&self, u: f64) -> f64 {
        let x = (u - self.u0) * self.inv_du;
        if x.is_nan() || x < 0.0 || x >= (self.z.len() - 1) as f64 {
            return NO_RAIL;
        }
        let (i, fi) = table_index(x);
        let t = x - fi;
        let (z0, z1) = (self.z[i], self.z[i + 1]);
        let (m0, m1) = (self.slope[i], self.slope[i + 1]);
        if m0.abs() < HERMITE_MAX_SLOPE && m1.abs() < HERMITE_MAX_SLOPE {
            // Cubic Hermite: the linear interpolant's error h^2 z''/8 reaches 0.1 um on the
            // gauge corner at 60 degrees, enough to split one minimum into two.
            let d = z1 - z0;
            let (m0, m1) = (m0 * self.du, m1 * self.du);
            z0 + t * (m0 + t * ((3.0 * d - 2.0 * m0 - m1) + t * (m0 + m1 - 2.0 * d)))
        } else {
            z0 + t * (z1 - z0)
        }
    }

    /// Height and dz/du, the same interpolation as [`RailTable::height`].
    #[inline(always)]
    fn height_d(&self, u: f64) -> (f64, f64) {
        let x = (u - self.u0) * self.inv_du;
        if x.is_nan() || x < 0.0 || x >= (self.z.len() - 1) as f64 {
            return (NO_RAIL, 0.0);
        }
        let (i, fi) = table_index(x);
        let t = x - fi;
        let (z0, z1) = (self.z[i], self.z[i + 1]);
        let (m0, m1) = (self.slope[i], self.slope[i + 1]);
        if m0.abs() < HERMITE_MAX_SLOPE && m1.abs() < HERMITE_MAX_SLOPE {
            let d = z1 - z0;
            let (m0, m1) = (m0 * self.du, m1 * self.du);
            let (c2, c3) = (3.0 * d - 2.0 * m0 - m1, m0 + m1 - 2.0 * d);
            (
                z0 + t * (m0 + t * (c2 + t * c3)),
                (m0 + t * (2.0 * c2 + 3.0 * t * c3)) * self.inv_du,
            )
        } else {
            (z0 + t * (z1 - z0), (z1 - z0) * self.inv_du)
        }
    }

    /// [`RailTable::height`] and [`RailTable::curvature_at`] at `u` from one location of `u` in
    /// the table, bit for bit the same values (the strip contact's lookup is now
    /// `batch::Lanes::height_curvature`, tested against this).
    #[cfg(test)]
    fn height_curvature(&self, u: f64) -> (f64, f64) {
        let x = (u - self.u0) * self.inv_du;
        let last = (self.z.len() - 1) as f64;
        if x.is_nan() || x < 0.0 || x >= last {
            return (NO_RAIL, self.curvature_at(u));
        }
        let (i, fi) = table_index(x);
        let t = x - fi;
        let (z0, z1) = (self.z[i], self.z[i + 1]);
        let (m0, m1) = (self.slope[i], self.slope[i + 1]);
        let z = if m0.abs() < HERMITE_MAX_SLOPE && m1.abs() < HERMITE_MAX_SLOPE {
            let d = z1 - z0;
            let (m0, m1) = (m0 * self.du, m1 * self.du);
            z0 + t * (m0 + t * ((3.0 * d - 2.0 * m0 - m1) + t * (m0 + m1 - 2.0 * d)))
        } else {
            z0 + t * (z1 - z0)
        };
        // `curvature_at`'s clamp, which inside the table moves x only within 1e-9 of its end.
        let (i, t) = if x <= last - 1e-9 {
            (i, t)
        } else {
            let xc = last - 1e-9;
            (xc as usize, xc - (xc as usize) as f64)
        };
        let (k0, k1) = (self.curvature[i], self.curvature[i + 1]);
        (z, k0 + t * (k1 - k0))
    }

    /// The (averaged) rail curvature at `u`, 1/m, interpolated linearly between the nodes: the
    /// nearest node's value stepped every 0.05 mm, and on the conformal flange root, where the
    /// lateral relative curvature is a small difference, each step moved K_h by up to 300 N in
    /// a picometre of wheelset motion (seen by the rail-flexibility continuity test).
    fn curvature_at(&self, u: f64) -> f64 {
        let x = ((u - self.u0) * self.inv_du).clamp(0.0, (self.z.len() - 1) as f64 - 1e-9);
        let (i, fi) = table_index(x);
        let t = x - fi;
        self.curvature[i] + t * (self.curvature[i + 1] - self.curvature[i])
    }
}

/// The lowest point of a wheel relative to its rail (see [`WheelRailContact::min_gap`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GapPoint {
    /// Vertical gap, m (negative: penetration).
    pub gap: f64,
    /// Contact angle there, rad (positive towards the flange).
    pub contact_angle: f64,
    /// Wheel radius there, m.
    pub rolling_radius: f64,
    /// Profile coordinate on the wheel, m.
    pub wheel_y: f64,
}

/// How far a wheel's flange has climbed its rail (for the derailment check).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlangeClimb {
    /// Height of the flange tip above the rail top, m: about -0.028 in normal running;
    /// reaching 0 means the flange tip is at the crown level.
    pub tip_height: f64,
    /// Lateral distance of the flange tip past the rail top towards the field side, m:
    /// negative in normal running (the flange is inboard), positive once the tip has passed
    /// over the crown: the wheel is derailing.
    pub tip_past_crown: f64,
}

/// Wheel-on-rail contact of one wheel profile on one rail profile, the same on both sides
/// (mirrored), built once.
#[derive(Debug, Clone)]
pub struct WheelRailContact {
    geometry: ContactGeometry,
    wheel: WheelTable,
    rail: RailTable,
    /// Axle coordinate of the tape circle from the wheelset centre, m.
    tape_offset: f64,
    /// Lateral position of the flange tip on the profile, m.
    flange_tip: f64,
    e_star: f64,
    hertz: HertzTable,
    /// Where on the wheel the minima that can touch lie, over (lateral shift, roll).
    range: RangeTable,
    /// The normal problem's solution method.
    normal_model: NormalModel,
    /// The wheel cut into strips for `NormalModel::Strips`.
    strips: strips::StripTable,
    /// The tables of the batched gap evaluation (`contact/batch.rs`).
    lanes: batch::Lanes,
    /// How a sampled minimum is refined (`Refine::Bracketed` is the reference).
    refine: Refine,
}

/// How a sampled local minimum of the gap is refined to the root of its slope.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Refine {
    /// Illinois regula falsi on the analytic slope over the half-stride bracket on the side
    /// of the lower neighbour, to 0.1 um in s (issue 5; the reference of issue 14), and the
    /// patch's normal from the contact angle's sin and cos.
    Bracketed,
    /// Newton from the vertex of the parabola through the three samples, with its curvature,
    /// then secant steps on the analytic slope until the step is below 10 nm; the bracketed
    /// search where a step leaves the samples' interval, the gap's curvature near the root is
    /// not within a factor of two of the samples' mean, or the root is not on the bracketed
    /// search's side (issue 14: a third of the slope evaluations; docs/contact.md); the
    /// patch's normal without trigonometry (`EnvelopePoint::contact_normal`).
    #[default]
    FromVertex,
}

/// A sampled local minimum is refined when its parabola estimate is below this, m: the
/// parabola through 1-mm samples can miss the true minimum by tens of um on the flange.
const PARABOLA_MARGIN: f64 = 300e-6;
/// The scan visits every SCAN_STRIDE-th wheel sample (0.5 mm apart at 1). A stride of 3
/// (1.5 mm) passed the grid-of-poses test but, in the wagon on grade 1 dissimilar track at
/// 40 m/s, missed a yawed flange contact until it was deep (a 94 kN jump in the lateral force
/// at t = 0.604 s that no Newton iteration could absorb); the dense scan costs ~1.5x.
const SCAN_STRIDE: usize = 1;
/// Samples the scan evaluates per pass (0.5 mm each: the range table's window is 30-70
/// samples, the rail head's whole reach ~180 at small yaw).
const SCAN_CHUNK: usize = 64;
/// Wheel sample spacing along s, m.
const WHEEL_STEP: f64 = 0.5e-3;
/// Rail table spacing along u, m.
const RAIL_STEP: f64 = 0.05e-3;
/// Level below the rail top at which the gauge is measured, m (EN 13848-1, 14 mm).
const GAUGE_DEPTH: f64 = 0.014;

fn check(
    name: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    allowed: &'static str,
) -> Result<(), ContactError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(ContactError::Parameter {
            name,
            value,
            allowed,
        })
    }
}

impl WheelRailContact {
    /// Builds the tables for `wheel` on `rail` with `geometry` (about 10 ms).
    pub fn new(
        wheel: &WheelProfile,
        rail: &RailProfile,
        geometry: &ContactGeometry,
    ) -> Result<Self, ContactError> {
        let g = geometry;
        check("gauge", g.gauge, 0.5, 2.5, "[0.5, 2.5] m")?;
        check(
            "rail_inclination",
            g.rail_inclination,
            -0.2,
            0.2,
            "[-0.2, 0.2] rad",
        )?;
        check(
            "flange_back_spacing",
            g.flange_back_spacing,
            0.4,
            g.gauge,
            "[0.4 m, gauge]",
        )?;
        check("nominal_radius", g.nominal_radius, 0.1, 2.0, "[0.1, 2] m")?;
        check(
            "young_modulus",
            g.young_modulus,
            1e9,
            1e13,
            "[1e9, 1e13] Pa",
        )?;
        check("poisson_ratio", g.poisson_ratio, 0.0, 0.499, "[0, 0.499]")?;

        // Wheel samples.
        let wp = wheel.profile();
        let (s_lo, s_hi) = wp.y_range();
        let n = ((s_hi - s_lo) / WHEEL_STEP).floor() as usize + 1;
        let mut w = WheelTable {
            s0: s_lo,
            ds: WHEEL_STEP,
            radius: Vec::with_capacity(n),
            radius_slope: Vec::with_capacity(n),
            curvature: Vec::with_capacity(n),
            contactable: Vec::with_capacity(n),
        };
        let max_slope = 80f64.to_radians().tan();
        for i in 0..n {
            let s = (s_lo + i as f64 * WHEEL_STEP).min(s_hi);
            let p = wp.at_y(s).unwrap_or(crate::model::profile::ProfilePoint {
                y: s,
                z: 0.0,
                slope: f64::INFINITY,
                curvature: 0.0,
            });
            let ok = p.slope.is_finite() && p.slope.abs() < max_slope;
            w.radius.push(g.nominal_radius - p.z);
            w.radius_slope.push(if ok { -p.slope } else { 0.0 });
            w.curvature.push(if ok { p.curvature } else { 0.0 });
            w.contactable.push(ok);
        }

        // Rail: sample, incline, place at the gauge, tabulate the upper envelope.
        let rp = rail.profile();
        let m = (rp.length() / 0.02e-3).ceil() as usize;
        let (sn, cs) = g.rail_inclination.sin_cos();
        let pts: Vec<(f64, f64, f64)> = rp
            .sample_parameter(m)
            .iter()
            .map(|p| (p.y * cs - p.z * sn, p.y * sn + p.z * cs, p.curvature))
            .collect();
        let (mut top_u, mut top_z) = (0.0, f64::NEG_INFINITY);
        for p in &pts {
            if p.1 > top_z {
                top_z = p.1;
                top_u = p.0;
            }
        }
        let level = top_z - GAUGE_DEPTH;
        let mut gauge_u = f64::INFINITY;
        for s in pts.windows(2) {
            let (a, b) = (s[0], s[1]);
            if (a.1 - level) * (b.1 - level) <= 0.0 && a.1 != b.1 {
                let f = (level - a.1) / (b.1 - a.1);
                gauge_u = gauge_u.min(a.0 + f * (b.0 - a.0));
            }
        }
        if !gauge_u.is_finite() || gauge_u > top_u {
            return Err(ContactError::NoGaugePoint {
                rail: rp.name().to_string(),
            });
        }
        let shift = 0.5 * g.gauge - gauge_u;
        let pts: Vec<(f64, f64, f64)> = pts
            .iter()
            .map(|p| (p.0 + shift, p.1 - top_z, p.2))
            .collect();
        let u_lo = pts.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
        let u_hi = pts.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
        let u0 = u_lo - 2.0 * RAIL_STEP;
        let nodes = ((u_hi - u0) / RAIL_STEP).ceil() as usize + 3;
        let mut rt = RailTable {
            u0,
            du: RAIL_STEP,
            inv_du: 1.0 / RAIL_STEP,
            z: vec![NO_RAIL; nodes],
            slope: vec![f64::INFINITY; nodes],
            curvature: vec![0.0; nodes],
            u_lo,
            u_hi,
            u_top: top_u + shift,
        };
        for s in pts.windows(2) {
            let (a, b) = if s[0].0 <= s[1].0 {
                (s[0], s[1])
            } else {
                (s[1], s[0])
            };
            let i0 = ((a.0 - u0) / RAIL_STEP).ceil().max(0.0) as usize;
            let i1 = (((b.0 - u0) / RAIL_STEP).floor() as usize).min(nodes - 1);
            for i in i0..=i1 {
                let u = u0 + i as f64 * RAIL_STEP;
                let f = if b.0 > a.0 {
                    (u - a.0) / (b.0 - a.0)
                } else {
                    0.5
                };
                let z = a.1.max(b.1).min(a.1 + f * (b.1 - a.1)).max(a.1.min(b.1));
                if z > rt.z[i] {
                    rt.z[i] = z;
                    rt.slope[i] = if b.0 > a.0 {
                        (b.1 - a.1) / (b.0 - a.0)
                    } else {
                        f64::INFINITY
                    };
                    rt.curvature[i] = a.2 + f * (b.2 - a.2);
                }
            }
        }

        // Hertz takes the curvature at the contact point, but the rail head is a chain of arcs
        // whose curvature jumps at the joints (UIC60's R300 -> R80 -> R13): a contact point
        // crossing a joint changed K_h in one step (a 21 % jump, 6.6 kN, seen in the wagon on
        // grade 1 at t = 1.7029 s with h = 2.5e-5 s, which broke the time-step convergence of
        // the peak normal force). A real patch is millimetres wide and feels the curvature
        // across it, so the rail table carries the curvature averaged over
        // +-CURVATURE_AVERAGING: continuous, and the arc's own away from the joints. The wheel's
        // is left pointwise: S1002's sections are polynomials with smooth curvature on the
        // tread, and averaging the flange root (nearly conformal with the gauge corner, where
        // K_h is most sensitive to the curvature) made its two-patch sharing jump instead.
        let rail_half = (CURVATURE_AVERAGING / RAIL_STEP).round() as usize;
        let rail_valid: Vec<bool> = rt.z.iter().map(|&z| z > NO_RAIL).collect();
        average_curvature(&mut rt.curvature, |i| rail_valid[i], rail_half);

        let mut c = WheelRailContact {
            geometry: *g,
            wheel: w,
            rail: rt,
            tape_offset: 0.5 * g.flange_back_spacing - wheel.flange_back(),
            flange_tip: wheel.flange_tip(),
            e_star: g.young_modulus / (2.0 * (1.0 - g.poisson_ratio * g.poisson_ratio)),
            hertz: HertzTable::new(),
            range: RangeTable::default(),
            normal_model: NormalModel::Hertz,
            strips: strips::StripTable::default(),
            lanes: batch::Lanes::default(),
            refine: Refine::default(),
        };
        c.lanes = batch::Lanes::new(&c.wheel, &c.rail, c.tape_offset);
        c.range = c.build_range_table();
        c.strips = strips::StripTable::new(
            &c.wheel,
            c.tape_offset,
            &c.hertz,
            c.e_star,
            StripCut::default(),
        );
        Ok(c)
    }

    /// The [`RangeTable`]: at every node of (lateral shift, tan roll) at zero yaw, a dense
    /// scan (every wheel sample) and the index range of the sampled local minima within
    /// `RANGE_DEPTH` of the lowest one. The wheelset height and `rail_z` only add a
    /// constant to the gap, so they do not move the minima.
    fn build_range_table(&self) -> RangeTable {
        let mut t = RangeTable {
            yw0: -RANGE_SHIFT,
            dyw: RANGE_SHIFT_STEP,
            n_yw: (2.0 * RANGE_SHIFT / RANGE_SHIFT_STEP).round() as usize + 1,
            roll0: -RANGE_ROLL,
            droll: RANGE_ROLL_STEP,
            n_roll: (2.0 * RANGE_ROLL / RANGE_ROLL_STEP).round() as usize + 1,
            lo: Vec::new(),
            hi: Vec::new(),
        };
        t.lo.reserve(t.n_yw * t.n_roll);
        t.hi.reserve(t.n_yw * t.n_roll);
        for j in 0..t.n_roll {
            let roll = (t.roll0 + j as f64 * t.droll).atan();
            for k in 0..t.n_yw {
                let pose = WheelsetPose {
                    y: t.yw0 + k as f64 * t.dyw,
                    z: self.geometry.nominal_radius,
                    roll,
                    yaw: 0.0,
                };
                // Pass 1: the lowest sample; pass 2: the minima within RANGE_DEPTH of it.
                let mut lowest = (f64::INFINITY, usize::MAX);
                self.scan(Side::Left, &pose, 0.0, 1, false, |i, g| {
                    if g < lowest.0 {
                        lowest = (g, i);
                    }
                });
                let (mut lo, mut hi) = (lowest.1, lowest.1);
                let (mut g2, mut g1) = (f64::INFINITY, f64::INFINITY);
                self.scan(Side::Left, &pose, 0.0, 1, false, |i, g| {
                    if i >= 1 && g1 < g2 && g1 <= g && g1 < lowest.0 + RANGE_DEPTH {
                        lo = lo.min(i - 1);
                        hi = hi.max(i - 1);
                    }
                    g2 = g1;
                    g1 = g;
                });
                if lowest.1 == usize::MAX || lowest.0 > 0.5 || hi >= u16::MAX as usize {
                    // Off the rail: the full scan decides.
                    t.lo.push(u16::MAX);
                    t.hi.push(0);
                } else {
                    t.lo.push(lo as u16);
                    t.hi.push(hi as u16);
                }
            }
        }
        t
    }

    /// Builds the model from profile files in the text format (e.g. the FMU's
    /// `resources/profiles/<wheel_profile>` and `<rail_profile>`): a malformed, non-monotonic
    /// or self-intersecting file is an error naming the file and line.
    pub fn from_files(
        wheel: &std::path::Path,
        rail: &std::path::Path,
        geometry: &ContactGeometry,
    ) -> Result<Self, ContactError> {
        let w = WheelProfile::from_file(wheel)?;
        let r = RailProfile::from_file(rail)?;
        Self::new(&w, &r, geometry)
    }

    /// The same contact with the normal problem solved by `model`.
    pub fn with_normal_model(mut self, model: NormalModel) -> Self {
        self.normal_model = model;
        self
    }

    /// The same contact with its sampled minima refined by `refine`.
    pub fn with_refine(mut self, refine: Refine) -> Self {
        self.refine = refine;
        self
    }

    /// The same contact with the wheel cut into strips by `cut` (`NormalModel::Strips`).
    pub fn with_strip_cut(mut self, cut: StripCut) -> Self {
        if cut != self.strips.cut() {
            self.strips = strips::StripTable::new(
                &self.wheel,
                self.tape_offset,
                &self.hertz,
                self.e_star,
                cut,
            );
        }
        self
    }

    /// How the wheel is cut into strips.
    pub fn strip_cut(&self) -> StripCut {
        self.strips.cut()
    }

    /// The same contact with each strip's load integrated by `rule` (`NormalModel::Strips`).
    pub fn with_strip_rule(mut self, rule: StripRule) -> Self {
        self.strips.set_rule(rule);
        self
    }

    /// How a strip's load is integrated.
    pub fn strip_rule(&self) -> StripRule {
        self.strips.rule()
    }

    /// How the normal problem is solved.
    pub fn normal_model(&self) -> NormalModel {
        self.normal_model
    }

    /// The geometry the model was built with.
    pub fn geometry(&self) -> &ContactGeometry {
        &self.geometry
    }

    /// The wheel sample range [i0, i1) whose envelope can lie over the rail: relative to the
    /// tape circle the envelope point moves laterally by r sin(theta) sin(psi') <= r tan80
    /// tan(psi') sin(psi') with yaw, and by the height difference times sin(phi') (< 40 mm x
    /// 0.05) with roll.
    #[inline]
    fn reach(&self, f: &Frame) -> (usize, usize) {
        let w = &self.wheel;
        let u_tape = f.yw + self.tape_offset * f.cps * f.cf + self.geometry.nominal_radius * f.sf;
        let scale = f.cps * f.cf;
        let margin = 3e-3 + 0.6 * 5.7 * (f.tps * f.sps).abs();
        let s_from = (self.rail.u_lo - u_tape) / scale - margin;
        let s_to = (self.rail.u_hi - u_tape) / scale + margin;
        // Whole numbers in [0, n] (or NaN: 0): the same through i32 as through usize, whose
        // conversions take several instructions each on x86_64 (the table has < 2^31 samples).
        let n = w.radius.len() as i32 as f64;
        let i0 = ((s_from - w.s0) / w.ds).floor().clamp(0.0, n) as i32 as usize;
        let i1 = ((s_to - w.s0) / w.ds).ceil().clamp(0.0, n) as i32 as usize;
        (i0, i1)
    }

    /// The reach [i0, i1) narrowed to where the minima that can touch lie (the range table),
    /// when the pose is inside it; the margin covers their motion within a cell and with yaw.
    #[inline]
    fn window(&self, f: &Frame, i0: usize, i1: usize) -> (usize, usize) {
        match self.range.window(f) {
            Some((lo, hi)) => {
                let w = &self.wheel;
                // A few samples: the same through i32 (see `reach`).
                let m = ((RANGE_MARGIN + 0.6 * 5.7 * (f.tps * f.sps).abs()) / w.ds).ceil() as i32;
                let m = m.max(0) as usize;
                (i0.max(lo.saturating_sub(m)), i1.min(hi + m + 1))
            }
            None => (i0, i1),
        }
    }

    /// Scans the wheel envelope against the rail for one side; calls `visit(i, gap)` for each
    /// contactable sample in reach, in order of s. Returns the side-frame transform used.
    #[inline]
    fn scan(
        &self,
        side: Side,
        pose: &WheelsetPose,
        rail_z: f64,
        stride: usize,
        narrow: bool,
        visit: impl FnMut(usize, f64),
    ) -> Frame {
        let f = Frame::new(side, pose);
        let (i0, i1) = self.reach(&f);
        let (i0, i1) = if narrow {
            self.window(&f, i0, i1)
        } else {
            (i0, i1)
        };
        self.scan_span(&f, i0, i1, stride, rail_z, visit);
        f
    }

    /// [`Self::scan`] in frame `f` over the samples [i0, i1) (the reach or its window).
    #[inline]
    fn scan_span(
        &self,
        f: &Frame,
        i0: usize,
        i1: usize,
        stride: usize,
        rail_z: f64,
        mut visit: impl FnMut(usize, f64),
    ) {
        let w = &self.wheel;
        let n = w.radius.len();
        // Every `stride`-th sample; `refine` then works on the full table.
        let i0 = i0 - i0 % stride;
        let i1 = i1.min(n).max(i0);
        let eta0 = self.tape_offset + w.s0;
        // Two passes per chunk of `SCAN_CHUNK` samples: a tight loop that only evaluates the
        // gaps into a stack buffer (no branches on the candidates' logic, so the samples
        // overlap in the pipeline), then the visits in order of s. (One buffer of the whole
        // reach, 4 KB, was zeroed on every call: 2.5-2.8 % of a step, issue 14.)
        let mut gaps = [0.0f64; SCAN_CHUNK];
        let count = (i1.saturating_sub(i0)).div_ceil(stride);
        let mut done = 0usize;
        while done < count {
            let m = (count - done).min(SCAN_CHUNK);
            let first = i0 + done * stride;
            if stride == 1 {
                // The same gaps, evaluated in blocks (contact/batch.rs).
                self.node_gaps_all(f, rail_z, first, &mut gaps[..m]);
            } else {
                for (k, g) in gaps[..m].iter_mut().enumerate() {
                    let i = first + k * stride;
                    let eta = eta0 + i as f64 * w.ds;
                    let (u, z, _) = f.envelope(eta, w.radius[i], w.radius_slope[i]);
                    *g = if w.contactable[i] {
                        z - self.rail.height_linear(u) - rail_z
                    } else {
                        f64::INFINITY
                    };
                }
            }
            for (k, &g) in gaps[..m].iter().enumerate() {
                visit(first + k * stride, g);
            }
            done += m;
        }
    }

    /// Vertical gap of the envelope at continuous profile coordinate `s`.
    #[inline(always)]
    fn gap_at(&self, f: &Frame, s: f64, rail_z: f64) -> f64 {
        let (r, dr, _) = self.wheel.at(s);
        let (u, z, _) = f.envelope(self.tape_offset + s, r, dr);
        z - self.rail.height(u) - rail_z
    }

    /// The envelope point at `s` with its derivatives along s (chain rule through the
    /// envelope) and its normal's angle.
    #[inline(always)]
    fn envelope_rate(&self, f: &Frame, s: f64) -> EnvelopePoint {
        let (r, dr, d2r) = self.wheel.at2(s);
        let eta = self.tape_offset + s;
        let st = (-dr * f.tps).clamp(-0.95, 0.95);
        let ct = (1.0 - st * st).sqrt();
        let dst = if st.abs() < 0.95 { -d2r * f.tps } else { 0.0 };
        let dct = -st * dst / ct;
        let up = eta * f.cps + r * st * f.sps;
        let zp = -r * ct;
        let dup = f.cps + (dr * st + r * dst) * f.sps;
        let dzp = -dr * ct - r * dct;
        EnvelopePoint {
            u: f.yw + up * f.cf - zp * f.sf,
            z: f.z + up * f.sf + zp * f.cf,
            du: dup * f.cf - dzp * f.sf,
            dz: dup * f.sf + dzp * f.cf,
            radius: r,
            radius_slope: dr,
            st,
            ct,
        }
    }

    /// Gap and its analytic derivative d(gap)/ds at `s`.
    #[inline(always)]
    fn gap_slope(&self, f: &Frame, s: f64, rail_z: f64) -> (f64, f64) {
        let e = self.envelope_rate(f, s);
        let (zr, dzr) = self.rail.height_d(e.u);
        (e.z - zr - rail_z, e.dz - dzr * e.du)
    }

    /// Root of d(gap)/ds in [a, c] by the Illinois variant of regula falsi, when the slope
    /// changes sign from - to + over the bracket (a minimum inside); `None` otherwise.
    fn refine_slope(&self, f: &Frame, mut a: f64, mut c: f64, rail_z: f64) -> Option<(f64, f64)> {
        let (_, mut da) = self.gap_slope(f, a, rail_z);
        let (_, mut dc) = self.gap_slope(f, c, rail_z);
        if !(da < 0.0 && dc > 0.0) {
            return None;
        }
        let mut side = 0i8;
        let mut x = 0.5 * (a + c);
        // The gap at the last x: `gap_slope`'s is `gap_at`'s bit for bit (the same Hermite
        // wheel, envelope and rail polynomial), so it is kept instead of evaluated again.
        let mut gap = f64::NAN;
        for _ in 0..40 {
            let x_old = x;
            x = (c - dc * (c - a) / (dc - da)).clamp(a, c);
            let (gx, dx) = self.gap_slope(f, x, rail_z);
            gap = gx;
            if dx > 0.0 {
                c = x;
                dc = dx;
                if side == 1 {
                    da *= 0.5;
                }
                side = 1;
            } else {
                a = x;
                da = dx;
                if side == -1 {
                    dc *= 0.5;
                }
                side = -1;
            }
            // 0.1 um in s.
            if c - a < 1e-7 || (x - x_old).abs() < 1e-7 || dx == 0.0 {
                break;
            }
        }
        Some((x, gap))
    }

    /// Root of d(gap)/ds near the vertex of the parabola through the samples `s` (equally
    /// spaced) with gaps `g`: a Newton step with the parabola's curvature, then secant steps
    /// on the analytic slope, converged when a step is below 10 nm (the last step taken
    /// without a further slope, so the result is within ~1e-12 m of the root where the
    /// slope is smooth; the bracketed search's 0.1 um tolerance leaves it within ~1e-9 m).
    /// `None` (the bracketed search decides) where the samples are not a convex parabola,
    /// a step leaves [s0, s2] or a secant slope (the gap's curvature) is not within a factor
    /// of two of the samples' mean curvature. About three slope evaluations and one gap where
    /// the bracketed search takes 6.6 and one (issue 14; docs/contact.md).
    fn refine_from_vertex(
        &self,
        f: &Frame,
        s: [f64; 3],
        g: [f64; 3],
        rail_z: f64,
    ) -> Option<(f64, f64)> {
        let h = s[1] - s[0];
        let d = g[0] - 2.0 * g[1] + g[2];
        // Also NaN and infinite gaps (not contactable, no rail): None.
        if !(d > 0.0 && d.is_finite()) || s[2] - s[1] != h {
            return None;
        }
        let mean_rate = d / (h * h);
        let mut slope_rate = mean_rate;
        let mut x = s[1] + 0.5 * h * (g[0] - g[2]) / d;
        let (_, mut dx) = self.gap_slope(f, x, rail_z);
        for _ in 0..8 {
            let step = -dx / slope_rate;
            let next = x + step;
            if !(next >= s[0] && next <= s[2]) {
                return None;
            }
            if step.abs() < 1e-8 {
                return Some((next, self.gap_at(f, next, rail_z)));
            }
            let (_, d_next) = self.gap_slope(f, next, rail_z);
            slope_rate = (d_next - dx) / step;
            // The gap's curvature near the root far from the samples' mean: the gap is not one
            // parabola over the interval (a flat, wavy gap can hold two minima there), and
            // which root the iteration finds would depend on the start.
            if !(slope_rate > 0.5 * mean_rate && slope_rate < 2.0 * mean_rate) {
                return None;
            }
            x = next;
            dx = d_next;
        }
        None
    }

    /// Minimum of the gap within one scan stride either side of sample `i`: Newton steps on
    /// g'(s) = 0 from the best of the three samples, g' and g'' by central differences
    /// (10 um), each step backtracked until the gap decreases, converged below 1 um;
    /// golden-section search over the bracket if g'' is not positive or after 8 steps. `known`: the scan's gaps at samples
    /// i - stride, i, i + stride (exact there), or NaN to evaluate them. Returns (s, gap).
    fn refine(
        &self,
        f: &Frame,
        i: usize,
        stride: usize,
        known: [f64; 3],
        rail_z: f64,
        method: Refine,
    ) -> (f64, f64) {
        let w = &self.wheel;
        let n = w.radius.len();
        let s_of = |k: usize| w.s0 + k as f64 * w.ds;
        let (a, b, c) = (
            s_of(i.saturating_sub(stride)),
            s_of(i),
            s_of((i + stride).min(n - 1)),
        );
        let known_or = |v: f64, s: f64| {
            if v.is_finite() {
                v
            } else {
                self.gap_at(f, s, rail_z)
            }
        };
        let (fa, fb, fc) = (
            known_or(known[0], a),
            known_or(known[1], b),
            known_or(known[2], c),
        );
        // First the root of the analytic slope on the side of the lower neighbour (the
        // minimum of a sampled local minimum lies there); Newton/golden as the fallback.
        let (lo, hi) = if fa < fc { (a, b) } else { (b, c) };
        if method == Refine::FromVertex {
            if let Some(found) = self.refine_from_vertex(f, [a, b, c], [fa, fb, fc], rail_z) {
                // Where the gap is nearly flat (conformal contact at the flange root) there
                // can be two roots 40 um apart within the samples' interval: only the one on
                // the bracketed search's side is taken, so both find the same minimum.
                if found.0 >= lo && found.0 <= hi {
                    return found;
                }
            }
        }
        if let Some(found) = self.refine_slope(f, lo, hi, rail_z) {
            return found;
        }
        // The scan's values use the linear rail: depths come from gap_at.
        let mut best = (b, self.gap_at(f, b, rail_z));
        for (s, g) in [(a, fa), (c, fc)] {
            if g < best.1 {
                let g = self.gap_at(f, s, rail_z);
                if g < best.1 {
                    best = (s, g);
                }
            }
        }
        // Newton from the best sample, with backtracking: the gap can be far from a parabola
        // over a stride (a gauge face or the rail's end inside the bracket).
        let h = 1e-5;
        let (mut x, mut gx) = best;
        // Start from the parabola vertex where the three samples look like a parabola
        // (equal spacing, vertex within the middle half, rises below 1 mm).
        let d = fa - 2.0 * fb + fc;
        if d > 0.0 && c - b == b - a && fa.max(fc) - fb < 1e-3 {
            let v = b + 0.5 * (b - a) * (fa - fc) / d;
            if (v - b).abs() <= 0.5 * (b - a) {
                let gv = self.gap_at(f, v, rail_z);
                if gv < gx {
                    x = v;
                    gx = gv;
                }
            }
        }
        for _ in 0..8 {
            let (gm, gp) = (self.gap_at(f, x - h, rail_z), self.gap_at(f, x + h, rail_z));
            let g2 = (gp - 2.0 * gx + gm) / (h * h);
            if g2.is_nan() || g2 <= 0.0 {
                return self.golden(f, a, c, best, rail_z);
            }
            let mut step = -0.5 * (gp - gm) / h / g2;
            let mut accepted = false;
            for _ in 0..6 {
                let xn = (x + step).clamp(a, c);
                let gn = self.gap_at(f, xn, rail_z);
                if gn <= gx {
                    x = xn;
                    gx = gn;
                    accepted = true;
                    break;
                }
                step *= 0.25;
            }
            if gx < best.1 {
                best = (x, gx);
            }
            // 1 um in s: at the flange's g'' of ~3000 1/m that is 1.5 nm of depth.
            if !accepted || step.abs() < 1e-6 {
                return best;
            }
        }
        self.golden(f, a, c, best, rail_z)
    }

    /// Golden-section search of the gap over [a, c] (30 steps), keeping `best` if lower.
    fn golden(
        &self,
        f: &Frame,
        mut a: f64,
        mut b: f64,
        best: (f64, f64),
        rail_z: f64,
    ) -> (f64, f64) {
        const INV_PHI: f64 = 0.618_033_988_749_894_8;
        let mut c = b - INV_PHI * (b - a);
        let mut d = a + INV_PHI * (b - a);
        let mut gc = self.gap_at(f, c, rail_z);
        let mut gd = self.gap_at(f, d, rail_z);
        for _ in 0..30 {
            if gc < gd {
                b = d;
                d = c;
                gd = gc;
                c = b - INV_PHI * (b - a);
                gc = self.gap_at(f, c, rail_z);
            } else {
                a = c;
                c = d;
                gc = gd;
                d = a + INV_PHI * (b - a);
                gd = self.gap_at(f, d, rail_z);
            }
        }
        let g = if gc < gd { (c, gc) } else { (d, gd) };
        if g.1 < best.1 {
            g
        } else {
            best
        }
    }

    /// The full contact description at profile coordinate `s` with vertical gap `gap` < 0.
    fn describe(&self, f: &Frame, s: f64, gap: f64) -> ContactPatch {
        let (r, dr, kw) = self.wheel.at(s);
        let eta = self.tape_offset + s;
        let (u, z, x) = f.envelope(eta, r, dr);
        // Normal of the envelope before roll: (-sin g0, cos g0) with
        // tan g0 = (sin(theta) sin(psi') - r' cos(psi')) / cos(theta); roll adds phi'. The
        // sine and cosine of gamma = g0 + phi' from tan g0 and the frame's unit pair
        // (sin phi', cos phi') without trigonometry (issue 14), the angle from them; the
        // reference search (`Refine::Bracketed`) keeps the angle and its sin and cos.
        let e = self.envelope_rate(f, s);
        let (sin_gamma, cos_gamma, gamma) = if self.refine == Refine::Bracketed {
            let gamma = e.contact_angle(f);
            (gamma.sin(), gamma.cos(), gamma)
        } else {
            let (sin_gamma, cos_gamma) = e.contact_normal(f);
            (sin_gamma, cos_gamma, sin_gamma.atan2(cos_gamma))
        };
        let penetration = -gap * cos_gamma;
        // Relative curvatures: rolling, the wheel's normal curvature cos(angle)/r;
        // lateral, wheel profile minus rail profile curvature (signs: convex positive).
        let a_curv = 0.5 / (r * (1.0 + dr * dr).sqrt());
        let b_curv = 0.5 * (kw - self.rail.curvature_at(u));
        let h = hertz_with(&self.hertz, a_curv, b_curv, self.e_star, penetration);
        let (normal, longitudinal, lateral) = f.contact_frame_of(sin_gamma, cos_gamma);
        ContactPatch {
            penetration,
            point: f.track_point(u, z, x),
            normal,
            longitudinal,
            lateral,
            contact_angle: gamma,
            rolling_radius: r,
            semi_axis_a: h.semi_axis_a,
            semi_axis_b: h.semi_axis_b,
            hertz_stiffness: h.stiffness,
            wheel_y: s,
            peak_pressure_factor: 1.5,
        }
    }

    /// The patch around the minimum at `s` by Kik and Piotrowski's method
    /// (`kik_piotrowski.rs`): `gap` the minimum's vertical gap, `depth_gap` the gap after the
    /// depth shared with a neighbour, the patch confined to s in [`lower`, `upper`]. The gap
    /// is measured along the normal of the minimum, n0 (angle gamma0): where wheel and rail
    /// are nearly parallel at angle gamma, their vertical gap g is g cos(gamma) apart
    /// perpendicularly and g cos(gamma) / cos(gamma - gamma0) apart along n0. The lateral
    /// coordinate is the wheel point's distance along the tangent of n0. Falls back to Hertz
    /// when the method has no solution.
    #[allow(clippy::too_many_arguments)]
    fn describe_non_hertzian(
        &self,
        f: &Frame,
        s: f64,
        gap: f64,
        depth_gap: f64,
        lower: f64,
        upper: f64,
        rail_z: f64,
    ) -> ContactPatch {
        let hertz = self.describe(f, s, depth_gap);
        let gamma0 = hertz.contact_angle;
        let (sg0, cg0) = gamma0.sin_cos();
        let origin = self.envelope_rate(f, s);
        let d0 = gap * cg0;
        let section = |q: f64| {
            let e = self.envelope_rate(f, q);
            let g = e.z - self.rail.height(e.u) - rail_z;
            let gamma = e.contact_angle(f);
            let c = (gamma - gamma0).cos();
            // Beyond 60 degrees from n0 the surfaces are not a patch around it.
            if !(g.is_finite() && c > 0.5) {
                return None;
            }
            Some(Section {
                lateral: (e.u - origin.u) * cg0 + (e.z - origin.z) * sg0,
                lateral_rate: e.du * cg0 + e.dz * sg0,
                separation: g * gamma.cos() / c - d0,
                longitudinal_curvature: 0.5
                    / (e.radius * (1.0 + e.radius_slope * e.radius_slope).sqrt()),
                contact_angle: gamma,
            })
        };
        // About the half-width, but short enough not to step over a hump into another basin.
        let first_step = (0.6 * hertz.semi_axis_b).clamp(0.2e-3, 1e-3);
        let delta = hertz.penetration;
        let a_curv = 0.5 / (origin.radius * (1.0 + origin.radius_slope.powi(2)).sqrt());
        // Hertz-calibrated ratios for the ellipse equivalent to the real gap: the lateral
        // curvature B = eps_y delta / w^2 of the region's half-width w, then eps from Hertz for
        // (A, B); two passes of this fixed point (one is exact for a quadratic gap). The
        // authors' single 0.55 is 5 % off Hertz's force and 12 % off its peak pressure for the
        // tread's ellipses (kik_piotrowski tests) and 27 % off CONTACT's on the flange.
        let mut ratios = VirtualPenetration::hertzian(a_curv, hertz.semi_axis_a, delta)
            .unwrap_or(KIK_PIOTROWSKI);
        for _ in 0..CALIBRATION_PASSES {
            let Some((lo, hi)) = kik_piotrowski::lateral_extent(
                &section,
                s,
                lower,
                upper,
                ratios.lateral * delta,
                first_step,
            ) else {
                break;
            };
            let w = 0.5 * (hi - lo);
            if w.is_nan() || w <= 0.0 {
                break;
            }
            let b_curv = ratios.lateral * delta / (w * w);
            let h = hertz_with(&self.hertz, a_curv, b_curv, self.e_star, delta);
            match VirtualPenetration::hertzian(a_curv, h.semi_axis_a, delta) {
                Some(e) => ratios = e,
                None => break,
            }
        }
        let Some(kp) = kik_piotrowski::solve(
            section,
            s,
            lower,
            upper,
            delta,
            self.e_star,
            ratios,
            first_step,
        ) else {
            return hertz;
        };
        let (r, dr, _) = self.wheel.at(kp.centre);
        let (u, z, x) = f.envelope(self.tape_offset + kp.centre, r, dr);
        let gamma = kp.contact_angle;
        let (normal, longitudinal, lateral) = f.contact_frame(gamma);
        let ab = kp.half_length * kp.half_width;
        ContactPatch {
            penetration: hertz.penetration,
            point: f.track_point(u, z, x),
            normal,
            longitudinal,
            lateral,
            contact_angle: gamma,
            rolling_radius: r,
            semi_axis_a: kp.half_length,
            semi_axis_b: kp.half_width,
            hertz_stiffness: kp.normal_force / hertz.penetration.powf(1.5),
            wheel_y: kp.centre,
            peak_pressure_factor: if ab > 0.0 {
                kp.peak_pressure * std::f64::consts::PI * ab / kp.normal_force
            } else {
                1.5
            },
        }
    }

    /// All patches of one wheel for the wheelset `pose`; `rail_z` is that rail's
    /// irregularity under the wheel, m. No allocation; a lifted wheel gives `count = 0`.
    /// Non-finite input gives no patches.
    pub fn patches(&self, side: Side, pose: &WheelsetPose, rail_z: f64, out: &mut Patches) {
        self.patches_with(side, pose, rail_z, SCAN_STRIDE, true, out);
    }

    /// [`WheelRailContact::patches`] with the wheel's [`StripWindow`]: the same patches bit for
    /// bit; with the strip contact, the node gaps and the window walk are skipped where the
    /// window proves they would find what they found at its last walk (strips/window.rs),
    /// with Hertz the scan where it proves the scan would find the same sampled minima
    /// (minima_window.rs). `window` is that wheel's alone (one per wheel and side); the
    /// semi-Hertzian model leaves it alone.
    pub fn patches_keeping(
        &self,
        side: Side,
        pose: &WheelsetPose,
        trig: &PoseTrig,
        rail_z: f64,
        window: &mut StripWindow,
        out: &mut Patches,
    ) {
        debug_assert!(
            trig.bits() == PoseTrig::of(pose).bits(),
            "the pose's own trigonometry: {trig:?} for {pose:?}"
        );
        if self.normal_model == NormalModel::Hertz {
            self.hertz_patches_keeping(side, pose, trig, rail_z, &mut window.minima, out);
            return;
        }
        if self.normal_model != NormalModel::Strips {
            self.patches(side, pose, rail_z, out);
            return;
        }
        out.count = 0;
        if !pose_is_finite(pose, rail_z) {
            window.forget();
            return;
        }
        self.strip_patches_keeping(side, pose, trig, rail_z, window, out);
    }

    /// [`WheelRailContact::patches`] with the scan's stride and whether the range table may
    /// narrow it (`false`: every sample in the rail head's reach).
    fn patches_with(
        &self,
        side: Side,
        pose: &WheelsetPose,
        rail_z: f64,
        stride: usize,
        narrow: bool,
        out: &mut Patches,
    ) {
        out.count = 0;
        if !pose_is_finite(pose, rail_z) {
            return;
        }
        if self.normal_model == NormalModel::Strips {
            self.strip_patches(side, pose, rail_z, narrow, out);
            return;
        }
        let mut finder = MinimaFinder::new(stride);
        let f = self.scan(side, pose, rail_z, stride, narrow, |i, g| {
            finder.visit(i, g)
        });
        self.patches_from_candidates(&f, &mut finder.cands, finder.n_cands, stride, rail_z, out);
    }

    /// The patches of the sampled minima `cands[..n_cands]` (`MinimaFinder`'s) in frame `f`:
    /// each refined, depths shared across humps below zero, the deepest `MAX_PATCHES` described.
    fn patches_from_candidates(
        &self,
        f: &Frame,
        cands: &mut [Candidate; MAX_CANDIDATES],
        n_cands: usize,
        stride: usize,
        rail_z: f64,
        out: &mut Patches,
    ) {
        for c in cands[..n_cands].iter_mut() {
            let (s, gap) = self.refine(f, c.index, stride, c.known, rail_z, self.refine);
            c.s = s;
            c.gap = if gap.is_nan() { f64::INFINITY } else { gap };
        }
        // Depth shared with the neighbour across a hump below zero (both ways).
        let mut reduction = [0.0f64; MAX_CANDIDATES];
        for k in 1..n_cands {
            let (a, b) = (&cands[k - 1], &cands[k]);
            let (ra, rb) = shared_overlap(-a.gap, -b.gap, -b.hump_before);
            reduction[k - 1] += ra;
            reduction[k] += rb;
        }
        // Keep the deepest MAX_PATCHES (by reduced gap), in order of s (flange first).
        let mut keep = [false; MAX_CANDIDATES];
        for _ in 0..MAX_PATCHES {
            let mut best: Option<usize> = None;
            for k in 0..n_cands {
                let g = cands[k].gap + reduction[k];
                if !keep[k] && g < 0.0 && best.is_none_or(|j| g < cands[j].gap + reduction[j]) {
                    best = Some(k);
                }
            }
            match best {
                Some(k) => keep[k] = true,
                None => break,
            }
        }
        for k in 0..n_cands {
            if !keep[k] {
                continue;
            }
            let depth_gap = cands[k].gap + reduction[k];
            let patch = match self.normal_model {
                NormalModel::Hertz | NormalModel::Strips => self.describe(f, cands[k].s, depth_gap),
                NormalModel::SemiHertzian => {
                    // Its territory: up to the humps that part it from the neighbouring
                    // minima, in contact or not (a patch never reaches across a hump into
                    // another minimum's basin).
                    let s = cands[k].s;
                    let s_of = |i: usize| self.wheel.s0 + i as f64 * self.wheel.ds;
                    let lower = if k > 0 {
                        s_of(cands[k].hump_index).min(s)
                    } else {
                        s - NON_HERTZIAN_REACH
                    };
                    let upper = if k + 1 < n_cands {
                        s_of(cands[k + 1].hump_index).max(s)
                    } else {
                        s + NON_HERTZIAN_REACH
                    };
                    self.describe_non_hertzian(f, s, cands[k].gap, depth_gap, lower, upper, rail_z)
                }
            };
            if patch.penetration > 0.0 && patch.penetration.is_finite() {
                out.patch[out.count] = patch;
                out.count += 1;
            }
        }
    }

    /// The smallest vertical gap between the wheel and its rail (negative when they overlap),
    /// with the contact angle and radius there; `None` if the wheel is not over its rail or
    /// the input is not finite.
    pub fn min_gap(&self, side: Side, pose: &WheelsetPose, rail_z: f64) -> Option<GapPoint> {
        if !pose_is_finite(pose, rail_z) {
            return None;
        }
        let mut best = (usize::MAX, f64::INFINITY);
        let f = self.scan(side, pose, rail_z, SCAN_STRIDE, false, |i, g| {
            if g < best.1 {
                best = (i, g);
            }
        });
        if best.0 == usize::MAX || best.1.is_nan() || best.1 >= 0.5 {
            return None;
        }
        // The bracketed refinement whatever `self.refine`: the rigid contact, the conicity and
        // the set-up's static equilibrium stay those of the reference, so the strip contact
        // (which refines nothing per step) keeps its results bit for bit.
        let (s, gap) = self.refine(
            &f,
            best.0,
            SCAN_STRIDE,
            [f64::NAN, best.1, f64::NAN],
            rail_z,
            Refine::Bracketed,
        );
        let p = self.describe(&f, s, gap.min(-1e-12));
        Some(GapPoint {
            gap,
            contact_angle: p.contact_angle,
            rolling_radius: p.rolling_radius,
            wheel_y: s,
        })
    }

    /// Rigid contact of both wheels: the wheelset height and roll at which both wheels just
    /// touch their rails for lateral displacement `y` and `yaw` (rail irregularities
    /// `rail_z_left`, `rail_z_right`). Returns the pose and the two gap points (left, right);
    /// `None` if the wheels are off their rails. Used for initial conditions and conicity.
    pub fn rigid_contact(
        &self,
        y: f64,
        yaw: f64,
        rail_z_left: f64,
        rail_z_right: f64,
    ) -> Option<(WheelsetPose, GapPoint, GapPoint)> {
        let mut pose = WheelsetPose {
            y,
            z: self.geometry.nominal_radius,
            roll: 0.0,
            yaw,
        };
        let half = self.tape_offset;
        for _ in 0..60 {
            let gl = self.min_gap(Side::Left, &pose, rail_z_left)?;
            let gr = self.min_gap(Side::Right, &pose, rail_z_right)?;
            // A gap change dz moves both by dz; a roll dphi moves them by +-half*dphi.
            let dz = -0.5 * (gl.gap + gr.gap);
            let droll = -0.5 * (gl.gap - gr.gap) / half;
            pose.z += dz;
            pose.roll += droll;
            if dz.abs() < 1e-12 && (droll * half).abs() < 1e-12 {
                return Some((pose, gl, gr));
            }
        }
        let gl = self.min_gap(Side::Left, &pose, rail_z_left)?;
        let gr = self.min_gap(Side::Right, &pose, rail_z_right)?;
        Some((pose, gl, gr))
    }

    /// Rolling radius difference r_left - r_right of the rigidly supported wheelset at
    /// lateral displacement `y` (m, no yaw, ideal rails), m.
    pub fn rolling_radius_difference(&self, y: f64) -> Option<f64> {
        let (_, l, r) = self.rigid_contact(y, 0.0, 0.0, 0.0)?;
        Some(l.rolling_radius - r.rolling_radius)
    }

    /// Equivalent conicity tan(gamma_e) for a lateral amplitude `amplitude` m, by EN 15302
    /// Annex B: the kinematic (Klingel) wheelset motion with the nonlinear rolling radius
    /// difference,
    ///
    /// ```text
    ///   d2y/dx2 = -delta_r(y) / (2 e r0),   y(0) = y_hat, y'(0) = 0
    /// ```
    ///
    /// is integrated over one period (wavelength L), and Klingel's formula
    /// L = 2 pi sqrt(e r0 / tan(gamma_e)) gives tan(gamma_e) = e r0 (2 pi / L)^2, with e half
    /// the lateral distance of the contact points of the centred wheelset. delta_r is
    /// tabulated every 0.05 mm; RK4 in x with a 5 mm step. `None` if there is no
    /// oscillation (a wheelset off its rails or a negative conicity).
    pub fn equivalent_conicity(&self, amplitude: f64) -> Option<f64> {
        if !(amplitude > 0.0 && amplitude < 0.02) {
            return None;
        }
        let (_, gl, gr) = self.rigid_contact(0.0, 0.0, 0.0, 0.0)?;
        let e = self.tape_offset + 0.5 * (gl.wheel_y + gr.wheel_y);
        let r0 = self.geometry.nominal_radius;
        let step = 0.05e-3;
        let y0 = -amplitude - 1e-3;
        let n = ((2.0 * amplitude + 2e-3) / step).ceil() as usize + 1;
        let mut table = Vec::with_capacity(n);
        for k in 0..n {
            table.push(self.rolling_radius_difference(y0 + k as f64 * step)?);
        }
        let dr = |y: f64| {
            let x = ((y - y0) / step).clamp(0.0, (n - 1) as f64 - 1e-9);
            let i = x as usize;
            table[i] + (x - i as f64) * (table[i + 1] - table[i])
        };
        let acc = |y: f64| -dr(y) / (2.0 * e * r0);
        let (mut y, mut v, mut x) = (amplitude, 0.0f64, 0.0f64);
        let h = 5e-3;
        let mut sign_changes = 0;
        while x < 2000.0 {
            // RK4 for (y, v = dy/dx).
            let (k1y, k1v) = (v, acc(y));
            let (k2y, k2v) = (v + 0.5 * h * k1v, acc(y + 0.5 * h * k1y));
            let (k3y, k3v) = (v + 0.5 * h * k2v, acc(y + 0.5 * h * k2y));
            let (k4y, k4v) = (v + h * k3v, acc(y + h * k3y));
            let vn = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            let yn = y + h / 6.0 * (k1y + 2.0 * k2y + 2.0 * k3y + k4y);
            // v goes negative (leaving +y_hat), turns positive at -y_hat, negative again at
            // +y_hat: the second change of the sign of v closes the period.
            if x > 0.0 && (v < 0.0) != (vn < 0.0) {
                sign_changes += 1;
                if sign_changes == 2 {
                    let period = x + h * v / (v - vn);
                    return Some(e * r0 * (2.0 * std::f64::consts::PI / period).powi(2));
                }
            }
            y = yn;
            v = vn;
            x += h;
        }
        None
    }

    /// Where the flange tip of `side` is relative to the top of its rail.
    pub fn flange_climb(&self, side: Side, pose: &WheelsetPose, rail_z: f64) -> FlangeClimb {
        let f = Frame::new(side, pose);
        let w = &self.wheel;
        let i =
            (((self.flange_tip - w.s0) / w.ds).round().max(0.0) as usize).min(w.radius.len() - 1);
        let (u, z, _) = f.envelope(self.tape_offset + self.flange_tip, w.radius[i], 0.0);
        FlangeClimb {
            tip_height: z - rail_z,
            tip_past_crown: u - self.rail.u_top,
        }
    }

    /// Lateral position (side coordinates, outwards from the track centre) of the rail top, m.
    pub fn rail_top(&self) -> f64 {
        self.rail.u_top
    }
}

fn pose_is_finite(pose: &WheelsetPose, rail_z: f64) -> bool {
    pose.y.is_finite()
        && pose.z.is_finite()
        && pose.roll.is_finite()
        && pose.yaw.is_finite()
        && rail_z.is_finite()
}

/// Lateral shift range of the range table (side coordinates), m: +-25 mm.
const RANGE_SHIFT: f64 = 25e-3;
/// Its node spacing, m.
const RANGE_SHIFT_STEP: f64 = 0.25e-3;
/// tan(roll) range of the range table: +-0.04 (a wheelset rolls by < 0.01 in running).
const RANGE_ROLL: f64 = 0.04;
/// Its node spacing.
const RANGE_ROLL_STEP: f64 = 2e-3;
/// Minima higher than the lowest by this are out of reach, m: 3 mm of vertical gap is a
/// 1 mm normal penetration even on the 70-degree flange, ~100x a real one.
const RANGE_DEPTH: f64 = 3e-3;
/// Margin around the tabulated range, m: the minima's motion within one cell (the tread
/// contact moves ~1.2 mm per mm of shift and ~0.5 mm per mrad of roll), before yaw.
const RANGE_MARGIN: f64 = 3e-3;

/// Wheel sample index range of the minima that can touch the rail, over a grid of
/// (lateral shift yw, tan roll) in side coordinates at zero yaw; `lo > hi`: not tabulated.
#[derive(Debug, Clone, Default)]
struct RangeTable {
    yw0: f64,
    dyw: f64,
    n_yw: usize,
    roll0: f64,
    droll: f64,
    n_roll: usize,
    lo: Vec<u16>,
    hi: Vec<u16>,
}

impl RangeTable {
    /// The union of the ranges of the four nodes around the frame's (yw, tan roll), or
    /// `None` outside the table or next to an untabulated node (the full scan then runs).
    #[inline]
    fn window(&self, f: &Frame) -> Option<(usize, usize)> {
        if self.n_yw < 2 || self.n_roll < 2 {
            return None;
        }
        let x = (f.yw - self.yw0) / self.dyw;
        let y = (f.sf / f.cf - self.roll0) / self.droll;
        let (x_end, y_end) = (
            (self.n_yw - 1) as i32 as f64,
            (self.n_roll - 1) as i32 as f64,
        );
        if !(x >= 0.0 && y >= 0.0 && x < x_end && y < y_end) {
            return None;
        }
        // In [0, 2^31): the same floor through i32 as through usize (see `reach`).
        let (k, j) = (x as i32 as usize, y as i32 as usize);
        let (mut lo, mut hi) = (u16::MAX, 0u16);
        for idx in [
            j * self.n_yw + k,
            j * self.n_yw + k + 1,
            (j + 1) * self.n_yw + k,
            (j + 1) * self.n_yw + k + 1,
        ] {
            if self.lo[idx] > self.hi[idx] {
                return None;
            }
            lo = lo.min(self.lo[idx]);
            hi = hi.max(self.hi[idx]);
        }
        Some((lo as usize, hi as usize))
    }
}

/// At most this many sampled minima are refined per wheel.
const MAX_CANDIDATES: usize = 8;

/// Most sampled local minima a [`MinimaFinder`] lists (all are counted).
const MAX_MINIMA: usize = 4;

/// Whether a sampled local minimum at g1 (neighbours g2 before it, g after it; non-finite
/// ones replaced by g1) is refined: where the parabola through the samples says contact is
/// possible; its error is a fraction of the second difference d (large on the flange, tiny
/// on the tread).
#[inline(always)]
fn parabola_may_touch(g2: f64, g1: f64, g: f64) -> bool {
    let (gb, ga) = (
        if g2.is_finite() { g2 } else { g1 },
        if g.is_finite() { g } else { g1 },
    );
    let d = gb - 2.0 * g1 + ga;
    let gmin = if d > 1e-15 {
        let t = (0.5 * (gb - ga) / d).clamp(-0.5, 0.5);
        g1 - 0.25 * (gb - ga) * t
    } else {
        g1
    };
    gmin < PARABOLA_MARGIN.min(d.max(0.0) + 2e-6)
}

/// The scan's detection of the sampled gap's local minima, one sample at a time in order of
/// s. Every distinct minimum whose parabola may touch is a candidate, with the highest sample
/// between it and the previous one (the hump): two minima joined by a hump below zero stay
/// two patches, their depths reduced continuously by `shared_overlap` (merging them into the
/// deeper one dropped a 31-um tread patch in one step: the 1-ms normal-force spikes of the
/// main job). On the flange the gap curves so fast that all samples can be positive while
/// the refined minimum is not, hence the parabola's test rather than the samples' sign.
struct MinimaFinder {
    stride: usize,
    cands: [Candidate; MAX_CANDIDATES],
    n_cands: usize,
    /// Highest sample since the last candidate, and its index.
    hump: f64,
    hump_index: usize,
    /// The two samples before the one visited.
    g2: f64,
    g1: f64,
    /// The sampled local minima (index, whether a candidate), the first `MAX_MINIMA`, and
    /// how many there were (the kept minima of minima_window.rs).
    minima: [(usize, bool); MAX_MINIMA],
    minima_count: usize,
}

impl MinimaFinder {
    fn new(stride: usize) -> MinimaFinder {
        MinimaFinder {
            stride,
            cands: [Candidate::default(); MAX_CANDIDATES],
            n_cands: 0,
            hump: f64::INFINITY,
            hump_index: 0,
            g2: f64::INFINITY,
            g1: f64::INFINITY,
            minima: [(0, false); MAX_MINIMA],
            minima_count: 0,
        }
    }

    /// Sample `i` with gap `g` (NaN: no rail, +inf: cannot touch).
    #[inline(always)]
    fn visit(&mut self, i: usize, g: f64) {
        let (g2, g1) = (self.g2, self.g1);
        if i >= self.stride && g1 < g2 && g1 <= g && g1.is_finite() {
            let candidate = parabola_may_touch(g2, g1, g) && self.n_cands < MAX_CANDIDATES;
            if self.minima_count < MAX_MINIMA {
                self.minima[self.minima_count] = (i - self.stride, candidate);
            }
            self.minima_count += 1;
            if candidate {
                self.cands[self.n_cands] = Candidate {
                    index: i - self.stride,
                    known: [g2, g1, g],
                    hump_before: self.hump,
                    hump_index: self.hump_index,
                    gap: 0.0,
                    s: 0.0,
                };
                self.n_cands += 1;
                self.hump = f64::NEG_INFINITY;
            }
        }
        // NaN (no rail) and INFINITY (not contactable) samples separate patches.
        if g.is_nan() {
            self.hump = f64::INFINITY;
            self.hump_index = i;
        } else if g > self.hump {
            self.hump = g;
            self.hump_index = i;
        }
        self.g2 = g1;
        self.g1 = g;
    }
}

/// Farthest a non-Hertzian patch may reach from its deepest point along s, m (a fully
/// conformal worn profile; S1002 on UIC60 stays within 15 mm).
const NON_HERTZIAN_REACH: f64 = 0.03;

/// A sampled local minimum of the gap and, once refined, its position and depth.
#[derive(Debug, Clone, Copy, Default)]
struct Candidate {
    /// Wheel table index of the sampled minimum.
    index: usize,
    /// The scan's gaps at index - stride, index, index + stride, m.
    known: [f64; 3],
    /// Highest sampled gap between the previous candidate and this one, m (+inf: none).
    hump_before: f64,
    /// Wheel table index of that hump.
    hump_index: usize,
    /// Profile coordinate of the refined minimum, m.
    s: f64,
    /// Refined vertical gap, m.
    gap: f64,
}

/// How much of two neighbouring overlaps is shared: depths `d1`, `d2` > 0 (minus the gaps)
/// of two minima joined by a hump of depth `h` (minus the hump's gap). Returns the
/// reductions (r1, r2) of the two depths, m.
///
/// ```text
///   h <= 0 (the hump clears the rail): r1 = r2 = 0, two separate Hertz patches
///   0 < h <= d_min:  r_min = h (d_max - d_min) / (d_max - h),   r_max = 0
/// ```
///
/// The shallower minimum ends where it merges with the hump (h = d_min, a saddle-node of
/// the gap): there r_min = d_min, so its patch fades to zero depth instead of vanishing with
/// its load (the 1-ms spikes of the main job). At equal depths nothing is reduced, so the
/// two patches may swap roles continuously; sinking both by the same amount keeps the
/// shallower one growing (its depth is (d_min - h)(1 + h / (d_max - h))), so the wheel
/// cannot sink through its rail. Continuous in the pose except at the degenerate point
/// d1 = d2 = h.
fn shared_overlap(d1: f64, d2: f64, h: f64) -> (f64, f64) {
    // Also NaN: no sharing.
    let positive = |v: f64| v > 0.0;
    if !(positive(h) && positive(d1) && positive(d2)) {
        return (0.0, 0.0);
    }
    let (d_min, d_max) = (d1.min(d2), d1.max(d2));
    let h = h.min(d_min);
    let r_min = if d_max - h > 0.0 {
        h * (d_max - d_min) / (d_max - h)
    } else {
        0.0
    };
    if d1 <= d2 {
        (r_min, 0.0)
    } else {
        (0.0, r_min)
    }
}

/// A point of the wheel envelope with its rates along the profile coordinate s.
#[derive(Debug, Clone, Copy)]
struct EnvelopePoint {
    /// Side coordinates of the point, m.
    u: f64,
    z: f64,
    /// du/ds, dz/ds.
    du: f64,
    dz: f64,
    /// Wheel radius and dr/ds there.
    radius: f64,
    radius_slope: f64,
    /// sin and cos of the envelope angle theta.
    st: f64,
    ct: f64,
}

impl EnvelopePoint {
    /// Angle of the envelope's normal to the vertical in side coordinates, rad, positive
    /// towards the flange (see `describe`).
    #[inline]
    fn contact_angle(&self, f: &Frame) -> f64 {
        ((self.st * f.sps - self.radius_slope * f.cps) / self.ct).atan() + f.sf.atan2(f.cf)
    }

    /// (sin gamma, cos gamma) of [`Self::contact_angle`]: from tan g0 = t, (sin g0, cos g0)
    /// = (t, 1) / sqrt(1 + t^2), turned by the roll's (sin phi', cos phi') of the frame.
    #[inline]
    fn contact_normal(&self, f: &Frame) -> (f64, f64) {
        let t = (self.st * f.sps - self.radius_slope * f.cps) / self.ct;
        let c0 = 1.0 / (1.0 + t * t).sqrt();
        let s0 = t * c0;
        (s0 * f.cf + c0 * f.sf, c0 * f.cf - s0 * f.sf)
    }
}

/// The pose in one side's coordinates with its trigonometry.
#[derive(Debug, Clone, Copy)]
struct Frame {
    sign: f64,
    yw: f64,
    z: f64,
    sf: f64,
    cf: f64,
    sps: f64,
    cps: f64,
    tps: f64,
}

impl Frame {
    #[inline]
    fn new(side: Side, pose: &WheelsetPose) -> Frame {
        Frame::with_trig(side, pose, &PoseTrig::of(pose))
    }

    /// [`Frame::new`] with the pose's trigonometry given (`trig` is `PoseTrig::of(pose)`).
    #[inline]
    fn with_trig(side: Side, pose: &WheelsetPose, trig: &PoseTrig) -> Frame {
        let sign = side.sign();
        // The side's roll and yaw are sign x the pose's.
        let (sr, cr) = (sign * trig.sin_roll, trig.cos_roll);
        let (sy, cy) = (sign * trig.sin_yaw, trig.cos_yaw);
        // Same axle direction as yaw-then-roll, written as roll-then-yaw about track axes.
        let sps = sy * cr;
        let cps = (1.0 - sps * sps).sqrt();
        // phi' = atan2(sin phi, cos psi cos phi); its sine and cosine without the atan2.
        let h = (sr * sr + cy * cy * cr * cr).sqrt();
        Frame {
            sign,
            yw: sign * pose.y,
            z: pose.z,
            sf: sr / h,
            cf: cy * cr / h,
            sps,
            cps,
            tps: sps / cps,
        }
    }

    /// The envelope point (u, z, x) in the track frame relative to the wheelset centre.
    #[inline]
    fn track_point(&self, u: f64, z: f64, x: f64) -> Vector3<f64> {
        Vector3::new(x, self.sign * (u - self.yw), z - self.z)
    }

    /// The contact frame (normal, longitudinal, lateral) in the track frame for contact angle
    /// `gamma`: the normal force on the wheel is along (0, -sin gamma, cos gamma) in side
    /// coordinates; lateral = normal x longitudinal.
    #[inline]
    fn contact_frame(&self, gamma: f64) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        self.contact_frame_of(gamma.sin(), gamma.cos())
    }

    /// [`Self::contact_frame`] from sin gamma and cos gamma.
    #[inline]
    fn contact_frame_of(
        &self,
        sin_gamma: f64,
        cos_gamma: f64,
    ) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let normal = Vector3::new(0.0, -self.sign * sin_gamma, cos_gamma);
        let longitudinal = Vector3::x();
        (normal, longitudinal, normal.cross(&longitudinal))
    }

    /// Envelope point (u, z, x) of the wheel slice at axle coordinate `eta` with radius `r`
    /// and slope `dr` = dr/ds, in side coordinates (absolute u and z, x from the centre).
    #[inline]
    fn envelope(&self, eta: f64, r: f64, dr: f64) -> (f64, f64, f64) {
        let st = (-dr * self.tps).clamp(-0.95, 0.95);
        let ct = (1.0 - st * st).sqrt();
        let up = eta * self.cps + r * st * self.sps;
        let zp = -r * ct;
        let x = -eta * self.sps + r * st * self.cps;
        (
            self.yw + up * self.cf - zp * self.sf,
            self.z + up * self.sf + zp * self.cf,
            x,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (xorshift64*), uniform in [-1, 1).
    pub(super) struct Noise(pub(super) u64);
    impl Noise {
        pub(super) fn next(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            let x = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
            x as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    /// Loaded wheels from the tread to the flange: rest poses sunk by 20-90 um, with yaw and
    /// roll, on both sides.
    pub(super) fn loaded_poses(c: &WheelRailContact) -> Vec<(Side, WheelsetPose, f64)> {
        let mut poses = Vec::new();
        for (k, y) in [-7.5e-3, -5.9e-3, -3e-3, -0.4e-3, 1.7e-3, 4.2e-3, 6.5e-3]
            .into_iter()
            .enumerate()
        {
            for (m, yaw) in [0.0, 2.5e-3, -6e-3].into_iter().enumerate() {
                let Some((rest, _, _)) = c.rigid_contact(y, yaw, 0.0, 0.0) else {
                    continue;
                };
                let depth = [20e-6, 45e-6, 90e-6][(k + m) % 3];
                let pose = WheelsetPose {
                    z: rest.z - depth,
                    roll: rest.roll + [0.0, 1.5e-3, -2e-3][(k + 2 * m) % 3],
                    ..rest
                };
                for side in [Side::Left, Side::Right] {
                    poses.push((side, pose, [0.0, 3e-5, -2e-5][(k + m) % 3]));
                }
            }
        }
        poses
    }

    /// Over `grid_poses` and both wheels: the patches with the range table's window and over
    /// the whole reach (stride 1), asserted to be as many, then `check(pose, side, narrow, full)`.
    fn narrow_and_full_scans(
        c: &WheelRailContact,
        mut check: impl FnMut(&WheelsetPose, Side, &Patches, &Patches),
    ) {
        let (mut narrow, mut full) = (Patches::default(), Patches::default());
        for pose in grid_poses(c) {
            for side in [Side::Left, Side::Right] {
                c.patches_with(side, &pose, 0.0, 1, true, &mut narrow);
                c.patches_with(side, &pose, 0.0, 1, false, &mut full);
                assert_eq!(narrow.count, full.count, "{pose:?} {side:?}");
                check(&pose, side, &narrow, &full);
            }
        }
    }

    /// The dense grid of poses of `range_table_scan_finds_the_full_scan_patches`: shifts
    /// -14..14 mm every 0.35 mm (off the range table's 0.25-mm nodes), yaw -0.04..0.04, roll
    /// offsets from the rigid contact of -8..8 mrad, overlaps 5..250 um.
    fn grid_poses(c: &WheelRailContact) -> Vec<WheelsetPose> {
        let mut poses = Vec::new();
        for iy in -40i32..=40 {
            let y = iy as f64 * 0.35e-3;
            for (k, yaw) in [-0.04, -0.013, 0.0, 0.007, 0.025, 0.04]
                .into_iter()
                .enumerate()
            {
                let Some((rest, _, _)) = c.rigid_contact(y, yaw, 0.0, 0.0) else {
                    continue;
                };
                for (m, depth) in [5e-6, 40e-6, 110e-6, 250e-6].into_iter().enumerate() {
                    let droll = [-8e-3, -2.5e-3, 0.0, 3.1e-3, 8e-3]
                        [(k + m + iy.unsigned_abs() as usize) % 5];
                    poses.push(WheelsetPose {
                        z: rest.z - depth,
                        roll: rest.roll + droll,
                        ..rest
                    });
                }
            }
        }
        poses
    }

    /// That a pose walk of the kept-window tests made enough calls (`calls`), half of them
    /// or more loaded (`loaded` patches), for its bit-for-bit comparisons to mean something.
    pub(super) fn assert_walk_loaded(calls: u64, loaded: usize) {
        assert!(
            calls > 10_000 && loaded > calls as usize / 2,
            "{calls} {loaded}"
        );
    }

    /// A random walk of the pose about `rest` over `rail_z0` (strips/window.rs's and
    /// minima_window.rs's tests): `steps` poses, each step from 1 nm to 10 um (and 1e-9 ..
    /// 1e-5 rad) in every coordinate at once and in the rail height, back at the start every
    /// 50 steps.
    pub(super) fn walk_poses(
        noise: &mut Noise,
        rest: WheelsetPose,
        rail_z0: f64,
        steps: usize,
    ) -> Vec<(WheelsetPose, f64)> {
        let (mut pose, mut rail_z) = (rest, rail_z0);
        let mut walk = Vec::with_capacity(steps);
        for step in 0..steps {
            let scale = [1e-9, 1e-8, 1e-7, 3e-7, 1e-6, 1e-5][step % 6];
            pose.y += scale * noise.next();
            pose.z += scale * noise.next();
            pose.roll += scale * noise.next();
            pose.yaw += scale * noise.next();
            rail_z += scale * noise.next();
            if step % 50 == 49 {
                (pose, rail_z) = (rest, rail_z0);
            }
            walk.push((pose, rail_z));
        }
        walk
    }

    /// S1002 on UIC60 in the default geometry (shared with the submodules' tests).
    pub(super) fn standard() -> WheelRailContact {
        WheelRailContact::new(
            &WheelProfile::s1002(),
            &RailProfile::uic60(),
            &ContactGeometry::default(),
        )
        .unwrap()
    }

    #[test]
    fn shipped_files_build_the_standard_model() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("resources/profiles");
        let g = ContactGeometry::default();
        let c = WheelRailContact::from_files(&dir.join("s1002.txt"), &dir.join("uic60.txt"), &g)
            .unwrap();
        let (pose, gl, _) = c.rigid_contact(0.0, 0.0, 0.0, 0.0).unwrap();
        let (pose0, gl0, _) = standard().rigid_contact(0.0, 0.0, 0.0, 0.0).unwrap();
        // The files hold the generated profiles to 1e-6 mm: same contact to 0.1 um.
        assert!((pose.z - pose0.z).abs() < 1e-7 && (gl.wheel_y - gl0.wheel_y).abs() < 1e-4);
        let e = WheelRailContact::from_files(&dir.join("missing.txt"), &dir.join("uic60.txt"), &g);
        assert!(matches!(
            e,
            Err(ContactError::Profile(ProfileError::Io { .. }))
        ));
        let bad = ContactGeometry {
            gauge: f64::NAN,
            ..g
        };
        assert!(matches!(
            WheelRailContact::new(&WheelProfile::s1002(), &RailProfile::uic60(), &bad),
            Err(ContactError::Parameter { name: "gauge", .. })
        ));
    }

    #[test]
    fn coarse_scan_finds_the_dense_scan_patches() {
        // The scan `patches` runs (every SCAN_STRIDE-th sample, narrowed by the range table)
        // must find the same patches (count, depth to 0.05 um + 0.1%, position to 0.1 mm) as
        // the scan of every 0.5-mm sample over the whole reach, over lateral shifts -12..12 mm,
        // yaw to +-0.04 rad, roll offsets and overlaps 20..150 um. (A 1.5-mm stride passed
        // this but missed a yawed flange contact in the wagon: SCAN_STRIDE is 1.)
        let c = standard();
        let (mut fast, mut dense) = (Patches::default(), Patches::default());
        let mut compared = 0;
        for iy in -24..=24 {
            for (yaw, roll) in [(0.0, 0.0), (0.02, 0.0), (-0.04, 0.01), (0.04, -0.01)] {
                let y = iy as f64 * 0.5e-3;
                let Some((rest, _, _)) = c.rigid_contact(y, yaw, 0.0, 0.0) else {
                    continue;
                };
                for (k, depth) in [20e-6, 60e-6, 150e-6].into_iter().enumerate() {
                    let pose = WheelsetPose {
                        z: rest.z - depth,
                        roll: rest.roll + roll * k as f64 / 10.0,
                        ..rest
                    };
                    for side in [Side::Left, Side::Right] {
                        c.patches_with(side, &pose, 0.0, SCAN_STRIDE, true, &mut fast);
                        c.patches_with(side, &pose, 0.0, 1, false, &mut dense);
                        assert_eq!(
                            fast.count, dense.count,
                            "y {y} yaw {yaw} roll {} {side:?}",
                            pose.roll
                        );
                        for (a, b) in fast.as_slice().iter().zip(dense.as_slice()) {
                            let tol = 5e-8 + 1e-3 * b.penetration;
                            assert!(
                                (a.penetration - b.penetration).abs() < tol,
                                "{pose:?} {side:?} {a:?} {b:?}"
                            );
                            assert!((a.wheel_y - b.wheel_y).abs() < 1e-4, "{a:?} {b:?}");
                        }
                        compared += fast.count;
                    }
                }
            }
        }
        assert!(compared > 500, "{compared}");
    }

    #[test]
    fn range_table_scan_finds_the_full_scan_patches() {
        // The range table only narrows the scan to where the minima that can touch lie: the
        // patches must be exactly those of the scan over the rail head's whole reach (same
        // samples, same refinement: equal to rounding), over a dense set of poses: shifts
        // -14..14 mm every 0.35 mm (off the table's 0.25-mm nodes), yaw -0.04..0.04, roll
        // offsets from the rigid contact of -8..8 mrad, overlaps 5..250 um, both wheels.
        let c = standard();
        let (mut compared, mut two) = (0, 0);
        narrow_and_full_scans(&c, |pose, side, narrow, full| {
            for (a, b) in narrow.as_slice().iter().zip(full.as_slice()) {
                assert!(
                    (a.penetration - b.penetration).abs() <= 1e-12
                        && (a.wheel_y - b.wheel_y).abs() <= 1e-12,
                    "{pose:?} {side:?} {a:?} {b:?}"
                );
            }
            compared += full.count;
            two += usize::from(full.count >= 2);
        });
        println!("range table: {compared} patches compared, {two} wheels with 2+ patches");
        assert!(compared > 2000 && two > 30, "{compared} {two}");
    }

    #[test]
    fn vertex_refinement_finds_the_bracketed_minima() {
        // `Refine::FromVertex` (the default) and `Refine::Bracketed` (the reference) solve the
        // same equation, d(gap)/ds = 0 on the same side of the sampled minimum: over the poses
        // of `range_table_scan_finds_the_full_scan_patches` they must give the same number of
        // patches, each at the same place within the bracketed search's tolerance (0.1 um;
        // the vertex refinement's 10-nm step criterion leaves it within ~1e-9 m of the root),
        // and the Hertz force within 1e-4 of the reference's: the gap is stationary there (an error e in s
        // moves it by g'' e^2 / 2), but the contact angle and the curvatures follow s; on the
        // flange at 70 degrees the bracketed search stops 7.8e-8 m from the root (slope
        // 1.5e-4), which moves the Hertz constant by 1.0e-5. The exception, counted and
        // bounded: where the gap is flat (conformal contact at the flange root, 0.5 rad) it
        // can have two minima within one sample interval, 40 um apart and 6e-8 m different in
        // depth, and the two searches may converge to different ones (both to a slope below
        // 1e-6); then the depths must agree within 1e-7 m.
        let fast = standard();
        let reference = standard().with_refine(Refine::Bracketed);
        let (mut a, mut b) = (Patches::default(), Patches::default());
        let (mut compared, mut flange, mut other_minimum) = (0, 0, 0);
        let (mut largest_shift, mut largest_force) = (0.0f64, 0.0f64);
        for pose in grid_poses(&fast) {
            for side in [Side::Left, Side::Right] {
                fast.patches(side, &pose, 0.0, &mut a);
                reference.patches(side, &pose, 0.0, &mut b);
                assert_eq!(a.count, b.count, "{pose:?} {side:?}");
                let f = Frame::new(side, &pose);
                for (p, q) in a.as_slice().iter().zip(b.as_slice()) {
                    let shift = (p.wheel_y - q.wheel_y).abs();
                    let (_, slope_p) = fast.gap_slope(&f, p.wheel_y, 0.0);
                    let (_, slope_q) = fast.gap_slope(&f, q.wheel_y, 0.0);
                    let case = format!("{pose:?} {side:?} {p:?} {q:?} slopes {slope_p} {slope_q}");
                    if shift > 1e-7 {
                        let depth_p = p.penetration / p.contact_angle.cos();
                        let depth_q = q.penetration / q.contact_angle.cos();
                        assert!(
                            slope_p.abs().max(slope_q.abs()) <= 1e-6
                                && (depth_p - depth_q).abs() <= 1e-7,
                            "{case}"
                        );
                        other_minimum += 1;
                        continue;
                    }
                    largest_shift = largest_shift.max(shift);
                    let force =
                        (p.hertz_force() - q.hertz_force()).abs() / q.hertz_force().max(1.0);
                    largest_force = largest_force.max(force);
                    assert!(force <= 1e-4, "{case}");
                    flange += usize::from(p.contact_angle.abs() > 0.5);
                }
                compared += a.count;
            }
        }
        println!(
            "vertex refinement: {compared} patches compared ({flange} on the flange), largest \
             shift in s {largest_shift:.2e} m, of the force {largest_force:.2e}; \
             {other_minimum} at another minimum of a flat gap"
        );
        assert!(compared > 2000 && flange > 100, "{compared} {flange}");
        assert!(
            other_minimum * 100 <= compared,
            "{other_minimum} of {compared}"
        );
    }

    #[test]
    fn strip_window_keeps_every_loaded_strip() {
        // The strip contact evaluates only the strips near the contact (the search window,
        // extended until the gap clears the rail, and inside it only intervals the gap may
        // dip into; strips.rs). Skipping is exact only if no skipped strip carries load: the
        // patches must equal those of every strip over the rail head's whole reach, over the
        // poses of `range_table_scan_finds_the_full_scan_patches`, at 1:20 and 1:40 and on
        // the measured worn wheel (its wide hollow contact).
        let worn = {
            let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("resources/profiles");
            let w = WheelProfile::from_file(&dir.join("worn_hh_wheel.txt")).unwrap();
            let g = ContactGeometry {
                rail_inclination: 0.025,
                ..ContactGeometry::default()
            };
            WheelRailContact::new(&w, &RailProfile::uic60(), &g).unwrap()
        };
        let at_140 = WheelRailContact::new(
            &WheelProfile::s1002(),
            &RailProfile::uic60(),
            &ContactGeometry {
                rail_inclination: 0.025,
                ..ContactGeometry::default()
            },
        )
        .unwrap();
        let (mut compared, mut two, mut worst) = (0, 0, 0.0f64);
        for c in [standard(), at_140, worn] {
            let c = c.with_normal_model(NormalModel::Strips);
            narrow_and_full_scans(&c, |pose, side, narrow, full| {
                for (a, b) in narrow.as_slice().iter().zip(full.as_slice()) {
                    let d = (a.hertz_force() - b.hertz_force()).abs() / b.hertz_force().max(1.0);
                    worst = worst.max(d);
                    assert!(
                        d <= 1e-12 && (a.wheel_y - b.wheel_y).abs() <= 1e-12,
                        "{pose:?} {side:?} {a:?} {b:?}"
                    );
                }
                compared += full.count;
                two += usize::from(full.count >= 2);
            });
        }
        println!("strip window: {compared} patches compared, {two} wheels with 2+ patches, worst relative force difference {worst:e}");
        assert!(compared > 4000 && two > 10, "{compared} {two}");
    }

    /// Frames of three poses (centred, yawed and rolled both ways) on both sides, each with
    /// 60 profile coordinates from -50 to 28 mm off the wheel table's nodes: tread and flange.
    fn envelope_samples() -> Vec<(Frame, f64)> {
        let mut samples = Vec::new();
        for (y, yaw, roll) in [(3e-3, 0.0, 0.0), (8e-3, 0.02, 0.004), (-8e-3, -0.04, -0.01)] {
            let pose = WheelsetPose {
                y,
                z: 0.46,
                roll,
                yaw,
            };
            for side in [Side::Left, Side::Right] {
                let f = Frame::new(side, &pose);
                samples.extend((0..60).map(|k| (f, -0.050 + k as f64 * 1.3e-3 + 0.123e-3)));
            }
        }
        samples
    }

    #[test]
    fn gap_slope_is_the_derivative_of_the_gap() {
        // The gap of `gap_slope` is `gap_at`'s, and the analytic d(gap)/ds equals the central
        // difference of the gap (1 um step), away from the wheel table's nodes: with yaw the envelope uses dr/ds, whose derivative
        // jumps at the nodes of the C1 Hermite wheel, so there the slope has a small step.
        let c = standard();
        for (f, s) in envelope_samples() {
            let (g, d) = c.gap_slope(&f, s, 0.0);
            let h = 1e-6;
            let fd = (c.gap_at(&f, s + h, 0.0) - c.gap_at(&f, s - h, 0.0)) / (2.0 * h);
            if g.abs() > 0.5 {
                continue;
            }
            // Bit for bit: `refine_slope` returns this gap for `gap_at`'s.
            assert_eq!(g.to_bits(), c.gap_at(&f, s, 0.0).to_bits(), "s {s}");
            assert!(
                (d - fd).abs() < 1e-3 * (1.0 + fd.abs()),
                "s {s} {f:?}: {d} vs {fd}"
            );
        }
    }

    #[test]
    fn contact_normal_is_the_contact_angles_sine_and_cosine() {
        // `describe` takes (sin gamma, cos gamma) from tan g0 and the frame's roll pair instead
        // of the angle's trigonometry: the same unit vector to round-off, over the tread and
        // the flange (s -50 .. 28 mm) with roll and yaw.
        let c = standard();
        let mut worst = 0.0f64;
        for (f, s) in envelope_samples() {
            let e = c.envelope_rate(&f, s);
            let gamma = e.contact_angle(&f);
            let (sg, cg) = e.contact_normal(&f);
            worst = worst
                .max((sg - gamma.sin()).abs())
                .max((cg - gamma.cos()).abs())
                .max((sg.atan2(cg) - gamma).abs());
        }
        assert!(worst < 1e-14, "{worst:e}");
    }

    #[test]
    fn a_wheels_frame_from_the_poses_trigonometry_is_its_own_bit_for_bit() {
        // The wagon passes the kinematics' sin_cos of the wheelset's roll and yaw to both
        // wheels; the right wheel's side roll and yaw are their negatives, whose sin_cos the
        // frame used to evaluate itself. Over roll and yaw of both signs from 1e-300 to 0.3 rad
        // and exact zeros, the frame must be that one to the bit (a libm whose sin is not odd
        // or cos not even to the bit would fail here: then only round-off would differ).
        let mut angles = vec![0.0, -0.0];
        for k in 0..400 {
            let x = 0.3 * (k as f64 * 0.37).sin().abs() * 10f64.powi(-(k % 9) * 2);
            angles.extend([x, -x, 1e-300 * (k + 1) as f64]);
        }
        let bits =
            |f: &Frame| [f.sign, f.yw, f.z, f.sf, f.cf, f.sps, f.cps, f.tps].map(f64::to_bits);
        for (i, &roll) in angles.iter().enumerate() {
            let yaw = angles[(i * 7 + 3) % angles.len()];
            let pose = WheelsetPose {
                y: 3e-3 * roll.signum(),
                z: 0.457,
                roll,
                yaw,
            };
            for side in [Side::Left, Side::Right] {
                let sign = side.sign();
                let own = PoseTrig::of(&WheelsetPose {
                    roll: sign * roll,
                    yaw: sign * yaw,
                    ..pose
                });
                // The frame's own trigonometry of the side's angles, written as it was.
                let sps = own.sin_yaw * own.cos_roll;
                let cps = (1.0 - sps * sps).sqrt();
                let h = (own.sin_roll * own.sin_roll
                    + own.cos_yaw * own.cos_yaw * own.cos_roll * own.cos_roll)
                    .sqrt();
                let reference = Frame {
                    sign,
                    yw: sign * pose.y,
                    z: pose.z,
                    sf: own.sin_roll / h,
                    cf: own.cos_yaw * own.cos_roll / h,
                    sps,
                    cps,
                    tps: sps / cps,
                };
                let shared = Frame::with_trig(side, &pose, &PoseTrig::of(&pose));
                assert_eq!(
                    bits(&shared),
                    bits(&reference),
                    "roll {roll:e}, yaw {yaw:e}, {side:?}"
                );
            }
        }
    }

    #[test]
    fn elliptic_integrals() {
        // K(0.5) = 1.854074677, E(0.5) = 1.350643881 (Abramowitz & Stegun table 17.1).
        let (k, e) = elliptic_ke(0.5);
        assert!((k - 1.854_074_677).abs() < 1e-8 && (e - 1.350_643_881).abs() < 1e-8);
    }

    #[test]
    fn hertz_sphere_closed_form() {
        // Sphere R = 0.46 m on a plane: a = (3 P R / (4 E*))^(1/3), delta = a^2 / R.
        let (e, nu, r, p): (f64, f64, f64, f64) = (210e9, 0.28, 0.46, 50e3);
        let es = e / (2.0 * (1.0 - nu * nu));
        let a = (3.0 * p * r / (4.0 * es)).cbrt();
        let delta = a * a / r;
        let h = hertz(0.5 / r, 0.5 / r, e, nu, delta);
        assert!((h.stiffness * delta.powf(1.5) / p - 1.0).abs() < 1e-6);
        assert!((h.semi_axis_a / a - 1.0).abs() < 1e-6 && (h.semi_axis_b / a - 1.0).abs() < 1e-6);
    }

    #[test]
    fn hertz_ellipse_satisfies_johnson_relations() {
        // Johnson (1985) eqs. 4.36-4.39: for a chosen eccentricity the curvatures follow;
        // the table must give back a, b and delta for those curvatures (to 0.2%).
        let (e_mod, nu, p) = (210e9, 0.28, 80e3);
        let es = e_mod / (2.0 * (1.0 - nu * nu));
        for m in [0.3f64, 0.8, 0.95, 0.995] {
            let (k, e) = elliptic_ke(m);
            let a: f64 = 6e-3;
            let b = a * (1.0 - m).sqrt();
            let p0 = 1.5 * p / (std::f64::consts::PI * a * b);
            let a_small = p0 * b / (es * a * a) * (k - e) / m;
            let b_large = p0 * b / (es * a * a) * (e / (1.0 - m) - k) / m;
            let delta = p0 * b * k / es;
            // a along the smaller curvature: pass it as the rolling curvature.
            let h = hertz(a_small, b_large, e_mod, nu, delta);
            assert!(
                (h.semi_axis_a / a - 1.0).abs() < 2e-3,
                "m {m}: a {}",
                h.semi_axis_a
            );
            assert!(
                (h.semi_axis_b / b - 1.0).abs() < 2e-3,
                "m {m}: b {}",
                h.semi_axis_b
            );
            assert!(
                (h.stiffness * delta.powf(1.5) / p - 1.0).abs() < 2e-3,
                "m {m}"
            );
            // Swapped directions swap the axes.
            let hs = hertz(b_large, a_small, e_mod, nu, delta);
            assert!((hs.semi_axis_b / a - 1.0).abs() < 2e-3);
        }
    }

    #[test]
    fn normal_force_never_tensile() {
        // Eq. 6: K delta^1.5 + C ddelta |delta|.
        assert_eq!(
            normal_force(1e10, 1e9, 1e-4, 0.1),
            1e10 * 1e-6 + 1e9 * 0.1 * 1e-4
        );
        assert_eq!(normal_force(1e10, 1e9, -1e-4, 0.0), 0.0);
        assert_eq!(normal_force(1e10, 1e9, 1e-4, -1e3), 0.0);
        assert_eq!(normal_force(1e10, 1e9, f64::NAN, 0.0), 0.0);
    }

    #[test]
    fn lifted_and_wild_poses_are_safe() {
        let c = standard();
        let mut p = Patches::default();
        let lifted = WheelsetPose {
            z: 0.6,
            ..Default::default()
        };
        c.patches(Side::Left, &lifted, 0.0, &mut p);
        assert_eq!(p.count, 0);
        for iy in -16..=16 {
            for ir in -2..=2 {
                for iw in -2..=2 {
                    let pose = WheelsetPose {
                        y: iy as f64 * 5e-3,
                        z: 0.46 - 0.002 + ir as f64 * 1e-3,
                        roll: ir as f64 * 0.025,
                        yaw: iw as f64 * 0.025,
                    };
                    for side in [Side::Left, Side::Right] {
                        c.patches(side, &pose, 0.0, &mut p);
                        for q in p.as_slice() {
                            assert!(q.penetration > 0.0 && q.penetration.is_finite());
                            assert!(q.hertz_stiffness.is_finite() && q.semi_axis_a.is_finite());
                            assert!(q.point.iter().all(|v| v.is_finite()));
                        }
                    }
                }
            }
        }
        c.patches(
            Side::Left,
            &WheelsetPose {
                y: f64::NAN,
                ..lifted
            },
            0.0,
            &mut p,
        );
        assert_eq!(p.count, 0);
    }

    #[test]
    fn centred_wheelset_gives_mirror_patches() {
        for model in [NormalModel::Hertz, NormalModel::SemiHertzian] {
            mirror_patches(&standard().with_normal_model(model));
        }
    }

    #[test]
    fn semi_hertzian_tread_patch_is_close_to_hertz() {
        // On the tread of S1002 / UIC60 1:20 the gap is close to quadratic over the patch, so
        // the semi-Hertzian patch, exact for a quadratic gap (kik_piotrowski tests), must be
        // close to Hertz's: force, area and position, for loads up to 16 kN on the left wheel
        // at y = 2 mm. Measured at 10, 20, 35 um: force -3.8 / -1.5 / +1.0 %, area -8.4 /
        // -1.7 / +5.0 %, centre 0.03 / 0.10 / 0.22 mm from the deepest point: the ~10 mm wide
        // tread patch sees the profile curvatures change across it (at 100 um, 80 kN, the
        // force is 6.8 % and the area 19 % above Hertz's).
        let hertz = standard();
        let semi = standard().with_normal_model(NormalModel::SemiHertzian);
        let (pose, _, _) = hertz.rigid_contact(2e-3, 0.0, 0.0, 0.0).unwrap();
        for sink in [10e-6, 20e-6, 35e-6] {
            let pose = WheelsetPose {
                z: pose.z - sink,
                ..pose
            };
            let (mut h, mut k) = (Patches::default(), Patches::default());
            hertz.patches(Side::Left, &pose, 0.0, &mut h);
            semi.patches(Side::Left, &pose, 0.0, &mut k);
            assert_eq!(h.count, 1);
            assert_eq!(k.count, 1);
            let (h, k) = (h.patch[0], k.patch[0]);
            let area = |p: &ContactPatch| std::f64::consts::PI * p.semi_axis_a * p.semi_axis_b;
            let (e_n, e_area, shift) = (
                k.hertz_force() / h.hertz_force() - 1.0,
                area(&k) / area(&h) - 1.0,
                (k.wheel_y - h.wheel_y).abs(),
            );
            println!(
                "sink {sink:e}: N {:.0} / {:.0} ({e_n:+.4}), area {e_area:+.4}, centre shift {:.3} mm, p0 {:.0} / {:.0} MPa",
                k.hertz_force(),
                h.hertz_force(),
                shift * 1e3,
                k.peak_pressure() * 1e-6,
                h.peak_pressure() * 1e-6
            );
            assert!(e_n.abs() < 0.05 && e_area.abs() < 0.15 && shift < 0.5e-3);
        }
    }

    fn mirror_patches(c: &WheelRailContact) {
        let (pose, gl, gr) = c.rigid_contact(0.0, 0.0, 0.0, 0.0).unwrap();
        assert!(pose.roll.abs() < 1e-12 && (gl.gap - gr.gap).abs() < 1e-12);
        let pose = WheelsetPose {
            z: pose.z - 50e-6,
            ..pose
        };
        let (mut l, mut r) = (Patches::default(), Patches::default());
        c.patches(Side::Left, &pose, 0.0, &mut l);
        c.patches(Side::Right, &pose, 0.0, &mut r);
        assert_eq!(l.count, r.count);
        assert!(l.count >= 1);
        for (a, b) in l.as_slice().iter().zip(r.as_slice()) {
            assert!((a.penetration - b.penetration).abs() < 1e-12);
            assert!((a.point.y + b.point.y).abs() < 1e-12 && (a.point.z - b.point.z).abs() < 1e-12);
            assert!(
                (a.normal.y + b.normal.y).abs() < 1e-12 && (a.normal.z - b.normal.z).abs() < 1e-12
            );
            assert!((a.hertz_stiffness - b.hertz_stiffness).abs() < 1e-6 * a.hertz_stiffness);
        }
    }

    /// Total normal force and vertical and lateral (track y) force of one wheel's patches,
    /// Hertz only (eq. 6 without damping), N.
    fn wheel_forces(c: &WheelRailContact, side: Side, pose: &WheelsetPose) -> (f64, f64, f64) {
        let mut p = Patches::default();
        c.patches(side, pose, 0.0, &mut p);
        p.as_slice().iter().fold((0.0, 0.0, 0.0), |acc, q| {
            let n = q.hertz_force();
            (acc.0 + n, acc.1 + n * q.normal.z, acc.2 + n * q.normal.y)
        })
    }

    #[test]
    fn shared_overlap_limits() {
        // The defining limits of `shared_overlap` (its doc): a hump above the rail shares
        // nothing; at the merge (h = d_min) the shallower loses its whole depth; at equal
        // depths nothing is shared; the deeper is never reduced; NaN shares nothing.
        assert_eq!(shared_overlap(30e-6, 40e-6, -1e-6), (0.0, 0.0));
        let (r1, r2) = shared_overlap(30e-6, 40e-6, 30e-6);
        assert!((r1 - 30e-6).abs() < 1e-18 && r2 == 0.0);
        assert_eq!(shared_overlap(30e-6, 30e-6, 10e-6), (0.0, 0.0));
        let (r1, r2) = shared_overlap(40e-6, 30e-6, 10e-6);
        // r_min = h (d_max - d_min) / (d_max - h) = 10 x 10 / 30 um.
        assert!(r1 == 0.0 && (r2 - 10e-6 / 3.0).abs() < 1e-18);
        assert_eq!(shared_overlap(f64::NAN, 30e-6, 10e-6), (0.0, 0.0));
    }

    #[test]
    fn patch_sum_is_continuous_through_merging() {
        // Regression: the main job's right wheel of wheelset 1 at t = 2.218 s (y -2.119 mm,
        // yaw -0.56 mrad, roll -5.68 mrad) had a tread patch (s = +5.3 mm) and a flange-root
        // patch (s = -14.3 mm), both ~31 um deep; when the gap between them dipped below zero
        // the two were merged into the deeper one and the normal force fell from 35 to 17 kN
        // in one step. Lowering the wheelset through that state must change the total force
        // smoothly: by Hertz, dN/dz = 1.5 N / delta ~ 1e9 N/m, i.e. ~50 N per 0.05-um step
        // (a dropped patch would be a jump of several kN).
        let c = standard();
        let rest = c
            .rigid_contact(-2.119e-3, -0.56e-3, 0.0, 0.0)
            .map(|r| r.0)
            .unwrap();
        let base = WheelsetPose {
            roll: rest.roll - 5.68e-3,
            ..rest
        };
        // Height at which the right wheel just touches.
        let touch = c.min_gap(Side::Right, &base, 0.0).unwrap().gap;
        let base = WheelsetPose {
            z: base.z - touch,
            ..base
        };
        let (mut prev, mut two, mut max_jump, mut max_step) = (None, 0, 0.0f64, 0.0f64);
        let mut p = Patches::default();
        for k in 0..=2400 {
            // Down to 120 um below first contact of the right wheel.
            let pose = WheelsetPose {
                z: base.z + 20e-6 - k as f64 * 0.05e-6,
                ..base
            };
            c.patches(Side::Right, &pose, 0.0, &mut p);
            if p.count >= 2 {
                two += 1;
            }
            let (n, _, _) = wheel_forces(&c, Side::Right, &pose);
            if let Some(q) = prev {
                let d: f64 = n - q;
                max_jump = max_jump.max(d.abs());
                max_step = max_step.max(1.5 * n / (pose.z - base.z).abs().max(1e-6) * 0.05e-6);
            }
            prev = Some(n);
        }
        println!("merge sweep: {two} poses with 2 patches, max force step {max_jump:.0} N");
        assert!(
            two > 100,
            "the sweep must pass through two-point contact: {two}"
        );
        assert!(max_jump < 300.0, "normal force jumps by {max_jump} N");
    }

    /// Equilibrium of the right wheel under vertical load `load` at lateral shift `y`:
    /// the height by a secant iteration from `z`; returns (z, N, lateral force, s of the
    /// deepest patch).
    fn loaded_wheel(
        c: &WheelRailContact,
        y: f64,
        yaw: f64,
        roll: f64,
        load: f64,
        z: f64,
    ) -> (f64, f64, f64, f64) {
        let vert = |z: f64| {
            let pose = WheelsetPose { y, z, roll, yaw };
            wheel_forces(c, Side::Right, &pose).1 - load
        };
        // Bracket: the load falls monotonically as the wheelset rises.
        let (mut hi, mut lo) = (z + 5e-6, z - 5e-6);
        let (mut f_hi, mut f_lo) = (vert(hi), vert(lo));
        while f_hi > 0.0 {
            hi += 20e-6;
            f_hi = vert(hi);
        }
        while f_lo < 0.0 {
            lo -= 20e-6;
            f_lo = vert(lo);
            assert!(
                lo > z - 5e-3,
                "no load {load} N at y {y} down to z {lo}: {f_lo}"
            );
        }
        // Illinois regula falsi; where the load is discontinuous in z (a geometric jump) the
        // bracket closes on the discontinuity.
        let (mut z1, mut f1, mut last) = (lo, f_lo, 0i8);
        for _ in 0..200 {
            z1 = hi - f_hi * (hi - lo) / (f_hi - f_lo);
            f1 = vert(z1);
            if f1.abs() < 1e-3 || hi - lo < 1e-13 {
                break;
            }
            if f1 > 0.0 {
                lo = z1;
                f_lo = f1;
                if last == 1 {
                    f_hi *= 0.5;
                }
                last = 1;
            } else {
                hi = z1;
                f_hi = f1;
                if last == -1 {
                    f_lo *= 0.5;
                }
                last = -1;
            }
        }
        assert!(
            f1.abs() < 1.0 || hi - lo < 1e-12,
            "no equilibrium at y {y}: {f1}"
        );
        let pose = WheelsetPose {
            y,
            z: z1,
            roll,
            yaw,
        };
        let (n, _, q) = wheel_forces(c, Side::Right, &pose);
        let mut p = Patches::default();
        c.patches(Side::Right, &pose, 0.0, &mut p);
        let deepest = p.as_slice().iter().fold((0.0f64, 0.0), |b, x| {
            if x.penetration > b.0 {
                (x.penetration, x.wheel_y)
            } else {
                b
            }
        });
        (z1, n, q, deepest.1)
    }

    #[test]
    fn wheel_force_is_continuous_through_tread_to_flange() {
        // A pose sweep through the tread -> flange-root -> flange transition of the right
        // wheel with yaw and roll, at a fixed vertical load P = 33 kN (the static wheel
        // load), the wheelset height solved for each y. The sum of the patches' normal forces
        // and their lateral force must be continuous in y. Test of continuity: every step of
        // 0.02 mm whose force changes by more than 1 kN is bisected 10 times towards its
        // larger half; a continuous force then changes by ~1/1000 of the step (at most a few
        // tens of N with the flange's ~1e9 N/m), a jump keeps its size. A patch dropped by a
        // merge or found late is a jump of kN.
        // The allowed exception is geometric, not the search: the single minimum of the
        // gap sliding along the conformal flange root (s ~ -32..-34 mm) jumps to the flange
        // face (s ~ -38 mm, angle 0.6 -> 1.2 rad) once the nearly straight gap between them
        // tilts over; the deepest-point Hertz model cannot follow the pressure across a
        // conformal region (docs/contact.md); with yaw the flange-face minimum also moves by
        // ~0.2 mm where the gap is flat. Allowed (at most 3 per sweep) only on the flange
        // root / face with the deepest point itself moving more than 0.1 mm within 20 nm.
        // The semi-Hertzian patch is measured too (docs/contact.md): 4 jumps of 4-11 kN over
        // the four sweeps where Hertz has 1 of 6 kN. Its patches stop at the humps between
        // minima: a flange-face minimum that the scan finds only once it is nearly as deep as
        // the root's cuts the root's patch, and a merge lets the survivor's patch grow.
        let load = 33e3;
        for (model, (yaw, roll)) in [NormalModel::Hertz, NormalModel::SemiHertzian]
            .into_iter()
            .flat_map(|m| [(0.0, 0.0), (5e-3, 0.0), (-10e-3, -5e-3), (20e-3, 3e-3)].map(|p| (m, p)))
        {
            let c = standard().with_normal_model(model);
            let mut prev = None::<(f64, f64, f64, f64)>;
            let (mut jumps, mut max_residual) = (0, 0.0f64);
            let mut z = c.rigid_contact(-1e-3, yaw, 0.0, 0.0).unwrap().0.z;
            for k in 0..=550 {
                let y = -1e-3 - k as f64 * 0.02e-3;
                let now = loaded_wheel(&c, y, yaw, roll, load, z);
                z = now.0;
                if let Some(before) = prev {
                    let (dn, dq) = ((now.1 - before.1).abs(), (now.2 - before.2).abs());
                    if dn.max(dq) > 1e3 {
                        let (mut a, mut b) = ((y + 0.02e-3, before), (y, now));
                        for _ in 0..10 {
                            let ym = 0.5 * (a.0 + b.0);
                            let m = loaded_wheel(&c, ym, yaw, roll, load, a.1 .0);
                            let d1 = (m.1 - a.1 .1).abs().max((m.2 - a.1 .2).abs());
                            let d2 = (b.1 .1 - m.1).abs().max((b.1 .2 - m.2).abs());
                            if d1 > d2 {
                                b = (ym, m);
                            } else {
                                a = (ym, m);
                            }
                        }
                        let d = (b.1 .1 - a.1 .1).abs().max((b.1 .2 - a.1 .2).abs());
                        if d > 1e3 {
                            println!(
                                "  yaw {yaw} roll {roll}: jump at y = {:.4} mm, N {:.0} -> {:.0} N, deepest point s {:.2} -> {:.2} mm",
                                a.0 * 1e3, a.1 .1, b.1 .1, a.1 .3 * 1e3, b.1 .3 * 1e3
                            );
                            // Geometric: the deepest point moves > 0.1 mm while the wheelset
                            // moves 20 nm, within the flange root / face.
                            let on_root = |s: f64| (-0.040..-0.030).contains(&s);
                            assert!(
                                (b.1 .3 - a.1 .3).abs() > 0.1e-3
                                    && on_root(a.1 .3)
                                    && on_root(b.1 .3),
                                "force jump without a geometric jump at y {y}"
                            );
                            jumps += 1;
                        } else {
                            max_residual = max_residual.max(d);
                        }
                    }
                }
                prev = Some(now);
            }
            println!(
                "{model:?} yaw {yaw} roll {roll}: y -1..-12 mm at P 33 kN, {jumps} geometric jump(s); largest bisected step elsewhere {max_residual:.0} N"
            );
            assert!(jumps <= 3, "yaw {yaw}: {jumps} jumps");
        }
    }

    /// The largest jump of the lateral force (with P fixed: of the resultant) of a wheel loaded by
    /// `load` in a sweep of its lateral position y from -1 to -12 mm (tread, flange root,
    /// flange) in steps of `dy`, with the height solved at each y (`loaded_wheel`). Every step
    /// whose N or lateral force changes by more than `bound` is bisected 10 times towards its
    /// larger half (to dy / 1024): a continuous force then changes by ~1/1000 of the step's
    /// change, a jump keeps its size. Returns (largest jump, where, largest step change).
    fn largest_jump(
        c: &WheelRailContact,
        yaw: f64,
        roll: f64,
        load: f64,
        dy: f64,
        bound: f64,
    ) -> (f64, f64, f64) {
        let mut prev = None::<(f64, f64, f64, f64)>;
        let (mut worst, mut at, mut largest_step) = (0.0f64, 0.0, 0.0f64);
        let mut z = c.rigid_contact(-1e-3, yaw, 0.0, 0.0).unwrap().0.z;
        let n = (11e-3 / dy).round() as usize;
        // The wheel's resultant: P is the load, so Q carries it all. (The sum of the patches'
        // normal-force magnitudes is not conserved when two patches with different normals
        // merge into one along their vector sum: it is reported, not compared.)
        let change = |a: &(f64, f64, f64, f64), b: &(f64, f64, f64, f64)| (a.2 - b.2).abs();
        for k in 0..=n {
            let y = -1e-3 - k as f64 * dy;
            let now = loaded_wheel(c, y, yaw, roll, load, z);
            z = now.0;
            if let Some(before) = prev {
                let d = change(&now, &before);
                largest_step = largest_step.max(d);
                if d > bound {
                    let (mut a, mut b) = ((y + dy, before), (y, now));
                    for _ in 0..10 {
                        let ym = 0.5 * (a.0 + b.0);
                        let m = loaded_wheel(c, ym, yaw, roll, load, a.1 .0);
                        if change(&m, &a.1) > change(&b.1, &m) {
                            b = (ym, m);
                        } else {
                            a = (ym, m);
                        }
                    }
                    let j = change(&b.1, &a.1);
                    if j > worst {
                        worst = j;
                        at = a.0;
                    }
                }
            }
            prev = Some(now);
        }
        (worst, at, largest_step)
    }

    #[test]
    fn sweep_across_tread_root_and_flange_has_no_jump() {
        // Issue 11 item 1: a loaded wheel (P = 33 kN, the static wheel load) swept across
        // tread, flange root and flange in steps of 0.01 mm at 1:20 and 1:40, with yaw and
        // roll. The force may change by the local stiffness times the increment (where the
        // flange takes over at fixed P, Q rises by up to 4-8 kN per step with the strips),
        // but must not jump: what remains of a step after ten bisections (10 nm) is a jump,
        // bounded by 1 % of P (330 N). The strip contact holds it on every sweep (largest
        // jump 5 N); Hertz at the deepest point is measured (printed, docs/contact.md): its
        // minimum jumps across the conformal R13-on-R13 flange root (9.4 kN at 1:20, 26 kN at
        // 1:40, yaw 0) and its patch set changes by 0.1-0.4 kN elsewhere.
        // The measured worn pairs (docs/contact.md) too: the worn wheel on UIC60 1:40 and on
        // the worn high rail (uncanted, the FMU's geometry).
        let load = 33e3;
        let bound = 0.01 * load;
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("resources/profiles");
        let worn_wheel = || WheelProfile::from_file(&dir.join("worn_hh_wheel.txt")).unwrap();
        let pairs = [
            (
                "S1002 / UIC60",
                WheelProfile::s1002(),
                RailProfile::uic60(),
                0.05,
            ),
            (
                "S1002 / UIC60",
                WheelProfile::s1002(),
                RailProfile::uic60(),
                0.025,
            ),
            (
                "worn wheel / UIC60",
                worn_wheel(),
                RailProfile::uic60(),
                0.025,
            ),
            (
                "worn wheel / worn rail",
                worn_wheel(),
                RailProfile::from_file(&dir.join("worn_hh_rail.txt")).unwrap(),
                0.0,
            ),
        ];
        for (name, wheel, rail, inclination) in &pairs {
            let g = ContactGeometry {
                rail_inclination: *inclination,
                ..ContactGeometry::default()
            };
            for model in [NormalModel::Hertz, NormalModel::Strips] {
                let c = WheelRailContact::new(wheel, rail, &g)
                    .unwrap()
                    .with_normal_model(model);
                for (yaw, roll) in [(0.0, 0.0), (5e-3, 0.0), (-10e-3, -5e-3), (20e-3, 3e-3)] {
                    let (jump, at, step) = largest_jump(&c, yaw, roll, load, 0.01e-3, bound);
                    println!(
                        "{model:?} {name} cant {inclination}: yaw {yaw} roll {roll}: largest jump {jump:.0} N at y = {:.4} mm; largest 0.01-mm step {step:.0} N",
                        at * 1e3
                    );
                    if model == NormalModel::Strips {
                        assert!(jump <= bound, "{jump} N at y {at}");
                    }
                }
            }
        }
    }

    #[test]
    fn equivalent_conicity_of_a_cone_is_its_slope() {
        // Closed form (rigid wheelset kinematics, docs/contact.md): a conical tread of slope
        // lambda on rails whose crown radius at the contact is R gives
        // delta_r = 2 lambda (y + (R + r0) phi) with roll phi = delta_r / (2 l), so
        // tan(gamma_e) = lambda / (1 - lambda (R + r0) / l), l the contact half-distance.
        // Uninclined UIC60: the point of slope 0.05 is at 15 mm, on the R80 arc.
        let lambda = 0.05;
        let pts: Vec<_> = (0..=120)
            .map(|k| {
                let s = -60.0 + k as f64;
                (s, lambda * s, k + 1)
            })
            .collect();
        let cone = WheelProfile::new(
            crate::model::profile::Profile::from_points_mm("cone", &pts).unwrap(),
        );
        let c = WheelRailContact::new(
            &cone,
            &RailProfile::uic60(),
            &ContactGeometry {
                rail_inclination: 0.0,
                ..ContactGeometry::default()
            },
        )
        .unwrap();
        let (_, g, _) = c.rigid_contact(0.0, 0.0, 0.0, 0.0).unwrap();
        let l = c.tape_offset + g.wheel_y;
        let expected = lambda / (1.0 - lambda * (0.080 + 0.46) / l);
        let ce = c.equivalent_conicity(3e-3).unwrap();
        // The closed form keeps first order in the angles: 0.5% covers its O(lambda^2).
        assert!((ce / expected - 1.0).abs() < 5e-3, "{ce} vs {expected}");
    }

    #[test]
    fn s1002_uic60_equivalent_conicity() {
        // S1002 on UIC60 1:20, gauge 1435, flange backs 1360: EN 15302 reference cases give
        // a low conicity (about 0.1 or below) at 3 mm for new profiles on 1:20 rails.
        let c = standard();
        let ce = c.equivalent_conicity(3e-3).unwrap();
        println!("equivalent conicity S1002/UIC60 1:20 at 3 mm: {ce:.4}");
        assert!(ce > 0.0 && ce < 0.2, "{ce}");
        // The same profiles at 1:40, the inclination S1002 was designed for: higher.
        let c40 = WheelRailContact::new(
            &WheelProfile::s1002(),
            &RailProfile::uic60(),
            &ContactGeometry {
                rail_inclination: (1.0f64 / 40.0).atan(),
                ..ContactGeometry::default()
            },
        )
        .unwrap();
        let ce40 = c40.equivalent_conicity(3e-3).unwrap();
        println!("equivalent conicity S1002/UIC60 1:40 at 3 mm: {ce40:.4}");
        assert!(ce40 > ce, "{ce40}");
    }

    #[test]
    fn tread_to_flange_transition() {
        // The left contact point jumps from the tread to the flange as y grows: the jump and
        // the lateral displacement where it happens (the flangeway clearance) are reported.
        // Expected: 5 mm nominal ((1435 - 1360 - 2 x 32.5)/2, EN 13715 flange thickness at
        // the measuring point) and somewhat more, as the flange touches below that point.
        let c = standard();
        let mut prev = c.rigid_contact(0.0, 0.0, 0.0, 0.0).unwrap().1;
        let mut found = None;
        for k in 1..=120 {
            let y = k as f64 * 0.1e-3;
            let g = c.rigid_contact(y, 0.0, 0.0, 0.0).unwrap().1;
            if found.is_none() && g.contact_angle - prev.contact_angle > 0.3 {
                found = Some((y, prev, g));
            }
            prev = g;
        }
        let (y, before, after) = found.expect("a jump to the flange");
        println!(
            "flange contact from y = {:.1} mm: angle {:.3} -> {:.3} rad, wheel point {:.2} -> {:.2} mm, radius {:.2} -> {:.2} mm",
            y * 1e3, before.contact_angle, after.contact_angle, before.wheel_y * 1e3,
            after.wheel_y * 1e3, before.rolling_radius * 1e3, after.rolling_radius * 1e3
        );
        assert!((5e-3..8e-3).contains(&y), "clearance {y}");
        assert!(after.wheel_y < -0.025 && before.wheel_y > -0.01);
        // At 12 mm the contact is on the flange, close to its 70-degree face angle + 1:20.
        let g = c.rigid_contact(12e-3, 0.0, 0.0, 0.0).unwrap().1;
        assert!(
            g.contact_angle > 0.6 && g.contact_angle < 70f64.to_radians() + 0.06,
            "{}",
            g.contact_angle
        );
    }

    #[test]
    fn yawed_flange_contact_matches_direct_search() {
        // Direct 3-D search: points of the wheel surface of revolution, rotated by the full
        // yaw-then-roll of the pose, against the rail table; its deepest point must agree
        // with the envelope method (gap within 1 um, lead within 0.5 mm).
        let c = standard();
        for (yaw, roll) in [(0.03, 0.0), (-0.04, 0.01), (0.05, -0.02)] {
            let mut pose = WheelsetPose {
                y: 9e-3,
                z: 0.46,
                roll,
                yaw,
            };
            let g = c.min_gap(Side::Left, &pose, 0.0).unwrap();
            pose.z -= g.gap + 40e-6;
            let mut p = Patches::default();
            c.patches(Side::Left, &pose, 0.0, &mut p);
            let q = p
                .as_slice()
                .iter()
                .max_by(|a, b| a.penetration.total_cmp(&b.penetration))
                .unwrap();
            let ours_gap = -q.penetration / q.contact_angle.cos();
            let (sy, cy) = yaw.sin_cos();
            let (sr, cr) = roll.sin_cos();
            let mut best = (f64::INFINITY, 0.0);
            let wheel = WheelProfile::s1002();
            for i in 0..=800 {
                let sw = q.wheel_y - 2e-3 + i as f64 * 5e-6;
                let Some(pt) = wheel.profile().at_y(sw) else {
                    continue;
                };
                let eta = c.tape_offset + sw;
                let r = 0.46 - pt.z;
                for k in -2000..=2000 {
                    let th = k as f64 * 1e-4;
                    let (bx, by, bz) = (r * th.sin(), eta, -r * th.cos());
                    // Rx(roll) then Rz(yaw).
                    let (y1, z1) = (by * cr - bz * sr, by * sr + bz * cr);
                    let (x2, y2) = (bx * cy - y1 * sy, bx * sy + y1 * cy);
                    let gap = pose.z + z1 - c.rail.height(pose.y + y2);
                    if gap < best.0 {
                        best = (gap, x2);
                    }
                }
            }
            println!("yaw {yaw} roll {roll}: gap ours {:.3} um direct {:.3} um, lead ours {:.2} mm direct {:.2} mm",
                ours_gap * 1e6, best.0 * 1e6, q.point.x * 1e3, best.1 * 1e3);
            assert!(
                (ours_gap - best.0).abs() < 1.5e-6,
                "gap {} vs {}",
                ours_gap,
                best.0
            );
            assert!(
                (q.point.x - best.1).abs() < 0.5e-3,
                "lead {} vs {}",
                q.point.x,
                best.1
            );
        }
    }

    #[test]
    fn flange_climb_reports_tip_position() {
        // Centred: the S1002 flange tip hangs 28 mm (flange height) below the tread contact,
        // inboard of the rail top by about (1435/2 + 36 + ...) - (680 + 15): negative.
        let c = standard();
        let (pose, _, _) = c.rigid_contact(0.0, 0.0, 0.0, 0.0).unwrap();
        let f = c.flange_climb(Side::Left, &pose, 0.0);
        assert!((f.tip_height + 0.028).abs() < 1.5e-3, "{}", f.tip_height);
        assert!(f.tip_past_crown < -0.02, "{}", f.tip_past_crown);
        // Lifted by 30 mm and shifted 80 mm left: the tip is above and past the crown, which
        // on a 1:20 rail is about 15 mm (R300 x 0.05) outboard of the head centreline.
        let f = c.flange_climb(
            Side::Left,
            &WheelsetPose {
                y: 0.08,
                z: pose.z + 0.03,
                ..pose
            },
            0.0,
        );
        assert!(f.tip_height > 0.0 && f.tip_past_crown > 0.0, "{f:?}");
    }
}
/// Timings of the parts of one wheel's evaluation (fastest of 30 batches), printed:
/// `cargo test --lib model::contact::timing -- --ignored --nocapture`.
#[cfg(test)]
mod timing {
    use super::*;
    use std::hint::black_box;
    use std::time::Instant;
    fn best<F: FnMut()>(mut f: F) -> f64 {
        let mut b = f64::INFINITY;
        for _ in 0..30 {
            let t = Instant::now();
            for _ in 0..5000 {
                f();
            }
            b = b.min(t.elapsed().as_secs_f64() / 5000.0);
        }
        b * 1e9
    }
    #[test]
    #[ignore]
    fn contact_parts_timing() {
        let c = WheelRailContact::new(
            &WheelProfile::s1002(),
            &RailProfile::uic60(),
            &ContactGeometry::default(),
        )
        .unwrap();
        let (rest, _, _) = c.rigid_contact(3e-3, 5e-3, 0.0, 0.0).unwrap();
        let pose = WheelsetPose {
            z: rest.z - 60e-6,
            ..rest
        };
        println!(
            "frame ns {}",
            best(|| {
                black_box(Frame::new(Side::Left, black_box(&pose)));
            })
        );
        let mut cnt = 0usize;
        println!(
            "scan ns {}",
            best(|| {
                let mut acc = 0.0;
                c.scan(
                    Side::Left,
                    black_box(&pose),
                    0.0,
                    SCAN_STRIDE,
                    true,
                    |_, g| {
                        acc += g;
                        cnt += 1;
                    },
                );
                black_box(acc);
            })
        );
        println!("samples per scan {}", cnt as f64 / 150000.0);
        let f = Frame::new(Side::Left, &pose);
        let g = c.min_gap(Side::Left, &pose, 0.0).unwrap();
        let i = ((g.wheel_y - c.wheel.s0) / c.wheel.ds).round() as usize;
        for method in [Refine::Bracketed, Refine::FromVertex] {
            println!(
                "refine ({method:?}) ns {}",
                best(|| {
                    black_box(c.refine(&f, black_box(i), SCAN_STRIDE, [f64::NAN; 3], 0.0, method));
                })
            );
        }
        println!(
            "gap_at ns {}",
            best(|| {
                black_box(c.gap_at(&f, black_box(g.wheel_y), 0.0));
            })
        );
        println!(
            "describe ns {}",
            best(|| {
                black_box(c.describe(&f, black_box(g.wheel_y), -60e-6));
            })
        );
        let mut p = Patches::default();
        println!(
            "patches ns {}",
            best(|| {
                c.patches(Side::Left, black_box(&pose), 0.0, &mut p);
            })
        );
        let p0 = WheelsetPose { yaw: 0.0, ..pose };
        println!(
            "scan yaw0 ns {}",
            best(|| {
                let mut acc = 0.0;
                c.scan(
                    Side::Left,
                    black_box(&p0),
                    0.0,
                    SCAN_STRIDE,
                    true,
                    |_, g| {
                        acc += g;
                    },
                );
                black_box(acc);
            })
        );
        let mut acc2 = 0.0;
        println!(
            "rail lookups x81 ns {}",
            best(|| {
                for k in 0..81 {
                    acc2 += c.rail.height(black_box(0.7 + k as f64 * 1e-3));
                }
            })
        );
        black_box(acc2);
    }
}
