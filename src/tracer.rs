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
//! [`MAX_DEPTH_CAP`], so no host setting exhausts the stack (the tree recurses once per level).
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
//! times its intensity, is within the same bound. The shader is asked first
//! ([`Shader::light_color_above`], with the light ε over the path weight's largest channel):
//! the Hall shader bounds a highlight's lobe by e^(−n(1−x)) and so cuts the tails of sharp
//! highlights before evaluating `powf` and Fresnel. It cuts only lights the test above would
//! cut, so no color changes; such a light counts as cut with the light ε as its weight (an
//! upper bound of it), and a tail that `powf` would have made exactly 0 counts as cut rather
//! than black.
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
//! **Work follows need.** No shadow ray toward a light that could not contribute (behind an
//! opaque surface, or when the material has no term that light would feed), no reflected ray
//! when the reflected weight is zero, no transmitted ray for a material that cannot transmit or
//! under total internal reflection, and no term evaluated whose coefficient is zero. A host
//! that writes no render passes calls [`Tracer::trace_color`], which skips the six-term
//! breakdowns and returns the same color bit for bit.
//!
//! **Cost.** The evaluator allocates nothing per ray (unless a tree is being recorded), uses
//! static dispatch throughout, and is `Sync`: one tracer can serve every thread.

use crate::attenuation::Attenuation;
use crate::color::Rgb;
use crate::error::{Problem, RayKind, TraceError};
use crate::light::LightSample;
use crate::material::Material;
use crate::offset::Offset;
use crate::optics::{reflect, refract};
use crate::record::{Outcome, Recorder, TreeNode};
use crate::scene::{Hit, Materials, Ray, Scene, check_hit_in_place, check_transmittance};
use crate::settings::{
    Bottom, ColorTrace, Counters, FirstHit, MAX_DEPTH_CAP, Medium, Settings, Trace,
};
use crate::shader::{HallShader, PhongShader, Shader};
use crate::shading::{LightTerms, RayWeights, ShadingGeometry, Terms};
use crate::spectral::{Bands, Dispersion};
use glam::Vec3;

/// Shadow rays to a point light stop this fraction short of it, so a light placed on a surface
/// is not shadowed by that surface.
pub const SHADOW_EPSILON: f32 = 1e-4;

/// Where a node sits relative to the root, for [`Trace::first_hit`].
#[derive(Clone, Copy, PartialEq, Eq)]
enum Branch {
    Root,
    Reflected,
    Transmitted,
}

/// The media a ray is inside, innermost first, as a list threaded through the tracer's stack
/// frames: a transmitted ray entering a medium gets a new head that points at its parent's list;
/// one leaving a medium uses its parent's tail. Nothing is copied or allocated but the new head,
/// and no medium is ever dropped: each entry is one level of the tree, so the depth cap bounds
/// the list.
#[derive(Clone, Copy, Debug)]
struct Media<'a> {
    top: Level<'a>,
    below: Option<&'a Media<'a>>,
}

/// One medium of the list, with whether its attenuation is the identity (decided once, when
/// the medium is entered, rather than at every segment through it).
#[derive(Clone, Copy, Debug)]
struct Level<'a> {
    medium: Medium,
    /// The medium's index as a function of wavelength, when it has one (the outside medium
    /// has none): borrowed from the material, so a pushed medium copies no coefficients.
    dispersion: Option<&'a Dispersion>,
    clear: bool,
    /// For Hall's exponential T^D, ln T per channel (T clamped to \[0, 1\]): each segment
    /// then costs one `exp` per channel instead of one `powf`.
    log_t: Option<Rgb>,
}

impl<'a> Level<'a> {
    #[inline]
    fn new(medium: Medium, dispersion: Option<&'a Dispersion>) -> Self {
        Self::with_log(
            medium,
            dispersion,
            crate::scene::log_attenuation(medium.attenuation),
        )
    }

    /// As [`Level::new`], with ln T already known (`log_attenuation` of the medium's).
    #[inline]
    fn with_log(medium: Medium, dispersion: Option<&'a Dispersion>, log_t: Option<Rgb>) -> Self {
        Self {
            dispersion,
            clear: medium.attenuation.is_none(),
            log_t,
            medium,
        }
    }

    /// The medium's index at `wavelength` (nm), or its RGB index for `None`.
    #[inline]
    fn ior_at(&self, wavelength: Option<f32>) -> f32 {
        match wavelength {
            None => self.medium.ior,
            Some(l) => self
                .dispersion
                .and_then(|d| d.index(l))
                .unwrap_or(self.medium.ior),
        }
    }

    /// The medium's attenuation over distance `d`: [`Attenuation::eval`], with T^D as
    /// e^(D ln T) (within a few f32 ulps of it; `tests/end_to_end.rs` bounds the renders).
    #[inline]
    fn attenuation(&self, d: f32) -> Rgb {
        match self.log_t {
            Some(l) if d > 0.0 => {
                // ln 1 = 0 keeps 1 even at D = ∞; ln 0 = −∞ gives e^−∞ = 0 for every D > 0.
                l.map(|l| if l == 0.0 { 1.0 } else { (d * l).exp() })
            }
            Some(_) if !d.is_nan() => Rgb::WHITE,
            _ => self.medium.attenuation.eval(d),
        }
    }
}

impl<'a> Media<'a> {
    #[inline]
    fn new(outside: Level<'a>) -> Self {
        Self {
            top: outside,
            below: None,
        }
    }
    #[inline]
    fn top(&self) -> &Medium {
        &self.top.medium
    }
    /// The medium a ray leaving the top one enters (the outside medium stays when it is the
    /// only one: a ray leaving a surface it never entered).
    #[inline]
    fn below_top(&self) -> &Medium {
        &self.below_top_level().medium
    }
    #[inline]
    fn below_top_level(&self) -> &Level<'a> {
        self.below.map_or(&self.top, |b| &b.top)
    }
    #[inline]
    fn pushed(&'a self, m: Level<'a>) -> Self {
        Self {
            top: m,
            below: Some(self),
        }
    }
    #[inline]
    fn popped(&'a self) -> &'a Self {
        self.below.unwrap_or(self)
    }
}

/// What a trace keeps besides its color, counters and first hit: the six-term breakdowns of
/// [`Tracer::trace`] ([`Breakdowns`]), or nothing ([`ColorOnly`], [`Tracer::trace_color`]). A
/// type parameter, so the color-only tree compiles with no breakdown code in it.
trait Breakdown: Default {
    /// Whether the node's six local terms are built at all.
    const ON: bool;
    /// Whether the primary ray's first hit is kept ([`Trace::first`]).
    const FIRST: bool = true;
    /// Adds radiance `c` brought back by a ray of `kind` that did not hit (escaped or cut).
    #[inline]
    fn leaf(&mut self, kind: RayKind, branch: Branch, c: Rgb) {
        let _ = (kind, branch, c);
    }
    /// Adds a node's local terms, already weighted by its path, whose sum is `lc`.
    #[inline]
    fn local(&mut self, branch: Branch, weighted: &Terms, lc: Rgb) {
        let _ = (branch, weighted, lc);
    }
}

/// No breakdowns: the color alone.
#[derive(Default)]
struct ColorOnly;

impl Breakdown for ColorOnly {
    const ON: bool = false;
}

/// The color alone, and no first hit ([`Tracer::trace_color_into`]).
#[derive(Default)]
struct Bare;

impl Breakdown for Bare {
    const ON: bool = false;
    const FIRST: bool = false;
}

/// The six terms over the tree and at the first hit, and the background seen directly.
#[derive(Default)]
struct Breakdowns {
    terms: Terms,
    first_hit: Terms,
    background: Rgb,
}

impl Breakdown for Breakdowns {
    const ON: bool = true;

    #[inline]
    fn leaf(&mut self, kind: RayKind, branch: Branch, c: Rgb) {
        match kind {
            RayKind::Primary => self.background += c,
            RayKind::Reflection => self.terms.specular_reflection_surfaces += c,
            RayKind::Transmission | RayKind::Shadow => {
                self.terms.specular_transmission_surfaces += c;
            }
        }
        match branch {
            Branch::Root => {}
            Branch::Reflected => self.first_hit.specular_reflection_surfaces += c,
            Branch::Transmitted => self.first_hit.specular_transmission_surfaces += c,
        }
    }

    #[inline]
    fn local(&mut self, branch: Branch, weighted: &Terms, lc: Rgb) {
        self.terms.accumulate(weighted);
        match branch {
            Branch::Root => self.first_hit.accumulate(weighted),
            Branch::Reflected => self.first_hit.specular_reflection_surfaces += lc,
            Branch::Transmitted => self.first_hit.specular_transmission_surfaces += lc,
        }
    }
}

/// What a trace adds up, and the first problem it met. The counters are the caller's, added to
/// in place (one primary ray's trace adds to a pixel's or a row's sum without a copy);
/// `base` is what they counted before this trace, for the per-tree ray budget.
struct Acc<'c, B> {
    color: Rgb,
    breakdown: B,
    counters: &'c mut Counters,
    base: u64,
    first: Option<FirstHit>,
    error: Option<TraceError>,
}

impl<'c, B: Breakdown> Acc<'c, B> {
    #[inline]
    fn new(counters: &'c mut Counters) -> Self {
        Self {
            color: Rgb::BLACK,
            breakdown: B::default(),
            base: counters.rays(),
            counters,
            first: None,
            error: None,
        }
    }

    /// Keeps the first problem a scene's answer had.
    #[cold]
    #[inline(never)]
    fn fail(&mut self, problem: Problem, kind: RayKind, depth: u32) {
        if self.error.is_none() {
            self.error = Some(TraceError::InvalidHit {
                problem,
                kind,
                depth,
            });
        }
    }

    /// Adds radiance `c` brought back by a ray of `kind` that did not hit (escaped or cut).
    #[inline]
    fn add_leaf(&mut self, kind: RayKind, branch: Branch, c: Rgb) {
        self.color = self.color.add_nn(c);
        self.breakdown.leaf(kind, branch, c);
    }
}

/// What stays the same for every node of one primary ray's tree.
struct Ctx<'s, S: ?Sized> {
    scene: &'s S,
    /// The scene's ambient light, checked once per primary ray.
    ambient: Rgb,
    /// Whether a transmitted branch can split into bands at all: bands are on and some
    /// material of the scene is dispersive (decided once per primary ray).
    dispersive: bool,
}

/// The shading frame at a hit: normals facing the viewer and the two indices.
struct Frame {
    g: ShadingGeometry,
    /// The unit geometric normal on the viewer's side.
    ng: Vec3,
    /// Whether the ray enters the surface (hits its outside).
    entering: bool,
    p: Vec3,
    error: f32,
    /// The hit's material index (for what the table prepared about it).
    material: u32,
}

/// The two offset origins of a hit, each computed the first time a ray needs it and then
/// shared: the viewer's side (shadow rays toward lights there, the reflected ray) and the far
/// side (shadow rays toward lights seen through the surface, the transmitted ray).
struct Origins {
    offset: Offset,
    near: Option<Vec3>,
    far: Option<Vec3>,
}

impl Origins {
    #[inline]
    fn new(offset: Offset) -> Self {
        Self {
            offset,
            near: None,
            far: None,
        }
    }

    /// The origin of a ray leaving `f` on the viewer's side (`near`) or the far side.
    #[inline(always)]
    fn get(&mut self, f: &Frame, near: bool) -> Vec3 {
        let slot = if near { &mut self.near } else { &mut self.far };
        if let Some(o) = *slot {
            return o;
        }
        let o = self
            .offset
            .apply(f.p, if near { f.ng } else { -f.ng }, f.error);
        *slot = Some(o);
        o
    }
}

/// The ray-tree evaluator, generic over the shader (static dispatch).
///
/// Built once from validated [`Settings`]; `Sync`, so one tracer serves every thread. It
/// borrows the scene for each trace: the scene's material table and lights were validated when
/// they were built ([`Materials::new`](crate::Materials::new),
/// [`Lights::new`](crate::Lights::new)), so per hit only the hit itself is checked.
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
        Ok(Self {
            outside: Media::new(Level::new(settings.outside, None)),
            bands: Bands::new(settings.bands),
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
        let mut counters = Counters::default();
        let mut acc = Acc::<Breakdowns>::new(&mut counters);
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
        let (color, first) =
            self.run_color::<S, ColorOnly>(scene, origin, direction, &mut counters)?;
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
            .run_color::<S, Bare>(scene, origin, direction, counters)?
            .0)
    }

    /// The color-only traces' common part: the tree with no breakdowns (`B` says whether the
    /// first hit is kept) and no recorder, counting into `counters`.
    #[inline(always)]
    fn run_color<S: Scene + ?Sized, B: Breakdown>(
        &self,
        scene: &S,
        origin: Vec3,
        direction: Vec3,
        counters: &mut Counters,
    ) -> Result<(Rgb, Option<FirstHit>), TraceError> {
        let mut acc = Acc::<B>::new(counters);
        self.run(
            scene,
            origin,
            direction,
            &mut acc,
            &mut crate::record::NoRecord,
        )?;
        Ok((acc.color, acc.first))
    }

    #[inline]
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
        let ctx = Ctx {
            scene,
            ambient,
            dispersive: self.bands.is_some() && scene.materials().any_dispersive(),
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
        match acc.error.take() {
            Some(e) => Err(e),
            None => Ok(()),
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

    /// One node: the ray's closest hit, then the shading frame, direct light, and the reflected
    /// and transmitted children.
    fn trace_node<S: Scene + ?Sized, B: Breakdown, R: Recorder>(
        &self,
        ctx: &Ctx<'_, S>,
        node: &Node,
        acc: &mut Acc<B>,
        rec: &mut R,
    ) {
        let c = &mut *acc.counters;
        match node.kind {
            RayKind::Primary => c.primary += 1,
            RayKind::Reflection => c.reflection += 1,
            RayKind::Transmission | RayKind::Shadow => c.transmission += 1,
        }
        c.deepest = c.deepest.max(node.depth);
        let ray = &node.ray;
        let id = if R::ENABLED {
            rec.push(
                node.parent,
                TreeNode {
                    wavelength: node.wavelength,
                    ..TreeNode::new(
                        node.kind,
                        node.depth,
                        node.weight,
                        ray.origin,
                        ray.direction,
                    )
                },
            )
        } else {
            0
        };

        // The hit stays where the scene returned it (checked in place, not moved into a
        // tuple).
        let mut answer = ctx.scene.intersect(ray);
        let material = match &mut answer {
            None => None,
            Some(h) => match check_hit_in_place(h, ray, ctx.scene.materials()) {
                Ok(m) => Some(m),
                Err(p) => {
                    acc.fail(p, node.kind, node.depth);
                    None
                }
            },
        };
        let (Some(hit), Some(material)) = (&answer, material) else {
            let b = self.background(ctx, ray.direction, node, acc);
            let l = if node.clear() {
                b
            } else {
                b.filtered(node.segment_attenuation(f32::INFINITY))
            };
            acc.add_leaf(node.kind, node.branch, node.weight.mul_nn(l));
            if R::ENABLED {
                rec.update(id, |n| {
                    n.outcome = Outcome::Miss;
                    n.returned = l;
                });
            }
            return;
        };
        acc.counters.nodes += 1;
        if B::FIRST && node.kind == RayKind::Primary {
            acc.first = Some(FirstHit {
                t: hit.t,
                point: hit.point,
                normal: hit.shading_normal,
                material: hit.material,
            });
        }

        // Attenuation along the segment that ends here.
        let w = if node.clear() {
            node.weight
        } else {
            node.weight.filtered(node.segment_attenuation(hit.t))
        };

        // The material at this point: the table's, or (with a per-hit diffuse color) a copy on
        // the stack with its Fdr replaced.
        let mut overridden;
        let m = match hit.diffuse {
            None => material,
            Some(fdr) => {
                // One block copy and a store (a struct update copies field by field).
                overridden = *material;
                overridden.fdr = fdr;
                &overridden
            }
        };
        let f = self.frame(hit, m, node);
        let mut origins = Origins::new(self.settings.offset);
        let mut local = Terms::default();
        let lc = self.direct_light(ctx, m, &f, node, w, &mut origins, &mut local, acc);
        let lcw = lc.mul_nn(w);
        acc.color = acc.color.add_nn(lcw);
        if B::ON {
            acc.breakdown.local(node.branch, &local.scaled(w), lcw);
        }
        if R::ENABLED {
            rec.update(id, |t| {
                t.outcome = Outcome::Hit;
                t.point = Some(f.p);
                t.distance = hit.t;
                t.weight = w;
                t.local = local;
            });
        }
        self.children(ctx, m, &f, node, w, &mut origins, id, acc, rec);
    }

    /// The shading frame: normals on the viewer's side (a shading normal facing away from the
    /// viewer is bent toward it), and the indices on the viewer's and the far side.
    #[inline]
    fn frame(&self, hit: &Hit, m: &Material, node: &Node) -> Frame {
        let v = -node.ray.direction;
        let entering = hit.geometric_normal.dot(node.ray.direction) < 0.0;
        let ng = if entering {
            hit.geometric_normal
        } else {
            -hit.geometric_normal
        };
        let mut n = if entering {
            hit.shading_normal
        } else {
            -hit.shading_normal
        };
        if !(n.dot(v) > 0.0) {
            // An interpolated normal facing away from the viewer (near a mesh's silhouette):
            // bend it toward the viewer just past the horizon, continuous with the normals
            // that face the viewer, rather than black facets or a jump to the flat normal.
            n = keep_on_viewer_side(n, v).unwrap_or(ng);
        }
        let (eta_v, eta_t) = indices(m, entering, node.media, node.wavelength);
        Frame {
            g: ShadingGeometry { n, v, eta_v, eta_t },
            ng,
            entering,
            p: hit.point,
            error: hit.error,
            material: hit.material,
        }
    }

    /// The local color: ambient, and one shadow ray per light that could contribute. The six
    /// terms go to `terms` as well when the trace keeps them (`B::ON`); the color is summed the
    /// same way either way, so both traces return it bit for bit.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn direct_light<S: Scene + ?Sized, B: Breakdown>(
        &self,
        ctx: &Ctx<'_, S>,
        m: &Material,
        f: &Frame,
        node: &Node,
        w: Rgb,
        origins: &mut Origins,
        terms: &mut Terms,
        acc: &mut Acc<B>,
    ) -> Rgb {
        let g = &f.g;
        let ambient = self.shader.ambient(m, g, ctx.ambient);
        let mut color = ambient;
        if B::ON {
            terms.ambient = ambient;
        }
        let lit_front = m.diffuse() || m.reflects();
        let lit_back = m.transmits();
        if !(lit_front || lit_back) {
            return color;
        }
        // Whether the light ε cuts lights ([`Settings::light_epsilon`] above 0), read once.
        let cut = self.settings.light_epsilon > 0.0;
        if self.shader.diffuse_only(m) {
            // Lights on the viewer's side only, each with the diffuse term alone: a loop with
            // no highlight code in it (and so nothing but the shadow query called from it).
            for light in ctx.scene.lights().as_slice() {
                let Some(s) = light.sample(f.p) else { continue };
                if !(g.n.dot(s.l) > 0.0) {
                    continue;
                }
                let c = self.shader.diffuse_light_color(m, g, &s);
                if c.is_black() || (cut && self.light_below_epsilon(w, c, &s, acc)) {
                    continue;
                }
                let Some(vis) = self.shadow(ctx, f, node, origins, &s, acc) else {
                    continue;
                };
                color = color.add_nn(c.filtered(vis));
                if B::ON {
                    terms.diffuse_lights += c.filtered(vis);
                }
            }
            return color;
        }
        // The floor below which the shader may cut a light unshaded: a light's weight is at
        // most max(w) · max_c(c) / max_c(I), so a color below the light ε over max(w) is below
        // the light ε ([`Shader::light_color_above`]). 0 (no such cut) with the cut off.
        let floor = if cut {
            self.settings.light_epsilon / w.max_channel()
        } else {
            0.0
        };
        for light in ctx.scene.lights().as_slice() {
            // The material's fields are read where the loop needs them: without this opaque
            // copy of the reference the compiler loads some forty of them before the loop and
            // spills them to the stack (114 instructions per node on the default scene's
            // mirrors, for three lights). A performance hint only: `m` is the same reference.
            let m = std::hint::black_box(m);
            let Some(s) = light.sample(f.p) else { continue };
            let nl = g.n.dot(s.l);
            if !((nl > 0.0 && lit_front) || (nl < 0.0 && lit_back)) {
                continue;
            }
            // Shade unshadowed first: a light whose terms are all zero here (outside the
            // transmitted lobe's cone, a highlight that underflows, a black light) needs no
            // shadow ray. Light terms are linear in the intensity (the Shader contract), so the
            // transmittance scales them afterwards.
            // Through a dispersive interface, the transmitted highlight is the bands' sum, each
            // with its own indices (both traces take this path, so they agree bit for bit).
            let spectral = nl < 0.0 && Self::splits(ctx, m, f, node);
            // The full trace asks the shader too, so that both traces cut the same lights and
            // count the same (not through a split, whose bands have their own indices).
            if B::ON && cut && !spectral && self.shader.light_color_above(m, g, &s, floor).is_none()
            {
                self.light_cut_unshaded(acc);
                continue;
            }
            let lt = if B::ON || spectral {
                let mut lt = self.shader.light_terms(m, g, &s);
                if spectral {
                    lt.specular_transmission = self.band_highlight(m, f, node, &s);
                }
                lt
            } else {
                LightTerms::default()
            };
            let sum = if B::ON || spectral {
                (lt.specular_reflection + lt.specular_transmission) + lt.diffuse
            } else if !cut {
                self.shader.light_color(m, g, &s)
            } else if let Some(c) = self.shader.light_color_above(m, g, &s, floor) {
                c
            } else {
                self.light_cut_unshaded(acc);
                continue;
            };
            if sum.is_black() || (cut && self.light_below_epsilon(w, sum, &s, acc)) {
                continue;
            }
            let Some(vis) = self.shadow(ctx, f, node, origins, &s, acc) else {
                continue;
            };
            color = color.add_nn(sum.filtered(vis));
            if B::ON {
                terms.specular_reflection_lights += lt.specular_reflection.filtered(vis);
                terms.specular_transmission_lights += lt.specular_transmission.filtered(vis);
                terms.diffuse_lights += lt.diffuse.filtered(vis);
            }
        }
        color
    }

    /// Whether the light of sample `s`, whose unshadowed color at this hit is `c` (not black)
    /// and the hit's path weight `w`, is below the light ε ([`Settings::light_epsilon`]): its
    /// weight max_c(w·c) / max_c(I) is, and it is counted as a cut branch.
    #[inline(always)]
    fn light_below_epsilon<B: Breakdown>(
        &self,
        w: Rgb,
        c: Rgb,
        s: &LightSample,
        acc: &mut Acc<B>,
    ) -> bool {
        // Every operand is non-negative and not NaN, so the largest channel needs no NaN
        // handling: one `maxss` each. w·c may round up to +∞ (not below anything), and so may
        // an intensity with inverse-square falloff very near its light: then the weight is
        // ∞/∞ = NaN, not below anything either, and the light keeps its shadow ray.
        let max = |a: f32, b: f32| if a > b { a } else { b };
        let wc = max(max(w.r * c.r, w.g * c.g), w.b * c.b);
        let i = max(max(s.intensity.r, s.intensity.g), s.intensity.b);
        // I is not black where c is not (the shader's colors are linear in I), so the weight
        // wc / I is finite or +∞ (then not below ε).
        let weight = wc / i;
        if weight < self.settings.light_epsilon {
            acc.counters.cut_by_epsilon += 1;
            acc.counters.cut_weight += f64::from(weight);
            return true;
        }
        false
    }

    /// Counts a light the shader cut unshaded ([`Shader::light_color_above`]) as cut by the
    /// light ε, with the light ε as its weight: its weight is below that, by the shader's
    /// promise, so the bound on what cutting loses still holds.
    #[cold]
    fn light_cut_unshaded<B: Breakdown>(&self, acc: &mut Acc<B>) {
        acc.counters.cut_by_epsilon += 1;
        acc.counters.cut_weight += f64::from(self.settings.light_epsilon);
    }

    /// The transmittance toward the light of sample `s` from the hit of frame `f`, or `None`
    /// when nothing gets through (an opaque occluder) or the query failed (the failure kept in
    /// `acc`): the shadow ray leaves from the offset origin on the light's side and stops just
    /// short of a point light.
    #[inline(always)]
    fn shadow<S: Scene + ?Sized, B: Breakdown>(
        &self,
        ctx: &Ctx<'_, S>,
        f: &Frame,
        node: &Node,
        origins: &mut Origins,
        s: &LightSample,
        acc: &mut Acc<B>,
    ) -> Option<Rgb> {
        let near = f.ng.dot(s.l) >= 0.0;
        let origin = origins.get(f, near);
        let t_max = if s.distance.is_finite() {
            (s.distance - (origin - f.p).dot(s.l)) * (1.0 - SHADOW_EPSILON)
        } else {
            f32::INFINITY
        };
        // A light closer to the surface than the offset origin (a large fixed offset, a light
        // on the surface) has nothing in between that the offset does not skip: it is visible,
        // with no query (and no ray with a negative t_max reaches the host).
        if !(t_max > 0.0) {
            return Some(Rgb::WHITE);
        }
        acc.counters.shadow += 1;
        let shadow = Ray::shadow(origin, s.l, t_max, node.depth);
        match ctx
            .scene
            .occlusion(&shadow, self.settings.offset)
            .and_then(check_transmittance)
        {
            Ok(vis) if vis.is_black() => None,
            Ok(vis) => Some(vis),
            Err(p) => {
                acc.fail(p, RayKind::Shadow, node.depth);
                None
            }
        }
    }

    /// The reflected child (mirrored about the shading normal, or the geometric one when that
    /// would send it below the surface) and the transmitted child (refracted, with the media
    /// list updated), each traced unless its weight is zero.
    #[allow(clippy::too_many_arguments)]
    fn children<S: Scene + ?Sized, B: Breakdown, R: Recorder>(
        &self,
        ctx: &Ctx<'_, S>,
        m: &Material,
        f: &Frame,
        node: &Node,
        w: Rgb,
        origins: &mut Origins,
        id: usize,
        acc: &mut Acc<B>,
        rec: &mut R,
    ) {
        let reflects = m.reflects();
        let transmits = m.transmits();
        if !(reflects || transmits) {
            return;
        }
        let g = &f.g;
        let (v, n, ng) = (g.v, g.n, f.ng);
        let depth = node.depth + 1;
        let child_branch = |b: Branch| {
            if node.branch == Branch::Root {
                b
            } else {
                node.branch
            }
        };
        let splits = transmits && Self::splits(ctx, m, f, node);
        // At a split the reflected ray carries each band's reflectance (a band's share under
        // total internal reflection included) weighted by the band, so the split neither makes
        // nor loses energy where the bands and the RGB index disagree about TIR; the RGB
        // weights are then not needed.
        let weights = if splits {
            RayWeights {
                reflection: self.band_reflection(m, f, node),
                ..RayWeights::default()
            }
        } else {
            self.shader.ray_weights(m, g)
        };
        let wr = weights.reflection;
        if !wr.is_black() {
            let mut r = reflect(v, n);
            if !(r.dot(ng) > 0.0) {
                // A shading normal sent R below the surface: mirror about the geometric one.
                r = reflect(v, ng);
            }
            let child = Node {
                ray: Ray::child(origins.get(f, true), r, RayKind::Reflection, depth),
                kind: RayKind::Reflection,
                depth,
                weight: w.mul_nn(wr),
                extra: if f.entering && !m.tr.is_none() {
                    Some(m.tr)
                } else {
                    None
                },
                media: node.media,
                branch: child_branch(Branch::Reflected),
                parent: Some(id),
                wavelength: node.wavelength,
            };
            self.spawn(ctx, &child, acc, rec);
        }
        if splits {
            let b = child_branch(Branch::Transmitted);
            self.split(ctx, m, f, node, w, origins, (id, b), acc, rec);
            return;
        }
        let wt = weights.transmission;
        if !wt.is_black()
            && let Some(t) = below_surface(weights.refracted, g, ng)
        {
            let entered;
            let media = if f.entering {
                entered = node
                    .media
                    .pushed(inside(m, ctx.scene.materials(), f.material));
                &entered
            } else {
                node.media.popped()
            };
            let child = Node {
                ray: Ray::child(origins.get(f, false), t, RayKind::Transmission, depth),
                kind: RayKind::Transmission,
                depth,
                weight: w.mul_nn(wt),
                extra: None,
                media,
                branch: child_branch(Branch::Transmitted),
                parent: Some(id),
                wavelength: node.wavelength,
            };
            self.spawn(ctx, &child, acc, rec);
        }
    }

    /// Whether the transmitted branch splits into wavelength bands at this hit: an RGB ray at
    /// an interface whose far side is dispersive, with bands on (`ctx.dispersive`: bands on and
    /// a dispersive material in the scene, so a scene without one stops at the first test).
    #[inline]
    fn splits<S: Scene + ?Sized>(ctx: &Ctx<'_, S>, m: &Material, f: &Frame, node: &Node) -> bool {
        ctx.dispersive
            && node.wavelength.is_none()
            && (m.dispersion.is_dispersive()
                || (!f.entering && node.media.below_top_level().dispersion.is_some()))
    }

    /// The shading geometry of one band at a split: `f`'s, with the indices at `wavelength`.
    #[inline]
    fn band_geometry(m: &Material, f: &Frame, node: &Node, wavelength: f32) -> ShadingGeometry {
        let (eta_v, eta_t) = indices(m, f.entering, node.media, Some(wavelength));
        ShadingGeometry {
            eta_v,
            eta_t,
            ..f.g
        }
    }

    /// The reflected weight at a split: each band's, with its indices, weighted by the band's
    /// color and summed.
    #[cold]
    #[inline(never)]
    fn band_reflection(&self, m: &Material, f: &Frame, node: &Node) -> Rgb {
        let mut sum = Rgb::BLACK;
        for band in self.bands.iter().flat_map(|b| b.as_slice()) {
            let g = Self::band_geometry(m, f, node, band.wavelength);
            sum += self.shader.ray_weights(m, &g).reflection * band.weight;
        }
        sum
    }

    /// The transmitted highlight of light `s` at a split: each band's, with its indices,
    /// weighted by the band's color and summed.
    #[cold]
    #[inline(never)]
    fn band_highlight(
        &self,
        m: &Material,
        f: &Frame,
        node: &Node,
        s: &crate::light::LightSample,
    ) -> Rgb {
        let mut sum = Rgb::BLACK;
        for band in self.bands.iter().flat_map(|b| b.as_slice()) {
            let g = Self::band_geometry(m, f, node, band.wavelength);
            sum += self.shader.light_terms(m, &g, s).specular_transmission * band.weight;
        }
        sum
    }

    /// The transmitted branch at a dispersive interface: one child per band, refracted with
    /// the band's indices (none for a band under total internal reflection), weighted by its
    /// transmission there and by the band's color, carrying the band's wavelength. `at` is the
    /// parent's record id and the children's branch.
    #[allow(clippy::too_many_arguments)]
    #[cold]
    #[inline(never)]
    fn split<S: Scene + ?Sized, B: Breakdown, R: Recorder>(
        &self,
        ctx: &Ctx<'_, S>,
        m: &Material,
        f: &Frame,
        node: &Node,
        w: Rgb,
        origins: &mut Origins,
        at: (usize, Branch),
        acc: &mut Acc<B>,
        rec: &mut R,
    ) {
        let Some(bands) = &self.bands else { return };
        acc.counters.splits += 1;
        let entered;
        let media = if f.entering {
            entered = node
                .media
                .pushed(inside(m, ctx.scene.materials(), f.material));
            &entered
        } else {
            node.media.popped()
        };
        let depth = node.depth + 1;
        for band in bands.as_slice() {
            let g = Self::band_geometry(m, f, node, band.wavelength);
            let weights = self.shader.ray_weights(m, &g);
            let wt = weights.transmission * band.weight;
            if wt.is_black() {
                continue;
            }
            let Some(t) = below_surface(weights.refracted, &g, f.ng) else {
                continue;
            };
            let child = Node {
                ray: Ray::child(origins.get(f, false), t, RayKind::Transmission, depth),
                kind: RayKind::Transmission,
                depth,
                weight: w.mul_nn(wt),
                extra: None,
                media,
                branch: at.1,
                parent: Some(at.0),
                wavelength: Some(band.wavelength),
            };
            self.spawn(ctx, &child, acc, rec);
        }
    }

    /// Traces `child` unless the depth limit or ε cuts it.
    fn spawn<S: Scene + ?Sized, B: Breakdown, R: Recorder>(
        &self,
        ctx: &Ctx<'_, S>,
        child: &Node,
        acc: &mut Acc<B>,
        rec: &mut R,
    ) {
        let wmax = child.weight.max_channel();
        if !(wmax > 0.0) {
            return;
        }
        let outcome = if child.depth > self.settings.max_depth {
            acc.counters.cut_by_depth += 1;
            Outcome::CutByDepth
        } else if wmax < self.settings.epsilon {
            acc.counters.cut_by_epsilon += 1;
            Outcome::CutByEpsilon
        } else if self.settings.ray_budget != 0
            && acc.counters.rays() - acc.base >= u64::from(self.settings.ray_budget)
        {
            acc.counters.cut_by_budget += 1;
            Outcome::CutByBudget
        } else {
            self.trace_node(ctx, child, acc, rec);
            return;
        };
        acc.counters.cut_weight += f64::from(wmax);
        let b = self.bottom(ctx, child, acc);
        acc.add_leaf(child.kind, child.branch, child.weight.mul_nn(b));
        if R::ENABLED {
            let mut t = TreeNode::new(
                child.kind,
                child.depth,
                child.weight,
                child.ray.origin,
                child.ray.direction,
            );
            t.outcome = outcome;
            t.returned = b;
            t.wavelength = child.wavelength;
            rec.push(child.parent, t);
        }
    }
}

/// One ray of the tree, with what it inherits from its path.
struct Node<'m> {
    ray: Ray,
    kind: RayKind,
    depth: u32,
    weight: Rgb,
    /// The parent material's Tr for a reflected segment off its outside (`None` when it is the
    /// identity).
    extra: Option<Attenuation>,
    media: &'m Media<'m>,
    branch: Branch,
    parent: Option<usize>,
    /// The band's centroid wavelength (nm) below a dispersive split; `None` in RGB.
    wavelength: Option<f32>,
}

/// The transmitted direction `t` (refracted about the shading normal of `g`), or, when a
/// shading normal refracted the ray back out on the viewer's side of the geometric surface
/// (normal `ng`), where it would start below its own offset origin, the ray refracted about
/// the geometric normal instead (`None` if that is total internal reflection).
#[inline]
fn below_surface(t: Option<Vec3>, g: &ShadingGeometry, ng: Vec3) -> Option<Vec3> {
    let t = t?;
    if t.dot(ng) < 0.0 {
        Some(t)
    } else {
        refract(g.v, ng, g.eta_v, g.eta_t)
    }
}

/// The medium inside `m`, material `id` of `materials`, as a ray entering it pushes it (ln Tt
/// from the table).
#[inline]
fn inside<'m>(m: &'m Material, materials: &Materials, id: u32) -> Level<'m> {
    Level::with_log(
        Medium {
            ior: m.ior,
            attenuation: m.tt,
        },
        m.dispersion.is_dispersive().then_some(&m.dispersion),
        materials
            .log_tt(id)
            .unwrap_or_else(|| crate::scene::log_attenuation(m.tt)),
    )
}

/// The indices on the viewer's and the far side of a hit on `m` (`entering` it or leaving it)
/// inside `media`, at `wavelength` (nm; `None`: the RGB indices).
#[inline]
fn indices(m: &Material, entering: bool, media: &Media, wavelength: Option<f32>) -> (f32, f32) {
    match wavelength {
        None if entering => (media.top().ior, m.ior),
        None => (m.ior, media.below_top().ior),
        l if entering => (media.top.ior_at(l), m.ior_at(l)),
        l => (m.ior_at(l), media.below_top_level().ior_at(l)),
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

impl Node<'_> {
    /// Whether this ray's segment attenuates nothing at any distance (a clear medium and no
    /// parent's Tr): then the tracer skips [`Node::segment_attenuation`] altogether.
    #[inline]
    fn clear(&self) -> bool {
        self.media.top.clear && self.extra.is_none()
    }

    /// The attenuation of this ray's segment over distance `d`: the medium it travels through,
    /// and the parent's Tr for a reflection off its outside.
    #[inline]
    fn segment_attenuation(&self, d: f32) -> Rgb {
        let top = &self.media.top;
        let a = if top.clear {
            Rgb::WHITE
        } else {
            top.attenuation(d)
        };
        match &self.extra {
            Some(extra) => a.filtered(extra.eval(d)),
            None => a,
        }
    }
}
