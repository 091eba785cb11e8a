//! The example scenes through the C ABI beside `Tracer::trace`: a C host over a `ListScene`
//! (tests/common/c_host.rs) traces every pixel to the Rust trace's every byte, with hall's
//! occlusion walk or the host's own, and reads the per-hit diffuse override; the callbacks are
//! asked about the rays the Rust scene is asked about, in the same order; the default light ε
//! casts fewer shadow rays than none; and a valid scene whose path weight overflows f32 still
//! traces to a finite color.
//!
//! The twins are tests/common/c_twins.rs. `cargo test -p hall-tools --test ffi_scenes`; under
//! Miri the images are a few pixels.

mod common;
use common::c_host::{CHost, c_desc, c_hit, c_lights, c_materials, c_ray, rust_ray};
use common::c_twins::*;
use common::scenes::{DefaultWalk, scene_data_of};
use core::cell::{Cell, RefCell};
use core::ffi::c_void;
use hall::ffi::*;
use hall::render::Camera;
use hall::shapes::{self, ListScene};
use hall::{
    Hit, Light, Lights, Material, Materials, Offset, Problem, Ray, RayKind, Rgb, Scene, Settings,
    Trace, Tracer, Vec3,
};

/// The primary rays of a `w` × `h` grid of pixel centres.
fn pixel_rays(cam: &Camera, (w, h): (u32, u32)) -> Vec<hall_ray> {
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| {
            let (o, d) = cam.ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
            c_ray(o, d)
        })
        .collect()
}

/// A C scene over `host` (which must outlive it) with its scene's own tables: the shadow rays
/// through the occlusion callback, or with `walk` hall's walk by closest hits.
fn c_scene(host: &CHost<'_>, walk: bool) -> CScene {
    let mats = c_materials(host.scene.materials());
    let lights = c_lights(host.scene.lights());
    let (st, err, s) = new_scene(&c_desc(host, !walk, &mats, &lights));
    assert_eq!((st, err), (hall_status::Ok, NO_ERROR));
    s.unwrap()
}

/// A list scene with every per-hit diffuse override dropped: the checkerboard is its
/// material's own Fdr, and a C host over it reports no `HALL_HIT_FLAG_DIFFUSE`.
struct Plain<'a>(&'a ListScene);

impl Scene for Plain<'_> {
    fn intersect(&self, ray: &Ray) -> Option<Hit> {
        self.0.intersect(ray).map(|h| Hit { diffuse: None, ..h })
    }
    fn occlusion(&self, ray: &Ray, offset: Offset) -> Result<Rgb, Problem> {
        self.0.occlusion(ray, offset)
    }
    scene_data_of!(0);
}

/// The default scene's pixels through `hall_trace_batch`, `hall_trace_colors` and `hall_trace`
/// are `Tracer::trace`'s, every byte (the first hit's distance, material and normal, or a
/// miss's zeros and `u32::MAX`, included), with the host's occlusion callback and with hall's
/// walk; some primary rays meet the checkerboard's per-hit overrides.
#[test]
fn default_scene_through_c_is_rust_bit_for_bit() {
    let (scene, cam) = shapes::default_scene(1.0);
    let (w, h) = if cfg!(miri) { (4, 3) } else { (40, 30) };
    let rays = pixel_rays(&cam, (w, h));
    let tracer = Tracer::new(Settings::default()).unwrap();
    let ct = new_tracer(None).2.unwrap();
    let host = CHost::new(&scene);
    // The board's squares are per-hit overrides: some primary rays must meet them.
    let overridden = rays
        .iter()
        .filter_map(|r| scene.intersect(&Ray::new(r.origin.into(), r.direction.into())))
        .filter(|h| h.diffuse.is_some())
        .count();
    assert!(overridden > 0, "no primary ray meets the checkerboard");

    for walk in [false, true] {
        let cs = c_scene(&host, walk);
        let walker = DefaultWalk(&scene);
        let rust: &dyn Scene = if walk { &walker } else { &scene };
        let want: Vec<Trace> = rays
            .iter()
            .map(|r| {
                tracer
                    .trace(rust, r.origin.into(), r.direction.into())
                    .unwrap()
            })
            .collect();
        let (st, err, results) = trace_batch(&ct, &cs, &rays, unwritten());
        assert_eq!((st, err), (hall_status::Ok, NO_ERROR), "walk {walk}");
        let (cst, cerr, colors, statuses) = trace_colors(&ct, &cs, &rays);
        assert_eq!((cst, cerr), (hall_status::Ok, NO_ERROR), "walk {walk}");
        for (i, ((r, t), c)) in results.iter().zip(&want).zip(&colors).enumerate() {
            let ctx = format!("walk {walk}, pixel {} {}", i as u32 % w, i as u32 / w);
            assert_eq!(
                rgb_bits(r.color),
                rgb_bits(t.color.into()),
                "{ctx}: batch color"
            );
            assert_eq!(rgb_bits(*c), rgb_bits(t.color.into()), "{ctx}: colors");
            assert_eq!(statuses[i], hall_status::Ok, "{ctx}");
            match t.first {
                Some(f) => {
                    assert_eq!(
                        r.first_distance.to_bits(),
                        f.t.to_bits(),
                        "{ctx}: first_distance"
                    );
                    assert_eq!(r.first_material, f.material, "{ctx}: first_material");
                    assert_eq!(
                        bits3(r.first_normal.into()),
                        bits3(f.normal),
                        "{ctx}: first_normal"
                    );
                }
                None => {
                    assert_eq!(r.first_distance, 0.0, "{ctx}: first_distance of a miss");
                    assert_eq!(
                        r.first_material,
                        u32::MAX,
                        "{ctx}: first_material of a miss"
                    );
                    assert_eq!(r.first_normal, hall_vec3::default(), "{ctx}");
                }
            }
            let full = c_result(t);
            assert!(bytes(r) == bytes(&full), "{ctx}: c {r:?}\nrust {full:?}");
        }
        // The same rays one by one through hall_trace.
        for (r, t) in rays.iter().zip(&want).step_by(7) {
            let (st, _, out) = trace(&ct, &cs, r, unwritten());
            assert_eq!(st, hall_status::Ok);
            assert!(bytes(&out) == bytes(&c_result(t)));
        }
    }
    host.assert_clean("the default scene through C");
}

/// `HALL_HIT_FLAG_DIFFUSE` is read: without the per-hit override the checkerboard is its
/// material's own color, and some pixels differ.
#[test]
fn the_diffuse_flag_replaces_the_materials_color() {
    let (scene, cam) = shapes::default_scene(1.0);
    let size = if cfg!(miri) { (4, 3) } else { (40, 30) };
    let rays = pixel_rays(&cam, size);
    let ct = new_tracer(None).2.unwrap();
    let without = Plain(&scene);
    let (textured, plain) = (CHost::new(&scene), CHost::new(&without));
    let (_, _, colors, _) = trace_colors(&ct, &c_scene(&plain, false), &rays);
    let (_, _, with_flag, _) = trace_colors(&ct, &c_scene(&textured, false), &rays);
    let differ = colors
        .iter()
        .zip(&with_flag)
        .filter(|(a, b)| rgb_bits(**a) != rgb_bits(**b))
        .count();
    assert!(differ > 0, "HALL_HIT_FLAG_DIFFUSE changed nothing");
}

/// One query a scene saw: (primary index, kind, depth, origin, direction, t_max, occlusion).
type Query = (u32, u32, u32, [u32; 3], [u32; 3], u32, bool);

/// The default scene behind recording callbacks, and its Rust twin recording the same way.
struct Recording<'a> {
    scene: &'a ListScene,
    primary: Cell<u32>,
    seen: RefCell<Vec<Query>>,
}

impl<'a> Recording<'a> {
    fn new(scene: &'a ListScene) -> Self {
        Self {
            scene,
            primary: Cell::new(0),
            seen: Default::default(),
        }
    }

    /// The C description of a scene whose callbacks record into `self` (which must outlive the
    /// scene made from it), with the scene's tables.
    fn desc(&self, mats: &[hall_material], lights: &[hall_light]) -> hall_scene_desc {
        desc(
            self as *const Recording as *mut c_void,
            Some(rec_intersect),
            Some(rec_occlusion),
            None,
            mats,
            lights,
            self.scene.ambient.into(),
            hall_rgb::default(),
        )
    }

    /// Records a Rust query.
    fn record(&self, r: &Ray, occlusion: bool) {
        self.seen.borrow_mut().push((
            self.primary.get(),
            r.kind as u32,
            r.depth,
            bits3(r.origin),
            bits3(r.direction),
            r.t_max.to_bits(),
            occlusion,
        ));
    }

    /// Records a C query as the callback got it (the kind as the integer hall passed).
    fn record_c(&self, r: &hall_ray, occlusion: bool) {
        self.seen.borrow_mut().push((
            r.primary,
            r.kind,
            r.depth,
            bits3(r.origin.into()),
            bits3(r.direction.into()),
            r.t_max.to_bits(),
            occlusion,
        ));
    }
}

unsafe extern "C" fn rec_intersect(
    user: *mut c_void,
    ray: *const hall_ray,
    hit: *mut hall_hit,
) -> i32 {
    // SAFETY: `user` is the Recording the test passed; `ray` and `hit` are valid during the
    // call.
    let (rec, ray) = unsafe { (&*(user as *const Recording), &*ray) };
    rec.record_c(ray, false);
    match rec.scene.intersect(&rust_ray(ray)) {
        Some(h) => {
            // SAFETY: valid during the call.
            unsafe { hit.write(c_hit(&h)) };
            1
        }
        None => 0,
    }
}

unsafe extern "C" fn rec_occlusion(
    user: *mut c_void,
    ray: *const hall_ray,
    t: *mut hall_rgb,
) -> i32 {
    // SAFETY: as above.
    let (rec, ray) = unsafe { (&*(user as *const Recording), &*ray) };
    rec.record_c(ray, true);
    match rec.scene.occlusion(&rust_ray(ray), Offset::Robust) {
        Ok(c) => {
            // SAFETY: valid during the call.
            unsafe { t.write(c.into()) };
            0
        }
        Err(_) => 1,
    }
}

impl Scene for Recording<'_> {
    fn intersect(&self, ray: &Ray) -> Option<Hit> {
        self.record(ray, false);
        self.scene.intersect(ray)
    }
    fn occlusion(&self, ray: &Ray, offset: Offset) -> Result<Rgb, Problem> {
        self.record(ray, true);
        self.scene.occlusion(ray, offset)
    }
    scene_data_of!(scene);
}

/// The callbacks see the rays the Rust scene sees, in the same order, bit for bit, with their
/// kind, depth, `t_max` and (in a batch) the index of their primary ray.
#[test]
fn callbacks_see_the_rays_rust_scenes_see() {
    for (scene, cam) in [shapes::default_scene(1.0), shapes::glass_scene(1.0)] {
        // Under Miri the fewest pixels whose trees reach the default scene's glass.
        let size = if cfg!(miri) { (4, 3) } else { (16, 12) };
        let rays = pixel_rays(&cam, size);
        let (mats, lights) = (c_materials(&scene.materials), c_lights(&scene.lights));
        let c = Recording::new(&scene);
        let d = c.desc(&mats, &lights);
        let cs = new_scene(&d).2.unwrap();
        let ct = new_tracer(None).2.unwrap();
        let (st, _, _) = trace_batch(&ct, &cs, &rays, hall_trace_result::default());
        assert_eq!(st, hall_status::Ok);
        let rust = Recording::new(&scene);
        let tracer = Tracer::new(Settings::default()).unwrap();
        for (i, r) in rays.iter().enumerate() {
            rust.primary.set(i as u32);
            tracer
                .trace(&rust, r.origin.into(), r.direction.into())
                .unwrap();
        }
        let (a, b) = (c.seen.into_inner(), rust.seen.into_inner());
        assert!(a.iter().any(|q| q.1 == RayKind::Transmission as u32));
        assert!(a.iter().any(|q| q.1 == RayKind::Shadow as u32 && q.6));
        assert_eq!(a.len(), b.len());
        for (i, (x, y)) in a.iter().zip(&b).enumerate() {
            assert_eq!(x, y, "query {i}");
        }
    }
}

/// The default light ε (2⁻²⁴, what `hall_settings_init` writes and `size` 0 means) shows on the
/// glass scene in the shadow rays (the sharp highlights' tails are cut): a light ε of 0 casts
/// more, and the zeroed defaults cast what `hall_settings_init`'s do.
#[test]
fn the_default_light_epsilon_casts_fewer_shadow_rays_than_zero() {
    let (scene, cam) = shapes::glass_scene(1.0);
    let size = if cfg!(miri) { (4, 3) } else { (16, 12) };
    let rays = pixel_rays(&cam, size);
    let (mats, lights) = (c_materials(&scene.materials), c_lights(&scene.lights));
    let rec = Recording::new(&scene);
    let d = rec.desc(&mats, &lights);
    let cs = new_scene(&d).2.unwrap();
    let shadow = |settings: &hall_settings| {
        let (st, e, t) = new_tracer(Some(settings));
        assert_eq!(st, hall_status::Ok, "{e:?}");
        let (st, _, out) = trace_batch(&t.unwrap(), &cs, &rays, hall_trace_result::default());
        assert_eq!(st, hall_status::Ok);
        out.iter().map(|r| r.counters.shadow).sum::<u64>()
    };
    let zeroed = hall_settings::default();
    let current = hall_settings::defaults();
    let every = hall_settings {
        light_epsilon: 0.0,
        ..current
    };
    let (z, c, e) = (shadow(&zeroed), shadow(&current), shadow(&every));
    assert_eq!(z, c, "size 0 gets the default light ε");
    assert!(c < e, "{c} shadow rays at 2^-24, {e} at 0");
}

/// A valid scene (every coefficient finite and non-negative, as `Material::validate` asks)
/// never traces to a NaN color, through Rust or C: finite input never produces NaN. Two
/// mirrors facing each other with ksr = 1e20 overflow the path weight at the second bounce
/// (1e40 > f32::MAX), and infinity times a zero term would be NaN; color arithmetic saturates
/// at `f32::MAX` (`Rgb`'s docs), so the weight stays finite and the color with it.
#[test]
fn huge_valid_coefficients_never_give_nan() {
    use hall::shapes::{Plane, Shape, Sky, Surface};
    let mirror = Material {
        ksr: 1e20,
        ..Material::mirror()
    };
    let scene = ListScene {
        solids: Vec::new(),
        shapes: vec![
            Shape::Plane(Plane::infinite(Vec3::ZERO, Vec3::Y, Surface::Uniform(0))),
            Shape::Plane(Plane::infinite(Vec3::Y, -Vec3::Y, Surface::Uniform(0))),
        ],
        materials: Materials::new(vec![mirror]).expect("a valid material"),
        lights: Lights::new(vec![Light::point(Vec3::new(0.0, 0.5, 0.0), Rgb::WHITE)]).unwrap(),
        ambient: Rgb::splat(0.1),
        sky: Sky::uniform(Rgb::splat(0.5)),
    };
    let (o, d) = (Vec3::new(0.0, 0.5, 0.0), Vec3::new(1.0, -1.0, 0.0));
    let tracer = Tracer::new(Settings::default()).unwrap();
    let rust = tracer.trace(&scene, o, d);
    let host = CHost::new(&scene);
    let cs = c_scene(&host, false);
    let ct = new_tracer(None).2.unwrap();
    let (st, _, out) = trace(&ct, &cs, &c_ray(o, d), hall_trace_result::default());
    let mut wrong = Vec::new();
    if let Ok(t) = rust
        && !t.color.is_finite()
    {
        wrong.push(format!(
            "Tracer::trace: Ok with color {:?}, counters {:?}",
            t.color, t.counters
        ));
    }
    if st == hall_status::Ok && !Rgb::from(out.color).is_finite() {
        wrong.push(format!(
            "hall_trace: HALL_STATUS_OK with color {:?}",
            out.color
        ));
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
