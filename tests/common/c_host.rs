//! A Rust scene behind the C ABI's callbacks, called from Rust: the scene is passed as
//! `user_data`, every ray the callbacks see is checked ([`RayCheck`]), and a panic in a callback
//! is caught and recorded (it must not unwind into hall).

use super::host::RayCheck;
use core::cell::Cell;
use core::ffi::c_void;
use core::marker::PhantomData;
use core::ptr::null_mut;
use hall::ffi::*;
use hall::{Bottom, Hit, Lights, Materials, Offset, Ray, RayKind, Scene, Settings, Vec3};
use std::panic::{AssertUnwindSafe, catch_unwind};

// The `hall_detail` codes the tests expect, as include/hall.h spells them.
pub const HALL_DETAIL_RAY_ORIGIN: u32 = 10;
pub const HALL_DETAIL_MATERIAL_REFLECTANCE: u32 = 25;
pub const HALL_DETAIL_LIGHT_POSITION: u32 = 30;
pub const HALL_DETAIL_HIT_POINT: u32 = 52;
pub const HALL_DETAIL_HIT_ERROR_BOUND: u32 = 53;

/// What the C callbacks get as `user_data`: a Rust scene, and a check of every C ray.
pub struct CHost<'a> {
    pub scene: &'a dyn Scene,
    pub check: RayCheck,
    pub panicked: Cell<bool>,
}

impl<'a> CHost<'a> {
    pub fn new(scene: &'a dyn Scene) -> Self {
        Self {
            scene,
            check: RayCheck::new(scene.lights()),
            panicked: Cell::new(false),
        }
    }

    pub fn assert_clean(&self, what: &str) {
        assert!(!self.panicked.get(), "{what}: a callback panicked");
        self.check.assert_clean(what);
    }
}

pub fn rust_ray(r: &hall_ray) -> Ray {
    Ray {
        origin: r.origin.into(),
        direction: r.direction.into(),
        t_max: r.t_max,
        kind: match r.kind {
            0 => RayKind::Primary,
            1 => RayKind::Reflection,
            2 => RayKind::Transmission,
            _ => RayKind::Shadow,
        },
        depth: r.depth,
    }
}

pub fn c_hit(h: &Hit) -> hall_hit {
    hall_hit {
        t: h.t,
        point: h.point.into(),
        geometric_normal: h.geometric_normal.into(),
        shading_normal: h.shading_normal.into(),
        material: h.material,
        error: h.error,
        flags: if h.diffuse.is_some() {
            hall_hit_flag::Diffuse as u32
        } else {
            0
        },
        diffuse: h.diffuse.unwrap_or_default().into(),
        reserved: [0; 4],
    }
}

unsafe extern "C" fn cb_intersect(
    user_data: *mut c_void,
    ray: *const hall_ray,
    hit: *mut hall_hit,
) -> i32 {
    // SAFETY: `user_data` is the `CHost` the scene was prepared with, alive while it is used;
    // `ray` and `hit` are valid for the call (the callback contract).
    let (host, ray) = unsafe { (&*(user_data as *const CHost<'_>), *ray) };
    let answer = catch_unwind(AssertUnwindSafe(|| {
        let r = rust_ray(&ray);
        host.check.see("C intersect", &r);
        host.scene.intersect(&r)
    }));
    match answer {
        Ok(Some(h)) => {
            // SAFETY: as above.
            unsafe { hit.write(c_hit(&h)) };
            1
        }
        Ok(None) => 0,
        Err(_) => {
            host.panicked.set(true);
            -1
        }
    }
}

unsafe extern "C" fn cb_occlusion(
    user_data: *mut c_void,
    ray: *const hall_ray,
    transmittance: *mut hall_rgb,
) -> i32 {
    // SAFETY: as in `cb_intersect`.
    let (host, ray) = unsafe { (&*(user_data as *const CHost<'_>), *ray) };
    let answer = catch_unwind(AssertUnwindSafe(|| {
        let r = rust_ray(&ray);
        host.check.see("C occlusion", &r);
        host.scene.occlusion(&r, Offset::Robust)
    }));
    match answer {
        Ok(Ok(t)) => {
            // SAFETY: as above.
            unsafe { transmittance.write(t.into()) };
            0
        }
        // Outside the contract on purpose: hall reports it as an invalid hit.
        Ok(Err(_)) => 1,
        Err(_) => {
            host.panicked.set(true);
            -1
        }
    }
}

unsafe extern "C" fn cb_background(
    user_data: *mut c_void,
    direction: hall_vec3,
    radiance: *mut hall_rgb,
) {
    // SAFETY: as in `cb_intersect`.
    let host = unsafe { &*(user_data as *const CHost<'_>) };
    match catch_unwind(AssertUnwindSafe(|| host.scene.background(direction.into()))) {
        // SAFETY: as above.
        Ok(c) => unsafe { radiance.write(c.into()) },
        Err(_) => host.panicked.set(true),
    }
}

/// The C settings for Rust settings; `shader` is a `hall_shader` value.
pub fn c_settings(s: &Settings, shader: u32) -> hall_settings {
    let (offset, fixed_offset) = match s.offset {
        Offset::Robust => (hall_offset::Robust as u32, 1e-4),
        Offset::Fixed(e) => (hall_offset::Fixed as u32, e),
    };
    hall_settings {
        size: size_of::<hall_settings>() as u32,
        max_depth: s.max_depth,
        epsilon: s.epsilon,
        offset,
        fixed_offset,
        bottom: match s.bottom {
            Bottom::Black => hall_bottom::Black as u32,
            Bottom::Background => hall_bottom::Background as u32,
            Bottom::Ambient => hall_bottom::Ambient as u32,
        },
        shader,
        outside_ior: s.outside.ior,
        outside_attenuation: (&s.outside.attenuation).into(),
        ray_budget: s.ray_budget,
        bands: s.bands,
        light_epsilon: s.light_epsilon,
        error_budget: s.error_budget,
        error_unit: match s.error_unit {
            hall::ErrorUnit::Linear => hall_error_unit::Linear as u32,
            hall::ErrorUnit::Srgb8 => hall_error_unit::Srgb8 as u32,
        },
    }
}

/// A prepared C tracer and scene over a [`CHost`] (which must outlive it), freed on drop.
pub struct CWorld<'h> {
    pub tracer: *mut hall_tracer,
    pub scene: *mut hall_scene,
    _host: PhantomData<&'h ()>,
}

impl Drop for CWorld<'_> {
    fn drop(&mut self) {
        // SAFETY: both came from hall_*_new and are freed once, with no call using them.
        unsafe {
            hall_scene_free(self.scene);
            hall_tracer_free(self.tracer);
        }
    }
}

pub fn c_materials(m: &Materials) -> Vec<hall_material> {
    m.as_slice().iter().map(hall_material::from).collect()
}

pub fn c_lights(l: &Lights) -> Vec<hall_light> {
    l.as_slice().iter().map(hall_light::from).collect()
}

pub fn c_desc(
    host: &CHost<'_>,
    occlusion: bool,
    materials: &[hall_material],
    lights: &[hall_light],
) -> hall_scene_desc {
    hall_scene_desc {
        size: size_of::<hall_scene_desc>() as u32,
        reserved: 0,
        user_data: host as *const CHost<'_> as *mut c_void,
        intersect: Some(cb_intersect),
        occlusion: if occlusion { Some(cb_occlusion) } else { None },
        background_fn: Some(cb_background),
        materials: materials.as_ptr(),
        material_count: materials.len(),
        lights: lights.as_ptr(),
        light_count: lights.len(),
        ambient: host.scene.ambient().into(),
        background: hall_rgb::default(),
        dispersions: core::ptr::null(),
    }
}

/// Prepares the host's scene (its own materials and lights, converted) and a tracer; with
/// `occlusion` the shadow rays go to the Rust scene's `occlusion`, else hall walks them with
/// the closest-hit callback.
pub fn c_world<'h>(host: &'h CHost<'_>, settings: &hall_settings, occlusion: bool) -> CWorld<'h> {
    let materials = c_materials(host.scene.materials());
    let lights = c_lights(host.scene.lights());
    let desc = c_desc(host, occlusion, &materials, &lights);
    let (mut scene, mut tracer) = (null_mut(), null_mut());
    let mut e = hall_error::default();
    // SAFETY: valid pointers; the tables live across the call; the host outlives the world.
    let st = unsafe { hall_scene_new(&desc, &mut scene, &mut e) };
    assert_eq!(st, hall_status::Ok, "hall_scene_new: {e:?}");
    // SAFETY: valid pointers.
    let st = unsafe { hall_tracer_new(settings, &mut tracer, &mut e) };
    assert_eq!(st, hall_status::Ok, "hall_tracer_new: {e:?}");
    CWorld {
        tracer,
        scene,
        _host: PhantomData,
    }
}

pub fn c_ray(o: Vec3, d: Vec3) -> hall_ray {
    hall_ray {
        origin: o.into(),
        direction: d.into(),
        ..hall_ray::default()
    }
}

pub fn c_trace(w: &CWorld<'_>, o: Vec3, d: Vec3) -> (hall_status, hall_trace_result, hall_error) {
    let ray = c_ray(o, d);
    let mut out = hall_trace_result::default();
    let mut e = hall_error::default();
    // SAFETY: live tracer and scene, valid in and out pointers.
    let st = unsafe { hall_trace(w.tracer, w.scene, &ray, &mut out, &mut e) };
    (st, out, e)
}

pub fn c_rays(c: &hall_counters) -> u64 {
    c.primary + c.shadow + c.reflection + c.transmission
}
