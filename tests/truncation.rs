//! The certified truncation bound ([`hall::Counters::cut_bound`], the pixels of
//! [`hall::render::render_image_bounded`]) holds pixel by pixel: on small images of the default,
//! glass and prism (dispersive) scenes and on random scenes, every pixel's measured error
//! against the f64 reference renderer (`hall::reference::render`, ε = 0, no light ε, no budget,
//! depth 16, the same Fresnel formulas) is at most its reported bound plus the documented f32
//! rounding allowance ([`allowance`], docs/stability.md "Truncation bound"). A bound made
//! deliberately wrong (halved, [`hall::bound::RadianceBound::scaled`]) fails the same check,
//! so the check is not vacuous.
//!
//! `cargo test -p hall-tools --test truncation -- --nocapture` prints, per scene, the largest
//! error, the largest bound and their looseness (docs/stability.md quotes them).

mod common;

use common::host::ABOVE;
use common::scenes::lit_floor;
use hall::bound::RadianceBound;
use hall::reference::render::{Reference, Scene64};
use hall::render::{Camera, Samples, render_pixel_bounded_into};
use hall::shapes::{self, ListScene};
use hall::{Bottom, Counters, Settings, Tracer};

const W: u32 = 32;
const H: u32 = 24;

/// The f32 rounding allowance for a pixel whose reference color's largest channel is `c`: the
/// f32 tracer and the f64 reference differ by rounding even where nothing is cut (f32
/// arithmetic over a tree of up to a dozen levels, f32 ray setup and intersections, and the
/// f32 conductor Fresnel formula, which loses most near grazing incidence: up to 0.5 % of the
/// pixel on random gold scenes). Measured at below 1.1 × 10⁻³ · (1 + c) over thousands of
/// random scenes; 2⁻⁸ · (1 + c) leaves room. On an edge (a silhouette, a shadow's edge, a jump
/// of the sky), where f32 and f64 rays land on different sides, the reference's own spread
/// over rays 10⁻³ pixel off the centre is allowed on top ([`measure_with`]).
fn allowance(c: f64) -> f64 {
    (1.0 + c) / 256.0
}

/// Per pixel: (error against the reference, reported bound, the reference's largest channel
/// plus 256 × its spread over rays 10⁻³ pixel off the centre), so that [`allowance`] of the
/// third is the rounding allowance plus that spread.
fn measure(
    scene: &ListScene,
    cam: &Camera,
    settings: Settings,
    bound: impl Fn(RadianceBound) -> RadianceBound,
) -> Vec<(f64, f64, f64)> {
    measure_with(scene, cam, settings, bound, (W, H))
}

/// [`measure`] with the true bound, at `size`.
fn measure_at(
    scene: &ListScene,
    cam: &Camera,
    settings: Settings,
    size: (u32, u32),
) -> Vec<(f64, f64, f64)> {
    measure_with(scene, cam, settings, |b| b, size)
}

fn measure_with(
    scene: &ListScene,
    cam: &Camera,
    settings: Settings,
    bound: impl Fn(RadianceBound) -> RadianceBound,
    (w, h): (u32, u32),
) -> Vec<(f64, f64, f64)> {
    let tracer = Tracer::new(settings).unwrap();
    let b = bound(tracer.radiance_bound(scene));
    let reference = Reference {
        scene: Scene64::from_list(scene, false),
        ..Reference::new(scene, cam)
    };
    assert!(reference.max_depth >= settings.max_depth);
    let mut out = Vec::new();
    let mut counters = Counters::default();
    for y in 0..h {
        for x in 0..w {
            let (p, failed, _) = render_pixel_bounded_into(
                &tracer,
                scene,
                &b,
                cam,
                (x, y),
                (w, h),
                Samples::ONE,
                &mut counters,
            );
            assert_eq!(failed, 0);
            let r = reference
                .render_pixel((x, y), (w, h), Samples::ONE, &mut Counters::default())
                .to_array();
            let c = p.color.to_array().map(f64::from);
            let err = (0..3).map(|k| (c[k] - r[k]).abs()).fold(0.0, f64::max);
            // The reference's spread over rays 10⁻³ pixel off the centre: where the pixel
            // sits on an edge (a silhouette, a shadow's edge, a jump of the sky or a texture,
            // seen directly or in a mirror), the f32 and f64 rays, which differ by rounding,
            // can land on either side, and the difference is geometry, not truncation.
            let mut spread = 0.0f64;
            for (dx, dy) in [(1e-3, 0.0), (-1e-3, 0.0), (0.0, 1e-3), (0.0, -1e-3)] {
                let (o, d) =
                    reference
                        .camera
                        .ray(f64::from(x) + 0.5 + dx, f64::from(y) + 0.5 + dy, w, h);
                let q = reference.trace(o, d, &mut Counters::default()).to_array();
                spread = (0..3).map(|k| (q[k] - r[k]).abs()).fold(spread, f64::max);
            }
            out.push((err, p.bound, r[0].max(r[1]).max(r[2]) + 256.0 * spread));
        }
    }
    out
}

/// Whether a pixel's error is within its bound plus the allowance (a NaN is not).
fn within(&(e, b, c): &(f64, f64, f64)) -> bool {
    e <= b + allowance(c)
}

/// The pixels whose error exceeds their bound plus the allowance.
fn violations(px: &[(f64, f64, f64)]) -> usize {
    px.iter().filter(|p| !within(p)).count()
}

fn report(name: &str, px: &[(f64, f64, f64)]) {
    let max_err = px.iter().map(|p| p.0).fold(0.0, f64::max);
    let max_bound = px.iter().map(|p| p.1).fold(0.0, f64::max);
    let mean_bound = px.iter().map(|p| p.1).sum::<f64>() / px.len() as f64;
    let excess = px.iter().map(|p| p.0 - p.1).fold(f64::MIN, f64::max);
    println!(
        "{name}: max error {max_err:.3e}, max bound {max_bound:.3e}, mean bound \
         {mean_bound:.3e}, looseness (max bound / max error) {:.1}, largest error − bound \
         {excess:.3e}",
        max_bound / max_err
    );
}

fn scenes() -> Vec<(&'static str, ListScene, Camera)> {
    let mut v = Vec::new();
    for (name, f) in [
        (
            "default",
            shapes::default_scene as fn(f32) -> (ListScene, Camera),
        ),
        ("glass", shapes::glass_scene),
        ("prism", shapes::prism_scene),
    ] {
        let (s, c) = f(1.0);
        v.push((name, s, c));
    }
    v
}

/// The color-only bounded trace (`trace_color_bounded_into`) is the bounded trace
/// (`trace_bounded`): the same color and counters, the cut bound included, bit for bit, with
/// and without an error budget, over a grid of pixels of the example scenes.
#[test]
fn color_only_bounded_traces_are_the_bounded_traces_bit_for_bit() {
    let bits = |c: hall::Rgb| [c.r, c.g, c.b].map(f32::to_bits);
    for (name, scene, cam) in scenes() {
        for error_budget in [0.0, 1e-3] {
            let settings = Settings {
                error_budget,
                ..Settings::default()
            };
            let tracer = Tracer::new(settings).unwrap();
            let b = tracer.radiance_bound(&scene);
            for (x, y) in (0..H)
                .step_by(3)
                .flat_map(|y| (0..W).step_by(3).map(move |x| (x, y)))
            {
                let (o, d) = cam.ray(x as f32 + 0.5, y as f32 + 0.5, W, H);
                let t = tracer.trace_bounded(&scene, &b, o, d).unwrap();
                let mut c = Counters::default();
                let color = tracer
                    .trace_color_bounded_into(&scene, &b, o, d, &mut c)
                    .unwrap();
                let at = format!("{name}, budget {error_budget}, ({x}, {y})");
                assert_eq!(bits(color), bits(t.color), "{at}");
                assert_eq!(c, t.counters, "{at}");
            }
        }
    }
}

/// Every pixel of the example scenes, at the default settings and at coarser ones (ε = 1/64,
/// depth 4, a light ε of 1/256, a budget of 24 rays), is within its bound plus the allowance.
/// (The bound is loose there, docs/stability.md: a halved one would pass these scenes; the
/// tight scene below catches it.)
#[test]
fn every_pixel_of_the_example_scenes_is_within_its_bound() {
    let coarse = Settings {
        epsilon: 1.0 / 64.0,
        max_depth: 4,
        light_epsilon: 1.0 / 256.0,
        ray_budget: 24,
        ..Settings::default()
    };
    for (name, scene, cam) in scenes() {
        let b = RadianceBound::new(&scene, &hall::HallShader::default());
        assert!(b.unbounded().is_none(), "{name}: {:?}", b.unbounded());
        for (label, settings) in [("default", Settings::default()), ("coarse", coarse)] {
            let px = measure(&scene, &cam, settings, |b| b);
            report(&format!("{name} {label}"), &px);
            assert_eq!(violations(&px), 0, "{name} {label}");
        }
    }
}

/// A mirror that reflects everything, facing the camera under a white sky, with no light and
/// no ambient light: each reflected ray returns exactly 1, the scene's radiance bound.
fn mirror_scene() -> (ListScene, Camera) {
    use hall::shapes::{Plane, Shape, Sky, Surface};
    use hall::{Fresnel, Lights, Material, Materials, Rgb, Vec3};
    let mirror = Material {
        fsr: Fresnel::Constant(Rgb::WHITE),
        ..Material::mirror()
    };
    let scene = ListScene {
        shapes: vec![Shape::Plane(Plane {
            point: Vec3::ZERO,
            normal: Vec3::Z,
            surface: Surface::Uniform(0),
            extent: f32::INFINITY,
        })],
        solids: vec![],
        materials: Materials::new(vec![mirror]).unwrap(),
        lights: Lights::new(vec![]).unwrap(),
        ambient: Rgb::BLACK,
        sky: Sky::uniform(Rgb::WHITE),
    };
    let cam = Camera::look_at(Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO, Vec3::Y, 40.0);
    (scene, cam)
}

/// A mirror facing the camera under a white sky, traced to depth 0: every pixel's reflected
/// ray is cut and the reference's returns the sky, 1, which is exactly the bound (the mirror
/// reflects all, nothing else lights the scene). The halved bound is below the error there,
/// however loose the bound is on the example scenes.
#[test]
fn a_tight_bound_is_met_and_a_halved_one_fails() {
    let (scene, cam) = mirror_scene();
    let settings = Settings {
        max_depth: 0,
        ..Settings::default()
    };
    let px = measure(&scene, &cam, settings, |b| b);
    report("mirror depth 0", &px);
    assert_eq!(violations(&px), 0);
    assert!(
        px.iter().all(|&(e, b, _)| e > 0.99 && b < 1.0 + 1e-5),
        "tight: {:?}",
        px[0]
    );
    let halved = measure(&scene, &cam, settings, |b| b.scaled(0.5));
    assert_eq!(violations(&halved), px.len());
}

mod random {
    use super::*;
    use hall::shapes::{Plane, Shape, Sky, Sphere, Surface};
    use hall::{Attenuation, Bottom, Fresnel, Light, Lights, Material, Materials, Rgb, Vec3};
    use proptest::prelude::*;

    fn color(hi: f32) -> impl Strategy<Value = Rgb> {
        (0.0..=hi, 0.0..=hi, 0.0..=hi).prop_map(|(r, g, b)| Rgb::new(r, g, b))
    }

    /// A material of every kind the tracer treats apart: matte, plastic, a constant-Fresnel
    /// mirror (its constant up to 1), gold (conductor), a Schlick-F0 metal, glass (exact
    /// Fresnel, with or without interior attenuation, Schlick or dielectric), and a
    /// transmitter with constant Fresnel factors whose sum exceeds 1.
    fn material() -> impl Strategy<Value = Material> {
        prop_oneof![
            color(1.0).prop_map(Material::matte),
            color(1.0).prop_map(Material::plastic),
            (0.0f32..=1.0).prop_map(|f| Material {
                fsr: Fresnel::Constant(Rgb::splat(f)),
                ..Material::mirror()
            }),
            Just(Material::gold()),
            color(1.0).prop_map(|f0| Material {
                fsr: Fresnel::SchlickF0(f0),
                ksr: 0.8,
                kdr: 0.2,
                ..Material::mirror()
            }),
            (1.05f32..2.5, color(1.0), any::<bool>()).prop_map(|(ior, t, schlick)| {
                let mut m = Material::dielectric(ior, Attenuation::Exponential(t));
                if schlick {
                    m.fsr = Fresnel::Schlick;
                    m.fst = Fresnel::Schlick;
                }
                m
            }),
            (color(1.0), color(1.0)).prop_map(|(r, t)| Material {
                fsr: Fresnel::Constant(r),
                fst: Fresnel::Constant(t),
                kst: 0.7,
                ..Material::plastic(Rgb::splat(0.3))
            }),
        ]
    }

    fn light() -> impl Strategy<Value = Light> {
        prop_oneof![
            ((-3.0f32..3.0, 1.0f32..5.0, -3.0f32..3.0), color(2.0))
                .prop_map(|((x, y, z), i)| Light::point(Vec3::new(x, y, z), i)),
            ((-1.0f32..1.0, 0.2f32..1.0, -1.0f32..1.0), color(2.0))
                .prop_map(|((x, y, z), i)| Light::directional(Vec3::new(x, y, z), i)),
        ]
    }

    prop_compose! {
        fn scene()(
            materials in proptest::collection::vec(material(), 1..4),
            spheres in proptest::collection::vec(
                ((-1.5f32..1.5, 0.1f32..1.0, -1.5f32..1.5), 0.2f32..0.9, 0u32..4), 1..4),
            floor in 0u32..4,
            lights in proptest::collection::vec(light(), 0..3),
            ambient in color(0.3),
            sky in (color(1.0), color(1.0)),
        ) -> ListScene {
            let n = materials.len() as u32;
            // No textures, and a sky continuous at the horizon: where a texture's edge or the
            // sky's jump is seen grazing or in a curved mirror, f32 and f64 rays part onto
            // either side closer than the spread test can see (geometry, not truncation). The
            // example scenes' checkerboards and skies are covered above.
            let floor = Surface::Uniform(floor % n);
            let mut shapes: Vec<Shape> = spheres
                .into_iter()
                .map(|((x, y, z), radius, m)| Shape::Sphere(Sphere {
                    // Clear of the floor: where a sphere touches it, f32 and f64 rays can hit
                    // different surfaces (geometry, not truncation).
                    center: Vec3::new(x, y + radius, z),
                    radius,
                    surface: Surface::Uniform(m % n),
                }))
                .collect();
            shapes.push(Shape::Plane(Plane {
                point: Vec3::ZERO,
                normal: Vec3::Y,
                surface: floor,
                extent: f32::INFINITY,
            }));
            ListScene {
                shapes,
                solids: vec![],
                materials: Materials::new(materials).unwrap(),
                lights: Lights::new(lights).unwrap(),
                ambient,
                sky: Sky { horizon: sky.0, zenith: sky.1, ground: sky.0 },
            }
        }
    }

    prop_compose! {
        fn settings()(
            max_depth in 0u32..6,
            epsilon in prop_oneof![Just(0.0f32), Just(1.0 / 1024.0), Just(1.0 / 64.0), Just(0.2)],
            light_epsilon in prop_oneof![
                Just(0.0f32), Just(1.0 / 16_777_216.0), Just(1.0 / 256.0), Just(0.1)],
            ray_budget in prop_oneof![Just(0u32), Just(1), Just(6), Just(40)],
            bottom in prop_oneof![Just(Bottom::Black), Just(Bottom::Background), Just(Bottom::Ambient)],
        ) -> Settings {
            Settings { max_depth, epsilon, light_epsilon, ray_budget, bottom, ..Settings::default() }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        /// Random scenes under random settings: every pixel of a small image is within its
        /// bound plus the allowance.
        #[test]
        fn every_pixel_of_a_random_scene_is_within_its_bound(
            scene in scene(),
            settings in settings(),
        ) {
            let cam = Camera::look_at(
                Vec3::new(0.137, 1.5, 5.0),
                Vec3::new(0.0, 0.5, 0.0),
                Vec3::Y,
                50.0,
            );
            let px = measure_at(&scene, &cam, settings, (12, 9));
            let bad: Vec<_> = px.iter().filter(|p| !within(p)).collect();
            prop_assert!(bad.is_empty(), "{} pixels over: {:?}", bad.len(), bad.first());
        }
    }
}

/// With an error budget, every pixel of the example scenes stays within its bound plus the
/// allowance, and its bound within the target unless the trace says it went over
/// (`over_budget`, the depth limit's or the ray budget's cuts).
#[test]
fn an_error_budget_keeps_every_pixel_within_its_target() {
    for (name, scene, cam) in scenes() {
        for target in [1e-3f32, 1e-2, 0.1] {
            let settings = Settings {
                error_budget: target,
                ..Settings::default()
            };
            let tracer = Tracer::new(settings).unwrap();
            let b = tracer.radiance_bound(&scene);
            let mut over = 0;
            for y in 0..H {
                for x in 0..W {
                    let mut c = Counters::default();
                    let (p, _, _) = render_pixel_bounded_into(
                        &tracer,
                        &scene,
                        &b,
                        &cam,
                        (x, y),
                        (W, H),
                        Samples::ONE,
                        &mut c,
                    );
                    assert!(
                        p.bound <= f64::from(target) || c.over_budget == 1,
                        "{name} {target}: bound {} over the target unreported",
                        p.bound
                    );
                    over += c.over_budget;
                }
            }
            let px = measure(&scene, &cam, settings, |b| b);
            report(
                &format!("{name} budget {target:e} ({over} pixels over)"),
                &px,
            );
            assert_eq!(violations(&px), 0, "{name} budget {target}");
        }
    }
}

/// The display-referred budget ([`hall::ErrorUnit::Srgb8`]): every pixel's bound is within the
/// sRGB room at its own color ([`hall::settings::srgb_room`]) unless its ray says it went over,
/// the bound stays true against the reference (linear, with the allowance), and where the
/// reference is not on an edge each channel's sRGB encoding is within the budget in codes of
/// the reference's, f32 rounding aside (10⁻⁴ of the sRGB range: well under a code).
#[test]
fn a_display_referred_budget_keeps_every_pixel_within_its_codes() {
    use hall::settings::srgb_room;
    let encode = |x: f64| {
        let x = x.clamp(0.0, 1.0);
        if x <= 0.003_130_8 {
            12.92 * x
        } else {
            1.055 * x.powf(1.0 / 2.4) - 0.055
        }
    };
    for (name, scene, cam) in scenes() {
        // At 2 codes, cut branches return the background: the target is read from the color
        // without them (they could be brighter than what they cut).
        for (codes, bottom) in [(0.5f32, Bottom::Black), (2.0, Bottom::Background)] {
            let settings = Settings {
                error_budget: codes,
                error_unit: hall::ErrorUnit::Srgb8,
                bottom,
                ..Settings::default()
            };
            let tracer = Tracer::new(settings).unwrap();
            let b = tracer.radiance_bound(&scene);
            let reference = Reference {
                scene: Scene64::from_list(&scene, false),
                ..Reference::new(&scene, &cam)
            };
            let (mut over, mut checked, mut worst) = (0, 0, 0.0f64);
            for y in 0..H {
                for x in 0..W {
                    let mut c = Counters::default();
                    let (p, _, _) = render_pixel_bounded_into(
                        &tracer,
                        &scene,
                        &b,
                        &cam,
                        (x, y),
                        (W, H),
                        Samples::ONE,
                        &mut c,
                    );
                    let t = p.color.to_array().map(f64::from);
                    let room = srgb_room(t[0].min(t[1]).min(t[2]), f64::from(codes));
                    assert!(
                        p.bound <= room || c.over_budget == 1,
                        "{name} {codes} ({x}, {y}): bound {} over the room {room} unreported",
                        p.bound
                    );
                    over += c.over_budget;
                    if c.over_budget == 1 {
                        continue;
                    }
                    let r = reference
                        .render_pixel((x, y), (W, H), Samples::ONE, &mut Counters::default())
                        .to_array();
                    // The reference's own spread in codes over rays 10⁻³ pixel off the centre:
                    // on an edge the f32 and f64 rays may see different surfaces, which is
                    // geometry, not truncation. Pixels whose spread is over a quarter code are
                    // left out, the others' spread is allowed.
                    let mut spread = 0.0f64;
                    for (dx, dy) in [(1e-3, 0.0), (-1e-3, 0.0), (0.0, 1e-3), (0.0, -1e-3)] {
                        let (o, d) = reference.camera.ray(
                            f64::from(x) + 0.5 + dx,
                            f64::from(y) + 0.5 + dy,
                            W,
                            H,
                        );
                        let q = reference.trace(o, d, &mut Counters::default()).to_array();
                        for k in 0..3 {
                            spread = spread.max((encode(q[k]) - encode(r[k])).abs() * 255.0);
                        }
                    }
                    if spread > 0.25 {
                        continue;
                    }
                    checked += 1;
                    for k in 0..3 {
                        let moved = (encode(t[k]) - encode(r[k])).abs() * 255.0;
                        worst = worst.max(moved);
                        assert!(
                            moved <= f64::from(codes) + 255e-4 + spread,
                            "{name} {codes} ({x}, {y}) channel {k}: {moved} codes off"
                        );
                    }
                }
            }
            println!(
                "{name} srgb8 {codes}: {over} rays over, {checked} pixels checked, largest \
                 difference {worst:.3} codes"
            );
            assert!(
                checked > (W * H / 2) as usize,
                "{name}: {checked} pixels off the edges"
            );
            let px = measure(&scene, &cam, settings, |b| b);
            assert_eq!(violations(&px), 0, "{name} srgb8 {codes}");
        }
    }
}

/// A ray that a hard limit puts over its target cuts the rest of its tree as the fixed ε
/// does: no tracing wins the target back, so the budget stops paying for it. Without a scene
/// bound (the plain trace) no branch fits a budget, so the tree below the glass sphere is
/// traced whole down to the depth limit (the glass clear, so that the recorded weights are
/// those tested); the first depth cut is charged an infinite loss, and
/// from then on every branch below ε is cut (and still charged: the bound stays infinite).
#[test]
fn a_ray_over_its_target_cuts_the_rest_as_epsilon_does() {
    use hall::record::{Outcome, RayTree};
    let (mut scene, cam) = shapes::glass_scene(1.0);
    // Clear glass: a hit node's recorded weight is then the weight it was spawned with (with
    // absorption it is the attenuated one, which may be below ε while the spawned one was not).
    let clear: Vec<_> = scene
        .materials
        .as_slice()
        .iter()
        .map(|m| hall::Material {
            tt: hall::Attenuation::None,
            ..*m
        })
        .collect();
    scene.materials = hall::Materials::new(clear).unwrap();
    let settings = Settings {
        error_budget: 1e-3,
        max_depth: 8,
        ..Settings::default()
    };
    let eps = Settings::default().epsilon;
    let tracer = Tracer::new(settings).unwrap();
    let (mut checked, mut cut_after) = (0, 0);
    for (x, y) in (0..H).flat_map(|y| (0..W).map(move |x| (x, y))) {
        let (o, d) = cam.ray(x as f32 + 0.5, y as f32 + 0.5, W, H);
        let mut tree = RayTree::default();
        let t = tracer.trace_with(&scene, o, d, &mut tree).unwrap();
        let Some(first) = tree
            .nodes
            .iter()
            .position(|n| n.outcome == Outcome::CutByDepth)
        else {
            continue;
        };
        assert_eq!(t.counters.over_budget, 1);
        let (before, after) = tree.nodes.split_at(first);
        assert!(
            before.iter().all(|n| n.outcome != Outcome::CutByEpsilon),
            "({x}, {y}): a branch cut before the budget was spent"
        );
        for n in after {
            if n.weight.max_channel() < eps {
                assert!(
                    matches!(n.outcome, Outcome::CutByEpsilon | Outcome::CutByDepth),
                    "({x}, {y}): a branch of weight {} below ε traced after the target was lost",
                    n.weight.max_channel()
                );
            }
        }
        checked += 1;
        if after.iter().any(|n| n.outcome == Outcome::CutByEpsilon) {
            cut_after += 1;
        }
    }
    assert!(
        checked >= 10 && cut_after >= 5,
        "{checked} rays reached the depth limit, {cut_after} cut by ε after it"
    );
}

/// Traces `scene` (a [`lit_floor`]) from [`ABOVE`] straight down with `settings`, bounded by
/// the radiance bound the tracer computes for it.
fn down_from_above(settings: Settings, scene: &ListScene) -> hall::Trace {
    let tracer = Tracer::new(settings).unwrap();
    let bound = tracer.radiance_bound(scene);
    tracer
        .trace_bounded(scene, &bound, ABOVE, -hall::Vec3::Y)
        .unwrap()
}

/// The budget decides which lights get a shadow ray, not the light ε: on a matte floor under a
/// bright light and a dim one (weight 10⁻³ at the hit, far above the default light ε of 2⁻²⁴),
/// a budget of 10⁻² cuts the dim light (its exact share fits) and shadows the bright one, and
/// the bound is that share; without a budget both get their shadow ray.
#[test]
fn a_budget_cuts_a_light_whose_share_fits() {
    use hall::{Light, Material, Rgb, Vec3};
    let scene = lit_floor(
        Material::matte(Rgb::splat(0.5)),
        vec![
            Light::point(Vec3::new(0.0, 2.0, 0.0), Rgb::WHITE),
            Light::point(Vec3::new(1.0, 2.0, 0.0), Rgb::splat(1e-3)),
        ],
    );
    let (o, d) = (ABOVE, -Vec3::Y);
    let plain = Tracer::new(Settings::default()).unwrap();
    let b = plain.radiance_bound(&scene);
    let full = plain.trace_bounded(&scene, &b, o, d).unwrap();
    assert_eq!(full.counters.shadow, 2);
    let budgeted = Tracer::new(Settings {
        error_budget: 1e-2,
        ..Settings::default()
    })
    .unwrap();
    let t = budgeted.trace_bounded(&scene, &b, o, d).unwrap();
    assert_eq!((t.counters.shadow, t.counters.cut_by_epsilon), (1, 1));
    let lost = f64::from((full.color - t.color).max_channel());
    assert!(lost > 1e-5, "the dim light adds {lost}");
    assert!(
        (t.counters.cut_bound - lost).abs() <= 1e-6 * lost,
        "bound {} against the light's share {lost}",
        t.counters.cut_bound
    );
    // Its weight, max_c(w·c) / max_c(I), is what it adds over its intensity.
    let weight = lost / 1e-3;
    assert!(
        (t.counters.cut_weight - weight).abs() <= 1e-4 * weight,
        "cut weight {} against {weight}",
        t.counters.cut_weight
    );
}

/// A budget spent to the last bit is kept: a cut whose loss is exactly what is left of the
/// target fits, the ray is then within its target (not over it), and a later cut that would
/// lose anything more does not fit, however small its weight. On a floor whose lights have a
/// weight far below the light ε (kd = 10⁻⁹), the target is set to the first light's loss,
/// measured alone (a light's loss is an f32, so the f32 target holds it exactly): that light
/// is cut, the second gets its shadow ray.
#[test]
fn a_budget_spent_exactly_is_kept_and_not_exceeded() {
    use hall::{Light, Material, Rgb, Vec3};
    let a = Light::point(Vec3::new(0.0, 2.0, 0.0), Rgb::WHITE);
    let b = Light::point(Vec3::new(1.0, 2.0, 0.0), Rgb::splat(0.5));
    let budgeted = |lights: Vec<Light>, error_budget: f32| {
        let m = Material {
            kdr: 1e-9,
            ..Material::matte(Rgb::WHITE)
        };
        let settings = Settings {
            error_budget,
            ..Settings::default()
        };
        down_from_above(settings, &lit_floor(m, lights)).counters
    };
    let alone = budgeted(vec![a], 1.0);
    assert_eq!((alone.cut_by_epsilon, alone.shadow), (1, 0), "{alone:?}");
    let loss = alone.cut_bound;
    assert!(loss > 0.0 && f64::from(loss as f32) == loss, "{loss}");
    assert!(alone.cut_weight < f64::from(Settings::default().light_epsilon));
    let c = budgeted(vec![a, b], loss as f32);
    assert_eq!(
        (c.cut_by_epsilon, c.shadow, c.over_budget),
        (1, 1, 0),
        "{c:?}"
    );
    assert_eq!(c.cut_bound, loss);
}

/// Once a ray is over its target, a light or a branch is cut exactly where the fixed light ε
/// or ε would cut it: where its weight is below that, not where its loss is. On a white
/// floor (diffuse, with a mirror part of reflectance exactly ¼ and a highlight too sharp to
/// reach the grazing lights) under ε = ¼, with a ray budget of one shadow ray and a target of
/// 10⁻⁴, the brightest light takes the ray and the next, cut by the budget, puts the ray over
/// its target (its loss is 10⁻³); of the lights after it, two of weight max_c(w·c) / max_c(I)
/// = 10⁻⁹ (but a loss of 10⁻⁷, above the light ε of 2⁻²⁴: their intensity is 100) are cut by
/// the light ε, and one of weight 10⁻⁶ and one of weight exactly 2⁻²⁴ meet the ray budget
/// instead, as does the reflection (weight exactly ε).
#[test]
fn a_ray_over_its_target_cuts_what_the_fixed_epsilons_cut() {
    use hall::{Light, Material, Rgb, Vec3};
    let eps = Settings::default().light_epsilon;
    assert_eq!(eps, 2f32.powi(-24));
    // A light grazing the floor, its direction 1 in x and `ny` in y: N·L = ny (to f32).
    let grazing = |ny: f32, i: f32| Light::point(Vec3::new(1.0, ny, 0.0), Rgb::splat(i));
    let lights = vec![
        Light::point(Vec3::new(0.0, 2.0, 0.0), Rgb::WHITE),
        grazing(1e-3, 1.0),
        grazing(1e-9, 100.0),
        grazing(1e-9, 100.0),
        grazing(1e-6, 100.0),
        grazing(eps, 1.0),
    ];
    let m = Material {
        ksr: 1.0,
        fsr: hall::Fresnel::Constant(Rgb::splat(0.25)),
        n: 1e4,
        ..Material::matte(Rgb::WHITE)
    };
    let settings = Settings {
        ray_budget: 2,
        error_budget: 1e-4,
        epsilon: 0.25,
        ..Settings::default()
    };
    let c = down_from_above(settings, &lit_floor(m, lights)).counters;
    assert_eq!(
        (c.shadow, c.cut_by_budget, c.cut_by_epsilon, c.over_budget),
        (1, 4, 2, 1),
        "{c:?}"
    );
}

/// A light the shader leaves unshaded (a highlight far below the light ε over the path
/// weight) counts as cut by the light ε with the light ε as its weight, and charges the bound
/// ε·max_c(I); with an error budget no light is left unshaded, the budget decides: a target
/// far below what the light adds gives it its shadow ray. A mirror floor with a sharp
/// highlight (n = 1000), a light 36° off the mirror direction (n(1 − N·H) ≈ 49).
#[test]
fn a_light_left_unshaded_is_charged_the_light_epsilon_unless_a_budget_decides() {
    use hall::{Light, Material, Rgb, Vec3};
    let m = Material {
        n: 1000.0,
        ..Material::mirror()
    };
    let angle = 36f32.to_radians();
    let at = 3.0 * Vec3::new(angle.sin(), angle.cos(), 0.0);
    let intensity = Rgb::new(3.0, 2.0, 1.0);
    let scene = lit_floor(m, vec![Light::point(at, intensity)]);
    let trace = |settings| down_from_above(settings, &scene).counters;
    let eps = Settings::default().light_epsilon;
    let c = trace(Settings::default());
    assert_eq!((c.shadow, c.cut_by_epsilon), (0, 1), "{c:?}");
    assert_eq!(c.cut_weight, f64::from(eps), "{c:?}");
    assert_eq!(c.cut_bound, f64::from(eps) * 3.0, "{c:?}");
    let c = trace(Settings {
        error_budget: 1e-30,
        ..Settings::default()
    });
    assert_eq!((c.shadow, c.cut_by_epsilon), (1, 0), "{c:?}");
}

/// Under a display-referred budget a cut branch's bottom still reaches the pixel (it is held
/// back while the budget reads its target from the color, then added): a mirror floor under
/// a blue sky, its reflection cut by the depth limit with `Bottom::Background`, gives the
/// color of the same cut without a budget, bit for bit: the mirror's 0.9 of the sky.
#[test]
fn a_display_referred_budget_keeps_the_bottoms_of_cut_branches() {
    use hall::shapes::Sky;
    use hall::{Material, Rgb};
    let sky = Rgb::new(0.1, 0.2, 0.8);
    let scene = ListScene {
        sky: Sky::uniform(sky),
        ..lit_floor(Material::mirror(), vec![])
    };
    let trace = |error_budget| {
        let settings = Settings {
            error_budget,
            error_unit: hall::ErrorUnit::Srgb8,
            bottom: Bottom::Background,
            max_depth: 0,
            ..Settings::default()
        };
        down_from_above(settings, &scene)
    };
    let (budgeted, plain) = (trace(2.0), trace(0.0));
    assert_eq!(budgeted.counters.cut_by_depth, 1);
    assert_eq!(budgeted.color, plain.color);
    assert_eq!(plain.color, sky * 0.9);
}

/// A wrong allocation fails: with the radiance bound halved, the budget thinks the mirror's
/// reflected rays (each worth 1) cost 0.5 and cuts them within a target of 0.6, and the
/// error, 1, exceeds the bound it reports; with the true bound it traces them.
#[test]
fn a_budget_spent_on_a_halved_bound_is_caught() {
    let (scene, cam) = mirror_scene();
    let settings = Settings {
        error_budget: 0.6,
        ..Settings::default()
    };
    let right = measure(&scene, &cam, settings, |b| b);
    assert_eq!(violations(&right), 0);
    assert!(
        right.iter().all(|&(e, _, _)| e < 1e-3),
        "the true bound traces the mirror"
    );
    let wrong = measure(&scene, &cam, settings, |b| b.scaled(0.5));
    assert_eq!(violations(&wrong), wrong.len());
}

/// The C ABI: `hall_settings.error_budget` is taken and checked, and `hall_counters.cut_bound`
/// reports the bound: finite and exact when only lights were cut (a C scene declares no
/// radiance bound, so a cut branch makes it infinite), and `over_budget` counts the rays the
/// depth limit put over the target.
mod c_abi {
    use hall::ffi::*;
    use hall::{Light, Material, Rgb, Vec3};
    use std::ffi::c_void;
    use std::ptr;

    /// A floor y = 0 of material 0 (material 1 when the ray starts above x = 0: unused).
    unsafe extern "C" fn floor(_: *mut c_void, ray: *const hall_ray, hit: *mut hall_hit) -> i32 {
        // SAFETY: the tracer passes a valid ray and hit.
        let (ray, hit) = unsafe { (&*ray, &mut *hit) };
        let (o, d) = (Vec3::from(ray.origin), Vec3::from(ray.direction));
        let t = -o.y / d.y;
        if !(t > 0.0 && t <= ray.t_max) {
            return 0;
        }
        let p = o + t * d;
        *hit = hall_hit {
            t,
            point: p.into(),
            geometric_normal: Vec3::Y.into(),
            shading_normal: Vec3::Y.into(),
            material: 0,
            ..hall_hit::default()
        };
        1
    }

    fn run(material: Material, settings: hall_settings) -> (hall_status, hall_counters) {
        let mats = [hall_material::from(&material)];
        let lights = [
            hall_light::from(&Light::point(Vec3::new(0.0, 3.0, 0.0), Rgb::WHITE)),
            // Grazing at the hit (N·L ≈ 1e-4): its weight is below a light ε of 1e-3.
            hall_light::from(&Light::point(Vec3::new(10.0, 1e-3, 1.0), Rgb::WHITE)),
        ];
        let desc = hall_scene_desc {
            size: size_of::<hall_scene_desc>() as u32,
            reserved: 0,
            user_data: ptr::null_mut(),
            intersect: Some(floor),
            occlusion: None,
            background_fn: None,
            materials: mats.as_ptr(),
            material_count: 1,
            lights: lights.as_ptr(),
            light_count: 2,
            ambient: Rgb::BLACK.into(),
            background: Rgb::splat(0.5).into(),
            dispersions: ptr::null(),
        };
        let (mut tracer, mut scene) = (ptr::null_mut(), ptr::null_mut());
        // SAFETY: every pointer is valid for the calls; the tables outlive the scene.
        unsafe {
            let st = hall_tracer_new(&settings, &mut tracer, ptr::null_mut());
            if st != hall_status::Ok {
                return (st, hall_counters::default());
            }
            assert_eq!(
                hall_scene_new(&desc, &mut scene, ptr::null_mut()),
                hall_status::Ok
            );
            let ray = hall_ray {
                origin: Vec3::new(0.0, 1.0, 2.0).into(),
                direction: Vec3::new(0.0, -1.0, -1.0).normalize().into(),
                t_max: f32::INFINITY,
                ..hall_ray::default()
            };
            let mut out = hall_trace_result::default();
            let st = hall_trace(tracer, scene, &ray, &mut out, ptr::null_mut());
            hall_scene_free(scene);
            hall_tracer_free(tracer);
            (st, out.counters)
        }
    }

    #[test]
    fn the_c_abi_takes_the_budget_and_reports_the_bound() {
        let base = hall_settings {
            light_epsilon: 1e-3,
            ..hall_settings::defaults()
        };
        // A matte floor: the grazing light is cut, exactly, and nothing else.
        let (st, c) = run(Material::matte(Rgb::splat(0.5)), base);
        assert_eq!(st, hall_status::Ok);
        assert_eq!(c.cut_by_epsilon, 1);
        assert!(c.cut_bound > 0.0 && c.cut_bound < 1e-4, "{}", c.cut_bound);
        // A mirror floor at depth 0: the reflected ray is cut, and a C scene has no bound.
        let shallow = hall_settings {
            max_depth: 0,
            ..base
        };
        let (_, c) = run(Material::mirror(), shallow);
        assert_eq!(c.cut_by_depth, 1);
        assert_eq!(c.cut_bound, f64::INFINITY);
        // With a budget, that cut puts the ray over it.
        let (st, c) = run(
            Material::mirror(),
            hall_settings {
                error_budget: 0.5,
                ..shallow
            },
        );
        assert_eq!(st, hall_status::Ok);
        assert_eq!((c.over_budget, c.cut_bound), (1, f64::INFINITY));
        // A bad budget is refused.
        for bad in [-1.0, f32::NAN, f32::INFINITY] {
            let (st, _) = run(
                Material::mirror(),
                hall_settings {
                    error_budget: bad,
                    ..base
                },
            );
            assert_eq!(st, hall_status::InvalidArgument);
        }
        // The display-referred unit is taken; an unknown unit is refused.
        let (st, _) = run(
            Material::mirror(),
            hall_settings {
                error_budget: 0.5,
                error_unit: hall_error_unit::Srgb8 as u32,
                ..base
            },
        );
        assert_eq!(st, hall_status::Ok);
        let (st, _) = run(
            Material::mirror(),
            hall_settings {
                error_budget: 0.5,
                error_unit: 2,
                ..base
            },
        );
        assert_eq!(st, hall_status::InvalidArgument);
    }
}
