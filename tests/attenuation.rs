//! Attenuation inside a medium, Hall's T^D and Glassner's 1/(1 + aD): which values are the
//! identity, the limits at D = 0 and D = ∞ (where exp(D ln T) gives NaN), and what the tree
//! does with it along traced rays, shadow rays (the list scene's and the default occlusion
//! walk's) and rays that escape through a medium to the sky.

mod common;
use common::host::clear_ball;
use common::scenes::DefaultWalk;
use hall::shading::{self, ShadingGeometry};
use hall::shapes::{ListScene, Shape, Sky, Sphere, Surface};
use hall::{
    Attenuation, Light, Lights, Material, Materials, Offset, Ray, Rgb, Scene, Settings, Tracer,
    Vec3,
};

// ---------------------------------------------------------------------------------------------
// T^D and 1/(1 + aD): the identity and the limits

#[test]
fn is_none_holds_for_the_identity_attenuations_only() {
    // Fails for is_none forced true, and for the Exponential (== WHITE) or Glassner (== BLACK)
    // comparison inverted.
    assert!(Attenuation::None.is_none());
    assert!(Attenuation::Exponential(Rgb::WHITE).is_none());
    assert!(
        Attenuation::Exponential(Rgb::splat(2.0)).is_none(),
        "T clamps to 1"
    );
    assert!(Attenuation::Glassner(Rgb::BLACK).is_none());
    assert!(
        Attenuation::Glassner(Rgb::splat(-1.0)).is_none(),
        "a clamps to 0"
    );
    assert!(!Attenuation::Exponential(Rgb::splat(0.5)).is_none());
    assert!(!Attenuation::Exponential(Rgb::new(1.0, 1.0, 0.99)).is_none());
    assert!(!Attenuation::Glassner(Rgb::splat(1.0)).is_none());
    assert!(!Attenuation::Glassner(Rgb::new(0.0, 0.0, 1e-3)).is_none());
}

#[test]
fn attenuation_is_its_limit_at_0_to_the_0_and_infinite_distance_where_exp_ln_is_nan() {
    // Naive T^D = exp(D ln T): T = 0, D = 0 is exp(0 · −∞) = NaN; T = 1, D = ∞ is exp(∞ · 0).
    let naive = |t: f32, d: f32| (d * t.ln()).exp();
    assert!(naive(0.0, 0.0).is_nan());
    assert!(naive(1.0, f32::INFINITY).is_nan());
    let a = Attenuation::Exponential(Rgb::new(0.0, 1.0, 0.5));
    assert_eq!(a.eval(0.0), Rgb::WHITE);
    assert_eq!(a.eval(f32::INFINITY), Rgb::new(0.0, 1.0, 0.0));
    let g = Attenuation::Glassner(Rgb::new(0.0, 1.0, 2.0));
    assert_eq!(g.eval(f32::INFINITY), Rgb::new(1.0, 0.0, 0.0));
}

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
// Along the rays through a medium

/// The attenuations of the tests and what they leave of a 2-unit chord: T^2 for T = 0.5,
/// 1/(1 + a·2) for a = 1.
const CASES: [(Attenuation, f32); 2] = [
    (Attenuation::Exponential(Rgb::splat(0.5)), 0.25),
    (Attenuation::Glassner(Rgb::splat(1.0)), 1.0 / 3.0),
];

#[test]
fn shadow_rays_through_a_medium_are_attenuated_over_the_chord() {
    // With Attenuation::is_none forced true or its comparisons inverted, both occlusion walks
    // would skip T^D (1/(1 + aD)) inside the ball: 1 instead of the value.
    for (tt, expected) in CASES {
        let scene = clear_ball(tt);
        // Through the centre: a chord of 2.
        let ray = Ray {
            t_max: 10.0,
            ..Ray::new(Vec3::new(0.0, 0.0, -5.0), Vec3::Z)
        };
        let list = scene.occlusion(&ray, Offset::Robust).unwrap();
        // The default walk (`hall::scene::occlusion_by_closest_hit`, the one mesh hosts use).
        let walk = DefaultWalk(&scene).occlusion(&ray, Offset::Robust).unwrap();
        for (who, got) in [("list scene", list), ("closest-hit walk", walk)] {
            for x in [got.r, got.g, got.b] {
                assert!(
                    (x - expected).abs() <= 1e-5,
                    "{who}, {tt:?}: {got:?}, expected {expected}"
                );
            }
        }
    }
}

#[test]
fn traced_rays_through_a_medium_are_attenuated_over_the_chord() {
    // Fails for the same faults, which make the tracer's segment attenuation skip the medium.
    let tracer = Tracer::new(Settings::default()).unwrap();
    for (tt, expected) in CASES {
        let scene = clear_ball(tt);
        let r = tracer
            .trace(&scene, Vec3::new(0.0, 0.0, -5.0), Vec3::Z)
            .unwrap();
        assert!(
            (r.color.r - expected).abs() <= 1e-5,
            "{tt:?}: {:?}, expected {expected}",
            r.color
        );
        let r = tracer
            .trace(&DefaultWalk(&scene), Vec3::new(0.0, 0.0, -5.0), Vec3::Z)
            .unwrap();
        assert!(
            (r.color.r - expected).abs() <= 1e-5,
            "{tt:?}: {:?}",
            r.color
        );
    }
}

// src/tree/tracer/ `trace_node`, the miss path: a miss takes the background as it is only when its
// segment is clear (fails for that test replaced by `true`, which only a ray escaping through an
// attenuating medium shows). Hall's T^D
// over an infinite segment is 0 for T < 1 (and Glassner's 1/(1 + aD) too): the sky seen
// through fog, or in a mirror with a tinted coat (Tr, on the reflected segment), is black.
#[test]
fn a_ray_that_escapes_through_an_attenuating_medium_brings_back_no_sky() {
    let sky = Rgb::new(0.2, 0.5, 1.0);
    let empty = ListScene {
        solids: Vec::new(),
        shapes: Vec::new(),
        materials: Materials::new(Vec::<Material>::new()).unwrap(),
        lights: Lights::new(Vec::<Light>::new()).unwrap(),
        ambient: Rgb::BLACK,
        sky: Sky::uniform(sky),
    };
    let (o, d) = (Vec3::ZERO, Vec3::new(0.0, 0.6, 0.8));
    let clear = Tracer::new(Settings::default()).unwrap();
    assert_eq!(clear.trace(&empty, o, d).unwrap().color, sky);
    for fog in [
        Attenuation::Exponential(Rgb::splat(0.9)),
        Attenuation::Glassner(Rgb::splat(0.1)),
    ] {
        let foggy = Tracer::new(Settings {
            outside: hall::Medium {
                attenuation: fog,
                ..hall::Medium::AIR
            },
            ..Settings::default()
        })
        .unwrap();
        let t = foggy.trace(&empty, o, d).unwrap();
        assert_eq!(t.color, Rgb::BLACK, "{fog:?}");
        assert_eq!(t.background, Rgb::BLACK, "{fog:?}");
    }
    // A mirror ball whose coat filters the reflected segment (Tr): the sky it mirrors is
    // black; without the coat it is the sky times Fsr.
    let ball = |tr: Attenuation| ListScene {
        solids: Vec::new(),
        shapes: vec![Shape::Sphere(Sphere {
            center: Vec3::new(0.0, 0.0, 5.0),
            radius: 1.0,
            surface: Surface::Uniform(0),
        })],
        materials: Materials::new(vec![Material {
            tr,
            ..Material::mirror()
        }])
        .unwrap(),
        lights: Lights::new(Vec::<Light>::new()).unwrap(),
        ambient: Rgb::BLACK,
        sky: Sky::uniform(sky),
    };
    let at = Vec3::new(0.1, 0.0, 1.0).normalize();
    let bare = clear
        .trace(&ball(Attenuation::None), Vec3::ZERO, at)
        .unwrap();
    assert!(bare.color.min_channel() > 0.0);
    let coated = clear
        .trace(
            &ball(Attenuation::Exponential(Rgb::splat(0.5))),
            Vec3::ZERO,
            at,
        )
        .unwrap();
    assert_eq!(coated.counters.reflection, 1);
    assert_eq!(coated.color, Rgb::BLACK);
}

/// Tr filters the rays reflected off a material's outside, and only those: a reflection inside
/// the material travels in its interior (attenuated by Tt and the media, here clear), so a tree
/// that starts inside a glass ball and never enters it is the same, bit for bit, whatever the
/// ball's Tr, while seen from outside the same Tr darkens the sky the ball mirrors.
#[test]
fn tr_filters_reflections_off_the_outside_and_not_inside() {
    let ball = |tr: Attenuation| ListScene {
        solids: Vec::new(),
        shapes: vec![Shape::Sphere(Sphere {
            center: Vec3::ZERO,
            radius: 1.0,
            surface: Surface::Uniform(0),
        })],
        materials: Materials::new(vec![Material {
            tt: Attenuation::None,
            tr,
            ..Material::glass()
        }])
        .unwrap(),
        lights: Lights::new(vec![Light::point(Vec3::new(0.0, 5.0, 0.0), Rgb::WHITE)]).unwrap(),
        ambient: Rgb::BLACK,
        sky: Sky::uniform(Rgb::new(0.2, 0.5, 1.0)),
    };
    let tracer = Tracer::new(Settings {
        epsilon: 0.0,
        max_depth: 6,
        ..Settings::default()
    })
    .unwrap();
    let coat = Attenuation::Exponential(Rgb::splat(0.5));
    let (clear, coated) = (ball(Attenuation::None), ball(coat));
    // From inside: every hit is a way out, every reflection an internal one.
    for d in [
        Vec3::X,
        Vec3::new(1.0, 0.3, -0.2),
        Vec3::new(-0.4, 0.9, 0.1),
    ] {
        let o = Vec3::new(0.0, 0.4, 0.0);
        let (a, b) = (
            tracer.trace(&clear, o, d).unwrap(),
            tracer.trace(&coated, o, d).unwrap(),
        );
        assert!(a.counters.nodes > 3, "{:?}", a.counters);
        assert_eq!(a, b, "from inside along {d}");
    }
    // From outside: the reflected sky is gone under the coat (T^D at D = ∞ is 0).
    let o = Vec3::new(-3.0, 0.4, 0.0);
    let (a, b) = (
        tracer.trace(&clear, o, Vec3::X).unwrap(),
        tracer.trace(&coated, o, Vec3::X).unwrap(),
    );
    assert!(
        b.terms.specular_reflection_surfaces.max_channel()
            < a.terms.specular_reflection_surfaces.max_channel(),
        "{:?} vs {:?}",
        a.terms,
        b.terms
    );
}
