//! Bad input when preparing, through C beside Rust: a bad material, light, ambient light or
//! background in the tables `hall_scene_new` gets, and bad settings for `hall_tracer_new`, give
//! the Rust problem for the same entry (with its index in the table); what only C can hold (a
//! value outside an enum, a struct size, a NULL table, a count that does not fit, a struct not
//! filled by `hall_settings_init`) gives the header's detail and names the field. Neither call
//! writes its output on failure.
//!
//! The twins are tests/common/c_twins.rs. `cargo test -p hall-tools --test ffi_prepare_problems`.

mod common;
use common::c_host::c_settings;
use common::c_twins::*;
use core::ptr;
use hall::ffi::*;
use hall::{
    Attenuation, Fresnel, Hit, Light, Lights, Material, Materials, Medium, Offset, Problem, Ray,
    Rgb, Scene, Settings, TraceError, Tracer, Vec3,
};

/// `hall_scene_new` on a scene whose rays all miss, with these tables and environment: its
/// status and error.
fn scene_new_with(
    mats: &[hall_material],
    lights: &[hall_light],
    ambient: hall_rgb,
    background: hall_rgb,
) -> (hall_status, hall_error) {
    let d = hall_scene_desc {
        ambient,
        background,
        ..miss_desc(mats, lights)
    };
    let (st, err, _) = new_scene(&d);
    (st, err)
}

// ---------------------------------------------------------------------------------------------
// The scene's tables and environment.

/// A bad material at index 2 fails `hall_scene_new` with the Rust table's problem and index,
/// and `hall_material_validate` with the same problem.
#[test]
fn bad_materials_give_the_rust_problem_for_the_same_entry() {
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
}

/// A material value outside its enum (a Fresnel or attenuation kind, a lobe) has no Rust
/// form: `HALL_DETAIL_MATERIAL_VALUE` naming that field, at that entry.
#[test]
fn material_values_outside_their_enums_name_their_field() {
    let good = Material::matte(Rgb::splat(0.5));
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
}

/// A bad light at index 1 fails `hall_scene_new` with the Rust table's problem and index,
/// and `hall_light_validate` with the same problem.
#[test]
fn bad_lights_give_the_rust_problem_for_the_same_entry() {
    let rgb = Rgb::new;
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
}

/// A light kind or falloff outside its enum has no Rust form: `HALL_DETAIL_LIGHT_VALUE` naming
/// the kind first, then the falloff (which a directional light must hold a known value in too).
#[test]
fn light_values_outside_their_enums_name_their_field() {
    let light = Light::point(Vec3::new(1.0, 2.0, 3.0), Rgb::WHITE);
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
}

/// A scene of tables and an environment (ambient light, background) whose every ray misses.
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

/// A bad ambient light or background: C rejects it when preparing, Rust when tracing (the
/// ambient light for every ray, the background for a ray that escapes), with the same problem.
#[test]
fn a_bad_environment_gives_the_rust_problem() {
    let rgb = Rgb::new;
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
}

/// The description's own fields: a wrong size, a reserved word set, no intersect callback, a
/// NULL table with a count, a count that does not fit, each named.
#[test]
fn bad_scene_desc_fields_name_their_field() {
    let base = miss_desc(&[], &[]);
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

// ---------------------------------------------------------------------------------------------
// The settings.

/// Settings Rust rejects (ε, light ε, a fixed offset, the outside medium's index or
/// attenuation) fail `Tracer::new`, `Tracer::phong` and `hall_tracer_new` for either shader with
/// the same problem, except an outside index of exactly 0, what a zeroed struct holds: C says
/// to fill it with `hall_settings_init`, the more useful answer there.
#[test]
fn bad_settings_give_the_rust_problem_for_both_shaders() {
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
}

/// C settings `c` are rejected with `p` by the twin and by `hall_tracer_new`.
fn assert_rejected(c: &hall_settings, p: Detail) {
    assert_eq!(rust_settings(c), Err(p), "{c:?}");
    let (st, err, _) = new_tracer(Some(c));
    assert_eq!(
        (st, err),
        (
            hall_status::InvalidArgument,
            error(hall_status::InvalidArgument, Some(p))
        ),
        "{c:?}"
    );
}

/// A struct of another size (the 0.3 header's 52 among them), a struct with fields set but not
/// `size`, and one not filled by `hall_settings_init` (an outside index of ±0) are rejected,
/// naming `size` or `outside_ior`.
#[test]
fn settings_of_another_size_or_not_initialized_name_their_field() {
    let d = hall_settings::defaults();
    let struct_size = Detail::from(hall_detail::StructSize).at(hall_field::SettingsSize);
    let size_not_set = Detail::from(hall_detail::SizeNotSet).at(hall_field::SettingsSize);
    let not_initialized =
        Detail::from(hall_detail::SettingsNotInitialized).at(hall_field::SettingsOutsideIor);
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
        // A host that set fields but not `size`: not the defaults, an error naming `size`.
        (
            hall_settings {
                size: 0,
                epsilon: 0.25,
                max_depth: 3,
                ..hall_settings::default()
            },
            size_not_set,
        ),
        (hall_settings { size: 0, ..d }, size_not_set),
        // A zeroed struct with `size` set and only ε filled in: the index it never touched is
        // reported as a struct not filled by hall_settings_init.
        (
            hall_settings {
                size: d.size,
                epsilon: 0.25,
                ..hall_settings::default()
            },
            not_initialized,
        ),
        (
            hall_settings {
                outside_ior: -0.0,
                ..d
            },
            not_initialized,
        ),
    ] {
        assert_rejected(&c, p);
    }
}

/// An offset, bottom, shader or outside attenuation kind outside its enum is rejected with
/// `HALL_DETAIL_SETTINGS_VALUE` naming the field; a negative or non-finite light ε with the
/// Rust problem.
#[test]
fn settings_values_outside_their_ranges_name_their_field() {
    let d = hall_settings::defaults();
    let value = |field| Detail::from(hall_detail::SettingsValue).at(field);
    for (c, p) in [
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
    ] {
        assert_rejected(&c, p);
    }
    for light_epsilon in [-1.0, f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        let c = hall_settings { light_epsilon, ..d };
        assert_rejected(&c, Problem::LightEpsilon.into());
    }
}

/// The defaults, three ways: NULL, a zeroed struct (size 0 and every other byte 0), and
/// `hall_settings_init`'s; the Rust defaults converted to C are `hall_settings_init`'s.
#[test]
fn null_zeroed_and_initialized_settings_are_the_defaults() {
    let d = hall_settings::defaults();
    assert_eq!(rust_settings(&d), Ok((Settings::default(), 0)));
    assert_eq!(c_settings(&Settings::default(), 0), d);
    let zeroed = hall_settings::default();
    assert_eq!(bytes(&zeroed), [0; size_of::<hall_settings>()]);
    for s in [None, Some(&zeroed), Some(&d)] {
        let (st, err, t) = new_tracer(s);
        assert_eq!((st, err), (hall_status::Ok, NO_ERROR));
        assert!(t.is_some());
    }
}

/// ε = 0 and depth 0 are expressible; a depth past the cap is clamped, not rejected.
#[test]
fn zero_epsilon_zero_depth_and_any_depth_are_accepted() {
    let d = hall_settings::defaults();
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
