//! The C host under valgrind: a small render with no memory errors and no definite leaks.
//! Needs valgrind: without it the test is reported ignored, with the install line (the build
//! script decides), unless HALL_REQUIRE_SYSTEM_TESTS=1, which makes it run and fail.

#![cfg(not(miri))]

#[path = "../../tests/common/mod.rs"]
mod common;

use common::{Link, compile, work_dir};
use std::process::Command;

#[test]
#[cfg_attr(
    not(hall_has_valgrind),
    ignore = "needs valgrind: apt-get install valgrind (HALL_REQUIRE_SYSTEM_TESTS=1 fails instead)"
)]
fn c_host_runs_clean_under_valgrind() {
    let exe = compile(&["examples/c/host.c"], "host_valgrind", false, Link::Static);
    let ppm = work_dir().join("host_valgrind.ppm");
    let o = Command::new("valgrind")
        .args([
            "--error-exitcode=99",
            "--leak-check=full",
            "--errors-for-leak-kinds=definite",
            "--quiet",
        ])
        .arg(&exe)
        .args([ppm.to_str().unwrap(), "24", "18", "1"])
        .output()
        .expect(
            "valgrind does not run (HALL_REQUIRE_SYSTEM_TESTS=1 asks for it): apt-get install \
             valgrind",
        );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.success(),
        "valgrind reported errors ({}):\n{err}",
        o.status
    );
}
