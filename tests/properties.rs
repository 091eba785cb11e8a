//! Physics identities of the model as proptest properties.
//!
//! Every property runs at least 4096 cases over wide ranges. Directions are drawn by their
//! cosine to the normal (uniform, log-uniform down to 1e-7, and the exact values 0 and ±1), on
//! both sides of the surface, so grazing geometry is sampled on purpose rather than by luck.
//! Convention (the crate docs): every direction points away from the surface.
//!
//! Tolerances are stated in units of `EPS` = f32::EPSILON (2⁻²³, two rounding errors).

mod common;
use common::scenes::scene_data_of;
use glam::Vec3;
use hall::fresnel::{f0_from_indices, fresnel_dielectric, fresnel_schlick_dielectric};
use hall::shading::{self, LightTerms, PowerMethod};
use hall::{
    Attenuation, Fresnel, LightSample, Material, Rgb, ShadingGeometry, SpecularLobe,
    TransmissionLobe, half_vector, reflect, refract, transmission_half_vector,
};
use proptest::prelude::*;

const EPS: f32 = f32::EPSILON;
const CASES: u32 = 4096;

fn config() -> ProptestConfig {
    ProptestConfig {
        max_global_rejects: common::cases(ProptestConfig::default().max_global_rejects),
        max_local_rejects: common::cases(ProptestConfig::default().max_local_rejects),
        ..ProptestConfig::with_cases(common::cases(CASES))
    }
}

// ---------------------------------------------------------------------------------------------
// Strategies

/// A cosine in [−1, 1]: uniform, log-uniform in magnitude down to 1e-7 (grazing) with either
/// sign, near ±1 (normal incidence), and the exact values 0, ±1.
fn cosine() -> impl Strategy<Value = f32> {
    prop_oneof![
        4 => -1.0f32..=1.0,
        3 => (-7.0f32..0.0, any::<bool>()).prop_map(|(e, neg)| {
            let c = 10f32.powf(e);
            if neg { -c } else { c }
        }),
        1 => (-7.0f32..-1.0, any::<bool>()).prop_map(|(e, neg)| {
            let c = 1.0 - 10f32.powf(e);
            if neg { -c } else { c }
        }),
        1 => prop_oneof![Just(0.0f32), Just(1.0f32), Just(-1.0f32)],
    ]
}

/// A positive cosine in (0, 1], same emphasis on grazing.
fn positive_cosine() -> impl Strategy<Value = f32> {
    cosine()
        .prop_map(|c| c.abs())
        .prop_filter("non-zero", |c| *c > 0.0)
}

/// A unit vector, uniform on the sphere.
fn unit() -> impl Strategy<Value = Vec3> {
    (-1.0f32..=1.0, 0.0f32..core::f32::consts::TAU).prop_map(|(z, phi)| {
        let s = ((1.0 - z) * (1.0 + z)).max(0.0).sqrt();
        Vec3::new(s * phi.cos(), s * phi.sin(), z).normalize()
    })
}

/// A unit normal: often exactly +Z (so that N·V is exactly the sampled cosine), otherwise
/// random.
fn normal() -> impl Strategy<Value = Vec3> {
    prop_oneof![1 => Just(Vec3::Z), 3 => unit()]
}

/// The direction with cosine `c` to `n` at azimuth `phi`.
fn around(n: Vec3, c: f32, phi: f32) -> Vec3 {
    let s = ((1.0 - c) * (1.0 + c)).max(0.0).sqrt();
    let (t, b) = n.any_orthonormal_pair();
    c * n + s * (phi.cos() * t + phi.sin() * b)
}

/// A normal and a direction at a sampled cosine to it (either side).
fn normal_and_dir() -> impl Strategy<Value = (Vec3, Vec3)> {
    (normal(), cosine(), 0.0f32..core::f32::consts::TAU)
        .prop_map(|(n, c, phi)| (n, around(n, c, phi)))
}

/// A refractive index: the crate's index table and a continuous range, including 1 exactly.
fn eta() -> impl Strategy<Value = f32> {
    prop_oneof![
        3 => 1.0f32..3.0,
        1 => prop_oneof![
            Just(1.0f32),
            Just(hall::ior::AIR),
            Just(hall::ior::WATER),
            Just(hall::ior::GLASS),
            Just(hall::ior::DIAMOND),
        ],
    ]
}

/// A refractive index over the range validation accepts for a ratio: [`eta`], or log-uniform
/// in [10^−2.99, 10^2.99], so that η_i/η_t reaches 0.95e6 either way (`MAX_INDEX_RATIO` is
/// 1e6).
fn wide_eta() -> impl Strategy<Value = f32> {
    prop_oneof![
        2 => eta(),
        1 => (-2.99f32..2.99).prop_map(|e| 10f32.powf(e)),
    ]
}

/// The error scale of a refraction between `a` and `b`: the relative index ρ = max(a/b, b/a),
/// or the larger index where that is bigger and at most 3 (so that for the indices of [`eta`]
/// the scale is the larger index, as the bounds below were first written).
fn refraction_scale(a: f32, b: f32) -> f32 {
    (a / b).max(b / a).max(a.max(b).min(3.0))
}

fn unit_interval() -> impl Strategy<Value = f32> {
    prop_oneof![4 => 0.0f32..=1.0, 1 => Just(0.0f32), 1 => Just(1.0f32)]
}

/// A color with every channel in [0, 1].
fn color01() -> impl Strategy<Value = Rgb> {
    (unit_interval(), unit_interval(), unit_interval()).prop_map(|(r, g, b)| Rgb::new(r, g, b))
}

/// An intensity: channels in [0, 10].
fn intensity() -> impl Strategy<Value = Rgb> {
    (0.0f32..10.0, 0.0f32..10.0, 0.0f32..10.0).prop_map(|(r, g, b)| Rgb::new(r, g, b))
}

/// A specular exponent: 0, moderate, huge (1e6, f32::MAX) and infinite.
fn exponent() -> impl Strategy<Value = f32> {
    prop_oneof![
        1 => Just(0.0f32),
        3 => 0.0f32..10.0,
        3 => 0.0f32..2000.0,
        1 => prop_oneof![Just(1e6f32), Just(f32::MAX), Just(f32::INFINITY)],
    ]
}

/// Every Fresnel choice, with colors in [0, 1] and plausible conductor indices.
fn fresnel_choice() -> impl Strategy<Value = Fresnel> {
    let rgb = |lo: f32, hi: f32| (lo..hi, lo..hi, lo..hi).prop_map(|(r, g, b)| Rgb::new(r, g, b));
    prop_oneof![
        color01().prop_map(Fresnel::Constant),
        Just(Fresnel::Schlick),
        color01().prop_map(Fresnel::SchlickF0),
        Just(Fresnel::Dielectric),
        (rgb(0.05, 5.0), rgb(0.0, 10.0)).prop_map(|(eta, k)| Fresnel::Conductor { eta, k }),
        // Low-loss conductors below index 1 (past their critical angle 1 − sin²θ_t is nearly a
        // negative real, where a naive complex sqrt cancels).
        (rgb(0.05, 1.0), rgb(0.0, 1e-3)).prop_map(|(eta, k)| Fresnel::Conductor { eta, k }),
    ]
}

/// A material with kdr + ksr ≤ 1, kst ≤ 1 and every color ≤ 1: physically bounded.
fn bounded_material() -> impl Strategy<Value = Material> {
    (
        (unit_interval(), unit_interval(), unit_interval()),
        (fresnel_choice(), fresnel_choice(), color01()),
        (exponent(), exponent(), eta()),
        (any::<bool>(), any::<bool>()),
    )
        .prop_map(
            |((kdr, frac, kst), (fsr, fst, fdr), (n, n_t, ior), (phong, phong_t))| Material {
                kdr,
                // kdr + ksr ≤ 1 (up to one rounding of 1 − kdr).
                ksr: (1.0 - kdr) * frac,
                kst,
                fsr,
                fst,
                fdr,
                n,
                n_t,
                ior,
                tr: Attenuation::None,
                tt: Attenuation::None,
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
                dispersion: hall::Dispersion::None,
            },
        )
}

/// A shading geometry with N facing the viewer (built with `ShadingGeometry::facing` from an
/// outward normal and a viewer on either side), and a light direction on either side.
fn geometry_and_light() -> impl Strategy<Value = (ShadingGeometry, Vec3)> {
    (
        normal_and_dir(),
        cosine(),
        0.0f32..core::f32::consts::TAU,
        eta(),
        eta(),
    )
        .prop_map(|((n, v), cl, phi, outside, inside)| {
            let g = ShadingGeometry::facing(v, n, outside, inside);
            (g, around(g.n, cl, phi))
        })
}

fn sample(l: Vec3, intensity: Rgb) -> LightSample {
    LightSample {
        l,
        distance: 1.0,
        intensity,
    }
}

fn channels(c: Rgb) -> [f32; 3] {
    c.to_array()
}

fn assert_rgb_close(a: Rgb, b: Rgb, tol: f32, what: &str) -> Result<(), TestCaseError> {
    for (x, y) in channels(a).into_iter().zip(channels(b)) {
        prop_assert!(
            (x - y).abs() <= tol * (1.0 + x.abs().max(y.abs())),
            "{what}: {a:?} vs {b:?}"
        );
    }
    Ok(())
}

/// |det[a, b, c]|, normalized by the lengths: 0 when the three are coplanar.
fn coplanarity(a: Vec3, b: Vec3, c: Vec3) -> f32 {
    a.dot(b.cross(c)).abs() / (a.length() * b.length() * c.length()).max(f32::MIN_POSITIVE)
}

// ---------------------------------------------------------------------------------------------
// Reflection

proptest! {
    #![proptest_config(config())]

    /// |R| = |V| and R·N = V·N (the same angle to N, on the same side), for V on either side.
    #[test]
    fn reflect_preserves_length_and_angle_to_normal_on_both_sides(
        (n, v) in normal_and_dir(),
        scale in prop_oneof![Just(1.0f32), 1e-3f32..1e3],
    ) {
        let v = v * scale;
        let r = reflect(v, n);
        prop_assert!(r.is_finite());
        // R = 2(N·V)N − V: each component has an error of a few ulps of |V|.
        prop_assert!((r.length() - v.length()).abs() <= 8.0 * EPS * v.length(), "{r} {v}");
        prop_assert!((r.dot(n) - v.dot(n)).abs() <= 8.0 * EPS * v.length(), "{r} {v} {n}");
    }

    /// reflect(reflect(V, N), N) = V.
    #[test]
    fn reflect_is_an_involution((n, v) in normal_and_dir()) {
        let back = reflect(reflect(v, n), n);
        prop_assert!((back - v).length() <= 16.0 * EPS, "{v} -> {back}");
    }

    /// R, N and V are coplanar: det[R, N, V] = 0, and R's tangential part is −V's.
    #[test]
    fn reflected_ray_is_coplanar_with_normal_and_view((n, v) in normal_and_dir()) {
        let r = reflect(v, n);
        prop_assert!(coplanarity(r, n, v) <= 16.0 * EPS, "{r} {n} {v}");
        let tangential = |x: Vec3| x - x.dot(n) * n;
        prop_assert!((tangential(r) + tangential(v)).length() <= 16.0 * EPS);
    }
}

// ---------------------------------------------------------------------------------------------
// Snell transmission

proptest! {
    // TIR rejections in the there-and-back test: counted as rejects, not passes.
    #![proptest_config(ProptestConfig { max_global_rejects: common::cases(CASES).saturating_mul(4), ..config() })]

    /// η_i sin θ_i = η_t sin θ_t; T is unit, on the far side of the surface from V, and in
    /// the plane of N and V with its tangential part along −V's.
    #[test]
    fn refract_obeys_snell_law_and_lands_unit_on_the_far_side(
        (n, v) in normal_and_dir(),
        // Ordinary indices: at large ratios from the dense side the transmitted direction is
        // ill-conditioned in f32 (refract_is_unit_and_obeys_snell_at_extreme_index_ratios
        // covers ratios up to 1e6).
        eta_i in eta(),
        eta_t in eta(),
    ) {
        let cos_v = n.dot(v);
        prop_assume!(cos_v != 0.0); // exactly tangent: no side to leave from
        let Some(t) = refract(v, n, eta_i, eta_t) else {
            // Only total internal reflection may return None: it needs a denser incident side.
            prop_assert!(eta_i > eta_t, "None without TIR: {v} {n} {eta_i} {eta_t}");
            let sin2_t = f64::from(eta_i / eta_t).powi(2) * (1.0 - f64::from(cos_v).powi(2));
            prop_assert!(sin2_t >= 1.0 - 1e-5, "None well inside the critical angle: {sin2_t}");
            return Ok(());
        };
        prop_assert!(t.is_finite());
        let eta_max = eta_i.max(eta_t);
        let scale = refraction_scale(eta_i, eta_t);
        // |T| − 1 grows with ρ until refract renormalizes (|T|² − 1 > 1e-4): then it is 1 within
        // a few ulps, so never more than 5e-5 off.
        let len_tol = (16.0 * EPS * scale).min(5e-5 + 4.0 * EPS);
        prop_assert!((t.length() - 1.0).abs() <= len_tol, "|T| = {}", t.length());
        let sin_i = v.cross(n).length();
        let sin_t = t.cross(n).length();
        prop_assert!(
            (eta_i * sin_i - eta_t * sin_t).abs() <= 32.0 * EPS * eta_max,
            "Snell: {} vs {}", eta_i * sin_i, eta_t * sin_t
        );
        // Far side: T·N has the opposite sign to V·N.
        prop_assert!(t.dot(n) * cos_v.signum() < 0.0, "T {t} on V's side; V·N = {cos_v}");
        prop_assert!(coplanarity(t, n, v) <= 64.0 * EPS * scale);
        let tangential = |x: Vec3| x - x.dot(n) * n;
        // Anti-parallel tangential parts (at normal incidence both are rounding noise of ~ε).
        prop_assert!(tangential(t).dot(tangential(v)) <= 64.0 * EPS * EPS * scale);
    }

    /// At relative indices up to `MAX_INDEX_RATIO` (1e6) either way, T is unit within 5e-5
    /// (refract renormalizes once |T|² is off by 1e-4: the tangential part −η(V − cN) carries
    /// an error of about ε·η, |T| − 1 about 0.1 at η = 1e5 without it) and obeys Snell's law to
    /// the same relative precision into the denser medium. From the denser side T exists only
    /// within sin θ_i < 1/η of the normal: the view is drawn there.
    #[test]
    fn refract_is_unit_and_obeys_snell_at_extreme_index_ratios(
        n in normal(),
        log_ratio in 2.0f32..6.0,
        into_denser in any::<bool>(),
        u in 0.0f32..0.999,
        phi in 0.0f32..core::f32::consts::TAU,
        eta_t in 0.5f32..2.0,
    ) {
        let ratio = 10f32.powf(log_ratio).min(hall::optics::MAX_INDEX_RATIO);
        let (eta_i, sin_i) = if into_denser {
            (eta_t / ratio, u)
        } else {
            (eta_t * ratio, u / ratio)
        };
        let cos_i = (1.0 - f64::from(sin_i).powi(2)).sqrt() as f32;
        let v = around(n, cos_i, phi);
        let t = refract(v, n, eta_i, eta_t);
        let rho = f64::from(eta_i) / f64::from(eta_t);
        let sin_v = f64::from(v.cross(n).length());
        // The documented predicate, from the f32 cosine: near 1 it is quantized (steps of
        // 2^-24), so from the dense side at η ≳ 3e3 only a cosine rounded to 1 transmits.
        let c = f64::from(n.dot(v).abs().min(1.0));
        let sin2_t = rho * rho * (1.0 - c * c);
        prop_assume!((sin2_t - 1.0).abs() > 1e-6, "within rounding of the critical angle");
        prop_assert_eq!(t.is_none(), sin2_t > 1.0, "η {} c {}", rho, c);
        prop_assume!(t.is_some(), "TIR");
        let t = t.unwrap();
        prop_assert!((t.length() - 1.0).abs() <= 5e-5 + 4.0 * EPS, "|T| = {}", t.length());
        prop_assert!(t.dot(n) * n.dot(v).signum() < 0.0, "T on V's side");
        // Snell: sin θt = η sin θi, both sines computed here in f64 from the f32 vectors.
        let (t64, n64) = (t.as_dvec3(), n.as_dvec3());
        let sin_t = t64.cross(n64).length() / t64.length();
        // Into the denser medium only: from the dense side at large η the quantized cosine and
        // the directly computed tangential part disagree, and the renormalized T is as
        // ill-conditioned as MAX_INDEX_RATIO warns.
        if into_denser {
            let tol = 16.0 * f64::from(EPS) + 1e-6 * rho * sin_v;
            prop_assert!(
                (sin_t - rho * sin_v).abs() <= tol,
                "sin θt {sin_t} vs η sin θi {} (tol {tol})", rho * sin_v
            );
        }
    }

    /// TIR exactly past the critical angle and never before it: refract's None agrees with the
    /// exact (f64) predicate sin²θ_t = (η_i/η_t)²(1 − cos²θ_i) ≥ 1 everywhere outside a band of
    /// 8 ulps either side of 1 (the f32 predicate carries about 2 ulps of rounding). Cosines are drawn
    /// to land within ±2000 ulps of the critical one half of the time.
    #[test]
    fn refract_reports_tir_exactly_past_the_critical_angle(
        eta_t in 1.0f32..2.0,
        ratio in 1.0001f32..2.5,
        near in any::<bool>(),
        k in -2000i32..=2000,
        c_uniform in 0.0f32..=1.0,
        phi in 0.0f32..core::f32::consts::TAU,
        back in any::<bool>(),
    ) {
        let eta_i = eta_t * ratio; // light in the denser medium
        let r64 = f64::from(eta_i) / f64::from(eta_t);
        let c = if near {
            // sin²θ_t = 1 + k·ε  ⇒  cos θ_i = sqrt(1 − (1 + kε)/r²).
            let s2 = (1.0 + f64::from(k) * f64::from(EPS)) / (r64 * r64);
            (1.0 - s2).max(0.0).sqrt() as f32
        } else {
            c_uniform
        };
        // n = Z exactly so that refract sees N·V = ±c exactly.
        let s = ((1.0 - c) * (1.0 + c)).max(0.0).sqrt();
        let v = Vec3::new(s * phi.cos(), s * phi.sin(), if back { -c } else { c });
        let sin2_t = r64 * r64 * (1.0 - f64::from(c) * f64::from(c));
        let t = refract(v, Vec3::Z, eta_i, eta_t);
        let band = 8.0 * f64::from(EPS);
        if sin2_t >= 1.0 + band {
            prop_assert!(t.is_none(), "no TIR past the critical angle: c = {c}, sin²t = {sin2_t}");
        } else if sin2_t <= 1.0 - band {
            prop_assert!(t.is_some(), "TIR before the critical angle: c = {c}, sin²t = {sin2_t}");
        }
        // Everywhere, in the band too, Fresnel is 1 exactly when refract says TIR.
        prop_assert_eq!(t.is_none(), fresnel_dielectric(v.z, eta_i, eta_t) == 1.0);
    }

    /// The critical sine sin θ_c = η_t/η_i: TIR a few ulps past it, transmission a few ulps
    /// before it (v built from the sine, as a renderer tilting a ray would).
    #[test]
    fn refract_switches_to_tir_within_a_few_ulps_of_the_critical_sine(
        eta_t in 1.0f32..2.0,
        ratio in 1.05f32..2.5,
        ulps in 8i32..64,
    ) {
        let eta_i = eta_t * ratio;
        let sin_c = f64::from(eta_t) / f64::from(eta_i);
        let step = f64::from(ulps) * f64::from(EPS);
        for (sin, tir) in [(sin_c * (1.0 - step), false), (sin_c * (1.0 + step), true)] {
            let v = Vec3::new(sin as f32, 0.0, (1.0 - sin * sin).sqrt() as f32);
            let got = refract(v, Vec3::Z, eta_i, eta_t);
            prop_assert_eq!(got.is_none(), tir, "sin = {} (critical {}), ulps {}", sin, sin_c, ulps);
        }
    }

    /// Transmitting and transmitting back returns V:
    /// refract(refract(V, N, a, b), N, b, a) ≈ V, outside the grazing band
    /// |cos θ_i| < 3e-3 or |cos θ_t| < 3e-3. (Inside it the return trip meets the interface
    /// within cos² ≈ 75 ε of the critical angle, where f32 cannot tell transmission from TIR.)
    /// The second refraction recomputes the normal component from sqrt(1 − sin²), whose
    /// rounding of ~ε is divided by the cosine, so
    ///   |V' − V| ≤ 16 ε · ρ · (1 + 1/|cos θ_i| + 1/|cos θ_t|),   ρ = max(a/b, b/a).
    #[test]
    fn refract_there_and_back_returns_the_view_direction(
        n in normal(),
        // Cosines pushed out of the grazing band (those inside it land just past its edge).
        c in cosine().prop_map(|c| if c.abs() < 3.1e-3 { (3.1e-3 + c.abs()).copysign(c) } else { c }),
        phi in 0.0f32..core::f32::consts::TAU,
        a in eta(),
        b in eta(),
    ) {
        let v = around(n, c, phi);
        let cos_i = n.dot(v).abs();
        prop_assume!(cos_i >= 3e-3);
        let t = refract(v, n, a, b);
        prop_assume!(t.is_some(), "TIR: no way there");
        let t = t.unwrap();
        let cos_t = n.dot(t).abs();
        prop_assume!(cos_t >= 3e-3);
        let back = refract(t, n, b, a);
        prop_assert!(back.is_some(), "the reverse path hit TIR: v {v} t {t}");
        let back = back.unwrap();
        let rho = (a / b).max(b / a);
        let tol = 16.0 * EPS * rho * (1.0 + 1.0 / cos_i + 1.0 / cos_t);
        prop_assert!((back - v).length() <= tol, "{v} -> {t} -> {back}: {} > {tol}",
            (back - v).length());
    }
}

// ---------------------------------------------------------------------------------------------
// Half vectors

proptest! {
    // TIR rejections (β < 1) in the H' peak test: counted as rejects, not passes.
    #![proptest_config(ProptestConfig { max_global_rejects: common::cases(CASES).saturating_mul(4), ..config() })]

    /// H makes equal angles with L and V and lies in their plane. Near L = −V the sum L + V is
    /// short and its direction carries an error of about ε/|L + V|, hence the tolerance.
    #[test]
    fn half_vector_bisects_light_and_view_in_their_plane(v in unit(), l in unit()) {
        let h = half_vector(v, l);
        let sum = (v + l).length();
        if h == Vec3::ZERO {
            prop_assert!(sum <= 1e-6, "zero H for a non-degenerate pair: |L+V| = {sum}");
            return Ok(());
        }
        prop_assert!((h.length() - 1.0).abs() <= 4.0 * EPS);
        let tol = 8.0 * EPS * (1.0 + 1.0 / sum);
        prop_assert!((h.dot(l) - h.dot(v)).abs() <= tol, "{} vs {}", h.dot(l), h.dot(v));
        prop_assert!(h.dot(l) >= -tol, "H on the wrong side of L");
        prop_assert!(coplanarity(h, l, v) <= tol);
    }

    /// N·H is symmetric in L and V, exactly (the sum commutes).
    #[test]
    fn n_dot_h_is_symmetric_in_light_and_view(n in unit(), v in unit(), l in unit()) {
        prop_assert_eq!(n.dot(half_vector(v, l)).to_bits(), n.dot(half_vector(l, v)).to_bits());
    }

    /// −N·H' = 1 when L is the refracted view ray (l = refract(v, n, η_v, η_l)), for β = η_l/η_v
    /// above and below 1. H' = normalize(η_v V + η_l L): at the peak the tangential parts cancel
    /// and the sum has length ≥ |η_v − η_l|; a rounding error δ in its tangential part tilts it
    /// by δ/|η_v − η_l|, with δ ≈ 16 ε·η_max·(1 + 1/|cos θ_l|) (the 1/cos from L's own normal
    /// component near grazing). A tilt φ lowers −N·H' by φ²/2, so
    ///   1 − (−N·H') ≤ 4ε + ½·(16 ε η_max (1 + 1/|cos θ_l|) / |η_v − η_l|)².
    #[test]
    fn transmission_half_vector_is_minus_n_on_the_refracted_view_ray(
        n in normal(),
        c in positive_cosine(),
        phi in 0.0f32..core::f32::consts::TAU,
        eta_v in 1.0f32..2.5,
        beta in prop_oneof![1.01f32..2.5, 0.4f32..0.99],
    ) {
        let v = around(n, c, phi).normalize();
        let eta_l = eta_v * beta;
        let l = refract(v, n, eta_v, eta_l);
        prop_assume!(l.is_some(), "TIR: no refracted view ray");
        let l = l.unwrap();
        let cos_v = n.dot(v);
        let cos_l = n.dot(l).abs();
        let h = transmission_half_vector(v, l, eta_v, eta_l);
        if cos_v < 1e-4 || cos_l < 1e-4 {
            // The grazing edge: −L·V → min/max, where H' is allowed to vanish.
            if let Some(h) = h { prop_assert!(h.is_finite()); }
            return Ok(());
        }
        prop_assert!(h.is_some(), "no H' on the refracted ray: v {v} l {l} β {beta}");
        let h = h.unwrap();
        prop_assert!((h.length() - 1.0).abs() <= 4.0 * EPS);
        prop_assert!(h.dot(l) > 0.0 && h.dot(v) < 0.0, "H' not oriented: {h}");
        let tilt = 16.0 * EPS * eta_v.max(eta_l) * (1.0 + 1.0 / cos_l) / (eta_v - eta_l).abs();
        let tol = 4.0 * EPS + 0.5 * tilt * tilt;
        prop_assert!(1.0 - (-n.dot(h)) <= tol, "−N·H' = {} (tol {tol})", -n.dot(h));
    }
}

// ---------------------------------------------------------------------------------------------
// Lobes and Fresnel

/// A material whose terms are the bare lobes: coefficients 1 and white constant Fresnel.
fn lobe_material(n: f32, n_t: f32, phong: bool, phong_t: bool) -> Material {
    Material {
        ksr: 1.0,
        kst: 1.0,
        kdr: 0.0,
        fsr: Fresnel::Constant(Rgb::WHITE),
        fst: Fresnel::Constant(Rgb::WHITE),
        fdr: Rgb::BLACK,
        n,
        n_t,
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

proptest! {
    #![proptest_config(config())]

    /// Every lobe, both kinds, any exponent (0, moderate, 1e6, f32::MAX, ∞), random geometry:
    /// the lobe lies in [0, 1] and is never NaN. With k = 1, F = 1 and I = 1 the term *is* the
    /// lobe.
    #[test]
    fn every_lobe_lies_in_unit_interval_for_any_exponent_and_geometry(
        (g, l) in geometry_and_light(),
        n in exponent(),
        n_t in exponent(),
        phong in any::<bool>(),
        phong_t in any::<bool>(),
    ) {
        let m = lobe_material(n, n_t, phong, phong_t);
        let t = shading::light_terms(&m, &g, &sample(l, Rgb::WHITE));
        for lobe in [t.specular_reflection, t.specular_transmission] {
            for x in channels(lobe) {
                prop_assert!((0.0..=1.0).contains(&x), "lobe {x} for {g:?} {l}");
            }
        }
        // Reflection only from the viewer's side, transmission only from the far side.
        let n_dot_l = g.n.dot(l);
        if n_dot_l <= 0.0 { prop_assert_eq!(t.specular_reflection, Rgb::BLACK); }
        if n_dot_l >= 0.0 { prop_assert_eq!(t.specular_transmission, Rgb::BLACK); }
    }

    /// All three light terms, for every Fresnel choice and random geometry, are ≥ 0 and finite.
    #[test]
    fn light_terms_are_never_negative_for_any_fresnel_choice(
        (g, l) in geometry_and_light(),
        m in bounded_material(),
        i in intensity(),
    ) {
        let t = shading::light_terms(&m, &g, &sample(l, i));
        for x in [t.specular_reflection, t.specular_transmission, t.diffuse]
            .into_iter()
            .flat_map(channels)
        {
            prop_assert!(x >= 0.0 && x.is_finite(), "term {x}: {t:?} {m:?} {g:?} {l}");
        }
    }

    /// A material with no specular term (neither reflects nor transmits, by a zero coefficient
    /// or a constant black Fresnel factor): the diffuse-only light color is the full light
    /// color, bit for bit, for every power method, light side, intensity (black included) and
    /// geometry, and the Hall shader's lobes have neither a reflection nor a transmission
    /// exactly then; the same lobes for the Phong shader. (The shaders' own fast paths, which
    /// code outside the crate cannot call, are checked against these in src/fast_paths.rs.)
    #[test]
    fn diffuse_light_color_is_the_light_color_of_a_non_specular_material(
        (g, l) in geometry_and_light(),
        m in bounded_material(),
        i in prop_oneof![intensity(), Just(Rgb::BLACK)],
        how in 0..4u8,
    ) {
        use hall::Shader;
        let mut m = m;
        match how {
            0 => { m.ksr = 0.0; m.kst = 0.0; }
            1 => { m.fsr = Fresnel::Constant(Rgb::BLACK); m.fst = Fresnel::Constant(Rgb::BLACK); }
            2 => { m.ksr = 0.0; m.fst = Fresnel::Constant(Rgb::BLACK); }
            _ => {}
        }
        let s = sample(l, i);
        let specular = m.reflects() || m.transmits();
        for p in [PowerMethod::Powf, PowerMethod::Integer, PowerMethod::Schlick] {
            let shader = hall::HallShader::with_power(p);
            prop_assert_eq!(shader.lobes(&m).diffuse_only(), !specular);
            prop_assert_eq!(shader.lobes(&m), hall::shader::Lobes::of(&m));
            if !specular {
                let fast = shading::diffuse_light_color(&m, &g, &s);
                let full = shading::light_color_with(&m, &g, &s, p);
                prop_assert_eq!(fast.to_array().map(f32::to_bits), full.to_array().map(f32::to_bits));
                // And it is the diffuse term alone: the highlights are zero.
                let t = shading::light_terms_with(&m, &g, &s, p);
                prop_assert_eq!(t.specular_reflection + t.specular_transmission, Rgb::BLACK);
                prop_assert_eq!(t.diffuse, fast);
                prop_assert_eq!(shader.light_terms(&m, &g, &s), t);
            }
        }
        // The Phong shader's: no highlight either.
        let phong = hall::PhongShader;
        prop_assert_eq!(phong.lobes(&m).diffuse_only(), !specular);
        if !specular {
            let t = phong.light_terms(&m, &g, &s);
            prop_assert_eq!(t.specular_reflection + t.specular_transmission, Rgb::BLACK);
        }
    }

    /// `light_color_with` is the sum of `light_terms_with`'s terms, `(specular_reflection +
    /// specular_transmission) + diffuse`, bit for bit, though it leaves out a highlight below
    /// half an ulp of the diffuse term: for every power method, light side and geometry, with
    /// sharp and broad highlights on diffuse materials, highlight coefficients up to 4 and
    /// diffuse colors up to 4 (past the Fdr ≤ 1 the shortcut needs), and intensities from 0 to
    /// `f32::MAX` (where the terms saturate).
    #[test]
    fn light_color_is_the_sum_of_the_light_terms_bit_for_bit(
        (g, l) in geometry_and_light(),
        m in bounded_material(),
        n in prop_oneof![exponent(), 50.0f32..5000.0],
        boost in prop_oneof![Just(1.0f32), Just(4.0f32)],
        fdr_boost in prop_oneof![3 => Just(1.0f32), 1 => Just(4.0f32)],
        i in prop_oneof![
            3 => intensity(),
            1 => (0.0f32..1.0).prop_map(|t| Rgb::splat(f32::MAX * t)),
            1 => Just(Rgb::new(0.0, 1.0, 2.0)),
        ],
    ) {
        let bits = |c: Rgb| c.to_array().map(f32::to_bits);
        let mut m = m;
        m.n = n;
        m.ksr *= boost;
        m.kst *= boost;
        m.fdr *= fdr_boost;
        let s = sample(l, i);
        for p in [PowerMethod::Powf, PowerMethod::Integer, PowerMethod::Schlick] {
            let t = shading::light_terms_with(&m, &g, &s, p);
            let sum = (t.specular_reflection + t.specular_transmission) + t.diffuse;
            prop_assert_eq!(
                bits(shading::light_color_with(&m, &g, &s, p)),
                bits(sum),
                "{:?}: {:?}", p, t
            );
        }
    }

    /// `light_color_above_with` is `light_color_with`, bit for bit, or `None`, and `None` only
    /// for a light that is below half the floor: a light whose only term is a highlight (on the
    /// far side, or on the viewer's side of a material with no diffuse term), with an exact
    /// power, a positive normal floor, and a color whose largest channel is below half of
    /// `floor` times the light's largest channel (checked in f64). Materials within the physical
    /// bounds and with highlight coefficients four times too large (k·F up to 4), floors from
    /// 1e-37 to 1000 and the degenerate ones (0, negative, NaN, ∞, subnormal, `f32::MAX`).
    #[test]
    fn light_color_above_is_the_light_color_or_below_half_the_floor(
        (g, l) in geometry_and_light(),
        m in bounded_material(),
        no_diffuse in any::<bool>(),
        boost in prop_oneof![Just(1.0f32), Just(4.0f32)],
        i in prop_oneof![4 => intensity(), 1 => Just(Rgb::BLACK)],
        floor in prop_oneof![
            4 => (-37.0f32..3.0).prop_map(|e| 10f32.powf(e)),
            1 => prop_oneof![
                Just(0.0f32),
                Just(-1.0f32),
                Just(f32::NAN),
                Just(f32::INFINITY),
                Just(1e-40f32),
                Just(f32::MAX),
            ],
        ],
    ) {
        let bits = |c: Rgb| c.to_array().map(f32::to_bits);
        let mut m = m;
        if no_diffuse {
            m.kdr = 0.0;
        }
        m.ksr *= boost;
        m.kst *= boost;
        let s = sample(l, i);
        for p in [PowerMethod::Powf, PowerMethod::Integer, PowerMethod::Schlick] {
            let exact = shading::light_color_with(&m, &g, &s, p);
            match shading::light_color_above_with(&m, &g, &s, p, floor) {
                Some(c) => prop_assert_eq!(bits(c), bits(exact), "{:?}", p),
                None => {
                    prop_assert!(p != PowerMethod::Schlick);
                    prop_assert!((f32::MIN_POSITIVE..=f32::MAX).contains(&floor));
                    prop_assert!(g.n.dot(l) < 0.0 || !m.diffuse());
                    let half = 0.5 * f64::from(floor) * f64::from(i.max_channel());
                    prop_assert!(
                        f64::from(exact.max_channel()) < half,
                        "{:?}: {:?} cut at floor {:e}", p, exact, floor
                    );
                }
            }
        }
    }

    /// Every Fresnel choice gives a reflectance and a transmittance in [0, 1] at every cosine
    /// and index pair.
    #[test]
    fn fresnel_choices_lie_in_unit_interval(
        f in fresnel_choice(),
        c in cosine(),
        eta_i in wide_eta(),
        eta_t in wide_eta(),
    ) {
        for x in channels(f.reflectance(c, eta_i, eta_t))
            .into_iter()
            .chain(channels(f.transmittance(c, eta_i, eta_t)))
        {
            prop_assert!((0.0..=1.0).contains(&x), "{f:?} at {c}, {eta_i}→{eta_t}: {x}");
        }
    }

    /// Exact dielectric: R + T = 1 at every angle, on both sides, under TIR too.
    #[test]
    fn dielectric_reflectance_plus_transmittance_is_one(
        c in cosine(),
        eta_i in wide_eta(),
        eta_t in wide_eta(),
    ) {
        let f = Fresnel::Dielectric;
        let r = f.reflectance(c, eta_i, eta_t);
        let t = f.transmittance(c, eta_i, eta_t);
        for (r, t) in channels(r).into_iter().zip(channels(t)) {
            prop_assert!((0.0..=1.0).contains(&r));
            prop_assert!((r + t - 1.0).abs() <= EPS, "R {r} + T {t}");
        }
        prop_assert_eq!(r.r, fresnel_dielectric(c, eta_i, eta_t));
    }

    /// Normal incidence: R = ((η1 − η2)/(η1 + η2))², from either side, against f64.
    #[test]
    fn dielectric_normal_incidence_matches_f0_formula(eta_1 in wide_eta(), eta_2 in wide_eta()) {
        let (a, b) = (f64::from(eta_1), f64::from(eta_2));
        let f0 = ((a - b) / (a + b)).powi(2);
        for c in [1.0f32, -1.0] {
            let r = f64::from(fresnel_dielectric(c, eta_1, eta_2));
            prop_assert!((r - f0).abs() <= 8.0 * f64::from(EPS) * f0.max(1e-7), "{r} vs {f0}");
        }
        let from_indices = f64::from(f0_from_indices(eta_1, eta_2));
        prop_assert!((from_indices - f0).abs() <= 8.0 * f64::from(EPS) * f0.max(1e-7));
    }

    /// Schlick equals the exact formula at normal incidence (F0) and at grazing incidence (1;
    /// from the denser side grazing is TIR, 1 for both).
    #[test]
    fn schlick_equals_exact_at_normal_and_grazing_incidence(eta_i in eta(), eta_t in eta()) {
        prop_assume!(eta_i != eta_t);
        for c in [1.0f32, -1.0] {
            let s = fresnel_schlick_dielectric(c, eta_i, eta_t);
            let d = fresnel_dielectric(c, eta_i, eta_t);
            prop_assert!((s - d).abs() <= 8.0 * EPS * d.max(1e-7), "normal: {s} vs {d}");
        }
        for c in [0.0f32, -0.0] {
            prop_assert_eq!(fresnel_schlick_dielectric(c, eta_i, eta_t), 1.0);
            prop_assert_eq!(fresnel_dielectric(c, eta_i, eta_t), 1.0);
            prop_assert_eq!(Fresnel::Schlick.reflectance(c, eta_i, eta_t), Rgb::WHITE);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Energy bounds and bookkeeping

proptest! {
    #![proptest_config(config())]

    /// With kdr + ksr ≤ 1, kst ≤ 1 and every color ≤ 1, one light never gives back more than
    /// its intensity, per channel: each term alone (exactly, as a product of factors ≤ 1) and
    /// their sum (to within the rounding of kdr + ksr ≤ 1, 4 ulps), through light_terms and
    /// through shade_local with that one light.
    #[test]
    fn one_light_never_returns_more_than_its_intensity(
        (g, l) in geometry_and_light(),
        m in bounded_material(),
        i in intensity(),
    ) {
        let s = sample(l, i);
        let lt = shading::light_terms(&m, &g, &s);
        let local = shading::shade_local(&m, &g, &[s], &[], Rgb::BLACK);
        let from_local = LightTerms {
            specular_reflection: local.specular_reflection_lights,
            specular_transmission: local.specular_transmission_lights,
            diffuse: local.diffuse_lights,
        };
        for t in [lt, from_local] {
            let sum = t.specular_reflection + t.specular_transmission + t.diffuse;
            for c in 0..3 {
                let il = channels(i)[c];
                for term in [t.specular_reflection, t.specular_transmission, t.diffuse] {
                    prop_assert!(channels(term)[c] <= il, "{term:?} > {i:?} for {m:?}");
                }
                prop_assert!(channels(sum)[c] <= il * (1.0 + 4.0 * EPS), "{sum:?} > {i:?}");
            }
        }
        prop_assert_eq!(local.ambient, Rgb::BLACK);
    }

    /// The sum functions equal shade_local's three light terms (several lights, any material),
    /// the two from-surfaces terms of shade_local are black, and its ambient is `ambient`.
    #[test]
    fn sums_over_lights_equal_shade_local_terms(
        g_l in proptest::collection::vec(geometry_and_light(), 1..6),
        is in proptest::collection::vec(intensity(), 6),
        m in bounded_material(),
        ia in intensity(),
    ) {
        let g = g_l[0].0;
        let lights: Vec<LightSample> = g_l
            .iter()
            .zip(&is)
            .map(|((g0, l), i)| {
                // Re-express each sampled light in g's frame so that all share one geometry.
                let q = glam::Quat::from_rotation_arc(g0.n, g.n);
                sample((q * *l).normalize(), *i)
            })
            .collect();
        let t = shading::shade_local(&m, &g, &lights, &[], ia);
        let tol = 8.0 * EPS * lights.len() as f32;
        assert_rgb_close(t.specular_reflection_lights,
            shading::specular_reflection_from_lights(&m, &g, &lights), tol, "specular reflection")?;
        assert_rgb_close(t.specular_transmission_lights,
            shading::specular_transmission_from_lights(&m, &g, &lights), tol, "transmission")?;
        assert_rgb_close(t.diffuse_lights,
            shading::diffuse_reflection_from_lights(&m, &g, &lights), tol, "diffuse")?;
        prop_assert_eq!(t.ambient, shading::ambient(&m, ia));
        prop_assert_eq!(t.specular_reflection_surfaces, Rgb::BLACK);
        prop_assert_eq!(t.specular_transmission_surfaces, Rgb::BLACK);
        // And the per-light kernel summed by hand gives the same.
        let by_hand: Rgb = lights.iter().map(|s| shading::light_terms(&m, &g, s).diffuse).sum();
        assert_rgb_close(t.diffuse_lights, by_hand, tol, "kernel sum")?;
    }

    /// Terms::total is the sum of the six terms (here with the from-surfaces terms filled in),
    /// and to_array/from_array round-trip in the order of NAMES.
    #[test]
    fn terms_total_is_the_sum_of_the_six(
        (g, l) in geometry_and_light(),
        m in bounded_material(),
        (i, ia, isr, ist) in (intensity(), intensity(), intensity(), intensity()),
        (dsr, dst) in (0.0f32..100.0, 0.0f32..100.0),
    ) {
        let mut t = shading::shade_local(&m, &g, &[sample(l, i)], &[], ia);
        t.specular_reflection_surfaces = shading::specular_reflection_from_surfaces(&m, &g, isr, dsr);
        t.specular_transmission_surfaces =
            shading::specular_transmission_from_surfaces(&m, &g, ist, dst);
        let a = t.to_array();
        let by_hand = a[0] + a[1] + a[2] + a[3] + a[4] + a[5];
        prop_assert_eq!(t.total(), by_hand);
        prop_assert_eq!(hall::Terms::from_array(a), t);
        prop_assert_eq!(a[3], t.specular_reflection_surfaces);
        prop_assert_eq!(a[5], t.ambient);
        // Each term is non-negative, so the total bounds each of them.
        for x in a {
            for c in 0..3 {
                prop_assert!(channels(x)[c] >= 0.0 && channels(x)[c] <= channels(t.total())[c]);
            }
        }
    }
}

proptest! {
    #![proptest_config(config())]

    /// The tracer's combined `ray_weights` (one refraction, one shared Fresnel evaluation) is
    /// bit for bit the separate `reflection_weight`, `transmission_weight` and `refract`, for
    /// every Fresnel pairing (same physical choice on both sides, or different ones), grazing
    /// views and both sides of the surface.
    #[test]
    fn combined_ray_weights_equal_the_separate_functions(
        m in bounded_material(),
        same in any::<bool>(),
        (g, _l) in geometry_and_light(),
    ) {
        let m = if same { Material { fst: m.fsr, ..m } } else { m };
        let w = shading::ray_weights(&m, &g);
        let bits = |c: Rgb| channels(c).map(f32::to_bits);
        prop_assert_eq!(bits(w.reflection), bits(shading::reflection_weight(&m, &g)));
        prop_assert_eq!(bits(w.transmission), bits(shading::transmission_weight(&m, &g)));
        let t = if w.transmission.is_black() { None } else { hall::refract(g.v, g.n, g.eta_v, g.eta_t) };
        prop_assert_eq!(w.refracted, t);
    }
}

/// Our proptest build must not panic in its own float-range sampler (Cargo.toml's
/// `[profile.dev.package.proptest]` turns proptest's debug assertions off). proptest 1.12
/// samples `a..b` with |a| < |b| downward from `b` on a grid of ulp(b); when `a` is off that
/// grid the last cell reaches below `a`, the draw is clamped to `a` as designed, and a debug
/// assertion with the wrong sign then panics. In 0.01..0.5 that is one draw in about 10^7 (it
/// failed CI once, in `terms_total_is_the_sum_of_the_six`); this range is three grid cells
/// wide, so the clamp comes about once in six draws.
#[test]
fn float_ranges_off_the_sampler_grid_do_not_panic() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
    let high = 1.0f32 + 2.0 * EPS; // grid step ulp(high) = 2^-23
    let low = 1.0f32 - EPS / 2.0; // an odd multiple of 2^-24: off the grid
    let mut runner = TestRunner::new_with_rng(
        Config::default(),
        TestRng::deterministic_rng(RngAlgorithm::ChaCha),
    );
    let mut clamped = 0;
    for _ in 0..1000 {
        let v = (low..high).new_tree(&mut runner).unwrap().current();
        assert!((low..high).contains(&v), "{v} outside {low}..{high}");
        clamped += usize::from(v == low);
    }
    // The clamp path, the one that used to panic, was taken.
    assert!(clamped > 0);
}

/// Where `light_color_above_with` cuts: the tail of a sharp highlight, and not its core, not a
/// tail that is exactly 0 (that is a black light, not a cut), and not a light that also has a
/// diffuse term, with Schlick's power or a zero floor. A mirror-like material (kdr 0, ksr 1,
/// constant Fsr 0.9, n = 3000) seen along its normal, with the light placed so that
/// N·H = 1 − d/n, at floor 2⁻²⁴ (the bound's cut starts at d = 25 ln 2 ≈ 17.3); and a glass
/// seen from outside, with lights swept across the far side.
#[test]
fn light_color_above_cuts_a_sharp_highlights_tail_only() {
    let floor = hall::settings::DEFAULT_LIGHT_EPSILON;
    let mirror = Material {
        kdr: 0.0,
        ksr: 1.0,
        kst: 0.0,
        fsr: Fresnel::Constant(Rgb::splat(0.9)),
        n: 3000.0,
        specular_lobe: SpecularLobe::HalfVector,
        ..Material::default()
    };
    let g = ShadingGeometry::facing(Vec3::Z, Vec3::Z, 1.0, 1.5);
    // The light at twice the half vector's angle from N = V.
    let light = |d: f32| {
        let half = (1.0 - d / 3000.0).acos();
        sample(
            Vec3::new((2.0 * half).sin(), 0.0, (2.0 * half).cos()),
            Rgb::splat(2.0),
        )
    };
    let above = |m: &Material, d: f32, p: PowerMethod, floor: f32| {
        shading::light_color_above_with(m, &g, &light(d), p, floor)
    };
    for p in [PowerMethod::Powf, PowerMethod::Integer] {
        // The core of the highlight is shaded, the tail beyond e^-17 cut, up to where powf gives 0.
        assert!(above(&mirror, 10.0, p, floor).is_some_and(|c| !c.is_black()));
        for d in [20.0, 30.0, 60.0, 105.0] {
            assert_eq!(above(&mirror, d, p, floor), None, "{p:?}, d = {d}");
        }
        assert_eq!(above(&mirror, 115.0, p, floor), Some(Rgb::BLACK));
        // A floor that is no floor cuts nothing.
        for f in [0.0, -1.0, f32::NAN, f32::INFINITY, 1e-40] {
            let exact = shading::light_color_with(&mirror, &g, &light(30.0), p);
            assert_eq!(above(&mirror, 30.0, p, f), Some(exact), "{p:?}, floor {f}");
        }
        // With a diffuse term the light's color is not the highlight alone.
        let plastic = Material {
            kdr: 0.5,
            fdr: Rgb::WHITE,
            ..mirror
        };
        assert!(above(&plastic, 30.0, p, floor).is_some());
    }
    assert!(above(&mirror, 30.0, PowerMethod::Schlick, floor).is_some());

    // Glass from outside, lights on the far side: the transmitted lobe's tails are cut, each
    // cut light below half the floor.
    let glass = Material::glass();
    let g = ShadingGeometry::facing(Vec3::new(0.3, 0.0, 1.0).normalize(), Vec3::Z, 1.0, 1.5);
    let (mut cut, mut lit) = (0, 0);
    for k in 0..2000 {
        // Across the far side's half circle in the plane of V and N.
        let a = (k as f32 / 2000.0 - 0.5) * std::f32::consts::PI;
        let l = Vec3::new(a.sin(), 0.0, -a.cos());
        let s = sample(l.normalize(), Rgb::splat(3.0));
        let exact = shading::light_color_with(&glass, &g, &s, PowerMethod::Powf);
        if shading::light_color_above_with(&glass, &g, &s, PowerMethod::Powf, floor).is_none() {
            cut += 1;
            assert!(f64::from(exact.max_channel()) < 0.5 * f64::from(floor) * 3.0);
        } else if !exact.is_black() {
            lit += 1;
        }
    }
    // Both the tails (cut) and the core (shaded) of the transmitted highlight were met.
    assert!(cut > 0 && lit > 0, "{cut} cut, {lit} lit");
}

/// The diffuse-plus-highlight shortcut of `light_color_with` at its edge: a plastic seen along
/// its normal, the light swept so that n·(1 − N·H) runs finely across the range where the
/// highlight's tail falls below the diffuse term's resolution, at 64 intensities whose diffuse
/// channels take mantissas across their whole range (half an ulp is 2⁻²⁵ to 2⁻²⁴ of the
/// value). The material is the bound's worst case, where it has least to spare: ksr·Fsr just
/// below 1, kdr·N·L·Fdr just above 1/2, and a lobe so narrow (n = 10⁶) that x^n is e^(−n(1−x))
/// to within 0.1 %. The color is the sum of the terms bit for bit throughout, and the shortcut
/// was taken (the highlight was not zero where the color equals the diffuse term alone). A
/// bound 8 times looser than the shortcut's (2⁻²³ for its 2⁻²⁶) fails this test.
#[test]
fn light_color_leaves_out_only_highlights_below_the_diffuse_terms_resolution() {
    let plastic = Material {
        kdr: 0.5001,
        ksr: 1.0,
        kst: 0.0,
        fdr: Rgb::WHITE,
        fsr: Fresnel::Constant(Rgb::splat(0.9999)),
        n: 1e6,
        specular_lobe: SpecularLobe::HalfVector,
        ..Material::default()
    };
    let g = ShadingGeometry::facing(Vec3::Z, Vec3::Z, 1.0, 1.5);
    let bits = |c: Rgb| c.to_array().map(f32::to_bits);
    let mut left_out = 0;
    for j in 0..64 {
        let i = 1.0 + j as f32 / 64.0 + 1e-4 * j as f32;
        for k in 0..4_000 {
            let d = 14.0 + 10.0 * k as f32 / 4_000.0;
            let half = (1.0 - d / plastic.n).acos();
            let s = sample(
                Vec3::new((2.0 * half).sin(), 0.0, (2.0 * half).cos()),
                Rgb::splat(i),
            );
            for p in [PowerMethod::Powf, PowerMethod::Integer] {
                let t = shading::light_terms_with(&plastic, &g, &s, p);
                let sum = (t.specular_reflection + t.specular_transmission) + t.diffuse;
                let c = shading::light_color_with(&plastic, &g, &s, p);
                assert_eq!(bits(c), bits(sum), "I {i}, d {d}, {p:?}: {t:?}");
                if !t.specular_reflection.is_black() && bits(c) == bits(Rgb::BLACK + t.diffuse) {
                    left_out += 1;
                }
            }
        }
    }
    assert!(left_out > 0);

    // A diffuse color above 1 (valid: Fdr is any non-negative color) at an intensity where
    // I·Fdr overflows and saturates: the shortcut stays off, and the color is still the sum.
    let bright = Material {
        fdr: Rgb::splat(100.0),
        ..plastic
    };
    for k in 0..4_000 {
        let d = 14.0 + 10.0 * k as f32 / 4_000.0;
        let half = (1.0 - d / bright.n).acos();
        let s = sample(
            Vec3::new((2.0 * half).sin(), 0.0, (2.0 * half).cos()),
            Rgb::splat(f32::MAX / 2.0),
        );
        let t = shading::light_terms_with(&bright, &g, &s, PowerMethod::Powf);
        let sum = (t.specular_reflection + t.specular_transmission) + t.diffuse;
        let c = shading::light_color_with(&bright, &g, &s, PowerMethod::Powf);
        assert_eq!(bits(c), bits(sum), "Fdr 100, d {d}: {t:?}");
    }
}

/// The light cut's bound at its edge, where it has least to spare: k·F̂ just below a power of
/// two, the floor a power of two, and a lobe so narrow (n = 10⁶) that x^n is e^(−n(1−x)) to
/// within 0.1 %. The light is swept finely across the cut's threshold n·(1 − x) =
/// ln 2 · (e(k·F̂) + 2 − e(floor)), for a constant Fsr whose largest channel is below 1 (the
/// others smaller) and one near 4 (a valid material: Fsr is any non-negative color). Below
/// the threshold the light is shaded; beyond it, cut, and each cut light's color is below half
/// the floor times the intensity, as `light_color_above_with` promises.
#[test]
fn light_color_above_keeps_its_factor_two_at_the_edge() {
    let floor = 1.0 / 16_777_216.0; // 2^-24
    let g = ShadingGeometry::facing(Vec3::Z, Vec3::Z, 1.0, 1.5);
    for fsr in [Rgb::new(0.3, 0.999_99, 0.5), Rgb::new(3.999_9, 0.2, 1.0)] {
        let m = Material {
            kdr: 0.0,
            ksr: 1.0,
            kst: 0.0,
            fsr: Fresnel::Constant(fsr),
            n: 1e6,
            specular_lobe: SpecularLobe::HalfVector,
            ..Material::default()
        };
        assert_eq!(m.validate(), Ok(()));
        // e(kF̂) + 2 − e(2⁻²⁴): kF̂ is just below 1 (e = −1) or just below 4 (e = 1).
        let e_kf = if fsr.max_channel() < 1.0 { -1.0 } else { 1.0 };
        let edge = std::f32::consts::LN_2 * (e_kf + 2.0 + 24.0);
        let (mut cut, mut lit) = (0, 0);
        for k in 0..4_000 {
            let d = edge - 1.0 + 2.0 * k as f32 / 4_000.0;
            let half = (1.0 - d / m.n).acos();
            let s = sample(
                Vec3::new((2.0 * half).sin(), 0.0, (2.0 * half).cos()),
                Rgb::splat(1.5),
            );
            let exact = shading::light_color_with(&m, &g, &s, PowerMethod::Powf);
            match shading::light_color_above_with(&m, &g, &s, PowerMethod::Powf, floor) {
                None => {
                    cut += 1;
                    // Half the floor times max_c(I) = 1.5.
                    let half_floor = 0.5 * f64::from(floor) * 1.5;
                    assert!(
                        f64::from(exact.max_channel()) < half_floor,
                        "Fsr {fsr:?}, d {d}: {exact:?} cut"
                    );
                }
                Some(c) => {
                    assert_eq!(c, exact);
                    lit += 1;
                }
            }
        }
        // The sweep crossed the threshold.
        assert!(cut > 0 && lit > 0, "Fsr {fsr:?}: {cut} cut, {lit} lit");
    }
}

/// Two inputs where both shortcuts must leave the light to shading in full: a diffuse term far
/// below I·q because I·Fdr underflowed before a large kdr scaled it (kdr 2⁸⁰, Fdr 2⁻⁵¹, I 2⁻¹⁰⁰:
/// the diffuse term is 0 while the highlight is not), and a light cut whose level
/// floor·max_c(I) is subnormal (an intensity of 2⁻¹⁴⁹ at floor 1, 2⁻¹²⁶ at 2⁻²⁰), where one
/// rounding can double a value.
#[test]
fn light_color_shortcuts_stay_off_where_roundings_are_not_relative() {
    let bits = |c: Rgb| c.to_array().map(f32::to_bits);
    let g = ShadingGeometry::facing(Vec3::Z, Vec3::Z, 1.0, 1.5);
    let huge = Material {
        kdr: 2f32.powi(80),
        fdr: Rgb::splat(2f32.powi(-51)),
        ksr: 1.0,
        kst: 0.0,
        fsr: Fresnel::Constant(Rgb::WHITE),
        n: 10.0,
        specular_lobe: SpecularLobe::HalfVector,
        ..Material::default()
    };
    assert_eq!(huge.validate(), Ok(()));
    let s = sample(Vec3::Z, Rgb::splat(2f32.powi(-100)));
    for p in [PowerMethod::Powf, PowerMethod::Integer] {
        let t = shading::light_terms_with(&huge, &g, &s, p);
        assert!(!t.specular_reflection.is_black());
        let sum = (t.specular_reflection + t.specular_transmission) + t.diffuse;
        assert_eq!(bits(shading::light_color_with(&huge, &g, &s, p)), bits(sum));
    }
    let tiny = |ksr: f32, f: f32, n: f32| Material {
        kdr: 0.0,
        ksr,
        kst: 0.0,
        fsr: Fresnel::Constant(Rgb::splat(f)),
        n,
        specular_lobe: SpecularLobe::HalfVector,
        ..Material::default()
    };
    for (m, angle, i, floor) in [
        (tiny(3.9, 0.51, 10.0), 1.066f32, f32::from_bits(1), 1.0f32),
        (
            tiny(2.0 - f32::EPSILON, 1.0, 1e6),
            0.011_043_4,
            f32::MIN_POSITIVE,
            2f32.powi(-20),
        ),
    ] {
        let s = sample(Vec3::new(angle.sin(), 0.0, angle.cos()), Rgb::splat(i));
        for p in [PowerMethod::Powf, PowerMethod::Integer] {
            let exact = shading::light_color_with(&m, &g, &s, p);
            assert_eq!(
                shading::light_color_above_with(&m, &g, &s, p, floor),
                Some(exact),
                "I {i:e}, floor {floor:e}"
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The ray budget over random scenes

/// A scene's material: matte, plastic, mirror, glass (dispersive or not), or a "split" glass
/// that reflects, transmits and diffuses a part each (index-matched, no total internal
/// reflection: the trees that grow fastest).
fn tree_material() -> impl Strategy<Value = hall::Material> {
    use hall::{Dispersion, Material};
    prop_oneof![
        color01().prop_map(Material::matte),
        color01().prop_map(Material::plastic),
        Just(Material::mirror()),
        Just(Material::glass()),
        Just(Material::glass().with_dispersion(Dispersion::N_BK7)),
        (0.0f32..0.5, 0.0f32..0.5).prop_map(|(kdr, ksr)| Material {
            kdr,
            fdr: Rgb::WHITE,
            ksr,
            kst: 1.0 - ksr,
            fsr: Fresnel::Constant(Rgb::WHITE),
            fst: Fresnel::Constant(Rgb::WHITE),
            ior: hall::ior::AIR,
            tr: Attenuation::None,
            tt: Attenuation::None,
            ..Material::glass()
        }),
    ]
}

/// A random scene: a floor and a ceiling (so trees stay inside), up to 6 spheres, up to 24
/// lights, each shape of one of 3 random materials.
fn tree_scene() -> impl Strategy<Value = hall::shapes::ListScene> {
    use hall::shapes::{ListScene, Plane, Shape, Sphere, Surface};
    use hall::{Light, Lights, Materials};
    let sphere = (
        (-3.0f32..3.0, -0.5f32..3.0, -3.0f32..3.0),
        0.2f32..1.5,
        0u32..3,
    )
        .prop_map(|((x, y, z), radius, m)| {
            Shape::Sphere(Sphere {
                center: Vec3::new(x, y, z),
                radius,
                surface: Surface::Uniform(m),
            })
        });
    let light = ((-5.0f32..5.0, -2.0f32..6.0, -5.0f32..5.0), color01())
        .prop_map(|((x, y, z), c)| Light::point(Vec3::new(x, y, z), c));
    (
        proptest::collection::vec(tree_material(), 3),
        proptest::collection::vec(sphere, 0..=6),
        proptest::collection::vec(light, 0..=24),
        0u32..3,
        0u32..3,
    )
        .prop_map(|(materials, mut shapes, lights, floor, ceiling)| {
            shapes.push(Shape::Plane(Plane::infinite(
                Vec3::new(0.0, -1.0, 0.0),
                Vec3::Y,
                Surface::Uniform(floor),
            )));
            shapes.push(Shape::Plane(Plane::infinite(
                Vec3::new(0.0, 5.0, 0.0),
                -Vec3::Y,
                Surface::Uniform(ceiling),
            )));
            ListScene {
                shapes,
                solids: Vec::new(),
                materials: Materials::new(materials).unwrap(),
                lights: Lights::new(lights).unwrap(),
                ambient: Rgb::splat(0.05),
                sky: hall::shapes::Sky::uniform(Rgb::splat(0.3)),
            }
        })
}

/// A scene whose shadow rays go through the default occlusion, the walk over `intersect`,
/// counting the calls.
struct Walked<'a> {
    scene: &'a hall::shapes::ListScene,
    calls: std::cell::Cell<u64>,
}

impl hall::Scene for Walked<'_> {
    fn intersect(&self, ray: &hall::Ray) -> Option<hall::Hit> {
        self.calls.set(self.calls.get() + 1);
        self.scene.intersect(ray)
    }
    scene_data_of!(scene);
}

proptest! {
    #![proptest_config(config())]

    /// No tree casts more rays than its budget, shadow rays included, over random scenes of
    /// every material kind (dispersive splits too), up to 24 lights, any depth to the cap, ε
    /// and the light ε at 0 or their defaults, and budgets from 1 to 3,000; with the default
    /// occlusion walk the host gets at most one query per non-shadow ray and `MAX_OCCLUDERS`
    /// per shadow ray. The color-only trace agrees bit for bit, and a tree that a budget four
    /// times larger still traces within this one is traced, bit for bit, as that one traces it.
    #[test]
    fn no_tree_casts_more_rays_than_its_budget(
        scene in tree_scene(),
        budget in prop_oneof![1u32..16, 1u32..3000],
        max_depth in 0u32..=32,
        cut in any::<bool>(),
        walk in any::<bool>(),
        dir in unit(),
    ) {
        let settings = |ray_budget| hall::Settings {
            max_depth,
            ray_budget,
            epsilon: if cut { 1.0 / 1024.0 } else { 0.0 },
            light_epsilon: if cut { hall::settings::DEFAULT_LIGHT_EPSILON } else { 0.0 },
            ..hall::Settings::default()
        };
        let tracer = hall::Tracer::new(settings(budget)).unwrap();
        let eye = Vec3::new(0.1, 2.0, 0.2);
        let walked = Walked { scene: &scene, calls: 0.into() };
        let s: &dyn hall::Scene = if walk { &walked } else { &scene };
        let t = tracer.trace(s, eye, dir).unwrap();
        let c = t.counters;
        prop_assert!(c.rays() <= u64::from(budget), "{} rays, budget {}: {:?}", c.rays(), budget, c);
        prop_assert!(t.color.is_finite());
        if walk {
            let shadow = c.shadow;
            let bound = (c.rays() - shadow) + u64::from(hall::scene::MAX_OCCLUDERS) * shadow;
            prop_assert!(walked.calls.get() <= bound, "{} calls, {:?}", walked.calls.get(), c);
        }
        let bits = |c: Rgb| channels(c).map(f32::to_bits);
        let k = tracer.trace_color(s, eye, dir).unwrap();
        prop_assert_eq!((bits(k.color), k.counters), (bits(t.color), c));
        let large = hall::Tracer::new(settings(4 * budget)).unwrap().trace(s, eye, dir).unwrap();
        if large.counters.rays() <= u64::from(budget) {
            prop_assert_eq!((bits(t.color), c), (bits(large.color), large.counters));
        } else {
            prop_assert!(c.cut_by_budget > 0);
        }
    }
}
