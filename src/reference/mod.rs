//! The f64 oracle: the model written a second time, plainly, in double precision.
//!
//! This module exists to check the f32 path ([`crate::optics`], [`crate::fresnel`],
//! [`crate::attenuation`], [`crate::shading`]) and to serve as ground truth for a reference
//! renderer, the trade-off example and the benches. It is enabled by the `reference` feature.
//!
//! **Independence.** Nothing here calls a function of the f32 path. The only things shared are
//! the f32 *data types* ([`Material`], [`Fresnel`], [`Attenuation`], [`Rgb`]), whose fields are
//! converted to f64 by [`Material64::from_f32`] and friends. Where it could, the oracle derives
//! each formula differently from the f32 code, so that one mistake is unlikely to sit in both:
//!
//! | quantity | f32 path | oracle |
//! | --- | --- | --- |
//! | R | 2(N·V)N − V | V minus twice its tangential part |
//! | T | η_r(N·V)N − η_r V − cos θ_t N with sin²θ_t = η_r²(1 − (N·V)²) | tangential part of the incident ray scaled by η_i/η_t, normal part from sqrt(1 − sin²θ_t) |
//! | H' | normalize(η_v V + η_l L) · sign(η_l − η_v) | Hall's (V + βL)/(β − 1), β = η_l/η_v, then normalized |
//! | dielectric F | cosine form of r∥, r⊥ | Fresnel's sine and tangent laws on the angles θ_i, θ_t |
//! | conductor F | pbrt's complex FrComplex | the real closed form with a², b² (Born & Wolf) |
//! | T^D | powf | exp(D ln T) |
//! | x^n | powf | exp(n ln x) |
//!
//! **Conventions** are the crate's: every direction points *away* from the surface point, `n` is
//! the unit normal, `v` points to the viewer and `l` to the light. The shading functions take `n`
//! facing the viewer (`n·v ≥ 0`, see [`facing`]) and the indices `eta_v` (viewer's side) and
//! `eta_t` (far side). Edge cases (TIR, index match, grazing angles, exponents 0 and ∞) follow the
//! documentation of the f32 functions; each function here says which rule it applies.
//!
//! [`render`] builds on these terms an f64 reference renderer for whole images (f64 copies of
//! the example shapes and a plain recursive tree).
//!
//! It is deliberately plain and slow: no gating on zero coefficients, no fast paths, every
//! material converted to f64 on each call if the caller does it there. Do not use it on a hot
//! path.

pub mod render;

use crate::attenuation::Attenuation;
use crate::color::Rgb;
use crate::fresnel::Fresnel;
use crate::material::{Material, SpecularLobe, TransmissionLobe};
use core::ops::{Add, AddAssign, Mul};
use glam::DVec3;

/// Relative index tolerance of [`transmission_half_vector`]: `|β − 1|` below it is
/// index-matched (the f32 path's `INDEX_MATCH_TOLERANCE`, restated in f64).
pub const INDEX_MATCH_TOLERANCE: f64 = 1e-4;

// ---------------------------------------------------------------------------------------------
// Color

/// A linear RGB triple in f64: the oracle's color type.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rgb64 {
    /// Red channel.
    pub r: f64,
    /// Green channel.
    pub g: f64,
    /// Blue channel.
    pub b: f64,
}

impl Rgb64 {
    /// Black.
    pub const BLACK: Self = Self::splat(0.0);
    /// White.
    pub const WHITE: Self = Self::splat(1.0);

    /// Returns the color with the given channels.
    #[must_use]
    pub const fn new(r: f64, g: f64, b: f64) -> Self {
        Self { r, g, b }
    }

    /// Returns the gray color with every channel `v`.
    #[must_use]
    pub const fn splat(v: f64) -> Self {
        Self { r: v, g: v, b: v }
    }

    /// Returns the f32 color `c` converted exactly to f64.
    #[must_use]
    pub fn from_f32(c: Rgb) -> Self {
        Self::new(f64::from(c.r), f64::from(c.g), f64::from(c.b))
    }

    /// Returns the channels as `[r, g, b]`.
    #[must_use]
    pub const fn to_array(self) -> [f64; 3] {
        [self.r, self.g, self.b]
    }

    /// Returns the color with `f` applied to every channel.
    #[must_use]
    pub fn map(self, mut f: impl FnMut(f64) -> f64) -> Self {
        Self::new(f(self.r), f(self.g), f(self.b))
    }

    /// Returns the largest channel.
    #[must_use]
    pub fn max_channel(self) -> f64 {
        self.r.max(self.g).max(self.b)
    }
}

impl From<Rgb> for Rgb64 {
    fn from(c: Rgb) -> Self {
        Self::from_f32(c)
    }
}

impl Add for Rgb64 {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self::new(self.r + o.r, self.g + o.g, self.b + o.b)
    }
}

impl AddAssign for Rgb64 {
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl Mul for Rgb64 {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Self::new(self.r * o.r, self.g * o.g, self.b * o.b)
    }
}

impl Mul<f64> for Rgb64 {
    type Output = Self;
    fn mul(self, s: f64) -> Self {
        Self::new(self.r * s, self.g * s, self.b * s)
    }
}

// ---------------------------------------------------------------------------------------------
// Data converted from the f32 types

/// The Fresnel choices of [`Fresnel`], with f64 data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fresnel64 {
    /// A constant color for both reflectance and transmittance.
    Constant(Rgb64),
    /// Schlick with F0 from the indices, at the transmitted angle from the denser side.
    Schlick,
    /// Schlick with an explicit F0.
    SchlickF0(Rgb64),
    /// The exact dielectric formula.
    Dielectric,
    /// A conductor of complex index `eta + i k` per channel.
    Conductor {
        /// Real part per channel.
        eta: Rgb64,
        /// Extinction per channel.
        k: Rgb64,
    },
}

impl Fresnel64 {
    /// Returns the f32 choice `f` with its data converted to f64.
    #[must_use]
    pub fn from_f32(f: &Fresnel) -> Self {
        match *f {
            Fresnel::Constant(c) => Fresnel64::Constant(c.into()),
            Fresnel::Schlick => Fresnel64::Schlick,
            Fresnel::SchlickF0(c) => Fresnel64::SchlickF0(c.into()),
            Fresnel::Dielectric => Fresnel64::Dielectric,
            Fresnel::Conductor { eta, k } => Fresnel64::Conductor {
                eta: eta.into(),
                k: k.into(),
            },
        }
    }

    /// Returns Fsr for light in `eta_i` meeting `eta_t` at incidence cosine `cos_i` (its
    /// absolute value is used). Physical choices give 1 under TIR; the constant its color.
    #[must_use]
    pub fn reflectance(&self, cos_i: f64, eta_i: f64, eta_t: f64) -> Rgb64 {
        match *self {
            Fresnel64::Constant(c) => c,
            Fresnel64::Schlick => Rgb64::splat(fresnel_schlick_dielectric(cos_i, eta_i, eta_t)),
            Fresnel64::SchlickF0(f0) => f0.map(|f| fresnel_schlick(cos_i, f)),
            Fresnel64::Dielectric => Rgb64::splat(fresnel_dielectric(cos_i, eta_i, eta_t)),
            Fresnel64::Conductor { eta, k } => Rgb64::new(
                fresnel_conductor(cos_i, eta_i, eta.r, k.r),
                fresnel_conductor(cos_i, eta_i, eta.g, k.g),
                fresnel_conductor(cos_i, eta_i, eta.b, k.b),
            ),
        }
    }

    /// Returns Fst: `1 − reflectance` for the physical choices, the color for the constant.
    #[must_use]
    pub fn transmittance(&self, cos_i: f64, eta_i: f64, eta_t: f64) -> Rgb64 {
        match *self {
            Fresnel64::Constant(c) => c,
            _ => self.reflectance(cos_i, eta_i, eta_t).map(|f| 1.0 - f),
        }
    }
}

/// The attenuation choices of [`Attenuation`], with f64 data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Attenuation64 {
    /// No attenuation.
    None,
    /// Hall's T^D, T clamped to \[0, 1\] per channel.
    Exponential(Rgb64),
    /// Glassner's 1/(1 + aD), a clamped to ≥ 0 per channel.
    Glassner(Rgb64),
}

impl Attenuation64 {
    /// Returns the f32 choice `a` with its data converted to f64.
    #[must_use]
    pub fn from_f32(a: &Attenuation) -> Self {
        match *a {
            Attenuation::None => Attenuation64::None,
            Attenuation::Exponential(t) => Attenuation64::Exponential(t.into()),
            Attenuation::Glassner(a) => Attenuation64::Glassner(a.into()),
        }
    }

    /// Returns the fraction left after distance `d`: 1 at `d ≤ 0`, the limit at `d = ∞`, NaN
    /// for NaN `d`. T^D is computed as exp(D ln T), with T = 0 giving 0 for every D > 0.
    #[must_use]
    pub fn eval(&self, d: f64) -> Rgb64 {
        if d.is_nan() {
            return Rgb64::splat(f64::NAN);
        }
        let d = if d > 0.0 { d } else { 0.0 };
        match *self {
            Attenuation64::None => Rgb64::WHITE,
            Attenuation64::Exponential(t) => t.map(|t| {
                // NaN or negative T clamps to 0, T > 1 to 1.
                let t = if t > 1.0 {
                    1.0
                } else if t > 0.0 {
                    t
                } else {
                    0.0
                };
                if d == 0.0 || t == 1.0 {
                    1.0
                } else if t == 0.0 || d == f64::INFINITY {
                    0.0
                } else {
                    (d * t.ln()).exp()
                }
            }),
            Attenuation64::Glassner(a) => a.map(|a| {
                let a = if a > 0.0 { a } else { 0.0 };
                if a == 0.0 || d == 0.0 {
                    1.0
                } else if d == f64::INFINITY {
                    0.0
                } else {
                    1.0 / (1.0 + a * d)
                }
            }),
        }
    }
}

/// A [`Material`] with every field in f64.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material64 {
    /// ksr.
    pub ksr: f64,
    /// kst.
    pub kst: f64,
    /// kdr.
    pub kdr: f64,
    /// Fsr.
    pub fsr: Fresnel64,
    /// Fst.
    pub fst: Fresnel64,
    /// Fdr.
    pub fdr: Rgb64,
    /// n, the reflected highlight's exponent.
    pub n: f64,
    /// n', the transmitted highlight's exponent.
    pub n_t: f64,
    /// The inside's refractive index.
    pub ior: f64,
    /// Tr.
    pub tr: Attenuation64,
    /// Tt.
    pub tt: Attenuation64,
    /// The reflected highlight's lobe.
    pub specular_lobe: SpecularLobe,
    /// The transmitted highlight's lobe.
    pub transmission_lobe: TransmissionLobe,
}

impl Material64 {
    /// Returns the f32 material `m` with every field converted exactly to f64.
    #[must_use]
    pub fn from_f32(m: &Material) -> Self {
        Self {
            ksr: f64::from(m.ksr),
            kst: f64::from(m.kst),
            kdr: f64::from(m.kdr),
            fsr: Fresnel64::from_f32(&m.fsr),
            fst: Fresnel64::from_f32(&m.fst),
            fdr: m.fdr.into(),
            n: f64::from(m.n),
            n_t: f64::from(m.n_t),
            ior: f64::from(m.ior),
            tr: Attenuation64::from_f32(&m.tr),
            tt: Attenuation64::from_f32(&m.tt),
            specular_lobe: m.specular_lobe,
            transmission_lobe: m.transmission_lobe,
        }
    }
}

impl From<&Material> for Material64 {
    fn from(m: &Material) -> Self {
        Self::from_f32(m)
    }
}

// ---------------------------------------------------------------------------------------------
// Vector helpers

fn good_index(eta: f64) -> bool {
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

// ---------------------------------------------------------------------------------------------
// Fresnel

/// Returns the exact unpolarized dielectric reflectance for light in `eta_i` meeting `eta_t` at
/// incidence cosine `cos_i` (absolute value, clamped to 1), from Fresnel's laws on the angles:
/// r⊥ = −sin(θi − θt)/sin(θi + θt), r∥ = tan(θi − θt)/tan(θi + θt), F = (r⊥² + r∥²)/2.
///
/// 1 under TIR (sin θt ≥ 1) and for an invalid index, 0 when index-matched, NaN for NaN `cos_i`.
#[must_use]
pub fn fresnel_dielectric(cos_i: f64, eta_i: f64, eta_t: f64) -> f64 {
    if !good_index(eta_i) || !good_index(eta_t) {
        return 1.0;
    }
    if cos_i.is_nan() {
        return f64::NAN;
    }
    if eta_i == eta_t {
        return 0.0;
    }
    let c = cos_i.abs().min(1.0);
    let sin_i = (1.0 - c * c).sqrt();
    let sin_t = eta_i / eta_t * sin_i;
    if sin_t >= 1.0 {
        return 1.0;
    }
    if c == 0.0 {
        // Grazing incidence from the less dense side: total reflection (the laws give 1 up to
        // rounding).
        return 1.0;
    }
    if sin_i == 0.0 {
        // Normal incidence: the limit of both laws.
        let r = (eta_t - eta_i) / (eta_t + eta_i);
        return r * r;
    }
    let theta_i = sin_i.atan2(c);
    let theta_t = sin_t.asin();
    let r_perp = -(theta_i - theta_t).sin() / (theta_i + theta_t).sin();
    let r_par = (theta_i - theta_t).tan() / (theta_i + theta_t).tan();
    0.5 * (r_perp * r_perp + r_par * r_par)
}

/// Returns Schlick's F0 + (1 − F0)(1 − c)⁵ with `c = |cos_i|` clamped to 1.
#[must_use]
pub fn fresnel_schlick(cos_i: f64, f0: f64) -> f64 {
    let c = cos_i.abs().min(1.0);
    f0 + (1.0 - f0) * (1.0 - c).powi(5)
}

/// Returns Schlick's approximation for a dielectric interface: F0 = ((η_i − η_t)/(η_i + η_t))²,
/// evaluated at the incident angle from the less dense side and at the transmitted angle from
/// the denser side, 1 under TIR and for an invalid index, 0 when index-matched.
#[must_use]
pub fn fresnel_schlick_dielectric(cos_i: f64, eta_i: f64, eta_t: f64) -> f64 {
    if !good_index(eta_i) || !good_index(eta_t) {
        return 1.0;
    }
    if cos_i.is_nan() {
        return f64::NAN;
    }
    if eta_i == eta_t {
        return 0.0;
    }
    let f0 = ((eta_t - eta_i) / (eta_t + eta_i)).powi(2);
    let c = cos_i.abs().min(1.0);
    if eta_i < eta_t {
        return fresnel_schlick(c, f0);
    }
    let sin_t = eta_i / eta_t * (1.0 - c * c).sqrt();
    if sin_t >= 1.0 {
        return 1.0;
    }
    fresnel_schlick((1.0 - sin_t * sin_t).sqrt(), f0)
}

/// Returns the exact unpolarized reflectance of a conductor of complex index `eta + i k` lit
/// from a dielectric `eta_i`, at incidence cosine `cos_i` (absolute value, clamped to 1).
///
/// Real closed form (Born & Wolf), with η, κ relative to `eta_i`, s = sin θ, c = cos θ:
/// a² ± b² from sqrt((η² − κ² − s²)² + 4η²κ²) ± (η² − κ² − s²) over 2,
/// R⊥ = (a² + b² − 2ac + c²)/(a² + b² + 2ac + c²),
/// R∥ = R⊥ (a² + b² − 2a s tan θ + s² tan²θ)/(a² + b² + 2a s tan θ + s² tan²θ). 1 at grazing
/// incidence and for invalid input (`eta_i`, `eta` not positive and finite, `k` negative or not
/// finite).
#[must_use]
pub fn fresnel_conductor(cos_i: f64, eta_i: f64, eta: f64, k: f64) -> f64 {
    if !(good_index(eta_i) && good_index(eta) && k >= 0.0 && k.is_finite()) {
        return 1.0;
    }
    let c = cos_i.abs().min(1.0);
    if c == 0.0 {
        return 1.0;
    }
    let (n, k) = (eta / eta_i, k / eta_i);
    let s2 = 1.0 - c * c;
    let a_ = n * n - k * k - s2;
    let root = (a_ * a_ + 4.0 * n * n * k * k).sqrt();
    // a²·b² = η²κ²: take the larger of a², b² from the sum and the other from the product so
    // that neither suffers cancellation.
    let (a2, b2) = if a_ >= 0.0 {
        let a2 = 0.5 * (root + a_);
        (a2, if a2 > 0.0 { n * n * k * k / a2 } else { 0.0 })
    } else {
        let b2 = 0.5 * (root - a_);
        (if b2 > 0.0 { n * n * k * k / b2 } else { 0.0 }, b2)
    };
    let a = a2.sqrt();
    let sum = a2 + b2;
    let r_perp = (sum - 2.0 * a * c + c * c) / (sum + 2.0 * a * c + c * c);
    let st = s2 / c; // s·tan θ
    let r_par = r_perp * (sum - 2.0 * a * st + st * st) / (sum + 2.0 * a * st + st * st);
    0.5 * (r_perp + r_par)
}

// ---------------------------------------------------------------------------------------------
// Lobes and the six terms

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

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12
    }

    #[test]
    fn fresnel_forms_agree_with_known_values() {
        // Normal incidence from either side, Mitsuba's 45° case, TIR, index match.
        assert!(close(fresnel_dielectric(1.0, 1.0, 1.5), 0.04));
        assert!(close(fresnel_dielectric(-1.0, 1.5, 1.0), 0.04));
        assert!(close(fresnel_dielectric(1e-9_f64.cos(), 1.0, 1.5), 0.04));
        let c45 = core::f64::consts::FRAC_1_SQRT_2;
        assert!((fresnel_dielectric(c45, 1.0, 1.5) - 0.050_239_91).abs() < 1e-8);
        assert_eq!(fresnel_dielectric(c45, 1.5, 1.0), 1.0);
        assert_eq!(fresnel_dielectric(0.0, 1.0, 1.5), 1.0);
        assert_eq!(fresnel_dielectric(0.3, 1.33, 1.33), 0.0);
        // Brewster's angle: r∥ = 0, F = r⊥²/2.
        let tb = 1.5f64.atan();
        let f = fresnel_dielectric(tb.cos(), 1.0, 1.5);
        let tt = (tb.sin() / 1.5).asin();
        assert!(close(f, 0.5 * ((tb - tt).sin() / (tb + tt).sin()).powi(2)));
        // The cosine form (Hall 1989) at a few angles.
        for c in [0.9f64, 0.5, 0.1, 1e-4] {
            for (ei, et) in [(1.0, 1.5), (1.5, 1.0), (1.0, 2.417), (1.33, 1.52)] {
                let s2 = (ei / et) * (ei / et) * (1.0 - c * c);
                if s2 >= 1.0 {
                    continue;
                }
                let ct = (1.0 - s2).sqrt();
                let rp = (et * c - ei * ct) / (et * c + ei * ct);
                let rs = (ei * c - et * ct) / (ei * c + et * ct);
                assert!(close(
                    fresnel_dielectric(c, ei, et),
                    0.5 * (rp * rp + rs * rs)
                ));
            }
        }
    }

    #[test]
    fn conductor_closed_form_matches_dielectric_and_normal_incidence() {
        for c in [1.0, 0.8, 0.5, 0.1, 1e-3] {
            for eta in [1.5, 2.417, 1.1] {
                assert!(close(
                    fresnel_conductor(c, 1.0, eta, 0.0),
                    fresnel_dielectric(c, 1.0, eta)
                ));
            }
            // From the denser side: k = 0, η < 1 is the dielectric with TIR.
            assert!(close(
                fresnel_conductor(c, 1.5, 1.0, 0.0),
                fresnel_dielectric(c, 1.5, 1.0)
            ));
        }
        assert!(close(fresnel_conductor(1.0, 1.0, 2.0, 4.0), 0.68));
        assert_eq!(fresnel_conductor(0.0, 1.0, 2.0, 4.0), 1.0);
        // Hall's approximation is within ~0.006 of the exact value for η = 2, κ = 4.
        for deg in [0.0f64, 30.0, 60.0, 85.0] {
            let c = deg.to_radians().cos();
            let (n, k) = (2.0f64, 4.0f64);
            let nk = n * n + k * k;
            let rp = (nk * c * c - 2.0 * n * c + 1.0) / (nk * c * c + 2.0 * n * c + 1.0);
            let rs = (nk - 2.0 * n * c + c * c) / (nk + 2.0 * n * c + c * c);
            assert!((fresnel_conductor(c, 1.0, n, k) - 0.5 * (rp + rs)).abs() < 0.007);
        }
    }

    #[test]
    fn vectors() {
        let n = DVec3::Z;
        let v = DVec3::new(0.6, 0.0, 0.8);
        assert!((reflect(v, n) - DVec3::new(-0.6, 0.0, 0.8)).length() < 1e-15);
        // Snell: sin θt = sin θi / 1.5, on the far side.
        let t = refract(v, n, 1.0, 1.5).unwrap();
        assert!(close(t.x, -0.6 / 1.5) && t.z < 0.0 && close(t.length(), 1.0));
        // Reversibility: refracting −T back gives V.
        let back = refract(t, n, 1.5, 1.0).unwrap();
        assert!((back - v).length() < 1e-15);
        assert_eq!(refract(DVec3::new(0.8, 0.0, -0.6), n, 1.5, 1.0), None);
        assert_eq!(refract(v, n, 1.5, 1.5), Some(-v));
        // H' on the refracted ray is −N, and the lobe peaks.
        let h = transmission_half_vector(v, t, 1.0, 1.5).unwrap();
        assert!((h + n).length() < 1e-14);
        let h = transmission_half_vector(t, v, 1.5, 1.0).unwrap();
        assert!((h - n).length() < 1e-14);
        assert_eq!(transmission_half_vector(v, -v, 1.0, 1.00001), None);
        assert_eq!(half_vector(v, -v), DVec3::ZERO);
    }

    #[test]
    fn powers_and_attenuation() {
        assert_eq!(specular_power(0.0, 0.0), 1.0);
        assert_eq!(specular_power(-0.5, 0.0), 1.0);
        assert_eq!(specular_power(0.999, f64::INFINITY), 0.0);
        assert_eq!(specular_power(1.0, f64::INFINITY), 1.0);
        assert!(close(specular_power(0.5, 3.0), 0.125));
        let t = Attenuation64::Exponential(Rgb64::new(0.0, 0.5, 1.0));
        assert_eq!(t.eval(0.0), Rgb64::WHITE);
        assert_eq!(t.eval(f64::INFINITY), Rgb64::new(0.0, 0.0, 1.0));
        assert!(close(t.eval(2.0).g, 0.25));
        let g = Attenuation64::Glassner(Rgb64::new(0.0, 1.0, 3.0));
        assert_eq!(g.eval(1.0), Rgb64::new(1.0, 0.5, 0.25));
        assert_eq!(g.eval(f64::INFINITY), Rgb64::new(1.0, 0.0, 0.0));
    }
}
