//! The wagon's switching damping elements: the suspension laws whose slope dF/dv changes
//! within a few milliseconds, for the Newton iteration's matrix
//! (`newmark::SecondOrderSystem::switching_damping`, docs/performance.md session 10).
//!
//! The approximate Coulomb friction of paper Fig. 5b has the slope F_b / band inside its
//! velocity band and 0 beyond it (300 N / 5 mm/s = 6e4 N s/m on each primary vertical, 15 times
//! its viscous damper; the centre plate's mu N r_eff / band, about 1e6 N m s/rad), and the
//! dampers of Fig. 4b change slope at their knee (the yaw dampers 5e5 -> 2.5e4 N s/m at
//! 0.03 m/s). An iteration matrix evaluated once carries the slopes of that moment; on grade 4
//! at 40 m/s the frictions cross their bands within about 1 ms, and the iteration's contraction
//! rate is then ten times that of a matrix with the right slopes. Each element is a slot here:
//! its rate as the law sees it (the same expression as in the residual) and its slope at the
//! last residual evaluation (written by the residual).

use super::{Dofs, Wagon, CAR_BODY, N_DOF};
use crate::model::newmark::{SecondOrderSystem, SwitchingDamping, MAX_SWITCHING};
use nalgebra::Vector3;

/// First slot of the primary suspension sets: set i's longitudinal, lateral and vertical
/// units are slots 3 i, 3 i + 1, 3 i + 2.
pub(super) const PRIMARY_SLOTS: usize = 0;
/// First slot of the secondary sets (as the primary's).
pub(super) const SECONDARY_SLOTS: usize = PRIMARY_SLOTS + 3 * 8;
/// The two centre plates' friction torques (relative yaw rate, rad/s).
pub(super) const CENTRE_PLATE_SLOTS: usize = SECONDARY_SLOTS + 3 * 4;
/// The four side pads' friction (longitudinal slip, m/s).
pub(super) const SIDE_PAD_SLOTS: usize = CENTRE_PLATE_SLOTS + 2;
/// The four yaw dampers (longitudinal rate, m/s).
pub(super) const YAW_DAMPER_SLOTS: usize = SIDE_PAD_SLOTS + 4;
/// Slots in all.
pub(super) const SWITCHING_ELEMENTS: usize = YAW_DAMPER_SLOTS + 4;

const _: () = assert!(SWITCHING_ELEMENTS <= MAX_SWITCHING);

impl Wagon {
    /// The rate each switching element's law sees at (t, q, v), in slot order (m/s, rad/s).
    /// Leaves the kinematics scratch at (q, v).
    fn switching_rates(&mut self, t: f64, q: &Dofs, v: &Dofs, rates: &mut [f64; MAX_SWITCHING]) {
        self.kinematics(q, v);
        // On a curve the links are evaluated in the car body's frame, as in the residual.
        let own = self
            .alignment
            .is_some()
            .then(|| self.enter_car_body_frame(t));
        for (i, set) in self.primary.iter().enumerate() {
            let rate = self.deflection(&set.link).rate;
            rates[PRIMARY_SLOTS + 3 * i..PRIMARY_SLOTS + 3 * i + 3]
                .copy_from_slice(rate.as_slice());
        }
        for (i, set) in self.secondary.iter().enumerate() {
            let rate = self.deflection(&set.link).rate;
            rates[SECONDARY_SLOTS + 3 * i..SECONDARY_SLOTS + 3 * i + 3]
                .copy_from_slice(rate.as_slice());
        }
        for (k, link) in self.centre_plate.iter().enumerate() {
            let def = self.deflection(link);
            let axis = def.rotation_a * Vector3::z();
            rates[CENTRE_PLATE_SLOTS + k] =
                (self.kin[CAR_BODY].omega - self.kin[link.b.body].omega).dot(&axis);
        }
        for (j, link) in self.side_pads.iter().enumerate() {
            rates[SIDE_PAD_SLOTS + j] = self.deflection(link).rate.x;
        }
        for (j, link) in self.yaw_dampers.iter().enumerate() {
            rates[YAW_DAMPER_SLOTS + j] = self.deflection(link).rate.x;
        }
        if let Some(own) = own {
            self.kin = own;
        }
    }

    /// [`SecondOrderSystem::switching_damping`]: the slopes of the last residual (at (t, q, v,
    /// a) by the trait's contract) and each element's row d rate / d v. The rates are affine
    /// in v (linear, plus the curve's frame rates), so a unit difference is exact up to
    /// round-off.
    pub(super) fn switching_rows(
        &mut self,
        t: f64,
        q: &Dofs,
        v: &Dofs,
        a: &Dofs,
        out: &mut SwitchingDamping<N_DOF>,
    ) {
        for (slope, law) in out.slopes.iter_mut().zip(&self.switching_law) {
            *slope = law.slope;
        }
        let mut base = [0.0; MAX_SWITCHING];
        let mut moved = [0.0; MAX_SWITCHING];
        self.switching_rates(t, q, v, &mut base);
        let mut x = *v;
        for j in 0..N_DOF {
            x[j] = v[j] + 1.0;
            self.switching_rates(t, q, &x, &mut moved);
            x[j] = v[j];
            for e in 0..SWITCHING_ELEMENTS {
                out.rows[e][j] = moved[e] - base[e];
            }
        }
        out.count = SWITCHING_ELEMENTS;
        // Leave the scratch describing (t, q, v, a), as the trait asks.
        let mut r = Dofs::zeros();
        self.residual(t, q, v, a, &mut r);
    }
}
