//! Non-Hertzian normal contact by the approximate method of Kik and Piotrowski (W. Kik,
//! J. Piotrowski, "A fast, approximate method to calculate normal load at contact between
//! wheel and rail and creep forces during rolling", 2nd Mini Conference on Contact Mechanics,
//! Budapest 1996; J. Piotrowski, W. Kik, Vehicle System Dynamics 46 (2008) 27-48).
//!
//! Hertz needs constant curvatures across the patch. At the conformal flange root of S1002 on
//! UIC60 the curvatures change across a patch that is tens of millimetres wide, and Hertz's
//! ellipse is then too small and its pressure too high (Manchester case A-2.2, right wheel
//! at 6 mm: 24 % above CONTACT's exact half-space solution). The method takes the patch shape
//! from the real gap instead:
//!
//! ```text
//!   separation      g(t)  >= 0, along the contact normal, t lateral in the contact plane,
//!                         g(0) = 0 at the deepest point (the origin)
//!   virtual depth   d0 = eps delta, eps = 0.55           (the surfaces are interpenetrated
//!   interpenetration h(t) = d0 - g(t) > 0 on the patch      by eps delta, not delta: elastic
//!                                                           displacement outside the patch)
//!   strip length    x_l(t) = sqrt(h(t) / A(t)),   A = 1/(2 R_x) the rolling-direction
//!                                                 relative curvature
//!   pressure        p(x, t) = (p0 / x0) sqrt(x_l(t)^2 - x^2),   x0 = x_l(0)
//!   normal force    N = (p0 / x0) I2,            I2 = int (pi/2) x_l(t)^2 dt
//!   approach        delta = 1/(pi E*) int int p / r dA at the origin
//!                         = (p0 / x0) I1 / (pi E*),  I1 = int J(x_l(t), t) dt,
//!   so              N = pi E* delta I2 / I1,   p0 = N x0 / I2,
//! ```
//!
//! with E* = E / (2 (1 - nu^2)) for two bodies of the same steel (Johnson's combined modulus),
//! and the strip integral of the half-space kernel in closed form (x = L cos phi):
//!
//! ```text
//!   J(L, c) = int_{-L}^{L} sqrt(L^2 - x^2) / sqrt(x^2 + c^2) dx
//!           = 2 sqrt(L^2 + c^2) (K(k) - E(k)),   k^2 = L^2 / (L^2 + c^2)
//! ```
//!
//! For a circular Hertz contact with eps = 1/2 every line above is exact (a^2 = R delta and the
//! semi-elliptic pressure), so the method reduces to Hertz there; eps = 0.55 is the authors'
//! compromise over the ellipticities of wheel-rail contact (measured against Hertz in the
//! tests below). Integration: Gauss-Legendre on each side of the origin in tau with
//! t = edge * tau^2, which removes the logarithmic singularity of J at t = 0.
//!
//! The caller describes the gap by a function of any monotone profile parameter `s`
//! ([`Section`]); this module knows nothing of wheels and rails.

use std::f64::consts::PI;

/// The ratios of the virtual to the real penetration that set the patch's lateral extent
/// and its length (module doc: the lateral one is eps; the strip half-length is
/// x_l^2 = (longitudinal / lateral) h / A, so x0^2 = longitudinal delta / A).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VirtualPenetration {
    /// eps_y: the interpenetration depth is eps_y delta.
    pub lateral: f64,
    /// eps_x: the length at the origin is sqrt(eps_x delta / A).
    pub longitudinal: f64,
}

/// The authors' single ratio (Kik & Piotrowski 1996): 0.55 in both directions.
pub const KIK_PIOTROWSKI: VirtualPenetration = VirtualPenetration {
    lateral: 0.55,
    longitudinal: 0.55,
};

impl VirtualPenetration {
    /// The ratios that make the method exact for a Hertzian gap A x^2 + B t^2: Hertz's
    /// semi-axes satisfy A a^2 + B b^2 = delta (Johnson 1985, eqs. 4.39; checked in the
    /// tests), so eps_x = A a^2 / delta and eps_y = 1 - eps_x = B b^2 / delta. `a` is Hertz's
    /// rolling-direction semi-axis for the rolling curvature `a_curv` 1/m at `penetration`.
    pub fn hertzian(a_curv: f64, a: f64, penetration: f64) -> Option<VirtualPenetration> {
        let eps_x = a_curv * a * a / penetration;
        (eps_x > 0.0 && eps_x < 1.0).then_some(VirtualPenetration {
            lateral: 1.0 - eps_x,
            longitudinal: eps_x,
        })
    }
}

/// Gauss-Legendre nodes on each side of the origin.
const NODES: usize = 8;

/// Gauss-Legendre abscissae and weights on [0, 1] for 8 nodes (Abramowitz & Stegun 25.4.30:
/// +-x_i on [-1, 1] mapped to (1 +- x_i) / 2).
const GAUSS_X: [f64; NODES] = gauss_legendre_8().0;
const GAUSS_W: [f64; NODES] = gauss_legendre_8().1;

const fn gauss_legendre_8() -> ([f64; NODES], [f64; NODES]) {
    const X: [f64; 4] = [
        0.183_434_642_495_649_8,
        0.525_532_409_916_329,
        0.796_666_477_413_626_7,
        0.960_289_856_497_536_3,
    ];
    const W: [f64; 4] = [
        0.362_683_783_378_362,
        0.313_706_645_877_887_3,
        0.222_381_034_453_374_5,
        0.101_228_536_290_376_3,
    ];
    let mut x = [0.0; NODES];
    let mut w = [0.0; NODES];
    let mut i = 0;
    while i < 4 {
        x[3 - i] = 0.5 * (1.0 - X[i]);
        x[4 + i] = 0.5 * (1.0 + X[i]);
        w[3 - i] = 0.5 * W[i];
        w[4 + i] = 0.5 * W[i];
        i += 1;
    }
    (x, w)
}

/// The gap at profile parameter `s`, as the caller's geometry gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    /// Lateral coordinate t in the contact plane, from the origin, m.
    pub lateral: f64,
    /// dt/ds, > 0.
    pub lateral_rate: f64,
    /// Undeformed separation along the contact normal of the origin, relative to the origin,
    /// m (0 at the origin, growing outwards).
    pub separation: f64,
    /// Relative curvature along the rolling direction A = (1/R1x + 1/R2x)/2, 1/m, > 0.
    pub longitudinal_curvature: f64,
    /// Angle of the local surface normal to the vertical, rad (a caller's convention).
    pub contact_angle: f64,
}

/// The non-Hertzian patch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NonHertzianPatch {
    /// Elastic normal force at the given approach, N.
    pub normal_force: f64,
    /// Pressure at the origin (the largest), Pa.
    pub peak_pressure: f64,
    /// Area of the patch, m^2.
    pub area: f64,
    /// Half of the patch's lateral extent, m.
    pub half_width: f64,
    /// Half-length of the ellipse with the patch's area and half-width, m (for creep).
    pub half_length: f64,
    /// Profile parameter of the centre of pressure, m.
    pub centre: f64,
    /// Pressure-weighted mean of the contact angle, rad: the direction of the resultant.
    pub contact_angle: f64,
    /// Profile parameters of the patch's edges, m.
    pub edges: (f64, f64),
}

/// Complete elliptic integrals K(m) - E(m) of parameter m = k^2 < 1, by the AGM.
fn k_minus_e(m: f64) -> f64 {
    let mut a = 1.0f64;
    let mut b = (1.0 - m).max(0.0).sqrt();
    let mut c2_sum = 0.5 * m;
    let mut pow = 0.5;
    for _ in 0..40 {
        let cn = 0.5 * (a - b);
        let an = 0.5 * (a + b);
        b = (a * b).sqrt();
        a = an;
        pow *= 2.0;
        c2_sum += pow * cn * cn;
        if cn.abs() < 1e-16 * a {
            break;
        }
    }
    PI / (2.0 * a) * c2_sum
}

/// J(L, c) = int_{-L}^{L} sqrt(L^2 - x^2) / sqrt(x^2 + c^2) dx, m (module doc).
fn strip_kernel(half_length: f64, distance: f64) -> f64 {
    let s2 = half_length * half_length + distance * distance;
    if s2 <= 0.0 {
        return 0.0;
    }
    2.0 * s2.sqrt() * k_minus_e(half_length * half_length / s2)
}

/// Where the separation reaches `depth` going from `origin` towards `bound` (same units as
/// s). Trials every `first_step` (the first crossing, not one beyond a hump), then regula
/// falsi (Illinois) closes the bracket to 0.1 um. Returns `bound` when the separation stays
/// below `depth` up to it.
fn edge<F: Fn(f64) -> Option<Section>>(
    section: &F,
    origin: f64,
    bound: f64,
    depth: f64,
    first_step: f64,
) -> f64 {
    let dir = (bound - origin).signum();
    let reach = (bound - origin).abs();
    let excess = |s: f64| match section(s) {
        Some(q) if q.separation.is_finite() => q.separation - depth,
        // No rail, or not contactable: outside the patch.
        _ => depth.max(1e-12),
    };
    // Inside: excess < 0.
    let (mut a, mut fa) = (0.0f64, -depth);
    let mut step = first_step.min(reach);
    let (mut c, mut fc);
    loop {
        c = step;
        fc = excess(origin + dir * c);
        if fc >= 0.0 {
            break;
        }
        if c >= reach {
            return bound;
        }
        a = c;
        fa = fc;
        // Linear steps: a doubling step could jump over a hump into another basin.
        step = (step + first_step).min(reach);
    }
    let mut last = 0i8;
    for _ in 0..40 {
        let x = (a - fa * (c - a) / (fc - fa)).clamp(a, c);
        let fx = excess(origin + dir * x);
        if fx == 0.0 {
            return origin + dir * x;
        }
        if fx < 0.0 {
            a = x;
            fa = fx;
            if last == -1 {
                fc *= 0.5;
            }
            last = -1;
        } else {
            c = x;
            fc = fx;
            if last == 1 {
                fa *= 0.5;
            }
            last = 1;
        }
        // 0.1 um.
        if c - a < 1e-7 {
            break;
        }
    }
    origin + dir * 0.5 * (a + c)
}

/// Lateral extent (t of the two edges, m) of the region where the separation is below
/// `depth` around `origin`, confined to [`lower`, `upper`]; `first_step` as in [`solve`].
pub fn lateral_extent<F: Fn(f64) -> Option<Section>>(
    section: &F,
    origin: f64,
    lower: f64,
    upper: f64,
    depth: f64,
    first_step: f64,
) -> Option<(f64, f64)> {
    let lo = section(edge(section, origin, lower, depth, first_step))?;
    let hi = section(edge(section, origin, upper, depth, first_step))?;
    Some((lo.lateral, hi.lateral))
}

/// Solves the normal problem for approach `penetration` (m, > 0) of the patch whose deepest
/// point is at profile parameter `origin`, with the patch confined to [`lower`, `upper`]
/// (the neighbouring patches' territory). `first_step` (m of s) is the first trial distance
/// of the edge search (about the expected half-width), `e_star` = E / (2 (1 - nu^2)) Pa,
/// `ratios` the virtual penetration ratios ([`KIK_PIOTROWSKI`] for the authors' method).
/// `None` when the gap is not described at the origin or the input is not physical.
#[allow(clippy::too_many_arguments)]
pub fn solve<F: Fn(f64) -> Option<Section>>(
    section: F,
    origin: f64,
    lower: f64,
    upper: f64,
    penetration: f64,
    e_star: f64,
    ratios: VirtualPenetration,
    first_step: f64,
) -> Option<NonHertzianPatch> {
    let (eps_y, eps_x) = (ratios.lateral, ratios.longitudinal);
    if !(penetration > 0.0 && penetration.is_finite() && e_star > 0.0) {
        return None;
    }
    if !(eps_y > 0.0 && eps_x > 0.0 && lower <= origin && origin <= upper) {
        return None;
    }
    let centre = section(origin)?;
    if centre.longitudinal_curvature.is_nan() || centre.longitudinal_curvature <= 0.0 {
        return None;
    }
    let depth = eps_y * penetration;
    let stretch = eps_x / eps_y;
    let x0 = (eps_x * penetration / centre.longitudinal_curvature).sqrt();
    let mut i1 = 0.0;
    let mut i2 = 0.0;
    let mut area = 0.0;
    let mut moment = 0.0;
    let mut angle = 0.0;
    let mut extent = [0.0f64; 2];
    let mut edges = [origin; 2];
    for (k, bound) in [lower, upper].into_iter().enumerate() {
        let e = edge(&section, origin, bound, depth, first_step);
        edges[k] = e;
        let span = e - origin;
        if span == 0.0 {
            continue;
        }
        if let Some(q) = section(e) {
            extent[k] = q.lateral;
        }
        for (&x, &w) in GAUSS_X.iter().zip(&GAUSS_W) {
            // s = origin + span tau^2, ds = 2 span tau dtau.
            let s = origin + span * x * x;
            let Some(q) = section(s) else { continue };
            let h = depth - q.separation;
            if !(h > 0.0 && q.longitudinal_curvature > 0.0) {
                continue;
            }
            let dt = (2.0 * span * x * w * q.lateral_rate).abs();
            let l2 = stretch * h / q.longitudinal_curvature;
            let l = l2.sqrt();
            let strip_load = 0.5 * PI * l2 * dt;
            i1 += strip_kernel(l, q.lateral) * dt;
            i2 += strip_load;
            area += 2.0 * l * dt;
            moment += s * strip_load;
            angle += q.contact_angle * strip_load;
        }
    }
    if !(i1 > 0.0 && i2 > 0.0) {
        return None;
    }
    let normal_force = PI * e_star * penetration * i2 / i1;
    let half_width = 0.5 * (extent[1] - extent[0]).abs();
    Some(NonHertzianPatch {
        normal_force,
        peak_pressure: normal_force * x0 / i2,
        area,
        half_width,
        half_length: if half_width > 0.0 {
            area / (PI * half_width)
        } else {
            0.0
        },
        centre: moment / i2,
        contact_angle: angle / i2,
        edges: (edges[0], edges[1]),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::contact::hertz;

    const E: f64 = 210e9;
    const NU: f64 = 0.28;

    fn e_star() -> f64 {
        E / (2.0 * (1.0 - NU * NU))
    }

    /// The gap of two bodies with constant relative curvatures: g = A x^2 + B t^2.
    fn paraboloid(a_curv: f64, b_curv: f64) -> impl Fn(f64) -> Option<Section> {
        move |s: f64| {
            Some(Section {
                lateral: s,
                lateral_rate: 1.0,
                separation: b_curv * s * s,
                longitudinal_curvature: a_curv,
                contact_angle: 0.0,
            })
        }
    }

    #[test]
    fn strip_kernel_matches_quadrature() {
        // J(L, c) by the midpoint rule in phi (x = L sin phi), 200,000 panels.
        for (l, c) in [(5e-3, 1e-3), (5e-3, 5e-3), (2e-3, 8e-3), (1e-3, 1e-6)] {
            let n = 200_000;
            let h = PI / n as f64;
            let mut sum = 0.0;
            for i in 0..n {
                let phi = -0.5 * PI + (i as f64 + 0.5) * h;
                let x = l * phi.sin();
                sum += l * l * phi.cos().powi(2) / (x * x + c * c).sqrt() * h;
            }
            let j = strip_kernel(l, c);
            assert!((j / sum - 1.0).abs() < 1e-6, "L {l} c {c}: {j} vs {sum}");
        }
    }

    #[test]
    fn circular_contact_with_half_the_penetration_is_hertz() {
        // Sphere R = 0.46 m on a plane (A = B = 1/(2R)), eps = 1/2: Hertz (Johnson 1985,
        // eq. 4.22-4.23): a = sqrt(R delta), N = 4/3 E* sqrt(R) delta^1.5, p0 = 2 E* a / (pi R).
        let r = 0.46;
        let c = 0.5 / r;
        for delta in [10e-6, 50e-6, 100e-6] {
            let p = solve(
                paraboloid(c, c),
                0.0,
                -0.1,
                0.1,
                delta,
                e_star(),
                VirtualPenetration {
                    lateral: 0.5,
                    longitudinal: 0.5,
                },
                1e-3,
            )
            .unwrap();
            let a = (r * delta).sqrt();
            let n = 4.0 / 3.0 * e_star() * r.sqrt() * delta.powf(1.5);
            let p0 = 2.0 * e_star() * a / (PI * r);
            println!(
                "delta {delta:e}: N {:.1} / {n:.1}, p0 {:.4e} / {p0:.4e}, area {:.4e} / {:.4e}",
                p.normal_force,
                p.peak_pressure,
                p.area,
                PI * a * a
            );
            assert!((p.normal_force / n - 1.0).abs() < 2e-3);
            assert!((p.peak_pressure / p0 - 1.0).abs() < 2e-3);
            assert!((p.area / (PI * a * a) - 1.0).abs() < 2e-3);
            assert!((p.half_width / a - 1.0).abs() < 1e-4);
            assert!(p.centre.abs() < 1e-9);
        }
    }

    #[test]
    fn elliptic_contacts_are_close_to_hertz() {
        // Hertz from contact::hertz (Johnson's elliptic solution) for the wheel-rail range of
        // curvature ratios, at the authors' eps = 0.55. The method is approximate: the
        // deviations measured here (printed) are the price of its generality, and the bound
        // is what Piotrowski & Kik (2008) report for its normal force against Hertz, about 10%.
        let delta = 50e-6;
        let mut worst: f64 = 0.0;
        for ratio in [0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0] {
            let a_curv = 0.5 / 0.46;
            let b_curv = a_curv * ratio;
            let p = solve(
                paraboloid(a_curv, b_curv),
                0.0,
                -0.2,
                0.2,
                delta,
                e_star(),
                KIK_PIOTROWSKI,
                1e-3,
            )
            .unwrap();
            let h = hertz(a_curv, b_curv, E, NU, delta);
            let n = h.stiffness * delta.powf(1.5);
            let p0 = 1.5 * n / (PI * h.semi_axis_a * h.semi_axis_b);
            let e_n = p.normal_force / n - 1.0;
            let e_p = p.peak_pressure / p0 - 1.0;
            println!(
                "B/A {ratio:5.1}: N {:+.3}, p0 {:+.3}, b {:.3} mm / {:.3} mm, a {:.3} mm / {:.3} mm",
                e_n,
                e_p,
                p.half_width * 1e3,
                h.semi_axis_b * 1e3,
                p.half_length * 1e3,
                h.semi_axis_a * 1e3
            );
            worst = worst.max(e_n.abs());
        }
        assert!(worst < 0.10, "worst normal-force deviation {worst}");
    }

    #[test]
    fn hertzian_ratios_reproduce_hertz_at_every_ellipticity() {
        // With eps_x = A a^2 / delta and eps_y = 1 - eps_x from Hertz's own semi-axis a
        // (contact::hertz), the patch of a quadratic gap is Hertz's ellipse and its pressure
        // Hertz's: N, p0 and both semi-axes equal Hertz within the quadrature's error. Also
        // checks the identity A a^2 + B b^2 = delta behind it.
        let delta = 40e-6;
        let a_curv = 0.5 / 0.46;
        for ratio in [0.01, 0.1, 0.5, 1.0, 3.0, 30.0, 100.0] {
            let b_curv = a_curv * ratio;
            let h = hertz(a_curv, b_curv, E, NU, delta);
            let identity =
                (a_curv * h.semi_axis_a.powi(2) + b_curv * h.semi_axis_b.powi(2)) / delta;
            assert!((identity - 1.0).abs() < 1e-3, "B/A {ratio}: {identity}");
            let eps = VirtualPenetration::hertzian(a_curv, h.semi_axis_a, delta).unwrap();
            let p = solve(
                paraboloid(a_curv, b_curv),
                0.0,
                -0.3,
                0.3,
                delta,
                e_star(),
                eps,
                h.semi_axis_b,
            )
            .unwrap();
            let n = h.stiffness * delta.powf(1.5);
            let p0 = 1.5 * n / (PI * h.semi_axis_a * h.semi_axis_b);
            println!(
                "B/A {ratio:6.2}: eps_y {:.3}, N {:+.4}, p0 {:+.4}, b {:+.4}, a {:+.4}",
                eps.lateral,
                p.normal_force / n - 1.0,
                p.peak_pressure / p0 - 1.0,
                p.half_width / h.semi_axis_b - 1.0,
                p.half_length / h.semi_axis_a - 1.0
            );
            assert!((p.normal_force / n - 1.0).abs() < 5e-3);
            assert!((p.peak_pressure / p0 - 1.0).abs() < 5e-3);
            assert!((p.half_width / h.semi_axis_b - 1.0).abs() < 1e-3);
            assert!((p.half_length / h.semi_axis_a - 1.0).abs() < 5e-3);
        }
    }

    #[test]
    fn lateral_extent_is_confined_to_the_bounds() {
        // A flat gap (no lateral curvature) is all patch: it stops at the bounds given.
        let p = solve(
            paraboloid(1.0, 0.0),
            0.0,
            -4e-3,
            6e-3,
            30e-6,
            e_star(),
            KIK_PIOTROWSKI,
            1e-3,
        )
        .unwrap();
        assert_eq!(p.edges, (-4e-3, 6e-3));
        assert!((p.centre - 1e-3).abs() < 1e-4, "centre {}", p.centre);
        assert!((p.half_width - 5e-3).abs() < 1e-12);
    }

    #[test]
    fn no_patch_for_unphysical_input() {
        let g = paraboloid(1.0, 1.0);
        assert!(solve(&g, 0.0, -1.0, 1.0, 0.0, e_star(), KIK_PIOTROWSKI, 1e-3).is_none());
        assert!(solve(&g, 0.0, -1.0, 1.0, f64::NAN, e_star(), KIK_PIOTROWSKI, 1e-3).is_none());
        assert!(solve(&g, 2.0, -1.0, 1.0, 1e-5, e_star(), KIK_PIOTROWSKI, 1e-3).is_none());
        assert!(solve(
            paraboloid(0.0, 1.0),
            0.0,
            -1.0,
            1.0,
            1e-5,
            e_star(),
            KIK_PIOTROWSKI,
            1e-3
        )
        .is_none());
    }
}
