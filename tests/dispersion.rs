//! Spectral dispersion: the index models against published values and their conventions
//! (absolute, or relative to air), the band weights, the split in the tree against closed-form
//! prism optics (in air against a glass catalog's own formula), and the promise that a scene
//! without a dispersive material traces the same whatever the number of bands.

use hall::record::{Outcome, RayTree};
use hall::render::{Samples, render_pixel};
use hall::shapes::{default_scene, glass_scene};
use hall::spectral::{C_LINE_NM, D_LINE_NM, F_LINE_NM, MAX_BANDS, air_index};
use hall::{
    Attenuation, Bands, Dispersion, Hit, IndexConvention, Lights, Material, Materials, Medium, Ray,
    RayKind, Rgb, Scene, Settings, Tracer, Vec3,
};

// ---------------------------------------------------------------------------------------------
// The index models

fn n(d: Dispersion, nm: f32) -> f64 {
    f64::from(d.index(nm).unwrap())
}

fn n_air(d: Dispersion, nm: f32) -> f64 {
    f64::from(d.index_in_air(nm).unwrap())
}

#[test]
fn named_glasses_match_published_indices() {
    // N-BK7: Schott's n_d and Abbe number, which are relative to air, as its coefficients are.
    assert_eq!(
        Dispersion::N_BK7.convention(),
        Some(IndexConvention::RelativeToAir)
    );
    assert!((n_air(Dispersion::N_BK7, D_LINE_NM) - 1.5168).abs() < 1e-5);
    let abbe = f64::from(Dispersion::N_BK7.abbe_number().unwrap());
    assert!((abbe - 64.17).abs() < 0.005, "Abbe number {abbe}");
    // ... and its datasheet's n_F and n_C.
    assert!((n_air(Dispersion::N_BK7, F_LINE_NM) - 1.52238).abs() < 1e-5);
    assert!((n_air(Dispersion::N_BK7, C_LINE_NM) - 1.51432).abs() < 1e-5);
    // The absolute n_d, what a material carries as its RGB index: 1.5168 times dry air's
    // 1.000 272 4 at 20 °C.
    assert!((n(Dispersion::N_BK7, D_LINE_NM) - 1.517_213).abs() < 1e-6);
    assert_eq!(Dispersion::N_BK7.n_d(), Dispersion::N_BK7.index(D_LINE_NM));
    // N-BK7 against pbrt-v4's independent table of it (src/pbrt/util/spectrum.cpp,
    // GlassBK7_eta: Schott's formula, relative to air), at three of its wavelengths.
    for (nm, published) in [
        (476.0, 1.523_133_173_849_9),
        (586.0, 1.516_865_556_749),
        (652.0, 1.514_456_660_497_5),
    ] {
        assert!(
            (n_air(Dispersion::N_BK7, nm) - published).abs() < 2e-6,
            "{nm} nm"
        );
    }
    // Fused silica (Malitson 1965, relative to air): n_d, n_F, n_C.
    for (nm, published) in [
        (D_LINE_NM, 1.45846),
        (F_LINE_NM, 1.46313),
        (C_LINE_NM, 1.45637),
    ] {
        let got = n_air(Dispersion::FUSED_SILICA, nm);
        assert!(
            (got - published).abs() < 1e-5,
            "fused silica at {nm}: {got}"
        );
    }
    // Diamond (Peter's formula, taken as relative to air).
    assert!((n_air(Dispersion::DIAMOND, D_LINE_NM) - 2.41749).abs() < 1e-5);
    // Water at 20 °C, absolute (refractiveindex.info's page of Daimon & Masumura: n = 1.3334
    // and dn/dλ = −0.0313 µm⁻¹ at 0.5876 µm); in air 1.3330, as handbooks quote water.
    assert_eq!(
        Dispersion::WATER.convention(),
        Some(IndexConvention::Absolute)
    );
    let w = n(Dispersion::WATER, 587.6);
    assert!((w - 1.3334).abs() < 1e-4, "water {w}");
    assert!((n_air(Dispersion::WATER, 589.3) - 1.3330).abs() < 1e-4);
    let slope = (n(Dispersion::WATER, 592.6) - n(Dispersion::WATER, 582.6)) / 0.01;
    assert!((slope + 0.0313).abs() < 5e-4, "water dn/dλ {slope}");
    // Sapphire, ordinary ray: a supplier's measured table (valleydesign.com, n_o, in air), to
    // the half unit of its last digit (plus 1e-5).
    for (nm, published, half_unit) in [
        (488.0, 1.7753, 5e-5),
        (590.0, 1.76804, 5e-6),
        (633.0, 1.7659, 5e-5),
        (780.0, 1.76068, 5e-6),
    ] {
        let got = n_air(Dispersion::SAPPHIRE, nm);
        assert!(
            (got - published).abs() < half_unit + 1e-5,
            "sapphire at {nm}: {got}"
        );
    }
}

#[test]
fn every_index_is_absolute_and_in_air_divides_by_air() {
    // For every named glass and its convention: index = index_in_air × air's index, each
    // rounded once to f32; air's index itself at 20 °C and 101 325 Pa against NIST's table
    // (at 633 nm, dry, 20 °C, 101.325 kPa: Ciddor 1.000271800, modified Edlén 1.000271799).
    assert!((f64::from(air_index(633.0)) - 1.000_271_800).abs() < 1e-7);
    assert_eq!(air_index(D_LINE_NM), hall::ior::AIR);
    assert_eq!(hall::Medium::AIR.ior, hall::ior::AIR);
    for d in [
        Dispersion::N_BK7,
        Dispersion::FUSED_SILICA,
        Dispersion::DIAMOND,
        Dispersion::WATER,
        Dispersion::SAPPHIRE,
    ] {
        for nm in [380.0f32, F_LINE_NM, D_LINE_NM, C_LINE_NM, 780.0] {
            let (abs, rel) = (n(d, nm), n_air(d, nm));
            let air = f64::from(air_index(nm));
            assert!((abs - rel * air).abs() < 3e-7, "{d:?} at {nm}: {abs} {rel}");
        }
    }
    // The RGB table holds the named glasses' absolute n_d, so a preset refracts alike with and
    // without its dispersion.
    for (d, rgb) in [
        (Dispersion::WATER, hall::ior::WATER),
        (Dispersion::SAPPHIRE, hall::ior::SAPPHIRE),
        (Dispersion::DIAMOND, hall::ior::DIAMOND),
    ] {
        assert!((n(d, D_LINE_NM) - f64::from(rgb)).abs() < 1e-5, "{d:?}");
    }
    assert_eq!(Material::diamond().ior, hall::ior::DIAMOND);
    assert!(
        (Material::diamond().with_dispersion(Dispersion::DIAMOND).ior - hall::ior::DIAMOND).abs()
            < 1e-5
    );
    // Crown glass: 1.52 in air, to the table's four decimals.
    assert!((f64::from(hall::ior::GLASS) / f64::from(hall::ior::AIR) - 1.52).abs() < 5e-5);
}

#[test]
fn the_index_falls_with_wavelength_for_every_named_glass() {
    for d in [
        Dispersion::N_BK7,
        Dispersion::FUSED_SILICA,
        Dispersion::DIAMOND,
        Dispersion::WATER,
        Dispersion::SAPPHIRE,
    ] {
        assert_eq!(d.validate(), Ok(()));
        let mut last = f64::INFINITY;
        for nm in (380..=780).step_by(5) {
            let here = n(d, nm as f32);
            assert!(here < last, "{d:?} at {nm}");
            last = here;
        }
        // What a dispersive material carries as its RGB index.
        let m = Material::dispersive(d, Attenuation::None);
        assert_eq!(Some(m.ior), d.n_d());
        assert_eq!(m.validate(), Ok(()));
    }
}

#[test]
fn unusable_models_are_rejected() {
    let bad = |d: Dispersion| {
        assert_eq!(
            d.validate(),
            Err(hall::Problem::MaterialDispersion),
            "{d:?}"
        );
        let m = Material {
            dispersion: d,
            ..Material::glass()
        };
        assert_eq!(m.validate(), Err(hall::Problem::MaterialDispersion));
    };
    // A pole at 500 nm.
    bad(Dispersion::sellmeier(
        [1.0, 0.0, 0.0, 0.0],
        [0.25, 0.0, 0.0, 0.0],
    ));
    bad(Dispersion::sellmeier([1.0, 0.0, 0.0, 0.0], [0.25, 0.0, 0.0, 0.0]).relative_to_air());
    // n² < 0 across the range (a large negative term).
    bad(Dispersion::sellmeier(
        [-5.0, 0.0, 0.0, 0.0],
        [0.01, 0.0, 0.0, 0.0],
    ));
    bad(Dispersion::cauchy(f32::NAN, 0.0, 0.0));
    // Negative index in the blue only: caught by the per-nanometre scan.
    bad(Dispersion::cauchy(1.5, -0.3, 0.0));
    bad(Dispersion::cauchy(1.5, -0.3, 0.0).relative_to_air());
    // Negative between two whole nanometres only (the reviewer's counterexample: n at the
    // 6th band centroid of 12 was −6e-5 while every whole nanometre gave n > 0).
    bad(Dispersion::cauchy(9816.552, -6266.2754, 1000.0));
    // A pole outside the range is fine (N-BK7's third term sits at 10 µm).
    assert_eq!(Dispersion::cauchy(1.5, 0.004, 0.0).validate(), Ok(()));
    assert_eq!(
        Dispersion::cauchy(1.5, 0.004, 0.0)
            .relative_to_air()
            .validate(),
        Ok(())
    );
    assert_eq!(Dispersion::None.index(500.0), None);
}

// ---------------------------------------------------------------------------------------------
// Bands

#[test]
fn band_weights_are_non_negative_and_sum_to_white() {
    for k in 1..=MAX_BANDS {
        let bands = Bands::new(k).unwrap();
        let mut sum = [0.0f64; 3];
        for b in bands.as_slice() {
            assert!(b.weight.is_finite_non_negative(), "k {k}: {b:?}");
            sum[0] += f64::from(b.weight.r);
            sum[1] += f64::from(b.weight.g);
            sum[2] += f64::from(b.weight.b);
        }
        // Each weight is rounded to f32 once: the sum is within k half-ulps of 1.
        let tol = f64::from(k) * f64::from(f32::EPSILON);
        for s in sum {
            assert!((s - 1.0).abs() <= tol, "k {k}: sum {sum:?}");
        }
    }
}

#[test]
fn short_bands_are_blue_and_long_ones_red() {
    let bands = Bands::new(8).unwrap();
    let s = bands.as_slice();
    let (first, last) = (s[0].weight, s[7].weight);
    assert!(first.b > first.r && first.b > first.g, "{first:?}");
    assert!(last.r > 0.0 && last.g == 0.0 && last.b == 0.0, "{last:?}");
    // Most of the green lies in the middle bands.
    let mid: f32 = s[2..5].iter().map(|b| b.weight.g).sum();
    assert!(mid > 0.7, "{mid}");
}

// ---------------------------------------------------------------------------------------------
// A 60° prism, the host's own geometry: three half-spaces, infinite along z

/// An equilateral prism, apex up, its axis along z: faces with outward normals at ±30° from
/// the horizontal (the two refracting faces) and the base.
struct Prism {
    faces: [(Vec3, f32); 3],
    materials: Materials,
    lights: Lights,
}

impl Prism {
    fn new(material: Material) -> Self {
        let (s, c) = (0.5f32, 3f32.sqrt() / 2.0);
        // Side 2: apex at (0, √3 − √3/3), base at y = −√3/3; every face 1/√3 from the centre.
        let d = 1.0 / 3f32.sqrt();
        Self {
            faces: [
                (Vec3::new(-c, s, 0.0), d),
                (Vec3::new(c, s, 0.0), d),
                (Vec3::new(0.0, -1.0, 0.0), d),
            ],
            materials: Materials::new(vec![material]).unwrap(),
            lights: Lights::new(vec![]).unwrap(),
        }
    }
}

impl Scene for Prism {
    fn intersect(&self, ray: &Ray) -> Option<Hit> {
        let (mut t0, mut t1) = (0.0f32, ray.t_max);
        let (mut n0, mut n1) = (None, None);
        for &(n, d) in &self.faces {
            let dn = ray.direction.dot(n);
            let dist = d - ray.origin.dot(n);
            if dn == 0.0 {
                if dist < 0.0 {
                    return None;
                }
                continue;
            }
            let t = dist / dn;
            if dn < 0.0 {
                if t > t0 {
                    (t0, n0) = (t, Some(n));
                }
            } else if t < t1 {
                (t1, n1) = (t, Some(n));
            }
        }
        if t0 > t1 {
            return None;
        }
        let (t, n) = match (n0, n1) {
            (Some(n), _) if t0 > 1e-4 => (t0, n),
            (_, Some(n)) if t1 > 1e-4 => (t1, n),
            _ => return None,
        };
        let p = ray.at(t);
        Some(Hit {
            error: 1e-6 * (p.abs().max_element() + 1.0),
            ..Hit::new(t, p, n, 0)
        })
    }
    fn materials(&self) -> &Materials {
        &self.materials
    }
    fn lights(&self) -> &Lights {
        &self.lights
    }
}

fn rotate(v: Vec3, angle: f32) -> Vec3 {
    let (s, c) = angle.sin_cos();
    Vec3::new(c * v.x - s * v.y, s * v.x + c * v.y, 0.0)
}

/// The recorded tree of a ray entering the middle of the prism's left face from outside at
/// incidence `theta_i` (radians from its inward normal, bent toward the base), and the ray's
/// direction.
fn shoot(tracer: &Tracer, prism: &Prism, theta_i: f32) -> (RayTree, Vec3) {
    let d = rotate(-prism.faces[0].0, theta_i);
    let on_face = prism.faces[0].0 * prism.faces[0].1;
    let mut tree = RayTree::default();
    tracer
        .trace_with(prism, on_face - 5.0 * d, d, &mut tree)
        .unwrap();
    (tree, d)
}

/// The exit directions of the bands of a ray entering the prism's left face at incidence
/// `theta_i` ([`shoot`]), by band wavelength.
fn exits(tracer: &Tracer, prism: &Prism, theta_i: f32) -> Vec<(f32, Vec3, Vec3)> {
    let (tree, d) = shoot(tracer, prism, theta_i);
    tree.nodes
        .iter()
        .filter(|n| n.kind == RayKind::Transmission && n.depth == 2)
        .map(|n| {
            let parent = &tree.nodes[n.parent.unwrap()];
            assert_eq!(
                parent.wavelength, n.wavelength,
                "a band keeps its wavelength"
            );
            assert_eq!(n.outcome, Outcome::Miss);
            (n.wavelength.unwrap(), d, n.direction)
        })
        .collect()
}

fn settings(bands: u32) -> Settings {
    Settings {
        outside: Medium::VACUUM,
        epsilon: 0.0,
        max_depth: 3,
        bands,
        ..Settings::default()
    }
}

#[test]
fn a_prism_deviates_each_band_as_snell_says() {
    let glass = Material::dispersive(Dispersion::N_BK7, Attenuation::None);
    let prism = Prism::new(glass);
    let k = 16;
    let tracer = Tracer::new(settings(k)).unwrap();
    let apex = 60f64.to_radians();
    let bands = Bands::new(k).unwrap();
    // At each band's own minimum deviation: sin θi = n sin(A/2), δ = 2 asin(n sin 30°) − A.
    for band in bands.as_slice() {
        let nl = n(Dispersion::N_BK7, band.wavelength);
        let theta_i = (nl * 0.5).asin();
        let out = exits(&tracer, &prism, theta_i as f32);
        assert_eq!(
            out.len(),
            k as usize,
            "every band leaves through the far face"
        );
        let (_, d_in, d_out) = out
            .iter()
            .find(|(l, ..)| *l == band.wavelength)
            .copied()
            .unwrap();
        let delta = f64::from(d_in.dot(d_out)).acos();
        let expected = 2.0 * theta_i - apex;
        assert!(
            (delta - expected).abs() < 1e-4,
            "{} nm: δ {delta} against {expected}",
            band.wavelength
        );
    }
    // At one incidence for all bands: δ = θi + asin(n sin(A − asin(sin θi / n))) − A, and
    // blue bends more than red.
    let theta_i = 50f64.to_radians();
    let out = exits(&tracer, &prism, theta_i as f32);
    let mut last = f64::INFINITY;
    for (l, d_in, d_out) in out {
        let nl = n(Dispersion::N_BK7, l);
        let expected = theta_i + (nl * (apex - (theta_i.sin() / nl).asin()).sin()).asin() - apex;
        let delta = f64::from(d_in.dot(d_out)).acos();
        assert!(
            (delta - expected).abs() < 1e-4,
            "{l} nm: δ {delta} against {expected}"
        );
        assert!(delta < last, "deviation falls with wavelength");
        last = delta;
    }
}

/// Schott's catalog formula for N-BK7, written out here rather than taken from the library:
/// n² − 1 = Σ Bᵢλ²/(λ² − Cᵢ), λ in µm, with the coefficients of the SCHOTT optical glass data
/// sheet N-BK7 (517642.251), which give the index relative to air at 20 °C and 101 325 Pa.
fn schott_n_bk7_in_air(nm: f64) -> f64 {
    const B: [f64; 3] = [1.039_612_12, 0.231_792_344, 1.010_469_45];
    const C: [f64; 3] = [0.006_000_698_67, 0.020_017_914_4, 103.560_653];
    let l2 = (nm * 1e-3).powi(2);
    (1.0 + (0..3).map(|i| B[i] * l2 / (l2 - C[i])).sum::<f64>()).sqrt()
}

/// A 60° prism's deviation at minimum deviation for a relative index n (the glass's over its
/// surroundings'): δ = 2·asin(n·sin(A/2)) − A, reached at incidence asin(n·sin(A/2)).
fn minimum_deviation(n: f64) -> (f64, f64) {
    let a = 60f64.to_radians();
    let theta_i = (n * (a / 2.0).sin()).asin();
    (2.0 * theta_i - a, theta_i)
}

/// The deviation of the ray entering the prism's left face at `theta_i` and leaving its right
/// one, in RGB (the material not dispersive): the angle between the primary ray and its
/// depth-2 transmitted ray.
fn rgb_deviation(tracer: &Tracer, prism: &Prism, theta_i: f64) -> f64 {
    let (tree, d) = shoot(tracer, prism, theta_i as f32);
    let out: Vec<_> = tree
        .nodes
        .iter()
        .filter(|n| n.kind == RayKind::Transmission && n.depth == 2)
        .collect();
    assert_eq!(out.len(), 1);
    assert_eq!(out[0].wavelength, None);
    f64::from(d.dot(out[0].direction)).acos()
}

/// The in-air geometry against the catalog: in the default settings (air outside, as
/// [`Medium::AIR`]) a 60° N-BK7 prism at minimum deviation deviates, at the F, d and C lines,
/// by what Schott's formula gives in air, δ = 2·asin(n_rel·sin 30°) − 60°, to 1e-5 rad; in
/// vacuum by what the absolute index gives (n_rel times air's index, from the f64 oracle's
/// Ciddor equations). The traced material carries the library's absolute index at each line as
/// its RGB index, so the test is of the conversion, the outside medium and the geometry
/// together.
#[test]
fn a_prism_in_air_deviates_as_the_catalog_says() {
    let air_default = Settings {
        epsilon: 0.0,
        max_depth: 3,
        ..Settings::default()
    };
    assert_eq!(air_default.outside, Medium::AIR);
    let in_air = Tracer::new(air_default).unwrap();
    let in_vacuum = Tracer::new(settings(12)).unwrap();
    let mut worst = [0.0f64; 2];
    for nm in [F_LINE_NM, D_LINE_NM, C_LINE_NM] {
        let n_index = Dispersion::N_BK7.index(nm).unwrap();
        let prism = Prism::new(Material::dielectric(n_index, Attenuation::None));
        let l = f64::from(nm);
        let n_rel = schott_n_bk7_in_air(l);
        let (expected, theta_i) = minimum_deviation(n_rel);
        let got = rgb_deviation(&in_air, &prism, theta_i);
        assert!(
            (got - expected).abs() < 1e-5,
            "in air at {nm} nm: δ {got} against the catalog's {expected}"
        );
        worst[0] = worst[0].max((got - expected).abs());
        let n_abs = n_rel * hall::reference::air_index(l);
        let (expected, theta_i) = minimum_deviation(n_abs);
        let got = rgb_deviation(&in_vacuum, &prism, theta_i);
        assert!(
            (got - expected).abs() < 1e-5,
            "in vacuum at {nm} nm: δ {got} against {expected}"
        );
        worst[1] = worst[1].max((got - expected).abs());
    }
    // The d line's deviation in degrees, as the catalog's index gives it.
    let (d_line, _) = minimum_deviation(schott_n_bk7_in_air(f64::from(D_LINE_NM)));
    assert!((d_line.to_degrees() - 38.6467).abs() < 1e-4);
    println!(
        "F, d, C: in air at most {:.1e} rad, in vacuum {:.1e} rad",
        worst[0], worst[1]
    );
}

/// The same through the split: the dispersive N-BK7 prism in the default settings, each of 16
/// bands at its own minimum deviation, against the catalog's in-air deviation at the band's
/// wavelength. The outside air has one index (the d line's, [`hall::ior::AIR`]) while real air
/// disperses a little, so the bands far from the d line sit off the catalog by the air's
/// dispersion: within 1e-5 rad between the F and C lines, 2e-5 rad at 380 nm; against hall's
/// own model (the absolute index over the d line's air) each band is exact to 1e-6 rad.
#[test]
fn a_dispersive_prism_in_air_deviates_each_band_as_the_catalog_says() {
    let glass = Material::dispersive(Dispersion::N_BK7, Attenuation::None);
    let prism = Prism::new(glass);
    let k = 16;
    let tracer = Tracer::new(Settings {
        epsilon: 0.0,
        max_depth: 3,
        bands: k,
        ..Settings::default()
    })
    .unwrap();
    let (mut within_f_c, mut worst) = (0, [0.0f64; 2]);
    for band in Bands::new(k).unwrap().as_slice() {
        let l = f64::from(band.wavelength);
        // hall's model: the glass's absolute index over the outside air's, both as traced.
        let n_model = n(Dispersion::N_BK7, band.wavelength) / f64::from(hall::ior::AIR);
        let (model, theta_i) = minimum_deviation(n_model);
        let out = exits(&tracer, &prism, theta_i as f32);
        assert_eq!(
            out.len(),
            k as usize,
            "every band leaves through the far face"
        );
        let (_, d_in, d_out) = out
            .iter()
            .find(|(w, ..)| *w == band.wavelength)
            .copied()
            .unwrap();
        let got = f64::from(d_in.dot(d_out)).acos();
        assert!(
            (got - model).abs() < 1e-6,
            "{l} nm: δ {got} against {model}"
        );
        // The catalog's in-air deviation at the same incidence (near its minimum, so first
        // order in the index alone).
        let (catalog, _) = minimum_deviation(schott_n_bk7_in_air(l));
        let bound = if (f64::from(F_LINE_NM)..=f64::from(C_LINE_NM)).contains(&l) {
            within_f_c += 1;
            1e-5
        } else {
            2e-5
        };
        assert!(
            (got - catalog).abs() < bound,
            "{l} nm: δ {got} against the catalog's {catalog}"
        );
        worst = [
            worst[0].max((got - model).abs()),
            worst[1].max((got - catalog).abs()),
        ];
    }
    assert!(within_f_c >= 6, "{within_f_c} bands between F and C");
    println!(
        "bands: against the model at most {:.1e} rad, against the catalog {:.1e} rad",
        worst[0], worst[1]
    );
}

#[test]
fn a_split_spawns_one_ray_per_band_and_rgb_when_off() {
    let prism = Prism::new(Material::dispersive(Dispersion::N_BK7, Attenuation::None));
    let theta = 0.8;
    for k in [1, 3, 16, 64] {
        let out = exits(&Tracer::new(settings(k)).unwrap(), &prism, theta);
        assert_eq!(out.len(), k as usize);
        let t = Tracer::new(settings(k))
            .unwrap()
            .trace(&prism, Vec3::new(-3.0, 0.0, 0.0), Vec3::X)
            .unwrap();
        assert_eq!(t.counters.splits, 1, "k {k}: only the RGB primary splits");
    }
    // Bands off: one transmitted ray, refracted with n_d, no wavelength.
    let (tree, _) = shoot(&Tracer::new(settings(0)).unwrap(), &prism, theta);
    assert!(tree.nodes.iter().all(|n| n.wavelength.is_none()));
    assert_eq!(
        tree.nodes
            .iter()
            .filter(|n| n.kind == RayKind::Transmission && n.depth == 1)
            .count(),
        1
    );
}

#[test]
fn dispersive_traces_are_the_same_in_color_only_and_in_full() {
    let prism = Prism::new(Material::dispersive(Dispersion::DIAMOND, Attenuation::None));
    let mut scene = prism;
    scene.lights = Lights::new(vec![hall::Light::point(
        Vec3::new(4.0, -1.5, 0.3),
        Rgb::splat(2.0),
    )])
    .unwrap();
    let tracer = Tracer::new(Settings {
        bands: 16,
        ..Settings::default()
    })
    .unwrap();
    let mut lit = 0;
    for i in 0..200 {
        let a = -0.6 + 1.2 * (i as f32) / 200.0;
        let (o, d) = (Vec3::new(-4.0, 0.3, 0.0), Vec3::new(1.0, a, 0.05));
        let full = tracer.trace(&scene, o, d).unwrap();
        let color = tracer.trace_color(&scene, o, d).unwrap();
        assert_eq!(full.color, color.color);
        assert_eq!(full.counters, color.counters);
        if full.terms.specular_transmission_lights.max_channel() > 0.0 {
            lit += 1;
        }
    }
    assert!(lit > 0, "some rays see the light through the prism");
}

// ---------------------------------------------------------------------------------------------
// Model no more than a scene needs

#[test]
fn a_scene_without_dispersion_is_the_same_for_every_band_count() {
    for (scene, camera) in [glass_scene(1.0), default_scene(1.0)] {
        let base = Tracer::new(Settings {
            bands: 0,
            ..Settings::default()
        })
        .unwrap();
        for k in [1, 2, 7, 16, MAX_BANDS] {
            let tracer = Tracer::new(Settings {
                bands: k,
                ..Settings::default()
            })
            .unwrap();
            for y in (0..48).step_by(3) {
                for x in (0..64).step_by(3) {
                    let a = render_pixel(&base, &scene, &camera, (x, y), (64, 48), Samples::ONE);
                    let b = render_pixel(&tracer, &scene, &camera, (x, y), (64, 48), Samples::ONE);
                    assert_eq!(
                        a.color.to_array().map(f32::to_bits),
                        b.color.to_array().map(f32::to_bits)
                    );
                    assert_eq!(a.counters, b.counters);
                    assert_eq!(b.counters.splits, 0);
                }
            }
        }
    }
}

/// A dispersive material that no ray meets splits nothing: the glass scene with a dispersive
/// glass added to its table (so the tracer knows the scene can disperse) traces every pixel
/// as without it, bit for bit and ray for ray, at 7 bands: rays entering and leaving its
/// non-dispersive glass stay RGB.
#[test]
fn a_dispersive_material_no_ray_meets_splits_nothing() {
    let (plain, camera) = glass_scene(1.0);
    let mut with_unused = plain.clone();
    let list: Vec<Material> = plain.materials.as_slice().to_vec();
    let dispersive = Material::glass().with_dispersion(Dispersion::N_BK7);
    with_unused.materials = Materials::new([list, vec![dispersive]].concat()).unwrap();
    let tracer = Tracer::new(settings(7)).unwrap();
    for y in (0..48).step_by(3) {
        for x in (0..64).step_by(3) {
            let a = render_pixel(&tracer, &plain, &camera, (x, y), (64, 48), Samples::ONE);
            let b = render_pixel(
                &tracer,
                &with_unused,
                &camera,
                (x, y),
                (64, 48),
                Samples::ONE,
            );
            assert_eq!(
                a.color.to_array().map(f32::to_bits),
                b.color.to_array().map(f32::to_bits),
                "({x}, {y})"
            );
            assert_eq!(a.counters, b.counters, "({x}, {y})");
            assert_eq!(b.counters.splits, 0);
        }
    }
}

#[test]
fn too_many_bands_are_refused() {
    let e = Tracer::new(Settings {
        bands: MAX_BANDS + 1,
        ..Settings::default()
    })
    .unwrap_err();
    assert_eq!(e, hall::TraceError::InvalidSettings(hall::Problem::Bands));
}

/// A split keeps energy: for a lossless dielectric (kst = ksr = 1, exact Fresnel) the weights
/// of a hit's reflected and transmitted children sum to white, at every incidence, also where
/// some bands are totally reflected and the RGB index is not (or the other way round: N-BK7
/// entered from a medium of index 1.52, between its blue and red indices). Found in review:
/// the reflected ray used to carry the RGB weight while each band added its own transmission.
#[test]
fn a_split_neither_makes_nor_loses_energy() {
    let prism = Prism::new(Material::dispersive(Dispersion::N_BK7, Attenuation::None));
    for outside in [1.0f32, 1.52] {
        for k in [0, 3, 12, 64] {
            let tracer = Tracer::new(Settings {
                outside: Medium {
                    ior: outside,
                    attenuation: Attenuation::None,
                },
                epsilon: 0.0,
                max_depth: 1,
                bands: k,
                ..Settings::default()
            })
            .unwrap();
            for deg in [0.0f32, 30.0, 60.0, 80.0, 85.5, 87.0, 89.0] {
                let (tree, _) = shoot(&tracer, &prism, deg.to_radians());
                let mut sum = Rgb::BLACK;
                for n in tree.nodes.iter().filter(|n| n.depth == 1) {
                    sum += n.weight;
                }
                for c in sum.to_array() {
                    assert!(
                        (c - 1.0).abs() < 2e-5,
                        "outside {outside}, k {k}, {deg}°: {sum:?}"
                    );
                }
            }
        }
    }
}
