//! Renders hall's default scene (a Whitted-style picture: checkerboard floor, glass sphere,
//! mirror sphere, two colored lights, ambient light) through the ray-tree evaluator.
//!
//! `cargo run --release --example render -- --help` lists the flags.

use hall::shapes::{self, PixelResult};
use hall::{Bottom, Counters, Offset, PhongShader, RayTree, Rgb, Settings, Shader, Terms, Tracer};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Instant;

const HELP: &str = "\
render: hall's default scene through the Hall ray tree

USAGE: cargo run --release --example render -- [FLAGS]

  --size WxH         image size (default 1024x768)
  --samples N        stratified samples per pixel, a square number (default 4; 1 for timing)
  --depth N          maximum tree depth, primary ray = 0 (default 12, capped at 32)
  --epsilon E        cut branches whose weight is below E (default 0.0009765625)
  --bands K          wavelength bands at a dispersive surface, 0 (RGB) to 64 (default 12)
  --light-epsilon L  no shadow ray for a light whose weight at a hit is below L (default
                     2^-24 = 5.96e-8: below f32's resolution of the light; 0: every light;
                     E: as E cuts branches, faster and less accurate, docs/tradeoff.md)
  --shader NAME      hall (default) or phong (Phong highlights in Whitted's tree)
  --offset NAME      robust (default) or fixed[:EPS] (EPS default 1e-4)
  --bottom NAME      what cut branches return: black (default), background or ambient
  --scene NAME       default (default), glass (nested dielectrics), diffuse (matte only),
                     prism (N-BK7 prism over stripes, a light seen through it) or diamond
                     (a round brilliant under five lights)
  --scale S          multiply every length of the scene by S (default 1)
  --passes           also write one PNG per term of the equation at the first hit
                     (OUTPUT_<term>.png) and summed over the tree (OUTPUT_tree_<term>.png)
  --tree X Y         also write the ray tree of pixel (X, Y) as OUTPUT_tree.dot and .svg
  --output PATH      where to write the image (default hall.png)
  --help             this text

Linear color goes to 8-bit sRGB by clipping to [0, 1] and the sRGB transfer function.";

struct Args {
    width: u32,
    height: u32,
    samples: u32,
    settings: Settings,
    phong: bool,
    scale: f32,
    scene: String,
    passes: bool,
    tree: Option<(u32, u32)>,
    output: PathBuf,
}

fn parse() -> Result<Args, String> {
    let mut a = Args {
        width: 1024,
        height: 768,
        samples: 4,
        settings: Settings::default(),
        phong: false,
        scale: 1.0,
        scene: "default".into(),
        passes: false,
        tree: None,
        output: PathBuf::from("hall.png"),
    };
    let mut it = std::env::args().skip(1);
    let num = |v: Option<String>, what: &str| -> Result<f64, String> {
        v.ok_or(format!("{what} needs a value"))?
            .parse::<f64>()
            .map_err(|e| format!("{what}: {e}"))
    };
    while let Some(flag) = it.next() {
        match flag.as_str() {
            "--help" | "-h" => {
                println!("{HELP}");
                std::process::exit(0);
            }
            "--size" => {
                let v = it.next().ok_or("--size needs WxH")?;
                let (w, h) = v.split_once('x').ok_or("--size needs WxH")?;
                a.width = w.parse().map_err(|e| format!("--size: {e}"))?;
                a.height = h.parse().map_err(|e| format!("--size: {e}"))?;
                if a.width == 0 || a.height == 0 {
                    return Err("--size must be positive".into());
                }
            }
            "--samples" => a.samples = num(it.next(), "--samples")? as u32,
            "--depth" => a.settings.max_depth = num(it.next(), "--depth")? as u32,
            "--epsilon" => a.settings.epsilon = num(it.next(), "--epsilon")? as f32,
            "--bands" => a.settings.bands = num(it.next(), "--bands")? as u32,
            "--light-epsilon" => {
                a.settings.light_epsilon = num(it.next(), "--light-epsilon")? as f32;
            }
            "--scale" => a.scale = num(it.next(), "--scale")? as f32,
            "--scene" => {
                a.scene = it.next().ok_or("--scene needs a value")?;
                if !matches!(
                    a.scene.as_str(),
                    "default" | "glass" | "diffuse" | "prism" | "diamond"
                ) {
                    return Err(format!(
                        "unknown scene {} (default, glass, diffuse, prism, diamond)",
                        a.scene
                    ));
                }
            }
            "--shader" => match it.next().as_deref() {
                Some("hall") => a.phong = false,
                Some("phong") => a.phong = true,
                _ => return Err("--shader is hall or phong".into()),
            },
            "--offset" => {
                let v = it.next().ok_or("--offset needs a value")?;
                a.settings.offset = match v.split_once(':') {
                    None if v == "robust" => Offset::Robust,
                    None if v == "fixed" => Offset::Fixed(1e-4),
                    Some(("fixed", e)) => {
                        Offset::Fixed(e.parse().map_err(|e| format!("--offset: {e}"))?)
                    }
                    _ => return Err("--offset is robust or fixed[:EPS]".into()),
                };
            }
            "--bottom" => {
                a.settings.bottom = match it.next().as_deref() {
                    Some("black") => Bottom::Black,
                    Some("background") => Bottom::Background,
                    Some("ambient") => Bottom::Ambient,
                    _ => return Err("--bottom is black, background or ambient".into()),
                }
            }
            "--passes" => a.passes = true,
            "--tree" => {
                let x = num(it.next(), "--tree X")? as u32;
                let y = num(it.next(), "--tree Y")? as u32;
                a.tree = Some((x, y));
            }
            "--output" => a.output = PathBuf::from(it.next().ok_or("--output needs a path")?),
            other => return Err(format!("unknown flag {other} (try --help)")),
        }
    }
    Ok(a)
}

/// The image output: the tone map to 8-bit sRGB and the PNG. Kept out of line, so that a
/// profile shows it apart from the trace (docs/performance.md counts the trace alone).
#[inline(never)]
fn save(path: &Path, w: u32, h: u32, px: impl Iterator<Item = Rgb>) -> Result<(), String> {
    let mut bytes = Vec::with_capacity(3 * w as usize * h as usize);
    for c in px {
        bytes.extend_from_slice(&c.to_srgb8());
    }
    image::save_buffer(path, &bytes, w, h, image::ExtendedColorType::Rgb8)
        .map_err(|e| format!("writing {}: {e}", path.display()))
}

fn sibling(out: &Path, suffix: &str) -> PathBuf {
    let stem = out.file_stem().and_then(|s| s.to_str()).unwrap_or("hall");
    out.with_file_name(format!("{stem}_{suffix}"))
}

/// One row of the image: its colors, and what its pixels' traces did, summed.
struct PixelRow {
    colors: Vec<Rgb>,
    counters: Counters,
    failed: u64,
}

/// Renders every pixel of a `w` × `h` image, rows in parallel, in row-major order.
fn par_pixels<T: Send>(w: u32, h: u32, f: impl Fn(u32, u32) -> T + Sync) -> Vec<T> {
    (0..h)
        .into_par_iter()
        .flat_map_iter(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| f(x, y))
        .collect()
}

fn run<Sh: Shader>(a: &Args, tracer: Tracer<Sh>) -> Result<(), String> {
    let (scene, camera) = match a.scene.as_str() {
        "glass" => shapes::glass_scene(a.scale),
        "diffuse" => shapes::diffuse_scene(a.scale),
        "prism" => shapes::prism_scene(a.scale),
        "diamond" => shapes::diamond_scene(a.scale),
        _ => shapes::default_scene(a.scale),
    };
    let (w, h) = (a.width, a.height);
    let start = Instant::now();
    // Without passes, trace the color alone (the same image, bit for bit, without the cost of
    // the per-term breakdowns).
    let (pixels, passes): (Vec<PixelRow>, Option<Vec<PixelResult>>) = if a.passes {
        let full = par_pixels(w, h, |x, y| {
            shapes::render_pixel(&tracer, &scene, &camera, (x, y), (w, h), a.samples)
        });
        let rows = full
            .chunks(w as usize)
            .map(|r| {
                let mut row = PixelRow {
                    colors: r.iter().map(|p| p.color).collect(),
                    counters: Counters::default(),
                    failed: 0,
                };
                for p in r {
                    row.counters.add(&p.counters);
                    row.failed += u64::from(p.failed);
                }
                row
            })
            .collect();
        (rows, Some(full))
    } else {
        // Rows in parallel, each keeping its colors and one sum of its pixels' counters.
        let rows: Vec<PixelRow> = (0..h)
            .into_par_iter()
            .map(|y| {
                let mut row = PixelRow {
                    colors: Vec::with_capacity(w as usize),
                    counters: Counters::default(),
                    failed: 0,
                };
                for x in 0..w {
                    let (color, failed) = shapes::render_pixel_color_into(
                        &tracer,
                        &scene,
                        &camera,
                        (x, y),
                        (w, h),
                        a.samples,
                        &mut row.counters,
                    );
                    row.colors.push(color);
                    row.failed += u64::from(failed);
                }
                row
            })
            .collect();
        (rows, None)
    };
    let elapsed = start.elapsed().as_secs_f64();
    let mut c = Counters::default();
    let mut failed = 0u64;
    for r in &pixels {
        c.add(&r.counters);
        failed += r.failed;
    }
    save(
        &a.output,
        w,
        h,
        pixels.iter().flat_map(|r| r.colors.iter().copied()),
    )?;
    let n = shapes::grid_side(a.samples);
    println!(
        "wrote {} ({w}x{h}, {} samples per pixel)",
        a.output.display(),
        n * n
    );
    println!(
        "rays: {} primary, {} shadow, {} reflected, {} transmitted ({} in all)",
        c.primary,
        c.shadow,
        c.reflection,
        c.transmission,
        c.rays()
    );
    println!(
        "tree: {} nodes, deepest level {}, {} branches and lights cut by epsilon, {} by depth, {} splits into bands",
        c.nodes, c.deepest, c.cut_by_epsilon, c.cut_by_depth, c.splits
    );
    if failed > 0 {
        println!("{failed} samples failed (unusable hits) and count as black");
    }
    println!(
        "time: {:.3} s on {} threads, {:.2} Mrays/s",
        elapsed,
        rayon::current_num_threads(),
        c.rays() as f64 / elapsed / 1e6
    );
    if let Some(pixels) = &passes {
        // Two decompositions of the same image: the equation at the first hit (what a
        // compositor expects: mirror images under "reflection from surfaces"), and the tree sum
        // (every node's light under its own term, weighted by its path).
        for (k, name) in Terms::NAMES.iter().enumerate() {
            let path = sibling(&a.output, &format!("{name}.png"));
            save(
                &path,
                w,
                h,
                pixels.iter().map(|p| p.first_hit.to_array()[k]),
            )?;
            let tree = sibling(&a.output, &format!("tree_{name}.png"));
            save(&tree, w, h, pixels.iter().map(|p| p.terms.to_array()[k]))?;
            println!("wrote {} and {}", path.display(), tree.display());
        }
        let path = sibling(&a.output, "background.png");
        save(&path, w, h, pixels.iter().map(|p| p.background))?;
        println!("wrote {}", path.display());
    }
    if let Some((x, y)) = a.tree {
        if x >= w || y >= h {
            return Err(format!("--tree {x} {y} is outside the {w}x{h} image"));
        }
        let (o, d) = camera.ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
        let mut tree = RayTree::new();
        let t = tracer
            .trace_with(&scene, o, d, &mut tree)
            .map_err(|e| e.to_string())?;
        let dot = sibling(&a.output, "tree.dot");
        let svg = sibling(&a.output, "tree.svg");
        std::fs::write(&dot, tree.to_dot()).map_err(|e| e.to_string())?;
        std::fs::write(&svg, tree.to_svg()).map_err(|e| e.to_string())?;
        println!(
            "ray tree of pixel ({x}, {y}): {} nodes, color {:?}; wrote {} and {}",
            tree.nodes.len(),
            t.color,
            dot.display(),
            svg.display()
        );
    }
    Ok(())
}

fn main() {
    let result = parse().and_then(|a| {
        if a.phong {
            let t = Tracer::with_shader(a.settings, PhongShader).map_err(|e| e.to_string())?;
            run(&a, t)
        } else {
            let t = Tracer::new(a.settings).map_err(|e| e.to_string())?;
            run(&a, t)
        }
    });
    if let Err(e) = result {
        eprintln!("render: {e}");
        std::process::exit(2);
    }
}
