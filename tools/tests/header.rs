//! The committed C header is what cbindgen generates from src/ffi, byte for byte.
//! `HALL_BLESS=1 cargo test -p hall-tools --test header` rewrites include/hall.h. (In the
//! `tools` package so that cbindgen, and the syn it pulls in, builds only for this test.)

use core::ffi::CStr;
use std::path::Path;

#[path = "../../tests/common/mod.rs"]
mod common;

/// hall's directory (the repository root), which cbindgen reads as a crate.
fn hall_dir() -> &'static Path {
    common::root()
}

#[test]
fn committed_header_matches_generated() {
    let dir = hall_dir();
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("cbindgen.toml");
    let bindings = cbindgen::Builder::new()
        .with_crate(dir)
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header");
    let mut generated = Vec::new();
    bindings.write(&mut generated);
    let path = dir.join("include/hall.h");
    if std::env::var_os("HALL_BLESS").is_some() {
        std::fs::write(&path, &generated).expect("write include/hall.h");
        return;
    }
    let committed = std::fs::read(&path).unwrap_or_default();
    if committed != generated {
        let (c, g) = (
            String::from_utf8_lossy(&committed),
            String::from_utf8_lossy(&generated),
        );
        let first = c.lines().zip(g.lines()).position(|(a, b)| a != b);
        panic!(
            "include/hall.h is stale (first difference at line {}); regenerate with \
             HALL_BLESS=1 cargo test -p hall-tools --test header",
            first.map_or(c.lines().count().min(g.lines().count()), |i| i) + 1
        );
    }
}

/// The version macros in the header follow hall's Cargo.toml, as the library reports it (this
/// package's own version is not hall's).
#[test]
fn header_version_matches_the_crate() {
    let h = std::fs::read_to_string(hall_dir().join("include/hall.h")).unwrap();
    // SAFETY: hall_version returns a static NUL-terminated string, never NULL.
    let version = unsafe { CStr::from_ptr(hall::ffi::hall_version()) };
    let v: Vec<&str> = version.to_str().unwrap().split('.').collect();
    assert_eq!(
        v.len(),
        3,
        "hall_version() is MAJOR.MINOR.PATCH: {version:?}"
    );
    for (name, value) in ["MAJOR", "MINOR", "PATCH"].iter().zip(v) {
        let line = format!("#define HALL_VERSION_{name} {value}");
        assert!(h.contains(&line), "include/hall.h lacks `{line}`");
    }
}

/// The header declares only `hall_` names (and `HALL_` macros): no Rust type leaks into the C
/// namespace, where it could collide with a host's own (cbindgen emits opaque typedefs for
/// crate types unless cbindgen.toml excludes them).
#[test]
fn header_declares_only_prefixed_names() {
    let h = std::fs::read_to_string(hall_dir().join("include/hall.h")).unwrap();
    let ident = |s: &str| -> String {
        s.trim_start_matches(['*', '('])
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect()
    };
    for line in h.lines() {
        let words: Vec<&str> = line.split_whitespace().collect();
        let name = match words.as_slice() {
            ["typedef", "struct" | "enum", _tag, name, ..] => ident(name),
            ["typedef", "struct" | "enum", tag, ..] => ident(tag),
            ["struct" | "enum", tag, ..] if !line.starts_with(' ') => ident(tag),
            ["}", name, ..] if line.ends_with(';') => ident(name),
            ["typedef", _ty, name, ..] => ident(name),
            ["#define", name, ..] => ident(name),
            _ => continue,
        };
        if name.is_empty() || name == "HALL_H" {
            continue;
        }
        assert!(
            name.starts_with("hall_") || name.starts_with("HALL_"),
            "include/hall.h declares the unprefixed name `{name}`: {line}"
        );
    }
}
