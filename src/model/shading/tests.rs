use super::power::POWF_ZERO_BEYOND;
use super::*;

#[test]
fn powf_skip_is_bit_for_bit_powf() {
    // Around the skip's threshold n(1 − x) = 110 and far from it, for sharp and broad
    // lobes: the skipped values are exactly what powf returns.
    for n in [
        1.0f32,
        80.0,
        110.0,
        111.0,
        300.0,
        400.0,
        1e3,
        1e4,
        1e6,
        f32::INFINITY,
    ] {
        for i in 0..=20_000 {
            let x = i as f32 / 20_000.0;
            let want = x.powf(n);
            assert_eq!(
                specular_power(x, n).to_bits(),
                want.to_bits(),
                "x {x}, n {n}"
            );
        }
        // Just either side of the threshold.
        let x0 = 1.0 - POWF_ZERO_BEYOND / n;
        let mut x = x0 - 1e-3;
        while x < x0 + 1e-3 {
            if (0.0..=1.0).contains(&x) {
                assert_eq!(specular_power(x, n).to_bits(), x.powf(n).to_bits());
            }
            x = x.next_up().max(x + 1e-7);
        }
    }
}
use approx::assert_relative_eq;

fn geo() -> ShadingGeometry {
    ShadingGeometry {
        n: Vec3::Z,
        v: Vec3::new(0.0, 0.6, 0.8),
        eta_v: 1.0,
        eta_t: 1.5,
    }
}

#[test]
fn sums_agree_with_the_kernel() {
    let m = Material {
        kdr: 0.5,
        ..Material::glass()
    };
    let m = Material {
        fdr: Rgb::new(0.2, 0.4, 0.6),
        ..m
    };
    let g = geo();
    let lights = [
        LightSample {
            l: Vec3::new(0.0, -0.6, 0.8),
            distance: 1.0,
            intensity: Rgb::WHITE,
        },
        LightSample {
            l: refract(g.v, g.n, 1.0, 1.5).unwrap(),
            distance: 1.0,
            intensity: Rgb::new(1.0, 0.5, 0.25),
        },
    ];
    let t = shade_local(&m, &g, &lights, &[], Rgb::splat(0.1));
    let sr = specular_reflection_from_lights(&m, &g, &lights);
    let st = specular_transmission_from_lights(&m, &g, &lights);
    let d = diffuse_reflection_from_lights(&m, &g, &lights);
    for (a, b) in [
        (t.specular_reflection_lights, sr),
        (t.specular_transmission_lights, st),
        (t.diffuse_lights, d),
    ] {
        assert_relative_eq!(a.r, b.r, epsilon = 1e-6);
        assert_relative_eq!(a.g, b.g, epsilon = 1e-6);
        assert_relative_eq!(a.b, b.b, epsilon = 1e-6);
    }
    // Both lights sit at their lobe's peak (lobe = 1), so each term is its Fresnel factor
    // times the light. At cos θi = 0.8 from index 1 into 1.5, sin θt = 0.4 and
    // cos θt = sqrt(0.84); the Fresnel equations give rs = (0.8 − 1.5 cos θt)/(0.8 +
    // 1.5 cos θt), rp = (1.2 − cos θt)/(1.2 + cos θt) and F = (rs² + rp²)/2 =
    // 0.043894736 (the same at cos θt from the other side, by reciprocity).
    const F: f32 = 0.043_894_736;
    // The light on the refracted view ray, red channel 1: (1 − F)·1.
    assert_relative_eq!(st.r, 1.0 - F, epsilon = 1e-6);
    assert_relative_eq!(st.g, (1.0 - F) * 0.5, epsilon = 1e-6);
    // The mirror-direction light (white; the other light is below the surface): F.
    assert_relative_eq!(sr.r, F, epsilon = 1e-6);
    assert_eq!((sr.r, sr.r), (sr.g, sr.b));
}

#[test]
fn zero_coefficients_do_nothing() {
    let m = Material::matte(Rgb::WHITE);
    let g = geo();
    let lights = [LightSample {
        l: Vec3::new(0.0, -0.6, 0.8),
        distance: 1.0,
        intensity: Rgb::WHITE,
    }];
    assert_eq!(specular_reflection_from_lights(&m, &g, &lights), Rgb::BLACK);
    assert_eq!(
        specular_transmission_from_lights(&m, &g, &lights),
        Rgb::BLACK
    );
    assert_eq!(transmission_weight(&m, &g), Rgb::BLACK);
    assert_eq!(reflection_weight(&m, &g), Rgb::BLACK);
}

#[test]
fn tir_moves_the_transmitted_share_to_reflection() {
    // Viewer inside glass past the critical angle.
    let g = ShadingGeometry {
        n: Vec3::Z,
        v: Vec3::new(0.0, 0.8, 0.6),
        eta_v: 1.5,
        eta_t: 1.0,
    };
    let m = Material {
        fsr: crate::Fresnel::Constant(Rgb::splat(0.2)),
        fst: crate::Fresnel::Constant(Rgb::splat(0.8)),
        ..Material::glass()
    };
    assert_eq!(transmission_weight(&m, &g), Rgb::BLACK);
    assert_relative_eq!(reflection_weight(&m, &g).r, 1.0);
    let m = Material::glass();
    assert_eq!(reflection_weight(&m, &g), Rgb::WHITE);
}

#[test]
fn facing_flips_and_swaps_from_inside() {
    let g = ShadingGeometry::facing(Vec3::new(0.0, 0.0, -1.0), Vec3::Z, 1.0, 1.5);
    assert_eq!(g.n, -Vec3::Z);
    assert_eq!((g.eta_v, g.eta_t), (1.5, 1.0));
}

/// The highlight-tail shortcut of the color-only light loop applies exactly where its
/// documented conditions hold: for an ordinary plastic it gives a finite n·(1 − x) (the fast
/// path is taken), and it gives [`f32::INFINITY`] (the highlight is evaluated) as soon as one
/// condition fails: kdr·min(N·L, 1) above 1, a Fdr channel above 1 or black, or a diffuse
/// channel below 2⁻¹⁰⁰. Each refusal is a case where the computed diffuse term need not be
/// I·kdr·min(N·L, 1)·Fdr to within its roundings, so the bound behind the shortcut would not
/// hold.
#[test]
fn the_highlight_tail_shortcut_applies_exactly_where_its_bound_holds() {
    use super::lights::{CUT_LEVEL_MIN, negligible_beyond};
    let plastic = Material::plastic(Rgb::new(0.8, 0.3, 0.1));
    let kf = plastic.ksr;
    let diffuse_of =
        |m: &Material, n_dot_l: f32| Rgb::WHITE.mul_nn(m.fdr).scale_nn(m.kdr * n_dot_l.min(1.0));
    for n_dot_l in [1e-6, 0.1, 0.5, 1.0, 1.5] {
        let d = diffuse_of(&plastic, n_dot_l);
        let beyond = negligible_beyond(&plastic, kf, n_dot_l, d);
        assert!(
            beyond.is_finite() && beyond > 0.0,
            "N·L {n_dot_l}: {beyond}"
        );
    }
    let refused = [
        (
            "kdr·N·L > 1",
            Material {
                kdr: 1.25,
                ..plastic
            },
            1.0,
        ),
        (
            "kdr·N·L just above 1",
            Material {
                kdr: 1.0f32.next_up(),
                ..plastic
            },
            1.0,
        ),
        (
            "Fdr > 1",
            Material {
                fdr: Rgb::new(0.5, 1.0f32.next_up(), 0.5),
                ..plastic
            },
            0.5,
        ),
        (
            "Fdr black in a channel",
            Material {
                fdr: Rgb::new(0.5, 0.0, 0.5),
                ..plastic
            },
            0.5,
        ),
    ];
    for (what, m, n_dot_l) in refused {
        let d = diffuse_of(&m, n_dot_l);
        assert_eq!(
            negligible_beyond(&m, kf, n_dot_l, d),
            f32::INFINITY,
            "{what}"
        );
    }
    // A diffuse channel below 2⁻¹⁰⁰ (a dim light) refuses; at 2⁻¹⁰⁰ it applies.
    let at = Rgb::splat(CUT_LEVEL_MIN);
    assert!(negligible_beyond(&plastic, kf, 0.5, at).is_finite());
    let below = Rgb::new(CUT_LEVEL_MIN, CUT_LEVEL_MIN.next_down(), CUT_LEVEL_MIN);
    assert_eq!(negligible_beyond(&plastic, kf, 0.5, below), f32::INFINITY);
}

/// Shades a light of intensity 1 at distance 1 from each direction of `ls` on `m` at `g`,
/// with the floor 2⁻²⁰, where the lobe's bound is `kf`·e^(−n(1 − x(L))) (`kf` the lobe's k
/// times its largest F, `n` its exponent): the light must be cut wherever that bound is below
/// a tenth of the floor (the cut's own threshold is a quarter of it) and shaded wherever it is
/// the floor or more, and each must happen over a hundred times.
fn assert_cut_exactly_where_the_bound_allows(
    m: &Material,
    g: &ShadingGeometry,
    (kf, n): (f64, f32),
    ls: impl Iterator<Item = Vec3>,
    x: impl Fn(Vec3) -> f32,
) {
    use super::lights::light_terms_or_cut;
    use crate::light::LightSample;
    let floor = 1.0 / 1_048_576.0;
    let (mut cut, mut shaded) = (0, 0);
    for l in ls {
        let light = LightSample {
            l,
            distance: 1.0,
            intensity: Rgb::WHITE,
        };
        let x = x(l);
        let bound = kf * (-f64::from(n) * (1.0 - f64::from(x))).exp();
        let r = light_terms_or_cut(m, g, &light, PowerMethod::Powf, floor, false);
        if bound < f64::from(floor) / 10.0 {
            assert!(r.is_none(), "x {x}: bound {bound:e} not cut");
            cut += 1;
        } else if bound >= f64::from(floor) {
            assert!(r.is_some(), "x {x}: bound {bound:e} cut");
            shaded += 1;
        }
    }
    assert!(cut > 100 && shaded > 100, "{cut} cut, {shaded} shaded");
}

/// A highlight alone (no diffuse part): ksr = 0.5, a constant Fsr of 0.25 (k·F at most 2⁻³)
/// and a sharp half-vector lobe, n = 2000.
fn sharp_highlight() -> Material {
    Material {
        kdr: 0.0,
        ksr: 0.5,
        fsr: Fresnel::Constant(Rgb::splat(0.25)),
        n: 2000.0,
        specular_lobe: SpecularLobe::HalfVector,
        ..Material::mirror()
    }
}

/// The reflected highlight of a material without a diffuse term is cut (the light left
/// unshaded) as soon as its bound allows, and never before: with k·F at most ksr·max F
/// (0.5 · 0.25 = 2⁻³), the bound ksr·max F·e^(−n(1 − N·H)) over lights at angle 2θ from V = N
/// (H at θ from N).
#[test]
fn the_reflected_highlight_is_cut_as_soon_as_its_bound_allows() {
    use crate::optics::half_vector;
    let m = sharp_highlight();
    let g = ShadingGeometry::facing(Vec3::Z, Vec3::Z, 1.0, 1.5);
    let ls = (1..2000).map(|i| {
        let two_theta = i as f32 * 2e-4;
        Vec3::new(two_theta.sin(), 0.0, two_theta.cos())
    });
    let lobe = (f64::from(m.ksr) * 0.25, m.n); // ksr · the constant Fsr
    assert_cut_exactly_where_the_bound_allows(&m, &g, lobe, ls, |l| g.n.dot(half_vector(g.v, l)));
}

/// The transmitted highlight is cut as soon as its bound kst·max F allows, and never before,
/// as the reflected one is (above): the Phong-like lobe t·L^n_t about the refracted direction
/// t, seen straight down through glass (t = −N), for lights below at angle φ from t.
#[test]
fn the_transmitted_highlight_is_cut_as_soon_as_its_bound_allows() {
    let m = Material {
        kdr: 0.0,
        ksr: 0.0,
        kst: 0.5,
        fst: Fresnel::Constant(Rgb::splat(0.25)),
        n_t: 2000.0,
        transmission_lobe: TransmissionLobe::Phong,
        ..Material::glass()
    };
    let g = ShadingGeometry::facing(Vec3::Z, Vec3::Z, 1.0, 1.5);
    let t = crate::optics::refract(g.v, g.n, g.eta_v, g.eta_t).unwrap();
    let ls = (1..2000).map(|i| {
        let phi = i as f32 * 1e-4;
        Vec3::new(phi.sin(), 0.0, -phi.cos())
    });
    let lobe = (f64::from(m.kst) * 0.25, m.n_t); // kst · the constant Fst
    assert_cut_exactly_where_the_bound_allows(&m, &g, lobe, ls, |l| t.dot(l));
}

/// A highlight is cut only where its bound and the light's level are normal floats: with a
/// zero floor, a subnormal weight ksr·max F, or a light so faint that floor·max(I) is below
/// 2⁻¹⁰⁰, the sharp highlight the test above cuts is shaded in every direction.
#[test]
fn nothing_is_cut_without_a_normal_floor_weight_and_level() {
    use super::lights::light_terms_or_cut;
    use crate::light::LightSample;
    let sharp = sharp_highlight();
    let faint = Material {
        ksr: 1e-40,
        ..sharp
    };
    let g = ShadingGeometry::facing(Vec3::Z, Vec3::Z, 1.0, 1.5);
    let floor = 1.0 / 1_048_576.0;
    let light = |l: Vec3, i: f32| LightSample {
        l,
        distance: 1.0,
        intensity: Rgb::splat(i),
    };
    let dim = 1.0 / 2_417_851_639_229_258_349_412_352.0; // 2⁻⁸¹: floor·I = 2⁻¹⁰¹
    let mut cut_when_normal = 0;
    for i in 1..2000 {
        let two_theta = i as f32 * 2e-4;
        let l = Vec3::new(two_theta.sin(), 0.0, two_theta.cos());
        let terms = |m: &Material, floor: f32, i: f32| {
            light_terms_or_cut(m, &g, &light(l, i), PowerMethod::Powf, floor, false)
        };
        if terms(&sharp, floor, 1.0).is_none() {
            cut_when_normal += 1;
        }
        assert!(
            terms(&sharp, 0.0, 1.0).is_some(),
            "2θ {two_theta}: zero floor"
        );
        assert!(
            terms(&faint, floor, 1.0).is_some(),
            "2θ {two_theta}: subnormal weight"
        );
        assert!(
            terms(&sharp, floor, dim).is_some(),
            "2θ {two_theta}: level below 2⁻¹⁰⁰"
        );
    }
    assert!(cut_when_normal > 100, "{cut_when_normal} cut");
}

/// A light exactly in the tangent plane (N·L = 0) lies on neither side: it gives no diffuse,
/// reflected or transmitted term, even where the lobes are bright just above and below it
/// (constant Fresnel terms, which do not vanish at grazing as a dielectric's do). The viewer is
/// inside glass, the light grazing the air side along +x: the Phong-like lobe about the
/// refracted ray is bright at 40° from N (inside the critical angle), the lobe about H' at 60°
/// (where a facet can refract grazing light into V: −L·V > 1/1.5).
#[test]
fn a_light_in_the_tangent_plane_lights_neither_side() {
    use super::lights::light_terms_or_cut;
    use crate::light::LightSample;
    let light = LightSample {
        l: Vec3::X,
        distance: 1.0,
        intensity: Rgb::WHITE,
    };
    let below = LightSample {
        l: Vec3::new(1.0, 0.0, -1e-3).normalize(),
        ..light
    };
    let above = LightSample {
        l: Vec3::new(1.0, 0.0, 1e-3).normalize(),
        ..light
    };
    for (lobe, degrees) in [
        (TransmissionLobe::Phong, 40f32),
        (TransmissionLobe::HalfVector, 60.0),
    ] {
        let a = degrees.to_radians();
        let g = ShadingGeometry::facing(Vec3::new(-a.sin(), 0.0, a.cos()), Vec3::Z, 1.5, 1.0);
        let m = Material {
            kdr: 0.5,
            fsr: Fresnel::Constant(Rgb::splat(0.5)),
            fst: Fresnel::Constant(Rgb::splat(0.5)),
            n: 1.0,
            n_t: 1.0,
            transmission_lobe: lobe,
            ..Material::glass()
        };
        let terms = |l| light_terms_or_cut(&m, &g, l, PowerMethod::Powf, 0.0, false).unwrap();
        assert_eq!(terms(&light), LightTerms::default(), "{lobe:?}");
        let b = terms(&below);
        assert!(
            b.specular_transmission.max_channel() > 1e-2,
            "{lobe:?}: {b:?}"
        );
        // The paper's separate terms, as the combined one.
        let transmitted = |l| specular_transmission_from_lights(&m, &g, &[l]);
        assert!(transmitted(light).is_black(), "{lobe:?}");
        assert!(transmitted(below).max_channel() > 1e-2, "{lobe:?}");
        let reflected = |l| specular_reflection_from_lights(&m, &g, &[l]);
        assert!(reflected(light).is_black(), "{lobe:?}");
        assert!(reflected(above).max_channel() > 1e-2, "{lobe:?}");
    }
}

/// `power_or` leaves a lobe out exactly where n·(1 − x) is above `beyond` and at most 110
/// (beyond 110 x^n is certainly 0 and the power says so itself): not at `beyond` itself, and
/// at 110 itself. x = 1/2 makes n·(1 − x) = n/2 exact.
#[test]
fn a_lobe_is_left_out_above_its_beyond_and_up_to_110() {
    use super::power::power_or;
    const OUT: f32 = -1.0;
    let beyond = 10.0 * std::f32::consts::LN_2;
    for method in [PowerMethod::Powf, PowerMethod::Integer] {
        let at = power_or(0.5, 2.0 * beyond, method, beyond, OUT);
        assert_eq!(
            at,
            specular_power_with(0.5, 2.0 * beyond, method),
            "{method:?}"
        );
        assert_eq!(
            power_or(0.5, 2.0 * beyond.next_up(), method, beyond, OUT),
            OUT
        );
        assert_eq!(power_or(0.5, 220.0, method, beyond, OUT), OUT, "{method:?}");
        let past = power_or(0.5, 220f32.next_up(), method, beyond, OUT);
        assert_eq!(past, specular_power_with(0.5, 220f32.next_up(), method));
    }
}
