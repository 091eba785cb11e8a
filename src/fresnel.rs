//! The Fresnel factors F of the model: the fraction of light a surface reflects (Fsr) or
//! transmits (Fst) at a given angle.
//!
//! The lecture simplifies F to a constant color; real materials need the angle. [`Fresnel`] is
//! the material's choice among constant, Schlick's approximation, the exact unpolarized
//! dielectric formula and the conductor formula (complex index). The free functions are the same
//! formulas for hosts that want them alone.
//!
//! **Angles**, as Hall's own code uses them: highlights use F(L·H), transmitted highlights
//! F(L·H'), traced rays F(N·V). Every function takes the cosine between the incident direction
//! and the (micro)facet normal and uses its absolute value, so either side works.
//!
//! **Total internal reflection** is decided by the same predicate as [`crate::optics::refract`]:
//! when `refract` returns `None`, the physical reflectances here are exactly 1.

use crate::color::Rgb;
use crate::optics::{cos_transmitted, valid_index};

/// Returns the exact unpolarized Fresnel reflectance of light in a medium of index `eta_i`
/// meeting a dielectric of index `eta_t`, at incidence cosine `cos_i`.
///
/// F = (r∥² + r⊥²)/2 with r∥ = (η_t cos θ_i − η_i cos θ_t)/(η_t cos θ_i + η_i cos θ_t) and
/// r⊥ = (η_i cos θ_i − η_t cos θ_t)/(η_i cos θ_i + η_t cos θ_t). The transmittance is `1 − F`.
///
/// `|cos_i|` is used, clamped to 1 (rounding may push it slightly above). Edge cases:
/// - total internal reflection (sin²θ_t ≥ 1, the shared TIR predicate): 1;
/// - grazing incidence `cos_i = 0` from the less dense side: 1;
/// - index-matched `eta_i == eta_t`: 0 at every angle (no interface);
/// - an index that is not positive and finite: 1 (treated like TIR, matching
///   [`refract`](crate::optics::refract), which returns `None` there);
/// - NaN `cos_i`: NaN.
#[inline]
#[must_use]
pub fn fresnel_dielectric(cos_i: f32, eta_i: f32, eta_t: f32) -> f32 {
    if !valid_index(eta_i) || !valid_index(eta_t) {
        return 1.0;
    }
    if eta_i == eta_t {
        return if cos_i.is_nan() { f32::NAN } else { 0.0 };
    }
    if cos_i.is_nan() {
        return f32::NAN;
    }
    let c = cos_i.abs().min(1.0);
    let Some(cos_t) = cos_transmitted(c, eta_i / eta_t) else {
        return 1.0;
    };
    let r_par = (eta_t * c - eta_i * cos_t) / (eta_t * c + eta_i * cos_t);
    let r_perp = (eta_i * c - eta_t * cos_t) / (eta_i * c + eta_t * cos_t);
    0.5 * (r_par * r_par + r_perp * r_perp)
}

/// Returns Schlick's approximation F0 + (1 − F0)(1 − c)⁵, with `c = |cos_i|` clamped to 1.
///
/// `f0` is the reflectance at normal incidence. Exact at normal incidence (`F0`) and at grazing
/// incidence (1); in between it is low by up to about 0.04 absolute for glass (23 % relative near
/// 55°). This form knows nothing of total internal reflection: for light inside the denser medium
/// use [`fresnel_schlick_dielectric`]. NaN in, NaN out.
#[inline]
#[must_use]
pub fn fresnel_schlick(cos_i: f32, f0: f32) -> f32 {
    let m = 1.0 - cos_i.abs().min(1.0);
    let m2 = m * m;
    f0 + (1.0 - f0) * (m2 * m2 * m)
}

/// Returns the normal-incidence reflectance F0 = ((η_i − η_t)/(η_i + η_t))² of an interface.
///
/// Symmetric in the two indices. Indices that are not positive and finite give 1.
#[inline]
#[must_use]
pub fn f0_from_indices(eta_i: f32, eta_t: f32) -> f32 {
    if !valid_index(eta_i) || !valid_index(eta_t) {
        return 1.0;
    }
    let r = (eta_i - eta_t) / (eta_i + eta_t);
    r * r
}

/// Returns Schlick's approximation for a dielectric interface, light in `eta_i` meeting `eta_t`.
///
/// F0 comes from the indices. When light arrives from the denser side (`eta_i > eta_t`) the
/// formula is evaluated at the transmitted angle, as Schlick prescribes, and total internal
/// reflection (the shared predicate) gives exactly 1. Index-matched: 0. Invalid indices: 1.
#[inline]
#[must_use]
pub fn fresnel_schlick_dielectric(cos_i: f32, eta_i: f32, eta_t: f32) -> f32 {
    if !valid_index(eta_i) || !valid_index(eta_t) {
        return 1.0;
    }
    if eta_i == eta_t {
        return if cos_i.is_nan() { f32::NAN } else { 0.0 };
    }
    let c = cos_i.abs().min(1.0);
    let f0 = f0_from_indices(eta_i, eta_t);
    if eta_i <= eta_t {
        return fresnel_schlick(c, f0);
    }
    match cos_transmitted(c, eta_i / eta_t) {
        Some(cos_t) => fresnel_schlick(cos_t, f0),
        None if c.is_nan() => f32::NAN,
        None => 1.0,
    }
}

/// Returns the exact unpolarized reflectance of a conductor of complex index `eta + i·k`, lit from
/// a dielectric of index `eta_i` (usually air, 1), at incidence cosine `cos_i`.
///
/// This is pbrt-v4's `FrComplex`: the dielectric formula with complex η, so it reduces to
/// [`fresnel_dielectric`] when `k = 0`. At normal incidence F = ((η−1)² + κ²)/((η+1)² + κ²) with
/// η, κ relative to `eta_i`. Conductors are lit from outside only: `|cos_i|` is used, clamped to
/// 1. Invalid input (`eta_i` or `eta` not positive and finite, `k` negative or not finite): 1.
#[must_use]
pub fn fresnel_conductor(cos_i: f32, eta_i: f32, eta: f32, k: f32) -> f32 {
    if !(valid_index(eta_i) && valid_index(eta) && k >= 0.0 && k.is_finite()) {
        return 1.0;
    }
    let c = cos_i.abs().min(1.0);
    let e = Complex::new(eta / eta_i, k / eta_i);
    let sin2_i = (1.0 - c) * (1.0 + c);
    let sin2_t = Complex::real(sin2_i).div(e.mul(e));
    let cos_t = Complex::real(1.0).sub(sin2_t).sqrt();
    let ci = Complex::real(c);
    let r_par = e.mul(ci).sub(cos_t).div(e.mul(ci).add(cos_t));
    let r_perp = ci.sub(e.mul(cos_t)).div(ci.add(e.mul(cos_t)));
    0.5 * (r_par.norm2() + r_perp.norm2())
}

/// Minimal complex arithmetic for [`fresnel_conductor`].
#[derive(Clone, Copy)]
struct Complex {
    re: f32,
    im: f32,
}

impl Complex {
    fn new(re: f32, im: f32) -> Self {
        Self { re, im }
    }
    fn real(re: f32) -> Self {
        Self { re, im: 0.0 }
    }
    fn add(self, o: Self) -> Self {
        Self::new(self.re + o.re, self.im + o.im)
    }
    fn sub(self, o: Self) -> Self {
        Self::new(self.re - o.re, self.im - o.im)
    }
    fn mul(self, o: Self) -> Self {
        Self::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
    fn norm2(self) -> f32 {
        self.re * self.re + self.im * self.im
    }
    fn div(self, o: Self) -> Self {
        let d = o.norm2();
        if d == 0.0 {
            return Self::real(1.0);
        }
        Self::new(
            (self.re * o.re + self.im * o.im) / d,
            (self.im * o.re - self.re * o.im) / d,
        )
    }
    /// Principal square root.
    ///
    /// The larger part comes from sqrt((|z| ± re)/2) without cancellation; the smaller one from
    /// im = 2·re_part·im_part, since (|z| ∓ re)/2 cancels catastrophically when z is nearly real.
    fn sqrt(self) -> Self {
        let r = self.norm2().sqrt();
        if self.re >= 0.0 {
            let re = (0.5 * (r + self.re)).max(0.0).sqrt();
            let im = if re > 0.0 { self.im / (2.0 * re) } else { 0.0 };
            Self::new(re, im)
        } else {
            let im = (0.5 * (r - self.re)).max(0.0).sqrt();
            let re = if im > 0.0 {
                self.im.abs() / (2.0 * im)
            } else {
                0.0
            };
            Self::new(re, if self.im < 0.0 { -im } else { im })
        }
    }
}

/// A material's choice of Fresnel factor (Fsr for reflection, Fst for transmission).
///
/// [`reflectance`](Self::reflectance) gives Fsr and [`transmittance`](Self::transmittance) gives
/// Fst. For the physical choices Fst = 1 − Fsr at the same angle (energy is conserved at the
/// interface); for [`Fresnel::Constant`] both return the constant, as in the lecture, where the
/// two are separate colors of the material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fresnel {
    /// The lecture's simplification: a constant color, independent of angle and indices.
    Constant(Rgb),
    /// Schlick's approximation with F0 from the two indices, evaluated at the transmitted angle
    /// from the denser side and 1 under total internal reflection.
    Schlick,
    /// Schlick's approximation with an explicit colored F0 (metals, painted specular color).
    SchlickF0(Rgb),
    /// The exact unpolarized dielectric formula from the two indices.
    Dielectric,
    /// A conductor with complex index `eta + i·k` per channel (for example gold, copper).
    Conductor {
        /// Real part of the index, per channel.
        eta: Rgb,
        /// Extinction coefficient (imaginary part), per channel, ≥ 0.
        k: Rgb,
    },
}

impl Fresnel {
    /// Returns the reflectance Fsr for light in medium `eta_i` meeting medium `eta_t` at
    /// incidence cosine `cos_i` (its absolute value is used).
    ///
    /// Under total internal reflection the physical choices return exactly 1 in every channel;
    /// the constant returns its color.
    #[inline]
    #[must_use]
    pub fn reflectance(&self, cos_i: f32, eta_i: f32, eta_t: f32) -> Rgb {
        match *self {
            Fresnel::Constant(c) => c,
            Fresnel::Schlick => Rgb::splat(fresnel_schlick_dielectric(cos_i, eta_i, eta_t)),
            Fresnel::SchlickF0(f0) => f0.map(|f| fresnel_schlick(cos_i, f)),
            Fresnel::Dielectric => Rgb::splat(fresnel_dielectric(cos_i, eta_i, eta_t)),
            Fresnel::Conductor { eta, k } => Rgb::new(
                fresnel_conductor(cos_i, eta_i, eta.r, k.r),
                fresnel_conductor(cos_i, eta_i, eta.g, k.g),
                fresnel_conductor(cos_i, eta_i, eta.b, k.b),
            ),
        }
    }

    /// Returns the transmittance Fst for light in medium `eta_i` meeting medium `eta_t` at
    /// incidence cosine `cos_i`: `1 − reflectance` for the physical choices (0 under total
    /// internal reflection), the constant's color for [`Fresnel::Constant`].
    #[inline]
    #[must_use]
    pub fn transmittance(&self, cos_i: f32, eta_i: f32, eta_t: f32) -> Rgb {
        match *self {
            Fresnel::Constant(c) => c,
            _ => self.reflectance(cos_i, eta_i, eta_t).complement(),
        }
    }

    /// Returns `true` when this choice depends on the angle (every choice but the constant).
    #[inline]
    #[must_use]
    pub fn depends_on_angle(&self) -> bool {
        !matches!(self, Fresnel::Constant(_))
    }

    /// Returns `true` when the factor is zero at every angle (a constant black): a term
    /// weighted by it does no work.
    #[inline]
    #[must_use]
    pub fn is_zero(&self) -> bool {
        matches!(self, Fresnel::Constant(c) if c.is_black())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    // Mitsuba 3's test_fresnel.py cases.
    #[test]
    fn mitsuba_cases() {
        assert_relative_eq!(fresnel_dielectric(1.0, 1.0, 1.5), 0.04, epsilon = 1e-6);
        assert_relative_eq!(fresnel_dielectric(-1.0, 1.5, 1.0), 0.04, epsilon = 1e-6);
        assert_eq!(fresnel_dielectric(0.0, 1.0, 1.5), 1.0);
        let c45 = core::f32::consts::FRAC_1_SQRT_2;
        assert_relative_eq!(
            fresnel_dielectric(c45, 1.0, 1.5),
            0.050_239_91,
            epsilon = 1e-6
        );
        assert_eq!(fresnel_dielectric(c45, 1.5, 1.0), 1.0);
        let c10 = 10f32.to_radians().cos();
        assert_relative_eq!(
            fresnel_dielectric(c10, 1.5, 1.0),
            0.040_082_96,
            epsilon = 1e-6
        );
        for c in [-1.0, -0.5, 0.0, 0.3, 1.0] {
            assert_eq!(fresnel_dielectric(c, 1.33, 1.33), 0.0);
        }
    }

    #[test]
    fn conductor_reduces_to_dielectric_and_matches_normal_incidence() {
        for c in [1.0, 0.8, 0.5, 0.1] {
            assert_relative_eq!(
                fresnel_conductor(c, 1.0, 1.5, 0.0),
                fresnel_dielectric(c, 1.0, 1.5),
                epsilon = 1e-6
            );
        }
        // ((η−1)² + κ²)/((η+1)² + κ²) with η = 2, κ = 4: 17/25.
        assert_relative_eq!(fresnel_conductor(1.0, 1.0, 2.0, 4.0), 0.68, epsilon = 1e-6);
        assert_eq!(fresnel_conductor(0.0, 1.0, 2.0, 4.0), 1.0);
    }

    #[test]
    fn schlick_from_the_dense_side_is_one_under_tir() {
        assert_eq!(fresnel_schlick_dielectric(0.5, 1.5, 1.0), 1.0);
        assert_relative_eq!(
            fresnel_schlick_dielectric(1.0, 1.5, 1.0),
            0.04,
            epsilon = 1e-6
        );
    }

    #[test]
    fn constant_is_its_color_both_ways() {
        let f = Fresnel::Constant(Rgb::new(0.1, 0.2, 0.3));
        assert_eq!(f.reflectance(0.2, 1.0, 1.5), Rgb::new(0.1, 0.2, 0.3));
        assert_eq!(f.transmittance(0.2, 1.0, 1.5), Rgb::new(0.1, 0.2, 0.3));
        let d = Fresnel::Dielectric;
        let r = d.reflectance(0.3, 1.0, 1.5);
        let t = d.transmittance(0.3, 1.0, 1.5);
        assert_relative_eq!(r.r + t.r, 1.0, epsilon = 1e-7);
    }
}
