//! The Fresnel factors F of the model: the fraction of light a surface reflects (Fsr) or
//! transmits (Fst) at a given angle.
//!
//! The simplest models take F as a constant color; real materials need the angle. [`Fresnel`] is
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
use glam::Vec3;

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
/// - an index that is not positive and finite, or a ratio beyond
///   [`MAX_INDEX_RATIO`](crate::optics::MAX_INDEX_RATIO): 1 (treated like TIR, matching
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
    dielectric(c, cos_t, eta_i, eta_t)
}

/// The exact dielectric reflectance from c = |cos θ_i| ≤ 1 and cos θ_t.
#[inline]
fn dielectric(c: f32, cos_t: f32, eta_i: f32, eta_t: f32) -> f32 {
    let r_par = (eta_t * c - eta_i * cos_t) / (eta_t * c + eta_i * cos_t);
    let r_perp = (eta_i * c - eta_t * cos_t) / (eta_i * c + eta_t * cos_t);
    0.5 * (r_par * r_par + r_perp * r_perp)
}

/// [`Fresnel::Dielectric`]'s reflectance at cosine N·V and [`refract`](crate::optics::refract)'s
/// direction for the same viewer `v`, normal `n` and indices, bit for bit, with cos θ_t (a
/// division and a square root) computed once for both: what a traced ray's weights need.
#[inline]
pub(crate) fn dielectric_and_refraction(
    v: Vec3,
    n: Vec3,
    eta_i: f32,
    eta_t: f32,
) -> (Rgb, Option<Vec3>) {
    let cos = n.dot(v);
    if !valid_index(eta_i) || !valid_index(eta_t) || eta_i == eta_t || cos.is_nan() {
        // The edge cases, as the two functions answer them.
        return (
            Fresnel::Dielectric.reflectance(cos, eta_i, eta_t),
            crate::optics::refract(v, n, eta_i, eta_t),
        );
    }
    // As refract: N flipped to V's side (Fresnel takes |cos|, the same cosine).
    let (cos_i, n) = if cos < 0.0 { (-cos, -n) } else { (cos, n) };
    let eta = eta_i / eta_t;
    // cos_transmitted clamps cos_i to 1 itself, as fresnel_dielectric's min(1) does first.
    let Some(cos_t) = cos_transmitted(cos_i, eta) else {
        return (Rgb::WHITE, None);
    };
    let f = dielectric(cos_i.min(1.0), cos_t, eta_i, eta_t);
    (
        clamp_unit(Rgb::splat(f)),
        crate::optics::refracted(v, n, cos_i, eta, cos_t),
    )
}

/// Each channel clamped to \[0, 1\], NaN kept: what [`Fresnel::reflectance`] applies to every
/// formula's result.
#[inline]
fn clamp_unit(f: Rgb) -> Rgb {
    f.map(|x| x.clamp(0.0, 1.0))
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
    // Clamp to 1 without `min`, which would turn NaN into 1.
    let c = cos_i.abs();
    let m = 1.0 - if c > 1.0 { 1.0 } else { c };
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
    // Clamp to 1 without `min`, which would turn NaN into 1 (NaN goes on to give NaN).
    let c = cos_i.abs();
    let c = if c > 1.0 { 1.0 } else { c };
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
/// η, κ relative to `eta_i`. Conductors are lit from outside only: `|cos_i|` is used, clamped
/// to 1. Invalid input (`eta_i` or `eta` not positive and finite, `k` negative or not finite): 1.
/// A relative index |η + iκ| above 1e18 (where f32 products of it overflow), or so small that
/// sin²θ_t overflows: 1, the limit (for |η| > 1e18 the true value is within f32 resolution of 1
/// for every cosine above about 1e9/|η|). A relative η that underflows to 0 (`eta / eta_i`
/// below the smallest subnormal): 1 exactly, what a purely imaginary index reflects (|r| = 1
/// for both polarizations), where the formula would round to an ulp or two below it. An
/// intermediate that overflows for finite input (a tiny relative index near grazing): 1. NaN
/// `cos_i`: NaN.
#[must_use]
pub fn fresnel_conductor(cos_i: f32, eta_i: f32, eta: f32, k: f32) -> f32 {
    if !(valid_index(eta_i) && valid_index(eta) && k >= 0.0 && k.is_finite()) {
        return 1.0;
    }
    // Clamp to 1 without `min`, which would turn NaN into 1.
    let c = cos_i.abs();
    let c = if c > 1.0 { 1.0 } else { c };
    let e = Complex::new(eta / eta_i, k / eta_i);
    if !(e.re.hypot(e.im) <= 1e18) || e.re == 0.0 {
        return if c.is_nan() { f32::NAN } else { 1.0 };
    }
    let sin2_i = (1.0 - c) * (1.0 + c);
    // sin²θ_i/η² as two divisions by η: η² itself overflows for |η| above 1.8e19.
    let sin2_t = Complex::real(sin2_i).div(e).div(e);
    if !(sin2_t.re.is_finite() && sin2_t.im.is_finite()) {
        // |η| so small that sin²θ_t overflows: an evanescent wave, total reflection.
        return if c.is_nan() { f32::NAN } else { 1.0 };
    }
    let cos_t = Complex::real(1.0).sub(sin2_t).sqrt();
    let ci = Complex::real(c);
    let r_par = e.mul(ci).sub(cos_t).div(e.mul(ci).add(cos_t));
    let r_perp = ci.sub(e.mul(cos_t)).div(ci.add(e.mul(cos_t)));
    let f = 0.5 * (r_par.norm2() + r_perp.norm2());
    if f.is_nan() && !c.is_nan() {
        // An intermediate overflowed (a tiny relative index at grazing incidence, where the
        // transmitted wave is evanescent): the limit is total reflection.
        return 1.0;
    }
    // Rounding can leave |r|² an ulp or two above 1; 1 − F must stay ≥ 0 (NaN passes).
    if f > 1.0 { 1.0 } else { f }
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
    /// Smith's division: no |o|², which overflows long before `o` does.
    fn div(self, o: Self) -> Self {
        if o.re == 0.0 && o.im == 0.0 {
            return Self::real(1.0);
        }
        if o.re.abs() >= o.im.abs() {
            let r = o.im / o.re;
            let d = o.re + o.im * r;
            Self::new((self.re + self.im * r) / d, (self.im - self.re * r) / d)
        } else {
            let r = o.re / o.im;
            let d = o.re * r + o.im;
            Self::new((self.re * r + self.im) / d, (self.im * r - self.re) / d)
        }
    }
    /// Principal square root, without cancellation: the larger part comes from
    /// sqrt((|z| + |re|)/2) and the smaller from im over twice it (the naive
    /// sqrt((|z| − |re|)/2) loses every digit when z is nearly a negative real, as
    /// 1 − sin²θ_t is for a low-loss conductor past its critical angle).
    fn sqrt(self) -> Self {
        if self.re == 0.0 && self.im == 0.0 {
            return Self::real(0.0);
        }
        let t = (0.5 * (self.re.hypot(self.im) + self.re.abs())).sqrt();
        let small = self.im.abs() / (2.0 * t);
        if self.re >= 0.0 {
            Self::new(t, if self.im < 0.0 { -small } else { small })
        } else {
            Self::new(small, if self.im < 0.0 { -t } else { t })
        }
    }
}

/// A material's choice of Fresnel factor (Fsr for reflection, Fst for transmission).
///
/// [`reflectance`](Self::reflectance) gives Fsr and [`transmittance`](Self::transmittance) gives
/// Fst. For the physical choices Fst = 1 − Fsr at the same angle (energy is conserved at the
/// interface); for [`Fresnel::Constant`] both return the constant, as in the simplified models, where the
/// two are separate colors of the material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fresnel {
    /// The classic simplification: a constant color, independent of angle and indices.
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
    /// The physical choices return a value in \[0, 1\] (an F0 above 1, which validation rejects,
    /// is clamped here), exactly 1 in every channel under total internal reflection; the
    /// constant returns its color, a weight that may exceed 1.
    #[inline]
    #[must_use]
    pub fn reflectance(&self, cos_i: f32, eta_i: f32, eta_t: f32) -> Rgb {
        // A constant (a mirror's, a plastic's) inline, the formulas out of line.
        match *self {
            Fresnel::Constant(c) => c,
            _ => self.reflectance_by_formula(cos_i, eta_i, eta_t),
        }
    }

    /// [`Fresnel::reflectance`] for every choice but the constant.
    #[inline(never)]
    fn reflectance_by_formula(&self, cos_i: f32, eta_i: f32, eta_t: f32) -> Rgb {
        let f = match *self {
            Fresnel::Constant(c) => return c,
            Fresnel::Schlick => Rgb::splat(fresnel_schlick_dielectric(cos_i, eta_i, eta_t)),
            Fresnel::SchlickF0(f0) => f0.map(|f| fresnel_schlick(cos_i, f)),
            Fresnel::Dielectric => Rgb::splat(fresnel_dielectric(cos_i, eta_i, eta_t)),
            Fresnel::Conductor { eta, k } => Rgb::new(
                fresnel_conductor(cos_i, eta_i, eta.r, k.r),
                fresnel_conductor(cos_i, eta_i, eta.g, k.g),
                fresnel_conductor(cos_i, eta_i, eta.b, k.b),
            ),
        };
        // In [0, 1] by construction for valid input (F0 ≤ 1); the clamp (NaN-preserving) keeps a
        // rounding or an out-of-range F0 from transmitting a negative amount.
        clamp_unit(f)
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
        matches!(self, Fresnel::Constant(c) if c.is_black_in_memory())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// The shared evaluation for a traced ray gives what the two functions give, bit for bit:
    /// a sweep of viewer directions on both sides (normal, grazing, ±0, past 1 by rounding,
    /// NaN) and of index pairs (ordinary, denser side with TIR, matched, absurd ratios, not
    /// positive or not finite, and two negative ones whose ratio looks ordinary).
    #[test]
    fn dielectric_and_refraction_is_the_two_functions_bit_for_bit() {
        let bits = |c: Rgb| c.to_array().map(f32::to_bits);
        let dir = |t: Option<Vec3>| t.map(|t| t.to_array().map(f32::to_bits));
        let etas = [
            1.0,
            1.0003,
            1.33,
            1.5,
            2.42,
            0.75,
            1e-7,
            3e6,
            0.0,
            -1.0,
            -2.0,
            f32::INFINITY,
            f32::NAN,
        ];
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 40) as f32 / (1u64 << 24) as f32
        };
        let mut n_cases = 0;
        let normals = [Vec3::Z, Vec3::new(0.6, 0.0, 0.8), Vec3::new(0.0, -1.0, 0.0)];
        for n in normals {
            let (a, b) = n.any_orthonormal_pair();
            for k in 0..2000 {
                // Cosines uniform, and log-uniform toward grazing, on both sides; a few exact.
                let c = match k {
                    0 => 0.0,
                    1 => -0.0,
                    2 => 1.0,
                    3 => -1.0,
                    4 => f32::NAN,
                    _ if k % 2 == 0 => 2.0 * next() - 1.0,
                    _ => 10f32.powf(-7.0 * next()) * if next() < 0.5 { -1.0 } else { 1.0 },
                };
                let s = (1.0 - c * c).max(0.0).sqrt();
                let phi = core::f32::consts::TAU * next();
                let mut v = c * n + s * (phi.cos() * a + phi.sin() * b);
                if k == 5 {
                    v = n * 1.000_000_1; // |n·v| just above 1
                }
                for &eta_i in &etas {
                    for &eta_t in &etas {
                        let (f, t) = dielectric_and_refraction(v, n, eta_i, eta_t);
                        let cos = n.dot(v);
                        assert_eq!(
                            bits(f),
                            bits(Fresnel::Dielectric.reflectance(cos, eta_i, eta_t)),
                            "{v} {n} {eta_i} {eta_t}"
                        );
                        assert_eq!(dir(t), dir(crate::optics::refract(v, n, eta_i, eta_t)));
                        n_cases += 1;
                    }
                }
            }
        }
        assert_eq!(n_cases, 3 * 2000 * 169);
    }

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

    // The sign handling of Complex::sqrt and the zero test of Complex::div are reached by
    // fresnel_conductor only where their outcomes cannot show (a root with a negative imaginary
    // part needs κ < 0; a purely imaginary divisor arises at grazing incidence, where every
    // quotient has modulus 1), so they are tested here, against roots and quotients worked by
    // hand.
    #[test]
    fn complex_sqrt_is_the_principal_root_in_every_quadrant() {
        let cases = [
            ((3.0, 4.0), (2.0, 1.0)),
            ((3.0, -4.0), (2.0, -1.0)),
            ((-3.0, 4.0), (1.0, 2.0)),
            ((-3.0, -4.0), (1.0, -2.0)),
            ((0.0, 2.0), (1.0, 1.0)),
            ((0.0, -2.0), (1.0, -1.0)),
            ((-4.0, 0.0), (0.0, 2.0)),
            ((4.0, 0.0), (2.0, 0.0)),
            ((0.0, 0.0), (0.0, 0.0)),
        ];
        for ((re, im), (sr, si)) in cases {
            let s = Complex::new(re, im).sqrt();
            // Bit for bit: the root of x + 0i is √x + 0i, with the zero's sign.
            assert_eq!(
                (s.re.to_bits(), s.im.to_bits()),
                (f32::to_bits(sr), f32::to_bits(si)),
                "sqrt({re} + {im}i) = {} + {}i",
                s.re,
                s.im
            );
        }
    }

    #[test]
    fn complex_div_by_an_imaginary_number() {
        // (1 + 0i)/(0 + 2i) = −0.5i; (3 + 4i)/(0 − 1i) = −4 + 3i.
        let q = Complex::real(1.0).div(Complex::new(0.0, 2.0));
        assert_eq!((q.re, q.im), (0.0, -0.5));
        let q = Complex::new(3.0, 4.0).div(Complex::new(0.0, -1.0));
        assert_eq!((q.re, q.im), (-4.0, 3.0));
        // Division by zero gives 1, not NaN.
        let q = Complex::new(3.0, 4.0).div(Complex::new(0.0, 0.0));
        assert_eq!((q.re, q.im), (1.0, 0.0));
    }
}
