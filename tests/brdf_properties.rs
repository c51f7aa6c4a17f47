//! Properties of the reflection models over random geometry and parameters.
//!
//! Where a property is an equality or a bound that f32 can only meet up to
//! rounding, the tolerance is stated in ulps (f32::EPSILON = 2⁻²³, one ulp at 1)
//! or derived from the conversion's condition number.

use glam::{DVec3, Vec3};
use hilight::brdf::{
    Facets, Fresnel, Geometry, Shininess, SpecularLobe, attenuation, attenuation_over_n_dot_e,
    beta_from_c1, beta_from_c2, beta_from_c3, blinn_phong, c1_from_beta, c2_from_beta,
    c3_from_beta, facet_fresnel, fresnel_dielectric, fresnel_schlick, gaussian, lambert,
    normal_incidence_reflectance, phong, phong_distribution, torrance_sparrow, trowbridge_reitz,
    trowbridge_reitz_textured,
};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;
use std::f64::consts::{FRAC_PI_2, SQRT_2, TAU};

const EPS: f32 = f32::EPSILON;
/// The unit roundoff of f32, 2⁻²⁴, in f64.
const U: f64 = f32::EPSILON as f64 / 2.0;
/// Above n* = 2 + √3 = 3.732 050 8 the unpolarised Fresnel reflectance is not
/// monotone in the angle: its p-polarised dip near grazing undercuts F at
/// normal incidence (n* found by bisection on the f64 formula). The largest
/// f32 below it:
const MONOTONE_UP_TO: f32 = 3.732_05;
/// F's own f32 accuracy, relative: the sweeps in brdf_reference.rs measure
/// ≤ 8u (4.6e-7); at n* dF/dc = 0 at one point, so monotonicity can only
/// hold to that: F(lo) ≥ F(hi)·(1 − 16u).
const F_ACCURACY: f32 = 8.0 * EPS;

/// The default 256 cases; a failure is saved beside this file
/// (tests/brdf_properties.proptest-regressions), as there is no lib.rs here
/// for proptest's default location.
fn config() -> ProptestConfig {
    ProptestConfig {
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource(
            "proptest-regressions",
        ))),
        ..ProptestConfig::default()
    }
}

// ---------------------------------------------------------------------------
// Strategies.

/// A unit vector, uniform on the sphere.
fn unit() -> impl Strategy<Value = Vec3> {
    (-1.0f64..=1.0, 0.0f64..TAU).prop_map(|(z, phi)| {
        let r = (1.0 - z * z).sqrt();
        DVec3::new(r * phi.cos(), r * phi.sin(), z).as_vec3()
    })
}

/// N, L, E unit, with L and E above the surface of N.
fn above() -> impl Strategy<Value = (Vec3, Vec3, Vec3)> {
    (unit(), unit(), unit()).prop_map(|(n, l, e)| {
        let flip = |v: Vec3| if n.dot(v) < 0.0 { -v } else { v };
        (n, flip(l), flip(e))
    })
}

fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f32> {
    (lo.ln()..=hi.ln()).prop_map(|x| x.exp() as f32)
}

/// Model parameters over their whole ranges: c1, c2 in [0.1, 1e9], c3 in
/// [1e-4, 1], c_min ≤ c3, n in [1, 1e6] (n = 1 a quarter of the time).
#[derive(Clone, Copy, Debug)]
struct Params {
    c1: f32,
    c2: f32,
    c3: f32,
    c_min: f32,
    ior: f32,
}

fn params() -> impl Strategy<Value = Params> {
    (
        log_uniform(0.1, 1e9),
        log_uniform(0.1, 1e9),
        log_uniform(1e-4, 1.0),
        0.0f32..=1.0,
        prop_oneof![Just(1.0f32), log_uniform(1e-6, 1e6).prop_map(|x| 1.0 + x)],
    )
        .prop_map(|(c1, c2, c3, t, ior)| Params {
            c1,
            c2,
            c3: c3.min(1.0),
            c_min: (c3.min(1.0) * t).max(1e-4),
            ior: ior.min(1e6),
        })
}

/// A finite f32 of any magnitude, sign, or zero (subnormals included).
fn any_finite() -> impl Strategy<Value = f32> {
    prop_oneof![
        -1.0f32..=1.0,
        Just(0.0f32),
        (-45.0f64..38.0, any::<bool>()).prop_map(|(e, neg)| {
            let x = 10f64.powf(e) as f32;
            if neg { -x } else { x }
        }),
        Just(f32::MAX),
        Just(-f32::MIN_POSITIVE),
        Just(1e-45f32),
    ]
}

fn any_vector() -> impl Strategy<Value = Vec3> {
    (any_finite(), any_finite(), any_finite()).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// Adversarial triples: arbitrary finite vectors, and unit ones in the
/// degenerate relations (L = −E exactly, L = E, N = ±L, N ⟂ L and E), each
/// scaled by an arbitrary power of ten.
fn adversarial() -> impl Strategy<Value = (Vec3, Vec3, Vec3)> {
    let scale = || (-40.0f64..38.0).prop_map(|e| 10f64.powf(e) as f32);
    prop_oneof![
        (any_vector(), any_vector(), any_vector()),
        (unit(), unit(), unit(), scale(), scale(), scale(), 0..5usize).prop_map(
            |(a, b, c, sa, sb, sc, relation)| {
                let (n, l, e) = match relation {
                    0 => (a, b, -b),
                    1 => (a, b, b),
                    2 => (b, b, c),
                    3 => (-b, b, c),
                    _ => (a.cross(b), a, -a),
                };
                (n * sa, l * sb, e * sc)
            }
        ),
    ]
}

// ---------------------------------------------------------------------------
// Evaluating everything.

/// Every model and factor the crate has, at one geometry.
fn everything(g: &Geometry, p: &Params) -> Vec<(&'static str, f32)> {
    let (nh, s2) = (g.n_dot_h, g.sin2_alpha);
    let exact = facet_fresnel(g, Fresnel::Exact { ior: p.ior });
    let f0 = normal_incidence_reflectance(p.ior);
    let schlick = facet_fresnel(g, Fresnel::Schlick { f0 });
    let mut out = vec![
        ("lambert", lambert(g.n_dot_l)),
        ("D1", phong_distribution(nh, s2, p.c1)),
        ("D2", gaussian(nh, s2, p.c2)),
        ("D3", trowbridge_reitz(nh, s2, p.c3)),
        (
            "D3 textured",
            trowbridge_reitz_textured(nh, s2, p.c3, p.c_min),
        ),
        ("G", attenuation(nh, g.n_dot_e, g.n_dot_l, g.e_dot_h)),
        (
            "G/(N.E)",
            attenuation_over_n_dot_e(nh, g.n_dot_e, g.n_dot_l, g.e_dot_h),
        ),
        ("F", fresnel_dielectric(g.e_dot_h, p.ior)),
        ("F schlick", fresnel_schlick(g.e_dot_h, f0)),
        ("phong", phong(g, p.c1)),
        ("blinn-phong", blinn_phong(g, p.c1)),
    ];
    for facets in [
        Facets::D1 { c1: p.c1 },
        Facets::D2 { c2: p.c2 },
        Facets::D3 { c3: p.c3 },
    ] {
        for f in [exact, schlick, 1.0] {
            out.push(("torrance-sparrow", torrance_sparrow(g, facets, f)));
        }
    }
    for lobe in [
        SpecularLobe::None,
        SpecularLobe::Phong { c1: p.c1 },
        SpecularLobe::BlinnPhong { c1: p.c1 },
        SpecularLobe::TorranceSparrow {
            facets: Facets::D3 { c3: p.c3 },
            fresnel: Fresnel::Exact { ior: p.ior },
        },
        SpecularLobe::TorranceSparrow {
            facets: Facets::D2 { c2: p.c2 },
            fresnel: Fresnel::Schlick { f0 },
        },
    ] {
        let terms = lobe.eval(g);
        out.push(("lobe s", terms.s));
        out.extend(terms.d.map(|d| ("lobe d", d)));
        out.extend(terms.g.map(|g| ("lobe g", g)));
        out.extend(terms.f.map(|f| ("lobe f", f)));
    }
    out
}

fn all_finite_and_non_negative(g: &Geometry, p: &Params) -> Result<(), TestCaseError> {
    for (name, value) in everything(g, p) {
        prop_assert!(
            value.is_finite() && value >= 0.0,
            "{name} = {value} at {g:?}, {p:?}"
        );
    }
    Ok(())
}

// ---------------------------------------------------------------------------
// Finite, non-negative, never NaN.

proptest! {
    #![proptest_config(config())]

    #[test]
    fn every_model_is_finite_and_non_negative(n in unit(), l in unit(), e in unit(), p in params()) {
        let g = Geometry::new(n, l, e).unwrap();
        all_finite_and_non_negative(&g, &p)?;
    }

    /// Vectors of any finite length (1e-45 to 3.4e38) and degenerate
    /// relations: Geometry::new accepts every finite non-zero vector (it
    /// normalises), rejects only zero vectors, and nothing is ever NaN.
    #[test]
    fn adversarial_vectors_never_give_nan((n, l, e) in adversarial(), p in params()) {
        match Geometry::new(n, l, e) {
            Ok(g) => {
                for x in [g.n_dot_l, g.n_dot_e, g.n_dot_h, g.e_dot_h, g.sin2_alpha, g.r_dot_e,
                          g.one_minus_r_dot_e] {
                    prop_assert!(x.is_finite(), "{g:?}");
                }
                all_finite_and_non_negative(&g, &p)?;
            }
            Err(err) => prop_assert!(
                [n, l, e].contains(&Vec3::ZERO),
                "{err}: rejected finite non-zero vectors {n} {l} {e}"
            ),
        }
    }

    /// Normalising does not depend on the length: any power-of-ten scale of
    /// N, L and E gives the geometry of the unit vectors, to a few ulps.
    #[test]
    fn geometry_does_not_depend_on_the_lengths(
        (n, l, e) in above(),
        // 1e-37..1e37: the scaled vector itself stays normal in f32 (below,
        // the input has already lost its direction before Geometry::new).
        scales in (-37.0f64..37.0, -37.0f64..37.0, -37.0f64..37.0),
    ) {
        let k = |x: f64| 10f64.powf(x) as f32;
        let a = Geometry::new(n * k(scales.0), l * k(scales.1), e * k(scales.2)).unwrap();
        let b = Geometry::new(n, l, e).unwrap();
        for (x, y) in [(a.n_dot_l, b.n_dot_l), (a.n_dot_e, b.n_dot_e), (a.n_dot_h, b.n_dot_h),
                       (a.e_dot_h, b.e_dot_h)] {
            prop_assert!((x - y).abs() <= 8.0 * EPS, "{a:?} vs {b:?}");
        }
    }
}

// ---------------------------------------------------------------------------
// Ranges of D, G and F.

proptest! {
    #![proptest_config(config())]

    /// D ≤ 1 everywhere, and D = 1 at N = H.
    /// D1 and D2 are exp of a non-positive number, ≤ 1 exactly; D3 =
    /// (c3²/(sin²α + c3²cos²α))² with sin²α + cos²α = |N|²|H|², which is 1 only
    /// to ~2 ulps in f32: D3 ≤ 1 + 4 ulps (measured: 1 + 2 ulps, at c3 = 1).
    /// At the exact peak (N·H = 1, sin²α = 0) every D is exactly 1; through a
    /// geometry with L = E = N, H = 2N/|2N| is N only to α ≤ 4u rad, so
    /// D ≥ 1 − c1(4u)²/2, 1 − (4u·c2)², 1 − 4(4u/c3)² − 8 ulps respectively.
    #[test]
    fn distributions_are_at_most_one_and_one_at_the_peak(
        (n, l, e) in above(), p in params(),
    ) {
        let g = Geometry::new(n, l, e).unwrap();
        let (nh, s2) = (g.n_dot_h, g.sin2_alpha);
        prop_assert!(phong_distribution(nh, s2, p.c1) <= 1.0);
        prop_assert!(gaussian(nh, s2, p.c2) <= 1.0);
        prop_assert!(trowbridge_reitz(nh, s2, p.c3) <= 1.0 + 4.0 * EPS);
        prop_assert_eq!(phong_distribution(1.0, 0.0, p.c1), 1.0);
        prop_assert_eq!(gaussian(1.0, 0.0, p.c2), 1.0);
        prop_assert_eq!(trowbridge_reitz(1.0, 0.0, p.c3), 1.0);
        let peak = Geometry::new(n, n, n).unwrap();
        let (nh, s2) = (peak.n_dot_h, peak.sin2_alpha);
        let alpha = 4.0 * U;
        let (c1, c2, c3) = (f64::from(p.c1), f64::from(p.c2), f64::from(p.c3));
        for (d, floor) in [
            (phong_distribution(nh, s2, p.c1), 1.0 - c1 * alpha * alpha / 2.0),
            (gaussian(nh, s2, p.c2), 1.0 - (c2 * alpha).powi(2)),
            (trowbridge_reitz(nh, s2, p.c3), 1.0 - 4.0 * (alpha / c3).powi(2) - 16.0 * U),
        ] {
            prop_assert!(f64::from(d) >= floor && d <= 1.0 + 4.0 * EPS, "{d} < {floor} at {peak:?}");
        }
    }

    /// G ∈ [0, 1], and G/(N·E) ≥ 0, for any geometry.
    #[test]
    fn attenuation_is_in_the_unit_interval(n in unit(), l in unit(), e in unit()) {
        let g = Geometry::new(n, l, e).unwrap();
        let a = attenuation(g.n_dot_h, g.n_dot_e, g.n_dot_l, g.e_dot_h);
        prop_assert!((0.0..=1.0).contains(&a), "G = {a}");
        prop_assert!(attenuation_over_n_dot_e(g.n_dot_h, g.n_dot_e, g.n_dot_l, g.e_dot_h) >= 0.0);
    }

    /// F ∈ [0, 1] for n ∈ [1, 1e6] and c ∈ [0, 1]. At c → 0, F → 1 through
    /// (n² − 1)/(g + c)² ≈ 1, which f32 rounds up by up to 2 ulps: F ≤ 1 + 2 ulps.
    #[test]
    fn fresnel_is_in_the_unit_interval(c in 0.0f32..=1.0, p in params()) {
        let f = fresnel_dielectric(c, p.ior);
        prop_assert!((0.0..=1.0 + 2.0 * EPS).contains(&f), "F({c}, {}) = {f}", p.ior);
        let s = fresnel_schlick(c, normal_incidence_reflectance(p.ior));
        prop_assert!((0.0..=1.0).contains(&s), "Schlick F({c}, {}) = {s}", p.ior);
    }

    /// F is non-increasing in c = E·H (rises towards grazing) for 1 < n ≤ 2 + √3.
    #[test]
    fn fresnel_is_monotone_for_dielectrics(
        a in 0.0f32..=1.0, b in 0.0f32..=1.0, ior in 1.0f32..=MONOTONE_UP_TO,
    ) {
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        let (f_lo, f_hi) = (fresnel_dielectric(lo, ior), fresnel_dielectric(hi, ior));
        prop_assert!(f_lo >= f_hi * (1.0 - 2.0 * F_ACCURACY),
                     "F({lo}) = {f_lo} < F({hi}) = {f_hi} at n = {ior}");
    }
}

/// Above n = 2 + √3 the claim "F non-increasing in E·H for n > 1" is false:
/// the p-polarised reflectance dips to 0 at Brewster's angle, near grazing for
/// large n, and pulls the average below F at normal incidence. The paper's
/// metal (n = 200) has F(0.005) = 0.67 < F(1) = 0.98.
#[test]
fn fresnel_is_not_monotone_for_large_indices() {
    for ior in [4.0f32, 10.0, 200.0, 1e6] {
        let normal = fresnel_dielectric(1.0, ior);
        let dip = (1..10_000)
            .map(|i| fresnel_dielectric(i as f32 / 10_000.0, ior))
            .fold(f32::INFINITY, f32::min);
        assert!(dip < normal, "n = {ior}: dip {dip}, normal {normal}");
    }
    assert!(fresnel_dielectric(0.005, 200.0) < 0.7);
    // Up to 2 + √3 a fine scan finds no increase beyond F's own accuracy
    // (that is all f32 can show where dF/dc = 0).
    for ior in [1.000_1f32, 1.33, 1.8, 2.5, 3.5, MONOTONE_UP_TO] {
        let mut previous = f32::INFINITY;
        for i in 0..=20_000 {
            let f = fresnel_dielectric(i as f32 / 20_000.0, ior);
            assert!(
                f <= previous * (1.0 + 2.0 * F_ACCURACY),
                "n = {ior} at c = {}",
                i as f32 / 20_000.0
            );
            previous = previous.min(f);
        }
    }
}

// ---------------------------------------------------------------------------
// Helmholtz reciprocity.

proptest! {
    #![proptest_config(config())]

    /// Swapping L and E: H, N·H, E·H and sin²α are unchanged and N·L ↔ N·E,
    /// so D·G·F and (N·H)^c1 are symmetric (to 2 ulps); Phong's (R·E)^c1 with
    /// R·E = 2(N·L)(N·E) − L·E is symmetric, but its f32 1 − R·E = |R − E|²/2
    /// differs by a few u·|R − E| between the two orders, which c1 amplifies;
    /// Torrance-Sparrow's s = D·G·F/(N·E) is not symmetric, s·(N·E) is.
    #[test]
    fn reciprocity((n, l, e) in above(), p in params()) {
        let a = Geometry::new(n, l, e).unwrap();
        let b = Geometry::new(n, e, l).unwrap();
        let close = |x: f32, y: f32, rel: f64| {
            (f64::from(x) - f64::from(y)).abs() <= rel * f64::from(x.max(y)) + 1e-30
        };
        let f = |g: &Geometry| facet_fresnel(g, Fresnel::Exact { ior: p.ior });
        for facets in [Facets::D1 { c1: p.c1 }, Facets::D2 { c2: p.c2 }, Facets::D3 { c3: p.c3 }] {
            let dgf = |g: &Geometry| {
                facets.eval(g.n_dot_h, g.sin2_alpha)
                    * attenuation(g.n_dot_h, g.n_dot_e, g.n_dot_l, g.e_dot_h)
                    * f(g)
            };
            prop_assert!(close(dgf(&a), dgf(&b), 4.0 * U), "D·G·F {} vs {}", dgf(&a), dgf(&b));
            let sne = |g: &Geometry| torrance_sparrow(g, facets, f(g)) * g.n_dot_e;
            // Each side rounds G/(N·E) and the product with N·E: 16u.
            prop_assert!(close(sne(&a), sne(&b), 16.0 * U), "s·(N·E) {} vs {}", sne(&a), sne(&b));
        }
        prop_assert!(close(blinn_phong(&a, p.c1), blinn_phong(&b, p.c1), 4.0 * U));
        let x = f64::from(a.one_minus_r_dot_e.max(b.one_minus_r_dot_e));
        let r_dot_e = (1.0 - x).max(1e-30);
        let phong_tol = 16.0 * U * (1.0 + f64::from(p.c1) * (2.0 * x).sqrt() / r_dot_e);
        prop_assert!(
            close(phong(&a, p.c1), phong(&b, p.c1), phong_tol),
            "phong {} vs {} (tolerance {phong_tol:e})", phong(&a, p.c1), phong(&b, p.c1)
        );
    }
}

// ---------------------------------------------------------------------------
// Schlick, textured D3.

/// The worst |Schlick − exact| over n ∈ [1.3, 2] and c ∈ [0, 1]: 0.0683, at
/// n = 1.3 and c ≈ 0.11 (83.5° from the facet normal), where exact F = 0.490
/// and Schlick 0.559. The bound 0.07 is that, rounded up.
const SCHLICK_BOUND: f32 = 0.07;

#[test]
fn schlick_error_is_measured() {
    let mut worst = (0.0f32, 0.0f32, 0.0f32);
    for i in 0..=70 {
        let ior = 1.3 + 0.01 * i as f32;
        for j in 0..=2000 {
            let c = j as f32 / 2000.0;
            let err = (fresnel_schlick(c, normal_incidence_reflectance(ior))
                - fresnel_dielectric(c, ior))
            .abs();
            if err > worst.0 {
                worst = (err, ior, c);
            }
        }
    }
    eprintln!(
        "Schlick vs exact over n ∈ [1.3, 2]: worst |error| {:.4} at n = {}, c = {}",
        worst.0, worst.1, worst.2
    );
    assert!(worst.0 <= SCHLICK_BOUND && worst.0 > 0.06, "{worst:?}");
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn schlick_is_close_to_exact(c in 0.0f32..=1.0, ior in 1.3f32..=2.0) {
        let s = fresnel_schlick(c, normal_incidence_reflectance(ior));
        let f = fresnel_dielectric(c, ior);
        prop_assert!((s - f).abs() <= SCHLICK_BOUND, "n {ior} c {c}: {s} vs {f}");
    }

    /// Textured D3 is plain D3 when c3 = c_min, and ≤ 1 (to the 4 ulps of
    /// sin²α + cos²α = |N|²|H|², as plain D3) for c3 ≥ c_min.
    #[test]
    fn textured_d3((n, l, e) in above(), p in params()) {
        let g = Geometry::new(n, l, e).unwrap();
        let (nh, s2) = (g.n_dot_h, g.sin2_alpha);
        prop_assert_eq!(trowbridge_reitz_textured(nh, s2, p.c3, p.c3), trowbridge_reitz(nh, s2, p.c3));
        let d = trowbridge_reitz_textured(nh, s2, p.c3, p.c_min);
        prop_assert!(p.c_min <= p.c3 && d <= 1.0 + 4.0 * EPS, "{d} at c3 {} c_min {}", p.c3, p.c_min);
    }
}

// ---------------------------------------------------------------------------
// Shininess conversions.

/// d ln c / d ln β for each conversion (f64, from docs/models.md (18)–(20)).
fn log_slopes(beta: f64) -> (f64, f64, f64) {
    let (sin, cos) = (beta.sin(), beta.cos());
    // c1 = −ln 2/ln cos β: d ln c1/d ln β = β tan β / (−ln cos β).
    let c1 = beta * sin / cos / -cos.ln();
    // c2 = √(ln 2)/β: −1.
    // c3 = sin β/√(√2 − 1 + sin²β): d ln c3/d ln β = β cos β (√2 − 1)/(sin β (√2 − 1 + sin²β)).
    let c3 = beta * cos * (SQRT_2 - 1.0) / (sin * (SQRT_2 - 1.0 + sin * sin));
    (c1, -1.0, c3)
}

fn rel(a: f32, b: f32) -> f64 {
    ((f64::from(a) - f64::from(b)) / f64::from(b)).abs()
}

proptest! {
    #![proptest_config(config())]

    /// β → c → β. Each conversion is f64 inside and rounds its result to f32
    /// (u/2 each), so the round trip is off by u/2 + (u/2)/|d ln c/d ln β|:
    /// bound 2u·(1 + 1/|slope|).
    #[test]
    fn beta_round_trips(beta_deg in prop_oneof![log_uniform(5.7e-4, 1.0), 1.0f32..89.0]) {
        let beta = beta_deg.to_radians();
        let (s1, s2, s3) = log_slopes(beta.into());
        let b1 = beta_from_c1(c1_from_beta(beta));
        prop_assert!(rel(b1, beta) <= 2.0 * U * (1.0 + 1.0 / s1.abs()), "c1 at {beta_deg}°: {b1}");
        let b2 = beta_from_c2(c2_from_beta(beta));
        prop_assert!(rel(b2, beta) <= 2.0 * U * (1.0 + 1.0 / s2.abs()), "c2 at {beta_deg}°: {b2}");
        let b3 = beta_from_c3(c3_from_beta(beta)).unwrap();
        prop_assert!(rel(b3, beta) <= 2.0 * U * (1.0 + 1.0 / s3.abs()), "c3 at {beta_deg}°: {b3}");
    }

    /// c → β → c, bound 2u·(1 + |slope|), for c1 in [0.05, 1e9], c2 in [0.54, 1e9],
    /// c3 in [1e-4, 0.84] (the D3 with a β).
    #[test]
    fn parameter_round_trips(
        c1 in log_uniform(0.05, 1e9), c2 in log_uniform(0.54, 1e9), c3 in log_uniform(1e-4, 0.84),
    ) {
        let beta = beta_from_c1(c1);
        let back = c1_from_beta(beta);
        prop_assert!(rel(back, c1) <= 2.0 * U * (1.0 + log_slopes(beta.into()).0.abs()),
                     "c1 {c1} → β {beta} → {back}");
        let back = c2_from_beta(beta_from_c2(c2));
        prop_assert!(rel(back, c2) <= 4.0 * U, "c2 {c2} → {back}");
        let beta = beta_from_c3(c3).unwrap();
        let back = c3_from_beta(beta);
        prop_assert!(rel(back, c3) <= 2.0 * U * (1.0 + log_slopes(beta.into()).2.abs()),
                     "c3 {c3} → β {beta} → {back}");
    }

    /// Every shininess that validates converts to every model's parameter as
    /// a finite, positive number in its model's range, or says it cannot.
    #[test]
    fn valid_shininess_never_converts_to_nan(
        which in 0..4usize,
        c in log_uniform(1e-6, 1e9), c3 in 1e-4f32..=1.0, beta in 1e-5f32..std::f32::consts::FRAC_PI_2,
    ) {
        let s = [Shininess::C1(c), Shininess::C2(c), Shininess::C3(c3), Shininess::Beta(beta)][which];
        prop_assume!(s.validate().is_ok());
        if let Ok(b) = s.beta() {
            prop_assert!(b > 0.0 && f64::from(b) <= FRAC_PI_2 + 1e-7, "{s:?}: β = {b}");
        }
        for (name, value) in [("c1", s.c1()), ("c2", s.c2()), ("c3", s.c3()), ("phong c1", s.phong_c1())] {
            if let Ok(v) = value {
                prop_assert!(v.is_finite() && v > 0.0, "{s:?}.{name}() = {v}");
                if name == "c3" {
                    prop_assert!(v <= 1.0, "{s:?}.c3() = {v}");
                }
            }
        }
        // A conversion through β agrees with D at β: the distribution it names
        // falls to 1/2 there.
        if let (Ok(b), Ok(c3)) = (s.beta(), s.c3()) {
            // In f64, and short of 90°: a β within an ulp of 90° (c1 < 0.041)
            // may round past it in f32, where D3 is 0 by definition.
            let b = f64::from(b).min(FRAC_PI_2 - 1e-6);
            let (cos, sin2) = (b.cos().max(0.0) as f32, b.sin().powi(2).min(1.0) as f32);
            let d = trowbridge_reitz(cos, sin2, c3);
            prop_assert!(matches!(s, Shininess::C3(_)) || (d - 0.5).abs() < 1e-4, "{s:?}: D3(β) = {d}");
        }
    }
}

/// The paper's "duller D has no β": a Gaussian with c2 ≤ 2√(ln 2)/π falls to
/// only exp(−(c2·π/2)²) ≥ 1/2 at 90°, so another model cannot be given its
/// shininess. (Before the fix, Shininess::C2(0.3).c1() was Ok(NaN) and .c3()
/// Ok(0.486), a far shinier D3.)
#[test]
fn dull_gaussian_has_no_beta() {
    for c2 in [1e-6f32, 0.1, 0.3, 0.5, 0.53] {
        let s = Shininess::C2(c2);
        assert!(s.validate().is_ok());
        assert!(
            s.beta().is_err() && s.c1().is_err() && s.c3().is_err(),
            "{s:?}"
        );
        assert_eq!(s.c2(), Ok(c2), "D2 itself still takes it");
    }
    assert!(Shininess::C2(0.54).c1().is_ok());
}
