//! # hall
//!
//! The Hall & Greenberg (1983) illumination model and Whitted (1980) ray trees, as a library a
//! renderer can take one layer at a time: vector helpers ([`optics`]), Fresnel and attenuation
//! choices ([`fresnel`], [`attenuation`]), materials and lights ([`material`], [`light`]), and
//! the shading equation term by term ([`shading`]), and a ray-tree evaluator ([`trace`]) over
//! any host's geometry through the [`Scene`] trait, with example shapes ([`shapes`]). The C ABI
//! (`ffi`, feature `capi`) exposes the same layers to C and C++ through `include/hall.h`.
//!
//! ## Conventions
//!
//! - Every direction points **away** from the surface point: N (unit normal), L (to the light),
//!   V (to the viewer, the negated incoming ray direction). This is the lecture's and pbrt's
//!   convention; glam's `reflect`/`refract` use the opposite (GLSL) one.
//! - The shading functions take N facing the viewer (`N·V ≥ 0`); [`ShadingGeometry::facing`]
//!   flips it, and swaps the indices, for a ray that hits a surface from inside.
//! - Vectors are glam [`Vec3`] (f32); colors are linear RGB in their own type, [`Rgb`].
//!   Finite input never produces NaN or infinity; where a result does not exist (total internal
//!   reflection, an index-matched interface) a helper returns `None`.
//!
//! ## Example: one point lit by one light
//!
//! ```
//! use hall::{Light, Material, Rgb, ShadingGeometry, shading};
//! use glam::Vec3;
//!
//! let p = Vec3::ZERO;
//! let n = Vec3::Z; // outward normal
//! let v = Vec3::new(0.0, -0.6, 0.8); // toward the eye
//! let g = ShadingGeometry::facing(v, n, hall::ior::AIR, hall::ior::GLASS);
//! let light = Light::point(Vec3::new(0.0, 3.0, 4.0), Rgb::WHITE);
//! let sample = light.sample(p).unwrap();
//!
//! let m = Material::plastic(Rgb::new(0.8, 0.1, 0.1));
//! let terms = shading::shade_local(&m, &g, &[sample], &[Rgb::WHITE], Rgb::splat(0.05));
//! // The light sits in the mirror direction of V: a full highlight on top of the diffuse term.
//! assert!(terms.specular_reflection_lights.r > 0.0);
//! assert!(terms.diffuse_lights.r > terms.diffuse_lights.g);
//! assert_eq!(terms.specular_transmission_lights, Rgb::BLACK); // plastic does not transmit
//! let total = terms.total();
//! assert!(total.is_finite());
//! ```
#![deny(missing_docs)]
// `!(x >= 0.0)` is how this crate rejects NaN together with out-of-range values, and
// `x.max(lo).min(hi)` maps NaN to `lo` where `clamp` would pass it on: both are deliberate.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::manual_clamp)]

pub mod attenuation;
pub mod color;
#[cfg(feature = "capi")]
pub mod ffi;
pub mod fresnel;
pub mod light;
pub mod material;
pub mod offset;
pub mod optics;
pub mod record;
#[cfg(feature = "reference")]
pub mod reference;
pub mod shading;
pub mod shapes;
pub mod trace;

pub use attenuation::Attenuation;
pub use color::Rgb;
pub use fresnel::Fresnel;
pub use glam::Vec3;
pub use light::{Falloff, Light, LightSample};
pub use material::{Material, MaterialError, SpecularLobe, TransmissionLobe};
pub use offset::Offset;
pub use optics::{half_vector, ior, reflect, refract, transmission_half_vector};
pub use record::RayTree;
pub use shading::{PowerMethod, ShadingGeometry, Terms};
pub use trace::{
    Bottom, ColorTrace, Counters, HallShader, Hit, Medium, PhongShader, Ray, Scene, Settings,
    Shader, Trace, TraceError, Tracer,
};

/// The README's examples, compiled and run as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
