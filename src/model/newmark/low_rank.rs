//! The iteration matrix S with the switching damping elements at their slopes of now, as a
//! low-rank update of the factors kept (Sherman-Morrison-Woodbury; Golub & Van Loan, Matrix
//! Computations, sec. 2.1.4):
//!
//! ```text
//!   S = S0 + U W U^T,   W = gamma h diag(slope now - slope in S0),   U = [u_e]
//!   S^-1 b = y - Z C^-1 U^T y,   y = S0^-1 b,   Z = S0^-1 U,   C = W^-1 + U^T Z
//! ```
//!
//! An element's z_e = S0^-1 u_e is one solve with the kept factors, made when the element
//! first switches and kept while the factors are; C is k x k (k the elements switched, at most
//! `MAX_ACTIVE`). Refactorising S instead costs about as much as a whole step of the wagon
//! (220 k instructions at N = 48), and its primary frictions switch every 11 steps or so on
//! grade 4 at 40 m/s (docs/performance.md, session 10).

use super::{LuFactors, SwitchingDamping, Vector, MAX_SWITCHING};

/// Most elements the update carries; beyond, the slopes are folded into new factors.
pub(super) const MAX_ACTIVE: usize = 12;

/// The update of the kept factors by the switched elements (derived data: it is rebuilt from
/// the factors, the rows and the two sets of slopes, so a restored stepper rebuilds it).
#[derive(Clone, Debug)]
pub(super) struct LowRankUpdate<const N: usize> {
    /// z_e = S0^-1 u_e of each element, valid while `solved[e]`.
    solved_rows: [Vector<N>; MAX_SWITCHING],
    solved: [bool; MAX_SWITCHING],
    /// The switched elements (indices into the rows) and how many.
    active: [usize; MAX_ACTIVE],
    count: usize,
    /// C = W^-1 + U^T Z, LU factors with partial pivoting (row-major, k x k), and the pivots.
    capacitance: [[f64; MAX_ACTIVE]; MAX_ACTIVE],
    pivot: [usize; MAX_ACTIVE],
}

impl<const N: usize> Default for LowRankUpdate<N> {
    fn default() -> Self {
        LowRankUpdate {
            solved_rows: [Vector::<N>::zeros(); MAX_SWITCHING],
            solved: [false; MAX_SWITCHING],
            active: [0; MAX_ACTIVE],
            count: 0,
            capacitance: [[0.0; MAX_ACTIVE]; MAX_ACTIVE],
            pivot: [0; MAX_ACTIVE],
        }
    }
}

impl<const N: usize> LowRankUpdate<N> {
    /// The factors changed: nothing solved with them is valid any more.
    pub(super) fn reset(&mut self) {
        self.solved = [false; MAX_SWITCHING];
        self.count = 0;
    }

    /// Number of elements the update carries.
    pub(super) fn len(&self) -> usize {
        self.count
    }

    /// Sets up S = S0 + sum_e w_e u_e u_e^T with w_e = `c1` (carried_e - base_e) over the
    /// elements whose two slopes differ. False (and no update) when more than `MAX_ACTIVE`
    /// differ or C is numerically singular: the caller then makes new factors.
    pub(super) fn prepare(
        &mut self,
        factors: &LuFactors<N>,
        elements: &SwitchingDamping<N>,
        base: &[f64; MAX_SWITCHING],
        carried: &[f64; MAX_SWITCHING],
        c1: f64,
    ) -> bool {
        self.count = 0;
        let mut weight = [0.0; MAX_ACTIVE];
        for e in 0..elements.count {
            let w = c1 * (carried[e] - base[e]);
            if w == 0.0 {
                continue;
            }
            if self.count == MAX_ACTIVE {
                self.count = 0;
                return false;
            }
            if !self.solved[e] {
                let mut z = elements.rows[e];
                factors.solve_in_place(&mut z);
                self.solved_rows[e] = z;
                self.solved[e] = true;
            }
            self.active[self.count] = e;
            weight[self.count] = w;
            self.count += 1;
        }
        let k = self.count;
        // C = W^-1 + U^T Z.
        for (i, &w) in weight[..k].iter().enumerate() {
            let u = &elements.rows[self.active[i]];
            for j in 0..k {
                self.capacitance[i][j] = u.dot(&self.solved_rows[self.active[j]]);
            }
            self.capacitance[i][i] += 1.0 / w;
        }
        let scale = (0..k)
            .flat_map(|i| self.capacitance[i][..k].iter())
            .fold(0.0f64, |m, x| m.max(x.abs()));
        for c in 0..k {
            let p = (c..k)
                .max_by(|&a, &b| {
                    self.capacitance[a][c]
                        .abs()
                        .total_cmp(&self.capacitance[b][c].abs())
                })
                .unwrap_or(c);
            let best = self.capacitance[p][c].abs();
            if !(best.is_finite() && best > 1e-12 * scale) {
                self.count = 0;
                return false;
            }
            self.capacitance.swap(c, p);
            self.pivot[c] = p;
            let inv = 1.0 / self.capacitance[c][c];
            for i in c + 1..k {
                let l = self.capacitance[i][c] * inv;
                self.capacitance[i][c] = l;
                for j in c + 1..k {
                    self.capacitance[i][j] -= l * self.capacitance[c][j];
                }
            }
        }
        true
    }

    /// `y` holds S0^-1 b on entry and S^-1 b on return.
    pub(super) fn apply(&self, elements: &SwitchingDamping<N>, y: &mut Vector<N>) {
        let k = self.count;
        if k == 0 {
            return;
        }
        // c = C^-1 U^T y, forward and back substitution with the row swaps of `prepare`.
        let mut c = [0.0; MAX_ACTIVE];
        for (c, &e) in c.iter_mut().zip(&self.active[..k]) {
            *c = elements.rows[e].dot(y);
        }
        for i in 0..k {
            c.swap(i, self.pivot[i]);
            for j in 0..i {
                c[i] -= self.capacitance[i][j] * c[j];
            }
        }
        for i in (0..k).rev() {
            for j in i + 1..k {
                c[i] -= self.capacitance[i][j] * c[j];
            }
            c[i] /= self.capacitance[i][i];
        }
        for (&c, &e) in c.iter().zip(&self.active[..k]) {
            y.axpy(-c, &self.solved_rows[e], 1.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::newmark::Matrix;

    /// A well-conditioned 6 x 6 matrix, non-symmetric (as the wagon's S is).
    fn base() -> Matrix<6> {
        Matrix::<6>::from_fn(|i, j| {
            if i == j {
                10.0 + i as f64
            } else {
                ((3 * i + 5 * j) % 7) as f64 * 0.3 - 0.9
            }
        })
    }

    #[test]
    fn update_solves_as_the_refactorised_matrix() {
        // Woodbury's identity is exact: S^-1 b by the update equals the solve with the
        // factors of S = S0 + sum_e c1 (carried_e - base_e) u_e u_e^T to round-off.
        let s0 = base();
        let mut factors = LuFactors::<6>::default();
        factors.factor(&s0).unwrap();
        let mut elements = SwitchingDamping::<6> {
            count: 4,
            ..Default::default()
        };
        elements.rows[0] = Vector::<6>::new(1.0, -1.0, 0.0, 0.0, 0.0, 0.0);
        elements.rows[1] = Vector::<6>::new(0.0, 0.0, 0.5, 0.0, -1.0, 0.0);
        elements.rows[2] = Vector::<6>::new(0.0, 0.3, 0.0, 0.0, 0.0, 1.0);
        elements.rows[3] = Vector::<6>::new(0.2, 0.0, 0.0, 1.0, 0.0, 0.0);
        let mut base_slopes = [0.0; MAX_SWITCHING];
        let mut carried = [0.0; MAX_SWITCHING];
        // Element 0 leaves its band (slope falls), 1 enters it, 2 is unchanged, 3 halves.
        base_slopes[..4].copy_from_slice(&[6e4, 0.0, 4e3, 2e3]);
        carried[..4].copy_from_slice(&[0.0, 6e4, 4e3, 1e3]);
        let c1 = 0.5e-4;
        let mut update = LowRankUpdate::<6>::default();
        assert!(update.prepare(&factors, &elements, &base_slopes, &carried, c1));
        assert_eq!(update.len(), 3);
        let mut s = s0;
        for e in 0..4 {
            let u = elements.rows[e];
            s += u * u.transpose() * (c1 * (carried[e] - base_slopes[e]));
        }
        let mut direct = LuFactors::<6>::default();
        direct.factor(&s).unwrap();
        let b = Vector::<6>::new(1.0, -2.0, 3.0, 0.5, -0.25, 4.0);
        let mut x = b;
        direct.solve_in_place(&mut x);
        let mut y = b;
        factors.solve_in_place(&mut y);
        update.apply(&elements, &mut y);
        assert!((x - y).amax() <= 1e-14 * x.amax(), "{x} {y}");
        // Nothing differs: no update, the plain solve.
        assert!(update.prepare(&factors, &elements, &base_slopes, &base_slopes, c1));
        assert_eq!(update.len(), 0);
    }

    #[test]
    fn too_many_switched_elements_ask_for_new_factors() {
        let mut factors = LuFactors::<6>::default();
        factors.factor(&base()).unwrap();
        let mut elements = SwitchingDamping::<6> {
            count: MAX_ACTIVE + 1,
            ..Default::default()
        };
        for e in 0..elements.count {
            elements.rows[e][e % 6] = 1.0;
        }
        let base_slopes = [0.0; MAX_SWITCHING];
        let carried = [1e4; MAX_SWITCHING];
        let mut update = LowRankUpdate::<6>::default();
        assert!(!update.prepare(&factors, &elements, &base_slopes, &carried, 0.5e-4));
        assert_eq!(update.len(), 0);
    }
}
