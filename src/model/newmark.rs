//! Newmark-beta time integration (paper section 7: "solved using the Newmark-beta method with time
//! intervals of dt = 1e-4 s") for implicit second-order systems
//!
//! ```text
//!     r(t, q, q', q'') = M(q) q'' - f(t, q, q') = 0
//! ```
//!
//! on fixed-size vectors (`const N: usize`, 48 for the wagon), with Newton or modified-Newton
//! iterations.
//!
//! # The scheme
//! Average-acceleration Newmark (gamma = 1/2, beta = 1/4, the trapezoidal rule): from the accepted
//! state (q_n, v_n, a_n) at t_n a step of size h solves for a_{n+1} with
//!
//! ```text
//!     q_{n+1} = q_n + h v_n + h^2 ((1/2 - beta) a_n + beta a_{n+1})
//!     v_{n+1} = v_n + h ((1 - gamma) a_n + gamma a_{n+1})
//!     r(t_{n+1}, q_{n+1}, v_{n+1}, a_{n+1}) = 0
//! ```
//!
//! so dq/da = beta h^2 and dv/da = gamma h, and Newton's iteration matrix is
//!
//! ```text
//!     S = M + gamma h C + beta h^2 K,   M = dr/da, C = dr/dv, K = dr/dq
//!     S da = -r,   a += da,   q += beta h^2 da,   v += gamma h da
//! ```
//!
//! The scheme is unconditionally stable, second-order accurate, has no numerical damping and
//! conserves the energy of a linear undamped system exactly; its only error there is period
//! elongation: the discrete frequency w_h satisfies tan(w_h h / 2) = w h / 2.
//!
//! # Iterations and their matrix
//! S is factorised (LU with partial pivoting) and kept. With [`JacobianUpdate::Modified`] the
//! factors are reused over steps while the iterations converge fast; when a step needs more than
//! `refresh_after` iterations, the system's matrices are re-evaluated at the current iterate (at
//! once, inside the step, if the matrix is older than the step; otherwise on the next step).
//! A step of a different size (the shortened last step of a communication interval) re-assembles
//! S from the stored M, C, K without asking the system again.
//!
//! # Switching damping elements
//! A matrix kept over many steps carries each force law at its slope of the moment it was
//! evaluated. Where a damping slope switches within milliseconds (an approximate Coulomb
//! friction element entering or leaving its velocity band, a damper passing its knee) that is
//! what limits the modified iteration's contraction rate. With
//! `NewmarkSettings::switching_damping` the system declares such elements
//! ([`SecondOrderSystem::switching_damping`]: each one's rate as a row u_e of v, and its law at
//! each residual, [`SwitchingLaw`]); after each residual an element whose slope has changed is
//! carried at its slope of now by a low-rank (Woodbury) update of the kept factors
//! (`newmark/low_rank.rs`), and the bounded test predicts only while the correction keeps every
//! element's rate on the branch of its law that the residual saw.
//!
//! # Convergence test
//! After each residual evaluation the correction da is computed; the iterate is accepted when
//! `|r|_inf <= residual_tolerance` and the displacement correction `beta h^2 |da|_inf <=
//! displacement_tolerance`; the (free) last correction is applied. A step whose residual
//! stagnates above its tolerance (a piecewise-smooth force law) while three corrections in a
//! row stay below the displacement tolerance is accepted too: its state is pinned down.
//!
//! That test ([`ConvergenceTest::Residual`], the default of [`NewmarkSettings`]) judges the
//! iterate *before* the last correction, so a step whose predictor misses by more than the
//! tolerances costs two residual evaluations even when one correction lands well inside them.
//! [`ConvergenceTest::Predicted`] applies the same tolerances to the iterate *after* the
//! correction, predicted from the contraction rate theta of the modified Newton iteration
//! (|r_{k+1}| ~ theta |r_k|, |da_{k+1}| ~ theta |da_k|; Hairer & Wanner, Solving ODEs II,
//! sec. IV.8, eq. 8.10-8.11): accept when `PREDICTION_SAFETY` theta |r_k| and
//! `PREDICTION_SAFETY` theta beta h^2 |da_k| are within them. theta is measured on every step
//! that evaluates a second residual (the largest ratio of successive residual and correction
//! norms) and, while steps are accepted on the prediction alone, aged as theta^0.8 (RADAU5's
//! rule) so that the estimate grows until a step verifies it again. It accepts every iterate
//! the residual test accepts. On the wagon it saves 15 % of the residuals but accepts states
//! at the 1 N level where the residual test's are at about theta x 1 N, and its estimate
//! fails where a rate is measured at the residual's noise floor (1e-5 N after 1 N: theta =
//! 1e-5, then a first residual of 10 kN is accepted), which moved a maximum at a wheel lift by
//! 1.2 % (docs/performance.md).
//!
//! [`ConvergenceTest::Bounded`] (the wagon's default since issue 14's session 6) makes the
//! prediction safe: after any correction, it takes the contraction rate as the largest of the
//! aged estimate, the rate measured within the step and `CONTRACTION_BOUND` = 0.1 (above the
//! largest rate the wagon's iteration showed with tread contact alone, 0.094), and it
//! predicts only while every residual of the step is on the branch of the force laws of the
//! last evaluation before it ([`SecondOrderSystem::force_law_branch`]: the wagon's count of
//! loaded contact patches per wheel), since a patch that appears or vanishes changes the
//! iteration's rate. On the wagon's
//! study cases every step so accepted had a true residual of at most 1.2 N, and the maxima stay
//! within 0.3 % of the reference (docs/performance.md, session 6). With the switching elements
//! carried, the rates fall about tenfold and `NewmarkSettings::contraction_bound` may be lower;
//! `NewmarkSettings::recent_rate_half_life` then keeps the largest rate measured by recent steps
//! as a further lower bound, decaying (docs/performance.md, session 10).
//!
//! The predictor extrapolates a_{n+1} linearly from a_{n-1} and a_n
//! ([`Predictor::Linear`], the default of [`NewmarkSettings`]) or, after two steps of the same
//! size, quadratically from a_{n-2}, a_{n-1} and a_n ([`Predictor::Quadratic`]: 3 a_n -
//! 3 a_{n-1} + a_{n-2}, exact for a quadratic acceleration; on the wagon at 40 m/s on grade 4
//! its first residual is 5-7x smaller, 2.09 instead of 2.36 residuals per step).
//!
//! # Failures
//! A step of [`Newmark::advance_to`] that does not converge, or turns non-finite, is retried as
//! two half steps, recursively down to h / 2^`max_halvings`; then the error is returned, with the
//! time, the worst DOF and its residual, and the state stays at the last accepted step.
//!
//! # State
//! [`Newmark`] holds everything (time, q, v, a, the matrices and their factors, statistics) as a
//! plain `Clone` value, so FMU get/set state is a copy; [`Newmark::write_state`] /
//! [`Newmark::read_state`] serialise it. A step allocates nothing: the vectors are `SVector`s
//! stored inline, the N x N matrices (M, C, K, the factors and the scratch) `SMatrix`es in boxes
//! allocated once by [`Newmark::new`] (at N = 80 they are 51 kB each: inline they overflowed a
//! 2 MiB thread stack).

use nalgebra::{SMatrix, SVector};
use std::fmt;

mod low_rank;
use low_rank::LowRankUpdate;

/// Column vector of N generalised coordinates (m or rad), velocities or accelerations.
pub type Vector<const N: usize> = SVector<f64, N>;
/// N x N matrix (mass, damping, stiffness, iteration matrix).
pub type Matrix<const N: usize> = SMatrix<f64, N, N>;

/// Newmark gamma: 1/2 gives second order and no numerical damping.
pub const GAMMA: f64 = 0.5;
/// Newmark beta: 1/4 is the average-acceleration (trapezoidal) method, unconditionally stable.
pub const BETA: f64 = 0.25;

/// A second-order system `M(q) q'' = f(t, q, q')` as the integrator sees it: through its residual
/// and its iteration matrices. The wagon implements it.
pub trait SecondOrderSystem<const N: usize> {
    /// Writes the residual `r = M(q) a - f(t, q, v)` into `r` (N, N m: the units of each equation).
    /// Must not allocate; `&mut self` lets the system keep scratch data (contact workspaces).
    fn residual(&mut self, t: f64, q: &Vector<N>, v: &Vector<N>, a: &Vector<N>, r: &mut Vector<N>);

    /// Writes the iteration matrices at (t, q, v, a) into `out`: `mass = dr/da`,
    /// `damping = dr/dv`, `stiffness = dr/dq`. Approximations are allowed (they steer the iterations only, the
    /// converged answer is set by the residual); [`finite_difference_matrices`] builds them from
    /// the residual alone.
    fn iteration_matrices(
        &mut self,
        t: f64,
        q: &Vector<N>,
        v: &Vector<N>,
        a: &Vector<N>,
        out: &mut IterationMatrices<N>,
    );

    /// Called once a step (or `Newmark::set_state`) has accepted the state `q` at time `t`,
    /// after the residual of the accepted iterate (which the last correction has moved on to
    /// `q`): a system with internal history (the wagon's damped rail heads) stores it here.
    /// Default: nothing.
    fn step_accepted(&mut self, _t: f64, _q: &Vector<N>) {}

    /// Which smooth branch of its piecewise-smooth force laws the system's last residual
    /// evaluation was on (the wagon: the number of loaded contact patches of each wheel), for
    /// A load of the last evaluation to which the bounded test's predicted residual may be
    /// scaled (`NewmarkSettings::predicted_residual_fraction`), in the residual's units (the
    /// wagon: its smallest vertical wheel load). Default 0: no scale (the tolerance stays
    /// `residual_tolerance`).
    fn load_scale(&self) -> f64 {
        0.0
    }

    /// The coordinates from this index on are algebraic: massless, their residual rows hold
    /// no acceleration and no velocity of theirs (a system with such coordinates integrates any
    /// rate they have itself, e.g. the wagon's rail heads on their springs and dampers, whose
    /// damper takes the step from its own accepted history). Their rows carry no mass, so
    /// [`Newmark::set_state`] leaves them out of the initial acceleration (theirs stays 0). Their
    /// velocity and acceleration are not the scheme's (a massless coordinate's Newmark
    /// acceleration has an undamped alternating mode): after each step they are those of the
    /// parabola through the coordinate's last three accepted values, at the step's end, and the
    /// predictor keeps the acceleration, so it extrapolates the coordinate along that parabola.
    /// Default N: none.
    fn first_algebraic(&self) -> usize {
        N
    }

    /// [`ConvergenceTest::Bounded`]: the contraction rate of the modified Newton iteration is
    /// only carried over while this stays the same. Default 0: one smooth branch.
    fn force_law_branch(&self) -> u64 {
        0
    }

    /// The damping elements whose slope switches faster than the iteration matrices are
    /// refreshed (`NewmarkSettings::switching_damping`), at (t, q, v, a), called right after
    /// [`Self::iteration_matrices`] at the same point: each element's rate as a row of dr/dv's
    /// factor (`rows[e] . v`) and its force law's slope there (`slopes[e]`, which the matrices'
    /// damping contains as `slopes[e] rows[e] rows[e]^T`). Must leave the system's scratch
    /// describing (t, q, v, a). Default: none (`count` 0).
    fn switching_damping(
        &mut self,
        _t: f64,
        _q: &Vector<N>,
        _v: &Vector<N>,
        _a: &Vector<N>,
        out: &mut SwitchingDamping<N>,
    ) {
        out.count = 0;
    }

    /// The laws of the elements of [`Self::switching_damping`] (same order) at the last
    /// residual evaluation. Default: nothing written.
    fn switching_laws(&self, _laws: &mut [SwitchingLaw; MAX_SWITCHING]) {}
}

/// A switching damping element's law at one evaluation: its slope, the rate it was evaluated
/// at, and the interval of rates on which it keeps that slope (its smooth branch).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwitchingLaw {
    /// dF/dv, N s/m or N m s/rad.
    pub slope: f64,
    /// The element's rate, m/s or rad/s.
    pub rate: f64,
    /// The branch [low, high] of rates on which the slope holds (infinite ends: no edge).
    pub low: f64,
    pub high: f64,
}

impl Default for SwitchingLaw {
    fn default() -> Self {
        SwitchingLaw {
            slope: 0.0,
            rate: 0.0,
            low: f64::NEG_INFINITY,
            high: f64::INFINITY,
        }
    }
}

/// Most damping elements [`SecondOrderSystem::switching_damping`] may declare.
pub const MAX_SWITCHING: usize = 48;

/// Damping elements whose slope switches within a few steps: an approximate Coulomb friction
/// element entering or leaving its velocity band (paper Fig. 5b: slope F_b / band inside, 0
/// outside), a damper passing its knee (Fig. 4b). Element e's rate is `rows[e] . v` (m/s or
/// rad/s) and the damping matrix of the evaluation carries its slope `slopes[e]` as
/// `slopes[e] rows[e] rows[e]^T`.
#[derive(Clone, Debug, PartialEq)]
pub struct SwitchingDamping<const N: usize> {
    /// Elements declared (at most [`MAX_SWITCHING`]).
    pub count: usize,
    /// d rate / d v of each element, at the evaluation.
    pub rows: [Vector<N>; MAX_SWITCHING],
    /// Each element's slope at the evaluation, N s/m or N m s/rad.
    pub slopes: [f64; MAX_SWITCHING],
}

impl<const N: usize> SwitchingDamping<N> {
    /// The same elements in a larger system whose first N coordinates are these (the wagon's
    /// in its extended systems: the lumped track, the rail heads as unknowns); their rates do
    /// not involve the others.
    pub fn embed_into<const M: usize>(&self, out: &mut SwitchingDamping<M>) {
        out.count = self.count;
        out.slopes = self.slopes;
        for (row, own_row) in out.rows.iter_mut().zip(&self.rows) {
            row.fill(0.0);
            row.fixed_rows_mut::<N>(0).copy_from(own_row);
        }
    }
}

impl<const N: usize> Default for SwitchingDamping<N> {
    fn default() -> Self {
        SwitchingDamping {
            count: 0,
            rows: [Vector::<N>::zeros(); MAX_SWITCHING],
            slopes: [0.0; MAX_SWITCHING],
        }
    }
}

/// The tangents of the residual at one point: `mass = dr/da`, `damping = dr/dv`,
/// `stiffness = dr/dq` (units of the residual per m, m/s, m/s^2 or per rad, rad/s, rad/s^2).
#[derive(Clone, Debug, PartialEq)]
pub struct IterationMatrices<const N: usize> {
    /// dr/da, kg or kg m^2.
    pub mass: Matrix<N>,
    /// dr/dv, N s/m or N m s/rad.
    pub damping: Matrix<N>,
    /// dr/dq, N/m or N m/rad.
    pub stiffness: Matrix<N>,
}

impl<const N: usize> Default for IterationMatrices<N> {
    fn default() -> Self {
        IterationMatrices {
            mass: Matrix::<N>::zeros(),
            damping: Matrix::<N>::zeros(),
            stiffness: Matrix::<N>::zeros(),
        }
    }
}

/// How often the iteration matrix is re-evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JacobianUpdate {
    /// Full Newton: new matrices and factors at every iteration (quadratic convergence, costly).
    Full,
    /// Modified Newton: factors kept over steps, refreshed when the iterations grow.
    Modified,
}

/// How a step decides that its iterate has converged (module docs, "Convergence test").
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConvergenceTest {
    /// The residual at the iterate and the correction from it within the tolerances (the
    /// reference).
    Residual,
    /// The residual and correction after the last correction, predicted from the measured
    /// contraction rate, within the tolerances (or the reference test met).
    Predicted,
    /// As `Predicted`, after any correction, with the contraction rate bounded below by
    /// `CONTRACTION_BOUND` and by the rate measured in the step, and only while every
    /// residual of the step is on the force laws' branch of the system's last evaluation
    /// before it (or the reference test met).
    Bounded,
}

/// How a step's first iterate is extrapolated from the accelerations before (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Predictor {
    /// From a_{n-1} and a_n (the reference).
    Linear,
    /// From a_{n-2}, a_{n-1} and a_n after two steps of this step's size, else linear.
    Quadratic,
}

/// Settings of the integrator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewmarkSettings {
    /// Internal step h, s. Default 1e-4 s, the paper's value (section 7).
    pub step: f64,
    /// Accept when the residual's largest entry is at most this, in the residual's units (N, N m).
    /// Default 1e-6: with wheel loads of 3.3e4 N that is 3e-11 relative, near round-off of the
    /// force sums yet reachable.
    pub residual_tolerance: f64,
    /// The tolerance of the bounded test's predicted residual ([`ConvergenceTest::Bounded`])
    /// as a fraction of the system's load scale ([`SecondOrderSystem::load_scale`], the
    /// smallest over the step's evaluations), never below `residual_tolerance`. Default 0:
    /// `residual_tolerance` itself. The reference test (the residual at the iterate) always
    /// uses `residual_tolerance`.
    pub predicted_residual_fraction: f64,
    /// Accept when the largest displacement correction beta h^2 |da| is at most this, m or rad.
    /// Default 1e-12 m: 1e-8 of a typical 0.1 mm Hertz penetration.
    pub displacement_tolerance: f64,
    /// Largest number of corrections in one step before it is reported as not converged.
    /// Default 20.
    pub max_iterations: usize,
    /// Modified Newton refreshes the matrices once a step needs more than this many corrections
    /// (the count includes the last, free one, so an exact matrix on a linear system needs 2).
    /// Default 4: on the 48-DOF Hertz-chain benchmark 3 gave 0.57 factorisations and 3.1
    /// corrections per step (40 us), 4 gave 0.025 and 4.0 (14 us). Raise it when the system's
    /// matrices are costly (finite differences: 3N + 1 residuals).
    pub refresh_after: usize,
    /// Full or modified Newton. Default modified.
    pub jacobian: JacobianUpdate,
    /// A step of `advance_to` that fails to converge (or turns non-finite) is retried as two
    /// half steps, recursively, at most this deep (h / 2^k). Default 3 (down to h / 8); 0 makes a
    /// failure final at once. Only failures take smaller steps: results otherwise unchanged.
    pub max_halvings: u32,
    /// Which iterate the tolerances judge. Default [`ConvergenceTest::Residual`].
    pub convergence: ConvergenceTest,
    /// How the first iterate is extrapolated. Default [`Predictor::Linear`].
    pub predictor: Predictor,
    /// The smallest contraction rate the bounded test assumes ([`ConvergenceTest::Bounded`]).
    /// Default `CONTRACTION_BOUND` (0.1).
    pub contraction_bound: f64,
    /// Half-life, s, of the memory of the largest contraction rate measured by recent steps,
    /// which the bounded test takes as a lower bound besides `contraction_bound` (0: no
    /// memory). Default 0.
    pub recent_rate_half_life: f64,
    /// Modified Newton carries the system's switching damping elements
    /// ([`SecondOrderSystem::switching_damping`]) at their slopes of the last evaluation
    /// before each step: when one has switched since the factors were made, S is
    /// re-assembled with the slopes of now and re-factorised (module docs). Default false.
    pub switching_damping: bool,
}

impl Default for NewmarkSettings {
    fn default() -> Self {
        NewmarkSettings {
            step: 1e-4,
            residual_tolerance: 1e-6,
            predicted_residual_fraction: 0.0,
            displacement_tolerance: 1e-12,
            max_iterations: 20,
            refresh_after: 4,
            jacobian: JacobianUpdate::Modified,
            max_halvings: 3,
            convergence: ConvergenceTest::Residual,
            predictor: Predictor::Linear,
            contraction_bound: CONTRACTION_BOUND,
            recent_rate_half_life: 0.0,
            switching_damping: false,
        }
    }
}

impl NewmarkSettings {
    /// Checks that every setting is usable; the error names the setting and its value.
    pub fn validate(&self) -> Result<(), NewmarkError> {
        let bad =
            |name: &'static str, value: f64| Err(NewmarkError::InvalidSetting { name, value });
        if !(self.step.is_finite() && self.step > 0.0) {
            return bad("step", self.step);
        }
        if !(self.residual_tolerance.is_finite() && self.residual_tolerance > 0.0) {
            return bad("residual_tolerance", self.residual_tolerance);
        }
        if !(self.predicted_residual_fraction.is_finite()
            && self.predicted_residual_fraction >= 0.0)
        {
            return bad(
                "predicted_residual_fraction",
                self.predicted_residual_fraction,
            );
        }
        if !(self.displacement_tolerance.is_finite() && self.displacement_tolerance > 0.0) {
            return bad("displacement_tolerance", self.displacement_tolerance);
        }
        if self.max_iterations == 0 {
            return bad("max_iterations", 0.0);
        }
        if self.refresh_after == 0 {
            return bad("refresh_after", 0.0);
        }
        if !(self.contraction_bound > 0.0 && self.contraction_bound <= 1.0) {
            return bad("contraction_bound", self.contraction_bound);
        }
        if !(self.recent_rate_half_life.is_finite() && self.recent_rate_half_life >= 0.0) {
            return bad("recent_rate_half_life", self.recent_rate_half_life);
        }
        Ok(())
    }
}

/// Why a step or a call failed. Times in s; `worst_dof` indexes the state vector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NewmarkError {
    /// A setting is out of range.
    InvalidSetting {
        /// Name of the setting.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// `advance_to` was asked to go backwards, or to a non-finite time.
    InvalidTime {
        /// Requested end time, s.
        requested: f64,
        /// Current time, s.
        current: f64,
    },
    /// The iterations did not meet the tolerances in `max_iterations` corrections.
    NotConverged {
        /// End time of the failed step, s.
        time: f64,
        /// Time of the last accepted step, where the state was left, s.
        last_good_time: f64,
        /// Corrections made.
        iterations: usize,
        /// Index of the largest residual entry.
        worst_dof: usize,
        /// Its value (N or N m).
        residual: f64,
        /// Last displacement correction, m or rad.
        increment: f64,
    },
    /// The residual or the state became NaN or infinite.
    NonFinite {
        /// End time of the failed step, s.
        time: f64,
        /// Time of the last accepted step, where the state was left, s.
        last_good_time: f64,
        /// First non-finite entry.
        worst_dof: usize,
        /// The offending value.
        residual: f64,
    },
    /// The iteration matrix has no usable pivot in this column.
    SingularMatrix {
        /// End time of the failed step, s.
        time: f64,
        /// Time of the last accepted step, s.
        last_good_time: f64,
        /// Column (DOF) without a pivot.
        worst_dof: usize,
    },
    /// A serialised state that does not fit this stepper (other size, other N, not a state).
    BadState {
        /// Bytes a state of this stepper has.
        expected_len: usize,
        /// Bytes given.
        found_len: usize,
        /// DOF of this stepper.
        expected_dof: usize,
        /// Number of DOF the data's header says (0 when there is no valid header).
        found_dof: usize,
    },
}

impl fmt::Display for NewmarkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            NewmarkError::InvalidSetting { name, value } => {
                write!(f, "Newmark setting `{name}` = {value} is out of range (must be > 0 and finite)")
            }
            NewmarkError::InvalidTime { requested, current } => write!(
                f,
                "cannot advance to t = {requested} s from t = {current} s (must be finite and not earlier)"
            ),
            NewmarkError::NotConverged { time, last_good_time, iterations, worst_dof, residual, increment } => write!(
                f,
                "Newmark step to t = {time} s did not converge in {iterations} iterations: residual {residual:e} \
                 at DOF {worst_dof}, last correction {increment:e}; state kept at t = {last_good_time} s"
            ),
            NewmarkError::NonFinite { time, last_good_time, worst_dof, residual } => write!(
                f,
                "Newmark step to t = {time} s produced a non-finite value {residual} at DOF {worst_dof}; \
                 state kept at t = {last_good_time} s"
            ),
            NewmarkError::SingularMatrix { time, last_good_time, worst_dof } => write!(
                f,
                "Newmark iteration matrix singular at DOF {worst_dof} in the step to t = {time} s; \
                 state kept at t = {last_good_time} s"
            ),
            NewmarkError::BadState { expected_len, found_len, expected_dof, found_dof } => write!(
                f,
                "serialised Newmark state of {found_len} bytes for {found_dof} DOF does not fit: \
                 expected {expected_len} bytes for {expected_dof} DOF"
            ),
        }
    }
}

impl std::error::Error for NewmarkError {}

/// Counters since construction (or the last [`Newmark::reset_statistics`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NewmarkStatistics {
    /// Accepted steps.
    pub steps: u64,
    /// Corrections (linear solves) in accepted and failed steps.
    pub iterations: u64,
    /// Residual evaluations.
    pub residual_evaluations: u64,
    /// Evaluations of the system's iteration matrices.
    pub matrix_evaluations: u64,
    /// LU factorisations of S.
    pub factorisations: u64,
    /// Largest number of corrections in one accepted step.
    pub max_step_iterations: usize,
    /// Steps retried as two half steps after a failure.
    pub halvings: u64,
    /// Steps that updated the iteration matrix because a switching damping element had
    /// switched (`NewmarkSettings::switching_damping`; a low-rank update of the factors, or new
    /// factors when too many had, counted in `factorisations` too).
    pub switching_updates: u64,
}

/// LU factors with partial pivoting, P A = L U, L unit lower, stored in place (LAPACK getf2
/// layout). Own code rather than nalgebra's `LU` because nalgebra's needs `DimMin` bounds that a
/// generic `const N` cannot state; this one is inline storage, allocation-free, and reports the
/// column that has no pivot.
#[derive(Clone, Debug)]
pub struct LuFactors<const N: usize> {
    lu: Matrix<N>,
    pivot: [usize; N],
}

impl<const N: usize> Default for LuFactors<N> {
    fn default() -> Self {
        LuFactors {
            lu: Matrix::<N>::identity(),
            pivot: core::array::from_fn(|i| i),
        }
    }
}

impl<const N: usize> LuFactors<N> {
    /// Factorises `a`. Fails with the column whose best pivot is zero, non-finite, or below
    /// N eps |a|_max (numerically singular).
    pub fn factor(&mut self, a: &Matrix<N>) -> Result<(), usize> {
        self.lu.copy_from(a);
        let scale = a.amax();
        let threshold = f64::EPSILON * scale * N as f64;
        for k in 0..N {
            // Partial pivoting: largest |entry| in column k at or below the diagonal.
            let mut p = k;
            let mut best = self.lu[(k, k)].abs();
            for i in k + 1..N {
                let v = self.lu[(i, k)].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            if !(best.is_finite() && best > threshold) {
                return Err(k);
            }
            self.pivot[k] = p;
            if p != k {
                self.lu.swap_rows(k, p);
            }
            let inv = 1.0 / self.lu[(k, k)];
            for i in k + 1..N {
                self.lu[(i, k)] *= inv;
            }
            // Rank-1 update of the trailing block, column by column on contiguous column-major
            // slices (column j is data[j N .. j N + N]), so the inner loop has no bounds checks.
            let data = self.lu.as_mut_slice();
            for j in k + 1..N {
                let (head, tail) = data.split_at_mut(j * N);
                let column_k = &head[k * N + k + 1..k * N + N];
                let column_j = &mut tail[..N];
                let ukj = column_j[k];
                if ukj != 0.0 {
                    for (x, l) in column_j[k + 1..].iter_mut().zip(column_k) {
                        *x -= l * ukj;
                    }
                }
            }
        }
        Ok(())
    }

    /// Solves A x = b in place (b becomes x) with the factors of the last successful `factor`.
    /// Through `simd::dispatch`: the axpy loops run four lanes wide where the CPU has AVX2
    /// (the same operations in the same order, so the same bits).
    pub fn solve_in_place(&self, b: &mut Vector<N>) {
        crate::simd::dispatch(
            #[inline(always)]
            || self.substitute(b),
        );
    }

    /// [`LuFactors::solve_in_place`]'s permutation and substitutions.
    #[inline(always)]
    fn substitute(&self, b: &mut Vector<N>) {
        for k in 0..N {
            let p = self.pivot[k];
            if p != k {
                b.swap_rows(k, p);
            }
        }
        // Column j of the factors is lu[j N .. j N + N] (column-major). Each x_i receives
        // the updates x_i -= l_ij x_j in the order of the column-oriented substitution (j
        // ascending forwards, descending backwards), so the result has its bits; the columns
        // are taken four at a time, so that each x_i below a block is loaded and stored once
        // per block instead of once per column (the rows' loop vectorises).
        let lu = self.lu.as_slice();
        let x = b.as_mut_slice();
        // Forward substitution with unit L.
        let mut j = 0;
        while j < N {
            let w = (N - j).min(BLOCK);
            let end = j + w;
            // The block's own triangle, column by column.
            if w == BLOCK {
                let l = |r: usize, c: usize| lu[(j + c) * N + j + r];
                let mut t = [x[j], x[j + 1], x[j + 2], x[j + 3]];
                if t[0] != 0.0 {
                    t[1] -= l(1, 0) * t[0];
                    t[2] -= l(2, 0) * t[0];
                    t[3] -= l(3, 0) * t[0];
                }
                if t[1] != 0.0 {
                    t[2] -= l(2, 1) * t[1];
                    t[3] -= l(3, 1) * t[1];
                }
                if t[2] != 0.0 {
                    t[3] -= l(3, 2) * t[2];
                }
                x[j..end].copy_from_slice(&t);
            } else {
                for c in j..end {
                    let bc = x[c];
                    if bc != 0.0 {
                        for r in c + 1..end {
                            x[r] -= lu[c * N + r] * bc;
                        }
                    }
                }
            }
            let rows = N - end;
            let (head, below) = x.split_at_mut(end);
            let xb = &head[j..end];
            if w == BLOCK && xb.iter().all(|&v| v != 0.0) {
                let column = |c: usize| &lu[(j + c) * N + end..(j + c) * N + end + rows];
                let columns = [column(0), column(1), column(2), column(3)];
                subtract_columns(&mut below[..rows], columns, [xb[0], xb[1], xb[2], xb[3]]);
            } else {
                // A zero x_j skips its column, as the column-oriented substitution does (the
                // sign of a zero would differ otherwise).
                for (c, &bc) in xb.iter().enumerate() {
                    if bc != 0.0 {
                        let column = &lu[(j + c) * N + end..(j + c) * N + N];
                        for (xi, l) in below.iter_mut().zip(column) {
                            *xi -= l * bc;
                        }
                    }
                }
            }
            j = end;
        }
        // Back substitution with U.
        let mut j = N;
        while j > 0 {
            let w = j.min(BLOCK);
            let lo = j - w;
            if w == BLOCK {
                let u = |r: usize, c: usize| lu[(lo + c) * N + lo + r];
                let mut t = [x[lo], x[lo + 1], x[lo + 2], x[lo + 3]];
                t[3] /= u(3, 3);
                if t[3] != 0.0 {
                    t[0] -= u(0, 3) * t[3];
                    t[1] -= u(1, 3) * t[3];
                    t[2] -= u(2, 3) * t[3];
                }
                t[2] /= u(2, 2);
                if t[2] != 0.0 {
                    t[0] -= u(0, 2) * t[2];
                    t[1] -= u(1, 2) * t[2];
                }
                t[1] /= u(1, 1);
                if t[1] != 0.0 {
                    t[0] -= u(0, 1) * t[1];
                }
                t[0] /= u(0, 0);
                x[lo..j].copy_from_slice(&t);
            } else {
                for c in (lo..j).rev() {
                    x[c] /= lu[c * N + c];
                    let bc = x[c];
                    if bc != 0.0 {
                        for r in lo..c {
                            x[r] -= lu[c * N + r] * bc;
                        }
                    }
                }
            }
            let (above, tail) = x.split_at_mut(lo);
            let xb = &tail[..w];
            if w == BLOCK && xb.iter().all(|&v| v != 0.0) {
                let column = |c: usize| &lu[(lo + c) * N..(lo + c) * N + lo];
                // Backwards: the columns in descending order.
                let columns = [column(3), column(2), column(1), column(0)];
                subtract_columns(above, columns, [xb[3], xb[2], xb[1], xb[0]]);
            } else {
                for (c, &bc) in xb.iter().enumerate().rev() {
                    if bc != 0.0 {
                        let column = &lu[(lo + c) * N..(lo + c) * N + lo];
                        for (xi, u) in above.iter_mut().zip(column) {
                            *xi -= u * bc;
                        }
                    }
                }
            }
            j = lo;
        }
    }
}

/// Columns per block of [`LuFactors::solve_in_place`]'s substitutions.
const BLOCK: usize = 4;

/// x_r -= c_k[r] x_k for k = 0..4 in that order, each x_r loaded and stored once (the
/// columns as long as `x`; the loop over r vectorises).
#[inline(always)]
fn subtract_columns(x: &mut [f64], columns: [&[f64]; BLOCK], xs: [f64; BLOCK]) {
    let n = x.len();
    let [c0, c1, c2, c3] = columns.map(|c| &c[..n]);
    for r in 0..n {
        let mut v = x[r];
        v -= c0[r] * xs[0];
        v -= c1[r] * xs[1];
        v -= c2[r] * xs[2];
        v -= c3[r] * xs[3];
        x[r] = v;
    }
}

/// Iteration matrices by forward differences of the residual, for systems without analytic
/// tangents: `mass` column j = (r(a + da e_j) - r) / da, and likewise `damping` (v) and
/// `stiffness` (q). Cost: 3N + 1 residual evaluations. The perturbation is
/// sqrt(eps) (1 + |x_j|) on q and v (m, rad, m/s), and 1 + |a_j| on a, since r is linear in a
/// and a large step there has no truncation error.
pub fn finite_difference_matrices<const N: usize, S: SecondOrderSystem<N> + ?Sized>(
    system: &mut S,
    t: f64,
    q: &Vector<N>,
    v: &Vector<N>,
    a: &Vector<N>,
    out: &mut IterationMatrices<N>,
) {
    let mut r0 = Vector::<N>::zeros();
    let mut r1 = Vector::<N>::zeros();
    system.residual(t, q, v, a, &mut r0);
    let mut x = *a;
    for j in 0..N {
        let d = 1.0 + a[j].abs();
        x[j] = a[j] + d;
        system.residual(t, q, v, &x, &mut r1);
        x[j] = a[j];
        out.mass.set_column(j, &((r1 - r0) / d));
    }
    finite_difference_tangents(system, t, q, v, a, &r0, 1.0, out);
}

/// The damping and stiffness parts of [`finite_difference_matrices`] alone (2N residual
/// evaluations), for systems whose mass matrix is exact; `r0` is the residual at (t, q, v, a).
/// The q perturbation is `q_scale` sqrt(eps) (1 + |q_j|): a system with very stiff elements
/// (Hertz contact, 1e9 N/m on a 1e-4 m penetration) wants a smaller one than sqrt(eps).
#[allow(clippy::too_many_arguments)]
pub fn finite_difference_tangents<const N: usize, S: SecondOrderSystem<N> + ?Sized>(
    system: &mut S,
    t: f64,
    q: &Vector<N>,
    v: &Vector<N>,
    a: &Vector<N>,
    r0: &Vector<N>,
    q_scale: f64,
    out: &mut IterationMatrices<N>,
) {
    let sqrt_eps = f64::EPSILON.sqrt();
    let mut r1 = Vector::<N>::zeros();
    let mut x = *v;
    for j in 0..N {
        let d = sqrt_eps * (1.0 + v[j].abs());
        x[j] = v[j] + d;
        system.residual(t, q, &x, a, &mut r1);
        x[j] = v[j];
        out.damping.set_column(j, &((r1 - r0) / d));
    }
    let mut x = *q;
    for j in 0..N {
        let d = q_scale * sqrt_eps * (1.0 + q[j].abs());
        x[j] = q[j] + d;
        system.residual(t, &x, v, a, &mut r1);
        x[j] = q[j];
        out.stiffness.set_column(j, &((r1 - r0) / d));
    }
}

/// Preallocated work space of a [`Newmark`] stepper (heap, once).
#[derive(Clone, Debug)]
struct Scratch<const N: usize> {
    /// Trial matrices of `set_state`.
    matrices: IterationMatrices<N>,
    /// Trial factors of `set_state`.
    factors: LuFactors<N>,
    /// The effective matrix of `assemble_and_factor`.
    effective: Matrix<N>,
}

impl<const N: usize> Default for Scratch<N> {
    fn default() -> Self {
        Scratch {
            matrices: IterationMatrices::default(),
            factors: LuFactors::default(),
            effective: Matrix::<N>::zeros(),
        }
    }
}

/// The Newmark-beta stepper: its whole state is this plain value (see the module docs).
#[derive(Clone, Debug)]
pub struct Newmark<const N: usize> {
    settings: NewmarkSettings,
    time: f64,
    q: Vector<N>,
    v: Vector<N>,
    a: Vector<N>,
    /// Acceleration of the step before, for the predictor.
    previous_a: Vector<N>,
    /// Size of the last accepted step, s; 0 when there is no history (after `set_state`).
    previous_step: f64,
    /// Acceleration and size of the step before that, for the quadratic predictor.
    previous_a2: Vector<N>,
    previous_step2: f64,
    /// M, C, K, on the heap (allocated once, in [`Newmark::new`]): at N = 80 (the lumped
    /// track) each matrix is 51 kB, and the stepper's matrices inline overflowed a 2 MiB
    /// thread stack.
    matrices: Box<IterationMatrices<N>>,
    /// M, C, K hold an evaluation of the system.
    matrices_valid: bool,
    factors: Box<LuFactors<N>>,
    /// Scratch of [`Newmark::set_state`] (its trial matrices and factors, taken only on
    /// success) and of the effective matrix S = M + gamma h C + beta h^2 K, preallocated so
    /// that nothing is allocated or put on the stack per step.
    scratch: Box<Scratch<N>>,
    /// Step size the factors were assembled for; NaN when there are none.
    factor_step: f64,
    /// Modified Newton asks for fresh matrices at the next step.
    refresh_next: bool,
    /// Estimated contraction rate theta of the iteration (|r_{k+1}| / |r_k|), for
    /// [`ConvergenceTest::Predicted`]; 1 when unknown.
    contraction: f64,
    stats: NewmarkStatistics,
    /// The last iterate of the last step that did not converge, for diagnosis.
    failed: FailedIterate<N>,
    /// The switching damping elements of the matrices' evaluation (heap, once).
    switching: Box<SwitchingDamping<N>>,
    /// The slopes of the switching elements that the LU factors carry, N s/m or N m s/rad.
    base: [f64; MAX_SWITCHING],
    /// The slopes the iteration matrix carries: `base`, updated by `low_rank`.
    carried: [f64; MAX_SWITCHING],
    /// The largest contraction rate measured by recent steps, decaying
    /// (`NewmarkSettings::recent_rate_half_life`).
    recent_rate: f64,
    /// The low-rank update of the factors from `base` to `carried` (heap, once).
    low_rank: Box<LowRankUpdate<N>>,
}

/// The last iterate (t, q, v, a) of a step that did not converge and the correction -da that
/// Newton would have applied next: a residual that does not fall along it while the
/// correction is tiny points at a force law that is not continuous in the state
/// (`Wagon::locate_discontinuity`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FailedIterate<const N: usize> {
    /// End time of the failed step, s (NaN: no failure yet).
    pub time: f64,
    /// Step size, s.
    pub step: f64,
    /// The iterate.
    pub q: Vector<N>,
    /// Its velocities.
    pub v: Vector<N>,
    /// Its accelerations.
    pub a: Vector<N>,
    /// The next correction of the accelerations (a_next = a + da).
    pub da: Vector<N>,
}

impl<const N: usize> Newmark<N> {
    /// A stepper at time `t0` with coordinates `q0` and velocities `v0`; the initial
    /// acceleration solves M(q0) a0 = f(t0, q0, v0) (Newton on a, exact in one pass when the
    /// system's mass matrix is exact).
    pub fn new<S: SecondOrderSystem<N> + ?Sized>(
        settings: NewmarkSettings,
        system: &mut S,
        t0: f64,
        q0: &Vector<N>,
        v0: &Vector<N>,
    ) -> Result<Self, NewmarkError> {
        settings.validate()?;
        let mut stepper = Newmark {
            settings,
            time: t0,
            q: *q0,
            v: *v0,
            a: Vector::<N>::zeros(),
            previous_a: Vector::<N>::zeros(),
            previous_step: 0.0,
            previous_a2: Vector::<N>::zeros(),
            previous_step2: 0.0,
            matrices: Box::default(),
            matrices_valid: false,
            factors: Box::default(),
            scratch: Box::default(),
            factor_step: f64::NAN,
            refresh_next: true,
            contraction: 1.0,
            stats: NewmarkStatistics::default(),
            failed: FailedIterate {
                time: f64::NAN,
                step: 0.0,
                q: Vector::<N>::zeros(),
                v: Vector::<N>::zeros(),
                a: Vector::<N>::zeros(),
                da: Vector::<N>::zeros(),
            },
            switching: Box::default(),
            base: [0.0; MAX_SWITCHING],
            recent_rate: 0.0,
            carried: [0.0; MAX_SWITCHING],
            low_rank: Box::default(),
        };
        stepper.set_state(system, t0, q0, v0)?;
        Ok(stepper)
    }

    /// Replaces the state (time, q, v) and solves for the consistent acceleration, e.g. after a
    /// static-equilibrium solve. On error the previous state is kept.
    pub fn set_state<S: SecondOrderSystem<N> + ?Sized>(
        &mut self,
        system: &mut S,
        t: f64,
        q: &Vector<N>,
        v: &Vector<N>,
    ) -> Result<(), NewmarkError> {
        if !t.is_finite() {
            return Err(NewmarkError::InvalidTime {
                requested: t,
                current: self.time,
            });
        }
        if let Some(i) = first_non_finite(q).or_else(|| first_non_finite(v)) {
            let value = if q[i].is_finite() { v[i] } else { q[i] };
            return Err(NewmarkError::NonFinite {
                time: t,
                last_good_time: self.time,
                worst_dof: i,
                residual: value,
            });
        }
        let fail_time = self.time;
        let mut a = Vector::<N>::zeros();
        let mut r = Vector::<N>::zeros();
        let Scratch {
            matrices,
            factors: lu,
            ..
        } = &mut *self.scratch;
        system.iteration_matrices(t, q, v, &a, matrices);
        self.stats.matrix_evaluations += 1;
        // Algebraic coordinates have no mass: their accelerations stay 0 (a unit diagonal in
        // the factored copy, their residual rows dropped below).
        let algebraic = system.first_algebraic().min(N);
        for k in algebraic..N {
            matrices.mass[(k, k)] = 1.0;
        }
        let factored = lu.factor(&matrices.mass);
        for k in algebraic..N {
            matrices.mass[(k, k)] = 0.0;
        }
        factored.map_err(|dof| NewmarkError::SingularMatrix {
            time: t,
            last_good_time: fail_time,
            worst_dof: dof,
        })?;
        self.stats.factorisations += 1;
        let mut converged = false;
        let mut worst = (0, 0.0);
        for _ in 0..self.settings.max_iterations {
            system.residual(t, q, v, &a, &mut r);
            self.stats.residual_evaluations += 1;
            if let Some(i) = first_non_finite(&r) {
                return Err(NewmarkError::NonFinite {
                    time: t,
                    last_good_time: fail_time,
                    worst_dof: i,
                    residual: r[i],
                });
            }
            // The algebraic rows are not an equation for a (q is given here).
            for k in algebraic..N {
                r[k] = 0.0;
            }
            worst = (r.iamax(), r[r.iamax()]);
            if worst.1.abs() <= self.settings.residual_tolerance {
                converged = true;
                break;
            }
            lu.solve_in_place(&mut r);
            a -= r;
        }
        if !converged {
            return Err(NewmarkError::NotConverged {
                time: t,
                last_good_time: fail_time,
                iterations: self.settings.max_iterations,
                worst_dof: worst.0,
                residual: worst.1,
                increment: 0.0,
            });
        }
        self.time = t;
        self.q = *q;
        self.v = *v;
        self.a = a;
        self.previous_a = a;
        self.previous_step = 0.0;
        self.previous_a2 = a;
        self.previous_step2 = 0.0;
        std::mem::swap(&mut self.matrices.mass, &mut self.scratch.matrices.mass);
        std::mem::swap(
            &mut self.matrices.damping,
            &mut self.scratch.matrices.damping,
        );
        std::mem::swap(
            &mut self.matrices.stiffness,
            &mut self.scratch.matrices.stiffness,
        );
        self.matrices_valid = true;
        self.factor_step = f64::NAN;
        self.refresh_next = false;
        self.contraction = 1.0;
        self.recent_rate = 0.0;
        if self.settings.switching_damping {
            self.evaluate_switching(system, t, q, v, &a);
            self.low_rank.reset();
        }
        system.step_accepted(t, q);
        Ok(())
    }

    /// Time of the last accepted step, s.
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Generalised coordinates at [`Self::time`].
    pub fn q(&self) -> &Vector<N> {
        &self.q
    }
    /// Generalised velocities at [`Self::time`].
    pub fn v(&self) -> &Vector<N> {
        &self.v
    }
    /// Generalised accelerations at [`Self::time`].
    pub fn a(&self) -> &Vector<N> {
        &self.a
    }
    /// The settings in use.
    pub fn settings(&self) -> &NewmarkSettings {
        &self.settings
    }
    /// Counters of steps, iterations and factorisations.
    pub fn statistics(&self) -> &NewmarkStatistics {
        &self.stats
    }
    /// The last iterate of the last step that failed to converge (`time` NaN: none).
    pub fn failed_iterate(&self) -> &FailedIterate<N> {
        &self.failed
    }
    /// Sets all counters to zero.
    pub fn reset_statistics(&mut self) {
        self.stats = NewmarkStatistics::default();
    }
    /// Bytes written by [`Self::write_state`].
    pub const fn state_len() -> usize {
        // header (magic, N), flags, then f64 words: time, previous_step, factor_step,
        // contraction, previous_step2, q v a previous_a previous_a2 (5N), M C K LU (4N^2),
        // pivots (N, as u64), statistics (8 words), the switching elements (count, rows,
        // slopes), the slopes of the factors and those carried, the recent rate
        8 * (2 + 1 + 5 + 5 * N + 4 * N * N + N + 8 + 1 + MAX_SWITCHING * N + 3 * MAX_SWITCHING + 1)
    }

    /// Appends the whole dynamic state (everything but the settings) to `out` as little-endian
    /// words, pointer-free: restoring it into a stepper made with the same settings replays the
    /// following steps bit for bit (fmi2SerializeFMUstate). Allocates only by growing `out`.
    pub fn write_state(&self, out: &mut Vec<u8>) {
        out.reserve(Self::state_len());
        let mut word = |x: u64| out.extend_from_slice(&x.to_le_bytes());
        word(STATE_MAGIC);
        word(N as u64);
        word(u64::from(self.matrices_valid) | u64::from(self.refresh_next) << 1);
        for x in [
            self.time,
            self.previous_step,
            self.factor_step,
            self.contraction,
            self.previous_step2,
        ] {
            word(x.to_bits());
        }
        for vector in [
            &self.q,
            &self.v,
            &self.a,
            &self.previous_a,
            &self.previous_a2,
        ] {
            vector.iter().for_each(|x| word(x.to_bits()));
        }
        for matrix in [
            &self.matrices.mass,
            &self.matrices.damping,
            &self.matrices.stiffness,
            &self.factors.lu,
        ] {
            matrix.iter().for_each(|x| word(x.to_bits()));
        }
        self.factors.pivot.iter().for_each(|&p| word(p as u64));
        let st = &self.stats;
        for x in [
            st.steps,
            st.iterations,
            st.residual_evaluations,
            st.matrix_evaluations,
            st.factorisations,
            st.max_step_iterations as u64,
            st.halvings,
            st.switching_updates,
        ] {
            word(x);
        }
        let sw = &*self.switching;
        word(sw.count as u64);
        for row in &sw.rows {
            row.iter().for_each(|x| word(x.to_bits()));
        }
        sw.slopes.iter().for_each(|x| word(x.to_bits()));
        for slopes in [&self.base, &self.carried] {
            slopes.iter().for_each(|x| word(x.to_bits()));
        }
        word(self.recent_rate.to_bits());
    }

    /// Restores a state written by [`Self::write_state`] (settings stay this stepper's). On a
    /// misfit (length, header, a pivot out of range) nothing changes and the error says why.
    pub fn read_state(&mut self, data: &[u8]) -> Result<(), NewmarkError> {
        let header_dof = if data.len() >= 16 && le_word(data, 0) == STATE_MAGIC {
            le_word(data, 1) as usize
        } else {
            0
        };
        let misfit = NewmarkError::BadState {
            expected_len: Self::state_len(),
            found_len: data.len(),
            expected_dof: N,
            found_dof: header_dof,
        };
        if data.len() != Self::state_len() || header_dof != N {
            return Err(misfit);
        }
        let pivots_at = 8 + 5 * N + 4 * N * N;
        if (0..N).any(|k| le_word(data, pivots_at + k) >= N as u64) {
            return Err(misfit);
        }
        if le_word(data, pivots_at + N + 8) > MAX_SWITCHING as u64 {
            return Err(misfit);
        }
        let mut at = 2;
        let mut next = || {
            let x = le_word(data, at);
            at += 1;
            x
        };
        let flags = next();
        self.matrices_valid = flags & 1 != 0;
        self.refresh_next = flags & 2 != 0;
        self.time = f64::from_bits(next());
        self.previous_step = f64::from_bits(next());
        self.factor_step = f64::from_bits(next());
        let contraction = f64::from_bits(next());
        // An estimate outside (0, 1] (a foreign blob) only costs a verifying residual.
        self.contraction = if contraction > 0.0 && contraction <= 1.0 {
            contraction
        } else {
            1.0
        };
        self.previous_step2 = f64::from_bits(next());
        for vector in [
            &mut self.q,
            &mut self.v,
            &mut self.a,
            &mut self.previous_a,
            &mut self.previous_a2,
        ] {
            vector.iter_mut().for_each(|x| *x = f64::from_bits(next()));
        }
        for matrix in [
            &mut self.matrices.mass,
            &mut self.matrices.damping,
            &mut self.matrices.stiffness,
            &mut self.factors.lu,
        ] {
            matrix.iter_mut().for_each(|x| *x = f64::from_bits(next()));
        }
        self.factors
            .pivot
            .iter_mut()
            .for_each(|p| *p = next() as usize);
        self.stats = NewmarkStatistics {
            steps: next(),
            iterations: next(),
            residual_evaluations: next(),
            matrix_evaluations: next(),
            factorisations: next(),
            max_step_iterations: next() as usize,
            halvings: next(),
            switching_updates: next(),
        };
        let sw = &mut *self.switching;
        sw.count = next() as usize;
        for row in &mut sw.rows {
            row.iter_mut().for_each(|x| *x = f64::from_bits(next()));
        }
        sw.slopes
            .iter_mut()
            .for_each(|x| *x = f64::from_bits(next()));
        for slopes in [&mut self.base, &mut self.carried] {
            slopes.iter_mut().for_each(|x| *x = f64::from_bits(next()));
        }
        let recent = f64::from_bits(next());
        // A memory outside [0, 1] (a foreign blob) is taken as none.
        self.recent_rate = if (0.0..=1.0).contains(&recent) {
            recent
        } else {
            0.0
        };
        // The update is derived data: rebuilt from the factors, rows and slopes as the steps
        // built it (the same operations, the same bits).
        self.low_rank.reset();
        if self.settings.switching_damping
            && self.factor_step.is_finite()
            && !self.low_rank.prepare(
                &self.factors,
                &self.switching,
                &self.base,
                &self.carried,
                GAMMA * self.factor_step,
            )
        {
            // Cannot happen for a state this stepper wrote (it folded such slopes into its
            // factors); a foreign blob only costs new factors at the next step.
            self.factor_step = f64::NAN;
        }
        Ok(())
    }

    /// Forces fresh iteration matrices at the next step (e.g. after a parameter change).
    pub fn invalidate_matrices(&mut self) {
        self.refresh_next = true;
    }

    /// Integrates up to exactly `t_end` with steps of `settings.step`, the last one shortened
    /// (a remainder within 1e-9 h of a full step is taken as one step, so round-off never
    /// leaves a sliver step). Communication intervals need not be multiples of the step.
    /// On error the state stays at the last accepted step.
    pub fn advance_to<S: SecondOrderSystem<N> + ?Sized>(
        &mut self,
        system: &mut S,
        t_end: f64,
    ) -> Result<(), NewmarkError> {
        if !t_end.is_finite() || t_end < self.time {
            return Err(NewmarkError::InvalidTime {
                requested: t_end,
                current: self.time,
            });
        }
        let h = self.settings.step;
        // Step ends are t_start + k h, each rounded once, so round-off does not accumulate
        // over a long interval; the slack absorbs that one rounding at any |t|.
        let t_start = self.time;
        let slack = 1e-9 * h + 4.0 * f64::EPSILON * t_end.abs();
        let mut k = 1.0;
        while self.time < t_end {
            let t_k = t_start + k * h;
            let target = if t_k >= t_end - slack { t_end } else { t_k };
            self.step_with_halving(system, target, self.settings.max_halvings)?;
            k += 1.0;
        }
        Ok(())
    }

    /// `step_to(target)`, or on non-convergence / a non-finite value two half steps, each
    /// retried the same way while `depth` lasts. The error returned is the smallest step's.
    pub fn step_with_halving<S: SecondOrderSystem<N> + ?Sized>(
        &mut self,
        system: &mut S,
        target: f64,
        depth: u32,
    ) -> Result<(), NewmarkError> {
        match self.step_to(system, target) {
            Ok(_) => Ok(()),
            Err(NewmarkError::NotConverged { .. } | NewmarkError::NonFinite { .. })
                if depth > 0 =>
            {
                self.stats.halvings += 1;
                let middle = 0.5 * (self.time + target);
                self.step_with_halving(system, middle, depth - 1)?;
                self.step_with_halving(system, target, depth - 1)
            }
            Err(e) => Err(e),
        }
    }

    /// One step from the current time to `t_next` (> current time). Returns the number of
    /// corrections made.
    pub fn step_to<S: SecondOrderSystem<N> + ?Sized>(
        &mut self,
        system: &mut S,
        t_next: f64,
    ) -> Result<usize, NewmarkError> {
        let t0 = self.time;
        let h = t_next - t0;
        if !(t_next.is_finite() && h > 0.0) {
            return Err(NewmarkError::InvalidTime {
                requested: t_next,
                current: t0,
            });
        }
        let settings = self.settings;
        let hb = BETA * h * h;
        let hg = GAMMA * h;
        // Predictor: a_{n+1} extrapolated linearly from a_{n-1}, a_n (exact for a linearly
        // varying acceleration; it saves about one iteration per step on smooth motion).
        let q_base = self.q + self.v * h + self.a * ((0.5 - BETA) * h * h);
        let v_base = self.v + self.a * ((1.0 - GAMMA) * h);
        // After a much shorter step (a communication remainder) the slope is noisy: then a_n.
        let ratio = h / self.previous_step;
        let same = |step: f64| (step - h).abs() <= 1e-9 * h;
        let mut a = if settings.predictor == Predictor::Quadratic
            && same(self.previous_step)
            && same(self.previous_step2)
        {
            // Through a_{n-2}, a_{n-1}, a_n at equal spacing, evaluated one step on.
            (self.a - self.previous_a) * 3.0 + self.previous_a2
        } else if self.previous_step > 0.0 && ratio <= 4.0 {
            self.a + (self.a - self.previous_a) * ratio
        } else {
            self.a
        };
        // Algebraic coordinates keep their parabola's curvature (its extrapolation amplifies the
        // noise of their accepted values, within the tolerances, sevenfold).
        for k in system.first_algebraic().min(N)..N {
            a[k] = self.a[k];
        }
        let mut q = q_base + a * hb;
        let mut v = v_base + a * hg;

        let full = settings.jacobian == JacobianUpdate::Full;
        let mut fresh = false;
        if full || self.refresh_next || !self.matrices_valid {
            self.evaluate_matrices(system, t_next, &q, &v, &a);
            fresh = true;
        }
        // A switching damping element on another side of its knee than the factors carry:
        // re-assemble S with the slopes of the last evaluation (module docs).
        // Round-off in t_next - t0 must not force a new factorisation: S changes by O(1e-9).
        if fresh || self.factor_step.is_nan() || (self.factor_step - h).abs() > 1e-9 * h {
            // New factors carry the slopes of now.
            self.base = self.carried;
            self.assemble_and_factor(h, t_next, t0)?;
        }

        let mut r = Vector::<N>::zeros();
        let mut increment = f64::INFINITY;
        let mut iterations = 0;
        let mut still = 0;
        let mut previous_residual = f64::INFINITY;
        let mut previous_increment = f64::INFINITY;
        // Largest contraction measured in this step (NaN: none measured).
        let mut measured = f64::NAN;
        let predict = settings.convergence == ConvergenceTest::Predicted;
        let theta = PREDICTION_SAFETY * self.contraction;
        let bounded = settings.convergence == ConvergenceTest::Bounded;
        // The branch of the last evaluation before the step (normally the accepted state's);
        // the bounded test holds while every residual of the step stays on it.
        let branch = if bounded {
            system.force_law_branch()
        } else {
            0
        };
        let mut same_branch = bounded;
        // The bounded test's tolerance on its predicted residual (`predicted_residual_fraction`).
        let mut predicted_tolerance = if settings.predicted_residual_fraction > 0.0 {
            f64::INFINITY
        } else {
            settings.residual_tolerance
        };
        // The switching elements' laws at the last residual (`switching_damping`).
        let switching = settings.switching_damping && !full && self.switching.count > 0;
        let mut laws = [SwitchingLaw::default(); MAX_SWITCHING];
        loop {
            system.residual(t_next, &q, &v, &a, &mut r);
            self.stats.residual_evaluations += 1;
            if let Some(i) = first_non_finite(&r) {
                return Err(NewmarkError::NonFinite {
                    time: t_next,
                    last_good_time: t0,
                    worst_dof: i,
                    residual: r[i],
                });
            }
            let worst = r.iamax();
            let residual_norm = r[worst].abs();
            same_branch = same_branch && system.force_law_branch() == branch;
            if settings.predicted_residual_fraction > 0.0 {
                // The smallest load scale of the step's evaluations sets the tolerance.
                let scaled = settings.predicted_residual_fraction * system.load_scale();
                predicted_tolerance =
                    predicted_tolerance.min(scaled.max(settings.residual_tolerance));
            }
            if iterations >= settings.max_iterations {
                self.refresh_next = true;
                self.contraction = 1.0;
                let mut da = r;
                self.solve_in_place(&mut da);
                self.failed = FailedIterate {
                    time: t_next,
                    step: h,
                    q,
                    v,
                    a,
                    da: -da,
                };
                return Err(NewmarkError::NotConverged {
                    time: t_next,
                    last_good_time: t0,
                    iterations,
                    worst_dof: worst,
                    residual: r[worst],
                    increment,
                });
            }
            // Slow convergence with an old matrix: refresh it here, at the current iterate.
            if iterations > 0 && (full || (!fresh && iterations >= settings.refresh_after)) {
                self.evaluate_matrices(system, t_next, &q, &v, &a);
                self.assemble_and_factor(h, t_next, t0)?;
                fresh = true;
            }
            // A switching damping element on another side of its knee at this iterate than
            // the matrix carries: the matrix takes its slope of now (module docs).
            if switching {
                system.switching_laws(&mut laws);
                if self.take_switches(&laws) {
                    self.stats.switching_updates += 1;
                    self.update_switching(h, t_next, t0)?;
                }
            }
            // Correction da = -S^-1 r (r is overwritten by S^-1 r).
            self.solve_in_place(&mut r);
            iterations += 1;
            self.stats.iterations += 1;
            a -= r;
            q -= r * hb;
            v -= r * hg;
            increment = hb * r.amax();
            if !increment.is_finite() {
                let i = first_non_finite(&r).unwrap_or(0);
                return Err(NewmarkError::NonFinite {
                    time: t_next,
                    last_good_time: t0,
                    worst_dof: i,
                    residual: r[i],
                });
            }
            if iterations > 1 && previous_residual > 0.0 && previous_increment > 0.0 {
                let rate = (residual_norm / previous_residual).max(increment / previous_increment);
                measured = if measured.is_nan() {
                    rate
                } else {
                    measured.max(rate)
                };
            }
            if residual_norm <= settings.residual_tolerance
                && increment <= settings.displacement_tolerance
            {
                break;
            }
            // The same tolerances on the iterate after this correction, predicted (module docs).
            if predict
                && iterations == 1
                && theta * residual_norm <= settings.residual_tolerance
                && theta * increment <= settings.displacement_tolerance
            {
                break;
            }
            // The same after any correction, with a contraction rate no smaller than the
            // largest the iteration shows on its branch (module docs, `CONTRACTION_BOUND`).
            if same_branch && (!switching || self.laws_hold(&laws, &r, hg)) {
                let rate = self
                    .contraction
                    .max(settings.contraction_bound)
                    .max(self.recent_rate)
                    .max(measured);
                if rate * residual_norm <= predicted_tolerance
                    && rate * increment <= settings.displacement_tolerance
                {
                    break;
                }
            }
            previous_increment = increment;
            // A force law that is only piecewise smooth (a contact patch appearing, a search
            // refined to a finite tolerance) can leave a residual floor that no correction
            // removes while the state no longer moves: after STAGNATION_CORRECTIONS corrections
            // in a row below STAGNATION_FACTOR times the displacement tolerance, during which
            // the residual no longer falls (each at least STAGNATION_RATIO of the one before),
            // the state is pinned down and is accepted. (An unbalanced residual R over one step
            // changes the velocity by R h / m only: 16 N on a 1180 kg wheelset is 1.4e-6 m/s at
            // h = 1e-4 s.) The residual test matters at small steps: there S ~ M / (beta h^2)
            // is so stiff that converging corrections are tiny too (7.5e12 N/m at h = 2.5e-5 s:
            // 1e-9 m is 7.5 kN), and accepting on the increment alone recorded a 6.6 kN spike.
            let stagnating = residual_norm >= STAGNATION_RATIO * previous_residual;
            previous_residual = residual_norm;
            if increment <= STAGNATION_FACTOR * settings.displacement_tolerance && stagnating {
                still += 1;
                if still >= STAGNATION_CORRECTIONS {
                    break;
                }
            } else {
                still = 0;
            }
        }
        // The convergence test has passed; accept.
        // Algebraic coordinates: the rate and curvature of the parabola through their last
        // three values (`SecondOrderSystem::first_algebraic`); `before` is the mean rate of the
        // step before, which the parabola of that step had at its middle.
        for k in system.first_algebraic().min(N)..N {
            let rate = (q[k] - self.q[k]) / h;
            let h0 = self.previous_step;
            if h0 > 0.0 {
                let before = self.v[k] - 0.5 * h0 * self.a[k];
                a[k] = 2.0 * (rate - before) / (h0 + h);
            } else {
                a[k] = 0.0;
            }
            v[k] = rate + 0.5 * h * a[k];
        }
        self.time = t_next;
        self.q = q;
        self.v = v;
        self.previous_a2 = self.previous_a;
        self.previous_step2 = self.previous_step;
        self.previous_a = self.a;
        self.previous_step = h;
        self.a = a;
        if settings.recent_rate_half_life > 0.0 {
            // The memory of recent rates decays by half in `recent_rate_half_life`.
            self.recent_rate *= (-h / settings.recent_rate_half_life).exp2();
            if !measured.is_nan() {
                self.recent_rate = self.recent_rate.max(measured.min(1.0));
            }
        }
        self.contraction = if measured.is_nan() {
            // Not verified in this step: the estimate ages towards 1.
            self.contraction.powf(PREDICTION_AGEING)
        } else {
            measured.clamp(CONTRACTION_FLOOR, 1.0)
        };
        system.step_accepted(t_next, &self.q);
        self.stats.steps += 1;
        self.stats.max_step_iterations = self.stats.max_step_iterations.max(iterations);
        // iterations counts the final, free correction as well.
        self.refresh_next =
            settings.jacobian == JacobianUpdate::Modified && iterations > settings.refresh_after;
        Ok(iterations)
    }

    fn evaluate_matrices<S: SecondOrderSystem<N> + ?Sized>(
        &mut self,
        system: &mut S,
        t: f64,
        q: &Vector<N>,
        v: &Vector<N>,
        a: &Vector<N>,
    ) {
        system.iteration_matrices(t, q, v, a, &mut self.matrices);
        self.matrices_valid = true;
        self.refresh_next = false;
        self.stats.matrix_evaluations += 1;
        if self.settings.switching_damping {
            self.evaluate_switching(system, t, q, v, a);
        }
    }

    /// The switching elements at the matrices' evaluation point; the factors to come carry
    /// their slopes there (which the matrices already contain).
    fn evaluate_switching<S: SecondOrderSystem<N> + ?Sized>(
        &mut self,
        system: &mut S,
        t: f64,
        q: &Vector<N>,
        v: &Vector<N>,
        a: &Vector<N>,
    ) {
        system.switching_damping(t, q, v, a, &mut self.switching);
        self.switching.count = self.switching.count.min(MAX_SWITCHING);
        self.base = self.switching.slopes;
        self.carried = self.base;
    }

    /// Takes the slope of each element whose law's slope has switched against the one the
    /// matrix carries (by more than `SWITCHING_CHANGE` of the larger and `SWITCHING_FLOOR`);
    /// true when any has.
    fn take_switches(&mut self, laws: &[SwitchingLaw; MAX_SWITCHING]) -> bool {
        let mut any = false;
        let count = self.switching.count;
        for (carried, law) in self.carried[..count].iter_mut().zip(&laws[..count]) {
            let (s, c) = (law.slope, *carried);
            let change = (s - c).abs();
            if change > SWITCHING_FLOOR && change > SWITCHING_CHANGE * s.abs().max(c.abs()) {
                *carried = s;
                any = true;
            }
        }
        any
    }

    /// Sets up the low-rank update from `base` to `carried` for the factors of step `h`; when
    /// it cannot carry them, the slopes go into new factors.
    fn update_switching(&mut self, h: f64, t_next: f64, t0: f64) -> Result<(), NewmarkError> {
        let c1 = GAMMA * h;
        if !self.low_rank.prepare(
            &self.factors,
            &self.switching,
            &self.base,
            &self.carried,
            c1,
        ) {
            self.base = self.carried;
            self.assemble_and_factor(h, t_next, t0)?;
        }
        Ok(())
    }

    /// Whether every switching element stays on the branch of its law at the iterate after
    /// the correction `da` (its rate moves by gamma h u_e . da from the one its law saw).
    fn laws_hold(&self, laws: &[SwitchingLaw; MAX_SWITCHING], da: &Vector<N>, hg: f64) -> bool {
        (0..self.switching.count).all(|e| {
            let law = &laws[e];
            if law.low == f64::NEG_INFINITY && law.high == f64::INFINITY {
                return true;
            }
            let rate = law.rate - hg * self.switching.rows[e].dot(da);
            rate >= law.low && rate <= law.high
        })
    }

    /// b <- S^-1 b with the kept factors and the switching elements' update.
    fn solve_in_place(&self, b: &mut Vector<N>) {
        self.factors.solve_in_place(b);
        if self.low_rank.len() > 0 {
            self.low_rank.apply(&self.switching, b);
        }
    }

    /// S = M + gamma h C + beta h^2 K, factorised.
    fn assemble_and_factor(&mut self, h: f64, t_next: f64, t0: f64) -> Result<(), NewmarkError> {
        // Element by element in place, in the order (m + c1 d) + c2 k of `s = M; s += C c1;
        // s += K c2`, so the sums are those of the matrix expressions bit for bit.
        let (c1, c2) = (GAMMA * h, BETA * h * h);
        let m = &*self.matrices;
        let s = &mut self.scratch.effective;
        for (((s, &m), &d), &k) in s
            .iter_mut()
            .zip(m.mass.iter())
            .zip(m.damping.iter())
            .zip(m.stiffness.iter())
        {
            *s = m + d * c1;
            *s += k * c2;
        }
        if self.settings.switching_damping {
            // The switched elements: gamma h (slope now - slope evaluated) J_e^T J_e, over
            // the few DOFs each element's row touches.
            let sw = &*self.switching;
            for e in 0..sw.count {
                let change = self.base[e] - sw.slopes[e];
                if change == 0.0 {
                    continue;
                }
                let row = &sw.rows[e];
                let mut touched = [0usize; N];
                let mut n = 0;
                for (j, &x) in row.iter().enumerate() {
                    if x != 0.0 {
                        touched[n] = j;
                        n += 1;
                    }
                }
                let w = c1 * change;
                for &i in &touched[..n] {
                    let wi = w * row[i];
                    for &j in &touched[..n] {
                        s[(i, j)] += wi * row[j];
                    }
                }
            }
        }
        self.factor_step = f64::NAN;
        self.factors
            .factor(&self.scratch.effective)
            .map_err(|dof| NewmarkError::SingularMatrix {
                time: t_next,
                last_good_time: t0,
                worst_dof: dof,
            })?;
        self.factor_step = h;
        self.stats.factorisations += 1;
        self.low_rank.reset();
        Ok(())
    }
}

/// Corrections in a row below the displacement tolerance after which a step whose residual
/// stagnates above its tolerance is accepted (see `step_to`).
const STAGNATION_CORRECTIONS: usize = 3;

/// How far above the displacement tolerance a stagnating correction may stay and still count
/// as pinned down. In a halved step (h / 8) a residual floor of 5 kN on a wheelset maps to a
/// correction of only 2e-10 m (S ~ M / (beta h^2) = 3e13 N/m): the wagon study stalled there
/// at 5, 10 and 100 m/s with the tolerance at 1e-10 m.
const STAGNATION_FACTOR: f64 = 10.0;

/// Factor on the measured contraction rate in the predicted convergence test: the rate of one
/// step is not that of the next (on the wagon at 40 m/s, grade 4, its 90th percentile is
/// 2.6 times the median).
const PREDICTION_SAFETY: f64 = 2.0;

/// Exponent by which the contraction estimate ages on a step that does not measure it
/// (theta -> theta^0.8, as RADAU5 does): 0.004 reaches 0.5 in 11 unverified steps.
const PREDICTION_AGEING: f64 = 0.8;

/// Smallest contraction rate the bounded convergence test assumes
/// ([`ConvergenceTest::Bounded`]): the true rates of the steps it accepted on the wagon's
/// study cases were at most 0.094 with tread contact alone (similar irregularities) and
/// 0.27 with flange contact (docs/performance.md, session 6), where the measured estimate
/// (aged as in the predicted test) and the rate measured within the step raise it above this
/// bound. A rate measured at the noise
/// floor (a second residual of 1e-5 N after one of 1 N) says nothing about the next step,
/// which is why the predicted test's estimate alone was not enough.
const CONTRACTION_BOUND: f64 = 0.1;

/// A switching element's slope has switched when it has changed by more than this fraction of
/// the larger of its two values (a friction element's 0 <-> F_b / band, a damper's knee:
/// 4000 -> 1000 N s/m on the primary vertical)...
const SWITCHING_CHANGE: f64 = 0.25;

/// ... and by more than this, N s/m or N m s/rad: gamma h x 100 = 5e-3 kg at h = 1e-4 s, nothing
/// against the 500-20000 kg of the wagon's bodies.
const SWITCHING_FLOOR: f64 = 100.0;

/// Smallest contraction estimate kept (a linear system's exact Newton has rate 0, which would
/// never age).
const CONTRACTION_FLOOR: f64 = 1e-6;

/// A residual that keeps at least this fraction of the previous one is not falling.
const STAGNATION_RATIO: f64 = 0.9;

/// "NEWMARK3" in ASCII: marks a serialised state (2: with the contraction estimate, 3: with
/// the switching damping elements).
const STATE_MAGIC: u64 = u64::from_le_bytes(*b"NEWMARK3");

/// The i-th little-endian 8-byte word of `data` (caller checks the length).
fn le_word(data: &[u8], i: usize) -> u64 {
    let mut bytes = [0u8; 8];
    bytes.copy_from_slice(&data[8 * i..8 * i + 8]);
    u64::from_le_bytes(bytes)
}

fn first_non_finite<const N: usize>(x: &Vector<N>) -> Option<usize> {
    x.iter().position(|value| !value.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::suspension::{approximate_coulomb, approximate_coulomb_interval};
    use std::f64::consts::PI;

    /// m q'' + c q' + k q = 0, exact matrices.
    struct Oscillator {
        m: f64,
        c: f64,
        k: f64,
    }
    impl SecondOrderSystem<1> for Oscillator {
        fn residual(
            &mut self,
            _t: f64,
            q: &Vector<1>,
            v: &Vector<1>,
            a: &Vector<1>,
            r: &mut Vector<1>,
        ) {
            r[0] = self.m * a[0] + self.c * v[0] + self.k * q[0];
        }
        fn iteration_matrices(
            &mut self,
            _t: f64,
            _q: &Vector<1>,
            _v: &Vector<1>,
            _a: &Vector<1>,
            out: &mut IterationMatrices<1>,
        ) {
            let IterationMatrices {
                mass: m,
                damping: c,
                stiffness: k,
            } = out;
            m[0] = self.m;
            c[0] = self.c;
            k[0] = self.k;
        }
    }

    fn settings(step: f64) -> NewmarkSettings {
        NewmarkSettings {
            step,
            residual_tolerance: 1e-10,
            displacement_tolerance: 1e-14,
            ..Default::default()
        }
    }

    #[test]
    fn undamped_oscillator_is_an_exact_rotation_by_the_trapezoidal_angle() {
        // Closed form of the average-acceleration method on m q'' + k q = 0: (w q, v) rotates by
        // alpha = 2 atan(w h / 2) per step (Cayley transform of a skew matrix), so the energy is
        // exact and the period is T_h = 2 pi h / alpha (Hughes, The Finite Element Method, ch. 9: period error of the trapezoidal rule).
        let (m, k) = (2.0, 2.0 * (2.0 * PI).powi(2)); // 1 Hz
        let w = (k / m).sqrt();
        let h = 0.02;
        let mut sys = Oscillator { m, c: 0.0, k };
        let (q0, v0) = (0.01, 0.03);
        let mut nm = Newmark::new(
            settings(h),
            &mut sys,
            0.0,
            &Vector::<1>::new(q0),
            &Vector::<1>::new(v0),
        )
        .unwrap();
        let energy = |q: f64, v: f64| 0.5 * m * v * v + 0.5 * k * q * q;
        let e0 = energy(q0, v0);
        let alpha = 2.0 * (w * h / 2.0).atan();
        let mut crossings = Vec::new();
        let mut q_prev = q0;
        for n in 1..=2000 {
            nm.advance_to(&mut sys, n as f64 * h).unwrap();
            let (q, v) = (nm.q()[0], nm.v()[0]);
            let phase = n as f64 * alpha;
            let q_exact = (w * q0 * phase.cos() + v0 * phase.sin()) / w;
            assert!(
                (q - q_exact).abs() < 1e-12,
                "n {n}: q {q} closed form {q_exact}"
            );
            assert!((energy(q, v) - e0).abs() < 1e-12 * e0);
            if q_prev < 0.0 && q >= 0.0 {
                // linear interpolation of the upward zero crossing
                crossings.push(nm.time() - h * q / (q - q_prev));
            }
            q_prev = q;
        }
        let measured =
            (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
        let predicted = 2.0 * PI * h / alpha;
        // elongation (T_h - T) / T = (w h)^2 / 12 to leading order: here 0.13 %
        assert!(
            (measured / predicted - 1.0).abs() < 1e-4,
            "period {measured} vs {predicted}"
        );
        // next term of x / atan(x), x = w h / 2: 4 x^4 / 45 = 1.4e-6
        assert!((predicted - 1.0 - (w * h).powi(2) / 12.0).abs() < 1e-5);
    }

    fn damped_error(h: f64) -> f64 {
        // Analytic free response of the damped oscillator (any vibrations text, e.g. Rao 2.6):
        // q = e^(-z w t) (q0 cos wd t + (v0 + z w q0)/wd sin wd t), wd = w sqrt(1 - z^2).
        let (m, w, z) = (1.0, 2.0 * PI * 1.5, 0.05);
        let mut sys = Oscillator {
            m,
            c: 2.0 * z * w * m,
            k: w * w * m,
        };
        let (q0, v0) = (0.02, -0.1);
        let mut nm = Newmark::new(
            settings(h),
            &mut sys,
            0.0,
            &Vector::<1>::new(q0),
            &Vector::<1>::new(v0),
        )
        .unwrap();
        let wd = w * (1.0 - z * z).sqrt();
        let mut worst: f64 = 0.0;
        let n = (2.0 / h).round() as usize;
        for i in 1..=n {
            let t = i as f64 * h;
            nm.advance_to(&mut sys, t).unwrap();
            let exact = (-z * w * t).exp()
                * (q0 * (wd * t).cos() + (v0 + z * w * q0) / wd * (wd * t).sin());
            worst = worst.max((nm.q()[0] - exact).abs());
        }
        worst
    }

    #[test]
    fn damped_oscillator_matches_the_analytic_solution_with_second_order_convergence() {
        let e = [damped_error(4e-3), damped_error(2e-3), damped_error(1e-3)];
        // global error ~ (w h)^2/12 * w t * amplitude: with w h = 0.009 about 1e-6 m of 0.02 m
        assert!(e[2] < 2e-6, "error at h = 1e-3: {}", e[2]);
        for pair in e.windows(2) {
            let order = (pair[0] / pair[1]).log2();
            assert!(
                (order - 2.0).abs() < 0.1,
                "observed order {order} from {pair:?}"
            );
        }
    }

    /// Two masses, cubic-hardening springs, no damping: conservative with energy
    /// E = sum m v^2/2 + k q1^2/2 + k3 q1^4/4 + k (q2 - q1)^2/2 + k3 (q2 - q1)^4/4.
    struct Duffing2 {
        m: [f64; 2],
        k: f64,
        k3: f64,
    }
    impl Duffing2 {
        fn spring(&self, d: f64) -> (f64, f64) {
            (
                self.k * d + self.k3 * d * d * d,
                self.k + 3.0 * self.k3 * d * d,
            )
        }
        fn energy(&self, q: &Vector<2>, v: &Vector<2>) -> f64 {
            let pot = |d: f64| 0.5 * self.k * d * d + 0.25 * self.k3 * d.powi(4);
            0.5 * self.m[0] * v[0] * v[0]
                + 0.5 * self.m[1] * v[1] * v[1]
                + pot(q[0])
                + pot(q[1] - q[0])
        }
    }
    impl SecondOrderSystem<2> for Duffing2 {
        fn residual(
            &mut self,
            _t: f64,
            q: &Vector<2>,
            _v: &Vector<2>,
            a: &Vector<2>,
            r: &mut Vector<2>,
        ) {
            let (f1, _) = self.spring(q[0]);
            let (f2, _) = self.spring(q[1] - q[0]);
            r[0] = self.m[0] * a[0] + f1 - f2;
            r[1] = self.m[1] * a[1] + f2;
        }
        fn iteration_matrices(
            &mut self,
            _t: f64,
            q: &Vector<2>,
            _v: &Vector<2>,
            _a: &Vector<2>,
            out: &mut IterationMatrices<2>,
        ) {
            let IterationMatrices {
                mass: m,
                damping: c,
                stiffness: k,
            } = out;
            let (_, k1) = self.spring(q[0]);
            let (_, k2) = self.spring(q[1] - q[0]);
            *m = Matrix::<2>::new(self.m[0], 0.0, 0.0, self.m[1]);
            *c = Matrix::<2>::zeros();
            *k = Matrix::<2>::new(k1 + k2, -k2, -k2, k2);
        }
    }

    #[test]
    fn nonlinear_conservative_system_keeps_its_energy_over_ten_seconds() {
        // The trapezoidal rule is conjugate-symplectic: on a conservative system its energy error
        // stays bounded, O((w h)^2) times the nonlinear share, with no secular drift. Cubic force
        // about equal to the linear one at the start (k3 q^2 = k at q = 0.1 m).
        let mut sys = Duffing2 {
            m: [1.0, 2.0],
            k: 400.0,
            k3: 40_000.0,
        };
        let q0 = Vector::<2>::new(0.1, -0.05);
        let v0 = Vector::<2>::new(0.0, 1.0);
        let e0 = sys.energy(&q0, &v0);
        let mut nm = Newmark::new(settings(1e-4), &mut sys, 0.0, &q0, &v0).unwrap();
        // Drift = least-squares trend of the relative energy error over the 10 s, times 10 s;
        // the bounded O(h^2) oscillation about it is checked separately.
        let mut worst: f64 = 0.0;
        let (mut sum_t, mut sum_e, mut sum_tt, mut sum_te) = (0.0, 0.0, 0.0, 0.0);
        for i in 1..=1000 {
            let t = i as f64 * 0.01;
            nm.advance_to(&mut sys, t).unwrap();
            let e = (sys.energy(nm.q(), nm.v()) - e0) / e0;
            worst = worst.max(e.abs());
            sum_t += t;
            sum_e += e;
            sum_tt += t * t;
            sum_te += t * e;
        }
        let n = 1000.0;
        let drift = 10.0 * ((n * sum_te - sum_t * sum_e) / (n * sum_tt - sum_t * sum_t)).abs();
        println!("Duffing energy: drift {drift:.2e}, largest excursion {worst:.2e} (relative)");
        assert_eq!(nm.time(), 10.0);
        assert!(drift < 1e-6, "relative energy drift {drift:e}");
        // leading term (w h)^2 / 12 with w = 40 rad/s at the start: 1.3e-6 times O(1)
        assert!(worst < 2e-5, "relative energy excursion {worst:e}");
        // modified Newton converges here in at most refresh_after + 1 corrections
        assert!(
            nm.statistics().max_step_iterations <= 4,
            "{:?}",
            nm.statistics()
        );
    }

    /// A mass dropped on a Hertzian (N = K d^1.5) contact: the wheel-on-rail law of paper
    /// eq. 6 without damping, K of a wheel on a rail (1e10 N/m^1.5, 1 t mass).
    struct HertzDrop {
        m: f64,
        k_h: f64,
        g: f64,
    }
    impl HertzDrop {
        fn contact(&self, q: f64) -> (f64, f64) {
            let d = (-q).max(0.0);
            (self.k_h * d.powf(1.5), 1.5 * self.k_h * d.sqrt())
        }
    }
    impl SecondOrderSystem<1> for HertzDrop {
        fn residual(
            &mut self,
            _t: f64,
            q: &Vector<1>,
            _v: &Vector<1>,
            a: &Vector<1>,
            r: &mut Vector<1>,
        ) {
            r[0] = self.m * a[0] + self.m * self.g - self.contact(q[0]).0;
        }
        fn iteration_matrices(
            &mut self,
            _t: f64,
            q: &Vector<1>,
            _v: &Vector<1>,
            _a: &Vector<1>,
            out: &mut IterationMatrices<1>,
        ) {
            let IterationMatrices {
                mass: m,
                damping: c,
                stiffness: k,
            } = out;
            m[0] = self.m;
            c[0] = 0.0;
            k[0] = -self.contact(q[0]).1;
        }
    }

    #[test]
    fn stiff_hertz_contact_converges_in_a_few_iterations() {
        let mut sys = HertzDrop {
            m: 1000.0,
            k_h: 1e10,
            g: 9.81,
        };
        let q0 = Vector::<1>::new(1e-4); // 0.1 mm above the rail: impact at 0.044 m/s
        for jacobian in [JacobianUpdate::Full, JacobianUpdate::Modified] {
            let s = NewmarkSettings {
                jacobian,
                ..Default::default()
            };
            let mut nm = Newmark::new(s, &mut sys, 0.0, &q0, &Vector::<1>::zeros()).unwrap();
            nm.advance_to(&mut sys, 0.2).unwrap();
            let st = *nm.statistics();
            let mean = st.iterations as f64 / st.steps as f64;
            println!("Hertz drop, {jacobian:?} Newton: {mean:.2} corrections per step, max {}, {} factorisations in {} steps",
                st.max_step_iterations, st.factorisations, st.steps);
            assert!(
                st.max_step_iterations <= 6 && mean <= 3.0,
                "{jacobian:?}: {st:?}, mean {mean}"
            );
            // undamped: the bounce is conservative, energy m g q + m v^2/2 + 0.4 K d^2.5 kept to 1e-4
            let d = (-nm.q()[0]).max(0.0);
            let e = sys.m * sys.g * nm.q()[0]
                + 0.5 * sys.m * nm.v()[0].powi(2)
                + 0.4 * sys.k_h * d.powf(2.5);
            let e0 = sys.m * sys.g * q0[0];
            assert!(
                (e - e0).abs() < 1e-4 * e0,
                "{jacobian:?}: energy {e} vs {e0}"
            );
        }
    }

    /// DOF 0 a plain oscillator; DOF 1 at rest at q1 = 0 until t = 0.050001 s, when a force
    /// F0 sign(q1) (Rust: sign(0) = +1) switches on. The step equation
    /// a = -F0 sign(beta h^2 a) then has no solution: a = -F0 gives q1 < 0, a = +F0 gives q1 > 0.
    struct SignForce;
    impl SecondOrderSystem<2> for SignForce {
        fn residual(
            &mut self,
            t: f64,
            q: &Vector<2>,
            _v: &Vector<2>,
            a: &Vector<2>,
            r: &mut Vector<2>,
        ) {
            r[0] = a[0] + q[0];
            r[1] = a[1]
                + if t > 0.050001 {
                    100.0 * q[1].signum()
                } else {
                    0.0
                };
        }
        fn iteration_matrices(
            &mut self,
            _t: f64,
            _q: &Vector<2>,
            _v: &Vector<2>,
            _a: &Vector<2>,
            out: &mut IterationMatrices<2>,
        ) {
            let IterationMatrices {
                mass: m,
                damping: c,
                stiffness: k,
            } = out;
            *m = Matrix::<2>::identity();
            *c = Matrix::<2>::zeros();
            *k = Matrix::<2>::new(1.0, 0.0, 0.0, 0.0);
        }
    }

    #[test]
    fn non_convergence_is_reported_and_the_state_kept() {
        let mut sys = SignForce;
        let q0 = Vector::<2>::new(0.1, 0.0);
        let mut nm =
            Newmark::new(settings(1e-3), &mut sys, 0.0, &q0, &Vector::<2>::zeros()).unwrap();
        let err = nm.advance_to(&mut sys, 1.0).unwrap_err();
        match err {
            NewmarkError::NotConverged {
                time,
                last_good_time,
                iterations,
                worst_dof,
                residual,
                ..
            } => {
                // the 51st step (to t = 0.051 s) is the first with the force on; it is retried
                // as halves down to h / 8 (max_halvings = 3), which fail the same way
                assert!((last_good_time - 0.05).abs() < 1e-9, "{err}");
                assert_eq!(nm.time(), last_good_time);
                assert!((time - last_good_time - 1e-3 / 8.0).abs() < 1e-12, "{err}");
                assert_eq!(nm.statistics().halvings, 3);
                assert_eq!(iterations, nm.settings().max_iterations);
                assert_eq!(worst_dof, 1);
                // the iterate flips between a = +-F0: |r| = 2 F0
                assert!((residual.abs() - 200.0).abs() < 1e-6, "{err}");
                assert!(nm.q().iter().all(|x| x.is_finite()));
            }
            other => panic!("expected NotConverged, got {other}"),
        }
        assert!(err.to_string().contains("DOF 1"));
    }

    #[test]
    fn a_step_that_fails_is_retried_in_halves_and_the_run_goes_on() {
        // The Duffing pair at a 20 ms step (w h up to 0.8), full Newton with only 4 corrections
        // allowed: some full steps cannot converge, their halves can (the predictor error falls
        // as h^2). Without halving the same run fails.
        let mut sys = Duffing2 {
            m: [1.0, 2.0],
            k: 400.0,
            k3: 40_000.0,
        };
        let q0 = Vector::<2>::new(0.1, -0.05);
        let v0 = Vector::<2>::new(0.0, 1.0);
        let strict = NewmarkSettings {
            max_iterations: 4,
            max_halvings: 0,
            jacobian: JacobianUpdate::Full,
            ..settings(0.02)
        };
        let mut nm = Newmark::new(strict, &mut sys, 0.0, &q0, &v0).unwrap();
        assert!(matches!(
            nm.advance_to(&mut sys, 2.0),
            Err(NewmarkError::NotConverged { .. })
        ));
        let halving = NewmarkSettings {
            max_halvings: 3,
            ..strict
        };
        let mut nm = Newmark::new(halving, &mut sys, 0.0, &q0, &v0).unwrap();
        nm.advance_to(&mut sys, 2.0).unwrap();
        assert_eq!(nm.time(), 2.0);
        let st = *nm.statistics();
        println!("halving rescue: {st:?}");
        assert!(st.halvings > 0 && st.halvings < st.steps / 2, "{st:?}");
    }

    struct Blows;
    impl SecondOrderSystem<3> for Blows {
        fn residual(
            &mut self,
            t: f64,
            q: &Vector<3>,
            _v: &Vector<3>,
            a: &Vector<3>,
            r: &mut Vector<3>,
        ) {
            *r = a + q;
            if t > 0.05 {
                r[2] = f64::NAN;
            }
        }
        fn iteration_matrices(
            &mut self,
            t: f64,
            q: &Vector<3>,
            v: &Vector<3>,
            a: &Vector<3>,
            out: &mut IterationMatrices<3>,
        ) {
            finite_difference_matrices(self, t, q, v, a, out);
        }
    }

    #[test]
    fn non_finite_residual_is_reported_with_its_dof() {
        let mut sys = Blows;
        let q0 = Vector::<3>::new(0.1, 0.2, 0.3);
        let mut nm =
            Newmark::new(settings(1e-2), &mut sys, 0.0, &q0, &Vector::<3>::zeros()).unwrap();
        let err = nm.advance_to(&mut sys, 1.0).unwrap_err();
        assert!(
            matches!(err, NewmarkError::NonFinite { worst_dof: 2, time, last_good_time, .. }
                if last_good_time == nm.time() && time > 0.05 && last_good_time <= 0.05 + 1e-12),
            "{err}"
        );
    }

    #[test]
    fn communication_points_that_are_not_multiples_of_the_step_are_hit_exactly() {
        // Trapezoidal rotation is exact for any step sequence: the phase is the sum over the steps
        // actually taken of 2 atan(w h_k / 2), which this test recomputes independently.
        let (m, k) = (1.0, (2.0 * PI * 3.0).powi(2));
        let w = (k / m).sqrt();
        let h = 1e-3;
        let mut sys = Oscillator { m, c: 0.0, k };
        let q0 = 0.01;
        let mut nm = Newmark::new(
            settings(h),
            &mut sys,
            0.0,
            &Vector::<1>::new(q0),
            &Vector::<1>::zeros(),
        )
        .unwrap();
        let mut t = 0.0;
        let mut phase = 0.0;
        let mut steps = 0;
        for i in 0..500 {
            let comm = [0.00037, 0.0021, 0.001, 0.00999][i % 4];
            let t_end = t + comm;
            nm.advance_to(&mut sys, t_end).unwrap();
            assert_eq!(nm.time(), t_end, "communication point missed");
            // full steps of h, then one shortened step that ends on t_end
            let full_steps = (comm / h - 1e-9).ceil() - 1.0;
            let last = comm - full_steps * h;
            phase += full_steps * 2.0 * (w * h / 2.0).atan() + 2.0 * (w * last / 2.0).atan();
            steps += full_steps as u64 + 1;
            t = t_end;
            assert!((nm.q()[0] - q0 * phase.cos()).abs() < 1e-12);
        }
        assert_eq!(nm.statistics().steps, steps);
        assert!(nm.advance_to(&mut sys, t - 1.0).is_err());
        assert!(nm.advance_to(&mut sys, f64::NAN).is_err());
    }

    #[test]
    fn modified_newton_reuses_its_factors_and_cloned_state_replays_exactly() {
        let mut sys = Duffing2 {
            m: [1.0, 2.0],
            k: 400.0,
            k3: 40_000.0,
        };
        let q0 = Vector::<2>::new(0.05, 0.0);
        let mut nm = Newmark::new(
            NewmarkSettings::default(),
            &mut sys,
            0.0,
            &q0,
            &Vector::<2>::zeros(),
        )
        .unwrap();
        nm.advance_to(&mut sys, 0.5).unwrap();
        let st = *nm.statistics();
        assert!(st.factorisations * 10 < st.steps, "{st:?}");
        let saved = nm.clone();
        nm.advance_to(&mut sys, 1.0).unwrap();
        let mut replay = saved;
        replay.advance_to(&mut sys, 1.0).unwrap();
        assert_eq!(replay.q(), nm.q());
        assert_eq!(replay.v(), nm.v());
    }

    #[test]
    fn serialised_state_restores_bit_for_bit_and_rejects_misfits() {
        let mut sys = Duffing2 {
            m: [1.0, 2.0],
            k: 400.0,
            k3: 40_000.0,
        };
        let q0 = Vector::<2>::new(0.05, 0.0);
        let mut nm = Newmark::new(
            NewmarkSettings::default(),
            &mut sys,
            0.0,
            &q0,
            &Vector::<2>::zeros(),
        )
        .unwrap();
        nm.advance_to(&mut sys, 0.3337).unwrap();
        let mut bytes = Vec::new();
        nm.write_state(&mut bytes);
        assert_eq!(bytes.len(), Newmark::<2>::state_len());
        nm.advance_to(&mut sys, 1.0).unwrap();
        // a fresh stepper from other initial conditions, then the saved state
        let mut other = Newmark::new(
            NewmarkSettings::default(),
            &mut sys,
            0.0,
            &Vector::<2>::zeros(),
            &Vector::<2>::zeros(),
        )
        .unwrap();
        other.read_state(&bytes).unwrap();
        assert_eq!(other.time(), 0.3337);
        other.advance_to(&mut sys, 1.0).unwrap();
        assert_eq!(other.q(), nm.q());
        assert_eq!(other.v(), nm.v());
        assert_eq!(other.statistics(), nm.statistics());
        // misfits: truncated, another N, garbage pivots; the state is untouched
        let before = other.clone();
        assert!(matches!(
            other.read_state(&bytes[..bytes.len() - 8]),
            Err(NewmarkError::BadState { found_dof: 2, .. })
        ));
        let mut three = Vec::new();
        Newmark::new(
            NewmarkSettings::default(),
            &mut Blows,
            0.0,
            &Vector::<3>::zeros(),
            &Vector::<3>::zeros(),
        )
        .unwrap()
        .write_state(&mut three);
        let err = other.read_state(&three).unwrap_err();
        assert!(
            matches!(
                err,
                NewmarkError::BadState {
                    expected_dof: 2,
                    found_dof: 3,
                    ..
                }
            ),
            "{err}"
        );
        let mut bad = bytes.clone();
        // The first pivot word: header 3, scalars 5, vectors 5 N, matrices 4 N^2 (N = 2).
        let at = 8 * (8 + 5 * 2 + 4 * 4);
        bad[at..at + 8].copy_from_slice(&7u64.to_le_bytes());
        assert!(other.read_state(&bad).is_err());
        assert_eq!(other.q(), before.q());
        assert_eq!(other.time(), before.time());
    }

    /// The Duffing pair from 5 cm over 1 s with `settings`: final displacements and statistics.
    fn duffing_pair_over_one_second(settings: NewmarkSettings) -> (Vector<2>, NewmarkStatistics) {
        let mut sys = Duffing2 {
            m: [1.0, 2.0],
            k: 400.0,
            k3: 40_000.0,
        };
        let q0 = Vector::<2>::new(0.05, 0.0);
        let mut nm = Newmark::new(settings, &mut sys, 0.0, &q0, &Vector::<2>::zeros()).unwrap();
        nm.advance_to(&mut sys, 1.0).unwrap();
        (*nm.q(), *nm.statistics())
    }

    /// A mass m on a spring k1 to a massless node y, held by a spring k2 and a damper c to the
    /// ground (the wagon's wheel on its flexible rail head, in one dimension), with a cubic
    /// spring on the mass so the iteration has work to do. `nested` solves the node's balance
    /// k1 (y - x) + k2 y + c (y - y_n) / h = 0 (backward Euler from its accepted y_n) inside the
    /// residual, a 1-DOF system; otherwise y is the second, algebraic coordinate with that
    /// balance as its row.
    struct SpringNode {
        m: f64,
        k1: f64,
        k2: f64,
        c: f64,
        k3: f64,
        /// The node's accepted y and its time.
        history: (f64, f64),
        /// The node's y at the last residual (nested).
        node: f64,
    }
    impl SpringNode {
        fn new() -> Self {
            SpringNode {
                m: 2.0,
                k1: 4.0e4,
                k2: 1.0e4,
                c: 30.0,
                k3: 4.0e6,
                history: (0.0, f64::NAN),
                node: 0.0,
            }
        }
        fn damper_rate(&self, t: f64) -> f64 {
            let h = t - self.history.1;
            if h > 0.0 {
                self.c / h
            } else {
                0.0
            }
        }
        fn mass_force(&self, x: f64, y: f64, a: f64) -> f64 {
            self.m * a + self.k1 * (x - y) + self.k3 * x * x * x
        }
    }
    impl SecondOrderSystem<1> for SpringNode {
        fn residual(
            &mut self,
            t: f64,
            q: &Vector<1>,
            _v: &Vector<1>,
            a: &Vector<1>,
            r: &mut Vector<1>,
        ) {
            let rate = self.damper_rate(t);
            self.node = (self.k1 * q[0] + rate * self.history.0) / (self.k1 + self.k2 + rate);
            r[0] = self.mass_force(q[0], self.node, a[0]);
        }
        fn iteration_matrices(
            &mut self,
            t: f64,
            q: &Vector<1>,
            v: &Vector<1>,
            a: &Vector<1>,
            out: &mut IterationMatrices<1>,
        ) {
            let mut r0 = Vector::<1>::zeros();
            self.residual(t, q, v, a, &mut r0);
            out.mass[0] = self.m;
            finite_difference_tangents(self, t, q, v, a, &r0, 1.0, out);
        }
        fn step_accepted(&mut self, t: f64, _q: &Vector<1>) {
            self.history = (self.node, t);
        }
    }
    impl SecondOrderSystem<2> for SpringNode {
        fn residual(
            &mut self,
            t: f64,
            q: &Vector<2>,
            _v: &Vector<2>,
            a: &Vector<2>,
            r: &mut Vector<2>,
        ) {
            let rate = self.damper_rate(t);
            r[0] = self.mass_force(q[0], q[1], a[0]);
            r[1] = self.k1 * (q[1] - q[0]) + self.k2 * q[1] + rate * (q[1] - self.history.0);
        }
        fn iteration_matrices(
            &mut self,
            t: f64,
            q: &Vector<2>,
            v: &Vector<2>,
            a: &Vector<2>,
            out: &mut IterationMatrices<2>,
        ) {
            let mut r0 = Vector::<2>::zeros();
            self.residual(t, q, v, a, &mut r0);
            out.mass.fill(0.0);
            out.mass[(0, 0)] = self.m;
            finite_difference_tangents(self, t, q, v, a, &r0, 1.0, out);
        }
        fn step_accepted(&mut self, t: f64, q: &Vector<2>) {
            self.history = (q[1], t);
        }
        fn first_algebraic(&self) -> usize {
            1
        }
    }

    #[test]
    fn an_algebraic_coordinate_gives_the_answer_of_its_balance_solved_in_the_residual() {
        // The same equations solved two ways: the node's balance inside each residual (exactly,
        // in closed form) or as an algebraic row of the iteration. Each accepted step is within
        // the tolerances (1e-10 N, 1e-14 m) of the discrete solution, whose errors the damped
        // system does not grow: over 2000 steps the two agree to 1e-10 m on a 5 mm motion.
        // The node starts at its static equilibrium for x0: y0 = k1 x0 / (k1 + k2).
        let x0 = 0.005;
        let y0 = 4.0e4 * x0 / 5.0e4;
        let run_nested = || {
            let mut sys = SpringNode::new();
            let mut nm = Newmark::new(
                settings(1e-4),
                &mut sys,
                0.0,
                &Vector::<1>::new(x0),
                &Vector::<1>::zeros(),
            )
            .unwrap();
            let mut path = Vec::new();
            for k in 1..=20 {
                nm.advance_to(&mut sys, 0.01 * f64::from(k)).unwrap();
                path.push((nm.q()[0], sys.history.0));
            }
            (path, *nm.statistics())
        };
        let run_algebraic = |convergence: ConvergenceTest| {
            let mut sys = SpringNode::new();
            let s = NewmarkSettings {
                convergence,
                predictor: Predictor::Quadratic,
                ..settings(1e-4)
            };
            let q0 = Vector::<2>::new(x0, y0);
            let mut nm = Newmark::new(s, &mut sys, 0.0, &q0, &Vector::<2>::zeros()).unwrap();
            // The initial acceleration leaves the massless row out: a0 = -(k1 (x0 - y0) + k3 x0^3) / m.
            let a0 = -(4.0e4 * (x0 - y0) + 4.0e6 * x0.powi(3)) / 2.0;
            assert!(
                (nm.a()[0] - a0).abs() <= 1e-9 * a0.abs(),
                "{} {a0}",
                nm.a()[0]
            );
            assert_eq!(nm.a()[1], 0.0);
            let mut path = Vec::new();
            for k in 1..=20 {
                nm.advance_to(&mut sys, 0.01 * f64::from(k)).unwrap();
                path.push((nm.q()[0], nm.q()[1]));
            }
            (path, *nm.statistics())
        };
        let (nested, nested_stats) = run_nested();
        for convergence in [ConvergenceTest::Residual, ConvergenceTest::Bounded] {
            let (algebraic, stats) = run_algebraic(convergence);
            assert_eq!(stats.steps, nested_stats.steps);
            for (k, (n, g)) in nested.iter().zip(&algebraic).enumerate() {
                assert!(
                    (n.0 - g.0).abs() <= 1e-10 && (n.1 - g.1).abs() <= 1e-10,
                    "{convergence:?} at {} s: nested {n:?}, algebraic {g:?}",
                    0.01 * (k + 1) as f64
                );
            }
            // The motion is a decaying oscillation of the series spring, not a rest.
            assert!(algebraic.iter().any(|p| p.0 < -0.001), "{algebraic:?}");
        }
    }

    #[test]
    fn an_algebraic_coordinate_is_extrapolated_along_its_parabola() {
        // After three steps of a coordinate that the system moves as y = t^2 (its row
        // y - t^2 = 0), the predictor lands on the parabola: the first residual of the next
        // step is 0 up to round-off, so each step takes one residual and one correction.
        struct Parabola;
        impl SecondOrderSystem<2> for Parabola {
            fn residual(
                &mut self,
                t: f64,
                q: &Vector<2>,
                _v: &Vector<2>,
                a: &Vector<2>,
                r: &mut Vector<2>,
            ) {
                r[0] = a[0] + q[0];
                r[1] = 1e6 * (q[1] - t * t);
            }
            fn iteration_matrices(
                &mut self,
                _t: f64,
                _q: &Vector<2>,
                _v: &Vector<2>,
                _a: &Vector<2>,
                out: &mut IterationMatrices<2>,
            ) {
                *out = IterationMatrices::default();
                out.mass[(0, 0)] = 1.0;
                out.stiffness[(0, 0)] = 1.0;
                out.stiffness[(1, 1)] = 1e6;
            }
            fn first_algebraic(&self) -> usize {
                1
            }
        }
        let mut sys = Parabola;
        let s = NewmarkSettings {
            residual_tolerance: 1e-9,
            ..settings(0.01)
        };
        let zero = Vector::<2>::zeros();
        let mut nm = Newmark::new(s, &mut sys, 0.0, &zero, &zero).unwrap();
        nm.advance_to(&mut sys, 0.03).unwrap();
        let before = nm.statistics().residual_evaluations;
        nm.advance_to(&mut sys, 0.5).unwrap();
        let after = nm.statistics().residual_evaluations;
        // 47 steps; with the linear extrapolation each first residual would be 1e6 h^2 = 100.
        assert_eq!(after - before, 47, "{:?}", nm.statistics());
        assert!((nm.q()[1] - 0.25).abs() < 1e-12, "{}", nm.q()[1]);
        assert!((nm.v()[1] - 1.0).abs() < 1e-9, "rate {}", nm.v()[1]);
        assert!((nm.a()[1] - 2.0).abs() < 1e-6, "curvature {}", nm.a()[1]);
    }

    /// The fast iteration of the wagon: quadratic predictor, predicted convergence test.
    fn fast() -> NewmarkSettings {
        NewmarkSettings {
            convergence: ConvergenceTest::Predicted,
            predictor: Predictor::Quadratic,
            ..NewmarkSettings::default()
        }
    }

    #[test]
    fn fast_iteration_reaches_the_reference_answer_with_fewer_residuals() {
        // The Duffing pair from 5 cm: both iterations converge to the same discrete solution
        // within their tolerances. Each accepted step is within the 1e-12 m displacement
        // tolerance of it, so over 10^4 steps of a conservative oscillator (no growth of
        // errors, only their sum) the two may differ by at most ~1e-8 m.
        let run = duffing_pair_over_one_second;
        let (q_ref, reference) = run(NewmarkSettings::default());
        let (q_fast, fast) = run(fast());
        assert_eq!(reference.steps, fast.steps);
        let difference = (q_fast - q_ref).amax();
        assert!(
            difference < 1e-8,
            "fast against reference: {difference:e} m"
        );
        assert!(
            fast.residual_evaluations < reference.residual_evaluations,
            "{} residuals against {}",
            fast.residual_evaluations,
            reference.residual_evaluations
        );
    }

    #[test]
    fn fast_iteration_restores_bit_for_bit() {
        // The contraction estimate and the second acceleration back are state: a stepper
        // restored mid-run replays the rest exactly.
        let mut sys = Duffing2 {
            m: [1.0, 2.0],
            k: 400.0,
            k3: 40_000.0,
        };
        let q0 = Vector::<2>::new(0.05, 0.0);
        let mut nm = Newmark::new(fast(), &mut sys, 0.0, &q0, &Vector::<2>::zeros()).unwrap();
        nm.advance_to(&mut sys, 0.3337).unwrap();
        let mut bytes = Vec::new();
        nm.write_state(&mut bytes);
        nm.advance_to(&mut sys, 1.0).unwrap();
        let zero = Vector::<2>::zeros();
        let mut other = Newmark::new(fast(), &mut sys, 0.0, &zero, &zero).unwrap();
        other.read_state(&bytes).unwrap();
        other.advance_to(&mut sys, 1.0).unwrap();
        assert_eq!(other.q(), nm.q());
        assert_eq!(other.v(), nm.v());
        assert_eq!(other.statistics(), nm.statistics());
    }

    /// The wagon's bounded iteration: quadratic predictor, bounded convergence test.
    fn bounded() -> NewmarkSettings {
        NewmarkSettings {
            convergence: ConvergenceTest::Bounded,
            predictor: Predictor::Quadratic,
            ..NewmarkSettings::default()
        }
    }

    #[test]
    fn bounded_iteration_reaches_the_reference_answer_with_fewer_residuals() {
        // As `fast_iteration_reaches_the_reference_answer_with_fewer_residuals`: each step
        // accepted on the bound is within the tolerances of the discrete solution (its
        // contraction rate, measured here, is below CONTRACTION_BOUND), so over 10^4 steps
        // the answers differ by at most ~1e-8 m; the reference test with the same predictor
        // needs more residuals.
        let run = duffing_pair_over_one_second;
        let (q_ref, reference) = run(NewmarkSettings {
            predictor: Predictor::Quadratic,
            ..NewmarkSettings::default()
        });
        let (q_bounded, bounded) = run(bounded());
        assert_eq!(reference.steps, bounded.steps);
        let difference = (q_bounded - q_ref).amax();
        assert!(
            difference < 1e-8,
            "bounded against reference: {difference:e} m"
        );
        assert!(
            bounded.residual_evaluations < reference.residual_evaluations,
            "{} residuals against {}",
            bounded.residual_evaluations,
            reference.residual_evaluations
        );
    }

    /// `Duffing2` with a load scale: the magnitude of its first spring's force at the last
    /// evaluation (through zero twice a period, as a wheel's load through a lift), times
    /// `scale` (0: no load scale).
    struct LoadedDuffing {
        duffing: Duffing2,
        scale: f64,
        load: f64,
    }
    impl SecondOrderSystem<2> for LoadedDuffing {
        fn residual(
            &mut self,
            t: f64,
            q: &Vector<2>,
            v: &Vector<2>,
            a: &Vector<2>,
            r: &mut Vector<2>,
        ) {
            self.load = self.scale * self.duffing.spring(q[0]).0.abs();
            self.duffing.residual(t, q, v, a, r);
        }
        fn iteration_matrices(
            &mut self,
            t: f64,
            q: &Vector<2>,
            v: &Vector<2>,
            a: &Vector<2>,
            out: &mut IterationMatrices<2>,
        ) {
            self.duffing.iteration_matrices(t, q, v, a, out);
        }
        fn load_scale(&self) -> f64 {
            self.load
        }
    }

    fn loaded_duffing_over_one_second(
        settings: NewmarkSettings,
        scale: f64,
    ) -> (Vector<2>, NewmarkStatistics) {
        let mut sys = LoadedDuffing {
            duffing: Duffing2 {
                m: [1.0, 2.0],
                k: 400.0,
                k3: 40_000.0,
            },
            scale,
            load: 0.0,
        };
        let q0 = Vector::<2>::new(0.05, 0.0);
        let mut nm = Newmark::new(settings, &mut sys, 0.0, &q0, &Vector::<2>::zeros()).unwrap();
        nm.advance_to(&mut sys, 1.0).unwrap();
        (*nm.q(), *nm.statistics())
    }

    #[test]
    fn load_scaled_tolerance_is_never_below_the_residual_tolerance() {
        // A load scale of zero (a lifted wheel) leaves the bounded test's tolerance at
        // `residual_tolerance`: the same run bit for bit as without the fraction.
        let scaled = NewmarkSettings {
            predicted_residual_fraction: 1e-3,
            ..bounded()
        };
        let (q_plain, plain) = duffing_pair_over_one_second(bounded());
        let (q_zero, zero) = loaded_duffing_over_one_second(scaled, 0.0);
        assert_eq!(q_zero, q_plain);
        assert_eq!(zero, plain);
    }

    #[test]
    fn load_scaled_tolerance_saves_residuals_and_keeps_the_answer() {
        // The tolerance 1e-3 of the spring force (up to 0.025 N against 1e-6 N) accepts more
        // steps on the bound; each accepted step's unbalanced force is at most that, an
        // acceleration error of 0.025 m/s^2 on the 1 kg mass for one 1e-4 s step (q error
        // ~ beta h^2 x 0.025 = 6e-11 m per step, ~6e-7 m summed over 10^4 steps without any
        // cancellation): the answer stays within 1e-6 m of the reference's.
        let scaled = NewmarkSettings {
            predicted_residual_fraction: 1e-3,
            ..bounded()
        };
        let (q_ref, reference) = duffing_pair_over_one_second(NewmarkSettings {
            predictor: Predictor::Quadratic,
            ..NewmarkSettings::default()
        });
        let (_, plain) = duffing_pair_over_one_second(bounded());
        let (q_scaled, loaded) = loaded_duffing_over_one_second(scaled, 1.0);
        assert_eq!(loaded.steps, reference.steps);
        let difference = (q_scaled - q_ref).amax();
        println!(
            "difference {difference:e} m; residuals {} (scaled), {} (bounded), {} (reference)",
            loaded.residual_evaluations, plain.residual_evaluations, reference.residual_evaluations
        );
        assert!(
            difference < 1e-6,
            "scaled against reference: {difference:e} m"
        );
        assert!(
            loaded.residual_evaluations < plain.residual_evaluations,
            "{} residuals against {}",
            loaded.residual_evaluations,
            plain.residual_evaluations
        );
    }

    /// `HertzDrop` telling the stepper whether its last residual was in contact, and
    /// recording the branch and the residual of every evaluation.
    struct BranchedDrop {
        drop: HertzDrop,
        in_contact: bool,
        branches: Vec<(bool, f64)>,
    }
    impl SecondOrderSystem<1> for BranchedDrop {
        fn residual(
            &mut self,
            t: f64,
            q: &Vector<1>,
            v: &Vector<1>,
            a: &Vector<1>,
            r: &mut Vector<1>,
        ) {
            self.in_contact = q[0] < 0.0;
            self.drop.residual(t, q, v, a, r);
            self.branches.push((self.in_contact, r[0].abs()));
        }
        fn iteration_matrices(
            &mut self,
            t: f64,
            q: &Vector<1>,
            v: &Vector<1>,
            a: &Vector<1>,
            out: &mut IterationMatrices<1>,
        ) {
            self.drop.iteration_matrices(t, q, v, a, out);
            self.in_contact = q[0] < 0.0;
        }
        fn force_law_branch(&self) -> u64 {
            u64::from(self.in_contact)
        }
    }

    #[test]
    fn bounded_iteration_verifies_every_step_that_changes_branch() {
        // A mass dropped from 0.1 mm onto the Hertz contact, bouncing (no damping): on a step
        // whose residuals are not all on the branch of the state before it (the contact
        // closing or opening), the contraction rate of the other branch says nothing, so the
        // step must end on the reference test: its last residual within the tolerance.
        let mut sys = BranchedDrop {
            drop: HertzDrop {
                m: 1000.0,
                k_h: 1e10,
                g: 9.81,
            },
            in_contact: false,
            branches: Vec::new(),
        };
        // The wagon's tolerances (simulation.rs): the first contact steps have residuals
        // of a few N, which the bound alone would accept.
        let settings = NewmarkSettings {
            step: 1e-5,
            residual_tolerance: 1.0,
            displacement_tolerance: 1e-10,
            ..bounded()
        };
        // From 0.3 mm: 0.077 m/s at impact, so the first contact residual (up to
        // K_h (v h)^1.5 = 6.7 N) is often within the bound's reach (10 N at rate 0.1).
        let q0 = Vector::<1>::new(3e-4);
        let mut nm = Newmark::new(settings, &mut sys, 0.0, &q0, &Vector::<1>::zeros()).unwrap();
        let (mut changing, mut on_bound) = (0, 0);
        for k in 1..=20_000 {
            let before = sys.in_contact;
            sys.branches.clear();
            let corrections = nm.step_to(&mut sys, k as f64 * 1e-5).unwrap();
            let last = sys.branches.last().unwrap().1;
            if sys.branches.iter().any(|&(b, _)| b != before) {
                changing += 1;
                assert!(
                    last <= settings.residual_tolerance,
                    "step {k}: {corrections} correction(s), branches {:?}",
                    sys.branches
                );
            } else if last > settings.residual_tolerance {
                on_bound += 1;
            }
        }
        // Impact at 7.8 ms, then a bounce every 15.6 ms: 16 steps close or open the
        // contact in 0.2 s. (Without the branch, `force_law_branch` = 0, step 1729 is
        // accepted on the bound as the contact opens, its residual 3.2 N.)
        assert!(changing >= 10, "{changing} steps changed branch");
        assert!(on_bound > 10, "{on_bound} steps accepted on the bound");
    }

    #[test]
    fn lu_solves_a_dense_system_and_names_a_singular_column() {
        // A = diagonally dominant with a pivot swap forced by a zero (0, 0) entry; x known.
        let a = Matrix::<6>::from_fn(|i, j| {
            if i == j {
                if i == 0 {
                    0.0
                } else {
                    10.0 + i as f64
                }
            } else {
                1.0 / (1.0 + (i + 2 * j) as f64)
            }
        });
        let x = Vector::<6>::from_fn(|i, _| (i as f64 - 2.5) * 0.3);
        let mut b = a * x;
        let mut lu = LuFactors::<6>::default();
        lu.factor(&a).unwrap();
        lu.solve_in_place(&mut b);
        assert!((b - x).amax() < 1e-13, "{:?}", b - x);
        let mut singular = a;
        let row = singular.row(1).into_owned();
        singular.set_row(4, &(row * 2.0));
        assert!(lu.factor(&singular).is_err());
        let mut zero_col = a;
        zero_col.set_column(3, &Vector::<6>::zeros());
        assert_eq!(lu.factor(&zero_col), Err(3));
    }

    #[test]
    fn lu_solves_a_dense_48_dof_system_that_needs_pivoting() {
        // Non-symmetric, dense, small diagonal (pivoting is required): sin/cos pattern entries.
        let a = Matrix::<48>::from_fn(|i, j| {
            ((i * 7 + j * 13) as f64).sin() + if i == j { 1e-3 } else { 0.0 }
        });
        let x = Vector::<48>::from_fn(|i, _| ((i * 3) as f64).cos());
        let mut b = a * x;
        let mut lu = LuFactors::<48>::default();
        lu.factor(&a).unwrap();
        lu.solve_in_place(&mut b);
        // backward-stable solve: error ~ cond(A) eps; and agree with nalgebra's own LU
        let reference = a.clone_owned().lu().solve(&(a * x)).unwrap();
        assert!(
            (b - reference).amax() < 1e-9 && (b - x).amax() < 1e-8,
            "{:e}",
            (b - x).amax()
        );
    }

    /// The column-oriented substitutions, one column at a time (what the blocked
    /// `substitute` must reproduce bit for bit).
    fn column_substitution<const N: usize>(lu: &LuFactors<N>, b: &mut Vector<N>) {
        for k in 0..N {
            b.swap_rows(k, lu.pivot[k]);
        }
        for j in 0..N {
            let bj = b[j];
            if bj != 0.0 {
                for i in j + 1..N {
                    b[i] -= lu.lu[(i, j)] * bj;
                }
            }
        }
        for j in (0..N).rev() {
            b[j] /= lu.lu[(j, j)];
            let bj = b[j];
            if bj != 0.0 {
                for i in 0..j {
                    b[i] -= lu.lu[(i, j)] * bj;
                }
            }
        }
    }

    /// `solve_in_place` against `column_substitution` for right-hand sides with exact zeros
    /// of both signs (the skipped columns) and entries over seven decades.
    fn blocked_solve_is_the_column_solve<const N: usize>() {
        let a = Matrix::<N>::from_fn(|i, j| {
            ((i * 5 + j * 11) as f64).cos() + if i == j { 2e-3 } else { 0.0 }
        });
        let mut lu = LuFactors::<N>::default();
        lu.factor(&a).unwrap();
        for k in 0..6 {
            let b = Vector::<N>::from_fn(|i, _| match (i + k) % (k + 2) {
                0 => 0.0,
                1 if k % 2 == 1 => -0.0,
                _ => ((i * 3 + k) as f64).sin() * 10f64.powi(i as i32 % 7 - 3),
            });
            let (mut blocked, mut column) = (b, b);
            lu.solve_in_place(&mut blocked);
            column_substitution(&lu, &mut column);
            assert_same_bits(&blocked, &column, &format!("N {N}, b {k}"));
        }
    }

    /// Every entry of `a` and `b` the same float to the bit (-0 and 0 differ).
    fn assert_same_bits<const N: usize>(a: &Vector<N>, b: &Vector<N>, what: &str) {
        for i in 0..N {
            assert_eq!(a[i].to_bits(), b[i].to_bits(), "x[{i}], {what}");
        }
    }

    #[test]
    fn lu_solve_in_blocks_is_the_column_oriented_solve_bit_for_bit() {
        // 48: the rigid wagon; 56: with the rail heads; 7 and 50: a last block narrower
        // than four columns.
        blocked_solve_is_the_column_solve::<48>();
        blocked_solve_is_the_column_solve::<56>();
        blocked_solve_is_the_column_solve::<7>();
        blocked_solve_is_the_column_solve::<50>();
    }

    #[test]
    fn lu_solve_is_the_same_bits_on_every_simd_level() {
        // The substitutions through `simd::dispatch` (AVX2 where the CPU has it) against
        // the baseline instance: the same operations in the same order, so the same bits,
        // for a dense factor and one with exact zeros in b (the skipped columns).
        use crate::simd::{tests::with_level, Level};
        let a = Matrix::<48>::from_fn(|i, j| {
            ((i * 5 + j * 11) as f64).cos() + if i == j { 2e-3 } else { 0.0 }
        });
        let mut lu = LuFactors::<48>::default();
        lu.factor(&a).unwrap();
        for k in 0..4 {
            let b = Vector::<48>::from_fn(|i, _| {
                if (i + k) % (k + 2) == 0 {
                    0.0
                } else {
                    ((i * 3 + k) as f64).sin() * 10f64.powi(i as i32 % 7 - 3)
                }
            });
            let (mut dispatched, mut baseline) = (b, b);
            lu.solve_in_place(&mut dispatched);
            with_level(Level::Baseline, || lu.solve_in_place(&mut baseline));
            assert_same_bits(&dispatched, &baseline, &format!("b {k}"));
        }
    }

    #[test]
    fn finite_difference_matrices_match_the_analytic_ones() {
        let mut sys = Duffing2 {
            m: [1.0, 2.0],
            k: 400.0,
            k3: 40_000.0,
        };
        let (q, v, a) = (
            Vector::<2>::new(0.03, -0.02),
            Vector::<2>::new(0.1, 0.2),
            Vector::<2>::new(1.0, -2.0),
        );
        let mut exact = IterationMatrices::<2>::default();
        let mut numeric = IterationMatrices::<2>::default();
        sys.iteration_matrices(0.0, &q, &v, &a, &mut exact);
        finite_difference_matrices(&mut sys, 0.0, &q, &v, &a, &mut numeric);
        let (k1, k2) = (exact.stiffness, numeric.stiffness);
        assert!((exact.mass - numeric.mass).amax() < 1e-9);
        assert!((exact.damping - numeric.damping).amax() < 1e-9);
        assert!((k1 - k2).amax() < 1e-5 * k1.amax(), "{k1} {k2}");
    }

    #[test]
    fn bad_settings_are_rejected_by_name() {
        let mut sys = Oscillator {
            m: 1.0,
            c: 0.0,
            k: 1.0,
        };
        let s = NewmarkSettings {
            step: -1e-4,
            ..Default::default()
        };
        let err = Newmark::new(
            s,
            &mut sys,
            0.0,
            &Vector::<1>::zeros(),
            &Vector::<1>::zeros(),
        )
        .unwrap_err();
        assert_eq!(
            err,
            NewmarkError::InvalidSetting {
                name: "step",
                value: -1e-4
            }
        );
        assert!(err.to_string().contains("step"));
        // The settings of the bounded test's rate: a bound in (0, 1], a memory of finite
        // non-negative half-life.
        for (settings, name, value) in [
            (
                NewmarkSettings {
                    contraction_bound: 0.0,
                    ..Default::default()
                },
                "contraction_bound",
                0.0,
            ),
            (
                NewmarkSettings {
                    recent_rate_half_life: -0.1,
                    ..Default::default()
                },
                "recent_rate_half_life",
                -0.1,
            ),
        ] {
            assert_eq!(
                settings.validate(),
                Err(NewmarkError::InvalidSetting { name, value })
            );
        }
    }

    /// Two masses joined by a spring and an approximate Coulomb friction element (paper
    /// Fig. 5b: slope F_b / band in its band, 0 beyond), the first driven harmonically, so the
    /// element sticks and slips twice a period: a switching damping element with the row
    /// u = (-1, 1) (its rate is v2 - v1).
    struct FrictionPair {
        m: [f64; 2],
        k: f64,
        breakout: f64,
        band: f64,
        drive: f64,
        law: SwitchingLaw,
    }
    impl FrictionPair {
        fn new() -> Self {
            FrictionPair {
                m: [100.0, 150.0],
                k: 1.0e5,
                breakout: 300.0,
                band: 0.005,
                drive: 2000.0,
                law: SwitchingLaw::default(),
            }
        }
        /// Force and slope of the friction element at rate `w` (suspension.rs, paper Fig. 5b).
        fn friction(&self, w: f64) -> (f64, f64) {
            let law = approximate_coulomb(w, self.breakout, self.band);
            (law.force, law.slope)
        }
        fn interval(&self, w: f64) -> (f64, f64) {
            approximate_coulomb_interval(w, self.breakout, self.band)
        }
    }
    impl SecondOrderSystem<2> for FrictionPair {
        fn residual(
            &mut self,
            t: f64,
            q: &Vector<2>,
            v: &Vector<2>,
            a: &Vector<2>,
            r: &mut Vector<2>,
        ) {
            let w = v[1] - v[0];
            let (f, slope) = self.friction(w);
            let (low, high) = self.interval(w);
            self.law = SwitchingLaw {
                slope,
                rate: w,
                low,
                high,
            };
            let spring = self.k * (q[0] - q[1]);
            let drive = self.drive * (2.0 * PI * 2.0 * t).sin();
            r[0] = self.m[0] * a[0] + spring - f - drive;
            r[1] = self.m[1] * a[1] - spring + f;
        }
        fn iteration_matrices(
            &mut self,
            _t: f64,
            _q: &Vector<2>,
            v: &Vector<2>,
            _a: &Vector<2>,
            out: &mut IterationMatrices<2>,
        ) {
            let slope = self.friction(v[1] - v[0]).1;
            out.mass = Matrix::<2>::new(self.m[0], 0.0, 0.0, self.m[1]);
            out.damping = Matrix::<2>::new(slope, -slope, -slope, slope);
            out.stiffness = Matrix::<2>::new(self.k, -self.k, -self.k, self.k);
        }
        fn switching_damping(
            &mut self,
            t: f64,
            q: &Vector<2>,
            v: &Vector<2>,
            a: &Vector<2>,
            out: &mut SwitchingDamping<2>,
        ) {
            let mut r = Vector::<2>::zeros();
            self.residual(t, q, v, a, &mut r);
            out.count = 1;
            out.rows[0] = Vector::<2>::new(-1.0, 1.0);
            out.slopes[0] = self.law.slope;
        }
        fn switching_laws(&self, laws: &mut [SwitchingLaw; MAX_SWITCHING]) {
            laws[0] = self.law;
        }
    }

    fn friction_pair_over_two_seconds(settings: NewmarkSettings) -> (Newmark<2>, FrictionPair) {
        let mut sys = FrictionPair::new();
        let zero = Vector::<2>::zeros();
        let mut nm = Newmark::new(settings, &mut sys, 0.0, &zero, &zero).unwrap();
        nm.advance_to(&mut sys, 2.0).unwrap();
        (nm, sys)
    }

    fn friction_settings() -> NewmarkSettings {
        NewmarkSettings {
            step: 1e-3,
            residual_tolerance: 1e-6,
            displacement_tolerance: 1e-12,
            ..NewmarkSettings::default()
        }
    }

    #[test]
    fn switching_damping_keeps_the_answer_and_saves_iterations() {
        // The matrix of the state at rest carries the element's slope in its band,
        // 6e4 N s/m: gamma h x 6e4 = 30 kg against masses of 100-150 kg, so while the pair
        // slips the modified Newton iteration contracts by only ~0.2 per correction and
        // refreshes its matrix. Carrying the slope of each residual (a rank-1 update) makes
        // every iterate on one branch exact after one correction (the system is linear there).
        let reference = friction_pair_over_two_seconds(friction_settings()).0;
        let plain = friction_pair_over_two_seconds(NewmarkSettings {
            convergence: ConvergenceTest::Bounded,
            ..friction_settings()
        })
        .0;
        let switching = friction_pair_over_two_seconds(NewmarkSettings {
            convergence: ConvergenceTest::Bounded,
            switching_damping: true,
            contraction_bound: 0.02,
            ..friction_settings()
        })
        .0;
        let (r, p, s) = (
            reference.statistics(),
            plain.statistics(),
            switching.statistics(),
        );
        // The pair slips: the element switched many times, each a low-rank update.
        assert!(s.switching_updates >= 8, "{s:?}");
        assert!(
            s.residual_evaluations + s.matrix_evaluations * 4
                < p.residual_evaluations + p.matrix_evaluations * 4,
            "switching {s:?}\nplain {p:?}"
        );
        assert!(s.iterations < p.iterations, "switching {s:?}\nplain {p:?}");
        // The same discrete solution: a stick-slip run amplifies a tolerance-sized difference
        // only through the band's slope (6e4 N s/m), so to 1e-9 m of the 1e-2 m motion.
        let error = (switching.q() - reference.q()).amax();
        assert!(error < 1e-9, "error {error:e}, reference {r:?}");
        assert!(reference.q().amax() > 1e-3, "{:?}", reference.q());
    }

    #[test]
    fn switching_damping_state_restores_bit_for_bit() {
        // The slopes the factors carry and those of the update are state: a stepper restored
        // mid-run (after many switches) replays the rest of the run to the bit.
        let settings = NewmarkSettings {
            convergence: ConvergenceTest::Bounded,
            switching_damping: true,
            contraction_bound: 0.02,
            recent_rate_half_life: 0.1,
            ..friction_settings()
        };
        let mut sys = FrictionPair::new();
        let zero = Vector::<2>::zeros();
        let mut nm = Newmark::new(settings, &mut sys, 0.0, &zero, &zero).unwrap();
        nm.advance_to(&mut sys, 0.77).unwrap();
        assert!(nm.statistics().switching_updates > 0);
        let mut blob = Vec::new();
        nm.write_state(&mut blob);
        assert_eq!(blob.len(), Newmark::<2>::state_len());
        let mut restored = Newmark::new(settings, &mut sys, 0.0, &zero, &zero).unwrap();
        restored.read_state(&blob).unwrap();
        // The system's own record (its last law) is restored by its own state in a model;
        // here the one evaluation that sets it is repeated.
        let mut sys2 = FrictionPair::new();
        let mut r = Vector::<2>::zeros();
        let mut sys1 = sys;
        sys1.residual(nm.time(), nm.q(), nm.v(), nm.a(), &mut r);
        sys2.residual(nm.time(), nm.q(), nm.v(), nm.a(), &mut r);
        nm.advance_to(&mut sys1, 1.5).unwrap();
        restored.advance_to(&mut sys2, 1.5).unwrap();
        for (x, y) in nm
            .q()
            .iter()
            .chain(nm.v())
            .zip(restored.q().iter().chain(restored.v()))
        {
            assert_eq!(x.to_bits(), y.to_bits());
        }
    }

    #[test]
    fn a_correction_that_leaves_a_laws_branch_is_not_predicted() {
        // The bounded test predicts the residual after a correction from the contraction rate
        // of one smooth branch: a correction that carries a switching element's rate out of
        // the interval its law saw (here past the band edge at 5 mm/s) must be verified.
        let settings = NewmarkSettings {
            convergence: ConvergenceTest::Bounded,
            switching_damping: true,
            ..friction_settings()
        };
        let mut sys = FrictionPair::new();
        let zero = Vector::<2>::zeros();
        let nm = Newmark::new(settings, &mut sys, 0.0, &zero, &zero).unwrap();
        let mut laws = [SwitchingLaw::default(); MAX_SWITCHING];
        laws[0] = SwitchingLaw {
            slope: 6e4,
            rate: 0.004,
            low: -0.005,
            high: 0.005,
        };
        let hg = GAMMA * 1e-3;
        // A correction da moves the rate by -gamma h u . da = -hg (da2 - da1).
        let within = Vector::<2>::new(0.0, -0.5 / hg * 1e-3);
        let beyond = Vector::<2>::new(0.0, -2.0 / hg * 1e-3);
        assert!(nm.laws_hold(&laws, &within, hg));
        assert!(!nm.laws_hold(&laws, &beyond, hg));
        // An element without edges never stops the prediction.
        laws[0] = SwitchingLaw::default();
        assert!(nm.laws_hold(&laws, &beyond, hg));
    }
}
