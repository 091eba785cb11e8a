//! Rust scenes the tests share: a check of every ray a scene is asked about ([`RayCheck`]), a
//! wrapper that records and checks those rays and can replace the hits' error bounds
//! ([`Wrapped`]), a scene answering with a closure ([`Probe`]), and small scenes.

use super::scenes::scene_data_of;
use core::cell::{Cell, RefCell};
use glam::DVec3;
use hall::offset::{MAX_COORDINATE, in_range};
use hall::scene::occlusion_by_closest_hit;
use hall::shapes::{ListScene, Shape, Sky, Sphere, Surface};
use hall::{
    Attenuation, Hit, Light, Lights, Material, Materials, Offset, Problem, Ray, RayKind, Rgb,
    Scene, Settings, Tracer, Vec3,
};

pub fn good(c: Rgb) -> bool {
    c.is_finite() && c.min_channel() >= 0.0
}

pub fn tracer(settings: Settings) -> Tracer {
    Tracer::new(settings).expect("valid settings")
}

/// Depth 32 (the cap) with ε = 0: every branch with a non-zero weight is traced.
pub fn deep() -> Settings {
    Settings {
        max_depth: 32,
        epsilon: 0.0,
        ..Settings::default()
    }
}

pub fn d3(v: Vec3) -> DVec3 {
    DVec3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z))
}

/// Checks every ray a scene is asked about. Never panics (it also runs inside C callbacks,
/// which must not unwind): it keeps the first few offending rays for an assertion afterwards.
pub struct RayCheck {
    /// Whether the scene has a directional light (a shadow ray toward it has `t_max` = +∞).
    pub directional: bool,
    pub seen: Cell<u64>,
    pub bad: RefCell<Vec<String>>,
}

impl RayCheck {
    pub fn new(lights: &Lights) -> Self {
        Self {
            directional: lights
                .as_slice()
                .iter()
                .any(|l| matches!(l, Light::Directional { .. })),
            seen: Cell::new(0),
            bad: RefCell::new(Vec::new()),
        }
    }

    pub fn see(&self, query: &str, r: &Ray) {
        self.seen.set(self.seen.get() + 1);
        let mut why = Vec::new();
        if !r.origin.is_finite() {
            why.push("non-finite origin");
        }
        if !r.direction.is_finite() {
            why.push("non-finite direction");
        } else if (d3(r.direction).length() - 1.0).abs() > 1e-3 {
            why.push("non-unit direction");
        }
        if r.t_max.is_nan() {
            why.push("NaN t_max");
        } else if r.t_max == f32::NEG_INFINITY
            || (r.t_max == f32::INFINITY && r.kind == RayKind::Shadow && !self.directional)
        {
            why.push("infinite t_max on a shadow ray toward a point light");
        }
        if !why.is_empty()
            && let Ok(mut b) = self.bad.try_borrow_mut()
            && b.len() < 8
        {
            b.push(format!("{query} {r:?}: {why:?}"));
        }
    }

    pub fn problems(&self) -> Vec<String> {
        self.bad.borrow().clone()
    }

    pub fn assert_clean(&self, what: &str) {
        let b = self.problems();
        assert!(b.is_empty(), "{what}: rays no scene may see: {b:#?}");
    }
}

/// How [`Wrapped`] replaces the error bound of the hits it passes on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bound {
    /// The inner scene's own bound.
    Keep,
    /// 0: hall derives one from the ray.
    Zero,
    /// `f` times the magnitudes `check_hit` measures the point by, `f` ≤ MAX_RELATIVE_ERROR:
    /// legal.
    Within(f32),
    /// The same with `f` above MAX_RELATIVE_ERROR: `Problem::HitErrorBound`.
    Beyond(f32),
    /// `f32::MAX`: `Problem::HitErrorBound`.
    Absurd,
}

/// A scene around another that records (and checks) every ray it is asked about, optionally
/// replaces the hits' error bounds, and optionally answers shadow rays by hall's default walk
/// through its own `intersect` (so the replaced bounds meet the walk's checks too).
pub struct Wrapped<'a, S: Scene + ?Sized> {
    pub inner: &'a S,
    pub bound: Bound,
    pub walk: bool,
    pub check: RayCheck,
    /// Set when the inner scene answered with a point beyond MAX_COORDINATE (then
    /// `Problem::HitPoint` is the documented answer).
    pub out_of_range: Cell<bool>,
    /// Every closest-hit query and its answer, when `logging`.
    pub logging: bool,
    pub log: RefCell<Vec<(Ray, Option<Hit>)>>,
}

impl<'a, S: Scene + ?Sized> Wrapped<'a, S> {
    pub fn new(inner: &'a S) -> Self {
        Self::with(inner, Bound::Keep, false)
    }

    pub fn with(inner: &'a S, bound: Bound, walk: bool) -> Self {
        Self {
            inner,
            bound,
            walk,
            check: RayCheck::new(inner.lights()),
            out_of_range: Cell::new(false),
            logging: false,
            log: RefCell::new(Vec::new()),
        }
    }
}

impl<S: Scene + ?Sized> Scene for Wrapped<'_, S> {
    fn intersect(&self, ray: &Ray) -> Option<Hit> {
        self.check.see("intersect", ray);
        let hit = self.inner.intersect(ray).map(|mut h| {
            if !in_range(h.point) {
                self.out_of_range.set(true);
            }
            // The magnitudes check_hit measures a bound against, capped as it caps them: a
            // shadow ray's walk from a point near 1e29 can reach past MAX_COORDINATE, where an
            // uncapped "within" bound would be refused though check_hit's own cap allows it.
            let scale = h
                .point
                .abs()
                .max_element()
                .max(ray.origin.abs().max_element() + h.t)
                .min(MAX_COORDINATE);
            h.error = match self.bound {
                Bound::Keep => h.error,
                Bound::Zero => 0.0,
                Bound::Within(f) | Bound::Beyond(f) => f * scale,
                Bound::Absurd => f32::MAX,
            };
            h
        });
        if self.logging
            && let Ok(mut log) = self.log.try_borrow_mut()
        {
            log.push((*ray, hit));
        }
        hit
    }
    fn occlusion(&self, ray: &Ray, offset: Offset) -> Result<Rgb, Problem> {
        self.check.see("occlusion", ray);
        if self.walk {
            occlusion_by_closest_hit(self, ray, offset)
        } else {
            self.inner.occlusion(ray, offset)
        }
    }
    scene_data_of!(inner);
}

/// How a [`Probe`] answers a closest-hit query.
pub type Answer = dyn Fn(&Ray) -> Option<Hit>;

/// A scene that answers every closest-hit query with `answer(ray)`.
pub struct Probe {
    pub answer: Box<Answer>,
    pub materials: Materials,
    pub lights: Lights,
}

impl Probe {
    pub fn new(lights: Vec<Light>, answer: impl Fn(&Ray) -> Option<Hit> + 'static) -> Self {
        Self {
            answer: Box::new(answer),
            materials: Materials::new(vec![Material::plastic(Rgb::splat(0.5))]).unwrap(),
            lights: Lights::new(lights).unwrap(),
        }
    }
}

impl Scene for Probe {
    fn intersect(&self, ray: &Ray) -> Option<Hit> {
        (self.answer)(ray)
    }
    fn materials(&self) -> &Materials {
        &self.materials
    }
    fn lights(&self) -> &Lights {
        &self.lights
    }
}

/// An infinite floor y = 0 of one matte material ([`super::scenes::lit_floor`] with an
/// ambient light).
pub fn floor_scene(fdr: Rgb, kdr: f32, lights: Vec<Light>, ambient: Rgb) -> ListScene {
    let m = Material {
        kdr,
        ..Material::matte(fdr)
    };
    ListScene {
        ambient,
        ..super::scenes::lit_floor(m, lights)
    }
}

/// One unit above the floor, looking straight down at the origin.
pub const ABOVE: Vec3 = Vec3::new(0.0, 1.0, 0.0);

pub const DOWN: Vec3 = Vec3::NEG_Y;

/// An index-matched ball (index 1, as the vacuum around it: no refraction, no reflection,
/// F = 0) of radius 1 at the origin with interior attenuation `tt`, under a white sky, no
/// lights, no ambient.
pub fn clear_ball(tt: Attenuation) -> ListScene {
    let m = Material::dielectric(hall::ior::VACUUM, tt);
    ListScene {
        solids: Vec::new(),
        shapes: vec![Shape::Sphere(Sphere {
            center: Vec3::ZERO,
            radius: 1.0,
            surface: Surface::Uniform(0),
        })],
        materials: Materials::new(vec![m]).unwrap(),
        lights: Lights::new(Vec::<Light>::new()).unwrap(),
        ambient: Rgb::BLACK,
        sky: Sky::uniform(Rgb::WHITE),
    }
}
