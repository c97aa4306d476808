//! The flexible rail's head deflections as the integrator's unknowns (issue 14; `newton_mode` 7 on
//! a rail with `rail_lateral_stiffness` > 0).
//!
//! # Why
//! Under each wheel the flexible rail's head rests laterally on a massless spring k_r and a damper
//! c_r in series with the contact (wagon.rs, `flexible_wheel_contact`). Its deflection y_r solves
//! the rail head's force balance
//! ```text
//!   g(y_r) = k_r y_r + c_r (y_r - y_n) / h + F_y(q, y_r) = 0
//! ```
//! (the damper by backward Euler from the accepted deflection y_n, F_y the track-y force of the
//! rail on the wheel with the head at y_r). Solving it inside every residual, to 1e-6 N, costs
//! 3.3 contact evaluations per wheel and residual: a flexible-rail step cost 2.7 rigid ones
//! (docs/performance.md, session 10). Here the eight deflections join the wagon's 48 coordinates
//! and their eight balances g = 0 the residual, so the Newton iteration solves them with the
//! wagon: one contact evaluation per wheel and residual, the coupling between a wheelset's motion
//! and its rails' deflections in the iteration matrix.
//!
//! # The same equations
//! The rows are the deflection solve's own g (`Wagon::rail_head_residual`), so the converged step
//! solves the same equations; only the tolerance on the rail rows changes, from 1e-6 N inside each
//! residual to the integrator's residual tolerance on the step's answer (the tolerance every
//! other force balance of the wagon has). The deflections are massless, algebraic coordinates
//! for the integrator (`SecondOrderSystem::first_algebraic`): the damper integrates their rate
//! itself, and the integrator extrapolates them linearly from the last step.

use crate::model::newmark::{
    finite_difference_tangents, IterationMatrices, Newmark, NewmarkError, NewmarkSettings,
    SecondOrderSystem, SwitchingDamping, SwitchingLaw, Vector, MAX_SWITCHING,
};
use crate::model::wagon::{DofMatrix, Dofs, Wagon, WagonError, N_DOF, N_WHEELSETS};

/// The wagon's 48 coordinates and the eight rail head deflections.
pub const N_RAIL_HEAD_DOF: usize = N_DOF + 2 * N_WHEELSETS;
/// A vector of the 56 coordinates of the wagon with its rail heads.
pub type RailHeadDofs = Vector<N_RAIL_HEAD_DOF>;

/// The unit of the rail head coordinates in the 56-vector, m. The integrator's displacement
/// tolerance (1e-10 in every coordinate's unit, set for the wagon by the stiff Hertz contact,
/// where 1e-10 m is about 0.1 N) would ask the rail heads for 1e-10 m, where their spring and
/// damper (k_r + c_r / h = 8.3e8 N/m at 3e7 N/m and h = 1e-4 s) carry 0.08 N, far inside the
/// 1 N residual tolerance of their force balance, and a second residual in most steps. In units
/// of 1e-8 m... of this unit the tolerance is `RAIL_HEAD_UNIT` x 1e-10 m, about the residual
/// tolerance's force.
pub const RAIL_HEAD_UNIT: f64 = 10.0;

/// Offset of wheel (`wheelset`, `side`)'s rail head deflection in the 56-vector.
pub const fn rail_head_dof(wheelset: usize, side: usize) -> usize {
    N_DOF + 2 * wheelset + side
}

/// The rail head deflections that the 56-vector `q` holds, `[wheelset][side]`, m.
pub fn rail_deflections(q: &RailHeadDofs) -> [[f64; 2]; N_WHEELSETS] {
    core::array::from_fn(|i| core::array::from_fn(|s| RAIL_HEAD_UNIT * q[rail_head_dof(i, s)]))
}

fn head(x: &RailHeadDofs) -> Dofs {
    x.fixed_rows::<N_DOF>(0).into_owned()
}

/// The wagon on its flexible rail with the rail heads as unknowns: the 56-DOF system the
/// Newmark integrator solves. Borrows the wagon for the duration of a step.
pub struct RailHeadWagon<'a> {
    /// The 48-DOF wagon, whose rail heads this system places.
    pub wagon: &'a mut Wagon,
    /// The integrator's step, s: the damper's step at the accepted time itself
    /// ([`Wagon::rail_head_residual`]).
    pub nominal_step: f64,
}

impl SecondOrderSystem<N_RAIL_HEAD_DOF> for RailHeadWagon<'_> {
    fn residual(
        &mut self,
        t: f64,
        q: &RailHeadDofs,
        v: &RailHeadDofs,
        a: &RailHeadDofs,
        r: &mut RailHeadDofs,
    ) {
        self.wagon.set_rail_deflection(Some(rail_deflections(q)));
        let mut rw = Dofs::zeros();
        self.wagon
            .residual(t, &head(q), &head(v), &head(a), &mut rw);
        r.fixed_rows_mut::<N_DOF>(0).copy_from(&rw);
        for i in 0..N_WHEELSETS {
            for s in 0..2 {
                r[rail_head_dof(i, s)] = self.wagon.rail_head_residual(t, i, s, self.nominal_step);
            }
        }
    }

    fn iteration_matrices(
        &mut self,
        t: f64,
        q: &RailHeadDofs,
        v: &RailHeadDofs,
        a: &RailHeadDofs,
        out: &mut IterationMatrices<N_RAIL_HEAD_DOF>,
    ) {
        // The wagon's exact mass matrix; the rail heads have none. Damping and stiffness by
        // forward differences as for the wagon alone.
        let mut m = DofMatrix::zeros();
        self.wagon.mass_matrix(&head(q), &mut m);
        out.mass.fill(0.0);
        out.mass.fixed_view_mut::<N_DOF, N_DOF>(0, 0).copy_from(&m);
        let mut r0 = RailHeadDofs::zeros();
        self.residual(t, q, v, a, &mut r0);
        finite_difference_tangents(self, t, q, v, a, &r0, 1e-2, out);
        // Leave the wagon's scratch describing (t, q, v, a).
        self.residual(t, q, v, a, &mut r0);
    }

    /// The damper's history is the accepted deflections (the last residual's are one
    /// correction before them).
    fn step_accepted(&mut self, t: f64, q: &RailHeadDofs) {
        self.wagon.accept_rail_deflection(t, &rail_deflections(q));
    }

    fn first_algebraic(&self) -> usize {
        N_DOF
    }

    fn force_law_branch(&self) -> u64 {
        self.wagon.force_law_branch()
    }

    fn load_scale(&self) -> f64 {
        self.wagon.load_scale()
    }

    /// The wagon's switching elements; their rates do not involve the rail heads.
    fn switching_damping(
        &mut self,
        t: f64,
        q: &RailHeadDofs,
        v: &RailHeadDofs,
        a: &RailHeadDofs,
        out: &mut SwitchingDamping<N_RAIL_HEAD_DOF>,
    ) {
        let mut own = SwitchingDamping::<N_DOF>::default();
        self.wagon.set_rail_deflection(Some(rail_deflections(q)));
        self.wagon
            .switching_damping(t, &head(q), &head(v), &head(a), &mut own);
        own.embed_into(out);
        // Leave the whole scratch describing (t, q, v, a).
        let mut r = RailHeadDofs::zeros();
        self.residual(t, q, v, a, &mut r);
    }

    fn switching_laws(&self, laws: &mut [SwitchingLaw; MAX_SWITCHING]) {
        self.wagon.switching_laws(laws);
    }
}

/// The 56-DOF integrator of the wagon with its rail heads as unknowns, with the wagon's part of
/// its state kept as 48-vectors for the outputs.
#[derive(Clone, Debug)]
pub struct RailHeadStepper {
    /// Boxed: its 56 x 56 matrices (25 kB each) stay off the stack.
    newmark: Box<Newmark<N_RAIL_HEAD_DOF>>,
    /// Steps taken with the deflection solve (a counter, not state).
    nested_steps: u64,
    q: Dofs,
    v: Dofs,
    a: Dofs,
}

impl RailHeadStepper {
    /// Starts from the wagon's static equilibrium on its flexible rail (the deflection solve's,
    /// [`Wagon::static_equilibrium`]), the rail heads where that equilibrium put them.
    pub fn start(settings: NewmarkSettings, wagon: &mut Wagon) -> Result<Self, RailHeadStartError> {
        wagon.set_rail_deflection(None);
        let (q48, v48, _) = wagon
            .static_equilibrium()
            .map_err(RailHeadStartError::Equilibrium)?;
        let mut q = RailHeadDofs::zeros();
        let mut v = RailHeadDofs::zeros();
        q.fixed_rows_mut::<N_DOF>(0).copy_from(&q48);
        v.fixed_rows_mut::<N_DOF>(0).copy_from(&v48);
        for (i, wheelset) in wagon.wheel_forces().iter().enumerate() {
            for (s, wheel) in wheelset.iter().enumerate() {
                q[rail_head_dof(i, s)] = wheel.rail_y / RAIL_HEAD_UNIT;
            }
        }
        // The damper's history from the equilibrium, as the initial acceleration leaves it for
        // the deflection solve: the matrices evaluated at t = 0 then carry the damper.
        wagon.accept_rail_state(0.0);
        let mut system = RailHeadWagon {
            wagon,
            nominal_step: settings.step,
        };
        let newmark = Box::new(
            Newmark::new(settings, &mut system, 0.0, &q, &v)
                .map_err(RailHeadStartError::Integrator)?,
        );
        let mut stepper = RailHeadStepper {
            newmark,
            nested_steps: 0,
            q: Dofs::zeros(),
            v: Dofs::zeros(),
            a: Dofs::zeros(),
        };
        stepper.refresh();
        stepper.place_rails(system.wagon);
        Ok(stepper)
    }

    fn refresh(&mut self) {
        self.q = head(self.newmark.q());
        self.v = head(self.newmark.v());
        self.a = head(self.newmark.a());
    }

    /// Puts the wagon's rail heads where the accepted state has them, for evaluations of the
    /// wagon outside a step (outputs, inputs applied between steps), with the damper's history
    /// there (a restored state's wheel forces hold the last residual's deflections, one
    /// correction before the accepted ones).
    pub fn place_rails(&self, wagon: &mut Wagon) {
        let deflection = rail_deflections(self.newmark.q());
        wagon.set_rail_deflection(Some(deflection));
        wagon.accept_rail_deflection(self.newmark.time(), &deflection);
    }

    /// The 56-DOF Newmark stepper.
    pub fn newmark(&self) -> &Newmark<N_RAIL_HEAD_DOF> {
        &self.newmark
    }

    /// The wagon's 48 coordinates, velocities and accelerations.
    pub fn q(&self) -> &Dofs {
        &self.q
    }
    pub fn v(&self) -> &Dofs {
        &self.v
    }
    pub fn a(&self) -> &Dofs {
        &self.a
    }

    /// Steps to `target` as [`Newmark::step_with_halving`]; the wagon's rail heads are left at
    /// the accepted state's (also after a failure: the state stays the last accepted one).
    ///
    /// Where the iteration does not converge even in the halved steps (a contact patch that
    /// appears and vanishes between iterates under a stiff rail, k_r = 3e8 N/m at 100 m/s: the
    /// Newton iteration cycles between the two), the step is taken once more with the
    /// deflections solved inside every residual (the bracketing solve, `newton_mode` 6's), from
    /// the last accepted state with its consistent acceleration; the stepper continues from its
    /// end, its predictor history restarted ([`Self::nested_steps`] counts these steps).
    pub fn step_with_halving(
        &mut self,
        wagon: &mut Wagon,
        target: f64,
        depth: u32,
    ) -> Result<(), NewmarkError> {
        let nominal_step = self.newmark.settings().step;
        let mut system = RailHeadWagon {
            wagon,
            nominal_step,
        };
        let mut result = self.newmark.step_with_halving(&mut system, target, depth);
        let wagon = system.wagon;
        if let Err(NewmarkError::NotConverged { .. } | NewmarkError::NonFinite { .. }) = result {
            result = self.nested_step(wagon, target, depth);
        }
        self.refresh();
        self.place_rails(wagon);
        result
    }

    /// The step to `target` with the deflection solve inside the residual, from the last
    /// accepted state (see [`Self::step_with_halving`]); on success the stepper takes its end.
    fn nested_step(
        &mut self,
        wagon: &mut Wagon,
        target: f64,
        depth: u32,
    ) -> Result<(), NewmarkError> {
        let (t0, q, v) = (self.newmark.time(), *self.newmark.q(), *self.newmark.v());
        let before = rail_deflections(&q);
        wagon.set_rail_deflection(None);
        wagon.accept_rail_deflection(t0, &before);
        let settings = *self.newmark.settings();
        let nested = Newmark::<N_DOF>::new(settings, wagon, t0, &head(&q), &head(&v)).and_then(
            |mut nested| {
                nested.step_with_halving(wagon, target, depth)?;
                Ok(nested)
            },
        );
        let nested = match nested {
            Ok(n) => n,
            Err(e) => {
                // The state stays the last accepted one, its rail heads' history with it.
                wagon.accept_rail_deflection(t0, &before);
                return Err(e);
            }
        };
        self.nested_steps += 1;
        let t = nested.time();
        let (mut q1, mut v1) = (RailHeadDofs::zeros(), RailHeadDofs::zeros());
        q1.fixed_rows_mut::<N_DOF>(0).copy_from(nested.q());
        v1.fixed_rows_mut::<N_DOF>(0).copy_from(nested.v());
        for (i, wheelset) in wagon.wheel_forces().iter().enumerate() {
            for (s, wheel) in wheelset.iter().enumerate() {
                let k = rail_head_dof(i, s);
                q1[k] = wheel.rail_y / RAIL_HEAD_UNIT;
                v1[k] = (q1[k] - q[k]) / (t - t0);
            }
        }
        let nominal_step = settings.step;
        let mut system = RailHeadWagon {
            wagon,
            nominal_step,
        };
        self.newmark.set_state(&mut system, t, &q1, &v1)
    }

    /// Steps taken with the deflection solve where the iteration with the rail heads as
    /// unknowns did not converge (see [`Self::step_with_halving`]).
    pub fn nested_steps(&self) -> u64 {
        self.nested_steps
    }

    /// Replaces the wagon's 48 velocities at the present time by `v` (the rail heads' are kept)
    /// and solves for the consistent accelerations; on error the state is unchanged.
    pub fn set_velocities(&mut self, wagon: &mut Wagon, v: &Dofs) -> Result<(), NewmarkError> {
        let (t, q) = (self.newmark.time(), *self.newmark.q());
        let mut full = *self.newmark.v();
        full.fixed_rows_mut::<N_DOF>(0).copy_from(v);
        let nominal_step = self.newmark.settings().step;
        let mut system = RailHeadWagon {
            wagon,
            nominal_step,
        };
        let result = self.newmark.set_state(&mut system, t, &q, &full);
        self.refresh();
        self.place_rails(system.wagon);
        result
    }

    /// Sets the counters to zero.
    pub fn reset_statistics(&mut self) {
        self.newmark.reset_statistics();
    }

    /// Restores a state written by the stepper's `write_state`.
    pub fn read_state(&mut self, data: &[u8]) -> Result<(), NewmarkError> {
        self.newmark.read_state(data)?;
        self.refresh();
        Ok(())
    }
}

/// Why the run with the rail heads as unknowns could not start.
#[derive(Clone, Debug, PartialEq)]
pub enum RailHeadStartError {
    /// The static equilibrium on the flexible rail was not found.
    Equilibrium(WagonError),
    /// The integrator refused its start.
    Integrator(NewmarkError),
}

impl std::fmt::Display for RailHeadStartError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RailHeadStartError::Equilibrium(e) => write!(f, "static equilibrium: {e}"),
            RailHeadStartError::Integrator(e) => write!(f, "initial acceleration: {e}"),
        }
    }
}

impl std::error::Error for RailHeadStartError {}
