//! The vector helpers, each Fresnel, each attenuation and each specular-power method.
//!
//! `cargo bench -p hall-tools --bench helpers` (the benches belong to the `tools` package);
//! `cargo test -p hall-tools --benches` runs each once as a smoke test.

use criterion::{Criterion, criterion_group, criterion_main};
use hall::fresnel::{
    fresnel_conductor, fresnel_dielectric, fresnel_schlick, fresnel_schlick_dielectric,
};
use hall::shading::{specular_power, specular_power_integer, specular_power_schlick};
use hall::{
    Attenuation, Fresnel, Rgb, Vec3, half_vector, reflect, refract, transmission_half_vector,
};
use std::hint::black_box;
use std::time::Duration;

fn config() -> Criterion {
    Criterion::default()
        .sample_size(30)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1))
}

fn helpers(c: &mut Criterion) {
    let n = Vec3::Z;
    let v = Vec3::new(0.3, -0.2, 0.9).normalize();
    let l = Vec3::new(-0.4, 0.5, 0.7).normalize();
    let lt = refract(v, n, 1.0, 1.52).unwrap();
    let mut g = c.benchmark_group("helpers");
    g.bench_function("half_vector", |b| {
        b.iter(|| half_vector(black_box(v), black_box(l)))
    });
    g.bench_function("reflect", |b| {
        b.iter(|| reflect(black_box(v), black_box(n)))
    });
    g.bench_function("refract", |b| {
        b.iter(|| refract(black_box(v), black_box(n), black_box(1.0), black_box(1.52)))
    });
    g.bench_function("transmission_half_vector", |b| {
        b.iter(|| {
            transmission_half_vector(black_box(v), black_box(lt), black_box(1.0), black_box(1.52))
        })
    });
    g.finish();
}

fn fresnel(c: &mut Criterion) {
    let cos = 0.63f32;
    let mut g = c.benchmark_group("fresnel");
    g.bench_function("constant", |b| {
        let f = Fresnel::Constant(Rgb::splat(0.9));
        b.iter(|| black_box(f).reflectance(black_box(cos), 1.0, 1.52))
    });
    g.bench_function("schlick_f0", |b| {
        b.iter(|| fresnel_schlick(black_box(cos), black_box(0.04)))
    });
    g.bench_function("schlick_dielectric", |b| {
        b.iter(|| fresnel_schlick_dielectric(black_box(cos), black_box(1.0), black_box(1.52)))
    });
    g.bench_function("dielectric", |b| {
        b.iter(|| fresnel_dielectric(black_box(cos), black_box(1.0), black_box(1.52)))
    });
    g.bench_function("conductor", |b| {
        b.iter(|| {
            fresnel_conductor(
                black_box(cos),
                black_box(1.0),
                black_box(0.18),
                black_box(3.42),
            )
        })
    });
    g.bench_function("conductor_rgb", |b| {
        let f = hall::Material::gold().fsr;
        b.iter(|| black_box(f).reflectance(black_box(cos), 1.0, 1.0))
    });
    g.finish();
}

fn attenuation(c: &mut Criterion) {
    let mut g = c.benchmark_group("attenuation");
    for (name, a) in [
        ("none", Attenuation::None),
        (
            "exponential",
            Attenuation::Exponential(Rgb::new(0.62, 0.9, 0.8)),
        ),
        ("glassner", Attenuation::Glassner(Rgb::new(0.6, 0.1, 0.25))),
    ] {
        g.bench_function(name, |b| b.iter(|| black_box(a).eval(black_box(1.7))));
    }
    g.finish();
}

fn power(c: &mut Criterion) {
    let mut g = c.benchmark_group("specular_power");
    for n in [80.0f32, 300.0, 12.5] {
        g.bench_function(format!("powf/n={n}"), |b| {
            b.iter(|| specular_power(black_box(0.97), black_box(n)))
        });
        g.bench_function(format!("integer/n={n}"), |b| {
            b.iter(|| specular_power_integer(black_box(0.97), black_box(n)))
        });
        g.bench_function(format!("schlick/n={n}"), |b| {
            b.iter(|| specular_power_schlick(black_box(0.97), black_box(n)))
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = config();
    targets = helpers, fresnel, attenuation, power
}
criterion_main!(benches);
