//! Numbers never break: the whole tracer at the ends of f32's range, through the Rust API and,
//! where a C host meets the same input, through the C ABI called from Rust (Rust `extern "C"`
//! callbacks over a Rust scene passed as `user_data`). Colors saturate instead of overflowing
//! (no ∞, no ∞ × 0), a Schlick F0 is a reflectance (≤ 1), hits and lights at the coordinate
//! limit ([`MAX_COORDINATE`]) trace with finite rays, `hall_reflect` keeps its length at the top
//! of the range, and random small scenes give finite colors or documented errors.
//!
//! Every trace ends in `Ok` with a finite, non-negative color or in the documented error, and
//! every scene here records the rays it is asked about: none may have a non-finite origin or
//! direction, a non-unit direction, or a NaN `t_max` (`t_max` may be +∞ for closest-hit rays,
//! and for shadow rays only toward a directional light). What refuses input beyond the limits
//! is in tests/boundary.rs; the ray budget in tests/tree.rs; self-intersection in
//! tests/offsets.rs.

mod common;
use common::c_host::*;
use common::host::*;
use core::cell::RefCell;
use core::ptr::{null, null_mut};
use hall::ffi::*;
use hall::ior;
use hall::offset::MAX_COORDINATE;
use hall::scene::{MAX_RELATIVE_ERROR, shadow_filter};
use hall::shapes::{ListScene, Plane, Shape, Sky, Sphere, Surface};
use hall::{
    Attenuation, Bottom, Falloff, Fresnel, HallShader, Hit, Light, Lights, Material, Materials,
    Medium, Offset, PowerMethod, PrepareError, Problem, RayKind, Rgb, Settings, Shader,
    SpecularLobe, TraceError, Tracer, TransmissionLobe, Vec3,
};
use proptest::prelude::*;

// ---------------------------------------------------------------------------------------------
// The property tests' configuration.

/// `cases` cases, scaled by `HALL_PROPTEST_SCALE` ([`exact`] takes them as given).
fn config(cases: u32) -> ProptestConfig {
    exact(common::cases(cases))
}

fn exact(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        max_global_rejects: common::cases(ProptestConfig::default().max_global_rejects),
        max_local_rejects: common::cases(ProptestConfig::default().max_local_rejects),
        // No regression file: this target must not write into tests/.
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

// ---------------------------------------------------------------------------------------------
// Saturation: an inverse-square light a hair above the floor.

#[test]
fn inverse_square_light_1e_20_above_a_green_floor_gives_a_finite_green() {
    let light = Light::Point {
        position: Vec3::new(0.0, 1e-20, 0.0),
        intensity: Rgb::new(2.0, 1.0, 1.0),
        falloff: Falloff::InverseSquare,
    };
    let scene = floor_scene(Rgb::new(0.0, 1.0, 0.0), 1.0, vec![light], Rgb::BLACK);
    let w = Wrapped::new(&scene);
    let t = tracer(Settings::default())
        .trace(&w, ABOVE, DOWN)
        .expect("the trace succeeds");
    println!("inverse-square light 1e-20 above the floor: {:?}", t.color);
    assert_eq!(t.first.map(|f| f.point), Some(Vec3::ZERO));
    // 1/r² = 1e40 overflows f32 and saturates; green · (2, 1, 1)·MAX is (0, MAX·…, 0), never
    // ∞ × 0 = NaN in the red and blue channels (unsaturated arithmetic gives (NaN, 3.4e38, 0)).
    assert!(good(t.color), "{:?}", t.color);
    assert_eq!((t.color.r, t.color.b), (0.0, 0.0), "{:?}", t.color);
    assert!(t.color.g > 0.0, "{:?}", t.color);
    w.check.assert_clean("the green floor");

    // C: hall_shade_local with that light, at the point under it.
    let m = hall_material::from(&scene.materials.as_slice()[0]);
    let g = hall_shading_geometry {
        n: Vec3::Y.into(),
        v: Vec3::Y.into(),
        eta_v: ior::AIR,
        eta_t: ior::GLASS,
    };
    let l = hall_light::from(&light);
    let mut out = hall_terms::default();
    // SAFETY: valid pointers; one light; NULL visibility means every light is visible.
    let st = unsafe {
        hall_shade_local(
            &m,
            &g,
            Vec3::ZERO.into(),
            &l,
            1,
            null(),
            hall_rgb::default(),
            &mut out,
        )
    };
    assert_eq!(st, hall_status::Ok);
    let total = Rgb::from(out.total);
    println!("hall_shade_local: {total:?}");
    assert!(good(total), "{total:?}");
    assert_eq!((total.r, total.b), (0.0, 0.0), "{total:?}");
    assert!(total.g > 0.0, "{total:?}");

    // C: the whole trace.
    let host = CHost::new(&scene);
    let world = c_world(&host, &hall_settings::defaults(), true);
    let (st, r, e) = c_trace(&world, ABOVE, DOWN);
    assert_eq!(st, hall_status::Ok, "{e:?}");
    let c = Rgb::from(r.color);
    assert!(good(c) && c.r == 0.0 && c.b == 0.0 && c.g > 0.0, "{c:?}");
    host.assert_clean("the green floor through C");
}

// ---------------------------------------------------------------------------------------------
// Saturation: amplifying mirrors.

/// Two facing mirrors y = 0 (up) and y = 1 (down) of material `m`, a light between them.
fn mirror_corridor(m: Material) -> ListScene {
    ListScene {
        solids: Vec::new(),
        shapes: vec![
            Shape::Plane(Plane::infinite(Vec3::ZERO, Vec3::Y, Surface::Uniform(0))),
            Shape::Plane(Plane::infinite(Vec3::Y, Vec3::NEG_Y, Surface::Uniform(0))),
        ],
        materials: Materials::new(vec![m]).expect("an amplifying mirror validates"),
        lights: Lights::new(vec![Light::point(Vec3::new(0.3, 0.5, 0.2), Rgb::WHITE)]).unwrap(),
        ambient: Rgb::BLACK,
        sky: Sky::uniform(Rgb::BLACK),
    }
}

#[test]
fn amplifying_mirrors_saturate_instead_of_overflowing() {
    // ksr = 20 (×0.9 Fsr: every bounce multiplies the weight by 18; 18^32 ≈ 1.5e40).
    let m = Material {
        ksr: 20.0,
        n: 1.0,
        ..Material::mirror()
    };
    assert_eq!(m.validate(), Ok(()), "ksr > 1 stays legal");
    let scene = mirror_corridor(m);
    let w = Wrapped::new(&scene);
    let eye = Vec3::new(0.0, 0.5, 0.0);
    let t = tracer(deep())
        .trace(&w, eye, Vec3::new(1.0, 0.8, 0.3))
        .expect("the trace succeeds");
    println!(
        "ksr = 20 corridor, depth 32, ε = 0: {:?} ({} reflections)",
        t.color, t.counters.reflection
    );
    assert!(good(t.color), "{:?}", t.color);
    assert_eq!(
        (t.counters.reflection, t.counters.deepest),
        (32, 32),
        "every bounce is traced"
    );
    w.check.assert_clean("the ksr = 20 corridor");

    // ksr = 1e20 with Fsr = (1e20, 0, 0): 1e40 after one bounce.
    let m = Material {
        ksr: 1e20,
        fsr: Fresnel::Constant(Rgb::new(1e20, 0.0, 0.0)),
        n: 1.0,
        ..Material::mirror()
    };
    let scene = mirror_corridor(m);
    let w = Wrapped::new(&scene);
    let t = tracer(Settings {
        max_depth: 1,
        epsilon: 0.0,
        ..Settings::default()
    })
    .trace(&w, eye, Vec3::new(1.0, 0.8, 0.3))
    .expect("the trace succeeds");
    println!("ksr = 1e20, Fsr = (1e20, 0, 0), one bounce: {:?}", t.color);
    assert!(good(t.color), "{:?}", t.color);
    assert_eq!(t.counters.reflection, 1);
    w.check.assert_clean("the ksr = 1e20 corridor");
}

// ---------------------------------------------------------------------------------------------
// Saturation: lights and ambient at f32::MAX.

#[test]
fn lights_and_ambient_at_f32_max_saturate_at_f32_max() {
    // Each light alone gives kdr·Il·Fdr·(N·L) = MAX·0.707 at the origin; their sum overflows
    // f32 and saturates at MAX (unsaturated, ∞).
    let lights = vec![
        Light::point(Vec3::new(-1.0, 1.0, 0.0), Rgb::MAX),
        Light::point(Vec3::new(1.0, 1.0, 0.0), Rgb::MAX),
    ];
    let scene = floor_scene(Rgb::WHITE, 1.0, lights, Rgb::BLACK);
    let w = Wrapped::new(&scene);
    let t = tracer(Settings::default())
        .trace(&w, ABOVE, DOWN)
        .expect("the trace succeeds");
    assert_eq!(t.counters.shadow, 2);
    assert_eq!(t.color, Rgb::MAX, "saturates at f32::MAX");
    w.check.assert_clean("two lights at f32::MAX");

    // Ambient MAX with kdr = 2: kdr·Ia·Fdr = 2·MAX saturates at MAX.
    let scene = floor_scene(Rgb::WHITE, 2.0, vec![], Rgb::MAX);
    let w = Wrapped::new(&scene);
    let t = tracer(Settings::default())
        .trace(&w, ABOVE, DOWN)
        .expect("the trace succeeds");
    assert_eq!(t.color, Rgb::MAX, "saturates at f32::MAX");
    w.check.assert_clean("ambient at f32::MAX");
}

// ---------------------------------------------------------------------------------------------
// A Schlick F0 above 1.

#[test]
fn schlick_f0_above_one_is_rejected() {
    let bad = Material {
        fst: Fresnel::SchlickF0(Rgb::new(2.0, 0.5, 0.5)),
        ..Material::glass()
    };
    assert_eq!(bad.validate(), Err(Problem::MaterialReflectance));
    assert_eq!(
        Materials::new(vec![Material::glass(), bad]),
        Err(PrepareError {
            index: 1,
            problem: Problem::MaterialReflectance
        })
    );
    let bad_fsr = Material {
        fsr: Fresnel::SchlickF0(Rgb::new(0.5, 1.5, 0.5)),
        ..Material::glass()
    };
    assert_eq!(bad_fsr.validate(), Err(Problem::MaterialReflectance));
    // F0 = 1 exactly is a reflectance: legal.
    let edge = Material {
        fst: Fresnel::SchlickF0(Rgb::WHITE),
        ..Material::glass()
    };
    assert_eq!(edge.validate(), Ok(()));
    assert_eq!(
        hall_detail::from(Problem::MaterialReflectance).code(),
        HALL_DETAIL_MATERIAL_REFLECTANCE
    );

    // C: hall_shadow_filter, hall_material_validate and hall_scene_new.
    let cm = hall_material::from(&bad);
    let sentinel = hall_rgb {
        r: 7.0,
        g: 8.0,
        b: 9.0,
    };
    let mut out = sentinel;
    // SAFETY: valid pointers.
    let st = unsafe { hall_shadow_filter(&cm, 0.5, 1, &mut out) };
    assert_eq!(st, hall_status::InvalidMaterial);
    assert_eq!(out, sentinel, "nothing written on failure");
    let mut e = hall_error::default();
    // SAFETY: valid pointers.
    let st = unsafe { hall_material_validate(&cm, &mut e) };
    assert_eq!(st, hall_status::InvalidMaterial);
    assert_eq!(e.detail, HALL_DETAIL_MATERIAL_REFLECTANCE, "{e:?}");
    let scene = floor_scene(Rgb::WHITE, 1.0, vec![], Rgb::BLACK);
    let host = CHost::new(&scene);
    let table = [hall_material::from(&Material::glass()), cm];
    let desc = c_desc(&host, false, &table, &[]);
    let mut s = null_mut();
    // SAFETY: valid pointers; nothing is traced.
    let st = unsafe { hall_scene_new(&desc, &mut s, &mut e) };
    assert_eq!(st, hall_status::InvalidMaterial);
    assert_eq!((e.detail, e.index), (HALL_DETAIL_MATERIAL_REFLECTANCE, 1));
    assert!(s.is_null());
}

fn unit_channel() -> impl Strategy<Value = f32> {
    prop_oneof![Just(0.0f32), Just(1.0f32), 0.0f32..=1.0]
}

fn unit_color() -> impl Strategy<Value = Rgb> {
    (unit_channel(), unit_channel(), unit_channel()).prop_map(|(r, g, b)| Rgb::new(r, g, b))
}

proptest! {
    #![proptest_config(config(2048))]

    #[test]
    fn schlick_f0_in_the_unit_interval_never_transmits_a_negative_amount(
        cos in prop_oneof![-1.0f32..=1.0, -3.0f32..3.0, Just(0.0f32), Just(1.0f32), Just(-1.0f32)],
        f0 in unit_color(),
        eta_i in 0.5f32..3.0,
        eta_t in 0.5f32..3.0,
    ) {
        let f = Fresnel::SchlickF0(f0);
        let t = f.transmittance(cos, eta_i, eta_t);
        let r = f.reflectance(cos, eta_i, eta_t);
        prop_assert!(t.is_finite() && t.min_channel() >= 0.0 && t.max_channel() <= 1.0, "Fst {t:?}");
        prop_assert!(r.is_finite() && r.min_channel() >= 0.0 && r.max_channel() <= 1.0, "Fsr {r:?}");
        let m = Material { fsr: f, fst: f, ..Material::glass() };
        prop_assert_eq!(m.validate(), Ok(()));
        for entering in [true, false] {
            let s = shadow_filter(&m, cos, entering);
            prop_assert!(good(s), "shadow filter {s:?}");
        }
        for c in f0.to_array() {
            let x = hall_fresnel_schlick(cos, c);
            prop_assert!((0.0..=1.0).contains(&x), "hall_fresnel_schlick({cos}, {c}) = {x}");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Hits and lights at the coordinate limit.

#[test]
fn a_hit_at_the_coordinate_limit_is_traced_with_finite_rays() {
    // The primary ray starts at (1e30, 1e30, 1e30) (in range) and hits a plastic floor at
    // y = 0, 1e30 away; its reflected and shadow rays start beyond nothing hall may not form.
    let lim = MAX_COORDINATE;
    let probe = Probe::new(
        vec![
            Light::Point {
                position: Vec3::new(-lim, lim, -lim),
                intensity: Rgb::WHITE,
                falloff: Falloff::InverseSquare,
            },
            Light::directional(Vec3::new(1.0, 1.0, 0.5), Rgb::WHITE),
        ],
        move |r| {
            (r.kind == RayKind::Primary)
                .then(|| Hit::new(lim, Vec3::new(lim, 0.0, lim), Vec3::Y, 0))
        },
    );
    let w = Wrapped::with(&probe, Bound::Keep, true);
    let t = tracer(Settings::default())
        .trace(&w, Vec3::splat(lim), DOWN)
        .expect("a hit within the limit is accepted");
    println!(
        "hit at the coordinate limit: {:?}, {:?}",
        t.color, t.counters
    );
    assert!(good(t.color), "{:?}", t.color);
    assert!(t.counters.reflection == 1 && t.counters.shadow >= 1);
    w.check.assert_clean("the coordinate limit");
    let host = CHost::new(&w);
    let world = c_world(&host, &hall_settings::defaults(), false);
    let (st, r, e) = c_trace(&world, Vec3::splat(lim), DOWN);
    assert_eq!(st, hall_status::Ok, "{e:?}");
    assert!(good(r.color.into()));
    host.assert_clean("the coordinate limit through C");
}

#[test]
fn a_light_far_away_within_the_coordinate_limit_still_lights() {
    // Hall's point light has no falloff: a light 1e20 straight above the origin (well within
    // MAX_COORDINATE) lights the white floor there with N·L = 1, as one 1 unit above does.
    let near = floor_scene(
        Rgb::WHITE,
        1.0,
        vec![Light::point(Vec3::new(0.0, 1.0, 0.0), Rgb::WHITE)],
        Rgb::BLACK,
    );
    let reference = tracer(Settings::default())
        .trace(&near, Vec3::new(0.0, 0.5, 0.0), DOWN)
        .unwrap()
        .color;
    assert_eq!(reference, Rgb::WHITE);
    for y in [1e10f32, 1e19, 1e20, 1e25, MAX_COORDINATE] {
        let scene = floor_scene(
            Rgb::WHITE,
            1.0,
            vec![Light::point(Vec3::new(0.0, y, 0.0), Rgb::WHITE)],
            Rgb::BLACK,
        );
        let w = Wrapped::new(&scene);
        let t = tracer(Settings::default())
            .trace(&w, Vec3::new(0.0, 0.5, 0.0), DOWN)
            .expect("the trace succeeds");
        assert!(good(t.color));
        w.check.assert_clean("a far light");
        let light = scene.lights.as_slice()[0];
        assert_eq!(
            t.color,
            reference,
            "a light at y = {y:e} (within MAX_COORDINATE = 1e30) must light the floor under it; \
             Light::sample(origin) = {:?}",
            light.sample(Vec3::ZERO)
        );
    }
}

#[test]
fn a_checkerboard_far_from_the_origin_does_not_panic() {
    // The example shapes' checkerboard at points within MAX_COORDINATE whose coordinates are
    // more than i64::MAX (≈ 9.2e18) squares from the plane's anchor: each square index
    // saturates in the float-to-int cast, and their sum must not overflow (a panic in a
    // debug build). One quadrant of the four has both indices of the same sign.
    let (red, white) = (Rgb::new(0.8, 0.1, 0.1), Rgb::splat(0.8));
    for (x, z) in [
        (1e19f32, 1e19f32),
        (-1e19, 1e19),
        (1e19, -1e19),
        (-1e19, -1e19),
    ] {
        let scene = ListScene {
            solids: Vec::new(),
            shapes: vec![Shape::Plane(Plane::infinite(
                Vec3::ZERO,
                Vec3::Y,
                Surface::Checker {
                    material: 0,
                    a: red,
                    b: white,
                    size: 1.0,
                },
            ))],
            ..floor_scene(
                Rgb::WHITE,
                1.0,
                vec![Light::directional(Vec3::Y, Rgb::WHITE)],
                Rgb::BLACK,
            )
        };
        let w = Wrapped::new(&scene);
        println!("the checkerboard at ({x:e}, 0, {z:e})");
        let t = tracer(Settings::default())
            .trace(&w, Vec3::new(x, 1.0, z), DOWN)
            .expect("the trace succeeds");
        assert!(
            t.color == red || t.color == white,
            "({x:e}, {z:e}): {:?}",
            t.color
        );
        w.check.assert_clean("the far checkerboard");
    }
}

// ---------------------------------------------------------------------------------------------
// hall_reflect at the top of the range.

#[test]
fn hall_reflect_of_f32_max_is_exact() {
    let v = hall_vec3 {
        x: 0.0,
        y: f32::MAX,
        z: 0.0,
    };
    let n = hall_vec3 {
        x: 0.0,
        y: 1.0,
        z: 0.0,
    };
    assert_eq!(hall_reflect(v, n), v);
}

/// Finite components whose length is above FLT_MAX (here 3.54e38) can have a mirror image
/// beyond any float (R's x is 3.47e38): that component saturates at FLT_MAX, the others are
/// the f64 reflection's (computed in f32 it overflows to +∞).
#[test]
fn hall_reflect_beyond_f32_max_saturates() {
    let v = Vec3::new(-1.223_371_4e38, 0.0, 3.323_811_3e38);
    let n = Vec3::new(-1.728_109_6, 0.0, -3.123_774_8);
    let (v64, n64) = (d3(v), d3(n).normalize());
    let want = 2.0 * n64.dot(v64) * n64 - v64;
    assert!(want.x > f64::from(f32::MAX));
    let r = Vec3::from(hall_reflect(v.into(), n.into()));
    assert_eq!((r.x, r.y), (f32::MAX, 0.0));
    assert!(
        (f64::from(r.z) - want.z).abs() <= 1e-5 * want.z.abs(),
        "{r} vs {want}"
    );
}

fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f32> {
    let (lo32, hi32) = (lo as f32, (hi as f32).min(f32::MAX));
    (lo.ln()..hi.ln()).prop_map(move |x| (x.exp() as f32).clamp(lo32, hi32))
}

fn vec3(r: f32) -> impl Strategy<Value = Vec3> {
    (-r..r, -r..r, -r..r).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn unit() -> impl Strategy<Value = Vec3> {
    vec3(1.0).prop_map(|v| v.try_normalize().unwrap_or(Vec3::Y))
}

proptest! {
    #![proptest_config(config(4096))]

    #[test]
    fn hall_reflect_of_large_vectors_is_finite_and_keeps_the_length(
        u in unit(),
        len in log_uniform(1e-3, 1e38),
        n in unit(),
        n_scale in log_uniform(1e-10, 1e10),
    ) {
        let v = u * len;
        let r = Vec3::from(hall_reflect(v.into(), (n * n_scale).into()));
        prop_assert!(r.is_finite(), "hall_reflect({v}, {n}) = {r}");
        let (lv, lr) = (d3(v).length(), d3(r).length());
        prop_assert!((lr - lv).abs() <= 1e-5 * lv, "|v| = {lv:e}, |r| = {lr:e}");
    }
}

// ---------------------------------------------------------------------------------------------
// The whole tracer, on random small scenes.

fn coefficient() -> impl Strategy<Value = f32> {
    prop_oneof![1 => Just(0.0f32), 1 => 0.0f32..=1.0, 3 => log_uniform(1e-30, 1e30)]
}

fn channel() -> impl Strategy<Value = f32> {
    prop_oneof![
        1 => Just(0.0f32),
        2 => 0.0f32..=1.0,
        2 => log_uniform(1e-38, f64::from(f32::MAX)),
        1 => Just(f32::MAX),
    ]
}

fn color() -> impl Strategy<Value = Rgb> {
    (channel(), channel(), channel()).prop_map(|(r, g, b)| Rgb::new(r, g, b))
}

fn positive() -> impl Strategy<Value = f32> {
    prop_oneof![0.1f32..5.0, log_uniform(1e-20, 1e20)]
}

fn fresnel() -> impl Strategy<Value = Fresnel> {
    prop_oneof![
        color().prop_map(Fresnel::Constant),
        Just(Fresnel::Schlick),
        unit_color().prop_map(Fresnel::SchlickF0),
        Just(Fresnel::Dielectric),
        (
            (positive(), positive(), positive()),
            prop_oneof![Just(Rgb::BLACK), color()],
        )
            .prop_map(|((a, b, c), k)| Fresnel::Conductor {
                eta: Rgb::new(a, b, c),
                k,
            }),
    ]
}

fn exponent() -> impl Strategy<Value = f32> {
    prop_oneof![
        Just(0.0f32),
        Just(f32::INFINITY),
        1.0f32..500.0,
        log_uniform(1e-3, 1e6),
    ]
}

fn index() -> impl Strategy<Value = f32> {
    prop_oneof![
        Just(ior::VACUUM),
        Just(ior::AIR),
        Just(ior::GLASS),
        Just(ior::DIAMOND),
        log_uniform(1e-3, 1e3),
    ]
}

fn attenuation() -> impl Strategy<Value = Attenuation> {
    prop_oneof![
        Just(Attenuation::None),
        color().prop_map(Attenuation::Exponential),
        color().prop_map(Attenuation::Glassner),
    ]
}

fn material() -> impl Strategy<Value = Material> {
    (
        (coefficient(), coefficient(), coefficient()),
        (fresnel(), fresnel(), color()),
        (exponent(), exponent(), index()),
        (attenuation(), attenuation(), any::<bool>(), any::<bool>()),
    )
        .prop_map(
            |((ksr, kst, kdr), (fsr, fst, fdr), (n, n_t, ior), (tr, tt, phong, phong_t))| {
                Material {
                    ksr,
                    kst,
                    kdr,
                    fsr,
                    fst,
                    fdr,
                    n,
                    n_t,
                    ior,
                    tr,
                    tt,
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
                }
            },
        )
}

fn surface(materials: u32) -> impl Strategy<Value = Surface> {
    prop_oneof![
        (0..materials).prop_map(Surface::Uniform),
        (0..materials, color(), color(), log_uniform(1e-3, 10.0)).prop_map(
            |(material, a, b, size)| Surface::Checker {
                material,
                a,
                b,
                size
            }
        ),
    ]
}

fn shape(materials: u32) -> impl Strategy<Value = Shape> {
    prop_oneof![
        (vec3(10.0), log_uniform(1e-3, 10.0), surface(materials)).prop_map(
            |(center, radius, surface)| Shape::Sphere(Sphere {
                center,
                radius,
                surface
            })
        ),
        (
            vec3(10.0),
            unit(),
            surface(materials),
            prop_oneof![Just(f32::INFINITY), log_uniform(1e-2, 100.0)],
        )
            .prop_map(|(point, normal, surface, extent)| Shape::Plane(Plane {
                point,
                normal,
                surface,
                extent
            })),
    ]
}

/// A light placed `distance` (1e-20 to 1e10) from a point of one of the shapes' surfaces, in
/// direction `dir`; or a directional light.
#[derive(Clone, Debug)]
struct LightSpec {
    shape: usize,
    dir: Vec3,
    distance: f32,
    intensity: Rgb,
    falloff: Falloff,
    directional: bool,
}

impl LightSpec {
    fn light(&self, shapes: &[Shape]) -> Light {
        if self.directional {
            return Light::directional(self.dir, self.intensity);
        }
        let near = match shapes[self.shape % shapes.len()] {
            Shape::Sphere(s) => s.center + s.radius * self.dir,
            Shape::Plane(p) => p.point,
        };
        Light::Point {
            position: near + self.distance * self.dir,
            intensity: self.intensity,
            falloff: self.falloff,
        }
    }
}

fn light_spec() -> impl Strategy<Value = LightSpec> {
    (
        0usize..4,
        unit(),
        log_uniform(1e-20, 1e10),
        color(),
        prop_oneof![3 => Just(Falloff::InverseSquare), 1 => Just(Falloff::None)],
        prop_oneof![4 => Just(false), 1 => Just(true)],
    )
        .prop_map(
            |(shape, dir, distance, intensity, falloff, directional)| LightSpec {
                shape,
                dir,
                distance,
                intensity,
                falloff,
                directional,
            },
        )
}

fn settings() -> impl Strategy<Value = Settings> {
    (
        prop_oneof![1 => 0u32..32, 3 => Just(32u32)],
        prop_oneof![3 => Just(0.0f32), 1 => 0.0f32..1.0],
        prop_oneof![
            4 => Just(Offset::Robust),
            1 => log_uniform(1e-9, 1.0).prop_map(Offset::Fixed),
        ],
        prop_oneof![
            Just(Bottom::Black),
            Just(Bottom::Background),
            Just(Bottom::Ambient),
        ],
        prop_oneof![
            3 => Just(Medium::AIR),
            1 => (index(), attenuation()).prop_map(|(ior, attenuation)| Medium { ior, attenuation }),
        ],
        prop_oneof![
            Just(hall::settings::DEFAULT_LIGHT_EPSILON),
            Just(0.0f32),
            Just(1.0f32 / 1024.0),
        ],
    )
        .prop_map(|(max_depth, epsilon, offset, bottom, outside, light_epsilon)| Settings {
            max_depth,
            epsilon,
            offset,
            bottom,
            outside,
            ray_budget: 4096,
            bands: hall::settings::DEFAULT_BANDS,
            light_epsilon,
            error_budget: 0.0,
            error_unit: hall::ErrorUnit::Linear,
        })
}

fn bound() -> impl Strategy<Value = Bound> {
    let limit = f64::from(MAX_RELATIVE_ERROR);
    prop_oneof![
        2 => Just(Bound::Keep),
        2 => Just(Bound::Zero),
        2 => prop_oneof![
            Just(0.0f32),
            Just(MAX_RELATIVE_ERROR),
            log_uniform(1e-9, limit),
        ]
        .prop_map(Bound::Within),
        1 => log_uniform(limit * 1.001, 1e6).prop_map(Bound::Beyond),
        1 => Just(Bound::Absurd),
    ]
}

/// A random small scene, how to trace it, and the primary rays.
#[derive(Clone, Debug)]
struct Case {
    scene: ListScene,
    settings: Settings,
    /// 0–2: the Hall shader with powf, integer or Schlick powers; 3: Phong.
    shader: u8,
    bound: Bound,
    walk: bool,
    eye: Vec3,
    dirs: Vec<Vec3>,
}

fn case() -> impl Strategy<Value = Case> {
    (1u32..=4)
        .prop_flat_map(|nm| {
            (
                proptest::collection::vec(material(), nm as usize),
                proptest::collection::vec(shape(nm), 2..=4),
                proptest::collection::vec(light_spec(), 0..=3),
                (color(), color(), color(), color()),
                settings(),
                (0u8..4, bound(), any::<bool>()),
                (vec3(20.0), proptest::collection::vec(unit(), 3)),
                // Half the scenes are closed: the first shape becomes a sphere around
                // everything (the eye included), so that trees go deep.
                prop_oneof![
                    Just(None),
                    (vec3(5.0), log_uniform(60.0, 200.0), surface(nm)).prop_map(Some),
                ],
            )
        })
        .prop_map(
            |(
                materials,
                shapes,
                specs,
                (ambient, horizon, zenith, ground),
                settings,
                (shader, bound, walk),
                (eye, random),
                enclosure,
            )| {
                let mut shapes = shapes;
                if let Some((center, radius, surface)) = enclosure {
                    shapes[0] = Shape::Sphere(Sphere {
                        center,
                        radius,
                        surface,
                    });
                }
                let lights = specs.iter().map(|s| s.light(&shapes)).collect::<Vec<_>>();
                let mut dirs: Vec<Vec3> = shapes
                    .iter()
                    .map(|s| match s {
                        Shape::Sphere(s) => s.center - eye,
                        Shape::Plane(p) => p.point - eye,
                    })
                    .filter(|d| d.length() > 1e-3)
                    .collect();
                dirs.extend(random);
                Case {
                    scene: ListScene {
                        solids: Vec::new(),
                        shapes,
                        materials: Materials::new(materials)
                            .expect("generated materials are valid"),
                        lights: Lights::new(lights).expect("generated lights are valid"),
                        ambient,
                        sky: Sky {
                            horizon,
                            zenith,
                            ground,
                        },
                    },
                    settings,
                    shader,
                    bound,
                    walk,
                    eye,
                    dirs,
                }
            },
        )
}

/// Whether a failed trace's problem is one the case may document: an error bound it injected
/// beyond the limit, or a hit point the shapes themselves put beyond MAX_COORDINATE.
fn acceptable(problem: Problem, bound: Bound, out_of_range: bool) -> bool {
    match problem {
        Problem::HitErrorBound => matches!(bound, Bound::Beyond(_) | Bound::Absurd),
        Problem::HitPoint => out_of_range,
        _ => false,
    }
}

/// What a property test saw, printed at its end, so that a reader can tell it reached deep
/// trees, saturated colors and the budget.
#[derive(Debug, Default)]
struct Stats {
    cases: u64,
    traces: u64,
    ok: u64,
    documented_errors: u64,
    hit_error_bound: u64,
    hit_point: u64,
    rays: u64,
    max_rays: u64,
    cut_by_budget: u64,
    depth_16_or_more: u64,
    saturated: u64,
}

impl Stats {
    fn add(&mut self, ok: Result<(Rgb, u64, u64, u32), Problem>) {
        self.traces += 1;
        match ok {
            Ok((color, rays, cut, deepest)) => {
                self.ok += 1;
                self.rays += rays;
                self.max_rays = self.max_rays.max(rays);
                self.cut_by_budget += u64::from(cut > 0);
                self.depth_16_or_more += u64::from(deepest >= 16);
                self.saturated += u64::from(color.max_channel() == f32::MAX);
            }
            Err(p) => {
                self.documented_errors += 1;
                self.hit_error_bound += u64::from(p == Problem::HitErrorBound);
                self.hit_point += u64::from(p == Problem::HitPoint);
            }
        }
    }
}

fn run_property(
    name: &str,
    cases: u32,
    test: impl Fn(Case, &RefCell<Stats>) -> Result<(), TestCaseError>,
) {
    let stats = RefCell::new(Stats::default());
    // NUMERICS_CASES=n runs n cases instead (a longer hunt; HALL_PROPTEST_SCALE then does not
    // multiply them).
    let config = std::env::var("NUMERICS_CASES")
        .ok()
        .and_then(|n| n.parse().ok())
        .map_or_else(|| config(cases), exact);
    let mut runner = proptest::test_runner::TestRunner::new(config);
    let result = runner.run(&case(), |case| {
        stats.borrow_mut().cases += 1;
        test(case, &stats)
    });
    println!("{name}: {:?}", stats.borrow());
    if let Err(e) = result {
        panic!("{name}: {e}");
    }
}

fn run_case<Sh: Shader>(
    tracer: &Tracer<Sh>,
    case: &Case,
    stats: &RefCell<Stats>,
) -> Result<(), TestCaseError> {
    let w = Wrapped::with(&case.scene, case.bound, case.walk);
    for &d in &case.dirs {
        w.out_of_range.set(false);
        match tracer.trace(&w, case.eye, d) {
            Ok(t) => {
                prop_assert!(good(t.color), "direction {d}: color {:?}", t.color);
                let c = &t.counters;
                stats
                    .borrow_mut()
                    .add(Ok((t.color, c.rays(), c.cut_by_budget, c.deepest)));
            }
            Err(e) => {
                prop_assert!(
                    matches!(e, TraceError::InvalidHit { .. })
                        && acceptable(e.problem(), case.bound, w.out_of_range.get()),
                    "direction {d}: {e:?} (bound {:?})",
                    case.bound
                );
                stats.borrow_mut().add(Err(e.problem()));
            }
        }
    }
    let bad = w.check.problems();
    prop_assert!(bad.is_empty(), "rays no scene may see: {bad:#?}");
    Ok(())
}

// 256 cases each (budget 4096, so a depth-32 tree stays small).

#[test]
fn random_scenes_give_finite_colors_or_documented_errors() {
    run_property("Rust", 256, |case, stats| {
        let s = case.settings;
        let rejected = |e| TestCaseError::fail(format!("settings rejected: {e:?}"));
        match case.shader {
            0 => run_case(&Tracer::new(s).map_err(rejected)?, &case, stats),
            1 => run_case(
                &Tracer::with_shader(s, HallShader::with_power(PowerMethod::Integer))
                    .map_err(rejected)?,
                &case,
                stats,
            ),
            2 => run_case(
                &Tracer::with_shader(s, HallShader::with_power(PowerMethod::Schlick))
                    .map_err(rejected)?,
                &case,
                stats,
            ),
            _ => run_case(&Tracer::phong(s).map_err(rejected)?, &case, stats),
        }
    });
}

#[test]
fn random_scenes_through_the_c_abi_give_finite_colors_or_documented_statuses() {
    run_property("C ABI", 256, |case, stats| {
        // Shadow rays by the occlusion callback (the Rust scene's answer) or, without one, by
        // hall's walk over the closest-hit callback: alternate by case.
        let occlusion = stats.borrow().cases % 2 == 0;
        let w = Wrapped::with(&case.scene, case.bound, case.walk);
        let host = CHost::new(&w);
        let shader = if case.shader == 3 {
            hall_shader::Phong
        } else {
            hall_shader::Hall
        };
        let world = c_world(&host, &c_settings(&case.settings, shader as u32), occlusion);
        let rays: Vec<hall_ray> = case.dirs.iter().map(|&d| c_ray(case.eye, d)).collect();
        let mut results = vec![hall_trace_result::default(); rays.len()];
        let mut e = hall_error::default();
        // SAFETY: live tracer and scene; `rays` and `results` hold `rays.len()` elements.
        let st = unsafe {
            hall_trace_batch(
                world.tracer,
                world.scene,
                rays.as_ptr(),
                rays.len(),
                results.as_mut_ptr(),
                &mut e,
            )
        };
        drop(world);
        prop_assert!(
            matches!(st, hall_status::Ok | hall_status::RaysFailed),
            "{st:?} {e:?}"
        );
        for (i, r) in results.iter().enumerate() {
            if r.status == hall_status::Ok {
                let c = Rgb::from(r.color);
                prop_assert!(good(c), "ray {i}: color {c:?}");
                stats.borrow_mut().add(Ok((
                    c,
                    c_rays(&r.counters),
                    r.counters.cut_by_budget,
                    r.counters.deepest,
                )));
            } else {
                let ok = r.status == hall_status::InvalidHit
                    && hall_detail::from_code(r.detail)
                        .and_then(hall_detail::problem)
                        .is_some_and(|p| acceptable(p, case.bound, w.out_of_range.get()));
                prop_assert!(
                    ok,
                    "ray {i}: status {:?}, detail {} (bound {:?})",
                    r.status,
                    r.detail,
                    case.bound
                );
                let p = hall_detail::from_code(r.detail).and_then(hall_detail::problem);
                stats
                    .borrow_mut()
                    .add(Err(p.expect("an accepted detail is a Rust problem")));
            }
        }
        prop_assert!(!host.panicked.get(), "a callback panicked");
        let bad = host.check.problems();
        prop_assert!(bad.is_empty(), "C rays no scene may see: {bad:#?}");
        let bad = w.check.problems();
        prop_assert!(bad.is_empty(), "rays no scene may see: {bad:#?}");
        Ok(())
    });
}
