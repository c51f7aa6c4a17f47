//! The paper's qualitative facts about the reflection lobes in the plane of
//! incidence (Blinn 1977, Figures 5 and 6; docs/models.md, "What one should see"),
//! computed from the crate's models for the paper's measured materials.
//!
//! N = (0, 0, 1), L = (−sin θi, 0, cos θi), E = (sin θe, 0, cos θe), θe from
//! −90° to 90° (to within 0.01° of either end), and the light reflected
//! towards E is pd·max(0, N·L) + ps·s. The diffuse half circle does not
//! depend on θe, so the bumps and their peaks are those of ps·s.
//!
//! `cargo test --test lobe_facts -- --nocapture` prints the measured numbers.

use glam::Vec3;
use hilight::brdf::{Geometry, Material, ModelKind, ModelSpec, SpecularLobe, lambert};

fn material(name: &str) -> Material {
    Material::preset(name).unwrap()
}

fn lobe(kind: ModelKind, m: &Material) -> SpecularLobe {
    // The paper's choices: D3 and the exact Fresnel term; Blinn-Phong with the
    // exponent of the same half-falloff angle as the material's c3 = 0.35.
    ModelSpec::new(kind).lobe(m).unwrap()
}

fn geometry(theta_i: f64, theta_e: f64) -> Geometry {
    let (ti, te) = (theta_i.to_radians(), theta_e.to_radians());
    let l = Vec3::new(-ti.sin() as f32, 0.0, ti.cos() as f32);
    let e = Vec3::new(te.sin() as f32, 0.0, te.cos() as f32);
    Geometry::new(Vec3::Z, l, e).unwrap()
}

/// ps·s towards θe.
fn specular(lobe: &SpecularLobe, m: &Material, theta_i: f64, theta_e: f64) -> f64 {
    let g = geometry(theta_i, theta_e);
    f64::from(m.ps * lobe.specular(&g, lobe.fresnel(&g)))
}

/// pd·max(0, N·L) + ps·s towards θe.
fn reflected(lobe: &SpecularLobe, m: &Material, theta_i: f64, theta_e: f64) -> f64 {
    let g = geometry(theta_i, theta_e);
    f64::from(m.pd * lambert(g.n_dot_l)) + specular(lobe, m, theta_i, theta_e)
}

/// θe from −89.99° to 89.99° in steps of 0.01°.
fn exits() -> impl Iterator<Item = f64> {
    (-8999..=8999).map(|k| f64::from(k) * 0.01)
}

/// The specular peak: (θe, ps·s) maximised over a 0.05° grid from −89.99° to
/// 89.99°, then refined on 0.001° and 0.00005° grids around the best point
/// (up to 89.9999°, where a lobe rising to grazing exit has its supremum).
fn peak(lobe: &SpecularLobe, m: &Material, theta_i: f64) -> (f64, f64) {
    let best = |range: &mut dyn Iterator<Item = f64>| {
        range.map(|te| (te, specular(lobe, m, theta_i, te))).fold(
            (0.0, f64::NEG_INFINITY),
            |a, b| if b.1 > a.1 { b } else { a },
        )
    };
    let mut grid = (-1800..=1800).map(|k| (f64::from(k) * 0.05).clamp(-89.99, 89.99));
    let mut top = best(&mut grid);
    for step in [0.001, 0.000_05] {
        let centre = top.0;
        top = best(
            &mut (-50..=50)
                .map(move |k| centre + f64::from(k) * step)
                .filter(|te| te.abs() <= 89.9999),
        );
    }
    top
}

/// The two bumps at `theta_i`: their largest difference over θe relative to the
/// larger peak, and their peaks (θe, ps·s).
fn compare(theta_i: f64, m: &Material) -> (f64, (f64, f64), (f64, f64)) {
    let (bp, ts) = (
        lobe(ModelKind::BlinnPhong, m),
        lobe(ModelKind::TorranceSparrow, m),
    );
    let (p_bp, p_ts) = (peak(&bp, m, theta_i), peak(&ts, m, theta_i));
    let difference = exits()
        .map(|te| (specular(&ts, m, theta_i, te) - specular(&bp, m, theta_i, te)).abs())
        .fold(0.0, f64::max);
    (difference / p_bp.1.max(p_ts.1), p_bp, p_ts)
}

/// F (15), D3 (10) and the grazing-exit limit of s in f64, from docs/models.md, for checks
/// that do not go through the crate.
mod exact {
    pub fn fresnel(c: f64, n: f64) -> f64 {
        let g = (n * n + c * c - 1.0).sqrt();
        0.5 * ((g - c) / (g + c)).powi(2)
            * (1.0 + ((c * (g + c) - 1.0) / (c * (g - c) + 1.0)).powi(2))
    }

    pub fn d3(alpha: f64, c3: f64) -> f64 {
        let cos2 = alpha.cos().powi(2);
        (c3 * c3 / (cos2 * (c3 * c3 - 1.0) + 1.0)).powi(2)
    }

    /// s as θe → 90° in the plane of incidence: α = (90° − θi)/2, E·H =
    /// cos((90° + θi)/2), and G/(N·E) → 2(N·H)/(E·H) (the masking term, the
    /// only one that stays finite as N·E → 0).
    pub fn grazing_exit(theta_i_deg: f64, c3: f64, n: f64) -> f64 {
        let alpha = (90.0 - theta_i_deg).to_radians() / 2.0;
        let e_dot_h = ((90.0 + theta_i_deg).to_radians() / 2.0).cos();
        d3(alpha, c3) * 2.0 * alpha.cos() / e_dot_h * fresnel(e_dot_h, n)
    }
}

/// The diffuse part alone is the half circle: pd·cos θi in every direction.
#[test]
fn the_diffuse_part_is_a_half_circle() {
    let al = material("aluminum");
    let none = lobe(ModelKind::Lambert, &al);
    for theta_i in [0.0f64, 30.0, 70.0] {
        let expected = f64::from(al.pd) * theta_i.to_radians().cos();
        for te in exits().step_by(100) {
            let got = reflected(&none, &al, theta_i, te);
            assert!((got - expected).abs() <= 1e-6, "{theta_i}°, {te}°: {got}");
        }
    }
}

/// 30° incidence, aluminum (ps 0.4, n 200, c3 0.35 and Blinn-Phong's c1 = 23.3
/// of the same β = 13.9°). At the mirror direction the two differ only by
/// F/(N·E) = F(cos 30°)/cos 30° = 0.9800/0.8660 = 1.1316 (D = G = 1 there).
/// Measured: peaks 0.400 at 30.0° (Blinn-Phong) and 0.466 at 35.9°
/// (Torrance-Sparrow, 16.5 % higher); the largest difference of the bumps is
/// 52.5 % of the peak, at θe ≈ 70°, on the grazing side, where Torrance-
/// Sparrow's 1/(N·E) = 2.9 lifts D3's tail (D3(20°) = 0.296 against D1 = 0.235).
/// "Almost identical" holds for the peak and the side towards the light, not
/// for that shoulder; it is still far closer than at 70° (below).
#[test]
fn at_30_degrees_blinn_phong_and_torrance_sparrow_nearly_agree() {
    let al = material("aluminum");
    let (bp, ts) = (
        lobe(ModelKind::BlinnPhong, &al),
        lobe(ModelKind::TorranceSparrow, &al),
    );
    let mirror = specular(&ts, &al, 30.0, 30.0) / specular(&bp, &al, 30.0, 30.0);
    let hand = exact::fresnel(30f64.to_radians().cos(), 200.0) / 30f64.to_radians().cos();
    assert!(
        (mirror - hand).abs() < 1e-5 && (hand - 1.1316).abs() < 1e-4,
        "{mirror} {hand}"
    );

    let (difference, p_bp, p_ts) = compare(30.0, &al);
    eprintln!(
        "30° incidence, aluminum: blinn-phong peak {:.4} at {:.2}°, torrance-sparrow {:.4} at {:.2}° \
         (ratio {:.3}); largest difference of the bumps {:.1} % of the peak",
        p_bp.1,
        p_bp.0,
        p_ts.1,
        p_ts.0,
        p_ts.1 / p_bp.1,
        100.0 * difference
    );
    assert!((p_bp.0 - 30.0).abs() < 0.02, "{p_bp:?}");
    assert!(p_ts.0 > 30.0 && p_ts.0 < 36.5, "{p_ts:?}");
    assert!(p_ts.1 / p_bp.1 < 1.17, "{p_bp:?} {p_ts:?}");
    assert!(difference < 0.53, "{difference}");
    // The side towards the light (θe ≤ 30°) agrees to 13 % of the peak
    // (measured 11.3 %).
    let light_side = (-8999..=3000)
        .map(|k| f64::from(k) * 0.01)
        .map(|te| (specular(&ts, &al, 30.0, te) - specular(&bp, &al, 30.0, te)).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "   on the side towards the light (θe ≤ 30°): {:.1} %",
        100.0 * light_side / p_ts.1
    );
    assert!(light_side / p_ts.1 < 0.13, "{light_side}");
}

/// 70° incidence: the Torrance-Sparrow bump is much larger and off the mirror
/// direction. It has no interior maximum: it rises all the way to grazing
/// exit, where G/(N·E) → 2(N·H)/(E·H) = 2 cos 10°/cos 80° = 11.3 keeps it
/// finite: s → D3(10°)·11.34·F(cos 80°) = 0.676·11.34·0.944 = 7.24, against
/// Blinn-Phong's peak 1 at the mirror.
#[test]
fn at_70_degrees_torrance_sparrow_is_much_larger_and_off_mirror() {
    let al = material("aluminum");
    let (difference, p_bp, p_ts) = compare(70.0, &al);
    let ratio = p_ts.1 / p_bp.1;
    let limit = f64::from(al.ps) * exact::grazing_exit(70.0, 0.35, 200.0);
    eprintln!(
        "70° incidence, aluminum: blinn-phong peak {:.4} at {:.2}°, torrance-sparrow {:.4} at {:.4}° \
         (f64 grazing limit {limit:.4}); ratio {ratio:.3}, largest difference {:.1} % of the peak",
        p_bp.1,
        p_bp.0,
        p_ts.1,
        p_ts.0,
        100.0 * difference
    );
    assert!((p_bp.0 - 70.0).abs() < 0.02, "{p_bp:?}");
    assert!(ratio > 2.0 && (ratio - 7.24).abs() < 0.01, "{ratio}");
    // Off the mirror direction (70°), towards grazing: at grazing exit.
    assert!(p_ts.0 > 89.99, "{p_ts:?}");
    assert!(
        (p_ts.1 - limit).abs() < 1e-4 * limit,
        "{} vs {limit}",
        p_ts.1
    );
    // At the mirror direction itself s = F/(N·E) = 0.968/cos 70° = 2.83.
    let ts = lobe(ModelKind::TorranceSparrow, &al);
    let mirror = specular(&ts, &al, 70.0, 70.0) / f64::from(al.ps);
    assert!(
        (mirror - exact::fresnel(70f64.to_radians().cos(), 200.0) / 70f64.to_radians().cos()).abs()
            < 1e-5
    );
    assert!(p_ts.1 > 2.5 * f64::from(al.ps) * mirror);
}

/// MgO (ps 0.667, n 1.8) against aluminum (ps 0.4, n 200), both c3 = 0.35:
/// at normal incidence MgO's Torrance-Sparrow peak is ps·F₀ = 0.667·0.0816 =
/// 0.0544 against 0.4·0.9802 = 0.392 (a fraction 0.1389); it overtakes
/// aluminum's only near grazing incidence. Above θi ≈ 67° both peaks sit at
/// grazing exit, where the lobes differ only in ps·F(E·H), so the crossing is
/// also where 0.667·F(c, 1.8) = 0.4·F(c, 200) with c = cos((90° + θi)/2): an
/// independent f64 bisection must agree.
#[test]
fn mgo_overtakes_aluminum_only_at_grazing_incidence() {
    let (al, mgo) = (material("aluminum"), material("mgo"));
    let (ts_al, ts_mgo) = (
        lobe(ModelKind::TorranceSparrow, &al),
        lobe(ModelKind::TorranceSparrow, &mgo),
    );
    let excess = |theta_i: f64| peak(&ts_mgo, &mgo, theta_i).1 - peak(&ts_al, &al, theta_i).1;

    let (p_mgo, p_al) = (peak(&ts_mgo, &mgo, 0.0).1, peak(&ts_al, &al, 0.0).1);
    let hand = 0.667 * exact::fresnel(1.0, 1.8) / (0.4 * exact::fresnel(1.0, 200.0));
    eprintln!(
        "normal incidence: mgo peak {p_mgo:.4}, aluminum {p_al:.4}, fraction {:.4}",
        p_mgo / p_al
    );
    assert!((p_mgo / p_al - hand).abs() < 1e-4 && (hand - 0.1389).abs() < 1e-4);

    // Bisection on the crate's peaks.
    let (mut lo, mut hi) = (60.0, 85.0);
    assert!(excess(lo) < 0.0 && excess(hi) > 0.0);
    while hi - lo > 1e-4 {
        let mid = 0.5 * (lo + hi);
        if excess(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let crossing = 0.5 * (lo + hi);
    // Bisection on the f64 grazing-exit limits.
    let limit = |ti: f64| {
        0.667 * exact::grazing_exit(ti, 0.35, 1.8) - 0.4 * exact::grazing_exit(ti, 0.35, 200.0)
    };
    let (mut lo, mut hi) = (60.0, 85.0);
    while hi - lo > 1e-9 {
        let mid = 0.5 * (lo + hi);
        if limit(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    eprintln!(
        "mgo's torrance-sparrow peak overtakes aluminum's at θi = {crossing:.4}° \
         (f64 grazing-exit limits: {lo:.4}°)"
    );
    // docs/models.md, "What one should see": 76.87°. Measured 76.867° (f64 limits: 76.8669°).
    assert!((crossing - lo).abs() < 0.005, "{crossing} vs {lo}");
    assert!((crossing - 76.867).abs() < 0.01, "{crossing}");
    // Below it, MgO's peak is lower at every incidence; above it, higher.
    for k in 0..=89 {
        let ti = f64::from(k);
        assert_eq!(excess(ti) > 0.0, ti > crossing, "θi = {ti}");
    }
}

/// The Torrance-Sparrow peak's exit angle never decreases as incidence grows,
/// stays past the mirror direction, and reaches grazing exit: smoothly at
/// first, then in two jumps, measured at 0.05° steps: aluminum's maximum moves
/// at θi ≈ 40.6° from 51° to the corner of G/(N·E) where masking begins
/// (θe = 73.5°; the corner lies at 1/(N·E) = 2(N·H)/(E·H)), and at θi ≈ 67.1°
/// from 83.2° to grazing exit; MgO's, whose F grows towards grazing, is at
/// the corner from θi < 35° and at grazing from θi ≈ 50°. The argmax of an
/// f32 lobe is known to ~0.01° on its flat top, hence steps of 0.5° and a
/// tolerance of 0.02°.
#[test]
fn the_torrance_sparrow_peak_moves_towards_grazing_exit() {
    for (name, grazing_from) in [("aluminum", 67.5), ("mgo", 50.5)] {
        let m = material(name);
        let ts = lobe(ModelKind::TorranceSparrow, &m);
        let mut previous = 0.0f64;
        let mut path = Vec::new();
        for k in 1..=179 {
            let theta_i = f64::from(k) * 0.5;
            let (te, _) = peak(&ts, &m, theta_i);
            assert!(
                te >= previous - 0.02,
                "{name}: {theta_i}°: {te} < {previous}"
            );
            assert!(
                te > theta_i,
                "{name}: peak {te} not past the mirror at {theta_i}°"
            );
            if theta_i >= grazing_from {
                assert!(te > 89.99, "{name}: {theta_i}°: {te}");
            }
            if k % 20 == 0 {
                path.push(format!("{theta_i}°→{te:.2}°"));
            }
            previous = previous.max(te);
        }
        eprintln!("{name}: peak exit angle {}", path.join(", "));
    }
}
