//! Shared by the tests (here and in `tools/tests`, which include this file by path): building
//! and running C and C++ programs against hall's C libraries, [`cases`] for the property tests'
//! case counts, and in the submodules the test scenes and hosts.
#![allow(dead_code)]

pub mod c_host;
pub mod c_twins;
pub mod host;
pub mod model;
pub mod scenes;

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
            .current_dir(root())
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

/// The hall repository's root: this package's directory, or its parent for the `tools` package
/// (whose tests include this file too).
pub fn root() -> &'static Path {
    static ROOT: OnceLock<PathBuf> = OnceLock::new();
    ROOT.get_or_init(|| {
        let here = Path::new(env!("CARGO_MANIFEST_DIR"));
        here.ancestors()
            .find(|d| d.join("include/hall.h").exists())
            .expect("the hall repository root (with include/hall.h) above this package")
            .to_path_buf()
    })
}

pub fn work_dir() -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("capi-tests");
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn libs() -> &'static Path {
    c_libs()
}

pub enum Link {
    Static,
    Shared,
}

pub fn compile(sources: &[&str], out: &str, cpp: bool, link: Link) -> PathBuf {
    let exe = work_dir().join(out);
    let compiler = if cpp {
        std::env::var("CXX").unwrap_or_else(|_| "c++".into())
    } else {
        std::env::var("CC").unwrap_or_else(|_| "cc".into())
    };
    let mut cmd = Command::new(compiler);
    if cpp {
        cmd.args(["-std=c++17", "-Wall", "-Wextra", "-Werror"]);
    } else {
        cmd.args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"]);
    }
    cmd.arg("-O1")
        .arg("-g")
        .arg("-I")
        .arg(root().join("include"));
    for s in sources {
        cmd.arg(root().join(s));
    }
    cmd.arg("-o").arg(&exe);
    let dir = libs();
    match link {
        Link::Static => {
            cmd.arg(dir.join("libhall.a"));
        }
        Link::Shared => {
            cmd.arg("-L")
                .arg(dir)
                .arg("-lhall")
                .arg(format!("-Wl,-rpath,{}", dir.display()));
        }
    }
    cmd.args(["-lpthread", "-ldl", "-lm"]);
    let o = cmd.output().expect("run the C compiler");
    assert!(
        o.status.success(),
        "compiling {sources:?} failed:\n{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    exe
}

pub fn run(exe: &Path, args: &[&str]) -> String {
    let o = Command::new(exe)
        .args(args)
        .output()
        .expect("run the C program");
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        o.status.success(),
        "{} {args:?} failed ({}):\n{out}{}",
        exe.display(),
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
    out
}

/// `n` property-test cases, or `n` times `HALL_PROPTEST_SCALE` when that is set to a positive
/// integer: a soak run of the property tests (docs/testing.md), which fix their case counts
/// in code and so ignore proptest's own `PROPTEST_CASES`. The tests scale proptest's limits on
/// rejected cases the same way (its defaults, or `PROPTEST_MAX_GLOBAL_REJECTS` and
/// `PROPTEST_MAX_LOCAL_REJECTS`), so that a long run of a test that filters its inputs does
/// not abort on the absolute limits.
pub fn cases(n: u32) -> u32 {
    match std::env::var("HALL_PROPTEST_SCALE")
        .ok()
        .and_then(|s| s.parse::<u32>().ok())
    {
        Some(k) if k > 0 => n.saturating_mul(k),
        _ => n,
    }
}
