//! The optics of one interface: the reflected and refracted directions, the half vectors H and
//! H', and the Fresnel factors. What each function returns where the textbook formula fails
//! (grazing incidence, the critical angle, cosines rounded past 1, back faces, degenerate
//! vectors, β → 1, L = −V, extreme and invalid indices, non-finite input), as the doc comments
//! promise: the tests that write the naive formula out assert that it fails there and that hall
//! does not (docs/stability.md has one row per case). The exact formula where the function
//! promises it. Expected values are literals or formulas written here.
//!
//! Convention (the crate docs): every direction points away from the surface.

mod common;
use common::model::{
    BAD, EPS, GRAZING, all_terms, assert_finite_nonnegative, at_cos, materials, sample,
};
use hall::fresnel::{
    f0_from_indices, fresnel_conductor, fresnel_dielectric, fresnel_schlick,
    fresnel_schlick_dielectric,
};
use hall::optics::INDEX_MATCH_TOLERANCE;
use hall::shading::{self, ShadingGeometry};
use hall::{
    Attenuation, Fresnel, LightSample, Material, Rgb, TransmissionLobe, Vec3, half_vector, reflect,
    refract, transmission_half_vector,
};

// ---------------------------------------------------------------------------------------------
// The refracted direction: the formula, its conventions, renormalization

// src/model/optics.rs `refract`: three conventions, each failing for the change named.
// - `cos_i < 0.0` → `<=`: at grazing incidence (n·v = +0) v counts as on n's side, the limit
//   of n·v → 0⁺, so T leaves through the back of n.
// - `!l2.is_finite() || l2 == 0.0` → `&&`: an infinite v gave Some(NaN) instead of None.
// - `(l2 − 1).abs() > 1e-4` with `−` → `+` or `/`: every T renormalized, where the documented
//   behaviour keeps the exact formula for ordinary indices (only η's amplified rounding is
//   renormalized). The formula is written out here: T = −η(v − c·n) − cos_t·n, cos_t in f64.
#[test]
fn refract_keeps_the_exact_formula_and_its_conventions() {
    let t = refract(Vec3::X, Vec3::Y, 1.0, 1.5).unwrap();
    assert!(
        t.y < 0.0 && t.x < 0.0,
        "grazing from the front goes through the back: {t}"
    );
    assert_eq!(
        refract(Vec3::new(0.0, f32::INFINITY, 0.0), Vec3::Y, 1.0, 1.5),
        None
    );
    assert_eq!(
        refract(Vec3::new(f32::INFINITY, 1.0, 0.0), Vec3::Y, 1.0, 1.5),
        None
    );
    let mut renormalized_would_differ = 0;
    for (x, y, z) in [
        (0.3f32, 0.9f32, 0.1f32),
        (0.7, 0.2, -0.4),
        (-0.1, 0.5, 0.8),
        (0.9, 0.05, 0.3),
    ] {
        let v = Vec3::new(x, y, z).normalize();
        for (ei, et) in [(1.0f32, 1.5f32), (1.5, 1.0), (1.0, 2.417), (1.33, 1.0)] {
            let c = v.y;
            let eta = ei / et;
            let s2 = f64::from(eta).powi(2) * (1.0 - f64::from(c).powi(2));
            if s2 >= 1.0 {
                continue;
            }
            let cos_t = (1.0 - s2).sqrt() as f32;
            let want = -eta * (v - c * Vec3::Y) - cos_t * Vec3::Y;
            assert_eq!(
                refract(v, Vec3::Y, ei, et),
                Some(want),
                "v = {v}, {ei} → {et}"
            );
            if want / want.length_squared().sqrt() != want {
                renormalized_would_differ += 1;
            }
        }
    }
    // 2 of the 16 cases here have |T|² ≠ 1 in f32 and so would change if renormalized.
    assert!(renormalized_would_differ > 0, "{renormalized_would_differ}");
}

#[test]
fn refract_renormalizes_at_extreme_index_ratios() {
    // Fails for the renormalization test inverted (renormalize when |T|² is close to 1, keep T
    // when it is not). From the denser side at η = 1e3..1e5 the tangential part −η(V − cN)
    // carries the rounding of V − cN times η: |T| − 1 reaches about 0.1 without it.
    let (mut worst, mut dense) = (0.0f32, 0);
    for &ratio in &[1e3f32, 1e4, 1e5, 1e6] {
        for i in 0..64 {
            let a = i as f32 * 0.7;
            let n = Vec3::new(a.sin(), 0.5, a.cos()).normalize();
            let (t1, _) = n.any_orthonormal_pair();
            // sin θi = s/η, well inside the critical sine 1/η.
            for s in [0.1f32, 0.5, 0.9] {
                let sin_i = s / ratio;
                let v = (n * (1.0 - sin_i * sin_i).sqrt() + t1 * sin_i).normalize();
                // From the dense side the f32 cosine decides: within an ulp of 1 it rounds to
                // 1 (transmission) or to 1 − 2^-24 (sin²θt = η²·1.2e-7: TIR above η ≈ 3e3).
                if let Some(t) = refract(v, n, ratio, 1.0) {
                    dense += 1;
                    worst = worst.max((t.length() - 1.0).abs());
                }
                // And from the rare side into the dense one.
                let t = refract(v, n, 1.0, ratio).expect("into the denser medium");
                worst = worst.max((t.length() - 1.0).abs());
            }
        }
    }
    assert!(
        dense >= 200,
        "only {dense} transmissions from the dense side"
    );
    assert!(worst <= 5e-5 + 4.0 * f32::EPSILON, "|T| − 1 up to {worst}");
}

// src/model/optics.rs `normalize`: the slow path (squared length outside [1e-30, 1e30]) scales
// before it divides and refuses what it cannot scale. Fails for its guard changed (`!` deleted,
// `>` → `==` or `<`, `&&` → `||`) and its scaling changed (`v / m` → `v * m` or `v % m`).
#[test]
fn normalize_scales_tiny_and_huge_vectors_and_refuses_infinite_ones() {
    use hall::optics::normalize;
    for s in [1e-20f32, 1e-38, 1e-44, 1e20, 1e35, -1e-20, -1e35] {
        let u = normalize(Vec3::new(3.0 * s, 4.0 * s, 0.0)).unwrap_or_else(|| panic!("{s}"));
        let want = Vec3::new(0.6, 0.8, 0.0) * s.signum();
        // 1e-44 is a subnormal (3e-44 and 4e-44 hold a few bits only): 3·ulp off at worst.
        let tol = if s.abs() < 1e-40 { 0.05 } else { 1e-6 };
        assert!((u - want).abs().max_element() < tol, "scale {s}: {u}");
        assert!(
            (u.length() - 1.0).abs() < 1e-6,
            "scale {s}: |u| = {}",
            u.length()
        );
    }
    assert_eq!(
        normalize(Vec3::new(f32::MAX, f32::MAX, 0.0)).map(|u| u.z),
        Some(0.0)
    );
    assert_eq!(normalize(Vec3::ZERO), None);
    assert_eq!(normalize(Vec3::new(f32::INFINITY, 1.0, 0.0)), None);
    assert_eq!(normalize(Vec3::new(0.0, f32::NEG_INFINITY, 1e-25)), None);
    assert_eq!(normalize(Vec3::new(f32::NAN, 1e-25, 0.0)), None);
    assert_eq!(normalize(Vec3::new(1e-25, f32::NAN, 0.0)), None);
}

// ---------------------------------------------------------------------------------------------
// Grazing incidence

/// Naive Snell transmission: T = (η c − sqrt(1 − η²(1 − c²))) N − η V, no TIR test.
fn naive_refract(v: Vec3, n: Vec3, eta: f32) -> Vec3 {
    let c = n.dot(v);
    (eta * c - (1.0 - eta * eta * (1.0 - c * c)).sqrt()) * n - eta * v
}

#[test]
fn naive_snell_and_schlick_fail_at_grazing_incidence_and_hall_stays_in_range() {
    // Viewer inside glass near grazing: naive Snell takes the square root of a negative number.
    let mut naive_nan = 0;
    let mut hall_bad = 0;
    let mut naive_f_above_one = 0;
    for i in 0..1000 {
        let c = i as f32 * 1e-4; // cosines 0 .. 0.1
        let v = at_cos(c);
        if !naive_refract(v, Vec3::Z, 1.52).is_finite() {
            naive_nan += 1;
        }
        if refract(v, Vec3::Z, 1.52, 1.0).is_some_and(|t| !t.is_finite()) {
            hall_bad += 1;
        }
        // A shading normal rounding the cosine slightly negative: naive Schlick (1 − c)^5 > 1.
        let cn = -c;
        let f = 0.04 + 0.96 * (1.0 - cn).powi(5);
        if f > 1.0 {
            naive_f_above_one += 1;
        }
        let fh = fresnel_schlick(cn, 0.04);
        assert!((0.0..=1.0).contains(&fh));
        assert!((0.0..=1.0).contains(&fresnel_dielectric(cn, 1.0, 1.52)));
    }
    assert_eq!(
        naive_nan, 1000,
        "every grazing cosine from the dense side is TIR"
    );
    assert!(naive_f_above_one >= 999, "{naive_f_above_one}");
    assert_eq!(hall_bad, 0);
}

#[test]
fn refract_at_grazing_incidence_transmits_from_the_rarer_side_and_is_tir_from_the_denser() {
    for c in GRAZING {
        let v = at_cos(c);
        // Rarer → denser: T exists, unit, at the critical angle inside: cos θ_t = sqrt(1 − 1/β²).
        let t = refract(v, Vec3::Z, 1.0, 1.5).expect("grazing entry always transmits");
        assert!(t.is_finite());
        assert!(
            (t.length() - 1.0).abs() <= 4.0 * EPS,
            "{c}: |T| = {}",
            t.length()
        );
        let cos_t = (1.0f32 - 1.0 / 2.25).sqrt();
        assert!((-t.z - cos_t).abs() <= 4.0 * EPS, "{c}: T = {t}");
        // The tangential part continues V's travel: opposite V's, scaled by η_r = 1/1.5.
        assert!((t.x + 1.0 / 1.5).abs() <= 4.0 * EPS, "{c}: T = {t}");
        // Denser → rarer at grazing is TIR (sin²θ_t = β² > 1), from either side.
        assert_eq!(refract(v, Vec3::Z, 1.5, 1.0), None, "{c}");
        assert_eq!(refract(at_cos(-c), Vec3::Z, 1.5, 1.0), None, "{c}");
    }
}

#[test]
fn fresnel_reflectance_goes_to_one_at_grazing_incidence() {
    for c in GRAZING {
        for (a, b) in [(1.0, 1.5), (1.5, 1.0), (1.00029, 2.417), (1.33, 1.0)] {
            // From the rarer side the exact value is 1 − O(c): exactly 1 in f32 for c < 3e-8.
            let tol = if c < 3e-8 { 0.0 } else { 1e-5 };
            let d = fresnel_dielectric(c, a, b);
            assert!(d <= 1.0 && 1.0 - d <= tol, "dielectric {c} {a}->{b}: {d}");
            let s = fresnel_schlick_dielectric(c, a, b);
            assert!(
                s <= 1.0 && 1.0 - s <= 6.0 * tol,
                "schlick {c} {a}->{b}: {s}"
            );
            let t = Fresnel::Dielectric.transmittance(c, a, b);
            assert!(
                t.min_channel() >= 0.0 && t.max_channel() <= tol,
                "Fst {t:?}"
            );
        }
        // 1 − c rounds to 1 below half an ulp of 1 (2.98e-8): then Schlick is exactly 1.
        assert_eq!(fresnel_schlick(c, 0.04) == 1.0, c < 3e-8, "{c}");
        let k = fresnel_conductor(c, 1.0, 0.18, 3.42);
        assert!(k <= 1.0 && 1.0 - k <= 1e-4, "conductor {c}: {k}");
    }
    // Exactly tangent: exactly 1 for every physical choice.
    assert_eq!(fresnel_dielectric(0.0, 1.0, 1.5), 1.0);
    assert_eq!(fresnel_schlick(0.0, 0.04), 1.0);
    assert_eq!(fresnel_conductor(0.0, 1.0, 2.0, 4.0), 1.0);
}

#[test]
fn transmission_half_vector_at_grazing_view_is_minus_n_or_none_never_nan() {
    for c in GRAZING {
        let v = at_cos(c);
        for (eta_v, eta_l) in [(1.0, 1.5), (1.0, 2.417), (1.33, 1.52)] {
            // The light on the refracted view ray: −L·V = η_v/η_l = min/max, exactly the edge
            // where the highlight vanishes, so None is allowed; a vector must be −N.
            let l = refract(v, Vec3::Z, eta_v, eta_l).unwrap();
            if let Some(h) = transmission_half_vector(v, l, eta_v, eta_l) {
                assert!((h.length() - 1.0).abs() <= 4.0 * EPS);
                assert!(1.0 + h.z <= 1e-6, "H' = {h}");
                assert!(h.dot(l) > 0.0 && h.dot(v) < 0.0);
            }
            // A grazing light behind the surface, seen from the normal: −L·V = 0 < min/max.
            assert_eq!(transmission_half_vector(Vec3::Z, -v, eta_v, eta_l), None);
            // A grazing viewer and a light straight below: far off the refracted ray.
            assert_eq!(transmission_half_vector(v, -Vec3::Z, eta_v, eta_l), None);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The critical angle

#[test]
fn one_tir_predicate_keeps_the_weights_summing_to_one_where_two_naive_ones_disagree() {
    // Around the critical cosine, ulp by ulp: a naive code decides TIR twice, by two formulas
    // (Fresnel via sin θt = η sin θi ≥ 1, Snell via 1 − η²(1 − c²) < 0). Where they disagree a
    // dielectric's two ray weights do not sum to 1 (energy is lost or created).
    let eta = 1.52f32;
    let crit = (1.0 - 1.0 / (eta * eta)).sqrt();
    let mut c = crit;
    for _ in 0..200 {
        c = c.next_down();
    }
    let mut naive_disagree = 0;
    let mut hall_broken = 0;
    let m = Material::glass();
    for _ in 0..400 {
        let sin_i = (1.0 - c * c).sqrt();
        let fresnel_tir = eta * sin_i >= 1.0;
        let snell_tir = 1.0 - eta * eta * (1.0 - c * c) < 0.0;
        if fresnel_tir != snell_tir {
            naive_disagree += 1;
        }
        let g = ShadingGeometry {
            n: Vec3::Z,
            v: at_cos(c),
            eta_v: eta,
            eta_t: 1.0,
        };
        let sum = shading::reflection_weight(&m, &g).r + shading::transmission_weight(&m, &g).r;
        if (sum - 1.0).abs() > 1e-6 {
            hall_broken += 1;
        }
        c = c.next_up();
    }
    eprintln!("TIR boundary: naive predicates disagree at {naive_disagree} of 400 cosines");
    assert!(
        naive_disagree > 0,
        "the two naive predicates agreed everywhere"
    );
    assert_eq!(hall_broken, 0);
}

#[test]
fn tir_predicate_is_shared_ulp_by_ulp_across_the_critical_cosine() {
    for (eta_i, eta_t) in [
        (1.5f32, 1.0f32),
        (hall::ior::GLASS, hall::ior::AIR),
        (hall::ior::DIAMOND, 1.0),
        (hall::ior::WATER, 1.0),
        (hall::ior::DIAMOND, hall::ior::GLASS),
        (1.001, 1.0),
    ] {
        let r = f64::from(eta_i) / f64::from(eta_t);
        let crit = ((1.0 - 1.0 / (r * r)).sqrt()) as f32;
        let m = Material {
            ior: eta_t,
            ..Material::glass()
        };
        let (mut tir_seen, mut transmit_seen) = (false, false);
        // The decision as the cosine grows one ulp at a time: TIR, then transmission, with
        // exactly one switch (the predicate is evaluated in f64, so it is monotone in c).
        let mut previous_tir = None;
        let mut switches = 0;
        for k in -20000i32..=20000 {
            let c = f32::from_bits((crit.to_bits() as i32 + k) as u32);
            for side in [1.0f32, -1.0] {
                let v = Vec3::new(((1.0 - c) * (1.0 + c)).sqrt(), 0.0, side * c);
                let t = refract(v, Vec3::Z, eta_i, eta_t);
                let tir = t.is_none();
                assert_eq!(
                    tir,
                    fresnel_dielectric(side * c, eta_i, eta_t) == 1.0,
                    "{c}"
                );
                assert_eq!(
                    tir,
                    fresnel_schlick_dielectric(side * c, eta_i, eta_t) == 1.0,
                    "{c}"
                );
                let fst = Fresnel::Dielectric.transmittance(side * c, eta_i, eta_t);
                assert_eq!(tir, fst == Rgb::BLACK, "{c}");
                // The shading weights decide by the same test: under TIR the refracted ray has
                // no weight and the mirror ray carries the whole ksr·Fsr + kst·Fst = 1.
                let g = ShadingGeometry {
                    n: Vec3::Z * side,
                    v,
                    eta_v: eta_i,
                    eta_t,
                };
                assert_eq!(
                    tir,
                    shading::transmission_weight(&m, &g) == Rgb::BLACK,
                    "{c}"
                );
                if tir {
                    assert_eq!(shading::reflection_weight(&m, &g), Rgb::WHITE);
                } else {
                    let t = t.unwrap();
                    // T leaves on the far side of the surface, unit.
                    assert!(t.is_finite() && t.z * side < 0.0, "{c}: {t}");
                    assert!((t.length() - 1.0).abs() < 1e-5, "{c}: {t}");
                }
            }
            // Against the exact predicate (f64 from the same f32 inputs): cos below the critical
            // one is TIR, above it transmits, outside a band of 8 ulps of the radicand (hall
            // rounds η_i/η_t to f32 first). When the radicand was formed in f32 the decision
            // flickered inside the band, (1 − c)(1 + c) not being monotone in c at the ulp level:
            // for 1.001 → 1 it switched 23 times within ±3000 ulps of c.
            let tir = refract(at_cos(c), Vec3::Z, eta_i, eta_t).is_none();
            if previous_tir.is_some_and(|p| p != tir) {
                switches += 1;
                assert!(
                    !tir,
                    "{eta_i}->{eta_t}: back to TIR as the cosine grew, at {c}"
                );
            }
            previous_tir = Some(tir);
            let sin2_t = r * r * (1.0 - f64::from(c) * f64::from(c));
            let band = 8.0 * f64::from(EPS);
            if sin2_t >= 1.0 + band {
                assert!(
                    tir,
                    "{eta_i}->{eta_t}: transmits past the critical angle at {c}"
                );
                tir_seen = true;
            } else if sin2_t <= 1.0 - band {
                assert!(
                    !tir,
                    "{eta_i}->{eta_t}: TIR before the critical angle at {c}"
                );
                transmit_seen = true;
            }
        }
        assert!(
            tir_seen && transmit_seen,
            "{eta_i}->{eta_t}: the sweep never left the band"
        );
        assert_eq!(switches, 1, "{eta_i}->{eta_t}: the TIR decision flickered");
    }
}

// ---------------------------------------------------------------------------------------------
// |N·V| rounded above 1

#[test]
fn cosine_rounded_above_one_gives_normal_incidence_values() {
    for n in [
        Vec3::Z,
        Vec3::new(1.0, 2.0, 3.0).normalize(),
        Vec3::new(-0.3, 0.9, -0.1).normalize(),
    ] {
        for ulps in [1u32, 2, 8] {
            let v = n * f32::from_bits(1f32.to_bits() + ulps);
            let c = n.dot(v);
            assert!(c >= 1.0 - 4.0 * EPS, "{c}");
            for (a, b) in [(1.0f32, 1.5f32), (1.5, 1.0), (1.0, 2.417)] {
                let t = refract(v, n, a, b).expect("normal incidence never TIRs");
                assert!(
                    t.is_finite() && (t + v).length() <= 16.0 * EPS,
                    "{t} vs −{v}"
                );
                let t = refract(-v, n, a, b).unwrap();
                assert!((t - v).length() <= 16.0 * EPS, "back side: {t}");
                let f0 = f0_from_indices(a, b);
                for cc in [c, -c, 1.0 + EPS, -1.0 - EPS, 1.0 + 8.0 * EPS] {
                    let d = fresnel_dielectric(cc, a, b);
                    assert!((d - f0).abs() <= 8.0 * EPS * f0, "{cc}: {d} vs {f0}");
                    let s = fresnel_schlick_dielectric(cc, a, b);
                    assert!((s - f0).abs() <= 8.0 * EPS * f0, "{s}");
                    assert_eq!(fresnel_schlick(cc, f0), f0);
                    if cc.abs() >= 1.0 {
                        // Clamped to 1: bit for bit the normal-incidence value.
                        assert_eq!(d, fresnel_dielectric(1.0, a, b));
                        assert_eq!(s, fresnel_schlick_dielectric(1.0, a, b));
                    }
                }
            }
            let k0 = fresnel_conductor(1.0, 1.0, 2.0, 4.0);
            assert_eq!(fresnel_conductor(1.0 + EPS, 1.0, 2.0, 4.0), k0);
            assert!((fresnel_conductor(c, 1.0, 2.0, 4.0) - k0).abs() <= 8.0 * EPS);
            assert!((half_vector(v, v) - n).length() <= 4.0 * EPS);
            assert!((reflect(v, n) - v).length() <= 16.0 * EPS);
            for m in materials() {
                let g = ShadingGeometry::facing(v, n, 1.0, m.ior);
                for l in [v, -v, n] {
                    assert_finite_nonnegative(&all_terms(&m, &g, l), "N·V > 1");
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Back faces

#[test]
fn refract_from_the_back_face_flips_the_normal_exactly() {
    let n = Vec3::new(0.2, -0.4, 0.8).normalize();
    for c in [-1.0f32, -0.9, -0.5, -0.3, -1e-3, -1e-7] {
        let (t_, b) = n.any_orthonormal_pair();
        let s = ((1.0 - c) * (1.0 + c)).sqrt();
        let v = c * n + s * (0.6 * t_ + 0.8 * b);
        assert!(v.dot(n) < 0.0);
        for (a, bb) in [(1.0f32, 1.5f32), (1.5, 1.0), (1.33, 2.417)] {
            // V on the back: the same computation as with −N, bit for bit.
            let t = refract(v, n, a, bb);
            assert_eq!(t, refract(v, -n, a, bb), "{c} {a}->{bb}");
            if let Some(t) = t {
                assert!(t.dot(n) > 0.0, "T must leave through the front: {t}");
            }
            assert_eq!(fresnel_dielectric(c, a, bb), fresnel_dielectric(-c, a, bb));
        }
    }
    // facing() flips N and swaps the indices for a viewer inside.
    let v = Vec3::new(0.3, 0.0, -0.8).normalize();
    let g = ShadingGeometry::facing(v, Vec3::Z, 1.0, 1.5);
    assert_eq!((g.n, g.eta_v, g.eta_t), (-Vec3::Z, 1.5, 1.0));
    assert!(g.n.dot(g.v) > 0.0);
}

// ---------------------------------------------------------------------------------------------
// Degenerate vectors

#[test]
fn tiny_and_unnormalized_vectors_give_no_nan() {
    let tiny = Vec3::new(1e-20, -2e-20, 3e-20);
    // The sum's squared length underflows: H is still unit (zero only for a zero sum), never NaN.
    for (v, l) in [
        (tiny, tiny),
        (tiny, 2.0 * tiny),
        (Vec3::splat(1e-23), Vec3::splat(1e-23)),
        (Vec3::splat(1e-45), Vec3::ZERO),
    ] {
        let h = half_vector(v, l);
        assert!(h == Vec3::ZERO || (h.length() - 1.0).abs() < 1e-3, "{h}");
    }
    // Tiny but non-zero sums are scaled before normalizing: still exactly the unit direction.
    let h = half_vector(Vec3::splat(1e-23), Vec3::splat(1e-23));
    assert!(
        (h - Vec3::splat(1.0 / 3f32.sqrt())).length() <= 4.0 * EPS,
        "{h}"
    );
    assert_eq!(half_vector(Vec3::ZERO, Vec3::ZERO), Vec3::ZERO);
    // Unnormalized but finite inputs: H is still unit; R has |V|'s length.
    let v = Vec3::new(3.0, 0.0, 4.0);
    assert!((half_vector(v, Vec3::Z * 1e-3).length() - 1.0).abs() <= 4.0 * EPS);
    assert!((reflect(v, Vec3::Z).length() - 5.0).abs() <= 4.0 * EPS * 5.0);
    assert!((reflect(tiny, Vec3::Z).length() - tiny.length()).abs() <= 4.0 * EPS * 4e-20);
    for v in [
        tiny,
        Vec3::new(3.0, 0.0, 4.0),
        Vec3::new(1e30, 0.0, 1e30),
        Vec3::ZERO,
    ] {
        for (a, b) in [(1.0, 1.5), (1.5, 1.0)] {
            if let Some(t) = refract(v, Vec3::Z, a, b) {
                assert!(t.is_finite(), "{v}: {t}");
            }
            if let Some(h) = transmission_half_vector(v, -v, a, b) {
                assert!(h.is_finite() && (h.length() - 1.0).abs() < 1e-3);
            }
        }
    }
    // Terms with unnormalized and tiny directions: finite and non-negative.
    for m in materials() {
        for v in [tiny, Vec3::new(0.0, 3.0, 4.0), Vec3::new(0.0, 1e-20, 1e-25)] {
            let g = ShadingGeometry::facing(v, Vec3::Z, 1.0, m.ior);
            for l in [
                tiny,
                -tiny,
                Vec3::new(0.0, -5.0, 5.0),
                Vec3::new(1e30, 0.0, -1e30),
            ] {
                assert_finite_nonnegative(&all_terms(&m, &g, l), &format!("{m:?} {v} {l}"));
            }
        }
    }
}

/// A refraction whose result has no length is `None`, not a NaN direction (fails for `l2 > 0` →
/// `l2 >= 0` in `refract`): zero vectors, which pass every other test, give t = 0.
#[test]
fn refract_with_no_length_is_none() {
    assert_eq!(refract(Vec3::ZERO, Vec3::ZERO, 1.0, 1.5), None);
    assert_eq!(refract(Vec3::ZERO, Vec3::ZERO, 1.5, 1.0), None);
}

// ---------------------------------------------------------------------------------------------
// L = −V

#[test]
fn the_naive_half_vector_of_a_light_opposite_the_viewer_is_nan_and_hall_gives_zero_terms() {
    // L = −V: the naive half vector normalize(L + V) is 0/0.
    let v = at_cos(0.5);
    let naive = (v + -v) / (v + -v).length();
    assert!(naive.is_nan());
    assert_eq!(half_vector(v, -v), Vec3::ZERO);
    let g = ShadingGeometry {
        n: Vec3::Z,
        v,
        eta_v: 1.0,
        eta_t: 1.52,
    };
    let s = LightSample {
        l: -v,
        distance: 1.0,
        intensity: Rgb::WHITE,
    };
    // The light is behind the surface: no reflected or diffuse term, exactly. Plastic does
    // not transmit; through glass, H' = −V (light on the view ray's continuation), so
    // −N·H' = N·V = 0.5 and the lobe is 0.5^300 ≈ 4.9e-91: 0 in f32.
    for m in [Material::plastic(Rgb::WHITE), Material::glass()] {
        let t = shading::light_terms(&m, &g, &s);
        assert_eq!(t, shading::LightTerms::default(), "{m:?}");
    }
    let h = transmission_half_vector(v, -v, 1.0, 1.52).unwrap();
    assert!((h + v).length() < 1e-6, "{h}");
}

#[test]
fn opposite_light_and_view_give_a_zero_half_vector_and_finite_terms() {
    for v in [
        Vec3::Z,
        Vec3::new(0.0, 0.6, 0.8),
        Vec3::X,
        Vec3::new(0.3, -0.4, 0.5).normalize(),
    ] {
        assert_eq!(half_vector(v, -v), Vec3::ZERO);
        for m in materials() {
            let g = ShadingGeometry::facing(v, Vec3::Z, 1.0, m.ior);
            let t = all_terms(&m, &g, -v);
            assert_finite_nonnegative(&t, &format!("{m:?} L = −V = {}", -v));
            // L = −V lies behind the surface (or in it): never a reflection term.
            assert_eq!(t.specular_reflection_lights, Rgb::BLACK);
            assert_eq!(t.diffuse_lights, Rgb::BLACK);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// β → 1 and β = 1

#[test]
fn the_naive_h_prime_is_not_finite_at_beta_one_and_hall_has_none_near_it() {
    // Naive H' = (V + βL)/(β − 1): at β = 1 a 0/0 (L = −V) or ∞ direction, near 1 the
    // direction is decided by rounding.
    let v = at_cos(0.8);
    let naive = |beta: f32, l: Vec3| ((v + beta * l) / (beta - 1.0)).normalize();
    assert!(!naive(1.0, -v).is_finite());
    assert!(!naive(1.0, at_cos(-0.7)).is_finite());
    // hall: index-matched within 1e-4 has no H' and no glossy transmitted highlight.
    for beta in [1.0f32, 1.0 + 1e-6, 1.0 + 5e-5, 1.0 - 5e-5] {
        assert_eq!(transmission_half_vector(v, -v, 1.0, beta), None);
        assert_eq!(transmission_half_vector(v, at_cos(-0.7), 1.0, beta), None);
    }
    // And β = 1 passes the ray straight through with zero Fresnel.
    assert_eq!(refract(v, Vec3::Z, 1.33, 1.33), Some(-v));
    assert_eq!(fresnel_dielectric(0.3, 1.33, 1.33), 0.0);
    // Outside the tolerance the peak is where it belongs.
    let t = refract(v, Vec3::Z, 1.0, 1.001).unwrap();
    let h = transmission_half_vector(v, t, 1.0, 1.001).unwrap();
    assert!((h + Vec3::Z).length() < 2e-3);
}

#[test]
fn transmission_half_vector_near_beta_one_respects_index_match_tolerance() {
    let n = Vec3::Z;
    let v = Vec3::new(0.3, -0.2, 0.9).normalize();
    for eta_v in [1.0f32, 1.5] {
        for delta in [1e-3f32, 1e-4, 1e-5, 1e-6, 1e-7, 0.0] {
            for sign in [1.0f32, -1.0] {
                let eta_l = eta_v * (1.0 + sign * delta);
                let beta = eta_l / eta_v;
                let outside = (beta - 1.0).abs() >= INDEX_MATCH_TOLERANCE;
                // Light on the refracted view ray, and the straight-through light.
                for l in [refract(v, n, eta_v, eta_l).unwrap(), -v] {
                    let h = transmission_half_vector(v, l, eta_v, eta_l);
                    if !outside {
                        assert_eq!(h, None, "β = {beta} is index-matched");
                        continue;
                    }
                    let h = h.unwrap_or_else(|| panic!("no H' at β = {beta} for l {l}"));
                    assert!((h.length() - 1.0).abs() <= 4.0 * EPS, "β {beta}");
                    assert!(h.dot(l) > 0.0 && h.dot(v) < 0.0, "β {beta}: {h}");
                    if l == -v {
                        // Straight through: η_v V + η_l L = (η_v − η_l) V, oriented: H' = −V, to
                        // the same one-ulp-over-|β − 1| conditioning (8 ulps allowed).
                        let tol = 8.0 * EPS / (beta - 1.0).abs();
                        assert!((h + v).length() <= tol, "β {beta}: {h}");
                    } else {
                        // On the refracted ray H' = −N, up to about one ulp over |β − 1| of
                        // direction error (optics.rs): allow 8 ulps, and the tilt lowers −N·H'
                        // by its square over 2.
                        let tilt = 8.0 * EPS / (beta - 1.0).abs();
                        assert!(1.0 + n.dot(h) <= 4.0 * EPS + tilt * tilt, "β {beta}: {h}");
                    }
                }
                // The tolerance in plain numbers: 1e-3 is outside, 1e-5 and below inside; 1e-4
                // sits on the edge and is decided by the f32 rounding of η_l/η_v.
                if delta >= 1e-3 {
                    assert!(outside, "β = {beta}");
                } else if delta <= 1e-5 {
                    assert!(!outside, "β = {beta}");
                }
            }
        }
    }
}

#[test]
fn beta_exactly_one_passes_straight_through_with_zero_fresnel() {
    for eta in [1.0f32, hall::ior::AIR, 1.5, hall::ior::DIAMOND] {
        for v in [
            Vec3::Z,
            at_cos(0.3),
            at_cos(0.0),
            at_cos(-0.7),
            Vec3::new(3.0, 4.0, 0.5),
        ] {
            assert_eq!(refract(v, Vec3::Z, eta, eta), Some(-v), "exactly −v");
            assert_eq!(transmission_half_vector(v, -v, eta, eta), None);
            assert_eq!(transmission_half_vector(v, at_cos(-0.2), eta, eta), None);
        }
        for c in [1.0f32, 0.5, 1e-7, 0.0, -0.5, -1.0] {
            assert_eq!(fresnel_dielectric(c, eta, eta), 0.0);
            assert_eq!(fresnel_schlick_dielectric(c, eta, eta), 0.0);
            assert_eq!(f0_from_indices(eta, eta), 0.0);
            for f in [Fresnel::Dielectric, Fresnel::Schlick] {
                assert_eq!(f.reflectance(c, eta, eta), Rgb::BLACK);
                assert_eq!(f.transmittance(c, eta, eta), Rgb::WHITE);
            }
        }
        // The Phong-like transmitted lobe stays well defined at β = 1: it peaks at L = −V.
        let v = at_cos(0.6);
        let g = ShadingGeometry {
            n: Vec3::Z,
            v,
            eta_v: eta,
            eta_t: eta,
        };
        let m = Material {
            transmission_lobe: TransmissionLobe::Phong,
            ..Material::dielectric(eta, Attenuation::None)
        };
        let t = shading::light_terms(&m, &g, &sample(-v, Rgb::WHITE));
        // kst·Fst·(T·L)^300 with Fst = 1, T = −V exactly, T·L = |V|² = 1 to an ulp.
        let x = t.specular_transmission;
        assert!(
            x.min_channel() >= 1.0 - 1e-4 && x.max_channel() <= 1.0,
            "{x:?}"
        );
        // Hall's H' lobe has no transmitted highlight at an index-matched interface.
        let m = Material::dielectric(eta, Attenuation::None);
        let t = shading::light_terms(&m, &g, &sample(-v, Rgb::WHITE));
        assert_eq!(t.specular_transmission, Rgb::BLACK);
        // The traced rays: all weight to transmission.
        assert_eq!(shading::reflection_weight(&m, &g), Rgb::BLACK);
        assert_eq!(shading::transmission_weight(&m, &g), Rgb::WHITE);
    }
}

// src/model/optics.rs `refract`: at matched indices NaN in `v` or `n` must give None (`&&` → `||`
// returned `Some(-v)`).
#[test]
fn refract_at_matched_indices_refuses_nan() {
    let v = Vec3::new(0.6, 0.8, 0.0);
    assert_eq!(refract(v, Vec3::Y, 1.5, 1.5), Some(-v));
    assert_eq!(refract(v, Vec3::new(f32::NAN, 1.0, 0.0), 1.5, 1.5), None);
    assert_eq!(
        refract(Vec3::new(0.6, f32::NAN, 0.0), Vec3::Y, 1.5, 1.5),
        None
    );
    assert_eq!(
        refract(v, Vec3::new(0.0, f32::INFINITY, 0.0), 1.5, 1.5),
        None
    );
}

// src/model/optics.rs `transmission_half_vector`: the facet test `h·l > 0 && h·v < 0` is strict
// (fails for `>` → `>=` or `<` → `<=`). Exactly at the edge of the transmitted lobe,
// −L·V = min(η)/max(η), there is no facet; these two light directions (found by search) land
// on it in f32 exactly, with h·l = 0 and h·v = 0 respectively.
#[test]
fn no_transmitted_facet_exactly_at_the_edge_of_the_lobe() {
    use hall::transmission_half_vector;
    let l = Vec3::new(f32::from_bits(0x3f29_53fd), 0.0, -0.75); // 0.66143781, −L·V = 1.5/2
    assert_eq!(transmission_half_vector(Vec3::Z, l, 2.0, 1.5), None);
    let l = Vec3::new(f32::from_bits(0x3f5d_b3d7), 0.0, -0.5); // 0.86602539, −L·V = 1/2
    assert_eq!(transmission_half_vector(Vec3::Z, l, 1.0, 2.0), None);
    // Just inside the lobe there is one.
    let l = Vec3::new(0.6, 0.0, -0.8);
    assert!(transmission_half_vector(Vec3::Z, l, 2.0, 1.5).is_some());
    assert!(transmission_half_vector(Vec3::Z, l, 1.0, 2.0).is_some());
}

// ---------------------------------------------------------------------------------------------
// Fresnel: invalid input and extreme indices

// src/model/fresnel.rs: invalid indices give 1 whatever the cosine, NaN included (with `||` → `&&`
// in the index checks of fresnel_dielectric, f0_from_indices and fresnel_schlick_dielectric one
// bad index gets through, and a NaN cosine or the F0 formula then gives NaN or ∞).
#[test]
fn invalid_indices_give_one_whatever_the_cosine() {
    use hall::fresnel::{f0_from_indices, fresnel_dielectric, fresnel_schlick_dielectric};
    for bad in [0.0, -1.0, f32::NAN, f32::INFINITY] {
        for (a, b) in [(bad, 1.5f32), (1.5, bad), (1.0, bad), (bad, 1.0)] {
            assert_eq!(f0_from_indices(a, b), 1.0, "F0({a}, {b})");
            for c in [f32::NAN, 0.5, 1.0] {
                assert_eq!(
                    fresnel_dielectric(c, a, b),
                    1.0,
                    "dielectric({c}, {a}, {b})"
                );
                assert_eq!(
                    fresnel_schlick_dielectric(c, a, b),
                    1.0,
                    "Schlick({c}, {a}, {b})"
                );
            }
        }
    }
}

// fresnel_schlick_dielectric: `None if c.is_nan()` → `false` turned a NaN cosine from the dense
// side into 1 (NaN in, NaN out, as documented).
#[test]
fn schlick_from_the_dense_side_keeps_nan() {
    use hall::fresnel::fresnel_schlick_dielectric;
    assert!(fresnel_schlick_dielectric(f32::NAN, 1.5, 1.0).is_nan());
    assert!(fresnel_schlick_dielectric(f32::NAN, 1.0, 1.5).is_nan());
}

// fresnel_conductor: the validity check's `&&` → `||` (each of the three), the cosine clamp's
// `>` → `==`, and the |η| > 1e18 shortcut's `||` → `&&`.
#[test]
fn conductor_input_checks_clamp_and_huge_index() {
    // Invalid input gives 1 at every cosine (a negative κ would give a value below 1: at
    // normal incidence ((η−1)² + κ²)/((η+1)² + κ²) = 0.172 for η = 1.5, κ = ±1).
    for c in [1.0, 0.6, 0.2] {
        assert_eq!(fresnel_conductor(c, 1.0, 1.5, -1.0), 1.0, "κ < 0 at {c}");
        assert_eq!(
            fresnel_conductor(c, 1.0, 1.5, f32::NAN),
            1.0,
            "κ NaN at {c}"
        );
        assert_eq!(
            fresnel_conductor(c, 1.0, 1.5, f32::INFINITY),
            1.0,
            "κ ∞ at {c}"
        );
        for bad in [-1.0, 0.0, f32::NAN, f32::INFINITY] {
            assert_eq!(
                fresnel_conductor(c, bad, 1.5, 1.0),
                1.0,
                "η_i = {bad} at {c}"
            );
            assert_eq!(fresnel_conductor(c, 1.0, bad, 1.0), 1.0, "η = {bad} at {c}");
            assert_eq!(
                fresnel_conductor(c, 1.0, bad, 0.0),
                1.0,
                "η = {bad}, κ = 0 at {c}"
            );
        }
    }
    // |cos_i| above 1 (rounding) is clamped to 1: normal incidence, 17/25 for η = 2, κ = 4.
    for c in [1.5, -1.5, 1.0 + f32::EPSILON] {
        let f = fresnel_conductor(c, 1.0, 2.0, 4.0);
        assert!((f - 0.68).abs() < 1e-6, "cos {c}: {f}");
    }
    // A relative index above 1e18 is total reflection, exactly, even at cosines so small that
    // the formula would give 1 − 2e-7 (η·cos = 1e7 at cos 1e-12, η = 1e19).
    assert_eq!(fresnel_conductor(1e-12, 1.0, 1e19, 0.0), 1.0);
    assert_eq!(fresnel_conductor(1e-12, 1.0, 1e19, 1e19), 1.0);
}

#[test]
fn fresnel_conductor_is_total_reflection_not_nan_for_tiny_indices() {
    // Fails for the NaN guard after the complex arithmetic removed. For a tiny relative index
    // (|η + iκ| ≲ 1e-19) away from normal incidence an intermediate overflows to ∞/∞; the limit
    // (documented) is total reflection, and F → 1 as |η + iκ| → 0 at every angle.
    assert_eq!(
        fresnel_conductor(0.7, 1.0, 1.778_279_3e-20, 3.162_277_6e-20),
        1.0
    );
    assert_eq!(fresnel_conductor(0.1, 1.0, 1e-37, 5.623_413_3e-20), 1.0);
    let tiny: Vec<f32> = (0..=92)
        .map(|i| 10f32.powf(-38.0 + 0.25 * i as f32))
        .collect();
    for c in [1.0f32, 0.7, 0.1, 1e-3, 1e-6, 0.0] {
        for &eta in &tiny {
            for &k in std::iter::once(&0.0).chain(&tiny) {
                let f = fresnel_conductor(c, 1.0, eta, k);
                // |η + iκ| ≤ 1.4e-15 here: |r_perp| and |r_par| are 1 to within 1e-14.
                assert!((0.999..=1.0).contains(&f), "F({c}; 1 → {eta} + {k}i) = {f}");
            }
        }
    }
}

#[test]
fn fresnel_conductor_stays_in_unit_interval_for_extreme_finite_indices() {
    let values = [
        1e-30f32,
        1e-6,
        0.05,
        1.0,
        40.0,
        1e6,
        1e12,
        1e20,
        1e30,
        f32::MAX,
    ];
    for eta_i in [1.0f32, 1e-3, 1e3] {
        for eta in values {
            for k in [0.0].into_iter().chain(values) {
                for c in [1.0f32, 0.7, 0.1, 1e-6, 1e-20, 0.0] {
                    let f = fresnel_conductor(c, eta_i, eta, k);
                    assert!(
                        (0.0..=1.0).contains(&f),
                        "F({c}; {eta_i} → {eta} + {k}i) = {f}"
                    );
                    // Documented: a relative index |η + iκ| above 1e18 is 1, the limit.
                    let rel = f64::from(eta).hypot(f64::from(k)) / f64::from(eta_i);
                    if rel > 1.01e18 {
                        assert_eq!(f, 1.0, "F({c}; {eta_i} → {eta} + {k}i)");
                    }
                }
            }
        }
    }
}

// Fresnel::depends_on_angle → `true`: only the constant is independent of the angle.
#[test]
fn only_the_constant_fresnel_is_independent_of_the_angle() {
    assert!(!Fresnel::Constant(Rgb::splat(0.3)).depends_on_angle());
    assert!(!Fresnel::Constant(Rgb::BLACK).depends_on_angle());
    for f in [
        Fresnel::Schlick,
        Fresnel::SchlickF0(Rgb::splat(0.04)),
        Fresnel::Dielectric,
        Fresnel::Conductor {
            eta: Rgb::splat(0.2),
            k: Rgb::splat(3.0),
        },
    ] {
        assert!(f.depends_on_angle(), "{f:?}");
    }
}

// ---------------------------------------------------------------------------------------------
// NaN and infinite input

#[test]
fn nan_and_infinite_inputs_to_the_optics_helpers() {
    let v = at_cos(0.6);
    for x in BAD {
        for bad in [
            Vec3::new(x, 0.0, 0.5),
            Vec3::new(0.0, 0.0, x),
            Vec3::splat(x),
        ] {
            // half_vector: zero for NaN or infinite input (documented).
            assert_eq!(half_vector(bad, v), Vec3::ZERO, "{bad}");
            assert_eq!(half_vector(v, bad), Vec3::ZERO, "{bad}");
            // reflect: NaN in, NaN out; infinity in, no finite vector out.
            assert!(!reflect(bad, Vec3::Z).is_finite(), "{bad}");
            assert!(!reflect(v, bad).is_finite(), "{bad}");
            // refract and H': None (no vector that would poison later arithmetic).
            for (a, b) in [(1.0, 1.5), (1.5, 1.0), (1.5, 1.5)] {
                assert_eq!(refract(bad, Vec3::Z, a, b), None, "v {bad} {a}->{b}");
                assert_eq!(refract(v, bad, a, b), None, "n {bad} {a}->{b}");
                assert_eq!(transmission_half_vector(bad, -v, a, b), None);
                assert_eq!(transmission_half_vector(v, bad, a, b), None);
            }
        }
        // Indices that are not positive and finite: None.
        for (a, b) in [(x, 1.5), (1.0, x)] {
            assert_eq!(refract(v, Vec3::Z, a, b), None);
            assert_eq!(transmission_half_vector(v, -v, a, b), None);
        }
    }
    for bad_index in [0.0, -0.0, -1.5] {
        assert_eq!(refract(v, Vec3::Z, bad_index, 1.5), None);
        assert_eq!(transmission_half_vector(v, -v, 1.0, bad_index), None);
    }
}

#[test]
fn nan_and_infinite_inputs_to_the_fresnel_helpers() {
    for (a, b) in [(1.0f32, 1.5f32), (1.5, 1.0), (1.33, 1.33)] {
        // NaN cosine: NaN (documented for each function), for every physical choice.
        assert!(fresnel_dielectric(f32::NAN, a, b).is_nan());
        assert!(fresnel_schlick(f32::NAN, 0.04).is_nan());
        assert!(
            fresnel_schlick_dielectric(f32::NAN, a, b).is_nan(),
            "{a}->{b}"
        );
        assert!(fresnel_conductor(f32::NAN, a, 2.0, 4.0).is_nan());
        for f in [
            Fresnel::Dielectric,
            Fresnel::Schlick,
            Fresnel::SchlickF0(Rgb::splat(0.5)),
        ] {
            assert!(f.reflectance(f32::NAN, a, b).r.is_nan(), "{f:?}");
            assert!(f.transmittance(f32::NAN, a, b).r.is_nan(), "{f:?}");
        }
        // A constant does not look at the angle.
        let k = Fresnel::Constant(Rgb::splat(0.3));
        assert_eq!(k.reflectance(f32::NAN, a, b), Rgb::splat(0.3));
        // Infinite cosine: |cos| is clamped to 1, normal incidence.
        for c in [f32::INFINITY, f32::NEG_INFINITY] {
            assert_eq!(fresnel_dielectric(c, a, b), fresnel_dielectric(1.0, a, b));
            assert_eq!(fresnel_schlick(c, 0.04), 0.04);
            assert_eq!(
                fresnel_schlick_dielectric(c, a, b),
                fresnel_schlick_dielectric(1.0, a, b)
            );
            assert_eq!(
                fresnel_conductor(c, 1.0, 2.0, 4.0),
                fresnel_conductor(1.0, 1.0, 2.0, 4.0)
            );
        }
    }
    // Indices that are not positive and finite: 1, as under TIR (refract returns None there;
    // the dielectric factors are checked in `invalid_indices_give_one_whatever_the_cosine`).
    for x in [f32::NAN, f32::INFINITY, 0.0, -1.0] {
        assert_eq!(fresnel_conductor(0.5, x, 2.0, 4.0), 1.0);
        assert_eq!(fresnel_conductor(0.5, 1.0, x, 4.0), 1.0);
    }
    for k in [f32::NAN, f32::INFINITY, -1.0] {
        assert_eq!(fresnel_conductor(0.5, 1.0, 2.0, k), 1.0);
    }
    // NaN F0 in Schlick: NaN.
    assert!(fresnel_schlick(0.5, f32::NAN).is_nan());
}

/// A conductor without absorption (κ = 0) is a dielectric: the complex formula with real η is
/// the exact dielectric reflectance, on both sides of the interface (η below 1 reaches total
/// internal reflection, where both give 1) and at every angle, to f32 rounding.
#[test]
fn a_conductor_without_absorption_is_the_dielectric() {
    for eta in [
        0.25f32,
        0.5,
        1.0 / 1.5,
        0.9,
        1.1,
        1.33,
        1.5,
        2.42,
        4.0,
        20.0,
    ] {
        for i in 0..=1000 {
            let c = i as f32 / 1000.0;
            let want = fresnel_dielectric(c, 1.0, eta);
            let got = fresnel_conductor(c, 1.0, eta, 0.0);
            assert!(
                (got - want).abs() <= 2e-5,
                "η {eta}, cos {c}: conductor {got}, dielectric {want}"
            );
        }
    }
}

/// A relative index whose real part underflows to 0 (η/η_i below the smallest subnormal) is
/// purely imaginary, and a purely imaginary index reflects everything (|r| = 1 for both
/// polarizations): the conductor reflectance is then 1 exactly at every angle, with κ/η_i
/// anywhere from a subnormal to 1e10 (and 0, where it underflows too).
#[test]
fn a_purely_imaginary_relative_index_reflects_everything() {
    for (eta_i, eta, k) in [
        (1e10f32, 1e-38f32, 1.0f32),
        (1e30, 1e-20, 1e-3),
        (1e20, 1e-30, 1e5),
        (4.0, 1e-45, 1e-45),
        (4.0, 1e-45, 1.0),
        (4.0, 1e-45, 1e-44),
        (1e10, 1e-38, 1e-38),
    ] {
        assert_eq!(eta / eta_i, 0.0);
        for i in 0..=1000 {
            let c = i as f32 / 1000.0;
            assert_eq!(
                fresnel_conductor(c, eta_i, eta, k),
                1.0,
                "η_i {eta_i}, η {eta}, κ {k}, cos {c}"
            );
        }
    }
}
