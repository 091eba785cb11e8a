//! The f64 vector and optics helpers: the half vector, the mirror and Snell directions, Hall's
//! transmission half vector H' and the facing rule.

use glam::DVec3;

/// Relative index tolerance of [`transmission_half_vector`]: `|β − 1|` below it is
/// index-matched (the f32 path's `INDEX_MATCH_TOLERANCE`, restated in f64).
pub const INDEX_MATCH_TOLERANCE: f64 = 1e-4;

pub(super) fn good_index(eta: f64) -> bool {
    eta > 0.0 && eta.is_finite()
}

/// Returns the half vector (L + V)/|L + V|, or zero when `l = −v` (or the sum is not finite).
#[must_use]
pub fn half_vector(v: DVec3, l: DVec3) -> DVec3 {
    let s = l + v;
    let len = s.length();
    if len > 0.0 && len.is_finite() {
        s / len
    } else {
        DVec3::ZERO
    }
}

/// Returns the mirror direction R = 2(N·V)N − V, computed as V minus twice its component
/// tangential to `n`. `n` must be unit length.
#[must_use]
pub fn reflect(v: DVec3, n: DVec3) -> DVec3 {
    let tangential = v - v.dot(n) * n;
    v - 2.0 * tangential
}

/// Returns the sine squared of the transmitted angle for a viewer direction `v` (either side of
/// `n`) crossing from `eta_i` into `eta_t`: |η_i/η_t · tangential part of V|².
#[must_use]
pub fn sin2_transmitted(v: DVec3, n: DVec3, eta_i: f64, eta_t: f64) -> f64 {
    let tangential = v - v.dot(n) * n;
    (eta_i / eta_t) * (eta_i / eta_t) * tangential.length_squared()
}

/// Returns the Snell transmission direction for a viewer direction `v` in `eta_i` crossing into
/// `eta_t`, `v` on either side of `n`; `None` under TIR (sin²θ_t ≥ 1), for an index that is not
/// positive and finite, or for non-finite input; exactly `-v` when `eta_i == eta_t`.
///
/// The incident ray travels along −V. Its tangential part, scaled by η_i/η_t, is the transmitted
/// tangential part (Snell); the normal part has length sqrt(1 − sin²θ_t) and points to the far
/// side.
#[must_use]
pub fn refract(v: DVec3, n: DVec3, eta_i: f64, eta_t: f64) -> Option<DVec3> {
    if !good_index(eta_i) || !good_index(eta_t) || !v.is_finite() || !n.is_finite() {
        return None;
    }
    if eta_i == eta_t {
        return Some(-v);
    }
    // Normal on the viewer's side.
    let ns = if v.dot(n) >= 0.0 { n } else { -n };
    let d = -v; // the incident ray's direction of travel
    let d_tan = d - d.dot(ns) * ns;
    let t_tan = d_tan * (eta_i / eta_t);
    let sin2_t = t_tan.length_squared();
    if sin2_t >= 1.0 {
        return None;
    }
    Some(t_tan - (1.0 - sin2_t).sqrt() * ns)
}

/// Returns the transmission half vector H' by Hall's form (V + βL)/(β − 1), β = η_l/η_v,
/// normalized; `v` in `eta_v`, `l` toward a light in `eta_l` seen through the surface.
///
/// `None` when `|β − 1| <` [`INDEX_MATCH_TOLERANCE`], when an index is not positive and finite,
/// when the sum is degenerate, or unless `H'·l > 0` and `H'·v < 0`.
#[must_use]
pub fn transmission_half_vector(v: DVec3, l: DVec3, eta_v: f64, eta_l: f64) -> Option<DVec3> {
    if !good_index(eta_v) || !good_index(eta_l) {
        return None;
    }
    let beta = eta_l / eta_v;
    if !((beta - 1.0).abs() >= INDEX_MATCH_TOLERANCE) {
        return None;
    }
    let h = (v + beta * l) / (beta - 1.0);
    let len = h.length();
    if !(len > 0.0 && len.is_finite()) {
        return None;
    }
    let h = h / len;
    if h.dot(l) > 0.0 && h.dot(v) < 0.0 {
        Some(h)
    } else {
        None
    }
}

/// Returns `(n, eta_v, eta_t)` for a viewer direction `v` at a surface of outward normal
/// `n_outward`: `n` flipped toward the viewer and the indices swapped when the viewer is inside.
#[must_use]
pub fn facing(v: DVec3, n_outward: DVec3, eta_outside: f64, eta_inside: f64) -> (DVec3, f64, f64) {
    if v.dot(n_outward) >= 0.0 {
        (n_outward, eta_outside, eta_inside)
    } else {
        (-n_outward, eta_inside, eta_outside)
    }
}
