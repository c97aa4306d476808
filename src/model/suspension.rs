//! Suspension elements: scalar force laws of one deflection or one rate, each returning the
//! force AND its derivative, so the implicit (Newmark-beta / Newton) integrator gets a tangent.
//!
//! Paper (Durali & Jalili), section 2: "all clearances and nonlinearities in a real suspension
//! system are considered"; Fig. 4a piecewise-linear springs, Fig. 4b piecewise-linear dampers,
//! Fig. 5b the approximate Coulomb friction element (linear in a small velocity band about the
//! origin, the breakout force beyond it), the centre plate friction and the side pads.
//!
//! # Sign convention (every element)
//! The argument is the element's deflection `x` (m, or rad) or its rate `v` (m/s, rad/s),
//! measured as "end B relative to end A" along the element's axis. The returned force `F` has
//! the sign of the argument (it *resists* it): the element pushes end B with `-F` and end A with
//! `+F`. So `dF/dx >= 0` and `dF/dv >= 0` everywhere: a passive element never has a negative
//! tangent, which keeps the Newton matrix well-conditioned.
//!
//! At a breakpoint the derivative returned is the one of the inner (smaller |argument|) segment,
//! because the segments are defined with `<=` on the inside; the force itself is continuous.
//!
//! Nothing here allocates or panics; non-finite inputs give non-finite outputs and the
//! integrator's own checks reject them.

use std::fmt;

/// A force (N) or torque (N m) and its derivative with respect to the law's argument
/// (N/m, N s/m, N m s/rad, ...).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceAndSlope {
    /// Force (N) or torque (N m), with the sign of the argument (see the module doc).
    pub force: f64,
    /// d force / d argument.
    pub slope: f64,
}

/// An element parameter that cannot describe a physical element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SuspensionError {
    /// A parameter outside its allowed range (negative stiffness, non-positive band, NaN, ...).
    InvalidParameter {
        /// Which element type, e.g. `"PiecewiseLinearSpring"`.
        element: &'static str,
        /// Which parameter, e.g. `"stiffness"`.
        parameter: &'static str,
        /// The offending value.
        value: f64,
        /// What it must satisfy, e.g. `">= 0 and finite"`.
        requirement: &'static str,
    },
    /// The bump stop engages inside the clearance: `stop_travel < clearance`.
    StopInsideClearance {
        /// Dead band half-width, m.
        clearance: f64,
        /// Deflection where the stop engages, m.
        stop_travel: f64,
    },
}

impl fmt::Display for SuspensionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SuspensionError::InvalidParameter {
                element,
                parameter,
                value,
                requirement,
            } => write!(
                f,
                "{element}: {parameter} = {value} is invalid, it must be {requirement}"
            ),
            SuspensionError::StopInsideClearance {
                clearance,
                stop_travel,
            } => write!(
                f,
                "bump stop travel {stop_travel} m is smaller than the clearance {clearance} m: \
                 the stop must engage at or beyond the end of the dead band"
            ),
        }
    }
}

impl std::error::Error for SuspensionError {}

/// `value` must be finite and >= 0.
fn non_negative(
    element: &'static str,
    parameter: &'static str,
    value: f64,
) -> Result<(), SuspensionError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(SuspensionError::InvalidParameter {
            element,
            parameter,
            value,
            requirement: ">= 0 and finite",
        })
    }
}

/// `value` must be finite and > 0.
fn positive(
    element: &'static str,
    parameter: &'static str,
    value: f64,
) -> Result<(), SuspensionError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(SuspensionError::InvalidParameter {
            element,
            parameter,
            value,
            requirement: "> 0 and finite",
        })
    }
}

/// Piecewise-linear spring with a symmetric clearance (dead band) and bump stops (paper Fig. 4a).
///
/// ```text
///            F
///            |            / stop_stiffness
///            |          /
///            |      __/  stiffness
///            |   __/
///  ----------+--c----s---------> x        c = clearance, s = stop_travel
///
///  |x| <= c       F = 0
///  c < |x| <= s   F = sgn(x) k (|x| - c)
///  |x| > s        F = sgn(x) [ k (s - c) + k_s (|x| - s) ]
/// ```
/// `stop_stiffness` k_s is the whole slope beyond the stop (spring and stop together).
/// A linear spring is `clearance = 0`, `stop_travel = f64::INFINITY`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PiecewiseLinearSpring {
    /// Slope between the clearance and the stop, N/m (or N m/rad).
    pub stiffness: f64,
    /// Half-width of the dead band around zero deflection, m (>= 0).
    pub clearance: f64,
    /// |deflection| at which the bump stop engages, m (>= clearance; infinite: no stop).
    pub stop_travel: f64,
    /// Total slope beyond the stop travel, N/m.
    pub stop_stiffness: f64,
}

impl PiecewiseLinearSpring {
    /// A validated spring: stiffnesses and clearance >= 0 and finite, `stop_travel >= clearance`
    /// (it may be infinite).
    pub fn new(
        stiffness: f64,
        clearance: f64,
        stop_travel: f64,
        stop_stiffness: f64,
    ) -> Result<Self, SuspensionError> {
        let spring = PiecewiseLinearSpring {
            stiffness,
            clearance,
            stop_travel,
            stop_stiffness,
        };
        spring.validate()?;
        Ok(spring)
    }

    /// A linear spring `F = k x`, N/m (k >= 0).
    pub fn linear(stiffness: f64) -> Result<Self, SuspensionError> {
        Self::new(stiffness, 0.0, f64::INFINITY, stiffness)
    }

    /// Checks the parameters (see [`PiecewiseLinearSpring::new`]).
    pub fn validate(&self) -> Result<(), SuspensionError> {
        const E: &str = "PiecewiseLinearSpring";
        non_negative(E, "stiffness", self.stiffness)?;
        non_negative(E, "clearance", self.clearance)?;
        non_negative(E, "stop_stiffness", self.stop_stiffness)?;
        if self.stop_travel.is_nan() {
            return Err(SuspensionError::InvalidParameter {
                element: E,
                parameter: "stop_travel",
                value: self.stop_travel,
                requirement: ">= clearance (may be infinite)",
            });
        }
        if self.stop_travel < self.clearance {
            return Err(SuspensionError::StopInsideClearance {
                clearance: self.clearance,
                stop_travel: self.stop_travel,
            });
        }
        Ok(())
    }

    /// Force (N) and stiffness dF/dx (N/m) at deflection `x` (m).
    pub fn force(&self, x: f64) -> ForceAndSlope {
        let a = x.abs();
        let (magnitude, slope) = if a <= self.clearance {
            (0.0, 0.0)
        } else if a <= self.stop_travel {
            (self.stiffness * (a - self.clearance), self.stiffness)
        } else {
            (
                self.stiffness * (self.stop_travel - self.clearance)
                    + self.stop_stiffness * (a - self.stop_travel),
                self.stop_stiffness,
            )
        };
        ForceAndSlope {
            force: magnitude.copysign(x),
            slope,
        }
    }

    /// Potential energy stored at deflection `x`, J: the integral of F dx from 0 to x.
    /// It depends on x alone, which is what makes the spring conservative.
    pub fn energy(&self, x: f64) -> f64 {
        let a = x.abs();
        if a <= self.clearance {
            0.0
        } else if a <= self.stop_travel {
            0.5 * self.stiffness * (a - self.clearance).powi(2)
        } else {
            let run = self.stop_travel - self.clearance;
            let over = a - self.stop_travel;
            0.5 * self.stiffness * run * run
                + self.stiffness * run * over
                + 0.5 * self.stop_stiffness * over * over
        }
    }
}

/// Piecewise-linear damper in velocity (paper Fig. 4b): a linear rate up to a knee velocity,
/// another (usually smaller, "blow-off") rate beyond it.
///
/// ```text
///  |v| <= v_k   F = c1 v
///  |v| >  v_k   F = sgn(v) [ c1 v_k + c2 (|v| - v_k) ]
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PiecewiseLinearDamper {
    /// Damping rate c1 below the knee, N s/m.
    pub damping: f64,
    /// Knee velocity v_k, m/s (> 0).
    pub knee_velocity: f64,
    /// Damping rate c2 beyond the knee, N s/m.
    pub damping_beyond_knee: f64,
}

impl PiecewiseLinearDamper {
    /// A validated damper: rates >= 0 and finite, knee velocity > 0 and finite.
    pub fn new(
        damping: f64,
        knee_velocity: f64,
        damping_beyond_knee: f64,
    ) -> Result<Self, SuspensionError> {
        let damper = PiecewiseLinearDamper {
            damping,
            knee_velocity,
            damping_beyond_knee,
        };
        damper.validate()?;
        Ok(damper)
    }

    /// Checks the parameters (see [`PiecewiseLinearDamper::new`]).
    pub fn validate(&self) -> Result<(), SuspensionError> {
        const E: &str = "PiecewiseLinearDamper";
        non_negative(E, "damping", self.damping)?;
        positive(E, "knee_velocity", self.knee_velocity)?;
        non_negative(E, "damping_beyond_knee", self.damping_beyond_knee)
    }

    /// The interval of rates about `v` on which the damping rate is that at `v`, m/s (the
    /// whole line when the two rates are equal).
    pub fn slope_interval(&self, v: f64) -> (f64, f64) {
        if self.damping == self.damping_beyond_knee {
            (f64::NEG_INFINITY, f64::INFINITY)
        } else {
            symmetric_edges(v, self.knee_velocity)
        }
    }

    /// Force (N) and damping rate dF/dv (N s/m) at the rate `v` (m/s).
    pub fn force(&self, v: f64) -> ForceAndSlope {
        let a = v.abs();
        let (magnitude, slope) = if a <= self.knee_velocity {
            (self.damping * a, self.damping)
        } else {
            (
                self.damping * self.knee_velocity
                    + self.damping_beyond_knee * (a - self.knee_velocity),
                self.damping_beyond_knee,
            )
        };
        ForceAndSlope {
            force: magnitude.copysign(v),
            slope,
        }
    }
}

/// The approximate Coulomb law of paper Fig. 5b for a given breakout force: linear through the
/// origin in |v| <= band, the breakout force beyond.
///
/// ```text
///  |v| <= band   F = F_b v / band        (stands in for stiction below breakout)
///  |v| >  band   F = F_b sgn(v)
/// ```
/// A negative breakout (e.g. a normal load that has gone tensile) is treated as zero: friction
/// never pushes a surface along its own sliding direction. `band` must be > 0; with `band <= 0`
/// the ideal law of Fig. 5a (slope zero) is returned, which is still bounded.
pub fn approximate_coulomb(v: f64, breakout: f64, band: f64) -> ForceAndSlope {
    let breakout = breakout.max(0.0);
    if band > 0.0 && v.abs() <= band {
        ForceAndSlope {
            force: breakout * v / band,
            slope: breakout / band,
        }
    } else {
        ForceAndSlope {
            force: if v == 0.0 { 0.0 } else { breakout.copysign(v) },
            slope: 0.0,
        }
    }
}

/// The interval of rates about `v` on which a law with slope edges at +-`edge` keeps its
/// slope: [-edge, edge] inside, beyond it out to infinity (m/s or rad/s).
pub fn symmetric_edges(v: f64, edge: f64) -> (f64, f64) {
    if v.abs() <= edge {
        (-edge, edge)
    } else if v > 0.0 {
        (edge, f64::INFINITY)
    } else {
        (f64::NEG_INFINITY, -edge)
    }
}

/// The interval of rates about `v` on which [`approximate_coulomb`] keeps its slope (the
/// whole line without a breakout force or band).
pub fn approximate_coulomb_interval(v: f64, breakout: f64, band: f64) -> (f64, f64) {
    if breakout > 0.0 && band > 0.0 {
        symmetric_edges(v, band)
    } else {
        (f64::NEG_INFINITY, f64::INFINITY)
    }
}

/// Approximate Coulomb friction element with a fixed breakout force (paper Fig. 5b), e.g. the
/// sliding guides of an axle box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoulombFriction {
    /// Breakout (sliding) force F_b, N (>= 0).
    pub breakout_force: f64,
    /// Half-width of the linear velocity band about the origin, m/s (> 0).
    pub velocity_band: f64,
}

impl CoulombFriction {
    /// A validated element: breakout >= 0, band > 0, both finite.
    pub fn new(breakout_force: f64, velocity_band: f64) -> Result<Self, SuspensionError> {
        let friction = CoulombFriction {
            breakout_force,
            velocity_band,
        };
        friction.validate()?;
        Ok(friction)
    }

    /// Checks the parameters (see [`CoulombFriction::new`]).
    pub fn validate(&self) -> Result<(), SuspensionError> {
        const E: &str = "CoulombFriction";
        non_negative(E, "breakout_force", self.breakout_force)?;
        positive(E, "velocity_band", self.velocity_band)
    }

    /// Friction force (N) and its slope dF/dv (N s/m) at the sliding rate `v` (m/s).
    pub fn force(&self, v: f64) -> ForceAndSlope {
        approximate_coulomb(v, self.breakout_force, self.velocity_band)
    }
}

/// Force of a [`SuspensionUnit`] and its two partial derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitForce {
    /// Total force, N (sign of the deflection / rate, see the module doc).
    pub force: f64,
    /// dF/dx, N/m.
    pub stiffness: f64,
    /// dF/dv, N s/m.
    pub damping: f64,
}

/// One suspension direction at one location: spring, damper and friction in parallel, as a
/// vehicle file describes e.g. "primary vertical, per axle box".
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SuspensionUnit {
    /// Fig. 4a spring with clearance and bump stop.
    pub spring: PiecewiseLinearSpring,
    /// Fig. 4b damper.
    pub damper: PiecewiseLinearDamper,
    /// Fig. 5b friction.
    pub friction: CoulombFriction,
}

impl SuspensionUnit {
    /// Checks the three elements.
    pub fn validate(&self) -> Result<(), SuspensionError> {
        self.spring.validate()?;
        self.damper.validate()?;
        self.friction.validate()
    }

    /// The interval of rates about `v` on which the damping rate of the unit (damper and
    /// friction) is that at `v`, m/s.
    pub fn rate_interval(&self, v: f64) -> (f64, f64) {
        let (a, b) = self.damper.slope_interval(v);
        let (c, d) = approximate_coulomb_interval(
            v,
            self.friction.breakout_force,
            self.friction.velocity_band,
        );
        (a.max(c), b.min(d))
    }

    /// Total force at deflection `x` (m) and rate `v` (m/s): F = F_s(x) + F_d(v) + F_f(v).
    pub fn force(&self, x: f64, v: f64) -> UnitForce {
        let s = self.spring.force(x);
        let d = self.damper.force(v);
        let f = self.friction.force(v);
        UnitForce {
            force: s.force + d.force + f.force,
            stiffness: s.slope,
            damping: d.slope + f.slope,
        }
    }
}

/// Friction torque of the centre plate and its partial derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CentrePlateTorque {
    /// Torque, N m, with the sign of the relative yaw rate (it resists it): the bolster gets
    /// `+torque`, the car body `-torque` about z, for `rate = yaw rate body - yaw rate bolster`.
    pub torque: f64,
    /// d torque / d relative yaw rate, N m s/rad.
    pub d_torque_d_rate: f64,
    /// d torque / d centre plate load, m.
    pub d_torque_d_load: f64,
}

/// Friction torque in the centre plate (the bowl on which the car body rests on the bolster).
///
/// The breakout torque is `T_b = mu N r_eff`: a flat bearing face loaded by N with Coulomb
/// friction mu; r_eff is the pressure-weighted mean radius of the face
/// ([`CentrePlateFriction::effective_radius_of_annulus`]). Below breakout the approximate
/// Coulomb law of Fig. 5b in the relative yaw rate stands in for stiction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CentrePlateFriction {
    /// Friction coefficient of the bearing face, dimensionless (>= 0).
    pub friction_coefficient: f64,
    /// Effective friction radius r_eff, m (> 0).
    pub effective_radius: f64,
    /// Half-width of the linear band in relative yaw rate, rad/s (> 0).
    pub yaw_rate_band: f64,
}

impl CentrePlateFriction {
    /// A validated centre plate.
    pub fn new(
        friction_coefficient: f64,
        effective_radius: f64,
        yaw_rate_band: f64,
    ) -> Result<Self, SuspensionError> {
        let plate = CentrePlateFriction {
            friction_coefficient,
            effective_radius,
            yaw_rate_band,
        };
        plate.validate()?;
        Ok(plate)
    }

    /// Checks the parameters (see the field docs).
    pub fn validate(&self) -> Result<(), SuspensionError> {
        const E: &str = "CentrePlateFriction";
        non_negative(E, "friction_coefficient", self.friction_coefficient)?;
        positive(E, "effective_radius", self.effective_radius)?;
        positive(E, "yaw_rate_band", self.yaw_rate_band)
    }

    /// Effective friction radius of a flat annular face, m, under uniform pressure:
    ///
    /// ```text
    ///  T = int_Ri^Ro mu p r 2 pi r dr,  N = p pi (Ro^2 - Ri^2)
    ///  r_eff = T / (mu N) = (2/3) (Ro^3 - Ri^3) / (Ro^2 - Ri^2)
    /// ```
    /// (a full disc, Ri = 0, gives 2 Ro / 3). Returns `None` unless 0 <= Ri < Ro, finite.
    pub fn effective_radius_of_annulus(outer_radius: f64, inner_radius: f64) -> Option<f64> {
        if !(outer_radius.is_finite()
            && inner_radius.is_finite()
            && inner_radius >= 0.0
            && inner_radius < outer_radius)
        {
            return None;
        }
        let (ro, ri) = (outer_radius, inner_radius);
        Some(2.0 / 3.0 * (ro.powi(3) - ri.powi(3)) / (ro * ro - ri * ri))
    }

    /// Breakout torque mu N r_eff, N m, for a centre plate load `load` (N, compressive positive;
    /// a lifted plate, load <= 0, carries no torque).
    pub fn breakout_torque(&self, load: f64) -> f64 {
        self.friction_coefficient * load.max(0.0) * self.effective_radius
    }

    /// Friction torque for the relative yaw rate `rate` (rad/s, body minus bolster) and the
    /// centre plate load `load` (N, compressive positive).
    pub fn torque(&self, rate: f64, load: f64) -> CentrePlateTorque {
        let law = approximate_coulomb(rate, self.breakout_torque(load), self.yaw_rate_band);
        // T = mu N r_eff s(rate), s the unit law: dT/dN = mu r_eff s(rate) while loaded.
        let d_torque_d_load = if load > 0.0 {
            approximate_coulomb(
                rate,
                self.friction_coefficient * self.effective_radius,
                self.yaw_rate_band,
            )
            .force
        } else {
            0.0
        };
        CentrePlateTorque {
            torque: law.force,
            d_torque_d_rate: law.slope,
            d_torque_d_load,
        }
    }
}

/// Contact force of one side pad and its partial derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SidePadForce {
    /// Normal (compressive) force, N, always >= 0: it pushes the two faces apart.
    pub normal: f64,
    /// d normal / d closure, N/m.
    pub d_normal_d_closure: f64,
    /// Friction force, N, with the sign of the slip velocity (it resists it; applied like
    /// every element force: `-friction` on the sliding face B).
    pub friction: f64,
    /// d friction / d slip velocity, N s/m.
    pub d_friction_d_slip: f64,
    /// d friction / d closure, N/m.
    pub d_friction_d_closure: f64,
}

/// Side pad (side bearer): a unilateral contact with clearance, compression only, with Coulomb
/// friction opposing sliding of the two faces.
///
/// ```text
///  closure d = approach of the two faces from the nominal (centred, static) position, m
///  d <= c      N = 0                           (gap open: no force, never tension)
///  d >  c      N = k (d - c)
///  friction    F = mu N s(v / band)            (approximate Coulomb law, Fig. 5b)
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SidePad {
    /// Vertical gap between the pad faces in the nominal position, m (>= 0).
    pub clearance: f64,
    /// Contact stiffness once closed, N/m (> 0).
    pub stiffness: f64,
    /// Friction coefficient of the pad faces, dimensionless (>= 0).
    pub friction_coefficient: f64,
    /// Half-width of the linear band in slip velocity, m/s (> 0).
    pub slip_velocity_band: f64,
}

impl SidePad {
    /// A validated side pad.
    pub fn new(
        clearance: f64,
        stiffness: f64,
        friction_coefficient: f64,
        slip_velocity_band: f64,
    ) -> Result<Self, SuspensionError> {
        let pad = SidePad {
            clearance,
            stiffness,
            friction_coefficient,
            slip_velocity_band,
        };
        pad.validate()?;
        Ok(pad)
    }

    /// Checks the parameters (see the field docs).
    pub fn validate(&self) -> Result<(), SuspensionError> {
        const E: &str = "SidePad";
        non_negative(E, "clearance", self.clearance)?;
        positive(E, "stiffness", self.stiffness)?;
        non_negative(E, "friction_coefficient", self.friction_coefficient)?;
        positive(E, "slip_velocity_band", self.slip_velocity_band)
    }

    /// Elastic energy stored at closure `closure` (m), J: 1/2 k (d - c)^2 once closed, the
    /// integral of the normal force over the closure (friction does no conservative work).
    pub fn energy(&self, closure: f64) -> f64 {
        if closure > self.clearance {
            0.5 * self.stiffness * (closure - self.clearance).powi(2)
        } else {
            0.0
        }
    }

    /// Normal and friction force at closure `closure` (m) and slip velocity `slip` (m/s).
    pub fn force(&self, closure: f64, slip: f64) -> SidePadForce {
        // `>` not `>=`: at the exact contact point the gap is still open and the tangent zero.
        let (normal, d_normal_d_closure) = if closure > self.clearance {
            (self.stiffness * (closure - self.clearance), self.stiffness)
        } else {
            (0.0, 0.0)
        };
        let law = approximate_coulomb(
            slip,
            self.friction_coefficient * normal,
            self.slip_velocity_band,
        );
        // F = mu N s(v): dF/dd = mu s(v) dN/dd.
        let unit = approximate_coulomb(slip, 1.0, self.slip_velocity_band).force;
        SidePadForce {
            normal,
            d_normal_d_closure,
            friction: law.force,
            d_friction_d_slip: law.slope,
            d_friction_d_closure: self.friction_coefficient * unit * d_normal_d_closure,
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn side_pad_energy_is_the_integral_of_its_normal_force() {
        // dE/dd = N (closed form 1/2 k (d - c)^2 differentiated), by central differences in
        // the open gap, across the closing point and closed; zero while open.
        let pad = SidePad::new(0.005, 2.0e7, 0.25, 0.005).unwrap();
        assert_eq!(pad.energy(0.004), 0.0);
        assert!((pad.energy(0.007) - 0.5 * 2.0e7 * 0.002f64.powi(2)).abs() < 1e-9);
        for d in [-0.01, 0.0, 0.004, 0.006, 0.02] {
            let de = fd(|x| pad.energy(x), d, 1e-7);
            let n = pad.force(d, 0.0).normal;
            assert!((de - n).abs() < 1e-3 * (1.0 + n), "d = {d}: {de} vs {n}");
        }
    }

    use super::*;

    /// Central finite difference of a scalar law.
    fn fd(f: impl Fn(f64) -> f64, x: f64, h: f64) -> f64 {
        (f(x + h) - f(x - h)) / (2.0 * h)
    }

    fn spring() -> PiecewiseLinearSpring {
        // A lateral secondary-like element: 2 mm dead band, 1e5 N/m, stop at 30 mm, 2.5e6 N/m.
        PiecewiseLinearSpring::new(1.0e5, 0.002, 0.030, 2.5e6).unwrap()
    }

    #[test]
    fn spring_values_at_breakpoints() {
        // Closed form of Fig. 4a (doc comment of PiecewiseLinearSpring).
        let s = spring();
        assert_eq!(s.force(0.0).force, 0.0);
        assert_eq!(s.force(0.002).force, 0.0);
        assert_eq!(s.force(-0.002).force, 0.0);
        // k (s - c) = 1e5 * 0.028 = 2800 N at the stop.
        assert!((s.force(0.030).force - 2800.0).abs() < 1e-9);
        assert!((s.force(-0.030).force + 2800.0).abs() < 1e-9);
        // 10 mm beyond the stop: 2800 + 2.5e6 * 0.01 = 27800 N.
        assert!((s.force(0.040).force - 27800.0).abs() < 1e-6);
        assert!((s.force(-0.040).force + 27800.0).abs() < 1e-6);
        // Slopes of each segment.
        assert_eq!(s.force(0.001).slope, 0.0);
        assert_eq!(s.force(0.010).slope, 1.0e5);
        assert_eq!(s.force(-0.010).slope, 1.0e5);
        assert_eq!(s.force(0.050).slope, 2.5e6);
    }

    #[test]
    fn spring_is_continuous_at_breakpoints() {
        let s = spring();
        let eps = 1e-12;
        for &b in &[0.002, 0.030, -0.002, -0.030] {
            let jump = (s.force(b + eps).force - s.force(b - eps).force).abs();
            // Continuity: the jump over 2e-12 m is bounded by the steepest slope times 2e-12.
            assert!(jump <= 2.5e6 * 2.0 * eps * 1.01, "jump {jump} at {b}");
        }
    }

    #[test]
    fn spring_derivative_matches_finite_differences() {
        let s = spring();
        for &x in &[-0.05, -0.02, -0.001, 0.0005, 0.015, 0.029, 0.031, 0.06] {
            let numeric = fd(|x| s.force(x).force, x, 1e-7);
            let analytic = s.force(x).slope;
            assert!(
                (numeric - analytic).abs() <= 1e-6 * analytic.max(1.0),
                "x {x}: {numeric} vs {analytic}"
            );
        }
    }

    #[test]
    fn spring_energy_is_path_independent() {
        // A conservative element: the work done on it along any closed path is zero, and the
        // work along an open path equals energy(end) - energy(start). Integrate F dx with the
        // trapezium rule (exact for piecewise-linear F when the knots lie on grid points) along
        // a path that crosses the dead band and both stops.
        let s = spring();
        let path = [0.0, 0.045, -0.01, 0.02, -0.05, 0.035];
        let mut work = 0.0;
        let n = 20_000;
        for leg in path.windows(2) {
            let (a, b) = (leg[0], leg[1]);
            for i in 0..n {
                let x0 = a + (b - a) * i as f64 / n as f64;
                let x1 = a + (b - a) * (i + 1) as f64 / n as f64;
                work += 0.5 * (s.force(x0).force + s.force(x1).force) * (x1 - x0);
            }
        }
        let end = *path.last().unwrap();
        let expected = s.energy(end) - s.energy(0.0);
        assert!(
            (work - expected).abs() < 1e-6 * expected,
            "{work} vs {expected}"
        );
        // Closed form beyond the stop: 0.5 k (s-c)^2 + k (s-c) o + 0.5 k_s o^2, o = 5 mm.
        let closed =
            0.5 * 1e5 * 0.028f64.powi(2) + 1e5 * 0.028 * 0.005 + 0.5 * 2.5e6 * 0.005f64.powi(2);
        assert!((s.energy(0.035) - closed).abs() < 1e-12);
        // Out and back: all stored energy is returned.
        let mut round = 0.0;
        for leg in [[0.0, 0.045], [0.045, 0.0]] {
            for i in 0..n {
                let x0 = leg[0] + (leg[1] - leg[0]) * i as f64 / n as f64;
                let x1 = leg[0] + (leg[1] - leg[0]) * (i + 1) as f64 / n as f64;
                round += 0.5 * (s.force(x0).force + s.force(x1).force) * (x1 - x0);
            }
        }
        assert!(round.abs() < 1e-9, "round trip work {round}");
    }

    #[test]
    fn linear_spring_is_hooke() {
        let s = PiecewiseLinearSpring::linear(7.3e5).unwrap();
        // F = k x, E = k x^2 / 2.
        assert!((s.force(0.0374).force - 7.3e5 * 0.0374).abs() < 1e-9);
        assert!((s.energy(-0.01) - 0.5 * 7.3e5 * 1e-4).abs() < 1e-9);
    }

    #[test]
    fn spring_rejects_impossible_parameters() {
        assert!(matches!(
            PiecewiseLinearSpring::new(-1.0, 0.0, 1.0, 1.0),
            Err(SuspensionError::InvalidParameter {
                parameter: "stiffness",
                ..
            })
        ));
        assert!(matches!(
            PiecewiseLinearSpring::new(1.0, 0.01, 0.005, 1.0),
            Err(SuspensionError::StopInsideClearance { .. })
        ));
        assert!(PiecewiseLinearSpring::new(1.0, f64::NAN, 1.0, 1.0).is_err());
        let message = PiecewiseLinearSpring::new(1.0, 0.01, 0.005, 1.0)
            .unwrap_err()
            .to_string();
        assert!(
            message.contains("0.005") && message.contains("0.01"),
            "{message}"
        );
    }

    #[test]
    fn damper_values_slopes_and_continuity() {
        // Fig. 4b closed form: c1 = 14e3 N s/m to 0.1 m/s, c2 = 3.5e3 beyond.
        let d = PiecewiseLinearDamper::new(14.0e3, 0.1, 3.5e3).unwrap();
        assert_eq!(d.force(0.0).force, 0.0);
        assert!((d.force(0.05).force - 700.0).abs() < 1e-9);
        assert!((d.force(0.1).force - 1400.0).abs() < 1e-9);
        assert!((d.force(-0.1).force + 1400.0).abs() < 1e-9);
        // 0.3 m/s: 1400 + 3500 * 0.2 = 2100 N.
        assert!((d.force(0.3).force - 2100.0).abs() < 1e-9);
        assert!((d.force(-0.3).force + 2100.0).abs() < 1e-9);
        let jump = (d.force(0.1 + 1e-12).force - d.force(0.1 - 1e-12).force).abs();
        assert!(jump < 1e-7);
        for &v in &[-0.4, -0.05, 0.02, 0.09, 0.11, 0.5] {
            let numeric = fd(|v| d.force(v).force, v, 1e-7);
            assert!((numeric - d.force(v).slope).abs() < 1e-4, "v {v}");
        }
        assert!(PiecewiseLinearDamper::new(1.0, 0.0, 1.0).is_err());
    }

    #[test]
    fn coulomb_values_slopes_and_continuity() {
        // Fig. 5b: F_b = 400 N, band 5 mm/s.
        let f = CoulombFriction::new(400.0, 0.005).unwrap();
        assert_eq!(f.force(0.0).force, 0.0);
        assert!((f.force(0.0025).force - 200.0).abs() < 1e-9);
        assert!((f.force(0.005).force - 400.0).abs() < 1e-9);
        assert!((f.force(-0.005).force + 400.0).abs() < 1e-9);
        assert_eq!(f.force(1.0).force, 400.0);
        assert_eq!(f.force(-1.0).force, -400.0);
        assert_eq!(f.force(0.001).slope, 400.0 / 0.005);
        assert_eq!(f.force(0.01).slope, 0.0);
        let jump = (f.force(0.005 + 1e-13).force - f.force(0.005 - 1e-13).force).abs();
        assert!(jump < 1e-7);
        for &v in &[-0.02, -0.003, 0.001, 0.004, 0.006, 0.3] {
            let numeric = fd(|v| f.force(v).force, v, 1e-8);
            assert!((numeric - f.force(v).slope).abs() < 1e-3, "v {v}");
        }
        // Negative breakout (tensile normal load) carries no friction.
        assert_eq!(approximate_coulomb(1.0, -5.0, 0.01).force, 0.0);
        assert!(CoulombFriction::new(400.0, 0.0).is_err());
        assert!(CoulombFriction::new(-1.0, 0.01).is_err());
    }

    #[test]
    fn coulomb_dissipates_four_f_x_per_cycle() {
        // Ideal Coulomb friction in x = X sin(w t) dissipates the closed form 4 F_b X per
        // cycle (F_b over a path of length 4 X). The approximate law of Fig. 5b must do so
        // within 2% when its band is small against the peak velocity X w.
        let f = CoulombFriction::new(400.0, 0.005).unwrap();
        let (amplitude, omega) = (0.01, 2.0 * std::f64::consts::PI * 2.0); // 10 mm at 2 Hz
        let period = 2.0 * std::f64::consts::PI / omega;
        let n = 200_000;
        let dt = period / n as f64;
        let mut work = 0.0;
        for i in 0..n {
            // Midpoint rule on W = int F(v) v dt.
            let t = (i as f64 + 0.5) * dt;
            let v = amplitude * omega * (omega * t).cos();
            work += f.force(v).force * v * dt;
        }
        let expected = 4.0 * 400.0 * amplitude;
        assert!(
            (work - expected).abs() < 0.02 * expected,
            "dissipated {work} J, 4 F X = {expected} J"
        );
        assert!(work > 0.0 && work <= expected);
    }

    #[test]
    fn unit_sums_its_elements() {
        let unit = SuspensionUnit {
            spring: PiecewiseLinearSpring::linear(2.9e5).unwrap(),
            damper: PiecewiseLinearDamper::new(14e3, 0.1, 3.5e3).unwrap(),
            friction: CoulombFriction::new(100.0, 0.005).unwrap(),
        };
        let u = unit.force(0.18, 0.2);
        // 2.9e5 * 0.18 + (1400 + 350) + 100.
        assert!((u.force - (52_200.0 + 1750.0 + 100.0)).abs() < 1e-6);
        assert_eq!(u.stiffness, 2.9e5);
        assert_eq!(u.damping, 3.5e3);
        assert!(unit.validate().is_ok());
    }

    #[test]
    fn centre_plate_breakout_and_slopes() {
        // Full disc of radius 0.15 m: r_eff = 2 R / 3 = 0.1 m (closed form).
        let r = CentrePlateFriction::effective_radius_of_annulus(0.15, 0.0).unwrap();
        assert!((r - 0.1).abs() < 1e-15);
        // Thin ring: r_eff -> R.
        let ring = CentrePlateFriction::effective_radius_of_annulus(0.15, 0.1499).unwrap();
        assert!((ring - 0.15).abs() < 1e-4);
        assert!(CentrePlateFriction::effective_radius_of_annulus(0.1, 0.2).is_none());
        let plate = CentrePlateFriction::new(0.2, r, 0.002).unwrap();
        // T_b = mu N r_eff = 0.2 * 98100 * 0.1 = 1962 N m.
        let load = 98_100.0;
        assert!((plate.breakout_torque(load) - 1962.0).abs() < 1e-9);
        assert!((plate.torque(0.01, load).torque - 1962.0).abs() < 1e-9);
        assert!((plate.torque(-0.01, load).torque + 1962.0).abs() < 1e-9);
        assert!((plate.torque(0.001, load).torque - 981.0).abs() < 1e-9);
        // Lifted plate: no torque.
        assert_eq!(plate.torque(0.01, -10.0).torque, 0.0);
        // Derivatives against finite differences, both arguments.
        for &(w, n) in &[(0.0005, 9e4), (-0.0015, 1.1e5), (0.01, 9.5e4), (-0.02, 5e4)] {
            let t = plate.torque(w, n);
            let d_rate = fd(|w| plate.torque(w, n).torque, w, 1e-7);
            let d_load = fd(|n| plate.torque(w, n).torque, n, 1e-2);
            assert!((d_rate - t.d_torque_d_rate).abs() < 1e-3 * t.d_torque_d_rate.max(1.0));
            assert!((d_load - t.d_torque_d_load).abs() < 1e-8);
        }
        assert!(CentrePlateFriction::new(0.2, 0.0, 0.002).is_err());
    }

    /// Benchmark (printed, never asserted): nanoseconds per law evaluation.
    /// `cargo test --lib model::suspension::tests::bench -- --ignored --nocapture`
    #[test]
    #[ignore]
    fn bench_force_laws() {
        use std::hint::black_box;
        use std::time::Instant;
        let unit = SuspensionUnit {
            spring: PiecewiseLinearSpring::new(1.1e5, 0.0, 0.03, 1.61e6).unwrap(),
            damper: PiecewiseLinearDamper::new(7e3, 0.1, 1.75e3).unwrap(),
            friction: CoulombFriction::new(300.0, 0.005).unwrap(),
        };
        let plate = CentrePlateFriction::new(0.2, 0.1, 0.002).unwrap();
        let pad = SidePad::new(0.005, 2e7, 0.25, 0.005).unwrap();
        let n = 10_000_000u32;
        let per_call = |label: &str, f: &dyn Fn(f64) -> f64| {
            let start = Instant::now();
            let mut sum = 0.0;
            for i in 0..n {
                let x = black_box(f64::from(i % 1000) * 1e-4 - 0.05);
                sum += f(x);
            }
            let ns = start.elapsed().as_secs_f64() * 1e9 / f64::from(n);
            println!("{label}: {ns:.2} ns per call (checksum {sum:.3e})");
        };
        per_call("SuspensionUnit::force", &|x| unit.force(x, 2.0 * x).force);
        per_call("CentrePlateFriction::torque", &|x| {
            plate.torque(0.1 * x, 9.8e4).torque
        });
        per_call("SidePad::force", &|x| pad.force(0.2 * x, x).friction);
    }

    #[test]
    fn side_pad_is_compression_only() {
        // 5 mm clearance, 2e7 N/m, mu 0.25, band 5 mm/s.
        let pad = SidePad::new(0.005, 2.0e7, 0.25, 0.005).unwrap();
        // No tensile force anywhere: gap open, at the contact point, pulled apart.
        for i in -1000..=1000 {
            let d = i as f64 * 1e-5;
            let p = pad.force(d, 0.1);
            assert!(p.normal >= 0.0, "tension {} at closure {d}", p.normal);
            if d <= 0.005 {
                assert_eq!(p.normal, 0.0);
                assert_eq!(p.friction, 0.0);
            }
        }
        // 1 mm beyond the clearance: N = k (d - c) = 2e4 N; sliding: F = mu N = 5e3 N.
        let p = pad.force(0.006, 0.1);
        assert!((p.normal - 2.0e4).abs() < 1e-6);
        assert!((p.friction - 5.0e3).abs() < 1e-6);
        assert!((pad.force(0.006, -0.1).friction + 5.0e3).abs() < 1e-6);
        // Continuity at the contact point.
        assert!(pad.force(0.005 + 1e-12, 0.0).normal < 1e-4);
        // Derivatives against finite differences.
        for &(d, v) in &[
            (0.0065, 0.002),
            (0.008, -0.01),
            (0.0055, 0.2),
            (0.003, 0.001),
        ] {
            let p = pad.force(d, v);
            let dn = fd(|d| pad.force(d, v).normal, d, 1e-8);
            let dfd = fd(|d| pad.force(d, v).friction, d, 1e-8);
            let dfv = fd(|v| pad.force(d, v).friction, v, 1e-8);
            assert!((dn - p.d_normal_d_closure).abs() < 1e-3 * p.d_normal_d_closure.max(1.0));
            assert!(
                (dfd - p.d_friction_d_closure).abs() < 1e-3 * p.d_friction_d_closure.abs().max(1.0)
            );
            assert!((dfv - p.d_friction_d_slip).abs() < 1e-3 * p.d_friction_d_slip.max(1.0));
        }
        assert!(SidePad::new(-0.001, 1e7, 0.2, 0.005).is_err());
        assert!(SidePad::new(0.005, 0.0, 0.2, 0.005).is_err());
    }
}
