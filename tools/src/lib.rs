//! hall's development tools. The package exists for its tests (`tools/tests`), which need system
//! packages that a machine may lack; see `build.rs`.
