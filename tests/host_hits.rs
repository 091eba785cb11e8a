//! The tree's first hits from the host: a host that breaks the "a ray can start inside a
//! closed shape" contract is counted, and traces that start from the host's own primary hits
//! (Rust and C) are the traces, bit for bit, and are checked like any hit.

mod common;

use common::c_host::{c_lights, c_materials};
use common::scenes::{DefaultWalk, bits, glass_sphere, lights, scene_data_of};
use hall::RayKind;
use hall::attenuation::Attenuation;
use hall::render::Camera;
use hall::shapes::{self, ListScene, Plane, Shape, Sky, Surface};
use hall::{Light, Lights, Material, Materials, Offset, Problem, Rgb, Settings, Tracer, Vec3};

// ---------------------------------------------------------------------------------------------
// Hosts that break the "a ray can start inside a closed shape" contract.

/// A glass sphere of radius 1 at (0, 0, −4) over a matte floor, seen from the origin, whose
/// `intersect` reports every hit (`entries_only` false) or, as a host that keeps only the near
/// root of the quadratic would, only hits where the ray enters a surface: then a ray inside
/// the sphere finds no exit.
struct EntryHits {
    scene: ListScene,
    entries_only: bool,
}

impl EntryHits {
    fn new(entries_only: bool) -> Self {
        let glass = Material {
            tt: Attenuation::None,
            ..Material::glass()
        };
        Self {
            scene: ListScene {
                solids: Vec::new(),
                shapes: vec![
                    glass_sphere(Vec3::new(0.0, 0.0, -4.0), 1.0, 0),
                    Shape::Plane(Plane::infinite(
                        Vec3::new(0.0, -1.0, 0.0),
                        Vec3::Y,
                        Surface::Uniform(1),
                    )),
                ],
                materials: Materials::new(vec![glass, Material::matte(Rgb::splat(0.8))]).unwrap(),
                lights: lights(vec![Light::point(Vec3::new(2.0, 5.0, 0.0), Rgb::WHITE)]),
                ambient: Rgb::splat(0.05),
                sky: Sky::uniform(Rgb::splat(0.4)),
            },
            entries_only,
        }
    }

    fn hit(&self, ray: &hall::Ray) -> Option<hall::Hit> {
        let h = hall::Scene::intersect(&self.scene, ray)?;
        if self.entries_only && h.geometric_normal.dot(ray.direction) > 0.0 {
            return None;
        }
        Some(h)
    }
}

impl hall::Scene for EntryHits {
    fn intersect(&self, ray: &hall::Ray) -> Option<hall::Hit> {
        self.hit(ray)
    }
    scene_data_of!(scene);
}

/// Rays through the sphere (a few hit the floor beside it).
fn through_the_sphere() -> impl Iterator<Item = Vec3> {
    (0..9).flat_map(|i| {
        (0..9).map(move |j| Vec3::new(i as f32 * 0.03 - 0.12, j as f32 * 0.03 - 0.12, -1.0))
    })
}

/// A host that reports only entry hits of a glass sphere is noticed: its transmitted rays miss
/// while inside the glass, and each counts in `Counters::missed_inside` (by every trace), while
/// the host that reports the exits counts none, and neither do the example scenes with glass,
/// which close every glass shape.
#[test]
fn transmitted_rays_that_miss_inside_a_medium_are_counted() {
    let tracer = Tracer::new(Settings::default()).unwrap();
    let (honest, broken) = (EntryHits::new(false), EntryHits::new(true));
    let (mut good, mut bad) = (hall::Counters::default(), hall::Counters::default());
    for d in through_the_sphere() {
        let h = tracer.trace(&honest, Vec3::ZERO, d).unwrap();
        let b = tracer.trace(&broken, Vec3::ZERO, d).unwrap();
        assert_eq!(h.counters.missed_inside, 0, "{d}");
        // The broken host's entering ray misses inside, and so every ray inside misses.
        assert!(b.counters.missed_inside > 0, "{d}: {:?}", b.counters);
        assert_eq!(
            tracer.trace_color(&broken, Vec3::ZERO, d).unwrap().counters,
            b.counters
        );
        good.add(&h.counters);
        bad.add(&b.counters);
    }
    println!("honest host: {good:?}\nentries only: {bad:?}");
    assert_eq!(good.missed_inside, 0);
    assert_eq!(bad.missed_inside, 81);
    // A shallower tree: the thin lens the issue saw.
    assert!(bad.deepest < good.deepest && bad.rays() < good.rays());
    let small = Settings {
        max_depth: 4,
        ..Settings::default()
    };
    for (name, (scene, cam)) in [
        ("default", shapes::default_scene(1.0)),
        ("glass", shapes::glass_scene(1.0)),
        ("prism", shapes::prism_scene(1.0)),
        ("diamond", shapes::diamond_scene(1.0)),
    ] {
        let mut sum = hall::Counters::default();
        for s in [Settings::default(), small] {
            let t = Tracer::new(s).unwrap();
            for y in 0..24 {
                for x in 0..32 {
                    let (o, d) = cam.ray(x as f32 + 0.5, y as f32 + 0.5, 32, 24);
                    t.trace_color_into(&scene, o, d, &mut sum).unwrap();
                }
            }
        }
        assert!(sum.transmission > 0, "{name}");
        assert_eq!(sum.missed_inside, 0, "{name}: {sum:?}");
    }
}

/// The same through C: a closest-hit callback that reports only entry hits is counted in
/// `hall_counters.missed_inside`, by `hall_trace`; one that reports the exits is not.
#[test]
fn c_hosts_that_skip_exit_hits_are_counted() {
    use hall::ffi::*;
    unsafe extern "C" fn entry_hits(
        user_data: *mut core::ffi::c_void,
        ray: *const hall_ray,
        hit: *mut hall_hit,
    ) -> i32 {
        // SAFETY: `user_data` is the `EntryHits` below, `ray` and `hit` valid for the call.
        let (host, r) = unsafe { (&*(user_data as *const EntryHits), &*ray) };
        let ray = hall::Ray {
            origin: r.origin.into(),
            direction: r.direction.into(),
            t_max: r.t_max,
            ..hall::Ray::new(Vec3::ZERO, Vec3::Z)
        };
        match host.hit(&ray) {
            Some(h) => {
                // SAFETY: as above.
                unsafe {
                    hit.write(hall_hit {
                        t: h.t,
                        point: h.point.into(),
                        geometric_normal: h.geometric_normal.into(),
                        shading_normal: h.shading_normal.into(),
                        material: h.material,
                        error: h.error,
                        ..hall_hit::default()
                    });
                }
                1
            }
            None => 0,
        }
    }
    let mut missed = Vec::new();
    for entries_only in [false, true] {
        let host = EntryHits::new(entries_only);
        let materials = c_materials(&host.scene.materials);
        let lights = c_lights(&host.scene.lights);
        // SAFETY (zeroed): every field of the description may be zero.
        let desc = hall_scene_desc {
            size: size_of::<hall_scene_desc>() as u32,
            user_data: &host as *const EntryHits as *mut core::ffi::c_void,
            intersect: Some(entry_hits),
            materials: materials.as_ptr(),
            material_count: materials.len(),
            lights: lights.as_ptr(),
            light_count: lights.len(),
            ..unsafe { core::mem::zeroed() }
        };
        let s = hall_settings::defaults();
        let (mut cs, mut ct) = (core::ptr::null_mut(), core::ptr::null_mut());
        let mut e = hall_error::default();
        // SAFETY: valid pointers; the tables and the host outlive the calls below.
        unsafe {
            assert_eq!(hall_scene_new(&desc, &mut cs, &mut e), hall_status::Ok);
            assert_eq!(hall_tracer_new(&s, &mut ct, &mut e), hall_status::Ok);
        }
        let mut sum = 0;
        for d in through_the_sphere() {
            let ray = hall_ray {
                direction: d.into(),
                ..hall_ray::default()
            };
            let mut out = hall_trace_result::default();
            // SAFETY: live tracer and scene, valid pointers.
            let st = unsafe { hall_trace(ct, cs, &ray, &mut out, &mut e) };
            assert_eq!(st, hall_status::Ok, "{e:?}");
            // Rust's count for the same ray.
            let t = Tracer::new(Settings::default())
                .unwrap()
                .trace(&host, Vec3::ZERO, d)
                .unwrap();
            assert_eq!(out.counters.missed_inside, t.counters.missed_inside);
            sum += out.counters.missed_inside;
        }
        // SAFETY: made above, freed once.
        unsafe {
            hall_scene_free(cs);
            hall_tracer_free(ct);
        }
        missed.push(sum);
    }
    assert_eq!(missed, [0, 81]);
}

// ---------------------------------------------------------------------------------------------
// Traces from the host's own primary hits.

/// A scene that counts its `intersect` calls.
struct Counting<'a> {
    scene: &'a ListScene,
    calls: std::cell::Cell<u64>,
}

impl hall::Scene for Counting<'_> {
    fn intersect(&self, ray: &hall::Ray) -> Option<hall::Hit> {
        self.calls.set(self.calls.get() + 1);
        hall::Scene::intersect(self.scene, ray)
    }
    fn occlusion(&self, ray: &hall::Ray, offset: Offset) -> Result<Rgb, Problem> {
        self.scene.occlusion(ray, offset)
    }
    scene_data_of!(scene);
}

/// Tracing from the primary hit the host found (here the scene's own answer for the unit
/// direction, misses included) gives what tracing the ray gives, bit for bit, by every
/// variant: color, breakdowns, first hit and counters, on every example scene (the prism and
/// the diamond split into bands), with both shaders and with the default occlusion walk; the
/// host is asked exactly one closest-hit query fewer (the primary ray's).
#[test]
fn traces_from_the_hosts_primary_hits_are_the_traces_bit_for_bit() {
    let (w, h) = (40, 30);
    let hall_t = Tracer::new(Settings::default()).unwrap();
    let phong = Tracer::phong(Settings::default()).unwrap();
    let mut all_misses = 0;
    for (name, (scene, cam)) in [
        ("default", shapes::default_scene(1.0)),
        ("glass", shapes::glass_scene(1.0)),
        ("diffuse", shapes::diffuse_scene(1.0)),
        ("prism", shapes::prism_scene(1.0)),
        ("diamond", shapes::diamond_scene(1.0)),
    ] {
        let (mut hits, mut misses) = (0, 0);
        let walk = DefaultWalk(&scene);
        let counting = Counting {
            scene: &scene,
            calls: 0.into(),
        };
        for y in 0..h {
            for x in 0..w {
                let (o, d) = cam.ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
                // The unit direction hall traces (the camera's, as it is).
                let unit = hall::scene::unit_normal(d).unwrap();
                let first = hall::Scene::intersect(&scene, &hall::Ray::new(o, unit));
                match first {
                    Some(_) => hits += 1,
                    None => misses += 1,
                }
                let want = hall_t.trace(&scene, o, d).unwrap();
                let got = hall_t.trace_from_hit(&scene, o, d, first).unwrap();
                assert_eq!(got, want, "{name} ({x}, {y})");
                assert_eq!(bits(got.color), bits(want.color));
                assert_eq!(
                    got.terms.to_array().map(bits),
                    want.terms.to_array().map(bits)
                );
                let c = hall_t.trace_color_from_hit(&scene, o, d, first).unwrap();
                assert_eq!(
                    (bits(c.color), c.first, c.counters),
                    (bits(want.color), want.first, want.counters)
                );
                let mut sum = hall::Counters::default();
                let bare = hall_t
                    .trace_color_from_hit_into(&scene, o, d, first, &mut sum)
                    .unwrap();
                assert_eq!((bits(bare), sum), (bits(want.color), want.counters));
                let p = phong.trace(&scene, o, d).unwrap();
                assert_eq!(phong.trace_from_hit(&scene, o, d, first).unwrap(), p);
                let wv = hall_t.trace(&walk, o, d).unwrap();
                assert_eq!(hall_t.trace_from_hit(&walk, o, d, first).unwrap(), wv);
                // The host is not asked for the primary ray.
                counting.calls.set(0);
                hall_t.trace_color(&counting, o, d).unwrap();
                let traced = counting.calls.replace(0);
                hall_t.trace_color_from_hit(&counting, o, d, first).unwrap();
                assert_eq!(counting.calls.get() + 1, traced, "{name} ({x}, {y})");
            }
        }
        assert!(hits > 0, "{name}");
        all_misses += misses;
    }
    assert!(all_misses > 0);
}

/// A host's primary hit is checked like any hit: an unusable one is `InvalidHit` for the
/// primary ray at depth 0 with the check's problem (as when `intersect` returns it), and the
/// color is withheld; a bad ray is refused before the hit is looked at.
#[test]
fn a_hosts_primary_hit_is_checked_like_any_hit() {
    let (scene, cam) = shapes::default_scene(1.0);
    let tracer = Tracer::new(Settings::default()).unwrap();
    let (o, d) = cam.ray(320.0, 400.0, 640, 480);
    let unit = hall::scene::unit_normal(d).unwrap();
    let good = hall::Scene::intersect(&scene, &hall::Ray::new(o, unit)).unwrap();
    let bad = |problem: Problem, h: hall::Hit| {
        for e in [
            tracer.trace_from_hit(&scene, o, d, Some(h)).err(),
            tracer.trace_color_from_hit(&scene, o, d, Some(h)).err(),
        ] {
            assert_eq!(
                e,
                Some(hall::TraceError::InvalidHit {
                    problem,
                    kind: RayKind::Primary,
                    depth: 0
                })
            );
        }
    };
    bad(Problem::HitDistance, hall::Hit { t: -1.0, ..good });
    bad(
        Problem::HitDistance,
        hall::Hit {
            t: f32::NAN,
            ..good
        },
    );
    bad(
        Problem::HitPoint,
        hall::Hit {
            point: Vec3::NAN,
            ..good
        },
    );
    bad(
        Problem::GeometricNormal,
        hall::Hit {
            geometric_normal: Vec3::ZERO,
            ..good
        },
    );
    bad(
        Problem::material_id(99, hall::Scene::materials(&scene).len()),
        hall::Hit {
            material: 99,
            ..good
        },
    );
    bad(
        Problem::DiffuseOverride,
        hall::Hit {
            diffuse: Some(Rgb::new(-1.0, 0.0, 0.0)),
            ..good
        },
    );
    assert_eq!(
        tracer
            .trace_from_hit(&scene, Vec3::NAN, d, Some(good))
            .err(),
        Some(hall::TraceError::InvalidRay(Problem::RayOrigin))
    );
    assert_eq!(
        tracer
            .trace_from_hit(&scene, o, Vec3::ZERO, Some(good))
            .err(),
        Some(hall::TraceError::InvalidRay(Problem::RayDirection))
    );
    // A hit with a normal of any length is normalized, as a scene's would be.
    let long = hall::Hit {
        geometric_normal: good.geometric_normal * 3.0,
        shading_normal: good.shading_normal * 3.0,
        ..good
    };
    assert_eq!(
        tracer
            .trace_from_hit(&scene, o, d, Some(long))
            .unwrap()
            .color,
        tracer.trace(&scene, o, d).unwrap().color
    );
}

/// A Rust scene behind the C callbacks (closest hit only: hall walks the shadow rays) and a
/// tracer, for the batch calls; freed on drop.
struct CWorld {
    scene: *mut hall::ffi::hall_scene,
    tracer: *mut hall::ffi::hall_tracer,
}

impl Drop for CWorld {
    fn drop(&mut self) {
        // SAFETY: both made by `c_world`, freed once, no call using them.
        unsafe {
            hall::ffi::hall_scene_free(self.scene);
            hall::ffi::hall_tracer_free(self.tracer);
        }
    }
}

fn c_hit(h: &hall::Hit) -> hall::ffi::hall_hit {
    use hall::ffi::*;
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

unsafe extern "C" fn list_intersect(
    user_data: *mut core::ffi::c_void,
    ray: *const hall::ffi::hall_ray,
    hit: *mut hall::ffi::hall_hit,
) -> i32 {
    // SAFETY: `user_data` is the `ListScene` of `c_world`, alive while the world is; `ray` and
    // `hit` are valid for the call.
    let (scene, r) = unsafe { (&*(user_data as *const ListScene), &*ray) };
    let ray = hall::Ray {
        origin: r.origin.into(),
        direction: r.direction.into(),
        t_max: r.t_max,
        ..hall::Ray::new(Vec3::ZERO, Vec3::Z)
    };
    match hall::Scene::intersect(scene, &ray) {
        Some(h) => {
            // SAFETY: as above.
            unsafe { hit.write(c_hit(&h)) };
            1
        }
        None => 0,
    }
}

/// Prepares `scene` (which must outlive the world) for C, with a sky of its horizon color.
fn c_world(scene: &ListScene, settings: &Settings) -> CWorld {
    use hall::ffi::*;
    let materials = c_materials(&scene.materials);
    let dispersions: Vec<hall_dispersion> = scene
        .materials
        .as_slice()
        .iter()
        .map(|m| hall_dispersion::from(&m.dispersion))
        .collect();
    let lights = c_lights(&scene.lights);
    // SAFETY (zeroed): every field of the description may be zero.
    let desc = hall_scene_desc {
        size: size_of::<hall_scene_desc>() as u32,
        user_data: scene as *const ListScene as *mut core::ffi::c_void,
        intersect: Some(list_intersect),
        materials: materials.as_ptr(),
        material_count: materials.len(),
        dispersions: dispersions.as_ptr(),
        lights: lights.as_ptr(),
        light_count: lights.len(),
        ambient: scene.ambient.into(),
        background: scene.sky.horizon.into(),
        ..unsafe { core::mem::zeroed() }
    };
    let mut s = hall_settings::defaults();
    s.max_depth = settings.max_depth;
    s.epsilon = settings.epsilon;
    s.ray_budget = settings.ray_budget;
    let (mut cs, mut ct) = (core::ptr::null_mut(), core::ptr::null_mut());
    let mut e = hall_error::default();
    // SAFETY: valid pointers; the tables live across the calls.
    unsafe {
        assert_eq!(
            hall_scene_new(&desc, &mut cs, &mut e),
            hall_status::Ok,
            "{e:?}"
        );
        assert_eq!(
            hall_tracer_new(&s, &mut ct, &mut e),
            hall_status::Ok,
            "{e:?}"
        );
    }
    CWorld {
        scene: cs,
        tracer: ct,
    }
}

/// The same scene with the sky of one color, the background C gets.
fn flat_sky(scene: &ListScene) -> ListScene {
    ListScene {
        sky: Sky::uniform(scene.sky.horizon),
        ..scene.clone()
    }
}

/// The primary rays of a `w` × `h` image through `cam` (unit directions; `t_max` infinite, as
/// the host's own intersection of them needs: hall reads only the origin and direction).
fn c_rays(cam: &Camera, w: u32, h: u32) -> Vec<hall::ffi::hall_ray> {
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| {
            let (o, d) = cam.ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
            hall::ffi::hall_ray {
                origin: o.into(),
                direction: d.into(),
                t_max: f32::INFINITY,
                ..hall::ffi::hall_ray::default()
            }
        })
        .collect()
}

/// Through C: `hall_trace_hits` from the host's own primary hits (misses included, `found`
/// given; all hits with `found` NULL) gives the colors, statuses and summed counters of
/// `hall_trace_colors_counted`, bit for bit, which gives `hall_trace_colors`' colors and the
/// sum of Rust's counters for the same rays; over the default, glass and prism scenes.
#[test]
fn c_batches_from_host_hits_are_the_traced_batches_bit_for_bit() {
    use hall::ffi::*;
    let (w, h) = (24, 18);
    for (name, (scene, cam)) in [
        ("default", shapes::default_scene(1.0)),
        ("glass", shapes::glass_scene(1.0)),
        ("prism", shapes::prism_scene(1.0)),
    ] {
        let scene = flat_sky(&scene);
        let settings = Settings::default();
        let world = c_world(&scene, &settings);
        let rays = c_rays(&cam, w, h);
        let n = rays.len();
        let mut hits = vec![hall_hit::default(); n];
        let mut found = vec![0u32; n];
        for (i, r) in rays.iter().enumerate() {
            // SAFETY: the callback as hall would call it, with valid pointers.
            found[i] = unsafe {
                list_intersect(
                    &scene as *const ListScene as *mut core::ffi::c_void,
                    r,
                    &mut hits[i],
                )
            } as u32;
        }
        let run = |hits: Option<(&[hall_hit], Option<&[u32]>)>, rays: &[hall_ray]| {
            let n = rays.len();
            let mut colors = vec![
                hall_rgb {
                    r: 9.0,
                    g: 9.0,
                    b: 9.0
                };
                n
            ];
            let mut statuses = vec![hall_status::Panic; n];
            let mut counters = hall_counters::default();
            let mut e = hall_error::default();
            // SAFETY: live world, every array of `n` elements.
            let st = unsafe {
                match hits {
                    None => hall_trace_colors_counted(
                        world.tracer,
                        world.scene,
                        rays.as_ptr(),
                        n,
                        colors.as_mut_ptr(),
                        statuses.as_mut_ptr(),
                        &mut counters,
                        &mut e,
                    ),
                    Some((hits, found)) => hall_trace_hits(
                        world.tracer,
                        world.scene,
                        rays.as_ptr(),
                        hits.as_ptr(),
                        found.map_or(core::ptr::null(), <[u32]>::as_ptr),
                        n,
                        colors.as_mut_ptr(),
                        statuses.as_mut_ptr(),
                        &mut counters,
                        &mut e,
                    ),
                }
            };
            (st, colors, statuses, counters)
        };
        let traced = run(None, &rays);
        assert_eq!(traced.0, hall_status::Ok, "{name}");
        let from_hits = run(Some((&hits, Some(&found))), &rays);
        assert!(
            from_hits == traced,
            "{name}: {:?} against {:?}",
            from_hits.3,
            traced.3
        );
        assert!(found.contains(&0) == (name != "prism") && found.contains(&1));
        let cbits = |c: &[hall_rgb]| c.iter().map(|c| bits(Rgb::from(*c))).collect::<Vec<_>>();
        assert_eq!(cbits(&from_hits.1), cbits(&traced.1));
        // hall_trace_colors: the same colors.
        let mut plain = vec![hall_rgb::default(); n];
        // SAFETY: as above.
        let st = unsafe {
            hall_trace_colors(
                world.tracer,
                world.scene,
                rays.as_ptr(),
                n,
                plain.as_mut_ptr(),
                core::ptr::null_mut(),
                core::ptr::null_mut(),
            )
        };
        assert_eq!((st, cbits(&plain)), (hall_status::Ok, cbits(&traced.1)));
        // Rust's counters for the same rays, summed.
        let tracer = Tracer::new(settings).unwrap();
        let mut sum = hall::Counters::default();
        for r in &rays {
            tracer
                .trace_color_into(&scene, r.origin.into(), r.direction.into(), &mut sum)
                .unwrap();
        }
        assert_eq!(traced.3, hall_counters::from(&sum), "{name}");
        // `found` NULL: every ray hit (the rays that do).
        let (hit_rays, hit_hits): (Vec<hall_ray>, Vec<hall_hit>) = rays
            .iter()
            .zip(&hits)
            .zip(&found)
            .filter(|(_, f)| **f == 1)
            .map(|((r, h), _)| (*r, *h))
            .unzip();
        assert!(!hit_rays.is_empty());
        assert!(
            run(Some((&hit_hits, None)), &hit_rays) == run(None, &hit_rays),
            "{name}"
        );
    }
}

/// Through C, a host's primary answer is checked: a `found` other than 0 or 1, unknown flag
/// bits and a non-zero reserved word fail that ray untraced (no counters), a hit that fails
/// hall's check fails its ray with the check's detail after its tree is traced as a miss (as
/// from the callback), the other rays of the batch are traced as ever, and `*error` names the
/// first failed ray. NULL and misaligned arguments are refused with nothing written.
#[test]
fn c_host_hits_are_checked_like_the_callbacks() {
    use hall::ffi::*;
    let (scene, cam) = shapes::default_scene(1.0);
    let scene = flat_sky(&scene);
    let world = c_world(&scene, &Settings::default());
    let rays = c_rays(&cam, 8, 6);
    let n = rays.len();
    let user = &scene as *const ListScene as *mut core::ffi::c_void;
    let mut hits = vec![hall_hit::default(); n];
    let mut found: Vec<u32> = (0..n)
        // SAFETY: the callback as hall would call it.
        .map(|i| unsafe { list_intersect(user, &rays[i], &mut hits[i]) } as u32)
        .collect();
    let good = (0..n).filter(|&i| found[i] == 1).collect::<Vec<_>>();
    assert!(good.len() >= 4);
    found[good[0]] = 2;
    hits[good[1]].flags = 2;
    hits[good[2]].reserved[3] = 1;
    hits[good[3]].t = -1.0;
    let mut colors = vec![hall_rgb::default(); n];
    let mut statuses = vec![hall_status::Ok; n];
    let mut counters = hall_counters::default();
    let mut e = hall_error::default();
    // SAFETY: live world, arrays of `n`.
    let st = unsafe {
        hall_trace_hits(
            world.tracer,
            world.scene,
            rays.as_ptr(),
            hits.as_ptr(),
            found.as_ptr(),
            n,
            colors.as_mut_ptr(),
            statuses.as_mut_ptr(),
            &mut counters,
            &mut e,
        )
    };
    assert_eq!(st, hall_status::RaysFailed);
    let first = *good[..4].iter().min().unwrap();
    assert_eq!((e.status, e.index), (hall_status::InvalidHit, first as u64));
    let detail = |d: hall::ffi::hall_detail| d.code();
    for (k, p) in [
        hall::ffi::hall_detail::CallbackResult,
        hall::ffi::hall_detail::HitFlags,
        hall::ffi::hall_detail::Reserved,
        hall::ffi::hall_detail::HitDistance,
    ]
    .into_iter()
    .enumerate()
    {
        let i = good[k];
        assert_eq!(statuses[i], hall_status::InvalidHit, "ray {i}");
        assert_eq!(colors[i], hall_rgb::default(), "ray {i}");
        if i == first {
            assert_eq!(e.detail, detail(p));
        }
    }
    // Every other ray as traced (by C: the sky C gets is a constant), and the counters: the
    // traced rays' (the three refused add nothing; the one with a bad distance is a miss's
    // tree, a primary ray).
    let mut want = vec![hall_rgb::default(); n];
    // SAFETY: live world, arrays of `n`.
    let st = unsafe {
        hall_trace_colors(
            world.tracer,
            world.scene,
            rays.as_ptr(),
            n,
            want.as_mut_ptr(),
            core::ptr::null_mut(),
            core::ptr::null_mut(),
        )
    };
    assert_eq!(st, hall_status::Ok);
    let tracer = Tracer::new(Settings::default()).unwrap();
    let mut sum = hall::Counters::default();
    for i in 0..n {
        let (o, d) = (rays[i].origin.into(), rays[i].direction.into());
        if good[..3].contains(&i) {
            continue;
        }
        if i == good[3] {
            let h = hall::Hit {
                t: -1.0,
                ..hall::Scene::intersect(&scene, &hall::Ray::new(o, d)).unwrap()
            };
            assert!(
                tracer
                    .trace_color_from_hit_into(&scene, o, d, Some(h), &mut sum)
                    .is_err()
            );
            continue;
        }
        tracer.trace_color_into(&scene, o, d, &mut sum).unwrap();
        assert_eq!(
            bits(Rgb::from(colors[i])),
            bits(Rgb::from(want[i])),
            "ray {i}"
        );
        assert_eq!(statuses[i], hall_status::Ok);
    }
    assert_eq!(counters, hall_counters::from(&sum));
}

/// The host-hit and counted batches refuse a NULL hit array and a misaligned counters pointer
/// before writing anything.
#[test]
fn c_host_hit_batches_refuse_bad_pointers_and_write_nothing() {
    use hall::ffi::*;
    let (scene, cam) = shapes::default_scene(1.0);
    let scene = flat_sky(&scene);
    let world = c_world(&scene, &Settings::default());
    let rays = c_rays(&cam, 8, 6);
    let n = rays.len();
    let hits = vec![hall_hit::default(); n];
    let mut counters = hall_counters::default();
    let sentinel = hall_rgb {
        r: 7.0,
        g: 7.0,
        b: 7.0,
    };
    let mut colors = vec![sentinel; n];
    let misaligned = (&raw mut counters)
        .cast::<u8>()
        .wrapping_add(1)
        .cast::<hall_counters>();
    for (hits_ptr, counters_ptr, want) in [
        (
            core::ptr::null(),
            &raw mut counters,
            hall_status::NullArgument,
        ),
        (hits.as_ptr(), misaligned, hall_status::InvalidArgument),
    ] {
        // SAFETY: the pointers are NULL, misaligned (refused before any use) or valid.
        let st = unsafe {
            hall_trace_hits(
                world.tracer,
                world.scene,
                rays.as_ptr(),
                hits_ptr,
                core::ptr::null(),
                n,
                colors.as_mut_ptr(),
                core::ptr::null_mut(),
                counters_ptr,
                core::ptr::null_mut(),
            )
        };
        assert_eq!(st, want);
        assert!(colors.iter().all(|c| *c == sentinel));
    }
    // SAFETY: a misaligned counters pointer is refused before any write.
    let st = unsafe {
        hall_trace_colors_counted(
            world.tracer,
            world.scene,
            rays.as_ptr(),
            n,
            colors.as_mut_ptr(),
            core::ptr::null_mut(),
            misaligned,
            core::ptr::null_mut(),
        )
    };
    assert_eq!(st, hall_status::InvalidArgument);
    assert!(colors.iter().all(|c| *c == sentinel));
}

// ---------------------------------------------------------------------------------------------
// A hit in the ray's own plane.

/// A ray in the surface's tangent plane (D·Ng = 0 exactly, as a tangent line meets a sphere)
/// arrives from the outside, which is the only side it can come from on a closed convex
/// surface: its color is the limit of the rays that enter (lit by a light on the outside),
/// not of the rays that leave (which see the surface from within, where that light is behind
/// it). The host reports the hit, on a matte floor at the origin with normal +Y, for rays
/// toward +X from just above, in, and just below its plane.
#[test]
fn a_ray_in_the_tangent_plane_is_shaded_as_arriving_from_the_outside() {
    let scene = ListScene {
        solids: Vec::new(),
        shapes: Vec::new(),
        materials: Materials::new(vec![Material::matte(Rgb::splat(0.8))]).unwrap(),
        lights: lights(vec![Light::point(Vec3::new(3.0, 4.0, 0.0), Rgb::WHITE)]),
        ambient: Rgb::splat(0.05),
        sky: Sky::uniform(Rgb::splat(0.4)),
    };
    let tracer = Tracer::new(Settings::default()).unwrap();
    let color = |dy: f32| {
        let d = Vec3::new(1.0, dy, 0.0).normalize();
        let o = -2.0 * d;
        let hit = hall::Hit {
            t: 2.0,
            point: Vec3::ZERO,
            geometric_normal: Vec3::Y,
            shading_normal: Vec3::Y,
            error: 0.0,
            material: 0,
            diffuse: None,
        };
        tracer
            .trace_from_hit(&scene, o, d, Some(hit))
            .unwrap()
            .color
    };
    let (entering, tangent, leaving) = (color(-1e-5), color(0.0), color(1e-5));
    // Lit from the outside: N·L = 0.8 at the unit normal, 1e-3 less at the tangent ray's
    // normal (bent just past the viewer's horizon).
    assert!(entering.min_channel() > 0.5, "{entering:?}");
    assert!(
        (tangent - entering).map(f32::abs).max_channel() < 2e-3 * entering.max_channel(),
        "tangent {tangent:?}, entering {entering:?}"
    );
    // From within, the light is behind the surface: the ambient term alone.
    assert!(leaving.max_channel() < 0.1, "{leaving:?}");
}

/// A host whose only hit is `hit`, for the primary ray; every other ray misses.
struct OnePrimaryHit {
    hit: hall::Hit,
    scene: ListScene,
}

impl hall::Scene for OnePrimaryHit {
    fn intersect(&self, ray: &hall::Ray) -> Option<hall::Hit> {
        (ray.kind == RayKind::Primary).then_some(self.hit)
    }
    scene_data_of!(scene);
}

impl OnePrimaryHit {
    /// A hit at the origin at t = 1 with normals `ng` and `ns` (unit), of `material`, under a
    /// uniform sky of 0.4, with no lights and no ambient.
    fn new(ng: Vec3, ns: Vec3, material: Material) -> Self {
        Self {
            hit: hall::Hit {
                t: 1.0,
                point: Vec3::ZERO,
                geometric_normal: ng,
                shading_normal: ns,
                error: 0.0,
                material: 0,
                diffuse: None,
            },
            scene: ListScene {
                solids: Vec::new(),
                shapes: Vec::new(),
                materials: Materials::new(vec![material]).unwrap(),
                lights: Lights::default(),
                ambient: Rgb::BLACK,
                sky: Sky::uniform(Rgb::splat(0.4)),
            },
        }
    }

    /// The recorded tree of the primary ray along `d` (unit) from `-d`, which meets the hit.
    fn tree(&self, d: Vec3) -> hall::record::RayTree {
        let tracer = Tracer::new(Settings::default()).unwrap();
        let mut tree = hall::record::RayTree::new();
        tracer.trace_with(self, -d, d, &mut tree).unwrap();
        tree
    }
}

/// The float whose bit pattern is `x`'s plus `k`: `x` moved |k| units in the last place, away
/// from 0 for k > 0 (for a result of `x`'s sign).
fn ulps(x: f32, k: i32) -> f32 {
    f32::from_bits((x.to_bits() as i32 + k) as u32)
}

/// A reflected ray must leave the surface: where the shading normal mirrors the ray exactly
/// into the geometric tangent plane (R·Ng = 0, not only below it), the tracer mirrors it about
/// the geometric normal instead. The shading normal is tilted 60° from Ng = +Y and the viewer
/// 30°, so that R lies in the plane; the direction is searched ulp by ulp for an R·Ng of
/// exactly 0 in f32, as the tracer computes it.
#[test]
fn a_reflection_into_the_tangent_plane_is_mirrored_about_the_geometric_normal() {
    use hall::optics::reflect;
    let (ng, ns) = (
        Vec3::Y,
        Vec3::new(0.0, 60f32.to_radians().cos(), 60f32.to_radians().sin()),
    );
    let ns = hall::scene::unit_normal(ns).unwrap();
    let near = Vec3::new(0.0, -30f32.to_radians().cos(), -30f32.to_radians().sin());
    let d = (-40..=40)
        .flat_map(|i| (-40..=40).map(move |j| Vec3::new(0.0, ulps(near.y, i), ulps(near.z, j))))
        .find(|&d| {
            let Some(u) = hall::scene::unit_normal(d) else {
                return false;
            };
            u == d && ns.dot(-u) > 0.0 && reflect(-u, ns).dot(ng) == 0.0
        })
        .expect("a direction whose reflection is exactly tangent");
    let tree = OnePrimaryHit::new(ng, ns, Material::mirror()).tree(d);
    let r = tree
        .nodes
        .iter()
        .find(|n| n.kind == RayKind::Reflection && n.parent == Some(0))
        .expect("the reflected ray");
    assert_eq!(
        r.direction,
        reflect(-d, ng),
        "the tangent {}",
        reflect(-d, ns)
    );
    assert!(r.direction.dot(ng) > 0.0);
}

/// A transmitted ray must go below the surface: where the shading normal refracts the ray
/// exactly into the geometric tangent plane (T·Ng = 0), the tracer refracts it about the
/// geometric normal instead, which here is total internal reflection: no transmitted ray. The
/// ray leaves glass (Ng = +Y outward, the shading normal tilted 30°) 64.73° from the normal, and
/// its direction is searched ulp by ulp for a T·Ng of exactly 0 in f32, as the tracer computes
/// it (the dielectric's refraction is `refract`'s, bit for bit).
#[test]
fn a_refraction_into_the_tangent_plane_is_refracted_about_the_geometric_normal() {
    use hall::optics::refract;
    let glass = Material {
        tt: Attenuation::None,
        ..Material::glass()
    };
    let (eta_v, eta_t) = (glass.ior, Settings::default().outside.ior);
    let ng = Vec3::Y;
    let ns = hall::scene::unit_normal(Vec3::new(
        0.0,
        30f32.to_radians().cos(),
        30f32.to_radians().sin(),
    ))
    .unwrap();
    let near = Vec3::new(
        0.0,
        64.7334f32.to_radians().cos(),
        64.7334f32.to_radians().sin(),
    );
    // Leaving: the frame's normals are the hit's, negated, on the viewer's (inner) side.
    let tangent = |d: Vec3| refract(-d, -ns, eta_v, eta_t).filter(|t| t.dot(-ng) == 0.0);
    let d = (-200..=200)
        .flat_map(|i| (-40..=40).map(move |j| Vec3::new(0.0, ulps(near.y, i), ulps(near.z, j))))
        .find(|&d| hall::scene::unit_normal(d) == Some(d) && tangent(d).is_some())
        .expect("a direction whose refraction is exactly tangent");
    assert!(
        refract(-d, -ng, eta_v, eta_t).is_none(),
        "about Ng it is total internal reflection"
    );
    let tree = OnePrimaryHit::new(ng, ns, glass).tree(d);
    let children: Vec<RayKind> = tree
        .nodes
        .iter()
        .filter(|n| n.parent == Some(0))
        .map(|n| n.kind)
        .collect();
    assert_eq!(
        children,
        [RayKind::Reflection],
        "the tangent {:?}",
        tangent(d)
    );
}
