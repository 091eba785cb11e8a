//! hall's development tools. The package has no code of its own: it owns the targets whose
//! dependencies are heavy or are system packages a machine may lack, so that hall's own examples
//! do not build them (see `Cargo.toml`): the benches in the repository's `benches/`, the chart
//! `examples/tradeoff.rs`, and in `tools/tests` the header check and the Embree and valgrind
//! tests, ignored where their package is missing (see `build.rs`).
