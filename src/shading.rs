//! The Hall shading equation, one function per term.
//!
//! ```text
//! I(λ) = ksr Σj Ilj Fsr(L·H) (N·Hj)^n       specular_reflection_from_lights
//!      + kst Σj Ilj Fst(L·H') (−N·H'j)^n'   specular_transmission_from_lights
//!      + kdr Σj Ilj Fdr (N·Lj)               diffuse_reflection_from_lights
//!      + ksr Isr Fsr(N·V) Tr^Dsr              specular_reflection_from_surfaces
//!      + kst Ist Fst(N·V) Tt^Dst              specular_transmission_from_surfaces
//!      + kdr Ia Fdr                           ambient
//! ```
//!
//! **Conventions.** [`ShadingGeometry`] carries N facing the viewer (`N·V ≥ 0`), V toward the
//! viewer, and the indices on the two sides. Every direction points away from the surface and
//! must be unit length. Reflection terms count only lights on the viewer's side (`N·L > 0`);
//! transmission terms only lights on the far side (`N·L < 0`), seen through the surface. A light
//! exactly in the tangent plane contributes nothing. Lights arrive as [`LightSample`]s whose
//! intensity already includes falloff and shadow transmittance.
//!
//! **Work follows need.** A term whose coefficient is zero (or whose Fresnel or color is a
//! constant black) returns black before touching a vector.
//!
//! **Edge cases.** Every lobe is clamped at zero before the power, so a lobe is never negative
//! and never NaN from finite input; exponent 0 gives a flat lobe of 1 over the lit hemisphere,
//! a huge exponent a lobe that is 0 except exactly at its peak.

use crate::attenuation::Attenuation;
use crate::color::Rgb;
use crate::light::LightSample;
use crate::material::{Material, SpecularLobe, TransmissionLobe};
use crate::optics::{half_vector, reflect, refract, transmission_half_vector};
use glam::Vec3;

/// The local frame of a shading point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadingGeometry {
    /// Unit shading normal, flipped to face the viewer (`n·v ≥ 0`).
    pub n: Vec3,
    /// Unit vector toward the viewer (the negated incoming ray direction).
    pub v: Vec3,
    /// Refractive index of the medium on the viewer's side.
    pub eta_v: f32,
    /// Refractive index of the medium on the far side (the material's inside when the viewer is
    /// outside, the surrounding medium when the viewer is inside).
    pub eta_t: f32,
}

impl ShadingGeometry {
    /// Returns the geometry for viewer direction `v` at a surface with outward unit normal
    /// `n_outward`, a material inside of index `eta_inside` and an outside of index
    /// `eta_outside`: flips N toward the viewer and swaps the indices when the viewer is inside.
    #[must_use]
    pub fn facing(v: Vec3, n_outward: Vec3, eta_outside: f32, eta_inside: f32) -> Self {
        if n_outward.dot(v) >= 0.0 {
            Self {
                n: n_outward,
                v,
                eta_v: eta_outside,
                eta_t: eta_inside,
            }
        } else {
            Self {
                n: -n_outward,
                v,
                eta_v: eta_inside,
                eta_t: eta_outside,
            }
        }
    }
}

/// The six terms of the equation kept apart, each already weighted by its coefficient.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Terms {
    /// ksr Σ Il Fsr (N·H)^n: highlights of lights on the viewer's side.
    pub specular_reflection_lights: Rgb,
    /// kst Σ Il Fst (−N·H')^n': highlights of lights seen through the surface.
    pub specular_transmission_lights: Rgb,
    /// kdr Σ Il Fdr (N·L): Lambertian light.
    pub diffuse_lights: Rgb,
    /// ksr Isr Fsr Tr^D: the mirror image of other surfaces.
    pub specular_reflection_surfaces: Rgb,
    /// kst Ist Fst Tt^D: other surfaces seen through this one.
    pub specular_transmission_surfaces: Rgb,
    /// kdr Ia Fdr: ambient light.
    pub ambient: Rgb,
}

impl Terms {
    /// The terms' names in the order of [`Terms::to_array`], for file names and labels.
    pub const NAMES: [&'static str; 6] = [
        "specular_reflection_lights",
        "specular_transmission_lights",
        "diffuse_lights",
        "specular_reflection_surfaces",
        "specular_transmission_surfaces",
        "ambient",
    ];

    /// Returns the sum of the six terms: the intensity I.
    #[inline]
    #[must_use]
    pub fn total(&self) -> Rgb {
        self.specular_reflection_lights
            + self.specular_transmission_lights
            + self.diffuse_lights
            + self.specular_reflection_surfaces
            + self.specular_transmission_surfaces
            + self.ambient
    }

    /// Returns the terms in the order of [`Terms::NAMES`].
    #[inline]
    #[must_use]
    pub fn to_array(&self) -> [Rgb; 6] {
        [
            self.specular_reflection_lights,
            self.specular_transmission_lights,
            self.diffuse_lights,
            self.specular_reflection_surfaces,
            self.specular_transmission_surfaces,
            self.ambient,
        ]
    }

    /// Returns the terms from an array in the order of [`Terms::NAMES`].
    #[inline]
    #[must_use]
    pub fn from_array(a: [Rgb; 6]) -> Self {
        Self {
            specular_reflection_lights: a[0],
            specular_transmission_lights: a[1],
            diffuse_lights: a[2],
            specular_reflection_surfaces: a[3],
            specular_transmission_surfaces: a[4],
            ambient: a[5],
        }
    }

    /// Returns every term multiplied by the color `w` (a path weight).
    #[inline]
    #[must_use]
    pub fn scaled(&self, w: Rgb) -> Self {
        Self::from_array(self.to_array().map(|t| t * w))
    }

    /// Adds `other` term by term.
    #[inline]
    pub fn accumulate(&mut self, other: &Self) {
        let mut a = self.to_array();
        for (x, y) in a.iter_mut().zip(other.to_array()) {
            *x += y;
        }
        *self = Self::from_array(a);
    }
}

/// The three light-driven terms for one light.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LightTerms {
    /// This light's share of the specular reflection term.
    pub specular_reflection: Rgb,
    /// This light's share of the specular transmission term.
    pub specular_transmission: Rgb,
    /// This light's share of the diffuse term.
    pub diffuse: Rgb,
}

/// Returns x^n for a lobe value x, with x clamped to \[0, 1\] first (NaN becomes 0).
///
/// `n = 0` gives 1 for every x, including 0 (a flat lobe: callers gate on the hemisphere);
/// `n = ∞` gives 1 at x = 1 and 0 elsewhere; negative or NaN `n` is treated as 0.
#[inline]
#[must_use]
pub fn specular_power(x: f32, n: f32) -> f32 {
    let x = x.max(0.0).min(1.0);
    if !(n > 0.0) {
        return 1.0;
    }
    x.powf(n)
}

/// Returns the reflected-highlight lobe of `m` for a light in direction `l` on the viewer's
/// side: (N·H)^n or Phong's (R·V)^n, clamped at 0. The second value is the cosine L·H at which
/// Fsr is evaluated (for both lobes, as in Hall's code).
#[inline]
fn reflection_lobe(m: &Material, g: &ShadingGeometry, l: Vec3) -> (f32, f32) {
    match m.specular_lobe {
        SpecularLobe::HalfVector => {
            let h = half_vector(g.v, l);
            (specular_power(g.n.dot(h), m.n), l.dot(h))
        }
        SpecularLobe::Phong => {
            let r = reflect(l, g.n);
            (specular_power(r.dot(g.v), m.n), l.dot(half_vector(g.v, l)))
        }
    }
}

/// Returns the transmitted-highlight lobe of `m` for a light in direction `l` on the far side,
/// and the cosine at which Fst is evaluated (L·H'; for the Phong-like lobe, which has no facet,
/// |N·L|, which equals L·H' at the lobe's peak), or `None` when there is no transmitted highlight.
#[inline]
fn transmission_lobe(m: &Material, g: &ShadingGeometry, l: Vec3) -> Option<(f32, f32)> {
    match m.transmission_lobe {
        TransmissionLobe::HalfVector => {
            let h = transmission_half_vector(g.v, l, g.eta_v, g.eta_t)?;
            Some((specular_power(-g.n.dot(h), m.n_t), l.dot(h)))
        }
        TransmissionLobe::Phong => {
            let t = refract(g.v, g.n, g.eta_v, g.eta_t)?;
            Some((specular_power(t.dot(l), m.n_t), -g.n.dot(l)))
        }
    }
}

/// Returns one light's three terms at a point: the kernel the sums and the ray tree share.
///
/// Lights with `N·L > 0` give the reflection terms, lights with `N·L < 0` the transmission term.
#[inline]
#[must_use]
pub fn light_terms(m: &Material, g: &ShadingGeometry, light: &LightSample) -> LightTerms {
    let mut out = LightTerms::default();
    if light.intensity.is_black() {
        return out;
    }
    let n_dot_l = g.n.dot(light.l);
    if n_dot_l > 0.0 {
        if m.diffuse() {
            out.diffuse = light.intensity * m.fdr * (m.kdr * n_dot_l.min(1.0));
        }
        if m.reflects() {
            let (lobe, cos_f) = reflection_lobe(m, g, light.l);
            if lobe > 0.0 {
                let f = m.fsr.reflectance(cos_f, g.eta_v, g.eta_t);
                out.specular_reflection = light.intensity * f * (m.ksr * lobe);
            }
        }
    } else if n_dot_l < 0.0
        && m.transmits()
        && let Some((lobe, cos_f)) = transmission_lobe(m, g, light.l)
        && lobe > 0.0
    {
        // The light travels from its side (eta_t) toward the viewer's (eta_v).
        let f = m.fst.transmittance(cos_f, g.eta_t, g.eta_v);
        out.specular_transmission = light.intensity * f * (m.kst * lobe);
    }
    out
}

/// Returns ksr Σj Ilj Fsr(L·H) (N·Hj)^n: the highlights of lights on the viewer's side.
#[must_use]
pub fn specular_reflection_from_lights(
    m: &Material,
    g: &ShadingGeometry,
    lights: &[LightSample],
) -> Rgb {
    if !m.reflects() {
        return Rgb::BLACK;
    }
    let mut sum = Rgb::BLACK;
    for s in lights {
        if g.n.dot(s.l) > 0.0 && !s.intensity.is_black() {
            let (lobe, cos_f) = reflection_lobe(m, g, s.l);
            if lobe > 0.0 {
                sum += s.intensity * m.fsr.reflectance(cos_f, g.eta_v, g.eta_t) * lobe;
            }
        }
    }
    sum * m.ksr
}

/// Returns kst Σj Ilj Fst(L·H') (−N·H'j)^n': the highlights of lights seen through the
/// surface (lights on the far side).
#[must_use]
pub fn specular_transmission_from_lights(
    m: &Material,
    g: &ShadingGeometry,
    lights: &[LightSample],
) -> Rgb {
    if !m.transmits() {
        return Rgb::BLACK;
    }
    let mut sum = Rgb::BLACK;
    for s in lights {
        if g.n.dot(s.l) < 0.0
            && !s.intensity.is_black()
            && let Some((lobe, cos_f)) = transmission_lobe(m, g, s.l)
            && lobe > 0.0
        {
            sum += s.intensity * m.fst.transmittance(cos_f, g.eta_t, g.eta_v) * lobe;
        }
    }
    sum * m.kst
}

/// Returns kdr Σj Ilj Fdr (N·Lj): Lambertian light from lights on the viewer's side.
#[must_use]
pub fn diffuse_reflection_from_lights(
    m: &Material,
    g: &ShadingGeometry,
    lights: &[LightSample],
) -> Rgb {
    if !m.diffuse() {
        return Rgb::BLACK;
    }
    let mut sum = Rgb::BLACK;
    for s in lights {
        let c = g.n.dot(s.l);
        if c > 0.0 {
            sum += s.intensity * c.min(1.0);
        }
    }
    sum * m.fdr * m.kdr
}

/// Returns the weight ksr·Fsr(N·V) of the mirror ray: what multiplies the radiance it brings.
///
/// Under total internal reflection (no transmitted ray, decided by the same predicate as
/// [`refract`]) the reflected ray also carries the transmitted share: ksr·Fsr + kst·Fst.
#[inline]
#[must_use]
pub fn reflection_weight(m: &Material, g: &ShadingGeometry) -> Rgb {
    let cos_v = g.n.dot(g.v);
    let mut w = if m.reflects() {
        m.fsr.reflectance(cos_v, g.eta_v, g.eta_t) * m.ksr
    } else {
        Rgb::BLACK
    };
    if m.transmits() && refract(g.v, g.n, g.eta_v, g.eta_t).is_none() {
        w += m.fst.transmittance(cos_v, g.eta_v, g.eta_t) * m.kst;
    }
    w
}

/// Returns the weight kst·Fst(N·V) of the refracted ray, or black when the material does not
/// transmit or under total internal reflection.
#[inline]
#[must_use]
pub fn transmission_weight(m: &Material, g: &ShadingGeometry) -> Rgb {
    if !m.transmits() || refract(g.v, g.n, g.eta_v, g.eta_t).is_none() {
        return Rgb::BLACK;
    }
    m.fst.transmittance(g.n.dot(g.v), g.eta_v, g.eta_t) * m.kst
}

/// Returns ksr Isr Fsr(N·V) Tr^Dsr: the mirror image of other surfaces.
///
/// `isr` is the intensity arriving along the mirror direction and `dsr` the length of that
/// segment (∞ when the ray escaped). Under total internal reflection the weight also carries the
/// transmitted share, as [`reflection_weight`] says.
#[must_use]
pub fn specular_reflection_from_surfaces(
    m: &Material,
    g: &ShadingGeometry,
    isr: Rgb,
    dsr: f32,
) -> Rgb {
    let w = reflection_weight(m, g);
    if w.is_black() || isr.is_black() {
        return Rgb::BLACK;
    }
    w * isr * attenuate(&m.tr, dsr)
}

/// Returns kst Ist Fst(N·V) Tt^Dst: other surfaces seen through this one.
///
/// `ist` is the intensity arriving along the refracted direction and `dst` the length of that
/// segment inside the material. Black under total internal reflection.
#[must_use]
pub fn specular_transmission_from_surfaces(
    m: &Material,
    g: &ShadingGeometry,
    ist: Rgb,
    dst: f32,
) -> Rgb {
    let w = transmission_weight(m, g);
    if w.is_black() || ist.is_black() {
        return Rgb::BLACK;
    }
    w * ist * attenuate(&m.tt, dst)
}

#[inline]
fn attenuate(a: &Attenuation, d: f32) -> Rgb {
    if matches!(a, Attenuation::None) {
        Rgb::WHITE
    } else {
        a.eval(d)
    }
}

/// Returns kdr Ia Fdr: the ambient term.
#[inline]
#[must_use]
pub fn ambient(m: &Material, ia: Rgb) -> Rgb {
    if !m.diffuse() {
        return Rgb::BLACK;
    }
    ia * m.fdr * m.kdr
}

/// Returns a point's local terms: the three light terms summed over `lights` and the ambient
/// term, with the two from-other-surfaces terms black (the ray tree fills those in).
///
/// Light j is scaled by `visibility[j]` (the shadow transmittance: 0 in shadow, 1 unshadowed,
/// a color behind a transmissive occluder); lights past the end of `visibility` are taken as
/// fully visible.
#[must_use]
pub fn shade_local(
    m: &Material,
    g: &ShadingGeometry,
    lights: &[LightSample],
    visibility: &[Rgb],
    ia: Rgb,
) -> Terms {
    let mut t = Terms {
        ambient: ambient(m, ia),
        ..Terms::default()
    };
    for (j, s) in lights.iter().enumerate() {
        let vis = visibility.get(j).copied().unwrap_or(Rgb::WHITE);
        let s = LightSample {
            intensity: s.intensity * vis,
            ..*s
        };
        let lt = light_terms(m, g, &s);
        t.specular_reflection_lights += lt.specular_reflection;
        t.specular_transmission_lights += lt.specular_transmission;
        t.diffuse_lights += lt.diffuse;
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn geo() -> ShadingGeometry {
        ShadingGeometry {
            n: Vec3::Z,
            v: Vec3::new(0.0, 0.6, 0.8),
            eta_v: 1.0,
            eta_t: 1.5,
        }
    }

    #[test]
    fn sums_agree_with_the_kernel() {
        let m = Material {
            kdr: 0.5,
            ..Material::glass()
        };
        let m = Material {
            fdr: Rgb::new(0.2, 0.4, 0.6),
            ..m
        };
        let g = geo();
        let lights = [
            LightSample {
                l: Vec3::new(0.0, -0.6, 0.8),
                distance: 1.0,
                intensity: Rgb::WHITE,
            },
            LightSample {
                l: refract(g.v, g.n, 1.0, 1.5).unwrap(),
                distance: 1.0,
                intensity: Rgb::new(1.0, 0.5, 0.25),
            },
        ];
        let t = shade_local(&m, &g, &lights, &[], Rgb::splat(0.1));
        let sr = specular_reflection_from_lights(&m, &g, &lights);
        let st = specular_transmission_from_lights(&m, &g, &lights);
        let d = diffuse_reflection_from_lights(&m, &g, &lights);
        for (a, b) in [
            (t.specular_reflection_lights, sr),
            (t.specular_transmission_lights, st),
            (t.diffuse_lights, d),
        ] {
            assert_relative_eq!(a.r, b.r, epsilon = 1e-6);
            assert_relative_eq!(a.g, b.g, epsilon = 1e-6);
            assert_relative_eq!(a.b, b.b, epsilon = 1e-6);
        }
        // The light on the refracted view ray sits at the transmitted lobe's peak.
        let ft = 1.0 - crate::fresnel::fresnel_dielectric(lights[1].l.dot(-g.n), 1.5, 1.0);
        assert_relative_eq!(st.r, ft, epsilon = 1e-4);
        // The mirror-direction light sits at the reflected lobe's peak.
        assert!(sr.r > 0.0);
    }

    #[test]
    fn zero_coefficients_do_nothing() {
        let m = Material::matte(Rgb::WHITE);
        let g = geo();
        let lights = [LightSample {
            l: Vec3::new(0.0, -0.6, 0.8),
            distance: 1.0,
            intensity: Rgb::WHITE,
        }];
        assert_eq!(specular_reflection_from_lights(&m, &g, &lights), Rgb::BLACK);
        assert_eq!(
            specular_transmission_from_lights(&m, &g, &lights),
            Rgb::BLACK
        );
        assert_eq!(transmission_weight(&m, &g), Rgb::BLACK);
        assert_eq!(reflection_weight(&m, &g), Rgb::BLACK);
    }

    #[test]
    fn tir_moves_the_transmitted_share_to_reflection() {
        // Viewer inside glass past the critical angle.
        let g = ShadingGeometry {
            n: Vec3::Z,
            v: Vec3::new(0.0, 0.8, 0.6),
            eta_v: 1.5,
            eta_t: 1.0,
        };
        let m = Material {
            fsr: crate::Fresnel::Constant(Rgb::splat(0.2)),
            fst: crate::Fresnel::Constant(Rgb::splat(0.8)),
            ..Material::glass()
        };
        assert_eq!(transmission_weight(&m, &g), Rgb::BLACK);
        assert_relative_eq!(reflection_weight(&m, &g).r, 1.0);
        let m = Material::glass();
        assert_eq!(reflection_weight(&m, &g), Rgb::WHITE);
    }

    #[test]
    fn facing_flips_and_swaps_from_inside() {
        let g = ShadingGeometry::facing(Vec3::new(0.0, 0.0, -1.0), Vec3::Z, 1.0, 1.5);
        assert_eq!(g.n, -Vec3::Z);
        assert_eq!((g.eta_v, g.eta_t), (1.5, 1.0));
    }
}
