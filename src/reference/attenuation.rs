//! Attenuation in f64: [`Attenuation64`], the choices of [`Attenuation`] with f64 data.

use super::color::Rgb64;
use crate::attenuation::Attenuation;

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
