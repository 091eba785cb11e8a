//! Finds the system packages that some tests need and tells the tests with a cfg:
//! `hall_has_embree` (Debian's libembree-dev: Embree 3's header and library) and
//! `hall_has_valgrind` (a `valgrind` that runs). A test whose package is missing is ignored,
//! visibly, with the install line as the reason. With `HALL_REQUIRE_SYSTEM_TESTS=1` both cfgs are
//! set whatever is installed, so those tests run and a missing package fails them, naming what
//! to install (`.ci/run` sets it).

use std::path::Path;
use std::process::{Command, Stdio};

const EMBREE_HEADER: &str = "/usr/include/embree3/rtcore.h";

fn main() {
    println!("cargo::rustc-check-cfg=cfg(hall_has_embree)");
    println!("cargo::rustc-check-cfg=cfg(hall_has_valgrind)");
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-env-changed=HALL_REQUIRE_SYSTEM_TESTS");
    println!("cargo::rerun-if-env-changed=PATH");
    // Installing or removing a Debian package rewrites dpkg's status file: look again then.
    // (Where it does not exist cargo reruns this script every build, which costs little.)
    println!("cargo::rerun-if-changed=/var/lib/dpkg/status");
    // And whenever the files probed change, appear or go (a missing one makes cargo rerun this
    // script on every build, which is cheap when there is nothing to probe).
    println!("cargo::rerun-if-changed={EMBREE_HEADER}");
    for dir in std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default()) {
        let v = dir.join("valgrind");
        if v.exists() {
            println!("cargo::rerun-if-changed={}", v.display());
        }
    }

    let require = std::env::var("HALL_REQUIRE_SYSTEM_TESTS").is_ok_and(|v| v == "1");
    if require || embree() {
        println!("cargo::rustc-cfg=hall_has_embree");
    }
    if require || valgrind() {
        println!("cargo::rustc-cfg=hall_has_valgrind");
    }
}

/// Embree 3's header is there and a C++ compiler can link a program against its library.
fn embree() -> bool {
    if !Path::new(EMBREE_HEADER).exists() {
        return false;
    }
    let out = std::env::var("OUT_DIR").expect("cargo sets OUT_DIR");
    let src = Path::new(&out).join("probe_embree.cpp");
    let exe = Path::new(&out).join("probe_embree");
    let ok = std::fs::write(
        &src,
        "#include <embree3/rtcore.h>\nint main() { RTCDevice d = rtcNewDevice(nullptr); \
         rtcReleaseDevice(d); return 0; }\n",
    )
    .is_ok();
    ok && Command::new(std::env::var("CXX").unwrap_or_else(|_| "c++".into()))
        .arg(&src)
        .arg("-o")
        .arg(&exe)
        .arg("-lembree3")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// `valgrind --version` runs and succeeds.
fn valgrind() -> bool {
    Command::new("valgrind")
        .arg("--version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}
