//! The ray-tree evaluator: Whitted's (1980) tree with Hall's shading at every node.
//!
//! A host implements [`Scene`] over its own geometry (a BVH, Embree, anything): closest-hit
//! queries and occlusion queries for shadow rays. [`Tracer`] evaluates the tree of one ray:
//! at each hit a shadow ray per light that can show, the reflected ray and the transmitted
//! ray, each weighted by its coefficient and Fresnel factor and attenuated over its length; it
//! stops at a maximum depth or when a branch's weight falls below ε. The shading step is the
//! [`Shader`] trait: [`HallShader`] is the default, [`PhongShader`] Phong highlights in
//! Whitted's tree.
//!
//! **Depth.** The primary ray is depth 0; a ray spawned at a hit of a depth-d ray has depth
//! d + 1 and is traced only while d + 1 ≤ `max_depth`. No setting can exceed
//! [`MAX_DEPTH_CAP`], so no host setting exhausts the stack (the tree recurses once per level;
//! [`Tracer`] gives the stack the deepest tree needs).
//!
//! **ε termination.** A branch is traced only if its weight (the largest channel of the product
//! of the weights along its path, including the attenuation of every segment already travelled,
//! but not of the segment it is about to travel, whose length is not known yet) is above zero
//! and at least ε. A cut
//! branch returns the [`Bottom`] answer instead. Each cut branch loses at most its weight times
//! the largest radiance a branch can return in the scene, L_max, so a tree cut at ε differs from
//! the full tree by at most the sum of the cut weights times L_max; [`Counters::cut_weight`]
//! reports that sum, and each term of it is below ε (or, for a light, below the light ε).
//! When every material conserves energy (kdr + ksr ≤ 1, kst ≤ 1, colors ≤ 1, reflected plus
//! transmitted weight ≤ 1), one node adds at
//! most L_local = Σj Ilj + Ia (largest channels) and passes on at most what its children return,
//! so over at most `max_depth + 1` levels ending in the background,
//! L_max ≤ (max_depth + 1) · L_local + max background. `tests/trace.rs` checks this bound pixel by
//! pixel.
//!
//! **Shadow rays.** A light gets its shadow ray at a hit unless its weight there, what it could
//! add as a fraction of its intensity (max_c(w·c)/max_c(I) for the path weight w and the
//! light's unshadowed color c), is below [`Settings::light_epsilon`], by default 2⁻²⁴: below
//! the resolution of an f32 of the light's own intensity. Such a light is counted as a cut
//! branch, its weight goes into [`Counters::cut_weight`], and what it loses, at most its weight
//! times its intensity, is within the same bound. A built-in shader is asked first, by a fast
//! path private to the crate, with the light ε over the path weight's largest channel: the
//! Hall shader ([`HallShader`], with the exact powers) bounds a highlight's lobe by
//! e^(−n(1−x)) and so cuts the tails of sharp highlights before evaluating `powf` and Fresnel.
//! It cuts only lights the test above would cut, so no color changes; such a light counts as
//! cut with the light ε as its weight (an upper bound of it), and a tail that `powf` would have
//! made exactly 0 counts as cut rather than black. A host's shader shades every light.
//!
//! **Media.** The tracer keeps the list of media a ray is inside (the outside medium at the
//! bottom, air by default). A ray entering a transmissive surface adds the material's inside
//! (its index and its Tt attenuation); leaving it drops it. So a ray leaving a medium sees the
//! indices swapped, and nested dielectrics (a glass in water) see the right pair, at any nesting
//! the depth cap allows: no medium is ever dropped.
//!
//! **Attenuation.** Each segment is attenuated by the medium it travels through over its length
//! (the material's Tt inside it, the outside medium's attenuation outside); a reflected segment
//! leaving a surface on its outside is also attenuated by that material's Tr.
//!
//! **Dispersion.** An RGB ray whose transmitted branch crosses a dispersive interface (the
//! material, or the medium beyond it, has a [`Dispersion`] other than `None`) splits that
//! branch into [`Settings::bands`] wavelength bands ([`crate::spectral`]): each band's ray
//! refracts, and evaluates Fresnel, with the indices at its centroid wavelength and carries its
//! band's RGB weight; the split node's highlights from lights beyond the surface are the bands'
//! sum. The reflected ray stays one RGB ray, weighted by the bands' reflectances (a band's
//! share under total internal reflection included), and everything above the split stays RGB.
//! Below the split every node
//! reads every index at the band's wavelength and never splits again; ε, the depth cap and the
//! ray budget cut bands as they cut any branch. Shadow rays are not refracted, so they do not
//! disperse. A scene with no dispersive material never takes this path.
//!
//! **Ray budget.** No primary ray's tree casts more than [`Settings::ray_budget`] rays, shadow
//! rays included. A branch past it is cut as ε cuts branches; a node that cannot afford a shadow
//! ray for each of its lights casts those of the lights that could add the most (the largest
//! channel of w·c, its path weight times the light's unshadowed color; ties to the earlier
//! light) and counts the rest as cut, with their light-ε weights, in
//! [`Counters::cut_by_budget`] and [`Counters::cut_weight`]. Each ray is one query of the host,
//! and the default occlusion walk makes at most [`MAX_OCCLUDERS`](crate::scene::MAX_OCCLUDERS)
//! `intersect` calls per shadow ray, so one primary ray calls the host's geometry at most
//! 64 × budget − 63 times (4,194,241 at the default budget). A tree that cannot come near its
//! budget (no dispersive material, and (lights + 1) · (2^(max_depth+1) − 1) ≤ budget, decided
//! once per primary ray) never checks it before a node's lights, and any tree that stays more
//! than one node's lights below it is traced as with no budget, bit for bit.
//!
//! **Primary hits from the host.** [`Tracer::trace_from_hit`] (and its color-only forms)
//! starts a tree from a primary hit the host already has, a rasterized G-buffer's or one of a
//! coherent stream of primary rays (Embree's `rtcIntersect1M` per tile): the hit is checked as
//! any hit, and the result is the trace's had the scene returned that hit, bit for bit. In C,
//! `hall_trace_hits`.
//!
//! **Work follows need.** No shadow ray toward a light that could not contribute (behind an
//! opaque surface, or when the material has no term that light would feed), no reflected ray
//! when the reflected weight is zero, no transmitted ray for a material that cannot transmit or
//! under total internal reflection, and no term evaluated whose coefficient is zero. What a
//! material has is the shader's answer ([`Shader::lobes`], by default its coefficients): the
//! tracer shades a side's lights, and asks for the ray weights, only where the lobes allow,
//! and a material with neither a reflection nor a transmission takes a light loop of its own,
//! with no highlight code in it for the built-in shaders. A host that writes no render passes calls [`Tracer::trace_color`], which skips the six-term
//! breakdowns and returns the same color bit for bit.
//!
//! **Cost.** The evaluator allocates nothing per ray (unless a tree is being recorded), uses
//! static dispatch throughout, and is `Sync`: one tracer can serve every thread.

use crate::attenuation::Attenuation;
use crate::bound::RadianceBound;
use crate::color::Rgb;
use crate::error::{Problem, RayKind, TraceError};
use crate::light::LightSample;
use crate::material::Material;
use crate::offset::Offset;
use crate::optics::{reflect, refract};
use crate::record::{Outcome, Recorder, TreeNode};
use crate::scene::{Hit, Materials, Ray, Scene, check_hit_in_place, check_transmittance};
use crate::settings::{Bottom, MAX_DEPTH_CAP, Medium, Settings};
use crate::shader::{HallShader, PhongShader, Shader, sealed::Seal};
use crate::shading::{LightTerms, RayWeights, ShadingGeometry, Terms};
use crate::spectral::{Bands, Dispersion};
use glam::Vec3;

// The evaluator in parts, each adding its methods to `Tracer` and sharing this module's
// imports (`use super::*`): what a trace adds up (`acc`), the media list (`media`), one node
// with its frame, origins and children (`node`), the light loops and shadow rays (`lights`),
// the split into wavelength bands (`bands`), and the scene of a trace from a host's primary hit
// (`primed`). The public API is here, and what a trace reports in `results`.
mod acc;
mod bands;
mod lights;
mod media;
mod node;
mod primed;
mod results;

pub use results::{ColorTrace, Counters, FirstHit, Trace};

use acc::{Acc, Bare, Branch, Breakdown, Breakdowns, ColorOnly};
use media::{Level, Media, indices, inside};
use node::{Ctx, Frame, Node, Origins, below_surface};

/// Shadow rays to a point light stop this fraction short of it, so a light placed on a surface
/// is not shadowed by that surface.
pub const SHADOW_EPSILON: f32 = 1e-4;

/// The ray-tree evaluator, generic over the shader (static dispatch).
///
/// Built once from validated [`Settings`]; `Sync`, so one tracer serves every thread. It
/// borrows the scene for each trace: the scene's material table and lights were validated when
/// they were built ([`Materials::new`](crate::Materials::new),
/// [`Lights::new`](crate::Lights::new)), so per hit only the hit itself is checked.
///
/// # Stack
///
/// The tree recurses once per level, on the calling thread's stack. The deepest tree a tracer
/// allows ([`MAX_DEPTH_CAP`] levels with a dispersive split on the way, every light shaded and
/// shadowed through the default occlusion walk, the budget's ranking at the deepest node, both
/// shaders, every trace call) was measured to need, as the least thread stack that runs it
/// (`std::thread::Builder::stack_size`, glibc, x86-64, rustc 1.95; the host's own callbacks
/// add theirs):
///
/// | build of the code that traces | per level | depth 32 | documented |
/// | --- | --- | --- | --- |
/// | optimized (release, and the tests' opt-level 1) | 1.5 KiB | 62 KiB (59 KiB at opt-level 1) | **128 KiB** |
/// | debug (opt-level 0) | 4.2 KiB | 164 KiB | **256 KiB** |
///
/// So a thread of 128 KiB (optimized) or 256 KiB (debug), plus what the scene's `intersect`
/// and `occlusion` use, runs any tree; Rust's default of 2 MiB for spawned threads is ample.
/// `tests/work_bounds.rs` runs the deepest tree on a thread of exactly 128 KiB, and
/// `tools/scripts/stack-needs` measures the figures again. The C libraries' figures are in
/// hall.h, at `hall_trace`.
///
/// ```
/// use hall::shapes::default_scene;
/// use hall::{Settings, Tracer};
///
/// let (scene, camera) = default_scene(1.0);
/// let tracer = Tracer::new(Settings::default())?;
/// let (origin, dir) = camera.ray(320.0, 240.0, 640, 480);
/// let t = tracer.trace(&scene, origin, dir)?;
/// assert!(t.color.is_finite() && t.counters.rays() > 1);
/// // The color alone, bit for bit the same, without the six-term breakdowns.
/// assert_eq!(tracer.trace_color(&scene, origin, dir)?.color, t.color);
/// # Ok::<(), hall::TraceError>(())
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Tracer<Sh: Shader = HallShader> {
    settings: Settings,
    shader: Sh,
    /// The outside medium, its attenuation classified once: the media list every primary ray
    /// starts from.
    outside: Media<'static>,
    /// The wavelength bands of a split (`None`: `settings.bands` is 0).
    bands: Option<Bands>,
    /// The ray budget as the light loops read it: `settings.ray_budget`, or `u64::MAX` for
    /// none.
    budget: u64,
    /// The most lights a scene without dispersion may have for no node of any tree to run
    /// short of shadow rays, however the tree grows (`u64::MAX` without a budget): without a
    /// split a node has at most two children, so a tree of depth d has at most 2^(d+1) − 1
    /// nodes, each casting its own ray and at most one shadow ray per light. Then no node
    /// checks the budget before its lights. (A dispersive scene's splits have more children:
    /// its nodes check.)
    unrationed: u64,
    /// The error budget ([`Settings::error_budget`]) in f64, 0 for none.
    target: f64,
    /// With [`ErrorUnit::Srgb8`](crate::settings::ErrorUnit::Srgb8): the budget in codes (and
    /// the tree holds cut branches' bottoms in [`Acc::deferred`]); 0 with the linear unit.
    codes: f64,
    /// ε and the light ε as the cuts test them: the settings', or +∞ with an error budget
    /// (every branch and light is then a candidate, and the budget decides).
    epsilon: f32,
    light_epsilon: f32,
}

impl Tracer<HallShader> {
    /// Returns a tracer with the Hall shader.
    ///
    /// # Errors
    /// As [`Settings::validate`]. `max_depth` above [`MAX_DEPTH_CAP`] is clamped, not an error.
    pub fn new(settings: Settings) -> Result<Self, TraceError> {
        Self::with_shader(settings, HallShader::POWF)
    }
}

impl Tracer<PhongShader> {
    /// Returns a tracer with Phong highlights ([`PhongShader`]).
    ///
    /// # Errors
    /// As [`Settings::validate`].
    pub fn phong(settings: Settings) -> Result<Self, TraceError> {
        Self::with_shader(settings, PhongShader)
    }
}

impl<Sh: Shader> Tracer<Sh> {
    /// Returns a tracer with the given shader.
    ///
    /// # Errors
    /// As [`Settings::validate`]. `max_depth` above [`MAX_DEPTH_CAP`] is clamped, not an error.
    pub fn with_shader(mut settings: Settings, shader: Sh) -> Result<Self, TraceError> {
        settings.validate()?;
        settings.max_depth = settings.max_depth.min(MAX_DEPTH_CAP);
        let budget = match settings.ray_budget {
            0 => u64::MAX,
            b => u64::from(b),
        };
        // (lights + 1) · nodes ≤ budget.
        let nodes = (2u64 << settings.max_depth) - 1;
        let unrationed = match settings.ray_budget {
            0 => u64::MAX,
            b => (u64::from(b) / nodes).saturating_sub(1),
        };
        Ok(Self {
            outside: Media::new(Level::new(settings.outside, None)),
            bands: Bands::new(settings.bands),
            budget,
            unrationed,
            target: f64::from(settings.error_budget),
            codes: match settings.error_unit {
                crate::settings::ErrorUnit::Linear => 0.0,
                crate::settings::ErrorUnit::Srgb8 => f64::from(settings.error_budget),
            },
            epsilon: if settings.error_budget > 0.0 {
                f32::INFINITY
            } else {
                settings.epsilon
            },
            light_epsilon: if settings.error_budget > 0.0 {
                f32::INFINITY
            } else {
                settings.light_epsilon
            },
            settings,
            shader,
        })
    }

    /// Returns the settings in force (after clamping).
    #[must_use]
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// Returns the shader.
    #[must_use]
    pub fn shader(&self) -> &Sh {
        &self.shader
    }

    /// Traces the tree of the primary ray from `origin` in `direction` (normalized here).
    ///
    /// # Errors
    /// [`TraceError::InvalidRay`] for a non-finite origin or a zero or non-finite direction,
    /// and [`TraceError::InvalidScene`] for an unusable ambient light (nothing is traced);
    /// [`TraceError::InvalidHit`] when the scene answered a query with an unusable hit,
    /// background or transmittance (that branch is treated as a miss, or as blocked, the rest
    /// of the tree is traced, but no color is returned): the problem, and the kind and depth of
    /// the first ray that met one.
    pub fn trace<S: Scene + ?Sized>(
        &self,
        scene: &S,
        origin: Vec3,
        direction: Vec3,
    ) -> Result<Trace, TraceError> {
        self.trace_with(scene, origin, direction, &mut crate::record::NoRecord)
    }

    /// As [`Tracer::trace`], also recording the tree of the ray into `recorder` (for example a
    /// [`RayTree`](crate::record::RayTree)).
    ///
    /// # Errors
    /// As [`Tracer::trace`].
    pub fn trace_with<S: Scene + ?Sized, R: Recorder>(
        &self,
        scene: &S,
        origin: Vec3,
        direction: Vec3,
        recorder: &mut R,
    ) -> Result<Trace, TraceError> {
        self.trace_full(scene, &RadianceBound::UNKNOWN, origin, direction, recorder)
    }

    /// As [`Tracer::trace`], with the scene's radiance bound `bound` (computed once per scene
    /// by [`RadianceBound::new`] with this tracer's shader, or [`Tracer::radiance_bound`]):
    /// then [`Counters::cut_bound`] is the certified truncation bound of the ray. The same tree
    /// and color, bit for bit. A bound of another scene or shader certifies nothing.
    ///
    /// ```
    /// use hall::shapes::glass_scene;
    /// use hall::{Settings, Tracer};
    ///
    /// let (scene, camera) = glass_scene(1.0);
    /// let tracer = Tracer::new(Settings::default())?;
    /// let bound = tracer.radiance_bound(&scene);
    /// let (origin, dir) = camera.ray(320.0, 240.0, 640, 480);
    /// let t = tracer.trace_bounded(&scene, &bound, origin, dir)?;
    /// assert!(t.counters.cut_bound.is_finite());
    /// // Without the scene's bound, a cut branch could have lost anything.
    /// assert_eq!(tracer.trace(&scene, origin, dir)?.color, t.color);
    /// # Ok::<(), hall::TraceError>(())
    /// ```
    ///
    /// # Errors
    /// As [`Tracer::trace`].
    pub fn trace_bounded<S: Scene + ?Sized>(
        &self,
        scene: &S,
        bound: &RadianceBound,
        origin: Vec3,
        direction: Vec3,
    ) -> Result<Trace, TraceError> {
        self.trace_full(
            scene,
            bound,
            origin,
            direction,
            &mut crate::record::NoRecord,
        )
    }

    /// Returns the radiance bound of `scene` under this tracer's shader
    /// ([`RadianceBound::new`]): compute it once per scene, not per ray.
    #[must_use]
    pub fn radiance_bound<S: Scene + ?Sized>(&self, scene: &S) -> RadianceBound {
        RadianceBound::new(scene, &self.shader)
    }

    fn trace_full<S: Scene + ?Sized, R: Recorder>(
        &self,
        scene: &S,
        bound: &RadianceBound,
        origin: Vec3,
        direction: Vec3,
        recorder: &mut R,
    ) -> Result<Trace, TraceError> {
        let mut counters = Counters::default();
        let mut acc = Acc::<Breakdowns>::new(&mut counters, bound.table());
        self.run(scene, origin, direction, &mut acc, recorder)?;
        let (color, first, b) = (acc.color, acc.first, acc.breakdown);
        Ok(Trace {
            color,
            terms: b.terms,
            first_hit: b.first_hit,
            background: b.background,
            first,
            counters,
        })
    }

    /// Traces the tree of the primary ray from `origin` in `direction` (normalized here) for
    /// its color alone: the same tree, the same rays and the same color, bit for bit, as
    /// [`Tracer::trace`], without the six-term breakdowns ([`Trace::terms`],
    /// [`Trace::first_hit`]). For a host that writes no render passes.
    ///
    /// # Errors
    /// As [`Tracer::trace`].
    #[inline]
    pub fn trace_color<S: Scene + ?Sized>(
        &self,
        scene: &S,
        origin: Vec3,
        direction: Vec3,
    ) -> Result<ColorTrace, TraceError> {
        let mut counters = Counters::default();
        let (color, first, _) = self.run_color::<S, ColorOnly>(
            scene,
            &RadianceBound::UNKNOWN,
            origin,
            direction,
            &mut counters,
        )?;
        Ok(ColorTrace {
            color,
            first,
            counters,
        })
    }

    /// Traces the tree of the primary ray from `origin` in `direction` (normalized here) for
    /// its color alone, as [`Tracer::trace_color`] (the same tree and color, bit for bit), adding
    /// its counters into `counters` instead of returning them, and keeping no first hit: the
    /// leanest path, for a host that sums counters over a pixel, a row or a frame (the render
    /// example and `hall_trace_colors` call it).
    ///
    /// The ray budget ([`Settings::ray_budget`]) still counts this trace's rays alone.
    /// `counters` receive the rays this trace cast even when it fails with
    /// [`TraceError::InvalidHit`] (they were cast); nothing is added for
    /// [`TraceError::InvalidRay`] or [`TraceError::InvalidScene`], which trace nothing.
    ///
    /// ```
    /// use hall::shapes::default_scene;
    /// use hall::{Counters, Settings, Tracer};
    ///
    /// let (scene, camera) = default_scene(1.0);
    /// let tracer = Tracer::new(Settings::default())?;
    /// let mut sum = Counters::default();
    /// let (origin, dir) = camera.ray(320.0, 240.0, 640, 480);
    /// let c = tracer.trace_color_into(&scene, origin, dir, &mut sum)?;
    /// let t = tracer.trace_color(&scene, origin, dir)?;
    /// assert_eq!((c, sum), (t.color, t.counters));
    /// tracer.trace_color_into(&scene, origin, dir, &mut sum)?;
    /// assert_eq!(sum.primary, 2);
    /// # Ok::<(), hall::TraceError>(())
    /// ```
    ///
    /// # Errors
    /// As [`Tracer::trace`].
    #[inline]
    pub fn trace_color_into<S: Scene + ?Sized>(
        &self,
        scene: &S,
        origin: Vec3,
        direction: Vec3,
        counters: &mut Counters,
    ) -> Result<Rgb, TraceError> {
        Ok(self
            .run_color::<S, Bare>(scene, &RadianceBound::UNKNOWN, origin, direction, counters)?
            .0)
    }

    /// As [`Tracer::trace_color_into`] (the same tree and color, bit for bit), with the scene's
    /// radiance bound `bound` ([`Tracer::trace_bounded`]): the [`Counters::cut_bound`] added
    /// into `counters` is then the certified truncation bound of the ray.
    ///
    /// # Errors
    /// As [`Tracer::trace`].
    #[inline]
    pub fn trace_color_bounded_into<S: Scene + ?Sized>(
        &self,
        scene: &S,
        bound: &RadianceBound,
        origin: Vec3,
        direction: Vec3,
        counters: &mut Counters,
    ) -> Result<Rgb, TraceError> {
        Ok(self
            .run_color::<S, Bare>(scene, bound, origin, direction, counters)?
            .0)
    }

    /// As [`Tracer::trace_color_bounded_into`] (the same tree, color and counters, bit for
    /// bit), also returning the ray's own truncation bound, the [`Counters::cut_bound`] it
    /// added: for a pixel that sums its samples' bounds without counters of its own per sample.
    #[inline]
    pub(crate) fn trace_color_bound_of<S: Scene + ?Sized>(
        &self,
        scene: &S,
        bound: &RadianceBound,
        origin: Vec3,
        direction: Vec3,
        counters: &mut Counters,
    ) -> Result<(Rgb, f64), TraceError> {
        let (color, _, spent) =
            self.run_color::<S, Bare>(scene, bound, origin, direction, counters)?;
        Ok((color, spent))
    }

    /// Traces the tree of the primary ray from `origin` in `direction` (normalized here) from
    /// the primary hit the host already has: `hit` is what the scene's `intersect` would return
    /// for that ray, `None` for a miss. The result is [`Tracer::trace`]'s had `intersect`
    /// returned `hit`, bit for bit: the same color, breakdowns, first hit and counters (the
    /// primary ray counts as cast, since it was); the scene answers every other query of the
    /// tree as usual.
    ///
    /// The ray hall shades is `Ray::new(origin, u)` with `u` =
    /// [`unit_normal`](crate::scene::unit_normal)`(direction)`, and `hit.t` is along `u`. A
    /// direction within 4 ulps of unit length (a camera's) is used as it is, so a host that
    /// traces unit directions intersects exactly the ray hall shades; one that normalizes
    /// in its own way may differ from it by an ulp.
    ///
    /// For hosts that find their primary hits themselves: a rasterizer's G-buffer (depth,
    /// normal and material per pixel, then hall for reflections, refractions and shadows), or a
    /// coherent stream of primary rays (Embree's `rtcIntersect1M` over a tile, which is faster
    /// than one `rtcIntersect1` per ray) whose hits are then shaded one by one.
    ///
    /// ```
    /// use hall::shapes::default_scene;
    /// use hall::{Scene, Settings, Tracer};
    ///
    /// let (scene, camera) = default_scene(1.0);
    /// let tracer = Tracer::new(Settings::default())?;
    /// let (origin, dir) = camera.ray(320.0, 300.0, 640, 480);
    /// // The host's own primary query (here the scene's; a G-buffer or a ray stream in
    /// // practice), for the unit direction.
    /// let hit = scene.intersect(&hall::Ray::new(origin, dir));
    /// let from_hit = tracer.trace_from_hit(&scene, origin, dir, hit)?;
    /// assert_eq!(from_hit, tracer.trace(&scene, origin, dir)?);
    /// # Ok::<(), hall::TraceError>(())
    /// ```
    ///
    /// # Errors
    /// As [`Tracer::trace`]: [`TraceError::InvalidHit`] with [`RayKind::Primary`] at depth 0
    /// when `hit` fails [`check_hit`](crate::scene::check_hit) for the ray (the tree is then
    /// that of a miss, as for a scene's unusable answer).
    pub fn trace_from_hit<S: Scene + ?Sized>(
        &self,
        scene: &S,
        origin: Vec3,
        direction: Vec3,
        hit: Option<Hit>,
    ) -> Result<Trace, TraceError> {
        self.trace(&primed::Primed::new(scene, hit), origin, direction)
    }

    /// As [`Tracer::trace_from_hit`], for the color alone: [`Tracer::trace_color`]'s result
    /// had `intersect` returned `hit` for the primary ray, bit for bit.
    ///
    /// # Errors
    /// As [`Tracer::trace_from_hit`].
    pub fn trace_color_from_hit<S: Scene + ?Sized>(
        &self,
        scene: &S,
        origin: Vec3,
        direction: Vec3,
        hit: Option<Hit>,
    ) -> Result<ColorTrace, TraceError> {
        self.trace_color(&primed::Primed::new(scene, hit), origin, direction)
    }

    /// As [`Tracer::trace_from_hit`], for the color alone, adding the counters into
    /// `counters`: [`Tracer::trace_color_into`]'s result had `intersect` returned `hit` for the
    /// primary ray, bit for bit (what `hall_trace_hits` calls).
    ///
    /// # Errors
    /// As [`Tracer::trace_from_hit`].
    pub fn trace_color_from_hit_into<S: Scene + ?Sized>(
        &self,
        scene: &S,
        origin: Vec3,
        direction: Vec3,
        hit: Option<Hit>,
        counters: &mut Counters,
    ) -> Result<Rgb, TraceError> {
        self.trace_color_into(
            &primed::Primed::new(scene, hit),
            origin,
            direction,
            counters,
        )
    }

    /// The color-only traces' common part: the tree with no breakdowns (`B` says whether the
    /// first hit is kept) and no recorder, counting into `counters`.
    #[inline(always)]
    fn run_color<S: Scene + ?Sized, B: Breakdown>(
        &self,
        scene: &S,
        bound: &RadianceBound,
        origin: Vec3,
        direction: Vec3,
        counters: &mut Counters,
    ) -> Result<(Rgb, Option<FirstHit>, f64), TraceError> {
        let mut acc = Acc::<B>::new(counters, bound.table());
        self.run(
            scene,
            origin,
            direction,
            &mut acc,
            &mut crate::record::NoRecord,
        )?;
        Ok((acc.color, acc.first, acc.spent))
    }

    #[inline(always)]
    fn run<S: Scene + ?Sized, B: Breakdown, R: Recorder>(
        &self,
        scene: &S,
        origin: Vec3,
        direction: Vec3,
        acc: &mut Acc<B>,
        recorder: &mut R,
    ) -> Result<(), TraceError> {
        if !crate::offset::in_range(origin) {
            return Err(TraceError::InvalidRay(Problem::RayOrigin));
        }
        // A direction already unit (a camera's) is used as it is.
        let Some(direction) = crate::scene::unit_normal(direction) else {
            return Err(TraceError::InvalidRay(Problem::RayDirection));
        };
        let ambient = scene.ambient();
        if !ambient.is_finite_non_negative() {
            return Err(TraceError::InvalidScene(Problem::Ambient));
        }
        let dispersive = self.bands.is_some() && scene.materials().any_dispersive();
        let lights = scene.lights().as_slice().len() as u64;
        let ctx = Ctx {
            scene,
            ambient,
            dispersive,
            unrationed: lights <= self.unrationed && !dispersive,
        };
        let node = Node {
            ray: Ray::new(origin, direction),
            kind: RayKind::Primary,
            depth: 0,
            weight: Rgb::WHITE,
            extra: None,
            media: &self.outside,
            branch: Branch::Root,
            parent: None,
            wavelength: None,
        };
        self.trace_node(&ctx, &node, acc, recorder);
        if self.target != 0.0 {
            if acc.spent > self.target_now(acc) {
                acc.counters.over_budget += 1;
            }
            acc.color = acc.color.add_nn(acc.deferred);
        }
        acc.counters.cut_bound += acc.spent;
        match acc.error.take() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// What the error budget allows this trace's cuts in all, in linear units: the target
    /// itself, or with the display-referred unit the room [`srgb_room`](crate::settings::srgb_room)
    /// leaves above the darkest channel of the color found so far, which then holds only terms
    /// an uncut tree has too (cut branches' bottoms wait in [`Acc::deferred`]) and only grows,
    /// so a cut that fits stays within every later target.
    #[inline]
    fn target_now<B: Breakdown>(&self, acc: &Acc<B>) -> f64 {
        if self.codes == 0.0 {
            self.target
        } else {
            let e = acc.color;
            crate::settings::srgb_room(f64::from(e.r.min(e.g).min(e.b)), self.codes)
        }
    }

    /// Whether the error budget lets the tree make a cut that could lose `loss`: while within
    /// the target, when the loss fits in what is left of it; once over it (only the hard limits
    /// put a ray there, and no tracing wins it back), when the fixed settings would make the
    /// cut (`below_fixed`: the weight below ε or the light ε), every cut still charged.
    #[inline]
    fn budget_allows<B: Breakdown>(&self, acc: &Acc<B>, loss: f64, below_fixed: bool) -> bool {
        let target = self.target_now(acc);
        if acc.spent > target {
            below_fixed
        } else {
            acc.spent + loss <= target
        }
    }

    /// Returns the scene's background in `dir`, checked (black, and the problem kept, when it
    /// is negative or not finite).
    #[inline]
    fn background<S: Scene + ?Sized, B: Breakdown>(
        &self,
        ctx: &Ctx<'_, S>,
        dir: Vec3,
        node: &Node,
        acc: &mut Acc<B>,
    ) -> Rgb {
        let c = ctx.scene.background(dir);
        if c.is_finite_non_negative() {
            c
        } else {
            acc.fail(Problem::Background, node.kind, node.depth);
            Rgb::BLACK
        }
    }

    /// Returns what a cut branch returns (before its weight).
    fn bottom<S: Scene + ?Sized, B: Breakdown>(
        &self,
        ctx: &Ctx<'_, S>,
        node: &Node,
        acc: &mut Acc<B>,
    ) -> Rgb {
        match self.settings.bottom {
            Bottom::Black => Rgb::BLACK,
            Bottom::Background => self.background(ctx, node.ray.direction, node, acc),
            Bottom::Ambient => ctx.ambient,
        }
    }
}

/// How far past the horizon [`keep_on_viewer_side`] bends a shading normal: n·v ≈ this.
pub const SHADING_NORMAL_MIN_COS: f32 = 1e-3;

/// Returns the shading normal `n` bent toward the unit viewer direction `v` so that
/// n·v ≈ [`SHADING_NORMAL_MIN_COS`] (the smallest rotation in the plane of `n` and `v`), for an
/// interpolated normal that faces away from the viewer although the geometric surface faces
/// it. For `n = −v` exactly (no plane to bend in) the result is `v` itself. `None` for NaN or
/// infinite input (the tracer then falls back to the geometric normal). The tracer bends only
/// normals with n·v ≤ 0, so it is continuous with the unbent ones.
#[inline]
#[must_use]
pub fn keep_on_viewer_side(n: Vec3, v: Vec3) -> Option<Vec3> {
    crate::optics::normalize(n + (SHADING_NORMAL_MIN_COS - n.dot(v)) * v).filter(|b| b.dot(v) > 0.0)
}
