//! The C entry points, called from Rust with arbitrary float bit patterns, arbitrary enum
//! integers and NULL or valid pointers: no panic escapes (one would abort this process), outputs
//! are untouched on error, and what comes back is what the Rust twin of each entry point gives:
//! the same values bit for bit on success, the same `hall_detail` (a [`Problem`] code), ray kind
//! and depth on failure.
//!
//! The twins are tests/common/c_twins.rs, written from the header's contract, not from
//! `src/ffi`; the C scene callbacks have a Rust [`Scene`] twin that answers every ray as they do.
//!
//! `cargo test -p hall-tools --test ffi` (built by the `tools` package, which has proptest); under
//! Miri the property tests run a handful of cases and the rendered image is a few pixels.

mod common;
#[path = "common/strategies.rs"]
mod strategies;
use common::c_host::c_settings;
use common::c_twins::*;
use core::ffi::{CStr, c_void};
use core::mem::offset_of;
use core::ptr::{self, NonNull};
use hall::ffi::*;
use hall::{
    Attenuation, Fresnel, Hit, Light, Lights, Material, Materials, Medium, Offset, Problem, Ray,
    RayKind, Rgb, Scene, Settings, TraceError, Tracer, Vec3,
};
use proptest::prelude::*;
use strategies::*;

fn ray_kind(k: u32) -> Option<RayKind> {
    Some(match k {
        0 => RayKind::Primary,
        1 => RayKind::Reflection,
        2 => RayKind::Transmission,
        3 => RayKind::Shadow,
        _ => return None,
    })
}

fn primary(origin: Vec3, direction: Vec3) -> hall_ray {
    hall_ray {
        origin: origin.into(),
        direction: direction.into(),
        t_max: f32::INFINITY,
        ..hall_ray::default()
    }
}

// ---------------------------------------------------------------------------------------------
// Pure helpers and local shading beside their Rust twins.

proptest! {
    #![proptest_config(config(3000))]

    #[test]
    fn status_and_detail_str_are_never_null(code in prop_oneof![0u32..100, any::<u32>()]) {
        for p in [hall_status_str(code), hall_detail_str(code), hall_field_str(code), hall_ray_kind_str(code)] {
            prop_assert!(!p.is_null());
            // SAFETY: hall returns a static NUL-terminated string.
            let s = unsafe { CStr::from_ptr(p) }.to_str().unwrap();
            prop_assert!(!s.is_empty());
        }
        // SAFETY: as above.
        let d = unsafe { CStr::from_ptr(hall_detail_str(code)) }.to_str().unwrap();
        match hall_detail::from_code(code) {
            Some(p) => prop_assert_eq!(d, p.description()),
            None if code == 0 => prop_assert_eq!(d, "no detail"),
            None => prop_assert_eq!(d, "unknown detail"),
        }
        // SAFETY: as above.
        let f = unsafe { CStr::from_ptr(hall_field_str(code)) }.to_str().unwrap();
        match hall_field::try_from(code) {
            Ok(field) => {
                prop_assert_eq!(f, field.c_name().to_str().unwrap());
                prop_assert!(f.starts_with("hall_") && f.contains('.'), "{}", f);
            }
            Err(_) if code == 0 => prop_assert_eq!(f, "no field"),
            Err(_) => prop_assert_eq!(f, "unknown field"),
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Preparing: hall_scene_new and hall_tracer_new give the Rust problem for the same entry.

unsafe extern "C" fn miss(_: *mut c_void, _: *const hall_ray, _: *mut hall_hit) -> i32 {
    0
}

fn scene_new_with(
    mats: &[hall_material],
    lights: &[hall_light],
    ambient: hall_rgb,
    background: hall_rgb,
) -> (hall_status, hall_error) {
    let d = desc(
        ptr::null_mut(),
        Some(miss),
        None,
        None,
        mats,
        lights,
        ambient,
        background,
    );
    let (st, err, _) = new_scene(&d);
    (st, err)
}

#[test]
fn bad_tables_give_the_rust_problem_for_the_same_entry() {
    let good = Material::matte(Rgb::splat(0.5));
    let rgb = Rgb::new;
    let bad_materials = [
        Material { ksr: -1.0, ..good },
        Material {
            kst: f32::NAN,
            ..good
        },
        Material {
            kdr: f32::INFINITY,
            ..good
        },
        Material {
            fdr: rgb(0.5, -0.1, 0.5),
            ..good
        },
        Material {
            fdr: rgb(0.5, 0.5, f32::NAN),
            ..good
        },
        Material {
            fsr: Fresnel::Constant(rgb(f32::NAN, 0.0, 0.0)),
            ..good
        },
        Material {
            fst: Fresnel::SchlickF0(rgb(0.0, -1.0, 0.0)),
            ..good
        },
        Material {
            fsr: Fresnel::Conductor {
                eta: rgb(0.0, 1.0, 1.0),
                k: Rgb::WHITE,
            },
            ..good
        },
        Material {
            fsr: Fresnel::Conductor {
                eta: Rgb::WHITE,
                k: rgb(1.0, -1.0, 1.0),
            },
            ..good
        },
        Material { n: -1.0, ..good },
        Material {
            n_t: f32::NAN,
            ..good
        },
        Material { ior: 0.0, ..good },
        Material {
            ior: f32::INFINITY,
            ..good
        },
        Material {
            tr: Attenuation::Exponential(rgb(f32::NAN, 1.0, 1.0)),
            ..good
        },
        Material {
            tt: Attenuation::Glassner(rgb(1.0, 1.0, -1.0)),
            ..good
        },
    ];
    for (i, bad) in bad_materials.iter().enumerate() {
        let rust = Materials::new(vec![good, good, *bad]).unwrap_err();
        assert_eq!(rust.index, 2, "material case {i}");
        let table = [good, good, *bad].map(|m| hall_material::from(&m));
        let (st, err) = scene_new_with(&table, &[], hall_rgb::default(), hall_rgb::default());
        assert_eq!(st, hall_status::InvalidMaterial, "material case {i}");
        assert_eq!(
            err,
            hall_error {
                index: 2,
                ..error(hall_status::InvalidMaterial, Some(rust.problem.into()))
            },
            "material case {i}: {bad:?}"
        );
        let mut err = JUNK_ERROR;
        // SAFETY: a readable material, a writable error.
        assert_eq!(
            unsafe { hall_material_validate(&table[2], &mut err) },
            hall_status::InvalidMaterial
        );
        assert_eq!(
            err,
            error(hall_status::InvalidMaterial, Some(rust.problem.into())),
            "material case {i}"
        );
    }
    // Values outside an enum have no Rust form: MaterialValue, at that entry.
    let g = hall_material::from(&good);
    for (m, field) in [
        (
            hall_material {
                fsr: hall_fresnel { kind: 5, ..g.fsr },
                ..g
            },
            hall_field::MaterialFsrKind,
        ),
        (
            hall_material {
                fst: hall_fresnel {
                    kind: u32::MAX,
                    ..g.fst
                },
                ..g
            },
            hall_field::MaterialFstKind,
        ),
        (
            hall_material {
                tr: hall_attenuation { kind: 3, ..g.tr },
                ..g
            },
            hall_field::MaterialTrKind,
        ),
        (
            hall_material {
                tt: hall_attenuation { kind: 99, ..g.tt },
                ..g
            },
            hall_field::MaterialTtKind,
        ),
        (
            hall_material {
                specular_lobe: 2,
                ..g
            },
            hall_field::MaterialSpecularLobe,
        ),
        (
            hall_material {
                transmission_lobe: u32::MAX,
                ..g
            },
            hall_field::MaterialTransmissionLobe,
        ),
    ] {
        let (st, err) = scene_new_with(&[g, m], &[], hall_rgb::default(), hall_rgb::default());
        assert_eq!(
            (st, err),
            (
                hall_status::InvalidMaterial,
                hall_error {
                    index: 1,
                    ..error(
                        hall_status::InvalidMaterial,
                        Some(Detail::from(hall_detail::MaterialValue).at(field))
                    )
                }
            ),
            "{field:?}"
        );
    }

    let light = Light::point(Vec3::new(1.0, 2.0, 3.0), Rgb::WHITE);
    let bad_lights = [
        Light::point(Vec3::new(f32::NAN, 0.0, 0.0), Rgb::WHITE),
        Light::point(Vec3::new(0.0, f32::INFINITY, 0.0), Rgb::WHITE),
        Light::point(Vec3::ZERO, rgb(1.0, -1.0, 1.0)),
        Light::point(Vec3::ZERO, rgb(f32::INFINITY, 1.0, 1.0)),
        Light::Directional {
            direction: Vec3::ZERO,
            intensity: Rgb::WHITE,
        },
        Light::Directional {
            direction: Vec3::new(f32::NAN, 1.0, 0.0),
            intensity: Rgb::WHITE,
        },
        Light::directional(Vec3::Y, rgb(0.0, 0.0, f32::NAN)),
    ];
    for (i, bad) in bad_lights.iter().enumerate() {
        let rust = Lights::new(vec![light, *bad]).unwrap_err();
        assert_eq!(rust.index, 1, "light case {i}");
        let list = [light, *bad].map(|l| hall_light::from(&l));
        let (st, err) = scene_new_with(&[], &list, hall_rgb::default(), hall_rgb::default());
        assert_eq!(st, hall_status::InvalidArgument, "light case {i}");
        assert_eq!(
            err,
            hall_error {
                index: 1,
                ..error(hall_status::InvalidArgument, Some(rust.problem.into()))
            },
            "light case {i}: {bad:?}"
        );
        let mut err = JUNK_ERROR;
        // SAFETY: a readable light, a writable error.
        assert_eq!(
            unsafe { hall_light_validate(&list[1], &mut err) },
            hall_status::InvalidArgument
        );
        assert_eq!(
            err,
            error(hall_status::InvalidArgument, Some(rust.problem.into())),
            "light case {i}"
        );
    }
    let l = hall_light::from(&light);
    for (bad, field) in [
        (hall_light { kind: 2, ..l }, hall_field::LightKind),
        (
            hall_light {
                kind: u32::MAX,
                ..l
            },
            hall_field::LightKind,
        ),
        (
            hall_light {
                kind: u32::MAX,
                falloff: 9,
                ..l
            },
            hall_field::LightKind,
        ),
        (hall_light { falloff: 2, ..l }, hall_field::LightFalloff),
        (
            hall_light {
                kind: hall_light_kind::Directional as u32,
                falloff: 2,
                ..l
            },
            hall_field::LightFalloff,
        ),
    ] {
        let (st, err) = scene_new_with(&[], &[l, l, bad], hall_rgb::default(), hall_rgb::default());
        assert_eq!(
            (st, err),
            (
                hall_status::InvalidArgument,
                hall_error {
                    index: 2,
                    ..error(
                        hall_status::InvalidArgument,
                        Some(Detail::from(hall_detail::LightValue).at(field))
                    )
                }
            ),
            "{field:?}"
        );
    }

    // The environment: C rejects it when preparing; Rust when tracing (the ambient light for
    // every ray, the background for a ray that escapes), with the same problem.
    struct Empty(Materials, Lights, Rgb, Rgb);
    impl Scene for Empty {
        fn intersect(&self, _: &Ray) -> Option<Hit> {
            None
        }
        fn materials(&self) -> &Materials {
            &self.0
        }
        fn lights(&self) -> &Lights {
            &self.1
        }
        fn ambient(&self) -> Rgb {
            self.2
        }
        fn background(&self, _: Vec3) -> Rgb {
            self.3
        }
    }
    let tracer = Tracer::new(Settings::default()).unwrap();
    for (ambient, background) in [
        (rgb(f32::NAN, 0.0, 0.0), Rgb::BLACK),
        (rgb(0.0, -0.1, 0.0), Rgb::BLACK),
        (Rgb::splat(0.1), rgb(0.0, 0.0, f32::INFINITY)),
        (Rgb::splat(0.1), rgb(-1.0, 0.0, 0.0)),
    ] {
        let scene = Empty(Materials::default(), Lights::default(), ambient, background);
        let e = tracer.trace(&scene, Vec3::ZERO, Vec3::Z).unwrap_err();
        let (st, err) = scene_new_with(&[], &[], ambient.into(), background.into());
        assert_eq!(
            (st, err),
            (
                hall_status::InvalidArgument,
                error(hall_status::InvalidArgument, Some(e.problem().into()))
            ),
            "{ambient:?} {background:?}"
        );
    }
    // The desc's own fields.
    let base = desc(
        ptr::null_mut(),
        Some(miss),
        None,
        None,
        &[],
        &[],
        hall_rgb::default(),
        hall_rgb::default(),
    );
    for (d, want) in [
        (
            hall_scene_desc { size: 0, ..base },
            error(
                hall_status::InvalidArgument,
                Some(Detail::from(hall_detail::StructSize).at(hall_field::SceneDescSize)),
            ),
        ),
        (
            hall_scene_desc {
                size: base.size - 4,
                ..base
            },
            error(
                hall_status::InvalidArgument,
                Some(Detail::from(hall_detail::StructSize).at(hall_field::SceneDescSize)),
            ),
        ),
        (
            hall_scene_desc {
                reserved: 1,
                ..base
            },
            error(
                hall_status::InvalidArgument,
                Some(Detail::from(hall_detail::Reserved).at(hall_field::SceneDescReserved)),
            ),
        ),
        (
            hall_scene_desc {
                intersect: None,
                ..base
            },
            hall_error {
                field: hall_field::SceneDescIntersect as u32,
                ..error(hall_status::NullArgument, None)
            },
        ),
        (
            hall_scene_desc {
                materials: ptr::null(),
                material_count: 1,
                ..base
            },
            hall_error {
                field: hall_field::SceneDescMaterials as u32,
                ..error(hall_status::NullArgument, None)
            },
        ),
        (
            hall_scene_desc {
                lights: ptr::null(),
                light_count: 3,
                ..base
            },
            hall_error {
                field: hall_field::SceneDescLights as u32,
                ..error(hall_status::NullArgument, None)
            },
        ),
        (
            hall_scene_desc {
                material_count: usize::MAX,
                ..base
            },
            error(
                hall_status::InvalidArgument,
                Some(Detail::from(hall_detail::Count).at(hall_field::SceneDescMaterialCount)),
            ),
        ),
        (
            hall_scene_desc {
                light_count: usize::MAX,
                ..base
            },
            error(
                hall_status::InvalidArgument,
                Some(Detail::from(hall_detail::Count).at(hall_field::SceneDescLights)),
            ),
        ),
    ] {
        let (st, err, _) = new_scene(&d);
        assert_eq!((st, err), (want.status, want), "{d:?}");
    }
}

#[test]
fn bad_settings_give_the_rust_problem() {
    let s = Settings::default();
    let bad = [
        Settings { epsilon: -1.0, ..s },
        Settings {
            epsilon: f32::NAN,
            ..s
        },
        Settings {
            epsilon: f32::INFINITY,
            ..s
        },
        Settings {
            light_epsilon: -1.0,
            ..s
        },
        Settings {
            light_epsilon: f32::NAN,
            ..s
        },
        Settings {
            light_epsilon: f32::INFINITY,
            ..s
        },
        Settings {
            light_epsilon: f32::NEG_INFINITY,
            ..s
        },
        Settings {
            offset: Offset::Fixed(-1e-4),
            ..s
        },
        Settings {
            offset: Offset::Fixed(f32::NAN),
            ..s
        },
        Settings {
            offset: Offset::Fixed(f32::INFINITY),
            ..s
        },
        Settings {
            outside: Medium {
                ior: 0.0,
                ..s.outside
            },
            ..s
        },
        Settings {
            outside: Medium {
                ior: f32::NAN,
                ..s.outside
            },
            ..s
        },
        Settings {
            outside: Medium {
                ior: -1.5,
                ..s.outside
            },
            ..s
        },
        Settings {
            outside: Medium {
                attenuation: Attenuation::Exponential(Rgb::new(f32::NAN, 1.0, 1.0)),
                ..s.outside
            },
            ..s
        },
        Settings {
            outside: Medium {
                attenuation: Attenuation::Glassner(Rgb::new(1.0, -1.0, 1.0)),
                ..s.outside
            },
            ..s
        },
    ];
    for (i, b) in bad.iter().enumerate() {
        let problem = b.validate().unwrap_err().problem();
        assert_eq!(
            Tracer::new(*b).unwrap_err(),
            TraceError::InvalidSettings(problem),
            "settings case {i}"
        );
        assert_eq!(
            Tracer::phong(*b).unwrap_err(),
            TraceError::InvalidSettings(problem),
            "settings case {i}"
        );
        // An outside index of exactly 0 is what a zeroed struct holds: C says to fill it with
        // hall_settings_init, the more useful answer there.
        let want = if b.outside.ior == 0.0 {
            Detail::from(hall_detail::SettingsNotInitialized).at(hall_field::SettingsOutsideIor)
        } else {
            problem.into()
        };
        for shader in [0, 1] {
            let c = c_settings(b, shader);
            assert_eq!(rust_settings(&c), Err(want));
            let (st, err, _) = new_tracer(Some(&c));
            assert_eq!(
                (st, err),
                (
                    hall_status::InvalidArgument,
                    error(hall_status::InvalidArgument, Some(want))
                ),
                "settings case {i}: {b:?}"
            );
        }
    }
    // Values only C can hold.
    let d = hall_settings::defaults();
    let value = |field| Detail::from(hall_detail::SettingsValue).at(field);
    let struct_size = Detail::from(hall_detail::StructSize).at(hall_field::SettingsSize);
    for (c, p) in [
        (hall_settings { size: 1, ..d }, struct_size),
        // The 0.3 header's size, which ABI 1 read and ABI 2 does not.
        (hall_settings { size: 52, ..d }, struct_size),
        (
            hall_settings {
                size: d.size + 4,
                ..d
            },
            struct_size,
        ),
        (
            hall_settings { offset: 2, ..d },
            value(hall_field::SettingsOffset),
        ),
        (
            hall_settings { bottom: 3, ..d },
            value(hall_field::SettingsBottom),
        ),
        (
            hall_settings { shader: 2, ..d },
            value(hall_field::SettingsShader),
        ),
        (
            hall_settings {
                light_epsilon: -1.0,
                ..d
            },
            Problem::LightEpsilon.into(),
        ),
        (
            hall_settings {
                light_epsilon: f32::NAN,
                ..d
            },
            Problem::LightEpsilon.into(),
        ),
        (
            hall_settings {
                light_epsilon: f32::INFINITY,
                ..d
            },
            Problem::LightEpsilon.into(),
        ),
        (
            hall_settings {
                light_epsilon: f32::NEG_INFINITY,
                ..d
            },
            Problem::LightEpsilon.into(),
        ),
        (
            hall_settings {
                shader: u32::MAX,
                ..d
            },
            value(hall_field::SettingsShader),
        ),
        (
            hall_settings {
                outside_attenuation: hall_attenuation {
                    kind: 3,
                    ..d.outside_attenuation
                },
                ..d
            },
            value(hall_field::SettingsOutsideAttenuationKind),
        ),
        // A host that set fields but not `size`: not the defaults, an error naming `size`.
        (
            hall_settings {
                size: 0,
                epsilon: 0.25,
                max_depth: 3,
                ..hall_settings::default()
            },
            Detail::from(hall_detail::SizeNotSet).at(hall_field::SettingsSize),
        ),
        (
            hall_settings { size: 0, ..d },
            Detail::from(hall_detail::SizeNotSet).at(hall_field::SettingsSize),
        ),
        // A zeroed struct with `size` set and only ε filled in: the index it never touched is
        // reported as a struct not filled by hall_settings_init.
        (
            hall_settings {
                size: d.size,
                epsilon: 0.25,
                ..hall_settings::default()
            },
            Detail::from(hall_detail::SettingsNotInitialized).at(hall_field::SettingsOutsideIor),
        ),
        (
            hall_settings {
                outside_ior: -0.0,
                ..d
            },
            Detail::from(hall_detail::SettingsNotInitialized).at(hall_field::SettingsOutsideIor),
        ),
    ] {
        assert_eq!(rust_settings(&c), Err(p), "{c:?}");
        let (st, err, _) = new_tracer(Some(&c));
        assert_eq!(
            (st, err),
            (
                hall_status::InvalidArgument,
                error(hall_status::InvalidArgument, Some(p))
            ),
            "{c:?}"
        );
    }
    // The defaults, three ways: NULL, a zeroed struct (size 0 and every other byte 0),
    // hall_settings_init.
    assert_eq!(rust_settings(&d), Ok((Settings::default(), 0)));
    assert_eq!(c_settings(&Settings::default(), 0), d);
    let zeroed = hall_settings::default();
    assert_eq!(bytes(&zeroed), [0; size_of::<hall_settings>()]);
    for s in [None, Some(&zeroed), Some(&d)] {
        let (st, err, t) = new_tracer(s);
        assert_eq!((st, err), (hall_status::Ok, NO_ERROR));
        assert!(t.is_some());
    }
    // ε = 0 and depth 0 are expressible; depth past the cap is clamped, not rejected.
    for s in [
        hall_settings {
            epsilon: 0.0,
            max_depth: 0,
            ..d
        },
        hall_settings {
            max_depth: u32::MAX,
            ..d
        },
    ] {
        assert_eq!(new_tracer(Some(&s)).0, hall_status::Ok);
    }
}

// ---------------------------------------------------------------------------------------------
// Layouts, arguments, versions, conversions.

#[test]
fn layouts_are_the_headers() {
    assert_eq!(size_of::<hall_hit>(), 80);
    assert_eq!(align_of::<hall_hit>(), 4);
    assert_eq!(size_of::<hall_ray>(), 40);
    assert_eq!(align_of::<hall_ray>(), 4);
    assert_eq!(size_of::<hall_trace_result>(), 344);
    assert_eq!(align_of::<hall_trace_result>(), 8);
    assert_eq!(size_of::<hall_error>(), 40);
    assert_eq!(align_of::<hall_error>(), 8);
    assert_eq!(size_of::<hall_settings>(), 64);
    assert_eq!(size_of::<hall_terms>(), 84);
    assert_eq!(size_of::<hall_counters>(), 104);
    // Field by field, so that no padding hides in them (the byte comparisons above rely on it).
    let hit = [
        offset_of!(hall_hit, t),
        offset_of!(hall_hit, point),
        offset_of!(hall_hit, geometric_normal),
        offset_of!(hall_hit, shading_normal),
        offset_of!(hall_hit, material),
        offset_of!(hall_hit, error),
        offset_of!(hall_hit, flags),
        offset_of!(hall_hit, diffuse),
        offset_of!(hall_hit, reserved),
    ];
    assert_eq!(hit, [0, 4, 16, 28, 40, 44, 48, 52, 64]);
    let ray = [
        offset_of!(hall_ray, origin),
        offset_of!(hall_ray, direction),
        offset_of!(hall_ray, t_max),
        offset_of!(hall_ray, kind),
        offset_of!(hall_ray, depth),
        offset_of!(hall_ray, primary),
    ];
    assert_eq!(ray, [0, 12, 24, 28, 32, 36]);
    let err = [
        offset_of!(hall_error, status),
        offset_of!(hall_error, detail),
        offset_of!(hall_error, ray_kind),
        offset_of!(hall_error, depth),
        offset_of!(hall_error, index),
        offset_of!(hall_error, field),
        offset_of!(hall_error, material),
        offset_of!(hall_error, material_count),
        offset_of!(hall_error, reserved),
    ];
    assert_eq!(err, [0, 4, 8, 12, 16, 24, 28, 32, 36]);
    let res = [
        offset_of!(hall_trace_result, color),
        offset_of!(hall_trace_result, terms),
        offset_of!(hall_trace_result, first_hit),
        offset_of!(hall_trace_result, background),
        offset_of!(hall_trace_result, counters),
        offset_of!(hall_trace_result, first_distance),
        offset_of!(hall_trace_result, first_normal),
        offset_of!(hall_trace_result, first_material),
        offset_of!(hall_trace_result, status),
        offset_of!(hall_trace_result, detail),
        offset_of!(hall_trace_result, ray_kind),
        offset_of!(hall_trace_result, depth),
        offset_of!(hall_trace_result, reserved),
    ];
    assert_eq!(
        res,
        [0, 12, 96, 180, 192, 296, 300, 312, 316, 320, 324, 328, 332]
    );
    assert_eq!(
        (
            offset_of!(hall_counters, cut_by_budget),
            offset_of!(hall_counters, cut_weight),
            offset_of!(hall_counters, cut_bound),
            offset_of!(hall_counters, over_budget),
            offset_of!(hall_counters, deepest),
            offset_of!(hall_counters, splits),
            offset_of!(hall_counters, missed_inside)
        ),
        (56, 64, 72, 80, 88, 92, 96)
    );
    assert_eq!(hall_hit_flag::Diffuse as u32, 1);
    for k in [
        RayKind::Primary,
        RayKind::Reflection,
        RayKind::Transmission,
        RayKind::Shadow,
    ] {
        assert_eq!(ray_kind(k as u32), Some(k));
    }
}

#[test]
fn null_arguments_give_null_argument_and_write_nothing() {
    let ct = new_tracer(None).2.unwrap();
    let d = desc(
        ptr::null_mut(),
        Some(miss),
        None,
        None,
        &[],
        &[],
        hall_rgb::default(),
        hall_rgb::default(),
    );
    let cs = new_scene(&d).2.unwrap();
    let ray = primary(Vec3::ZERO, Vec3::Z);
    let sentinel = hall_trace_result {
        reserved: [0xABAB_ABAB; 3],
        color: hall_rgb {
            r: 2.0,
            g: 2.0,
            b: 2.0,
        },
        ..hall_trace_result::default()
    };
    let mut out = sentinel;
    let (t, s) = (ct.0 as *const hall_tracer, cs.0 as *const hall_scene);
    let null_err = error(hall_status::NullArgument, None);
    // SAFETY: every pointer is NULL or valid for the call; NULLs are reported.
    unsafe {
        let mut err = JUNK_ERROR;
        let mut tracer = NonNull::<hall_tracer>::dangling().as_ptr();
        assert_eq!(
            hall_tracer_new(ptr::null(), ptr::null_mut(), &mut err),
            hall_status::NullArgument
        );
        assert_eq!(err, null_err);
        assert_eq!(
            hall_tracer_new(ptr::null(), &mut tracer, ptr::null_mut()),
            hall_status::Ok
        );
        hall_tracer_free(tracer);
        hall_tracer_free(ptr::null_mut());
        let mut scene = NonNull::<hall_scene>::dangling().as_ptr();
        err = JUNK_ERROR;
        assert_eq!(
            hall_scene_new(ptr::null(), &mut scene, &mut err),
            hall_status::NullArgument
        );
        assert_eq!(err, null_err);
        assert_eq!(scene, NonNull::dangling().as_ptr());
        assert_eq!(
            hall_scene_new(&d, ptr::null_mut(), ptr::null_mut()),
            hall_status::NullArgument
        );
        hall_scene_free(ptr::null_mut());
        assert_eq!(hall_scene_bytes(ptr::null()), 0);

        for (tr, sc, r, o) in [
            (
                ptr::null(),
                s,
                &ray as *const hall_ray,
                &mut out as *mut hall_trace_result,
            ),
            (t, ptr::null(), &ray, &mut out),
            (t, s, ptr::null(), &mut out),
            (t, s, &ray, ptr::null_mut()),
        ] {
            err = JUNK_ERROR;
            assert_eq!(
                hall_trace(tr, sc, r, o, &mut err),
                hall_status::NullArgument
            );
            assert_eq!(err, null_err);
        }
        assert!(bytes(&out) == bytes(&sentinel));
        let mut results = [sentinel; 2];
        let mut colors = [hall_rgb::default(); 2];
        for (tr, sc, r, o) in [
            (
                ptr::null(),
                s,
                &ray as *const hall_ray,
                results.as_mut_ptr(),
            ),
            (t, ptr::null(), &ray, results.as_mut_ptr()),
            (t, s, ptr::null(), results.as_mut_ptr()),
            (t, s, &ray, ptr::null_mut()),
        ] {
            err = JUNK_ERROR;
            assert_eq!(
                hall_trace_batch(tr, sc, r, 1, o, &mut err),
                hall_status::NullArgument
            );
            assert_eq!(err, null_err);
            err = JUNK_ERROR;
            let c = if o.is_null() {
                ptr::null_mut()
            } else {
                colors.as_mut_ptr()
            };
            assert_eq!(
                hall_trace_colors(tr, sc, r, 1, c, ptr::null_mut(), &mut err),
                hall_status::NullArgument
            );
            assert_eq!(err, null_err);
        }
        // Counts that do not fit are rejected before anything is written.
        let rays = [ray, ray];
        err = JUNK_ERROR;
        assert_eq!(
            hall_trace_batch(
                t,
                s,
                rays.as_ptr(),
                usize::MAX,
                results.as_mut_ptr(),
                &mut err
            ),
            hall_status::InvalidArgument
        );
        assert_eq!(err.status, hall_status::InvalidArgument);
        assert_eq!(
            hall_trace_colors(
                t,
                s,
                rays.as_ptr(),
                usize::MAX / 4,
                colors.as_mut_ptr(),
                ptr::null_mut(),
                ptr::null_mut()
            ),
            hall_status::InvalidArgument
        );
        assert!(results.iter().all(|r| bytes(r) == bytes(&sentinel)));
        assert!(colors.iter().all(|c| *c == hall_rgb::default()));
        // A misaligned output is rejected, not written.
        let mut raw = [0u8; 2 * size_of::<hall_trace_result>() + 8];
        let misaligned = raw.as_mut_ptr().add(1).cast::<hall_trace_result>();
        assert_eq!(
            hall_trace_batch(t, s, rays.as_ptr(), 1, misaligned, ptr::null_mut()),
            hall_status::InvalidArgument
        );
        assert!(raw.iter().all(|&b| b == 0));
        // An empty batch with NULL arrays is fine, and so is a NULL statuses array.
        err = JUNK_ERROR;
        assert_eq!(
            hall_trace_batch(t, s, ptr::null(), 0, ptr::null_mut(), &mut err),
            hall_status::Ok
        );
        assert_eq!(err, NO_ERROR);
        assert_eq!(
            hall_trace_colors(
                t,
                s,
                ptr::null(),
                0,
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut()
            ),
            hall_status::Ok
        );
        assert_eq!(
            hall_trace_colors(
                t,
                s,
                rays.as_ptr(),
                2,
                colors.as_mut_ptr(),
                ptr::null_mut(),
                ptr::null_mut()
            ),
            hall_status::Ok
        );
        // And the NULL `error` is allowed everywhere.
        assert_eq!(
            hall_trace(t, s, &ray, &mut out, ptr::null_mut()),
            hall_status::Ok
        );
    }
}

#[test]
fn scene_bytes_counts_the_prepared_tables() {
    let m = hall_material::from(&Material::plastic(Rgb::new(0.3, 0.2, 0.1)));
    let l = hall_light::from(&Light::point(Vec3::Y, Rgb::WHITE));
    let n = if cfg!(miri) { 20 } else { 1000 };
    // The arrays outlive the descs that point into them.
    let (one, table, lights) = ([m], vec![m; n], [l, l]);
    let small = desc(
        ptr::null_mut(),
        Some(miss),
        None,
        None,
        &one,
        &lights[..1],
        hall_rgb::default(),
        hall_rgb::default(),
    );
    let large = desc(
        ptr::null_mut(),
        Some(miss),
        None,
        None,
        &table,
        &lights,
        hall_rgb::default(),
        hall_rgb::default(),
    );
    let (a, b) = (new_scene(&small).2.unwrap(), new_scene(&large).2.unwrap());
    // SAFETY: live scenes.
    let (a, b) = unsafe { (hall_scene_bytes(a.0), hall_scene_bytes(b.0)) };
    assert!(a >= size_of::<Material>() + size_of::<Light>(), "{a}");
    assert_eq!(b - a, (n - 1) * size_of::<Material>() + size_of::<Light>());
}

/// hall's version, from its manifest: this file is built by the `tools` package, whose own
/// `CARGO_PKG_VERSION` is not hall's.
fn manifest_version() -> &'static str {
    include_str!("../Cargo.toml")
        .lines()
        .find_map(|l| l.strip_prefix("version = \"")?.strip_suffix('"'))
        .expect("Cargo.toml's package version")
}

#[test]
fn version_is_the_crate_version() {
    // SAFETY: a static NUL-terminated string.
    let v = unsafe { CStr::from_ptr(hall_version()) };
    assert_eq!(v.to_str().unwrap(), manifest_version());
    assert_eq!(hall_abi_version(), HALL_ABI_VERSION);
    assert_eq!(HALL_ABI_VERSION, 2);
    for s in 0..=7 {
        // SAFETY: as above.
        let name = unsafe { CStr::from_ptr(hall_status_str(s)) }
            .to_str()
            .unwrap();
        assert_ne!(name, "unknown status", "{s}");
    }
    // SAFETY: as above.
    assert_eq!(
        unsafe { CStr::from_ptr(hall_status_str(8)) }
            .to_str()
            .unwrap(),
        "unknown status"
    );
}

/// `hall_settings_init` writes the defaults, `size` included, into a struct of this header's
/// size and writes nothing for any other size; the defaults are the Rust ones.
#[test]
fn settings_init_writes_the_defaults_at_this_headers_size_only() {
    let d = hall_settings::defaults();
    assert_eq!(d.size as usize, size_of::<hall_settings>());
    assert_eq!(rust_settings(&d), Ok((Settings::default(), 0)));
    assert_eq!(d.bands, hall::settings::DEFAULT_BANDS);
    assert_eq!(d.light_epsilon, hall::settings::DEFAULT_LIGHT_EPSILON);

    let sentinel = hall_settings {
        size: 0xABAB_ABAB,
        bands: 0xABAB_ABAB,
        ..d
    };
    let mut s = sentinel;
    assert_eq!(
        unsafe { hall_settings_init(&mut s, size_of::<hall_settings>()) },
        hall_status::Ok
    );
    assert_eq!(s, d);
    // 52 was the 0.3 header's size, which ABI 2 no longer reads.
    for bad in [
        0,
        1,
        52,
        size_of::<hall_settings>() - 4,
        size_of::<hall_settings>() + 4,
    ] {
        let mut s = sentinel;
        assert_eq!(
            unsafe { hall_settings_init(&mut s, bad) },
            hall_status::InvalidArgument
        );
        assert_eq!(s, sentinel, "size {bad}: untouched");
    }
    assert_eq!(
        unsafe { hall_settings_init(core::ptr::null_mut(), size_of::<hall_settings>()) },
        hall_status::NullArgument
    );
}
