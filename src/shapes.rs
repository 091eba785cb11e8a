//! Example geometry: spheres, planes with a checkerboard, a list scene implementing [`Scene`],
//! a pinhole camera, and the default scene of the examples and tests.
//!
//! Enough for examples, tests and benches; real hosts bring their own geometry (a BVH, Embree)
//! and implement [`Scene`] over it. Hit points are refined onto the surface (reprojected onto
//! the sphere or the plane), as the robust ray offset assumes.

use crate::attenuation::Attenuation;
use crate::color::Rgb;
use crate::light::Light;
use crate::material::Material;
use crate::offset::Offset;
use crate::shading::Terms;
use crate::trace::{Counters, Hit, Ray, Scene, Shader, Tracer, shadow_filter};
use glam::Vec3;

/// A surface's material: uniform, or a checkerboard of two materials.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Surface {
    /// The same material everywhere.
    Uniform(Material),
    /// Squares of side `size` (scene units) alternating between `a` and `b`, on a plane's own
    /// axes (on a sphere: by longitude and latitude cells of `size` radians).
    Checker {
        /// The material of even squares.
        a: Material,
        /// The material of odd squares.
        b: Material,
        /// The side of a square.
        size: f32,
    },
}

impl Surface {
    /// Returns the material at surface coordinates `uv()`, which only a checkerboard computes.
    fn pick(&self, uv: impl FnOnce() -> (f32, f32)) -> Material {
        match *self {
            Surface::Uniform(m) => m,
            Surface::Checker { a, b, size } => {
                let (u, v) = uv();
                let i = (u / size).floor() as i64 + (v / size).floor() as i64;
                if i.rem_euclid(2) == 0 { a } else { b }
            }
        }
    }

    /// Returns a material representative of the surface (the uniform one, or the checker's
    /// first), for the occlusion shortcut.
    fn any(&self) -> &Material {
        match self {
            Surface::Uniform(m) => m,
            Surface::Checker { a, .. } => a,
        }
    }

    fn map(&mut self, f: &mut impl FnMut(&mut Material)) {
        match self {
            Surface::Uniform(m) => f(m),
            Surface::Checker { a, b, .. } => {
                f(a);
                f(b);
            }
        }
    }
}

/// A sphere; its outside is the side its normals point to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// Centre.
    pub center: Vec3,
    /// Radius (> 0).
    pub radius: f32,
    /// Its material.
    pub surface: Surface,
}

/// A plane through `point` with outward unit normal `normal`, infinite or cut to a square.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// A point on the plane (the centre of the square when `extent` is finite).
    pub point: Vec3,
    /// Unit normal toward the outside (up, for a floor).
    pub normal: Vec3,
    /// Its material.
    pub surface: Surface,
    /// Half the side of the square the plane is cut to, on its own axes; `f32::INFINITY` for an
    /// infinite plane.
    pub extent: f32,
}

impl Plane {
    /// Returns an infinite plane.
    #[must_use]
    pub fn infinite(point: Vec3, normal: Vec3, surface: Surface) -> Self {
        Self {
            point,
            normal,
            surface,
            extent: f32::INFINITY,
        }
    }
}

/// One shape of a [`ListScene`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// A sphere.
    Sphere(Sphere),
    /// A plane.
    Plane(Plane),
}

/// The example shapes' bound on the error of a refined hit point, in units of the magnitude it
/// was computed from: 16 f32 ulps (2^-23 each) of |centre| + r for a sphere, of |p| + |anchor|
/// for a plane.
const POINT_ERROR_ULPS: f32 = 16.0 * f32::EPSILON;

/// Returns the two distances at which `ray` meets the sphere, nearest first, by the
/// numerically careful quadratic of Haines et al. (Ray Tracing Gems ch. 7): the discriminant
/// from the ray's closest approach, and the smaller root from the product of the roots.
#[inline]
fn sphere_roots(s: &Sphere, ray: &Ray) -> Option<(f32, f32)> {
    let oc = ray.origin - s.center;
    let b = oc.dot(ray.direction);
    let f = oc - b * ray.direction;
    let r2 = s.radius * s.radius;
    let disc = r2 - f.length_squared();
    if !(disc >= 0.0) {
        return None;
    }
    let c = oc.length_squared() - r2;
    let q = -b - b.signum() * disc.sqrt();
    if q == 0.0 {
        return None;
    }
    let (t0, t1) = (c / q, q);
    Some(if t0 <= t1 { (t0, t1) } else { (t1, t0) })
}

impl Sphere {
    fn intersect(&self, ray: &Ray) -> Option<f32> {
        let (t0, t1) = sphere_roots(self, ray)?;
        let t = if t0 > 0.0 { t0 } else { t1 };
        (t > 0.0 && t < ray.t_max).then_some(t)
    }

    fn hit(&self, ray: &Ray, t: f32) -> Hit {
        let q = ray.at(t) - self.center;
        let n = q.normalize_or_zero();
        // Reproject onto the sphere: the point is then accurate to a few ulps.
        let point = self.center + self.radius * n;
        // c + r·n̂ rounds at the scale of |c| + r (a few ulps; 16 ulps is a safe margin).
        let error = POINT_ERROR_ULPS * (self.center.abs().max_element() + self.radius);
        Hit {
            t,
            point,
            geometric_normal: n,
            shading_normal: n,
            // Longitude and latitude, only for a checkered sphere (atan2 and acos are the
            // costliest part of a hit).
            material: self
                .surface
                .pick(|| (n.z.atan2(n.x), n.y.clamp(-1.0, 1.0).acos())),
            error,
        }
    }
}

impl Plane {
    fn axes(&self) -> (Vec3, Vec3) {
        self.normal.any_orthonormal_pair()
    }

    fn intersect(&self, ray: &Ray) -> Option<f32> {
        let denom = self.normal.dot(ray.direction);
        if denom == 0.0 {
            return None;
        }
        let t = self.normal.dot(self.point - ray.origin) / denom;
        if !(t > 0.0 && t < ray.t_max) {
            return None;
        }
        if self.extent.is_finite() {
            let (a, b) = self.axes();
            let rel = ray.at(t) - self.point;
            if rel.dot(a).abs() > self.extent || rel.dot(b).abs() > self.extent {
                return None;
            }
        }
        Some(t)
    }

    fn hit(&self, ray: &Ray, t: f32) -> Hit {
        let p = ray.at(t);
        // Reproject onto the plane.
        let point = p - self.normal.dot(p - self.point) * self.normal;
        // The reprojection rounds at the scale of the point and of the plane's anchor.
        let error = POINT_ERROR_ULPS * (point.abs().max_element() + self.point.abs().max_element());
        Hit {
            error,
            t,
            point,
            geometric_normal: self.normal,
            shading_normal: self.normal,
            material: self.surface.pick(|| {
                let (a, b) = self.axes();
                let rel = point - self.point;
                (rel.dot(a), rel.dot(b))
            }),
        }
    }
}

impl Shape {
    fn intersect(&self, ray: &Ray) -> Option<f32> {
        match self {
            Shape::Sphere(s) => s.intersect(ray),
            Shape::Plane(p) => p.intersect(ray),
        }
    }

    fn hit(&self, ray: &Ray, t: f32) -> Hit {
        match self {
            Shape::Sphere(s) => s.hit(ray, t),
            Shape::Plane(p) => p.hit(ray, t),
        }
    }

    fn surface_mut(&mut self) -> &mut Surface {
        match self {
            Shape::Sphere(s) => &mut s.surface,
            Shape::Plane(p) => &mut p.surface,
        }
    }

    fn surface(&self) -> &Surface {
        match self {
            Shape::Sphere(s) => &s.surface,
            Shape::Plane(p) => &p.surface,
        }
    }
}

/// The sky: a vertical gradient from `horizon` to `zenith` (and `ground` below the horizon).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sky {
    /// Radiance at the horizon.
    pub horizon: Rgb,
    /// Radiance straight up.
    pub zenith: Rgb,
    /// Radiance of any downward direction.
    pub ground: Rgb,
}

impl Sky {
    /// A sky of one color everywhere.
    #[must_use]
    pub const fn uniform(c: Rgb) -> Self {
        Self {
            horizon: c,
            zenith: c,
            ground: c,
        }
    }

    /// Returns the radiance in unit direction `d` (+y is up).
    #[must_use]
    pub fn eval(&self, d: Vec3) -> Rgb {
        if d.y < 0.0 {
            return self.ground;
        }
        let t = d.y.min(1.0);
        self.horizon * (1.0 - t) + self.zenith * t
    }
}

/// A scene that is a plain list of shapes, tested one after the other. Its occlusion query is
/// an any-hit search: it returns black at the first opaque occluder found in the interval,
/// whatever its distance, and multiplies the filters of transmissive ones.
#[derive(Clone, Debug, PartialEq)]
pub struct ListScene {
    /// The shapes.
    pub shapes: Vec<Shape>,
    /// The lights.
    pub lights: Vec<Light>,
    /// Ambient light Ia.
    pub ambient: Rgb,
    /// What escaping rays see.
    pub sky: Sky,
}

impl ListScene {
    /// Applies `f` to every material of every shape.
    pub fn map_materials(&mut self, mut f: impl FnMut(&mut Material)) {
        for s in &mut self.shapes {
            s.surface_mut().map(&mut f);
        }
    }
}

impl Scene for ListScene {
    fn intersect(&self, ray: &Ray) -> Option<Hit> {
        let mut best: Option<(f32, usize)> = None;
        let mut r = *ray;
        for (i, s) in self.shapes.iter().enumerate() {
            if let Some(t) = s.intersect(&r) {
                best = Some((t, i));
                r.t_max = t;
            }
        }
        best.map(|(t, i)| self.shapes[i].hit(ray, t))
    }

    fn occlusion(&self, ray: &Ray, _offset: Offset) -> Rgb {
        // Any-hit pass over the opaque shapes first: the first one found ends the query.
        let mut transmissive = false;
        for s in &self.shapes {
            if s.surface().any().transmits() {
                transmissive = true;
            } else if s.intersect(ray).is_some() {
                return Rgb::BLACK;
            }
        }
        if !transmissive {
            return Rgb::WHITE;
        }
        // Filter by every transmissive crossing in (0, t_max). Shadow rays are not refracted.
        let mut tr = Rgb::WHITE;
        for s in &self.shapes {
            let m = s.surface().any();
            if !m.transmits() {
                continue;
            }
            match s {
                Shape::Sphere(sp) => {
                    let Some((t0, t1)) = sphere_roots(sp, ray) else {
                        continue;
                    };
                    let (a, b) = (t0.max(0.0), t1.min(ray.t_max));
                    if !(b > a) {
                        continue;
                    }
                    for t in [t0, t1] {
                        if t > 0.0 && t < ray.t_max {
                            let n = (ray.at(t) - sp.center).normalize_or_zero();
                            let cos = n.dot(ray.direction);
                            tr *= shadow_filter(m, cos, cos < 0.0);
                        }
                    }
                    if !m.tt.is_none() {
                        tr *= m.tt.eval(b - a);
                    }
                }
                Shape::Plane(p) => {
                    if p.intersect(ray).is_some() {
                        let cos = p.normal.dot(ray.direction);
                        tr *= shadow_filter(m, cos, cos < 0.0);
                    }
                }
            }
            if tr.is_black() {
                return Rgb::BLACK;
            }
        }
        tr
    }

    fn lights(&self) -> &[Light] {
        &self.lights
    }

    fn ambient(&self) -> Rgb {
        self.ambient
    }

    fn background(&self, direction: Vec3) -> Rgb {
        self.sky.eval(direction)
    }
}

/// A pinhole camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position.
    pub eye: Vec3,
    /// Unit forward direction.
    pub forward: Vec3,
    /// Unit right direction.
    pub right: Vec3,
    /// Unit up direction.
    pub up: Vec3,
    /// tan(vertical field of view / 2).
    pub tan_half_fov: f32,
}

impl Camera {
    /// Returns a camera at `eye` looking at `target`, with `up` roughly up and the given
    /// vertical field of view in degrees.
    #[must_use]
    pub fn look_at(eye: Vec3, target: Vec3, up: Vec3, vfov_degrees: f32) -> Self {
        let forward = (target - eye).normalize();
        let right = forward.cross(up).normalize();
        let up = right.cross(forward);
        Self {
            eye,
            forward,
            right,
            up,
            tan_half_fov: (0.5 * vfov_degrees.to_radians()).tan(),
        }
    }

    /// Returns the primary ray's origin and unit direction through image position (`x`, `y`)
    /// in pixels (continuous: pixel (i, j) covers \[i, i+1) × \[j, j+1)), for an image of
    /// `width` × `height`, y down.
    #[must_use]
    pub fn ray(&self, x: f32, y: f32, width: u32, height: u32) -> (Vec3, Vec3) {
        let aspect = width as f32 / height as f32;
        let sx = (2.0 * x / width as f32 - 1.0) * self.tan_half_fov * aspect;
        let sy = (1.0 - 2.0 * y / height as f32) * self.tan_half_fov;
        let d = (self.forward + sx * self.right + sy * self.up).normalize();
        (self.eye, d)
    }
}

/// What one pixel gathered: the mean color, terms and background of its samples, and the
/// summed counters.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PixelResult {
    /// Mean color.
    pub color: Rgb,
    /// Mean of the tree-summed terms ([`crate::trace::Trace::terms`]).
    pub terms: Terms,
    /// Mean of the first-hit terms ([`crate::trace::Trace::first_hit`]).
    pub first_hit: Terms,
    /// Mean background seen directly.
    pub background: Rgb,
    /// Counters summed over the samples.
    pub counters: Counters,
    /// Samples whose trace failed (an unusable hit from the scene); they count as black.
    pub failed: u32,
}

/// The mean color of one pixel from [`render_pixel_color`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PixelColor {
    /// Mean color, identical to [`PixelResult::color`].
    pub color: Rgb,
    /// Counters summed over the samples.
    pub counters: Counters,
    /// Samples whose trace failed; they count as black.
    pub failed: u32,
}

impl From<&PixelResult> for PixelColor {
    /// The color part of a full pixel result.
    fn from(p: &PixelResult) -> Self {
        Self {
            color: p.color,
            counters: p.counters,
            failed: p.failed,
        }
    }
}

/// Returns the side of the stratified sample grid for `samples` samples per pixel: the
/// samples are the centres of an n × n grid of cells with n = round(√samples), at least 1
/// (so 4 gives 2 × 2, 1 the pixel centre). The positions are fixed, not jittered, so every
/// render of a scene is reproducible and comparable with a reference.
#[must_use]
pub fn grid_side(samples: u32) -> u32 {
    ((samples as f32).sqrt().round() as u32).max(1)
}

/// Traces `pixel` = (x, y) of an image of `size` = (width, height) pixels with `samples`
/// stratified samples (see [`grid_side`]), and returns the means over the samples: color,
/// tree-summed and first-hit terms, background, and the summed counters.
pub fn render_pixel<S: Scene + ?Sized, Sh: Shader>(
    tracer: &Tracer<Sh>,
    scene: &S,
    camera: &Camera,
    pixel: (u32, u32),
    size: (u32, u32),
    samples: u32,
) -> PixelResult {
    let mut out = PixelResult::default();
    for_each_sample(camera, pixel, size, samples, |o, d, inv| {
        match tracer.trace(scene, o, d) {
            Ok(t) => {
                out.color += t.color * inv;
                out.terms.accumulate(&t.terms.scaled(Rgb::splat(inv)));
                out.first_hit
                    .accumulate(&t.first_hit.scaled(Rgb::splat(inv)));
                out.background += t.background * inv;
                out.counters.add(&t.counters);
            }
            Err(_) => out.failed += 1,
        }
    });
    out
}

/// Calls `f(origin, direction, 1/n²)` for each sample of the pixel's n × n grid, in order.
fn for_each_sample(
    camera: &Camera,
    (px, py): (u32, u32),
    (width, height): (u32, u32),
    samples: u32,
    mut f: impl FnMut(Vec3, Vec3, f32),
) {
    let n = grid_side(samples);
    let inv = 1.0 / (n * n) as f32;
    for j in 0..n {
        for i in 0..n {
            let x = px as f32 + (i as f32 + 0.5) / n as f32;
            let y = py as f32 + (j as f32 + 0.5) / n as f32;
            let (o, d) = camera.ray(x, y, width, height);
            f(o, d, inv);
        }
    }
}

/// As [`render_pixel`], for the color alone: each sample is traced with
/// [`Tracer::trace_color`], so the mean color and the counters are the same, bit for bit,
/// without the cost of the per-term means. What a render that writes no passes should call.
pub fn render_pixel_color<S: Scene + ?Sized, Sh: Shader>(
    tracer: &Tracer<Sh>,
    scene: &S,
    camera: &Camera,
    pixel: (u32, u32),
    size: (u32, u32),
    samples: u32,
) -> PixelColor {
    let mut out = PixelColor::default();
    for_each_sample(camera, pixel, size, samples, |o, d, inv| {
        match tracer.trace_color(scene, o, d) {
            Ok(t) => {
                out.color += t.color * inv;
                out.counters.add(&t.counters);
            }
            Err(_) => out.failed += 1,
        }
    });
    out
}

/// Returns the default scene, in the spirit of Whitted's 1980 picture: a finite red and yellow
/// checkerboard floor (18 × 18 squares), a glass sphere in front of a mirror sphere, a matte blue sphere, a warm
/// and a cool light, ambient light and a sky. Every length (positions, radii, the checker size,
/// the camera) is multiplied by `scale`, so scale-invariance tests can render the same picture
/// at 1e-2 or 1e4 scene units.
#[must_use]
pub fn default_scene(scale: f32) -> (ListScene, Camera) {
    let s = scale;
    let red = Material {
        kdr: 0.9,
        ..Material::matte(Rgb::new(0.75, 0.08, 0.05))
    };
    let yellow = Material {
        kdr: 0.9,
        ..Material::matte(Rgb::new(0.85, 0.7, 0.1))
    };
    // A finite board, as in Whitted's picture (an infinite one aliases into noise at the
    // horizon).
    let floor = Plane {
        point: Vec3::ZERO,
        normal: Vec3::Y,
        surface: Surface::Checker {
            a: red,
            b: yellow,
            size: 1.0 * s,
        },
        extent: 9.0 * s,
    };
    let glass = Material {
        tt: Attenuation::Exponential(Rgb::new(0.62, 0.9, 0.8).map(|t| t.powf(1.0 / s))),
        ..Material::glass()
    };
    let mirror = Material {
        n: 300.0,
        ..Material::mirror()
    };
    let blue = Material::plastic(Rgb::new(0.1, 0.25, 0.7));
    let shapes = vec![
        Shape::Plane(floor),
        Shape::Sphere(Sphere {
            center: Vec3::new(-0.55, 1.05, 1.3) * s,
            radius: 1.0 * s,
            surface: Surface::Uniform(glass),
        }),
        Shape::Sphere(Sphere {
            center: Vec3::new(1.5, 1.2, -1.4) * s,
            radius: 1.2 * s,
            surface: Surface::Uniform(mirror),
        }),
        Shape::Sphere(Sphere {
            center: Vec3::new(-2.6, 0.6, -1.2) * s,
            radius: 0.6 * s,
            surface: Surface::Uniform(blue),
        }),
    ];
    let lights = vec![
        Light::point(Vec3::new(-4.0, 7.0, 5.0) * s, Rgb::new(0.75, 0.68, 0.55)),
        Light::point(Vec3::new(5.0, 5.0, 3.0) * s, Rgb::new(0.25, 0.3, 0.45)),
    ];
    let scene = ListScene {
        shapes,
        lights,
        ambient: Rgb::new(0.09, 0.09, 0.11),
        sky: Sky {
            horizon: Rgb::new(0.55, 0.65, 0.8),
            zenith: Rgb::new(0.12, 0.25, 0.6),
            ground: Rgb::new(0.45, 0.53, 0.66),
        },
    };
    let camera = Camera::look_at(
        Vec3::new(0.0, 2.3, 7.5) * s,
        Vec3::new(0.0, 0.9, 0.0) * s,
        Vec3::Y,
        42.0,
    );
    (scene, camera)
}

/// Returns [`default_scene`] with every material made Lambertian ([`Material::matte`]): a
/// surface keeps its diffuse color when it has one, mirrors and glass become a light gray
/// (0.7). No material reflects or transmits, so no secondary ray is cast: the tree is the
/// primary ray and its shadow rays, the cheapest scene the tracer sees (the tradeoff's and the
/// trace bench's diffuse-only case).
#[must_use]
pub fn diffuse_scene(scale: f32) -> (ListScene, Camera) {
    let (mut s, c) = default_scene(scale);
    s.map_materials(|m| {
        let color = if m.kdr > 0.0 && !m.fdr.is_black() {
            m.fdr
        } else {
            Rgb::splat(0.7)
        };
        *m = Material::matte(color);
    });
    (s, c)
}

/// Returns the glass-heavy scene of the benches and the trade-off chart: the default scene's
/// floor, lights and sky, with nested dielectrics that keep rays bouncing inside glass.
///
/// - A large crown-glass ball holding an off-centre air bubble and a small diamond (nested
///   media: glass → air and glass → diamond). Rays inside the glass meet the bubble beyond
///   the critical angle (41° for glass to air) and are totally internally reflected.
/// - A hollow ball of smoked glass: a thin shell (outer radius 0.8, inner 0.7, air inside),
///   whose wall traps rays by repeated total internal reflection until the glass absorbs them.
/// - A solid diamond ball (critical angle 24°) and a mirror ball behind, so that the glass is
///   seen in a mirror and the mirror through the glass.
///
/// Every length is multiplied by `scale`, and interior attenuation is rescaled so that the
/// picture is the same at every scale, as in [`default_scene`]. With the default settings
/// most pixels through the glass reach depth 12; see `benches/trace.rs` for the cost.
#[must_use]
pub fn glass_scene(scale: f32) -> (ListScene, Camera) {
    let s = scale;
    let (mut scene, camera) = default_scene(scale);
    // Keep the floor (the first shape) and replace the spheres.
    scene.shapes.truncate(1);
    let tint = |t: Rgb| Attenuation::Exponential(t.map(|t| t.powf(1.0 / s)));
    let glass = Material {
        tt: tint(Rgb::new(0.85, 0.95, 0.9)),
        ..Material::glass()
    };
    let air = Material::dielectric(crate::optics::ior::VACUUM, Attenuation::None);
    // The shell's wall traps rays by total internal reflection for ever (the angle of a chord
    // is the same at each bounce): a smoked glass ends them within a dozen bounces or so, so
    // that a finite tree converges.
    let smoked = Material {
        tt: tint(Rgb::new(0.25, 0.3, 0.35)),
        ..Material::glass()
    };
    let diamond = Material {
        tt: tint(Rgb::new(0.95, 0.95, 0.99)),
        ..Material::diamond()
    };
    let mirror = Material {
        n: 300.0,
        ..Material::mirror()
    };
    let ball = |c: Vec3, r: f32, m: Material| {
        Shape::Sphere(Sphere {
            center: c * s,
            radius: r * s,
            surface: Surface::Uniform(m),
        })
    };
    let big = Vec3::new(-0.7, 1.4, 0.9);
    let shell = Vec3::new(1.45, 0.8, 1.6);
    scene.shapes.extend([
        ball(big, 1.4, glass),
        ball(big + Vec3::new(0.35, 0.2, 0.3), 0.6, air),
        ball(big + Vec3::new(-0.5, -0.35, -0.2), 0.35, diamond),
        ball(shell, 0.8, smoked),
        ball(shell, 0.7, air),
        ball(Vec3::new(2.2, 0.7, -0.6), 0.7, diamond),
        ball(Vec3::new(-1.2, 1.5, -2.8), 1.5, mirror),
    ]);
    (scene, camera)
}
