//! # hall
//!
//! The Hall & Greenberg (1983) illumination model and Whitted (1980) ray trees, as a library a
//! renderer can take one layer at a time: vector helpers ([`optics`]), Fresnel and attenuation
//! choices ([`fresnel`], [`attenuation`]), materials and lights ([`material`], [`light`]), and
//! the shading equation term by term ([`shading`]), and a ray-tree evaluator ([`tracer`]) over
//! any host's geometry through the [`Scene`] trait, with intersection helpers that bound their
//! hit points' error ([`intersect`]), and whole images through a camera ([`render`]); example
//! shapes and scenes are the `shapes` feature's (`hall::shapes`). The C ABI
//! (`ffi`, feature `capi`) exposes the same layers to C and C++ through `include/hall.h`.
//!
//! ## Conventions
//!
//! - Every direction points **away** from the surface point: N (unit normal), L (to the light),
//!   V (to the viewer, the negated incoming ray direction). This is Hall's and pbrt's
//!   convention; glam's `reflect`/`refract` use the opposite (GLSL) one.
//! - The shading functions take N facing the viewer (`N·V ≥ 0`); [`ShadingGeometry::facing`]
//!   flips it, and swaps the indices, for a ray that hits a surface from inside.
//! - Vectors are glam [`Vec3`] (f32); colors are linear RGB in their own type, [`Rgb`].
//!   Finite input never produces NaN or infinity; where a result does not exist (total internal
//!   reflection, an index-matched interface) a helper returns `None`.
//!
//! ## Example: a host's own geometry, with a texture
//!
//! A host implements [`Scene`] over its geometry: closest hits that name a material of its
//! table (validated once, by [`Materials::new`]) and may carry a per-hit diffuse color
//! ([`Hit::diffuse`]), here a checkerboard computed from the hit point. The helpers of
//! [`intersect`] compute each hit with the error bound the tracer's offsets need (and a
//! sphere's exit for a ray from inside, as transmitted rays are).
//!
//! ```
//! use hall::intersect::{Plane, Sphere};
//! use hall::record::{Outcome, RayTree};
//! use hall::{Hit, Light, Lights, Material, Materials, Ray, RayKind, Rgb, Scene, Settings, Tracer, Vec3};
//!
//! /// The floor y = 0, checkered, under a mirror sphere.
//! struct MyScene {
//!     ball: Sphere,
//!     floor: Plane,
//!     materials: Materials,
//!     lights: Lights,
//! }
//!
//! impl Scene for MyScene {
//!     fn intersect(&self, ray: &Ray) -> Option<Hit> {
//!         match (self.ball.intersect(ray), self.floor.intersect(ray)) {
//!             (Some(b), f) if f.is_none_or(|f| b.t < f.t) => Some(b.hit(1)), // the mirror
//!             (_, Some(f)) => {
//!                 let p = f.point;
//!                 let odd = (p.x.floor() + p.z.floor()) as i64 % 2 != 0;
//!                 let color = if odd { Rgb::new(0.8, 0.1, 0.1) } else { Rgb::splat(0.8) };
//!                 Some(Hit {
//!                     diffuse: Some(color), // replaces material 0's Fdr at this point
//!                     ..f.hit(0)
//!                 })
//!             }
//!             _ => None,
//!         }
//!     }
//!     fn materials(&self) -> &Materials {
//!         &self.materials
//!     }
//!     fn lights(&self) -> &Lights {
//!         &self.lights
//!     }
//! }
//!
//! let scene = MyScene {
//!     ball: Sphere::new(Vec3::new(0.0, 1.0, 0.0), 1.0)?,
//!     floor: Plane::new(Vec3::ZERO, Vec3::Y)?,
//!     materials: Materials::new(vec![Material::matte(Rgb::WHITE), Material::mirror()])?,
//!     lights: Lights::new(vec![Light::point(Vec3::new(2.0, 5.0, 3.0), Rgb::WHITE)])?,
//! };
//! let tracer = Tracer::new(Settings::default())?;
//! let eye = Vec3::new(0.0, 1.5, 5.0);
//! let floor = tracer.trace(&scene, eye, Vec3::new(0.3, -0.4, -1.0))?;
//! assert!(floor.color.max_channel() > 0.0 && floor.counters.reflection == 0);
//! let mut tree = RayTree::new();
//! let ball = tracer.trace_with(&scene, eye, Vec3::new(0.0, -0.25, -1.0), &mut tree)?;
//! assert_eq!(ball.first.map(|h| h.material), Some(1)); // the mirror...
//! let bounce = tree.nodes.iter().find(|n| n.kind == RayKind::Reflection).unwrap();
//! assert_eq!(ball.counters.reflection, 1); // ...reflects once,
//! assert_eq!((bounce.outcome, bounce.point.map(|p| p.y)), (Outcome::Hit, Some(0.0))); // onto the floor
//! assert!(ball.color.min_channel() > 0.0); // which the light shows in it
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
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

// The source tree shows the layers: `src/model/` holds Hall's model (no module there uses the
// tree), `src/tree/` Whitted's tree over a host's geometry; `error` and `offset` serve both,
// `render` (images) sits on the tree, and `ffi` translates for C. Each module has one public
// path, at the crate root (`hall::optics`, `hall::tracer`, ...): the two directories are a
// reading order, not a level of paths.
mod model;
mod tree;

pub use model::{attenuation, color, fresnel, light, material, optics, shading, spectral};
pub use tree::{bound, intersect, record, scene, settings, shader, tracer};

pub mod error;
#[cfg(all(test, feature = "shapes"))]
mod fast_paths;
#[cfg(feature = "capi")]
pub mod ffi;
pub mod offset;
#[cfg(feature = "reference")]
pub mod reference;
pub mod render;
#[cfg(feature = "shapes")]
pub mod shapes;

pub use attenuation::Attenuation;
pub use color::Rgb;
pub use error::{PrepareError, Problem, RayKind, TraceError};
pub use fresnel::Fresnel;
pub use glam::Vec3;
pub use light::{Falloff, Light, LightSample};
pub use material::{Material, SpecularLobe, TransmissionLobe};
pub use offset::Offset;
pub use optics::{half_vector, ior, reflect, refract, transmission_half_vector};
pub use record::RayTree;
pub use render::{Camera, Image, ImageError, ImageOptions, Samples};
pub use scene::{Hit, Lights, Materials, Ray, Scene};
pub use settings::{Bottom, ErrorUnit, Medium, Settings};
pub use shader::{HallShader, PhongShader, Shader};
pub use shading::{PowerMethod, ShadingGeometry, Terms};
pub use spectral::{Band, Bands, Dispersion, IndexConvention};
pub use tracer::{ColorTrace, Counters, FirstHit, Trace, Tracer};

/// The README's examples, compiled and run as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
