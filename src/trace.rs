//! The ray-tree evaluator: Whitted's (1980) tree with Hall's shading at every node.
//!
//! A host implements [`Scene`] over its own geometry (a BVH, Embree, anything): closest-hit
//! queries and occlusion queries for shadow rays. [`Tracer`] evaluates the tree of one ray:
//! at each hit a shadow ray per light, the reflected ray and the transmitted ray, each weighted
//! by its coefficient and Fresnel factor and attenuated over its length; it stops at a maximum
//! depth or when a branch's weight falls below ε. The shading step is the [`Shader`] trait:
//! [`HallShader`] is the default, [`PhongShader`] the lecture's assignment equation.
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
//! reports that sum, and each term of it is below ε. When every material conserves energy
//! (kdr + ksr ≤ 1, kst ≤ 1, colors ≤ 1, reflected plus transmitted weight ≤ 1), one node adds at
//! most L_local = Σj Ilj + Ia (largest channels) and passes on at most what its children return,
//! so over at most `max_depth + 1` levels ending in the background,
//! L_max ≤ (max_depth + 1) · L_local + max background. `tests/trace.rs` checks this bound pixel by
//! pixel.
//!
//! **Media.** The tracer keeps a small stack of the media a ray is inside (the outside medium at
//! the bottom, air by default). A ray entering a transmissive surface pushes the material's
//! inside (its index and its Tt attenuation); leaving it pops. So a ray leaving a medium sees the
//! indices swapped, and nested dielectrics (a glass in water) see the right pair, at any
//! nesting the depth cap allows ([`MEDIUM_STACK_DEPTH`]).
//!
//! **Attenuation.** Each segment is attenuated by the medium it travels through over its length
//! (the material's Tt inside it, the outside medium's attenuation outside); a reflected segment
//! leaving a surface on its outside is also attenuated by that material's Tr.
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
use crate::light::{Light, LightSample};
use crate::material::Material;
use crate::offset::Offset;
use crate::optics::{ior, reflect, refract};
use crate::record::{Outcome, Recorder, TreeNode};
use crate::shading::{self, LightTerms, PowerMethod, ShadingGeometry, Terms};
use glam::Vec3;

/// No setting of [`Settings::max_depth`] can exceed this.
pub const MAX_DEPTH_CAP: u32 = 32;

/// The most media a ray can be inside at once, the outside medium included: one per level of
/// the tree below the cap. The tracer tracks all of them (none is ever dropped).
pub const MEDIUM_STACK_DEPTH: usize = MAX_DEPTH_CAP as usize + 1;

/// Shadow rays to a point light stop this fraction short of it, so a light placed on a surface
/// is not shadowed by that surface.
pub const SHADOW_EPSILON: f32 = 1e-4;

/// A ray: `origin + t·direction` for `t` in (0, `t_max`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Where the ray starts, in scene units.
    pub origin: Vec3,
    /// Unit direction of travel.
    pub direction: Vec3,
    /// The largest distance of interest: infinity for closest-hit queries, the distance to the
    /// light for shadow rays.
    pub t_max: f32,
}

impl Ray {
    /// Returns a ray with unbounded `t_max`.
    #[inline]
    #[must_use]
    pub fn new(origin: Vec3, direction: Vec3) -> Self {
        Self {
            origin,
            direction,
            t_max: f32::INFINITY,
        }
    }

    /// Returns the point at distance `t`.
    #[inline]
    #[must_use]
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + t * self.direction
    }
}

/// What a closest-hit query reports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Distance along the ray, in (0, `t_max`).
    pub t: f32,
    /// The hit point. Computed from the surface where possible (not only `o + t·d`): the robust
    /// ray offset assumes it is accurate to a few ulps.
    pub point: Vec3,
    /// Unit geometric normal, pointing to the surface's outside (never flipped toward the ray).
    pub geometric_normal: Vec3,
    /// Unit shading normal (interpolated on meshes), also outward. Equal to the geometric
    /// normal on analytic shapes.
    pub shading_normal: Vec3,
    /// The material at this point (its colors may vary per hit: a checkerboard, a texture).
    pub material: Material,
    /// A bound on the absolute error of each component of `point`, in scene units; 0 when the
    /// host does not know one. [`Offset::Robust`] offsets secondary rays by it when it is
    /// positive (scale invariant at every scale) and by Wächter & Binder's ulp offset otherwise.
    pub error: f32,
}

/// The host's geometry, lights and environment.
///
/// Implementations must be consistent: `intersect` returns the closest hit with `t` in
/// (0, `ray.t_max`), and `occlusion` the transmittance along the same interval.
pub trait Scene {
    /// Returns the closest hit along `ray` with `0 < t < ray.t_max`, or `None`.
    fn intersect(&self, ray: &Ray) -> Option<Hit>;

    /// Returns the transmittance of a shadow ray along `ray` (from `0` to `ray.t_max`): white
    /// when nothing is in the way, black as soon as an opaque surface is hit (the query should
    /// end there: use an any-hit query where the host has one), and the product of the filters
    /// of transmissive occluders otherwise.
    ///
    /// Shadow rays are **not refracted**: a glass sphere casts a shadow filtered by its
    /// transmission color and interior attenuation, without caustics. The default
    /// ([`occlusion_by_closest_hit`]) walks the ray with repeated closest-hit queries.
    fn occlusion(&self, ray: &Ray, offset: Offset) -> Rgb {
        occlusion_by_closest_hit(self, ray, offset)
    }

    /// Returns the lights.
    fn lights(&self) -> &[Light];

    /// Returns the ambient light Ia.
    fn ambient(&self) -> Rgb {
        Rgb::BLACK
    }

    /// Returns the radiance of a ray that leaves the scene in unit direction `direction`.
    fn background(&self, direction: Vec3) -> Rgb {
        let _ = direction;
        Rgb::BLACK
    }
}

/// At most this many transmissive occluders are crossed by one shadow ray before it is taken
/// as blocked, so a scene whose `intersect` keeps returning hits cannot hang a shadow query.
pub const MAX_OCCLUDERS: u32 = 64;

/// Returns the filter a transmissive occluder applies to a shadow ray crossing its surface at
/// incidence cosine `cos_i`: kst·Fst (black for an opaque material).
///
/// The indices are taken as vacuum outside and the material's inside, since a shadow ray does
/// not track media.
#[inline]
#[must_use]
pub fn shadow_filter(m: &Material, cos_i: f32, entering: bool) -> Rgb {
    if !m.transmits() {
        return Rgb::BLACK;
    }
    let (a, b) = if entering {
        (ior::VACUUM, m.ior)
    } else {
        (m.ior, ior::VACUUM)
    };
    m.fst.transmittance(cos_i, a, b) * m.kst
}

/// The default occlusion query: walks `ray` with closest-hit queries, ending at the first opaque
/// hit, multiplying the [`shadow_filter`] of each transmissive crossing and the interior
/// attenuation Tt between entering and leaving a surface. After [`MAX_OCCLUDERS`] crossings the
/// ray counts as blocked.
pub fn occlusion_by_closest_hit<S: Scene + ?Sized>(scene: &S, ray: &Ray, offset: Offset) -> Rgb {
    let mut transmittance = Rgb::WHITE;
    let mut r = *ray;
    let mut travelled = 0.0f32;
    let mut entered_at: Option<f32> = None;
    for _ in 0..MAX_OCCLUDERS {
        let Some(hit) = scene.intersect(&r) else {
            return transmittance;
        };
        let m = &hit.material;
        if !m.transmits() || !hit.t.is_finite() {
            return Rgb::BLACK;
        }
        let cos = hit.geometric_normal.dot(r.direction);
        let entering = cos < 0.0;
        transmittance *= shadow_filter(m, cos, entering);
        let here = travelled + hit.t;
        if entering {
            entered_at = Some(here);
        } else if !m.tt.is_none() {
            let inside = here - entered_at.unwrap_or(travelled);
            transmittance *= m.tt.eval(inside);
        }
        if transmittance.max_channel() <= 0.0 {
            return Rgb::BLACK;
        }
        let side = if entering {
            -hit.geometric_normal
        } else {
            hit.geometric_normal
        };
        let origin = offset.apply(hit.point, side, hit.error);
        let used = (origin - r.origin).dot(r.direction);
        travelled += used;
        r = Ray {
            origin,
            direction: r.direction,
            t_max: r.t_max - used,
        };
        if !(r.t_max > 0.0) {
            return transmittance;
        }
    }
    Rgb::BLACK
}

/// The shading step of the tree, pluggable. Every method takes the geometry with N facing the
/// viewer ([`ShadingGeometry`]); a shader must return finite, non-negative colors for finite
/// input.
pub trait Shader: Sync {
    /// Returns one light's direct terms for `light.intensity`. They must scale linearly with
    /// the intensity, channel by channel: the tracer shades with the unshadowed intensity, casts
    /// the shadow ray only when some term is non-zero, and multiplies the terms by the shadow
    /// transmittance.
    fn light_terms(&self, m: &Material, g: &ShadingGeometry, light: &LightSample) -> LightTerms;
    /// Returns the ambient term for ambient light `ia`.
    fn ambient(&self, m: &Material, g: &ShadingGeometry, ia: Rgb) -> Rgb;
    /// Returns the weight of the reflected ray (black: no reflected ray is traced).
    fn reflection_weight(&self, m: &Material, g: &ShadingGeometry) -> Rgb;
    /// Returns the weight of the transmitted ray (black: no transmitted ray is traced).
    fn transmission_weight(&self, m: &Material, g: &ShadingGeometry) -> Rgb;
    /// Returns both weights and the refracted direction about `g.n`, as the tracer uses them.
    /// The default calls the two methods above and [`refract`]; a shader may compute them
    /// together (the Hall shader refracts once and shares its Fresnel evaluation).
    #[inline]
    fn ray_weights(&self, m: &Material, g: &ShadingGeometry) -> shading::RayWeights {
        let transmission = self.transmission_weight(m, g);
        shading::RayWeights {
            reflection: self.reflection_weight(m, g),
            transmission,
            refracted: if transmission.is_black() {
                None
            } else {
                refract(g.v, g.n, g.eta_v, g.eta_t)
            },
        }
    }
}

/// The Hall & Greenberg shader: the crate's [`shading`] functions, as the material chooses its
/// Fresnel factors and lobes, with the highlight exponent taken by `power`.
///
/// `HallShader::default()` (also [`HallShader::POWF`]) is what [`Tracer::new`] uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct HallShader {
    /// How (N·H)^n and (−N·H')^n' are computed: an approximation of the one model, chosen per
    /// tracer rather than per material. [`PowerMethod::Powf`] by default.
    pub power: PowerMethod,
}

impl HallShader {
    /// The default shader: exponents by `powf`.
    pub const POWF: Self = Self {
        power: PowerMethod::Powf,
    };

    /// Returns the shader with the given power method.
    #[must_use]
    pub const fn with_power(power: PowerMethod) -> Self {
        Self { power }
    }
}

impl Shader for HallShader {
    #[inline]
    fn light_terms(&self, m: &Material, g: &ShadingGeometry, light: &LightSample) -> LightTerms {
        shading::light_terms_with(m, g, light, self.power)
    }
    #[inline]
    fn ambient(&self, m: &Material, _g: &ShadingGeometry, ia: Rgb) -> Rgb {
        shading::ambient(m, ia)
    }
    #[inline]
    fn reflection_weight(&self, m: &Material, g: &ShadingGeometry) -> Rgb {
        shading::reflection_weight(m, g)
    }
    #[inline]
    fn transmission_weight(&self, m: &Material, g: &ShadingGeometry) -> Rgb {
        shading::transmission_weight(m, g)
    }
    #[inline]
    fn ray_weights(&self, m: &Material, g: &ShadingGeometry) -> shading::RayWeights {
        shading::ray_weights(m, g)
    }
}

/// The lecture's assignment equation (Phong highlights in Whitted's tree):
/// I = ks Σ IL Cs cos^n φ + kd Σ IL Cd cos θ + ks Ir Cs + kt It Ct + kd Ia Cd.
///
/// Cs and Ct are the material's Fsr and Fst taken at normal incidence (so a constant Fresnel is
/// its color, a dielectric its F0 and 1 − F0): no angle dependence. The lobe is always Phong's
/// (R·V)^n, the transmitted highlight the Phong-like (T·L)^n'. Under total internal reflection
/// the transmitted share joins the reflected ray, as in the Hall shader.
#[derive(Clone, Copy, Debug, Default)]
pub struct PhongShader;

impl PhongShader {
    fn cs(m: &Material, g: &ShadingGeometry) -> Rgb {
        m.fsr.reflectance(1.0, g.eta_v, g.eta_t)
    }
    fn ct(m: &Material, g: &ShadingGeometry) -> Rgb {
        m.fst.transmittance(1.0, g.eta_v, g.eta_t)
    }
}

impl Shader for PhongShader {
    fn light_terms(&self, m: &Material, g: &ShadingGeometry, light: &LightSample) -> LightTerms {
        let mut out = LightTerms::default();
        let nl = g.n.dot(light.l);
        if nl > 0.0 {
            if m.diffuse() {
                out.diffuse = light.intensity * m.fdr * (m.kdr * nl.min(1.0));
            }
            if m.reflects() {
                let lobe = shading::specular_power(reflect(light.l, g.n).dot(g.v), m.n);
                out.specular_reflection = light.intensity * Self::cs(m, g) * (m.ksr * lobe);
            }
        } else if nl < 0.0
            && m.transmits()
            && let Some(t) = refract(g.v, g.n, g.eta_v, g.eta_t)
        {
            let lobe = shading::specular_power(t.dot(light.l), m.n_t);
            out.specular_transmission = light.intensity * Self::ct(m, g) * (m.kst * lobe);
        }
        out
    }
    fn ambient(&self, m: &Material, _g: &ShadingGeometry, ia: Rgb) -> Rgb {
        shading::ambient(m, ia)
    }
    fn reflection_weight(&self, m: &Material, g: &ShadingGeometry) -> Rgb {
        let mut w = if m.reflects() {
            Self::cs(m, g) * m.ksr
        } else {
            Rgb::BLACK
        };
        if m.transmits() && refract(g.v, g.n, g.eta_v, g.eta_t).is_none() {
            w += Self::ct(m, g) * m.kst;
        }
        w
    }
    fn transmission_weight(&self, m: &Material, g: &ShadingGeometry) -> Rgb {
        if !m.transmits() || refract(g.v, g.n, g.eta_v, g.eta_t).is_none() {
            return Rgb::BLACK;
        }
        Self::ct(m, g) * m.kst
    }
}

/// A medium a ray can be inside: its index and the attenuation of segments through it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Medium {
    /// Refractive index.
    pub ior: f32,
    /// Attenuation over distance inside it.
    pub attenuation: Attenuation,
}

impl Medium {
    /// Air (index 1.00029), clear.
    pub const AIR: Self = Self {
        ior: ior::AIR,
        attenuation: Attenuation::None,
    };
    /// Vacuum (index 1), clear.
    pub const VACUUM: Self = Self {
        ior: ior::VACUUM,
        attenuation: Attenuation::None,
    };
}

/// What a branch cut off by the depth limit or by ε returns in place of its subtree.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Bottom {
    /// Nothing: the cut subtree contributes black (Whitted's choice; biased dark).
    #[default]
    Black,
    /// The scene's background in the branch's direction, as if the ray escaped.
    Background,
    /// The scene's ambient light Ia: the model's own estimate of light arriving from anywhere.
    Ambient,
}

/// The tracer's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// The deepest level traced; the primary ray is level 0 (so 0 traces no secondary ray).
    /// Clamped to [`MAX_DEPTH_CAP`].
    pub max_depth: u32,
    /// A branch is traced only if its weight is above zero and at least `epsilon`. 0 traces
    /// every branch with a non-zero weight.
    pub epsilon: f32,
    /// How secondary rays start off a surface.
    pub offset: Offset,
    /// What a cut branch returns.
    pub bottom: Bottom,
    /// The medium around everything (air by default).
    pub outside: Medium,
}

impl Default for Settings {
    /// Depth 12, ε = 1/1024, robust offsets, black at the bottom, air outside.
    fn default() -> Self {
        Self {
            max_depth: 12,
            epsilon: 1.0 / 1024.0,
            offset: Offset::Robust,
            bottom: Bottom::Black,
            outside: Medium::AIR,
        }
    }
}

/// Why a [`Settings`] value or a trace was rejected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TraceError {
    /// ε is negative or NaN, or a fixed offset is negative or not finite.
    InvalidSettings,
    /// The outside medium's index is not positive and finite.
    InvalidMedium,
    /// The primary ray's origin or direction is not finite, or its direction is zero.
    InvalidRay,
    /// The scene returned a hit with a non-finite or non-positive distance, a non-finite point,
    /// or a zero or non-finite normal. The rest of the tree was still traced.
    InvalidHit,
}

impl core::fmt::Display for TraceError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            TraceError::InvalidSettings => "invalid tracer settings",
            TraceError::InvalidMedium => "invalid outside medium",
            TraceError::InvalidRay => "invalid ray",
            TraceError::InvalidHit => "the scene returned an unusable hit",
        })
    }
}

impl std::error::Error for TraceError {}

impl Settings {
    /// Checks the settings.
    ///
    /// # Errors
    /// [`TraceError::InvalidSettings`] or [`TraceError::InvalidMedium`].
    pub fn validate(&self) -> Result<(), TraceError> {
        if !(self.epsilon >= 0.0 && self.epsilon.is_finite()) {
            return Err(TraceError::InvalidSettings);
        }
        if let Offset::Fixed(e) = self.offset
            && !(e >= 0.0 && e.is_finite())
        {
            return Err(TraceError::InvalidSettings);
        }
        if !crate::optics::valid_index(self.outside.ior) {
            return Err(TraceError::InvalidMedium);
        }
        Ok(())
    }
}

/// What one trace did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Counters {
    /// Primary rays cast.
    pub primary: u64,
    /// Shadow rays cast.
    pub shadow: u64,
    /// Reflected rays cast.
    pub reflection: u64,
    /// Transmitted rays cast.
    pub transmission: u64,
    /// Tree nodes: rays that hit a surface and were shaded.
    pub nodes: u64,
    /// The deepest level of any ray cast (the primary ray is 0).
    pub deepest: u32,
    /// Branches not traced because their weight was below ε.
    pub cut_by_epsilon: u64,
    /// Branches not traced because of the depth limit.
    pub cut_by_depth: u64,
    /// The sum over cut branches of their weight (largest channel): the color lost to cutting is
    /// at most this times the largest radiance a branch can return.
    pub cut_weight: f64,
}

impl Counters {
    /// Returns all rays cast: primary, shadow, reflected and transmitted.
    #[must_use]
    pub fn rays(&self) -> u64 {
        self.primary + self.shadow + self.reflection + self.transmission
    }

    /// Adds `o` into `self` (sums; the deepest level is the maximum).
    pub fn add(&mut self, o: &Counters) {
        self.primary += o.primary;
        self.shadow += o.shadow;
        self.reflection += o.reflection;
        self.transmission += o.transmission;
        self.nodes += o.nodes;
        self.deepest = self.deepest.max(o.deepest);
        self.cut_by_epsilon += o.cut_by_epsilon;
        self.cut_by_depth += o.cut_by_depth;
        self.cut_weight += o.cut_weight;
    }
}

/// The kind of a ray in the tree.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RayKind {
    /// The ray from the eye (depth 0).
    Primary,
    /// A mirror-direction ray.
    Reflection,
    /// A refracted ray.
    Transmission,
}

/// The result of tracing one ray.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Trace {
    /// The ray's color: `terms.total() + background`.
    pub color: Rgb,
    /// The six terms summed over the whole tree, each node's weighted by its path. The local
    /// terms of every node go to their own kind; what escaped or cut branches return goes to
    /// the specular reflection or transmission from other surfaces, by the kind of the ray that
    /// brought it.
    pub terms: Terms,
    /// The six terms of the equation at the first hit: its own light and ambient terms, and the
    /// whole reflected and transmitted subtrees as the two from-other-surfaces terms. Also sums
    /// to `color − background`.
    pub first_hit: Terms,
    /// The background seen directly by a primary ray that hit nothing.
    pub background: Rgb,
    /// What the trace did.
    pub counters: Counters,
}

/// The result of [`Tracer::trace_color`]: a ray's color without the per-term breakdowns.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ColorTrace {
    /// The ray's color, identical to [`Trace::color`].
    pub color: Rgb,
    /// What the trace did, identical to [`Trace::counters`].
    pub counters: Counters,
}

/// Where a node sits relative to the root, for [`Trace::first_hit`].
#[derive(Clone, Copy, PartialEq, Eq)]
enum Branch {
    Root,
    Reflected,
    Transmitted,
}

/// The media a ray is inside, innermost first, as a list threaded through the tracer's stack
/// frames: a transmitted ray entering a medium gets a new head that points at its parent's list;
/// one leaving a medium uses its parent's tail. Nothing is copied or allocated but the new head
/// (an array stack cost a 160-byte copy per primary ray and per entering ray), and no medium is
/// ever dropped: each entry is one level of the tree, so the depth cap bounds the list.
#[derive(Clone, Copy)]
struct Media<'a> {
    top: Medium,
    below: Option<&'a Media<'a>>,
}

impl<'a> Media<'a> {
    fn new(outside: Medium) -> Self {
        Self {
            top: outside,
            below: None,
        }
    }
    fn top(&self) -> &Medium {
        &self.top
    }
    /// The medium a ray leaving the top one enters (the outside medium stays when it is the
    /// only one: a ray leaving a surface it never entered).
    fn below_top(&self) -> &Medium {
        self.below.map_or(&self.top, |b| &b.top)
    }
    fn pushed(&'a self, m: Medium) -> Self {
        Self {
            top: m,
            below: Some(self),
        }
    }
    fn popped(&'a self) -> &'a Self {
        self.below.unwrap_or(self)
    }
}

struct Acc {
    color: Rgb,
    /// Whether to keep the per-term breakdowns (`terms`, `first_hit`, `background`):
    /// [`Tracer::trace`] does, [`Tracer::trace_color`] does not.
    passes: bool,
    terms: Terms,
    first_hit: Terms,
    background: Rgb,
    counters: Counters,
    error: Option<TraceError>,
}

impl Acc {
    fn new(passes: bool) -> Self {
        Self {
            color: Rgb::BLACK,
            passes,
            terms: Terms::default(),
            first_hit: Terms::default(),
            background: Rgb::BLACK,
            counters: Counters::default(),
            error: None,
        }
    }

    /// Adds radiance `c` brought back by a ray of `kind` that did not hit (escaped or cut).
    fn add_leaf(&mut self, kind: RayKind, branch: Branch, c: Rgb) {
        self.color += c;
        if !self.passes {
            return;
        }
        match kind {
            RayKind::Primary => self.background += c,
            RayKind::Reflection => self.terms.specular_reflection_surfaces += c,
            RayKind::Transmission => self.terms.specular_transmission_surfaces += c,
        }
        match branch {
            Branch::Root => {}
            Branch::Reflected => self.first_hit.specular_reflection_surfaces += c,
            Branch::Transmitted => self.first_hit.specular_transmission_surfaces += c,
        }
    }
}

/// The ray-tree evaluator, generic over the shader (static dispatch).
#[derive(Clone, Copy, Debug)]
pub struct Tracer<Sh: Shader = HallShader> {
    settings: Settings,
    shader: Sh,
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

impl<Sh: Shader> Tracer<Sh> {
    /// Returns a tracer with the given shader.
    ///
    /// # Errors
    /// As [`Settings::validate`]. `max_depth` above [`MAX_DEPTH_CAP`] is clamped, not an error.
    pub fn with_shader(mut settings: Settings, shader: Sh) -> Result<Self, TraceError> {
        settings.validate()?;
        settings.max_depth = settings.max_depth.min(MAX_DEPTH_CAP);
        Ok(Self { settings, shader })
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
    /// [`TraceError::InvalidRay`] for a non-finite origin or a zero or non-finite direction;
    /// [`TraceError::InvalidHit`] when the scene returned an unusable hit (that branch is treated
    /// as a miss, the rest of the tree is traced, but the result is not returned).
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
        let acc = self.run(scene, origin, direction, true, recorder)?;
        Ok(Trace {
            color: acc.color,
            terms: acc.terms,
            first_hit: acc.first_hit,
            background: acc.background,
            counters: acc.counters,
        })
    }

    /// Traces the tree of the primary ray from `origin` in `direction` (normalized here) for
    /// its color alone: the same tree, the same rays and the same color, bit for bit, as
    /// [`Tracer::trace`], without the six-term breakdowns ([`Trace::terms`],
    /// [`Trace::first_hit`]). For a host that writes no render passes. The breakdowns cost
    /// 1–2 % of a trace (cachegrind, the 19,200 primary rays of a 160×120 view: 34.1 M → 33.5 M
    /// instructions on the diffuse scene, 79.4 M → 78.3 M on the default one, 535 M → 530 M on
    /// the glass one); [`crate::shapes::render_pixel_color`] saves more, 3–6 % per pixel, as it
    /// also skips the per-pixel means of the terms.
    ///
    /// # Errors
    /// As [`Tracer::trace`].
    pub fn trace_color<S: Scene + ?Sized>(
        &self,
        scene: &S,
        origin: Vec3,
        direction: Vec3,
    ) -> Result<ColorTrace, TraceError> {
        let acc = self.run(
            scene,
            origin,
            direction,
            false,
            &mut crate::record::NoRecord,
        )?;
        Ok(ColorTrace {
            color: acc.color,
            counters: acc.counters,
        })
    }

    #[inline]
    fn run<S: Scene + ?Sized, R: Recorder>(
        &self,
        scene: &S,
        origin: Vec3,
        direction: Vec3,
        passes: bool,
        recorder: &mut R,
    ) -> Result<Acc, TraceError> {
        let Some(direction) = crate::optics::normalize(direction) else {
            return Err(TraceError::InvalidRay);
        };
        if !origin.is_finite() {
            return Err(TraceError::InvalidRay);
        }
        let mut acc = Acc::new(passes);
        let node = Node {
            ray: Ray::new(origin, direction),
            kind: RayKind::Primary,
            depth: 0,
            weight: Rgb::WHITE,
            extra: Attenuation::None,
            media: &Media::new(self.settings.outside),
            branch: Branch::Root,
            parent: None,
        };
        self.trace_node(scene, &node, &mut acc, recorder);
        match acc.error {
            Some(e) => Err(e),
            None => Ok(acc),
        }
    }

    /// Returns what a cut branch returns (before its weight).
    fn bottom<S: Scene + ?Sized>(&self, scene: &S, dir: Vec3) -> Rgb {
        match self.settings.bottom {
            Bottom::Black => Rgb::BLACK,
            Bottom::Background => scene.background(dir),
            Bottom::Ambient => scene.ambient(),
        }
    }

    fn trace_node<S: Scene + ?Sized, R: Recorder>(
        &self,
        scene: &S,
        node: &Node,
        acc: &mut Acc,
        rec: &mut R,
    ) {
        let c = &mut acc.counters;
        match node.kind {
            RayKind::Primary => c.primary += 1,
            RayKind::Reflection => c.reflection += 1,
            RayKind::Transmission => c.transmission += 1,
        }
        c.deepest = c.deepest.max(node.depth);
        let ray = &node.ray;
        let id = if R::ENABLED {
            rec.push(
                node.parent,
                TreeNode::new(
                    node.kind,
                    node.depth,
                    node.weight,
                    ray.origin,
                    ray.direction,
                ),
            )
        } else {
            0
        };

        let hit = match scene.intersect(ray) {
            Some(h) if usable(&h) => Some(h),
            Some(_) => {
                acc.error = Some(TraceError::InvalidHit);
                None
            }
            None => None,
        };
        let Some(hit) = hit else {
            let l = scene.background(ray.direction) * node.segment_attenuation(f32::INFINITY);
            acc.add_leaf(node.kind, node.branch, node.weight * l);
            if R::ENABLED {
                rec.update(id, |n| {
                    n.outcome = Outcome::Miss;
                    n.returned = l;
                });
            }
            return;
        };
        acc.counters.nodes += 1;

        // Attenuation along the segment that ends here.
        let w = node.weight * node.segment_attenuation(hit.t);

        let m = &hit.material;
        let d = ray.direction;
        let v = -d;
        let entering = hit.geometric_normal.dot(d) < 0.0;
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
        let (eta_v, eta_t) = if entering {
            (node.media.top().ior, m.ior)
        } else {
            (m.ior, node.media.below_top().ior)
        };
        let g = ShadingGeometry { n, v, eta_v, eta_t };
        let p = hit.point;

        // Local terms: ambient and one shadow ray per light that could contribute.
        let mut local = Terms {
            ambient: self.shader.ambient(m, &g, scene.ambient()),
            ..Default::default()
        };
        let lit_front = m.diffuse() || m.reflects();
        let lit_back = m.transmits();
        for light in scene.lights() {
            let Some(s) = light.sample(p) else { continue };
            let nl = n.dot(s.l);
            if !((nl > 0.0 && lit_front) || (nl < 0.0 && lit_back)) || s.intensity.is_black() {
                continue;
            }
            // Shade unshadowed first: a light whose terms are all zero here (outside the
            // transmitted lobe's cone, a highlight that underflows) needs no shadow ray. Light
            // terms are linear in the intensity (the Shader contract), so the transmittance
            // scales them afterwards.
            let lt = self.shader.light_terms(m, &g, &s);
            if lt.specular_reflection.is_black()
                && lt.specular_transmission.is_black()
                && lt.diffuse.is_black()
            {
                continue;
            }
            let side = if ng.dot(s.l) >= 0.0 { ng } else { -ng };
            let origin = self.settings.offset.apply(p, side, hit.error);
            let t_max = if s.distance.is_finite() {
                (s.distance - (origin - p).dot(s.l)) * (1.0 - SHADOW_EPSILON)
            } else {
                f32::INFINITY
            };
            acc.counters.shadow += 1;
            let vis = scene.occlusion(
                &Ray {
                    origin,
                    direction: s.l,
                    t_max,
                },
                self.settings.offset,
            );
            if vis.is_black() {
                continue;
            }
            let lt = LightTerms {
                specular_reflection: lt.specular_reflection * vis,
                specular_transmission: lt.specular_transmission * vis,
                diffuse: lt.diffuse * vis,
            };
            local.specular_reflection_lights += lt.specular_reflection;
            local.specular_transmission_lights += lt.specular_transmission;
            local.diffuse_lights += lt.diffuse;
        }
        let weighted = local.scaled(w);
        let lc = weighted.total();
        acc.color += lc;
        if acc.passes {
            acc.terms.accumulate(&weighted);
            match node.branch {
                Branch::Root => acc.first_hit.accumulate(&weighted),
                Branch::Reflected => acc.first_hit.specular_reflection_surfaces += lc,
                Branch::Transmitted => acc.first_hit.specular_transmission_surfaces += lc,
            }
        }
        if R::ENABLED {
            rec.update(id, |t| {
                t.outcome = Outcome::Hit;
                t.point = Some(p);
                t.distance = hit.t;
                t.weight = w;
                t.local = local;
            });
        }

        // Children.
        let depth = node.depth + 1;
        let child_branch = |b: Branch| {
            if node.branch == Branch::Root {
                b
            } else {
                node.branch
            }
        };
        let weights = self.shader.ray_weights(m, &g);
        let wr = weights.reflection;
        if !wr.is_black() {
            let mut r = reflect(v, n);
            if !(r.dot(ng) > 0.0) {
                // A shading normal sent R below the surface: mirror about the geometric one.
                r = reflect(v, ng);
            }
            let child = Node {
                ray: Ray::new(self.settings.offset.apply(p, ng, hit.error), r),
                kind: RayKind::Reflection,
                depth,
                weight: w * wr,
                extra: if entering { m.tr } else { Attenuation::None },
                media: node.media,
                branch: child_branch(Branch::Reflected),
                parent: Some(id),
            };
            self.spawn(scene, &child, acc, rec);
        }
        let wt = weights.transmission;
        if !wt.is_black()
            && let Some(t) = weights.refracted
            // A shading normal can refract the ray back out on the viewer's side of the
            // geometric surface, where it would start below its own offset origin: refract
            // about the geometric normal instead (no transmitted ray if that is TIR).
            && let Some(t) = if t.dot(ng) < 0.0 {
                Some(t)
            } else {
                refract(v, ng, eta_v, eta_t)
            }
        {
            let entered;
            let media = if entering {
                entered = node.media.pushed(Medium {
                    ior: m.ior,
                    attenuation: m.tt,
                });
                &entered
            } else {
                node.media.popped()
            };
            let child = Node {
                ray: Ray::new(self.settings.offset.apply(p, -ng, hit.error), t),
                kind: RayKind::Transmission,
                depth,
                weight: w * wt,
                extra: Attenuation::None,
                media,
                branch: child_branch(Branch::Transmitted),
                parent: Some(id),
            };
            self.spawn(scene, &child, acc, rec);
        }
    }

    /// Traces `child` unless the depth limit or ε cuts it.
    fn spawn<S: Scene + ?Sized, R: Recorder>(
        &self,
        scene: &S,
        child: &Node,
        acc: &mut Acc,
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
        } else {
            self.trace_node(scene, child, acc, rec);
            return;
        };
        acc.counters.cut_weight += f64::from(wmax);
        let b = self.bottom(scene, child.ray.direction);
        acc.add_leaf(child.kind, child.branch, child.weight * b);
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
    /// The parent material's Tr for a reflected segment off its outside.
    extra: Attenuation,
    media: &'m Media<'m>,
    branch: Branch,
    parent: Option<usize>,
}

/// How far past the horizon [`keep_on_viewer_side`] bends a shading normal: n·v ≈ this.
pub const SHADING_NORMAL_MIN_COS: f32 = 1e-3;

/// Returns the shading normal `n` bent toward the unit viewer direction `v` so that
/// n·v ≈ [`SHADING_NORMAL_MIN_COS`] (the smallest rotation in the plane of `n` and `v`), for an
/// interpolated normal that faces away from the viewer although the geometric surface faces
/// it. `None` when `n` and `v` are opposite (no plane to bend in). The tracer bends only normals
/// with n·v ≤ 0, so it is continuous with the unbent ones.
#[inline]
#[must_use]
pub fn keep_on_viewer_side(n: Vec3, v: Vec3) -> Option<Vec3> {
    crate::optics::normalize(n + (SHADING_NORMAL_MIN_COS - n.dot(v)) * v).filter(|b| b.dot(v) > 0.0)
}

impl Node<'_> {
    /// The attenuation of this ray's segment over distance `d`: the medium it travels through,
    /// and the parent's Tr for a reflection off its outside.
    #[inline]
    fn segment_attenuation(&self, d: f32) -> Rgb {
        let mut a = Rgb::WHITE;
        let medium = &self.media.top().attenuation;
        if !medium.is_none() {
            a *= medium.eval(d);
        }
        if !self.extra.is_none() {
            a *= self.extra.eval(d);
        }
        a
    }
}

/// Returns `true` when a host's hit can be shaded.
#[inline]
fn usable(h: &Hit) -> bool {
    let unit = |n: Vec3| n.is_finite() && (n.length_squared() - 1.0).abs() < 1e-2;
    h.t > 0.0
        && h.t.is_finite()
        && h.point.is_finite()
        && unit(h.geometric_normal)
        && unit(h.shading_normal)
}
