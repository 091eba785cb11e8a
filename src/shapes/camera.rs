//! A pinhole camera and pixel sampling: a stratified grid of samples per pixel, traced and
//! averaged ([`render_pixel`], [`render_pixel_color`], [`render_pixel_color_into`]).

use crate::color::Rgb;
use crate::scene::Scene;
use crate::settings::Counters;
use crate::shader::Shader;
use crate::shading::Terms;
use crate::tracer::Tracer;
use glam::Vec3;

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
    if samples <= 1 {
        return 1;
    }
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

/// The ray through the centre of `pixel` of an image of `size`: the one sample of a 1 × 1 grid.
#[inline]
fn centre_ray(camera: &Camera, (px, py): (u32, u32), (width, height): (u32, u32)) -> (Vec3, Vec3) {
    camera.ray(px as f32 + 0.5, py as f32 + 0.5, width, height)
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
    if n == 1 {
        // One sample: the pixel's centre, with weight 1 (what the grid gives, without it).
        let (o, d) = centre_ray(camera, (px, py), (width, height));
        f(o, d, 1.0);
        return;
    }
    let inv = 1.0 / (n as f32 * n as f32);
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
    (out.color, out.failed) = render_pixel_color_into(
        tracer,
        scene,
        camera,
        pixel,
        size,
        samples,
        &mut out.counters,
    );
    out
}

/// As [`render_pixel_color`], adding the samples' counters into `counters` (a row's or a
/// frame's sum) instead of returning them: returns the mean color and the number of samples
/// whose trace failed (they count as black; their rays are counted). The color is the same, bit
/// for bit. Each sample is traced with [`Tracer::trace_color_into`].
pub fn render_pixel_color_into<S: Scene + ?Sized, Sh: Shader>(
    tracer: &Tracer<Sh>,
    scene: &S,
    camera: &Camera,
    pixel: (u32, u32),
    size: (u32, u32),
    samples: u32,
    counters: &mut Counters,
) -> (Rgb, u32) {
    if grid_side(samples) == 1 {
        // One sample: its color as it is, what the mean of one gives (0 + c·1 = c, bit for
        // bit: a trace's color has no −0 channel, since its sums start at +0).
        let (o, d) = centre_ray(camera, pixel, size);
        return match tracer.trace_color_into(scene, o, d, counters) {
            Ok(c) => (c, 0),
            Err(_) => (Rgb::BLACK, 1),
        };
    }
    let (mut color, mut failed) = (Rgb::BLACK, 0);
    for_each_sample(camera, pixel, size, samples, |o, d, inv| {
        match tracer.trace_color_into(scene, o, d, counters) {
            Ok(c) => color += c * inv,
            Err(_) => failed += 1,
        }
    });
    (color, failed)
}
