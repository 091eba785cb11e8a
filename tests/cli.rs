//! The render command line (examples/render.rs) as a user runs it: every bad value is refused
//! before anything is rendered, with exit code 2 and a message that names the option and what
//! it accepts; good options render and the summary says which scene and settings were used.
//!
//! Cargo names its binaries for tests (`CARGO_BIN_EXE_*`) but not its examples, so this builds
//! the example once (`cargo build --profile test --example render`: the test profile, whose
//! build of hall the test run already has) into the test run's own target directory, and runs
//! it from there.

#![cfg(not(miri))]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// The render example, built once per test binary (cargo serializes concurrent builds).
fn render_exe() -> &'static Path {
    static EXE: OnceLock<PathBuf> = OnceLock::new();
    EXE.get_or_init(|| {
        let target = Path::new(env!("CARGO_TARGET_TMPDIR"))
            .parent()
            .expect("CARGO_TARGET_TMPDIR is target/tmp")
            .to_path_buf();
        let status = Command::new(env!("CARGO"))
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .args([
                "build",
                "--quiet",
                "--profile",
                "test",
                "--example",
                "render",
            ])
            .arg("--target-dir")
            .arg(&target)
            .status()
            .expect("run cargo build");
        assert!(status.success(), "building the render example failed");
        let exe = target
            .join("debug/examples/render")
            .with_extension(std::env::consts::EXE_EXTENSION);
        assert!(exe.exists(), "{}", exe.display());
        exe
    })
}

/// A fresh directory for one test's output.
fn out_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("cli-tests")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn render(args: &[&str], dir: &Path) -> Output {
    Command::new(render_exe())
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run the render example")
}

/// Runs `args` and asserts exit code 2, a message on stderr containing each of `says`, nothing
/// on stdout and no image written.
fn refused(args: &[&str], says: &[&str]) {
    let dir = out_dir(&format!(
        "refused-{}",
        args.join("_").replace(['/', ' '], "")
    ));
    let out = render(args, &dir);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    for s in says {
        assert!(err.contains(s), "{args:?}: {err:?} does not say {s:?}");
    }
    assert!(out.stdout.is_empty(), "{args:?} printed {:?}", out.stdout);
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "{args:?} wrote a file"
    );
}

#[test]
fn bad_sample_counts_are_refused_with_their_range() {
    for v in ["0", "-1", "65537", "2.5", "four"] {
        refused(
            &["--samples", v],
            &["--samples", "from 1 to 65536", &format!("'{v}'")],
        );
    }
    refused(&["--samples"], &["--samples needs a value", "1 to 65536"]);
}

#[test]
fn a_negative_or_too_deep_depth_is_refused() {
    for v in ["-1", "33", "1e3"] {
        refused(
            &["--depth", v],
            &["--depth", "from 0 to 32", &format!("'{v}'")],
        );
    }
}

#[test]
fn a_scale_outside_the_tested_range_is_refused() {
    for v in ["-1", "0", "1e-6", "1e5", "inf", "NaN"] {
        refused(
            &["--scale", v],
            &["--scale", "from 1e-5 to 1e4", &format!("'{v}'")],
        );
    }
}

#[test]
fn bad_sizes_are_refused_with_their_range() {
    for v in [
        "-320x240",
        "320x-240",
        "0x240",
        "320x0",
        "320",
        "320x240x2",
        "4294967295x2",
    ] {
        refused(
            &["--size", v],
            &["--size", "WxH", "from 1 to 262144", &format!("'{v}'")],
        );
    }
    // Below the side limit, above the memory limit.
    refused(
        &["--size", "100000x100000"],
        &["--size 100000x100000", "MiB", "--max-memory 1024"],
    );
    refused(
        &["--size", "8000x8000", "--passes"],
        &["with --passes", "--max-memory 1024"],
    );
    // The override lifts the limit: the command gets as far as the next check (the output's
    // name) without rendering.
    refused(
        &[
            "--size",
            "100000x100000",
            "--max-memory",
            "1000000",
            "--output",
            "x.jpg",
        ],
        &["--output", ".png", "'x.jpg'"],
    );
    refused(&["--max-memory", "0"], &["--max-memory", "1 to"]);
}

#[test]
fn a_tree_pixel_outside_the_image_is_refused_before_rendering() {
    refused(
        &["--tree", "5000", "5000"],
        &["--tree 5000 5000", "0 to 1023", "0 to 767", "1024x768"],
    );
    // Checked against the size given after it, too.
    refused(
        &["--tree", "8", "2", "--size", "8x6"],
        &["--tree 8 2", "0 to 7", "0 to 5"],
    );
    refused(&["--tree", "-1", "0"], &["--tree X", "'-1'"]);
    refused(&["--tree", "3"], &["--tree Y needs a value"]);
}

#[test]
fn every_other_option_names_what_it_accepts() {
    let cases: &[(&[&str], &[&str])] = &[
        (&["--epsilon", "-1"], &["--epsilon", ">= 0", "'-1'"]),
        (&["--epsilon", "nan"], &["--epsilon", ">= 0"]),
        (&["--light-epsilon", "-0.5"], &["--light-epsilon", ">= 0"]),
        (&["--bands", "65"], &["--bands", "from 0 to 64", "'65'"]),
        (&["--threads", "0"], &["--threads", "from 1 to 1024", "'0'"]),
        (
            &["--shader", "pbr"],
            &["--shader", "hall or phong", "'pbr'"],
        ),
        (&["--offset", "fixed:-1"], &["--offset", "from 0 to 1e30"]),
        (
            &["--offset", "snap"],
            &["--offset", "robust or fixed[:EPS]"],
        ),
        (
            &["--bottom", "grey"],
            &["--bottom", "black, background or ambient"],
        ),
        (
            &["--error-unit", "codes"],
            &["--error-unit", "linear or srgb8", "'codes'"],
        ),
        (
            &["--scene", "teapot"],
            &["--scene", "default, glass, diffuse, prism, diamond"],
        ),
        (
            &["--output", "hall.jpg"],
            &["--output", ".png", "'hall.jpg'"],
        ),
        (
            &["--output", "no/such/dir/hall.png"],
            &["--output", "no/such/dir", "does not exist"],
        ),
        (
            &["--frobnicate"],
            &["unknown flag '--frobnicate'", "--help"],
        ),
    ];
    for (args, says) in cases {
        refused(args, says);
    }
}

#[test]
fn good_options_render_and_the_summary_echoes_the_scene_and_settings() {
    let dir = out_dir("good");
    let args = [
        "--size",
        "16x12",
        "--samples",
        "2",
        "--scene",
        "glass",
        "--depth",
        "5",
        "--threads",
        "2",
        "--offset",
        "fixed:0.001",
        "--tree",
        "15",
        "11",
        "--output",
        "out.png",
    ];
    let out = render(&args, &dir);
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    for s in [
        "wrote out.png (16x12, 2 samples per pixel)",
        "scene: glass at scale 1, 16x12, 2 samples per pixel, 2 threads",
        "depth 5",
        "offset fixed:0.001",
        "bottom black",
        "shader hall",
        "384 primary",
        "ray tree of pixel (15, 11)",
    ] {
        assert!(stdout.contains(s), "{stdout:?} does not say {s:?}");
    }
    let png = std::fs::read(dir.join("out.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    // The IHDR chunk: width and height, big-endian.
    assert_eq!(&png[16..24], &[0, 0, 0, 16, 0, 0, 0, 12]);
    assert!(dir.join("out_tree.svg").exists() && dir.join("out_tree.dot").exists());
    // Not a terminal, not asked: no progress bar.
    assert!(!stderr.contains("rows"), "{stderr:?}");
}

#[test]
fn progress_is_shown_on_stderr_when_asked() {
    let dir = out_dir("progress");
    let out = render(
        &[
            "--size",
            "8x6",
            "--samples",
            "1",
            "--progress",
            "--output",
            "p.png",
        ],
        &dir,
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(stderr.contains("100 % 6/6 rows"), "{stderr:?}");
    assert!(stderr.ends_with('\n'));
}

#[test]
fn help_lists_every_range_and_exits_0() {
    let out = render(&["--help"], &out_dir("help"));
    assert_eq!(out.status.code(), Some(0));
    let help = String::from_utf8_lossy(&out.stdout);
    for s in [
        "1 to 262144",
        "1 to 65536",
        "0 to 32",
        "1e-5 to 1e4",
        "--max-memory",
        "Exit codes: 0 done, 1 the render or a write failed, 2 bad usage",
    ] {
        assert!(help.contains(s), "the help does not say {s:?}");
    }
}
