//! The bounds on one primary ray's work: the ray budget (shadow rays included, and which
//! lights a node short of budget keeps), the host calls of the shadow walk, and the thread stack
//! the deepest tree needs.

mod common;

use common::c_host::{c_lights, c_materials};
use common::host::ABOVE;
use common::scenes::{self, DefaultWalk, bits, lights};
use hall::attenuation::Attenuation;
use hall::record::RayTree;
use hall::settings::MAX_DEPTH_CAP;
use hall::shapes::{self, ListScene, Plane, Shape, Sky, Surface};
use hall::{Fresnel, Light, Lights, Material, Materials, Rgb, Settings, Tracer, Vec3};

// ---------------------------------------------------------------------------------------------
// The ray budget: never exceeded, shadow rays included.

/// [`scenes::lit_floor`] with an ambient light and a grey sky, seen from [`ABOVE`] along
/// −y: the primary ray's node has no children when `m` neither reflects nor transmits.
fn lit_floor(m: Material, lights: Vec<Light>) -> ListScene {
    ListScene {
        ambient: Rgb::splat(0.05),
        sky: Sky::uniform(Rgb::splat(0.5)),
        ..scenes::lit_floor(m, lights)
    }
}

fn budget(b: u32) -> Tracer {
    Tracer::new(Settings {
        ray_budget: b,
        ..Settings::default()
    })
    .unwrap()
}

/// Traces `scene` from `o` along `d` by all three color traces and checks that they agree on
/// the color and the counters; returns the full trace.
fn traced_three_ways(tracer: &Tracer, scene: &ListScene, o: Vec3, d: Vec3) -> hall::Trace {
    let t = tracer.trace(scene, o, d).unwrap();
    let c = tracer.trace_color(scene, o, d).unwrap();
    let mut sum = hall::Counters::default();
    let bare = tracer.trace_color_into(scene, o, d, &mut sum).unwrap();
    assert_eq!((bits(c.color), c.counters), (bits(t.color), t.counters));
    assert_eq!((bits(bare), sum), (bits(t.color), t.counters));
    t
}

/// A budget of 1 casts the primary ray and nothing else, with 2 lights or 10,000 over a matte
/// floor (the diffuse-only light loop) or a plastic one (the general loop, and a reflected
/// child): every light is cut by the budget, with its weight, and so is the child; the color
/// is the ambient term alone, bit for bit the color of the same floor with no lights.
#[test]
fn a_budget_of_one_casts_the_primary_ray_alone() {
    for m in [Material::matte(Rgb::WHITE), Material::plastic(Rgb::WHITE)] {
        for n in [2usize, 10_000] {
            let list: Vec<Light> = (0..n)
                .map(|i| {
                    let a = i as f32 * 0.618;
                    Light::point(Vec3::new(a.cos(), 3.0, a.sin()), Rgb::splat(1.0 / n as f32))
                })
                .collect();
            let scene = lit_floor(m, list);
            let t = traced_three_ways(&budget(1), &scene, ABOVE, Vec3::NEG_Y);
            let c = t.counters;
            assert_eq!((c.rays(), c.primary, c.shadow), (1, 1, 0), "{n} lights");
            let child = u64::from(m.reflects());
            assert_eq!(c.cut_by_budget, n as u64 + child, "{n} lights");
            assert!(c.cut_weight > 0.0 && c.cut_weight.is_finite());
            let dark = lit_floor(m, vec![]);
            let d = budget(1).trace(&dark, ABOVE, Vec3::NEG_Y).unwrap();
            assert_eq!(bits(t.color), bits(d.color), "{n} lights");
            // Without a budget every light casts its shadow ray.
            let all = budget(0).trace(&scene, ABOVE, Vec3::NEG_Y).unwrap();
            assert_eq!(all.counters.shadow, n as u64);
            assert_eq!(all.counters.cut_by_budget, 0);
        }
    }
}

/// A node that can afford only some of its shadow rays casts those of the lights that could
/// add the most, ties to the earlier light: its color is, bit for bit, that of the same scene
/// with only the kept lights (in their order) under the same number of rays, and each light it
/// leaves out is counted with its weight (the same for every light here, up to rounding: white
/// lights of one position over a white floor, so three left out weigh three times one). The plastic floor
/// also has a reflected child, which the budget cuts once the lights have used it.
#[test]
fn a_node_short_of_budget_keeps_the_lights_that_add_the_most() {
    let at = Vec3::new(0.5, 3.0, 0.25);
    let grey = |i: f32| Light::point(at, Rgb::splat(i));
    let list = [0.2, 0.5, 0.1, 0.45, 0.3].map(grey);
    for m in [Material::matte(Rgb::WHITE), Material::plastic(Rgb::WHITE)] {
        let child = u64::from(m.reflects());
        let scene = lit_floor(m, list.to_vec());
        let kept = |idx: &[usize]| lit_floor(m, idx.iter().map(|&i| list[i]).collect());
        let mut cut_weight = Vec::new();
        for (afford, idx) in [
            (0, &[][..]),
            (1, &[1][..]),
            (2, &[1, 3][..]),
            (3, &[1, 3, 4][..]),
            (4, &[0, 1, 3, 4][..]),
            (5, &[0, 1, 2, 3, 4][..]),
        ] {
            let b = budget(1 + afford);
            let t = traced_three_ways(&b, &scene, ABOVE, Vec3::NEG_Y);
            let want = b.trace(&kept(idx), ABOVE, Vec3::NEG_Y).unwrap();
            assert_eq!(bits(t.color), bits(want.color), "{afford} shadow rays");
            let c = t.counters;
            assert_eq!(c.rays(), 1 + u64::from(afford));
            assert_eq!(c.shadow, u64::from(afford));
            assert_eq!(c.cut_by_budget, 5 - u64::from(afford) + child);
            cut_weight.push(c.cut_weight);
        }
        // Each light left out weighs the same: from 5 shadow rays down to 2, three more.
        let one = cut_weight[4] - cut_weight[5];
        assert!(one > 0.0);
        let three = cut_weight[2] - cut_weight[5];
        // (Up to the f32 roundings of each light's color and of its weight.)
        assert!((three - 3.0 * one).abs() <= 1e-6 * three, "{cut_weight:?}");
        assert_eq!(cut_weight[5] > 0.0, m.reflects());
    }
    // Ties go to the earlier light: red, green and blue lights of the same largest channel,
    // alone (one shadow ray for two) and before a white light that outranks them (two for
    // four: the white one and the first of the three that tie).
    let [red, green, white, blue] = [
        Rgb::new(0.5, 0.0, 0.0),
        Rgb::new(0.0, 0.5, 0.0),
        Rgb::WHITE,
        Rgb::new(0.0, 0.0, 0.5),
    ]
    .map(|i| Light::point(at, i));
    for (afford, list, kept) in [
        (1, vec![red, green], vec![red]),
        (1, vec![green, red], vec![green]),
        (2, vec![red, green, white, blue], vec![red, white]),
    ] {
        let m = Material::matte(Rgb::WHITE);
        let cut = (list.len() - kept.len()) as u64;
        let t = budget(1 + afford).trace(&lit_floor(m, list), ABOVE, Vec3::NEG_Y);
        let want = budget(1 + afford).trace(&lit_floor(m, kept), ABOVE, Vec3::NEG_Y);
        let (t, want) = (t.unwrap(), want.unwrap());
        assert_eq!(bits(t.color), bits(want.color), "{afford} shadow rays");
        assert_eq!(
            (t.counters.shadow, t.counters.cut_by_budget),
            (u64::from(afford), cut)
        );
    }
}

/// Over the default and glass scenes, with 12 more lights than they have (some below the
/// floor, which no node lights): every budget from 1 up to what a pixel's tree needs is kept
/// (rays ≤ budget), a budget cut counts, and a budget of exactly what the tree needs, or more,
/// traces it bit for bit as no budget does, although nodes near it cannot afford every light
/// of the scene (most lights cast nothing there).
#[test]
fn every_budget_is_kept_and_one_that_suffices_changes_nothing() {
    for (name, (mut scene, cam)) in [
        ("default", shapes::default_scene(1.0)),
        ("glass", shapes::glass_scene(1.0)),
    ] {
        let mut list = scene.lights.as_slice().to_vec();
        for i in 0..12 {
            let a = i as f32;
            let y = if i % 2 == 0 { -5.0 } else { 6.0 };
            list.push(Light::point(
                Vec3::new(a - 6.0, y, 2.0),
                Rgb::splat(0.02 * a),
            ));
        }
        scene.lights = lights(list);
        let (w, h) = (16, 12);
        let mut rationed = 0;
        for y in 0..h {
            for x in 0..w {
                let (o, d) = cam.ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
                let free = budget(0).trace(&scene, o, d).unwrap();
                let need = free.counters.rays() as u32;
                for b in (1..need).step_by(((need / 40) as usize).max(1)) {
                    let t = traced_three_ways(&budget(b), &scene, o, d);
                    let c = t.counters;
                    assert!(
                        c.rays() <= u64::from(b),
                        "{name} ({x}, {y}) budget {b}: {c:?}"
                    );
                    assert!(c.cut_by_budget > 0, "{name} ({x}, {y}) budget {b}");
                    assert!(t.color.is_finite());
                    rationed += 1;
                }
                for b in [need, need + 1, need + 7] {
                    let t = traced_three_ways(&budget(b), &scene, o, d);
                    assert_eq!(bits(t.color), bits(free.color), "{name} ({x}, {y}) {b}");
                    assert_eq!(t.counters, free.counters, "{name} ({x}, {y}) {b}");
                }
            }
        }
        assert!(rationed > 100, "{name}: {rationed} budgets below the need");
    }
}

/// 1,000 glass planes z = 1..=1000, all facing +z, found analytically (one `intersect` costs
/// the same wherever the ray is), and counting the calls. It keeps the default occlusion, the
/// walk over `intersect`, so a shadow ray toward the light beyond the last plane or the one
/// below the first steps through its occluders until the walk's limit. The glass is index-matched to air (no total
/// internal reflection) and reflects, transmits and diffuses a part each, so every node has a
/// shadow ray and two children of half its weight.
struct GlassPlanes {
    materials: Materials,
    lights: Lights,
    calls: std::sync::atomic::AtomicU64,
}

const PLANES: f32 = 1000.0;

impl GlassPlanes {
    fn new() -> Self {
        Self {
            materials: Materials::new(vec![Material {
                kdr: 0.3,
                fdr: Rgb::WHITE,
                ksr: 0.5,
                kst: 0.5,
                fsr: Fresnel::Constant(Rgb::WHITE),
                fst: Fresnel::Constant(Rgb::WHITE),
                ior: hall::ior::AIR,
                tr: Attenuation::None,
                tt: Attenuation::None,
                ..Material::glass()
            }])
            .unwrap(),
            lights: lights(vec![
                Light::point(Vec3::new(0.0, 0.0, 2.0 * PLANES), Rgb::WHITE),
                Light::point(Vec3::new(0.0, 0.0, -PLANES), Rgb::WHITE),
            ]),
            calls: 0.into(),
        }
    }

    fn calls(&self) -> u64 {
        self.calls.load(std::sync::atomic::Ordering::Relaxed)
    }

    /// The closest plane along the ray, with t in (0, t_max].
    fn hit(o: Vec3, d: Vec3, t_max: f32) -> Option<hall::Hit> {
        let k = if d.z > 0.0 {
            o.z.floor() + 1.0
        } else if d.z < 0.0 {
            o.z.ceil() - 1.0
        } else {
            return None;
        };
        if !(1.0..=PLANES).contains(&k) {
            return None;
        }
        let t = (k - o.z) / d.z;
        if !(t > 0.0 && t <= t_max) {
            return None;
        }
        let p = o + t * d;
        Some(hall::Hit::new(t, Vec3::new(p.x, p.y, k), Vec3::Z, 0))
    }
}

impl hall::Scene for GlassPlanes {
    fn intersect(&self, ray: &hall::Ray) -> Option<hall::Hit> {
        self.calls
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        Self::hit(ray.origin, ray.direction, ray.t_max)
    }
    fn materials(&self) -> &Materials {
        &self.materials
    }
    fn lights(&self) -> &Lights {
        &self.lights
    }
}

const PLANES_EYE: Vec3 = Vec3::new(0.0, 0.0, 0.5);
const PLANES_DIR: Vec3 = Vec3::new(0.3, 0.2, 1.0);

/// What the walk bounds say for a tree of `c`: each ray one query, each shadow ray at most
/// `MAX_OCCLUDERS` `intersect` calls of the default walk; and so at most 64 × budget − 63.
fn assert_walk_bounded(what: &str, rays: u64, shadow: u64, calls: u64, budget: u64) {
    let walk = u64::from(hall::scene::MAX_OCCLUDERS);
    println!("{what}: {rays} rays ({shadow} shadow), {calls} intersect calls");
    assert!(rays <= budget, "{what}: {rays} rays");
    assert!(
        calls <= (rays - shadow) + walk * shadow,
        "{what}: {calls} calls"
    );
    assert!(calls <= walk * budget - (walk - 1), "{what}: {calls} calls");
    // The walks did step through their occluders, up to the limit.
    assert!(
        calls > 32 * shadow,
        "{what}: {calls} calls for {shadow} shadow rays"
    );
}

/// One primary ray among 1,000 glass planes that it always leaves (their normals face its
/// way), ε and the light ε 0, depth 32: the tree reaches the default budget and stops there, shadow rays
/// included, and each shadow ray's walk over `intersect` stops at `MAX_OCCLUDERS` crossings,
/// so the host is called at most 64 × budget − 63 times. The same through C with a NULL
/// occlusion callback (hall's walk over the closest-hit callback).
#[test]
fn the_shadow_walks_host_calls_are_bounded_by_the_budget() {
    let settings = Settings {
        max_depth: 32,
        epsilon: 0.0,
        light_epsilon: 0.0,
        ..Settings::default()
    };
    let budget = u64::from(settings.ray_budget);
    let scene = GlassPlanes::new();
    let t = Tracer::new(settings)
        .unwrap()
        .trace_color(&scene, PLANES_EYE, PLANES_DIR)
        .unwrap();
    let c = t.counters;
    assert_eq!(c.rays(), budget, "the tree fills its budget: {c:?}");
    assert!(c.cut_by_budget > 0);
    assert_walk_bounded("Rust", c.rays(), c.shadow, scene.calls(), budget);

    // Through C.
    use hall::ffi::*;
    unsafe extern "C" fn planes_hit(
        user_data: *mut core::ffi::c_void,
        ray: *const hall_ray,
        hit: *mut hall_hit,
    ) -> i32 {
        // SAFETY: `user_data` is the `GlassPlanes` below, `ray` and `hit` valid for the call.
        let (scene, ray) = unsafe { (&*(user_data as *const GlassPlanes), &*ray) };
        scene
            .calls
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        match GlassPlanes::hit(ray.origin.into(), ray.direction.into(), ray.t_max) {
            Some(h) => {
                // SAFETY: as above.
                unsafe {
                    hit.write(hall_hit {
                        t: h.t,
                        point: h.point.into(),
                        geometric_normal: h.geometric_normal.into(),
                        shading_normal: h.shading_normal.into(),
                        ..hall_hit::default()
                    });
                }
                1
            }
            None => 0,
        }
    }
    let scene = GlassPlanes::new();
    let materials = c_materials(&scene.materials);
    let lights = c_lights(&scene.lights);
    // SAFETY (zeroed): every field of the description is an integer, a float, a pointer or an
    // optional function pointer, all of which may be zero.
    let desc = hall_scene_desc {
        size: size_of::<hall_scene_desc>() as u32,
        user_data: &scene as *const GlassPlanes as *mut core::ffi::c_void,
        intersect: Some(planes_hit),
        materials: materials.as_ptr(),
        material_count: materials.len(),
        lights: lights.as_ptr(),
        light_count: lights.len(),
        ..unsafe { core::mem::zeroed() }
    };
    let mut s = hall_settings::defaults();
    s.max_depth = 32;
    s.epsilon = 0.0;
    s.light_epsilon = 0.0;
    let (mut cs, mut ct) = (core::ptr::null_mut(), core::ptr::null_mut());
    let mut e = hall_error::default();
    // SAFETY: valid pointers; the tables and the scene outlive the calls below.
    unsafe {
        assert_eq!(hall_scene_new(&desc, &mut cs, &mut e), hall_status::Ok);
        assert_eq!(hall_tracer_new(&s, &mut ct, &mut e), hall_status::Ok);
    }
    let ray = hall_ray {
        origin: PLANES_EYE.into(),
        direction: PLANES_DIR.into(),
        ..hall_ray::default()
    };
    let mut out = hall_trace_result::default();
    // SAFETY: live tracer and scene, valid pointers.
    let st = unsafe { hall_trace(ct, cs, &ray, &mut out, &mut e) };
    // SAFETY: made above, freed once.
    unsafe {
        hall_scene_free(cs);
        hall_tracer_free(ct);
    }
    assert_eq!(st, hall_status::Ok, "{e:?}");
    let k = out.counters;
    let rays = k.primary + k.shadow + k.reflection + k.transmission;
    assert_eq!(rays, budget);
    assert_walk_bounded("C", rays, k.shadow, scene.calls(), budget);
    // The same tree as in Rust.
    assert_eq!((k.shadow, k.cut_by_budget), (c.shadow, c.cut_by_budget));
}

/// A dispersive tree keeps its budget even when the budget covers (lights + 1) rays for every
/// node of a binary tree of its depth: its splits give a node more children than two, so the
/// tracer still checks each node's shadow rays against what is left. The prism scene under
/// four lights, at depths 1 to 4 and budgets of exactly (4 + 1)·(2^(depth + 1) − 1), every
/// pixel: no tree casts more rays than its budget, and some trees split and use all of it.
#[test]
fn a_dispersive_tree_keeps_a_budget_that_covers_a_binary_tree() {
    let (mut scene, cam) = shapes::prism_scene(1.0);
    let first = scene.lights.as_slice()[0];
    let mut four = vec![first];
    for (i, x) in [-3.0f32, 3.0, 6.0].into_iter().enumerate() {
        let at = Vec3::new(x, 4.0 + i as f32, 2.0);
        four.push(Light::point(at, Rgb::splat(2.0)));
    }
    scene.lights = lights(four);
    let (w, h) = (32, 24);
    let mut full = 0;
    for max_depth in 1..=4u32 {
        let budget = 5 * ((2u32 << max_depth) - 1);
        let settings = Settings {
            max_depth,
            ray_budget: budget,
            ..Settings::default()
        };
        let tracer = Tracer::new(settings).unwrap();
        for (x, y) in (0..h).flat_map(|y| (0..w).map(move |x| (x, y))) {
            let (o, d) = cam.ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
            let c = tracer.trace(&scene, o, d).unwrap().counters;
            assert!(
                c.rays() <= u64::from(budget),
                "depth {max_depth}, ({x}, {y}): {} rays, budget {budget}: {c:?}",
                c.rays()
            );
            if c.splits > 0 && c.rays() == u64::from(budget) {
                full += 1;
            }
        }
    }
    assert!(full > 0, "no split tree used its whole budget");
}

// ---------------------------------------------------------------------------------------------
// The stack the deepest tree needs.

/// The thread stack the docs state for the deepest tree a tracer allows (`MAX_DEPTH_CAP`
/// levels, a dispersive split on the way, every light shaded and shadowed, the budget's
/// ranking and the default occlusion walk at the deepest node), for code built with
/// optimizations (opt-level ≥ 1, which the tests use): the `Tracer` docs and README.md say it.
/// Measured: 59 KiB at the tests' opt-level 1, 62 KiB in release.
const TREE_STACK: usize = 128 * 1024;

/// A lattice of planes y = k, k = −40..=40, facing +y, of one dispersive glass that also
/// diffuses (so every light is shaded at every node), with lights between the planes (so some
/// are behind each surface: the transmitted highlights and their bands). A ray from between two
/// planes never escapes, and every node has a reflected child, so the tree's first descent
/// reaches the depth cap.
fn deep_lattice() -> ListScene {
    let m = Material {
        kdr: 0.2,
        fdr: Rgb::WHITE,
        ..Material::glass().with_dispersion(hall::Dispersion::N_BK7)
    };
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
        lights: lights(
            [0.25, 0.75, -0.5, 1.5]
                .iter()
                .enumerate()
                .map(|(i, &y)| Light::point(Vec3::new(i as f32 - 1.5, y, 0.3), Rgb::splat(0.3)))
                .collect(),
        ),
        ambient: Rgb::splat(0.05),
        sky: Sky::uniform(Rgb::splat(0.5)),
    }
}

/// Every way of tracing the deepest tree: both shaders; the full trace, the recorded one,
/// both color-only traces and the traces from the host's primary hit; the scene's own
/// occlusion and the default walk; ε and the light ε
/// off, a depth-limited bottom that asks for the background; a budget that lets the tree
/// reach the cap through a split, and budgets that run out at each level of the first descent
/// (so a node at every depth, the deepest included, ranks its lights). Returns the deepest
/// level reached, the splits counted, and whether a recorded tree has a band's ray at the
/// cap (so a split's frame was on the deepest stack).
fn trace_the_deepest_trees(max_depth: u32) -> (u32, u64, bool) {
    let scene = deep_lattice();
    let walk = DefaultWalk(&scene);
    let (o, d) = (Vec3::new(0.0, 0.5, 0.0), Vec3::new(1.0, -0.7, 0.4));
    let settings = |ray_budget| Settings {
        max_depth,
        epsilon: 0.0,
        light_epsilon: 0.0,
        bottom: hall::Bottom::Background,
        ray_budget,
        ..Settings::default()
    };
    let (mut deepest, mut splits, mut banded) = (0, 0, false);
    let mut see = |c: hall::Counters| {
        deepest = deepest.max(c.deepest);
        splits += c.splits;
    };
    let lights = scene.lights.as_slice().len() as u32;
    let first_descent = (max_depth + 1) * (1 + lights);
    for budget in (1..=first_descent).chain([4096]) {
        let s: [&dyn hall::Scene; 2] = [&scene, &walk];
        for scene in s {
            let hall = Tracer::new(settings(budget)).unwrap();
            let phong = Tracer::phong(settings(budget)).unwrap();
            see(hall.trace(scene, o, d).unwrap().counters);
            see(phong.trace(scene, o, d).unwrap().counters);
            let mut sum = hall::Counters::default();
            hall.trace_color_into(scene, o, d, &mut sum).unwrap();
            phong.trace_color_into(scene, o, d, &mut sum).unwrap();
            // From the host's own primary hit.
            let u = hall::scene::unit_normal(d).unwrap();
            let first = scene.intersect(&hall::Ray::new(o, u));
            hall.trace_color_from_hit_into(scene, o, d, first, &mut sum)
                .unwrap();
            phong
                .trace_color_from_hit_into(scene, o, d, first, &mut sum)
                .unwrap();
            see(hall.trace_from_hit(scene, o, d, first).unwrap().counters);
            see(sum);
            if budget == 4096 {
                see(hall.trace_color(scene, o, d).unwrap().counters);
                see(phong.trace_color(scene, o, d).unwrap().counters);
                let mut tree = RayTree::default();
                see(hall.trace_with(scene, o, d, &mut tree).unwrap().counters);
                let mut phong_tree = RayTree::default();
                see(phong
                    .trace_with(scene, o, d, &mut phong_tree)
                    .unwrap()
                    .counters);
                for t in [&tree, &phong_tree] {
                    banded |= t
                        .nodes
                        .iter()
                        .any(|n| n.depth == max_depth && n.wavelength.is_some());
                }
            }
        }
    }
    (deepest, splits, banded)
}

/// The deepest tree runs on a thread whose stack is exactly the documented figure,
/// `TREE_STACK`. (tools/scripts/stack-needs measures the least that works by setting
/// `HALL_STACK_BYTES` for the stack and `HALL_STACK_DEPTH` for the depth limit.)
#[test]
fn the_deepest_tree_runs_on_the_documented_stack() {
    let var = |name, default| {
        std::env::var(name)
            .ok()
            .map_or(default, |s| s.parse().expect(name))
    };
    let size = var("HALL_STACK_BYTES", TREE_STACK);
    let depth = var("HALL_STACK_DEPTH", MAX_DEPTH_CAP as usize) as u32;
    let (deepest, splits, banded) = std::thread::Builder::new()
        .stack_size(size)
        .spawn(move || trace_the_deepest_trees(depth))
        .unwrap()
        .join()
        .unwrap();
    assert_eq!(deepest, depth);
    assert!(splits > 0 && (banded || depth == 0));
}

/// A node that can afford `k` shadow rays of its ten lights shadows the `k` that could add
/// the most: on an open matte floor, ten lights straight above at one height with distinct
/// intensities, a ray budget of 1 + k gives, for every k from 1 to 9, the color of the same
/// floor under the `k` brightest lights alone (bit for bit: the loop adds them in list order
/// either way), and counts the rest as cut by the budget.
#[test]
fn a_rationed_node_shadows_exactly_its_brightest_lights() {
    let intensity = |i: usize| Rgb::splat(0.05 + 0.01 * ((i * 7) % 10) as f32);
    let all: Vec<Light> = (0..10)
        .map(|i| Light::point(Vec3::new(0.0, 3.0, 0.0), intensity(i)))
        .collect();
    let floor = |lights| scenes::lit_floor(Material::matte(Rgb::splat(0.5)), lights);
    let (o, d) = (ABOVE, -Vec3::Y);
    let scene = floor(all.clone());
    for k in 1..10usize {
        let rationed = Tracer::new(Settings {
            ray_budget: 1 + k as u32,
            ..Settings::default()
        })
        .unwrap()
        .trace(&scene, o, d)
        .unwrap();
        let mut by_strength: Vec<usize> = (0..10).collect();
        by_strength.sort_by(|&a, &b| intensity(b).r.total_cmp(&intensity(a).r));
        let mut kept: Vec<usize> = by_strength[..k].to_vec();
        kept.sort_unstable();
        let brightest = floor(kept.iter().map(|&i| all[i]).collect());
        let want = Tracer::new(Settings::default())
            .unwrap()
            .trace(&brightest, o, d)
            .unwrap();
        assert_eq!(bits(rationed.color), bits(want.color), "k = {k}");
        assert_eq!(rationed.counters.shadow, k as u64, "k = {k}");
        assert_eq!(rationed.counters.cut_by_budget, (10 - k) as u64, "k = {k}");
    }
}

/// The ranking reaches the top of the float range, where colors saturate: of a light whose
/// contribution saturates at f32::MAX (f32::MAX with 1/r² at half a unit) and one whose
/// contribution is the float just below it, a node that can afford one shadow ray shadows the
/// former and cuts the latter, charging the cut bound that float, whichever comes first in
/// the list.
#[test]
fn a_rationed_node_ranks_a_saturated_light_above_the_float_below_it() {
    use hall::light::Falloff;
    let below = f32::MAX.next_down();
    let just_below = Light::point(Vec3::new(0.0, 3.0, 0.0), Rgb::splat(below));
    let saturated = Light::Point {
        position: Vec3::new(0.0, 0.5, 0.0),
        intensity: Rgb::splat(f32::MAX),
        falloff: Falloff::InverseSquare,
    };
    for list in [vec![just_below, saturated], vec![saturated, just_below]] {
        let scene = scenes::lit_floor(Material::matte(Rgb::WHITE), list);
        let c = budget(2).trace(&scene, ABOVE, -Vec3::Y).unwrap().counters;
        assert_eq!((c.shadow, c.cut_by_budget), (1, 1), "{c:?}");
        assert_eq!(c.cut_bound, f64::from(below), "{c:?}");
    }
}
