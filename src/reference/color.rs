//! The oracle's color type: [`Rgb64`], a linear RGB triple in f64.

use crate::color::Rgb;
use core::ops::{Add, AddAssign, Mul};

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
