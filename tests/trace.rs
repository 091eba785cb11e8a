//! The ray-tree evaluator: scale invariance of the robust offset, termination, exact counters,
//! the ε bound, work that follows need, per-term outputs, determinism across threads, and media.

mod common;

use common::scenes::{bits, glass_sphere, lights, scene_data_of};
use hall::RayKind;
use hall::attenuation::Attenuation;
use hall::record::{Outcome, RayTree};
use hall::render::{Camera, Samples, render_pixel, render_pixel_color};
use hall::settings::MAX_DEPTH_CAP;
use hall::shapes::{self, ListScene, Plane, Shape, Sky, Surface};
use hall::{
    Fresnel, Light, Lights, Material, Materials, Offset, Problem, Rgb, Settings, Tracer, Vec3,
};
use rayon::prelude::*;

const W: u32 = 120;
const H: u32 = 90;

fn render(tracer: &Tracer, scene: &ListScene, cam: &Camera, w: u32, h: u32) -> Vec<[u8; 3]> {
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|p| {
            render_pixel(tracer, scene, cam, p, (w, h), Samples::ONE)
                .color
                .to_srgb8()
        })
        .collect()
}

/// Fraction of pixels where some channel differs by more than `tol` (8-bit steps).
fn mismatch(a: &[[u8; 3]], b: &[[u8; 3]], tol: u8) -> f64 {
    let bad = a
        .iter()
        .zip(b)
        .filter(|(p, q)| p.iter().zip(q.iter()).any(|(x, y)| x.abs_diff(*y) > tol))
        .count();
    bad as f64 / a.len() as f64
}

fn scaled_scene(scale: f32) -> (ListScene, Camera) {
    let (mut scene, cam) = shapes::default_scene(scale);
    // Attenuation off (T^D is not scale invariant unless T is rescaled) and no falloff.
    scene
        .map_materials(|m| Material {
            tt: Attenuation::None,
            tr: Attenuation::None,
            ..*m
        })
        .unwrap();
    (scene, cam)
}

#[test]
fn robust_offset_is_scale_invariant_and_fixed_epsilon_fails_at_large_scale() {
    let robust = Tracer::new(Settings::default()).unwrap();
    let (s1, c1) = scaled_scene(1.0);
    let base = render(&robust, &s1, &c1, W, H);
    for scale in [1e-2f32, 1e4] {
        let (s, c) = scaled_scene(scale);
        let img = render(&robust, &s, &c, W, H);
        let m = mismatch(&base, &img, 1);
        println!(
            "robust offset, scale {scale:e}: {:.3} % of pixels off by more than 1/255",
            100.0 * m
        );
        assert!(m <= 0.001, "scale {scale}: {:.3} % mismatched", 100.0 * m);
    }
    // The classic fixed epsilon works at scale 1 but its offset vanishes in rounding at 1e4,
    // where the ulp of a coordinate is about 1e-3: shadow acne everywhere.
    let fixed = Tracer::new(Settings {
        offset: Offset::Fixed(1e-4),
        ..Settings::default()
    })
    .unwrap();
    let at_one = mismatch(&base, &render(&fixed, &s1, &c1, W, H), 1);
    let (s, c) = scaled_scene(1e4);
    let at_big = mismatch(&base, &render(&fixed, &s, &c, W, H), 1);
    println!(
        "fixed epsilon 1e-4: {:.2} % off at scale 1, {:.2} % at 1e4",
        100.0 * at_one,
        100.0 * at_big
    );
    assert!(at_one <= 0.001);
    assert!(
        at_big > 0.05,
        "fixed epsilon should fail at scale 1e4, got {:.3} %",
        100.0 * at_big
    );
}

/// Wraps a scene and drops its hits' error bounds, so the robust offset falls back to
/// Wächter & Binder's ulp offset alone (what a host that reports no error bound gets).
struct NoErrorBounds<'a>(&'a ListScene);

impl hall::Scene for NoErrorBounds<'_> {
    fn intersect(&self, ray: &hall::Ray) -> Option<hall::Hit> {
        self.0.intersect(ray).map(|h| hall::Hit { error: 0.0, ..h })
    }
    fn occlusion(&self, ray: &hall::Ray, offset: Offset) -> Result<Rgb, Problem> {
        self.0.occlusion(ray, offset)
    }
    scene_data_of!(0);
}

fn render_dyn(tracer: &Tracer, scene: &dyn hall::Scene, cam: &Camera) -> Vec<[u8; 3]> {
    (0..H)
        .flat_map(|y| (0..W).map(move |x| (x, y)))
        .map(|p| {
            render_pixel(tracer, scene, cam, p, (W, H), Samples::ONE)
                .color
                .to_srgb8()
        })
        .collect()
}

/// The default scene at every scale from 1e-5 to 1e4, with the shapes' error bounds and with
/// none (the tracer then derives a bound from the ray, `hall::scene::derived_error`): the same
/// picture, within 1/255 on 99.9 % of the pixels. Before the derived bound, a host without
/// bounds got Wächter & Binder's ulp offset, whose absolute fallback of 1/65536 under 1/32
/// failed from 1e-3 down (the test this one replaces asserted more than 0.5 % of pixels off at
/// 1e-3).
#[test]
fn offsets_hold_at_every_scale_with_or_without_host_error_bounds() {
    let robust = Tracer::new(Settings::default()).unwrap();
    let (s1, c1) = scaled_scene(1.0);
    let base = render(&robust, &s1, &c1, W, H);
    for scale in [1e-5f32, 1e-4, 1e-3, 1e-2, 1e-1, 1e1, 1e2, 1e3, 1e4] {
        let (s, c) = scaled_scene(scale);
        let with = mismatch(&base, &render_dyn(&robust, &s, &c), 1);
        let without = mismatch(&base, &render_dyn(&robust, &NoErrorBounds(&s), &c), 1);
        println!(
            "scale {scale:e}: host bounds {:.3} %, derived bounds {:.3} % of pixels off by > 1/255",
            100.0 * with,
            100.0 * without
        );
        assert!(
            with <= 0.001,
            "host bounds at {scale:e}: {:.3} %",
            100.0 * with
        );
        assert!(
            without <= 0.001,
            "derived bounds at {scale:e}: {:.3} %",
            100.0 * without
        );
    }
}

fn mirror_pair(mirror: Material) -> ListScene {
    ListScene {
        solids: Vec::new(),
        shapes: vec![
            Shape::Plane(Plane::infinite(
                Vec3::new(0.0, 0.0, -1.0),
                Vec3::Z,
                Surface::Uniform(0),
            )),
            Shape::Plane(Plane::infinite(
                Vec3::new(0.0, 0.0, 1.0),
                -Vec3::Z,
                Surface::Uniform(0),
            )),
        ],
        materials: Materials::new(vec![mirror]).unwrap(),
        lights: lights(vec![Light::point(Vec3::new(0.0, 0.5, 0.0), Rgb::WHITE)]),
        ambient: Rgb::splat(0.1),
        sky: Sky::uniform(Rgb::splat(0.5)),
    }
}

#[test]
fn facing_perfect_mirrors_terminate_at_the_depth_cap() {
    // Fsr = 1 and ksr = 1: the weight never falls, so only the depth cap stops the tree.
    let perfect = Material {
        fsr: Fresnel::Constant(Rgb::WHITE),
        ..Material::mirror()
    };
    let scene = mirror_pair(perfect);
    let tracer = Tracer::new(Settings {
        max_depth: 1_000_000,
        epsilon: 0.0,
        ..Settings::default()
    })
    .unwrap();
    assert_eq!(tracer.settings().max_depth, MAX_DEPTH_CAP);
    let t = tracer
        .trace(&scene, Vec3::ZERO, Vec3::new(0.3, 0.0, 1.0))
        .unwrap();
    let c = t.counters;
    assert_eq!(c.deepest, MAX_DEPTH_CAP);
    assert_eq!(c.reflection, u64::from(MAX_DEPTH_CAP));
    assert_eq!(c.nodes, u64::from(MAX_DEPTH_CAP) + 1);
    assert_eq!(c.cut_by_depth, 1);
    assert!(t.color.is_finite());
}

#[test]
fn facing_mirrors_give_exact_counters_for_each_depth() {
    // A partly diffuse mirror (kdr and ksr both non-zero) facing another; a light between them.
    // Each node casts one shadow ray and one reflected ray; nothing transmits.
    let m = Material {
        kdr: 0.3,
        fdr: Rgb::WHITE,
        ksr: 0.5,
        ..Material::mirror()
    };
    let scene = mirror_pair(m);
    for d in 0..8u32 {
        let tracer = Tracer::new(Settings {
            max_depth: d,
            epsilon: 0.0,
            ..Settings::default()
        })
        .unwrap();
        let c = tracer.trace(&scene, Vec3::ZERO, Vec3::Z).unwrap().counters;
        let d64 = u64::from(d);
        assert_eq!(c.primary, 1);
        assert_eq!(c.reflection, d64, "depth {d}");
        assert_eq!(c.transmission, 0);
        assert_eq!(c.nodes, d64 + 1);
        assert_eq!(c.shadow, d64 + 1);
        assert_eq!(c.deepest, d);
        assert_eq!(c.cut_by_depth, 1);
        assert_eq!(c.cut_by_epsilon, 0);
    }
}

/// One ray onto a glass plane lit from above has exact counters: at depth 1 the primary ray's
/// node casts a shadow ray, a reflected ray and a transmitted ray, both of which escape; at
/// depth 0 it casts the shadow ray alone, and the depth cuts both children.
#[test]
fn glass_plane_gives_exact_counters() {
    let scene = ListScene {
        solids: Vec::new(),
        shapes: vec![Shape::Plane(Plane::infinite(
            Vec3::ZERO,
            Vec3::Y,
            Surface::Uniform(0),
        ))],
        materials: Materials::new(vec![Material::glass()]).unwrap(),
        lights: lights(vec![Light::point(Vec3::new(0.0, 5.0, 0.0), Rgb::WHITE)]),
        ambient: Rgb::BLACK,
        sky: Sky::uniform(Rgb::splat(0.5)),
    };
    let counters = |max_depth| {
        let settings = Settings {
            max_depth,
            epsilon: 0.0,
            ..Settings::default()
        };
        let tracer = Tracer::new(settings).unwrap();
        let r = tracer.trace(&scene, Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.3, -1.0, 0.0));
        r.unwrap().counters
    };
    let c = counters(1);
    assert_eq!(
        (c.primary, c.shadow, c.reflection, c.transmission),
        (1, 1, 1, 1)
    );
    assert_eq!(
        (c.nodes, c.deepest, c.cut_by_depth, c.cut_by_epsilon),
        (1, 1, 0, 0)
    );
    let c = counters(0);
    assert_eq!(
        (c.primary, c.shadow, c.reflection, c.transmission),
        (1, 1, 0, 0)
    );
    assert_eq!((c.nodes, c.deepest, c.cut_by_depth), (1, 0, 2));
}

#[test]
fn epsilon_cut_tree_is_smaller_and_within_the_derived_bound() {
    let (scene, cam) = shapes::default_scene(1.0);
    let depth = 12;
    let full = Tracer::new(Settings {
        max_depth: depth,
        epsilon: 0.0,
        ..Settings::default()
    })
    .unwrap();
    let cut = Tracer::new(Settings {
        max_depth: depth,
        epsilon: 0.02,
        ..Settings::default()
    })
    .unwrap();
    // Largest radiance a branch can return in this scene: every material has kdr + ksr ≤ 1,
    // kst ≤ 1, colors ≤ 1, and reflected plus transmitted weight ≤ 1, so one node adds at most
    // L_local = Σ Il + Ia (max channel) and passes on at most what its children return; over at
    // most depth + 1 levels, ending in the sky: L_max = (depth + 1) L_local + sky_max.
    let l_local: f32 = scene
        .lights
        .as_slice()
        .iter()
        .map(|l| l.intensity().max_channel())
        .sum::<f32>()
        + scene.ambient.max_channel();
    let l_max = (depth + 1) as f32 * l_local
        + scene
            .sky
            .horizon
            .max_channel()
            .max(scene.sky.zenith.max_channel());
    let (mut nodes_full, mut nodes_cut, mut worst_ratio, mut max_diff) = (0u64, 0u64, 0f32, 0f32);
    for y in (0..H).step_by(3) {
        for x in (0..W).step_by(3) {
            let (o, d) = cam.ray(x as f32 + 0.5, y as f32 + 0.5, W, H);
            let a = full.trace(&scene, o, d).unwrap();
            let b = cut.trace(&scene, o, d).unwrap();
            nodes_full += a.counters.nodes;
            nodes_cut += b.counters.nodes;
            let diff = (a.color - b.color).map(f32::abs).max_channel();
            let bound = b.counters.cut_weight as f32 * l_max;
            assert!(
                diff <= bound + 1e-6,
                "pixel ({x},{y}): diff {diff} > bound {bound}"
            );
            // The cut only ever removes light (black bottom): the cut tree is never brighter.
            assert!((b.color - a.color).max_channel() <= 1e-6);
            max_diff = max_diff.max(diff);
            if bound > 0.0 {
                worst_ratio = worst_ratio.max(diff / bound);
            }
        }
    }
    println!(
        "nodes: full {nodes_full}, ε-cut {nodes_cut}; max |Δ| {max_diff:.5}; worst Δ/bound {worst_ratio:.4}"
    );
    assert!(nodes_cut < nodes_full);
}

/// Tracers with `base` as it is but a shadow ray for every light (light ε 0), and with light
/// ε `light`.
fn every_light_and_cut(base: Settings, light: f32) -> (Tracer, Tracer) {
    let every = Settings {
        light_epsilon: 0.0,
        ..base
    };
    let cut = Settings {
        light_epsilon: light,
        ..base
    };
    (Tracer::new(every).unwrap(), Tracer::new(cut).unwrap())
}

/// The light ε cuts lights as ε cuts branches: the reflected and transmitted tree stays as it
/// is, every shadow ray saved is a counted cut, and the light lost is at most the cut lights'
/// summed weight times the brightest light (each cut light could add at most its weight times
/// its intensity). At the default light ε (2⁻²⁴) that bound is below f32's resolution of the
/// light and the colors move by no more, while a quarter of the default scene's shadow rays and
/// half of the glass scene's are saved; at light ε = ε the cut goes further.
#[test]
fn light_epsilon_loses_at_most_its_weight_and_keeps_the_tree() {
    let default_light = hall::settings::DEFAULT_LIGHT_EPSILON;
    // The default and glass scenes at the default light ε and at ε (the general light loop's
    // cuts: the sharp highlights' lobe tails make most of them), and the matte scene at a
    // coarse ε (the diffuse-only loop's: a lamp on a matte wall is never dimmer than 2⁻²⁴, or
    // than 1/1024).
    // The glass scene also at ε = 0 (depth 6): the light ε does not depend on ε.
    let (d, g, m) = (
        shapes::default_scene as fn(f32) -> (ListScene, Camera),
        shapes::glass_scene as fn(f32) -> (ListScene, Camera),
        shapes::diffuse_scene as fn(f32) -> (ListScene, Camera),
    );
    let eps = 1.0 / 1024.0;
    for (name, make, epsilon, max_depth, light, min_saved) in [
        ("default", d, eps, 12, default_light, 0.15),
        ("glass", g, eps, 12, default_light, 0.4),
        ("glass, ε = 0", g, 0.0, 6, default_light, 0.4),
        ("default", d, eps, 12, eps, 0.25),
        ("glass", g, eps, 12, eps, 0.6),
        ("diffuse", m, 0.25, 12, 0.25, 0.05),
    ] {
        let (scene, cam) = make(1.0);
        let base = Settings {
            epsilon,
            max_depth,
            ..Settings::default()
        };
        let (full, cut) = every_light_and_cut(base, light);
        // The example scenes' lights have no falloff: what reaches a hit is the intensity.
        let i_max = scene
            .lights
            .as_slice()
            .iter()
            .map(|l| l.intensity().max_channel())
            .fold(0.0f32, f32::max);
        let (mut saved, mut lights_cut, mut shadow, mut worst, mut most) =
            (0u64, 0u64, 0u64, 0f32, 0f32);
        for y in (0..H).step_by(2) {
            for x in (0..W).step_by(2) {
                let (o, d) = cam.ray(x as f32 + 0.5, y as f32 + 0.5, W, H);
                let a = full.trace(&scene, o, d).unwrap();
                let b = cut.trace(&scene, o, d).unwrap();
                let (ca, cb) = (a.counters, b.counters);
                let tree = |c: &hall::Counters| {
                    (
                        c.primary,
                        c.reflection,
                        c.transmission,
                        c.nodes,
                        c.cut_by_depth,
                    )
                };
                assert_eq!(tree(&ca), tree(&cb), "{name} ({x},{y}): the tree moved");
                assert!(cb.shadow <= ca.shadow);
                let cuts = cb.cut_by_epsilon - ca.cut_by_epsilon;
                assert!(
                    ca.shadow - cb.shadow <= cuts,
                    "{name} ({x},{y}): an uncounted cut"
                );
                saved += ca.shadow - cb.shadow;
                shadow += ca.shadow;
                lights_cut += cuts;
                let bound = (cb.cut_weight - ca.cut_weight) as f32 * i_max;
                // Each cut light's weight is below the light ε.
                assert!(bound <= cuts as f32 * light * i_max * (1.0 + 1e-6));
                for (fa, fb) in a.color.to_array().into_iter().zip(b.color.to_array()) {
                    let lost = fa - fb;
                    most = most.max(lost.abs());
                    // Cutting only removes light; the rest is summed in another order.
                    assert!(
                        lost >= -1e-6 * fa.max(1.0) && lost <= bound + 1e-6 * fa.max(1.0),
                        "{name} ({x},{y}): lost {lost}, bound {bound}"
                    );
                    if lost > 1e-5 {
                        worst = worst.max(lost / bound);
                    }
                }
            }
        }
        println!(
            "{name}, light ε {light:e}: {saved} of {shadow} shadow rays saved, {lights_cut} lights cut, largest change {most:e}, worst lost/bound {worst:.3}"
        );
        assert!(
            saved as f64 >= min_saved * shadow as f64,
            "{name}: {saved} of {shadow} shadow rays saved"
        );
        if light == default_light {
            // What the default cut moves is below an f32 step of a unit color.
            assert!(most <= f32::EPSILON, "{name}: a color moved by {most:e}");
        }
    }
}

/// The cut weighs a light by the path that reaches the hit, not by the light alone: a lamp low
/// over a matte floor (N·L ≈ 0.24) is cut where the floor is seen through a weak mirror (path
/// weight 0.1: the light's weight 0.024 is below ε = 0.05, the branch's 0.1 is not), and not
/// where the floor is seen directly (weight 0.24).
#[test]
fn light_epsilon_weighs_a_light_by_its_path() {
    let weak_mirror = Material {
        ksr: 0.1,
        fsr: Fresnel::Constant(Rgb::WHITE),
        // A highlight too sharp to reach the lamp: the mirror's own light is no question.
        n: 1e6,
        ..Material::mirror()
    };
    let scene = ListScene {
        solids: Vec::new(),
        shapes: vec![
            Shape::Plane(Plane::infinite(Vec3::X, -Vec3::X, Surface::Uniform(0))),
            Shape::Plane(Plane::infinite(Vec3::ZERO, Vec3::Y, Surface::Uniform(1))),
        ],
        materials: Materials::new(vec![weak_mirror, Material::matte(Rgb::WHITE)]).unwrap(),
        lights: lights(vec![Light::point(Vec3::new(-8.0, 2.0, 0.0), Rgb::WHITE)]),
        ambient: Rgb::BLACK,
        sky: Sky::uniform(Rgb::BLACK),
    };
    let settings = Settings {
        epsilon: 0.05,
        ..Settings::default()
    };
    let (full, cut) = every_light_and_cut(settings, 0.05);
    // Through the mirror: it reflects (1, −0.25, 0) down onto the floor at the origin.
    let (o, d) = (Vec3::new(0.0, 0.5, 0.0), Vec3::new(1.0, -0.25, 0.0));
    let (a, b) = (
        full.trace(&scene, o, d).unwrap(),
        cut.trace(&scene, o, d).unwrap(),
    );
    assert_eq!((a.counters.nodes, b.counters.nodes), (2, 2));
    assert_eq!(
        a.counters.shadow, 1,
        "the floor's shadow ray, without the cut"
    );
    assert_eq!(
        b.counters.shadow, 0,
        "the floor's light, weight 0.1 × 0.24, is cut"
    );
    assert_eq!(b.counters.cut_by_epsilon, a.counters.cut_by_epsilon + 1);
    assert!(a.color.max_channel() > 0.0 && b.color.is_black());
    // Directly: the same floor point, the same light, weight 0.24: not cut.
    let d = Vec3::new(0.0, -1.0, 0.0);
    let (a, b) = (
        full.trace(&scene, o, d).unwrap(),
        cut.trace(&scene, o, d).unwrap(),
    );
    assert_eq!((a.counters.shadow, b.counters.shadow), (1, 1));
    assert_eq!(bits(a.color), bits(b.color));
}

/// The light ε's boundary, exactly: a colored light straight above a white matte floor, seen
/// straight down, has weight max_c(w·c)/max_c(I) = 1 (w = 1, c = I · N·L with N·L = 1). The
/// brightest channel is red, green and blue in turn, so a weight that left a channel out of
/// either maximum would be 2 or 4 for one of them. At light ε 1 the light keeps its shadow ray
/// (the cut is for weights *below* it); one ulp above 1 it is cut, counted, and its weight, 1,
/// is what `cut_weight` records.
#[test]
fn light_epsilon_cuts_below_it_and_keeps_what_is_at_it() {
    for intensity in [
        Rgb::new(1.0, 0.25, 0.5),
        Rgb::new(0.25, 1.0, 0.5),
        Rgb::new(0.25, 0.5, 1.0),
    ] {
        let scene = ListScene {
            solids: Vec::new(),
            shapes: vec![Shape::Plane(Plane::infinite(
                Vec3::ZERO,
                Vec3::Y,
                Surface::Uniform(0),
            ))],
            materials: Materials::new(vec![Material::matte(Rgb::WHITE)]).unwrap(),
            lights: lights(vec![Light::point(Vec3::new(0.0, 2.0, 0.0), intensity)]),
            ambient: Rgb::BLACK,
            sky: Sky::uniform(Rgb::BLACK),
        };
        let (o, d) = (Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, -1.0, 0.0));
        let trace = |light_epsilon: f32| {
            Tracer::new(Settings {
                light_epsilon,
                ..Settings::default()
            })
            .unwrap()
            .trace(&scene, o, d)
            .unwrap()
        };
        let every = trace(0.0);
        assert_eq!(every.counters.shadow, 1);
        assert_eq!(bits(every.color), bits(intensity));
        let at = trace(1.0);
        assert_eq!(
            at.counters, every.counters,
            "{intensity:?}: a weight of exactly light ε is kept"
        );
        assert_eq!(bits(at.color), bits(every.color));
        let above = trace(1.0f32.next_up());
        assert_eq!(above.counters.shadow, 0, "{intensity:?}");
        assert_eq!(
            above.counters.cut_by_epsilon,
            every.counters.cut_by_epsilon + 1
        );
        assert_eq!(above.counters.cut_weight, every.counters.cut_weight + 1.0);
        assert!(above.color.is_black());
    }
}

#[test]
fn work_follows_need() {
    let (mut scene, cam) = shapes::default_scene(1.0);
    let tracer = Tracer::new(Settings::default()).unwrap();
    let count = |scene: &ListScene| {
        let mut c = hall::Counters::default();
        for y in (0..H).step_by(4) {
            for x in (0..W).step_by(4) {
                c.add(&render_pixel(&tracer, scene, &cam, (x, y), (W, H), Samples::ONE).counters);
            }
        }
        c
    };
    let c = count(&scene);
    assert!(c.transmission > 0 && c.reflection > 0);
    // Opaque scene: no transmitted ray.
    scene
        .map_materials(|m| {
            if m.transmits() {
                Material::plastic(Rgb::new(0.5, 0.5, 0.5))
            } else {
                *m
            }
        })
        .unwrap();
    let c = count(&scene);
    assert_eq!(c.transmission, 0);
    assert!(c.reflection > 0);
    // Only kdr non-zero: no secondary ray at all.
    scene
        .map_materials(|m| Material::matte(m.fdr.max_channel().max(0.2) * Rgb::WHITE))
        .unwrap();
    let c = count(&scene);
    assert_eq!((c.reflection, c.transmission), (0, 0));
    assert!(c.shadow > 0);
}

#[test]
fn per_term_outputs_sum_to_the_total() {
    let (scene, cam) = shapes::default_scene(1.0);
    let tracer = Tracer::new(Settings {
        bottom: hall::Bottom::Ambient,
        ..Settings::default()
    })
    .unwrap();
    let mut checked = 0;
    for y in (0..H).step_by(2) {
        for x in (0..W).step_by(2) {
            let (o, d) = cam.ray(x as f32 + 0.5, y as f32 + 0.5, W, H);
            let t = tracer.trace(&scene, o, d).unwrap();
            for sum in [
                t.terms.total() + t.background,
                t.first_hit.total() + t.background,
            ] {
                let err = (sum - t.color).map(f32::abs).max_channel();
                assert!(
                    err <= 1e-5 * t.color.max_channel().max(1.0),
                    "({x},{y}): {sum:?} vs {:?}",
                    t.color
                );
            }
            checked += 1;
        }
    }
    assert!(checked > 1000);
}

#[test]
fn parallel_render_is_bit_identical_to_one_thread() {
    let (scene, cam) = shapes::default_scene(1.0);
    let tracer = Tracer::new(Settings::default()).unwrap();
    let pixel = |i: u32| {
        render_pixel(
            &tracer,
            &scene,
            &cam,
            (i % W, i / W),
            (W, H),
            Samples::new(4).unwrap(),
        )
        .color
    };
    let serial: Vec<Rgb> = (0..W * H).map(pixel).collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(4)
        .build()
        .unwrap();
    let parallel: Vec<Rgb> = pool.install(|| (0..W * H).into_par_iter().map(pixel).collect());
    let bits = |v: &[Rgb]| {
        v.iter()
            .flat_map(|c| c.to_array().map(f32::to_bits))
            .collect::<Vec<u32>>()
    };
    assert_eq!(bits(&serial), bits(&parallel));
}

#[test]
fn ray_starting_inside_glass_exits_with_indices_swapped() {
    let glass = Material {
        tt: Attenuation::None,
        ..Material::glass()
    };
    let scene = ListScene {
        solids: Vec::new(),
        shapes: vec![glass_sphere(Vec3::ZERO, 1.0, 0)],
        materials: Materials::new(vec![glass]).unwrap(),
        lights: Lights::default(),
        ambient: Rgb::BLACK,
        sky: Sky::uniform(Rgb::WHITE),
    };
    let tracer = Tracer::new(Settings {
        max_depth: 1,
        epsilon: 0.0,
        ..Settings::default()
    })
    .unwrap();
    let origin = Vec3::new(0.0, 0.4, 0.0);
    let mut tree = RayTree::new();
    tracer
        .trace_with(&scene, origin, Vec3::X, &mut tree)
        .unwrap();
    let t = tree
        .nodes
        .iter()
        .find(|n| n.kind == RayKind::Transmission && n.parent == Some(0))
        .expect("the root's transmitted ray");
    let p = tree.nodes[0].point.unwrap();
    let n_out = p.normalize();
    // Inside → outside: η_i = glass, η_t = air. Snell: η_glass sin θi = η_air sin θt.
    let sin_i = n_out.cross(Vec3::X).length();
    let sin_t = n_out.cross(t.direction).length();
    assert!(
        (hall::ior::GLASS * sin_i - hall::ior::AIR * sin_t).abs() < 1e-5,
        "{sin_i} {sin_t}"
    );
    assert!(
        t.direction.dot(n_out) > 0.0,
        "the transmitted ray leaves the sphere"
    );
    // Past the critical angle from inside there is no transmitted ray: TIR sends it all back.
    let origin = Vec3::new(0.0, 0.8, 0.0);
    let mut tree = RayTree::new();
    let tr = tracer
        .trace_with(&scene, origin, Vec3::X, &mut tree)
        .unwrap();
    assert_eq!(tr.counters.transmission, 0);
    assert_eq!(tr.counters.reflection, 1);
    let r = tree
        .nodes
        .iter()
        .find(|n| n.kind == RayKind::Reflection && n.parent == Some(0))
        .unwrap();
    assert_eq!(r.weight, Rgb::WHITE, "TIR reflects everything");
}

#[test]
fn nested_dielectrics_use_the_surrounding_medium() {
    // A glass sphere inside a water sphere. A ray through both, off-axis: when it leaves the
    // glass it enters water (ior::WATER), not air.
    let water = Material {
        tt: Attenuation::None,
        ..Material::water()
    };
    let glass = Material {
        tt: Attenuation::None,
        ..Material::glass()
    };
    let scene = ListScene {
        solids: Vec::new(),
        shapes: vec![
            glass_sphere(Vec3::ZERO, 2.0, 0),
            glass_sphere(Vec3::ZERO, 1.0, 1),
        ],
        materials: Materials::new(vec![water, glass]).unwrap(),
        lights: Lights::default(),
        ambient: Rgb::BLACK,
        sky: Sky::uniform(Rgb::WHITE),
    };
    let tracer = Tracer::new(Settings {
        max_depth: 4,
        epsilon: 0.0,
        ..Settings::default()
    })
    .unwrap();
    let mut tree = RayTree::new();
    tracer
        .trace_with(&scene, Vec3::new(-5.0, 0.3, 0.0), Vec3::X, &mut tree)
        .unwrap();
    // Follow the chain of transmitted rays from the root: into water, into glass, out of glass.
    let chain = transmitted_chain(&tree);
    assert!(
        chain.len() >= 3,
        "{} transmitted rays in the chain",
        chain.len()
    );
    let exit_glass = chain[2];
    let parent = &tree.nodes[exit_glass.parent.unwrap()];
    assert_eq!(parent.outcome, Outcome::Hit);
    let p = parent.point.unwrap();
    assert!(
        (p.length() - 1.0).abs() < 1e-4,
        "the glass exit is on the inner sphere"
    );
    let n_out = p.normalize();
    let sin_i = n_out.cross(parent.direction).length();
    let sin_t = n_out.cross(exit_glass.direction).length();
    assert!(
        (hall::ior::GLASS * sin_i - hall::ior::WATER * sin_t).abs() < 1e-5,
        "glass → water: {sin_i} {sin_t}"
    );
}

/// The chain of transmitted rays from the root of `tree`, in order.
fn transmitted_chain(tree: &RayTree) -> Vec<&hall::record::TreeNode> {
    let mut chain = Vec::new();
    let mut at = 0;
    while let Some(i) = tree
        .nodes
        .iter()
        .position(|n| n.kind == RayKind::Transmission && n.parent == Some(at))
    {
        chain.push(&tree.nodes[i]);
        at = i;
    }
    chain
}

#[test]
fn deeply_nested_media_are_all_tracked() {
    // Twelve concentric diamond shells, pure transmitters (no reflected ray), so a ray through
    // them crosses 24 interfaces. Only the outermost two are diamond/air: the 22 inner ones are
    // index-matched and pass the ray straight on. So the ray must leave exactly as it leaves a
    // single diamond sphere. A media stack that dropped entries (an array of 8 did) pops back to
    // air while still inside diamond, and the inner exits refract.
    let clear = Material {
        ksr: 0.0,
        fst: Fresnel::Constant(Rgb::WHITE),
        tt: Attenuation::None,
        ..Material::diamond()
    };
    let shells = 12;
    let scene = |count: usize| ListScene {
        solids: Vec::new(),
        shapes: (0..count)
            .map(|k| glass_sphere(Vec3::ZERO, 2.0 - 0.15 * k as f32, 0))
            .collect(),
        materials: Materials::new(vec![clear]).unwrap(),
        lights: Lights::default(),
        ambient: Rgb::BLACK,
        sky: Sky::uniform(Rgb::WHITE),
    };
    let tracer = Tracer::new(Settings {
        max_depth: MAX_DEPTH_CAP,
        epsilon: 0.0,
        ..Settings::default()
    })
    .unwrap();
    let (origin, dir) = (Vec3::new(-5.0, 0.37, 0.21), Vec3::X);
    let mut one = RayTree::new();
    tracer.trace_with(&scene(1), origin, dir, &mut one).unwrap();
    let mut many = RayTree::new();
    tracer
        .trace_with(&scene(shells), origin, dir, &mut many)
        .unwrap();
    let (one, many) = (transmitted_chain(&one), transmitted_chain(&many));
    assert_eq!(one.len(), 2);
    assert_eq!(many.len(), 2 * shells, "every interface crossed once");
    // Inside, every index-matched crossing keeps the direction of the first refraction.
    for n in &many[1..many.len() - 1] {
        assert!(
            (n.direction - many[0].direction).length() < 1e-6,
            "an inner, index-matched crossing bent the ray: {} vs {}",
            n.direction,
            many[0].direction
        );
    }
    let (a, b) = (
        one.last().unwrap().direction,
        many.last().unwrap().direction,
    );
    assert!(
        (a - b).length() < 1e-5,
        "exit through 12 shells {b} differs from exit through one {a}"
    );
    assert!(a.dot(dir) < 0.9999, "the outer surface did refract: {a}");
}

#[test]
fn color_only_traces_are_the_full_traces_bit_for_bit() {
    // trace_color skips the six-term breakdowns, nothing else: same color and counters, in
    // every scene kind (mirrors and glass, nested dielectrics and TIR, diffuse only), with ε
    // cuts (of shadow rays too), depth cuts and every bottom.
    for (name, (scene, cam)) in [
        ("default", shapes::default_scene(1.0)),
        ("glass", shapes::glass_scene(1.0)),
        ("diffuse", shapes::diffuse_scene(1.0)),
    ] {
        let default_light = hall::settings::DEFAULT_LIGHT_EPSILON;
        for (depth, eps, bottom, light_epsilon) in [
            (12, 1.0 / 1024.0, hall::Bottom::Black, default_light),
            (3, 0.0, hall::Bottom::Background, 0.0),
            (32, 1.0 / 64.0, hall::Bottom::Ambient, default_light),
            (12, 1.0 / 1024.0, hall::Bottom::Black, 1.0 / 1024.0),
        ] {
            let tracer = Tracer::new(Settings {
                max_depth: depth,
                epsilon: eps,
                bottom,
                light_epsilon,
                ..Settings::default()
            })
            .unwrap();
            let (w, h) = (48, 36);
            let mut nodes = 0;
            for y in 0..h {
                for x in 0..w {
                    // Four samples (the grid's mean) and one (the color-only path returns the
                    // trace's color as it is).
                    for samples in [4, 1].map(|n| Samples::new(n).unwrap()) {
                        let full = render_pixel(&tracer, &scene, &cam, (x, y), (w, h), samples);
                        let color =
                            render_pixel_color(&tracer, &scene, &cam, (x, y), (w, h), samples);
                        // Bit for bit (== would let −0.0 pass for 0.0).
                        assert_eq!(
                            bits(full.color),
                            bits(color.color),
                            "{name} {depth} {eps} ({x}, {y})"
                        );
                        // `cut_weight` is an f64 sum, per sample then per pixel in one and in
                        // place in the other: with the many small weights of cut lights its last
                        // bit can differ (it does at pixel (20, 12) of the default scene).
                        let (a, b) = (full.counters.cut_weight, color.counters.cut_weight);
                        assert!(
                            (a - b).abs() <= 1e-12 * a.max(b),
                            "{name} ({x}, {y}): {a} {b}"
                        );
                        let weightless = |c: hall::Counters| hall::Counters {
                            cut_weight: 0.0,
                            ..c
                        };
                        assert_eq!(
                            weightless(full.counters),
                            weightless(color.counters),
                            "{name} ({x}, {y})"
                        );
                        assert_eq!(full.failed, color.failed);
                        nodes += full.counters.nodes;
                    }
                }
            }
            // The trees were real ones: deep for glass, one node per sample when diffuse.
            assert!(nodes > 4000, "{name}: {nodes} nodes");
            let (o, d) = cam.ray(24.5, 18.5, w, h);
            let t = tracer.trace(&scene, o, d).unwrap();
            let c = tracer.trace_color(&scene, o, d).unwrap();
            assert_eq!((bits(t.color), t.counters), (bits(c.color), c.counters));
            assert_eq!(t.first, c.first, "{name}: the same first hit");
        }
    }
    // Bad rays are rejected the same way.
    let tracer = Tracer::new(Settings::default()).unwrap();
    let (scene, _) = shapes::default_scene(1.0);
    assert_eq!(
        tracer
            .trace_color(&scene, Vec3::ZERO, Vec3::ZERO)
            .unwrap_err(),
        tracer.trace(&scene, Vec3::ZERO, Vec3::ZERO).unwrap_err()
    );
    assert_eq!(
        tracer.trace(&scene, Vec3::ZERO, Vec3::ZERO).unwrap_err(),
        hall::TraceError::InvalidRay(Problem::RayDirection)
    );
}

/// A shader with the public methods alone, each the inner shader's: what a host writes. It has
/// none of the built-in shaders' fast paths (they take an argument only the crate can make), so
/// the tracer sums its light terms, shades every light before the light ε cuts it, and takes
/// the diffuse-only loop with the summed color.
struct PublicOnly<S>(S);

impl<S: hall::Shader> hall::Shader for PublicOnly<S> {
    fn light_terms(
        &self,
        m: &Material,
        g: &hall::ShadingGeometry,
        light: &hall::LightSample,
    ) -> hall::shading::LightTerms {
        self.0.light_terms(m, g, light)
    }
    fn ambient(&self, m: &Material, g: &hall::ShadingGeometry, ia: Rgb) -> Rgb {
        self.0.ambient(m, g, ia)
    }
    fn ray_weights(&self, m: &Material, g: &hall::ShadingGeometry) -> hall::shading::RayWeights {
        self.0.ray_weights(m, g)
    }
}

/// A host's shader that implements only the public methods, with the Hall shader's terms,
/// renders what the Hall shader renders, bit for bit: every pixel's color, terms and first
/// hit, for both traces, on the default, glass and diffuse scenes, for every power method and
/// the Phong shader, at the default light ε and with it off. The built-ins' fast paths change
/// no answer, only the work: the tree is the same but for the lights the Hall shader cuts
/// unshaded (then counted as cut, with the light ε as their weight), which the host's shader
/// shades and the light ε cuts, or finds black. With the light ε off the counters agree too.
#[test]
fn a_shader_with_the_public_methods_alone_renders_the_built_in_image() {
    fn check<S: hall::Shader + Copy>(shader: S, what: &str) {
        for light_epsilon in [hall::settings::DEFAULT_LIGHT_EPSILON, 0.0] {
            let settings = Settings {
                light_epsilon,
                ..Settings::default()
            };
            let built_in = Tracer::with_shader(settings, shader).unwrap();
            let host = Tracer::with_shader(settings, PublicOnly(shader)).unwrap();
            let (w, h) = (64, 48);
            for (name, (scene, cam)) in [
                ("default", shapes::default_scene(1.0)),
                ("glass", shapes::glass_scene(1.0)),
                ("diffuse", shapes::diffuse_scene(1.0)),
            ] {
                for y in 0..h {
                    for x in 0..w {
                        let at = format!("{what}, {name}, light ε {light_epsilon:e} ({x}, {y})");
                        let (o, d) = cam.ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
                        let a = built_in.trace(&scene, o, d).unwrap();
                        let b = host.trace(&scene, o, d).unwrap();
                        assert_eq!(bits(a.color), bits(b.color), "{at}");
                        assert_eq!(
                            a.terms.to_array().map(bits),
                            b.terms.to_array().map(bits),
                            "{at}"
                        );
                        assert_eq!(
                            a.first_hit.to_array().map(bits),
                            b.first_hit.to_array().map(bits),
                            "{at}"
                        );
                        let c = host.trace_color(&scene, o, d).unwrap();
                        assert_eq!((bits(c.color), c.counters), (bits(b.color), b.counters));
                        let (ca, cb) = (a.counters, b.counters);
                        let same = |c: hall::Counters| hall::Counters {
                            cut_by_epsilon: 0,
                            cut_weight: 0.0,
                            cut_bound: 0.0,
                            ..c
                        };
                        assert_eq!(same(ca), same(cb), "{at}");
                        assert!(ca.cut_by_epsilon >= cb.cut_by_epsilon, "{at}");
                        if light_epsilon == 0.0 {
                            assert_eq!(ca, cb, "{at}: no light is cut unshaded");
                        }
                    }
                }
            }
        }
    }
    for p in [
        hall::PowerMethod::Powf,
        hall::PowerMethod::Integer,
        hall::PowerMethod::Schlick,
    ] {
        check(hall::HallShader::with_power(p), &format!("{p:?}"));
    }
    check(hall::PhongShader, "Phong");
}

/// The default scene rendered whole by a host's shader with the public methods alone is the
/// Hall shader's image, byte for byte in 8-bit sRGB (the render loop every example uses).
#[test]
fn a_shader_with_the_public_methods_alone_renders_the_default_scene_byte_for_byte() {
    let (scene, cam) = shapes::default_scene(1.0);
    let built_in = Tracer::new(Settings::default()).unwrap();
    let host =
        Tracer::with_shader(Settings::default(), PublicOnly(hall::HallShader::POWF)).unwrap();
    let (w, h) = (160, 120);
    let image = |t: &dyn Fn(u32, u32) -> [u8; 3]| -> Vec<[u8; 3]> {
        (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .map(|(x, y)| t(x, y))
            .collect()
    };
    let a = image(&|x, y| {
        render_pixel(&built_in, &scene, &cam, (x, y), (w, h), Samples::ONE)
            .color
            .to_srgb8()
    });
    let b = image(&|x, y| {
        render_pixel(&host, &scene, &cam, (x, y), (w, h), Samples::ONE)
            .color
            .to_srgb8()
    });
    assert_eq!(a, b);
    // Not a blank image: the scene's four materials show.
    let distinct: std::collections::BTreeSet<[u8; 3]> = a.iter().copied().collect();
    assert!(distinct.len() > 1000, "{} distinct colors", distinct.len());
}
