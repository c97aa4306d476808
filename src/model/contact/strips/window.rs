//! The strip contact's window kept between calls (issue 14): the same patches, bit for bit,
//! without the node gaps and the window walk where a bound proves the walk would find what
//! it found last time.
//!
//! # What the walk decides, and from what
//! A strip contact call ([`WheelRailContact::strip_patches`]) evaluates the strips of the
//! wheel intervals that are not clear of the rail, in runs separated by clear intervals.
//! Which ones is decided by a sequence of tests on the node gaps g_i (the envelope over the
//! linear rail at the wheel table's samples), each reading the gaps at k - 1 .. k + 2:
//!
//! - the start's extension below the range table's window, interval by interval until one
//!   is clear of its dip bound with the gap not falling outwards (`lower > dip` and
//!   g_k >= g_(k+1), `extend_start`'s test);
//! - the walk's test of each interval, `lower > dip` (or a node that cannot touch);
//! - past the window's end, at each clear interval, whether the gap still falls outwards
//!   (g_(k+2) < g_(k+1)).
//!
//! Here lower = min(g_k, g_(k+1)) and dip = max(|d_0|, |d_1|) / 2 + `DIP_MARGIN` with the
//! second differences d = g_(i-1) - 2 g_i + g_(i+1) (or `SKIP_GAP` where one is not finite,
//! which depends on the indices alone). The strips then evaluated, their order and every
//! operation on them are a function of the frame, `rail_z` and the list of strip ranges
//! the tests selected: given the same list, [`WheelRailContact::add_strips`] and
//! `patches_from_runs` give the same bits.
//!
//! # The slack of a test, and the bound on the gaps' change
//! If every finite node gap the tests read changes by at most E (the non-finite ones, +inf
//! where a sample cannot touch and NaN past the reach, depend on the indices only), lower
//! changes by at most E, each second difference by 4 E, dip by 2 E, and a difference of two
//! gaps by 2 E. So a test keeps its answer while E is below its slack: |lower - dip| / 3
//! (|lower - SKIP_GAP| where the dip is `SKIP_GAP`), |g_a - g_b| / 2 for an order, and for
//! the extension's conjunction the smaller of the two slacks where it holds and the larger
//! of those that fail where it does not. The walk's slack is the smallest over its tests.
//!
//! The bound E on the node gaps' change between the walk's pose (subscript o) and a new one
//! (n), every node i of the tests at once: with the frame's floats (`Frame`: the lateral
//! shift y_w, the height Z, sin and cos of the roll phi' and of the yaw psi', tan psi'), the
//! envelope point is (u, z) = (y_w + q_u cos phi' - q_z sin phi', Z + q_u sin phi' + q_z
//! cos phi') with the yawed slice's q = (eta cos psi' + r sin theta sin psi', -r cos theta),
//! sin theta = clamp(-r' tan psi', +-0.95), and g = z - H(u) - rail_z with H the linear rail.
//! Writing q = q_ref + (q - q_ref) about the nodes' middle q_ref = (eta_mid, -r_mid):
//!
//! ```text
//!   |du| <= |dy_w + q_ref,u d(cos) - q_ref,z d(sin)| + W_u |d(cos)| + W_z |d(sin)|
//!           + |cos_o| |dq_u| + |sin_o| |dq_z|                                    = B
//!   |dz - d rail_z| <= |dZ - d rail_z + q_ref,u d(sin) + q_ref,z d(cos)| + W_u |d(sin)|
//!           + W_z |d(cos)| + |sin_o| |dq_u| + |cos_o| |dq_z|                       = A
//!   |dg| <= A + S B
//! ```
//!
//! with W_u, W_z the nodes' spread about q_ref (from their eta and radius ranges), |dq_u| <=
//! |eta|_max |d cos psi'| + r_max (|d sin theta| |sin psi'_n| + s_max |d sin psi'|), |dq_z| <=
//! r_max |d sin theta| s_max / sqrt(1 - s_max^2), |d sin theta| <= |r'|_max |d tan psi'| (the
//! clamp does not stretch), s_max = min(0.95, |r'|_max max |tan psi'|) bounding |sin theta|
//! at both poses; and S the largest |slope| of the linear rail within `NEAR_CELLS` rail
//! intervals of every node's u at the walk (`batch::Lanes::slope_near`), which holds while
//! B < `NEAR_CELLS` du. The first bracket of each is the wheel's own motion relative to its
//! rail at the nodes' middle (the wheelset's height and roll and the rail input's height
//! cancel there as they do in the gap); the rest is small with the window's width. The
//! flexible rail's shift and the lateral irregularity move y_w (the pose the search sees),
//! the vertical ones `rail_z`. Round-off: every float of this chain is below a few metres,
//! so a gap is computed to about 1e-14 (1 + S) m and a test's sums to 1e-14 m;
//! `ROUND_OFF` (1 + S) covers both poses' with a factor of 100 (a test reading a gap
//! beyond `GAP_LIMIT` is never kept).
//!
//! The window is kept when the span (the reach, the range table's window) is the same
//! indices and E < slack; the reference stays the walk's pose (a kept call does not move
//! it), so the bound holds however many calls keep it. A call that cannot prove it walks
//! in full and records anew. The record is a cache, not state: whichever walk it holds,
//! a kept call gives that of a full walk at its own pose, so a restored or cloned wagon gives
//! the same bits with or without it (the wagon forgets it at a restore all the same).

use super::{interval_clear, GapCache, Run, Runs, DIP_MARGIN, MAX_RUNS, SKIP_GAP};
use crate::model::contact::batch::{self, NEAR_CELLS};
use crate::model::contact::{Frame, Patches, WheelRailContact, WheelsetPose};
use crate::model::profile::Side;

/// Most strip ranges a kept window holds (1-3 in running; more: not kept).
const MAX_SEGMENTS: usize = 8;

/// Round-off allowance per unit of (1 + S), m (see the module docs: about 100x what a gap
/// and a test's sums can differ by through rounding alone).
const ROUND_OFF: f64 = 1e-12;

/// A test reading a finite gap beyond this is not kept, m (the round-off allowance assumes
/// gaps of a few metres at most; a wheel off its rail reads `NO_RAIL` gaps of about 1 m).
const GAP_LIMIT: f64 = 4.0;

/// One range of strips the walk evaluated, and whether the walk closed the open run after it.
#[derive(Debug, Clone, Copy, Default)]
struct Segment {
    from: u32,
    to: u32,
    close: bool,
}

/// What one wheel's last full strip walk found, to prove a later call would find the same
/// (module docs). One per wheel, held by the caller (the wagon); not part of any state.
#[derive(Debug, Clone)]
pub struct StripWindow {
    /// Whether a walk is held that a later call may keep.
    held: bool,
    /// The walk's frame and rail height.
    frame: Frame,
    rail_z: f64,
    /// The walk's span: first sample in reach, last, the range table's window [lo, hi).
    span: [usize; 4],
    segments: [Segment; MAX_SEGMENTS],
    count: usize,
    /// More ranges than `MAX_SEGMENTS`: not kept.
    overflow: bool,
    /// The smallest slack of the walk's tests, m.
    slack: f64,
    /// The tests' nodes: axle coordinate range, radius range, largest |dr/ds|, and the
    /// largest |slope| of the linear rail near their u at the walk.
    eta_lo: f64,
    eta_hi: f64,
    r_min: f64,
    r_max: f64,
    dr_max: f64,
    rail_slope: f64,
    /// Calls that kept the walk, and full walks (a cost counter).
    kept: u64,
    walked: u64,
}

impl Default for StripWindow {
    fn default() -> Self {
        StripWindow::new()
    }
}

impl StripWindow {
    /// Nothing held: the first call walks.
    pub fn new() -> StripWindow {
        StripWindow {
            held: false,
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
            span: [0; 4],
            segments: [Segment::default(); MAX_SEGMENTS],
            count: 0,
            overflow: false,
            slack: 0.0,
            eta_lo: 0.0,
            eta_hi: 0.0,
            r_min: 0.0,
            r_max: 0.0,
            dr_max: 0.0,
            rail_slope: 0.0,
            kept: 0,
            walked: 0,
        }
    }

    /// Drops the held walk (the next call walks in full); the counters stay.
    pub fn forget(&mut self) {
        self.held = false;
    }

    /// (calls that kept the held walk, full walks) since this window was made.
    pub fn counts(&self) -> (u64, u64) {
        (self.kept, self.walked)
    }

    /// A walk begins: nothing held until it finishes.
    #[inline(always)]
    pub(super) fn begin(&mut self) {
        self.held = false;
        self.count = 0;
        self.overflow = false;
    }

    /// The walk evaluated strips `from .. to` (nothing if empty) and, with `close`, closed
    /// the open run after them (after an empty range, the close applies to the last range:
    /// nothing between them touched the runs).
    #[inline(always)]
    pub(super) fn segment(&mut self, from: usize, to: usize, close: bool) {
        if from < to {
            if self.count == MAX_SEGMENTS {
                self.overflow = true;
                return;
            }
            self.segments[self.count] = Segment {
                from: from as u32,
                to: to as u32,
                close,
            };
            self.count += 1;
        } else if close && self.count > 0 {
            self.segments[self.count - 1].close = true;
        }
    }

    /// The walk has ended: its tests' slack (the extension's tests from `window_lo` - 1
    /// down to `lo` - 1, where it stopped, or to the reach; the walk's at k in
    /// [`lo`, `walk_end`)) and its nodes' ranges, recomputed from the walk's gaps.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn finish(
        &mut self,
        c: &WheelRailContact,
        (f, reach_lo, last, window_lo, hi): (Frame, usize, usize, usize, usize),
        rail_z: f64,
        cache: &mut GapCache,
        lo: usize,
        walk_end: usize,
    ) {
        self.walked += 1;
        let mut wild = false;
        let mut four = |k: usize| {
            let mut g = [f64::NAN; 4];
            if k > reach_lo {
                g[0] = cache.get(c, &f, rail_z, k - 1);
            }
            g[1] = cache.get(c, &f, rail_z, k);
            g[2] = cache.get(c, &f, rail_z, k + 1);
            if k + 2 <= last {
                g[3] = cache.get(c, &f, rail_z, k + 2);
            }
            wild |= g.iter().any(|x| x.is_finite() && x.abs() >= GAP_LIMIT);
            g
        };
        let mut slack = f64::INFINITY;
        let mut consistent = true;
        let ext_lo = if lo > reach_lo { lo - 1 } else { reach_lo };
        for k in ext_lo..window_lo {
            let (stop, s) = stop_test(four(k));
            consistent &= stop == (lo > reach_lo && k + 1 == lo);
            slack = slack.min(s);
        }
        for k in lo..walk_end {
            let g = four(k);
            let (clear, s) = walk_test(g);
            slack = slack.min(s);
            if clear && k + 1 >= hi {
                slack = slack.min(order_slack(g[2], g[3]));
                let falling = g[3] < g[2];
                consistent &= falling || k + 1 == walk_end;
            }
        }
        // The nodes the tests read.
        let (n_lo, n_hi) = (
            ext_lo.min(lo).saturating_sub(1).max(reach_lo),
            (window_lo.max(walk_end) + 1).min(last),
        );
        let l = &c.lanes;
        let (mut eta_lo, mut eta_hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut r_min, mut r_max, mut dr_max) = (f64::INFINITY, 0.0f64, 0.0f64);
        let mut rail_slope = 0.0f64;
        let mut i = n_lo;
        while i <= n_hi {
            let (eta, r, dr) = (
                batch::block(&l.eta, i),
                batch::block(&l.radius, i),
                batch::block(&l.radius_slope, i),
            );
            let (u, _) = crate::simd::dispatch(
                #[inline(always)]
                || batch::envelope_block(&f, eta, r, dr),
            );
            for j in 0..batch::LANES.min(n_hi + 1 - i) {
                eta_lo = eta_lo.min(eta[j]);
                eta_hi = eta_hi.max(eta[j]);
                r_min = r_min.min(r[j]);
                r_max = r_max.max(r[j]);
                dr_max = dr_max.max(dr[j].abs());
                rail_slope = rail_slope.max(l.slope_near(u[j]));
            }
            i += batch::LANES;
        }
        if n_lo > n_hi {
            (eta_lo, eta_hi, r_min) = (0.0, 0.0, 0.0);
        }
        let finite = [eta_lo, eta_hi, r_min, r_max, dr_max, rail_slope]
            .iter()
            .all(|x| x.is_finite());
        *self = StripWindow {
            held: consistent && !wild && !self.overflow && finite && slack > 0.0,
            frame: f,
            rail_z,
            span: [reach_lo, last, window_lo, hi],
            slack,
            eta_lo,
            eta_hi,
            r_min,
            r_max,
            dr_max,
            rail_slope,
            ..*self
        };
    }

    /// A bound on how much any node gap of the held walk's tests can have changed at frame
    /// `f` over `rail_z`, round-off included (module docs); +inf where it cannot be bounded.
    #[inline]
    fn gap_change_bound(&self, c: &WheelRailContact, f: &Frame, rail_z: f64) -> f64 {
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
        let vertical = (dz + u_ref * dsf + z_ref * dcf).abs()
            + w_u * dsf.abs()
            + w_z * dcf.abs()
            + o.sf.abs() * dq_u
            + o.cf.abs() * dq_z;
        // The rail's slope bound holds within NEAR_CELLS intervals (0.1 % for the rounding
        // of the table coordinate).
        let reach = 0.999 * NEAR_CELLS as f64 * c.rail.du;
        if lateral.is_nan() || lateral >= reach {
            return f64::INFINITY;
        }
        (vertical + self.rail_slope * lateral) * (1.0 + 1e-9) + ROUND_OFF * (1.0 + self.rail_slope)
    }

    /// Whether the held walk is what a walk at frame `f` over `rail_z` with this span would
    /// find (module docs).
    #[inline]
    fn holds(
        &self,
        c: &WheelRailContact,
        (f, reach_lo, last, lo, hi): &(Frame, usize, usize, usize, usize),
        rail_z: f64,
    ) -> bool {
        self.held
            && self.span == [*reach_lo, *last, *lo, *hi]
            && f.sign == self.frame.sign
            // (The round-off allowance assumes the pose's floats below a few metres.)
            && f.yw.abs() < 1.0
            && f.z.abs() < 2.0
            && rail_z.abs() < 1.0
            && self.gap_change_bound(c, f, rail_z) < self.slack
    }
}

/// The extension's and the walk's `lower > dip` (`interval_clear`) on the gaps at k - 1 ..
/// k + 2, and its slack: how much every finite gap may change before the answer can.
#[inline]
fn dip_test(g: [f64; 4]) -> (bool, f64) {
    let [gm, g0, g1, g2] = g;
    let (d0, d1) = (gm - 2.0 * g0 + g1, g0 - 2.0 * g1 + g2);
    let clear = interval_clear(g0, g1, d0, d1);
    let lower = g0.min(g1);
    if !lower.is_finite() {
        // +inf (no sample there can touch) or NaN (neither in reach): fixed by the indices.
        return (clear, f64::INFINITY);
    }
    // The dip moves with the second differences (2 E) where both are finite; else it is
    // the fixed SKIP_GAP.
    let (dip, moving) = if d0.is_finite() && d1.is_finite() {
        (0.5 * d0.abs().max(d1.abs()) + DIP_MARGIN, 3.0)
    } else {
        (SKIP_GAP, 1.0)
    };
    (clear, (lower - dip).abs() / moving)
}

/// The walk's test of an interval (clear: a node that cannot touch, or `dip_test`).
#[inline]
fn walk_test(g: [f64; 4]) -> (bool, f64) {
    if !(g[1].is_finite() && g[2].is_finite()) {
        return (true, f64::INFINITY);
    }
    dip_test(g)
}

/// The slack of an order between two gaps (both move: half their difference; fixed where
/// either is not finite).
#[inline]
fn order_slack(a: f64, b: f64) -> f64 {
    if a.is_finite() && b.is_finite() {
        0.5 * (a - b).abs()
    } else {
        f64::INFINITY
    }
}

/// The extension's test (`dip_test` and the gap not falling outwards, g_k >= g_(k+1)).
#[inline]
fn stop_test(g: [f64; 4]) -> (bool, f64) {
    let (clear, s_clear) = dip_test(g);
    let rising = g[1] >= g[2];
    let s_order = order_slack(g[1], g[2]);
    match (clear, rising) {
        (true, true) => (true, s_clear.min(s_order)),
        (false, false) => (false, s_clear.max(s_order)),
        (false, true) => (false, s_clear),
        (true, false) => (false, s_order),
    }
}

impl WheelRailContact {
    /// [`WheelRailContact::strip_patches`] (narrow) with the wheel's `window`: the held
    /// walk's strips where it provably holds, else a full walk recorded there. The same
    /// patches bit for bit either way.
    pub(in crate::model::contact) fn strip_patches_keeping(
        &self,
        side: Side,
        pose: &WheelsetPose,
        rail_z: f64,
        window: &mut StripWindow,
        out: &mut Patches,
    ) {
        out.count = 0;
        let Some(span) = self.strip_span(side, pose, true) else {
            window.forget();
            return;
        };
        if window.holds(self, &span, rail_z) {
            window.kept += 1;
            let f = &span.0;
            let mut runs = Runs {
                run: [Run::default(); MAX_RUNS],
                count: 0,
                open: false,
            };
            for s in &window.segments[..window.count] {
                self.add_strips(f, rail_z, s.from as usize, s.to as usize, &mut runs);
                if s.close {
                    runs.open = false;
                }
            }
            self.patches_from_runs(f, &mut runs, out);
            return;
        }
        self.strip_walk(span, rail_z, true, Some(window), out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::contact::tests::standard;
    use crate::model::contact::NormalModel;

    /// Debug prints each f64 so that it reads back to its bits (and tells -0 from 0).
    fn bits(p: &Patches) -> String {
        format!("{:?}", p.as_slice())
    }

    /// A small deterministic generator (xorshift64*), uniform in [-1, 1).
    struct Noise(u64);
    impl Noise {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            let x = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
            x as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    /// Loaded wheels from the tread to the flange: rest poses sunk by 20-90 um, with yaw and
    /// roll, on both sides.
    fn loaded_poses(c: &WheelRailContact) -> Vec<(Side, WheelsetPose, f64)> {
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

    /// The held record's strip ranges.
    fn ranges(w: &StripWindow) -> Vec<(u32, u32, bool)> {
        w.segments[..w.count]
            .iter()
            .map(|s| (s.from, s.to, s.close))
            .collect()
    }

    /// A fresh full walk at a pose: its record.
    fn walked(c: &WheelRailContact, side: Side, pose: &WheelsetPose, rail_z: f64) -> StripWindow {
        let (mut w, mut out) = (StripWindow::new(), Patches::default());
        c.patches_keeping(side, pose, rail_z, &mut w, &mut out);
        w
    }

    #[test]
    fn kept_windows_give_the_full_walks_patches_bit_for_bit() {
        // A random walk of the pose about each loaded wheel, with steps from 1 nm to 10 um
        // (and 1e-9 .. 1e-5 rad) in every coordinate at once and in the rail height: every
        // call's patches with the kept window equal the full walk's to the last bit, and
        // both paths are taken (the reuse counted).
        let c = standard().with_normal_model(NormalModel::Strips);
        let mut noise = Noise(0x9e37_79b9_7f4a_7c15);
        let (mut kept, mut full) = (Patches::default(), Patches::default());
        let (mut calls, mut loaded) = (0u64, 0usize);
        let (mut kept_calls, mut walks) = (0u64, 0u64);
        for (side, rest, rail_z0) in loaded_poses(&c) {
            let mut w = StripWindow::new();
            let (mut pose, mut rail_z) = (rest, rail_z0);
            for step in 0..400 {
                let scale = [1e-9, 1e-8, 1e-7, 3e-7, 1e-6, 1e-5][step % 6];
                pose.y += scale * noise.next();
                pose.z += scale * noise.next();
                pose.roll += scale * noise.next();
                pose.yaw += scale * noise.next();
                rail_z += scale * noise.next();
                if step % 50 == 49 {
                    (pose, rail_z) = (rest, rail_z0);
                }
                c.patches_keeping(side, &pose, rail_z, &mut w, &mut kept);
                c.patches(side, &pose, rail_z, &mut full);
                assert_eq!(bits(&kept), bits(&full), "{side:?} {pose:?} {rail_z:e}");
                calls += 1;
                loaded += full.count;
            }
            let (k, n) = w.counts();
            assert_eq!(k + n, 400);
            kept_calls += k;
            walks += n;
        }
        println!(
            "kept window: {calls} calls, {kept_calls} kept ({:.1} %), {walks} full walks, {loaded} patches",
            100.0 * kept_calls as f64 / calls as f64
        );
        assert!(
            calls > 10_000 && loaded > calls as usize / 2,
            "{calls} {loaded}"
        );
        assert!(
            kept_calls > calls / 4 && walks > calls / 10,
            "{kept_calls} {walks}"
        );
    }

    #[test]
    fn the_window_is_kept_just_below_its_bound_and_not_above() {
        // A height change dz alone moves every node gap by dz exactly and the bound is
        // |dz| (1 + 1e-9) + ROUND_OFF (1 + S): just below the slack the walk is kept, just
        // above it is not, and the patches are the full walk's on both sides of it.
        let c = standard().with_normal_model(NormalModel::Strips);
        let (mut out, mut full) = (Patches::default(), Patches::default());
        let mut tested = 0;
        for (side, rest, rail_z) in loaded_poses(&c) {
            let w0 = walked(&c, side, &rest, rail_z);
            if !w0.held {
                continue;
            }
            let allowance = ROUND_OFF * (1.0 + w0.rail_slope);
            if w0.slack < 10.0 * allowance || w0.slack > 1e-3 {
                continue;
            }
            for (factor, keep) in [(0.999, true), (1.001, false)] {
                for sign in [1.0, -1.0] {
                    let dz = if keep {
                        factor * (w0.slack - allowance) / (1.0 + 1e-9)
                    } else {
                        factor * w0.slack
                    };
                    let pose = WheelsetPose {
                        z: rest.z + sign * dz,
                        ..rest
                    };
                    let mut w = w0.clone();
                    let span = c.strip_span(side, &pose, true).unwrap();
                    assert_eq!(w.holds(&c, &span, rail_z), keep, "{side:?} {pose:?}");
                    c.patches_keeping(side, &pose, rail_z, &mut w, &mut out);
                    c.patches(side, &pose, rail_z, &mut full);
                    assert_eq!(bits(&out), bits(&full), "{side:?} {pose:?}");
                    assert_eq!(w.counts(), (u64::from(keep), 1 + u64::from(!keep)));
                    tested += 1;
                }
            }
        }
        assert!(tested >= 40, "{tested}");
    }

    #[test]
    fn every_pose_change_that_changes_the_walk_is_beyond_the_bound() {
        // Along each coordinate of the pose and the rail height, both ways, the smallest
        // change that changes the full walk's strip ranges (doubling from 1 nm, then 40
        // bisections): there, and at every change tried that changed them, the held walk
        // must not be kept. A bound made too loose (the slack's factor 3 dropped, the rail
        // slope's term left out, the yaw terms omitted) keeps some of them and fails here.
        // The smallest ratio of the bound to the slack at those changes says how tight the
        // bound is (1 would be exact).
        let c = standard().with_normal_model(NormalModel::Strips);
        let (mut changes, mut tightest) = (0, f64::INFINITY);
        for (side, rest, rail_z) in loaded_poses(&c) {
            let w0 = walked(&c, side, &rest, rail_z);
            if !w0.held {
                continue;
            }
            let moved = |axis: usize, t: f64| {
                let mut p = rest;
                let mut rz = rail_z;
                match axis {
                    0 => p.y += t,
                    1 => p.z += t,
                    2 => p.roll += t,
                    3 => p.yaw += t,
                    _ => rz += t,
                }
                (p, rz)
            };
            let differs = |axis: usize, t: f64| {
                let (p, rz) = moved(axis, t);
                ranges(&walked(&c, side, &p, rz)) != ranges(&w0)
            };
            let check = |axis: usize, t: f64, tightest: &mut f64| {
                let (p, rz) = moved(axis, t);
                let span = c.strip_span(side, &p, true).unwrap();
                assert!(
                    !w0.holds(&c, &span, rz),
                    "kept a changed walk: {side:?} axis {axis} by {t:e} from {rest:?}"
                );
                if w0.span == [span.1, span.2, span.3, span.4] {
                    let ratio = w0.gap_change_bound(&c, &span.0, rz) / w0.slack;
                    *tightest = tightest.min(ratio);
                }
            };
            for axis in 0..5 {
                for sign in [1.0, -1.0] {
                    let mut t = 1e-9;
                    while t < 2e-3 && !differs(axis, sign * t) {
                        t *= 2.0;
                    }
                    if t >= 2e-3 {
                        continue;
                    }
                    let (mut a, mut b) = (0.5 * t, t);
                    check(axis, sign * b, &mut tightest);
                    for _ in 0..40 {
                        let m = 0.5 * (a + b);
                        if differs(axis, sign * m) {
                            b = m;
                            check(axis, sign * b, &mut tightest);
                        } else {
                            a = m;
                        }
                    }
                    changes += 1;
                }
            }
        }
        println!("{changes} smallest changes found; tightest bound / slack there {tightest:.3}");
        assert!(changes >= 100 && tightest >= 1.0, "{changes} {tightest}");
    }
}
