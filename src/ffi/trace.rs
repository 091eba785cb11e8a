//! The ray-tree evaluator for C: the host's geometry as a struct of callbacks.

use super::{
    arg, guard, hall_attenuation, hall_light, hall_material, hall_rgb, hall_status, hall_terms,
    hall_vec3, out_arg, out_slice_arg, slice_arg,
};
use crate::attenuation::Attenuation;
use crate::color::Rgb;
use crate::light::Light;
use crate::material::Material;
use crate::offset::Offset;
use crate::trace::{
    self, Bottom, Counters, HallShader, Hit, Medium, PhongShader, Ray, Scene, Settings, Shader,
    TraceError, Tracer,
};
use core::cell::Cell;
use core::ffi::c_void;
use glam::Vec3;

/// A ray: origin + t·direction for t in (0, t_max) (a hit reported at exactly t_max is
/// accepted too, see `hall_hit::t`). `direction` is unit length when hall passes a ray to a
/// callback; a primary ray's direction is normalized by hall and its `t_max` ignored.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct hall_ray {
    /// Where the ray starts (scene units).
    pub origin: hall_vec3,
    /// Direction of travel.
    pub direction: hall_vec3,
    /// The largest distance of interest (infinity, or the distance to a light for shadow rays).
    pub t_max: f32,
}

/// What the host's closest-hit callback reports.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct hall_hit {
    /// Distance along the ray, in (0, t_max]. A hit at exactly t_max is accepted, because
    /// intersectors such as Embree treat the far end of the interval as inclusive; a NaN, zero,
    /// negative or infinite distance, or one past t_max, is an invalid hit.
    pub t: f32,
    /// The hit point, computed from the surface where possible (e.g. from barycentrics).
    pub point: hall_vec3,
    /// Geometric normal toward the surface's outside (any length > 0; hall normalizes it).
    pub geometric_normal: hall_vec3,
    /// Shading normal (interpolated), toward the outside (any length > 0; hall normalizes it).
    pub shading_normal: hall_vec3,
    /// Index into the scene's material table.
    pub material: u32,
    /// A bound on the absolute error of each component of `point` (scene units), or 0 when
    /// unknown. With a bound, secondary rays are offset by it (scale invariant); without,
    /// by Wächter & Binder's ulp offset.
    pub error: f32,
}

/// Closest-hit callback: find the closest hit of `*ray` with 0 < t < ray->t_max (t = t_max is
/// also accepted, for intersectors whose interval is inclusive). Return 1 and
/// fill `*hit` on a hit, 0 on a miss, a negative value on failure (the trace then stops with
/// `HALL_STATUS_CALLBACK_FAILED`). `ray` and `hit` are valid only during the call. May be called
/// from several threads at once when the host traces from several threads; must not unwind or
/// longjmp.
pub type hall_intersect_fn = Option<
    unsafe extern "C" fn(user_data: *mut c_void, ray: *const hall_ray, hit: *mut hall_hit) -> i32,
>;

/// Occlusion callback for shadow rays (optional): write to `*transmittance` the light that gets
/// through along `*ray` from t = 0 to ray->t_max: black as soon as an opaque surface is hit
/// (end the query there: an any-hit query), white when nothing is in the way, the product of the
/// filters of transmissive occluders otherwise (`hall_shadow_filter` computes a crossing's
/// filter; shadow rays are not refracted). Return 0 on success, a negative value on failure
/// (`HALL_STATUS_CALLBACK_FAILED`); a positive value is outside the contract and stops the trace
/// with `HALL_STATUS_INVALID_HIT` (it is not a way to say "occluded"). Channels above 1 are
/// taken as 1; a NaN, infinite or negative channel stops the trace with
/// `HALL_STATUS_INVALID_HIT`. When NULL, hall walks the ray with the closest-hit callback.
pub type hall_occlusion_fn = Option<
    unsafe extern "C" fn(
        user_data: *mut c_void,
        ray: *const hall_ray,
        transmittance: *mut hall_rgb,
    ) -> i32,
>;

/// Background callback (optional): write the radiance of a ray leaving the scene in unit
/// direction `direction` to `*radiance` (which holds the scene's `background` color on entry).
/// A NaN, infinite or negative channel stops the trace with `HALL_STATUS_INVALID_HIT`. When
/// NULL, hall uses the scene's `background` color.
pub type hall_background_fn = Option<
    unsafe extern "C" fn(user_data: *mut c_void, direction: hall_vec3, radiance: *mut hall_rgb),
>;

/// The host's scene: callbacks over its geometry with `user_data` passed first, the material
/// table the hits index, the lights and the environment. hall reads it during a call and keeps
/// nothing; the host owns all the memory. `materials` and `lights` may be NULL only when their
/// count is 0.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct hall_scene {
    /// Passed as the first argument of every callback.
    pub user_data: *mut c_void,
    /// Closest hit (required).
    pub intersect: hall_intersect_fn,
    /// Shadow-ray occlusion (optional).
    pub occlusion: hall_occlusion_fn,
    /// Background radiance by direction (optional).
    pub background_fn: hall_background_fn,
    /// The material table hits index into.
    pub materials: *const hall_material,
    /// Number of materials.
    pub material_count: usize,
    /// The lights.
    pub lights: *const hall_light,
    /// Number of lights.
    pub light_count: usize,
    /// Ambient light Ia.
    pub ambient: hall_rgb,
    /// Background radiance when `background_fn` is NULL.
    pub background: hall_rgb,
}

/// How secondary rays start off a surface (`uint32_t` in C).
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum hall_offset {
    /// The hit's error bound when it has one, else Wächter & Binder's ulp offset.
    Robust = 0,
    /// A fixed distance `fixed_offset` along the geometric normal (for comparison; fails at
    /// large coordinates).
    Fixed = 1,
}

/// What a branch cut by depth or ε returns (`uint32_t` in C).
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum hall_bottom {
    /// Black.
    Black = 0,
    /// The background in the branch's direction.
    Background = 1,
    /// The ambient light.
    Ambient = 2,
}

/// The shading step (`uint32_t` in C).
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum hall_shader {
    /// Hall & Greenberg, as each material chooses its Fresnel factors and lobes.
    Hall = 0,
    /// The lecture's assignment equation: Phong lobes, Fresnel at normal incidence.
    Phong = 1,
}

/// The tracer's settings; `hall_settings_default` gives the defaults.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct hall_settings {
    /// Deepest level traced; the primary ray is 0. Capped at 32.
    pub max_depth: u32,
    /// A branch is traced only if its weight is above zero and at least epsilon (≥ 0, finite).
    pub epsilon: f32,
    /// A `hall_offset` value.
    pub offset: u32,
    /// The distance of HALL_OFFSET_FIXED (≥ 0, finite).
    pub fixed_offset: f32,
    /// A `hall_bottom` value.
    pub bottom: u32,
    /// A `hall_shader` value.
    pub shader: u32,
    /// Index of the medium around everything (air 1.00029 by default).
    pub outside_ior: f32,
    /// Attenuation of the outside medium.
    pub outside_attenuation: hall_attenuation,
    /// 0 (the default, and what a zeroed struct holds): the result carries the six terms apart
    /// (`terms`, `first_hit`) and the `background`. 1: the color and counters alone, for a
    /// host that writes no render passes (the same tree and the same color, bit for bit, with
    /// 1–2 % less work); those three fields are then zero. Any other value is
    /// `HALL_STATUS_INVALID_ARGUMENT`.
    pub color_only: u32,
}

/// What a trace did.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct hall_counters {
    /// Primary rays cast.
    pub primary: u64,
    /// Shadow rays cast.
    pub shadow: u64,
    /// Reflected rays cast.
    pub reflection: u64,
    /// Transmitted rays cast.
    pub transmission: u64,
    /// Tree nodes (rays that hit and were shaded).
    pub nodes: u64,
    /// Branches cut by ε.
    pub cut_by_epsilon: u64,
    /// Branches cut by the depth limit.
    pub cut_by_depth: u64,
    /// Sum of the weights of cut branches.
    pub cut_weight: f64,
    /// Deepest level of any ray cast.
    pub deepest: u32,
    /// Always 0.
    pub reserved: u32,
}

impl From<&Counters> for hall_counters {
    fn from(c: &Counters) -> Self {
        hall_counters {
            primary: c.primary,
            shadow: c.shadow,
            reflection: c.reflection,
            transmission: c.transmission,
            nodes: c.nodes,
            cut_by_epsilon: c.cut_by_epsilon,
            cut_by_depth: c.cut_by_depth,
            cut_weight: c.cut_weight,
            deepest: c.deepest,
            reserved: 0,
        }
    }
}

/// The result of tracing one ray.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct hall_trace_result {
    /// The ray's color (linear RGB): the sum of `terms` plus `background` (unless the settings
    /// asked for `color_only`: those are then zero, and the color is the same).
    pub color: hall_rgb,
    /// The six terms summed over the tree, each node's weighted by its path (zero with
    /// `color_only`).
    pub terms: hall_terms,
    /// The six terms of the equation at the first hit (the subtrees as the two
    /// from-other-surfaces terms); zero with `color_only`.
    pub first_hit: hall_terms,
    /// Background seen directly by a primary ray that hit nothing; zero with `color_only`.
    pub background: hall_rgb,
    /// What the trace did.
    pub counters: hall_counters,
    /// This ray's status (in a batch; `HALL_STATUS_OK` from `hall_trace`).
    pub status: hall_status,
    /// Always 0 (it names the struct's tail padding, so that every byte of a result is
    /// written and a host may compare or hash results whole).
    pub reserved: u32,
}

/// Returns the default settings: depth 12, ε = 1/1024, robust offsets (fixed distance 1e-4 if
/// selected), black at the bottom, the Hall shader, air outside, the six terms computed
/// (`color_only` 0).
#[unsafe(no_mangle)]
pub extern "C" fn hall_settings_default() -> hall_settings {
    guard(hall_settings::default(), || {
        let s = Settings::default();
        hall_settings {
            max_depth: s.max_depth,
            epsilon: s.epsilon,
            offset: hall_offset::Robust as u32,
            fixed_offset: 1e-4,
            bottom: hall_bottom::Black as u32,
            shader: hall_shader::Hall as u32,
            outside_ior: s.outside.ior,
            outside_attenuation: hall_attenuation::default(),
            color_only: 0,
        }
    })
}

fn settings_from(s: &hall_settings) -> Result<(Settings, hall_shader, bool), hall_status> {
    let bad = hall_status::InvalidArgument;
    let terms = match s.color_only {
        0 => true,
        1 => false,
        _ => return Err(bad),
    };
    let offset = match s.offset {
        0 => Offset::Robust,
        1 => Offset::Fixed(s.fixed_offset),
        _ => return Err(bad),
    };
    let bottom = match s.bottom {
        0 => Bottom::Black,
        1 => Bottom::Background,
        2 => Bottom::Ambient,
        _ => return Err(bad),
    };
    let shader = match s.shader {
        0 => hall_shader::Hall,
        1 => hall_shader::Phong,
        _ => return Err(bad),
    };
    let attenuation = Attenuation::try_from(&s.outside_attenuation)?;
    if let Attenuation::Exponential(c) | Attenuation::Glassner(c) = attenuation
        && !(c.is_finite() && c.min_channel() >= 0.0)
    {
        return Err(bad);
    }
    let settings = Settings {
        max_depth: s.max_depth,
        epsilon: s.epsilon,
        offset,
        bottom,
        outside: Medium {
            ior: s.outside_ior,
            attenuation,
        },
    };
    settings.validate().map_err(|_| bad)?;
    Ok((settings, shader, terms))
}

/// Lights converted once per call, on the stack when there are few (no allocation for the
/// common case of a single-ray call).
#[allow(clippy::large_enum_variant)]
enum LightBuf {
    Stack([Light; 16], usize),
    Heap(Vec<Light>),
}

impl LightBuf {
    fn new(lights: &[hall_light]) -> Result<Self, hall_status> {
        if lights.len() <= 16 {
            let mut a = [Light::point(Vec3::ZERO, Rgb::BLACK); 16];
            for (d, l) in a.iter_mut().zip(lights) {
                *d = Light::try_from(l)?;
            }
            Ok(LightBuf::Stack(a, lights.len()))
        } else {
            Ok(LightBuf::Heap(
                lights
                    .iter()
                    .map(Light::try_from)
                    .collect::<Result<_, _>>()?,
            ))
        }
    }
    fn as_slice(&self) -> &[Light] {
        match self {
            LightBuf::Stack(a, n) => &a[..*n],
            LightBuf::Heap(v) => v,
        }
    }
}

/// The host's callbacks behind hall's `Scene` trait. A failure latches a status and
/// short-circuits every later callback, so the trace ends quickly.
struct CScene<'a> {
    s: &'a hall_scene,
    materials: &'a [hall_material],
    /// The table converted and validated once (batches); empty: convert per hit (single rays,
    /// where converting a large table per call would cost more than the hits do). An invalid
    /// entry stays an error of the hits that use it, not of the call.
    converted: Vec<Result<Material, hall_status>>,
    lights: LightBuf,
    ambient: Rgb,
    background: Rgb,
    error: Cell<Option<hall_status>>,
}

impl<'a> CScene<'a> {
    /// # Safety
    /// The scene's pointers must be valid for its counts for `'a`.
    unsafe fn new(s: &'a hall_scene) -> Result<Self, hall_status> {
        if s.intersect.is_none() {
            return Err(hall_status::NullArgument);
        }
        // SAFETY: the caller's contract.
        let materials = unsafe { slice_arg(s.materials, s.material_count)? };
        // SAFETY: the caller's contract.
        let lights = unsafe { slice_arg(s.lights, s.light_count)? };
        let ambient = Rgb::from(s.ambient);
        let background = Rgb::from(s.background);
        for c in [ambient, background] {
            if !c.is_finite() || c.min_channel() < 0.0 {
                return Err(hall_status::InvalidArgument);
            }
        }
        Ok(Self {
            s,
            materials,
            converted: Vec::new(),
            lights: LightBuf::new(lights)?,
            ambient,
            background,
            error: Cell::new(None),
        })
    }

    /// Converts the whole material table once, for a batch of rays.
    fn convert_table(&mut self) {
        self.converted = self.materials.iter().map(Material::try_from).collect();
    }

    fn fail(&self, e: hall_status) {
        if self.error.get().is_none() {
            self.error.set(Some(e));
        }
    }

    fn c_ray(r: &Ray) -> hall_ray {
        hall_ray {
            origin: r.origin.into(),
            direction: r.direction.into(),
            t_max: r.t_max,
        }
    }

    /// Checks the host's hit and returns it as hall's, or latches the reason and returns
    /// `None`. The material is copied once, straight from the table into the hit.
    #[inline]
    fn convert_hit(&self, h: &hall_hit, ray: &Ray) -> Option<Hit> {
        let bad = hall_status::InvalidHit;
        let point = Vec3::from(h.point);
        let ng = unit(h.geometric_normal);
        let ns = unit(h.shading_normal);
        let (Some(ng), Some(ns)) = (ng, ns) else {
            self.fail(bad);
            return None;
        };
        if !(h.t > 0.0
            && h.t.is_finite()
            && h.t <= ray.t_max
            && h.error >= 0.0
            && h.error.is_finite()
            && point.is_finite())
        {
            self.fail(bad);
            return None;
        }
        let i = h.material as usize;
        let converted;
        let material = if self.converted.is_empty() {
            match self.materials.get(i).map(Material::try_from) {
                Some(Ok(m)) => {
                    converted = m;
                    &converted
                }
                Some(Err(e)) => {
                    self.fail(e);
                    return None;
                }
                None => {
                    self.fail(bad);
                    return None;
                }
            }
        } else {
            match self.converted.get(i) {
                Some(Ok(m)) => m,
                Some(Err(e)) => {
                    self.fail(*e);
                    return None;
                }
                None => {
                    self.fail(bad);
                    return None;
                }
            }
        };
        Some(Hit {
            t: h.t,
            point,
            geometric_normal: ng,
            shading_normal: ns,
            material: *material,
            error: h.error,
        })
    }
}

impl Scene for CScene<'_> {
    fn intersect(&self, ray: &Ray) -> Option<Hit> {
        if self.error.get().is_some() {
            return None;
        }
        let f = self.s.intersect?;
        let r = Self::c_ray(ray);
        let mut h = hall_hit::default();
        // SAFETY: the host's callback, called as its contract says: `r` and `h` live across it.
        let rc = unsafe { f(self.s.user_data, &r, &mut h) };
        match rc {
            0 => None,
            1 => self.convert_hit(&h, ray),
            x if x < 0 => {
                self.fail(hall_status::CallbackFailed);
                None
            }
            _ => {
                self.fail(hall_status::InvalidHit);
                None
            }
        }
    }

    fn occlusion(&self, ray: &Ray, offset: Offset) -> Rgb {
        if self.error.get().is_some() {
            return Rgb::BLACK;
        }
        let Some(f) = self.s.occlusion else {
            return trace::occlusion_by_closest_hit(self, ray, offset);
        };
        let r = Self::c_ray(ray);
        let mut t = hall_rgb {
            r: 1.0,
            g: 1.0,
            b: 1.0,
        };
        // SAFETY: the host's callback, called as its contract says.
        let rc = unsafe { f(self.s.user_data, &r, &mut t) };
        if rc != 0 {
            self.fail(if rc < 0 {
                hall_status::CallbackFailed
            } else {
                hall_status::InvalidHit
            });
            return Rgb::BLACK;
        }
        let t = Rgb::from(t);
        if !t.is_finite() || t.min_channel() < 0.0 {
            self.fail(hall_status::InvalidHit);
            return Rgb::BLACK;
        }
        t.map(|c| c.min(1.0))
    }

    fn lights(&self) -> &[Light] {
        self.lights.as_slice()
    }

    fn ambient(&self) -> Rgb {
        self.ambient
    }

    fn background(&self, direction: Vec3) -> Rgb {
        let Some(f) = self.s.background_fn else {
            return self.background;
        };
        let mut out = self.s.background;
        // SAFETY: the host's callback, called as its contract says.
        unsafe { f(self.s.user_data, direction.into(), &mut out) };
        let c = Rgb::from(out);
        if !c.is_finite() || c.min_channel() < 0.0 {
            self.fail(hall_status::InvalidHit);
            return Rgb::BLACK;
        }
        c
    }
}

/// Returns the host's normal as a unit vector: unchanged when it already is one (so a host's
/// exact normals are not moved by an ulp), normalized otherwise; `None` for zero or non-finite.
#[inline]
fn unit(n: hall_vec3) -> Option<Vec3> {
    let v = Vec3::from(n);
    let l2 = v.length_squared();
    if (l2 - 1.0).abs() <= 4.0 * f32::EPSILON {
        Some(v)
    } else {
        crate::optics::normalize(v)
    }
}

/// The two tracer monomorphizations, chosen by `hall_settings::shader`.
/// With `!hall_settings::color_only`: whether the six-term breakdowns are computed.
struct AnyTracer {
    tracer: Shaded,
    terms: bool,
}

enum Shaded {
    Hall(Tracer<HallShader>),
    Phong(Tracer<PhongShader>),
}

impl AnyTracer {
    fn new(s: &hall_settings) -> Result<Self, hall_status> {
        let (settings, shader, terms) = settings_from(s)?;
        let map = |_: TraceError| hall_status::InvalidArgument;
        let tracer = match shader {
            hall_shader::Hall => Shaded::Hall(Tracer::new(settings).map_err(map)?),
            hall_shader::Phong => {
                Shaded::Phong(Tracer::with_shader(settings, PhongShader).map_err(map)?)
            }
        };
        Ok(Self { tracer, terms })
    }

    /// Traces `ray` and, on success, writes its result to `*out` (nothing is written on
    /// failure).
    ///
    /// # Safety
    /// `out` must be valid for writes (it may be uninitialized).
    unsafe fn trace_into(
        &self,
        scene: &CScene<'_>,
        ray: &hall_ray,
        out: *mut hall_trace_result,
    ) -> Result<(), hall_status> {
        let tr = match &self.tracer {
            Shaded::Hall(t) => trace_with(t, scene, ray, self.terms),
            Shaded::Phong(t) => trace_with(t, scene, ray, self.terms),
        }?;
        // Field by field, straight from the trace into the caller's memory: building the
        // 272-byte struct and moving it through a `Result` cost two copies per ray, a fifth of
        // what a batch spent at the boundary. Every byte is written, the padding included
        // (`reserved`).
        // SAFETY: `out` is valid for writes (the caller's contract); each field is written
        // through a raw place, so no reference to uninitialized memory is made.
        unsafe {
            match tr {
                Traced::Full(tr) => {
                    (&raw mut (*out).color).write(tr.color.into());
                    (&raw mut (*out).terms).write((&tr.terms).into());
                    (&raw mut (*out).first_hit).write((&tr.first_hit).into());
                    (&raw mut (*out).background).write(tr.background.into());
                    (&raw mut (*out).counters).write((&tr.counters).into());
                }
                Traced::Color(c) => {
                    (&raw mut (*out).color).write(c.color.into());
                    (&raw mut (*out).terms).write(hall_terms::default());
                    (&raw mut (*out).first_hit).write(hall_terms::default());
                    (&raw mut (*out).background).write(hall_rgb::default());
                    (&raw mut (*out).counters).write((&c.counters).into());
                }
            }
            (&raw mut (*out).status).write(hall_status::Ok);
            (&raw mut (*out).reserved).write(0);
        }
        Ok(())
    }
}

/// What [`trace_with`] traced: the whole breakdown, or the color alone.
enum Traced {
    Full(trace::Trace),
    Color(trace::ColorTrace),
}

/// Traces `ray`, for its six terms apart or (without `terms`) for its color alone.
fn trace_with<Sh: Shader>(
    t: &Tracer<Sh>,
    scene: &CScene<'_>,
    ray: &hall_ray,
    terms: bool,
) -> Result<Traced, hall_status> {
    scene.error.set(None);
    let (o, d) = (ray.origin.into(), ray.direction.into());
    let r = if terms {
        t.trace(scene, o, d).map(Traced::Full)
    } else {
        t.trace_color(scene, o, d).map(Traced::Color)
    };
    if let Some(e) = scene.error.get() {
        return Err(e);
    }
    r.map_err(|e| match e {
        TraceError::InvalidHit => hall_status::InvalidHit,
        _ => hall_status::InvalidArgument,
    })
}

/// Traces the ray tree of one primary ray through the host's scene and writes the result.
///
/// Returns `HALL_STATUS_OK`; `HALL_STATUS_NULL_ARGUMENT` (a NULL argument, a NULL `intersect`
/// callback, a NULL table with a non-zero count); `HALL_STATUS_INVALID_ARGUMENT` (bad settings,
/// lights, ambient or background; a ray with a non-finite origin or a zero or non-finite
/// direction); `HALL_STATUS_INVALID_HIT` or `HALL_STATUS_INVALID_MATERIAL` (a callback returned an
/// unusable hit, transmittance or radiance, or a hit indexed an invalid material);
/// `HALL_STATUS_CALLBACK_FAILED`.
/// `*out` is written only on success.
///
/// Thread-safe and re-entrant: hall keeps no state between calls and starts no threads; the
/// callbacks run on the calling thread.
///
/// # Safety
/// Every pointer, and every pointer inside `*scene`, must be NULL or valid for the stated counts
/// for the duration of the call; `out` must not overlap any input; the callbacks must follow
/// their documented contracts.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hall_trace(
    settings: *const hall_settings,
    scene: *const hall_scene,
    ray: *const hall_ray,
    out: *mut hall_trace_result,
) -> hall_status {
    guard(hall_status::Panic, || {
        let r = (|| {
            out_arg(out)?;
            // SAFETY: the caller's contract.
            let (settings, scene, ray) = unsafe { (arg(settings)?, arg(scene)?, arg(ray)?) };
            let tracer = AnyTracer::new(settings)?;
            // SAFETY: the caller's contract.
            let scene = unsafe { CScene::new(scene)? };
            // SAFETY: `out` is checked non-null and aligned, writable by the caller's contract.
            unsafe { tracer.trace_into(&scene, ray, out) }
        })();
        match r {
            Ok(()) => hall_status::Ok,
            Err(e) => e,
        }
    })
}

/// Traces `count` primary rays and writes `results[i]` for every ray.
///
/// A ray that fails (an invalid ray, an unusable hit, an invalid material) does not sink the
/// others: every ray is traced, a failed ray's result is all zero (black) with its own
/// `status`, and the call returns the status of the first failed ray (`HALL_STATUS_OK` when none
/// failed). A callback that reports failure stops the batch: that ray and every later one get
/// `HALL_STATUS_CALLBACK_FAILED` and are not traced (so the call returns it unless an earlier ray
/// failed otherwise). When the call itself is invalid (a NULL or misaligned pointer, bad settings
/// or scene, a count that does not fit, for `rays` or for `results`) it returns that status and
/// writes nothing.
///
/// Thread-safety and the callback contract are those of `hall_trace`; a host may split a frame
/// into batches on its own threads.
///
/// # Safety
/// As `hall_trace`; `rays` and `results` must hold `count` elements (either may be NULL only
/// when `count` is 0) and must not overlap.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hall_trace_batch(
    settings: *const hall_settings,
    scene: *const hall_scene,
    rays: *const hall_ray,
    count: usize,
    results: *mut hall_trace_result,
) -> hall_status {
    guard(hall_status::Panic, || {
        let r = (|| {
            // SAFETY: the caller's contract.
            let (settings, scene) = unsafe { (arg(settings)?, arg(scene)?) };
            // SAFETY: the caller's contract.
            let rays = unsafe { slice_arg(rays, count)? };
            // Checked like `rays`: a count whose results do not fit is rejected before any
            // write (the rays, 28 bytes each, can fit when the 272-byte results do not).
            out_slice_arg(results, count)?;
            let tracer = AnyTracer::new(settings)?;
            // SAFETY: the caller's contract.
            let mut scene = unsafe { CScene::new(scene)? };
            scene.convert_table();
            let mut first = hall_status::Ok;
            let mut stopped = false;
            for (i, ray) in rays.iter().enumerate() {
                // SAFETY: `results` holds `count` writable elements by the caller's contract.
                let out = unsafe { results.add(i) };
                let res = if stopped {
                    Err(hall_status::CallbackFailed)
                } else {
                    // SAFETY: as above.
                    unsafe { tracer.trace_into(&scene, ray, out) }
                };
                if let Err(e) = res {
                    if first == hall_status::Ok {
                        first = e;
                    }
                    if e == hall_status::CallbackFailed {
                        stopped = true;
                    }
                    // SAFETY: as above.
                    unsafe {
                        out.write(hall_trace_result {
                            status: e,
                            ..hall_trace_result::default()
                        });
                    }
                }
            }
            Ok(first)
        })();
        r.unwrap_or_else(|e| e)
    })
}

/// Writes the filter a transmissive occluder applies to a shadow ray crossing its surface at
/// incidence cosine `cos_i` (kst·Fst; black for an opaque material), for hosts that implement
/// the occlusion callback themselves. `entering` is true when the ray enters the material.
///
/// Returns `HALL_STATUS_OK`, `HALL_STATUS_NULL_ARGUMENT`, `HALL_STATUS_INVALID_MATERIAL` or
/// `HALL_STATUS_INVALID_ARGUMENT` (NaN `cos_i`); `*out` is written only on success.
///
/// # Safety
/// `m` must be NULL or readable, `out` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hall_shadow_filter(
    m: *const hall_material,
    cos_i: f32,
    entering: bool,
    out: *mut hall_rgb,
) -> hall_status {
    guard(hall_status::Panic, || {
        let r = (|| {
            out_arg(out)?;
            // SAFETY: the caller's contract.
            let m = Material::try_from(unsafe { arg(m)? })?;
            if cos_i.is_nan() {
                return Err(hall_status::InvalidArgument);
            }
            Ok(trace::shadow_filter(&m, cos_i, entering))
        })();
        match r {
            Ok(c) => {
                // SAFETY: checked non-null and aligned; writable by the caller's contract.
                unsafe { out.write(c.into()) };
                hall_status::Ok
            }
            Err(e) => e,
        }
    })
}

const _: () = {
    assert!(size_of::<hall_ray>() == 28);
    assert!(size_of::<hall_hit>() == 48);
    assert!(size_of::<hall_settings>() == 48);
    assert!(size_of::<hall_counters>() == 72 && align_of::<hall_counters>() == 8);
    assert!(size_of::<hall_trace_result>() == 272);
};
