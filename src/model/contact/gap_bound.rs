//! A bound on how much the node gaps of a held scan can have changed at another pose (issue
//! 14): shared by the strip window (`strips/window.rs`, whose module docs derive it) and the
//! deepest-point search's kept minima (`minima_window.rs`). Both hold the frame and `rail_z`
//! of a full evaluation and the range of the wheel nodes it read; at a new pose every such
//! node's gap has moved by a common part C plus at most E, so a decision taken on the gaps
//! with a margin beyond E keeps its answer.

use super::batch::NEAR_CELLS;
use super::{Frame, WheelRailContact};

/// Round-off allowance per unit of (1 + S), m: about 100x what a gap and a test's sums can
/// differ by through rounding alone, the floats below a few metres (strips/window.rs).
pub(super) const ROUND_OFF: f64 = 1e-12;

/// The pose a held evaluation read its node gaps at, and the nodes' ranges: axle
/// coordinate, radius, largest |dr/ds|.
#[derive(Debug, Clone, Copy)]
pub(super) struct NodeSpread {
    pub(super) frame: Frame,
    pub(super) rail_z: f64,
    eta_lo: f64,
    eta_hi: f64,
    r_min: f64,
    r_max: f64,
    dr_max: f64,
}

impl NodeSpread {
    /// Nothing read yet (the upright frame, zero ranges).
    pub(super) const NONE: NodeSpread = NodeSpread {
        frame: Frame {
            sign: 1.0,
            yw: 0.0,
            z: 0.0,
            sf: 0.0,
            cf: 1.0,
            sps: 0.0,
            cps: 1.0,
            tps: 0.0,
        },
        rail_z: 0.0,
        eta_lo: 0.0,
        eta_hi: 0.0,
        r_min: 0.0,
        r_max: 0.0,
        dr_max: 0.0,
    };

    /// The nodes `n_lo ..= n_hi` read at frame `f` over `rail_z` (none if `n_lo > n_hi`).
    pub(super) fn of(
        c: &WheelRailContact,
        f: Frame,
        rail_z: f64,
        n_lo: usize,
        n_hi: usize,
    ) -> NodeSpread {
        let l = &c.lanes;
        let (eta_lo, eta_hi) = if n_lo <= n_hi {
            (l.eta[n_lo], l.eta[n_hi])
        } else {
            (0.0, 0.0)
        };
        let (mut r_min, mut r_max, mut dr_max) = (f64::INFINITY, 0.0f64, 0.0f64);
        for i in n_lo..=n_hi {
            r_min = r_min.min(l.radius[i]);
            r_max = r_max.max(l.radius[i]);
            dr_max = dr_max.max(l.radius_slope[i].abs());
        }
        if n_lo > n_hi {
            r_min = 0.0;
        }
        NodeSpread {
            frame: f,
            rail_z,
            eta_lo,
            eta_hi,
            r_min,
            r_max,
            dr_max,
        }
    }

    /// Whether the bound may be used: the ranges finite and the pose's floats moderate (the
    /// round-off allowance assumes them below a few metres).
    pub(super) fn usable(&self) -> bool {
        let f = &self.frame;
        let moderate = f.yw.abs() < 1.0 && f.z.abs() < 2.0 && self.rail_z.abs() < 1.0;
        moderate
            && [
                self.eta_lo,
                self.eta_hi,
                self.r_min,
                self.r_max,
                self.dr_max,
            ]
            .iter()
            .all(|x| x.is_finite())
    }

    /// The node gaps' change at frame `f` over `rail_z` against the held one's: its common
    /// part C, the rest's bound E less the rail's term, and the bound B on the envelope
    /// points' lateral motion, so that E = (that + S B) (1 + 1e-9) + `ROUND_OFF` (1 + S)
    /// for a test with slope bound S (strips/window.rs module docs); `None` where B reaches
    /// beyond `NEAR_CELLS` rail intervals. Only for a frame that is [`Self::comparable`].
    /// Whether frame `f` over `rail_z` may be compared with the held one at all: the same side,
    /// and floats that are moderate (the round-off allowance assumes them below a few metres).
    /// (Tested by the callers before [`Self::gap_change`], not inside it: inside, the strip
    /// window's code grew by 5.2 k instructions per bench step, +3.1 %, session 14.)
    #[inline(always)]
    pub(super) fn comparable(&self, f: &Frame, rail_z: f64) -> bool {
        f.sign == self.frame.sign && f.yw.abs() < 1.0 && f.z.abs() < 2.0 && rail_z.abs() < 1.0
    }

    #[inline]
    pub(super) fn gap_change(
        &self,
        c: &WheelRailContact,
        f: &Frame,
        rail_z: f64,
    ) -> Option<[f64; 3]> {
        let o = &self.frame;
        let (dyw, dsf, dcf) = (f.yw - o.yw, f.sf - o.sf, f.cf - o.cf);
        let (dsps, dcps, dtps) = (f.sps - o.sps, f.cps - o.cps, f.tps - o.tps);
        let dz = (f.z - o.z) - (rail_z - self.rail_z);
        // The yawed slice's q = (q_u, q_z) at every node, and its change.
        let s_max = (self.dr_max * o.tps.abs().max(f.tps.abs())).min(0.95);
        let ct_min = (1.0 - s_max * s_max).sqrt();
        let dst = self.dr_max * dtps.abs();
        let eta_abs = self.eta_lo.abs().max(self.eta_hi.abs());
        let dq_u = eta_abs * dcps.abs() + self.r_max * (dst * f.sps.abs() + s_max * dsps.abs());
        let dq_z = self.r_max * dst * s_max / ct_min;
        // The nodes' middle and their spread about it at the new pose.
        let (u_ref, z_ref) = (
            0.5 * (self.eta_lo + self.eta_hi),
            -0.5 * (self.r_min + self.r_max),
        );
        let w_u = (self.eta_lo * f.cps - u_ref)
            .abs()
            .max((self.eta_hi * f.cps - u_ref).abs())
            + self.r_max * s_max * f.sps.abs();
        let w_z = (self.r_max + z_ref)
            .abs()
            .max((self.r_min * ct_min + z_ref).abs());
        let lateral = (dyw + u_ref * dcf - z_ref * dsf).abs()
            + w_u * dcf.abs()
            + w_z * dsf.abs()
            + o.cf.abs() * dq_u
            + o.sf.abs() * dq_z;
        // The rail's slope bound holds within NEAR_CELLS intervals (0.1 % for the rounding
        // of the table coordinate).
        let reach = 0.999 * NEAR_CELLS as f64 * c.rail.du;
        if lateral.is_nan() || lateral >= reach {
            return None;
        }
        let (c_z, c_sf, c_cf) = (dz, u_ref * dsf, z_ref * dcf);
        let common = c_z + c_sf + c_cf;
        let rest = w_u * dsf.abs()
            + w_z * dcf.abs()
            + o.sf.abs() * dq_u
            + o.cf.abs() * dq_z
            + 1e-9 * (c_z.abs() + c_sf.abs() + c_cf.abs());
        Some([common, rest, lateral])
    }

    /// E for a test with slope bound `slope` (see [`Self::gap_change`]).
    #[inline(always)]
    pub(super) fn rest_bound([_, rest, lateral]: [f64; 3], slope: f64) -> f64 {
        (rest + slope * lateral) * (1.0 + 1e-9) + ROUND_OFF * (1.0 + slope)
    }
}
