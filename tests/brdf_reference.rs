//! The crate's f32 models against an independent f64 reference written from
//! the numbered formulas of docs/models.md in the naive textbook form (acos, powf, no K1/K2, no
//! stable rewrites), over hand-worked values and over sweeps of the extremes.
//!
//! `cargo test --test brdf_reference -- --nocapture` prints the measured errors.
//!
//! # How the sweeps judge an error
//!
//! The crate is given f32 vectors, and the reference is given *the same* f32
//! values, widened to f64 exactly, so both evaluate the same function at the
//! same point. An f32 implementation cannot do better than the exact value at
//! inputs perturbed by a few units of roundoff u = 2⁻²⁴ (it normalises N, L and
//! E, forms L + E and H, each rounding every component). So each point's
//! bound is
//!
//! ```text
//! |s_f32 − s_ref| ≤ A·u·|s_ref| + B·u·κ + TINY
//! κ = Σ over the 9 components x_i of the unit N, L, E of |∂s_ref/∂ln x_i|
//!     (+ |∂s_ref/∂ln(1 − R·E)| for Phong, below)
//! ```
//!
//! * B·u·κ is the error the inputs' own rounding causes: κ, the componentwise
//!   condition number of the exact function, is measured by one-sided finite
//!   differences of the f64 reference, the largest of a tangent (relative step
//!   1e-8) and a secant over the size of the rounding itself (step 4u), each
//!   to both sides, so that neither a kink of a min(), nor the flat top of a
//!   peak, nor a saturating D hides the sensitivity. An f32
//!   normalisation rounds each component of L and E, which also leaves |L| ≠ |E|
//!   by ~u and tilts H = normalize(L + E) by ~u/|L + E|, so a perturbed L or E
//!   enters L + E as it is. B = 8: each component is rounded ~3 times on its way
//!   (normalising: a square root, a division; L + E; normalising H).
//! * A·u·|s| is the rounding budget of the evaluation itself, where κ is 0 (at
//!   the peak of D). A = 32: D3 = (c3²/(sin²α + c3²cos²α))² carries |N|⁻⁴|H|⁻⁴
//!   through cos²α = (N·H)², and unit vectors are unit only to ~1.5u each in
//!   f32: ~12u; s = D·G·F/(N·E) adds G and F (n² − 1, a square root, two
//!   squared ratios): ~10 more roundings.
//! * E·u·|s·ln s| (E = 4) for the models evaluated through exp (D1, D2,
//!   Phong, Blinn-Phong and Torrance-Sparrow with D1 or D2): exp(y) with y
//!   rounded to ~2u carries a relative error of ~2u·|y| = 2u·|ln s|, intrinsic
//!   to exp (D2 = 2.5e-13 at α ≈ 90°, c2 = 3.4 has y = −29).
//! * Phong's x = 1 − R·E = |R − E|²/2 carries the f32 unit vectors' length
//!   errors as a relative error of ~2u on x: nothing near the mirror direction,
//!   but ~u absolute far from it (R·E → 0), as any f32 dot product of unit
//!   vectors has in a general frame. κ therefore includes the sensitivity to a
//!   relative error in 1 − R·E.
//! * Where L and E are within 1e-6 rad of opposite (|L + E|² < 1e-12) the crate
//!   declares H undefined and returns s = 0 for Blinn-Phong and
//!   Torrance-Sparrow (`Geometry::opposite`), though both L and E can be above
//!   the surface there (mirror-symmetric, within 1e-6 rad of grazing), where the
//!   textbook gives (N·H)^c1 up to 1. That is the documented cut-off, tested as
//!   such: the sweeps check that it happens only below 1e-6 rad (plus f32's
//!   rounding of |L + E|) and that it gives exactly 0, and compare the rest.
//! * TINY = 1e-30 is the absolute floor for values that underflow f32 (a D1
//!   of 1e-100 is 0 in f32).
//!
//! A precision problem (a cancelling 1 − cos²α, a rounded powf base) exceeds
//! this by orders of magnitude: see
//! `naive_f32_forms_lose_the_shiny_peak_where_the_stable_forms_do_not`, and
//! D1 near α = 90° before its fix (`phong_distribution` used (1 − sin²α)^(c1/2)
//! there, 0 instead of 0.33 at α = 89.999°, c1 = 0.1).

mod common;

use common::rng::Rng;
use glam::{DQuat, DVec3, Vec3};
use hilight::brdf::{
    Facets, Fresnel, Geometry, attenuation, attenuation_over_n_dot_e, beta_from_c1, beta_from_c2,
    beta_from_c3, blinn_phong, c1_from_beta, c2_from_beta, c3_from_beta, facet_fresnel,
    fresnel_dielectric, gaussian, lambert, normal_incidence_reflectance, phong, phong_distribution,
    torrance_sparrow, trowbridge_reitz,
};
use std::f64::consts::{FRAC_PI_2, TAU};

/// The unit roundoff of f32, 2⁻²⁴.
const U: f64 = f32::EPSILON as f64 / 2.0;
/// The rounding budget of an evaluation, in units of u·|s|.
const A: f64 = 32.0;
/// Multiple of the inputs' rounding, u·κ, an f32 result may be off by.
const B: f64 = 8.0;
/// The exp amplification budget, in units of u·|s·ln s|.
const E: f64 = 4.0;
/// The models evaluated through exp.
const THROUGH_EXP: [bool; M] = [
    true, true, false, false, false, false, true, true, true, true, false,
];
/// Absolute floor: values below this are zero to an f32 renderer.
const TINY: f64 = 1e-30;

/// The reference: docs/models.md's numbered formulas, literally, in f64.
mod reference {
    use glam::DVec3;
    use std::f64::consts::{FRAC_PI_2, LN_2, SQRT_2};

    /// The angles of one shading point: N, L, E normalised, H = normalize(L + E), α = acos(N·H).
    #[derive(Clone, Copy, Debug)]
    pub struct Geometry {
        pub n_dot_l: f64,
        pub n_dot_e: f64,
        pub n_dot_h: f64,
        pub e_dot_h: f64,
        pub r_dot_e: f64,
        pub alpha: f64,
        /// L + E is exactly zero: H does not exist.
        pub opposite: bool,
    }

    pub fn geometry(n: DVec3, l: DVec3, e: DVec3) -> Geometry {
        let (l, e) = (l.normalize(), e.normalize());
        geometry_with_sum(n, l, e, l + e)
    }

    /// The same, with H the direction of `sum` (L + E for unit L and E): the
    /// sensitivity analysis perturbs L + E apart from L and E.
    pub fn geometry_with_sum(n: DVec3, l: DVec3, e: DVec3, sum: DVec3) -> Geometry {
        let (n, l, e) = (n.normalize(), l.normalize(), e.normalize());
        let opposite = sum.length_squared() == 0.0;
        let h = if opposite { n } else { sum.normalize() };
        let n_dot_h = n.dot(h);
        // Phong's mirror direction R = 2(N·L)N − L.
        let r = 2.0 * n.dot(l) * n - l;
        Geometry {
            n_dot_l: n.dot(l),
            n_dot_e: n.dot(e),
            n_dot_h,
            e_dot_h: e.dot(h),
            r_dot_e: r.dot(e),
            alpha: n_dot_h.clamp(-1.0, 1.0).acos(),
            opposite,
        }
    }

    impl Geometry {
        pub fn lit_and_seen(&self) -> bool {
            self.n_dot_l > 0.0 && self.n_dot_e > 0.0 && !self.opposite
        }
    }

    /// D1 = cos(α)^c1, docs/models.md (8).
    pub fn d1(alpha: f64, c1: f64) -> f64 {
        if alpha >= FRAC_PI_2 {
            0.0
        } else {
            alpha.cos().powf(c1)
        }
    }

    /// D2 = exp(−(c2·α)²), (9).
    pub fn d2(alpha: f64, c2: f64) -> f64 {
        if alpha >= FRAC_PI_2 {
            0.0
        } else {
            (-(c2 * alpha).powi(2)).exp()
        }
    }

    /// D3 = (c3² / (cos²α·(c3² − 1) + 1))², (10).
    pub fn d3(alpha: f64, c3: f64) -> f64 {
        if alpha >= FRAC_PI_2 {
            0.0
        } else {
            let cos2 = alpha.cos().powi(2);
            (c3 * c3 / (cos2 * (c3 * c3 - 1.0) + 1.0)).powi(2)
        }
    }

    /// G = min(1, 2(N·H)(N·E)/(E·H), 2(N·H)(N·L)/(E·H)), (11)–(14).
    pub fn g(n_dot_h: f64, n_dot_e: f64, n_dot_l: f64, e_dot_h: f64) -> f64 {
        1f64.min(2.0 * n_dot_h * n_dot_e / e_dot_h)
            .min(2.0 * n_dot_h * n_dot_l / e_dot_h)
    }

    /// F = ½·(g − c)²/(g + c)²·(1 + (c(g + c) − 1)²/(c(g − c) + 1)²), g² = n² + c² − 1, (15).
    pub fn fresnel(c: f64, n: f64) -> f64 {
        // g² summed as (n² − 1) + c²: at n = 1, g = √(c²) = c exactly and F = 0,
        // where n² + c² − 1 would leave g − c ≈ 1e-17 and F ≈ 1e-27.
        let g = ((n * n - 1.0) + c * c).sqrt();
        if g + c == 0.0 {
            return 0.0; // n = 1 at c = 0: no interface.
        }
        0.5 * ((g - c) / (g + c)).powi(2)
            * (1.0 + ((c * (g + c) - 1.0) / (c * (g - c) + 1.0)).powi(2))
    }

    /// Phong: s = max(0, R·E)^c1, (6).
    pub fn phong(g: &Geometry, c1: f64) -> f64 {
        if g.n_dot_l > 0.0 && g.n_dot_e > 0.0 && g.r_dot_e > 0.0 {
            g.r_dot_e.powf(c1)
        } else {
            0.0
        }
    }

    /// Blinn's "Phong": s = (N·H)^c1, (5).
    pub fn blinn_phong(g: &Geometry, c1: f64) -> f64 {
        if g.lit_and_seen() {
            g.n_dot_h.powf(c1)
        } else {
            0.0
        }
    }

    /// Torrance-Sparrow: s = D·G·F/(N·E), (7), for the D already evaluated at α.
    pub fn torrance_sparrow(g: &Geometry, d: f64, n: f64) -> f64 {
        if g.lit_and_seen() {
            d * self::g(g.n_dot_h, g.n_dot_e, g.n_dot_l, g.e_dot_h) * fresnel(g.e_dot_h, n)
                / g.n_dot_e
        } else {
            0.0
        }
    }

    /// c1 = −ln 2 / ln(cos β), (18).
    pub fn c1_from_beta(beta: f64) -> f64 {
        -LN_2 / beta.cos().ln()
    }

    /// c2 = √(ln 2) / β, (19).
    pub fn c2_from_beta(beta: f64) -> f64 {
        LN_2.sqrt() / beta
    }

    /// c3 = √((cos²β − 1) / (cos²β − √2)), (20).
    pub fn c3_from_beta(beta: f64) -> f64 {
        let cos2 = beta.cos().powi(2);
        ((cos2 - 1.0) / (cos2 - SQRT_2)).sqrt()
    }

    /// β = acos(2^(−1/c1)), (18) solved for β.
    pub fn beta_from_c1(c1: f64) -> f64 {
        2f64.powf(-1.0 / c1).acos()
    }

    /// β = acos(√((1 − √2·c3²)/(1 − c3²))), from solving (20), c3² = (cos²β − 1)/(cos²β − √2).
    pub fn beta_from_c3(c3: f64) -> f64 {
        let c3_2 = c3 * c3;
        ((1.0 - SQRT_2 * c3_2) / (1.0 - c3_2)).sqrt().acos()
    }
}

// ---------------------------------------------------------------------------
// Points, parameters, and the two evaluations.

/// The models' parameters at one point, as the f32 values both sides use.
#[derive(Clone, Copy, Debug)]
struct Params {
    c1: f32,
    c2: f32,
    c3: f32,
    /// Phong's exponent (half falloff 2β).
    c1_phong: f32,
    ior: f32,
}

impl Params {
    /// Every parameter from one half-falloff angle β (the reference's conversions).
    fn from_beta(beta: f64, ior: f32) -> Params {
        Params {
            c1: reference::c1_from_beta(beta) as f32,
            c2: reference::c2_from_beta(beta) as f32,
            c3: reference::c3_from_beta(beta) as f32,
            c1_phong: if 2.0 * beta < FRAC_PI_2 {
                reference::c1_from_beta(2.0 * beta) as f32
            } else {
                1.0
            },
            ior,
        }
    }

    fn beta(&self) -> f64 {
        reference::beta_from_c1(f64::from(self.c1))
    }
}

/// The shiny end: c3 down to 1e-4, c1 from 1e3 to 3e8, β down to 0.0037°.
fn shiny_params() -> Vec<Params> {
    let from_c3 = |c3: f64| Params {
        c3: c3 as f32,
        ..Params::from_beta(reference::beta_from_c3(c3), 200.0)
    };
    let from_c1 = |c1: f64| Params {
        c1: c1 as f32,
        ..Params::from_beta(reference::beta_from_c1(c1), 200.0)
    };
    vec![
        from_c3(1e-4),
        from_c3(1e-3),
        from_c1(1e7),
        from_c1(1e6),
        from_c1(1e5),
        from_c1(1e4),
        from_c1(1e3),
        Params::from_beta(0.01f64.to_radians(), 200.0),
        Params::from_beta(0.1f64.to_radians(), 200.0),
    ]
}

/// The dull end: c3 = 1, 0.9999, c1 = 1, 0.1 (no common β: set directly).
fn dull_params() -> Vec<Params> {
    let p = |c1: f32, c2: f32, c3: f32| Params {
        c1,
        c2,
        c3,
        c1_phong: c1,
        ior: 1.5,
    };
    vec![
        p(1.0, 0.6, 1.0),
        p(0.1, 0.1, 0.9999),
        p(0.5, 1.0, 0.99),
        p(2.0, 2.0, 0.8),
    ]
}

/// The paper's and some ordinary ones.
fn moderate_params() -> Vec<Params> {
    [0.5f64, 2.0, 5.0, 13.914, 25.0, 40.0]
        .iter()
        .map(|deg| Params::from_beta(deg.to_radians(), 1.8))
        .collect()
}

const IORS: [f32; 8] = [1.0, 1.33, 1.5, 1.8, 3.732_051, 200.0, 1e4, 1e6];

#[derive(Clone, Copy, Debug)]
struct Case {
    n: Vec3,
    l: Vec3,
    e: Vec3,
    p: Params,
}

const M: usize = 11;
const NAMES: [&str; M] = [
    "D1",
    "D2",
    "D3",
    "G",
    "G/(N.E)",
    "F",
    "phong",
    "blinn-phong",
    "ts-d1",
    "ts-d2",
    "ts-d3",
];
/// The first COMPONENTS entries are factors, compared only where L and E are both above.
const COMPONENTS: usize = 6;

fn crate_values(c: &Case) -> ([f32; M], Geometry) {
    let g = Geometry::new(c.n, c.l, c.e).expect("finite non-zero vectors");
    let p = c.p;
    let (nh, s2) = (g.n_dot_h, g.sin2_alpha);
    let f = facet_fresnel(&g, Fresnel::Exact { ior: p.ior });
    (
        [
            phong_distribution(nh, s2, p.c1),
            gaussian(nh, s2, p.c2),
            trowbridge_reitz(nh, s2, p.c3),
            attenuation(nh, g.n_dot_e, g.n_dot_l, g.e_dot_h),
            attenuation_over_n_dot_e(nh, g.n_dot_e, g.n_dot_l, g.e_dot_h),
            fresnel_dielectric(g.e_dot_h, p.ior),
            phong(&g, p.c1_phong),
            blinn_phong(&g, p.c1),
            torrance_sparrow(&g, Facets::D1 { c1: p.c1 }, f),
            torrance_sparrow(&g, Facets::D2 { c2: p.c2 }, f),
            torrance_sparrow(&g, Facets::D3 { c3: p.c3 }, f),
        ],
        g,
    )
}

fn reference_values(n: DVec3, l: DVec3, e: DVec3, p: &Params) -> ([f64; M], reference::Geometry) {
    let g = reference::geometry(n, l, e);
    (values_at(&g, p), g)
}

fn values_at(g: &reference::Geometry, p: &Params) -> [f64; M] {
    use reference as r;
    let (c1, c2, c3) = (f64::from(p.c1), f64::from(p.c2), f64::from(p.c3));
    let ior = f64::from(p.ior);
    let (d1, d2, d3) = (r::d1(g.alpha, c1), r::d2(g.alpha, c2), r::d3(g.alpha, c3));
    let gg = r::g(g.n_dot_h, g.n_dot_e, g.n_dot_l, g.e_dot_h);
    [
        d1,
        d2,
        d3,
        gg,
        gg / g.n_dot_e,
        r::fresnel(g.e_dot_h, ior),
        r::phong(g, f64::from(p.c1_phong)),
        r::blinn_phong(g, c1),
        r::torrance_sparrow(g, d1, ior),
        r::torrance_sparrow(g, d2, ior),
        r::torrance_sparrow(g, d3, ior),
    ]
}

/// κ for each model: Σ_i max over ± of |s(x_i·(1 ± h)) − s(x)|/h, x_i the 9
/// components of the unit N, L and E. An f32 implementation rounds each
/// component of its unit vectors (relative u), which also leaves |L| ≠ |E| by
/// ~u and so tilts H = normalize(L + E) by ~u/|L + E|: the perturbed L or E
/// enters L + E as it is, unnormalised.
fn sensitivity(n: DVec3, l: DVec3, e: DVec3, p: &Params, base: &[f64; M]) -> [f64; M] {
    // Both a tangent (step 1e-8) and a secant over the size of f32's rounding
    // (step 4u), the larger: near the flat top of a shiny D the rounding moves
    // α by more than α and only the secant sees the second-order change; where
    // a D saturates the tangent's extrapolation is the larger.
    const STEPS: [f64; 2] = [1e-8, 4.0 * U];
    let (n, l, e) = (n.normalize(), l.normalize(), e.normalize());
    let mut kappa = [0.0; M];
    let vectors = [n, l, e];
    for v in 0..3 {
        for i in 0..3 {
            if vectors[v][i] == 0.0 {
                continue; // a zero component is exact in f32 too
            }
            let mut worst = [0.0f64; M];
            for h in STEPS {
                for sign in [-1.0, 1.0] {
                    let mut x = vectors;
                    x[v][i] *= 1.0 + sign * h;
                    let g = reference::geometry_with_sum(x[0], x[1], x[2], x[1] + x[2]);
                    let values = values_at(&g, p);
                    for m in 0..M {
                        worst[m] = worst[m].max((values[m] - base[m]).abs() / h);
                    }
                }
            }
            for m in 0..M {
                kappa[m] += worst[m];
            }
        }
    }
    // A relative error in 1 − R·E (see the module's doc): only Phong reads it.
    let g = reference::geometry(n, l, e);
    let x = (1.0 - g.r_dot_e).max(0.0);
    let mut worst = [0.0f64; M];
    for h in STEPS {
        for sign in [-1.0, 1.0] {
            let perturbed = reference::Geometry {
                r_dot_e: 1.0 - x * (1.0 + sign * h),
                ..g
            };
            let values = values_at(&perturbed, p);
            for m in 0..M {
                worst[m] = worst[m].max((values[m] - base[m]).abs() / h);
            }
        }
    }
    for m in 0..M {
        kappa[m] += worst[m];
    }
    kappa
}

#[derive(Default, Clone)]
struct Stat {
    compared: usize,
    worst_rel: f64,
    worst_rel_kappa: f64,
    worst_rel_at: String,
    /// The worst relative error where κ ≤ |s| (well-conditioned points).
    worst_rel_well: f64,
    well: usize,
    /// The worst error/bound: must stay ≤ 1.
    worst_ratio: f64,
    worst_ratio_at: String,
}

/// Where a case is, for messages.
fn describe(c: &Case, g: &reference::Geometry) -> String {
    format!(
        "N·L {:.3e} N·E {:.3e} α {:.4e} E·H {:.4e} |L+E| {:.3e} c1 {:e} c2 {:e} c3 {:e} c1p {:e} n {}",
        g.n_dot_l,
        g.n_dot_e,
        g.alpha,
        g.e_dot_h,
        (c.l.as_dvec3().normalize() + c.e.as_dvec3().normalize()).length(),
        c.p.c1,
        c.p.c2,
        c.p.c3,
        c.p.c1_phong,
        c.p.ior
    )
}

/// Compare every model at every case; print the table; panic on any point over its bound.
fn check_sweep(sweep: &str, cases: &[Case]) {
    let mut stats = vec![Stat::default(); M];
    let mut failures = Vec::new();
    let mut cut_off = 0;
    for c in cases {
        let (ours, g32) = crate_values(c);
        let (n, l, e) = (c.n.as_dvec3(), c.l.as_dvec3(), c.e.as_dvec3());
        let (theirs, g64) = reference_values(n, l, e, &c.p);
        let kappa = sensitivity(n, l, e, &c.p, &theirs);
        let sum = (l.normalize() + e.normalize()).length();
        if g32.opposite {
            // The documented cut-off: only below 1e-6 rad (f32's |L + E| is
            // off by up to ~4u absolute), and then exactly 0.
            cut_off += 1;
            if sum > 1e-6 + 4.0 * U || ours[7..] != [0.0; 4] {
                failures.push(format!(
                    "{sweep}: opposite cut-off at |L+E| = {sum:e} with {:?}",
                    &ours[7..]
                ));
            }
        }
        for m in 0..M {
            if g32.opposite && m >= 7 {
                continue;
            }
            let (s32, s64) = (f64::from(ours[m]), theirs[m]);
            if !(s32.is_finite() && s32 >= 0.0) {
                failures.push(format!(
                    "{sweep} {}: {s32} at {}",
                    NAMES[m],
                    describe(c, &g64)
                ));
                continue;
            }
            if m < COMPONENTS && !(g64.lit_and_seen() && g32.lit_and_seen()) {
                continue;
            }
            let err = (s32 - s64).abs();
            let exp_budget = if THROUGH_EXP[m] && s64 > 0.0 {
                E * U * (s64 * s64.ln()).abs()
            } else {
                0.0
            };
            let bound = A * U * s64.abs() + B * U * kappa[m] + exp_budget + TINY;
            let stat = &mut stats[m];
            stat.compared += 1;
            if s64.abs() > TINY {
                let rel = err / s64.abs();
                if rel > stat.worst_rel {
                    stat.worst_rel = rel;
                    stat.worst_rel_kappa = kappa[m] / s64.abs();
                    stat.worst_rel_at = format!("{s32:e} vs {s64:e} at {}", describe(c, &g64));
                }
                if kappa[m] <= s64.abs() {
                    stat.well += 1;
                    stat.worst_rel_well = stat.worst_rel_well.max(rel);
                }
            }
            if err / bound > stat.worst_ratio {
                stat.worst_ratio = err / bound;
                stat.worst_ratio_at = format!(
                    "{s32:e} vs {s64:e}, κ/s {:.2e}, at {} [{:?} {:?} {:?}]",
                    kappa[m] / s64.abs(),
                    describe(c, &g64),
                    c.n,
                    c.l,
                    c.e
                );
            }
            if err > bound {
                failures.push(format!(
                    "{sweep} {}: {s32:e} vs reference {s64:e} (error {err:.2e} > bound {bound:.2e}, κ/s {:.2e}) at {} [{:?} {:?} {:?}]",
                    NAMES[m],
                    kappa[m] / s64.abs(),
                    describe(c, &g64),
                    c.n,
                    c.l,
                    c.e
                ));
            }
        }
    }
    eprintln!(
        "\n== {sweep}: {} points ({cut_off} within the opposite cut-off); error = |f32 − f64 reference|, bound = {A}·u·|s| + {B}·u·κ (+ {E}·u·|s·ln s|) + 1e-30",
        cases.len()
    );
    eprintln!(
        "   {:<12} {:>7} {:>11} {:>10} {:>6} {:>15} {:>10}",
        "model", "compared", "worst rel", "κ/s there", "κ≤s", "worst rel there", "err/bound"
    );
    for (m, stat) in stats.iter().enumerate() {
        eprintln!(
            "   {:<12} {:>7} {:>11.3e} {:>10.2e} {:>6} {:>15.3e} {:>10.3}",
            NAMES[m],
            stat.compared,
            stat.worst_rel,
            stat.worst_rel_kappa,
            stat.well,
            stat.worst_rel_well,
            stat.worst_ratio
        );
    }
    if std::env::var_os("BRDF_WORST").is_some() {
        for (m, stat) in stats.iter().enumerate() {
            eprintln!(
                "   {} worst relative error: {}",
                NAMES[m], stat.worst_rel_at
            );
            eprintln!("   {} worst error/bound: {}", NAMES[m], stat.worst_ratio_at);
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} evaluations in {sweep} over their bound, e.g.:\n{}",
        failures.len(),
        cases.len() * M,
        failures[..failures.len().min(15)].join("\n")
    );
}

// ---------------------------------------------------------------------------
// Constructing points.

/// The direction at polar angle `theta` from Z, azimuth `phi`.
fn polar(theta: f64, phi: f64) -> DVec3 {
    DVec3::new(
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        theta.cos(),
    )
}

/// The direction with z = `z` (the cosine to N = Z), azimuth `phi`.
fn with_z(z: f64, phi: f64) -> DVec3 {
    let r = (1.0 - z * z).sqrt();
    DVec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// Unit L and E about H: H at `alpha` from N = Z (azimuth `phi`), E·H = L·H =
/// cos `theta_h`, L and E on either side of H along the direction `omega`
/// around it (omega = 90° keeps them out of the plane of N and H, so both
/// stay above the surface for any α < 90°).
fn about_h(alpha: f64, phi: f64, theta_h: f64, omega: f64) -> (DVec3, DVec3) {
    let h = polar(alpha, phi);
    let t1 = DVec3::new(
        alpha.cos() * phi.cos(),
        alpha.cos() * phi.sin(),
        -alpha.sin(),
    );
    let t2 = h.cross(t1);
    let t = omega.cos() * t1 + omega.sin() * t2;
    (
        theta_h.cos() * h + theta_h.sin() * t,
        theta_h.cos() * h - theta_h.sin() * t,
    )
}

fn case(q: DQuat, n: DVec3, l: DVec3, e: DVec3, p: Params) -> Case {
    Case {
        n: (q * n).as_vec3(),
        l: (q * l).as_vec3(),
        e: (q * e).as_vec3(),
        p,
    }
}

fn all_params() -> Vec<Params> {
    let mut all = shiny_params();
    all.extend(dull_params());
    all.extend(moderate_params());
    all
}

/// A partner for a fixed `fixed` vector (N = Z): a random upper direction, a
/// grazing one, or the mirror of `fixed` about an H near N (α a small
/// multiple of the parameters' β, tilted towards `fixed`) so that the
/// highlight's peak is sampled.
fn partner(rng: &mut Rng, fixed: DVec3, p: &Params, kind: u64) -> DVec3 {
    match kind % 3 {
        0 => with_z(rng.uniform(0.0, 1.0), rng.uniform(0.0, TAU)),
        1 => with_z(rng.log_uniform(1e-7, 1e-2), rng.uniform(0.0, TAU)),
        _ => {
            let phi = fixed.y.atan2(fixed.x);
            let alpha = (rng.pick(&[0.0, 0.3, 1.0, 2.0]) * p.beta()).min(1.5);
            let h = polar(alpha, phi + rng.uniform(-0.3, 0.3));
            2.0 * fixed.dot(h) * h - fixed
        }
    }
}

/// N·L (or N·E, with `swap`) from ±1e-7 to ±1e-2, the other vector anywhere above.
fn grazing_cases(seed: u64, swap: bool) -> Vec<Case> {
    let mut rng = Rng(seed);
    let params = all_params();
    let mut cases = Vec::new();
    for sign in [1.0, -1.0] {
        for k in 0..25 {
            let cosine = sign * 10f64.powf(-7.0 + 5.0 * f64::from(k) / 24.0);
            for j in 0..60u64 {
                // Rotated frames only where the cosine is well above the
                // rounding of a rotated dot product (~1e-7): below that its
                // sign is not determined by f32 vectors.
                let rotated = cosine.abs() >= 1e-5 && j % 2 == 1;
                let q = if rotated {
                    rng.rotation()
                } else {
                    DQuat::from_rotation_z(rng.uniform(0.0, TAU))
                };
                let p = Params {
                    ior: rng.pick(&IORS),
                    ..rng.pick(&params)
                };
                let grazing = with_z(cosine, rng.uniform(0.0, TAU));
                let other = partner(&mut rng, grazing, &p, j / 2);
                let (l, e) = if swap {
                    (other, grazing)
                } else {
                    (grazing, other)
                };
                cases.push(case(q, DVec3::Z, l, e, p));
            }
        }
    }
    cases
}

/// Where the reference has the light (or, with `eye`, the eye) below the
/// surface, the crate's cosine must have the same sign (the sweeps keep
/// |cosine| ≥ 1e-5 in rotated frames so that f32 determines it), and every
/// specular term and Lambert's d must be exactly 0.
fn below_gives_nothing(cases: &[Case], eye: bool) -> usize {
    let mut below = 0;
    for c in cases {
        let r = reference::geometry(c.n.as_dvec3(), c.l.as_dvec3(), c.e.as_dvec3());
        let (values, g) = crate_values(c);
        let (ours, theirs) = if eye {
            (g.n_dot_e, r.n_dot_e)
        } else {
            (g.n_dot_l, r.n_dot_l)
        };
        if theirs < 0.0 {
            below += 1;
            assert!(ours < 0.0, "sign of {theirs:e} lost: {ours:e} at {c:?}");
            assert_eq!(values[6..], [0.0; 5], "below: no specular at {c:?}");
            if !eye {
                assert_eq!(lambert(g.n_dot_l), 0.0);
            }
        }
    }
    below
}

#[test]
fn grazing_light_against_reference() {
    let cases = grazing_cases(1, false);
    check_sweep("grazing light (N·L = ±1e-7..1e-2)", &cases);
    assert!(below_gives_nothing(&cases, false) >= 1500);
}

#[test]
fn grazing_eye_against_reference() {
    let cases = grazing_cases(2, true);
    check_sweep("grazing eye (N·E = ±1e-7..1e-2)", &cases);
    assert!(below_gives_nothing(&cases, true) >= 1500);
}

/// L nearly −E: the angle ψ between L and −E from 1e-6 to 1e-2 rad. With N
/// perpendicular to both (up to ψ) both can be above the surface, H is then
/// the direction of the tiny L + E, and Torrance-Sparrow's 1/(N·E) is large.
#[test]
fn nearly_opposite_light_and_eye_against_reference() {
    let mut rng = Rng(3);
    let params = all_params();
    let mut cases = Vec::new();
    for k in 0..40 {
        let psi = 10f64.powf(-6.0 + 4.0 * f64::from(k) / 39.0);
        for j in 0..80 {
            let p = Params {
                ior: rng.pick(&IORS),
                ..rng.pick(&params)
            };
            // L + E = ψ(0, sin γ, cos γ) split t : 1 − t between them; γ past
            // 90° puts both below the surface.
            let gamma = rng.uniform(-1.75, 1.75);
            let t = rng.uniform(0.1, 0.9);
            let (y, z) = (psi * gamma.sin(), psi * gamma.cos());
            let l = DVec3::new(1.0, t * y, t * z).normalize();
            let e = DVec3::new(-1.0, (1.0 - t) * y, (1.0 - t) * z).normalize();
            let (q, n) = match j % 4 {
                // Aligned with N = Z: N·L and N·E keep their signs in f32.
                0 | 1 => (DQuat::from_rotation_z(rng.uniform(0.0, TAU)), DVec3::Z),
                // Rotated, where N·L ~ ψ is well above the rounding.
                2 if psi >= 1e-4 => (rng.rotation(), DVec3::Z),
                // A random normal: at most one of L and E is above it.
                _ => (rng.rotation(), rng.unit()),
            };
            cases.push(case(q, n, l, e, p));
        }
    }
    check_sweep("nearly opposite L, E (1e-6..1e-2 rad)", &cases);
}

/// α from 0 to 6β around very shiny peaks, at facet angles from 1° to 85°.
#[test]
fn very_shiny_against_reference() {
    let mut rng = Rng(4);
    let mut cases = Vec::new();
    for p in shiny_params() {
        let beta = p.beta().min(reference::beta_from_c3(f64::from(p.c3)));
        for a in [
            0.0, 1e-3, 0.01, 0.1, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 3.0, 4.0, 6.0,
        ] {
            for theta_h_deg in [1.0f64, 30.0, 60.0, 85.0] {
                for j in 0..6 {
                    let q = if j % 2 == 0 {
                        rng.rotation()
                    } else {
                        DQuat::IDENTITY
                    };
                    let (l, e) = about_h(
                        a * beta,
                        rng.uniform(0.0, TAU),
                        theta_h_deg.to_radians(),
                        rng.uniform(0.0, TAU),
                    );
                    let p = Params {
                        ior: rng.pick(&IORS),
                        ..p
                    };
                    cases.push(case(q, DVec3::Z, l, e, p));
                }
            }
        }
    }
    check_sweep("very shiny (c3 ≥ 1e-4, c1 ≤ 3e8)", &cases);
}

/// Dull surfaces over the whole range of α, up to 1e-4° short of 90°.
#[test]
fn dull_against_reference() {
    let mut rng = Rng(5);
    let mut cases = Vec::new();
    for p in dull_params() {
        for alpha_deg in [
            0.0, 0.1, 1.0, 10.0, 30.0, 45.0, 60.0, 75.0, 85.0, 89.0, 89.9, 89.99, 89.999, 89.9999,
        ] {
            for theta_h_deg in [0.5f64, 20.0, 45.0, 70.0, 89.0] {
                for j in 0..8 {
                    let q = if j % 2 == 0 {
                        rng.rotation()
                    } else {
                        DQuat::from_rotation_z(rng.uniform(0.0, TAU))
                    };
                    // Half out of the plane of N and H (both above), half anywhere.
                    let omega = if j < 4 {
                        FRAC_PI_2
                    } else {
                        rng.uniform(0.0, TAU)
                    };
                    let (l, e) = about_h(
                        f64::to_radians(alpha_deg),
                        rng.uniform(0.0, TAU),
                        theta_h_deg.to_radians(),
                        omega,
                    );
                    let p = Params {
                        ior: rng.pick(&IORS),
                        ..p
                    };
                    cases.push(case(q, DVec3::Z, l, e, p));
                }
            }
        }
    }
    check_sweep("dull (c3 = 1, 0.9999, c1 = 1, 0.1)", &cases);
}

/// n from 1 (F = 0) to 1e6, at facet angles from 0 to 1e-3° short of grazing.
#[test]
fn index_of_refraction_against_reference() {
    let mut rng = Rng(6);
    let mut cases = Vec::new();
    let params = moderate_params();
    for ior in [
        1.0f32, 1.001, 1.33, 1.5, 1.8, 2.5, 3.732_051, 10.0, 200.0, 1e4, 1e6,
    ] {
        for theta_h_deg in [
            0.0f64, 1e-3, 1.0, 10.0, 30.0, 45.0, 60.0, 75.0, 80.0, 85.0, 88.0, 89.0, 89.9, 89.99,
            89.999,
        ] {
            for j in 0..16 {
                let p = Params {
                    ior,
                    ..rng.pick(&params)
                };
                let alpha = rng.pick(&[0.0, 0.5, 1.0, 2.0]) * p.beta();
                let (l, e) = about_h(
                    alpha.min(1.5),
                    rng.uniform(0.0, TAU),
                    theta_h_deg.to_radians(),
                    if j % 2 == 0 {
                        FRAC_PI_2
                    } else {
                        rng.uniform(0.0, TAU)
                    },
                );
                cases.push(case(rng.rotation(), DVec3::Z, l, e, p));
            }
        }
    }
    check_sweep("index of refraction (n = 1..1e6)", &cases);
}

/// N (and L, E) off unit length by up to 1e-3: Geometry::new normalises them.
#[test]
fn off_unit_vectors_against_reference() {
    let mut rng = Rng(7);
    let params = all_params();
    let mut cases = Vec::new();
    for j in 0..3000 {
        let n = rng.unit();
        let mut l = rng.unit();
        if n.dot(l) < 0.0 {
            l = -l;
        }
        // A third of the eyes in the mirror direction, to sample highlight peaks.
        let mut e = if j % 3 == 0 {
            (2.0 * n.dot(l) * n - l + 0.02 * rng.unit()).normalize()
        } else {
            rng.unit()
        };
        if n.dot(e) < 0.0 {
            e = -e;
        }
        let off = |rng: &mut Rng| 1.0 + rng.uniform(-1e-3, 1e-3);
        let p = Params {
            ior: rng.pick(&IORS),
            ..rng.pick(&params)
        };
        cases.push(Case {
            n: (n * off(&mut rng)).as_vec3(),
            l: (l * off(&mut rng)).as_vec3(),
            e: (e * off(&mut rng)).as_vec3(),
            p,
        });
    }
    check_sweep("off-unit vectors (|N| = 1 ± 1e-3)", &cases);
}

// ---------------------------------------------------------------------------
// Hand-worked values.

/// D1, D2 and D3 are 1/2 at α = β, for c converted from β and β converted from c.
///
/// Hand-worked: β = 60°: cos β = 1/2, so c1 = −ln 2/ln(1/2) = 1 and D1 = cos 60° = 1/2;
/// c2 = √(ln 2)/(π/3) = 0.832 555/1.047 198 = 0.795 031, D2 = exp(−ln 2) = 1/2;
/// cos²β = 1/4, c3² = (1/4 − 1)/(1/4 − √2) = 0.75/1.164 214 = 0.644 212, and
/// D3 = (0.644 212/(0.25·(0.644 212 − 1) + 1))² = (0.644 212/0.911 053)² = 0.707 107² = 1/2.
/// β = 45°: c1 = −ln 2/ln(√2/2) = 2, D1 = cos²45° = 1/2; cos²β = 1/2, c3² = 0.5/0.914 214 =
/// 0.546 918, D3 = (0.546 918/0.773 459)² = 0.707 107² = 1/2.
///
/// The bound: the parameters and β are rounded to f32 (relative u each), and
/// |∂D/∂ln c| ≤ 4·D, |∂D/∂ln β| ≤ 4·D at α = β for every D here, so D(β) = 1/2
/// within 0.5·(4 + 4)·u = 4u plus a few rounding steps of the f32 evaluation.
#[test]
fn distributions_are_one_half_at_beta() {
    let tol = 8.0 * U;
    let mut worst = 0.0f64;
    let mut check = |what: &str, got: f64| {
        worst = worst.max((got - 0.5).abs());
        assert!((got - 0.5).abs() <= tol, "{what}: {got}");
    };
    // The exact hand-worked parameters above.
    assert!((c1_from_beta(60f32.to_radians()) - 1.0).abs() < 4e-7);
    assert!((c1_from_beta(45f32.to_radians()) - 2.0).abs() < 8e-7);
    assert!((c2_from_beta(60f32.to_radians()) - 0.795_031).abs() < 1e-6);
    assert!((c3_from_beta(60f32.to_radians()).powi(2) - 0.644_212).abs() < 1e-6);
    assert!((c3_from_beta(45f32.to_radians()).powi(2) - 0.546_918).abs() < 1e-6);
    let at = |beta: f64| (beta.cos() as f32, beta.sin().powi(2) as f32);
    for beta_deg in [
        0.01f64, 0.03, 0.1, 0.5, 1.0, 5.0, 13.914, 30.0, 45.0, 60.0, 70.0, 80.0,
    ] {
        let beta32 = beta_deg.to_radians() as f32;
        let beta = f64::from(beta32);
        let (cos, sin2) = at(beta);
        // c from β.
        let (c1, c2, c3) = (
            c1_from_beta(beta32),
            c2_from_beta(beta32),
            c3_from_beta(beta32),
        );
        check(
            &format!("reference D1 at β = {beta_deg}°"),
            reference::d1(beta, c1.into()),
        );
        check(
            &format!("reference D2 at β = {beta_deg}°"),
            reference::d2(beta, c2.into()),
        );
        check(
            &format!("reference D3 at β = {beta_deg}°"),
            reference::d3(beta, c3.into()),
        );
        check(
            &format!("f32 D1 at β = {beta_deg}°"),
            phong_distribution(cos, sin2, c1).into(),
        );
        check(
            &format!("f32 D2 at β = {beta_deg}°"),
            gaussian(cos, sin2, c2).into(),
        );
        check(
            &format!("f32 D3 at β = {beta_deg}°"),
            trowbridge_reitz(cos, sin2, c3).into(),
        );
        // β from c (c from the reference's conversion, rounded to f32).
        let c1 = reference::c1_from_beta(beta) as f32;
        let c2 = reference::c2_from_beta(beta) as f32;
        let c3 = reference::c3_from_beta(beta) as f32;
        let b1 = f64::from(beta_from_c1(c1));
        let b2 = f64::from(beta_from_c2(c2));
        let b3 = f64::from(beta_from_c3(c3).expect("c3 < 2^(-1/4) has a β"));
        check(
            &format!("D1 at β from c1 = {c1}"),
            reference::d1(b1, c1.into()),
        );
        check(
            &format!("D2 at β from c2 = {c2}"),
            reference::d2(b2, c2.into()),
        );
        check(
            &format!("D3 at β from c3 = {c3}"),
            reference::d3(b3, c3.into()),
        );
    }
    // β from parameters given directly, across their ranges.
    for c1 in [1.0f32, 2.0, 10.0, 60.0, 1e3, 1e5, 1e7] {
        check(
            &format!("D1 at β from c1 = {c1}"),
            reference::d1(beta_from_c1(c1).into(), c1.into()),
        );
    }
    for c2 in [0.6f32, 1.0, 5.0, 50.0, 1e3, 1e5] {
        check(
            &format!("D2 at β from c2 = {c2}"),
            reference::d2(beta_from_c2(c2).into(), c2.into()),
        );
    }
    for c3 in [1e-4f32, 1e-3, 0.01, 0.1, 0.35, 0.6, 0.8] {
        check(
            &format!("D3 at β from c3 = {c3}"),
            reference::d3(beta_from_c3(c3).unwrap().into(), c3.into()),
        );
    }
    eprintln!(
        "D at α = β: worst |D − 1/2| = {worst:.2e} ({:.2} u)",
        worst / U
    );
}

/// F(c = 1) = ((n − 1)/(n + 1))²: with c = 1, g² = n² + 1 − 1, g = n, so
/// (g − c)²/(g + c)² = ((n − 1)/(n + 1))² and the second factor is
/// 1 + (1·(n + 1) − 1)²/(1·(n − 1) + 1)² = 1 + n²/n² = 2: F = ½·2·((n − 1)/(n + 1))².
/// n = 1.33: (0.33/2.33)² = 0.020 059; 1.5: (0.5/2.5)² = 0.04; 1.8: (0.8/2.8)² = 0.081 633;
/// 200: (199/201)² = 0.980 199; 1e6: (999 999/1 000 001)² = 0.999 996; n = 1: 0.
#[test]
fn fresnel_at_normal_incidence_is_the_textbook_value() {
    for (n, expected) in [
        (1.0f32, 0.0f64),
        (1.33, 0.020_059),
        (1.5, 0.04),
        (1.8, 0.081_633),
        (200.0, 0.980_199),
        (1e6, 0.999_996),
    ] {
        let nn = f64::from(n);
        let exact = ((nn - 1.0) / (nn + 1.0)).powi(2);
        assert!((exact - expected).abs() < 1e-6, "hand value for n = {n}");
        assert!((reference::fresnel(1.0, nn) - exact).abs() <= 1e-15);
        let f = f64::from(fresnel_dielectric(1.0, n));
        assert!(
            (f - exact).abs() <= 4.0 * U * exact,
            "F(1, {n}) = {f}, expected {exact}"
        );
        let f0 = f64::from(normal_incidence_reflectance(n));
        assert!((f0 - exact).abs() <= 4.0 * U * exact, "F0({n}) = {f0}");
        // Through a geometry with L = E = N (any N).
        let nrm = Vec3::new(0.3, -0.5, 0.8);
        let g = Geometry::new(nrm, nrm, nrm).unwrap();
        let f = f64::from(facet_fresnel(&g, Fresnel::Exact { ior: n }));
        assert!((f - exact).abs() <= 8.0 * U * exact.max(U), "n = {n}: {f}");
    }
}

/// F → 1 at grazing (c → 0) for any n > 1: at c = 0, g = √(n² − 1), (g − c)/(g + c) = 1 and
/// (c(g + c) − 1)/(c(g − c) + 1) = −1, so F = ½·1·(1 + 1) = 1. To first order in c,
/// (g − c)²/(g + c)² ≈ 1 − 4c/g and the second ratio² ≈ 1 − 4cg, so
/// 1 − F ≈ 2c(n² + 1)/√(n² − 1): for n = 1.5, c = 1e-4: 2e-4·3.25/1.118 = 5.8e-4.
#[test]
fn fresnel_goes_to_one_at_grazing() {
    for n in [1.001f32, 1.33, 1.5, 1.8, 200.0, 1e6] {
        let nn = f64::from(n);
        assert!(
            (f64::from(fresnel_dielectric(0.0, n)) - 1.0).abs() <= 4.0 * U,
            "F(0, {n})"
        );
        let slope = 2.0 * (nn * nn + 1.0) / (nn * nn - 1.0).sqrt();
        let mut previous = 0.0f64;
        for c in [1e-3 / slope, 1e-4 / slope, 1e-6 / slope, 1e-8 / slope, 0.0] {
            let f = f64::from(fresnel_dielectric(c as f32, n));
            let first_order = 1.0 - slope * f64::from(c as f32);
            // Second-order terms are (c·slope)² ≤ 1e-6 here.
            assert!(
                (f - first_order).abs() <= 2e-6 + 8.0 * U,
                "n {n} c {c:e}: {f} vs {first_order}"
            );
            assert!(f >= previous - 4.0 * U, "F rises to 1 as c → 0");
            previous = f;
        }
    }
}

/// G = 1 when L = E = N: N·H = N·E = N·L = E·H = 1, G = min(1, 2·1·1/1, 2·1·1/1) = 1;
/// and then s = D(0)·G·F/(N·E) = F₀.
#[test]
fn attenuation_is_one_at_normal_incidence() {
    let mut rng = Rng(11);
    for _ in 0..200 {
        let n = rng.unit().as_vec3();
        let g = Geometry::new(n, n, n).unwrap();
        let a = attenuation(g.n_dot_h, g.n_dot_e, g.n_dot_l, g.e_dot_h);
        let b = attenuation_over_n_dot_e(g.n_dot_h, g.n_dot_e, g.n_dot_l, g.e_dot_h);
        assert!((a - 1.0).abs() <= 2.0 * f32::EPSILON, "G = {a} at N = {n}");
        assert!(
            (b - 1.0).abs() <= 4.0 * f32::EPSILON,
            "G/(N·E) = {b} at N = {n}"
        );
        let f = facet_fresnel(&g, Fresnel::Exact { ior: 1.5 });
        let s = torrance_sparrow(&g, Facets::D3 { c3: 0.35 }, f);
        assert!((s - 0.04).abs() <= 1e-6, "s = {s}");
    }
}

/// The paper's combined G/(N·E) (minimum before dividing) equals G divided by N·E,
/// wherever N·E ≥ 1e-3, to a few roundings (each side does two multiplications and a
/// division or so: 8u relative).
#[test]
fn combined_attenuation_is_g_over_n_dot_e() {
    let mut rng = Rng(12);
    let mut worst = 0.0f64;
    let mut checked = 0;
    while checked < 3000 {
        let n = rng.unit();
        let l = rng.unit();
        let e = rng.unit();
        let g = Geometry::new(n.as_vec3(), l.as_vec3(), e.as_vec3()).unwrap();
        if !(g.lit_and_seen() && g.n_dot_e >= 1e-3) {
            continue;
        }
        checked += 1;
        let a = attenuation(g.n_dot_h, g.n_dot_e, g.n_dot_l, g.e_dot_h);
        let b = attenuation_over_n_dot_e(g.n_dot_h, g.n_dot_e, g.n_dot_l, g.e_dot_h);
        let expected = f64::from(a) / f64::from(g.n_dot_e);
        let rel = (f64::from(b) - expected).abs() / expected.max(1e-30);
        worst = worst.max(rel);
        assert!(rel <= 8.0 * U, "G/(N·E) {b} vs G {a} / N·E {}", g.n_dot_e);
    }
    eprintln!(
        "G/(N·E) against G/(N·E) divided: worst relative difference {worst:.2e} ({:.2} u)",
        worst / U
    );
}

// ---------------------------------------------------------------------------
// The stable forms earn their keep.

/// At c3 = 1e-3 (β = 0.037°, and c1 = 3.4e6 for the same β), near α = 0: the
/// crate's forms against the naive f32 forms (sin²α = 1 − cos²α with cos α =
/// N·H in f32; powf of N·H and of R·E), both against the f64 reference, over
/// the visible part of the peak (reference ≥ 1e-3).
#[test]
fn naive_f32_forms_lose_the_shiny_peak_where_the_stable_forms_do_not() {
    let c3 = 1e-3f32;
    let beta = reference::beta_from_c3(f64::from(c3));
    let c1 = reference::c1_from_beta(beta) as f32;
    let c1_phong = reference::c1_from_beta(2.0 * beta) as f32;
    // A fixed, arbitrary frame: a renderer's normals are not along an axis.
    let q = DQuat::from_axis_angle(DVec3::new(0.3, -0.7, 0.5).normalize(), 1.234);
    let names = [
        "D3 stable (crate)",
        "D3 naive 1 − cos²α",
        "D3 naive textbook",
        "D3 naive K1/K2",
        "D1 stable (crate)",
        "D1 naive powf(N·H)",
        "phong stable (crate)",
        "phong naive powf(R·E)",
    ];
    let mut worst = [0.0f64; 8];
    for k in 0..=600 {
        let alpha = 4.0 * beta * f64::from(k) / 600.0;
        for (phi, omega) in [(0.3, 1.1), (2.0, 4.0), (4.5, 0.2)] {
            let (l, e) = about_h(alpha, phi, 30f64.to_radians(), omega);
            let (n32, l32, e32) = (
                (q * DVec3::Z).as_vec3(),
                (q * l).as_vec3(),
                (q * e).as_vec3(),
            );
            let g = Geometry::new(n32, l32, e32).unwrap();
            let rg = reference::geometry(n32.as_dvec3(), l32.as_dvec3(), e32.as_dvec3());
            let (d3_ref, d1_ref) = (
                reference::d3(rg.alpha, c3.into()),
                reference::d1(rg.alpha, c1.into()),
            );
            let phong_ref = reference::phong(&rg, c1_phong.into());
            // The naive f32 forms, from the same f32 geometry.
            let cos = g.n_dot_h;
            let c3_2 = c3 * c3;
            let sin2_naive = 1.0 - cos * cos;
            let d3_naive = (c3_2 / (sin2_naive + c3_2 * cos * cos)).powi(2);
            let d3_textbook = (c3_2 / (cos * cos * (c3_2 - 1.0) + 1.0)).powi(2);
            let (k1, k2) = (c3_2 / (c3_2 - 1.0), 1.0 / (c3_2 - 1.0));
            let d3_k = (k1 / (cos * cos + k2)).powi(2);
            let d1_naive = cos.powf(c1);
            let phong_naive = g.r_dot_e.max(0.0).powf(c1_phong);
            let pairs = [
                (trowbridge_reitz(g.n_dot_h, g.sin2_alpha, c3), d3_ref),
                (d3_naive, d3_ref),
                (d3_textbook, d3_ref),
                (d3_k, d3_ref),
                (phong_distribution(g.n_dot_h, g.sin2_alpha, c1), d1_ref),
                (d1_naive, d1_ref),
                (phong(&g, c1_phong), phong_ref),
                (phong_naive, phong_ref),
            ];
            for (w, (ours, exact)) in worst.iter_mut().zip(pairs) {
                if exact >= 1e-3 {
                    *w = w.max((f64::from(ours) - exact).abs() / exact);
                }
            }
        }
    }
    eprintln!(
        "\nshiny peak, c3 = {c3} (β = {:.4}°, c1 = {c1:.3e}, phong c1 = {c1_phong:.3e}), α = 0..4β:",
        beta.to_degrees()
    );
    for (name, w) in names.iter().zip(worst) {
        eprintln!("   {name:<24} worst relative error {w:.3e}");
    }
    // The crate: within the inherent error of f32 directions near such a peak.
    // H's direction is known to a few u (B·u with B = 8, as in the sweeps), and
    // the error is that times |∂ln D/∂α|, whose maximum over the visible peak
    // (D ≥ 1e-3) is: D3: 4α/(α² + c3²) ≤ 2/c3; D1 ≈ exp(−c1α²/2): c1·α with
    // c1α²/2 ≤ ln 1000, so ≤ √(2 ln 1000 · c1); Phong: the same with c1_phong.
    let visible = 2.0 * 1000f64.ln();
    let bounds = [
        (0, 8.0 * U * 2.0 / f64::from(c3)),
        (4, 8.0 * U * (visible * f64::from(c1)).sqrt()),
        (6, 8.0 * U * (visible * f64::from(c1_phong)).sqrt()),
    ];
    for (i, bound) in bounds {
        eprintln!("   {:<24} bound {bound:.3e}", names[i]);
        assert!(
            worst[i] < bound,
            "{}: {:.3e} ≥ {bound:.3e}",
            names[i],
            worst[i]
        );
    }
    // The naive forms: D's errors are of order one (cos α = N·H rounds to 1
    // over α < 2.4e-4 = 0.37β, and 1 − cos²α has an absolute error of ~u
    // against c3² = 1e-6), at least 100 times the crate's. Phong's exponent
    // for the same β is ~c1/4 and R·E's rounding enters only as
    // c1_phong·u ≈ 5e-2: at least 20 times the crate's.
    for (naive, stable, factor, at_least) in [
        (1, 0, 100.0, 0.1),
        (2, 0, 100.0, 0.1),
        (3, 0, 100.0, 0.1),
        (5, 4, 100.0, 0.1),
        (7, 6, 20.0, 1e-2),
    ] {
        assert!(
            worst[naive] > factor * worst[stable] && worst[naive] > at_least,
            "{} ({:.3e}) should be far worse than {} ({:.3e})",
            names[naive],
            worst[naive],
            names[stable],
            worst[stable]
        );
    }
}
