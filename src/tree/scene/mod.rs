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
use glam::Vec3;

use crate::error::RayKind;

mod check;
mod occlusion;

pub(crate) use check::check_hit_in_place;
pub use check::{
    CheckedHit, DERIVED_ERROR_ROUNDINGS, MAX_RELATIVE_ERROR, check_hit, check_transmittance,
    derived_error, gamma, unit_normal,
};
pub use occlusion::{MAX_OCCLUDERS, occlusion_by_closest_hit, shadow_filter};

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

#[cfg(test)]
mod tests {
    use super::*;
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
