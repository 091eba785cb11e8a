//! Speed against accuracy: renders four scenes (default, glass, diffuse, the dispersive prism)
//! under configurations of the model's approximations and under error budgets, times them and
//! measures their error against the f64 reference renderer (`hall::reference::render`), and
//! writes the chart, the CSV and the markdown table.
//!
//! `cargo run --release -p hall-tools --example tradeoff -- --help` lists the flags. (The
//! example belongs to the `tools` package, so that plotters builds only for it.)
//!
//! Method. One factor at a time around the default configuration (`Settings::default()`, the
//! Hall shader with `powf`, the scenes' own Fresnel and attenuation), plus named presets.
//! Every render is single-threaded; its time is the median of several runs, and the spread
//! (min..max) is kept in the CSV. Error is per pixel in linear RGB against the f64 reference
//! at the same sample positions: MAE is the mean over pixels and channels of |f32 − f64|, the
//! pixel error the largest channel difference, and p99.9 its 99.9th percentile. Model choices
//! (constant Fresnel, the attenuation form, Phong against Hall lobes, Phong
//! shader) change the model, not its accuracy: they go in a separate table of how much the
//! image changes against the default f32 render, and what they cost.
//!
//! Error budget. Per scene, the default configuration with `Settings::error_budget` at fixed
//! targets and at the scene's default-configuration maximum pixel error, rendered with
//! `render_pixel_bounded_into` and the tracer's radiance bound, timed and measured as the
//! others, with each pixel's certified bound kept. The Pareto front is the fixed
//! configurations' alone; each budget row says whether it lies on or below it (no fixed
//! configuration is at least as fast and at least as accurate, and strictly better in one).
//!
//! Spectral bands (`--only bands` runs this part alone). The two dispersive scenes (the prism
//! and the diamond) are rendered with `Settings::bands` = K for K from 0 (RGB, dispersion off)
//! to 48 and compared with the same scene at K = 64 (`spectral::MAX_BANDS`), with the same
//! error measures and timing; that measurement chooses `DEFAULT_BANDS`. It writes
//! docs/bands.{png,csv} and the bands section of docs/tradeoff.md (with `--only bands`, that
//! section alone is replaced and the rest of the file kept).

use hall::reference::render::Reference;
use hall::render::{Camera, Samples, render_pixel_bounded_into, render_pixel_color};
use hall::shapes::{self, ListScene};
use hall::{
    Attenuation, Counters, Fresnel, HallShader, Material, Offset, PhongShader, PowerMethod, Rgb,
    Settings, Shader, SpecularLobe, Tracer, TransmissionLobe,
};
use plotters::prelude::*;
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

const HELP: &str = "\
tradeoff: hall's speed against accuracy chart

USAGE: cargo run --release -p hall-tools --example tradeoff -- [FLAGS]

  --quick        CI-sized run: 160x120, 1 timing run per configuration, fewer configurations
  --size WxH     image size (default 320x240)
  --samples N    samples per pixel on the fixed grid of render_pixel (default 1)
  --runs N       timing runs per configuration, the median is kept (default 5)
  --only bands   only the spectral bands section: writes bands.{png,csv} and replaces the
                 bands section of tradeoff.md, keeping the rest of it
  --out DIR      where to write tradeoff.{png,csv,md}, acne.png and bands.{png,csv}
                 (default: the repository's docs/, wherever this runs from)
  --help         this text";

struct Args {
    w: u32,
    h: u32,
    samples: Samples,
    runs: usize,
    quick: bool,
    /// `--only bands`: the spectral bands section alone.
    only_bands: bool,
    out: PathBuf,
    /// [`provenance`] taken when the run starts, so that both headings name the code that ran.
    provenance: String,
}

/// The repository's docs/: found from the package that builds this example (`tools`, one level
/// below the root), not from the working directory, so that a run from anywhere in the
/// repository updates the committed files.
fn docs_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .find(|d| d.join("include/hall.h").exists())
        .expect("the hall repository root (with include/hall.h) above this package")
        .join("docs")
}

/// The line that says when, on what code and on what machine a run was made, written under
/// both headings of tradeoff.md (the whole chart's and the bands section's, which `--only
/// bands` replaces alone): the date in UTC, `git rev-parse --short HEAD` of the repository
/// ("unknown" without git; a tree with uncommitted changes is not marked), the cores the OS
/// reports, the CPU model of /proc/cpuinfo ("unknown CPU" where there is none) and the load
/// average when the run starts ([`load_average`]; left out where there is none), so that a
/// run on a busy machine says so.
fn provenance() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let (y, m, d) = civil_from_days(secs / 86_400);
    let root = docs_dir()
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    let commit = std::process::Command::new("git")
        .arg("-C")
        .arg(&root)
        .args(["rev-parse", "--short", "HEAD"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "unknown".into());
    let cores = std::thread::available_parallelism().map_or(0, usize::from);
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|c| {
            c.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_string())
        })
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "unknown CPU".into());
    let load = load_average().map_or(String::new(), |l| {
        format!(", load average {l} at the start")
    });
    format!("Run {y:04}-{m:02}-{d:02} (UTC) at commit {commit}, on {cores} cores ({cpu}){load}.")
}

/// The 1-minute load average of /proc/loadavg, as written there ("4.06"), or `None` where
/// there is none.
fn load_average() -> Option<String> {
    std::fs::read_to_string("/proc/loadavg")
        .ok()?
        .split_whitespace()
        .next()
        .map(str::to_string)
}

/// The proleptic Gregorian (year, month, day) of `days` since 1970-01-01 (Howard Hinnant's
/// `civil_from_days`, for days ≥ 0).
fn civil_from_days(days: u64) -> (u64, u64, u64) {
    let z = days + 719_468;
    let era = z / 146_097;
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1_460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    (yoe + era * 400 + u64::from(m <= 2), m, d)
}

fn parse() -> Result<Args, String> {
    let mut a = Args {
        w: 320,
        h: 240,
        samples: Samples::ONE,
        runs: 5,
        quick: false,
        only_bands: false,
        out: docs_dir(),
        provenance: provenance(),
    };
    let mut size_set = false;
    let mut runs_set = false;
    let mut it = std::env::args().skip(1);
    while let Some(f) = it.next() {
        let mut val = |name: &str| it.next().ok_or(format!("{name} needs a value"));
        match f.as_str() {
            "--help" | "-h" => {
                println!("{HELP}");
                std::process::exit(0);
            }
            "--quick" => a.quick = true,
            "--size" => {
                let v = val("--size")?;
                let (w, h) = v.split_once('x').ok_or("--size needs WxH")?;
                a.w = w.parse().map_err(|e| format!("--size: {e}"))?;
                a.h = h.parse().map_err(|e| format!("--size: {e}"))?;
                size_set = true;
            }
            "--samples" => {
                let n: u32 = val("--samples")?
                    .parse()
                    .map_err(|e| format!("--samples: {e}"))?;
                a.samples = Samples::new(n).map_err(|e| format!("--samples: {e}"))?;
            }
            "--runs" => {
                a.runs = val("--runs")?.parse().map_err(|e| format!("{e}"))?;
                runs_set = true;
            }
            "--out" => a.out = PathBuf::from(val("--out")?),
            "--only" => match val("--only")?.as_str() {
                "bands" => a.only_bands = true,
                other => return Err(format!("--only {other}: the only section is bands")),
            },
            other => return Err(format!("unknown flag {other} (try --help)")),
        }
    }
    if a.quick {
        if !size_set {
            (a.w, a.h) = (160, 120);
        }
        if !runs_set {
            a.runs = 1;
        }
    }
    if a.w == 0 || a.h == 0 || a.runs == 0 {
        return Err("--size and --runs must be positive".into());
    }
    Ok(a)
}

// ---------------------------------------------------------------------------------------------
// Configurations

#[derive(Clone, Copy, PartialEq)]
enum FresnelChoice {
    /// The scene's own choice (exact dielectric on the glass).
    Scene,
    /// Schlick's approximation wherever the scene has the exact dielectric.
    Schlick,
    /// A constant: the dielectric's value at normal incidence (model choice).
    Constant,
}

#[derive(Clone, Copy, PartialEq)]
enum AttenChoice {
    Scene,
    None,
    Glassner,
}

#[derive(Clone, Copy, PartialEq)]
enum Lobes {
    Hall,
    /// Phong's (R·V)^n and the Phong-like (T·L)^n' in the Hall shader.
    Phong,
    /// Whitted's equation with Phong highlights ([`PhongShader`]).
    PhongShader,
}

#[derive(Clone)]
struct Config {
    name: String,
    /// Which factor it varies: default, fresnel, power, depth, epsilon, offset, shadow, preset,
    /// model; budget (an error budget) and bounded (the default, rendered with its bound).
    group: &'static str,
    settings: Settings,
    power: PowerMethod,
    fresnel: FresnelChoice,
    atten: AttenChoice,
    lobes: Lobes,
}

impl Config {
    fn default_config() -> Self {
        Self {
            name: "default".into(),
            group: "default",
            settings: Settings::default(),
            power: PowerMethod::Powf,
            fresnel: FresnelChoice::Scene,
            atten: AttenChoice::Scene,
            lobes: Lobes::Hall,
        }
    }
    fn vary(group: &'static str, name: &str, f: impl FnOnce(&mut Config)) -> Self {
        let mut c = Self::default_config();
        c.group = group;
        c.name = name.into();
        f(&mut c);
        c
    }
}

fn chart_configs(quick: bool) -> Vec<Config> {
    let mut v = vec![Config::default_config()];
    v.push(Config::vary("fresnel", "fresnel=schlick", |c| {
        c.fresnel = FresnelChoice::Schlick
    }));
    for (n, p) in [
        ("power=integer", PowerMethod::Integer),
        ("power=schlick", PowerMethod::Schlick),
    ] {
        v.push(Config::vary("power", n, |c| c.power = p));
    }
    let depths: &[u32] = if quick {
        &[1, 2, 4, 12]
    } else {
        &[1, 2, 3, 4, 6, 8, 12]
    };
    for &d in depths {
        v.push(Config::vary("depth", &format!("depth={d},eps=0"), |c| {
            c.settings.max_depth = d;
            c.settings.epsilon = 0.0;
        }));
    }
    let eps: &[(f32, &str)] = if quick {
        &[(1.0 / 64.0, "1/64"), (1.0 / 1024.0, "1/1024")]
    } else {
        &[
            (1.0 / 16.0, "1/16"),
            (1.0 / 64.0, "1/64"),
            (1.0 / 256.0, "1/256"),
            (1.0 / 1024.0, "1/1024"),
            (1.0 / 4096.0, "1/4096"),
        ]
    };
    for &(e, s) in eps {
        v.push(Config::vary("epsilon", &format!("eps={s},depth=32"), |c| {
            c.settings.max_depth = 32;
            c.settings.epsilon = e;
        }));
    }
    for (n, o) in [
        ("offset=fixed:1e-4", Offset::Fixed(1e-4)),
        ("offset=fixed:1e-2", Offset::Fixed(1e-2)),
    ] {
        v.push(Config::vary("offset", n, |c| c.settings.offset = o));
    }
    // The light ε (Settings::light_epsilon): 0 casts a shadow ray for every light that adds
    // anything (hall before 0.4); ε itself cuts lights as it cuts branches, at the default ε
    // and at a finer one.
    for (n, light, e) in [
        ("light-eps=0", 0.0, 1.0 / 1024.0),
        ("light-eps=eps", 1.0 / 1024.0, 1.0 / 1024.0),
        ("light-eps=eps,eps=1/4096", 1.0 / 4096.0, 1.0 / 4096.0),
    ] {
        v.push(Config::vary("shadow", n, |c| {
            c.settings.light_epsilon = light;
            c.settings.epsilon = e;
        }));
    }
    // Presets: from everything exact to everything approximated.
    v.push(Config::vary("preset", "preset:exact", |c| {
        c.settings.max_depth = hall::reference::render::REFERENCE_DEPTH;
        c.settings.epsilon = 0.0;
        c.settings.light_epsilon = 0.0;
    }));
    v.push(Config::vary("preset", "preset:balanced", |c| {
        c.power = PowerMethod::Integer;
        c.settings.epsilon = 1.0 / 256.0;
        c.settings.max_depth = 8;
    }));
    v.push(Config::vary("preset", "preset:fast", |c| {
        c.power = PowerMethod::Integer;
        c.fresnel = FresnelChoice::Schlick;
        c.settings.epsilon = 1.0 / 64.0;
        c.settings.max_depth = 6;
    }));
    v.push(Config::vary("preset", "preset:preview", |c| {
        c.power = PowerMethod::Schlick;
        c.fresnel = FresnelChoice::Schlick;
        c.settings.epsilon = 1.0 / 16.0;
        c.settings.max_depth = 2;
    }));
    v
}

/// The error budget's fixed targets (`Settings::error_budget`), per primary ray in linear RGB.
const BUDGET_TARGETS: [f32; 4] = [1e-4, 1e-3, 1e-2, 1e-1];

/// The error budget rows of one scene: the default configuration rendered with its bound (no
/// budget; group "bounded"), then the default configuration with each of [`BUDGET_TARGETS`]
/// and with `default_max` (the scene's default-configuration maximum pixel error, named
/// `true` beside it; left out when it is 0 or not finite, where it would mean no budget), in
/// increasing order of target (group "budget").
fn budget_configs(default_max: f64) -> Vec<(Config, bool)> {
    let mut targets: Vec<(f32, bool)> = BUDGET_TARGETS.iter().map(|&t| (t, false)).collect();
    let at_max = default_max as f32;
    if at_max > 0.0 && at_max.is_finite() {
        targets.push((at_max, true));
    }
    targets.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut v = vec![(Config::vary("bounded", "default, bounded", |_| {}), false)];
    for (t, at_max) in targets {
        let name = if at_max {
            format!("budget={} (default's max)", fmt_target(t))
        } else {
            format!("budget={}", fmt_target(t))
        };
        v.push((
            Config::vary("budget", &name, |c| c.settings.error_budget = t),
            at_max,
        ));
    }
    v
}

/// A target as the chart labels it: "1e-4", "8.8e-4".
fn fmt_target(t: f32) -> String {
    let s = format!("{t:.1e}");
    s.replace(".0e", "e")
}

fn model_configs() -> Vec<Config> {
    vec![
        Config::vary("model", "fresnel=constant", |c| {
            c.fresnel = FresnelChoice::Constant
        }),
        Config::vary("model", "attenuation=none", |c| c.atten = AttenChoice::None),
        Config::vary("model", "attenuation=glassner", |c| {
            c.atten = AttenChoice::Glassner
        }),
        Config::vary("model", "lobes=phong", |c| c.lobes = Lobes::Phong),
        Config::vary("model", "shader=phong", |c| c.lobes = Lobes::PhongShader),
    ]
}

/// Returns the scene as configuration `c` models it.
fn prepare(scene: &ListScene, c: &Config) -> ListScene {
    let mut s = scene.clone();
    s.map_materials(|m| {
        let mut m = *m;
        let ior = m.ior;
        for (f, reflect) in [(&mut m.fsr, true), (&mut m.fst, false)] {
            if *f == Fresnel::Dielectric {
                match c.fresnel {
                    FresnelChoice::Scene => {}
                    FresnelChoice::Schlick => *f = Fresnel::Schlick,
                    FresnelChoice::Constant => {
                        let f0 = hall::fresnel::f0_from_indices(1.0, ior);
                        *f = Fresnel::Constant(Rgb::splat(if reflect { f0 } else { 1.0 - f0 }));
                    }
                }
            }
        }
        for a in [&mut m.tr, &mut m.tt] {
            match (c.atten, *a) {
                (AttenChoice::None, _) => *a = Attenuation::None,
                // The same fraction left after one unit: 1/(1 + a) = T.
                (AttenChoice::Glassner, Attenuation::Exponential(t)) => {
                    *a = Attenuation::Glassner(t.map(|t| 1.0 / t.max(1e-6) - 1.0))
                }
                _ => {}
            }
        }
        if c.lobes == Lobes::Phong {
            m.specular_lobe = SpecularLobe::Phong;
            m.transmission_lobe = TransmissionLobe::Phong;
        }
        m
    })
    .expect("a configuration keeps the materials valid");
    s
}

// ---------------------------------------------------------------------------------------------
// Rendering

struct Image {
    px: Vec<[f64; 3]>,
    counters: Counters,
    /// Per pixel, the dispersive splits of its trees (empty for the f64 reference).
    splits: Vec<u64>,
    /// Per pixel, the certified truncation bound (`BoundedColor::bound`; empty unless the
    /// render was bounded).
    bounds: Vec<f64>,
}

fn render_with<Sh: Shader>(
    t: &Tracer<Sh>,
    scene: &ListScene,
    cam: &Camera,
    (w, h): (u32, u32),
    spp: Samples,
    parallel: bool,
) -> Image {
    // Color only: the chart is about the image, not the render passes.
    let pixel = |x: u32, y: u32| {
        let p = render_pixel_color(t, scene, cam, (x, y), (w, h), spp);
        (p.color, p.counters)
    };
    let out: Vec<(Rgb, Counters)> = if parallel {
        (0..h)
            .into_par_iter()
            .flat_map_iter(|y| (0..w).map(move |x| pixel(x, y)))
            .collect()
    } else {
        (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .map(|(x, y)| pixel(x, y))
            .collect()
    };
    let mut counters = Counters::default();
    for (_, c) in &out {
        counters.add(c);
    }
    Image {
        px: out
            .iter()
            .map(|(c, _)| [f64::from(c.r), f64::from(c.g), f64::from(c.b)])
            .collect(),
        counters,
        splits: out.iter().map(|(_, c)| c.splits).collect(),
        bounds: Vec::new(),
    }
}

fn render_f32(
    c: &Config,
    scene: &ListScene,
    cam: &Camera,
    size: (u32, u32),
    spp: Samples,
) -> Image {
    match c.lobes {
        Lobes::PhongShader => {
            let t = Tracer::with_shader(c.settings, PhongShader).expect("valid settings");
            render_with(&t, scene, cam, size, spp, false)
        }
        _ => {
            let t = Tracer::with_shader(c.settings, HallShader::with_power(c.power))
                .expect("valid settings");
            render_with(&t, scene, cam, size, spp, false)
        }
    }
}

fn render_reference(r: &Reference, (w, h): (u32, u32), spp: Samples) -> Image {
    let mut counters = Counters::default();
    let mut px = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let c = r.render_pixel((x, y), (w, h), spp, &mut counters);
            px.push(c.to_array());
        }
    }
    Image {
        px,
        counters,
        splits: Vec::new(),
        bounds: Vec::new(),
    }
}

/// Renders as [`render_f32`] does (single-threaded, the Hall shader with `c.power`), but each
/// pixel with `render_pixel_bounded_into` and the tracer's radiance bound for the scene, so
/// that `c.settings.error_budget` is spent against it and each pixel's certified bound is
/// kept. The tracer and the radiance bound are made inside, so a timed call pays for both.
fn render_bounded(
    c: &Config,
    scene: &ListScene,
    cam: &Camera,
    (w, h): (u32, u32),
    spp: Samples,
) -> Image {
    let t =
        Tracer::with_shader(c.settings, HallShader::with_power(c.power)).expect("valid settings");
    let bound = t.radiance_bound(scene);
    let n = (w * h) as usize;
    let (mut px, mut splits, mut bounds) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    let mut counters = Counters::default();
    for y in 0..h {
        for x in 0..w {
            let mut pc = Counters::default();
            let (p, _, _) =
                render_pixel_bounded_into(&t, scene, &bound, cam, (x, y), (w, h), spp, &mut pc);
            px.push([
                f64::from(p.color.r),
                f64::from(p.color.g),
                f64::from(p.color.b),
            ]);
            splits.push(pc.splits);
            bounds.push(p.bound);
            counters.add(&pc);
        }
    }
    Image {
        px,
        counters,
        splits,
        bounds,
    }
}

/// Runs `f` up to `runs` times after one warm-up run (which is kept as a timed run when it
/// took over a second), stopping early once 8 s have been spent and two runs are in; returns
/// the last result and the median, min and max seconds.
fn timed<T>(runs: usize, mut f: impl FnMut() -> T) -> (T, f64, f64, f64) {
    let mut times = Vec::with_capacity(runs);
    let t0 = Instant::now();
    let mut last = Some(f());
    let first = t0.elapsed().as_secs_f64();
    if first > 1.0 {
        times.push(first);
    }
    let mut spent = first;
    while times.len() < runs && !(spent > 8.0 && times.len() >= 2) {
        let t0 = Instant::now();
        last = Some(f());
        let t = t0.elapsed().as_secs_f64();
        spent += t;
        times.push(t);
    }
    times.sort_by(f64::total_cmp);
    let med = times[times.len() / 2];
    (
        last.expect("runs > 0"),
        med,
        times[0],
        times[times.len() - 1],
    )
}

/// Returns the number of pixels of `a` with a channel more than `tol` from `b`.
fn pixels_over(a: &Image, b: &Image, tol: f64) -> usize {
    a.px.iter()
        .zip(&b.px)
        .filter(|(p, q)| (0..3).any(|k| (p[k] - q[k]).abs() > tol))
        .count()
}

/// The glass scene's worst pixels against the reference, with its checkered floor and with the
/// floor made one color (`preset:exact` both times).
struct GlassOutliers {
    checker: (f64, f64, usize),
    uniform: (f64, f64, usize),
    pixels: usize,
}

impl GlassOutliers {
    fn markdown(&self) -> String {
        let row = |name: &str, (mae, p999, over): (f64, f64, usize)| {
            format!(
                "| {name} | {} | {} | {over} of {} |\n",
                fmt_e(mae),
                fmt_e(p999),
                self.pixels
            )
        };
        let verdict = if self.uniform.1 < 1.0 / 255.0 {
            "under 1/255"
        } else {
            "still not under 1/255"
        };
        format!(
            "\n## Where the glass scene's outliers come from\n\n`preset:exact` (depth 16, ε = 0, light ε = 0) \
             against the reference, as in the glass table, and again with the checkerboard \
             floor made one color. Seen through several refractions the board shrinks, so \
             checker edges pass very close to many sample positions, and there f32 and f64 \
             rays can land on different squares. With the floor one color ({} against {} \
             pixels off by more than 1/255) the p99.9 error is {verdict}; what remains are \
             other edges seen through the glass (silhouettes, TIR boundaries).\n\n\
             | floor | MAE | p99.9 | pixels off by > 1/255 |\n| --- | --- | --- | --- |\n{}{}",
            self.uniform.2,
            self.checker.2,
            row("checkered", self.checker),
            row("one color", self.uniform)
        )
    }
}

/// Renders the glass scene's `preset:exact` against its reference, as it is and with its floor
/// made uniform (each against its own reference).
fn glass_outliers(configs: &[Config], size: (u32, u32), spp: Samples) -> GlassOutliers {
    let exact = configs
        .iter()
        .find(|c| c.name == "preset:exact")
        .expect("the full run has preset:exact");
    let measure = |scene: &ListScene, cam: &Camera| {
        let reference = render_reference(&Reference::new(scene, cam), size, spp);
        let img = render_f32(exact, &prepare(scene, exact), cam, size, spp);
        let (mae, p999, _) = errors(&img, &reference);
        (mae, p999, pixels_over(&img, &reference, 1.0 / 255.0))
    };
    let (mut g, gc) = shapes::glass_scene(1.0);
    let with_checker = measure(&g, &gc);
    for s in &mut g.shapes {
        if let shapes::Shape::Plane(p) = s
            && let shapes::Surface::Checker { material, a, .. } = p.surface
        {
            // The board's own Fdr is its even squares' color: the floor all in that color.
            assert_eq!(g.materials.get(material).map(|m| m.fdr), Some(a));
            p.surface = shapes::Surface::Uniform(material);
        }
    }
    let uniform = measure(&g, &gc);
    eprintln!(
        "glass outliers: checkered floor p99.9 {} ({} px > 1/255), one-color floor p99.9 {} ({} px)",
        fmt_e(with_checker.1),
        with_checker.2,
        fmt_e(uniform.1),
        uniform.2
    );
    GlassOutliers {
        checker: with_checker,
        uniform,
        pixels: (size.0 * size.1) as usize,
    }
}

/// Returns (MAE, p99.9 pixel error, max pixel error) of `a` against `b`; a pixel's error is
/// its largest channel difference.
fn errors(a: &Image, b: &Image) -> (f64, f64, f64) {
    let mut sum = 0.0;
    let mut per_pixel: Vec<f64> =
        a.px.iter()
            .zip(&b.px)
            .map(|(p, q)| {
                let d = [0, 1, 2].map(|k| (p[k] - q[k]).abs());
                sum += d[0] + d[1] + d[2];
                d[0].max(d[1]).max(d[2])
            })
            .collect();
    per_pixel.sort_by(f64::total_cmp);
    let k = ((per_pixel.len() as f64) * 0.999).ceil() as usize;
    let p999 = per_pixel[k.clamp(1, per_pixel.len()) - 1];
    let max = per_pixel.last().copied().unwrap_or(0.0);
    (sum / (3.0 * a.px.len() as f64), p999, max)
}

// ---------------------------------------------------------------------------------------------
// Scenes

struct Row {
    scene: &'static str,
    cfg: Config,
    time: f64,
    tmin: f64,
    tmax: f64,
    mae: f64,
    p999: f64,
    /// The largest pixel error (largest channel difference) over the image.
    max_err: f64,
    rays: u64,
    nodes: u64,
    /// On the Pareto front of the scene's fixed configurations (never for a budget row).
    pareto: bool,
    /// What a bounded render adds (the error budget rows and the default's bounded render).
    budget: Option<BudgetStats>,
}

/// A bounded render's figures: its target and its per-pixel certified bounds.
struct BudgetStats {
    /// `Settings::error_budget` (0: none, the default configuration rendered with its bound).
    target: f32,
    /// Whether the target is the scene's default-configuration maximum pixel error.
    at_default_max: bool,
    /// Mean and maximum over the pixels of `BoundedColor::bound`.
    bound_mean: f64,
    bound_max: f64,
    /// Primary rays over budget (`Counters::over_budget`).
    over_budget: u64,
    /// On or below the fixed configurations' front: no fixed row of the scene is at least as
    /// fast and at least as accurate (MAE), and strictly better in one.
    below_front: bool,
    /// The same with rays in place of time: exact counts, which no load on the machine moves
    /// (but which do not see what a ray costs, nor the bound's bookkeeping).
    below_front_rays: bool,
}

impl BudgetStats {
    fn new(target: f32, at_default_max: bool, img: &Image) -> Self {
        let n = img.bounds.len().max(1) as f64;
        Self {
            target,
            at_default_max,
            bound_mean: img.bounds.iter().sum::<f64>() / n,
            bound_max: img.bounds.iter().copied().fold(0.0, f64::max),
            over_budget: img.counters.over_budget,
            below_front: false,
            below_front_rays: false,
        }
    }
}

/// Whether `(t, e)` is dominated by a point of `pts`: one at least as fast and at least as
/// accurate, and strictly better in one (so a point never dominates itself).
fn dominated((t, e): (f64, f64), pts: &[(f64, f64)]) -> bool {
    pts.iter()
        .any(|&(tj, ej)| tj <= t && ej <= e && (tj < t || ej < e))
}

/// Marks one scene's rows: the Pareto front of its fixed configurations (by time and MAE; the
/// bounded rows are not part of it), and for each bounded row whether it lies on or below
/// that front, and on or below the fixed configurations' front by rays and MAE.
fn mark_pareto(rows: &mut [Row]) {
    let fixed = |cost: fn(&Row) -> f64| -> Vec<(f64, f64)> {
        rows.iter()
            .filter(|r| r.budget.is_none())
            .map(|r| (cost(r), r.mae))
            .collect()
    };
    let (by_time, by_rays) = (fixed(|r| r.time), fixed(|r| r.rays as f64));
    for r in rows.iter_mut() {
        let below = !dominated((r.time, r.mae), &by_time);
        let below_rays = !dominated((r.rays as f64, r.mae), &by_rays);
        match &mut r.budget {
            None => r.pareto = below,
            Some(b) => {
                r.pareto = false;
                b.below_front = below;
                b.below_front_rays = below_rays;
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Output

fn fmt_e(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else {
        format!("{x:.2e}")
    }
}

const GROUP_COLORS: [(&str, RGBColor); 9] = [
    ("default", RGBColor(0, 0, 0)),
    ("shadow", RGBColor(23, 190, 207)),
    ("fresnel", RGBColor(214, 39, 40)),
    ("power", RGBColor(255, 127, 14)),
    ("depth", RGBColor(31, 119, 180)),
    ("epsilon", RGBColor(44, 160, 44)),
    ("offset", RGBColor(148, 103, 189)),
    ("preset", RGBColor(140, 86, 75)),
    ("reference", RGBColor(227, 119, 194)),
];

/// The error budget series' color (its measured MAE and its certified bound).
const BUDGET_COLOR: RGBColor = RGBColor(150, 150, 0);
/// The budget targets' labels: the series' color, darker, to read as text.
const BUDGET_LABEL: RGBColor = RGBColor(100, 100, 0);

fn group_color(g: &str) -> RGBColor {
    GROUP_COLORS
        .iter()
        .find(|(n, _)| *n == g)
        .map_or(RGBColor(90, 90, 90), |(_, c)| *c)
}

/// Returns the 1-2-5 ticks within \[lo, hi\] (a log axis over less than a decade otherwise
/// gets a single label).
fn key_points(lo: f64, hi: f64) -> Vec<f64> {
    let mut v = Vec::new();
    let mut decade = 10f64.powf(lo.log10().floor());
    while decade <= hi {
        for m in [1.0, 2.0, 5.0] {
            let x = m * decade;
            if x >= lo && x <= hi {
                // Round to the decade's own digits so the labels print cleanly.
                v.push(format!("{x:.6e}").parse().unwrap_or(x));
            }
        }
        decade *= 10.0;
    }
    v
}

type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// A marker of the chart's legend.
#[derive(Clone, Copy)]
enum Key {
    /// A filled circle (a group's points).
    Dot(RGBColor),
    /// A line through filled circles (the budget's measured MAE).
    Line(RGBColor),
    /// A dashed line through hollow circles (the budget's certified bound).
    Dashed(RGBColor),
    /// A gray line through a black ring (the Pareto front).
    Front,
    /// A filled square (the f64 reference).
    Square(RGBColor),
}

/// Draws the chart's one legend, shared by the panels, as a row of entries across `area`
/// (wrapping to a second row when they do not fit).
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    entries: &[(String, Key)],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let font: TextStyle = ("sans-serif", 13).into_font().into();
    let (aw, _) = area.dim_in_pixel();
    let (mut x, mut y) = (24i32, 14i32);
    for (label, key) in entries {
        let (tw, _) = area.estimate_text_size(label, &font)?;
        let width = 34 + tw as i32 + 18;
        if x + width > aw as i32 && x > 24 {
            (x, y) = (24, y + 24);
        }
        let c = (x + 14, y);
        match *key {
            Key::Dot(col) => area.draw(&Circle::new(c, 5, col.filled()))?,
            Key::Line(col) => {
                area.draw(&PathElement::new(
                    vec![(c.0 - 14, c.1), (c.0 + 14, c.1)],
                    col.stroke_width(2),
                ))?;
                area.draw(&Circle::new(c, 5, col.filled()))?;
            }
            Key::Dashed(col) => {
                for (a, b) in [(-14, -8), (8, 14)] {
                    area.draw(&PathElement::new(
                        vec![(c.0 + a, c.1), (c.0 + b, c.1)],
                        col.stroke_width(1),
                    ))?;
                }
                area.draw(&Circle::new(c, 5, col.filled()))?;
                area.draw(&Circle::new(c, 3, WHITE.filled()))?;
            }
            Key::Front => {
                area.draw(&PathElement::new(
                    vec![(c.0 - 14, c.1), (c.0 + 14, c.1)],
                    RGBColor(120, 120, 120).stroke_width(2),
                ))?;
                area.draw(&Circle::new(c, 8, BLACK.stroke_width(1)))?;
            }
            Key::Square(col) => {
                area.draw(&Rectangle::new(
                    [(c.0 - 5, c.1 - 5), (c.0 + 5, c.1 + 5)],
                    col.filled(),
                ))?;
            }
        }
        area.draw(&Text::new(label.clone(), (x + 34, y - 7), font.clone()))?;
        x += width;
    }
    Ok(())
}

fn draw_chart(
    path: &Path,
    rows: &[Row],
    refs: &[(&'static str, f64)],
    scenes: &[&'static str],
) -> DrawResult {
    let (w, h) = (500 * scenes.len().max(1) as u32, 720u32);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE)?;
        let (title, body) = root.split_vertically(40);
        title.draw(&Text::new(
            "hall: render time against error vs the f64 reference (one factor at a time \
             around the default; the error budget's points are labelled by their target, \
             \"(max)\" = the scene's default-configuration maximum pixel error)",
            (12, 12),
            ("sans-serif", 17).into_font(),
        ))?;
        let (legend, body) = body.split_vertically(56);
        let mut entries: Vec<(String, Key)> = GROUP_COLORS
            .iter()
            .take(8)
            .filter(|(g, _)| rows.iter().any(|r| r.cfg.group == *g))
            .map(|(g, c)| ((*g).to_string(), Key::Dot(*c)))
            .collect();
        entries.push(("Pareto front of the fixed settings".into(), Key::Front));
        if rows.iter().any(|r| r.cfg.group == "budget") {
            entries.push(("error budget: measured MAE".into(), Key::Line(BUDGET_COLOR)));
            entries.push((
                "error budget: certified bound (mean per pixel)".into(),
                Key::Dashed(BUDGET_COLOR),
            ));
        }
        entries.push((
            "f64 reference (error 0, on the time axis)".into(),
            Key::Square(group_color("reference")),
        ));
        draw_legend(&legend, &entries)?;
        let panels = body.split_evenly((1, scenes.len()));
        for (panel, scene) in panels.iter().zip(scenes) {
            // The fixed configurations and the budget series (the default's bounded render
            // is in the tables only).
            let rs: Vec<&Row> = rows
                .iter()
                .filter(|r| r.scene == *scene && r.cfg.group != "bounded")
                .collect();
            let mut budget: Vec<(&Row, &BudgetStats)> = rs
                .iter()
                .filter_map(|r| Some((*r, r.budget.as_ref()?)))
                .collect();
            budget.sort_by(|a, b| a.1.target.total_cmp(&b.1.target));
            // The certified bounds that can be drawn (an infinite bound cannot).
            let bounds: Vec<f64> = budget
                .iter()
                .map(|(_, b)| b.bound_mean)
                .filter(|b| b.is_finite())
                .collect();
            let ref_t = refs.iter().find(|(s, _)| s == scene).map_or(1.0, |r| r.1);
            let tmin = rs.iter().map(|r| r.time).fold(ref_t, f64::min) / 1.6;
            let tmax = rs.iter().map(|r| r.time).fold(ref_t, f64::max) * 1.6;
            let pos: Vec<f64> = rs
                .iter()
                .map(|r| r.mae)
                .chain(bounds.iter().copied())
                .filter(|&e| e > 0.0)
                .collect();
            let emin = pos.iter().copied().fold(f64::INFINITY, f64::min).max(1e-12);
            let emax = pos.iter().copied().fold(0.0, f64::max).max(emin * 10.0);
            // The bottom of the axis is the reference's own row (error 0 on a log axis).
            let floor = emin / 8.0;
            let mut chart = ChartBuilder::on(panel)
                .caption(format!("{scene} scene"), ("sans-serif", 18))
                .margin(10)
                .x_label_area_size(42)
                .y_label_area_size(62)
                .build_cartesian_2d(
                    (tmin..tmax)
                        .log_scale()
                        .with_key_points(key_points(tmin, tmax)),
                    (floor..emax * 3.0).log_scale(),
                )?;
            chart
                .configure_mesh()
                .x_desc("time per image, 1 thread (s)")
                .y_desc("mean abs error, linear RGB")
                .x_label_formatter(&|x| format!("{x}"))
                .y_label_formatter(&|y| format!("{y:.0e}"))
                .label_style(("sans-serif", 13))
                .draw()?;
            // Pareto front.
            let mut front: Vec<(f64, f64)> = rs
                .iter()
                .filter(|r| r.pareto)
                .map(|r| (r.time, r.mae.max(floor)))
                .collect();
            front.sort_by(|a, b| a.0.total_cmp(&b.0));
            chart.draw_series(LineSeries::new(
                front.clone(),
                ShapeStyle::from(&RGBColor(120, 120, 120)).stroke_width(2),
            ))?;
            for (g, col) in GROUP_COLORS.iter().take(8) {
                let pts: Vec<(f64, f64)> = rs
                    .iter()
                    .filter(|r| r.cfg.group == *g)
                    .map(|r| (r.time, r.mae.max(floor)))
                    .collect();
                if pts.is_empty() {
                    continue;
                }
                let col = *col;
                chart.draw_series(pts.iter().map(|&p| Circle::new(p, 5, col.filled())))?;
            }
            for &(t, e) in &front {
                chart.draw_series(std::iter::once(Circle::new(
                    (t, e),
                    8,
                    ShapeStyle::from(&BLACK).stroke_width(1),
                )))?;
            }
            // The error budget: measured MAE (filled, solid line) and the certified bound,
            // the mean over pixels (hollow, dashed), each in order of target.
            if !budget.is_empty() {
                let bc = BUDGET_COLOR;
                let measured: Vec<(f64, f64)> = budget
                    .iter()
                    .map(|(r, _)| (r.time, r.mae.max(floor)))
                    .collect();
                let certified: Vec<(f64, f64)> = budget
                    .iter()
                    .filter(|(_, b)| b.bound_mean.is_finite())
                    .map(|(r, b)| (r.time, b.bound_mean.max(floor)))
                    .collect();
                chart.draw_series(LineSeries::new(measured.clone(), bc.stroke_width(2)))?;
                chart.draw_series(measured.iter().map(|&p| Circle::new(p, 5, bc.filled())))?;
                chart.draw_series(DashedLineSeries::new(
                    certified.clone(),
                    5,
                    4,
                    bc.stroke_width(1),
                ))?;
                // Hollow: a ring of the series' color around a white disc.
                chart.draw_series(certified.iter().map(|&p| Circle::new(p, 5, bc.filled())))?;
                chart.draw_series(certified.iter().map(|&p| Circle::new(p, 3, WHITE.filled())))?;
                for ((_, b), &(t, e)) in budget.iter().zip(&measured) {
                    let label = if b.at_default_max {
                        format!("{} (max)", fmt_target(b.target))
                    } else {
                        fmt_target(b.target)
                    };
                    chart.draw_series(std::iter::once(Text::new(
                        label,
                        (t * 1.06, e / 1.2),
                        ("sans-serif", 12).into_font().color(&BUDGET_LABEL),
                    )))?;
                }
            }
            // Labels for the presets and the default.
            for r in rs
                .iter()
                .filter(|r| r.cfg.group == "preset" || r.cfg.group == "default")
            {
                let label = r.cfg.name.trim_start_matches("preset:").to_string();
                chart.draw_series(std::iter::once(Text::new(
                    label,
                    (r.time * 1.06, r.mae.max(floor) * 1.25),
                    ("sans-serif", 12).into_font(),
                )))?;
            }
            let rc = group_color("reference");
            chart.draw_series(std::iter::once(Rectangle::new(
                [(ref_t / 1.07, floor), (ref_t * 1.07, floor * 1.5)],
                rc.filled(),
            )))?;
            chart.draw_series(std::iter::once(Text::new(
                "f64 ref",
                (ref_t / 1.5, floor * 1.8),
                ("sans-serif", 12).into_font(),
            )))?;
        }
        root.present()?;
    }
    image::save_buffer(path, &buf, w, h, image::ExtendedColorType::Rgb8)?;
    Ok(())
}

/// The acne chart: the fraction of pixels that differ (more than 8 sRGB steps in a channel)
/// from the scale-1 robust render, against the scene's scale, for a fixed epsilon and for the
/// robust offset.
fn acne(a: &Args, path: &Path, md: &mut String) -> DrawResult {
    let (w, h) = if a.quick { (96, 72) } else { (160, 120) };
    let scales: &[f32] = if a.quick {
        &[1e-2, 1.0, 1e3, 1e5]
    } else {
        &[1e-3, 1e-2, 1e-1, 1.0, 1e1, 1e2, 1e3, 1e4, 1e5]
    };
    let scene_at = |s: f32| {
        let (mut sc, cam) = shapes::default_scene(s);
        sc.map_materials(|m| Material {
            tt: Attenuation::None,
            tr: Attenuation::None,
            ..*m
        })
        .expect("clear materials are valid");
        (sc, cam)
    };
    let srgb = |img: &Image| -> Vec<[u8; 3]> {
        img.px
            .iter()
            .map(|p| Rgb::new(p[0] as f32, p[1] as f32, p[2] as f32).to_srgb8())
            .collect()
    };
    let render = |s: f32, off: Offset| {
        let (sc, cam) = scene_at(s);
        let c = Config::vary("offset", "acne", |c| c.settings.offset = off);
        let t = Tracer::with_shader(c.settings, HallShader::default()).expect("settings");
        srgb(&render_with(&t, &sc, &cam, (w, h), Samples::ONE, true))
    };
    let base = render(1.0, Offset::Robust);
    let frac = |img: &[[u8; 3]]| {
        img.iter()
            .zip(&base)
            .filter(|(p, q)| p.iter().zip(q.iter()).any(|(x, y)| x.abs_diff(*y) > 8))
            .count() as f64
            / base.len() as f64
    };
    let offsets = [
        (
            "fixed epsilon 1e-4",
            Offset::Fixed(1e-4),
            RGBColor(214, 39, 40),
        ),
        ("robust", Offset::Robust, RGBColor(31, 119, 180)),
    ];
    let mut series = Vec::new();
    md.push_str("\n## Acne against scene scale\n\n");
    md.push_str("Fraction of pixels (of a ");
    let _ = write!(md, "{w}x{h}");
    md.push_str(
        " render, attenuation off) that differ by more than 8 sRGB steps from the robust \
         render at scale 1.\n\n| scale | fixed 1e-4 | robust |\n| --- | --- | --- |\n",
    );
    let mut table = vec![Vec::new(); scales.len()];
    for (name, off, col) in offsets {
        let mut pts = Vec::new();
        for (i, &s) in scales.iter().enumerate() {
            let f = frac(&render(s, off));
            eprintln!("  acne: {name} at scale {s:e}: {:.4}", f);
            pts.push((f64::from(s), f));
            table[i].push(f);
        }
        series.push((name, col, pts));
    }
    for (i, &s) in scales.iter().enumerate() {
        let _ = writeln!(md, "| {s:e} | {:.4} | {:.4} |", table[i][0], table[i][1]);
    }
    let ymax = (table.iter().flatten().copied().fold(0.0, f64::max) * 1.25).max(0.05);
    let (cw, ch) = (640u32, 400u32);
    let mut buf = vec![255u8; (cw * ch * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (cw, ch)).into_drawing_area();
        root.fill(&WHITE)?;
        let xmin = f64::from(scales[0]) / 2.0;
        let xmax = f64::from(*scales.last().expect("scales")) * 2.0;
        let mut chart = ChartBuilder::on(&root)
            .caption("Acne pixels against scene scale", ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(55)
            .build_cartesian_2d((xmin..xmax).log_scale(), -0.005f64..ymax)?;
        chart
            .configure_mesh()
            .x_desc("scene scale (every length multiplied)")
            .y_desc("fraction of pixels wrong")
            .x_label_formatter(&|x| format!("{x:.0e}"))
            .label_style(("sans-serif", 13))
            .draw()?;
        for (name, col, pts) in series {
            chart
                .draw_series(LineSeries::new(pts.clone(), col.stroke_width(2)))?
                .label(name)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x - 8, y), (x + 8, y)], col.stroke_width(2))
                });
            chart.draw_series(pts.iter().map(|&p| Circle::new(p, 4, col.filled())))?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .position(SeriesLabelPosition::UpperLeft)
            .draw()?;
        root.present()?;
    }
    image::save_buffer(path, &buf, cw, ch, image::ExtendedColorType::Rgb8)?;
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Spectral bands

/// The numbers of bands measured (0: RGB, dispersion off), each against the same scene with
/// [`BANDS_REFERENCE`] bands.
const BAND_COUNTS: &[u32] = &[0, 1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48];
const BAND_COUNTS_QUICK: &[u32] = &[0, 2, 8, 16];
/// The reference: the most bands a split may have.
const BANDS_REFERENCE: u32 = hall::spectral::MAX_BANDS;
/// The heading of tradeoff.md's bands section: `--only bands` replaces the text from it to
/// the next `## ` heading.
const BANDS_HEADING: &str = "## Spectral bands";

struct BandRow {
    scene: &'static str,
    /// `Settings::bands` (0: RGB).
    k: u32,
    time: f64,
    tmin: f64,
    tmax: f64,
    /// Against the [`BANDS_REFERENCE`] render (0 for that render itself).
    mae: f64,
    p999: f64,
    counters: Counters,
    /// Pixels whose trees split at a dispersive interface.
    split_pixels: usize,
    /// Pixels whose trees did not split but whose color differs from the RGB render's.
    unsplit_changed: usize,
}

struct BandsRun {
    /// Per scene, the measured K in order, then the reference.
    rows: Vec<BandRow>,
    scenes: Vec<&'static str>,
    pixels: usize,
    /// The default K this measurement chooses ([`choose_bands`]) and by which error.
    chosen: Option<(u32, BandRule)>,
}

/// Which error chose the default K.
#[derive(Clone, Copy, PartialEq)]
enum BandRule {
    /// p99.9 below 1/255 on every scene: the rule.
    P999,
    /// MAE below 1/255 on every scene, when no measured K meets the p99.9 rule.
    Mae,
}

/// The default K: the smallest K from which on every measured K ≥ 1 has p99.9 below 1/255
/// against the reference on every scene; if none has, the same with MAE.
fn choose_bands(rows: &[BandRow], scenes: &[&str], ks: &[u32]) -> Option<(u32, BandRule)> {
    let smallest = |err: fn(&BandRow) -> f64| {
        let mut chosen = None;
        // From the largest K down: the last K of the unbroken run that passes on every scene.
        for &k in ks.iter().rev().filter(|&&k| k > 0) {
            let pass = scenes.iter().all(|s| {
                rows.iter()
                    .any(|r| r.scene == *s && r.k == k && err(r) < 1.0 / 255.0)
            });
            if !pass {
                break;
            }
            chosen = Some(k);
        }
        chosen
    };
    smallest(|r| r.p999)
        .map(|k| (k, BandRule::P999))
        .or_else(|| smallest(|r| r.mae).map(|k| (k, BandRule::Mae)))
}

impl BandsRun {
    fn row(&self, scene: &str, k: u32) -> Option<&BandRow> {
        self.rows.iter().find(|r| r.scene == scene && r.k == k)
    }
    fn measured(&self) -> Vec<u32> {
        let mut ks: Vec<u32> = self.rows.iter().map(|r| r.k).collect();
        ks.sort_unstable();
        ks.dedup();
        ks
    }
}

/// Renders the dispersive scenes at each K of [`BAND_COUNTS`] and at [`BANDS_REFERENCE`]
/// (default settings otherwise, the f32 tracer, single-threaded and timed as the chart's
/// configurations are).
fn measure_bands(a: &Args) -> Result<BandsRun, Box<dyn std::error::Error>> {
    let size = (a.w, a.h);
    let spp = a.samples;
    let ks = if a.quick {
        BAND_COUNTS_QUICK
    } else {
        BAND_COUNTS
    };
    let scenes: Vec<(&'static str, ListScene, Camera)> = {
        let (p, pc) = shapes::prism_scene(1.0);
        let (d, dc) = shapes::diamond_scene(1.0);
        vec![("prism", p, pc), ("diamond", d, dc)]
    };
    let start = Instant::now();
    let total = scenes.len() * (ks.len() + 1);
    let mut done = 0;
    let mut rows = Vec::new();
    for (name, scene, cam) in &scenes {
        let render = |k: u32| -> Result<_, hall::TraceError> {
            let t = Tracer::new(Settings {
                bands: k,
                ..Settings::default()
            })?;
            Ok(timed(a.runs, || {
                render_with(&t, scene, cam, size, spp, false)
            }))
        };
        let mut log = |k: u32, t: f64, img: &Image, err: (f64, f64)| {
            done += 1;
            eprintln!(
                "[{done}/{total}] {:6.1}s  {name}: bands={k:<3} {t:.4}s  MAE {}  p99.9 {}  \
                 rays {}  splits {}",
                start.elapsed().as_secs_f64(),
                fmt_e(err.0),
                fmt_e(err.1),
                img.counters.rays(),
                img.counters.splits
            );
        };
        let (reference, rt, rmin, rmax) = render(BANDS_REFERENCE)?;
        log(BANDS_REFERENCE, rt, &reference, (0.0, 0.0));
        let mut rgb: Option<Image> = None;
        let row = |k, img: &Image, (t, tmin, tmax), (mae, p999), rgb: Option<&Image>| BandRow {
            scene: name,
            k,
            time: t,
            tmin,
            tmax,
            mae,
            p999,
            counters: img.counters,
            split_pixels: img.splits.iter().filter(|&&s| s > 0).count(),
            unsplit_changed: rgb.map_or(0, |rgb| {
                (0..img.px.len())
                    .filter(|&i| img.splits[i] == 0 && img.px[i] != rgb.px[i])
                    .count()
            }),
        };
        for &k in ks {
            let (img, t, tmin, tmax) = render(k)?;
            let (mae, p999, _) = errors(&img, &reference);
            let err = (mae, p999);
            log(k, t, &img, err);
            rows.push(row(k, &img, (t, tmin, tmax), err, rgb.as_ref()));
            if k == 0 {
                rgb = Some(img);
            }
        }
        rows.push(row(
            BANDS_REFERENCE,
            &reference,
            (rt, rmin, rmax),
            (0.0, 0.0),
            rgb.as_ref(),
        ));
    }
    let names: Vec<&'static str> = scenes.iter().map(|s| s.0).collect();
    let chosen = choose_bands(&rows, &names, ks);
    Ok(BandsRun {
        rows,
        scenes: names,
        pixels: (a.w * a.h) as usize,
        chosen,
    })
}

/// The bands section of tradeoff.md (from [`BANDS_HEADING`] to the end).
fn bands_markdown(a: &Args, b: &BandsRun) -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "\n{BANDS_HEADING} (dispersion)\n\n{}\n\nGenerated by `cargo run --release -p hall-tools \
         --example tradeoff -- --only bands{}` (and by the full run): {}x{}, {} sample(s) per \
         pixel, median of {} single-threaded run(s) per K, the f32 tracer with \
         `Settings::default()` but for `bands`. Each dispersive scene (`shapes::prism_scene`, \
         `shapes::diamond_scene`) is rendered with K wavelength bands (K = 0: RGB, dispersion \
         off, every material refracts with its n_d) and compared with the same scene at K = \
         {BANDS_REFERENCE} (`spectral::MAX_BANDS`), with MAE and p99.9 as above (linear RGB, \
         p99.9 of each pixel's largest channel difference). Rays are the sum of \
         `Counters::rays()` over the image, splits `Counters::splits` (transmitted branches \
         split into bands). Chart: [bands.png](bands.png), numbers: [bands.csv](bands.csv).\n",
        a.provenance,
        if a.quick { " --quick" } else { "" },
        a.w,
        a.h,
        a.samples.count(),
        a.runs,
    );
    md.push_str("![K against error and cost](bands.png)\n\n");
    let current = hall::settings::DEFAULT_BANDS;
    let ks = b.measured();
    // "1.28e-1 (prism) and 7.02e-2 (diamond)" for one error of one K.
    let per_scene = |k: u32, err: fn(&BandRow) -> f64| -> String {
        let v: Vec<String> = b
            .scenes
            .iter()
            .filter_map(|s| Some(format!("{} ({s})", fmt_e(err(b.row(s, k)?)))))
            .collect();
        v.join(" and ")
    };
    let chosen = b.chosen.map(|c| c.0);
    let _ = write!(
        md,
        "**Default: {}.** ",
        chosen.map_or("none chosen".into(), |k| format!("K = {k}"))
    );
    if b.chosen.is_none_or(|(_, rule)| rule == BandRule::Mae) {
        let largest = ks
            .iter()
            .copied()
            .filter(|&k| k != BANDS_REFERENCE)
            .max()
            .unwrap_or(0);
        let _ = write!(
            md,
            "The p99.9 rule, the smallest K whose p99.9 against K = \
             {BANDS_REFERENCE} is below 1/255 on both scenes, is met by no measured K: at K = \
             {largest} the p99.9 is still {}, and it falls slowly with K. Those pixels are on \
             the colored fringes (a stripe's edge seen through the prism, a facet's edge through \
             the stone): with one sample per pixel, a fringe pixel sees one point of K shifted \
             images of the edge, which is off from the {BANDS_REFERENCE} images' staircase by \
             about one band's share of the edge's brightness, at any resolution, so no K short \
             of {BANDS_REFERENCE} meets it. The default is chosen by MAE instead, with the same \
             bound. ",
            per_scene(largest, |r| r.p999)
        );
    }
    match b.chosen {
        Some((k, rule)) => {
            let (name, err): (&str, fn(&BandRow) -> f64) = match rule {
                BandRule::P999 => ("p99.9", |r| r.p999),
                BandRule::Mae => ("MAE", |r| r.mae),
            };
            let _ = write!(
                md,
                "K = {k} is the smallest K from which on every measured K has {name} below \
                 1/255 on both scenes: MAE {}, p99.9 {}.",
                per_scene(k, |r| r.mae),
                per_scene(k, |r| r.p999)
            );
            if let Some(j) = ks.iter().copied().filter(|&j| j > 0 && j < k).max() {
                let misses: Vec<String> = b
                    .scenes
                    .iter()
                    .filter_map(|s| {
                        let r = b.row(s, j)?;
                        (err(r) >= 1.0 / 255.0).then(|| format!("{} ({s})", fmt_e(err(r))))
                    })
                    .collect();
                let _ = write!(md, " K = {j} misses it: {name} {}.", misses.join(" and "));
            }
            if let Some(j) = ks
                .iter()
                .copied()
                .filter(|&j| j > k && j != BANDS_REFERENCE)
                .min()
            {
                let ratio = |f: fn(&BandRow) -> f64| -> String {
                    let v: Vec<String> = b
                        .scenes
                        .iter()
                        .filter_map(|s| Some(format!("{:.2}×", f(b.row(s, j)?) / f(b.row(s, k)?))))
                        .collect();
                    v.join(" and ")
                };
                let _ = write!(
                    md,
                    " K = {j} would take the MAE to {} of K = {k}'s ({}) for {} the rays.",
                    ratio(|r| r.mae),
                    b.scenes.join(" and "),
                    ratio(|r| r.counters.rays() as f64)
                );
            }
            if k == current {
                let _ = writeln!(md, " `DEFAULT_BANDS` is {current}.\n");
            } else {
                let _ = writeln!(
                    md,
                    " `DEFAULT_BANDS` is {current}, which this measurement does not choose.\n"
                );
            }
        }
        None => {
            let _ = writeln!(
                md,
                "No measured K has MAE below 1/255 on both scenes either; `DEFAULT_BANDS` is \
                 {current}.\n"
            );
        }
    }
    md.push_str(
        "**Cost.** Rays are exact; times are medians on a shared machine (the spread is \
         min..max of the runs).\n\n",
    );
    for s in &b.scenes {
        let Some(rgb) = b.row(s, 0) else { continue };
        let split_ks: Vec<&BandRow> = b.rows.iter().filter(|r| r.scene == *s && r.k > 0).collect();
        let splits: Vec<u64> = split_ks.iter().map(|r| r.counters.splits).collect();
        let same_splits = splits.windows(2).all(|w| w[0] == w[1]);
        let changed: usize = split_ks.iter().map(|r| r.unsplit_changed).sum();
        let most_split = split_ks.iter().map(|r| r.split_pixels).max().unwrap_or(0);
        let _ = write!(
            md,
            "- {s}: {most_split} of {} pixels ({:.1} %) cross a dispersive interface.",
            b.pixels,
            100.0 * most_split as f64 / b.pixels as f64
        );
        if changed == 0 {
            md.push_str(" Every other pixel is, bit for bit, the RGB image's at every K");
        } else {
            let _ = write!(
                md,
                " {changed} pixel renders (over all K) without a split differ from RGB's"
            );
        }
        if same_splits {
            let _ = write!(
                md,
                ", and the splits are the same at every K ≥ 1 ({}): the tree above the \
                 interfaces is RGB's and the extra rays are all below them.",
                splits.first().copied().unwrap_or(0)
            );
        } else {
            md.push_str(", and the number of splits changes with K.");
        }
        for k in chosen.into_iter().chain([BANDS_REFERENCE]) {
            if let Some(r) = b.row(s, k) {
                let _ = write!(
                    md,
                    " K = {k}: {:.2}× the rays and {:.2}× the time of RGB.",
                    r.counters.rays() as f64 / rgb.counters.rays() as f64,
                    r.time / rgb.time
                );
            }
        }
        md.push('\n');
    }
    for s in &b.scenes {
        let Some(rgb) = b.row(s, 0) else { continue };
        let _ = writeln!(
            md,
            "\n### {s} scene\n\n| K | time (s) | spread (s) | time vs RGB | MAE | p99.9 | rays | \
             rays vs RGB | splits |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- |"
        );
        for &k in &ks {
            let Some(r) = b.row(s, k) else { continue };
            let name = match k {
                0 => "0 (RGB)".to_string(),
                k if k == BANDS_REFERENCE => format!("{k} (reference)"),
                k if Some(k) == chosen => format!("**{k}** (chosen)"),
                k => k.to_string(),
            };
            let _ = writeln!(
                md,
                "| {name} | {:.4} | {:.4}..{:.4} | {:.2}× | {} | {} | {} | {:.2}× | {} |",
                r.time,
                r.tmin,
                r.tmax,
                r.time / rgb.time,
                fmt_e(r.mae),
                fmt_e(r.p999),
                r.counters.rays(),
                r.counters.rays() as f64 / rgb.counters.rays() as f64,
                r.counters.splits
            );
        }
    }
    md
}

/// Returns `doc` with its bands section (from [`BANDS_HEADING`] to the next `## ` heading or
/// the end) replaced by `section`, or with `section` appended if it has none.
fn splice_bands(doc: &str, section: &str) -> String {
    let Some(start) = doc.find(&format!("\n{BANDS_HEADING}")) else {
        let mut out = doc.to_string();
        if !out.is_empty() && !out.ends_with('\n') {
            out.push('\n');
        }
        out.push_str(section);
        return out;
    };
    let body = start + 1 + BANDS_HEADING.len();
    let end = doc[body..].find("\n## ").map_or(doc.len(), |e| body + e);
    format!("{}{section}{}", &doc[..start], &doc[end..])
}

/// Writes bands.csv and bands.png.
fn write_bands(a: &Args, b: &BandsRun) -> DrawResult {
    let mut csv = String::from(
        "scene,bands,time_s,time_min_s,time_max_s,mae,p999,rays,splits,nodes,time_vs_rgb,\
         rays_vs_rgb,split_pixels,unsplit_changed\n",
    );
    for r in &b.rows {
        let rgb = b
            .row(r.scene, 0)
            .map_or((r.time, r.counters.rays()), |g| (g.time, g.counters.rays()));
        let _ = writeln!(
            csv,
            "{},{},{:.6},{:.6},{:.6},{:.4e},{:.4e},{},{},{},{:.4},{:.4},{},{}",
            r.scene,
            r.k,
            r.time,
            r.tmin,
            r.tmax,
            r.mae,
            r.p999,
            r.counters.rays(),
            r.counters.splits,
            r.counters.nodes,
            r.time / rgb.0,
            r.counters.rays() as f64 / rgb.1 as f64,
            r.split_pixels,
            r.unsplit_changed
        );
    }
    std::fs::write(a.out.join("bands.csv"), csv)?;
    draw_bands(&a.out.join("bands.png"), b)
}

/// The bands chart: error against K (left) and rays and time against RGB's (right). K is on a
/// log axis, with RGB (K = 0) an octave left of K = 1.
fn draw_bands(path: &Path, b: &BandsRun) -> DrawResult {
    // RGB one octave left of K = 1.
    let u = |k: u32| if k == 0 { 0.5 } else { f64::from(k) };
    let (x0, x1) = (0.38, f64::from(BANDS_REFERENCE) * 1.3);
    let ks = b.measured();
    let keys: Vec<f64> = ks.iter().map(|&k| u(k)).collect();
    let k_label = |x: &f64| {
        if *x < 0.75 {
            "RGB".to_string()
        } else {
            format!("{x:.0}")
        }
    };
    let xr = || (x0..x1).log_scale().with_key_points(keys.clone());
    let colors = [RGBColor(31, 119, 180), RGBColor(214, 39, 40)];
    let (w, h) = (1400u32, 560u32);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE)?;
        let (title, body) = root.split_vertically(40);
        title.draw(&Text::new(
            format!(
                "hall: wavelength bands K at dispersive interfaces, against K = {BANDS_REFERENCE} \
                 (prism and diamond scenes, f32 tracer, default settings)"
            ),
            (12, 12),
            ("sans-serif", 17).into_font(),
        ))?;
        let (left, right) = body.split_horizontally(w / 2);

        // Error against K.
        let errs: Vec<f64> = b
            .rows
            .iter()
            .flat_map(|r| [r.mae, r.p999])
            .filter(|&e| e > 0.0)
            .collect();
        let emin = errs.iter().copied().fold(1.0 / 255.0, f64::min) / 3.0;
        let emax = errs.iter().copied().fold(1.0 / 255.0, f64::max) * 3.0;
        let mut chart = ChartBuilder::on(&left)
            .caption("error against K = 64 (linear RGB)", ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(42)
            .y_label_area_size(62)
            .build_cartesian_2d(xr(), (emin..emax).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("wavelength bands K (RGB: dispersion off)")
            .y_desc("absolute error (MAE; p99.9 over pixels)")
            .x_label_formatter(&k_label)
            .y_label_formatter(&|y| format!("{y:.0e}"))
            .label_style(("sans-serif", 13))
            .draw()?;
        let gray = RGBColor(110, 110, 110);
        chart.draw_series(DashedLineSeries::new(
            [(x0, 1.0 / 255.0), (x1, 1.0 / 255.0)],
            6,
            4,
            gray.stroke_width(1),
        ))?;
        chart.draw_series(std::iter::once(Text::new(
            "1/255",
            (f64::from(BANDS_REFERENCE) / 1.5, 1.0 / 255.0 * 1.25),
            ("sans-serif", 12).into_font(),
        )))?;
        if let Some((k, _)) = b.chosen {
            chart.draw_series(DashedLineSeries::new(
                [(u(k), emin), (u(k), emax)],
                6,
                4,
                gray.stroke_width(1),
            ))?;
            chart.draw_series(std::iter::once(Text::new(
                format!("chosen K = {k}"),
                (u(k) * 1.05, emax / 1.6),
                ("sans-serif", 12).into_font(),
            )))?;
        }
        for (s, &col) in b.scenes.iter().zip(&colors) {
            let rs: Vec<&BandRow> = b
                .rows
                .iter()
                .filter(|r| r.scene == *s && r.k != BANDS_REFERENCE)
                .collect();
            let mae: Vec<(f64, f64)> = rs.iter().map(|r| (u(r.k), r.mae.max(emin))).collect();
            let p999: Vec<(f64, f64)> = rs.iter().map(|r| (u(r.k), r.p999.max(emin))).collect();
            // RGB is not on the K curve: its points stand alone.
            let line = |v: &[(f64, f64)]| -> Vec<(f64, f64)> {
                v.iter().copied().filter(|p| p.0 >= 1.0).collect()
            };
            chart
                .draw_series(LineSeries::new(line(&mae), col.stroke_width(2)))?
                .label(format!("{s}: MAE"))
                .legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(-10, 0), (10, 0)], col.stroke_width(2))
                        + Circle::new((0, 0), 4, col.filled())
                });
            chart.draw_series(mae.iter().map(|&p| Circle::new(p, 4, col.filled())))?;
            chart
                .draw_series(DashedLineSeries::new(
                    line(&p999),
                    5,
                    3,
                    col.stroke_width(2),
                ))?
                .label(format!("{s}: p99.9"))
                .legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(-12, 0), (-6, 0)], col.stroke_width(2))
                        + PathElement::new(vec![(6, 0), (12, 0)], col.stroke_width(2))
                        + TriangleMarker::new((0, 0), 5, col.filled())
                });
            chart.draw_series(
                p999.iter()
                    .map(|&p| TriangleMarker::new(p, 5, col.filled())),
            )?;
        }
        chart.draw_series(std::iter::once(Text::new(
            format!("K = {BANDS_REFERENCE}: the reference"),
            (f64::from(BANDS_REFERENCE) / 3.2, emin * 1.4),
            ("sans-serif", 12).into_font(),
        )))?;
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 12))
            .position(SeriesLabelPosition::UpperRight)
            .draw()?;

        // Cost against RGB.
        let ratios: Vec<(usize, u32, f64, f64)> = b
            .rows
            .iter()
            .filter_map(|r| {
                let g = b.row(r.scene, 0)?;
                let i = b.scenes.iter().position(|s| *s == r.scene)?;
                Some((
                    i,
                    r.k,
                    r.time / g.time,
                    r.counters.rays() as f64 / g.counters.rays() as f64,
                ))
            })
            .collect();
        let rmax = ratios.iter().flat_map(|r| [r.2, r.3]).fold(1.0, f64::max) * 1.3;
        let rmin = ratios.iter().flat_map(|r| [r.2, r.3]).fold(1.0, f64::min) / 1.15;
        let mut chart = ChartBuilder::on(&right)
            .caption("cost against the RGB render (K = 0)", ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(42)
            .y_label_area_size(62)
            .build_cartesian_2d(
                xr(),
                (rmin..rmax)
                    .log_scale()
                    .with_key_points(key_points(rmin, rmax)),
            )?;
        chart
            .configure_mesh()
            .x_desc("wavelength bands K (RGB: dispersion off)")
            .y_desc("rays or time per image, × RGB's")
            .x_label_formatter(&k_label)
            .y_label_formatter(&|y| format!("{y}"))
            .label_style(("sans-serif", 13))
            .draw()?;
        chart.draw_series(LineSeries::new(
            [(x0, 1.0), (x1, 1.0)],
            gray.stroke_width(1),
        ))?;
        for (i, (s, &col)) in b.scenes.iter().zip(&colors).enumerate() {
            let pts = |f: fn(&(usize, u32, f64, f64)) -> f64| -> Vec<(f64, f64)> {
                ratios
                    .iter()
                    .filter(|r| r.0 == i)
                    .map(|r| (u(r.1), f(r)))
                    .collect()
            };
            let rays = pts(|r| r.3);
            let time = pts(|r| r.2);
            chart
                .draw_series(LineSeries::new(rays.clone(), col.stroke_width(2)))?
                .label(format!("{s}: rays (exact)"))
                .legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(-10, 0), (10, 0)], col.stroke_width(2))
                        + Circle::new((0, 0), 4, col.filled())
                });
            chart.draw_series(rays.iter().map(|&p| Circle::new(p, 4, col.filled())))?;
            chart
                .draw_series(DashedLineSeries::new(
                    time.clone(),
                    5,
                    3,
                    col.stroke_width(2),
                ))?
                .label(format!("{s}: time (median, 1 thread)"))
                .legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(-12, 0), (-6, 0)], col.stroke_width(2))
                        + PathElement::new(vec![(6, 0), (12, 0)], col.stroke_width(2))
                        + Rectangle::new([(-4, -4), (4, 4)], col.filled())
                });
            chart.draw_series(time.iter().map(|&(x, y)| {
                Rectangle::new([(x / 1.04, y / 1.025), (x * 1.04, y * 1.025)], col.filled())
            }))?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 12))
            .position(SeriesLabelPosition::UpperLeft)
            .draw()?;
        root.present()?;
    }
    image::save_buffer(path, &buf, w, h, image::ExtendedColorType::Rgb8)?;
    Ok(())
}

/// `--only bands`: measures the bands, writes bands.{csv,png} and replaces the bands section of
/// tradeoff.md (appending it if the file has none), keeping the rest of the file.
fn bands_only(a: &Args) -> DrawResult {
    let start = Instant::now();
    let b = measure_bands(a)?;
    write_bands(a, &b)?;
    let path = a.out.join("tradeoff.md");
    let doc = match std::fs::read_to_string(&path) {
        Ok(d) => d,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => String::new(),
        Err(e) => return Err(e.into()),
    };
    std::fs::write(&path, splice_bands(&doc, &bands_markdown(a, &b)))?;
    eprintln!(
        "chosen bands: {}\nwrote {1}/bands.png, {1}/bands.csv and the bands section of \
         {1}/tradeoff.md in {2:.1}s",
        b.chosen.map_or("none".into(), |c| c.0.to_string()),
        a.out.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

fn main() {
    let a = match parse() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("tradeoff: {e}");
            std::process::exit(2);
        }
    };
    if let Err(e) = run(&a) {
        eprintln!("tradeoff: {e}");
        std::process::exit(1);
    }
}

fn run(a: &Args) -> DrawResult {
    plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular())
        .map_err(|_| "registering the font failed")?;
    std::fs::create_dir_all(&a.out)?;
    if a.only_bands {
        return bands_only(a);
    }
    let start = Instant::now();
    let size = (a.w, a.h);
    let spp = a.samples;
    let scenes: Vec<(&'static str, ListScene, Camera)> = {
        let (d, dc) = shapes::default_scene(1.0);
        let (g, gc) = shapes::glass_scene(1.0);
        let (f, fc) = shapes::diffuse_scene(1.0);
        let (p, pc) = shapes::prism_scene(1.0);
        vec![
            ("default", d, dc),
            ("glass", g, gc),
            ("diffuse", f, fc),
            ("prism", p, pc),
        ]
    };
    let configs = chart_configs(a.quick);
    let models = model_configs();
    let ref_runs = 3.min(a.runs);
    // Per scene: the reference, the fixed configurations, the default's bounded render and
    // the budget targets (the fixed ones and the default's maximum pixel error).
    let total = scenes.len() * (configs.len() + 3 + BUDGET_TARGETS.len()) + models.len();
    let mut done = 0;
    let mut rows = Vec::new();
    let mut model_rows = Vec::new();
    let mut refs = Vec::new();
    let mut ref_rows = Vec::new();
    eprintln!(
        "tradeoff: {}x{} at {} spp, {} runs per configuration, {} renders to time",
        a.w,
        a.h,
        spp.count(),
        a.runs,
        total
    );
    for (name, scene, cam) in &scenes {
        let r = Reference::new(scene, cam);
        let (reference, rt, rmin, rmax) = timed(ref_runs, || render_reference(&r, size, spp));
        done += 1;
        eprintln!(
            "[{done}/{total}] {:6.1}s  {name}: f64 reference {:.3}s ({} rays, {} nodes)",
            start.elapsed().as_secs_f64(),
            rt,
            reference.counters.rays(),
            reference.counters.nodes
        );
        refs.push((*name, rt));
        ref_rows.push((*name, rt, rmin, rmax, reference.counters));
        let mut default_img = None;
        for (i, c) in configs.iter().enumerate() {
            let s = prepare(scene, c);
            if i == 0 {
                // The first configuration after the f64 reference times slow, warm-up run or
                // not (an identical tree at another depth timed faster; docs/performance.md,
                // "Method"): its first timed pass is discarded.
                timed(a.runs, || render_f32(c, &s, cam, size, spp));
            }
            let (img, t, tmin, tmax) = timed(a.runs, || render_f32(c, &s, cam, size, spp));
            let (mae, p999, max_err) = errors(&img, &reference);
            done += 1;
            eprintln!(
                "[{done}/{total}] {:6.1}s  {name}: {:<22} {:.4}s  MAE {}  p99.9 {}  max {}  \
                 nodes {}",
                start.elapsed().as_secs_f64(),
                c.name,
                t,
                fmt_e(mae),
                fmt_e(p999),
                fmt_e(max_err),
                img.counters.nodes
            );
            rows.push(Row {
                scene: name,
                cfg: c.clone(),
                time: t,
                tmin,
                tmax,
                mae,
                p999,
                max_err,
                rays: img.counters.rays(),
                nodes: img.counters.nodes,
                pareto: false,
                budget: None,
            });
            if c.group == "default" {
                default_img = Some(img);
            }
        }
        // The error budget: the default configuration rendered with its bound, then each
        // target, the last at the default's measured maximum pixel error.
        let default_max = rows
            .iter()
            .find(|r| r.scene == *name && r.cfg.group == "default")
            .map_or(0.0, |r| r.max_err);
        for (c, at_max) in budget_configs(default_max) {
            let s = prepare(scene, &c);
            let (img, t, tmin, tmax) = timed(a.runs, || render_bounded(&c, &s, cam, size, spp));
            let (mae, p999, max_err) = errors(&img, &reference);
            let target = c.settings.error_budget;
            let b = BudgetStats::new(target, at_max, &img);
            done += 1;
            eprintln!(
                "[{done}/{total}] {:6.1}s  {name}: {:<22} {:.4}s  MAE {}  max {}  bound mean {} \
                 max {}  over budget {}  rays {}",
                start.elapsed().as_secs_f64(),
                c.name,
                t,
                fmt_e(mae),
                fmt_e(max_err),
                fmt_e(b.bound_mean),
                fmt_e(b.bound_max),
                b.over_budget,
                img.counters.rays()
            );
            rows.push(Row {
                scene: name,
                cfg: c,
                time: t,
                tmin,
                tmax,
                mae,
                p999,
                max_err,
                rays: img.counters.rays(),
                nodes: img.counters.nodes,
                pareto: false,
                budget: Some(b),
            });
        }
        if *name == "default" {
            let base = default_img.expect("the default configuration runs");
            for c in &models {
                let s = prepare(scene, c);
                let (img, t, tmin, tmax) = timed(a.runs, || render_f32(c, &s, cam, size, spp));
                let (mae, p999, max_err) = errors(&img, &base);
                done += 1;
                eprintln!(
                    "[{done}/{total}] {:6.1}s  {name}: model {:<22} {:.4}s  change MAE {}  p99.9 {}",
                    start.elapsed().as_secs_f64(),
                    c.name,
                    t,
                    fmt_e(mae),
                    fmt_e(p999)
                );
                model_rows.push(Row {
                    scene: name,
                    cfg: c.clone(),
                    time: t,
                    tmin,
                    tmax,
                    mae,
                    p999,
                    max_err,
                    rays: img.counters.rays(),
                    nodes: img.counters.nodes,
                    pareto: false,
                    budget: None,
                });
            }
        }
    }
    let glass_edges = if a.quick {
        None
    } else {
        Some(glass_outliers(&configs, size, spp))
    };
    for (name, _, _) in &scenes {
        let idx: Vec<usize> = (0..rows.len())
            .filter(|&i| rows[i].scene == *name)
            .collect();
        let mut sub: Vec<Row> = idx.iter().rev().map(|&i| rows.remove(i)).collect();
        sub.reverse();
        mark_pareto(&mut sub);
        rows.extend(sub);
    }

    // Threads: the default configuration on the default scene, 1 against 2 threads.
    let (dscene, dcam) = (&scenes[0].1, &scenes[0].2);
    let tracer = Tracer::new(Settings::default())?;
    let mut thread_times = Vec::new();
    for n in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(n).build()?;
        let runs = a.runs.max(3);
        let (_, t, tmin, tmax) = timed(runs, || {
            pool.install(|| render_with(&tracer, dscene, dcam, size, spp, true))
        });
        eprintln!("threads: {n}: {t:.4}s ({tmin:.4}..{tmax:.4})");
        thread_times.push((n, t, tmin, tmax));
    }

    // CSV.
    // The budget columns (error_budget .. below_front) are empty on the fixed rows; a
    // configuration name with a comma is quoted.
    let mut csv = String::from(
        "scene,config,group,time_s,time_min_s,time_max_s,mae,p999,max_err,rays,nodes,pareto,\
         error_budget,bound_mean,bound_max,over_budget,below_front,below_front_rays\n",
    );
    for (name, rt, rmin, rmax, c) in &ref_rows {
        let _ = writeln!(
            csv,
            "{name},f64 reference,reference,{rt:.6},{rmin:.6},{rmax:.6},0,0,0,{},{},,,,,,,",
            c.rays(),
            c.nodes
        );
    }
    for r in rows.iter().chain(&model_rows) {
        let budget = r.budget.as_ref().map_or(",,,,,".to_string(), |b| {
            format!(
                "{:e},{:.4e},{:.4e},{},{},{}",
                b.target,
                b.bound_mean,
                b.bound_max,
                b.over_budget,
                b.below_front,
                b.below_front_rays
            )
        });
        let _ = writeln!(
            csv,
            "{},{},{},{:.6},{:.6},{:.6},{:.4e},{:.4e},{:.4e},{},{},{},{budget}",
            r.scene,
            csv_field(&r.cfg.name),
            r.cfg.group,
            r.time,
            r.tmin,
            r.tmax,
            r.mae,
            r.p999,
            r.max_err,
            r.rays,
            r.nodes,
            if r.cfg.group == "model" || r.budget.is_some() {
                String::new()
            } else {
                r.pareto.to_string()
            }
        );
    }
    std::fs::write(a.out.join("tradeoff.csv"), csv)?;

    // Markdown.
    let mut md = String::new();
    let end_load = load_average().map_or(String::new(), |l| {
        format!(" Load average {l} after the chart's renders.")
    });
    let _ = writeln!(
        md,
        "# Speed against accuracy\n\n{}{end_load}\n\nGenerated by `cargo run --release -p hall-tools \
         --example tradeoff{}` \
         ({}x{}, {} sample(s) per pixel, median of {} single-threaded run(s) per configuration, \
         {} thread(s) available). Error is against the f64 reference renderer \
         (`hall::reference::render`: depth 16, ε = 0, exact Fresnel) at the same sample \
         positions, in linear RGB. ★ marks the Pareto front (by time and MAE).\n",
        a.provenance,
        if a.quick { " -- --quick" } else { "" },
        a.w,
        a.h,
        spp.count(),
        a.runs,
        rayon::current_num_threads()
    );
    let names: Vec<&'static str> = scenes.iter().map(|s| s.0).collect();
    let summary = summarize(&rows, &ref_rows, &thread_times, &names);
    md.push_str(&summary);
    for (name, _, _) in &scenes {
        let _ = writeln!(
            md,
            "\n## {name} scene\n\n| configuration | time (s) | spread (s) | vs default | MAE | p99.9 | max | rays | nodes | front |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
        );
        let def = rows
            .iter()
            .find(|r| r.scene == *name && r.cfg.group == "default")
            .map_or(1.0, |r| r.time);
        if let Some((_, rt, rmin, rmax, c)) = ref_rows.iter().find(|r| r.0 == *name) {
            let _ = writeln!(
                md,
                "| f64 reference | {rt:.4} | {rmin:.4}..{rmax:.4} | {:.2}× | 0 | 0 | 0 | {} | {} | |",
                rt / def,
                c.rays(),
                c.nodes
            );
        }
        for r in rows
            .iter()
            .filter(|r| r.scene == *name && r.budget.is_none())
        {
            let _ = writeln!(
                md,
                "| {} | {:.4} | {:.4}..{:.4} | {:.2}× | {} | {} | {} | {} | {} | {} |",
                r.cfg.name,
                r.time,
                r.tmin,
                r.tmax,
                r.time / def,
                fmt_e(r.mae),
                fmt_e(r.p999),
                fmt_e(r.max_err),
                r.rays,
                r.nodes,
                if r.pareto { "★" } else { "" }
            );
        }
    }
    if let Some(g) = &glass_edges {
        md.push_str(&g.markdown());
    }
    md.push_str(&budget_markdown(&rows, &names));
    let def = rows
        .iter()
        .find(|r| r.scene == "default" && r.cfg.group == "default")
        .map_or(1.0, |r| r.time);
    md.push_str(
        "\n## Model choices (default scene)\n\nThese change the model rather than approximate \
         it, so they are not on the chart: how much the image changes against the default f32 \
         render, and what it costs.\n\n| choice | time (s) | vs default | change MAE | change p99.9 | rays | nodes |\n| --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for r in &model_rows {
        let _ = writeln!(
            md,
            "| {} | {:.4} | {:.2}× | {} | {} | {} | {} |",
            r.cfg.name,
            r.time,
            r.time / def,
            fmt_e(r.mae),
            fmt_e(r.p999),
            r.rays,
            r.nodes
        );
    }
    eprintln!("acne chart ...");
    acne(a, &a.out.join("acne.png"), &mut md)?;
    eprintln!("bands ...");
    let bands = measure_bands(a)?;
    md.push_str(&bands_markdown(a, &bands));
    write_bands(a, &bands)?;
    std::fs::write(a.out.join("tradeoff.md"), &md)?;
    draw_chart(&a.out.join("tradeoff.png"), &rows, &refs, &names)?;
    eprintln!("{summary}");
    eprintln!(
        "wrote {0}/tradeoff.png, {0}/tradeoff.csv, {0}/tradeoff.md, {0}/acne.png, \
         {0}/bands.png, {0}/bands.csv in {1:.1}s",
        a.out.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// `s` as a CSV field: quoted (with its quotes doubled) when it has a comma or a quote.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The figures of the issue, from this run.
fn summarize(
    rows: &[Row],
    refs: &[(&'static str, f64, f64, f64, Counters)],
    threads: &[(usize, f64, f64, f64)],
    scenes: &[&'static str],
) -> String {
    let mut s = String::from("## Figures\n\n");
    let find =
        |scene: &str, name: &str| rows.iter().find(|r| r.scene == scene && r.cfg.name == name);
    if let (Some(d), Some(r)) = (
        find("default", "default"),
        refs.iter().find(|r| r.0 == "default"),
    ) {
        let _ = writeln!(
            s,
            "- Default f32 configuration on the default scene: MAE {}, \
             p99.9 {}; {:.4}s against the f64 reference's {:.4}s ({:.1}× faster).",
            fmt_e(d.mae),
            fmt_e(d.p999),
            d.time,
            r.1,
            r.1 / d.time
        );
    }
    if let Some(d12) = find("glass", "depth=12,eps=0") {
        let eps: Vec<&Row> = rows
            .iter()
            .filter(|r| r.scene == "glass" && r.cfg.group == "epsilon")
            .collect();
        let _ = writeln!(
            s,
            "- Glass scene, fixed depth 12 (ε = 0): MAE {}, {} nodes.",
            fmt_e(d12.mae),
            d12.nodes
        );
        // The largest ε whose error is no worse than 1.1× the fixed depth-12 error.
        let best = eps
            .iter()
            .filter(|r| r.mae <= d12.mae * 1.1)
            .min_by_key(|r| r.nodes);
        match best {
            Some(b) => {
                let _ = writeln!(
                    s,
                    "  ε termination matching it: {} with MAE {} and {} nodes, {:.2}× fewer.",
                    b.cfg.name,
                    fmt_e(b.mae),
                    b.nodes,
                    d12.nodes as f64 / b.nodes as f64,
                );
            }
            None => {
                let _ = writeln!(s, "  no ε configuration matched its error.");
            }
        }
        for r in eps {
            let _ = writeln!(
                s,
                "  - {}: MAE {}, {} nodes ({:.2}× fewer than depth 12)",
                r.cfg.name,
                fmt_e(r.mae),
                r.nodes,
                d12.nodes as f64 / r.nodes as f64
            );
        }
    }
    for &scene in scenes {
        // The default light ε (2⁻²⁴) against a shadow ray for every light.
        if let (Some(d), Some(z)) = (find(scene, "default"), find(scene, "light-eps=0")) {
            let _ = writeln!(
                s,
                "- {scene} scene, the default light ε (2⁻²⁴) against a shadow ray for every \
                 light (`light-eps=0`): {} rays instead of {} ({:+.1} %), {:.4}s instead of \
                 {:.4}s ({:.2}× the time), MAE {} and {}, p99.9 {} and {}.",
                d.rays,
                z.rays,
                (d.rays as f64 / z.rays as f64 - 1.0) * 100.0,
                d.time,
                z.time,
                d.time / z.time,
                fmt_e(d.mae),
                fmt_e(z.mae),
                fmt_e(d.p999),
                fmt_e(z.p999),
            );
        }
    }
    if let [one, two] = threads {
        let _ = writeln!(
            s,
            "- Default render, 2 threads against 1: {:.2}× (1 thread {:.4}s [{:.4}..{:.4}], \
             2 threads {:.4}s [{:.4}..{:.4}]).",
            one.1 / two.1,
            one.1,
            one.2,
            one.3,
            two.1,
            two.2,
            two.3,
        );
    }
    for &scene in scenes {
        let presets: Vec<&Row> = rows
            .iter()
            .filter(|r| r.scene == scene && r.cfg.group == "preset")
            .collect();
        let exact = presets.iter().find(|r| r.cfg.name == "preset:exact");
        let fastest = presets
            .iter()
            .filter(|r| r.p999 < 1.0 / 255.0)
            .min_by(|a, b| a.time.total_cmp(&b.time));
        if let (Some(e), Some(f)) = (exact, fastest)
            && f.cfg.name == e.cfg.name
        {
            let _ = writeln!(
                s,
                "- {scene} scene: the only preset with p99.9 < 1/255 is preset:exact (p99.9 {}, \
                 {:.4}s).",
                fmt_e(e.p999),
                e.time
            );
        } else if let (Some(e), Some(f)) = (exact, fastest) {
            let _ = writeln!(
                s,
                "- {scene} scene: the fastest preset with p99.9 < 1/255 is {} (p99.9 {}, {:.4}s), \
                 {:.2}× faster than preset:exact ({:.4}s).",
                f.cfg.name,
                fmt_e(f.p999),
                f.time,
                e.time / f.time,
                e.time
            );
        } else {
            let _ = writeln!(s, "- {scene} scene: no preset has p99.9 < 1/255.");
        }
    }
    for &scene in scenes {
        let (Some(d), Some(b)) = (
            find(scene, "default"),
            rows.iter()
                .find(|r| r.scene == scene && r.budget.as_ref().is_some_and(|b| b.at_default_max)),
        ) else {
            continue;
        };
        let Some(bs) = &b.budget else { continue };
        let series: Vec<&Row> = rows
            .iter()
            .filter(|r| r.scene == scene && r.cfg.group == "budget")
            .collect();
        let off: Vec<String> = series
            .iter()
            .filter_map(|r| {
                let b = r.budget.as_ref()?;
                (!b.below_front).then(|| fmt_target(b.target))
            })
            .collect();
        let off_rays = series
            .iter()
            .filter(|r| r.budget.as_ref().is_some_and(|b| !b.below_front_rays))
            .count();
        let verdict = if off.is_empty() {
            format!(
                "the budget series lies on or below the fixed front at all {} targets",
                series.len()
            )
        } else {
            format!(
                "the budget series is not on or below the fixed front: {} of {} targets are \
                 dominated by a fixed configuration ({})",
                off.len(),
                series.len(),
                off.join(", ")
            )
        };
        // Where preset:exact (no truncation to speak of) has about the same largest error, that
        // error is f32 against f64 on an edge, not truncation, and the target is loose.
        let edge = find(scene, "preset:exact")
            .filter(|e| e.max_err >= 0.5 * d.max_err)
            .map_or(String::new(), |e| {
                format!(
                    "; preset:exact's is {}, so this error is f32 against f64 (rounding, or \
                     an edge the two rays see on different sides), not truncation",
                    fmt_e(e.max_err)
                )
            });
        let _ = writeln!(
            s,
            "- {scene} scene, error budget at the default configuration's max pixel error \
             ({}{edge}): {} rays against the default's {} ({:+.1} % rays), {:.4}s against {:.4}s \
             ({:.2}× the time); MAE {} against {}, max pixel error {} against {}; certified \
             bound mean {}, max {}, {} primary rays over budget; {}; by rays in place of time \
             (exact counts), {} of {} are dominated; at this target it is {}.",
            fmt_target(bs.target),
            b.rays,
            d.rays,
            (b.rays as f64 / d.rays as f64 - 1.0) * 100.0,
            b.time,
            d.time,
            b.time / d.time,
            fmt_e(b.mae),
            fmt_e(d.mae),
            fmt_e(b.max_err),
            fmt_e(d.max_err),
            fmt_e(bs.bound_mean),
            fmt_e(bs.bound_max),
            bs.over_budget,
            verdict,
            off_rays,
            series.len(),
            if bs.below_front {
                "on or below the front".to_string()
            } else {
                format!(
                    "dominated{}",
                    dominator(b, rows, |r| r.time)
                        .map_or(String::new(), |f| format!(" (by {})", f.cfg.name))
                )
            }
        );
    }
    s
}

/// The cheapest fixed configuration of `r`'s scene that dominates `r` by `cost` (time or
/// rays) and MAE (at least as cheap and at least as accurate, strictly better in one), if any.
fn dominator<'a>(r: &Row, rows: &'a [Row], cost: fn(&Row) -> f64) -> Option<&'a Row> {
    rows.iter()
        .filter(|f| f.scene == r.scene && f.budget.is_none() && f.cfg.group != "model")
        .filter(|f| dominated((cost(r), r.mae), &[(cost(f), f.mae)]))
        .min_by(|a, b| cost(a).total_cmp(&cost(b)))
}

/// The error budget section of tradeoff.md: per scene, the default configuration rendered
/// with its bound and the budget targets.
fn budget_markdown(rows: &[Row], scenes: &[&'static str]) -> String {
    let mut md = String::from(
        "\n## Error budget\n\n`Settings::error_budget` = the target (per primary ray, linear \
         RGB, every channel), all else the default configuration, rendered with \
         `hall::render::render_pixel_bounded_into` and the tracer's `radiance_bound` for the \
         scene (single-threaded, timed as above; the time includes the radiance bound and the \
         bound's bookkeeping, which the fixed renders do not do). The targets are 1e-4 to 1e-1 \
         and the scene's default-configuration maximum pixel error (marked \"default's \
         max\"); the first row is the default configuration through the same bounded path, \
         no budget. Mean and max bound are over the pixels of `BoundedColor::bound` (the \
         certified truncation bound: every channel is within it of the deep, uncut tree, f32 \
         rounding aside; docs/stability.md, \"Truncation bound and error budget\"); over \
         budget counts the primary rays the hard limits (depth, ray budget) put over their \
         target (`Counters::over_budget`). *On or below the front*: no fixed configuration \
         of the scene (the tables above) is at least as fast and at least as accurate by \
         MAE and strictly better in one; otherwise the fastest that is, is named. *By rays*: \
         the same with the rays cast in place of the time, exact counts that the load on a \
         shared machine does not move (but that leave out what a ray costs and the bound's \
         bookkeeping). MAE and \
         max error are against the f64 reference, as above; the bound is against the deep \
         f32 tree, so the measured error can exceed it by the f32 rounding allowance.\n",
    );
    for &scene in scenes {
        let Some(def) = rows
            .iter()
            .find(|r| r.scene == scene && r.cfg.group == "default")
        else {
            continue;
        };
        let _ = writeln!(
            md,
            "\n### {scene} scene\n\n| target | time (s) | spread (s) | time vs default | rays | \
             rays vs default | nodes | MAE | max error | mean bound | max bound | over budget | \
             on or below the fixed front | by rays |\n| --- | --- | --- | --- | --- | --- | --- | \
             --- | --- | --- | --- | --- | --- | --- |"
        );
        for r in rows.iter().filter(|r| r.scene == scene) {
            let Some(b) = &r.budget else { continue };
            let target = if b.target == 0.0 {
                "none (default, bounded)".to_string()
            } else if b.at_default_max {
                format!("{} (default's max)", fmt_target(b.target))
            } else {
                fmt_target(b.target)
            };
            let verdict = |below: bool, cost: fn(&Row) -> f64| {
                if below {
                    "yes".to_string()
                } else {
                    format!(
                        "no{}",
                        dominator(r, rows, cost)
                            .map_or(String::new(), |f| format!(" ({})", f.cfg.name))
                    )
                }
            };
            let front = verdict(b.below_front, |r| r.time);
            let by_rays = verdict(b.below_front_rays, |r| r.rays as f64);
            let _ = writeln!(
                md,
                "| {target} | {:.4} | {:.4}..{:.4} | {:.2}× | {} | {:+.1} % | {} | {} | {} | {} \
                 | {} | {} | {front} | {by_rays} |",
                r.time,
                r.tmin,
                r.tmax,
                r.time / def.time,
                r.rays,
                (r.rays as f64 / def.rays as f64 - 1.0) * 100.0,
                r.nodes,
                fmt_e(r.mae),
                fmt_e(r.max_err),
                fmt_e(b.bound_mean),
                fmt_e(b.bound_max),
                b.over_budget,
            );
        }
    }
    md
}
