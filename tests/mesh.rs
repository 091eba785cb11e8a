//! Real triangle meshes through hall's `Scene` trait (the obvhs host of `examples/mesh.rs`):
//! interpolated shading normals must not break refraction, offsets or shading. An icosphere
//! with interpolated normals, finely subdivided, must render like the analytic sphere (glass
//! included), and a coarse one must not (so the comparison can fail).

#[allow(dead_code)]
#[path = "../examples/support/mod.rs"]
mod support;

use hall::render::Camera;
use hall::shapes;
use hall::{Scene, Settings, Tracer, Vec3};
use support::render::{Diff, diff, render};

const W: u32 = 160;
const H: u32 = 120;

/// Tolerances of the shading-normal test (8-bit sRGB steps), for a level-6 icosphere (81 920
/// triangles per sphere) against the analytic sphere: mean absolute difference over the image
/// and over the pixels that see the glass sphere first, and the share of pixels with every
/// channel within 2/255. Each is about 2.5× the measured figure (160×120, 1 sample: mean
/// 0.010/255, glass mean 0.019/255, 99.870 % within 2/255, i.e. 0.13 % outside; level 2 for
/// comparison: 0.947/255, 4.824/255, 94.2 %).
const MEAN_ALL: f64 = 0.025;
const MEAN_GLASS: f64 = 0.05;
/// 0.3 % outside (2.3× the measured 0.13 %).
const WITHIN_2: f64 = 0.997;

/// Returns the image, and the image restricted to the pixels whose primary ray meets the
/// glass sphere first in the analytic scene.
fn compare(level: u32) -> (Diff, Diff) {
    let tracer = Tracer::new(Settings::default()).unwrap();
    let (analytic, camera): (_, Camera) = shapes::default_scene(1.0);
    let (mesh, _) = support::scene::default_scene_as_meshes(level);
    let a = render(&tracer, &analytic, &camera, (W, H), 1);
    let m = render(&tracer, &mesh, &camera, (W, H), 1);
    assert_eq!(m.failed, 0, "no unusable hits on a closed icosphere");
    let (a8, m8) = (a.srgb8(), m.srgb8());
    let all = diff(&a8, &m8, 2);
    let glass: Vec<usize> = (0..W * H)
        .filter(|&i| {
            let (o, d) = camera.ray((i % W) as f32 + 0.5, (i / W) as f32 + 0.5, W, H);
            analytic.intersect(&hall::Ray::new(o, d)).is_some_and(|h| {
                let m = analytic.materials.get(h.material);
                m.expect("a material of the table").transmits()
            })
        })
        .map(|i| i as usize)
        .collect();
    assert!(
        glass.len() > 500,
        "the glass sphere covers part of the image"
    );
    let pick = |img: &[[u8; 3]]| glass.iter().map(|&i| img[i]).collect::<Vec<_>>();
    let g = diff(&pick(&a8), &pick(&m8), 2);
    println!(
        "icosphere level {level}: whole image mean {:.3}/255, {:.3} % within 2/255, max {}; \
         glass ({} px) mean {:.3}/255, {:.3} % within 2/255",
        all.mean,
        100.0 * all.within,
        all.max,
        glass.len(),
        g.mean,
        100.0 * g.within
    );
    (all, g)
}

#[test]
fn fine_icosphere_with_interpolated_normals_renders_like_the_analytic_sphere() {
    let (all, glass) = compare(6);
    assert!(all.mean <= MEAN_ALL, "mean {:.3}/255", all.mean);
    assert!(all.within >= WITHIN_2, "{:.3} % within", 100.0 * all.within);
    assert!(glass.mean <= MEAN_GLASS, "glass mean {:.3}/255", glass.mean);
}

#[test]
fn coarse_icosphere_fails_the_same_tolerance() {
    // Level 2 (320 triangles a sphere): the silhouettes and the refracted board are visibly
    // polygonal, so the comparison above is not vacuous.
    let (all, glass) = compare(2);
    assert!(
        all.within < WITHIN_2 || glass.mean > MEAN_GLASS,
        "a coarse sphere passed: {all:?} {glass:?}"
    );
}

#[test]
fn bent_shading_normal_faces_the_viewer_and_is_continuous() {
    let v = Vec3::new(0.0, 0.0, 1.0);
    // A normal just behind the horizon is bent to just in front of it.
    let n = Vec3::new(1.0, 0.0, -0.01).normalize();
    let b = hall::tracer::keep_on_viewer_side(n, v).unwrap();
    assert!(b.dot(v) > 0.0 && b.dot(v) < 2e-3, "{b}");
    assert!(b.dot(n) > 0.999, "the smallest rotation: {b}");
    // Exactly opposite: still a normal on the viewer's side.
    let b = hall::tracer::keep_on_viewer_side(-v, v).unwrap();
    assert!(b.dot(v) > 0.0);
}

/// The tracer bends a shading normal exactly in the viewer's tangent plane (n·v = 0) too, as
/// it bends those behind it: a floor seen straight down whose host gives the shading normal
/// +x shades bit for bit as one whose host gives that normal already bent (which faces the
/// viewer, so the tracer keeps it), under a light off to the side.
#[test]
fn a_shading_normal_in_the_viewers_tangent_plane_is_bent_toward_the_viewer() {
    use hall::{Hit, Light, Lights, Material, Materials, Ray, Rgb};
    struct Floor {
        shading_normal: Vec3,
        materials: Materials,
        lights: Lights,
    }
    impl Scene for Floor {
        fn intersect(&self, ray: &Ray) -> Option<Hit> {
            (ray.kind == hall::RayKind::Primary).then(|| Hit {
                shading_normal: self.shading_normal,
                ..Hit::new(1.0, Vec3::ZERO, Vec3::Y, 0)
            })
        }
        fn materials(&self) -> &Materials {
            &self.materials
        }
        fn lights(&self) -> &Lights {
            &self.lights
        }
    }
    let floor = |shading_normal| Floor {
        shading_normal,
        materials: Materials::new(vec![Material::plastic(Rgb::splat(0.5))]).unwrap(),
        lights: Lights::new(vec![Light::point(Vec3::new(2.0, 1.0, 0.0), Rgb::WHITE)]).unwrap(),
    };
    let (o, v) = (Vec3::Y, Vec3::Y);
    let bent = hall::tracer::keep_on_viewer_side(Vec3::X, v).unwrap();
    assert!(bent.dot(v) > 0.0 && bent != Vec3::X, "{bent}");
    let trace = |n| {
        Tracer::new(Settings::default())
            .unwrap()
            .trace(&floor(n), o, -v)
            .unwrap()
            .color
    };
    let (tangent, kept) = (trace(Vec3::X), trace(bent));
    assert!(kept.max_channel() > 0.0, "{kept:?}");
    assert_eq!(
        [tangent.r, tangent.g, tangent.b].map(f32::to_bits),
        [kept.r, kept.g, kept.b].map(f32::to_bits)
    );
}

#[test]
fn teapot_data_has_32_patches_over_306_points() {
    let (patches, points) = support::scene::parse_teapot(support::scene::TEAPOT);
    assert_eq!((patches.len(), points.len()), (32, 306));
    assert!(patches.iter().flatten().all(|&i| i < 306));
    // The lid's knob and the bottom are poles: zero normals there, kept in the mesh.
    let m = support::scene::teapot(
        4,
        1.0,
        Vec3::ZERO,
        support::mesh::MeshSurface::Uniform(support::scene::GOLD),
    );
    assert!(m.normals.contains(&Vec3::ZERO));
    // Body normals point outward (away from the axis).
    let outward = m
        .positions
        .iter()
        .zip(&m.normals)
        .filter(|(p, n)| {
            **n != Vec3::ZERO && p.x.abs() < 1.2 && p.z.abs() < 1.2 && p.y > 0.5 && p.y < 2.0
        })
        .all(|(p, n)| Vec3::new(p.x, 0.0, p.z).dot(*n) >= -1e-3);
    assert!(outward);
}

#[test]
fn the_mesh_host_renders_the_same_frame_on_several_threads() {
    // One Tracer shared by every thread over the obvhs scene: the same pixels, bit for bit, and
    // the same counters as the one-thread render.
    let (scene, camera) = support::scene::showcase();
    let tracer = Tracer::new(Settings::default()).unwrap();
    let one = render(&tracer, &scene, &camera, (64, 48), 1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let many =
        pool.install(|| support::render::render_parallel(&tracer, &scene, &camera, (64, 48), 1));
    assert_eq!(many.threads, 2);
    let bits = |f: &support::render::Frame| -> Vec<[u32; 3]> {
        f.pixels
            .iter()
            .map(|c| [c.r.to_bits(), c.g.to_bits(), c.b.to_bits()])
            .collect()
    };
    assert_eq!(bits(&one), bits(&many));
    assert_eq!(one.counters, many.counters);
    assert!(one.counters.rays() > 64 * 48, "the frame traced something");
}

#[test]
fn the_showcase_material_table_is_the_one_the_embree_host_mirrors() {
    // examples/embree/host.cpp builds this table in this order: gold, glass, floor.
    use support::scene::{FLOOR, FLOOR_COLORS, GLASS, GOLD, showcase_materials, vase_glass};
    let table = showcase_materials();
    assert_eq!(table.len(), 3);
    assert_eq!(table.get(GOLD), Some(&hall::Material::gold()));
    assert_eq!(table.get(GLASS), Some(&vase_glass()));
    let floor = *table.get(FLOOR).unwrap();
    // Each square is the matte material of its color, as when the floor was two materials.
    for c in [FLOOR_COLORS.0, FLOOR_COLORS.1] {
        assert_eq!(hall::Material { fdr: c, ..floor }, hall::Material::matte(c));
    }
    assert_eq!(FLOOR_COLORS.0, hall::Rgb::new(0.72, 0.1, 0.07));
    assert_eq!(FLOOR_COLORS.1, hall::Rgb::new(0.8, 0.76, 0.66));
    assert!(vase_glass().transmits());
    // The meshes name them: teapot, vase, floor (a checkerboard of the two colors).
    let meshes = support::scene::showcase_meshes();
    let surfaces: Vec<_> = meshes.iter().map(|m| m.surface).collect();
    assert_eq!(surfaces[0], support::mesh::MeshSurface::Uniform(GOLD));
    assert_eq!(surfaces[1], support::mesh::MeshSurface::Uniform(GLASS));
    assert!(matches!(
        surfaces[2],
        support::mesh::MeshSurface::Checker { material: FLOOR, a, b, .. }
            if (a, b) == FLOOR_COLORS
    ));
}
