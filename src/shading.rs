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
use crate::fresnel::Fresnel;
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
        // Field by field: the array round trip (to_array().map()) cost 5 % of a ray tree.
        Self {
            specular_reflection_lights: self.specular_reflection_lights * w,
            specular_transmission_lights: self.specular_transmission_lights * w,
            diffuse_lights: self.diffuse_lights * w,
            specular_reflection_surfaces: self.specular_reflection_surfaces * w,
            specular_transmission_surfaces: self.specular_transmission_surfaces * w,
            ambient: self.ambient * w,
        }
    }

    /// Adds `other` term by term.
    #[inline]
    pub fn accumulate(&mut self, other: &Self) {
        self.specular_reflection_lights += other.specular_reflection_lights;
        self.specular_transmission_lights += other.specular_transmission_lights;
        self.diffuse_lights += other.diffuse_lights;
        self.specular_reflection_surfaces += other.specular_reflection_surfaces;
        self.specular_transmission_surfaces += other.specular_transmission_surfaces;
        self.ambient += other.ambient;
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

/// Returns x^n for a lobe value x, with x clamped to \[0, 1\] first (NaN becomes 0), by
/// `powf`: [`PowerMethod::Powf`].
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
    if n * (1.0 - x) > POWF_ZERO_BEYOND {
        // x^n ≤ e^(−n(1−x)) (ln x ≤ x − 1) < e^−110 ≈ 1.7e−48, far below half the smallest
        // f32 subnormal (7.0e−46): powf would return 0 (tested bit for bit), so skip it. Most
        // of a sharp highlight's hemisphere takes this path.
        return 0.0;
    }
    x.powf(n)
}

/// Beyond this value of n·(1 − x), x^n is 0 in f32 and [`specular_power`] returns it without
/// calling `powf`.
const POWF_ZERO_BEYOND: f32 = 110.0;

/// How the Hall shader raises a lobe cosine to the highlight exponent: a choice of the
/// shader ([`crate::HallShader::power`]), not of the material, because it is an approximation
/// of one model, not a different model.
///
/// Every method clamps x to \[0, 1\] (NaN to 0), gives 1 for `n ≤ 0` or NaN `n` (the flat
/// lobe of [`specular_power`]), 1 at x = 1 and 0 at x = 0 for n > 0, and never NaN or a value
/// outside \[0, 1\]. Errors below are the largest absolute difference from the f64 oracle's
/// exp(n ln x) over x in \[0, 1\] (10⁵ points) for n in {1, 2, 5, 10, 50, 80, 300, 1000} and
/// non-integral 12.5, measured by `tests/power_methods.rs`; their costs are in
/// `benches/helpers.rs` (`specular_power/*`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum PowerMethod {
    /// `f32::powf`: [`specular_power`]. Measured error ≤ 3.0e-8 at every n (a quarter of an
    /// f32 ulp of 1).
    #[default]
    Powf,
    /// Exponentiation by squaring when n is an integer no larger than [`INTEGER_POWER_MAX`]
    /// (at most 2·log2(n) multiplies), `powf` otherwise: [`specular_power_integer`].
    /// Each squaring doubles the relative rounding error of the base, so the error grows like
    /// n · 1.5e-8: measured 1.1e-7 at n = 5, 1.6e-6 at 80, 4.8e-6 at 300, 1.5e-5 at 1000
    /// (far below 1/255); identical to `powf` for non-integral n.
    Integer,
    /// Schlick's (1994) rational approximation t / (n − n·t + t):
    /// [`specular_power_schlick`]. One division and no transcendental, but a different curve:
    /// it matches x^n at 0 and 1 and has heavier tails (the lobe is wider at half height).
    /// Measured error: 0 at n = 1, 0.090 at n = 2, 0.155 at 5, 0.179 at 10, 0.20 from n = 50
    /// on (the largest difference sits on the flank of the lobe).
    Schlick,
}

/// The largest exponent [`PowerMethod::Integer`] handles by squaring; larger or non-integral
/// exponents use `powf`.
pub const INTEGER_POWER_MAX: f32 = 4096.0;

/// Returns x^n by exponentiation by squaring when `n` is an integer in (0,
/// [`INTEGER_POWER_MAX`]\], by `powf` otherwise; x clamped to \[0, 1\] (NaN to 0), the edge
/// cases of [`specular_power`].
#[inline]
#[must_use]
pub fn specular_power_integer(x: f32, n: f32) -> f32 {
    let x = x.max(0.0).min(1.0);
    if !(n > 0.0) {
        return 1.0;
    }
    if n <= INTEGER_POWER_MAX && n == n.trunc() {
        let mut e = n as u32;
        let mut base = x;
        let mut acc = 1.0f32;
        while e > 0 {
            if e & 1 == 1 {
                acc *= base;
            }
            base *= base;
            e >>= 1;
        }
        return acc;
    }
    specular_power(x, n)
}

/// Returns Schlick's rational approximation of x^n, t / (n − n·t + t) with t = x clamped to
/// \[0, 1\] (NaN to 0), exact at t = 0 and t = 1 and for n = 1.
///
/// `n ≤ 0` or NaN gives 1 (the flat lobe, so the 0/0 of t = 0, n = 0 never arises); `n = ∞`
/// gives 1 at t = 1 and 0 elsewhere (the formula would give ∞/∞). For t in \[0, 1\] and
/// finite n > 0 the denominator n(1 − t) + t·1 is a convex combination of n and 1, so it is at
/// least min(n, 1) > 0: no division by zero, and the result lies in \[0, 1\].
#[inline]
#[must_use]
pub fn specular_power_schlick(x: f32, n: f32) -> f32 {
    let t = x.max(0.0).min(1.0);
    if !(n > 0.0) {
        return 1.0;
    }
    if n == f32::INFINITY {
        return if t == 1.0 { 1.0 } else { 0.0 };
    }
    t / (n - n * t + t)
}

/// Returns x^n by `method`: [`specular_power`], [`specular_power_integer`] or
/// [`specular_power_schlick`].
#[inline]
#[must_use]
pub fn specular_power_with(x: f32, n: f32, method: PowerMethod) -> f32 {
    match method {
        PowerMethod::Powf => specular_power(x, n),
        PowerMethod::Integer => specular_power_integer(x, n),
        PowerMethod::Schlick => specular_power_schlick(x, n),
    }
}

/// Returns the reflected-highlight lobe of `m` for a light in direction `l` on the viewer's
/// side: (N·H)^n or Phong's (R·V)^n, clamped at 0. The second value is the cosine L·H at which
/// Fsr is evaluated (for both lobes, as in Hall's code).
///
/// With `beyond` finite, a lobe with n·(1 − x) above it comes back as `instead` ([`CUT`] or 0,
/// [`power_or`]); [`f32::INFINITY`] gives the lobe always.
#[inline]
fn reflection_lobe(
    m: &Material,
    g: &ShadingGeometry,
    l: Vec3,
    p: PowerMethod,
    (beyond, instead): (f32, f32),
) -> (f32, f32) {
    match m.specular_lobe {
        SpecularLobe::HalfVector => {
            let h = half_vector(g.v, l);
            (power_or(g.n.dot(h), m.n, p, beyond, instead), l.dot(h))
        }
        SpecularLobe::Phong => {
            let r = reflect(l, g.n);
            // The half vector only gives Fsr its angle: skip it for a constant Fsr.
            let cos_f = if m.fsr.depends_on_angle() {
                l.dot(half_vector(g.v, l))
            } else {
                1.0
            };
            (power_or(r.dot(g.v), m.n, p, beyond, instead), cos_f)
        }
    }
}

/// Returns the transmitted-highlight lobe of `m` for a light in direction `l` on the far side,
/// and the cosine at which Fst is evaluated (L·H'; for the Phong-like lobe, which has no facet,
/// |N·L|, which equals L·H' at the lobe's peak), or `None` when there is no transmitted highlight.
/// `beyond` as for [`reflection_lobe`], with [`CUT`] in place of the lobe.
#[inline]
fn transmission_lobe(
    m: &Material,
    g: &ShadingGeometry,
    l: Vec3,
    p: PowerMethod,
    beyond: f32,
) -> Option<(f32, f32)> {
    match m.transmission_lobe {
        TransmissionLobe::HalfVector => {
            let h = transmission_half_vector(g.v, l, g.eta_v, g.eta_t)?;
            Some((power_or(-g.n.dot(h), m.n_t, p, beyond, CUT), l.dot(h)))
        }
        TransmissionLobe::Phong => {
            let t = refract(g.v, g.n, g.eta_v, g.eta_t)?;
            Some((power_or(t.dot(l), m.n_t, p, beyond, CUT), -g.n.dot(l)))
        }
    }
}

/// Returns one light's three terms at a point: the kernel the sums and the ray tree share.
///
/// Lights with `N·L > 0` give the reflection terms, lights with `N·L < 0` the transmission term.
#[inline]
#[must_use]
pub fn light_terms(m: &Material, g: &ShadingGeometry, light: &LightSample) -> LightTerms {
    light_terms_with(m, g, light, PowerMethod::Powf)
}

/// As [`light_terms`], with the highlight exponents taken by `power`.
#[inline(always)]
#[must_use]
pub fn light_terms_with(
    m: &Material,
    g: &ShadingGeometry,
    light: &LightSample,
    power: PowerMethod,
) -> LightTerms {
    // A floor of 0 cuts nothing: the compiler drops the cut's code.
    light_terms_or_cut(m, g, light, power, 0.0, false).unwrap_or_default()
}

/// [`light_terms_with`], or `None` when the light's only term is a highlight and its lobe alone
/// shows that the light's color c is below `floor` relative to its intensity I,
/// max_c(c) < `floor` · max_c(I), without evaluating the power or the Fresnel factor. A
/// `floor` of 0 (or one that is not a positive normal float) cuts nothing.
///
/// The highlight is k·F·x^n per channel of I, with k = ksr (or kst), F ≤ [`fresnel_bound`],
/// and x^n ≤ e^(−n(1−x)) (from ln x ≤ x − 1), so a lobe with n·(1 − x) beyond
/// [`cut_beyond`]`(k·F bound, floor)` puts the light below half the floor. Only the exact
/// powers ([`PowerMethod::Powf`], [`PowerMethod::Integer`]) are bounded that way, and only
/// lights whose color is the highlight alone: on the far side, or on the viewer's side of a
/// material with no diffuse term.
///
/// With `color_only` (for [`light_color_with`], which returns the sum of the terms), the same
/// bound also leaves out a reflected highlight too small to change the diffuse term it is
/// added to: where every channel of it is below half an ulp of that channel of the diffuse
/// term ([`negligible_beyond`]), the sum is the diffuse term, bit for bit, and the highlight
/// comes back as 0 without its power and Fresnel factor.
#[inline(always)]
fn light_terms_or_cut(
    m: &Material,
    g: &ShadingGeometry,
    light: &LightSample,
    power: PowerMethod,
    floor: f32,
    color_only: bool,
) -> Option<LightTerms> {
    let mut out = LightTerms::default();
    if light.intensity.is_black() {
        return Some(out);
    }
    let bounded = !matches!(power, PowerMethod::Schlick);
    // The cut's roundings are relative only where the light's level floor·max_c(I) is a
    // normal float with room to spare; below 2⁻¹⁰⁰ (a subnormal intensity, say) nothing is cut.
    let floor = if floor * light.intensity.max_channel() >= CUT_LEVEL_MIN {
        floor
    } else {
        0.0
    };
    let n_dot_l = g.n.dot(light.l);
    if n_dot_l > 0.0 {
        if m.diffuse() {
            out.diffuse = lambert(m, light.intensity, n_dot_l);
        }
        if m.reflects() {
            let kf = m.ksr * fresnel_bound(&m.fsr);
            let beyond = if !bounded {
                (f32::INFINITY, 0.0)
            } else if !m.diffuse() {
                (cut_beyond(kf, floor), CUT)
            } else if color_only {
                (negligible_beyond(m, kf, n_dot_l, out.diffuse), 0.0)
            } else {
                (f32::INFINITY, 0.0)
            };
            let (lobe, cos_f) = reflection_lobe(m, g, light.l, power, beyond);
            if lobe == CUT {
                return None;
            }
            if lobe > 0.0 {
                let f = m.fsr.reflectance(cos_f, g.eta_v, g.eta_t);
                out.specular_reflection = light.intensity.mul_nn(f).scale_nn(m.ksr * lobe);
            }
        }
    } else if n_dot_l < 0.0 && m.transmits() {
        let beyond = if bounded {
            cut_beyond(m.kst * fresnel_bound(&m.fst), floor)
        } else {
            f32::INFINITY
        };
        if let Some((lobe, cos_f)) = transmission_lobe(m, g, light.l, power, beyond) {
            if lobe == CUT {
                return None;
            }
            if lobe > 0.0 {
                // The light travels from its side (eta_t) toward the viewer's (eta_v).
                let f = m.fst.transmittance(cos_f, g.eta_t, g.eta_v);
                out.specular_transmission = light.intensity.mul_nn(f).scale_nn(m.kst * lobe);
            }
        }
    }
    Some(out)
}

/// What [`power_or`] returns for a cut lobe: no lobe value is negative.
const CUT: f32 = -1.0;

/// The smallest level, floor·max_c(I) for the cut and a diffuse channel for the shortcut of
/// [`negligible_beyond`], at which either leaves a highlight out (2⁻¹⁰⁰): far enough above the
/// subnormals that every rounding on the way is relative.
const CUT_LEVEL_MIN: f32 = 1.0 / 1_267_650_600_228_229_401_496_703_205_376.0;

/// [`specular_power_with`], or `instead` when n·(1 − x) (x clamped to \[0, 1\]) is above
/// `beyond` and x^n is not certainly 0 (n·(1 − x) at most 110, beyond which
/// [`specular_power`] returns 0 without calling `powf`; the integer power has no such limit,
/// and a lobe beyond it is left out in the same way). x^n ≤ e^(−n(1−x)) for every x in \[0, 1\] and n > 0, and the flat lobe
/// of n ≤ 0 (value 1) has n·(1 − x) ≤ 0, so a lobe left out is below e^(−`beyond`). NaN
/// n·(1 − x) (n = ∞ at x = 1) is never left out.
#[inline(always)]
fn power_or(x: f32, n: f32, method: PowerMethod, beyond: f32, instead: f32) -> f32 {
    let d = n * (1.0 - x.max(0.0).min(1.0));
    if d > beyond && !(d > POWF_ZERO_BEYOND) {
        return instead;
    }
    specular_power_with(x, n, method)
}

/// The n·(1 − x) beyond which a reflected highlight k·F·x^n·I (k·F ≤ `kf`) adds nothing, bit for
/// bit, to the diffuse term kdr·min(N·L, 1)·Fdr·I of material `m` it is summed with
/// (`n_dot_l` = N·L > 0): [`cut_beyond`]`(kf, q·2⁻²⁶)` with q = kdr·min(N·L, 1)·min_c Fdr, so
/// that every channel of the highlight is below I·q·2⁻²⁷, a quarter of the diffuse channel's
/// 2⁻²⁵ (which is below half its ulp): round to nearest then gives the diffuse channel
/// itself, with a factor 4 to spare for the roundings of both terms. Only where `diffuse`
/// (the computed term) is I·q to within those roundings: Fdr ≤ 1 (I·Fdr cannot overflow),
/// kdr·min(N·L, 1) ≤ 1, and every diffuse channel at least 2⁻¹⁰⁰ (then I·Fdr, at least as
/// large, did not underflow either); otherwise, and for a Fdr with a black channel,
/// [`f32::INFINITY`].
#[inline(always)]
fn negligible_beyond(m: &Material, kf: f32, n_dot_l: f32, diffuse: Rgb) -> f32 {
    let kn = m.kdr * n_dot_l.min(1.0);
    if !(m.fdr.max_channel() <= 1.0 && kn <= 1.0 && diffuse.min_channel() >= CUT_LEVEL_MIN) {
        return f32::INFINITY;
    }
    let q = kn * m.fdr.min_channel();
    cut_beyond(kf, q * (1.0 / 67_108_864.0))
}

/// The n·(1 − x) beyond which a highlight k·F·x^n with k·F ≤ `kf` is below half of `floor`:
/// ln 2 · (e(kf) + 2 − e(floor)), with e(v) the binary exponent of v (log₂ v lies in
/// \[e(v), e(v) + 1)), so that e^(−n(1−x)) · kf < 2^(e(floor) − 1) ≤ floor / 2. The spare
/// factor 2 covers the roundings of the shaded color and of the weight the tracer compares
/// with its light ε. [`f32::INFINITY`] (no cut) unless both are positive normal floats.
#[inline(always)]
fn cut_beyond(kf: f32, floor: f32) -> f32 {
    let normal = |v: f32| (f32::MIN_POSITIVE..=f32::MAX).contains(&v);
    if !(normal(kf) && normal(floor)) {
        return f32::INFINITY;
    }
    // The biased exponents: the bias cancels in the difference.
    let e = |v: f32| (v.to_bits() >> 23) as i32;
    std::f32::consts::LN_2 * (e(kf) + 2 - e(floor)) as f32
}

/// An upper bound of every channel of `f` at every angle: a constant's largest channel, 1 for
/// the formulas (each is clamped to \[0, 1\], and so is the transmittance 1 − F).
#[inline(always)]
fn fresnel_bound(f: &Fresnel) -> f32 {
    match f {
        Fresnel::Constant(c) => c.max_channel(),
        _ => 1.0,
    }
}

/// Returns one light's color at a point: the sum of [`light_terms_with`]'s three terms,
/// `(specular_reflection + specular_transmission) + diffuse`, bit for bit, without adding the
/// terms that the light's side makes zero (what the tracer's color-only path calls), and
/// without evaluating a reflected highlight that its lobe alone shows to be below half an ulp
/// of every channel of the diffuse term (the tail of a plastic's highlight: then the sum is
/// the diffuse term, bit for bit; for the exact powers, and a Fdr of at most 1).
#[inline]
#[must_use]
pub fn light_color_with(
    m: &Material,
    g: &ShadingGeometry,
    light: &LightSample,
    power: PowerMethod,
) -> Rgb {
    // A color-only evaluation: a highlight below half an ulp of the diffuse term is left out.
    let t = light_terms_or_cut(m, g, light, power, 0.0, true).unwrap_or_default();
    // Every term is ≥ +0, so adding a zero term changes nothing, bit for bit: on the viewer's
    // side the transmission term is zero, on the far side the other two are.
    if g.n.dot(light.l) > 0.0 {
        t.specular_reflection.add_nn(t.diffuse)
    } else {
        t.specular_transmission
    }
}

/// [`light_color_with`], or `None` when the light's color c is certainly below `floor`
/// relative to its intensity I, max_c(c) < `floor` · max_c(I), and the cheaper bound shows it
/// before the power and the Fresnel factor are evaluated (the tracer's light ε then cuts the
/// light without shading it: [`crate::Shader::light_color_above`]).
///
/// Where the bound applies: a light whose only term is a highlight (on the far side, or on the
/// viewer's side of a material with no diffuse term), with an exact power
/// ([`PowerMethod::Powf`] or [`PowerMethod::Integer`]), and whose lobe has n·(1 − x) beyond
/// ln 2 · (e(k·F̂) + 2 − e(`floor`)), e(v) the binary exponent of v, k the highlight's
/// coefficient and F̂ a bound of its Fresnel factor (a constant's largest channel, 1 for the
/// formulas). Such a light's color is below half of `floor` · max_c(I), since
/// x^n ≤ e^(−n(1−x)). Elsewhere the light is shaded and returned, as [`light_color_with`]
/// returns it, bit for bit, whether it is below `floor` or not: `None` is a saving, never a
/// different answer. A `floor` of 0, negative, NaN, infinite or subnormal cuts nothing, and
/// neither does a level `floor`·max_c(I) below 2⁻¹⁰⁰ (a subnormal intensity, whose roundings
/// are not relative).
#[inline]
#[must_use]
pub fn light_color_above_with(
    m: &Material,
    g: &ShadingGeometry,
    light: &LightSample,
    power: PowerMethod,
    floor: f32,
) -> Option<Rgb> {
    let t = light_terms_or_cut(m, g, light, power, floor, true)?;
    Some(if g.n.dot(light.l) > 0.0 {
        t.specular_reflection.add_nn(t.diffuse)
    } else {
        t.specular_transmission
    })
}

/// kdr · Il · Fdr · min(N·L, 1) for a light with `n_dot_l` = N·L > 0: one light's diffuse term.
#[inline(always)]
fn lambert(m: &Material, intensity: Rgb, n_dot_l: f32) -> Rgb {
    intensity.mul_nn(m.fdr).scale_nn(m.kdr * n_dot_l.min(1.0))
}

/// Returns one light's color at a point for a material with no specular term (neither
/// [`Material::reflects`] nor [`Material::transmits`]): [`light_color_with`]'s result for such a
/// material, bit for bit, for any power method, without the highlight code. That is the
/// diffuse term kdr · Il · Fdr · min(N·L, 1) for a light with N·L > 0 (N·L is `g.n · light.l`,
/// both unit, L toward the light), black otherwise (and for a black light, or a material with
/// no diffuse part).
///
/// The equality holds for the finite, non-negative coefficients and intensities that
/// [`Material::validate`] and light validation guarantee; [`light_color_with`] also returns
/// black for a black light with a non-finite Fdr, where this returns NaN. For a material that
/// reflects or transmits this leaves its highlights out: call [`light_color_with`].
#[inline]
#[must_use]
pub fn diffuse_light_color(m: &Material, g: &ShadingGeometry, light: &LightSample) -> Rgb {
    let n_dot_l = g.n.dot(light.l);
    if !(n_dot_l > 0.0) || !m.diffuse() {
        return Rgb::BLACK;
    }
    // As light_color_with: the (zero) highlight plus the diffuse term, which differs from the
    // diffuse term alone only in the sign of a zero channel.
    Rgb::BLACK.add_nn(lambert(m, light.intensity, n_dot_l))
}

/// Returns ksr Σj Ilj Fsr(L·H) (N·Hj)^n: the highlights of lights on the viewer's side.
#[must_use]
pub fn specular_reflection_from_lights(
    m: &Material,
    g: &ShadingGeometry,
    lights: &[LightSample],
) -> Rgb {
    specular_reflection_from_lights_with(m, g, lights, PowerMethod::Powf)
}

/// As [`specular_reflection_from_lights`], with the exponent taken by `power`.
#[must_use]
pub fn specular_reflection_from_lights_with(
    m: &Material,
    g: &ShadingGeometry,
    lights: &[LightSample],
    power: PowerMethod,
) -> Rgb {
    if !m.reflects() {
        return Rgb::BLACK;
    }
    let mut sum = Rgb::BLACK;
    for s in lights {
        if g.n.dot(s.l) > 0.0 && !s.intensity.is_black() {
            let (lobe, cos_f) = reflection_lobe(m, g, s.l, power, (f32::INFINITY, 0.0));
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
    specular_transmission_from_lights_with(m, g, lights, PowerMethod::Powf)
}

/// As [`specular_transmission_from_lights`], with the exponent taken by `power`.
#[must_use]
pub fn specular_transmission_from_lights_with(
    m: &Material,
    g: &ShadingGeometry,
    lights: &[LightSample],
    power: PowerMethod,
) -> Rgb {
    if !m.transmits() {
        return Rgb::BLACK;
    }
    let mut sum = Rgb::BLACK;
    for s in lights {
        if g.n.dot(s.l) < 0.0
            && !s.intensity.is_black()
            && let Some((lobe, cos_f)) = transmission_lobe(m, g, s.l, power, f32::INFINITY)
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

/// The two traced rays of a node: their weights and the refracted direction.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RayWeights {
    /// [`reflection_weight`]: ksr·Fsr(N·V), plus kst·Fst under total internal reflection.
    pub reflection: Rgb,
    /// [`transmission_weight`]: kst·Fst(N·V); black when nothing is transmitted.
    pub transmission: Rgb,
    /// The refracted direction about `g.n` when `transmission` is not black.
    pub refracted: Option<Vec3>,
}

/// Returns both ray weights and the refracted direction at once: what
/// [`reflection_weight`], [`transmission_weight`] and [`refract`] give separately (bit for
/// bit), with the refraction computed once and, when Fsr and Fst are the same physical choice,
/// one Fresnel evaluation (Fst = 1 − Fsr).
#[inline]
#[must_use]
pub fn ray_weights(m: &Material, g: &ShadingGeometry) -> RayWeights {
    let cos_v = g.n.dot(g.v);
    let transmits = m.transmits();
    let shared = m.fsr.depends_on_angle() && m.fst == m.fsr;
    let (t, fr) = if transmits && shared && m.fsr == Fresnel::Dielectric {
        // Glass: the refraction and the Fresnel factor share cos θ_t.
        let (f, t) = crate::fresnel::dielectric_and_refraction(g.v, g.n, g.eta_v, g.eta_t);
        (t, Some(f))
    } else {
        let t = if transmits {
            refract(g.v, g.n, g.eta_v, g.eta_t)
        } else {
            None
        };
        let fr = (m.reflects() || (transmits && shared))
            .then(|| m.fsr.reflectance(cos_v, g.eta_v, g.eta_t));
        (t, fr)
    };
    let mut out = RayWeights {
        reflection: match fr {
            Some(f) if m.reflects() => f.scale_nn(m.ksr),
            _ => Rgb::BLACK,
        },
        ..RayWeights::default()
    };
    if transmits {
        let ft = match fr {
            Some(f) if shared => f.complement(),
            _ => m.fst.transmittance(cos_v, g.eta_v, g.eta_t),
        };
        if t.is_none() {
            out.reflection = out.reflection.add_nn(ft.scale_nn(m.kst));
        } else {
            out.transmission = ft.scale_nn(m.kst);
            if !out.transmission.is_black() {
                out.refracted = t;
            }
        }
    }
    out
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
    ia.mul_nn(m.fdr).scale_nn(m.kdr)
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
    shade_local_with(m, g, lights, visibility, ia, PowerMethod::Powf)
}

/// As [`shade_local`], with the highlight exponents taken by `power`.
#[must_use]
pub fn shade_local_with(
    m: &Material,
    g: &ShadingGeometry,
    lights: &[LightSample],
    visibility: &[Rgb],
    ia: Rgb,
    power: PowerMethod,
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
        let lt = light_terms_with(m, g, &s, power);
        t.specular_reflection_lights += lt.specular_reflection;
        t.specular_transmission_lights += lt.specular_transmission;
        t.diffuse_lights += lt.diffuse;
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn powf_skip_is_bit_for_bit_powf() {
        // Around the skip's threshold n(1 − x) = 110 and far from it, for sharp and broad
        // lobes: the skipped values are exactly what powf returns.
        for n in [
            1.0f32,
            80.0,
            110.0,
            111.0,
            300.0,
            400.0,
            1e3,
            1e4,
            1e6,
            f32::INFINITY,
        ] {
            for i in 0..=20_000 {
                let x = i as f32 / 20_000.0;
                let want = x.powf(n);
                assert_eq!(
                    specular_power(x, n).to_bits(),
                    want.to_bits(),
                    "x {x}, n {n}"
                );
            }
            // Just either side of the threshold.
            let x0 = 1.0 - POWF_ZERO_BEYOND / n;
            let mut x = x0 - 1e-3;
            while x < x0 + 1e-3 {
                if (0.0..=1.0).contains(&x) {
                    assert_eq!(specular_power(x, n).to_bits(), x.powf(n).to_bits());
                }
                x = x.next_up().max(x + 1e-7);
            }
        }
    }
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
        // Both lights sit at their lobe's peak (lobe = 1), so each term is its Fresnel factor
        // times the light. At cos θi = 0.8 from index 1 into 1.5, sin θt = 0.4 and
        // cos θt = sqrt(0.84); the Fresnel equations give rs = (0.8 − 1.5 cos θt)/(0.8 +
        // 1.5 cos θt), rp = (1.2 − cos θt)/(1.2 + cos θt) and F = (rs² + rp²)/2 =
        // 0.043894736 (the same at cos θt from the other side, by reciprocity).
        const F: f32 = 0.043_894_736;
        // The light on the refracted view ray, red channel 1: (1 − F)·1.
        assert_relative_eq!(st.r, 1.0 - F, epsilon = 1e-6);
        assert_relative_eq!(st.g, (1.0 - F) * 0.5, epsilon = 1e-6);
        // The mirror-direction light (white; the other light is below the surface): F.
        assert_relative_eq!(sr.r, F, epsilon = 1e-6);
        assert_eq!((sr.r, sr.r), (sr.g, sr.b));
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
