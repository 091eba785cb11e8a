//! The model's C functions beside their Rust twins, on arbitrary input (float bit patterns,
//! enum integers, NULL or valid output pointers): the vector and Fresnel helpers, the material
//! presets and the material and light checks, local shading and the shadow filter, and the
//! materials and lights converted to C and back. Every call gives the Rust function's value bit
//! for bit (NaN as one value, [`canon`]), or the status and `hall_detail` of the Rust twin's
//! problem with its output untouched; no panic escapes (one would abort this process).
//!
//! The twins are tests/common/c_twins.rs. `cargo test -p hall-tools --test ffi_model` (built by
//! the `tools` package, which has proptest); under Miri the property tests run a handful of
//! cases.

mod common;
#[path = "common/strategies.rs"]
mod strategies;
use common::c_twins::*;
use core::ptr;
use glam::DVec3;
use hall::ffi::*;
use hall::shapes;
use hall::{
    Attenuation, Falloff, Fresnel, Light, Material, Rgb, SpecularLobe, TransmissionLobe, Vec3,
};
use proptest::prelude::*;
use strategies::*;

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
    #![proptest_config(config(3000))]

    /// `hall_half_vector`, `hall_reflect`, `hall_refract` and `hall_transmission_half_vector`
    /// are `hall::optics`' functions of the normalized inputs, bit for bit (the zero vector for
    /// input that does not normalize); a refraction that does not exist, or a NULL output,
    /// writes nothing.
    #[test]
    fn vector_helpers_never_panic_and_keep_their_promises(v in any_vec3(), l in any_vec3(), n in any_vec3(), eta_i in any_f32(), eta_t in any_f32(), null in any::<bool>()) {
        use hall::optics::{self, normalize};
        let (rv, rl, rn) = (Vec3::from(v), Vec3::from(l), Vec3::from(n));
        let h = hall_half_vector(v, l);
        prop_assert!(finite3(h));
        prop_assert!(len(h) == 0.0 || (len(h) - 1.0).abs() < 1e-5);
        let twin = match (normalize(rv), normalize(rl)) {
            (Some(a), Some(b)) => optics::half_vector(a, b),
            _ => Vec3::ZERO,
        };
        prop_assert_eq!(bits3(h.into()), bits3(twin));
        let r = hall_reflect(v, n);
        if modest(v) && modest(n) {
            prop_assert!(finite3(r));
        }
        let twin = normalize(rn).map_or(Vec3::ZERO, |n| optics::reflect(rv, n));
        if rv.abs().max_element() <= 1e30 || !rv.is_finite() || twin == Vec3::ZERO {
            prop_assert_eq!(bits3(r.into()), bits3(twin));
        } else {
            // Beyond 1e30 hall reflects v scaled by a power of two (the direct formula would
            // overflow near FLT_MAX): finite, of |v|'s length, along the f64 reflection, with a
            // component that no float holds (|v| above FLT_MAX) saturated at ±FLT_MAX.
            let (v64, n64) = (rv.as_dvec3(), normalize(rn).unwrap().as_dvec3());
            let max = f64::from(f32::MAX);
            let want = (2.0 * n64.dot(v64) * n64 - v64).clamp(DVec3::splat(-max), DVec3::splat(max));
            let got = Vec3::from(r).as_dvec3();
            prop_assert!(finite3(r));
            prop_assert!((got - want).length() <= 1e-6 * v64.length(), "{:?} vs {:?}", got, want);
        }
        let mut t = SENTINEL_VEC;
        let out: *mut hall_vec3 = if null { ptr::null_mut() } else { &mut t };
        // SAFETY: `out` is NULL or points to a writable hall_vec3.
        let ok = unsafe { hall_refract(v, n, eta_i, eta_t, out) };
        prop_assert!(ok <= 1, "{ok}");
        let ok = ok == 1;
        let twin = normalize(rv).zip(normalize(rn)).and_then(|(v, n)| optics::refract(v, n, eta_i, eta_t));
        if ok {
            prop_assert!(!null);
            prop_assert!(finite3(t) && (len(t) - 1.0).abs() < 1e-4, "{t:?}");
            prop_assert_eq!(Some(bits3(t.into())), twin.map(bits3));
        } else {
            prop_assert_eq!(t, SENTINEL_VEC);
            prop_assert!(null || twin.is_none());
        }
        let mut hp = SENTINEL_VEC;
        let out: *mut hall_vec3 = if null { ptr::null_mut() } else { &mut hp };
        // SAFETY: as above.
        let ok = unsafe { hall_transmission_half_vector(v, l, eta_i, eta_t, out) };
        prop_assert!(ok <= 1, "{ok}");
        let ok = ok == 1;
        let twin = normalize(rv).zip(normalize(rl)).and_then(|(v, l)| optics::transmission_half_vector(v, l, eta_i, eta_t));
        if ok {
            prop_assert!(finite3(hp) && (len(hp) - 1.0).abs() < 1e-4, "{hp:?}");
            prop_assert_eq!(Some(bits3(hp.into())), twin.map(bits3));
        } else {
            prop_assert_eq!(hp, SENTINEL_VEC);
            prop_assert!(null || twin.is_none());
        }
    }

    /// The Fresnel helpers are `hall::fresnel`'s functions, bit for bit, and in [0, 1] for any
    /// cosine that is not NaN.
    #[test]
    fn fresnel_helpers_stay_in_unit_interval_for_finite_input(c in any_f32(), a in any_f32(), b in any_f32(), k in any_f32()) {
        use hall::fresnel;
        let pairs = [
            (hall_fresnel_dielectric(c, a, b), fresnel::fresnel_dielectric(c, a, b)),
            (hall_fresnel_schlick_dielectric(c, a, b), fresnel::fresnel_schlick_dielectric(c, a, b)),
            (hall_fresnel_conductor(c, a, b, k), fresnel::fresnel_conductor(c, a, b, k)),
            (hall_fresnel_schlick(c, a), fresnel::fresnel_schlick(c, a)),
        ];
        for (f, twin) in pairs {
            prop_assert_eq!(canon(f), canon(twin));
        }
        for (f, _) in &pairs[..3] {
            if c.is_nan() {
                continue; // NaN in, NaN out (documented for pure helpers)
            }
            prop_assert!((0.0..=1.0).contains(f), "{f} for cos {c}, {a}, {b}, {k}");
        }
        if c.is_finite() && (0.0..=1.0).contains(&a) {
            let f = hall_fresnel_schlick(c, a);
            prop_assert!((0.0..=1.0).contains(&f));
        }
    }

    /// A preset is a valid material (an unknown preset or a NULL output writes nothing), and
    /// `hall_material_validate` and `hall_light_validate` give the Rust twin's answer: its
    /// problem as the detail, and on success the material or light `TryFrom` gives.
    #[test]
    fn presets_are_valid_and_the_checks_give_the_rust_problem(preset in any::<u32>(), color in any_rgb(), m in any_material(), l in any_light(), null in any::<bool>()) {
        let mut out = hall_material { ksr: 77.0, ..hall_material::default() };
        let before = out;
        let p: *mut hall_material = if null { ptr::null_mut() } else { &mut out };
        // SAFETY: `p` is NULL or writable.
        let st = unsafe { hall_material_preset(preset, color, p) };
        if st == hall_status::Ok {
            // SAFETY: a valid material; `error` may be NULL.
            prop_assert_eq!(unsafe { hall_material_validate(&out, ptr::null_mut()) }, hall_status::Ok);
            prop_assert!(rust_material(&out).is_ok());
        } else {
            prop_assert_eq!(out, before);
            prop_assert!(matches!(st, hall_status::NullArgument | hall_status::InvalidArgument));
        }
        // The C check gives the Rust twin's answer, with its problem as the detail.
        let mut err = JUNK_ERROR;
        // SAFETY: a readable material, a writable error.
        let st = unsafe { hall_material_validate(&m, &mut err) };
        match rust_material(&m) {
            Ok(rm) => {
                prop_assert_eq!(st, hall_status::Ok);
                prop_assert_eq!(err, NO_ERROR);
                // The C conversion gives the same material.
                prop_assert_eq!(Material::try_from(&m), Ok(rm));
            }
            Err(p) => {
                prop_assert_eq!(st, hall_status::InvalidMaterial);
                prop_assert_eq!(err, error(hall_status::InvalidMaterial, Some(p)));
            }
        }
        let mut err = JUNK_ERROR;
        // SAFETY: a readable light, a writable error.
        let st = unsafe { hall_light_validate(&l, &mut err) };
        match rust_light(&l) {
            Ok(rl) => {
                prop_assert_eq!(st, hall_status::Ok);
                prop_assert_eq!(err, NO_ERROR);
                prop_assert_eq!(Light::try_from(&l), Ok(rl));
            }
            Err(p) => {
                prop_assert_eq!(st, hall_status::InvalidArgument);
                prop_assert_eq!(err, error(hall_status::InvalidArgument, Some(p)));
            }
        }
        // SAFETY: NULL is allowed.
        unsafe {
            let mut err = JUNK_ERROR;
            prop_assert_eq!(hall_material_validate(ptr::null(), &mut err), hall_status::NullArgument);
            prop_assert_eq!(err, error(hall_status::NullArgument, None));
            prop_assert_eq!(hall_light_validate(ptr::null(), ptr::null_mut()), hall_status::NullArgument);
        }
    }

    /// `hall_shading_geometry_facing` and `hall_shade_local` give `ShadingGeometry::facing`'s
    /// and `shade_local`'s values bit for bit, their checks in the header's order, and write
    /// nothing when a check fails or a count does not fit.
    #[test]
    fn local_shading_matches_rust_and_writes_only_on_success(
        m in any_material(),
        v in any_vec3(), n in any_vec3(), eta_o in any_f32(), eta_in in any_f32(),
        p in any_vec3(),
        lights in proptest::collection::vec(any_light(), 0..5),
        vis in proptest::collection::vec(any_rgb(), 5),
        use_vis in any::<bool>(), ambient in any_rgb(), null_lights in any::<bool>(),
    ) {
        use hall::optics::normalize;
        let mut g = hall_shading_geometry::default();
        // SAFETY: `g` is writable.
        let st = unsafe { hall_shading_geometry_facing(v, n, eta_o, eta_in, &mut g) };
        let index_ok = |e: f32| e > 0.0 && e.is_finite();
        match (normalize(v.into()), normalize(n.into())) {
            (Some(rv), Some(rn)) if index_ok(eta_o) && index_ok(eta_in) => {
                prop_assert_eq!(st, hall_status::Ok);
                let twin = hall::ShadingGeometry::facing(rv, rn, eta_o, eta_in);
                prop_assert_eq!(bits3(g.n.into()), bits3(twin.n));
                prop_assert_eq!(bits3(g.v.into()), bits3(twin.v));
                prop_assert_eq!((g.eta_v.to_bits(), g.eta_t.to_bits()), (twin.eta_v.to_bits(), twin.eta_t.to_bits()));
            }
            _ => {
                prop_assert_eq!(g, hall_shading_geometry::default());
                prop_assert_eq!(st, hall_status::InvalidArgument);
                g = hall_shading_geometry { n: hall_vec3 { x: 0.0, y: 0.0, z: 1.0 }, v, eta_v: eta_o, eta_t: eta_in };
            }
        }
        let sentinel = hall_terms { ambient: hall_rgb { r: 9.0, g: 9.0, b: 9.0 }, ..hall_terms::default() };
        let mut out = sentinel;
        let lp = if null_lights { ptr::null() } else { lights.as_ptr() };
        let vp = if use_vis { vis.as_ptr() } else { ptr::null() };
        // SAFETY: every pointer is NULL or valid for `lights.len()` elements.
        let st = unsafe { hall_shade_local(&m, &g, p, lp, lights.len(), vp, ambient, &mut out) };
        // The Rust twin, its checks in the header's order.
        let twin = (|| -> Result<hall_terms, hall_status> {
            let arg = hall_status::InvalidArgument;
            if null_lights && !lights.is_empty() {
                return Err(hall_status::NullArgument);
            }
            let rm = rust_material(&m).map_err(|_| hall_status::InvalidMaterial)?;
            let (gn, gv) = (normalize(g.n.into()).ok_or(arg)?, normalize(g.v.into()).ok_or(arg)?);
            if gn.dot(gv) < 0.0 || !index_ok(g.eta_v) || !index_ok(g.eta_t) {
                return Err(arg);
            }
            let geo = hall::ShadingGeometry { n: gn, v: gv, eta_v: g.eta_v, eta_t: g.eta_t };
            let (rp, ia) = (Vec3::from(p), Rgb::from(ambient));
            if !rp.is_finite() || !ia.is_finite() || ia.min_channel() < 0.0 {
                return Err(arg);
            }
            let (mut samples, mut visible) = (Vec::new(), Vec::new());
            for (j, l) in lights.iter().enumerate() {
                let light = rust_light(l).map_err(|_| arg)?;
                let vj = if use_vis { Rgb::from(vis[j]) } else { Rgb::WHITE };
                if !vj.is_finite() || vj.min_channel() < 0.0 {
                    return Err(arg);
                }
                if let Some(s) = light.sample(rp) {
                    samples.push(s);
                    visible.push(vj);
                }
            }
            Ok((&hall::shading::shade_local(&rm, &geo, &samples, &visible, ia)).into())
        })();
        match twin {
            Ok(t) => {
                prop_assert_eq!(st, hall_status::Ok);
                prop_assert!(bytes(&out) == bytes(&t), "c {out:?}\nrust {t:?}");
                let t = out.total;
                prop_assert!(!t.r.is_nan() && !t.g.is_nan() && !t.b.is_nan(), "{out:?}");
                prop_assert!(t.r >= 0.0 && t.g >= 0.0 && t.b >= 0.0);
            }
            Err(s) => {
                prop_assert_eq!(st, s);
                prop_assert_eq!(out, sentinel);
            }
        }
        // Counts that do not fit.
        let mut out2 = sentinel;
        // SAFETY: the count is rejected before any read.
        let st = unsafe { hall_shade_local(&m, &g, p, lights.as_ptr(), usize::MAX, ptr::null(), ambient, &mut out2) };
        prop_assert!(matches!(st, hall_status::InvalidArgument | hall_status::InvalidMaterial));
        prop_assert_eq!(out2, sentinel);
    }

    /// `hall_shadow_filter` is `hall::scene::shadow_filter` bit for bit, or the status of the
    /// first bad argument (NULL output, bad material, NaN cosine, `entering` not 0 or 1) with
    /// nothing written.
    #[test]
    fn shadow_filter_matches_rust(m in any_material(), cos in any_f32(), entering in prop_oneof![0u32..2, any::<u32>()], null in any::<bool>()) {
        let sentinel = hall_rgb { r: 3.0, g: 3.0, b: 3.0 };
        let mut out = sentinel;
        let p: *mut hall_rgb = if null { ptr::null_mut() } else { &mut out };
        // SAFETY: `m` is readable; `p` NULL or writable.
        let st = unsafe { hall_shadow_filter(&m, cos, entering, p) };
        let twin = if null {
            Err(hall_status::NullArgument)
        } else {
            match rust_material(&m) {
                Err(_) => Err(hall_status::InvalidMaterial),
                Ok(_) if cos.is_nan() || entering > 1 => Err(hall_status::InvalidArgument),
                Ok(rm) => Ok(hall::scene::shadow_filter(&rm, cos, entering == 1)),
            }
        };
        match twin {
            Ok(c) => {
                prop_assert_eq!(st, hall_status::Ok);
                prop_assert_eq!(rgb_bits(out), rgb_bits(c.into()));
            }
            Err(s) => {
                prop_assert_eq!(st, s);
                prop_assert_eq!(out, sentinel);
            }
        }
    }
}

/// A Rust light converted to C converts back to itself (a directional light's direction within
/// 1e-6, since it is normalized), and the C twin reads it the same way.
#[test]
fn lights_convert_to_c_and_back() {
    let lights = [
        Light::point(Vec3::new(1.0, 2.0, 3.0), Rgb::new(0.5, 0.25, 1.0)),
        Light::Point {
            position: Vec3::new(-4.0, 0.5, 2.0),
            intensity: Rgb::splat(2.0),
            falloff: Falloff::InverseSquare,
        },
        Light::directional(Vec3::new(0.0, 0.6, 0.8), Rgb::WHITE),
    ];
    for l in lights {
        let c = hall_light::from(&l);
        let back = Light::try_from(&c).expect("a valid light converts back");
        assert_eq!(rust_light(&c), Ok(back));
        match (l, back) {
            (
                Light::Point {
                    position: p,
                    intensity: i,
                    falloff: f,
                },
                Light::Point {
                    position: q,
                    intensity: j,
                    falloff: g,
                },
            ) => assert!(p == q && i == j && f == g, "{l:?} -> {back:?}"),
            (
                Light::Directional {
                    direction: d,
                    intensity: i,
                },
                Light::Directional {
                    direction: e,
                    intensity: j,
                },
            ) => assert!((d - e).length() < 1e-6 && i == j, "{l:?} -> {back:?}"),
            _ => panic!("{l:?} changed kind: {back:?}"),
        }
    }
}

/// Every preset and example-scene material converted to C converts back to itself and the C
/// twin reads it the same way; every C preset is a material the twin accepts.
#[test]
fn materials_convert_to_c_and_back() {
    let mut all = vec![
        Material::matte(Rgb::new(0.2, 0.4, 0.6)),
        Material::plastic(Rgb::new(0.7, 0.1, 0.1)),
        Material::mirror(),
        Material::gold(),
        Material::aluminium(),
        Material::glass(),
        Material::water(),
        Material::diamond(),
        Material::dielectric(1.4, Attenuation::Glassner(Rgb::new(0.1, 0.2, 0.3))),
    ];
    all.extend(shapes::default_scene(1.0).0.materials.as_slice());
    all.extend(shapes::glass_scene(1.0).0.materials.as_slice());
    all.push(Material {
        specular_lobe: SpecularLobe::Phong,
        transmission_lobe: TransmissionLobe::Phong,
        fst: Fresnel::SchlickF0(Rgb::splat(0.3)),
        ..Material::glass()
    });
    for m in all {
        let c = hall_material::from(&m);
        assert_eq!(Material::try_from(&c), Ok(m));
        assert_eq!(rust_material(&c), Ok(m));
    }
    for p in 0..8 {
        let mut c = hall_material::default();
        // SAFETY: writable.
        assert_eq!(
            unsafe {
                hall_material_preset(
                    p,
                    hall_rgb {
                        r: 0.5,
                        g: 0.5,
                        b: 0.5,
                    },
                    &mut c,
                )
            },
            hall_status::Ok
        );
        assert!(rust_material(&c).is_ok(), "preset {p}");
    }
}
