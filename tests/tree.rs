//! The tree's closed forms: where a shadow ray ends, what a cut branch returns under each
//! `Bottom`, how a tree ends (the depth cap for facing perfect mirrors, the ray budget for a
//! tree that would never end, through Rust and the C ABI), what a pixel's samples are, and the
//! transmitted highlight through a dispersive surface as the bands' sum. Expected values are
//! exact counts, literals, or the same quantities computed here from the library's parts.

mod common;
use common::c_host::{CHost, c_rays, c_settings, c_trace, c_world};
use common::host::{Wrapped, deep, good, tracer};
use hall::ffi::{hall_shader, hall_status};
use hall::ior;
use hall::render::{Samples, render_pixel, render_pixel_color, render_pixel_color_into};
use hall::settings::DEFAULT_RAY_BUDGET;
use hall::settings::MAX_DEPTH_CAP;
use hall::shapes::{self, ListScene, Plane, Shape, Sky, Sphere, Surface};
use hall::{
    Attenuation, Fresnel, Light, Lights, Material, Materials, Offset, Ray, Rgb, Scene, Settings,
    Tracer, Vec3,
};
use rayon::prelude::*;

// ---------------------------------------------------------------------------------------------
// Shadow rays

/// A matte floor (the plane y = 0 facing up), with a ceiling facing down at height `ceiling`
/// if given, black ambient and sky, and one white point lamp on the y axis at height `lamp_y`.
fn matte_room(ceiling: Option<f32>, lamp_y: f32) -> ListScene {
    use hall::shapes::Plane;
    let plane = |y: f32, ny: f32| {
        Shape::Plane(Plane {
            point: Vec3::new(0.0, y, 0.0),
            normal: Vec3::new(0.0, ny, 0.0),
            surface: Surface::Uniform(0),
            extent: f32::INFINITY,
        })
    };
    let mut shapes = vec![plane(0.0, 1.0)];
    shapes.extend(ceiling.map(|y| plane(y, -1.0)));
    ListScene {
        solids: Vec::new(),
        shapes,
        materials: Materials::new(vec![Material::matte(Rgb::splat(0.8))]).unwrap(),
        lights: Lights::new(vec![Light::point(Vec3::new(0.0, lamp_y, 0.0), Rgb::WHITE)]).unwrap(),
        ambient: Rgb::BLACK,
        sky: Sky::uniform(Rgb::BLACK),
    }
}

// src/tree/tracer/ `direct_light`: the shadow ray's t_max, (distance − (origin − p)·L)·(1 −
// SHADOW_EPSILON), ends before the light (fails for `*` → `/` and either `−` → `/`): a shadow
// ray that ran past its light shows only with an occluder at or beyond the light. A lamp on the
// ceiling is the case: the ceiling lies exactly at the light's distance and must not shadow
// the floor it lights.
#[test]
fn a_light_on_the_ceiling_is_not_shadowed_by_the_ceiling() {
    let tracer = Tracer::new(Settings::default()).unwrap();
    for x in [0.0f32, 0.3, 2.0, 10.0] {
        let from = Vec3::new(x, 0.5, 0.1);
        let lit = tracer
            .trace(&matte_room(None, 1.0), from, -Vec3::Y)
            .unwrap();
        let under = tracer
            .trace(&matte_room(Some(1.0), 1.0), from, -Vec3::Y)
            .unwrap();
        assert!(lit.color.r > 0.0, "{x}");
        assert_eq!(under.color, lit.color, "floor at x = {x}");
        assert_eq!(under.counters.shadow, 1);
    }
}

// src/tree/tracer/ `Tracer::shadow`: the shadow ray's length `(d − (o − p)·l)(1 − ε)` (fails for
// `−` → `+`) and the no-query case (fails for `t_max > 0` → `>=`), which scenes whose lights
// are far from every surface compared with the offset cannot tell. With a large fixed offset
// (0.5 along the floor's normal) both show: a shelf just above the lamp must not shadow the
// floor (the ray ends at the lamp, not an offset past it), and a lamp exactly at the offset
// origin is visible with no query at all.
#[test]
fn a_shadow_ray_ends_at_its_light_and_a_light_at_the_offset_origin_needs_no_query() {
    let tracer = Tracer::new(Settings {
        offset: Offset::Fixed(0.5),
        ..Settings::default()
    })
    .unwrap();
    let from = Vec3::new(0.0, 0.4, 0.0);
    // The lamp at height 1, the offset origin at 0.5: the shadow ray is 0.5 long (less ε), the
    // shelf 1.0 away.
    let open = tracer
        .trace(&matte_room(None, 1.0), from, -Vec3::Y)
        .unwrap();
    let shelved = tracer
        .trace(&matte_room(Some(1.5), 1.0), from, -Vec3::Y)
        .unwrap();
    assert!(open.color.r > 0.0);
    assert_eq!(shelved.color, open.color);
    assert_eq!(shelved.counters.shadow, 1);
    // The lamp at the offset origin itself: nothing lies between, no shadow ray is cast, and
    // the floor is lit (the shelf is above it).
    let at_origin = tracer
        .trace(&matte_room(Some(1.5), 0.5), from, -Vec3::Y)
        .unwrap();
    assert!(at_origin.color.r > 0.0);
    assert_eq!(at_origin.counters.shadow, 0);
}

// ---------------------------------------------------------------------------------------------
// Cut branches

// src/tree/tracer/ `Tracer::bottom`: a branch cut under `Bottom::Background` or `Bottom::Ambient`
// gets what the setting says (fails for `bottom` → `Default::default()`). A mirror ball under
// a colored sky: the reflected ray escapes to the sky, so cutting it at depth 0 with
// `Background` must give what tracing it gives, and `Ambient` must add the ambient color times
// the same weight.
#[test]
fn cut_branches_return_what_the_bottom_setting_says() {
    use hall::Bottom;
    let sky = Rgb::new(0.2, 0.4, 0.6);
    let ambient = Rgb::new(0.05, 0.1, 0.3);
    let scene = ListScene {
        solids: Vec::new(),
        shapes: vec![Shape::Sphere(Sphere {
            center: Vec3::ZERO,
            radius: 1.0,
            surface: Surface::Uniform(0),
        })],
        materials: Materials::new(vec![Material::mirror()]).unwrap(),
        lights: Lights::new(Vec::<Light>::new()).unwrap(),
        ambient,
        sky: Sky::uniform(sky),
    };
    let run = |max_depth: u32, bottom: Bottom| {
        let s = Settings {
            max_depth,
            bottom,
            ..Settings::default()
        };
        let r = Tracer::new(s)
            .unwrap()
            .trace(&scene, Vec3::new(0.0, 0.0, -5.0), Vec3::Z)
            .unwrap();
        (r.color, r.counters.cut_by_depth)
    };
    let (traced, cuts) = run(1, Bottom::Black);
    assert_eq!(cuts, 0);
    let (black, cuts) = run(0, Bottom::Black);
    assert_eq!(cuts, 1);
    let (background, _) = run(0, Bottom::Background);
    let (with_ambient, _) = run(0, Bottom::Ambient);
    // The mirror's weight, from the traced tree: (traced − black)/sky, per channel.
    let w = [(traced.r - black.r) / sky.r, (traced.g - black.g) / sky.g];
    assert!(w[0] > 0.5 && (w[0] - w[1]).abs() < 1e-5, "{w:?}");
    for (got, want) in [
        (background.r, traced.r),
        (background.b, traced.b),
        (with_ambient.r, black.r + w[0] * ambient.r),
        (with_ambient.b, black.b + w[0] * ambient.b),
    ] {
        assert!((got - want).abs() < 1e-6, "{got} vs {want}");
    }
}

// ---------------------------------------------------------------------------------------------
// Termination: the depth cap and the ray budget

/// Two infinite planes of material `m` facing each other across z = ±1, lit by `lights`,
/// with an ambient of 0.1 and a sky of 0.5.
fn facing_mirrors(m: Material, lights: Lights) -> ListScene {
    let plane = |z: f32, n: Vec3| {
        Shape::Plane(Plane::infinite(
            Vec3::new(0.0, 0.0, z),
            n,
            Surface::Uniform(0),
        ))
    };
    ListScene {
        solids: Vec::new(),
        shapes: vec![plane(-1.0, Vec3::Z), plane(1.0, -Vec3::Z)],
        materials: Materials::new(vec![m]).unwrap(),
        lights,
        ambient: Rgb::splat(0.1),
        sky: Sky::uniform(Rgb::splat(0.5)),
    }
}

#[test]
fn facing_perfect_mirrors_end_at_the_depth_cap_whatever_the_max_depth() {
    // Perfect mirrors facing each other: the weight never falls, so a naive recursion without
    // a depth limit never returns. hall clamps any depth to MAX_DEPTH_CAP.
    let perfect = Material {
        fsr: Fresnel::Constant(Rgb::WHITE),
        ..Material::mirror()
    };
    let lights = Lights::new(vec![Light::point(Vec3::new(0.0, 0.5, 0.0), Rgb::WHITE)]).unwrap();
    let scene = facing_mirrors(perfect, lights);
    let t = Tracer::new(Settings {
        max_depth: u32::MAX,
        epsilon: 0.0,
        ..Settings::default()
    })
    .unwrap();
    let r = t
        .trace(&scene, Vec3::ZERO, Vec3::new(0.2, 0.0, 1.0))
        .unwrap();
    assert_eq!(r.counters.deepest, MAX_DEPTH_CAP);
    assert_eq!(r.counters.nodes, u64::from(MAX_DEPTH_CAP) + 1);
    assert!(r.color.is_finite());
}

/// A child whose weight underflows to exactly 0 (the product of its ancestors' weights below
/// the smallest subnormal) is not traced, even with ε = 0, which cuts nothing: facing mirrors
/// reflecting 1e-20 each give the primary ray two reflections (weights 1e-20 and 1e-40, a
/// subnormal) and no third (1e-60 rounds to 0), where tracing on would reach the depth cap.
#[test]
fn a_child_whose_weight_underflows_to_zero_is_not_traced() {
    let faint = Material {
        fsr: Fresnel::Constant(Rgb::splat(1e-20)),
        ..Material::mirror()
    };
    let scene = facing_mirrors(faint, Lights::default());
    let t = Tracer::new(Settings {
        max_depth: MAX_DEPTH_CAP,
        epsilon: 0.0,
        ..Settings::default()
    })
    .unwrap();
    let r = t
        .trace(&scene, Vec3::ZERO, Vec3::new(0.2, 0.0, 1.0))
        .unwrap();
    assert_eq!(
        (r.counters.nodes, r.counters.deepest),
        (3, 2),
        "{:?}",
        r.counters
    );
    assert_eq!((r.counters.cut_by_epsilon, r.counters.cut_by_depth), (0, 0));
    assert!(r.color.is_finite());
}

/// ε cuts a child whose weight is below it, not one at it: between facing mirrors that
/// reflect exactly one half, the primary ray's reflection (weight 2⁻¹) is traced under ε = 2⁻¹
/// and its own (2⁻²) cut; under the next float above 2⁻¹ the first reflection is cut.
#[test]
fn epsilon_cuts_a_weight_below_it_and_keeps_one_equal_to_it() {
    let half = Material {
        fsr: Fresnel::Constant(Rgb::splat(0.5)),
        ..Material::mirror()
    };
    let scene = facing_mirrors(half, Lights::default());
    let run = |epsilon: f32| {
        let t = Tracer::new(Settings {
            epsilon,
            ..Settings::default()
        })
        .unwrap();
        let r = t
            .trace(&scene, Vec3::ZERO, Vec3::new(0.2, 0.0, 1.0))
            .unwrap();
        (
            r.counters.nodes,
            r.counters.cut_by_epsilon,
            r.counters.cut_weight,
        )
    };
    assert_eq!(run(0.5), (2, 1, 0.25));
    assert_eq!(run(0.5f32.next_up()), (1, 1, 0.5));
}

/// Half-reflecting, half-transmitting "glass" with a constant Fresnel `f` (kst = ksr = 1, no
/// diffuse part, a broad highlight), index-matched to the air outside so that no ray is ever
/// totally reflected: every node has both children.
fn split_glass(f: Rgb) -> Material {
    Material {
        ksr: 1.0,
        kst: 1.0,
        kdr: 0.0,
        fsr: Fresnel::Constant(f),
        fst: Fresnel::Constant(f),
        fdr: Rgb::BLACK,
        n: 1.0,
        n_t: 1.0,
        ior: ior::AIR,
        tr: Attenuation::None,
        tt: Attenuation::None,
        ..Material::glass()
    }
}

/// A closed world: the planes y = k, k = −40..=40, all of material `m`. Every ray that is not
/// horizontal hits the next plane, and a tree of depth 32 from y = 0.5 stays within |y| ≤ 33:
/// no ray escapes.
fn lattice(m: Material, lights: Vec<Light>) -> ListScene {
    ListScene {
        solids: Vec::new(),
        shapes: (-40..=40)
            .map(|k| {
                Shape::Plane(Plane::infinite(
                    Vec3::new(0.0, k as f32, 0.0),
                    Vec3::Y,
                    Surface::Uniform(0),
                ))
            })
            .collect(),
        materials: Materials::new(vec![m]).unwrap(),
        lights: Lights::new(lights).unwrap(),
        ambient: Rgb::BLACK,
        sky: Sky::uniform(Rgb::BLACK),
    }
}

const LATTICE_EYE: Vec3 = Vec3::new(0.0, 0.5, 0.0);

const LATTICE_DIR: Vec3 = Vec3::new(1.0, -0.7, 0.4);

fn lattice_light() -> Light {
    Light::point(Vec3::new(0.25, 0.5, 0.1), Rgb::WHITE)
}

/// The budget is never exceeded, shadow rays included: a node starts only while fewer than
/// `budget` rays have been cast, and casts only the shadow rays the budget still affords. A
/// tree larger than the budget reaches exactly `budget` (every node here can take a ray).
fn assert_budget_holds(what: &str, t: &hall::Trace, budget: u32) {
    let c = &t.counters;
    println!(
        "{what}: {} rays ({} shadow), {} cut by the budget, cut weight {:.3e}, color {:?}",
        c.rays(),
        c.shadow,
        c.cut_by_budget,
        c.cut_weight,
        t.color
    );
    let budget = u64::from(budget);
    assert_eq!(c.rays(), budget, "{what}");
    assert!(c.cut_by_budget > 0, "{what}");
    assert!(c.cut_weight > 0.0, "{what}");
    assert_eq!(
        c.nodes,
        c.primary + c.reflection + c.transmission,
        "{what}: every ray hits"
    );
    assert!(good(t.color), "{what}: {:?}", t.color);
}

#[test]
fn the_ray_budget_ends_a_tree_that_would_never_end() {
    let scene = lattice(split_glass(Rgb::splat(0.5)), vec![lattice_light()]);
    let w = Wrapped::new(&scene);
    let t = tracer(deep())
        .trace(&w, LATTICE_EYE, LATTICE_DIR)
        .expect("the trace succeeds");
    assert_budget_holds("Fresnel 0.5, depth 32, ε = 0", &t, DEFAULT_RAY_BUDGET);
    w.check.assert_clean("the lattice");

    // Weight 1 on every branch: ε never cuts, even at its default.
    let scene = lattice(split_glass(Rgb::WHITE), vec![lattice_light()]);
    let w = Wrapped::new(&scene);
    let t = tracer(Settings {
        max_depth: 32,
        ..Settings::default()
    })
    .trace(&w, LATTICE_EYE, LATTICE_DIR)
    .expect("the trace succeeds");
    assert_budget_holds("Fresnel 1, depth 32, default ε", &t, DEFAULT_RAY_BUDGET);
    w.check.assert_clean("the white lattice");

    // The same through C, with a budget of its own.
    let scene = lattice(split_glass(Rgb::splat(0.5)), vec![lattice_light()]);
    let host = CHost::new(&scene);
    let settings = Settings {
        ray_budget: 4096,
        ..deep()
    };
    let world = c_world(
        &host,
        &c_settings(&settings, hall_shader::Hall as u32),
        true,
    );
    let (st, r, e) = c_trace(&world, LATTICE_EYE, LATTICE_DIR);
    assert_eq!(st, hall_status::Ok, "{e:?}");
    println!(
        "C, budget 4096: {} rays, {} cut by the budget",
        c_rays(&r.counters),
        r.counters.cut_by_budget
    );
    assert_eq!(c_rays(&r.counters), 4096);
    assert!(r.counters.cut_by_budget > 0 && r.counters.cut_weight > 0.0);
    assert!(good(r.color.into()));
    host.assert_clean("the lattice through C");
}

#[test]
fn a_budget_of_zero_means_no_budget() {
    // No lights (no shadow rays), depth 10: every node has both children and every child hits,
    // so the tree is the full binary tree of 2^11 − 1 rays, and the 2^11 children of the
    // depth-10 nodes are cut by the depth limit.
    let scene = lattice(split_glass(Rgb::splat(0.5)), vec![]);
    let w = Wrapped::new(&scene);
    let t = tracer(Settings {
        max_depth: 10,
        epsilon: 0.0,
        ray_budget: 0,
        ..Settings::default()
    })
    .trace(&w, LATTICE_EYE, LATTICE_DIR)
    .expect("the trace succeeds");
    let c = t.counters;
    assert_eq!(c.rays(), (1 << 11) - 1);
    assert_eq!(c.nodes, (1 << 11) - 1);
    assert_eq!(c.cut_by_depth, 1 << 11);
    assert_eq!((c.cut_by_budget, c.deepest), (0, 10));
    assert!(good(t.color));
    w.check.assert_clean("the unbudgeted lattice");
}

#[test]
fn the_example_scenes_stay_far_below_the_default_budget() {
    const W: u32 = 64;
    const H: u32 = 48;
    let t = tracer(Settings::default());
    for (name, (scene, camera)) in [
        ("default", shapes::default_scene(1.0)),
        ("glass", shapes::glass_scene(1.0)),
        ("diffuse", shapes::diffuse_scene(1.0)),
    ] {
        let pixels: Vec<_> = (0..W * H)
            .into_par_iter()
            .map(|i| render_pixel(&t, &scene, &camera, (i % W, i / W), (W, H), Samples::ONE))
            .collect();
        let max = pixels.iter().map(|p| p.counters.rays()).max().unwrap();
        let cut: u64 = pixels.iter().map(|p| p.counters.cut_by_budget).sum();
        let failed: u32 = pixels.iter().map(|p| p.failed).sum();
        println!(
            "{name} scene, {W}×{H}, 1 sample: at most {max} rays per primary ray (budget {DEFAULT_RAY_BUDGET}, {:.2} % of it)",
            100.0 * max as f64 / f64::from(DEFAULT_RAY_BUDGET)
        );
        assert_eq!((cut, failed), (0, 0), "{name}");
        assert!(max < u64::from(DEFAULT_RAY_BUDGET), "{name}");
    }
}

/// `trace_color_into` adding to counters that already hold a large sum: the ray budget counts
/// this trace's rays alone, so the tree and the color are those of a fresh trace (fails for `-` →
/// `+` in the budget's count), and the sum grows by exactly that trace's counters.
#[test]
fn trace_color_into_keeps_the_budget_per_tree() {
    let (scene, camera) = hall::shapes::glass_scene(1.0);
    let tracer = Tracer::new(Settings {
        ray_budget: 10,
        ..Settings::default()
    })
    .unwrap();
    let (o, d) = camera.ray(320.0, 260.0, 640, 480);
    let fresh = tracer.trace_color(&scene, o, d).unwrap();
    // The budget cuts this tree (fails for `ray_budget != 0` → `== 0`).
    assert!(fresh.counters.cut_by_budget > 0, "{:?}", fresh.counters);
    let mut sum = hall::Counters {
        primary: 1_000_000,
        shadow: 3_000_000,
        ..hall::Counters::default()
    };
    let c = tracer.trace_color_into(&scene, o, d, &mut sum).unwrap();
    assert_eq!(c, fresh.color);
    assert_eq!(sum.primary, 1_000_000 + fresh.counters.primary);
    assert_eq!(sum.shadow, 3_000_000 + fresh.counters.shadow);
    assert_eq!(sum.reflection, fresh.counters.reflection);
    assert_eq!(sum.transmission, fresh.counters.transmission);
    assert_eq!(sum.cut_by_budget, fresh.counters.cut_by_budget);
}

// ---------------------------------------------------------------------------------------------
// Pixels

/// One sample per pixel is the pixel's centre, traced with `trace_color`, bit for bit, and
/// `render_pixel_color_into` returns that color and adds that trace's counters; n × n samples
/// are the mean over the grid's centres in row order (fails for a change to the one-sample path
/// or to the color's accumulation).
#[test]
fn pixel_colors_are_the_traces_of_the_pixel_centres() {
    let (scene, camera) = hall::shapes::default_scene(1.0);
    let tracer = Tracer::new(Settings::default()).unwrap();
    let (w, h) = (64u32, 48u32);
    for (x, y) in [(0u32, 0u32), (31, 20), (63, 47), (10, 40)] {
        let (o, d) = camera.ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
        let t = tracer.trace_color(&scene, o, d).unwrap();
        let p = render_pixel_color(&tracer, &scene, &camera, (x, y), (w, h), Samples::ONE);
        assert_eq!(
            p.color.to_array().map(f32::to_bits),
            t.color.to_array().map(f32::to_bits)
        );
        assert_eq!(p.counters, t.counters);
        let mut sum = hall::Counters::default();
        let c = render_pixel_color_into(
            &tracer,
            &scene,
            &camera,
            (x, y),
            (w, h),
            Samples::ONE,
            &mut sum,
        );
        assert_eq!(
            (c.color, c.failed, c.error, sum),
            (t.color, 0, None, t.counters)
        );
        // Four samples: the 2 × 2 grid's centres, each weighted 1/4, summed in row order.
        let mut want = Rgb::BLACK;
        for j in 0..2 {
            for i in 0..2 {
                let (o, d) = camera.ray(
                    x as f32 + (i as f32 + 0.5) / 2.0,
                    y as f32 + (j as f32 + 0.5) / 2.0,
                    w,
                    h,
                );
                want += tracer.trace_color(&scene, o, d).unwrap().color * 0.25;
            }
        }
        let p = render_pixel_color(
            &tracer,
            &scene,
            &camera,
            (x, y),
            (w, h),
            Samples::new(4).unwrap(),
        );
        assert_eq!(p.color, want, "pixel ({x}, {y})");
    }
}

/// A scene whose every hit has a NaN normal: every trace fails.
struct NanNormals(ListScene);

impl Scene for NanNormals {
    fn intersect(&self, ray: &Ray) -> Option<hall::Hit> {
        Some(hall::Hit::new(1.0, ray.at(1.0), Vec3::NAN, 0))
    }
    fn materials(&self) -> &Materials {
        self.0.materials()
    }
    fn lights(&self) -> &Lights {
        self.0.lights()
    }
}

/// Samples whose trace fails count as black and are counted, one each (fails for `failed += 1` →
/// `-=`, `*=` in `render_pixel_color_into`); their rays are counted too.
#[test]
fn failed_samples_are_counted_one_each() {
    let (scene, camera) = hall::shapes::default_scene(1.0);
    let bad = NanNormals(scene);
    let tracer = Tracer::new(Settings::default()).unwrap();
    let mut sum = hall::Counters::default();
    let c = render_pixel_color_into(
        &tracer,
        &bad,
        &camera,
        (5, 5),
        (64, 48),
        Samples::new(4).unwrap(),
        &mut sum,
    );
    assert_eq!((c.color, c.failed), (Rgb::BLACK, 4));
    assert!(c.error.is_some());
    assert_eq!(sum.primary, 4);
    let p = render_pixel_color(
        &tracer,
        &bad,
        &camera,
        (5, 5),
        (64, 48),
        Samples::new(9).unwrap(),
    );
    assert_eq!((p.color, p.failed, p.counters.primary), (Rgb::BLACK, 9, 9));
}

#[test]
fn the_sample_pattern_of_the_most_samples_has_a_finite_weight_and_more_are_refused() {
    let s = Samples::new(Samples::MAX).unwrap();
    assert_eq!((s.rows(), s.row_len(0), s.row_len(255)), (256, 256, 256));
    // As pixel.rs computes a sample's weight: 1 / (rows · row length) in f32.
    let inv = 1.0f32 / (s.rows() as f32 * s.row_len(0) as f32);
    assert!(inv.is_finite() && inv > 0.0, "{inv}");
    for n in [0, Samples::MAX + 1, u32::MAX] {
        assert_eq!(
            Samples::new(n),
            Err(hall::ImageError::Samples { samples: n })
        );
    }
    // The largest count that is not a square: rows of whole cells, every sample once.
    let s = Samples::new(Samples::MAX - 1).unwrap();
    let total: u32 = (0..s.rows()).map(|j| s.row_len(j)).sum();
    assert_eq!((s.rows(), total), (256, Samples::MAX - 1));
}

// ---------------------------------------------------------------------------------------------
// Dispersion

/// The transmitted highlight of a point light seen through a dispersive surface is the bands'
/// sum of the light terms, each band with its own index, written out here (fails for the band
/// highlight dropped or its product made a sum, and for the tracer's test for it changed:
/// `nl < 0` → `nl == 0`, `&&` → `||`).
/// A dispersive half-space under the viewer (an infinite plane, so the shadow ray from below it
/// to the light crosses nothing), the light below it near the refracted view ray, a broad
/// transmitted lobe so every band sees it.
#[test]
fn the_highlight_through_a_dispersive_surface_is_the_bands_sum() {
    use hall::shading::LightTerms;
    use hall::spectral::{Bands, Dispersion};
    use hall::{Shader, ShadingGeometry};
    let m = Material {
        n_t: 8.0,
        ..Material::glass().with_dispersion(Dispersion::N_BK7)
    };
    let light = Light::point(Vec3::new(0.6, -2.0, 0.0), Rgb::new(1.0, 0.9, 0.8));
    let scene = common::scenes::lit_floor(m, vec![light]);
    let settings = Settings::default();
    let tracer = Tracer::new(settings).unwrap();
    let (o, d) = (Vec3::new(-1.0, 1.5, 0.0), Vec3::new(0.5, -0.75, 0.0));
    let t = tracer.trace(&scene, o, d).unwrap();
    let first = t.first.expect("the ray hits the plane");
    let s = light.sample(first.point).unwrap();
    let v = -d.normalize();
    let mut want = Rgb::BLACK;
    for band in Bands::new(settings.bands).unwrap().as_slice() {
        let l = Some(band.wavelength);
        let g = ShadingGeometry {
            n: first.normal,
            v,
            eta_v: settings.outside.ior,
            eta_t: m.ior_at(l),
        };
        let lt: LightTerms = hall::HallShader::POWF.light_terms(&m, &g, &s);
        want += lt.specular_transmission * band.weight;
    }
    assert!(
        want.min_channel() > 1e-3,
        "the highlight is there: {want:?}"
    );
    let got = t.first_hit.specular_transmission_lights;
    assert_eq!(got, want);
    // And it is not the RGB highlight, which the bands' sum replaces.
    let g = ShadingGeometry {
        n: first.normal,
        v,
        eta_v: settings.outside.ior,
        eta_t: m.ior,
    };
    let rgb = hall::HallShader::POWF
        .light_terms(&m, &g, &s)
        .specular_transmission;
    assert_ne!(got, rgb);
    // The same surface without dispersion: the RGB highlight itself, no bands (fails for `&&` →
    // `||` between the light's side and the scene's having a dispersive material).
    let plain = Material {
        dispersion: Dispersion::None,
        ..m
    };
    let scene = ListScene {
        materials: Materials::new(vec![plain]).unwrap(),
        ..scene
    };
    let t = tracer.trace(&scene, o, d).unwrap();
    let rgb = hall::HallShader::POWF
        .light_terms(&plain, &g, &s)
        .specular_transmission;
    assert_eq!(t.first_hit.specular_transmission_lights, rgb);
}
