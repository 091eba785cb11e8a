//! The Rust twins of the C ABI's structs and calls, for the tests that call the C entry points
//! from Rust (tests/ffi_*.rs) and compare them with the Rust API.
//!
//! The twins are written from the header's contract, not from `src/ffi`: the C structs are read
//! into Rust values by this file's own readers ([`rust_material`], [`rust_light`],
//! [`rust_settings`], [`rust_hit`]), a failure is described as the header says C reports it
//! ([`Detail`], [`error`], [`c_error`]), and a trace as `hall_trace` writes it ([`c_result`]).
//! The calls ([`new_tracer`], [`new_scene`], [`trace`], [`trace_batch`], [`trace_colors`]) start
//! from outputs no call writes ([`JUNK_ERROR`], [`unwritten`]), so that a test sees whether a
//! call wrote them.

use core::ffi::c_void;
use core::ptr::{self, NonNull};
use hall::ffi::*;
use hall::{
    Attenuation, Bottom, Falloff, Fresnel, Hit, Light, Material, Medium, Offset, Problem, Settings,
    SpecularLobe, Trace, TraceError, TransmissionLobe, Vec3,
};

// ---------------------------------------------------------------------------------------------
// Bits and bytes.

/// The bytes of a value of a type with no padding (every C struct compared this way has its
/// spare room named `reserved`; `layouts_are_the_headers` in tests/ffi_abi.rs holds the layouts
/// to that).
pub fn bytes<T: Copy>(t: &T) -> &[u8] {
    // SAFETY: `t` is a live, initialized `T` of a padding-free type, viewed as its bytes.
    unsafe { core::slice::from_raw_parts((t as *const T).cast::<u8>(), size_of::<T>()) }
}

/// The bits of `x`, with every NaN as one value: Rust leaves a NaN's sign and payload
/// unspecified (x86 makes them the same every time, Miri picks them at random), and hall's
/// contract for a NaN is only that it is NaN. So the twins are compared bit for bit everywhere
/// else.
pub fn canon(x: f32) -> u32 {
    if x.is_nan() {
        f32::NAN.to_bits()
    } else {
        x.to_bits()
    }
}

pub fn bits3(v: Vec3) -> [u32; 3] {
    v.to_array().map(canon)
}

pub fn rgb_bits(c: hall_rgb) -> [u32; 3] {
    [canon(c.r), canon(c.g), canon(c.b)]
}

// ---------------------------------------------------------------------------------------------
// Errors as C reports them.

/// A `hall_error` that no call writes: a call that reports must overwrite all of it.
pub const JUNK_ERROR: hall_error = hall_error {
    status: hall_status::Panic,
    detail: 9999,
    ray_kind: 77,
    depth: 77,
    index: 12345,
    field: 77,
    material: 77,
    material_count: 77,
    reserved: 77,
};

/// What a successful call writes to its `hall_error`.
pub const NO_ERROR: hall_error = hall_error {
    status: hall_status::Ok,
    detail: 0,
    ray_kind: 0,
    depth: 0,
    index: u64::MAX,
    field: 0,
    material: 0,
    material_count: 0,
    reserved: 0,
};

/// A check that failed as a `hall_error` reports it: the detail, the field it is about (0:
/// none), and for `HALL_DETAIL_MATERIAL_ID` the index the hit named and the table's size.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Detail {
    pub detail: hall_detail,
    pub field: u32,
    pub material: (u32, u32),
}

impl Detail {
    /// The same check, about `field`.
    pub fn at(self, field: hall_field) -> Self {
        Detail {
            field: field as u32,
            ..self
        }
    }
}

impl From<hall_detail> for Detail {
    fn from(detail: hall_detail) -> Self {
        Detail {
            detail,
            field: 0,
            material: (0, 0),
        }
    }
}

/// A Rust problem as the header says C reports it: a material index past the table names
/// `hall_hit.material` and carries the index and the table's size.
impl From<Problem> for Detail {
    fn from(p: Problem) -> Self {
        let d = Detail::from(hall_detail::from(p));
        match p {
            Problem::MaterialId { index, count } => Detail {
                material: (index, count),
                ..d.at(hall_field::HitMaterial)
            },
            _ => d,
        }
    }
}

/// The `hall_error` of a call that failed with `status` and `detail` (no ray, no index).
pub fn error(status: hall_status, detail: Option<Detail>) -> hall_error {
    match detail {
        Some(d) => hall_error {
            status,
            detail: d.detail.code(),
            field: d.field,
            material: d.material.0,
            material_count: d.material.1,
            ..NO_ERROR
        },
        None => hall_error { status, ..NO_ERROR },
    }
}

/// The `hall_error` of a Rust trace error.
pub fn c_error(e: &TraceError) -> hall_error {
    match *e {
        TraceError::InvalidHit {
            problem,
            kind,
            depth,
        } => hall_error {
            ray_kind: kind as u32,
            depth,
            ..error(hall_status::InvalidHit, Some(problem.into()))
        },
        TraceError::InvalidSettings(p)
        | TraceError::InvalidRay(p)
        | TraceError::InvalidScene(p) => error(hall_status::InvalidArgument, Some(p.into())),
    }
}

// ---------------------------------------------------------------------------------------------
// The C structs as Rust reads them.

pub fn rust_fresnel(f: &hall_fresnel) -> Option<Fresnel> {
    Some(match f.kind {
        0 => Fresnel::Constant(f.color.into()),
        1 => Fresnel::Schlick,
        2 => Fresnel::SchlickF0(f.color.into()),
        3 => Fresnel::Dielectric,
        4 => Fresnel::Conductor {
            eta: f.eta.into(),
            k: f.k.into(),
        },
        _ => return None,
    })
}

pub fn rust_attenuation(a: &hall_attenuation) -> Option<Attenuation> {
    Some(match a.kind {
        0 => Attenuation::None,
        1 => Attenuation::Exponential(a.value.into()),
        2 => Attenuation::Glassner(a.value.into()),
        _ => return None,
    })
}

/// A C material as Rust reads it: [`hall_detail::MaterialValue`] for a value outside its enum,
/// naming the first such field in the struct's order, else what [`Material::validate`] says.
pub fn rust_material(m: &hall_material) -> Result<Material, Detail> {
    let value = |field| Detail::from(hall_detail::MaterialValue).at(field);
    let mat = Material {
        ksr: m.ksr,
        kst: m.kst,
        kdr: m.kdr,
        fsr: rust_fresnel(&m.fsr).ok_or(value(hall_field::MaterialFsrKind))?,
        fst: rust_fresnel(&m.fst).ok_or(value(hall_field::MaterialFstKind))?,
        fdr: m.fdr.into(),
        n: m.n,
        n_t: m.n_t,
        ior: m.ior,
        tr: rust_attenuation(&m.tr).ok_or(value(hall_field::MaterialTrKind))?,
        tt: rust_attenuation(&m.tt).ok_or(value(hall_field::MaterialTtKind))?,
        specular_lobe: match m.specular_lobe {
            0 => SpecularLobe::HalfVector,
            1 => SpecularLobe::Phong,
            _ => return Err(value(hall_field::MaterialSpecularLobe)),
        },
        transmission_lobe: match m.transmission_lobe {
            0 => TransmissionLobe::HalfVector,
            1 => TransmissionLobe::Phong,
            _ => return Err(value(hall_field::MaterialTransmissionLobe)),
        },
        dispersion: hall::Dispersion::None,
    };
    mat.validate()?;
    Ok(mat)
}

/// A C light as Rust reads it: [`hall_detail::LightValue`] naming `kind` for an unknown kind,
/// then `falloff` for an unknown falloff (a directional light has none, but the field must hold
/// a known value), else what [`Light::validate`] says.
pub fn rust_light(l: &hall_light) -> Result<Light, Detail> {
    let value = |field| Detail::from(hall_detail::LightValue).at(field);
    if l.kind > 1 {
        return Err(value(hall_field::LightKind));
    }
    let falloff = match l.falloff {
        0 => Falloff::None,
        1 => Falloff::InverseSquare,
        _ => return Err(value(hall_field::LightFalloff)),
    };
    let light = match l.kind {
        0 => Light::Point {
            position: l.vector.into(),
            intensity: l.intensity.into(),
            falloff,
        },
        _ => Light::directional(l.vector.into(), l.intensity.into()),
    };
    light.validate()?;
    Ok(light)
}

/// C settings as Rust reads them, with the shader (0 Hall, 1 Phong): `size` 0 is the defaults
/// when every other byte is 0 too ([`hall_detail::SizeNotSet`] otherwise), an `outside_ior` of
/// 0 is a struct not filled by `hall_settings_init`
/// ([`hall_detail::SettingsNotInitialized`]), an enum value outside its enum names its field.
pub fn rust_settings(s: &hall_settings) -> Result<(Settings, u32), Detail> {
    match s.size as usize {
        0 if bytes(s).iter().all(|&b| b == 0) => return Ok((Settings::default(), 0)),
        0 => return Err(Detail::from(hall_detail::SizeNotSet).at(hall_field::SettingsSize)),
        n if n == size_of::<hall_settings>() => {}
        _ => return Err(Detail::from(hall_detail::StructSize).at(hall_field::SettingsSize)),
    }
    if s.outside_ior == 0.0 {
        return Err(
            Detail::from(hall_detail::SettingsNotInitialized).at(hall_field::SettingsOutsideIor)
        );
    }
    let value = |field| Detail::from(hall_detail::SettingsValue).at(field);
    let offset = match s.offset {
        0 => Offset::Robust,
        1 => Offset::Fixed(s.fixed_offset),
        _ => return Err(value(hall_field::SettingsOffset)),
    };
    let bottom = match s.bottom {
        0 => Bottom::Black,
        1 => Bottom::Background,
        2 => Bottom::Ambient,
        _ => return Err(value(hall_field::SettingsBottom)),
    };
    if s.shader > 1 {
        return Err(value(hall_field::SettingsShader));
    }
    let error_unit = match s.error_unit {
        0 => hall::ErrorUnit::Linear,
        1 => hall::ErrorUnit::Srgb8,
        _ => return Err(value(hall_field::SettingsErrorUnit)),
    };
    let settings = Settings {
        max_depth: s.max_depth,
        epsilon: s.epsilon,
        offset,
        bottom,
        outside: Medium {
            ior: s.outside_ior,
            attenuation: rust_attenuation(&s.outside_attenuation)
                .ok_or(value(hall_field::SettingsOutsideAttenuationKind))?,
        },
        ray_budget: s.ray_budget,
        bands: s.bands,
        light_epsilon: s.light_epsilon,
        error_budget: s.error_budget,
        error_unit,
    };
    settings.validate().map_err(|e| e.problem())?;
    Ok((settings, s.shader))
}

/// A C hit as Rust reads it: [`hall_detail::HitFlags`] for an unknown flag bit and
/// [`hall_detail::Reserved`] for a non-zero reserved word (which a Rust hit cannot express),
/// the override only with `HALL_HIT_FLAG_DIFFUSE`.
pub fn rust_hit(h: &hall_hit) -> Result<Hit, Detail> {
    let diffuse_flag = hall_hit_flag::Diffuse as u32;
    if h.flags & !diffuse_flag != 0 {
        return Err(Detail::from(hall_detail::HitFlags).at(hall_field::HitFlags));
    }
    if h.reserved != [0; 4] {
        return Err(Detail::from(hall_detail::Reserved).at(hall_field::HitReserved));
    }
    Ok(Hit {
        t: h.t,
        point: h.point.into(),
        geometric_normal: h.geometric_normal.into(),
        shading_normal: h.shading_normal.into(),
        error: h.error,
        material: h.material,
        diffuse: (h.flags & diffuse_flag != 0).then(|| h.diffuse.into()),
    })
}

// ---------------------------------------------------------------------------------------------
// Results as C writes them.

/// What `hall_trace` writes for a Rust trace.
pub fn c_result(t: &Trace) -> hall_trace_result {
    let (first_distance, first_normal, first_material) = match t.first {
        Some(f) => (f.t, f.normal.into(), f.material),
        None => (0.0, hall_vec3::default(), u32::MAX),
    };
    hall_trace_result {
        color: t.color.into(),
        terms: (&t.terms).into(),
        first_hit: (&t.first_hit).into(),
        background: t.background.into(),
        counters: (&t.counters).into(),
        first_distance,
        first_normal,
        first_material,
        status: hall_status::Ok,
        detail: 0,
        ray_kind: 0,
        depth: 0,
        reserved: [0; 3],
    }
}

/// What a batch writes for a failed ray.
pub fn c_failure(e: &hall_error) -> hall_trace_result {
    hall_trace_result {
        first_material: u32::MAX,
        status: e.status,
        detail: e.detail,
        ray_kind: e.ray_kind,
        depth: e.depth,
        ..hall_trace_result::default()
    }
}

/// A result no call writes: its padding (`reserved`) is garbage, which every written result has
/// 0, so a call that wrote it is seen whatever it wrote.
pub fn unwritten() -> hall_trace_result {
    hall_trace_result {
        reserved: [0xABAB_ABAB; 3],
        ..hall_trace_result::default()
    }
}

// ---------------------------------------------------------------------------------------------
// Owned C objects (freed on drop, so Miri's leak check sees every one freed) and the calls.

pub struct CTracer(pub *mut hall_tracer);

impl Drop for CTracer {
    fn drop(&mut self) {
        // SAFETY: a tracer from hall_tracer_new, freed once.
        unsafe { hall_tracer_free(self.0) };
    }
}

pub struct CScene(pub *mut hall_scene);

impl Drop for CScene {
    fn drop(&mut self) {
        // SAFETY: a scene from hall_scene_new, freed once.
        unsafe { hall_scene_free(self.0) };
    }
}

/// `hall_tracer_new`: its status, its error, and the tracer on success. On failure the
/// out-pointer must be untouched.
pub fn new_tracer(settings: Option<&hall_settings>) -> (hall_status, hall_error, Option<CTracer>) {
    let sentinel = NonNull::<hall_tracer>::dangling().as_ptr();
    let mut out = sentinel;
    let mut err = JUNK_ERROR;
    let p = settings.map_or(ptr::null(), |s| s as *const hall_settings);
    // SAFETY: every pointer is NULL or valid for the call.
    let st = unsafe { hall_tracer_new(p, &mut out, &mut err) };
    if st == hall_status::Ok {
        assert_ne!(out, sentinel);
        (st, err, Some(CTracer(out)))
    } else {
        assert_eq!(out, sentinel, "a failed hall_tracer_new wrote its output");
        (st, err, None)
    }
}

/// `hall_scene_new`, as [`new_tracer`].
pub fn new_scene(desc: &hall_scene_desc) -> (hall_status, hall_error, Option<CScene>) {
    let sentinel = NonNull::<hall_scene>::dangling().as_ptr();
    let mut out = sentinel;
    let mut err = JUNK_ERROR;
    // SAFETY: `desc` and its tables are valid for the call; the callbacks and user data outlive
    // the scene (each caller keeps them alive until the CScene drops).
    let st = unsafe { hall_scene_new(desc, &mut out, &mut err) };
    if st == hall_status::Ok {
        assert_ne!(out, sentinel);
        (st, err, Some(CScene(out)))
    } else {
        assert_eq!(out, sentinel, "a failed hall_scene_new wrote its output");
        (st, err, None)
    }
}

/// A scene description with these callbacks, tables and environment (no dispersion table).
#[allow(clippy::too_many_arguments)]
pub fn desc(
    user_data: *mut c_void,
    intersect: hall_intersect_fn,
    occlusion: hall_occlusion_fn,
    background_fn: hall_background_fn,
    materials: &[hall_material],
    lights: &[hall_light],
    ambient: hall_rgb,
    background: hall_rgb,
) -> hall_scene_desc {
    hall_scene_desc {
        size: size_of::<hall_scene_desc>() as u32,
        reserved: 0,
        user_data,
        intersect,
        occlusion,
        background_fn,
        materials: materials.as_ptr(),
        material_count: materials.len(),
        lights: lights.as_ptr(),
        light_count: lights.len(),
        ambient,
        background,
        dispersions: core::ptr::null(),
    }
}

/// An intersect callback that misses every ray.
pub unsafe extern "C" fn miss(_: *mut c_void, _: *const hall_ray, _: *mut hall_hit) -> i32 {
    0
}

/// The description of a scene whose every ray misses ([`miss`], no user data, no occlusion or
/// background callback, a black environment), with these tables.
pub fn miss_desc(materials: &[hall_material], lights: &[hall_light]) -> hall_scene_desc {
    desc(
        ptr::null_mut(),
        Some(miss),
        None,
        None,
        materials,
        lights,
        hall_rgb::default(),
        hall_rgb::default(),
    )
}

/// `hall_trace`: status, error, result.
pub fn trace(
    t: &CTracer,
    s: &CScene,
    ray: &hall_ray,
    sentinel: hall_trace_result,
) -> (hall_status, hall_error, hall_trace_result) {
    let mut out = sentinel;
    let mut err = JUNK_ERROR;
    // SAFETY: live tracer and scene; `ray`, `out` and `err` are valid for the call.
    let st = unsafe { hall_trace(t.0, s.0, ray, &mut out, &mut err) };
    (st, err, out)
}

/// `hall_trace_batch`: status, error, results.
pub fn trace_batch(
    t: &CTracer,
    s: &CScene,
    rays: &[hall_ray],
    sentinel: hall_trace_result,
) -> (hall_status, hall_error, Vec<hall_trace_result>) {
    let mut out = vec![sentinel; rays.len()];
    let mut err = JUNK_ERROR;
    // SAFETY: live tracer and scene; `rays` and `out` hold `rays.len()` elements.
    let st = unsafe {
        hall_trace_batch(
            t.0,
            s.0,
            rays.as_ptr(),
            rays.len(),
            out.as_mut_ptr(),
            &mut err,
        )
    };
    (st, err, out)
}

/// `hall_trace_colors` with statuses: status, error, colors, statuses.
pub fn trace_colors(
    t: &CTracer,
    s: &CScene,
    rays: &[hall_ray],
) -> (hall_status, hall_error, Vec<hall_rgb>, Vec<hall_status>) {
    let junk = hall_rgb {
        r: 7.0,
        g: 7.0,
        b: 7.0,
    };
    let mut colors = vec![junk; rays.len()];
    let mut statuses = vec![hall_status::Panic; rays.len()];
    let mut err = JUNK_ERROR;
    // SAFETY: live tracer and scene; every array holds `rays.len()` elements.
    let st = unsafe {
        hall_trace_colors(
            t.0,
            s.0,
            rays.as_ptr(),
            rays.len(),
            colors.as_mut_ptr(),
            statuses.as_mut_ptr(),
            &mut err,
        )
    };
    (st, err, colors, statuses)
}
