//! The C ABI (feature `capi`): `hall_*` functions and `#[repr(C)]` types, from which cbindgen
//! generates `include/hall.h`. This module tree is the only home of `extern "C"` and of
//! boundary `unsafe`; the rest of the crate never depends on it.
//!
//! Conventions, as the header states them to C readers:
//! - Pure helpers return values. Anything that can fail returns a [`hall_status`] and writes
//!   its results through out-pointers, **only on success**.
//! - No panic crosses the boundary: every entry point body runs inside one panic guard
//!   (`guard`) and reports [`hall_status::Panic`] (or a documented fallback value).
//! - Values that C supplies for an enum are taken as `uint32_t` and converted with `TryFrom`:
//!   an out-of-range Rust enum would be undefined behaviour.
//! - Null pointers, misaligned pointers, NaN or infinite inputs, counts that do not fit and
//!   callbacks returning nonsense each give a status, never undefined behaviour.
//! - No global state: every entry point is thread-safe and re-entrant; the host owns all memory.

#![allow(non_camel_case_types)]

mod helpers;
mod shade;
mod trace;

pub use helpers::*;
pub use shade::*;
pub use trace::*;

use crate::attenuation::Attenuation;
use crate::color::Rgb;
use crate::fresnel::Fresnel;
use crate::light::{Falloff, Light};
use crate::material::{Material, SpecularLobe, TransmissionLobe};
use core::ffi::c_char;
use glam::Vec3;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// A 3-vector of floats: a point (scene units) or a direction.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct hall_vec3 {
    /// x component.
    pub x: f32,
    /// y component.
    pub y: f32,
    /// z component.
    pub z: f32,
}

/// A linear RGB color (not sRGB-encoded).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct hall_rgb {
    /// Red channel.
    pub r: f32,
    /// Green channel.
    pub g: f32,
    /// Blue channel.
    pub b: f32,
}

impl From<hall_vec3> for Vec3 {
    #[inline]
    fn from(v: hall_vec3) -> Self {
        Vec3::new(v.x, v.y, v.z)
    }
}

impl From<Vec3> for hall_vec3 {
    #[inline]
    fn from(v: Vec3) -> Self {
        hall_vec3 {
            x: v.x,
            y: v.y,
            z: v.z,
        }
    }
}

impl From<hall_rgb> for Rgb {
    #[inline]
    fn from(c: hall_rgb) -> Self {
        Rgb::new(c.r, c.g, c.b)
    }
}

impl From<Rgb> for hall_rgb {
    #[inline]
    fn from(c: Rgb) -> Self {
        hall_rgb {
            r: c.r,
            g: c.g,
            b: c.b,
        }
    }
}

/// What a fallible entry point reports. `HALL_STATUS_OK` is 0; every other value is a failure
/// and means no output was written (except where a batch entry point says otherwise).
/// [`hall_status_str`] names every code.
#[repr(u32)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum hall_status {
    /// Success.
    #[default]
    Ok = 0,
    /// A required pointer was NULL.
    NullArgument = 1,
    /// An argument was out of range: NaN or infinite where a finite value is needed, a zero
    /// vector, an index of refraction ≤ 0, an unknown enum value, a count that does not fit, or
    /// a misaligned pointer.
    InvalidArgument = 2,
    /// A material failed validation (negative or non-finite coefficient or color, negative
    /// exponent, index not positive and finite, unknown enum value).
    InvalidMaterial = 3,
    /// A scene callback returned an unusable hit: NaN or non-positive distance, a non-finite
    /// point, a negative or non-finite error bound, a zero or non-finite normal, a material index
    /// past the table, or a return value other than 0, 1 or negative (an occlusion callback: other
    /// than 0 or negative); or an unusable color: a
    /// NaN, infinite or negative shadow transmittance or background radiance.
    InvalidHit = 4,
    /// A scene callback reported failure (returned a negative value).
    CallbackFailed = 5,
    /// hall panicked internally (a bug in hall); the call had no effect.
    Panic = 6,
}

/// Returns a static, NUL-terminated English name for a status code. Never NULL: unknown codes
/// give "unknown status". The string is owned by hall and valid for the life of the program.
#[unsafe(no_mangle)]
pub extern "C" fn hall_status_str(status: u32) -> *const c_char {
    let s: &'static [u8] = match status {
        0 => b"ok\0",
        1 => b"null argument\0",
        2 => b"invalid argument\0",
        3 => b"invalid material\0",
        4 => b"invalid hit from a scene callback\0",
        5 => b"scene callback failed\0",
        6 => b"internal panic\0",
        _ => b"unknown status\0",
    };
    s.as_ptr().cast()
}

/// Returns the crate version ("MAJOR.MINOR.PATCH"), a static NUL-terminated string owned by
/// hall. Never NULL.
#[unsafe(no_mangle)]
pub extern "C" fn hall_version() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr().cast()
}

/// Runs `f` inside a panic guard, returning `fallback` if it panics. Every entry point's body
/// runs inside one.
#[inline]
pub(crate) fn guard<T>(fallback: T, f: impl FnOnce() -> T) -> T {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or(fallback)
}

/// Returns a shared reference for a C pointer, or the status for a NULL or misaligned one.
///
/// # Safety
/// A non-null, aligned `p` must point to a valid `T` for the returned lifetime.
#[inline]
pub(crate) unsafe fn arg<'a, T>(p: *const T) -> Result<&'a T, hall_status> {
    if p.is_null() {
        return Err(hall_status::NullArgument);
    }
    if !p.is_aligned() {
        return Err(hall_status::InvalidArgument);
    }
    // SAFETY: non-null and aligned; validity is the caller's contract.
    Ok(unsafe { &*p })
}

/// Returns a slice for a C pointer and count; a NULL pointer is allowed only with count 0.
///
/// # Safety
/// A non-null, aligned `p` must point to `count` valid `T`s for the returned lifetime.
#[inline]
pub(crate) unsafe fn slice_arg<'a, T>(p: *const T, count: usize) -> Result<&'a [T], hall_status> {
    if count == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(hall_status::NullArgument);
    }
    if !p.is_aligned()
        || count
            .checked_mul(size_of::<T>())
            .is_none_or(|b| b > isize::MAX as usize)
    {
        return Err(hall_status::InvalidArgument);
    }
    // SAFETY: non-null, aligned, size fits isize; validity is the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts(p, count) })
}

/// Checks an out-pointer: non-null and aligned.
#[inline]
pub(crate) fn out_arg<T>(p: *mut T) -> Result<(), hall_status> {
    if p.is_null() {
        Err(hall_status::NullArgument)
    } else if !p.is_aligned() {
        Err(hall_status::InvalidArgument)
    } else {
        Ok(())
    }
}

/// Checks an out-pointer to `count` elements as [`slice_arg`] checks an in-pointer: NULL is
/// allowed only with count 0, and `count` elements must fit in `isize::MAX` bytes.
#[inline]
pub(crate) fn out_slice_arg<T>(p: *mut T, count: usize) -> Result<(), hall_status> {
    if count == 0 {
        return Ok(());
    }
    out_arg(p)?;
    if count
        .checked_mul(size_of::<T>())
        .is_none_or(|b| b > isize::MAX as usize)
    {
        return Err(hall_status::InvalidArgument);
    }
    Ok(())
}

/// The kind of a [`hall_fresnel`] (`uint32_t` in C).
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum hall_fresnel_kind {
    /// The lecture's constant color: `color`.
    Constant = 0,
    /// Schlick's approximation with F0 from the indices.
    Schlick = 1,
    /// Schlick's approximation with the colored F0 `color`.
    SchlickF0 = 2,
    /// Exact unpolarized dielectric Fresnel from the indices.
    Dielectric = 3,
    /// Conductor with complex index `eta + i k` per channel.
    Conductor = 4,
}

/// A material's Fresnel choice. `kind` is a `hall_fresnel_kind` value; `color` is used by
/// CONSTANT (the color) and SCHLICK_F0 (F0); `eta` and `k` by CONDUCTOR.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct hall_fresnel {
    /// A `hall_fresnel_kind` value.
    pub kind: u32,
    /// The constant color, or F0.
    pub color: hall_rgb,
    /// Conductor: real part of the index per channel.
    pub eta: hall_rgb,
    /// Conductor: extinction coefficient per channel (≥ 0).
    pub k: hall_rgb,
}

/// The kind of a [`hall_attenuation`] (`uint32_t` in C).
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum hall_attenuation_kind {
    /// No attenuation.
    None = 0,
    /// Hall's T^D, `value` = T per unit distance in [0, 1].
    Exponential = 1,
    /// Glassner's 1/(1 + aD), `value` = a ≥ 0.
    Glassner = 2,
}

/// Attenuation over distance: `kind` is a `hall_attenuation_kind` value.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct hall_attenuation {
    /// A `hall_attenuation_kind` value.
    pub kind: u32,
    /// T for EXPONENTIAL, a for GLASSNER.
    pub value: hall_rgb,
}

/// The lobe of the reflected highlight (`uint32_t` in C).
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum hall_specular_lobe {
    /// Hall's (N·H)^n.
    HalfVector = 0,
    /// Phong's (R·V)^n, clamped at 0.
    Phong = 1,
}

/// The lobe of the transmitted highlight (`uint32_t` in C).
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum hall_transmission_lobe {
    /// Hall's (−N·H')^n'.
    HalfVector = 0,
    /// The Phong-like (T·L)^n'.
    Phong = 1,
}

/// Every coefficient of the Hall model for one surface (see the Rust `hall::Material`):
/// I = ksr Σ Il Fsr (N·H)^n + kst Σ Il Fst (−N·H')^n' + kdr Σ Il Fdr (N·L), plus
/// ksr Isr Fsr Tr^D + kst Ist Fst Tt^D + kdr Ia Fdr.
///
/// Fill it from a preset with `hall_material_preset` and adjust fields. `ior` is the index of the
/// material's inside, `tt` the attenuation inside it, `tr` that of reflected segments.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct hall_material {
    /// Specular reflection coefficient.
    pub ksr: f32,
    /// Specular transmission coefficient.
    pub kst: f32,
    /// Diffuse reflection coefficient.
    pub kdr: f32,
    /// Fresnel reflectance choice.
    pub fsr: hall_fresnel,
    /// Fresnel transmittance choice.
    pub fst: hall_fresnel,
    /// Diffuse color.
    pub fdr: hall_rgb,
    /// Exponent of the reflected highlight (≥ 0; infinity allowed).
    pub n: f32,
    /// Exponent of the transmitted highlight (≥ 0; infinity allowed).
    pub n_t: f32,
    /// Refractive index of the inside (> 0).
    pub ior: f32,
    /// Attenuation of reflected segments.
    pub tr: hall_attenuation,
    /// Attenuation inside the material.
    pub tt: hall_attenuation,
    /// A `hall_specular_lobe` value.
    pub specular_lobe: u32,
    /// A `hall_transmission_lobe` value.
    pub transmission_lobe: u32,
}

/// The kind of a [`hall_light`] (`uint32_t` in C).
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum hall_light_kind {
    /// A point light at `vector`.
    Point = 0,
    /// A light at infinity in direction `vector` (toward the light; normalized by hall).
    Directional = 1,
}

/// Distance falloff of a point light (`uint32_t` in C).
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum hall_falloff {
    /// None: Hall's model.
    None = 0,
    /// 1/r².
    InverseSquare = 1,
}

/// A light. `kind` is a `hall_light_kind` value; `vector` is the position of a point light or
/// the direction toward a directional one; `falloff` a `hall_falloff` value (point lights).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct hall_light {
    /// A `hall_light_kind` value.
    pub kind: u32,
    /// Position (POINT) or direction toward the light (DIRECTIONAL).
    pub vector: hall_vec3,
    /// Color and intensity.
    pub intensity: hall_rgb,
    /// A `hall_falloff` value.
    pub falloff: u32,
}

fn finite_rgb(c: hall_rgb) -> bool {
    c.r.is_finite() && c.g.is_finite() && c.b.is_finite()
}

impl TryFrom<&hall_fresnel> for Fresnel {
    type Error = hall_status;
    fn try_from(f: &hall_fresnel) -> Result<Self, hall_status> {
        Ok(match f.kind {
            0 => Fresnel::Constant(f.color.into()),
            1 => Fresnel::Schlick,
            2 => Fresnel::SchlickF0(f.color.into()),
            3 => Fresnel::Dielectric,
            4 => Fresnel::Conductor {
                eta: f.eta.into(),
                k: f.k.into(),
            },
            _ => return Err(hall_status::InvalidMaterial),
        })
    }
}

impl From<&Fresnel> for hall_fresnel {
    fn from(f: &Fresnel) -> Self {
        let mut out = hall_fresnel::default();
        match *f {
            Fresnel::Constant(c) => {
                out.kind = hall_fresnel_kind::Constant as u32;
                out.color = c.into();
            }
            Fresnel::Schlick => out.kind = hall_fresnel_kind::Schlick as u32,
            Fresnel::SchlickF0(c) => {
                out.kind = hall_fresnel_kind::SchlickF0 as u32;
                out.color = c.into();
            }
            Fresnel::Dielectric => out.kind = hall_fresnel_kind::Dielectric as u32,
            Fresnel::Conductor { eta, k } => {
                out.kind = hall_fresnel_kind::Conductor as u32;
                out.eta = eta.into();
                out.k = k.into();
            }
        }
        out
    }
}

impl TryFrom<&hall_attenuation> for Attenuation {
    type Error = hall_status;
    fn try_from(a: &hall_attenuation) -> Result<Self, hall_status> {
        Ok(match a.kind {
            0 => Attenuation::None,
            1 => Attenuation::Exponential(a.value.into()),
            2 => Attenuation::Glassner(a.value.into()),
            _ => return Err(hall_status::InvalidArgument),
        })
    }
}

impl From<&Attenuation> for hall_attenuation {
    fn from(a: &Attenuation) -> Self {
        match *a {
            Attenuation::None => hall_attenuation::default(),
            Attenuation::Exponential(t) => hall_attenuation {
                kind: hall_attenuation_kind::Exponential as u32,
                value: t.into(),
            },
            Attenuation::Glassner(a) => hall_attenuation {
                kind: hall_attenuation_kind::Glassner as u32,
                value: a.into(),
            },
        }
    }
}

impl TryFrom<&hall_material> for Material {
    type Error = hall_status;
    /// Converts and validates: unknown enum values and materials that fail
    /// [`Material::validate`] give [`hall_status::InvalidMaterial`].
    fn try_from(m: &hall_material) -> Result<Self, hall_status> {
        let bad = |_| hall_status::InvalidMaterial;
        let mat = Material {
            ksr: m.ksr,
            kst: m.kst,
            kdr: m.kdr,
            fsr: Fresnel::try_from(&m.fsr)?,
            fst: Fresnel::try_from(&m.fst)?,
            fdr: m.fdr.into(),
            n: m.n,
            n_t: m.n_t,
            ior: m.ior,
            tr: Attenuation::try_from(&m.tr).map_err(bad)?,
            tt: Attenuation::try_from(&m.tt).map_err(bad)?,
            specular_lobe: match m.specular_lobe {
                0 => SpecularLobe::HalfVector,
                1 => SpecularLobe::Phong,
                _ => return Err(hall_status::InvalidMaterial),
            },
            transmission_lobe: match m.transmission_lobe {
                0 => TransmissionLobe::HalfVector,
                1 => TransmissionLobe::Phong,
                _ => return Err(hall_status::InvalidMaterial),
            },
        };
        mat.validate().map_err(|_| hall_status::InvalidMaterial)?;
        Ok(mat)
    }
}

impl From<&Material> for hall_material {
    fn from(m: &Material) -> Self {
        hall_material {
            ksr: m.ksr,
            kst: m.kst,
            kdr: m.kdr,
            fsr: (&m.fsr).into(),
            fst: (&m.fst).into(),
            fdr: m.fdr.into(),
            n: m.n,
            n_t: m.n_t,
            ior: m.ior,
            tr: (&m.tr).into(),
            tt: (&m.tt).into(),
            specular_lobe: match m.specular_lobe {
                SpecularLobe::HalfVector => 0,
                SpecularLobe::Phong => 1,
            },
            transmission_lobe: match m.transmission_lobe {
                TransmissionLobe::HalfVector => 0,
                TransmissionLobe::Phong => 1,
            },
        }
    }
}

impl TryFrom<&hall_light> for Light {
    type Error = hall_status;
    /// Unknown kinds or falloffs, non-finite vectors or intensities, negative intensities and a
    /// zero direction give [`hall_status::InvalidArgument`].
    fn try_from(l: &hall_light) -> Result<Self, hall_status> {
        let v = Vec3::from(l.vector);
        let i = Rgb::from(l.intensity);
        if !v.is_finite() || !finite_rgb(l.intensity) || i.min_channel() < 0.0 {
            return Err(hall_status::InvalidArgument);
        }
        match l.kind {
            0 => Ok(Light::Point {
                position: v,
                intensity: i,
                falloff: match l.falloff {
                    0 => Falloff::None,
                    1 => Falloff::InverseSquare,
                    _ => return Err(hall_status::InvalidArgument),
                },
            }),
            1 => {
                let d = crate::optics::normalize(v).ok_or(hall_status::InvalidArgument)?;
                Ok(Light::Directional {
                    direction: d,
                    intensity: i,
                })
            }
            _ => Err(hall_status::InvalidArgument),
        }
    }
}

impl From<&Light> for hall_light {
    /// The light as C sees it (the inverse of the `TryFrom` above for every valid light).
    fn from(l: &Light) -> Self {
        match *l {
            Light::Point {
                position,
                intensity,
                falloff,
            } => hall_light {
                kind: 0,
                vector: position.into(),
                intensity: intensity.into(),
                falloff: match falloff {
                    Falloff::None => 0,
                    Falloff::InverseSquare => 1,
                },
            },
            Light::Directional {
                direction,
                intensity,
            } => hall_light {
                kind: 1,
                vector: direction.into(),
                intensity: intensity.into(),
                falloff: 0,
            },
        }
    }
}

// The layouts C sees; tests/c/bad_input.c and examples/c/host.cpp assert the same numbers.
const _: () = {
    assert!(size_of::<hall_vec3>() == 12 && align_of::<hall_vec3>() == 4);
    assert!(size_of::<hall_rgb>() == 12 && align_of::<hall_rgb>() == 4);
    assert!(size_of::<hall_fresnel>() == 40);
    assert!(size_of::<hall_attenuation>() == 16);
    assert!(size_of::<hall_material>() == 156 && align_of::<hall_material>() == 4);
    assert!(size_of::<hall_light>() == 32);
    assert!(size_of::<hall_status>() == 4);
};

#[cfg(test)]
mod tests {
    use crate::optics::ior;

    /// The header's hand-written macros (cbindgen.toml) carry the Rust constants' values.
    #[test]
    fn header_macros_match_the_rust_constants() {
        let h = include_str!("../../include/hall.h");
        let value = |name: &str| -> f32 {
            let line = h
                .lines()
                .find(|l| l.starts_with(&format!("#define {name} ")))
                .unwrap_or_else(|| panic!("{name} missing from include/hall.h"));
            line.rsplit(' ')
                .next()
                .unwrap()
                .trim_end_matches('f')
                .parse()
                .unwrap()
        };
        for (name, v) in [
            ("HALL_IOR_VACUUM", ior::VACUUM),
            ("HALL_IOR_AIR", ior::AIR),
            ("HALL_IOR_WATER", ior::WATER),
            ("HALL_IOR_GLASS", ior::GLASS),
            ("HALL_IOR_SALT", ior::SALT),
            ("HALL_IOR_SAPPHIRE", ior::SAPPHIRE),
            ("HALL_IOR_DIAMOND", ior::DIAMOND),
            ("HALL_MAX_DEPTH_CAP", crate::trace::MAX_DEPTH_CAP as f32),
        ] {
            assert_eq!(value(name), v, "{name}");
        }
    }
}
