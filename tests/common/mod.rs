//! Shared by the tests that build C and C++ programs against hall's C libraries.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// Builds libhall.a and libhall.so once per test binary, as a C project would (`cargo rustc
/// --features capi --crate-type staticlib --crate-type cdylib`), into `target/capi`, and returns
/// the directory that holds them.
///
/// Not `crate-type` in Cargo.toml: Rust users of hall then build only an rlib (cargo-c works
/// the same way), and the separate target directory keeps the test suite's rlib fingerprints
/// from changing. Test binaries that call this at the same time are serialized by cargo's lock.
pub fn c_libs() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let target = Path::new(env!("CARGO_TARGET_TMPDIR"))
            .parent()
            .unwrap()
            .join("capi");
        let status = Command::new(env!("CARGO"))
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .args([
                "rustc",
                "--lib",
                "--features",
                "capi",
                "--crate-type",
                "staticlib",
                "--crate-type",
                "cdylib",
            ])
            .arg("--target-dir")
            .arg(&target)
            .status()
            .expect("run cargo rustc");
        assert!(status.success(), "building the C libraries failed");
        let dir = target.join("debug");
        assert!(dir.join("libhall.a").exists() && dir.join("libhall.so").exists());
        dir
    })
}
