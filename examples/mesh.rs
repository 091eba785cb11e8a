//! The Rust triangle-mesh host: hall's `Scene` trait over the obvhs BVH crate, rendering the
//! scene the Embree C++ host (`examples/embree/host.cpp`) renders: Newell's teapot in gold
//! (conductor Fresnel), a lathed glass vase with a thick base, a checkerboard floor, two colored
//! lights and ambient light. Meshes carry per-vertex normals; degenerate triangles and zero
//! normals go to hall, whose unusable-hit policy renders that sample black (counted below).
//!
//! Prints rays by kind, time, rays per second, and the share of the frame spent in the
//! intersector (the `Scene` calls, timed) against hall (everything else: tree, shading).
//!
//! `cargo run --release -p hall-tools --example mesh -- [--size WxH] [--samples N]
//! [--output PATH] [--threads N]` (the `tools` package builds it, for obvhs): one thread by
//! default, which also measures the time split; more threads share one `Tracer` (it is `Sync`)
//! and render the same image bit for bit.

#[allow(dead_code)]
#[path = "support/mod.rs"]
mod support;

use hall::{Settings, Tracer};
use std::path::PathBuf;
use std::time::Instant;

fn main() {
    let mut size = (640u32, 480u32);
    let mut samples = 4u32;
    let mut output = PathBuf::from("mesh.png");
    let mut threads = 1usize;
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || {
            it.next()
                .unwrap_or_else(|| fail(&format!("{flag} needs a value")))
        };
        match flag.as_str() {
            "--size" => {
                let v = value();
                let (w, h) = v.split_once('x').unwrap_or_else(|| fail("--size is WxH"));
                size = (
                    w.parse().unwrap_or_else(|_| fail("--size is WxH")),
                    h.parse().unwrap_or_else(|_| fail("--size is WxH")),
                );
            }
            "--samples" => samples = value().parse().unwrap_or_else(|_| fail("--samples N")),
            "--output" => output = PathBuf::from(value()),
            "--threads" => {
                threads = value()
                    .parse()
                    .ok()
                    .filter(|&n| n > 0)
                    .unwrap_or_else(|| fail("--threads N (N > 0)"))
            }
            "--help" | "-h" => {
                println!(
                    "mesh [--size WxH (640x480)] [--samples N (4)] [--output PATH (mesh.png)] \
                     [--threads N (1: also measures the intersector's share of the frame)]"
                );
                return;
            }
            other => fail(&format!("unknown flag {other}")),
        }
    }
    let t = Instant::now();
    let (scene, camera) = support::scene::showcase();
    println!(
        "mesh: {} triangles, BVH (obvhs CWBVH) built in {:.3} s",
        scene.triangle_count(),
        t.elapsed().as_secs_f64()
    );
    let tracer = Tracer::new(Settings::default()).expect("default settings are valid");
    let frame = if threads == 1 {
        support::render::render(&tracer, &scene, &camera, size, samples)
    } else {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap_or_else(|e| fail(&e.to_string()));
        pool.install(|| support::render::render_parallel(&tracer, &scene, &camera, size, samples))
    };
    frame.report("mesh");
    if let Err(e) = frame.save_png(&output) {
        fail(&e);
    }
    println!("mesh: wrote {}", output.display());
}

fn fail(msg: &str) -> ! {
    eprintln!("mesh: {msg}");
    std::process::exit(2)
}
