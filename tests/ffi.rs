//! The C entry points, called from Rust with arbitrary float bit patterns, arbitrary enum
//! integers and NULL or valid pointers: no panic escapes (one would abort this process), outputs
//! are untouched on error, and what comes back on success is what the header promises.

use core::ffi::{CStr, c_void};
use hall::ffi::*;
use proptest::prelude::*;

/// Floats that matter at a boundary: arbitrary bit patterns (NaN payloads, denormals,
/// infinities, huge values) mixed with ordinary ones and the special values.
fn any_f32() -> impl Strategy<Value = f32> {
    prop_oneof![
        4 => any::<u32>().prop_map(f32::from_bits),
        4 => -4.0f32..4.0,
        1 => Just(0.0f32),
        1 => Just(-0.0f32),
        1 => Just(f32::NAN),
        1 => Just(f32::INFINITY),
        1 => Just(f32::NEG_INFINITY),
        1 => Just(1e-30f32),
    ]
}

fn any_vec3() -> impl Strategy<Value = hall_vec3> {
    (any_f32(), any_f32(), any_f32()).prop_map(|(x, y, z)| hall_vec3 { x, y, z })
}

fn any_rgb() -> impl Strategy<Value = hall_rgb> {
    (any_f32(), any_f32(), any_f32()).prop_map(|(r, g, b)| hall_rgb { r, g, b })
}

fn small_enum() -> impl Strategy<Value = u32> {
    prop_oneof![4 => 0u32..6, 1 => any::<u32>()]
}

/// A material: a valid preset with some fields replaced by arbitrary values.
fn any_material() -> impl Strategy<Value = hall_material> {
    (
        0u32..8,
        any_rgb(),
        proptest::collection::vec((0usize..12, any_f32(), small_enum()), 0..3),
    )
        .prop_map(|(preset, color, edits)| {
            let mut m = hall_material::default();
            let c = hall_rgb {
                r: 0.5,
                g: 0.4,
                b: 0.3,
            };
            // SAFETY: `m` is a valid, writable hall_material.
            assert_eq!(
                unsafe { hall_material_preset(preset, c, &mut m) },
                hall_status::Ok
            );
            for (field, x, e) in edits {
                match field {
                    0 => m.ksr = x,
                    1 => m.kst = x,
                    2 => m.kdr = x,
                    3 => m.fsr.kind = e,
                    4 => m.fst.color = color,
                    5 => m.fdr = color,
                    6 => m.n = x,
                    7 => m.n_t = x,
                    8 => m.ior = x,
                    9 => m.tt.kind = e,
                    10 => m.specular_lobe = e,
                    _ => m.transmission_lobe = e,
                }
            }
            m
        })
}

fn any_light() -> impl Strategy<Value = hall_light> {
    (small_enum(), any_vec3(), any_rgb(), small_enum()).prop_map(
        |(kind, vector, intensity, falloff)| hall_light {
            kind: kind % 3,
            vector,
            intensity,
            falloff: falloff % 3,
        },
    )
}

fn finite3(v: hall_vec3) -> bool {
    v.x.is_finite() && v.y.is_finite() && v.z.is_finite()
}

fn len(v: hall_vec3) -> f32 {
    (v.x * v.x + v.y * v.y + v.z * v.z).sqrt()
}

fn modest(v: hall_vec3) -> bool {
    finite3(v) && v.x.abs() < 1e15 && v.y.abs() < 1e15 && v.z.abs() < 1e15
}

const SENTINEL_VEC: hall_vec3 = hall_vec3 {
    x: 123.0,
    y: -456.0,
    z: 789.0,
};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(if cfg!(miri) { 6 } else { 3000 }))]

    #[test]
    fn vector_helpers_never_panic_and_keep_their_promises(v in any_vec3(), l in any_vec3(), n in any_vec3(), eta_i in any_f32(), eta_t in any_f32(), null in any::<bool>()) {
        let h = hall_half_vector(v, l);
        prop_assert!(finite3(h));
        prop_assert!(len(h) == 0.0 || (len(h) - 1.0).abs() < 1e-5);
        let r = hall_reflect(v, n);
        if modest(v) && modest(n) {
            prop_assert!(finite3(r));
        }
        let mut t = SENTINEL_VEC;
        let out: *mut hall_vec3 = if null { core::ptr::null_mut() } else { &mut t };
        // SAFETY: `out` is NULL or points to a writable hall_vec3.
        let ok = unsafe { hall_refract(v, n, eta_i, eta_t, out) };
        if ok {
            prop_assert!(!null);
            prop_assert!(finite3(t) && (len(t) - 1.0).abs() < 1e-4, "{t:?}");
        } else {
            prop_assert_eq!(t, SENTINEL_VEC);
        }
        let mut hp = SENTINEL_VEC;
        let out: *mut hall_vec3 = if null { core::ptr::null_mut() } else { &mut hp };
        // SAFETY: as above.
        let ok = unsafe { hall_transmission_half_vector(v, l, eta_i, eta_t, out) };
        if ok {
            prop_assert!(finite3(hp) && (len(hp) - 1.0).abs() < 1e-4, "{hp:?}");
        } else {
            prop_assert_eq!(hp, SENTINEL_VEC);
        }
    }

    #[test]
    fn fresnel_helpers_stay_in_unit_interval_for_finite_input(c in any_f32(), a in any_f32(), b in any_f32(), k in any_f32()) {
        for f in [
            hall_fresnel_dielectric(c, a, b),
            hall_fresnel_schlick_dielectric(c, a, b),
            hall_fresnel_conductor(c, a, b, k),
        ] {
            if c.is_nan() {
                continue; // NaN in, NaN out (documented for pure helpers)
            }
            prop_assert!((0.0..=1.0).contains(&f), "{f} for cos {c}, {a}, {b}, {k}");
        }
        if c.is_finite() && (0.0..=1.0).contains(&a) {
            let f = hall_fresnel_schlick(c, a);
            prop_assert!((0.0..=1.0).contains(&f));
        }
    }

    #[test]
    fn status_str_is_never_null(code in any::<u32>()) {
        let p = hall_status_str(code);
        prop_assert!(!p.is_null());
        // SAFETY: hall returns a static NUL-terminated string.
        let s = unsafe { CStr::from_ptr(p) }.to_str().unwrap();
        prop_assert!(!s.is_empty());
    }

    #[test]
    fn presets_and_validation(preset in any::<u32>(), color in any_rgb(), m in any_material(), null in any::<bool>()) {
        let mut out = hall_material { ksr: 77.0, ..hall_material::default() };
        let before = out;
        let p: *mut hall_material = if null { core::ptr::null_mut() } else { &mut out };
        // SAFETY: `p` is NULL or writable.
        let st = unsafe { hall_material_preset(preset, color, p) };
        if st == hall_status::Ok {
            // SAFETY: a valid material.
            prop_assert_eq!(unsafe { hall_material_validate(&out) }, hall_status::Ok);
        } else {
            prop_assert_eq!(out, before);
            prop_assert!(matches!(st, hall_status::NullArgument | hall_status::InvalidArgument));
        }
        // SAFETY: a readable material / NULL.
        let st = unsafe { hall_material_validate(&m) };
        prop_assert!(matches!(st, hall_status::Ok | hall_status::InvalidMaterial));
        // SAFETY: NULL is allowed.
        prop_assert_eq!(unsafe { hall_material_validate(core::ptr::null()) }, hall_status::NullArgument);
    }

    #[test]
    fn local_shading_never_panics_and_writes_only_on_success(
        m in any_material(),
        v in any_vec3(), n in any_vec3(), eta_o in any_f32(), eta_in in any_f32(),
        p in any_vec3(),
        lights in proptest::collection::vec(any_light(), 0..5),
        vis in proptest::collection::vec(any_rgb(), 5),
        use_vis in any::<bool>(), ambient in any_rgb(), null_lights in any::<bool>(),
    ) {
        let mut g = hall_shading_geometry::default();
        // SAFETY: `g` is writable.
        let st = unsafe { hall_shading_geometry_facing(v, n, eta_o, eta_in, &mut g) };
        if st != hall_status::Ok {
            prop_assert_eq!(g, hall_shading_geometry::default());
            prop_assert_eq!(st, hall_status::InvalidArgument);
            g = hall_shading_geometry { n: hall_vec3 { x: 0.0, y: 0.0, z: 1.0 }, v, eta_v: eta_o, eta_t: eta_in };
        }
        let sentinel = hall_terms { ambient: hall_rgb { r: 9.0, g: 9.0, b: 9.0 }, ..hall_terms::default() };
        let mut out = sentinel;
        let lp = if null_lights { core::ptr::null() } else { lights.as_ptr() };
        let vp = if use_vis { vis.as_ptr() } else { core::ptr::null() };
        // SAFETY: every pointer is NULL or valid for `lights.len()` elements.
        let st = unsafe { hall_shade_local(&m, &g, p, lp, lights.len(), vp, ambient, &mut out) };
        if st == hall_status::Ok {
            let t = out.total;
            prop_assert!(!t.r.is_nan() && !t.g.is_nan() && !t.b.is_nan(), "{out:?}");
            prop_assert!(t.r >= 0.0 && t.g >= 0.0 && t.b >= 0.0);
        } else {
            prop_assert_eq!(out, sentinel);
        }
        // Counts that do not fit.
        let mut out2 = sentinel;
        // SAFETY: the count is rejected before any read.
        let st = unsafe { hall_shade_local(&m, &g, p, lights.as_ptr(), usize::MAX, core::ptr::null(), ambient, &mut out2) };
        prop_assert!(matches!(st, hall_status::InvalidArgument | hall_status::InvalidMaterial));
        prop_assert_eq!(out2, sentinel);
    }
}

/// What the Rust-implemented host callbacks return: a unit sphere at the origin whose hits can
/// be replaced by arbitrary fields.
#[derive(Clone, Copy, Debug)]
struct FakeHost {
    hit: Option<hall_hit>,
    rc: i32,
    occlusion: Option<(i32, hall_rgb)>,
}

unsafe extern "C" fn fake_intersect(
    user: *mut c_void,
    ray: *const hall_ray,
    hit: *mut hall_hit,
) -> i32 {
    // SAFETY: `user` is the FakeHost the test passed; `ray` and `hit` are valid during the call.
    let (host, ray) = unsafe { (&*(user as *const FakeHost), &*ray) };
    if let Some(h) = host.hit {
        // Only the primary ray (from far away) hits, so the tree stays small.
        if ray.origin.z > 5.0 {
            // SAFETY: valid during the call.
            unsafe { hit.write(h) };
            return host.rc;
        }
        return 0;
    }
    host.rc
}

unsafe extern "C" fn fake_occlusion(
    user: *mut c_void,
    _ray: *const hall_ray,
    t: *mut hall_rgb,
) -> i32 {
    // SAFETY: as above.
    let host = unsafe { &*(user as *const FakeHost) };
    let (rc, c) = host.occlusion.unwrap();
    // SAFETY: valid during the call.
    unsafe { t.write(c) };
    rc
}

fn any_hit() -> impl Strategy<Value = hall_hit> {
    (
        any_f32(),
        any_vec3(),
        any_vec3(),
        any_vec3(),
        prop_oneof![0u32..3, any::<u32>()],
        any_f32(),
    )
        .prop_map(|(t, point, ng, ns, material, error)| hall_hit {
            t,
            point,
            geometric_normal: ng,
            shading_normal: ns,
            material,
            error,
        })
}

fn any_settings() -> impl Strategy<Value = hall_settings> {
    (
        0u32..40,
        any_f32(),
        small_enum(),
        any_f32(),
        small_enum(),
        small_enum(),
        any_f32(),
        small_enum(),
    )
        .prop_map(
            |(max_depth, epsilon, offset, fixed, bottom, shader, ior, terms)| {
                let mut s = hall_settings_default();
                s.max_depth = max_depth;
                if epsilon.is_nan() || epsilon > 0.5 {
                    s.epsilon = epsilon;
                }
                s.offset = offset % 3;
                s.fixed_offset = fixed;
                s.bottom = bottom % 4;
                s.shader = shader % 3;
                if ior < 0.0 || ior.is_nan() {
                    s.outside_ior = ior;
                }
                s.color_only = terms % 3;
                s
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(if cfg!(miri) { 6 } else { 2000 }))]

    #[test]
    fn traces_never_panic_and_report_every_failure(
        hit in any_hit(), rc in prop_oneof![Just(1), Just(0), Just(-1), Just(7)],
        occ in proptest::option::of((prop_oneof![Just(0), Just(-3), Just(2)], any_rgb())),
        settings in any_settings(),
        origin in any_vec3(), dir in any_vec3(),
        mats in proptest::collection::vec(any_material(), 0..3),
        lights in proptest::collection::vec(any_light(), 0..3),
    ) {
        let host = FakeHost { hit: Some(hit), rc, occlusion: occ };
        let scene = hall_scene {
            user_data: &host as *const FakeHost as *mut c_void,
            intersect: Some(fake_intersect),
            occlusion: if occ.is_some() { Some(fake_occlusion) } else { None },
            background_fn: None,
            materials: mats.as_ptr(),
            material_count: mats.len(),
            lights: lights.as_ptr(),
            light_count: lights.len(),
            ambient: hall_rgb { r: 0.1, g: 0.1, b: 0.1 },
            background: hall_rgb { r: 0.2, g: 0.3, b: 0.4 },
        };
        let primary = hall_ray { origin: hall_vec3 { x: origin.x, y: origin.y, z: 10.0 }, direction: dir, t_max: f32::INFINITY };
        // The padding (`reserved`) starts as garbage: a written result has it 0.
        let sentinel = hall_trace_result { color: hall_rgb { r: 5.0, g: 5.0, b: 5.0 }, reserved: 0xABAB_ABAB, ..hall_trace_result::default() };
        let mut out = sentinel;
        // SAFETY: every pointer is valid for the call.
        let st = unsafe { hall_trace(&settings, &scene, &primary, &mut out) };
        if st == hall_status::Ok {
            let c = out.color;
            prop_assert!(!c.r.is_nan() && !c.g.is_nan() && !c.b.is_nan(), "{out:?}");
            prop_assert!(out.counters.primary == 1);
            prop_assert_eq!(out.reserved, 0);
        } else {
            prop_assert_eq!(out, sentinel);
            prop_assert!(st != hall_status::Panic);
        }
        // The same ray in a batch of three between two good rays: every ray gets a result.
        let good = hall_ray { origin: hall_vec3 { x: 0.0, y: 0.0, z: 10.0 }, direction: hall_vec3 { x: 0.0, y: 0.0, z: -1.0 }, t_max: f32::INFINITY };
        let rays = [good, primary, good];
        let mut results = [sentinel; 3];
        // SAFETY: `rays` and `results` hold 3 elements.
        let bst = unsafe { hall_trace_batch(&settings, &scene, rays.as_ptr(), 3, results.as_mut_ptr()) };
        if results[0] != sentinel {
            // The call was valid: every ray has a result, and the call reports the first failure.
            let first = results.iter().map(|r| r.status).find(|s| *s != hall_status::Ok).unwrap_or(hall_status::Ok);
            prop_assert_eq!(bst, first);
            if results[0].status == hall_status::CallbackFailed {
                // A callback failure stops the batch: every later ray reports it.
                prop_assert!(results.iter().all(|r| r.status == hall_status::CallbackFailed));
            } else {
                prop_assert_eq!(results[1].status, st, "a ray's status in a batch is its status alone");
            }
            for r in &results {
                prop_assert_eq!(r.reserved, 0, "every byte of every result is written");
                if r.status != hall_status::Ok {
                    prop_assert_eq!(r.color, hall_rgb::default());
                }
            }
        } else {
            prop_assert!(results.iter().all(|r| *r == sentinel));
            prop_assert!(bst != hall_status::Ok);
        }
    }
}

#[test]
fn null_arguments_give_null_argument() {
    let s = hall_settings_default();
    let ray = hall_ray::default();
    let mut out = hall_trace_result::default();
    let host = FakeHost {
        hit: None,
        rc: 0,
        occlusion: None,
    };
    let scene = hall_scene {
        user_data: &host as *const FakeHost as *mut c_void,
        intersect: None,
        occlusion: None,
        background_fn: None,
        materials: core::ptr::null(),
        material_count: 0,
        lights: core::ptr::null(),
        light_count: 0,
        ambient: hall_rgb::default(),
        background: hall_rgb::default(),
    };
    // SAFETY: NULLs are allowed and reported.
    unsafe {
        assert_eq!(
            hall_trace(core::ptr::null(), &scene, &ray, &mut out),
            hall_status::NullArgument
        );
        assert_eq!(
            hall_trace(&s, core::ptr::null(), &ray, &mut out),
            hall_status::NullArgument
        );
        assert_eq!(
            hall_trace(&s, &scene, core::ptr::null(), &mut out),
            hall_status::NullArgument
        );
        assert_eq!(
            hall_trace(&s, &scene, &ray, core::ptr::null_mut()),
            hall_status::NullArgument
        );
        // A NULL intersect callback.
        assert_eq!(
            hall_trace(&s, &scene, &ray, &mut out),
            hall_status::NullArgument
        );
        // A material table that is NULL with a non-zero count.
        let bad = hall_scene {
            intersect: Some(fake_intersect),
            material_count: 2,
            ..scene
        };
        assert_eq!(
            hall_trace(&s, &bad, &ray, &mut out),
            hall_status::NullArgument
        );
        assert_eq!(
            hall_trace_batch(&s, &scene, core::ptr::null(), 1, &mut out),
            hall_status::NullArgument
        );
        // An empty batch with NULL arrays is fine.
        let ok = hall_scene {
            intersect: Some(fake_intersect),
            ..scene
        };
        assert_eq!(
            hall_trace_batch(&s, &ok, core::ptr::null(), 0, core::ptr::null_mut()),
            hall_status::Ok
        );
    }
    assert_eq!(out, hall_trace_result::default());
}

#[test]
fn version_is_the_crate_version() {
    // SAFETY: a static NUL-terminated string.
    let v = unsafe { CStr::from_ptr(hall_version()) };
    assert_eq!(v.to_str().unwrap(), env!("CARGO_PKG_VERSION"));
}

#[test]
fn lights_convert_to_c_and_back() {
    use hall::Vec3;
    use hall::light::Falloff;
    let lights = [
        hall::Light::point(Vec3::new(1.0, 2.0, 3.0), hall::Rgb::new(0.5, 0.25, 1.0)),
        hall::Light::Point {
            position: Vec3::new(-4.0, 0.5, 2.0),
            intensity: hall::Rgb::splat(2.0),
            falloff: Falloff::InverseSquare,
        },
        hall::Light::directional(Vec3::new(0.0, 0.6, 0.8), hall::Rgb::WHITE),
    ];
    for l in lights {
        let c = hall_light::from(&l);
        let back = hall::Light::try_from(&c).expect("a valid light converts back");
        match (l, back) {
            (
                hall::Light::Point {
                    position: p,
                    intensity: i,
                    falloff: f,
                },
                hall::Light::Point {
                    position: q,
                    intensity: j,
                    falloff: g,
                },
            ) => assert!(p == q && i == j && f == g, "{l:?} -> {back:?}"),
            (
                hall::Light::Directional {
                    direction: d,
                    intensity: i,
                },
                hall::Light::Directional {
                    direction: e,
                    intensity: j,
                },
            ) => assert!((d - e).length() < 1e-6 && i == j, "{l:?} -> {back:?}"),
            _ => panic!("{l:?} changed kind: {back:?}"),
        }
    }
}
