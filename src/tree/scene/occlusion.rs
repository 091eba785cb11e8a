//! The default occlusion query: a shadow ray walked with closest-hit queries through
//! transmissive occluders ([`occlusion_by_closest_hit`]), and the filter each crossing applies.

use super::{Ray, Scene, check_hit_in_place};
use crate::color::Rgb;
use crate::error::Problem;
use crate::material::Material;
use crate::offset::Offset;
use crate::optics::ior;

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
/// checks hits ([`check_hit`](super::check_hit)). After [`MAX_OCCLUDERS`] crossings the ray counts as blocked,
/// so one call makes at most [`MAX_OCCLUDERS`] `intersect` calls.
///
/// # Errors
/// The [`Problem`] of the first hit that fails [`check_hit`](super::check_hit).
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
