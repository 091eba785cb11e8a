//! The ABI's shape and its argument checks, called from Rust: the structs' layouts, the
//! versions, the status, detail, field and ray-kind strings, `hall_settings_init`'s struct
//! sizes, `hall_scene_bytes`, and every call given NULL pointers, counts that do not fit or a
//! misaligned output: a documented status, and no output written.
//!
//! The twins are tests/common/c_twins.rs. `cargo test -p hall-tools --test ffi_abi` (built by
//! the `tools` package, which has proptest); under Miri the property runs a handful of cases.

mod common;
#[path = "common/strategies.rs"]
mod strategies;
use common::c_host::c_ray;
use common::c_twins::*;
use core::ffi::CStr;
use core::mem::offset_of;
use core::ptr::{self, NonNull};
use hall::ffi::*;
use hall::{Light, Material, RayKind, Rgb, Settings, Vec3};
use proptest::prelude::*;
use strategies::*;

/// A ray kind as the header numbers them.
fn ray_kind(k: u32) -> Option<RayKind> {
    Some(match k {
        0 => RayKind::Primary,
        1 => RayKind::Reflection,
        2 => RayKind::Transmission,
        3 => RayKind::Shadow,
        _ => return None,
    })
}

proptest! {
    #![proptest_config(config(3000))]

    /// `hall_status_str`, `hall_detail_str`, `hall_field_str` and `hall_ray_kind_str` never
    /// return NULL or an empty string, for any code: a detail's string is its description, a
    /// field's its C name (`hall_struct.field`), and 0 and unknown codes say so.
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

/// The C structs' sizes, alignments and field offsets are the header's, with no padding, and
/// the ray kinds' numbers are `hall_ray_kind`'s.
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
    assert_eq!(size_of::<hall_settings>(), 68);
    assert_eq!(size_of::<hall_terms>(), 84);
    assert_eq!(size_of::<hall_counters>(), 104);
    // Field by field, so that no padding hides in them (the twins' byte comparisons, `bytes`, rely on it).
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

// ---------------------------------------------------------------------------------------------
// NULL pointers, counts that do not fit, misaligned outputs.

/// A result no call writes, for the calls given bad arguments: a color of 2 and garbage padding.
fn sentinel() -> hall_trace_result {
    hall_trace_result {
        color: hall_rgb {
            r: 2.0,
            g: 2.0,
            b: 2.0,
        },
        ..unwritten()
    }
}

/// The default tracer and a scene whose every ray misses, for the trace calls to be given bad
/// arguments beside them.
fn tracer_and_scene() -> (CTracer, CScene) {
    let ct = new_tracer(None).2.unwrap();
    let cs = new_scene(&miss_desc(&[], &[])).2.unwrap();
    (ct, cs)
}

/// `hall_tracer_new` and `hall_scene_new` with a NULL output or description give
/// `HALL_STATUS_NULL_ARGUMENT` and write no object; NULL settings are the defaults and a NULL
/// error is allowed; freeing NULL does nothing, and a NULL scene has 0 bytes.
#[test]
fn null_arguments_to_the_constructors_give_null_argument_and_write_nothing() {
    let d = miss_desc(&[], &[]);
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
    }
}

/// `hall_trace` with a NULL tracer, scene, ray or result gives `HALL_STATUS_NULL_ARGUMENT`,
/// writes its error and not its result.
#[test]
fn null_arguments_to_hall_trace_give_null_argument_and_write_nothing() {
    let (ct, cs) = tracer_and_scene();
    let (t, s) = (ct.0 as *const hall_tracer, cs.0 as *const hall_scene);
    let ray = c_ray(Vec3::ZERO, Vec3::Z);
    let mut out = sentinel();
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
        let mut err = JUNK_ERROR;
        // SAFETY: every pointer is NULL or valid for the call; NULLs are reported.
        let st = unsafe { hall_trace(tr, sc, r, o, &mut err) };
        assert_eq!(st, hall_status::NullArgument);
        assert_eq!(err, error(hall_status::NullArgument, None));
    }
    assert!(bytes(&out) == bytes(&sentinel()));
}

/// `hall_trace_batch` and `hall_trace_colors` with a NULL tracer, scene, rays or output give
/// `HALL_STATUS_NULL_ARGUMENT`, write their error and no result or color.
#[test]
fn null_arguments_to_the_batch_calls_give_null_argument_and_write_nothing() {
    let (ct, cs) = tracer_and_scene();
    let (t, s) = (ct.0 as *const hall_tracer, cs.0 as *const hall_scene);
    let ray = c_ray(Vec3::ZERO, Vec3::Z);
    let null_err = error(hall_status::NullArgument, None);
    let mut results = [sentinel(); 2];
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
        let c = if o.is_null() {
            ptr::null_mut()
        } else {
            colors.as_mut_ptr()
        };
        let mut err = JUNK_ERROR;
        // SAFETY: every pointer is NULL or valid for one ray; NULLs are reported.
        unsafe {
            assert_eq!(
                hall_trace_batch(tr, sc, r, 1, o, &mut err),
                hall_status::NullArgument
            );
            assert_eq!(err, null_err);
            err = JUNK_ERROR;
            assert_eq!(
                hall_trace_colors(tr, sc, r, 1, c, ptr::null_mut(), &mut err),
                hall_status::NullArgument
            );
            assert_eq!(err, null_err);
        }
    }
    assert!(results.iter().all(|r| bytes(r) == bytes(&sentinel())));
    assert!(colors.iter().all(|c| *c == hall_rgb::default()));
}

/// A ray count whose arrays would not fit in memory is rejected with
/// `HALL_STATUS_INVALID_ARGUMENT` before anything is written.
#[test]
fn counts_that_do_not_fit_are_rejected_before_anything_is_written() {
    let (ct, cs) = tracer_and_scene();
    let (t, s) = (ct.0 as *const hall_tracer, cs.0 as *const hall_scene);
    let ray = c_ray(Vec3::ZERO, Vec3::Z);
    let rays = [ray, ray];
    let mut results = [sentinel(); 2];
    let mut colors = [hall_rgb::default(); 2];
    let mut err = JUNK_ERROR;
    // SAFETY: the counts are rejected before any array is read or written.
    unsafe {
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
    }
    assert!(results.iter().all(|r| bytes(r) == bytes(&sentinel())));
    assert!(colors.iter().all(|c| *c == hall_rgb::default()));
}

/// A results array not aligned for `hall_trace_result` is rejected with
/// `HALL_STATUS_INVALID_ARGUMENT`, not written.
#[test]
fn a_misaligned_output_is_rejected_unwritten() {
    let (ct, cs) = tracer_and_scene();
    let rays = [c_ray(Vec3::ZERO, Vec3::Z); 2];
    let mut raw = [0u8; 2 * size_of::<hall_trace_result>() + 8];
    // SAFETY: `raw` has room for one result at offset 1; hall rejects it before writing.
    unsafe {
        let misaligned = raw.as_mut_ptr().add(1).cast::<hall_trace_result>();
        assert_eq!(
            hall_trace_batch(ct.0, cs.0, rays.as_ptr(), 1, misaligned, ptr::null_mut()),
            hall_status::InvalidArgument
        );
    }
    assert!(raw.iter().all(|&b| b == 0));
}

/// An empty batch with NULL arrays is fine, and so are a NULL statuses array and a NULL
/// `error` (a successful call's error reads "no error").
#[test]
fn empty_batches_and_null_optional_outputs_are_accepted() {
    let (ct, cs) = tracer_and_scene();
    let (t, s) = (ct.0 as *const hall_tracer, cs.0 as *const hall_scene);
    let ray = c_ray(Vec3::ZERO, Vec3::Z);
    let rays = [ray, ray];
    let mut colors = [hall_rgb::default(); 2];
    let mut out = sentinel();
    let mut err = JUNK_ERROR;
    // SAFETY: every pointer is NULL (allowed here) or valid for the count.
    unsafe {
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

/// `hall_scene_bytes` counts at least the prepared tables, and exactly their growth.
#[test]
fn scene_bytes_counts_the_prepared_tables() {
    let m = hall_material::from(&Material::plastic(Rgb::new(0.3, 0.2, 0.1)));
    let l = hall_light::from(&Light::point(Vec3::Y, Rgb::WHITE));
    let n = if cfg!(miri) { 20 } else { 1000 };
    // The arrays outlive the descs that point into them.
    let (one, table, lights) = ([m], vec![m; n], [l, l]);
    let (small, large) = (miss_desc(&one, &lights[..1]), miss_desc(&table, &lights));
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

/// `hall_version` is the crate's version, the ABI version is 2, and the statuses 0–7 have
/// names (8 is unknown).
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
