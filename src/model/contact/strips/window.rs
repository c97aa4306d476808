//! The strip contact's window kept between calls (issue 14): the same patches, bit for bit,
//! without the node gaps and the window walk where the walk provably finds what it found
//! last time.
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
//! `patches_from_runs` give the same bits. So a call may replay the held list wherever
//! every test the held walk made would give the same answer at the new pose.
//!
//! # When a test keeps its answer
//! Write the change of every finite node gap the tests read as a common part and the rest,
//! dg_i = C + e_i with |e_i| <= E (the non-finite gaps, +inf where a sample cannot touch and
//! NaN past the reach, depend on the indices only). A common shift moves `lower` by C and
//! leaves the second differences and the orders alone, so with m = lower - dip at the walk
//! and D a difference of two gaps there:
//!
//! ```text
//!   lower > dip  keeps its answer if  m + C > 3 E  (it held)  or  m + C < -3 E  (it failed)
//!   an order     keeps its answer if  |D| > 2 E
//! ```
//!
//! (`lower` moves by C +- E, each second difference by 4 E, so the dip by 2 E; the extension's
//! conjunction keeps a true answer if both parts do, a false one if a failed part does.)
//! E depends on the rail's slope near a test's nodes (below), so the tests far from their
//! edge are summarised per slope class (`SLOPE_CLASSES`) by three numbers each (the
//! smallest m among those that held, the smallest -m among those that failed, the smallest
//! |D|) and the class's largest slope bound; up to `MAX_NEAR` tests near it (either slack,
//! |m| / 3 or |D| / 2, below `NEAR_SLACK`) are held one by one with their own, and one that
//! the bound cannot keep is recomputed from its four gaps at the new pose (the same bits as
//! a walk would compute, `node_gaps`): if it gives the held answer, it stands.
//!
//! # The bound on the gaps' change
//! Between the walk's pose (subscript o) and a new one (n), every node i of the tests at
//! once: with the frame's floats (`Frame`: the lateral shift y_w, the height Z, sin and cos
//! of the roll phi' and of the yaw psi', tan psi'), the envelope point is (u, z) = (y_w +
//! q_u cos phi' - q_z sin phi', Z + q_u sin phi' + q_z cos phi') with the yawed slice's
//! q = (eta cos psi' + r sin theta sin psi', -r cos theta), sin theta = clamp(-r' tan psi',
//! +-0.95), and g = z - H(u) - rail_z with H the linear rail. Writing q = q_ref + (q - q_ref)
//! about the nodes' middle q_ref = (eta_mid, -r_mid):
//!
//! ```text
//!   C = dZ - d rail_z + q_ref,u d(sin) + q_ref,z d(cos)
//!   |du| <= |dy_w + q_ref,u d(cos) - q_ref,z d(sin)| + W_u |d(cos)| + W_z |d(sin)|
//!           + |cos_o| |dq_u| + |sin_o| |dq_z|                                    = B
//!   E = W_u |d(sin)| + W_z |d(cos)| + |sin_o| |dq_u| + |cos_o| |dq_z| + S B + round-off
//! ```
//!
//! with W_u, W_z the nodes' spread about q_ref (from their eta and radius ranges), |dq_u| <=
//! |eta|_max |d cos psi'| + r_max (|d sin theta| |sin psi'_n| + s_max |d sin psi'|), |dq_z| <=
//! r_max |d sin theta| s_max / sqrt(1 - s_max^2), |d sin theta| <= |r'|_max |d tan psi'| (the
//! clamp does not stretch), s_max = min(0.95, |r'|_max max |tan psi'|) bounding |sin theta|
//! at both poses; and S the largest |slope| of the linear rail within `NEAR_CELLS` rail
//! intervals of the u of the test's four nodes at the walk (`batch::Lanes::slope_near`,
//! through `node_gaps_near`; a class's largest), which holds while B < `NEAR_CELLS` du
//! (|H(u_n) - H(u_o)| <= S |du| on the piecewise linear rail, continuous and `NO_RAIL`
//! beyond its table). C is the wheel's own motion relative to its rail at the nodes'
//! middle (the wheelset's height and roll and the rail input's height cancel there as they do
//! in the gap); E is small with the window's width and the rail's slope. The flexible rail's
//! shift and the lateral irregularity move y_w (the pose the search sees), the vertical ones
//! `rail_z`. Round-off: every float of this chain is below a few metres, so a gap is
//! computed to about 1e-14 (1 + S) m and a test's sums to 1e-14 m; `ROUND_OFF` (1 + S)
//! in E covers both poses' with a factor of 100 (the walk's and the new pose's floats are
//! checked to be moderate: |y_w| < 1 m, |Z| < 2 m, |rail_z| < 1 m, so every gap is below
//! about 6 m), and 1e-9 of C's terms its own rounding.
//!
//! The window is kept when the span (the reach, the range table's window) is the same
//! indices and every test keeps its answer; the reference stays the walk's pose (a kept call
//! does not move it), so the proof holds however many calls keep it. A call that cannot
//! prove it walks in full and records anew. The record is a cache, not state: whichever walk
//! it holds, a kept call gives that of a full walk at its own pose, so a restored or cloned
//! wagon gives the same bits with or without it (the wagon forgets it at a restore all the
//! same).

use super::{interval_clear, GapCache, Run, Runs, DIP_MARGIN, MAX_RUNS, SKIP_GAP};
use crate::model::contact::gap_bound::NodeSpread;
#[cfg(test)]
use crate::model::contact::gap_bound::ROUND_OFF;
use crate::model::contact::minima_window::MinimaRecord;
use crate::model::contact::{Frame, Patches, PoseTrig, WheelRailContact, WheelsetPose};
use crate::model::profile::Side;

/// Most strip ranges a kept window holds (1-3 in running; more: not kept).
const MAX_SEGMENTS: usize = 8;

/// Most tests near their edge held one by one (the rest join the summary: still proven).
const MAX_NEAR: usize = 12;

/// A test whose slack (|m| / 3 or |D| / 2) is below this is held one by one, m (bench case,
/// calls kept and instructions per step: 2 um, 8 held: 90.5 %, 4 um, 12 held: 92.0 %,
/// 172.3 k; 8 um, 16 held: 92.1 %, 174.3 k, the recomputations cost more than they save).
const NEAR_SLACK: f64 = 4e-6;

/// One range of strips the walk evaluated, and whether the walk closed the open run after it.
#[derive(Debug, Clone, Copy, Default)]
struct Segment {
    from: u32,
    to: u32,
    close: bool,
}

/// Which of the walk's tests (module docs).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
enum Kind {
    /// The walk's test of interval k (`walk_test`).
    #[default]
    Walk,
    /// The start's extension at interval k (`stop_test`).
    Stop,
    /// Past the window's end: whether the gap falls outwards after interval k.
    Falling,
}

/// One part of a test: its answer and its margin (m = lower - dip, or D = g_a - g_b), m;
/// `None`: fixed by the indices.
type Part = Option<(bool, f64)>;

/// What one test read and answered: its `lower > dip` part and its order part.
#[derive(Debug, Clone, Copy, Default)]
struct Test {
    k: u32,
    kind: Kind,
    answer: bool,
    dip: Part,
    order: Part,
}

/// lower - dip of `interval_clear` on the gaps at k - 1 .. k + 2 (g_k, g_(k+1) finite): its
/// answer is `> 0` (the sign of a difference of floats is exact).
#[inline(always)]
fn dip_margin([gm, g0, g1, g2]: [f64; 4]) -> f64 {
    let (d0, d1) = (gm - 2.0 * g0 + g1, g0 - 2.0 * g1 + g2);
    let dip = if d0.is_finite() && d1.is_finite() {
        0.5 * d0.abs().max(d1.abs()) + DIP_MARGIN
    } else {
        SKIP_GAP
    };
    g0.min(g1) - dip
}

impl Test {
    /// The test of `kind` at interval k on its four gaps (k - 1 .. k + 2, NaN outside the
    /// reach), as the walk makes it.
    #[inline]
    fn of(kind: Kind, k: usize, g: [f64; 4]) -> Test {
        let [gm, g0, g1, g2] = g;
        let dip_part = || {
            let (d0, d1) = (gm - 2.0 * g0 + g1, g0 - 2.0 * g1 + g2);
            let clear = interval_clear(g0, g1, d0, d1);
            let lower = g0.min(g1);
            // +inf (no sample there can touch) or NaN (neither in reach): fixed.
            let dip = if d0.is_finite() && d1.is_finite() {
                0.5 * d0.abs().max(d1.abs()) + DIP_MARGIN
            } else {
                SKIP_GAP
            };
            (clear, lower.is_finite().then_some(lower - dip))
        };
        let order = |a: f64, b: f64, answer: bool| {
            (a.is_finite() && b.is_finite()).then_some((answer, a - b))
        };
        let (answer, dip, order) = match kind {
            Kind::Walk => {
                if !(g0.is_finite() && g1.is_finite()) {
                    (true, None, None)
                } else {
                    let (clear, m) = dip_part();
                    (clear, m.map(|m| (clear, m)), None)
                }
            }
            Kind::Stop => {
                let (clear, m) = dip_part();
                let rising = g0 >= g1;
                (
                    clear && rising,
                    m.map(|m| (clear, m)),
                    order(g0, g1, rising),
                )
            }
            Kind::Falling => {
                let falling = g2 < g1;
                (falling, None, order(g1, g2, falling))
            }
        };
        Test {
            k: k as u32,
            kind,
            answer,
            dip,
            order,
        }
    }

    /// The parts whose answers must stand for the test's to: both of a conjunction that
    /// held; of one that failed, a failed part (the one with the larger slack).
    #[inline]
    fn needed(&self) -> (Part, Part) {
        if self.kind != Kind::Stop || self.answer {
            return (self.dip, self.order);
        }
        let failed = |p: Part| p.filter(|&(a, _)| !a);
        match (failed(self.dip), failed(self.order)) {
            (Some(d), Some(o)) => {
                if d.1.abs() / 3.0 >= o.1.abs() / 2.0 {
                    (Some(d), None)
                } else {
                    (None, Some(o))
                }
            }
            // One failed part that can move (if the other failed too, fixed by the
            // indices, this asks more than needed), or none: fixed.
            (d, o) => (d, o),
        }
    }

    /// The test's smaller slack of its needed parts for no common shift, m.
    #[inline]
    fn slack(&self) -> f64 {
        let (d, o) = self.needed();
        let sd = d.map_or(f64::INFINITY, |(_, m)| m.abs() / 3.0);
        let so = o.map_or(f64::INFINITY, |(_, x)| x.abs() / 2.0);
        sd.min(so)
    }

    /// Whether the bound (common shift `c`, the rest within `e`) keeps the test's answer.
    #[inline]
    fn kept(&self, c: f64, e: f64) -> bool {
        let (d, o) = self.needed();
        d.is_none_or(|(held, m)| {
            if held {
                m + c > 3.0 * e
            } else {
                m + c < -3.0 * e
            }
        }) && o.is_none_or(|(_, x)| x.abs() > 2.0 * e)
    }
}

/// Upper ends of the rail slope classes of the summarised tests (a test's class: the
/// largest slope bound S near its nodes): each class is bounded with its own S, so that a
/// window reaching the gauge corner (S 3-20) or the flank, vertical on a 1:20 rail inclined
/// by 1:20 (S beyond 1000), does not widen its tread tests' bound (S < 0.25). Bench case,
/// share of the calls kept with 4 classes (0.25, 1, 4, inf): 89.3 %; with these 6: 90.5 %.
const SLOPE_CLASSES: [f64; 6] = [0.25, 1.0, 4.0, 16.0, 64.0, f64::INFINITY];

/// The summary of the tests of one slope class far from their edge.
#[derive(Debug, Clone, Copy)]
struct Far {
    /// The smallest m of the `lower > dip` parts that held, the smallest -m of those that
    /// failed, the smallest |D| of the orders, m.
    held_by: f64,
    failed_by: f64,
    ordered_by: f64,
    /// The largest S among them (0: none).
    slope: f64,
}

impl Far {
    const NONE: Far = Far {
        held_by: f64::INFINITY,
        failed_by: f64::INFINITY,
        ordered_by: f64::INFINITY,
        slope: 0.0,
    };
}

/// One wheel's strip window (module docs): what its last full walk found, and that walk's
/// gap cache, kept so that its arrays are not cleared per call. One per wheel, held by the
/// caller (the wagon); not part of any state.
#[derive(Debug, Clone)]
pub struct StripWindow {
    walk: WalkRecord,
    cache: GapCache,
    /// The deepest-point search's held minima (`NormalModel::Hertz`, minima_window.rs).
    pub(in crate::model::contact) minima: MinimaRecord,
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
            walk: WalkRecord::new(),
            cache: GapCache::empty(),
            minima: MinimaRecord::new(),
        }
    }

    /// Drops the held walk and minima (the next call walks or scans in full); the counters
    /// stay.
    pub fn forget(&mut self) {
        self.walk.held = false;
        self.minima.forget();
    }

    /// (calls that kept the held minima, full scans) of the deepest-point search since this
    /// window was made.
    pub fn minima_counts(&self) -> (u64, u64) {
        self.minima.counts()
    }

    /// (calls that kept the held walk, of them with a test recomputed, full walks) since
    /// this window was made.
    pub fn counts(&self) -> (u64, u64, u64) {
        (self.walk.kept, self.walk.rechecked, self.walk.walked)
    }
}

/// What one wheel's last full strip walk found, to prove a later call would find the same.
#[derive(Debug, Clone)]
pub(super) struct WalkRecord {
    /// Whether a walk is held that a later call may keep.
    held: bool,
    /// The walk's frame and rail height, and the ranges of the nodes its tests read.
    spread: NodeSpread,
    /// The walk's span: first sample in reach, last, the range table's window [lo, hi).
    span: [usize; 4],
    segments: [Segment; MAX_SEGMENTS],
    count: usize,
    /// More ranges than `MAX_SEGMENTS`: not kept.
    overflow: bool,
    /// The tests far from their edge, per slope class.
    far: [Far; SLOPE_CLASSES.len()],
    /// The tests near their edge, one by one, with their S.
    near: [(Test, f64); MAX_NEAR],
    near_count: usize,
    /// Calls that kept the walk (of them, with tests recomputed), and full walks (cost
    /// counters).
    kept: u64,
    rechecked: u64,
    walked: u64,
}

impl WalkRecord {
    /// Nothing held.
    fn new() -> WalkRecord {
        WalkRecord {
            held: false,
            spread: NodeSpread::NONE,
            span: [0; 4],
            segments: [Segment::default(); MAX_SEGMENTS],
            count: 0,
            overflow: false,
            far: [Far::NONE; SLOPE_CLASSES.len()],
            near: [(Test::default(), 0.0); MAX_NEAR],
            near_count: 0,
            kept: 0,
            rechecked: 0,
            walked: 0,
        }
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

    /// The summary class of a test whose nodes' slope bound is `slope`.
    #[inline(always)]
    fn far_of(&mut self, slope: f64) -> &mut Far {
        let class = SLOPE_CLASSES
            .iter()
            .position(|&top| slope <= top)
            .unwrap_or(SLOPE_CLASSES.len() - 1);
        let far = &mut self.far[class];
        far.slope = far.slope.max(slope);
        far
    }

    /// One test of the walk with its nodes' slope bound: held one by one if near its edge
    /// and there is room, else summarised in its class.
    #[inline]
    fn add(&mut self, t: Test, slope: f64) {
        if t.slack() < NEAR_SLACK && self.near_count < MAX_NEAR {
            self.near[self.near_count] = (t, slope);
            self.near_count += 1;
            return;
        }
        let (d, o) = t.needed();
        let far = self.far_of(slope);
        match d {
            Some((true, m)) => far.held_by = far.held_by.min(m),
            Some((false, m)) => far.failed_by = far.failed_by.min(-m),
            None => {}
        }
        if let Some((_, x)) = o {
            far.ordered_by = far.ordered_by.min(x.abs());
        }
    }

    /// The walk has ended: its tests (the extension's from `window_lo` - 1 down to `lo` - 1,
    /// where it stopped, or to the reach; the walk's at k in [`lo`, `walk_end`)) from the
    /// walk's gaps and margins (the cache's), and its nodes' ranges.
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
        self.far = [Far::NONE; SLOPE_CLASSES.len()];
        self.near_count = 0;
        // Interval k's four gaps (k - 1 .. k + 2, NaN outside the reach, as the walk reads
        // them), and the largest slope bound near the nodes in reach (+inf: not held).
        let four = |cache: &mut GapCache, k: usize| -> [f64; 4] {
            let mut g = [f64::NAN; 4];
            if k > reach_lo {
                g[0] = cache.get(c, &f, rail_z, k - 1);
            }
            g[1] = cache.get(c, &f, rail_z, k);
            g[2] = cache.get(c, &f, rail_z, k + 1);
            if k + 2 <= last {
                g[3] = cache.get(c, &f, rail_z, k + 2);
            }
            g
        };
        let slope = |cache: &GapCache, k: usize| -> f64 {
            let (a, b) = (k.saturating_sub(1).max(reach_lo), (k + 2).min(last));
            (a..=b).fold(0.0f64, |s, i| s.max(cache.near_of(c, &f, rail_z, i)))
        };
        let mut consistent = true;
        let ext_lo = if lo > reach_lo { lo - 1 } else { reach_lo };
        for k in ext_lo..window_lo {
            let t = Test::of(Kind::Stop, k, four(cache, k));
            consistent &= t.answer == (lo > reach_lo && k + 1 == lo);
            self.add(t, slope(cache, k));
        }
        for k in lo..walk_end {
            // The walk's test (`Test::of`'s, summarised here from its margin unless near
            // its edge: most are far, deep in contact or well clear).
            let (m, s) = match cache.margin_of(k) {
                Some(held) => held,
                None => {
                    let g = four(cache, k);
                    if g[1].is_finite() && g[2].is_finite() {
                        (dip_margin(g), slope(cache, k))
                    } else {
                        (f64::INFINITY, 0.0)
                    }
                }
            };
            let clear = m > 0.0;
            if m.abs() < 3.0 * NEAR_SLACK {
                self.add(Test::of(Kind::Walk, k, four(cache, k)), s);
            } else if m < f64::INFINITY {
                let far = self.far_of(s);
                if clear {
                    far.held_by = far.held_by.min(m);
                } else {
                    far.failed_by = far.failed_by.min(-m);
                }
            }
            if clear && k + 1 >= hi {
                let t = Test::of(Kind::Falling, k, four(cache, k));
                consistent &= t.answer || k + 1 == walk_end;
                self.add(t, slope(cache, k));
            }
        }
        // The nodes the tests read: their axle coordinates (increasing with the index),
        // radii and slopes.
        let (n_lo, n_hi) = (
            ext_lo.min(lo).saturating_sub(1).max(reach_lo),
            (window_lo.max(walk_end) + 1).min(last),
        );
        self.spread = NodeSpread::of(c, f, rail_z, n_lo, n_hi);
        self.held = consistent && self.spread.usable() && !self.overflow;
        self.span = [reach_lo, last, window_lo, hi];
    }

    /// The gaps' change if the span is the held walk's and the bound keeps every summarised
    /// test's answer (the near ones are left to [`Self::holds`]).
    #[inline]
    fn provable(
        &self,
        c: &WheelRailContact,
        span: &(Frame, usize, usize, usize, usize),
        rail_z: f64,
    ) -> Option<[f64; 3]> {
        let (f, reach_lo, last, lo, hi) = span;
        if !(self.held
            && self.span == [*reach_lo, *last, *lo, *hi]
            && self.spread.comparable(f, rail_z))
        {
            return None;
        }
        let change = self.spread.gap_change(c, f, rail_z)?;
        let common = change[0];
        self.far
            .iter()
            .all(|far| {
                let e = NodeSpread::rest_bound(change, far.slope);
                far.held_by + common > 3.0 * e
                    && -far.failed_by + common < -3.0 * e
                    && far.ordered_by > 2.0 * e
            })
            .then_some(change)
    }

    /// Whether the bound alone keeps every test's answer (none recomputed).
    #[cfg(test)]
    fn proven(
        &self,
        c: &WheelRailContact,
        span: &(Frame, usize, usize, usize, usize),
        rail_z: f64,
    ) -> bool {
        self.provable(c, span, rail_z).is_some_and(|change| {
            self.near[..self.near_count]
                .iter()
                .all(|(t, slope)| t.kept(change[0], NodeSpread::rest_bound(change, *slope)))
        })
    }

    /// Whether a walk at `span` over `rail_z` would make the held walk's tests with the held
    /// answers: the bound keeps them, or a near test it cannot keep, recomputed, gives its
    /// held answer (module docs). Counts a recomputation.
    #[inline]
    fn holds(
        &mut self,
        c: &WheelRailContact,
        span: &(Frame, usize, usize, usize, usize),
        rail_z: f64,
    ) -> bool {
        let Some(change) = self.provable(c, span, rail_z) else {
            return false;
        };
        let (f, reach_lo, last, _, _) = span;
        let mut recomputed = false;
        for (t, slope) in &self.near[..self.near_count] {
            if t.kept(change[0], NodeSpread::rest_bound(change, *slope)) {
                continue;
            }
            let k = t.k as usize;
            let mut g = [f64::NAN; 4];
            if k > *reach_lo {
                c.node_gaps(f, rail_z, k - 1, &mut g);
            } else {
                c.node_gaps(f, rail_z, k, &mut g[1..]);
            }
            if k + 2 > *last {
                g[3] = f64::NAN;
            }
            if Test::of(t.kind, k, g).answer != t.answer {
                return false;
            }
            recomputed = true;
        }
        self.rechecked += u64::from(recomputed);
        true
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
        trig: &PoseTrig,
        rail_z: f64,
        window: &mut StripWindow,
        out: &mut Patches,
    ) {
        out.count = 0;
        let Some(span) = self.strip_span(side, pose, trig, true) else {
            window.forget();
            return;
        };
        let StripWindow { walk, cache, .. } = window;
        if walk.holds(self, &span, rail_z) {
            walk.kept += 1;
            let f = &span.0;
            let mut runs = Runs {
                run: [Run::default(); MAX_RUNS],
                count: 0,
                open: false,
            };
            for s in &walk.segments[..walk.count] {
                self.add_strips(f, rail_z, s.from as usize, s.to as usize, &mut runs);
                if s.close {
                    runs.open = false;
                }
            }
            self.patches_from_runs(f, &mut runs, out);
            return;
        }
        self.strip_walk(span, rail_z, true, Some(walk), cache, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::contact::tests::{
        assert_walk_loaded, loaded_poses, standard, walk_poses, Noise,
    };
    use crate::model::contact::{NormalModel, StripCut};

    /// Debug prints each f64 so that it reads back to its bits (and tells -0 from 0).
    fn bits(p: &Patches) -> String {
        format!("{:?}", p.as_slice())
    }

    /// The held record's strip ranges.
    fn ranges(w: &StripWindow) -> Vec<(u32, u32, bool)> {
        w.walk.segments[..w.walk.count]
            .iter()
            .map(|s| (s.from, s.to, s.close))
            .collect()
    }

    /// A fresh full walk at a pose: its record.
    fn walked(c: &WheelRailContact, side: Side, pose: &WheelsetPose, rail_z: f64) -> StripWindow {
        let (mut w, mut out) = (StripWindow::new(), Patches::default());
        c.patches_keeping(side, pose, &PoseTrig::of(pose), rail_z, &mut w, &mut out);
        w
    }

    #[test]
    fn kept_windows_give_the_full_walks_patches_bit_for_bit() {
        // A random walk of the pose about each loaded wheel, with steps from 1 nm to 10 um
        // (and 1e-9 .. 1e-5 rad) in every coordinate at once and in the rail height: every
        // call's patches with the kept window equal the full walk's to the last bit, and
        // every path is taken (kept by the bound, kept with near tests recomputed, walked);
        // for both strip cuts (the walk's tests are the intervals', whatever their strips).
        for cut in [StripCut::Arc, StripCut::Interval] {
            kept_window_walks(cut);
        }
    }

    fn kept_window_walks(cut: StripCut) {
        let c = standard()
            .with_normal_model(NormalModel::Strips)
            .with_strip_cut(cut);
        let mut noise = Noise(0x9e37_79b9_7f4a_7c15);
        let (mut kept, mut full) = (Patches::default(), Patches::default());
        let (mut calls, mut loaded) = (0u64, 0usize);
        let (mut kept_calls, mut rechecked, mut walks) = (0u64, 0u64, 0u64);
        for (side, rest, rail_z0) in loaded_poses(&c) {
            let mut w = StripWindow::new();
            for (pose, rail_z) in walk_poses(&mut noise, rest, rail_z0, 400) {
                c.patches_keeping(side, &pose, &PoseTrig::of(&pose), rail_z, &mut w, &mut kept);
                c.patches(side, &pose, rail_z, &mut full);
                assert_eq!(bits(&kept), bits(&full), "{side:?} {pose:?} {rail_z:e}");
                calls += 1;
                loaded += full.count;
            }
            let (k, r, n) = w.counts();
            assert_eq!(k + n, 400);
            kept_calls += k;
            rechecked += r;
            walks += n;
        }
        println!(
            "kept window ({cut:?}): {calls} calls, {kept_calls} kept ({:.1} %; {rechecked} with near tests recomputed), {walks} full walks, {loaded} patches",
            100.0 * kept_calls as f64 / calls as f64
        );
        assert_walk_loaded(calls, loaded);
        assert!(
            kept_calls > calls / 4 && rechecked > calls / 50 && walks > calls / 10,
            "{kept_calls} {rechecked} {walks}"
        );
    }

    #[test]
    fn the_window_is_kept_just_below_its_bound_and_not_above() {
        // A height change dz alone is a common shift of every node gap (C = dz, E the
        // round-off allowance): the bound keeps the walk for dz up to the smallest margin
        // among the `lower > dip` tests that failed (less 3 E) and down to minus the
        // smallest among those that held. Just inside, the bound alone proves it; just
        // outside it does not (the near tests are then recomputed, or the call walks), and
        // the patches are the full walk's on both sides.
        let c = standard().with_normal_model(NormalModel::Strips);
        let (mut out, mut full) = (Patches::default(), Patches::default());
        let (mut inside, mut outside) = (0, 0);
        for (side, rest, rail_z) in loaded_poses(&c) {
            let w0 = walked(&c, side, &rest, rail_z);
            // Each summarised class and each near test bounds dz with its own E.
            let e = |slope: f64| ROUND_OFF * (1.0 + slope);
            // (An order a height change cannot move, but too close for the bound: skipped.)
            let tight = w0
                .walk
                .far
                .iter()
                .any(|f| f.ordered_by <= 2.0 * e(f.slope) + 1e-9)
                || w0.walk.near[..w0.walk.near_count].iter().any(|(t, slope)| {
                    t.needed()
                        .1
                        .is_some_and(|(_, x)| x.abs() <= 2.0 * e(*slope) + 1e-9)
                });
            if !w0.walk.held || tight {
                continue;
            }
            let (mut up, mut down) = (f64::INFINITY, f64::INFINITY);
            for f in &w0.walk.far {
                up = up.min(f.failed_by - 3.0 * e(f.slope));
                down = down.min(f.held_by - 3.0 * e(f.slope));
            }
            for (t, slope) in &w0.walk.near[..w0.walk.near_count] {
                match t.needed().0 {
                    Some((true, m)) => down = down.min(m - 3.0 * e(*slope)),
                    Some((false, m)) => up = up.min(-m - 3.0 * e(*slope)),
                    None => {}
                }
            }
            for (limit, sign) in [(up, 1.0), (down, -1.0)] {
                if !(limit > 1e-9 && limit < 1e-3) {
                    continue;
                }
                for (factor, proven) in [(0.999, true), (1.001, false)] {
                    let dz = factor * limit;
                    let pose = WheelsetPose {
                        z: rest.z + sign * dz,
                        ..rest
                    };
                    let span = c
                        .strip_span(side, &pose, &PoseTrig::of(&pose), true)
                        .unwrap();
                    assert_eq!(
                        w0.walk.proven(&c, &span, rail_z),
                        proven,
                        "{side:?} {pose:?}"
                    );
                    let mut w = w0.clone();
                    c.patches_keeping(side, &pose, &PoseTrig::of(&pose), rail_z, &mut w, &mut out);
                    c.patches(side, &pose, rail_z, &mut full);
                    assert_eq!(bits(&out), bits(&full), "{side:?} {pose:?}");
                    if proven {
                        assert_eq!(w.counts(), (1, 0, 1));
                        inside += 1;
                    } else {
                        outside += 1;
                    }
                }
            }
        }
        assert!(inside >= 40 && outside >= 40, "{inside} {outside}");
    }

    #[test]
    fn every_pose_change_that_changes_the_walk_is_beyond_the_bound() {
        // Along each coordinate of the pose and the rail height, both ways, the smallest
        // change that changes the full walk's strip ranges (doubling from 1 nm, then 40
        // bisections): there, and at every change tried that changed them, the held walk
        // must neither be proven by the bound nor kept with its near tests recomputed. A
        // bound made too loose (the rail slope's term or the yaw terms left out, the rest
        // E scaled down) keeps some of them and fails here.
        let c = standard().with_normal_model(NormalModel::Strips);
        let mut changes = 0;
        for (side, rest, rail_z) in loaded_poses(&c) {
            let w0 = walked(&c, side, &rest, rail_z);
            if !w0.walk.held {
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
            let check = |axis: usize, t: f64| {
                let (p, rz) = moved(axis, t);
                let span = c.strip_span(side, &p, &PoseTrig::of(&p), true).unwrap();
                let mut w = w0.clone();
                assert!(
                    !w0.walk.proven(&c, &span, rz) && !w.walk.holds(&c, &span, rz),
                    "kept a changed walk: {side:?} axis {axis} by {t:e} from {rest:?}"
                );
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
                    check(axis, sign * b);
                    for _ in 0..40 {
                        let m = 0.5 * (a + b);
                        if differs(axis, sign * m) {
                            b = m;
                            check(axis, sign * b);
                        } else {
                            a = m;
                        }
                    }
                    changes += 1;
                }
            }
        }
        println!("{changes} smallest changes found");
        assert!(changes >= 100, "{changes}");
    }
}
