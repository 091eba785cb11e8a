//! Dark specks: secondary rays that hit the surface they leave.
//!
//! A mirror's pixel is darker than it should be where its reflected ray starts on the wrong
//! side of the surface, or so close to it that the host finds the surface again: the ray then
//! sees the mirror from inside (or twice) instead of what lies in the mirror direction. This
//! file counts those rays, precisely: a **speck** is a primary ray that hits a mirror whose
//! reflected ray's first hit is the same mirror at `t` below 1/1000 of the mirror's size (its
//! radius; the corridor's scale). A mirror sphere seen from outside cannot see itself, nor a
//! flat mirror, so every such hit is a self-intersection; seen from inside, the sphere's
//! reflected rays cross a chord of at least 1.6 radii here. For a glass slab the failure is
//! the other way: a transmitted ray that does not reach the back face (it was offset past it).
//!
//! The hosts are written as a host without error bounds writes them: the textbook quadratic
//! for the sphere (what the crate docs showed), the plane equation, Möller–Trumbore, every
//! point `o + t·d`, no bound (`error` 0), double-sided, any `t` in (0, t_max]. The tracer then
//! offsets by the bound it derives from the ray ([`derived_error`]). Beside the tracer's own
//! count, each case is measured for other offsets without re-rendering: the first secondary
//! ray of each pixel is cast again from the origin another offset gives (the same direction,
//! which the offset does not change), and the first hit checked. The alternatives are the
//! derived bound with other rounding counts (γₙ for n from 8 to 1024) and Wächter & Binder's
//! 256-ulp offset (what the tracer used for such hits before the derived bound). The same
//! hosts with [`hall::intersect`]'s helpers pass their bound and show none.
//!
//! docs/stability.md has the table these tests print (`--nocapture`).

mod common;

use common::scenes::naive_triangle_t;

use hall::intersect::{Sphere as SphereHelper, Triangle as TriangleHelper};
use hall::offset::{offset_by_error_bound, offset_ray_origin};
use hall::scene::{DERIVED_ERROR_ROUNDINGS, derived_error, gamma, unit_normal};
use hall::{
    Fresnel, Hit, Lights, Material, Materials, Offset, Ray, RayKind, Rgb, Scene, Settings, Tracer,
    Vec3,
};
use std::cell::RefCell;

// ---------------------------------------------------------------------------------------------
// Hosts.

/// A primitive as a host writes it.
#[derive(Clone, Copy, Debug)]
enum Prim {
    /// The textbook quadratic in f32, `b² − (|oc|² − r²)`, as the crate docs' example solved it:
    /// the near root, or the far one when the near one is not positive (a ray from inside
    /// exits); `p = o + t·d`, normal `p − c`, no bound.
    NaiveSphere { c: Vec3, r: f32 },
    /// [`hall::intersect::Sphere`], with its bound.
    Sphere(SphereHelper),
    /// `t = n·(a − o)/(n·d)`, `p = o + t·d`, no bound.
    NaivePlane { a: Vec3, n: Vec3 },
    /// Möller–Trumbore in f32, `p = o + t·d`, no bound.
    NaiveTriangle([Vec3; 3]),
    /// [`hall::intersect::Triangle`], with its bound.
    Triangle(TriangleHelper),
}

impl Prim {
    /// The host's closest hit of this primitive in (0, t_max], with no material yet.
    fn hit(&self, ray: &Ray) -> Option<Hit> {
        let ok = |t: f32| t > 0.0 && t <= ray.t_max;
        let plain = |t: f32, n: Vec3| Hit::new(t, ray.at(t), n, 0);
        match *self {
            Prim::NaiveSphere { c, r } => {
                let oc = ray.origin - c;
                let b = oc.dot(ray.direction);
                let disc = b * b - (oc.length_squared() - r * r);
                if disc.is_nan() || disc < 0.0 {
                    return None;
                }
                let s = disc.sqrt();
                let t = [-b - s, -b + s].into_iter().find(|&t| ok(t))?;
                let p = ray.at(t);
                Some(Hit::new(t, p, p - c, 0))
            }
            Prim::Sphere(s) => s.intersect(ray).map(|i| i.hit(0)),
            Prim::NaivePlane { a, n } => {
                let den = n.dot(ray.direction);
                let t = n.dot(a - ray.origin) / den;
                (den != 0.0 && ok(t)).then(|| plain(t, n))
            }
            Prim::NaiveTriangle(v) => {
                let t = naive_triangle_t(v, ray.origin, ray.direction).filter(|&t| ok(t))?;
                Some(plain(t, (v[1] - v[0]).cross(v[2] - v[0])))
            }
            Prim::Triangle(tri) => tri.intersect(ray).map(|i| i.surface.hit(0)),
        }
    }
}

/// A closest-hit answer: the primitive's index and its hit.
type Answer = Option<(usize, Hit)>;

/// A scene of primitives, each with a material, under a gradient sky, with no lights; it logs
/// every closest-hit query and which primitive answered it.
struct Host {
    prims: Vec<(Prim, u32)>,
    materials: Materials,
    lights: Lights,
    log: RefCell<Vec<(Ray, Answer)>>,
}

impl Host {
    fn new(prims: Vec<(Prim, u32)>) -> Self {
        Self {
            prims,
            materials: Materials::new(vec![
                flat_mirror(),
                Material::glass(),
                Material::matte(Rgb::new(0.8, 0.5, 0.3)),
            ])
            .unwrap(),
            lights: Lights::new(vec![]).unwrap(),
            log: RefCell::new(Vec::new()),
        }
    }

    /// The closest hit and the index of the primitive that gave it.
    fn closest(&self, ray: &Ray) -> Option<(usize, Hit)> {
        let mut best: Option<(usize, Hit)> = None;
        for (i, (p, m)) in self.prims.iter().enumerate() {
            if let Some(h) = p.hit(ray)
                && best.is_none_or(|(_, b)| h.t < b.t)
            {
                best = Some((i, Hit { material: *m, ..h }));
            }
        }
        best
    }
}

impl Scene for Host {
    fn intersect(&self, ray: &Ray) -> Option<Hit> {
        let hit = self.closest(ray);
        self.log.borrow_mut().push((*ray, hit));
        hit.map(|(_, h)| h)
    }
    fn materials(&self) -> &Materials {
        &self.materials
    }
    fn lights(&self) -> &Lights {
        &self.lights
    }
    fn background(&self, d: Vec3) -> Rgb {
        Rgb::new(0.45 + 0.35 * d.x, 0.45 + 0.35 * d.y, 0.45 + 0.35 * d.z)
    }
}

/// Material 0: a perfect mirror of constant reflectance 0.9, no highlight, nothing else.
fn flat_mirror() -> Material {
    Material {
        ksr: 1.0,
        kdr: 0.0,
        fsr: Fresnel::Constant(Rgb::splat(0.9)),
        n: f32::INFINITY,
        ..Material::mirror()
    }
}

/// Material 1: glass.
const GLASS: u32 = 1;

/// Material 2: a matte floor.
const MATTE: u32 = 2;

// ---------------------------------------------------------------------------------------------
// Cameras.

/// A pinhole camera: rays through pixel centres of a `width` × `height` image, vertical field
/// of view `fov` degrees, looking from `eye` at `target` with +y up (as the example renders'
/// camera computes them).
#[derive(Clone, Copy, Debug)]
struct Camera {
    eye: Vec3,
    forward: Vec3,
    right: Vec3,
    up: Vec3,
    tan_half: f32,
    width: u32,
    height: u32,
}

impl Camera {
    fn new(eye: Vec3, target: Vec3, up: Vec3, fov: f32, width: u32, height: u32) -> Self {
        let forward = (target - eye).normalize();
        let right = forward.cross(up).normalize();
        Self {
            eye,
            forward,
            right,
            up: right.cross(forward),
            tan_half: (0.5 * fov.to_radians()).tan(),
            width,
            height,
        }
    }

    fn rays(&self) -> impl Iterator<Item = Vec3> + '_ {
        let aspect = self.width as f32 / self.height as f32;
        (0..self.height).flat_map(move |y| {
            (0..self.width).map(move |x| {
                let sx =
                    (2.0 * (x as f32 + 0.5) / self.width as f32 - 1.0) * self.tan_half * aspect;
                let sy = (1.0 - 2.0 * (y as f32 + 0.5) / self.height as f32) * self.tan_half;
                (self.forward + sx * self.right + sy * self.up).normalize()
            })
        })
    }
}

// ---------------------------------------------------------------------------------------------
// Offsets compared.

/// How a secondary ray's origin is chosen for a hit that carries no bound of its own.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Alt {
    /// The derived bound γₙ·(|o| + |t·d|) (largest component), offset by it.
    Derived(u32),
    /// Wächter & Binder's 256-ulp offset of the point.
    Ulps256,
    /// max(γₙ·(|o| + |t·d|), γₖ·|p|).
    Mixed(u32, u32),
}

const ALTS: [Alt; 14] = [
    Alt::Derived(8),
    Alt::Derived(16),
    Alt::Derived(24),
    Alt::Derived(32),
    Alt::Derived(36),
    Alt::Derived(40),
    Alt::Derived(44),
    Alt::Derived(48),
    Alt::Derived(64),
    Alt::Derived(128),
    Alt::Derived(256),
    Alt::Ulps256,
    Alt::Mixed(8, 64),
    Alt::Mixed(40, 64),
];

impl Alt {
    fn name(self) -> String {
        match self {
            Alt::Derived(n) => format!("γ{n}"),
            Alt::Ulps256 => "256 ulps".into(),
            Alt::Mixed(n, k) => format!("γ{n}|γ{k}p"),
        }
    }

    /// The origin of a ray leaving `hit` (of `ray`) on the side of the unit normal `side`.
    fn origin(self, ray: &Ray, hit: &Hit, side: Vec3) -> Vec3 {
        match self {
            Alt::Derived(n) => {
                let e = gamma(n) * (ray.origin.abs() + (hit.t * ray.direction).abs()).max_element();
                offset_by_error_bound(hit.point, side, e)
            }
            Alt::Ulps256 => offset_ray_origin(hit.point, side),
            Alt::Mixed(n, k) => {
                let e = (gamma(n)
                    * (ray.origin.abs() + (hit.t * ray.direction).abs()).max_element())
                .max(gamma(k) * hit.point.abs().max_element());
                offset_by_error_bound(hit.point, side, e)
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Measuring.

/// What happened to one case: primary rays that hit a mirror (or the slab), and how many
/// failed with the tracer as it is and with each alternative offset.
#[derive(Clone, Debug, Default)]
struct Count {
    hits: usize,
    traced: usize,
    alts: Vec<usize>,
}

/// The failure a case looks for.
#[derive(Clone, Copy, Debug)]
enum Failure {
    /// The reflected ray's first hit is one of the mirror's primitives at t below `below`.
    SelfHit { below: f32 },
    /// The transmitted ray's first hit is not the primitive `back` (it misses it or hits the
    /// front face again).
    LostBackFace { back: usize },
}

/// Traces every ray of `camera` through `host` with the default settings and counts, among
/// the primary rays whose first hit is one of `mirror`, those whose first secondary ray of
/// `kind` fails as `failure` says: as traced, and for each of [`ALTS`] (cast again from the
/// alternative origin, for hits the host gave no bound).
fn measure(
    host: &Host,
    camera: &Camera,
    mirror: &[usize],
    kind: RayKind,
    failure: Failure,
) -> Count {
    let tracer = Tracer::new(Settings::default()).unwrap();
    let fails = |hit: Option<(usize, Hit)>| match failure {
        Failure::SelfHit { below } => hit.is_some_and(|(i, h)| mirror.contains(&i) && h.t < below),
        Failure::LostBackFace { back } => hit.is_none_or(|(i, _)| i != back),
    };
    let mut count = Count {
        alts: vec![0; ALTS.len()],
        ..Count::default()
    };
    for d in camera.rays() {
        host.log.borrow_mut().clear();
        let t = tracer
            .trace(host, camera.eye, d)
            .unwrap_or_else(|e| panic!("ray {d}: {e}"));
        assert!(t.color.is_finite());
        let log = host.log.borrow();
        let (primary, first) = log[0];
        assert_eq!(primary.kind, RayKind::Primary);
        let Some((i, hit)) = first else { continue };
        if !mirror.contains(&i) {
            continue;
        }
        count.hits += 1;
        let Some(&(secondary, got)) = log.iter().find(|(r, _)| r.kind == kind && r.depth == 1)
        else {
            panic!("ray {d}: no secondary ray of kind {kind:?}");
        };
        if fails(got) {
            count.traced += 1;
        }
        // The tracer's offset, reproduced: the side the secondary ray leaves on (a primary ray
        // in the tangent plane arrives from the outside).
        let ng = unit_normal(hit.geometric_normal).unwrap();
        let front = if ng.dot(primary.direction) <= 0.0 {
            ng
        } else {
            -ng
        };
        let side = if kind == RayKind::Reflection {
            front
        } else {
            -front
        };
        let error = if hit.error > 0.0 {
            hit.error
        } else {
            derived_error(&primary, &hit)
        };
        assert_eq!(
            secondary.origin,
            Offset::Robust.apply(hit.point, side, error),
            "ray {d}: the tracer's offset is not the one reproduced here"
        );
        for (k, alt) in ALTS.iter().enumerate() {
            let origin = if hit.error > 0.0 {
                secondary.origin
            } else {
                alt.origin(&primary, &hit, side)
            };
            let again = host.closest(&Ray {
                origin,
                ..secondary
            });
            if fails(again) {
                count.alts[k] += 1;
            }
        }
    }
    count
}

fn print(case: &str, c: &Count) {
    let alts: Vec<String> = ALTS
        .iter()
        .zip(&c.alts)
        .map(|(a, n)| format!("{} {n}", a.name()))
        .collect();
    println!(
        "{case}: {} hits, {} as traced; without a bound: {}",
        c.hits,
        c.traced,
        alts.join(", ")
    );
}

/// The count for the tracer's own default rounding count.
fn default_alt(c: &Count) -> usize {
    let k = ALTS
        .iter()
        .position(|&a| a == Alt::Derived(DERIVED_ERROR_ROUNDINGS))
        .expect("the default is one of the alternatives");
    c.alts[k]
}

// ---------------------------------------------------------------------------------------------
// The cases.

/// The three mirror spheres of radius 1, each seen from the origin: at (20, −13, 7), far at
/// (3000, −1000, 2000), and around the eye at (0.5, 0.25, −0.125).
const BALLS: [Vec3; 3] = [
    Vec3::new(20.0, -13.0, 7.0),
    Vec3::new(3000.0, -1000.0, 2000.0),
    Vec3::new(0.5, 0.25, -0.125),
];

/// The image the spheres are measured at: 320 × 240, where the sphere at (20, −13, 7) covers
/// 31,444 pixels.
const BALL_IMAGE: (u32, u32) = (320, 240);

/// The camera at the origin looking at the ball's centre, +y up: a vertical field of view of
/// 5.53° for the ball at (20, −13, 7), scaled with the ball's angular size for the far one (so
/// that each covers the same share of the image); from inside, a 60° view.
fn ball_camera(c: Vec3) -> Camera {
    let angle = |d: f32| (1.0 / d).asin();
    let d = c.length();
    let fov = if d > 1.0 {
        5.53 * angle(d) / angle(BALLS[0].length())
    } else {
        60.0
    };
    Camera::new(Vec3::ZERO, c, Vec3::Y, fov, BALL_IMAGE.0, BALL_IMAGE.1)
}

fn ball(c: Vec3, helper: bool) -> Count {
    let prim = if helper {
        Prim::Sphere(SphereHelper::new(c, 1.0).unwrap())
    } else {
        Prim::NaiveSphere { c, r: 1.0 }
    };
    let host = Host::new(vec![(prim, 0)]);
    let count = measure(
        &host,
        &ball_camera(c),
        &[0],
        RayKind::Reflection,
        Failure::SelfHit { below: 1e-3 },
    );
    print(
        &format!(
            "{} mirror sphere at {c}",
            if helper { "helper" } else { "naive" }
        ),
        &count,
    );
    count
}

/// The ball at (20, −13, 7) seen from 50 units along (0.6, 0.5, 0.62) (as `tests/numerics.rs`
/// renders it), a 3° view at 320 × 240.
fn ball_from_afar(helper: bool) -> Count {
    let c = BALLS[0];
    let prim = if helper {
        Prim::Sphere(SphereHelper::new(c, 1.0).unwrap())
    } else {
        Prim::NaiveSphere { c, r: 1.0 }
    };
    let host = Host::new(vec![(prim, 0)]);
    let eye = c + 50.0 * Vec3::new(0.6, 0.5, 0.62).normalize();
    let camera = Camera::new(eye, c, Vec3::Y, 3.0, BALL_IMAGE.0, BALL_IMAGE.1);
    let count = measure(
        &host,
        &camera,
        &[0],
        RayKind::Reflection,
        Failure::SelfHit { below: 1e-3 },
    );
    let what = if helper { "helper" } else { "naive" };
    print(
        &format!("{what} mirror sphere at {c} seen from 50 units"),
        &count,
    );
    count
}

/// The count of one alternative.
fn alt(c: &Count, a: Alt) -> usize {
    c.alts[ALTS
        .iter()
        .position(|&x| x == a)
        .expect("a measured alternative")]
}

/// A naive mirror sphere (no bound) seen from the origin shows at most 28 dark specks in its
/// 31,444 pixels with the derived bound, where γ₃₂ (the next multiple of 4 below the default)
/// shows more; seen from 50 units, at most 28 too. The far sphere's naive quadratic no longer
/// describes a sphere (it covers more than twice the pixels the helper's does), but none of
/// its reflected rays finds it again at a self-intersection's distance; from inside, none.
#[test]
fn naive_spheres_without_bounds() {
    let near = ball(BALLS[0], false);
    assert_eq!(near.hits, 31_444);
    assert_eq!(near.traced, default_alt(&near), "traced against reproduced");
    assert!(near.traced <= 28, "{} specks", near.traced);
    assert!(alt(&near, Alt::Derived(32)) > 28, "γ32 would do as well");
    let afar = ball_from_afar(false);
    assert_eq!(afar.traced, default_alt(&afar));
    assert!(afar.traced <= 28, "{} specks", afar.traced);
    for c in &BALLS[1..] {
        let n = ball(*c, false);
        assert_eq!(n.traced, default_alt(&n), "{c}: traced against reproduced");
        assert_eq!(n.traced, 0, "{c}");
    }
}

/// The same hosts with [`hall::intersect::Sphere`] pass its bound: no dark speck on any of the
/// spheres, from the origin, from inside, far away, or seen from 50 units.
#[test]
fn helper_spheres_have_no_specks() {
    for c in BALLS {
        let n = ball(c, true);
        assert!(n.hits > 30_000, "{c}: {} hits", n.hits);
        assert_eq!(n.traced, 0, "{c}: specks with the helper's bound");
    }
    assert_eq!(ball_from_afar(true).traced, 0);
}

/// The scales of the corridor and of the slabs.
const SCALES: [f32; 5] = [1e-5, 1e-3, 1.0, 1e2, 1e4];

/// A matte floor and a mirror ceiling, parallel, tilted off the axes, 2·s apart, at offset
/// s·(3.7, −2.1, 5.3) from the origin; the camera between them looks up at the mirror (every
/// pixel sees the mirror) and sees the floor in it. The mirror is a plane, or (`mesh`) eight
/// triangles in a 2 × 2 grid of squares of side 20·s.
fn corridor(s: f32, mesh: bool, helper: bool) -> Count {
    let n = Vec3::new(0.3, 1.0, 0.2).normalize();
    let t1 = n.cross(Vec3::Z).normalize();
    let t2 = t1.cross(n);
    let a = Vec3::new(3.7, -2.1, 5.3) * s;
    let eye = a + s * n + 0.5 * s * t2;
    let pitch = 40f32.to_radians();
    let forward = pitch.cos() * t1 + pitch.sin() * n;
    let camera = Camera::new(eye, eye + s * forward, n, 60.0, 64, 48);
    let mirror = a + 2.0 * s * n;
    let mut prims = vec![(Prim::NaivePlane { a, n }, MATTE)];
    if mesh {
        let side = 20.0 * s;
        let corner = |i: i32, j: i32| mirror + (i as f32 * side) * t1 + (j as f32 * side) * t2;
        for i in -1..1 {
            for j in -1..1 {
                let (p, q, r, t) = (
                    corner(i, j),
                    corner(i + 1, j),
                    corner(i + 1, j + 1),
                    corner(i, j + 1),
                );
                for mut v in [[p, q, r], [p, r, t]] {
                    if (v[1] - v[0]).cross(v[2] - v[0]).dot(n) > 0.0 {
                        v.swap(1, 2);
                    }
                    let prim = if helper {
                        Prim::Triangle(TriangleHelper::new(v[0], v[1], v[2]).unwrap())
                    } else {
                        Prim::NaiveTriangle(v)
                    };
                    prims.push((prim, 0));
                }
            }
        }
    } else {
        prims.push((Prim::NaivePlane { a: mirror, n: -n }, 0));
    }
    let ids: Vec<usize> = (1..prims.len()).collect();
    let host = Host::new(prims);
    let count = measure(
        &host,
        &camera,
        &ids,
        RayKind::Reflection,
        Failure::SelfHit { below: 1e-3 * s },
    );
    let what = match (mesh, helper) {
        (false, _) => "mirror plane",
        (true, false) => "mirror mesh",
        (true, true) => "helper mirror mesh",
    };
    print(&format!("{what}, scale {s:e}"), &count);
    count
}

/// A glass slab of thickness `w` between z = z0 and z0 + w (faces outward), seen from
/// `eye` = the slab's corner + (0, 0, `dist`) over a 60° view down −z (32 × 24 rays).
fn slab(corner: Vec3, w: f32, dist: f32) -> Count {
    let (zf, zb) = (corner.z + w, corner.z);
    let prims = vec![
        (
            Prim::NaivePlane {
                a: Vec3::new(corner.x, corner.y, zf),
                n: Vec3::Z,
            },
            GLASS,
        ),
        (
            Prim::NaivePlane {
                a: Vec3::new(corner.x, corner.y, zb),
                n: Vec3::NEG_Z,
            },
            GLASS,
        ),
    ];
    let host = Host::new(prims);
    let eye = corner + Vec3::new(0.0, 0.0, dist);
    let camera = Camera::new(eye, corner, Vec3::Y, 60.0, 32, 24);
    let count = measure(
        &host,
        &camera,
        &[0],
        RayKind::Transmission,
        Failure::LostBackFace { back: 1 },
    );
    print(
        &format!("glass slab {w:e} thick at {corner}, seen from {dist:e}"),
        &count,
    );
    count
}

/// A mirror plane and a mirror mesh without bounds show no dark speck from scale 1e-5 to 1e4,
/// nor with the same mesh through [`hall::intersect::Triangle`].
#[test]
fn corridors_without_bounds() {
    for s in SCALES {
        for mesh in [false, true] {
            let c = corridor(s, mesh, false);
            assert_eq!(c.hits, 64 * 48);
            assert_eq!(
                c.traced,
                default_alt(&c),
                "scale {s:e}: traced against reproduced"
            );
            assert_eq!(c.traced, 0, "scale {s:e}, mesh {mesh}");
        }
        assert_eq!(
            corridor(s, true, true).traced,
            0,
            "scale {s:e}, helper mesh"
        );
    }
}

/// Glass slabs without bounds keep their back face: the one 1e-5 thick near the origin seen
/// from 1 unit (which γ₄₄, the next multiple of 4 above the default, loses), and thin features
/// away from the origin, 1e-3 and 1e-4 of the distance they are seen from, and 6e-6 of their
/// coordinates seen close up, at every scale.
#[test]
fn slabs_without_bounds() {
    let c = slab(Vec3::new(0.0, 0.0, 1e-3), 1e-5, 1.0);
    assert!(c.hits > 500);
    assert_eq!(c.traced, default_alt(&c));
    assert_eq!(c.traced, 0, "the 1e-5 slab lost its back face");
    assert_eq!(alt(&c, Alt::Derived(44)), c.hits, "γ44 would keep it too");
    for s in SCALES {
        let corner = Vec3::new(3.7, -2.1, 5.3) * s;
        for w in [1e-3, 1e-4] {
            let c = slab(corner, w * s, s);
            assert_eq!(c.hits, 32 * 24);
            assert_eq!(c.traced, default_alt(&c));
            assert_eq!(c.traced, 0, "scale {s:e}, thickness {w:e}");
        }
        // Close up: 6e-6 of its largest coordinate thick, seen from 1/100 of the scale. A
        // floor under the offset relative to the point, γ₆₄·|p|, would lose it.
        let c = slab(corner, 6e-6 * 5.3 * s, 1e-2 * s);
        assert_eq!(c.traced, default_alt(&c));
        assert_eq!(c.traced, 0, "scale {s:e}, close up");
        assert_eq!(
            alt(&c, Alt::Mixed(40, 64)),
            c.hits,
            "γ40|γ64p would keep it"
        );
    }
}
