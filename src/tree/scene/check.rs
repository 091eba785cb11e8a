//! The checks of a host's hit, per hit, in the tree and in the default occlusion walk alike
//! ([`check_hit`]), the error bound a hit without one is given ([`derived_error`]), and the
//! check of an occlusion query's transmittance.

use super::{Hit, Materials, Ray};
use crate::color::Rgb;
use crate::error::Problem;
use crate::material::Material;
use crate::offset::{MAX_COORDINATE, in_range};
use glam::Vec3;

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
}
