//! The cost of crossing the C boundary: each C entry point beside its Rust twin.
//! The two ray-tree paths are checked to agree (within 1e-4; glass and mirror paths amplify the ulp) before they are timed.
//!
//! `cargo bench --all-features --bench capi`. The ray-tree pair traces the same 192 pixels of
//! the default scene twice: through `Tracer::trace` on the Rust `ListScene`, and through
//! `hall_trace` with C callbacks (`extern "C"` functions here) that wrap the very same
//! `ListScene`, so the difference is what the boundary adds: validating settings and the scene,
//! converting lights, one indirect call per query, converting and validating each hit and its
//! material, and the host-side lookup of the material's table index (one u32 compare over five
//! entries; a real host stores the index with its geometry). `rust_trace_dyn_scene` is the Rust twin of a
//! callback host: the same scene behind `&dyn Scene` with no inlining, so the gap between it and
//! the C path is the boundary itself, and the gap between it and `rust_trace` what inlining the
//! geometry into the tracer is worth.
//!
//! `boundary_mesh_per_pixel` repeats the pair behind a real BVH: the mesh showcase (Newell's
//! teapot, the lathed vase, the floor; `examples/support`) over obvhs, its C callbacks reporting
//! material indices from the host's own table as a C host does. There each query costs
//! microseconds, not nanoseconds, and the boundary's fixed cost per callback is a few percent.

#[allow(dead_code)]
#[path = "../examples/support/mod.rs"]
mod support;

use core::ffi::c_void;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use hall::ffi::*;
use hall::shapes::{self, Camera, ListScene};
use hall::{Material, Offset, Ray, Scene, Settings, Tracer, Vec3, fresnel, optics};
use std::hint::black_box;
use std::time::Duration;
use support::mesh::MeshScene;

const W: u32 = 320;
const H: u32 = 240;

fn config() -> Criterion {
    Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3))
}

fn helpers(c: &mut Criterion) {
    let mut g = c.benchmark_group("boundary_helpers");
    let v = Vec3::new(0.3, 0.5, 0.81).normalize();
    let n = Vec3::Z;
    let (cv, cn) = (hall_vec3::from(v), hall_vec3::from(n));
    g.bench_function("refract/rust", |b| {
        b.iter(|| optics::refract(black_box(v), black_box(n), 1.0, 1.5))
    });
    g.bench_function("refract/c", |b| {
        b.iter(|| {
            let mut t = hall_vec3::default();
            // SAFETY: `t` is writable.
            unsafe { hall_refract(black_box(cv), black_box(cn), 1.0, 1.5, &mut t) };
            t
        })
    });
    g.bench_function("fresnel_dielectric/rust", |b| {
        b.iter(|| fresnel::fresnel_dielectric(black_box(0.7), 1.0, 1.5))
    });
    g.bench_function("fresnel_dielectric/c", |b| {
        b.iter(|| hall_fresnel_dielectric(black_box(0.7), 1.0, 1.5))
    });
    g.bench_function("half_vector/rust", |b| {
        b.iter(|| optics::half_vector(black_box(v), black_box(n)))
    });
    g.bench_function("half_vector/c", |b| {
        b.iter(|| hall_half_vector(black_box(cv), black_box(cn)))
    });
    g.finish();
}

/// The default scene behind C callbacks.
struct Host {
    scene: ListScene,
    table: Vec<Material>,
    keys: Vec<u32>,
}

/// A cheap key that tells the default scene's five materials apart.
fn key(m: &Material) -> u32 {
    m.fdr.r.to_bits() ^ m.ksr.to_bits().rotate_left(7) ^ m.kst.to_bits().rotate_left(13)
}

impl Host {
    fn index(&self, m: &Material) -> u32 {
        let k = key(m);
        self.keys
            .iter()
            .position(|&x| x == k)
            .expect("every hit's material is in the table") as u32
    }
}

fn to_ray(r: &hall_ray) -> Ray {
    Ray {
        origin: r.origin.into(),
        direction: r.direction.into(),
        t_max: r.t_max,
    }
}

/// A host behind C callbacks: its scene, and its closest hit as the C ABI takes it (with the
/// index into its material table).
trait CHost {
    type S: Scene;
    fn scene(&self) -> &Self::S;
    fn hit(&self, ray: &Ray) -> Option<hall_hit>;
}

impl CHost for Host {
    type S = ListScene;
    fn scene(&self) -> &ListScene {
        &self.scene
    }
    fn hit(&self, ray: &Ray) -> Option<hall_hit> {
        self.scene.intersect(ray).map(|h| hall_hit {
            t: h.t,
            point: h.point.into(),
            geometric_normal: h.geometric_normal.into(),
            shading_normal: h.shading_normal.into(),
            material: self.index(&h.material),
            error: h.error,
        })
    }
}

unsafe extern "C" fn c_intersect<H: CHost>(
    user: *mut c_void,
    ray: *const hall_ray,
    hit: *mut hall_hit,
) -> i32 {
    // SAFETY: `user` is the H the bench passed; `ray` and `hit` are valid during the call.
    let (host, ray) = unsafe { (&*(user as *const H), &*ray) };
    match host.hit(&to_ray(ray)) {
        Some(h) => {
            // SAFETY: valid during the call.
            unsafe { hit.write(h) };
            1
        }
        None => 0,
    }
}

unsafe extern "C" fn c_occlusion<H: CHost>(
    user: *mut c_void,
    ray: *const hall_ray,
    t: *mut hall_rgb,
) -> i32 {
    // SAFETY: as above.
    let (host, ray) = unsafe { (&*(user as *const H), &*ray) };
    let tr = host.scene().occlusion(&to_ray(ray), Offset::Robust);
    // SAFETY: valid during the call.
    unsafe { t.write(tr.into()) };
    0
}

unsafe extern "C" fn c_background<H: CHost>(user: *mut c_void, d: hall_vec3, out: *mut hall_rgb) {
    // SAFETY: as above.
    let host = unsafe { &*(user as *const H) };
    // SAFETY: valid during the call.
    unsafe { out.write(host.scene().background(d.into()).into()) };
}

/// The C scene over `host`, its material table and its lights (which must outlive it).
fn c_scene<H: CHost>(host: &H, materials: &[hall_material], lights: &[hall_light]) -> hall_scene {
    hall_scene {
        user_data: host as *const H as *mut c_void,
        intersect: Some(c_intersect::<H>),
        occlusion: Some(c_occlusion::<H>),
        background_fn: Some(c_background::<H>),
        materials: materials.as_ptr(),
        material_count: materials.len(),
        lights: lights.as_ptr(),
        light_count: lights.len(),
        ambient: host.scene().ambient().into(),
        background: hall_rgb::default(),
    }
}

/// The primary rays of [`pixels`] through `cam`.
fn primary_rays(cam: &Camera) -> Vec<hall_ray> {
    pixels()
        .iter()
        .map(|&(x, y)| {
            let (o, d) = cam.ray(x as f32 + 0.5, y as f32 + 0.5, W, H);
            hall_ray {
                origin: o.into(),
                direction: d.into(),
                t_max: f32::INFINITY,
            }
        })
        .collect()
}

/// The same scene behind dynamic dispatch with no inlining: the Rust twin of a callback host
/// (any host whose geometry lives behind an opaque call, as a C host's does).
struct Opaque<'a>(&'a ListScene);

impl Scene for Opaque<'_> {
    #[inline(never)]
    fn intersect(&self, ray: &Ray) -> Option<hall::Hit> {
        self.0.intersect(ray)
    }
    #[inline(never)]
    fn occlusion(&self, ray: &Ray, offset: Offset) -> hall::Rgb {
        self.0.occlusion(ray, offset)
    }
    fn lights(&self) -> &[hall::Light] {
        self.0.lights()
    }
    fn ambient(&self) -> hall::Rgb {
        self.0.ambient()
    }
    #[inline(never)]
    fn background(&self, d: Vec3) -> hall::Rgb {
        self.0.background(d)
    }
}

/// One `hall_trace_batch` call over `rays` into `results` (as long as `rays`); returns a channel
/// of the first result so the work is not optimized away.
fn batch(
    settings: &hall_settings,
    scene: &hall_scene,
    rays: &[hall_ray],
    results: &mut [hall_trace_result],
) -> f32 {
    assert_eq!(rays.len(), results.len());
    // SAFETY: every pointer is valid for the call; `rays` and `results` hold the same number of
    // elements and do not overlap.
    unsafe {
        hall_trace_batch(
            settings,
            scene,
            rays.as_ptr(),
            rays.len(),
            results.as_mut_ptr(),
        )
    };
    results[0].color.r
}

fn pixels() -> Vec<(u32, u32)> {
    (0..12)
        .flat_map(|j| (0..16).map(move |i| (i * W / 16 + 7, j * H / 12 + 5)))
        .collect()
}

fn trees(c: &mut Criterion) {
    let (scene, cam): (ListScene, Camera) = shapes::default_scene(1.0);
    let mut table: Vec<Material> = Vec::new();
    let mut s2 = scene.clone();
    s2.map_materials(|m| {
        if !table
            .iter()
            .any(|t| t.fdr == m.fdr && t.ksr == m.ksr && t.kst == m.kst)
        {
            table.push(*m);
        }
    });
    let keys: Vec<u32> = table.iter().map(key).collect();
    assert!(
        keys.iter().enumerate().all(|(i, k)| !keys[..i].contains(k)),
        "keys are distinct"
    );
    let host = Host { scene, table, keys };
    let c_materials: Vec<hall_material> = host.table.iter().map(hall_material::from).collect();
    let c_lights: Vec<hall_light> = host.scene.lights.iter().map(hall_light::from).collect();
    let c_scene = c_scene(&host, &c_materials, &c_lights);
    let settings = hall_settings_default();
    let tracer = Tracer::new(Settings::default()).unwrap();
    let rays = primary_rays(&cam);

    // The two paths must agree before their times mean anything.
    for r in &rays {
        let a = tracer
            .trace(&host.scene, r.origin.into(), r.direction.into())
            .unwrap();
        let mut out = hall_trace_result::default();
        // SAFETY: every pointer is valid for the call.
        assert_eq!(
            unsafe { hall_trace(&settings, &c_scene, r, &mut out) },
            hall_status::Ok
        );
        // Equal up to an ulp: the C path renormalizes the host's (already unit) normals.
        let d = (a.color.r - out.color.r).abs()
            + (a.color.g - out.color.g).abs()
            + (a.color.b - out.color.b).abs();
        assert!(
            d <= 1e-4,
            "ray {r:?}: rust {:?}, c {:?}",
            a.color,
            out.color
        );
    }

    let mut g = c.benchmark_group("boundary_tree_per_pixel");
    g.throughput(Throughput::Elements(rays.len() as u64));
    g.bench_function("rust_trace", |b| {
        b.iter(|| {
            rays.iter()
                .map(|r| {
                    tracer
                        .trace(black_box(&host.scene), r.origin.into(), r.direction.into())
                        .unwrap()
                        .color
                        .r
                })
                .sum::<f32>()
        })
    });
    let opaque = Opaque(&host.scene);
    let dyn_scene: &dyn Scene = &opaque;
    g.bench_function("rust_trace_dyn_scene", |b| {
        b.iter(|| {
            rays.iter()
                .map(|r| {
                    tracer
                        .trace(black_box(dyn_scene), r.origin.into(), r.direction.into())
                        .unwrap()
                        .color
                        .r
                })
                .sum::<f32>()
        })
    });
    g.bench_function("c_hall_trace", |b| {
        b.iter(|| {
            rays.iter()
                .map(|r| {
                    let mut out = hall_trace_result::default();
                    // SAFETY: every pointer is valid for the call.
                    unsafe { hall_trace(&settings, black_box(&c_scene), r, &mut out) };
                    out.color.r
                })
                .sum::<f32>()
        })
    });
    g.bench_function("c_hall_trace_batch", |b| {
        let mut results = vec![hall_trace_result::default(); rays.len()];
        b.iter(|| batch(&settings, black_box(&c_scene), &rays, &mut results))
    });
    // The color alone on both sides: `trace_color` and `color_only = 1`.
    g.bench_function("rust_trace_color", |b| {
        b.iter(|| {
            rays.iter()
                .map(|r| {
                    tracer
                        .trace_color(black_box(&host.scene), r.origin.into(), r.direction.into())
                        .unwrap()
                        .color
                        .r
                })
                .sum::<f32>()
        })
    });
    let color_only = hall_settings {
        color_only: 1,
        ..settings
    };
    g.bench_function("c_hall_trace_batch_color", |b| {
        let mut results = vec![hall_trace_result::default(); rays.len()];
        b.iter(|| batch(&color_only, black_box(&c_scene), &rays, &mut results))
    });
    g.finish();
}

// ---------------------------------------------------------------------------------------------
// The same comparison behind a real BVH: the mesh showcase (teapot, vase, floor) over obvhs.

/// The mesh scene behind C callbacks, reporting material indices as a C host does.
struct MeshHost {
    scene: MeshScene,
}

impl CHost for MeshHost {
    type S = MeshScene;
    fn scene(&self) -> &MeshScene {
        &self.scene
    }
    fn hit(&self, ray: &Ray) -> Option<hall_hit> {
        self.scene
            .intersect_indexed(ray)
            .map(|(t, sp, material)| hall_hit {
                t,
                point: sp.point.into(),
                geometric_normal: sp.geometric_normal.into(),
                shading_normal: sp.shading_normal.into(),
                material,
                error: sp.error,
            })
    }
}

fn mesh_trees(c: &mut Criterion) {
    let (scene, cam) = support::scene::showcase();
    let host = MeshHost { scene };
    let table: Vec<hall_material> = host
        .scene
        .material_table()
        .iter()
        .map(hall_material::from)
        .collect();
    let lights: Vec<hall_light> = host.scene.lights.iter().map(hall_light::from).collect();
    let c_scene = c_scene(&host, &table, &lights);
    let settings = hall_settings_default();
    let tracer = Tracer::new(Settings::default()).unwrap();
    let rays = primary_rays(&cam);
    // The two paths must agree ray for ray (a degenerate triangle fails both the same way).
    let mut results = vec![hall_trace_result::default(); rays.len()];
    batch(&settings, &c_scene, &rays, &mut results);
    for (r, out) in rays.iter().zip(&results) {
        match tracer.trace(&host.scene, r.origin.into(), r.direction.into()) {
            Ok(a) => {
                assert_eq!(out.status, hall_status::Ok, "ray {r:?}");
                let d = (a.color.r - out.color.r).abs()
                    + (a.color.g - out.color.g).abs()
                    + (a.color.b - out.color.b).abs();
                assert!(
                    d <= 1e-4,
                    "ray {r:?}: rust {:?}, c {:?}",
                    a.color,
                    out.color
                );
            }
            Err(_) => assert_eq!(out.status, hall_status::InvalidHit, "ray {r:?}"),
        }
    }

    let mut g = c.benchmark_group("boundary_mesh_per_pixel");
    g.throughput(Throughput::Elements(rays.len() as u64));
    g.bench_function("rust_trace", |b| {
        b.iter(|| {
            rays.iter()
                .map(|r| {
                    tracer
                        .trace(black_box(&host.scene), r.origin.into(), r.direction.into())
                        .map_or(0.0, |t| t.color.r)
                })
                .sum::<f32>()
        })
    });
    g.bench_function("c_hall_trace_batch", |b| {
        b.iter(|| batch(&settings, black_box(&c_scene), &rays, &mut results))
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = config();
    targets = helpers, trees, mesh_trees
}
criterion_main!(benches);
