//! Each term of the equation, and local shading with 1, 4 and 16 lights for each power method.
//!
//! `cargo bench -p hall-tools --bench shading` (the benches belong to the `tools` package);
//! `cargo test -p hall-tools --benches` runs each once as a smoke test.

use criterion::{Criterion, criterion_group, criterion_main};
use hall::light::LightSample;
use hall::shading::{self, ShadingGeometry};
use hall::{Material, PowerMethod, Rgb, Vec3, refract};
use std::hint::black_box;
use std::time::Duration;

fn config() -> Criterion {
    Criterion::default()
        .sample_size(30)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1))
}

/// A material with every term: glass with a diffuse part.
fn material() -> Material {
    Material {
        kdr: 0.3,
        fdr: Rgb::new(0.2, 0.4, 0.6),
        ..Material::glass()
    }
}

fn geometry() -> ShadingGeometry {
    ShadingGeometry {
        n: Vec3::Z,
        v: Vec3::new(0.0, 0.6, 0.8),
        eta_v: 1.0,
        eta_t: 1.52,
    }
}

/// `k` lights spread over both hemispheres: half in front (near the mirror direction), half
/// behind (near the refracted view ray), so that both reflection and transmission terms work.
fn lights(k: usize) -> Vec<LightSample> {
    let g = geometry();
    let t = refract(g.v, g.n, g.eta_v, g.eta_t).unwrap();
    (0..k)
        .map(|i| {
            let a = i as f32 * 0.37;
            let base = if i % 2 == 0 {
                Vec3::new(0.0, -0.6, 0.8)
            } else {
                t
            };
            LightSample {
                l: (base + 0.05 * Vec3::new(a.cos(), a.sin(), 0.0)).normalize(),
                distance: 5.0,
                intensity: Rgb::new(0.8, 0.7, 0.6),
            }
        })
        .collect()
}

fn terms(c: &mut Criterion) {
    let m = material();
    let g = geometry();
    let ls = lights(2);
    let mut gr = c.benchmark_group("terms");
    gr.bench_function("specular_reflection_from_lights", |b| {
        b.iter(|| shading::specular_reflection_from_lights(black_box(&m), black_box(&g), &ls[..1]))
    });
    gr.bench_function("specular_transmission_from_lights", |b| {
        b.iter(|| {
            shading::specular_transmission_from_lights(black_box(&m), black_box(&g), &ls[1..])
        })
    });
    gr.bench_function("diffuse_reflection_from_lights", |b| {
        b.iter(|| shading::diffuse_reflection_from_lights(black_box(&m), black_box(&g), &ls[..1]))
    });
    gr.bench_function("specular_reflection_from_surfaces", |b| {
        b.iter(|| {
            shading::specular_reflection_from_surfaces(
                black_box(&m),
                black_box(&g),
                Rgb::WHITE,
                1.5,
            )
        })
    });
    gr.bench_function("specular_transmission_from_surfaces", |b| {
        b.iter(|| {
            shading::specular_transmission_from_surfaces(
                black_box(&m),
                black_box(&g),
                Rgb::WHITE,
                1.5,
            )
        })
    });
    gr.bench_function("ambient", |b| {
        b.iter(|| shading::ambient(black_box(&m), black_box(Rgb::splat(0.1))))
    });
    gr.finish();
}

fn local(c: &mut Criterion) {
    let m = material();
    let g = geometry();
    let mut gr = c.benchmark_group("shade_local");
    for k in [1usize, 4, 16] {
        let ls = lights(k);
        for (name, p) in [
            ("powf", PowerMethod::Powf),
            ("integer", PowerMethod::Integer),
            ("schlick", PowerMethod::Schlick),
        ] {
            gr.bench_function(format!("{k}_lights/{name}"), |b| {
                b.iter(|| {
                    shading::shade_local_with(
                        black_box(&m),
                        black_box(&g),
                        black_box(&ls),
                        &[],
                        Rgb::splat(0.1),
                        p,
                    )
                })
            });
        }
    }
    gr.finish();
}

criterion_group! {
    name = benches;
    config = config();
    targets = terms, local
}
criterion_main!(benches);
