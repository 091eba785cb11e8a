//! Fresnel in f64: [`Fresnel64`] (the choices of [`Fresnel`] with f64 data) and the scalar
//! formulas behind it (exact dielectric, Schlick, exact conductor).

use super::color::Rgb64;
use super::optics::good_index;
use crate::fresnel::Fresnel;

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
