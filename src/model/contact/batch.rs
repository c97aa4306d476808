//! The contact search's gaps evaluated in batches (issue 14): the same numbers as the
//! per-sample functions, laid out so the compiler can vectorise them.
//!
//! A wheel's contact evaluation spends most of its time in two chains, each repeated
//! 20-40 times per wheel and residual: the vertical gap of the envelope at a wheel sample
//! (the scan of the Hertz search, the node gaps of the strip window) and the strips' loads.
//! Written sample by sample, each chain is a sequence of data-dependent branches around a
//! table lookup (the rail table's bounds and Hermite test, saturating float-to-index
//! conversions, bounds checks), and the compiler keeps every sample scalar. Here the
//! envelope arithmetic runs over blocks of [`LANES`] samples from plain arrays with selects
//! instead of branches (SSE2's two lanes, the baseline of x86_64: no runtime dispatch and
//! no `unsafe`), and the rail lookup reads one packed [`RailCell`] per sample.
//!
//! Every value is computed by the same operations in the same order as
//! `RailTable::height_linear`, `RailTable::height_curvature` and `Frame::envelope`
//! (the cells store products and differences those functions formed from the same table
//! entries), so the results are the same bit for bit: vectorising element-wise arithmetic
//! does not change it, and no sum is reordered.

use super::{Frame, RailTable, WheelRailContact, WheelTable, HERMITE_MAX_SLOPE, NO_RAIL};

/// Samples per block: four SSE2 vectors of two, and few enough that the block's arrays
/// stay in registers or one cache line each.
pub(super) const LANES: usize = 8;

/// One interval [i, i + 1] of the rail table with what its interpolants need.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct RailCell {
    /// Height at node i, m.
    z0: f64,
    /// z(i + 1) - z(i), m (the linear interpolant).
    lin: f64,
    /// The cubic Hermite's coefficients in t (where `hermite`): z0 + t (c1 + t (c2 + t c3)).
    c1: f64,
    c2: f64,
    c3: f64,
    /// Curvature at node i and its difference to node i + 1, 1/m.
    k0: f64,
    dk: f64,
    /// Both node slopes below `HERMITE_MAX_SLOPE`: the cubic applies.
    hermite: bool,
}

/// The tables of the batched evaluation, built once from the wheel and rail tables.
#[derive(Debug, Clone, Default)]
pub(super) struct Lanes {
    /// Axle coordinate of wheel sample i, (tape offset + s0) + i ds, m, and the sample's
    /// radius, dr/ds and whether it may touch, each followed by `LANES` unused samples so
    /// that every block reads whole arrays of `LANES`.
    pub(super) eta: Vec<f64>,
    pub(super) radius: Vec<f64>,
    pub(super) radius_slope: Vec<f64>,
    contactable: Vec<bool>,
    /// Interval i of the rail table (one fewer than its nodes).
    cells: Vec<RailCell>,
    u0: f64,
    inv_du: f64,
    /// Index of the rail table's last node, and that less 1e-9 (`curvature_at`'s clamp).
    last: f64,
    last_k: f64,
    /// Per interval i of the rail table, the largest |slope| of the linear interpolant
    /// (|z(i + 1) - z(i)| / du) over the intervals i - `NEAR_CELLS` ..= i + `NEAR_CELLS`,
    /// 1/1 ([`Lanes::slope_near`]; the strip window's bound, `strips/window.rs`).
    slope_near: Vec<f64>,
}

/// How many rail intervals on each side [`Lanes::slope_near`] covers: a point of the linear
/// rail that moves by at most `NEAR_CELLS` du stays within them.
pub(super) const NEAR_CELLS: usize = 1;

impl Lanes {
    pub(super) fn new(wheel: &WheelTable, rail: &RailTable, tape_offset: f64) -> Lanes {
        let eta0 = tape_offset + wheel.s0;
        let nodes = rail.z.len();
        let mut cells = Vec::with_capacity(nodes.saturating_sub(1));
        for i in 0..nodes.saturating_sub(1) {
            let (z0, z1) = (rail.z[i], rail.z[i + 1]);
            let (m0, m1) = (rail.slope[i], rail.slope[i + 1]);
            let hermite = m0.abs() < HERMITE_MAX_SLOPE && m1.abs() < HERMITE_MAX_SLOPE;
            // As `RailTable::height`: d, and the slopes in units of the node spacing.
            let (c1, c2, c3) = if hermite {
                let d = z1 - z0;
                let (m0, m1) = (m0 * rail.du, m1 * rail.du);
                (m0, 3.0 * d - 2.0 * m0 - m1, m0 + m1 - 2.0 * d)
            } else {
                (0.0, 0.0, 0.0)
            };
            cells.push(RailCell {
                z0,
                lin: z1 - z0,
                c1,
                c2,
                c3,
                k0: rail.curvature[i],
                dk: rail.curvature[i + 1] - rail.curvature[i],
                hermite,
            });
        }
        let last = nodes.saturating_sub(1) as f64;
        let slope: Vec<f64> = cells.iter().map(|c| c.lin.abs() * rail.inv_du).collect();
        let mut slope_near: Vec<f64> = (0..cells.len())
            .map(|i| {
                let (a, b) = (
                    i.saturating_sub(NEAR_CELLS),
                    (i + NEAR_CELLS + 1).min(cells.len()),
                );
                slope[a..b].iter().fold(0.0f64, |m, &x| m.max(x))
            })
            .collect();
        // Outside the table the linear rail is `NO_RAIL`: continuous with the table only if
        // its end nodes are (they are, by the table's padding); else no bound next to them.
        let k = slope_near.len();
        if rail.z.first().is_some_and(|&z| z != NO_RAIL) {
            slope_near[..k.min(NEAR_CELLS + 1)].fill(f64::INFINITY);
        }
        if rail.z.last().is_some_and(|&z| z != NO_RAIL) {
            slope_near[k.saturating_sub(NEAR_CELLS + 1)..].fill(f64::INFINITY);
        }
        let n = wheel.radius.len();
        let padded = |v: &[f64], fill: f64| {
            let mut p = v.to_vec();
            p.resize(n + LANES, fill);
            p
        };
        let mut contactable = wheel.contactable.clone();
        contactable.resize(n + LANES, false);
        Lanes {
            eta: (0..n + LANES).map(|i| eta0 + i as f64 * wheel.ds).collect(),
            radius: padded(&wheel.radius, 1.0),
            radius_slope: padded(&wheel.radius_slope, 0.0),
            contactable,
            cells,
            u0: rail.u0,
            inv_du: rail.inv_du,
            last,
            last_k: last - 1e-9,
            slope_near,
        }
    }

    /// A bound on |d(height_linear)/du| over [u - `NEAR_CELLS` du, u + `NEAR_CELLS` du] (the
    /// linear rail is continuous, `NO_RAIL` outside the table: there the nearest interval's
    /// entry, which covers every interval in reach); +inf for a NaN u or no table.
    #[inline(always)]
    pub(super) fn slope_near(&self, u: f64) -> f64 {
        let x = (u - self.u0) * self.inv_du;
        let n = self.slope_near.len();
        if x.is_nan() || n == 0 {
            return f64::INFINITY;
        }
        let i = x.clamp(0.0, (n - 1) as f64) as usize;
        self.slope_near[i]
    }

    /// The interval holding table coordinate `x` (clamped into the table), its index as a
    /// float, and whether `x` lies inside [0, last) (false for NaN).
    #[inline(always)]
    fn locate(&self, x: f64) -> (&RailCell, f64, bool) {
        let inside = x >= 0.0 && x < self.last;
        // In [0, last): the floor is the same index as `x as usize`; outside, any cell.
        let i = if inside { x as i64 } else { 0 };
        (&self.cells[i as usize], i as f64, inside)
    }

    /// `RailTable::height_linear`, the same bits.
    #[inline(always)]
    fn height_linear(&self, u: f64) -> f64 {
        let x = (u - self.u0) * self.inv_du;
        let (c, i, inside) = self.locate(x);
        let t = x - i;
        let z = c.z0 + t * c.lin;
        if inside {
            z
        } else {
            NO_RAIL
        }
    }

    /// `RailTable::height_curvature`, the same bits: inside the table the index of x and of
    /// `curvature_at`'s clamped x are the same node, only their fractions differ.
    #[inline(always)]
    pub(super) fn height_curvature(&self, u: f64) -> (f64, f64) {
        let x = (u - self.u0) * self.inv_du;
        let inside = x >= 0.0 && x < self.last;
        let xc = x.clamp(0.0, self.last_k);
        // NaN: index 0 and a NaN curvature, as `curvature_at`.
        let i = xc as i64;
        let c = &self.cells[i as usize];
        let fi = i as f64;
        let t = x - fi;
        let tk = xc - fi;
        let cubic = c.z0 + t * (c.c1 + t * (c.c2 + t * c.c3));
        let linear = c.z0 + t * c.lin;
        let z = if !inside {
            NO_RAIL
        } else if c.hermite {
            cubic
        } else {
            linear
        };
        (z, c.k0 + tk * c.dk)
    }
}

/// The `LANES` values of `v` from `from` on (the tables are padded for the last block).
/// Blocks are what the vectorised kernels take: fixed-size arrays, no bounds in the loop.
#[inline(always)]
pub(super) fn block<T>(v: &[T], from: usize) -> &[T; LANES] {
    v[from..from + LANES].try_into().expect("a block of LANES")
}

/// The `N` values of `v` from `from` on, as [`block`] for another length.
#[inline(always)]
pub(super) fn block_of<const N: usize>(v: &[f64], from: usize) -> &[f64; N] {
    v[from..from + N].try_into().expect("a block of N")
}

/// `Frame::envelope`'s (u, z), lane by lane. Called through `simd::dispatch` (out of line:
/// on its own the compiler vectorises it, two lanes per SSE2 or four per AVX2 instruction;
/// inlined into the search it did not).
#[inline(always)]
pub(super) fn envelope_block(
    f: &Frame,
    eta: &[f64; LANES],
    r: &[f64; LANES],
    dr: &[f64; LANES],
) -> ([f64; LANES], [f64; LANES]) {
    let mut u = [0.0f64; LANES];
    let mut z = [0.0f64; LANES];
    for j in 0..LANES {
        let st = (-dr[j] * f.tps).clamp(-0.95, 0.95);
        let ct = (1.0 - st * st).sqrt();
        let up = eta[j] * f.cps + r[j] * st * f.sps;
        let zp = -r[j] * ct;
        u[j] = f.yw + up * f.cf - zp * f.sf;
        z[j] = f.z + up * f.sf + zp * f.cf;
    }
    (u, z)
}

impl WheelRailContact {
    /// The envelope points (u, z) of wheel samples `from .. from + LANES` in frame `f`, and
    /// which of them can touch: what the node gaps below are made of.
    #[inline(always)]
    fn node_envelope(
        &self,
        f: &Frame,
        from: usize,
    ) -> ([f64; LANES], [f64; LANES], &[bool; LANES]) {
        let l = &self.lanes;
        let (eta, r, dr) = (
            block(&l.eta, from),
            block(&l.radius, from),
            block(&l.radius_slope, from),
        );
        let (u, z) = crate::simd::dispatch(
            #[inline(always)]
            || envelope_block(f, eta, r, dr),
        );
        (u, z, block(&l.contactable, from))
    }

    /// The gaps of wheel samples `from .. from + out.len()` (at most `LANES`) as the scan
    /// computes them: envelope over the linear rail, +inf where the wheel cannot touch.
    #[inline(always)]
    pub(super) fn node_gaps(&self, f: &Frame, rail_z: f64, from: usize, out: &mut [f64]) {
        let l = &self.lanes;
        let (u, z, ok) = self.node_envelope(f, from);
        for (j, o) in out.iter_mut().enumerate().take(LANES) {
            let gap = z[j] - l.height_linear(u[j]) - rail_z;
            *o = if ok[j] { gap } else { f64::INFINITY };
        }
    }

    /// [`WheelRailContact::node_gaps`] (the same bits) with, per sample, a bound on the
    /// linear rail's |slope| within `NEAR_CELLS` rail intervals of its envelope point
    /// ([`Lanes::slope_near`] at the same u; the strip window's).
    #[inline(always)]
    pub(super) fn node_gaps_near(
        &self,
        f: &Frame,
        rail_z: f64,
        from: usize,
        out: &mut [f64],
        near: &mut [f64],
    ) {
        let l = &self.lanes;
        let (u, z, ok) = self.node_envelope(f, from);
        for (j, (o, s)) in out.iter_mut().zip(near.iter_mut()).enumerate().take(LANES) {
            let gap = z[j] - l.height_linear(u[j]) - rail_z;
            *o = if ok[j] { gap } else { f64::INFINITY };
            *s = l.slope_near(u[j]);
        }
    }

    /// [`WheelRailContact::node_gaps_near`] over any length, block by block.
    #[inline]
    pub(super) fn node_gaps_near_all(
        &self,
        f: &Frame,
        rail_z: f64,
        from: usize,
        out: &mut [f64],
        near: &mut [f64],
    ) {
        for (k, (o, s)) in out
            .chunks_mut(LANES)
            .zip(near.chunks_mut(LANES))
            .enumerate()
        {
            self.node_gaps_near(f, rail_z, from + k * LANES, o, s);
        }
    }

    /// [`WheelRailContact::node_gaps`] over any length, block by block.
    #[inline]
    pub(super) fn node_gaps_all(&self, f: &Frame, rail_z: f64, from: usize, out: &mut [f64]) {
        for (k, o) in out.chunks_mut(LANES).enumerate() {
            self.node_gaps(f, rail_z, from + k * LANES, o);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::contact::tests::standard;
    use crate::model::contact::WheelsetPose;
    use crate::model::profile::Side;

    #[test]
    fn rail_lookups_are_the_rail_table_bit_for_bit() {
        // The packed cells must give the rail table's own interpolants to the last bit: at
        // points between the nodes, at the nodes, in the last 1e-9 of the table (where
        // `curvature_at` clamps), outside it and at non-finite u.
        let c = standard();
        let (rail, lanes) = (&c.rail, &c.lanes);
        let nodes = rail.z.len();
        let mut us: Vec<f64> = (0..(nodes + 40) * 7)
            .map(|k| rail.u0 - 20.0 * rail.du + k as f64 * rail.du / 7.0 + 1.3e-9)
            .collect();
        us.extend((0..nodes).map(|i| rail.u0 + i as f64 * rail.du));
        let last = (nodes - 1) as f64;
        for x in [
            last - 1e-9,
            last - 5e-10,
            last - 1e-12,
            last,
            last - 1.0,
            0.0,
            -1e-12,
        ] {
            us.push(rail.u0 + x * rail.du);
            us.push(rail.u0 + x / rail.inv_du);
        }
        us.extend([f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300, -1e300]);
        let mut compared = 0;
        for &u in &us {
            let (z, k) = lanes.height_curvature(u);
            let (z_ref, k_ref) = rail.height_curvature(u);
            assert_eq!(z.to_bits(), z_ref.to_bits(), "height at u = {u:e}");
            assert_eq!(k.to_bits(), k_ref.to_bits(), "curvature at u = {u:e}");
            assert_eq!(z_ref.to_bits(), rail.height(u).to_bits(), "u = {u:e}");
            let kc = rail.curvature_at(u);
            assert!(k_ref.to_bits() == kc.to_bits() || (k_ref.is_nan() && kc.is_nan()));
            let (l, l_ref) = (lanes.height_linear(u), rail.height_linear(u));
            assert_eq!(l.to_bits(), l_ref.to_bits(), "linear height at u = {u:e}");
            compared += 1;
        }
        assert!(compared > 7 * nodes);
    }

    #[test]
    fn node_gaps_are_the_scan_gaps_bit_for_bit() {
        // The batched node gaps against the envelope and the linear rail one sample at a
        // time, for every sample of the wheel table (past the reach too) over lateral shift,
        // roll and yaw on both sides.
        let c = standard();
        let w = &c.wheel;
        let n = w.radius.len();
        let mut gaps = vec![0.0; n];
        let mut finite = 0;
        for (k, y) in [-8e-3, -2.1e-3, 0.0, 3.3e-3, 7.9e-3]
            .into_iter()
            .enumerate()
        {
            for yaw in [-0.03, 0.0, 0.011] {
                let pose = WheelsetPose {
                    y,
                    z: 0.457 + 1e-4 * k as f64,
                    roll: 2e-3 * (k as f64 - 2.0),
                    yaw,
                };
                for side in [Side::Left, Side::Right] {
                    let f = Frame::new(side, &pose);
                    for from in [0, 3] {
                        c.node_gaps_all(&f, 1.7e-4, from, &mut gaps[from..]);
                        for (i, got) in gaps.iter().enumerate().skip(from) {
                            let eta = c.tape_offset + w.s0 + i as f64 * w.ds;
                            let (u, z, _) = f.envelope(eta, w.radius[i], w.radius_slope[i]);
                            let g = if w.contactable[i] {
                                z - c.rail.height_linear(u) - 1.7e-4
                            } else {
                                f64::INFINITY
                            };
                            assert_eq!(got.to_bits(), g.to_bits(), "sample {i} {pose:?}");
                            finite += usize::from(g.is_finite());
                        }
                    }
                }
            }
        }
        assert!(finite > 10_000, "{finite}");
    }
}
