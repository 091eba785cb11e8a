//! One pixel: its stratified samples ([`Samples`]), traced and averaged ([`render_pixel`],
//! [`render_pixel_color`], [`render_pixel_color_into`]).

use super::{Camera, ImageError};
use crate::color::Rgb;
use crate::error::TraceError;
use crate::scene::Scene;
use crate::shader::Shader;
use crate::shading::Terms;
use crate::tracer::Counters;
use crate::tracer::Tracer;
use glam::Vec3;

/// A pixel's stratified sample pattern: `count` samples, each at the centre of its own cell of
/// the pixel, weighted by its cell's area.
///
/// The pixel is cut into `rows` = round(√count) rows of equal height, and row `j` (from the
/// top) into [`row_len(j)`](Self::row_len) cells of equal width: `count / rows` cells, one
/// more for the first `count % rows` rows. A square count n² is therefore the n × n grid (4
/// gives 2 × 2, 1 the pixel centre), every cell of weight 1/n²; any other count is as close to
/// a grid as rows of whole cells allow (2: two cells side by side; 3: two above one; 5: three
/// above two), each sample weighted by its cell's area 1 / (rows × row length), so the
/// weights sum to 1. The positions are fixed, not jittered, so every render of a scene is
/// reproducible and comparable with a reference.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Samples {
    count: u32,
    rows: u32,
}

impl Samples {
    /// The most samples per pixel: 65,536 (a 256 × 256 grid). Beyond it an f32 mean gains
    /// nothing, and a row of a wide image would take minutes between two progress reports.
    pub const MAX: u32 = 1 << 16;

    /// One sample, at the pixel's centre.
    pub const ONE: Samples = Samples { count: 1, rows: 1 };

    /// Returns the pattern of `count` samples.
    ///
    /// # Errors
    /// [`ImageError::Samples`] if `count` is 0 or above [`Samples::MAX`].
    ///
    /// ```
    /// use hall::Samples;
    ///
    /// let s = Samples::new(4)?;
    /// assert_eq!((s.count(), s.rows(), s.row_len(0), s.row_len(1)), (4, 2, 2, 2));
    /// let s = Samples::new(3)?; // two cells above one
    /// assert_eq!((s.rows(), s.row_len(0), s.row_len(1)), (2, 2, 1));
    /// assert!(Samples::new(0).is_err() && Samples::new(Samples::MAX + 1).is_err());
    /// # Ok::<(), hall::ImageError>(())
    /// ```
    pub const fn new(count: u32) -> Result<Self, ImageError> {
        if count == 0 || count > Self::MAX {
            return Err(ImageError::Samples { samples: count });
        }
        // round(√count): ⌊√count⌋, plus one where count > r² + r (that is, √count ≥ r + ½,
        // which no integer count equals).
        let r = count.isqrt();
        let rows = if count - r * r > r { r + 1 } else { r };
        Ok(Self { count, rows })
    }

    /// Returns the number of samples.
    #[must_use]
    pub const fn count(self) -> u32 {
        self.count
    }

    /// Returns the number of rows of cells (round(√count)).
    #[must_use]
    pub const fn rows(self) -> u32 {
        self.rows
    }

    /// Returns the number of cells in row `j` (0 for `j ≥ rows`).
    #[must_use]
    pub const fn row_len(self, j: u32) -> u32 {
        if j >= self.rows {
            return 0;
        }
        self.count / self.rows + (j < self.count % self.rows) as u32
    }

    /// Calls `f(x, y, weight)` for each sample of pixel (`px`, `py`), in order (row by row,
    /// left to right), at image position (`x`, `y`) (continuous pixel coordinates) with the
    /// weight of its cell.
    #[inline]
    pub(super) fn for_each(self, (px, py): (u32, u32), mut f: impl FnMut(f32, f32, f32)) {
        for j in 0..self.rows {
            let k = self.row_len(j);
            let inv = 1.0 / (self.rows as f32 * k as f32);
            let y = py as f32 + (j as f32 + 0.5) / self.rows as f32;
            for i in 0..k {
                f(px as f32 + (i as f32 + 0.5) / k as f32, y, inv);
            }
        }
    }
}

impl TryFrom<u32> for Samples {
    type Error = ImageError;

    /// As [`Samples::new`].
    fn try_from(count: u32) -> Result<Self, ImageError> {
        Self::new(count)
    }
}

/// What one pixel gathered ([`render_pixel`]): the means of its samples' color, terms and
/// background, weighted by their cells, and the summed counters.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PixelResult {
    /// Mean color.
    pub color: Rgb,
    /// Mean of the tree-summed terms ([`Trace::terms`](crate::Trace::terms)).
    pub terms: Terms,
    /// Mean of the first-hit terms ([`Trace::first_hit`](crate::Trace::first_hit)).
    pub first_hit: Terms,
    /// Mean background seen directly.
    pub background: Rgb,
    /// Counters summed over the samples (failed samples' rays included).
    pub counters: Counters,
    /// Samples whose trace failed (an unusable answer from the scene); they count as black.
    pub failed: u32,
    /// The first failed sample's error, if any.
    pub error: Option<TraceError>,
}

/// The mean color of one pixel and its counters ([`render_pixel_color`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PixelColor {
    /// Mean color, identical to [`PixelResult::color`].
    pub color: Rgb,
    /// Counters summed over the samples (failed samples' rays included).
    pub counters: Counters,
    /// Samples whose trace failed; they count as black.
    pub failed: u32,
    /// The first failed sample's error, if any.
    pub error: Option<TraceError>,
}

/// The mean color of one pixel whose counters went into the caller's sum
/// ([`render_pixel_color_into`]): a [`PixelColor`] without its counters.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SampledColor {
    /// Mean color, identical to [`PixelColor::color`].
    pub color: Rgb,
    /// Samples whose trace failed; they count as black.
    pub failed: u32,
    /// The first failed sample's error, if any.
    pub error: Option<TraceError>,
}

impl From<&PixelResult> for PixelColor {
    /// The color part of a full pixel result.
    fn from(p: &PixelResult) -> Self {
        Self {
            color: p.color,
            counters: p.counters,
            failed: p.failed,
            error: p.error,
        }
    }
}

/// Traces `pixel` = (x, y) of an image of `size` = (width, height) pixels (both positive) with
/// the stratified `samples`, and returns the means over the samples: color, tree-summed and
/// first-hit terms, background, and the summed counters.
pub fn render_pixel<S: Scene + ?Sized, Sh: Shader>(
    tracer: &Tracer<Sh>,
    scene: &S,
    camera: &Camera,
    pixel: (u32, u32),
    size: (u32, u32),
    samples: Samples,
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
            Err(e) => {
                out.failed += 1;
                out.error.get_or_insert(e);
            }
        }
    });
    out
}

/// The ray through the centre of `pixel` of an image of `size`: the one sample of
/// [`Samples::ONE`].
#[inline]
fn centre_ray(camera: &Camera, (px, py): (u32, u32), (width, height): (u32, u32)) -> (Vec3, Vec3) {
    camera.ray(px as f32 + 0.5, py as f32 + 0.5, width, height)
}

/// Calls `f(origin, direction, weight)` for each sample of the pixel, in order.
fn for_each_sample(
    camera: &Camera,
    pixel: (u32, u32),
    (width, height): (u32, u32),
    samples: Samples,
    mut f: impl FnMut(Vec3, Vec3, f32),
) {
    if samples.count == 1 {
        // One sample: the pixel's centre, with weight 1 (what the grid gives, without it).
        let (o, d) = centre_ray(camera, pixel, (width, height));
        f(o, d, 1.0);
        return;
    }
    samples.for_each(pixel, |x, y, inv| {
        let (o, d) = camera.ray(x, y, width, height);
        f(o, d, inv);
    });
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
    samples: Samples,
) -> PixelColor {
    let mut counters = Counters::default();
    let c = render_pixel_color_into(tracer, scene, camera, pixel, size, samples, &mut counters);
    PixelColor {
        color: c.color,
        counters,
        failed: c.failed,
        error: c.error,
    }
}

/// As [`render_pixel_color`], adding the samples' counters into `counters` (a row's or a
/// frame's sum) instead of returning them (failed samples' rays are counted too). The color is
/// the same, bit for bit. Each sample is traced with [`Tracer::trace_color_into`].
pub fn render_pixel_color_into<S: Scene + ?Sized, Sh: Shader>(
    tracer: &Tracer<Sh>,
    scene: &S,
    camera: &Camera,
    pixel: (u32, u32),
    size: (u32, u32),
    samples: Samples,
    counters: &mut Counters,
) -> SampledColor {
    if samples.count == 1 {
        // One sample: its color as it is, what the mean of one gives (0 + c·1 = c, bit for
        // bit: a trace's color has no −0 channel, since its sums start at +0).
        let (o, d) = centre_ray(camera, pixel, size);
        return match tracer.trace_color_into(scene, o, d, counters) {
            Ok(color) => SampledColor {
                color,
                ..SampledColor::default()
            },
            Err(e) => SampledColor {
                color: Rgb::BLACK,
                failed: 1,
                error: Some(e),
            },
        };
    }
    let mut out = SampledColor::default();
    for_each_sample(camera, pixel, size, samples, |o, d, inv| {
        match tracer.trace_color_into(scene, o, d, counters) {
            Ok(c) => out.color += c * inv,
            Err(e) => {
                out.failed += 1;
                out.error.get_or_insert(e);
            }
        }
    });
    out
}

/// The mean color of one pixel and its certified truncation bound
/// ([`render_pixel_bounded_into`], [`render_image_bounded`](super::render_image_bounded)).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BoundedColor {
    /// Mean color, identical to [`SampledColor::color`].
    pub color: Rgb,
    /// The pixel's certified truncation bound: the mean over its samples (with their cells'
    /// weights) of each sample's [`Counters::cut_bound`], so that every channel of `color`
    /// differs from the deep, uncut tree's pixel by at most this (f32 rounding aside;
    /// docs/stability.md). Infinite where the scene's radiance bound is and a branch was cut.
    /// A failed sample (black in the mean) makes the pixel's bound infinite: its color is not
    /// the tree's.
    pub bound: f64,
}

/// As [`render_pixel_color_into`] (the same color, bit for bit, and the same counters added
/// into `counters`, each sample's summed on its own first, so the f64 sums may differ in
/// their last bits), with the scene's radiance bound `bound`
/// ([`Tracer::radiance_bound`](crate::Tracer::radiance_bound)): also the pixel's certified
/// truncation bound ([`BoundedColor::bound`]), the samples whose trace failed (black in the
/// mean) and the first one's error.
#[allow(clippy::too_many_arguments)]
pub fn render_pixel_bounded_into<S: Scene + ?Sized, Sh: Shader>(
    tracer: &Tracer<Sh>,
    scene: &S,
    bound: &crate::bound::RadianceBound,
    camera: &Camera,
    pixel: (u32, u32),
    size: (u32, u32),
    samples: Samples,
    counters: &mut Counters,
) -> (BoundedColor, u32, Option<TraceError>) {
    let mut out = BoundedColor::default();
    let (mut failed, mut error) = (0, None);
    let mut one = |o, d, inv: f32, out: &mut BoundedColor| match tracer
        .trace_color_bound_of(scene, bound, o, d, counters)
    {
        Ok((color, b)) => {
            out.bound += f64::from(inv) * b;
            Some(color)
        }
        Err(e) => {
            failed += 1;
            error.get_or_insert(e);
            out.bound = f64::INFINITY;
            None
        }
    };
    if samples.count == 1 {
        let (o, d) = centre_ray(camera, pixel, size);
        out.color = one(o, d, 1.0, &mut out).unwrap_or(Rgb::BLACK);
    } else {
        for_each_sample(camera, pixel, size, samples, |o, d, inv| {
            if let Some(c) = one(o, d, inv, &mut out) {
                out.color += c * inv;
            }
        });
    }
    (out, failed, error)
}
