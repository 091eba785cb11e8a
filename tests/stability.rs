//! Where methods fail: grazing incidence, the critical angle, cosines rounded past 1, back
//! faces, degenerate vectors, β → 1, extreme exponents, extreme distances and non-finite
//! input. Each test asserts the value the doc comments in `src/` promise, and that no NaN or
//! infinity comes out of finite input.
//!
//! Convention (the crate docs): every direction points away from the surface.

use glam::Vec3;
use hall::fresnel::{
    f0_from_indices, fresnel_conductor, fresnel_dielectric, fresnel_schlick,
    fresnel_schlick_dielectric,
};
use hall::optics::INDEX_MATCH_TOLERANCE;
use hall::shading::{self, ShadingGeometry, specular_power};
use hall::{
    Attenuation, Fresnel, LightSample, Material, Rgb, SpecularLobe, Terms, TransmissionLobe,
    half_vector, reflect, refract, transmission_half_vector,
};

const EPS: f32 = f32::EPSILON;

fn sample(l: Vec3, intensity: Rgb) -> LightSample {
    LightSample {
        l,
        distance: 1.0,
        intensity,
    }
}

/// The unit vector at cosine `c` to +Z in the xz-plane (N·V is exactly `c` for N = Z).
fn at_cos(c: f32) -> Vec3 {
    let s = ((1.0 - c) * (1.0 + c)).max(0.0).sqrt();
    Vec3::new(s, 0.0, c)
}

/// Every preset, plus the same with each lobe switched to Phong's, and a flat-lobe (n = 0)
/// transmissive material.
fn materials() -> Vec<Material> {
    let presets = [
        Material::matte(Rgb::new(0.8, 0.2, 0.1)),
        Material::plastic(Rgb::new(0.1, 0.2, 0.8)),
        Material::mirror(),
        Material::gold(),
        Material::aluminium(),
        Material::glass(),
        Material::water(),
        Material::diamond(),
        Material::phong(0.6, Rgb::WHITE, Rgb::new(1.0, 0.0, 0.0), 20.0),
        Material {
            kdr: 0.3,
            ksr: 0.3,
            fsr: Fresnel::Schlick,
            fst: Fresnel::SchlickF0(Rgb::new(0.2, 0.5, 0.9)),
            n: 0.0,
            n_t: 0.0,
            ..Material::glass()
        },
    ];
    let mut all = presets.to_vec();
    for m in presets {
        all.push(Material {
            specular_lobe: SpecularLobe::Phong,
            transmission_lobe: TransmissionLobe::Phong,
            ..m
        });
    }
    all
}

/// Every term of the equation for one light and the from-surfaces terms with unit inputs.
fn all_terms(m: &Material, g: &ShadingGeometry, l: Vec3) -> Terms {
    let mut t = shading::shade_local(m, g, &[sample(l, Rgb::WHITE)], &[], Rgb::splat(0.1));
    t.specular_reflection_surfaces =
        shading::specular_reflection_from_surfaces(m, g, Rgb::WHITE, 2.0);
    t.specular_transmission_surfaces =
        shading::specular_transmission_from_surfaces(m, g, Rgb::WHITE, 2.0);
    t
}

fn assert_finite_nonnegative(t: &Terms, what: &str) {
    for (name, c) in Terms::NAMES.iter().zip(t.to_array()) {
        assert!(c.is_finite(), "{what}: {name} = {c:?} is not finite");
        assert!(c.min_channel() >= 0.0, "{what}: {name} = {c:?} is negative");
    }
}

// ---------------------------------------------------------------------------------------------
// Grazing incidence

const GRAZING: [f32; 5] = [0.0, 1e-30, f32::MIN_POSITIVE, 1e-7, 1e-6];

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

#[test]
fn all_six_terms_are_finite_and_nonnegative_at_grazing_view_and_light() {
    let ls = [
        at_cos(0.5),
        at_cos(-0.5),
        Vec3::Z,
        -Vec3::Z,
        Vec3::new(-0.6, 0.0, 0.8),
        Vec3::new(-0.6, 0.0, -0.8),
    ];
    for m in materials() {
        for cv in GRAZING {
            let g = ShadingGeometry::facing(at_cos(cv), Vec3::Z, 1.0, m.ior);
            let mut lights = ls.to_vec();
            for cl in GRAZING {
                lights.push(Vec3::new(-1.0, 0.0, cl).normalize());
                lights.push(Vec3::new(-1.0, 0.0, -cl).normalize());
                lights.push(Vec3::new(0.0, 1.0, cl).normalize());
            }
            for l in lights {
                let t = all_terms(&m, &g, l);
                assert_finite_nonnegative(&t, &format!("{m:?} v·n {cv} l {l}"));
            }
            // A light exactly in the tangent plane contributes nothing (documented).
            let lt = shading::light_terms(&m, &g, &sample(Vec3::Y, Rgb::WHITE));
            assert_eq!(lt, shading::LightTerms::default());
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The critical angle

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

#[test]
fn lights_on_the_far_side_give_no_reflection_terms() {
    let v = Vec3::new(0.0, 0.6, 0.8);
    for m in materials() {
        for n_out in [Vec3::Z, -Vec3::Z] {
            let g = ShadingGeometry::facing(v, n_out, 1.0, m.ior);
            for l in [
                -g.n,
                Vec3::new(0.0, -0.6, -0.8),
                Vec3::new(0.8, 0.0, -0.6),
                -v,
            ] {
                let l = if l.dot(g.n) > 0.0 { -l } else { l };
                let t = shading::light_terms(&m, &g, &sample(l, Rgb::WHITE));
                assert_eq!(t.specular_reflection, Rgb::BLACK, "{m:?} {l}");
                assert_eq!(t.diffuse, Rgb::BLACK, "{m:?} {l}");
                if !m.transmits() {
                    assert_eq!(t, shading::LightTerms::default());
                }
                let lights = [sample(l, Rgb::WHITE)];
                assert_eq!(
                    shading::specular_reflection_from_lights(&m, &g, &lights),
                    Rgb::BLACK
                );
                assert_eq!(
                    shading::diffuse_reflection_from_lights(&m, &g, &lights),
                    Rgb::BLACK
                );
            }
            // And lights on the viewer's side give no transmission term.
            let lights = [
                sample(Vec3::new(0.0, -0.6, 0.8), Rgb::WHITE),
                sample(g.n, Rgb::WHITE),
            ];
            let lights = lights.map(|s| LightSample {
                l: if s.l.dot(g.n) < 0.0 { -s.l } else { s.l },
                ..s
            });
            assert_eq!(
                shading::specular_transmission_from_lights(&m, &g, &lights),
                Rgb::BLACK
            );
        }
    }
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
// β → 1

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

// ---------------------------------------------------------------------------------------------
// Exponents 0 and ∞

fn lobe_material(n: f32, phong: bool, phong_t: bool) -> Material {
    Material {
        ksr: 1.0,
        kst: 1.0,
        kdr: 0.0,
        fsr: Fresnel::Constant(Rgb::WHITE),
        fst: Fresnel::Constant(Rgb::WHITE),
        fdr: Rgb::BLACK,
        n,
        n_t: n,
        ior: 1.5,
        specular_lobe: if phong {
            SpecularLobe::Phong
        } else {
            SpecularLobe::HalfVector
        },
        transmission_lobe: if phong_t {
            TransmissionLobe::Phong
        } else {
            TransmissionLobe::HalfVector
        },
        ..Material::default()
    }
}

#[test]
fn exponent_zero_gives_a_flat_lobe_of_one_over_the_lit_hemisphere() {
    let v = at_cos(0.8);
    let g = ShadingGeometry {
        n: Vec3::Z,
        v,
        eta_v: 1.0,
        eta_t: 1.5,
    };
    for phong in [false, true] {
        let m = lobe_material(0.0, phong, phong);
        // Every light on the viewer's side, grazing ones and the one behind the viewer too.
        for cl in [1.0f32, 0.5, 1e-3, 1e-7, f32::MIN_POSITIVE] {
            for l in [
                at_cos(cl),
                Vec3::new(-at_cos(cl).x, 0.0, cl),
                Vec3::new(0.0, 1.0, cl),
            ] {
                let t = shading::light_terms(&m, &g, &sample(l.normalize(), Rgb::WHITE));
                assert_eq!(t.specular_reflection, Rgb::WHITE, "phong {phong}, l {l}");
                assert_eq!(t.specular_transmission, Rgb::BLACK);
            }
        }
        // Lights behind: the Phong-like lobe (T·L)^0 = 1 wherever T exists, the H' lobe 1 where
        // H' exists, 0 where it does not (too far off the refracted ray).
        for l in [
            -Vec3::Z,
            at_cos(-0.9),
            Vec3::new(-0.6, 0.0, -0.8),
            Vec3::new(0.0, 1.0, -1e-3),
        ] {
            let l = l.normalize();
            let t = shading::light_terms(&m, &g, &sample(l, Rgb::WHITE));
            assert_eq!(t.specular_reflection, Rgb::BLACK);
            // H' exists where −L·V > min(η)/max(η) = 1/1.5 (optics::transmission_half_vector's
            // documented condition; these lights are far from its edge: −L·V = 0.8, 0.46, 1,
            // 8e-4).
            let h_prime_exists = -f64::from(l.dot(v)) > 1.0 / 1.5;
            let expected = if phong || h_prime_exists {
                Rgb::WHITE
            } else {
                Rgb::BLACK
            };
            assert_eq!(t.specular_transmission, expected, "phong {phong}, l {l}");
        }
        // A light straight on the refracted ray is lit by both lobes.
        let l = refract(v, Vec3::Z, 1.0, 1.5).unwrap();
        let t = shading::light_terms(&m, &g, &sample(l, Rgb::WHITE));
        assert_eq!(t.specular_transmission, Rgb::WHITE);
    }
    assert_eq!(specular_power(0.0, 0.0), 1.0);
    assert_eq!(specular_power(-0.5, 0.0), 1.0);
}

#[test]
fn huge_exponent_is_zero_off_peak_and_one_at_the_exact_peak() {
    for n in [1e6f32, f32::MAX, f32::INFINITY] {
        for phong in [false, true] {
            let m = lobe_material(n, phong, phong);
            // Exact peaks: V = L = N gives N·H = R·V = 1 exactly; V = N with L = −N gives H' = −N
            // and T = −N exactly.
            let g = ShadingGeometry {
                n: Vec3::Z,
                v: Vec3::Z,
                eta_v: 1.0,
                eta_t: 1.5,
            };
            let t = shading::light_terms(&m, &g, &sample(Vec3::Z, Rgb::WHITE));
            assert_eq!(t.specular_reflection, Rgb::WHITE, "n {n} phong {phong}");
            let t = shading::light_terms(&m, &g, &sample(-Vec3::Z, Rgb::WHITE));
            assert_eq!(t.specular_transmission, Rgb::WHITE, "n {n} phong {phong}");
            // Off the peak by 0.01 rad or more: (cos 0.005)^1e6 = e^-12.5 ≈ 4e-6; by 0.1: 0.
            for (angle, bound) in [(0.01f32, 1e-5f32), (0.1, 0.0), (1.0, 0.0)] {
                let l = Vec3::new(angle.sin(), 0.0, angle.cos());
                let t = shading::light_terms(&m, &g, &sample(l, Rgb::WHITE));
                let x = t.specular_reflection.max_channel();
                assert!(x.is_finite() && (0.0..=bound).contains(&x), "n {n}: {x}");
                let t = shading::light_terms(&m, &g, &sample(-l, Rgb::WHITE));
                let x = t.specular_transmission.max_channel();
                assert!(x.is_finite() && (0.0..=bound).contains(&x), "n {n}: {x}");
            }
        }
    }
    assert_eq!(specular_power(1.0, f32::INFINITY), 1.0);
    assert_eq!(specular_power(0.99999994, f32::INFINITY), 0.0);
    assert_eq!(specular_power(0.5, 1e6), 0.0);
}

#[test]
fn specular_power_keeps_its_documented_limits() {
    // x clamped to [0, 1] first; NaN x is 0.
    assert_eq!(specular_power(2.0, 3.0), 1.0);
    assert_eq!(specular_power(-0.5, 3.0), 0.0);
    assert_eq!(specular_power(f32::NAN, 3.0), 0.0);
    assert_eq!(specular_power(f32::INFINITY, 3.0), 1.0);
    assert_eq!(specular_power(f32::NEG_INFINITY, 3.0), 0.0);
    // Negative or NaN exponents count as 0: a flat lobe.
    assert_eq!(specular_power(0.3, -2.0), 1.0);
    assert_eq!(specular_power(0.3, f32::NAN), 1.0);
    assert_eq!(specular_power(0.0, f32::NEG_INFINITY), 1.0);
    assert_eq!(specular_power(0.25, 0.5), 0.5);
}

// ---------------------------------------------------------------------------------------------
// Attenuation T^D and 1/(1 + aD)

#[test]
fn attenuation_keeps_its_limits_at_zero_and_infinite_distance() {
    let exp = Attenuation::Exponential(Rgb::new(0.0, 0.5, 1.0));
    assert_eq!(exp.eval(0.0), Rgb::WHITE, "T = 0 with D = 0 is 0^0 = 1");
    assert_eq!(exp.eval(-0.0), Rgb::WHITE);
    assert_eq!(
        exp.eval(f32::INFINITY),
        Rgb::new(0.0, 0.0, 1.0),
        "T^∞: 0 for T < 1, 1 for T = 1"
    );
    assert_eq!(exp.eval(1e30), Rgb::new(0.0, 0.0, 1.0));
    assert_eq!(exp.eval(f32::MAX), Rgb::new(0.0, 0.0, 1.0));
    let nearly = Attenuation::Exponential(Rgb::splat(0.999_999_9));
    // 0.9999999 rounds to 1 − 2^-23 in f32: (1 − 2^-23)^1e6 = exp(1e6 ln(1 − 2^-23)) = 0.887622.
    let x = nearly.eval(1e6).r;
    let want = (1e6 * (1.0 - 2f64.powi(-23)).ln()).exp();
    assert!((want - 0.887_622).abs() < 1e-6);
    assert!((f64::from(x) - want).abs() <= 1e-5, "{x} vs {want}");
    assert_eq!(
        nearly.eval(1e38),
        Rgb::BLACK,
        "huge D underflows smoothly to 0"
    );
    // (1e-30)^(1e-30) = exp(−6.9e-29) = 1.
    assert_eq!(
        Attenuation::Exponential(Rgb::splat(1e-30)).eval(1e-30),
        Rgb::WHITE
    );
    // T > 1 is clamped to 1; T < 0 to 0.
    assert_eq!(
        Attenuation::Exponential(Rgb::splat(2.0)).eval(f32::INFINITY),
        Rgb::WHITE
    );
    assert_eq!(
        Attenuation::Exponential(Rgb::splat(-1.0)).eval(1.0),
        Rgb::BLACK
    );
    // Glassner: a = 0 and D = ∞ is 1; a > 0 and D = ∞ is 0; huge D never NaN.
    let gl = Attenuation::Glassner(Rgb::new(0.0, 1.0, 1e30));
    assert_eq!(gl.eval(f32::INFINITY), Rgb::new(1.0, 0.0, 0.0));
    assert_eq!(gl.eval(0.0), Rgb::WHITE);
    let big = gl.eval(f32::MAX);
    assert_eq!(big, Rgb::new(1.0, 1.0 / (1.0 + f32::MAX), 0.0));
    assert_eq!(
        Attenuation::Glassner(Rgb::splat(-3.0)).eval(5.0),
        Rgb::WHITE
    );
    assert_eq!(Attenuation::None.eval(f32::INFINITY), Rgb::WHITE);
    // Negative distance is 0.
    assert_eq!(exp.eval(-5.0), Rgb::WHITE);
    assert_eq!(gl.eval(f32::NEG_INFINITY), Rgb::WHITE);
    // The from-surfaces terms take the limit: an escaped ray (D = ∞) through absorbing glass.
    let m = Material::glass();
    let g = ShadingGeometry::facing(Vec3::Z, Vec3::Z, 1.0, m.ior);
    let st = shading::specular_transmission_from_surfaces(&m, &g, Rgb::WHITE, f32::INFINITY);
    assert_eq!(st, Rgb::BLACK);
    let sr = shading::specular_reflection_from_surfaces(&m, &g, Rgb::WHITE, f32::INFINITY);
    assert!(
        sr.is_finite() && sr.min_channel() > 0.0,
        "tr is None: no attenuation: {sr:?}"
    );
}

// ---------------------------------------------------------------------------------------------
// NaN and infinite input

const BAD: [f32; 3] = [f32::NAN, f32::INFINITY, f32::NEG_INFINITY];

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
    // Indices that are not positive and finite: 1, as under TIR (refract returns None there).
    for x in [f32::NAN, f32::INFINITY, 0.0, -1.0] {
        assert_eq!(fresnel_dielectric(0.5, x, 1.5), 1.0);
        assert_eq!(fresnel_dielectric(0.5, 1.0, x), 1.0);
        assert_eq!(fresnel_schlick_dielectric(0.5, x, 1.5), 1.0);
        assert_eq!(f0_from_indices(x, 1.5), 1.0);
        assert_eq!(fresnel_conductor(0.5, x, 2.0, 4.0), 1.0);
        assert_eq!(fresnel_conductor(0.5, 1.0, x, 4.0), 1.0);
    }
    for k in [f32::NAN, f32::INFINITY, -1.0] {
        assert_eq!(fresnel_conductor(0.5, 1.0, 2.0, k), 1.0);
    }
    // NaN F0 in Schlick: NaN.
    assert!(fresnel_schlick(0.5, f32::NAN).is_nan());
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

#[test]
fn nan_and_infinite_inputs_to_the_shading_terms() {
    let v = at_cos(0.6);
    for m in materials() {
        let g = ShadingGeometry::facing(v, Vec3::Z, 1.0, m.ior);
        for x in BAD {
            // A light direction holding NaN or infinity has N·L = NaN (0·∞ for N = Z): on
            // neither side of the surface, so it contributes nothing.
            for l in [Vec3::new(x, 0.0, 0.5), Vec3::splat(x)] {
                assert!(g.n.dot(l).is_nan());
                let lt = shading::light_terms(&m, &g, &sample(l, Rgb::WHITE));
                assert_eq!(lt, shading::LightTerms::default(), "{m:?} {l}");
                let ls = [sample(l, Rgb::WHITE)];
                assert_eq!(
                    shading::shade_local(&m, &g, &ls, &[], Rgb::BLACK),
                    Terms::default()
                );
            }
            // A NaN intensity comes out NaN where the light reaches (it went in).
            let lt = shading::light_terms(
                &m,
                &g,
                &sample(Vec3::new(0.0, -0.6, 0.8), Rgb::splat(f32::NAN)),
            );
            if m.diffuse() {
                assert!(lt.diffuse.r.is_nan());
            }
            // A black light costs nothing, whatever the geometry.
            let lt = shading::light_terms(&m, &g, &sample(Vec3::splat(x), Rgb::BLACK));
            assert_eq!(lt, shading::LightTerms::default());
        }
        // The from-surfaces terms: a NaN distance through a real attenuation is NaN (documented
        // on Attenuation), an infinite one is the limit; Attenuation::None ignores the distance.
        let g = ShadingGeometry::facing(Vec3::Z, Vec3::Z, 1.0, m.ior);
        let st = shading::specular_transmission_from_surfaces(&m, &g, Rgb::WHITE, f32::NAN);
        if m.transmits() {
            assert_eq!(st.r.is_nan(), !matches!(m.tt, Attenuation::None), "{m:?}");
        } else {
            assert_eq!(st, Rgb::BLACK);
        }
        let sr = shading::specular_reflection_from_surfaces(&m, &g, Rgb::WHITE, f32::NAN);
        if matches!(m.tr, Attenuation::None) {
            assert!(sr.is_finite() && sr.min_channel() >= 0.0, "{m:?}");
        }
        let sr = shading::specular_reflection_from_surfaces(&m, &g, Rgb::WHITE, f32::INFINITY);
        assert!(sr.is_finite() && sr.min_channel() >= 0.0);
        // Ambient: NaN in, NaN out (unless the material has no diffuse part).
        let a = shading::ambient(&m, Rgb::splat(f32::NAN));
        assert_eq!(a.r.is_nan(), m.diffuse(), "{m:?}");
        // Viewer direction holding NaN: the traced-ray weights of an angle-dependent Fresnel
        // are NaN (it went in); no light term turns NaN from a finite light.
        let g = ShadingGeometry {
            v: Vec3::splat(f32::NAN),
            ..g
        };
        let w = shading::reflection_weight(&m, &g);
        if m.reflects() && m.fsr.depends_on_angle() {
            assert!(w.r.is_nan(), "{m:?}: {w:?}");
        }
    }
}
