//! hall's development tools. The package has no code of its own: it owns the targets of hall's
//! repository whose dependencies are heavy or are system packages a machine may lack, so that
//! hall's own examples do not build them (see `Cargo.toml`): the property tests and the mesh
//! test in `tests/`, the mesh host and the chart in `examples/`, the benches in `benches/`, and
//! in `tools/tests` the header and layout checks and the Embree and valgrind tests, ignored
//! where their package is missing (see `build.rs`).
