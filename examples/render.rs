//! Renders hall's default scene (a Whitted-style picture: checkerboard floor, glass sphere,
//! mirror sphere, two colored lights, ambient light) through the ray-tree evaluator, with the
//! library's image loop (`hall::render`).
//!
//! `cargo run --release --example render -- --help` lists the flags. Every option is checked
//! before anything is rendered: a bad one exits with code 2 and a message naming it and its
//! accepted range (tests/cli.rs runs each).

use hall::render::{self, Camera, Image, ImageOptions, PixelResult, Progress, Samples};
use hall::settings::MAX_DEPTH_CAP;
use hall::shapes::{self, ListScene};
use hall::spectral::MAX_BANDS;
use hall::{
    Bottom, Counters, ErrorUnit, Offset, PhongShader, RayTree, Rgb, Settings, Shader, Terms, Tracer,
};
use std::io::{IsTerminal, Write};
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const HELP: &str = "\
render: hall's default scene through the Hall ray tree

USAGE: cargo run --release --example render -- [FLAGS]

  --size WxH         image size, W and H from 1 to 262144 (default 1024x768)
  --samples N        stratified samples per pixel, 1 to 65536 (default 4; 1 for timing): a
                     square n*n is the n x n grid of cell centres, any other N rows of cells
  --depth N          maximum tree depth, 0 to 32, primary ray = 0 (default 12)
  --epsilon E        cut branches whose weight is below E, a number >= 0 (default 0.0009765625)
  --bands K          wavelength bands at a dispersive surface, 0 (RGB) to 64 (default 12)
  --light-epsilon L  no shadow ray for a light whose weight at a hit is below L, a number >= 0
                     (default 2^-24 = 5.96e-8: below f32's resolution of the light; 0: every
                     light; E: as E cuts branches, faster and less accurate, docs/tradeoff.md)
  --error-budget T   cut a branch or light only while what the cuts could add fits in T per
                     primary ray (a number >= 0, in the --error-unit; 0, the default: none);
                     replaces --epsilon and --light-epsilon (Settings::error_budget)
  --error-unit NAME  the unit of T: linear (default: absolute linear RGB) or srgb8 (codes of
                     8-bit sRGB at each ray's own value: 0.5 keeps every ray within half a
                     code of its uncut tree; Settings::error_unit)
  --bound PATH       also write each pixel's certified truncation bound as a PNG (gray:
                     log10 of the bound from -6, black, to 0, white; 0 is black, above 1 is
                     white; an infinite bound is red), and print its mean and maximum; with
                     --error-budget the bound is printed without this
  --shader NAME      hall (default) or phong (Phong highlights in Whitted's tree)
  --offset NAME      robust (default) or fixed[:EPS], EPS from 0 to 1e30 (default 1e-4)
  --bottom NAME      what cut branches return: black (default), background or ambient
  --scene NAME       default (default), glass (nested dielectrics), diffuse (matte only),
                     prism (N-BK7 prism over stripes, a light seen through it) or diamond
                     (a round brilliant under five lights)
  --scale S          multiply every length of the scene by S, from 1e-5 to 1e4 (default 1)
  --threads N        threads that render rows, 1 to 1024 (default: the machine's cores)
  --max-memory MIB   the most memory the image buffers may take, in MiB, 1 or more (default
                     1024); a larger --size (or --passes) is refused before rendering
  --progress         always show a progress bar on stderr (default: only when stderr is a
                     terminal and the render takes over a second)
  --no-progress      never show it
  --passes           also write one PNG per term of the equation at the first hit
                     (OUTPUT_<term>.png) and summed over the tree (OUTPUT_tree_<term>.png)
  --tree X Y         also write the ray tree of pixel (X, Y), X from 0 to W-1 and Y from 0 to
                     H-1, as OUTPUT_tree.dot and .svg
  --output PATH      where to write the image, a .png in an existing directory (default
                     hall.png)
  --help             this text

Linear color goes to 8-bit sRGB by clipping to [0, 1] and the sRGB transfer function.
Exit codes: 0 done, 1 the render or a write failed, 2 bad usage.";

/// The scenes, by name.
const SCENES: [&str; 5] = ["default", "glass", "diffuse", "prism", "diamond"];

/// The range of `--scale`: the scales tests/trace.rs checks the default scene at.
const SCALES: (f32, f32) = (1e-5, 1e4);

/// The default `--max-memory`, in MiB.
const DEFAULT_MAX_MIB: u64 = ImageOptions::DEFAULT_MAX_BYTES >> 20;

/// How long a render runs before its progress bar appears (unless `--progress`).
const PROGRESS_AFTER: Duration = Duration::from_secs(1);

/// When to show the progress bar.
#[derive(Clone, Copy, PartialEq)]
enum ShowProgress {
    /// On a terminal, after [`PROGRESS_AFTER`].
    Auto,
    Always,
    Never,
}

struct Args {
    width: u32,
    height: u32,
    samples: u32,
    settings: Settings,
    phong: bool,
    scale: f32,
    scene: String,
    threads: u32,
    max_mib: u64,
    progress: ShowProgress,
    passes: bool,
    tree: Option<(u32, u32)>,
    bound: Option<PathBuf>,
    output: PathBuf,
}

/// A command-line mistake: exit code 2.
struct Usage(String);

/// Parses `v` as a whole number in `lo..=hi` for `flag`.
fn whole(flag: &str, v: Option<String>, lo: u64, hi: u64) -> Result<u64, Usage> {
    let v = v.ok_or_else(|| {
        Usage(format!(
            "{flag} needs a value (a whole number from {lo} to {hi})"
        ))
    })?;
    match v.parse::<u64>() {
        Ok(n) if (lo..=hi).contains(&n) => Ok(n),
        _ => Err(Usage(format!(
            "{flag}: expected a whole number from {lo} to {hi}, got '{v}'"
        ))),
    }
}

/// Parses `v` as a finite number with `ok(x)` for `flag`; `range` says which in the message.
fn real(
    flag: &str,
    v: Option<String>,
    range: &str,
    ok: impl Fn(f64) -> bool,
) -> Result<f64, Usage> {
    let v = v.ok_or_else(|| Usage(format!("{flag} needs a value ({range})")))?;
    match v.parse::<f64>() {
        Ok(x) if x.is_finite() && ok(x) => Ok(x),
        _ => Err(Usage(format!("{flag}: expected {range}, got '{v}'"))),
    }
}

fn parse(args: impl IntoIterator<Item = String>) -> Result<Args, Usage> {
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| u32::try_from(n.get()).unwrap_or(u32::MAX))
        .min(ImageOptions::MAX_THREADS);
    let mut a = Args {
        width: 1024,
        height: 768,
        samples: 4,
        settings: Settings::default(),
        phong: false,
        scale: 1.0,
        scene: "default".into(),
        threads,
        max_mib: DEFAULT_MAX_MIB,
        progress: ShowProgress::Auto,
        passes: false,
        tree: None,
        bound: None,
        output: PathBuf::from("hall.png"),
    };
    let side = u64::from(ImageOptions::MAX_SIDE);
    let mut it = args.into_iter();
    while let Some(flag) = it.next() {
        let f = flag.as_str();
        match f {
            "--help" | "-h" => {
                println!("{HELP}");
                std::process::exit(0);
            }
            "--size" => {
                let bad = |v: &str| {
                    Usage(format!(
                        "--size: expected WxH with W and H whole numbers from 1 to {side}, got '{v}'"
                    ))
                };
                let v = it.next().ok_or_else(|| bad(""))?;
                let (w, h) = v.split_once('x').ok_or_else(|| bad(&v))?;
                let dim = |s: &str| match s.parse::<u64>() {
                    Ok(n) if (1..=side).contains(&n) => Ok(n as u32),
                    _ => Err(bad(&v)),
                };
                (a.width, a.height) = (dim(w)?, dim(h)?);
            }
            "--samples" => {
                a.samples = whole(f, it.next(), 1, u64::from(Samples::MAX))? as u32;
            }
            "--depth" => {
                a.settings.max_depth = whole(f, it.next(), 0, u64::from(MAX_DEPTH_CAP))? as u32;
            }
            "--epsilon" => {
                a.settings.epsilon = real(f, it.next(), "a number >= 0", |x| x >= 0.0)? as f32;
            }
            "--light-epsilon" => {
                let e = real(f, it.next(), "a number >= 0", |x| x >= 0.0)?;
                a.settings.light_epsilon = e as f32;
            }
            "--error-budget" => {
                let t = real(f, it.next(), "a number >= 0", |x| x >= 0.0)?;
                a.settings.error_budget = t as f32;
            }
            "--error-unit" => {
                a.settings.error_unit = match it.next().as_deref() {
                    Some("linear") => ErrorUnit::Linear,
                    Some("srgb8") => ErrorUnit::Srgb8,
                    other => {
                        let v = other.unwrap_or_default();
                        return Err(Usage(format!(
                            "--error-unit: expected linear or srgb8, got '{v}'"
                        )));
                    }
                }
            }
            "--bound" => {
                let v = it
                    .next()
                    .ok_or_else(|| Usage("--bound needs a path".into()))?;
                a.bound = Some(PathBuf::from(v));
            }
            "--bands" => a.settings.bands = whole(f, it.next(), 0, u64::from(MAX_BANDS))? as u32,
            "--scale" => {
                let (lo, hi) = SCALES;
                let range = format!("a number from {lo:e} to {hi:e}");
                let ok = |x: f64| (f64::from(lo)..=f64::from(hi)).contains(&x);
                a.scale = real(f, it.next(), &range, ok)? as f32;
            }
            "--scene" => {
                let v = it.next().unwrap_or_default();
                if !SCENES.contains(&v.as_str()) {
                    return Err(Usage(format!(
                        "--scene: expected one of {}, got '{v}'",
                        SCENES.join(", ")
                    )));
                }
                a.scene = v;
            }
            "--shader" => match it.next().as_deref() {
                Some("hall") => a.phong = false,
                Some("phong") => a.phong = true,
                other => {
                    let v = other.unwrap_or_default();
                    return Err(Usage(format!(
                        "--shader: expected hall or phong, got '{v}'"
                    )));
                }
            },
            "--offset" => {
                let v = it.next().unwrap_or_default();
                let max = hall::offset::MAX_COORDINATE;
                a.settings.offset = match v.split_once(':') {
                    None if v == "robust" => Offset::Robust,
                    None if v == "fixed" => Offset::Fixed(1e-4),
                    Some(("fixed", e)) => {
                        let range = format!("fixed:EPS with EPS a number from 0 to {max:e}");
                        let ok = |x: f64| (0.0..=f64::from(max)).contains(&x);
                        Offset::Fixed(real(f, Some(e.to_owned()), &range, ok)? as f32)
                    }
                    _ => {
                        return Err(Usage(format!(
                            "--offset: expected robust or fixed[:EPS], got '{v}'"
                        )));
                    }
                };
            }
            "--bottom" => {
                a.settings.bottom = match it.next().as_deref() {
                    Some("black") => Bottom::Black,
                    Some("background") => Bottom::Background,
                    Some("ambient") => Bottom::Ambient,
                    other => {
                        let v = other.unwrap_or_default();
                        return Err(Usage(format!(
                            "--bottom: expected black, background or ambient, got '{v}'"
                        )));
                    }
                }
            }
            "--threads" => {
                let max = u64::from(ImageOptions::MAX_THREADS);
                a.threads = whole(f, it.next(), 1, max)? as u32;
            }
            "--max-memory" => a.max_mib = whole(f, it.next(), 1, u64::MAX >> 20)?,
            "--progress" => a.progress = ShowProgress::Always,
            "--no-progress" => a.progress = ShowProgress::Never,
            "--passes" => a.passes = true,
            "--tree" => {
                // Checked against the image's size once every flag is read.
                let x = whole("--tree X", it.next(), 0, side - 1)? as u32;
                let y = whole("--tree Y", it.next(), 0, side - 1)? as u32;
                a.tree = Some((x, y));
            }
            "--output" => {
                let v = it
                    .next()
                    .ok_or_else(|| Usage("--output needs a path".into()))?;
                a.output = PathBuf::from(v);
            }
            other => return Err(Usage(format!("unknown flag '{other}' (try --help)"))),
        }
    }
    check(&a)?;
    Ok(a)
}

/// The checks that need more than one flag: the tree's pixel inside the image, the memory the
/// image needs, the output path.
fn check(a: &Args) -> Result<(), Usage> {
    let (w, h) = (a.width, a.height);
    if let Some((x, y)) = a.tree
        && (x >= w || y >= h)
    {
        return Err(Usage(format!(
            "--tree {x} {y}: X must be from 0 to {} and Y from 0 to {} for the {w}x{h} image",
            w - 1,
            h - 1
        )));
    }
    let need = memory(a);
    let limit = a.max_mib << 20;
    if need > limit {
        return Err(Usage(format!(
            "--size {w}x{h}{}: the image needs {} MiB, above --max-memory {} (MiB); raise \
             --max-memory to render it anyway",
            if a.passes { " with --passes" } else { "" },
            need.div_ceil(1 << 20),
            a.max_mib
        )));
    }
    png_path("--output", &a.output)?;
    if let Some(b) = &a.bound {
        png_path("--bound", b)?;
    }
    Ok(())
}

/// Checks that `path` of `flag` ends in .png and names an existing directory.
fn png_path(flag: &str, path: &Path) -> Result<(), Usage> {
    let png = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if !png {
        return Err(Usage(format!(
            "{flag}: expected a path ending in .png, got '{}'",
            path.display()
        )));
    }
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty());
    if let Some(d) = dir
        && !d.is_dir()
    {
        return Err(Usage(format!(
            "{flag}: the directory '{}' does not exist",
            d.display()
        )));
    }
    Ok(())
}

/// Whether the render keeps each pixel's truncation bound.
fn bounded(a: &Args) -> bool {
    a.bound.is_some() || a.settings.error_budget > 0.0
}

/// The bound image's PNG: log10 of each pixel's bound from −6 (black) to 0 (white), 0 black,
/// above 1 white, infinite red.
fn save_bound(path: &Path, image: &Image<f64>) -> Result<(), String> {
    let mut bytes = Vec::with_capacity(3 * image.pixels.len());
    for &b in &image.pixels {
        let px = if b.is_infinite() {
            [255, 0, 0]
        } else if b > 0.0 {
            let g = ((b.log10() + 6.0) / 6.0).clamp(0.0, 1.0);
            let g = (g * 255.0).round() as u8;
            [g, g, g]
        } else {
            [0, 0, 0]
        };
        bytes.extend_from_slice(&px);
    }
    image::save_buffer(
        path,
        &bytes,
        image.width,
        image.height,
        image::ExtendedColorType::Rgb8,
    )
    .map_err(|e| format!("writing {}: {e}", path.display()))
}

/// The bytes the render needs at most: the library's image (a color or a [`PixelResult`] a
/// pixel), its 8-bit copy, and with passes the color image and one term's beside it.
fn memory(a: &Args) -> u64 {
    let options = ImageOptions::new(a.width, a.height);
    let pixels = u64::from(a.width) * u64::from(a.height);
    let out = pixels.saturating_mul(3);
    if a.passes {
        let two = pixels.saturating_mul(2 * size_of::<Rgb>() as u64);
        options
            .bytes::<PixelResult>()
            .saturating_add(two)
            .saturating_add(out)
    } else if bounded(a) {
        // The bounded pixels, then the color and bound images beside them.
        let two = pixels.saturating_mul((size_of::<Rgb>() + size_of::<f64>()) as u64);
        options
            .bytes::<render::BoundedColor>()
            .saturating_add(two)
            .saturating_add(out)
    } else {
        options.bytes::<Rgb>().saturating_add(out)
    }
}

/// The image output: the tone map to 8-bit sRGB and the PNG. Kept out of line, so that a
/// profile shows it apart from the trace (docs/performance.md counts the trace alone).
#[inline(never)]
fn save(path: &Path, image: &Image) -> Result<(), String> {
    let bytes = image.to_srgb8();
    image::save_buffer(
        path,
        &bytes,
        image.width,
        image.height,
        image::ExtendedColorType::Rgb8,
    )
    .map_err(|e| format!("writing {}: {e}", path.display()))
}

fn sibling(out: &Path, suffix: &str) -> PathBuf {
    let stem = out.file_stem().and_then(|s| s.to_str()).unwrap_or("hall");
    out.with_file_name(format!("{stem}_{suffix}"))
}

/// A progress bar on stderr, drawn at most ten times a second.
struct Bar {
    show: ShowProgress,
    start: Instant,
    drawn: Option<Instant>,
}

impl Bar {
    fn new(show: ShowProgress) -> Self {
        let show = match show {
            ShowProgress::Auto if !std::io::stderr().is_terminal() => ShowProgress::Never,
            s => s,
        };
        Self {
            show,
            start: Instant::now(),
            drawn: None,
        }
    }

    fn update(&mut self, p: Progress) {
        let elapsed = self.start.elapsed();
        let due = match self.show {
            ShowProgress::Never => false,
            ShowProgress::Auto => elapsed >= PROGRESS_AFTER,
            ShowProgress::Always => true,
        };
        let last = p.rows_done == p.rows;
        let soon = self
            .drawn
            .is_some_and(|t| t.elapsed() < Duration::from_millis(100));
        if !due || (soon && !last) {
            return;
        }
        self.drawn = Some(Instant::now());
        const WIDTH: usize = 40;
        let f = p.fraction();
        let full = (f * WIDTH as f64) as usize;
        let left = elapsed.as_secs_f64() * (1.0 - f) / f;
        let mut err = std::io::stderr().lock();
        let _ = write!(
            err,
            "\r[{}{}] {:3.0} % {}/{} rows, {:.1} s, {:.1} s left ",
            "#".repeat(full),
            ".".repeat(WIDTH - full),
            100.0 * f,
            p.rows_done,
            p.rows,
            elapsed.as_secs_f64(),
            left
        );
        if last {
            let _ = writeln!(err);
        }
        let _ = err.flush();
    }
}

fn scene(a: &Args) -> (ListScene, Camera) {
    match a.scene.as_str() {
        "glass" => shapes::glass_scene(a.scale),
        "diffuse" => shapes::diffuse_scene(a.scale),
        "prism" => shapes::prism_scene(a.scale),
        "diamond" => shapes::diamond_scene(a.scale),
        _ => shapes::default_scene(a.scale),
    }
}

/// What the summary says about the scene and the settings.
fn describe(a: &Args, threads: u32) -> [String; 2] {
    let s = &a.settings;
    let offset = match s.offset {
        Offset::Robust => "robust".to_owned(),
        Offset::Fixed(e) => format!("fixed:{e}"),
    };
    let bottom = match s.bottom {
        Bottom::Black => "black",
        Bottom::Background => "background",
        Bottom::Ambient => "ambient",
    };
    [
        format!(
            "scene: {} at scale {}, {}x{}, {} samples per pixel, {threads} threads",
            a.scene, a.scale, a.width, a.height, a.samples
        ),
        format!(
            "settings: shader {}, depth {}, epsilon {}, light epsilon {:e}, bands {}, offset {offset}, bottom {bottom}{}",
            if a.phong { "phong" } else { "hall" },
            s.max_depth,
            s.epsilon,
            s.light_epsilon,
            s.bands,
            if s.error_budget > 0.0 {
                format!(
                    ", error budget {:e}{}",
                    s.error_budget,
                    unit_name(s.error_unit)
                )
            } else {
                String::new()
            }
        ),
    ]
}

fn report(c: &Counters, failed: u64, first: Option<render::PixelError>) {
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
        print!("{failed} samples failed (unusable hits) and count as black");
        match first {
            Some(e) => println!("; the first, at pixel ({}, {}): {}", e.x, e.y, e.error),
            None => println!(),
        }
    }
    if c.missed_inside > 0 {
        eprintln!(
            "render: warning: {} transmitted rays missed everything while inside a medium: the \
             scene's intersect reports entry hits only (a ray can start inside a closed shape, \
             and must then get the exit hit)",
            c.missed_inside
        );
    }
}

fn run<Sh: Shader>(a: &Args, tracer: Tracer<Sh>) -> Result<(), String> {
    let (scene, camera) = scene(a);
    let (w, h) = (a.width, a.height);
    let options = ImageOptions::new(w, h)
        .with_samples(a.samples)
        .with_threads(a.threads)
        .with_max_bytes(a.max_mib << 20);
    let mut bar = Bar::new(a.progress);
    let progress = |p: Progress| {
        bar.update(p);
        ControlFlow::Continue(())
    };
    let start = Instant::now();
    // Without passes, trace the color alone (the same image, bit for bit, without the cost of
    // the per-term breakdowns).
    let mut bounds = None;
    let (image, passes) = if a.passes {
        let full = render::render_image_terms(&tracer, &scene, &camera, &options, progress)
            .map_err(|e| e.to_string())?;
        (full.map(|p| p.color), Some(full))
    } else if bounded(a) {
        let image = render::render_image_bounded(&tracer, &scene, &camera, &options, progress)
            .map_err(|e| e.to_string())?;
        bounds = Some(image.map(|p| p.bound));
        (image.map(|p| p.color), None)
    } else {
        let image = render::render_image(&tracer, &scene, &camera, &options, progress)
            .map_err(|e| e.to_string())?;
        (image, None)
    };
    let elapsed = start.elapsed().as_secs_f64();
    save(&a.output, &image)?;
    let threads = a.threads.min(h);
    println!(
        "wrote {} ({w}x{h}, {} samples per pixel)",
        a.output.display(),
        a.samples
    );
    for line in describe(a, threads) {
        println!("{line}");
    }
    let c = &image.counters;
    report(c, image.failed, image.first_error);
    println!(
        "time: {:.3} s on {threads} threads, {:.2} Mrays/s",
        elapsed,
        c.rays() as f64 / elapsed / 1e6
    );
    if let Some(b) = &bounds {
        let n = b.pixels.len() as f64;
        let mean = b.pixels.iter().sum::<f64>() / n;
        let max = b.pixels.iter().copied().fold(0.0, f64::max);
        let budget = a.settings.error_budget;
        println!(
            "truncation bound per pixel (linear RGB, largest channel): mean {mean:.3e}, max \
             {max:.3e}{}",
            if budget > 0.0 {
                format!(
                    "; error budget {budget:e}{}, {} primary rays over it",
                    unit_name(a.settings.error_unit),
                    image.counters.over_budget
                )
            } else {
                String::new()
            }
        );
        if let Some(path) = &a.bound {
            save_bound(path, b)?;
            println!("wrote {}", path.display());
        }
    }
    if let Some(full) = &passes {
        // Two decompositions of the same image: the equation at the first hit (what a
        // compositor expects: mirror images under "reflection from surfaces"), and the tree sum
        // (every node's light under its own term, weighted by its path).
        for (k, name) in Terms::NAMES.iter().enumerate() {
            let path = sibling(&a.output, &format!("{name}.png"));
            save(&path, &full.map(|p| p.first_hit.to_array()[k]))?;
            let tree = sibling(&a.output, &format!("tree_{name}.png"));
            save(&tree, &full.map(|p| p.terms.to_array()[k]))?;
            println!("wrote {} and {}", path.display(), tree.display());
        }
        let path = sibling(&a.output, "background.png");
        save(&path, &full.map(|p| p.background))?;
        println!("wrote {}", path.display());
    }
    if let Some((x, y)) = a.tree {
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
    let a = match parse(std::env::args().skip(1)) {
        Ok(a) => a,
        Err(Usage(e)) => {
            eprintln!("render: {e}");
            std::process::exit(2);
        }
    };
    // The settings were checked flag by flag; the tracer checks them again, as a library user's
    // would be.
    let result = if a.phong {
        Tracer::with_shader(a.settings, PhongShader)
            .map_err(|e| e.to_string())
            .and_then(|t| run(&a, t))
    } else {
        Tracer::new(a.settings)
            .map_err(|e| e.to_string())
            .and_then(|t| run(&a, t))
    };
    if let Err(e) = result {
        eprintln!("render: {e}");
        std::process::exit(1);
    }
}

/// How the summary names an error budget's unit: nothing for linear RGB, the default.
fn unit_name(u: ErrorUnit) -> &'static str {
    match u {
        ErrorUnit::Linear => "",
        ErrorUnit::Srgb8 => " sRGB codes",
    }
}
