//! The shading terms in f64: the highlight lobes, one light's three terms and their sums over
//! lights, the two ray weights and the from-other-surfaces terms, the ambient term, and
//! [`Terms64`] with [`shade_local`].

use super::color::Rgb64;
use super::material::Material64;
use super::optics::{half_vector, reflect, refract, transmission_half_vector};
use crate::material::{SpecularLobe, TransmissionLobe};
use glam::DVec3;

/// Returns x^n for a lobe cosine x clamped to \[0, 1\] (NaN to 0), as exp(n ln x):
/// 1 for `n ≤ 0` or NaN `n` (a flat lobe), and for `n = ∞` 1 at x ≥ 1, 0 below.
#[must_use]
pub fn specular_power(x: f64, n: f64) -> f64 {
    if !(n > 0.0) {
        return 1.0;
    }
    let x = if x >= 1.0 {
        1.0
    } else if x > 0.0 {
        x
    } else {
        0.0
    };
    if x == 1.0 {
        1.0
    } else if x == 0.0 || n == f64::INFINITY {
        0.0
    } else {
        (n * x.ln()).exp()
    }
}

/// Returns the reflected-highlight lobe for a light `l` on the viewer's side and the cosine at
/// which Fsr is evaluated: `((N·H)^n, L·H)` for [`SpecularLobe::HalfVector`],
/// `((R_L·V)^n, L·H)` for [`SpecularLobe::Phong`] (R_L the light's mirror direction).
#[must_use]
pub fn reflection_lobe(m: &Material64, n: DVec3, v: DVec3, l: DVec3) -> (f64, f64) {
    let h = half_vector(v, l);
    let x = match m.specular_lobe {
        SpecularLobe::HalfVector => n.dot(h),
        SpecularLobe::Phong => reflect(l, n).dot(v),
    };
    (specular_power(x, m.n), l.dot(h))
}

/// Returns the transmitted-highlight lobe for a light `l` on the far side and the cosine at which
/// Fst is evaluated, or `None` when there is none: `((−N·H')^n', L·H')` for
/// [`TransmissionLobe::HalfVector`] (no H', no highlight), `((T·L)^n', |N·L|)` for
/// [`TransmissionLobe::Phong`] (T the refracted view direction; none under TIR).
#[must_use]
pub fn transmission_lobe(
    m: &Material64,
    n: DVec3,
    v: DVec3,
    eta_v: f64,
    eta_t: f64,
    l: DVec3,
) -> Option<(f64, f64)> {
    match m.transmission_lobe {
        TransmissionLobe::HalfVector => {
            let h = transmission_half_vector(v, l, eta_v, eta_t)?;
            Some((specular_power(-n.dot(h), m.n_t), l.dot(h)))
        }
        TransmissionLobe::Phong => {
            let t = refract(v, n, eta_v, eta_t)?;
            Some((specular_power(t.dot(l), m.n_t), n.dot(l).abs()))
        }
    }
}

/// One light's share of the three light terms.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LightTerms64 {
    /// ksr Il Fsr(L·H) lobe: nonzero only for `N·L > 0`.
    pub specular_reflection: Rgb64,
    /// kst Il Fst(L·H') lobe': nonzero only for `N·L < 0`, light travelling `eta_t → eta_v`.
    pub specular_transmission: Rgb64,
    /// kdr Il Fdr N·L: nonzero only for `N·L > 0`.
    pub diffuse: Rgb64,
}

/// Returns one light's three terms: light `l` (unit, toward the light) of intensity `il`, at a
/// point with `n` facing the viewer `v`, indices `eta_v` (viewer's side) and `eta_t` (far side).
/// Lights with `N·L = 0` contribute nothing.
#[must_use]
pub fn light_terms(
    m: &Material64,
    n: DVec3,
    v: DVec3,
    eta_v: f64,
    eta_t: f64,
    l: DVec3,
    il: Rgb64,
) -> LightTerms64 {
    let mut out = LightTerms64::default();
    let n_dot_l = n.dot(l);
    if n_dot_l > 0.0 {
        out.diffuse = il * m.fdr * (m.kdr * n_dot_l.min(1.0));
        let (lobe, cos_f) = reflection_lobe(m, n, v, l);
        out.specular_reflection = il * m.fsr.reflectance(cos_f, eta_v, eta_t) * (m.ksr * lobe);
    } else if n_dot_l < 0.0
        && let Some((lobe, cos_f)) = transmission_lobe(m, n, v, eta_v, eta_t, l)
    {
        // The light crosses from the far side (eta_t) to the viewer's (eta_v).
        out.specular_transmission = il * m.fst.transmittance(cos_f, eta_t, eta_v) * (m.kst * lobe);
    }
    out
}

/// Returns ksr Σj Ilj Fsr(L·H) lobe_j over the lights on the viewer's side (`N·L > 0`).
/// Each light is `(l, intensity)`.
#[must_use]
pub fn specular_reflection_from_lights(
    m: &Material64,
    n: DVec3,
    v: DVec3,
    eta_v: f64,
    eta_t: f64,
    lights: &[(DVec3, Rgb64)],
) -> Rgb64 {
    let mut sum = Rgb64::BLACK;
    for &(l, il) in lights {
        sum += light_terms(m, n, v, eta_v, eta_t, l, il).specular_reflection;
    }
    sum
}

/// Returns kst Σj Ilj Fst(L·H') lobe'_j over the lights on the far side (`N·L < 0`).
#[must_use]
pub fn specular_transmission_from_lights(
    m: &Material64,
    n: DVec3,
    v: DVec3,
    eta_v: f64,
    eta_t: f64,
    lights: &[(DVec3, Rgb64)],
) -> Rgb64 {
    let mut sum = Rgb64::BLACK;
    for &(l, il) in lights {
        sum += light_terms(m, n, v, eta_v, eta_t, l, il).specular_transmission;
    }
    sum
}

/// Returns kdr Σj Ilj Fdr (N·Lj) over the lights on the viewer's side.
#[must_use]
pub fn diffuse_reflection_from_lights(
    m: &Material64,
    n: DVec3,
    lights: &[(DVec3, Rgb64)],
) -> Rgb64 {
    let mut sum = Rgb64::BLACK;
    for &(l, il) in lights {
        let c = n.dot(l);
        if c > 0.0 {
            sum += il * m.fdr * (m.kdr * c.min(1.0));
        }
    }
    sum
}

/// Returns true when the view ray is totally internally reflected (or an index is invalid):
/// the shared TIR predicate of the two ray weights.
fn view_tir(n: DVec3, v: DVec3, eta_v: f64, eta_t: f64) -> bool {
    refract(v, n, eta_v, eta_t).is_none()
}

/// Returns the mirror ray's weight ksr·Fsr(N·V), plus kst·Fst(N·V) under total internal
/// reflection of the view ray (the transmitted share moves to the reflected ray).
#[must_use]
pub fn reflection_weight(m: &Material64, n: DVec3, v: DVec3, eta_v: f64, eta_t: f64) -> Rgb64 {
    let c = n.dot(v);
    let mut w = m.fsr.reflectance(c, eta_v, eta_t) * m.ksr;
    if view_tir(n, v, eta_v, eta_t) {
        w += m.fst.transmittance(c, eta_v, eta_t) * m.kst;
    }
    w
}

/// Returns the refracted ray's weight kst·Fst(N·V), black under total internal reflection.
#[must_use]
pub fn transmission_weight(m: &Material64, n: DVec3, v: DVec3, eta_v: f64, eta_t: f64) -> Rgb64 {
    if view_tir(n, v, eta_v, eta_t) {
        return Rgb64::BLACK;
    }
    m.fst.transmittance(n.dot(v), eta_v, eta_t) * m.kst
}

/// Returns ksr Isr Fsr(N·V) Tr^Dsr (with the TIR rule of [`reflection_weight`]): `isr` arrives
/// along the mirror ray after a segment of length `dsr`.
#[must_use]
pub fn specular_reflection_from_surfaces(
    m: &Material64,
    n: DVec3,
    v: DVec3,
    eta_v: f64,
    eta_t: f64,
    isr: Rgb64,
    dsr: f64,
) -> Rgb64 {
    reflection_weight(m, n, v, eta_v, eta_t) * isr * m.tr.eval(dsr)
}

/// Returns kst Ist Fst(N·V) Tt^Dst, black under TIR: `ist` arrives along the refracted ray after
/// a segment of length `dst`.
#[must_use]
pub fn specular_transmission_from_surfaces(
    m: &Material64,
    n: DVec3,
    v: DVec3,
    eta_v: f64,
    eta_t: f64,
    ist: Rgb64,
    dst: f64,
) -> Rgb64 {
    transmission_weight(m, n, v, eta_v, eta_t) * ist * m.tt.eval(dst)
}

/// Returns kdr Ia Fdr.
#[must_use]
pub fn ambient(m: &Material64, ia: Rgb64) -> Rgb64 {
    ia * m.fdr * m.kdr
}

/// The six terms in f64, each weighted by its coefficient.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Terms64 {
    /// ksr Σ Il Fsr (N·H)^n.
    pub specular_reflection_lights: Rgb64,
    /// kst Σ Il Fst (−N·H')^n'.
    pub specular_transmission_lights: Rgb64,
    /// kdr Σ Il Fdr (N·L).
    pub diffuse_lights: Rgb64,
    /// ksr Isr Fsr Tr^D.
    pub specular_reflection_surfaces: Rgb64,
    /// kst Ist Fst Tt^D.
    pub specular_transmission_surfaces: Rgb64,
    /// kdr Ia Fdr.
    pub ambient: Rgb64,
}

impl Terms64 {
    /// Returns the terms in the order of `hall::Terms::NAMES`.
    #[must_use]
    pub fn to_array(&self) -> [Rgb64; 6] {
        [
            self.specular_reflection_lights,
            self.specular_transmission_lights,
            self.diffuse_lights,
            self.specular_reflection_surfaces,
            self.specular_transmission_surfaces,
            self.ambient,
        ]
    }

    /// Returns the sum of the six terms.
    #[must_use]
    pub fn total(&self) -> Rgb64 {
        self.to_array().into_iter().fold(Rgb64::BLACK, |a, b| a + b)
    }
}

/// Returns a point's local terms: the three light terms summed over `lights` (each `(l, Il)`,
/// with any shadow transmittance already in Il) and the ambient term; the two
/// from-other-surfaces terms are black.
#[must_use]
pub fn shade_local(
    m: &Material64,
    n: DVec3,
    v: DVec3,
    eta_v: f64,
    eta_t: f64,
    lights: &[(DVec3, Rgb64)],
    ia: Rgb64,
) -> Terms64 {
    let mut t = Terms64 {
        ambient: ambient(m, ia),
        ..Terms64::default()
    };
    for &(l, il) in lights {
        let lt = light_terms(m, n, v, eta_v, eta_t, l, il);
        t.specular_reflection_lights += lt.specular_reflection;
        t.specular_transmission_lights += lt.specular_transmission;
        t.diffuse_lights += lt.diffuse;
    }
    t
}
