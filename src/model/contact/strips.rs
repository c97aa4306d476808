//! A strip-wise normal contact, continuous in the pose by construction
//! (`NormalModel::Strips`, FMU `normal_contact` = 3).
//!
//! # Method
//! The wheel profile is cut into strips at fixed profile coordinates s (each 0.5-mm interval
//! of the wheel table into 1..16 strips, a number set by the profile alone, [`StripCut`]:
//! at most 0.5 mm of arc each by default, which puts two on the tread (its 1:20 slope makes
//! an interval's arc 0.125 % longer than 0.5 mm) and three on the 70-degree flange; one on
//! the tread with `StripCut::Interval`, `normal_contact` = 4). Each strip, at its midpoint, has the rigid interpenetration along its
//! own normal h = max(0, -g cos(gamma)) (g the vertical gap, gamma the contact angle) and
//! carries a line load per unit length of the profile arc
//!
//! ```text
//!   f = 3/4 K_h(A, B) sqrt(B) h
//! ```
//!
//! with A, B the relative curvatures at the strip (rolling and lateral, as for Hertz) and
//! K_h(A, B) Hertz's stiffness for them. For a quadratic gap h = delta - B y^2 of constant
//! curvatures, the integral over |y| < sqrt(delta / B) is 3/4 K_h sqrt(B) (4/3) delta^1.5 / sqrt(B)
//! = K_h delta^1.5: Hertz's force, for any ellipticity. Where the curvatures change across
//! the contact (the conformal R13-on-R13 flange root of S1002 on UIC60, worn profiles) each
//! strip carries its own share, and no deepest point is chosen.
//!
//! With `StripRule::Parabola` (`normal_contact` = 5, on the one-strip-per-tread-interval cut)
//! a strip carries c times the integral of max(0, q) over its arc instead, q the parabola
//! through its interpenetrations at its start, middle and end ([`parabola_area`]): the patch
//! edges and a patch narrower than a strip are resolved (within 0.24 % of 0.05-mm strips over
//! loaded wheels where the midpoint rule is off by up to 14 %; docs/contact.md).
//!
//! Each strip's load is a continuous function of the pose (the gap at a fixed point of the
//! wheel is), and so is their sum: the total normal-force vector is continuous however the
//! contact region splits or merges. Contiguous runs of loaded strips are the patches; a patch
//! carries the vector sum of its strips' loads (its normal is that sum's direction, its
//! point the load-weighted centroid), so regrouping strips into patches does not move the
//! total force. More than `MAX_PATCHES` runs are merged neighbour-wise (the pair with the
//! smallest load first). For the creep each patch gets the Hertz ellipse that carries its
//! load with its load-weighted curvatures; its penetration is that ellipse's, so eq. 6 gives
//! K_h delta^1.5 = N exactly (damping from the patch point's approach rate).
//!
//! Not continuous by construction: the creep forces when a run splits (one ellipse becomes
//! two) and the damping term across a split (each patch's own equivalent penetration).
//! Cost: only the strips of intervals the gap may dip into are evaluated (near the contact,
//! see `strip_patches`), each from its stored wheel values without trigonometry, the line
//! load coefficient from a table in B / A: about 30 node gaps and 25-35 strips per tread
//! contact, 1-1.6x the deepest-point Hertz search (docs/contact.md).

use super::{
    batch, hertz_shape, hertz_stiffness, ContactPatch, Frame, HertzTable, Patches,
    WheelRailContact, WheelTable, MAX_PATCHES, MIN_CURVATURE,
};
use crate::model::contact::{PoseTrig, WheelsetPose};
use crate::model::profile::Side;

pub(super) mod window;

/// Largest strip length along the wheel profile's arc, m.
const STRIP_ARC: f64 = 0.5e-3;

/// How far an interval's arc may exceed [`STRIP_ARC`] before [`StripCut::Interval`] cuts it
/// in more strips: 2 %, a profile slope of 0.2 (11 degrees; the 1:20 tread's arc is 0.125 %
/// over, its flange root's 40 % and more).
const STRIP_ARC_SLACK: f64 = 0.02;

/// How the wheel's 0.5-mm intervals are cut into strips.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StripCut {
    /// Strips of at most [`STRIP_ARC`] of arc: two per interval on the tread (0.25 mm; one
    /// where an interval is exactly flat), three on the flange (`normal_contact` = 3, the
    /// default since issue 11).
    #[default]
    Arc,
    /// As `Arc` but an interval whose arc is within 2 % of [`STRIP_ARC`] in one strip: one
    /// 0.5-mm strip per interval on the tread, the flange as `Arc` (`normal_contact` = 4, issue
    /// 14: half the tread strips, 35 -> 18 loaded per tread patch, 18 % fewer instructions per
    /// step; the accuracy table in docs/performance.md). The midpoint rule's error on a Hertz patch of lateral
    /// semi-axis b cut into strips of width w is a ripple with the patch edges' position
    /// between strip midpoints, of mean zero and amplitude up to 3 w^2 / (8 b^2) of the
    /// load at a given penetration (the bound: both edges in phase; over the edges' positions
    /// 0.39 % at b = 4 mm, 0.1 % with `Arc`'s 0.25 mm); a wheel's load is set by the dynamics,
    /// so its penetration takes most of it up (docs/performance.md, session 14).
    Interval,
    /// Strips of at most [`FINE_STRIP_ARC`] of arc (0.05 mm, a tenth of `Arc`'s): the
    /// converged quadrature the tests hold the other cuts and rules to (`normal_contact` = 6;
    /// about ten times the strips, 2.5 times the default's CPU).
    Fine,
}

/// Largest strip arc of [`StripCut::Fine`], m.
const FINE_STRIP_ARC: f64 = 0.05e-3;

/// How a strip's load is integrated over its width.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StripRule {
    /// The midpoint rule: the strip carries its midpoint's interpenetration over its whole
    /// arc (`normal_contact` 3 and 4).
    #[default]
    Midpoint,
    /// The local parabola, integrated exactly: across the strip the interpenetration is
    /// h(a) = h_m + h'_m a - B a^2 (a the arc coordinate from the midpoint, h_m and h'_m
    /// the midpoint's value and slope along the arc, B the strip's lateral relative
    /// curvature, as Hertz's h = delta - B y^2), and the strip carries c times the integral
    /// of max(0, h) over its arc ([`parabola_area`]). For constant curvatures that is the
    /// exact integral of the line load at any strip width, so the patch edges and a patch
    /// narrower than a strip carry Hertz's load, not the midpoint rule's ripple
    /// (`normal_contact` 5, with one strip per tread interval; issue 14).
    Parabola,
}

/// The integral of max(0, q) over |a| <= w / 2, m^2, with q the parabola through the
/// interpenetrations `h` at a = -w / 2, 0, w / 2: Simpson's rule (exact for a parabola) over
/// each part of the interval between q's roots where q is positive, from values that are not
/// negative there (no cancellation; the roots by the stable quadratic formula, finite where q
/// is a line). Continuous in its arguments; 0 for NaN ones.
#[inline(always)]
fn parabola_area(h: [f64; 3], w: f64) -> f64 {
    let [h_lo, h_mid, h_hi] = h;
    let half = 0.5 * w;
    if h_lo >= 0.0 && h_mid >= 0.0 && h_hi >= 0.0 && h_lo + h_hi <= 2.0 * h_mid {
        // Concave and positive at both ends: positive throughout.
        return w * (h_lo + 4.0 * h_mid + h_hi) * (1.0 / 6.0);
    }
    if h_lo <= 0.0 && h_mid <= 0.0 && h_hi <= 0.0 && h_lo + h_hi >= 2.0 * h_mid {
        // Convex and not positive at its ends: below the larger end value throughout.
        return 0.0;
    }
    // q(a) = h_mid + p a + k a^2.
    let inv_w = 1.0 / w;
    let p = (h_hi - h_lo) * inv_w;
    let k = 2.0 * (h_lo + h_hi - 2.0 * h_mid) * inv_w * inv_w;
    let q = |a: f64| h_mid + a * (p + k * a);
    let mut cuts = [-half, half, half, half];
    let mut n = 1;
    let disc = p * p - 4.0 * k * h_mid;
    if disc > 0.0 {
        let m = -0.5 * (p + disc.sqrt().copysign(p));
        // Roots m / k and h_mid / m (m != 0 where disc > 0); a zero k leaves the line's root.
        let roots = [if k != 0.0 { m / k } else { f64::NAN }, h_mid / m];
        let (r1, r2) = (roots[0].min(roots[1]), roots[0].max(roots[1]));
        for r in [r1, r2] {
            if r > -half && r < half {
                cuts[n] = r;
                n += 1;
            }
        }
    }
    cuts[n] = half;
    let mut area = 0.0;
    for i in 0..n {
        let (a, b) = (cuts[i], cuts[i + 1]);
        let mid = 0.5 * (a + b);
        let qm = q(mid);
        if b > a && qm > 0.0 {
            area += (b - a) * (q(a).max(0.0) + 4.0 * qm + q(b).max(0.0)) * (1.0 / 6.0);
        }
    }
    area
}

/// The largest |h''| (1/m) a strip's three interpenetrations are taken to describe a smooth
/// gap: twice the relative curvature of a 1-mm radius, beyond any S1002 / UIC60 feature (the
/// flange root's R13 on the gauge corner's R13 has B <= 80 1/m, |h''| <= 160 1/m). A larger
/// second difference is a strip end off the rail head (`NO_RAIL`) or across a profile's
/// joint, and there the parabola through the three values means nothing.
const SMOOTH_CURVATURE: f64 = 2000.0;

/// A strip's integral of max(0, h) over its arc `w`, m^2, by `StripRule::Parabola`, from
/// its interpenetrations `h` at its start, middle and end: [`parabola_area`] where the second
/// difference d2 = h_lo + h_hi - 2 h_mid is that of a smooth gap (|d2| <= `SMOOTH_CURVATURE`
/// w^2 / 4), the midpoint rule's max(0, h_mid) w beyond twice that, blended linearly in
/// between (continuous in the values).
#[inline(always)]
fn strip_area(h: [f64; 3], w: f64) -> f64 {
    let d2 = h[0] + h[2] - 2.0 * h[1];
    let smooth = (2.0 - d2.abs() / (SMOOTH_CURVATURE * 0.25 * w * w)).clamp(0.0, 1.0);
    if smooth == 1.0 {
        parabola_area(h, w)
    } else {
        smooth * parabola_area(h, w) + (1.0 - smooth) * h[1].max(0.0) * w
    }
}

/// Most strips per 0.5-mm wheel interval (the 70-degree flange has 1.46 mm of arc there).
const MAX_STRIPS: usize = 16;

/// Node gaps above which an interval cannot touch whatever its curvature, m: the gap dips
/// below its node values by at most g'' ds^2 / 8 = 94 um on the flange (g'' = 3000 1/m).
const SKIP_GAP: f64 = 0.3e-3;

/// Added to the dip bound of an interval, m (see [`interval_clear`]).
const DIP_MARGIN: f64 = 1e-6;

/// Most contiguous runs of loaded strips collected before merging down to `MAX_PATCHES`.
const MAX_RUNS: usize = 8;

/// Sums over the strips of one run (load-weighted), side coordinates.
#[derive(Debug, Clone, Copy, Default)]
struct Run {
    /// Sum of the strip loads, N.
    load: f64,
    /// Vector sum of the strip forces on the wheel (side u, z), N.
    fu: f64,
    fz: f64,
    /// Load-weighted sums of the point (u, z, x), rolling and lateral curvature, radius, s.
    u: f64,
    z: f64,
    x: f64,
    a_curv: f64,
    b_curv: f64,
    radius: f64,
    s: f64,
}

impl Run {
    fn add(&mut self, o: &Run) {
        self.load += o.load;
        self.fu += o.fu;
        self.fz += o.fz;
        self.u += o.u;
        self.z += o.z;
        self.x += o.x;
        self.a_curv += o.a_curv;
        self.b_curv += o.b_curv;
        self.radius += o.radius;
        self.s += o.s;
    }
}

/// The wheel cut into strips, built once (`WheelRailContact::new`): interval i of the wheel
/// table (samples i, i + 1) holds strips `start[i]..start[i + 1]`, stored as one array per
/// quantity (what of a strip does not depend on the pose) so that a block of strips is
/// evaluated lane by lane (`contact/batch.rs`).
#[derive(Debug, Clone, Default)]
pub(super) struct StripTable {
    /// How the intervals were cut.
    cut: StripCut,
    /// How a strip's load is integrated.
    rule: StripRule,
    /// The strips of wheel interval i, `range[i].0 .. range[i].1`.
    range: Vec<(u32, u32)>,
    /// Profile coordinate of the midpoint, m.
    s: Vec<f64>,
    /// Axle coordinate eta = tape offset + s, m.
    eta: Vec<f64>,
    /// Radius, dr/ds, d2r/ds2 of the Hermite wheel at `s`.
    r: Vec<f64>,
    dr: Vec<f64>,
    d2r: Vec<f64>,
    /// Signed profile curvature of the wheel at `s`, 1/m.
    kw: Vec<f64>,
    /// Rolling relative curvature, the wheel's normal curvature cos(angle) / (2 r), 1/m.
    a_curv: Vec<f64>,
    /// 1 / max(a_curv, MIN_CURVATURE), m.
    inv_a: Vec<f64>,
    /// Length of the strip along s, m.
    ds: Vec<f64>,
    /// Axle coordinate, radius and dr/ds of the Hermite wheel at the strip's ends s -+ ds / 2
    /// (`StripRule::Parabola`).
    lo_eta: Vec<f64>,
    lo_r: Vec<f64>,
    lo_dr: Vec<f64>,
    hi_eta: Vec<f64>,
    hi_r: Vec<f64>,
    hi_dr: Vec<f64>,
    /// Whether the strip's start is the previous strip's end (its `lo_*` are that strip's
    /// `hi_*`, the same bits, so the end is evaluated once).
    joined: Vec<bool>,
    /// The line-load coefficient 3/4 K_h sqrt(B) over t = B / A ([`StripTable::coefficient`]):
    /// node k's value and its difference to node k + 1.
    coef: Vec<[f64; 2]>,
}

/// Octaves of t = B / A tabulated for the line-load coefficient: 2^-LINE_OCTAVES..2^LINE_OCTAVES.
const LINE_OCTAVES: i64 = 20;
/// Nodes per octave (log2 of): 256, so t's nodes are 0.4 % apart.
const LINE_NODE_BITS: u32 = 8;

impl StripTable {
    /// Cuts every interval between two contactable samples into 1..`MAX_STRIPS` strips as
    /// `cut` says (the same cut for every pose).
    pub(super) fn new(
        w: &WheelTable,
        tape_offset: f64,
        hertz: &HertzTable,
        e_star: f64,
        cut: StripCut,
    ) -> StripTable {
        let n = w.radius.len();
        let per_octave = 1usize << LINE_NODE_BITS;
        let nodes = 2 * LINE_OCTAVES as usize * per_octave + 1;
        let mut t = StripTable {
            cut,
            range: Vec::with_capacity(n),
            ..StripTable::default()
        };
        // 3/4 K_h(A, B) sqrt(B) is of degree 0 in the curvatures: a function of B / A alone,
        // tabulated at curvatures >= 1 1/m (no clamp applies).
        let mut values = Vec::with_capacity(nodes);
        for k in 0..nodes {
            let octave = (k / per_octave) as i64 - LINE_OCTAVES;
            let frac = (k % per_octave) as f64 / per_octave as f64;
            let ratio = 2f64.powi(octave as i32) * (1.0 + frac);
            let (a, b) = if ratio >= 1.0 {
                (1.0, ratio)
            } else {
                (1.0 / ratio, 1.0)
            };
            values.push(0.75 * hertz_stiffness(hertz, a, b, e_star) * b.sqrt());
        }
        t.coef = values.windows(2).map(|c| [c[0], c[1] - c[0]]).collect();
        let node = |i: usize| w.s0 + i as f64 * w.ds;
        let arc = |i: usize| w.ds * (1.0 + w.radius_slope[i].powi(2)).sqrt();
        let contactable = |i: usize| w.contactable[i] && w.contactable[i + 1];
        let mut i = 0;
        while i + 1 < n {
            let first = t.s.len() as u32;
            if !contactable(i) {
                t.range.push((first, first));
                i += 1;
                continue;
            }
            let m = match cut {
                StripCut::Interval if arc(i) <= STRIP_ARC * (1.0 + STRIP_ARC_SLACK) => 1,
                StripCut::Fine => ((arc(i) / FINE_STRIP_ARC).ceil() as usize).max(1),
                _ => ((arc(i) / STRIP_ARC).ceil() as usize).clamp(1, MAX_STRIPS),
            };
            let (s0, ds) = (node(i), w.ds / m as f64);
            // The ends on the nodes exactly, so that neighbouring strips share them.
            let end = |q: usize| match q {
                0 => node(i),
                q if q == m => node(i + 1),
                q => s0 + q as f64 * ds,
            };
            for q in 0..m {
                t.push_strip(
                    w,
                    tape_offset,
                    [end(q), s0 + (q as f64 + 0.5) * ds, end(q + 1)],
                );
                // (The midpoint rule's strips as they were: midpoint s0 + (q + 1/2) ds, length ds.)
                *t.ds.last_mut().expect("a strip") = ds;
            }
            t.range.push((first, t.s.len() as u32));
            i += 1;
        }
        // `LANES` unused strips after the last, so that every block reads whole arrays.
        for _ in 0..batch::LANES {
            for (v, fill) in [
                (&mut t.s, 0.0),
                (&mut t.eta, 0.0),
                (&mut t.r, 1.0),
                (&mut t.dr, 0.0),
                (&mut t.d2r, 0.0),
                (&mut t.kw, 0.0),
                (&mut t.a_curv, 1.0),
                (&mut t.inv_a, 1.0),
                (&mut t.ds, 0.0),
                (&mut t.lo_eta, 0.0),
                (&mut t.lo_r, 1.0),
                (&mut t.lo_dr, 0.0),
                (&mut t.hi_eta, 0.0),
                (&mut t.hi_r, 1.0),
                (&mut t.hi_dr, 0.0),
            ] {
                v.push(fill);
            }
            t.joined.push(false);
        }
        t
    }

    /// The line load per unit interpenetration and arc length of a strip, 3/4 K_h(A, B)
    /// sqrt(B) (module docs), N/m^2, for the clamped relative curvatures A = 1 / `inv_a`,
    /// B = `b_c` > 0: linear in B / A between nodes 0.4 % apart, indexed by the bits of the
    /// ratio (no logarithm); outside the table's 2^-20..2^20, Hertz's formula itself.
    #[inline(always)]
    fn coefficient(&self, hertz: &HertzTable, inv_a: f64, b_c: f64, e_star: f64) -> f64 {
        let ratio = b_c * inv_a;
        let bits = ratio.to_bits();
        let octave = ((bits >> 52) & 0x7ff) as i64 - 1023;
        if !(-LINE_OCTAVES..LINE_OCTAVES).contains(&octave) {
            return 0.75 * hertz_stiffness(hertz, 1.0 / inv_a, b_c, e_star) * b_c.sqrt();
        }
        let low = 52 - LINE_NODE_BITS;
        let mantissa = bits & ((1u64 << 52) - 1);
        let k = ((octave + LINE_OCTAVES) as usize) << LINE_NODE_BITS | (mantissa >> low) as usize;
        // (The fraction's integer is below 2^44: exact as i64 as in u64.)
        let f = ((mantissa & ((1u64 << low) - 1)) as i64) as f64 * (1.0 / (1u64 << low) as f64);
        let [c0, dc] = self.coef[k];
        c0 + f * dc
    }

    /// How the intervals were cut.
    pub(super) fn cut(&self) -> StripCut {
        self.cut
    }

    /// How a strip's load is integrated.
    pub(super) fn rule(&self) -> StripRule {
        self.rule
    }

    /// The same strips with their loads integrated by `rule`.
    pub(super) fn set_rule(&mut self, rule: StripRule) {
        self.rule = rule;
    }

    /// The strip index range of wheel interval `i`.
    #[inline]
    fn of(&self, i: usize) -> (usize, usize) {
        match self.range.get(i) {
            Some(&(a, b)) => (a as usize, b as usize),
            None => (0, 0),
        }
    }

    /// Appends the strip from profile coordinate `lo` to `hi` with its middle at `mid`: the
    /// wheel's values there, its length hi - lo, and whether it starts where the last strip
    /// ended (then its start's values are that strip's end's, the same bits).
    fn push_strip(&mut self, w: &WheelTable, tape_offset: f64, [lo, mid, hi]: [f64; 3]) {
        let t = self;
        let (r, dr, d2r) = w.at2(mid);
        let (_, _, kw) = w.at(mid);
        let a_curv = 0.5 / (r * (1.0 + dr * dr).sqrt());
        let joined = t.hi_eta.last() == Some(&(tape_offset + lo));
        t.s.push(mid);
        t.eta.push(tape_offset + mid);
        t.r.push(r);
        t.dr.push(dr);
        t.d2r.push(d2r);
        t.kw.push(kw);
        t.a_curv.push(a_curv);
        t.inv_a.push(1.0 / a_curv.max(MIN_CURVATURE));
        t.ds.push(hi - lo);
        t.joined.push(joined);
        for (end, eta, r, dr) in [
            (lo, &mut t.lo_eta, &mut t.lo_r, &mut t.lo_dr),
            (hi, &mut t.hi_eta, &mut t.hi_r, &mut t.hi_dr),
        ] {
            let (r_end, dr_end, _) = w.at(end);
            eta.push(tape_offset + end);
            r.push(r_end);
            dr.push(dr_end);
        }
    }
}

/// Whether no strip of the interval between two samples with gaps `g0`, `g1` can touch: both
/// above the most the gap can dip between them. The dip of a smooth gap below its lower node
/// is at most g'' ds^2 / 8; the sampled second differences `d0`, `d1` at the two nodes are
/// g'' ds^2 averaged over +-ds (their hat weights sum to one over the interval), so half the
/// larger bounds the dip with a factor of 2 at least where g'' is constant and still covers a
/// curvature joint inside the interval. `DIP_MARGIN` covers the scan's linear rail against
/// the strips' Hermite rail (< 0.1 um). A missing or non-finite second difference falls back
/// to the uniform `SKIP_GAP`.
#[inline]
fn interval_clear(g0: f64, g1: f64, d0: f64, d1: f64) -> bool {
    let dip = if d0.is_finite() && d1.is_finite() {
        0.5 * d0.abs().max(d1.abs()) + DIP_MARGIN
    } else {
        SKIP_GAP
    };
    g0.min(g1) > dip
}

/// Whether each of `LANES` consecutive intervals is clear as the walk of
/// [`WheelRailContact::strip_patches`] tests it (a non-finite node gap, or
/// [`interval_clear`] with the sampled second differences), and whether the window's start
/// stops extending there (`extend_start`'s test: [`interval_clear`] alone, with the gap not
/// falling outwards), and the walk test's margin and its nodes' rail slope bound (the strip
/// window's, `strips/window.rs`), from the gaps and slope bounds of samples k - 1 ..
/// k + `LANES` + 2. Called through
/// `simd::dispatch`; written without branches (the short-circuits, `is_finite` and
/// `f64::max` kept it scalar), each lane the same answers as `interval_clear`: where both
/// second differences are finite their larger magnitude is `max`'s, and the smaller gap is
/// `min`'s (NaN taken as missing).
#[inline(always)]
fn clear_block(g: &[f64; GAP_PAD], near: &[f64; GAP_PAD]) -> ClearBlock {
    let finite = |x: f64| x.abs() < f64::INFINITY;
    let mut clear = [false; batch::LANES];
    let mut stop = [false; batch::LANES];
    let mut margin = [0.0; batch::LANES];
    let mut slope = [0.0; batch::LANES];
    for j in 0..batch::LANES {
        let (gm, g0, g1, g2) = (g[j], g[j + 1], g[j + 2], g[j + 3]);
        let (d0, d1) = (gm - 2.0 * g0 + g1, g0 - 2.0 * g1 + g2);
        let (a0, a1) = (d0.abs(), d1.abs());
        let larger = if a0 > a1 { a0 } else { a1 };
        let dip = if finite(d0) & finite(d1) {
            0.5 * larger + DIP_MARGIN
        } else {
            SKIP_GAP
        };
        let lower = if (g0 < g1) | g1.is_nan() { g0 } else { g1 };
        let clear_of_dip = lower > dip;
        let both = finite(g0) & finite(g1);
        clear[j] = !both | clear_of_dip;
        stop[j] = clear_of_dip & (g0 >= g1);
        margin[j] = if both { lower - dip } else { f64::INFINITY };
        let (s0, s1) = (near[j].max(near[j + 1]), near[j + 2].max(near[j + 3]));
        slope[j] = s0.max(s1);
    }
    (clear, stop, margin, slope)
}

/// [`clear_block`]'s answers: the walk's test, the extension's, the walk test's margin
/// lower - dip (+inf where a gap is not finite: clear whatever the pose), m, and the largest
/// rail slope bound near its four nodes.
type ClearBlock = (
    [bool; batch::LANES],
    [bool; batch::LANES],
    [f64; batch::LANES],
    [f64; batch::LANES],
);

/// Node gaps evaluated at a time when the walk leaves the held ones.
const GAP_REFILL: usize = 8;
/// Node gaps evaluated below the window's start from the first fill on: the start's
/// extension (`extend_start`) reads 1-7 samples below it in 99 % of the calls of the bench
/// case, and a miss costs a call and a refill of 8 (callgrind, instructions per bench step:
/// 3 below 237.9 k, 4 236.5 k, 5 236.4 k, 8 237.4 k, 11 239.1 k).
const GAP_EXTEND: usize = 5;
/// Node gaps the cache can hold, and the room below the first fill for a deeper extension.
/// A window that holds both a tread and a flange minimum spans about 90 samples (the range
/// table's union): with 96 and 16 below, the cache moved on past its end and the walk lost
/// its flags there. 128 holds them (192 held them too, with 0.5 k more instructions per
/// bench step to clear the larger arrays).
const GAP_CAPACITY: usize = 128;
const GAP_BELOW: usize = 8;

/// The node gaps of one strip contact call, evaluated in blocks
/// ([`WheelRailContact::node_gaps`]) the first time the walk over the intervals asks for
/// them, and held while the walk goes on: the same values as sample by sample, each
/// evaluated once. With them, whether each interval of the first held range is clear
/// ([`interval_clear`] as the walk applies it), computed for all of them at once
/// ([`clear_block`], vectorised): the walk then reads a flag per interval. A strip window
/// (`window.rs`) keeps one between calls, so that its arrays are not cleared per call:
/// [`GapCache::fill`] sets every range it is read by.
#[derive(Debug, Clone)]
pub(super) struct GapCache {
    /// Wheel sample index of `g[0]`.
    origin: usize,
    /// The samples `lo .. hi` are held, at `g[lo - origin ..]`.
    lo: usize,
    hi: usize,
    /// The intervals `flag_lo .. flag_hi` have their flag, at `clear[k - origin]`.
    flag_lo: usize,
    flag_hi: usize,
    /// `GAP_PAD` values after the capacity, so that every block of flags reads whole arrays.
    g: [f64; GAP_CAPACITY + GAP_PAD],
    /// Per held sample, a bound on the linear rail's |slope| near its envelope point
    /// (`node_gaps_near`), and per flagged interval the walk test's margin (`clear_block`):
    /// for the strip window.
    near: [f64; GAP_CAPACITY + GAP_PAD],
    margin: [f64; GAP_CAPACITY + GAP_PAD],
    slope: [f64; GAP_CAPACITY + GAP_PAD],
    clear: [bool; GAP_CAPACITY + GAP_PAD],
    stop: [bool; GAP_CAPACITY + GAP_PAD],
}

/// Room after the held gaps for the last block of flags: `LANES` intervals read `LANES` + 3 gaps.
const GAP_PAD: usize = batch::LANES + 3;

impl GapCache {
    /// An empty cache, to be filled where it lives ([`GapCache::fill`]: built and returned
    /// by one function, its 1.8 kB came back through a `memcpy`).
    #[inline(always)]
    pub(super) fn empty() -> GapCache {
        GapCache {
            origin: 0,
            lo: 0,
            hi: 0,
            flag_lo: 0,
            flag_hi: 0,
            g: [0.0; GAP_CAPACITY + GAP_PAD],
            near: [0.0; GAP_CAPACITY + GAP_PAD],
            margin: [0.0; GAP_CAPACITY + GAP_PAD],
            slope: [0.0; GAP_CAPACITY + GAP_PAD],
            clear: [false; GAP_CAPACITY + GAP_PAD],
            stop: [false; GAP_CAPACITY + GAP_PAD],
        }
    }

    /// Holds the gaps of samples `from .. to` (clipped to the wheel table and the capacity),
    /// and the flags of the intervals among them that have all four gaps the walk's test
    /// reads (k - 1 .. k + 2 held) with k + 2 <= `last` (beyond, the walk reads NaN for the
    /// gap k + 2: those intervals are tested one at a time).
    fn fill(
        &mut self,
        c: &WheelRailContact,
        f: &Frame,
        rail_z: f64,
        from: usize,
        to: usize,
        last: usize,
    ) {
        let origin = from.saturating_sub(GAP_BELOW);
        let to = to
            .min(origin + GAP_CAPACITY)
            .min(c.wheel.radius.len())
            .max(from);
        (self.origin, self.lo, self.hi, self.flag_lo, self.flag_hi) = (origin, from, to, 0, 0);
        let cache = self;
        c.node_gaps_near_all(
            f,
            rail_z,
            from,
            &mut cache.g[from - origin..to - origin],
            &mut cache.near[from - origin..to - origin],
        );
        let (k_lo, k_hi) = (from + 1, to.saturating_sub(2).min(last.saturating_sub(1)));
        if k_lo < k_hi {
            let mut k = k_lo;
            while k < k_hi {
                let at = k - origin;
                let g = batch::block_of::<{ GAP_PAD }>(&cache.g, at - 1);
                let near = batch::block_of::<{ GAP_PAD }>(&cache.near, at - 1);
                let (clear, stop, margin, slope) = crate::simd::dispatch(
                    #[inline(always)]
                    || clear_block(g, near),
                );
                cache.clear[at..at + batch::LANES].copy_from_slice(&clear);
                cache.stop[at..at + batch::LANES].copy_from_slice(&stop);
                cache.margin[at..at + batch::LANES].copy_from_slice(&margin);
                cache.slope[at..at + batch::LANES].copy_from_slice(&slope);
                k += batch::LANES;
            }
            (cache.flag_lo, cache.flag_hi) = (k_lo, k_hi);
        }
    }

    /// Whether interval k (samples k, k + 1) is clear, if its flag is held.
    #[inline(always)]
    fn flag(&self, k: usize) -> Option<bool> {
        if k >= self.flag_lo && k < self.flag_hi {
            Some(self.clear[k - self.origin])
        } else {
            None
        }
    }

    /// The walk test's margin at interval k and its nodes' rail slope bound
    /// (`clear_block`), if its flag is held.
    #[inline(always)]
    fn margin_of(&self, k: usize) -> Option<(f64, f64)> {
        if k >= self.flag_lo && k < self.flag_hi {
            Some((self.margin[k - self.origin], self.slope[k - self.origin]))
        } else {
            None
        }
    }

    /// The rail slope bound near sample `i`'s envelope point (`node_gaps_near`): held, or
    /// evaluated for it alone.
    #[inline(always)]
    fn near_of(&self, c: &WheelRailContact, f: &Frame, rail_z: f64, i: usize) -> f64 {
        if i >= self.lo && i < self.hi {
            return self.near[i - self.origin];
        }
        let (mut g, mut near) = ([0.0], [0.0]);
        c.node_gaps_near(f, rail_z, i, &mut g, &mut near);
        near[0]
    }

    /// Whether the window's start stops extending at interval k, if its flag is held.
    #[inline(always)]
    fn stop_flag(&self, k: usize) -> Option<bool> {
        if k >= self.flag_lo && k < self.flag_hi {
            Some(self.stop[k - self.origin])
        } else {
            None
        }
    }

    /// The node gap of wheel sample `i` (the scan's: linear rail, +inf where the wheel
    /// cannot touch).
    #[inline(always)]
    fn get(&mut self, c: &WheelRailContact, f: &Frame, rail_z: f64, i: usize) -> f64 {
        if i >= self.lo && i < self.hi {
            return self.g[i - self.origin];
        }
        self.miss(c, f, rail_z, i)
    }

    /// [`GapCache::get`] of a sample not held: the held range grown to `i` in blocks, where
    /// the capacity allows (out of line: the walk asks for one gap at a time and holds
    /// most, so the hit stays a compare and a load).
    #[inline(never)]
    fn miss(&mut self, c: &WheelRailContact, f: &Frame, rail_z: f64, i: usize) -> f64 {
        let (o, n) = (self.origin, c.wheel.radius.len());
        if i < self.lo && i >= o {
            let from = i.saturating_sub(GAP_REFILL - 1).max(o);
            let (g, near) = (
                &mut self.g[from - o..self.lo - o],
                &mut self.near[from - o..self.lo - o],
            );
            c.node_gaps_near_all(f, rail_z, from, g, near);
            self.lo = from;
        } else if i >= self.hi && i < (o + GAP_CAPACITY).min(n) {
            let to = (i + GAP_REFILL).min(o + GAP_CAPACITY).min(n);
            let (g, near) = (
                &mut self.g[self.hi - o..to - o],
                &mut self.near[self.hi - o..to - o],
            );
            c.node_gaps_near_all(f, rail_z, self.hi, g, near);
            self.hi = to;
        } else if i >= self.hi && i < n {
            // Beyond the capacity upwards (a window over the rail head's whole reach, walked
            // upwards from here on): a new held range from `i` on.
            let o = i.saturating_sub(GAP_BELOW);
            let to = (i + GAP_REFILL).min(n);
            let (g, near) = (&mut self.g[i - o..to - o], &mut self.near[i - o..to - o]);
            c.node_gaps_near_all(f, rail_z, i, g, near);
            (self.origin, self.lo, self.hi) = (o, i, to);
            (self.flag_lo, self.flag_hi) = (0, 0);
            return self.g[i - o];
        } else {
            // Below the held range's room (a window's start extended far down) or past the
            // table's end (where the samples cannot touch): this sample alone.
            let mut g = [0.0];
            c.node_gaps(f, rail_z, i, &mut g);
            return g[0];
        }
        self.g[i - o]
    }
}

/// The runs of loaded strips collected by one strip contact call.
struct Runs {
    run: [Run; MAX_RUNS],
    count: usize,
    /// Whether the last strip evaluated was loaded (the next loaded one joins its run).
    open: bool,
}

impl Runs {
    /// One loaded strip's sums added to the open run, or to a new one.
    #[inline(always)]
    fn add(&mut self, strip: &Run) {
        if !self.open {
            if self.count == MAX_RUNS {
                // Out of slots: the rest joins the last run (sums still exact).
                self.count -= 1;
            } else {
                self.run[self.count] = Run::default();
            }
            self.count += 1;
            self.open = true;
        }
        self.run[self.count - 1].add(strip);
    }
}

/// The envelope points of a block of strips with their rates along s (as
/// `envelope_rate`), in side coordinates.
struct EnvelopeRates {
    u: [f64; batch::LANES],
    z: [f64; batch::LANES],
    du: [f64; batch::LANES],
    dz: [f64; batch::LANES],
    /// The strip's lead x on the envelope, m.
    x: [f64; batch::LANES],
}

/// `envelope_rate` of a block of strips from their radius, dr/ds, d2r/ds2 and axle
/// coordinate, lane by lane. Called through `simd::dispatch`: out of line, on its own, the
/// compiler vectorises it.
#[inline(always)]
fn envelope_rates(
    f: &Frame,
    r: &[f64; batch::LANES],
    dr: &[f64; batch::LANES],
    d2r: &[f64; batch::LANES],
    eta: &[f64; batch::LANES],
) -> EnvelopeRates {
    const L: usize = batch::LANES;
    let mut e = EnvelopeRates {
        u: [0.0; L],
        z: [0.0; L],
        du: [0.0; L],
        dz: [0.0; L],
        x: [0.0; L],
    };
    for j in 0..L {
        let st = (-dr[j] * f.tps).clamp(-0.95, 0.95);
        let ct = (1.0 - st * st).sqrt();
        // (d2r read in every lane: a conditional load kept the baseline instance scalar.)
        let dst_free = -d2r[j] * f.tps;
        let dst = if st.abs() < 0.95 { dst_free } else { 0.0 };
        let dct = -st * dst / ct;
        let up = eta[j] * f.cps + r[j] * st * f.sps;
        let zp = -r[j] * ct;
        let dup = f.cps + (dr[j] * st + r[j] * dst) * f.sps;
        let dzp = -dr[j] * ct - r[j] * dct;
        e.u[j] = f.yw + up * f.cf - zp * f.sf;
        e.z[j] = f.z + up * f.sf + zp * f.cf;
        e.du[j] = dup * f.cf - dzp * f.sf;
        e.dz[j] = dup * f.sf + dzp * f.cf;
        e.x[j] = -eta[j] * f.sps + r[j] * st * f.cps;
    }
    e
}

/// The strip loads c (-g) du ds and 1 / |(du, dz)| of a block, lane by lane (vectorised;
/// lanes that are not loaded are not used). Called through `simd::dispatch`.
#[inline(always)]
fn strip_loads(
    coef: &[f64; batch::LANES],
    g: &[f64; batch::LANES],
    du: &[f64; batch::LANES],
    dz: &[f64; batch::LANES],
    ds: &[f64; batch::LANES],
) -> ([f64; batch::LANES], [f64; batch::LANES]) {
    let (mut load, mut inv_l) = ([0.0f64; batch::LANES], [0.0f64; batch::LANES]);
    for j in 0..batch::LANES {
        load[j] = coef[j] * (-g[j]) * du[j] * ds[j];
        inv_l[j] = 1.0 / (du[j] * du[j] + dz[j] * dz[j]).sqrt();
    }
    (load, inv_l)
}

impl WheelRailContact {
    /// The patches of one wheel by the strip method (module docs). No allocation.
    ///
    /// Which strips are evaluated: the wheel samples in the contact search's window (the
    /// range table's minima within 3 mm of the lowest, with its margins), extended on both
    /// sides until an interval is clear of the rail ([`interval_clear`]) with the gap not
    /// falling outwards (beyond, the gap could only come down again through a minimum, and
    /// the window holds every minimum that can touch); inside, only intervals that are not
    /// clear. A skipped strip is one that carries no load, so the result is that of every
    /// strip over the rail head's whole reach (`narrow` = false evaluates all of them:
    /// `strip_window_keeps_every_loaded_strip` compares the two). The strips of neighbouring
    /// intervals that are not clear are evaluated together, in blocks ([`Self::add_strips`]).
    pub(super) fn strip_patches(
        &self,
        side: Side,
        pose: &WheelsetPose,
        rail_z: f64,
        narrow: bool,
        out: &mut Patches,
    ) {
        out.count = 0;
        let Some(span) = self.strip_span(side, pose, &PoseTrig::of(pose), narrow) else {
            return;
        };
        let mut cache = GapCache::empty();
        self.strip_walk(span, rail_z, narrow, None, &mut cache, out);
    }

    /// [`Self::strip_patches`] from the span on: the walk over the intervals and the strips
    /// of those that are not clear. With `keep` (a narrow call), what the walk found is
    /// recorded there (`window.rs`: the strip ranges evaluated and the slack of every test
    /// the walk made), so that a later call can prove it would find the same; without it
    /// (inlined with `None`), nothing is recorded.
    #[inline(always)]
    fn strip_walk(
        &self,
        (f, reach_lo, last, mut lo, hi): (Frame, usize, usize, usize, usize),
        rail_z: f64,
        narrow: bool,
        mut keep: Option<&mut window::WalkRecord>,
        cache: &mut GapCache,
        out: &mut Patches,
    ) {
        let window_lo = lo;
        if let Some(w) = keep.as_deref_mut() {
            w.begin();
        }
        let from = lo.saturating_sub(GAP_EXTEND).max(reach_lo);
        cache.fill(self, &f, rail_z, from, hi + 2, last);
        if narrow {
            // `extend_start` over interval k = lo - 1: its held flag, else one at a time
            // (the gaps at k - 1 .. k + 2, NaN below the reach and past it).
            while lo > reach_lo {
                let k = lo - 1;
                let stop = match cache.stop_flag(k) {
                    Some(stop) => stop,
                    None => {
                        let ga = if k > reach_lo {
                            cache.get(self, &f, rail_z, k - 1)
                        } else {
                            f64::NAN
                        };
                        let gb = cache.get(self, &f, rail_z, k);
                        let gc = cache.get(self, &f, rail_z, k + 1);
                        let gd = if k + 2 <= last {
                            cache.get(self, &f, rail_z, k + 2)
                        } else {
                            f64::NAN
                        };
                        interval_clear(gb, gc, ga - 2.0 * gb + gc, gb - 2.0 * gc + gd) && gb >= gc
                    }
                };
                if stop {
                    break;
                }
                lo -= 1;
            }
        }
        let st = &self.strips;
        let mut runs = Runs {
            run: [Run::default(); MAX_RUNS],
            count: 0,
            open: false,
        };
        // The strips [a, b) of the intervals not clear since the last clear one.
        let (mut seg_a, mut seg_b) = (0usize, 0usize);
        // Interval k = (k, k + 1), its test reading the gaps at k - 1 .. k + 2 (NaN for
        // k - 1 below the reach and k + 2 past it): a held flag, else one at a time.
        let mut k = lo;
        while k < last {
            let clear = match cache.flag(k) {
                Some(clear) => clear,
                None => {
                    let gm = if k > reach_lo {
                        cache.get(self, &f, rail_z, k - 1)
                    } else {
                        f64::NAN
                    };
                    let g0 = cache.get(self, &f, rail_z, k);
                    let g1 = cache.get(self, &f, rail_z, k + 1);
                    let g2 = if k + 2 <= last {
                        cache.get(self, &f, rail_z, k + 2)
                    } else {
                        f64::NAN
                    };
                    !(g0.is_finite() && g1.is_finite())
                        || interval_clear(g0, g1, gm - 2.0 * g0 + g1, g0 - 2.0 * g1 + g2)
                }
            };
            if clear {
                self.add_strips(&f, rail_z, seg_a, seg_b, &mut runs);
                if let Some(w) = keep.as_deref_mut() {
                    w.segment(seg_a, seg_b, true);
                }
                seg_b = seg_a;
                runs.open = false;
                // Past the window: stop once clear with the gap not falling outwards.
                if k + 1 >= hi {
                    let g1 = cache.get(self, &f, rail_z, k + 1);
                    let g2 = if k + 2 <= last {
                        cache.get(self, &f, rail_z, k + 2)
                    } else {
                        f64::NAN
                    };
                    let falling_outwards = g2 < g1;
                    if !falling_outwards {
                        break;
                    }
                }
            } else {
                let (a, b) = st.of(k);
                if a != seg_b {
                    self.add_strips(&f, rail_z, seg_a, seg_b, &mut runs);
                    if let Some(w) = keep.as_deref_mut() {
                        w.segment(seg_a, seg_b, false);
                    }
                    seg_a = a;
                }
                seg_b = b;
            }
            k += 1;
        }
        self.add_strips(&f, rail_z, seg_a, seg_b, &mut runs);
        if let Some(w) = keep {
            w.segment(seg_a, seg_b, false);
            // The walk's tests k in [lo, walk_end): it stopped at k (a break) or ran to `last`.
            let walk_end = if k < last { k + 1 } else { last };
            let span = (f, reach_lo, last, window_lo, hi);
            w.finish(self, span, rail_z, cache, lo, walk_end);
        }
        self.patches_from_runs(&f, &mut runs, out);
    }

    /// The wheel's frame and the samples a strip contact call looks at: the first sample in
    /// reach, the last, and the window's start and end (the whole reach unless `narrow`);
    /// None when fewer than two samples are in reach.
    fn strip_span(
        &self,
        side: Side,
        pose: &WheelsetPose,
        trig: &PoseTrig,
        narrow: bool,
    ) -> Option<(Frame, usize, usize, usize, usize)> {
        let f = Frame::with_trig(side, pose, trig);
        let (reach_lo, reach_hi) = self.reach(&f);
        if reach_hi < reach_lo + 2 {
            return None;
        }
        let (lo, hi) = if narrow {
            self.window(&f, reach_lo, reach_hi)
        } else {
            (reach_lo, reach_hi)
        };
        Some((f, reach_lo, reach_hi - 1, lo, hi))
    }

    /// The runs down to [`MAX_PATCHES`] by merging the neighbouring pair with the smallest
    /// load, then one patch per run into `out`.
    fn patches_from_runs(&self, f: &Frame, runs: &mut Runs, out: &mut Patches) {
        let (runs, mut n_runs) = (&mut runs.run, runs.count);
        while n_runs > MAX_PATCHES {
            let mut best = 0;
            for p in 1..n_runs - 1 {
                if runs[p].load + runs[p + 1].load < runs[best].load + runs[best + 1].load {
                    best = p;
                }
            }
            let next = runs[best + 1];
            runs[best].add(&next);
            for p in best + 1..n_runs - 1 {
                runs[p] = runs[p + 1];
            }
            n_runs -= 1;
        }
        for run in &runs[..n_runs] {
            if let Some(patch) = self.strip_patch(f, run) {
                out.patch[out.count] = patch;
                out.count += 1;
            }
        }
    }

    /// The loads of strips `a .. b` (module docs) added to the runs in order, an unloaded
    /// strip closing the open run; [`batch::LANES`] strips at a time.
    #[inline(always)]
    fn add_strips(&self, f: &Frame, rail_z: f64, a: usize, b: usize, runs: &mut Runs) {
        if self.strips.rule == StripRule::Parabola {
            self.add_parabolic_strips(f, rail_z, a, b, runs);
            return;
        }
        let mut from = a;
        while from < b {
            let m = (b - from).min(batch::LANES);
            self.strip_block(f, rail_z, from, m, runs);
            from += m;
        }
    }

    /// The strips `from .. from + m` (m <= `LANES`). The envelope point and its rates along s
    /// as `envelope_rate`, from the strip's stored wheel values; the normal of the envelope
    /// curve, (-dz, du) / |(du, dz)| in side coordinates, is the surface normal (the
    /// silhouette's tangent is normal to it), so cos(gamma) = du / L, sin(gamma) = dz / L,
    /// and the load over the strip's arc L ds is c h L ds = c (-g) du ds with
    /// h = -g cos(gamma). Lane by lane in passes (envelope, rail, coefficient, load), then
    /// the runs in order: each strip's values are those of one strip at a time, bit for bit.
    #[inline(always)]
    fn strip_block(&self, f: &Frame, rail_z: f64, from: usize, m: usize, runs: &mut Runs) {
        const L: usize = batch::LANES;
        let m = m.min(L);
        let t = &self.strips;
        let (r, dr, d2r, eta) = (
            batch::block(&t.r, from),
            batch::block(&t.dr, from),
            batch::block(&t.d2r, from),
            batch::block(&t.eta, from),
        );
        let e = crate::simd::dispatch(
            #[inline(always)]
            || envelope_rates(f, r, dr, d2r, eta),
        );
        let (kw, inv_a, ds) = (
            batch::block(&t.kw, from),
            batch::block(&t.inv_a, from),
            batch::block(&t.ds, from),
        );
        let (r, a_curv, s) = (
            batch::block(&t.r, from),
            batch::block(&t.a_curv, from),
            batch::block(&t.s, from),
        );
        let (u, z, du, dz, x) = (&e.u, &e.z, &e.du, &e.dz, &e.x);
        let (mut g, mut b_curv, mut coef) = ([0.0f64; L], [0.0f64; L], [0.0f64; L]);
        for j in 0..m {
            let (height, rail_curvature) = self.lanes.height_curvature(u[j]);
            g[j] = z[j] - height - rail_z;
            b_curv[j] = 0.5 * (kw[j] - rail_curvature);
            // Loaded only where the gap is negative and the envelope faces the rail (du > 0).
            if g[j] < 0.0 && du[j] > 0.0 {
                coef[j] = t.coefficient(
                    &self.hertz,
                    inv_a[j],
                    b_curv[j].max(MIN_CURVATURE),
                    self.e_star,
                );
            }
        }
        let (load, inv_l) = crate::simd::dispatch(
            #[inline(always)]
            || strip_loads(&coef, &g, du, dz, ds),
        );
        for j in 0..m {
            if !(g[j] < 0.0 && du[j] > 0.0) {
                runs.open = false;
                continue;
            }
            let load = load[j];
            if !load.is_finite() {
                continue;
            }
            let (sg, cg) = (dz[j] * inv_l[j], du[j] * inv_l[j]);
            runs.add(&Run {
                load,
                fu: -load * sg,
                fz: load * cg,
                u: load * u[j],
                z: load * z[j],
                x: load * x[j],
                a_curv: load * a_curv[j],
                b_curv: load * b_curv[j],
                radius: load * r[j],
                s: load * s[j],
            });
        }
    }

    /// [`Self::add_strips`] by `StripRule::Parabola` (out of line: inlined, it made the
    /// midpoint rule's walk 0.6 % dearer; the block loop is written out in both, as a shared
    /// helper taking the block as a closure made it 1.8 % dearer).
    #[inline(never)]
    fn add_parabolic_strips(&self, f: &Frame, rail_z: f64, a: usize, b: usize, runs: &mut Runs) {
        let mut from = a;
        while from < b {
            let m = (b - from).min(batch::LANES);
            self.parabola_block(f, rail_z, from, m, runs);
            from += m;
        }
    }

    /// [`Self::strip_block`]'s strips by `StripRule::Parabola`: the envelope points at each
    /// strip's start, middle and end (a start shared with the previous strip's end is
    /// evaluated once), their vertical gaps over the Hermite rail, and the interpenetration
    /// along the strip's normal h = -g cos(gamma), gamma the angle of the chord from start
    /// to end (the envelope's tangent there to second order); the load is c times
    /// [`strip_area`] over the chord's length, at the middle's point, curvatures and c;
    /// loaded where that area is positive and the chord faces the rail (du > 0).
    #[inline(always)]
    fn parabola_block(&self, f: &Frame, rail_z: f64, from: usize, m: usize, runs: &mut Runs) {
        const L: usize = batch::LANES;
        let t = &self.strips;
        let points = |eta: &Vec<f64>, r: &Vec<f64>, dr: &Vec<f64>| {
            let (eta, r, dr) = (
                batch::block(eta, from),
                batch::block(r, from),
                batch::block(dr, from),
            );
            crate::simd::dispatch(
                #[inline(always)]
                || batch::envelope_block(f, eta, r, dr),
            )
        };
        let (u_mid, z_mid) = points(&t.eta, &t.r, &t.dr);
        let (u_hi, z_hi) = points(&t.hi_eta, &t.hi_r, &t.hi_dr);
        let joined = batch::block(&t.joined, from);
        let (kw, inv_a, a_curv) = (
            batch::block(&t.kw, from),
            batch::block(&t.inv_a, from),
            batch::block(&t.a_curv, from),
        );
        let (r, dr, s, eta) = (
            batch::block(&t.r, from),
            batch::block(&t.dr, from),
            batch::block(&t.s, from),
            batch::block(&t.eta, from),
        );
        // The previous lane's end: its point (u, z) and vertical gap.
        let mut previous = (f64::NAN, f64::NAN, f64::NAN);
        for j in 0..m.min(L) {
            let (u_lo, z_lo, g_lo) = if j > 0 && joined[j] {
                previous
            } else {
                let k = from + j;
                let (u, z, _) = f.envelope(t.lo_eta[k], t.lo_r[k], t.lo_dr[k]);
                let (height, _) = self.lanes.height_curvature(u);
                (u, z, z - height - rail_z)
            };
            let (height, _) = self.lanes.height_curvature(u_hi[j]);
            let g_hi = z_hi[j] - height - rail_z;
            previous = (u_hi[j], z_hi[j], g_hi);
            let (height, rail_curvature) = self.lanes.height_curvature(u_mid[j]);
            let g_mid = z_mid[j] - height - rail_z;
            let (du, dz) = (u_hi[j] - u_lo, z_hi[j] - z_lo);
            let chord = (du * du + dz * dz).sqrt();
            let cos_gamma = du / chord;
            let area = strip_area(
                [-g_lo * cos_gamma, -g_mid * cos_gamma, -g_hi * cos_gamma],
                chord,
            );
            if !(area > 0.0 && du > 0.0) {
                runs.open = false;
                continue;
            }
            let b_curv = 0.5 * (kw[j] - rail_curvature);
            let load = t.coefficient(
                &self.hertz,
                inv_a[j],
                b_curv.max(MIN_CURVATURE),
                self.e_star,
            ) * area;
            if !load.is_finite() {
                continue;
            }
            let sin_gamma = dz / chord;
            // The middle's lead on the envelope (`Frame::envelope`'s x).
            let st = (-dr[j] * f.tps).clamp(-0.95, 0.95);
            let x = -eta[j] * f.sps + r[j] * st * f.cps;
            runs.add(&Run {
                load,
                fu: -load * sin_gamma,
                fz: load * cos_gamma,
                u: load * u_mid[j],
                z: load * z_mid[j],
                x: load * x,
                a_curv: load * a_curv[j],
                b_curv: load * b_curv,
                radius: load * r[j],
                s: load * s[j],
            });
        }
    }

    /// The patch of one run of strips: its force vector, centroid and Hertz ellipse.
    fn strip_patch(&self, f: &Frame, run: &Run) -> Option<ContactPatch> {
        let normal_force = (run.fu * run.fu + run.fz * run.fz).sqrt();
        if !(normal_force > 0.0 && run.load > 0.0) {
            return None;
        }
        let wt = 1.0 / run.load;
        // Normal (-sin gamma, cos gamma) in side coordinates along the force.
        let gamma = (-run.fu).atan2(run.fz);
        let (a_curv, b_curv) = (run.a_curv * wt, run.b_curv * wt);
        // K_h and the ellipse from one table lookup (`hertz_with`'s, the same bits).
        let shape = hertz_shape(&self.hertz, a_curv, b_curv, self.e_star);
        let k_h = shape.stiffness;
        let penetration = (normal_force / k_h).powf(2.0 / 3.0);
        let hertz = shape.at(self.e_star, penetration);
        let (normal, longitudinal, lateral) = f.contact_frame(gamma);
        Some(ContactPatch {
            penetration,
            point: f.track_point(run.u * wt, run.z * wt, run.x * wt),
            normal,
            longitudinal,
            lateral,
            contact_angle: gamma,
            rolling_radius: run.radius * wt,
            semi_axis_a: hertz.semi_axis_a,
            semi_axis_b: hertz.semi_axis_b,
            hertz_stiffness: k_h,
            wheel_y: run.s * wt,
            peak_pressure_factor: 1.5,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::contact::{ContactGeometry, NormalModel};
    use crate::model::profile::{RailProfile, WheelProfile};

    /// (The window's extension as it was, one gap at a time: the reference.) The window's start moved down while the interval below it may touch or its gap falls
    /// outwards (g_a .. g_d: the gaps at lo - 2 .. lo + 1), not below `reach_lo`; `last` is the
    /// last sample in reach.
    fn extend_start(
        mut lo: usize,
        reach_lo: usize,
        last: usize,
        gap: &mut impl FnMut(usize) -> f64,
    ) -> usize {
        let mut gc = gap(lo);
        let mut gd = if lo < last { gap(lo + 1) } else { f64::NAN };
        while lo > reach_lo {
            let gb = gap(lo - 1);
            let ga = if lo - 1 > reach_lo {
                gap(lo - 2)
            } else {
                f64::NAN
            };
            if interval_clear(gb, gc, ga - 2.0 * gb + gc, gb - 2.0 * gc + gd) && gb >= gc {
                break;
            }
            lo -= 1;
            gd = gc;
            gc = gb;
        }
        lo
    }

    /// The strip contact as it was before the batched evaluation (one node gap and one
    /// strip at a time, the rail table's own lookups): the reference the batched code must
    /// reproduce bit for bit.
    fn one_at_a_time(
        c: &WheelRailContact,
        side: Side,
        pose: &WheelsetPose,
        rail_z: f64,
        narrow: bool,
        out: &mut Patches,
    ) {
        out.count = 0;
        let Some((f, reach_lo, last, mut lo, hi)) =
            c.strip_span(side, pose, &PoseTrig::of(pose), narrow)
        else {
            return;
        };
        let w = &c.wheel;
        let mut gap = |i: usize| {
            if !w.contactable[i] {
                return f64::INFINITY;
            }
            let eta = c.tape_offset + w.s0 + i as f64 * w.ds;
            let (u, z, _) = f.envelope(eta, w.radius[i], w.radius_slope[i]);
            z - c.rail.height_linear(u) - rail_z
        };
        if narrow {
            lo = extend_start(lo, reach_lo, last, &mut gap);
        }
        let t = &c.strips;
        let mut runs = Runs {
            run: [Run::default(); MAX_RUNS],
            count: 0,
            open: false,
        };
        let mut gm = if lo > reach_lo { gap(lo - 1) } else { f64::NAN };
        let (mut g0, mut g1) = (gap(lo), gap(lo + 1));
        let mut k = lo;
        while k < last {
            let g2 = if k + 2 <= last { gap(k + 2) } else { f64::NAN };
            let clear = !(g0.is_finite() && g1.is_finite())
                || interval_clear(g0, g1, gm - 2.0 * g0 + g1, g0 - 2.0 * g1 + g2);
            if clear {
                runs.open = false;
                if k + 1 >= hi && g2 >= g1 {
                    break;
                }
            } else {
                let (a, b) = t.of(k);
                for j in a..b {
                    let (r, dr) = (t.r[j], t.dr[j]);
                    let st = (-dr * f.tps).clamp(-0.95, 0.95);
                    let ct = (1.0 - st * st).sqrt();
                    let dst = if st.abs() < 0.95 {
                        -t.d2r[j] * f.tps
                    } else {
                        0.0
                    };
                    let dct = -st * dst / ct;
                    let up = t.eta[j] * f.cps + r * st * f.sps;
                    let zp = -r * ct;
                    let dup = f.cps + (dr * st + r * dst) * f.sps;
                    let dzp = -dr * ct - r * dct;
                    let u = f.yw + up * f.cf - zp * f.sf;
                    let z = f.z + up * f.sf + zp * f.cf;
                    let du = dup * f.cf - dzp * f.sf;
                    let dz = dup * f.sf + dzp * f.cf;
                    let (height, rail_curvature) = c.rail.height_curvature(u);
                    let g = z - height - rail_z;
                    if !(g < 0.0 && du > 0.0) {
                        runs.open = false;
                        continue;
                    }
                    let b_curv = 0.5 * (t.kw[j] - rail_curvature);
                    let coef =
                        t.coefficient(&c.hertz, t.inv_a[j], b_curv.max(MIN_CURVATURE), c.e_star);
                    let load = coef * (-g) * du * t.ds[j];
                    if !load.is_finite() {
                        continue;
                    }
                    let inv_l = 1.0 / (du * du + dz * dz).sqrt();
                    let (sg, cg) = (dz * inv_l, du * inv_l);
                    let x = -t.eta[j] * f.sps + r * st * f.cps;
                    runs.add(&Run {
                        load,
                        fu: -load * sg,
                        fz: load * cg,
                        u: load * u,
                        z: load * z,
                        x: load * x,
                        a_curv: load * t.a_curv[j],
                        b_curv: load * b_curv,
                        radius: load * r,
                        s: load * t.s[j],
                    });
                }
            }
            gm = g0;
            g0 = g1;
            g1 = g2;
            k += 1;
        }
        // The merge and the patch description are not what the batching changed.
        c.patches_from_runs(&f, &mut runs, out);
    }

    #[test]
    fn clear_block_is_the_walk_test_lane_by_lane() {
        // The vectorised flags against the walk's own test (`interval_clear` after the
        // finiteness check) and the start's extension test (`interval_clear` with the gap
        // not falling outwards, no finiteness check) on gaps that exercise every branch: clear and touching
        // intervals, equal gaps, signed zeros, an infinite gap (a sample that cannot
        // touch), NaN (outside the reach) and second differences at the dip's edge.
        let values = [
            -1e-5,
            0.0,
            -0.0,
            2e-7,
            1e-6,
            1.5e-6,
            3e-6,
            5e-5,
            2.9e-4,
            3.1e-4,
            1e-3,
            f64::INFINITY,
            f64::NAN,
            -f64::INFINITY,
        ];
        let n = values.len();
        let mut compared = 0;
        let (mut clear_seen, mut stop_seen) = ([false; 2], [false; 2]);
        for seed in 0..4000usize {
            // Gaps drawn from the values by a fixed index pattern (every combination of
            // neighbours occurs over the seeds).
            let mut g = [0.0f64; GAP_PAD];
            for (i, x) in g.iter_mut().enumerate() {
                *x = values[(seed / n.pow((i % 3) as u32) + 7 * i + seed * i) % n];
            }
            let near: [f64; GAP_PAD] = core::array::from_fn(|i| ((seed + 3 * i) % 7) as f64 * 0.3);
            let (flags, stops, margins, slopes) = crate::simd::dispatch(
                #[inline(always)]
                || clear_block(&g, &near),
            );
            let (base, base_stops, base_margins, base_slopes) = crate::simd::baseline(
                #[inline(always)]
                || clear_block(&g, &near),
            );
            for j in 0..batch::LANES {
                let (gm, g0, g1, g2) = (g[j], g[j + 1], g[j + 2], g[j + 3]);
                let (d0, d1) = (gm - 2.0 * g0 + g1, g0 - 2.0 * g1 + g2);
                let walk = !(g0.is_finite() && g1.is_finite()) || interval_clear(g0, g1, d0, d1);
                // `extend_start`'s test of this interval (its gb, gc are g0, g1).
                let stop = interval_clear(g0, g1, d0, d1) && g0 >= g1;
                let at = format!("{gm:e} {g0:e} {g1:e} {g2:e}");
                assert_eq!((flags[j], stops[j]), (walk, stop), "{at}");
                assert_eq!((base[j], base_stops[j]), (walk, stop), "{at}");
                // The margin: lower - dip where both gaps are finite (its sign the walk's
                // answer), +inf where the interval is clear whatever the pose.
                let margin = if g0.is_finite() && g1.is_finite() {
                    let dip = if d0.is_finite() && d1.is_finite() {
                        0.5 * d0.abs().max(d1.abs()) + DIP_MARGIN
                    } else {
                        SKIP_GAP
                    };
                    g0.min(g1) - dip
                } else {
                    f64::INFINITY
                };
                let slope = near[j..j + 4].iter().fold(0.0f64, |s, &x| s.max(x));
                assert_eq!((slopes[j], base_slopes[j]), (slope, slope));
                for m in [margins[j], base_margins[j]] {
                    assert_eq!(m.to_bits(), margin.to_bits(), "{at}");
                    assert_eq!(m > 0.0, walk, "{at}");
                }
                clear_seen[usize::from(walk)] = true;
                stop_seen[usize::from(stop)] = true;
                compared += 1;
            }
        }
        assert!(compared > 30_000 && clear_seen == [true; 2] && stop_seen == [true; 2]);
    }

    #[test]
    fn batched_strips_are_the_one_at_a_time_strips_bit_for_bit() {
        // Over lateral shifts, yaw, roll and depths from a light tread contact to deep
        // flange contact, on both sides, at 1:40 and 1:20, in the search window and over the
        // rail head's whole reach (longer than the gap cache holds): every patch the same to
        // the last bit (Debug prints each f64 so that it reads back to its bits, and tells -0
        // from 0).
        let mut compared = 0;
        for inclination in [0.025, 0.05] {
            let g = ContactGeometry {
                rail_inclination: inclination,
                ..ContactGeometry::default()
            };
            let c = WheelRailContact::new(&WheelProfile::s1002(), &RailProfile::uic60(), &g)
                .unwrap()
                .with_normal_model(NormalModel::Strips);
            let (mut batched, mut reference) = (Patches::default(), Patches::default());
            for iy in -30i32..=30 {
                let y = iy as f64 * 0.33e-3;
                for yaw in [-0.03, 0.0, 0.009] {
                    let Some((rest, _, _)) = c.rigid_contact(y, yaw, 0.0, 0.0) else {
                        continue;
                    };
                    for (m, depth) in [3e-6, 60e-6, 200e-6].into_iter().enumerate() {
                        let pose = WheelsetPose {
                            z: rest.z - depth,
                            roll: rest.roll + [-3e-3, 0.0, 2e-3][m],
                            ..rest
                        };
                        for (side, narrow) in [Side::Left, Side::Right]
                            .into_iter()
                            .flat_map(|side| [(side, true), (side, false)])
                        {
                            c.strip_patches(side, &pose, 2e-5, narrow, &mut batched);
                            one_at_a_time(&c, side, &pose, 2e-5, narrow, &mut reference);
                            assert_eq!(
                                format!("{:?}", batched.as_slice()),
                                format!("{:?}", reference.as_slice()),
                                "{pose:?} {side:?} narrow {narrow}"
                            );
                            compared += reference.count;
                        }
                    }
                }
            }
        }
        assert!(compared > 1000, "{compared}");
    }

    #[test]
    fn the_interval_cut_has_one_strip_per_tread_interval() {
        // `StripCut::Interval` against `StripCut::Arc` on S1002: one strip instead of two on
        // every interval whose profile slope is below 0.2 (the arc within 2 % of 0.5 mm), the
        // same cut elsewhere (the flange, its root), and the whole cut's strips cover each
        // interval exactly (their lengths along s sum to the interval's).
        let arc = standard_strips(StripCut::Arc);
        let interval = standard_strips(StripCut::Interval);
        let w = &arc.wheel;
        let arc_length = |i: usize| w.ds * (1.0 + w.radius_slope[i].powi(2)).sqrt();
        let (mut tread, mut other) = (0, 0);
        for i in 0..w.radius.len() - 1 {
            let (a0, a1) = arc.strips.of(i);
            let (b0, b1) = interval.strips.of(i);
            if a1 == a0 {
                assert_eq!(b1, b0, "interval {i}: not contactable in both");
                continue;
            }
            let slope = w.radius_slope[i].abs();
            if slope < 0.19 {
                // (`Arc` cuts in two wherever the arc exceeds 0.5 mm by a rounding: slopes
                // above 1e-8; an exactly flat interval stays one strip.)
                let expected = if arc_length(i) > STRIP_ARC { 2 } else { 1 };
                assert_eq!(
                    (a1 - a0, b1 - b0),
                    (expected, 1),
                    "tread interval {i}, slope {slope}"
                );
                tread += usize::from(expected == 2);
            } else if slope > 0.21 {
                assert_eq!(a1 - a0, b1 - b0, "interval {i}, slope {slope}");
                other += 1;
            }
            for t in [&arc.strips, &interval.strips] {
                let (j0, j1) = t.of(i);
                let length: f64 = t.ds[j0..j1].iter().sum();
                assert!((length - w.ds).abs() < 1e-15, "interval {i}: {length}");
            }
        }
        assert!(tread > 100 && other > 10, "{tread} {other}");
    }

    #[test]
    fn the_interval_cut_carries_the_arc_cuts_load_within_the_midpoint_ripple() {
        // Over the loaded poses of the window tests (tread, flange root and flange contact,
        // 20-90 um deep, yawed and rolled, 1 kN .. 1 MN): each wheel's total normal force with one strip per
        // tread interval (w = 0.5 mm) against two (0.25 mm). The midpoint rule on a Hertz
        // patch of lateral semi-axis b, h = delta (1 - (y / b)^2), clipped at the edges, is off
        // by a ripple of mean zero and amplitude up to 3 w^2 / (8 b^2) of the exact load
        // (1.56 % at b = 4 mm, w = 1 mm; 0.39 % at w = 0.5 mm, computed over the edges'
        // positions): so the two cuts differ by at most the sum of their bounds,
        // 3 (0.5^2 + 0.25^2) mm^2 / (8 b^2), with b the patch's own semi-axis.
        let arc = standard_strips(StripCut::Arc);
        let interval = standard_strips(StripCut::Interval);
        let (mut fine, mut coarse) = (Patches::default(), Patches::default());
        let (mut compared, mut worst) = (0, 0.0f64);
        for (side, pose, rail_z) in crate::model::contact::tests::loaded_poses(&arc) {
            arc.patches(side, &pose, rail_z, &mut fine);
            interval.patches(side, &pose, rail_z, &mut coarse);
            let total = |p: &Patches| p.as_slice().iter().map(|q| q.hertz_force()).sum::<f64>();
            let (f_fine, f_coarse) = (total(&fine), total(&coarse));
            // Wheel forces the wagon meets (P0 = 33 kN, peaks to ~0.5 MN); the deepest poses
            // in the conformal tread give 3-6 MN over patches 24 mm wide, whose gap is not
            // the parabola of the bound (their difference, to 0.11 %, is above it).
            if !(1e3..1e6).contains(&f_fine) {
                continue;
            }
            let b = fine
                .as_slice()
                .iter()
                .map(|q| q.semi_axis_b.min(q.semi_axis_a))
                .fold(f64::INFINITY, f64::min);
            let bound = 3.0 * (0.5e-3f64.powi(2) + 0.25e-3f64.powi(2)) / (8.0 * b * b);
            let relative = (f_coarse - f_fine).abs() / f_fine;
            assert!(
                relative <= bound,
                "{side:?} {pose:?}: {f_coarse} N against {f_fine} N ({relative:.2e} > {bound:.2e}, b = {b:.2e} m)"
            );
            worst = worst.max(relative / bound);
            compared += 1;
        }
        println!("interval cut: {compared} wheels, largest difference {worst:.3} of the bound");
        // (Measured: 16 wheels, at most 0.14 of the bound; 1 % at 6.7 kN, 0.2 % above 40 kN.)
        assert!(compared > 10 && worst > 0.0, "{compared} {worst}");
    }

    #[test]
    fn parabola_area_is_the_integral_of_the_clipped_parabola() {
        // Against a 40,000-point midpoint sum of max(0, q(a)) (its error below 1e-8 of the
        // integral where q is smooth, and h_max w / 40,000 at most across a root), over
        // random strips with every sign pattern of the three values, concave and convex:
        // Simpson's rule on the positive parts is exact for a parabola.
        use crate::model::contact::tests::Noise;
        let mut noise = Noise(0x2545_f491_4f6c_dd1d);
        let mut loaded = 0;
        for case in 0..4000 {
            let w = 0.2e-3 + 0.8e-3 * (0.5 + 0.5 * noise.next());
            let scale = [1e-8, 1e-6, 1e-4][case % 3];
            let h = [
                noise.next() * scale,
                noise.next() * scale,
                noise.next() * scale,
            ];
            let q = |a: f64| {
                let t = a / w;
                h[1] + t * (h[2] - h[0]) + 2.0 * t * t * (h[0] + h[2] - 2.0 * h[1])
            };
            let n = 40_000;
            let sum: f64 = (0..n)
                .map(|i| q(-0.5 * w + (i as f64 + 0.5) * w / n as f64).max(0.0))
                .sum::<f64>()
                * (w / n as f64);
            let found = parabola_area(h, w);
            let h_max = h.iter().fold(0.0f64, |m, &x| m.max(x.abs()));
            let tolerance = 1e-7 * sum + 2.0 * h_max * w / n as f64;
            assert!(
                (found - sum).abs() <= tolerance && found >= 0.0,
                "h {h:?} w {w}: {found} against {sum}"
            );
            loaded += usize::from(found > 0.0);
        }
        assert!(loaded > 2000 && loaded < 3900, "{loaded}");
        // Where q is the line through its ends (h_mid their mean), the root is the line's.
        let line = parabola_area([-1e-6, 0.0, 1e-6], 1e-3);
        assert!((line - 0.25e-9).abs() < 1e-22, "{line}");
        // Non-finite values carry nothing.
        assert_eq!(parabola_area([f64::NAN, 1e-6, 1e-6], 1e-3), 0.0);
    }

    #[test]
    fn strip_area_is_continuous_where_the_parabola_gives_way() {
        // Across the second difference at which the parabola gives way to the midpoint
        // rule (1 and 2 times SMOOTH_CURVATURE w^2 / 4) the area moves by no more than the
        // values do; beyond twice it is the midpoint rule's.
        let w = 0.5e-3;
        let limit = SMOOTH_CURVATURE * 0.25 * w * w;
        let at = |d2: f64| strip_area([1e-5 + d2, 1e-5, 1e-5], w);
        for edge in [limit, 2.0 * limit] {
            let (below, above) = (at(edge * (1.0 - 1e-9)), at(edge * (1.0 + 1e-9)));
            assert!(
                (below - above).abs() <= 1e-8 * below.abs().max(1e-12),
                "{below} {above}"
            );
        }
        assert_eq!(at(3.0 * limit), 1e-5 * w);
    }

    #[test]
    fn parabolic_strips_carry_the_fine_strips_load() {
        // The wheels of `loaded_poses` (1 kN .. 1 MN, tread to flange, yawed and rolled):
        // each wheel's total vertical force by the parabolic rule on one strip per tread
        // interval (`normal_contact` 5) against the midpoint rule on strips of 0.05 mm
        // (`StripCut::Fine`, `normal_contact` 6: its own ripple 3 w^2 / (8 b^2) is below
        // 1e-4 for patch semi-axes b >= 2 mm): within 0.3 % (measured: 0.24 %, on a 160-kN
        // flange contact 315 um deep), where the default midpoint strips (0.25 mm on the
        // tread) are off by up to 14 % (measured: a 1-kN flange contact at y = -7.5 mm).
        let fine = standard_strips(StripCut::Fine);
        let parabolic = standard_strips(StripCut::Interval).with_strip_rule(StripRule::Parabola);
        let midpoint = standard_strips(StripCut::Arc);
        let vertical = |p: &Patches| {
            p.as_slice()
                .iter()
                .map(|q| q.hertz_force() * q.normal.z)
                .sum::<f64>()
        };
        let (mut pf, mut pc) = (Patches::default(), Patches::default());
        let (mut compared, mut worst, mut worst_midpoint) = (0, 0.0f64, 0.0f64);
        for (side, pose, rail_z) in crate::model::contact::tests::loaded_poses(&fine) {
            fine.patches(side, &pose, rail_z, &mut pf);
            let reference = vertical(&pf);
            if !(1e3..1e6).contains(&reference) {
                continue;
            }
            parabolic.patches(side, &pose, rail_z, &mut pc);
            worst = worst.max((vertical(&pc) / reference - 1.0).abs());
            midpoint.patches(side, &pose, rail_z, &mut pc);
            worst_midpoint = worst_midpoint.max((vertical(&pc) / reference - 1.0).abs());
            compared += 1;
        }
        println!(
            "{compared} wheels: parabolic within {worst:.2e} of the fine strips, the default midpoint strips within {worst_midpoint:.2e}"
        );
        assert!(compared > 10 && worst < 3e-3, "{compared} {worst}");
        assert!(worst_midpoint > 0.1, "{worst_midpoint}");
    }

    #[test]
    fn parabolic_strips_resolve_a_vanishing_patch() {
        // A tread wheel lifted through its last microns (the rest pose at lateral shifts 0,
        // 3 and -4 mm, yaw 1 mrad, sunk by 20 um down to 0.3 um, 6.6 kN down to 11 N): the
        // parabolic strips against the fine ones within 0.1 % at 20 um, 0.5 % at 5 um, 1 % at
        // 1 um and 4 % at 0.3 um (measured: 0.02 %, 0.18 %, 0.34 % and 1.9 %; the fine strips'
        // own ripple grows as the patch narrows towards their 0.05 mm), where the midpoint
        // rule on one strip per tread interval is off by more than 20 % (measured: up to 15 %
        // at 1 um, and nothing carried at 0.3 um, its one loaded strip left between midpoints).
        let fine = standard_strips(StripCut::Fine);
        let parabolic = standard_strips(StripCut::Interval).with_strip_rule(StripRule::Parabola);
        let wide = standard_strips(StripCut::Interval);
        let (mut pf, mut pc) = (Patches::default(), Patches::default());
        let vertical = |c: &WheelRailContact, pose: &WheelsetPose, p: &mut Patches| {
            c.patches(Side::Left, pose, 0.0, p);
            p.as_slice()
                .iter()
                .map(|q| q.hertz_force() * q.normal.z)
                .sum::<f64>()
        };
        let mut worst_wide = 0.0f64;
        for y in [0.0, 3e-3, -4e-3] {
            let (rest, _, _) = fine.rigid_contact(y, 1e-3, 0.0, 0.0).expect("on the rail");
            for (depth, tolerance) in [(20e-6, 1e-3), (5e-6, 5e-3), (1e-6, 1e-2), (0.3e-6, 4e-2)] {
                let pose = WheelsetPose {
                    z: rest.z - depth,
                    ..rest
                };
                let reference = vertical(&fine, &pose, &mut pf);
                let found = vertical(&parabolic, &pose, &mut pc);
                let error = (found / reference - 1.0).abs();
                assert!(
                    error < tolerance,
                    "y {y} depth {depth}: {found} N against {reference} N"
                );
                worst_wide =
                    worst_wide.max((vertical(&wide, &pose, &mut pc) / reference - 1.0).abs());
            }
        }
        assert!(worst_wide > 0.2, "{worst_wide}");
    }

    /// The standard S1002 / UIC60 strip contact cut by `cut`.
    fn standard_strips(cut: StripCut) -> WheelRailContact {
        WheelRailContact::new(
            &WheelProfile::s1002(),
            &RailProfile::uic60(),
            &ContactGeometry::default(),
        )
        .unwrap()
        .with_normal_model(NormalModel::Strips)
        .with_strip_cut(cut)
    }

    #[test]
    fn dispatched_kernels_are_the_baseline_kernels_bit_for_bit() {
        // The kernels run through `simd::dispatch` (AVX2 where this CPU has it) against the
        // same calls held on the baseline instance (SSE2 on x86_64): the strip contact (the
        // envelope rates, the loads, the node gaps) and the Hertz contact (the scan's node
        // gaps) over shifts, yaws, depths and rolls on both sides, every patch the same to
        // the last bit (Debug, as above). Element-wise IEEE arithmetic rounds each lane
        // alike at any width, so the two must agree wherever the CPU runs them.
        use crate::simd::{tests::with_level, Level};
        let base = WheelRailContact::new(
            &WheelProfile::s1002(),
            &RailProfile::uic60(),
            &ContactGeometry::default(),
        )
        .unwrap();
        let mut compared = 0;
        for model in [NormalModel::Strips, NormalModel::Hertz] {
            let c = base.clone().with_normal_model(model);
            let (mut dispatched, mut baseline) = (Patches::default(), Patches::default());
            for iy in -24i32..=24 {
                let y = iy as f64 * 0.41e-3;
                for yaw in [-0.02, 0.0, 0.013] {
                    let Some((rest, _, _)) = c.rigid_contact(y, yaw, 0.0, 0.0) else {
                        continue;
                    };
                    for (m, depth) in [5e-6, 80e-6, 250e-6].into_iter().enumerate() {
                        let pose = WheelsetPose {
                            z: rest.z - depth,
                            roll: rest.roll + [2e-3, 0.0, -3e-3][m],
                            ..rest
                        };
                        for side in [Side::Left, Side::Right] {
                            c.patches(side, &pose, -1e-5, &mut dispatched);
                            with_level(Level::Baseline, || {
                                c.patches(side, &pose, -1e-5, &mut baseline)
                            });
                            assert_eq!(
                                format!("{:?}", dispatched.as_slice()),
                                format!("{:?}", baseline.as_slice()),
                                "{model:?} {pose:?} {side:?}"
                            );
                            compared += baseline.count;
                        }
                    }
                }
            }
        }
        assert!(compared > 500, "{compared}");
        if !crate::simd::tests::avx2_available() {
            eprintln!("no AVX2 on this CPU: both calls ran the baseline kernels");
        }
    }
}
