//! Support code shared by `examples/mesh.rs`, the tests that render meshes (`tests/mesh.rs`,
//! `tools/tests/embree.rs`) and `benches/capi.rs`: triangle meshes with per-vertex normals, a
//! [`hall::Scene`] over them built on the `obvhs` BVH crate, and the scene that both real hosts
//! (this Rust one and the Embree C++ one, `examples/embree/host.cpp`) build in code.
//!
//! Not a library module: the BVH crate is a dev-dependency, so this code lives beside the
//! examples and is pulled in with `#[path]`.

pub mod mesh;
pub mod render;
pub mod scene;
