//! The deepest-point search's sampled minima kept between calls (issue 14): the same Hertz
//! patches, bit for bit, without the scan of the range table's window where the scan
//! provably finds the minima it found last time.
//!
//! # What the scan decides, and from what
//! `WheelRailContact::patches_with` evaluates the node gaps g_i of the window (the envelope
//! over the linear rail; +inf at samples that cannot touch, which depends on the index alone)
//! and `MinimaFinder` takes as a sampled local minimum every j with g_j < g_(j-1) and
//! g_j <= g_(j+1) (g_(j-1) = +inf at the window's first sample), as a candidate the minima
//! whose parabola may touch (`parabola_may_touch` on g_(j-1), g_j, g_(j+1)). The candidates,
//! their three gaps (the refinement's start and side) and, with two or more, the humps
//! between them are all the rest of the search reads. So, given the same window, a call
//! may take the held minima wherever
//!
//! - every order between neighbouring samples that is not next to a held minimum keeps its
//!   answer: proven by the bound of `gap_bound.rs` (strips/window.rs derives it): each node
//!   gap has moved by a common C and at most E more, so a difference D keeps its sign if
//!   |D| > 2 E; the held record has the smallest such |D| and the largest rail slope bound
//!   S near the window's nodes, for E;
//! - around each held minimum j the gaps of its zone, g_(j-1) .. g_(j+1) (`ZONE` samples
//!   either side, within the window), recomputed at the new pose (the same bits as the
//!   scan's, `node_gaps`), give the held orders between neighbours there, j is again a local
//!   minimum and the parabola test gives the held candidate answer. (The gap is flat near a
//!   minimum: its orders are the ones too close to call by the bound.)
//!
//! Then the scan would list the same minima and candidates, with these gaps. Kept only with
//! at most one candidate (its hump is not read) and on `NormalModel::Hertz`. Like the strip
//! window, the record is a cache, not state: whatever it holds, a kept call gives the full
//! scan's patches at its own pose; the reference pose stays the scan's (a kept call does not
//! move it).

use super::gap_bound::NodeSpread;
use super::{
    parabola_may_touch, pose_is_finite, Candidate, Frame, MinimaFinder, Patches, PoseTrig,
    WheelRailContact, WheelsetPose, MAX_CANDIDATES, MAX_MINIMA, SCAN_STRIDE,
};
use crate::model::profile::Side;

/// Samples either side of a held minimum whose gaps are recomputed at a kept call (callgrind
/// over 2 s of the bench, instructions per step: 1, 83.7 % of the calls kept: 118.7 k; 3,
/// 84.7 %: 120.1 k, the wider recomputation costs more than the calls it keeps).
const ZONE: usize = 1;

/// Longest window held, samples: the range table's window is 16-28 on the tread, up to ~110
/// where it spans the tread and the flange, and there the held minima rarely last (two-point
/// contact, fast lateral motion) while a recorded scan costs about twice a plain one
/// (callgrind, 2 s of the bench, instructions per step: 32, 118.7 k; 64, 120.3 k; 192,
/// 129.6 k; before the minima were kept, at e96b0c8, 125.6 k).
const MAX_WINDOW: usize = 32;

/// A scan held for the next calls of one wheel.
#[derive(Debug, Clone, Copy)]
pub struct MinimaRecord {
    held: bool,
    /// The scan's frame, rail height and the window's nodes.
    spread: NodeSpread,
    /// The window [i0, i1).
    span: (usize, usize),
    /// The largest rail slope bound near the window's nodes (`Lanes::slope_near`).
    slope: f64,
    /// The smallest |g_(k+1) - g_k| over the neighbouring finite samples outside the held
    /// minima's zones, m.
    ordered_by: f64,
    /// The sampled local minima (index, whether a candidate, and bit k - j + `ZONE` set where
    /// g_(k+1) < g_k in its zone).
    minima: [(usize, bool, u8); MAX_MINIMA],
    count: usize,
    /// Calls that kept the scan, and full scans (cost counters).
    kept: u64,
    scanned: u64,
}

impl Default for MinimaRecord {
    fn default() -> Self {
        MinimaRecord::new()
    }
}

impl MinimaRecord {
    /// Nothing held: the next call scans.
    pub fn new() -> MinimaRecord {
        MinimaRecord {
            held: false,
            spread: NodeSpread::NONE,
            span: (0, 0),
            slope: f64::INFINITY,
            ordered_by: 0.0,
            minima: [(0, false, 0); MAX_MINIMA],
            count: 0,
            kept: 0,
            scanned: 0,
        }
    }

    /// Drops the held scan; the counters stay.
    pub fn forget(&mut self) {
        self.held = false;
    }

    /// (calls that kept the held scan, full scans) since the record was made.
    pub fn counts(&self) -> (u64, u64) {
        (self.kept, self.scanned)
    }

    /// The held minima's candidates at frame `f` over `rail_z`, if the scan of the window
    /// [i0, i1) would find them (module docs); their count.
    fn keep(
        &self,
        c: &WheelRailContact,
        f: &Frame,
        rail_z: f64,
        span: (usize, usize),
        cands: &mut [Candidate; MAX_CANDIDATES],
    ) -> Option<usize> {
        if !(self.held && self.span == span && self.spread.comparable(f, rail_z)) {
            return None;
        }
        let change = self.spread.gap_change(c, f, rail_z)?;
        // (NaN: not kept.)
        let ordered = self.ordered_by > 2.0 * NodeSpread::rest_bound(change, self.slope);
        if !ordered {
            return None;
        }
        let mut n = 0;
        for &(j, candidate, held_orders) in &self.minima[..self.count] {
            // The zone's gaps as the scan reads them; g_(j-1) is +inf before the window.
            let (lo, hi) = zone(j, span);
            let mut z = [f64::INFINITY; 2 * ZONE + 1];
            c.node_gaps(f, rail_z, lo, &mut z[..=hi - lo]);
            if orders(&z[..=hi - lo], lo, j) != held_orders {
                return None;
            }
            let g = [
                if j > lo { z[j - 1 - lo] } else { f64::INFINITY },
                z[j - lo],
                z[j + 1 - lo],
            ];
            let [g2, g1, g0] = g;
            let minimum = g1 < g2 && g1 <= g0 && g1.is_finite();
            if !minimum || parabola_may_touch(g2, g1, g0) != candidate {
                return None;
            }
            if candidate {
                // With one candidate its hump is not read (`patches_from_candidates`).
                cands[n] = Candidate {
                    index: j,
                    known: g,
                    hump_before: f64::NAN,
                    hump_index: 0,
                    gap: 0.0,
                    s: 0.0,
                };
                n += 1;
            }
        }
        Some(n)
    }

    /// Holds the scan of the window [i0, i1) at frame `f` over `rail_z`: its gaps and the
    /// rail slope bounds near its nodes, and what `finder` found in them.
    fn record(
        &mut self,
        c: &WheelRailContact,
        f: Frame,
        rail_z: f64,
        span: (usize, usize),
        (gaps, slopes): (&[f64], &[f64]),
        finder: &MinimaFinder,
    ) {
        let (i0, i1) = span;
        self.scanned += 1;
        self.held = false;
        if finder.n_cands > 1 || finder.minima_count > MAX_MINIMA || gaps.iter().any(|g| g.is_nan())
        {
            return;
        }
        self.count = finder.minima_count;
        for (held, &(j, candidate)) in self.minima.iter_mut().zip(&finder.minima[..self.count]) {
            let (lo, hi) = zone(j, span);
            *held = (j, candidate, orders(&gaps[lo - i0..=hi - i0], lo, j));
        }
        let in_a_zone = |k: usize| {
            // The pair (k, k + 1) lies in a held minimum's zone.
            self.minima[..self.count].iter().any(|&(j, _, _)| {
                let (lo, hi) = zone(j, span);
                lo <= k && k < hi
            })
        };
        let mut ordered_by = f64::INFINITY;
        for k in i0..i1.saturating_sub(1) {
            let (a, b) = (gaps[k - i0], gaps[k + 1 - i0]);
            if a.is_finite() && b.is_finite() && !in_a_zone(k) {
                ordered_by = ordered_by.min((b - a).abs());
            }
        }
        self.ordered_by = ordered_by;
        self.slope = slopes.iter().fold(0.0f64, |s, &x| s.max(x));
        self.spread = NodeSpread::of(c, f, rail_z, i0, i1.saturating_sub(1).max(i0));
        self.span = span;
        self.held = i1 > i0 && self.spread.usable() && self.slope.is_finite();
    }
}

/// The zone of a minimum at j: the samples [j - `ZONE`, j + `ZONE`] within the window
/// [i0, i1) (j + 1 < i1: the scan saw the sample after it).
fn zone(j: usize, (i0, i1): (usize, usize)) -> (usize, usize) {
    (j.saturating_sub(ZONE).max(i0), (j + ZONE).min(i1 - 1))
}

/// The orders between neighbours of the zone's gaps `z` (from sample `lo`) about the minimum
/// at j: bit k - j + `ZONE` set where g_(k+1) < g_k (pairs with a non-finite gap: their
/// order is the index's, not set).
fn orders(z: &[f64], lo: usize, j: usize) -> u8 {
    let mut bits = 0u8;
    for (m, pair) in z.windows(2).enumerate() {
        if pair[0].is_finite() && pair[1].is_finite() && pair[1] < pair[0] {
            bits |= 1 << (lo + m + ZONE - j);
        }
    }
    bits
}

impl WheelRailContact {
    /// [`WheelRailContact::patches`] with the deepest-point search (`NormalModel::Hertz`) and
    /// the wheel's `record`: the held minima where the scan provably finds them again, else
    /// a full scan held there. The same patches bit for bit either way.
    pub(super) fn hertz_patches_keeping(
        &self,
        side: Side,
        pose: &WheelsetPose,
        trig: &PoseTrig,
        rail_z: f64,
        record: &mut MinimaRecord,
        out: &mut Patches,
    ) {
        out.count = 0;
        if !pose_is_finite(pose, rail_z) {
            record.forget();
            return;
        }
        let f = Frame::with_trig(side, pose, trig);
        // The scan's window (`scan` with the stride 1 and the range table).
        let (reach_lo, reach_hi) = self.reach(&f);
        let (i0, i1) = self.window(&f, reach_lo, reach_hi);
        let span = (i0, i1.min(self.wheel.radius.len()).max(i0));
        let mut cands = [Candidate::default(); MAX_CANDIDATES];
        if let Some(n) = record.keep(self, &f, rail_z, span, &mut cands) {
            record.kept += 1;
            self.patches_from_candidates(&f, &mut cands, n, 1, rail_z, out);
            return;
        }
        let len = span.1 - span.0;
        if len > MAX_WINDOW {
            record.forget();
            record.scanned += 1;
            // `patches` in this frame and window (`scan` of the same samples).
            let mut finder = MinimaFinder::new(SCAN_STRIDE);
            self.scan_span(&f, i0, i1, SCAN_STRIDE, rail_z, |i, g| finder.visit(i, g));
            let (cands, n) = (&mut finder.cands, finder.n_cands);
            self.patches_from_candidates(&f, cands, n, SCAN_STRIDE, rail_z, out);
            return;
        }
        // The scan, with the rail slope bounds beside the gaps (the same gap bits).
        let (mut gaps, mut slopes) = ([0.0f64; MAX_WINDOW], [0.0f64; MAX_WINDOW]);
        self.node_gaps_near_all(&f, rail_z, span.0, &mut gaps[..len], &mut slopes[..len]);
        let mut finder = MinimaFinder::new(1);
        for (k, &g) in gaps[..len].iter().enumerate() {
            finder.visit(span.0 + k, g);
        }
        record.record(
            self,
            f,
            rail_z,
            span,
            (&gaps[..len], &slopes[..len]),
            &finder,
        );
        self.patches_from_candidates(&f, &mut finder.cands, finder.n_cands, 1, rail_z, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::contact::tests::{
        assert_walk_loaded, loaded_poses, standard, walk_poses, Noise,
    };
    use crate::model::contact::{StripWindow, SCAN_STRIDE};

    /// Debug prints each f64 so that it reads back to its bits (and tells -0 from 0).
    fn bits(p: &Patches) -> String {
        format!("{:?}", p.as_slice())
    }

    /// Sampled minima (index, candidate) and candidates (index, bits of their three gaps).
    type Scanned = (Vec<(usize, bool)>, Vec<(usize, [u64; 3])>);

    /// The full scan's sampled minima and candidates at a pose (`patches_with`'s finder).
    fn scanned(c: &WheelRailContact, side: Side, pose: &WheelsetPose, rail_z: f64) -> Scanned {
        let mut finder = MinimaFinder::new(SCAN_STRIDE);
        c.scan(side, pose, rail_z, SCAN_STRIDE, true, |i, g| {
            finder.visit(i, g)
        });
        let minima = finder.minima[..finder.minima_count.min(MAX_MINIMA)].to_vec();
        let cands = finder.cands[..finder.n_cands]
            .iter()
            .map(|k| (k.index, k.known.map(f64::to_bits)))
            .collect();
        (minima, cands)
    }

    #[test]
    fn kept_minima_give_the_full_scans_patches_bit_for_bit() {
        // A random walk of the pose about each loaded wheel (strips/window.rs's poses), with
        // steps from 1 nm to 10 um (and 1e-9 .. 1e-5 rad) in every coordinate at once and in
        // the rail height: every call's patches with the held minima equal the full scan's
        // to the last bit, wherever the minima were kept the full scan lists the same minima
        // and candidates with the same gaps, and both paths are taken.
        let c = standard();
        let mut noise = Noise(0x2545_f491_4f6c_dd1d);
        let (mut kept, mut full) = (Patches::default(), Patches::default());
        let (mut calls, mut loaded, mut kept_calls) = (0u64, 0usize, 0u64);
        for (side, rest, rail_z0) in loaded_poses(&c) {
            let mut w = StripWindow::new();
            for (pose, rail_z) in walk_poses(&mut noise, rest, rail_z0, 400) {
                let before = w.minima_counts().0;
                let held = w.minima;
                c.patches_keeping(side, &pose, &PoseTrig::of(&pose), rail_z, &mut w, &mut kept);
                c.patches(side, &pose, rail_z, &mut full);
                assert_eq!(bits(&kept), bits(&full), "{side:?} {pose:?} {rail_z:e}");
                if w.minima_counts().0 > before {
                    // Kept: the held record's minima are the full scan's.
                    let (minima, cands) = scanned(&c, side, &pose, rail_z);
                    let held_minima: Vec<_> = held.minima[..held.count]
                        .iter()
                        .map(|&(j, c, _)| (j, c))
                        .collect();
                    assert_eq!(minima, held_minima, "{pose:?}");
                    let mut mine = [Candidate::default(); MAX_CANDIDATES];
                    let f = Frame::new(side, &pose);
                    let (i0, i1) = c.window(&f, c.reach(&f).0, c.reach(&f).1);
                    let n = held.keep(&c, &f, rail_z, (i0, i1), &mut mine).unwrap();
                    let mine: Vec<_> = mine[..n]
                        .iter()
                        .map(|k| (k.index, k.known.map(f64::to_bits)))
                        .collect();
                    assert_eq!(mine, cands, "{pose:?}");
                }
                calls += 1;
                loaded += full.count;
            }
            let (k, n) = w.minima_counts();
            assert_eq!(k + n, 400);
            kept_calls += k;
        }
        println!(
            "held minima: {calls} calls, {kept_calls} kept ({:.1} %), {loaded} patches",
            100.0 * kept_calls as f64 / calls as f64
        );
        assert_walk_loaded(calls, loaded);
        assert!(
            kept_calls > calls / 4 && calls - kept_calls > calls / 10,
            "{kept_calls} of {calls}"
        );
    }

    #[test]
    fn a_pose_that_moves_a_minimum_is_not_kept() {
        // Across the tread a lateral shift moves the sampled minimum from one sample to the
        // next every ~0.5 mm / conicity: over 2 mm in steps of 1 um from one held scan (no
        // re-scan in between: each call sees the scan at the start pose), the minima must
        // stop being kept before the scan at the new pose lists another minimum, and be kept
        // for the first steps.
        let c = standard();
        // (0.1 mm: off the range table's nodes, where the window itself changes.)
        let Some((rest, _, _)) = c.rigid_contact(1e-4, 0.0, 0.0, 0.0) else {
            panic!("no rigid contact");
        };
        let rest = WheelsetPose {
            z: rest.z - 40e-6,
            ..rest
        };
        for side in [Side::Left, Side::Right] {
            let mut w = StripWindow::new();
            let mut out = Patches::default();
            c.patches_keeping(side, &rest, &PoseTrig::of(&rest), 0.0, &mut w, &mut out);
            let held = w.minima;
            let (first, _) = scanned(&c, side, &rest, 0.0);
            let (mut moved, mut kept_at) = (false, 0);
            for k in 1..=2000 {
                let pose = WheelsetPose {
                    y: rest.y + k as f64 * 1e-6,
                    ..rest
                };
                let f = Frame::new(side, &pose);
                let (i0, i1) = c.window(&f, c.reach(&f).0, c.reach(&f).1);
                let mut cands = [Candidate::default(); MAX_CANDIDATES];
                let kept = held.keep(&c, &f, 0.0, (i0, i1), &mut cands).is_some();
                let (minima, _) = scanned(&c, side, &pose, 0.0);
                assert!(
                    !kept || minima == first,
                    "{side:?} kept at {k} um: {minima:?}"
                );
                moved |= minima != first;
                kept_at += usize::from(kept);
            }
            assert!(
                moved && kept_at > 0,
                "{side:?}: moved {moved}, kept {kept_at}"
            );
        }
    }
}
