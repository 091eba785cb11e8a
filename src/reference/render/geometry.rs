//! The reference scene's queries in f64: closest hits and shadow transmittance.

use super::*;

/// A ray in f64: `origin + t·direction`, t in (0, `t_max`).
#[derive(Clone, Copy, Debug)]
pub(super) struct Ray64 {
    pub(super) origin: DVec3,
    pub(super) direction: DVec3,
    pub(super) t_max: f64,
}

/// The surface a ray met.
pub(super) struct Hit64<'a> {
    pub(super) t: f64,
    pub(super) point: DVec3,
    pub(super) normal: DVec3,
    pub(super) material: &'a Material64,
    pub(super) error: f64,
}

/// The error bound of a hit point, in units of the magnitude it was computed from.
pub(super) const POINT_ERROR_ULPS: f64 = 64.0 * f64::EPSILON;

pub(super) fn sphere_roots(s: &Sphere64, r: &Ray64) -> Option<(f64, f64)> {
    let oc = r.origin - s.center;
    let b = oc.dot(r.direction);
    let f = oc - b * r.direction;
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

impl Shape64 {
    pub(super) fn intersect(&self, r: &Ray64) -> Option<f64> {
        match self {
            Shape64::Sphere(s) => {
                let (t0, t1) = sphere_roots(s, r)?;
                let t = if t0 > 0.0 { t0 } else { t1 };
                (t > 0.0 && t < r.t_max).then_some(t)
            }
            Shape64::Plane(p) => {
                let denom = p.normal.dot(r.direction);
                if denom == 0.0 {
                    return None;
                }
                let t = p.normal.dot(p.point - r.origin) / denom;
                if !(t > 0.0 && t < r.t_max) {
                    return None;
                }
                if p.extent.is_finite() {
                    let (a, b) = p.normal.any_orthonormal_pair();
                    let rel = r.origin + t * r.direction - p.point;
                    if rel.dot(a).abs() > p.extent || rel.dot(b).abs() > p.extent {
                        return None;
                    }
                }
                Some(t)
            }
        }
    }

    pub(super) fn hit(&self, r: &Ray64, t: f64) -> Hit64<'_> {
        let q = r.origin + t * r.direction;
        match self {
            Shape64::Sphere(s) => {
                let n = (q - s.center).normalize_or_zero();
                let u = n.z.atan2(n.x);
                let v = n.y.clamp(-1.0, 1.0).acos();
                Hit64 {
                    t,
                    point: s.center + s.radius * n,
                    normal: n,
                    material: s.surface.pick(u, v),
                    error: POINT_ERROR_ULPS * (s.center.abs().max_element() + s.radius),
                }
            }
            Shape64::Plane(p) => {
                let point = q - p.normal.dot(q - p.point) * p.normal;
                let (a, b) = p.normal.any_orthonormal_pair();
                let rel = point - p.point;
                Hit64 {
                    t,
                    point,
                    normal: p.normal,
                    material: p.surface.pick(rel.dot(a), rel.dot(b)),
                    error: POINT_ERROR_ULPS
                        * (point.abs().max_element() + p.point.abs().max_element()),
                }
            }
        }
    }

    pub(super) fn surface(&self) -> &Surface64 {
        match self {
            Shape64::Sphere(s) => &s.surface,
            Shape64::Plane(p) => &p.surface,
        }
    }
}

impl Solid64 {
    /// The ray's parametric interval inside the solid, unclipped: (t_near, its face, t_far,
    /// its face), face `usize::MAX` at an infinite t; `None` when the ray misses (a face it is
    /// parallel to and outside of, or an empty interval).
    pub(super) fn clip(&self, r: &Ray64) -> Option<(f64, usize, f64, usize)> {
        let o = r.origin - self.center;
        let (mut near, mut entered) = (f64::NEG_INFINITY, usize::MAX);
        let (mut far, mut left) = (f64::INFINITY, usize::MAX);
        for (i, &(n, d)) in self.faces.iter().enumerate() {
            let along = n.dot(r.direction);
            let gap = d - n.dot(o);
            if along == 0.0 {
                if gap < 0.0 {
                    return None;
                }
                continue;
            }
            let t = gap / along;
            if along < 0.0 && t > near {
                (near, entered) = (t, i);
            } else if along > 0.0 && t < far {
                (far, left) = (t, i);
            }
        }
        (near < far).then_some((near, entered, far, left))
    }

    pub(super) fn intersect(&self, r: &Ray64) -> Option<(f64, usize)> {
        let (near, entered, far, left) = self.clip(r)?;
        [(near, entered), (far, left)]
            .into_iter()
            .find(|&(t, _)| t > 0.0 && t < r.t_max)
    }

    pub(super) fn hit(&self, r: &Ray64, t: f64, face: usize) -> Hit64<'_> {
        let (n, d) = self.faces[face];
        let q = r.origin + t * r.direction;
        let point = q - (n.dot(q - self.center) - d) * n;
        let (a, b) = n.any_orthonormal_pair();
        let rel = point - (self.center + d * n);
        Hit64 {
            t,
            point,
            normal: n,
            material: self.surface.pick(rel.dot(a), rel.dot(b)),
            error: POINT_ERROR_ULPS
                * (point.abs().max_element() + self.center.abs().max_element() + d.abs()),
        }
    }
}

pub(super) fn transmits(m: &Material64) -> bool {
    m.kst > 0.0 && m.fst != Fresnel64::Constant(Rgb64::BLACK)
}

/// kst·Fst of a shadow ray crossing a transmissive occluder, vacuum outside.
pub(super) fn shadow_filter(m: &Material64, cos: f64, entering: bool) -> Rgb64 {
    let (a, b) = if entering { (1.0, m.ior) } else { (m.ior, 1.0) };
    m.fst.transmittance(cos, a, b) * m.kst
}

/// Moves `p` off the surface to the side of `n` by the hit's error bound.
pub(super) fn offset(p: DVec3, n: DVec3, error: f64) -> DVec3 {
    p + (2.0 * error * n.abs().element_sum()) * n
}

impl Scene64 {
    pub(super) fn intersect(&self, ray: &Ray64) -> Option<Hit64<'_>> {
        let mut best: Option<(f64, usize)> = None;
        let mut r = *ray;
        for (i, s) in self.shapes.iter().enumerate() {
            if let Some(t) = s.intersect(&r) {
                best = Some((t, i));
                r.t_max = t;
            }
        }
        let mut solid: Option<(f64, usize, usize)> = None;
        for (i, s) in self.solids.iter().enumerate() {
            if let Some((t, face)) = s.intersect(&r) {
                solid = Some((t, i, face));
                r.t_max = t;
            }
        }
        if let Some((t, i, face)) = solid {
            return Some(self.solids[i].hit(ray, t, face));
        }
        best.map(|(t, i)| self.shapes[i].hit(ray, t))
    }

    /// The list scene's occlusion query, in f64.
    pub(super) fn occlusion(&self, ray: &Ray64) -> Rgb64 {
        let mut tr = Rgb64::WHITE;
        for s in &self.shapes {
            let m = s.surface().any();
            if !transmits(m) {
                if s.intersect(ray).is_some() {
                    return Rgb64::BLACK;
                }
                continue;
            }
            match s {
                Shape64::Sphere(sp) => {
                    let Some((t0, t1)) = sphere_roots(sp, ray) else {
                        continue;
                    };
                    let (a, b) = (t0.max(0.0), t1.min(ray.t_max));
                    if !(b > a) {
                        continue;
                    }
                    for t in [t0, t1] {
                        if t > 0.0 && t < ray.t_max {
                            let n =
                                (ray.origin + t * ray.direction - sp.center).normalize_or_zero();
                            let cos = n.dot(ray.direction);
                            tr = tr * shadow_filter(m, cos, cos < 0.0);
                        }
                    }
                    tr = tr * m.tt.eval(b - a);
                }
                Shape64::Plane(p) => {
                    if s.intersect(ray).is_some() {
                        let cos = p.normal.dot(ray.direction);
                        tr = tr * shadow_filter(m, cos, cos < 0.0);
                    }
                }
            }
        }
        for s in &self.solids {
            let m = s.surface.any();
            if !transmits(m) {
                if s.intersect(ray).is_some() {
                    return Rgb64::BLACK;
                }
                continue;
            }
            let Some((near, entered, far, left)) = s.clip(ray) else {
                continue;
            };
            let (a, b) = (near.max(0.0), far.min(ray.t_max));
            if !(b > a) {
                continue;
            }
            for (t, face) in [(near, entered), (far, left)] {
                if t > 0.0 && t < ray.t_max {
                    let cos = s.faces[face].0.dot(ray.direction);
                    tr = tr * shadow_filter(m, cos, cos < 0.0);
                }
            }
            tr = tr * m.tt.eval(b - a);
        }
        tr
    }
}
