//! The host boundary: what a host's geometry answers ([`Scene`]: closest hits, occlusion, the
//! environment), what it answers with ([`Hit`]), and the tables it hands hall once
//! ([`Materials`], [`Lights`]), validated when they are built.
//!
//! **Materials by identity.** A hit names its material by index into the scene's [`Materials`]
//! (`Hit::material`), and may carry a per-hit diffuse color (`Hit::diffuse`: a texture or a
//! checkerboard) that replaces the material's Fdr at that point. The tracer borrows the table;
//! nothing is copied per hit unless the hit carries an override (then one material is copied,
//! on the stack, with its Fdr replaced). The same model is the C ABI's (`hall_materials`, a
//! prepared table, and `hall_hit.material` / `hall_hit.diffuse`), so C and Rust hosts meet the
//! same contract and the same checks.
//!
//! **Validated once, checked per hit.** [`Materials::new`] and [`Lights::new`] reject an invalid
//! entry (even one no ray would ever reach) with a [`PrepareError`] that names it; settings are
//! checked when a tracer is built. What can change per hit is checked per hit, by
//! [`check_hit`], in the tree and in the default occlusion walk alike: t in (0, `t_max`], a finite
//! point and error bound, normals that can be normalized (and then are), a material index in the
//! table and a finite, non-negative override.

use crate::attenuation::Attenuation;
use crate::color::Rgb;
use crate::error::{PrepareError, Problem};
use crate::light::Light;
use crate::material::Material;
use crate::offset::Offset;
use crate::optics::ior;
use glam::Vec3;

use crate::error::RayKind;
use crate::offset::{MAX_COORDINATE, in_range};

/// A ray: `origin + t·direction` for `t` in (0, `t_max`]. The tracer hands the scene rays
/// with a unit direction, a finite origin, and their place in the tree (`kind`, `depth`), which
/// a host may use (ray masks, statistics) or ignore.
///
/// A ray may start **inside** a closed shape: every transmitted ray does (it starts just
/// behind the surface it refracted through, inside the glass), and so do the reflected rays of
/// total internal reflection and the shadow rays that leave them. Its closest hit is then where
/// it leaves the shape, from inside: the far root of a sphere, the back face of a slab.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Where the ray starts, in scene units.
    pub origin: Vec3,
    /// Unit direction of travel.
    pub direction: Vec3,
    /// The largest distance of interest: infinity for closest-hit queries, the distance to the
    /// light for shadow rays.
    pub t_max: f32,
    /// What the ray is in the tree.
    pub kind: RayKind,
    /// Its depth: the primary ray is 0; a shadow ray has the depth of the hit it leaves.
    pub depth: u32,
}

impl Ray {
    /// Returns a primary ray (depth 0) with unbounded `t_max`.
    #[inline]
    #[must_use]
    pub fn new(origin: Vec3, direction: Vec3) -> Self {
        Self {
            origin,
            direction,
            t_max: f32::INFINITY,
            kind: RayKind::Primary,
            depth: 0,
        }
    }

    /// Returns a ray of `kind` at `depth` with unbounded `t_max`.
    #[inline]
    #[must_use]
    pub fn child(origin: Vec3, direction: Vec3, kind: RayKind, depth: u32) -> Self {
        Self {
            origin,
            direction,
            t_max: f32::INFINITY,
            kind,
            depth,
        }
    }

    /// Returns a shadow ray toward a light at distance `t_max` (infinity for a directional
    /// light), leaving a hit at `depth`.
    #[inline]
    #[must_use]
    pub fn shadow(origin: Vec3, direction: Vec3, t_max: f32, depth: u32) -> Self {
        Self {
            origin,
            direction,
            t_max,
            kind: RayKind::Shadow,
            depth,
        }
    }

    /// Returns the point at distance `t`.
    #[inline]
    #[must_use]
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + t * self.direction
    }
}

/// What a closest-hit query reports. 64 bytes, with no material in it: the material is named by
/// its index in the scene's [`Materials`].
///
/// A hit may be on the far side of the shape the ray starts in (an exit, seen from inside):
/// report it as any other, with the surface's outward normals; the tracer sees from the normal
/// and the ray's direction that the ray is leaving, flips the normal toward it and swaps the
/// indices. [`crate::intersect`]'s helpers return such hits, and build a `Hit` with its bound
/// ([`Intersection::hit`](crate::intersect::Intersection::hit)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Distance along the ray, in (0, `t_max`] (a hit at exactly `t_max` is accepted, as
    /// intersectors such as Embree treat the interval's far end as inclusive).
    pub t: f32,
    /// The hit point. Computed from the surface where possible (not only `o + t·d`): the robust
    /// ray offset assumes it is accurate to a few ulps, or to `error`.
    pub point: Vec3,
    /// Geometric normal, pointing to the surface's outside (never flipped toward the ray). Any
    /// non-zero length: the tracer normalizes it (a normal within 4 ulps of unit length is used
    /// as given). Its sign says which side the ray arrives from: the outside where D·Ng ≤ 0,
    /// a ray in the tangent plane (D·Ng = 0, a line tangent to a sphere) included.
    pub geometric_normal: Vec3,
    /// Shading normal (interpolated on meshes), also outward, any non-zero length. Equal to the
    /// geometric normal on analytic shapes.
    pub shading_normal: Vec3,
    /// A bound on the absolute error of each component of `point`, in scene units; 0 when the
    /// host does not know one. [`Offset::Robust`] offsets secondary rays by it (scale invariant
    /// at every scale). Without one, the tracer derives a bound from the ray ([`derived_error`],
    /// γ₄₀·(|o| + |t·d|)), which covers a point computed as `o + t·d` from a `t` accurate to a
    /// few ulps (planes, triangles) with room to spare, but not every host: a sphere's quadratic
    /// solved naively in f32 loses about ε·|o − c|²/(2r) along the normal. The helpers of
    /// [`crate::intersect`] (sphere, plane, triangle) compute the point from the surface and
    /// return its bound ([`Intersection::hit`](crate::intersect::Intersection::hit) makes the
    /// hit); a host of its own projects the point onto its surface and gives the bound of that
    /// computation (for a sphere of centre c and radius r, p = c + r·normalize(q − c) is within
    /// γ₈·|r·nᵢ| + γ₂·|pᵢ| of the sphere; from barycentrics, pbrt-v4's γ₇·Σ|bᵢ·vᵢ|).
    pub error: f32,
    /// The index of the surface's material in [`Scene::materials`].
    pub material: u32,
    /// A per-hit diffuse color (linear RGB, each channel finite and ≥ 0) that replaces the
    /// material's Fdr at this point: a texture lookup, a checkerboard's square. `None` uses the
    /// material as it is.
    pub diffuse: Option<Rgb>,
}

impl Hit {
    /// Returns a hit of material `material` with no error bound and no override.
    #[inline]
    #[must_use]
    pub fn new(t: f32, point: Vec3, normal: Vec3, material: u32) -> Self {
        Self {
            t,
            point,
            geometric_normal: normal,
            shading_normal: normal,
            error: 0.0,
            material,
            diffuse: None,
        }
    }
}

/// A validated material table: every entry passed [`Material::validate`]. Built once per scene;
/// hits name entries by index.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Materials {
    list: Box<[Material]>,
    /// Whether any entry is dispersive: a tracer skips every split test when none is.
    dispersive: bool,
    /// Per entry, ln Tt per channel for Hall's exponential attenuation inside it (Tt clamped
    /// to \[0, 1\]), `None` for any other attenuation: computed once here rather than at every
    /// ray that enters the material.
    log_tt: Box<[Option<Rgb>]>,
}

impl Materials {
    /// Validates every material and keeps the table.
    ///
    /// # Errors
    /// The first invalid entry, with its index and [`Problem`], even if no ray would ever hit
    /// it. A table of more than `u32::MAX` entries is rejected at index `u32::MAX`
    /// ([`Problem::MaterialId`]: no hit can name the entries from there on).
    pub fn new(list: impl Into<Vec<Material>>) -> Result<Self, PrepareError> {
        let list = list.into();
        if list.len() > u32::MAX as usize {
            return Err(PrepareError {
                index: u32::MAX as usize,
                problem: Problem::material_id(u32::MAX, list.len()),
            });
        }
        for (index, m) in list.iter().enumerate() {
            m.validate()
                .map_err(|e| PrepareError { index, problem: e })?;
        }
        Ok(Self {
            dispersive: list.iter().any(|m| m.dispersion.is_dispersive()),
            log_tt: list.iter().map(|m| log_attenuation(m.tt)).collect(),
            list: list.into_boxed_slice(),
        })
    }

    /// Returns material `id`, or `None` past the end.
    #[inline]
    #[must_use]
    pub fn get(&self, id: u32) -> Option<&Material> {
        self.list.get(id as usize)
    }

    /// Returns ln Tt of material `id` ([`log_attenuation`] of its Tt), `None` past the end.
    #[inline]
    pub(crate) fn log_tt(&self, id: u32) -> Option<Option<Rgb>> {
        self.log_tt.get(id as usize).copied()
    }

    /// Returns `true` when some material of the table is dispersive.
    #[inline]
    #[must_use]
    pub(crate) fn any_dispersive(&self) -> bool {
        self.dispersive
    }

    /// Returns the number of materials.
    #[inline]
    #[must_use]
    pub fn len(&self) -> usize {
        self.list.len()
    }

    /// Returns `true` for an empty table.
    #[inline]
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// Returns the materials.
    #[inline]
    #[must_use]
    pub fn as_slice(&self) -> &[Material] {
        &self.list
    }
}

/// ln T per channel (T clamped to \[0, 1\]) of Hall's exponential attenuation T^D, so that a
/// segment costs e^(D ln T) per channel; `None` for the identity or another attenuation.
#[inline]
pub(crate) fn log_attenuation(a: Attenuation) -> Option<Rgb> {
    match a {
        Attenuation::Exponential(t) if !a.is_none() => Some(t.map(|t| t.max(0.0).min(1.0).ln())),
        _ => None,
    }
}

/// A validated light list: every entry passed [`Light::validate`] (finite position, non-zero
/// finite direction, finite non-negative intensity).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Lights {
    list: Box<[Light]>,
}

impl Lights {
    /// Validates every light and keeps the list.
    ///
    /// # Errors
    /// The first invalid entry, with its index and [`Problem`].
    pub fn new(list: impl Into<Vec<Light>>) -> Result<Self, PrepareError> {
        let list = list.into();
        for (index, l) in list.iter().enumerate() {
            l.validate()
                .map_err(|problem| PrepareError { index, problem })?;
        }
        Ok(Self {
            list: list.into_boxed_slice(),
        })
    }

    /// Returns the lights.
    #[inline]
    #[must_use]
    pub fn as_slice(&self) -> &[Light] {
        &self.list
    }
}

/// The host's geometry, materials, lights and environment.
///
/// Implementations must be consistent: `intersect` returns the closest hit with `t` in
/// (0, `ray.t_max`], and `occlusion` the transmittance along the same interval.
///
/// Rays can start inside a closed shape (transmitted rays always do: [`Ray`]), so `intersect`
/// must report the exit hit, from inside, and not only the surfaces a ray enters: a sphere
/// that keeps only the near root of its quadratic renders as a thin lens, its transmitted rays
/// escaping through its back. [`crate::intersect::Sphere`] reports the exit. Every answer is
/// checked ([`check_hit`] for hits): an unusable one ends the trace with
/// [`TraceError::InvalidHit`](crate::TraceError::InvalidHit), never with a NaN color.
pub trait Scene {
    /// Returns the closest hit along `ray` with `0 < t ≤ ray.t_max`, or `None`: entering or
    /// leaving a surface alike (a ray from inside a closed shape hits its far side).
    fn intersect(&self, ray: &Ray) -> Option<Hit>;

    /// Returns the transmittance of a shadow ray along `ray` (from `0` to `ray.t_max`): white
    /// when nothing is in the way, black as soon as an opaque surface is hit (the query should
    /// end there: use an any-hit query where the host has one), and the product of the filters
    /// of transmissive occluders otherwise. Channels above 1 are taken as 1.
    ///
    /// Shadow rays are **not refracted**: a glass sphere casts a shadow filtered by its
    /// transmission color and interior attenuation, without caustics. The default
    /// ([`occlusion_by_closest_hit`]) walks the ray with repeated closest-hit queries.
    ///
    /// # Errors
    /// The [`Problem`] with an answer the walk got (a host's own query may return any, or
    /// [`Problem::Transmittance`]).
    fn occlusion(&self, ray: &Ray, offset: Offset) -> Result<Rgb, Problem> {
        occlusion_by_closest_hit(self, ray, offset)
    }

    /// Returns the material table hits index into.
    fn materials(&self) -> &Materials;

    /// Returns the lights.
    fn lights(&self) -> &Lights;

    /// Returns the ambient light Ia (finite, non-negative; checked once per primary ray).
    fn ambient(&self) -> Rgb {
        Rgb::BLACK
    }

    /// Returns the radiance of a ray that leaves the scene in unit direction `direction`
    /// (finite, non-negative; checked at every use).
    fn background(&self, direction: Vec3) -> Rgb {
        let _ = direction;
        Rgb::BLACK
    }

    /// Returns an upper bound, channel by channel, on [`Scene::background`] in every
    /// direction, or `None` (the default) for none declared: then the scene's radiance bound
    /// ([`RadianceBound`](crate::bound::RadianceBound)) is infinite. A scene that keeps the
    /// default black background may return `Some(Rgb::BLACK)`.
    fn background_bound(&self) -> Option<Rgb> {
        None
    }

    /// Returns an upper bound on the largest channel of any per-hit diffuse color
    /// ([`Hit::diffuse`]) this scene's hits carry, or `None` (the default) for none declared:
    /// then the scene's radiance bound ([`RadianceBound`](crate::bound::RadianceBound)) is
    /// infinite. A scene whose hits carry none may return `Some(0.0)`.
    fn diffuse_bound(&self) -> Option<f32> {
        None
    }
}

/// A hit that passed [`check_hit`]: unit normals, and its material resolved.
#[derive(Clone, Copy, Debug)]
pub struct CheckedHit<'m> {
    /// The hit as the host gave it, with both normals unit length.
    pub hit: Hit,
    /// Its material in the table (before any per-hit override).
    pub material: &'m Material,
}

impl CheckedHit<'_> {
    /// Calls `f` with the material at this hit: the table's, or a copy with its Fdr replaced by
    /// the hit's diffuse override.
    #[inline]
    pub fn with_material<T>(&self, f: impl FnOnce(&Material) -> T) -> T {
        match self.hit.diffuse {
            None => f(self.material),
            Some(fdr) => f(&Material {
                fdr,
                ..*self.material
            }),
        }
    }
}

/// The `n` of [`derived_error`]'s γ_n: 40, a measured choice rather than a count of roundings
/// (docs/stability.md, `tests/specks.rs`). A naive f32 sphere's `t` loses more than the 8
/// roundings of a correctly rounded `o + t·d`; 40 is the largest multiple of 4 that keeps both
/// faces of a glass slab 1e-5 thick seen from 1 unit (γ₄₄ loses its back face), and it keeps
/// such a mirror sphere (radius 1 at (20, −13, 7) seen from the origin, 31,444 pixels) to 6
/// dark specks (γ₃₂ leaves 29, γ₈ 6,189).
pub const DERIVED_ERROR_ROUNDINGS: u32 = 40;

/// A hit's error bound above this fraction of the magnitudes it was computed from is rejected
/// ([`Problem::HitErrorBound`]): such a point has lost all but four bits.
pub const MAX_RELATIVE_ERROR: f32 = 1.0 / 16.0;

/// γ_n = n·u/(1 − n·u) with u = 2^-24, the unit roundoff of f32 (pbrt-v4's `gamma`).
#[inline]
#[must_use]
pub const fn gamma(n: u32) -> f32 {
    let nu = n as f32 * (f32::EPSILON * 0.5);
    nu / (1.0 - nu)
}

/// Returns a bound on the error of each component of a hit point that a host reported without
/// one: γ_n·(|o| + |t·d|), largest component, with n = [`DERIVED_ERROR_ROUNDINGS`] (40). The
/// tracer uses it for hits that carry no bound of their own (`error` 0), so that secondary rays
/// start off the surface at every scale; having no absolute floor, it keeps both faces of thin
/// features near the origin (where Wächter & Binder's ulp offset falls back to a fixed 1/65536).
///
/// A point computed as `o + t·d` from a `t` correct to a few ulps (planes, triangles) is
/// within γ₈ of that; the rest is room for hosts whose `t` loses digits, measured on the cases
/// of docs/stability.md: a sphere's quadratic solved naively in f32 shows 6 dark specks in
/// 31,444 pixels with it, and none with the bound of [`crate::intersect::Sphere`]. Features
/// thinner than about 2·γ₄₀·(|o| + |t·d|) (4.8e-6 of the magnitudes) are offset through: a
/// host that knows better gives its own bound ([`Hit::error`]), or uses [`crate::intersect`].
#[inline]
#[must_use]
pub fn derived_error(ray: &Ray, hit: &Hit) -> f32 {
    gamma(DERIVED_ERROR_ROUNDINGS)
        * (ray.origin.abs() + (hit.t * ray.direction).abs()).max_element()
}

/// Returns `n` as a unit vector: unchanged when |n|² is within 4 ulps of 1 (so a host's exact
/// normals are not moved by an ulp), normalized otherwise; `None` when zero or not finite.
#[inline]
#[must_use]
pub fn unit_normal(n: Vec3) -> Option<Vec3> {
    let l2 = n.length_squared();
    if (l2 - 1.0).abs() <= 4.0 * f32::EPSILON {
        Some(n)
    } else {
        crate::optics::normalize(n)
    }
}

/// Checks a host's hit for the ray `ray` against the table `materials`, the checks of the tree
/// and of the default occlusion walk alike, and returns it with unit normals, its material, and
/// an error bound: the host's, or [`derived_error`] when the host gave 0.
///
/// # Errors
/// The first check that fails, in this order: [`Problem::HitDistance`] (t NaN, ≤ 0 or infinite),
/// [`Problem::HitBeyondTMax`], [`Problem::HitPoint`] (not finite, or a coordinate beyond
/// [`MAX_COORDINATE`]), [`Problem::HitErrorBound`] (negative, NaN, or above
/// [`MAX_RELATIVE_ERROR`] of the point's magnitude or of the distance from the ray's origin),
/// [`Problem::GeometricNormal`], [`Problem::ShadingNormal`], [`Problem::MaterialId`],
/// [`Problem::DiffuseOverride`].
#[inline]
pub fn check_hit<'m>(
    hit: &Hit,
    ray: &Ray,
    materials: &'m Materials,
) -> Result<CheckedHit<'m>, Problem> {
    let mut hit = *hit;
    let material = check_hit_in_place(&mut hit, ray, materials)?;
    Ok(CheckedHit { hit, material })
}

/// [`check_hit`] on the hit where it lies: on success `hit` has unit normals and its error
/// bound, and the material is returned (no copy of the hit; what the tracer calls).
#[inline(always)]
pub(crate) fn check_hit_in_place<'m>(
    hit: &mut Hit,
    ray: &Ray,
    materials: &'m Materials,
) -> Result<&'m Material, Problem> {
    // Every check at once, without early exits (one branch for the common case of a good hit
    // with unit normals); any failure takes the ordered path below, which names the first
    // failing check.
    let t = hit.t;
    let pmax = abs_max(hit.point);
    let reach = abs_max(ray.origin) + t;
    // Plain comparisons: the scale matters only when every check passes, and then pmax is not
    // NaN; a NaN reach (a ray origin `check_hit`'s caller did not validate) gives pmax, as
    // `f32::max` would, and the ordered checks agree.
    let scale = if reach > pmax { reach } else { pmax };
    let scale = if scale < MAX_COORDINATE {
        scale
    } else {
        MAX_COORDINATE
    };
    let unit = |n: Vec3| (n.length_squared() - 1.0).abs() <= 4.0 * f32::EPSILON;
    let material = materials.get(hit.material);
    // `t <= MAX`, not `t < ∞`: with `t > 0` that pair compiled to a classification of the
    // float's bits.
    let ok = (t > 0.0)
        & (t <= f32::MAX)
        & (t <= ray.t_max)
        & (pmax <= MAX_COORDINATE)
        & (hit.error >= 0.0)
        & (hit.error <= MAX_RELATIVE_ERROR * scale)
        & hit.diffuse.is_none_or(Rgb::is_finite_non_negative);
    // Normals as the ordered checks make them: unit as given, or normalized out of line (an
    // Embree geometric normal is a cross product of edges).
    if let (true, Some(material)) = (ok, material)
        && ((unit(hit.geometric_normal) & unit(hit.shading_normal)) || normalize_normals(hit))
    {
        if !(hit.error > 0.0) {
            hit.error = derived_error(ray, hit);
        }
        return Ok(material);
    }
    let checked = check_hit_in_order(hit, ray, materials)?;
    *hit = checked.hit;
    Ok(checked.material)
}

/// The largest |coordinate| of `v`, compared on the bits of the absolute values: for floats
/// that are not NaN their order is the values', and a NaN's bits lie above +∞'s, so
/// `abs_max(v) <= MAX_COORDINATE` is [`in_range`]`(v)`. Each coordinate is read on its own (a
/// host writes a hit's fields as it likes, and a wider load across two of its stores waits
/// for both: a store-forwarding stall on every hit, with the example shapes).
#[inline(always)]
fn abs_max(v: Vec3) -> f32 {
    let abs_bits = |c: f32| c.to_bits() & 0x7fff_ffff;
    f32::from_bits(abs_bits(v.x).max(abs_bits(v.y)).max(abs_bits(v.z)))
}

/// Makes both normals of `hit` unit ([`unit_normal`]); `false` (and `hit` unchanged) when one
/// cannot be.
#[inline(never)]
fn normalize_normals(hit: &mut Hit) -> bool {
    match (
        unit_normal(hit.geometric_normal),
        unit_normal(hit.shading_normal),
    ) {
        (Some(ng), Some(ns)) => {
            hit.geometric_normal = ng;
            hit.shading_normal = ns;
            true
        }
        _ => false,
    }
}

/// [`check_hit`] one check after the other, in the documented order.
#[cold]
#[inline(never)]
fn check_hit_in_order<'m>(
    hit: &Hit,
    ray: &Ray,
    materials: &'m Materials,
) -> Result<CheckedHit<'m>, Problem> {
    if !(hit.t > 0.0 && hit.t < f32::INFINITY) {
        return Err(Problem::HitDistance);
    }
    if !(hit.t <= ray.t_max) {
        return Err(Problem::HitBeyondTMax);
    }
    if !in_range(hit.point) {
        return Err(Problem::HitPoint);
    }
    let scale = hit
        .point
        .abs()
        .max_element()
        .max(ray.origin.abs().max_element() + hit.t)
        .min(MAX_COORDINATE);
    if !(hit.error >= 0.0 && hit.error <= MAX_RELATIVE_ERROR * scale) {
        return Err(Problem::HitErrorBound);
    }
    let error = if hit.error > 0.0 {
        hit.error
    } else {
        derived_error(ray, hit)
    };
    let ng = unit_normal(hit.geometric_normal).ok_or(Problem::GeometricNormal)?;
    let ns = unit_normal(hit.shading_normal).ok_or(Problem::ShadingNormal)?;
    let material = materials
        .get(hit.material)
        .ok_or_else(|| Problem::material_id(hit.material, materials.len()))?;
    if let Some(c) = hit.diffuse
        && !c.is_finite_non_negative()
    {
        return Err(Problem::DiffuseOverride);
    }
    Ok(CheckedHit {
        hit: Hit {
            geometric_normal: ng,
            shading_normal: ns,
            error,
            ..*hit
        },
        material,
    })
}

/// Checks a transmittance an occlusion query returned: finite and non-negative, channels above
/// 1 taken as 1.
///
/// # Errors
/// [`Problem::Transmittance`].
#[inline]
pub fn check_transmittance(t: Rgb) -> Result<Rgb, Problem> {
    // The common answer, a transmittance in [0, 1] (white for an unblocked ray), as it is.
    let unit = |c: f32| (0.0..=1.0).contains(&c);
    if unit(t.r) & unit(t.g) & unit(t.b) {
        return Ok(t);
    }
    if t.is_finite_non_negative() {
        Ok(t.map(|c| if c > 1.0 { 1.0 } else { c }))
    } else {
        Err(Problem::Transmittance)
    }
}

/// At most this many transmissive occluders are crossed by one shadow ray before it is taken
/// as blocked, so a scene whose `intersect` keeps returning hits cannot hang a shadow query:
/// [`occlusion_by_closest_hit`] calls `intersect` at most this many times per shadow ray. With
/// the ray budget this bounds the host calls of one primary ray
/// ([`Settings::ray_budget`](crate::Settings::ray_budget)): at most 64 × budget − 63 `intersect`
/// calls.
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
/// attenuation Tt between entering and leaving a surface. Every hit is checked as the tree
/// checks hits ([`check_hit`]). After [`MAX_OCCLUDERS`] crossings the ray counts as blocked,
/// so one call makes at most [`MAX_OCCLUDERS`] `intersect` calls.
///
/// # Errors
/// The [`Problem`] of the first hit that fails [`check_hit`].
pub fn occlusion_by_closest_hit<S: Scene + ?Sized>(
    scene: &S,
    ray: &Ray,
    offset: Offset,
) -> Result<Rgb, Problem> {
    let materials = scene.materials();
    let mut transmittance = Rgb::WHITE;
    let mut r = *ray;
    let mut travelled = 0.0f32;
    let mut entered_at: Option<f32> = None;
    for _ in 0..MAX_OCCLUDERS {
        let Some(hit) = scene.intersect(&r) else {
            return Ok(transmittance);
        };
        let mut hit = hit;
        let m = check_hit_in_place(&mut hit, &r, materials)?;
        let hit = &hit;
        if !m.transmits() {
            return Ok(Rgb::BLACK);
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
            return Ok(Rgb::BLACK);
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
            t_max: r.t_max - used,
            ..r
        };
        if !(r.t_max > 0.0) {
            return Ok(transmittance);
        }
    }
    Ok(Rgb::BLACK)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A hit's error bound is measured against the larger of |point| and |origin| + t (largest
    /// coordinates), capped at MAX_COORDINATE: a bound of MAX_RELATIVE_ERROR times that passes,
    /// the next float above it is refused, and the cap holds for a ray from far away.
    #[test]
    fn the_error_bound_is_relative_to_the_larger_reach_capped() {
        let materials = Materials::new(vec![Material::default()]).unwrap();
        let above = |x: f32| f32::from_bits(x.to_bits() + 1);
        // From (10, 0, 0) along +y to t = 1: |point| is 10, the reach 11.
        // From 0.9 MAX along −x to 0.4 MAX: the reach 1.4 MAX, capped at MAX.
        let m = MAX_COORDINATE;
        for (origin, dir, t, scale) in [
            (Vec3::new(10.0, 0.0, 0.0), Vec3::Y, 1.0, 11.0),
            (Vec3::new(0.9 * m, 0.0, 0.0), -Vec3::X, 0.5 * m, m),
        ] {
            let ray = Ray::new(origin, dir);
            let point = origin + t * dir;
            let hit = |error: f32| Hit {
                error,
                ..Hit::new(t, point, -dir, 0)
            };
            let limit = MAX_RELATIVE_ERROR * scale;
            let check = |e| check_hit_in_place(&mut hit(e), &ray, &materials).map(|_| ());
            assert_eq!(check(limit), Ok(()), "{origin}");
            assert_eq!(check(above(limit)), Err(Problem::HitErrorBound), "{origin}");
            // The ordered checks agree.
            assert!(check_hit(&hit(limit), &ray, &materials).is_ok());
            assert_eq!(
                check_hit(&hit(above(limit)), &ray, &materials).err(),
                Some(Problem::HitErrorBound)
            );
        }
    }

    /// A ray origin with a NaN (which the tracer never passes, but `check_hit` is public) does
    /// not widen the error bound's scale: both checks measure the bound against the point.
    #[test]
    fn a_nan_origin_does_not_widen_the_error_bound() {
        let materials = Materials::new(vec![Material::default()]).unwrap();
        let ray = Ray::new(Vec3::new(f32::NAN, 0.0, 0.0), Vec3::X);
        let hit = Hit {
            error: 0.5,
            ..Hit::new(1.0, Vec3::X, -Vec3::X, 0)
        };
        let fast = check_hit_in_place(&mut hit.clone(), &ray, &materials).map(|_| ());
        assert_eq!(fast, Err(Problem::HitErrorBound));
        assert_eq!(
            check_hit(&hit, &ray, &materials).err(),
            Some(Problem::HitErrorBound)
        );
    }

    /// `abs_max` is the largest |coordinate| wherever no coordinate is NaN, and its range test
    /// is `in_range` for every vector, NaNs of either sign and any payload included: every
    /// combination of special and boundary values in each coordinate.
    #[test]
    fn abs_max_is_the_largest_magnitude_and_its_range_test_is_in_range() {
        let above = f32::from_bits(MAX_COORDINATE.to_bits() + 1);
        let values = [
            0.0,
            -0.0,
            f32::from_bits(1),
            -1.5,
            2.5,
            MAX_COORDINATE,
            -MAX_COORDINATE,
            above,
            -above,
            f32::MAX,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
            -f32::NAN,
            f32::from_bits(0x7f80_0001),
            f32::from_bits(0xffff_ffff),
        ];
        for &x in &values {
            for &y in &values {
                for &z in &values {
                    let v = Vec3::new(x, y, z);
                    let m = abs_max(v);
                    assert_eq!(m <= MAX_COORDINATE, in_range(v), "{v:?}");
                    if !v.is_nan() {
                        assert_eq!(m.to_bits(), v.abs().max_element().to_bits(), "{v:?}");
                    }
                }
            }
        }
    }

    /// The table's ln Tt is `log_attenuation` of each entry's Tt, which is ln T per channel
    /// (clamped to [0, 1]) for Hall's exponential and `None` for the identity and the other
    /// forms.
    #[test]
    fn the_table_keeps_ln_tt_per_entry() {
        let t = Rgb::new(0.5, 1.0, 0.0);
        let want = Some(Rgb::new(0.5f32.ln(), 0.0, f32::NEG_INFINITY));
        assert_eq!(log_attenuation(Attenuation::Exponential(t)), want);
        assert_eq!(
            log_attenuation(Attenuation::Exponential(Rgb::new(2.0, 0.25, -1.0))),
            Some(Rgb::new(0.0, 0.25f32.ln(), f32::NEG_INFINITY))
        );
        assert_eq!(log_attenuation(Attenuation::Exponential(Rgb::WHITE)), None);
        assert_eq!(log_attenuation(Attenuation::None), None);
        assert_eq!(log_attenuation(Attenuation::Glassner(t)), None);
        let m = Materials::new(vec![
            Material::dielectric(1.5, Attenuation::Exponential(t)),
            Material::matte(Rgb::WHITE),
        ])
        .unwrap();
        assert_eq!(m.log_tt(0), Some(want));
        assert_eq!(m.log_tt(1), Some(None));
        assert_eq!(m.log_tt(2), None);
        assert!(!m.any_dispersive());
        let d = Materials::new(vec![
            Material::matte(Rgb::WHITE),
            Material::glass().with_dispersion(crate::spectral::Dispersion::N_BK7),
        ])
        .unwrap();
        assert!(d.any_dispersive());
    }
}
